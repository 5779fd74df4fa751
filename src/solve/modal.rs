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
    /// `Re(v ζ) = v.re ζ.re + (−v.im) ζ.im` is a lane-wise dot product ([`Self::row_dot`]).
    pub vw_rows: Vec<c64>,
    /// The same, flat column-major and split into real and imaginary parts
    /// (`vw_re[j·2n + i] + i·vw_im[j·2n + i] = vw[(i, j)]`), for [`Self::physical`]: the update
    /// of `x` by one column is then packed arithmetic on contiguous `f64`.
    pub vw_re: Vec<f64>,
    /// See [`Self::vw_re`].
    pub vw_im: Vec<f64>,
    /// Rows of `V⁻¹` of the kept modes, nk × 2n.
    pub w: Mat<c64>,
    /// The same, flat column-major with the real and imaginary parts interleaved
    /// (`w_cols[2(i·nk + r)] + i·w_cols[2(i·nk + r) + 1] = w[(r, i)]`): [`Self::project`] adds
    /// column `i` times `x_i` to all of `ζ` at once as packed `f64` arithmetic (each `ζ_r` is
    /// the same sum in the same order as along row `r`, with 2nk independent chains instead of
    /// two).
    pub w_cols: Vec<f64>,
    /// `β = V⁻¹ b_r` (kept modes).
    pub beta: Vec<c64>,
    /// `β_j/λ_j` (0 where `λ_j = 0`), for [`step_terms`].
    pub beta_per_lambda: Vec<c64>,
    /// `max_j |λ_j|` (1/s), the reach of [`advance_short`].
    pub lambda_max: f64,
    /// Harmonic particular amplitude `X_r = [U; iΩU]` (2n).
    pub xh: Vec<c64>,
    /// Per switching law.
    pub laws: Vec<LawModal>,
    /// `‖V‖_F ‖V⁻¹‖_F` of the column-normalised eigenvector matrix.
    pub condition: f64,
}

/// Lanes `at..at + L` of `Σ_i t_i w_cols[i·stride ..][..]` (`L/2` modes of [`RegimeModal::project`],
/// `L` even), each summed in the order of `i` from 0: `L` accumulators that stay in registers
/// across the pass over `t`, written into `z` as `(re, im)` pairs.
#[inline]
fn project_block<const L: usize>(
    w_cols: &[f64],
    stride: usize,
    at: usize,
    t: &[f64],
    z: &mut [c64],
) {
    let mut acc = [0.0f64; L];
    for (i, &ti) in t.iter().enumerate() {
        let w: &[f64; L] = w_cols[i * stride + at..][..L].try_into().expect("L lanes");
        for k in 0..L {
            acc[k] += w[k] * ti;
        }
    }
    for (z, a) in z.iter_mut().zip(acc.chunks_exact(2)) {
        *z = c64::new(a[0], a[1]);
    }
}

/// `Re(Σ_j conj(a_j) b_j) = Σ_j (a_j.re b_j.re + a_j.im b_j.im)` (the lengths must agree),
/// summed in eight lanes: the real and the imaginary products of the elements `j ≡ m (mod 4)`
/// in lane pair `m`, the lanes added at the end. Eight independent chains (packed two-wide,
/// four deep) instead of one sequential sum, whose additions each waited for the last: a
/// re-association, so the value differs from the sequential sum at round-off (a few ulps of
/// `Σ |a_j| |b_j|`). [`re_dot_many`] of one row.
#[inline]
pub(crate) fn re_dot(a: &[c64], b: &[c64]) -> f64 {
    re_dot_many([a], b)[0]
}

/// [`re_dot`] of each of the `R` rows `a[r]` with one `b`, in one pass over `b` (each element of
/// `b` is loaded once for all rows): bitwise `[re_dot(a[0], b), …]`, the same lanes in the same
/// order per row. On x86_64 the lanes are SSE2 registers (the architecture's baseline), one
/// `(re, im)` pair per register, `4R` accumulators; with AVX (detected at run time) two pairs
/// per register, so half the loads. Either way the products and sums are those of
/// [`re_dot_many_portable`], lane by lane and in the same order (no fused multiply-add), so
/// the values are bitwise the same on every machine.
#[inline]
pub(crate) fn re_dot_many<const R: usize>(a: [&[c64]; R], b: &[c64]) -> [f64; R] {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: AVX is available (just detected).
            unsafe { re_dot_many_avx(a, b) }
        } else {
            re_dot_many_sse2(a, b)
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        re_dot_many_portable(a, b)
    }
}

#[cfg(target_arch = "x86_64")]
type Lanes<const R: usize> = [[std::arch::x86_64::__m128d; 4]; R];

