//! Order tracking of run-ups and coast-downs: the 1X (and any order's) amplitude and phase per
//! revolution, by resampling at equal increments of the rotor angle.
//!
//! The signal `x(t)`, sampled with its derivative, is resampled at `φ_j = 2π(k + j/N)` by cubic
//! Hermite interpolation in time (`t(φ)` from the speed profile). Over revolution `k` the order
//! `o` component is the discrete Fourier coefficient
//!
//! ```text
//! X_o,k = (2/N) Σ_j x(t(φ_j)) e^{−i o φ_j},   x ≈ |X_o| cos(o φ + arg X_o),
//! ```
//!
//! exact for a signal that is a trigonometric polynomial of degree < N/2 in φ over the
//! revolution (computed order tracking; Fyfe & Munck, *Mech. Syst. Signal Process.* 11 (1997)).
//!
//! A fractional order `o = p/q` (in lowest terms, `q ≤ 12`) does not close over one
//! revolution: there `e^{−i o φ}` is not orthogonal to the mean or to the integer orders, and a
//! one-revolution sum reads `(4/π)·x̄` at 1/2X from a static offset alone. Such an order is
//! therefore taken over a window of `q` revolutions centred on the revolution's middle angle
//! (`q N` angles, the sum scaled by `2/(qN)`), over which it makes `p` whole cycles and is
//! orthogonal to the mean and to every order `m/q`; windows that do not fit in the record are
//! dropped. Integer orders keep the one-revolution window.
//!
//! Orders tracked **together** ([`track_orders`]) share one window of `Q` revolutions, the least
//! common multiple of their `q`s ([`common_window_revs`]): over it every order `m/Q` makes a
//! whole number of cycles, so each tracked order is orthogonal to the mean and to every other
//! order `m/Q`. That is what a period-`q` motion needs: over one revolution `e^{−iφ}` is not
//! orthogonal to `cos(φ/2 + ψ)` (a half order of amplitude `h` reads as `h/π·|8/3 cos ψ −
//! 4i/3 sin ψ|`, 0.42–0.85 h at 1X by its phase ψ), so the 1X of a period-2 motion tracked
//! alone carries its 1/2X; tracked beside
//! 1/2X (`Q = 2`) it does not. The price is resolution: each point averages `Q` revolutions
//! (a moving rectangular window, still one point per revolution), so a resonance whose
//! half-power band spans `B` revolutions is smoothed over `Q/B` of its band (docs/theory.md,
//! "Order tracking of a period-q motion").
//! The phase convention is that of the `unbalance` command: response `|U| cos(Ωt + phase)`,
//! unbalance loading as `cos(Ωt + β)`, a lag is a negative phase. The speed of a revolution is
//! Ω at its middle angle.

use crate::error::{Error, Result};
use crate::solve::speed::SpeedProfile;
use faer::c64;

/// One tracked order over a run: per revolution, speed, amplitude (0-peak) and phase.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tracked {
    pub speed_rpm: Vec<f64>,
    /// Time (s) at each revolution's middle angle, where its speed is read.
    pub time_s: Vec<f64>,
    pub amplitude: Vec<f64>,
    pub phase_deg: Vec<f64>,
    /// The complex coefficients `X_k`.
    pub coeff: Vec<c64>,
    /// The signal's power over the revolution about its mean, `P_k = (1/N) Σ_j (x_j − x̄)²`
    /// (m²), the whole of which Parseval splits over the orders `1 … N/2`: a steady
    /// response purely at order `o` has `|X_o|²/2 = P_k` ([`Tracked::sync_fraction`]).
    pub power: Vec<f64>,
}

