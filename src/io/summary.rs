//! `summary.json` and the in-progress marker of a run folder.
//!
//! Protocol (what a reader may rely on):
//! 1. [`RunFolder::create`] makes the folder, writes the `INCOMPLETE` marker and removes any
//!    `summary.json` left by an earlier run, before anything else is written.
//! 2. The run writes its figures and data (each file atomically).
//! 3. [`RunFolder::finish`] writes `summary.json` (pretty JSON, atomically) with
//!    `"complete": true`, then removes the marker.
//!
//! So a folder is a finished result exactly when `summary.json` exists with
//! `"complete": true` and there is no `INCOMPLETE` file. A run that fails or is killed leaves
//! the marker in place. [`RunFolder::fail`] records the error in a `summary.json` with
//! `"complete": false` and keeps the marker.

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Name of the in-progress marker file.
pub const INCOMPLETE_MARKER: &str = "INCOMPLETE";
/// Name of the summary file.
pub const SUMMARY_FILE: &str = "summary.json";

/// Serialise `value` (a JSON object) with `"complete": complete` added and write it as pretty
/// JSON to `path`, atomically.
pub fn write_summary<T: Serialize + ?Sized>(path: &Path, value: &T, complete: bool) -> Result<()> {
    let mut v = serde_json::to_value(value)
        .map_err(|e| Error::input(format!("{}: cannot serialise summary: {e}", path.display())))?;
    let obj = v.as_object_mut().ok_or_else(|| {
        Error::input(format!(
            "{}: the summary must be a JSON object",
            path.display()
        ))
    })?;
    obj.insert("complete".into(), serde_json::Value::Bool(complete));
    let mut text = serde_json::to_string_pretty(&v)
        .map_err(|e| Error::input(format!("{}: cannot serialise summary: {e}", path.display())))?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// A run's output folder, marked incomplete until [`RunFolder::finish`].
#[derive(Debug)]
pub struct RunFolder {
    dir: PathBuf,
}

impl RunFolder {
    /// Create `dir` (and parents), write the `INCOMPLETE` marker, remove a stale
    /// `summary.json`.
    pub fn create(dir: impl Into<PathBuf>) -> Result<Self> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir).map_err(|e| Error::Io {
            path: dir.clone(),
            source: e,
        })?;
        write_atomic(
            &dir.join(INCOMPLETE_MARKER),
            b"This run has not finished; its files are not a result.\n",
        )?;
        let summary = dir.join(SUMMARY_FILE);
        match std::fs::remove_file(&summary) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(Error::Io {
                    path: summary,
                    source: e,
                })
            }
        }
        Ok(RunFolder { dir })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// `dir/name`.
    pub fn path(&self, name: impl AsRef<Path>) -> PathBuf {
        self.dir.join(name)
    }

    /// Write `summary.json` with `"complete": true` (last), then remove the marker.
    pub fn finish<T: Serialize + ?Sized>(self, summary: &T) -> Result<PathBuf> {
        let path = self.dir.join(SUMMARY_FILE);
        write_summary(&path, summary, true)?;
        let marker = self.dir.join(INCOMPLETE_MARKER);
        std::fs::remove_file(&marker).map_err(|e| Error::Io {
            path: marker,
            source: e,
        })?;
        Ok(path)
    }

    /// Record a failure: `summary.json` with `"complete": false` and `"error": message`;
    /// the marker stays.
    pub fn fail(self, message: &str) -> Result<PathBuf> {
        let path = self.dir.join(SUMMARY_FILE);
        write_summary(&path, &serde_json::json!({ "error": message }), false)?;
        Ok(path)
    }
}
