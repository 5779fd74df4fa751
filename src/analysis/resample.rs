//! Resampling a measured record at equal shaft angles over whole revolutions (computed order
//! tracking), the input every analysis of [`crate::analysis`] expects.
//!
//! # Shaft angle
//! * [`ShaftAngle::Speed`]: a constant speed Ω, `φ(t) = Ω t` (the record's time origin is
//!   the keyphasor, φ = 0 at t = 0, as in a simulation).
//! * [`ShaftAngle::Keyphasor`]: the instants `t_k` of a once-per-revolution mark,
//!   `φ(t) = 2π (k + (t − t_k)/(t_{k+1} − t_k))` between marks `k` and `k + 1` (constant speed
//!   within each revolution); φ = 0 at the first mark. [`keyphasor_marks`] finds them in a
//!   pulse signal, [`regularise_marks`] removes their sampling jitter.
//!
//! # Grid
//! Revolution `k` holds the `N` samples at `φ = 2π(k + (j+1)/N)`, `j = 0..N−1`: its last sample
//! sits on the keyphasor `φ = 2π(k+1)` (the once-per-revolution Poincaré section, as in
//! [`crate::run`]). Every whole revolution inside the record is taken.
//!
//! # Interpolation
//! At each grid instant `τ`, the cubic Lagrange polynomial through the four samples around `τ`
//! (two on either side; one-sided at the ends), on any time grid, uniform or not. Its error is
//! `|x⁗| h⁴ / 24`-bounded: for a harmonic of order `o` sampled `S` times per revolution,
//! ≈ `(2π o / S)⁴ / 24` relative (2.4e-7 for `o = 1`, `S = 256`; 4e-5 for `o = 5`). A grid
//! instant that coincides with a sample returns that sample exactly. Resampling below the data
//! rate does not filter: content above the new Nyquist order `N/2` aliases.

use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Fewest whole revolutions a record must hold.
pub const MIN_REVS: usize = 10;

/// How the shaft angle is known.
#[derive(Debug, Clone, PartialEq)]
pub enum ShaftAngle {
    /// Constant speed (r/min), φ = Ω t.
    Speed { rpm: f64 },
    /// Instants (s) of the once-per-revolution mark, increasing.
    Keyphasor { marks: Vec<f64> },
}

/// A record at equal shaft angles over whole revolutions.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleRecord {
    pub samples_per_rev: usize,
    pub n_revs: usize,
    /// Angle (rad) of the first sample: `2π(k₀ + 1/N)`.
    pub phi0: f64,
    /// Grid instants (s) and the resampled signals.
    pub t: Vec<f64>,
    pub signals: Vec<Vec<f64>>,
    /// Mean speed over the revolutions taken (r/min).
    pub speed_rpm: f64,
    /// Speed of each revolution (r/min; all equal for [`ShaftAngle::Speed`]).
    pub rev_speed_rpm: Vec<f64>,
}

impl AngleRecord {
    /// Keep the last `revs` revolutions (all if `revs ≥ n_revs`).
    pub fn keep_last(&mut self, revs: usize) {
        if revs >= self.n_revs {
            return;
        }
        let drop = self.n_revs - revs;
        let cut = drop * self.samples_per_rev;
        self.t.drain(..cut);
        for s in &mut self.signals {
            s.drain(..cut);
        }
        self.rev_speed_rpm.drain(..drop);
        self.phi0 += 2.0 * PI * drop as f64;
        self.n_revs = revs;
        self.speed_rpm = self.rev_speed_rpm.len() as f64
            / self.rev_speed_rpm.iter().map(|s| 1.0 / s).sum::<f64>();
    }
}

/// Revolutions of a record of `n_revs` that the analyses use: the largest multiple of 12
/// (records of at least 36 revolutions), 6 (at least 12) or 2, so that the lines of P1, P2,
/// P3, P4, P6 (P12) motions fall on spectrum bins ([`super::spectrum`]).
pub fn whole_period_revs(n_revs: usize) -> usize {
    let m = if n_revs >= 36 {
        12
    } else if n_revs >= 12 {
        6
    } else {
        2
    };
    (n_revs / m * m).max(1)
}

