//! Spectrum: the realfft path against a naive O(n²) DFT oracle, known sub-harmonics recovered in
//! order, amplitude and phase, window behaviour, cascades.

use rotorfault::analysis::spectrum::{
    amplitude_spectra, amplitude_spectrum, cascade, revs_for_periods, Spectrum, Window,
    DEFAULT_PEAK_THRESHOLD,
};
use std::f64::consts::PI;

/// A local splitmix64 so this test does not depend on other modules.
struct SplitMix64(u64);
impl SplitMix64 {
    fn new(seed: u64) -> Self {
        Self(seed)
    }
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The oracle: X_k = Σ w_n (x_n − x̄) e^{−2πikn/N}, normalised as documented, complex.
fn naive(x: &[f64], window: Window) -> Vec<(f64, f64)> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| match window {
            Window::Rectangular => 1.0,
            Window::Hann => 0.5 * (1.0 - (2.0 * PI * i as f64 / n as f64).cos()),
        })
        .collect();
    let ws: f64 = w.iter().sum();
    (0..=n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, &xi) in x.iter().enumerate() {
                // Reduce k·i mod n exactly before forming the angle.
                let a = -2.0 * PI * ((k * i) % n) as f64 / n as f64;
                re += w[i] * (xi - mean) * a.cos();
                im += w[i] * (xi - mean) * a.sin();
            }
            let s = if k == 0 || (n % 2 == 0 && k == n / 2) {
                1.0
            } else {
                2.0
            };
            if k == 0 {
                (0.0, 0.0)
            } else {
                (s * re / ws, s * im / ws)
            }
        })
        .collect()
}

#[test]
fn fft_matches_naive_dft_oracle() {
    let mut rng = SplitMix64::new(42);
    // Even, odd, prime-ish and composite lengths.
    let shapes = [
        (2, 1),
        (3, 5),
        (7, 9),
        (3, 37),
        (16, 30),
        (64, 8),
        (5, 49),
        (128, 15),
    ];
    for &(spr, revs) in &shapes {
        let n = spr * revs;
        let x: Vec<f64> = (0..n).map(|_| 2.0 * rng.next_f64() - 1.0 + 0.7).collect();
        for window in [Window::Rectangular, Window::Hann] {
            let s = amplitude_spectrum(&x, spr, window).unwrap();
            let o = naive(&x, window);
            assert_eq!(s.amplitude.len(), o.len(), "{n}");
            let scale = o.iter().map(|c| c.0.hypot(c.1)).fold(0.0_f64, f64::max);
            let mut err = 0.0_f64;
            for (k, &(re, im)) in o.iter().enumerate() {
                let (fr, fi) = (
                    s.amplitude[k] * s.phase(k).cos(),
                    s.amplitude[k] * s.phase(k).sin(),
                );
                err = err.max((fr - re).hypot(fi - im));
            }
            // RustFFT-style tolerance: ε · n · log n relative to the largest line.
            let tol = 1e-15 * (n as f64) * (n as f64).ln().max(1.0) * 10.0;
            assert!(
                err <= tol * scale,
                "n = {n} {window:?}: err {err:e} > {:e}",
                tol * scale
            );
            let mean = x.iter().sum::<f64>() / n as f64;
            assert!((s.mean - mean).abs() < 1e-14);
            assert_eq!(s.n_revs, revs);
        }
    }
}

/// A P`n`-rich synthetic signal: (order, amplitude, phase).
const LINES: [(f64, f64, f64); 5] = [
    (0.1, 0.01, -0.3),      // 1X/10
    (1.0 / 3.0, 0.05, 2.0), // 1X/3
    (0.5, 0.2, -1.1),       // 1X/2
    (1.0, 1.0, 0.4),        // 1X
    (1.5, 0.1, 0.7),        // 3X/2
];

fn synth(spr: usize, revs: usize, mean: f64, lines: &[(f64, f64, f64)]) -> Vec<f64> {
    (0..spr * revs)
        .map(|i| {
            let theta = i as f64 / spr as f64;
            mean + lines
                .iter()
                .map(|&(o, a, p)| a * (2.0 * PI * o * theta + p).cos())
                .sum::<f64>()
        })
        .collect()
}

