//! Energy and structure of the assembled matrices (issue 18), against closed forms that share
//! no code with the assembly: the kinetic energy of rigid-body motions (total mass ρAL plus the
//! discs and the pedestal, rotary inertia ρAL³/3 + ρIL), zero strain energy of rigid motions of
//! a free shaft, no gyroscopic force from a translation, non-negative dissipation, and the
//! Rayleigh matrix as α·(mass) + β·(shaft stiffness) on chosen motions (so swapping α and β
//! fails).
use crate::common;

use common::*;
use faer::Mat;
use rotorfault::model::{Model, NodeDof};
use std::f64::consts::PI;

/// `aᵀ M b`.
fn form(m: &Mat<f64>, a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            s += a[i] * m[(i, j)] * b[j];
        }
    }
    s
}

fn apply(m: &Mat<f64>, a: &[f64]) -> Vec<f64> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)] * a[j]).sum())
        .collect()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a.max(b.abs()))
}

fn max_entry(m: &Mat<f64>) -> f64 {
    let mut s: f64 = 0.0;
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            s = s.max(m[(i, j)].abs());
        }
    }
    s
}

/// A rigid motion of the shaft nodes: translation (ty, tz) plus small rotations
/// y = x·ay, z = x·az (slopes y' = θz, z' = −θy), pedestal DOFs left at `ped`.
fn rigid(model: &Model, ty: f64, tz: f64, ay: f64, az: f64, ped: f64) -> Vec<f64> {
    let mut r = vec![0.0; model.ndof];
    for p in &model.pedestals {
        r[p.dof] = ped;
    }
    for (i, &x) in model.node_x.iter().enumerate() {
        let n = i + 1;
        r[model.dof(n, NodeDof::Y)] = ty + ay * x;
        r[model.dof(n, NodeDof::Z)] = tz + az * x;
        r[model.dof(n, NodeDof::ThetaZ)] = ay;
        r[model.dof(n, NodeDof::ThetaY)] = -az;
    }
    r
}

#[test]
fn free_shaft_rigid_motions_have_exact_kinetic_and_zero_strain_energy() {
    // A free–free steel shaft, 0.6 m, d = 20 mm, 12 Euler–Bernoulli elements with rotary
    // inertia; no bearings.
    let (l, d, rho) = (0.6, 0.02, 7850.0);
    let mut case = empty_case();
    case.shaft = vec![row(l / 12.0, d, 12, false, true, true)];
    let model = Model::from_case(&case).unwrap();
    let area = PI * d * d / 4.0;
    let i_area = PI * d.powi(4) / 64.0;
    let mass = rho * area * l;
    // Translation: rᵀMr = m (measured error 1e-16 relative).
    for (ty, tz) in [(1.0, 0.0), (0.0, 1.0)] {
        let r = rigid(&model, ty, tz, 0.0, 0.0, 0.0);
        let e = form(&model.m, &r, &r);
        eprintln!(
            "measured: matrices_energy free shaft rᵀMr translation vs ρAL: {:.2e} relative",
            (e - mass).abs() / mass
        );
        // Measured 7.5e-16 (2026-12-15); 4x.
        assert!((e - mass).abs() < 3e-15 * mass, "{e} vs {mass}");
    }
    // Rotation about node 1: ∫ρA x² dx + ∫ρI dx = ρAL³/3 + ρIL.
    let j = rho * area * l.powi(3) / 3.0 + rho * i_area * l;
    for (ay, az) in [(1.0, 0.0), (0.0, 1.0)] {
        let r = rigid(&model, 0.0, 0.0, ay, az, 0.0);
        let e = form(&model.m, &r, &r);
        eprintln!(
            "measured: matrices_energy free shaft rᵀMr rotation vs ρAL³/3 + ρIL: {:.2e} relative",
            (e - j).abs() / j
        );
        // Measured 3.1e-16 (2026-12-15); ~3x.
        assert!((e - j).abs() < 1e-15 * j, "rotation: {e} vs {j}");
    }
    // Rigid motions strain nothing: K r = 0 (relative to K's entries), and K has exactly
    // these four zero eigenvalues, the rest positive.
    let kmax = max_entry(&model.k);
    for r in [
        rigid(&model, 1.0, 0.0, 0.0, 0.0, 0.0),
        rigid(&model, 0.0, 1.0, 0.0, 0.0, 0.0),
        rigid(&model, 0.0, 0.0, 1.0, 0.0, 0.0),
        rigid(&model, 0.0, 0.0, 0.0, 1.0, 0.0),
    ] {
        let kr = apply(&model.k, &r);
        eprintln!(
            "measured: matrices_energy free shaft |K r| of a rigid motion: {:.2e} of max K",
            max_abs(&kr) / kmax
        );
        // Measured 0 and 7.3e-17 of the largest entry (2026-12-15); 4x.
        assert!(max_abs(&kr) < 3e-16 * kmax, "K r = {}", max_abs(&kr));
    }
    let ev = model.k.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    let top = ev.iter().cloned().fold(0.0, f64::max);
    let zero = ev.iter().filter(|&&v| v.abs() < 1e-10 * top).count();
    assert_eq!(zero, 4, "{:?}", &ev[..6]);
    assert!(ev.iter().all(|&v| v > -1e-10 * top));
    // A translation carries no gyroscopic moment; G is skew, so Ω ẋᵀGẋ does no work.
    let gt = apply(&model.g, &rigid(&model, 1.0, 1.0, 0.0, 0.0, 0.0));
    assert!(max_abs(&gt) < 1e-14 * max_entry(&model.g).max(1e-300));
    for i in 0..model.ndof {
        for k in 0..model.ndof {
            assert!((model.g[(i, k)] + model.g[(k, i)]).abs() <= 1e-15 * max_entry(&model.g));
        }
    }
}

