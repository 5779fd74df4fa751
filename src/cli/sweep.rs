//! `sweep`: a case parameter (or two) over a range, every point a nonlinear run, in parallel,
//! resumable, deterministic.

use super::args::SweepArgs;
use super::output::OutDir;
use super::simulate::run_spec;
use super::{CliError, CliResult};
use crate::io::{self, FigureRef, FileLink, IndexPage, Section};
use crate::model::{CaseSource, Model};
use crate::plot::{
    self, BifurcationColumn, BifurcationPlot, VerdictMap, WaterfallLine, WaterfallPlot,
};
use crate::run::{run_point, LyapunovReport, RunResult};
use crate::sweep::report::{results_table, write_points_json, Col};
use crate::sweep::{self, Manifest, OpenMode, Point, Shard, Store, SweepOptions, SweepSpec};
use serde::{Deserialize, Serialize};
use serde_json::json;

/// Highest order kept of each point's spectrum (for the cascade).
const CASCADE_MAX_ORDER: f64 = 4.0;

/// What a sweep keeps of one run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepPoint {
    pub verdict: String,
    pub period: Option<usize>,
    pub reason: String,
    pub lyapunov: Option<LyapunovReport>,
    pub zero_one_k: Option<f64>,
    pub distinct_poincare_points: usize,
    pub peak_to_peak_y: f64,
    pub peak_to_peak_z: f64,
    pub switches: usize,
    /// Time spent sliding on a switching surface (s).
    #[serde(default)]
    pub sliding_s: f64,
    /// Why the Lyapunov exponent is undefined, when it is.
    #[serde(default)]
    pub lyapunov_undefined: Option<String>,
    /// Once-per-revolution y and z of the node (m).
    pub poincare_y: Vec<f64>,
    pub poincare_z: Vec<f64>,
    /// Amplitude spectrum of y (m) at orders `k / revs`, up to order 4.
    pub spectrum_y: Vec<f64>,
    /// The run's warnings ([`crate::run::RunResult::warnings`]).
    #[serde(default)]
    pub warnings: Vec<String>,
    /// The model that ran (full or reduced, with its certificate).
    #[serde(default)]
    pub model: Option<crate::solve::reduce::ModelInfo>,
    /// The run's signatures (`simulate --json`'s `"signatures"`).
    #[serde(default)]
    pub signatures: Option<serde_json::Value>,
    /// The contact elements (rub, clearance bearings; `simulate --json`'s `"contacts"`):
    /// name, fraction of the recorded samples in contact, largest contact force.
    #[serde(default)]
    pub contacts: Vec<ContactSummary>,
    /// Share of the full spectrum's power (Σ over the bins above 0X of the squared circle
    /// radii) in backward whirl, `Σ R₋² / Σ (R₊² + R₋²)`: 0 for a forward orbit, 1 for pure
    /// backward whirl (dry-friction whip), `None` for a motionless node.
    #[serde(default)]
    pub backward_fraction: Option<f64>,
}

/// One contact element of a sweep point.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ContactSummary {
    pub name: String,
    pub contact_fraction: f64,
    pub max_contact_force_n: f64,
}

/// `Σ R₋² / Σ (R₊² + R₋²)` over the full spectrum's bins above 0X ([`SweepPoint`]).
fn backward_fraction(r: &RunResult) -> Option<f64> {
    let fs = crate::analysis::signatures::FullSpectrum::from_spectra(&r.spectrum_y, &r.spectrum_z)
        .ok()?;
    let back: f64 = fs.backward.iter().skip(1).map(|b| b * b).sum();
    let all: f64 = back + fs.forward.iter().skip(1).map(|f| f * f).sum::<f64>();
    (all > 0.0).then(|| back / all)
}

