//! The 0–1 test: K ≈ 0 for periodic and quasi-periodic sequences, K ≈ 1 for chaotic maps.

use rotorfault::analysis::zero_one::{
    frequencies, mean_square_displacement, zero_one_test, zero_one_test_scaled, SplitMix64,
    MIN_SAMPLES, N_C, SEED,
};
use std::f64::consts::PI;

fn logistic(r: f64, n: usize) -> Vec<f64> {
    let mut x = 0.3;
    for _ in 0..2000 {
        x = r * x * (1.0 - x);
    }
    (0..n)
        .map(|_| {
            x = r * x * (1.0 - x);
            x
        })
        .collect()
}

fn henon(n: usize) -> Vec<[f64; 2]> {
    let (a, b) = (1.4, 0.3);
    let (mut x, mut y) = (0.1, 0.1);
    for _ in 0..1000 {
        (x, y) = (1.0 - a * x * x + y, b * x);
    }
    (0..n)
        .map(|_| {
            (x, y) = (1.0 - a * x * x + y, b * x);
            [x, y]
        })
        .collect()
}

const GOLDEN: f64 = 0.618_033_988_749_894_9;

#[test]
fn splitmix64_matches_reference_stream() {
    // Reference values of splitmix64 seeded with 0 (Vigna's C implementation).
    let mut r = SplitMix64::new(0);
    assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
    assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    assert_eq!(r.next_u64(), 0x06c4_5d18_8009_454f);
}

#[test]
fn frequencies_are_deterministic_and_in_range() {
    let c = frequencies();
    assert_eq!(c.len(), N_C);
    // Independently: splitmix64 (Vigna's reference algorithm, written out here) seeded with
    // SEED, 53-bit uniforms mapped to (π/5, 4π/5).
    let mut state = SEED;
    let mut next = || {
        state = state.wrapping_add(0x9e3779b97f4a7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
        z ^ (z >> 31)
    };
    for (k, &ck) in c.iter().enumerate() {
        let u = (next() >> 11) as f64 / 9_007_199_254_740_992.0;
        assert_eq!(ck, PI / 5.0 + 0.6 * PI * u, "c[{k}]");
    }
    assert!(c.iter().all(|&c| c > PI / 5.0 && c < 4.0 * PI / 5.0));
    // Spread over the interval, not clumped.
    let lo = c.iter().filter(|&&c| c < PI / 2.0).count();
    assert!((35..=65).contains(&lo), "{lo}");
}

#[test]
fn logistic_chaos_gives_k_near_one() {
    for r in [3.97, 4.0] {
        let z = zero_one_test(&logistic(r, 3000)).unwrap();
        println!(
            "logistic r = {r}: K = {:.4} quartiles {:?}",
            z.k, z.k_quartiles
        );
        // Measured 0.998 and 0.997 (docs/validation.md); 1 − 3x the shortfall.
        assert!(z.k > 0.99, "r = {r}: K = {}", z.k);
    }
}

#[test]
fn henon_chaos_gives_k_near_one() {
    let x: Vec<f64> = henon(3000).iter().map(|p| p[0]).collect();
    let z = zero_one_test(&x).unwrap();
    println!("Hénon: K = {:.4}", z.k);
    // Measured 0.997; 1 − 3x the shortfall.
    assert!(z.k > 0.99, "K = {}", z.k);
}

#[test]
fn logistic_period_four_gives_k_near_zero() {
    let x = logistic(3.5, 3000);
    // It is period 4 indeed.
    assert!((x[100] - x[104]).abs() < 1e-12 && (x[100] - x[102]).abs() > 0.01);
    let z = zero_one_test(&x).unwrap();
    println!("logistic r = 3.5: K = {:.4}", z.k);
    // Regular sequences measured |K| ≤ 0.011 (docs/validation.md); 3x.
    assert!(z.k.abs() < 0.035, "K = {}", z.k);
}

#[test]
fn periodic_sequence_gives_k_near_zero() {
    let x: Vec<f64> = (0..2000)
        .map(|k| {
            1.0 + (2.0 * PI * k as f64 / 5.0).cos()
                + 0.3 * (2.0 * PI * k as f64 * 2.0 / 5.0 + 1.0).sin()
        })
        .collect();
    let z = zero_one_test(&x).unwrap();
    println!("P5: K = {:.4}", z.k);
    // Regular sequences measured |K| ≤ 0.011 (docs/validation.md); 3x.
    assert!(z.k.abs() < 0.035, "K = {}", z.k);
}

#[test]
fn quasi_periodic_sequence_gives_k_near_zero() {
    // Once-per-revolution samples of a motion with frequencies 1 and the golden ratio: a
    // rotation by the golden ratio on the circle.
    let x: Vec<f64> = (0..3000)
        .map(|k| {
            let t = 2.0 * PI * GOLDEN * k as f64;
            0.2 + t.cos() + 0.4 * (2.0 * t + 0.5).sin()
        })
        .collect();
    let z = zero_one_test(&x).unwrap();
    println!("quasi-periodic: K = {:.4}", z.k);
    // Regular sequences measured |K| ≤ 0.011 (docs/validation.md); 3x.
    assert!(z.k.abs() < 0.035, "K = {}", z.k);
}

#[test]
fn short_or_bad_records_are_undetermined() {
    assert!(zero_one_test(&logistic(4.0, MIN_SAMPLES - 1)).is_none());
    assert!(zero_one_test(&logistic(4.0, MIN_SAMPLES)).is_some());
    let mut x = logistic(4.0, 2000);
    x[7] = f64::NAN;
    assert!(zero_one_test(&x).is_none());
}

#[test]
fn constant_sequence_is_regular() {
    let z = zero_one_test(&vec![0.37; 1500]).unwrap();
    assert!(z.constant);
    assert_eq!(z.k, 0.0);
}

/// The frequencies are evaluated in parallel: one thread and two give the same bits.
#[test]
fn result_does_not_depend_on_the_thread_count() {
    let x = logistic(3.9, 1500);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| zero_one_test(&x))
    };
    let (a, b) = (on(1), on(2));
    assert!(a.is_some());
    assert_eq!(a, b);
}

