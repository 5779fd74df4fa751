//! `simulate`: one nonlinear run.

use super::args::{RunArgs, SimulateArgs};
use super::linear_cmds::build;
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::io::{self, NpyArray};
use crate::model::{Case, Model};
use crate::run::{run_point, RunResult, RunSpec};
use crate::solve::{ImplicitOptions, Initial, Method};
use serde_json::{json, Value};

/// Build the run specification from the flags and the case.
pub fn run_spec(case: &Case, model: &Model, a: &RunArgs) -> CliResult<RunSpec> {
    let (speed, from) = match (a.speed, case.speed_rpm) {
        (Some(s), _) => (s, format!("--speed {s}")),
        (None, Some(s)) => (s, format!("speed_rpm = {s} (the case's default speed)")),
        (None, None) => {
            return Err(CliError::usage(
                "no speed: give --speed RPM or speed_rpm in the case",
            ))
        }
    };
    if !speed.is_finite() || speed <= 0.0 {
        return Err(CliError::usage(format!(
            "{from}: a nonlinear run needs a positive speed (r/min)"
        )));
    }
    if a.revs == 0 {
        return Err(CliError::usage(
            "--revs 0: at least one recorded revolution is needed",
        ));
    }
    if a.samples_per_rev < 4 {
        return Err(CliError::usage("--samples-per-rev: at least 4"));
    }
    let node = a.node.unwrap_or_else(|| case.default_record_node());
    if node == 0 || node > model.n_nodes() {
        return Err(CliError::usage(format!(
            "--node {node}: out of range 1..={}",
            model.n_nodes()
        )));
    }
    let mut spec = RunSpec::new(speed);
    spec.revs = a.revs;
    spec.transient = a.transient;
    spec.samples_per_rev = a.samples_per_rev;
    spec.node = node;
    spec.method = match a.method.as_str() {
        "newmark" => {
            if a.newmark_steps < a.samples_per_rev || a.newmark_steps % a.samples_per_rev != 0 {
                return Err(CliError::usage(format!(
                    "--newmark-steps {}: must be a multiple of --samples-per-rev {}",
                    a.newmark_steps, a.samples_per_rev
                )));
            }
            Method::Newmark {
                steps_per_period: a.newmark_steps,
            }
        }
        "exact" => Method::Exact,
        m => {
            if !(a.rtol > 0.0 && a.rtol < 1.0 && a.atol > 0.0) {
                return Err(CliError::usage(format!(
                    "--rtol {} --atol {}: tolerances must be positive, rtol below 1",
                    a.rtol, a.atol
                )));
            }
            let io = ImplicitOptions {
                rtol: a.rtol,
                atol: a.atol,
                h_max: None,
            };
            if m == "implicit" {
                Method::Implicit(io)
            } else {
                Method::Auto(io)
            }
        }
    };
    spec.initial = match a.initial.as_str() {
        "zero" => Initial::Zero,
        "linear" => Initial::LinearSteadyState,
        _ => Initial::Equilibrium,
    };
    spec.lyapunov = !a.no_lyapunov;
    spec.floquet = !a.no_floquet;
    spec.reduce = reduce_options(&a.reduce)?;
    Ok(spec)
}

/// The reduction options of the flags, checked.
pub fn reduce_options(
    a: &super::args::ReduceArgs,
) -> CliResult<crate::solve::reduce::ReduceOptions> {
    if !(a.reduce_tol.is_finite() && a.reduce_tol > 0.0) {
        return Err(CliError::usage(format!(
            "--reduce-tol {}: must be a positive number",
            a.reduce_tol
        )));
    }
    Ok(a.options())
}

/// The JSON report of a run (DESIGN.md `simulate --json`).
pub fn report(r: &RunResult) -> Value {
    let peaks: Vec<Value> = r
        .spectrum_y
        .peaks(0.01)
        .iter()
        .take(20)
        .map(|p| json!({"order": p.order, "amplitude_m": p.amplitude, "phase_deg": p.phase.to_degrees()}))
        .collect();
    json!({
        "node": r.spec_node,
        "speed_rpm": r.speed_rpm,
        "verdict": r.classification.verdict.to_string(),
        "period": r.classification.verdict.period(),
        "reason": r.classification.reason,
        "lyapunov": r.lyapunov,
        "zero_one_k": r.evidence.zero_one.as_ref().map(|z| z.k),
        "distinct_poincare_points": r.evidence.poincare.distinct,
        "poincare": r.poincare,
        "peak_to_peak": {"y": r.peak_to_peak[0], "z": r.peak_to_peak[1]},
        "spectrum_peaks_y": peaks,
        "switches": r.switches,
        "floquet": floquet_json(r),
        "sliding_s": r.sliding_s,
        "contacts": contacts_json(r),
        "lyapunov_undefined": r.lyapunov_undefined,
        "warnings": r.warnings,
        "method": r.method,
        "model": r.model,
        "signatures": signatures_json(r),
        "wall_s": r.wall_s,
    })
}

