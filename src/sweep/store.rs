//! The on-disk store of a sweep: a manifest and an append-only log of finished points.
//!
//! # Files
//!
//! * `sweep.json` ([`MANIFEST_FILE`]): the [`Manifest`], pretty JSON, written atomically
//!   **before** any point is logged. It identifies the sweep: case name and a hash of the case
//!   text, the canonical `--param` specs, the number of points and the caller's options that
//!   affect results.
//! * `points.jsonl` ([`POINTS_LOG`]): one line per finished point, in the order they finished
//!   (which depends on scheduling; the final tables are sorted, see [`crate::sweep::report`]):
//!
//!   ```text
//!   {"index":3,"params":{"speed_rpm":3000,"pedestal[0].support.kb1":2e7},"ok":{..},"error":null}
//!   {"index":4,"params":{..},"ok":null,"error":"numerical failure: .."}
//!   ```
//!
//!   `params` are in the order given on the command line; `ok` is the caller's result as
//!   `serde_json` writes it (numbers in shortest round-trip form), `null` for a failed point.
//!   Each line is written with one `write` call under a mutex and `fdatasync`ed before the
//!   worker takes its next point, so lines never interleave and a kill loses only the points in
//!   flight.
//!
//! # Resuming
//!
//! [`Store::open`] with [`OpenMode::Resume`] refuses a store whose manifest differs from the
//! present sweep (the message lists what differs). It reads the log with the exact parser of
//! [`crate::sweep::json`], so resumed results are bit-identical to freshly computed ones. A last
//! line without its `\n`, or a last line that does not parse (a kill or power cut mid-write), is
//! dropped and cut from the file; that point simply runs again. A damaged line anywhere else is
//! an error naming the line. If a point appears twice (a retried failure), the last line wins.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use crate::sweep::json::parse_exact;
use crate::sweep::spec::SweepSpec;

/// Name of the manifest file.
pub const MANIFEST_FILE: &str = "sweep.json";
/// Name of the point log.
pub const POINTS_LOG: &str = "points.jsonl";
/// Version of the store layout, recorded in the manifest.
pub const STORE_FORMAT: u32 = 1;

/// What identifies a sweep. Two runs may share a store exactly when their manifests are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`STORE_FORMAT`].
    pub format: u32,
    /// The case file's name (without its directory), as shown in messages.
    pub case_name: String,
    /// FNV-1a 64-bit hash of the case text, 16 hex digits ([`hash_text`]).
    pub case_hash: String,
    /// The `--param` flags in canonical form ([`SweepSpec::canonical`]).
    pub params: Vec<String>,
    /// Number of points.
    pub points: usize,
    /// The caller's options that affect results (`--set` overrides, node, solver, durations …);
    /// anything JSON. Options that do not change results (thread count, `--quiet`) stay out.
    pub options: Value,
}

impl Manifest {
    /// The manifest of `spec` run on a case named `case_name` with text `case_text`.
    pub fn new(case_name: &str, case_text: &str, spec: &SweepSpec, options: Value) -> Self {
        Manifest {
            format: STORE_FORMAT,
            case_name: case_name.to_string(),
            case_hash: hash_text(case_text),
            params: spec.canonical(),
            points: spec.len(),
            options,
        }
    }

    /// What differs between `self` (the store's) and `now`, one phrase per field.
    pub fn differences(&self, now: &Manifest) -> Vec<String> {
        let mut d = Vec::new();
        if self.format != now.format {
            d.push(format!(
                "store format {} (this version writes {})",
                self.format, now.format
            ));
        }
        if self.case_hash != now.case_hash {
            d.push(format!(
                "case `{}` (hash {}) vs now `{}` (hash {})",
                self.case_name, self.case_hash, now.case_name, now.case_hash
            ));
        }
        if self.params != now.params {
            d.push(format!(
                "--param {} vs now --param {}",
                self.params.join(" --param "),
                now.params.join(" --param ")
            ));
        }
        if self.points != now.points {
            d.push(format!("{} points vs now {}", self.points, now.points));
        }
        if self.options != now.options {
            d.extend(option_differences(&self.options, &now.options));
        }
        d
    }
}

/// The options that differ, one phrase each (`option `revs`: 200 vs now 300`), so that a
/// refused resume names the flag to fix instead of printing two JSON objects.
fn option_differences(old: &Value, now: &Value) -> Vec<String> {
    let (Some(a), Some(b)) = (old.as_object(), now.as_object()) else {
        return vec![format!("options {old} vs now {now}")];
    };
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| {
            let show = |v: Option<&Value>| v.map_or("(absent)".to_string(), |v| v.to_string());
            format!("option `{k}`: {} vs now {}", show(a.get(k)), show(b.get(k)))
        })
        .collect()
}

