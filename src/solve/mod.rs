//! Time integration of piecewise-affine systems.
//!
//! ```text
//! M ü + D_r u̇ + K_r u = f_r + Re(f_h e^{iΩt}),   r = regime of s = wᵀu (see [`PiecewiseSystem`])
//! ```
//!
//! * [`Method::Exact`] (default): the event-driven exact propagator ([`exact`]), closed-form
//!   motion inside each regime in modal coordinates, switches located on the closed form by a
//!   branch-and-bound search that does not miss grazing double crossings.
//! * [`Method::Newmark`]: average-acceleration Newmark-β ([`newmark`]) with switch location by
//!   re-stepping, the reference method of the field.
//!
//! Both are *steppers with events*: [`ExactStepper::step`] / [`NewmarkStepper::step`] advance to
//! the next output instant `t₀ + k·dt` or stop at a switch, returning a [`StepEvent`].
//! [`simulate`] drives either over a run and records chosen DOFs. Tangent dynamics (Lyapunov
//! exponent, monodromy matrix) are in [`tangent`]; initial states in [`initial`]; certified
//! Craig–Bampton reduced models, which every engine runs unchanged, in [`reduce`].

pub mod exact;
pub mod implicit;
pub mod initial;
pub mod modal;
mod modal_step;
pub mod newmark;
pub mod reduce;
pub mod regime_cache;
pub mod speed;
pub mod system;
pub mod tangent;

pub use exact::{ExactPropagator, ExactStepper, Side, StepEvent, StepOptions};
pub use implicit::{ImplicitOptions, NonlinearSystem};
pub use initial::{initial_state, static_equilibrium, Initial};
pub use newmark::{NewmarkIntegrator, NewmarkStepper};
pub use regime_cache::RegimeCache;
pub use system::PiecewiseSystem;
pub use tangent::{Lyapunov, LyapunovOptions, Monodromy};

use crate::error::{Error, Result};

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Method {
    /// Exact event-driven propagator (the default).
    #[default]
    Exact,
    /// Newmark-β, average acceleration, nominal `steps_per_period` steps per forcing period
    /// (rounded up so that the step divides the output step).
    Newmark { steps_per_period: usize },
    /// Implicit Radau IIA (order 5) with error control and events ([`implicit`]).
    Implicit(ImplicitOptions),
    /// The exact propagator where it applies (every law piecewise affine, constant speed),
    /// the implicit integrator with these options otherwise; see [`Method::resolve`].
    Auto(ImplicitOptions),
}

impl Method {
    /// The name reported in JSON (`"exact"`, `"newmark"`, `"implicit"`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Newmark { .. } => "newmark",
            Method::Implicit(_) => "implicit",
            Method::Auto(_) => "auto",
        }
    }

    /// The method that runs: `Auto` becomes `Exact` when `exact_applies` (every force law
    /// piecewise affine and the speed constant), `Implicit` otherwise; others are unchanged.
    pub fn resolve(self, exact_applies: bool) -> Method {
        match self {
            Method::Auto(_) if exact_applies => Method::Exact,
            Method::Auto(io) => Method::Implicit(io),
            m => m,
        }
    }
}

/// Options of one run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Start time (s). Default 0. The harmonic load is `Re(f_h e^{iΩt})` in absolute time.
    pub t0: f64,
    /// Stepper options; `step.dt` is the output step (default: forcing period / 256).
    pub step: StepOptions,
    /// Number of recorded samples. Default 25 600 (100 periods at the default step).
    pub n_samples: usize,
    /// Samples integrated but not recorded before the first recorded one (transient).
    /// Default 0. The first recorded sample is at `t0 + (discard_samples + 1)·dt`.
    pub discard_samples: usize,
    /// DOFs whose displacement and velocity are recorded. Default: none.
    pub record: Vec<usize>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            t0: 0.0,
            step: StepOptions::default(),
            n_samples: 25_600,
            discard_samples: 0,
            record: Vec::new(),
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// Sample instants `t0 + k·dt` (s).
    pub t: Vec<f64>,
    /// Recorded DOFs, in the order of [`RunOptions::record`].
    pub record: Vec<usize>,
    /// `disp[i][k]`: displacement of `record[i]` at `t[k]` (m or rad).
    pub disp: Vec<Vec<f64>>,
    /// `vel[i][k]`: velocity of `record[i]` at `t[k]`.
    pub vel: Vec<Vec<f64>>,
    /// Total number of switches (all laws, discarded part included).
    pub switches: usize,
    /// Switches within the recorded part.
    pub switches_recorded: usize,
    /// Final time (s).
    pub final_time: f64,
    /// Final state `[u; v]` (length 2n).
    pub final_state: Vec<f64>,
    /// Final regimes, one per law.
    pub final_regime: Vec<usize>,
    /// Exact method only: tangencies below time resolution (no switch made); 0 for Newmark.
    pub unresolved_touches: usize,
    /// Time spent sliding on a switching surface (s), discarded part included.
    pub sliding_s: f64,
}

