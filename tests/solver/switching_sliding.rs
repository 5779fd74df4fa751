//! Issue 10: Filippov sliding on a force jump, against closed forms.
//!
//! DOF 0 (m = 1) switches at s = u₀ = δ = 1 from k₁ = 1, c₁ = 0.1 (force k₁δ = 1 on the
//! threshold) to k₂ = 100, c₂ (force k₂δ = 100): a force jump of 99 N. DOF 1 is an
//! uncoupled oscillator, so the load on DOF 0, P(t) = P₀ + A cos Ωt, is the whole constraint
//! force while it slides: it sticks while 1 < P(t) < 100 and leaves downward at the first t with
//! P(t) = 1, t* = arccos((1 − P₀)/A)/Ω.

use faer::{c64, Mat};
use rotorfault::fault::{Functional, Regime, SwitchingLaw};
use rotorfault::solve::{
    simulate_exact_with_lyapunov, ExactPropagator, Initial, LyapunovOptions, PiecewiseSystem,
    RunOptions, StepEvent, StepOptions,
};

fn system(p0: f64, a: f64, omega: f64, c2: f64) -> PiecewiseSystem {
    PiecewiseSystem {
        m: Mat::identity(2, 2),
        d: Mat::from_fn(2, 2, |i, j| if i == 1 && j == 1 { 0.1 } else { 0.0 }),
        k: Mat::from_fn(2, 2, |i, j| if i == 1 && j == 1 { 4.0 } else { 0.0 }),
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

/// Pressed onto the threshold (P(0) = 30), the mass sticks; released, it leaves at t*.
#[test]
fn sticks_and_leaves_at_the_closed_form_instant() {
    let (p0, a, omega) = (10.0, 20.0, 1.0);
    let sys = system(p0, a, omega, 4.0);
    let t_star = ((1.0 - p0) / a).acos() / omega;
    let prop = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(0.01),
            ..Default::default()
        },
    )
    .unwrap();
    let mut st = prop.stepper(0.0, &[1.0, 0.2, 0.0, 0.0]).unwrap();
    assert!(
        st.is_sliding(),
        "a start at rest on the threshold, pressed into it, slides"
    );
    let mut exit = None;
    let mut max_dev = 0.0f64;
    while st.sample_index() < 400 {
        match st.step().unwrap() {
            StepEvent::Switch { t, from, to, .. } if exit.is_none() && from != to => {
                exit = Some((t, to))
            }
            StepEvent::Sample { .. } if st.is_sliding() => {
                let (u, v) = st.dof(0);
                max_dev = max_dev.max((u - 1.0).abs()).max(v.abs());
                // The free DOF keeps moving: the reduced system is the rest of the structure.
                assert!(st.dof(1).0.is_finite());
            }
            _ => {}
        }
    }
    let (t_exit, to) = exit.expect("the mass leaves the threshold");
    println!("exit at {t_exit:.15} s, closed form {t_star:.15} s");
    assert_eq!(to, 0, "it leaves into the soft regime below");
    assert_eq!(max_dev, 0.0, "held exactly on the threshold while sliding");
    // Measured |Δt| < 1e-15 s (equal to 15 digits; event-time tolerance 1e-12·2π s).
    assert!((t_exit - t_star).abs() < 3e-11);
    assert!((st.sliding_time() - t_star).abs() < 3e-11);
    // Below it the mass moves away: s < δ just after.
    assert!(st.dof(0).0 < 1.0);
}

/// From below at rest under a constant load inside the jump interval, the mass impacts the
/// stop, the impacts accumulate and the motion ends sliding on it (it sticks, at rest, for
/// good); the run does not fail, and its Lyapunov exponent is the sliding motion's.
#[test]
fn chattering_ends_in_sliding() {
    // A well-damped stop (c₂ = 30): impacts lose energy fast enough to accumulate in 8 s.
    let sys = system(10.0, 0.0, 1.0, 30.0);
    let dt = 0.01;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(dt),
            ..Default::default()
        },
        n_samples: 2000,
        record: vec![0],
        ..Default::default()
    };
    let prop = ExactPropagator::new(&sys, &opts.step).unwrap();
    let init = Initial::Given {
        u: vec![0.5, 0.0],
        v: vec![0.0, 0.0],
    };
    let lopts = LyapunovOptions {
        renormalise_every: 100,
        discard_intervals: 2,
        intervals: 10,
    };
    let (tr, l) = simulate_exact_with_lyapunov(&prop, &sys, &init, &opts, &lopts).unwrap();
    println!(
        "switches {}, slid {} s of {} s, Lyapunov: {} 1/s ({:?})",
        tr.switches, tr.sliding_s, tr.final_time, l.per_s, l.undefined
    );
    assert!(tr.switches > 4, "it impacts before it sticks");
    assert!(tr.sliding_s > 0.5 * tr.final_time);
    let last = tr.disp[0].last().unwrap();
    assert_eq!(*last, 1.0);
    assert_eq!(tr.vel[0].last().copied(), Some(0.0));
    // Session 6: the tangent is carried through sliding; the motion is held for good, so the
    // exponent is the constrained system's, DOF 1 alone: −c/2m = −0.05 1/s, here estimated
    // over 10 s only (the norm of an oscillator's perturbation oscillates: an O(1/T) error;
    // `sliding_tangent` checks it to 6e-4 over 2000 s). Measured −0.05522.
    assert!(l.undefined.is_none(), "{:?}", l.undefined);
    assert!((l.per_s + 0.05).abs() < 0.016, "{}", l.per_s);
}
