//! The signature table: what each run showed, and whether the diagnostics handbooks'
//! expectation for its fault is met.
//!
//! The expectations are the classic ones (Bently & Hatch, *Fundamentals of Rotating Machinery
//! Diagnostics*, 2002; Goldman & Muszynska 1999 for the full spectrum; ISO 13373-3 annex
//! tables): unbalance → 1X; misalignment → 2X; looseness → nX harmonics and 1/2X; rub →
//! fractional orders and backward whirl; crack → 2X resonance at 1/2 of the first critical
//! speed; oil whirl → a forward 0.42–0.49X line, oil whip → the line locked to the first critical
//! speed; bearing clearance → harmonics, truncated
//! orbit. Each is turned into one computed number with a stated threshold ([`check`]); the
//! numbers come from the steady run's signatures ([`crate::analysis::signatures`]) and the
//! run-up's order tracking ([`crate::analysis::order_tracking`]), never typed in.

use serde::Serialize;

use super::runs::{FaultSection, Outcome};
use super::templates::FaultKind;
use crate::analysis::signatures::FullSpectrum;
use crate::error::Result;
use crate::run::RunResult;
use crate::runup::RunupResult;

/// A line of the full spectrum: order, semi-major axis (m), ratio to 1X, backward part.
#[derive(Debug, Clone, Serialize)]
pub struct LineOut {
    pub order: f64,
    pub amplitude_m: f64,
    pub ratio_to_1x: f64,
    /// `|R₋| / (|R₊| + |R₋|)` of the line: 0 forward circle, 0.5 a line, 1 backward circle.
    pub backward_share: f64,
}

/// What a steady run showed at its probe node.
#[derive(Debug, Clone, Serialize)]
pub struct Measures {
    /// Semi-major axes (m) of the orbit of 1X, 2X, 3X, 1/2X, 1/3X.
    pub one_x_m: f64,
    pub two_x_m: f64,
    pub three_x_m: f64,
    pub half_x_m: f64,
    pub third_x_m: f64,
    /// The three largest lines of the full spectrum.
    pub dominant: Vec<LineOut>,
    /// Backward power `Σ|R₋|² / Σ(|R₊|² + |R₋|²)` over the full spectrum.
    pub backward_fraction: f64,
    pub subharmonic_ratio: Option<f64>,
    pub superharmonic_ratio: Option<f64>,
    pub largest_subsynchronous: Option<LineOut>,
    /// Integer orders 2X…5X whose semi-major axis is at least 5 % of 1X.
    pub harmonics_above_5pct: usize,
    pub dc_y_m: f64,
    pub dc_z_m: f64,
    pub verdict: String,
    pub precession: String,
    /// In-contact fraction of each contact element (rub), in fault order.
    pub contact_fraction: Vec<f64>,
}

/// A tracked order of the run-up: its largest amplitude and, near `N₁/order`, its resonance.
#[derive(Debug, Clone, Serialize)]
pub struct OrderPeak {
    pub order: f64,
    pub max_m: f64,
    pub max_at_rpm: f64,
    /// Largest amplitude within ±20 % of `N₁/order` and where.
    pub window_peak_m: f64,
    pub window_peak_rpm: f64,
    /// That peak over the mean amplitude on the flanks (20–40 % away from `N₁/order`): above
    /// 1, a resonance of the order at `N₁/order`.
    pub resonance_ratio: Option<f64>,
}

/// What the run-up showed.
#[derive(Debug, Clone, Serialize)]
pub struct RunupMeasures {
    pub from_rpm: f64,
    pub to_rpm: f64,
    pub rate_rpm_per_s: f64,
    /// Largest 1X peak (r/min, m).
    pub peak_1x_rpm: Option<f64>,
    pub peak_1x_m: Option<f64>,
    pub orders: Vec<OrderPeak>,
    /// The tracking window (revolutions) the run's own periods chose, and why
    /// ([`crate::analysis::runup_period`]).
    pub window_revs: usize,
    pub window: String,
    /// The periods ≥ 2 detected along the run (each over at least four periods).
    pub periods: Vec<usize>,
    /// Per period, its tracked sub-harmonic `k/p` largest over the period's stretch (every
    /// `k/p < 1` in lowest terms is tracked; `RunupResult::window`).
    pub leading: Vec<f64>,
    /// The dwell at the top speed, for a run-up that has one (oil whirl).
    pub dwell: Option<Dwell>,
}

