//! Shooting and continuation on the implicit integrator (its period map and the monodromy from
//! its discrete tangent), against oracles that share no code with it:
//! (c) the Floquet multipliers of a linear system against `exp(λT)` of its eigenvalues;
//! (a) the Jeffcott full annular rub continued in speed through its fold, against the closed
//!     form of the synchronous rub radius and the closed form's turning point;
//! (b) the piecewise-linear hardening oscillator of tests/analysis/continuation_fold.rs, whose two folds
//!     the exact propagator's continuation locates: the implicit branch must find the same.
use crate::common;
use crate::rub;

use common::catalogue::oscillator;
use faer::c64;
use rotorfault::analysis::continuation::{
    continue_branch, continue_periodic, Branch, ContinuationOptions, StopReason,
};
use rotorfault::analysis::floquet::Bifurcation;
use rotorfault::analysis::shooting::{PeriodicSystem, Shooter, ShootingOptions};
use rotorfault::fault::Regime;
use rotorfault::solve::implicit::NonlinearSystem;
use rotorfault::solve::*;
use rub::*;
use std::f64::consts::PI;
use std::sync::Arc;

/// Linear anisotropic Jeffcott (a rub element that never touches, so the implicit integrator
/// runs its smooth-element path): largest |μ_implicit − exp(λT)| over the four multipliers,
/// rtol 1e-10: measured 7.8e-14 (2026-12-15); 3×.
const TOL_FLOQUET: f64 = 2.5e-13;
/// Rub branch: largest |r_state − r_closed| / r over the branch points (closed-form root nearest
/// the shot orbit's radius), rtol 1e-10: measured 1.36e-9 (2026-12-15); 3×.
const TOL_RUB_RADIUS: f64 = 4.5e-9;
/// Located fold speed vs the closed form's turning point, relative: measured 1.25e-8
/// (2026-12-15); 3×.
const TOL_RUB_FOLD: f64 = 4e-8;
/// Hardening oscillator: implicit fold parameters vs the exact branch's, absolute in Ω
/// (nondimensional), rtol 1e-10: measured 8.6e-10 (2026-12-15); 3×.
const TOL_HARDENING_FOLD: f64 = 2.6e-9;

fn implicit(rtol: f64, atol: f64) -> ImplicitOptions {
    ImplicitOptions {
        rtol,
        atol,
        h_max: None,
    }
}

fn shooting(tol: f64) -> ShootingOptions {
    ShootingOptions {
        tol,
        ..Default::default()
    }
}

#[test]
fn linear_multipliers_are_the_exponentials_of_the_eigenvalues() {
    let w = 1.3 * omega_n();
    let c = damping(0.05);
    // Anisotropic: k_z = 1.5 k, so the four eigenvalues are two distinct pairs.
    let mut sys = system(w, c, Arc::new(rub(0.1, 0.0)));
    sys.k[(1, 1)] = 1.5 * K;
    // Clearance far outside the orbit (the rub stays open): the equations are linear.
    let far = rotorfault::fault::RubElement::new("rub", [0, 1], 1.0, KC, 0.0, 0.1, [0.0; 2], R);
    sys.elements = vec![Arc::new(far)];
    let t = 2.0 * PI / w;
    let sh = Shooter::of(
        PeriodicSystem::Implicit(sys, implicit(1e-10, 1e-16)),
        &shooting(1e-9),
    )
    .unwrap();
    assert_eq!(sh.integrator(), "implicit");
    let s = sh.solve(&[0.0; 4]).unwrap();
    assert!(s.converged, "{:?}", s.failure);
    // Eigenvalues λ = −ζω ± iω√(1 − ζ²) of each plane (m = 1).
    let mut want = Vec::new();
    for k in [K, 1.5 * K] {
        let wn = (k / M).sqrt();
        let z = c / (2.0 * (k * M).sqrt());
        let lam = c64::new(-z * wn, wn * (1.0 - z * z).sqrt());
        for l in [lam, lam.conj()] {
            let m = (l * t).exp();
            want.push(m);
        }
    }
    let mut err = 0.0f64;
    for m in &want {
        let d = s
            .multipliers
            .iter()
            .map(|x| (*x - *m).norm())
            .fold(f64::INFINITY, f64::min);
        err = err.max(d);
    }
    eprintln!(
        "multipliers {:?}, want {want:?}: largest error {err:e}",
        s.multipliers
    );
    assert!(err < TOL_FLOQUET, "{err:e}");
}

