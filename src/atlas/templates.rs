//! The fault templates of the atlas: the healthy rig of a case and each fault of the catalogue
//! at three severities, built as in-memory edits of the case ([`Case`]) and checked by the
//! same physics checks as a file ([`crate::model::validate::check_case`]).
//!
//! Every severity is derived from the rig itself (its first critical speed `N₁`, the healthy
//! 1X orbit, the unbalance force, the bearing's own stiffness), so that one template suits a
//! laboratory Jeffcott rotor and the seed rig alike:
//!
//! | fault | template | severities |
//! |---|---|---|
//! | healthy | faults removed, looseness supports bolted tight (`k_b, c_b`), nonlinear bearings replaced by their linear counterparts | — |
//! | looseness | the pedestal's looseness law (seed Eqs. 2–4) | bolt stiffness `k_b1 = k_b·10^{-2}, 10^{-3}, 10^{-4}` |
//! | rub | partial rub at `N_r = 2.8 N₁` (src/atlas/rub.rs): a stator ring of radius `6 R₁` at the main disc whose top is `(1 − 2p) R₁` above the healthy mean position (`R₁`: healthy 1X semi-major axis there at `N_r`), `k_c = 10·M ω₁²`, μ = 0.1 | penetration `p = 15, 30, 50 %` of the orbit's diameter |
//! | crack | breathing crack (Mayes cosine law, response breathing) on the element beside the main disc, towards midspan | depth a/D = 0.2, 0.35, 0.5 |
//! | misalignment | parallel offset of a flexible coupling at a shaft end, `k_c = 0.5·M ω₁²` | offset `δ = 1, 2, 4 × R₁` (at the main disc) |
//! | oil whirl | short (Ocvirk) oil-film bearings at the bearing nodes (the case's own, or derived: L/D = 0.5, c = D/1000, μ for ε₀ = 0.3 at N₁) | speed `1.15, 1.35, 1.6 ×` the linearised stability threshold |
//! | clearance | the first bearing's coefficients acting beyond a radial gap | gap `0.5, 1, 2 ×` the healthy 1X semi-major axis at the journal |

use crate::error::{Error, Result};
use crate::fault::crack::CrackSpec;
use crate::fault::misalignment::{MisalignmentKind, MisalignmentSpec};
use crate::fault::FaultSpec;
use crate::model::bearing::{BearingModel, Coefficients};
use crate::model::case::{GravitySpec, LoosenessForm, SupportLawKind, SupportSpec, UnbalanceSpec};
use crate::model::validate::check_case;
use crate::model::{Case, Model};

/// The faults of the catalogue, in page order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaultKind {
    Healthy,
    Looseness,
    Rub,
    Crack,
    Misalignment,
    OilWhirl,
    Clearance,
}

impl FaultKind {
    pub const ALL: [FaultKind; 7] = [
        FaultKind::Healthy,
        FaultKind::Looseness,
        FaultKind::Rub,
        FaultKind::Crack,
        FaultKind::Misalignment,
        FaultKind::OilWhirl,
        FaultKind::Clearance,
    ];

    /// Short name used in file names and JSON keys.
    pub fn slug(self) -> &'static str {
        match self {
            FaultKind::Healthy => "healthy",
            FaultKind::Looseness => "looseness",
            FaultKind::Rub => "rub",
            FaultKind::Crack => "crack",
            FaultKind::Misalignment => "misalignment",
            FaultKind::OilWhirl => "oil_whirl",
            FaultKind::Clearance => "clearance",
        }
    }

    /// Heading on the page.
    pub fn title(self) -> &'static str {
        match self {
            FaultKind::Healthy => "Healthy rig (unbalance only)",
            FaultKind::Looseness => "Pedestal looseness",
            FaultKind::Rub => "Rub-impact",
            FaultKind::Crack => "Breathing crack",
            FaultKind::Misalignment => "Coupling misalignment",
            FaultKind::OilWhirl => "Oil whirl (short oil-film bearings)",
            FaultKind::Clearance => "Bearing clearance",
        }
    }

    /// The order whose run-up Bode curve is drawn beside 1X (the fault's characteristic one).
    pub fn bode_order(self) -> Option<f64> {
        match self {
            FaultKind::Healthy => None,
            FaultKind::Rub | FaultKind::OilWhirl => Some(0.5),
            _ => Some(2.0),
        }
    }
}

