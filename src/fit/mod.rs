//! Model updating: bounded nonlinear least squares over case values to match measured linear
//! quantities (critical speeds, modal frequencies and damping, unbalance-response peaks).
//!
//! Sits above [`crate::model`] and [`crate::linear`]: a parameter is a case path (as `--set`
//! takes it), a target a named linear quantity ([`target`]). With parameters `p` and targets
//! `y_i ± σ_i` the fit minimises
//!
//! ```text
//! S(p) = ½ Σ_i ((f_i(p) − y_i) / σ_i)²,   lo ≤ p ≤ hi,
//! ```
//!
//! by Levenberg–Marquardt on the box ([`lm`]). A parameter whose bounds are both positive is
//! fitted in `x = ln p` (lengths, stiffnesses spanning decades), any other in
//! `x = p / (hi − lo)`; the Jacobian `J = ∂r/∂x` in these coordinates is the one reported: its
//! singular values are sensitivities of the weighted residuals to relative (or range-relative)
//! parameter changes. Right singular vectors whose singular value is below
//! [`UNDETERMINED_RATIO`] of the largest, and every direction beyond the number of targets, are
//! the combinations of parameters the targets cannot determine. Standard errors are the
//! linearised `√diag((JᵀJ)⁺)` mapped back to parameter units, with the sigmas taken as the
//! targets' standard deviations; a parameter with a component above [`UNDETERMINED_COMPONENT`]
//! along an undetermined direction has none (`None`).

pub mod lm;
pub mod target;

use crate::error::{Error, Result};
use crate::model::{CaseSource, Model};
use faer::Mat;
pub use target::{parse_target, Evaluation, Quantity, Target};

/// Singular values below this fraction of the largest mark undetermined directions.
pub const UNDETERMINED_RATIO: f64 = 1e-6;

/// A parameter with at least this component along an undetermined direction gets no standard
/// error.
pub const UNDETERMINED_COMPONENT: f64 = 1e-3;

/// One fitted value: one or more case paths that share it (comma-joined on the command line,
/// e.g. the two outer spans of a symmetric rotor), and its bounds.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// The spec's path part as written, `shaft[0].length,shaft[2].length`.
    pub name: String,
    pub paths: Vec<String>,
    pub lo: f64,
    pub hi: f64,
}

impl Parameter {
    fn log_scaled(&self) -> bool {
        self.lo > 0.0
    }
    fn to_internal(&self, p: f64) -> f64 {
        if self.log_scaled() {
            p.ln()
        } else {
            p / (self.hi - self.lo)
        }
    }
    fn to_value(&self, x: f64) -> f64 {
        if self.log_scaled() {
            x.exp()
        } else {
            x * (self.hi - self.lo)
        }
        .clamp(self.lo, self.hi)
    }
    /// dp/dx at value p.
    fn scale(&self, p: f64) -> f64 {
        if self.log_scaled() {
            p
        } else {
            self.hi - self.lo
        }
    }
}

/// Parses `PATH[,PATH..]=LO:HI`.
pub fn parse_param(spec: &str) -> Result<Parameter> {
    let bad = |why: &str| Error::input(format!("--param {spec}: {why} (expected PATH=LO:HI)"));
    let (name, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let paths: Vec<String> = name.split(',').map(|p| p.trim().to_string()).collect();
    if paths.iter().any(|p| p.is_empty()) {
        return Err(bad("empty path"));
    }
    let (lo, hi) = range
        .split_once(':')
        .ok_or_else(|| bad("no `:` in the bounds"))?;
    let num = |s: &str| -> Result<f64> {
        s.trim()
            .parse::<f64>()
            .map_err(|_| bad(&format!("bound `{}` is not a number", s.trim())))
    };
    let (lo, hi) = (num(lo)?, num(hi)?);
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(bad("bounds must be finite"));
    }
    if lo >= hi {
        return Err(bad(&format!("empty bounds: need LO < HI, got {lo}:{hi}")));
    }
    Ok(Parameter {
        name: name.trim().to_string(),
        paths,
        lo,
        hi,
    })
}

/// A fit: the case (overrides applied), what to vary, what to match.
#[derive(Debug, Clone)]
pub struct Problem {
    pub source: CaseSource,
    pub params: Vec<Parameter>,
    pub targets: Vec<Target>,
    pub evaluation: Evaluation,
    pub settings: lm::Settings,
}

/// A target after the fit.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TargetFit {
    pub name: String,
    pub target: f64,
    pub sigma: f64,
    /// Model value at the start.
    pub initial: f64,
    /// Model value at the fitted parameters.
    pub model: f64,
    /// `(model − target) / sigma`.
    pub weighted_residual: f64,
}

