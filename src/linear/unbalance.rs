//! Steady-state unbalance response of the linear model and API 617 evaluation of its peaks.
//!
//! At spin Ω the response to `F = Re(f e^{iΩt})` is `u = Re(U e^{iΩt})` with
//! `(K − Ω²M + iΩ D(Ω)) U = f`, `D(Ω) = C1 + C_b + ΩG`. Amplitude `|U_j|` (m, zero-to-peak) and
//! phase `arg U_j` (degrees, response `|U| cos(Ωt + phase)`; the unbalance of phase φ loads as
//! `cos(Ωt + φ)`, so a lag shows as a negative phase).

use crate::error::{Error, Result};
use crate::linalg;
use crate::model::{LinearSupport, Model};
use faer::{c64, Mat};
use serde::Serialize;

const RPM: f64 = std::f64::consts::PI / 30.0;

/// Complex response of every DOF at spin `omega` (rad/s).
pub fn response_at(model: &Model, omega: f64, sup: LinearSupport) -> Result<Vec<c64>> {
    let (d, k) = model.try_linear_matrices(omega, sup)?;
    let n = model.ndof;
    let a = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(
            k[(i, j)] - omega * omega * model.m[(i, j)],
            omega * d[(i, j)],
        )
    });
    linalg::solve_complex(&a, &model.unbalance_force(omega)).map_err(|e| match e {
        Error::Numerical(m) => Error::numerical(format!("{m} at {:.3} r/min", omega / RPM)),
        other => other,
    })
}

/// A resonance peak of the response curve, with its API 617 figures.
#[derive(Debug, Clone, Serialize)]
pub struct Peak {
    /// Speed of the peak N_c (r/min), refined between grid points.
    pub speed_rpm: f64,
    /// Peak amplitude (m).
    pub amplitude: f64,
    /// Half-power speeds N1 < N_c < N2 (r/min), where the amplitude is peak/√2.
    pub half_power_rpm: Option<[f64; 2]>,
    /// Amplification factor `AF = N_c / (N2 − N1)`.
    pub amplification_factor: Option<f64>,
    /// Actual separation margin from the operating range (% of the nearer limit).
    pub separation_margin_pct: Option<f64>,
    /// Separation margin API 617 requires for this AF (%); 0 when AF < 2.5.
    pub required_margin_pct: Option<f64>,
    /// Whether the actual margin meets the requirement.
    pub meets_api617: Option<bool>,
}

/// Amplitude and phase of one DOF over a speed list.
#[derive(Debug, Clone, Serialize)]
pub struct UnbalanceResponse {
    pub speeds_rpm: Vec<f64>,
    /// Global DOF index.
    pub dof: usize,
    /// Zero-to-peak amplitude (m).
    pub amplitude: Vec<f64>,
    pub phase_deg: Vec<f64>,
    pub peaks: Vec<Peak>,
}

/// Response of DOF `dof` at the speeds `speeds_rpm`, peaks located and, when an operating range
/// `(min, max)` (r/min) is given, checked against API 617.
pub fn unbalance_response(
    model: &Model,
    speeds_rpm: &[f64],
    dof: usize,
    sup: LinearSupport,
    operating_rpm: Option<(f64, f64)>,
) -> Result<UnbalanceResponse> {
    use rayon::prelude::*;
    let vals: Vec<c64> = speeds_rpm
        .par_iter()
        .map(|&n| Ok(response_at(model, n * RPM, sup)?[dof]))
        .collect::<Result<_>>()?;
    let amplitude: Vec<f64> = vals.iter().map(|v| v.norm()).collect();
    let phase_deg = vals.iter().map(|v| v.arg().to_degrees()).collect();
    let amp = |rpm: f64| -> Result<f64> { Ok(response_at(model, rpm * RPM, sup)?[dof].norm()) };
    let mut peaks = Vec::new();
    for i in 1..amplitude.len().saturating_sub(1) {
        if amplitude[i] > amplitude[i - 1] && amplitude[i] >= amplitude[i + 1] {
            let (nc, peak) = golden_max(&amp, speeds_rpm[i - 1], speeds_rpm[i + 1])?;
            let half = peak / std::f64::consts::SQRT_2;
            let lo = half_power(&amp, nc, half, -1.0, speeds_rpm[0])?;
            let hi = half_power(&amp, nc, half, 1.0, *speeds_rpm.last().unwrap())?;
            let hp = lo.zip(hi).map(|(a, b)| [a, b]);
            let af = hp.map(|[a, b]| nc / (b - a));
            let (sm, req) = match operating_rpm {
                Some(op) => api617_margins(nc, af, op),
                None => (None, None),
            };
            peaks.push(Peak {
                speed_rpm: nc,
                amplitude: peak,
                half_power_rpm: hp,
                amplification_factor: af,
                separation_margin_pct: sm,
                required_margin_pct: req,
                meets_api617: sm.zip(req).map(|(s, r)| s >= r),
            });
        }
    }
    Ok(UnbalanceResponse {
        speeds_rpm: speeds_rpm.to_vec(),
        dof,
        amplitude,
        phase_deg,
        peaks,
    })
}

/// API 617 (7th ed., §2.6.2) separation margins for a peak at `nc` with amplification factor
/// `af` and operating range `(n_min, n_max)`: a peak below the range needs
/// `SM = 17(1 − 1/(AF − 1.5))` %, above it `10 + 17(1 − 1/(AF − 1.5))` %; none when AF < 2.5.
/// Returns (actual, required); the actual margin is negative inside the range.
pub fn api617_margins(
    nc: f64,
    af: Option<f64>,
    (n_min, n_max): (f64, f64),
) -> (Option<f64>, Option<f64>) {
    let base = af.map(|af| {
        if af < 2.5 {
            None
        } else {
            Some(17.0 * (1.0 - 1.0 / (af - 1.5)))
        }
    });
    let (actual, above) = if nc < n_min {
        (100.0 * (n_min - nc) / n_min, false)
    } else if nc > n_max {
        (100.0 * (nc - n_max) / n_max, true)
    } else {
        (
            -100.0 * (nc - n_min).min(n_max - nc) / n_max,
            nc > 0.5 * (n_min + n_max),
        )
    };
    let req = base.map(|b| match b {
        None => 0.0,
        Some(b) => b + if above { 10.0 } else { 0.0 },
    });
    (Some(actual), req)
}

fn golden_max(f: &dyn Fn(f64) -> Result<f64>, mut a: f64, mut b: f64) -> Result<(f64, f64)> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while (b - a) > 1e-9 * b {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d)?;
        }
    }
    let x = 0.5 * (a + b);
    Ok((x, f(x)?))
}

/// The speed on side `dir` (−1 below, +1 above) of the peak `nc` where the amplitude first
/// falls to `level`, searched no further than `limit`; None when it does not fall that far.
fn half_power(
    f: &dyn Fn(f64) -> Result<f64>,
    nc: f64,
    level: f64,
    dir: f64,
    limit: f64,
) -> Result<Option<f64>> {
    let mut step = 1e-3 * nc;
    let mut inner = nc;
    let mut outer = nc + dir * step;
    while f(outer)? > level {
        if (outer - limit) * dir >= 0.0 {
            return Ok(None);
        }
        inner = outer;
        step *= 1.5;
        outer = (nc + dir * step).clamp(limit.min(nc), limit.max(nc));
    }
    for _ in 0..60 {
        let m = 0.5 * (inner + outer);
        if f(m)? > level {
            inner = m;
        } else {
            outer = m;
        }
    }
    Ok(Some(0.5 * (inner + outer)))
}