/// The seed rig's masses from its case file: shaft ρ·πd²/4·(2·7·0.0228 + 11·0.015) m, two
/// annular discs ρπ(D² − d²)w/4 (D = 75 mm, d = 10 mm, w = 25 mm), the 1.256 kg pedestal.
fn seed_masses() -> (f64, f64, f64) {
    let rho = 7850.0;
    let shaft = rho * PI * 0.01f64.powi(2) / 4.0 * (2.0 * 7.0 * 0.0228 + 11.0 * 0.015);
    let disc = rho * PI * (0.075f64.powi(2) - 0.01f64.powi(2)) / 4.0 * 0.025;
    (shaft, disc, 1.256)
}

/// `rᵀ(βM + αK)r`: the Rayleigh energy with the coefficients swapped.
fn swapped_of(model: &Model, r: &[f64], a: f64, b: f64) -> f64 {
    b * form(&model.m, r, r) + a * form(&model.k, r, r)
}

#[test]
fn seed_rig_mass_damping_and_gyroscopic_energies() {
    let model = Model::from_case(&seed_case()).unwrap();
    let (shaft, disc, ped) = seed_masses();
    let rotor = shaft + 2.0 * disc;
    // Kinetic energy of translations: y moves the pedestal too (its only DOF), z does not.
    let ry = rigid(&model, 1.0, 0.0, 0.0, 0.0, 1.0);
    let rz = rigid(&model, 0.0, 1.0, 0.0, 0.0, 0.0);
    let (ey, ez) = (form(&model.m, &ry, &ry), form(&model.m, &rz, &rz));
    eprintln!(
        "measured: matrices_energy seed rig rᵀMr vs case masses: y {:.2e}, z {:.2e} relative",
        (ey - (rotor + ped)).abs() / ey,
        (ez - rotor).abs() / ez
    );
    // Measured 5.5e-16 and 6.7e-16 (2026-12-15); 3x.
    assert!(
        (ey - (rotor + ped)).abs() < 2e-15 * ey,
        "{ey} vs {}",
        rotor + ped
    );
    assert!((ez - rotor).abs() < 2e-15 * ez, "{ez} vs {rotor}");
    // Rayleigh damping C₁ = α M_rotor + β K_shaft, tested on motions with known energies:
    // a rotor translation (no shaft strain) and a sine deflection vanishing at both bearings
    // and the pedestal (no bearing energy), so rᵀKr is the shaft's strain energy alone.
    let (a, b) = (model.rayleigh.alpha, model.rayleigh.beta);
    assert!(a > 0.0 && b > 0.0);
    let rt = rigid(&model, 1.0, 0.0, 0.0, 0.0, 0.0);
    let et = form(&model.c_rayleigh, &rt, &rt);
    assert!(
        (et - a * rotor).abs() < 2.5e-12 * et,
        "{et} vs α·m = {}",
        a * rotor
    );
    let len = *model.node_x.last().unwrap();
    let mut rs = vec![0.0; model.ndof];
    for (i, &x) in model.node_x.iter().enumerate() {
        rs[model.dof(i + 1, NodeDof::Y)] = (PI * x / len).sin();
        rs[model.dof(i + 1, NodeDof::ThetaZ)] = PI / len * (PI * x / len).cos();
    }
    let want = a * form(&model.m, &rs, &rs) + b * form(&model.k, &rs, &rs);
    let got = form(&model.c_rayleigh, &rs, &rs);
    eprintln!(
        "measured: matrices_energy seed rig Rayleigh energy: translation {:.2e}, sine {:.2e} \
         relative; swapped α, β off by {:.2e}",
        (et - a * rotor).abs() / et,
        (got - want).abs() / want,
        (swapped_of(&model, &rs, a, b) - want).abs() / want
    );
    // Measured 7.2e-13 (translation 8.8e-13; 2026-12-15); ~3x. Swapped: 2.4e4.
    assert!((got - want).abs() < 2.5e-12 * want, "{got} vs {want}");
    // Swapped coefficients would give a different number by far (guard that the two terms
    // are of different size on this motion, so the check above can fail).
    let swapped = swapped_of(&model, &rs, a, b);
    assert!((swapped - want).abs() > 1e-3 * want);
    // Dissipation ẋᵀCẋ ≥ 0: the symmetric part of C₁ + C_b is positive semi-definite.
    let c = &model.c_rayleigh + &model.c_bearing;
    let mut sym = Mat::<f64>::zeros(model.ndof, model.ndof);
    for i in 0..model.ndof {
        for k in 0..model.ndof {
            sym[(i, k)] = 0.5 * (c[(i, k)] + c[(k, i)]);
        }
    }
    let ev = sym.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    let top = ev.iter().cloned().fold(0.0, f64::max);
    assert!(ev.iter().all(|&v| v > -1e-12 * top), "min {}", ev[0]);
    // No gyroscopic force from a translation of the rotor.
    let g = apply(&model.g, &rt);
    assert!(max_abs(&g) <= 1e-14 * max_entry(&model.g));
}
