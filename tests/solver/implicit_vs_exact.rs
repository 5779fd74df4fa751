//! The implicit Radau IIA integrator against the exact propagator on the seed rig (same case,
//! same force laws through the force-element trait), its measured order, and event location
//! against a closed-form onset time.
use crate::common;

use common::*;
use faer::Mat;
use rotorfault::fault::{Functional, Looseness, LoosenessModel, SwitchingElement};
use rotorfault::model::{Model, NodeDof};
use rotorfault::solve::implicit::{simulate_implicit, NonlinearSystem};
use rotorfault::solve::speed::SpeedProfile;
use rotorfault::solve::{
    initial_state, simulate, ImplicitOptions, Initial, Method, RunOptions, StepEvent, StepOptions,
    Trajectory,
};

fn seed(kb1: f64, cb1: f64) -> Model {
    let mut case = seed_case();
    let s = &mut case.pedestal[0].support;
    s.kb1 = Some(kb1);
    s.cb1 = Some(cb1);
    Model::from_case(&case).unwrap()
}

/// `revs` revolutions at 1680 r/min from the static equilibrium, `spr` samples per revolution,
/// recording the pedestal and node 26 (y, z).
fn run(model: &Model, method: Method, revs: usize, spr: usize) -> (Trajectory, f64) {
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / spr as f64),
            ..Default::default()
        },
        n_samples: revs * spr,
        record: vec![
            model.pedestals[0].dof,
            model.dof(26, NodeDof::Y),
            model.dof(26, NodeDof::Z),
        ],
        ..Default::default()
    };
    (
        simulate(&sys, method, &Initial::Equilibrium, &opts).unwrap(),
        period,
    )
}

/// Largest difference of the once-per-revolution points of node 26, relative to the orbit
/// size (peak-to-peak of y and z of the exact run).
fn poincare_error(a: &Trajectory, b: &Trajectory, spr: usize) -> f64 {
    let size = (1..3)
        .map(|i| {
            let (lo, hi) = a.disp[i]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            hi - lo
        })
        .fold(0.0, f64::max);
    let mut err = 0.0f64;
    for i in 1..3 {
        for k in (spr - 1..a.t.len()).step_by(spr) {
            err = err.max((a.disp[i][k] - b.disp[i][k]).abs());
        }
    }
    err / size
}

fn implicit(rtol: f64, atol: f64) -> Method {
    Method::Implicit(ImplicitOptions {
        rtol,
        atol,
        h_max: None,
    })
}

/// λ = 4, 1680 r/min (P1 with switching): the Poincaré points of the implicit run approach the
/// exact ones as the tolerance shrinks, within 1e-6 of the orbit size at tight tolerance.
#[test]
fn implicit_matches_exact_on_p1_looseness() {
    let model = seed(2e4, 125.0);
    let (spr, revs) = (16, 40);
    let (exact, _) = run(&model, Method::Exact, revs, spr);
    assert!(exact.switches > 20, "switching case ({})", exact.switches);
    let tols = [1e-5, 1e-6, 1e-7, 1e-8];
    let errs: Vec<f64> = tols
        .iter()
        .map(|&tol| {
            let (tr, _) = run(&model, implicit(tol, tol * 1e-4), revs, spr);
            assert_eq!(tr.switches, exact.switches, "same switches at tol {tol}");
            poincare_error(&exact, &tr, spr)
        })
        .collect();
    let slopes: Vec<f64> = (1..errs.len())
        .map(|i| (errs[i - 1] / errs[i]).log10())
        .collect();
    eprintln!(
        "measured: implicit_vs_exact implicit vs exact, P1 λ=4: tol {tols:?} → errors {errs:?}, decades per decade {slopes:?}"
    );
    // Measured (2026-12-15): 1.1e-4, 6.5e-6, 3.3e-7, 2.6e-9 of the orbit size.
    assert!(errs[2] < 1e-6 && errs[3] < 1e-8, "{errs:?}");
    assert!(slopes.iter().all(|&s| s > 0.5), "{slopes:?}");
}

