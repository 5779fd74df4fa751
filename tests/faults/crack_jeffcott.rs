//! The breathing crack on the FE Jeffcott case (tests/cases/jeffcott_crack.toml) against an
//! independent 2-DOF Jeffcott ODE integrated here by RK4 at a small step: no code shared with
//! the FE model or the crack element beyond the depth → loss-ratio function.
//!
//! The reduced model: the case is statically determinate (pinned-pinned on springs, point
//! disc, shaft mass 2e-4 of the disc's), so its disc flexibility in a bending plane whose
//! element 2 has `EI(1 − dk)` is exactly
//! `c(dk) = L³/(48EI) + 1/(2k_b) + c_el dk/(1 − dk)`, `c_el = (x₂³ − x₁³)/(12EI)`
//! (unit-load method, moment `x/2` per unit load). In the crack frame the Mayes law gives
//! `k_ξ = 1/c(dk_ξ h)`, `k_η = 1/c(dk_η h)`, `h = (1 − cos ψ)/2`; with `k_s = 48EI/L³` (the
//! Rayleigh `βK` of the healthy shaft) the disc obeys
//! `m ẍ + (α m + β k_s) ẋ + R(ψ) diag(k_ξ, k_η) R(ψ)ᵀ x = (−m g, 0)`.

use faer::{c64, Mat};
use rotorfault::fault::crack::compliance::loss_ratios;
use rotorfault::linalg::solve_complex;
use rotorfault::model::{load_case, Case, Model, NodeDof};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::runup::{run_runup, RunupSpec};
use rotorfault::solve::{ImplicitOptions, Method};
use std::f64::consts::PI;
use std::path::Path;

const CASE: &str = "tests/cases/jeffcott_crack.toml";
const DISC: usize = 3;

fn case() -> Case {
    load_case(&Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE), &[]).unwrap()
}

fn with_fault(set: &[&str]) -> Case {
    let sets: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_case(&Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE), &sets).unwrap()
}

/// Disc flexibility (y) of the model's own linear stiffness: `K u = e_y(disc)`.
fn model_flexibility(model: &Model) -> f64 {
    let n = model.ndof;
    let k = Mat::<c64>::from_fn(n, n, |i, j| c64::new(model.k[(i, j)], 0.0));
    let mut e = vec![c64::new(0.0, 0.0); n];
    let d = model.dof(DISC, NodeDof::Y);
    e[d] = c64::new(1.0, 0.0);
    solve_complex(&k, &e).unwrap()[d].re
}

/// The healthy static deflection of the disc, `K⁻¹ f_gravity` (shaft weight included).
fn static_deflection(model: &Model) -> f64 {
    let n = model.ndof;
    let k = Mat::<c64>::from_fn(n, n, |i, j| c64::new(model.k[(i, j)], 0.0));
    let f: Vec<c64> = model
        .gravity_force()
        .iter()
        .map(|&v| c64::new(v, 0.0))
        .collect();
    solve_complex(&k, &f).unwrap()[model.dof(DISC, NodeDof::Y)].re
}

/// The Jeffcott parameters of the case, from its numbers by the closed forms of the module
/// documentation: (m, α, g, c0, c_el, dk_ξ, dk_η).
struct Jeffcott {
    m: f64,
    /// Damping coefficient α m + β 48EI/L³ (N·s/m).
    c: f64,
    g: f64,
    c0: f64,
    c_el: f64,
    dk: (f64, f64),
    /// Gasch hinge on the angle (open while `cos ψ < 0`) instead of the Mayes cosine.
    gasch: bool,
}

fn jeffcott(case: &Case, depth: f64) -> Jeffcott {
    let row = &case.shaft[0];
    let mat = &case.material[0];
    let ei = mat.e * PI * row.od.powi(4) / 64.0;
    let span = row.length * row.n as f64;
    let kb = case.bearing[0].linear().expect("a linear bearing").kyy;
    let (x1, x2) = (row.length, 2.0 * row.length);
    Jeffcott {
        m: case.disc[0].mass.unwrap(),
        c: {
            let d = case.damping.as_ref().unwrap();
            let m = case.disc[0].mass.unwrap();
            d.alpha.unwrap() * m + d.beta.unwrap() * 48.0 * ei / span.powi(3)
        },
        g: case.gravity.as_ref().unwrap().g,
        c0: span.powi(3) / (48.0 * ei) + 1.0 / (2.0 * kb),
        c_el: (x2.powi(3) - x1.powi(3)) / (12.0 * ei),
        dk: loss_ratios(depth, row.od, row.length, mat.nu),
        gasch: false,
    }
}

