//! `runup --out` writes every figure it lists, the waterfall among them.

use std::path::Path;
use std::process::Command;

#[test]
fn runup_out_writes_the_waterfall_and_lists_it() {
    let dir = std::env::temp_dir().join(format!("rotorfault-runup-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("runup")
        .arg(&case)
        .args(["--from", "1500", "--to", "4000", "--rate", "2000", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for fig in ["bode", "polar", "waterfall", "waterfall_hz"] {
        let png = dir.join(format!("{fig}.png"));
        let size = std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0);
        assert!(size > 10_000, "{fig}.png missing or empty ({size} bytes)");
        assert!(
            index.contains(&format!("{fig}.png")),
            "index.html does not show {fig}"
        );
    }
}

fn runup_json(args: &[&str]) -> serde_json::Value {
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("runup")
        .arg(&case)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn profile_file(name: &str, text: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("rotorfault-{name}-{}.csv", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

/// `--profile`: a two-row table is the `--rate` ramp itself (the same Ω(t), so bit-identical
/// peaks), and a collinear third row changes only where the integrator stops on the knot, so
/// the two runs differ by what the error control lets through (rtol 1e-6) as the switching
/// response carries it on: measured 1.1e-9 relative on the peak amplitudes with the session-7
/// step controller (2.4e-11 before, when the step after the knot happened to repeat the
/// ramp's); 2.0e-8, then 8.5e-8 and 2.3e-7 in session 11 (the first step after a switch from
/// the level that passed after the last one, steps quantised to 2^(l/8), the reduced model
/// auto now takes). Bound: rtol itself, 1e-6. Speeds: 1.5e-8 r/min (session 7), up to 1.2e-6
/// (session 11); bound 1e-5 r/min.
///
/// The two maxima of this fast, strongly loose run-up (2000 r/min/s, about 45 r/min per
/// revolution) are jags of a switching response: their half-power bands hold 1 revolution, so
/// the peak rule flags both as unreliable (they were reported as peaks before it); they are
/// compared here all the same.
#[test]
fn a_speed_table_reproduces_the_ramp_it_describes() {
    let ramp = runup_json(&["--from", "1500", "--to", "4000", "--rate", "2000"]);
    let two = profile_file("two", "0,1500\n1.25,4000\n");
    let three = profile_file(
        "three",
        "t_s,rpm\n# collinear knot\n0,1500\n0.5,2500\n1.25,4000\n",
    );
    let t2 = runup_json(&["--profile", two.to_str().unwrap()]);
    let t3 = runup_json(&["--profile", three.to_str().unwrap()]);
    assert_eq!(t2["peaks"], ramp["peaks"]);
    assert_eq!(t2["unreliable_peaks"], ramp["unreliable_peaks"]);
    assert_eq!(t2["rate_rpm_per_s"], 2000.0);
    assert_eq!(t3["profile"].as_array().unwrap().len(), 3);
    assert_eq!(
        ramp["peaks"].as_array().unwrap().len(),
        0,
        "{}",
        ramp["peaks"]
    );
    let peaks = ramp["unreliable_peaks"].as_array().unwrap();
    assert_eq!(peaks.len(), 2, "{}", ramp["unreliable_peaks"]);
    for p in peaks {
        assert_eq!(p["band_revs"], 1, "{p}");
        assert!(p["af"].is_null() && p["reason"].is_string(), "{p}");
    }
    for (p, q) in peaks.iter().zip(t3["unreliable_peaks"].as_array().unwrap()) {
        let (a, b) = (
            p["amplitude"].as_f64().unwrap(),
            q["amplitude"].as_f64().unwrap(),
        );
        eprintln!(
            "measured: cli_runup knot vs ramp: amplitude {:.2e} relative, speed {:.2e} r/min",
            (a - b).abs() / a,
            (p["speed_rpm"].as_f64().unwrap() - q["speed_rpm"].as_f64().unwrap()).abs()
        );
        assert!((a - b).abs() <= 1e-6 * a, "{a} vs {b}");
        let (s, u) = (
            p["speed_rpm"].as_f64().unwrap(),
            q["speed_rpm"].as_f64().unwrap(),
        );
        assert!((s - u).abs() <= 1e-5, "{s} vs {u}");
    }
}

/// A profile whose time stands still, or a row that is not two numbers, is bad input: exit 2
/// naming the file and line (a profile that reverses speed is accepted since session 6: it is
/// split into segments, `runup_segments.rs`).
#[test]
fn a_bad_speed_table_is_refused_with_its_line() {
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml");
    for (name, text, line) in [
        ("stall", "0,1500\n1,2500\n1,2000\n", ":3:"),
        ("garbled", "0,1500\n1,25OO\n", ":2:"),
        ("first", "0,15OO\n1,2500\n", ":1:"),
    ] {
        let p = profile_file(name, text);
        let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
            .arg("runup")
            .arg(&case)
            .arg("--profile")
            .arg(&p)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!("{}{line}", p.display())),
            "{name}: {err}"
        );
    }
}

/// `--orders` takes fractions and decimals: `0.3333` is tracked as 1/3 and says so
/// (`requested`, `fraction`, `snapped`), `2/3` and `2` exactly; the window closes for all
/// (a multiple of 3). A decimal near no fraction with denominator ≤ 12 is refused, exit 2,
/// with the flag, the value and the nearest fraction named.
#[test]
fn orders_are_fractions_or_decimals_snapped_to_one() {
    let r = runup_json(&[
        "--from",
        "1500",
        "--to",
        "4000",
        "--rate",
        "2000",
        "--orders",
        "0.3333,2/3,2",
    ]);
    let o = r["orders"].as_array().unwrap();
    assert_eq!(o.len(), 3, "only the orders asked for");
    let got: Vec<(f64, &str, &str, bool)> = o
        .iter()
        .map(|x| {
            (
                x["order"].as_f64().unwrap(),
                x["fraction"].as_str().unwrap(),
                x["requested"].as_str().unwrap(),
                x["snapped"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        got,
        vec![
            (1.0 / 3.0, "1/3", "0.3333", true),
            (2.0 / 3.0, "2/3", "2/3", false),
            (2.0, "2", "2", false),
        ]
    );
    assert_eq!(r["window_revs"].as_u64().unwrap() % 3, 0, "{}", r["window"]);
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml");
    for (bad, says) in [("0.37", "3/8"), ("1/13", "13"), ("0", "(0, 16)")] {
        let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
            .arg("runup")
            .arg(&case)
            .args([
                "--from", "1500", "--to", "4000", "--rate", "2000", "--orders", bad,
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(
            err.contains("--orders") && err.contains(bad) && err.contains(says),
            "{bad}: {err}"
        );
    }
}
