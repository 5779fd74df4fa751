//! The solver's input: a second-order, piecewise-affine system under harmonic and constant load.
//!
//! ```text
//! M ü + D_r u̇ + K_r u = f_c − Σ_l w_l f0_{l,r} + Re(f_h e^{iΩt})
//! D_r = D + Σ_l c_{l,r} w_l w_lᵀ,   K_r = K + Σ_l k_{l,r} w_l w_lᵀ
//! ```
//!
//! where `r` is the vector of current regimes, one per [`SwitchingLaw`] `l`. `D` already holds
//! Rayleigh, bearing and gyroscopic (`Ω G`) damping at the run's speed. This type knows nothing of
//! rotors: the FE model builds it ([`crate::model::Model::system`]), tests build small ones.

use crate::fault::SwitchingLaw;
use faer::{c64, Mat};

/// A piecewise-affine mechanical system at one forcing frequency.
#[derive(Debug, Clone)]
pub struct PiecewiseSystem {
    /// Mass matrix (n×n, symmetric positive definite).
    pub m: Mat<f64>,
    /// Regime-independent damping, including `Ω G` (n×n, not symmetric in general).
    pub d: Mat<f64>,
    /// Regime-independent stiffness (n×n; may be singular, e.g. a free pedestal).
    pub k: Mat<f64>,
    /// The switching connections.
    pub laws: Vec<SwitchingLaw>,
    /// Forcing frequency Ω (rad/s); the harmonic load is `Re(f_h e^{iΩt})`.
    pub omega: f64,
    /// Complex amplitude of the harmonic load (N), length n.
    pub f_harmonic: Vec<c64>,
    /// Constant load (gravity, preload), length n.
    pub f_const: Vec<f64>,
}

impl PiecewiseSystem {
    /// Number of displacement DOF.
    pub fn n(&self) -> usize {
        self.m.nrows()
    }

    /// Every combination of regimes, in a fixed order (the last law varies fastest).
    pub fn regime_combinations(&self) -> Vec<Vec<usize>> {
        let mut out = vec![vec![]];
        for law in &self.laws {
            let mut next = Vec::new();
            for prefix in &out {
                for r in 0..law.n_regimes() {
                    let mut p = prefix.clone();
                    p.push(r);
                    next.push(p);
                }
            }
            out = next;
        }
        out
    }

    /// The linear system holding in the regimes `regime`: `(D_r, K_r, f_r)` with `f_r` the
    /// constant load including the laws' offsets.
    pub fn regime_matrices(&self, regime: &[usize]) -> (Mat<f64>, Mat<f64>, Vec<f64>) {
        let mut d = self.d.clone();
        let mut k = self.k.clone();
        let mut f = self.f_const.clone();
        for (law, &r) in self.laws.iter().zip(regime) {
            let reg = law.regimes[r];
            for &(i, wi) in &law.functional.terms {
                f[i] -= wi * reg.f0;
                for &(j, wj) in &law.functional.terms {
                    d[(i, j)] += reg.c * wi * wj;
                    k[(i, j)] += reg.k * wi * wj;
                }
            }
        }
        (d, k, f)
    }

    /// The regimes holding at displacement `u` and velocity `v`.
    pub fn regime_at(&self, u: &[f64], v: &[f64]) -> Vec<usize> {
        self.laws
            .iter()
            .map(|l| l.regime_at(l.functional.eval(u), l.functional.eval(v)))
            .collect()
    }
}
