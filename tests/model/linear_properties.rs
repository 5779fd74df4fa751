//! Structural properties of the assembled matrices and invariance of the results.
use crate::common;

use common::*;
use rotorfault::linear::modal;
use rotorfault::model::{LinearSupport, Model};

fn sym_err(a: &faer::Mat<f64>, sign: f64) -> f64 {
    let mut e: f64 = 0.0;
    let mut s: f64 = 0.0;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            e = e.max((a[(i, j)] - sign * a[(j, i)]).abs());
            s = s.max(a[(i, j)].abs());
        }
    }
    e / s
}

#[test]
fn seed_matrices_symmetric_definite_and_gyroscopic_skew() {
    let model = Model::from_case(&seed_case()).unwrap();
    assert!(sym_err(&model.m, 1.0) < 1e-15);
    assert!(sym_err(&model.k, 1.0) < 1e-15);
    assert!(sym_err(&model.c_rayleigh, 1.0) < 1e-15);
    assert!(sym_err(&model.g, -1.0) < 1e-15);
    // M positive definite (Cholesky succeeds), K positive semi-definite (eigenvalues ≥ 0).
    assert!(model.m.llt(faer::Side::Lower).is_ok());
    let (_, k) = model.linear_matrices(0.0, LinearSupport::Contact);
    let ev = k.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    let max = ev.iter().cloned().fold(0.0, f64::max);
    assert!(
        ev.iter().all(|&l| l > -1e-12 * max),
        "negative stiffness eigenvalue"
    );
}

#[test]
fn frequencies_independent_of_row_splitting() {
    let mut one = pinned_beam(0.6, 0.02, 12, true, true);
    one.shaft[0].gyroscopic = true;
    let mut many = one.clone();
    many.shaft = (0..12)
        .map(|_| {
            let mut r = one.shaft[0].clone();
            r.n = 1;
            r
        })
        .collect();
    let f = |c| -> Vec<f64> {
        modal(&Model::from_case(c).unwrap(), 300.0, LinearSupport::Contact)
            .unwrap()
            .modes
            .iter()
            .take(8)
            .map(|m| m.frequency_hz)
            .collect()
    };
    let (a, b) = (f(&one), f(&many));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-10 * x, "{x} vs {y}");
    }
}

#[test]
fn mirrored_rotor_has_the_same_frequencies() {
    let mut case = seed_case();
    case.pedestal.clear();
    for b in &mut case.bearing {
        b.to = "ground".into();
    }
    let n = case.n_nodes();
    let mut mirror = case.clone();
    mirror.shaft.reverse();
    for d in &mut mirror.disc {
        d.node = n + 1 - d.node;
    }
    for b in &mut mirror.bearing {
        b.node = n + 1 - b.node;
    }
    let f = |c| -> Vec<f64> {
        modal(&Model::from_case(c).unwrap(), 600.0, LinearSupport::Contact)
            .unwrap()
            .modes
            .iter()
            .take(10)
            .map(|m| m.frequency_hz)
            .collect()
    };
    for (x, y) in f(&case).iter().zip(&f(&mirror)) {
        assert!((x - y).abs() < 1e-9 * x, "{x} vs {y}");
    }
}

#[test]
fn frequencies_converge_with_element_count() {
    // The seed rig with every element split in two: the first two bending pairs move < 0.1 %.
    let case = seed_case();
    let mut fine = case.clone();
    for r in &mut fine.shaft {
        r.n *= 2;
        r.length /= 2.0;
    }
    for d in &mut fine.disc {
        d.node = 2 * d.node - 1;
    }
    for b in &mut fine.bearing {
        b.node = 2 * b.node - 1;
    }
    for u in &mut fine.unbalance {
        u.node = 2 * u.node - 1;
    }
    let f = |c| -> Vec<f64> {
        modal(&Model::from_case(c).unwrap(), 176.0, LinearSupport::Contact)
            .unwrap()
            .modes
            .iter()
            .take(4)
            .map(|m| m.frequency_hz)
            .collect()
    };
    for (x, y) in f(&case).iter().zip(&f(&fine)) {
        assert!((x - y).abs() < 1e-3 * y, "{x} vs {y}");
    }
}
