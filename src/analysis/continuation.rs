//! Continuation of a branch of periodic orbits over a parameter — pseudo-arclength (through
//! cyclic folds, the default) or natural-parameter — with stability along the branch, and
//! bifurcations (folds, period doublings, Neimark–Sacker) located by bisection.
//!
//! The family `p ↦ PiecewiseSystem` is any closure (forcing frequency, amplitude, a stiffness
//! ratio, a clearance …). A P`n` orbit at `p` is a zero of the shooting residual on the map over
//! `P = n·2π/Ω` ([`crate::analysis::shooting`]):
//!
//! ```text
//! F(x, p) = φ_P(t₀, x; p) − x = 0,      ∂F/∂x = Φ(x, p) − I      (Φ: exact monodromy).
//! ```
//!
//! # Pseudo-arclength continuation ([`ContinuationMethod::PseudoArclength`], default)
//! Keller's method (H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
//! problems", in *Applications of Bifurcation Theory*, 1977; Seydel, *Practical Bifurcation and
//! Stability Analysis*, 3rd ed. 2010, §4.5; Allgower & Georg, *Introduction to Numerical
//! Continuation Methods*, 2003, ch. 2). The unknowns are `y = (x, p)` (`2n + 1` of them), and the
//! branch is followed by its arclength `s` instead of by `p`, so that it may turn back in `p`.
//!
//! **Scaling.** Displacements, velocities and the parameter have different units. Every vector
//! of the method lives in the scaled coordinates `z = D⁻¹ y`,
//!
//! ```text
//! D = diag(X·1ₙ, ΩX·1ₙ, P),   X = max(amplitude, 10⁻³·size, abs_scale),   P = |p_end − p_start|,
//! ```
//!
//! with the amplitude and size of the current orbit ([`Shooting::amplitude`],
//! [`Shooting::size`]; the velocity weight `1/Ω` is that of [`Shooter::norm`]). A change of the
//! orbit by its own amplitude thus weighs as much as a change of `p` over the whole range. The
//! arclength is reported in **parameter units**, `ds = P·‖dz‖`, so that on a flat branch
//! `ds = |dp|` and the step options keep their natural-parameter meaning.
//!
//! **Tangent.** At a converged point `y_j` with Jacobian `J = [Φ − I, F_p]` the unit tangent
//! `t_j` (in `z`) solves the bordered system
//!
//! ```text
//! ⎡ D_x⁻¹ (Φ − I) D_x    D_x⁻¹ F_p P ⎤ t = ⎡ 0 ⎤
//! ⎣        r_xᵀ              r_p     ⎦     ⎣ 1 ⎦ ,     t ← t/‖t‖,
//! ```
//!
//! `D_x` the state part of `D` and `r` the previous tangent (at the first point the direction of
//! continuation `(0, sign(p_end − p_start))`); `t_j` is then turned, if needed, so that it points
//! along the secant `z_j − z_{j−1}`. `dp/ds` is its `p` component (`±1` on a flat branch, 0 at a
//! fold). **`F_p = ∂F/∂p`** has no closed form for an arbitrary family (`p` may enter the
//! matrices, the load, the frequency and hence the period), so it is a finite difference of the
//! map at fixed `x` (the map is defined on both sides of a fold, the orbit need not be):
//!
//! ```text
//! F_p ≈ (φ_P(x; p + δ) − φ_P(x; p)) / δ,     δ = fd_step · max(|p|, P),   fd_step = 10⁻⁷,
//! ```
//!
//! forward from the map value the corrector has just computed (backward where the family fails
//! at `p + δ`; central, `(φ(p + δ) − φ(p − δ))/2δ`, at the first and last points, where no map
//! value is at hand). The step balances the map's noise (below) against the truncation error:
//! on the seed rig the relative change of the map over `δ` is ≈ 3·10⁻⁷ against a noise of
//! ≲ 10⁻⁹ (error ≈ 3·10⁻³), and `δ` ≈ 0.02 N/m is small beside the 35 N/m over which the
//! branch folds near k_b1 = 1.652·10⁵ (with `fd_step = 10⁻⁵` the corrector crawled there,
//! converging linearly at a rate ≈ 0.2). Its accuracy is in any case immaterial where it
//! matters most: `dp/ds = 0` exactly where `Φ − I` is singular, whatever `F_p`, so the fold's
//! location does not depend on it; elsewhere `F_p` only tilts the predictor and slows the
//! corrector.
//!
//! **Predictor–corrector.** From `y_j` with a step `h` (parameter units), the predictor is
//! `y⁽⁰⁾ = y_j + D t_j h/P` and the corrector is Newton on the augmented system
//!
//! ```text
//! F(x, p) = 0,      t_jᵀ D⁻¹ (y − y⁽⁰⁾) = 0       (the hyperplane through y⁽⁰⁾ normal to t_j),
//! ```
//!
//! with the bordered Jacobian above (last row `t_jᵀ`); `Φ` is the exact monodromy at every
//! iterate, `F_p` the difference at the predictor `y⁽⁰⁾` (that at `y_j` if the map fails
//! there), kept through the corrector: a chord in that one column, whose error is of the order of
//! the correction `‖y − y⁽⁰⁾‖ = O(h²)`, so that Newton converges linearly at that rate instead of
//! quadratically (3 iterations to 10⁻¹⁰ on the tests' oscillators). After a step that needed
//! damping or reduced `‖F‖` by less than 4×, `F_p` is differenced again at the new iterate. The constraint is linear, so
//! every iterate satisfies it and the backtracking line search acts on `‖F‖_Ω` alone (as in
//! shooting).
//!
//! **Noise floor and polish.** Every iterate has its own `p`, hence its own propagator (new
//! modal decompositions of the regimes), and the map differs from a smooth function of `p` by
//! round-off amplified by the eigenvector conditioning: on the seed rig (105 DOF), at one `x`,
//! `‖φ(x; p(1 + ε)) − φ(x; p)‖_Ω` is 4·10⁻¹⁰ – 1.1·10⁻⁹ of the orbit size for ε = 10⁻¹²…10⁻¹⁰,
//! where the smooth change is 3·10⁻¹²…10⁻¹⁰ (measured) — above the shooting tolerance 10⁻¹⁰, so
//! the bordered Newton stalls there (natural shooting does not: at fixed `p` it converges to
//! the fixed point of one propagator). The corrector therefore stops at
//! `‖F‖_Ω ≤ corrector_tol · size` ([`ContinuationOptions::corrector_tol`], 10⁻⁸), and the orbit
//! is polished at that `p` by natural shooting on the last iterate's propagator to the shooting
//! tolerance. The polish is kept if it moved the state by at most 10⁻⁶ in `z` (it slides along
//! the branch only next to a fold, where `Φ − I` is nearly singular); otherwise the point keeps
//! the corrector's residual (≤ `corrector_tol`). Per accepted point this costs one propagator
//! set-up and one map evaluation (with `Φ`) per Newton iteration, one or two evaluations for the
//! polish, and two set-ups and flows without `Φ` for the differences at the predictor and at
//! the point.
//!
//! # Natural-parameter continuation ([`ContinuationMethod::Natural`])
//! From a converged orbit at `p_j`, the next parameter is `p_{j+1} = p_j + h` and the orbit there
//! is found by shooting from the previous orbit (zeroth order) or, from the second point on, the
//! secant `x_j + (x_j − x_{j−1})(p_{j+1} − p_j)/(p_j − p_{j−1})` (Seydel 2010, §4.4). It cannot pass
//! a **cyclic fold** (the branch turns back in `p`, `Φ − I` becomes singular): it stops just before
//! it, with the leading multiplier approaching +1, reported as [`StopReason::Failed`] with
//! `near_fold = true` — or, where another orbit is near, steps onto it without noticing (within
//! the corrector guard), and the bisection between orbits of two branches then converges onto
//! the last point as a spurious bifurcation. It did so on the seed rig at k_b1 = 198 200 N/m and
//! on the small rotor of `tests/cases/jeffcott_loose.toml` across a fold pair 300 N/m wide
//! (`docs/validation.md`).
//!
//! # Step control
//! A step is accepted when the corrector converges and moved the point by at most
//! [`ContinuationOptions::max_correction`] (in `z`, i.e. relative to the orbit amplitude and to
//! the range; natural-parameter: relative to the orbit size) — a guard against jumping to another
//! branch — and (arclength) the tangent turned by at most [`ContinuationOptions::max_turn`]. A
//! step that turns more is halved; below `16·min_step` a turn is accepted (a corner of the
//! branch, where the switching sequence changes). On acceptance the step grows by
//! [`ContinuationOptions::grow`] (up to `max_step`) if the corrector needed at most
//! `easy_iterations` Newton steps; on failure it is halved, and the run stops when it falls below
//! `min_step` (repeated failures), at `p_end` (the last point is shot there exactly, the predictor
//! never aims past it), when the branch turns back out of the range through `p_start`
//! ([`StopReason::LeftRange`]), or after `max_points`.
//!
//! A **grazing** orbit (a switch with `ṡ → 0`) stops the branch: the monodromy is unbounded
//! there and the branch usually ends in a grazing bifurcation. Pseudo-arclength continuation
//! passes smooth folds and corners of less than 90°; a sharper corner (a non-smooth fold whose
//! two halves meet at an acute angle) stops it like a failure.
//!
//! # Bifurcations
//! Between consecutive accepted points the method looks for two things.
//! * **A turning point** (arclength only): `dp/ds` changes sign. The fold is bracketed on the
//!   arclength `σ = P·t_jᵀ D⁻¹ (y − y_j)` of the step (a probe at `σ` is the corrector on the
//!   hyperplane at `σ`, from the chord between the bracket ends, with its own tangent) by the
//!   Illinois variant of regula falsi on `dp/ds(σ)` (smooth through a smooth fold) until the
//!   bracket is shorter than [`ContinuationOptions::locate_tol`]. It is reported as a
//!   [`Bifurcation::CyclicFold`] with `turning_point = true`; its multiplier is the real one
//!   nearest +1 on the unstable end (at a smooth fold one multiplier crosses +1 there).
//! * **A change of the number of multipliers outside the unit circle** (`|μ| > 1`). The crossing
//!   is bisected — on `σ` (arclength) or on `p` (natural) — to `locate_tol`, outside
//!   a fold bracket already found in the same step (a smooth fold's own +1 crossing is inside its
//!   bracket and is not reported twice). The crossing multiplier is the one outside the circle on
//!   the unstable end of the final bracket with modulus nearest 1; its type comes from
//!   [`classify_multipliers`] applied to it (and its conjugate) projected onto the circle: `+1`
//!   cyclic fold (without a turn in `p`: a branch point or a non-smooth jump), `−1` period
//!   doubling, complex pair Neimark–Sacker.

