//! The nonlinear `[[bearing]]` models of a model (short oil film, clearance): their force
//! elements, and the linear coefficients that stand for them in the linear analyses.
//!
//! **Linear analyses.** A short bearing is a speed-dependent linear bearing there, like a
//! `[[bearing_table]]`: at spin Ω its eight coefficients are the film's tangent
//! `K = −∂F/∂r`, `C = −∂F/∂ṙ` at the static equilibrium of the whole model at Ω
//! ([`Model::equilibrium`]); at Ω = 0 (no film stiffness) at the centred journal. A clearance
//! bearing stands in the linear analyses for its coefficients beyond the gap (the linear
//! bearing it becomes in contact), which is the regime the amplitudes of interest reach; its
//! free regime has no linear counterpart (zero stiffness).

use std::sync::Arc;

use super::bearing::{BearingModel, BearingSpec, Coefficients, ShortGeometry};
use super::Model;
use crate::error::{Error, Result};
use crate::fault::journal::{Journal, Law2};
use crate::fault::{ClearanceBearing, ForceElement, ShortBearing};

/// One nonlinear bearing of a model.
#[derive(Debug, Clone)]
pub struct NonlinearBearing {
    /// 1-based journal node.
    pub node: usize,
    pub kind: NonlinearKind,
}

/// The law of a [`NonlinearBearing`].
#[derive(Debug, Clone)]
pub enum NonlinearKind {
    Short(Arc<ShortBearing>),
    Clearance(Arc<ClearanceBearing>),
}

/// The element of `b` at node `n` with the relative-displacement map `l` of the assembly
/// (`l[a]`: the DOFs and signs of component `a` of `r`).
pub(crate) fn nonlinear_bearing(
    b: &BearingSpec,
    n: usize,
    l: &[Vec<(usize, f64)>; 2],
) -> Result<NonlinearBearing> {
    let pedestal = l
        .iter()
        .enumerate()
        .find_map(|(a, terms)| terms.get(1).map(|&(p, _)| (p, a)));
    let journal = Journal::new(l[0][0].0, l[1][0].0, pedestal);
    let name = format!("{} bearing at node {n}", b.model_name());
    let kind = match b.model {
        BearingModel::Short(g) => {
            NonlinearKind::Short(Arc::new(ShortBearing::new(name, g, journal)))
        }
        BearingModel::Clearance {
            radial_clearance,
            coefficients,
        } => NonlinearKind::Clearance(Arc::new(ClearanceBearing::new(
            name,
            coefficients,
            radial_clearance,
            journal,
        ))),
        BearingModel::Linear(_) => {
            return Err(Error::input(format!(
                "bearing at node {n}: a linear bearing is not a nonlinear element"
            )))
        }
    };
    Ok(NonlinearBearing { node: n, kind })
}

impl NonlinearBearing {
    /// The force element.
    pub fn element(&self) -> Arc<dyn ForceElement> {
        match &self.kind {
            NonlinearKind::Short(s) => s.clone(),
            NonlinearKind::Clearance(c) => c.clone(),
        }
    }

    pub fn journal(&self) -> &Journal {
        match &self.kind {
            NonlinearKind::Short(s) => &s.journal,
            NonlinearKind::Clearance(c) => &c.journal,
        }
    }

    /// The short bearing's geometry, if it is one.
    pub fn short(&self) -> Option<&ShortGeometry> {
        match &self.kind {
            NonlinearKind::Short(s) => Some(&s.geometry),
            NonlinearKind::Clearance(_) => None,
        }
    }

    /// Relative journal displacement `r` and velocity `ṙ` in the global state `(u, v)`.
    pub fn relative(&self, u: &[f64], v: &[f64]) -> ([f64; 2], [f64; 2]) {
        let j = self.journal();
        let mut r = [0.0; 2];
        let mut rv = [0.0; 2];
        for (col, &d) in j.l.iter().zip(&j.dofs) {
            for a in 0..2 {
                r[a] += col[a] * u[d];
                rv[a] += col[a] * v[d];
            }
        }
        (r, rv)
    }

    /// The law (force on the journal and Jacobians) at `(r, ṙ)` and spin `omega`, the
    /// clearance bearing in the mode its position gives.
    pub fn law(&self, r: [f64; 2], v: [f64; 2], omega: f64) -> Law2 {
        match &self.kind {
            NonlinearKind::Short(s) => {
                crate::fault::bearing_short::short_force(&s.geometry, r, v, omega)
            }
            NonlinearKind::Clearance(c) => {
                let delta = c.radial_clearance;
                let contact = delta == 0.0 || r[0].hypot(r[1]) > delta;
                crate::fault::bearing_clearance::clearance_force(
                    &c.coefficients,
                    delta,
                    contact,
                    r,
                    v,
                )
            }
        }
    }

    /// Tangent coefficients `K = −∂F/∂r`, `C = −∂F/∂ṙ` at a static position `r`.
    pub fn tangent(&self, r: [f64; 2], omega: f64) -> Coefficients {
        let law = self.law(r, [0.0; 2], omega);
        let neg = |m: [[f64; 2]; 2]| m.map(|row| row.map(|x| -x));
        Coefficients::from_matrices(neg(law.dr), neg(law.dv))
    }

    /// The coefficients standing for the bearing in a linear analysis at `omega` given the
    /// static position `r` (module documentation).
    pub fn linear_coefficients(&self, r: [f64; 2], omega: f64) -> Coefficients {
        match &self.kind {
            NonlinearKind::Short(_) => self.tangent(if omega > 0.0 { r } else { [0.0; 2] }, omega),
            NonlinearKind::Clearance(c) => c.coefficients,
        }
    }
}

impl Model {
    /// True when some bearing's linear coefficients depend on the speed (bearing tables, short
    /// oil-film bearings), so that linear analyses rebuild their matrices at each speed.
    pub fn has_speed_dependent_bearings(&self) -> bool {
        !self.bearing_tables.is_empty()
            || self.nonlinear_bearings.iter().any(|b| b.short().is_some())
    }

    /// Adds the linear coefficients of the nonlinear bearings at spin `omega` to `(d, k)`:
    /// short bearings linearised at the static equilibrium at `omega` (none needed at
    /// `omega ≤ 0`), clearance bearings with their coefficients beyond the gap.
    pub(crate) fn add_nonlinear_bearings(
        &self,
        omega: f64,
        d: &mut faer::Mat<f64>,
        k: &mut faer::Mat<f64>,
    ) -> Result<()> {
        if self.nonlinear_bearings.is_empty() {
            return Ok(());
        }
        let needs_equilibrium =
            omega > 0.0 && self.nonlinear_bearings.iter().any(|b| b.short().is_some());
        let u = if needs_equilibrium {
            self.equilibrium(omega)?.u
        } else {
            vec![0.0; self.ndof]
        };
        let zero = vec![0.0; self.ndof];
        for b in &self.nonlinear_bearings {
            let (r, _) = b.relative(&u, &zero);
            let co = b.linear_coefficients(r, omega);
            let (kb, cb) = (co.k(), co.c());
            let j = b.journal();
            for (ci, &i) in j.l.iter().zip(&j.dofs) {
                for (cj, &jj) in j.l.iter().zip(&j.dofs) {
                    for a in 0..2 {
                        for bb in 0..2 {
                            k[(i, jj)] += ci[a] * kb[a][bb] * cj[bb];
                            d[(i, jj)] += ci[a] * cb[a][bb] * cj[bb];
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