/// Run `sys` from `initial` with `method`, recording `opts.record` at `opts.n_samples` instants.
pub fn simulate(
    sys: &PiecewiseSystem,
    method: Method,
    initial: &Initial,
    opts: &RunOptions,
) -> Result<Trajectory> {
    let n = check_record(sys, opts)?;
    let x0 = initial_state(sys, initial)?;
    // A PiecewiseSystem is piecewise affine at constant speed by construction.
    match method.resolve(true) {
        Method::Auto(_) => unreachable!("resolved above"),
        Method::Exact => run_exact(&ExactPropagator::new(sys, &opts.step)?, &x0, opts),
        Method::Newmark { steps_per_period } => {
            let nm = NewmarkIntegrator::new(sys, steps_per_period, &opts.step)?;
            let mut st = nm.stepper(opts.t0, &x0)?;
            let mut tr = run_loop(
                opts,
                n,
                |st: &mut NewmarkStepper| st.step(),
                &mut st,
                each_dof(|s: &NewmarkStepper, d| s.dof(d)),
            )?;
            st.state(&mut tr.final_state);
            tr.final_time = st.time();
            tr.final_regime = st.regime().to_vec();
            Ok(tr)
        }
        Method::Implicit(io) => {
            let ns = NonlinearSystem::from_piecewise(sys);
            Ok(implicit::simulate_implicit(&ns, &io, &x0, opts)?.0)
        }
    }
}

/// [`simulate`] with the exact method on a propagator the caller already built (from the same
/// system and `opts.step`), so that its per-regime precomputation can be reused, e.g. for the
/// Lyapunov exponent of the same run.
pub fn simulate_exact(
    prop: &ExactPropagator,
    sys: &PiecewiseSystem,
    initial: &Initial,
    opts: &RunOptions,
) -> Result<Trajectory> {
    check_record(sys, opts)?;
    run_exact(prop, &initial_state(sys, initial)?, opts)
}

/// The number of DOF, after checking that every recorded DOF exists.
fn check_record(sys: &PiecewiseSystem, opts: &RunOptions) -> Result<usize> {
    let n = sys.n();
    if let Some(&bad) = opts.record.iter().find(|&&d| d >= n) {
        return Err(Error::input(format!(
            "recorded DOF {bad} out of range (n = {n})"
        )));
    }
    Ok(n)
}

/// [`simulate_exact`] with the largest Lyapunov exponent of the same trajectory, in one pass:
/// the perturbation is carried over the last `lyap.discard_intervals + lyap.intervals`
/// renormalisation intervals of the run (from the start when the run is shorter), so the
/// exponent belongs to the very segment the samples describe and costs no extra revolutions.
pub fn simulate_exact_with_lyapunov(
    prop: &ExactPropagator,
    sys: &PiecewiseSystem,
    initial: &Initial,
    opts: &RunOptions,
    lyap: &LyapunovOptions,
) -> Result<(Trajectory, Lyapunov)> {
    check_record(sys, opts)?;
    let x0 = initial_state(sys, initial)?;
    let total = (opts.discard_samples + opts.n_samples) as u64;
    let span = ((lyap.discard_intervals + lyap.intervals) * lyap.renormalise_every) as u64;
    let begin = total.saturating_sub(span);
    let mut st = prop.stepper(opts.t0, &x0)?;
    // Stride over the transient up to where the perturbation starts to be carried.
    st.coarse_until(begin.min(opts.discard_samples as u64));
    let mut ben: Option<tangent::Benettin> = None;
    let mut tr = run_loop(
        opts,
        x0.len() / 2,
        |st: &mut ExactStepper| {
            if ben.is_none() && st.sample_index() >= begin {
                ben = Some(tangent::Benettin::start(st, lyap)?);
            }
            let ev = st.step()?;
            if let Some(b) = ben.as_mut() {
                b.after_step(st)?;
            }
            Ok(ev)
        },
        &mut st,
        |s: &ExactStepper, ds: &[usize], out: &mut [(f64, f64)]| s.dofs(ds, out),
    )?;
    finish_exact(&st, &mut tr);
    let ben = ben.ok_or_else(|| Error::input("Lyapunov: the run has no samples"))?;
    let l = ben.finish(&st, prop.omega)?;
    Ok((tr, l))
}

