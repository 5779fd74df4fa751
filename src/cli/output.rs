//! The output folder of a command: data files written atomically, `summary.json` last.

use super::CliResult;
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

    /// Write named f64 columns as CSV.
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
