//! Stability threshold: the lowest spin speed at which a damped mode's real part crosses zero
//! (the onset of oil whirl on fluid-film bearings, whose cross-coupled stiffness grows with
//! speed), with the frequency of that mode and its whirl frequency ratio ω_d/Ω.

use super::modal::{Extent, ModalBasis};
use crate::error::Result;
use crate::model::{LinearSupport, Model};
use serde::Serialize;

const RPM: f64 = std::f64::consts::PI / 30.0;

/// The onset of instability.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Threshold {
    /// Speed at which the least stable mode's growth rate is zero (r/min).
    pub speed_rpm: f64,
    /// That mode's damped frequency there (Hz).
    pub frequency_hz: f64,
    /// `ω_d / Ω` at the threshold.
    pub whirl_ratio: f64,
}

/// Largest `Re λ` over the oscillating modes at `omega` and that mode's `Im λ`.
fn growth(basis: &ModalBasis, omega: f64) -> Result<(f64, f64)> {
    let m = basis.modal(omega, Extent::All)?;
    Ok(m.modes
        .iter()
        .map(|md| (md.eigenvalue.re, md.eigenvalue.im.abs()))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        ))
}

/// The lowest speed in `[lo_rpm, hi_rpm]` where a mode becomes unstable (`Re λ` crosses zero
/// upwards), bracketed on a geometric grid of 48 speeds and bisected to 1e-9 relative; `None`
/// when the model is stable over the range (or unstable from its start).
pub fn stability_threshold(
    model: &Model,
    lo_rpm: f64,
    hi_rpm: f64,
    sup: LinearSupport,
) -> Result<Option<Threshold>> {
    let basis = ModalBasis::new(model, sup)?;
    let (lo, hi) = (lo_rpm.max(1.0) * RPM, hi_rpm * RPM);
    let n = 48;
    let ratio = (hi / lo).powf(1.0 / n as f64);
    let mut a = lo;
    let (ga, _) = growth(&basis, a)?;
    if ga >= 0.0 {
        return Ok(None);
    }
    for _ in 0..n {
        let b = a * ratio;
        let (gb, _) = growth(&basis, b)?;
        if gb >= 0.0 {
            let (mut x0, mut x1) = (a, b);
            while x1 - x0 > 1e-9 * x1 {
                let m = 0.5 * (x0 + x1);
                if growth(&basis, m)?.0 >= 0.0 {
                    x1 = m;
                } else {
                    x0 = m;
                }
            }
            let w = 0.5 * (x0 + x1);
            let (_, wd) = growth(&basis, w)?;
            return Ok(Some(Threshold {
                speed_rpm: w / RPM,
                frequency_hz: wd / (2.0 * std::f64::consts::PI),
                whirl_ratio: wd / w,
            }));
        }
        a = b;
    }
    Ok(None)
}