/// A parameter after the fit.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ParamFit {
    pub name: String,
    pub initial: f64,
    pub value: f64,
    pub lo: f64,
    pub hi: f64,
    /// `log` (fitted in ln p) or `linear` (in p / (hi − lo)).
    pub scaling: &'static str,
    /// Linearised standard error; `None` when the parameter is undetermined.
    pub standard_error: Option<f64>,
    pub at_bound: bool,
}

/// A combination of parameters the targets do not determine.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Direction {
    pub singular_value: f64,
    /// Unit vector in the fitting coordinates (ln p or p / range), by parameter.
    pub components: Vec<f64>,
}

/// The outcome of a fit.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FitReport {
    pub params: Vec<ParamFit>,
    pub targets: Vec<TargetFit>,
    /// Of the weighted Jacobian in fitting coordinates, descending; as many as parameters
    /// (zeros beyond the number of targets).
    pub singular_values: Vec<f64>,
    pub undetermined: Vec<Direction>,
    /// `½ Σ r²` of the weighted residuals.
    pub cost: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub stop: lm::Stop,
    pub converged: bool,
}

/// Formats a fitted value for the case file: shortest round-trip text, always a TOML float.
pub fn toml_float(v: f64) -> String {
    let s = format!("{v}");
    if s.contains(['.', 'e', 'E']) || !v.is_finite() {
        s
    } else if s.len() > 6 {
        format!("{v:e}")
    } else {
        format!("{s}.0")
    }
}

impl Problem {
    /// The case source with parameter values `p` set.
    fn source_at(&self, p: &[f64]) -> Result<CaseSource> {
        let mut src = self.source.clone();
        for (par, &v) in self.params.iter().zip(p) {
            for path in &par.paths {
                src.set(&format!("{path}={}", toml_float(v)))?;
            }
        }
        Ok(src)
    }

    fn model_at(&self, p: &[f64]) -> Result<Model> {
        Model::from_case(&self.source_at(p)?.case()?)
    }

    fn default_node(&self, model: &Model) -> Option<usize> {
        model.unbalances.first().map(|u| u.node)
    }

    /// Model values of the targets at parameter values `p`.
    pub fn values_at(&self, p: &[f64]) -> Result<Vec<f64>> {
        let model = self.model_at(p)?;
        target::evaluate(
            &model,
            &self.targets,
            &self.evaluation,
            self.default_node(&model),
        )
    }

    /// Start values from the case; checks paths, bounds and targets (input errors).
    pub fn initial(&self) -> Result<Vec<f64>> {
        if self.params.is_empty() {
            return Err(Error::input("fit: give at least one --param PATH=LO:HI"));
        }
        if self.targets.is_empty() {
            return Err(Error::input("fit: give at least one --target NAME=VALUE"));
        }
        let mut seen = std::collections::HashSet::new();
        let mut p0 = Vec::new();
        for par in &self.params {
            let mut first = None;
            for path in &par.paths {
                if !seen.insert(path.clone()) {
                    return Err(Error::input(format!(
                        "--param {}: `{path}` is fitted twice",
                        par.name
                    )));
                }
                // Check the path against the schema (unknown keys, indices) by setting it.
                let mut probe = self.source.clone();
                probe.set(&format!("{path}={}", toml_float(0.5 * (par.lo + par.hi))))?;
                let v = self.source.value(path).ok_or_else(|| {
                    Error::input(format!(
                        "--param {}: `{path}` has no numeric value in {}; give it in the case \
                         or with --set",
                        par.name,
                        self.source.name()
                    ))
                })?;
                first.get_or_insert(v);
            }
            let v = first.expect("a parameter has a path");
            if !(par.lo..=par.hi).contains(&v) {
                return Err(Error::input(format!(
                    "--param {}={}:{}: the case's value {v} lies outside the bounds",
                    par.name, par.lo, par.hi
                )));
            }
            p0.push(v);
        }
        // Every path must take a real value (rejects integer keys such as `n` or `node`).
        let model = self.model_at(&p0).map_err(|e| match e {
            Error::Input(m) => Error::input(format!("fit: with the parameters set: {m}")),
            other => other,
        })?;
        target::check_targets(&model, &self.targets, self.default_node(&model))?;
        Ok(p0)
    }

    /// Weighted residuals at internal coordinates `x`.
    fn residuals(&self, x: &[f64]) -> Result<Vec<f64>> {
        let p: Vec<f64> = self
            .params
            .iter()
            .zip(x)
            .map(|(par, &x)| par.to_value(x))
            .collect();
        let f = self.values_at(&p)?;
        Ok(f.iter()
            .zip(&self.targets)
            .map(|(v, t)| (v - t.value) / t.sigma)
            .collect())
    }

