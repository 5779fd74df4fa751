//! The model's nonlinear parts: its `[[fault]]` entries as force elements, and the equations
//! with every element at a prescribed speed profile, for the implicit integrator.

use std::sync::Arc;

use super::case::Case;
use super::element::{plane_matrices, BeamSection};
use super::{Model, NodeDof};
use crate::error::{Error, Result};
use crate::fault::crack::{compliance, CrackElement, CrackSpec};
use crate::fault::misalignment::{MisalignmentElement, MisalignmentKind, MisalignmentSpec};
use crate::fault::rub::Stator;
use crate::fault::{FaultSpec, ForceElement, SwitchingElement};
use crate::solve::implicit::{NonlinearSystem, UnbalanceLoad};
use crate::solve::speed::SpeedProfile;

/// The force element of each `[[fault]]` entry of `case`, in file order.
pub(crate) fn build_faults(case: &Case, model: &Model) -> Result<Vec<Arc<dyn ForceElement>>> {
    case.fault
        .iter()
        .enumerate()
        .map(|(i, f)| {
            build_fault(f, case, model).map_err(|e| match e {
                Error::Input(m) => Error::input(format!("fault[{i}] ({}): {m}", f.type_name())),
                other => other,
            })
        })
        .collect()
}

fn build_fault(spec: &FaultSpec, case: &Case, model: &Model) -> Result<Arc<dyn ForceElement>> {
    match spec {
        FaultSpec::Rub(r) => {
            if r.node == 0 || r.node > model.n_nodes() {
                return Err(Error::input(format!(
                    "node {} is not a shaft node (1..={})",
                    r.node,
                    model.n_nodes()
                )));
            }
            let radius = r.contact_radius(case).ok_or_else(|| {
                Error::input(format!(
                    "no contact radius at node {}: give `radius` (the disc there has no `od`)",
                    r.node
                ))
            })?;
            let dofs = [model.dof(r.node, NodeDof::Y), model.dof(r.node, NodeDof::Z)];
            let stator = model
                .stators
                .iter()
                .find(|s| std::ptr::eq(&case.fault[s.fault], spec))
                .map(|s| s.dofs);
            Ok(Arc::new(r.element(
                format!("rub at node {}", r.node),
                dofs,
                stator,
                radius,
            )))
        }
        FaultSpec::Crack(c) => Ok(Arc::new(build_crack(c, case, model)?)),
        FaultSpec::Misalignment(m) => Ok(Arc::new(build_misalignment(m, model)?)),
    }
}

/// The flexible stators of the case's rub entries, their DOFs numbered from `model.ndof` on in
/// fault order (two each).
pub(crate) fn stators_of(case: &Case, model: &Model) -> Vec<Stator> {
    let mut next = model.ndof;
    let mut out = Vec::new();
    for (i, f) in case.fault.iter().enumerate() {
        let FaultSpec::Rub(r) = f else { continue };
        let Some((mass, stiffness, damping)) = r.stator() else {
            continue;
        };
        out.push(Stator {
            fault: i,
            node: r.node,
            dofs: [next, next + 1],
            mass,
            stiffness,
            damping,
        });
        next += 2;
    }
    out
}

/// The section of 1-based shaft element `element` of `case` (the same rows as the assembly).
fn shaft_section(case: &Case, element: usize) -> Result<BeamSection> {
    let mut first = 1;
    for row in &case.shaft {
        if element < first + row.n {
            let mat = case
                .material
                .iter()
                .find(|m| m.name == row.material)
                .ok_or_else(|| Error::input(format!("unknown material \"{}\"", row.material)))?;
            return Ok(super::assembly::beam_section(row, mat));
        }
        first += row.n;
    }
    Err(Error::input(format!(
        "element {element} is out of range 1..={}",
        first - 1
    )))
}

/// A crack: the element's plane bending stiffness `k₄` (src/model/element.rs), the loss
/// ratios (given, or from the depth by the strip method on the element's own section), and
/// the crack angle relative to the first unbalance.
fn build_crack(c: &CrackSpec, case: &Case, model: &Model) -> Result<CrackElement> {
    let sec = shaft_section(case, c.element)?;
    let losses = match (c.depth, c.dk_xi, c.dk_eta) {
        (Some(d), None, None) => {
            if sec.id > 0.0 {
                return Err(Error::input(format!(
                    "`depth` needs a solid section (the strip-method compliance), but element \
                     {} is hollow (id = {} m); give `dk_xi` and `dk_eta`",
                    c.element, sec.id
                )));
            }
            compliance::loss_ratios(d, sec.od, sec.length, sec.nu)
        }
        (None, Some(x), Some(e)) => (x, e),
        _ => {
            return Err(Error::input(
                "give the crack by `depth` or by both `dk_xi` and `dk_eta`",
            ))
        }
    };
    let beta = model.unbalances.first().map_or(0.0, |u| u.phase);
    Ok(CrackElement::new(
        format!("crack on element {}", c.element),
        4 * (c.element - 1),
        plane_matrices(&sec).k,
        losses,
        c.law,
        c.breathing,
        beta + c.angle_deg.to_radians(),
    ))
}