/// Fixed steps (tolerance loose, steps pinned to h_max): on a smooth, non-stiff 2-DOF forced
/// oscillator the error against the exact (modal closed-form) propagator falls as h⁵.
#[test]
fn implicit_is_fifth_order_on_fixed_steps() {
    let m = Mat::from_fn(2, 2, |i, j| if i == j { [1.0, 2.0][i] } else { 0.0 });
    let k = Mat::from_fn(2, 2, |i, j| [[400.0, -100.0], [-100.0, 300.0]][i][j]);
    let d = Mat::from_fn(2, 2, |i, j| {
        0.01 * k[(i, j)] + if i == j { 0.1 } else { 0.0 }
    });
    let omega = 10.0;
    let sys = rotorfault::solve::PiecewiseSystem {
        m,
        d,
        k,
        laws: vec![],
        omega,
        f_harmonic: vec![faer::c64::new(1.0, 0.5), faer::c64::new(0.0, 0.0)],
        f_const: vec![0.3, 0.0],
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 8.0),
            ..Default::default()
        },
        n_samples: 8 * 5,
        record: vec![0, 1],
        ..Default::default()
    };
    let exact = simulate(&sys, Method::Exact, &Initial::Zero, &opts).unwrap();
    let scale = exact.disp[0].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let errs: Vec<f64> = [8.0, 16.0, 32.0]
        .iter()
        .map(|&steps| {
            let m = Method::Implicit(ImplicitOptions {
                rtol: 0.5,
                atol: 1.0,
                h_max: Some(period / steps),
            });
            let tr = simulate(&sys, m, &Initial::Zero, &opts).unwrap();
            let mut e = 0.0f64;
            for i in 0..2 {
                for k in 0..tr.t.len() {
                    e = e.max((tr.disp[i][k] - exact.disp[i][k]).abs());
                }
            }
            e / scale
        })
        .collect();
    let o1 = (errs[0] / errs[1]).log2();
    let o2 = (errs[1] / errs[2]).log2();
    eprintln!(
        "measured: implicit_vs_exact fixed-step relative errors {errs:?}: orders {o1:.2}, {o2:.2}"
    );
    // Radau IIA is of order 5; measured 4.90, 5.03.
    assert!(o1 > 4.5 && o2 > 4.5, "orders {o1}, {o2} from {errs:?}");
}

/// A mass released at height H above a stop under a constant force F: contact at
/// t* = √(2 H m / F), located to 1e-10 s; and an undamped oscillator u = A cos ωt reaching a
/// threshold τ at t* = acos(τ/A)/ω.
#[test]
fn events_are_located_at_the_closed_form_onset() {
    let onset = |k: f64, f: f64, u0: f64, tau: f64| -> f64 {
        let law = Looseness {
            model: LoosenessModel::Simplified,
            kb: 1e7,
            cb: 0.0,
            kb1: 0.0,
            cb1: 0.0,
            kb2: 0.0,
            cb2: 0.0,
            clearance: f64::INFINITY,
        }
        .law("stop", Functional::dof(0));
        let mut law = law;
        law.thresholds = vec![tau];
        let sys = NonlinearSystem {
            m: Mat::from_fn(1, 1, |_, _| 2.0),
            c: Mat::zeros(1, 1),
            k: Mat::from_fn(1, 1, |_, _| k),
            gyro: None,
            speed: SpeedProfile::constant(0.0),
            unbalances: vec![],
            harmonic: None,
            f_const: vec![f],
            elements: vec![std::sync::Arc::new(SwitchingElement::new(law))],
        };
        let io = ImplicitOptions {
            rtol: 1e-10,
            atol: 1e-14,
            h_max: Some(0.05),
        };
        let step = StepOptions {
            dt: Some(0.01),
            ..Default::default()
        };
        let mut st =
            rotorfault::solve::implicit::ImplicitStepper::new(&sys, &io, &step, 0.0, &[u0, 0.0])
                .unwrap();
        loop {
            if let StepEvent::Switch { t, .. } = st.step().unwrap() {
                return t;
            }
        }
    };
    // Free fall: m = 2 kg, F = −19.62 N, H = 0.1 m.
    let t = onset(0.0, -19.62, 0.1, 0.0);
    let want = (2.0 * 0.1 * 2.0 / 19.62f64).sqrt();
    eprintln!(
        "measured: implicit_vs_exact free fall onset {t:.15} vs {want:.15}: {:e} s",
        (t - want).abs()
    );
    // Measured 3e-17 s.
    assert!((t - want).abs() < 1e-10);
    // Oscillator: k = 800 N/m, m = 2 kg (ω = 20 rad/s), A = 1e-3 m, τ = 0.3e-3 m.
    let t = onset(800.0, 0.0, 1e-3, 0.3e-3);
    let want = (0.3f64).acos() / 20.0;
    eprintln!(
        "measured: implicit_vs_exact oscillator onset {t:.15} vs {want:.15}: {:e} s",
        (t - want).abs()
    );
    assert!((t - want).abs() < 1e-10);
}

