//! Per-regime first-order form and its modal decomposition.
//!
//! For one regime `r` the motion obeys `ẋ = A_r x + b_r + Re(B_h e^{iΩt})`, `x = [u; v]`,
//!
//! ```text
//! A_r = [ 0        I       ]     b_r = [ 0        ]     B_h = [ 0        ]
//!       [ −M⁻¹K_r  −M⁻¹D_r ]           [ M⁻¹ f_r  ]           [ M⁻¹ f_h  ]
//! ```
//!
//! The harmonic particular solution is `x_h(t) = Re(X_r e^{iΩt})` with `X_r = [U; iΩU]` and
//! `(K_r − Ω²M + iΩD_r) U = f_h` (second-order form, n×n complex LU). The rest,
//! `x − x_h(t) = V ζ`, is written in the eigenvector basis of `A_r = V Λ V⁻¹`, where the modal
//! coordinates obey the decoupled scalar equations
//!
//! ```text
//! ζ̇_j = λ_j ζ_j + β_j,   β = V⁻¹ b_r,
//! ζ_j(t + h) = e^{λ_j h} ζ_j(t) + h φ₁(λ_j h) β_j,   φ₁(z) = (e^z − 1)/z.
//! ```
//!
//! Using `φ₁` instead of a static particular solution `−A_r⁻¹ b_r` keeps everything finite when
//! `K_r` is singular (a free pedestal: `λ = 0` modes); a constant load on such a mode then gives
//! the exact linear drift `ζ_j(t+h) = ζ_j + h β_j` inside the regime rather than a NaN.
//!
//! Only one member of each complex-conjugate eigenpair is kept (for a real state the other
//! modal coordinate is the conjugate), with weight 2; real eigenvalues keep weight 1. The weights
//! are folded into the stored eigenvector columns, so that `x − x_h = Re(V_w ζ)`.
//!
//! Source: the exact (event-driven) integration of piecewise-linear systems, e.g.
//! Shaw & Holmes, *J. Sound Vib.* 90 (1983); for the modal first-order form, Meirovitch,
//! *Principles and Techniques of Vibrations* (1997), §7.

use crate::error::{Error, Result};
use crate::solve::PiecewiseSystem;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{c64, Mat};

/// Largest accepted condition number `‖V‖_F ‖V⁻¹‖_F` of the (column-normalised) eigenvector
/// matrix. Above it the modal propagator would lose more than about `1e-7` of relative accuracy
/// and the construction fails with [`Error::Numerical`] (use `Method::Newmark` then).
pub const MAX_EIGENVECTOR_CONDITION: f64 = 1e9;

/// What one switching law sees of one regime's modes.
#[derive(Debug, Clone)]
pub(crate) struct LawModal {
    /// `c_j = wᵀ V_w[u-rows, j]`: `s − s_h = Re Σ c_j ζ_j`.
    pub c: Vec<c64>,
    /// `|c_j λ_j|`, for the curvature bound `|s̈| ≤ Σ |c_j λ_j| |ζ̇_j| + Ω²|a_h|`.
    pub clam: Vec<f64>,
    /// Harmonic amplitude of `s`: `s_h(t) = Re(a_h e^{iΩt})`, `a_h = wᵀU`.
    pub ah: c64,
    /// `Ω² |a_h|`.
    pub qh: f64,
}