use super::floquet::{classify_multipliers, Bifurcation, FloquetOptions};
use super::shooting::{Eval, Shooter, Shooting, ShootingFailure, ShootingOptions};
use crate::error::{Error, Result};
use crate::solve::PiecewiseSystem;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// Largest move (in `z`) of the natural-shooting polish of a corrected point: farther, the
/// polish slid along the branch (next to a fold) and the corrector's point is kept.
const POLISH_MOVE: f64 = 1e-6;

/// How the branch is parametrised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContinuationMethod {
    /// Pseudo-arclength (Keller): passes cyclic folds. The default.
    #[default]
    PseudoArclength,
    /// Natural parameter: steps in `p`, stops before a fold.
    Natural,
}

/// Options of [`continue_branch`]; build with [`ContinuationOptions::new`].
#[derive(Debug, Clone)]
pub struct ContinuationOptions {
    /// First parameter value (the start state must be near the orbit there).
    pub p_start: f64,
    /// Last parameter value (either side of `p_start`).
    pub p_end: f64,
    /// Parametrisation. Default [`ContinuationMethod::PseudoArclength`].
    pub method: ContinuationMethod,
    /// First step (arclength in parameter units, or `|Δp|`). Default `|p_end − p_start| / 50`.
    pub step: f64,
    /// Smallest step before the run stops. Default `|p_end − p_start| · 10⁻⁶`.
    pub min_step: f64,
    /// Largest step. Default `|p_end − p_start| / 20`.
    pub max_step: f64,
    /// Step growth factor after an easy point. Default 1.5.
    pub grow: f64,
    /// Newton steps at most for a point to count as easy (arclength: bordered steps, the polish
    /// not counted). Default 3.
    pub easy_iterations: usize,
    /// Largest corrector move: `‖z − z_pred‖` (arclength) or `‖x − x_pred‖_Ω / size`
    /// (natural). Default 0.25.
    pub max_correction: f64,
    /// Largest angle (rad) between consecutive unit tangents in `z` (arclength only).
    /// Default π/6.
    pub max_turn: f64,
    /// Relative step of the finite difference of the map in `p`:
    /// `δ = fd_step · max(|p|, |p_end − p_start|)` (arclength only). Default 10⁻⁷.
    pub fd_step: f64,
    /// Relative residual at which the arclength corrector stops and hands over to the polish by
    /// natural shooting (module documentation). Default 10⁻⁸.
    pub corrector_tol: f64,
    /// Natural parameter: use the secant predictor (else the previous orbit). Default true.
    pub secant: bool,
    /// Most branch points. Default 1000.
    pub max_points: usize,
    /// Bifurcations are located to a bracket of this width, in arclength (parameter units) or
    /// in `p` (natural). Default `|p_end − p_start| · 10⁻⁶`.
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
            method: ContinuationMethod::default(),
            step: range / 50.0,
            min_step: range * 1e-6,
            max_step: range / 20.0,
            grow: 1.5,
            easy_iterations: 3,
            max_correction: 0.25,
            max_turn: std::f64::consts::PI / 6.0,
            fd_step: 1e-7,
            corrector_tol: 1e-8,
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
    /// Arclength from the first point (parameter units, module documentation): the sum of the
    /// scaled chords between consecutive points. Increases along the branch.
    pub s: f64,
    /// `dp/ds`, the parameter component of the unit tangent in scaled coordinates: ±1 where the
    /// branch is flat, 0 at a fold, negative where it runs back (relative to `p_end − p_start`
    /// when positive, its opposite otherwise — see [`BranchPoint::runs_forward`]). NaN with the
    /// natural-parameter method.
    pub dp_ds: f64,
    /// Forcing frequency Ω of the system at `p` (rad/s).
    pub omega: f64,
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
    /// Newton steps shooting (or the corrector) took.
    pub iterations: usize,
    /// Relative residual.
    pub residual: f64,
    /// Orbit size (m).
    pub size: f64,
    /// Orbit amplitude (m), [`Shooting::amplitude`].
    pub amplitude: f64,
    /// Half peak-to-peak of every displacement DOF, [`Shooting::dof_amplitude`].
    pub dof_amplitude: Vec<f64>,
    /// Switches per period.
    pub switches: usize,
    /// Smallest relative crossing speed at a switch ([`Shooting::min_crossing_speed`]).
    pub min_crossing_speed: f64,
}

