//! Periodic orbits of the forced piecewise-affine system by shooting with the exact monodromy
//! matrix, and their Floquet multipliers.
//!
//! A P`n` orbit of `ẋ = A_r x + b_r + Re(B e^{iΩt})` is a fixed point of the stroboscopic map over
//! `P = n · 2π/Ω`:
//!
//! ```text
//! G(x₀) = φ_P(t₀, x₀) − x₀ = 0,      ∂G/∂x₀ = Φ(x₀) − I,
//! ```
//!
//! with `φ_P` the flow from `t₀` to `t₀ + P` and `Φ` its monodromy matrix, which the exact
//! propagator gives as the product of regime propagators `e^{A_r τ}` and saltation matrices
//! ([`crate::solve::ExactPropagator::monodromy`]). The forcing fixes the phase (the system is
//! non-autonomous), so no phase condition is needed and `Φ − I` is regular unless a multiplier is
//! `+1` (a cyclic fold).
//!
//! # Newton iteration
//! `Δ = −(Φ − I)⁻¹ G(x_k)` (LU with partial pivoting), then a backtracking line search
//! (Armijo on the residual norm, Dennis & Schnabel 1996, §6.3): `x_{k+1} = x_k + λΔ` with the first
//! `λ ∈ {1, ½, ¼, …} ≥` [`ShootingOptions::min_damping`] such that
//! `‖G(x_k + λΔ)‖ ≤ (1 − 10⁻⁴ λ) ‖G(x_k)‖`. A trial point where the propagator fails (grazing,
//! chattering, divergence) counts as "no decrease" and the step is halved. On a linear system
//! `G` is affine and one full step solves it to round-off. `G` is only piecewise smooth: far
//! from the orbit, where the switching sequence differs, Newton's linear model can be wrong and
//! the line search fail ([`ShootingFailure::LineSearch`]); start near the orbit, e.g. from the
//! end of a time run (a pure-Newton limitation, seen on the 3-DOF chain of the tests' catalogue started at
//! rest).
//!
//! Newton that no longer contracts is stopped early ([`ShootingFailure::Stalled`]): when the
//! residual has not fallen by [`STALL_FACTOR`] over the last [`ShootingOptions::stall_window`]
//! iterations (default 8; continuation's correctors turn it off). Near a
//! regular fixed point Newton gains digits every iteration, and a damped phase that ends in
//! convergence halves the residual within a few steps; a residual that creeps (a motion that is
//! not periodic with this period, such as the dry-friction whip of a rub: measured 1.07 → 1.26e-2
//! over 40 iterations and 121 flows, no 8 iterations from the 4th on halving it) only spends
//! flows; that run now stops at the 12th iteration.
//!
//! # Norm and tolerance
//! Displacements and velocities have different units; every norm here is the scaled Euclidean
//! norm `‖x‖_Ω = (Σ u_i² + Σ (v_i/Ω)²)^{1/2}` (metres). The orbit **size** is
//! `max_k ‖x(t₀ + k·dt)‖_Ω` over the output instants of the period (the largest state excursion,
//! static offset included), floored by [`ShootingOptions::abs_scale`]. Converged when
//!
//! ```text
//! ‖G(x₀)‖_Ω ≤ tol · size           (tol = ShootingOptions::tol, default 10⁻¹⁰).
//! ```
//!
//! The exact propagator is accurate to round-off times the eigenvector conditioning and to the
//! event-time tolerance (10⁻¹² of the period), so 10⁻¹⁰ is reachable and the multipliers are
//! then accurate to ~10⁻⁸ (see [`crate::analysis::floquet::DEFAULT_CRITICAL_TOL`]).
//!
//! # Failure
//! Non-convergence is a result, not an error: [`Shooting::converged`] is false and
//! [`Shooting::failure`] says why ([`ShootingFailure`]). In particular the monodromy matrix is
//! unbounded at a **grazing** switch (`ṡ → 0` with a discontinuous field): the propagator refuses
//! it and shooting reports [`ShootingFailure::Propagation`] with the solver's message. Near (but not
//! at) grazing the saltation matrices are large and the multipliers lose accuracy; the smallest
//! crossing speed `|ṡ|` over the orbit's switches is reported in
//! [`Shooting::min_crossing_speed`] (relative to `Ω · size`) so that callers can see it.
//! [`Error::Numerical`] is kept for real numerical failures (a regime that cannot be
//! diagonalised, an eigenvalue solver failure).

