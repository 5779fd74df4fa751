//! Global matrices of a rotor model and its DOF map.
//!
//! DOF map (0-based global indices): shaft node `i` (1-based `i`) owns
//! `4(i−1) + {0: y, 1: z, 2: θy, 3: θz}`; pedestal `p` (in file order) owns `4N + p`, N the
//! number of shaft nodes. Equation of motion (seed Eq. 5, DESIGN.md):
//!
//! ```text
//! M ü + (C1 + C_b + Ω G) u̇ + (K_s + K_b + K_sup) u = F_unbalance(t) + F_gravity
//! ```
//!
//! with Rayleigh `C1 = α M_rotor + β K_shaft` built from the regime-independent shaft and disc
//! matrices only (so it does not switch with the looseness state), bearings `C_b, K_b`, and the
//! pedestal supports `K_sup` (linear, or a switching law handed to the solver).

use super::bearing::BearingModel;
use super::bearing_table::BearingTable;
use super::case::{
    Case, Direction, LoosenessForm, MaterialSpec, ShaftLayer, ShaftRow, SupportLawKind,
};
use super::element::{shaft_element, BeamSection, DiscProps};
use super::nonlinear_bearing::{nonlinear_bearing, NonlinearBearing};
use crate::error::{Error, Result};
use crate::fault::{Functional, Looseness, LoosenessModel};
use crate::solve::PiecewiseSystem;
use faer::{c64, Mat};

/// One of the four DOF of a shaft node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeDof {
    Y = 0,
    Z = 1,
    ThetaY = 2,
    ThetaZ = 3,
}

/// How a pedestal is tied to the base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Support {
    Linear { k: f64, c: f64 },
    Looseness(Looseness),
}

/// A pedestal mass and its support.
#[derive(Debug, Clone, PartialEq)]
pub struct Pedestal {
    pub name: String,
    /// Global DOF index of the pedestal.
    pub dof: usize,
    pub direction: Direction,
    pub mass: f64,
    pub support: Support,
}

/// A resolved unbalance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unbalance {
    /// 1-based node.
    pub node: usize,
    /// kg·m
    pub mr: f64,
    /// rad
    pub phase: f64,
}

/// Resolved Rayleigh coefficients and where they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rayleigh {
    /// 1/s
    pub alpha: f64,
    /// s
    pub beta: f64,
    /// The critical speeds and ratios they were fitted to, when fitted (r/min).
    pub fitted: Option<[f64; 4]>,
}

/// Which linear regime stands for a looseness support in linear analyses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearSupport {
    /// Pedestal on the base (`k_b, c_b`): the seed's "without regard to pedestal looseness".
    #[default]
    Contact,
    /// Pedestal held by the non-loosened bolts only (`k_b1, c_b1`).
    Bolts,
}

/// The assembled FE model.
#[derive(Debug, Clone)]
pub struct Model {
    pub name: String,
    /// Axial position of each shaft node (m), node 1 at x = 0.
    pub node_x: Vec<f64>,
    pub ndof: usize,
    /// Total mass matrix (shaft, discs, pedestals).
    pub m: Mat<f64>,
    /// Shaft and bearing stiffness (pedestal supports excluded).
    pub k: Mat<f64>,
    /// Bearing damping.
    pub c_bearing: Mat<f64>,
    /// Rayleigh damping `α M_rotor + β K_shaft`.
    pub c_rayleigh: Mat<f64>,
    /// Gyroscopic matrix per unit spin (N·m·s per rad/s).
    pub g: Mat<f64>,
    pub pedestals: Vec<Pedestal>,
    pub unbalances: Vec<Unbalance>,
    /// 1-based nodes with a disc, and their properties.
    pub discs: Vec<(usize, DiscProps)>,
    /// 1-based bearing nodes.
    pub bearing_nodes: Vec<usize>,
    /// g (m/s²) when gravity is on.
    pub gravity: Option<f64>,
    pub rayleigh: Rayleigh,
    /// Speed-dependent bearings (`[[bearing_table]]`), evaluated at each analysis' speed.
    pub bearing_tables: Vec<BearingTable>,
    /// The nonlinear `[[bearing]]` entries (short oil film, clearance), in file order; their
    /// elements are also the first entries of [`Model::faults`].
    pub nonlinear_bearings: Vec<NonlinearBearing>,
    /// The nonlinear bearings' and the `[[fault]]` entries' force elements (not in the linear
    /// matrices; the implicit integrator runs them, [`Model::nonlinear_system`]).
    pub faults: Vec<std::sync::Arc<dyn crate::fault::ForceElement>>,
    /// The flexible stators of the rub entries: two DOFs each, numbered from [`Model::ndof`]
    /// on (they are in the nonlinear system only, [`Model::nonlinear_system`]; uncoupled
    /// from the rotor without contact, they are not part of the linear matrices).
    pub stators: Vec<crate::fault::rub::Stator>,
    m_rotor: Mat<f64>,
    k_shaft: Mat<f64>,
}