/// What a sweep keeps of the run `r` of `revs` recorded revolutions (a point of `sweep --json`).
/// Every number is checked first, as `simulate` checks its own (a NaN would be stored as
/// `null`, i.e. "missing"): a non-finite one is a numerical failure, which the sweep records as
/// a failed point with that reason.
pub fn sweep_point(r: &RunResult, revs: usize) -> crate::Result<SweepPoint> {
    super::simulate::check_finite_result(r).map_err(|e| crate::Error::numerical(e.message))?;
    let n_keep = (CASCADE_MAX_ORDER * revs as f64) as usize + 1;
    Ok(SweepPoint {
        verdict: r.classification.verdict.to_string(),
        period: r.classification.verdict.period(),
        reason: r.classification.reason.clone(),
        lyapunov: r.lyapunov,
        zero_one_k: r.evidence.zero_one.as_ref().map(|z| z.k),
        distinct_poincare_points: r.evidence.poincare.distinct,
        peak_to_peak_y: r.peak_to_peak[0],
        peak_to_peak_z: r.peak_to_peak[1],
        switches: r.switches,
        sliding_s: r.sliding_s,
        lyapunov_undefined: r.lyapunov_undefined.clone(),
        poincare_y: r.poincare.iter().map(|p| p[0]).collect(),
        poincare_z: r.poincare.iter().map(|p| p[1]).collect(),
        spectrum_y: r
            .spectrum_y
            .amplitude
            .iter()
            .take(n_keep)
            .cloned()
            .collect(),
        warnings: r.warnings.clone(),
        model: Some(r.model.clone()),
        signatures: Some(super::simulate::signatures_json(r)),
        contacts: r
            .contacts
            .iter()
            .map(|c| ContactSummary {
                name: c.name.clone(),
                contact_fraction: c.fraction,
                max_contact_force_n: c.max_force_n,
            })
            .collect(),
        backward_fraction: backward_fraction(r),
    })
}

/// The point's signatures, or why they are missing.
fn signatures_of(r: &SweepPoint) -> Result<&serde_json::Value, String> {
    match &r.signatures {
        None => Err("no signatures (a point stored before they were kept)".into()),
        Some(s) => match s["error"].as_str() {
            Some(e) => Err(format!("no signatures: {e}")),
            None => Ok(s),
        },
    }
}

/// The semi-major axis (m) of the orbit ellipse of order `order` in a point's signatures, or
/// why there is none.
fn harmonic_semi_major(r: &SweepPoint, order: f64) -> Result<f64, String> {
    signatures_of(r)?["harmonics"]
        .as_array()
        .and_then(|h| {
            h.iter().find(|x| {
                x["order"]
                    .as_f64()
                    .is_some_and(|o| (o - order).abs() < 1e-9)
            })
        })
        .and_then(|x| x["ellipse"]["semi_major"].as_f64())
        .ok_or_else(|| format!("no order {order} in the signatures' harmonics"))
}

/// A mean of the point's signatures (`"dc_y"`, `"dc_z"`), m, or why there is none.
fn signature_number(r: &SweepPoint, key: &str) -> Result<f64, String> {
    signatures_of(r)?[key]
        .as_f64()
        .ok_or_else(|| format!("no `{key}` in the signatures"))
}

/// Why a point has no Lyapunov exponent: its stated reason, else the run's warning about it.
fn lyapunov_missing(r: &SweepPoint) -> String {
    if let Some(why) = &r.lyapunov_undefined {
        return format!("undefined: {why}");
    }
    r.warnings
        .iter()
        .find(|w| w.contains("Lyapunov"))
        .cloned()
        .unwrap_or_else(|| "not computed (--no-lyapunov)".into())
}

/// Why a point has no 0–1 test result: the run's warning about it.
fn zero_one_missing(r: &SweepPoint) -> String {
    r.warnings
        .iter()
        .find(|w| w.contains("0–1"))
        .cloned()
        .unwrap_or_else(|| "0–1 test not run".into())
}

