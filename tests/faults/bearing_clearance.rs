//! The clearance bearing (`[[bearing]] model = "clearance"`): with no gap it is the linear
//! bearing (implicit run of the element against the exact propagator of the linear model); a
//! Jeffcott orbit inside the gap of a bumper bearing is the free orbit; beyond it the contact
//! events switch the law and bound the orbit.

use rotorfault::model::load::load_case_str;
use rotorfault::model::Model;
use rotorfault::run::{run_point, RunResult, RunSpec};
use rotorfault::solve::{ImplicitOptions, Initial, Method};

/// A Jeffcott rotor: Ø10 mm shaft of 4 elements, a disc at node 3, bearings at 1 and 5
/// (`ends` is their model block), and `extra` appended.
fn jeffcott(ends: &str, extra: &str, gravity: bool) -> Model {
    let text = format!(
        r#"
name = "jeffcott-clearance"
[[material]]
name = "steel"
E = 2.07e11
rho = 7850.0
[[shaft]]
length = 0.1
od = 0.01
material = "steel"
n = 4
[[disc]]
node = 3
od = 0.075
id = 0.01
width = 0.025
material = "steel"
[[bearing]]
node = 1
{ends}
[[bearing]]
node = 5
{ends}
[[unbalance]]
node = 3
mr = 2e-6
[damping]
alpha = 2.0
beta = 1e-5
[gravity]
enabled = {gravity}
{extra}
"#
    );
    Model::from_case(&load_case_str(&text, "jeffcott", &[]).unwrap()).unwrap()
}

const LINEAR: &str = "kyy = 2e6\nkzz = 1e6\nkyz = 1e5\ncyy = 300.0\nczz = 200.0";

fn spec(method: Method, revs: usize) -> RunSpec {
    let mut s = RunSpec::new(2400.0);
    s.node = 3;
    s.transient = 0;
    s.revs = revs;
    s.samples_per_rev = 64;
    // The full model: these checks compare the contact's physics with linear runs to 1e-10
    // (the reduced fault runs are bounded by their certificate in tests/reduce).
    s.reduce.choice = rotorfault::solve::reduce::ReduceChoice::Off;
    s.initial = Initial::Zero;
    s.lyapunov = false;
    s.floquet = false;
    s.method = method;
    s
}

fn implicit() -> Method {
    Method::Implicit(ImplicitOptions {
        rtol: 1e-9,
        atol: 1e-13,
        h_max: None,
    })
}

/// Largest distance between the recorded samples of two runs over the orbit size.
fn difference(a: &RunResult, b: &RunResult) -> f64 {
    let size = a.peak_to_peak[0].hypot(a.peak_to_peak[1]);
    a.y.iter()
        .zip(&a.z)
        .zip(b.y.iter().zip(&b.z))
        .map(|((ya, za), (yb, zb))| (ya - yb).hypot(za - zb) / size)
        .fold(0.0, f64::max)
}

fn max_radius(r: &RunResult) -> f64 {
    r.y.iter()
        .zip(&r.z)
        .map(|(y, z)| y.hypot(*z))
        .fold(0.0, f64::max)
}

#[test]
fn zero_gap_is_the_linear_bearing() {
    let linear = jeffcott(LINEAR, "", true);
    let zero_gap = jeffcott(
        &format!("model = \"clearance\"\nradial_clearance = 0.0\n{LINEAR}"),
        "",
        true,
    );
    assert!(zero_gap.has_faults() && !linear.has_faults());
    let a = run_point(&linear, &spec(Method::Exact, 40)).unwrap();
    let b = run_point(
        &zero_gap,
        &spec(
            Method::Auto(ImplicitOptions {
                rtol: 1e-9,
                atol: 1e-13,
                h_max: None,
            }),
            40,
        ),
    )
    .unwrap();
    assert_eq!((a.method, b.method), ("exact", "implicit"));
    let d = difference(&a, &b);
    eprintln!("zero gap vs linear: {d:e} of the orbit size");
    // Measured 3.7e-11 (the implicit integrator at rtol 1e-9).
    assert!(d < 1.2e-10, "{d:e}");
}

/// A bumper bearing at the disc with a gap wider than the free orbit never touches: the run is
/// the run without it. With a gap inside the free orbit the contact bounds the orbit.
#[test]
fn orbit_inside_the_gap_is_free_and_contact_bounds_it() {
    let bumper = |gap: f64| {
        format!(
            "[[bearing]]\nnode = 3\nmodel = \"clearance\"\nradial_clearance = {gap:e}\nkyy = 1e8\nkzz = 1e8\ncyy = 50.0\nczz = 50.0"
        )
    };
    let free = run_point(&jeffcott(LINEAR, "", false), &spec(Method::Exact, 60)).unwrap();
    let r_free = max_radius(&free);
    eprintln!("free orbit: max radius {r_free:e} m");
    let wide = run_point(
        &jeffcott(LINEAR, &bumper(2.0 * r_free), false),
        &spec(implicit(), 60),
    )
    .unwrap();
    let d = difference(&free, &wide);
    eprintln!("gap 2x the orbit: {d:e} of the orbit size");
    // Measured 4.5e-11 (integrator tolerance); nothing touches.
    assert!(d < 1.5e-10, "{d:e}");
    let gap = 0.5 * r_free;
    let tight = run_point(
        &jeffcott(LINEAR, &bumper(gap), false),
        &spec(implicit(), 60),
    )
    .unwrap();
    let r = max_radius(&tight);
    eprintln!("gap half the orbit: max radius {r:e} m (gap {gap:e})");
    // Contact: beyond the gap, well inside the free orbit (the bumper is 50x the bearings;
    // measured 9.87e-6 m for a gap of 9.84e-6 m and a free orbit of 1.97e-5 m).
    assert!(
        r > gap && r < 0.8 * r_free,
        "{r:e} vs gap {gap:e}, free {r_free:e}"
    );
}

