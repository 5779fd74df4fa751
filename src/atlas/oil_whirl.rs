//! The oil-whirl template of the atlas: the rig on short (Ocvirk, π-film) oil-film bearings,
//! run above the speed where its linearised model loses stability.
//!
//! A film destabilises a mode through its cross-coupled stiffness `k_yz ≈ c Ω/2` and damps it
//! with `c`, both acting through the journal's share of the mode's motion. On a slender shaft
//! on a plain bearing (`c = D/1000`) the film is hundreds of times stiffer than the shaft, the
//! journals hardly move in the first mode, and the rotor's own damping outweighs the film's
//! cross-coupling up to many times the critical speed: the seed rig on such bearings is
//! stable from 0.3 N₁ to 20 N₁ (its 4 % Rayleigh damping). The template therefore tries the
//! plain bearing first and, when that is stable, softens the film until the journals take
//! part: the radial clearance `c = g/ω₁²`, the static deflection of a rotor whose first
//! natural frequency is ω₁, makes the film's stiffness `≈ W/c` the size of the shaft's share
//! `M ω₁²/n_b`. The viscosity then follows from the journal's eccentricity ε₀ = 0.3 under its
//! share of the weight at N₁ (Ocvirk's load capacity), so the Sommerfeld number is that of a
//! lightly loaded bearing.
//!
//! Severity is the speed, 1.1, 1.2 and 1.3 × the linearised threshold `N_th`. Above `N_th` a
//! flexible rotor whose threshold lies beyond twice its first critical speed whips at once:
//! the sub-synchronous line locks to the first critical speed N₁ (Muszynska, *Rotordynamics*,
//! 2005; Bently & Hatch 2002), so its order falls as `N₁/N`; below twice the
//! critical it whirls at about half the speed (0.5X exactly for the π-film, whose mean flow
//! velocity is Ω/2; 0.42–0.48X on real bearings). The table checks either (module
//! [`super::table`]).

use super::templates::{checked, journal_diameter, FaultKind, Rig, Template, RPM};
use crate::error::{Error, Result};
use crate::model::bearing::{BearingModel, ShortGeometry};
use crate::model::{Case, Model};

/// Eccentricity ratio of the derived bearings under their share of the weight at `N₁`.
const EPS0: f64 = 0.3;

/// The speed factors (× `N_th`) of the three severities.
pub const SPEED_FACTORS: [f64; 3] = [1.1, 1.2, 1.3];

/// e-foldings of the unstable mode the steady transient (and the run-up's dwell) must last: the
/// run starts on the linear steady state, where the whirl is seeded only by the film's
/// nonlinearity and round-off (~1e-10 m), and it saturates at a fraction of the clearance
/// (~1e-4 m): `ln(1e6) ≈ 14`.
pub const GROWTH_EFOLDS: f64 = 14.0;

/// At most this many revolutions of growth (a speed barely above the threshold would need
/// thousands; the row then says the whirl had not grown, as the run shows).
pub const MAX_GROWTH_REVS: usize = 1500;

/// Largest synchronous orbit (semi-major axis of the linear unbalance response at the main
/// disc, as a fraction of the film's radial clearance) the template lets the whirl start from.
/// A large 1X orbit changes the film's averaged coefficients and quenches the whirl that the
/// equilibrium's eigenvalues predict (Muszynska, *Rotordynamics*, 2005, ch. 4: unbalance can
/// suppress fluid-induced instability): on `jeffcott_loose --quick` the case's unbalance (1X
/// ≈ 1.7 c at the disc) leaves the whirl at ≤ 0.16 × 1X after 14 linear e-foldings at 1.1–1.3
/// N_th, while a tenth or a fifth of it gives whirl at 0.40–0.46X, 11–29 × 1X (docs/atlas.md).
/// Above this fraction the unbalances are scaled down.
pub const WHIRL_ORBIT: f64 = 0.25;

/// The growth rate `σ = max Re λ` (1/s) of the least stable oscillating mode of `model` at
/// `rpm` (supports in contact), and that mode's frequency (Hz).
fn growth_rate(model: &Model, rpm: f64) -> Result<(f64, f64)> {
    let m = crate::linear::modal(model, rpm * RPM, crate::model::LinearSupport::Contact)?;
    Ok(m.modes
        .iter()
        .map(|md| (md.eigenvalue.re, md.frequency_hz))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        ))
}

