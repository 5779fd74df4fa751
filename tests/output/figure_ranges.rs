//! Every figure the commands draw, checked on what a reader sees (issue 19): each figure type
//! is drawn by the command that makes it, on small cases, with the plotting layer's layout
//! record on (`plot::probe::LAYOUT_ENV`); every layout is then checked for clipped text,
//! overlapping text, tick labels, and axis ranges that fit the data (no axis running to twice
//! its data, as `time_history.png` once did).

use rotorfault::plot::probe::{read_layout, LAYOUT_ENV};
use std::path::{Path, PathBuf};
use std::process::Command;

fn case(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-ranges-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `rotorfault ARGS --out DIR` with the layout record on; returns DIR.
fn draw(name: &str, args: &[&str]) -> PathBuf {
    let dir = tmp(name);
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .env(LAYOUT_ENV, "1")
        .args(args)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// The figure stems (`DIR/NAME`) a command wrote.
fn stems(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            let n = p
                .file_name()?
                .to_str()?
                .strip_suffix(".layout.json")?
                .to_string();
            Some(dir.join(n))
        })
        .collect();
    v.sort();
    v
}

/// Perspective drawings (waterfall, cascade) lean their rows past the floor's grid, so their
/// fill is not an axis range; every other figure must use at least this share of its area in
/// each direction. Measured over the figures below: the least is 0.76 (the orbits' x, whose
/// equal axes follow the larger span), the most 1.00.
const MIN_FILL: f64 = 0.6;

fn check(dir: &Path, expect: &[&str]) {
    let stems = stems(dir);
    for e in expect {
        assert!(
            stems.iter().any(|s| s.file_name().unwrap() == *e),
            "{}: no {e} figure among {stems:?}",
            dir.display()
        );
    }
    for stem in stems {
        let l = read_layout(&stem).unwrap();
        let name = stem.file_name().unwrap().to_string_lossy().to_string();
        assert!(
            l.clipped_texts().is_empty(),
            "{name}: clipped {:?}",
            l.clipped_texts()
        );
        let over = l.overlapping_texts(2);
        assert!(over.is_empty(), "{name}: overlapping {over:?}");
        assert!(l.numeric_texts().len() >= 4, "{name}: too few tick labels");
        let (fx, fy) = l
            .data_fill()
            .unwrap_or_else(|| panic!("{name}: no data or grid"));
        println!("measured: {name} data fill x {fx:.2} y {fy:.2}");
        if name.starts_with("waterfall") || name.starts_with("cascade") {
            continue;
        }
        assert!(
            fx >= MIN_FILL && fy >= MIN_FILL,
            "{name}: the data fill {fx:.2} × {fy:.2} of the plotting area"
        );
    }
}

#[test]
fn simulate_figures_fit_their_data() {
    let loose = case("tests/cases/jeffcott_loose.toml");
    let dir = draw(
        "sim-loose",
        &[
            "simulate",
            loose.to_str().unwrap(),
            "--revs",
            "60",
            "--transient",
            "20",
            "--no-lyapunov",
            "--no-floquet",
        ],
    );
    let figs = [
        "time_history",
        "orbit",
        "poincare",
        "spectrum",
        "full_spectrum",
    ];
    check(&dir, &figs);
    // The seed rig at its pedestal node: z is 1/664 of y, so the orbit gains its stretched
    // panel, which must fit too.
    let seed = case("cases/ma2013.toml");
    let dir = draw(
        "sim-seed",
        &[
            "simulate",
            seed.to_str().unwrap(),
            "--speed",
            "1680",
            "--revs",
            "40",
            "--transient",
            "20",
            "--no-lyapunov",
            "--no-floquet",
        ],
    );
    check(&dir, &figs);
}

#[test]
fn linear_figures_fit_their_data() {
    let seed = case("cases/ma2013.toml");
    let s = seed.to_str().unwrap();
    check(
        &draw("campbell", &["campbell", s, "--speeds", "0:10000:250"]),
        &["campbell"],
    );
    check(
        &draw("modal", &["modal", s, "--speed", "1000"]),
        &["mode_shapes"],
    );
    // `unbalance` records the case's own node when none is given.
    check(
        &draw("unbalance", &["unbalance", s, "--speeds", "100:10000:50"]),
        &[],
    );
}

#[test]
fn sweep_runup_and_branch_figures_fit_their_data() {
    let loose = case("tests/cases/jeffcott_loose.toml");
    let l = loose.to_str().unwrap();
    check(
        &draw(
            "sweep",
            &[
                "sweep",
                l,
                "--param",
                "speed_rpm=500:3000:12",
                "--revs",
                "100",
                "--transient",
                "50",
                "--no-lyapunov",
                "--no-floquet",
            ],
        ),
        &["bifurcation", "cascade"],
    );
    check(
        &draw(
            "continue",
            &["continue", l, "--param", "speed_rpm=1000:2000"],
        ),
        &["branch"],
    );
    let linear = case("tests/cases/jeffcott_linear.toml");
    check(
        &draw(
            "runup",
            &[
                "runup",
                linear.to_str().unwrap(),
                "--from",
                "500",
                "--to",
                "3000",
                "--rate",
                "500",
            ],
        ),
        &["bode", "polar", "waterfall", "orbits"],
    );
}
