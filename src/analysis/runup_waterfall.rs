//! The waterfall of a run-up or coast-down: amplitude spectra, in orders of the running speed,
//! of consecutive windows of whole revolutions along the speed ramp.
//!
//! The record (uniform in time) is resampled at equal shaft angles from the known rotor angle
//! `φ(t)` of the speed profile (computed order tracking, [`crate::analysis::resample`]): the
//! keyphasor instants are `t_k = φ⁻¹(2πk)`. Each window of `W` revolutions gets a Hann-windowed
//! order spectrum (resolution `1/W` orders; the window limits the leakage of the speed change
//! inside it) and the mean speed of its revolutions. An order line (1X, 2X, 1X/2) stays at one
//! order while its frequency rises; a resonance shows as the growth of the line crossing it.

use crate::analysis::resample::on_grid;
use crate::analysis::{amplitude_spectrum, Window};
use crate::error::{Error, Result};
use crate::solve::speed::SpeedProfile;
use std::f64::consts::PI;

/// One spectrum of the waterfall.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallSlice {
    /// Mean speed of the window's revolutions (r/min).
    pub speed_rpm: f64,
    /// Order axis (bins `0..=N/2` at `1/W` orders).
    pub order: Vec<f64>,
    /// One-sided amplitudes (same unit as the signal), Hann-corrected.
    pub amplitude: Vec<f64>,
}

/// The waterfall of signal `x` sampled at `t` during `profile`: windows of `window_revs`
/// revolutions resampled at `samples_per_rev`, at most `max_slices` of them (evenly chosen).
pub fn runup_waterfall(
    t: &[f64],
    x: &[f64],
    profile: &SpeedProfile,
    window_revs: usize,
    samples_per_rev: usize,
    max_slices: usize,
) -> Result<Vec<WaterfallSlice>> {
    if t.len() < 4 || t.len() != x.len() || window_revs == 0 || max_slices == 0 {
        return Err(Error::input(
            "waterfall: a record of at least 4 samples, a window of at least 1 revolution",
        ));
    }
    let turns = |tt: f64| profile.at(tt).2 / (2.0 * PI);
    let (k0, k1) = (
        turns(t[0]).ceil() as i64,
        turns(t[t.len() - 1]).floor() as i64,
    );
    if k1 - k0 < window_revs as i64 {
        return Err(Error::input(format!(
            "waterfall: the run-up holds {} whole revolutions, fewer than one window of {window_revs}",
            (k1 - k0).max(0)
        )));
    }
    // The grid at the exact angle of the profile (not interpolated between keyphasor marks:
    // the speed changes within a revolution).
    let time_at = |rev: f64| profile.time_at_angle(2.0 * PI * rev).unwrap_or(f64::NAN);
    let rec = on_grid(t, &[x], samples_per_rev, (k0, k1), &time_at)?;
    let n = samples_per_rev * window_revs;
    let windows = rec.n_revs / window_revs;
    let stride = windows.div_ceil(max_slices).max(1);
    (0..windows)
        .step_by(stride)
        .map(|w| {
            let s = amplitude_spectrum(
                &rec.signals[0][w * n..(w + 1) * n],
                samples_per_rev,
                Window::Hann,
            )?;
            let revs = &rec.rev_speed_rpm[w * window_revs..(w + 1) * window_revs];
            Ok(WaterfallSlice {
                speed_rpm: revs.iter().sum::<f64>() / revs.len() as f64,
                order: s.orders(),
                amplitude: s.amplitude,
            })
        })
        .collect()
}

/// One spectrum of the waterfall in Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallSliceHz {
    /// Mean speed over the window, `Δφ/Δt` (r/min).
    pub speed_rpm: f64,
    /// Frequency axis (bins `0..=N/2` at `1/T_w` Hz).
    pub freq_hz: Vec<f64>,
    /// One-sided amplitudes (same unit as the signal), Hann-corrected.
    pub amplitude: Vec<f64>,
}

