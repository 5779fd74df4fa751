//! Damped modal analysis at one spin speed.
//!
//! The eigenvalues `λ = σ ± iω_d` of `A = [[0, I], [−M⁻¹K, −M⁻¹D(Ω)]]`, `D = C1 + C_b + ΩG`.
//! Reported per oscillating mode (ω_d > 0): damped natural frequency `ω_d/2π` (Hz), damping
//! ratio `ξ = −σ/|λ|`, logarithmic decrement `δ = −2πσ/ω_d`, whirl sense and the mode shape.
//! Overdamped (real) eigenvalues are counted but not listed as modes.

use crate::error::Result;
use crate::linalg;
use crate::model::{LinearSupport, Model, NodeDof};
use faer::c64;
use serde::Serialize;

/// Sense of whirl of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// With the spin (y → z).
    Forward,
    /// Against the spin.
    Backward,
}

/// One damped mode.
#[derive(Debug, Clone, Serialize)]
pub struct Mode {
    /// Damped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Undamped-equivalent natural frequency `|λ|/2π` (Hz).
    pub natural_frequency_hz: f64,
    pub damping_ratio: f64,
    pub log_decrement: f64,
    pub whirl: Whirl,
    /// Eigenvalue (1/s).
    #[serde(skip)]
    pub eigenvalue: c64,
    /// Complex displacement shape (length ndof), normalised to unit largest translation.
    #[serde(skip)]
    pub shape: Vec<c64>,
}

/// Result of a modal analysis.
#[derive(Debug, Clone, Serialize)]
pub struct Modal {
    pub speed_rpm: f64,
    pub modes: Vec<Mode>,
    /// Number of real (overdamped) eigenvalue pairs not listed.
    pub overdamped: usize,
}

/// Frequencies below this fraction of the largest |λ| are treated as real (overdamped).
const REAL_EIG_TOL: f64 = 1e-9;

/// Whirl sense of a displacement shape: forward when the translational ellipses turn y → z,
/// i.e. `Σ Im(conj(φ_y) φ_z) < 0` for `x ∝ Re(φ e^{iωt})`, ω > 0.
pub fn whirl_of(model: &Model, shape: &[c64]) -> Whirl {
    let mut s = 0.0;
    for node in 1..=model.n_nodes() {
        let y = shape[model.dof(node, NodeDof::Y)];
        let z = shape[model.dof(node, NodeDof::Z)];
        s += (y.conj() * z).im;
    }
    if s < 0.0 {
        Whirl::Forward
    } else {
        Whirl::Backward
    }
}

/// Damped modes at spin `omega` (rad/s), supports in regime `sup`, sorted by frequency.
pub fn modal(model: &Model, omega: f64, sup: LinearSupport) -> Result<Modal> {
    let (d, k) = model.linear_matrices(omega, sup);
    let ss = linalg::ScaledStateSpace::new(&model.m, &d, &k)?;
    let (vals, vecs) = linalg::eigen(&ss.a)?;
    let scale = vals.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let mut modes = Vec::new();
    let mut overdamped = 0;
    for (j, lam) in vals.iter().enumerate() {
        if lam.im.abs() <= REAL_EIG_TOL * scale {
            overdamped += 1;
            continue;
        }
        if lam.im < 0.0 {
            continue;
        }
        let mut shape = ss.displacement(&vecs, j);
        normalise(model, &mut shape);
        let wn = lam.norm();
        modes.push(Mode {
            frequency_hz: lam.im / (2.0 * std::f64::consts::PI),
            natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
            damping_ratio: -lam.re / wn,
            log_decrement: -2.0 * std::f64::consts::PI * lam.re / lam.im,
            whirl: whirl_of(model, &shape),
            eigenvalue: *lam,
            shape,
        });
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(Modal {
        speed_rpm: omega * 30.0 / std::f64::consts::PI,
        modes,
        overdamped: overdamped / 2,
    })
}

/// Forward-whirl damped frequencies (rad/s) at spin `omega`, ascending: the cheap kernel of
/// critical-speed and Campbell computations.
pub fn forward_frequencies(model: &Model, omega: f64, sup: LinearSupport) -> Result<Vec<f64>> {
    Ok(modal(model, omega, sup)?
        .modes
        .iter()
        .filter(|m| m.whirl == Whirl::Forward)
        .map(|m| m.eigenvalue.im)
        .collect())
}

/// Scale a shape so that its largest translational component is 1 (real, positive).
fn normalise(model: &Model, shape: &mut [c64]) {
    let mut best = c64::new(0.0, 0.0);
    for node in 1..=model.n_nodes() {
        for d in [NodeDof::Y, NodeDof::Z] {
            let v = shape[model.dof(node, d)];
            if v.norm() > best.norm() {
                best = v;
            }
        }
    }
    if best.norm() > 0.0 {
        let inv = best.inv();
        for v in shape.iter_mut() {
            *v *= inv;
        }
    }
}
