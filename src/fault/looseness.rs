//! The piecewise-affine switching laws (pedestal looseness, [`SwitchingLaw`]) as force
//! elements, so that the same case runs on the exact propagator and on the implicit integrator.
//!
//! In regime `r` the law exerts `f = −w (k_r s + c_r ṡ + f0_r)` with `s = wᵀu` (see
//! [`crate::fault::law`]); its Jacobians are `−k_r w wᵀ` and `−c_r w wᵀ`. Regime `r` holds for
//! `τ_r ≤ s < τ_{r+1}`; its event functions are `g_0 = s − τ_r` (leaving downward, to `r − 1`)
//! and `g_1 = τ_{r+1} − s` (leaving upward, to `r + 1`).

use super::force::{ForceElement, ForceInput, ForceOutput};
use super::SwitchingLaw;

/// A [`SwitchingLaw`] read through the [`ForceElement`] contract.
#[derive(Debug, Clone)]
pub struct SwitchingElement {
    law: SwitchingLaw,
    dofs: Vec<usize>,
    /// Coefficient of each DOF in `s = wᵀu` (same order as `dofs`).
    w: Vec<f64>,
}

impl SwitchingElement {
    /// Wrap a law; repeated DOFs in its functional are merged.
    pub fn new(law: SwitchingLaw) -> Self {
        let mut dofs: Vec<usize> = Vec::new();
        let mut w: Vec<f64> = Vec::new();
        for &(i, c) in &law.functional.terms {
            match dofs.iter().position(|&d| d == i) {
                Some(p) => w[p] += c,
                None => {
                    dofs.push(i);
                    w.push(c);
                }
            }
        }
        SwitchingElement { law, dofs, w }
    }

    /// The wrapped law.
    pub fn law(&self) -> &SwitchingLaw {
        &self.law
    }

    fn s(&self, x: &ForceInput) -> (f64, f64) {
        let s = self.w.iter().zip(x.q).map(|(w, q)| w * q).sum();
        let sd = self.w.iter().zip(x.qd).map(|(w, q)| w * q).sum();
        (s, sd)
    }
}

impl ForceElement for SwitchingElement {
    fn name(&self) -> &str {
        &self.law.name
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn initial_mode(&self, x: &ForceInput) -> usize {
        let (s, sd) = self.s(x);
        self.law.regime_at(s, sd)
    }

    fn eval(&self, mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        let r = self.law.regimes[mode];
        let (s, sd) = self.s(x);
        let force = r.k * s + r.c * sd + r.f0;
        let m = self.dofs.len();
        for i in 0..m {
            out.f[i] -= self.w[i] * force;
            for j in 0..m {
                out.dfdq[i * m + j] -= r.k * self.w[i] * self.w[j];
                out.dfdqd[i * m + j] -= r.c * self.w[i] * self.w[j];
            }
        }
    }

    fn n_events(&self) -> usize {
        2
    }

    fn events(&self, mode: usize, x: &ForceInput, g: &mut [f64]) {
        let (s, _) = self.s(x);
        let th = &self.law.thresholds;
        g[0] = if mode > 0 {
            s - th[mode - 1]
        } else {
            f64::INFINITY
        };
        g[1] = if mode < th.len() {
            th[mode] - s
        } else {
            f64::INFINITY
        };
    }

    fn next_mode(&self, mode: usize, event: usize, _x: &ForceInput) -> usize {
        if event == 0 {
            mode - 1
        } else {
            mode + 1
        }
    }

    fn piecewise_affine(&self) -> bool {
        true
    }

    fn switching_law(&self) -> Option<&SwitchingLaw> {
        Some(&self.law)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fault::{Functional, Looseness, LoosenessModel};

    fn element() -> SwitchingElement {
        let l = Looseness {
            model: LoosenessModel::Full,
            kb: 2e8,
            cb: 200.0,
            kb1: 2e4,
            cb1: 125.0,
            kb2: 1e6,
            cb2: 50.0,
            clearance: 1e-3,
        };
        SwitchingElement::new(l.law("test", Functional::dof(3)))
    }

    /// The element's force equals the law's in every regime, and its Jacobian is the
    /// finite-difference derivative of that force.
    #[test]
    fn force_and_jacobian_match_the_law() {
        let e = element();
        for &(s, sd) in &[(-1e-5, 0.1), (5e-4, -0.2), (2e-3, 0.3)] {
            let q = [s];
            let qd = [sd];
            let x = ForceInput {
                t: 0.0,
                phi: 0.0,
                omega: 0.0,
                q: &q,
                qd: &qd,
            };
            let mode = e.initial_mode(&x);
            let (mut f, mut jq, mut jv) = ([0.0], [0.0], [0.0]);
            e.eval(
                mode,
                &x,
                &mut ForceOutput {
                    f: &mut f,
                    dfdq: &mut jq,
                    dfdqd: &mut jv,
                },
            );
            assert_eq!(f[0], -e.law().force(s, sd));
            let r = e.law().regimes[mode];
            assert_eq!((jq[0], jv[0]), (-r.k, -r.c));
            let mut g = [0.0; 2];
            e.events(mode, &x, &mut g);
            assert!(g.iter().all(|&v| v > 0.0), "events positive inside: {g:?}");
        }
    }
}
