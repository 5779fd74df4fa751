//! `[[bearing_table]]`: speed-dependent bearings reach every analysis. Oracle: at each speed
//! of the table the case must give exactly what the same case with a constant `[[bearing]]`
//! of the curves' values there gives. The curves themselves (ROSS's smoothing spline, which
//! does not pass through the entries) are checked against scipy's `UnivariateSpline`, the
//! function ROSS calls, on values scripts/ross_spline_reference.py recorded.

use rotorfault::linear;
use rotorfault::model::bearing_table::Curve;
use rotorfault::model::smoothing_spline::SmoothingSpline;
use rotorfault::model::{load_case_str, LinearSupport, Model, NodeDof};

const RPM: f64 = std::f64::consts::PI / 30.0;

const BASE: &str = r#"
name = "table"
[[material]]
name = "steel"
E = 2.1e11
rho = 7800.0
[[shaft]]
length = 0.1
od = 0.05
material = "steel"
n = 8
[[disc]]
node = 5
mass = 20.0
Id = 0.1
Ip = 0.19
[[unbalance]]
node = 5
mr = 1e-4
[[bearing]]
node = 9
kyy = 2e7
kzz = 2e7
cyy = 400.0
czz = 400.0
"#;

const SPEEDS: [f64; 5] = [1000.0, 2000.0, 3000.0, 4500.0, 6000.0];
const KYY: [f64; 5] = [1.0e7, 1.4e7, 1.7e7, 2.1e7, 2.2e7];
const KZZ: [f64; 5] = [0.8e7, 1.1e7, 1.5e7, 1.6e7, 2.0e7];
const KYZ: [f64; 5] = [1e5, 3e5, 6e5, 9e5, 1.4e6];
const CYY: [f64; 5] = [900.0, 850.0, 700.0, 650.0, 500.0];

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

fn table_case() -> Model {
    let text = format!(
        "{BASE}[[bearing_table]]\nnode = 1\nspeed_rpm = {}\nkyy = {}\nkzz = {}\nkyz = {}\nkzy = -2e5\ncyy = {}\nczz = 600.0\n",
        list(&SPEEDS), list(&KYY), list(&KZZ), list(&KYZ), list(&CYY)
    );
    Model::from_case(&load_case_str(&text, "table.toml", &[]).unwrap()).unwrap()
}

/// The table's curve of `v` at the `i`-th speed.
fn at(v: &[f64], i: usize) -> f64 {
    Curve::new(&SPEEDS, v).at(SPEEDS[i])
}

