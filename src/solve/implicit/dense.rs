//! Dense matrix–vector products of the Radau stepper on a reduced model (modal matrices of a
//! few tens of rows, column-major).
//!
//! A product column by column (`out += x_j a_j`) loads and stores `out` once per column; here
//! four columns share one pass, so `out` is read and written `n/4` times and each of its
//! entries takes four multiply-adds per pass, in contiguous arrays the compiler vectorises.
//! The complex product `E₂⁻¹ w` (real and imaginary parts stored apart) reads each column of
//! both parts once for both parts of the result.
//!
//! The crate is built for the x86-64 baseline (two doubles per SSE2 register); where the CPU
//! has AVX2 the same loops run from a copy compiled for it (four doubles per register). Every
//! entry of the result takes the same operations in the same order in both (no fused
//! multiply-add is formed: Rust does not contract `a·b + c`), so the numbers are the same
//! whichever copy runs.

use faer::Mat;

/// Whether the AVX2 copies of the kernels can run here (detected once).
pub(crate) fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        static HAS: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *HAS.get_or_init(|| std::arch::is_x86_feature_detected!("avx2"))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The columns of a column-major matrix as one contiguous slice (`n·m`).
fn columns<'a>(a: &'a Mat<f64>) -> impl Fn(usize) -> &'a [f64] {
    let n = a.nrows();
    // Sliced to `n` so that the loops below index within proven bounds (and vectorise).
    move |j| &a.col(j).try_as_col_major().unwrap().as_slice()[..n]
}

/// `out += alpha · A x`.
pub(crate) fn gemv_add(a: &Mat<f64>, x: &[f64], alpha: f64, out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 (checked above).
        return unsafe { gemv_add_avx2(a, x, alpha, out) };
    }
    gemv_add_body(a, x, alpha, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn gemv_add_avx2(a: &Mat<f64>, x: &[f64], alpha: f64, out: &mut [f64]) {
    gemv_add_body(a, x, alpha, out)
}

#[inline(always)]
fn gemv_add_body(a: &Mat<f64>, x: &[f64], alpha: f64, out: &mut [f64]) {
    let (n, m) = (a.nrows(), a.ncols());
    debug_assert!(x.len() == m && out.len() == n);
    let col = columns(a);
    let out = &mut out[..n];
    let mut j = 0;
    while j + 4 <= m {
        let (c0, c1, c2, c3) = (col(j), col(j + 1), col(j + 2), col(j + 3));
        let (s0, s1, s2, s3) = (
            alpha * x[j],
            alpha * x[j + 1],
            alpha * x[j + 2],
            alpha * x[j + 3],
        );
        for i in 0..n {
            out[i] += c0[i] * s0 + c1[i] * s1 + c2[i] * s2 + c3[i] * s3;
        }
        j += 4;
    }
    for j in j..m {
        let (c, s) = (col(j), alpha * x[j]);
        for (o, cij) in out.iter_mut().zip(c) {
            *o += cij * s;
        }
    }
}

/// `y = (R + iI)(x_r + i x_i)`: `y_r = R x_r − I x_i`, `y_i = R x_i + I x_r` (overwritten).
pub(crate) fn cgemv(a: (&Mat<f64>, &Mat<f64>), x: (&[f64], &[f64]), y: (&mut [f64], &mut [f64])) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 (checked above).
        return unsafe { cgemv_avx2(a, x, y) };
    }
    cgemv_body(a, x, y)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn cgemv_avx2(a: (&Mat<f64>, &Mat<f64>), x: (&[f64], &[f64]), y: (&mut [f64], &mut [f64])) {
    cgemv_body(a, x, y)
}

#[inline(always)]
fn cgemv_body(
    (r, im): (&Mat<f64>, &Mat<f64>),
    (xr, xi): (&[f64], &[f64]),
    (yr, yi): (&mut [f64], &mut [f64]),
) {
    let (n, m) = (r.nrows(), r.ncols());
    debug_assert!(xr.len() == m && xi.len() == m && yr.len() == n && yi.len() == n);
    let (cr, ci) = (columns(r), columns(im));
    let (yr, yi) = (&mut yr[..n], &mut yi[..n]);
    yr.fill(0.0);
    yi.fill(0.0);
    let mut j = 0;
    while j + 2 <= m {
        let (r0, r1, i0, i1) = (cr(j), cr(j + 1), ci(j), ci(j + 1));
        let (a0, a1, b0, b1) = (xr[j], xr[j + 1], xi[j], xi[j + 1]);
        for k in 0..n {
            yr[k] += r0[k] * a0 + r1[k] * a1 - (i0[k] * b0 + i1[k] * b1);
            yi[k] += r0[k] * b0 + r1[k] * b1 + i0[k] * a0 + i1[k] * a1;
        }
        j += 2;
    }
    for j in j..m {
        let (rj, ij) = (cr(j), ci(j));
        for k in 0..n {
            yr[k] += rj[k] * xr[j] - ij[k] * xi[j];
            yi[k] += rj[k] * xi[j] + ij[k] * xr[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;

    fn pseudo(n: usize, m: usize, seed: u64) -> Mat<f64> {
        let mut s = seed;
        Mat::from_fn(n, m, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
    }

    /// The baseline and the AVX2 copies give the same bits.
    #[test]
    fn both_copies_agree_bitwise() {
        if !avx2() {
            return;
        }
        let (a, b) = (pseudo(24, 24, 3), pseudo(24, 24, 4));
        let x: Vec<f64> = (0..24).map(|j| (j as f64 * 0.37).sin()).collect();
        let mut o1 = vec![0.25; 24];
        let mut o2 = o1.clone();
        gemv_add_body(&a, &x, 1.5, &mut o1);
        gemv_add(&a, &x, 1.5, &mut o2);
        assert_eq!(o1, o2);
        let (mut r1, mut i1, mut r2, mut i2) =
            (vec![0.0; 24], vec![0.0; 24], vec![0.0; 24], vec![0.0; 24]);
        cgemv_body((&a, &b), (&x, &o1), (&mut r1, &mut i1));
        cgemv((&a, &b), (&x, &o1), (&mut r2, &mut i2));
        assert_eq!((r1, i1), (r2, i2));
    }

    /// Both products against the textbook sums, for every remainder of the column blocks.
    #[test]
    fn blocked_products_match_the_plain_sums() {
        for (n, m) in [(1, 1), (5, 3), (24, 24), (7, 9), (38, 38), (6, 2)] {
            let (a, b) = (pseudo(n, m, 1), pseudo(n, m, 2));
            let x: Vec<f64> = (0..m).map(|j| (j as f64 * 0.7).sin()).collect();
            let xi: Vec<f64> = (0..m).map(|j| (j as f64 * 1.3).cos()).collect();
            let mut out: Vec<f64> = (0..n).map(|i| i as f64).collect();
            gemv_add(&a, &x, -0.5, &mut out);
            let (mut yr, mut yi) = (vec![9.0; n], vec![9.0; n]);
            cgemv((&a, &b), (&x, &xi), (&mut yr, &mut yi));
            for i in 0..n {
                let want = i as f64 - 0.5 * (0..m).map(|j| a[(i, j)] * x[j]).sum::<f64>();
                assert!(
                    (out[i] - want).abs() < 1e-14 * (1.0 + want.abs()),
                    "{n}×{m}"
                );
                let z: c64 = (0..m)
                    .map(|j| c64::new(a[(i, j)], b[(i, j)]) * c64::new(x[j], xi[j]))
                    .sum();
                assert!((yr[i] - z.re).abs() < 1e-14 && (yi[i] - z.im).abs() < 1e-14);
            }
        }
    }
}
