//! Natural-parameter continuation of a branch of periodic orbits, with stability along the
//! branch and bifurcations located by bisection.
//!
//! The family `p ↦ PiecewiseSystem` is any closure (forcing frequency, amplitude, a stiffness
//! ratio, a clearance …). From a converged orbit at `p_j`, the next parameter is
//! `p_{j+1} = p_j + h` and the orbit there is found by [`crate::analysis::shooting`] started from a
//! predictor: the previous orbit (zeroth order) or, from the second point on, the secant
//! `x_j + (x_j − x_{j−1})(p_{j+1} − p_j)/(p_j − p_{j−1})` (Seydel 2010, §4.4; Allgower & Georg,
//! *Introduction to Numerical Continuation Methods*, 2003, ch. 2).
//!
//! # Step control
//! A step is accepted when shooting converges and the corrector moved the orbit by at most
//! [`ContinuationOptions::max_correction`] of its size (a guard against jumping to another
//! branch). On acceptance the step grows by [`ContinuationOptions::grow`] (up to `max_step`) if
//! shooting needed at most `easy_iterations` Newton steps; on failure it is halved, and the run
//! stops when it falls below `min_step` (repeated failures), at the end of the range, or after
//! `max_points`.
//!
//! Natural-parameter continuation cannot pass a **cyclic fold** (the branch turns back in `p`,
//! `Φ − I` becomes singular): it stops just before it, with the leading multiplier approaching
//! +1, reported as [`StopReason::Failed`] with `near_fold = true`. Pseudo-arclength continuation
//! around folds is not implemented. A **grazing** orbit (a switch with `ṡ → 0`) also stops the
//! branch: the monodromy is unbounded there and the branch usually ends in a grazing
//! bifurcation.
//!
//! # Bifurcations
//! Between consecutive accepted points the number of multipliers outside the unit circle
//! (`|μ| > 1`) is compared. If it changed, the crossing is bracketed and bisected on `p`
//! (shooting at the midpoint from the interpolated orbit) until the bracket is shorter than
//! [`ContinuationOptions::locate_tol`]. The crossing multiplier is the one outside the circle
//! on the unstable end of the final bracket with modulus nearest 1; its type comes from
//! [`classify_multipliers`] applied to it (and its conjugate) projected onto the circle: `+1`
//! cyclic fold, `−1` period doubling, complex pair Neimark–Sacker.

use super::floquet::{classify_multipliers, Bifurcation, FloquetOptions};
use super::shooting::{Shooter, Shooting, ShootingFailure, ShootingOptions};
use crate::error::{Error, Result};
use crate::solve::PiecewiseSystem;
use faer::c64;

/// Options of [`continue_branch`]; build with [`ContinuationOptions::new`].
#[derive(Debug, Clone)]
pub struct ContinuationOptions {
    /// First parameter value (the start state must be near the orbit there).
    pub p_start: f64,
    /// Last parameter value (either side of `p_start`).
    pub p_end: f64,
    /// First step `|Δp|`. Default `|p_end − p_start| / 50`.
    pub step: f64,
    /// Smallest step before the run stops. Default `|p_end − p_start| · 10⁻⁶`.
    pub min_step: f64,
    /// Largest step. Default `|p_end − p_start| / 20`.
    pub max_step: f64,
    /// Step growth factor after an easy point. Default 1.5.
    pub grow: f64,
    /// Newton steps at most for a point to count as easy. Default 3.
    pub easy_iterations: usize,
    /// Largest corrector move `‖x − x_pred‖_Ω / size`. Default 0.25.
    pub max_correction: f64,
    /// Use the secant predictor (else the previous orbit). Default true.
    pub secant: bool,
    /// Most branch points. Default 1000.
    pub max_points: usize,
    /// Bifurcations are located to a bracket of this width in `p`. Default
    /// `|p_end − p_start| · 10⁻⁶`.
    pub locate_tol: f64,
    /// Shooting options at every point.
    pub shooting: ShootingOptions,
}

