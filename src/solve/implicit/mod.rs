//! The implicit, adaptive, error-controlled integrator for nonlinear force elements and varying
//! speed: Radau IIA of order 5 on the second-order system, with event location and dense
//! output at the requested instants.
//!
//! * [`NonlinearSystem`] — the equations (linear part, speed profile, unbalance, elements);
//! * [`ImplicitStepper`] — the stepper with events, returning [`StepEvent`]s like the exact and
//!   Newmark steppers;
//! * [`simulate_implicit`] — a whole run recorded at `t0 + k·dt`, as [`crate::solve::simulate`].
//!
//! Why Radau IIA written here rather than a crate: see docs/theory.md, "Implicit integrator".

mod dense;
mod period;
mod problem;
mod radau;
pub mod sparse;
mod stepper;

pub use period::{period_map, PeriodRun};
pub use problem::{NonlinearSystem, UnbalanceLoad};
pub use radau::{hermite5, Tableau};
pub use stepper::{ImplicitStepper, StepperStats};

use super::tangent::{Benettin, Lyapunov, LyapunovOptions};
use super::{each_dof, run_loop, RunOptions, StepEvent, Trajectory};
use crate::error::Result;

/// Tolerances of the implicit integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitOptions {
    /// Relative tolerance. Default `1e-6`.
    pub rtol: f64,
    /// Absolute tolerance on displacements (m or rad); velocities use `atol·ω_ref`, `ω_ref` the
    /// largest speed of the run (rad/s, at least 1). Default `1e-9`.
    pub atol: f64,
    /// Largest step (s). Default: 1/16 of the forcing period at the largest speed.
    pub h_max: Option<f64>,
}

impl Default for ImplicitOptions {
    fn default() -> Self {
        ImplicitOptions {
            rtol: 1e-6,
            atol: 1e-9,
            h_max: None,
        }
    }
}

/// [`simulate_implicit`] with the largest Lyapunov exponent of the same trajectory, in one
/// pass as [`crate::solve::simulate_exact_with_lyapunov`]: one perturbation is carried by the
/// discrete tangent of the Radau step (and the saltation map at switches) over the last
/// `lyap.discard_intervals + lyap.intervals` renormalisation intervals of the run. `omega`
/// (rad/s) converts the exponent to one per forcing period.
pub fn simulate_implicit_with_lyapunov(
    sys: &NonlinearSystem,
    iopts: &ImplicitOptions,
    x0: &[f64],
    opts: &RunOptions,
    lyap: &LyapunovOptions,
    omega: f64,
) -> Result<(Trajectory, StepperStats, Lyapunov)> {
    let n = sys.n();
    if let Some(&bad) = opts.record.iter().find(|&&d| d >= n) {
        return Err(crate::error::Error::input(format!(
            "recorded DOF {bad} out of range (n = {n})"
        )));
    }
    let total = (opts.discard_samples + opts.n_samples) as u64;
    let span = ((lyap.discard_intervals + lyap.intervals) * lyap.renormalise_every) as u64;
    let begin = total.saturating_sub(span);
    let mut st = ImplicitStepper::new(sys, iopts, &opts.step, opts.t0, x0)?;
    let mut ben: Option<Benettin> = None;
    let mut tr = run_loop(
        opts,
        n,
        |st: &mut ImplicitStepper| {
            if ben.is_none() && st.sample_index() >= begin {
                ben = Some(Benettin::start(st, lyap)?);
            }
            let ev = st.step()?;
            if let Some(b) = ben.as_mut() {
                b.after_step(st)?;
            }
            Ok(ev)
        },
        &mut st,
        each_dof(|s: &ImplicitStepper, d| s.dof(d)),
    )?;
    st.state(&mut tr.final_state);
    tr.final_time = st.time();
    tr.final_regime = st.modes().to_vec();
    let ben = ben.ok_or_else(|| crate::error::Error::input("Lyapunov: the run has no samples"))?;
    let l = ben.finish(&st, omega)?;
    Ok((tr, st.stats(), l))
}

/// Run `sys` from `x0 = [u; v]` with the implicit integrator, recording `opts.record` at
/// `opts.n_samples` instants; also returns the work counters.
pub fn simulate_implicit(
    sys: &NonlinearSystem,
    iopts: &ImplicitOptions,
    x0: &[f64],
    opts: &RunOptions,
) -> Result<(Trajectory, StepperStats)> {
    let n = sys.n();
    if let Some(&bad) = opts.record.iter().find(|&&d| d >= n) {
        return Err(crate::error::Error::input(format!(
            "recorded DOF {bad} out of range (n = {n})"
        )));
    }
    let mut st = ImplicitStepper::new(sys, iopts, &opts.step, opts.t0, x0)?;
    let mut tr = run_loop(
        opts,
        n,
        |st: &mut ImplicitStepper| st.step(),
        &mut st,
        each_dof(|s: &ImplicitStepper, d| s.dof(d)),
    )?;
    st.state(&mut tr.final_state);
    tr.final_time = st.time();
    tr.final_regime = st.modes().to_vec();
    let _ = StepEvent::Sample { k: 0, t: 0.0 };
    Ok((tr, st.stats()))
}
