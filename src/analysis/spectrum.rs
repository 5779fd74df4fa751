//! One-sided amplitude spectrum of a steady-state signal, on a frequency axis in **orders** of
//! running speed (1X = once per revolution).
//!
//! # Sampling and axis
//! The signal holds `N = samples_per_rev · n_revs` samples taken at equal shaft angles, over an
//! integer number `n_revs` of revolutions. Bin `k` (`0 ≤ k ≤ N/2`) sits at order
//!
//! ```text
//! order_k = k / n_revs          resolution Δ = 1 / n_revs (in orders)
//! ```
//!
//! and the highest order shown is the Nyquist order `samples_per_rev / 2`.
//!
//! # Normalisation
//! With the window `w_n` (all ones for [`Window::Rectangular`]) and the mean `x̄` removed first,
//!
//! ```text
//! X_k = Σ_{n=0}^{N-1} w_n (x_n − x̄) e^{−2πi k n / N}
//! A_k = 2 |X_k| / Σ w_n        (0 < k < N/2),       A_{N/2} = |X_{N/2}| / Σ w_n,
//! φ_k = arg X_k
//! ```
//!
//! so that `x_n = A cos(2π·order·θ_n + φ)` with `θ_n = n / samples_per_rev` (revolutions from the
//! first sample) and `order = k / n_revs` gives a line of height exactly `A` and phase exactly `φ`
//! at bin `k`. Dividing by the window sum `Σ w_n` is the coherent-gain (amplitude) correction: for
//! the periodic Hann window `Σ w_n = N/2`. The mean `x̄` is not part of the spectrum
//! (`amplitude[0] = 0`); it is reported in [`Spectrum::mean`] (a static offset such as gravity sag
//! is usually much larger than the lines and would hide them).
//!
//! # Window and leakage
//! * [`Window::Rectangular`] (the default): over an integer number of revolutions, every line at an
//!   order `j / n_revs` falls exactly on a bin and there is **no leakage**. A period-`n` motion has
//!   its lines at orders `j / n`; they are on bins if and only if **`n` divides `n_revs`**. Use
//!   [`revs_for_periods`] to choose `n_revs` (e.g. 240 = lcm(2, 3, 4, 5, 6, 8, 10, 12, 15, 16)
//!   puts every line of P1, P2, P3, P4, P5, P6, P8, P10, P12, P15, P16 on a bin). A line *off* the
//!   bins (quasi-periodic motion, or a period not dividing `n_revs`) leaks into all bins with the
//!   Dirichlet kernel: the peak reads low by up to 36 % (3.9 dB scalloping, line halfway between
//!   two bins) and side lobes decay only as 1/distance.
//! * [`Window::Hann`] (periodic Hann, `w_n = ½(1 − cos 2πn/N)`): an on-bin line also appears at
//!   half height in its two neighbour bins (the peak bin itself is exact after the coherent-gain
//!   correction); an off-bin line reads low by at most 15 % (1.4 dB) and side lobes decay as
//!   1/distance³. Prefer it for quasi-periodic and chaotic records; lines closer than two bins
//!   merge.
//!
//! # References
//! * F. J. Harris, "On the use of windows for harmonic analysis with the discrete Fourier
//!   transform", *Proc. IEEE* 66(1), 1978, 51–83 (coherent gain, scalloping loss).
//! * The DFT sign and scaling conventions follow RustFFT (unnormalised forward transform).

use crate::error::{Error, Result};
use rayon::prelude::*;
use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Default relative threshold for [`Spectrum::peaks`]: a line is significant when its amplitude
/// is at least this fraction of the largest line. 1 % (−40 dB) keeps the small sub-harmonics the
/// seed reports (its 1X/10 line is "small") while staying far above the round-off floor (~1e-13
/// relative) of an exactly periodic record.
pub const DEFAULT_PEAK_THRESHOLD: f64 = 0.01;

/// Window applied before the transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// No window: exact for periodic motion whose period divides the record.
    #[default]
    Rectangular,
    /// Periodic Hann window with coherent-gain correction.
    Hann,
}

impl Window {
    /// The window value at sample `n` of `len`.
    fn value(self, n: usize, len: usize) -> f64 {
        match self {
            Window::Rectangular => 1.0,
            Window::Hann => {
                0.5 * (1.0 - (2.0 * std::f64::consts::PI * n as f64 / len as f64).cos())
            }
        }
    }
}

/// A significant spectral line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Frequency in orders of running speed (bin / n_revs).
    pub order: f64,
    /// One-sided amplitude (same unit as the signal).
    pub amplitude: f64,
    /// Phase φ (rad) of `A cos(2π·order·θ + φ)`, θ in revolutions from the first sample.
    pub phase: f64,
    /// The bin index.
    pub bin: usize,
}

