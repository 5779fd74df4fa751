//! ROSS import/export: ROSS's own rotors (fixtures saved by ROSS 2.3.0 with its modal results,
//! `scripts/ross_fixtures.py`) imported and compared, and an export → import round trip.

use rotorfault::io::ross;
use rotorfault::linear;
use rotorfault::model::{load_case_str, LinearSupport, Model};
use serde_json::Value;

const RPM: f64 = std::f64::consts::PI / 30.0;

fn fixture(name: &str) -> (Model, Value) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/ross/");
    let text = std::fs::read_to_string(format!("{dir}{name}.toml")).unwrap();
    let case_text = ross::import_str(&text, &format!("{name}.toml")).unwrap();
    let case = load_case_str(&case_text, name, &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}{name}.json")).unwrap())
            .unwrap();
    (model, json)
}

/// Largest relative errors against ROSS over every listed speed: of the natural frequencies,
/// and of the log decrements of the modes whose decrement is not round-off (|δ| > 1e-6; the
/// undamped `rotor_example`'s are ~1e-13 in both programs).
fn worst_errors(name: &str) -> (f64, f64) {
    let (model, json) = fixture(name);
    let (mut worst_f, mut worst_d): (f64, f64) = (0.0, 0.0);
    for s in json["speeds"].as_array().unwrap() {
        let rpm = s["speed_rpm"].as_f64().unwrap();
        let m = linear::modal(&model, rpm * RPM, LinearSupport::Contact).unwrap();
        let decs = s["log_decrement"].as_array().unwrap();
        for (k, f) in s["frequency_hz"].as_array().unwrap().iter().enumerate() {
            let f = f.as_f64().unwrap();
            let d = decs[k].as_f64().unwrap();
            let e = (m.modes[k].frequency_hz - f).abs() / f;
            let ed = if d.abs() > 1e-6 {
                (m.modes[k].log_decrement - d).abs() / d.abs()
            } else {
                0.0
            };
            eprintln!(
                "{name} {rpm} r/min mode {}: ROSS {f:.6} Hz, rotorfault {:.6} Hz, {e:.2e}; \
                 δ ROSS {d:.6e}, rotorfault {:.6e}, {ed:.2e}",
                k + 1,
                m.modes[k].frequency_hz,
                m.modes[k].log_decrement
            );
            worst_f = worst_f.max(e);
            worst_d = worst_d.max(ed);
        }
    }
    println!(
        "measured: ross_import {name}: frequencies {worst_f:.2e}, log decrements {worst_d:.2e}"
    );
    (worst_f, worst_d)
}

#[test]
fn rotor_example_frequencies_match_ross() {
    // Measured 5.7e-12 (same element, same formulation; the issue allowed 0.1 %); 3x.
    // Undamped: no decrement above round-off.
    let (f, d) = worst_errors("rotor_example");
    assert!(f < 2e-11 && d == 0.0, "{f:e} {d:e}");
}

#[test]
fn hollow_cross_coupled_frequencies_match_ross() {
    // Hollow and solid sections, two materials, an Euler–Bernoulli element, cross-coupled
    // damped bearings. Measured: frequencies 3.3e-11 (the issue allowed 0.1 %), log
    // decrements 1.0e-8 (2026-12-23); 3x.
    let (f, d) = worst_errors("hollow_cross_coupled");
    assert!(f < 1e-10 && d < 3e-8, "{f:e} {d:e}");
}

#[test]
fn speed_dependent_bearings_match_ross() {
    // Bearing tables over seven frequencies, fitted by ROSS's smoothing spline (s = m) in
    // both programs. Measured: frequencies 2.4e-12 (the issue allowed 0.1 %), log decrements
    // 5.1e-11 (2026-12-23); 3x.
    let (f, d) = worst_errors("speed_dependent");
    assert!(f < 8e-12 && d < 1.5e-10, "{f:e} {d:e}");
}

#[test]
fn compressor_example_with_layered_spans_matches_ross() {
    // ROSS's compressor_example: 91 shaft elements on 55 spans, 36 of them a steel core with
    // a 1-psi sleeve on the same element number (each layer its own Timoshenko element, as
    // ROSS assembles them), 7 disks, 2 bearings and 12 seals tabulated over six frequencies
    // (ROSS's smoothing spline, extrapolated below 2000 r/min). Measured: frequencies 3.3e-9
    // (the issue allowed 0.1 %), log decrements 2.8e-8 (2026-12-23); 3x.
    let (f, d) = worst_errors("compressor_example");
    assert!(f < 1e-8 && d < 8e-8, "{f:e} {d:e}");
}

