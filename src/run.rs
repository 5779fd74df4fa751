//! One nonlinear run at one operating point: model → solver → analyses → verdict.
//!
//! This is the unit of work of `simulate`, of every sweep point and of the reproduction:
//! integrate from the initial state through `transient` revolutions, record `revs` revolutions
//! at `samples_per_rev` samples each, take the once-per-revolution Poincaré section (exact: the
//! solver samples at the instants themselves), the amplitude spectrum in orders of 1X, the
//! largest Lyapunov exponent from the tangent dynamics (exact propagator or the implicit
//! integrator's discrete tangent), and classify the motion.

use crate::analysis::{
    self, Classification, Evidence, PeriodicSystem, PoincareOptions, SpectralEvidence,
};
use crate::error::{Error, Result};
use crate::model::{Model, NodeDof};
use crate::solve::reduce::{self, ModelInfo, ReduceOptions};
use crate::solve::{
    self, ExactPropagator, Initial, LyapunovOptions, Method, RunOptions, StepOptions,
};
use serde::Serialize;
use std::mem::take;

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
    /// Confirm a P`n` candidate (n ≤ [`MAX_SHOOTING_PERIOD`]) by shooting on the monodromy
    /// matrix and its Floquet multipliers: the exact propagator's, or the implicit
    /// integrator's discrete tangent (default true).
    pub floquet: bool,
    /// Full or certified reduced model (default `auto`, tolerance 1e-6; see
    /// [`crate::solve::reduce`]).
    pub reduce: ReduceOptions,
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
            reduce: ReduceOptions::default(),
        }
    }
}

/// What a run of `spec` will deliver short, known before it starts, one sentence each: the
/// 0–1 test needs [`analysis::zero_one::MIN_SAMPLES`] recorded revolutions (with fewer, every
/// chaotic motion is "undetermined"), and the Lyapunov exponent averages over the last
/// alignment + `lyapunov_revs` revolutions of the run. The CLI prints these on stderr at the
/// start, so that a long run does not keep them for its end (where [`RunResult::warnings`]
/// repeats them as they came out).
pub fn foreseen_warnings(spec: &RunSpec) -> Vec<String> {
    let mut w = Vec::new();
    let need = analysis::zero_one::MIN_SAMPLES;
    if spec.revs < need {
        w.push(format!(
            "{} recorded revolutions: the 0–1 test needs at least {need} and will be skipped, \
             so chaos cannot be confirmed and a chaotic motion reads \"undetermined\"",
            spec.revs
        ));
    }
    if spec.lyapunov && !matches!(spec.method, Method::Newmark { .. } | Method::Implicit(_)) {
        let align = (spec.lyapunov_revs / 10).clamp(10, 50);
        let want = spec.lyapunov_revs.max(10);
        let have = spec.revs + spec.transient;
        if have < align + want {
            w.push(format!(
                "the Lyapunov exponent will average fewer than {want} revolutions: the run \
                 ({} transient + {} recorded) is shorter than the {align} alignment + {want} \
                 averaged revolutions",
                spec.transient, spec.revs
            ));
        }
    }
    w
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
    /// Why the Lyapunov exponent requested is undefined (a grazing that crosses a force jump
    /// dropped the tangent dynamics; sliding carries them); `lyapunov` is `None` then.
    pub lyapunov_undefined: Option<String>,
    /// The contact elements of the model (rub), one report each, in fault order.
    pub contacts: Vec<ContactReport>,
    /// The method that ran (`"exact"`, `"implicit"`, `"newmark"`).
    pub method: &'static str,
    /// The model that ran (full or reduced, with its certificate).
    pub model: ModelInfo,
    pub peak_to_peak: [f64; 2],
    pub wall_s: f64,
    /// What was asked for and not delivered, or delivered short, one sentence each (a Lyapunov
    /// exponent or Floquet check the method cannot give, a shortened Lyapunov average, a
    /// skipped 0–1 test, …): printed on stderr by the CLI and reported as `"warnings"` in
    /// the JSON. The one list of a run: solvers and analyses push theirs here.
    pub warnings: Vec<String>,
}