use super::floquet::{classify_multipliers, FloquetClassification, FloquetOptions};
use super::verdict::FloquetEvidence;
use crate::error::{Error, Result};
use crate::solve::implicit::period_map;
use crate::solve::tangent::tangent_matrix;
use crate::solve::{
    ExactPropagator, ImplicitOptions, NonlinearSystem, PiecewiseSystem, RegimeCache, StepEvent,
    StepOptions,
};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use std::f64::consts::PI;

/// Options of [`shoot`]. Every field's default is given in its doc.
#[derive(Debug, Clone)]
pub struct ShootingOptions {
    /// Forcing periods in the orbit's period (`n` of P`n`). Default 1.
    pub periods: usize,
    /// Start time `t₀` of the orbit (s); the forcing phase at `t₀` fixes which point of the
    /// orbit is returned. Default 0.
    pub t0: f64,
    /// Output steps per forcing period used by the propagator (affects the event search and
    /// the orbit-size samples, not the accuracy). Default 64.
    pub steps_per_period: usize,
    /// Propagator options; `dt` is overridden by `steps_per_period`. Default
    /// [`StepOptions::default`].
    pub step: StepOptions,
    /// Relative residual tolerance (see the module documentation). Default `1e-10`.
    pub tol: f64,
    /// Floor of the orbit size (m), so that an orbit at rest at the origin converges.
    /// Default `1e-12`.
    pub abs_scale: f64,
    /// Newton iterations (Jacobian evaluations) allowed. Default 40.
    pub max_iterations: usize,
    /// Smallest line-search factor λ before the iteration is declared stuck. Default `2⁻¹⁰`.
    pub min_damping: f64,
    /// Iterations over which the residual must fall by [`STALL_FACTOR`], else
    /// [`ShootingFailure::Stalled`]; 0 turns the test off (continuation's correctors, where a
    /// slow Newton may be crossing onto another part of the branch). Default [`STALL_WINDOW`].
    pub stall_window: usize,
    /// Classification options of the multipliers. Default [`FloquetOptions::default`].
    pub floquet: FloquetOptions,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            periods: 1,
            t0: 0.0,
            steps_per_period: 64,
            step: StepOptions::default(),
            tol: 1e-10,
            abs_scale: 1e-12,
            max_iterations: 40,
            min_damping: 1.0 / 1024.0,
            stall_window: STALL_WINDOW,
            floquet: FloquetOptions::default(),
        }
    }
}

/// Default [`ShootingOptions::stall_window`] (module documentation).
pub const STALL_WINDOW: usize = 8;
/// Smallest residual reduction over [`ShootingOptions::stall_window`] iterations before Newton
/// is declared stalled.
pub const STALL_FACTOR: f64 = 2.0;

/// Why shooting did not converge.
#[derive(Debug, Clone, PartialEq)]
pub enum ShootingFailure {
    /// [`ShootingOptions::max_iterations`] used without reaching the tolerance.
    MaxIterations,
    /// The residual fell by less than [`STALL_FACTOR`] over the last `window`
    /// ([`ShootingOptions::stall_window`]) iterations: the relative residual reached and that
    /// reduction.
    Stalled {
        residual: f64,
        reduction: f64,
        window: usize,
    },
    /// The line search found no decrease down to [`ShootingOptions::min_damping`].
    LineSearch,
    /// `Φ − I` is singular to working precision (a multiplier at +1: cyclic fold).
    SingularJacobian,
    /// The propagator failed at the current iterate (grazing switch with an unbounded
    /// saltation matrix, chattering/sliding, divergence); the solver's message.
    Propagation(String),
}