/// The contact elements of the run (rub): fraction of the recorded samples in contact and the
/// largest normal force; `[]` without contact elements.
pub fn contacts_json(r: &RunResult) -> Value {
    r.contacts
        .iter()
        .map(|c| {
            json!({
                "name": c.name,
                "contact_fraction": c.fraction,
                "max_contact_force_n": c.max_force_n,
            })
        })
        .collect()
}

/// The run's signatures ([`RunResult::signatures`]) as JSON, or `{"error": ..}`.
pub fn signatures_json(r: &RunResult) -> Value {
    match r.signatures() {
        Ok(s) => json!(s),
        Err(e) => json!({"error": e.to_string()}),
    }
}

/// The shooting check of the run: period, convergence and every Floquet multiplier
/// (`null` when no P`n` candidate was shot).
fn floquet_json(r: &RunResult) -> Value {
    match &r.evidence.floquet {
        Some(f) => json!({
            "period": f.period,
            "converged": f.converged,
            "max_modulus": f.multipliers.iter().map(|m| m.0.hypot(m.1)).fold(f64::NAN, f64::max),
            "multipliers": f.multipliers.iter().map(|m| json!({"re": m.0, "im": m.1, "abs": m.0.hypot(m.1)})).collect::<Vec<_>>(),
        }),
        None => Value::Null,
    }
}

/// Every number `simulate` reports or writes, checked before anything is printed or written
/// (issue #18: a NaN would become `null` in the JSON and `NaN` in the CSV). `sweep` and
/// `reproduce` check each point's run with it too.
pub fn check_finite_result(r: &RunResult) -> CliResult<()> {
    use super::output::require_finite;
    for (what, v) in [
        ("y", &r.y),
        ("z", &r.z),
        ("vy", &r.vy),
        ("vz", &r.vz),
        ("spectrum of y", &r.spectrum_y.amplitude),
        ("spectrum of z", &r.spectrum_z.amplitude),
    ] {
        require_finite(what, v)?;
    }
    let flat: Vec<f64> = r.poincare.iter().flatten().copied().collect();
    require_finite("Poincaré points", &flat)?;
    require_finite("peak-to-peak", &r.peak_to_peak)?;
    if let Some(l) = &r.lyapunov {
        require_finite(
            "Lyapunov exponent",
            &[l.per_s, l.per_rev, l.uncertainty_per_rev],
        )?;
    }
    if let Some(z) = &r.evidence.zero_one {
        require_finite("0–1 test K", &[z.k])?;
    }
    for c in &r.contacts {
        require_finite(
            &format!("contact `{}` (fraction, largest force)", c.name),
            &[c.fraction, c.max_force_n],
        )?;
        require_finite(&format!("contact force of `{}`", c.name), &c.force_n)?;
    }
    Ok(())
}

