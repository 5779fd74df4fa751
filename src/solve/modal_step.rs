//! The exact step of one modal coordinate, `ζ̇ = λζ + β`:
//!
//! ```text
//! ζ(t + h) = e^{λh} ζ(t) + h φ₁(λh) β,   φ₁(z) = (e^z − 1)/z = Σ_k z^k/(k+1)!,
//! ```
//!
//! the kernel of the exact propagator ([`super::modal`], [`super::exact`]): `φ₁` by its series
//! near 0 (finite for `λ = 0`, accurate where `e^z − 1` cancels), the particular part through
//! the stored `β/λ` elsewhere, and a short step that needs no exponential.

use faer::c64;

/// `e^z = e^{Re z} (cos Im z + i sin Im z)`, the formula of `z.exp()` with the cosine and the
/// sine from one `sin_cos`.
#[inline]
pub(crate) fn cexp(z: c64) -> c64 {
    let (sn, cs) = z.im.sin_cos();
    let r = z.re.exp();
    c64::new(r * cs, r * sn)
}

/// The step of one mode over `h`: `(e^{λh}, h φ₁(λh) β)`. Off the series' disc the particular
/// part is formed as `(e^{λh} − 1) · β/λ` from the mode's stored `β/λ` (`bpl`): the same value
/// as `φ₁(λh) h β` to round-off, without a complex division per mode and step.
#[inline]
pub(crate) fn step_terms(lambda: c64, beta: c64, bpl: c64, h: f64) -> (c64, c64) {
    let z = lambda * h;
    let e = cexp(z);
    let p = if z.norm_sqr() < 0.0625 {
        phi1(z) * h * beta
    } else {
        (e - c64::new(1.0, 0.0)) * bpl
    };
    (e, p)
}

/// Largest `|λ δ|` of [`advance_short`].
pub(crate) const SHORT_REACH: f64 = 1.0 / 32.0;

/// Move modal coordinates `z` (eigenvalues `lambda`, loads `beta`) on by a short time `δ`, `|δ| max_j |λ_j| ≤`
/// [`SHORT_REACH`]: `ζ ← ζ + δ φ₁(λδ) (λζ + β)`, the exact step `e^{λδ}ζ + δ φ₁(λδ) β`
/// rearranged, with `φ₁` by its first eight terms (the first one left out is at most
/// `(1/32)⁸/9! ≈ 2.4e-18` relative). No exponential: the event refinement's corrections
/// after its first evaluation are this short (|λ δ| ≤ 1.3e-3 on the seed rig, whose fastest
/// reduced mode is at 8e5 rad/s).
pub(crate) fn advance_short(lambda: &[c64], beta: &[c64], z: &mut [c64], delta: f64) {
    for ((z, &lam), &beta) in z.iter_mut().zip(lambda).zip(beta) {
        let w = lam * delta;
        let mut phi = c64::new(PHI1_SERIES[7], 0.0);
        for &ck in PHI1_SERIES[..7].iter().rev() {
            phi = phi * w + ck;
        }
        *z += phi * delta * (lam * *z + beta);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// xorshift values in [−½, ½).
    fn uniform(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    #[test]
    fn phi1_series_matches_the_closed_form_at_the_branch_switch() {
        for k in 0..64 {
            let a = std::f64::consts::TAU * k as f64 / 64.0;
            let z = c64::new(0.2499 * a.cos(), 0.2499 * a.sin());
            let closed = (z.exp() - c64::new(1.0, 0.0)) / z;
            let rel = (phi1(z) - closed).norm() / closed.norm();
            assert!(rel < 1e-15, "z = {z}: series vs closed form {rel:e}");
        }
        let z = c64::new(-1e-9, 3e-9);
        let lead = c64::new(1.0, 0.0) + z * 0.5 + z * z / 6.0;
        assert!((phi1(z) - lead).norm() < 1e-17);
        assert_eq!(phi1(c64::new(0.0, 0.0)), c64::new(1.0, 0.0));
    }

    /// `cexp` is `z.exp()` to an ulp or two (the same formula; only the libm entry differs).
    #[test]
    fn cexp_is_the_complex_exponential() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..2000 {
            let z = c64::new(40.0 * uniform(&mut seed), 400.0 * uniform(&mut seed));
            let (a, b) = (cexp(z), z.exp());
            assert!(
                (a - b).norm() <= 4.0 * f64::EPSILON * b.norm(),
                "z = {z}: {a} vs {b}"
            );
        }
    }

    /// `step_terms` against `(e^z, φ₁(z) h β)` on both sides of the series' disc.
    #[test]
    fn step_terms_are_the_exact_step() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..2000 {
            let lam = c64::new(-50.0 * (uniform(&mut seed) + 0.5), 3e4 * uniform(&mut seed));
            let beta = c64::new(uniform(&mut seed), uniform(&mut seed));
            let h = 1e-4 * (uniform(&mut seed) + 0.5) * 10f64.powi((seed % 4) as i32 - 2);
            let (e, p) = step_terms(lam, beta, beta / lam, h);
            let z = lam * h;
            let want = phi1(z) * h * beta;
            assert!((e - z.exp()).norm() <= 4.0 * f64::EPSILON * e.norm());
            assert!(
                (p - want).norm() <= 1e-14 * want.norm(),
                "z = {z}: {p} vs {want}"
            );
        }
        // λ = 0: the drift h β, exactly.
        let beta = c64::new(0.3, -0.7);
        let zero = c64::new(0.0, 0.0);
        assert_eq!(
            step_terms(zero, beta, zero, 2e-3),
            (c64::new(1.0, 0.0), beta * 2e-3)
        );
    }

    /// The short step against the exact one over its whole reach, for slow and fast modes.
    #[test]
    fn advance_short_is_the_exact_step_within_its_reach() {
        let mut seed = 0x6a09_e667_f3bc_c909u64;
        let lambda: Vec<c64> = (0..24)
            .map(|j| c64::new(-30.0 * (j + 1) as f64, 3.3e4 * j as f64 * j as f64))
            .collect();
        let lmax = lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let beta: Vec<c64> = (0..24)
            .map(|_| c64::new(uniform(&mut seed), uniform(&mut seed)))
            .collect();
        let z0: Vec<c64> = (0..24)
            .map(|_| c64::new(uniform(&mut seed), uniform(&mut seed)))
            .collect();
        for f in [1e-9, 1e-5, 1e-3, 0.3, 1.0] {
            for sign in [1.0, -1.0] {
                let delta = sign * f * SHORT_REACH / lmax;
                let mut z = z0.clone();
                advance_short(&lambda, &beta, &mut z, delta);
                for j in 0..24 {
                    let w = lambda[j] * delta;
                    let want = w.exp() * z0[j] + phi1(w) * delta * beta[j];
                    let err = (z[j] - want).norm() / (z0[j].norm() + (delta * beta[j]).norm());
                    assert!(err < 4e-16, "|λδ| = {:e}: error {err:e}", w.norm());
                }
            }
        }
    }
}
