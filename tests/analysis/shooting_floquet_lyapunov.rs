//! Floquet vs Lyapunov, and failure paths of shooting and continuation.
//!
//! On a stable periodic orbit the largest Lyapunov exponent is `log|μ_max| / T` (the tangent
//! dynamics along a periodic orbit are the Floquet problem); the estimate of
//! `ExactPropagator::lyapunov` (renormalised tangent propagation, a different code path from
//! the monodromy matrix) must agree within a few percent.

use crate::common;

use common::catalogue::{oscillator, ChainSpec};
use rotorfault::analysis::continuation::{
    continue_branch, ContinuationMethod, ContinuationOptions, StopReason,
};
use rotorfault::analysis::shooting::{shoot, Shooter, ShootingFailure, ShootingOptions};
use rotorfault::fault::Regime;
use rotorfault::solve::*;
use rotorfault::Error;
use std::f64::consts::PI;

/// The bilinear oscillator of `shooting_period_doubling.rs` (β = 10, ζ = 0.02).
fn bilinear(omega: f64) -> PiecewiseSystem {
    oscillator(
        1.0,
        vec![0.0],
        vec![
            Regime {
                k: 1.0,
                c: 0.04,
                f0: 0.0,
            },
            Regime {
                k: 10.0,
                c: 0.04 * 10f64.sqrt(),
                f0: 0.0,
            },
        ],
        omega,
        1.0,
        0.0,
    )
}

