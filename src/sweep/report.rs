//! The result files of a finished sweep: `points.json` and a CSV table, both byte-identical for
//! identical outcomes and written atomically.
//!
//! # `points.json`
//!
//! The shape of `sweep --json` (DESIGN.md, "Interfaces"), without `wall_s` (run-dependent: it
//! belongs in `summary.json`):
//!
//! ```text
//! {
//!   "points": [
//!     { "params": { "PATH": value, .. }, ..the result's fields, in its declaration order.. },
//!     ..
//!   ],
//!   "failed": [ { "params": { .. }, "error": "message" }, .. ]
//! }
//! ```
//!
//! Both lists are sorted by point index. `params` keep the order given on the command line
//! (they are written directly, not through a sorted `serde_json::Map`). Numbers are
//! `serde_json`'s shortest round-trip form. Pretty-printed with two-space indents, ending in a
//! line break. A result field named `params` would clash and must not be used.
//!
//! # CSV
//!
//! One row per point, in index order, failed points included: the parameter columns (named by
//! path) first, then the caller's columns ([`Col`]), then `error` (empty for points that
//! succeeded), `status` (`ok` or `failed`) and `missing` (why each empty cell of a point that
//! succeeded is empty: `column: reason`, joined by `; `). A missing value is an **empty cell**,
//! never a `NaN`: a failed point's caller columns are all empty (its `error` says why), and an
//! optional column ([`Col::opt`]) is empty where the point has no value. A NaN or ±inf left in a
//! number column is not a missing value: [`results_table`] keeps it, and the CLI refuses to
//! write such a table (a numerical failure, `cli::output::check_table`). Number formatting is
//! that of [`crate::io::csv`].

use std::path::Path;

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use serde_json::Value;

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use crate::io::csv::{write_csv, Table};
use crate::sweep::engine::SweepOutcome;

/// Parameters serialised as a JSON object in the given order.
#[derive(Debug, Clone, Copy)]
pub struct OrderedParams<'a>(pub &'a [(String, f64)]);

impl Serialize for OrderedParams<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

#[derive(Serialize)]
struct OkOut<'a, T> {
    params: OrderedParams<'a>,
    #[serde(flatten)]
    value: &'a T,
}

#[derive(Serialize)]
struct FailOut<'a> {
    params: OrderedParams<'a>,
    error: &'a str,
}

struct Doc<'a, T> {
    outcome: &'a SweepOutcome<T>,
    extra: &'a [(&'a str, Value)],
}

