//! Shared builders of reference cases for the integration tests.
#![allow(dead_code)]

pub mod catalogue;
pub mod pwl_closed_form;

use rotorfault::model::case::*;

/// `rotorfault ARGS --json` run from the package root (case paths may be relative to it),
/// asserted successful; its stdout as JSON.
pub fn cli_json(args: &[&str]) -> serde_json::Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .args(args)
        .arg("--json")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A JSON array of numbers.
pub fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

pub fn steel(rho: f64) -> MaterialSpec {
    MaterialSpec {
        name: "steel".into(),
        e: 2.07e11,
        g: None,
        rho,
        nu: 0.3,
    }
}

pub fn row(length: f64, od: f64, n: usize, shear: bool, rotary: bool, gyro: bool) -> ShaftRow {
    ShaftRow {
        length,
        od,
        id: 0.0,
        material: "steel".into(),
        n,
        shear,
        rotary_inertia: rotary,
        gyroscopic: gyro,
        layer: vec![],
    }
}

pub fn bearing(node: usize, k: f64, c: f64) -> BearingSpec {
    BearingSpec {
        node,
        to: "ground".into(),
        model: BearingModel::Linear(Coefficients {
            kyy: k,
            kzz: k,
            cyy: c,
            czz: c,
            ..Default::default()
        }),
    }
}

pub fn point_disc(node: usize, mass: f64, id: f64, ip: f64) -> DiscSpec {
    DiscSpec {
        node,
        mass: Some(mass),
        id_inertia: Some(id),
        ip_inertia: Some(ip),
        od: None,
        id: None,
        width: None,
        material: None,
    }
}

pub fn empty_case() -> Case {
    Case {
        name: Some("test".into()),
        description: None,
        speed_rpm: None,
        record_node: None,
        material: vec![steel(7850.0)],
        shaft: vec![],
        disc: vec![],
        bearing: vec![],
        pedestal: vec![],
        unbalance: vec![],
        damping: None,
        gravity: None,
        bearing_table: vec![],
        fault: vec![],
    }
}

/// A pinned–pinned shaft (very stiff bearings at both ends) of `n` equal elements.
pub fn pinned_beam(length: f64, od: f64, n: usize, shear: bool, rotary: bool) -> Case {
    let mut c = empty_case();
    c.shaft = vec![row(length / n as f64, od, n, shear, rotary, false)];
    c.bearing = vec![bearing(1, 1e15, 0.0), bearing(n + 1, 1e15, 0.0)];
    c
}

/// The seed rig as shipped.
pub fn seed_case() -> Case {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml"))
        .expect("cases/ma2013.toml");
    toml::from_str(&text).expect("seed case parses")
}