/// Semi-major axis (m) of the linear unbalance response of `model` at `node` and `rpm`:
/// `|R₊| + |R₋|`, `R± = (U_y ± … )/2` as [`Rig::linear_semi_major`].
fn semi_major(model: &Model, node: usize, rpm: f64) -> Result<f64> {
    use crate::model::NodeDof;
    let u = crate::linear::unbalance::response_at(
        model,
        rpm * RPM,
        crate::model::LinearSupport::Contact,
    )?;
    let (uy, uz) = (
        u[model.dof(node, NodeDof::Y)],
        u[model.dof(node, NodeDof::Z)],
    );
    let i = faer::c64::new(0.0, 1.0);
    Ok(((uy + i * uz) * 0.5).norm() + ((uy.conj() + i * uz.conj()) * 0.5).norm())
}

/// How the bearings' radial clearance was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Film {
    /// The case's own short bearings.
    Own,
    /// A plain bearing, `c = D/1000`.
    Plain,
    /// The soft film, `c = g/ω₁²`.
    Soft,
}

impl Rig {
    /// The rig with short bearings at every bearing node: the case's own where it has them,
    /// else derived with radial clearance `clearance(D)` (L/D = 0.5, μ for ε₀ = 0.3 at N₁,
    /// Ocvirk's `W = μ U L³ ε √(π²(1 − ε²) + 16 ε²) / (4 c² (1 − ε²)²)`, `U = Ω D/2`).
    fn short_rig(
        &self,
        source: &Case,
        g: Option<f64>,
        clearance: impl Fn(f64) -> f64,
    ) -> Result<(Case, bool)> {
        let mut base = self.case.clone();
        let mut derived = false;
        let nb = base.bearing.len().max(1) as f64;
        for (i, b) in base.bearing.iter_mut().enumerate() {
            let own = source
                .bearing
                .iter()
                .find(|s| s.node == b.node && matches!(s.model, BearingModel::Short(_)))
                .map(|s| s.model);
            b.model = match own {
                Some(m) => m,
                None => {
                    derived = true;
                    let Some(g) = g else {
                        return Err(Error::input(
                            "gravity is off and the case has no short bearings: an unloaded \
                             journal (ε = 0) is unstable at every speed, so no threshold exists \
                             to set the severities by",
                        ));
                    };
                    let d = journal_diameter(&self.case, b.node).ok_or_else(|| {
                        Error::input(format!("bearing {i}: no shaft diameter at node {}", b.node))
                    })?;
                    let (l, c, e) = (0.5 * d, clearance(d), EPS0);
                    let w = self.mass * g / nb;
                    let u = self.n1_rpm * RPM * d / 2.0;
                    let pi2 = std::f64::consts::PI.powi(2);
                    let shape =
                        e * (pi2 * (1.0 - e * e) + 16.0 * e * e).sqrt() / (1.0 - e * e).powi(2);
                    BearingModel::Short(ShortGeometry {
                        diameter: d,
                        length: l,
                        radial_clearance: c,
                        viscosity: 4.0 * c * c * w / (u * l.powi(3) * shape),
                        allow_long: false,
                    })
                }
            };
        }
        checked(&base, "oil whirl")?;
        Ok((base, derived))
    }