/// A misaligned coupling at its node (angular stiffness 0 for a parallel misalignment).
fn build_misalignment(m: &MisalignmentSpec, model: &Model) -> Result<MisalignmentElement> {
    if m.node == 0 || m.node > model.n_nodes() {
        return Err(Error::input(format!(
            "node {} is out of range 1..={}",
            m.node,
            model.n_nodes()
        )));
    }
    let (offset, tilt) = match m.kind {
        MisalignmentKind::Parallel => (m.offset, 0.0),
        MisalignmentKind::Angular => (0.0, m.angle_deg.to_radians()),
        MisalignmentKind::Combined => (m.offset, m.angle_deg.to_radians()),
    };
    Ok(MisalignmentElement::new(
        format!("misaligned coupling at node {}", m.node),
        model.dof(m.node, NodeDof::Y),
        (m.coupling_stiffness, m.angular_stiffness.unwrap_or(0.0)),
        (offset, tilt, m.direction_deg.to_radians()),
    ))
}

impl Model {
    /// True when the model has force elements beyond the pedestal switching laws, so that only
    /// the implicit integrator runs it.
    pub fn has_faults(&self) -> bool {
        !self.faults.is_empty()
    }

    /// The model's equations at the speed profile `speed`: fixed damping (Rayleigh, bearings,
    /// linear supports), `Ω(t)·G`, unbalance with its centripetal and angular-acceleration
    /// terms, gravity, the looseness laws and the faults as force elements.
    pub fn nonlinear_system(&self, speed: SpeedProfile) -> NonlinearSystem {
        // At constant speed the matrices are those of that speed (`Ω G` in the damping, the
        // speed-dependent bearings at Ω); otherwise `Ω(t) G` is applied by the integrator and
        // the bearing tables are at rest ([`crate::runup::run_runup`] refuses them).
        let constant = speed.is_constant().then(|| speed.omega(0.0));
        let sys0 = self.system(constant.unwrap_or(0.0));
        let has_gyro = constant.is_none() && self.g.norm_max() > 0.0;
        let mut elements: Vec<Arc<dyn ForceElement>> = sys0
            .laws
            .into_iter()
            .map(|l| Arc::new(SwitchingElement::new(l)) as Arc<dyn ForceElement>)
            .collect();
        elements.extend(self.faults.iter().cloned());
        let (m, c, k, f_const) = self.with_stators(sys0.m, sys0.d, sys0.k, sys0.f_const);
        NonlinearSystem {
            m,
            c,
            k,
            gyro: has_gyro.then(|| {
                let z = faer::Mat::zeros(0, 0);
                self.with_stators(self.g.clone(), z.clone(), z, Vec::new())
                    .0
            }),
            speed,
            unbalances: self
                .unbalances
                .iter()
                .map(|u| UnbalanceLoad {
                    dof_y: self.dof(u.node, NodeDof::Y),
                    dof_z: self.dof(u.node, NodeDof::Z),
                    mr: u.mr,
                    phase: u.phase,
                })
                .collect(),
            harmonic: None,
            f_const,
            elements,
        }
    }

    /// Number of DOFs of the nonlinear system: the linear model's and two per flexible
    /// stator.
    pub fn ndof_with_stators(&self) -> usize {
        self.ndof + 2 * self.stators.len()
    }

    /// `(M, C, K, f)` of the linear model extended by the flexible stators' blocks
    /// (`m_s`, `c_s`, `k_s` on each stator DOF; no load: gravity is carried by the stator's
    /// mounting, [`Stator`]).
    pub(crate) fn with_stators(
        &self,
        m: faer::Mat<f64>,
        c: faer::Mat<f64>,
        k: faer::Mat<f64>,
        f: Vec<f64>,
    ) -> (faer::Mat<f64>, faer::Mat<f64>, faer::Mat<f64>, Vec<f64>) {
        if self.stators.is_empty() {
            return (m, c, k, f);
        }
        let n = self.ndof_with_stators();
        let grow = |a: &faer::Mat<f64>| {
            faer::Mat::from_fn(n, n, |i, j| {
                if i < a.nrows() && j < a.ncols() {
                    a[(i, j)]
                } else {
                    0.0
                }
            })
        };
        let (mut m, mut c, mut k) = (grow(&m), grow(&c), grow(&k));
        for s in &self.stators {
            for &d in &s.dofs {
                m[(d, d)] += s.mass;
                c[(d, d)] += s.damping;
                k[(d, d)] += s.stiffness;
            }
        }
        let mut f = f;
        f.resize(n, 0.0);
        (m, c, k, f)
    }

    /// A state `[u; v]` of the linear model (length `2·ndof`) with the flexible stators at
    /// rest appended to `u` and `v` (length `2·`[`Model::ndof_with_stators`]).
    pub(crate) fn state_with_stators(&self, x: Vec<f64>) -> Vec<f64> {
        let (n, s) = (self.ndof, self.ndof_with_stators());
        if n == s || x.len() != 2 * n {
            return x;
        }
        let mut out = vec![0.0; 2 * s];
        out[..n].copy_from_slice(&x[..n]);
        out[s..s + n].copy_from_slice(&x[n..]);
        out
    }
}
