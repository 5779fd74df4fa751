//! `continue`: a periodic orbit followed over one case parameter by shooting on the exact
//! monodromy matrix.

use super::args::ContinueArgs;
use super::output::OutDir;
use super::{CliError, CliResult};
use crate::analysis::{continue_branch, ContinuationOptions, ShootingOptions};
use crate::model::{CaseSource, Model};
use crate::plot::{self, LinePlot, Series, VMarker};
use crate::solve::{self, Initial, Method, RunOptions, StepOptions};
use serde_json::json;

pub fn continuation(a: ContinueArgs) -> CliResult<()> {
    let (path, range) = a
        .param
        .split_once('=')
        .ok_or_else(|| CliError::usage(format!("--param {}: expected PATH=START:STOP", a.param)))?;
    let (p0, p1) = super::args::parse_any_pair("--param", range)?;
    if a.periods == 0 {
        return Err(CliError::usage("--periods 0: at least one revolution"));
    }
    let mut source = CaseSource::from_file(&a.common.case)?;
    for s in &a.common.set {
        source.set(s)?;
    }
    let is_speed = path == "speed_rpm";
    let speed_of = |case: &crate::model::Case| -> crate::Result<f64> {
        let s = if is_speed {
            case.speed_rpm
        } else {
            a.speed.or(case.speed_rpm)
        };
        s.filter(|s| s.is_finite() && *s > 0.0).ok_or_else(|| {
            crate::Error::input("a positive speed is needed: --speed RPM or speed_rpm in the case")
        })
    };
    let build = |p: f64| -> crate::Result<(Model, f64)> {
        let mut src = source.clone();
        src.set(&format!("{path}={}", crate::sweep::spec::toml_number(p)))?;
        let case = src.case()?;
        let speed = speed_of(&case)?;
        Ok((Model::from_case(&case)?, speed))
    };
    // Bad paths or values fail here, before any work (exit 2).
    let (model0, speed0) = build(p0)?;
    build(p1)?;
    let out = OutDir::open(a.common.out.as_deref())?;
    let omega0 = speed0 * std::f64::consts::PI / 30.0;
    let sys0 = model0.system(omega0);
    let period = 2.0 * std::f64::consts::PI / omega0;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 64.0),
            ..Default::default()
        },
        n_samples: 64,
        discard_samples: 64 * a.transient,
        record: vec![],
        ..Default::default()
    };
    let tr = solve::simulate(&sys0, Method::Exact, &Initial::LinearSteadyState, &opts)?;
    let family = |p: f64| {
        let (m, s) = build(p).expect("checked at both ends; values in between are valid");
        m.system(s * std::f64::consts::PI / 30.0)
    };
    let mut copts = ContinuationOptions::new(p0, p1);
    copts.shooting = ShootingOptions {
        periods: a.periods,
        ..Default::default()
    };
    let branch = continue_branch(family, &tr.final_state, &copts)?;
    let pts: Vec<serde_json::Value> = branch
        .points
        .iter()
        .map(|b| json!({"p": b.p, "stable": b.stable, "max_modulus": b.max_modulus, "n_unstable": b.n_unstable}))
        .collect();
    let bifs: Vec<serde_json::Value> = branch
        .bifurcations
        .iter()
        .map(|b| {
            json!({"p": b.p, "bracket": [b.bracket.0, b.bracket.1], "located": b.located,
                        "kind": b.kind, "multiplier": [b.multiplier.re, b.multiplier.im],
                        "stable_before": b.stable_before, "stable_after": b.stable_after})
        })
        .collect();
    let report = json!({"param": path, "periods": a.periods, "points": pts, "bifurcations": bifs,
                        "stop": format!("{:?}", branch.stop)});
    if let Some(out) = out {
        let xs: Vec<f64> = branch.points.iter().map(|b| b.p).collect();
        out.csv(
            "branch.csv",
            &[
                (path.to_string(), xs.clone()),
                (
                    "max_modulus".into(),
                    branch.points.iter().map(|b| b.max_modulus).collect(),
                ),
                (
                    "stable".into(),
                    branch
                        .points
                        .iter()
                        .map(|b| if b.stable { 1.0 } else { 0.0 })
                        .collect(),
                ),
            ],
        )?;
        let mut lp = LinePlot::new(
            format!("Floquet multipliers along the P{} branch", a.periods),
            path,
            "largest |μ|",
            vec![
                Series::new(
                    "largest |μ|",
                    xs.clone(),
                    branch.points.iter().map(|b| b.max_modulus).collect(),
                ),
                Series::new("|μ| = 1", vec![xs[0], *xs.last().unwrap()], vec![1.0, 1.0]).dashed(),
            ],
        );
        lp.markers = branch
            .bifurcations
            .iter()
            .map(|b| VMarker {
                x: b.p,
                label: format!("{:?}", b.kind),
            })
            .collect();
        plot::line_plot(&out.path("branch"), &lp)?;
        out.finish(&report)?;
    }
    if a.common.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("plain JSON")
        );
    } else {
        println!(
            "P{} branch over {path}: {} points, stop {:?}",
            a.periods,
            branch.points.len(),
            branch.stop
        );
        for s in branch.segments() {
            println!(
                "  {} .. {}: {}",
                s.p_from,
                s.p_to,
                if s.stable { "stable" } else { "unstable" }
            );
        }
        for b in &branch.bifurcations {
            println!(
                "  {:?} at {} (multiplier {:.4}{:+.4}i)",
                b.kind, b.p, b.multiplier.re, b.multiplier.im
            );
        }
    }
    Ok(())
}