impl BranchPoint {
    fn from_shooting(p: f64, s: &Shooting) -> Self {
        BranchPoint {
            p,
            s: 0.0,
            dp_ds: f64::NAN,
            omega: s.omega,
            state: s.state.clone(),
            multipliers: s.multipliers.clone(),
            stable: s.classification.stable,
            max_modulus: s.classification.max_modulus,
            n_unstable: n_outside(&s.multipliers),
            iterations: s.iterations,
            residual: s.residual,
            size: s.size,
            amplitude: s.amplitude,
            dof_amplitude: s.dof_amplitude.clone(),
            switches: s.switches,
            min_crossing_speed: s.min_crossing_speed,
        }
    }

    /// `y = (x, p)`.
    fn y(&self) -> Vec<f64> {
        let mut y = self.state.clone();
        y.push(self.p);
        y
    }
}

/// `|μ| ≥ 1` or not finite.
fn outside(m: &c64) -> bool {
    m.norm().partial_cmp(&1.0) != Some(std::cmp::Ordering::Less)
}

fn n_outside(mu: &[c64]) -> usize {
    mu.iter().filter(|m| outside(m)).count()
}

/// A located loss (or gain) of stability, or a turning point, between two branch points.
#[derive(Debug, Clone)]
pub struct BranchBifurcation {
    /// Best estimate of the critical parameter (midpoint of the final bracket).
    pub p: f64,
    /// Best estimate of its arclength (midpoint of the final bracket).
    pub s: f64,
    /// Parameter at the ends of the final bracket `(before, after)` in the direction of
    /// continuation (at a fold both are next to the turning value).
    pub bracket: (f64, f64),
    /// Arclength at the ends of the final bracket (natural parameter: chords to the ends).
    pub s_bracket: (f64, f64),
    /// The bracket is narrower than [`ContinuationOptions::locate_tol`] (false if shooting
    /// failed during the bisection; the bracket is then the last one reached).
    pub located: bool,
    /// Type of the crossing.
    pub kind: Bifurcation,
    /// `p` turns back here (`dp/ds` changes sign): a fold found by the tangent.
    pub turning_point: bool,
    /// The crossing multiplier on the unstable end of the bracket (at a turning point: the real
    /// multiplier nearest +1 there).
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
    /// The step fell below `min_step` after failures at the next point.
    Failed {
        /// Last accepted parameter.
        p_last: f64,
        /// Why the last attempt failed.
        reason: String,
        /// The last point's leading multiplier is real and within 0.1 of +1 (a cyclic fold,
        /// where natural-parameter continuation turns back).
        near_fold: bool,
    },
    /// The branch turned back and left the range through `p_start` (arclength only); the last
    /// point is the first one outside.
    LeftRange {
        /// Last accepted parameter.
        p_last: f64,
    },
    /// Shooting did not converge at `p_start`.
    StartFailed(ShootingFailure),
}

/// A continued branch.
#[derive(Debug, Clone)]
pub struct Branch {
    /// Accepted points, in the order of continuation (increasing arclength).
    pub points: Vec<BranchPoint>,
    /// Located stability changes and folds, in the order of continuation.
    pub bifurcations: Vec<BranchBifurcation>,
    /// Why it stopped.
    pub stop: StopReason,
}

/// A stretch of the branch with one stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchSegment {
    /// Parameter at its ends (not the extent: past a fold `p` runs back inside a segment).
    pub p_from: f64,
    pub p_to: f64,
    /// Arclength at its ends.
    pub s_from: f64,
    pub s_to: f64,
    pub stable: bool,
}

/// The points of one [`BranchSegment`], for drawing.
#[derive(Debug, Clone)]
pub struct BranchPiece {
    pub stable: bool,
    /// The segment's points in order, each end closed by the orbit of the bifurcation there.
    pub points: Vec<BranchPoint>,
}