/// One run of the atlas: a case, the speed of its steady run, the node probed, the run-up.
#[derive(Debug, Clone)]
pub struct Variant {
    pub fault: FaultKind,
    /// 0 for the healthy rig, 1..=3 for the severities.
    pub severity: usize,
    /// The severity as a quantity, e.g. `c = 0.7 R₁ = 10.5 µm`.
    pub label: String,
    pub case: Case,
    pub speed_rpm: f64,
    /// 1-based node recorded (steady and run-up).
    pub node: usize,
    /// Run-up range (r/min).
    pub runup_rpm: (f64, f64),
    /// Steady transient revolutions relative to the budget's (sub-synchronous whirl settles
    /// slowly).
    pub transient_factor: usize,
    /// Recorded revolutions relative to the budget's (oil whirl: 2, so that the whirl's order
    /// is resolved to 1/96 and the band 0.42–0.49X can be told from 1/2X).
    pub revs_factor: usize,
    /// Run-up revolutions relative to the budget's, at the same range: a slower ramp (rub: 5,
    /// so that its period-2 motion, which sets in only once the contacts lock, holds over
    /// four periods; `atlas::rub::RUB_RUNUP_FACTOR`).
    pub runup_factor: usize,
    /// The band (r/min) a sub-synchronous line locks into, when the fault has one: oil whip
    /// locks to the first mode, between its frequency on the film at the onset and `1.05 N₁`
    /// (on rigid supports); the table checks it.
    pub lock_rpm: Option<(f64, f64)>,
    /// Revolutions the steady run's transient and the run-up's dwell at its top speed must
    /// last at least, when the fault is a self-excited motion that grows from the start
    /// (oil whirl: [`super::oil_whirl::GROWTH_EFOLDS`] e-foldings of the unstable mode).
    pub growth_revs: usize,
}

/// What a template gives for one fault: its variants, or why it is skipped.
#[derive(Debug, Clone)]
pub enum Template {
    Variants {
        /// How the fault was put on the rig and how the severities were derived (page text).
        how: String,
        variants: Vec<Variant>,
    },
    Skipped(String),
}

/// The healthy rig: the case's faults removed, looseness supports bolted tight, nonlinear
/// bearings replaced by linear ones, an ISO 1940 G 2.5 unbalance added at the main disc when the
/// case has none. Returns the case and the sentences that say what was changed.
pub fn healthy_case(case: &Case, model: &Model, speed_rpm: f64) -> Result<(Case, Vec<String>)> {
    let mut c = case.clone();
    let mut notes = Vec::new();
    if !c.fault.is_empty() {
        let names: Vec<&str> = c.fault.iter().map(|f| f.type_name()).collect();
        notes.push(format!(
            "the case's [[fault]] entries ({}) removed",
            names.join(", ")
        ));
        c.fault.clear();
    }
    for p in &mut c.pedestal {
        if p.support.law == SupportLawKind::Looseness {
            let (kb, cb) = (p.support.kb.unwrap_or(0.0), p.support.cb.unwrap_or(0.0));
            p.support = linear_support(kb, cb);
            notes.push(format!(
                "pedestal `{}` bolted tight: linear support k_b = {kb:.3e} N/m, c_b = {cb:.3e} N·s/m",
                p.name
            ));
        }
    }
    // Linear counterparts of the nonlinear bearings: the direct tangent coefficients of a
    // short bearing at the running speed (cross-coupling dropped: the healthy rig must not
    // whirl), the coefficients beyond the gap of a clearance bearing.
    let mut eq = None;
    for i in 0..c.bearing.len() {
        match c.bearing[i].model {
            BearingModel::Linear(_) => {}
            BearingModel::Clearance { coefficients, .. } => {
                c.bearing[i].model = BearingModel::Linear(coefficients);
                notes.push(format!(
                    "clearance bearing at node {} replaced by its coefficients beyond the gap",
                    c.bearing[i].node
                ));
            }
            BearingModel::Short(_) => {
                if eq.is_none() {
                    eq = Some(model.equilibrium(speed_rpm * RPM)?);
                }
                let node = c.bearing[i].node;
                let st = eq
                    .as_ref()
                    .and_then(|e| e.bearings.iter().find(|b| b.node == node))
                    .ok_or_else(|| {
                        Error::numerical(format!(
                            "no equilibrium state of the bearing at node {node}"
                        ))
                    })?;
                let k = &st.coefficients;
                c.bearing[i].model = BearingModel::Linear(Coefficients {
                    kyy: k.kyy,
                    kzz: k.kzz,
                    cyy: k.cyy,
                    czz: k.czz,
                    ..Default::default()
                });
                notes.push(format!(
                    "short bearing at node {node} replaced by its direct linearised coefficients at \
                     {speed_rpm:.0} r/min (k_yy {:.3e}, k_zz {:.3e} N/m; cross-coupling dropped)",
                    k.kyy, k.kzz
                ));
            }
        }
    }
    if c.unbalance.is_empty() {
        let (node, m) = main_disc(&c, model);
        // ISO 1940 balance quality G 2.5: e·Ω = 2.5 mm/s.
        let mr = m * 2.5e-3 / (speed_rpm * RPM);
        c.unbalance.push(UnbalanceSpec {
            node,
            mr,
            phase_deg: 0.0,
        });
        notes.push(format!(
            "no unbalance in the case: ISO 1940 G 2.5 added at node {node} (m·r = {mr:.3e} kg·m)"
        ));
    }
    checked(&c, "healthy rig")?;
    Ok((c, notes))
}

