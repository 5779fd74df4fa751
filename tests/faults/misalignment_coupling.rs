//! The misaligned coupling (src/fault/misalignment/): its forces against their closed forms,
//! and a run of cases/misalignment.toml against the linear 2X response of the same rotor.

use faer::{c64, Mat};
use rotorfault::fault::misalignment::MisalignmentElement;
use rotorfault::fault::{ForceElement, ForceInput, ForceOutput};
use rotorfault::linalg::solve_complex;
use rotorfault::model::{load_case, LinearSupport, Model, NodeDof};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::{ImplicitOptions, Method};
use std::f64::consts::PI;
use std::path::Path;

/// Forces `[f_y, f_z, f_θy, f_θz]` of `e` at angle `psi` with the hub at rest.
fn forces(e: &MisalignmentElement, psi: f64) -> [f64; 4] {
    let q = [0.0; 4];
    let x = ForceInput {
        t: 0.0,
        phi: psi,
        omega: 0.0,
        q: &q,
        qd: &q,
    };
    let (mut f, mut jq, mut jv) = ([0.0; 4], [0.0; 16], [0.0; 16]);
    e.eval(
        0,
        &x,
        &mut ForceOutput {
            f: &mut f,
            dfdq: &mut jq,
            dfdqd: &mut jv,
        },
    );
    f
}

/// Complex Fourier coefficient of order `o` of `f(ψ)` over one revolution (`x ≈ Re(X e^{ioψ})`
/// for `o > 0`, the mean for `o = 0`), 720 samples: exact for orders below 360.
fn coefficient(f: impl Fn(f64) -> f64, o: usize) -> c64 {
    let n = 720;
    let mut acc = c64::new(0.0, 0.0);
    for k in 0..n {
        let psi = 2.0 * PI * k as f64 / n as f64;
        let a = -(o as f64) * psi;
        acc += c64::new(a.cos(), a.sin()) * f(psi);
    }
    acc * (if o == 0 { 1.0 } else { 2.0 } / n as f64)
}

/// Parallel offset: mean `k_c δ/2 e(γ)` and a forward 2X of amplitude `k_c δ/2`, nothing else;
/// angular: the Cardan series `k_a α/2 (1 − r)` (mean), `k_a α/2 (1 − r²) r^{n−1}` at 2nX,
/// `r = tan²(α/2)`. Measured agreement 1e-15 relative (round-off); 1e-12.
#[test]
fn forces_match_their_closed_forms() {
    const TOL: f64 = 1e-12;
    let (kc, ka, delta, gamma) = (2e5, 500.0, 2e-4, 0.6);
    let par = MisalignmentElement::new("p".into(), 0, (kc, 0.0), (delta, 0.0, gamma));
    let a = kc * delta / 2.0;
    let m_y = coefficient(|p| forces(&par, p)[0], 0).re;
    let m_z = coefficient(|p| forces(&par, p)[1], 0).re;
    assert!((m_y - a * gamma.cos()).abs() < TOL * a && (m_z - a * gamma.sin()).abs() < TOL * a);
    let y2 = coefficient(|p| forces(&par, p)[0], 2);
    let z2 = coefficient(|p| forces(&par, p)[1], 2);
    // Forward: F_y = A cos(2ψ − γ), F_z = A sin(2ψ − γ).
    assert!(
        (y2 - c64::new(0.0, -gamma).exp() * a).norm() < TOL * a,
        "{y2:?}"
    );
    assert!((z2 - c64::new(0.0, -gamma).exp() * c64::new(0.0, -a)).norm() < TOL * a);
    for o in [1, 3, 4, 6] {
        assert!(
            coefficient(|p| forces(&par, p)[0], o).norm() < TOL * a,
            "order {o}"
        );
    }
    // Angular, a large angle so that 4X and 6X are measurable.
    let alpha = 8f64.to_radians();
    let ang = MisalignmentElement::new("a".into(), 0, (0.0, ka), (0.0, alpha, 0.0));
    let r = (alpha / 2.0).tan().powi(2);
    let m = ka * alpha / 2.0;
    // The moment conjugate to dy/dx is the force on θz (index 3).
    let mean = coefficient(|p| forces(&ang, p)[3], 0).re;
    assert!(
        (mean - m * (1.0 - r)).abs() < TOL * m,
        "{mean} vs {}",
        m * (1.0 - r)
    );
    for n in 1..=3 {
        let c = coefficient(|p| forces(&ang, p)[3], 2 * n).norm();
        let want = m * (1.0 - r * r) * r.powi(n as i32 - 1);
        eprintln!(
            "measured: misalignment_coupling angular {}X: {c:e} vs {want:e}",
            2 * n
        );
        assert!((c - want).abs() < TOL * m, "{}X: {c:e} vs {want:e}", 2 * n);
        assert!(coefficient(|p| forces(&ang, p)[3], 2 * n - 1).norm() < TOL * m);
    }
}

