//! The run-up peak rule and reversing speed profiles (issue 11): a linear passage through
//! resonance up and down against the closed form of the passage (Lewis 1932), and the seed
//! rig's loose-pedestal run-up, whose jags are flagged and whose one resonance stands.

use crate::common;
use common::cli_json as rotorfault;
use std::path::Path;

fn case(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(name)
        .display()
        .to_string()
}

/// Where the passage envelope of a mode peaks, in units of `1/√α` after the crossing:
/// `A(τ) = |∫_{−∞}^τ e^{−d(τ−σ)} e^{iσ²/2} dσ|`, `d = ζω_n/√α` (the first-order envelope of a
/// lightly damped mode forced at a phase `∫Ω dt` with Ω̇ = α; Lewis, *Trans. ASME* 54 (1932);
/// at d = 0 the Fresnel integral, peak at τ* = 2.157). Evaluated by the exact recursion of the
/// convolution with a trapezoid per step; a coast-down is its complex conjugate, so its peak
/// lies as far below the critical as the run-up's lies above.
fn envelope_peak(d: f64) -> f64 {
    let (h, s0, s1) = (1e-3, -80.0, 10.0);
    let n = ((s1 - s0) / h) as usize;
    let e = (-d * h).exp();
    let f = |s: f64| (0.5 * s * s).sin_cos();
    let (mut re, mut im) = (0.0, 0.0);
    let (mut best, mut at) = (0.0, 0.0);
    let mut fp = f(s0);
    for k in 1..=n {
        let s = s0 + k as f64 * h;
        let fk = f(s);
        re = re * e + 0.5 * h * (fp.1 * e + fk.1);
        im = im * e + 0.5 * h * (fp.0 * e + fk.0);
        fp = fk;
        let a = re.hypot(im);
        if s > -3.0 && a > best {
            (best, at) = (a, s);
        }
    }
    at
}

/// A linear Jeffcott FE rotor (isotropic bearings, ξ = 0.02) run up 2000 → 3400 r/min and
/// down again at 500 r/min/s, one reversing `--profile`. Each segment has one resonance; the
/// run-up's lies above the stationary critical and the coast-down's below it, each shifted
/// by the passage closed form `τ*(d)√α`.
/// Measured: stationary peak 2673.55 r/min (`unbalance`, ζ = 0.02013), closed-form shift
/// ±97.0 r/min (τ* = 1.404); run-up +96.8 (0.2 % off), coast-down −91.3 (5.9 %
/// off: the second-order terms, ∝ √(α)/ω_n = 0.026, and the Ω² growth of the unbalance
/// force, do not cancel between the directions). The passage beats after each peak
/// (0.91 and 0.82 sweep scales wide) are flagged as unreliable.
#[test]
fn a_reversing_run_peaks_above_the_critical_going_up_and_below_coming_down() {
    let lin = case("tests/cases/jeffcott_linear.toml");
    let prof = std::env::temp_dir().join(format!("rotorfault-rev-{}.csv", std::process::id()));
    std::fs::write(&prof, "t_s,rpm\n0,2000\n2.8,3400\n5.6,2000\n").unwrap();
    let r = rotorfault(&[
        "runup",
        &lin,
        "--profile",
        prof.to_str().unwrap(),
        "--node",
        "3",
    ]);
    let u = rotorfault(&[
        "unbalance",
        &lin,
        "--speeds",
        "2500:2900:0.5",
        "--node",
        "3",
    ]);
    let c = rotorfault(&["critical", &lin]);
    let nc = u["peaks"][0]["speed_rpm"].as_f64().unwrap();
    let zeta = c["damping_ratios"][0].as_f64().unwrap();
    let wn = c["critical_speeds_rpm"][0].as_f64().unwrap() * std::f64::consts::PI / 30.0;
    let alpha = 500.0 * std::f64::consts::PI / 30.0;
    let tau = envelope_peak(zeta * wn / alpha.sqrt());
    let shift = tau * alpha.sqrt() * 30.0 / std::f64::consts::PI;
    let seg = r["segments"].as_array().unwrap();
    assert_eq!(seg.len(), 2, "{}", r["segments"]);
    assert_eq!(seg[0]["direction"], "up");
    assert_eq!(seg[1]["direction"], "down");
    let peak = |g: &serde_json::Value| {
        let p = g["peaks"].as_array().unwrap();
        assert_eq!(p.len(), 1, "{}", g["peaks"]);
        assert!(!g["unreliable_peaks"].as_array().unwrap().is_empty());
        p[0]["speed_rpm"].as_f64().unwrap()
    };
    let (up, down) = (peak(&seg[0]), peak(&seg[1]));
    eprintln!(
        "stationary {nc:.2} r/min, ζ {zeta:.5}, closed-form shift ±{shift:.1} (τ* {tau:.3}); \
         run-up {up:.1} ({:+.1}), coast-down {down:.1} ({:+.1})",
        up - nc,
        down - nc
    );
    assert!(up > nc && down < nc);
    // Tolerances: about 3 × the measured 0.2 % and 5.9 %.
    assert!(
        ((up - nc) / shift - 1.0).abs() < 0.01,
        "{up} vs {nc} + {shift}"
    );
    assert!(
        ((nc - down) / shift - 1.0).abs() < 0.18,
        "{down} vs {nc} − {shift}"
    );
    // The top-level peaks are the segments' in time order (the existing fields).
    assert_eq!(r["peaks"].as_array().unwrap().len(), 2);
}