/// Rising crossings of the level halfway between the minimum and maximum of `pulse` (a
/// once-per-revolution pulse train), each located by linear interpolation between the two
/// samples around it.
pub fn keyphasor_marks(t: &[f64], pulse: &[f64]) -> Result<Vec<f64>> {
    let (lo, hi) = pulse
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if hi <= lo || !(hi - lo).is_finite() {
        return Err(Error::input(
            "keyphasor: the column is constant (no once-per-revolution pulse)",
        ));
    }
    let level = 0.5 * (lo + hi);
    let mut marks = Vec::new();
    for i in 1..pulse.len() {
        let (a, b) = (pulse[i - 1], pulse[i]);
        if a < level && b >= level {
            let f = (level - a) / (b - a);
            marks.push(t[i - 1] + f * (t[i] - t[i - 1]));
        }
    }
    Ok(marks)
}

/// Largest residual (fraction of the mean revolution time) of the quadratic fit that
/// [`regularise_marks`] accepts.
pub const MARK_FIT_TOLERANCE: f64 = 0.02;

/// Keyphasor marks of a steady or steadily accelerating shaft, freed of their sampling jitter:
/// the least-squares quadratic `t_k = c₀ + c₁k + c₂k²` through the marks (constant angular
/// acceleration), evaluated at every `k`. A mark located on a sampled pulse edge is off by up
/// to half a sample step; the fit averages that error over all marks. `None` when a mark lies
/// more than [`MARK_FIT_TOLERANCE`] of a revolution from the fit (a speed that does not
/// follow a quadratic: use the marks as they are) or there are fewer than 4 marks.
pub fn regularise_marks(marks: &[f64]) -> Option<Vec<f64>> {
    let n = marks.len();
    if n < 4 {
        return None;
    }
    // Centred, scaled abscissa for conditioning.
    let c = 0.5 * (n - 1) as f64;
    let u: Vec<f64> = (0..n).map(|k| (k as f64 - c) / c.max(1.0)).collect();
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (k, &uk) in u.iter().enumerate() {
        let row = [1.0, uk, uk * uk];
        for i in 0..3 {
            b[i] += row[i] * marks[k];
            for j in 0..3 {
                a[i][j] += row[i] * row[j];
            }
        }
    }
    let coef = solve3(a, b)?;
    let fit: Vec<f64> = u
        .iter()
        .map(|&uk| coef[0] + coef[1] * uk + coef[2] * uk * uk)
        .collect();
    let period = (marks[n - 1] - marks[0]) / (n - 1) as f64;
    let worst = fit
        .iter()
        .zip(marks)
        .map(|(f, m)| (f - m).abs())
        .fold(0.0, f64::max);
    (worst <= MARK_FIT_TOLERANCE * period && fit.windows(2).all(|w| w[1] > w[0])).then_some(fit)
}

/// Solve a 3×3 system by Cramer's rule (`None` if singular).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    if d.abs() < 1e-300 || !d.is_finite() {
        return None;
    }
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *xc = det(&m) / d;
    }
    Some(x)
}

/// Cubic Lagrange value at `tau` through the four samples around index `i` (`t[i] ≤ τ`).
fn lagrange4(t: &[f64], x: &[f64], i: usize, tau: f64) -> f64 {
    let s = i.saturating_sub(1).min(t.len() - 4);
    let mut v = 0.0;
    for a in s..s + 4 {
        if t[a] == tau {
            return x[a];
        }
        let mut w = 1.0;
        for b in s..s + 4 {
            if b != a {
                w *= (tau - t[b]) / (t[a] - t[b]);
            }
        }
        v += w * x[a];
    }
    v
}

/// Check a time column and signals: equal lengths, finite, strictly increasing time, ≥ 4
/// samples. Errors name the sample (0-based).
pub fn check_record(t: &[f64], signals: &[&[f64]]) -> Result<()> {
    if t.len() < 4 {
        return Err(Error::input(format!(
            "record: {} samples (at least 4 needed)",
            t.len()
        )));
    }
    for (c, s) in signals.iter().enumerate() {
        if s.len() != t.len() {
            return Err(Error::input(format!(
                "record: signal {c} has {} samples, time {}",
                s.len(),
                t.len()
            )));
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(Error::input(format!(
                "record: signal {c}, sample {i} is not finite"
            )));
        }
    }
    if let Some(i) = t.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(format!(
            "record: time sample {i} is not finite"
        )));
    }
    if let Some(i) = (1..t.len()).find(|&i| t[i] <= t[i - 1]) {
        return Err(Error::input(format!(
            "record: time is not increasing at sample {i} ({} after {})",
            t[i],
            t[i - 1]
        )));
    }
    Ok(())
}