impl std::fmt::Display for ShootingFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShootingFailure::MaxIterations => write!(f, "iteration limit reached"),
            ShootingFailure::Stalled {
                residual,
                reduction,
                window,
            } => write!(
                f,
                "Newton stalled: the residual fell only {reduction:.2}× over the last {window} \
                 iterations, to {residual:.2e} of the orbit size"
            ),
            ShootingFailure::LineSearch => write!(f, "line search found no decrease"),
            ShootingFailure::SingularJacobian => {
                write!(f, "Φ − I is singular (a multiplier at +1)")
            }
            ShootingFailure::Propagation(m) => write!(f, "propagation failed: {m}"),
        }
    }
}

/// The result of [`shoot`]: the orbit if converged, else the last iterate and the reason.
#[derive(Debug, Clone)]
pub struct Shooting {
    /// Residual within tolerance.
    pub converged: bool,
    /// Why not, when not converged.
    pub failure: Option<ShootingFailure>,
    /// Orbit start time `t₀` (s).
    pub t0: f64,
    /// Orbit period `P = n·2π/Ω` (s).
    pub period: f64,
    /// `n` of P`n`.
    pub periods: usize,
    /// Forcing frequency Ω (rad/s).
    pub omega: f64,
    /// The (last) iterate `x₀ = [u; v]` at `t₀`.
    pub state: Vec<f64>,
    /// Floquet multipliers: eigenvalues of `Φ` at `state`, by decreasing modulus. Empty if the
    /// monodromy could not be evaluated there.
    pub multipliers: Vec<c64>,
    /// The monodromy matrix at `state` (2n × 2n; empty if not evaluated).
    pub monodromy: Mat<f64>,
    /// Stability and critical multipliers (of `multipliers`).
    pub classification: FloquetClassification,
    /// Newton steps taken.
    pub iterations: usize,
    /// Flow evaluations (each one monodromy over `P`), line-search trials included.
    pub evaluations: usize,
    /// `‖G(state)‖_Ω / size`.
    pub residual: f64,
    /// Orbit size (m): `max ‖x(t)‖_Ω` over the period's output instants.
    pub size: f64,
    /// Orbit amplitude (m): `max_k ‖x(t_k) − x̄‖_Ω` over the period's output instants `t_k`,
    /// `x̄` their mean (the vibration without the static offset; `A` for `u = A cos Ωt`).
    pub amplitude: f64,
    /// Half the peak-to-peak excursion `(max_k u_i − min_k u_i)/2` of every displacement DOF
    /// `i` over the same instants (length n; empty if not evaluated).
    pub dof_amplitude: Vec<f64>,
    /// Switches along the orbit over one period `P`.
    pub switches: usize,
    /// Smallest `|ṡ|` at a switch over `P`, relative to `Ω · size` (∞ without switches). Small
    /// values (≲ 10⁻⁶) mean a near-grazing orbit whose multipliers are ill-conditioned.
    pub min_crossing_speed: f64,
}

impl Shooting {
    /// The stable / unstable verdict of the multipliers (false if not converged).
    pub fn stable(&self) -> bool {
        self.converged && self.classification.stable
    }

    /// Largest multiplier modulus.
    pub fn max_modulus(&self) -> f64 {
        self.classification.max_modulus
    }

    /// Evidence for the verdict classifier ([`crate::analysis::verdict::classify`]).
    pub fn evidence(&self) -> FloquetEvidence {
        FloquetEvidence {
            period: self.periods,
            converged: self.converged,
            multipliers: self.multipliers.iter().map(|m| (m.re, m.im)).collect(),
        }
    }
}

/// One evaluation of the period map (used by continuation's corrector too).
#[derive(Clone)]
pub(crate) struct Eval {
    /// `φ_P(t₀, x₀)`.
    pub end: Vec<f64>,
    /// Monodromy matrix `Φ`.
    pub phi: Mat<f64>,
    /// `max ‖x(t_k)‖_Ω` over the output instants (and `x₀`).
    pub size: f64,
    /// `max ‖x(t_k) − x̄‖_Ω`.
    pub amplitude: f64,
    /// Half peak-to-peak of every displacement.
    pub dof_amplitude: Vec<f64>,
    pub switches: usize,
    pub min_sd: f64,
}

