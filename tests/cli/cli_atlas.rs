//! `rotorfault atlas`: the page and every image are written and listed, the computed signature
//! table agrees with the handbook where the physics says it must, the characteristic order
//! grows with the severity, faults a rig cannot carry are skipped with a reason, bad input is
//! refused with exit 2.
//!
//! One `--quick` atlas of a Jeffcott rotor on a loose pedestal (`tests/cases/jeffcott_loose.toml`,
//! gravity on, 4 elements) serves every check; it runs once (about 10 s of CPU).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

fn atlas_dir() -> &'static (PathBuf, Value) {
    static DIR: OnceLock<(PathBuf, Value)> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("rotorfault-atlas-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml");
        let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
            .arg("atlas")
            .arg(&case)
            .args(["--quick", "--threads", "2", "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        (dir, summary)
    })
}

fn fault<'a>(s: &'a Value, name: &str) -> &'a Value {
    s["faults"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["fault"] == name)
        .unwrap_or_else(|| panic!("no row {name}"))
}

#[test]
fn the_page_shows_every_image_and_every_image_exists() {
    let (dir, s) = atlas_dir();
    assert_eq!(s["complete"], true);
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    // Every <img src> exists and is a real PNG.
    let srcs: Vec<&str> = index
        .split("<img src=\"")
        .skip(1)
        .map(|t| t.split('"').next().unwrap())
        .collect();
    assert!(srcs.len() >= 4, "only {} images", srcs.len());
    for src in &srcs {
        let size = std::fs::metadata(dir.join(src))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(size > 5_000, "{src} missing or empty ({size} bytes)");
    }
    // Every PNG written is shown, and summary.json lists the same figures.
    let mut written: Vec<String> = std::fs::read_dir(dir.join("fig"))
        .unwrap()
        .map(|e| format!("fig/{}", e.unwrap().file_name().to_string_lossy()))
        .filter(|n| n.ends_with(".png"))
        .collect();
    written.sort();
    let mut shown: Vec<String> = srcs.iter().map(|s| s.to_string()).collect();
    shown.sort();
    assert_eq!(written, shown);
    let mut listed: Vec<String> = s["faults"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| f["figures"].as_array().unwrap().iter())
        .flat_map(|v| v.as_array().unwrap().iter())
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    listed.sort();
    assert_eq!(listed, shown);
    // Four figures (spectrum, full spectrum, orbit, Bode) per severity that ran.
    let h = fault(s, "healthy");
    assert_eq!(h["figures"][0].as_array().unwrap().len(), 4);
    // The table as CSV: a header and one line per fault and severity (or skipped fault).
    let csv = std::fs::read_to_string(dir.join("signature_table.csv")).unwrap();
    assert!(csv.starts_with("fault,severity,"));
    assert!(csv.lines().count() >= 1 + 1 + 3 * 3, "{csv}");
    assert!(index.contains("data-images-ok"), "no image self-check");
}

#[test]
fn the_healthy_rig_is_1x() {
    let (_, s) = atlas_dir();
    let h = fault(s, "healthy");
    assert_eq!(h["verdict"], "yes (1/1)", "{h}");
    let m = &h["severities"][0]["measures"];
    assert_eq!(m["dominant"][0]["order"], 1.0);
    assert_eq!(m["precession"], "forward");
}

#[test]
fn misalignment_is_2x_and_grows_with_the_offset() {
    let (_, s) = atlas_dir();
    let f = fault(s, "misalignment");
    let sev = f["severities"].as_array().unwrap();
    let ratio: Vec<f64> = sev
        .iter()
        .map(|v| {
            v["measures"]["two_x_m"].as_f64().unwrap() / v["measures"]["one_x_m"].as_f64().unwrap()
        })
        .collect();
    // The 2X force k_c δ/2 is linear in δ = 1, 2, 4 R₁ and the rotor linear but for it: the
    // 2X/1X ratio doubles from one severity to the next.
    assert!(ratio[2] >= 0.5, "2X/1X {ratio:?}");
    for w in ratio.windows(2) {
        assert!((w[1] / w[0] - 2.0).abs() < 0.2, "2X/1X {ratio:?}");
    }
    assert_eq!(f["monotone"], true);
}

