//! The order-tracking window of a run-up from the run's own period
//! (src/analysis/runup_period.rs): signals built with a known period on a ramp get that period
//! as their window, whatever made them; a drifting period-1 signal and a quasi-periodic one
//! keep the one-revolution window, and the reason says which.

use rotorfault::analysis::runup_period::{
    choose_window, local_periods, section_points, stretches, WindowChoice,
};
use rotorfault::solve::speed::SpeedProfile;

/// The window of the record `x(φ)` (y) and `x(φ − π/2)` (z, a forward orbit) on a ramp of
/// 50 → 150 rad/s over 4 s (64 revolutions), sampled at 10 kHz with exact derivatives; `f`
/// returns `(x, dx/dφ)` at shaft angle φ and time t.
fn window_of(orders: &[f64], f: impl Fn(f64, f64) -> (f64, f64)) -> WindowChoice {
    let p = SpeedProfile::ramp(0.0, 50.0, 4.0, 150.0).unwrap();
    let dt = 1e-4;
    let n = 40_001;
    let (mut y, mut vy, mut z, mut vz) = (vec![], vec![], vec![], vec![]);
    for k in 0..n {
        let t = k as f64 * dt;
        let (w, _, phi) = p.at(t);
        let (a, da) = f(phi, t);
        let (b, db) = f(phi - std::f64::consts::FRAC_PI_2, t);
        // dx/dt = dx/dφ · ω (the slow time dependence of the amplitudes is below 1e-3).
        y.push(a);
        vy.push(da * w);
        z.push(b);
        vz.push(db * w);
    }
    let pts = section_points(&p, (0.0, dt), (&y, &vy), (&z, &vz));
    assert!(pts.len() >= 62, "{}", pts.len());
    let per = local_periods(&pts);
    choose_window(orders, stretches(&pts, &per))
}

/// 1X with 3X, growing by half over the run, and a static offset 100 times their size: period 1, window 1.
#[test]
fn a_period_1_run_keeps_the_one_revolution_window() {
    let w = window_of(&[2.0, 3.0], |phi, t| {
        let a = 1e-5 * (1.0 + 0.125 * t);
        (
            a * (phi.cos() + 0.3 * (3.0 * phi).cos()) + 1e-3,
            -a * (phi.sin() + 0.9 * (3.0 * phi).sin()),
        )
    });
    eprintln!("measured: {w:?}");
    assert_eq!(w.revs, 1, "{w:?}");
    assert!(w.periods.is_empty());
    assert!(w.reason.contains("no period"), "{}", w.reason);
    assert!(w.stretches.iter().all(|s| s.period == Some(1)), "{w:?}");
}

/// 1X with a 1/2X half its size: period 2, window 2 (no order asks for it); with 1/3X as well
/// over the second half, 6.
#[test]
fn a_period_2_or_3_run_gets_its_period_as_window() {
    let w = window_of(&[2.0], |phi, _| {
        (
            1e-5 * phi.cos() + 5e-6 * (0.5 * phi + 0.4).cos(),
            -1e-5 * phi.sin() - 2.5e-6 * (0.5 * phi + 0.4).sin(),
        )
    });
    eprintln!("measured: {}", w.reason);
    assert_eq!((w.revs, w.periods.clone()), (2, vec![2]), "{w:?}");
    let w = window_of(&[], |phi, _| {
        (
            1e-5 * phi.cos() + 3e-6 * (phi / 3.0).cos(),
            -1e-5 * phi.sin() - 1e-6 * (phi / 3.0).sin(),
        )
    });
    assert_eq!((w.revs, w.periods.clone()), (3, vec![3]), "{w:?}");
    // P2 over the first half of the angle (≈ 25 revolutions), P3 after (≈ 39).
    let w = window_of(&[], |phi, _| {
        let half = phi < 200.0;
        let (o, h) = if half { (0.5, 4e-6) } else { (1.0 / 3.0, 4e-6) };
        (
            1e-5 * phi.cos() + h * (o * phi).cos(),
            -1e-5 * phi.sin() - h * o * (o * phi).sin(),
        )
    });
    eprintln!("measured: {}", w.reason);
    assert_eq!((w.revs, w.periods.clone()), (6, vec![2, 3]), "{w:?}");
}

/// A whirl at 0.458X (oil whirl's) beside 1X is no period up to 6: window 1, said.
#[test]
fn a_quasi_periodic_run_says_so_and_keeps_the_default_window() {
    let o = 0.458;
    let w = window_of(&[2.0, 3.0], |phi, _| {
        (
            1e-5 * phi.cos() + 2e-5 * (o * phi).cos(),
            -1e-5 * phi.sin() - 2e-5 * o * (o * phi).sin(),
        )
    });
    eprintln!("measured: {}", w.reason);
    assert_eq!(w.revs, 1, "{w:?}");
    assert!(w.stretches.iter().all(|s| s.period.is_none()), "{w:?}");
    assert!(w.reason.contains("no period over 100 %"), "{}", w.reason);
    // 1/2X asked for: its window of 2, and still no period detected.
    assert_eq!(window_of(&[0.5], |phi, _| (phi.cos(), -phi.sin())).revs, 2);
}

/// A whirl at 0.458X growing from 1e-3 to 2 × 1X over the run (7.6 e-foldings, as oil whirl
/// grows in a dwell): while it is a few percent of the orbit its section turns by only 30° per
/// two revolutions and passes the P2 recurrence test, but its lag-2 second difference turns
/// from one revolution to the next, which the contrast refuses (`e_2/r_1 = 2 sin²(2πν)/sin πν`
/// = 0.136 > 0.05; session 9's `r_2/r_1 = sin²(2πν)/sin²(πν)` = 0.069 > 0.02 gave the same):
/// no period, window 1. A true 1/2X growing alike is P2 (window 2) over most of the run.
#[test]
fn a_growing_near_half_whirl_is_not_read_as_period_2() {
    let grow = |t: f64| 1e-8 * (t * (2000f64).ln() / 4.0).exp();
    let whirl = |o: f64| {
        move |phi: f64, t: f64| {
            let h = grow(t);
            (
                1e-5 * phi.cos() + h * (o * phi).cos(),
                -1e-5 * phi.sin() - h * o * (o * phi).sin(),
            )
        }
    };
    let w = window_of(&[2.0, 3.0], whirl(0.458));
    eprintln!("measured: 0.458X {}", w.reason);
    assert_eq!((w.revs, w.periods.clone()), (1, vec![]), "{w:?}");
    let w = window_of(&[2.0, 3.0], whirl(0.5));
    let p2: usize = w
        .stretches
        .iter()
        .filter(|s| s.period == Some(2))
        .map(|s| s.revs[1] - s.revs[0])
        .sum();
    eprintln!("measured: 0.5X {} ({p2} revolutions P2)", w.reason);
    assert_eq!((w.revs, w.periods.clone()), (2, vec![2]), "{w:?}");
}
