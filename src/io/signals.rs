//! Reading a measured record: a CSV file of probe signals (`rotorfault analyze`).
//!
//! # Format
//! Comma-separated, one header line of column names, then one row of numbers per sample
//! (plain fields without embedded commas; surrounding blanks and double quotes of a field are
//! removed; empty lines and lines starting with `#` are skipped). Every row has as many fields as the header. The
//! columns read are chosen by name or 1-based position ([`ColumnRef`]); other columns may
//! hold anything. The values read must be finite numbers (`NaN`, `inf` are errors), the time
//! strictly increasing.
//!
//! Errors are [`Error::Input`] naming the file, the line (1-based, the header is line 1), the
//! column and the problem.

use crate::error::{Error, Result};
use std::path::Path;

/// A column chosen by its header name or its 1-based position.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ColumnRef {
    Name(String),
    Index(usize),
}

impl ColumnRef {
    /// `"3"` is position 3, anything else a name.
    pub fn parse(s: &str) -> Self {
        match s.trim().parse::<usize>() {
            Ok(i) => ColumnRef::Index(i),
            Err(_) => ColumnRef::Name(s.trim().to_string()),
        }
    }
}

/// Columns read from a signal file, in the order asked for, with the line of every row.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalColumns {
    /// Header names of the columns read.
    pub names: Vec<String>,
    /// Values, one vector per column asked for.
    pub columns: Vec<Vec<f64>>,
    /// 1-based file line of each row.
    pub lines: Vec<usize>,
}

fn fields(line: &str) -> Vec<String> {
    line.split(',')
        .map(|f| f.trim().trim_matches('"').trim().to_string())
        .collect()
}

/// Read the columns `want` of the CSV file `path` (module documentation). The first column of
/// `want` is the time: it must increase strictly.
pub fn read_signal_columns(path: &Path, want: &[ColumnRef]) -> Result<SignalColumns> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    let file = path.display();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hline, header) = lines
        .next()
        .ok_or_else(|| Error::input(format!("{file}: empty file (a header line is needed)")))?;
    let header = fields(header);
    let mut idx = Vec::with_capacity(want.len());
    for w in want {
        let i = match w {
            ColumnRef::Name(n) => header.iter().position(|h| h == n).ok_or_else(|| {
                Error::input(format!(
                    "{file}:{hline}: no column `{n}` in the header (columns: {})",
                    header.join(", ")
                ))
            })?,
            ColumnRef::Index(k) => {
                if *k == 0 || *k > header.len() {
                    return Err(Error::input(format!(
                        "{file}:{hline}: column {k} out of range: the header has {} columns \
                         (positions are 1-based)",
                        header.len()
                    )));
                }
                k - 1
            }
        };
        idx.push(i);
    }
    let names: Vec<String> = idx.iter().map(|&i| header[i].clone()).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); want.len()];
    let mut rows = Vec::new();
    for (ln, line) in lines {
        let f = fields(line);
        if f.len() != header.len() {
            return Err(Error::input(format!(
                "{file}:{ln}: {} fields, the header has {}",
                f.len(),
                header.len()
            )));
        }
        for (c, &i) in idx.iter().enumerate() {
            let v: f64 = f[i].parse().map_err(|_| {
                Error::input(format!(
                    "{file}:{ln}, column `{}`: `{}` is not a number",
                    names[c], f[i]
                ))
            })?;
            if !v.is_finite() {
                return Err(Error::input(format!(
                    "{file}:{ln}, column `{}`: {} is not a finite number",
                    names[c], f[i]
                )));
            }
            if c == 0 {
                if let (Some(&prev), Some(&pl)) = (columns[0].last(), rows.last()) {
                    if v <= prev {
                        return Err(Error::input(format!(
                            "{file}:{ln}, column `{}`: time {v} is not after {prev} (line {pl}): \
                             the time must increase",
                            names[0]
                        )));
                    }
                }
            }
            columns[c].push(v);
        }
        rows.push(ln);
    }
    if rows.len() < 4 {
        return Err(Error::input(format!(
            "{file}: {} data rows (at least 4 needed)",
            rows.len()
        )));
    }
    Ok(SignalColumns {
        names,
        columns,
        lines: rows,
    })
}
