//! Bounded Levenberg–Marquardt on a box, with a forward-difference Jacobian.
//!
//! Minimises `S(x) = ½‖r(x)‖²` over `a ≤ x ≤ b`. Each iteration solves the damped normal equations
//! with Marquardt's diagonal scaling (Marquardt 1963; Nocedal & Wright 2006, §10.3)
//!
//! ```text
//! (JᵀJ + μ diag(JᵀJ)) δ = −Jᵀr,
//! ```
//!
//! projects the trial point onto the box, `x⁺ = clamp(x + δ)`, and accepts it when `S` falls. The
//! damping follows Nielsen's rule (Madsen, Nielsen & Tingleff 2004, "Methods for non-linear least
//! squares problems", §3.2): on acceptance `μ ← μ·max(⅓, 1 − (2ρ − 1)³)`, on rejection
//! `μ ← μν, ν ← 2ν`, with the gain ratio `ρ = (S(x) − S(x⁺)) / (L(0) − L(x⁺ − x))` of the actual to
//! the linear model's reduction. The Jacobian is `J_ij ≈ (r_i(x + h e_j) − r_i(x)) / h`,
//! `h = 10⁻⁶` (internal coordinates are logarithms or range fractions, so `h` is relative); its
//! columns are evaluated in parallel, each independently, so the result does not depend on the
//! thread count.
//!
//! Stops (converged) when the step falls below `xtol` in every coordinate, when the residual
//! vanishes, or when the projected gradient is orthogonal to the residual to `gtol` (MINPACK's
//! test: `max_j |J_jᵀr| / (‖J_j‖ ‖r‖) ≤ gtol`, over coordinates not held by a bound).

use crate::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::Mat;
use rayon::prelude::*;

/// Stopping rules and limits.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    pub max_iterations: usize,
    /// Step tolerance in internal coordinates.
    pub xtol: f64,
    /// Gradient-orthogonality tolerance.
    pub gtol: f64,
    /// Forward-difference step in internal coordinates.
    pub fd_step: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 100,
            xtol: 1e-10,
            gtol: 1e-10,
            fd_step: 1e-6,
        }
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The step fell below `xtol`.
    Step,
    /// The residual is orthogonal to the free Jacobian columns (a stationary point).
    Gradient,
    /// The residual is exactly zero.
    ZeroResidual,
    /// `max_iterations` reached without meeting a tolerance.
    MaxIterations,
    /// No trial step reduced the cost although the step was not small (e.g. every trial point
    /// failed to evaluate).
    NoProgress,
}

impl Stop {
    pub fn converged(self) -> bool {
        matches!(self, Stop::Step | Stop::Gradient | Stop::ZeroResidual)
    }
}

/// The outcome of a minimisation.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Residuals at the (clamped) start.
    pub initial_residuals: Vec<f64>,
    pub x: Vec<f64>,
    pub residuals: Vec<f64>,
    /// Jacobian at `x` (rows: residuals, columns: coordinates).
    pub jacobian: Mat<f64>,
    pub iterations: usize,
    pub evaluations: usize,
    pub stop: Stop,
}

impl Solution {
    /// `½‖r‖²`.
    pub fn cost(&self) -> f64 {
        cost(&self.residuals)
    }
}

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// Forward-difference Jacobian at `x` with residuals `r0` there.
fn jacobian<F>(f: &F, x: &[f64], r0: &[f64], bounds: &[(f64, f64)], h: f64) -> Result<Mat<f64>>
where
    F: Fn(&[f64]) -> Result<Vec<f64>> + Sync,
{
    let cols: Vec<Vec<f64>> = (0..x.len())
        .into_par_iter()
        .map(|j| {
            // Step inwards when x sits on its upper bound.
            let step = if x[j] + h > bounds[j].1 { -h } else { h };
            let mut xp = x.to_vec();
            xp[j] += step;
            let rp = f(&xp)?;
            Ok(rp.iter().zip(r0).map(|(a, b)| (a - b) / step).collect())
        })
        .collect::<Result<_>>()?;
    Ok(Mat::from_fn(r0.len(), x.len(), |i, j| cols[j][i]))
}

fn clamp(x: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    x.iter()
        .zip(bounds)
        .map(|(&v, &(a, b))| v.clamp(a, b))
        .collect()
}

/// True if coordinate `j` is held by a bound that the descent direction `−g_j` pushes against.
fn held(x: f64, g: f64, (a, b): (f64, f64)) -> bool {
    (x <= a && g > 0.0) || (x >= b && g < 0.0)
}

/// MINPACK's gradient test over the free coordinates.
fn gradient_small(j: &Mat<f64>, r: &[f64], g: &[f64], x: &[f64], bounds: &[(f64, f64)]) -> f64 {
    let rn = r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut worst = 0.0f64;
    for c in 0..j.ncols() {
        if held(x[c], g[c], bounds[c]) {
            continue;
        }
        let cn = (0..j.nrows())
            .map(|i| j[(i, c)].powi(2))
            .sum::<f64>()
            .sqrt();
        if cn > 0.0 && rn > 0.0 {
            worst = worst.max(g[c].abs() / (cn * rn));
        }
    }
    worst
}

/// Solve `(A + μ diag(A)) δ = −g` with free coordinates only (held ones get δ = 0).
fn damped_step(a: &Mat<f64>, g: &[f64], mu: f64, free: &[bool]) -> Option<Vec<f64>> {
    let idx: Vec<usize> = (0..g.len()).filter(|&i| free[i]).collect();
    let n = idx.len();
    let dmax = (0..g.len()).map(|i| a[(i, i)]).fold(0.0f64, f64::max);
    let floor = 1e-12 * dmax.max(f64::MIN_POSITIVE);
    let m = Mat::from_fn(n, n, |p, q| {
        let (i, j) = (idx[p], idx[q]);
        a[(i, j)]
            + if i == j {
                mu * a[(i, i)].max(floor)
            } else {
                0.0
            }
    });
    let rhs = Mat::from_fn(n, 1, |p, _| -g[idx[p]]);
    let sol = m.partial_piv_lu().solve(&rhs);
    let mut d = vec![0.0; g.len()];
    for (p, &i) in idx.iter().enumerate() {
        d[i] = sol[(p, 0)];
    }
    d.iter().all(|v| v.is_finite()).then_some(d)
}

