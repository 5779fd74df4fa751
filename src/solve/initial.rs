//! Initial states.

use super::PiecewiseSystem;
use crate::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// How a run starts.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Initial {
    /// Static equilibrium of the constant loads, at rest (see [`static_equilibrium`]). Default.
    #[default]
    Equilibrium,
    /// `u = 0`, `v = 0`.
    Zero,
    /// The steady state at t = 0 of the linear system of the equilibrium's regime: static
    /// equilibrium plus the harmonic response `Re(U)`, `Re(iΩU)`. Starts the motion already
    /// moving, which avoids starting at rest exactly on a threshold (gravity off: the pedestal
    /// equilibrium is the kink `y_p = 0` itself).
    LinearSteadyState,
    /// Given displacement and velocity (each of length n).
    Given { u: Vec<f64>, v: Vec<f64> },
}

/// The static equilibrium `K_r u = f_r` of the constant loads, in a regime consistent with its
/// own solution (`regime_at(u, 0) = r`). Regimes are tried in the order of
/// [`PiecewiseSystem::regime_combinations`]; the first consistent one is returned with its
/// regimes. A regime whose `K_r` is singular with the load not in its range (e.g. gravity on a
/// free pedestal) has no equilibrium and is skipped. Fails with [`Error::Numerical`] when no
/// regime is consistent.
pub fn static_equilibrium(sys: &PiecewiseSystem) -> Result<(Vec<f64>, Vec<usize>)> {
    let n = sys.n();
    let mut reasons = Vec::new();
    for r in sys.regime_combinations() {
        let (_, k, f) = sys.regime_matrices(&r);
        let fm = Mat::<f64>::from_fn(n, 1, |i, _| f[i]);
        let sol = k.full_piv_lu().solve(&fm);
        let u: Vec<f64> = (0..n).map(|i| sol[(i, 0)]).collect();
        // Residual relative to the sizes of the terms.
        let mut res = 0.0f64;
        let mut scale = 0.0f64;
        for i in 0..n {
            let mut ri = -f[i];
            for j in 0..n {
                ri += k[(i, j)] * u[j];
                scale = scale.max((k[(i, j)] * u[j]).abs());
            }
            res = res.max(ri.abs());
            scale = scale.max(f[i].abs());
        }
        if !u.iter().all(|x| x.is_finite()) || res > 1e-9 * scale.max(f64::MIN_POSITIVE) {
            reasons.push(format!(
                "{r:?}: no bounded equilibrium (K_r singular for this load)"
            ));
            continue;
        }
        let got = sys.regime_at(&u, &vec![0.0; n]);
        if got == r {
            return Ok((u, r));
        }
        reasons.push(format!("{r:?}: its solution lies in regime {got:?}"));
    }
    Err(Error::numerical(format!(
        "no static equilibrium consistent with its regime: {}",
        reasons.join("; ")
    )))
}

/// The state `[u; v]` (length 2n) of `initial`.
pub fn initial_state(sys: &PiecewiseSystem, initial: &Initial) -> Result<Vec<f64>> {
    let n = sys.n();
    match initial {
        Initial::Zero => Ok(vec![0.0; 2 * n]),
        Initial::Equilibrium => {
            let (mut u, _) = static_equilibrium(sys)?;
            u.resize(2 * n, 0.0);
            Ok(u)
        }
        Initial::LinearSteadyState => {
            let (u, r) = static_equilibrium(sys)?;
            let (d, k, _) = sys.regime_matrices(&r);
            let uh = super::modal::harmonic_amplitude(
                &sys.m,
                &d,
                &k,
                sys.omega,
                &sys.f_harmonic,
                &format!("regime {r:?}"),
            )?;
            let mut x: Vec<f64> = u.iter().zip(&uh).map(|(a, h)| a + h.re).collect();
            x.extend(uh.iter().map(|h| -sys.omega * h.im));
            Ok(x)
        }
        Initial::Given { u, v } => {
            if u.len() != n || v.len() != n {
                return Err(Error::input(format!(
                    "given initial state: u and v must have length {n} (got {} and {})",
                    u.len(),
                    v.len()
                )));
            }
            let mut x = u.clone();
            x.extend_from_slice(v);
            Ok(x)
        }
    }
}
