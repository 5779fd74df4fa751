//! Piecewise-affine switching laws.
//!
//! A law acts through a linear functional `s = wᵀu` of the global displacement vector (for the
//! pedestal looseness, `s = y_p`, the pedestal's vertical displacement). The real line of `s` is
//! cut by ascending thresholds `τ_1 < … < τ_m` into `m + 1` regimes; in regime `r` the connection
//! exerts the generalised force
//!
//! ```text
//! f = −w (k_r s + c_r ṡ + f0_r)
//! ```
//!
//! on the structure, i.e. it adds `k_r w wᵀ` to the stiffness, `c_r w wᵀ` to the damping and
//! `−f0_r w` to the load. Regime `r` holds for `τ_r ≤ s < τ_{r+1}` (with `τ_0 = −∞`,
//! `τ_{m+1} = +∞`); on a threshold the regime is chosen by the sign of `ṡ` (see
//! [`SwitchingLaw::regime_at`]).

/// A sparse linear functional `s = Σ coeff·u[dof]` of the global displacement vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Functional {
    /// `(global DOF index, coefficient)` pairs.
    pub terms: Vec<(usize, f64)>,
}

impl Functional {
    /// The functional picking one DOF, `s = u[dof]`.
    pub fn dof(dof: usize) -> Self {
        Functional {
            terms: vec![(dof, 1.0)],
        }
    }
    /// Evaluate `wᵀu`.
    pub fn eval(&self, u: &[f64]) -> f64 {
        self.terms.iter().map(|&(i, c)| c * u[i]).sum()
    }
    /// Dense coefficient vector `w` of length `n`.
    pub fn dense(&self, n: usize) -> Vec<f64> {
        let mut w = vec![0.0; n];
        for &(i, c) in &self.terms {
            w[i] += c;
        }
        w
    }
}

/// Stiffness, damping and force offset of one regime: `k s + c ṡ + f0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Regime {
    /// N/m
    pub k: f64,
    /// N·s/m
    pub c: f64,
    /// N, the constant part of the restoring force in this regime.
    pub f0: f64,
}

/// A piecewise-affine connection switching on `s = wᵀu`.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchingLaw {
    /// Human-readable name (used in messages), e.g. `pedestal "right" support`.
    pub name: String,
    pub functional: Functional,
    /// Ascending, finite thresholds (m).
    pub thresholds: Vec<f64>,
    /// `thresholds.len() + 1` regimes, from `s → −∞` upward.
    pub regimes: Vec<Regime>,
}

impl SwitchingLaw {
    /// Number of regimes.
    pub fn n_regimes(&self) -> usize {
        self.regimes.len()
    }

    /// Regime index for the value `s` and rate `sd`. Strictly inside an interval the answer is
    /// that interval; exactly on a threshold the regime the motion is entering (by the sign of
    /// `sd`; `sd = 0` takes the upper one, matching the closed intervals of the seed's Eq. 3).
    pub fn regime_at(&self, s: f64, sd: f64) -> usize {
        let mut r = 0;
        for (i, &tau) in self.thresholds.iter().enumerate() {
            if s > tau || (s == tau && sd >= 0.0) {
                r = i + 1;
            }
        }
        r
    }

    /// The restoring force `k_r s + c_r ṡ + f0_r` in the regime holding at `(s, sd)`.
    pub fn force(&self, s: f64, sd: f64) -> f64 {
        let r = &self.regimes[self.regime_at(s, sd)];
        r.k * s + r.c * sd + r.f0
    }
}

/// Which form of the seed's looseness law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoosenessModel {
    /// Eq. 3/4: `k_b1, c_b1` for `0 ≤ y_p ≤ δ1`, `k_b, c_b` elsewhere. The restoring force
    /// `k_br·y_p` is continuous at 0 but jumps by `(k_b − k_b1)·δ1` at `y_p = δ1`.
    Simplified,
    /// Eq. 2: above δ1 the force is `(k_b1 + k_b2)·y_p − k_b2·δ1` (continuous, piecewise affine),
    /// with damping `c_b1 + c_b2` (loosened and non-loosened bolts act in parallel).
    Full,
}

/// Parameters of the pedestal looseness law (Ma et al. 2013, Eqs. 2–4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Looseness {
    pub model: LoosenessModel,
    /// Base stiffness and damping (contact, `y_p < 0`).
    pub kb: f64,
    pub cb: f64,
    /// Non-loosened bolts (`0 ≤ y_p ≤ δ1`).
    pub kb1: f64,
    pub cb1: f64,
    /// Loosened bolts (full model only, `y_p > δ1`).
    pub kb2: f64,
    pub cb2: f64,
    /// Clearance δ1 (m); `f64::INFINITY` when it is never reached.
    pub clearance: f64,
}

impl Looseness {
    /// The switching law acting on `s = wᵀu` (normally the pedestal DOF).
    pub fn law(&self, name: impl Into<String>, functional: Functional) -> SwitchingLaw {
        let contact = Regime {
            k: self.kb,
            c: self.cb,
            f0: 0.0,
        };
        let bolts = Regime {
            k: self.kb1,
            c: self.cb1,
            f0: 0.0,
        };
        let (thresholds, regimes) = if self.clearance.is_infinite() {
            (vec![0.0], vec![contact, bolts])
        } else {
            let above = match self.model {
                LoosenessModel::Simplified => contact,
                LoosenessModel::Full => Regime {
                    k: self.kb1 + self.kb2,
                    c: self.cb1 + self.cb2,
                    f0: -self.kb2 * self.clearance,
                },
            };
            (vec![0.0, self.clearance], vec![contact, bolts, above])
        };
        SwitchingLaw {
            name: name.into(),
            functional,
            thresholds,
            regimes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loose(model: LoosenessModel, clearance: f64) -> SwitchingLaw {
        Looseness {
            model,
            kb: 2e8,
            cb: 200.0,
            kb1: 2e4,
            cb1: 125.0,
            kb2: 1e6,
            cb2: 50.0,
            clearance,
        }
        .law("test", Functional::dof(0))
    }

    #[test]
    fn simplified_regimes_and_jump_at_clearance() {
        let l = loose(LoosenessModel::Simplified, 1e-3);
        assert_eq!(l.regime_at(-1e-6, 0.0), 0);
        assert_eq!(l.regime_at(0.0, 1.0), 1);
        assert_eq!(l.regime_at(0.0, -1.0), 0);
        assert_eq!(l.regime_at(5e-4, 0.0), 1);
        assert_eq!(l.regime_at(2e-3, 0.0), 2);
        // Literal Eq. 3: the force jumps by (kb − kb1)·δ1 at δ1.
        let below = l.force(1e-3 - 1e-15, 0.0);
        let above = l.force(1e-3 + 1e-15, 0.0);
        assert!(((above - below) - (2e8 - 2e4) * 1e-3).abs() < 1e-3);
    }

    #[test]
    fn full_law_is_continuous() {
        let l = loose(LoosenessModel::Full, 1e-3);
        for &tau in &l.thresholds {
            let a = l.force(tau - 1e-15, 0.0);
            let b = l.force(tau + 1e-15, 0.0);
            assert!((a - b).abs() < 1e-6, "jump at {tau}: {a} vs {b}");
        }
    }

    #[test]
    fn infinite_clearance_has_two_regimes() {
        let l = loose(LoosenessModel::Simplified, f64::INFINITY);
        assert_eq!(l.n_regimes(), 2);
        assert_eq!(l.regime_at(1.0, 0.0), 1);
    }
}
