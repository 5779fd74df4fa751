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

/// Eigenvalues with `|Im λ| ≤ REAL_EIG_TOL·|λ|` (ξ > 0.9999995) are treated as real (overdamped). The βK part
/// of Rayleigh damping makes the high shaft modes overdamped; their slow roots cluster near
/// `−1/β`, and the computed cluster carries spurious imaginary parts far above ε|λ|.
const REAL_EIG_TOL: f64 = 1e-3;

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
    let mut overdamped = 0;
    let mut cols = Vec::new();
    for (j, lam) in vals.iter().enumerate() {
        if lam.im.abs() <= REAL_EIG_TOL * lam.norm() {
            overdamped += 1;
        } else if lam.im > 0.0 {
            cols.push(j);
        }
    }
    let shapes = ss.displacements(&vecs, &cols);
    let mut modes = Vec::with_capacity(cols.len());
    for (c, &j) in cols.iter().enumerate() {
        let lam = vals[j];
        let mut shape: Vec<c64> = (0..model.ndof).map(|i| shapes[(i, c)]).collect();
        normalise(model, &mut shape);
        let wn = lam.norm();
        modes.push(Mode {
            frequency_hz: lam.im / (2.0 * std::f64::consts::PI),
            natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
            damping_ratio: -lam.re / wn,
            log_decrement: -2.0 * std::f64::consts::PI * lam.re / lam.im,
            whirl: whirl_of(model, &shape),
            eigenvalue: lam,
            shape,
        });
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    split_degenerate_pairs(model, &mut modes);
    Ok(Modal {
        speed_rpm: omega * 30.0 / std::f64::consts::PI,
        modes,
        overdamped: overdamped / 2,
    })
}

/// Modes damped beyond this ratio are not resonances: they are counted in modal results but
/// left out of critical speeds and Campbell diagrams. (API 617 calls a peak critically damped
/// below AF = 2.5, i.e. ξ ≳ 0.2; the heavily damped roots that gyroscopic coupling turns complex
/// at high speed have ξ ≈ 1.)
pub const RESONANT_DAMPING_MAX: f64 = 0.5;

impl Modal {
    /// The modes with `ξ < RESONANT_DAMPING_MAX`.
    pub fn resonant(&self) -> impl Iterator<Item = &Mode> {
        self.modes
            .iter()
            .filter(|m| m.damping_ratio < RESONANT_DAMPING_MAX)
    }
}

/// Forward-whirl damped frequencies (rad/s) of the resonant modes at spin `omega`, ascending:
/// the kernel of critical-speed computations.
pub fn forward_frequencies(model: &Model, omega: f64, sup: LinearSupport) -> Result<Vec<f64>> {
    Ok(modal(model, omega, sup)?
        .resonant()
        .filter(|m| m.whirl == Whirl::Forward)
        .map(|m| m.eigenvalue.im)
        .collect())
}

/// Relative eigenvalue distance below which two modes are one degenerate pair.
const DEGENERATE_TOL: f64 = 1e-8;

/// The whirl form `w(p, q) = Σ (conj(p_y) q_z − conj(p_z) q_y) / 2i` (Hermitian;
/// `w(φ, φ) = Σ Im(conj(φ_y) φ_z)`, negative for forward whirl).
fn whirl_form(model: &Model, p: &[c64], q: &[c64]) -> c64 {
    let mut s = c64::new(0.0, 0.0);
    for node in 1..=model.n_nodes() {
        let (iy, iz) = (model.dof(node, NodeDof::Y), model.dof(node, NodeDof::Z));
        s += p[iy].conj() * q[iz] - p[iz].conj() * q[iy];
    }
    s * c64::new(0.0, -0.5)
}

/// An isotropic rotor at rest has degenerate pairs whose eigenvectors are an arbitrary basis
/// of the pair's plane (often two planar modes). Rotate each pair to its pure forward and pure
/// backward circular combinations (the eigenvectors of the whirl form restricted to the pair),
/// so that whirl counts and critical speeds are well defined.
fn split_degenerate_pairs(model: &Model, modes: &mut [Mode]) {
    let mut i = 0;
    while i + 1 < modes.len() {
        let (l1, l2) = (modes[i].eigenvalue, modes[i + 1].eigenvalue);
        if (l1 - l2).norm() > DEGENERATE_TOL * l1.norm() {
            i += 1;
            continue;
        }
        let (a, b) = (modes[i].shape.clone(), modes[i + 1].shape.clone());
        let p = whirl_form(model, &a, &a).re;
        let r = whirl_form(model, &b, &b).re;
        let q = whirl_form(model, &a, &b);
        let disc = (0.25 * (p - r) * (p - r) + q.norm_sqr()).sqrt();
        for (k, mu) in [0.5 * (p + r) - disc, 0.5 * (p + r) + disc]
            .into_iter()
            .enumerate()
        {
            // Eigenvector of [[p, q], [q̄, r]] for μ.
            let (c1, c2) = if q.norm() > 0.0 {
                (q, c64::new(mu - p, 0.0))
            } else if (mu - p).abs() <= (mu - r).abs() {
                (c64::new(1.0, 0.0), c64::new(0.0, 0.0))
            } else {
                (c64::new(0.0, 0.0), c64::new(1.0, 0.0))
            };
            let mut shape: Vec<c64> = a.iter().zip(&b).map(|(x, y)| c1 * x + c2 * y).collect();
            normalise(model, &mut shape);
            modes[i + k].whirl = whirl_of(model, &shape);
            modes[i + k].shape = shape;
        }
        i += 2;
    }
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
