//! Critical speeds: spin speeds at which a forward-whirl damped natural frequency equals the
//! running speed (the crossings of the Campbell diagram with the 1X line).
//!
//! **Definition.** A critical speed is a speed Ω_c where the damped natural frequency
//! `Im λ` of a forward-whirl mode crosses 1X, `Im λ(Ω_c) = Ω_c`, whatever the mode's damping
//! ratio (a heavily damped crossing is a critical speed that API 617 calls critically damped,
//! AF < 2.5; its ratio is reported with it, [`critical_speeds_detailed`]). The count of forward
//! modes below 1X is taken over every complex root, so that neither a mode's damping ratio
//! crossing a threshold, nor a real pair turning complex (born at `Im λ = 0`, below 1X), nor a
//! whirl label flipping below 1X is taken for a crossing: a step of the count is kept only when
//! a forward mode sits on 1X there (`|Im λ − Ω| ≤ 10⁻⁶ Ω`). On a soft, heavily damped film
//! (speed-dependent short-bearing coefficients) the former count on the resonant modes alone
//! (ξ < 0.5) reported the speeds where a forward mode's ξ fell through 0.5.

use super::modal::{forward_frequencies, forward_modes, Extent, ModalBasis};
use crate::error::Result;
use crate::model::{LinearSupport, Model};

const RPM: f64 = std::f64::consts::PI / 30.0;

/// Relative distance from 1X within which a forward mode is on the 1X line at a located step.
const ON_1X: f64 = 1e-6;

/// Number of forward modes (every complex root) whose damped frequency lies below the spin
/// `omega`.
fn count_below(basis: &ModalBasis, omega: f64) -> Result<usize> {
    Ok(forward_frequencies(basis, omega)?
        .iter()
        .filter(|&&w| w < omega)
        .count())
}

/// Critical speeds (r/min) in `[lo_rpm, hi_rpm]`, supports in their contact regime.
///
/// The count of forward modes below 1X is a step function of speed that rises by one at each
/// crossing; the scan brackets each step on a coarse grid and bisects it to 1e-7 relative.
/// This does not depend on tracking modes through veerings.
pub fn critical_speeds(model: &Model, lo_rpm: f64, hi_rpm: f64) -> Result<Vec<f64>> {
    critical_speeds_with(model, lo_rpm, hi_rpm, LinearSupport::Contact)
}

/// [`critical_speeds`] with the supports in a chosen linear regime.
pub fn critical_speeds_with(
    model: &Model,
    lo_rpm: f64,
    hi_rpm: f64,
    sup: LinearSupport,
) -> Result<Vec<f64>> {
    Ok(critical_speeds_detailed(model, lo_rpm, hi_rpm, sup)?
        .into_iter()
        .map(|c| c.0)
        .collect())
}

/// [`critical_speeds_with`] with the damping ratio of the crossing forward mode at each
/// critical speed: `(r/min, ξ)`.
pub fn critical_speeds_detailed(
    model: &Model,
    lo_rpm: f64,
    hi_rpm: f64,
    sup: LinearSupport,
) -> Result<Vec<(f64, f64)>> {
    let basis = ModalBasis::truncated_for(model, sup, Extent::ComplexBelow(2.0 * hi_rpm * RPM))?;
    let lo = lo_rpm.max(1.0) * RPM;
    let hi = hi_rpm * RPM;
    // Geometric grid: critical speeds spread over decades.
    let n_grid = 32;
    let ratio = (hi / lo).powf(1.0 / n_grid as f64);
    let mut out = Vec::new();
    let mut a = lo;
    let mut ca = count_below(&basis, a)?;
    for _ in 0..n_grid {
        let b = a * ratio;
        let cb = count_below(&basis, b)?;
        if cb > ca {
            bisect_steps(&basis, (a, ca), (b, cb), &mut out)?;
        }
        a = b;
        ca = cb;
    }
    out.into_iter()
        .map(|w| Ok((w / RPM, on_1x(&basis, w)?.map_or(f64::NAN, |m| m.1))))
        .collect()
}

/// The forward mode on 1X at `omega`, if one is (within [`ON_1X`]).
fn on_1x(basis: &ModalBasis, omega: f64) -> Result<Option<(f64, f64)>> {
    Ok(forward_modes(basis, omega)?
        .into_iter()
        .filter(|m| (m.0 - omega).abs() <= ON_1X * omega)
        .min_by(|x, y| (x.0 - omega).abs().total_cmp(&(y.0 - omega).abs())))
}

fn bisect_steps(
    basis: &ModalBasis,
    (a, ca): (f64, usize),
    (b, cb): (f64, usize),
    out: &mut Vec<f64>,
) -> Result<()> {
    if cb <= ca {
        return Ok(());
    }
    if cb == ca + 1 {
        out.extend(refine(basis, a, b)?);
        return Ok(());
    }
    if b - a <= 1e-9 * b {
        let m = 0.5 * (a + b);
        if on_1x(basis, m)?.is_some() {
            for _ in ca..cb {
                out.push(m);
            }
        }
        return Ok(());
    }
    let m = 0.5 * (a + b);
    let cm = count_below(basis, m)?;
    bisect_steps(basis, (a, ca), (m, cm), out)?;
    bisect_steps(basis, (m, cm), (b, cb), out)
}

/// `ω_f(Ω) − Ω` for the forward mode nearest the running speed.
fn gap(basis: &ModalBasis, omega: f64) -> Result<f64> {
    let f = forward_frequencies(basis, omega)?;
    Ok(f.iter()
        .map(|w| w - omega)
        .min_by(|x, y| x.abs().total_cmp(&y.abs()))
        .unwrap_or(f64::NAN))
}

/// Locate the single crossing in `[a, b]` (regula falsi, Illinois variant) to 1e-9 relative;
/// `None` when the step of the count there is not a crossing of 1X (module documentation).
pub(crate) fn refine(basis: &ModalBasis, a: f64, b: f64) -> Result<Option<f64>> {
    let w = locate(basis, a, b)?;
    Ok(on_1x(basis, w)?.map(|_| w))
}

fn locate(basis: &ModalBasis, mut a: f64, mut b: f64) -> Result<f64> {
    let mut fa = gap(basis, a)?;
    let mut fb = gap(basis, b)?;
    if !(fa > 0.0 && fb < 0.0) {
        // Mode veering inside the bracket: fall back to bisection on the count.
        let (mut lo, mut hi) = (a, b);
        let c0 = count_below(basis, lo)?;
        while hi - lo > 1e-9 * hi {
            let m = 0.5 * (lo + hi);
            if count_below(basis, m)? > c0 {
                hi = m;
            } else {
                lo = m;
            }
        }
        return Ok(0.5 * (lo + hi));
    }
    let mut side = 0;
    for _ in 0..60 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = gap(basis, c)?;
        if fc.abs() <= 1e-10 * c || (b - a) <= 1e-9 * c {
            return Ok(c);
        }
        if fc > 0.0 {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
    }
    Ok(0.5 * (a + b))
}
