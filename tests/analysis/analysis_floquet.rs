//! Floquet classification: stability and the bifurcation announced by critical multipliers.

use rotorfault::analysis::floquet::{classify_multipliers, Bifurcation, FloquetOptions};

fn opts() -> FloquetOptions {
    FloquetOptions::default()
}

#[test]
fn all_inside_is_stable_without_critical() {
    let mu = [(0.5, 0.2), (0.5, -0.2), (-0.9, 0.0), (0.01, 0.0)];
    let c = classify_multipliers(&mu, &opts());
    assert!(c.stable);
    assert!(c.critical.is_empty());
    assert!((c.max_modulus - 0.9).abs() < 1e-15);
    assert_eq!(c.n_used, 4);
}

#[test]
fn plus_one_is_cyclic_fold() {
    let c = classify_multipliers(&[(1.0005, 0.0), (0.3, 0.0)], &opts());
    assert!(!c.stable);
    assert_eq!(c.critical.len(), 1);
    assert_eq!(c.critical[0].kind, Bifurcation::CyclicFold);
    assert!(c.critical[0].outside);
}

#[test]
fn minus_one_is_period_doubling_even_just_inside() {
    let c = classify_multipliers(&[(-0.9995, 1e-7), (0.2, 0.0)], &opts());
    assert!(c.stable);
    assert_eq!(c.leading_bifurcation(), Some(Bifurcation::PeriodDoubling));
    assert!(!c.critical[0].outside);
}

#[test]
fn complex_pair_is_one_neimark_sacker() {
    let (r, t) = (1.0002f64, 1.0f64);
    let mu = [
        (r * t.cos(), r * t.sin()),
        (r * t.cos(), -r * t.sin()),
        (0.1, 0.0),
    ];
    let c = classify_multipliers(&mu, &opts());
    assert!(!c.stable);
    assert_eq!(c.critical.len(), 1, "{:?}", c.critical);
    let m = c.critical[0];
    assert_eq!(m.kind, Bifurcation::NeimarkSacker);
    assert!(m.im > 0.0);
    assert!((m.angle - 1.0).abs() < 1e-12);
}

#[test]
fn critical_sorted_by_modulus() {
    let mu = [(-0.9999, 0.0), (1.01, 0.0), (0.0, 0.9995), (0.0, -0.9995)];
    let c = classify_multipliers(&mu, &opts());
    let kinds: Vec<_> = c.critical.iter().map(|m| m.kind).collect();
    assert_eq!(
        kinds,
        [
            Bifurcation::CyclicFold,
            Bifurcation::PeriodDoubling,
            Bifurcation::NeimarkSacker
        ]
    );
}

#[test]
fn faer_c64_and_pairs_agree() {
    let pairs = [(0.99995, 0.0), (0.3, 0.4), (0.3, -0.4)];
    let c64: Vec<faer::c64> = pairs
        .iter()
        .map(|&(re, im)| faer::c64::new(re, im))
        .collect();
    assert_eq!(
        classify_multipliers(&pairs, &opts()),
        classify_multipliers(&c64, &opts())
    );
}

#[test]
fn autonomous_drops_the_trivial_multiplier() {
    let mu = [(1.0 + 1e-9, 0.0), (0.7, 0.0)];
    let forced = classify_multipliers(&mu, &opts());
    assert!(!forced.stable, "a forced system keeps every multiplier");
    let auto = classify_multipliers(
        &mu,
        &FloquetOptions {
            autonomous: true,
            ..opts()
        },
    );
    assert!(auto.stable);
    assert_eq!(auto.n_used, 1);
    assert!(auto.critical.is_empty());
}

#[test]
fn non_finite_multiplier_is_unstable() {
    let c = classify_multipliers(&[(f64::NAN, 0.0), (0.5, 0.0)], &opts());
    assert!(!c.stable);
    assert!(c.max_modulus.is_infinite());
}

#[test]
fn serialises_kinds_in_kebab_case() {
    let c = classify_multipliers(&[(-1.01, 0.0)], &opts());
    let s = serde_json::to_string(&c).unwrap();
    assert!(s.contains("\"period-doubling\""), "{s}");
}
