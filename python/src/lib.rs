//! Python bindings of rotorfault: a thin layer over the library, like the CLI.
//!
//! Every analysis returns the object the CLI prints with `--json` (built by the same library
//! functions, so the fields cannot drift), with lists of numbers as numpy `float64` arrays;
//! `simulate` adds the recorded time series. Long computations release the GIL. Library errors
//! become `CaseError` (bad input: the located `FILE:LINE:COL: key …` message) or
//! `NumericalError` (singular matrix, NaN, divergence).

mod convert;
mod sweep;

use clap::Parser;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotorfault::cli::args::RunArgs;
use rotorfault::cli::{linear_cmds, simulate as sim, CliError};
use rotorfault::linear;
use rotorfault::model::{Case as CaseSpec, CaseSource, LinearSupport, Model, NodeDof};
use rotorfault::run::{run_point, RunSpec};
use std::path::Path;

pyo3::create_exception!(
    _rotorfault,
    CaseError,
    PyValueError,
    "Bad input: a malformed or non-physical case, override or argument. The message names the \
     file, line, column and key, as the CLI's."
);
pyo3::create_exception!(
    _rotorfault,
    NumericalError,
    PyRuntimeError,
    "A numerical failure: singular matrix, NaN, divergence, unlocatable event."
);

const RPM: f64 = std::f64::consts::PI / 30.0;

/// A library error as a Python exception.
pub(crate) fn to_py(e: rotorfault::Error) -> PyErr {
    match e {
        rotorfault::Error::Input(m) => CaseError::new_err(m),
        rotorfault::Error::Numerical(_) => NumericalError::new_err(e.to_string()),
        rotorfault::Error::Io { ref source, .. } => {
            if source.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(e.to_string())
            } else {
                PyOSError::new_err(e.to_string())
            }
        }
    }
}

/// A CLI-layer error (argument checks shared with the CLI): exit code 2 is bad input.
pub(crate) fn cli_to_py(e: CliError) -> PyErr {
    if e.code == 2 {
        CaseError::new_err(e.message)
    } else {
        NumericalError::new_err(e.message)
    }
}

/// `set=` as override strings: a dict `{path: value}` or a list of `"PATH=VALUE"`.
pub(crate) fn overrides(set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(set) = set else { return Ok(vec![]) };
    if set.is_none() {
        return Ok(vec![]);
    }
    if let Ok(d) = set.cast::<PyDict>() {
        return d
            .iter()
            .map(|(k, v)| {
                Ok(format!(
                    "{}={}",
                    k.extract::<String>()?,
                    convert::toml_value(&v)?
                ))
            })
            .collect();
    }
    if let Ok(s) = set.extract::<String>() {
        return Ok(vec![s]);
    }
    set.extract::<Vec<String>>().map_err(|_| {
        CaseError::new_err("set: expected a dict {path: value} or a list of \"PATH=VALUE\"")
    })
}

fn regime(name: &str) -> PyResult<LinearSupport> {
    match name {
        "contact" => Ok(LinearSupport::Contact),
        "bolts" => Ok(LinearSupport::Bolts),
        other => Err(CaseError::new_err(format!(
            "regime {other:?}: expected \"contact\" or \"bolts\""
        ))),
    }
}

/// Parse run flags exactly as `simulate` does (same defaults, same checks).
#[derive(Parser, Debug)]
#[command(name = "rotorfault.simulate", no_binary_name = true)]
struct RunFlags {
    #[command(flatten)]
    run: RunArgs,
}