pub fn sweep(a: SweepArgs) -> CliResult<()> {
    let start = std::time::Instant::now();
    let spec = SweepSpec::parse(&a.param)?;
    if a.run.speed.is_some() && spec.paths().iter().any(|p| p == "speed_rpm") {
        return Err(CliError::usage(
            "--speed and --param speed_rpm=..: give the speed one way",
        ));
    }
    let Some(dir) = a.common.out.clone() else {
        return Err(CliError::usage(
            "sweep needs --out DIR (it stores every finished point there)",
        ));
    };
    let mut source = CaseSource::from_file(&a.common.case)?;
    for s in &a.common.set {
        source.set(s)?;
    }
    // Check the first point fully before starting (bad paths or values fail fast, exit 2).
    let points = spec.points();
    let prepare = |p: &Point| -> crate::Result<(Model, crate::run::RunSpec)> {
        let mut src = source.clone();
        for o in p.overrides() {
            src.set_from("--param", &o)?;
        }
        let case = src.case()?;
        let model = Model::from_case(&case)?;
        let rs = run_spec(&case, &model, &a.run).map_err(|e| crate::Error::input(e.message))?;
        Ok((model, rs))
    };
    // The method that runs (`auto` resolved; the same for every point of a model).
    let (mut method_ran, mut node_ran) = ("exact", 0);
    if let Some(p) = points.first() {
        let (model, rs) = prepare(p)?;
        method_ran = rs.method.resolve(!model.has_faults()).name();
        node_ran = rs.node;
        for w in crate::run::foreseen_warnings(&rs) {
            eprintln!("warning: {w}, at every point (raise --revs)");
        }
    }
    super::linear_cmds::warn_implausible(&source.case()?);
    let text = std::fs::read_to_string(&a.common.case).map_err(|e| crate::Error::Io {
        path: a.common.case.clone(),
        source: e,
    })?;
    super::provenance::case(
        &a.common.case,
        &text,
        source.case()?.name.as_deref(),
        &a.common.set,
    );
    let options = json!({
        "set": a.common.set, "revs": a.run.revs, "transient": a.run.transient,
        "samples_per_rev": a.run.samples_per_rev, "node": a.run.node, "method": a.run.method,
        "rtol": a.run.rtol, "atol": a.run.atol, "newmark_steps": a.run.newmark_steps, "initial": a.run.initial,
        "no_lyapunov": a.run.no_lyapunov, "no_floquet": a.run.no_floquet, "speed": a.run.speed,
        "method_ran": method_ran, "node_ran": node_ran,
        "reduce": a.run.reduce.reduce.to_string(), "reduce_tol": a.run.reduce.reduce_tol,
    });
    // The file's name identifies it in messages; its text (hash) identifies it for resuming, so
    // a resume from another working directory is not refused.
    let case_file = a
        .common
        .case
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| a.common.case.display().to_string());
    let manifest = Manifest::new(&case_file, &text, &spec, options);
    let subject = format!("{case_file}, node {node_ran}");
    if let Some(n) = a.sbatch {
        return super::sweep_slurm::write_scripts(&a, &dir, &manifest, n);
    }
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let mode = match (a.resume, a.overwrite) {
        (true, true) => {
            return Err(CliError::usage(
                "--resume and --overwrite exclude each other",
            ))
        }
        (true, false) => OpenMode::Resume,
        (false, true) => OpenMode::Overwrite,
        (false, false) => OpenMode::New,
    };
    // A shard stores its points in DIR/shards/ and leaves the folder's result files alone.
    let out = match shard {
        Some(_) => None,
        None => Some(OutDir::open(Some(&dir))?.expect("folder given")),
    };
    let files = shard.map(|s| s.files()).unwrap_or_default();
    let mut store = Store::open_files(&dir, &files, &manifest, mode)?;
    let opts = SweepOptions {
        quiet: a.common.json,
        shard,
        ..Default::default()
    };
    let work = |p: &Point| -> crate::Result<SweepPoint> {
        let (model, rs) = prepare(p)?;
        let r = run_point(&model, &rs)?;
        sweep_point(&r, rs.revs)
    };
    super::provenance::threads(
        a.threads
            .map_or_else(rayon::current_num_threads, |n| n.max(1)),
    );
    let outcome = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| CliError::usage(format!("--threads {n}: {e}")))?
            .install(|| sweep::run_sweep(&points, &mut store, &opts, work))?,
        None => sweep::run_sweep(&points, &mut store, &opts, work)?,
    };
    match (out, shard) {
        (Some(out), _) => publish(
            out,
            &spec,
            &outcome,
            &SweepAbout {
                params: &a.param.join(" × "),
                revs: a.run.revs,
                method: method_ran,
                subject: &subject,
            },
            start,
            a.common.json,
        ),
        (None, Some(s)) => shard_summary(&dir, s, &outcome, start, a.common.json),
        (None, None) => unreachable!("an unsharded sweep has its output folder"),
    }
}

/// What a shard prints: its counts, and how to merge.
fn shard_summary(
    dir: &std::path::Path,
    s: Shard,
    outcome: &sweep::SweepOutcome<SweepPoint>,
    start: std::time::Instant,
    json_out: bool,
) -> CliResult<()> {
    let wall = start.elapsed().as_secs_f64();
    let n = outcome.points.len() + outcome.failed.len();
    if json_out {
        let summary = json!({
            "shard": s.to_string(), "points": n, "failed": outcome.failed.len(),
            "resumed": outcome.resumed, "wall_s": wall,
        });
        println!("{summary}");
    } else {
        println!(
            "sweep {}: {n} points ({} failed, {} resumed) in {wall:.1} s; when every shard is \
             done: rotorfault sweep-merge {}",
            s.name(),
            outcome.failed.len(),
            outcome.resumed,
            dir.display()
        );
        for f in &outcome.failed {
            eprintln!("  failed {:?}: {}", f.point.params, f.error);
        }
    }
    Ok(())
}

