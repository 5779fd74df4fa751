//! A run-up or coast-down of a model at a prescribed speed ramp: model → nonlinear system with
//! Ω(t) → implicit integration → order tracking (1X Bode, polar, and any further orders asked
//! for) and resonance peaks.
//!
//! The equations are those of [`crate::solve::implicit::NonlinearSystem`] built from the model:
//! the fixed damping (Rayleigh, bearings, linear supports), `Ω(t)·G`, unbalance with its
//! centripetal and angular-acceleration terms, gravity, and the looseness laws as force
//! elements. The run starts from the linear steady state at the start speed (in the regimes of
//! the static equilibrium).

use crate::analysis::order_tracking::{bode_peaks, track_order, BodePeak, Tracked};
use crate::error::{Error, Result};
use crate::model::{Model, NodeDof};
use crate::solve::implicit::{ImplicitStepper, StepperStats};
use crate::solve::reduce::{self, ModelInfo, NonlinearReduceSpec, ReduceOptions};
use crate::solve::speed::{SpeedProfile, RPM};
use crate::solve::{ImplicitOptions, Initial, StepEvent, StepOptions};

/// What to run.
#[derive(Debug, Clone)]
pub struct RunupSpec {
    pub from_rpm: f64,
    pub to_rpm: f64,
    /// r/min per second, > 0 (the sign follows from `from`/`to`).
    pub rate_rpm_per_s: f64,
    /// 1-based node recorded and tracked.
    pub node: usize,
    /// Output samples per revolution at the largest speed (default 64).
    pub samples_per_rev: usize,
    pub implicit: ImplicitOptions,
    /// Further orders tracked besides 1X (e.g. `[2.0, 3.0]` for a crack's 2X and 3X
    /// resonances at 1/2 and 1/3 of a critical speed); default none.
    pub orders: Vec<f64>,
    /// A measured or planned speed table `(t s, r/min)` instead of the constant-rate ramp:
    /// linear between its points ([`SpeedProfile::table_rpm`]), shifted to start at t = 0,
    /// monotone in speed (order tracking reads the response against speed). `from_rpm` and
    /// `to_rpm` are then its first and last speeds and `rate_rpm_per_s` its mean rate.
    pub profile_rpm: Option<Vec<(f64, f64)>>,
}

/// One further tracked order of a run-up: its Bode data in y and z and the peaks of the larger.
#[derive(Debug, Clone)]
pub struct OrderTrack {
    pub order: f64,
    pub y: Tracked,
    pub z: Tracked,
    pub peaks: Vec<BodePeak>,
}

/// The outcome of a run-up.
#[derive(Debug, Clone)]
pub struct RunupResult {
    pub t: Vec<f64>,
    pub speed_rpm: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub vy: Vec<f64>,
    pub vz: Vec<f64>,
    pub bode_y: Tracked,
    pub bode_z: Tracked,
    pub peaks: Vec<BodePeak>,
    /// The further orders of [`RunupSpec::orders`], in that order.
    pub orders: Vec<OrderTrack>,
    pub dt: f64,
    pub profile: SpeedProfile,
    pub stats: StepperStats,
    /// The model that ran (full or reduced, with its certificate).
    pub model: ModelInfo,
    pub wall_s: f64,
}

/// Run the run-up on the full model; `progress(fraction)` is called now and then.
pub fn run_runup(
    model: &Model,
    spec: &RunupSpec,
    progress: impl FnMut(f64),
) -> Result<RunupResult> {
    let off = ReduceOptions {
        choice: reduce::ReduceChoice::Off,
        ..Default::default()
    };
    run_runup_with(model, spec, &off, progress)
}