/// FNV-1a 64-bit hash of `text`, as 16 lowercase hex digits (not cryptographic; it detects a
/// changed case file).
pub fn hash_text(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in text.as_bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The two file names of a store, relative to its folder: [`MANIFEST_FILE`] and [`POINTS_LOG`]
/// by default, `shards/shard-I-of-N.json` and `.jsonl` for a shard
/// ([`crate::sweep::shard::Shard::files`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StoreFiles {
    /// The manifest's file.
    pub manifest: PathBuf,
    /// The point log's file.
    pub log: PathBuf,
}

impl Default for StoreFiles {
    fn default() -> Self {
        StoreFiles {
            manifest: PathBuf::from(MANIFEST_FILE),
            log: PathBuf::from(POINTS_LOG),
        }
    }
}

/// How [`Store::open`] treats an existing store.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OpenMode {
    /// Start a sweep; an existing store with finished points (or another sweep's manifest) is
    /// an error.
    New,
    /// Start a sweep, discarding whatever the folder's store holds.
    Overwrite,
    /// Continue the sweep recorded in the folder (which must match); a folder with no store
    /// starts afresh.
    Resume,
}

/// One line of the log.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub index: usize,
    /// The parameters as recorded (sorted by path: the order of the line is not kept).
    pub params: Vec<(String, f64)>,
    /// The result, for a point that succeeded.
    pub ok: Option<Value>,
    /// The error message, for a point that failed.
    pub error: Option<String>,
}

/// An open sweep store (see the module docs).
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    log_path: PathBuf,
    manifest: Manifest,
    log: Mutex<File>,
    loaded: Vec<Record>,
    dropped_tail: bool,
}

