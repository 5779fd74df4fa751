//! Exact propagator against independent references.

use crate::common;

use common::catalogue::{oscillator, rk4_reference, ChainSpec};
use faer::{c64, Mat};
use rotorfault::fault::Regime;
use rotorfault::solve::*;
use std::f64::consts::PI;

fn reg(k: f64, c: f64, f0: f64) -> Regime {
    Regime { k, c, f0 }
}

fn states(prop: &ExactPropagator, x0: &[f64], n_samples: usize) -> (Vec<Vec<f64>>, usize) {
    let mut st = prop.stepper(0.0, x0).unwrap();
    let mut out = Vec::new();
    let mut x = vec![0.0; x0.len()];
    while out.len() < n_samples {
        if let StepEvent::Sample { .. } = st.step().unwrap() {
            st.state(&mut x);
            out.push(x.clone());
        }
    }
    (out, st.switches())
}

fn max_rel(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let scale = b
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1e-300);
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The exact propagator and the RK4 oracle (200 substeps per output step) from `x0` over
/// `revs` forcing periods at `spr` samples each: the largest relative difference and both
/// switch counts.
fn exact_vs_rk4(sys: &PiecewiseSystem, x0: &[f64], spr: usize, revs: usize) -> (f64, usize, usize) {
    let dt = 2.0 * PI / sys.omega / spr as f64;
    let opts = StepOptions {
        dt: Some(dt),
        ..Default::default()
    };
    let prop = ExactPropagator::new(sys, &opts).unwrap();
    let (ex, sw) = states(&prop, x0, spr * revs);
    let (rk, sw_rk) = rk4_reference(sys, x0, 0.0, dt, 200, spr * revs);
    (max_rel(&ex, &rk), sw, sw_rk)
}

/// Bilinear spring with switching damping, harmonic force: exact vs fine RK4 with events.
#[test]
fn single_dof_bilinear_matches_rk4() {
    let sys = oscillator(
        1.0,
        vec![0.0],
        vec![reg(4.0e4, 8.0, 0.0), reg(1.0e4, 2.0, 0.0)],
        90.0,
        30.0,
        -2.0,
    );
    let (err, sw, sw_rk) = exact_vs_rk4(&sys, &[1e-3, 0.0], 64, 20);
    println!("measured: solver_exact switches exact {sw}, rk4 {sw_rk}, max rel diff {err:.3e}");
    assert_eq!(sw, sw_rk);
    assert!(sw > 20, "the test must switch ({sw})");
    // Measured 1.6e-10 (2026-12-15); 3x.
    assert!(err < 5e-10, "exact vs RK4: {err:.3e}");
}

/// A gap law with offsets: soft in `−δ ≤ u < δ`, stiff on both sides, the restoring force
/// continuous (`f0 = ±(k_soft − k_stiff)·δ`), and a constant load that puts the mean off
/// centre, so that the sign of every offset and the regime picked at each threshold matter.
/// Against the RK4 oracle, which evaluates the law's force from its definition.
#[test]
fn gap_law_with_offsets_matches_rk4() {
    let (delta, soft, stiff) = (5e-4, 1.0e3, 4.0e4);
    let f0 = (soft - stiff) * delta;
    let sys = oscillator(
        1.0,
        vec![-delta, delta],
        vec![
            reg(stiff, 40.0, -f0),
            reg(soft, 8.0, 0.0),
            reg(stiff, 40.0, f0),
        ],
        60.0,
        25.0,
        3.0,
    );
    let (err, sw, sw_rk) = exact_vs_rk4(&sys, &[2e-4, 0.0], 64, 20);
    println!(
        "measured: solver_exact gap law: switches exact {sw}, rk4 {sw_rk}, max rel diff {err:.3e}"
    );
    assert_eq!(sw, sw_rk);
    assert!(sw > 40, "the test must cross both thresholds often ({sw})");
    // Measured 1.7e-10 (2026-12-15; the oracle itself moves by 2.7e-9 from 200 to 800
    // substeps, round-off of its 2.6e5 steps); 3x.
    assert!(err < 5e-10, "exact vs RK4: {err:.3e}");
}

