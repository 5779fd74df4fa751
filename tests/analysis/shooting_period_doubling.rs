//! A period doubling of a piecewise-linear oscillator, located by shooting + continuation and
//! confirmed by independent long time runs.
//!
//! # The case
//! The bilinear (soft/hard) single-DOF oscillator of [`catalogue::oscillator`], nondimensional:
//!
//! ```text
//! ü + c_r u̇ + k_r u = cos Ωt,
//! u < 0: k_0 = 1, c_0 = 2ζ;     u ≥ 0: k_1 = β, c_1 = 2ζ√β;     β = 10, ζ = 0.02.
//! ```
//!
//! The restoring force is continuous at the threshold `u = 0` but the damping jumps, so the
//! saltation matrix at every crossing is not the identity. With the threshold at 0 and no
//! constant load the system is homogeneous of degree one (the response scales with the force),
//! so every orbit crosses the threshold and none grazes. The bilinear natural frequency is
//! `ω_b = 2√β/(1 + √β) ≈ 1.52`; the parameter is the forcing frequency Ω ∈ [1.8, 3.0]. Near
//! `Ω ≈ 2ω_b` the P1 orbit loses stability through μ = −1 and a stable P2 orbit (1/2
//! subharmonic) is born: found by this continuation at Ω* ≈ 2.34913, and independently where
//! the closed-form section map (`common::pwl_closed_form`, no library code) has the
//! multiplier −1: Ω* = 2.349133853.

use crate::common;

use common::catalogue::{oscillator, rk4_reference};
use rotorfault::analysis::continuation::{
    continue_branch, ContinuationMethod, ContinuationOptions,
};
use rotorfault::analysis::floquet::Bifurcation;
use rotorfault::analysis::poincare::{self, PoincareOptions};
use rotorfault::analysis::shooting::{shoot, ShootingOptions};
use rotorfault::fault::Regime;
use rotorfault::solve::*;
use std::f64::consts::PI;

const BETA: f64 = 10.0;
const ZETA: f64 = 0.02;

fn bilinear(omega: f64) -> PiecewiseSystem {
    oscillator(
        1.0,
        vec![0.0],
        vec![
            Regime {
                k: 1.0,
                c: 2.0 * ZETA,
                f0: 0.0,
            },
            Regime {
                k: BETA,
                c: 2.0 * ZETA * BETA.sqrt(),
                f0: 0.0,
            },
        ],
        omega,
        1.0,
        0.0,
    )
}

/// Once-per-forcing-period samples `(u, u̇/Ω)` at `t = kT` after `discard` periods, from rest.
fn poincare_points(
    omega: f64,
    method: Method,
    discard: usize,
    keep: usize,
) -> (Vec<[f64; 2]>, Vec<f64>) {
    let sys = bilinear(omega);
    let t = 2.0 * PI / omega;
    let tr = simulate(
        &sys,
        method,
        &Initial::Zero,
        &RunOptions {
            step: StepOptions {
                dt: Some(t),
                ..Default::default()
            },
            n_samples: keep,
            discard_samples: discard,
            record: vec![0],
            ..Default::default()
        },
    )
    .unwrap();
    let pts = (0..tr.t.len())
        .map(|k| [tr.disp[0][k], tr.vel[0][k] / omega])
        .collect();
    (pts, tr.final_state)
}

/// Greedy count of distinct points within `tol` (absolute), the plain version of the
/// Poincaré analysis's count.
fn distinct(points: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    let mut reps: Vec<[f64; 2]> = Vec::new();
    for p in points {
        if !reps.iter().any(|r| (r[0] - p[0]).hypot(r[1] - p[1]) <= tol) {
            reps.push(*p);
        }
    }
    reps
}