impl ContinuationOptions {
    /// Defaults scaled to the range `[p_start, p_end]`.
    pub fn new(p_start: f64, p_end: f64) -> Self {
        let range = (p_end - p_start).abs();
        ContinuationOptions {
            p_start,
            p_end,
            step: range / 50.0,
            min_step: range * 1e-6,
            max_step: range / 20.0,
            grow: 1.5,
            easy_iterations: 3,
            max_correction: 0.25,
            secant: true,
            max_points: 1000,
            locate_tol: range * 1e-6,
            shooting: ShootingOptions::default(),
        }
    }
}

/// One orbit of the branch.
#[derive(Debug, Clone)]
pub struct BranchPoint {
    /// Parameter.
    pub p: f64,
    /// Orbit state `[u; v]` at `t₀`.
    pub state: Vec<f64>,
    /// Multipliers by decreasing modulus.
    pub multipliers: Vec<c64>,
    /// All `|μ| < 1`.
    pub stable: bool,
    /// Largest `|μ|`.
    pub max_modulus: f64,
    /// Multipliers with `|μ| ≥ 1` (or not finite).
    pub n_unstable: usize,
    /// Newton steps shooting took.
    pub iterations: usize,
    /// Relative residual.
    pub residual: f64,
    /// Orbit size (m).
    pub size: f64,
    /// Switches per period.
    pub switches: usize,
    /// Smallest relative crossing speed at a switch ([`Shooting::min_crossing_speed`]).
    pub min_crossing_speed: f64,
}

impl BranchPoint {
    fn from_shooting(p: f64, s: &Shooting) -> Self {
        BranchPoint {
            p,
            state: s.state.clone(),
            multipliers: s.multipliers.clone(),
            stable: s.classification.stable,
            max_modulus: s.classification.max_modulus,
            n_unstable: n_outside(&s.multipliers),
            iterations: s.iterations,
            residual: s.residual,
            size: s.size,
            switches: s.switches,
            min_crossing_speed: s.min_crossing_speed,
        }
    }
}

/// `|μ| ≥ 1` or not finite.
fn outside(m: &c64) -> bool {
    m.norm().partial_cmp(&1.0) != Some(std::cmp::Ordering::Less)
}

fn n_outside(mu: &[c64]) -> usize {
    mu.iter().filter(|m| outside(m)).count()
}

/// A located loss (or gain) of stability between two branch points.
#[derive(Debug, Clone)]
pub struct BranchBifurcation {
    /// Best estimate of the critical parameter (midpoint of the final bracket).
    pub p: f64,
    /// Final bracket `(before, after)` in the direction of continuation.
    pub bracket: (f64, f64),
    /// The bracket is narrower than [`ContinuationOptions::locate_tol`] (false if shooting
    /// failed during the bisection; the bracket is then the last one reached).
    pub located: bool,
    /// Type of the crossing.
    pub kind: Bifurcation,
    /// The crossing multiplier on the unstable end of the bracket.
    pub multiplier: c64,
    /// Stability just before and just after (in the direction of continuation).
    pub stable_before: bool,
    pub stable_after: bool,
    /// The orbit at the bracket end nearest the critical point on the unstable side.
    pub orbit: BranchPoint,
}

/// Why the continuation stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// Reached `p_end`.
    End,
    /// `max_points` reached.
    MaxPoints,
    /// The step fell below `min_step` after failures at `p_last + h`.
    Failed {
        /// Last accepted parameter.
        p_last: f64,
        /// Why the last attempt failed.
        reason: String,
        /// The last point's leading multiplier is real and within 0.1 of +1 (a cyclic fold,
        /// where natural-parameter continuation turns back).
        near_fold: bool,
    },
    /// Shooting did not converge at `p_start`.
    StartFailed(ShootingFailure),
}

/// A continued branch.
#[derive(Debug, Clone)]
pub struct Branch {
    /// Accepted points, in the order of continuation.
    pub points: Vec<BranchPoint>,
    /// Located stability changes, in the order of continuation.
    pub bifurcations: Vec<BranchBifurcation>,
    /// Why it stopped.
    pub stop: StopReason,
}

/// A stretch of the branch with one stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchSegment {
    pub p_from: f64,
    pub p_to: f64,
    pub stable: bool,
}