pub(super) const RPM: f64 = std::f64::consts::PI / 30.0;

fn linear_support(k: f64, c: f64) -> SupportSpec {
    SupportSpec {
        law: SupportLawKind::Linear,
        model: None,
        k: Some(k),
        c: Some(c),
        kb: None,
        cb: None,
        kb1: None,
        cb1: None,
        kb2: None,
        cb2: None,
        clearance: None,
    }
}

/// The case's physics checks on an edited case (a template that breaks them is a bug or a rig
/// the template does not suit: the message names the template).
pub(super) fn checked(c: &Case, what: &str) -> Result<()> {
    let issues = check_case(c);
    if issues.is_empty() {
        Ok(())
    } else {
        let list: Vec<String> = issues
            .iter()
            .take(3)
            .map(|i| format!("`{}`: {}", i.path, i.message))
            .collect();
        Err(Error::input(format!("{what}: {}", list.join("; "))))
    }
}

/// The main disc: the heaviest (the first of equals), else the node nearest midspan with a
/// nominal mass of the shaft's.
pub fn main_disc(case: &Case, model: &Model) -> (usize, f64) {
    if let Some((n, p)) = model.discs.iter().fold(
        None::<&(usize, crate::model::element::DiscProps)>,
        |best, d| match best {
            Some(b) if b.1.mass >= d.1.mass => Some(b),
            _ => Some(d),
        },
    ) {
        return (*n, p.mass);
    }
    let n = model.n_nodes().div_ceil(2);
    (n.max(1), rotor_mass(case, model))
}

/// Shaft and disc mass (kg).
pub fn rotor_mass(case: &Case, model: &Model) -> f64 {
    let shaft: f64 = case
        .shaft
        .iter()
        .map(|r| {
            let rho = case
                .material
                .iter()
                .find(|m| m.name == r.material)
                .map_or(0.0, |m| m.rho);
            rho * std::f64::consts::PI / 4.0 * (r.od * r.od - r.id * r.id) * r.length * r.n as f64
        })
        .sum();
    shaft + model.discs.iter().map(|d| d.1.mass).sum::<f64>()
}

/// Outer and inner diameter of 1-based shaft element `element` (m).
fn section_of(case: &Case, element: usize) -> Option<(f64, f64)> {
    let mut first = 1;
    for r in &case.shaft {
        if element >= first && element < first + r.n {
            return Some((r.od, r.id));
        }
        first += r.n;
    }
    None
}

