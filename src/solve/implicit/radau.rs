//! Radau IIA (3 stages, order 5) coefficients, their eigen-decomposition, the embedded error
//! estimator and the quintic Hermite dense output.
//!
//! Radau IIA is the collocation method at the zeros of `P_3 − P_2` shifted to `[0, 1]`,
//! `c = ((4 − √6)/10, (4 + √6)/10, 1)`; it is L-stable, stiffly accurate (`b` = last row of `A`)
//! and of order 5 (Hairer & Wanner, *Solving ODEs II*, §IV.5, Table 5.6). Its matrix `A` has one
//! real eigenvalue and a complex pair; `A = T Λ T⁻¹` turns the coupled 3n stage system of a
//! linear(ised) second-order system into one real and one complex n×n system (see
//! [`super::stepper`]). The embedded estimate is the one of RADAU5 (§IV.8): an order-3 method
//! `ŷ = y₀ + h(γ₀ f(y₀) + Σ b̂_i F_i)` with `γ₀` the real eigenvalue of `A`, filtered by
//! `(I − hγ₀J)⁻¹` so that it stays bounded on stiff components.

use faer::{c64, Mat};

/// The tableau and the quantities derived from it.
#[derive(Debug, Clone)]
pub struct Tableau {
    pub c: [f64; 3],
    pub a: [[f64; 3]; 3],
    /// `A²` (displacement stages: `U_i = u + h c_i v + h² Σ (A²)_ij A_j`).
    pub a2: [[f64; 3]; 3],
    /// Real eigenvalue of `A` and the complex one with positive imaginary part.
    pub lambda_re: f64,
    pub lambda_c: c64,
    /// `T` (columns: real eigenvector, complex eigenvector; the third is the conjugate).
    pub t: [[c64; 3]; 3],
    /// `T⁻¹`.
    pub tinv: [[c64; 3]; 3],
    /// `b − b̂` of the embedded order-3 method (γ₀ = `lambda_re` on `f(y₀)`).
    pub e: [f64; 3],
}

