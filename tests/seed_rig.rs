//! The reconstructed seed rig reproduces the seed's linear numbers.
mod common;

use common::*;
use rotorfault::linear::{critical_speeds, unbalance_response};
use rotorfault::model::{LinearSupport, Model, NodeDof};

#[test]
fn critical_speeds_are_1680_and_6450_within_one_percent() {
    let model = Model::from_case(&seed_case()).unwrap();
    let c = critical_speeds(&model, 500.0, 8000.0).unwrap();
    assert!(c.len() >= 2, "{c:?}");
    assert!((c[0] / 1680.0 - 1.0).abs() < 0.01, "{c:?}");
    assert!((c[1] / 6450.0 - 1.0).abs() < 0.01, "{c:?}");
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
        assert!(
            (top.speed_rpm / expect - 1.0).abs() < 0.02,
            "condition {cond}: peak at {}",
            top.speed_rpm
        );
        let af = top.amplification_factor.unwrap();
        // ξ = 0.04 gives AF ≈ 1/(2ξ) = 12.5.
        assert!(af > 8.0 && af < 16.0, "condition {cond}: AF {af}");
    }
}
