//! CSV writer: named columns of `f64` (and optionally strings), header with units.
//!
//! Format: RFC 4180, comma separated, `\n` line ends, one header line. Numbers are written in
//! Rust's shortest round-trip representation (`{}` for moderate magnitudes, `{:e}` below 1e-4
//! and from 1e15 on), so that parsing the text gives back the identical `f64`. Non-finite
//! values are written as `NaN`, `inf`, `-inf` (what NumPy and pandas read). A missing value of an
//! optional column ([`Table::with_opt_f64`]) is an empty cell (pandas reads it as NaN, and it
//! cannot be mistaken for a computed NaN). Strings are quoted when they contain a comma, a quote,
//! a line break or leading/trailing blanks.

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use std::path::Path;

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    F64(Vec<f64>),
    /// Numbers that may be missing: `None` is written as an empty cell.
    OptF64(Vec<Option<f64>>),
    Str(Vec<String>),
}

impl ColumnData {
    fn len(&self) -> usize {
        match self {
            ColumnData::F64(v) => v.len(),
            ColumnData::OptF64(v) => v.len(),
            ColumnData::Str(v) => v.len(),
        }
    }
}

/// One named column. Put the unit in the name: `speed_rpm`, `amplitude_um`, `phase_deg`.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub data: ColumnData,
}

impl Column {
    pub fn f64(name: impl Into<String>, data: Vec<f64>) -> Self {
        Column {
            name: name.into(),
            data: ColumnData::F64(data),
        }
    }
    pub fn str(name: impl Into<String>, data: Vec<String>) -> Self {
        Column {
            name: name.into(),
            data: ColumnData::Str(data),
        }
    }
}

/// A table: columns of equal length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<Column>,
}

impl Table {
    pub fn new() -> Self {
        Self::default()
    }
    /// Append an `f64` column (builder style).
    pub fn with_f64(mut self, name: impl Into<String>, data: Vec<f64>) -> Self {
        self.columns.push(Column::f64(name, data));
        self
    }
    /// Append a column of numbers that may be missing (`None`: an empty cell), builder style.
    pub fn with_opt_f64(mut self, name: impl Into<String>, data: Vec<Option<f64>>) -> Self {
        self.columns.push(Column {
            name: name.into(),
            data: ColumnData::OptF64(data),
        });
        self
    }
    /// The first value that is present but not finite, as `(column, 0-based row, value)`:
    /// what a result table must not hold (a missing value is `None`, never a NaN).
    pub fn first_non_finite(&self) -> Option<(&str, usize, f64)> {
        self.columns.iter().find_map(|c| {
            let bad = |(i, v): (usize, f64)| (!v.is_finite()).then_some((c.name.as_str(), i, v));
            match &c.data {
                ColumnData::F64(v) => v.iter().copied().enumerate().find_map(bad),
                ColumnData::OptF64(v) => v
                    .iter()
                    .enumerate()
                    .filter_map(|(i, x)| x.map(|x| (i, x)))
                    .find_map(bad),
                ColumnData::Str(_) => None,
            }
        })
    }
    /// Append a string column (builder style).
    pub fn with_str(mut self, name: impl Into<String>, data: Vec<String>) -> Self {
        self.columns.push(Column::str(name, data));
        self
    }

    /// Check names (non-empty, unique) and lengths (all equal); return the row count.
    pub fn validate(&self) -> Result<usize> {
        if self.columns.is_empty() {
            return Err(Error::input("CSV table has no columns"));
        }
        let rows = self.columns[0].data.len();
        for (i, c) in self.columns.iter().enumerate() {
            if c.name.trim().is_empty() {
                return Err(Error::input(format!("CSV column {i} has an empty name")));
            }
            if self.columns[..i].iter().any(|o| o.name == c.name) {
                return Err(Error::input(format!(
                    "CSV column name `{}` appears twice",
                    c.name
                )));
            }
            if c.data.len() != rows {
                return Err(Error::input(format!(
                    "CSV column `{}` has {} rows, column `{}` has {rows}",
                    c.name,
                    c.data.len(),
                    self.columns[0].name
                )));
            }
        }
        Ok(rows)
    }

    /// The CSV text.
    pub fn to_csv_string(&self) -> Result<String> {
        let rows = self.validate()?;
        let mut s = String::with_capacity(16 * (rows + 1) * self.columns.len());
        for (i, c) in self.columns.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            push_field(&mut s, &c.name);
        }
        s.push('\n');
        for r in 0..rows {
            for (i, c) in self.columns.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                match &c.data {
                    ColumnData::F64(v) => s.push_str(&format_f64(v[r])),
                    ColumnData::OptF64(v) => {
                        if let Some(x) = v[r] {
                            s.push_str(&format_f64(x));
                        }
                    }
                    ColumnData::Str(v) => push_field(&mut s, &v[r]),
                }
            }
            s.push('\n');
        }
        Ok(s)
    }
}

/// Shortest text that parses back to exactly `v`.
pub fn format_f64(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn push_field(s: &mut String, f: &str) {
    let needs = f.contains([',', '"', '\n', '\r'])
        || f.starts_with(char::is_whitespace)
        || f.ends_with(char::is_whitespace);
    if needs {
        s.push('"');
        for ch in f.chars() {
            if ch == '"' {
                s.push('"');
            }
            s.push(ch);
        }
        s.push('"');
    } else {
        s.push_str(f);
    }
}

/// Write `table` to `path` atomically.
pub fn write_csv(path: &Path, table: &Table) -> Result<()> {
    let text = table.to_csv_string().map_err(|e| match e {
        Error::Input(m) => Error::input(format!("{}: {m}", path.display())),
        other => other,
    })?;
    write_atomic(path, text.as_bytes())
}
