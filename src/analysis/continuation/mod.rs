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
//! the point. A set-up diagonalises only the regimes whose matrices the parameter changed: the
//! others' modal data come from a [`crate::solve::RegimeCache`] (bitwise the same; on the seed
//! rig `k_b1` enters the "bolts" regime only, and the cache took the branch of
//! `docs/performance.md` from 90 to 68 s CPU).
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
//!   [`classify_multipliers`](crate::analysis::classify_multipliers) applied to it (and its
//!   conjugate) projected onto the circle: `+1` cyclic fold (without a turn in `p`: a branch
//!   point or a non-smooth jump), `−1` period doubling, complex pair Neimark–Sacker.

/// `Ok(v)` → `v`; a failed attempt returns it from the enclosing function (`Ok(Err(m))`).
macro_rules! attempt {
    ($e:expr) => {
        match $e? {
            Ok(v) => v,
            Err(m) => return Ok(Err(m)),
        }
    };
}

mod corrector;
mod locate;
mod output;

pub use output::{sig7, BranchPiece, BranchSegment};

use super::floquet::Bifurcation;
use super::shooting::{Shooter, Shooting, ShootingFailure, ShootingOptions};
use crate::analysis::shooting::PeriodicSystem;
use crate::error::{Error, Result};
use crate::solve::PiecewiseSystem;
use corrector::{dot, norm, sub, Chord, Corrected, Ctx, Node, Tangent};
use faer::c64;
use locate::{locate_arc, locate_natural};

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
    /// A non-smooth (border-collision) bifurcation: in a located bracket the crossing
    /// multiplier stays farther than 0.05 from the unit circle (from +1 at a turning point),
    /// or the orbits at the two ends switch a different number of times per period — the
    /// multipliers jumped across the circle as a switch appeared or vanished, so `kind` only
    /// says where the jump landed. False for a smooth crossing and for an unlocated bracket.
    pub border_collision: bool,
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

impl BranchBifurcation {
    /// The name of its type: "cyclic fold", "period doubling", "Neimark–Sacker".
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            Bifurcation::CyclicFold => "cyclic fold",
            Bifurcation::PeriodDoubling => "period doubling",
            Bifurcation::NeimarkSacker => "Neimark–Sacker",
        }
    }

    /// One line for people: its type, smooth or border collision, located or only bracketed,
    /// where, and the crossing multiplier.
    pub fn describe(&self) -> String {
        let what = match (self.turning_point, self.border_collision) {
            (true, false) => format!("{} (turning point)", self.kind_name()),
            (true, true) => format!(
                "non-smooth {} (turning point at a corner)",
                self.kind_name()
            ),
            (false, false) => self.kind_name().to_string(),
            (false, true) => format!(
                "border collision (multipliers jump across the unit circle, landing as a {})",
                self.kind_name()
            ),
        };
        let place = if self.located {
            format!("at {}", sig7(self.p))
        } else {
            format!(
                "NOT LOCATED: somewhere in [{}, {}] (shooting failed while bisecting)",
                sig7(self.bracket.0),
                sig7(self.bracket.1)
            )
        };
        format!(
            "{what} {place}, multiplier {:.4}{:+.4}i (|μ| = {:.4})",
            self.multiplier.re,
            self.multiplier.im,
            self.multiplier.norm()
        )
    }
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
    continue_periodic(|p| family(p).map(PeriodicSystem::Exact), x_start, opts)
}

/// [`continue_branch_with`] for a family of either engine ([`PeriodicSystem`]): the exact
/// propagator for piecewise-affine laws, the implicit integrator (its numerical period map and
/// discrete-tangent monodromy, [`crate::solve::implicit::period_map`]) for any other force
/// element. The method is the same; on the implicit engine the map is accurate to the
/// integrator's tolerance, so set [`ShootingOptions::tol`] and
/// [`ContinuationOptions::corrector_tol`] above its noise (see docs/theory.md, "Shooting on the
/// implicit integrator").
pub fn continue_periodic<F: Fn(f64) -> Result<PeriodicSystem>>(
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
        regimes: Default::default(),
    };
    let sys0 = family(opts.p_start)?;
    let first =
        Shooter::of_cached(sys0, &opts.shooting, &mut ctx.regimes.borrow_mut())?.solve(x_start)?;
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

fn natural<F: Fn(f64) -> Result<PeriodicSystem>>(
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
                if corr.is_nan() || corr > opts.max_correction * s.size {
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

fn arclength<F: Fn(f64) -> Result<PeriodicSystem>>(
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
        if corr.is_nan() || corr > opts.max_correction {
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