/// Under gravity each journal of `cases/jeffcott_clearance.toml` sinks `W/k` into its gap (W
/// half the weight): `ρ/δ = 1 + W/(kδ)`, and the tangent is radial `k`, tangential
/// `k (1 − δ/ρ)`.
#[test]
fn static_journal_sinks_load_over_stiffness_into_the_gap() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_clearance.toml");
    let case = rotorfault::model::load::load_case(&path, &[]).unwrap();
    let m = Model::from_case(&case).unwrap();
    let w = -0.5 * m.gravity_force().iter().sum::<f64>();
    let (k, delta) = (2e6, 2e-5);
    let eq = m.equilibrium(2400.0 * std::f64::consts::PI / 30.0).unwrap();
    for b in &eq.bearings {
        let ratio = b.eccentricity_ratio.unwrap();
        let expect = 1.0 + w / (k * delta);
        let kt = k * (1.0 - 1.0 / ratio);
        eprintln!(
            "ρ/δ {ratio:.12} (closed form {expect:.12}, diff {:e}), kzz {:.6e} ({kt:.6e})",
            ratio - expect,
            b.coefficients.kzz
        );
        // Measured 2.2e-16 (one rounding; the law is linear in contact along y).
        assert!((ratio - expect).abs() < 1e-14, "{ratio} vs {expect}");
        assert!((b.coefficients.kyy - k).abs() < 1e-6 * k);
        assert!((b.coefficients.kzz - kt).abs() < 1e-6 * kt);
        assert!(b.attitude_deg.abs() < 1e-6);
    }
}

/// A clearance bearing is a contact element: a run reports its contact fraction and force
/// series and the gap circle of the recorded node (for the orbit figure). The force series is
/// checked against the law written here from the recorded motion, `|K d + C ḋ|` with
/// `d = r(1 − δ/ρ)`, `ḋ = ṙ(1 − δ/ρ) + r δ (r·ṙ)/ρ³` beyond the gap and 0 inside; measured
/// 6.5e-14 of the largest force (2026-12-15: rounding of the same law evaluated another way,
/// dual numbers there); 3x.
#[test]
fn the_clearance_bearing_reports_its_contact_and_circle() {
    let bumper = |gap: f64| {
        format!(
            "[[bearing]]\nnode = 3\nmodel = \"clearance\"\nradial_clearance = {gap:e}\nkyy = 1e8\nkzz = 1e8\ncyy = 50.0\nczz = 50.0"
        )
    };
    let free = run_point(&jeffcott(LINEAR, "", false), &spec(Method::Exact, 60)).unwrap();
    assert!(free.contacts.is_empty());
    let r_free = max_radius(&free);
    let wide = run_point(
        &jeffcott(LINEAR, &bumper(2.0 * r_free), false),
        &spec(implicit(), 20),
    )
    .unwrap();
    assert_eq!(wide.contacts.len(), 1);
    assert_eq!(
        (wide.contacts[0].fraction, wide.contacts[0].max_force_n),
        (0.0, 0.0)
    );
    let gap = 0.5 * r_free;
    let tight = run_point(
        &jeffcott(LINEAR, &bumper(gap), false),
        &spec(implicit(), 60),
    )
    .unwrap();
    let c = &tight.contacts[0];
    assert_eq!(c.name, "clearance bearing at node 3");
    let circle = c.circle.expect("the bumper is at the recorded node");
    assert_eq!((circle.centre, circle.radius), ([0.0; 2], gap));
    let (k, cc) = (1e8, 50.0);
    let mut worst = 0.0f64;
    let mut touching = 0;
    for i in 0..tight.t.len() {
        let (y, z, vy, vz) = (tight.y[i], tight.z[i], tight.vy[i], tight.vz[i]);
        let rho = y.hypot(z);
        let f = if rho > gap {
            touching += 1;
            let s = 1.0 - gap / rho;
            let rr = gap * (y * vy + z * vz) / rho.powi(3);
            let (dy, dz) = (y * s, z * s);
            let (ddy, ddz) = (vy * s + y * rr, vz * s + z * rr);
            (k * dy + cc * ddy).hypot(k * dz + cc * ddz)
        } else {
            0.0
        };
        worst = worst.max((f - c.force_n[i]).abs());
    }
    let rel = worst / c.max_force_n;
    eprintln!(
        "bumper: in contact {:.3} ({touching} samples), largest force {} N, law vs series {rel:e}",
        c.fraction, c.max_force_n
    );
    assert!(c.max_force_n > 0.0 && touching > 0);
    assert_eq!(c.fraction, touching as f64 / tight.t.len() as f64);
    assert!(rel < 2e-13, "{rel:e}");
}