impl Branch {
    /// Stable and unstable parts, split at the located bifurcations where stability changes
    /// (matched by arclength; at a point's own arclength where stability changed without a
    /// located bifurcation).
    pub fn segments(&self) -> Vec<BranchSegment> {
        let mut out: Vec<BranchSegment> = Vec::new();
        let mut split = self.splits().into_iter().peekable();
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            if out.is_empty() {
                out.push(BranchSegment {
                    p_from: a.p,
                    p_to: a.p,
                    s_from: a.s,
                    s_to: a.s,
                    stable: a.stable,
                });
            }
            if a.stable != b.stable {
                let found = match split.peek() {
                    Some(&(k, bb)) if k == i => {
                        split.next();
                        bb
                    }
                    _ => None,
                };
                let (pc, sc) = found.map_or((b.p, b.s), |bb| (bb.p, bb.s));
                let last = out.last_mut().expect("non-empty");
                last.p_to = pc;
                last.s_to = sc;
                out.push(BranchSegment {
                    p_from: pc,
                    p_to: b.p,
                    s_from: sc,
                    s_to: b.s,
                    stable: b.stable,
                });
            } else {
                let last = out.last_mut().expect("non-empty");
                last.p_to = b.p;
                last.s_to = b.s;
            }
        }
        if out.is_empty() {
            if let Some(a) = self.points.first() {
                out.push(BranchSegment {
                    p_from: a.p,
                    p_to: a.p,
                    s_from: a.s,
                    s_to: a.s,
                    stable: a.stable,
                });
            }
        }
        out
    }

    /// The points of each segment ([`Branch::segments`]), the bifurcation orbit closing each
    /// split so that consecutive pieces meet.
    pub fn pieces(&self) -> Vec<BranchPiece> {
        let mut out: Vec<BranchPiece> = Vec::new();
        let splits = self.splits();
        let mut split = splits.iter().peekable();
        for (i, p) in self.points.iter().enumerate() {
            match out.last_mut() {
                Some(last) if last.stable == p.stable => last.points.push(p.clone()),
                Some(last) => {
                    let found = match split.peek() {
                        Some(&&(k, bb)) if k + 1 == i => {
                            split.next();
                            bb
                        }
                        _ => None,
                    };
                    let joint = found.map_or_else(|| p.clone(), |bb| bb.orbit.clone());
                    last.points.push(joint.clone());
                    let mut pts = vec![joint];
                    if pts[0].s != p.s {
                        pts.push(p.clone());
                    }
                    out.push(BranchPiece {
                        stable: p.stable,
                        points: pts,
                    });
                }
                None => out.push(BranchPiece {
                    stable: p.stable,
                    points: vec![p.clone()],
                }),
            }
        }
        out
    }

    /// For every window `(i, i+1)` with a change of stability, the located bifurcation with the
    /// same stability change inside it (by arclength), if any.
    fn splits(&self) -> Vec<(usize, Option<&BranchBifurcation>)> {
        let mut out = Vec::new();
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            if a.stable != b.stable {
                let bb = self.bifurcations.iter().find(|bb| {
                    bb.stable_before == a.stable
                        && bb.stable_after == b.stable
                        && bb.s >= a.s
                        && bb.s <= b.s
                });
                out.push((i, bb));
            }
        }
        out
    }
}

impl BranchPoint {
    /// The branch runs towards `p_end` here: `dp/ds` has the sign of `p_end − p_start`
    /// (`dir`). Always true for the natural-parameter method.
    pub fn runs_forward(&self, dir: f64) -> bool {
        self.dp_ds.is_nan() || self.dp_ds * dir > 0.0
    }
}

/// Outcome of a numerical attempt that may fail without being an error (no convergence, a
/// family value out of its range): the reason.
type Attempt<T> = std::result::Result<T, String>;

/// Input and numerical errors become a failed attempt; I/O errors stay errors.
fn soft<T>(r: Result<T>) -> Result<Attempt<T>> {
    match r {
        Ok(v) => Ok(Ok(v)),
        Err(Error::Input(m)) | Err(Error::Numerical(m)) => Ok(Err(m)),
        Err(e) => Err(e),
    }
}

macro_rules! attempt {
    ($e:expr) => {
        match $e? {
            Ok(v) => v,
            Err(m) => return Ok(Err(m)),
        }
    };
}

/// The diagonal scaling `D` of `y = (x, p)` at one orbit (module documentation).
#[derive(Debug, Clone)]
struct Scale {
    d: Vec<f64>,
}

impl Scale {
    fn at(pt: &BranchPoint, abs_scale: f64, p_scale: f64) -> Self {
        let n = pt.state.len() / 2;
        let x = pt.amplitude.max(1e-3 * pt.size).max(abs_scale);
        let mut d = vec![x; 2 * n + 1];
        for di in &mut d[n..2 * n] {
            *di = pt.omega * x;
        }
        d[2 * n] = p_scale;
        Scale { d }
    }

    fn z(&self, y: &[f64]) -> Vec<f64> {
        y.iter().zip(&self.d).map(|(a, d)| a / d).collect()
    }

    fn y(&self, z: &[f64]) -> Vec<f64> {
        z.iter().zip(&self.d).map(|(a, d)| a * d).collect()
    }