fn add_block<const R: usize>(a: &mut Mat<f64>, dofs: &[usize; R], blk: &[[f64; R]; R], f: f64) {
    for i in 0..R {
        for j in 0..R {
            a[(dofs[i], dofs[j])] += f * blk[i][j];
        }
    }
}

impl Model {
    /// Number of shaft nodes.
    pub fn n_nodes(&self) -> usize {
        self.node_x.len()
    }

    /// Global index of a DOF of a 1-based shaft node.
    pub fn dof(&self, node: usize, d: NodeDof) -> usize {
        4 * (node - 1) + d as usize
    }

    /// Global index of a translational direction at a 1-based node.
    pub fn dir_dof(&self, node: usize, dir: Direction) -> usize {
        match dir {
            Direction::Y => self.dof(node, NodeDof::Y),
            Direction::Z => self.dof(node, NodeDof::Z),
        }
    }

    /// The model of a case with the Rayleigh damping `rayleigh` (`C1 = α M_rotor + β K_shaft`).
    /// The case should have been validated ([`crate::model::load`]); this still refuses what it
    /// cannot build, without panicking. [`Model::from_case`] (in [`crate::linear`], since it may
    /// need the model's critical speeds) resolves the case's `[damping]` and calls this.
    pub fn with_rayleigh(
        case: &Case,
        rayleigh: impl FnOnce(&Model) -> Result<Rayleigh>,
    ) -> Result<Model> {
        let mut model = assemble(case)?;
        model.stators = super::nonlinear::stators_of(case, &model);
        let faults = super::nonlinear::build_faults(case, &model)?;
        model.faults.extend(faults);
        model.rayleigh = rayleigh(&model)?;
        model.c_rayleigh = rayleigh_matrix(&model, model.rayleigh.alpha, model.rayleigh.beta);
        Ok(model)
    }

    /// `C1 = α M_rotor + β K_shaft`.
    pub fn rayleigh_matrix(&self, alpha: f64, beta: f64) -> Mat<f64> {
        rayleigh_matrix(self, alpha, beta)
    }

    /// Damping and stiffness of the linearised model at spin `omega` (rad/s), supports in the
    /// chosen regime: `(D, K) = (C1 + C_b + C_sup + Ω G, K + K_sup)`, nonlinear bearings by
    /// their linear coefficients at `omega` ([`crate::model::nonlinear_bearing`]).
    ///
    /// # Panics
    /// When a short bearing's static equilibrium at `omega` fails; use
    /// [`Model::try_linear_matrices`] for models with short bearings.
    pub fn linear_matrices(&self, omega: f64, sup: LinearSupport) -> (Mat<f64>, Mat<f64>) {
        self.try_linear_matrices(omega, sup)
            .unwrap_or_else(|e| panic!("linear matrices at {omega} rad/s: {e}"))
    }

    /// [`Model::linear_matrices`], failing when a short bearing's static equilibrium at
    /// `omega` cannot be found.
    pub fn try_linear_matrices(
        &self,
        omega: f64,
        sup: LinearSupport,
    ) -> Result<(Mat<f64>, Mat<f64>)> {
        let mut d = &self.c_rayleigh + &self.c_bearing + omega * &self.g;
        let mut k = self.k.clone();
        for t in &self.bearing_tables {
            t.add_to(omega, &mut k, &mut d);
        }
        self.add_nonlinear_bearings(omega, &mut d, &mut k)?;
        for p in &self.pedestals {
            let (kk, cc) = match (p.support, sup) {
                (Support::Linear { k, c }, _) => (k, c),
                (Support::Looseness(l), LinearSupport::Contact) => (l.kb, l.cb),
                (Support::Looseness(l), LinearSupport::Bolts) => (l.kb1, l.cb1),
            };
            k[(p.dof, p.dof)] += kk;
            d[(p.dof, p.dof)] += cc;
        }
        Ok((d, k))
    }