/// The precomputed modal data of one regime.
#[derive(Debug, Clone)]
pub(crate) struct RegimeModal {
    /// The regimes (one per law) this data describes.
    pub regime: Vec<usize>,
    /// Kept eigenvalues (one per conjugate pair, and every real one).
    pub lambda: Vec<c64>,
    /// Weighted eigenvector columns, 2n × nk.
    pub vw: Mat<c64>,
    /// The same, row-major and conjugated (`vw_rows[i·nk + j] = conj(vw[(i, j)])`): one DOF's
    /// row is contiguous for the per-sample output of recorded DOFs, and
    /// `Re(v ζ) = v.re ζ.re + (−v.im) ζ.im` is a two-lane dot product ([`Self::row_dot`]).
    pub vw_rows: Vec<c64>,
    /// The same, flat column-major (`vw_cols[j·2n + i] = vw[(i, j)]`), for [`Self::physical`].
    pub vw_cols: Vec<c64>,
    /// Rows of `V⁻¹` of the kept modes, nk × 2n.
    pub w: Mat<c64>,
    /// The same, row-major (`w_rows[r·2n + i] = w[(r, i)]`): contiguous rows for
    /// [`Self::project`] (the same products in the same order as through `w`).
    pub w_rows: Vec<c64>,
    /// `β = V⁻¹ b_r` (kept modes).
    pub beta: Vec<c64>,
    /// Harmonic particular amplitude `X_r = [U; iΩU]` (2n).
    pub xh: Vec<c64>,
    /// Per switching law.
    pub laws: Vec<LawModal>,
    /// `‖V‖_F ‖V⁻¹‖_F` of the column-normalised eigenvector matrix.
    pub condition: f64,
}

/// [`phi1`] given `e = e^z` already computed (the same value, one exponential fewer).
pub(crate) fn phi1_given_exp(z: c64, e: c64) -> c64 {
    if z.norm_sqr() < 0.0625 {
        phi1(z)
    } else {
        (e - c64::new(1.0, 0.0)) / z
    }
}

/// `1/(k+1)!` for `k = 0..16`: the coefficients of the series of [`phi1`].
const PHI1_SERIES: [f64; 16] = {
    let mut c = [0.0; 16];
    let mut f = 1.0;
    let mut k = 0;
    while k < 16 {
        f /= (k + 1) as f64;
        c[k] = f;
        k += 1;
    }
    c
};

/// `φ₁(z) = (e^z − 1)/z`, accurate for all `z` (Taylor series near 0).
pub(crate) fn phi1(z: c64) -> c64 {
    // |z| < 1/4 as |z|² < 1/16: no hypot on the propagator's hot path.
    if z.norm_sqr() < 0.0625 {
        // Σ z^k/(k+1)!, 16 terms by Horner's rule: truncation < 0.25^16/17! ≈ 1e-24. The
        // coefficients are tabulated: the former term-by-term `term·z/(k+1)` cost 32 divisions
        // per call, 17 % of a 1000-revolution run's time (perf), in the event refinement.
        let mut sum = c64::new(PHI1_SERIES[15], 0.0);
        for &ck in PHI1_SERIES[..15].iter().rev() {
            sum = sum * z + ck;
        }
        sum
    } else {
        (z.exp() - c64::new(1.0, 0.0)) / z
    }
}

/// Solve `(K − Ω²M + iΩD) U = f_h` (the steady harmonic response of one linear regime).
pub(crate) fn harmonic_amplitude(
    m: &Mat<f64>,
    d: &Mat<f64>,
    k: &Mat<f64>,
    omega: f64,
    fh: &[c64],
    what: &str,
) -> Result<Vec<c64>> {
    let n = m.nrows();
    if fh.iter().all(|z| *z == c64::new(0.0, 0.0)) {
        return Ok(vec![c64::new(0.0, 0.0); n]);
    }
    let z = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(k[(i, j)] - omega * omega * m[(i, j)], omega * d[(i, j)])
    });
    let rhs = Mat::<c64>::from_fn(n, 1, |i, _| fh[i]);
    let u = z.full_piv_lu().solve(&rhs);
    let out: Vec<c64> = (0..n).map(|i| u[(i, 0)]).collect();
    // Residual check: a singular dynamic stiffness (undamped resonance at Ω) gives garbage.
    let mut res = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..n {
        let mut r = -fh[i];
        for j in 0..n {
            r += z[(i, j)] * out[j];
            scale = scale.max((z[(i, j)] * out[j]).norm());
        }
        res = res.max(r.norm());
        scale = scale.max(fh[i].norm());
    }
    if !out.iter().all(|z| z.re.is_finite() && z.im.is_finite()) || res > 1e-8 * scale {
        return Err(Error::numerical(format!(
            "{what}: the dynamic stiffness K − Ω²M + iΩD is singular at Ω = {omega} rad/s \
             (an undamped mode at the forcing frequency); no bounded harmonic response"
        )));
    }
    Ok(out)
}