/// The initial state helper gives the same start to both engines (a guard on the comparison).
#[test]
fn same_start_for_both_engines() {
    let model = seed(2e4, 125.0);
    let sys = model.system(100.0);
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let ns = NonlinearSystem::from_piecewise(&sys);
    assert_eq!(ns.n() * 2, x0.len());
    let (tr, _) = simulate_implicit(
        &ns,
        &ImplicitOptions::default(),
        &x0,
        &RunOptions {
            step: StepOptions {
                dt: Some(1e-4),
                ..Default::default()
            },
            n_samples: 3,
            record: vec![0],
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(tr.t.len(), 3);
}

/// λ = 2 (k_b1 = 200 N/m, c_b1 = 31.25 N·s/m), 1680 r/min, a chaotic case of the seed: over the
/// first revolutions, before e^{λt} amplifies the difference, the implicit run at tight
/// tolerance follows the exact one.
#[test]
fn implicit_follows_exact_over_the_first_revolutions_of_a_chaotic_case() {
    let model = seed(200.0, 31.25);
    let (spr, revs) = (16, 10);
    let (exact, _) = run(&model, Method::Exact, revs, spr);
    let (tr, _) = run(&model, implicit(1e-8, 1e-12), revs, spr);
    let err = poincare_error(&exact, &tr, spr);
    eprintln!(
        "measured: implicit_vs_exact λ=2, first {revs} revs: Poincaré difference {err:e} of the orbit size, switches {} / {}",
        exact.switches, tr.switches
    );
    assert_eq!(exact.switches, tr.switches);
    assert!(err < 1e-6, "{err}");
}

/// `(verdict, λ per rev, its uncertainty)` of a default `run_point` at 1680 r/min.
fn point(model: &Model, method: Method) -> (String, f64, f64) {
    point_from(model, method, 0.0)
}

/// [`point`] from the static equilibrium with its displacements scaled by `1 + eps`.
fn point_from(model: &Model, method: Method, eps: f64) -> (String, f64, f64) {
    let mut spec = rotorfault::run::RunSpec::new(1680.0);
    spec.method = method;
    if eps != 0.0 {
        let sys = model.system(1680.0 * std::f64::consts::PI / 30.0);
        let x0 = rotorfault::solve::initial_state(&sys, &Initial::Equilibrium).unwrap();
        let n = sys.n();
        spec.initial = Initial::Given {
            u: x0[..n].iter().map(|x| x * (1.0 + eps)).collect(),
            v: x0[n..].to_vec(),
        };
    }
    let r = rotorfault::run::run_point(model, &spec).unwrap();
    let l = r.lyapunov.expect("a Lyapunov exponent");
    assert!(
        !r.warnings.iter().any(|w| w.contains("Lyapunov")),
        "{:?}",
        r.warnings
    );
    (
        r.classification.verdict.to_string(),
        l.per_rev,
        l.uncertainty_per_rev,
    )
}

/// The whole run (500 + 1200 revolutions, the last 400 averaged): the implicit integrator's
/// Lyapunov exponent (discrete tangent of the Radau step, saltation at switches) and verdict
/// against the exact propagator's, on the chaotic λ = 2 and the P1 λ = 4 cases of the seed.
#[test]
fn implicit_lyapunov_and_verdict_match_exact_on_the_seed() {
    let io = Method::Implicit(ImplicitOptions::default());
    let chaotic = seed(200.0, 31.25);
    // The exponent of one chaotic trajectory over 400 revolutions varies from trajectory to
    // trajectory by more than its own averaging uncertainty (exact, sessions 8–10: 1.1606,
    // 1.0968, 1.0790, 1.0351 ± 0.03–0.05 as round-off changed the trajectory): the implicit
    // exponent is compared with the exact ensemble of four starts 1e-12…1e-10 apart.
    let exact: Vec<(String, f64, f64)> = [0.0, 1e-12, -1e-12, 1e-10]
        .iter()
        .map(|&e| point_from(&chaotic, Method::Exact, e))
        .collect();
    let (vi, li, si) = point(&chaotic, io);
    let ne = exact.len() as f64;
    let le = exact.iter().map(|e| e.1).sum::<f64>() / ne;
    let spread = (exact.iter().map(|e| (e.1 - le).powi(2)).sum::<f64>() / (ne - 1.0)).sqrt();
    let se = exact.iter().map(|e| e.2).fold(0.0, f64::max);
    let sigma = spread.max(se).hypot(si);
    eprintln!(
        "measured: implicit_vs_exact λ=2: exact {:?} (mean {le:.4}, spread {spread:.4}), implicit {vi} {li:.4} ± {si:.4} per rev",
        exact.iter().map(|e| format!("{} {:.4} ± {:.4}", e.0, e.1, e.2)).collect::<Vec<_>>()
    );
    assert!(exact.iter().all(|e| e.0 == "chaotic"), "{exact:?}");
    assert_eq!(vi.as_str(), "chaotic");
    assert!((le - li).abs() < 3.0 * sigma, "{le} vs {li} (σ {sigma})");
    let p1 = seed(2e4, 125.0);
    let (ve, le, se) = point(&p1, Method::Exact);
    let (vi, li, si) = point(&p1, io);
    eprintln!("measured: implicit_vs_exact λ=4: exact {ve} {le:.5} ± {se:.5}, implicit {vi} {li:.5} ± {si:.5} per rev");
    assert_eq!((ve.as_str(), vi.as_str()), ("P1", "P1"));
    // Measured: exact −0.25564 ± 0.0095, implicit −0.25527 ± 0.0096 (3.7e-4 apart: a periodic
    // orbit's exponent is a property of the orbit, both runs sit on the same one).
    assert!((le - li).abs() < 1.5e-3, "{le} vs {li}");
}