/// The run's Ω(t) and duration: the constant-rate ramp from `from_rpm` to `to_rpm`, or the
/// table of [`RunupSpec::profile_rpm`] shifted to start at t = 0, whose speeds must run
/// monotonically from `from_rpm` to `to_rpm`.
fn speed_profile(spec: &RunupSpec) -> Result<(SpeedProfile, f64)> {
    let (a, b) = (spec.from_rpm, spec.to_rpm);
    let Some(table) = &spec.profile_rpm else {
        let duration = (b - a).abs() / spec.rate_rpm_per_s;
        return Ok((
            SpeedProfile::ramp(0.0, a * RPM, duration, b * RPM)?,
            duration,
        ));
    };
    let (Some(first), Some(last)) = (table.first(), table.last()) else {
        return Err(Error::input("speed profile: no points"));
    };
    if table.len() < 2 || first.1 != a || last.1 != b {
        return Err(Error::input(format!(
            "speed profile: at least two points, from {a} to {b} r/min"
        )));
    }
    let up = b > a;
    if let Some(k) = (1..table.len()).find(|&k| {
        let d = table[k].1 - table[k - 1].1;
        if up {
            d < 0.0
        } else {
            d > 0.0
        }
    }) {
        return Err(Error::input(format!(
            "speed profile point {k}: {} r/min after {} r/min; a run-up's speeds may only rise \
             (a coast-down's only fall), since the response is tracked against speed",
            table[k].1,
            table[k - 1].1
        )));
    }
    let shifted: Vec<(f64, f64)> = table.iter().map(|&(t, n)| (t - first.0, n)).collect();
    Ok((SpeedProfile::table_rpm(&shifted)?, last.0 - first.0))
}

/// A reduced run-up is certified at speeds spaced at most this fraction of the top speed apart
/// (the 1X forcing sweeps every speed between; a resonance's relative receptance error is
/// sharp in frequency), at least 3 and at most [`MAX_CERTIFIED_SPEEDS`] of them.
const CERTIFIED_SPACING: f64 = 0.01;
const MAX_CERTIFIED_SPEEDS: usize = 33;