/// The non-synchronous motion through a run-up's dwell at its top speed: how much it grew and
/// whether it had stopped growing (saturated) by the end, read over [`DWELL_WINDOW_REVS`].
#[derive(Debug, Clone, Serialize)]
pub struct Dwell {
    pub rpm: f64,
    /// Time span of the dwell (s).
    pub from_s: f64,
    pub to_s: f64,
    pub revolutions: f64,
    /// The window (revolutions) of [`dwell_track`].
    pub window_revs: usize,
    /// The non-1X amplitude of y ([`non_synchronous`]) over the first and the last window
    /// wholly inside the dwell (m).
    pub start_m: f64,
    pub end_m: f64,
    /// `ln(end/start)`: e-foldings of growth seen during the dwell.
    pub efolds: f64,
    /// `ln` of the growth over the dwell's last quarter (≈ 0 once the whirl has saturated).
    pub efolds_last_quarter: f64,
}

/// Revolutions of the window a dwell is read over. The speed is constant there, so nothing is
/// smoothed away, and a whirl at a ratio `ν` that is no order (oil whirl's 0.40–0.46X) leaks
/// into 1X by `|sin(πQ(1 − ν))/(πQ(1 − ν))|`: at most 4.9 % of it for `Q = 12`, 50–58 % over
/// the one revolution a run with no period tracks over (`jeffcott_loose --quick`, oil whirl s3
/// saturated: 1X up to ≈ 400 µm over one revolution, 30–40 µm over twelve).
pub const DWELL_WINDOW_REVS: usize = crate::analysis::order_tracking::MAX_WINDOW_REVS;

/// Per tracked revolution, the amplitude of everything in the signal but its tracked order,
/// `√max(0, 2P − |X|²)` (m, the 0-peak of a sine of that power): in a run-up whose whirl is
/// not an order of the speed, the whirl.
pub fn non_synchronous(t: &crate::analysis::order_tracking::Tracked) -> Vec<f64> {
    t.power
        .iter()
        .zip(&t.coeff)
        .map(|(p, x)| (2.0 * p - x.norm_sqr()).max(0.0).sqrt())
        .collect()
}

/// The 1X of the run's y over windows of [`DWELL_WINDOW_REVS`] revolutions (32 angles each).
pub fn dwell_track(r: &RunupResult) -> Option<crate::analysis::order_tracking::Tracked> {
    let (y, vy) = (&r.y, &r.vy);
    crate::analysis::order_tracking::track_orders_over(
        &r.profile,
        0.0,
        r.dt,
        y,
        vy,
        &[1.0],
        32,
        DWELL_WINDOW_REVS,
    )
    .ok()
    .map(|mut v| v.remove(0))
}

/// The dwell of a run-up whose speed table ends flat (module [`super::runs::runup_spec`]), read
/// over [`dwell_track`] (also returned, for the figure).
pub fn dwell_with_track(
    spec: &crate::runup::RunupSpec,
    r: &RunupResult,
) -> Option<(Dwell, crate::analysis::order_tracking::Tracked)> {
    let p = spec.profile_rpm.as_ref()?;
    let (a, b) = (p.get(p.len().checked_sub(2)?)?, p.last()?);
    if a.1 != b.1 || b.0 <= a.0 || b.1 <= 0.0 {
        return None;
    }
    let (t0, t1) = (a.0 - p[0].0, b.0 - p[0].0);
    let tr = dwell_track(r)?;
    let t = &tr.time_s;
    let ns = non_synchronous(&tr);
    // Windows wholly inside the dwell: centres at least half a window from its start.
    let half = 0.5 * DWELL_WINDOW_REVS as f64 * 60.0 / b.1;
    let idx: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= t0 + half && t[k] <= t1)
        .collect();
    let (&first, &last) = (idx.first()?, idx.last()?);
    let q = idx[(3 * idx.len()) / 4];
    let ln = |x: f64, y: f64| {
        if x > 0.0 && y > 0.0 {
            (y / x).ln()
        } else {
            0.0
        }
    };
    let d = Dwell {
        rpm: b.1,
        from_s: t0,
        to_s: t1,
        revolutions: (t1 - t0) * b.1 / 60.0,
        window_revs: DWELL_WINDOW_REVS,
        start_m: ns[first],
        end_m: ns[last],
        efolds: ln(ns[first], ns[last]),
        efolds_last_quarter: ln(ns[q], ns[last]),
    };
    Some((d, tr))
}

