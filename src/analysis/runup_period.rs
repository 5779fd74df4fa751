//! The period of a run-up's motion, revolution by revolution, from its once-per-revolution
//! (Poincaré) points, and the order-tracking window it calls for.
//!
//! A steady run's verdict counts the distinct points of a settled section
//! ([`super::poincare`]); a run-up never settles, its section drifts with the speed. Here each
//! revolution `k` has its section point `p_k = (y, z)` at `φ = 2πk` and the RMS radius `s_k` of
//! its orbit about the revolution's mean. The motion near `k` is called period-`q` when, over
//! the `4q` revolutions around `k`, the second difference at lag `q` is small:
//!
//! ```text
//! r_q = max_j |p_{j+q} − 2 p_j + p_{j−q}| / max_j s_j ≤ LOCAL_TOL,
//! ```
//!
//! for the least such `q ≤ MAX_LOCAL_PERIOD`; no such `q`: not periodic there (a passage, a
//! beat, a transient, quasi-periodic or chaotic motion). A run-up's section drifts with the
//! speed, by several percent of the orbit per revolution in a fast one (a first difference
//! `|p_{j+q} − p_j|` called a linear rotor's quick atlas run-up "no period" throughout): the
//! drift's linear part cancels here and its curvature `c` per revolution² leaves `q² c`, so a
//! drift is read as period 1 except where the 1X changes quickly (at a critical passed in a few
//! revolutions). A sub-harmonic `1/p` of section amplitude `h` leaves `4 sin²(πq/p) h` at lag
//! `q`: `4h` for 1/2X at `q = 1`, so one that passes as period 1 is below `LOCAL_TOL · s/4`, and
//! the 1X it leaks into a one-revolution window is below `0.85 h`
//! ([`super::order_tracking`]). A whirl at a ratio near `k/q`, `ν = k/q − δ`, turns by `2πqδ`
//! per `q` revolutions, which the test takes for drift while `4 sin²(πqν) h ≤ LOCAL_TOL · s`:
//! a growing whirl at 0.458X passes as P2 while its section amplitude is below about 0.18 s,
//! one at 0.438X as P5 (measured on the quick atlas's oil-whirl dwells, which chose windows of
//! 2, 10 and 5 revolutions for a quasi-periodic motion). A period `q ≥ 2` must therefore also
//! pass a contrast that tells the two apart. The lag-`q` second difference
//! `D_q(j) = p_{j+q} − 2p_j + p_{j−q}` of a true period `q` is the drift's alone, `q²` times
//! its curvature, the same at neighbouring `j`; a whirl leaves in it `4 sin²(πqν) h`, turning
//! by `2πν` from one revolution to the next. Its change
//!
//! ```text
//! e_q = max_j |D_q(j+1) − D_q(j)| / max_j s_j ≤ CONTRAST · r_1
//! ```
//!
//! has neither a quadratic drift nor a period-`q` pattern (the operator `(E^q − 1)²(E − 1)`
//! in the shift `E` cancels both; a cubic drift `d k³` leaves `6 d q²`), and for a whirl
//! `e_q/r_1 = 2 sin²(πqν)/|sin πν|` when it dominates `r_1` (0.136 for 0.458X at `q = 2`, 0.65
//! for 0.438X at `q = 5`, 0.008 for 0.396X at `q = 5`). A drift only adds to `r_1`, but then
//! it is bounded by the recurrence test, `q² · 2c ≤ LOCAL_TOL · s`, while `r_1 > LOCAL_TOL · s`
//! (not period 1): the whirl carries about `1 − 1/q²` of `r_1` or more and is refused
//! whatever its size (tests/analysis/runup_period_detector.rs scans seven decades). A true
//! period `q` passes whatever the size of its sub-harmonic, since `e_q` holds neither. The
//! first contrast (session 9), `r_q ≤ 0.02 r_1`, compared the drift at lag `q` with the
//! sub-harmonic at lag 1 and refused a true P2 whose 1/2X was below ≈ 50 times the drift's
//! curvature; it accepted about the same band of saturated whirls near 1/2X (`|qν − k| ≤
//! 0.045` against `≤ 0.050` here).
//!
//! The run's window ([`choose_window`]) is the least common multiple of the tracked orders'
//! windows and of every period `p ≥ 2` that holds over a stretch of at least `4p`
//! revolutions (two or more such periods: P2 and P3 → 6), at most
//! [`MAX_WINDOW_REVS`].

