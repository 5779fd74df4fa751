//! The certified reduction on the commands that run a `NonlinearSystem` or follow a branch:
//! a run-up (Ω(t), gyroscopic Ω(t)G projected, looseness laws as force elements) and a
//! continuation (one basis for the whole branch), each against the full model.
use crate::common;

use common::*;
use rotorfault::model::Model;
use rotorfault::runup::{run_runup_with, RunupResult, RunupSpec};
use rotorfault::solve::reduce::{ModelKind, ReduceChoice, ReduceOptions};
use rotorfault::solve::ImplicitOptions;
use std::process::Command;

fn opts(choice: ReduceChoice) -> ReduceOptions {
    ReduceOptions {
        choice,
        ..Default::default()
    }
}

/// The seed rig's run-up 1500 → 1900 r/min at 200 r/min/s, node 26, 16 samples per
/// revolution, rtol 1e-7 and the given atol.
fn seed_runup(atol: f64) -> RunupSpec {
    RunupSpec {
        from_rpm: 1500.0,
        to_rpm: 1900.0,
        rate_rpm_per_s: 200.0,
        node: 26,
        samples_per_rev: 16,
        implicit: ImplicitOptions {
            rtol: 1e-7,
            atol,
            h_max: None,
        },
        orders: vec![],
        profile_rpm: None,
        subharmonics: false,
    }
}

/// The largest 1X amplitude difference of `a` from `reference` over both directions and every
/// tracked revolution, relative to the reference's peak in y.
fn worst_deviation(a: &RunupResult, reference: &RunupResult) -> f64 {
    let top = reference
        .bode_y
        .amplitude
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let mut w = 0.0f64;
    for (ta, tf) in [
        (&a.bode_y, &reference.bode_y),
        (&a.bode_z, &reference.bode_z),
    ] {
        assert_eq!(ta.amplitude.len(), tf.amplitude.len());
        for (x, y) in ta.amplitude.iter().zip(&tf.amplitude) {
            w = w.max((x - y).abs() / top);
        }
    }
    w
}

/// A 2 s run-up of the seed rig through 1500–1900 r/min in the linear limit of the looseness
/// law (as in `runup_bode.rs`; with the loose pedestal the fast run-up's switching transient is
/// sensitive to any change, the full model's own tolerances included): the 1X Bode amplitudes
/// of the reduced and the full model agree within a small multiple of the certificate.
#[test]
fn reduced_runup_bode_matches_the_full_one() {
    let mut case = seed_case();
    let s = &mut case.pedestal[0].support;
    s.kb1 = Some(2e8);
    s.cb1 = Some(200.0);
    let model = Model::from_case(&case).unwrap();
    let spec = seed_runup(1e-11);
    let red = run_runup_with(&model, &spec, &opts(ReduceChoice::Auto), |_| {}).unwrap();
    let full = run_runup_with(&model, &spec, &opts(ReduceChoice::Off), |_| {}).unwrap();
    assert_eq!(red.model.kind, ModelKind::Reduced, "{:?}", red.model);
    assert_eq!(full.model.kind, ModelKind::Full);
    assert!(red.model.coordinates < model.ndof / 2, "{:?}", red.model);
    assert!(red.model.certifies.is_some());
    let eps = red.model.certified_error;
    assert!(eps > 0.0 && eps <= 1e-6, "{eps}");
    let worst = worst_deviation(&red, &full);
    eprintln!(
        "run-up reduced ({}) vs full: worst 1X deviation {worst:.2e} of the peak, certificate \
         {eps:.1e}; {} vs {} steps",
        red.model.describe(),
        red.stats.steps,
        full.stats.steps
    );
    // Measured (session 9, 2026-12-23; 29 coordinates, 1 interior mode + the damping and
    // residual blocks, rtol 1e-6): 3.42e-8 of the peak, certificate 4.9e-8 (0.7×; session 5
    // measured 1.8e-7 with the integrator of then). Bound: 3 × the certificate, the factor the
    // certificate test states (4.3× the measured error).
    assert!(worst < 3.0 * eps, "{worst:.2e} vs certificate {eps:.1e}");
}

