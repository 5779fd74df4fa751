//! Tangent dynamics: Lyapunov exponent and monodromy matrix.

use crate::common;

use common::catalogue::ChainSpec;
use faer::Mat;
use rotorfault::fault::Regime;
use rotorfault::solve::*;
use std::f64::consts::PI;

fn linear_chain() -> PiecewiseSystem {
    let mut spec = ChainSpec::three_dof();
    let r = Regime {
        k: 5e3,
        c: 3.0,
        f0: 0.0,
    };
    spec.regimes = vec![r, r];
    spec.build()
}

/// The raw first-order form (independent of the solver's scaled modal coordinates).
fn state_matrix(sys: &PiecewiseSystem) -> Mat<f64> {
    let (d, k, _) = sys.regime_matrices(&[0]);
    rotorfault::linalg::state_matrix(&sys.m, &d, &k).unwrap()
}

/// Independent matrix exponential: scaling and squaring with a 30-term Taylor series.
fn expm(a: &Mat<f64>) -> Mat<f64> {
    let nrm = a.norm_max() * a.nrows() as f64;
    let s = (nrm.log2().ceil() as i32 + 1).max(0);
    let b = a * faer::Scale(0.5f64.powi(s));
    let n = a.nrows();
    let mut term = Mat::<f64>::identity(n, n);
    let mut sum = Mat::<f64>::identity(n, n);
    for k in 1..30 {
        term = &term * &b * faer::Scale(1.0 / k as f64);
        sum += &term;
    }
    for _ in 0..s {
        sum = &sum * &sum;
    }
    sum
}

#[test]
fn lyapunov_of_linear_system_is_largest_real_part() {
    let sys = linear_chain();
    let a = state_matrix(&sys);
    let max_re = a
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let ly = prop
        .lyapunov(
            0.0,
            &[0.0; 6],
            &LyapunovOptions {
                renormalise_every: 256,
                discard_intervals: 200,
                intervals: 4000,
            },
        )
        .unwrap();
    let rel = (ly.per_s - max_re).abs() / max_re.abs();
    println!(
        "measured: solver_tangent Lyapunov {:.6} 1/s ({:.6} per period), max Re λ {max_re:.6}, rel {rel:.2e}",
        ly.per_s, ly.per_period
    );
    // Measured 1.6e-3 (2026-12-15); 3x.
    assert!(rel < 5e-3, "{rel:e}");
    let period = 2.0 * PI / sys.omega;
    assert!((ly.per_period - ly.per_s * period).abs() < 1e-12);
}

#[test]
fn monodromy_of_linear_system_is_matrix_exponential() {
    let sys = linear_chain();
    let period = 2.0 * PI / sys.omega;
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let x0 = [1e-3, 0.0, -2e-3, 0.1, 0.0, 0.0];
    let mono = prop.monodromy(0.0, &x0, 512).unwrap();
    let a = state_matrix(&sys);
    let reference = expm(&(&a * faer::Scale(2.0 * period)));
    let diff = (&mono.phi - &reference).norm_max() / reference.norm_max();
    println!("measured: solver_tangent monodromy vs expm over 2 periods: {diff:.3e}");
    // (Both regimes are identical here: switches may occur but change nothing.)
    // Measured 7.1e-12 (session 8, 2026-12-15; 4.7e-11 when first set); 3x.
    assert!(diff < 2.2e-11, "{diff:e}");
}

/// With switching, the monodromy (propagators and saltation matrices) equals central finite
/// differences of the end state.
#[test]
fn monodromy_with_switching_matches_finite_differences() {
    let sys = ChainSpec::three_dof().build();
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    // Start from a point on the running motion.
    let mut st = prop.stepper(0.0, &x0).unwrap();
    while st.sample_index() < 256 * 3 {
        st.step().unwrap();
    }
    let mut x = vec![0.0; 6];
    st.state(&mut x);
    let t0 = st.time();
    let mono = prop.monodromy(t0, &x, 256).unwrap();
    assert!(mono.switches >= 2);
    let scales = [1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1];
    let mut worst = 0.0f64;
    for j in 0..6 {
        let eps = 1e-6 * scales[j];
        let mut xp = x.clone();
        let mut xm = x.clone();
        xp[j] += eps;
        xm[j] -= eps;
        let fp = prop.monodromy(t0, &xp, 256).unwrap().final_state;
        let fm = prop.monodromy(t0, &xm, 256).unwrap().final_state;
        for i in 0..6 {
            let fd = (fp[i] - fm[i]) / (2.0 * eps);
            let col_scale = (0..6).map(|r| mono.phi[(r, j)].abs()).fold(0.0, f64::max);
            worst = worst.max((fd - mono.phi[(i, j)]).abs() / col_scale);
        }
    }
    println!("measured: solver_tangent monodromy vs central differences: {worst:.3e}");
    // Measured 9.7e-8 (the O(ε²) truncation and round-off of the differences; session 8,
    // 2026-12-15; 7e-8 when first set): 2.2x.
    assert!(worst < 2.1e-7, "{worst:e}");
}

#[test]
fn one_pass_lyapunov_equals_a_separate_run_over_the_same_segment() {
    // The switching chain: the trajectory must be untouched by the carried perturbation, and
    // the exponent equal to a separate estimate started where the one-pass one started.
    let sys = ChainSpec::three_dof().build();
    let spr = 128;
    let step = StepOptions {
        dt: Some(2.0 * PI / sys.omega / spr as f64),
        ..Default::default()
    };
    let prop = ExactPropagator::new(&sys, &step).unwrap();
    let opts = RunOptions {
        t0: 0.0,
        step: step.clone(),
        n_samples: 300 * spr,
        discard_samples: 100 * spr,
        record: vec![0, 2],
    };
    let lopts = LyapunovOptions {
        renormalise_every: spr,
        discard_intervals: 20,
        intervals: 200,
    };
    let initial = Initial::Zero;
    let plain = simulate_exact(&prop, &sys, &initial, &opts).unwrap();
    let (tr, one) = simulate_exact_with_lyapunov(&prop, &sys, &initial, &opts, &lopts).unwrap();
    assert!(
        tr.switches > 1000,
        "the chain must switch ({} switches)",
        tr.switches
    );
    assert_eq!(tr.disp, plain.disp);
    assert_eq!(tr.vel, plain.vel);
    // The perturbation was carried over the last 220 revolutions: start a separate estimate at
    // the state 400 − 220 = 180 revolutions in.
    let head = RunOptions {
        n_samples: 1,
        discard_samples: 180 * spr - 1,
        ..opts.clone()
    };
    let start = simulate_exact(&prop, &sys, &initial, &head).unwrap();
    let separate = prop
        .lyapunov(start.final_time, &start.final_state, &lopts)
        .unwrap();
    assert_eq!(one.history.len(), 200);
    let rel = (one.per_s - separate.per_s).abs() / separate.per_s.abs();
    assert!(
        rel < 1e-6,
        "one pass {} vs separate {} 1/s",
        one.per_s,
        separate.per_s
    );
}
