//! The first hour of a new user (issue 19): each typical mistake gets a message that names its
//! real source and teaches the fix, with exit code 2; pipes close quietly; every summary.json
//! says what it was made from.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rotorfault"))
}

fn seed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ma2013.toml")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-1h-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Run with `args` after the seed case; return the output.
fn on_seed(cmd: &str, args: &[&str]) -> Output {
    bin().arg(cmd).arg(seed()).args(args).output().unwrap()
}

/// Exit code 2 and the single stderr message, which must contain every one of `needles`.
fn input_error(out: &Output, needles: &[&str]) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn a_file_speed_of_zero_is_blamed_on_the_file_not_on_a_flag() {
    let out = on_seed("simulate", &["--set", "speed_rpm=0", "--revs", "4"]);
    let err = input_error(&out, &["speed_rpm = 0", "positive speed"]);
    assert!(!err.contains("--speed 0"), "{err}");
}

#[test]
fn a_bad_sweep_param_is_blamed_on_param() {
    let dir = tmp("param");
    let out = on_seed(
        "sweep",
        &["--param", "foo=1:2:3", "--out", dir.to_str().unwrap()],
    );
    let err = input_error(&out, &["--param foo=1", "unknown key"]);
    assert!(!err.contains("--set"), "{err}");
}

#[test]
fn keys_without_their_unit_suffix_get_a_suggestion() {
    let out = on_seed("critical", &["--set", "speed=1000"]);
    input_error(&out, &["did you mean `speed_rpm`"]);
    let out = on_seed("critical", &["--set", "unbalance[0].phase=90"]);
    input_error(&out, &["did you mean `phase_deg`"]);
}

#[test]
fn numbers_with_units_are_explained() {
    let out = on_seed("critical", &["--set", "pedestal[0].support.kb1=2e4N"]);
    input_error(&out, &["numbers carry no units", "SI units", "write `2e4`"]);
    // The same mistake in the file itself.
    let text = std::fs::read_to_string(seed()).unwrap();
    let bad = text.replacen("od = 0.075", "od = 75mm", 1);
    assert_ne!(bad, text);
    let dir = tmp("units");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mm.toml");
    std::fs::write(&file, bad).unwrap();
    let out = bin().arg("critical").arg(&file).output().unwrap();
    input_error(&out, &["mm.toml:", "numbers carry no units", "write `75`"]);
}

#[test]
fn an_override_that_conflicts_with_the_file_is_named() {
    let out = on_seed("critical", &["--set", "disc[0].mass=1"]);
    input_error(&out, &["disc[0].od", "not both", "--set disc[0].mass=1"]);
}

#[test]
fn a_directory_or_a_missing_file_is_an_input_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let out = bin().arg("critical").arg(&dir).output().unwrap();
    input_error(&out, &["cases"]);
    let out = bin()
        .arg("critical")
        .arg(dir.join("no-such-case.toml"))
        .output()
        .unwrap();
    input_error(&out, &["no-such-case.toml"]);
}

#[test]
fn zero_modes_is_an_error_not_an_empty_table() {
    let out = on_seed("modal", &["--speed", "1000", "--modes", "0"]);
    input_error(&out, &["--modes 0"]);
    let out = on_seed("campbell", &["--speeds", "0:1000:500", "--modes", "0"]);
    input_error(&out, &["--modes 0"]);
}

#[test]
fn millimetres_typed_as_metres_warn_but_run() {
    let sets = ["shaft[0].od=10", "shaft[1].od=10", "shaft[2].od=10"];
    let mut cmd = bin();
    cmd.arg("critical")
        .arg(seed())
        .args(["--range", "1:100000"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("warning: shaft outer diameter 10 m"), "{err}");
    assert!(err.contains("were millimetres typed?"), "{err}");
    // The seed case itself is plausible.
    let out = on_seed("critical", &[]);
    assert!(out.status.success());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
}

#[test]
fn a_closed_pipe_ends_the_run_quietly() {
    let mut child = bin()
        .arg("campbell")
        .arg(seed())
        .args(["--speeds", "0:10000:20", "--json"]) // ~190 kB, three pipe buffers
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read one byte, then hang up, as `| head -c 1` does.
    let mut stdout = child.stdout.take().unwrap();
    let mut one = [0u8; 1];
    stdout.read_exact(&mut one).unwrap();
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.is_empty(), "{err}");
}

