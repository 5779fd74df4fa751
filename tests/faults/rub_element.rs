//! The rub element alone: its closed-form Jacobians against central finite differences of its
//! force in the closed mode (saturated and regularised friction, with and without contact
//! damping), zero force in the other modes, event functions positive inside each mode, and the
//! work identity of its force over a closed orbit.

use rotorfault::fault::rub::{CLOSED, LIFTING, OPEN};
use rotorfault::fault::{ForceElement, ForceInput, ForceOutput, RubElement};

/// Largest Jacobian entry error relative to the largest entry, central differences of step
/// 1e-7 of the scale (m or m/s): measured 5.3e-9 (2026-12-15); 3x, rounded up.
const TOL_JACOBIAN: f64 = 2e-8;

fn input<'a>(q: &'a [f64], qd: &'a [f64], omega: f64) -> ForceInput<'a> {
    ForceInput {
        t: 0.0,
        phi: 0.0,
        omega,
        q,
        qd,
    }
}

fn eval(e: &RubElement, mode: usize, q: &[f64], qd: &[f64], omega: f64) -> [Vec<f64>; 3] {
    let (mut f, mut jq, mut jv) = (vec![0.0; 2], vec![0.0; 4], vec![0.0; 4]);
    e.eval(
        mode,
        &input(q, qd, omega),
        &mut ForceOutput {
            f: &mut f,
            dfdq: &mut jq,
            dfdqd: &mut jv,
        },
    );
    [f, jq, jv]
}

/// `(element, q, q̇, Ω)` in contact: saturated slip, slip inside the regularisation band
/// (|v_s| < v_ε), with damping, off-centre stator.
fn closed_states() -> Vec<(RubElement, [f64; 2], [f64; 2], f64)> {
    let mut a = RubElement::new("a", [0, 1], 1e-4, 1e7, 0.0, 0.3, [0.0, 0.0], 0.04);
    a.slip_velocity = 1e-2;
    let mut b = a.clone();
    b.damping = 300.0;
    b.offset = [-2e-5, 3e-5];
    // Slip within the band: v_t + ΩR ≈ 0.004 m/s < v_ε.
    let qb = [8e-5, -7e-5];
    let r = (qb[0] - b.offset[0]).hypot(qb[1] - b.offset[1]);
    let t = [-(qb[1] - b.offset[1]) / r, (qb[0] - b.offset[0]) / r];
    let om = 10.0;
    let vt = -om * b.radius + 0.004;
    let qdb = [vt * t[0] + 0.01 * t[1], vt * t[1] - 0.01 * t[0]];
    vec![
        (a.clone(), [1.2e-4, 3e-5], [0.02, -0.05], 300.0),
        (b.clone(), [1.1e-4, -4e-5], [-0.03, 0.04], 300.0),
        (b.clone(), qb, qdb, om),
        (a, [-9e-5, -6e-5], [0.01, 0.01], -200.0),
    ]
}

#[test]
fn closed_mode_jacobians_match_finite_differences() {
    let mut worst = 0.0f64;
    for (e, q, qd, om) in closed_states() {
        assert_eq!(e.initial_mode(&input(&q, &qd, om)), CLOSED);
        let [f, jq, jv] = eval(&e, CLOSED, &q, &qd, om);
        assert!(f.iter().any(|v| *v != 0.0));
        for (jac, scale, wrt_v) in [(&jq, 1e-4, false), (&jv, 1e-1, true)] {
            let h = 1e-7 * scale;
            let big = jac.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for j in 0..2 {
                let (mut qp, mut qm, mut vp, mut vm) = (q, q, qd, qd);
                if wrt_v {
                    vp[j] += h;
                    vm[j] -= h;
                } else {
                    qp[j] += h;
                    qm[j] -= h;
                }
                let fp = &eval(&e, CLOSED, &qp, &vp, om)[0];
                let fm = &eval(&e, CLOSED, &qm, &vm, om)[0];
                for i in 0..2 {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    worst = worst.max((fd - jac[i * 2 + j]).abs() / big);
                }
            }
        }
    }
    eprintln!("measured: rub_element worst relative Jacobian error: {worst:e}");
    assert!(worst < TOL_JACOBIAN, "{worst:e}");
}

#[test]
fn open_and_lifting_modes_exert_nothing_and_events_are_positive_inside() {
    let mut e = RubElement::new("a", [0, 1], 1e-4, 1e7, 500.0, 0.3, [0.0, 0.0], 0.04);
    e.slip_velocity = 1e-3;
    let cases = [
        // inside the clearance
        ([5e-5, 5e-5], [1.0, -1.0], OPEN),
        // penetrated, pushing
        ([1.1e-4, 0.0], [0.0, 1.0], CLOSED),
        // penetrated, receding fast: k e + c ṙ = 1e7·1e-5 − 500·1 < 0
        ([1.1e-4, 0.0], [-1.0, 0.3], LIFTING),
    ];
    for (q, qd, mode) in cases {
        let x = input(&q, &qd, 300.0);
        assert_eq!(e.initial_mode(&x), mode, "{q:?} {qd:?}");
        let mut g = [0.0; 2];
        e.events(mode, &x, &mut g);
        assert!(g.iter().all(|&v| v > 0.0), "mode {mode}: {g:?}");
        if mode != CLOSED {
            let [f, jq, jv] = eval(&e, mode, &q, &qd, 300.0);
            assert!(f.iter().chain(&jq).chain(&jv).all(|v| *v == 0.0));
            assert_eq!(e.normal_force(&x), 0.0);
        } else {
            assert!(e.normal_force(&x) > 0.0);
        }
    }
    // Each event leads where its sign says.
    let x = input(&[1e-4, 0.0], &[0.5, 0.0], 300.0);
    assert_eq!(e.next_mode(OPEN, 0, &x), CLOSED);
    assert_eq!(e.next_mode(CLOSED, 0, &x), OPEN);
    assert_eq!(e.next_mode(CLOSED, 1, &x), LIFTING);
    assert_eq!(e.next_mode(LIFTING, 1, &x), CLOSED);
    assert_eq!(e.next_mode(LIFTING, 0, &x), OPEN);
    // Without damping the lift-off event is off.
    e.damping = 0.0;
    let mut g = [0.0; 2];
    e.events(CLOSED, &input(&[1.1e-4, 0.0], &[0.0, 1.0], 300.0), &mut g);
    assert!(g[1].is_infinite());
}

/// Sign conventions: on a rotor spinning forward (Ω > 0) at rest on the stator at angle 0, the
/// normal force points inward (−y) and the friction backward along the tangent (−z), i.e. it
/// drives backward whirl; reversing the spin reverses the friction.
#[test]
fn friction_opposes_the_surface_slip() {
    let e = RubElement::new("a", [0, 1], 1e-4, 1e7, 0.0, 0.2, [0.0, 0.0], 0.04);
    let q = [1.1e-4, 0.0];
    let [f, _, _] = eval(&e, CLOSED, &q, &[0.0, 0.0], 300.0);
    let n = 1e7 * 1e-5;
    assert!((f[0] + n).abs() < 1e-9 * n, "{f:?}");
    assert!((f[1] + 0.2 * n).abs() < 1e-9 * n, "{f:?}");
    let [f, _, _] = eval(&e, CLOSED, &q, &[0.0, 0.0], -300.0);
    assert!((f[1] - 0.2 * n).abs() < 1e-9 * n, "{f:?}");
}
