//! Issue 10: the tangent dynamics (monodromy, Lyapunov exponent) through Filippov sliding in the
//! exact propagator, against a closed form, central differences of the propagator's own flow
//! map, and an independent two-trajectory (Benettin) estimate.
//!
//! DOF 0 (m = 1) has a stop at s = u₀ = 1: below k₁ = 1, c₁ = 0.1 (force 1 on the threshold),
//! above k₂ = 100, c₂ (force 100). DOF 1 (m = 1, k = 4, c = 0.1) is coupled to DOF 0 by a spring
//! k_c (k_c = 0: uncoupled). While DOF 0 is held, the motion is the constrained system's: DOF 1
//! alone, with the spring to the held DOF 0.

use faer::{c64, Mat};
use rotorfault::fault::{Functional, Regime, SwitchingLaw};
use rotorfault::solve::{ExactPropagator, LyapunovOptions, PiecewiseSystem, StepOptions};

fn system(p0: f64, a: f64, omega: f64, kc: f64) -> PiecewiseSystem {
    system_c2(p0, a, omega, kc, 4.0)
}

fn system_c2(p0: f64, a: f64, omega: f64, kc: f64, c2: f64) -> PiecewiseSystem {
    let k = [[kc, -kc], [-kc, 4.0 + kc]];
    PiecewiseSystem {
        m: Mat::identity(2, 2),
        d: Mat::from_fn(2, 2, |i, j| if i == 1 && j == 1 { 0.1 } else { 0.0 }),
        k: Mat::from_fn(2, 2, |i, j| k[i][j]),
        laws: vec![SwitchingLaw {
            name: "stop".into(),
            functional: Functional::dof(0),
            thresholds: vec![1.0],
            regimes: vec![
                Regime {
                    k: 1.0,
                    c: 0.1,
                    f0: 0.0,
                },
                Regime {
                    k: 100.0,
                    c: c2,
                    f0: 0.0,
                },
            ],
        }],
        omega,
        f_harmonic: vec![c64::new(a, 0.0), c64::new(0.0, 0.0)],
        f_const: vec![p0, 0.0],
    }
}

fn prop(sys: &PiecewiseSystem, dt: f64) -> ExactPropagator {
    ExactPropagator::new(
        sys,
        &StepOptions {
            dt: Some(dt),
            ..Default::default()
        },
    )
    .unwrap()
}

/// The propagator's own flow map: the state after `steps` output steps from `x0`, and the time
/// slid on the way.
fn flow(p: &ExactPropagator, x0: &[f64], steps: u64) -> (Vec<f64>, f64) {
    let mut st = p.stepper(0.0, x0).unwrap();
    while st.sample_index() < steps {
        st.step().unwrap();
    }
    let mut x = vec![0.0; x0.len()];
    st.state(&mut x);
    (x, st.sliding_time())
}

/// `e^{A t}` of `ü + c u̇ + k u = 0` in closed form (underdamped).
fn oscillator_flow(k: f64, c: f64, t: f64) -> [[f64; 2]; 2] {
    let s = c / 2.0;
    let wd = (k - s * s).sqrt();
    let (sn, cs) = (wd * t).sin_cos();
    let e = (-s * t).exp();
    [
        [e * (cs + s / wd * sn), e * sn / wd],
        [-e * k / wd * sn, e * (cs - s / wd * sn)],
    ]
}