/// Element `j` of `s` as one SSE2 register `(re, im)` (bounds checked).
#[cfg(target_arch = "x86_64")]
#[inline]
fn load1(s: &[c64], j: usize) -> std::arch::x86_64::__m128d {
    let e: &c64 = &s[j];
    // SAFETY: SSE2 is in the x86_64 baseline; `e` is a `#[repr(C)] { re, im }`, two adjacent
    // initialised f64 (an unaligned load is allowed).
    unsafe { std::arch::x86_64::_mm_loadu_pd(std::ptr::from_ref(e).cast::<f64>()) }
}

/// The elements `whole..` of `b` (fewer than four, one per lane pair from pair 0) into `acc`,
/// and the final sums: (pair 0 + pair 1) + (pair 2 + pair 3), then re + im.
#[cfg(target_arch = "x86_64")]
#[inline]
fn finish_lanes<const R: usize>(
    mut acc: Lanes<R>,
    a: &[&[c64]; R],
    b: &[c64],
    whole: usize,
) -> [f64; R] {
    use std::arch::x86_64::{_mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_unpackhi_pd};
    // SAFETY: SSE2 is in the x86_64 baseline; register arithmetic only.
    unsafe {
        for (m, j) in (whole..b.len()).enumerate() {
            let bm = load1(b, j);
            for r in 0..R {
                acc[r][m] = _mm_add_pd(acc[r][m], _mm_mul_pd(load1(a[r], j), bm));
            }
        }
        let mut out = [0.0; R];
        for (o, acc) in out.iter_mut().zip(&acc) {
            let s = _mm_add_pd(_mm_add_pd(acc[0], acc[1]), _mm_add_pd(acc[2], acc[3]));
            *o = _mm_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(s, s));
        }
        out
    }
}

#[cfg(target_arch = "x86_64")]
#[inline]
fn re_dot_many_sse2<const R: usize>(a: [&[c64]; R], b: &[c64]) -> [f64; R] {
    use std::arch::x86_64::{_mm_add_pd, _mm_mul_pd, _mm_setzero_pd};
    let n = b.len();
    let a = a.map(|r| &r[..n]);
    let whole = n - n % 4;
    // SAFETY: SSE2 is in the x86_64 baseline; register arithmetic only.
    unsafe {
        let mut acc = [[_mm_setzero_pd(); 4]; R];
        for j in (0..whole).step_by(4) {
            for m in 0..4 {
                let bm = load1(b, j + m);
                for r in 0..R {
                    acc[r][m] = _mm_add_pd(acc[r][m], _mm_mul_pd(load1(a[r], j + m), bm));
                }
            }
        }
        finish_lanes(acc, &a, b, whole)
    }
}

/// [`re_dot_many_sse2`] with the lane pairs 0, 1 and 2, 3 of each row in one AVX register each.
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn re_dot_many_avx<const R: usize>(a: [&[c64]; R], b: &[c64]) -> [f64; R] {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_castpd256_pd128, _mm256_extractf128_pd, _mm256_loadu_pd,
        _mm256_mul_pd, _mm256_setzero_pd,
    };
    // No closures, array maps or `step_by` here: they were not reduced to plain code in this
    // AVX function.
    let n = b.len();
    let whole = n - n % 4;
    let mut rows = a;
    for r in 0..R {
        rows[r] = &a[r][..n];
    }
    let a = rows;
    let mut lo = [_mm256_setzero_pd(); R];
    let mut hi = [_mm256_setzero_pd(); R];
    let mut j = 0;
    while j < whole {
        let b4 = &b[j..j + 4];
        // SAFETY: each load reads two adjacent `c64` (four f64) inside a four-element slice.
        unsafe {
            let b01 = _mm256_loadu_pd(b4.as_ptr().cast::<f64>());
            let b23 = _mm256_loadu_pd(b4[2..].as_ptr().cast::<f64>());
            for r in 0..R {
                let a4 = &a[r][j..j + 4];
                let a01 = _mm256_loadu_pd(a4.as_ptr().cast::<f64>());
                let a23 = _mm256_loadu_pd(a4[2..].as_ptr().cast::<f64>());
                lo[r] = _mm256_add_pd(lo[r], _mm256_mul_pd(a01, b01));
                hi[r] = _mm256_add_pd(hi[r], _mm256_mul_pd(a23, b23));
            }
        }
        j += 4;
    }
    let mut acc: Lanes<R> = [[std::arch::x86_64::_mm_setzero_pd(); 4]; R];
    for r in 0..R {
        acc[r] = [
            _mm256_castpd256_pd128(lo[r]),
            _mm256_extractf128_pd::<1>(lo[r]),
            _mm256_castpd256_pd128(hi[r]),
            _mm256_extractf128_pd::<1>(hi[r]),
        ];
    }
    finish_lanes(acc, &a, b, whole)
}

