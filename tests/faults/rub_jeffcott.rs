//! The rub on a two-DOF Jeffcott rotor (tests/rub/mod.rs) run by the implicit integrator,
//! against oracles that share no code with it: the closed-form synchronous full-annular rub
//! radius (with two coexisting solutions reached from different starts), the exact propagator
//! running the equivalent one-sided piecewise-linear law when μ = 0, the power balance of a
//! periodic partial-rub orbit, and dry-friction backward whirl at the rolling condition.
use crate::rub;

use faer::c64;
use rotorfault::fault::{Functional, Regime, RubElement, SwitchingLaw};
use rotorfault::solve::{
    simulate_exact, ExactPropagator, Initial, PiecewiseSystem, RunOptions, StepOptions,
};
use rub::*;
use std::sync::Arc;

/// Settled radius vs closed form (ζ = 0.1, μ = 0.05, Ω = 2ω_n, rtol 1e-8): measured 2.5e-11
/// relative on the rub branch and 5.1e-12 on the contact-free one (session 8, 2026-12-15;
/// 2.2e-10 on the rub branch when first set); 3x.
const TOL_RADIUS: f64 = 7.5e-11;
/// μ = 0, one-sided contact: implicit (rtol 1e-10) vs exact propagator, largest displacement
/// difference over 30 revolutions from rest relative to the orbit radius: measured 2.8e-8
/// (2026-12-15); 3x.
const TOL_ONE_SIDED: f64 = 8e-8;
/// Power balance over one period of the settled partial-rub P1 orbit (4096 samples/rev),
/// |W_unbalance − W_viscous − W_friction| / W_unbalance: measured 5.9e-10 (2026-12-15); 3x.
const TOL_ENERGY: f64 = 2e-9;
/// Dry whip (150 + 10 revolutions): whirl speed vs the rolling speed −ΩR/r, measured 4.3e-6
/// relative, and vs the natural frequency on the stator, 2.5e-5 (2026-12-15); 3x.
const TOL_ROLLING: f64 = 1.3e-5;
const TOL_WHIP_FREQUENCY: f64 = 8e-5;

#[test]
fn synchronous_rub_radius_matches_the_closed_form_and_both_solutions_are_reached() {
    let w = 2.0 * omega_n();
    let (c, mu) = (damping(0.1), 0.05);
    let roots = rub_radii(w, c, mu, 0.03);
    // Two rub solutions (the smaller one unstable) and the contact-free linear one.
    assert_eq!(roots.len(), 2, "{roots:?}");
    let r_upper = roots[1];
    let r_free = ME * w * w / (K - M * w * w).hypot(c * w);
    assert!(r_free < DELTA && roots[0] > DELTA);
    let sys = system(w, c, Arc::new(rub(mu, 0.0)));
    let settle = |x0: &[f64]| {
        let r = radii(&run(&sys, w, x0, 300, 4, 64, 1e-8));
        let lo = r.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = r.iter().copied().fold(0.0, f64::max);
        (lo, hi)
    };
    // From rest: the contact-free orbit. From 10 % outside either rub radius: the upper rub.
    let (lo, hi) = settle(&[0.0; 4]);
    let e_free = (hi - r_free).abs().max((lo - r_free).abs()) / r_free;
    let mut e_rub = 0.0f64;
    for &r0 in &roots {
        let (lo, hi) = settle(&synchronous_start(r0, w, c, mu, 1.1));
        e_rub = e_rub.max((hi - r_upper).abs().max((lo - r_upper).abs()) / r_upper);
    }
    eprintln!(
        "measured: rub_jeffcott contact-free radius error {e_free:e}, rub radius error {e_rub:e} (r = {r_upper:e} m)"
    );
    assert!(e_free < TOL_RADIUS && e_rub < TOL_RADIUS);
}