/// One-sided amplitude spectrum on an order axis. See the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Samples per revolution of the input.
    pub samples_per_rev: usize,
    /// Number of revolutions in the record (resolution = 1 / n_revs orders).
    pub n_revs: usize,
    /// The window used.
    pub window: Window,
    /// Mean of the signal (removed before the transform).
    pub mean: f64,
    /// One-sided amplitudes, bins `0..=N/2`; `amplitude[0] = 0` (mean removed).
    pub amplitude: Vec<f64>,
    /// The complex amplitudes `A_k e^{iφ_k}` of the same bins (the transform scaled in place):
    /// phases are formed from them on demand ([`Self::phase`]), since most records need a few
    /// (an `atan2` per bin was a tenth of a 1000-revolution `simulate`'s analyses).
    coefficients: Vec<Complex<f64>>,
}

impl Spectrum {
    /// The phase `φ_k` (rad) of bin `k` (0 for bin 0).
    pub fn phase(&self, k: usize) -> f64 {
        self.coefficients[k].arg()
    }

    /// Every bin's phase (rad).
    pub fn phases(&self) -> Vec<f64> {
        self.coefficients.iter().map(|c| c.arg()).collect()
    }

    /// The complex amplitude `A_k e^{iφ_k}` of bin `k`.
    pub fn coefficient(&self, k: usize) -> Complex<f64> {
        self.coefficients[k]
    }

    /// Order of bin `k`.
    pub fn order(&self, k: usize) -> f64 {
        k as f64 / self.n_revs as f64
    }

    /// The order axis, one value per bin.
    pub fn orders(&self) -> Vec<f64> {
        (0..self.amplitude.len()).map(|k| self.order(k)).collect()
    }

    /// Resolution in orders (1 / n_revs).
    pub fn resolution(&self) -> f64 {
        1.0 / self.n_revs as f64
    }

    /// The bin nearest to `order`, if inside the axis.
    pub fn bin_of(&self, order: f64) -> Option<usize> {
        let k = (order * self.n_revs as f64).round();
        (k >= 0.0 && (k as usize) < self.amplitude.len()).then_some(k as usize)
    }

    /// Amplitude at the bin nearest to `order` (0 outside the axis).
    pub fn amplitude_at(&self, order: f64) -> f64 {
        self.bin_of(order).map_or(0.0, |k| self.amplitude[k])
    }

    /// The significant lines: local maxima (≥ both neighbours, > at least one) whose amplitude is
    /// at least `rel_threshold` times the largest amplitude, sorted by increasing order.
    /// Returns an empty list for a constant signal.
    pub fn peaks(&self, rel_threshold: f64) -> Vec<Peak> {
        let a = &self.amplitude;
        let max = a.iter().skip(1).copied().fold(0.0_f64, f64::max);
        if max <= 0.0 || !max.is_finite() {
            return Vec::new();
        }
        let floor = rel_threshold * max;
        let mut out = Vec::new();
        for k in 1..a.len() {
            let left = a[k - 1];
            let right = a.get(k + 1).copied().unwrap_or(0.0);
            if a[k] >= floor && a[k] >= left && a[k] >= right && (a[k] > left || a[k] > right) {
                out.push(Peak {
                    order: self.order(k),
                    amplitude: a[k],
                    phase: self.phase(k),
                    bin: k,
                });
            }
        }
        out
    }
}

/// Forward plans kept for reuse within one process, by length (most recent last).
static PLANS: std::sync::Mutex<Vec<(usize, Plan)>> = std::sync::Mutex::new(Vec::new());

/// A forward real FFT plan.
type Plan = Arc<dyn RealToComplex<f64>>;

/// At most this many plans are kept.
const PLAN_CACHE: usize = 8;

/// The forward real FFT plan of length `n`, planned once per process: planning a 256 000-point
/// transform (its twiddle factors) cost about a quarter of the analyses of a 1000-revolution
/// `simulate`, which plans the same length four times. A plan is a pure function of `n`, so a
/// cached one gives bitwise the same spectra.
fn forward_plan(n: usize) -> Plan {
    if let Ok(cache) = PLANS.lock() {
        if let Some((_, p)) = cache.iter().find(|(len, _)| *len == n) {
            return Arc::clone(p);
        }
    }
    let plan = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    if let Ok(mut cache) = PLANS.lock() {
        if cache.len() >= PLAN_CACHE {
            cache.remove(0);
        }
        cache.push((n, Arc::clone(&plan)));
    }
    plan
}

