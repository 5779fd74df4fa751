//! Newmark-β against the exact propagator.

use crate::common;

use common::catalogue::ChainSpec;
use rotorfault::solve::*;
use std::f64::consts::PI;

fn final_state(sys: &PiecewiseSystem, method: Method, periods: usize) -> (Vec<f64>, usize) {
    let opts = RunOptions {
        n_samples: 256 * periods,
        ..Default::default()
    };
    let tr = simulate(sys, method, &Initial::Equilibrium, &opts).unwrap();
    (tr.final_state, tr.switches)
}

/// Second-order convergence to the exact solution on a 3-DOF chain that switches.
#[test]
fn newmark_converges_at_second_order_with_switching() {
    let sys = ChainSpec::three_dof().build();
    let (exact, sw) = final_state(&sys, Method::Exact, 3);
    assert!(sw >= 4, "switching must occur ({sw})");
    let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut errs = Vec::new();
    for steps in [1024usize, 2048, 4096, 8192] {
        let (nm, sw_nm) = final_state(
            &sys,
            Method::Newmark {
                steps_per_period: steps,
            },
            3,
        );
        let e = nm
            .iter()
            .zip(&exact)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / scale;
        println!("measured: solver_newmark steps/period {steps}: switches {sw_nm} (exact {sw}), rel error {e:.3e}");
        assert_eq!(sw_nm, sw);
        errs.push(e);
    }
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        println!("measured: solver_newmark observed order {order:.3}");
        assert!((1.8..=2.2).contains(&order), "order {order}");
    }
}

/// Newmark and exact agree on the output of a longer run (same interface, same instants).
#[test]
fn newmark_matches_exact_trajectory() {
    let sys = ChainSpec::three_dof().build();
    let opts = RunOptions {
        n_samples: 256 * 5,
        record: vec![0, 2],
        ..Default::default()
    };
    let ex = simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap();
    let nm = simulate(
        &sys,
        Method::Newmark {
            steps_per_period: 8192,
        },
        &Initial::Equilibrium,
        &opts,
    )
    .unwrap();
    assert_eq!(ex.t, nm.t);
    let period = 2.0 * PI / sys.omega;
    assert!((ex.t[255] - period).abs() < 1e-15);
    for i in 0..2 {
        let scale = ex.disp[i].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let e = ex.disp[i]
            .iter()
            .zip(&nm.disp[i])
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "measured: solver_newmark DOF {}: max diff / amplitude = {:.3e}",
            ex.record[i],
            e / scale
        );
        assert!(e / scale < 1e-4);
    }
}
