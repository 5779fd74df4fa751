//! The crack element alone: its loss matrix against the element matrices of
//! src/model/element.rs, its Jacobians against finite differences, its breathing criteria.

use rotorfault::fault::crack::{Breathing, BreathingLaw, CrackElement};
use rotorfault::fault::{ForceElement, ForceInput, ForceOutput};
use rotorfault::model::element::{plane_matrices, shaft_element, BeamSection};

fn section() -> BeamSection {
    BeamSection {
        length: 0.05,
        od: 0.02,
        id: 0.0,
        e: 2.07e11,
        g: 2.07e11 / 2.6,
        rho: 7850.0,
        nu: 0.3,
        shear: true,
        rotary_inertia: true,
        gyroscopic: true,
    }
}

fn crack(law: BreathingLaw, breathing: Breathing, dk: (f64, f64)) -> CrackElement {
    CrackElement::new(
        "test crack".into(),
        0,
        plane_matrices(&section()).k,
        dk,
        law,
        breathing,
        0.4,
    )
}

fn eval(e: &CrackElement, mode: usize, phi: f64, q: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let qd = [0.0; 8];
    let x = ForceInput {
        t: 0.0,
        phi,
        omega: 100.0,
        q,
        qd: &qd,
    };
    let (mut f, mut jq, mut jv) = (vec![0.0; 8], vec![0.0; 64], vec![0.0; 64]);
    e.eval(
        mode,
        &x,
        &mut ForceOutput {
            f: &mut f,
            dfdq: &mut jq,
            dfdqd: &mut jv,
        },
    );
    assert!(jv.iter().all(|&v| v == 0.0));
    (f, jq)
}

/// An isotropic loss (dk_ξ = dk_η) is the element's own 8×8 stiffness scaled, at any angle;
/// an anisotropic one rotates: at ψ = 0 the ξ-plane is the y-plane.
#[test]
fn loss_matrix_is_the_element_stiffness_in_the_crack_frame() {
    let k8 = shaft_element(&section()).k;
    let scale = k8[0][0].abs();
    let iso = crack(BreathingLaw::Mayes, Breathing::Angle, (0.3, 0.3));
    for phi in [0.0, 0.7, 2.0, -1.3] {
        let dk = iso.loss_matrix(phi);
        for i in 0..8 {
            for j in 0..8 {
                assert!((dk[i][j] - 0.3 * k8[i][j]).abs() < 1e-12 * scale);
            }
        }
    }
    let xi_only = crack(BreathingLaw::Mayes, Breathing::Angle, (0.3, 0.0));
    // ψ = φ + 0.4 = 0: e_ξ = e_y, so the loss is 0.3 × the y-plane part of the element.
    let dk = xi_only.loss_matrix(-0.4);
    let y_plane = [0, 3, 4, 7];
    for i in 0..8 {
        for j in 0..8 {
            let want = if y_plane.contains(&i) && y_plane.contains(&j) {
                0.3 * k8[i][j]
            } else {
                0.0
            };
            assert!((dk[i][j] - want).abs() < 1e-12 * scale, "{i},{j}");
        }
    }
    // ψ = π/2: e_ξ = e_z, the z-plane part.
    let dk = xi_only.loss_matrix(std::f64::consts::FRAC_PI_2 - 0.4);
    let z_plane = [1, 2, 5, 6];
    for i in 0..8 {
        for j in 0..8 {
            let want = if z_plane.contains(&i) && z_plane.contains(&j) {
                0.3 * k8[i][j]
            } else {
                0.0
            };
            assert!((dk[i][j] - want).abs() < 1e-12 * scale, "{i},{j}");
        }
    }
}

/// The force softens: a fully open isotropic crack plus the healthy element force `−K q` is
/// the force of the element with `EI(1 − dk)` (shear off, so `k₄ ∝ EI` exactly), in mode 1
/// of the hinge.
#[test]
fn the_open_crack_is_the_element_with_reduced_ei() {
    let mut sec = section();
    sec.shear = false;
    let k = shaft_element(&sec).k;
    let mut weak = sec;
    weak.e *= 0.7;
    let kw = shaft_element(&weak).k;
    let e = CrackElement::new(
        "c".into(),
        0,
        plane_matrices(&sec).k,
        (0.3, 0.3),
        BreathingLaw::Gasch,
        Breathing::Response,
        0.0,
    );
    let q = state();
    let (f, _) = eval(&e, 1, 0.8, &q);
    for i in 0..8 {
        let healthy: f64 = (0..8).map(|j| -k[i][j] * q[j]).sum();
        let want: f64 = (0..8).map(|j| -kw[i][j] * q[j]).sum();
        assert!(
            (healthy + f[i] - want).abs() < 1e-12 * k[0][0] * 1e-3,
            "{i}: {} vs {want}",
            healthy + f[i]
        );
    }
    // Shut: no force.
    let (f0, _) = eval(&e, 0, 0.8, &q);
    assert!(f0.iter().all(|&v| v == 0.0));
}

/// A bent state: slopes and deflections of a few 1e-4.
fn state() -> [f64; 8] {
    [1e-5, -2e-5, 3e-4, 5e-4, 4e-5, 1e-5, -2e-4, -6e-4]
}