/// What a template needs from the healthy rig.
#[derive(Debug, Clone)]
pub struct Rig {
    /// The healthy case.
    pub case: Case,
    pub model: Model,
    /// Running speed (r/min).
    pub speed_rpm: f64,
    /// First forward critical speed of the healthy rig (r/min).
    pub n1_rpm: f64,
    /// Rotor mass (shaft and discs, kg).
    pub mass: f64,
    pub main_disc: usize,
    /// Healthy 1X semi-major axis (m) and mean position `(y, z)` (m) at a node, at the running
    /// speed (from the healthy steady runs).
    pub healthy_at: Vec<(usize, f64, [f64; 2])>,
    /// The oil-whirl template's measured choices (default
    /// [`super::oil_whirl::WHIRL_ORBIT`] and [`super::oil_whirl::GROWTH_EFOLDS`]; docs/atlas.md
    /// records how its rows change with them): the largest 1X orbit at the disc (× c) and the
    /// e-foldings of growth.
    pub whirl_orbit: f64,
    pub growth_efolds: f64,
}

impl Rig {
    /// The healthy 1X semi-major axis and mean position at `node`.
    pub fn orbit_at(&self, node: usize) -> Option<(f64, [f64; 2])> {
        self.healthy_at
            .iter()
            .find(|h| h.0 == node)
            .map(|h| (h.1, h.2))
    }

    /// Reference stiffness `M ω₁²` of the rotor on its supports (N/m).
    pub fn k_ref(&self) -> f64 {
        self.mass * (self.n1_rpm * RPM).powi(2)
    }

    /// The run-up through the first critical speed: `0.3 N₁` to `max(1.3 N₁, 1.05 N)`.
    pub fn runup(&self, speed: f64) -> (f64, f64) {
        (0.3 * self.n1_rpm, (1.3 * self.n1_rpm).max(1.05 * speed))
    }

    pub(super) fn variant(
        &self,
        fault: FaultKind,
        severity: usize,
        label: String,
        case: Case,
    ) -> Variant {
        Variant {
            fault,
            severity,
            label,
            case,
            speed_rpm: self.speed_rpm,
            node: self.main_disc,
            runup_rpm: self.runup(self.speed_rpm),
            transient_factor: 1,
            revs_factor: 1,
            runup_factor: 1,
            lock_rpm: None,
            growth_revs: 0,
        }
    }

    /// The probe nodes the templates need the healthy orbit at.
    pub fn probe_nodes(case: &Case, model: &Model) -> Vec<usize> {
        let mut v = vec![main_disc(case, model).0];
        v.extend(pedestal_journal(case));
        v.push(coupling_node(case, model));
        v.extend(case.bearing.iter().map(|b| b.node).take(1));
        let mut out = Vec::new();
        for n in v {
            if !out.contains(&n) {
                out.push(n);
            }
        }
        out
    }

    /// The healthy variant.
    pub fn healthy(&self) -> Variant {
        self.variant(
            FaultKind::Healthy,
            0,
            "unbalance only".into(),
            self.case.clone(),
        )
    }

    /// The template of `fault`.
    pub fn template(&self, fault: FaultKind, source: &Case) -> Template {
        let r = match fault {
            FaultKind::Healthy => Ok(Template::Variants {
                how: "The reference: unbalance only, on linear supports.".into(),
                variants: vec![self.healthy()],
            }),
            FaultKind::Looseness => self.looseness(source),
            FaultKind::Rub => self.rub(),
            FaultKind::Crack => self.crack(),
            FaultKind::Misalignment => self.misalignment(),
            FaultKind::OilWhirl => self.oil_whirl(source),
            FaultKind::Clearance => self.clearance(),
        };
        match r {
            Ok(t) => t,
            Err(e) => Template::Skipped(e.to_string()),
        }
    }