/// The system whose periodic orbits are shot, with the engine of its period map: the exact
/// propagator (piecewise-affine laws at constant speed) or the implicit integrator (any force
/// element at constant speed; its map and monodromy: [`crate::solve::implicit::period_map`]).
#[derive(Debug)]
pub enum PeriodicSystem {
    /// Exact propagator and its exact monodromy.
    Exact(PiecewiseSystem),
    /// Implicit Radau IIA integrator with these tolerances and its discrete tangent.
    Implicit(NonlinearSystem, ImplicitOptions),
}

impl From<PiecewiseSystem> for PeriodicSystem {
    fn from(s: PiecewiseSystem) -> Self {
        PeriodicSystem::Exact(s)
    }
}

impl PeriodicSystem {
    /// `"exact"` or `"implicit"`: the engine that runs.
    pub fn integrator(&self) -> &'static str {
        match self {
            PeriodicSystem::Exact(_) => "exact",
            PeriodicSystem::Implicit(..) => "implicit",
        }
    }
}

enum Engine {
    Exact {
        prop: ExactPropagator,
        laws: Vec<Vec<(usize, f64)>>,
    },
    Implicit {
        sys: Box<NonlinearSystem>,
        io: ImplicitOptions,
        step: StepOptions,
    },
}

/// A prepared shooting problem: one propagator for one system, reused across Newton iterations
/// (and by continuation's bisection).
pub struct Shooter {
    engine: Engine,
    n: usize,
    omega: f64,
    opts: ShootingOptions,
}

impl Shooter {
    /// Precompute the propagator of `sys` for `opts`. Errors: [`Error::Input`] for bad options
    /// (Ω ≤ 0, zero periods or steps); [`Error::Numerical`] from the propagator.
    pub fn new(sys: &PiecewiseSystem, opts: &ShootingOptions) -> Result<Self> {
        Self::new_with(sys, opts, None)
    }

    /// [`Shooter::new`] with the regimes' modal data from `cache` where their inputs repeat
    /// ([`ExactPropagator::new_cached`]; the same shooter).
    fn new_with(
        sys: &PiecewiseSystem,
        opts: &ShootingOptions,
        cache: Option<&mut RegimeCache>,
    ) -> Result<Self> {
        Self::check(sys.omega, opts)?;
        let mut step = opts.step.clone();
        step.dt = Some(2.0 * PI / sys.omega / opts.steps_per_period as f64);
        let prop = match cache {
            Some(c) => ExactPropagator::new_cached(sys, &step, c)?,
            None => ExactPropagator::new(sys, &step)?,
        };
        Ok(Shooter {
            engine: Engine::Exact {
                prop,
                laws: sys
                    .laws
                    .iter()
                    .map(|l| l.functional.terms.clone())
                    .collect(),
            },
            n: sys.n(),
            omega: sys.omega,
            opts: opts.clone(),
        })
    }

    /// The shooter of either engine ([`PeriodicSystem`]). The implicit one needs a constant
    /// speed (the period is `n·2π/Ω`); its orbits have no switching functional, so
    /// [`Shooting::min_crossing_speed`] is ∞ there.
    pub fn of(sys: PeriodicSystem, opts: &ShootingOptions) -> Result<Self> {
        Self::of_with(sys, opts, None)
    }

    /// [`Shooter::of`] with the exact engine's regimes from `cache` where their inputs repeat
    /// (the same shooter; continuation sets up one per parameter value it tries).
    pub fn of_cached(
        sys: PeriodicSystem,
        opts: &ShootingOptions,
        cache: &mut RegimeCache,
    ) -> Result<Self> {
        Self::of_with(sys, opts, Some(cache))
    }

    fn of_with(
        sys: PeriodicSystem,
        opts: &ShootingOptions,
        cache: Option<&mut RegimeCache>,
    ) -> Result<Self> {
        match sys {
            PeriodicSystem::Exact(s) => Self::new_with(&s, opts, cache),
            PeriodicSystem::Implicit(sys, io) => {
                if !sys.speed.is_constant() {
                    return Err(Error::input(
                        "shooting: the implicit system must run at a constant speed",
                    ));
                }
                let omega = sys.speed.omega(0.0);
                Self::check(omega, opts)?;
                let mut step = opts.step.clone();
                step.dt = Some(2.0 * PI / omega / opts.steps_per_period as f64);
                Ok(Shooter {
                    n: sys.n(),
                    engine: Engine::Implicit {
                        sys: Box::new(sys),
                        io,
                        step,
                    },
                    omega,
                    opts: opts.clone(),
                })
            }
        }
    }

