//! The 0–1 test for chaos (Gottwald & Melbourne), correlation method.
//!
//! For a scalar observable `φ(j)`, `j = 1..N` (here: one coordinate of the once-per-revolution
//! samples) and a frequency `c ∈ (0, π)`, the translation variables
//!
//! ```text
//! p_c(n) = Σ_{j=1}^{n} φ(j) cos(j c),     q_c(n) = Σ_{j=1}^{n} φ(j) sin(j c)
//! ```
//!
//! are bounded for regular (periodic or quasi-periodic) dynamics and behave like a Brownian
//! motion for chaotic dynamics. Their mean-square displacement, for `n = 1..n_cut`,
//! `n_cut = N / 10`,
//!
//! ```text
//! M_c(n) = 1/(N−n) Σ_{j=1}^{N−n} [ (p_c(j+n) − p_c(j))² + (q_c(j+n) − q_c(j))² ]
//! ```
//!
//! is regularised by subtracting the oscillatory term, which is bounded but can dominate at
//! finite `N` (Gottwald & Melbourne 2009, Eq. 3.6):
//!
//! ```text
//! D_c(n) = M_c(n) − (E φ)² (1 − cos n c) / (1 − cos c),       E φ = (1/N) Σ φ(j),
//! ```
//!
//! and `K_c = corr(ξ, Δ)` is the correlation coefficient of `ξ = (1, …, n_cut)` with
//! `Δ = (D_c(1), …, D_c(n_cut))`. `K = median_c K_c` over [`N_C`] frequencies drawn uniformly in
//! `(π/5, 4π/5)` (away from the resonances at `c = 0, π`), from a fixed-seed splitmix64 stream so
//! the result is deterministic. `K ≈ 0` for regular, `K ≈ 1` for chaotic dynamics. Resonant `c`
//! (`c` near `2π·m/n` for a period-`n` or a frequency of a quasi-periodic motion) give `K_c ≈ 1`
//! for regular dynamics too; the median removes them.
//!
//! Limits: the test **cannot tell periodic from quasi-periodic** motion (both give 0). It needs
//! long records: below [`MIN_SAMPLES`] samples the result is `None`. The cost is
//! `O(N_C · N · N/10)`; records longer than [`MAX_SAMPLES`] are cut to their last
//! [`MAX_SAMPLES`] samples. Oversampled continuous-time data must not be used (the test is meant
//! for maps; once-per-revolution samples are right).
//!
//! # References
//! * G. A. Gottwald, I. Melbourne, "A new test for chaos in deterministic systems",
//!   *Proc. R. Soc. Lond. A* 460 (2004) 603–611.
//! * G. A. Gottwald, I. Melbourne, "On the implementation of the 0–1 test for chaos",
//!   *SIAM J. Appl. Dyn. Syst.* 8(1) (2009) 129–145.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Fewest samples for the test. Gottwald & Melbourne (2009) use N ≥ 1000 and show that shorter
/// records make the median K unreliable for weakly chaotic and quasi-periodic data.
pub const MIN_SAMPLES: usize = 1000;

/// Longest record used (its last samples); caps the O(N²) cost at ~10⁸ operations per `c`.
pub const MAX_SAMPLES: usize = 10_000;

/// Number of random frequencies `c` (Gottwald & Melbourne 2009 use 100).
pub const N_C: usize = 100;

/// Seed of the splitmix64 stream that draws the `c` values.
pub const SEED: u64 = 0x0123_4567_89ab_cdef;

/// Relative spread below which the observable is taken as constant (a P1 section seen through
/// one coordinate): `max |φ − Eφ| ≤ CONSTANT_TOL · max(|Eφ|, min positive)`. Then `D_c ≡ 0` up to
/// round-off, its correlation with `n` is meaningless, and `K = 0` is returned.
pub const CONSTANT_TOL: f64 = 1e-12;

