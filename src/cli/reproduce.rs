//! `reproduce ma2013`: every study of the seed paper, its figures, and Table 4 side by side.

use super::args::ReproduceArgs;
use super::output::OutDir;
use super::{CliError, CliResult};
use crate::figures::{orbit_data, poincare_panel};
use crate::io::{self, FigureRef, FileLink, HtmlTable, IndexPage, Section};
use crate::linear::{self, UnbalanceResponse};
use crate::model::{load_case_str, LinearSupport, Model, NodeDof};
use crate::plot::{
    self, BifurcationColumn, BifurcationPlot, OrbitPlot, PoincarePlot, VMarker, WaterfallLine,
    WaterfallPlot,
};
use crate::reproduce::ma2013::{self, Study, StudyKind, Table4Row, Variant};
use crate::run::{run_point, RunSpec};
use serde_json::json;
use std::time::Instant;

/// Fidelity of the runs.
struct Fidelity {
    study: RunSpec,
    bif: RunSpec,
    bif_lambda_step: f64,
    bif_gamma_step: f64,
}

fn fidelity(quick: bool) -> Fidelity {
    let mut study = RunSpec::new(ma2013::N1);
    let mut bif = RunSpec::new(ma2013::N1);
    bif.lyapunov = false;
    bif.floquet = false;
    // Start from the linear steady state of the equilibrium's regime: without gravity the
    // equilibrium is the kink y_p = 0 itself, and a start at rest there chatters.
    study.initial = crate::solve::Initial::LinearSteadyState;
    bif.initial = crate::solve::Initial::LinearSteadyState;
    if quick {
        study.transient = 200;
        study.revs = 1000;
        study.lyapunov_revs = 200;
        bif.transient = 150;
        bif.revs = 60;
        Fidelity {
            study,
            bif,
            bif_lambda_step: 1.0,
            bif_gamma_step: 0.5,
        }
    } else {
        study.transient = 500;
        study.revs = 1200;
        study.lyapunov_revs = 400;
        bif.transient = 400;
        bif.revs = 100;
        Fidelity {
            study,
            bif,
            bif_lambda_step: 0.25,
            bif_gamma_step: 0.125,
        }
    }
}