    /// `D⁻¹ v / ‖D⁻¹ v‖`.
    fn unit(&self, v: &[f64]) -> Vec<f64> {
        let z = self.z(v);
        let n = norm(&z);
        z.iter().map(|a| a / n).collect()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// An accepted point with what the next step needs.
#[derive(Debug, Clone)]
struct Node {
    pt: BranchPoint,
    /// `∂F/∂p` at the point (empty: natural parameter).
    fp: Vec<f64>,
    /// Unit tangent, in `y` coordinates (`D t_z`; empty: natural parameter).
    t: Vec<f64>,
}

/// `F_p` and the unit tangent at a point.
struct Tangent {
    fp: Vec<f64>,
    /// In `y` coordinates.
    t: Vec<f64>,
    /// Its `p` component in `z`.
    dp_ds: f64,
}

/// A converged corrector: the orbit, its parameter, the map `φ_P` there and the bordered
/// Newton steps it took (the polish not counted).
struct Corrected {
    s: Shooting,
    p: f64,
    end: Vec<f64>,
    newton: usize,
}

/// One map evaluation inside the corrector.
struct Trial {
    sh: Shooter,
    ev: Eval,
    g: Vec<f64>,
    gnorm: f64,
}

/// Arclength by the scaled chord from a point `a`: `s_a + P‖D_a⁻¹(y − y_a)‖`.
struct Chord {
    s: f64,
    y: Vec<f64>,
    scale: Scale,
    p_scale: f64,
}

impl Chord {
    fn new<F: Fn(f64) -> Result<PiecewiseSystem>>(ctx: &Ctx<'_, F>, a: &BranchPoint) -> Self {
        Chord {
            s: a.s,
            y: a.y(),
            scale: ctx.scale(a),
            p_scale: ctx.p_scale,
        }
    }

    fn to(&self, q: &BranchPoint) -> f64 {
        self.s + self.p_scale * norm(&self.scale.z(&sub(&q.y(), &self.y)))
    }
}

/// A point inside a step, at arclength `sigma` of the step.
#[derive(Debug, Clone)]
struct Probe {
    pt: BranchPoint,
    sigma: f64,
}

struct Ctx<'a, F> {
    family: &'a F,
    opts: &'a ContinuationOptions,
    /// `P`.
    p_scale: f64,
    dir: f64,
}

impl<F: Fn(f64) -> Result<PiecewiseSystem>> Ctx<'_, F> {
    fn scale(&self, pt: &BranchPoint) -> Scale {
        Scale::at(pt, self.opts.shooting.abs_scale, self.p_scale)
    }

    fn shooter(&self, p: f64) -> Result<Attempt<Shooter>> {
        let sys = attempt!(soft((self.family)(p)));
        soft(Shooter::new(&sys, &self.opts.shooting))
    }

    /// Natural-parameter shooting at `p` from `x_pred`.
    fn shoot(&self, p: f64, x_pred: &[f64]) -> Result<Attempt<Shooting>> {
        let sh = attempt!(self.shooter(p));
        let s = attempt!(soft(sh.solve(x_pred)));
        if s.converged {
            Ok(Ok(s))
        } else {
            Ok(Err(s
                .failure
                .map(|f| f.to_string())
                .unwrap_or_else(|| "not converged".into())))
        }
    }

    /// The bordered scaled Jacobian `[D_x⁻¹(Φ − I)D_x, D_x⁻¹F_p P; rᵀ]`.
    fn bordered(phi: &Mat<f64>, fp: &[f64], scale: &Scale, r: &[f64]) -> Mat<f64> {
        let nn = fp.len();
        let d = &scale.d;
        Mat::<f64>::from_fn(nn + 1, nn + 1, |i, j| {
            if i == nn {
                r[j]
            } else if j == nn {
                fp[i] * d[nn] / d[i]
            } else {
                let e = phi[(i, j)] - if i == j { 1.0 } else { 0.0 };
                e * d[j] / d[i]
            }
        })
    }

