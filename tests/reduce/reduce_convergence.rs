//! The Craig–Bampton reduction converges to the full seed rig as interior modes are added:
//! eigenvalues and receptances in every regime (against dense solves of the full physical model,
//! a computation sharing no code with the certificate's interior-modal evaluator), a P1
//! looseness run's Poincaré point, a chaotic run over its first revolutions and its Lyapunov
//! exponent.
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use rotorfault::linalg::{eigenvalues, ScaledStateSpace};
use rotorfault::model::{Model, NodeDof};
use rotorfault::reproduce::ma2013::{model_for, studies, Variant};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::reduce::{ReduceChoice, ReduceOptions, Reducer};
use rotorfault::solve::PiecewiseSystem;

/// A point of a seed study (`c1-lambda` etc.) with its model and speed.
fn point(study: &str, value: f64) -> (Model, f64) {
    let s = studies().into_iter().find(|s| s.id == study).unwrap();
    model_for(&s, value, &Variant::default()).unwrap()
}

fn record(model: &Model) -> Vec<usize> {
    vec![
        model.dof(26, NodeDof::Y),
        model.dof(26, NodeDof::Z),
        model.pedestals[0].dof,
    ]
}

/// Receptance matrix of `dofs` in regime `reg` by one dense complex LU of the whole system.
fn receptance(sys: &PiecewiseSystem, reg: &[usize], w: f64, dofs: &[usize]) -> Mat<c64> {
    let (d, k, _) = sys.regime_matrices(reg);
    let n = sys.n();
    let z = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(k[(i, j)] - w * w * sys.m[(i, j)], w * d[(i, j)])
    });
    let rhs = Mat::<c64>::from_fn(n, dofs.len(), |i, j| {
        if i == dofs[j] {
            c64::new(1.0, 0.0)
        } else {
            c64::new(0.0, 0.0)
        }
    });
    let x = z.full_piv_lu().solve(&rhs);
    Mat::<c64>::from_fn(dofs.len(), dofs.len(), |i, j| x[(dofs[i], j)])
}

/// Largest receptance error over harmonics 0…128 of Ω and every regime, relative to the
/// largest receptance at that frequency.
fn receptance_error(
    full: &PiecewiseSystem,
    red: &PiecewiseSystem,
    rec: &[usize],
    rrec: &[usize],
) -> f64 {
    let mut worst = 0.0f64;
    for reg in full.regime_combinations() {
        for h in 1..=128 {
            let w = h as f64 * full.omega;
            let hf = receptance(full, &reg, w, rec);
            let hr = receptance(red, &reg, w, rrec);
            let (mut num, mut den) = (0.0f64, 0.0f64);
            for i in 0..rec.len() {
                for j in 0..rec.len() {
                    num = num.max((hr[(i, j)] - hf[(i, j)]).norm());
                    den = den.max(hf[(i, j)].norm());
                }
            }
            worst = worst.max(num / den);
        }
    }
    worst
}

/// Largest relative error of the 12 lowest eigenvalues (by modulus) in every regime.
fn eigen_error(full: &PiecewiseSystem, red: &PiecewiseSystem) -> f64 {
    let lowest = |s: &PiecewiseSystem, reg: &[usize]| {
        let (d, k, _) = s.regime_matrices(reg);
        let mut e = eigenvalues(&ScaledStateSpace::new(&s.m, &d, &k).unwrap().a).unwrap();
        e.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(a.im.total_cmp(&b.im)));
        e
    };
    let mut worst = 0.0f64;
    for reg in full.regime_combinations() {
        let ef = lowest(full, &reg);
        let er = lowest(red, &reg);
        for f in ef.iter().take(12) {
            let near = er
                .iter()
                .map(|r| (r - f).norm())
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(near / f.norm());
        }
    }
    worst
}

