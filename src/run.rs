//! One nonlinear run at one operating point: model → solver → analyses → verdict.
//!
//! This is the unit of work of `simulate`, of every sweep point and of the reproduction:
//! integrate from the initial state through `transient` revolutions, record `revs` revolutions
//! at `samples_per_rev` samples each, take the once-per-revolution Poincaré section (exact: the
//! solver samples at the instants themselves), the amplitude spectrum in orders of 1X, the
//! largest Lyapunov exponent from the exact tangent dynamics, and classify the motion.

use crate::analysis::{self, Classification, Evidence, PoincareOptions, SpectralEvidence};
use crate::error::{Error, Result};
use crate::model::{Model, NodeDof};
use crate::solve::{
    self, ExactPropagator, Initial, LyapunovOptions, Method, RunOptions, StepOptions,
};
use serde::Serialize;

/// What to run. Defaults in [`RunSpec::new`].
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Running speed (r/min), > 0.
    pub speed_rpm: f64,
    /// Recorded revolutions (default 1200, a multiple of 1…6, 8, 10, 12, 15, 16 so that the
    /// lines of those periods fall exactly on spectrum bins; ≥ 1000 for the 0–1 test).
    pub revs: usize,
    /// Revolutions discarded first (default 500).
    pub transient: usize,
    /// Samples per revolution (default 256).
    pub samples_per_rev: usize,
    /// 1-based node whose motion is recorded and classified (default 26, the right journal).
    pub node: usize,
    /// Integration method; [`Method::Auto`] resolves to the exact propagator for the
    /// piecewise-affine laws of a constant-speed run.
    pub method: Method,
    pub initial: Initial,
    /// Compute the largest Lyapunov exponent (default true).
    pub lyapunov: bool,
    /// Revolutions averaged for the Lyapunov exponent: the last ones of the recorded run, after
    /// 10 % more (10 to 50) that align the perturbation (default 400).
    pub lyapunov_revs: usize,
    /// Confirm a P`n` candidate (n ≤ [`MAX_SHOOTING_PERIOD`]) by shooting on the exact
    /// monodromy matrix and its Floquet multipliers (default true).
    pub floquet: bool,
}

/// Largest period confirmed by shooting (the monodromy costs O(n³) per output step).
pub const MAX_SHOOTING_PERIOD: usize = 16;

impl RunSpec {
    pub fn new(speed_rpm: f64) -> Self {
        RunSpec {
            speed_rpm,
            revs: 1200,
            transient: 500,
            samples_per_rev: 256,
            node: 26,
            method: Method::Exact,
            initial: Initial::Equilibrium,
            lyapunov: true,
            lyapunov_revs: 400,
            floquet: true,
        }
    }
}

/// Largest Lyapunov exponent with its uncertainty (standard error over 10 blocks of the
/// per-revolution finite-time estimates).
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize)]
pub struct LyapunovReport {
    pub per_s: f64,
    pub per_rev: f64,
    pub uncertainty_per_rev: f64,
}

/// The outcome of one run.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub spec_node: usize,
    pub speed_rpm: f64,
    pub samples_per_rev: usize,
    /// Sample instants (s) of the recorded part.
    pub t: Vec<f64>,
    /// Node displacements and velocities (m, m/s).
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub vy: Vec<f64>,
    pub vz: Vec<f64>,
    /// Pedestal displacement (m), when the model has a pedestal.
    pub yp: Option<Vec<f64>>,
    /// Once-per-revolution samples `(y, z)` of the node.
    pub poincare: Vec<[f64; 2]>,
    pub spectrum_y: analysis::Spectrum,
    pub spectrum_z: analysis::Spectrum,
    pub classification: Classification,
    pub evidence: Evidence,
    pub lyapunov: Option<LyapunovReport>,
    /// Regime switches in the recorded part.
    pub switches: usize,
    /// Time spent sliding on a switching surface over the whole run (s; exact method).
    pub sliding_s: f64,
    /// Why the Lyapunov exponent requested is undefined (a grazing on a force jump or a
    /// sliding motion dropped the tangent dynamics); `lyapunov` is `None` then.
    pub lyapunov_undefined: Option<String>,
    /// The method that ran (`"exact"`, `"implicit"`, `"newmark"`).
    pub method: &'static str,
    pub peak_to_peak: [f64; 2],
    pub wall_s: f64,
    /// What was asked for and not delivered, or delivered short, one sentence each (a Lyapunov
    /// exponent or Floquet check the method cannot give, a shortened Lyapunov average, a
    /// skipped 0–1 test, …): printed on stderr by the CLI and reported as `"warnings"` in
    /// the JSON. The one list of a run: solvers and analyses push theirs here.
    pub warnings: Vec<String>,
}

/// Relative spectral line threshold for the verdict evidence (lines below 1 % of the largest
/// are not counted as lines).
const LINE_THRESHOLD: f64 = 0.01;

