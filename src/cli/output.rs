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
    /// `missing_ok` may hold NaN for "no value" (a first point's slope, an unknown period).
    pub fn csv_checked(
        &self,
        name: &str,
        cols: &[(String, Vec<f64>)],
        missing_ok: &[&str],
    ) -> CliResult<()> {
        for (n, c) in cols {
            let nan_ok = missing_ok.contains(&n.as_str());
            if let Some((i, v)) = c
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() || (nan_ok && v.is_nan())))
            {
                return Err(nonfinite(
                    &format!("{name}: column `{n}`, row {}", i + 1),
                    *v,
                ));
            }
        }
        self.csv(name, cols)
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
        // Infinity is refused even where NaN means "no value"; NaN there is written.
        let inf = vec![("p".to_string(), vec![f64::INFINITY])];
        assert_eq!(out.csv_checked("y.csv", &inf, &["p"]).unwrap_err().code, 1);
        let gap = vec![("p".to_string(), vec![f64::NAN, 1.0])];
        out.csv_checked("z.csv", &gap, &["p"]).unwrap();
        assert!(std::fs::read_to_string(out.path("z.csv"))
            .unwrap()
            .contains("NaN"));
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
