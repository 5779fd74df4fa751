//! The output folder of a command: data files written atomically, `summary.json` last.

use super::{CliError, CliResult};
use crate::io;
use std::path::{Path, PathBuf};

/// An output folder being filled by one command.
pub struct OutDir {
    folder: io::RunFolder,
}

impl OutDir {
    /// Open (create) the folder when `--out` was given.
    pub fn open(dir: Option<&Path>) -> CliResult<Option<OutDir>> {
        dir.map(|d| {
            Ok(OutDir {
                folder: io::RunFolder::create(d)?,
            })
        })
        .transpose()
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        self.folder.dir()
    }

    /// Path of a file in the folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.folder.path(name)
    }

    /// Write named f64 columns of results as CSV: a non-finite value is a numerical failure
    /// (exit 1, naming the file, column and row) and nothing is written. Columns in
    /// `missing_ok` may hold NaN for "no value" (a first point's slope, an unknown period),
    /// written as an empty cell.
    pub fn csv_checked(
        &self,
        name: &str,
        cols: &[(String, Vec<f64>)],
        missing_ok: &[&str],
    ) -> CliResult<()> {
        let mut t = io::Table::new();
        for (n, c) in cols {
            t = if missing_ok.contains(&n.as_str()) {
                t.with_opt_f64(
                    n.clone(),
                    c.iter().map(|v| (!v.is_nan()).then_some(*v)).collect(),
                )
            } else {
                t.with_f64(n.clone(), c.clone())
            };
        }
        self.table_checked(name, &t)
    }

    /// Write a result table as CSV after checking every number in it: missing values are
    /// `None` (empty cells, [`io::Table::with_opt_f64`]), and a NaN or ±inf left anywhere is a
    /// numerical failure (exit 1, naming the file, column and row); nothing is written then.
    pub fn table_checked(&self, name: &str, t: &io::Table) -> CliResult<()> {
        check_table(name, t)?;
        io::write_csv(&self.path(name), t)?;
        Ok(())
    }

    /// Write named f64 columns as CSV (NaN written as `NaN`: for tables whose NaN mean "no
    /// value"; results go through [`OutDir::csv_checked`]).
    pub fn csv(&self, name: &str, cols: &[(String, Vec<f64>)]) -> CliResult<()> {
        let mut t = io::Table::new();
        for (n, c) in cols {
            t = t.with_f64(n.clone(), c.clone());
        }
        io::write_csv(&self.path(name), &t)?;
        Ok(())
    }

    /// Write `summary.json` (complete) last, with the run's provenance (command line, version,
    /// threads, case file and its hash, overrides).
    pub fn finish(self, summary: &serde_json::Value) -> CliResult<()> {
        let mut summary = summary.clone();
        if let (Some(obj), Some(p)) = (summary.as_object_mut(), super::provenance::to_json()) {
            obj.insert("provenance".into(), p);
        }
        self.folder.finish(&summary)?;
        Ok(())
    }
}

/// Print `v` as pretty JSON on stdout (the `--json` output of a command).
pub fn print_json(v: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(v).expect("JSON of plain data")
    );
}

fn nonfinite(what: &str, v: f64) -> CliError {
    CliError {
        code: 1,
        message: format!(
            "numerical failure: {what} is {v}; the run produced a non-finite number, so no \
             result is written"
        ),
    }
}

/// A numerical failure (exit 1) if the table `name` holds a present value that is not finite
/// (see [`OutDir::table_checked`]).
pub fn check_table(name: &str, t: &io::Table) -> CliResult<()> {
    match t.first_non_finite() {
        Some((col, row, v)) => Err(nonfinite(
            &format!("{name}: column `{col}`, row {}", row + 1),
            v,
        )),
        None => Ok(()),
    }
}

/// A numerical failure (exit 1) unless every value of `v` is finite: the check every result
/// passes before it is printed or written (JSON turns NaN into `null` silently, CSV into
/// `NaN`), naming `what` and the first bad index.
pub fn require_finite(what: &str, v: &[f64]) -> CliResult<()> {
    match v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        Some((i, x)) => Err(nonfinite(&format!("{what} [{i}]"), *x)),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_in_a_result_column_fails_and_writes_nothing() {
        let dir = std::env::temp_dir().join(format!("rotorfault-nan-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let out = OutDir::open(Some(&dir)).unwrap().unwrap();
        let cols = vec![
            ("t_s".to_string(), vec![0.0, 1.0, 2.0]),
            ("y_m".to_string(), vec![1e-6, f64::NAN, 3e-6]),
        ];
        let e = out.csv_checked("x.csv", &cols, &[]).unwrap_err();
        assert_eq!(e.code, 1);
        assert!(
            e.message.contains("x.csv: column `y_m`, row 2 is NaN"),
            "{}",
            e.message
        );
        assert!(!out.path("x.csv").exists());
        // Infinity is refused even where NaN means "no value"; NaN there is an empty cell.
        let inf = vec![("p".to_string(), vec![f64::INFINITY])];
        assert_eq!(out.csv_checked("y.csv", &inf, &["p"]).unwrap_err().code, 1);
        let gap = vec![
            ("p".to_string(), vec![f64::NAN, 1.0]),
            ("q".to_string(), vec![1.0, 2.0]),
        ];
        out.csv_checked("z.csv", &gap, &["p"]).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.path("z.csv")).unwrap(),
            "p,q\n,1\n1,2\n"
        );
        // A table: a missing value is fine, a present NaN fails naming column and row.
        let t = io::Table::new()
            .with_opt_f64("af", vec![None, Some(12.3)])
            .with_opt_f64("q", vec![Some(1.0), Some(f64::NAN)]);
        let e = out.table_checked("t.csv", &t).unwrap_err();
        assert!(
            e.message.contains("t.csv: column `q`, row 2 is NaN"),
            "{}",
            e.message
        );
        assert!(!out.path("t.csv").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn require_finite_names_the_first_bad_value() {
        assert!(require_finite("ok", &[1.0, -2.0]).is_ok());
        let e = require_finite("spectrum", &[1.0, f64::NEG_INFINITY, f64::NAN]).unwrap_err();
        assert_eq!(e.code, 1);
        assert!(e.message.contains("spectrum [1] is -inf"), "{}", e.message);
    }
}