/// [`dwell_with_track`] without the track.
pub fn dwell(spec: &crate::runup::RunupSpec, r: &RunupResult) -> Option<Dwell> {
    dwell_with_track(spec, r).map(|d| d.0)
}

/// The handbook check of one run: the number it rests on, the threshold, the verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    pub met: bool,
    /// The characteristic number (the one compared with the threshold; it should grow with
    /// severity).
    pub value: f64,
    /// The number and what it is, e.g. `2X/1X = 0.83 (≥ 0.5)`.
    pub text: String,
}

fn semi(s: &crate::analysis::signatures::Signatures, o: f64) -> f64 {
    s.harmonic(o).map_or(0.0, |h| h.ellipse.semi_major)
}

/// The measures of a steady run.
pub fn measures(r: &RunResult) -> Result<Measures> {
    let s = r.signatures()?;
    let one = semi(&s, 1.0);
    let full = FullSpectrum::from_spectra(&r.spectrum_y, &r.spectrum_z)?;
    let ratio = |a: f64| if one > 0.0 { a / one } else { f64::INFINITY };
    let line = |k: usize| {
        let (f, b) = (full.forward[k], full.backward[k]);
        LineOut {
            order: full.orders[k],
            amplitude_m: f + b,
            ratio_to_1x: ratio(f + b),
            backward_share: if f + b > 0.0 { b / (f + b) } else { 0.0 },
        }
    };
    let mut idx: Vec<usize> = (1..full.orders.len()).collect();
    idx.sort_by(|&a, &b| {
        let (x, y) = (
            full.forward[a] + full.backward[a],
            full.forward[b] + full.backward[b],
        );
        y.total_cmp(&x).then(a.cmp(&b))
    });
    let dominant = idx.iter().take(3).map(|&k| line(k)).collect();
    let (mut pf, mut pb) = (0.0, 0.0);
    for k in 1..full.orders.len() {
        pf += full.forward[k].powi(2);
        pb += full.backward[k].powi(2);
    }
    let largest_subsynchronous = s.largest_subsynchronous.map(|l| LineOut {
        order: l.order,
        amplitude_m: l.amplitude,
        ratio_to_1x: ratio(l.amplitude),
        backward_share: if l.amplitude > 0.0 {
            l.backward / l.amplitude
        } else {
            0.0
        },
    });
    let harmonics_above_5pct = [2.0, 3.0, 4.0, 5.0]
        .iter()
        .filter(|&&o| semi(&s, o) >= 0.05 * one)
        .count();
    Ok(Measures {
        one_x_m: one,
        two_x_m: semi(&s, 2.0),
        three_x_m: semi(&s, 3.0),
        half_x_m: semi(&s, 0.5),
        third_x_m: semi(&s, 1.0 / 3.0),
        dominant,
        backward_fraction: if pf + pb > 0.0 { pb / (pf + pb) } else { 0.0 },
        subharmonic_ratio: s.subharmonic_ratio,
        superharmonic_ratio: s.superharmonic_ratio,
        largest_subsynchronous,
        harmonics_above_5pct,
        dc_y_m: s.dc_y,
        dc_z_m: s.dc_z,
        verdict: r.classification.verdict.to_string(),
        precession: s.orbit.precession.as_str().into(),
        contact_fraction: r.contacts.iter().map(|c| c.fraction).collect(),
    })
}