/// Run one operating point.
pub fn run_point(model: &Model, spec: &RunSpec) -> Result<RunResult> {
    let start = std::time::Instant::now();
    if !(spec.speed_rpm.is_finite() && spec.speed_rpm > 0.0) {
        return Err(Error::input(format!(
            "speed {} r/min: a nonlinear run needs a positive, finite speed",
            spec.speed_rpm
        )));
    }
    if spec.revs == 0 || spec.samples_per_rev < 4 {
        return Err(Error::input("a run needs revs ≥ 1 and samples_per_rev ≥ 4"));
    }
    if spec.node == 0 || spec.node > model.n_nodes() {
        return Err(Error::input(format!(
            "node {} out of range 1..={}",
            spec.node,
            model.n_nodes()
        )));
    }
    let omega = spec.speed_rpm * std::f64::consts::PI / 30.0;
    let period = 2.0 * std::f64::consts::PI / omega;
    let sys = model.system(omega);
    let mut record = vec![
        model.dof(spec.node, NodeDof::Y),
        model.dof(spec.node, NodeDof::Z),
    ];
    if let Some(p) = model.pedestals.first() {
        record.push(p.dof);
    }
    let step = StepOptions {
        dt: Some(period / spec.samples_per_rev as f64),
        ..Default::default()
    };
    let spr = spec.samples_per_rev;
    let opts = RunOptions {
        t0: 0.0,
        step: step.clone(),
        n_samples: spec.revs * spr,
        discard_samples: spec.transient * spr,
        record,
    };
    let at = |e: Error| match e {
        Error::Numerical(m) => Error::numerical(format!("at {} r/min: {m}", spec.speed_rpm)),
        other => other,
    };
    // One propagator serves the run and its Lyapunov exponent (the per-regime precomputation
    // is the same).
    // Every law of a model's PiecewiseSystem is piecewise affine and the speed is constant:
    // `auto` takes the exact propagator.
    // Pedestal laws alone are piecewise affine at constant speed: `auto` takes the exact
    // propagator; `[[fault]]` elements run on the implicit integrator only.
    let method = spec.method.resolve(!model.has_faults());
    if model.has_faults() && !matches!(method, Method::Implicit(_)) {
        let names: Vec<&str> = model.faults.iter().map(|f| f.name()).collect();
        return Err(Error::input(format!(
            "--method {}: the case's faults ({}) run on the implicit integrator only; use \
             --method implicit or auto",
            method.name(),
            names.join(", ")
        )));
    }
    let prop = match method {
        Method::Exact => Some(ExactPropagator::new(&sys, &step).map_err(at)?),
        _ => None,
    };
    let lopts = LyapunovOptions {
        renormalise_every: spr,
        discard_intervals: (spec.lyapunov_revs / 10).clamp(10, 50),
        intervals: spec.lyapunov_revs.max(10),
    };
    let (tr, lyap) = match &prop {
        Some(p) if spec.lyapunov => {
            let (tr, l) =
                solve::simulate_exact_with_lyapunov(p, &sys, &spec.initial, &opts, &lopts)
                    .map_err(at)?;
            (tr, Some(l))
        }
        Some(p) => (
            solve::simulate_exact(p, &sys, &spec.initial, &opts).map_err(at)?,
            None,
        ),
        None => match method {
            Method::Implicit(io) if model.has_faults() => {
                // Start from the linear state of the piecewise system (the faults' forces are
                // not in it); the transient settles the rest.
                let ns = model.nonlinear_system(solve::speed::SpeedProfile::constant(omega));
                let x0 = model
                    .fault_initial_state(omega, &spec.initial)
                    .map_err(at)?;
                let (tr, _) =
                    solve::implicit::simulate_implicit(&ns, &io, &x0, &opts).map_err(at)?;
                (tr, None)
            }
            _ => (
                solve::simulate(&sys, method, &spec.initial, &opts).map_err(at)?,
                None,
            ),
        },
    };
    let mut warnings = Vec::new();
    if !matches!(method, Method::Exact) {
        if spec.lyapunov {
            warnings.push(format!(
                "no Lyapunov exponent: the {} integrator has no tangent dynamics (the exact \
                 propagator has; it runs piecewise-affine laws at constant speed)",
                method.name()
            ));
        }
        if spec.floquet {
            warnings.push(
                "no Floquet check: shooting needs the exact propagator's monodromy (use \
                 --method exact)"
                    .to_string(),
            );
        }
    }
    if let Some(l) = &lyap {
        if l.history.len() < lopts.intervals {
            warnings.push(format!(
                "Lyapunov exponent averaged over {} revolutions instead of {} (the recorded \
                 run is shorter than the {} alignment + {} averaged revolutions: raise --revs)",
                l.history.len(),
                lopts.intervals,
                lopts.discard_intervals,
                lopts.intervals
            ));
        }
    }
    let (y, z) = (tr.disp[0].clone(), tr.disp[1].clone());
    let (vy, vz) = (tr.vel[0].clone(), tr.vel[1].clone());
    let yp = tr.disp.get(2).cloned();
    if y.iter().chain(&z).any(|v| !v.is_finite()) {
        return Err(Error::numerical(format!(
            "at {} r/min: non-finite displacement",
            spec.speed_rpm
        )));
    }
    // Samples are at t0 + (discard + 1 + k)·dt; the section is taken every spr samples from the
    // last sample of each revolution (phase 0 of the forcing).
    let poincare: Vec<[f64; 2]> = (0..spec.revs)
        .map(|r| [y[(r + 1) * spr - 1], z[(r + 1) * spr - 1]])
        .collect();
    let ptp = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        hi - lo
    };
    let peak_to_peak = [ptp(&y), ptp(&z)];
    let spectrum_y = analysis::amplitude_spectrum(&y, spr, analysis::Window::Rectangular)?;
    let spectrum_z = analysis::amplitude_spectrum(&z, spr, analysis::Window::Rectangular)?;

    if tr.unresolved_touches > 0 {
        warnings.push(format!(
            "{} tangencies of a switching surface were below the event-time resolution: no switch was made there",
            tr.unresolved_touches
        ));
    }
    let lyapunov_undefined = lyap.as_ref().and_then(|l| l.undefined.clone());
    if let Some(why) = &lyapunov_undefined {
        warnings.push(format!("Lyapunov exponent undefined: {why}"));
    }
    let lyapunov = lyap
        .filter(|l| l.undefined.is_none())
        .map(|l| lyapunov_report(&l, spec))
        .transpose()
        .map_err(at)?;

    let popts = PoincareOptions {
        scale: Some(
            peak_to_peak[0]
                .hypot(peak_to_peak[1])
                .max(f64::MIN_POSITIVE),
        ),
        ..Default::default()
    };
    let mut evidence = Evidence::from_points(&poincare, &popts, 0)?;
    evidence.lyapunov = lyapunov.map(|l| analysis::Lyapunov {
        per_s: l.per_s,
        per_rev: l.per_rev,
        uncertainty_per_rev: l.uncertainty_per_rev,
    });
    evidence.spectrum = Some(SpectralEvidence {
        peaks: spectrum_y.peaks(LINE_THRESHOLD),
        resolution: 1.0 / spec.revs as f64,
    });
    if spec.floquet && matches!(method, Method::Exact) {
        if let Some(n) = evidence
            .poincare
            .period
            .filter(|&n| n <= MAX_SHOOTING_PERIOD)
        {
            let sopts = analysis::ShootingOptions {
                periods: n,
                t0: tr.final_time,
                ..Default::default()
            };
            // Start from the end of the run, on the settled orbit; a failure is evidence too.
            let sh = analysis::shoot(&sys, &tr.final_state, &sopts).map_err(at)?;
            evidence.floquet = Some(sh.evidence());
        }
    }
    if evidence.zero_one.is_none() {
        warnings.push(format!(
            "0–1 test skipped: {} Poincaré samples (it needs at least {}: raise --revs)",
            poincare.len(),
            analysis::zero_one::MIN_SAMPLES
        ));
    }
    let classification = analysis::classify(&evidence);
    Ok(RunResult {
        spec_node: spec.node,
        speed_rpm: spec.speed_rpm,
        samples_per_rev: spr,
        t: tr.t.clone(),
        y,
        z,
        vy,
        vz,
        yp,
        poincare,
        spectrum_y,
        spectrum_z,
        classification,
        evidence,
        lyapunov,
        switches: tr.switches_recorded,
        sliding_s: tr.sliding_s,
        lyapunov_undefined,
        method: method.name(),
        peak_to_peak,
        wall_s: start.elapsed().as_secs_f64(),
        warnings,
    })
}

/// The report of a Lyapunov estimate; the uncertainty is the standard error of the means of 10
/// blocks of the per-revolution finite-time exponents.
fn lyapunov_report(l: &solve::Lyapunov, spec: &RunSpec) -> Result<LyapunovReport> {
    let period = 60.0 / spec.speed_rpm;
    // Per-interval exponents from the running averages.
    let h = &l.history;
    let per: Vec<f64> = (0..h.len())
        .map(|k| (k as f64 + 1.0) * h[k] - k as f64 * if k > 0 { h[k - 1] } else { 0.0 })
        .collect();
    let blocks = 10.min(per.len()).max(1);
    let size = per.len() / blocks;
    let means: Vec<f64> = (0..blocks)
        .map(|b| per[b * size..(b + 1) * size].iter().sum::<f64>() / size.max(1) as f64)
        .collect();
    let mean = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks.max(2) - 1) as f64;
    let se = (var / blocks as f64).sqrt();
    if !l.per_s.is_finite() {
        return Err(Error::numerical("the Lyapunov exponent is not finite"));
    }
    Ok(LyapunovReport {
        per_s: l.per_s,
        per_rev: l.per_s * period,
        uncertainty_per_rev: se * period,
    })
}
