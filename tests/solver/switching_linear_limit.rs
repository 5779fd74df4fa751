//! Issue 10: the seed rig without gravity and the linear limit of the looseness law
//! (`k_b1 = k_b`, `c_b1 = c_b`): runs that start at rest on the kink or in a linear system
//! with two identical regimes. Oracles: the harmonic response solved here from the assembled
//! matrices, and the eigenvalues of the first-order state matrix formed here.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::{
    simulate_exact_with_lyapunov, ExactPropagator, Initial, LyapunovOptions, RunOptions,
    StepOptions,
};
use std::f64::consts::PI;

fn model(sets: &[&str]) -> Model {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml");
    Model::from_case(&load_case(path.as_ref(), &sets).unwrap()).unwrap()
}

const LINEAR: [&str; 3] = [
    "gravity.enabled=false",
    "pedestal[0].support.kb1=2e8",
    "pedestal[0].support.cb1=200",
];

fn short(speed: f64, initial: Initial) -> RunSpec {
    let mut s = RunSpec::new(speed);
    s.revs = 120;
    s.transient = 100;
    s.lyapunov_revs = 100;
    s.initial = initial;
    s
}

/// `simulate cases/ma2013.toml --set gravity.enabled=false`: the default start (static
/// equilibrium at rest, on the kink y_p = 0) runs, with its Lyapunov exponent.
#[test]
fn gravity_off_default_start_runs() {
    let m = model(&["gravity.enabled=false"]);
    let r = run_point(&m, &short(1680.0, Initial::Equilibrium)).unwrap();
    let l = r
        .lyapunov
        .expect("the exponent passes the continuous-force grazings");
    assert!(l.per_rev.is_finite());
    assert!(r.lyapunov_undefined.is_none());
    assert_eq!(r.sliding_s, 0.0);
}

/// The linear limit from rest (zero and equilibrium) runs: identical regimes never switch.
#[test]
fn identical_regimes_never_chatter() {
    let m = model(&LINEAR);
    for init in [Initial::Zero, Initial::Equilibrium] {
        let r = run_point(&m, &short(1680.0, init.clone())).unwrap();
        assert_eq!(r.switches, 0, "{init:?}");
    }
}

/// The linear limit from rest equals the linear unbalance response after the transient, and
/// its Lyapunov exponent is the largest real part of the eigenvalues.
#[test]
fn linear_limit_is_the_linear_response() {
    let m = model(&LINEAR);
    let omega = 1680.0 * PI / 30.0;
    let sys = m.system(omega);
    let n = sys.n();
    let p = m.pedestals[0].dof;
    // The linear system: the law's contact regime added by hand (k_b, c_b on the pedestal DOF).
    let mut k = sys.k.clone();
    let mut d = sys.d.clone();
    k[(p, p)] += 2e8;
    d[(p, p)] += 200.0;
    let z = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(k[(i, j)] - omega * omega * sys.m[(i, j)], omega * d[(i, j)])
    });
    let rhs = Mat::<c64>::from_fn(n, 1, |i, _| sys.f_harmonic[i]);
    let u = z.partial_piv_lu().solve(&rhs);
    let period = 2.0 * PI / omega;
    let spr = 64;
    // Long enough for the perturbation to align with the slowest mode: the two slowest
    // decay rates (-6.68 and -7.02 /s) differ by only 0.34 /s.
    let revs = 800;
    let rec = [m.dof(26, NodeDof::Y), m.dof(26, NodeDof::Z), p];
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / spr as f64),
            ..Default::default()
        },
        n_samples: 10 * spr,
        discard_samples: revs * spr,
        record: rec.to_vec(),
        ..Default::default()
    };
    let prop = ExactPropagator::new(&sys, &opts.step).unwrap();
    let lopts = LyapunovOptions {
        renormalise_every: spr,
        discard_intervals: 400,
        intervals: 400,
    };
    let (tr, l) = simulate_exact_with_lyapunov(&prop, &sys, &Initial::Zero, &opts, &lopts).unwrap();
    let mut err = 0.0f64;
    let mut amp = 0.0f64;
    for (i, &dof) in rec.iter().enumerate() {
        for (kk, &t) in tr.t.iter().enumerate() {
            let want = (u[(dof, 0)] * c64::new((omega * t).cos(), (omega * t).sin())).re;
            err = err.max((tr.disp[i][kk] - want).abs());
            amp = amp.max(u[(dof, 0)].norm());
        }
    }
    println!(
        "measured: switching_linear_limit linear limit: max error {err:.3e} of amplitude {amp:.3e}"
    );
    // Measured 1.0e-11 relative after 800 revolutions (the transient is e^{-6.99·28.6 s} ≈ 1e-87).
    assert!(err < 1e-9 * amp, "{err:e} vs {amp:e}");
    // Eigenvalues of A = [[0, I], [−M⁻¹K, −M⁻¹D]], formed here through its inverse
    // A⁻¹ = [[−K⁻¹D, −K⁻¹M], [I, 0]]: the slow modes are the largest eigenvalues of A⁻¹, so they
    // keep full relative accuracy (those of the raw A, whose entries span 1e12, do not).
    let lu = k.partial_piv_lu();
    let kd = lu.solve(&d);
    let km = lu.solve(&sys.m);
    let b = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => -kd[(i, j)],
        (true, false) => -km[(i, j - n)],
        (false, true) => f64::from(i - n == j),
        (false, false) => 0.0,
    });
    let ev = b.eigenvalues().unwrap();
    let max_re = ev
        .iter()
        .map(|mu| (c64::new(1.0, 0.0) / mu).re)
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "measured: switching_linear_limit Lyapunov {:.6} /s, max Re λ {max_re:.6} /s",
        l.per_s
    );
    assert!(l.undefined.is_none());
    // Measured 0.27 % (−6.9722 vs −6.9910 /s: 400 averaged revolutions).
    assert!((l.per_s - max_re).abs() < 0.01 * max_re.abs());
}