#[test]
fn the_crack_shows_its_2x_resonance_near_half_the_first_critical() {
    let (_, s) = atlas_dir();
    let n1 = s["n1_rpm"].as_f64().unwrap();
    let f = fault(s, "crack");
    let mut last = 0.0;
    for v in f["severities"].as_array().unwrap() {
        let two = v["runup"]["orders"]
            .as_array()
            .unwrap()
            .iter()
            .find(|o| o["order"] == 2.0)
            .unwrap();
        let at = two["window_peak_rpm"].as_f64().unwrap();
        let amp = two["window_peak_m"].as_f64().unwrap();
        assert!(
            (at / (0.5 * n1) - 1.0).abs() < 0.2,
            "2X peak at {at} r/min, N1 {n1}"
        );
        assert!(two["resonance_ratio"].as_f64().unwrap() >= 1.5, "{two}");
        assert!(
            amp > last,
            "2X peak does not grow with depth: {amp} after {last}"
        );
        last = amp;
    }
    assert!(
        f["verdict"].as_str().unwrap().starts_with("yes"),
        "{}",
        f["verdict"]
    );
}

/// Above twice the first critical (the template runs at 2.8 N₁) the partial rub bounces on
/// the stator every second revolution: the largest line is 1/2X, larger than 1X, with as much
/// backward as forward power, and the contact is partial. Measured on this quick atlas:
/// 1/2X/1X = 4.20, 3.47, 2.77; backward power 50.3, 49.9, 50.8 %; in contact 25–38 %. At the
/// first critical (session 6) the same rub had no fractional order at all.
#[test]
fn the_rub_bounces_at_half_order_with_backward_whirl_above_twice_the_critical() {
    let (_, s) = atlas_dir();
    let n1 = s["n1_rpm"].as_f64().unwrap();
    let f = fault(s, "rub");
    assert_eq!(f["verdict"], "yes (3/3)", "{}", f["verdict"]);
    for v in f["severities"].as_array().unwrap() {
        let speed = v["speed_rpm"].as_f64().unwrap();
        assert!((speed / n1 - 2.8).abs() < 1e-9, "{speed} r/min, N1 {n1}");
        let m = &v["measures"];
        let one = m["one_x_m"].as_f64().unwrap();
        let half = m["half_x_m"].as_f64().unwrap();
        assert!(half > 1.5 * one, "1/2X {half:e} vs 1X {one:e}");
        assert_eq!(m["dominant"][0]["order"], 0.5, "{}", m["dominant"]);
        let bw = m["backward_fraction"].as_f64().unwrap();
        assert!(bw > 0.3, "backward power {bw}");
        let contact = m["contact_fraction"][0].as_f64().unwrap();
        assert!(contact > 0.1 && contact < 0.6, "in contact {contact}");
    }
}

#[test]
fn looseness_adds_harmonics_growing_as_the_bolts_loosen() {
    let (_, s) = atlas_dir();
    let f = fault(s, "looseness");
    assert!(f["skipped"].is_null(), "{}", f["skipped"]);
    let sev = f["severities"].as_array().unwrap();
    let sup: Vec<f64> = sev
        .iter()
        .map(|v| v["measures"]["superharmonic_ratio"].as_f64().unwrap())
        .collect();
    assert!(sup[2] > sup[0], "super-harmonic ratios {sup:?}");
    assert!(
        f["verdict"].as_str().unwrap() != "no (0/3)",
        "{}",
        f["verdict"]
    );
}

#[test]
fn a_failed_or_skipped_fault_is_never_a_result() {
    let (_, s) = atlas_dir();
    for f in s["faults"].as_array().unwrap() {
        if let Some(why) = f["skipped"].as_str() {
            assert_eq!(f["verdict"], "skipped");
            assert!(!why.is_empty());
            assert!(f["severities"].as_array().unwrap().is_empty());
        }
        for v in f["severities"].as_array().unwrap() {
            if !v["failed"].as_array().unwrap().is_empty() {
                assert!(v["check"].is_null() || v["runup"].is_null(), "{v}");
            }
        }
    }
}