/// The splitmix64 generator (Steele, Lea & Flood 2014): tiny, fast, and good enough to pick
/// test frequencies deterministically.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Result of the 0–1 test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZeroOne {
    /// Median of `K_c` over the frequencies.
    pub k: f64,
    /// First and third quartiles of `K_c` (spread of the evidence).
    pub k_quartiles: (f64, f64),
    /// Samples used.
    pub n_samples: usize,
    /// `n_cut` (largest lag).
    pub n_cut: usize,
    /// The observable was constant (K set to 0 without computing).
    pub constant: bool,
}

/// The `c` values used: [`N_C`] draws uniform in (π/5, 4π/5) from splitmix64([`SEED`]).
pub fn frequencies() -> Vec<f64> {
    let mut rng = SplitMix64::new(SEED);
    (0..N_C)
        .map(|_| PI / 5.0 + 0.6 * PI * rng.next_f64())
        .collect()
}

/// Run the 0–1 test on `phi`. `None` when there are fewer than [`MIN_SAMPLES`] samples or a
/// sample is not finite.
pub fn zero_one_test(phi: &[f64]) -> Option<ZeroOne> {
    if phi.len() < MIN_SAMPLES || phi.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let phi = &phi[phi.len().saturating_sub(MAX_SAMPLES)..];
    let n = phi.len();
    let n_cut = n / 10;
    let mean = phi.iter().sum::<f64>() / n as f64;
    let dev = phi.iter().map(|x| (x - mean).abs()).fold(0.0_f64, f64::max);
    if dev <= CONSTANT_TOL * mean.abs().max(f64::MIN_POSITIVE) {
        return Some(ZeroOne {
            k: 0.0,
            k_quartiles: (0.0, 0.0),
            n_samples: n,
            n_cut,
            constant: true,
        });
    }
    let cs = frequencies();
    let mut kc: Vec<f64> = cs
        .par_iter()
        .map_init(
            || (vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n_cut]),
            |(p, q, d), &c| k_of_c(phi, mean, c, n_cut, p, q, d),
        )
        .collect();
    kc.sort_by(f64::total_cmp);
    let q = |f: f64| kc[((kc.len() - 1) as f64 * f).round() as usize];
    Some(ZeroOne {
        k: median(&kc),
        k_quartiles: (q(0.25), q(0.75)),
        n_samples: n,
        n_cut,
        constant: false,
    })
}

fn median(sorted: &[f64]) -> f64 {
    let m = sorted.len();
    if m % 2 == 1 {
        sorted[m / 2]
    } else {
        0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
    }
}

/// `K_c` for one frequency, with caller-provided buffers (`p`, `q`: N+1, `d`: n_cut).
fn k_of_c(
    phi: &[f64],
    mean: f64,
    c: f64,
    n_cut: usize,
    p: &mut [f64],
    q: &mut [f64],
    d: &mut [f64],
) -> f64 {
    let n = phi.len();
    // p[j], q[j] = sums up to j (p[0] = 0); angles by direct evaluation (no drift of a rotation
    // recurrence over 10⁴ steps).
    p[0] = 0.0;
    q[0] = 0.0;
    for j in 1..=n {
        let (s, co) = (j as f64 * c).sin_cos();
        p[j] = p[j - 1] + phi[j - 1] * co;
        q[j] = q[j - 1] + phi[j - 1] * s;
    }
    let one_minus_cos_c = 1.0 - c.cos();
    for lag in 1..=n_cut {
        let mut acc = 0.0;
        for j in 1..=n - lag {
            let dp = p[j + lag] - p[j];
            let dq = q[j + lag] - q[j];
            acc += dp * dp + dq * dq;
        }
        let m = acc / (n - lag) as f64;
        let v_osc = mean * mean * (1.0 - (lag as f64 * c).cos()) / one_minus_cos_c;
        d[lag - 1] = m - v_osc;
    }
    correlation_with_index(d)
}

/// Pearson correlation of `d` with `(1, 2, …, len)`; 0 when `d` has no variance.
fn correlation_with_index(d: &[f64]) -> f64 {
    let m = d.len() as f64;
    let xm = (m + 1.0) / 2.0;
    let dm = d.iter().sum::<f64>() / m;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, &y) in d.iter().enumerate() {
        let x = (i + 1) as f64 - xm;
        let y = y - dm;
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
    }
    if syy <= 0.0 || sxx <= 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}