impl Branch {
    /// Stable and unstable parts, split at the located bifurcations (at a point's own `p` where
    /// stability changed without a located bifurcation).
    pub fn segments(&self) -> Vec<BranchSegment> {
        let mut out: Vec<BranchSegment> = Vec::new();
        let mut bif = self.bifurcations.iter().peekable();
        for w in self.points.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if out.is_empty() {
                out.push(BranchSegment {
                    p_from: a.p,
                    p_to: a.p,
                    stable: a.stable,
                });
            }
            if a.stable != b.stable {
                let pc = match bif.peek() {
                    Some(bb) if between(bb.p, a.p, b.p) => {
                        let pc = bb.p;
                        bif.next();
                        pc
                    }
                    _ => b.p,
                };
                out.last_mut().expect("non-empty").p_to = pc;
                out.push(BranchSegment {
                    p_from: pc,
                    p_to: b.p,
                    stable: b.stable,
                });
            } else {
                out.last_mut().expect("non-empty").p_to = b.p;
            }
        }
        if out.is_empty() {
            if let Some(a) = self.points.first() {
                out.push(BranchSegment {
                    p_from: a.p,
                    p_to: a.p,
                    stable: a.stable,
                });
            }
        }
        out
    }
}

fn between(x: f64, a: f64, b: f64) -> bool {
    (a.min(b)..=a.max(b)).contains(&x)
}

/// Shoot at `p` from `x_pred`; `Ok(None)` on a numerical failure of the propagator set-up.
fn shoot_at<F: Fn(f64) -> PiecewiseSystem>(
    family: &F,
    p: f64,
    x_pred: &[f64],
    opts: &ShootingOptions,
) -> Result<std::result::Result<Shooting, String>> {
    let sys = family(p);
    let shooter = match Shooter::new(&sys, opts) {
        Ok(s) => s,
        Err(Error::Numerical(m)) => return Ok(Err(m)),
        Err(e) => return Err(e),
    };
    let s = shooter.solve(x_pred)?;
    if s.converged {
        Ok(Ok(s))
    } else {
        Ok(Err(s
            .failure
            .map(|f| f.to_string())
            .unwrap_or_else(|| "not converged".into())))
    }
}

