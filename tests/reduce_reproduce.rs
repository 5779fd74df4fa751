//! `reproduce ma2013` gives the same verdicts with `--reduce auto` and `--reduce off`: one point
//! of every study (periodic, P-n, quasi-periodic and chaotic ones), at the `--quick` fidelity of
//! the reproduction (the whole table is compared by `scripts/bench_reduce.sh`).
use rayon::prelude::*;
use rotorfault::reproduce::ma2013::{model_for, studies, Variant};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::reduce::{ModelKind, ReduceChoice};
use rotorfault::solve::Initial;

/// The study runs of `reproduce ma2013 --quick`.
fn quick(speed: f64, choice: ReduceChoice) -> RunSpec {
    let mut s = RunSpec::new(speed);
    s.initial = Initial::LinearSteadyState;
    s.transient = 200;
    s.revs = 1000;
    s.lyapunov_revs = 200;
    s.reduce.choice = choice;
    s
}

#[test]
fn same_verdicts_with_and_without_reduction() {
    let picks = [
        ("c1-lambda", 2.0),
        ("c1-lambda-clearance", 3.0),
        ("c1-gamma", 3.0),
        ("c2-lambda", 4.0),
        ("c2-lambda-clearance", 2.0),
        ("c2-gamma", 2.5),
    ];
    let all = studies();
    let rows: Vec<_> = picks
        .par_iter()
        .map(|&(id, value)| {
            let study = all.iter().find(|s| s.id == id).unwrap();
            let (model, speed) = model_for(study, value, &Variant::default()).unwrap();
            let off = run_point(&model, &quick(speed, ReduceChoice::Off)).unwrap();
            let auto = run_point(&model, &quick(speed, ReduceChoice::Auto)).unwrap();
            (
                id,
                value,
                off.classification.verdict.to_string(),
                auto.classification.verdict.to_string(),
                auto.model.clone(),
            )
        })
        .collect();
    let fmt = rows
        .iter()
        .map(|r| format!("{r:?}"))
        .collect::<Vec<_>>()
        .join("\n");
    eprintln!("{fmt}");
    for (_, _, off, auto, _) in &rows {
        assert_eq!(off, auto, "{fmt}");
    }
    // Condition 1 points reduce at the default tolerance (24 coordinates, certificate ≤ 7e-7).
    let reduced = rows
        .iter()
        .filter(|r| r.4.kind == ModelKind::Reduced)
        .count();
    assert!(reduced >= 3, "{fmt}");
}

/// Where the two verdicts differ (condition 1 with δ1, λ = 1: full `transient`, reduced `P1`),
/// the full model's own verdict moves under a perturbation of the start far smaller than the
/// reduction's: the point sits on a long transient whose end no 1e-7-accurate model can place.
#[test]
fn where_verdicts_differ_the_full_model_is_not_robust_either() {
    let all = studies();
    let study = all.iter().find(|s| s.id == "c1-lambda-clearance").unwrap();
    let (model, speed) = model_for(study, 1.0, &Variant::default()).unwrap();
    let spec = quick(speed, ReduceChoice::Off);
    let base = run_point(&model, &spec).unwrap();
    let sys = model.system(speed * std::f64::consts::PI / 30.0);
    let x0 = rotorfault::solve::initial_state(&sys, &Initial::LinearSteadyState).unwrap();
    let n = sys.n();
    let mut verdicts = vec![base.classification.verdict.to_string()];
    for eps in [1e-9, -1e-9] {
        let u: Vec<f64> = x0[..n].iter().map(|x| x * (1.0 + eps)).collect();
        let v = x0[n..].to_vec();
        let mut s = spec.clone();
        s.initial = Initial::Given { u, v };
        verdicts.push(
            run_point(&model, &s)
                .unwrap()
                .classification
                .verdict
                .to_string(),
        );
    }
    eprintln!("{verdicts:?}");
    assert!(verdicts.iter().any(|v| v != &verdicts[0]), "{verdicts:?}");
}
