//! The local-period detector of a run-up (src/analysis/runup_period.rs) on synthetic section
//! sequences, where the period is known by construction: a true period 2 whose 1/2X is weak
//! beside the section's drift is found; a whirl near a fraction is refused whatever its size;
//! a whirl within 1 % of 2/5X over 22 revolutions (the quick atlas's oil-whirl s3 dwell) is
//! period 5.

use rotorfault::analysis::runup_period::{
    choose_window, local_periods, stretches, SectionPoint, LOCAL_TOL,
};

/// The orbit's RMS radius of every revolution (m).
const S: f64 = 1e-5;

/// `n` revolutions of section points `p_k = drift(k) + h (cos θ_k, sin θ_k)`, `θ_k = 2πνk + ψ`
/// (a forward sub-harmonic or whirl at ratio `ν`), each with the orbit radius `S`.
fn sequence(n: usize, drift: impl Fn(f64) -> [f64; 2], nu: f64, h: f64) -> Vec<SectionPoint> {
    let psi = 0.7;
    (0..n)
        .map(|k| {
            let x = k as f64;
            let d = drift(x);
            let th = 2.0 * std::f64::consts::PI * nu * x + psi;
            SectionPoint {
                speed_rpm: 3000.0 + 10.0 * x,
                time_s: 0.02 * x,
                point: [d[0] + h * th.cos(), d[1] + h * th.sin()],
                rms: S,
            }
        })
        .collect()
}

/// The mean position moving with the speed (as a journal's on its film): linear at `b` per
/// revolution plus a curvature of `2c` per revolution², in two directions.
fn drift(b: f64, c: f64) -> impl Fn(f64) -> [f64; 2] {
    move |k| [b * k + c * k * k, 0.4 * b * k - 0.6 * c * k * k]
}

fn count(per: &[Option<usize>], q: usize) -> usize {
    per.iter().filter(|&&p| p == Some(q)).count()
}

/// The drift runs 3 orbit radii per revolution, with a curvature `2c = 0.008 s` per
/// revolution²; the 1/2X is 1 % of the drift's step (0.03 s). Lag 1 leaves `4h + 2c ≈ 0.13 s`
/// (not period 1), lag 2 only the drift, `8c = 0.032 s` (within `LOCAL_TOL`): a true period 2
/// with a sub-harmonic weak beside the drift. The contrast of session 9, `r_2 ≤ 0.02 r_1`,
/// refused it (`r_2/r_1 ≈ 0.25`: no period anywhere, window 1); the change of the lag-2
/// second difference from one revolution to the next has no drift and no 1/2X and finds it.
#[test]
fn a_true_period_2_with_a_weak_half_order_beside_the_drift_is_period_2() {
    let (b, c) = (3.0 * S, 0.004 * S);
    let h = 0.01 * b;
    let pts = sequence(60, drift(b, c), 0.5, h);
    let per = local_periods(&pts);
    let w = choose_window(&[], stretches(&pts, &per));
    eprintln!("measured: P2 on {} of 60; {}", count(&per, 2), w.reason);
    assert!(
        4.0 * h + 2.0 * c > LOCAL_TOL * S,
        "not period 1 by construction"
    );
    assert_eq!(count(&per, 2), 60, "{per:?}");
    assert_eq!((w.revs, w.periods.clone()), (2, vec![2]), "{w:?}");
    // The drift alone is period 1 (its curvature 0.008 s per revolution² is below LOCAL_TOL).
    let per = local_periods(&sequence(60, drift(b, c), 0.5, 0.0));
    assert_eq!(count(&per, 1), 60, "{per:?}");
}

/// The same drift with a whirl at 0.458X (oil whirl's) of any size, 10⁻⁴ to 10³ orbit radii:
/// never period 2, and no period of 2 to 6 holds over four periods. Small, it is period 1
/// (`4 sin²(πν) h` below `LOCAL_TOL`); large, lag 2 leaves `4 sin²(2πν) h = 0.27 h`; between,
/// the lag-2 second difference turns by `2πν` from one revolution to the next, which the test
/// sees and the drift does not give.
#[test]
fn a_near_half_whirl_beside_the_same_drift_is_never_period_2() {
    let (b, c) = (3.0 * S, 0.004 * S);
    let mut p1 = 0;
    for e in -16..=12 {
        let h = S * 10f64.powf(e as f64 / 4.0);
        for nu in [0.458, 0.542] {
            let pts = sequence(60, drift(b, c), nu, h);
            let per = local_periods(&pts);
            let w = choose_window(&[], stretches(&pts, &per));
            assert_eq!(count(&per, 2), 0, "ν = {nu}, h = {:.3e} s: {per:?}", h / S);
            assert_eq!(w.revs, 1, "ν = {nu}, h = {:.3e} s: {}", h / S, w.reason);
            p1 += usize::from(count(&per, 1) == 60);
        }
    }
    // The sizes that are period 1 (the small ones) and the others both occur in the scan.
    eprintln!("measured: period 1 throughout at {p1} of 58 sizes");
    assert!(p1 > 4 && p1 < 54, "{p1}");
    // 0.438X as period 5 is refused too (every size).
    for e in -8..=12 {
        let h = S * 10f64.powf(e as f64 / 4.0);
        let pts = sequence(60, drift(0.1 * S, 0.0), 0.438, h);
        let per = local_periods(&pts);
        assert!(
            per.iter().all(|p| p.is_none_or(|q| q == 1)),
            "h = {h:e}: {per:?}"
        );
    }
}

/// A whirl at 0.396X, within 1 % of 2/5X, as large as the orbit, over 22 revolutions of a dwell
/// (the section's mean drifting by 1 % of the orbit per revolution): period 5 throughout, a
/// 5-revolution window, as the quick atlas's oil-whirl s3 dwell (22 revolutions P5).
#[test]
fn a_whirl_within_one_percent_of_two_fifths_over_22_revolutions_is_period_5() {
    let pts = sequence(22, drift(0.01 * S, 0.0), 0.396, S);
    let per = local_periods(&pts);
    let w = choose_window(&[], stretches(&pts, &per));
    eprintln!("measured: {}", w.reason);
    assert_eq!(count(&per, 5), 22, "{per:?}");
    assert_eq!((w.revs, w.periods.clone()), (5, vec![5]), "{w:?}");
    // 0.380X (5 % from 2/5X) is not.
    let per = local_periods(&sequence(22, drift(0.01 * S, 0.0), 0.38, S));
    assert_eq!(count(&per, 5), 0, "{per:?}");
}