impl<T: Serialize> Serialize for Doc<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(2 + self.extra.len()))?;
        let points: Vec<OkOut<'_, T>> = self
            .outcome
            .points
            .iter()
            .map(|p| OkOut {
                params: OrderedParams(&p.point.params),
                value: &p.value,
            })
            .collect();
        let failed: Vec<FailOut<'_>> = self
            .outcome
            .failed
            .iter()
            .map(|p| FailOut {
                params: OrderedParams(&p.point.params),
                error: &p.error,
            })
            .collect();
        m.serialize_entry("points", &points)?;
        m.serialize_entry("failed", &failed)?;
        for (k, v) in self.extra {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// The text of `points.json` (see the module docs). `extra` entries follow `failed`, in order;
/// the CLI passes `[("wall_s", ..)]` for `sweep --json`, and nothing for the file.
pub fn points_json<T: Serialize>(
    outcome: &SweepOutcome<T>,
    extra: &[(&str, Value)],
) -> Result<String> {
    let mut text = serde_json::to_string_pretty(&Doc { outcome, extra }).map_err(|e| {
        Error::input(format!(
            "sweep results cannot be written as JSON (the result type must be a struct): {e}"
        ))
    })?;
    text.push('\n');
    Ok(text)
}

/// Writes `points.json` to `path` atomically.
pub fn write_points_json<T: Serialize>(path: &Path, outcome: &SweepOutcome<T>) -> Result<()> {
    write_atomic(path, points_json(outcome, &[])?.as_bytes())
}

/// How an optional column gets a point's value, or the reason it has none.
pub type OptGetter<'a, T> = Box<dyn Fn(&T) -> std::result::Result<f64, String> + 'a>;

/// A caller-supplied CSV column: a name (with its unit, `peak_to_peak_y_m`) and how to get the
/// value from a point's result.
pub enum Col<'a, T> {
    F64(String, Box<dyn Fn(&T) -> f64 + 'a>),
    /// A number that a point may not have: `Err(reason)` is an empty cell, listed with its
    /// reason in the `missing` column.
    Opt(String, OptGetter<'a, T>),
    Str(String, Box<dyn Fn(&T) -> String + 'a>),
}

impl<'a, T> Col<'a, T> {
    /// A number column.
    pub fn f64(name: impl Into<String>, get: impl Fn(&T) -> f64 + 'a) -> Self {
        Col::F64(name.into(), Box::new(get))
    }
    /// A number column whose value may be missing, `Err(reason)`.
    pub fn opt(
        name: impl Into<String>,
        get: impl Fn(&T) -> std::result::Result<f64, String> + 'a,
    ) -> Self {
        Col::Opt(name.into(), Box::new(get))
    }
    /// A text column.
    pub fn str(name: impl Into<String>, get: impl Fn(&T) -> String + 'a) -> Self {
        Col::Str(name.into(), Box::new(get))
    }
}

/// The CSV table of the outcome (see the module docs).
pub fn results_table<T>(outcome: &SweepOutcome<T>, cols: &[Col<'_, T>]) -> Table {
    // Merge the two sorted lists into index order.
    let mut rows: Vec<(&crate::sweep::Point, RowResult<'_, T>)> = outcome
        .points
        .iter()
        .map(|p| (&p.point, RowResult::Ok(&p.value)))
        .chain(
            outcome
                .failed
                .iter()
                .map(|p| (&p.point, RowResult::Failed(p.error.as_str()))),
        )
        .collect();
    rows.sort_by_key(|(p, _)| p.index);

    let mut table = Table::new();
    let paths: Vec<&str> = rows
        .first()
        .map(|(p, _)| p.params.iter().map(|(k, _)| k.as_str()).collect())
        .unwrap_or_default();
    for (n, path) in paths.iter().enumerate() {
        table = table.with_f64(*path, rows.iter().map(|(p, _)| p.params[n].1).collect());
    }
    let mut missing: Vec<Vec<String>> = vec![Vec::new(); rows.len()];
    for c in cols {
        table = match c {
            Col::F64(name, get) => table.with_opt_f64(
                name.clone(),
                rows.iter()
                    .map(|(_, r)| match r {
                        RowResult::Ok(v) => Some(get(v)),
                        RowResult::Failed(_) => None,
                    })
                    .collect(),
            ),
            Col::Opt(name, get) => table.with_opt_f64(
                name.clone(),
                rows.iter()
                    .zip(missing.iter_mut())
                    .map(|((_, r), why)| match r {
                        RowResult::Ok(v) => match get(v) {
                            Ok(x) => Some(x),
                            Err(reason) => {
                                why.push(format!("{name}: {reason}"));
                                None
                            }
                        },
                        RowResult::Failed(_) => None,
                    })
                    .collect(),
            ),
            Col::Str(name, get) => table.with_str(
                name.clone(),
                rows.iter()
                    .map(|(_, r)| match r {
                        RowResult::Ok(v) => get(v),
                        RowResult::Failed(_) => String::new(),
                    })
                    .collect(),
            ),
        };
    }
    table
        .with_str(
            "error",
            rows.iter()
                .map(|(_, r)| match r {
                    RowResult::Ok(_) => String::new(),
                    RowResult::Failed(e) => e.to_string(),
                })
                .collect(),
        )
        .with_str(
            "status",
            rows.iter()
                .map(|(_, r)| match r {
                    RowResult::Ok(_) => "ok".to_string(),
                    RowResult::Failed(_) => "failed".to_string(),
                })
                .collect(),
        )
        .with_str(
            "missing",
            missing.into_iter().map(|m| m.join("; ")).collect(),
        )
}

/// Writes the CSV table to `path` atomically.
pub fn write_results_csv<T>(
    path: &Path,
    outcome: &SweepOutcome<T>,
    cols: &[Col<'_, T>],
) -> Result<()> {
    write_csv(path, &results_table(outcome, cols))
}

enum RowResult<'a, T> {
    Ok(&'a T),
    Failed(&'a str),
}