fn compare(sys: &PiecewiseSystem, periods: usize, x_start: &[f64]) -> (f64, f64) {
    let s = shoot(
        sys,
        x_start,
        &ShootingOptions {
            periods,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(s.converged && s.stable(), "{:?}", s.failure);
    let floquet = s.max_modulus().ln() / s.period;
    let prop = ExactPropagator::new(sys, &StepOptions::default()).unwrap();
    let ly = prop
        .lyapunov(
            s.t0,
            &s.state,
            &LyapunovOptions {
                renormalise_every: 256 * periods,
                discard_intervals: 20,
                intervals: 2000,
            },
        )
        .unwrap();
    let rel = (ly.per_s - floquet).abs() / floquet.abs();
    println!(
        "P{periods}, {} switches/period: μ = {:?}; log|μ|max/T = {floquet:.6} 1/s, Lyapunov {:.6} \
         1/s, rel {rel:.2e}",
        s.switches, s.multipliers, ly.per_s
    );
    (floquet, ly.per_s)
}

#[test]
fn lyapunov_equals_log_floquet_over_period() {
    // Stable P1 of the bilinear oscillator (complex pair), stable P2 just above its period
    // doubling, and the 3-DOF chain of the catalogue with its bilinear contact.
    let sys = bilinear(2.0);
    let (f, l) = compare(&sys, 1, &[-0.3, 0.0]);
    // Measured 1.5e-3 relative (2026-12-15); 3x.
    assert!((l - f).abs() < 4.5e-3 * f.abs(), "{l} vs {f}");

    let omega = 2.36;
    let sys = bilinear(omega);
    let t = 2.0 * PI / omega;
    let tr = simulate(
        &sys,
        Method::Exact,
        &Initial::Zero,
        &RunOptions {
            step: StepOptions {
                dt: Some(t),
                ..Default::default()
            },
            n_samples: 2000,
            ..Default::default()
        },
    )
    .unwrap();
    let (f, l) = compare(&sys, 2, &tr.final_state);
    // Measured 1.9e-4 relative (2026-12-15); 3x.
    assert!((l - f).abs() < 6e-4 * f.abs(), "{l} vs {f}");

    // The chain from the end of a 300-period time run (Newton from rest stalls on it: the
    // switching sequence differs far from the orbit).
    let sys = ChainSpec::three_dof().build();
    let tr = simulate(
        &sys,
        Method::Exact,
        &Initial::Zero,
        &RunOptions {
            step: StepOptions {
                dt: Some(2.0 * PI / sys.omega),
                ..Default::default()
            },
            n_samples: 300,
            ..Default::default()
        },
    )
    .unwrap();
    let (f, l) = compare(&sys, 1, &tr.final_state);
    // Measured 2.7e-3 relative (2026-12-15); 3x.
    assert!((l - f).abs() < 8e-3 * f.abs(), "{l} vs {f}");
}

#[test]
fn non_convergence_is_a_result() {
    let sys = bilinear(2.6);
    // The origin lies on the threshold at rest. The force is continuous there (a damping jump
    // only), so the saltation matrix is bounded (its closed form, issue 10) and shooting from
    // that start converges instead of failing on a "grazing".
    let s = shoot(&sys, &[0.0, 0.0], &ShootingOptions::default()).unwrap();
    assert!(s.converged, "{:?}", s.failure);
    // Iteration cap with an unreachable tolerance.
    let s = shoot(
        &sys,
        &[-0.3, 0.0],
        &ShootingOptions {
            max_iterations: 1,
            tol: 1e-300,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "capped: converged {} failure {:?} residual {:.2e}",
        s.converged, s.failure, s.residual
    );
    assert!(!s.converged);
    assert_eq!(s.failure, Some(ShootingFailure::MaxIterations));
    assert_eq!(s.iterations, 1);
    assert!(s.residual.is_finite());
    assert!(!s.stable());

    // Unreachable tolerance without a cap: the line search runs out of decrease (round-off).
    let s = shoot(
        &sys,
        &[-0.3, 0.0],
        &ShootingOptions {
            tol: 1e-300,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "round-off floor: failure {:?} after {} iterations, residual {:.2e}",
        s.failure, s.iterations, s.residual
    );
    assert!(!s.converged);
    assert!(matches!(
        s.failure,
        Some(ShootingFailure::LineSearch) | Some(ShootingFailure::MaxIterations)
    ));
    assert!(s.residual < 1e-12);

    // The propagator refuses the motion (divergence bound below the orbit size): a failure
    // with the solver's reason, not an error.
    let s = shoot(
        &sys,
        &[0.3, 0.0],
        &ShootingOptions {
            step: StepOptions {
                max_state_norm: 1e-3,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap();
    println!("refused: {:?}", s.failure);
    assert!(!s.converged);
    match &s.failure {
        Some(ShootingFailure::Propagation(m)) => assert!(m.contains("diverged"), "{m}"),
        f => panic!("expected a propagation failure, got {f:?}"),
    }
    assert!(s.multipliers.is_empty());

    // Bad input is an input error.
    let e = shoot(&bilinear(0.0), &[0.0, 0.0], &ShootingOptions::default()).unwrap_err();
    assert!(matches!(e, Error::Input(_)), "{e}");
    let sh = Shooter::new(&sys, &ShootingOptions::default()).unwrap();
    assert!(matches!(sh.solve(&[0.0]), Err(Error::Input(_))));
    assert!(matches!(sh.solve(&[f64::NAN, 0.0]), Err(Error::Input(_))));
}

#[test]
fn continuation_failure_paths() {
    // A start state the propagator refuses: the branch stops at its start, reported.
    let mut opts = ContinuationOptions::new(2.0, 2.5);
    opts.shooting.step.max_state_norm = 1e-3;
    let br = continue_branch(bilinear, &[0.3, 0.0], &opts).unwrap();
    println!("start: {:?}", br.stop);
    assert!(br.points.is_empty());
    assert!(matches!(
        br.stop,
        StopReason::StartFailed(ShootingFailure::Propagation(_))
    ));
    // Continuation into a fold: the superharmonic resonance of the bilinear oscillator near
    // Ω ≈ 0.52 turns back; natural-parameter continuation stops before it with a multiplier
    // approaching +1.
    let omega = 0.51;
    let tr = simulate(
        &bilinear(omega),
        Method::Exact,
        &Initial::Zero,
        &RunOptions {
            step: StepOptions {
                dt: Some(2.0 * PI / omega),
                ..Default::default()
            },
            n_samples: 1000,
            ..Default::default()
        },
    )
    .unwrap();
    let opts = ContinuationOptions {
        method: ContinuationMethod::Natural,
        ..ContinuationOptions::new(omega, 0.6)
    };
    let br = continue_branch(bilinear, &tr.final_state, &opts).unwrap();
    let last = br.points.last().unwrap();
    println!(
        "fold: {} points, last Ω = {:.6} μ = {:?}; stop {:?}",
        br.points.len(),
        last.p,
        last.multipliers,
        br.stop
    );
    match &br.stop {
        StopReason::Failed {
            near_fold, p_last, ..
        } => {
            assert!(*near_fold);
            assert!(*p_last < 0.6);
        }
        s => panic!("expected a stop before the fold, got {s:?}"),
    }
    assert!(last.multipliers[0].re > 0.9);
    // Pseudo-arclength continuation (the default) turns there instead.
    let arc = continue_branch(
        bilinear,
        &tr.final_state,
        &ContinuationOptions::new(omega, 0.6),
    )
    .unwrap();
    println!(
        "arclength: {} points, stop {:?}",
        arc.points.len(),
        arc.stop
    );
    for b in &arc.bifurcations {
        println!(
            "  {:?} turning {} at Ω = {:.6}, μ = {:.6}",
            b.kind, b.turning_point, b.p, b.multiplier
        );
    }
    // The superharmonic branch folds back below its start: one located fold just past the
    // natural method's last point, then the branch leaves [0.51, 0.6] through 0.51.
    assert!(matches!(arc.stop, StopReason::LeftRange { p_last } if p_last < omega));
    let folds: Vec<_> = arc
        .bifurcations
        .iter()
        .filter(|b| b.turning_point)
        .collect();
    assert_eq!(folds.len(), 1);
    assert!(folds[0].located && (folds[0].multiplier.re - 1.0).abs() < 1e-4);
    assert!(folds[0].p >= last.p && folds[0].p - last.p < 1e-5);
    // Bad options are an input error.
    let mut bad = ContinuationOptions::new(2.0, 2.5);
    bad.min_step = 0.0;
    assert!(matches!(
        continue_branch(bilinear, &[0.0, 0.0], &bad),
        Err(Error::Input(_))
    ));
}
