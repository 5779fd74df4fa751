//! `[[bearing_table]]`: speed-dependent bearings reach every analysis. Oracle: at a speed of
//! the table the interpolation returns the table's entry, so the case must give exactly what
//! the same case with a constant `[[bearing]]` of those entries gives.

use rotorfault::linear;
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

fn constant_case(i: usize) -> Model {
    let text = format!(
        "{BASE}[[bearing]]\nnode = 1\nkyy = {:e}\nkzz = {:e}\nkyz = {:e}\nkzy = -2e5\ncyy = {:e}\nczz = 600.0\n",
        KYY[i], KZZ[i], KYZ[i], CYY[i]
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