#[test]
fn eigenvalues_and_receptances_converge_in_every_regime() {
    // Condition 1, λ = 4 with the clearance δ1 (three regimes: base contact, bolts, above δ1).
    let (model, speed) = point("c1-lambda-clearance", 3.0);
    let full = model.system(speed * std::f64::consts::PI / 30.0);
    assert_eq!(full.regime_combinations().len(), 3);
    let rec = record(&model);
    let reducer = Reducer::new(&full, &rec, 256).unwrap();
    let mut seen = Vec::new();
    for m in [4, 8, 16, 32, 64, 99] {
        let r = reducer.reduce(m).unwrap();
        let rrec: Vec<usize> = rec.iter().map(|&d| r.coordinate(d).unwrap()).collect();
        let eig = eigen_error(&full, &r.system);
        let rcp = receptance_error(&full, &r.system, &rec, &rrec);
        seen.push((m, eig, rcp, r.certificate.receptance));
    }
    // Measured (m: eigenvalues, dense receptances, certificate):
    //   4: 6.6e-3, 2.0e-2, 2.2e-2;   8: 3.6e-5, 8.2e-5, 9.6e-5;   16: 4.3e-6, 6.10e-7, 6.10e-7;
    //   32: 3.7e-6, 4.6e-7, 4.6e-7;  64: 4.5e-7, 3.6e-8, 3.6e-8;  99: 5.5e-10, 2.7e-11, 2.9e-9.
    let fmt = format!("{seen:?}");
    eprintln!("measured: reduce_convergence (modes, eigenvalues, receptances, certificate) {fmt}");
    for w in seen.windows(2) {
        // Adding modes does not make the model worse (1.5: slack for a plateau).
        assert!(w[1].1 <= 1.5 * w[0].1 && w[1].2 <= 1.5 * w[0].2, "{fmt}");
    }
    for &(_, _, rcp, cert) in &seen {
        // The certificate (interior-modal Schur complement on the kΩ/2 grid) bounds the error
        // measured by dense solves of both whole systems on the harmonics: they agree to
        // 6 digits where the reduction error is above the evaluator's 3e-9 floor.
        assert!(rcp <= 1.01 * cert + 1e-10, "{fmt}");
    }
    assert!(seen[2].1 < 1.3e-5 && seen[2].2 < 1.8e-6, "{fmt}");
    assert!(seen[5].1 < 1.7e-9 && seen[5].2 < 1e-10, "{fmt}");
}

fn short(speed: f64, choice: ReduceChoice) -> RunSpec {
    let mut s = RunSpec::new(speed);
    s.revs = 16;
    s.transient = 300;
    s.lyapunov = false;
    s.floquet = false;
    s.reduce = ReduceOptions {
        choice,
        ..Default::default()
    };
    s
}

/// Relative distance of the last Poincaré points.
fn poincare_error(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let (p, q) = (a.last().unwrap(), b.last().unwrap());
    (p[0] - q[0]).hypot(p[1] - q[1]) / q[0].hypot(q[1])
}

#[test]
fn p1_looseness_run_converges() {
    // Condition 1, λ = 4 at 1680 r/min: P1 with 8 switches per revolution.
    let (model, speed) = point("c1-lambda", 4.0);
    let full = run_point(&model, &short(speed, ReduceChoice::Off)).unwrap();
    assert_eq!(full.classification.verdict.to_string(), "P1");
    let mut errs = Vec::new();
    for m in [4, 8, 16] {
        let r = run_point(&model, &short(speed, ReduceChoice::Modes(m))).unwrap();
        errs.push((
            m,
            poincare_error(&r.poincare, &full.poincare),
            r.model.certified_error,
        ));
    }
    let auto = run_point(&model, &short(speed, ReduceChoice::Auto)).unwrap();
    let e_auto = poincare_error(&auto.poincare, &full.poincare);
    eprintln!("measured: reduce_convergence P1 Poincaré errors {errs:?}, auto {e_auto:.2e}");
    // Measured: 4 modes 1.1e-3, 8 modes 2.0e-5, 16 modes 2.4e-7; auto (14 modes, certificate
    // 6.4e-7) 2.1e-7.
    assert!(errs[0].1 > errs[1].1 && errs[1].1 > errs[2].1, "{errs:?}");
    assert!(errs[2].1 < 1e-6, "{errs:?}");
    assert!(e_auto < 3.0 * 2.1e-7, "auto {e_auto:e}, {errs:?}");
    assert_eq!(auto.classification.verdict, full.classification.verdict);
    assert_eq!(auto.switches, full.switches);
}