/// Jacobians against central differences (step 1e-7 of each DOF's scale): measured relative
/// error ≤ 3.0e-9 (round-off of the differences; 2026-12-15); 1e-8.
#[test]
fn jacobians_match_finite_differences() {
    const TOL: f64 = 1e-8;
    let q0 = state();
    for (law, br) in [
        (BreathingLaw::Mayes, Breathing::Response),
        (BreathingLaw::Mayes, Breathing::Angle),
        (BreathingLaw::Gasch, Breathing::Response),
        (BreathingLaw::Gasch, Breathing::Angle),
    ] {
        let e = crack(law, br, (0.25, 0.05));
        for mode in 0..=usize::from(law == BreathingLaw::Gasch) {
            let (_, jq) = eval(&e, mode, 1.1, &q0);
            let jscale = jq.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let mut worst = 0.0f64;
            for j in 0..8 {
                let h = 1e-7 * q0[j].abs().max(1e-5);
                let mut qp = q0;
                let mut qm = q0;
                qp[j] += h;
                qm[j] -= h;
                let (fp, _) = eval(&e, mode, 1.1, &qp);
                let (fm, _) = eval(&e, mode, 1.1, &qm);
                for i in 0..8 {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    worst = worst.max((fd - jq[i * 8 + j]).abs() / jscale);
                }
            }
            eprintln!("{law:?} {br:?} mode {mode}: worst FD error {worst:e}");
            assert!(worst < TOL, "{law:?} {br:?} {mode}: {worst:e}");
        }
    }
}

/// Response breathing: the crack is open exactly when its mouth is on the stretched side of
/// the element's mean curvature. A shaft bowed towards +y (slope falling along x,
/// θz_B < θz_A) stretches its +y fibres: a crack with its mouth at +y (ψ = 0) opens, one at −y
/// (ψ = π) shuts; Mayes gives h = 1 and 0 there, 1/2 at ψ = π/2.
#[test]
fn response_breathing_follows_the_stretched_fibre() {
    let bow_up = [0.0, 0.0, 0.0, 1e-3, 0.0, 0.0, 0.0, -1e-3];
    let g = crack(BreathingLaw::Gasch, Breathing::Response, (0.2, 0.0));
    let m = crack(BreathingLaw::Mayes, Breathing::Response, (0.2, 0.0));
    let qd = [0.0; 8];
    let at = |psi: f64| ForceInput {
        t: 0.0,
        phi: psi - 0.4,
        omega: 0.0,
        q: &bow_up,
        qd: &qd,
    };
    assert_eq!(g.initial_mode(&at(0.0)), 1, "mouth at +y, stretched: open");
    assert_eq!(
        g.initial_mode(&at(std::f64::consts::PI)),
        0,
        "mouth at −y: shut"
    );
    for (psi, want) in [
        (0.0, 1.0),
        (std::f64::consts::PI, 0.0),
        (std::f64::consts::FRAC_PI_2, 0.5),
    ] {
        let (h, _) = m.breathing_at(0, psi - 0.4, &bow_up);
        assert!((h - want).abs() < 1e-12, "ψ = {psi}: h = {h}");
    }
    // The event function of each mode is positive while it holds.
    let mut ev = [0.0];
    g.events(1, &at(0.3), &mut ev);
    assert!(ev[0] > 0.0);
    g.events(0, &at(std::f64::consts::PI), &mut ev);
    assert!(ev[0] > 0.0);
    assert_eq!(g.next_mode(1, 0, &at(0.0)), 0);
    assert_eq!(g.next_mode(0, 0, &at(0.0)), 1);
}

#[test]
fn angle_breathing_is_the_response_law_of_a_weight_dominated_sag() {
    // `angle` breathing takes the most stretched fibre as the bottom one (module doc of
    // src/fault/crack/element.rs): under a downward sag its open fraction must equal the
    // `response` law's at every crack angle, and the crack is open with its mouth at −y.
    // (Mutation `crack_opening_sign`, `(1 + cos ψ)/2`, opens it at the top instead: the
    // parametric 2X amplitudes of the run tests do not see that shift of the crack angle by π.)
    let sag = [0.0, 0.0, 0.0, -1e-3, 0.0, 0.0, 0.0, 1e-3];
    let angle = crack(BreathingLaw::Mayes, Breathing::Angle, (0.2, 0.0));
    let response = crack(BreathingLaw::Mayes, Breathing::Response, (0.2, 0.0));
    let mut worst = 0.0f64;
    for k in 0..16 {
        let psi = k as f64 * std::f64::consts::PI / 8.0;
        let (ha, _) = angle.breathing_at(0, psi - 0.4, &sag);
        let (hr, _) = response.breathing_at(0, psi - 0.4, &sag);
        worst = worst.max((ha - hr).abs());
    }
    eprintln!("measured: crack_element angle vs response law under a sag: {worst:.1e}");
    // Measured 0.0 (both evaluate (1 − cos ψ)/2; session 8, 2026-12-15): a round-off bound.
    assert!(
        worst < 1e-12,
        "angle and response breathing differ by {worst:e}"
    );
    let (h_bottom, _) = angle.breathing_at(0, std::f64::consts::PI - 0.4, &sag);
    let (h_top, _) = angle.breathing_at(0, -0.4, &sag);
    assert!((h_bottom - 1.0).abs() < 1e-12 && h_top.abs() < 1e-12);
    let g = crack(BreathingLaw::Gasch, Breathing::Angle, (0.2, 0.0));
    let qd = [0.0; 8];
    let at = |psi: f64| ForceInput {
        t: 0.0,
        phi: psi - 0.4,
        omega: 0.0,
        q: &sag,
        qd: &qd,
    };
    assert_eq!(
        g.initial_mode(&at(std::f64::consts::PI)),
        1,
        "mouth at −y: open"
    );
    assert_eq!(g.initial_mode(&at(0.0)), 0, "mouth at +y: shut");
}
