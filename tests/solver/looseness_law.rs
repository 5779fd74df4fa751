//! The seed's looseness law against its equations written out here (Ma et al. 2013, Eqs. 2–4;
//! `docs/theory.md`): the restoring force of the pedestal support at points of every regime, and
//! the regime on each threshold. The library's `force` and `regime_at` are compared with these
//! closed forms, not with themselves (issue #18: a flipped offset or a wrong tie rule must fail
//! here, not only in the library's own unit tests).
use rotorfault::fault::{Functional, Looseness, LoosenessModel};

const KB: f64 = 2e8;
const CB: f64 = 200.0;
const KB1: f64 = 2e4;
const CB1: f64 = 125.0;
const KB2: f64 = 1e6;
const CB2: f64 = 50.0;
const D1: f64 = 1e-3;

fn law(model: LoosenessModel, clearance: f64) -> rotorfault::fault::SwitchingLaw {
    Looseness {
        model,
        kb: KB,
        cb: CB,
        kb1: KB1,
        cb1: CB1,
        kb2: KB2,
        cb2: CB2,
        clearance,
    }
    .law("test", Functional::dof(0))
}

/// Eq. 2 (full law): `k_b y + c_b ẏ` below 0 (pedestal pressed on the base), `k_b1 y + c_b1 ẏ`
/// inside the clearance, `k_b1 y + k_b2 (y − δ1) + (c_b1 + c_b2) ẏ` beyond it.
fn eq2(y: f64, yd: f64) -> f64 {
    if y < 0.0 {
        KB * y + CB * yd
    } else if y < D1 {
        KB1 * y + CB1 * yd
    } else {
        KB1 * y + KB2 * (y - D1) + (CB1 + CB2) * yd
    }
}

/// Eqs. 3/4 (simplified law): `k_b1, c_b1` inside `[0, δ1)`, `k_b, c_b` elsewhere.
fn eq34(y: f64, yd: f64) -> f64 {
    if (0.0..D1).contains(&y) {
        KB1 * y + CB1 * yd
    } else {
        KB * y + CB * yd
    }
}

const POINTS: [(f64, f64); 7] = [
    (-2e-4, 0.3),
    (-1e-9, -0.1),
    (1e-9, 0.2),
    (4e-4, -0.5),
    (9.99e-4, 0.05),
    (1.001e-3, -0.05),
    (3e-3, 0.7),
];

#[test]
fn full_law_force_is_eq2_in_every_regime() {
    let l = law(LoosenessModel::Full, D1);
    let mut worst: f64 = 0.0;
    for (y, yd) in POINTS {
        let (got, want) = (l.force(y, yd), eq2(y, yd));
        worst = worst.max((got - want).abs() / want.abs());
    }
    // Measured 5.5e-15 (2026-12-15, the roundings of k s + c ṡ + f0); ~3x. A flipped offset
    // gives 2 k_b2 δ1 = 2000 N (~10⁰ relative).
    eprintln!("measured: looseness_law full law vs Eq. 2, max relative error {worst:.3e}");
    assert!(worst < 2e-14, "{worst}");
    // Continuous at δ1 (Eq. 2 is), where the simplified law jumps by (k_b − k_b1)·δ1.
    let jump = l.force(D1 * (1.0 + 1e-12), 0.0) - l.force(D1 * (1.0 - 1e-12), 0.0);
    assert!(jump.abs() < 1e-3, "{jump}");
}

#[test]
fn simplified_law_force_is_eq3_4_in_every_regime() {
    let l = law(LoosenessModel::Simplified, D1);
    let mut worst: f64 = 0.0;
    for (y, yd) in POINTS {
        let (got, want) = (l.force(y, yd), eq34(y, yd));
        worst = worst.max((got - want).abs() / want.abs());
    }
    eprintln!("measured: looseness_law simplified law vs Eqs. 3/4, max relative error {worst:.3e}");
    // Measured 0 (2026-12-15): each regime is one product and sum, as written here.
    assert!(worst < 2e-14, "{worst}");
}

/// On a threshold `s = τ` the regime is the one the motion enters: above for `ṡ > 0`, below for
/// `ṡ < 0`, and for `ṡ = 0` the upper one (regime `r` holds on `τ_r ≤ s < τ_{r+1}`).
#[test]
fn the_regime_on_a_threshold_follows_the_velocity() {
    let l = law(LoosenessModel::Full, D1);
    for (th, tau) in [(0usize, 0.0), (1, D1)] {
        assert_eq!(l.regime_at(tau, 1.0), th + 1, "τ = {tau}, ṡ > 0");
        assert_eq!(l.regime_at(tau, -1.0), th, "τ = {tau}, ṡ < 0");
        assert_eq!(l.regime_at(tau, 0.0), th + 1, "τ = {tau}, ṡ = 0");
    }
    // The infinite clearance keeps two regimes: no threshold at +∞.
    let l = law(LoosenessModel::Simplified, f64::INFINITY);
    assert_eq!(l.n_regimes(), 2);
    assert_eq!(l.force(1.0, 0.0), KB1);
}