/// All regimes identical: the steady state is the frequency-domain solution.
#[test]
fn no_switching_equals_frequency_domain() {
    let mut spec = ChainSpec::three_dof();
    spec.regimes = vec![reg(5e3, 3.0, 0.0), reg(5e3, 3.0, 0.0)];
    spec.thresholds = vec![0.0];
    let sys = spec.build();
    let n = sys.n();
    // The law's (identical) regime added by hand from its definition, not by the library's
    // regime assembly: `k w wᵀ`, `c w wᵀ` with `w = e_switch_dof`.
    let (mut d, mut k, f) = (sys.d.clone(), sys.k.clone(), sys.f_const.clone());
    d[(spec.switch_dof, spec.switch_dof)] += 3.0;
    k[(spec.switch_dof, spec.switch_dof)] += 5e3;
    // Frequency domain, independently: dense complex solve via faer.
    let om = sys.omega;
    let z = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(k[(i, j)] - om * om * sys.m[(i, j)], om * d[(i, j)])
    });
    let rhs = Mat::<c64>::from_fn(n, 1, |i, _| sys.f_harmonic[i]);
    use faer::linalg::solvers::Solve;
    let uh = z.partial_piv_lu().solve(&rhs);
    let us = k
        .partial_piv_lu()
        .solve(Mat::<f64>::from_fn(n, 1, |i, _| f[i]));
    let period = 2.0 * PI / om;
    // Slowest decay rate ≈ α/2 = 1/s: 45 s leaves e^{-45} of the transient.
    let periods = (45.0 / period).ceil() as usize;
    let opts = RunOptions {
        n_samples: 256,
        discard_samples: 256 * periods,
        record: (0..n).collect(),
        ..Default::default()
    };
    let tr = simulate(&sys, Method::Exact, &Initial::Zero, &opts).unwrap();
    let mut err = 0.0f64;
    let mut scale = 0.0f64;
    for (kk, &t) in tr.t.iter().enumerate() {
        let rot = c64::new((om * t).cos(), (om * t).sin());
        for i in 0..n {
            let u_ref = us[(i, 0)] + (uh[(i, 0)] * rot).re;
            let v_ref = (c64::new(0.0, om) * uh[(i, 0)] * rot).re;
            err = err.max((tr.disp[i][kk] - u_ref).abs() / uh[(i, 0)].norm().max(us[(i, 0)].abs()));
            err = err.max((tr.vel[i][kk] - v_ref).abs() / (om * uh[(i, 0)].norm()));
            scale = scale.max(u_ref.abs());
        }
    }
    println!("measured: solver_exact max relative deviation from the frequency-domain solution: {err:.3e}");
    // Measured 7.1e-16 (2026-12-15); 4x (round-off).
    assert!(err < 3e-15, "{err:.3e}");
}

/// Output at common instants is independent of the output step.
#[test]
fn output_step_independence() {
    let sys = ChainSpec::three_dof().build();
    let period = 2.0 * PI / sys.omega;
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let mut results = Vec::new();
    for m in [256usize, 100, 37] {
        let prop = ExactPropagator::new(
            &sys,
            &StepOptions {
                dt: Some(period / m as f64),
                ..Default::default()
            },
        )
        .unwrap();
        let mut st = prop.stepper(0.0, &x0).unwrap();
        let mut at_periods = Vec::new();
        let mut x = vec![0.0; 6];
        while at_periods.len() < 30 {
            if let StepEvent::Sample { k, .. } = st.step().unwrap() {
                if k % m as u64 == 0 {
                    st.state(&mut x);
                    at_periods.push(x.clone());
                }
            }
        }
        println!("dt = T/{m}: {} switches", st.switches());
        assert!(st.switches() > 30);
        results.push(at_periods);
    }
    for r in &results[1..] {
        let e = max_rel(r, &results[0]);
        println!("measured: solver_exact max rel diff vs T/256: {e:.3e}");
        // Measured 2.0e-13 and 2.3e-13 (2026-12-15); 3x.
        assert!(e < 7e-13, "{e:.3e}");
    }
}