#[test]
fn summary_records_its_provenance() {
    let dir = tmp("prov");
    let out = on_seed(
        "critical",
        &[
            "--set",
            "gravity.enabled=false",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(out.status.success());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let p = &s["provenance"];
    assert_eq!(p["case"]["name"], "ma2013");
    assert_eq!(p["case"]["overrides"][0], "gravity.enabled=false");
    assert!(p["case"]["path"].as_str().unwrap().ends_with("ma2013.toml"));
    // FNV-1a of the file's text, as the sweep store computes it.
    let text = std::fs::read_to_string(seed()).unwrap();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in text.as_bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    assert_eq!(p["case"]["fnv1a64"], format!("{h:016x}"));
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    assert!(p["threads"].as_u64().unwrap() >= 1);
    let cl: Vec<&str> = p["command_line"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(cl[1], "critical");
    assert!(cl.contains(&"gravity.enabled=false"));
}

#[test]
fn modal_out_draws_the_mode_shapes() {
    let dir = tmp("modal");
    let out = on_seed(
        "modal",
        &[
            "--speed",
            "1680",
            "--modes",
            "4",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(dir.join("mode_shapes.svg")).unwrap();
    for label in [
        "Mode 1 (backward",
        "Mode 4 (forward",
        "disc (node 8)",
        "bearing (node 26)",
    ] {
        assert!(svg.contains(label), "`{label}` not in the figure");
    }
    let png = std::fs::read(dir.join("mode_shapes.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn the_spectrum_is_drawn_as_far_as_its_content() {
    use rotorfault::figures::content_max_order;
    let orders: Vec<f64> = (0..=400).map(|i| i as f64 * 0.05).collect();
    let line = |at: f64, a: f64| move |o: f64| if (o - at).abs() < 1e-9 { a } else { 0.0 };
    // 1X and 2X only: the default floor 4.5 keeps 1X..4X whole on the axis.
    let amp: Vec<f64> = orders
        .iter()
        .map(|&o| line(1.0, 1.0)(o) + line(2.0, 0.3)(o))
        .collect();
    assert_eq!(content_max_order(&orders, &amp), 4.5);
    // An impact harmonic at 9X above 1 % of the peak extends the axis past it.
    let amp: Vec<f64> = orders
        .iter()
        .map(|&o| line(1.0, 1.0)(o) + line(9.0, 0.02)(o))
        .collect();
    assert_eq!(content_max_order(&orders, &amp), 9.5);
    // Below 1 % it does not.
    let amp: Vec<f64> = orders
        .iter()
        .map(|&o| line(1.0, 1.0)(o) + line(9.0, 0.005)(o))
        .collect();
    assert_eq!(content_max_order(&orders, &amp), 4.5);
    // Never past the spectrum's own end.
    let amp: Vec<f64> = orders
        .iter()
        .map(|&o| line(1.0, 1.0)(o) + line(20.0, 0.5)(o))
        .collect();
    assert_eq!(content_max_order(&orders, &amp), 20.0);
}

#[test]
fn simulate_rejects_a_bad_max_order() {
    let out = on_seed("simulate", &["--revs", "4", "--max-order", "0"]);
    input_error(&out, &["--max-order 0"]);
}

#[test]
fn a_flat_orbit_gets_a_stretched_panel_and_a_round_one_does_not() {
    use rotorfault::plot::{orbit, OrbitData, OrbitPlot};
    let dir = tmp("orbit");
    std::fs::create_dir_all(&dir).unwrap();
    let th: Vec<f64> = (0..200).map(|i| i as f64 * 0.0314159).collect();
    let ellipse = |ry: f64, rz: f64| {
        OrbitData::new(
            "o",
            th.iter().map(|t| ry * t.cos()).collect(),
            th.iter().map(|t| rz * t.sin()).collect(),
        )
    };
    let svg = |name: &str, o: OrbitData| {
        orbit(&dir.join(name), &OrbitPlot::new("t", vec![o])).unwrap();
        std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap()
    };
    let flat = svg("flat", ellipse(400.0, 0.6));
    assert!(flat.contains("z stretched ×667"), "no stretched panel");
    let round = svg("round", ellipse(400.0, 300.0));
    assert!(!round.contains("stretched"));
    // Just above the threshold ratio (1.5 % > 1 %) the equal-scale panel is enough.
    let edge = svg("edge", ellipse(100.0, 1.5));
    assert!(!edge.contains("stretched"));
}

#[test]
fn a_refused_resume_names_the_option_that_differs() {
    let dir = tmp("resume");
    let run = |revs: &str| {
        on_seed(
            "sweep",
            &[
                "--param",
                "speed_rpm=1000:1100:2",
                "--revs",
                revs,
                "--transient",
                "5",
                "--no-lyapunov",
                "--no-floquet",
                "--json",
                "--resume",
                "--out",
                dir.to_str().unwrap(),
            ],
        )
    };
    let first = run("8");
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let err = input_error(&run("9"), &["option `revs`: 8 vs now 9"]);
    assert!(
        !err.contains("\"transient\""),
        "the unchanged options are not dumped: {err}"
    );
}

#[test]
fn one_poincare_point_is_singular_in_the_reason() {
    let out = on_seed(
        "simulate",
        &[
            "--speed",
            "1680",
            "--revs",
            "60",
            "--transient",
            "200",
            "--no-lyapunov",
            "--json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let reason = v["reason"].as_str().unwrap_or_default().to_string();
    assert!(reason.contains("1 Poincaré point recurs"), "{v}");
}

/// The store identifies the case by its text, not by the path typed: a sweep resumed from
/// another working directory (a relative path instead of an absolute one) is accepted, and
/// `sweep.json` names the file without its directory.
#[test]
fn a_resume_from_another_directory_is_accepted() {
    let dir = tmp("resume-cwd");
    let run = |cwd: &Path, case: &Path| {
        bin()
            .current_dir(cwd)
            .arg("sweep")
            .arg(case)
            .args([
                "--param",
                "speed_rpm=1000:1100:2",
                "--revs",
                "8",
                "--transient",
                "5",
                "--no-lyapunov",
                "--no-floquet",
                "--json",
                "--resume",
                "--out",
                dir.to_str().unwrap(),
            ])
            .output()
            .unwrap()
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let first = run(root, Path::new("cases/ma2013.toml"));
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let again = run(&std::env::temp_dir(), &seed());
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let manifest = std::fs::read_to_string(dir.join("sweep.json")).unwrap();
    assert!(
        manifest.contains("\"case_name\": \"ma2013.toml\""),
        "{manifest}"
    );
}

fn jeffcott_loose() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml")
}

/// CSV columns by name.
fn csv_columns(path: &Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); head.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse().unwrap());
        }
    }
    head.into_iter().zip(cols).collect()
}

#[test]
fn the_y_vy_section_draws_velocities_that_the_csv_holds() {
    let dir = tmp("section");
    let out = bin()
        .env(rotorfault::plot::probe::LAYOUT_ENV, "1")
        .args(["simulate"])
        .arg(jeffcott_loose())
        .args([
            "--revs",
            "40",
            "--transient",
            "20",
            "--no-lyapunov",
            "--no-floquet",
        ])
        .args(["--section", "y,vy", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let pc = csv_columns(&dir.join("poincare.csv"));
    for c in ["rev", "y_m", "z_m", "vy_m_s", "vz_m_s"] {
        assert!(pc.contains_key(c), "poincare.csv lacks {c}");
    }
    // The velocities are those of the record at each revolution's last sample: the last 40
    // revolutions of timeseries_tail.csv end on the same samples.
    let ts = csv_columns(&dir.join("timeseries_tail.csv"));
    let spr = ts["t_s"].len() / 40;
    for r in 0..40 {
        let k = (r + 1) * spr - 1;
        assert_eq!(pc["vy_m_s"][r], ts["vy_m_s"][k], "rev {r}");
        assert_eq!(pc["vz_m_s"][r], ts["vz_m_s"][k], "rev {r}");
        assert_eq!(pc["y_m"][r], ts["y_m"][k], "rev {r}");
    }
    // The figure is drawn in (y, ẏ), in µm and mm/s.
    let l = rotorfault::plot::probe::read_layout(&dir.join("poincare")).unwrap();
    assert!(l.text("ẏ (mm/s)").is_some() && l.text("y (µm)").is_some());
    assert!(l.clipped_texts().is_empty(), "{:?}", l.clipped_texts());
    // A plane that does not exist is an input error naming the choices.
    let out = bin()
        .arg("simulate")
        .arg(jeffcott_loose())
        .args(["--revs", "4", "--section", "y,vz"])
        .output()
        .unwrap();
    input_error(&out, &["--section", "y,vy"]);
}

#[test]
fn short_revs_warn_at_the_start_that_the_zero_one_test_is_skipped() {
    let out = bin()
        .arg("simulate")
        .arg(jeffcott_loose())
        .args(["--revs", "300", "--transient", "20", "--no-floquet"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let first = err
        .lines()
        .find(|l| l.starts_with("warning:"))
        .unwrap_or_default();
    assert!(
        first.contains("300 recorded revolutions: the 0–1 test needs at least 1000")
            && first.contains("raise --revs"),
        "{err}"
    );
    // Lyapunov: 300 + 20 revolutions are shorter than 40 + 400.
    assert!(
        err.contains("Lyapunov exponent will average fewer than 400"),
        "{err}"
    );
    // A long enough run says nothing of the sort.
    let out = bin()
        .arg("simulate")
        .arg(jeffcott_loose())
        .args([
            "--revs",
            "1000",
            "--transient",
            "20",
            "--no-lyapunov",
            "--no-floquet",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("0–1 test"), "{err}");
}

#[test]
fn continue_into_a_fold_exits_1_with_a_sentence_and_keeps_the_branch() {
    // Natural-parameter continuation of the Jeffcott loose case down in k_b1 meets a cyclic
    // fold near 1.21e5 N/m (0.7 s CPU).
    let dir = tmp("fold");
    let out = bin()
        .env(rotorfault::plot::probe::LAYOUT_ENV, "1")
        .arg("continue")
        .arg(jeffcott_loose())
        .args([
            "--param",
            "pedestal[0].support.kb1=2e5:2e4",
            "--method",
            "natural",
        ])
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("did not reach 20000") && err.contains("cyclic fold"),
        "{err}"
    );
    assert!(
        !err.contains("Failed {") && !err.contains("StopReason"),
        "{err}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["failed"], true);
    assert!(dir.join("branch.csv").exists());
    // The figure: quantity and unit on the axis, not the TOML path; a |μ| axis with ticks.
    let l = rotorfault::plot::probe::read_layout(&dir.join("branch")).unwrap();
    assert!(l.text("k_b1 (N/m)").is_some(), "{:?}", l.texts);
    assert!(!l.has_text_containing("pedestal[0]"));
    for t in ["0.5", "1", "2"] {
        assert!(l.text(t).is_some(), "|μ| tick {t} missing");
    }
    assert!(l.clipped_texts().is_empty() && l.overlapping_texts(2).is_empty());
    assert_eq!(l.legend_boxes().len(), 1, "one legend");
}

#[test]
fn campbell_names_the_planar_pedestal_mode_apart_so_pairs_match() {
    let dir = tmp("campbell-bolts");
    let out = bin()
        .env(rotorfault::plot::probe::LAYOUT_ENV, "1")
        .arg("campbell")
        .arg(seed())
        .args(["--speeds", "0:12000:500", "--regime", "bolts"])
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = rotorfault::plot::probe::read_layout(&dir.join("campbell")).unwrap();
    let names: Vec<String> = l.texts.iter().map(|t| t.text.trim().to_string()).collect();
    assert!(names.contains(&"1P".to_string()), "{names:?}");
    // Each forward mode has its backward partner, and the pair sits side by side at the
    // right edge (the 15 Hz vertical pedestal mode, once called 1B, is 1P now).
    for k in 1..=3 {
        let f = l
            .text(&format!("{k}F"))
            .unwrap_or_else(|| panic!("{k}F in {names:?}"));
        let b = l
            .text(&format!("{k}B"))
            .unwrap_or_else(|| panic!("{k}B in {names:?}"));
        // (The third pair, a disc-tilt mode, splits by gyroscopics: 3F and 3B end 180 px
        // apart at 12 000 r/min; the first two pairs end within 30 px.)
        if k < 3 {
            assert!(
                (f.y0 - b.y0).abs() < 60,
                "{k}F at {} and {k}B at {}",
                f.y0,
                b.y0
            );
        }
    }
    let p = l.text("1P").unwrap();
    let b = l.text("1B").unwrap();
    assert!(p.y0 > b.y0, "1P is the lowest curve");
    assert!(l.clipped_texts().is_empty(), "{:?}", l.clipped_texts());
}