/// [`run_runup`] on the model `reduce` chooses: a reduction keeps the DOFs of every force
/// element, of the unbalances and of the tracked node physical, with `Ω(t)G` projected, and is
/// certified at speeds across the ramp up to the Nyquist frequency of the largest
/// ([`reduce::nonlinear`]).
pub fn run_runup_with(
    model: &Model,
    spec: &RunupSpec,
    reduce: &ReduceOptions,
    mut progress: impl FnMut(f64),
) -> Result<RunupResult> {
    let start = std::time::Instant::now();
    let (a, b) = (spec.from_rpm, spec.to_rpm);
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 && a != b) {
        return Err(Error::input(format!(
            "run-up from {a} to {b} r/min: both speeds must be positive and differ"
        )));
    }
    if !(spec.rate_rpm_per_s.is_finite() && spec.rate_rpm_per_s > 0.0) {
        return Err(Error::input(format!(
            "run-up rate {} r/min/s must be positive",
            spec.rate_rpm_per_s
        )));
    }
    if spec.node == 0 || spec.node > model.n_nodes() {
        return Err(Error::input(format!(
            "node {} out of range 1..={}",
            spec.node,
            model.n_nodes()
        )));
    }
    if !model.bearing_tables.is_empty() {
        return Err(Error::input(
            "a run-up with speed-dependent bearings ([[bearing_table]]) is not supported: their \
             coefficients would be frozen at one speed; give fixed [[bearing]] coefficients",
        ));
    }
    let (profile, duration) = speed_profile(spec)?;
    let sys = model.nonlinear_system(profile.clone());
    // Start: the linear steady state at the start speed.
    let x0 = model.fault_initial_state(a * RPM, &Initial::LinearSteadyState)?;
    let spr = spec.samples_per_rev.max(8);
    let dt = 2.0 * std::f64::consts::PI / (a.max(b) * RPM) / spr as f64;
    let step = StepOptions {
        dt: Some(dt),
        ..Default::default()
    };
    let (dy, dz) = (
        model.dof(spec.node, NodeDof::Y),
        model.dof(spec.node, NodeDof::Z),
    );
    let n_samples = (duration / dt).floor() as usize;
    let laws = model.system(0.0).laws;
    let ns = (((b - a).abs() / (CERTIFIED_SPACING * a.max(b))).ceil() as usize + 1)
        .clamp(3, MAX_CERTIFIED_SPEEDS);
    let speeds: Vec<f64> = (0..ns)
        .map(|i| (a + (b - a) * i as f64 / (ns - 1) as f64) * RPM)
        .collect();
    // A switching law with distinct regimes keeps `auto` on the full model: on the seed rig's
    // loose-pedestal run-up the reduced and full first resonances differ by 6 % although the
    // certificate is 4.3e-8 (docs/validation.md, open); the linear limit agrees to 1.8e-7.
    let switching = laws
        .iter()
        .any(|l| l.regimes.windows(2).any(|w| w[0] != w[1]));
    if switching && reduce.choice == reduce::ReduceChoice::Auto {
        let why = "a run-up with switching laws runs on the full model under --reduce auto: \
                   reduced and full run-ups of the loose pedestal disagree beyond the \
                   certificate (docs/validation.md); --reduce N forces a reduction";
        return run_runup_with(
            model,
            spec,
            &ReduceOptions {
                choice: reduce::ReduceChoice::Off,
                ..*reduce
            },
            progress,
        )
        .map(|mut r| {
            r.model.reason = Some(why.to_string());
            r
        });
    }
    let (reduced, model_info) = reduce::choose_nonlinear(
        &sys,
        &NonlinearReduceSpec {
            laws: &laws,
            record: &[dy, dz],
            speeds: &speeds,
            samples_per_rev: spr,
            x0: &x0,
        },
        reduce,
    )?;
    let (sys, x0, dy, dz) = match &reduced {
        Some(r) => (
            &r.system,
            r.state(&x0),
            r.coordinate(dy).unwrap(),
            r.coordinate(dz).unwrap(),
        ),
        None => (&sys, x0, dy, dz),
    };
    let mut st = ImplicitStepper::new(sys, &spec.implicit, &step, 0.0, &x0)?;
    let cap = n_samples + 1;
    let mut r = RunupResult {
        t: Vec::with_capacity(cap),
        speed_rpm: Vec::with_capacity(cap),
        y: Vec::with_capacity(cap),
        z: Vec::with_capacity(cap),
        vy: Vec::with_capacity(cap),
        vz: Vec::with_capacity(cap),
        bode_y: Tracked::default(),
        bode_z: Tracked::default(),
        peaks: vec![],
        orders: vec![],
        dt,
        profile: profile.clone(),
        stats: StepperStats::default(),
        model: model_info,
        wall_s: 0.0,
    };
    let push = |r: &mut RunupResult, t: f64, st: &ImplicitStepper| {
        let (y, vy) = st.dof(dy);
        let (z, vz) = st.dof(dz);
        r.t.push(t);
        r.speed_rpm.push(profile.omega(t) / RPM);
        r.y.push(y);
        r.z.push(z);
        r.vy.push(vy);
        r.vz.push(vz);
    };
    push(&mut r, 0.0, &st);
    let every = (n_samples / 200).max(1);
    let mut done = 0usize;
    while done < n_samples {
        if let StepEvent::Sample { t, .. } = st.step()? {
            done += 1;
            push(&mut r, t, &st);
            if done % every == 0 {
                progress(done as f64 / n_samples as f64);
            }
        }
    }
    r.stats = st.stats();
    let one = track(&profile, &r, 1.0)?;
    (r.bode_y, r.bode_z, r.peaks) = (one.y, one.z, one.peaks);
    for &o in &spec.orders {
        if !(o.is_finite() && o > 0.0) {
            return Err(Error::input(format!(
                "tracked order {o}: orders must be positive"
            )));
        }
        r.orders.push(track(&profile, &r, o)?);
    }
    r.wall_s = start.elapsed().as_secs_f64();
    Ok(r)
}

/// Track `order` in y and z (32 angles per revolution, enough for orders below 16) and find
/// the peaks of the larger of the two amplitudes, within ±1 % of the speed span.
fn track(profile: &SpeedProfile, r: &RunupResult, order: f64) -> Result<OrderTrack> {
    let nrev = 32.max((4.0 * order).ceil() as usize);
    let y = track_order(profile, 0.0, r.dt, &r.y, &r.vy, order, nrev)?;
    let z = track_order(profile, 0.0, r.dt, &r.z, &r.vz, order, nrev)?;
    let amp: Vec<f64> = y
        .amplitude
        .iter()
        .zip(&z.amplitude)
        .map(|(a, b)| a.max(*b))
        .collect();
    let window = (amp.len() / 100).max(2);
    let peaks = bode_peaks(&y.speed_rpm, &amp, window);
    Ok(OrderTrack { order, y, z, peaks })
}