/// The closed form's fold: the largest Ω at which `F(r, Ω) = 0` has a root (where the upper
/// and lower rub radii meet), by bisection on Ω of `min_r F(r, Ω) < 0` (golden section in r).
fn closed_form_fold(c: f64, mu: f64, lo: f64, hi: f64) -> f64 {
    let min_f = |w: f64| {
        let (mut a, mut b) = (DELTA * 1.0001, 3.0 * DELTA);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let (x1, x2) = (b - g * (b - a), a + g * (b - a));
            if closed_form(x1, w, c, mu) < closed_form(x2, w, c, mu) {
                b = x2;
            } else {
                a = x1;
            }
        }
        closed_form(0.5 * (a + b), w, c, mu)
    };
    let (mut a, mut b) = (lo, hi);
    assert!(min_f(a) < 0.0 && min_f(b) > 0.0);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if min_f(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Full annular rub (ζ = 0.1, μ = 0.05): the synchronous rub branch, started on the upper
/// (stable) radius at Ω = 1.5 ω_n, continued up in Ω/ω_n; it folds back at the closed form's
/// turning point (a multiplier leaves through +1) and returns on the lower (unstable) radius
/// out through p_start. Every point's radius solves the closed form.
#[test]
fn rub_branch_folds_at_the_closed_form_turning_point() {
    let (c, mu) = (damping(0.1), 0.05);
    let (p0, p1) = (1.5, 2.5);
    let wn = omega_n();
    let io = implicit(1e-10, 1e-10 * 1e-3 * DELTA);
    let family = |p: f64| -> rotorfault::Result<PeriodicSystem> {
        Ok(PeriodicSystem::Implicit(
            system(p * wn, c, Arc::new(rub(mu, 0.0))),
            io,
        ))
    };
    let roots = rub_radii(p0 * wn, c, mu, 0.03);
    assert_eq!(roots.len(), 2, "{roots:?}");
    let x0 = synchronous_start(roots[1], p0 * wn, c, mu, 1.0);
    let mut opts = ContinuationOptions::new(p0, p1);
    opts.shooting = shooting(1e-9);
    opts.corrector_tol = 1e-8;
    opts.locate_tol = 1e-9;
    let t = std::time::Instant::now();
    let br = continue_periodic(family, &x0, &opts).unwrap();
    eprintln!(
        "rub branch: {} points in {:.2} s, stop {:?}",
        br.points.len(),
        t.elapsed().as_secs_f64(),
        br.stop
    );
    assert!(
        matches!(br.stop, StopReason::LeftRange { .. }),
        "{:?}",
        br.stop
    );
    // Radii against the closed form, stability: upper stable, lower unstable.
    let mut err = 0.0f64;
    for pt in &br.points {
        let r = pt.state[0].hypot(pt.state[1]);
        let rs = rub_radii(pt.p * wn, c, mu, 0.03);
        let near = rs
            .iter()
            .copied()
            .min_by(|a, b| (a - r).abs().total_cmp(&(b - r).abs()))
            .expect("a rub root");
        err = err.max((r - near).abs() / near);
    }
    let folds: Vec<_> = br.bifurcations.iter().filter(|b| b.turning_point).collect();
    assert_eq!(folds.len(), 1, "{:?}", br.bifurcations);
    let f = folds[0];
    let w_fold = closed_form_fold(c, mu, 1.9 * wn, 2.2 * wn) / wn;
    let e_fold = (f.p - w_fold).abs() / w_fold;
    eprintln!(
        "radius error {err:e}; fold at {:.10} Ω/ω_n (closed form {w_fold:.10}, error {e_fold:e}), \
         μ = {}, stable {} → {}",
        f.p, f.multiplier, f.stable_before, f.stable_after
    );
    assert!(err < TOL_RUB_RADIUS, "{err:e}");
    assert!(f.located && f.kind == Bifurcation::CyclicFold);
    assert!(f.stable_before && !f.stable_after);
    assert!((f.multiplier.re - 1.0).abs() < 1e-3, "{}", f.multiplier);
    assert!(e_fold < TOL_RUB_FOLD, "{e_fold:e}");
    // Before the fold the orbits are stable, after it unstable.
    for pt in &br.points {
        let before = pt.s < f.s_bracket.0;
        let after = pt.s > f.s_bracket.1;
        assert!(!before || pt.stable, "p = {}", pt.p);
        assert!(!after || !pt.stable, "p = {}", pt.p);
    }
}

const BETA: f64 = 2.0;
const ZETA: f64 = 0.02;
const GAP: f64 = 1.0;
const FORCE: f64 = 0.2;

fn hardening(omega: f64) -> PiecewiseSystem {
    oscillator(
        1.0,
        vec![GAP],
        vec![
            Regime {
                k: 1.0,
                c: 2.0 * ZETA,
                f0: 0.0,
            },
            Regime {
                k: 1.0 + BETA,
                c: 2.0 * ZETA,
                f0: -BETA * GAP,
            },
        ],
        omega,
        FORCE,
        0.0,
    )
}

fn turning(br: &Branch) -> Vec<f64> {
    br.bifurcations
        .iter()
        .filter(|b| b.turning_point && b.located)
        .map(|b| b.p)
        .collect()
}

/// The hardening oscillator's P1 branch over Ω ∈ [0.9, 1.4] on both engines, from the same
/// start: the implicit one (the law as a switching force element, events located, saltation
/// in the tangent) must find the exact branch's two folds.
#[test]
fn implicit_branch_of_a_piecewise_law_matches_the_exact_one() {
    let (w0, w1) = (0.9, 1.4);
    let x0 = {
        let sys = hardening(w0);
        let t = 2.0 * PI / w0;
        simulate(
            &sys,
            Method::Exact,
            &Initial::Given {
                u: vec![0.0],
                v: vec![0.0],
            },
            &RunOptions {
                step: StepOptions {
                    dt: Some(t / 64.0),
                    ..Default::default()
                },
                n_samples: 64,
                discard_samples: 64 * 499,
                record: vec![0],
                ..Default::default()
            },
        )
        .unwrap()
        .final_state
    };
    let mut opts = ContinuationOptions::new(w0, w1);
    opts.locate_tol = 1e-8;
    let exact = continue_branch(hardening, &x0, &opts).unwrap();
    let io = implicit(1e-10, 1e-12);
    opts.shooting = shooting(1e-9);
    let t = std::time::Instant::now();
    let imp = continue_periodic(
        |p| {
            Ok(PeriodicSystem::Implicit(
                NonlinearSystem::from_piecewise(&hardening(p)),
                io,
            ))
        },
        &x0,
        &opts,
    )
    .unwrap();
    eprintln!(
        "exact: {} points, folds {:?}; implicit: {} points in {:.2} s, folds {:?}, stop {:?}",
        exact.points.len(),
        turning(&exact),
        imp.points.len(),
        t.elapsed().as_secs_f64(),
        turning(&imp),
        imp.stop
    );
    assert_eq!(imp.stop, StopReason::End);
    let (fe, fi) = (turning(&exact), turning(&imp));
    assert_eq!(fe.len(), 2);
    assert_eq!(fi.len(), 2);
    let err = fe
        .iter()
        .zip(&fi)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("largest fold difference {err:e}");
    assert!(err < TOL_HARDENING_FOLD, "{err:e}");
    let stab = |b: &Branch| {
        b.bifurcations
            .iter()
            .map(|x| (x.stable_before, x.stable_after))
            .collect::<Vec<_>>()
    };
    assert_eq!(stab(&exact), stab(&imp));
}
