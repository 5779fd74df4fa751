//! Linear model against closed forms: beams, Jeffcott rotor, gyroscopic disc, unbalance response.
use crate::common;

use common::*;
use rotorfault::linear::{critical_speeds, modal, response_at, Whirl};
use rotorfault::model::{LinearSupport, Model, NodeDof};
use std::f64::consts::PI;

const E: f64 = 2.07e11;
const RHO: f64 = 7850.0;

/// Lowest distinct bending frequencies (rad/s) at rest: modes come in y/z pairs.
fn bending_frequencies(model: &Model, count: usize) -> Vec<f64> {
    let m = modal(model, 0.0, LinearSupport::Contact).unwrap();
    let mut out: Vec<f64> = Vec::new();
    for md in &m.modes {
        let w = md.eigenvalue.im;
        if out.last().is_none_or(|&l| (w - l).abs() > 1e-6 * w) {
            out.push(w);
        }
    }
    out.truncate(count);
    out
}

#[test]
fn slender_beam_converges_to_euler_bernoulli_at_fourth_order() {
    let (l, d): (f64, f64) = (1.0, 0.01);
    let i = PI * d.powi(4) / 64.0;
    let a = PI * d * d / 4.0;
    let exact = |k: f64| (k * PI / l).powi(2) * (E * i / (RHO * a)).sqrt();
    let mut errs = Vec::new();
    for n in [4, 8, 16] {
        let model = Model::from_case(&pinned_beam(l, d, n, false, false)).unwrap();
        let w = bending_frequencies(&model, 3);
        let e: Vec<f64> = (0..3)
            .map(|k| (w[k] - exact(k as f64 + 1.0)).abs() / exact(k as f64 + 1.0))
            .collect();
        errs.push(e);
    }
    for k in 0..3 {
        let order = (errs[1][k] / errs[2][k]).log2();
        eprintln!(
            "measured: linear_analytic Euler-Bernoulli mode {}, 16 elements: {:.2e} relative, order {order:.3}",
            k + 1,
            errs[2][k]
        );
        assert!(errs[2][k] < 1e-4, "mode {} error {}", k + 1, errs[2][k]);
        // Hermite cubic elements: frequency error O(h^4).
        assert!(order > 3.5 && order < 4.5, "mode {}: order {order}", k + 1);
    }
}

#[test]
fn thick_beam_matches_timoshenko_frequency_equation() {
    // L/d = 5: shear and rotary inertia lower the frequencies by several percent.
    let (l, d): (f64, f64) = (0.25, 0.05);
    let i = PI * d.powi(4) / 64.0;
    let a = PI * d * d / 4.0;
    let nu: f64 = 0.3;
    let g = E / (2.0 * (1.0 + nu));
    let kappa = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    // Pinned–pinned Timoshenko beam, mode sin(αx):
    // (ρ²I/κG) ω⁴ − (ρA + ρIα²(1 + E/κG)) ω² + EIα⁴ = 0, lower root.
    let exact = |k: f64| {
        let al = k * PI / l;
        let qa = RHO * RHO * i / (kappa * g);
        let qb = -(RHO * a + RHO * i * al * al * (1.0 + E / (kappa * g)));
        let qc = E * i * al.powi(4);
        ((-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)).sqrt()
    };
    let eb = |k: f64| (k * PI / l).powi(2) * (E * i / (RHO * a)).sqrt();
    // Converges to the Timoshenko value at second order (interdependent interpolation with
    // consistent mass); Richardson extrapolation of the two finest meshes lands on it.
    let w: Vec<Vec<f64>> = [20, 40, 80]
        .iter()
        .map(|&n| {
            bending_frequencies(
                &Model::from_case(&pinned_beam(l, d, n, true, true)).unwrap(),
                3,
            )
        })
        .collect();
    for k in 0..3 {
        let x = exact(k as f64 + 1.0);
        let e: Vec<f64> = w.iter().map(|w| (w[k] - x).abs() / x).collect();
        assert!(
            e[2] < 2e-4,
            "mode {}: {} vs {} ({})",
            k + 1,
            w[2][k],
            x,
            e[2]
        );
        let order = (e[1] / e[2]).log2();
        assert!(order > 1.8, "mode {}: order {order}", k + 1);
        // Richardson extrapolation with the order observed from the three meshes alone (the
        // order from the errors against `x` would make the extrapolation equal `x` identically).
        let p = ((w[1][k] - w[0][k]) / (w[2][k] - w[1][k])).log2();
        let rich = w[2][k] + (w[2][k] - w[1][k]) / (2f64.powf(p) - 1.0);
        eprintln!(
            "measured: linear_analytic Timoshenko mode {}, 80 elements: {:.2e} relative, order {order:.3}, extrapolated {:.2e}",
            k + 1,
            e[2],
            (rich - x).abs() / x
        );
        assert!(
            // Measured 5.0e-8, 1.3e-9, 3.2e-7 (modes 1-3, 2026-12-15); 3x.
            (rich - x).abs() < 1e-6 * x,
            "mode {}: extrapolated {rich} vs {x}",
            k + 1
        );
        // The effect being tested is real: Euler–Bernoulli is off by more than 2 %.
        assert!((eb(k as f64 + 1.0) - x) / x > 0.02);
    }
}