    /// The oil-whirl template (module documentation).
    pub(super) fn oil_whirl(&self, source: &Case) -> Result<Template> {
        let g = self
            .case
            .gravity
            .as_ref()
            .filter(|g| g.enabled)
            .map(|g| g.g);
        let (lo, hi) = (0.3 * self.n1_rpm, 20.0 * self.n1_rpm.max(self.speed_rpm));
        let threshold = |c: &Case| -> Result<Option<crate::linear::Threshold>> {
            let model = Model::from_case(c)?;
            crate::linear::stability_threshold(&model, lo, hi, crate::model::LinearSupport::Contact)
        };
        let (plain, derived) = self.short_rig(source, g, |d| 1e-3 * d)?;
        let mut film = if derived { Film::Plain } else { Film::Own };
        let mut base = plain;
        let mut th = threshold(&base)?;
        let mut plain_note = String::new();
        if th.is_none() && film == Film::Plain {
            let w1 = self.n1_rpm * RPM;
            let c_soft = g.unwrap_or(9.81) / (w1 * w1);
            plain_note = format!(
                " A plain bearing (c = D/1000) is stable from {lo:.0} to {hi:.0} r/min on this \
                 rig: the film is far stiffer than the shaft, the journals hardly move in the \
                 first mode and the rotor's own damping outweighs the film's cross-coupling. \
                 The film is therefore softened to c = g/ω₁² = {:.1} µm (the static deflection \
                 of a rotor with first natural frequency ω₁), which makes its stiffness ≈ W/c \
                 the size of the shaft's share M ω₁²/n_b: a model device, with the viscosity \
                 it takes, not a bearing one would build.",
                c_soft * 1e6
            );
            base = self.short_rig(source, g, |_| c_soft)?.0;
            film = Film::Soft;
            th = threshold(&base)?;
        }
        let th = th.ok_or_else(|| {
            Error::input(format!(
                "the short-bearing rig is stable from {lo:.0} to {hi:.0} r/min (or unstable from \
                 the start){}: no oil whirl to show",
                if film == Film::Soft {
                    ", even on the soft film c = g/ω₁²"
                } else {
                    ""
                }
            ))
        })?;
        let bg = match base.bearing[0].model {
            BearingModel::Short(g) => g,
            _ => unreachable!("every bearing was made short above"),
        };
        let base_model = Model::from_case(&base)?;
        let mut variants = Vec::new();
        let mut growth_note = Vec::new();
        for (s, f) in SPEED_FACTORS.iter().enumerate() {
            let speed = f * th.speed_rpm;
            // The synchronous orbit the whirl starts from, against the clearance.
            let a = semi_major(&base_model, self.main_disc, speed)?;
            let scale = if a > 0.0 {
                (self.whirl_orbit * bg.radial_clearance / a).min(1.0)
            } else {
                1.0
            };
            let mut case = base.clone();
            case.unbalance.iter_mut().for_each(|u| u.mr *= scale);
            let model = Model::from_case(&case)?;
            // Revolutions per e-folding of the whirl, Ω/(2πσ), from the linear model.
            let (sigma, _) = growth_rate(&model, speed)?;
            let per_efold = if sigma > 0.0 {
                speed / 60.0 / sigma
            } else {
                f64::INFINITY
            };
            let growth_revs = (self.growth_efolds * per_efold)
                .ceil()
                .min(MAX_GROWTH_REVS as f64);
            growth_note.push(format!(
                "{f} N_th: 1X orbit {:.2} c at the disc{}, σ = {sigma:.2}/s, {per_efold:.1} \
                 revolutions per e-folding, {} of growth",
                a / bg.radial_clearance,
                if scale < 1.0 {
                    format!(" (unbalance × {scale:.3} → {} c)", self.whirl_orbit)
                } else {
                    String::new()
                },
                growth_revs as usize
            ));
            let mut v = self.variant(
                FaultKind::OilWhirl,
                s + 1,
                format!("N = {f} N_th = {speed:.0} r/min"),
                case,
            );
            v.speed_rpm = speed;
            v.runup_rpm = (0.3 * self.n1_rpm, speed);
            v.transient_factor = 3;
            v.revs_factor = 2;
            v.lock_rpm = Some((60.0 * th.frequency_hz, 1.05 * self.n1_rpm));
            v.growth_revs = growth_revs as usize;
            variants.push(v);
        }
        let (efolds, orbit) = (self.growth_efolds, self.whirl_orbit);
        Ok(Template::Variants {
            how: format!(
                "{} short (Ocvirk, π-film) bearings at every bearing node (D = {:.1} mm, L = {:.1} \
                 mm, c = {:.1} µm, μ = {:.4} Pa·s at the first{}).{plain_note} The linearised \
                 model loses stability at N_th = {:.0} r/min = {:.2} N₁, in a forward mode at \
                 {:.2} Hz (whirl ratio {:.3} at onset). Severity: the speed, {} × N_th; the run-up \
                 goes from 0.3 N₁ to that speed and dwells there. The whirl grows from the start \
                 (the linear steady state) at the unstable mode's rate σ, so the steady run's \
                 transient and the run-up's dwell last {efolds} e-foldings (at most \
                 {MAX_GROWTH_REVS} revolutions), from a 1X orbit at the disc of at most \
                 {orbit} c (a larger one quenches it): {}. Expected: whirl at about 1/2X below 2 N₁ = {:.0} \
                 r/min; above it whip, locked to the first mode: between its frequency on the \
                 film at the onset and 1.05 N₁ (N₁ = {:.0} r/min = {:.2} Hz on the healthy \
                 supports).",
                match film {
                    Film::Own => "The case's",
                    Film::Plain => "Derived plain",
                    Film::Soft => "Derived soft-film",
                },
                bg.diameter * 1e3,
                bg.length * 1e3,
                bg.radial_clearance * 1e6,
                bg.viscosity,
                if film == Film::Own {
                    ""
                } else {
                    "; L/D = 0.5, μ for ε₀ = 0.3 under the weight at N₁"
                },
                th.speed_rpm,
                th.speed_rpm / self.n1_rpm,
                th.frequency_hz,
                th.whirl_ratio,
                SPEED_FACTORS.map(|f| f.to_string()).join(", "),
                growth_note.join("; "),
                2.0 * self.n1_rpm,
                self.n1_rpm,
                self.n1_rpm / 60.0,
            ),
            variants,
        })
    }
}