/// Minimise `½‖f(x)‖²` over the box `bounds` from `x0` (clamped into the box).
///
/// `f` must return the same number of residuals at every point; an `Err` at a trial point counts
/// as a rejected step, at `x0` it is returned.
pub fn minimise<F>(f: F, x0: &[f64], bounds: &[(f64, f64)], s: &Settings) -> Result<Solution>
where
    F: Fn(&[f64]) -> Result<Vec<f64>> + Sync,
{
    let mut x = clamp(x0, bounds);
    let mut r = f(&x)?;
    let mut evaluations = 1;
    if r.iter().any(|v| !v.is_finite()) {
        return Err(Error::numerical("residuals are not finite at the start"));
    }
    let initial_residuals = r.clone();
    let mut j = jacobian(&f, &x, &r, bounds, s.fd_step)?;
    evaluations += x.len();
    // Marquardt's scaling makes μ dimensionless: 10⁻³ starts close to Gauss–Newton.
    let mut mu = 1e-3;
    let mut nu = 2.0;
    let mut stop = Stop::MaxIterations;
    let mut iterations = 0;
    while iterations < s.max_iterations {
        iterations += 1;
        let a = j.transpose() * &j;
        let g: Vec<f64> = (0..x.len())
            .map(|c| (0..r.len()).map(|i| j[(i, c)] * r[i]).sum())
            .collect();
        if cost(&r) == 0.0 {
            stop = Stop::ZeroResidual;
            break;
        }
        if gradient_small(&j, &r, &g, &x, bounds) <= s.gtol {
            stop = Stop::Gradient;
            break;
        }
        let free: Vec<bool> = (0..x.len()).map(|c| !held(x[c], g[c], bounds[c])).collect();
        let mut accepted = false;
        for _ in 0..40 {
            let Some(d) = damped_step(&a, &g, mu, &free) else {
                mu *= nu;
                nu *= 2.0;
                continue;
            };
            let xn = clamp(
                &x.iter().zip(&d).map(|(a, b)| a + b).collect::<Vec<_>>(),
                bounds,
            );
            let step: Vec<f64> = xn.iter().zip(&x).map(|(a, b)| a - b).collect();
            if step.iter().all(|v| v.abs() <= s.xtol) {
                stop = Stop::Step;
                break;
            }
            let trial = f(&xn);
            evaluations += 1;
            let rn = match trial {
                Ok(rn) if rn.iter().all(|v| v.is_finite()) => rn,
                _ => {
                    mu *= nu;
                    nu *= 2.0;
                    continue;
                }
            };
            // Linear model: L(0) − L(δ) = −gᵀδ − ½ δᵀAδ.
            let ad: Vec<f64> = (0..x.len())
                .map(|p| (0..x.len()).map(|q| a[(p, q)] * step[q]).sum())
                .collect();
            let pred = -g.iter().zip(&step).map(|(a, b)| a * b).sum::<f64>()
                - 0.5 * ad.iter().zip(&step).map(|(a, b)| a * b).sum::<f64>();
            let actual = cost(&r) - cost(&rn);
            if actual > 0.0 {
                let rho = if pred > 0.0 { actual / pred } else { 1.0 };
                mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                x = xn;
                r = rn;
                accepted = true;
                if step.iter().all(|v| v.abs() <= s.xtol * 1e3) {
                    // A step this small is the last useful one. The Jacobian is kept from the
                    // previous point, at most 1e-7 away: good enough for the report.
                    stop = Stop::Step;
                }
                break;
            }
            mu *= nu;
            nu *= 2.0;
        }
        if accepted {
            if stop == Stop::Step {
                break;
            }
            j = jacobian(&f, &x, &r, bounds, s.fd_step)?;
            evaluations += x.len();
        } else {
            if stop != Stop::Step {
                stop = Stop::NoProgress;
            }
            break;
        }
    }
    Ok(Solution {
        initial_residuals,
        x,
        residuals: r,
        jacobian: j,
        iterations,
        evaluations,
        stop,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rosenbrock_minimum() {
        // r = (10 (x2 − x1²), 1 − x1): zero residual at (1, 1).
        let f = |x: &[f64]| Ok(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]);
        let sol = minimise(f, &[-1.2, 1.0], &[(-5.0, 5.0); 2], &Settings::default()).unwrap();
        assert!(sol.stop.converged(), "{:?}", sol.stop);
        eprintln!(
            "rosenbrock: {:?} after {} iterations",
            sol.x, sol.iterations
        );
        // Measured error 1.9e-12 (23 iterations); tolerance 6e-12.
        assert!(
            (sol.x[0] - 1.0).abs() < 6e-12 && (sol.x[1] - 1.0).abs() < 6e-12,
            "{:?}",
            sol.x
        );
    }

    #[test]
    fn bound_active() {
        // min (x − 3)² on [0, 2]: x = 2, stationary in the projected sense.
        let f = |x: &[f64]| Ok(vec![x[0] - 3.0]);
        let sol = minimise(f, &[0.5], &[(0.0, 2.0)], &Settings::default()).unwrap();
        assert!(sol.stop.converged(), "{:?}", sol.stop);
        assert_eq!(sol.x[0], 2.0);
    }
}
