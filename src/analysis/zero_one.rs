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
//! long records: below [`MIN_SAMPLES`] samples the result is `None`. The mean-square
//! displacement is computed by FFT autocorrelation, `O(N_C · N log N)`
//! ([`mean_square_displacement`]); records longer than [`MAX_SAMPLES`] are cut to their last
//! [`MAX_SAMPLES`] samples. Oversampled continuous-time data must not be used (the test is meant
//! for maps; once-per-revolution samples are right).
//!
//! # References
//! * G. A. Gottwald, I. Melbourne, "A new test for chaos in deterministic systems",
//!   *Proc. R. Soc. Lond. A* 460 (2004) 603–611.
//! * G. A. Gottwald, I. Melbourne, "On the implementation of the 0–1 test for chaos",
//!   *SIAM J. Appl. Dyn. Syst.* 8(1) (2009) 129–145.

use rayon::prelude::*;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// Fewest samples for the test. Gottwald & Melbourne (2009) use N ≥ 1000 and show that shorter
/// records make the median K unreliable for weakly chaotic and quasi-periodic data.
pub const MIN_SAMPLES: usize = 1000;

/// Longest record used (its last samples). The test is already decisive at 10⁴ points (K tends
/// to 0 or 1 as N grows); 2·10⁴ bounds one run's test to ~0.15 s on two cores (scaled from the
/// 3000-point benchmark, 20 ms, not measured at 2·10⁴), which bounds the cost per point of a
/// sweep.
pub const MAX_SAMPLES: usize = 20_000;

/// Number of random frequencies `c` (Gottwald & Melbourne 2009 use 100).
pub const N_C: usize = 100;

/// Seed of the splitmix64 stream that draws the `c` values.
pub const SEED: u64 = 0x0123_4567_89ab_cdef;

/// Relative spread below which the observable is taken as constant (a P1 section seen through
/// one coordinate): `max |φ − Eφ| ≤ CONSTANT_TOL · scale`, `scale` the size of the orbit the
/// samples come from ([`zero_one_test_scaled`]; [`zero_one_test`] uses `max |φ|`). Then `D_c`
/// is round-off, its correlation with `n` is meaningless (on the seed rig's P1 orbit at
/// 1680 r/min the spread is 5·10⁻¹² of the orbit and gave K = −0.54), and `K = 0` is returned.
/// 10⁻⁹ is the noise floor of the exact propagator's period map (`docs/validation.md`).
pub const CONSTANT_TOL: f64 = 1e-9;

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

/// Run the 0–1 test on `phi`, judging "constant" against `max |φ|` (use
/// [`zero_one_test_scaled`] with the orbit size when the samples are one coordinate of an
/// orbit: a coordinate near 0 makes `max |φ|` meaningless). `None` when there are fewer than
/// [`MIN_SAMPLES`] samples or a sample is not finite.
pub fn zero_one_test(phi: &[f64]) -> Option<ZeroOne> {
    let scale = phi.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    zero_one_test_scaled(phi, scale)
}