impl RegimeModal {
    /// Build the modal data of regime `regime` of `sys` (Ω = `sys.omega`).
    pub fn new(sys: &PiecewiseSystem, regime: &[usize]) -> Result<Self> {
        let n = sys.n();
        let nn = 2 * n;
        let what = format!("regime {regime:?}");
        let (d, k, f) = sys.regime_matrices(regime);
        let f = &f;
        let mlu = sys.m.partial_piv_lu();
        let mk = mlu.solve(&k);
        let md = mlu.solve(&d);
        let omega = sys.omega;
        // Ω = 0: the "harmonic" load is constant; fold it into the constant load.
        let mut fconst = f.clone();
        if omega == 0.0 {
            for (fi, h) in fconst.iter_mut().zip(&sys.f_harmonic) {
                *fi += h.re;
            }
        }
        let fm = mlu.solve(Mat::<f64>::from_fn(n, 1, |i, _| fconst[i]));
        if !(mk.norm_max().is_finite() && md.norm_max().is_finite() && fm.norm_max().is_finite()) {
            return Err(Error::numerical(format!(
                "{what}: the mass matrix is singular"
            )));
        }
        // Diagonalise in scaled undamped-modal coordinates (see `linalg::ScaledStateSpace`):
        // x = T ξ with T = diag(Φ S⁻¹, Φ). The raw [[0, I], [−M⁻¹K, −M⁻¹D]] of an FE rotor spans
        // 1…1e12 and its eigenvector matrix is ill-conditioned by scaling alone.
        let ss = crate::linalg::ScaledStateSpace::new(&sys.m, &d, &k)
            .map_err(|e| Error::numerical(format!("{what}: {e}")))?;
        let a = &ss.a;
        let eig = a
            .eigen()
            .map_err(|e| Error::numerical(format!("{what}: eigendecomposition failed: {e:?}")))?;
        let s = eig.S().column_vector();
        let u = eig.U();
        // Column-normalised V (scaled coordinates).
        let mut vs = Mat::<c64>::zeros(nn, nn);
        for j in 0..nn {
            let norm = (0..nn).map(|i| u[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            for i in 0..nn {
                vs[(i, j)] = u[(i, j)] / norm;
            }
        }
        let vsinv = vs.full_piv_lu().inverse();
        let condition = vs.norm_l2() * vsinv.norm_l2();
        // Check the decomposition itself: ‖A V − V Λ‖ relative to ‖A‖. A V as two real
        // products (A is real): the scalar triple loop was a quarter of every set-up.
        let avr = a * Mat::<f64>::from_fn(nn, nn, |i, j| vs[(i, j)].re);
        let avi = a * Mat::<f64>::from_fn(nn, nn, |i, j| vs[(i, j)].im);
        let mut res = 0.0f64;
        for j in 0..nn {
            for i in 0..nn {
                let r = c64::new(avr[(i, j)], avi[(i, j)]) - vs[(i, j)] * s[j];
                res = res.max(r.norm());
            }
        }
        let anorm = a.norm_max().max(f64::MIN_POSITIVE);
        if !condition.is_finite()
            || condition > MAX_EIGENVECTOR_CONDITION
            || res.is_nan()
            || res > 1e-9 * anorm * nn as f64
        {
            return Err(Error::numerical(format!(
                "{what}: the state matrix is too close to defective for the modal propagator \
                 (eigenvector condition {condition:.3e}, residual {:.3e}); use Method::Newmark",
                res / anorm
            )));
        }
        // Back to physical coordinates: V = T V_s, V⁻¹ = V_s⁻¹ T⁻¹, T⁻¹ = diag(S ΦᵀM, ΦᵀM).
        let phi = &ss.phi;
        let phi_s = Mat::<f64>::from_fn(n, n, |i, j| phi[(i, j)] / ss.s[j]);
        let ptm = phi.transpose() * &sys.m;
        let sptm = Mat::<f64>::from_fn(n, n, |i, j| ss.s[i] * ptm[(i, j)]);
        let to_c = |m: &Mat<f64>| {
            Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
        };
        let (phi_s, phi_c, sptm, ptm) = (to_c(&phi_s), to_c(phi), to_c(&sptm), to_c(&ptm));
        let mut v = Mat::<c64>::zeros(nn, nn);
        v.as_mut()
            .submatrix_mut(0, 0, n, nn)
            .copy_from(&phi_s * vs.as_ref().submatrix(0, 0, n, nn));
        v.as_mut()
            .submatrix_mut(n, 0, n, nn)
            .copy_from(&phi_c * vs.as_ref().submatrix(n, 0, n, nn));
        let mut vinv = Mat::<c64>::zeros(nn, nn);
        vinv.as_mut()
            .submatrix_mut(0, 0, nn, n)
            .copy_from(vsinv.as_ref().submatrix(0, 0, nn, n) * &sptm);
        vinv.as_mut()
            .submatrix_mut(0, n, nn, n)
            .copy_from(vsinv.as_ref().submatrix(0, n, nn, n) * &ptm);
        // Keep one of each conjugate pair.
        let mut kept = Vec::new();
        let mut n_pos = 0usize;
        let mut n_neg = 0usize;
        for j in 0..nn {
            let im = s[j].im;
            if im > 0.0 {
                n_pos += 1;
                kept.push((j, 2.0));
            } else if im < 0.0 {
                n_neg += 1;
            } else {
                kept.push((j, 1.0));
            }
        }
        if n_pos != n_neg {
            return Err(Error::numerical(format!(
                "{what}: eigenvalues do not come in conjugate pairs ({n_pos} vs {n_neg})"
            )));
        }
        // For a kept real eigenvalue the eigenvector must be real too.
        for &(j, wgt) in &kept {
            if wgt == 1.0 && (0..nn).any(|i| v[(i, j)].im != 0.0) {
                return Err(Error::numerical(format!(
                    "{what}: a real eigenvalue has a complex eigenvector"
                )));
            }
        }
        let nk = kept.len();
        let lambda: Vec<c64> = kept.iter().map(|&(j, _)| s[j]).collect();
        let vw = Mat::<c64>::from_fn(nn, nk, |i, c| v[(i, kept[c].0)] * kept[c].1);
        let w = Mat::<c64>::from_fn(nk, nn, |r, i| vinv[(kept[r].0, i)]);
        let beta: Vec<c64> = (0..nk)
            .map(|r| (0..n).map(|i| w[(r, n + i)] * fm[(i, 0)]).sum())
            .collect();
        let uh = if omega == 0.0 {
            vec![c64::new(0.0, 0.0); n]
        } else {
            harmonic_amplitude(&sys.m, &d, &k, omega, &sys.f_harmonic, &what)?
        };
        let mut xh = uh.clone();
        xh.extend(uh.iter().map(|z| c64::new(0.0, omega) * z));
        let laws = sys
            .laws
            .iter()
            .map(|law| {
                let c: Vec<c64> = (0..nk)
                    .map(|j| {
                        law.functional
                            .terms
                            .iter()
                            .map(|&(i, wi)| vw[(i, j)] * wi)
                            .sum()
                    })
                    .collect();
                let clam = c.iter().zip(&lambda).map(|(c, l)| (c * l).norm()).collect();
                let ah: c64 = law.functional.terms.iter().map(|&(i, wi)| uh[i] * wi).sum();
                LawModal {
                    c,
                    clam,
                    ah,
                    qh: omega * omega * ah.norm(),
                }
            })
            .collect();
        let vw_rows = (0..vw.nrows())
            .flat_map(|i| (0..nk).map(move |j| (i, j)))
            .map(|(i, j)| vw[(i, j)].conj())
            .collect();
        let vw_cols = (0..nk)
            .flat_map(|j| (0..nn).map(move |i| (i, j)))
            .map(|(i, j)| vw[(i, j)])
            .collect();
        let w_rows = (0..nk)
            .flat_map(|r| (0..nn).map(move |i| (r, i)))
            .map(|(r, i)| w[(r, i)])
            .collect();
        Ok(RegimeModal {
            regime: regime.to_vec(),
            lambda,
            vw,
            vw_rows,
            vw_cols,
            w,
            w_rows,
            beta,
            xh,
            laws,
            condition,
        })
    }

    /// Number of kept modes.
    pub fn nk(&self) -> usize {
        self.lambda.len()
    }

    /// Modal coordinates of the physical state `x` (2n) at time `t`:
    /// `ζ = V⁻¹ (x − Re(X e^{iΩt}))`.
    pub fn project(&self, x: &[f64], t: f64, omega: f64, tmp: &mut [f64], zeta: &mut [c64]) {
        let (sn, cs) = (omega * t).sin_cos();
        let rot = c64::new(cs, sn);
        for (i, ti) in tmp.iter_mut().enumerate() {
            *ti = x[i] - (self.xh[i] * rot).re;
        }
        let nn = tmp.len();
        for (z, row) in zeta.iter_mut().zip(self.w_rows.chunks_exact(nn)) {
            // The real and imaginary parts are two independent sums, each in the order of `i`.
            let mut acc = c64::new(0.0, 0.0);
            for (wi, ti) in row.iter().zip(tmp.iter()) {
                acc += wi * ti;
            }
            *z = acc;
        }
    }

    /// `Re(Σ_j v_ij ζ_j)` of row `i` of `V_w`: the real-part products `v.re ζ.re` and
    /// `(−v.im) ζ.im` are summed in two lanes and added at the end. This re-associates the
    /// sum (it differs from the sequential `Σ (v.re ζ.re − v.im ζ.im)` at round-off, ~1e-16
    /// of the terms), which lets it run as packed two-wide arithmetic; it is used for the
    /// recorded output only, never for the motion itself.
    #[inline]
    pub fn row_dot(&self, i: usize, zeta: &[c64]) -> f64 {
        let nk = self.nk();
        let row = &self.vw_rows[i * nk..(i + 1) * nk];
        let (mut a, mut b) = (0.0f64, 0.0f64);
        for (v, z) in row.iter().zip(&zeta[..nk]) {
            a += v.re * z.re;
            b += v.im * z.im;
        }
        a + b
    }

    /// Physical state `x = Re(V_w ζ) + Re(X e^{iΩt})`.
    pub fn physical(&self, zeta: &[c64], t: f64, omega: f64, x: &mut [f64]) {
        let (sn, cs) = (omega * t).sin_cos();
        let rot = c64::new(cs, sn);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = (self.xh[i] * rot).re;
        }
        // Contiguous columns (the same products in the same order as through `vw`).
        let nn = x.len();
        for (z, col) in zeta.iter().zip(self.vw_cols.chunks_exact(nn)) {
            for (xi, v) in x.iter_mut().zip(col) {
                *xi += v.re * z.re - v.im * z.im;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series branch against the closed form where both are accurate (|z| just below the
    /// switch, where `(e^z − 1)/z` loses under one digit), and against its leading terms near 0.
    #[test]
    fn phi1_series_matches_the_closed_form_at_the_branch_switch() {
        for k in 0..64 {
            let a = std::f64::consts::TAU * k as f64 / 64.0;
            let z = c64::new(0.2499 * a.cos(), 0.2499 * a.sin());
            let closed = (z.exp() - c64::new(1.0, 0.0)) / z;
            let rel = (phi1(z) - closed).norm() / closed.norm();
            assert!(rel < 1e-15, "z = {z}: series vs closed form {rel:e}");
            let e = z.exp();
            assert_eq!(phi1_given_exp(z, e), phi1(z));
        }
        let z = c64::new(-1e-9, 3e-9);
        let lead = c64::new(1.0, 0.0) + z * 0.5 + z * z / 6.0;
        assert!((phi1(z) - lead).norm() < 1e-17);
        assert_eq!(phi1(c64::new(0.0, 0.0)), c64::new(1.0, 0.0));
    }
}