    /// `F_p` at `(x, p)` (module documentation): the forward difference from the centre value
    /// `centre = φ_P(x; p)` (backward where the family fails at `p + δ`), or without it the
    /// central difference (one-sided where the family fails on one side).
    fn fp(&self, x: &[f64], p: f64, centre: Option<&[f64]>) -> Result<Attempt<Vec<f64>>> {
        let delta = self.opts.fd_step * p.abs().max(self.p_scale);
        let side = |q: f64| -> Result<Attempt<Vec<f64>>> {
            let sh = attempt!(self.shooter(q));
            soft(sh.flow(x))
        };
        let diff = |a: &[f64], b: &[f64], d: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(u, v)| (u - v) / d).collect()
        };
        let fp = match centre {
            Some(c) => match side(p + delta)? {
                Ok(a) => diff(&a, c, delta),
                Err(_) => {
                    let b = attempt!(side(p - delta));
                    diff(c, &b, delta)
                }
            },
            None => match (side(p + delta)?, side(p - delta)?) {
                (Ok(a), Ok(b)) => diff(&a, &b, 2.0 * delta),
                (Ok(a), Err(_)) => diff(&a, &attempt!(side(p)), delta),
                (Err(_), Ok(b)) => diff(&attempt!(side(p)), &b, delta),
                (Err(m), Err(_)) => return Ok(Err(format!("∂F/∂p: the map fails at p ± δ: {m}"))),
            },
        };
        if fp.iter().all(|v| v.is_finite()) {
            Ok(Ok(fp))
        } else {
            Ok(Err("∂F/∂p is not finite".into()))
        }
    }

    /// `F_p` and the unit tangent (in `y`, and its `dp/ds`) at the converged orbit `sh` at `p`
    /// (`centre`: the map there, if known), bordered with `reference` (a direction in `y`;
    /// `None`: the direction of continuation).
    fn tangent(
        &self,
        sh: &Shooting,
        p: f64,
        pt: &BranchPoint,
        centre: Option<&[f64]>,
        reference: Option<&[f64]>,
    ) -> Result<Attempt<Tangent>> {
        let nn = sh.state.len();
        let fp = attempt!(self.fp(&sh.state, p, centre));
        let scale = self.scale(pt);
        let r = match reference {
            Some(t) => scale.unit(t),
            None => {
                let mut r = vec![0.0; nn + 1];
                r[nn] = self.dir;
                r
            }
        };
        let j = Self::bordered(&sh.monodromy, &fp, &scale, &r);
        let rhs = Mat::<f64>::from_fn(nn + 1, 1, |i, _| if i == nn { 1.0 } else { 0.0 });
        let t = j.partial_piv_lu().solve(&rhs);
        let t: Vec<f64> = (0..=nn).map(|i| t[(i, 0)]).collect();
        let n = norm(&t);
        if !(n.is_finite() && n > 0.0) {
            return Ok(Err(
                "the bordered Jacobian is singular (a branch point?)".into()
            ));
        }
        let tz: Vec<f64> = t.iter().map(|v| v / n).collect();
        Ok(Ok(Tangent {
            fp,
            t: scale.y(&tz),
            dp_ds: tz[nn],
        }))
    }

    /// The pseudo-arclength corrector from `y_pred` on the hyperplane through it normal to
    /// `normal` (unit, in `scale`'s `z`), with `F_p` held at its forward difference at the
    /// predictor (`fresh`; `fp` where that fails) or at `fp`.
    fn correct(
        &self,
        y_pred: &[f64],
        normal: &[f64],
        scale: &Scale,
        fp: &[f64],
        fresh: bool,
    ) -> Result<Attempt<Corrected>> {
        let so = &self.opts.shooting;
        let nn = y_pred.len() - 1;
        let eval = |y: &[f64]| -> Result<Attempt<Trial>> {
            let sh = attempt!(self.shooter(y[nn]));
            let ev = attempt!(soft(sh.eval(&y[..nn])));
            let g: Vec<f64> = (0..nn).map(|i| ev.end[i] - y[i]).collect();
            let gnorm = sh.norm(&g);
            Ok(Ok(Trial { sh, ev, g, gnorm }))
        };
        let mut y = y_pred.to_vec();
        let Trial {
            mut sh,
            mut ev,
            mut g,
            mut gnorm,
        } = attempt!(eval(&y));
        let fp = match fresh {
            true => match self.fp(&y[..nn], y[nn], Some(&ev.end))? {
                Ok(f) => f,
                Err(_) => fp.to_vec(),
            },
            false => fp.to_vec(),
        };
        let mut fp = fp;
        let mut evaluations = 1;
        let mut iterations = 0;
        let ctol = self.opts.corrector_tol.max(so.tol);
        loop {
            if gnorm <= ctol * ev.size.max(so.abs_scale) {
                // Polish at this p with its one propagator (module documentation).
                let x = &y[..nn];
                let polished = sh.solve_from(x, ev.clone())?;
                if polished.converged && norm(&scale.z(&sub(&polished.state, x))) <= POLISH_MOVE {
                    let mut s = polished;
                    s.iterations += iterations;
                    s.evaluations += evaluations;
                    let end = s.state.clone();
                    return Ok(Ok(Corrected {
                        s,
                        p: y[nn],
                        end,
                        newton: iterations,
                    }));
                }
                let end = ev.end.clone();
                let s = sh.report(x, ev, gnorm, iterations, evaluations)?;
                return Ok(Ok(Corrected {
                    s,
                    p: y[nn],
                    end,
                    newton: iterations,
                }));
            }
            if iterations >= so.max_iterations {
                return Ok(Err(ShootingFailure::MaxIterations.to_string()));
            }
            let j = Self::bordered(&ev.phi, &fp, scale, normal);
            let off = dot(normal, &scale.z(&sub(&y, y_pred)));
            let rhs =
                Mat::<f64>::from_fn(
                    nn + 1,
                    1,
                    |i, _| {
                        if i == nn {
                            -off
                        } else {
                            -g[i] / scale.d[i]
                        }
                    },
                );
            let dz = j.partial_piv_lu().solve(&rhs);
            let dz: Vec<f64> = (0..=nn).map(|i| dz[(i, 0)]).collect();
            if !dz.iter().all(|v| v.is_finite()) {
                return Ok(Err("the bordered Jacobian is singular".into()));
            }
            let dy = scale.y(&dz);
            iterations += 1;
            let mut lambda = 1.0;
            let mut accepted = None;
            while lambda >= so.min_damping {
                let yt: Vec<f64> = y.iter().zip(&dy).map(|(a, d)| a + lambda * d).collect();
                evaluations += 1;
                if let Ok(t) = eval(&yt)? {
                    if t.gnorm.is_finite() && t.gnorm <= (1.0 - 1e-4 * lambda) * gnorm {
                        accepted = Some((yt, t));
                        break;
                    }
                }
                lambda *= 0.5;
            }
            match accepted {
                Some((yt, t)) => {
                    // A poor contraction means a stale F_p column: refresh it here.
                    let slow = lambda < 1.0 || t.gnorm > 0.25 * gnorm;
                    y = yt;
                    Trial { sh, ev, g, gnorm } = t;
                    if slow && gnorm > ctol * ev.size.max(so.abs_scale) {
                        if let Ok(f) = self.fp(&y[..nn], y[nn], Some(&ev.end))? {
                            fp = f;
                        }
                    }
                }
                None => return Ok(Err(ShootingFailure::LineSearch.to_string())),
            }
        }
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
    continue_branch_with(|p| Ok(family(p)), x_start, opts)
}

/// [`continue_branch`] for a family that can refuse a parameter value (e.g. a case value out
/// of its valid range): such a value counts as a failed step (the step is halved), except at
/// `p_start`, where the error is returned.
pub fn continue_branch_with<F: Fn(f64) -> Result<PiecewiseSystem>>(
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
        && opts.max_points > 0
        && opts.max_turn > 0.0
        && opts.max_turn <= std::f64::consts::PI
        && opts.fd_step > 0.0
        && opts.corrector_tol > 0.0;
    if !valid {
        return Err(Error::input(
            "continuation: need finite p_start ≠ p_end, 0 < min_step ≤ max_step, step > 0, \
             grow ≥ 1, locate_tol > 0, max_points > 0, 0 < max_turn ≤ π, fd_step > 0, \
             corrector_tol > 0",
        ));
    }
    let ctx = Ctx {
        family: &family,
        opts,
        p_scale: (opts.p_end - opts.p_start).abs(),
        dir: (opts.p_end - opts.p_start).signum(),
    };
    let sys0 = family(opts.p_start)?;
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
    match opts.method {
        ContinuationMethod::Natural => natural(&ctx, first, &mut branch)?,
        ContinuationMethod::PseudoArclength => arclength(&ctx, first, &mut branch)?,
    }
    Ok(branch)
}

fn near_fold(pt: &BranchPoint) -> bool {
    pt.multipliers
        .first()
        .is_some_and(|m| m.im.abs() <= 1e-6 * m.norm() && (m.re - 1.0).abs() < 0.1)
}