impl Tracked {
    /// The fraction `|X_k|²/(2 P_k)` ∈ [0, 1] of each revolution's power (about its mean) in
    /// the tracked order: 1 for a steady response at that order, small where the revolution
    /// holds mostly other orders, non-synchronous vibration or a transient (which the
    /// one-revolution DFT spreads over every bin). 1 where the revolution has no power.
    pub fn sync_fraction(&self) -> Vec<f64> {
        self.coeff
            .iter()
            .zip(&self.power)
            .map(|(x, &p)| {
                if p > 0.0 {
                    (0.5 * x.norm_sqr() / p).min(1.0)
                } else {
                    1.0
                }
            })
            .collect()
    }
}

impl Tracked {
    /// The phase (deg) unwrapped along the run: each revolution's phase is moved by a
    /// multiple of 360° to lie within 180° of its predecessor's (time order, so a reversing
    /// run stays continuous through its turns), then the whole curve by one multiple of 360°
    /// so that at the lowest speed whose amplitude is above the noise (10⁻³ of the largest)
    /// the phase lies in (−180°, 180°]: an unbalance response starts in phase at low speed and
    /// its lag then grows through −90° at a critical and past −180° beyond it, instead of
    /// jumping by 360° where `arg X_k` wraps (Ewins, *Modal Testing*, 2nd ed., 2000, §4.3).
    pub fn phase_unwrapped_deg(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::with_capacity(self.phase_deg.len());
        for &v in &self.phase_deg {
            let w = match out.last() {
                Some(&prev) => v - 360.0 * ((v - prev) / 360.0).round(),
                None => v,
            };
            out.push(w);
        }
        let top = self.amplitude.iter().cloned().fold(0.0f64, f64::max);
        let anchor = (0..out.len())
            .filter(|&k| self.amplitude[k] > 1e-3 * top)
            .min_by(|&a, &b| self.speed_rpm[a].total_cmp(&self.speed_rpm[b]));
        if let Some(k) = anchor {
            let shift = 360.0 * ((out[k] - 180.0) / 360.0).ceil();
            if shift != 0.0 {
                out.iter_mut().for_each(|v| *v -= shift);
            }
        }
        out
    }
}

/// Cubic Hermite value at `t` from uniformly sampled `(x, ẋ)` (start `t0`, step `dt`).
pub(crate) fn hermite_at(t0: f64, dt: f64, x: &[f64], xd: &[f64], t: f64) -> Option<f64> {
    let s = (t - t0) / dt;
    if s < 0.0 || s > (x.len() - 1) as f64 {
        return None;
    }
    let i = (s.floor() as usize).min(x.len() - 2);
    let th = s - i as f64;
    let (h00, h10, h01, h11) = (
        (1.0 + 2.0 * th) * (1.0 - th).powi(2),
        th * (1.0 - th).powi(2),
        th * th * (3.0 - 2.0 * th),
        th * th * (th - 1.0),
    );
    Some(h00 * x[i] + h10 * dt * xd[i] + h01 * x[i + 1] + h11 * dt * xd[i + 1])
}

/// Revolutions over which order `o` makes a whole number of cycles: the least `q ≤ 12` with
/// `q o` an integer (to 1e-9), else 1 (an order that is not a ratio of small integers is taken
/// over one revolution, as before).
pub fn window_revs(o: f64) -> usize {
    (1..=12)
        .find(|&q| {
            let x = q as f64 * o;
            (x - x.round()).abs() < 1e-9 * x.abs().max(1.0)
        })
        .unwrap_or(1)
}

/// The longest common window [`track_orders`] accepts (revolutions).
pub const MAX_WINDOW_REVS: usize = 12;

/// The window (revolutions) over which `orders` all close: the least common multiple of their
/// [`window_revs`] (1 for integer orders alone; 2 with 1/2X; 6 with 1/2X and 1/3X). An error
/// when it exceeds [`MAX_WINDOW_REVS`] (e.g. 1/5X beside 1/7X: 35 revolutions would smooth a
/// run-up's resonances away).
pub fn common_window_revs(orders: &[f64]) -> Result<usize> {
    fn gcd(a: usize, b: usize) -> usize {
        if b == 0 {
            a
        } else {
            gcd(b, a % b)
        }
    }
    let q = orders.iter().fold(1usize, |l, &o| {
        let w = window_revs(o);
        l / gcd(l, w) * w
    });
    if q > MAX_WINDOW_REVS {
        return Err(Error::input(format!(
            "order tracking: the orders {orders:?} close together only over {q} revolutions \
             (more than {MAX_WINDOW_REVS}); track them in separate runs"
        )));
    }
    Ok(q)
}