/// A layered row assembles to the sum of its layers as separate rotors on the same nodes:
/// core alone plus sleeve alone give the layered model's M, K and G entry for entry (each
/// layer keeps its own shear parameter; the sleeve's, with E = G, is far from the core's, so
/// no single equivalent section could give these matrices).
#[test]
fn layered_row_is_the_sum_of_its_layers() {
    let base = |rows: &str| {
        format!(
            "name = \"l\"\n[[material]]\nname = \"steel\"\nE = 2.1e11\nrho = 7800.0\n\
             [[material]]\nname = \"sleeve\"\nE = 6894.75\nG = 6894.75\nnu = -0.5\n\
             rho = 7800.0\n{rows}"
        )
    };
    let model = |t: &str| Model::from_case(&load_case_str(t, "l.toml", &[]).unwrap()).unwrap();
    let row = |od: f64, id: f64, mat: &str| {
        format!("[[shaft]]\nlength = 0.05\nod = {od}\nid = {id}\nmaterial = \"{mat}\"\nn = 4\n")
    };
    let layered = model(&base(&format!(
        "{}[[shaft.layer]]\nod = 0.18\nid = 0.1\nmaterial = \"sleeve\"\n",
        row(0.1, 0.0, "steel")
    )));
    let core = model(&base(&row(0.1, 0.0, "steel")));
    let sleeve = model(&base(&row(0.18, 0.1, "sleeve")));
    for (name, a, b, c) in [
        ("M", &layered.m, &core.m, &sleeve.m),
        ("K", &layered.k, &core.k, &sleeve.k),
        ("G", &layered.g, &core.g, &sleeve.g),
    ] {
        let d = max_rel_diff(a, &(b + c));
        eprintln!("{name}: layered vs core + sleeve: {d:e}");
        // Measured: 0 for M and G, 7e-19 for K (summation order).
        assert!(d < 1e-14, "{name}: {d:e}");
    }
    // A layered row followed by a plain one: export → import keeps the layers and the nodes.
    let text = base(&format!(
        "{}[[shaft.layer]]\nod = 0.18\nid = 0.1\nmaterial = \"sleeve\"\n\
         [[shaft]]\nlength = 0.08\nod = 0.09\nmaterial = \"steel\"\nn = 2\n",
        row(0.1, 0.0, "steel")
    ));
    let case = load_case_str(&text, "l.toml", &[]).unwrap();
    let m = Model::from_case(&case).unwrap();
    assert_eq!(m.node_x.len(), 7);
    let e = ross::export(&case, &m).unwrap();
    let back_text = ross::import_str(&e.text, "exported.toml").unwrap();
    assert_eq!(
        back_text.matches("[[shaft.layer]]").count(),
        4,
        "{back_text}"
    );
    let back = Model::from_case(&load_case_str(&back_text, "back", &[]).unwrap()).unwrap();
    for (name, a, b) in [
        ("M", &m.m, &back.m),
        ("K", &m.k, &back.k),
        ("G", &m.g, &back.g),
    ] {
        let d = max_rel_diff(a, b);
        // Measured: 0 (bit-identical).
        assert!(d < 1e-13, "{name}: round trip {d:e}");
    }
}

/// A case ROSS can hold: rows of several elements, hollow and solid, two materials, discs by
/// geometry and by mass properties, cross-coupled damped bearings, stiffness-proportional
/// damping.
const CASE: &str = r#"
name = "roundtrip"
[[material]]
name = "steel"
E = 2.1e11
rho = 7800.0
nu = 0.29
[[material]]
name = "ti"
E = 1.1e11
G = 4.2e10
rho = 4500.0
nu = 0.30952380952380953
[[shaft]]
length = 0.05
od = 0.04
material = "steel"
n = 4
[[shaft]]
length = 0.03
od = 0.06
id = 0.025
material = "ti"
n = 3
shear = false
[[shaft]]
length = 0.05
od = 0.04
material = "steel"
n = 4
gyroscopic = false
[[disc]]
node = 5
od = 0.2
id = 0.04
width = 0.03
material = "steel"
[[disc]]
node = 9
mass = 3.0
Id = 0.01
Ip = 0.018
[[bearing]]
node = 1
kyy = 3e7
kzz = 2e7
kyz = 4e6
kzy = -4e6
cyy = 900.0
czz = 700.0
cyz = 30.0
czy = -30.0
[[bearing]]
node = 12
kyy = 2.5e7
kzz = 2.5e7
cyy = 500.0
czz = 500.0
[[bearing_table]]
node = 8
speed_rpm = [500.0, 1500.0, 3000.0, 4000.0, 6000.0]
kyy = [1e6, 1.3e6, 1.9e6, 2.0e6, 2.6e6]
kzz = 1.1e6
kyz = [0.0, 1e4, 4e4, 5e4, 9e4]
cyy = [300.0, 280.0, 200.0, 190.0, 150.0]
[damping]
alpha = 0.0
beta = 2e-5
"#;

fn max_rel_diff(a: &faer::Mat<f64>, b: &faer::Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let scale = (0..a.nrows())
        .flat_map(|i| (0..a.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| a[(i, j)].abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut d: f64 = 0.0;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            d = d.max((a[(i, j)] - b[(i, j)]).abs() / scale);
        }
    }
    d
}