/// A short excursion across the threshold, shorter than the output step: both crossings seen.
#[test]
fn grazing_double_crossing_within_one_step() {
    // Soft linear oscillator below τ, stiff contact above; τ a little below the free peak.
    let sys = oscillator(
        1.0,
        vec![1.0e-3],
        vec![
            reg(1.0e4, 4.0, 0.0),
            reg(1.0e6, 40.0, -1.0e6 * 1.0e-3 + 1.0e4 * 1e-3),
        ],
        60.0,
        (1.0e4 - 3600.0) * 1.05e-3,
        0.0,
    );
    // Continuous force at τ: regime 1 force k1 s + f0 with f0 chosen so k1 τ + f0 = k0 τ.
    let period = 2.0 * PI / sys.omega;
    let coarse = period / 4.0;
    let prop = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(coarse),
            ..Default::default()
        },
    )
    .unwrap();
    // Start on the free (linear) steady state, so that the motion grazes τ at once.
    let a = 1.05e-3;
    let x0 = [a, 0.0];
    let mut st = prop.stepper(0.0, &x0).unwrap();
    let mut in_step = 0;
    let mut pairs_in_one_step = 0;
    let mut samples = Vec::new();
    let mut x = vec![0.0; 2];
    while samples.len() < 4 * 40 {
        match st.step().unwrap() {
            StepEvent::Switch { .. } => in_step += 1,
            StepEvent::Sample { .. } => {
                if in_step >= 2 {
                    pairs_in_one_step += 1;
                }
                in_step = 0;
                st.state(&mut x);
                samples.push(x.clone());
            }
        }
    }
    let (rk, sw_rk) = rk4_reference(&sys, &x0, 0.0, coarse, 4000, 4 * 40);
    let err = max_rel(&samples, &rk);
    println!(
        "measured: solver_exact switches exact {}, rk4 {sw_rk}, output steps holding both crossings {pairs_in_one_step}, \
         max rel diff {err:.3e}",
        st.switches()
    );
    assert!(
        pairs_in_one_step >= 10,
        "the test must produce grazing pairs inside a step"
    );
    assert_eq!(st.switches(), sw_rk);
    // Measured 2.2e-8 (2026-12-15); 3x.
    assert!(err < 7e-8, "{err:.3e}");
}