/// Track order `order` of `x` (with derivative `xd`), sampled at `t0 + k·dt`, over every whole
/// revolution `φ ∈ [2πk, 2π(k+1))` inside the record, with `n_per_rev` angle samples per
/// revolution; a fractional order over its [`window_revs`] revolutions centred there (module
/// documentation). Alone, an integer order is taken over one revolution, where a sub-harmonic
/// of the motion leaks into it; [`track_orders`] tracks several over a window common to all.
pub fn track_order(
    profile: &SpeedProfile,
    t0: f64,
    dt: f64,
    x: &[f64],
    xd: &[f64],
    order: f64,
    n_per_rev: usize,
) -> Result<Tracked> {
    let q = window_revs(order);
    let mut v = track_window(profile, (t0, dt, x, xd), &[order], n_per_rev, q)?;
    Ok(v.remove(0))
}

/// Track every order of `orders` over one window of [`common_window_revs`]`(orders)`
/// revolutions centred on each revolution (module documentation): the same revolutions, and
/// every order orthogonal to the others and to the mean, so that in a period-2 motion tracked
/// with 1/2X the 1X carries none of it. One series per order, in the order given.
pub fn track_orders(
    profile: &SpeedProfile,
    t0: f64,
    dt: f64,
    x: &[f64],
    xd: &[f64],
    orders: &[f64],
    n_per_rev: usize,
) -> Result<Vec<Tracked>> {
    let q = common_window_revs(orders)?;
    track_window(profile, (t0, dt, x, xd), orders, n_per_rev, q)
}

/// [`track_orders`] over a given window of `q` revolutions, a multiple of every order's
/// [`window_revs`] and at most [`MAX_WINDOW_REVS`]: a run-up whose motion is period-`P` tracks
/// over lcm(its orders' windows, `P`) (`analysis::runup_period`).
#[allow(clippy::too_many_arguments)]
pub fn track_orders_over(
    profile: &SpeedProfile,
    t0: f64,
    dt: f64,
    x: &[f64],
    xd: &[f64],
    orders: &[f64],
    n_per_rev: usize,
    q: usize,
) -> Result<Vec<Tracked>> {
    if q == 0 || q > MAX_WINDOW_REVS {
        return Err(Error::input(format!(
            "order tracking: a window of {q} revolutions (1 to {MAX_WINDOW_REVS})"
        )));
    }
    track_window(profile, (t0, dt, x, xd), orders, n_per_rev, q)
}

/// The record `(t0, dt, x, ẋ)` of [`track_window`].
type Record<'a> = (f64, f64, &'a [f64], &'a [f64]);