fn locate_pd(method: ContinuationMethod) -> (f64, (f64, f64)) {
    // Start from the end of a time run at the first parameter.
    let p0 = 1.8;
    let (_, x0) = poincare_points(p0, Method::Exact, 500, 1);
    let opts = ContinuationOptions {
        max_step: 0.02,
        locate_tol: 1e-7,
        method,
        ..ContinuationOptions::new(p0, 3.0)
    };
    let br = continue_branch(bilinear, &x0, &opts).unwrap();
    println!(
        "{} points, stop {:?}; segments {:?}",
        br.points.len(),
        br.stop,
        br.segments()
    );
    for b in &br.bifurcations {
        println!(
            "bifurcation {:?} at Ω = {:.8} (bracket {:?}, located {}), μ = {:.6}{:+.6}i, stable {} → {}",
            b.kind, b.p, b.bracket, b.located, b.multiplier.re, b.multiplier.im,
            b.stable_before, b.stable_after
        );
    }
    assert_eq!(br.stop, rotorfault::analysis::StopReason::End);
    assert!(br.points.iter().all(|p| p.residual < 1e-10));
    assert_eq!(br.bifurcations.len(), 1, "one stability change on [1.8, 3]");
    let b = &br.bifurcations[0];
    assert!(b.located);
    assert_eq!(b.kind, Bifurcation::PeriodDoubling);
    assert!(b.stable_before && !b.stable_after);
    assert!((b.multiplier.re + 1.0).abs() < 1e-3 && b.multiplier.im == 0.0);
    assert!(b.bracket.1 - b.bracket.0 <= 1e-7);
    // Stable below, unstable above, split at p*.
    let seg = br.segments();
    assert_eq!(seg.len(), 2);
    assert!(seg[0].stable && !seg[1].stable);
    assert!((seg[0].p_to - b.p).abs() < 1e-12 && (seg[1].p_from - b.p).abs() < 1e-12);
    assert!((seg[0].p_from - 1.8).abs() < 1e-12 && (seg[1].p_to - 3.0).abs() < 1e-12);
    // Every point below is stable and every point above is unstable with a real μ < −1.
    for p in &br.points {
        if p.p < b.bracket.0 {
            assert!(p.stable, "Ω = {}", p.p);
        } else if p.p > b.bracket.1 {
            assert!(!p.stable);
            let m = p.multipliers[0];
            assert!(m.re < -1.0 && m.im.abs() < 1e-9, "Ω = {}: μ = {m}", p.p);
        }
    }
    (b.p, b.bracket)
}

#[test]
fn period_doubling_located_and_confirmed_by_time_runs() {
    // Pseudo-arclength (the default; bisection on arclength) and natural-parameter
    // continuation (bisection on Ω) locate the same crossing.
    let (pstar, _) = locate_pd(ContinuationMethod::PseudoArclength);
    let (pnat, _) = locate_pd(ContinuationMethod::Natural);
    assert!((pstar - 2.34913).abs() < 1e-4, "Ω* = {pstar}");
    assert!(
        (pstar - pnat).abs() < 2e-7,
        "arclength {pstar} vs natural {pnat}"
    );
    // Time runs from rest: 4000 periods of transient, then 400 Poincaré points.
    for (d, expect) in [
        (-0.05, 1),
        (-0.01, 1),
        (-0.003, 1),
        (0.003, 2),
        (0.01, 2),
        (0.05, 2),
    ] {
        let omega = pstar + d;
        let (pts, _) = poincare_points(omega, Method::Exact, 4000, 400);
        let size = pts.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let an = poincare::analyse(
            &pts,
            &PoincareOptions {
                scale: Some(size),
                ..Default::default()
            },
        )
        .unwrap();
        let reps = distinct(&pts, 1e-6 * size);
        let sep = if reps.len() == 2 {
            (reps[0][0] - reps[1][0]).hypot(reps[0][1] - reps[1][1]) / size
        } else {
            0.0
        };
        println!(
            "Ω = Ω* {d:+.3} = {omega:.5}: period {:?}, distinct {} (analyse), {} (tol 1e-6 · size), \
             P2 point separation {sep:.3e} of size",
            an.period, an.distinct, reps.len()
        );
        assert_eq!(an.period, Some(expect));
        assert_eq!(reps.len(), expect);
        if expect == 2 {
            assert!(sep > 1e-2, "P2 points well apart");
        }
    }
}