fn constant_case(i: usize) -> Model {
    let text = format!(
        "{BASE}[[bearing]]\nnode = 1\nkyy = {:e}\nkzz = {:e}\nkyz = {:e}\nkzy = -2e5\ncyy = {:e}\nczz = 600.0\n",
        at(&KYY, i), at(&KZZ, i), at(&KYZ, i), at(&CYY, i)
    );
    Model::from_case(&load_case_str(&text, "constant.toml", &[]).unwrap()).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn every_analysis_sees_the_coefficients_of_its_speed() {
    let table = table_case();
    for (i, &rpm) in SPEEDS.iter().enumerate() {
        let constant = constant_case(i);
        let w = rpm * RPM;
        // Modal analysis (full and truncated paths).
        let a = linear::modal(&table, w, LinearSupport::Contact).unwrap();
        let b = linear::modal(&constant, w, LinearSupport::Contact).unwrap();
        for (x, y) in a.modes.iter().zip(&b.modes).take(8) {
            // Measured: ≤ 1e-13 (same matrices up to the spline's round-off at its knots).
            assert!(
                rel(x.frequency_hz, y.frequency_hz) < 1e-10,
                "{rpm}: {} vs {}",
                x.frequency_hz,
                y.frequency_hz
            );
            assert!((x.log_decrement - y.log_decrement).abs() < 1e-8);
        }
        let ba = linear::ModalBasis::truncated_for(
            &table,
            LinearSupport::Contact,
            linear::Extent::Lowest(4),
        )
        .unwrap();
        let ma = ba.modal(w, linear::Extent::Lowest(4)).unwrap();
        for (x, y) in ma.modes.iter().zip(&b.modes).take(4) {
            assert!(rel(x.frequency_hz, y.frequency_hz) < 1e-10);
        }
        // Unbalance response.
        let dof = table.dof(5, NodeDof::Y);
        let ua =
            linear::unbalance_response(&table, &[rpm], dof, LinearSupport::Contact, None).unwrap();
        let ub = linear::unbalance_response(&constant, &[rpm], dof, LinearSupport::Contact, None)
            .unwrap();
        assert!(rel(ua.amplitude[0], ub.amplitude[0]) < 1e-10);
        // The nonlinear system's matrices.
        let (sa, sb) = (table.system(w), constant.system(w));
        for r in 0..table.ndof {
            for c in 0..table.ndof {
                assert!((sa.k[(r, c)] - sb.k[(r, c)]).abs() <= 1e-9 * 2.2e7);
                assert!((sa.d[(r, c)] - sb.d[(r, c)]).abs() <= 1e-9 * 1e3);
            }
        }
    }
    // Between the table's speeds the frequencies move with the coefficients.
    let f = |rpm: f64| {
        linear::modal(&table, rpm * RPM, LinearSupport::Contact)
            .unwrap()
            .modes[0]
            .frequency_hz
    };
    assert!(f(1000.0) < f(2500.0) && f(2500.0) < f(6000.0));
}

#[test]
fn campbell_and_critical_speeds_use_the_tables() {
    let table = table_case();
    let c = linear::campbell(&table, &SPEEDS, 4, LinearSupport::Contact).unwrap();
    for (i, &rpm) in SPEEDS.iter().enumerate() {
        let b = linear::modal(&constant_case(i), rpm * RPM, LinearSupport::Contact).unwrap();
        for j in 0..4 {
            assert!(rel(c.frequencies_hz[i][j], b.modes[j].frequency_hz) < 1e-10);
        }
    }
    let crit = linear::critical_speeds(&table, 100.0, 30000.0).unwrap();
    assert!(!crit.is_empty());
}

#[test]
fn bad_tables_are_located() {
    let text = format!(
        "{BASE}[[bearing_table]]\nnode = 1\nspeed_rpm = [1000.0, 900.0]\nkyy = [1e7, 2e7, 3e7]\n"
    );
    let e = load_case_str(&text, "bad.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.toml:")
            && e.contains("bearing_table[0].speed_rpm")
            && e.contains("increasing"),
        "{e}"
    );
    assert!(
        e.contains("bearing_table[0].kyy") && e.contains("3 values for 2 speeds"),
        "{e}"
    );
    let text = format!("{BASE}[[bearing_table]]\nnode = 1\nspeed_rpm = [1000.0]\nkyy = \"x\"\n");
    let e = load_case_str(&text, "bad.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("a number or an array of numbers"), "{e}");
}

/// ROSS's curves against scipy 1.17.1's `UnivariateSpline(x, y)` (k = 3, s = m), the call ROSS
/// 2.3.0 makes for four or more frequencies: the knots FITPACK chose and the values inside
/// and beyond the table (extrapolated), for tables where the smoothing ends at the least-squares
/// cubic (no interior knot), at interpolation knots with F(p) = s, and in between.
#[test]
fn smoothing_spline_matches_scipy() {
    let text = std::fs::read_to_string("tests/fixtures/ross/univariate_spline.json").unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let tables = doc["tables"].as_object().unwrap();
    assert!(tables.len() >= 8);
    let nums = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let mut worst = 0.0f64;
    for (name, t) in tables {
        let (x, y) = (nums(&t["x"]), nums(&t["y"]));
        let sp = SmoothingSpline::fit(&x, &y, x.len() as f64);
        let knots = nums(&t["knots"]);
        assert_eq!(
            sp.knots().len(),
            knots.len(),
            "{name}: knots {:?} vs {knots:?}",
            sp.knots()
        );
        for (a, b) in sp.knots().iter().zip(&knots) {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "{name}: knot {a} vs {b}"
            );
        }
        let r = t["residual"].as_f64().unwrap();
        assert!(
            (sp.residual - r).abs() <= 1e-6 * r.max(1.0),
            "{name}: F {} vs {r}",
            sp.residual
        );
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, v) in nums(&t["at"]).iter().zip(nums(&t["value"])) {
            let e = (sp.at(*a) - v).abs() / scale;
            worst = worst.max(e);
            // Measured: worst 2.5e-14 of the table's largest value over all tables.
            assert!(e < 1e-11, "{name} at {a}: {} vs {v}", sp.at(*a));
        }
    }
    eprintln!("worst relative deviation from scipy: {worst:e}");
    // The smoothing is real: a seal's cross damping is ROSS's least-squares cubic, not the
    // interpolant (measured residual 1.8e-3 against s = 6).
    let cxy = &tables["seal1_cxy"];
    let sp = SmoothingSpline::fit(&nums(&cxy["x"]), &nums(&cxy["y"]), 6.0);
    assert_eq!(sp.knots().len(), 2);
    assert!(sp.residual > 1e-4);
}

/// Curve over r/min is ROSS's spline over rad/s.
#[test]
fn curve_fits_in_rad_per_second() {
    let w: Vec<f64> = SPEEDS.iter().map(|r| r * RPM).collect();
    let sp = SmoothingSpline::fit(&w, &CYY, 5.0);
    let c = Curve::new(&SPEEDS, &CYY);
    for rpm in [0.0, 1000.0, 2222.0, 6000.0, 8000.0] {
        // Measured: 0 to 1e-13 (unit conversion round-off).
        assert!((c.at(rpm) - sp.at(rpm * RPM)).abs() < 1e-9, "{rpm}");
    }
}
