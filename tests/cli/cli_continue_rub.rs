//! `continue` on a shipped fault case (issue 12): the full annular rub of
//! cases/jeffcott_rub.toml continued in speed on the implicit integrator. Its first orbit is
//! the one `simulate` finds at the same speed (the first guess starts, as `simulate` does, at
//! rest in static equilibrium; from the linear steady state the rotor falls into dry-friction
//! backward whirl, which is not a P1 orbit).

use serde_json::Value;
use std::process::Command;

fn run(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn rub_branch_starts_on_the_orbit_simulate_finds() {
    let case = "cases/jeffcott_rub.toml";
    let b = run(&["continue", case, "--param", "speed_rpm=2600:2620", "--json"]);
    assert_eq!(b["integrator"].as_str(), Some("implicit"));
    assert_eq!(b["initial"].as_str(), Some("equilibrium"));
    assert_eq!(b["stop"].as_str(), Some("End"), "{}", b["stop_reason"]);
    let pts = b["points"].as_array().unwrap();
    assert!(pts.len() >= 2);
    assert!(pts.iter().all(|p| p["stable"].as_bool() == Some(true)));
    let first = &pts[0];
    assert_eq!(first["p"].as_f64(), Some(2600.0));
    let s = run(&[
        "simulate",
        case,
        "--speed",
        "2600",
        "--json",
        "--no-lyapunov",
    ]);
    assert_eq!(s["verdict"].as_str(), Some("P1"));
    let radius = s["peak_to_peak"]["y"].as_f64().unwrap() / 2.0;
    let amp = first["amplitude_y"].as_f64().unwrap();
    // The branch samples 64 points per revolution, so its largest |y| on a circular orbit
    // lies up to 1 − cos(π/64) = 1.2e-3 below the radius. Measured 1.04e-3 (158.009 against
    // 158.174 µm).
    let e = (radius - amp) / radius;
    eprintln!("measured: branch start against simulate's radius {e:.2e}");
    assert!((0.0..1.5e-3).contains(&e), "{amp} against {radius}: {e:e}");
}

/// `--initial linear` (simulate's linear steady state, which ignores the rub's force) starts
/// the rotor deep inside the stator; from there this rotor falls into dry-friction backward
/// whirl, which is not periodic: shooting fails and `continue` says so, naming the start and
/// where its time run ended (far beyond the 0.15 mm clearance), with exit 1.
#[test]
fn linear_start_falls_into_whip_and_fails_clearly() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args([
            "continue",
            "cases/jeffcott_rub.toml",
            "--param",
            "speed_rpm=2600:2620",
            "--initial",
            "linear",
            // 50 revolutions reach the whip (10.82 mm off centre; 10.86 mm after the default
            // 500) at a tenth of the cost: 52.8 s CPU for the command (2026-12-15, loaded).
            "--transient",
            "50",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--initial linear"), "{err}");
    assert!(err.contains("backward whirl"), "{err}");
    // The end of the time run, as the message reports it.
    let r: f64 = err
        .split("run ended ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no end displacement in: {err}"));
    eprintln!("measured: the linear start's time run ended {r:e} m off centre");
    // The synchronous rub orbit has a radius of 158 µm; the whip's orbit is millimetres.
    assert!(r > 1e-3, "{r:e} m: not beyond the rub orbit");
}