/// A Jeffcott rotor: point-mass disc at midspan of a near-massless shaft on isotropic bearings.
fn jeffcott(kb: f64, alpha: f64) -> (rotorfault::model::Case, f64, f64) {
    let (l, d, m): (f64, f64, f64) = (0.4, 0.012, 2.0);
    let mut c = empty_case();
    c.material = vec![steel(1e-3)];
    c.shaft = vec![row(l / 2.0, d, 2, false, false, false)];
    c.disc = vec![point_disc(2, m, 0.0, 0.0)];
    c.bearing = vec![bearing(1, kb, 0.0), bearing(3, kb, 0.0)];
    c.damping = Some(rotorfault::model::case::DampingSpec {
        rayleigh: None,
        alpha: Some(alpha),
        beta: Some(0.0),
    });
    let ks = 48.0 * E * (PI * d.powi(4) / 64.0) / l.powi(3);
    let k = 1.0 / (1.0 / ks + 1.0 / (2.0 * kb));
    (c, k, m)
}

#[test]
fn jeffcott_critical_speed_is_sqrt_k_over_m() {
    let (case, k, m) = jeffcott(2e6, 0.0);
    let model = Model::from_case(&case).unwrap();
    let crit = critical_speeds(&model, 100.0, 20000.0).unwrap();
    let exact = (k / m).sqrt() * 30.0 / PI;
    assert!(!crit.is_empty());
    eprintln!(
        "measured: linear_analytic Jeffcott critical speed {:.2e} relative",
        (crit[0] - exact).abs() / exact
    );
    // Measured 5.6e-9 (2026-12-15); 3x.
    assert!(
        (crit[0] - exact).abs() < 2e-8 * exact,
        "{} vs {exact}",
        crit[0]
    );
}

#[test]
fn jeffcott_unbalance_response_amplitude_and_phase() {
    let alpha = 8.0; // C1 = αM: the disc sees c = α m
    let (mut case, k, m) = jeffcott(5e6, alpha);
    case.unbalance = vec![rotorfault::model::case::UnbalanceSpec {
        node: 2,
        mr: 1e-4,
        phase_deg: 30.0,
    }];
    let model = Model::from_case(&case).unwrap();
    let c = alpha * m;
    for w in [50.0, (k / m).sqrt(), 600.0] {
        let u = response_at(&model, w, LinearSupport::Contact).unwrap();
        let uy = u[model.dof(2, NodeDof::Y)];
        let uz = u[model.dof(2, NodeDof::Z)];
        let den = faer::c64::new(k - m * w * w, c * w);
        let exact = faer::c64::new(30f64.to_radians().cos(), 30f64.to_radians().sin())
            * (1e-4 * w * w)
            / den;
        assert!(
            (uy - exact).norm() < 1e-6 * exact.norm(),
            "{uy} vs {exact} at {w}"
        );
        // Circular forward orbit: z lags y by 90°.
        let ez = faer::c64::new(0.0, -1.0) * exact;
        eprintln!(
            "measured: linear_analytic Jeffcott unbalance at {w:.1} rad/s: y {:.2e}, z {:.2e} relative",
            (uy - exact).norm() / exact.norm(),
            (uz - ez).norm() / exact.norm()
        );
        assert!((uz - ez).norm() < 1e-6 * exact.norm());
    }
}