fn natural<F: Fn(f64) -> Result<PiecewiseSystem>>(
    ctx: &Ctx<'_, F>,
    first: Shooting,
    branch: &mut Branch,
) -> Result<()> {
    let opts = ctx.opts;
    let dir = ctx.dir;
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
            branch.stop = StopReason::Failed {
                p_last: last.p,
                reason: last_reason,
                near_fold: near_fold(&last),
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
        match ctx.shoot(p_new, &pred)? {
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
                let mut pt = BranchPoint::from_shooting(p_new, &s);
                let chord = Chord::new(ctx, &last);
                pt.s = chord.to(&pt);
                if pt.n_unstable != last.n_unstable {
                    let b = locate_natural(ctx, &last, &pt, &chord)?;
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
    Ok(())
}

/// Bisect on `p` the stability change between `a` and `b` (consecutive natural points).
fn locate_natural<F: Fn(f64) -> Result<PiecewiseSystem>>(
    ctx: &Ctx<'_, F>,
    a: &BranchPoint,
    b: &BranchPoint,
    chord: &Chord,
) -> Result<BranchBifurcation> {
    let mut lo = a.clone();
    let mut hi = b.clone();
    let mut located = true;
    while (hi.p - lo.p).abs() > ctx.opts.locate_tol {
        let pm = 0.5 * (lo.p + hi.p);
        let pred: Vec<f64> = (0..lo.state.len())
            .map(|i| 0.5 * (lo.state[i] + hi.state[i]))
            .collect();
        match ctx.shoot(pm, &pred)? {
            Ok(s) => {
                let mut m = BranchPoint::from_shooting(pm, &s);
                m.s = chord.to(&m);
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
    Ok(bifurcation(&lo, &hi, located, false))
}

/// The record of a bracket `lo`–`hi` (a fold found by the tangent when `turning`).
fn bifurcation(
    lo: &BranchPoint,
    hi: &BranchPoint,
    located: bool,
    turning: bool,
) -> BranchBifurcation {
    let unstable_end = if hi.n_unstable >= lo.n_unstable {
        hi
    } else {
        lo
    };
    let (mu, kind) = if turning {
        let mu = unstable_end
            .multipliers
            .iter()
            .copied()
            .min_by(|x, y| (*x - 1.0).norm().total_cmp(&(*y - 1.0).norm()))
            .unwrap_or(c64::new(f64::NAN, f64::NAN));
        (mu, Bifurcation::CyclicFold)
    } else {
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
        (mu, kind)
    };
    BranchBifurcation {
        p: 0.5 * (lo.p + hi.p),
        s: 0.5 * (lo.s + hi.s),
        bracket: (lo.p, hi.p),
        s_bracket: (lo.s, hi.s),
        located,
        kind,
        turning_point: turning,
        multiplier: mu,
        stable_before: lo.stable,
        stable_after: hi.stable,
        orbit: unstable_end.clone(),
    }
}

fn arclength<F: Fn(f64) -> Result<PiecewiseSystem>>(
    ctx: &Ctx<'_, F>,
    first: Shooting,
    branch: &mut Branch,
) -> Result<()> {
    let opts = ctx.opts;
    let dir = ctx.dir;
    let nn = first.state.len();
    let mut pt0 = BranchPoint::from_shooting(opts.p_start, &first);
    let Tangent { fp, t, dp_ds: dpds } =
        match ctx.tangent(&first, opts.p_start, &pt0, None, None)? {
            Ok(v) => v,
            Err(reason) => {
                branch.stop = StopReason::Failed {
                    p_last: opts.p_start,
                    near_fold: near_fold(&pt0),
                    reason,
                };
                branch.points.push(pt0);
                return Ok(());
            }
        };
    pt0.dp_ds = dpds;
    branch.points.push(pt0.clone());
    let mut last = Node { pt: pt0, fp, t };
    let mut h = opts.step.min(opts.max_step);
    let mut last_reason = String::new();
    let cos_max = opts.max_turn.cos();
    loop {
        if branch.points.len() >= opts.max_points {
            branch.stop = StopReason::MaxPoints;
            break;
        }
        if h < opts.min_step {
            branch.stop = StopReason::Failed {
                p_last: last.pt.p,
                reason: last_reason,
                near_fold: near_fold(&last.pt),
            };
            break;
        }
        let scale = ctx.scale(&last.pt);
        let ta = scale.unit(&last.t);
        let ya = last.pt.y();
        // Do not aim past p_end: shorten the step so that the predictor lands on it.
        let mut hh = h;
        let dpds = ta[nn];
        let mut aims_at_end = false;
        if dpds * dir > 0.0 {
            let to_end = (opts.p_end - last.pt.p) / dpds;
            if to_end <= hh {
                hh = to_end.max(opts.min_step);
                aims_at_end = true;
            }
        }
        let y_pred: Vec<f64> = ya
            .iter()
            .zip(scale.y(&ta))
            .map(|(a, d)| a + d * hh / ctx.p_scale)
            .collect();
        let Corrected { s, p, end, newton } =
            match ctx.correct(&y_pred, &ta, &scale, &last.fp, true)? {
                Ok(v) => v,
                Err(reason) => {
                    last_reason = reason;
                    h *= 0.5;
                    continue;
                }
            };
        let mut pt = BranchPoint::from_shooting(p, &s);
        let yb = pt.y();
        let corr = norm(&scale.z(&sub(&yb, &y_pred)));
        if corr > opts.max_correction {
            last_reason = format!(
                "corrector moved the point by {corr:.3} (scaled, > {})",
                opts.max_correction
            );
            h *= 0.5;
            continue;
        }
        let Tangent {
            fp,
            mut t,
            dp_ds: mut dpds,
        } = match ctx.tangent(&s, p, &pt, Some(&end), Some(&last.t))? {
            Ok(v) => v,
            Err(reason) => {
                last_reason = reason;
                h *= 0.5;
                continue;
            }
        };
        // Orient along the secant, then check the turn.
        let scale_b = ctx.scale(&pt);
        let tb = scale_b.unit(&t);
        if dot(&tb, &scale_b.z(&sub(&yb, &ya))) < 0.0 {
            t.iter_mut().for_each(|v| *v = -*v);
            dpds = -dpds;
        }
        let cos = dot(&scale_b.unit(&t), &scale_b.unit(&last.t));
        if cos < cos_max && hh > 16.0 * opts.min_step {
            last_reason = format!(
                "the tangent turned by {:.1}° (> {:.1}°)",
                cos.clamp(-1.0, 1.0).acos().to_degrees(),
                opts.max_turn.to_degrees()
            );
            h *= 0.5;
            continue;
        }
        pt.s = last.pt.s + ctx.p_scale * norm(&scale.z(&sub(&yb, &ya)));
        pt.dp_ds = dpds;
        let mut node = Node { pt, fp, t };
        // At (or past) p_end: the last point is shot at p_end exactly.
        let at_end = aims_at_end || (node.pt.p - opts.p_end) * dir >= 0.0;
        if at_end && node.pt.p != opts.p_end {
            let w = (opts.p_end - last.pt.p) / (node.pt.p - last.pt.p);
            let pred: Vec<f64> = (0..nn)
                .map(|i| last.pt.state[i] + w * (node.pt.state[i] - last.pt.state[i]))
                .collect();
            if let Ok(se) = ctx.shoot(opts.p_end, &pred)? {
                let mut pe = BranchPoint::from_shooting(opts.p_end, &se);
                if let Ok(Tangent { fp, t, dp_ds: d }) =
                    ctx.tangent(&se, opts.p_end, &pe, None, Some(&node.t))?
                {
                    pe.s = last.pt.s + ctx.p_scale * norm(&scale.z(&sub(&pe.y(), &ya)));
                    pe.dp_ds = d;
                    node = Node { pt: pe, fp, t };
                }
            }
        }
        let ended = (node.pt.p - opts.p_end) * dir >= 0.0;
        for b in locate_arc(ctx, &last, &node)? {
            branch.bifurcations.push(b);
        }
        let easy = newton <= opts.easy_iterations;
        branch.points.push(node.pt.clone());
        if ended {
            branch.stop = StopReason::End;
            break;
        }
        if (node.pt.p - opts.p_start) * dir < 0.0 {
            branch.stop = StopReason::LeftRange { p_last: node.pt.p };
            break;
        }
        last = node;
        if easy {
            h = (h * opts.grow).min(opts.max_step);
        }
    }
    Ok(())
}

/// Folds (sign changes of `dp/ds`) and changes of the unstable count between the accepted
/// points `a` and `b`, located by bisection on the step's arclength `σ`, in order.
fn locate_arc<F: Fn(f64) -> Result<PiecewiseSystem>>(
    ctx: &Ctx<'_, F>,
    a: &Node,
    b: &Node,
) -> Result<Vec<BranchBifurcation>> {
    let scale = ctx.scale(&a.pt);
    let ta = scale.unit(&a.t);
    let ya = a.pt.y();
    let sigma = |pt: &BranchPoint| ctx.p_scale * dot(&ta, &scale.z(&sub(&pt.y(), &ya)));
    let chord = Chord::new(ctx, &a.pt);
    let pa = Probe {
        pt: a.pt.clone(),
        sigma: 0.0,
    };
    let pb = Probe {
        pt: b.pt.clone(),
        sigma: sigma(&b.pt),
    };
    // A probe at σ between two probes.
    let probe = |lo: &Probe, hi: &Probe, sg: f64, fold: bool| -> Result<Attempt<Probe>> {
        let w = (sg - lo.sigma) / (hi.sigma - lo.sigma);
        let (yl, yh) = (lo.pt.y(), hi.pt.y());
        let pred: Vec<f64> = yl.iter().zip(&yh).map(|(l, h)| l + w * (h - l)).collect();
        let Corrected { s, p, end, .. } = attempt!(ctx.correct(&pred, &ta, &scale, &a.fp, false));
        let mut pt = BranchPoint::from_shooting(p, &s);
        pt.s = chord.to(&pt);
        if fold {
            pt.dp_ds = attempt!(ctx.tangent(&s, p, &pt, Some(&end), Some(&a.t))).dp_ds;
        }
        Ok(Ok(Probe { pt, sigma: sg }))
    };
    // Bracket the crossing to `locate_tol`: bisection on the unstable count; on `dp/ds`, which
    // is smooth through a smooth fold, the Illinois variant of regula falsi (Dahlquist & Björck,
    // *Numerical Methods*, 1974, §6.2.2) with its probes kept `locate_tol/2` inside the
    // bracket, so that a converged estimate closes the bracket from both sides.
    let bisect = |mut lo: Probe, mut hi: Probe, fold: bool| -> Result<(Probe, Probe, bool)> {
        let tol = ctx.opts.locate_tol;
        let (mut fl, mut fh) = (lo.pt.dp_ds, hi.pt.dp_ds);
        let mut last_side = 0i8;
        let mut located = true;
        while hi.sigma - lo.sigma > tol {
            let mid = 0.5 * (lo.sigma + hi.sigma);
            let sg = if fold {
                let r = (lo.sigma * fh - hi.sigma * fl) / (fh - fl);
                if r.is_finite() {
                    r.clamp(lo.sigma + 0.5 * tol, hi.sigma - 0.5 * tol)
                } else {
                    mid
                }
            } else {
                mid
            };
            match probe(&lo, &hi, sg, fold)? {
                Ok(m) => {
                    let same = if fold {
                        (m.pt.dp_ds > 0.0) == (lo.pt.dp_ds > 0.0)
                    } else {
                        m.pt.n_unstable == lo.pt.n_unstable
                    };
                    if same {
                        fl = m.pt.dp_ds;
                        lo = m;
                        if last_side == -1 {
                            fh *= 0.5;
                        }
                        last_side = -1;
                    } else {
                        fh = m.pt.dp_ds;
                        hi = m;
                        if last_side == 1 {
                            fl *= 0.5;
                        }
                        last_side = 1;
                    }
                }
                Err(_) => {
                    located = false;
                    break;
                }
            }
        }
        Ok((lo, hi, located))
    };
    let mut out = Vec::new();
    if pb.sigma.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        // The chord does not advance along t_a (a corner): nothing can be bisected.
        if a.pt.n_unstable != b.pt.n_unstable || a.pt.dp_ds * b.pt.dp_ds < 0.0 {
            out.push(bifurcation(
                &a.pt,
                &b.pt,
                false,
                a.pt.dp_ds * b.pt.dp_ds < 0.0,
            ));
        }
        return Ok(out);
    }
    let count = |lo: Probe, hi: Probe, out: &mut Vec<BranchBifurcation>| -> Result<()> {
        if lo.pt.n_unstable != hi.pt.n_unstable {
            let (l, h, located) = bisect(lo, hi, false)?;
            out.push(bifurcation(&l.pt, &h.pt, located, false));
        }
        Ok(())
    };
    if a.pt.dp_ds * b.pt.dp_ds < 0.0 {
        let (lo, hi, located) = bisect(pa.clone(), pb.clone(), true)?;
        count(pa, lo.clone(), &mut out)?;
        out.push(bifurcation(&lo.pt, &hi.pt, located, true));
        count(hi, pb, &mut out)?;
    } else {
        count(pa, pb, &mut out)?;
    }
    Ok(out)
}
