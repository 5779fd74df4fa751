//! End-to-end tests of the binary: exit codes, JSON, kill and resume of a sweep, determinism.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rotorfault"))
}

fn seed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ma2013.toml")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn critical_json_has_the_seed_speeds() {
    let out = bin()
        .args(["critical"])
        .arg(seed())
        .args(["--range", "500:8000", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let c = v["critical_speeds_rpm"].as_array().unwrap();
    // The calibrated values (tests/model/seed_rig.rs measures −5.0e-4 and −7.0e-4); 3x.
    assert!(
        (c[0].as_f64().unwrap() / 1680.0 - 1.0).abs() < 1.5e-3,
        "{c:?}"
    );
    assert!(
        (c[1].as_f64().unwrap() / 6450.0 - 1.0).abs() < 2.1e-3,
        "{c:?}"
    );
}

#[test]
fn modal_json_fields() {
    let out = bin()
        .arg("modal")
        .arg(seed())
        .args(["--speed", "1680", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["speed_rpm"].as_f64(), Some(1680.0));
    let m = &v["modes"][1];
    assert!(m["frequency_hz"].as_f64().unwrap() > 27.0);
    assert_eq!(m["whirl"].as_str(), Some("forward"));
}

#[test]
fn usage_and_input_errors_exit_2_with_a_message() {
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "modal".into(),
                seed().display().to_string(),
                "--speed".into(),
                "-5".into(),
            ],
            "speed",
        ),
        (
            vec![
                "campbell".into(),
                seed().display().to_string(),
                "--speeds".into(),
                "100:50:10".into(),
            ],
            "empty range",
        ),
        (
            vec![
                "unbalance".into(),
                seed().display().to_string(),
                "--speeds".into(),
                "0:100:10".into(),
                "--node".into(),
                "99".into(),
            ],
            "out of range",
        ),
        (
            vec!["critical".into(), "/nonexistent/case.toml".into()],
            "nonexistent",
        ),
        (
            vec![
                "simulate".into(),
                seed().display().to_string(),
                "--speed".into(),
                "0".into(),
            ],
            "positive speed",
        ),
        (
            vec![
                "simulate".into(),
                seed().display().to_string(),
                "--set".into(),
                "pedestal[0].mass=-1".into(),
            ],
            "mass",
        ),
        (
            vec![
                "simulate".into(),
                seed().display().to_string(),
                "--set".into(),
                "pedestal[0].suport.kb1=1".into(),
            ],
            "suport",
        ),
        (
            vec![
                "sweep".into(),
                seed().display().to_string(),
                "--param".into(),
                "speed_rpm=1:2".into(),
                "--out".into(),
                tmp("bad").display().to_string(),
            ],
            "--param",
        ),
        (
            vec!["reproduce".into(), "nosuchpaper".into()],
            "unknown study",
        ),
        (
            vec![
                "continue".into(),
                seed().display().to_string(),
                "--param".into(),
                "speed_rpm=5".into(),
            ],
            "START:STOP",
        ),
        (
            vec![
                "continue".into(),
                seed().display().to_string(),
                "--param".into(),
                "pedestal[0].support.kb9=1:2".into(),
            ],
            "kb9",
        ),
    ];
    for (args, fragment) in cases {
        let out = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(fragment), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

fn sweep_args(dir: &Path, threads: usize) -> Vec<String> {
    [
        "sweep",
        &seed().display().to_string(),
        "--param",
        "speed_rpm=1000:3000:16",
        "--revs",
        "40",
        "--transient",
        "40",
        "--samples-per-rev",
        "64",
        "--no-lyapunov",
        "--no-floquet",
        "--initial",
        "linear",
        "--threads",
        &threads.to_string(),
        "--out",
        &dir.display().to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

#[test]
fn sweep_is_identical_across_thread_counts() {
    let (a, b) = (tmp("t1"), tmp("t2"));
    assert!(bin().args(sweep_args(&a, 1)).status().unwrap().success());
    assert!(bin().args(sweep_args(&b, 2)).status().unwrap().success());
    for f in ["points.json", "points.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn killed_sweep_resumes_to_the_same_result() {
    let clean = tmp("clean");
    assert!(bin()
        .args(sweep_args(&clean, 1))
        .status()
        .unwrap()
        .success());
    let dir = tmp("killed");
    let mut child = bin()
        .args(sweep_args(&dir, 1))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let log = dir.join("points.jsonl");
    let t = std::time::Instant::now();
    loop {
        let lines = std::fs::read_to_string(&log)
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if lines >= 3 || t.elapsed().as_secs() > 120 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL: no chance to clean up
    child.wait().unwrap();
    assert!(
        dir.join("INCOMPLETE").exists() || !dir.join("summary.json").exists(),
        "a killed run must not look complete"
    );
    let mut resume = sweep_args(&dir, 2);
    resume.push("--resume".into());
    let out = bin().args(&resume).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read(clean.join("points.json")).unwrap(),
        std::fs::read(dir.join("points.json")).unwrap()
    );
    // A resume with a different sweep is refused.
    let mut other = sweep_args(&dir, 1);
    other[3] = "speed_rpm=1000:3000:17".into();
    other.push("--resume".into());
    let out = bin().args(&other).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Every malformed case of `tests/bad_inputs/` through the binary: exit code 2, the expected
/// fragments on stderr, no panic, no output folder presented as complete.
#[test]
fn bad_case_files_exit_2_through_the_binary() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if !name.ends_with(".toml") || name.starts_with("good") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        // Cases that need overrides carry them as `# set: PATH=VALUE` lines.
        let sets: Vec<String> = text
            .lines()
            .filter_map(|l| l.strip_prefix("# set: ").map(|s| s.trim().to_string()))
            .collect();
        let expects: Vec<String> = text
            .lines()
            .filter_map(|l| l.strip_prefix("# expect: ").map(|s| s.trim().to_string()))
            .collect();
        let out_dir = tmp(&format!("bad-{name}"));
        let mut cmd = bin();
        cmd.arg("modal")
            .arg(&path)
            .args(["--speed", "1000", "--out"])
            .arg(&out_dir);
        for s in &sets {
            cmd.args(["--set", s]);
        }
        let out = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        for e in &expects {
            assert!(err.contains(e.as_str()), "{name}: expected `{e}` in {err}");
        }
        assert!(
            !out_dir.join("summary.json").exists(),
            "{name}: summary written"
        );
        n += 1;
    }
    assert!(n >= 30, "only {n} bad cases");
}

/// The small rotor of `tests/cases/jeffcott_loose.toml` (4 shaft elements, one disc, the
/// right pedestal loose; 21 DOF): `continue` over the loosened stiffness k_b1 at 2670 r/min
/// (its first critical speed), through the binary.
fn small_rotor() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml")
}

fn continue_run(extra: &[&str], out: Option<&Path>) -> serde_json::Value {
    let mut cmd = bin();
    cmd.arg("continue")
        .arg(small_rotor())
        .args([
            "--param",
            "pedestal[0].support.kb1=2e5:1.25e5",
            "--speed",
            "2670",
            "--node",
            "3",
            "--json",
        ])
        .args(extra);
    if let Some(d) = out {
        cmd.arg("--out").arg(d);
    }
    let t = std::time::Instant::now();
    let out = cmd.output().unwrap();
    println!("continue {extra:?}: {:.2} s", t.elapsed().as_secs_f64());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn verdict(kb1: f64) -> String {
    let out = bin()
        .arg("simulate")
        .arg(small_rotor())
        .args(["--speed", "2670", "--node", "3", "--no-lyapunov", "--json"])
        .arg("--set")
        .arg(format!("pedestal[0].support.kb1={kb1}"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    println!(
        "simulate k_b1 = {kb1:.0}: {} ({})",
        v["verdict"], v["reason"]
    );
    v["verdict"].as_str().unwrap().to_string()
}

/// From k_b1 = 2e5 down: an unstable P1 orbit (a P2 is the motion) restabilises through a
/// period doubling near 1.74e5; the branch then folds twice near 1.30e5 (an S of 300 N/m) and
/// loses stability through a second period doubling. Checked: the files, the order of the
/// branch, the four bifurcations, the first period doubling against `simulate` runs on either
/// side (P2 above, P1 below) and against `--method natural`.
#[test]
fn continue_on_a_small_rotor_through_folds_and_period_doublings() {
    let dir = tmp("continue");
    let v = continue_run(&[], Some(&dir));
    // Files.
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["points"], v["points"]);
    assert_eq!(summary["bifurcations"], v["bifurcations"]);
    let pts = v["points"].as_array().unwrap();
    let csv = std::fs::read_to_string(dir.join("branch.csv")).unwrap();
    assert_eq!(csv.lines().count(), pts.len() + 1);
    assert!(csv.lines().next().unwrap().contains("dp_ds"));
    for f in ["branch.svg", "branch.png"] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert!(bytes.len() > 10_000, "{f}: {} bytes", bytes.len());
    }
    assert_eq!(
        &std::fs::read(dir.join("branch.png")).unwrap()[..8],
        b"\x89PNG\r\n\x1a\n"
    );
    // The branch: from START to STOP exactly, ordered by arclength, converged.
    assert_eq!(v["method"], "arclength");
    assert_eq!(v["stop"], "End");
    assert_eq!(v["failed"], false);
    let f = |p: &serde_json::Value, k: &str| p[k].as_f64().unwrap();
    assert_eq!(f(&pts[0], "p"), 2e5);
    assert_eq!(f(pts.last().unwrap(), "p"), 1.25e5);
    assert!(pts.windows(2).all(|w| f(&w[1], "s") > f(&w[0], "s")));
    assert!(pts.iter().all(|p| f(p, "residual") <= 1e-8));
    // p turns back twice (dp/ds changes sign), between the two folds.
    let turns = pts
        .windows(2)
        .filter(|w| f(&w[0], "dp_ds") * f(&w[1], "dp_ds") < 0.0)
        .count();
    assert_eq!(turns, 2);
    // The bifurcations, in order.
    let bifs = v["bifurcations"].as_array().unwrap();
    let kinds: Vec<&str> = bifs.iter().map(|b| b["kind"].as_str().unwrap()).collect();
    assert_eq!(
        kinds,
        [
            "period-doubling",
            "cyclic-fold",
            "cyclic-fold",
            "period-doubling"
        ]
    );
    for b in bifs {
        assert_eq!(b["located"], true);
        // Smooth crossings (μ = ±1.0000), told apart from border collisions.
        assert_eq!(b["border_collision"], false, "{b}");
        assert!(!b["description"].as_str().unwrap().contains("NOT LOCATED"));
        let mu = b["multiplier"][0].as_f64().unwrap();
        let fold = b["kind"] == "cyclic-fold";
        assert_eq!(b["turning_point"], fold);
        assert!((mu - if fold { 1.0 } else { -1.0 }).abs() < 1e-3, "{b}");
        assert_ne!(b["stable_before"], b["stable_after"]);
    }
    let (pd1, fold1, fold2) = (f(&bifs[0], "p"), f(&bifs[1], "p"), f(&bifs[2], "p"));
    assert!(pd1 > 1.6e5 && pd1 < 1.9e5, "{pd1}");
    assert_eq!(bifs[0]["stable_after"], true);
    assert!(fold1 > 1.29e5 && fold1 < fold2 && fold2 < 1.31e5);
    let stab: Vec<bool> = v["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["stable"].as_bool().unwrap())
        .collect();
    assert_eq!(stab, [false, true, false, true, false]);
    // Independent: the motion by time integration either side of the period doubling.
    assert_eq!(verdict(pd1 * 1.035), "P2");
    assert_eq!(verdict(pd1 * 0.965), "P1");
    // Natural-parameter continuation (bisection on k_b1 instead of on the arclength) locates
    // the same period doubling, to the tolerance of both (range · 10⁻⁶ = 0.075 N/m). (It then
    // steps over the narrow S onto its lower part, so it is no check of the folds.)
    let nat = continue_run(&["--method", "natural"], None);
    assert_eq!(nat["method"], "natural");
    let b = &nat["bifurcations"][0];
    assert_eq!(b["kind"], "period-doubling");
    println!("period doubling: arclength {pd1}, natural {}", f(b, "p"));
    // Measured 0.01 N/m apart (174 082.16 and 174 082.17); 3x the sum of the two bracket
    // tolerances (range · 10⁻⁶ = 0.075 N/m each) would be 0.45: the bracket bounds it.
    assert!((f(b, "p") - pd1).abs() < 0.15);
}