/// Every order of `orders` over windows of `q` revolutions (a multiple of each one's
/// [`window_revs`]), centred on each revolution's middle angle.
fn track_window(
    profile: &SpeedProfile,
    (t0, dt, x, xd): Record,
    orders: &[f64],
    n_per_rev: usize,
    q: usize,
) -> Result<Vec<Tracked>> {
    if x.len() < 2 || x.len() != xd.len() || n_per_rev < 4 || dt <= 0.0 {
        return Err(Error::input(
            "order tracking: needs ≥ 2 samples with derivatives, dt > 0 and ≥ 4 angles per rev",
        ));
    }
    if orders.is_empty() || orders.iter().any(|&o| q % window_revs(o) != 0) {
        return Err(Error::input(format!(
            "order tracking: a window of {q} revolutions does not close for the orders {orders:?}"
        )));
    }
    let t_end = t0 + (x.len() - 1) as f64 * dt;
    let two_pi = 2.0 * std::f64::consts::PI;
    let phi0 = profile.at(t0).2;
    let phi1 = profile.at(t_end).2;
    let k0 = (phi0 / two_pi).ceil() as i64;
    let k1 = (phi1 / two_pi).floor() as i64;
    let mut out = vec![Tracked::default(); orders.len()];
    let n_win = q * n_per_rev;
    // Window of revolution k: [k + 1/2 − q/2, k + 1/2 + q/2) revolutions.
    let lead = 0.5 * (q as f64 - 1.0);
    let mut vals = Vec::with_capacity(n_win);
    let mut phis = Vec::with_capacity(n_win);
    for k in k0..k1 {
        vals.clear();
        phis.clear();
        let mut ok = true;
        for j in 0..n_win {
            let phi = two_pi * (k as f64 - lead + j as f64 / n_per_rev as f64);
            if phi < phi0 || phi > phi1 {
                ok = false;
                break;
            }
            let Some(t) = profile.time_at_angle(phi) else {
                ok = false;
                break;
            };
            let Some(v) = hermite_at(t0, dt, x, xd, t) else {
                ok = false;
                break;
            };
            vals.push(v);
            phis.push(phi);
        }
        if !ok {
            continue;
        }
        let tm = profile
            .time_at_angle(two_pi * (k as f64 + 0.5))
            .unwrap_or(t0);
        let rpm = profile.omega(tm) * 30.0 / std::f64::consts::PI;
        // Two passes: the static offset can be 10⁴ times the vibration.
        let nn = n_win as f64;
        let mean = vals.iter().sum::<f64>() / nn;
        let power = vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / nn;
        for (tr, &order) in out.iter_mut().zip(orders) {
            let acc = vals
                .iter()
                .zip(&phis)
                .fold(c64::new(0.0, 0.0), |acc, (&v, &phi)| {
                    let a = -order * phi;
                    acc + c64::new(a.cos(), a.sin()) * v
                });
            let xk = acc * (2.0 / nn);
            tr.speed_rpm.push(rpm);
            tr.time_s.push(tm);
            tr.amplitude.push(xk.norm());
            tr.phase_deg.push(xk.arg().to_degrees());
            tr.coeff.push(xk);
            tr.power.push(power);
        }
    }
    if out[0].amplitude.is_empty() {
        return Err(Error::input(
            "order tracking: the record holds no whole revolution",
        ));
    }
    Ok(out)
}

/// A maximum of a tracked amplitude curve, with its API 617 amplification factor
/// `AF = N_c/(N_2 − N_1)` from the half-power speeds where the amplitude is `peak/√2`, and the
/// evidence [`judge_peaks`] weighs to call it a resonance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BodePeak {
    pub speed_rpm: f64,
    /// m, 0-peak
    pub amplitude: f64,
    /// `None` when the curve does not fall to peak/√2 on both sides inside the run, and for an
    /// unreliable peak (its "AF" would be an artefact of the tracking).
    pub af: Option<f64>,
    pub half_power_rpm: Option<[f64; 2]>,
    /// Tracked revolutions whose speed lies inside the half-power band.
    pub band_revs: usize,
    /// How much the phase lag grows across the half-power band, from its lower to its upper
    /// speed (deg; a single-DOF resonance gives 90°, a ripple about 0 or either sign).
    pub phase_lag_deg: Option<f64>,
    /// The power-weighted [`Tracked::sync_fraction`] of the revolutions in the band (y and z).
    pub sync_fraction: Option<f64>,
    /// The half-power band in units of the sweep scale `√(o|α|)` of the forcing frequency
    /// `oΩ` (o the order, α = Ω̇ at the peak): `o(N₂ − N₁)(π/30)/√(o|α|)`. A linear mode
    /// passed at that rate shows at least 2.19 of them (the Fresnel passage width,
    /// docs/theory.md); beats after a passage and jags fewer. `None` at constant speed.
    pub passage_band: Option<f64>,
    /// Read as a resonance: every test of [`PeakRule`] passed.
    pub reliable: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    /// Index of the peak revolution in the tracked series.
    #[serde(skip)]
    pub index: usize,
}