/// With μ = 0 and the stator centre `L = 10 km` below the rotor (`δ = L + g`), the contact is
/// a one-sided spring on `y`: `f_y = −k_c (y − g)` for `y > g` (the curvature and the normal's
/// tilt are below `z²/2L ≈ 1e-12 m`). The exact propagator runs that law as a
/// [`SwitchingLaw`] on `s = y`; the implicit integrator runs the rub element. Compared: `y, z`
/// at every sample of 30 revolutions from rest at Ω = 2ω_n (contact once per revolution).
#[test]
fn frictionless_one_sided_rub_equals_the_exact_piecewise_law() {
    let w = 2.0 * omega_n();
    let c = damping(0.1);
    let (l, g) = (1e4, 1e-4);
    let el = RubElement::new("rub", [0, 1], l + g, KC, 0.0, 0.0, [-l, 0.0], R);
    let sys = system(w, c, Arc::new(el));
    let tr_imp = run(&sys, w, &[0.0; 4], 0, 30, 64, 1e-10);
    let law = SwitchingLaw {
        name: "one-sided stop".into(),
        functional: Functional::dof(0),
        thresholds: vec![g],
        regimes: vec![
            Regime {
                k: 0.0,
                c: 0.0,
                f0: 0.0,
            },
            Regime {
                k: KC,
                c: 0.0,
                f0: -KC * g,
            },
        ],
    };
    let f = ME * w * w;
    let pw = PiecewiseSystem {
        m: diag(M),
        d: diag(c),
        k: diag(K),
        laws: vec![law],
        omega: w,
        f_harmonic: vec![c64::new(f, 0.0), c64::new(0.0, -f)],
        f_const: vec![0.0; 2],
    };
    let step = StepOptions {
        dt: Some(std::f64::consts::TAU / w / 64.0),
        ..Default::default()
    };
    let prop = ExactPropagator::new(&pw, &step).unwrap();
    let opts = RunOptions {
        step,
        n_samples: 30 * 64,
        record: vec![0, 1],
        ..Default::default()
    };
    let tr_ex = simulate_exact(&prop, &pw, &Initial::Zero, &opts).unwrap();
    let size = radii(&tr_ex).into_iter().fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for i in 0..2 {
        for (a, b) in tr_ex.disp[i].iter().zip(&tr_imp.disp[i]) {
            worst = worst.max((a - b).abs() / size);
        }
    }
    eprintln!(
        "measured: rub_jeffcott one-sided contact: worst difference {worst:e} of the orbit radius {size:e} m; \
         {} / {} switches",
        tr_ex.switches, tr_imp.switches
    );
    assert!(
        tr_ex.switches >= 40,
        "the orbit must touch: {}",
        tr_ex.switches
    );
    assert!(worst < TOL_ONE_SIDED, "{worst:e}");
}

