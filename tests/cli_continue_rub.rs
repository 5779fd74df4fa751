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