/// The measures of a run-up, with the resonances of each tracked order near `N₁/order`.
pub fn runup_measures(spec: &crate::runup::RunupSpec, r: &RunupResult, n1: f64) -> RunupMeasures {
    let best = r
        .peaks
        .iter()
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude));
    let orders = r
        .orders
        .iter()
        .map(|o| {
            let amp: Vec<f64> =
                o.y.amplitude
                    .iter()
                    .zip(&o.z.amplitude)
                    .map(|(a, b)| a.max(*b))
                    .collect();
            let sp = &o.y.speed_rpm;
            let (mut max_m, mut max_at) = (0.0, f64::NAN);
            for (a, s) in amp.iter().zip(sp) {
                if *a > max_m {
                    (max_m, max_at) = (*a, *s);
                }
            }
            let c = n1 / o.order;
            let (mut wp, mut wr) = (0.0, f64::NAN);
            let (mut flank, mut nf) = (0.0, 0usize);
            for (a, s) in amp.iter().zip(sp) {
                let d = (s - c).abs() / c;
                if d <= 0.2 && *a > wp {
                    (wp, wr) = (*a, *s);
                } else if d > 0.2 && d <= 0.4 {
                    flank += a;
                    nf += 1;
                }
            }
            OrderPeak {
                order: o.order,
                max_m,
                max_at_rpm: max_at,
                window_peak_m: wp,
                window_peak_rpm: wr,
                resonance_ratio: (nf > 0 && flank > 0.0 && wp > 0.0)
                    .then(|| wp / (flank / nf as f64)),
            }
        })
        .collect();
    RunupMeasures {
        from_rpm: spec.from_rpm,
        to_rpm: spec.to_rpm,
        rate_rpm_per_s: spec.rate_rpm_per_s,
        peak_1x_rpm: best.map(|p| p.speed_rpm),
        peak_1x_m: best.map(|p| p.amplitude),
        orders,
        window_revs: r.window.revs,
        window: r.window.reason.clone(),
        periods: r.window.periods.clone(),
        leading: r.window.leading.clone(),
        dwell: dwell(spec, r),
    }
}

/// The handbook's expectation of a fault, as written in the table.
pub fn expectation(f: FaultKind) -> &'static str {
    match f {
        FaultKind::Healthy => "unbalance → 1X, forward, elliptical",
        FaultKind::Looseness => "looseness → nX harmonics and 1/2X",
        FaultKind::Rub => "rub → fractional orders (1/2X, 1/3X) and backward whirl",
        FaultKind::Crack => "crack → 2X resonance at 1/2 of the first critical speed",
        FaultKind::Misalignment => "misalignment → 2X (often above 1/2 of 1X)",
        FaultKind::OilWhirl => {
            "oil whirl → forward 0.42–0.49X, above 1X; oil whip → locked to the first critical"
        }
        FaultKind::Clearance => "clearance → 1X with harmonics (2X, 3X), truncated orbit",
    }
}

/// The threshold each check applies, as written on the page.
pub fn criterion(f: FaultKind) -> &'static str {
    match f {
        FaultKind::Healthy => "1X is the largest line and the other lines sum to < 10 % of it",
        FaultKind::Looseness => {
            "super-harmonic ratio Σ(>1X)/1X ≥ 0.25 with ≥ 2 of 2X–5X above 5 % of 1X, or 1/2X ≥ 5 % of 1X"
        }
        FaultKind::Rub => {
            "1/2X or 1/3X ≥ 10 % of 1X (semi-major axes) and backward power fraction ≥ 0.1, at 2.8 N₁"
        }
        FaultKind::Crack => {
            "run-up: 2X peak within ±20 % of N₁/2 at least 1.5 × the 2X on its flanks"
        }
        FaultKind::Misalignment => "2X/1X ≥ 0.5 (semi-major axes)",
        FaultKind::OilWhirl => {
            "largest sub-synchronous line forward, ≥ 1X, at 0.42–0.49X or (below 0.49X) locked \
             between the first mode's frequency at the onset and 1.05 N₁"
        }
        FaultKind::Clearance => "super-harmonic ratio ≥ 0.1, or 1/2X ≥ 5 % of 1X",
    }
}

fn f3(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        "∞".into()
    }
}

/// Where a run was made: its speed and, for a fault whose line locks to a mode, the band.
#[derive(Debug, Clone, Copy)]
pub struct At {
    pub speed_rpm: f64,
    pub lock_rpm: Option<(f64, f64)>,
}