/// The loose pedestal's run-up (λ = 4) through 1500–1900 r/min at 200 r/min/s, 16 samples per
/// revolution. The pedestal starts to switch at 1541 r/min; over the next 20 revolutions the 1X
/// amplitude is sensitive to any error (the full model moves by up to 70 % between atol 1e-9
/// and 1e-12), so both models run tightly (rtol 1e-7, atol 1e-11) and the reduced one is judged
/// against the full model's own integration error (atol 1e-11 against 1e-12).
///
/// The certificate's band must reach the laws' ringing frequency, not only the output's
/// Nyquist frequency (253 Hz here): each switch rings the pedestal on its base. Certified to
/// 253 Hz (29 coordinates, before session 11) the reduced curve left the full one by 0.50 of
/// the peak; to the ringing frequency (3.77 kHz, 37 coordinates) by 0.051, against the full
/// model's own 0.042 (2026-12-24).
#[test]
fn reduced_switching_runup_matches_the_full_one() {
    let model = Model::from_case(&seed_case()).unwrap();
    let red = run_runup_with(
        &model,
        &seed_runup(1e-11),
        &opts(ReduceChoice::Auto),
        |_| {},
    )
    .unwrap();
    let full =
        run_runup_with(&model, &seed_runup(1e-11), &opts(ReduceChoice::Off), |_| {}).unwrap();
    let finer =
        run_runup_with(&model, &seed_runup(1e-12), &opts(ReduceChoice::Off), |_| {}).unwrap();
    assert_eq!(red.model.kind, ModelKind::Reduced, "{:?}", red.model);
    assert!(
        red.stats.switches > 100,
        "the pedestal switches: {}",
        red.stats.switches
    );
    let certifies = red.model.certifies.clone().unwrap();
    let hz: f64 = certifies
        .split("up to ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no band in {certifies:?}"));
    assert!(
        hz > 2000.0,
        "the band reaches the pedestal's ringing: {certifies}"
    );
    let (e_red, e_full) = (worst_deviation(&red, &full), worst_deviation(&finer, &full));
    eprintln!(
        "switching run-up: reduced ({}, {certifies}) {e_red:.3e} of the peak from the full \
         model; the full model at atol 1e-12 {e_full:.3e}",
        red.model.describe()
    );
    assert!(e_full < 0.1, "the full model's own error: {e_full:.3e}");
    assert!(e_red <= 2.0 * e_full, "{e_red:.3e} vs {e_full:.3e}");
}

/// A rub's contact is open at the start, where the smooth elements' tangents are sampled; its
/// closed tangent is certified at 8 contact directions, and the band reaches the ringing of the
/// node on the contact, which grows as √k_c once the contact dominates. On
/// cases/jeffcott_rub_jump.toml's reversing rub (2000 → 8000 r/min at 200 r/min/s) with the
/// contact stiffened 1000× (8e8 N/m): ringing 4759 Hz against 1525 Hz at 8e7 (ratio 3.12, √10 =
/// 3.16), the band raised from 4321 to 4818 Hz, and the reduced run-up's 1X amplitude within
/// 2.2e-6 of the full model's peak (11 coordinates against 30; 2026-12-24).
#[test]
fn a_stiff_rub_contact_is_certified_closed_up_to_its_ringing() {
    let run = |k: &str, reduce: &str| {
        cli_json(&[
            "runup",
            "cases/jeffcott_rub_jump.toml",
            "--from",
            "2000",
            "--to",
            "8000",
            "--rate",
            "200",
            "--node",
            "3",
            "--set",
            &format!("fault[0].stiffness={k}"),
            "--reduce",
            reduce,
        ])
    };
    let number_after = |text: &str, key: &str| -> f64 {
        text.split(key)
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no {key:?} in {text:?}"))
    };
    let ringing = |v: &serde_json::Value| {
        let certifies = v["model"]["certifies"].as_str().unwrap().to_string();
        assert!(
            certifies.contains("closed contact at 8 tangent samples"),
            "{certifies}"
        );
        (
            number_after(&certifies, "ringing at "),
            number_after(&certifies, "up to "),
        )
    };
    let soft = run("8e7", "auto");
    let stiff = run("8e8", "auto");
    let full = run("8e8", "off");
    assert_eq!(stiff["model"]["kind"], "reduced", "{}", stiff["model"]);
    let ((f_soft, _), (f_stiff, band)) = (ringing(&soft), ringing(&stiff));
    let ratio = f_stiff / f_soft;
    assert!(
        (2.9..=10f64.sqrt()).contains(&ratio),
        "ringing {f_soft} → {f_stiff} Hz"
    );
    assert!(
        band >= f_stiff,
        "band {band} Hz below the ringing {f_stiff} Hz"
    );
    let amp = |v: &serde_json::Value| floats(&v["bode"]["amplitude_y"]);
    let (a, b) = (amp(&stiff), amp(&full));
    let peak = b.iter().copied().fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!("stiff rub: reduced {worst:.3e} of the full peak {peak:.3e} m");
    // Measured 2.2e-6; the bound is the integrator's own (rtol 1e-6) level.
    assert!(worst <= 2e-5 * peak, "{worst:.3e} of {peak:.3e}");
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rotorfault"))
}

