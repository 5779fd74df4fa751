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
    pub amplitude: Vec<f64>,
    pub phase_deg: Vec<f64>,
    /// The complex coefficients `X_k`.
    pub coeff: Vec<c64>,
}

/// Cubic Hermite value at `t` from uniformly sampled `(x, ẋ)` (start `t0`, step `dt`).
fn hermite_at(t0: f64, dt: f64, x: &[f64], xd: &[f64], t: f64) -> Option<f64> {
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

/// Track order `order` of `x` (with derivative `xd`), sampled at `t0 + k·dt`, over every whole
/// revolution `φ ∈ [2πk, 2π(k+1))` inside the record, with `n_per_rev` angle samples.
pub fn track_order(
    profile: &SpeedProfile,
    t0: f64,
    dt: f64,
    x: &[f64],
    xd: &[f64],
    order: f64,
    n_per_rev: usize,
) -> Result<Tracked> {
    if x.len() < 2 || x.len() != xd.len() || n_per_rev < 4 || dt <= 0.0 {
        return Err(Error::input(
            "order tracking: needs ≥ 2 samples with derivatives, dt > 0 and ≥ 4 angles per rev",
        ));
    }
    let t_end = t0 + (x.len() - 1) as f64 * dt;
    let two_pi = 2.0 * std::f64::consts::PI;
    let phi0 = profile.at(t0).2;
    let phi1 = profile.at(t_end).2;
    let k0 = (phi0 / two_pi).ceil() as i64;
    let k1 = (phi1 / two_pi).floor() as i64;
    let mut out = Tracked::default();
    for k in k0..k1 {
        let mut acc = c64::new(0.0, 0.0);
        let mut ok = true;
        for j in 0..n_per_rev {
            let phi = two_pi * (k as f64 + j as f64 / n_per_rev as f64);
            let Some(t) = profile.time_at_angle(phi) else {
                ok = false;
                break;
            };
            let Some(v) = hermite_at(t0, dt, x, xd, t) else {
                ok = false;
                break;
            };
            let a = -order * phi;
            acc += c64::new(a.cos(), a.sin()) * v;
        }
        if !ok {
            continue;
        }
        let xk = acc * (2.0 / n_per_rev as f64);
        let tm = profile
            .time_at_angle(two_pi * (k as f64 + 0.5))
            .unwrap_or(t0);
        out.speed_rpm
            .push(profile.omega(tm) * 30.0 / std::f64::consts::PI);
        out.amplitude.push(xk.norm());
        out.phase_deg.push(xk.arg().to_degrees());
        out.coeff.push(xk);
    }
    if out.amplitude.is_empty() {
        return Err(Error::input(
            "order tracking: the record holds no whole revolution",
        ));
    }
    Ok(out)
}

/// A resonance peak read off a tracked amplitude curve, with its API 617 amplification factor
/// `AF = N_c/(N_2 − N_1)` from the half-power speeds where the amplitude is `peak/√2`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BodePeak {
    pub speed_rpm: f64,
    /// m, 0-peak
    pub amplitude: f64,
    /// `None` when the curve does not fall to peak/√2 on both sides inside the run.
    pub af: Option<f64>,
    pub half_power_rpm: Option<[f64; 2]>,
}

/// Peaks of `amp(speed)`: points that are the largest within ±`window` samples and that the
/// curve falls below `peak/√2` on both sides of (a resonance, not a ripple); the peak speed is
/// refined by a parabola through the three samples around it, the half-power speeds by linear
/// interpolation. Works for falling speeds (coast-down) as well.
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
}
