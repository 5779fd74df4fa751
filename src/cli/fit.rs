//! `fit`: model updating by bounded least squares ([`crate::fit`]).

use super::args::{self, FitArgs};
use super::output::OutDir;
use super::{CliError, CliResult};
use crate::fit::{self, lm, Evaluation, FitReport, Problem};
use crate::model::case::Direction;
use crate::model::{CaseSource, LinearSupport};
use serde_json::{json, Map, Value};
use std::time::Instant;

fn problem(a: &FitArgs) -> CliResult<Problem> {
    let mut source = CaseSource::from_file(&a.common.case)?;
    for s in &a.common.set {
        source.set(s)?;
    }
    let params = a
        .param
        .iter()
        .map(|s| fit::parse_param(s))
        .collect::<crate::Result<Vec<_>>>()?;
    let targets = a
        .target
        .iter()
        .map(|s| fit::parse_target(s))
        .collect::<crate::Result<Vec<_>>>()?;
    let mut names = std::collections::HashSet::new();
    for t in &targets {
        if !names.insert(t.name.clone()) {
            return Err(CliError::usage(format!("--target {}: given twice", t.name)));
        }
    }
    let support = match a.common.regime.as_str() {
        "bolts" => LinearSupport::Bolts,
        _ => LinearSupport::Contact,
    };
    let direction = if a.dir == "z" {
        Direction::Z
    } else {
        Direction::Y
    };
    if a.max_iter == 0 {
        return Err(CliError::usage("--max-iter 0: need at least one iteration"));
    }
    Ok(Problem {
        source,
        params,
        targets,
        evaluation: Evaluation {
            support,
            speeds_rpm: args::parse_step_range("--speeds", &a.speeds)?,
            direction,
        },
        settings: lm::Settings {
            max_iterations: a.max_iter,
            ..lm::Settings::default()
        },
    })
}

/// The report as JSON (DESIGN.md "Round 2 interfaces", extended).
fn report_json(r: &FitReport, wall_s: f64, fitted: Option<String>) -> Value {
    let by_param = |f: &dyn Fn(&fit::ParamFit) -> Value| -> Map<String, Value> {
        r.params.iter().map(|p| (p.name.clone(), f(p))).collect()
    };
    let by_target = |f: &dyn Fn(&fit::TargetFit) -> Value| -> Map<String, Value> {
        r.targets.iter().map(|t| (t.name.clone(), f(t))).collect()
    };
    let undetermined: Vec<Value> = r
        .undetermined
        .iter()
        .map(|d| {
            let dir: Map<String, Value> = r
                .params
                .iter()
                .zip(&d.components)
                .map(|(p, c)| (p.name.clone(), json!(c)))
                .collect();
            json!({ "singular_value": d.singular_value, "direction": dir })
        })
        .collect();
    json!({
        "params": by_param(&|p| json!(p.value)),
        "residuals": by_target(&|t| json!(t.model - t.target)),
        "singular_values": r.singular_values,
        "converged": r.converged,
        "standard_errors": by_param(&|p| json!(p.standard_error)),
        "weighted_residuals": by_target(&|t| json!(t.weighted_residual)),
        "undetermined": undetermined,
        "parameters": r.params,
        "targets": r.targets,
        "cost": r.cost,
        "iterations": r.iterations,
        "evaluations": r.evaluations,
        "stop": r.stop,
        "fitted_case": fitted,
        "wall_s": wall_s,
    })
}

fn print_text(r: &FitReport, case: &str, wall_s: f64) {
    println!(
        "Fit of {case}: {} after {} iterations ({} model evaluations, {wall_s:.2} s), cost {:.3e}",
        if r.converged {
            "converged"
        } else {
            "NOT converged"
        },
        r.iterations,
        r.evaluations,
        r.cost
    );
    println!(
        "{:<36} {:>14} {:>14} {:>12} {:>23}",
        "parameter", "start", "fitted", "std error", "bounds"
    );
    for p in &r.params {
        let se = p
            .standard_error
            .map(|s| format!("{s:.4e}"))
            .unwrap_or_else(|| "undetermined".into());
        println!(
            "{:<36} {:>14.8e} {:>14.8e} {:>12} {:>11.4e}:{:<11.4e}{}",
            p.name,
            p.initial,
            p.value,
            se,
            p.lo,
            p.hi,
            if p.at_bound { " at bound" } else { "" }
        );
    }
    println!(
        "{:<36} {:>14} {:>14} {:>14} {:>10}",
        "target", "value ± sigma", "start", "fitted", "residual/σ"
    );
    for t in &r.targets {
        println!(
            "{:<36} {:>14} {:>14.6e} {:>14.6e} {:>10.3e}",
            t.name,
            format!("{:.6e}±{:.1e}", t.target, t.sigma),
            t.initial,
            t.model,
            t.weighted_residual
        );
    }
    let sv: Vec<String> = r
        .singular_values
        .iter()
        .map(|s| format!("{s:.4e}"))
        .collect();
    println!(
        "singular values (weighted Jacobian, fitting coordinates): {}",
        sv.join(", ")
    );
    for d in &r.undetermined {
        let comps: Vec<String> = r
            .params
            .iter()
            .zip(&d.components)
            .map(|(p, c)| format!("{c:+.4} {}", p.name))
            .collect();
        println!(
            "undetermined direction (σ = {:.2e}): {}",
            d.singular_value,
            comps.join(" ")
        );
    }
}

pub fn fit(a: FitArgs) -> CliResult<()> {
    let start = Instant::now();
    let problem = problem(&a)?;
    let report = fit::fit(&problem)?;
    let wall_s = start.elapsed().as_secs_f64();
    let case = a.common.case.display().to_string();
    if !report.converged {
        if a.common.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&report_json(&report, wall_s, None))
                    .expect("JSON of plain data")
            );
        } else {
            print_text(&report, &case, wall_s);
        }
        return Err(CliError {
            code: 1,
            message: format!(
                "fit of {case} did not converge ({:?} after {} iterations, cost {:.3e}); no \
                 fitted case written",
                report.stop, report.iterations, report.cost
            ),
        });
    }
    let mut fitted = None;
    let values: Vec<f64> = report.params.iter().map(|p| p.value).collect();
    let text = problem.fitted_case_text(&values)?;
    let mut summary = report_json(&report, wall_s, None);
    if let Some(out) = OutDir::open(a.common.out.as_deref())? {
        let path = out.path("fitted.toml");
        crate::io::write_atomic(&path, text.as_bytes())?;
        fitted = Some(path.display().to_string());
        summary["fitted_case"] = json!(fitted);
        out.finish(&summary)?;
    }
    if a.common.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report, wall_s, fitted))
                .expect("JSON of plain data")
        );
    } else {
        print_text(&report, &case, wall_s);
        if let Some(f) = fitted {
            println!("fitted case: {f}");
        }
    }
    Ok(())
}
