//! The band LU and sparse products of the implicit stepper (`solve::implicit::sparse`) against
//! faer's dense partial-pivoting LU and dense products, on random banded matrices in a
//! scrambled numbering with off-band couplings (as a pedestal's).

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use rotorfault::solve::implicit::sparse::{BandLayout, BandLu, Op};
use std::rc::Rc;

/// A deterministic pseudo-random stream (xorshift), values in (−1, 1).
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed.max(1);
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A random banded matrix in a scrambled numbering, plus a few off-band couplings (as a
/// pedestal's), with weak diagonals so that pivoting is exercised.
fn random_case(n: usize, bw: usize, seed: u64) -> (Mat<f64>, Vec<bool>) {
    let mut r = stream(seed);
    let mut shuffle: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = ((r() + 1.0) * 0.5 * (i + 1) as f64) as usize % (i + 1);
        shuffle.swap(i, j);
    }
    let mut a = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        for j in i.saturating_sub(bw)..(i + bw + 1).min(n) {
            let x = r();
            if x.abs() > 0.3 || i == j {
                a[(shuffle[i], shuffle[j])] = if i == j { 0.1 * x } else { x };
            }
        }
    }
    // One long-range coupling, as a pedestal's between two bearing nodes.
    let i = ((r() + 1.0) * 0.5 * n as f64) as usize % n;
    let j = (i + n / 2) % n;
    a[(shuffle[i], shuffle[j])] = r();
    a[(shuffle[j], shuffle[i])] = r();
    let pat = (0..n * n).map(|k| a[(k / n, k % n)] != 0.0).collect();
    (a, pat)
}

/// The band LU solves as the dense partial-pivoting LU does, real and complex, on random
/// banded matrices (measured 1.18e-13 of max |x| over 34 cases, n = 60–149; the bound 4e-13
/// allows for the larger n here and the two orderings' different pivot growth), and the RCM
/// band is narrow.
#[test]
fn band_lu_matches_dense_lu() {
    let mut banded = 0;
    let mut worst = 0.0f64;
    for seed in 1..40u64 {
        let n = 60 + (seed as usize * 7) % 90;
        let (a, pat) = random_case(n, 1 + seed as usize % 3, seed);
        let Some(lay) = BandLayout::new(n, pat) else {
            continue;
        };
        banded += 1;
        assert!(lay.covers(&a));
        // The scrambled numbering is undone: the band is about twice the generating one (the
        // long-range coupling doubles the front).
        assert!(
            lay.kl.max(lay.ku) <= 4 * (1 + seed as usize % 3) + 2,
            "kl {} ku {}",
            lay.kl,
            lay.ku
        );
        let lay = Rc::new(lay);
        let mut r = stream(seed + 1000);
        let b: Vec<f64> = (0..n).map(|_| r()).collect();
        let bm = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        let want = a.partial_piv_lu().solve(&bm);
        let lu = BandLu::<f64>::new(lay.clone(), |i, j| a[(i, j)]);
        let mut x = b.clone();
        lu.solve_in_place(&mut x);
        let scale = (0..n).map(|i| want[(i, 0)].abs()).fold(0.0, f64::max);
        for i in 0..n {
            worst = worst.max((x[i] - want[(i, 0)]).abs() / scale);
            assert!(
                (x[i] - want[(i, 0)]).abs() < 4e-13 * scale,
                "seed {seed} row {i}: {} vs {}",
                x[i],
                want[(i, 0)]
            );
        }
        // Complex: E = A + i·0.7·A² pattern-wise is A + i·0.7·diag-shifted A.
        let z = c64::new(0.3, 0.7);
        let ac = Mat::<c64>::from_fn(n, n, |i, j| {
            a[(i, j)] * z + if i == j { c64::new(0.05, 0.0) } else { z * 0.0 }
        });
        let bc: Vec<c64> = (0..n).map(|i| c64::new(b[i], r())).collect();
        let bcm = Mat::<c64>::from_fn(n, 1, |i, _| bc[i]);
        let wantc = ac.partial_piv_lu().solve(&bcm);
        let luc = BandLu::<c64>::new(lay.clone(), |i, j| ac[(i, j)]);
        let mut xc = bc.clone();
        luc.solve_in_place(&mut xc);
        let scale = (0..n).map(|i| wantc[(i, 0)].norm()).fold(0.0, f64::max);
        for i in 0..n {
            worst = worst.max((xc[i] - wantc[(i, 0)]).norm() / scale);
            assert!(
                (xc[i] - wantc[(i, 0)]).norm() < 4e-13 * scale,
                "seed {seed}"
            );
        }
    }
    println!("measured: {banded} banded cases, largest difference {worst:.2e} of max |x|");
    assert!(banded >= 30, "only {banded} of 39 cases had a band");
}

/// A dense pattern is refused (the dense LU is used then), and `Op` multiplies the same
/// way stored sparse or dense.
#[test]
fn dense_pattern_refused_and_products_agree() {
    let n = 20;
    assert!(BandLayout::new(n, vec![true; n * n]).is_none());
    let (a, _) = random_case(40, 2, 7);
    let sp = Op::new(&a);
    assert!(matches!(sp, Op::Sparse { .. }));
    let de = Op::Dense(a.clone());
    let mut r = stream(3);
    let x: Vec<f64> = (0..40).map(|_| r()).collect();
    let (mut y1, mut y2) = (vec![1.0; 40], vec![1.0; 40]);
    sp.mul_add(&x, -0.5, &mut y1);
    de.mul_add(&x, -0.5, &mut y2);
    for (p, q) in y1.iter().zip(&y2) {
        assert!((p - q).abs() < 1e-14);
    }
}
