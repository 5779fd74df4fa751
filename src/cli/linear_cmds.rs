//! `modal`, `critical`, `campbell`, `unbalance`.

use super::args::{self, CampbellArgs, CaseArgs, CriticalArgs, ModalArgs, UnbalanceArgs};
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::linear;
use crate::model::{load::load_case, Case, LinearSupport, Model, NodeDof};
use serde_json::{json, Value};

const RPM: f64 = std::f64::consts::PI / 30.0;

/// Load, override and build the model of a command's case.
pub fn build(common: &CaseArgs) -> CliResult<(Case, Model)> {
    let case = load_case(&common.case, &common.set)?;
    if let Ok(text) = std::fs::read_to_string(&common.case) {
        super::provenance::case(&common.case, &text, case.name.as_deref(), &common.set);
    }
    warn_implausible(&case);
    let model = Model::from_case(&case).map_err(|e| match e {
        crate::Error::Input(m) => CliError::usage(format!("{}: {m}", common.case.display())),
        other => other.into(),
    })?;
    Ok((case, model))
}

/// Print the case's plausibility warnings on stderr (they never block a run).
pub fn warn_implausible(case: &Case) {
    for w in crate::model::plausibility::warnings(case) {
        eprintln!("rotorfault: warning: {w}");
    }
}

fn regime(common: &CaseArgs) -> LinearSupport {
    match common.regime.as_str() {
        "bolts" => LinearSupport::Bolts,
        _ => LinearSupport::Contact,
    }
}

/// The JSON report of `modal` (DESIGN.md): the listed `modes` of `m` at `speed` (r/min).
pub fn modal_report(speed: f64, m: &linear::Modal, modes: &[linear::Mode]) -> Value {
    json!({
        "speed_rpm": speed,
        "modes": modes.iter().map(|md| json!({
            "frequency_hz": md.frequency_hz,
            "natural_frequency_hz": md.natural_frequency_hz,
            "damping_ratio": md.damping_ratio,
            "log_decrement": md.log_decrement,
            "whirl": md.whirl,
        })).collect::<Vec<_>>(),
        "overdamped": m.overdamped,
        "heavily_damped": m.heavily_damped,
    })
}

/// The JSON report of `critical`: the speeds, and the damping ratio of the forward mode
/// crossing 1X at each (`damping_ratios`, same order).
pub fn critical_report(c: &[(f64, f64)], damping: &str) -> Value {
    let speeds: Vec<f64> = c.iter().map(|x| x.0).collect();
    let ratios: Vec<f64> = c.iter().map(|x| x.1).collect();
    json!({ "critical_speeds_rpm": speeds, "damping_ratios": ratios, "damping": damping })
}

/// The JSON report of `campbell`.
pub fn campbell_report(c: &linear::Campbell) -> Value {
    json!({
        "speeds_rpm": c.speeds_rpm,
        "frequencies_hz": c.frequencies_hz,
        "whirl": c.whirl,
        "ellipticity": c.ellipticity,
        "critical_speeds_rpm": c.critical_speeds_rpm,
    })
}

/// The JSON report of `unbalance` at `node` (1-based) in direction `dir` (`y` or `z`).
pub fn unbalance_report(node: usize, dir: &str, r: &linear::UnbalanceResponse) -> Value {
    json!({
        "node": node,
        "dir": dir,
        "speeds_rpm": r.speeds_rpm,
        "amplitude_m": r.amplitude,
        "phase_deg": r.phase_deg,
        "peaks": r.peaks,
    })
}

pub fn modal(a: ModalArgs) -> CliResult<()> {
    let speed = args::check_speed("--speed", a.speed)?;
    if a.modes == 0 {
        return Err(CliError::usage("--modes 0: ask for at least one mode"));
    }
    let (_, model) = build(&a.common)?;
    let out = OutDir::open(a.common.out.as_deref())?;
    let basis = linear::ModalBasis::truncated_for(
        &model,
        regime(&a.common),
        linear::Extent::Lowest(a.modes),
    )?;
    let m = basis.modal(speed * RPM, linear::Extent::Lowest(a.modes))?;
    let modes = &m.modes[..a.modes.min(m.modes.len())];
    let report = modal_report(speed, &m, modes);
    if let Some(out) = out {
        let mut cols = vec![("x_m".to_string(), model.node_x.clone())];
        for (i, md) in modes.iter().enumerate() {
            for (name, d) in [("y", NodeDof::Y), ("z", NodeDof::Z)] {
                cols.push((
                    format!("mode{}_{name}_re", i + 1),
                    (1..=model.n_nodes())
                        .map(|n| md.shape[model.dof(n, d)].re)
                        .collect(),
                ));
                cols.push((
                    format!("mode{}_{name}_im", i + 1),
                    (1..=model.n_nodes())
                        .map(|n| md.shape[model.dof(n, d)].im)
                        .collect(),
                ));
            }
        }
        out.csv("mode_shapes.csv", &cols)?;
        super::figures::mode_shapes(&out, &model, modes, speed)?;
        out.finish(&report)?;
    }
    if a.common.json {
        print_json(&report);
    } else {
        println!("Damped modes of {} at {speed} r/min", model.name);
        println!(
            "{:>4} {:>12} {:>10} {:>10} {:>9}",
            "mode", "freq (Hz)", "xi", "log dec", "whirl"
        );
        for (i, md) in modes.iter().enumerate() {
            println!(
                "{:>4} {:>12.4} {:>10.5} {:>10.5} {:>9}",
                i + 1,
                md.frequency_hz,
                md.damping_ratio,
                md.log_decrement,
                format!("{:?}", md.whirl).to_lowercase()
            );
        }
        println!(
            "({} heavily damped roots with xi >= {} and {} overdamped pairs not listed)",
            m.heavily_damped,
            linear::modal::RESONANT_DAMPING_MAX,
            m.overdamped
        );
    }
    Ok(())
}