    /// The case text with the values `p` set (the input file with only these values changed,
    /// comments and layout kept; `--set` overrides of the problem's source are applied too).
    pub fn fitted_case_text(&self, p: &[f64]) -> Result<String> {
        Ok(self.source_at(p)?.document().to_string())
    }
}

/// Runs the fit. Input problems are [`Error::Input`]; a model that cannot be evaluated at the
/// start is [`Error::Numerical`]. A fit that stops without converging is reported with
/// `converged: false`, not as an error (the caller decides).
pub fn fit(problem: &Problem) -> Result<FitReport> {
    let p0 = problem.initial()?;
    let x0: Vec<f64> = problem
        .params
        .iter()
        .zip(&p0)
        .map(|(par, &p)| par.to_internal(p))
        .collect();
    let bounds: Vec<(f64, f64)> = problem
        .params
        .iter()
        .map(|par| (par.to_internal(par.lo), par.to_internal(par.hi)))
        .collect();
    let sol = lm::minimise(|x| problem.residuals(x), &x0, &bounds, &problem.settings).map_err(
        |e| match e {
            Error::Numerical(m) => Error::numerical(format!("fit: {m}")),
            other => other,
        },
    )?;
    let p: Vec<f64> = problem
        .params
        .iter()
        .zip(&sol.x)
        .map(|(par, &x)| par.to_value(x))
        .collect();
    let (singular_values, undetermined, se_x) = analyse_jacobian(&sol.jacobian)?;
    let params = problem
        .params
        .iter()
        .enumerate()
        .map(|(i, par)| ParamFit {
            name: par.name.clone(),
            initial: p0[i],
            value: p[i],
            lo: par.lo,
            hi: par.hi,
            scaling: if par.log_scaled() { "log" } else { "linear" },
            standard_error: se_x[i].map(|s| s * par.scale(p[i])),
            at_bound: sol.x[i] <= bounds[i].0 || sol.x[i] >= bounds[i].1,
        })
        .collect();
    let targets = problem
        .targets
        .iter()
        .enumerate()
        .map(|(i, t)| TargetFit {
            name: t.name.clone(),
            target: t.value,
            sigma: t.sigma,
            initial: t.value + sol.initial_residuals[i] * t.sigma,
            model: t.value + sol.residuals[i] * t.sigma,
            weighted_residual: sol.residuals[i],
        })
        .collect();
    Ok(FitReport {
        params,
        targets,
        singular_values,
        undetermined,
        cost: sol.cost(),
        iterations: sol.iterations,
        evaluations: sol.evaluations,
        stop: sol.stop,
        converged: sol.stop.converged(),
    })
}

type JacobianAnalysis = (Vec<f64>, Vec<Direction>, Vec<Option<f64>>);

/// Singular values, undetermined directions and standard errors (fitting coordinates).
fn analyse_jacobian(j: &Mat<f64>) -> Result<JacobianAnalysis> {
    let n = j.ncols();
    let svd = j
        .svd()
        .map_err(|e| Error::numerical(format!("fit: SVD of the Jacobian failed: {e:?}")))?;
    let s = svd.S().column_vector();
    let v = svd.V();
    let mut sv: Vec<f64> = (0..n)
        .map(|i| if i < s.nrows() { s[i] } else { 0.0 })
        .collect();
    for x in &mut sv {
        if !x.is_finite() {
            return Err(Error::numerical("fit: the Jacobian is not finite"));
        }
    }
    let smax = sv.iter().cloned().fold(0.0f64, f64::max);
    let determined = |i: usize| sv[i] > UNDETERMINED_RATIO * smax && sv[i] > 0.0;
    let undetermined: Vec<Direction> = (0..n)
        .filter(|&i| !determined(i))
        .map(|i| Direction {
            singular_value: sv[i],
            components: (0..n).map(|r| v[(r, i)]).collect(),
        })
        .collect();
    let se = (0..n)
        .map(|r| {
            let lost = (0..n).any(|i| !determined(i) && v[(r, i)].abs() > UNDETERMINED_COMPONENT);
            if lost {
                return None;
            }
            let var: f64 = (0..n)
                .filter(|&i| determined(i))
                .map(|i| (v[(r, i)] / sv[i]).powi(2))
                .sum();
            Some(var.sqrt())
        })
        .collect();
    sv.truncate(n);
    Ok((sv, undetermined, se))
}
