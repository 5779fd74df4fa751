//! `[[fault]]` cases reduced in `run_point` (`simulate`, `sweep`): the rub and the crack on
//! their certified reduced models against the full ones, point by point.
use std::path::Path;

use rotorfault::model::load::load_case;
use rotorfault::model::Model;
use rotorfault::run::{run_point, RunResult, RunSpec};
use rotorfault::solve::reduce::{ModelKind, ReduceChoice};
use rotorfault::solve::{ImplicitOptions, Initial, Method};

fn model(case: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("cases/{case}.toml"));
    Model::from_case(&load_case(&path, &[]).unwrap()).unwrap()
}

fn run(m: &Model, rpm: f64, node: usize, choice: ReduceChoice) -> RunResult {
    let mut s = RunSpec::new(rpm);
    s.node = node;
    s.transient = 200;
    s.revs = 20;
    s.samples_per_rev = 64;
    s.initial = Initial::Zero;
    s.lyapunov = false;
    s.floquet = false;
    s.method = Method::Auto(ImplicitOptions::default());
    s.reduce.choice = choice;
    run_point(m, &s).unwrap()
}

/// Largest difference of the once-per-revolution points, relative to the orbit's size.
fn section_error(a: &RunResult, b: &RunResult) -> f64 {
    let size = b.peak_to_peak[0].hypot(b.peak_to_peak[1]);
    a.poincare
        .iter()
        .zip(&b.poincare)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max)
        / size
}

/// The rub at 2600 r/min (full annular rub, `cases/jeffcott_rub.toml`) and the crack at its
/// case speed: `auto` reduces both (the fault's DOFs, the unbalances' and the recorded node
/// physical), the verdicts are the full model's, and the settled sections agree within the
/// integrator's tolerance (rtol 1e-6; the certificates are far below it).
#[test]
fn reduced_fault_runs_follow_the_full_ones() {
    for (case, rpm, node) in [("jeffcott_rub", 2600.0, 3), ("crack", 2200.0, 4)] {
        let m = model(case);
        let red = run(&m, rpm, node, ReduceChoice::Auto);
        let full = run(&m, rpm, node, ReduceChoice::Off);
        assert_eq!(
            red.model.kind,
            ModelKind::Reduced,
            "{case}: {:?}",
            red.model
        );
        assert_eq!(full.model.kind, ModelKind::Full);
        assert!(red.model.certified_error < 1e-6, "{case}: {:?}", red.model);
        assert!(red.model.certifies.is_some(), "{case}: {:?}", red.model);
        assert_eq!(
            red.classification.verdict, full.classification.verdict,
            "{case}"
        );
        let e = section_error(&red, &full);
        eprintln!(
            "{case}: {} coordinates, section error {e:e}",
            red.model.coordinates
        );
        assert!(e < 1e-4, "{case}: {e:e}");
    }
}