/// Python keyword arguments of a run as `simulate` flags: `samples_per_rev=128` →
/// `--samples-per-rev 128`, `lyapunov=False` → `--no-lyapunov`, `x=True` → `--x`.
pub(crate) fn run_flags(kw: &[(String, Bound<'_, PyAny>)]) -> PyResult<RunArgs> {
    let mut argv: Vec<String> = Vec::new();
    for (k, v) in kw {
        if v.is_none() {
            continue;
        }
        let flag = match k.as_str() {
            "speed_rpm" => "speed".to_string(),
            other => other.replace('_', "-"),
        };
        if let Ok(b) = v.cast::<pyo3::types::PyBool>() {
            let b = b.is_true();
            match (flag.as_str(), b) {
                ("lyapunov" | "floquet", true) => {}
                ("lyapunov" | "floquet", false) => argv.push(format!("--no-{flag}")),
                (_, true) => argv.push(format!("--{flag}")),
                (_, false) => {}
            }
            continue;
        }
        argv.push(format!("--{flag}"));
        argv.push(v.str()?.to_string());
    }
    RunFlags::try_parse_from(&argv)
        .map(|f| f.run)
        .map_err(|e| CaseError::new_err(e.to_string().trim().to_string()))
}

/// A checked case and its finite-element model.
#[pyclass(module = "rotorfault", frozen)]
pub struct Case {
    pub(crate) source: CaseSource,
    pub(crate) case: CaseSpec,
    pub(crate) model: Model,
}

impl Case {
    pub(crate) fn build(source: CaseSource) -> PyResult<Case> {
        let case = source.case().map_err(to_py)?;
        let model = Model::from_case(&case).map_err(|e| match e {
            rotorfault::Error::Input(m) => CaseError::new_err(format!("{}: {m}", source.name())),
            other => to_py(other),
        })?;
        Ok(Case {
            source,
            case,
            model,
        })
    }

    fn with(source: &CaseSource, set: &[String]) -> PyResult<Case> {
        let mut s = source.clone();
        for o in set {
            s.set(o).map_err(to_py)?;
        }
        Case::build(s)
    }

    pub(crate) fn run_spec(&self, kw: &[(String, Bound<'_, PyAny>)]) -> PyResult<RunSpec> {
        let args = run_flags(kw)?;
        sim::run_spec(&self.case, &self.model, &args).map_err(cli_to_py)
    }
}

#[pymethods]
impl Case {
    /// Parse a case from TOML text; `name` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", set = None))]
    fn from_toml(text: &str, name: &str, set: Option<&Bound<'_, PyAny>>) -> PyResult<Case> {
        let source = CaseSource::from_str(text, name).map_err(to_py)?;
        Case::with(&source, &overrides(set)?)
    }

    /// A copy of this case with more overrides (`{path: value}` or `["PATH=VALUE", ..]`).
    fn with_overrides(&self, set: &Bound<'_, PyAny>) -> PyResult<Case> {
        Case::with(&self.source, &overrides(Some(set))?)
    }

    /// The case's name.
    #[getter]
    fn name(&self) -> String {
        self.model.name.clone()
    }

    /// Number of shaft nodes.
    #[getter]
    fn n_nodes(&self) -> usize {
        self.model.n_nodes()
    }

    /// Axial node positions (m), numpy array of length `n_nodes`.
    #[getter]
    fn node_x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.model.node_x.clone())
    }

    /// The case's running speed `speed_rpm` (r/min), if it has one.
    #[getter]
    fn speed_rpm(&self) -> Option<f64> {
        self.case.speed_rpm
    }

    /// The case document as TOML text, overrides applied.
    fn to_toml(&self) -> String {
        self.source.document().to_string()
    }

    /// Critical speeds (r/min): the CLI's `critical --json`, `{"critical_speeds_rpm": array}`.
    #[pyo3(signature = (range = (100.0, 30000.0), regime = "contact"))]
    fn critical_speeds<'py>(
        &self,
        py: Python<'py>,
        range: (f64, f64),
        regime: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sup = self::regime(regime)?;
        let (lo, hi) = range;
        if !(lo.is_finite() && hi.is_finite()) || lo < 0.0 || hi <= lo {
            return Err(CaseError::new_err(format!(
                "range ({lo}, {hi}): need 0 <= MIN < MAX"
            )));
        }
        let c = py
            .detach(|| linear::critical_speeds_detailed(&self.model, lo, hi, sup))
            .map_err(to_py)?;
        convert::to_py_arrays(
            py,
            &linear_cmds::critical_report(&c, "Rayleigh and bearings"),
        )
    }

    /// Damped modes at `speed_rpm`: the CLI's `modal --json` (`speed_rpm`, `modes` with
    /// `frequency_hz`, `natural_frequency_hz`, `damping_ratio`, `log_decrement`, `whirl`;
    /// `overdamped`, `heavily_damped`).
    #[pyo3(signature = (speed_rpm, modes = 10, regime = "contact"))]
    fn modal<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: f64,
        modes: usize,
        regime: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sup = self::regime(regime)?;
        if !speed_rpm.is_finite() || speed_rpm < 0.0 {
            return Err(CaseError::new_err(format!(
                "speed_rpm {speed_rpm}: must be a finite, non-negative r/min"
            )));
        }
        let rep = py
            .detach(|| {
                let basis = linear::ModalBasis::truncated_for(
                    &self.model,
                    sup,
                    linear::Extent::Lowest(modes),
                )?;
                let m = basis.modal(speed_rpm * RPM, linear::Extent::Lowest(modes))?;
                let listed = &m.modes[..modes.min(m.modes.len())];
                Ok::<_, rotorfault::Error>(linear_cmds::modal_report(speed_rpm, &m, listed))
            })
            .map_err(to_py)?;
        convert::to_py_arrays(py, &rep)
    }

    /// Campbell diagram over `speeds_rpm` (ascending): the CLI's `campbell --json`
    /// (`frequencies_hz` an array of shape (speeds, modes)).
    #[pyo3(signature = (speeds_rpm, modes = 8, regime = "contact"))]
    fn campbell<'py>(
        &self,
        py: Python<'py>,
        speeds_rpm: Vec<f64>,
        modes: usize,
        regime: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sup = self::regime(regime)?;
        check_speeds(&speeds_rpm)?;
        let c = py
            .detach(|| linear::campbell(&self.model, &speeds_rpm, modes, sup))
            .map_err(to_py)?;
        convert::to_py_arrays(py, &linear_cmds::campbell_report(&c))
    }

    /// Unbalance response at `node` (1-based), `direction` "y" or "z": the CLI's
    /// `unbalance --json` (`amplitude_m` zero-to-peak, `phase_deg`, `peaks` with API 617
    /// figures against `operating=(min, max)` r/min).
    #[pyo3(signature = (speeds_rpm, node, direction = "y", operating = None, regime = "contact"))]
    fn unbalance<'py>(
        &self,
        py: Python<'py>,
        speeds_rpm: Vec<f64>,
        node: usize,
        direction: &str,
        operating: Option<(f64, f64)>,
        regime: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sup = self::regime(regime)?;
        check_speeds(&speeds_rpm)?;
        if node == 0 || node > self.model.n_nodes() {
            return Err(CaseError::new_err(format!(
                "node {node}: out of range 1..={}",
                self.model.n_nodes()
            )));
        }
        let d = match direction {
            "y" => NodeDof::Y,
            "z" => NodeDof::Z,
            other => {
                return Err(CaseError::new_err(format!(
                    "direction {other:?}: expected \"y\" or \"z\""
                )))
            }
        };
        let dof = self.model.dof(node, d);
        let r = py
            .detach(|| linear::unbalance_response(&self.model, &speeds_rpm, dof, sup, operating))
            .map_err(to_py)?;
        convert::to_py_arrays(py, &linear_cmds::unbalance_report(node, direction, &r))
    }

    /// One nonlinear run: the CLI's `simulate --json` fields, plus the record of the node:
    /// `time_s` (n,), `displacement_m` and `velocity_m_s` (n, 2) as columns (y, z),
    /// `pedestal_displacement_m` (n,) or None, `spectrum` (`order`, `amplitude_y_m`,
    /// `amplitude_z_m`, `phase_y_rad`, `phase_z_rad`) and `evidence`. Keywords are the
    /// flags of `simulate` (`samples_per_rev` for `--samples-per-rev`, `lyapunov=False` for
    /// `--no-lyapunov`); defaults are the CLI's.
    #[pyo3(signature = (speed_rpm = None, **kwargs))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: Option<f64>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut kw: Vec<(String, Bound<'py, PyAny>)> = Vec::new();
        if let Some(s) = speed_rpm {
            kw.push(("speed_rpm".into(), s.into_pyobject(py)?.into_any()));
        }
        if let Some(d) = kwargs {
            for (k, v) in d.iter() {
                kw.push((k.extract()?, v));
            }
        }
        let spec = self.run_spec(&kw)?;
        let r = py.detach(|| run_point(&self.model, &spec)).map_err(to_py)?;
        // As `simulate` does: a NaN or ±inf anywhere in the run is a numerical failure, never
        // an array handed back as a result (issue #18).
        sim::check_finite_result(&r).map_err(cli_to_py)?;
        let rep = sim::report(&r);
        let out = convert::to_py_arrays(py, &rep)?;
        let d = out.cast::<PyDict>()?;
        let n = r.t.len();
        let pairs = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).flat_map(|(x, y)| [*x, *y]).collect()
        };
        let disp = PyArray1::from_vec(py, pairs(&r.y, &r.z)).reshape([n, 2])?;
        let vel = PyArray1::from_vec(py, pairs(&r.vy, &r.vz)).reshape([n, 2])?;
        let spectrum = PyDict::new(py);
        spectrum.set_item("order", PyArray1::from_vec(py, r.spectrum_y.orders()))?;
        spectrum.set_item(
            "amplitude_y_m",
            PyArray1::from_slice(py, &r.spectrum_y.amplitude),
        )?;
        spectrum.set_item(
            "amplitude_z_m",
            PyArray1::from_slice(py, &r.spectrum_z.amplitude),
        )?;
        spectrum.set_item(
            "phase_y_rad",
            PyArray1::from_slice(py, &r.spectrum_y.phases()),
        )?;
        spectrum.set_item(
            "phase_z_rad",
            PyArray1::from_slice(py, &r.spectrum_z.phases()),
        )?;
        let evidence = serde_json::to_value(&r.evidence)
            .map_err(|e| NumericalError::new_err(format!("evidence: {e}")))?;
        d.set_item("evidence", convert::to_py_plain(py, &evidence)?)?;
        d.set_item("spectrum", spectrum)?;
        d.set_item("displacement_m", disp)?;
        d.set_item("velocity_m_s", vel)?;
        d.set_item(
            "pedestal_displacement_m",
            r.yp.map(|v| PyArray1::from_vec(py, v)),
        )?;
        d.set_item("time_s", PyArray1::from_vec(py, r.t))?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "<rotorfault.Case {:?}: {} nodes, {} DOF>",
            self.model.name,
            self.model.n_nodes(),
            self.model.ndof
        )
    }
}