use super::order_tracking::{hermite_at, window_revs, MAX_WINDOW_REVS};
use crate::solve::speed::SpeedProfile;

/// Largest period looked for along a run-up (revolutions).
pub const MAX_LOCAL_PERIOD: usize = 6;

/// Recurrence tolerance, relative to the orbit's RMS radius (module documentation).
pub const LOCAL_TOL: f64 = 0.05;

/// A period `q ≥ 2` must also have the change of its lag-`q` second difference from one
/// revolution to the next within `CONTRAST` times the lag-1 second difference over the same
/// revolutions (module documentation).
pub const CONTRAST: f64 = 0.05;

/// A period `p` chooses the window when it holds over at least `MIN_PERIODS · p` revolutions.
pub const MIN_PERIODS: usize = 4;

/// One whole revolution of a run-up record: its section point and orbit size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionPoint {
    /// Speed (r/min) and time (s) at the revolution's start `φ = 2πk`.
    pub speed_rpm: f64,
    pub time_s: f64,
    /// `(y, z)` at `φ = 2πk` (m).
    pub point: [f64; 2],
    /// RMS distance of the revolution's orbit from its mean (m).
    pub rms: f64,
}

/// A stretch of consecutive revolutions with one local period (`None`: not periodic).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PeriodStretch {
    pub period: Option<usize>,
    /// Revolutions `[start, end)` of the section.
    pub revs: [usize; 2],
    pub from_rpm: f64,
    pub to_rpm: f64,
}

/// The order-tracking window of a run and why.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WindowChoice {
    /// Revolutions of the common window.
    pub revs: usize,
    /// The periods ≥ 2 that chose it (each over at least `MIN_PERIODS · p` revolutions).
    pub periods: Vec<usize>,
    /// The stretches of the run by local period.
    pub stretches: Vec<PeriodStretch>,
    /// One sentence: what was detected and what window follows (and, from a run-up that
    /// tracks the sub-harmonics, which of them is the largest).
    pub reason: String,
    /// Per period of `periods`, the sub-harmonic `k/p` whose tracked amplitude is largest
    /// over that period's stretch, when the run-up tracks them ([`subharmonic_orders`]);
    /// empty from [`choose_window`].
    pub leading: Vec<f64>,
}

/// The sub-harmonics of the periods `p ≥ 2` in `periods`: every `k/p < 1` in lowest terms,
/// ascending, each once (P5: 1/5, 2/5, 3/5, 4/5; P4: 1/4, 3/4, its 1/2 being P2's). A period-`p`
/// motion's section repeats every `p` revolutions, so its lines are at the multiples of
/// `1/p`, and which of them carries the motion is the run's, not the period's (a whirl within
/// 1 % of 2/5X is P5 with its line at 2/5X). Over the run's window, a multiple of `p`, each
/// makes whole cycles and is orthogonal to the others.
pub fn subharmonic_orders(periods: &[usize]) -> Vec<f64> {
    let mut out: Vec<(usize, usize)> = periods
        .iter()
        .filter(|&&p| p >= 2)
        .flat_map(|&p| (1..p).filter(move |&k| gcd(k, p) == 1).map(move |k| (k, p)))
        .collect();
    out.sort_by(|a, b| (a.0 * b.1).cmp(&(b.0 * a.1)));
    out.dedup();
    out.into_iter().map(|(k, p)| k as f64 / p as f64).collect()
}

