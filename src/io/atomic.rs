//! Atomic file writes: temporary file in the same folder, `fsync`, rename.
//!
//! The temporary file lives in the destination's folder (a rename is only atomic within one
//! file system) and keeps the destination's extension at the end of its name, so that writers
//! that pick the format from the extension (the PNG encoder) still work on it. Its name starts
//! with a dot and carries the process id and a counter, so concurrent writers never collide.

use crate::error::{Error, Result};
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn io_err(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A fresh temporary path beside `path`: `.<stem>.tmp<pid>-<n>.<ext>` in the same folder.
pub fn temp_path_for(path: &Path) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let pid = std::process::id();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let name = match path.extension() {
        Some(ext) => format!(".{stem}.tmp{pid}-{n}.{}", ext.to_string_lossy()),
        None => format!(".{stem}.tmp{pid}-{n}"),
    };
    path.with_file_name(name)
}

/// Flush `tmp` to disk and rename it to `dest` (then flush the folder entry, where the platform
/// allows it). On failure the temporary file is removed.
pub fn commit_temp(tmp: &Path, dest: &Path) -> Result<()> {
    let res = (|| {
        File::open(tmp)
            .and_then(|f| f.sync_all())
            .map_err(|e| io_err(tmp, e))?;
        fs::rename(tmp, dest).map_err(|e| io_err(dest, e))?;
        #[cfg(unix)]
        if let Some(dir) = dest.parent() {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            // Best effort: some file systems refuse fsync on folders.
            if let Ok(d) = File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    })();
    if res.is_err() {
        let _ = fs::remove_file(tmp);
    }
    res
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Write to `path` atomically through a buffered writer given to `fill`.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() && !dir.is_dir() {
            return Err(io_err(
                path,
                std::io::Error::new(std::io::ErrorKind::NotFound, "folder does not exist"),
            ));
        }
    }
    let tmp = temp_path_for(path);
    let res = (|| {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.flush()?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    })();
    if let Err(e) = res {
        let _ = fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        io_err(path, e)
    })?;
    #[cfg(unix)]
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}
