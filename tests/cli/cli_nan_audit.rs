//! Outputs that never hide a failure (issue #18): `sweep` and `runup` on a rotor made unstable by
//! cross-coupled bearing stiffness (k_yz = −k_zy = 1e9 N/m on both bearings of
//! `tests/cases/jeffcott_loose.toml`: the state grows by ~e¹³⁰ within 6 ms). A diverged point of
//! a sweep is a failed point with the reason, its cells empty (never `NaN`); a diverged run-up
//! exits 1 and writes no result file. A value a point does not have is an empty cell with its
//! reason in `missing`.
use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rotorfault"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault_nan_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const CASE: &str = "tests/cases/jeffcott_loose.toml";

/// `--set bearing[b].kzy=-K` for both bearings.
fn unstable(k: &str) -> Vec<String> {
    let mut v = Vec::new();
    for b in 0..2 {
        v.push("--set".into());
        v.push(format!("bearing[{b}].kzy=-{k}"));
    }
    v
}

/// Cells of a CSV line without quoted commas (these tables have none where it is read).
fn cells(line: &str) -> Vec<&str> {
    line.split(',').collect()
}

#[test]
fn a_diverging_sweep_point_is_a_failed_point_with_empty_cells() {
    let out = tmp("sweep");
    let o = bin()
        .args(["sweep", CASE, "--param"])
        .arg(
            "bearing[0].kyz=[0,1e9],bearing[0].kzy=[0,-1e9],bearing[1].kyz=[0,1e9],\
             bearing[1].kzy=[0,-1e9]",
        )
        .args(["--revs", "100", "--transient", "100", "--no-floquet"])
        .args(["--no-lyapunov", "--threads", "1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let csv = std::fs::read_to_string(out.join("points.csv")).unwrap();
    assert!(!csv.contains("NaN"), "{csv}");
    let mut lines = csv.lines();
    let head = cells(lines.next().unwrap());
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    assert_eq!(&head[head.len() - 3..], &["error", "status", "missing"]);
    let rows: Vec<Vec<&str>> = lines.map(cells).collect();
    assert_eq!(rows.len(), 2);
    // Point 2 (cross-coupled): diverged, so failed with the reason, every result cell empty.
    let bad = &rows[1];
    assert_eq!(bad[col("status")], "failed", "{bad:?}");
    assert!(bad[col("error")].contains("diverged"), "{bad:?}");
    for name in ["period", "lyapunov_per_rev", "peak_to_peak_y_m", "switches"] {
        assert_eq!(bad[col(name)], "", "{name}: {bad:?}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("points.json")).unwrap()).unwrap();
    let failed = json["failed"].as_array().unwrap();
    assert!(failed
        .iter()
        .any(|f| f["error"].as_str().unwrap().contains("diverged")));
    // The summary counts it; the line printed says so.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["failed"].as_u64().unwrap() >= 1);
    assert!(stderr.contains("failed at"), "{stderr}");
    // Point 1 (no coupling) ran: the Lyapunov exponent was not asked for and the 0–1 test
    // needs 1000 revolutions: empty cells, each with its reason.
    let ok = &rows[0];
    assert_eq!(ok[col("status")], "ok", "{ok:?}");
    assert_eq!(ok[col("lyapunov_per_rev")], "");
    assert_eq!(ok[col("zero_one_k")], "");
    assert!(!ok[col("peak_to_peak_y_m")].is_empty());
    let why = ok[col("missing")];
    assert!(why.contains("lyapunov_per_rev: "), "{why}");
    assert!(why.contains("zero_one_k: 0–1 test skipped"), "{why}");
    let _ = std::fs::remove_dir_all(&out);
}

/// `runup CASE --from 2000 --to 2800 --duration D SETS.. --out OUT`.
fn runup(out: &std::path::Path, duration: &str, sets: &[String]) -> std::process::Output {
    bin()
        .args([
            "runup",
            CASE,
            "--from",
            "2000",
            "--to",
            "2800",
            "--duration",
            duration,
        ])
        .args(sets)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn a_diverging_runup_exits_1_and_writes_no_result() {
    let out = tmp("runup");
    let mut sets = unstable("1e9");
    sets.extend(["--set", "bearing[0].kyz=1e9", "--set", "bearing[1].kyz=1e9"].map(String::from));
    let o = runup(&out, "0.2", &sets);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("numerical failure"), "{stderr}");
    assert!(stderr.contains("diverged"), "{stderr}");
    for f in ["bode.csv", "peaks.csv", "summary.json", "timeseries.npz"] {
        assert!(!out.join(f).exists(), "{f} written after a failure");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn runup_peaks_have_an_af_or_its_reason() {
    let out = tmp("runup_ok");
    let o = runup(&out, "0.6", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let peaks = std::fs::read_to_string(out.join("peaks.csv")).unwrap();
    assert!(!peaks.contains("NaN"), "{peaks}");
    let mut lines = peaks.lines();
    assert_eq!(lines.next().unwrap(), "speed_rpm,amplitude_m,af,missing");
    for l in lines {
        let c = cells(l);
        // Either an AF, or an empty cell and the reason.
        assert!(
            (!c[2].is_empty() && c[3].is_empty()) || (c[2].is_empty() && c[3].starts_with("af: ")),
            "{l}"
        );
    }
    let bode = std::fs::read_to_string(out.join("bode.csv")).unwrap();
    assert!(!bode.contains("NaN"));
    let _ = std::fs::remove_dir_all(&out);
}

/// `reproduce` on a variant where every run diverges (the same cross-coupling on the seed rig's
/// two bearings): each Table 4 point is `failed` with the divergence as its reason, no value of
/// a diverged run is printed as a result, and the bifurcation sections say that their columns
/// failed (before, the first empty diagram stopped the command with exit 2 and no Table 4).
#[test]
fn a_diverging_reproduce_reports_failed_points_with_their_reason() {
    let out = tmp("reproduce");
    let mut sets = unstable("1e9");
    sets.extend(["--set", "bearing[0].kyz=1e9", "--set", "bearing[1].kyz=1e9"].map(String::from));
    let o = bin()
        .args(["reproduce", "ma2013", "--quick"])
        .args(&sets)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let csv = std::fs::read_to_string(out.join("table4.csv")).unwrap();
    assert!(!csv.contains("NaN"), "{csv}");
    let rows: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("table4.json")).unwrap()).unwrap();
    let rows = rows.as_array().unwrap();
    assert!(rows.len() > 40, "{}", rows.len());
    for r in rows {
        assert_eq!(r["ours"], "failed", "{r}");
        assert!(!r["reason"].as_str().unwrap().is_empty(), "{r}");
        assert_ne!(r["agree"], true, "{r}");
        for k in ["lyapunov_per_rev", "zero_one_k", "model"] {
            assert!(r[k].is_null(), "{k}: {r}");
        }
    }
    assert!(rows
        .iter()
        .any(|r| r["reason"].as_str().unwrap().contains("diverged")));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["agreements"], 0, "{summary}");
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        index.contains("runs failed, no diagram"),
        "bifurcation sections"
    );
    let _ = std::fs::remove_dir_all(&out);
}