pub fn reproduce(a: ReproduceArgs) -> CliResult<()> {
    if a.paper != "ma2013" {
        return Err(CliError::usage(format!(
            "reproduce {}: unknown study (available: ma2013)",
            a.paper
        )));
    }
    let start = Instant::now();
    let dir = a.out.clone().unwrap_or_else(|| "out/ma2013".into());
    let out = OutDir::open(Some(&dir))?.expect("folder given");
    let mut fid = fidelity(a.quick);
    let reduce = super::simulate::reduce_options(&a.reduce)?;
    fid.study.reduce = reduce;
    fid.bif.reduce = reduce;
    let variant = Variant {
        sets: a.set.clone(),
    };
    super::provenance::case(
        "cases/ma2013.toml (built in)".as_ref(),
        ma2013::CASE_TEXT,
        Some("ma2013"),
        &a.set,
    );
    for (what, spec) in [
        ("study runs", &fid.study),
        ("bifurcation columns", &fid.bif),
    ] {
        for w in crate::run::foreseen_warnings(spec) {
            eprintln!("warning: {what}: {w}");
        }
    }
    let mut timings = serde_json::Map::new();
    let mut sections = Vec::new();

    let t = Instant::now();
    sections.push(fig4(&out, &variant)?);
    timings.insert("fig4_s".into(), json!(t.elapsed().as_secs_f64()));

    // Every study point and every bifurcation column in one nested parallel pass, so that the
    // two cores stay busy across studies of few, unequal points.
    use rayon::prelude::*;
    let studies = ma2013::studies();
    let n_points: usize = studies.iter().map(|s| s.points.len()).sum();
    eprintln!(
        "reproduce: {} studies, {n_points} points, and a bifurcation diagram each",
        studies.len()
    );
    let t = Instant::now();
    let mut results: Vec<(Vec<ma2013::PointOutcome>, BifRuns)> = studies
        .par_iter()
        .map(|s| {
            rayon::join(
                || ma2013::run_study(s, &variant, &fid.study),
                || bifurcation_runs(s, &variant, &fid),
            )
        })
        .collect();
    timings.insert("runs_s".into(), json!(t.elapsed().as_secs_f64()));
    // Every number of every run checked, as `simulate` checks its own: a run with a NaN or ±inf
    // is a failed point with that reason (it would be `null`/"missing" in the JSON otherwise).
    for (outcomes, bif) in &mut results {
        for o in outcomes.iter_mut() {
            o.result = std::mem::replace(&mut o.result, Err(crate::Error::numerical("")))
                .and_then(checked_run);
        }
        for (_, r) in bif.cols.iter_mut() {
            *r = std::mem::replace(r, Err(crate::Error::numerical(""))).and_then(checked_run);
        }
    }
    let t = Instant::now();
    let mut rows: Vec<Table4Row> = Vec::new();
    for (study, (outcomes, bif)) in studies.iter().zip(&results) {
        let study_rows = ma2013::table4_rows(study, outcomes);
        sections.push(study_section(&out, study, outcomes, &study_rows)?);
        rows.extend(study_rows);
        sections.push(bifurcation_section(&out, study, &fid, bif)?);
    }
    timings.insert("figures_s".into(), json!(t.elapsed().as_secs_f64()));

    let compared: Vec<&Table4Row> = rows.iter().filter(|r| r.agree.is_some()).collect();
    let agreed = compared.iter().filter(|r| r.agree == Some(true)).count();
    write_table4(&out, &rows)?;
    sections.insert(0, table4_section(&rows, agreed, compared.len()));
    let page =
        IndexPage {
            title: "Ma, Huang, Zhang & Niu (2013) reproduced with rotorfault".into(),
            intro: Some(format!(
            "Reconstructed rig cases/ma2013.toml (docs/seed-rig.md){}. Verdicts agree with the \
             seed's Table 4 at {agreed} of {} points. Mode: {}.",
            if a.set.is_empty() { String::new() } else { format!(" with {}", a.set.join(", ")) },
            compared.len(),
            if a.quick { "quick (short runs, coarse bifurcation diagrams)" } else { "full" }
        )),
            sections,
        };
    io::write_index(out.dir(), &page)?;
    let summary = json!({
        "paper": "ma2013",
        "quick": a.quick,
        "overrides": a.set,
        "agreements": agreed,
        "compared": compared.len(),
        "points": rows.len(),
        "model": models_summary(&rows, &results),
        "timings_s": timings,
        "wall_s": start.elapsed().as_secs_f64(),
    });
    out.finish(&summary)?;
    println!(
        "reproduce ma2013: {agreed}/{} verdicts agree with the seed's Table 4; model {}; {:.1} s; open {}/index.html",
        compared.len(),
        summary["model"]["kind"].as_str().unwrap_or("?"),
        start.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(())
}

/// The run, or a numerical failure if a number it reports is not finite
/// ([`super::simulate::check_finite_result`]).
fn checked_run(r: crate::run::RunResult) -> crate::Result<crate::run::RunResult> {
    super::simulate::check_finite_result(&r).map_err(|e| crate::Error::numerical(e.message))?;
    Ok(r)
}

/// What ran over the study points and bifurcation columns: `kind` `"reduced"`, `"full"` or
/// `"mixed"`, the largest coordinate count and certified error, and the count of each kind.
fn models_summary(
    rows: &[Table4Row],
    results: &[(Vec<ma2013::PointOutcome>, BifRuns)],
) -> serde_json::Value {
    use crate::solve::reduce::{ModelInfo, ModelKind};
    let infos: Vec<&ModelInfo> = rows
        .iter()
        .filter_map(|r| r.model.as_ref())
        .chain(
            results
                .iter()
                .flat_map(|(_, b)| b.cols.iter().filter_map(|(_, r)| r.as_ref().ok()))
                .map(|r| &r.model),
        )
        .collect();
    let reduced = infos
        .iter()
        .filter(|m| m.kind == ModelKind::Reduced)
        .count();
    let full = infos.len() - reduced;
    let kind = match (reduced, full) {
        (_, 0) => "reduced",
        (0, _) => "full",
        _ => "mixed",
    };
    json!({
        "kind": kind,
        "coordinates": infos.iter().map(|m| m.coordinates).max(),
        "certified_error": infos.iter().map(|m| m.certified_error).fold(0.0, f64::max),
        "reduced_runs": reduced,
        "full_runs": full,
    })
}

/// Fig. 4: unbalance response of node 19 (y) under both loading conditions, pedestal on the base.
fn fig4(out: &OutDir, variant: &Variant) -> CliResult<Section> {
    let speeds: Vec<f64> = (1..=1000).map(|i| 10.0 * i as f64).collect();
    let mut curves: Vec<(String, UnbalanceResponse)> = Vec::new();
    for (cond, phase) in [(1, "0"), (2, "180")] {
        let mut sets = vec![format!("unbalance[1].phase_deg={phase}")];
        sets.extend(variant.sets.iter().cloned());
        let case = load_case_str(ma2013::CASE_TEXT, "cases/ma2013.toml", &sets)?;
        let model = Model::from_case(&case)?;
        let dof = model.dof(19, NodeDof::Y);
        let r = linear::unbalance_response(&model, &speeds, dof, LinearSupport::Contact, None)?;
        curves.push((format!("condition {cond}"), r));
    }
    let mut cols = vec![("speed_rpm".to_string(), speeds.clone())];
    for (name, r) in &curves {
        cols.push((
            format!("{}_amplitude_um", name.replace(' ', "")),
            r.amplitude.iter().map(|a| a * 1e6).collect(),
        ));
    }
    out.csv_checked("fig04_unbalance.csv", &cols, &[])?;
    let series = curves
        .iter()
        .map(|(n, r)| {
            plot::Series::new(
                n.clone(),
                speeds.clone(),
                r.amplitude.iter().map(|a| (a * 1e6).max(1e-9)).collect(),
            )
        })
        .collect();
    let mut p = plot::LinePlot::new(
        "Fig. 4 — unbalance response of disc 2 (node 19), y, pedestal on the base",
        "Speed (r/min)",
        "Amplitude (µm, 0-peak)",
        series,
    );
    p.panels[0].log_y = true;
    let mut text = String::new();
    for (name, r) in &curves {
        if let Some(top) = r
            .peaks
            .iter()
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        {
            p.markers.push(VMarker {
                x: top.speed_rpm,
                label: format!("{name}: {:.0} r/min", top.speed_rpm),
            });
            text.push_str(&format!(
                "{name}: largest peak {:.1} µm at {:.0} r/min (AF {}). ",
                top.amplitude * 1e6,
                top.speed_rpm,
                top.amplification_factor
                    .map_or("undefined: no half-power band".into(), |af| format!(
                        "{af:.1}"
                    ))
            ));
        }
    }
    plot::line_plot(&out.path("fig04_unbalance"), &p)?;
    Ok(Section {
        heading: "Fig. 4 — unbalance response".into(),
        text: Some(text),
        figures: vec![FigureRef::new(
            "fig04_unbalance",
            "Condition 1 (0°/0°) excites the first mode, condition 2 (0°/180°) the second",
        )],
        tables: vec![],
        files: vec![FileLink::new("fig04_unbalance.csv", "data")],
    })
}

fn value_label(study: &Study, v: f64) -> String {
    match study.kind {
        StudyKind::Gamma => format!("γ = {v}"),
        _ => format!("λ = {v}"),
    }
}

fn study_title(study: &Study) -> String {
    let what = match study.kind {
        StudyKind::Lambda => "bolt stiffness λ inside the clearance (δ1 = ∞)".to_string(),
        StudyKind::LambdaClearance => "bolt stiffness λ with clearance δ1 = 1 mm".to_string(),
        StudyKind::Gamma => "speed ratio γ = ω/ω_n1 at λ = 4".to_string(),
    };
    let speed = match study.kind {
        StudyKind::Gamma => String::new(),
        _ => format!(
            ", {} r/min",
            if study.condition == 1 {
                ma2013::N1
            } else {
                ma2013::N2
            }
        ),
    };
    format!("condition {}: {what}{speed}", study.condition)
}

fn study_section(
    out: &OutDir,
    study: &Study,
    outcomes: &[ma2013::PointOutcome],
    rows: &[Table4Row],
) -> CliResult<Section> {
    let ok: Vec<(f64, &crate::run::RunResult)> = outcomes
        .iter()
        .filter_map(|o| o.result.as_ref().ok().map(|r| (o.value, r)))
        .collect();
    let cascade = format!("fig{:02}_cascade", study.fig_cascade);
    let orbits = format!("fig{:02}_orbits", study.fig_cascade);
    let poinc = format!("fig{:02}_poincare", study.fig_poincare);
    let mut figures = Vec::new();
    if !ok.is_empty() {
        let lines = ok
            .iter()
            .map(|(v, r)| WaterfallLine {
                label: format!("{v}"),
                order: r.spectrum_y.orders(),
                amplitude: r.spectrum_y.amplitude.iter().map(|a| a * 1e6).collect(),
            })
            .collect();
        let mut w = WaterfallPlot::new(
            format!(
                "Fig. {} — spectrum cascade of node 26 (y), {}",
                study.fig_cascade,
                study_title(study)
            ),
            study.param_label(),
            lines,
        );
        w.max_order = Some(4.0);
        plot::waterfall(&out.path(&cascade), &w)?;
        let o = OrbitPlot::new(
            format!(
                "Fig. {} — orbits of node 26 (equal scales, last 40 rev)",
                study.fig_cascade
            ),
            ok.iter()
                .map(|(v, r)| {
                    orbit_data(
                        r,
                        &format!("{}: {}", value_label(study, *v), r.classification.verdict),
                    )
                })
                .collect(),
        );
        plot::orbit(&out.path(&orbits), &o)?;
        let p = PoincarePlot::new(
            format!("Fig. {} — Poincaré maps of node 26", study.fig_poincare),
            "z (µm)",
            "y (µm)",
            ok.iter()
                .map(|(v, r)| poincare_panel(r, &value_label(study, *v)))
                .collect(),
        );
        plot::poincare(&out.path(&poinc), &p)?;
        figures = vec![
            FigureRef::new(
                &cascade,
                "Spectrum cascade (amplitude of y in µm against orders of running speed)",
            ),
            FigureRef::new(
                &orbits,
                "Rotor orbits of node 26 with once-per-revolution points",
            ),
            FigureRef::new(&poinc, "Poincaré maps (once per revolution)"),
        ];
    }
    let table = HtmlTable {
        caption: Some("Seed (Table 4) and ours".into()),
        header: [
            "value",
            "speed (r/min)",
            "seed",
            "ours",
            "agree",
            "λ_max (1/rev)",
            "0–1 K",
            "lines",
            "reason",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: rows.iter().map(row_cells).collect(),
    };
    Ok(Section {
        heading: format!(
            "Figs. {}–{} — {}",
            study.fig_cascade,
            study.fig_poincare,
            study_title(study)
        ),
        text: None,
        figures,
        tables: vec![table],
        files: vec![],
    })
}

fn row_cells(r: &Table4Row) -> Vec<String> {
    vec![
        format!("{}", r.value),
        format!("{:.0}", r.speed_rpm),
        r.seed.unwrap_or("—").to_string(),
        r.ours.clone(),
        agree_cell(r),
        r.lyapunov_per_rev
            .map(|l| format!("{l:.3}"))
            .unwrap_or_default(),
        r.zero_one_k.map(|k| format!("{k:.2}")).unwrap_or_default(),
        r.dominant_lines.clone(),
        r.reason.clone(),
    ]
}

/// The agree cell: yes / no / —, and "(borderline)" where the full model's own verdict is not
/// robust ([`crate::reproduce::ma2013::BORDERLINE`]).
fn agree_cell(r: &Table4Row) -> String {
    let a = match r.agree {
        Some(true) => "yes",
        Some(false) => "no",
        None => "—",
    };
    match r.borderline {
        Some(_) => format!("{a} (borderline)"),
        None => a.to_string(),
    }
}

fn table4_section(rows: &[Table4Row], agreed: usize, compared: usize) -> Section {
    Section {
        heading: format!("Table 4 side by side — {agreed}/{compared} agree"),
        text: Some("Seed verdicts from its Table 4; ours from Poincaré points, Lyapunov exponent and 0–1 test (docs/reproduction.md). \"(borderline)\": the full model's own verdict moves under a 1e-12 … 1e-9 relative change of the start there (column borderline of table4.csv says why), so --reduce auto and off may differ.".into()),
        figures: vec![],
        tables: vec![HtmlTable {
            caption: None,
            header: ["condition", "study", "value", "seed", "seed features", "ours", "agree", "our lines"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows: rows
                .iter()
                .map(|r| {
                    vec![
                        r.condition.to_string(),
                        r.study.to_string(),
                        format!("{}", r.value),
                        r.seed.unwrap_or("—").into(),
                        r.seed_features.into(),
                        r.ours.clone(),
                        agree_cell(r),
                        r.dominant_lines.clone(),
                    ]
                })
                .collect(),
        }],
        files: vec![
            FileLink::new("table4.csv", "CSV"),
            FileLink::new("table4.json", "JSON"),
            FileLink::new("table4.md", "Markdown"),
        ],
    }
}

fn write_table4(out: &OutDir, rows: &[Table4Row]) -> CliResult<()> {
    // A missing value is an empty cell (CSV) or `null` (JSON), with its reason in `missing`;
    // a NaN is a numerical failure and nothing is written.
    let t = table4_csv(rows);
    super::output::check_table("table4.csv", &t)?;
    let json = serde_json::to_string_pretty(rows).expect("plain data");
    io::write_atomic(&out.path("table4.json"), json.as_bytes())?;
    out.table_checked("table4.csv", &t)?;
    let mut md = String::from("| condition | study | value | seed | seed features | ours | agree | our lines |\n|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.condition,
            r.study,
            r.value,
            r.seed.unwrap_or("—"),
            r.seed_features,
            r.ours,
            agree_cell(r),
            r.dominant_lines
        ));
    }
    io::write_atomic(&out.path("table4.md"), md.as_bytes())?;
    Ok(())
}

/// The CSV table of Table 4: `lyapunov_per_rev` and `zero_one_k` empty where missing, and a
/// `missing` column with the reasons ([`Table4Row::missing`]).
fn table4_csv(rows: &[Table4Row]) -> io::Table {
    io::Table::new()
        .with_f64(
            "condition",
            rows.iter().map(|r| r.condition as f64).collect(),
        )
        .with_str("study", rows.iter().map(|r| r.study.to_string()).collect())
        .with_f64("value", rows.iter().map(|r| r.value).collect())
        .with_f64("speed_rpm", rows.iter().map(|r| r.speed_rpm).collect())
        .with_str(
            "seed",
            rows.iter()
                .map(|r| r.seed.unwrap_or("").to_string())
                .collect(),
        )
        .with_str("ours", rows.iter().map(|r| r.ours.clone()).collect())
        .with_str(
            "agree",
            rows.iter()
                .map(|r| r.agree.map(|a| a.to_string()).unwrap_or_default())
                .collect(),
        )
        .with_opt_f64(
            "lyapunov_per_rev",
            rows.iter().map(|r| r.lyapunov_per_rev).collect(),
        )
        .with_opt_f64("zero_one_k", rows.iter().map(|r| r.zero_one_k).collect())
        .with_str(
            "lines",
            rows.iter().map(|r| r.dominant_lines.clone()).collect(),
        )
        .with_str("reason", rows.iter().map(|r| r.reason.clone()).collect())
        .with_str(
            "missing",
            rows.iter().map(|r| r.missing.join("; ")).collect(),
        )
        .with_str(
            "borderline",
            rows.iter()
                .map(|r| r.borderline.unwrap_or("").to_string())
                .collect(),
        )
}

/// A finer sweep of the study's parameter (beyond the seed): y of the once-per-revolution
/// samples against the parameter, the seed's values marked.
fn bifurcation_runs(study: &Study, variant: &Variant, fid: &Fidelity) -> BifRuns {
    use rayon::prelude::*;
    let values: Vec<f64> = match study.kind {
        StudyKind::Gamma => {
            let n = ((6.0 - 0.5) / fid.bif_gamma_step).round() as usize;
            (0..=n)
                .map(|i| 0.5 + fid.bif_gamma_step * i as f64)
                .collect()
        }
        _ => {
            let lo = study
                .points
                .iter()
                .map(|p| p.0)
                .fold(f64::INFINITY, f64::min);
            let hi = study
                .points
                .iter()
                .map(|p| p.0)
                .fold(f64::NEG_INFINITY, f64::max);
            let n = ((hi - lo) / fid.bif_lambda_step).round() as usize;
            (0..=n)
                .map(|i| hi - fid.bif_lambda_step * i as f64)
                .collect()
        }
    };
    let cols: Vec<(
        f64,
        std::result::Result<crate::run::RunResult, crate::Error>,
    )> = values
        .par_iter()
        .map(|&v| {
            let r = ma2013::model_for(study, v, variant).and_then(|(model, speed)| {
                let mut spec = fid.bif.clone();
                spec.speed_rpm = speed;
                run_point(&model, &spec)
            });
            (v, r)
        })
        .collect();
    BifRuns { values, cols }
}

/// The runs of a bifurcation diagram: parameter values and each run's outcome.
struct BifRuns {
    values: Vec<f64>,
    cols: Vec<(
        f64,
        std::result::Result<crate::run::RunResult, crate::Error>,
    )>,
}

fn bifurcation_section(
    out: &OutDir,
    study: &Study,
    fid: &Fidelity,
    bif: &BifRuns,
) -> CliResult<Section> {
    let (values, cols) = (&bif.values, &bif.cols);
    let stem = format!("bifurcation_{}", study.id);
    let columns: Vec<BifurcationColumn> = cols
        .iter()
        .filter_map(|(v, r)| {
            r.as_ref().ok().map(|r| BifurcationColumn {
                param: *v,
                values: r.poincare.iter().map(|p| p[0] * 1e6).collect(),
                verdict: Some(r.classification.verdict.to_string()),
            })
        })
        .collect();
    let failed = cols.iter().filter(|(_, r)| r.is_err()).count();
    let heading = format!(
        "Beyond the seed — bifurcation diagram, {}",
        study_title(study)
    );
    if columns.is_empty() {
        // Every column failed (a diverging variant): say why instead of drawing an empty plot.
        let why = cols
            .iter()
            .find_map(|(v, r)| r.as_ref().err().map(|e| format!("at {v}: {e}")))
            .unwrap_or_else(|| "no parameter values".into());
        return Ok(Section {
            heading,
            text: Some(format!(
                "All {} runs failed, no diagram; the first: {why}.",
                cols.len()
            )),
            figures: vec![],
            tables: vec![],
            files: vec![],
        });
    }
    let mut p = BifurcationPlot::new(
        format!(
            "Bifurcation diagram ({}), condition {}",
            study.kind.as_str(),
            study.condition
        ),
        study.param_label(),
        "y of node 26, once per revolution (µm)",
        columns,
    );
    p.color_by_verdict = true;
    p.marks = study
        .points
        .iter()
        .map(|&(v, s)| VMarker {
            x: v,
            label: s.unwrap_or("").to_string(),
        })
        .collect();
    plot::bifurcation(&out.path(&stem), &p)?;
    Ok(Section {
        heading,
        text: Some(format!(
            "{} parameter values, {} transient + {} recorded revolutions each{}; the seed's values and verdicts are marked.",
            values.len(),
            fid.bif.transient,
            fid.bif.revs,
            if failed > 0 { format!(", {failed} failed") } else { String::new() }
        )),
        figures: vec![FigureRef::new(&stem, "Poincaré values of y against the parameter, coloured by verdict")],
        tables: vec![],
        files: vec![],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(lyap: Option<f64>, missing: &[&str]) -> Table4Row {
        Table4Row {
            condition: 1,
            study: "lambda",
            value: 4.0,
            speed_rpm: 1680.0,
            seed: Some("P1"),
            seed_features: "",
            ours: "P1".into(),
            agree: Some(true),
            reason: "r".into(),
            lyapunov_per_rev: lyap,
            zero_one_k: None,
            distinct_poincare_points: Some(1),
            dominant_lines: "1X".into(),
            model: None,
            borderline: None,
            missing: missing.iter().map(|s| s.to_string()).collect(),
        }
    }

    #[test]
    fn table4_missing_values_are_empty_cells_with_reasons_and_nan_fails() {
        let rows = [
            row(Some(-0.25), &["zero_one_k: skipped"]),
            row(
                None,
                &[
                    "lyapunov_per_rev: undefined: sliding",
                    "zero_one_k: skipped",
                ],
            ),
        ];
        let t = table4_csv(&rows);
        super::super::output::check_table("table4.csv", &t).unwrap();
        let text = t.to_csv_string().unwrap();
        assert!(!text.contains("NaN"), "{text}");
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].ends_with(",lyapunov_per_rev,zero_one_k,lines,reason,missing,borderline"));
        assert!(
            lines[1].ends_with(",-0.25,,1X,r,zero_one_k: skipped,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2]
                .ends_with(",,,1X,r,lyapunov_per_rev: undefined: sliding; zero_one_k: skipped,"),
            "{}",
            lines[2]
        );
        // A borderline point says so in the agree cell and why in the CSV.
        let mut b = row(Some(-0.25), &[]);
        b.agree = Some(false);
        b.borderline = crate::reproduce::ma2013::borderline("c2-gamma", 5.0);
        assert_eq!(agree_cell(&b), "no (borderline)");
        assert_eq!(agree_cell(&rows[0]), "yes");
        let text = table4_csv(&[b]).to_csv_string().unwrap();
        assert!(text.contains("zero band"), "{text}");
        // A NaN that reached a row is a numerical failure naming the column and row.
        let e = super::super::output::check_table(
            "table4.csv",
            &table4_csv(&[row(Some(f64::NAN), &[])]),
        )
        .unwrap_err();
        assert_eq!(e.code, 1);
        assert!(
            e.message
                .contains("table4.csv: column `lyapunov_per_rev`, row 1 is NaN"),
            "{}",
            e.message
        );
    }
}
