//! Nonlinear jump and hysteresis in a run-up (issue 11), on the rub of
//! cases/jeffcott_rub_jump.toml: a reversing `runup --profile` 2000 → 8000 → 2000 r/min.
//!
//! Oracles, closed forms of the FE rotor's synchronous full annular rub (see [`receptances`]),
//! solved in this file with its own dense complex solver:
//! - the run-up rides the stable synchronous rub orbit and drops where it ends, at the fold of
//!   the closed form (where its large and small rub radii meet);
//! - the coast-down stays clear of the stator until the contact-free 1X response reaches the
//!   clearance, where it jumps onto the rub orbit: the speed above the critical where the
//!   linear steady-state amplitude equals δ (grazing).
//!
//! The sweep shifts both jumps late (above the fold going up, below the grazing speed going
//! down). For a slow passage through a saddle-node the delay in the parameter grows as
//! `α^(2/3)` (the normal form `ẋ = εt + x²` escapes at `t ∝ ε^(−1/3)`, so `Δp = εt ∝ ε^(2/3)`;
//! Haberman, *SIAM J. Appl. Math.* 37 (1979)); a contact-free orbit relaxing with the time
//! constant τ = 1/(ζω_n) lags the steady one by `Δp ≈ ατ`. Two rates, α = 200 and 100 r/min/s,
//! are run: the fold delay has its sign and shrinks by 2^(2/3), the grazing delay is ατ, and at
//! the slower rate the hysteresis width is the oracles' within those shifts.

use crate::common;
use common::{cli_json as rotorfault, floats};

const CASE: &str = "cases/jeffcott_rub_jump.toml";
const DELTA: f64 = 3.5e-4;

/// The jumps of a reversing run at `rate` r/min/s, where the 1X amplitude crosses the
/// clearance: on the run-up the first revolution after the largest amplitude that is clear of
/// the stator (the rotor has left the rub orbit), on the coast-down the first in contact.
fn jumps(rate: f64) -> (f64, f64) {
    let t = 6000.0 / rate;
    let prof =
        std::env::temp_dir().join(format!("rotorfault-jump-{}-{rate}.csv", std::process::id()));
    std::fs::write(
        &prof,
        format!("t_s,rpm\n0,2000\n{t},8000\n{},2000\n", 2.0 * t),
    )
    .unwrap();
    let r = rotorfault(&[
        "runup",
        CASE,
        "--profile",
        prof.to_str().unwrap(),
        "--node",
        "3",
    ]);
    std::fs::remove_file(&prof).ok();
    let speed = floats(&r["bode"]["speed_rpm"]);
    let amp = floats(&r["bode"]["amplitude_y"]);
    let seg = r["segments"].as_array().unwrap();
    assert_eq!(seg.len(), 2, "{}", r["segments"]);
    assert_eq!(seg[0]["direction"], "up");
    let revs = |g: &serde_json::Value| {
        let v = floats(&g["revolutions"]);
        v[0] as usize..v[1] as usize
    };
    let (up, down) = (revs(&seg[0]), revs(&seg[1]));
    let top = up
        .clone()
        .max_by(|&a, &b| amp[a].total_cmp(&amp[b]))
        .unwrap();
    let k_up = (top..up.end).find(|&k| amp[k] < DELTA).expect("no drop");
    let k_down = down.clone().find(|&k| amp[k] > DELTA).expect("no rise");
    // Jumps between branches, not wiggles at the clearance: the run-up rode the rub orbit to
    // more than twice the clearance, and 20 revolutions after each crossing the rotor is still
    // on the branch it jumped to.
    assert!(amp[top] > 2.0 * DELTA, "{}", amp[top]);
    assert!(amp[k_up + 20] < DELTA, "up at {}", speed[k_up]);
    assert!(amp[k_down + 20] > DELTA, "down at {}", speed[k_down]);
    (speed[k_up], speed[k_down])
}

