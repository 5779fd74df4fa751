//! A two-DOF Jeffcott rotor with a rub, built in code (mass `m`, isotropic shaft stiffness `k`,
//! damping `c`, unbalance `m e`), shared by the rub tests: its synchronous rub radius has a
//! closed form.
#![allow(dead_code)]

use faer::Mat;
use rotorfault::fault::{ForceElement, RubElement};
use rotorfault::solve::implicit::{simulate_implicit, NonlinearSystem, UnbalanceLoad};
use rotorfault::solve::speed::SpeedProfile;
use rotorfault::solve::{ImplicitOptions, RunOptions, StepOptions, Trajectory};
use std::sync::Arc;

/// kg, N/m, kg·m.
pub const M: f64 = 1.0;
pub const K: f64 = 1e5;
pub const ME: f64 = 1e-4;
/// Rub: clearance (m), contact stiffness (N/m), contact radius (m).
pub const DELTA: f64 = 5e-4;
pub const KC: f64 = 1e6;
pub const R: f64 = 0.05;

pub fn omega_n() -> f64 {
    (K / M).sqrt()
}

pub fn rub(mu: f64, damping: f64) -> RubElement {
    RubElement::new("rub", [0, 1], DELTA, KC, damping, mu, [0.0, 0.0], R)
}

pub fn diag(a: f64) -> Mat<f64> {
    Mat::from_fn(2, 2, |i, j| if i == j { a } else { 0.0 })
}

/// Shaft damping (N·s/m) of damping ratio `zeta`.
pub fn damping(zeta: f64) -> f64 {
    2.0 * zeta * (K * M).sqrt()
}

/// The Jeffcott rotor at spin `omega`, shaft damping `c`, with the element `e`.
pub fn system(omega: f64, c: f64, e: Arc<dyn ForceElement>) -> NonlinearSystem {
    NonlinearSystem {
        m: diag(M),
        c: diag(c),
        k: diag(K),
        gyro: None,
        speed: SpeedProfile::constant(omega),
        unbalances: vec![UnbalanceLoad {
            dof_y: 0,
            dof_z: 1,
            mr: ME,
            phase: 0.0,
        }],
        harmonic: None,
        f_const: vec![0.0; 2],
        elements: vec![e],
    }
}

/// The Jeffcott rotor (DOFs 0, 1) and a flexible stator (DOFs 2, 3: mass `ms`, stiffness
/// `ks`, damping `cs` to ground) with the element `e`.
pub fn system_with_stator(
    omega: f64,
    c: f64,
    (ms, ks, cs): (f64, f64, f64),
    e: Arc<dyn ForceElement>,
) -> NonlinearSystem {
    let d4 = |a: f64, b: f64| {
        Mat::from_fn(4, 4, |i, j| {
            if i != j {
                0.0
            } else if i < 2 {
                a
            } else {
                b
            }
        })
    };
    let mut s = system(omega, c, e);
    s.m = d4(M, ms);
    s.c = d4(c, cs);
    s.k = d4(K, ks);
    s.f_const = vec![0.0; 4];
    s
}

/// Run `revs` revolutions (after `transient`) at `spr` samples per revolution from `x0`.
pub fn run(
    sys: &NonlinearSystem,
    omega: f64,
    x0: &[f64],
    transient: usize,
    revs: usize,
    spr: usize,
    rtol: f64,
) -> Trajectory {
    let period = std::f64::consts::TAU / omega;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / spr as f64),
            ..Default::default()
        },
        n_samples: revs * spr,
        discard_samples: transient * spr,
        record: (0..x0.len() / 2).collect(),
        ..Default::default()
    };
    let io = ImplicitOptions {
        rtol,
        atol: rtol * 1e-3 * DELTA,
        h_max: None,
    };
    simulate_implicit(sys, &io, x0, &opts).unwrap().0
}

/// Radii of the recorded samples.
pub fn radii(tr: &Trajectory) -> Vec<f64> {
    tr.disp[0]
        .iter()
        .zip(&tr.disp[1])
        .map(|(y, z)| y.hypot(*z))
        .collect()
}

/// `F(r) = r²{(k − mΩ² + a)² + (cΩ + μa)²} − (m e Ω²)²`, `a = k_c(1 − δ/r)`: the closed form
/// of the synchronous forward rub radius (F = 0).
pub fn closed_form(r: f64, omega: f64, c: f64, mu: f64) -> f64 {
    let a = KC * (1.0 - DELTA / r);
    r * r * ((K - M * omega * omega + a).powi(2) + (c * omega + mu * a).powi(2))
        - (ME * omega * omega).powi(2)
}

/// The roots of [`closed_form`] in `(δ, r_max)`, by a scan and bisection.
pub fn rub_radii(omega: f64, c: f64, mu: f64, r_max: f64) -> Vec<f64> {
    let n = 20_000;
    let at = |i: usize| DELTA * (1.0 + 1e-12) + (r_max - DELTA) * i as f64 / n as f64;
    let mut out = Vec::new();
    for i in 0..n {
        let (mut a, mut b) = (at(i), at(i + 1));
        let (fa, fb) = (closed_form(a, omega, c, mu), closed_form(b, omega, c, mu));
        if (fa > 0.0) == (fb > 0.0) {
            continue;
        }
        for _ in 0..200 {
            let mid = 0.5 * (a + b);
            if (closed_form(mid, omega, c, mu) > 0.0) == (fa > 0.0) {
                a = mid;
            } else {
                b = mid;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

/// The synchronous forward state at t = 0 on the circle of radius `r`: `y + i z = A e^{iΩt}`,
/// `A = m e Ω² / (k − mΩ² + a + i(cΩ + μa))`, scaled to `|A| = r·scale` (scale 1: on the
/// solution).
pub fn synchronous_start(r: f64, omega: f64, c: f64, mu: f64, scale: f64) -> Vec<f64> {
    let a = KC * (1.0 - DELTA / r);
    let (re, im) = (K - M * omega * omega + a, c * omega + mu * a);
    let d = re * re + im * im;
    let f = ME * omega * omega;
    let (ar, ai) = (f * re / d, -f * im / d);
    let s = r * scale / ar.hypot(ai);
    let (ar, ai) = (ar * s, ai * s);
    vec![ar, ai, -omega * ai, omega * ar]
}