    /// Complex amplitude of the unbalance load at spin `omega`: `F = Re(f e^{iΩt})` with
    /// `f_y = m r Ω² e^{iφ}`, `f_z = −i m r Ω² e^{iφ}` (so `F_z = m r Ω² sin(Ωt + φ)`).
    pub fn unbalance_force(&self, omega: f64) -> Vec<c64> {
        let mut f = vec![c64::new(0.0, 0.0); self.ndof];
        for u in &self.unbalances {
            let a = u.mr * omega * omega;
            let e = c64::new(u.phase.cos(), u.phase.sin()) * a;
            f[self.dof(u.node, NodeDof::Y)] += e;
            f[self.dof(u.node, NodeDof::Z)] += c64::new(0.0, -1.0) * e;
        }
        f
    }

    /// Gravity load `−g M e_y` (e_y: unit vertical translation of every node and vertical
    /// pedestal), zero when gravity is off.
    pub fn gravity_force(&self) -> Vec<f64> {
        let mut f = vec![0.0; self.ndof];
        let Some(g) = self.gravity else { return f };
        let mut ey = vec![0.0; self.ndof];
        for node in 1..=self.n_nodes() {
            ey[self.dof(node, NodeDof::Y)] = 1.0;
        }
        for p in &self.pedestals {
            if p.direction == Direction::Y {
                ey[p.dof] = 1.0;
            }
        }
        for (i, fi) in f.iter_mut().enumerate() {
            *fi = -g * (0..self.ndof).map(|j| self.m[(i, j)] * ey[j]).sum::<f64>();
        }
        f
    }

    /// The nonlinear system at spin `omega` (rad/s): linear supports in the matrices,
    /// looseness supports as switching laws on their pedestal DOF.
    pub fn system(&self, omega: f64) -> PiecewiseSystem {
        let mut d = &self.c_rayleigh + &self.c_bearing + omega * &self.g;
        let mut k = self.k.clone();
        for t in &self.bearing_tables {
            t.add_to(omega, &mut k, &mut d);
        }
        let mut laws = Vec::new();
        for p in &self.pedestals {
            match p.support {
                Support::Linear { k: kk, c } => {
                    k[(p.dof, p.dof)] += kk;
                    d[(p.dof, p.dof)] += c;
                }
                Support::Looseness(l) => laws.push(l.law(
                    format!("pedestal \"{}\" support", p.name),
                    Functional::dof(p.dof),
                )),
            }
        }
        PiecewiseSystem {
            m: self.m.clone(),
            d,
            k,
            laws,
            omega,
            f_harmonic: self.unbalance_force(omega),
            f_const: self.gravity_force(),
        }
    }

    /// The 1-based node of a disc or bearing named in messages, for labels.
    pub fn describe_node(&self, node: usize) -> String {
        if self.discs.iter().any(|(n, _)| *n == node) {
            format!("node {node} (disc)")
        } else if self.bearing_nodes.contains(&node) {
            format!("node {node} (journal)")
        } else {
            format!("node {node}")
        }
    }
}