#[test]
fn rk4_runs_agree_and_p2_orbit_shoots() {
    let pstar = 2.349_134;
    // Independent integrator: the catalogue's RK4 oracle (fixed step T/512, events by
    // bisection), from rest, at ±0.01.
    for (d, expect) in [(-0.01, 1usize), (0.01, 2)] {
        let omega = pstar + d;
        let t = 2.0 * PI / omega;
        let (states, switches) = rk4_reference(&bilinear(omega), &[0.0, 0.0], 0.0, t, 512, 2000);
        let pts: Vec<[f64; 2]> = states[1800..]
            .iter()
            .map(|x| [x[0], x[1] / omega])
            .collect();
        let size = pts.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let reps = distinct(&pts, 1e-5 * size);
        println!(
            "RK4 Ω = {omega:.5}: {switches} switches, {} distinct points {:?}",
            reps.len(),
            reps
        );
        assert_eq!(reps.len(), expect);
    }
    // Above Ω*: the P1 orbit is unstable (μ < −1), the P2 orbit (shooting over two periods
    // from the end of a time run) is stable and passes through the time run's two points.
    let omega = pstar + 0.01;
    let (pts, x_end) = poincare_points(omega, Method::Exact, 3000, 4);
    let sys = bilinear(omega);
    let p1 = shoot(&sys, &x_end, &ShootingOptions::default()).unwrap();
    assert!(p1.converged && !p1.stable());
    assert!(p1.multipliers[0].re < -1.0);
    let p2 = shoot(
        &sys,
        &x_end,
        &ShootingOptions {
            periods: 2,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "Ω = {omega:.5}: P1 μ = {:?}; P2 μ = {:?}, P2 state {:?}, time-run points {:?}",
        p1.multipliers,
        p2.multipliers,
        p2.state,
        &pts[2..]
    );
    assert!(p2.converged && p2.stable());
    let hit = pts
        .iter()
        .any(|p| (p[0] - p2.state[0]).hypot(p[1] - p2.state[1] / omega) < 1e-8);
    assert!(hit, "P2 orbit matches the time run's section points");
    let d12 = (p2.state[0] - p1.state[0]).abs();
    assert!(d12 > 1e-2, "P2 differs from the unstable P1 orbit");
}

/// The section map of the P1 orbit in closed form (`common::pwl_closed_form`, no library code):
/// from `u = 0` rising at `t₁` with speed `v₁`, the stiff side's exact motion until `u` returns
/// to 0, then the soft side's until it rises through 0 again at `t₁'` with `v₁'`.
fn section_map(omega: f64, [t1, v1]: [f64; 2]) -> [f64; 2] {
    use crate::common::pwl_closed_form::{first_return, flow, Regime};
    let soft = Regime {
        k: 1.0,
        c: 2.0 * ZETA,
        c0: 0.0,
    };
    let stiff = Regime {
        k: BETA,
        c: 2.0 * ZETA * BETA.sqrt(),
        c0: 0.0,
    };
    let period = 2.0 * PI / omega;
    let s1 = first_return(stiff, 1.0, omega, 0.0, t1, v1, 2.0 * period, 400).unwrap();
    let v2 = flow(stiff, 1.0, omega, t1, 0.0, v1, s1)[1];
    let s2 = first_return(soft, 1.0, omega, 0.0, t1 + s1, v2, 2.0 * period, 400).unwrap();
    [
        t1 + s1 + s2,
        flow(soft, 1.0, omega, t1 + s1, 0.0, v2, s2)[1],
    ]
}

/// The P1 fixed point of the section map at `omega` (one rise through 0 a period) from `guess`,
/// and `1 + tr J + det J` of its Jacobian `J` (central differences): zero where a multiplier
/// is −1.
fn p1_and_flip_test(omega: f64, guess: [f64; 2]) -> ([f64; 2], f64) {
    use crate::common::pwl_closed_form::newton;
    let period = 2.0 * PI / omega;
    let z = newton(
        |z| {
            let g = section_map(omega, z);
            [g[0] - z[0] - period, g[1] - z[1]]
        },
        guess,
        1e-13,
    )
    .unwrap();
    let mut j = [[0.0; 2]; 2];
    for c in 0..2 {
        let h = 1e-5 * z[c].abs().max(1.0);
        let (mut zp, mut zm) = (z, z);
        zp[c] += h;
        zm[c] -= h;
        let (gp, gm) = (section_map(omega, zp), section_map(omega, zm));
        for r in 0..2 {
            j[r][c] = (gp[r] - gm[r]) / (2.0 * h);
        }
    }
    let flip = 1.0 + j[0][0] + j[1][1] + (j[0][0] * j[1][1] - j[0][1] * j[1][0]);
    (z, flip)
}

#[test]
fn period_doubling_is_where_the_closed_form_section_map_has_multiplier_minus_one() {
    // The stable P1 orbit at Ω = 2 by iterating the map from an arbitrary rise, then followed
    // in Ω by Newton's method up to the sign change of 1 + tr J + det J.
    let mut z = [0.0, 1.0];
    for _ in 0..3000 {
        z = section_map(2.0, z);
    }
    let period = 2.0 * PI / 2.0;
    z[0] = z[0].rem_euclid(period);
    let (mut w, mut flip) = (2.0, p1_and_flip_test(2.0, z));
    z = flip.0;
    while flip.1 > 0.0 {
        w += 0.01;
        assert!(w < 3.0, "no flip of the closed-form P1 orbit below Ω = 3");
        flip = p1_and_flip_test(w, z);
        z = flip.0;
    }
    let (mut lo, mut hi) = (w - 0.01, w);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if p1_and_flip_test(mid, z).1 > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let closed = 0.5 * (lo + hi);
    let (pstar, _) = locate_pd(ContinuationMethod::PseudoArclength);
    println!(
        "closed-form section map: multiplier −1 at Ω = {closed:.12}; measured: continuation − \
         closed form = {:.2e}",
        pstar - closed
    );
    // Measured −1.38e-8, 2026-12-23: the closed form lies inside the continuation's bracket
    // (2.349133825, 2.349133853) of width 2.8e-8 (`locate_tol` 1e-7), 3e-10 from its upper end;
    // the midpoint is reported. 3x.
    assert!((pstar - closed).abs() < 4e-8);
}
