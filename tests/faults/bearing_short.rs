//! The short (Ocvirk, π-film) oil-film bearing against its closed forms: static equilibrium
//! eccentricity and attitude against the Ocvirk load-capacity relation, linearised
//! coefficients against finite differences of the film force, and the whirl frequency ratio
//! ≈ 0.5 at the onset of instability of a rigid rotor. Case: cases/jeffcott_short.toml.

use std::path::{Path, PathBuf};
use std::process::Command;

use rotorfault::fault::bearing_short::short_force;
use rotorfault::linear::stability_threshold;
use rotorfault::model::case::BearingModel;
use rotorfault::model::load::load_case;
use rotorfault::model::{LinearSupport, Model};

const RPM: f64 = std::f64::consts::PI / 30.0;

fn case_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_short.toml")
}

fn model(sets: &[&str]) -> Model {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Model::from_case(&load_case(&case_path(), &sets).unwrap()).unwrap()
}

/// Ocvirk's load capacity `W(ε) = (μΩRL³/4c²) ε √(16ε² + π²(1−ε²)) / (1−ε²)²`, inverted by
/// bisection (it increases monotonically from 0 to ∞ on [0, 1)).
fn ocvirk_eccentricity(w: f64, mu: f64, omega: f64, r: f64, l: f64, c: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let cap = |e: f64| {
        mu * omega * r * l.powi(3) / (4.0 * c * c)
            * e
            * (16.0 * e * e + pi * pi * (1.0 - e * e)).sqrt()
            / (1.0 - e * e).powi(2)
    };
    let (mut a, mut b) = (0.0, 1.0 - 1e-15);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if cap(m) < w {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Symmetric rotor: each bearing carries half the weight; its equilibrium ε and attitude angle
/// `φ = atan(π√(1−ε²)/(4ε))` follow the closed form over Sommerfeld numbers 0.26–7.8 (ε 0.67–0.08).
#[test]
fn equilibrium_eccentricity_follows_the_ocvirk_load_capacity() {
    let m = model(&[]);
    let weight: f64 = -m.gravity_force().iter().sum::<f64>();
    let w = 0.5 * weight;
    let case = load_case(&case_path(), &[]).unwrap();
    let BearingModel::Short(g) = case.bearing[0].model else {
        panic!("short bearing expected")
    };
    let (r, l, c, mu) = (0.5 * g.diameter, g.length, g.radial_clearance, g.viscosity);
    let mut worst_e = 0.0f64;
    let mut worst_phi = 0.0f64;
    for rpm in [1000.0, 3000.0, 6000.0, 12000.0, 30000.0] {
        let omega = rpm * RPM;
        let eq = m.equilibrium(omega).unwrap();
        let e0 = ocvirk_eccentricity(w, mu, omega, r, l, c);
        let phi0 = (std::f64::consts::PI * (1.0 - e0 * e0).sqrt() / (4.0 * e0))
            .atan()
            .to_degrees();
        let sommerfeld = mu * (rpm / 60.0) * l * 2.0 * r / w * (r / c).powi(2);
        for b in &eq.bearings {
            let e = b.eccentricity_ratio.unwrap();
            eprintln!(
                "measured: bearing_short {rpm} r/min S = {sommerfeld:.3}: ε {e:.6} (closed form {e0:.6}), φ {:.4}° ({phi0:.4}°), load {:.4} N ({w:.4} N)",
                b.attitude_deg, b.load_n
            );
            worst_e = worst_e.max((e - e0).abs());
            worst_phi = worst_phi.max((b.attitude_deg - phi0).abs());
            assert!((b.load_n - w).abs() < 1e-8 * w);
        }
    }
    eprintln!("measured: bearing_short worst: ε {worst_e:e}, attitude {worst_phi:e}°");
    // Measured 7.5e-12 in ε and 5.4e-10° (Newton to 1e-10 of the forces).
    assert!(worst_e < 2.5e-11, "ε off by {worst_e:e}");
    assert!(worst_phi < 2e-9, "attitude off by {worst_phi:e}°");
}

/// The linearised coefficients `equilibrium` reports are the derivatives of the film force at
/// the equilibrium (central differences, step 1e-5 c and 1e-5 Ωc).
#[test]
fn linearised_coefficients_are_derivatives_of_the_force() {
    let m = model(&[]);
    let case = load_case(&case_path(), &[]).unwrap();
    let BearingModel::Short(g) = case.bearing[0].model else {
        panic!("short bearing expected")
    };
    let c = g.radial_clearance;
    let mut worst = 0.0f64;
    for rpm in [2000.0, 6000.0, 15000.0] {
        let omega = rpm * RPM;
        let eq = m.equilibrium(omega).unwrap();
        let b = &eq.bearings[0];
        let r = [b.y, b.z];
        let k = &b.coefficients;
        let kk = [[k.kyy, k.kyz], [k.kzy, k.kzz]];
        let cc = [[k.cyy, k.cyz], [k.czy, k.czz]];
        let scale_k = kk.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        let scale_c = cc.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        for j in 0..2 {
            let (h, hv) = (1e-5 * c, 1e-5 * omega * c);
            let (mut rp, mut rm) = (r, r);
            rp[j] += h;
            rm[j] -= h;
            let mut vp = [0.0; 2];
            let mut vm = [0.0; 2];
            vp[j] = hv;
            vm[j] = -hv;
            let fdr = (
                short_force(&g, rp, [0.0; 2], omega).f,
                short_force(&g, rm, [0.0; 2], omega).f,
            );
            let fdv = (
                short_force(&g, r, vp, omega).f,
                short_force(&g, r, vm, omega).f,
            );
            for i in 0..2 {
                let kfd = -(fdr.0[i] - fdr.1[i]) / (2.0 * h);
                let cfd = -(fdv.0[i] - fdv.1[i]) / (2.0 * hv);
                worst = worst.max((kfd - kk[i][j]).abs() / scale_k);
                worst = worst.max((cfd - cc[i][j]).abs() / scale_c);
            }
        }
    }
    eprintln!("measured: bearing_short worst coefficient difference / largest: {worst:e}");
    // Measured 1.3e-9 of the largest coefficient (O(h²) truncation and round-off).
    assert!(worst < 4e-9, "worst {worst:e}");
}

/// A rigid rotor (shaft 1000x stiffer) on two short bearings: at the onset of instability the
/// linearised model's critical mode whirls at half the speed (the classical half-frequency
/// whirl; the ratio tends to 1/2 as ε → 0, Childs 1993 §3.6).
#[test]
fn whirl_frequency_ratio_at_onset_is_one_half() {
    // Light load (ε ≈ 0.015 at the threshold).
    let light = model(&[
        "material[0].E=2.07e14",
        "bearing[0].radial_clearance=2e-5",
        "bearing[1].radial_clearance=2e-5",
    ]);
    let t = stability_threshold(&light, 1000.0, 100000.0, LinearSupport::Contact)
        .unwrap()
        .expect("a threshold in range");
    let eq = light.equilibrium(t.speed_rpm * RPM).unwrap();
    let e = eq.bearings[0].eccentricity_ratio.unwrap();
    eprintln!(
        "measured: bearing_short threshold {:.1} r/min, ε {e:.4}, whirl ratio {:.6}",
        t.speed_rpm, t.whirl_ratio
    );
    // Measured 0.500065 at ε = 0.0146.
    assert!((t.whirl_ratio - 0.5).abs() < 3e-4, "{}", t.whirl_ratio);
    // Heavier load (ε ≈ 0.2 at its threshold, 10316 r/min): still about one half (measured 0.5117).
    let heavy = model(&["material[0].E=2.07e14"]);
    let t = stability_threshold(&heavy, 1000.0, 100000.0, LinearSupport::Contact)
        .unwrap()
        .expect("a threshold in range");
    eprintln!(
        "measured: bearing_short heavier: threshold {:.1} r/min, whirl ratio {:.6}",
        t.speed_rpm, t.whirl_ratio
    );
    assert!((t.whirl_ratio - 0.5).abs() < 0.035, "{}", t.whirl_ratio);
    // (Deviation 0.0117 from 1/2, the physical trend with ε, not an error: the band is 3x it.)
}

/// `rotorfault equilibrium CASE --speed RPM --json`: the fields of DESIGN.md.
#[test]
fn equilibrium_json_has_the_design_fields() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args([
            "equilibrium",
            case_path().to_str().unwrap(),
            "--speed",
            "6000",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["speed_rpm"], 6000.0);
    let b = v["bearings"].as_array().unwrap();
    assert_eq!(b.len(), 2);
    assert_eq!(b[0]["node"], 1);
    assert_eq!(b[1]["node"], 5);
    for x in b {
        let e = x["eccentricity_ratio"].as_f64().unwrap();
        assert!(e > 0.0 && e < 1.0);
        assert!(x["attitude_deg"].as_f64().unwrap() > 0.0);
        assert!(x["load_n"].as_f64().unwrap() > 0.0);
        for k in ["kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz"] {
            assert!(x["coefficients"][k].is_f64(), "{k}");
        }
    }
    assert_eq!(v["displacement"]["y"].as_array().unwrap().len(), 5);
    // At rest a short bearing carries nothing: refused as bad input.
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args(["equilibrium", case_path().to_str().unwrap(), "--speed", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Critical speeds on the soft, heavily damped film: each reported speed is a crossing of 1X
/// by a forward mode's damped frequency (checked on the full modal analysis, every complex
/// root listed), with its damping ratio, and every such crossing on a fine grid is reported.
/// The former count on the resonant modes alone (ξ < 0.5) reported 3374.7, 5391.6 and
/// 14628.2 r/min, the speeds where a forward mode's ξ fell through 0.5, with no mode on 1X.
#[test]
fn critical_speeds_on_the_film_are_forward_crossings_of_1x_not_damping_crossings() {
    use rotorfault::linear::{critical_speeds_detailed, modal, Whirl};
    let m = model(&[]);
    let (lo, hi) = (100.0, 20000.0);
    let crit = critical_speeds_detailed(&m, lo, hi, LinearSupport::Contact).unwrap();
    eprintln!("critical speeds (r/min, ξ): {crit:?}");
    assert!(!crit.is_empty());
    // The forward frequencies (rad/s) and damping ratios of every complex mode at `w`.
    let forward = |w: f64| -> Vec<(f64, f64)> {
        modal(&m, w, LinearSupport::Contact)
            .unwrap()
            .modes
            .iter()
            .filter(|md| md.whirl == Whirl::Forward)
            .map(|md| (md.eigenvalue.im, md.damping_ratio))
            .collect()
    };
    for &(n, xi) in &crit {
        let w = n * RPM;
        let (f, z) = forward(w)
            .into_iter()
            .min_by(|a, b| (a.0 - w).abs().total_cmp(&(b.0 - w).abs()))
            .unwrap();
        eprintln!(
            "measured: bearing_short   {n:.2} r/min: forward mode at {:.6} X, ξ {z:.4}",
            f / w
        );
        // Measured within 1e-9 relative of 1X (the crossing is refined to 1e-9).
        assert!(
            (f - w).abs() < 1e-7 * w,
            "{n} r/min: nearest forward mode {f} rad/s"
        );
        assert!((z - xi).abs() < 1e-6, "{xi} vs {z}");
    }
    // Completeness, counted the other way: on a geometric grid of 400 speeds, the number of
    // forward modes above 1X (every complex root; modes are born complex at Im λ ≈ 0, below
    // 1X) falls by one at each crossing; each fall must lie within a grid cell of a reported
    // critical speed.
    let n_grid = 400;
    let ratio = (hi / lo).powf(1.0 / n_grid as f64);
    let above = |w: f64| forward(w).iter().filter(|x| x.0 > w).count();
    let mut prev = (lo * RPM, above(lo * RPM));
    let mut found = 0;
    for i in 1..=n_grid {
        let w = lo * ratio.powi(i) * RPM;
        let n = above(w);
        if n < prev.1 {
            found += prev.1 - n;
            eprintln!(
                "  grid: {} forward mode(s) fall below 1X between {:.1} and {:.1} r/min",
                prev.1 - n,
                prev.0 / RPM,
                w / RPM
            );
            let hit = crit
                .iter()
                .filter(|c| c.0 * RPM >= prev.0 && c.0 * RPM <= w)
                .count();
            assert_eq!(
                hit,
                prev.1 - n,
                "between {} and {} r/min",
                prev.0 / RPM,
                w / RPM
            );
        }
        prev = (w, n);
    }
    eprintln!("grid crossings: {found}");
    assert_eq!(found, crit.len());
}
