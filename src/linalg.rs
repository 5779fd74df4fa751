//! Thin helpers over faer for the few dense operations the library needs: first-order state
//! matrices, general eigendecomposition, and complex linear solves. Each checks its result
//! and reports a numerical failure instead of returning NaN.

use crate::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// `A = [[0, I], [−M⁻¹K, −M⁻¹D]]` of `M ü + D u̇ + K u = f`, state `x = [u; u̇]`.
pub fn state_matrix(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<Mat<f64>> {
    let n = m.nrows();
    let lu = m.partial_piv_lu();
    let mk = lu.solve(k);
    let md = lu.solve(d);
    if !all_finite(&mk) || !all_finite(&md) {
        return Err(Error::numerical("the mass matrix is singular"));
    }
    let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -mk[(i, j)];
            a[(n + i, n + j)] = -md[(i, j)];
        }
    }
    Ok(a)
}

/// True when every entry is finite.
pub fn all_finite(a: &Mat<f64>) -> bool {
    (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)].is_finite()))
}

/// Eigenvalues and right eigenvectors (columns) of a real square matrix.
pub fn eigen(a: &Mat<f64>) -> Result<(Vec<c64>, Mat<c64>)> {
    let e = a
        .eigen()
        .map_err(|e| Error::numerical(format!("eigendecomposition failed: {e:?}")))?;
    let s = e.S();
    let vals: Vec<c64> = (0..a.nrows()).map(|i| s[i]).collect();
    if vals.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
        return Err(Error::numerical(
            "eigendecomposition gave non-finite values",
        ));
    }
    Ok((vals, e.U().to_owned()))
}

/// Eigenvalues only.
pub fn eigenvalues(a: &Mat<f64>) -> Result<Vec<c64>> {
    let v = a
        .eigenvalues()
        .map_err(|e| Error::numerical(format!("eigenvalue computation failed: {e:?}")))?;
    if v.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
        return Err(Error::numerical(
            "eigenvalue computation gave non-finite values",
        ));
    }
    Ok(v)
}

/// Solve the complex system `A x = b` (LU with partial pivoting), checking the result.
pub fn solve_complex(a: &Mat<c64>, b: &[c64]) -> Result<Vec<c64>> {
    let n = a.nrows();
    let rhs = Mat::<c64>::from_fn(n, 1, |i, _| b[i]);
    let x = a.partial_piv_lu().solve(&rhs);
    let out: Vec<c64> = (0..n).map(|i| x[(i, 0)]).collect();
    if out.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
        return Err(Error::numerical("singular dynamic stiffness matrix"));
    }
    Ok(out)
}

/// A well-scaled first-order form of `M ü + D u̇ + K u = 0`.
///
/// The raw state matrix `[[0, I], [−M⁻¹K, −M⁻¹D]]` of an FE rotor has entries from 1 to ω_max²
/// (~1e12 with stiff bearings), and its low eigenvalues come out with absolute errors of
/// ~1e-1 rad/s — enough to flip the sign of a small damping ratio. Instead, with the
/// mass-normalised undamped modes `Φ` of the symmetric part of K (`ΦᵀMΦ = I`,
/// `ΦᵀK_symΦ = Λ`), the coordinates `u = Φq` and the state `x = [S q; q̇]`,
/// `S = diag(s_i)`, `s_i = max(√λ_i, s_min)`:
///
/// ```text
/// ẋ = A x,   A = [[0, S], [−K̃ S⁻¹, −D̃]],   K̃ = ΦᵀKΦ,  D̃ = ΦᵀDΦ
/// ```
///
/// which is close to normal (the skew block `[[0, S], [−S, 0]]` dominates), so eigenvalues are
/// accurate to ~ε·ω_max. Displacements are recovered as `u = Φ S⁻¹ x₁`, velocities `u̇ = Φ x₂`.
pub struct ScaledStateSpace {
    /// Mass-normalised undamped modes (n×n).
    pub phi: Mat<f64>,
    /// State scaling `s_i` (rad/s).
    pub s: Vec<f64>,
    /// Scaled state matrix (2n×2n).
    pub a: Mat<f64>,
}

impl ScaledStateSpace {
    /// Build the scaled form. `M` must be symmetric positive definite.
    pub fn new(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<Self> {
        let (phi, lam) = mass_normalised_modes(m, k)?;
        let s = state_scaling(&lam);
        let kt = phi.transpose() * k * &phi;
        let dt = phi.transpose() * d * &phi;
        let a = scaled_state_matrix(&s, &kt, &dt)?;
        Ok(ScaledStateSpace { phi, s, a })
    }
}

/// The state scaling of [`ScaledStateSpace`] for the modal stiffnesses `λ_i = ω_i²`:
/// `s_i = max(√max(λ_i, 0), s_min)`, `s_min = 10⁻⁶ √max(λ_max, 1)` (rigid-body and free modes
/// get a small positive scale instead of 0).
pub fn state_scaling(lam: &[f64]) -> Vec<f64> {
    let lmax = lam.iter().cloned().fold(0.0, f64::max).max(1.0);
    let s_min = 1e-6 * lmax.sqrt();
    lam.iter().map(|&l| l.max(0.0).sqrt().max(s_min)).collect()
}

/// The scaled state matrix `A = [[0, S], [−K̃ S⁻¹, −D̃]]` of [`ScaledStateSpace`] from the
/// projected stiffness `K̃` and damping `D̃` (the first `s.len()` rows and columns are used);
/// a numerical error when an entry is not finite.
pub fn scaled_state_matrix(s: &[f64], kt: &Mat<f64>, dt: &Mat<f64>) -> Result<Mat<f64>> {
    let n = s.len();
    let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = s[i];
        for j in 0..n {
            a[(n + i, j)] = -kt[(i, j)] / s[j];
            a[(n + i, n + j)] = -dt[(i, j)];
        }
    }
    if !all_finite(&a) {
        return Err(Error::numerical("non-finite scaled state matrix"));
    }
    Ok(a)
}

/// Mass-normalised modes of the symmetric part of K: `(Φ, λ)` with `ΦᵀMΦ = I`,
/// `Φᵀ K_sym Φ = diag(λ)`, λ ascending.
pub fn mass_normalised_modes(m: &Mat<f64>, k: &Mat<f64>) -> Result<(Mat<f64>, Vec<f64>)> {
    let n = m.nrows();
    let llt = m
        .llt(faer::Side::Lower)
        .map_err(|_| Error::numerical("the mass matrix is not positive definite"))?;
    let mut linv = Mat::<f64>::identity(n, n);
    llt.L().solve_lower_triangular_in_place(linv.as_mut());
    let ksym = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
    let c = &linv * &ksym * linv.transpose();
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let e = c
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| Error::numerical(format!("symmetric eigenproblem failed: {e:?}")))?;
    let lam: Vec<f64> = (0..n).map(|i| e.S()[i]).collect();
    let phi = linv.transpose() * e.U();
    if !all_finite(&phi) {
        return Err(Error::numerical("non-finite undamped modes"));
    }
    Ok((phi, lam))
}
