//! What a result was made from, recorded in every `summary.json` so that it can be traced and
//! rerun: the command line, the program version, the threads, and the case (name, path, hash
//! of the file's text, the `--set` overrides).
//!
//! One process runs one command, so the record is process-wide: `main` starts it, the command
//! adds the case when it loads one, and [`super::output::OutDir::finish`] writes it.

use serde_json::{json, Value};
use std::path::Path;
use std::sync::Mutex;

struct Record {
    command_line: Vec<String>,
    case: Option<Value>,
    threads: Option<usize>,
}

static RECORD: Mutex<Option<Record>> = Mutex::new(None);

fn with<R>(f: impl FnOnce(&mut Option<Record>) -> R) -> R {
    let mut guard = RECORD.lock().unwrap_or_else(|e| e.into_inner());
    f(&mut guard)
}

/// Start the record with this process's command line.
pub fn start() {
    let command_line = std::env::args().collect();
    with(|r| {
        *r = Some(Record {
            command_line,
            case: None,
            threads: None,
        })
    });
}

/// Record the case a command runs: its path, its text (hashed) and the `--set` overrides.
pub fn case(path: &Path, text: &str, name: Option<&str>, overrides: &[String]) {
    let entry = json!({
        "name": name,
        "path": path.display().to_string(),
        "fnv1a64": crate::sweep::store::hash_text(text),
        "overrides": overrides,
    });
    with(|r| {
        if let Some(r) = r {
            r.case = Some(entry);
        }
    });
}

/// Record the worker threads a command ran with (default: rayon's global pool).
pub fn threads(n: usize) {
    with(|r| {
        if let Some(r) = r {
            r.threads = Some(n);
        }
    });
}

/// The record as JSON, or `None` outside the binary (library users write their own).
pub fn to_json() -> Option<Value> {
    with(|r| {
        r.as_ref().map(|r| {
            json!({
                "command_line": r.command_line,
                "version": env!("CARGO_PKG_VERSION"),
                "threads": r.threads.unwrap_or_else(rayon::current_num_threads),
                "cores": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
                "case": r.case,
            })
        })
    })
}