/// The grazing speed: above the critical, where the contact-free steady 1X amplitude `|X₀|`
/// falls to δ (bisection on [`receptances`]).
fn grazing_rpm(model: &rotorfault::model::Model) -> f64 {
    let amp = |rpm: f64| {
        receptances(model, rpm * std::f64::consts::PI / 30.0)
            .1
            .norm()
    };
    let (mut a, mut b) = (2800.0, 3400.0);
    assert!(amp(a) > DELTA && amp(b) < DELTA);
    for _ in 0..50 {
        let m = 0.5 * (a + b);
        if amp(m) > DELTA {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

type C = faer::c64;

/// Solve `A x = b` (complex, dense, Gaussian elimination with partial pivoting): the oracle's
/// own solver, sharing no code with the library's.
fn solve(mut a: Vec<Vec<C>>, mut b: Vec<C>) -> Vec<C> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].norm().total_cmp(&a[j][c].norm()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                let v = a[c][k];
                a[r][k] -= f * v;
            }
            let v = b[c];
            b[r] -= f * v;
        }
    }
    let mut x = vec![C::new(0.0, 0.0); n];
    for r in (0..n).rev() {
        let mut v = b[r];
        for k in r + 1..n {
            v -= a[r][k] * x[k];
        }
        x[r] = v / a[r][r];
    }
    x
}

/// The closed form of the FE rotor's synchronous full annular rub. The rotor is axisymmetric,
/// so a forward circular orbit `y + iz = X e^{iΩt}` at the rub node is an exact solution: the
/// contact force is `−g(r)(1 + iμ)X e^{iΩt}`, `g = k_c(1 − δ/r)` (normal plus Coulomb friction
/// against the forward slip, the radial damping idle on a circle), so with the linear forward
/// receptance `H(Ω)` of the node and its contact-free unbalance response `X₀(Ω)`,
/// `X(1 + H g (1 + iμ)) = X₀`, i.e. `F(r, Ω) = r²|1 + H g(r)(1 + iμ)|² − |X₀|² = 0` (the
/// Jeffcott closed form of tests/faults/rub_jeffcott.rs when `H = 1/(k − mΩ² + icΩ)`).
/// Returns `(H, X₀)` at Ω rad/s.
fn receptances(model: &rotorfault::model::Model, omega: f64) -> (C, C) {
    use rotorfault::model::{LinearSupport, NodeDof};
    let (d, k) = model.linear_matrices(omega, LinearSupport::Contact);
    let n = model.ndof;
    let a: Vec<Vec<C>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    C::new(
                        k[(i, j)] - omega * omega * model.m[(i, j)],
                        omega * d[(i, j)],
                    )
                })
                .collect()
        })
        .collect();
    let (dy, dz) = (model.dof(3, NodeDof::Y), model.dof(3, NodeDof::Z));
    let mut f = vec![C::new(0.0, 0.0); n];
    f[dy] = C::new(1.0, 0.0);
    f[dz] = C::new(0.0, -1.0);
    let h = solve(a.clone(), f)[dy];
    let x0 = solve(a, model.unbalance_force(omega))[dy];
    (h, x0)
}