#[test]
fn export_then_import_gives_the_same_matrices() {
    let case = load_case_str(CASE, "roundtrip.toml", &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let e = ross::export(&case, &model).unwrap();
    assert!(e.warnings.is_empty(), "{:?}", e.warnings);
    let back_text = ross::import_str(&e.text, "exported.toml").unwrap();
    let back = Model::from_case(&load_case_str(&back_text, "back", &[]).unwrap()).unwrap();
    let pairs = [
        ("M", &model.m, &back.m),
        ("K", &model.k, &back.k),
        ("C_bearing", &model.c_bearing, &back.c_bearing),
        ("G", &model.g, &back.g),
        ("C_rayleigh", &model.c_rayleigh, &back.c_rayleigh),
    ];
    for (name, a, b) in pairs {
        let d = max_rel_diff(a, b);
        eprintln!("{name}: largest difference {d:e}");
        // Measured: 0 for every matrix (bit-identical); the bound allows ν = E/(2G) − 1,
        // recomputed on import, to round differently on another platform.
        assert!(
            d < 1e-13,
            "{name}: largest difference {d:e} of the largest entry"
        );
    }
    assert_eq!(model.node_x, back.node_x);
    // The speed-dependent bearing comes back as a table: same matrices at and between its
    // speeds (r/min → rad/s → r/min rounds in the last bits of the speeds).
    for rpm in [500.0, 2000.0, 3000.0, 5200.0, 7000.0] {
        let w = rpm * std::f64::consts::PI / 30.0;
        let (da, ka) = model.linear_matrices(w, LinearSupport::Contact);
        let (db, kb) = back.linear_matrices(w, LinearSupport::Contact);
        let (dk, dd) = (max_rel_diff(&ka, &kb), max_rel_diff(&da, &db));
        eprintln!("{rpm} r/min: K {dk:e}, D {dd:e}");
        // Measured: K ≤ 5e-22, D 0.
        assert!(dk < 1e-12 && dd < 1e-12, "{rpm} r/min: K {dk:e}, D {dd:e}");
    }
}

#[test]
fn unrepresentable_elements_are_named() {
    let tapered = r#"
ross_version = "2.3.0"
[parameters]
["ShaftElement_S0"]
L = 0.1
idl = 0.0
odl = 0.05
idr = 0.0
odr = 0.04
n = 0
[ "ShaftElement_S0".material ]
name = "Steel"
rho = 7810.0
E = 2.11e11
G_s = 8.12e10
"#;
    let e = ross::import_str(tapered, "t.toml").unwrap_err().to_string();
    assert!(
        e.contains("ShaftElement_S0") && e.contains("tapered"),
        "{e}"
    );
    let point_mass = format!("{tapered}\n[\"PointMass_P1\"]\nn = 1\nm = 2.0\n")
        .replace("odr = 0.04", "odr = 0.05");
    let e = ross::import_str(&point_mass, "p.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("PointMass_P1") && e.contains("point mass"),
        "{e}"
    );
    // Layers of one span (same `n`) are imported; a layer with another length is refused,
    // naming both elements.
    let layered = format!("{tapered}\n[\"ShaftElement_S1\"]\nL = 0.12\nidl = 0.05\nodl = 0.06\nidr = 0.05\nodr = 0.06\nn = 0\n[\"ShaftElement_S1\".material]\nname = \"Steel\"\nrho = 7810.0\nE = 2.11e11\nG_s = 8.12e10\n").replace("odr = 0.04", "odr = 0.05");
    let e = ross::import_str(&layered, "l.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("l.toml: element `ShaftElement_S")
            && e.contains("`ShaftElement_S0`")
            && e.contains("`ShaftElement_S1`")
            && e.contains("one length"),
        "{e}"
    );
    let ok = ross::import_str(&layered.replace("L = 0.12", "L = 0.1"), "l.toml").unwrap();
    assert!(ok.contains("[[shaft.layer]]"), "{ok}");
    let magnetic = format!("{tapered}\n[\"MagneticBearingElement_M\"]\nn = 0\n")
        .replace("odr = 0.04", "odr = 0.05");
    let e = ross::import_str(&magnetic, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("MagneticBearingElement_M"), "{e}");
}

/// A case with a `[[fault]]` exports its rotor and names the fault it leaves out.
#[test]
fn export_names_the_faults_it_leaves_out() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/jeffcott_rub.toml"
    ))
    .unwrap();
    let case = load_case_str(&text, "jeffcott_rub.toml", &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let e = ross::export(&case, &model).unwrap();
    assert!(
        e.warnings
            .iter()
            .any(|w| w.contains("fault[0] (type \"rub\")") && w.contains("not written")),
        "{:?}",
        e.warnings
    );
}