pub fn critical(a: CriticalArgs) -> CliResult<()> {
    let (lo, hi) = args::parse_pair("--range", &a.range)?;
    let (_, mut model) = build(&a.common)?;
    let out = OutDir::open(a.common.out.as_deref())?;
    let damping = if a.no_rayleigh {
        model.c_rayleigh.fill(0.0);
        "bearings only (Rayleigh damping left out)"
    } else {
        "Rayleigh and bearings"
    };
    let cd = linear::critical_speeds_detailed(&model, lo, hi, regime(&a.common))?;
    let report = critical_report(&cd, damping);
    let c: Vec<f64> = cd.iter().map(|x| x.0).collect();
    if let Some(out) = out {
        out.csv(
            "critical_speeds.csv",
            &[
                ("critical_speed_rpm".into(), c.clone()),
                ("damping_ratio".into(), cd.iter().map(|x| x.1).collect()),
            ],
        )?;
        out.finish(&report)?;
    }
    if a.common.json {
        print_json(&report);
    } else {
        println!(
            "Critical speeds of {} (forward whirl = 1X; damping: {damping}):",
            model.name
        );
        for (i, (n, xi)) in cd.iter().enumerate() {
            // API 617 calls a mode with AF < 2.5 (ξ ≳ 0.2) critically damped; ξ ≥ 0.5 is not a
            // resonance peak at all.
            let note = if *xi >= linear::modal::RESONANT_DAMPING_MAX {
                ", heavily damped: no resonance peak"
            } else {
                ""
            };
            println!(
                "  {}: {n:.1} r/min ({:.3} Hz), damping ratio {xi:.3}{note}",
                i + 1,
                n / 60.0
            );
        }
    }
    Ok(())
}

pub fn campbell(a: CampbellArgs) -> CliResult<()> {
    let speeds = args::parse_step_range("--speeds", &a.speeds)?;
    if a.modes == 0 {
        return Err(CliError::usage("--modes 0: ask for at least one mode"));
    }
    let (_, model) = build(&a.common)?;
    let out = OutDir::open(a.common.out.as_deref())?;
    let c = linear::campbell(&model, &speeds, a.modes, regime(&a.common))?;
    let report = campbell_report(&c);
    if let Some(out) = out {
        let n = c.frequencies_hz.iter().map(|f| f.len()).min().unwrap_or(0);
        let mut cols = vec![("speed_rpm".to_string(), c.speeds_rpm.clone())];
        for j in 0..n {
            cols.push((
                format!("mode{}_hz", j + 1),
                c.frequencies_hz.iter().map(|f| f[j]).collect(),
            ));
            cols.push((
                format!("mode{}_forward", j + 1),
                c.whirl
                    .iter()
                    .map(|w| {
                        if w[j] == linear::Whirl::Forward {
                            1.0
                        } else {
                            0.0
                        }
                    })
                    .collect(),
            ));
        }
        out.csv("campbell.csv", &cols)?;
        super::figures::campbell(&out, &c, &model.name)?;
        out.finish(&report)?;
    }
    if a.common.json {
        print_json(&report);
    } else {
        println!(
            "Campbell diagram of {}: {} speeds, {} modes",
            model.name,
            speeds.len(),
            a.modes
        );
        for n in &c.critical_speeds_rpm {
            println!("  1X crossing (critical speed): {n:.1} r/min");
        }
    }
    Ok(())
}

pub fn unbalance(a: UnbalanceArgs) -> CliResult<()> {
    let speeds = args::parse_step_range("--speeds", &a.speeds)?;
    let operating = a
        .operating
        .as_deref()
        .map(|s| args::parse_pair("--operating", s))
        .transpose()?;
    let (case, model) = build(&a.common)?;
    let node = a.node.unwrap_or_else(|| case.default_record_node());
    if node == 0 || node > model.n_nodes() {
        return Err(CliError::usage(format!(
            "--node {node}: out of range 1..={}",
            model.n_nodes()
        )));
    }
    let out = OutDir::open(a.common.out.as_deref())?;
    let d = if a.dir == "z" { NodeDof::Z } else { NodeDof::Y };
    let dof = model.dof(node, d);
    let r = linear::unbalance_response(&model, &speeds, dof, regime(&a.common), operating)?;
    let report = unbalance_report(node, &a.dir, &r);
    if let Some(out) = out {
        out.csv(
            "unbalance_response.csv",
            &[
                ("speed_rpm".into(), r.speeds_rpm.clone()),
                (
                    "amplitude_um".into(),
                    r.amplitude.iter().map(|a| a * 1e6).collect(),
                ),
                ("phase_deg".into(), r.phase_deg.clone()),
            ],
        )?;
        super::figures::unbalance(
            &out,
            &r,
            &format!("{}, node {} {}", model.name, node, a.dir),
            operating,
        )?;
        out.finish(&report)?;
    }
    if a.common.json {
        print_json(&report);
    } else {
        println!(
            "Unbalance response of {} at node {} ({})",
            model.name, node, a.dir
        );
        for p in &r.peaks {
            print!(
                "  peak {:.1} r/min: {:.3} µm",
                p.speed_rpm,
                p.amplitude * 1e6
            );
            if let Some(af) = p.amplification_factor {
                print!(", AF {af:.2}");
            }
            if let (Some(sm), Some(req)) = (p.separation_margin_pct, p.required_margin_pct) {
                print!(", SM {sm:.1} % (API 617 requires {req:.1} %)");
            }
            println!();
        }
    }
    Ok(())
}