#[test]
fn chaotic_run_agrees_over_its_first_revolutions_and_in_its_lyapunov_exponent() {
    // Condition 1, λ = 2: chaotic (the seed's Table 4).
    let (model, speed) = point("c1-lambda", 2.0);
    let mut spec = RunSpec::new(speed);
    spec.transient = 0;
    spec.revs = 20;
    spec.lyapunov = false;
    spec.floquet = false;
    spec.reduce.choice = ReduceChoice::Off;
    let full = run_point(&model, &spec).unwrap();
    spec.reduce.choice = ReduceChoice::Auto;
    let red = run_point(&model, &spec).unwrap();
    let cert = red.model.certified_error;
    assert!(cert > 0.0 && cert < 1e-6, "{:?}", red.model);
    // Pedestal displacement over the first 20 revolutions, relative to its range.
    let (yf, yr) = (full.yp.as_ref().unwrap(), red.yp.as_ref().unwrap());
    let range =
        yf.iter().cloned().fold(f64::MIN, f64::max) - yf.iter().cloned().fold(f64::MAX, f64::min);
    let spr = spec.samples_per_rev;
    let err_at = |rev: usize| {
        (0..rev * spr)
            .map(|k| (yf[k] - yr[k]).abs())
            .fold(0.0, f64::max)
            / range
    };
    // Measured (relative to the pedestal's range): 4e-12 over the first 2 revolutions (before
    // the first contact), 2.1e-7 over 4 (certificate 6.5e-7), then growing about e^1.8 per
    // revolution (1.3e-6 over 5, 8.9e-4 over 12): the chaos amplifies any difference.
    eprintln!(
        "measured: reduce_convergence chaotic run, error over 2, 4, 5, 12 rev: {:.2e} {:.2e} \
         {:.2e} {:.2e}",
        err_at(2),
        err_at(4),
        err_at(5),
        err_at(12)
    );
    assert!(err_at(4) < 6.5e-7, "{:e}", err_at(4));
    assert!(err_at(12) > 10.0 * err_at(4), "{:e}", err_at(12));

    // The Lyapunov exponent over the whole default run: both estimates agree within their
    // stated uncertainties.
    let mut spec = RunSpec::new(speed);
    spec.floquet = false;
    spec.reduce.choice = ReduceChoice::Off;
    let lf = run_point(&model, &spec).unwrap().lyapunov.unwrap();
    spec.reduce.choice = ReduceChoice::Auto;
    let rr = run_point(&model, &spec).unwrap();
    let lr = rr.lyapunov.unwrap();
    // Measured: full 1.185 ± 0.060 per rev, reduced (24 coordinates) 1.161 ± 0.049: they differ
    // by 0.31 of the combined standard error.
    assert_eq!(rr.model.kind, rotorfault::solve::reduce::ModelKind::Reduced);
    let tol = 3.0 * lf.uncertainty_per_rev.hypot(lr.uncertainty_per_rev);
    eprintln!(
        "measured: reduce_convergence Lyapunov full {:.4} ± {:.4}, reduced {:.4} ± {:.4} per rev",
        lf.per_rev, lf.uncertainty_per_rev, lr.per_rev, lr.uncertainty_per_rev
    );
    assert!(lf.per_rev > 0.0 && lr.per_rev > 0.0, "{lf:?} {lr:?}");
    assert!((lf.per_rev - lr.per_rev).abs() <= tol, "{lf:?} {lr:?}");
}