impl Jeffcott {
    fn stiffness(&self, dk: f64) -> f64 {
        1.0 / (self.c0 + self.c_el * dk / (1.0 - dk))
    }

    /// `ẍ` of the disc at rotor angle `psi`.
    fn accel(&self, psi: f64, x: [f64; 4]) -> [f64; 2] {
        let h = if self.gasch {
            if psi.cos() < 0.0 {
                1.0
            } else {
                0.0
            }
        } else {
            0.5 * (1.0 - psi.cos())
        };
        let (kx, ke) = (self.stiffness(self.dk.0 * h), self.stiffness(self.dk.1 * h));
        let (s, c) = psi.sin_cos();
        let xi = c * x[0] + s * x[1];
        let eta = -s * x[0] + c * x[1];
        let (fx, fe) = (kx * xi, ke * eta);
        let fy = c * fx - s * fe;
        let fz = s * fx + c * fe;
        [
            (-fy - self.c * x[2] - self.m * self.g) / self.m,
            (-fz - self.c * x[3]) / self.m,
        ]
    }

    /// RK4 from the healthy static sag over `transient + revs` revolutions at `omega`, `steps`
    /// per revolution; the recorded `(y, z)` of the last `revs`.
    fn integrate(&self, omega: f64, transient: usize, revs: usize, steps: usize) -> Vec<[f64; 2]> {
        let dt = 2.0 * PI / omega / steps as f64;
        let f = |t: f64, x: [f64; 4]| {
            let a = self.accel(omega * t, x);
            [x[2], x[3], a[0], a[1]]
        };
        let mut x = [-self.m * self.g * self.c0, 0.0, 0.0, 0.0];
        let mut out = Vec::with_capacity(revs * steps);
        let total = (transient + revs) * steps;
        for k in 0..total {
            if k >= transient * steps {
                out.push([x[0], x[1]]);
            }
            let t = k as f64 * dt;
            let k1 = f(t, x);
            let add = |a: [f64; 4], b: [f64; 4], s: f64| std::array::from_fn(|i| a[i] + s * b[i]);
            let k2 = f(t + 0.5 * dt, add(x, k1, 0.5 * dt));
            let k3 = f(t + 0.5 * dt, add(x, k2, 0.5 * dt));
            let k4 = f(t + dt, add(x, k3, dt));
            x = std::array::from_fn(|i| {
                x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        out
    }
}

/// Amplitude of order `o` of samples taken `n` per revolution over whole revolutions.
fn order_amplitude(x: &[f64], n: usize, o: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let a = o * 2.0 * PI * k as f64 / n as f64;
        re += v * a.cos();
        im -= v * a.sin();
    }
    2.0 * re.hypot(im) / x.len() as f64
}

fn run_spec(speed_rpm: f64) -> RunSpec {
    let mut s = RunSpec::new(speed_rpm);
    s.transient = 60;
    s.revs = 40;
    s.samples_per_rev = 64;
    s.node = DISC;
    s.lyapunov = false;
    s.floquet = false;
    s.method = Method::Auto(ImplicitOptions {
        rtol: 1e-7,
        atol: 1e-12,
        h_max: None,
    });
    s
}

/// The FE 2X amplitudes (y, z) at the disc at `speed_rpm`.
fn fe_2x(case: &Case, speed_rpm: f64) -> (f64, f64) {
    let model = Model::from_case(case).unwrap();
    let r = run_point(&model, &run_spec(speed_rpm)).unwrap();
    assert_eq!(r.method, "implicit");
    (
        order_amplitude(&r.y, 64, 2.0),
        order_amplitude(&r.z, 64, 2.0),
    )
}

/// Half the first critical speed (r/min) from the model's own disc flexibility, checked
/// against the closed form first: measured agreement 6e-11 relative (the element is exact for
/// point loads); 1e-9.
fn half_critical(case: &Case) -> f64 {
    let model = Model::from_case(case).unwrap();
    let j = jeffcott(case, 0.3);
    let c = model_flexibility(&model);
    assert!(
        (c / j.c0 - 1.0).abs() < 1e-9,
        "model {c:e} vs closed form {:e}",
        j.c0
    );
    let omega1 = (1.0 / (c * j.m)).sqrt();
    0.5 * omega1 * 30.0 / PI
}

/// The parametric 2X at Ω = ω1/2 (Mayes law on the angle, gravity only): FE vs Jeffcott RK4
/// at 4096 steps/rev. Measured difference 0.085 % in y, 0.084 % in z (2026-12-15; the shaft's
/// mass, 2e-4 of the disc's, and the implicit tolerance); tolerance 0.3 %, inside the 2 %.
const TOL_2X: f64 = 3e-3;

#[test]
fn parametric_2x_at_half_critical_matches_the_jeffcott_ode() {
    let case = case();
    let n_half = half_critical(&case);
    let omega = n_half * PI / 30.0;
    let (fy, fz) = fe_2x(&case, n_half);
    let j = jeffcott(&case, 0.3);
    let xs = j.integrate(omega, 60, 40, 4096);
    let ys: Vec<f64> = xs.iter().map(|x| x[0]).collect();
    let zs: Vec<f64> = xs.iter().map(|x| x[1]).collect();
    let (jy, jz) = (
        order_amplitude(&ys, 4096, 2.0),
        order_amplitude(&zs, 4096, 2.0),
    );
    let (ey, ez) = ((fy / jy - 1.0).abs(), (fz / jz - 1.0).abs());
    eprintln!(
        "measured: crack_jeffcott 2X at {n_half:.1} r/min: FE y {fy:e} z {fz:e}, Jeffcott y {jy:e} z {jz:e}; rel {ey:e} {ez:e}"
    );
    assert!(jy > 1e-6, "the 2X must be a real line: {jy:e}");
    assert!(ey < TOL_2X && ez < TOL_2X, "{ey:e} {ez:e}");
}

/// The same 2X with the crack angle moved: the parametric 2X does not depend on it. Measured
/// spread 1.3e-9 relative (the integrator's tolerance); 5e-9.
#[test]
fn parametric_2x_is_independent_of_the_crack_angle() {
    let n_half = half_critical(&case());
    let a = fe_2x(&with_fault(&["fault[0].angle_deg=0"]), n_half);
    let b = fe_2x(&with_fault(&["fault[0].angle_deg=73"]), n_half);
    let rel = (a.0 / b.0 - 1.0).abs().max((a.1 / b.1 - 1.0).abs());
    eprintln!("measured: crack_jeffcott 2X at 0° {a:?}, at 73° {b:?}: {rel:e}");
    assert!(rel < 5e-9, "{rel:e}");
}

/// Deeper cracks give a larger 2X, with either breathing law and either opening criterion;
/// a crack of depth 1e-3 gives a 2X below 1e-6 of the sag (measured 3.3e-7) and leaves the
/// mean deflection at the healthy static deflection `K⁻¹ f_gravity` of the model: the healthy
/// limit is the linear model.
#[test]
fn the_2x_grows_with_depth_and_vanishes_with_it() {
    let n_half = half_critical(&case());
    for (law, br) in [
        ("mayes", "angle"),
        ("mayes", "response"),
        ("gasch", "response"),
    ] {
        let mut last = 0.0;
        for depth in [0.1, 0.2, 0.3, 0.4] {
            let c = with_fault(&[
                &format!("fault[0].law={law}"),
                &format!("fault[0].breathing={br}"),
                &format!("fault[0].depth={depth}"),
            ]);
            let (y, _) = fe_2x(&c, n_half);
            eprintln!("{law} {br} depth {depth}: 2X y {y:e}");
            assert!(y > last, "{law} {br}: 2X {y:e} at depth {depth} ≤ {last:e}");
            last = y;
        }
    }
    let c = with_fault(&["fault[0].depth=0.001"]);
    let model = Model::from_case(&c).unwrap();
    let r = run_point(&model, &run_spec(n_half)).unwrap();
    let sag = static_deflection(&model);
    let mean = r.y.iter().sum::<f64>() / r.y.len() as f64;
    let a2 = order_amplitude(&r.y, 64, 2.0);
    eprintln!("measured: crack_jeffcott depth 1e-3: 2X {a2:e}, mean {mean:e} vs sag {sag:e}");
    assert!(a2 < 1e-6 * sag.abs(), "{a2:e}");
    // Measured 1.4e-8 relative (the crack's own mean softening and the integrator); 5e-8.
    assert!((mean / sag - 1.0).abs() < 5e-8, "{mean:e} vs {sag:e}");
}

/// Response-dependent opening with a weight-dominated sag (40 µm against a 2X of 10 µm)
/// stays near the angle law: measured 2X difference 0.47 % (the tension side follows the
/// whirl a little); 1.5 %.
#[test]
fn response_breathing_is_near_the_angle_law_under_a_heavy_sag() {
    let n_half = half_critical(&case());
    let a = fe_2x(&with_fault(&["fault[0].breathing=angle"]), n_half);
    let r = fe_2x(&with_fault(&["fault[0].breathing=response"]), n_half);
    let rel = (r.0 / a.0 - 1.0).abs();
    eprintln!("measured: crack_jeffcott 2X angle {a:?}, response {r:?}: {rel:e}");
    assert!(rel < 0.015, "{rel:e}");
}

/// The signature in a run-up from 1100 to 2900 r/min at 100 r/min/s: the 2X amplitude peaks
/// near half the first critical, the 3X near a third of it. Measured peaks at 2353 and
/// 1573 r/min, −0.2 % and +0.1 % off N1/2 = 2358 and N1/3 = 1572 (the sweep lag of a run-up
/// and the crack's own softening pull opposite ways); tolerance 1 %.
#[test]
fn a_run_up_shows_2x_and_3x_at_half_and_a_third_of_the_critical() {
    let case = case();
    let n1 = 2.0 * half_critical(&case);
    let model = Model::from_case(&case).unwrap();
    let spec = RunupSpec {
        from_rpm: 1100.0,
        to_rpm: 2900.0,
        rate_rpm_per_s: 100.0,
        node: DISC,
        samples_per_rev: 64,
        implicit: ImplicitOptions::default(),
        orders: vec![2.0, 3.0],
        profile_rpm: None,
        subharmonics: false,
    };
    let r = run_runup(&model, &spec, |_| {}).unwrap();
    for (o, want) in [(0usize, n1 / 2.0), (1, n1 / 3.0)] {
        let t = &r.orders[o];
        let top = t
            .peaks
            .iter()
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .unwrap_or_else(|| panic!("no {}X peak", t.order));
        let rel = top.speed_rpm / want - 1.0;
        eprintln!(
            "measured: crack_jeffcott {}X peak at {:.0} r/min ({:.3} µm), expected {want:.0}: {rel:+.3}",
            t.order,
            top.speed_rpm,
            top.amplitude * 1e6
        );
        assert!(rel.abs() < 0.01, "{}X: {rel}", t.order);
        // The peak is a resonance: well above the same order away from it.
        let far = t.y.amplitude[0].max(*t.y.amplitude.last().unwrap());
        assert!(
            top.amplitude > 3.0 * far,
            "{}X {:e} vs {far:e}",
            t.order,
            top.amplitude
        );
    }
}

/// FE amplitudes (y, z) of order `o` at the disc at `speed_rpm`.
fn fe_order(case: &Case, speed_rpm: f64, o: f64) -> (f64, f64) {
    let model = Model::from_case(case).unwrap();
    let r = run_point(&model, &run_spec(speed_rpm)).unwrap();
    (order_amplitude(&r.y, 64, o), order_amplitude(&r.z, 64, o))
}

/// Jeffcott RK4 amplitudes (y, z) of order `o` at `omega` (4096 steps per revolution: the
/// hinge's switches at ψ = ±π/2 fall on step boundaries).
fn jeffcott_order(j: &Jeffcott, omega: f64, o: f64) -> (f64, f64) {
    let xs = j.integrate(omega, 60, 40, 4096);
    let ys: Vec<f64> = xs.iter().map(|x| x[0]).collect();
    let zs: Vec<f64> = xs.iter().map(|x| x[1]).collect();
    (order_amplitude(&ys, 4096, o), order_amplitude(&zs, 4096, o))
}

/// The 3X at Ω = ω1/3 of a Gasch hinge breathing under the weight is elliptic, far larger
/// across the weight (z) than along it (y), on an isotropic rotor; the Mayes cosine's is
/// circular. The same in the independent Jeffcott ODE, so it is the hinge's physics, not the
/// FE crack element's: with `D(ψ) = Σ I + Δ [[cos 2ψ, sin 2ψ], [sin 2ψ, −cos 2ψ]]`
/// (`Σ, Δ = (dk_ξ ± dk_η)/2`) acting on the sag `(−s, 0)`, the vertical force is
/// `−s h (Σ + Δ cos 2ψ)` and the horizontal `−s h Δ sin 2ψ`. The hinge `h = 1/2 − (2/π)(cos ψ −
/// cos 3ψ/3 + cos 5ψ/5 − …)` has a 3X of its own, which acts on Σ in y only and nearly cancels
/// the 3X that the anisotropy Δ mixes out of h's 1X and 5X; in z only the latter is left. The
/// cosine has no 3X, so its 3X is `Δ/4` in both directions: circular. With equal losses
/// (Δ = 0) the hinge's 3X is purely vertical.
///
/// Measured (2026-12-15, a/D = 0.3): FE against the ODE 0.060 % in y, 0.083 % in z (tolerance
/// 0.3 %, as the 2X's); z/y = 10.83 for the hinge in both, 1.0006 for the cosine (band 5 %);
/// equal losses z/y = 7e-18 (bound 1e-2).
#[test]
fn the_hinges_3x_is_elliptic_across_the_weight_in_the_fe_model_and_the_ode() {
    let case = with_fault(&["fault[0].law=gasch"]);
    let n3 = 2.0 * half_critical(&case) / 3.0;
    let omega = n3 * PI / 30.0;
    let (fy, fz) = fe_order(&case, n3, 3.0);
    let mut j = jeffcott(&case, 0.3);
    j.gasch = true;
    let (jy, jz) = jeffcott_order(&j, omega, 3.0);
    let (ey, ez) = ((fy / jy - 1.0).abs(), (fz / jz - 1.0).abs());
    eprintln!(
        "measured: crack_jeffcott hinge 3X at {n3:.1} r/min: FE y {fy:e} z {fz:e} (z/y {:.3}), ODE y {jy:e} z {jz:e} \
         (z/y {:.3}); rel {ey:e} {ez:e}",
        fz / fy,
        jz / jy
    );
    assert!(ey < TOL_2X && ez < TOL_2X, "{ey:e} {ez:e}");
    assert!(
        fz / fy > 2.0,
        "the hinge's 3X is wider across the weight: {}",
        fz / fy
    );
    // The cosine: circular.
    let (my, mz) = fe_order(&with_fault(&["fault[0].law=mayes"]), n3, 3.0);
    eprintln!(
        "measured: crack_jeffcott cosine 3X: FE y {my:e} z {mz:e} (z/y {:.4})",
        mz / my
    );
    assert!((mz / my - 1.0).abs() < 0.05, "{}", mz / my);
    // Equal losses: the hinge's 3X is vertical.
    let mean = 0.5 * (j.dk.0 + j.dk.1);
    j.dk = (mean, mean);
    let (iy, iz) = jeffcott_order(&j, omega, 3.0);
    eprintln!("measured: crack_jeffcott equal losses: ODE 3X y {iy:e} z {iz:e}");
    assert!(iz < 1e-2 * iy, "{iz:e} vs {iy:e}");
}
