//! The rub through the case file and the commands: `cases/jeffcott_rub.toml` builds a rub
//! element at the disc, `run_point` runs it on the implicit integrator and reports its contact
//! (fraction, normal force series consistent with the orbit), the exact method is refused, a
//! run-up passes the critical speed held at the clearance, and `simulate --json --out` reports
//! the contact and writes its force series.
use std::path::Path;
use std::process::Command;

use rotorfault::model::load::load_case;
use rotorfault::model::Model;
use rotorfault::run::{run_point, RunSpec};
use rotorfault::runup::{run_runup, RunupSpec};
use rotorfault::solve::{ImplicitOptions, Initial, Method};

const CLEARANCE: f64 = 1.5e-4;
const KC: f64 = 8e5;

fn model(sets: &[&str]) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_rub.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Model::from_case(&load_case(&path, &sets).unwrap()).unwrap()
}

fn spec(rpm: f64, method: Method) -> RunSpec {
    let mut s = RunSpec::new(rpm);
    s.node = 3;
    s.transient = 200;
    s.revs = 20;
    s.samples_per_rev = 64;
    // The full model: the force check is calibrated on it (the reduced fault runs are bounded
    // by their certificate in tests/reduce).
    s.reduce.choice = rotorfault::solve::reduce::ReduceChoice::Off;
    s.initial = Initial::Zero;
    s.lyapunov = false;
    s.floquet = false;
    s.method = method;
    s
}

/// At 2600 r/min (just below the critical speed, 2669 r/min) the settled motion is a full
/// annular rub: in contact at every sample, with the normal force `k_c(r − δ)` of the orbit's
/// radius (no radial velocity on the circular orbit). Measured: N relative to k_c(r − δ) within
/// 1.1e-7 (2026-12-15, default rtol 1e-6: the residual radial velocity's damping term); 3x.
#[test]
fn a_full_annular_rub_is_reported_from_the_case_file() {
    let m = model(&[]);
    assert_eq!(m.faults.len(), 1);
    assert_eq!(m.faults[0].name(), "rub at node 3");
    let r = run_point(&m, &spec(2600.0, Method::Auto(ImplicitOptions::default()))).unwrap();
    assert_eq!(r.method, "implicit");
    let c = &r.contacts[0];
    assert_eq!(c.fraction, 1.0);
    let circle = c.circle.expect("the rub acts on the recorded node");
    assert_eq!(circle.radius, CLEARANCE);
    let mut worst = 0.0f64;
    for k in 0..r.t.len() {
        let n = KC * (r.y[k].hypot(r.z[k]) - CLEARANCE);
        worst = worst.max((c.force_n[k] - n).abs() / n);
    }
    eprintln!(
        "normal force vs k_c(r − δ): {worst:e}; max {} N",
        c.max_force_n
    );
    assert!(worst < 3.5e-7, "{worst:e}");
    // Below the rub, nothing touches.
    let r = run_point(&m, &spec(2000.0, Method::Auto(ImplicitOptions::default()))).unwrap();
    assert_eq!(
        (r.contacts[0].fraction, r.contacts[0].max_force_n),
        (0.0, 0.0)
    );
}

#[test]
fn the_exact_propagator_refuses_the_rub_by_name() {
    let err = run_point(&model(&[]), &spec(2600.0, Method::Exact))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("rub at node 3") && err.contains("implicit"),
        "{err}"
    );
}

/// A run-up through the critical speed: without the stator the disc's 1X amplitude peaks at
/// ≥ 3δ (measured 6.4δ, 2026-12-15); with it the amplitude stays near the clearance plus the
/// penetration the contact allows, below 1.5δ (measured 1.16δ).
#[test]
fn a_run_up_through_the_critical_is_held_by_the_stator() {
    let spec = RunupSpec {
        from_rpm: 1800.0,
        to_rpm: 3400.0,
        rate_rpm_per_s: 2000.0,
        node: 3,
        samples_per_rev: 32,
        implicit: ImplicitOptions::default(),
        orders: vec![],
        profile_rpm: None,
        subharmonics: false,
    };
    let peak = |m: &Model| {
        let r = run_runup(m, &spec, |_| {}).unwrap();
        r.bode_y.amplitude.iter().copied().fold(0.0, f64::max)
    };
    // The stator moved far out: the free rotor.
    let free = peak(&model(&["fault[0].clearance=0.01"]));
    let held = peak(&model(&[]));
    eprintln!("run-up 1X peaks: free {free:e} m, with the stator {held:e} m");
    assert!(free > 3.0 * CLEARANCE, "{free:e}");
    assert!(held < 1.5 * CLEARANCE, "{held:e}");
}

#[test]
fn simulate_reports_the_contact_and_writes_its_force() {
    let out = std::env::temp_dir().join(format!("rotorfault_rub_case_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args([
            "simulate",
            "cases/jeffcott_rub.toml",
            "--speed",
            "2600",
            "--revs",
            "20",
        ])
        .args([
            "--transient",
            "200",
            "--no-lyapunov",
            "--no-floquet",
            "--json",
            "--out",
        ])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["method"], "implicit");
    let c = &v["contacts"][0];
    assert_eq!(c["name"], "rub at node 3");
    assert_eq!(c["contact_fraction"], 1.0);
    assert!(c["max_contact_force_n"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(out.join("timeseries_tail.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",contact_force_n"));
    assert!(out.join("orbit.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// The full annular rub at 2600 r/min gets its Floquet check on the implicit integrator (it
/// used to warn "no Floquet check" on every fault run): shooting from the end of the run
/// converges to the P1 orbit, stable, and its largest multiplier is the one `continue` finds
/// there. Reference: at rtol 1e-8, atol 1e-11, `simulate --speed 2600` and `continue --param
/// speed_rpm=2600:2601` (both on the reduced model) give 0.937272508840 and 0.937272508840
/// (2026-12-24, 3e-13 apart). The discrete tangent carries the integrator's error, which falls
/// with the tolerance: here (full model, 200 revolutions from rest) 0.937172925 at the default
/// rtol 1e-6 (1.0e-4 off; the reduced model's other step sequence: 8.8e-4) and 0.937275941 at
/// rtol 1e-8 (3.4e-6 off). Bounds 2e-3 and 1e-5.
#[test]
fn a_rub_orbit_gets_its_floquet_check_on_the_implicit_integrator() {
    const MU_TIGHT: f64 = 0.937272508840;
    let m = model(&[]);
    let check = |io: ImplicitOptions, tol: f64| {
        let mut s = spec(2600.0, Method::Auto(io));
        s.floquet = true;
        let r = run_point(&m, &s).unwrap();
        assert_eq!(r.classification.verdict.to_string(), "P1");
        assert!(
            r.classification.reason.contains("confirmed by shooting"),
            "{}",
            r.classification.reason
        );
        assert!(
            r.warnings.iter().all(|w| !w.contains("Floquet")),
            "{:?}",
            r.warnings
        );
        let f = r.evidence.floquet.clone().unwrap();
        let mu = f.classification().max_modulus;
        eprintln!("measured: rtol {:e}: largest |μ| {mu:.12}", io.rtol);
        assert!((mu - MU_TIGHT).abs() < tol, "{mu} against {MU_TIGHT}");
    };
    check(ImplicitOptions::default(), 2e-3);
    let tight = ImplicitOptions {
        rtol: 1e-8,
        atol: 1e-11,
        h_max: None,
    };
    check(tight, 1e-5);
}
