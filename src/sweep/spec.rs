//! Sweep parameters: `--param` specs and the points they span.
//!
//! # Syntax
//!
//! One `--param` flag is one **axis**. It holds one spec, or several joined by commas that move
//! in **lockstep** (all with the same number of values):
//!
//! ```text
//! PATH=START:STOP:COUNT          COUNT values, evenly spaced, START and STOP included
//! PATH=START:STOP:COUNT:log      COUNT values, evenly spaced in log(value); START, STOP > 0
//! PATH=[v1,v2,...]               the values given, in that order
//! ```
//!
//! COUNT is an integer ≥ 1; COUNT = 1 gives START alone. START may exceed STOP (a descending
//! sweep such as `λ = 8 → 0`). PATH is a case path (`pedestal[0].support.kb1`, `speed_rpm`);
//! the engine does not interpret it. Values must be finite (JSON cannot hold `inf` or `NaN`).
//!
//! Lockstep example, the seed's Table 2 (`k_b1 = 2·10^λ`, λ = 8 … 0, with `c_b1` halving):
//!
//! ```text
//! --param pedestal[0].support.kb1=2e8:2:9:log,pedestal[0].support.cb1=2000:7.8125:9:log
//! ```
//!
//! Repeating `--param` builds the **product** of the axes: two flags give a 2-D map, the first
//! axis along x (grid coordinate `i`), the second along y (`j`).
//!
//! # Points
//!
//! [`SweepSpec::points`] lists the points in a fixed order: the first axis varies fastest, so
//! for a 2-D map `index = i + nx·j` (row by row, a row being one y value). Each point carries its
//! parameters in the order given on the command line (axis by axis, lockstep specs in order).
//!
//! # Values
//!
//! Linear values are `(START·(n−1−k) + STOP·k)/(n−1)`, so `0:1:11` gives exactly the doubles
//! `0.1, 0.2, …` that the decimal text denotes. Log values are `START·(STOP/START)^{k/(n−1)}`,
//! except at a whole number m of octaves from START, where the value is the exact binary
//! scaling `START·2^m`, and at a whole number m of decades, where it is START's decimal text
//! with its exponent shifted by m (`1e-6` → `1e-5`; the binary product `1e-6·10` would be
//! `9.999999999999999e-6`). So the seed's `2e8:2:9:log` gives exactly `2e8, 2e7, …, 2` and
//! `2000:7.8125:9:log` gives `2000, 1000, …, 7.8125`. START and STOP are always exact.

use std::fmt;

use crate::error::{Error, Result};
use crate::io::csv::format_f64;
use crate::model::overrides::KeyPath;

/// Most points a sweep may have (a typo in COUNT should not exhaust memory).
pub const MAX_POINTS: usize = 10_000_000;

/// How the values of one spec were given.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `START:STOP:COUNT[:log]`.
    Range {
        start: f64,
        stop: f64,
        count: usize,
        log: bool,
    },
    /// `[v1,v2,...]`.
    List(Vec<f64>),
}

/// One parameter: a case path and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// The case path, as given (trimmed).
    pub path: String,
    /// How the values were given.
    pub given: Values,
    /// The values, in sweep order.
    pub values: Vec<f64>,
}

/// One `--param` flag: one or more specs moving in lockstep.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub params: Vec<ParamSpec>,
}

impl Axis {
    /// Number of values along this axis.
    pub fn len(&self) -> usize {
        self.params[0].values.len()
    }

    /// Always false: an axis has at least one value.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// A whole sweep: the product of its axes.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub axes: Vec<Axis>,
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Position in [`SweepSpec::points`] (0-based).
    pub index: usize,
    /// Coordinate along each axis (0-based): `[i]` for a 1-D sweep, `[i, j]` for a 2-D map.
    pub grid: Vec<usize>,
    /// `(PATH, value)` in the order given.
    pub params: Vec<(String, f64)>,
}

impl Point {
    /// The value of `path` at this point, if the sweep sets it.
    pub fn get(&self, path: &str) -> Option<f64> {
        self.params.iter().find(|(p, _)| p == path).map(|&(_, v)| v)
    }

    /// The point's parameters as `PATH=VALUE` overrides for
    /// [`crate::model::load::CaseSource::set`]. Whole numbers below 10^15 are written as TOML
    /// integers (so that count keys such as `node` accept them), others in exponent form; both
    /// parse back to the identical `f64`.
    pub fn overrides(&self) -> Vec<String> {
        self.params
            .iter()
            .map(|(p, v)| format!("{p}={}", toml_number(*v)))
            .collect()
    }