    fn looseness(&self, source: &Case) -> Result<Template> {
        let Some(pi) =
            (0..self.case.pedestal.len()).find(|&i| pedestal_journal_of(&self.case, i).is_some())
        else {
            return Err(Error::input(
                "the case has no [[pedestal]] under a bearing: the looseness law acts on a \
                 pedestal's support",
            ));
        };
        let p = &self.case.pedestal[pi];
        let node = pedestal_journal_of(&self.case, pi).unwrap_or(self.main_disc);
        let (kb, cb) = (p.support.k.unwrap_or(0.0), p.support.c.unwrap_or(0.0));
        // The case's own bolt damping when it has a looseness law, scaled by the seed's
        // Table 2 law c_b1 ∝ 2^λ (k_b1 = 2·10^λ); else the contact damping's.
        let own = source
            .pedestal
            .get(pi)
            .filter(|q| q.support.law == SupportLawKind::Looseness)
            .and_then(|q| Some((q.support.kb1?, q.support.cb1?)));
        let mut variants = Vec::new();
        for (s, e) in [(1, -2.0f64), (2, -3.0), (3, -4.0)] {
            let kb1 = kb * 10f64.powf(e);
            let cb1 = match own {
                Some((k0, c0)) => c0 * 2f64.powf((kb1 / k0).log10()),
                None => cb * 2f64.powf(e),
            };
            let mut c = self.case.clone();
            c.pedestal[pi].support = SupportSpec {
                law: SupportLawKind::Looseness,
                model: Some(LoosenessForm::Simplified),
                k: None,
                c: None,
                kb: Some(kb),
                cb: Some(cb),
                kb1: Some(kb1),
                cb1: Some(cb1),
                kb2: Some(kb),
                cb2: Some(cb),
                clearance: Some(f64::INFINITY),
            };
            checked(&c, "looseness")?;
            let mut v = self.variant(
                FaultKind::Looseness,
                s,
                format!("k_b1/k_b = 1e{e:.0} (k_b1 = {kb1:.2e} N/m, c_b1 = {cb1:.3} N·s/m)"),
                c,
            );
            v.node = node;
            variants.push(v);
        }
        Ok(Template::Variants {
            how: format!(
                "Pedestal `{}` under the journal at node {node} on the looseness law (seed Eqs. \
                 2–4, simplified form): contact stiffness k_b = {kb:.3e} N/m when pressed on the \
                 base, the loosened bolts k_b1 when lifted. Severity: the bolt stiffness ratio \
                 k_b1/k_b = 10⁻², 10⁻³, 10⁻⁴ (c_b1 by the seed's Table 2 law ∝ 2^λ). Probe: the \
                 journal.",
                p.name
            ),
            variants,
        })
    }

    fn crack(&self) -> Result<Template> {
        let disc = self.main_disc;
        let n_el = self.model.n_nodes() - 1;
        let mid = 0.5 * (self.model.node_x[0] + self.model.node_x[n_el]);
        // The element beside the disc towards midspan (the larger bending moment).
        let element = if self.model.node_x[disc - 1] < mid {
            disc.min(n_el)
        } else {
            (disc - 1).max(1)
        };
        let section = section_of(&self.case, element);
        match section {
            Some((_, id)) if id > 0.0 => {
                return Err(Error::input(format!(
                    "element {element} beside the main disc is hollow (id = {id} m): the depth → \
                     stiffness-loss law (strip method) needs a solid section"
                )))
            }
            None => return Err(Error::input(format!("no shaft element {element}"))),
            _ => {}
        }
        let gravity_off = !self.case.gravity.as_ref().is_some_and(|g| g.enabled);
        let mut variants = Vec::new();
        for (s, d) in [(1, 0.2), (2, 0.35), (3, 0.5)] {
            let mut c = self.case.clone();
            if gravity_off {
                c.gravity = Some(GravitySpec {
                    enabled: true,
                    g: 9.81,
                });
            }
            c.fault.push(FaultSpec::Crack(CrackSpec {
                element,
                depth: Some(d),
                dk_xi: None,
                dk_eta: None,
                law: crate::fault::crack::BreathingLaw::Mayes,
                breathing: Default::default(),
                angle_deg: 0.0,
            }));
            checked(&c, "crack")?;
            variants.push(self.variant(FaultKind::Crack, s, format!("a/D = {d}"), c));
        }
        Ok(Template::Variants {
            how: format!(
                "A breathing crack on element {element} (beside the main disc at node {disc}, \
                 towards midspan): Mayes cosine breathing (smooth, so the implicit integrator needs no switching events), opening with the tension at its mouth, crack edge \
                 in line with the unbalance. Severity: depth a/D = 0.2, 0.35, 0.5 (strip-method \
                 losses).{} The run-up passes N₁/2 = {:.0} r/min, where the crack's 2X \
                 resonance is expected.",
                if gravity_off {
                    " Gravity switched on (the case has none): a crack breathes under the weight."
                } else {
                    ""
                },
                0.5 * self.n1_rpm
            ),
            variants,
        })
    }

