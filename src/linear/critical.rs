//! Critical speeds: spin speeds at which a forward-whirl damped natural frequency equals the
//! running speed (the crossings of the Campbell diagram with the 1X line).

use super::modal::{forward_frequencies, Extent, ModalBasis};
use crate::error::Result;
use crate::model::{LinearSupport, Model};

const RPM: f64 = std::f64::consts::PI / 30.0;

/// Number of forward modes whose damped frequency lies below the spin `omega`.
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
    let basis = ModalBasis::truncated_for(model, sup, Extent::Below(2.0 * hi_rpm * RPM))?;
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
    Ok(out.into_iter().map(|w| w / RPM).collect())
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
        out.push(refine(basis, a, b)?);
        return Ok(());
    }
    if b - a <= 1e-9 * b {
        for _ in ca..cb {
            out.push(0.5 * (a + b));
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

/// Locate the single crossing in `[a, b]` (regula falsi, Illinois variant) to 1e-9 relative.
pub(crate) fn refine(basis: &ModalBasis, mut a: f64, mut b: f64) -> Result<f64> {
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