/// Mean samples per revolution of a record with the given angle.
pub fn data_samples_per_rev(t: &[f64], angle: &ShaftAngle) -> f64 {
    let span = t[t.len() - 1] - t[0];
    let revs = match angle {
        ShaftAngle::Speed { rpm } => span * rpm / 60.0,
        ShaftAngle::Keyphasor { marks } => {
            let p = (marks[marks.len() - 1] - marks[0]) / (marks.len() - 1) as f64;
            span / p
        }
    };
    (t.len() - 1) as f64 / revs
}

/// Resample `signals` (sampled at `t`) at `samples_per_rev` equal angles per revolution over
/// every whole revolution of the record (module documentation).
pub fn resample(
    t: &[f64],
    signals: &[&[f64]],
    angle: &ShaftAngle,
    samples_per_rev: usize,
) -> Result<AngleRecord> {
    check_record(t, signals)?;
    if samples_per_rev < 4 {
        return Err(Error::input("resample: at least 4 samples per revolution"));
    }
    let n = samples_per_rev;
    let (t0, t1) = (t[0], t[t.len() - 1]);
    // Grid angles in revolutions; a tolerance of 1e-9 rev keeps samples that sit on the grid
    // up to round-off (a simulation's record).
    let tol = 1e-9;
    let (k0, k1, time_at): (i64, i64, Box<dyn Fn(f64) -> f64>) = match angle {
        ShaftAngle::Speed { rpm } => {
            if !(rpm.is_finite() && *rpm > 0.0) {
                return Err(Error::input(format!(
                    "resample: speed {rpm} r/min must be positive"
                )));
            }
            let rev_s = 60.0 / rpm;
            let (r0, r1) = (t0 / rev_s, t1 / rev_s);
            let k0 = (r0 - 1.0 / n as f64 - tol).ceil() as i64;
            let k1 = (r1 + tol).floor() as i64;
            (k0, k1, Box::new(move |rev: f64| rev * rev_s))
        }
        ShaftAngle::Keyphasor { marks } => {
            if let Some(i) = (1..marks.len()).find(|&i| marks[i] <= marks[i - 1]) {
                return Err(Error::input(format!(
                    "resample: keyphasor mark {i} is not after mark {}",
                    i - 1
                )));
            }
            if marks.len() < 2 {
                return Err(Error::input(format!(
                    "resample: {} keyphasor marks (a revolution needs two)",
                    marks.len()
                )));
            }
            let m = marks.clone();
            let last = (m.len() - 1) as i64;
            let f = move |rev: f64| {
                let k = (rev.floor().max(0.0) as usize).min(m.len() - 2);
                m[k] + (rev - k as f64) * (m[k + 1] - m[k])
            };
            (0, last, Box::new(f))
        }
    };
    on_grid(t, signals, n, (k0, k1), &*time_at)
}

