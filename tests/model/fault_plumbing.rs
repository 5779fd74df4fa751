//! The `[[fault]]` path end to end: a model whose force elements sit outside its piecewise
//! system runs on the implicit integrator (`--method auto`), refuses the exact one, and gives
//! the same motion as the exact propagator when the element is the pedestal's own law.
use crate::common;

use std::sync::Arc;

use common::*;
use rotorfault::fault::SwitchingElement;
use rotorfault::model::{Model, Support};
use rotorfault::run::{run_point, RunResult, RunSpec};
use rotorfault::solve::reduce::{ModelKind, ReduceChoice};
use rotorfault::solve::{ImplicitOptions, Initial, Method};

/// Exact vs implicit (rtol 1e-8) Poincaré points over 30 revolutions from rest: measured
/// 5.7e-8 of the orbit size (2026-12-15); 3x.
const TOL_SAME_LAW: f64 = 2e-7;

fn spec(method: Method) -> RunSpec {
    let mut s = RunSpec::new(1680.0);
    s.transient = 0;
    s.revs = 30;
    s.samples_per_rev = 64;
    s.initial = Initial::Zero;
    s.lyapunov = false;
    s.floquet = false;
    s.method = method;
    // Both runs on the full model: this compares the engines, not the reduction.
    s.reduce.choice = ReduceChoice::Off;
    s
}

/// Largest distance between the once-per-revolution points of `a` and `b`, relative to the
/// size of `b`'s orbit.
fn section_gap(a: &RunResult, b: &RunResult) -> f64 {
    let size = b.peak_to_peak[0].hypot(b.peak_to_peak[1]);
    a.poincare
        .iter()
        .zip(&b.poincare)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) / size)
        .fold(0.0, f64::max)
}

/// The seed rig's looseness law moved from the pedestal into `model.faults`.
fn law_as_fault() -> (Model, Model) {
    let model = Model::from_case(&seed_case()).unwrap();
    let law = model.system(0.0).laws[0].clone();
    let mut moved = model.clone();
    moved.pedestals[0].support = Support::Linear { k: 0.0, c: 0.0 };
    moved.faults.push(Arc::new(SwitchingElement::new(law)));
    (model, moved)
}

#[test]
fn a_fault_element_runs_implicit_and_matches_the_exact_law() {
    let (model, moved) = law_as_fault();
    let io = ImplicitOptions {
        rtol: 1e-8,
        atol: 1e-12,
        h_max: None,
    };
    let exact = run_point(&model, &spec(Method::Exact)).unwrap();
    let implicit = run_point(&moved, &spec(Method::Auto(io))).unwrap();
    assert_eq!(exact.method, "exact");
    assert_eq!(implicit.method, "implicit");
    let worst = section_gap(&implicit, &exact);
    eprintln!("worst Poincaré difference / orbit size: {worst:e}");
    assert!(worst < TOL_SAME_LAW, "{worst:e}");
    // The run says what it could not give.
    assert!(
        implicit.warnings.iter().all(|w| !w.contains("Newmark")),
        "{:?}",
        implicit.warnings
    );
}

#[test]
fn a_fault_refuses_the_exact_propagator_by_name() {
    let (_, moved) = law_as_fault();
    let err = run_point(&moved, &spec(Method::Exact))
        .unwrap_err()
        .to_string();
    assert!(err.contains("implicit integrator only"), "{err}");
    assert!(err.contains("pedestal \"right\" support"), "{err}");
}

/// With the exact method resolved from `auto`, the run reports no missing Lyapunov exponent
/// or Floquet check (it used to warn "the Newmark integrator has no tangent dynamics" on every
/// default run).
#[test]
fn auto_resolving_to_exact_warns_of_nothing_missing() {
    let model = Model::from_case(&seed_case()).unwrap();
    let mut s = spec(Method::Auto(ImplicitOptions::default()));
    s.lyapunov = true;
    s.floquet = true;
    s.lyapunov_revs = 10;
    let r = run_point(&model, &s).unwrap();
    assert_eq!(r.method, "exact");
    assert!(r.lyapunov.is_some());
    assert!(
        r.warnings
            .iter()
            .all(|w| !w.contains("no Lyapunov") && !w.contains("no Floquet")),
        "{:?}",
        r.warnings
    );
}

/// A model with faults chooses its model on its nonlinear system (`reduce::choose_nonlinear`).
/// Here the pedestal's law is a fault element on a pedestal with no support of its own: the
/// certificate takes the law from the element itself and covers every regime of it (the free
/// pedestal mass of the open regime included; before session 14 the law was missing there and
/// no basis passed). `auto` reduces, says what it certified, and the reduced run follows the
/// full one.
#[test]
fn a_model_with_faults_chooses_its_model_and_says_why() {
    let (_, moved) = law_as_fault();
    let mut s = spec(Method::Auto(ImplicitOptions::default()));
    s.revs = 10;
    let full = run_point(&moved, &s).unwrap();
    assert_eq!(full.model.kind, ModelKind::Full);
    s.reduce.choice = ReduceChoice::Auto;
    let r = run_point(&moved, &s).unwrap();
    assert_eq!(r.model.kind, ModelKind::Reduced, "{:?}", r.model);
    assert!(r.model.certified_error <= 1e-6, "{:?}", r.model);
    let certifies = r.model.certifies.clone().unwrap_or_default();
    assert!(
        certifies.contains("every regime of the 1 piecewise-affine laws"),
        "{certifies}"
    );
    let worst = section_gap(&r, &full);
    // Measured 3.4e-6 (35 coordinates; the integrator's rtol is 1e-6).
    eprintln!(
        "measured: {} coordinates, {worst:e} of the orbit",
        r.model.coordinates
    );
    assert!(worst < 3e-5, "{worst:e}");
}