/// The CSV columns of a sweep's table: the verdict's, then the signatures' (semi-major axes
/// of the 1X, 2X and 1/2X orbit ellipses, backward fraction, means), then per contact element
/// `contact_fraction`, `max_contact_force_n` (suffixed `_2`, `_3`, … for the second, third
/// element, as `simulate`'s `contact_force_n` columns). A value a point does not have is an
/// empty cell, with its reason in the `missing` column ([`crate::sweep::report`]).
fn csv_columns(n_contacts: usize) -> Vec<Col<'static, SweepPoint>> {
    let mut cols = base_columns();
    cols.extend([
        Col::opt("amp_1x_m", |r: &SweepPoint| harmonic_semi_major(r, 1.0)),
        Col::opt("amp_2x_m", |r: &SweepPoint| harmonic_semi_major(r, 2.0)),
        Col::opt("amp_half_x_m", |r: &SweepPoint| harmonic_semi_major(r, 0.5)),
        Col::opt("backward_fraction", |r: &SweepPoint| {
            r.backward_fraction
                .ok_or_else(|| "motionless node (no spectral power above 0X)".into())
        }),
        Col::opt("dc_y_m", |r: &SweepPoint| signature_number(r, "dc_y")),
        Col::opt("dc_z_m", |r: &SweepPoint| signature_number(r, "dc_z")),
    ]);
    for i in 0..n_contacts {
        let suffix = if i == 0 {
            String::new()
        } else {
            format!("_{}", i + 1)
        };
        let fields: [(&str, ContactField); 2] = [
            ("contact_fraction", |c| c.contact_fraction),
            ("max_contact_force_n", |c| c.max_contact_force_n),
        ];
        for (name, get) in fields {
            cols.push(Col::opt(
                format!("{name}{suffix}"),
                move |r: &SweepPoint| {
                    r.contacts
                        .get(i)
                        .map(get)
                        .ok_or_else(|| format!("the point has no contact element {}", i + 1))
                },
            ));
        }
    }
    cols
}

/// One number of a contact element's summary.
type ContactField = fn(&ContactSummary) -> f64;

/// The columns every sweep table had first (other tools read them by name).
fn base_columns() -> Vec<Col<'static, SweepPoint>> {
    vec![
        Col::str("verdict", |r: &SweepPoint| r.verdict.clone()),
        Col::opt("period", |r: &SweepPoint| {
            r.period
                .map(|p| p as f64)
                .ok_or_else(|| format!("no period ({})", r.verdict))
        }),
        Col::opt("lyapunov_per_rev", |r: &SweepPoint| {
            r.lyapunov
                .map(|l| l.per_rev)
                .ok_or_else(|| lyapunov_missing(r))
        }),
        Col::opt("zero_one_k", |r: &SweepPoint| {
            r.zero_one_k.ok_or_else(|| zero_one_missing(r))
        }),
        Col::f64("distinct_poincare_points", |r: &SweepPoint| {
            r.distinct_poincare_points as f64
        }),
        Col::f64("peak_to_peak_y_m", |r: &SweepPoint| r.peak_to_peak_y),
        Col::f64("peak_to_peak_z_m", |r: &SweepPoint| r.peak_to_peak_z),
        Col::f64("switches", |r: &SweepPoint| r.switches as f64),
        Col::f64("sliding_s", |r: &SweepPoint| r.sliding_s),
    ]
}

/// What a sweep's outputs say about how it ran.
#[derive(Clone, Copy)]
pub(super) struct SweepAbout<'a> {
    /// The parameter specs, joined: titles the page.
    pub params: &'a str,
    /// Recorded revolutions per point (the cascade's resolution).
    pub revs: usize,
    /// The engine that ran (`exact`, `implicit`, `newmark`).
    pub method: &'a str,
    /// What was recorded, for figure titles: `"ma2013.toml, node 26"`.
    pub subject: &'a str,
}