/// Over one period of a settled P1 partial-rub orbit (stator centre 0.4 mm below the rotor,
/// contact once per revolution, μ = 0.1, no contact damping) the unbalance's work equals the
/// viscous dissipation plus the friction work on the whirl, `∫ μ N s v_t dt` (the contact
/// spring returns what it stores). The terms are computed here from the recorded motion with
/// the formulas of the model, not through the element.
#[test]
fn friction_work_balances_the_unbalance_work_over_a_periodic_orbit() {
    let w = 2.0 * omega_n();
    let (c, mu) = (damping(0.1), 0.1);
    let el = RubElement::new("rub", [0, 1], DELTA, KC, 0.0, mu, [-4e-4, 0.0], R);
    let v_eps = el.slip_velocity;
    let sys = system(w, c, Arc::new(el));
    let spr = 4096;
    let tr = run(&sys, w, &[0.0; 4], 300, 2, spr, 1e-10);
    // P1: the two recorded revolutions repeat.
    let size = radii(&tr).into_iter().fold(0.0, f64::max);
    let drift = (0..spr)
        .map(|k| (tr.disp[0][k] - tr.disp[0][k + spr]).abs() / size)
        .fold(0.0, f64::max);
    assert!(drift < 1e-7, "not periodic: {drift:e}");
    let dt = std::f64::consts::TAU / w / spr as f64;
    let (mut w_in, mut w_visc, mut w_fric, mut w_drive) = (0.0, 0.0, 0.0, 0.0);
    let mut in_contact = 0;
    for k in spr..2 * spr {
        let (y, z, vy, vz, t) = (
            tr.disp[0][k],
            tr.disp[1][k],
            tr.vel[0][k],
            tr.vel[1][k],
            tr.t[k],
        );
        let f = ME * w * w;
        w_in += (f * (w * t).cos() * vy + f * (w * t).sin() * vz) * dt;
        w_visc += c * (vy * vy + vz * vz) * dt;
        let (dy, dz) = (y + 4e-4, z);
        let r = dy.hypot(dz);
        if r > DELTA {
            in_contact += 1;
            let n = KC * (r - DELTA);
            let vt = (dy * vz - dz * vy) / r;
            let s = ((vt + w * R) / v_eps).tanh();
            w_fric += mu * n * s * vt * dt;
            w_drive += mu * n * s * w * R * dt;
        }
    }
    let err = (w_in - w_visc - w_fric).abs() / w_in;
    eprintln!(
        "measured: rub_jeffcott per revolution: unbalance {w_in:e} J, viscous {w_visc:e} J, friction on the whirl \
         {w_fric:e} J, by the spin drive {w_drive:e} J; {in_contact}/{spr} samples in contact; \
         balance error {err:e}"
    );
    assert!(in_contact > 0 && in_contact < spr);
    assert!(w_fric > 0.01 * w_in, "friction must matter: {w_fric:e}");
    assert!(err < TOL_ENERGY, "{err:e}");
}

/// High friction on a lightly damped rotor (ζ = 0.02, μ = 0.1, k_c = 10 k): started on the
/// synchronous rub solution, the rotor falls into dry-friction whip — backward whirl
/// (angular momentum `y ż − z ẏ < 0`) rolling on the stator (`v_t ≈ −ΩR`, slip inside the
/// regularisation band) at the natural frequency of the rotor on the stator,
/// `√((k + k_c(1 − δ/r))/m)`.
#[test]
fn dry_friction_whip_whirls_backward_and_rolls() {
    let w = 2.0 * omega_n();
    let (c, mu) = (damping(0.02), 0.1);
    let roots = rub_radii(w, c, mu, 0.03);
    let e = rub(mu, 0.0);
    let v_eps = e.slip_velocity;
    let sys = system(w, c, Arc::new(e));
    let tr = run(
        &sys,
        w,
        &synchronous_start(roots[1], w, c, mu, 1.0),
        150,
        10,
        64,
        1e-8,
    );
    let n = tr.t.len();
    let (mut h, mut r_mean, mut slip_max) = (0.0, 0.0, 0.0f64);
    for k in 0..n {
        let (y, z, vy, vz) = (tr.disp[0][k], tr.disp[1][k], tr.vel[0][k], tr.vel[1][k]);
        let r = y.hypot(z);
        h += (y * vz - z * vy) / n as f64;
        r_mean += r / n as f64;
        slip_max = slip_max.max(((y * vz - z * vy) / r + w * R).abs());
    }
    let whirl = h / (r_mean * r_mean);
    let natural = ((K + KC * (1.0 - DELTA / r_mean)) / M).sqrt();
    eprintln!(
        "measured: rub_jeffcott whip: r = {r_mean:e} m, whirl {:.6} Ω (rolling −R/r = {:.6}, natural {:.6}), \
         largest slip {slip_max:e} m/s (v_ε = {v_eps}); errors {:e} {:e}",
        whirl / w,
        -R / r_mean,
        natural / w,
        (whirl / w + R / r_mean).abs() / (R / r_mean),
        (-whirl - natural).abs() / natural
    );
    assert!(h < 0.0, "backward whirl expected: {h:e}");
    assert!(slip_max < v_eps, "rolling expected: {slip_max:e}");
    assert!((whirl / w + R / r_mean).abs() < TOL_ROLLING * R / r_mean);
    assert!((-whirl - natural).abs() < TOL_WHIP_FREQUENCY * natural);
}
