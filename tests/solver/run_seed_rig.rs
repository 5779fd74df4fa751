//! One run end to end on the seed rig: the linear limit's verdict and Lyapunov exponent.
use crate::common;

use common::*;
use rotorfault::linear::modal;
use rotorfault::model::{LinearSupport, Model};
use rotorfault::run::{run_point, RunSpec};

/// Lyapunov exponent of the linear limit against max Re λ: measured 1.7e-2 relative
/// (2026-12-15; 250 averaged revolutions, the run is short), 3x.
const TOL_LINEAR: f64 = 0.05;

/// No switching (k_b1 = k_b, c_b1 = c_b): the motion is the linear P1 response and the largest
/// Lyapunov exponent is the largest real part of the system's eigenvalues.
#[test]
fn linear_limit_is_p1_with_the_eigenvalue_exponent() {
    let mut case = seed_case();
    case.pedestal[0].support.kb1 = Some(2e8);
    case.pedestal[0].support.cb1 = Some(200.0);
    let model = Model::from_case(&case).unwrap();
    let mut spec = RunSpec::new(1680.0);
    spec.transient = 100;
    spec.revs = 200;
    spec.lyapunov_revs = 600;
    let r = run_point(&model, &spec).unwrap();
    assert_eq!(
        r.classification.verdict.to_string(),
        "P1",
        "{}",
        r.classification.reason
    );
    // The pedestal still crosses y_p = 0 (twice per revolution); the regimes are identical.
    let m = modal(
        &model,
        1680.0 * std::f64::consts::PI / 30.0,
        LinearSupport::Contact,
    )
    .unwrap();
    let max_re = m
        .modes
        .iter()
        .map(|md| md.eigenvalue.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let l = r.lyapunov.unwrap();
    let rel = (l.per_s - max_re).abs() / max_re.abs();
    eprintln!(
        "Lyapunov {} /s vs max Re λ {max_re} /s: rel {rel:e}",
        l.per_s
    );
    assert!(rel < TOL_LINEAR, "{} vs {max_re}", l.per_s);
    // 200 recorded revolutions: the 600-revolution average is shortened and the 0–1 test
    // skipped, and the run says so.
    eprintln!("warnings: {:?}", r.warnings);
    assert!(
        r.warnings.iter().any(|w| w.contains("averaged over")),
        "{:?}",
        r.warnings
    );
    assert!(
        r.warnings.iter().any(|w| w.contains("0–1 test skipped")),
        "{:?}",
        r.warnings
    );
}

/// The seed rig at 1680 r/min, λ = 4 (`simulate cases/ma2013.toml --speed 1680`): a P1 orbit.
/// Its Poincaré samples are constant to round-off (5e-12 of the orbit), so the 0–1 test must
/// call the observable constant (K = 0), not correlate round-off (it gave K = −0.54 when
/// "constant" was judged against |mean|).
#[test]
fn p1_orbit_gives_a_constant_zero_one_observable() {
    let model = Model::from_case(&seed_case()).unwrap();
    let mut spec = RunSpec::new(1680.0);
    spec.lyapunov = false;
    let r = run_point(&model, &spec).unwrap();
    assert_eq!(r.classification.verdict.to_string(), "P1");
    let z = r.evidence.zero_one.clone().unwrap();
    eprintln!("0–1: {z:?}");
    assert!(z.constant, "{z:?}");
    assert_eq!(z.k, 0.0);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    // The shooting check carries every multiplier, the largest |μ| = 0.776 (docs).
    let f = r.evidence.floquet.as_ref().unwrap();
    assert!(f.converged);
    let max = f
        .multipliers
        .iter()
        .map(|m| m.0.hypot(m.1))
        .fold(0.0, f64::max);
    assert!((max - 0.7759).abs() < 5e-4, "{max}");
}

/// Newmark cannot give a Lyapunov exponent or a Floquet check: asked for, their absence is a
/// warning, not silence.
#[test]
fn newmark_run_warns_about_what_it_cannot_deliver() {
    let model = Model::from_case(&seed_case()).unwrap();
    let mut spec = RunSpec::new(1680.0);
    spec.method = rotorfault::solve::Method::Newmark {
        steps_per_period: 256,
    };
    spec.revs = 10;
    spec.transient = 0;
    let r = run_point(&model, &spec).unwrap();
    eprintln!("warnings: {:?}", r.warnings);
    assert!(r.lyapunov.is_none() && r.evidence.floquet.is_none());
    for what in [
        "no Lyapunov exponent",
        "no Floquet check",
        "0–1 test skipped",
    ] {
        assert!(
            r.warnings.iter().any(|w| w.contains(what)),
            "{what}: {:?}",
            r.warnings
        );
    }
}

/// The implicit integrator's Floquet check (shooting on its discrete-tangent monodromy) against
/// the exact propagator's on the same P1 orbit (λ = 4, 1680 r/min), multipliers sorted by
/// modulus. Measured (2026-12-24, reduced model, 24 coordinates): the largest |μ| 0.7758678406
/// against 0.7758678051 (3.6e-8), the worst of all the moduli 2.8e-6 apart (a small one; the
/// full model's largest: 0.7758678045). Bounds 1e-6 on the largest, 1e-5 on every one.
#[test]
fn implicit_floquet_check_has_the_exact_multipliers() {
    use rotorfault::solve::{ImplicitOptions, Method};
    let model = Model::from_case(&seed_case()).unwrap();
    let run = |method: Method| {
        let mut spec = RunSpec::new(1680.0);
        spec.lyapunov = false;
        spec.revs = 100;
        spec.method = method;
        let r = run_point(&model, &spec).unwrap();
        assert_eq!(r.classification.verdict.to_string(), "P1");
        assert!(
            r.warnings.iter().all(|w| !w.contains("Floquet")),
            "{:?}",
            r.warnings
        );
        let f = r.evidence.floquet.clone().expect("a Floquet check");
        assert!(f.converged && f.period == 1, "{f:?}");
        let mut m: Vec<(f64, f64)> = f.multipliers.clone();
        m.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
        (r.method, m)
    };
    let (me, exact) = run(Method::Exact);
    let (mi, implicit) = run(Method::Implicit(ImplicitOptions::default()));
    assert_eq!((me, mi), ("exact", "implicit"));
    assert_eq!(exact.len(), implicit.len());
    let worst = exact
        .iter()
        .zip(&implicit)
        .map(|(a, b)| a.0.hypot(a.1) - b.0.hypot(b.1))
        .fold(0.0f64, |w, d| w.max(d.abs()));
    eprintln!(
        "measured: largest |μ| exact {:.10}, implicit {:.10}; worst |μ| difference {worst:.1e}",
        exact[0].0.hypot(exact[0].1),
        implicit[0].0.hypot(implicit[0].1)
    );
    let largest = (exact[0].0.hypot(exact[0].1) - implicit[0].0.hypot(implicit[0].1)).abs();
    assert!(largest < 1e-6, "{largest:e}");
    assert!(worst < 1e-5, "{worst:e}");
}
