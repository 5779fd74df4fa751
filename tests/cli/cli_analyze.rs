//! `rotorfault analyze` end to end: signals synthesised from known harmonics and ellipses (the
//! oracle is the synthesis itself, written independently of the library's formulas), the CSV of
//! a `simulate` run against the run's own verdict and signatures, and bad files.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rotorfault"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-analyze-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `header` and rows of numbers (shortest round-trip text) to `dir/name`.
fn write_csv(dir: &Path, name: &str, header: &str, rows: &[Vec<f64>]) -> PathBuf {
    let mut s = format!("{header}\n");
    for r in rows {
        let f: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
        s.push_str(&f.join(","));
        s.push('\n');
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn harmonic(v: &serde_json::Value, order: f64) -> &serde_json::Value {
    v["harmonics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|h| h["order"].as_f64() == Some(order))
        .unwrap_or_else(|| panic!("no order {order}"))
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap()
}

/// Phase difference wrapped to (−180°, 180°].
fn dphase(a: f64, b: f64) -> f64 {
    (a - b + 180.0).rem_euclid(360.0) - 180.0
}

/// One component `a cos(o φ + ψ)` of y and of z.
struct Part {
    order: f64,
    ay: f64,
    py_deg: f64,
    az: f64,
    pz_deg: f64,
}

const PARTS: [Part; 4] = [
    // 1X: z leads y by 90° with az < ay: a backward-turning ellipse component (see below).
    Part {
        order: 1.0,
        ay: 40e-6,
        py_deg: -35.0,
        az: 25e-6,
        pz_deg: 55.0,
    },
    Part {
        order: 0.5,
        ay: 12e-6,
        py_deg: 20.0,
        az: 9e-6,
        pz_deg: -70.0,
    },
    Part {
        order: 2.0,
        ay: 6e-6,
        py_deg: 150.0,
        az: 4e-6,
        pz_deg: 10.0,
    },
    Part {
        order: 3.0,
        ay: 2e-6,
        py_deg: -120.0,
        az: 3e-6,
        pz_deg: 95.0,
    },
];

fn synth(phi: f64, dc: (f64, f64)) -> (f64, f64) {
    let mut y = dc.0;
    let mut z = dc.1;
    for p in &PARTS {
        y += p.ay * (p.order * phi + p.py_deg.to_radians()).cos();
        z += p.az * (p.order * phi + p.pz_deg.to_radians()).cos();
    }
    (y, z)
}

#[test]
fn known_harmonics_are_recovered_to_1e_6() {
    let d = tmp("harmonics");
    let (rpm, spr, revs) = (3000.0, 128usize, 24usize);
    let omega = rpm * PI / 30.0;
    let dt = 2.0 * PI / omega / spr as f64;
    let rows: Vec<Vec<f64>> = (0..=spr * revs)
        .map(|k| {
            let t = k as f64 * dt;
            let (y, z) = synth(omega * t, (3e-5, -1e-5));
            vec![t, y, z]
        })
        .collect();
    let csv = write_csv(&d, "sig.csv", "time_s,probe_y_m,probe_z_m", &rows);
    let v = json_of(
        &bin()
            .arg("analyze")
            .arg(&csv)
            .args([
                "--rpm",
                "3000",
                "--columns",
                "time_s,probe_y_m,probe_z_m",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    assert_eq!(f(&v["samples_per_rev"]), spr as f64);
    assert_eq!(f(&v["revolutions"]), revs as f64);
    assert!((f(&v["speed_rpm"]) / rpm - 1.0).abs() < 1e-12);
    let mut worst = (0.0f64, 0.0f64);
    for p in &PARTS {
        let h = harmonic(&v, p.order);
        for (a, ph, ea, eph) in [
            (&h["amplitude_y"], &h["phase_y_deg"], p.ay, p.py_deg),
            (&h["amplitude_z"], &h["phase_z_deg"], p.az, p.pz_deg),
        ] {
            let ra = (f(a) / ea - 1.0).abs();
            let dp = dphase(f(ph), eph).abs().to_radians();
            worst = (worst.0.max(ra), worst.1.max(dp));
        }
        // Forward and backward circles from the synthesis: y + iz = Σ R₊e^{ioφ} + R₋e^{−ioφ}
        // with R₊ = (Y + iZ)/2, |R₋| = |Y − iZ|/2, Y = a_y e^{iψ_y}, written out in reals here.
        let (yr, yi) = (
            p.ay * p.py_deg.to_radians().cos(),
            p.ay * p.py_deg.to_radians().sin(),
        );
        let (zr, zi) = (
            p.az * p.pz_deg.to_radians().cos(),
            p.az * p.pz_deg.to_radians().sin(),
        );
        let fw = 0.5 * ((yr - zi).powi(2) + (yi + zr).powi(2)).sqrt();
        let bw = 0.5 * ((yr + zi).powi(2) + (yi - zr).powi(2)).sqrt();
        // Measured ≤ 3.6e-15 relative.
        assert!((f(&h["forward"]) / fw - 1.0).abs() < 1e-14, "{h}");
        assert!((f(&h["backward"]) / bw - 1.0).abs() < 1e-14, "{h}");
    }
    // Measured: amplitudes 2.9e-15 relative, phases 5.0e-15 rad (round-off); tolerance 3x,
    // far inside the 1e-6.
    assert!(worst.0 < 1e-14 && worst.1 < 1.5e-14, "{worst:?}");
    // 1X: z = 25 cos(φ + 55°), y = 40 cos(φ − 35°): z leads by 90°, the ellipse turns z → y
    // (backward), semi-axes 40 and 25 µm along y and z.
    let one = harmonic(&v, 1.0);
    assert_eq!(one["ellipse"]["precession"].as_str(), Some("backward"));
    // Measured 7.8e-16.
    assert!((f(&one["ellipse"]["ellipticity"]) - 25.0 / 40.0).abs() < 3e-15);
    assert_eq!(v["orbit"]["precession"].as_str(), Some("backward"));
    // Orders absent from the signal read zero, the means are the offsets (measured
    // 1.2e-20 m and 5.8e-20 m: round-off of 4e-5 m signals).
    assert!(f(&harmonic(&v, 1.5)["amplitude_y"]) < 2e-19);
    assert!((f(&v["signatures"]["dc_y"]) - 3e-5).abs() < 2e-19);
    assert!((f(&v["signatures"]["dc_z"]) + 1e-5).abs() < 2e-19);
    // Sub-harmonic ratio: the 1X/2 semi-major axis over the 1X one.
    let major = |h: &serde_json::Value| f(&h["forward"]) + f(&h["backward"]);
    let sub = major(harmonic(&v, 0.5)) / major(one);
    // Measured 1.3e-15 (2.2e-16 before the phase factors of an order were taken from one
    // table per period, which changes the rounding, not the sum).
    let e = (f(&v["signatures"]["subharmonic_ratio"]) / sub - 1.0).abs();
    eprintln!("measured: subharmonic ratio against the harmonics {e:.1e}");
    assert!(e < 4e-15, "{e:e}");
    assert_eq!(v["verdict"].as_str(), Some("P2"), "{}", v["reason"]);
}

/// `e^{iθ}(a cos oφ + i s b sin oφ)`: an ellipse of semi-axes a ≥ b, major axis at θ, turning
/// forward (y → z) for s = +1.
fn ellipse_rows(
    a: f64,
    b: f64,
    theta_deg: f64,
    s: f64,
    rpm: f64,
    spr: usize,
    revs: usize,
) -> Vec<Vec<f64>> {
    let omega = rpm * PI / 30.0;
    let dt = 2.0 * PI / omega / spr as f64;
    let th = theta_deg.to_radians();
    (0..=spr * revs)
        .map(|k| {
            let t = k as f64 * dt;
            let phi = omega * t;
            let (u, w) = (a * phi.cos(), s * b * phi.sin());
            vec![t, th.cos() * u - th.sin() * w, th.sin() * u + th.cos() * w]
        })
        .collect()
}

#[test]
fn ellipses_of_known_shape_and_precession() {
    let d = tmp("ellipse");
    for (a, b, th, s, prec) in [
        (30e-6, 12e-6, 25.0, 1.0, "forward"),
        (50e-6, 5e-6, -40.0, -1.0, "backward"),
    ] {
        let csv = write_csv(
            &d,
            "e.csv",
            "t,y,z",
            &ellipse_rows(a, b, th, s, 1200.0, 64, 12),
        );
        let v = json_of(
            &bin()
                .arg("analyze")
                .arg(&csv)
                .args(["--rpm", "1200", "--json"])
                .output()
                .unwrap(),
        );
        let o = &v["orbit"];
        assert_eq!(o["precession"].as_str(), Some(prec));
        // Measured: ellipticity 1.3e-15, axes 2.7e-15 relative, axis angle 1.1e-13° (2θ
        // compared: the axis is a direction mod 180°), circles 2.4e-20 m; tolerances ≥ 3x.
        assert!((f(&o["ellipticity"]) - b / a).abs() < 5e-15, "{o}");
        assert!((f(&o["semi_major"]) / a - 1.0).abs() < 1e-14, "{o}");
        assert!((f(&o["semi_minor"]) / b - 1.0).abs() < 1e-14, "{o}");
        assert!(
            dphase(2.0 * f(&o["major_axis_deg"]), 2.0 * th).abs() < 4e-13,
            "{o}"
        );
        // Circles: forward (a + s b)/2, backward (a − s b)/2.
        let h = harmonic(&v, 1.0);
        assert!((f(&h["forward"]) - 0.5 * (a + s * b)).abs() < 1e-19, "{h}");
        assert!((f(&h["backward"]) - 0.5 * (a - s * b)).abs() < 1e-19, "{h}");
        assert_eq!(o["crossings"].as_u64(), Some(0));
        assert_eq!(o["turning_number"].as_i64(), Some(s as i64));
        assert_eq!(v["verdict"].as_str(), Some("P1"));
    }
}

#[test]
fn keyphasor_column_uneven_time_in_milliseconds() {
    // The same harmonics, sampled at uneven instants, time written in ms, and a pulse column
    // high for the first 5 % of each revolution. The speed drifts by 0.2 % over the record
    // (φ = Ω₀t + ½αt²): per-revolution resampling follows it.
    let d = tmp("keyphasor");
    let (rpm, revs) = (1800.0, 30usize);
    let w0 = rpm * PI / 30.0;
    let alpha = 0.002 * w0 / (revs as f64 * 60.0 / rpm);
    let phi_of = |t: f64| w0 * t + 0.5 * alpha * t * t;
    let mut rows = Vec::new();
    let mut t = 0.0;
    let mut k = 7u64;
    let t_end = revs as f64 * 60.0 / rpm;
    while t <= t_end {
        let phi = phi_of(t);
        let (y, z) = synth(phi, (0.0, 0.0));
        let pulse = if (phi / (2.0 * PI)).fract() < 0.05 {
            1.0
        } else {
            0.0
        };
        rows.push(vec![t * 1e3, pulse, y * 1e6, z * 1e6]);
        k = k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (k >> 11) as f64 / (1u64 << 53) as f64;
        t += (60.0 / rpm / 512.0) * (0.8 + 0.4 * u);
    }
    let csv = write_csv(&d, "kp.csv", "t_ms,kp,y_um,z_um", &rows);
    let v = json_of(
        &bin()
            .arg("analyze")
            .arg(&csv)
            .args([
                "--keyphasor",
                "kp",
                "--columns",
                "t_ms,y_um,z_um",
                "--time-unit",
                "ms",
                "--unit",
                "um",
                "--samples-per-rev",
                "256",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    // A pulse edge is located between two samples (up to half a step, π/512 rad, off); the
    // quadratic fit of the marks (resample::regularise_marks) averages that out.
    let mut worst = (0.0f64, 0.0f64);
    for p in &PARTS {
        let h = harmonic(&v, p.order);
        for (a, ph, ea, eph) in [
            (&h["amplitude_y"], &h["phase_y_deg"], p.ay, p.py_deg),
            (&h["amplitude_z"], &h["phase_z_deg"], p.az, p.pz_deg),
        ] {
            worst.0 = worst.0.max((f(a) / ea - 1.0).abs());
            // The mark error shifts the phase of order o by o·δφ: compare per order.
            // φ = 0 is the first mark, at the end of revolution 0 (the record starts high).
            let eph = eph + 360.0 * p.order;
            worst.1 = worst.1.max(dphase(f(ph), eph).abs().to_radians() / p.order);
        }
    }
    // Measured: amplitudes 1.7e-4 relative, phase offset 5.6e-4 rad per order (the marks'
    // jitter left after the quadratic fit; a raw mark errs by up to π/512 = 6e-3); 3x.
    assert!(worst.0 < 5e-4, "{worst:?}");
    assert!(worst.1 < 1.7e-3, "{worst:?}");
    assert_eq!(v["speed_from"].as_str(), Some("keyphasor"));
    assert!(
        (f(&v["speed_rpm"]) / (rpm * 1.001) - 1.0).abs() < 1e-3,
        "{}",
        v["speed_rpm"]
    );
}

fn simulate_then_analyze(name: &str, extra: &[&str]) -> (serde_json::Value, serde_json::Value) {
    let d = tmp(name);
    let seed = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ma2013.toml");
    let run = json_of(
        &bin()
            .arg("simulate")
            .arg(&seed)
            .args([
                "--speed",
                "1680",
                "--revs",
                "36",
                "--transient",
                "300",
                "--no-lyapunov",
            ])
            .args(extra)
            .arg("--out")
            .arg(d.join("run"))
            .arg("--json")
            .output()
            .unwrap(),
    );
    let an = json_of(
        &bin()
            .arg("analyze")
            .arg(d.join("run/timeseries_tail.csv"))
            .args(["--rpm", "1680", "--columns", "t_s,y_m,z_m", "--json"])
            .arg("--out")
            .arg(d.join("analyze"))
            .output()
            .unwrap(),
    );
    for fig in ["spectrum", "full_spectrum", "orbit", "poincare"] {
        assert!(d.join(format!("analyze/{fig}.png")).is_file(), "{fig}");
    }
    (run, an)
}

/// The seed rig at 1680 r/min (λ = 4, condition 1): P1 from rest and P2 from the linear
/// steady state (docs/reproduction.md, "Coexisting attractors"). Analysing the recorded
/// revolutions that `simulate --out` writes (timeseries_tail.csv: the last 40, here all 36,
/// a multiple of 12 so that `analyze` keeps them all) gives the run's verdict and signatures.
#[test]
fn the_csv_of_a_simulate_run_gives_the_runs_verdict_and_signatures() {
    for (name, extra, verdict) in [
        ("p1", vec![], "P1"),
        ("p2", vec!["--initial", "linear"], "P2"),
    ] {
        let (run, an) = simulate_then_analyze(name, &extra);
        assert_eq!(run["verdict"].as_str(), Some(verdict), "{}", run["reason"]);
        assert_eq!(an["verdict"], run["verdict"], "{}", an["reason"]);
        assert_eq!(
            an["distinct_poincare_points"],
            run["distinct_poincare_points"]
        );
        let (rs, asig) = (&run["signatures"], &an["signatures"]);
        let mut worst = (0.0f64, 0.0f64);
        let top = f(&harmonic(rs, 1.0)["ellipse"]["semi_major"]);
        for hr in rs["harmonics"].as_array().unwrap() {
            let ha = harmonic(asig, f(&hr["order"]));
            for (ka, kp) in [
                ("amplitude_y", "phase_y_deg"),
                ("amplitude_z", "phase_z_deg"),
            ] {
                worst.0 = worst.0.max((f(&ha[ka]) - f(&hr[ka])).abs() / top);
                if f(&hr[ka]) > 1e-3 * top {
                    worst.1 = worst.1.max(dphase(f(&ha[kp]), f(&hr[kp])).abs());
                }
            }
        }
        // The resampling grid falls on the run's samples (to 1e-16 s), which come back
        // unchanged: measured difference 0 (P1 and P2); a round-off tolerance.
        assert!(worst.0 < 1e-14 && worst.1 < 1e-12, "{name}: {worst:?}");
        for k in ["precession", "crossings", "turning_number", "period_revs"] {
            assert_eq!(an["orbit"][k], rs["orbit"][k], "{name}: {k}");
        }
        // Identical records: round-off tolerances.
        assert!((f(&an["orbit"]["ellipticity"]) - f(&rs["orbit"]["ellipticity"])).abs() < 1e-14);
        assert!((f(&asig["dc_y"]) - f(&rs["dc_y"])).abs() < 1e-14 * top);
        for k in ["subharmonic_ratio", "superharmonic_ratio"] {
            assert!((f(&asig[k]) - f(&rs[k])).abs() < 1e-14, "{name}: {k}");
        }
    }
}

fn analyze_err(csv: &Path, args: &[&str]) -> String {
    let out = bin().arg("analyze").arg(csv).args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn bad_files_exit_2_with_the_file_line_and_column() {
    let d = tmp("bad");
    let good = ellipse_rows(1e-5, 5e-6, 0.0, 1.0, 600.0, 32, 12);
    let csv = write_csv(&d, "good.csv", "t,y,z", &good);
    let name = csv.display().to_string();
    let e = analyze_err(&csv, &["--rpm", "600", "--columns", "t,y,w"]);
    assert!(e.contains(&format!("{name}:1: no column `w`")), "{e}");
    let e = analyze_err(&csv, &["--rpm", "600", "--columns", "1,2,7"]);
    assert!(e.contains("column 7 out of range"), "{e}");

    let mut rows = good.clone();
    rows[40][1] = f64::NAN;
    let p = write_csv(&d, "nan.csv", "t,y,z", &rows);
    // Row 40 is line 42 (header on line 1).
    let e = analyze_err(&p, &["--rpm", "600"]);
    assert!(
        e.contains(":42, column `y`: NaN is not a finite number"),
        "{e}"
    );

    let mut rows = good.clone();
    rows[100][0] = rows[98][0];
    let p = write_csv(&d, "time.csv", "t,y,z", &rows);
    let e = analyze_err(&p, &["--rpm", "600"]);
    assert!(
        e.contains(":102, column `t`: time") && e.contains("must increase"),
        "{e}"
    );

    let p = write_csv(&d, "short.csv", "t,y,z", &good[..32 * 5]);
    let e = analyze_err(&p, &["--rpm", "600"]);
    assert!(e.contains("whole revolutions (at least 10"), "{e}");

    let p = d.join("fields.csv");
    std::fs::write(&p, "t,y,z\n0,1,2\n1,2\n").unwrap();
    let e = analyze_err(&p, &["--rpm", "600"]);
    assert!(e.contains(":3: 2 fields, the header has 3"), "{e}");

    let p = d.join("text.csv");
    std::fs::write(&p, "t,y,z\n0,1,2\n1,x,2\n").unwrap();
    let e = analyze_err(&p, &["--rpm", "600"]);
    assert!(e.contains(":3, column `y`: `x` is not a number"), "{e}");

    let rows: Vec<Vec<f64>> = good.iter().map(|r| vec![r[0], r[1], r[2], 0.0]).collect();
    let p = write_csv(&d, "kp.csv", "t,y,z,kp", &rows);
    let e = analyze_err(&p, &["--keyphasor", "kp"]);
    assert!(
        e.contains("column `kp`: keyphasor: the column is constant"),
        "{e}"
    );
    let e = analyze_err(&d.join("missing.csv"), &["--rpm", "600"]);
    assert!(e.contains("missing.csv"), "{e}");
    let e = analyze_err(&csv, &["--rpm=-5"]);
    assert!(e.contains("--rpm -5"), "{e}");
}