/// The section points of every whole revolution of `(y, ẏ)`, `(z, ż)` sampled at `t0 + k·dt`
/// under `profile` (the orbit's RMS from 32 angles of the revolution).
pub fn section_points(
    profile: &SpeedProfile,
    (t0, dt): (f64, f64),
    (y, vy): (&[f64], &[f64]),
    (z, vz): (&[f64], &[f64]),
) -> Vec<SectionPoint> {
    const N: usize = 32;
    let two_pi = 2.0 * std::f64::consts::PI;
    if y.len() < 2 || dt <= 0.0 {
        return vec![];
    }
    let t_end = t0 + (y.len() - 1) as f64 * dt;
    let (phi0, phi1) = (profile.at(t0).2, profile.at(t_end).2);
    let (k0, k1) = (
        (phi0 / two_pi).ceil() as i64,
        (phi1 / two_pi).floor() as i64,
    );
    let at = |phi: f64| -> Option<(f64, [f64; 2])> {
        let t = profile.time_at_angle(phi)?;
        Some((
            t,
            [hermite_at(t0, dt, y, vy, t)?, hermite_at(t0, dt, z, vz, t)?],
        ))
    };
    let mut out = Vec::new();
    for k in k0..k1 {
        let mut pts = Vec::with_capacity(N);
        for j in 0..N {
            match at(two_pi * (k as f64 + j as f64 / N as f64)) {
                Some(p) => pts.push(p),
                None => break,
            }
        }
        if pts.len() < N {
            continue;
        }
        let (my, mz) = pts
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.1[0], a.1 + p.1[1]));
        let (my, mz) = (my / N as f64, mz / N as f64);
        let var = pts
            .iter()
            .map(|p| (p.1[0] - my).powi(2) + (p.1[1] - mz).powi(2))
            .sum::<f64>()
            / N as f64;
        let (t, point) = pts[0];
        out.push(SectionPoint {
            speed_rpm: profile.omega(t) * 30.0 / std::f64::consts::PI,
            time_s: t,
            point,
            rms: var.sqrt(),
        });
    }
    out
}

/// The local period at each section point (module documentation): the least `q ≤`
/// [`MAX_LOCAL_PERIOD`] whose lag-`q` second differences over the `4q` revolutions around it
/// are within [`LOCAL_TOL`] of the orbit's RMS radius and, for `q ≥ 2`, change from one
/// revolution to the next by at most [`CONTRAST`] times the lag-1 second differences; `None`
/// if none is (or the record is too short).
pub fn local_periods(pts: &[SectionPoint]) -> Vec<Option<usize>> {
    let n = pts.len();
    let dd = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        ((a[0] - 2.0 * b[0] + c[0]).powi(2) + (a[1] - 2.0 * b[1] + c[1]).powi(2)).sqrt()
    };
    (0..n)
        .map(|k| {
            (1..=MAX_LOCAL_PERIOD).find(|&q| {
                let w = 4 * q;
                if n < w {
                    return false;
                }
                let lo = k.saturating_sub(2 * q).min(n - w);
                let hi = lo + w;
                let s = pts[lo..hi].iter().map(|p| p.rms).fold(0.0, f64::max);
                if s == 0.0 {
                    return true; // no motion: period 1
                }
                // The largest lag-`l` second difference over the window.
                let r = |l: usize| {
                    (lo + l..hi - l)
                        .map(|j| dd(pts[j + l].point, pts[j].point, pts[j - l].point))
                        .fold(0.0, f64::max)
                };
                let rq = r(q);
                if rq > LOCAL_TOL * s {
                    return false;
                }
                if q == 1 {
                    return true;
                }
                // The change of the lag-`q` second difference from one revolution to the next.
                let d = |j: usize| {
                    let (a, b, c) = (pts[j + q].point, pts[j].point, pts[j - q].point);
                    [a[0] - 2.0 * b[0] + c[0], a[1] - 2.0 * b[1] + c[1]]
                };
                let eq = (lo + q..hi - q - 1)
                    .map(|j| {
                        let (a, b) = (d(j + 1), d(j));
                        (a[0] - b[0]).hypot(a[1] - b[1])
                    })
                    .fold(0.0, f64::max);
                eq <= CONTRAST * r(1)
            })
        })
        .collect()
}

