//! One run end to end on the seed rig: the linear limit's verdict and Lyapunov exponent.
mod common;

use common::*;
use rotorfault::linear::modal;
use rotorfault::model::{LinearSupport, Model};
use rotorfault::run::{run_point, RunSpec};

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
    eprintln!("Lyapunov {} /s vs max Re λ {max_re} /s", l.per_s);
    assert!(
        (l.per_s - max_re).abs() < 0.05 * max_re.abs(),
        "{} vs {max_re}",
        l.per_s
    );
}