pub fn simulate(a: SimulateArgs) -> CliResult<()> {
    let (case, model) = build(&a.common)?;
    let spec = run_spec(&case, &model, &a.run)?;
    if let Some(o) = a.max_order {
        if !(o.is_finite() && o > 0.0) {
            return Err(CliError::usage(format!(
                "--max-order {o}: must be a positive order of the running speed"
            )));
        }
    }
    let section = crate::analysis::poincare::SectionPlane::parse(&a.section)
        .map_err(|e| CliError::usage(format!("--section {e}")))?;
    let out = OutDir::open(a.common.out.as_deref())?;
    for w in crate::run::foreseen_warnings(&spec) {
        eprintln!("warning: {w} (raise --revs)");
    }
    let r = run_point(&model, &spec)?;
    check_finite_result(&r)?;
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    let rep = report(&r);
    if let Some(out) = out {
        write_run_files(&out, &r)?;
        let title = format!("{} r/min", spec.speed_rpm);
        crate::figures::run_figures(out.dir(), &r, &title, a.max_order, section)?;
        full_spectrum_figure(out.dir(), &r, &title, a.max_order)?;
        write_index(&out, &r, &title)?;
        out.finish(&rep)?;
    }
    if a.common.json {
        print_json(&rep);
    } else {
        println!(
            "{} at {} r/min, node {}: {} — {}",
            model.name,
            spec.speed_rpm,
            spec.node,
            r.classification.verdict,
            r.classification.reason
        );
        if let Some(l) = r.lyapunov {
            println!(
                "  largest Lyapunov exponent {:.4} /s = {:.5} ± {:.5} per rev",
                l.per_s, l.per_rev, l.uncertainty_per_rev
            );
        }
        if let Ok(s) = r.signatures() {
            println!("  {}", s.summary_line(1e6));
        }
        if r.sliding_s > 0.0 {
            println!("  slid on a switching surface for {:.6} s", r.sliding_s);
        }
        println!("  {}", r.model.describe());
        for c in &r.contacts {
            println!(
                "  {}: in contact {:.1} % of the samples, largest normal force {:.4} N",
                c.name,
                100.0 * c.fraction,
                c.max_force_n
            );
            if let (Some(m), Some(e)) = (c.ring_mean, c.ring_excursion_m) {
                println!(
                    "  {}: stator ring at ({:.3}, {:.3}) µm from rest on average (y, z), up to \
                     {:.3} µm from there; the orbit figure draws its circle at that mean",
                    c.name,
                    m[0] * 1e6,
                    m[1] * 1e6,
                    e * 1e6
                );
            }
        }
        println!(
            "  peak-to-peak y {:.3} µm, z {:.3} µm; {} switches; {:.2} s",
            r.peak_to_peak[0] * 1e6,
            r.peak_to_peak[1] * 1e6,
            r.switches,
            r.wall_s
        );
    }
    Ok(())
}

/// Data files of a run: the whole record as NPZ, the last revolutions as CSV, the Poincaré
/// points and the spectrum as CSV.
pub fn write_run_files(out: &OutDir, r: &RunResult) -> CliResult<()> {
    let mut arrays = vec![
        NpyArray::vector("t_s", r.t.clone()),
        NpyArray::vector("y_m", r.y.clone()),
        NpyArray::vector("z_m", r.z.clone()),
        NpyArray::vector("vy_m_s", r.vy.clone()),
        NpyArray::vector("vz_m_s", r.vz.clone()),
    ];
    if let Some(yp) = &r.yp {
        arrays.push(NpyArray::vector("yp_m", yp.clone()));
    }
    for (i, c) in r.contacts.iter().enumerate() {
        arrays.push(NpyArray::vector(contact_column(i), c.force_n.clone()));
    }
    io::write_npz(&out.path("timeseries.npz"), &arrays)?;
    let spr = r.samples_per_rev;
    let tail = |v: &[f64]| crate::figures::tail(v, spr, crate::figures::SHOWN_REVS).to_vec();
    let mut cols = vec![
        ("t_s".to_string(), tail(&r.t)),
        ("y_m".into(), tail(&r.y)),
        ("z_m".into(), tail(&r.z)),
        ("vy_m_s".into(), tail(&r.vy)),
        ("vz_m_s".into(), tail(&r.vz)),
    ];
    if let Some(yp) = &r.yp {
        cols.push(("yp_m".into(), tail(yp)));
    }
    for (i, c) in r.contacts.iter().enumerate() {
        cols.push((contact_column(i), tail(&c.force_n)));
    }
    out.csv("timeseries_tail.csv", &cols)?;
    // Velocities at the same once-per-revolution samples as y, z (for the (y, ẏ) section).
    let once = |v: &[f64]| -> Vec<f64> {
        crate::analysis::poincare::once_per_rev(v, v, spr)
            .iter()
            .map(|p| p[0])
            .collect()
    };
    out.csv(
        "poincare.csv",
        &[
            (
                "rev".into(),
                (1..=r.poincare.len()).map(|i| i as f64).collect(),
            ),
            ("y_m".into(), r.poincare.iter().map(|p| p[0]).collect()),
            ("z_m".into(), r.poincare.iter().map(|p| p[1]).collect()),
            ("vy_m_s".into(), once(&r.vy)),
            ("vz_m_s".into(), once(&r.vz)),
        ],
    )?;
    out.csv(
        "spectrum.csv",
        &[
            ("order".into(), r.spectrum_y.orders()),
            ("amplitude_y_m".into(), r.spectrum_y.amplitude.clone()),
            ("amplitude_z_m".into(), r.spectrum_z.amplitude.clone()),
        ],
    )?;
    Ok(())
}