/// What a run records of one contact element ([`crate::fault::ForceElement::contact_force`]).
#[derive(Debug, Clone)]
pub struct ContactReport {
    /// The element's name, e.g. `rub at node 3`.
    pub name: String,
    /// Normal contact force at each recorded sample (N, ≥ 0).
    pub force_n: Vec<f64>,
    /// Fraction of the recorded samples in contact (force > 0).
    pub fraction: f64,
    /// Largest normal force over the recorded samples (N).
    pub max_force_n: f64,
    /// The clearance circle when the element acts on the recorded node (for its orbit figure).
    /// A flexible stator's circle is centred at the ring's mean position over the recorded
    /// samples (`centre` = rest position + mean ring displacement; `moves_with` kept).
    pub circle: Option<crate::fault::ClearanceCircle>,
    /// A flexible stator ring's mean displacement `(y, z)` from its rest position over the
    /// recorded samples, and the largest distance of the ring from that mean (m).
    pub ring_mean: Option<[f64; 2]>,
    pub ring_excursion_m: Option<f64>,
    /// A flexible stator ring's centre `[y, z]` (m: rest position + displacement) at each
    /// recorded sample, when its circle is drawn (the element acts on the recorded node): the
    /// orbit figure draws this path and the circle at the ring's farthest position beside the
    /// circle at its mean.
    pub ring_path: Option<[Vec<f64>; 2]>,
}

/// The indices in `model.faults` of the contact elements.
fn contact_elements(model: &Model) -> Vec<usize> {
    (0..model.faults.len())
        .filter(|&i| {
            let m = model.faults[i].dofs().len();
            let z = vec![0.0; m];
            let x = crate::fault::ForceInput {
                t: 0.0,
                phi: 0.0,
                omega: 0.0,
                q: &z,
                qd: &z,
            };
            model.faults[i].contact_force(&x).is_some()
        })
        .collect()
}

/// The contact reports from the recorded DOFs: the DOFs of the elements `which` (indices into
/// `model.faults`) are recorded one element after the other from column `first` of `tr`; the
/// circle is kept when the element acts on `node`'s `y, z`.
fn contact_reports(
    model: &Model,
    which: &[usize],
    first: usize,
    tr: &solve::Trajectory,
    omega: f64,
    node: usize,
) -> Vec<ContactReport> {
    let node_dofs = [model.dof(node, NodeDof::Y), model.dof(node, NodeDof::Z)];
    let mut col = first;
    which
        .iter()
        .map(|&i| {
            let el = &model.faults[i];
            let m = el.dofs().len();
            let (mut q, mut qd) = (vec![0.0; m], vec![0.0; m]);
            let force_n: Vec<f64> = (0..tr.t.len())
                .map(|k| {
                    for l in 0..m {
                        q[l] = tr.disp[col + l][k];
                        qd[l] = tr.vel[col + l][k];
                    }
                    let x = crate::fault::ForceInput {
                        t: tr.t[k],
                        phi: omega * tr.t[k],
                        omega,
                        q: &q,
                        qd: &qd,
                    };
                    el.contact_force(&x).unwrap_or(0.0)
                })
                .collect();
            let circle = el.clearance_circle().filter(|c| c.dofs == node_dofs);
            // A moving ring: its mean position and excursion over the recorded samples.
            let ring = el
                .clearance_circle()
                .and_then(|c| c.moves_with)
                .map(|[a, b]| {
                    let k = tr.t.len().max(1) as f64;
                    let (ys, zs) = (&tr.disp[col + a], &tr.disp[col + b]);
                    let mean = [ys.iter().sum::<f64>() / k, zs.iter().sum::<f64>() / k];
                    let exc = ys
                        .iter()
                        .zip(zs)
                        .map(|(y, z)| (y - mean[0]).hypot(z - mean[1]))
                        .fold(0.0, f64::max);
                    (mean, exc)
                });
            let ring_path = circle.and_then(|c| {
                let [a, b] = c.moves_with?;
                let centre = |j: usize, v: &Vec<f64>| -> Vec<f64> {
                    v.iter().map(|x| c.centre[j] + x).collect()
                };
                Some([centre(0, &tr.disp[col + a]), centre(1, &tr.disp[col + b])])
            });
            let circle = circle.map(|mut c| {
                if let Some((mean, _)) = ring {
                    c.centre = [c.centre[0] + mean[0], c.centre[1] + mean[1]];
                }
                c
            });
            col += m;
            let n = force_n.len().max(1) as f64;
            ContactReport {
                name: el.name().to_string(),
                fraction: force_n.iter().filter(|&&f| f > 0.0).count() as f64 / n,
                max_force_n: force_n.iter().copied().fold(0.0, f64::max),
                force_n,
                circle,
                ring_mean: ring.map(|r| r.0),
                ring_excursion_m: ring.map(|r| r.1),
                ring_path,
            }
        })
        .collect()
}