/// Writes the results of a whole sweep (run here or merged from shards) into `out`:
/// `points.json`, `points.csv`, the figures, `index.html`, then `summary.json`; and prints the
/// summary line (or, with `json_out`, the points as JSON).
pub(super) fn publish(
    out: OutDir,
    spec: &SweepSpec,
    outcome: &sweep::SweepOutcome<SweepPoint>,
    about: &SweepAbout,
    start: std::time::Instant,
    json_out: bool,
) -> CliResult<()> {
    let SweepAbout {
        params,
        revs,
        method,
        subject,
    } = *about;
    let n_contacts = outcome
        .points
        .iter()
        .map(|p| p.value.contacts.len())
        .max()
        .unwrap_or(0);
    // Checked before anything else is written: a NaN left in a number is a numerical failure.
    let table = results_table(outcome, &csv_columns(n_contacts));
    super::output::check_table("points.csv", &table)?;
    write_points_json(&out.path("points.json"), outcome)?;
    out.table_checked("points.csv", &table)?;
    let figures = sweep_figures(&out, spec, outcome, revs, subject)?;
    let wall = start.elapsed().as_secs_f64();
    let page = IndexPage {
        title: format!("rotorfault sweep — {params}"),
        intro: Some(format!(
            "{} points, {} failed, {} resumed; {wall:.1} s.",
            outcome.points.len() + outcome.failed.len(),
            outcome.failed.len(),
            outcome.resumed
        )),
        sections: vec![Section {
            heading: "Results".into(),
            text: None,
            figures,
            tables: vec![],
            files: vec![
                FileLink::new("points.json", "every point with its verdict and evidence"),
                FileLink::new("points.csv", "verdict table"),
            ],
        }],
    };
    io::write_index(out.dir(), &page)?;
    let summary = json!({
        "params": spec.paths(),
        "points": outcome.points.len(),
        "failed": outcome.failed.len(),
        "resumed": outcome.resumed,
        "method": method,
        "wall_s": wall,
    });
    if json_out {
        let text = sweep::report::points_json(
            outcome,
            &[("method", json!(method)), ("wall_s", json!(wall))],
        )?;
        println!("{text}");
    } else {
        println!(
            "sweep: {} points ({} failed, {} resumed) in {wall:.1} s; {}",
            outcome.points.len() + outcome.failed.len(),
            outcome.failed.len(),
            outcome.resumed,
            out.dir().join("index.html").display()
        );
        for f in &outcome.failed {
            eprintln!("  failed at {}: {}", f.point.label(), f.error);
        }
    }
    out.finish(&summary)?;
    Ok(())
}

/// A `:log` range axis.
fn is_log(axis: &sweep::spec::Axis) -> bool {
    matches!(
        axis.params[0].given,
        sweep::spec::Values::Range { log: true, .. }
    )
}

fn scaled(v: f64, log: bool) -> f64 {
    if log {
        v.log10()
    } else {
        v
    }
}

/// The axis label: quantity and unit of the first parameter (a log axis is labelled in the
/// values, so the label stays the quantity's).
fn axis_label(axis: &sweep::spec::Axis) -> String {
    crate::model::case::quantity_label(&axis.params[0].path)
}