/// The handbook check of one run (module documentation).
pub fn check(f: FaultKind, m: &Measures, ru: Option<&RunupMeasures>, at: At) -> Check {
    let sub = m.subharmonic_ratio.unwrap_or(f64::INFINITY);
    let sup = m.superharmonic_ratio.unwrap_or(f64::INFINITY);
    let r = |a: f64| {
        if m.one_x_m > 0.0 {
            a / m.one_x_m
        } else {
            f64::INFINITY
        }
    };
    match f {
        FaultKind::Healthy => {
            let top = m.dominant.first().map_or(0.0, |l| l.order);
            let rest = sub + sup;
            Check {
                met: (top - 1.0).abs() < 1e-9 && rest < 0.1,
                value: rest,
                text: format!("largest line {}X; other lines Σ/1X = {}", f3(top), f3(rest)),
            }
        }
        FaultKind::Looseness => {
            let half = r(m.half_x_m);
            Check {
                met: (sup >= 0.25 && m.harmonics_above_5pct >= 2) || half >= 0.05,
                value: sup,
                text: format!(
                    "Σ(>1X)/1X = {}, {} of 2X–5X ≥ 5 %, 1/2X/1X = {}",
                    f3(sup),
                    m.harmonics_above_5pct,
                    f3(half)
                ),
            }
        }
        FaultKind::Rub => {
            let (half, third) = (r(m.half_x_m), r(m.third_x_m));
            let frac = half.max(third);
            Check {
                met: frac >= 0.1 && m.backward_fraction >= 0.1,
                value: frac,
                text: format!(
                    "1/2X/1X = {}, 1/3X/1X = {}, Σ(<1X)/1X = {}, backward power {:.1} %{}",
                    f3(half),
                    f3(third),
                    f3(sub),
                    100.0 * m.backward_fraction,
                    m.contact_fraction
                        .first()
                        .map(|c| format!(", in contact {:.0} %", 100.0 * c))
                        .unwrap_or_default()
                ),
            }
        }
        FaultKind::Crack => {
            let two = ru.and_then(|u| u.orders.iter().find(|o| o.order == 2.0));
            match two {
                Some(o) => {
                    let rr = o.resonance_ratio.unwrap_or(0.0);
                    Check {
                        met: rr >= 1.5,
                        value: o.window_peak_m,
                        text: format!(
                            "run-up 2X peak {:.3} µm at {:.0} r/min, {:.1} × its flanks; steady 2X/1X = {}",
                            o.window_peak_m * 1e6,
                            o.window_peak_rpm,
                            rr,
                            f3(r(m.two_x_m))
                        ),
                    }
                }
                None => Check {
                    met: false,
                    value: 0.0,
                    text: "no run-up".into(),
                },
            }
        }
        FaultKind::Misalignment => {
            let v = r(m.two_x_m);
            Check {
                met: v >= 0.5,
                value: v,
                text: format!("2X/1X = {}", f3(v)),
            }
        }
        FaultKind::OilWhirl => match &m.largest_subsynchronous {
            Some(l) => {
                let forward = l.backward_share < 0.5;
                let whirl = (0.42..=0.49).contains(&l.order);
                let line_rpm = l.order * at.speed_rpm;
                let locked = l.order < 0.49
                    && at
                        .lock_rpm
                        .is_some_and(|(lo, hi)| (lo..=hi).contains(&line_rpm));
                let kind = if whirl && locked {
                    "in the whirl band, locked to the first mode (whip)"
                } else if whirl {
                    "in the whirl band"
                } else if locked {
                    "locked to the first mode (whip)"
                } else if (l.order - 0.5).abs() < 0.01 {
                    "half-speed whirl (the π-film's 0.5X, above the band)"
                } else {
                    "neither in the band nor locked"
                };
                Check {
                    met: (whirl || locked) && forward && l.ratio_to_1x >= 1.0,
                    value: l.ratio_to_1x,
                    text: format!(
                        "largest sub-synchronous line {:.3}X = {:.2} Hz{}, semi-major/1X = {}, \
                         {}: {kind}",
                        l.order,
                        line_rpm / 60.0,
                        at.lock_rpm
                            .map(|(lo, hi)| format!(
                                " (lock band {:.2}–{:.2} Hz)",
                                lo / 60.0,
                                hi / 60.0
                            ))
                            .unwrap_or_default(),
                        f3(l.ratio_to_1x),
                        if forward { "forward" } else { "backward" }
                    ),
                }
            }
            None => Check {
                met: false,
                value: 0.0,
                text: "no sub-synchronous line above 1 % of the largest".into(),
            },
        },
        FaultKind::Clearance => {
            let half = r(m.half_x_m);
            Check {
                met: sup >= 0.1 || half >= 0.05,
                value: sup,
                text: format!("Σ(>1X)/1X = {}, 1/2X/1X = {}", f3(sup), f3(half)),
            }
        }
    }
}