/// A case with `[[fault]]` elements on the implicit integrator: its nonlinear system at
/// constant speed, reduced when `spec.reduce` allows and the certificate passes
/// ([`reduce::choose_nonlinear`]: every element's DOFs, the unbalances' and the recorded ones
/// stay physical), run from the faults' initial state. Returns the trajectory (the recorded DOFs in
/// `opts.record`'s order), the Lyapunov exponent when asked for, the model that ran and its
/// equations (for the Floquet check).
fn run_faults(
    model: &Model,
    spec: &RunSpec,
    io: &solve::ImplicitOptions,
    (opts, lopts): (&RunOptions, &LyapunovOptions),
    omega: f64,
) -> Result<(
    solve::Trajectory,
    Option<solve::Lyapunov>,
    ModelInfo,
    solve::NonlinearSystem,
)> {
    let ns = model.nonlinear_system(solve::speed::SpeedProfile::constant(omega));
    // Start from the linear state of the piecewise system (the faults' forces are not in it);
    // the transient settles the rest.
    let x0 = model.fault_initial_state(omega, &spec.initial)?;
    let (reduced, info) = reduce::choose_nonlinear(
        &ns,
        &reduce::NonlinearReduceSpec {
            record: &opts.record,
            speeds: &[omega],
            samples_per_rev: spec.samples_per_rev,
            x0: &x0,
            also: &[],
        },
        &spec.reduce,
    )?;
    let (ns, x0, opts) = match reduced {
        Some(r) => {
            let record = opts.record.iter().map(|&d| r.coordinate(d).unwrap());
            let ropts = RunOptions {
                record: record.collect(),
                ..opts.clone()
            };
            let x0 = r.state(&x0);
            (r.system, x0, ropts)
        }
        None => (ns, x0, opts.clone()),
    };
    let (tr, l) = run_implicit(&ns, io, &x0, (&opts, lopts), spec.lyapunov.then_some(omega))?;
    Ok((tr, l, info, ns))
}