fn io_err(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl Store {
    /// Opens (or creates) the store in `dir` for the sweep described by `manifest`.
    pub fn open(dir: &Path, manifest: &Manifest, mode: OpenMode) -> Result<Store> {
        Store::open_files(dir, &StoreFiles::default(), manifest, mode)
    }

    /// [`Store::open`] with other file names (a shard's store; see [`StoreFiles`]). Stores
    /// with different file names in one folder never touch each other's files.
    pub fn open_files(
        dir: &Path,
        files: &StoreFiles,
        manifest: &Manifest,
        mode: OpenMode,
    ) -> Result<Store> {
        let mpath = dir.join(&files.manifest);
        let lpath = dir.join(&files.log);
        for d in [mpath.parent(), lpath.parent()].into_iter().flatten() {
            std::fs::create_dir_all(d).map_err(|e| io_err(d, e))?;
        }
        let log_len = match std::fs::metadata(&lpath) {
            Ok(m) => m.len(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => 0,
            Err(e) => return Err(io_err(&lpath, e)),
        };
        let old = if mpath.exists() {
            Some(read_manifest(&mpath)?)
        } else {
            None
        };
        let mut loaded = Vec::new();
        let mut dropped_tail = false;
        let fresh = match mode {
            OpenMode::Overwrite => true,
            OpenMode::New => {
                if log_len > 0 {
                    return Err(Error::input(format!(
                        "{} already holds a sweep with finished points; continue it with \
                         --resume, discard it with --overwrite, or choose another folder",
                        dir.display()
                    )));
                }
                if let Some(old) = &old {
                    let d = old.differences(manifest);
                    if !d.is_empty() {
                        return Err(Error::input(format!(
                            "{} holds the manifest of another sweep ({}); discard it with \
                             --overwrite or choose another folder",
                            dir.display(),
                            d.join("; ")
                        )));
                    }
                }
                true
            }
            OpenMode::Resume => match &old {
                None if log_len > 0 => {
                    return Err(Error::input(format!(
                        "{}: cannot resume: {POINTS_LOG} exists but {MANIFEST_FILE} is missing, \
                         so the points cannot be checked; discard them with --overwrite",
                        dir.display()
                    )))
                }
                None => true,
                Some(old) => {
                    let d = old.differences(manifest);
                    if !d.is_empty() {
                        return Err(Error::input(format!(
                            "{}: cannot resume: the store was started for a different sweep: \
                             {}; run the original sweep again, or discard the store with \
                             --overwrite, or choose another folder",
                            dir.display(),
                            d.join("; ")
                        )));
                    }
                    let (records, keep, dropped) = read_log(&lpath)?;
                    if keep < log_len {
                        // Cut the damaged tail so that new lines start on a line of their own.
                        let f = OpenOptions::new()
                            .write(true)
                            .open(&lpath)
                            .map_err(|e| io_err(&lpath, e))?;
                        f.set_len(keep).map_err(|e| io_err(&lpath, e))?;
                        f.sync_all().map_err(|e| io_err(&lpath, e))?;
                    }
                    loaded = records;
                    dropped_tail = dropped;
                    false
                }
            },
        };
        if fresh {
            // The old log goes first: a kill between the two steps must not leave old points
            // under a new manifest.
            File::create(&lpath)
                .and_then(|f| f.sync_all())
                .map_err(|e| io_err(&lpath, e))?;
            let mut text = serde_json::to_string_pretty(manifest)
                .map_err(|e| Error::input(format!("{}: {e}", mpath.display())))?;
            text.push('\n');
            write_atomic(&mpath, text.as_bytes())?;
        }
        let log = OpenOptions::new()
            .append(true)
            .create(true)
            .open(&lpath)
            .map_err(|e| io_err(&lpath, e))?;
        #[cfg(unix)]
        if let Some(Ok(d)) = lpath.parent().map(File::open) {
            let _ = d.sync_all();
        }
        Ok(Store {
            dir: dir.to_path_buf(),
            log_path: lpath,
            manifest: manifest.clone(),
            log: Mutex::new(log),
            loaded,
            dropped_tail,
        })
    }

    /// The store's folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The manifest.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The records read when resuming (empty for a new store), in file order.
    pub fn loaded(&self) -> &[Record] {
        &self.loaded
    }

    /// True if resuming dropped a truncated or damaged last line.
    pub fn dropped_tail(&self) -> bool {
        self.dropped_tail
    }

    /// Appends one finished point: `line` must be one JSON object without a line break (see
    /// [`log_line`]). Written with one call, then `fdatasync`ed; safe to call from many threads.
    pub fn append_line(&self, line: &str) -> Result<()> {
        debug_assert!(!line.contains('\n'));
        let path = &self.log_path;
        let mut buf = String::with_capacity(line.len() + 1);
        buf.push_str(line);
        buf.push('\n');
        let mut f = self.log.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(buf.as_bytes())
            .and_then(|()| f.sync_data())
            .map_err(|e| io_err(path, e))
    }
}

/// The log line of one point: `ok_json` is the result's JSON text (compact), or `None` with an
/// `error` message.
pub fn log_line(
    index: usize,
    params: &[(String, f64)],
    ok_json: Option<&str>,
    error: Option<&str>,
) -> String {
    let params = serde_json::to_string(&crate::sweep::report::OrderedParams(params))
        .expect("finite numbers serialise");
    let error = serde_json::to_string(&error).expect("strings serialise");
    format!(
        "{{\"index\":{index},\"params\":{params},\"ok\":{},\"error\":{error}}}",
        ok_json.unwrap_or("null")
    )
}

/// Reads a manifest file (exact numbers; a file that is not a manifest is an input error).
pub fn read_manifest(path: &Path) -> Result<Manifest> {
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let v = parse_exact(&text)
        .map_err(|e| Error::input(format!("{}: not a sweep manifest: {e}", path.display())))?;
    serde_json::from_value(v)
        .map_err(|e| Error::input(format!("{}: not a sweep manifest: {e}", path.display())))
}

/// Reads a point log without changing it: the records in file order, the length of the good
/// prefix, and whether a truncated or damaged last line was left out. A missing file is an
/// empty log; a damaged line before the last is an error naming the line.
pub fn read_log(path: &Path) -> Result<(Vec<Record>, u64, bool)> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((Vec::new(), 0, false)),
        Err(e) => return Err(io_err(path, e)),
    };
    // Complete lines end in '\n'; anything after the last one was cut by a kill.
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let mut dropped = complete < bytes.len();
    let mut records = Vec::new();
    let mut keep = 0u64;
    let mut offset = 0usize;
    let lines: Vec<&[u8]> = bytes[..complete].split_inclusive(|&b| b == b'\n').collect();
    for (n, raw) in lines.iter().enumerate() {
        let is_last = n + 1 == lines.len();
        let parsed = std::str::from_utf8(raw)
            .map_err(|_| "not UTF-8".to_string())
            .and_then(|s| {
                if s.trim().is_empty() {
                    Ok(None)
                } else {
                    parse_record(s).map(Some)
                }
            });
        match parsed {
            Ok(r) => {
                records.extend(r);
                offset += raw.len();
                keep = offset as u64;
            }
            Err(_) if is_last => {
                dropped = true;
                break;
            }
            Err(e) => {
                return Err(Error::input(format!(
                    "{}:{}: damaged line ({e}); delete that line to resume (its point will run \
                     again)",
                    path.display(),
                    n + 1
                )))
            }
        }
    }
    Ok((records, keep, dropped))
}

fn parse_record(line: &str) -> std::result::Result<Record, String> {
    let v = parse_exact(line)?;
    let obj = v.as_object().ok_or("not a JSON object")?;
    let index = obj
        .get("index")
        .and_then(Value::as_u64)
        .ok_or("no `index`")? as usize;
    let params = obj
        .get("params")
        .and_then(Value::as_object)
        .ok_or("no `params`")?
        .iter()
        .map(|(k, v)| {
            v.as_f64()
                .map(|x| (k.clone(), x))
                .ok_or_else(|| format!("parameter `{k}` is not a number"))
        })
        .collect::<std::result::Result<Vec<_>, String>>()?;
    let ok = match obj.get("ok") {
        None | Some(Value::Null) => None,
        Some(v) => Some(v.clone()),
    };
    let error = match obj.get("error") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err("`error` is not a string".into()),
    };
    if ok.is_none() == error.is_none() {
        return Err("a line needs exactly one of `ok` and `error`".into());
    }
    Ok(Record {
        index,
        params,
        ok,
        error,
    })
}
