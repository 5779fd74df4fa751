//! The rub on a flexible stator (a second mass on a spring and dashpot to ground, the contact
//! on the relative displacement), on the two-DOF Jeffcott rotor of tests/rub/mod.rs, against
//! oracles that share no code with the element: the closed form of the synchronous full
//! annular rub of the two-mass system, solved here by hand; the rigid-stator limit (the
//! current rigid rub, its difference shrinking as 1/k_s); the power balance of a periodic
//! partial-rub orbit with the stator's dissipation; the element's Jacobian against central
//! differences; and the case file (keys, DOFs, a run, the rigid limit through `run_point`).
use crate::rub;

use faer::c64;
use rotorfault::fault::{ForceElement, ForceInput, ForceOutput, RubElement};
use rub::*;
use std::sync::Arc;

/// Stator: mass (kg), stiffness (N/m), damping (N·s/m): ω_s = 2000 rad/s, ζ_s = 0.01.
const STATOR: (f64, f64, f64) = (0.5, 2e6, 20.0);
/// Shaft damping ratio of the synchronous-rub tests (at ζ = 0.1 the rub branch of this rotor
/// nearly folds away; at 0.05 both rub solutions are well apart).
const ZETA: f64 = 0.05;

/// Settled relative, rotor and stator radii vs the two-mass closed form (ζ = 0.05, μ = 0.05,
/// Ω = 2ω_n, rtol 1e-8, 1000 revolutions from 5 % outside): measured 2.9e-10, 3.2e-10 and
/// 1.06e-9 (2026-12-15); 3x the largest.
const TOL_RADIUS: f64 = 3.5e-9;
/// Power balance over one period of the settled partial-rub orbit with the stator's
/// dissipation, relative to the unbalance's work (rectangle rule on 4096 samples of a
/// once-per-revolution impact): measured 1.0e-8 (2026-12-15); 3x.
const TOL_ENERGY: f64 = 3e-8;
/// Jacobian with the stator blocks vs central differences, relative to the largest entry:
/// measured 1.1e-9 (2026-12-15); 3x.
const TOL_JACOBIAN: f64 = 3.5e-9;

fn flexible_rub(mu: f64, offset: [f64; 2]) -> RubElement {
    RubElement::new("rub", [0, 1], DELTA, KC, 0.0, mu, offset, R).with_stator([2, 3])
}

/// The steady synchronous full annular rub of rotor and stator, `w = A e^{iΩt}`,
/// `w_s = B e^{iΩt}`, `D = A − B`, `|D| = ρ`, contact force on the rotor `−Q D` with
/// `Q = k_c(1 − δ/ρ)(1 + iμ)` (normal `k_c(ρ − δ)` along `D/ρ`, saturated friction `μN` along
/// `iD/ρ` against the forward slip):
///
/// ```text
/// Z_r A = m e Ω² − Q D,   Z_s B = Q D,   Z = k − mΩ² + i cΩ
/// ⇒ D (Z_r (1 + Q/Z_s) + Q) = m e Ω²
/// ```
///
/// Returns `(A, B, D)` for a relative radius `ρ`, and the residual `ρ|…| − m e Ω²`.
fn two_mass(
    rho: f64,
    omega: f64,
    c: f64,
    mu: f64,
    (ms, ks, cs): (f64, f64, f64),
) -> (c64, c64, c64, f64) {
    let zr = c64::new(K - M * omega * omega, c * omega);
    let zs = c64::new(ks - ms * omega * omega, cs * omega);
    let q = c64::new(1.0, mu) * (KC * (1.0 - DELTA / rho));
    let g = zr * (c64::new(1.0, 0.0) + q / zs) + q;
    let f = ME * omega * omega;
    let d = c64::new(f, 0.0) / g;
    let b = q * d / zs;
    (d + b, b, d, rho * g.norm() - f)
}