fn check_lines(s: &Spectrum, lines: &[(f64, f64, f64)]) {
    let peaks = s.peaks(DEFAULT_PEAK_THRESHOLD * 0.5);
    assert_eq!(peaks.len(), lines.len(), "{peaks:?}");
    for (p, &(o, a, ph)) in peaks.iter().zip(lines) {
        assert!((p.order - o).abs() < 1e-12, "order {} vs {o}", p.order);
        assert!(
            (p.amplitude - a).abs() < 1e-12 * 1.0,
            "amplitude {} vs {a}",
            p.amplitude
        );
        let dphi = (p.phase - ph + PI).rem_euclid(2.0 * PI) - PI;
        assert!(dphi.abs() < 1e-9, "phase {} vs {ph} at order {o}", p.phase);
    }
}

#[test]
fn subharmonics_recovered_in_order_amplitude_and_phase() {
    let revs = revs_for_periods(&[2, 3, 10], 200);
    assert_eq!(revs, 210);
    let x = synth(64, revs, 0.3, &LINES);
    let s = amplitude_spectrum(&x, 64, Window::Rectangular).unwrap();
    assert!((s.mean - 0.3).abs() < 1e-13);
    assert_eq!(s.amplitude[0], 0.0);
    check_lines(&s, &LINES);
    // Away from the lines the rectangular spectrum is round-off only.
    let line_bins: Vec<usize> = LINES.iter().map(|l| s.bin_of(l.0).unwrap()).collect();
    let leak = (1..s.amplitude.len())
        .filter(|k| !line_bins.contains(k))
        .map(|k| s.amplitude[k])
        .fold(0.0_f64, f64::max);
    assert!(leak < 1e-13, "leakage {leak:e}");
    assert!((s.resolution() - 1.0 / 210.0).abs() < 1e-15);
}

#[test]
fn hann_keeps_on_bin_line_heights_and_phases() {
    let x = synth(64, 240, -2.0, &LINES);
    let s = amplitude_spectrum(&x, 64, Window::Hann).unwrap();
    check_lines(&s, &LINES);
    // Neighbours of an on-bin line read half its height (periodic Hann).
    let k = s.bin_of(1.0).unwrap();
    assert!((s.amplitude[k + 1] - 0.5).abs() < 1e-12);
    assert!((s.amplitude[k - 1] - 0.5).abs() < 1e-12);
}

#[test]
fn off_bin_line_scalloping_as_documented() {
    // A unit line halfway between two bins: rectangular reads 2/π ≈ 0.637 (−3.9 dB),
    // Hann ≈ 0.849 (−1.4 dB) for large N.
    let revs = 100;
    let x = synth(32, revs, 0.0, &[(1.0 + 0.5 / revs as f64, 1.0, 0.0)]);
    let r = amplitude_spectrum(&x, 32, Window::Rectangular).unwrap();
    let h = amplitude_spectrum(&x, 32, Window::Hann).unwrap();
    let rmax = r.amplitude.iter().copied().fold(0.0, f64::max);
    let hmax = h.amplitude.iter().copied().fold(0.0, f64::max);
    assert!((rmax - 2.0 / PI).abs() < 0.01, "rect {rmax}");
    assert!((hmax - 0.8488).abs() < 0.01, "hann {hmax}");
    // Hann's far leakage is much lower than the rectangular's.
    let far = |s: &Spectrum| s.amplitude[s.bin_of(3.0).unwrap()];
    assert!(far(&h) < 1e-3 * far(&r), "{} vs {}", far(&h), far(&r));
}

#[test]
fn sine_phase_and_nyquist_normalisation() {
    let spr = 8;
    // sin = cos(· − π/2) at 1X; alternating ±0.25 at the Nyquist order 4.
    let x: Vec<f64> = (0..spr * 10)
        .map(|i| {
            (2.0 * PI * i as f64 / spr as f64).sin() + 0.25 * if i % 2 == 0 { 1.0 } else { -1.0 }
        })
        .collect();
    let s = amplitude_spectrum(&x, spr, Window::Rectangular).unwrap();
    let k = s.bin_of(1.0).unwrap();
    assert!((s.amplitude[k] - 1.0).abs() < 1e-13);
    assert!((s.phase(k) + PI / 2.0).abs() < 1e-12);
    let last = s.amplitude.len() - 1;
    assert!((s.order(last) - 4.0).abs() < 1e-15);
    assert!((s.amplitude[last] - 0.25).abs() < 1e-13);
}