/// The closed form's fold: the largest speed (r/min) at which `F(r, Ω) = 0` has a root on the
/// rub branch, by bisection on Ω of `min_r F < 0` (golden section in r over δ … 5δ).
fn closed_form_fold(model: &rotorfault::model::Model, mu: f64, kc: f64) -> f64 {
    let min_f = |rpm: f64| {
        let w = rpm * std::f64::consts::PI / 30.0;
        let (h, x0) = receptances(model, w);
        let f = |r: f64| {
            let g = kc * (1.0 - DELTA / r);
            r * r * (C::new(1.0, 0.0) + h * C::new(g, g * mu)).norm_sqr() - x0.norm_sqr()
        };
        let (mut a, mut b) = (DELTA * 1.0001, 5.0 * DELTA);
        let gr = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..120 {
            let (x1, x2) = (b - gr * (b - a), a + gr * (b - a));
            if f(x1) < f(x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        f(0.5 * (a + b))
    };
    let (mut a, mut b) = (5000.0, 9000.0);
    assert!(min_f(a) < 0.0 && min_f(b) > 0.0);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if min_f(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// The case's model and its rub's friction and contact stiffness.
fn model() -> (rotorfault::model::Model, f64, f64) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE);
    let case = rotorfault::model::load_case(&path, &[]).unwrap();
    let m = rotorfault::model::Model::from_case(&case).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let v: toml::Value = toml::from_str(&text).unwrap();
    let f = &v["fault"][0];
    assert_eq!(f["clearance"].as_float(), Some(DELTA));
    (
        m,
        f["friction"].as_float().unwrap(),
        f["stiffness"].as_float().unwrap(),
    )
}

#[test]
fn a_run_up_and_a_coast_down_jump_at_the_fold_and_at_grazing() {
    let (m, mu, kc) = model();
    let (nf, ng) = (closed_form_fold(&m, mu, kc), grazing_rpm(&m));
    let c = rotorfault(&["critical", CASE]);
    let zeta = c["damping_ratios"][0].as_f64().unwrap();
    let wn = c["critical_speeds_rpm"][0].as_f64().unwrap() * std::f64::consts::PI / 30.0;
    let tau = 1.0 / (zeta * wn);
    let (up1, down1) = jumps(200.0);
    let (up2, down2) = jumps(100.0);
    let (s_up1, s_up2) = (up1 - nf, up2 - nf);
    let (s_dn1, s_dn2) = (ng - down1, ng - down2);
    let r_up = s_up1 / s_up2;
    eprintln!(
        "measured: fold {nf:.2} r/min, grazing {ng:.2} r/min (hysteresis {:.1}), τ {tau:.4} s; \
         at 200 r/min/s jumps {up1:.1} (+{s_up1:.1}) and {down1:.1} (−{s_dn1:.1}, ατ \
         {:.1}); at 100 r/min/s {up2:.1} (+{s_up2:.1}) and {down2:.1} (−{s_dn2:.1}, ατ {:.1}); \
         fold delay ratio {r_up:.3} (2^(2/3) = 1.587); width {:.1}",
        nf - ng,
        200.0 * tau,
        100.0 * tau,
        up2 - down2
    );
    // Late in both directions going up, the more so the faster: the saddle-node delay.
    assert!(s_up2 > 0.0 && s_up1 > s_up2, "{s_up1} {s_up2}");
    assert!(
        (r_up / 2f64.powf(2.0 / 3.0) - 1.0).abs() < TOL_RATIO_UP,
        "{r_up}"
    );
    assert!(s_up2 / nf < TOL_SHIFT_UP, "{s_up2}");
    // Going down, the lag ατ of the contact-free orbit, to the resolution of the Bode data
    // (one revolution, α·60/N r/min: 3.9 and 2.0 r/min; measured 0.85 and 0.21 r/min off).
    for (rate, s) in [(200.0, s_dn1), (100.0, s_dn2)] {
        let rev = rate * 60.0 / ng;
        assert!(
            (s - rate * tau).abs() < rev,
            "{rate}: {s} vs {}",
            rate * tau
        );
    }
    // Hysteresis: at the slower rate, its width is the closed form's within the shifts allowed.
    let w = up2 - down2;
    let allowed = TOL_SHIFT_UP * nf + 100.0 * tau + 100.0 * 60.0 / ng;
    assert!(
        (w - (nf - ng)).abs() < allowed,
        "{w} vs {} ± {allowed}",
        nf - ng
    );
}

/// The fold delay ratio between 200 and 100 r/min/s against 2^(2/3): measured 1.580, 0.44 %
/// off (2026-12-15); the one-revolution resolution of the jump speed (0.8 r/min of a 41.5 r/min
/// delay) alone allows about 3 %.
const TOL_RATIO_UP: f64 = 0.05;
/// Fold delay at 100 r/min/s, relative to the fold speed: measured 41.5 r/min of 7302.8,
/// 5.7e-3 (2026-12-15); 3×.
const TOL_SHIFT_UP: f64 = 0.017;