/// Roots in ρ of the residual of [`two_mass`] on `(δ, r_max)`, by a scan and bisection.
fn two_mass_radii(omega: f64, c: f64, mu: f64, st: (f64, f64, f64), r_max: f64) -> Vec<f64> {
    let n = 20_000;
    let at = |i: usize| DELTA * (1.0 + 1e-12) + (r_max - DELTA) * i as f64 / n as f64;
    let res = |r: f64| two_mass(r, omega, c, mu, st).3;
    let mut out = Vec::new();
    for i in 0..n {
        let (mut a, mut b) = (at(i), at(i + 1));
        let fa = res(a);
        if (fa > 0.0) == (res(b) > 0.0) {
            continue;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if (res(m) > 0.0) == (fa > 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

/// The state `[y, z, y_s, z_s, ẏ, ż, ẏ_s, ż_s]` at t = 0 of the synchronous solution of
/// relative radius `rho`, rotor and stator amplitudes scaled by `scale`.
fn two_mass_start(
    rho: f64,
    omega: f64,
    c: f64,
    mu: f64,
    st: (f64, f64, f64),
    scale: f64,
) -> Vec<f64> {
    let (a, b, _, _) = two_mass(rho, omega, c, mu, st);
    let (a, b) = (a * scale, b * scale);
    vec![
        a.re,
        a.im,
        b.re,
        b.im,
        -omega * a.im,
        omega * a.re,
        -omega * b.im,
        omega * b.re,
    ]
}

/// Largest relative deviation of the recorded radii of `(y, z)` columns `i, i + 1` from `r`.
fn radius_error(tr: &rotorfault::solve::Trajectory, cols: [usize; 2], sub: bool, r: f64) -> f64 {
    (0..tr.t.len())
        .map(|k| {
            let (mut y, mut z) = (tr.disp[cols[0]][k], tr.disp[cols[1]][k]);
            if sub {
                y -= tr.disp[2][k];
                z -= tr.disp[3][k];
            }
            (y.hypot(z) - r).abs() / r
        })
        .fold(0.0, f64::max)
}

#[test]
fn synchronous_full_annular_rub_on_a_flexible_stator_matches_the_two_mass_closed_form() {
    let w = 2.0 * omega_n();
    let (c, mu) = (damping(ZETA), 0.05);
    let roots = two_mass_radii(w, c, mu, STATOR, 0.03);
    assert_eq!(roots.len(), 2, "{roots:?}");
    let rho = roots[1];
    let (a, b, _, _) = two_mass(rho, w, c, mu, STATOR);
    let sys = system_with_stator(w, c, STATOR, Arc::new(flexible_rub(mu, [0.0; 2])));
    let tr = run(
        &sys,
        w,
        &two_mass_start(rho, w, c, mu, STATOR, 1.05),
        1000,
        4,
        64,
        1e-8,
    );
    let e_rel = radius_error(&tr, [0, 1], true, rho);
    let e_rot = radius_error(&tr, [0, 1], false, a.norm());
    let e_sta = radius_error(&tr, [2, 3], false, b.norm());
    eprintln!(
        "two-mass rub: roots {roots:?}; ρ = {rho:e} m, rotor {:e} m, stator {:e} m; errors \
         relative {e_rel:e}, rotor {e_rot:e}, stator {e_sta:e}",
        a.norm(),
        b.norm()
    );
    // The stator moves: its amplitude is not negligible against the penetration.
    assert!(b.norm() > 0.1 * (rho - DELTA), "{:e}", b.norm());
    assert!(e_rel.max(e_rot).max(e_sta) < TOL_RADIUS);
}

/// As `k_s` grows (m_s fixed) the flexible-stator rub tends to the rigid one: the settled
/// rotor radius approaches the rigid rub's (run with the rigid element), the difference
/// falling like `1/k_s` (the series compliance `1/k_s` of the contact). Measured differences
/// 4.70e-3 at k_s = 1e8 and 4.69e-4 at 1e9 N/m (ratio 10.04, 2026-12-15).
#[test]
fn a_stiff_stator_tends_to_the_rigid_rub() {
    let w = 2.0 * omega_n();
    let (c, mu) = (damping(ZETA), 0.05);
    let roots = rub_radii(w, c, mu, 0.03);
    let r_rigid = roots[1];
    let rigid = system(w, c, Arc::new(rub(mu, 0.0)));
    let tr = run(
        &rigid,
        w,
        &synchronous_start(r_rigid, w, c, mu, 1.0),
        100,
        2,
        64,
        1e-8,
    );
    let r_run = tr.disp[0][0].hypot(tr.disp[1][0]);
    assert!((r_run - r_rigid).abs() < 1e-8 * r_rigid);
    let mut diffs = Vec::new();
    for ks in [1e8, 1e9] {
        let st = (0.05, ks, 0.0);
        let sys = system_with_stator(w, c, st, Arc::new(flexible_rub(mu, [0.0; 2])));
        let rho = two_mass_radii(w, c, mu, st, 0.03)[1];
        let tr = run(
            &sys,
            w,
            &two_mass_start(rho, w, c, mu, st, 1.0),
            100,
            2,
            64,
            1e-8,
        );
        let r = tr.disp[0][0].hypot(tr.disp[1][0]);
        diffs.push((r - r_run).abs() / r_run);
    }
    eprintln!("flexible vs rigid rotor radius: {diffs:?}");
    assert!(diffs[0] < 1e-2 && diffs[0] > 1e-3, "{diffs:?}");
    let ratio = diffs[0] / diffs[1];
    // Measured 10.04 (2026-12-15): the 1/k_s law exactly would give 10; the rest is the
    // second-order term. 3x the measured 0.04.
    assert!((ratio - 10.0).abs() < 0.15, "1/k_s scaling: ratio {ratio}");
}

/// Over one period of a settled partial-rub orbit (stator 0.4 mm below the rotor, one contact
/// per revolution, μ = 0.1) the unbalance's work equals the rotor's and the stator's viscous
/// dissipation plus the friction work on the relative whirl `∫ μ N s (t·ḋ) dt` (the contact
/// forces on rotor and stator do work `f·ḋ`; its normal spring part returns what it stores).
#[test]
fn energy_balance_with_the_stator_over_a_periodic_orbit() {
    let w = 2.0 * omega_n();
    let (c, mu) = (damping(0.1), 0.1);
    let off = [-4e-4, 0.0];
    let el = flexible_rub(mu, off);
    let v_eps = el.slip_velocity;
    let sys = system_with_stator(w, c, (0.5, 2e6, 100.0), Arc::new(el));
    let spr = 4096;
    let tr = run(&sys, w, &[0.0; 8], 300, 2, spr, 1e-10);
    let size = radii(&tr).into_iter().fold(0.0, f64::max);
    let drift = (0..spr)
        .map(|k| (tr.disp[0][k] - tr.disp[0][k + spr]).abs() / size)
        .fold(0.0, f64::max);
    assert!(drift < 1e-7, "not periodic: {drift:e}");
    let dt = std::f64::consts::TAU / w / spr as f64;
    let (mut w_in, mut w_visc, mut w_stator, mut w_fric) = (0.0, 0.0, 0.0, 0.0);
    let mut in_contact = 0;
    let mut stator_max = 0.0f64;
    for k in spr..2 * spr {
        let q: Vec<f64> = (0..4).map(|i| tr.disp[i][k]).collect();
        let v: Vec<f64> = (0..4).map(|i| tr.vel[i][k]).collect();
        let t = tr.t[k];
        let f = ME * w * w;
        w_in += (f * (w * t).cos() * v[0] + f * (w * t).sin() * v[1]) * dt;
        w_visc += c * (v[0] * v[0] + v[1] * v[1]) * dt;
        w_stator += 100.0 * (v[2] * v[2] + v[3] * v[3]) * dt;
        stator_max = stator_max.max(q[2].hypot(q[3]));
        let (dy, dz) = (q[0] - q[2] - off[0], q[1] - q[3] - off[1]);
        let r = dy.hypot(dz);
        if r > DELTA {
            in_contact += 1;
            let n = KC * (r - DELTA);
            let vt = (dy * (v[1] - v[3]) - dz * (v[0] - v[2])) / r;
            let s = ((vt + w * R) / v_eps).tanh();
            w_fric += mu * n * s * vt * dt;
        }
    }
    let err = (w_in - w_visc - w_stator - w_fric).abs() / w_in;
    eprintln!(
        "per revolution: unbalance {w_in:e} J, rotor viscous {w_visc:e} J, stator viscous \
         {w_stator:e} J, friction {w_fric:e} J; {in_contact}/{spr} in contact; stator moves \
         {stator_max:e} m; balance error {err:e}"
    );
    assert!(in_contact > 0 && in_contact < spr);
    assert!(w_stator > 0.01 * w_in && w_fric > 0.01 * w_in);
    assert!(err < TOL_ENERGY, "{err:e}");
}

fn eval4(e: &RubElement, q: &[f64], qd: &[f64], omega: f64) -> [Vec<f64>; 3] {
    let (mut f, mut jq, mut jv) = (vec![0.0; 4], vec![0.0; 16], vec![0.0; 16]);
    e.eval(
        rotorfault::fault::rub::CLOSED,
        &ForceInput {
            t: 0.0,
            phi: 0.0,
            omega,
            q,
            qd,
        },
        &mut ForceOutput {
            f: &mut f,
            dfdq: &mut jq,
            dfdqd: &mut jv,
        },
    );
    [f, jq, jv]
}

/// The element with a stator: the stator carries the reaction (forces sum to zero), the
/// force depends on the relative state only, and the 4×4 Jacobians match central differences.
#[test]
fn stator_element_reaction_and_jacobian() {
    let mut e = RubElement::new("r", [0, 1], 1e-4, 1e7, 300.0, 0.3, [-2e-5, 3e-5], 0.04)
        .with_stator([2, 3]);
    e.slip_velocity = 1e-2;
    assert_eq!(e.dofs(), &[0, 1, 2, 3]);
    let q = [1.3e-4, -3e-5, 1e-5, -2e-5];
    let qd = [0.03, 0.04, -0.01, 0.02];
    let om = 300.0;
    let [f, jq, jv] = eval4(&e, &q, &qd, om);
    assert!(f[0] != 0.0 && (f[0] + f[2]).abs() < 1e-15 && (f[1] + f[3]).abs() < 1e-15);
    // Only the relative state matters: shift rotor and stator alike.
    let (qs, qds): (Vec<f64>, Vec<f64>) = (
        q.iter()
            .enumerate()
            .map(|(i, v)| v + [5e-5, -5e-5][i % 2])
            .collect(),
        qd.iter()
            .enumerate()
            .map(|(i, v)| v + [0.1, 0.2][i % 2])
            .collect(),
    );
    let fs = &eval4(&e, &qs, &qds, om)[0];
    for i in 0..4 {
        assert!(
            (fs[i] - f[i]).abs() <= 1e-12 * f[i].abs().max(1e-300),
            "{fs:?} {f:?}"
        );
    }
    let mut worst = 0.0f64;
    for (jac, scale, wrt_v) in [(&jq, 1e-4, false), (&jv, 1e-1, true)] {
        let h = 1e-7 * scale;
        let big = jac.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for j in 0..4 {
            let (mut qp, mut qm, mut vp, mut vm) = (q, q, qd, qd);
            if wrt_v {
                vp[j] += h;
                vm[j] -= h;
            } else {
                qp[j] += h;
                qm[j] -= h;
            }
            let fp = &eval4(&e, &qp, &vp, om)[0];
            let fm = &eval4(&e, &qm, &vm, om)[0];
            for i in 0..4 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                worst = worst.max((fd - jac[i * 4 + j]).abs() / big);
            }
        }
    }
    eprintln!("stator Jacobian vs central differences: {worst:e}");
    assert!(worst < TOL_JACOBIAN, "{worst:e}");
}

fn case_model(sets: &[&str]) -> rotorfault::model::Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_rub.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = rotorfault::model::load::load_case(&path, &sets).unwrap();
    rotorfault::model::Model::from_case(&case).unwrap()
}

fn case_run(m: &rotorfault::model::Model) -> rotorfault::run::RunResult {
    let mut s = rotorfault::run::RunSpec::new(2600.0);
    s.node = 3;
    s.transient = 200;
    s.revs = 20;
    s.samples_per_rev = 64;
    // The full model: the stiff-stator limit is compared with the rigid rub to 1e-6 (the
    // reduced fault runs are bounded by their certificate in tests/reduce).
    s.reduce.choice = rotorfault::solve::reduce::ReduceChoice::Off;
    s.initial = rotorfault::solve::Initial::Zero;
    s.lyapunov = false;
    s.floquet = false;
    s.method = rotorfault::solve::Method::Auto(rotorfault::solve::ImplicitOptions::default());
    rotorfault::run::run_point(m, &s).unwrap()
}

/// Through the case file: the stator keys give two DOFs after the shaft's 20, the element
/// reads node 3 and them, the linear model is unchanged (same critical speed), and a very stiff
/// stator (k_s = 1e11 N/m, 1e5 k_c) reproduces the rigid rub's full annular contact force at
/// 2600 r/min: measured relative difference 3.6e-8 (2026-12-15, default rtol 1e-6 of both
/// runs), 5.2e-7 since session 11 (steps quantised to 2^(l/8): the two runs' step sequences
/// differ, and each is accurate to rtol); the series compliance alone would allow
/// k_c/k_s = 8e-6. Bound 2e-6: twice rtol, below the compliance's effect.
#[test]
fn the_case_file_builds_a_flexible_stator_and_its_stiff_limit_is_the_rigid_rub() {
    let stiff = [
        "fault[0].stator_mass=2.0",
        "fault[0].stator_stiffness=1e11",
        "fault[0].stator_damping=50.0",
    ];
    let m = case_model(&stiff);
    assert_eq!(m.ndof, 20);
    assert_eq!(m.ndof_with_stators(), 22);
    assert_eq!(m.stators.len(), 1);
    assert_eq!(m.stators[0].dofs, [20, 21]);
    assert_eq!(m.faults[0].dofs(), &[8, 9, 20, 21]);
    let rigid = case_model(&[]);
    let crit = |m: &rotorfault::model::Model| rotorfault::linear::critical_speeds(m, 100.0, 5000.0);
    assert_eq!(crit(&m).unwrap(), crit(&rigid).unwrap());
    let (a, b) = (case_run(&m), case_run(&rigid));
    let (ca, cb) = (&a.contacts[0], &b.contacts[0]);
    let diff = (ca.max_force_n - cb.max_force_n).abs() / cb.max_force_n;
    eprintln!(
        "stiff stator {} N vs rigid {} N: {diff:e}; {}",
        ca.max_force_n,
        cb.max_force_n,
        a.model.describe()
    );
    assert_eq!((ca.fraction, cb.fraction), (1.0, 1.0));
    assert!(diff < 2e-6, "{diff:e}");
    assert!(a.model.describe().contains("22 DOF"));
}
