//! Shooting on a linear forced damped system (no switching): one Newton step reaches the
//! frequency-domain steady state, and the Floquet multipliers are `exp(λ_i T)` of the state
//! matrix's eigenvalues.

use crate::common;

use common::catalogue::ChainSpec;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use rotorfault::analysis::shooting::{shoot, ShootingOptions};
use rotorfault::fault::Regime;
use rotorfault::solve::PiecewiseSystem;
use std::f64::consts::PI;

/// The 3-DOF chain of the catalogue (Rayleigh + skew damping, constant load) with the same
/// regime on both sides of its threshold: linear, but events are still located and crossed.
fn linear_chain() -> PiecewiseSystem {
    let mut spec = ChainSpec::three_dof();
    let r = Regime {
        k: 5e3,
        c: 3.0,
        f0: 0.0,
    };
    spec.regimes = vec![r, r];
    spec.f_harmonic[1] = c64::new(-10.0, 25.0);
    spec.build()
}

/// Frequency-domain steady state at t = 0: `u_s = K⁻¹ f_c`, `X = (K − Ω²M + iΩD)⁻¹ f_h`,
/// `u(0) = u_s + Re X`, `v(0) = Re(iΩ X) = −Ω Im X`. Solved as the real 2n system
/// `[K−Ω²M, −ΩD; ΩD, K−Ω²M] [Xr; Xi] = [Re f_h; Im f_h]`.
fn frequency_domain(sys: &PiecewiseSystem) -> Vec<f64> {
    let n = sys.n();
    let (d, k, fc) = sys.regime_matrices(&[0]);
    let w = sys.omega;
    let us = k
        .partial_piv_lu()
        .solve(&Mat::<f64>::from_fn(n, 1, |i, _| fc[i]));
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        let (bi, bj) = (i / n, j / n);
        let (ii, jj) = (i % n, j % n);
        let dyn_k = k[(ii, jj)] - w * w * sys.m[(ii, jj)];
        match (bi, bj) {
            (0, 0) | (1, 1) => dyn_k,
            (0, 1) => -w * d[(ii, jj)],
            _ => w * d[(ii, jj)],
        }
    });
    let rhs = Mat::<f64>::from_fn(2 * n, 1, |i, _| {
        if i < n {
            sys.f_harmonic[i].re
        } else {
            sys.f_harmonic[i - n].im
        }
    });
    let x = a.partial_piv_lu().solve(&rhs);
    let mut out = vec![0.0; 2 * n];
    for i in 0..n {
        out[i] = us[(i, 0)] + x[(i, 0)];
        out[n + i] = -w * x[(n + i, 0)];
    }
    out
}

/// The raw first-order form (independent of the solver's scaled modal coordinates).
fn state_matrix(sys: &PiecewiseSystem) -> Mat<f64> {
    let (d, k, _) = sys.regime_matrices(&[0]);
    rotorfault::linalg::state_matrix(&sys.m, &d, &k).unwrap()
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

#[test]
fn one_newton_step_to_the_frequency_domain_solution() {
    let sys = linear_chain();
    let reference = frequency_domain(&sys);
    for periods in [1, 3] {
        let opts = ShootingOptions {
            periods,
            ..Default::default()
        };
        let s = shoot(&sys, &[0.0; 6], &opts).unwrap();
        let err = rel_diff(&s.state, &reference);
        println!(
            "measured: shooting_linear P{periods}: converged {} iterations {} evaluations {} residual {:.2e} \
             |x − x_fd|/|x_fd| {err:.2e} switches {}",
            s.converged, s.iterations, s.evaluations, s.residual, s.switches
        );
        assert!(s.converged);
        assert_eq!(s.iterations, 1, "affine G: one Newton step");
        assert_eq!(s.evaluations, 2);
        assert!(s.residual < 1e-12);
        // Measured 2.1e-14 (P1), 1.8e-14 (P3) (session 8, 2026-12-15); 3x.
        assert!(err < 6e-14, "state vs frequency domain: {err:e}");
        assert!(s.stable());
        assert!(s.failure.is_none());
    }
}

#[test]
fn multipliers_are_exponentials_of_the_eigenvalues() {
    let sys = linear_chain();
    let lambda = state_matrix(&sys).eigenvalues().unwrap();
    for periods in [1, 2] {
        let t = periods as f64 * 2.0 * PI / sys.omega;
        let opts = ShootingOptions {
            periods,
            ..Default::default()
        };
        let s = shoot(&sys, &[0.0; 6], &opts).unwrap();
        assert_eq!(s.multipliers.len(), 6);
        let mut expected: Vec<c64> = lambda.iter().map(|l| (*l * t).exp()).collect();
        // Match each computed multiplier to the nearest expected one (greedy, removing it).
        let mut worst = 0.0f64;
        for mu in &s.multipliers {
            let (j, d) = expected
                .iter()
                .enumerate()
                .map(|(j, e)| (j, (*e - *mu).norm() / e.norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            worst = worst.max(d);
            expected.remove(j);
        }
        let lmax = lambda
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        println!(
            "measured: shooting_linear P{periods}: multipliers {:?}\n  worst relative mismatch {worst:.2e}; |μ|max {:.6} vs \
             exp(max Re λ T) {:.6}",
            s.multipliers,
            s.max_modulus(),
            (lmax * t).exp()
        );
        // Measured 7.4e-12 (P1), 1.5e-11 (P2) (session 8, 2026-12-15); 3x.
        assert!(worst < 4.5e-11, "multiplier mismatch {worst:e}");
        assert!(((s.max_modulus() - (lmax * t).exp()) / (lmax * t).exp()).abs() < 1e-8);
        // Sorted by decreasing modulus.
        assert!(s
            .multipliers
            .windows(2)
            .all(|w| w[0].norm() >= w[1].norm() - 1e-15));
    }
}