fn check_speeds(speeds: &[f64]) -> PyResult<()> {
    if speeds.is_empty() {
        return Err(CaseError::new_err("speeds_rpm: empty"));
    }
    if speeds.iter().any(|s| !s.is_finite() || *s < 0.0) {
        return Err(CaseError::new_err(
            "speeds_rpm: speeds must be finite, non-negative r/min",
        ));
    }
    Ok(())
}

/// Read a case file, apply overrides (`{path: value}` or `["PATH=VALUE", ..]`), check it and
/// build its model.
#[pyfunction]
#[pyo3(signature = (path, set = None))]
fn load_case(path: std::path::PathBuf, set: Option<&Bound<'_, PyAny>>) -> PyResult<Case> {
    let source = CaseSource::from_file(Path::new(&path)).map_err(to_py)?;
    Case::with(&source, &overrides(set)?)
}

/// The rotorfault case text (TOML) equivalent to a ROSS `Rotor.save()` file's text.
#[pyfunction]
#[pyo3(signature = (text, name = "<ross>"))]
fn ross_to_case_toml(text: &str, name: &str) -> PyResult<String> {
    rotorfault::io::ross::import_str(text, name).map_err(to_py)
}

/// The ROSS `Rotor.save()` text of a case, and the warnings (what ROSS cannot hold).
#[pyfunction]
fn case_to_ross_toml(case: &Case) -> PyResult<(String, Vec<String>)> {
    let e = rotorfault::io::ross::export(&case.case, &case.model).map_err(to_py)?;
    Ok((e.text, e.warnings))
}

#[pymodule]
fn _rotorfault(m: &Bound<'_, PyModule>) -> PyResult<()> {
    rotorfault::deterministic();
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add("NumericalError", m.py().get_type::<NumericalError>())?;
    m.add_class::<Case>()?;
    m.add_function(wrap_pyfunction!(load_case, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(ross_to_case_toml, m)?)?;
    m.add_function(wrap_pyfunction!(case_to_ross_toml, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