#[test]
fn bad_lengths_are_input_errors() {
    let e = amplitude_spectrum(&[1.0; 10], 3, Window::Rectangular).unwrap_err();
    assert!(e.is_input(), "{e}");
    assert!(amplitude_spectrum(&[], 4, Window::Rectangular)
        .unwrap_err()
        .is_input());
    assert!(amplitude_spectrum(&[1.0; 4], 1, Window::Rectangular)
        .unwrap_err()
        .is_input());
    let mut x = vec![0.0; 8];
    x[3] = f64::NAN;
    assert!(!amplitude_spectrum(&x, 4, Window::Rectangular)
        .unwrap_err()
        .is_input());
}

#[test]
fn constant_signal_has_no_peaks() {
    let s = amplitude_spectrum(&[3.5; 64], 8, Window::Hann).unwrap();
    assert!(s.peaks(0.01).is_empty());
    assert!((s.mean - 3.5).abs() < 1e-15);
}

#[test]
fn revs_for_periods_is_a_multiple_of_each_period() {
    let r = revs_for_periods(&[1, 2, 3, 4, 5, 6, 8, 10, 16], 200);
    assert_eq!(r, 240);
    assert_eq!(revs_for_periods(&[], 7), 7);
    assert_eq!(revs_for_periods(&[16], 0), 16);
    for p in 1..=16 {
        assert_eq!(revs_for_periods(&[p, 7], 100) % (7 * p / gcd(7, p)), 0);
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

#[test]
fn cascade_preserves_line_heights_on_a_common_grid() {
    let a = synth(32, 240, 0.0, &[(0.5, 0.2, 0.0), (1.0, 1.0, 0.0)]);
    let b = synth(32, 480, 1.0, &[(0.25, 0.3, 0.0), (1.0, 0.8, 0.0)]);
    let c = synth(32, 120, 0.0, &[(1.0, 0.5, 0.0)]);
    let cas = cascade(&[&a, &b, &c], 32, Window::Rectangular, 240, 3.0).unwrap();
    assert_eq!(cas.orders.len(), 721);
    assert_eq!(cas.amplitudes.len(), 3);
    let at = |row: &Vec<f64>, o: f64| row[(o * 240.0).round() as usize];
    assert!((at(&cas.amplitudes[0], 0.5) - 0.2).abs() < 1e-12);
    assert!((at(&cas.amplitudes[0], 1.0) - 1.0).abs() < 1e-12);
    assert!((at(&cas.amplitudes[1], 0.25) - 0.3).abs() < 1e-12);
    assert!((at(&cas.amplitudes[1], 1.0) - 0.8).abs() < 1e-12);
    assert!((at(&cas.amplitudes[2], 1.0) - 0.5).abs() < 1e-12);
    assert!((cas.means[1] - 1.0).abs() < 1e-12);
    // Run c is coarser than the grid: every other grid point is empty.
    assert_eq!(cas.amplitudes[2][1], 0.0);
    // Nothing else in run a.
    let total: f64 = cas.amplitudes[0].iter().sum();
    assert!((total - 1.2).abs() < 1e-10, "{total}");
    assert!(cascade(&[&a[..100]], 32, Window::Rectangular, 240, 3.0)
        .unwrap_err()
        .is_input());
}

/// Several records through one analyser (`amplitude_spectra`) are bitwise the spectra of one
/// analyser each, in both windows (the rectangular one keeps no table of ones).
#[test]
fn shared_analyser_gives_the_spectra_of_separate_ones() {
    let mut rng = SplitMix64::new(14);
    let a: Vec<f64> = (0..64 * 12).map(|_| rng.next_f64() - 0.3).collect();
    let b: Vec<f64> = (0..64 * 12).map(|_| 2.0 * rng.next_f64() + 1.0).collect();
    for window in [Window::Rectangular, Window::Hann] {
        let [sa, sb] = amplitude_spectra([&a, &b], 64, window).unwrap();
        assert_eq!(sa, amplitude_spectrum(&a, 64, window).unwrap());
        assert_eq!(sb, amplitude_spectrum(&b, 64, window).unwrap());
    }
    assert!(amplitude_spectra([&a[..], &b[..64]], 64, Window::Rectangular).is_err());
}
