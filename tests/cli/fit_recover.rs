//! `fit` recovers known parameters of the seed rig from its own critical speeds, and reports what
//! two targets cannot determine about three parameters.
//!
//! The oracle is the shipped rig itself: its critical speeds (computed once, unperturbed) are
//! the targets; the fit starts from span lengths perturbed by ±20 % and must return the shipped
//! lengths.

use rotorfault::fit::{self, lm, Evaluation, Problem};
use rotorfault::linear::critical_speeds_with;
use rotorfault::model::case::Direction;
use rotorfault::model::{CaseSource, LinearSupport, Model};
use std::path::Path;

const OUTER: &str = "shaft[0].length,shaft[2].length";
const INNER: &str = "shaft[1].length";
const L_OUTER: f64 = 0.0228;
const L_INNER: f64 = 0.015;

fn seed() -> CaseSource {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ma2013.toml");
    CaseSource::from_file(&p).unwrap()
}

/// The shipped rig's first two critical speeds (as `rotorfault critical` computes them).
fn own_criticals() -> [f64; 2] {
    let model = Model::from_case(&seed().case().unwrap()).unwrap();
    let c = critical_speeds_with(&model, 1.0, 12000.0, LinearSupport::Contact).unwrap();
    [c[0], c[1]]
}

fn problem(sets: &[String], params: &[&str], c: [f64; 2]) -> Problem {
    let mut source = seed();
    for s in sets {
        source.set(s).unwrap();
    }
    Problem {
        source,
        params: params
            .iter()
            .map(|s| fit::parse_param(s).unwrap())
            .collect(),
        targets: vec![
            // Sigma 1 r/min: weighted residuals are r/min.
            fit::parse_target(&format!("critical[1]={}±1", c[0])).unwrap(),
            fit::parse_target(&format!("critical[2]={}±1", c[1])).unwrap(),
        ],
        evaluation: Evaluation {
            support: LinearSupport::Contact,
            speeds_rpm: vec![],
            direction: Direction::Y,
        },
        settings: lm::Settings::default(),
    }
}

fn span_sets(outer: f64, inner: f64) -> Vec<String> {
    vec![
        format!("shaft[0].length={outer}"),
        format!("shaft[2].length={outer}"),
        format!("shaft[1].length={inner}"),
    ]
}

#[test]
fn spans_perturbed_20_percent_fit_back_to_1e6() {
    rotorfault::deterministic();
    let c = own_criticals();
    let params = [format!("{OUTER}=0.01:0.05"), format!("{INNER}=0.005:0.03")];
    let params: Vec<&str> = params.iter().map(String::as_str).collect();
    for (fo, fi) in [(1.2, 0.8), (0.8, 1.2)] {
        let p = problem(&span_sets(L_OUTER * fo, L_INNER * fi), &params, c);
        let r = fit::fit(&p).unwrap();
        assert!(r.converged, "{:?}", r.stop);
        let eo = r.params[0].value / L_OUTER - 1.0;
        let ei = r.params[1].value / L_INNER - 1.0;
        eprintln!(
            "start ({fo}, {fi}): relative errors {eo:e}, {ei:e}; {:?}",
            r.stop
        );
        // Measured: |error| ≈ 1e-10 (critical speeds are located to ~1e-10 relative); the
        // issue asks for 1e-6.
        assert!(
            eo.abs() < 1e-6 && ei.abs() < 1e-6,
            "({fo}, {fi}): {eo:e} {ei:e}"
        );
        assert!(r.undetermined.is_empty());
        assert!(r.params.iter().all(|p| p.standard_error.is_some()));
        assert_eq!(r.singular_values.len(), 2);
        for t in &r.targets {
            // Measured ≤ 2e-9 r/min.
            assert!(
                t.weighted_residual.abs() < 1e-6,
                "{}: {}",
                t.name,
                t.weighted_residual
            );
        }
    }
}

#[test]
fn three_parameters_two_targets_report_the_undetermined_direction() {
    rotorfault::deterministic();
    let c = own_criticals();
    let params = [
        format!("{OUTER}=0.01:0.05"),
        format!("{INNER}=0.005:0.03"),
        "shaft[0].od,shaft[1].od,shaft[2].od=0.006:0.016".to_string(),
    ];
    let params: Vec<&str> = params.iter().map(String::as_str).collect();
    let p = problem(&span_sets(L_OUTER * 1.1, L_INNER * 0.9), &params, c);
    let r = fit::fit(&p).unwrap();
    assert!(r.converged, "{:?}", r.stop);
    for t in &r.targets {
        assert!(
            t.weighted_residual.abs() < 1e-6,
            "{}: {}",
            t.name,
            t.weighted_residual
        );
    }
    // Two targets, three parameters: one direction in (ln L_outer, ln L_inner, ln d) is
    // undetermined, and it involves every parameter, so none has a standard error.
    assert_eq!(r.singular_values.len(), 3);
    assert_eq!(r.singular_values[2], 0.0);
    assert_eq!(r.undetermined.len(), 1);
    let v = &r.undetermined[0].components;
    assert!(v.iter().all(|c| c.abs() > 0.05), "{v:?}");
    assert!(r.params.iter().all(|p| p.standard_error.is_none()));
    // Second oracle, the beam scaling law: with the disc masses dominating, ω² ∝ EI/(m L³) ∝
    // d⁴/L³, so both speeds stay put along (1, 1, 3/4) in (ln L_o, ln L_i, ln d). Bearings,
    // shear and the shaft's own mass bend the direction a little: measured deviation 0.031.
    let sign = v[0].signum();
    let law = [1.0, 1.0, 0.75].map(|c: f64| c / 2.5625f64.sqrt() * sign);
    let dev = v
        .iter()
        .zip(law)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(dev < 0.1, "{v:?} vs {law:?}");

    // The direction is real, not an artefact of the SVD: moving the fitted rig 1 % along it
    // leaves both critical speeds nearly unchanged (second order), while 1 % along the best
    // determined parameter (the diameter alone) moves them at first order.
    let fitted: Vec<f64> = r.params.iter().map(|p| p.value).collect();
    let moved = |d: &[f64], eps: f64| -> Vec<f64> {
        let q: Vec<f64> = fitted
            .iter()
            .zip(d)
            .map(|(p, c)| p * (eps * c).exp())
            .collect();
        p.values_at(&q).unwrap()
    };
    let along_null = moved(v, 0.01);
    let along_d = moved(&[0.0, 0.0, 1.0], 0.01);
    eprintln!("direction {v:?}: {along_null:?} vs {along_d:?} (targets {c:?})");
    let rel = |x: &[f64]| {
        x.iter()
            .zip(&c)
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max)
    };
    // Measured: 5.9e-6 along the null direction against 1.9e-2 along ln d.
    assert!(rel(&along_null) < 2e-5, "{along_null:?}");
    assert!(rel(&along_d) > 3e-3, "{along_d:?}");
}