#[test]
fn a_negative_speed_is_refused_with_exit_2() {
    let dir = std::env::temp_dir().join(format!("rotorfault-atlas-bad-{}", std::process::id()));
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_rub.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("atlas")
        .arg(&case)
        .args(["--speed=-5", "--quick", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--speed"));
}

/// `cases/jeffcott_rub.toml` has no pedestal and no gravity: looseness and oil whirl cannot be
/// put on it, and the page and JSON say why instead of failing.
#[test]
fn a_case_without_pedestal_skips_the_looseness_with_its_reason() {
    let dir = std::env::temp_dir().join(format!("rotorfault-atlas-skip-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_rub.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("atlas")
        .arg(&case)
        .args(["--quick", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: Value = serde_json::from_slice(&out.stdout).unwrap();
    let l = fault(&s, "looseness");
    assert_eq!(l["verdict"], "skipped");
    assert!(l["skipped"].as_str().unwrap().contains("pedestal"), "{l}");
    let w = fault(&s, "oil_whirl");
    assert!(w["skipped"].as_str().unwrap().contains("gravity"), "{w}");
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(index.contains("Skipped: the case has no [[pedestal]]"));
    // The other faults ran: misalignment shows its 2X there too.
    assert!(fault(&s, "misalignment")["verdict"]
        .as_str()
        .unwrap()
        .starts_with("yes"));
}

/// Oil whirl shows in the quick atlas: above the film's onset every severity's largest line is
/// a forward sub-synchronous whirl larger than 1X, below 1/2X, and at 1.1 N_th it lies in the
/// handbook band 0.42–0.49X (session 7 read "no (0/3)": the steady runs stopped before the
/// whirl grew, from a 1X orbit that quenched it; the template now runs 14 linear e-foldings
/// from a 1X orbit of at most 0.25 c). Measured on this quick atlas: 0.458X, 0.438X, 0.396X
/// (the last locked to the first mode: whip), 15.5, 18.3, 13.6 × 1X, backward share ≤ 0.009.
#[test]
fn oil_whirl_shows_sub_synchronous_whirl_above_the_onset() {
    let (_, s) = atlas_dir();
    let f = fault(s, "oil_whirl");
    assert!(f["skipped"].is_null(), "{}", f["skipped"]);
    assert_eq!(f["verdict"], "yes (3/3)", "{}", f["verdict"]);
    let mut orders = Vec::new();
    for v in f["severities"].as_array().unwrap() {
        let l = &v["measures"]["largest_subsynchronous"];
        let (o, ratio, bw) = (
            l["order"].as_f64().unwrap(),
            l["ratio_to_1x"].as_f64().unwrap(),
            l["backward_share"].as_f64().unwrap(),
        );
        eprintln!(
            "{}: {o:.3}X, {ratio:.1} × 1X, backward share {bw:.3}",
            v["label"]
        );
        assert!(o > 0.3 && o < 0.49, "{o}");
        assert!(ratio > 3.0, "{ratio}");
        assert!(bw < 0.1, "{bw}");
        orders.push(o);
    }
    assert!((0.42..=0.49).contains(&orders[0]), "{orders:?}");
}

/// Every run-up's tracking window comes from the periods its own section showed, whatever the
/// fault: the lcm of those periods (1 when none; 2X and 3X close over one revolution), and
/// every `k/p < 1` in lowest terms of a detected period `p` is tracked; the one the reason
/// names the largest over the period's stretch is the fraction nearest the steady run's largest
/// sub-synchronous line (the run-up and the steady run see the same motion); the period-1
/// faults (healthy, crack, misalignment) keep one revolution. Measured on this quick atlas: oil
/// whirl s3 P5 over 22 revolutions of its dwell (its whirl at 0.396X is within 1 % of 2/5X),
/// window 5, 1/5X…4/5X tracked, 2/5X the largest (636 µm); the rub, whose run-up is five times
/// slower than the budget's, P2 at every severity (79, 31, 24 revolutions), window 2, 1/2X
/// tracked; every other run no period ≥ 2 over four periods, window 1 (healthy P1 over 60 % of
/// its revolutions, the rest the fast passage of the critical; the oil whirl at 0.458X and
/// 0.438X is refused by the contrast).
#[test]
fn each_runups_window_comes_from_its_own_period() {
    let (_, s) = atlas_dir();
    for f in s["faults"].as_array().unwrap() {
        for v in f["severities"].as_array().unwrap() {
            let ru = &v["runup"];
            let w = ru["window_revs"].as_u64().unwrap();
            let periods: Vec<u64> = ru["periods"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p.as_u64().unwrap())
                .collect();
            let why = ru["window"].as_str().unwrap();
            eprintln!("{} s{}: {w} ({why})", f["fault"], v["severity"]);
            let gcd = |a: u64, b: u64| (1..=a.min(b)).rev().find(|g| a % g == 0 && b % g == 0);
            let lcm = periods.iter().fold(1, |l, &p| l / gcd(l, p).unwrap() * p);
            assert_eq!(w, lcm, "{why}");
            let tracked: Vec<f64> = ru["orders"]
                .as_array()
                .unwrap()
                .iter()
                .map(|o| o["order"].as_f64().unwrap())
                .collect();
            let leading: Vec<f64> = ru["leading"]
                .as_array()
                .unwrap()
                .iter()
                .map(|o| o.as_f64().unwrap())
                .collect();
            assert_eq!(leading.len(), periods.len(), "{leading:?} {periods:?}");
            for (p, lead) in periods.iter().zip(&leading) {
                assert!(why.contains(&format!("P{p} over")), "{why}");
                let mine: Vec<f64> = (1..*p)
                    .filter(|&k| gcd(k, *p) == Some(1))
                    .map(|k| k as f64 / *p as f64)
                    .collect();
                for m in &mine {
                    assert!(
                        tracked.iter().any(|t| (t - m).abs() < 1e-12),
                        "{m} {tracked:?}"
                    );
                }
                assert!(
                    mine.iter().any(|m| (m - lead).abs() < 1e-12),
                    "{lead} {mine:?}"
                );
                // The steady run's sub-synchronous line, where there is one, is nearest it.
                let line = &v["measures"]["largest_subsynchronous"]["order"];
                if let Some(l) = line.as_f64() {
                    let near = mine
                        .iter()
                        .min_by(|a, b| (*a - l).abs().total_cmp(&(*b - l).abs()))
                        .unwrap();
                    assert!((near - lead).abs() < 1e-12, "line {l}: {lead} {why}");
                }
                assert!(why.contains("the largest over the P"), "{why}");
            }
            if periods.is_empty() {
                assert!(why.starts_with("no period"), "{why}");
                assert_eq!(tracked, vec![2.0, 3.0]);
            }
            let name = f["fault"].as_str().unwrap();
            if ["healthy", "crack", "misalignment"].contains(&name) {
                assert_eq!(w, 1, "{name} {why}");
            }
            // The rub's period 2 (its run-up five times slower than the budget's).
            if name == "rub" {
                assert_eq!((w, periods.clone()), (2, vec![2]), "{why}");
            }
        }
    }
    // The oil whirl at 0.396X (s3) is P5 with its line at 2/5X, which is drawn.
    let ow = &fault(s, "oil_whirl")["severities"][2]["runup"];
    assert_eq!(ow["periods"], serde_json::json!([5]), "{ow}");
    assert_eq!(ow["leading"], serde_json::json!([0.4]), "{ow}");
    let svg = std::fs::read_to_string(atlas_dir().0.join("fig/oil_whirl_s3_bode.svg")).unwrap();
    assert!(
        svg.contains("2X/5") && !svg.contains("1X/5"),
        "the Bode draws 2X/5"
    );
    let svg = std::fs::read_to_string(atlas_dir().0.join("fig/rub_s1_bode.svg")).unwrap();
    assert!(svg.contains("1X/2"), "the rub's Bode draws 1X/2");
}

/// The oil-whirl run-up's dwell at its top speed is drawn against time (a speed-axis Bode folds
/// it onto one speed): a fifth figure per severity, and the summary says how much the
/// non-synchronous motion grew in it, over 12-revolution windows. Measured on this quick atlas:
/// 9.25, 9.04, 8.73 e-foldings (last quarter 0.08, 0.16, 0.20: saturated).
#[test]
fn the_oil_whirl_dwell_is_drawn_against_time() {
    let (dir, s) = atlas_dir();
    let f = fault(s, "oil_whirl");
    for (k, v) in f["severities"].as_array().unwrap().iter().enumerate() {
        let d = &v["runup"]["dwell"];
        let e = d["efolds"].as_f64().unwrap();
        assert!(e > 5.0, "{d}");
        // Saturated by the end of the dwell (measured ≤ 0.20; about 3×).
        assert!(d["efolds_last_quarter"].as_f64().unwrap() < 0.6, "{d}");
        assert_eq!(d["window_revs"].as_u64(), Some(12), "{d}");
        assert!(d["revolutions"].as_f64().unwrap() > 50.0, "{d}");
        let figs: Vec<&str> = f["figures"][k]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_str().unwrap())
            .collect();
        let dwell = format!("fig/oil_whirl_s{}_dwell.png", k + 1);
        assert!(figs.contains(&dwell.as_str()), "{figs:?}");
        assert!(dir.join(&dwell).is_file());
    }
    // A run-up without a dwell has no such figure.
    assert!(fault(s, "crack")["severities"][0]["runup"]["dwell"].is_null());
}