/// A reusable spectrum analyser for one record length: holds the FFT plan and buffers, so that
/// many records of the same length are analysed without re-planning or reallocating buffers.
pub struct SpectrumAnalyzer {
    samples_per_rev: usize,
    n_revs: usize,
    window: Window,
    fft: Arc<dyn RealToComplex<f64>>,
    len: usize,
    /// The window's values; empty for [`Window::Rectangular`] (all 1: `1·x = x` exactly, and
    /// their sum is `len` exactly), which then costs no 8-byte-per-sample table.
    weights: Vec<f64>,
    weight_sum: f64,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl SpectrumAnalyzer {
    /// An analyser for records of `samples_per_rev · n_revs` samples.
    pub fn new(samples_per_rev: usize, n_revs: usize, window: Window) -> Result<Self> {
        if samples_per_rev < 2 {
            return Err(Error::input(format!(
                "spectrum: samples_per_rev must be at least 2, got {samples_per_rev}"
            )));
        }
        if n_revs == 0 {
            return Err(Error::input("spectrum: n_revs must be at least 1"));
        }
        let n = samples_per_rev * n_revs;
        let fft = forward_plan(n);
        let weights: Vec<f64> = match window {
            Window::Rectangular => Vec::new(),
            _ => (0..n).map(|i| window.value(i, n)).collect(),
        };
        let weight_sum = if weights.is_empty() {
            n as f64
        } else {
            weights.iter().sum()
        };
        Ok(Self {
            samples_per_rev,
            n_revs,
            window,
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            len: n,
            weights,
            weight_sum,
        })
    }

    /// Record length this analyser expects.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false (a record has at least 2 samples).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Spectrum of `signal` (length must be [`Self::len`]).
    pub fn analyze(&mut self, signal: &[f64]) -> Result<Spectrum> {
        let n = self.len();
        if signal.len() != n {
            return Err(Error::input(format!(
                "spectrum: expected {n} samples ({} per rev × {} revs), got {}",
                self.samples_per_rev,
                self.n_revs,
                signal.len()
            )));
        }
        if let Some(i) = signal.iter().position(|x| !x.is_finite()) {
            return Err(Error::numerical(format!(
                "spectrum: sample {i} is not finite"
            )));
        }
        let mean = signal.iter().sum::<f64>() / n as f64;
        if self.weights.is_empty() {
            for (dst, &x) in self.input.iter_mut().zip(signal) {
                *dst = x - mean;
            }
        } else {
            for ((dst, &x), &w) in self.input.iter_mut().zip(signal).zip(&self.weights) {
                *dst = w * (x - mean);
            }
        }
        // The transform is scaled in place and moves into the spectrum (a fresh buffer for the
        // next record: the same allocation as a separate array of coefficients would be).
        let mut coefficients = std::mem::take(&mut self.output);
        if coefficients.len() != self.fft.complex_len() {
            coefficients = self.fft.make_output_vec();
        }
        self.fft
            .process_with_scratch(&mut self.input, &mut coefficients, &mut self.scratch)
            .map_err(|e| Error::numerical(format!("spectrum: FFT failed: {e}")))?;
        let last = coefficients.len() - 1;
        let two_sided = 2.0 / self.weight_sum;
        let one_sided = 1.0 / self.weight_sum;
        coefficients[0] = Complex::new(0.0, 0.0);
        for c in &mut coefficients[1..last] {
            *c *= two_sided;
        }
        // The last bin is the Nyquist bin only for an even length.
        coefficients[last] *= if n % 2 == 0 { one_sided } else { two_sided };
        let amplitude = coefficients.iter().map(|&c| modulus(c)).collect();
        Ok(Spectrum {
            samples_per_rev: self.samples_per_rev,
            n_revs: self.n_revs,
            window: self.window,
            mean,
            amplitude,
            coefficients,
        })
    }
}

/// `|c|` as `√(re² + im²)` (a packed square root, where `hypot` is a libm call per bin: a
/// tenth of a 1000-revolution `simulate`'s analyses), by `hypot` only where the squares
/// leave the normal range.
fn modulus(c: Complex<f64>) -> f64 {
    let q = c.re * c.re + c.im * c.im;
    if (f64::MIN_POSITIVE..f64::INFINITY).contains(&q) {
        q.sqrt()
    } else {
        c.re.hypot(c.im)
    }
}

/// Spectrum of one record of `samples_per_rev · n_revs` samples (`n_revs` is inferred; the length
/// must be a whole number of revolutions).
pub fn amplitude_spectrum(
    signal: &[f64],
    samples_per_rev: usize,
    window: Window,
) -> Result<Spectrum> {
    let n_revs = whole_revs(signal.len(), samples_per_rev)?;
    SpectrumAnalyzer::new(samples_per_rev, n_revs, window)?.analyze(signal)
}

/// [`amplitude_spectrum`] of `N` records of one length, through one [`SpectrumAnalyzer`]
/// (one FFT plan and one set of buffers): the same spectra, bitwise.
pub fn amplitude_spectra<const N: usize>(
    signals: [&[f64]; N],
    samples_per_rev: usize,
    window: Window,
) -> Result<[Spectrum; N]> {
    let len = signals.first().map_or(0, |s| s.len());
    if let Some(s) = signals.iter().find(|s| s.len() != len) {
        return Err(Error::input(format!(
            "spectrum: records of {len} and {} samples in one call",
            s.len()
        )));
    }
    let n_revs = whole_revs(len, samples_per_rev)?;
    let mut an = SpectrumAnalyzer::new(samples_per_rev, n_revs, window)?;
    let out: Vec<Spectrum> = signals
        .iter()
        .map(|s| an.analyze(s))
        .collect::<Result<_>>()?;
    Ok(out.try_into().expect("one spectrum per record"))
}

fn whole_revs(len: usize, samples_per_rev: usize) -> Result<usize> {
    if samples_per_rev == 0 || len == 0 || len % samples_per_rev != 0 {
        return Err(Error::input(format!(
            "spectrum: {len} samples is not a whole number of revolutions of {samples_per_rev} samples"
        )));
    }
    Ok(len / samples_per_rev)
}

/// The smallest multiple of lcm(`periods`) that is at least `min_revs`: with that many
/// revolutions every line of a P`n` motion, `n` in `periods`, falls exactly on a bin.
/// `revs_for_periods(&[1, 2, 3, 4, 5, 6, 8, 10, 16], 200) == 240`.
pub fn revs_for_periods(periods: &[usize], min_revs: usize) -> usize {
    fn gcd(a: usize, b: usize) -> usize {
        if b == 0 {
            a
        } else {
            gcd(b, a % b)
        }
    }
    let l = periods
        .iter()
        .filter(|&&p| p > 0)
        .fold(1usize, |l, &p| l / gcd(l, p) * p);
    min_revs.max(1).div_ceil(l) * l
}

/// Spectra of several runs resampled on one order grid, for spectrum cascades (waterfalls).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cascade {
    /// The common order axis: `j / grid_revs`, `j = 0..`, up to `max_order`.
    pub orders: Vec<f64>,
    /// One row per run, same length as `orders`.
    pub amplitudes: Vec<Vec<f64>>,
    /// Each run's mean (removed before the transform).
    pub means: Vec<f64>,
}

