//! Poincaré analysis: distinct points, period, drift, closed curve.

use proptest::prelude::*;
use rotorfault::analysis::poincare::{analyse, PoincareOptions};
use std::f64::consts::PI;

const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// Deterministic noise in [-1, 1).
fn noise(k: usize, salt: u64) -> f64 {
    let mut z = (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ salt;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

/// A period-n sequence of 2-D points of size ~`size` around `offset`, with relative noise.
fn periodic(n: usize, len: usize, size: f64, offset: [f64; 2], rel_noise: f64) -> Vec<[f64; 2]> {
    let base: Vec<[f64; 2]> = (0..n)
        .map(|j| {
            [
                offset[0] + size * (0.3 + 0.5 * noise(j, 1)),
                offset[1] + size * (0.2 + 0.5 * noise(j, 2)),
            ]
        })
        .collect();
    (0..len)
        .map(|k| {
            let b = base[k % n];
            [
                b[0] + size * rel_noise * noise(k, 3),
                b[1] + size * rel_noise * noise(k, 4),
            ]
        })
        .collect()
}

fn quasi_periodic(len: usize) -> Vec<[f64; 2]> {
    // Once-per-revolution samples of y = cos(2π α t) + 0.2 cos(2π t), z = 0.6 sin(2π α t):
    // the forcing term is constant at t = k, the rest rotates by α = golden ratio − 1.
    (0..len)
        .map(|k| {
            let t = 2.0 * PI * GOLDEN * k as f64;
            [t.cos() + 0.2 + 0.1 * (2.0 * t).cos(), 0.6 * t.sin()]
        })
        .collect()
}

fn henon(n: usize) -> Vec<[f64; 2]> {
    let (mut x, mut y) = (0.1, 0.1);
    for _ in 0..1000 {
        (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
    }
    (0..n)
        .map(|_| {
            (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
            [x, y]
        })
        .collect()
}

#[test]
fn p3_with_tiny_noise_is_period_three() {
    let pts = periodic(3, 300, 1e-4, [2e-5, -1e-5], 1e-9);
    let a = analyse(&pts, &PoincareOptions::default()).unwrap();
    assert_eq!(a.period, Some(3));
    assert_eq!(a.distinct, 3);
    assert!(!a.drifting);
    assert_eq!(a.orbit_points.len(), 3);
    assert!(a.recurrence_residual < 1e-8 && a.class_drift < 1e-8);
    assert_eq!(a.orbit_points[2], pts[299].to_vec());
}

#[test]
fn p1_needs_the_orbit_scale() {
    // A P1 section point far from the origin with noise 1e-7 of the orbit size 1e-5.
    let pts: Vec<[f64; 2]> = (0..200)
        .map(|k| [1e-5 + 1e-12 * noise(k, 5), 3e-6 + 1e-12 * noise(k, 6)])
        .collect();
    let a = analyse(
        &pts,
        &PoincareOptions {
            scale: Some(2e-5),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(a.period, Some(1));
    assert_eq!(a.distinct, 1);
    // With the default scale (distance from the origin) the result is the same here.
    let b = analyse(&pts, &PoincareOptions::default()).unwrap();
    assert_eq!(b.period, Some(1));
    // A tolerance tighter than the noise must refuse the period.
    let c = analyse(
        &pts,
        &PoincareOptions {
            rel_tol: 1e-9,
            scale: Some(2e-5),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(c.period, None);
}

#[test]
fn decaying_spiral_is_drifting_not_periodic() {
    // Converging to a fixed point with multiplier 0.98 e^{0.7i}.
    let pts: Vec<[f64; 2]> = (0..400)
        .map(|k| {
            let r = 0.98f64.powi(k);
            let t = 0.7 * k as f64;
            [1.0 + r * t.cos(), -0.5 + r * t.sin()]
        })
        .collect();
    let a = analyse(&pts, &PoincareOptions::default()).unwrap();
    assert_eq!(a.period, None);
    assert!(a.drifting);
    assert!(a.spread_ratio < 0.1, "{}", a.spread_ratio);
}

#[test]
fn slow_flip_transient_does_not_pass_for_p2() {
    // Decaying flip with multiplier −(1 − 1e-5): p_{k+2} − p_k ≈ 2e-5 of the size, inside the
    // tolerance, yet the two "P2 points" move by ~1 % between the halves.
    let pts: Vec<[f64; 2]> = (0..2000)
        .map(|k| {
            let a = (-(1.0 - 1e-5f64)).powi(k);
            [0.3 + a, 0.1 - 0.5 * a]
        })
        .collect();
    let a = analyse(&pts, &PoincareOptions::default()).unwrap();
    assert_eq!(a.candidate_period, Some(2));
    assert_eq!(a.period, None);
    assert!(a.drifting);
    assert!(a.class_drift > 1e-3, "{}", a.class_drift);
}

#[test]
fn quasi_periodic_points_lie_on_a_closed_curve() {
    let a = analyse(&quasi_periodic(1000), &PoincareOptions::default()).unwrap();
    assert_eq!(a.period, None);
    assert!(!a.drifting, "{a:?}");
    assert_eq!(a.distinct, 1000);
    let c = a.curve.unwrap();
    println!("QP curve: {c:?}");
    assert!(c.closed, "{c:?}");
}

#[test]
fn chaotic_cloud_and_open_arc_are_not_closed_curves() {
    let a = analyse(&henon(1000), &PoincareOptions::default()).unwrap();
    let c = a.curve.unwrap();
    println!(
        "Hénon: {c:?}, centroid shift {}, spread ratio {}",
        a.centroid_shift, a.spread_ratio
    );
    assert!(!c.closed);
    assert_eq!(a.period, None);
    assert!(!a.drifting);
    // An open arc (quasi-periodic rotation restricted to half a circle) has one big gap.
    let arc: Vec<[f64; 2]> = (0..500)
        .map(|k| {
            let t = PI * (GOLDEN * k as f64).fract();
            [t.cos(), t.sin()]
        })
        .collect();
    let c = analyse(&arc, &PoincareOptions::default())
        .unwrap()
        .curve
        .unwrap();
    println!("arc: {c:?}");
    assert!(!c.closed);
}

#[test]
fn period_needs_three_repetitions() {
    let pts = periodic(37, 100, 1.0, [0.0, 0.0], 0.0);
    let a = analyse(&pts, &PoincareOptions::default()).unwrap();
    assert_eq!(a.max_period_searched, 33);
    assert_eq!(a.period, None);
    assert_eq!(a.distinct, 37);
    let pts = periodic(37, 111, 1.0, [0.0, 0.0], 0.0);
    assert_eq!(
        analyse(&pts, &PoincareOptions::default()).unwrap().period,
        Some(37)
    );
}

#[test]
fn general_dimension_points() {
    let pts: Vec<Vec<f64>> = (0..60)
        .map(|k| vec![(k % 2) as f64, 0.5, -((k % 2) as f64), 2.0])
        .collect();
    let a = analyse(&pts, &PoincareOptions::default()).unwrap();
    assert_eq!(a.period, Some(2));
    assert_eq!(a.dim, 4);
    let one_d: Vec<[f64; 1]> = (0..60).map(|k| [(k % 4) as f64]).collect();
    let b = analyse(&one_d, &PoincareOptions::default()).unwrap();
    assert_eq!(b.period, Some(4));
    assert!(b.curve.is_none());
}

#[test]
fn bad_input_is_rejected() {
    let empty: Vec<[f64; 2]> = vec![];
    assert!(analyse(&empty, &PoincareOptions::default())
        .unwrap_err()
        .is_input());
    let ragged = vec![vec![1.0, 2.0], vec![1.0]];
    assert!(analyse(&ragged, &PoincareOptions::default())
        .unwrap_err()
        .is_input());
    let nan = vec![[1.0, f64::NAN]];
    assert!(!analyse(&nan, &PoincareOptions::default())
        .unwrap_err()
        .is_input());
    let pts = vec![[1.0, 2.0]; 4];
    let bad_scale = PoincareOptions {
        scale: Some(0.0),
        ..Default::default()
    };
    assert!(analyse(&pts, &bad_scale).unwrap_err().is_input());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The period of a noisy P`n` sequence is found whatever the units and offset.
    #[test]
    fn period_is_scale_and_offset_invariant(
        n in 1usize..=16,
        reps in 3usize..8,
        log_size in -7.0f64..3.0,
        off in -10.0f64..10.0,
    ) {
        let size = 10f64.powf(log_size);
        let pts = periodic(n, n * reps + 1, size, [off * size, -off * size], 1e-9);
        let a = analyse(&pts, &PoincareOptions { scale: Some(size), ..Default::default() }).unwrap();
        prop_assert_eq!(a.period, Some(n));
        prop_assert_eq!(a.distinct, n);
    }
}

#[test]
fn initial_transient_is_excluded_from_the_period() {
    // 40 revolutions decaying onto a P2 orbit (multiplier 0.6), then 400 settled ones.
    let pts: Vec<[f64; 2]> = (0..440)
        .map(|k| {
            let side = if k % 2 == 0 { 1.0 } else { -1.0 };
            let t = 0.6f64.powi(k);
            [0.5 * side + t, 0.2 - 0.3 * t]
        })
        .collect();
    let a = analyse(
        &pts,
        &PoincareOptions {
            scale: Some(1.0),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(a.period, Some(2), "{a:?}");
    assert_eq!(a.distinct, 2);
    // 0.6^k·(1 − 0.36) ≤ 1e-4 from k = 18 on.
    assert!((17..=19).contains(&a.settled_from), "{}", a.settled_from);
}