/// Continue the periodic branch of `family(p)` from the orbit near `x_start` at `opts.p_start`
/// (see the module documentation). Errors only on bad input or a real numerical failure;
/// non-convergence stops the branch with a [`StopReason`].
pub fn continue_branch<F: Fn(f64) -> PiecewiseSystem>(
    family: F,
    x_start: &[f64],
    opts: &ContinuationOptions,
) -> Result<Branch> {
    let valid = opts.p_start.is_finite()
        && opts.p_end.is_finite()
        && opts.p_end != opts.p_start
        && opts.step > 0.0
        && opts.min_step > 0.0
        && opts.max_step >= opts.min_step
        && opts.grow >= 1.0
        && opts.locate_tol > 0.0
        && opts.max_points > 0;
    if !valid {
        return Err(Error::input(
            "continuation: need finite p_start ≠ p_end, 0 < min_step ≤ max_step, step > 0, \
             grow ≥ 1, locate_tol > 0, max_points > 0",
        ));
    }
    let dir = (opts.p_end - opts.p_start).signum();
    let sys0 = family(opts.p_start);
    let first = Shooter::new(&sys0, &opts.shooting)?.solve(x_start)?;
    let mut branch = Branch {
        points: Vec::new(),
        bifurcations: Vec::new(),
        stop: StopReason::End,
    };
    if !first.converged {
        branch.stop = StopReason::StartFailed(
            first
                .failure
                .clone()
                .unwrap_or(ShootingFailure::MaxIterations),
        );
        return Ok(branch);
    }
    branch
        .points
        .push(BranchPoint::from_shooting(opts.p_start, &first));
    let mut h = opts.step.min(opts.max_step);
    let mut last_reason = String::new();
    loop {
        let last = branch.points.last().expect("non-empty").clone();
        if (opts.p_end - last.p) * dir <= 0.0 {
            branch.stop = StopReason::End;
            break;
        }
        if branch.points.len() >= opts.max_points {
            branch.stop = StopReason::MaxPoints;
            break;
        }
        if h < opts.min_step {
            let near_fold = last
                .multipliers
                .first()
                .is_some_and(|m| m.im.abs() <= 1e-6 * m.norm() && (m.re - 1.0).abs() < 0.1);
            branch.stop = StopReason::Failed {
                p_last: last.p,
                reason: last_reason,
                near_fold,
            };
            break;
        }
        let mut p_new = last.p + dir * h;
        if (p_new - opts.p_end) * dir > 0.0 || (opts.p_end - p_new).abs() < opts.min_step {
            p_new = opts.p_end;
        }
        let pred: Vec<f64> = match branch.points.len() {
            n if opts.secant && n >= 2 => {
                let prev = &branch.points[n - 2];
                let r = (p_new - last.p) / (last.p - prev.p);
                (0..last.state.len())
                    .map(|i| last.state[i] + r * (last.state[i] - prev.state[i]))
                    .collect()
            }
            _ => last.state.clone(),
        };
        match shoot_at(&family, p_new, &pred, &opts.shooting)? {
            Ok(s) => {
                let corr: f64 = (0..pred.len())
                    .map(|i| {
                        let d = s.state[i] - pred[i];
                        let n = pred.len() / 2;
                        let w = if i < n { 1.0 } else { 1.0 / s.omega };
                        (d * w) * (d * w)
                    })
                    .sum::<f64>()
                    .sqrt();
                if corr > opts.max_correction * s.size {
                    last_reason = format!(
                        "corrector moved the orbit by {:.3} of its size (> {})",
                        corr / s.size,
                        opts.max_correction
                    );
                    h *= 0.5;
                    continue;
                }
                let pt = BranchPoint::from_shooting(p_new, &s);
                if pt.n_unstable != last.n_unstable {
                    let b = locate(&family, &last, &pt, opts)?;
                    branch.bifurcations.push(b);
                }
                let easy = s.iterations <= opts.easy_iterations;
                branch.points.push(pt);
                if easy {
                    h = (h * opts.grow).min(opts.max_step);
                }
            }
            Err(reason) => {
                last_reason = reason;
                h *= 0.5;
            }
        }
    }
    Ok(branch)
}

/// Bisect the stability change between `a` and `b` (consecutive points).
fn locate<F: Fn(f64) -> PiecewiseSystem>(
    family: &F,
    a: &BranchPoint,
    b: &BranchPoint,
    opts: &ContinuationOptions,
) -> Result<BranchBifurcation> {
    let mut lo = a.clone();
    let mut hi = b.clone();
    let mut located = true;
    while (hi.p - lo.p).abs() > opts.locate_tol {
        let pm = 0.5 * (lo.p + hi.p);
        let pred: Vec<f64> = (0..lo.state.len())
            .map(|i| 0.5 * (lo.state[i] + hi.state[i]))
            .collect();
        match shoot_at(family, pm, &pred, &opts.shooting)? {
            Ok(s) => {
                let m = BranchPoint::from_shooting(pm, &s);
                if m.n_unstable == lo.n_unstable {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            Err(_) => {
                located = false;
                break;
            }
        }
    }
    let unstable_end = if hi.n_unstable > lo.n_unstable {
        &hi
    } else {
        &lo
    };
    let mu = unstable_end
        .multipliers
        .iter()
        .copied()
        .filter(outside)
        .min_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap_or(c64::new(f64::NAN, f64::NAN));
    let r = mu.norm();
    let on_circle = [mu / r, (mu / r).conj()];
    let used = if mu.im.abs() > 0.0 {
        &on_circle[..]
    } else {
        &on_circle[..1]
    };
    let kind = classify_multipliers(used, &FloquetOptions::default())
        .leading_bifurcation()
        .unwrap_or(Bifurcation::CyclicFold);
    Ok(BranchBifurcation {
        p: 0.5 * (lo.p + hi.p),
        bracket: (lo.p, hi.p),
        located,
        kind,
        multiplier: mu,
        stable_before: lo.stable,
        stable_after: hi.stable,
        orbit: unstable_end.clone(),
    })
}
