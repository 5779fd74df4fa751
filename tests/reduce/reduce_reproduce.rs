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

/// The other two points where `reproduce ma2013 --quick` differs between `auto` and `off`
/// (session 6, release binaries of 398bf3a): condition 1, λ = 1 (auto `chaotic`, off `P1`;
/// seed P1) and condition 2, γ = 5 (auto `transient`, off `undetermined`; seed P16). They are
/// **borderline**: the full model's own verdict moves under a relative change of 1e-12 of the
/// start, a million times smaller than the reduction's certified error (~7e-7), so no model
/// accurate to 1e-7 can be expected to give the full model's verdict there.
/// - c1 λ = 1: a stable P1 orbit (shooting: max |μ| = 0.7766, the same on both models)
///   coexists with a chaotic attractor (λ ≈ 1.1–1.2 /rev on both), and the start lies on the
///   fractal boundary of their basins. Measured, start × (1 + ε), ε = 0, +1e-12, −1e-12, +1e-10,
///   −1e-10, +1e-8, −1e-8: full `transient, chaotic, P1, P1, P1, P1, P1`; reduced `chaotic,
///   chaotic, P1, P1, P1, P1, P1`. (The unperturbed full verdict is `P1` in the CLI binary and
///   `transient` in this test binary: the two builds differ at round-off, which is enough.)
/// - c2 γ = 5 (8400 r/min): a weakly chaotic / quasi-periodic motion with λ within 0.01 /rev of
///   0 (the zero band of the verdict) and 0–1 K ≈ 0.94–0.99. Full: `undetermined, transient,
///   undetermined, quasi-periodic, undetermined, undetermined, transient`; reduced:
///   `quasi-periodic, chaotic, chaotic, quasi-periodic, chaotic, undetermined, chaotic`.
///
/// The test runs the full model from the seven starts at both points and needs two verdicts.
/// Session 10 (the event refinement's new start moved the trajectories at round-off): c1 λ = 1
/// `P1` ×5, then `chaotic`, `undetermined` at ±1e-8; c2 γ = 5 `chaotic, undetermined,
/// chaotic, undetermined, undetermined, undetermined, …`.
/// The relative perturbations of the start tried at each point.
const STARTS: [f64; 7] = [0.0, 1e-12, -1e-12, 1e-10, -1e-10, 1e-8, -1e-8];

#[test]
fn the_other_differing_points_are_borderline_for_the_full_model() {
    let all = studies();
    let cases = [("c1-lambda", 1.0), ("c2-gamma", 5.0)];
    let jobs: Vec<(&str, f64, f64)> = cases
        .iter()
        .flat_map(|&(id, v)| STARTS.map(move |e| (id, v, e)))
        .collect();
    let out: Vec<(&str, f64, f64, String)> = jobs
        .par_iter()
        .map(|&(id, value, eps)| {
            let study = all.iter().find(|s| s.id == id).unwrap();
            let (model, speed) = model_for(study, value, &Variant::default()).unwrap();
            let mut spec = quick(speed, ReduceChoice::Off);
            if eps != 0.0 {
                let sys = model.system(speed * std::f64::consts::PI / 30.0);
                let x0 =
                    rotorfault::solve::initial_state(&sys, &Initial::LinearSteadyState).unwrap();
                let n = sys.n();
                let u: Vec<f64> = x0[..n].iter().map(|x| x * (1.0 + eps)).collect();
                spec.initial = Initial::Given {
                    u,
                    v: x0[n..].to_vec(),
                };
            }
            let r = run_point(&model, &spec).unwrap();
            (id, value, eps, r.classification.verdict.to_string())
        })
        .collect();
    eprintln!("{out:#?}");
    for &(id, _) in &cases {
        let v: Vec<&String> = out.iter().filter(|r| r.0 == id).map(|r| &r.3).collect();
        assert!(v.iter().any(|x| x != &v[0]), "{id}: {v:?}");
    }
}