/// Energy balance over one period of the steady periodic response: input work equals the
/// dissipated energy (spring forces are continuous, so they do no net work on a closed orbit).
#[test]
fn energy_balance_over_a_steady_period() {
    let sys = ChainSpec::three_dof().build();
    let n = sys.n();
    let period = 2.0 * PI / sys.omega;
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    // Converge onto the periodic orbit: transient, then Newton shooting with the monodromy.
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let mut st = prop.stepper(0.0, &x0).unwrap();
    while st.sample_index() < 256 * 60 {
        st.step().unwrap();
    }
    let mut x = vec![0.0; 2 * n];
    st.state(&mut x);
    let t_start = st.time();
    for _ in 0..6 {
        let mono = prop.monodromy(t_start, &x, 256).unwrap();
        let r: Vec<f64> = (0..2 * n).map(|i| mono.final_state[i] - x[i]).collect();
        let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
            mono.phi[(i, j)] - f64::from(u8::from(i == j))
        });
        use faer::linalg::solvers::Solve;
        let dx = a
            .full_piv_lu()
            .solve(Mat::<f64>::from_fn(2 * n, 1, |i, _| r[i]));
        for i in 0..2 * n {
            x[i] -= dx[(i, 0)];
        }
    }
    let mono = prop.monodromy(t_start, &x, 256).unwrap();
    let gap = (0..2 * n)
        .map(|i| (mono.final_state[i] - x[i]).abs())
        .fold(0.0, f64::max);
    println!(
        "measured: solver_exact periodic orbit: closure {gap:.3e}, {} switches",
        mono.switches
    );
    // Measured 2.6e-14 (2026-12-15); 3x.
    assert!(gap < 8e-14, "{gap:.3e}");
    assert!(mono.switches >= 2);
    // One period, finely sampled; integrate the powers with the end-corrected trapezoid rule
    // (Hermite, O(h⁴)) on each smooth piece between events.
    let fine = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(period / 2048.0),
            ..Default::default()
        },
    )
    .unwrap();
    let mut st = fine.stepper(t_start, &x).unwrap();
    let combos = sys.regime_combinations();
    let mats: Vec<_> = combos.iter().map(|r| sys.regime_matrices(r)).collect();
    let minv = {
        use faer::linalg::solvers::DenseSolveCore;
        sys.m.partial_piv_lu().inverse()
    };
    // Power in and dissipated, and their time derivatives, at state x in regime r.
    let powers = |r: usize, t: f64, x: &[f64]| -> (f64, f64, f64, f64) {
        let (d, k, f) = &mats[r];
        let (u, v) = x.split_at(n);
        let om = sys.omega;
        let (sn, cs) = (om * t).sin_cos();
        let load: Vec<f64> = (0..n)
            .map(|i| f[i] + sys.f_harmonic[i].re * cs - sys.f_harmonic[i].im * sn)
            .collect();
        let dload: Vec<f64> = (0..n)
            .map(|i| -om * (sys.f_harmonic[i].re * sn + sys.f_harmonic[i].im * cs))
            .collect();
        let g: Vec<f64> = (0..n)
            .map(|i| {
                load[i]
                    - (0..n)
                        .map(|j| k[(i, j)] * u[j] + d[(i, j)] * v[j])
                        .sum::<f64>()
            })
            .collect();
        let acc: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| minv[(i, j)] * g[j]).sum())
            .collect();
        let pin: f64 = (0..n).map(|i| load[i] * v[i]).sum();
        let dpin: f64 = (0..n).map(|i| dload[i] * v[i] + load[i] * acc[i]).sum();
        let mut pd = 0.0;
        let mut dpd = 0.0;
        for i in 0..n {
            for j in 0..n {
                pd += v[i] * d[(i, j)] * v[j];
                dpd += acc[i] * d[(i, j)] * v[j] + v[i] * d[(i, j)] * acc[j];
            }
        }
        (pin, dpin, pd, dpd)
    };
    let index = |r: &[usize]| combos.iter().position(|c| c == r).unwrap();
    let (mut w_in, mut w_d) = (0.0, 0.0);
    let mut t_prev = t_start;
    let mut x_prev = x.clone();
    let mut xx = vec![0.0; 2 * n];
    while st.sample_index() < 2048 {
        let r = index(st.regime());
        st.step().unwrap();
        st.state(&mut xx);
        let t = st.time();
        let h = t - t_prev;
        let a = powers(r, t_prev, &x_prev);
        let b = powers(r, t, &xx);
        w_in += 0.5 * h * (a.0 + b.0) + h * h / 12.0 * (a.1 - b.1);
        w_d += 0.5 * h * (a.2 + b.2) + h * h / 12.0 * (a.3 - b.3);
        t_prev = t;
        x_prev.copy_from_slice(&xx);
    }
    let rel = (w_in - w_d).abs() / w_d.abs();
    println!("measured: solver_exact input work {w_in:.12e} J, dissipated {w_d:.12e} J, relative gap {rel:.3e}");
    // Measured 1.8e-11 (2026-12-15); 3x.
    assert!(rel < 6e-11, "{rel:.3e}");
}