fn sweep_figures(
    out: &OutDir,
    spec: &SweepSpec,
    o: &sweep::SweepOutcome<SweepPoint>,
    revs: usize,
    subject: &str,
) -> CliResult<Vec<FigureRef>> {
    let paths = spec.paths();
    let mut figs = Vec::new();
    if o.points.is_empty() {
        return Ok(figs);
    }
    // A `:log` axis is drawn in log₁₀ of the value (equal cells, labelled so).
    let log0 = is_log(&spec.axes[0]);
    let x_of = |p: &Point| scaled(p.params[0].1, log0);
    if spec.axes.len() == 1 {
        let columns = o
            .points
            .iter()
            .map(|r| BifurcationColumn {
                param: x_of(&r.point),
                values: r.value.poincare_y.iter().map(|v| v * 1e6).collect(),
                verdict: Some(r.value.verdict.clone()),
            })
            .collect();
        let mut b = BifurcationPlot::new(
            format!("Bifurcation diagram ({subject})"),
            axis_label(&spec.axes[0]),
            "y once per revolution (µm)",
            columns,
        );
        b.color_by_verdict = true;
        b.x_log = log0;
        plot::bifurcation(&out.path("bifurcation"), &b)?;
        figs.push(FigureRef::new(
            "bifurcation",
            "Poincaré values of y against the parameter, coloured by verdict",
        ));
        // Cascade: at most 40 evenly chosen lines stay legible.
        let step = o.points.len().div_ceil(40);
        let values: Vec<f64> = o
            .points
            .iter()
            .step_by(step)
            .map(|r| r.point.params[0].1)
            .collect();
        let labels = row_labels(&values);
        let lines = o
            .points
            .iter()
            .step_by(step)
            .zip(labels)
            .map(|(r, label)| WaterfallLine {
                label,
                order: (0..r.value.spectrum_y.len())
                    .map(|k| k as f64 / revs as f64)
                    .collect(),
                amplitude: r.value.spectrum_y.iter().map(|a| a * 1e6).collect(),
            })
            .collect();
        let w = WaterfallPlot::new(
            format!("Spectrum cascade of y ({subject})"),
            crate::model::case::quantity_label(&paths[0]),
            lines,
        );
        plot::waterfall(&out.path("cascade"), &w)?;
        figs.push(FigureRef::new(
            "cascade",
            "Spectrum cascade (amplitude of y against orders of running speed)",
        ));
    } else if spec.axes.len() == 2 {
        let shape = spec.shape();
        let log1 = is_log(&spec.axes[1]);
        let xs: Vec<f64> = spec.axes[0].params[0]
            .values
            .iter()
            .map(|&v| scaled(v, log0))
            .collect();
        let ys: Vec<f64> = spec.axes[1].params[0]
            .values
            .iter()
            .map(|&v| scaled(v, log1))
            .collect();
        let mut grid = vec![vec!["undetermined".to_string(); shape[0]]; shape[1]];
        for r in &o.points {
            grid[r.point.grid[1]][r.point.grid[0]] = r.value.verdict.clone();
        }
        let mut axes_ok = true;
        for v in [&xs, &ys] {
            axes_ok &= v.windows(2).all(|w| w[1] > w[0]) || v.windows(2).all(|w| w[1] < w[0]);
        }
        if axes_ok {
            let m = VerdictMap {
                title: format!("Verdict map ({subject})"),
                x_label: axis_label(&spec.axes[0]),
                y_label: axis_label(&spec.axes[1]),
                x: xs,
                y: ys,
                verdicts: grid,
                annotate: true,
                x_log: log0,
                y_log: log1,
                size: (1200, 900),
            };
            plot::verdict_map(&out.path("verdict_map"), &m)?;
            figs.push(FigureRef::new(
                "verdict_map",
                "Motion type over the two parameters",
            ));
        }
    }
    Ok(figs)
}

/// The cascade's row labels in one style: over more than three decades (a `:log` sweep of a
/// stiffness) three significant digits with powers of ten (`5.02`, `1.26·10⁵`, `2·10⁸`),
/// else [`row_label`] (`1680`, `10.67`).
fn row_labels(values: &[f64]) -> Vec<String> {
    let (lo, hi) = values.iter().fold((f64::INFINITY, 0.0f64), |(a, b), v| {
        (a.min(v.abs()), b.max(v.abs()))
    });
    if lo > 0.0 && hi / lo > 1e3 {
        values
            .iter()
            .map(|v| crate::plot::style::fmt_sig3_pow10(*v))
            .collect()
    } else {
        values.iter().map(|v| row_label(*v)).collect()
    }
}

/// A cascade row's parameter value to 4 significant digits, trailing zeros dropped
/// (`10.67`, `46203`, `2e8`), instead of four decimals on every value.
fn row_label(v: f64) -> String {
    fn trim(s: &str) -> &str {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            s
        }
    }
    let a = v.abs();
    if a == 0.0 || !a.is_finite() {
        format!("{v}")
    } else if (1e-3..1e6).contains(&a) {
        let dec = (3 - a.log10().floor() as i32).max(0) as usize;
        trim(&format!("{v:.dec$}")).to_string()
    } else {
        let s = format!("{v:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", trim(m))
    }
}

#[cfg(test)]
mod tests {
    use super::row_label;

    #[test]
    fn row_labels_have_four_significant_digits() {
        assert_eq!(row_label(10.673_41), "10.67");
        assert_eq!(row_label(46_202.594), "46203");
        assert_eq!(row_label(2e8), "2e8");
        assert_eq!(row_label(37_476_348.457), "3.748e7");
        assert_eq!(row_label(2.0), "2");
        assert_eq!(row_label(0.000_123_4), "1.234e-4");
        assert_eq!(row_label(1680.0), "1680");
        assert_eq!(row_label(0.0), "0");
    }
}