/// Column of the normal force of the `i`-th contact element: `contact_force_n` for the first,
/// `contact_force_n_2`, … for the others.
fn contact_column(i: usize) -> String {
    if i == 0 {
        "contact_force_n".into()
    } else {
        format!("contact_force_n_{}", i + 1)
    }
}

fn write_index(out: &OutDir, r: &RunResult, title: &str) -> CliResult<()> {
    use crate::io::{FigureRef, FileLink, HtmlTable, IndexPage, Section};
    let l = r
        .lyapunov
        .map(|l| format!("{:.5} ± {:.5} per rev", l.per_rev, l.uncertainty_per_rev))
        .unwrap_or_else(|| "not computed".into());
    let page = IndexPage {
        title: format!("rotorfault simulate — {title}"),
        intro: Some(format!(
            "Verdict {}: {}",
            r.classification.verdict, r.classification.reason
        )),
        sections: vec![Section {
            heading: "Response".into(),
            text: None,
            figures: vec![
                FigureRef::new(
                    "orbit",
                    "Orbit of the node (last revolutions), once-per-revolution points marked",
                ),
                FigureRef::new(
                    "spectrum",
                    "Amplitude spectrum of y in orders of running speed",
                ),
                FigureRef::new(
                    "full_spectrum",
                    "Full spectrum of y + iz: backward whirl left, forward right",
                ),
                FigureRef::new("poincare", "Poincaré map (once per revolution)"),
                FigureRef::new("time_history", "Time history of the last revolutions"),
            ],
            tables: vec![HtmlTable {
                caption: Some("Evidence".into()),
                header: vec!["quantity".into(), "value".into()],
                rows: vec![
                    vec!["verdict".into(), r.classification.verdict.to_string()],
                    vec![
                        "distinct Poincaré points".into(),
                        r.evidence.poincare.distinct.to_string(),
                    ],
                    vec!["largest Lyapunov exponent".into(), l],
                    vec![
                        "0–1 test K".into(),
                        r.evidence
                            .zero_one
                            .as_ref()
                            .map(|z| format!("{:.3}", z.k))
                            .unwrap_or("n/a (< 1000 revs)".into()),
                    ],
                    vec!["switches (recorded part)".into(), r.switches.to_string()],
                ]
                .into_iter()
                .chain(r.contacts.iter().map(|c| {
                    vec![
                        format!("{}: contact fraction, largest normal force", c.name),
                        format!("{:.1} %, {:.4} N", 100.0 * c.fraction, c.max_force_n),
                    ]
                }))
                .collect(),
            }],
            files: vec![
                FileLink::new("timeseries.npz", "whole record (NumPy)"),
                FileLink::new("timeseries_tail.csv", "last revolutions (CSV)"),
                FileLink::new("poincare.csv", "Poincaré points"),
                FileLink::new("spectrum.csv", "spectrum"),
            ],
        }],
    };
    io::write_index(out.dir(), &page)?;
    Ok(())
}

/// `full_spectrum.png`: the two-sided spectrum of `y + iz` (backward whirl at negative orders),
/// drawn to the same order as the spectrum.
fn full_spectrum_figure(
    dir: &std::path::Path,
    r: &crate::run::RunResult,
    title: &str,
    max_order: Option<f64>,
) -> CliResult<()> {
    let full =
        crate::analysis::signatures::FullSpectrum::from_spectra(&r.spectrum_y, &r.spectrum_z)?;
    let orders = r.spectrum_y.orders();
    let amp: Vec<f64> = r.spectrum_y.amplitude.iter().map(|a| a * 1e6).collect();
    let shown = max_order.unwrap_or_else(|| crate::figures::content_max_order(&orders, &amp));
    let (fo, fa) = full.two_sided();
    let mut f = crate::plot::FullSpectrumPlot::new(
        format!("Full spectrum of y + iz, node {}, {title}", r.spec_node),
        fo,
        fa.iter().map(|a| a * 1e6).collect(),
    );
    f.max_order = Some(shown);
    crate::plot::full_spectrum(&dir.join("full_spectrum"), &f)?;
    Ok(())
}
