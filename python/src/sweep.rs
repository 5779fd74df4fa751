//! `rf.sweep`: the CLI's sweep (same points, same per-point work, same JSON fields), run with
//! the GIL released.

use crate::{cli_to_py, overrides, run_flags, to_py, Case, CaseError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotorfault::cli::simulate::run_spec;
use rotorfault::cli::sweep::{sweep_point, SweepPoint};
use rotorfault::model::Model;
use rotorfault::run::run_point;
use rotorfault::sweep::report::OrderedParams;
use rotorfault::sweep::{
    self as rsweep, Manifest, OpenMode, Point, Store, SweepOptions, SweepSpec,
};
use serde_json::{json, Value};
use std::path::PathBuf;

/// A scratch store folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> PyResult<Scratch> {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "rotorfault-sweep-{}-{nanos}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Sweep case parameters: every point a nonlinear run, in parallel over `threads` workers
/// (default: all cores), identical for any thread count. `params` are the CLI's `--param`
/// specs (`"PATH=START:STOP:COUNT[:log]"`, `"PATH=[v1,v2]"`, comma-joined specs in lockstep; a
/// second spec makes a 2-D map). Run keywords as `Case.simulate`. With `out`, the points are
/// stored there as the CLI does (`resume=True` continues a killed sweep); else in a scratch
/// folder that is removed. Returns one dict per point in point order: `params` and the fields
/// of a point of `sweep --json`, or `params` and `error` for a failed point.
#[pyfunction]
#[pyo3(signature = (case, params, *, set = None, threads = None, out = None, resume = false, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    case: &Case,
    params: Bound<'py, PyAny>,
    set: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    out: Option<PathBuf>,
    resume: bool,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let params: Vec<String> = match params.extract::<String>() {
        Ok(s) => vec![s],
        Err(_) => params.extract()?,
    };
    let spec = SweepSpec::parse(&params).map_err(to_py)?;
    let mut kw: Vec<(String, Bound<'py, PyAny>)> = Vec::new();
    if let Some(d) = kwargs {
        for (k, v) in d.iter() {
            kw.push((k.extract()?, v));
        }
    }
    let args = run_flags(&kw)?;
    if args.speed.is_some() && spec.paths().iter().any(|p| p == "speed_rpm") {
        return Err(CaseError::new_err(
            "speed_rpm and a speed_rpm parameter: give the speed one way",
        ));
    }
    let mut source = case.source.clone();
    for s in overrides(set)? {
        source.set(&s).map_err(to_py)?;
    }
    let points = spec.points();
    let prepare = |p: &Point| -> rotorfault::Result<(Model, rotorfault::run::RunSpec)> {
        let mut src = source.clone();
        for o in p.overrides() {
            src.set(&o)?;
        }
        let case = src.case()?;
        let model = Model::from_case(&case)?;
        let rs = run_spec(&case, &model, &args).map_err(|e| rotorfault::Error::input(e.message))?;
        Ok((model, rs))
    };
    if let Some(p) = points.first() {
        prepare(p).map_err(to_py)?;
    }
    let options = json!({"set": source.document().to_string(), "python": true});
    let text = source.document().to_string();
    let manifest = Manifest::new(source.name(), &text, &spec, options);
    let scratch;
    let (dir, mode) = match out {
        Some(d) => (
            d,
            if resume {
                OpenMode::Resume
            } else {
                OpenMode::New
            },
        ),
        None => {
            scratch = Scratch::new()?;
            (scratch.0.clone(), OpenMode::New)
        }
    };
    let pool = threads
        .map(|n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .map_err(|e| CaseError::new_err(format!("threads={n}: {e}")))
        })
        .transpose()?;
    let outcome = py
        .detach(|| {
            let mut store = Store::open(&dir, &manifest, mode)?;
            let opts = SweepOptions {
                quiet: true,
                ..Default::default()
            };
            let work = |p: &Point| -> rotorfault::Result<SweepPoint> {
                let (model, rs) = prepare(p)?;
                let r = run_point(&model, &rs)?;
                sweep_point(&r, rs.revs)
            };
            match &pool {
                Some(pool) => pool.install(|| rsweep::run_sweep(&points, &mut store, &opts, work)),
                None => rsweep::run_sweep(&points, &mut store, &opts, work),
            }
        })
        .map_err(to_py)?;
    let mut rows: Vec<(usize, Value)> = Vec::new();
    for p in &outcome.points {
        let mut v = serde_json::to_value(&p.value).map_err(|e| cli_err(e.to_string()))?;
        let params = serde_json::to_value(OrderedParams(&p.point.params))
            .map_err(|e| cli_err(e.to_string()))?;
        if let Value::Object(m) = &mut v {
            m.insert("params".into(), params);
        }
        rows.push((p.point.index, v));
    }
    for f in &outcome.failed {
        let params = serde_json::to_value(OrderedParams(&f.point.params))
            .map_err(|e| cli_err(e.to_string()))?;
        rows.push((f.point.index, json!({"params": params, "error": f.error})));
    }
    rows.sort_by_key(|r| r.0);
    rows.iter()
        .map(|(_, v)| crate::convert::to_py_plain(py, v))
        .collect()
}

fn cli_err(m: String) -> PyErr {
    cli_to_py(rotorfault::cli::CliError {
        code: 1,
        message: m,
    })
}
