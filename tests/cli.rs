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
    assert!((c[0].as_f64().unwrap() / 1680.0 - 1.0).abs() < 0.01);
    assert!((c[1].as_f64().unwrap() / 6450.0 - 1.0).abs() < 0.01);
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
