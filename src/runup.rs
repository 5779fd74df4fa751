//! A run-up or coast-down of a model at a prescribed speed ramp: model → nonlinear system with
//! Ω(t) → implicit integration → order tracking (1X Bode, polar, and any further orders asked
//! for) and resonance peaks.
//!
//! The equations are those of [`crate::solve::implicit::NonlinearSystem`] built from the model:
//! the fixed damping (Rayleigh, bearings, linear supports), `Ω(t)·G`, unbalance with its
//! centripetal and angular-acceleration terms, gravity, and the looseness laws as force
//! elements. The run starts from the linear steady state at the start speed (in the regimes of
//! the static equilibrium).

use crate::analysis::order_tracking::{
    bode_peaks, common_window_revs, judge_peaks, track_orders_over, BodePeak, PeakRule, Tracked,
};
use crate::analysis::runup_period::{self, WindowChoice};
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
    /// linear between its points ([`SpeedProfile::table_rpm`]), shifted to start at t = 0.
    /// Its speed may reverse (a run-up then a coast-down): the run is split at the reversals
    /// into monotone [`Segment`]s, each tracked against speed on its own. `from_rpm` and
    /// `to_rpm` are then its first and last speeds and `rate_rpm_per_s` its mean rate
    /// `Σ|ΔN|/T`.
    pub profile_rpm: Option<Vec<(f64, f64)>>,
    /// Also track every `k/p < 1` in lowest terms for each period `p ≥ 2` the run's own
    /// section detects ([`runup_period::choose_window`], [`runup_period::subharmonic_orders`]),
    /// after the orders of `orders`, and name the largest over the period's stretch in the
    /// window's reason ([`WindowChoice::leading`]); the window is chosen from those periods
    /// either way.
    pub subharmonics: bool,
}

/// One further tracked order of a run-up: its Bode data in y and z and the peaks of the larger.
#[derive(Debug, Clone)]
pub struct OrderTrack {
    pub order: f64,
    pub y: Tracked,
    pub z: Tracked,
    /// The resonances: the maxima [`PeakRule`] accepts.
    pub peaks: Vec<BodePeak>,
    /// The maxima it rejects, each with its reason.
    pub unreliable_peaks: Vec<BodePeak>,
    /// Per revolution, the power-weighted synchronous fraction of y and z together,
    /// `(|X_y|² + |X_z|²)/(2(P_y + P_z))` ([`Tracked::sync_fraction`]).
    pub sync_fraction: Vec<f64>,
    /// The monotone parts, each with its own peaks (`peaks` is theirs concatenated).
    pub segments: Vec<Segment>,
}