    fn misalignment(&self) -> Result<Template> {
        let node = coupling_node(&self.case, &self.model);
        let (r1, _) = self
            .orbit_at(self.main_disc)
            .ok_or_else(|| Error::input("no healthy orbit at the main disc"))?;
        if r1 <= 0.0 {
            return Err(Error::input(
                "the healthy orbit is zero: no offset can be set relative to it",
            ));
        }
        let k_c = 0.5 * self.k_ref();
        let mut variants = Vec::new();
        for (s, f) in [(1, 1.0), (2, 2.0), (3, 4.0)] {
            let offset = f * r1;
            let mut c = self.case.clone();
            c.fault.push(FaultSpec::Misalignment(MisalignmentSpec {
                node,
                kind: MisalignmentKind::Parallel,
                offset,
                angle_deg: 0.0,
                direction_deg: 0.0,
                coupling_stiffness: k_c,
                angular_stiffness: None,
            }));
            checked(&c, "misalignment")?;
            let mut v = self.variant(
                FaultKind::Misalignment,
                s,
                format!("δ = {f} R₁ = {:.3} µm", offset * 1e6),
                c,
            );
            v.node = node;
            variants.push(v);
        }
        Ok(Template::Variants {
            how: format!(
                "A flexible coupling at node {node} (a shaft end{}) whose driver is offset \
                 vertically by δ (parallel misalignment), lateral stiffness k_c = 0.5 M ω₁² = \
                 {k_c:.3e} N/m: a 2X force k_c δ/2 and a static preload. Severity: δ = 1, 2, 4 × \
                 the healthy 1X semi-major axis R₁ = {:.3} µm at the main disc (node {}). Probe: \
                 the coupling node.",
                if self.case.bearing.iter().any(|b| b.node == node) {
                    ", at its bearing"
                } else {
                    ", overhung"
                },
                r1 * 1e6,
                self.main_disc
            ),
            variants,
        })
    }

    fn clearance(&self) -> Result<Template> {
        let Some(first) = self.case.bearing.first().map(|b| b.node) else {
            return Err(Error::input("the case has no bearing"));
        };
        let (r1, _) = self
            .orbit_at(first)
            .ok_or_else(|| Error::input(format!("no healthy orbit at node {first}")))?;
        if r1 <= 0.0 {
            return Err(Error::input(format!(
                "the healthy orbit at the journal (node {first}) is zero"
            )));
        }
        let mut variants = Vec::new();
        for (s, f) in [(1, 0.5), (2, 1.0), (3, 2.0)] {
            let mut c = self.case.clone();
            if let BearingModel::Linear(k) = c.bearing[0].model {
                c.bearing[0].model = BearingModel::Clearance {
                    radial_clearance: f * r1,
                    coefficients: k,
                };
            }
            checked(&c, "clearance")?;
            let mut v = self.variant(
                FaultKind::Clearance,
                s,
                format!("gap = {f} R₁ = {:.4} µm", f * r1 * 1e6),
                c,
            );
            v.node = first;
            variants.push(v);
        }
        Ok(Template::Variants {
            how: format!(
                "The first bearing's coefficients act only beyond an isotropic radial gap (a worn \
                 bush); the other bearings stay as they are. Severity: the gap as a multiple of the healthy 1X semi-major axis R₁ = \
                 {:.4} µm at the journal of node {first} (the probe).",
                r1 * 1e6
            ),
            variants,
        })
    }
}

/// The journal node of the bearing on pedestal `i`.
fn pedestal_journal_of(case: &Case, i: usize) -> Option<usize> {
    let name = &case.pedestal.get(i)?.name;
    case.bearing.iter().find(|b| &b.to == name).map(|b| b.node)
}

fn pedestal_journal(case: &Case) -> Option<usize> {
    (0..case.pedestal.len()).find_map(|i| pedestal_journal_of(case, i))
}

/// The coupling node: an overhung shaft end (no bearing there), else the first shaft end.
pub fn coupling_node(case: &Case, model: &Model) -> usize {
    let last = model.n_nodes();
    let bearing_at = |n: usize| case.bearing.iter().any(|b| b.node == n);
    [last, 1].into_iter().find(|&n| !bearing_at(n)).unwrap_or(1)
}

/// The shaft's outer diameter at a node (the element to its right, or the last).
pub(super) fn journal_diameter(case: &Case, node: usize) -> Option<f64> {
    let el = node.min(case.n_nodes().saturating_sub(1)).max(1);
    section_of(case, el).map(|s| s.0)
}
