//! The solvers on the full FE seed rig: linear limit, Newmark convergence, step independence.
use crate::common;

use common::*;
use rotorfault::linear::response_at;
use rotorfault::model::{LinearSupport, Model, NodeDof};
use rotorfault::solve::{simulate, Initial, Method, RunOptions, StepOptions};

fn seed_with(sets: &[(&str, f64)]) -> Model {
    let mut case = seed_case();
    for (k, v) in sets {
        let s = &mut case.pedestal[0].support;
        match *k {
            "kb1" => s.kb1 = Some(*v),
            "cb1" => s.cb1 = Some(*v),
            _ => unreachable!(),
        }
    }
    Model::from_case(&case).unwrap()
}

/// With k_b1 = k_b and c_b1 = c_b the looseness law is linear: the steady state must be the
/// linear unbalance response (plus the static sag under gravity).
#[test]
fn no_switching_steady_state_equals_linear_unbalance_response() {
    let model = seed_with(&[("kb1", 2e8), ("cb1", 200.0)]);
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let node = model.dof(26, NodeDof::Y);
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 64.0),
            ..Default::default()
        },
        n_samples: 64,
        discard_samples: 64 * 400,
        record: vec![node],
        ..Default::default()
    };
    let tr = simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap();
    let u = response_at(&model, omega, LinearSupport::Contact).unwrap()[node];
    // Static sag, independently of the trajectory and of the solver's equilibrium: the
    // linear model's `K u_s = f_gravity` with the pedestal on its contact stiffness.
    let (_, k_lin) = model.linear_matrices(omega, LinearSupport::Contact);
    let g = model.gravity_force();
    let n = g.len();
    use faer::linalg::solvers::Solve;
    let sag = k_lin
        .partial_piv_lu()
        .solve(faer::Mat::<f64>::from_fn(n, 1, |i, _| g[i]))[(node, 0)];
    assert!(sag < 0.0, "gravity must pull the journal down ({sag:e})");
    let mut err: f64 = 0.0;
    for (k, &t) in tr.t.iter().enumerate() {
        let lin = sag + (u * faer::c64::new((omega * t).cos(), (omega * t).sin())).re;
        err = err.max((tr.disp[0][k] - lin).abs());
    }
    eprintln!(
        "measured: solver_seed_rig linear limit: max deviation {:e} relative (sag {sag:e} m, amplitude {:e} m)",
        err / u.norm(),
        u.norm()
    );
    // Measured 7.3e-12 (2026-12-15); 3x.
    assert!(
        err < 2.2e-11 * u.norm(),
        "max deviation {err:e} vs amplitude {:e}",
        u.norm()
    );
}

/// Newmark converges at second order to the exact propagator on a P1 looseness case of the
/// seed rig (λ = 4, 1680 r/min), with switching.
#[test]
fn newmark_converges_to_exact_at_second_order_on_the_seed_rig() {
    let model = seed_with(&[]);
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let revs = 6;
    let node = model.pedestals[0].dof;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 32.0),
            ..Default::default()
        },
        n_samples: 32 * revs,
        record: vec![node],
        ..Default::default()
    };
    let exact = simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap();
    assert!(
        exact.switches >= 4,
        "the window must contain switches ({})",
        exact.switches
    );
    let scale = exact.disp[0].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let errs: Vec<f64> = [2048, 4096, 8192]
        .iter()
        .map(|&spp| {
            let nm = simulate(
                &sys,
                Method::Newmark {
                    steps_per_period: spp,
                },
                &Initial::Equilibrium,
                &opts,
            )
            .unwrap();
            nm.disp[0]
                .iter()
                .zip(&exact.disp[0])
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
                / scale
        })
        .collect();
    let o1 = (errs[0] / errs[1]).log2();
    eprintln!(
        "measured: solver_seed_rig newmark vs exact on the seed rig: errors {errs:?}, switches {}",
        exact.switches
    );
    let o2 = (errs[1] / errs[2]).log2();
    // Measured 6.03e-4 at 8192 steps per revolution (orders 1.92, 1.98; 2026-12-15).
    assert!(errs[2] < 1e-3, "{errs:?}");
    assert!(
        o1 > 1.7 && o2 > 1.7,
        "orders {o1}, {o2} from errors {errs:?}"
    );
}

/// The exact propagator's samples do not depend on its output step.
#[test]
fn exact_result_independent_of_output_step_on_the_seed_rig() {
    let model = seed_with(&[]);
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let node = model.pedestals[0].dof;
    let run = |spr: usize| {
        let opts = RunOptions {
            step: StepOptions {
                dt: Some(period / spr as f64),
                ..Default::default()
            },
            n_samples: spr * 20,
            record: vec![node],
            ..Default::default()
        };
        let tr = simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap();
        (0..20)
            .map(|r| tr.disp[0][(r + 1) * spr - 1])
            .collect::<Vec<f64>>()
    };
    let (a, b) = (run(256), run(37));
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    eprintln!("measured: solver_seed_rig seed rig, T/256 vs T/37: max rel diff {worst:e}");
    // Measured 1.7e-11 (2026-12-15); 3x.
    assert!(worst < 5e-11, "{worst:e}");
}