/// The waterfall in Hz of signal `x` sampled uniformly at `t` during `profile`: Hann-windowed
/// spectra of consecutive windows of `window_s` seconds (rounded to an even number of samples;
/// resolution `1/T_w` Hz), at most `max_slices` of them (evenly chosen). Unlike the order
/// waterfall, a free vibration at a natural frequency stays on one frequency while the order
/// lines fan out from the origin (`f = n·Ω/2π`).
pub fn runup_waterfall_hz(
    t: &[f64],
    x: &[f64],
    profile: &SpeedProfile,
    window_s: f64,
    max_slices: usize,
) -> Result<Vec<WaterfallSliceHz>> {
    if t.len() < 4 || t.len() != x.len() || max_slices == 0 || window_s.is_nan() || window_s <= 0.0
    {
        return Err(Error::input(
            "waterfall (Hz): a record of at least 4 samples and a positive window",
        ));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let n = (((window_s / dt).round() as usize) / 2 * 2).max(4);
    let windows = t.len() / n;
    if windows == 0 {
        return Err(Error::input(format!(
            "waterfall (Hz): the run lasts {:.3} s, shorter than one window of {window_s} s",
            t[t.len() - 1] - t[0]
        )));
    }
    let stride = windows.div_ceil(max_slices).max(1);
    let t_w = n as f64 * dt;
    (0..windows)
        .step_by(stride)
        .map(|w| {
            // One "revolution" = the window: bin k is k cycles per window, k/T_w Hz.
            let s = amplitude_spectrum(&x[w * n..(w + 1) * n], n, Window::Hann)?;
            let (ta, tb) = (t[w * n], t[w * n] + t_w);
            let speed = (profile.at(tb).2 - profile.at(ta).2) / t_w * 30.0 / PI;
            Ok(WaterfallSliceHz {
                speed_rpm: speed,
                freq_hz: s.orders().iter().map(|k| k / t_w).collect(),
                amplitude: s.amplitude,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::speed::RPM;

    /// A signal of known orders on a ramp: 1X of amplitude 2 and 2X of amplitude 0.5 (in the
    /// shaft angle) give those lines in every slice, at their bins, and nothing at 3X; the
    /// slices' speeds rise with the ramp.
    #[test]
    fn known_orders_on_a_ramp_stay_on_their_bins() {
        let p = SpeedProfile::ramp(0.0, 600.0 * RPM, 4.0, 1800.0 * RPM).unwrap();
        let dt = 1e-4;
        let t: Vec<f64> = (0..40_000).map(|k| k as f64 * dt).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&tt| {
                let phi = p.at(tt).2;
                2.0 * phi.cos() + 0.5 * (2.0 * phi + 0.3).cos()
            })
            .collect();
        let w = runup_waterfall(&t, &x, &p, 8, 64, 20).unwrap();
        assert!(w.len() >= 5 && w.len() <= 20, "{} slices", w.len());
        let mut worst = [0.0f64; 3];
        for s in &w {
            let at = |o: f64| s.amplitude[(o * 8.0).round() as usize];
            worst[0] = worst[0].max((at(1.0) - 2.0).abs());
            worst[1] = worst[1].max((at(2.0) - 0.5).abs());
            worst[2] = worst[2].max(at(3.0));
            // Measured (cubic resampling at the profile's exact angles): 1X 2.9e-9, 2X 1.1e-8,
            // 3X 2.5e-10 (2026-12-15); 3x.
            assert!((at(1.0) - 2.0).abs() < 1e-8, "1X {}", at(1.0));
            assert!((at(2.0) - 0.5).abs() < 4e-8, "2X {}", at(2.0));
            assert!(at(3.0) < 1e-9, "3X {}", at(3.0));
        }
        eprintln!("worst 1X, 2X errors and 3X: {worst:?}");
        assert!(w.windows(2).all(|p| p[1].speed_rpm > p[0].speed_rpm));
        assert!(w[0].speed_rpm > 600.0 && w[w.len() - 1].speed_rpm < 1800.0);
    }

    /// In Hz: a fixed 38 Hz tone of amplitude 1 (on a bin of the 0.5 s windows) stays at 38 Hz
    /// with its amplitude in every slice while the 1X line (amplitude 2) moves with the speed,
    /// its peak bin within one bin (2 Hz) of `Ω/2π` of the slice's mean speed.
    #[test]
    fn fixed_tone_stays_and_1x_moves_in_hz() {
        let p = SpeedProfile::ramp(0.0, 600.0 * RPM, 4.0, 1800.0 * RPM).unwrap();
        let dt = 1e-4;
        let t: Vec<f64> = (0..40_000).map(|k| k as f64 * dt).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&tt| 2.0 * p.at(tt).2.cos() + (2.0 * PI * 38.0 * tt).cos())
            .collect();
        let w = runup_waterfall_hz(&t, &x, &p, 0.5, 20).unwrap();
        assert_eq!(w.len(), 8);
        let (mut worst_f, mut worst_a) = (0.0f64, 0.0f64);
        for s in &w {
            assert!((s.freq_hz[19] - 38.0).abs() < 1e-9);
            worst_a = worst_a.max((s.amplitude[19] - 1.0).abs());
            let f1 = s.speed_rpm / 60.0;
            let k1 = (1..s.freq_hz.len())
                .filter(|&k| (s.freq_hz[k] - f1).abs() < 8.0)
                .max_by(|&a, &b| s.amplitude[a].total_cmp(&s.amplitude[b]))
                .unwrap();
            worst_f = worst_f.max((s.freq_hz[k1] - f1).abs());
        }
        eprintln!("38 Hz tone amplitude error {worst_a:e}; 1X peak bin vs Ω/2π {worst_f} Hz");
        // Measured (2026-12-15): tone 1.6e-3 (leakage of the moving 1X line, ≥ 8 Hz away);
        // 1X peak bin 0.75 Hz from Ω/2π (the nearest bin, resolution 2 Hz).
        assert!(worst_a < 5e-3, "{worst_a}");
        assert!(worst_f <= 1.0, "{worst_f}");
        assert!(w.windows(2).all(|p| p[1].speed_rpm > p[0].speed_rpm));
        assert!((w[0].speed_rpm - 675.0).abs() < 1e-6, "{}", w[0].speed_rpm);
    }
}