/// When a maximum of a tracked Bode curve is a resonance (docs/theory.md, "Resonance peaks of
/// a run-up"): its half-power band spans enough tracking windows (revolutions) to be a curve
/// and not one window's noise, the phase lags across the band as through a mode, and the
/// tracked order carries enough of the signal's power there to speak for the response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakRule {
    /// Fewest revolutions inside the half-power band.
    pub min_band_revs: usize,
    /// Least growth of the phase lag across the band (deg).
    pub min_phase_lag_deg: f64,
    /// Least power-weighted synchronous fraction over the band; `None` skips the test (a
    /// higher order such as a crack's 2X is a small part of the signal by nature).
    pub min_sync_fraction: Option<f64>,
    /// Least [`BodePeak::passage_band`].
    pub min_passage_band: f64,
}

impl Default for PeakRule {
    /// 5 revolutions, 30°, 50 %, 1.5 sweep scales (the measured values they separate are in
    /// docs/validation.md).
    fn default() -> Self {
        PeakRule {
            min_band_revs: 5,
            min_phase_lag_deg: 30.0,
            min_sync_fraction: Some(0.5),
            min_passage_band: 1.5,
        }
    }
}

/// Weigh each candidate of [`bode_peaks`] by `rule`: `phase_deg` is the phase (deg) of the
/// tracked direction the peak is read in, `coeff_power` per revolution the tracked order's
/// power `|X|²/2` and the signal's power `P` (summed over the directions), `None` to skip the
/// synchronous test; `sweep_rpm` per revolution the sweep scale `√(o|α|)/o` in r/min (`None`
/// or 0 skips the passage test). An unreliable peak keeps its speed, amplitude and half-power
/// band but loses its AF, and says why.
pub fn judge_peaks(
    peaks: &mut [BodePeak],
    speed: &[f64],
    phase_of: impl Fn(&BodePeak) -> Vec<f64>,
    coeff_power: Option<(&[f64], &[f64])>,
    sweep_rpm: Option<&[f64]>,
    rule: &PeakRule,
) {
    for p in peaks.iter_mut() {
        let Some([n1, n2]) = p.half_power_rpm else {
            continue;
        };
        let band: Vec<usize> = (0..speed.len())
            .filter(|&k| speed[k] >= n1 && speed[k] <= n2)
            .collect();
        p.band_revs = band.len();
        let phase = phase_of(p);
        p.phase_lag_deg = phase_lag(speed, &phase, &band);
        if let Some((x2, pw)) = coeff_power {
            let (a, b) = band
                .iter()
                .fold((0.0, 0.0), |(a, b), &k| (a + x2[k], b + pw[k]));
            p.sync_fraction = Some(if b > 0.0 { (a / b).min(1.0) } else { 1.0 });
        }
        p.passage_band = sweep_rpm
            .map(|w| w[p.index])
            .filter(|&w| w > 0.0)
            .map(|w| (n2 - n1) / w);
        let mut why = Vec::new();
        if p.band_revs < rule.min_band_revs {
            why.push(format!(
                "its half-power band {n1:.1}–{n2:.1} r/min spans {} tracked revolutions \
                 (fewer than {}): one window's scatter, not a curve",
                p.band_revs, rule.min_band_revs
            ));
        }
        match p.phase_lag_deg {
            Some(lag) if lag >= rule.min_phase_lag_deg => {}
            Some(lag) => why.push(format!(
                "the phase lag grows by {lag:.0}° across its half-power band (less than {:.0}°): \
                 no mode is passed",
                rule.min_phase_lag_deg
            )),
            None => why.push("its half-power band holds no phase to compare".into()),
        }
        if let Some(b) = p.passage_band.filter(|&b| b < rule.min_passage_band) {
            why.push(format!(
                "its half-power band is {b:.2} sweep scales √(oα) wide (less than {:.1}; a mode \
                 passed at this rate shows at least 2.2): a beat or a jag, not a passage",
                rule.min_passage_band
            ));
        }
        if let (Some(min), Some(f)) = (rule.min_sync_fraction, p.sync_fraction) {
            if f < min {
                why.push(format!(
                    "the tracked order carries {:.0} % of the signal's power in its band \
                     (less than {:.0} %): the response there is not synchronous",
                    100.0 * f,
                    100.0 * min
                ));
            }
        }
        p.reliable = why.is_empty();
        if !p.reliable {
            p.af = None;
            p.reason = Some(why.join("; "));
        }
    }
}

