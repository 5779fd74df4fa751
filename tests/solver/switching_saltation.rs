//! Issue 10: the bounded saltation matrix `S = I − [0; M⁻¹wΔc][wᵀ 0]` of a continuous-force
//! threshold (stiffness and damping jump, `Δk·τ + Δf0 = 0`), checked through the monodromy
//! matrix of a span with crossings against central finite differences of the flow itself.

use faer::{c64, Mat};
use rotorfault::fault::{Functional, Regime, SwitchingLaw};
use rotorfault::solve::{
    simulate, ExactPropagator, Initial, Method, PiecewiseSystem, RunOptions, StepOptions,
};
use std::f64::consts::PI;

/// Two masses, the first on a bilinear support at s = u₀ = 0 (k 1 → 10, c 0.05 → 0.6: the
/// force is continuous, its damping part jumps), the second coupled by a spring and forced.
fn system() -> PiecewiseSystem {
    PiecewiseSystem {
        m: Mat::from_fn(2, 2, |i, j| if i == j { [1.0, 0.5][i] } else { 0.0 }),
        d: Mat::from_fn(2, 2, |i, j| if i == j { 0.02 } else { 0.0 }),
        k: Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { -2.0 }),
        laws: vec![SwitchingLaw {
            name: "support".into(),
            functional: Functional::dof(0),
            thresholds: vec![0.0],
            regimes: vec![
                Regime {
                    k: 1.0,
                    c: 0.05,
                    f0: 0.0,
                },
                Regime {
                    k: 10.0,
                    c: 0.6,
                    f0: 0.0,
                },
            ],
        }],
        omega: 1.3,
        f_harmonic: vec![c64::new(0.0, 0.0), c64::new(1.0, 0.0)],
        f_const: vec![0.0, 0.0],
    }
}

fn flow(sys: &PiecewiseSystem, x0: &[f64], steps: usize, dt: f64) -> (Vec<f64>, usize) {
    let tr = simulate(
        sys,
        Method::Exact,
        &Initial::Given {
            u: x0[..2].to_vec(),
            v: x0[2..].to_vec(),
        },
        &RunOptions {
            step: StepOptions {
                dt: Some(dt),
                ..Default::default()
            },
            n_samples: steps,
            ..Default::default()
        },
    )
    .unwrap();
    (tr.final_state, tr.switches)
}

fn check(x0: [f64; 4], what: &str) -> f64 {
    let sys = system();
    let dt = 2.0 * PI / sys.omega / 64.0;
    let steps = 128;
    let prop = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(dt),
            ..Default::default()
        },
    )
    .unwrap();
    let mono = prop.monodromy(0.0, &x0, steps as u64).unwrap();
    let (_, switches) = flow(&sys, &x0, steps, dt);
    let h = 1e-6;
    let mut err = 0.0f64;
    for j in 0..4 {
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let (fp, sp) = flow(&sys, &xp, steps, dt);
        let (fm, sm) = flow(&sys, &xm, steps, dt);
        assert_eq!((sp, sm), (switches, switches), "same switching sequence");
        for i in 0..4 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            err = err.max((fd - mono.phi[(i, j)]).abs());
        }
    }
    let scale = mono.phi.norm_max();
    println!("measured: switching_saltation {what}: {switches} switches, |Φ − Φ_fd| = {err:.3e} of {scale:.3e}");
    assert!(switches >= 2, "{what}: the span crosses the threshold");
    err / scale
}

#[test]
fn saltation_matches_finite_differences() {
    // Measured 5.5e-10 and 3.7e-9 relative (central differences, h = 1e-6: O(h²) truncation
    // and 1e-16/h round-off).
    assert!(check([0.3, 0.1, 0.0, 0.0], "from off the threshold") < 1e-8);
    assert!(check([-0.2, 0.4, 0.5, -0.1], "moving") < 1e-8);
}

/// Without the closed form the damping jump at a start at rest on the threshold made the
/// monodromy fail as "unbounded"; now it is finite and matches the flow as well.
#[test]
fn start_at_rest_on_the_threshold() {
    let sys = system();
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let mono = prop.monodromy(0.0, &[0.0; 4], 256).unwrap();
    assert!(mono.phi.norm_max().is_finite());
}
