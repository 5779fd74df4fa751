//! The exact propagator's strides over an unrecorded transient
//! (`StepOptions::transient_stride`, `ExactStepper::coarse_until`): the same motion as single
//! output steps, up to round-off, on switching and sliding runs.
use crate::common;

use common::*;
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::solve::{
    simulate, ExactPropagator, Initial, Method, RunOptions, StepEvent, StepOptions, Trajectory,
};

fn run(model: &Model, rpm: f64, stride: u32, transient: usize, revs: usize) -> Trajectory {
    let omega = rpm * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let record = vec![model.dof(26, NodeDof::Y), model.pedestals[0].dof];
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 256.0),
            transient_stride: stride,
            ..Default::default()
        },
        n_samples: 256 * revs,
        discard_samples: 256 * transient,
        record,
        ..Default::default()
    };
    simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap()
}

/// Largest difference between two runs' recorded displacements, relative to the largest one.
fn max_rel(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.t, b.t, "the recorded instants must be the same");
    let mut out: f64 = 0.0;
    for (x, y) in a.disp.iter().zip(&b.disp) {
        let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d = x
            .iter()
            .zip(y)
            .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
        out = out.max(d / size);
    }
    out
}

/// The seed rig at λ = 4, 1680 r/min (P1, 8 switches per revolution, switches inside almost
/// every stride): strides of 8 and 64 output steps over a 100-revolution transient give the
/// switch count of single steps and the same recorded motion to round-off.
#[test]
fn strides_over_the_seed_rigs_transient_give_the_motion_of_single_steps() {
    let model = Model::from_case(&seed_case()).unwrap();
    let one = run(&model, 1680.0, 1, 100, 10);
    assert!(
        one.switches > 700,
        "the case must switch ({})",
        one.switches
    );
    for stride in [8, 64] {
        let tr = run(&model, 1680.0, stride, 100, 10);
        let rel = max_rel(&one, &tr);
        eprintln!(
            "measured: transient_stride {stride}: {} switches (single steps {}), recorded motion \
             differs by {rel:e} of its size",
            tr.switches, one.switches
        );
        assert_eq!(tr.switches, one.switches, "stride {stride}");
        assert_eq!(
            tr.switches_recorded, one.switches_recorded,
            "stride {stride}"
        );
        // Measured 7.0e-13 (stride 8) and 1.2e-12 (64), 2026-12-23: round-off of a P1 motion.
        assert!(rel < 1e-10, "stride {stride}: {rel:e}");
        assert_eq!(tr.final_time, one.final_time);
    }
}

/// The two-loose-pedestal rotor slides on its thresholds for much of its transient: strides
/// enter and leave the sliding motions like single steps.
#[test]
fn strides_over_a_sliding_transient_give_the_motion_of_single_steps() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cases/jeffcott_two_loose.toml"
    );
    let model = Model::from_case(&load_case(path.as_ref(), &[]).unwrap()).unwrap();
    let omega = 2800.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let runs: Vec<Trajectory> = [1, 8]
        .iter()
        .map(|&stride| {
            let opts = RunOptions {
                step: StepOptions {
                    dt: Some(period / 256.0),
                    transient_stride: stride,
                    ..Default::default()
                },
                n_samples: 256 * 5,
                discard_samples: 256 * 60,
                record: vec![model.pedestals[0].dof, model.pedestals[1].dof],
                ..Default::default()
            };
            simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap()
        })
        .collect();
    let rel = max_rel(&runs[0], &runs[1]);
    eprintln!(
        "measured: sliding transient, stride 8: {} switches, {:.4} s slid (single steps {}, \
         {:.4} s); recorded motion differs by {rel:e} of its size",
        runs[1].switches, runs[1].sliding_s, runs[0].switches, runs[0].sliding_s
    );
    assert!(runs[0].sliding_s > 0.0, "the transient must slide");
    // Measured 5.4e-9 (2026-12-23); the sliding exits amplify round-off more than free flight.
    assert!(rel < 5e-8, "{rel:e}");
    assert!((runs[1].sliding_s - runs[0].sliding_s).abs() < 1e-6 * runs[0].sliding_s);
}

/// A stepper told to stride stops at the sample it was given, then steps one output step at a
/// time; a stride that is not a power of two from 1 to 64 is refused.
#[test]
fn a_stride_ends_at_the_sample_given_and_bad_strides_are_refused() {
    let model = Model::from_case(&seed_case()).unwrap();
    let omega = 3000.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let step = |stride| StepOptions {
        transient_stride: stride,
        ..Default::default()
    };
    for bad in [0, 3, 128] {
        let err = ExactPropagator::new(&sys, &step(bad))
            .unwrap_err()
            .to_string();
        assert!(err.contains("transient stride"), "{bad}: {err}");
    }
    let prop = ExactPropagator::new(&sys, &step(8)).unwrap();
    let x0 = rotorfault::solve::initial_state(&sys, &Initial::Equilibrium).unwrap();
    let mut st = prop.stepper(0.0, &x0).unwrap();
    st.coarse_until(100);
    let mut ks = Vec::new();
    while ks.len() < 16 {
        if let StepEvent::Sample { k, .. } = st.step().unwrap() {
            ks.push(k);
        }
    }
    // 3000 r/min does not switch: strides of 8 to 96, then single steps from 96 to 100 and on.
    let want: Vec<u64> = (1..=12).map(|i| 8 * i).chain(97..=100).collect();
    assert_eq!(ks, want);
}