/// Uncoupled: pressed onto the stop from rest (P(0) = 30), DOF 0 sticks until
/// t* = arccos(−9/20) and then leaves; over 4 s the monodromy matrix is the closed form
/// `diag(0, e^{A₁ T})` in the (DOF 0, DOF 1) blocks: the entry projection removes δu₀ and δv₀,
/// the sliding motion carries DOF 1's perturbation by its own flow, the exit adds none to DOF 0
/// (identity saltation), and DOF 0's zero perturbation stays zero after it.
#[test]
fn monodromy_through_sticking_and_release_is_the_closed_form() {
    let sys = system(10.0, 20.0, 1.0, 0.0);
    let p = prop(&sys, 0.01);
    let x0 = [1.0, 0.2, 0.0, 0.3];
    let m = p.monodromy(0.0, &x0, 400).unwrap();
    let (_, slid) = flow(&p, &x0, 400);
    let t_star = (-9.0f64 / 20.0).acos();
    assert!((slid - t_star).abs() < 1e-10, "slid {slid}, t* {t_star}");
    let t = p.dt() * 400.0;
    let f = oscillator_flow(4.0, 0.1, t);
    let mut want = [[0.0; 4]; 4];
    for (i, fi) in f.iter().enumerate() {
        for (j, fij) in fi.iter().enumerate() {
            want[1 + 2 * i][1 + 2 * j] = *fij;
        }
    }
    let mut err = 0.0f64;
    for (i, wi) in want.iter().enumerate() {
        for (j, wij) in wi.iter().enumerate() {
            err = err.max((m.phi[(i, j)] - wij).abs());
        }
    }
    println!("switches {}, |Φ − closed form|max = {err:.3e}", m.switches);
    assert!(m.switches >= 1, "it leaves sliding (it starts in it)");
    // Measured 9.6e-16 (2026-12-23; 1.1e-15 when set): round-off of entries of size ≤ 1; 3x.
    assert!(err < 3e-15);
}

/// Held for good (a constant load inside the jump interval (1, 100)): the exponent is that of
/// the constrained system, DOF 1 alone on its springs, `ü₁ + 0.1 u̇₁ + (4 + k_c) u₁ = k_c`:
/// −c/(2m) = −0.05 1/s, uncoupled (k_c = 0) and coupled (k_c = 2).
#[test]
fn exponent_of_a_held_motion_is_the_constrained_systems() {
    let opts = LyapunovOptions {
        renormalise_every: 100,
        discard_intervals: 5,
        intervals: 2000,
    };
    for kc in [0.0, 2.0] {
        let sys = system(10.0 + kc * 1.0, 0.0, 1.0, kc);
        let p = prop(&sys, 0.01);
        // At rest on the stop, DOF 1 at its constrained equilibrium (k_c (u₁ − 1) + 4 u₁ = 0).
        let u1 = kc / (4.0 + kc);
        let l = p.lyapunov(0.0, &[1.0, u1 + 0.1, 0.0, 0.0], &opts).unwrap();
        let mut st = p.stepper(0.0, &[1.0, u1, 0.0, 0.0]).unwrap();
        assert!(st.is_sliding());
        st.step().unwrap();
        assert!(st.is_sliding());
        println!(
            "k_c = {kc}: exponent {:.6} 1/s (closed form −0.05), undefined {:?}",
            l.per_s, l.undefined
        );
        assert!(l.undefined.is_none());
        // Measured error 1.8e-4 (k_c = 0) and 2.6e-5 (k_c = 2) over 2000 s: the norm of the
        // perturbation of an oscillator oscillates, so the finite-time estimate has an
        // O(1/T) error.
        let want = -0.05 + 0.0 * kc;
        assert!((l.per_s - want).abs() < 6e-4, "{} vs {want}", l.per_s);
    }
}