/// Growth of the phase lag (deg) from the lowest to the highest speed of `band` (indices in
/// time order), unwrapped along the band: `−(φ(N_hi) − φ(N_lo))`, the sign that a mode passed
/// on a run-up or a coast-down gives alike. `None` for fewer than two revolutions.
fn phase_lag(speed: &[f64], phase_deg: &[f64], band: &[usize]) -> Option<f64> {
    if band.len() < 2 {
        return None;
    }
    let mut un = Vec::with_capacity(band.len());
    let mut prev = phase_deg[band[0]];
    un.push(prev);
    for &k in &band[1..] {
        let mut v = phase_deg[k];
        while v - prev > 180.0 {
            v -= 360.0;
        }
        while v - prev < -180.0 {
            v += 360.0;
        }
        un.push(v);
        prev = v;
    }
    let (mut lo, mut hi) = (0, 0);
    for (j, &k) in band.iter().enumerate() {
        if speed[k] < speed[band[lo]] {
            lo = j;
        }
        if speed[k] > speed[band[hi]] {
            hi = j;
        }
    }
    Some(-(un[hi] - un[lo]))
}

/// Peaks of `amp(speed)`: points that are the largest within ±`window` samples and that the
/// curve falls below `peak/√2` on both sides of (a resonance, not a ripple); the peak speed is
/// refined by a parabola through the three samples around it, the half-power speeds by linear
/// interpolation. Works for falling speeds (coast-down) as well. The candidates come out
/// `reliable` with the evidence unset; [`judge_peaks`] weighs them.
pub fn bode_peaks(speed: &[f64], amp: &[f64], window: usize) -> Vec<BodePeak> {
    let n = amp.len();
    let mut out = Vec::new();
    let w = window.max(1);
    for i in 1..n.saturating_sub(1) {
        let lo = i.saturating_sub(w);
        let hi = (i + w + 1).min(n);
        if amp[lo..hi].iter().any(|&a| a > amp[i]) || amp[i] == amp[i - 1] {
            continue;
        }
        let level = amp[i] / std::f64::consts::SQRT_2;
        let cross = |dir: i64| -> Option<f64> {
            let mut j = i as i64;
            loop {
                let next = j + dir;
                if next < 0 || next >= n as i64 {
                    return None;
                }
                let (a, b) = (amp[j as usize], amp[next as usize]);
                if amp[next as usize] > amp[i] {
                    return None;
                }
                if b <= level {
                    let f = (a - level) / (a - b);
                    let (sa, sb) = (speed[j as usize], speed[next as usize]);
                    return Some(sa + f * (sb - sa));
                }
                j = next;
            }
        };
        let (Some(l), Some(r)) = (cross(-1), cross(1)) else {
            continue;
        };
        let (y0, y1, y2) = (amp[i - 1], amp[i], amp[i + 1]);
        let den = y0 - 2.0 * y1 + y2;
        let off = if den != 0.0 {
            (0.5 * (y0 - y2) / den).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let ds = 0.5 * (speed[i + 1] - speed[i - 1]);
        let nc = speed[i] + off * ds;
        let (n1, n2) = (l.min(r), l.max(r));
        out.push(BodePeak {
            speed_rpm: nc,
            amplitude: y1 - 0.25 * (y0 - y2) * off,
            af: (n2 > n1).then(|| nc / (n2 - n1)),
            half_power_rpm: Some([n1, n2]),
            band_revs: 0,
            phase_lag_deg: None,
            sync_fraction: None,
            passage_band: None,
            reliable: true,
            reason: None,
            index: i,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A signal A cos(φ + ψ) + B cos(3φ) + offset on a ramp: order 1 is tracked exactly.
    #[test]
    fn tracks_a_known_first_order() {
        let p = SpeedProfile::ramp(0.0, 50.0, 4.0, 150.0).unwrap();
        let dt = 1e-4;
        let n = 40_001;
        let (a, psi, b) = (2e-5, -0.7, 5e-6);
        let sig = |t: f64| {
            let (w, al, phi) = p.at(t);
            let _ = al;
            let x = a * (phi + psi).cos() + b * (3.0 * phi).cos() + 1e-4;
            let xd = -a * w * (phi + psi).sin() - 3.0 * b * w * (3.0 * phi).sin();
            (x, xd)
        };
        let (x, xd): (Vec<f64>, Vec<f64>) = (0..n).map(|k| sig(k as f64 * dt)).unzip();
        let tr = track_order(&p, 0.0, dt, &x, &xd, 1.0, 32).unwrap();
        for (amp, ph) in tr.amplitude.iter().zip(&tr.phase_deg) {
            // Cubic Hermite at ≤ 0.15 rad per sample: error ~ (ωdt)⁴/384 ≈ 1e-6 relative.
            assert!((amp / a - 1.0).abs() < 1e-5, "{amp}");
            assert!((ph - psi.to_degrees()).abs() < 1e-3, "{ph}");
        }
    }

    #[test]
    fn peak_and_half_power_of_a_resonance_curve() {
        // |H| of a 1-DOF oscillator with ζ = 0.05 over r = ω/ωn: AF ≈ 1/(2ζ) = 10.
        let speed: Vec<f64> = (0..2001).map(|i| 500.0 + i as f64).collect();
        let amp: Vec<f64> = speed
            .iter()
            .map(|&s| {
                let r = s / 1500.0;
                r * r / ((1.0 - r * r).powi(2) + (0.1 * r).powi(2)).sqrt()
            })
            .collect();
        let pk = bode_peaks(&speed, &amp, 20);
        assert_eq!(pk.len(), 1);
        let af = pk[0].af.unwrap();
        assert!((pk[0].speed_rpm / 1500.0 - 1.0).abs() < 0.01, "{:?}", pk[0]);
        assert!((af - 10.0).abs() < 0.5, "{af}");
    }

    /// A 1-DOF resonance (ζ = 0.05 at 1500 r/min) sampled once per revolution of a run-up at
    /// 2 r/min per revolution, with a jag: at 1800 r/min one revolution jumps to 0.9 of the
    /// peak with a scattered phase (as a window catching a regime switch does). The finder
    /// returns both maxima; the rule keeps the resonance (band ~75 revolutions, lag ~90°) and
    /// flags the jag (band of 1 revolution, no phase to compare).
    #[test]
    fn a_jag_is_flagged_and_the_resonance_kept() {
        let speed: Vec<f64> = (0..751).map(|i| 1000.0 + 2.0 * i as f64).collect();
        let h = |s: f64| {
            let r = s / 1500.0;
            c64::new(1.0 - r * r, 0.1 * r).inv() * (r * r)
        };
        let mut x: Vec<c64> = speed.iter().map(|&s| h(s)).collect();
        let jag = 400; // 1800 r/min
        let peak = h(1500.0 / (1.0f64 - 2.0 * 0.05 * 0.05).sqrt()).norm();
        x[jag] = c64::from_polar(0.9 * peak, 2.0);
        let amp: Vec<f64> = x.iter().map(|v| v.norm()).collect();
        let phase: Vec<f64> = x.iter().map(|v| v.arg().to_degrees()).collect();
        let mut pk = bode_peaks(&speed, &amp, 7);
        assert_eq!(pk.len(), 2, "{pk:?}");
        let x2: Vec<f64> = amp.iter().map(|a| 0.5 * a * a).collect();
        judge_peaks(
            &mut pk,
            &speed,
            |_| phase.clone(),
            Some((&x2, &x2)),
            None,
            &PeakRule::default(),
        );
        let (good, bad) = (&pk[0], &pk[1]);
        assert!(good.reliable, "{good:?}");
        assert!((good.speed_rpm / 1500.0 - 1.0).abs() < 0.01, "{good:?}");
        // 1/(2ζ) = 10 (the half-power AF of ζ = 0.05 is 9.9 to first order).
        assert!((good.af.unwrap() - 10.0).abs() < 0.5, "{good:?}");
        assert!(good.band_revs > 60, "{good:?}");
        // The lag across the half-power band of one mode: 90° to O(ζ).
        assert!((good.phase_lag_deg.unwrap() - 90.0).abs() < 5.0, "{good:?}");
        assert!(!bad.reliable && bad.af.is_none(), "{bad:?}");
        assert_eq!(bad.band_revs, 1, "{bad:?}");
        assert!(bad
            .reason
            .as_deref()
            .unwrap()
            .contains("1 tracked revolutions"));
    }

    /// A smooth resonance where the tracked order carries only 30 % of the signal's power (the
    /// rest non-synchronous) is flagged, with the fraction in the reason; at 60 % it stands.
    #[test]
    fn a_peak_of_a_non_synchronous_response_is_flagged() {
        let speed: Vec<f64> = (0..751).map(|i| 1000.0 + 2.0 * i as f64).collect();
        let x: Vec<c64> = speed
            .iter()
            .map(|&s| {
                let r = s / 1500.0;
                c64::new(1.0 - r * r, 0.1 * r).inv() * (r * r)
            })
            .collect();
        let amp: Vec<f64> = x.iter().map(|v| v.norm()).collect();
        let phase: Vec<f64> = x.iter().map(|v| v.arg().to_degrees()).collect();
        let x2: Vec<f64> = amp.iter().map(|a| 0.5 * a * a).collect();
        for (frac, reliable) in [(0.3, false), (0.6, true)] {
            let pw: Vec<f64> = x2.iter().map(|p| p / frac).collect();
            let mut pk = bode_peaks(&speed, &amp, 7);
            judge_peaks(
                &mut pk,
                &speed,
                |_| phase.clone(),
                Some((&x2, &pw)),
                None,
                &PeakRule::default(),
            );
            assert_eq!(pk.len(), 1);
            assert_eq!(pk[0].reliable, reliable, "{:?}", pk[0]);
            assert!((pk[0].sync_fraction.unwrap() - frac).abs() < 1e-12);
            if !reliable {
                assert!(
                    pk[0].reason.as_deref().unwrap().contains("30 %"),
                    "{:?}",
                    pk[0]
                );
            }
        }
    }

    /// A signal of 1X and 2X of equal amplitude plus an offset: the 1X fraction of the
    /// revolution's power about its mean is 1/2 (Parseval), whatever the offset.
    #[test]
    fn sync_fraction_is_the_share_of_the_order_in_the_power() {
        let p = SpeedProfile::constant(100.0);
        let dt = 1e-4;
        let n = 20_001;
        let (x, xd): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|k| {
                let phi = 100.0 * k as f64 * dt;
                (
                    1e-3 + 1e-6 * (phi.cos() + (2.0 * phi + 0.3).cos()),
                    -1e-4 * (phi.sin() + 2.0 * (2.0 * phi + 0.3).sin()),
                )
            })
            .collect();
        let tr = track_order(&p, 0.0, dt, &x, &xd, 1.0, 32).unwrap();
        for f in tr.sync_fraction() {
            // Measured within 2e-6 of 1/2 (the cubic Hermite resampling of the 2X part).
            assert!((f - 0.5).abs() < 1e-5, "{f}");
        }
    }
}
