//! The implicit integrator's tangent (the discrete variational equation of its Radau step and
//! the saltation map at located switches): against central differences of the integrator's own
//! map across switches, and the Lyapunov exponent of a linear system against its eigenvalues.
use crate::common;

use common::catalogue::ChainSpec;
use rotorfault::fault::Regime;
use rotorfault::solve::implicit::{simulate_implicit_with_lyapunov, ImplicitStepper};
use rotorfault::solve::*;
use std::f64::consts::PI;

/// Loose tolerance with the step pinned to `h_max`: the map is a fixed-step Radau map with
/// event location, so its central differences are not polluted by step-size changes.
fn pinned(period: f64, steps: f64) -> ImplicitOptions {
    ImplicitOptions {
        rtol: 0.5,
        atol: 1.0,
        h_max: Some(period / steps),
    }
}

/// State after 3 periods from rest (on the running, switching motion).
fn start_point(ns: &NonlinearSystem, io: &ImplicitOptions, step: &StepOptions) -> Vec<f64> {
    let n = ns.n();
    let mut st = ImplicitStepper::new(ns, io, step, 0.0, &vec![0.0; 2 * n]).unwrap();
    while st.sample_index() < 3 * 128 {
        st.step().unwrap();
    }
    let mut x = vec![0.0; 2 * n];
    st.state(&mut x);
    x
}

/// `(end state, tangent at the end, switches)` of a run of `samples` output steps from `(t0, x)`.
fn carry(
    ns: &NonlinearSystem,
    io: &ImplicitOptions,
    step: &StepOptions,
    t0: f64,
    x: &[f64],
    y: Option<&[f64]>,
    samples: u64,
) -> (Vec<f64>, Vec<f64>, usize) {
    let n = ns.n();
    let mut st = ImplicitStepper::new(ns, io, step, t0, x).unwrap();
    if let Some(y) = y {
        st.set_tangent(y);
    }
    let mut switches = 0;
    while st.sample_index() < samples {
        if let StepEvent::Switch { .. } = st.step().unwrap() {
            switches += 1;
        }
    }
    let mut xe = vec![0.0; 2 * n];
    st.state(&mut xe);
    let mut ye = vec![0.0; 2 * n];
    if y.is_some() {
        assert!(st.tangent_at_output(&mut ye), "{:?}", st.tangent_lost());
    }
    (xe, ye, switches)
}

/// Worst column error of the carried tangent against central differences of the end state.
/// Steps of `T/steps`, differences of `eps_rel` of the state scales.
fn tangent_vs_differences(sys: &PiecewiseSystem, steps: f64, eps_rel: f64) -> (f64, usize) {
    let ns = NonlinearSystem::from_piecewise(sys);
    let period = 2.0 * PI / sys.omega;
    let step = StepOptions {
        dt: Some(period / 128.0),
        ..Default::default()
    };
    let io = pinned(period, steps);
    let x = start_point(&ns, &io, &step);
    let t0 = 3.0 * period;
    let samples = 2 * 128;
    let scales = [1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1];
    let mut worst = 0.0f64;
    let mut sw = 0;
    for j in 0..6 {
        let mut e = vec![0.0; 6];
        e[j] = 1.0;
        let (_, y, s) = carry(&ns, &io, &step, t0, &x, Some(&e), samples);
        sw = s;
        let eps = eps_rel * scales[j];
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[j] += eps;
        xm[j] -= eps;
        let (fp, _, sp) = carry(&ns, &io, &step, t0, &xp, None, samples);
        let (fm, _, sm) = carry(&ns, &io, &step, t0, &xm, None, samples);
        assert_eq!((sp, sm), (s, s), "same switches");
        let col = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..6 {
            let fd = (fp[i] - fm[i]) / (2.0 * eps);
            worst = worst.max((fd - y[i]).abs() / col);
        }
    }
    (worst, sw)
}

/// Without switching law the tangent is the derivative of the integrator's (linear) map: the
/// differences (ε = 1e-4 of the state scales, no truncation error on a linear map) agree to
/// round-off.
#[test]
fn tangent_is_the_derivative_of_the_step_map() {
    let mut sys = ChainSpec::three_dof().build();
    sys.laws.clear();
    let (worst, _) = tangent_vs_differences(&sys, 256.0, 1e-4);
    println!("measured: implicit_tangent no law: tangent vs central differences {worst:.3e}");
    // Measured 7.9e-10 (session 8, 2026-12-15; 6.0e-10 when set); at ε = 1e-6, 4.3e-8 and at 1e-8, 6.7e-6: round-off ∝ 1/ε.
    assert!(worst < 2e-9, "{worst:e}");
}