/// Spectra of `signals` (each a whole number of revolutions of `samples_per_rev` samples; record
/// lengths may differ) on the common grid `order_j = j / grid_revs`, `0 ≤ order_j ≤ max_order`.
///
/// Resampling preserves line heights: grid point `j` takes the **largest** amplitude of the run's
/// bins whose order lies in `[order_j − ½/grid_revs, order_j + ½/grid_revs)`, or 0 if none does.
/// When a run's `n_revs` is a multiple of `grid_revs`, the grid holds the run's lines at their
/// exact heights; a run coarser than the grid leaves zeros between its bins.
/// Runs are analysed in parallel; the result does not depend on the thread count.
pub fn cascade(
    signals: &[&[f64]],
    samples_per_rev: usize,
    window: Window,
    grid_revs: usize,
    max_order: f64,
) -> Result<Cascade> {
    if grid_revs == 0 || max_order.is_nan() || max_order <= 0.0 {
        return Err(Error::input(
            "cascade: grid_revs must be ≥ 1 and max_order > 0",
        ));
    }
    let n_grid = (max_order * grid_revs as f64).floor() as usize + 1;
    let orders: Vec<f64> = (0..n_grid).map(|j| j as f64 / grid_revs as f64).collect();
    let rows: Vec<Result<(Vec<f64>, f64)>> = signals
        .par_iter()
        .map(|s| {
            let sp = amplitude_spectrum(s, samples_per_rev, window)?;
            let mut row = vec![0.0; n_grid];
            for (k, &a) in sp.amplitude.iter().enumerate().skip(1) {
                // Grid index j with order_k in [j − ½, j + ½) / grid_revs.
                let j = (sp.order(k) * grid_revs as f64 + 0.5).floor() as usize;
                if j < n_grid && a > row[j] {
                    row[j] = a;
                }
            }
            Ok((row, sp.mean))
        })
        .collect();
    let mut amplitudes = Vec::with_capacity(rows.len());
    let mut means = Vec::with_capacity(rows.len());
    for r in rows {
        let (row, mean) = r?;
        amplitudes.push(row);
        means.push(mean);
    }
    Ok(Cascade {
        orders,
        amplitudes,
        means,
    })
}