/// [`zero_one_test`] with the observable taken as constant when its spread is at most
/// [`CONSTANT_TOL`]` · scale` (`scale`: the size of the orbit, e.g. the peak-to-peak amplitude
/// of the motion the samples come from).
pub fn zero_one_test_scaled(phi: &[f64], scale: f64) -> Option<ZeroOne> {
    if phi.len() < MIN_SAMPLES || phi.iter().any(|x| !x.is_finite()) || !scale.is_finite() {
        return None;
    }
    let phi = &phi[phi.len().saturating_sub(MAX_SAMPLES)..];
    let n = phi.len();
    let n_cut = n / 10;
    let mean = phi.iter().sum::<f64>() / n as f64;
    let dev = phi.iter().map(|x| (x - mean).abs()).fold(0.0_f64, f64::max);
    if dev <= CONSTANT_TOL * scale.abs().max(f64::MIN_POSITIVE) {
        return Some(ZeroOne {
            k: 0.0,
            k_quartiles: (0.0, 0.0),
            n_samples: n,
            n_cut,
            constant: true,
        });
    }
    let cs = frequencies();
    let plans = Plans::new(n);
    let mut kc: Vec<f64> = cs
        .par_iter()
        .map_init(
            || (Scratch::new(&plans, n), vec![0.0; n_cut]),
            |(scratch, m), &c| {
                mean_square_displacement_into(phi, c, &plans, scratch, m);
                k_of_msd(m, mean, c)
            },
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

/// FFT plans for records of `n` samples (correlations zero-padded to a power of two ≥ 2n).
struct Plans {
    n: usize,
    fwd: Arc<dyn RealToComplex<f64>>,
    inv: Arc<dyn ComplexToReal<f64>>,
}

impl Plans {
    fn new(n: usize) -> Self {
        let len = (2 * n).next_power_of_two();
        let mut planner = RealFftPlanner::<f64>::new();
        Self {
            n,
            fwd: planner.plan_fft_forward(len),
            inv: planner.plan_fft_inverse(len),
        }
    }
}

/// Per-thread buffers: nothing is allocated per frequency.
struct Scratch {
    p: Vec<f64>,
    q: Vec<f64>,
    sq: Vec<f64>,
    pad: Vec<f64>,
    spec: Vec<Complex<f64>>,
    corr: Vec<f64>,
    cross: Vec<f64>,
    fwd_scratch: Vec<Complex<f64>>,
    inv_scratch: Vec<Complex<f64>>,
}

impl Scratch {
    fn new(plans: &Plans, n: usize) -> Self {
        Self {
            p: vec![0.0; n],
            q: vec![0.0; n],
            sq: vec![0.0; n + 1],
            pad: plans.fwd.make_input_vec(),
            spec: plans.fwd.make_output_vec(),
            corr: plans.inv.make_output_vec(),
            cross: vec![0.0; n],
            fwd_scratch: plans.fwd.make_scratch_vec(),
            inv_scratch: plans.inv.make_scratch_vec(),
        }
    }

    /// Adds the autocorrelation `Σ_j x_j x_{j+lag}` of `x` (for lags 0..out.len()) to `out`.
    fn add_autocorrelation(&mut self, plans: &Plans, which_q: bool) {
        let x = if which_q { &self.q } else { &self.p };
        self.pad[..x.len()].copy_from_slice(x);
        self.pad[x.len()..].iter_mut().for_each(|v| *v = 0.0);
        plans
            .fwd
            .process_with_scratch(&mut self.pad, &mut self.spec, &mut self.fwd_scratch)
            .expect("buffer sizes from the plan");
        for z in self.spec.iter_mut() {
            *z = Complex::new(z.norm_sqr(), 0.0);
        }
        plans
            .inv
            .process_with_scratch(&mut self.spec, &mut self.corr, &mut self.inv_scratch)
            .expect("buffer sizes from the plan");
        let scale = 1.0 / self.corr.len() as f64;
        for (o, &r) in self.cross.iter_mut().zip(&self.corr) {
            *o += r * scale;
        }
    }
}

/// The mean-square displacement `M_c(n)`, `n = 1..=n_cut`, of the translation variables of
/// `phi` (module documentation), before the regularisation. Computed in O(N log N) from
/// `Σ_j |z_{j+n} − z_j|² = Σ_{j≥n} |z_j|² + Σ_{j<N−n} |z_j|² − 2 Re Σ_j z̄_j z_{j+n}`
/// (`z = p + iq`), the last sum by zero-padded FFT autocorrelation; tested against the direct
/// O(N · n_cut) sum.
pub fn mean_square_displacement(phi: &[f64], c: f64, n_cut: usize) -> Vec<f64> {
    let n = phi.len();
    assert!(n_cut < n, "n_cut must be below the record length");
    let plans = Plans::new(n);
    let mut scratch = Scratch::new(&plans, n);
    let mut out = vec![0.0; n_cut];
    mean_square_displacement_into(phi, c, &plans, &mut scratch, &mut out);
    out
}

fn mean_square_displacement_into(
    phi: &[f64],
    c: f64,
    plans: &Plans,
    s: &mut Scratch,
    out: &mut [f64],
) {
    let n = plans.n;
    debug_assert_eq!(phi.len(), n);
    // p_c(j), q_c(j) for j = 1..N stored at index j − 1; angles by direct evaluation (no drift
    // of a rotation recurrence over 10⁴ steps).
    let (mut pa, mut qa) = (0.0, 0.0);
    s.sq[0] = 0.0;
    for (j, &x) in phi.iter().enumerate() {
        let (sn, co) = ((j + 1) as f64 * c).sin_cos();
        pa += x * co;
        qa += x * sn;
        s.p[j] = pa;
        s.q[j] = qa;
        s.sq[j + 1] = s.sq[j] + pa * pa + qa * qa;
    }
    s.cross.iter_mut().for_each(|v| *v = 0.0);
    s.add_autocorrelation(plans, false);
    s.add_autocorrelation(plans, true);
    let total = s.sq[n];
    for (i, m) in out.iter_mut().enumerate() {
        let lag = i + 1;
        let sum = (total - s.sq[lag]) + s.sq[n - lag] - 2.0 * s.cross[lag];
        *m = sum.max(0.0) / (n - lag) as f64;
    }
}

/// `K_c` from `M_c(1..=n_cut)`: subtract the oscillatory term, correlate with the lag.
fn k_of_msd(m: &mut [f64], mean: f64, c: f64) -> f64 {
    let one_minus_cos_c = 1.0 - c.cos();
    for (i, d) in m.iter_mut().enumerate() {
        let lag = (i + 1) as f64;
        *d -= mean * mean * (1.0 - (lag * c).cos()) / one_minus_cos_c;
    }
    correlation_with_index(m)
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
