//! `continue --integrator implicit` on the loose pedestal (issue 12) against the exact
//! propagator on the same branch: tests/cases/jeffcott_loose.toml over k_b1 = 1.76e5 → 1.72e5
//! at 2670 r/min, through the period doubling near 1.7408e5. Measured (2026-12-15, rtol 1e-9):
//! period doubling 174082.1790625 against 174082.1790630 (2.9e-12 relative), first orbit's
//! amplitude 6.7e-12 relative, 23 points each; 38.1 s CPU against 0.33 s (loaded). Tolerances 3×.

use std::process::Command;

fn branch(integrator: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args([
            "continue",
            "tests/cases/jeffcott_loose.toml",
            "--param",
            "pedestal[0].support.kb1=1.76e5:1.72e5",
            "--speed",
            "2670",
            "--node",
            "3",
            "--json",
            "--integrator",
            integrator,
            // The first orbit is shot from the end of this time run: 100 revolutions put the
            // implicit one's start as close as the default 500 (the branches agree alike) for
            // 4 s less CPU.
            "--transient",
            "100",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{integrator}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn implicit_branch_of_the_loose_pedestal_is_the_exact_one() {
    let (e, i) = (branch("exact"), branch("implicit"));
    assert_eq!(e["integrator"], "exact");
    assert_eq!(i["integrator"], "implicit");
    let pd = |b: &serde_json::Value| {
        let v = b["bifurcations"].as_array().unwrap();
        assert_eq!(v.len(), 1, "{}", b["bifurcations"]);
        assert_eq!(v[0]["kind"], "period-doubling");
        v[0]["p"].as_f64().unwrap()
    };
    let (pe, pi) = (pd(&e), pd(&i));
    let amp = |b: &serde_json::Value| b["points"][0]["amplitude_y"].as_f64().unwrap();
    let (ae, ai) = (amp(&e), amp(&i));
    let (dp, da) = ((pe - pi).abs() / pe, (ae - ai).abs() / ae);
    eprintln!(
        "measured: period doubling {pe} vs {pi} ({dp:.1e}); amplitude {ae} vs {ai} ({da:.1e})"
    );
    assert!(dp < 1e-11, "{dp:e}");
    assert!(da < 2e-11, "{da:e}");
}