/// A regime with zero stiffness (free DOF): runs without NaN and matches RK4.
#[test]
fn free_dof_regime_runs_and_matches_rk4() {
    // Chain with kb1 = 0 in the "bolts" regime (the switching DOF is held by its neighbours).
    let mut spec = ChainSpec::three_dof();
    spec.regimes = vec![reg(8e4, 20.0, 0.0), reg(0.0, 1.0, 0.0)];
    let sys = spec.build();
    let period = 2.0 * PI / sys.omega;
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let dt = period / 32.0;
    let prop = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(dt),
            ..Default::default()
        },
    )
    .unwrap();
    let (ex, sw) = states(&prop, &x0, 32 * 10);
    let (rk, sw_rk) = rk4_reference(&sys, &x0, 0.0, dt, 400, 32 * 10);
    let err = max_rel(&ex, &rk);
    println!("measured: solver_exact chain kb1 = 0: switches {sw}/{sw_rk}, max rel diff {err:.3e}");
    assert!(ex.iter().flatten().all(|v| v.is_finite()));
    assert_eq!(sw, sw_rk);
    // Measured 2.4e-10 (2026-12-15); 3x.
    assert!(err < 8e-10, "{err:.3e}");

    // A truly free single mass above the threshold (k = 0, c > 0) under gravity: a singular
    // K_r, linear drift inside that regime; the mass falls back onto the stiff base.
    let sys = oscillator(
        1.0,
        vec![0.0],
        vec![reg(1.0e5, 30.0, 0.0), reg(0.0, 0.5, 0.0)],
        50.0,
        3.0e3,
        -9.81,
    );
    let dt = 2.0 * PI / 50.0 / 64.0;
    let prop = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(dt),
            ..Default::default()
        },
    )
    .unwrap();
    let x0 = [-9.81e-5, 0.0];
    let (ex, sw) = states(&prop, &x0, 64 * 10);
    let (rk, sw_rk) = rk4_reference(&sys, &x0, 0.0, dt, 400, 64 * 10);
    let err = max_rel(&ex, &rk);
    println!("measured: solver_exact free mass: switches {sw}/{sw_rk}, max rel diff {err:.3e}");
    assert!(ex.iter().flatten().all(|v| v.is_finite()));
    assert!(sw >= 2);
    assert_eq!(sw, sw_rk);
    // Measured 1.7e-11 (2026-12-15); 3x.
    assert!(err < 5e-11, "{err:.3e}");
}

/// A free mass with neither stiffness nor damping is a defective (Jordan) regime: a clear
/// error, not a NaN.
#[test]
fn undamped_free_regime_is_reported() {
    let sys = oscillator(
        1.0,
        vec![0.0],
        vec![reg(1.0e5, 30.0, 0.0), reg(0.0, 0.0, 0.0)],
        50.0,
        3.0e3,
        -9.81,
    );
    let err = ExactPropagator::new(&sys, &StepOptions::default()).unwrap_err();
    println!("{err}");
    assert!(matches!(err, rotorfault::Error::Numerical(_)));
    assert!(err.to_string().contains("Newmark"));
}

/// Fields on both sides pushing onto the threshold (attracting sliding surface) of a one-DOF
/// relay (force −10 N below, +10 N above, no load): the motion reaches the threshold and slides on
/// it for good, held exactly. Until session 7 a one-DOF system could not slide (nothing is left
/// to move once it is held) and this was reported as an error; the sliding base now carries a
/// ghost DOF there, so the run goes on.
#[test]
fn sliding_is_integrated_not_looped() {
    let sys = oscillator(
        1.0,
        vec![0.0],
        vec![reg(0.0, 50.0, -10.0), reg(0.0, 50.0, 10.0)],
        50.0,
        0.0,
        0.0,
    );
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let mut st = prop.stepper(0.0, &[1e-3, 0.0]).unwrap();
    for _ in 0..100_000 {
        st.step().unwrap();
    }
    println!(
        "switches {}, slid {} of {} s",
        st.switches(),
        st.sliding_time(),
        st.time()
    );
    assert!(st.is_sliding());
    assert_eq!(st.dof(0), (0.0, 0.0));
    // Measured: 7976 switches, slid 44.677 of 45.173 s (the impacts accumulate in 0.5 s).
    assert!(st.sliding_time() > 0.95 * st.time());
}

/// Static equilibrium picks the regime consistent with its own solution (pressed onto the base).
#[test]
fn equilibrium_is_pressed_onto_the_base() {
    let sys = ChainSpec::three_dof().build();
    let (u, r) = static_equilibrium(&sys).unwrap();
    assert_eq!(r, vec![0]);
    assert!(u[2] < 0.0);
    let (_, k, f) = sys.regime_matrices(&r);
    for i in 0..3 {
        let ku: f64 = (0..3).map(|j| k[(i, j)] * u[j]).sum();
        assert!((ku - f[i]).abs() < 1e-12 * f[i].abs().max(1.0));
    }
}