fn run_exact(prop: &ExactPropagator, x0: &[f64], opts: &RunOptions) -> Result<Trajectory> {
    let mut st = prop.stepper(opts.t0, x0)?;
    st.coarse_until(opts.discard_samples as u64);
    let mut tr = run_loop(
        opts,
        x0.len() / 2,
        |st: &mut ExactStepper| st.step(),
        &mut st,
        |s: &ExactStepper, ds: &[usize], out: &mut [(f64, f64)]| s.dofs(ds, out),
    )?;
    finish_exact(&st, &mut tr);
    Ok(tr)
}

/// Final state, time, regimes and unresolved touches of an exact run.
fn finish_exact(st: &ExactStepper, tr: &mut Trajectory) {
    st.state(&mut tr.final_state);
    tr.final_time = st.time();
    tr.final_regime = st.regime().to_vec();
    tr.unresolved_touches = st.unresolved_touches();
    tr.sliding_s = st.sliding_time();
}

/// The recorded values of [`run_loop`] from a stepper's one-DOF read.
pub(crate) fn each_dof<S>(
    dof: impl Fn(&S, usize) -> (f64, f64),
) -> impl Fn(&S, &[usize], &mut [(f64, f64)]) {
    move |s, ds, out| {
        for (o, &d) in out.iter_mut().zip(ds) {
            *o = dof(s, d);
        }
    }
}

fn run_loop<S>(
    opts: &RunOptions,
    n: usize,
    mut step: impl FnMut(&mut S) -> Result<StepEvent>,
    st: &mut S,
    dofs: impl Fn(&S, &[usize], &mut [(f64, f64)]),
) -> Result<Trajectory> {
    let nrec = opts.record.len();
    let mut tr = Trajectory {
        t: Vec::with_capacity(opts.n_samples),
        record: opts.record.clone(),
        // One `with_capacity` per record: `vec![v; n]` clones `v`, and a clone of an empty
        // vector has no capacity (all but the first grew by doubling, copying as they went).
        disp: (0..nrec)
            .map(|_| Vec::with_capacity(opts.n_samples))
            .collect(),
        vel: (0..nrec)
            .map(|_| Vec::with_capacity(opts.n_samples))
            .collect(),
        switches: 0,
        switches_recorded: 0,
        final_time: opts.t0,
        final_state: vec![0.0; 2 * n],
        final_regime: Vec::new(),
        unresolved_touches: 0,
        sliding_s: 0.0,
    };
    let total = opts.discard_samples + opts.n_samples;
    let mut values = vec![(0.0, 0.0); nrec];
    let mut done = 0usize;
    while done < total {
        match step(st)? {
            StepEvent::Sample { k, t } => {
                // The sample index, not a count: an exact run strides over its transient.
                done = k as usize;
                if done > opts.discard_samples {
                    tr.t.push(t);
                    dofs(st, &opts.record, &mut values);
                    for (i, &(u, v)) in values.iter().enumerate() {
                        tr.disp[i].push(u);
                        tr.vel[i].push(v);
                    }
                }
            }
            StepEvent::Switch { .. } => {
                tr.switches += 1;
                if done >= opts.discard_samples {
                    tr.switches_recorded += 1;
                }
            }
        }
    }
    Ok(tr)
}