/// [`re_dot_many`] in plain arithmetic (the kernel of targets other than x86_64, and the
/// reference of its test).
#[cfg(any(test, not(target_arch = "x86_64")))]
fn re_dot_many_portable<const R: usize>(a: [&[c64]; R], b: &[c64]) -> [f64; R] {
    let n = b.len();
    let a = a.map(|r| &r[..n]);
    let mut acc = [[[0.0f64; 2]; 4]; R];
    let whole = n - n % 4;
    for j in (0..whole).step_by(4) {
        for (acc, a) in acc.iter_mut().zip(&a) {
            for m in 0..4 {
                acc[m][0] += a[j + m].re * b[j + m].re;
                acc[m][1] += a[j + m].im * b[j + m].im;
            }
        }
    }
    for (acc, a) in acc.iter_mut().zip(&a) {
        for (m, j) in (whole..n).enumerate() {
            acc[m][0] += a[j].re * b[j].re;
            acc[m][1] += a[j].im * b[j].im;
        }
    }
    acc.map(|acc| {
        let re = (acc[0][0] + acc[1][0]) + (acc[2][0] + acc[3][0]);
        let im = (acc[0][1] + acc[1][1]) + (acc[2][1] + acc[3][1]);
        re + im
    })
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
        let vw_col_major = || (0..nk).flat_map(|j| (0..nn).map(move |i| (i, j)));
        let vw_re = vw_col_major().map(|(i, j)| vw[(i, j)].re).collect();
        let vw_im = vw_col_major().map(|(i, j)| vw[(i, j)].im).collect();
        let w_cols = (0..nn)
            .flat_map(|i| (0..nk).map(move |r| (r, i)))
            .flat_map(|(r, i)| [w[(r, i)].re, w[(r, i)].im])
            .collect();
        let beta_per_lambda = beta
            .iter()
            .zip(&lambda)
            .map(|(&b, &l)| if l == c64::new(0.0, 0.0) { l } else { b / l })
            .collect();
        let lambda_max = lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
        Ok(RegimeModal {
            regime: regime.to_vec(),
            beta_per_lambda,
            lambda_max,
            lambda,
            vw,
            vw_rows,
            vw_re,
            vw_im,
            w,
            w_cols,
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
        // ζ_r = Σ_i w_ri t_i, summed in the order of `i` for every `r` (bitwise the row-by-row
        // sums), one column of `w` at a time.
        // In blocks of eight lanes (four modes) held in registers over the whole pass.
        let nk = self.nk();
        let zeta = &mut zeta[..nk];
        let (whole, rest) = zeta.split_at_mut(nk - nk % 4);
        for (b, z4) in whole.chunks_exact_mut(4).enumerate() {
            project_block::<8>(&self.w_cols, 2 * nk, 8 * b, tmp, z4);
        }
        for (r, z) in rest.iter_mut().enumerate() {
            let at = 2 * (nk - nk % 4 + r);
            project_block::<2>(&self.w_cols, 2 * nk, at, tmp, std::slice::from_mut(z));
        }
    }

    /// `Re(Σ_j v_ij ζ_j)` of row `i` of `V_w` ([`re_dot`] of the stored conjugate row). It is
    /// used for the recorded output only, never for the motion itself.
    #[inline]
    pub fn row_dot(&self, i: usize, zeta: &[c64]) -> f64 {
        let nk = self.nk();
        re_dot(&self.vw_rows[i * nk..(i + 1) * nk], &zeta[..nk])
    }

    /// Physical state `x = Re(V_w ζ) + Re(X e^{iΩt})`.
    pub fn physical(&self, zeta: &[c64], t: f64, omega: f64, x: &mut [f64]) {
        let (sn, cs) = (omega * t).sin_cos();
        let rot = c64::new(cs, sn);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = (self.xh[i] * rot).re;
        }
        // Contiguous columns, real and imaginary parts apart (the same products in the same
        // order as through `vw`).
        let nn = x.len();
        let cols = self.vw_re.chunks_exact(nn).zip(self.vw_im.chunks_exact(nn));
        for (z, (cre, cim)) in zeta.iter().zip(cols) {
            for ((xi, &vr), &vi) in x.iter_mut().zip(cre).zip(cim) {
                *xi += vr * z.re - vi * z.im;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series branch against the closed form where both are accurate (|z| just below the
    /// switch, where `(e^z − 1)/z` loses under one digit), and against its leading terms near 0.
    /// [`RegimeModal::physical`] (columns of `V_w` split into real and imaginary parts) and
    /// [`RegimeModal::project`] (column by column of `V⁻¹`) bitwise against the sums along the
    /// matrices `vw`, `w` in the order of the former row and column loops.
    #[test]
    fn physical_and_project_are_the_sums_along_the_matrices() {
        use crate::fault::{Functional, Looseness, LoosenessModel};
        let n = 3;
        let law = Looseness {
            model: LoosenessModel::Simplified,
            kb: 4.0,
            cb: 0.04,
            kb1: 0.5,
            cb1: 0.02,
            kb2: 0.0,
            cb2: 0.0,
            clearance: f64::INFINITY,
        }
        .law("pedestal", Functional::dof(2));
        let band = |d: f64, o: f64| Mat::from_fn(n, n, |i, j| if i == j { d } else { o });
        let sys = PiecewiseSystem {
            m: Mat::from_fn(n, n, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 }),
            d: band(0.03, -0.01),
            k: band(2.0, -1.0),
            laws: vec![law],
            omega: 1.3,
            f_harmonic: vec![c64::new(0.4, 0.1), c64::new(0.0, 0.0), c64::new(-0.2, 0.0)],
            f_const: vec![0.0, 0.1, 0.0],
        };
        for regime in [[0usize], [1]] {
            let rm = RegimeModal::new(&sys, &regime).unwrap();
            let (nn, nk) = (2 * n, rm.nk());
            let t = 0.77;
            let zeta: Vec<c64> = (0..nk)
                .map(|j| c64::new(0.1 * j as f64 - 0.3, 0.05 * (j * j) as f64 + 0.01))
                .collect();
            let mut x = vec![0.0; nn];
            rm.physical(&zeta, t, sys.omega, &mut x);
            let rot = c64::new((sys.omega * t).cos(), (sys.omega * t).sin());
            for i in 0..nn {
                let mut xi = (rm.xh[i] * rot).re;
                for j in 0..nk {
                    let v = rm.vw[(i, j)];
                    xi += v.re * zeta[j].re - v.im * zeta[j].im;
                }
                assert_eq!(x[i].to_bits(), xi.to_bits(), "x[{i}]");
            }
            let (mut tmp, mut z) = (vec![0.0; nn], vec![c64::new(9.0, 9.0); nk]);
            rm.project(&x, t, sys.omega, &mut tmp, &mut z);
            for r in 0..nk {
                let mut acc = c64::new(0.0, 0.0);
                for i in 0..nn {
                    acc += rm.w[(r, i)] * (x[i] - (rm.xh[i] * rot).re);
                }
                assert_eq!(z[r], acc, "zeta[{r}]");
                assert!((z[r] - zeta[r]).norm() < 1e-12, "round trip {r}");
            }
        }
    }

    /// The eight-lane sum against the sequential one, on every length from 0 to 37 (whole
    /// chunks of four and every remainder): equal within a few ulps of `Σ |a_j| |b_j|`.
    #[test]
    fn re_dot_matches_the_sequential_sum() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in 0..38 {
            let a: Vec<c64> = (0..n).map(|_| c64::new(next(), next() * 1e3)).collect();
            let b: Vec<c64> = (0..n).map(|_| c64::new(next() * 1e-6, next())).collect();
            let (mut seq, mut size) = (0.0f64, 0.0f64);
            for (x, y) in a.iter().zip(&b) {
                seq += (x.conj() * y).re;
                size += x.norm() * y.norm();
            }
            let d = (re_dot(&a, &b) - seq).abs();
            assert!(
                d <= 4.0 * n as f64 * f64::EPSILON * size,
                "n = {n}: {d:e} vs {size:e}"
            );
        }
        assert_eq!(re_dot(&[], &[]), 0.0);
        // Several rows in one pass: bitwise the rows one by one.
        for n in [0, 3, 24, 25, 26, 27] {
            let rows: Vec<Vec<c64>> = (0..3)
                .map(|_| (0..n).map(|_| c64::new(next(), next())).collect())
                .collect();
            let b: Vec<c64> = (0..n).map(|_| c64::new(next(), next())).collect();
            let many = re_dot_many([&rows[0], &rows[1], &rows[2]], &b);
            let rows3 = [&rows[0][..], &rows[1][..], &rows[2][..]];
            let portable = re_dot_many_portable(rows3, &b);
            #[cfg(target_arch = "x86_64")]
            {
                let sse2 = re_dot_many_sse2(rows3, &b);
                assert_eq!(
                    sse2.map(f64::to_bits),
                    portable.map(f64::to_bits),
                    "n = {n}"
                );
                if std::arch::is_x86_feature_detected!("avx") {
                    // SAFETY: AVX was just detected.
                    let avx = unsafe { re_dot_many_avx(rows3, &b) };
                    assert_eq!(avx.map(f64::to_bits), portable.map(f64::to_bits), "n = {n}");
                }
            }
            for r in 0..3 {
                assert_eq!(many[r].to_bits(), re_dot(&rows[r], &b).to_bits(), "n = {n}");
                assert_eq!(many[r].to_bits(), portable[r].to_bits(), "n = {n}");
            }
        }
    }
}