/// A P1 section seen through a coordinate whose mean is near zero: the spread is round-off of
/// the orbit (1e-11 of its size), far below the orbit but not below |mean|. Judged against the
/// orbit size it is constant (K = 0); judged against the samples themselves it is not.
#[test]
fn constant_is_judged_against_the_orbit_size() {
    let size = 1e-5;
    let mut rng = SplitMix64::new(7);
    let phi: Vec<f64> = (0..1200)
        .map(|_| 3e-9 + 1e-16 * (rng.next_f64() - 0.5))
        .collect();
    let z = zero_one_test_scaled(&phi, size).unwrap();
    assert!(z.constant && z.k == 0.0, "{z:?}");
    let raw = zero_one_test(&phi).unwrap();
    assert!(!raw.constant, "{raw:?}");
    // A real motion of the same observable, 1e-3 of the orbit, is not constant.
    let moving: Vec<f64> = (0..1200).map(|k| 1e-8 * (0.9 * k as f64).cos()).collect();
    assert!(!zero_one_test_scaled(&moving, size).unwrap().constant);
}

/// The oracle: the direct O(N · n_cut) sum of the mean-square displacement.
fn msd_naive(phi: &[f64], c: f64, n_cut: usize) -> Vec<f64> {
    let n = phi.len();
    let mut p = vec![0.0; n + 1];
    let mut q = vec![0.0; n + 1];
    for j in 1..=n {
        p[j] = p[j - 1] + phi[j - 1] * (j as f64 * c).cos();
        q[j] = q[j - 1] + phi[j - 1] * (j as f64 * c).sin();
    }
    (1..=n_cut)
        .map(|lag| {
            (1..=n - lag)
                .map(|j| (p[j + lag] - p[j]).powi(2) + (q[j + lag] - q[j]).powi(2))
                .sum::<f64>()
                / (n - lag) as f64
        })
        .collect()
}

#[test]
fn fft_mean_square_displacement_matches_direct_sum() {
    let chaotic = logistic(4.0, 1500);
    let regular: Vec<f64> = (0..1337).map(|k| 2.0 + (0.7 * k as f64).cos()).collect();
    for (phi, c) in [
        (&chaotic, 1.1),
        (&chaotic, 2.3),
        (&regular, 0.7),
        (&regular, 1.9),
    ] {
        let n_cut = phi.len() / 10;
        let fast = mean_square_displacement(phi, c, n_cut);
        let slow = msd_naive(phi, c, n_cut);
        let scale = slow.iter().copied().fold(0.0_f64, f64::max);
        let err = fast
            .iter()
            .zip(&slow)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0_f64, f64::max);
        assert!(
            err <= 1e-9 * scale,
            "c = {c}: err {err:e} vs scale {scale:e}"
        );
    }
}
