//! The reconstructed seed rig reproduces the seed's linear numbers.
use crate::common;

use common::*;
use rotorfault::linear::{critical_speeds, modal, unbalance_response};
use rotorfault::model::case::{DampingSpec, RayleighSpec};
use rotorfault::model::{LinearSupport, Model, NodeDof};

/// The rig was calibrated (docs/seed-rig.md) to the seed's 1680 and 6450 r/min.
#[test]
fn critical_speeds_are_the_calibrated_1680_and_6450() {
    let model = Model::from_case(&seed_case()).unwrap();
    let c = critical_speeds(&model, 500.0, 8000.0).unwrap();
    assert!(c.len() >= 2, "{c:?}");
    let e = [c[0] / 1680.0 - 1.0, c[1] / 6450.0 - 1.0];
    eprintln!("measured: seed_rig critical speeds {c:?}: relative errors {e:?}");
    // Measured −5.0e-4 and −7.0e-4 (1679.2 and 6445.7 r/min with the Rayleigh damping;
    // 2026-12-15); 3x.
    assert!(e[0].abs() < 1.5e-3, "{c:?}");
    assert!(e[1].abs() < 2.1e-3, "{c:?}");
}

/// Pairs of bending frequencies (rad/s) of the undamped modes at rest, one per plane pair.
fn pair_frequencies(model: &Model) -> Vec<(f64, f64)> {
    let m = modal(model, 0.0, LinearSupport::Contact).unwrap();
    let mut out: Vec<(f64, f64)> = Vec::new();
    for md in &m.modes {
        let w = md.eigenvalue.norm();
        if out.last().is_none_or(|&(l, _)| (w - l).abs() > 1e-6 * w) {
            out.push((w, md.damping_ratio));
        }
    }
    out
}

/// The corrected seed Eq. 7, checked through the assembled model's damped eigenvalues (not
/// through its own formula): on a pinned–pinned shaft (the only stiffness is the shaft's, the
/// only mass the rotor's, so `C1 = αM + βK` is proportional damping) with ξ1 = ξ2 = 0.04 at
/// the first two natural frequencies, those modes have `ξ = −Re λ/|λ| = 0.04`, and the third
/// has the closed form of equal ratios `ξ3 = ξ (ω1ω2/ω3 + ω3)/(ω1 + ω2)`.
#[test]
fn assembled_modes_have_the_rayleigh_damping_ratio_of_eq7() {
    let mut case = pinned_beam(0.6, 0.01, 16, true, true);
    let w = pair_frequencies(&Model::from_case(&case).unwrap());
    let (w1, w2, w3) = (w[0].0, w[1].0, w[2].0);
    let rpm = 30.0 / std::f64::consts::PI;
    case.damping = Some(DampingSpec {
        rayleigh: Some(RayleighSpec {
            xi1: 0.04,
            xi2: 0.04,
            n1_rpm: Some(w1 * rpm),
            n2_rpm: Some(w2 * rpm),
        }),
        alpha: None,
        beta: None,
    });
    let damped = pair_frequencies(&Model::from_case(&case).unwrap());
    let xi3 = 0.04 * (w1 * w2 / w3 + w3) / (w1 + w2);
    let e = [damped[0].1 - 0.04, damped[1].1 - 0.04, damped[2].1 - xi3];
    eprintln!(
        "measured: seed_rig ξ of the first three pairs {:?} (ξ3 expected {xi3}); errors {e:?}",
        &damped[..3]
    );
    // The effect is not trivially met: ξ3 differs from 0.04 by ~30 %.
    assert!((xi3 - 0.04).abs() > 0.005, "{xi3}");
    // Measured 1.3e-13, 1.8e-12, 1.2e-11 (2026-12-15: round-off of the eigensolver and the
    // stiff 1e15 N/m end supports); 3x the largest.
    for x in e {
        assert!(x.abs() < 4e-11, "{e:?}");
    }
}

/// The seed rig's own damping ratios: the case asks for ξ = 0.04 at its two critical speeds;
/// the first two forward modes at those speeds carry that plus the little damping of the
/// bearings and the pedestal (seed Fig. 4: AF ≈ 1/(2ξ) = 12.5).
#[test]
fn seed_rig_modes_have_xi_near_0_04_at_the_critical_speeds() {
    let model = Model::from_case(&seed_case()).unwrap();
    for (k, n) in [(0usize, 1680.0), (1, 6450.0)] {
        let m = modal(
            &model,
            n * std::f64::consts::PI / 30.0,
            LinearSupport::Contact,
        )
        .unwrap();
        let fwd: Vec<_> = m
            .resonant()
            .filter(|md| md.whirl == rotorfault::linear::Whirl::Forward)
            .collect();
        let xi = fwd[k].damping_ratio;
        eprintln!("measured: seed_rig forward mode {k} at {n} r/min: ξ = {xi}");
        // Measured 0.04010 and 0.03974 (2026-12-15: ±2.6e-4 from the bearings, the pedestal
        // and the gyroscopic split of the pair); 3x. ξ = 0.039 or 0.041 in the case fails it.
        assert!((xi - 0.04).abs() < 8e-4, "ξ = {xi}");
    }
}

#[test]
fn node_numbering_matches_the_seed() {
    let case = seed_case();
    assert_eq!(case.n_nodes(), 26);
    assert!(case.disc.iter().any(|d| d.node == 19));
    assert!(case.bearing.iter().any(|b| b.node == 26 && b.to == "right"));
}

/// Seed Fig. 4: condition 1 (0°/0°) is dominated by the first resonance, condition 2 (0°/180°)
/// by the second.
#[test]
fn unbalance_response_peaks_follow_the_loading_condition() {
    let speeds: Vec<f64> = (1..=200).map(|i| 50.0 * i as f64).collect();
    for (cond, phase2, expect) in [(1, 0.0, 1680.0), (2, 180.0, 6450.0)] {
        let mut case = seed_case();
        case.unbalance[1].phase_deg = phase2;
        let model = Model::from_case(&case).unwrap();
        let dof = model.dof(19, NodeDof::Y);
        let r = unbalance_response(&model, &speeds, dof, LinearSupport::Contact, None).unwrap();
        let top = r
            .peaks
            .iter()
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .unwrap();
        eprintln!(
            "measured: seed_rig condition {cond}: peak at {} r/min, AF {:?}",
            top.speed_rpm, top.amplification_factor
        );
        // Measured 1683 and 6461 r/min against 1680 and 6450 (+0.18 %, +0.17 %; the 50 r/min
        // grid and the damped peak); 3x.
        assert!(
            (top.speed_rpm / expect - 1.0).abs() < 0.006,
            "condition {cond}: peak at {}",
            top.speed_rpm
        );
        let af = top.amplification_factor.unwrap();
        // ξ = 0.04 gives AF ≈ 1/(2ξ) = 12.5; measured 12.3 and 12.4 (−1.6 %, −0.8 %); 3x:
        // 12.5 ± 5 %, i.e. ξ within 0.038–0.042 (ξ = 0.05 gives AF 10).
        assert!((af / 12.5 - 1.0).abs() < 0.05, "condition {cond}: AF {af}");
    }
}
