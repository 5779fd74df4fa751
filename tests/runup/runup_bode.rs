//! A slow run-up of the seed rig (linear limit of the looseness law): the 1X Bode curve from
//! order tracking equals the steady-state `unbalance` response at every tracked speed.
use crate::common;

use common::*;
use rotorfault::linear::response_at;
use rotorfault::model::{LinearSupport, Model, NodeDof};
use rotorfault::runup::{run_runup, RunupSpec};
use rotorfault::solve::speed::RPM;
use rotorfault::solve::ImplicitOptions;

#[test]
fn slow_runup_bode_equals_the_unbalance_response() {
    let mut case = seed_case();
    let s = &mut case.pedestal[0].support;
    s.kb1 = Some(2e8);
    s.cb1 = Some(200.0);
    let model = Model::from_case(&case).unwrap();
    let node = 19;
    let spec = RunupSpec {
        from_rpm: 1500.0,
        to_rpm: 1900.0,
        rate_rpm_per_s: 5.0,
        node,
        samples_per_rev: 16,
        implicit: ImplicitOptions {
            rtol: 1e-5,
            atol: 1e-9,
            h_max: None,
        },
        orders: vec![],
        profile_rpm: None,
        subharmonics: false,
    };
    let r = run_runup(&model, &spec, |_| {}).unwrap();
    let (dy, dz) = (model.dof(node, NodeDof::Y), model.dof(node, NodeDof::Z));
    let mut worst: f64 = 0.0;
    let mut worst_phase: f64 = 0.0;
    let skip = 20; // the start transient of the first revolutions
    for k in skip..r.bode_y.speed_rpm.len() {
        let n = r.bode_y.speed_rpm[k];
        let u = response_at(&model, n * RPM, LinearSupport::Contact).unwrap();
        for (tr, d) in [(&r.bode_y, dy), (&r.bode_z, dz)] {
            worst = worst.max((tr.amplitude[k] / u[d].norm() - 1.0).abs());
            let dp = (tr.phase_deg[k] - u[d].arg().to_degrees() + 540.0).rem_euclid(360.0) - 180.0;
            worst_phase = worst_phase.max(dp.abs());
        }
    }
    eprintln!(
        "slow run-up vs unbalance: worst amplitude deviation {:.3} %, phase {:.3} deg over {} revs, peaks {:?}",
        100.0 * worst,
        worst_phase,
        r.bode_y.speed_rpm.len(),
        r.peaks
    );
    // Measured 0.725 % (phase 0.60°) at 5 r/min/s; 3.4 % at 25 r/min/s (the lag of the
    // transient, ∝ rate). The issue asks for 1 %.
    assert!(worst < 0.01, "{worst}");
    assert_eq!(r.peaks.len(), 1, "{:?}", r.peaks);
}