#[test]
fn disc_gyroscopic_split_matches_closed_form() {
    // Disc at midspan of a symmetric near-massless shaft: tilt decouples from translation,
    // I_d ω² ∓ I_p Ω ω − k_θ = 0 for forward (−) / backward (+) whirl.
    let (id, ip) = (0.01, 0.018);
    let mut c = empty_case();
    c.material = vec![steel(1e-3)];
    c.shaft = vec![row(0.15, 0.015, 2, false, false, true)];
    c.disc = vec![point_disc(2, 1.0, id, ip)];
    c.bearing = vec![bearing(1, 1e13, 0.0), bearing(3, 1e13, 0.0)];
    let model = Model::from_case(&c).unwrap();
    let tilt = |omega: f64| -> (f64, f64) {
        let m = modal(&model, omega, LinearSupport::Contact).unwrap();
        // The tilt pair: modes whose shape has no midspan translation.
        let mut f = None;
        let mut b = None;
        for md in &m.modes {
            let t = md.shape[model.dof(2, NodeDof::Y)].norm()
                + md.shape[model.dof(2, NodeDof::Z)].norm();
            let r = md.shape[model.dof(2, NodeDof::ThetaZ)].norm();
            if t < 1e-6 * r {
                match md.whirl {
                    Whirl::Forward => f = f.or(Some(md.eigenvalue.im)),
                    Whirl::Backward => b = b.or(Some(md.eigenvalue.im)),
                }
            }
        }
        (f.unwrap(), b.unwrap())
    };
    let (w0, _) = tilt(0.0);
    let kt = id * w0 * w0;
    let spin = 800.0;
    let (wf, wb) = tilt(spin);
    let root = ((ip * spin).powi(2) + 4.0 * id * kt).sqrt();
    let ef = (ip * spin + root) / (2.0 * id);
    let eb = (-ip * spin + root) / (2.0 * id);
    eprintln!(
        "measured: linear_analytic gyroscopic split: forward {:.2e}, backward {:.2e} relative",
        (wf - ef).abs() / ef,
        (wb - eb).abs() / eb
    );
    // Measured 1.1e-9 and 5.5e-9 (2026-12-15); 3x.
    assert!((wf - ef).abs() < 4e-9 * ef, "forward {wf} vs {ef}");
    assert!((wb - eb).abs() < 1.7e-8 * eb, "backward {wb} vs {eb}");
    assert!(wf > w0 && wb < w0);
}

#[test]
fn off_centre_disc_unbalance_response_has_the_synchronous_gyroscopic_stiffening() {
    // A disc at a third of a near-massless pinned–pinned shaft (Euler–Bernoulli, rigid
    // bearings, no damping): its translation and tilt couple. Under unbalance the disc whirls
    // forward at Ω, so the gyroscopic moment I_p Ω² θ opposes the tilt's inertia: per plane
    //   [k11 − mΩ²      k12          ] [r]   [m ε Ω²]
    //   [k12            k22 − (I_d − I_p)Ω²] [θ] = [0     ],
    // with K = F⁻¹ from the beam's influence coefficients at x = a (b = L − a):
    //   F = 1/(3EIL) [a²b², ab(b − a); ab(b − a), a² − ab + b²]
    // (Genta, *Dynamics of Rotating Systems*, 2005, §4.4; the ΩG term of the linear matrices,
    // which `modal` does not use, carries it: mutation `gyroscopic_sign_linear`).
    let (a, b, d, m, id, ip) = (0.1, 0.2, 0.015, 2.0, 0.02, 0.036);
    let l = a + b;
    let mut c = empty_case();
    c.material = vec![steel(1e-3)];
    c.shaft = vec![row(0.1, d, 3, false, false, true)];
    c.disc = vec![point_disc(2, m, id, ip)];
    c.bearing = vec![bearing(1, 1e13, 0.0), bearing(4, 1e13, 0.0)];
    c.unbalance = vec![rotorfault::model::case::UnbalanceSpec {
        node: 2,
        mr: 1e-4,
        phase_deg: 0.0,
    }];
    let model = Model::from_case(&c).unwrap();
    let ei = E * PI * d.powi(4) / 64.0;
    let s = 1.0 / (3.0 * ei * l);
    let (f11, f12, f22) = (
        s * a * a * b * b,
        s * a * b * (b - a),
        s * (a * a - a * b + b * b),
    );
    let det_f = f11 * f22 - f12 * f12;
    let (k11, k12, k22) = (f22 / det_f, -f12 / det_f, f11 / det_f);
    let closed = |w: f64, ieff: f64| {
        let (p, q) = (k11 - m * w * w, k22 - ieff * w * w);
        1e-4 * w * w * q / (p * q - k12 * k12)
    };
    // Measured 8.3e-8, 7.5e-8, 2.7e-8 (the near-massless shaft's 1e-3 kg/m³ and the 1e13 N/m
    // bearings; session 8, 2026-12-15); 3x. The flipped sign: 0.24, 0.13, 6.7e-3 off.
    const TOL: f64 = 2.5e-7;
    let mut worst = 0.0f64;
    for w in [300.0, 1500.0, 3000.0] {
        let u = response_at(&model, w, LinearSupport::Contact).unwrap();
        let uy = u[model.dof(2, NodeDof::Y)];
        let exact = closed(w, id - ip);
        let err = (uy - faer::c64::new(exact, 0.0)).norm() / exact.abs();
        // Flipping the gyroscopic sign (I_d + I_p) moves the response far outside the bound.
        let flipped = (closed(w, id + ip) - exact).abs() / exact.abs();
        eprintln!(
            "measured: linear_analytic off-centre disc at {w} rad/s: {err:.2e} relative \
             (the flipped sign would be {flipped:.2e} off)"
        );
        assert!(flipped > 1e3 * TOL);
        worst = worst.max(err);
    }
    assert!(
        worst < TOL,
        "off-centre disc unbalance response {worst:e} off the closed form"
    );
}
