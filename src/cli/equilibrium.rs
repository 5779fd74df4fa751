//! `equilibrium`: the static equilibrium with gravity and the nonlinear bearings at a speed
//! ([`crate::model::Model::equilibrium`]).

use super::args::EquilibriumArgs;
use super::linear_cmds::build;
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::model::equilibrium::Equilibrium;
use crate::model::{Model, NodeDof};
use serde_json::{json, Value};

const RPM: f64 = std::f64::consts::PI / 30.0;

/// The JSON report (DESIGN.md, "Round 2 interfaces").
pub fn equilibrium_report(model: &Model, speed_rpm: f64, eq: &Equilibrium) -> Value {
    let nodes: Vec<usize> = (1..=model.n_nodes()).collect();
    let y: Vec<f64> = nodes
        .iter()
        .map(|&n| eq.u[model.dof(n, NodeDof::Y)])
        .collect();
    let z: Vec<f64> = nodes
        .iter()
        .map(|&n| eq.u[model.dof(n, NodeDof::Z)])
        .collect();
    let pedestals: Vec<Value> = model
        .pedestals
        .iter()
        .map(|p| json!({"name": p.name, "displacement": eq.u[p.dof]}))
        .collect();
    json!({
        "speed_rpm": speed_rpm,
        "bearings": eq.bearings,
        "displacement": {"node": nodes, "y": y, "z": z, "pedestals": pedestals},
        "iterations": eq.iterations,
    })
}

pub fn equilibrium(a: EquilibriumArgs) -> CliResult<()> {
    let (case, model) = build(&a.common)?;
    let speed = match a.speed.or(case.speed_rpm) {
        Some(s) if s.is_finite() && s >= 0.0 => s,
        Some(s) => {
            return Err(CliError::usage(format!(
                "--speed {s}: give a non-negative speed (r/min)"
            )))
        }
        None => {
            return Err(CliError::usage(
                "no speed: give --speed RPM (the case has no `speed_rpm`)",
            ))
        }
    };
    if speed == 0.0 && model.nonlinear_bearings.iter().any(|b| b.short().is_some()) {
        return Err(CliError::usage(
            "--speed 0: a short oil-film bearing carries no load at rest; give a positive speed",
        ));
    }
    let eq = model.equilibrium(speed * RPM)?;
    let mut report = equilibrium_report(&model, speed, &eq);
    let threshold = match &a.threshold {
        Some(range) => {
            let (lo, hi) = parse_range(range)?;
            let t = crate::linear::stability_threshold(
                &model,
                lo,
                hi,
                crate::model::LinearSupport::Contact,
            )?;
            report["threshold"] = serde_json::to_value(t).expect("plain data");
            Some((lo, hi, t))
        }
        None => None,
    };
    if let Some(out) = OutDir::open(a.common.out.as_deref())? {
        out.finish(&report)?;
    }
    if a.common.json {
        print_json(&report);
        return Ok(());
    }
    println!(
        "static equilibrium of {} at {speed} r/min ({} Newton iterations)",
        model.name, eq.iterations
    );
    if eq.bearings.is_empty() {
        println!("  (no nonlinear bearings: the linear static deflection)");
    }
    for b in &eq.bearings {
        let ratio = b
            .eccentricity_ratio
            .map(|e| format!("{e:.4}"))
            .unwrap_or_else(|| "-".into());
        println!(
            "  node {:>3} {:<9} eccentricity ratio {ratio}  attitude {:7.2}°  load {:.4e} N",
            b.node, b.model, b.attitude_deg, b.load_n
        );
        let c = &b.coefficients;
        println!(
            "           K [N/m]   kyy {:.4e} kyz {:.4e} kzy {:.4e} kzz {:.4e}",
            c.kyy, c.kyz, c.kzy, c.kzz
        );
        println!(
            "           C [N·s/m] cyy {:.4e} cyz {:.4e} czy {:.4e} czz {:.4e}",
            c.cyy, c.cyz, c.czy, c.czz
        );
    }
    match threshold {
        Some((_, _, Some(t))) => println!(
            "stability threshold {:.1} r/min: mode at {:.3} Hz, whirl frequency ratio {:.4}",
            t.speed_rpm, t.frequency_hz, t.whirl_ratio
        ),
        Some((lo, hi, None)) => println!(
            "no stability threshold in {lo}..{hi} r/min (stable throughout, or unstable from its start)"
        ),
        None => {}
    }
    Ok(())
}

fn parse_range(s: &str) -> CliResult<(f64, f64)> {
    let bad = || {
        CliError::usage(format!(
            "--threshold {s}: expected MIN:MAX in r/min, 0 < MIN < MAX"
        ))
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(bad());
    }
    Ok((lo, hi))
}