/// Coupled (k_c = 2): held from rest with DOF 1 moving, DOF 0 leaves when the constraint force
/// `F_* = P(t) − k_c + k_c u₁` falls to 1, an instant that depends on the state; the run goes on
/// through the release and the motion after it. The monodromy columns of the kept directions
/// (δu₁, δv₁) equal central differences of the propagator's flow map, with the error falling as
/// h² (the exit time moves with the perturbation: the identity exit saltation is tested), and
/// the columns of the held directions are zero (the entry projection).
#[test]
fn tangent_through_sliding_and_exit_matches_central_differences() {
    let sys = system(10.0, 20.0, 1.0, 2.0);
    let p = prop(&sys, 0.01);
    let x0 = [1.0, 0.4, 0.0, 0.3];
    let steps = 400;
    let m = p.monodromy(0.0, &x0, steps).unwrap();
    let (x_ref, slid) = flow(&p, &x0, steps);
    println!(
        "slid {slid:.6} s of 4 s, {} switches, x(T) = {x_ref:?}",
        m.switches
    );
    assert!(slid > 0.5 && slid < 3.5, "it slides, then leaves");
    for j in [0, 2] {
        for i in 0..4 {
            assert_eq!(m.phi[(i, j)], 0.0, "held direction {j}");
        }
    }
    for j in [1, 3] {
        let mut errs = Vec::new();
        for h in [1e-2, 1e-3, 1e-4] {
            let mut xp = x0;
            let mut xm = x0;
            xp[j] += h;
            xm[j] -= h;
            let (fp, sp) = flow(&p, &xp, steps);
            let (fm, sm) = flow(&p, &xm, steps);
            let e = (0..4)
                .map(|i| ((fp[i] - fm[i]) / (2.0 * h) - m.phi[(i, j)]).abs())
                .fold(0.0, f64::max);
            println!("column {j}, h = {h:.0e}: |FD − Φ| = {e:.3e} (slid {sp:.9}, {sm:.9})");
            errs.push(e);
        }
        let scale = (0..4).map(|i| m.phi[(i, j)].abs()).fold(0.0, f64::max);
        // Measured: 3.1e-9, 3.5e-11, 3.4e-11 (column 1) and 1.8e-8, 1.9e-10, 6.5e-11
        // (column 3) at h = 1e-2, 1e-3, 1e-4: a fall by 89 and 98 per decade of h (central
        // differences, O(h²)) down to round-off / h at h = 1e-4.
        println!("column {j}: max |Φ| = {scale:.3}");
        assert!(errs[1] < errs[0] / 30.0, "{errs:?}");
        // 3x the larger of the two round-off floors (6.5e-11).
        assert!(errs[2] < 2e-10 * scale.max(1.0), "{errs:?}");
    }
}

/// Largest Lyapunov exponent by two nearby trajectories of the propagator itself, renormalised
/// to separation `d0` every `every` output steps (Benettin et al. 1980), the separation along a
/// fixed direction at the start. Independent of the tangent code: only states are used.
fn two_trajectory_exponent(
    p: &ExactPropagator,
    x0: &[f64],
    every: u64,
    discard: usize,
    intervals: usize,
    d0: f64,
) -> f64 {
    let nn = x0.len();
    let mut st = p.stepper(0.0, x0).unwrap();
    let mut x1 = x0.to_vec();
    let dir: Vec<f64> = (0..nn).map(|i| 1.0 + 0.37 * i as f64).collect();
    let nd = dir.iter().map(|d| d * d).sum::<f64>().sqrt();
    let mut x2: Vec<f64> = (0..nn).map(|i| x0[i] + d0 * dir[i] / nd).collect();
    let (mut sum, mut time) = (0.0, 0.0);
    for k in 0..discard + intervals {
        let t_start = st.time();
        let mut st2 = p.stepper(t_start, &x2).unwrap();
        let target = st.sample_index() + every;
        while st.sample_index() < target {
            st.step().unwrap();
        }
        while st2.sample_index() < every {
            st2.step().unwrap();
        }
        assert!((st2.time() - st.time()).abs() < 1e-9);
        st.state(&mut x1);
        st2.state(&mut x2);
        let d = (0..nn).map(|i| (x2[i] - x1[i]).powi(2)).sum::<f64>().sqrt();
        if k >= discard {
            sum += (d / d0).ln();
            time += st.time() - t_start;
        }
        for i in 0..nn {
            x2[i] = x1[i] + (x2[i] - x1[i]) * d0 / d;
        }
    }
    sum / time
}