/// Resample `signals` at `n` equal angles per revolution over revolutions `k0..k1`, where
/// `time_at(rev)` is the instant the shaft reaches `rev` revolutions (any monotone angle law:
/// constant speed, keyphasor marks, a prescribed speed profile).
pub fn on_grid(
    t: &[f64],
    signals: &[&[f64]],
    n: usize,
    (k0, k1): (i64, i64),
    time_at: &dyn Fn(f64) -> f64,
) -> Result<AngleRecord> {
    check_record(t, signals)?;
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let revs = (k1 - k0).max(0) as usize;
    if revs < MIN_REVS {
        return Err(Error::input(format!(
            "record: {revs} whole revolutions (at least {MIN_REVS} are needed)"
        )));
    }
    let mut grid = Vec::with_capacity(revs * n);
    for k in k0..k1 {
        for j in 0..n {
            let rev = k as f64 + (j + 1) as f64 / n as f64;
            grid.push(time_at(rev).clamp(t0, t1));
        }
    }
    let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(grid.len()); signals.len()];
    let mut i = 0;
    for &tau in &grid {
        while i + 1 < t.len() - 1 && t[i + 1] <= tau {
            i += 1;
        }
        for (o, s) in out.iter_mut().zip(signals) {
            o.push(lagrange4(t, s, i, tau));
        }
    }
    let rev_speed_rpm: Vec<f64> = (k0..k1)
        .map(|k| 60.0 / (time_at(k as f64 + 1.0) - time_at(k as f64)))
        .collect();
    let span = time_at(k1 as f64) - time_at(k0 as f64);
    Ok(AngleRecord {
        samples_per_rev: n,
        n_revs: revs,
        phi0: 2.0 * PI * (k0 as f64 + 1.0 / n as f64),
        t: grid,
        signals: out,
        speed_rpm: 60.0 * revs as f64 / span,
        rev_speed_rpm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_on_the_grid_come_back_unchanged() {
        let rpm = 1800.0;
        let n = 32;
        let dt = 60.0 / rpm / n as f64;
        let t: Vec<f64> = (0..12 * n + 1).map(|k| k as f64 * dt).collect();
        let x: Vec<f64> = t.iter().map(|t| (t * 7.0).sin()).collect();
        let r = resample(&t, &[&x], &ShaftAngle::Speed { rpm }, n).unwrap();
        assert_eq!(r.n_revs, 12);
        for (k, v) in r.signals[0].iter().enumerate() {
            // Grid instants equal the sample instants to round-off (1e-16 s): exact values.
            assert!((v - x[k + 1]).abs() < 1e-12, "{k}");
        }
    }

    #[test]
    fn cubic_interpolation_error_on_a_jittered_grid() {
        // x = cos φ sampled at 200 uneven instants per revolution (steps 0.7–1.3 of the
        // mean): bound (2π·1.3/200)⁴/24 ≈ 1.1e-7; measured max 4.6e-8, tolerance 3x.
        let rpm = 600.0;
        let mut t = Vec::new();
        let mut s = 0.0;
        let mut k = 0u64;
        while s < 1.3 {
            t.push(s);
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (k >> 11) as f64 / (1u64 << 53) as f64;
            s += 0.1 / 200.0 * (0.7 + 0.6 * u);
        }
        let w = rpm * PI / 30.0;
        let x: Vec<f64> = t.iter().map(|t| (w * t).cos()).collect();
        let r = resample(&t, &[&x], &ShaftAngle::Speed { rpm }, 64).unwrap();
        let err =
            r.t.iter()
                .zip(&r.signals[0])
                .map(|(t, v)| (v - (w * t).cos()).abs())
                .fold(0.0, f64::max);
        assert!(err < 1.4e-7, "{err}");
    }

    #[test]
    fn keyphasor_marks_of_a_pulse_train() {
        let t: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-3).collect();
        let p: Vec<f64> = (0..1000)
            .map(|k| if k % 100 < 5 { 5.0 } else { 0.0 })
            .collect();
        let m = keyphasor_marks(&t, &p).unwrap();
        assert_eq!(m.len(), 9); // t = 0 starts high: no rising edge there
        assert!((m[0] - 0.0995).abs() < 1e-9, "{m:?}");
    }

    #[test]
    fn quadratic_fit_removes_mark_jitter_and_refuses_a_jump() {
        // Marks of a steady acceleration with ±0.5 % of a revolution of jitter.
        let truth: Vec<f64> = (0..40)
            .map(|k| 0.01 * k as f64 + 1e-6 * (k * k) as f64)
            .collect();
        let jit: Vec<f64> = truth
            .iter()
            .enumerate()
            .map(|(k, t)| t + 5e-5 * if k % 3 == 0 { 1.0 } else { -0.5 })
            .collect();
        let fit = regularise_marks(&jit).unwrap();
        let err = fit
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Measured 7.2e-6 s (the jitter pattern repeats every 3 marks, so its mean shifts the
        // fit); raw jitter 5e-5 s; tolerance 3x.
        assert!(err < 2.2e-5, "{err}");
        let mut jump = truth.clone();
        for t in jump.iter_mut().skip(20) {
            *t += 0.005; // half a revolution lost
        }
        assert!(regularise_marks(&jump).is_none());
    }
}