/// The Jacobian is the coupling's own stiffness: `−k_c`, `−k_a` on the diagonal, checked
/// against finite differences (exact: the force is affine in q).
#[test]
fn jacobian_is_the_coupling_stiffness() {
    let e = MisalignmentElement::new("c".into(), 0, (2e5, 500.0), (2e-4, 0.01, 0.3));
    let q0 = [1e-5, -2e-5, 3e-4, -1e-4];
    let qd = [0.0; 4];
    let f_at = |q: &[f64; 4]| {
        let x = ForceInput {
            t: 0.0,
            phi: 0.9,
            omega: 0.0,
            q,
            qd: &qd,
        };
        let (mut f, mut jq, mut jv) = ([0.0; 4], [0.0; 16], [0.0; 16]);
        e.eval(
            0,
            &x,
            &mut ForceOutput {
                f: &mut f,
                dfdq: &mut jq,
                dfdqd: &mut jv,
            },
        );
        (f, jq)
    };
    let (_, jq) = f_at(&q0);
    for j in 0..4 {
        let mut qp = q0;
        qp[j] += 1e-6;
        let (fp, _) = f_at(&qp);
        let (f0, _) = f_at(&q0);
        for i in 0..4 {
            let fd = (fp[i] - f0[i]) / 1e-6;
            assert!(
                (fd - jq[i * 4 + j]).abs() < 1e-6 * 2e5,
                "{i},{j}: {fd} vs {}",
                jq[i * 4 + j]
            );
        }
    }
}

/// A run of cases/misalignment.toml (no unbalance): the spectrum at the hub is the 2X line,
/// and its amplitude is the linear response of the rotor with the coupling's stiffness to the
/// closed-form 2X force and moment, solved here from the model's matrices at 2Ω. Measured
/// difference 1.6e-12 relative (the motion is linear, so the implicit stepper is exact up to
/// round-off, 2026-12-15); 5e-12. The static preload moves the mean only.
#[test]
fn a_run_shows_the_2x_line_of_the_linear_closed_form() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/misalignment.toml");
    let case = load_case(&path, &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let node = 6;
    let mut s = RunSpec::new(1500.0);
    s.transient = 100;
    s.revs = 40;
    s.samples_per_rev = 64;
    s.node = node;
    s.lyapunov = false;
    s.floquet = false;
    s.method = Method::Auto(ImplicitOptions {
        rtol: 1e-9,
        atol: 1e-13,
        h_max: None,
    });
    let r = run_point(&model, &s).unwrap();
    let amp = |x: &[f64], o: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate() {
            let a = o * 2.0 * PI * k as f64 / 64.0;
            re += v * a.cos();
            im -= v * a.sin();
        }
        2.0 * re.hypot(im) / x.len() as f64
    };
    let (y2, z2) = (amp(&r.y, 2.0), amp(&r.z, 2.0));
    for o in [1.0, 3.0, 4.0] {
        assert!(
            amp(&r.y, o) < 1e-3 * y2,
            "order {o}: {:e} vs 2X {y2:e}",
            amp(&r.y, o)
        );
    }
    // Linear response at 2Ω to F_y = A cos(2ψ), F_z = A sin(2ψ) and the tilt moment.
    let omega = 1500.0 * PI / 30.0;
    let w = 2.0 * omega;
    let (d, k) = model.linear_matrices(omega, LinearSupport::Contact);
    let f = &case.fault[0];
    let rotorfault::fault::FaultSpec::Misalignment(m) = f else {
        panic!()
    };
    let ka = m.angular_stiffness.unwrap();
    let alpha = m.angle_deg.to_radians();
    let rr = (alpha / 2.0).tan().powi(2);
    let (a_f, a_m) = (
        m.coupling_stiffness * m.offset / 2.0,
        ka * alpha / 2.0 * (1.0 - rr * rr),
    );
    let (iy, iz) = (model.dof(node, NodeDof::Y), model.dof(node, NodeDof::Z));
    let (ity, itz) = (
        model.dof(node, NodeDof::ThetaY),
        model.dof(node, NodeDof::ThetaZ),
    );
    let n = model.ndof;
    let mut a = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(k[(i, j)] - w * w * model.m[(i, j)], w * d[(i, j)])
    });
    a[(iy, iy)] += c64::new(m.coupling_stiffness, 0.0);
    a[(iz, iz)] += c64::new(m.coupling_stiffness, 0.0);
    a[(ity, ity)] += c64::new(ka, 0.0);
    a[(itz, itz)] += c64::new(ka, 0.0);
    let mut rhs = vec![c64::new(0.0, 0.0); n];
    rhs[iy] = c64::new(a_f, 0.0);
    rhs[iz] = c64::new(0.0, -a_f);
    // Moment conjugate to dz/dx = −θy is A_m sin(2ψ): on θy it is −A_m sin(2ψ).
    rhs[itz] = c64::new(a_m, 0.0);
    rhs[ity] = c64::new(0.0, a_m);
    let x = solve_complex(&a, &rhs).unwrap();
    let (ly, lz) = (x[iy].norm(), x[iz].norm());
    let (ey, ez) = ((y2 / ly - 1.0).abs(), (z2 / lz - 1.0).abs());
    eprintln!("measured: misalignment_coupling 2X run y {y2:e} z {z2:e}; linear y {ly:e} z {lz:e}; rel {ey:e} {ez:e}");
    assert!(ey < 5e-12 && ez < 5e-12, "{ey:e} {ez:e}");
}