    /// The point for people: `speed_rpm=5040, pedestal[0].support.kb1=2e4`.
    pub fn label(&self) -> String {
        self.params
            .iter()
            .map(|(p, v)| format!("{p}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// TOML text for a finite `f64` that parses back to the same value.
pub fn toml_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

impl SweepSpec {
    /// Parses the `--param` flags (one axis each). Errors name the flag and what is wrong.
    pub fn parse<S: AsRef<str>>(flags: &[S]) -> Result<SweepSpec> {
        if flags.is_empty() {
            return Err(Error::input(
                "a sweep needs at least one --param PATH=START:STOP:COUNT[:log]",
            ));
        }
        let mut axes = Vec::with_capacity(flags.len());
        for flag in flags {
            axes.push(parse_axis(flag.as_ref())?);
        }
        // One path may be set by one spec only.
        let mut seen: Vec<&str> = Vec::new();
        for a in &axes {
            for p in &a.params {
                if seen.contains(&p.path.as_str()) {
                    return Err(Error::input(format!(
                        "--param: `{}` is swept twice; each path may appear in one spec only",
                        p.path
                    )));
                }
                seen.push(&p.path);
            }
        }
        let mut total: usize = 1;
        for a in &axes {
            total = total.saturating_mul(a.len());
        }
        if total > MAX_POINTS {
            return Err(Error::input(format!(
                "--param: the sweep would have {total} points, more than the limit of {MAX_POINTS}"
            )));
        }
        Ok(SweepSpec { axes })
    }

    /// Number of points (product of the axis lengths).
    pub fn len(&self) -> usize {
        self.axes.iter().map(Axis::len).product()
    }

    /// Always false: a parsed sweep has at least one point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Grid shape: the length of each axis.
    pub fn shape(&self) -> Vec<usize> {
        self.axes.iter().map(Axis::len).collect()
    }

    /// The swept paths, in order.
    pub fn paths(&self) -> Vec<String> {
        self.axes
            .iter()
            .flat_map(|a| a.params.iter().map(|p| p.path.clone()))
            .collect()
    }

    /// All points, first axis fastest (see the module docs).
    pub fn points(&self) -> Vec<Point> {
        let shape = self.shape();
        (0..self.len())
            .map(|index| {
                let mut rest = index;
                let grid: Vec<usize> = shape
                    .iter()
                    .map(|&n| {
                        let c = rest % n;
                        rest /= n;
                        c
                    })
                    .collect();
                let params = self
                    .axes
                    .iter()
                    .zip(&grid)
                    .flat_map(|(a, &c)| a.params.iter().map(move |p| (p.path.clone(), p.values[c])))
                    .collect();
                Point {
                    index,
                    grid,
                    params,
                }
            })
            .collect()
    }

    /// Canonical text of each flag (numbers in shortest round-trip form, no blanks): what a
    /// store's manifest records, so that `1e3` and `1000` describe the same sweep.
    pub fn canonical(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.to_string()).collect()
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (n, p) in self.params.iter().enumerate() {
            if n > 0 {
                f.write_str(",")?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

impl fmt::Display for ParamSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.given {
            Values::Range {
                start,
                stop,
                count,
                log,
            } => {
                write!(
                    f,
                    "{}={}:{}:{count}",
                    self.path,
                    format_f64(*start),
                    format_f64(*stop)
                )?;
                if *log {
                    f.write_str(":log")?;
                }
                Ok(())
            }
            Values::List(v) => {
                write!(f, "{}=[", self.path)?;
                for (n, x) in v.iter().enumerate() {
                    if n > 0 {
                        f.write_str(",")?;
                    }
                    f.write_str(&format_f64(*x))?;
                }
                f.write_str("]")
            }
        }
    }
}

/// Splits at commas outside brackets (paths hold `[0]`, lists are `[..]`).
fn split_top(text: &str) -> std::result::Result<Vec<&str>, String> {
    let mut parts = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth < 0 {
                    return Err("unbalanced `]`".into());
                }
            }
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    if depth != 0 {
        return Err("unbalanced `[`".into());
    }
    parts.push(&text[start..]);
    Ok(parts)
}

fn parse_axis(flag: &str) -> Result<Axis> {
    let err = |m: String| Error::input(format!("--param {}: {m}", flag.trim()));
    let parts = split_top(flag).map_err(err)?;
    let mut params = Vec::with_capacity(parts.len());
    for part in parts {
        let p = parse_spec(part).map_err(|m| {
            if params.is_empty() && part.trim() == flag.trim() {
                err(m)
            } else {
                err(format!("in `{}`: {m}", part.trim()))
            }
        })?;
        params.push(p);
    }
    let n = params[0].values.len();
    for p in &params[1..] {
        if p.values.len() != n {
            return Err(err(format!(
                "specs joined by commas move in lockstep and need the same number of values: \
                 `{}` has {n}, `{}` has {}",
                params[0].path,
                p.path,
                p.values.len()
            )));
        }
    }
    Ok(Axis { params })
}

fn parse_spec(text: &str) -> std::result::Result<ParamSpec, String> {
    let text = text.trim();
    if text.is_empty() {
        return Err("empty spec (a stray comma?)".into());
    }
    let (path, rhs) = text
        .split_once('=')
        .ok_or("expected PATH=START:STOP:COUNT[:log] or PATH=[v1,v2,...]")?;
    let path = path.trim();
    KeyPath::parse(path)?;
    let rhs = rhs.trim();
    if rhs.is_empty() {
        return Err(format!("missing values after `{path}=`"));
    }
    let number = |s: &str, what: &str| -> std::result::Result<f64, String> {
        let s = s.trim();
        let v: f64 = s
            .parse()
            .map_err(|_| format!("{what} `{s}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!("{what} `{s}` must be finite"));
        }
        Ok(v)
    };
    if let Some(inner) = rhs.strip_prefix('[') {
        let inner = inner
            .strip_suffix(']')
            .ok_or("a value list is written [v1,v2,...] and must end with `]`")?;
        if inner.trim().is_empty() {
            return Err("the value list is empty".into());
        }
        let values = inner
            .split(',')
            .map(|s| number(s, "list value"))
            .collect::<std::result::Result<Vec<f64>, String>>()?;
        return Ok(ParamSpec {
            path: path.to_string(),
            given: Values::List(values.clone()),
            values,
        });
    }
    let fields: Vec<&str> = rhs.split(':').collect();
    if !(3..=4).contains(&fields.len()) {
        return Err(format!(
            "`{rhs}`: expected START:STOP:COUNT or START:STOP:COUNT:log"
        ));
    }
    let start = number(fields[0], "START")?;
    let stop = number(fields[1], "STOP")?;
    let c = fields[2].trim();
    if c.is_empty() || !c.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("COUNT `{c}` must be a whole number ≥ 1"));
    }
    let count: usize = c.parse().map_err(|_| format!("COUNT `{c}` is too large"))?;
    if count == 0 {
        return Err("COUNT must be at least 1".into());
    }
    if count > MAX_POINTS {
        return Err(format!("COUNT {count} exceeds the limit of {MAX_POINTS}"));
    }
    let log = match fields.get(3).map(|s| s.trim()) {
        None => false,
        Some("log") => true,
        Some(other) => {
            return Err(format!(
                "unknown spacing `{other}` (the only option is `log`)"
            ))
        }
    };
    if log && (start <= 0.0 || stop <= 0.0) {
        return Err(format!(
            "log spacing needs START and STOP > 0, got {}:{}",
            format_f64(start),
            format_f64(stop)
        ));
    }
    let values = if log {
        log_values(start, stop, count)
    } else {
        linear_values(start, stop, count)
    };
    Ok(ParamSpec {
        path: path.to_string(),
        given: Values::Range {
            start,
            stop,
            count,
            log,
        },
        values,
    })
}

fn linear_values(start: f64, stop: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![start];
    }
    let m = (count - 1) as f64;
    (0..count)
        .map(|k| {
            if k == 0 {
                start
            } else if k == count - 1 {
                stop
            } else {
                let k = k as f64;
                (start * (m - k) + stop * k) / m
            }
        })
        .collect()
}

fn log_values(start: f64, stop: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![start];
    }
    let m = (count - 1) as f64;
    let ratio = stop / start;
    let (l2, l10) = (ratio.log2(), ratio.log10());
    (0..count)
        .map(|k| {
            if k == 0 {
                return start;
            }
            if k == count - 1 {
                return stop;
            }
            let kf = k as f64;
            if let Some(e) = whole(kf * l2 / m) {
                if e.abs() <= 1000 {
                    // Scaling by a power of two is exact.
                    return start * 2f64.powi(e);
                }
            }
            if let Some(e) = whole(kf * l10 / m) {
                // Shift the decimal exponent of START's shortest text: `1e-6` → `1e-5`, the
                // double nearest to the decimal value (START·10 in binary would not be).
                let text = format!("{start:e}");
                if let Some((mantissa, exp)) = text.split_once('e') {
                    if let Ok(x) = exp.parse::<i32>() {
                        if let Ok(v) = format!("{mantissa}e{}", x + e).parse::<f64>() {
                            return v;
                        }
                    }
                }
            }
            start * ratio.powf(kf / m)
        })
        .collect()
}

/// `Some(n)` if `x` is within rounding noise of the whole number `n`.
fn whole(x: f64) -> Option<i32> {
    let r = x.round();
    ((x - r).abs() <= 1e-9 * r.abs().max(1.0) && r.abs() < i32::MAX as f64).then_some(r as i32)
}