impl Tableau {
    pub fn radau_iia5() -> Self {
        let s6 = 6f64.sqrt();
        let c = [(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0];
        let a = [
            [
                (88.0 - 7.0 * s6) / 360.0,
                (296.0 - 169.0 * s6) / 1800.0,
                (-2.0 + 3.0 * s6) / 225.0,
            ],
            [
                (296.0 + 169.0 * s6) / 1800.0,
                (88.0 + 7.0 * s6) / 360.0,
                (-2.0 - 3.0 * s6) / 225.0,
            ],
            [(16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0],
        ];
        let mut a2 = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                a2[i][j] = (0..3).map(|l| a[i][l] * a[l][j]).sum();
            }
        }
        let am = Mat::<f64>::from_fn(3, 3, |i, j| a[i][j]);
        let eig = am.eigen().expect("3×3 eigen-decomposition");
        let s = eig.S().column_vector();
        let u = eig.U();
        let ire = (0..3)
            .min_by(|&i, &j| s[i].im.abs().total_cmp(&s[j].im.abs()))
            .unwrap();
        let ic = (0..3).find(|&i| s[i].im > 0.0).expect("a complex pair");
        // Real eigenvector made real (scale by the conjugate phase of its largest entry).
        let big = (0..3)
            .max_by(|&i, &j| u[(i, ire)].norm().total_cmp(&u[(j, ire)].norm()))
            .unwrap();
        let ph = u[(big, ire)].conj() / u[(big, ire)].norm();
        let mut t = [[c64::new(0.0, 0.0); 3]; 3];
        for i in 0..3 {
            t[i][0] = c64::new((u[(i, ire)] * ph).re, 0.0);
            t[i][1] = u[(i, ic)];
            t[i][2] = u[(i, ic)].conj();
        }
        let tm = Mat::<c64>::from_fn(3, 3, |i, j| t[i][j]);
        let ti = {
            use faer::linalg::solvers::DenseSolveCore;
            tm.full_piv_lu().inverse()
        };
        let mut tinv = [[c64::new(0.0, 0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                tinv[i][j] = ti[(i, j)];
            }
        }
        let lambda_re = s[ire].re;
        // b̂ from Σ b̂ = 1 − γ₀, Σ b̂ c = 1/2, Σ b̂ c² = 1/3 (order 3; the stage order is 3, so
        // the quadrature conditions suffice).
        let v = Mat::<f64>::from_fn(3, 3, |i, j| c[j].powi(i as i32));
        let rhs = Mat::<f64>::from_fn(3, 1, |i, _| [1.0 - lambda_re, 0.5, 1.0 / 3.0][i]);
        let bh = {
            use faer::linalg::solvers::Solve;
            v.full_piv_lu().solve(&rhs)
        };
        let e = [
            a[2][0] - bh[(0, 0)],
            a[2][1] - bh[(1, 0)],
            a[2][2] - bh[(2, 0)],
        ];
        Tableau {
            c,
            a,
            a2,
            lambda_re,
            lambda_c: s[ic],
            t,
            tinv,
            e,
        }
    }
}

/// Quintic Hermite basis at `θ ∈ [0, 1]` and its θ-derivative: the interpolant
/// `p(θ) = H₀u₀ + H₁hv₀ + H₂h²a₀ + H₃u₁ + H₄hv₁ + H₅h²a₁` matches value, first and second
/// derivative at both ends (error `h⁶ u⁽⁶⁾ θ³(1−θ)³/720`).
pub fn hermite5(th: f64) -> ([f64; 6], [f64; 6]) {
    let t2 = th * th;
    let t3 = t2 * th;
    let t4 = t3 * th;
    let t5 = t4 * th;
    let h = [
        1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
        th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
        0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5),
        10.0 * t3 - 15.0 * t4 + 6.0 * t5,
        -4.0 * t3 + 7.0 * t4 - 3.0 * t5,
        0.5 * (t3 - 2.0 * t4 + t5),
    ];
    let d = [
        -30.0 * t2 + 60.0 * t3 - 30.0 * t4,
        1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4,
        0.5 * (2.0 * th - 9.0 * t2 + 12.0 * t3 - 5.0 * t4),
        30.0 * t2 - 60.0 * t3 + 30.0 * t4,
        -12.0 * t2 + 28.0 * t3 - 15.0 * t4,
        0.5 * (3.0 * t2 - 8.0 * t3 + 5.0 * t4),
    ];
    (h, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Collocation conditions `Σ_j a_ij c_j^{k−1} = c_i^k / k` (k = 1..3, stage order 3),
    /// quadrature `Σ b_i c_i^{k−1} = 1/k` (k = 1..5, order 5), `A T = T Λ`, and the embedded
    /// method's order-3 conditions.
    #[test]
    fn radau_iia_order_conditions() {
        let tb = Tableau::radau_iia5();
        for i in 0..3 {
            for k in 1..=3 {
                let l: f64 = (0..3).map(|j| tb.a[i][j] * tb.c[j].powi(k - 1)).sum();
                assert!(
                    (l - tb.c[i].powi(k) / k as f64).abs() < 1e-15,
                    "C({k}) row {i}"
                );
            }
        }
        for k in 1..=5 {
            let q: f64 = (0..3).map(|i| tb.a[2][i] * tb.c[i].powi(k - 1)).sum();
            assert!((q - 1.0 / k as f64).abs() < 1e-15, "B({k}): {q}");
        }
        let q6: f64 = (0..3).map(|i| tb.a[2][i] * tb.c[i].powi(5)).sum();
        assert!((q6 - 1.0 / 6.0).abs() > 1e-4, "order is exactly 5");
        let lam = [
            tb.lambda_c.conj() * 0.0 + tb.lambda_re,
            tb.lambda_c,
            tb.lambda_c.conj(),
        ];
        for i in 0..3 {
            for j in 0..3 {
                let at: c64 = (0..3).map(|l| tb.t[l][j] * tb.a[i][l]).sum();
                assert!((at - tb.t[i][j] * lam[j]).norm() < 1e-14);
                let id: c64 = (0..3).map(|l| tb.tinv[i][l] * tb.t[l][j]).sum();
                assert!((id - c64::new((i == j) as u8 as f64, 0.0)).norm() < 1e-13);
            }
        }
        // ŷ: γ₀ + Σ b̂ = 1, Σ b̂ c = 1/2, Σ b̂ c² = 1/3, with b̂ = b − e.
        for k in 0..3 {
            let s: f64 = (0..3)
                .map(|i| (tb.a[2][i] - tb.e[i]) * tb.c[i].powi(k))
                .sum();
            let want = [1.0 - tb.lambda_re, 0.5, 1.0 / 3.0][k as usize];
            assert!((s - want).abs() < 1e-14);
        }
        // The real eigenvalue of A is 1/3.6378… (RADAU5's γ).
        assert!((1.0 / tb.lambda_re - 3.637_834_252_744_496).abs() < 1e-12);
    }

    /// The quintic Hermite interpolant reproduces a quintic exactly.
    #[test]
    fn hermite5_is_exact_for_quintics() {
        let p =
            |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t.powi(3) - t.powi(4) + 0.7 * t.powi(5);
        let dp = |t: f64| -2.0 + t + 9.0 * t * t - 4.0 * t.powi(3) + 3.5 * t.powi(4);
        let ddp = |t: f64| 1.0 + 18.0 * t - 12.0 * t * t + 14.0 * t.powi(3);
        let (t0, h) = (0.3, 0.8);
        let data = [
            p(t0),
            h * dp(t0),
            h * h * ddp(t0),
            p(t0 + h),
            h * dp(t0 + h),
            h * h * ddp(t0 + h),
        ];
        for k in 0..=10 {
            let th = k as f64 / 10.0;
            let (b, d) = hermite5(th);
            let v: f64 = b.iter().zip(&data).map(|(b, x)| b * x).sum();
            let dv: f64 = d.iter().zip(&data).map(|(b, x)| b * x).sum::<f64>() / h;
            assert!((v - p(t0 + th * h)).abs() < 1e-13);
            assert!((dv - dp(t0 + th * h)).abs() < 1e-12);
        }
    }
}
