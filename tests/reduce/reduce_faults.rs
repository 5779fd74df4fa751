//! `[[fault]]` cases reduced in `run_point` (`simulate`, `sweep`): the rub on its certified
//! reduced model against the full one, point by point; the crack, whose certified basis fills
//! its whole 28-DOF model, on the full model with the reason.
use crate::common::cli_json;
use std::path::Path;

use rotorfault::model::load::load_case;
use rotorfault::model::{Case, Model};
use rotorfault::run::{run_point, RunResult, RunSpec};
use rotorfault::solve::reduce::{ModelKind, ReduceChoice};
use rotorfault::solve::{ImplicitOptions, Initial, Method};

/// The shipped case `cases/NAME.toml` with the `--set` overrides `sets`.
fn case_with(name: &str, sets: &[&str]) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("cases/{name}.toml"));
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_case(&path, &sets).unwrap()
}

fn model(name: &str) -> Model {
    Model::from_case(&case_with(name, &[])).unwrap()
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

/// The rub at 2600 r/min (full annular rub, `cases/jeffcott_rub.toml`): `auto` reduces it
/// (the fault's DOFs, the unbalances' and the recorded node physical), the verdict is the full
/// model's, and the settled sections agree within the integrator's tolerance (rtol 1e-6; the
/// certificate is far below it).
#[test]
fn reduced_fault_runs_follow_the_full_ones() {
    {
        let (case, rpm, node) = ("jeffcott_rub", 2600.0, 3);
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

/// The crack rotor has 28 DOF; the smallest certified basis (its 10 boundary DOFs, one mode and
/// the residual vectors of the crack's tangents and of the damping) has 28 columns: the full
/// model in other coordinates. `auto` runs the full model and says why; `--reduce 1` still runs
/// the basis asked for.
#[test]
fn a_basis_that_fills_the_model_is_not_a_reduction() {
    let m = model("crack");
    let auto = run(&m, 2200.0, 4, ReduceChoice::Auto);
    assert_eq!(auto.model.kind, ModelKind::Full, "{:?}", auto.model);
    assert_eq!(auto.model.coordinates, 28);
    let why = auto.model.reason.as_deref().unwrap_or("");
    assert!(why.contains("spans the whole model"), "{why}");
    let one = run(&m, 2200.0, 4, ReduceChoice::Modes(1));
    assert_eq!(one.model.kind, ModelKind::Reduced, "{:?}", one.model);
    assert_eq!(one.classification.verdict, auto.classification.verdict);
}

/// `continue` on the rub of cases/jeffcott_rub.toml over its friction coefficient at 2600
/// r/min, on the reduced and on the full model. The reduced branch keeps one basis for the
/// whole range, certified at both ends (at μ = 0.1 and μ = 0.12); it finds the full branch's
/// Neimark–Sacker bifurcation (the friction destabilising the synchronous rub orbit) at the
/// same μ, with the same stability on either side, and the same orbit at the end. Measured
/// (2026-12-24): μ = 0.113223642 reduced (12 of 20 coordinates, certificate 1.8e-11) against
/// 0.113223596 full (4.0e-7 relative), end amplitude 2.3e-9 relative, largest |μ| at the end
/// 1.8e-7 relative; 4.1 s against 7.0 s.
#[test]
fn a_reduced_rub_branch_has_the_full_ones_bifurcation() {
    let branch = |reduce: &str| {
        cli_json(&[
            "continue",
            "cases/jeffcott_rub.toml",
            "--param",
            "fault[0].friction=0.1:0.12",
            "--speed",
            "2600",
            "--reduce",
            reduce,
        ])
    };
    let (red, full) = (branch("auto"), branch("off"));
    assert_eq!(red["model"]["kind"], "reduced", "{}", red["model"]);
    assert_eq!(full["model"]["kind"], "full");
    let certifies = red["model"]["certifies"].as_str().unwrap();
    assert!(certifies.contains("both ends of the range"), "{certifies}");
    assert!(red["model"]["certified_error"].as_f64().unwrap() < 1e-6);
    let kinds = |b: &serde_json::Value| -> Vec<(String, f64)> {
        b["bifurcations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| (x["kind"].as_str().unwrap().into(), x["p"].as_f64().unwrap()))
            .collect()
    };
    let (kr, kf) = (kinds(&red), kinds(&full));
    eprintln!("measured: reduced {kr:?}, full {kf:?}");
    assert_eq!(kr.len(), 1, "{kr:?}");
    assert_eq!(kf.len(), 1, "{kf:?}");
    assert_eq!(kr[0].0, "neimark-sacker");
    assert_eq!(kr[0].0, kf[0].0);
    assert!(
        (kr[0].1 - kf[0].1).abs() <= 1e-5 * kf[0].1,
        "{kr:?} vs {kf:?}"
    );
    let stable = |b: &serde_json::Value| -> Vec<bool> {
        b["segments"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["stable"].as_bool().unwrap())
            .collect()
    };
    assert_eq!(stable(&red), vec![true, false]);
    assert_eq!(stable(&red), stable(&full));
    let end = |b: &serde_json::Value, key: &str| -> f64 {
        let pts = b["points"].as_array().unwrap();
        let last = pts.last().unwrap();
        assert_eq!(last["p"].as_f64(), Some(0.12));
        last[key].as_f64().unwrap()
    };
    for (key, tol) in [("amplitude_y", 1e-6), ("max_modulus", 1e-5)] {
        let (r, f) = (end(&red, key), end(&full, key));
        assert!((r - f).abs() <= tol * f, "{key}: {r} vs {f}");
    }
}

/// The piecewise-affine laws enter a nonlinear certificate from the system's own force
/// elements: the seed rig's nonlinear system carries its loose pedestal as a
/// `SwitchingElement`, and the reduction certifies every regime of it without being handed the
/// law (before, a law not passed beside the system was left out, and with its free regime
/// missing the certificate read 9.9e30).
#[test]
fn the_laws_among_the_elements_are_certified_in_every_regime() {
    use rotorfault::model::NodeDof;
    use rotorfault::solve::reduce::{choose_nonlinear, NonlinearReduceSpec, ReduceOptions};
    use rotorfault::solve::speed::SpeedProfile;
    let case = case_with("ma2013", &[]);
    let m = Model::from_case(&case).unwrap();
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let ns = m.nonlinear_system(SpeedProfile::constant(omega));
    let node = case.default_record_node();
    let record = [m.dof(node, NodeDof::Y), m.dof(node, NodeDof::Z)];
    let x0 = vec![0.0; 2 * ns.n()];
    let (r, info) = choose_nonlinear(
        &ns,
        &NonlinearReduceSpec {
            record: &record,
            speeds: &[omega],
            samples_per_rev: 64,
            x0: &x0,
            also: &[],
        },
        &ReduceOptions::default(),
    )
    .unwrap();
    let certifies = info.certifies.clone().unwrap_or_default();
    eprintln!("measured: {info:?}");
    assert!(r.is_some(), "{info:?}");
    assert!(
        certifies.contains("every regime of the 1 piecewise-affine laws"),
        "{certifies}"
    );
    assert!(info.certified_error < 1e-6, "{info:?}");
}

/// `NonlinearReduceSpec::also` is certified, not only listed: the same forced basis (2 modes of
/// the rub rotor at 2600 r/min, contact stiffness 8e5 N/m) reports a larger certificate when it
/// must also hold on a system with a ten times stiffer contact (whose closed-contact ringing
/// lies higher), and `auto` then needs at least as many modes for both ends as for the start
/// alone.
#[test]
fn a_further_system_enters_the_certificate() {
    use rotorfault::model::NodeDof;
    use rotorfault::solve::reduce::{
        choose_nonlinear, CertifiedAt, NonlinearReduceSpec, ReduceOptions,
    };
    use rotorfault::solve::speed::SpeedProfile;
    let load = |sets: &[&str]| Model::from_case(&case_with("jeffcott_rub", sets)).unwrap();
    let omega = 2600.0 * std::f64::consts::PI / 30.0;
    let (m0, m1) = (load(&[]), load(&["fault[0].stiffness=8e6"]));
    let (ns0, ns1) = (
        m0.nonlinear_system(SpeedProfile::constant(omega)),
        m1.nonlinear_system(SpeedProfile::constant(omega)),
    );
    let x0 = m0
        .fault_initial_state(omega, &Initial::Equilibrium)
        .unwrap();
    let x1 = m1
        .fault_initial_state(omega, &Initial::Equilibrium)
        .unwrap();
    let record = [m0.dof(3, NodeDof::Y), m0.dof(3, NodeDof::Z)];
    let further = [CertifiedAt {
        system: &ns1,
        speed: omega,
        x0: &x1,
    }];
    let info = |also: &[CertifiedAt], choice: ReduceChoice| {
        let spec = NonlinearReduceSpec {
            record: &record,
            speeds: &[omega],
            samples_per_rev: 64,
            x0: &x0,
            also,
        };
        let opts = ReduceOptions {
            choice,
            ..Default::default()
        };
        choose_nonlinear(&ns0, &spec, &opts).unwrap().1
    };
    let (alone, both) = (
        info(&[], ReduceChoice::Modes(2)),
        info(&further, ReduceChoice::Modes(2)),
    );
    eprintln!(
        "measured: 2 modes, start alone {:.3e}, both ends {:.3e}",
        alone.certified_error, both.certified_error
    );
    // Measured 1.659e-5 alone, 1.914e-5 with the stiffer end (2026-12-24); ignoring the
    // further system would give the same number.
    assert!(
        both.certified_error > 1.05 * alone.certified_error,
        "{alone:?} / {both:?}"
    );
    let (alone, both) = (
        info(&[], ReduceChoice::Auto),
        info(&further, ReduceChoice::Auto),
    );
    eprintln!("measured: auto, start alone {alone:?}, both ends {both:?}");
    assert!(both.certified_error <= 1e-6, "{both:?}");
    assert!(
        both.interior_modes.unwrap_or(usize::MAX) >= alone.interior_modes.unwrap_or(0),
        "{alone:?} / {both:?}"
    );
}