fn assemble(case: &Case) -> Result<Model> {
    let n_el: usize = case.shaft.iter().map(|r| r.n).sum();
    if n_el == 0 {
        return Err(Error::input("the case has no shaft elements"));
    }
    let n_nodes = n_el + 1;
    let ndof = 4 * n_nodes + case.pedestals_len();
    let mut m = Mat::<f64>::zeros(ndof, ndof);
    let mut k = Mat::<f64>::zeros(ndof, ndof);
    let mut g = Mat::<f64>::zeros(ndof, ndof);
    let mut node_x = vec![0.0];
    let material = |name: &str| {
        case.material
            .iter()
            .find(|mt| mt.name == name)
            .ok_or_else(|| Error::input(format!("unknown material \"{name}\"")))
    };

    let mut node = 0usize; // 0-based left node of the next element
    for row in &case.shaft {
        let mat = material(&row.material)?;
        // A layered row: every layer is its own element on the same nodes (ROSS sums the
        // matrices of shaft elements sharing an element number), so each keeps its own shear
        // parameter Φ; one equivalent section could not (Φ enters the matrices non-linearly).
        let mut els = vec![shaft_element(&beam_section(row, mat))];
        for layer in &row.layer {
            let sec = layer_section(row, layer, material(&layer.material)?);
            els.push(shaft_element(&sec));
        }
        for _ in 0..row.n {
            let dofs: [usize; 8] = std::array::from_fn(|i| 4 * node + i);
            for el in &els {
                add_block(&mut m, &dofs, &el.m, 1.0);
                add_block(&mut k, &dofs, &el.k, 1.0);
                add_block(&mut g, &dofs, &el.g, 1.0);
            }
            node += 1;
            node_x.push(node_x[node - 1] + row.length);
        }
    }
    let k_shaft = k.clone();

    let check_node = |n: usize, what: &str| {
        if n == 0 || n > n_nodes {
            Err(Error::input(format!(
                "{what} node {n} is out of range 1..={n_nodes}"
            )))
        } else {
            Ok(n)
        }
    };

    let mut discs = Vec::new();
    for d in &case.disc {
        let n = check_node(d.node, "disc")?;
        let props = match (d.mass, d.od, d.width) {
            (Some(mass), _, _) => DiscProps {
                mass,
                id: d.id_inertia.unwrap_or(0.0),
                ip: d.ip_inertia.unwrap_or(0.0),
            },
            (None, Some(od), Some(w)) => {
                let name = d.material.as_deref().ok_or_else(|| {
                    Error::input(format!("disc at node {n}: geometry needs a material"))
                })?;
                DiscProps::from_geometry(od, d.id.unwrap_or(0.0), w, material(name)?.rho)
            }
            _ => {
                return Err(Error::input(format!(
                    "disc at node {n}: give mass (and Id, Ip) or od, width and material"
                )))
            }
        };
        let (dm, dg) = props.matrices();
        let dofs: [usize; 4] = std::array::from_fn(|i| 4 * (n - 1) + i);
        add_block(&mut m, &dofs, &dm, 1.0);
        add_block(&mut g, &dofs, &dg, 1.0);
        discs.push((n, props));
    }
    let m_rotor = m.clone();

    let mut pedestals = Vec::new();
    for (p, spec) in case.pedestal.iter().enumerate() {
        let dof = 4 * n_nodes + p;
        let [direction] = spec.dofs[..] else {
            return Err(Error::input(format!(
                "pedestal \"{}\": exactly one DOF (\"y\" or \"z\") is supported",
                spec.name
            )));
        };
        m[(dof, dof)] += spec.mass;
        let s = &spec.support;
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| {
                Error::input(format!("pedestal \"{}\": support needs `{key}`", spec.name))
            })
        };
        let support = match s.law {
            SupportLawKind::Linear => Support::Linear {
                k: need(s.k, "k")?,
                c: s.c.unwrap_or(0.0),
            },
            SupportLawKind::Looseness => {
                let model = match s.model.unwrap_or(LoosenessForm::Simplified) {
                    LoosenessForm::Simplified => LoosenessModel::Simplified,
                    LoosenessForm::Full => LoosenessModel::Full,
                };
                let full = model == LoosenessModel::Full;
                Support::Looseness(Looseness {
                    model,
                    kb: need(s.kb, "kb")?,
                    cb: need(s.cb, "cb")?,
                    kb1: need(s.kb1, "kb1")?,
                    cb1: need(s.cb1, "cb1")?,
                    kb2: if full {
                        need(s.kb2, "kb2")?
                    } else {
                        s.kb2.unwrap_or(0.0)
                    },
                    cb2: if full {
                        need(s.cb2, "cb2")?
                    } else {
                        s.cb2.unwrap_or(0.0)
                    },
                    clearance: need(s.clearance, "clearance")?,
                })
            }
        };
        pedestals.push(Pedestal {
            name: spec.name.clone(),
            dof,
            direction,
            mass: spec.mass,
            support,
        });
    }

    let mut c_bearing = Mat::<f64>::zeros(ndof, ndof);
    let mut bearing_nodes = Vec::new();
    let mut nonlinear_bearings = Vec::new();
    for b in &case.bearing {
        let n = check_node(b.node, "bearing")?;
        bearing_nodes.push(n);
        // Relative displacement r = L u: shaft (y, z) minus the pedestal's DOF where it has one.
        let mut l: [Vec<(usize, f64)>; 2] =
            [vec![(4 * (n - 1), 1.0)], vec![(4 * (n - 1) + 1, 1.0)]];
        if b.to != "ground" {
            let p = pedestals.iter().find(|p| p.name == b.to).ok_or_else(|| {
                Error::input(format!(
                    "bearing at node {n}: unknown pedestal \"{}\"",
                    b.to
                ))
            })?;
            let row = match p.direction {
                Direction::Y => 0,
                Direction::Z => 1,
            };
            l[row].push((p.dof, -1.0));
        }
        let coefficients = match &b.model {
            BearingModel::Linear(c) => c,
            _ => {
                nonlinear_bearings.push(nonlinear_bearing(b, n, &l)?);
                continue;
            }
        };
        let kb = coefficients.k();
        let cb = coefficients.c();
        for a in 0..2 {
            for bb in 0..2 {
                for &(i, li) in &l[a] {
                    for &(j, lj) in &l[bb] {
                        k[(i, j)] += li * kb[a][bb] * lj;
                        c_bearing[(i, j)] += li * cb[a][bb] * lj;
                    }
                }
            }
        }
    }

    let mut bearing_tables = Vec::new();
    for t in &case.bearing_table {
        let n = check_node(t.node, "bearing_table")?;
        bearing_nodes.push(n);
        bearing_tables.push(BearingTable::new(t, 4 * (n - 1)));
    }

    let unbalances = case
        .unbalance
        .iter()
        .map(|u| {
            Ok(Unbalance {
                node: check_node(u.node, "unbalance")?,
                mr: u.mr,
                phase: u.phase_deg.to_radians(),
            })
        })
        .collect::<Result<Vec<_>>>()?;

    let gravity = case.gravity.as_ref().filter(|g| g.enabled).map(|g| g.g);

    Ok(Model {
        name: case.name.clone().unwrap_or_else(|| "rotor".into()),
        node_x,
        ndof,
        c_rayleigh: Mat::zeros(ndof, ndof),
        m,
        k,
        c_bearing,
        g,
        pedestals,
        unbalances,
        discs,
        bearing_nodes,
        gravity,
        bearing_tables,
        faults: nonlinear_bearings
            .iter()
            .map(NonlinearBearing::element)
            .collect(),
        nonlinear_bearings,
        stators: Vec::new(),
        rayleigh: Rayleigh {
            alpha: 0.0,
            beta: 0.0,
            fitted: None,
        },
        m_rotor,
        k_shaft,
    })
}