    /// `"exact"` or `"implicit"`.
    pub fn integrator(&self) -> &'static str {
        match self.engine {
            Engine::Exact { .. } => "exact",
            Engine::Implicit { .. } => "implicit",
        }
    }

    fn check(omega: f64, opts: &ShootingOptions) -> Result<()> {
        if !(omega > 0.0 && omega.is_finite()) {
            return Err(Error::input(format!(
                "shooting: the forcing frequency Ω = {omega} must be positive (the period is \
                 n·2π/Ω)"
            )));
        }
        if opts.periods == 0 || opts.steps_per_period == 0 || opts.max_iterations == 0 {
            return Err(Error::input(
                "shooting: periods, steps_per_period and max_iterations must be positive",
            ));
        }
        if !(opts.tol > 0.0 && opts.min_damping > 0.0 && opts.min_damping <= 1.0) {
            return Err(Error::input(
                "shooting: tol must be positive and min_damping in (0, 1]",
            ));
        }
        Ok(())
    }

    /// Orbit period `P` (s).
    pub fn period(&self) -> f64 {
        self.opts.periods as f64 * 2.0 * PI / self.omega
    }

    /// The scaled norm `‖x‖_Ω` (module documentation).
    pub fn norm(&self, x: &[f64]) -> f64 {
        let n = self.n;
        let w = 1.0 / self.omega;
        (x[..n].iter().map(|u| u * u).sum::<f64>()
            + x[n..].iter().map(|v| (v * w) * (v * w)).sum::<f64>())
        .sqrt()
    }

    /// Flow and monodromy over `P` from `x0`, with the orbit size and the switch speeds.
    pub(crate) fn eval(&self, x0: &[f64]) -> Result<Eval> {
        let nn = 2 * self.n;
        let steps = (self.opts.periods * self.opts.steps_per_period) as u64;
        let mut size = self.norm(x0);
        let mut switches = 0;
        let mut min_sd = f64::INFINITY;
        let (x, phi, samples) = match &self.engine {
            Engine::Exact { prop, laws } => {
                let mut st = prop.stepper(self.opts.t0, x0)?;
                st.set_tangent(&Mat::<f64>::identity(nn, nn));
                let mut x = vec![0.0; nn];
                let mut samples: Vec<f64> = Vec::with_capacity(nn * steps as usize);
                while st.sample_index() < steps {
                    match st.step()? {
                        StepEvent::Switch { law, .. } => {
                            switches += 1;
                            st.state(&mut x);
                            let sd: f64 = laws[law].iter().map(|&(i, c)| c * x[self.n + i]).sum();
                            min_sd = min_sd.min(sd.abs());
                        }
                        StepEvent::Sample { .. } => {
                            st.state(&mut x);
                            samples.extend_from_slice(&x);
                        }
                    }
                }
                let phi = tangent_matrix(&mut st)?;
                st.state(&mut x);
                (x, phi, samples)
            }
            Engine::Implicit { sys, io, step } => {
                let r = period_map(sys, io, step, self.opts.t0, x0, steps, true)?;
                switches = r.switches;
                (r.end, r.monodromy.expect("asked for"), r.samples)
            }
        };
        for xk in samples.chunks(nn) {
            size = size.max(self.norm(xk));
        }
        if !(x.iter().all(|v| v.is_finite()) && phi.norm_max().is_finite()) {
            return Err(Error::numerical(
                "shooting: non-finite state or monodromy matrix",
            ));
        }
        let k = (samples.len() / nn).max(1) as f64;
        let mean: Vec<f64> = (0..nn)
            .map(|i| samples.iter().skip(i).step_by(nn).sum::<f64>() / k)
            .collect();
        let mut d = vec![0.0; nn];
        let amplitude = samples
            .chunks(nn)
            .map(|xk| {
                for i in 0..nn {
                    d[i] = xk[i] - mean[i];
                }
                self.norm(&d)
            })
            .fold(0.0, f64::max);
        let dof_amplitude = (0..self.n)
            .map(|i| {
                let (lo, hi) = samples
                    .iter()
                    .skip(i)
                    .step_by(nn)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &u| {
                        (a.min(u), b.max(u))
                    });
                0.5 * (hi - lo).max(0.0)
            })
            .collect();
        Ok(Eval {
            end: x,
            phi,
            size,
            amplitude,
            dof_amplitude,
            switches,
            min_sd,
        })
    }

    /// The end state `φ_P(t₀, x₀)` alone, without the monodromy matrix (a finite difference
    /// of the map in a parameter needs only this).
    pub(crate) fn flow(&self, x0: &[f64]) -> Result<Vec<f64>> {
        let steps = (self.opts.periods * self.opts.steps_per_period) as u64;
        let x = match &self.engine {
            Engine::Exact { prop, .. } => {
                let mut st = prop.stepper(self.opts.t0, x0)?;
                while st.sample_index() < steps {
                    st.step()?;
                }
                let mut x = vec![0.0; 2 * self.n];
                st.state(&mut x);
                x
            }
            Engine::Implicit { sys, io, step } => {
                period_map(sys, io, step, self.opts.t0, x0, steps, false)?.end
            }
        };
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::numerical("shooting: non-finite state"));
        }
        Ok(x)
    }

    /// Forcing frequency Ω (rad/s) of the system.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Options the shooter was built with.
    pub fn options(&self) -> &ShootingOptions {
        &self.opts
    }

    /// The [`Shooting`] report of the orbit `x` whose map evaluation is `ev` (residual norm
    /// `gnorm`), converged by the caller's own criterion after `iterations` Newton steps and
    /// `evaluations` map evaluations elsewhere.
    pub(crate) fn report(
        &self,
        x: &[f64],
        ev: Eval,
        gnorm: f64,
        iterations: usize,
        evaluations: usize,
    ) -> Result<Shooting> {
        let mut out = self.blank(x);
        out.iterations = iterations;
        out.evaluations = evaluations;
        out.converged = true;
        self.finish(&mut out, x, ev, gnorm)?;
        Ok(out)
    }

    fn blank(&self, x_start: &[f64]) -> Shooting {
        let opts = &self.opts;
        Shooting {
            converged: false,
            failure: None,
            t0: opts.t0,
            period: self.period(),
            periods: opts.periods,
            omega: self.omega,
            state: x_start.to_vec(),
            multipliers: Vec::new(),
            monodromy: Mat::zeros(0, 0),
            classification: classify_multipliers::<(f64, f64)>(&[], &opts.floquet),
            iterations: 0,
            evaluations: 0,
            residual: f64::INFINITY,
            size: f64::NAN,
            amplitude: f64::NAN,
            dof_amplitude: Vec::new(),
            switches: 0,
            min_crossing_speed: f64::INFINITY,
        }
    }

    /// Solve `G(x₀) = 0` by damped Newton from `x_start` (e.g. the end of a time run, taken at
    /// a time congruent to [`ShootingOptions::t0`] modulo the forcing period).
    pub fn solve(&self, x_start: &[f64]) -> Result<Shooting> {
        let nn = 2 * self.n;
        if x_start.len() != nn {
            return Err(Error::input(format!(
                "shooting: start state has length {}, expected 2n = {nn}",
                x_start.len()
            )));
        }
        if !x_start.iter().all(|v| v.is_finite()) {
            return Err(Error::input("shooting: start state is not finite"));
        }
        let mut out = self.blank(x_start);
        out.evaluations += 1;
        let ev = match self.eval(x_start) {
            Ok(e) => e,
            Err(Error::Numerical(m)) => {
                out.failure = Some(ShootingFailure::Propagation(m));
                return Ok(out);
            }
            Err(e) => return Err(e),
        };
        self.newton(out, x_start, ev)
    }

    /// [`Shooter::solve`] from `x_start` whose map evaluation `ev` is already known.
    pub(crate) fn solve_from(&self, x_start: &[f64], ev: Eval) -> Result<Shooting> {
        let mut out = self.blank(x_start);
        out.evaluations += 1;
        self.newton(out, x_start, ev)
    }

    fn newton(&self, mut out: Shooting, x_start: &[f64], ev: Eval) -> Result<Shooting> {
        let nn = 2 * self.n;
        let opts = &self.opts;
        let mut x = x_start.to_vec();
        let mut ev = ev;
        let mut g: Vec<f64> = (0..nn).map(|i| ev.end[i] - x[i]).collect();
        let mut gnorm = self.norm(&g);
        // Residual after each accepted iteration (index = iteration count), for the stall test.
        let mut history = vec![gnorm];
        loop {
            let size = ev.size.max(opts.abs_scale);
            let converged = gnorm <= opts.tol * size;
            let window = opts.stall_window;
            if window > 0 && !converged && out.failure.is_none() && history.len() > window {
                let reduction = history[history.len() - 1 - window] / gnorm;
                if reduction < STALL_FACTOR {
                    out.failure = Some(ShootingFailure::Stalled {
                        residual: gnorm / size,
                        reduction,
                        window,
                    });
                }
            }
            if converged || out.failure.is_some() || out.iterations >= opts.max_iterations {
                self.finish(&mut out, &x, ev, gnorm)?;
                out.converged = converged;
                if !converged && out.failure.is_none() {
                    out.failure = Some(ShootingFailure::MaxIterations);
                }
                if converged {
                    out.failure = None;
                }
                return Ok(out);
            }
            // Newton direction: (Φ − I) Δ = −G.
            let mut jac = ev.phi.clone();
            for i in 0..nn {
                jac[(i, i)] -= 1.0;
            }
            let rhs = Mat::<f64>::from_fn(nn, 1, |i, _| -g[i]);
            let delta = jac.partial_piv_lu().solve(&rhs);
            let delta: Vec<f64> = (0..nn).map(|i| delta[(i, 0)]).collect();
            if !delta.iter().all(|d| d.is_finite()) {
                out.failure = Some(ShootingFailure::SingularJacobian);
                continue;
            }
            out.iterations += 1;
            // Backtracking line search.
            let mut lambda = 1.0;
            let mut accepted = None;
            while lambda >= opts.min_damping {
                let xt: Vec<f64> = (0..nn).map(|i| x[i] + lambda * delta[i]).collect();
                out.evaluations += 1;
                match self.eval(&xt) {
                    Ok(et) => {
                        let gt: Vec<f64> = (0..nn).map(|i| et.end[i] - xt[i]).collect();
                        let gtn = self.norm(&gt);
                        if gtn.is_finite() && gtn <= (1.0 - 1e-4 * lambda) * gnorm {
                            accepted = Some((xt, et, gt, gtn));
                            break;
                        }
                    }
                    Err(Error::Numerical(_)) => {}
                    Err(e) => return Err(e),
                }
                lambda *= 0.5;
            }
            match accepted {
                Some((xt, et, gt, gtn)) => {
                    x = xt;
                    ev = et;
                    g = gt;
                    gnorm = gtn;
                    history.push(gnorm);
                }
                None => out.failure = Some(ShootingFailure::LineSearch),
            }
        }
    }

    fn finish(&self, out: &mut Shooting, x: &[f64], ev: Eval, gnorm: f64) -> Result<()> {
        let size = ev.size.max(self.opts.abs_scale);
        let mut mu = crate::linalg::eigenvalues(&ev.phi)?;
        mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
        out.classification = classify_multipliers(&mu, &self.opts.floquet);
        out.multipliers = mu;
        out.monodromy = ev.phi;
        out.state = x.to_vec();
        out.residual = gnorm / size;
        out.size = size;
        out.amplitude = ev.amplitude;
        out.dof_amplitude = ev.dof_amplitude;
        out.switches = ev.switches;
        out.min_crossing_speed = ev.min_sd / (self.omega * size);
        Ok(())
    }
}

/// Shoot a P`n` orbit of `sys` from `x_start` (see the module documentation).
pub fn shoot(sys: &PiecewiseSystem, x_start: &[f64], opts: &ShootingOptions) -> Result<Shooting> {
    Shooter::new(sys, opts)?.solve(x_start)
}