/// The implicit integrator's run of `ns` from `x0`, with the largest Lyapunov exponent when
/// `lyapunov` gives the spin (the discrete tangent of the Radau step carries the perturbation).
fn run_implicit(
    ns: &solve::NonlinearSystem,
    io: &solve::ImplicitOptions,
    x0: &[f64],
    (opts, lopts): (&RunOptions, &LyapunovOptions),
    lyapunov: Option<f64>,
) -> Result<(solve::Trajectory, Option<solve::Lyapunov>)> {
    Ok(match lyapunov {
        Some(omega) => {
            let (tr, _, l) =
                solve::implicit::simulate_implicit_with_lyapunov(ns, io, x0, opts, lopts, omega)?;
            (tr, Some(l))
        }
        None => (
            solve::implicit::simulate_implicit(ns, io, x0, opts)?.0,
            None,
        ),
    })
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
    let full = model.system(omega);
    let mut record = vec![
        model.dof(spec.node, NodeDof::Y),
        model.dof(spec.node, NodeDof::Z),
    ];
    if let Some(p) = model.pedestals.first() {
        record.push(p.dof);
    }
    // The contact elements' DOFs, for their force series.
    let contact_idx = contact_elements(model);
    let contact_first = record.len();
    for &i in &contact_idx {
        record.extend_from_slice(model.faults[i].dofs());
    }
    let at = |e: Error| match e {
        Error::Numerical(m) => Error::numerical(format!("at {} r/min: {m}", spec.speed_rpm)),
        other => other,
    };
    // The model that runs: the recorded DOFs stay physical coordinates of a reduced model. A
    // case with `[[fault]]` elements chooses its own on its nonlinear system (`run_faults`).
    let (reduced, mut model_info) = if model.has_faults() {
        (None, ModelInfo::full(model.ndof_with_stators(), None))
    } else {
        reduce::choose(&full, &record, spec.samples_per_rev, &spec.reduce).map_err(at)?
    };
    let (sys, initial) = match &reduced {
        Some(r) => {
            record = record.iter().map(|&d| r.coordinate(d).unwrap()).collect();
            (&r.system, r.initial(&spec.initial))
        }
        None => (&full, spec.initial.clone()),
    };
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
        Method::Exact => Some(ExactPropagator::new(sys, &step).map_err(at)?),
        _ => None,
    };
    let lopts = LyapunovOptions {
        renormalise_every: spr,
        discard_intervals: (spec.lyapunov_revs / 10).clamp(10, 50),
        intervals: spec.lyapunov_revs.max(10),
    };
    // The implicit run's equations, kept for its Floquet check.
    let mut implicit_sys = None;
    let (tr, lyap) = match &prop {
        Some(p) if spec.lyapunov => {
            let (tr, l) =
                solve::simulate_exact_with_lyapunov(p, sys, &initial, &opts, &lopts).map_err(at)?;
            (tr, Some(l))
        }
        Some(p) => (
            solve::simulate_exact(p, sys, &initial, &opts).map_err(at)?,
            None,
        ),
        None => match method {
            Method::Implicit(io) if model.has_faults() => {
                let (tr, l, info, ns) =
                    run_faults(model, spec, &io, (&opts, &lopts), omega).map_err(at)?;
                model_info = info;
                implicit_sys = Some((ns, io));
                (tr, l)
            }
            Method::Implicit(io) => {
                let ns = solve::NonlinearSystem::from_piecewise(sys);
                let x0 = solve::initial_state(sys, &initial).map_err(at)?;
                let lyapunov = spec.lyapunov.then_some(omega);
                let (tr, l) = run_implicit(&ns, &io, &x0, (&opts, &lopts), lyapunov).map_err(at)?;
                implicit_sys = Some((ns, io));
                (tr, l)
            }
            _ => (
                solve::simulate(sys, method, &initial, &opts).map_err(at)?,
                None,
            ),
        },
    };
    let mut warnings = Vec::new();
    if !matches!(method, Method::Exact) {
        if spec.lyapunov && !matches!(method, Method::Implicit(_)) {
            warnings.push(format!(
                "no Lyapunov exponent: the {} integrator has no tangent dynamics (the exact \
                 propagator and the implicit integrator have)",
                method.name()
            ));
        }
        if spec.floquet && implicit_sys.is_none() {
            warnings.push(format!(
                "no Floquet check: the {} integrator has no monodromy matrix (the exact \
                 propagator and the implicit integrator have)",
                method.name()
            ));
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
    let contacts = contact_reports(model, &contact_idx, contact_first, &tr, omega, spec.node);
    // The records move into the result (no copies: each is 2 MB at 1000 revolutions, and a
    // fresh copy costs its page faults, a tenth of a run's time for the five of them).
    let mut tr = tr;
    let (y, z) = (take(&mut tr.disp[0]), take(&mut tr.disp[1]));
    let (vy, vz) = (take(&mut tr.vel[0]), take(&mut tr.vel[1]));
    let yp = model.pedestals.first().map(|_| take(&mut tr.disp[2]));
    if y.iter().chain(&z).any(|v| !v.is_finite()) {
        return Err(Error::numerical(format!(
            "at {} r/min: non-finite displacement",
            spec.speed_rpm
        )));
    }
    // Samples are at t0 + (discard + 1 + k)·dt; the section is taken every spr samples from the
    // last sample of each revolution (phase 0 of the forcing).
    let poincare = analysis::poincare::once_per_rev(&y, &z, spr);
    let peak_to_peak = [
        analysis::poincare::peak_to_peak(&y),
        analysis::poincare::peak_to_peak(&z),
    ];
    // One analyser for both (one plan and one set of buffers; the same spectra).
    let [spectrum_y, spectrum_z] =
        analysis::amplitude_spectra([&y, &z], spr, analysis::Window::Rectangular)?;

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
    let period_n = evidence
        .poincare
        .period
        .filter(|&n| n <= MAX_SHOOTING_PERIOD);
    if let (true, Some(n)) = (spec.floquet, period_n) {
        let mut sopts = analysis::ShootingOptions {
            periods: n,
            t0: tr.final_time,
            ..Default::default()
        };
        // Start from the end of the run, on the settled orbit; a failure is evidence too.
        let sh = match (method, implicit_sys) {
            (Method::Exact, _) => Some(analysis::shoot(sys, &tr.final_state, &sopts)),
            (_, Some((ns, io))) => {
                // The implicit map is accurate to its tolerance: shooting converges to 10 ×
                // rtol, as in `continue` (docs/theory.md, "Shooting on the implicit
                // integrator").
                sopts.tol = sopts.tol.max(10.0 * io.rtol);
                let shooter = analysis::Shooter::of(PeriodicSystem::Implicit(ns, io), &sopts);
                Some(shooter.and_then(|s| s.solve(&tr.final_state)))
            }
            _ => None,
        };
        if let Some(sh) = sh {
            evidence.floquet = Some(sh.map_err(at)?.evidence());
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
        t: take(&mut tr.t),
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
        contacts,
        lyapunov_undefined,
        method: method.name(),
        model: model_info,
        peak_to_peak,
        wall_s: start.elapsed().as_secs_f64(),
        warnings,
    })
}

impl RunResult {
    /// The diagnostic signatures of the recorded motion of the node
    /// ([`analysis::signatures`]): the first sample is at shaft angle `Ω t₀` (φ = 0 is the
    /// phase of the unbalance forcing), the loops are counted over the verdict's period.
    pub fn signatures(&self) -> Result<analysis::signatures::Signatures> {
        let omega = self.speed_rpm * std::f64::consts::PI / 30.0;
        // `spectrum_y`, `spectrum_z` are the rectangular-window spectra of `y`, `z` that the
        // signatures need (bitwise the ones they would compute).
        analysis::signatures::Signatures::compute_with_spectra(
            &self.y,
            &self.z,
            self.samples_per_rev,
            omega * self.t.first().copied().unwrap_or(0.0),
            self.classification.verdict.period(),
            Some((&self.spectrum_y, &self.spectrum_z)),
        )
    }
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