fn branch(reduce: &str) -> serde_json::Value {
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml");
    let out = bin()
        .args([
            "continue",
            case,
            "--param",
            "pedestal[0].support.kb1=2e5:1.9e5",
            "--speed",
            "1680",
            "--json",
            "--reduce",
            reduce,
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The full model's branch over 2e5 → 1.9e5 N/m at 1680 r/min (`rotorfault continue
/// cases/ma2013.toml --param pedestal[0].support.kb1=2e5:1.9e5 --speed 1680 --json --reduce off`,
/// 41 points, about 66 s CPU; recorded 2026-12-15 at 500c2e7): Neimark–Sacker then cyclic fold,
/// stable then unstable, and the first point's amplitude at the journal. A recorded run of the
/// other method, so that CI does not spend a minute re-running it on every change;
/// `full_branch_is_the_recorded_one` re-runs it (`cargo test --release --test reduce --
/// --ignored`), and any change of the full model shows there and here alike.
const FULL_BIFURCATIONS: [(f64, &str); 2] = [
    (195969.91567613196, "neimark-sacker"),
    (195946.13694128388, "cyclic-fold"),
];
const FULL_STABLE: [bool; 2] = [true, false];
const FULL_AMPLITUDE0: f64 = 0.00010585341753963515;

fn bifurcations(b: &serde_json::Value) -> Vec<(f64, String)> {
    b["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| {
            (
                x["p"].as_f64().unwrap(),
                x["kind"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

fn stabilities(b: &serde_json::Value) -> Vec<bool> {
    b["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["stable"].as_bool().unwrap())
        .collect()
}

/// A branch against the full model's recorded one: the same bifurcations within `tol_p`
/// (relative), the same stability along it, the first amplitude within `tol_a` (relative).
fn assert_matches_full(b: &serde_json::Value, tol_p: f64, tol_a: f64) {
    let got = bifurcations(b);
    assert_eq!(got.len(), FULL_BIFURCATIONS.len(), "{got:?}");
    for ((p, kind), (pf, kf)) in got.iter().zip(FULL_BIFURCATIONS) {
        assert_eq!(kind, kf);
        assert!((p - pf).abs() <= tol_p * pf, "{kind}: {p} vs {pf}");
    }
    assert_eq!(stabilities(b), FULL_STABLE);
    let a0 = b["points"][0]["amplitude_y"].as_f64().unwrap();
    assert!(
        (a0 - FULL_AMPLITUDE0).abs() <= tol_a * FULL_AMPLITUDE0,
        "{a0} vs {FULL_AMPLITUDE0}"
    );
}

/// The README's continuation over the part of its range with both bifurcations: the reduced
/// branch has the bifurcations of the full one, at the same parameter values, and the same
/// stability along it. Measured: Neimark–Sacker 195970.37 (reduced, 20 coordinates, certificate
/// 8.1e-7) vs 195969.92 (full), cyclic fold 195946.59 vs 195946.14 (both 2.3e-6 relative);
/// first-point amplitude 7.9e-7 relative; about 3 s against 66 s CPU. Bounds 1e-5 and 3e-6.
#[test]
fn reduced_branch_matches_the_full_one() {
    let red = branch("auto");
    assert_eq!(red["model"]["kind"], "reduced", "{}", red["model"]);
    let eps = red["model"]["certified_error"].as_f64().unwrap();
    eprintln!(
        "measured: reduced {:?} (certificate {eps:.1e}), full {FULL_BIFURCATIONS:?}",
        bifurcations(&red)
    );
    assert_matches_full(&red, 1e-5, 3e-6);
}

/// The recorded full branch is what the full model gives now (to the bisection's 1e-3 N/m and
/// round-off). About a minute: run with `--ignored`.
#[test]
#[ignore = "about 66 s CPU: the full model's branch behind FULL_BIFURCATIONS"]
fn full_branch_is_the_recorded_one() {
    let full = branch("off");
    assert_eq!(full["model"]["kind"], "full");
    assert_matches_full(&full, 1e-8, 1e-9);
}