/// A monotone part of the run between speed reversals of the profile (the whole run for a
/// ramp): its revolutions of the tracked series and the 1X resonances read off them alone.
#[derive(Debug, Clone)]
pub struct Segment {
    /// Speed rising (a run-up) or falling (a coast-down).
    pub up: bool,
    pub from_rpm: f64,
    pub to_rpm: f64,
    /// Time span (s).
    pub t0: f64,
    pub t1: f64,
    /// Its revolutions in [`RunupResult::bode_y`] (and every tracked series).
    pub revs: std::ops::Range<usize>,
    pub peaks: Vec<BodePeak>,
    pub unreliable_peaks: Vec<BodePeak>,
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
    /// The 1X resonances ([`PeakRule`]).
    pub peaks: Vec<BodePeak>,
    /// 1X maxima that are not resonances (jags of a non-stationary or non-synchronous
    /// response), with their reasons.
    pub unreliable_peaks: Vec<BodePeak>,
    /// Per revolution, the fraction of the y and z power in the tracked 1X.
    pub sync_fraction: Vec<f64>,
    /// The monotone parts of the run, in time order (one for a ramp); `peaks` and
    /// `unreliable_peaks` above are theirs concatenated.
    pub segments: Vec<Segment>,
    /// The further orders of [`RunupSpec::orders`], in that order, then the detected
    /// sub-harmonics when [`RunupSpec::subharmonics`] asks for them.
    pub orders: Vec<OrderTrack>,
    /// The common tracking window of every order (1X included), chosen from the periods the
    /// run's section shows ([`runup_period`]), with the stretches and the reason.
    pub window: WindowChoice,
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

/// A monotone part of the profile: `(t0, t1, speed rising)`.
type Part = (f64, f64, bool);

/// The run's Ω(t), duration and monotone parts `(t0, t1, up)`: the constant-rate ramp from
/// `from_rpm` to `to_rpm`, or the table of [`RunupSpec::profile_rpm`] shifted to start at
/// t = 0 (from `from_rpm` to `to_rpm`), split at the knots where its speed reverses (a flat
/// stretch belongs to the part it ends).
fn speed_profile(spec: &RunupSpec) -> Result<(SpeedProfile, f64, Vec<Part>)> {
    let (a, b) = (spec.from_rpm, spec.to_rpm);
    let Some(table) = &spec.profile_rpm else {
        let duration = (b - a).abs() / spec.rate_rpm_per_s;
        return Ok((
            SpeedProfile::ramp(0.0, a * RPM, duration, b * RPM)?,
            duration,
            vec![(0.0, duration, b > a)],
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
    let shifted: Vec<(f64, f64)> = table.iter().map(|&(t, n)| (t - first.0, n)).collect();
    let mut parts: Vec<Part> = Vec::new();
    let (mut start, mut dir) = (0.0, 0.0f64);
    for k in 1..shifted.len() {
        let d = (shifted[k].1 - shifted[k - 1].1).signum();
        if d != 0.0 && dir != 0.0 && d != dir {
            let t = shifted[k - 1].0;
            parts.push((start, t, dir > 0.0));
            start = t;
        }
        if d != 0.0 {
            dir = d;
        }
    }
    if dir == 0.0 {
        return Err(Error::input(format!(
            "speed profile: constant at {a} r/min; a run-up or coast-down must change speed"
        )));
    }
    let duration = last.0 - first.0;
    parts.push((start, duration, dir > 0.0));
    Ok((SpeedProfile::table_rpm(&shifted)?, duration, parts))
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
    if let Some(o) = spec.orders.iter().find(|o| !(o.is_finite() && **o > 0.0)) {
        return Err(Error::input(format!(
            "tracked order {o}: orders must be positive"
        )));
    }
    // Checked before the run: the orders must close together over a short window.
    common_window_revs(&spec.orders)?;
    let (a, b) = (spec.from_rpm, spec.to_rpm);
    let ramp = spec.profile_rpm.is_none();
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 && (a != b || !ramp)) {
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
    let (profile, duration, parts) = speed_profile(spec)?;
    // The speed range the run covers (a reversing profile may overshoot both ends).
    let (lo, hi) = match &spec.profile_rpm {
        Some(t) => t.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
            (l.min(p.1), h.max(p.1))
        }),
        None => (a.min(b), a.max(b)),
    };
    let sys = model.nonlinear_system(profile.clone());
    // Start: the linear steady state at the start speed.
    let x0 = model.fault_initial_state(a * RPM, &Initial::LinearSteadyState)?;
    let spr = spec.samples_per_rev.max(8);
    let dt = 2.0 * std::f64::consts::PI / (hi * RPM) / spr as f64;
    let step = StepOptions {
        dt: Some(dt),
        ..Default::default()
    };
    let (dy, dz) = (
        model.dof(spec.node, NodeDof::Y),
        model.dof(spec.node, NodeDof::Z),
    );
    let n_samples = (duration / dt).floor() as usize;
    let ns =
        (((hi - lo) / (CERTIFIED_SPACING * hi)).ceil() as usize + 1).clamp(3, MAX_CERTIFIED_SPEEDS);
    let speeds: Vec<f64> = (0..ns)
        .map(|i| (lo + (hi - lo) * i as f64 / (ns - 1) as f64) * RPM)
        .collect();
    let (reduced, model_info) = reduce::choose_nonlinear(
        &sys,
        &NonlinearReduceSpec {
            record: &[dy, dz],
            speeds: &speeds,
            samples_per_rev: spr,
            x0: &x0,
            also: &[],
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
        unreliable_peaks: vec![],
        sync_fraction: vec![],
        segments: vec![],
        orders: vec![],
        window: WindowChoice {
            revs: 1,
            periods: vec![],
            stretches: vec![],
            reason: String::new(),
            leading: vec![],
        },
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
    // The window from the periods the run shows (runup_period), then every order, 1X first,
    // over it.
    let pts = runup_period::section_points(&profile, (0.0, r.dt), (&r.y, &r.vy), (&r.z, &r.vz));
    let periods = runup_period::local_periods(&pts);
    r.window = runup_period::choose_window(&spec.orders, runup_period::stretches(&pts, &periods));
    let mut all: Vec<f64> = std::iter::once(1.0)
        .chain(spec.orders.iter().copied())
        .collect();
    if spec.subharmonics {
        for o in runup_period::subharmonic_orders(&r.window.periods) {
            if !all.iter().any(|&a| (a - o).abs() < 1e-12) {
                all.push(o);
            }
        }
    }
    let nrev = all
        .iter()
        .map(|&o| 32.max((4.0 * o).ceil() as usize))
        .max()
        .unwrap_or(32);
    let q = r.window.revs;
    let ys = track_orders_over(&profile, 0.0, r.dt, &r.y, &r.vy, &all, nrev, q)?;
    let zs = track_orders_over(&profile, 0.0, r.dt, &r.z, &r.vz, &all, nrev, q)?;
    let mut tracks = ys
        .into_iter()
        .zip(zs)
        .zip(&all)
        .map(|((y, z), &o)| track(&profile, y, z, o, &parts));
    let one = tracks.next().expect("1X is tracked")?;
    (r.bode_y, r.bode_z, r.peaks) = (one.y, one.z, one.peaks);
    (r.unreliable_peaks, r.sync_fraction) = (one.unreliable_peaks, one.sync_fraction);
    r.segments = one.segments;
    for t in tracks {
        r.orders.push(t?);
    }
    if spec.subharmonics {
        name_leading(&mut r, &pts);
    }
    r.wall_s = start.elapsed().as_secs_f64();
    Ok(r)
}

/// Per period `p` of the run's window, the tracked `k/p` whose amplitude (the larger of y and
/// z) is largest over the revolutions of that period's longest stretch (section points `pts`),
/// into [`WindowChoice::leading`] and the reason: the line a period-`p` motion carries need
/// not be `1/p` (a whirl at 0.396X is P5 with its line at 2/5X).
fn name_leading(r: &mut RunupResult, pts: &[runup_period::SectionPoint]) {
    let mut said = Vec::new();
    for &p in &r.window.periods {
        let Some(st) = r
            .window
            .stretches
            .iter()
            .filter(|s| s.period == Some(p))
            .max_by_key(|s| s.revs[1] - s.revs[0])
        else {
            continue;
        };
        let (t0, t1) = (pts[st.revs[0]].time_s, pts[st.revs[1] - 1].time_s);
        let mine = runup_period::subharmonic_orders(&[p]);
        let best = r
            .orders
            .iter()
            .filter(|o| mine.iter().any(|&m| (m - o.order).abs() < 1e-12))
            .map(|o| {
                let a = (0..o.y.amplitude.len())
                    .filter(|&k| (t0..=t1).contains(&o.y.time_s[k]))
                    .map(|k| o.y.amplitude[k].max(o.z.amplitude[k]))
                    .fold(0.0, f64::max);
                (o.order, a)
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((o, a)) = best {
            let label = |x: f64| crate::plot::order_label(x);
            r.window.leading.push(o);
            said.push(format!(
                "{} tracked, {} the largest over the P{p} stretch ({:.3} µm)",
                mine.iter()
                    .map(|&m| label(m))
                    .collect::<Vec<_>>()
                    .join(", "),
                label(o),
                a * 1e6
            ));
        }
    }
    if !said.is_empty() {
        r.window.reason.push_str(&format!("; {}", said.join("; ")));
    }
}

/// The tracked `order` in y and z (tracked with every other order over their common window,
/// with 32 angles per revolution or 4 per cycle of the highest order), then in each monotone
/// part `parts` the maxima of the larger of the two
/// amplitudes within ±1 % of the part's revolutions and sort them into resonances and
/// unreliable maxima by [`PeakRule`] (its synchronous test for 1X only: a higher order is a
/// small part of the signal by nature). The phase a peak is judged by is that of the
/// direction larger at the peak. A revolution belongs to the part holding its middle time.
fn track(
    profile: &SpeedProfile,
    y: Tracked,
    z: Tracked,
    order: f64,
    parts: &[Part],
) -> Result<OrderTrack> {
    let amp: Vec<f64> = y
        .amplitude
        .iter()
        .zip(&z.amplitude)
        .map(|(a, b)| a.max(*b))
        .collect();
    let x2: Vec<f64> = (0..amp.len())
        .map(|k| 0.5 * (y.coeff[k].norm_sqr() + z.coeff[k].norm_sqr()))
        .collect();
    let pw: Vec<f64> = (0..amp.len()).map(|k| y.power[k] + z.power[k]).collect();
    let sync_fraction = x2
        .iter()
        .zip(&pw)
        .map(|(a, b)| if *b > 0.0 { (a / b).min(1.0) } else { 1.0 })
        .collect();
    let rule = PeakRule {
        min_sync_fraction: (order == 1.0)
            .then_some(PeakRule::default().min_sync_fraction)
            .flatten(),
        ..PeakRule::default()
    };
    // The sweep scale √(o|α|)/o of the forcing oΩ at each revolution, in r/min.
    let sweep: Vec<f64> = y
        .time_s
        .iter()
        .map(|&t| (order * profile.at(t).1.abs()).sqrt() / order / RPM)
        .collect();
    let mut segments = Vec::new();
    let mut start = 0usize;
    for (j, &(t0, t1, up)) in parts.iter().enumerate() {
        let end = if j + 1 == parts.len() {
            amp.len()
        } else {
            start + y.time_s[start..].partition_point(|&t| t < t1)
        };
        let rg = start..end;
        start = end;
        let (mut peaks, mut unreliable_peaks) = (Vec::new(), Vec::new());
        if rg.len() >= 3 {
            let window = (rg.len() / 100).max(2);
            let mut candidates = bode_peaks(&y.speed_rpm[rg.clone()], &amp[rg.clone()], window);
            judge_peaks(
                &mut candidates,
                &y.speed_rpm[rg.clone()],
                |p| {
                    let k = rg.start + p.index;
                    let d = if y.amplitude[k] >= z.amplitude[k] {
                        &y
                    } else {
                        &z
                    };
                    d.phase_deg[rg.clone()].to_vec()
                },
                Some((&x2[rg.clone()], &pw[rg.clone()])),
                Some(&sweep[rg.clone()]),
                &rule,
            );
            for mut p in candidates {
                p.index += rg.start;
                if p.reliable {
                    peaks.push(p);
                } else {
                    unreliable_peaks.push(p);
                }
            }
        }
        let speed_at = |t: f64| profile.omega(t) / RPM;
        segments.push(Segment {
            up,
            from_rpm: speed_at(t0),
            to_rpm: speed_at(t1),
            t0,
            t1,
            revs: rg,
            peaks,
            unreliable_peaks,
        });
    }
    let peaks = segments.iter().flat_map(|s| s.peaks.clone()).collect();
    let unreliable_peaks = segments
        .iter()
        .flat_map(|s| s.unreliable_peaks.clone())
        .collect();
    Ok(OrderTrack {
        order,
        y,
        z,
        peaks,
        unreliable_peaks,
        sync_fraction,
        segments,
    })
}