/// Across located switches the carried tangent uses the field of the equations at the switch
/// (`F⁻`, `F⁺`), the integrator's map the derivative of its interpolant there: the two differ
/// by the dense output's error, which falls quickly with the step. Both steps and every kind of
/// crossing: identical regimes (no field jump), continuous force with a damping jump (the
/// closed-form saltation), and a force jump (`Δf/ġ`).
fn check_switching(sys: &PiecewiseSystem, what: &str, bounds: [f64; 2]) {
    let mut errs = [0.0; 2];
    for (e, steps) in errs.iter_mut().zip([64.0, 256.0]) {
        let (worst, sw) = tangent_vs_differences(sys, steps, 1e-5);
        println!(
            "measured: implicit_tangent {what}, h = T/{steps}: tangent vs central differences {worst:.3e} over {sw} crossings"
        );
        assert!(sw >= 2, "{sw} crossings");
        *e = worst;
    }
    // Measured (session 9, 2026-12-23, as in session 8), T/64 and T/256: identical regimes
    // 6.43e-6, 9.58e-8; continuous force 8.89e-6, 3.11e-8; force jump 3.83e-6, 3.97e-8. The
    // bounds passed in are about 3x these.
    assert!(
        errs[0] < bounds[0] && errs[1] < bounds[1],
        "{what}: {errs:?}"
    );
    assert!(
        errs[1] < errs[0] / 8.0,
        "{what}: the mismatch falls with the step: {errs:?}"
    );
}

#[test]
fn tangent_matches_differences_across_identical_regimes() {
    let mut spec = ChainSpec::three_dof();
    spec.regimes[1] = spec.regimes[0];
    check_switching(&spec.build(), "identical regimes", [2e-5, 3e-7]);
}

/// The chain's contact spring: continuous force at the threshold (`f0 = 0` on both sides, the
/// damping jumps 20 → 2 N·s/m).
#[test]
fn tangent_matches_differences_across_continuous_force_switches() {
    check_switching(
        &ChainSpec::three_dof().build(),
        "continuous force",
        [2.7e-5, 1e-7],
    );
}

/// The same chain with a force jump of 2 N at the threshold: the general saltation `Δf/ġ`.
#[test]
fn tangent_matches_differences_across_force_jumps() {
    let mut spec = ChainSpec::three_dof();
    spec.regimes[1].f0 = 2.0;
    check_switching(&spec.build(), "force jump", [1.2e-5, 1.2e-7]);
}

/// A linear system (both regimes of the chain identical): the Lyapunov exponent of the
/// implicit run equals the largest real part of the eigenvalues.
#[test]
fn implicit_lyapunov_of_linear_system_is_largest_real_part() {
    let mut spec = ChainSpec::three_dof();
    let r = Regime {
        k: 5e3,
        c: 3.0,
        f0: 0.0,
    };
    spec.regimes = vec![r, r];
    let sys = spec.build();
    let (d, k, _) = sys.regime_matrices(&[0]);
    let a = rotorfault::linalg::state_matrix(&sys.m, &d, &k).unwrap();
    let max_re = a
        .eigenvalues()
        .unwrap()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let ns = NonlinearSystem::from_piecewise(&sys);
    let spr = 64;
    let period = 2.0 * PI / sys.omega;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / spr as f64),
            ..Default::default()
        },
        n_samples: 4200 * spr,
        record: vec![0],
        ..Default::default()
    };
    let lopts = LyapunovOptions {
        renormalise_every: spr,
        discard_intervals: 200,
        intervals: 4000,
    };
    let io = ImplicitOptions {
        rtol: 1e-8,
        atol: 1e-12,
        h_max: None,
    };
    let (_, _, ly) =
        simulate_implicit_with_lyapunov(&ns, &io, &[0.0; 6], &opts, &lopts, sys.omega).unwrap();
    let rel = (ly.per_s - max_re).abs() / max_re.abs();
    println!(
        "measured: implicit_tangent implicit Lyapunov {:.6} 1/s ({:.6} per period), max Re λ {max_re:.6}, rel {rel:.2e}",
        ly.per_s, ly.per_period
    );
    // Measured 1.59e-3 (2026-12-15; the exact propagator's estimate over the same 4000
    // periods: 1.6e-3, the finite-time error of the complex pair's oscillating norm); 3x.
    assert!(rel < 5e-3, "{rel:e}");
    assert!((ly.per_period - ly.per_s * period).abs() < 1e-12);
}