/// The closed form itself: at d = 0 the Fresnel peak τ* = 1.2172·√π = 2.1575 (the maximum of
/// the Cornu-spiral distance), and damping moves it towards the crossing.
#[test]
fn the_passage_envelope_peaks_where_the_fresnel_integral_does() {
    let t0 = envelope_peak(0.0);
    // Measured 2.156 (grid 1e-3, the integral started at −80: its tail ∝ 1/80).
    assert!((t0 - 2.1575).abs() < 5e-3, "{t0}");
    assert!(envelope_peak(0.5) < envelope_peak(0.2) && envelope_peak(0.2) < t0);
}

/// The seed rig's loose-pedestal run-up 1000 → 2500 r/min at 100 r/min/s: the 1X curve is
/// smooth to about 1580 r/min, jagged through 1600–1800 where the pedestal switches. One
/// resonance stands (session 6: 1654.8 r/min, AF 15.56, band 30 revolutions, 3.4 sweep
/// scales, phase lag 43°, 77 % synchronous); the maxima at 1768 and 1793 r/min (former "AF"
/// 174, 518) are flagged, each with its reason and no AF.
#[test]
fn the_loose_pedestal_runup_has_one_reliable_peak() {
    let r = rotorfault(&[
        "runup",
        &case("cases/ma2013.toml"),
        "--from",
        "1000",
        "--to",
        "2500",
        "--rate",
        "100",
    ]);
    let p = r["peaks"].as_array().unwrap();
    assert_eq!(p.len(), 1, "{}", r["peaks"]);
    let s = p[0]["speed_rpm"].as_f64().unwrap();
    let af = p[0]["af"].as_f64().unwrap();
    eprintln!("measured: loose seed rig run-up peak {s:.2} r/min, AF {af:.3}");
    // No closed form for the switching rig, and the stretch the peak stands in is aperiodic:
    // its value moves with any change of the integration. Measured 2026-12-24 (session 11) at
    // rtol 1e-6, 5e-7, 2e-7, with steps quantised to 2^(l/4): full model 1658.03, 1657.12,
    // 1654.97 r/min, AF 14.70, 15.74, 15.73; reduced (`auto`, 37 coordinates) 1658.73,
    // 1658.16, 1657.69, AF 14.58, 15.38, 14.80. With 2^(l/8): full 1654.76, 1654.87, 1654.81,
    // AF 15.53, 15.70, 15.63; reduced 1657.83, 1658.10, 1657.20, AF 16.65, 14.69, 16.40
    // (session 10's full model at 1e-6: 1656.58, 15.99). The bounds hold that spread (1654.8-
    // 1658.7 r/min, AF 14.6-16.7) with a margin; what they check is one reliable resonance
    // near the critical speed with an AF of about 15.
    assert!(
        (s - 1656.8).abs() < 3.5 && (af - 15.6).abs() < 1.6,
        "{}",
        p[0]
    );
    let bad = r["unreliable_peaks"].as_array().unwrap();
    for want in [1768.0, 1793.0] {
        let q = bad
            .iter()
            .find(|q| (q["speed_rpm"].as_f64().unwrap() - want).abs() < 5.0)
            .unwrap_or_else(|| panic!("no flagged maximum near {want}: {}", r["unreliable_peaks"]));
        assert!(q["af"].is_null() && q["reason"].is_string(), "{q}");
    }
    let sync = r["bode"]["sync_fraction"].as_array().unwrap();
    assert_eq!(sync.len(), r["bode"]["speed_rpm"].as_array().unwrap().len());
}
