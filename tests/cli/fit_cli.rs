//! `rotorfault fit` through the binary: the JSON report, the written case, and the errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn seed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ma2013.toml")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-fit-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const SPANS: [&str; 2] = [
    "--param=shaft[0].length,shaft[2].length=0.01:0.05",
    "--param=shaft[1].length=0.005:0.03",
];
const TARGETS: [&str; 2] = ["--target=critical[1]=1680±1", "--target=critical[2]=6450±1"];
const START: [&str; 6] = [
    "--set",
    "shaft[0].length=0.0274",
    "--set",
    "shaft[2].length=0.0274",
    "--set",
    "shaft[1].length=0.012",
];

fn fit(extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("fit")
        .arg(seed())
        .args(extra)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn fit_json_and_fitted_case() {
    let dir = tmp("ok");
    let mut a: Vec<&str> = START.to_vec();
    a.extend(SPANS);
    a.extend(TARGETS);
    let d = dir.to_str().unwrap();
    a.extend(["--json", "--out", d]);
    let o = fit(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["converged"], true);
    for key in [
        "params",
        "residuals",
        "singular_values",
        "standard_errors",
        "undetermined",
        "iterations",
    ] {
        assert!(!v[key].is_null(), "{key} missing: {v}");
    }
    assert_eq!(v["singular_values"].as_array().unwrap().len(), 2);
    let res = v["residuals"]["critical[1]"].as_f64().unwrap();
    // Measured ~2e-9 r/min.
    assert!(res.abs() < 1e-6, "{res}");

    // The written case is the input with only the three fitted lengths changed, comments kept.
    let orig = std::fs::read_to_string(seed()).unwrap();
    let fitted = std::fs::read_to_string(dir.join("fitted.toml")).unwrap();
    let (ol, fl): (Vec<&str>, Vec<&str>) = (orig.lines().collect(), fitted.lines().collect());
    assert_eq!(ol.len(), fl.len(), "{fitted}");
    let changed: Vec<(&str, &str)> = ol
        .iter()
        .zip(&fl)
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (*a, *b))
        .collect();
    assert_eq!(changed.len(), 3, "{changed:?}");
    assert!(changed
        .iter()
        .all(|(a, b)| a.starts_with("length = ") && b.starts_with("length = ")));
    assert!(fitted.contains("# Left bearing (node 1) to disc 1 (node 8)"));

    // Its critical speeds are the targets.
    let o = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("critical")
        .arg(dir.join("fitted.toml"))
        .args(["--range", "1:12000", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let c: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = c["critical_speeds_rpm"].as_array().unwrap();
    // Measured: 1e-12 relative (the fitted values are written to full precision).
    assert!(
        (c[0].as_f64().unwrap() / 1680.0 - 1.0).abs() < 1e-8,
        "{c:?}"
    );
    assert!(
        (c[1].as_f64().unwrap() / 6450.0 - 1.0).abs() < 1e-8,
        "{c:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_inputs_exit_2_with_the_reason() {
    let cases: [(&[&str], &str); 7] = [
        (
            &[
                "--param=shaft[1].length=0.005:0.03",
                "--target=critcal[1]=1680",
            ],
            "did you mean `critical`",
        ),
        (
            &[
                "--param=shaft[1].length=0.005:0.03",
                "--target=critical=1680",
            ],
            "give the mode",
        ),
        (
            &[
                "--param=shaft[1].lenght=0.005:0.03",
                "--target=critical[1]=1680",
            ],
            "did you mean `length`",
        ),
        (
            &[
                "--param=shaft[1].length=0.03:0.005",
                "--target=critical[1]=1680",
            ],
            "empty bounds",
        ),
        (
            &[
                "--param=shaft[1].length=0.02:0.03",
                "--target=critical[1]=1680",
            ],
            "outside the bounds",
        ),
        (
            &["--param=shaft[1].n=1:20", "--target=critical[1]=1680"],
            "shaft[1].n",
        ),
        (
            &[
                "--param=shaft[1].length=0.005:0.03",
                "--target=peak_rpm@99=1700",
            ],
            "node 99 out of range",
        ),
    ];
    for (args, want) in cases {
        let o = fit(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn a_fit_that_does_not_converge_exits_1_and_writes_nothing() {
    let dir = tmp("noconv");
    let mut a: Vec<&str> = START.to_vec();
    a.extend(SPANS);
    a.extend(TARGETS);
    let d = dir.to_str().unwrap();
    a.extend(["--max-iter", "1", "--out", d]);
    let o = fit(&a);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("did not converge"), "{}", stderr(&o));
    assert!(!dir.join("fitted.toml").exists());
}