/// A forced run that sticks and is released every period (coupled, P(t) = 30 + 40 cos t, a
/// well-damped stop c₂ = 30 so that the impacts after each release accumulate): the
/// exponent from the tangent (entry projection, sliding flow, exit) equals the two-trajectory
/// estimate, whose second trajectory enters the sliding motion by its own impacts and chattering.
#[test]
fn exponent_through_periodic_sliding_matches_two_trajectories() {
    let sys = system_c2(30.0, 40.0, 1.0, 2.0, 30.0);
    let p = prop(&sys, 2.0 * std::f64::consts::PI / 256.0);
    let x0 = [1.0, 0.4, 0.0, 0.3];
    let opts = LyapunovOptions {
        renormalise_every: 256,
        discard_intervals: 20,
        intervals: 200,
    };
    let l = p.lyapunov(0.0, &x0, &opts).unwrap();
    let mut st = p.stepper(0.0, &x0).unwrap();
    while st.sample_index() < 256 * 220 {
        st.step().unwrap();
    }
    let slid_per_period = st.sliding_time() / (220.0 * 2.0 * std::f64::consts::PI);
    let two = two_trajectory_exponent(&p, &x0, 256, 20, 200, 1e-7);
    println!(
        "tangent {:.6} 1/s, two trajectories {two:.6} 1/s, undefined {:?}, {} switches, \
         slid {slid_per_period:.3} of each period",
        l.per_s,
        l.undefined,
        st.switches()
    );
    assert!(l.undefined.is_none());
    assert!(slid_per_period > 0.2, "it slides every period");
    // Measured −0.133406 vs −0.133480 1/s: 5.5e-4 relative (the second trajectory's own
    // chattering cut at other instants, and the finite separation 1e-7).
    assert!((l.per_s - two).abs() < 2e-3 * l.per_s.abs());
}

/// Floquet multipliers of the forced orbit that sticks once a period: the monodromy over one
/// period passes through the entry projection, so two multipliers are 0 (the held directions are
/// forgotten); the largest gives the exponent of the tangent estimate, `ln|μ|/T`.
#[test]
fn floquet_multipliers_of_a_sliding_orbit() {
    let sys = system_c2(30.0, 40.0, 1.0, 2.0, 30.0);
    let period = 2.0 * std::f64::consts::PI;
    let p = prop(&sys, period / 256.0);
    let (x_t, _) = flow(&p, &[1.0, 0.4, 0.0, 0.3], 256 * 220);
    let t0 = 220.0 * period;
    let m = p.monodromy(t0, &x_t, 256).unwrap();
    let ret = (0..4)
        .map(|i| (m.final_state[i] - x_t[i]).abs())
        .fold(0.0, f64::max);
    let mut mu: Vec<f64> = rotorfault::linalg::eigenvalues(&m.phi)
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .collect();
    mu.sort_by(f64::total_cmp);
    let l = p
        .lyapunov(
            0.0,
            &[1.0, 0.4, 0.0, 0.3],
            &LyapunovOptions {
                renormalise_every: 256,
                discard_intervals: 20,
                intervals: 200,
            },
        )
        .unwrap();
    println!(
        "period-1 return {ret:.3e}; |μ| = {mu:?}; ln|μ|max/T = {:.6}, exponent {:.6}",
        mu[3].ln() / period,
        l.per_s
    );
    assert!(ret < 1e-9, "the orbit is period-1 after the transient");
    // Measured: |μ| = 0, 2.9e-18, 0.4326 (a complex pair); ln|μ|/T = −0.133352 against the
    // exponent −0.133406 1/s (4e-4 relative: the Benettin estimate's finite average).
    assert!(mu[1] < 1e-12 * mu[3], "{mu:?}");
    assert!((mu[3].ln() / period - l.per_s).abs() < 1e-3 * l.per_s.abs());
}
