//! Sweep outputs of contact cases: `points.csv` keeps its columns and appends the signatures'
//! (1X, 2X, 1/2X semi-major axes, backward fraction, means) and, per contact element, the
//! contact fraction and largest contact force; `points.json` carries `contacts` and
//! `backward_fraction`. Checked against `simulate --json` of the same point and, for the
//! backward fraction of a P1 elliptic orbit, against its 1X forward and backward circles.
use std::process::Command;

fn sweep(name: &str, args: &[&str]) -> (Vec<String>, Vec<Vec<String>>, serde_json::Value) {
    let out = std::env::temp_dir().join(format!("rotorfault_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args(["sweep", "cases/jeffcott_rub.toml"])
        .args(args)
        .args(["--no-lyapunov", "--no-floquet", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("points.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let json =
        serde_json::from_str(&std::fs::read_to_string(out.join("points.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    (head, rows, json)
}

fn col(head: &[String], row: &[String], name: &str) -> f64 {
    let i = head
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("{name}: {head:?}"));
    row[i].parse().unwrap()
}

#[test]
fn a_rub_sweep_reports_contacts_and_signatures_per_point() {
    let (head, rows, json) = sweep(
        "rub_sweep",
        &[
            "--param",
            "fault[0].friction=[0.0,0.1]",
            "--speed",
            "2600",
            "--revs",
            "20",
        ],
    );
    let base = [
        "fault[0].friction",
        "verdict",
        "period",
        "lyapunov_per_rev",
        "zero_one_k",
        "distinct_poincare_points",
        "peak_to_peak_y_m",
        "peak_to_peak_z_m",
        "switches",
        "sliding_s",
    ];
    assert_eq!(
        &head[..base.len()],
        &base,
        "the existing columns come first, unchanged"
    );
    let added = [
        "amp_1x_m",
        "amp_2x_m",
        "amp_half_x_m",
        "backward_fraction",
        "dc_y_m",
        "dc_z_m",
        "contact_fraction",
        "max_contact_force_n",
        "error",
        "status",
        "missing",
    ];
    assert_eq!(&head[base.len()..], &added);
    // The μ = 0.1 point against simulate at the same settings.
    let o = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args([
            "simulate",
            "cases/jeffcott_rub.toml",
            "--speed",
            "2600",
            "--revs",
            "20",
        ])
        .args(["--no-lyapunov", "--no-floquet", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = &v["contacts"][0];
    let row = &rows[1];
    assert_eq!(
        col(&head, row, "contact_fraction"),
        c["contact_fraction"].as_f64().unwrap()
    );
    assert_eq!(
        col(&head, row, "max_contact_force_n"),
        c["max_contact_force_n"].as_f64().unwrap()
    );
    let h1 = v["signatures"]["harmonics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|h| h["order"] == 1.0)
        .unwrap();
    assert_eq!(
        col(&head, row, "amp_1x_m"),
        h1["ellipse"]["semi_major"].as_f64().unwrap()
    );
    assert_eq!(
        col(&head, row, "dc_y_m"),
        v["signatures"]["dc_y"].as_f64().unwrap()
    );
    let p = &json["points"][1];
    assert_eq!(p["contacts"][0]["name"], "rub at node 3");
    assert_eq!(p["contacts"][0]["contact_fraction"], 1.0);
    // A forward full annular rub: no backward whirl to speak of.
    assert!(col(&head, row, "backward_fraction") < 1e-6);
}

/// A contact-free P1 elliptic orbit on anisotropic bearings (kzz soft): its full spectrum is
/// the 1X line, so the backward fraction is `R₋²/(R₊² + R₋²)` of the 1X circles; measured
/// agreement 9.3e-15 (2026-12-15, the other lines are round-off); 3x.
#[test]
fn the_backward_fraction_of_an_elliptic_orbit_is_that_of_its_1x_circles() {
    let (head, rows, json) = sweep(
        "rub_sweep_backward",
        &[
            "--set",
            "fault[0].clearance=0.01",
            "--set",
            "bearing[0].kzz=2e4",
            "--set",
            "bearing[1].kzz=2e4",
            "--param",
            "speed_rpm=[2500]",
            "--revs",
            "20",
            "--transient",
            "200",
            // The full model: the identity holds to round-off there.
            "--reduce",
            "off",
        ],
    );
    let p = &json["points"][0];
    let h1 = p["signatures"]["harmonics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|h| h["order"] == 1.0)
        .unwrap();
    let (f, b) = (
        h1["forward"].as_f64().unwrap(),
        h1["backward"].as_f64().unwrap(),
    );
    let expect = b * b / (f * f + b * b);
    let got = col(&head, &rows[0], "backward_fraction");
    eprintln!("backward fraction {got} vs 1X circles {expect}");
    assert!(expect > 0.01, "the orbit must be elliptic: {expect}");
    assert!((got - expect).abs() < 3e-14, "{got} vs {expect}");
    assert_eq!(col(&head, &rows[0], "contact_fraction"), 0.0);
}