/// The section of the elements of shaft row `row` in material `mat` (`G = E/(2(1+ν))` unless
/// given).
pub(crate) fn beam_section(row: &ShaftRow, mat: &MaterialSpec) -> BeamSection {
    BeamSection {
        length: row.length,
        od: row.od,
        id: row.id,
        e: mat.e,
        g: mat.g.unwrap_or(mat.e / (2.0 * (1.0 + mat.nu))),
        rho: mat.rho,
        nu: mat.nu,
        shear: row.shear,
        rotary_inertia: row.rotary_inertia,
        gyroscopic: row.gyroscopic,
    }
}

/// The section of one layer of a layered row: the layer's diameters and material over the
/// row's length and switches.
pub(crate) fn layer_section(row: &ShaftRow, layer: &ShaftLayer, mat: &MaterialSpec) -> BeamSection {
    BeamSection {
        od: layer.od,
        id: layer.id,
        ..beam_section(row, mat)
    }
}

fn rayleigh_matrix(model: &Model, alpha: f64, beta: f64) -> Mat<f64> {
    alpha * &model.m_rotor + beta * &model.k_shaft
}

/// Rayleigh coefficients from modal damping ratios `ξ1, ξ2` at the critical speeds `n1, n2`
/// (r/min), the corrected seed Eq. 7 (DESIGN.md):
///
/// ```text
/// α = (π/15) n1 n2 (ξ1 n2 − ξ2 n1) / (n2² − n1²),   β = (60/π) (ξ2 n2 − ξ1 n1) / (n2² − n1²)
/// ```
///
/// i.e. the textbook `α = 2ω1ω2(ξ1ω2 − ξ2ω1)/(ω2² − ω1²)`, `β = 2(ξ2ω2 − ξ1ω1)/(ω2² − ω1²)` with
/// `ω = πn/30`. The seed prints the two constants swapped (60/π on α, π/15 on β).
pub fn rayleigh_coefficients(n1: f64, n2: f64, xi1: f64, xi2: f64) -> (f64, f64) {
    use std::f64::consts::PI;
    let den = n2 * n2 - n1 * n1;
    let alpha = PI / 15.0 * n1 * n2 * (xi1 * n2 - xi2 * n1) / den;
    let beta = 60.0 / PI * (xi2 * n2 - xi1 * n1) / den;
    (alpha, beta)
}