/// Consecutive revolutions of equal local period, in order.
pub fn stretches(pts: &[SectionPoint], periods: &[Option<usize>]) -> Vec<PeriodStretch> {
    let mut out: Vec<PeriodStretch> = Vec::new();
    for (k, (p, &q)) in pts.iter().zip(periods).enumerate() {
        match out.last_mut() {
            Some(s) if s.period == q => {
                s.revs[1] = k + 1;
                s.to_rpm = p.speed_rpm;
            }
            _ => out.push(PeriodStretch {
                period: q,
                revs: [k, k + 1],
                from_rpm: p.speed_rpm,
                to_rpm: p.speed_rpm,
            }),
        }
    }
    out
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn lcm(a: usize, b: usize) -> usize {
    a / gcd(a, b) * b
}

/// The window for `orders` over a run whose stretches are `st` (module documentation): the
/// lcm of the orders' windows and of each period `p ≥ 2` holding over at least
/// [`MIN_PERIODS`]` · p` revolutions in one stretch, taken longest first while the lcm stays
/// within [`MAX_WINDOW_REVS`] (a period that would exceed it is named in the reason and left
/// out). `orders` must close together within `MAX_WINDOW_REVS` (checked by the caller).
pub fn choose_window(orders: &[f64], st: Vec<PeriodStretch>) -> WindowChoice {
    let base = orders.iter().fold(1, |l, &o| lcm(l, window_revs(o)));
    let total: usize = st.iter().map(|s| s.revs[1] - s.revs[0]).sum();
    // Per period ≥ 2, its longest qualifying stretch.
    let mut cands: Vec<&PeriodStretch> = Vec::new();
    for s in &st {
        let Some(p) = s.period.filter(|&p| p >= 2) else {
            continue;
        };
        if s.revs[1] - s.revs[0] < MIN_PERIODS * p {
            continue;
        }
        match cands.iter_mut().find(|c| c.period == Some(p)) {
            Some(c) if c.revs[1] - c.revs[0] < s.revs[1] - s.revs[0] => *c = s,
            Some(_) => {}
            None => cands.push(s),
        }
    }
    cands.sort_by_key(|c| std::cmp::Reverse(c.revs[1] - c.revs[0]));
    let (mut revs, mut periods, mut said, mut left) = (base, vec![], vec![], vec![]);
    for c in cands {
        let p = c.period.unwrap_or(1);
        let n = c.revs[1] - c.revs[0];
        let what = format!(
            "P{p} over {:.0}–{:.0} r/min ({n} revolutions)",
            c.from_rpm, c.to_rpm
        );
        if lcm(revs, p) <= MAX_WINDOW_REVS {
            revs = lcm(revs, p);
            periods.push(p);
            said.push(what);
        } else {
            left.push(what);
        }
    }
    periods.sort_unstable();
    let share = |f: &dyn Fn(Option<usize>) -> bool| -> f64 {
        let n: usize = st
            .iter()
            .filter(|s| f(s.period))
            .map(|s| s.revs[1] - s.revs[0])
            .sum();
        100.0 * n as f64 / total.max(1) as f64
    };
    let mut reason = if said.is_empty() {
        format!(
            "no period of 2 to {MAX_LOCAL_PERIOD} revolutions holds over {MIN_PERIODS} periods \
             (P1 over {:.0} % of the revolutions, no period over {:.0} %): the {revs}-revolution \
             window of the orders tracked",
            share(&|p| p == Some(1)),
            share(&|p| p.is_none()),
        )
    } else {
        format!("{}: a {revs}-revolution window", said.join(", "))
    };
    if !left.is_empty() {
        reason.push_str(&format!(
            "; {} left out (the window would exceed {MAX_WINDOW_REVS} revolutions)",
            left.join(", ")
        ));
    }
    WindowChoice {
        revs,
        periods,
        stretches: st,
        reason,
        leading: vec![],
    }
}
