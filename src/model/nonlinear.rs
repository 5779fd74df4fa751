//! The model's nonlinear parts: its `[[fault]]` entries as force elements, and the equations
//! with every element at a prescribed speed profile, for the implicit integrator.

use std::sync::Arc;

use super::case::Case;
use super::{Model, NodeDof};
use crate::error::{Error, Result};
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
            Ok(Arc::new(r.element(
                format!("rub at node {}", r.node),
                dofs,
                radius,
            )))
        }
        _ => Err(Error::input(format!(
            "faults of type \"{}\" are not built by this version",
            spec.type_name()
        ))),
    }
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
        let sys0 = self.system(0.0);
        let has_gyro = self.g.norm_max() > 0.0;
        let mut elements: Vec<Arc<dyn ForceElement>> = sys0
            .laws
            .into_iter()
            .map(|l| Arc::new(SwitchingElement::new(l)) as Arc<dyn ForceElement>)
            .collect();
        elements.extend(self.faults.iter().cloned());
        NonlinearSystem {
            m: sys0.m,
            c: sys0.d,
            k: sys0.k,
            gyro: has_gyro.then(|| self.g.clone()),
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
            f_const: sys0.f_const,
            elements,
        }
    }
}