/// One severity's computed results.
#[derive(Debug, Clone, Serialize)]
pub struct SeverityResult {
    pub severity: usize,
    pub label: String,
    pub speed_rpm: f64,
    pub node: usize,
    pub measures: Option<Measures>,
    pub runup: Option<RunupMeasures>,
    pub check: Option<Check>,
    /// The failure messages of its runs, if any.
    pub failed: Vec<String>,
    pub model: Option<crate::solve::reduce::ModelInfo>,
    pub method: Option<&'static str>,
    pub wall_s: f64,
}

/// One row of the signature table (a fault over its severities).
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub fault: &'static str,
    pub title: &'static str,
    pub expectation: &'static str,
    pub criterion: &'static str,
    /// `"skipped"`, `"failed"` or the number of severities that meet the expectation, e.g.
    /// `"yes (3/3)"`, `"partly (1/3)"`, `"no (0/3)"`.
    pub verdict: String,
    /// The characteristic number grows with the severity (None: fewer than two results).
    pub monotone: Option<bool>,
    pub skipped: Option<String>,
    pub severities: Vec<SeverityResult>,
}

/// The results of one outcome.
pub fn severity_result(o: &Outcome, n1: f64) -> SeverityResult {
    let v = &o.variant;
    let mut failed = Vec::new();
    let measures = match &o.steady {
        Ok(r) => match measures(r) {
            Ok(m) => Some(m),
            Err(e) => {
                failed.push(format!("signatures: {e}"));
                None
            }
        },
        Err(e) => {
            failed.push(format!("steady run at {:.0} r/min: {e}", v.speed_rpm));
            None
        }
    };
    let runup = match &o.runup {
        Ok((s, r)) => Some(runup_measures(s, r, n1)),
        Err(e) => {
            failed.push(format!("run-up: {e}"));
            None
        }
    };
    let at = At {
        speed_rpm: v.speed_rpm,
        lock_rpm: v.lock_rpm,
    };
    let check = measures
        .as_ref()
        .map(|m| check(v.fault, m, runup.as_ref(), at));
    let (model, method) = match &o.steady {
        Ok(r) => (Some(r.model.clone()), Some(r.method)),
        Err(_) => (None, None),
    };
    SeverityResult {
        severity: v.severity,
        label: v.label.clone(),
        speed_rpm: v.speed_rpm,
        node: v.node,
        measures,
        runup,
        check,
        failed,
        model,
        method,
        wall_s: o.wall_s,
    }
}

/// The row of a fault section.
pub fn row(s: &FaultSection, n1: f64) -> Row {
    let sev: Vec<SeverityResult> = s.outcomes.iter().map(|o| severity_result(o, n1)).collect();
    let checks: Vec<&Check> = sev.iter().filter_map(|r| r.check.as_ref()).collect();
    let met = checks.iter().filter(|c| c.met).count();
    let verdict = if s.skipped.is_some() {
        "skipped".to_string()
    } else if checks.is_empty() {
        "failed".to_string()
    } else {
        let n = sev.len();
        let word = if met == n {
            "yes"
        } else if met == 0 {
            "no"
        } else {
            "partly"
        };
        format!("{word} ({met}/{n})")
    };
    let monotone =
        (checks.len() >= 2 && checks.len() == sev.len() && s.fault != FaultKind::Healthy)
            .then(|| checks.windows(2).all(|w| w[1].value >= w[0].value));
    Row {
        fault: s.fault.slug(),
        title: s.fault.title(),
        expectation: expectation(s.fault),
        criterion: criterion(s.fault),
        verdict,
        monotone,
        skipped: s.skipped.clone(),
        severities: sev,
    }
}
