//! The sweep engine: runs the unfinished points of a sweep in parallel, logging each one as it
//! finishes, and returns the results in point order.
//!
//! The engine knows nothing of rotors: the work of one point is a closure
//! `Fn(&Point) -> Result<T>`. Guarantees:
//!
//! * **Parallel** over the current rayon pool (the global pool, or the one the caller runs
//!   [`run_sweep`] inside with `ThreadPool::install`), one point per task.
//! * **Deterministic**: the outcome is sorted by point index, and every result, fresh or
//!   resumed, is the value decoded from its logged JSON, so it is bit-identical whatever the
//!   thread count, the scheduling or the number of interruptions.
//! * **Resumable**: each finished point is appended to the [`Store`] and synced to disk before
//!   the worker takes another, so a kill loses at most the points in flight.
//! * **A failing point never stops the sweep**: an `Err` or a panic of the closure becomes a
//!   failed point with its message. Only a store write error stops it (the points not yet
//!   logged are lost, the others are on disk), as does cancellation.
//!
//! The result type `T` must serialise to a JSON object (a struct), the fields of which become
//! the fields of the point in `points.json`. JSON has no NaN or infinity: `serde_json` writes
//! them as `null`, which a plain `f64` field cannot read back, so such a result is recorded as
//! a failed point saying so; use `Option<f64>` for quantities that may be undefined.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::sweep::shard::Shard;
use crate::sweep::spec::Point;
use crate::sweep::store::{log_line, Record, Store};

/// Options of [`run_sweep`]. None of them changes the results.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Hide the progress bar. Default `false` (the bar is shown on stderr when stderr is a
    /// terminal, and never otherwise).
    pub quiet: bool,
    /// Run again the points the store records as failed. Default `false` (a failed point is
    /// finished: the same inputs fail the same way).
    pub retry_failed: bool,
    /// Cancellation flag. Default `None`. When it becomes `true`, workers take no new point;
    /// points in flight finish and are logged; then [`run_sweep`] returns the cancellation
    /// error ([`is_cancelled`]) unless every point had finished anyway.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Run only the points of this shard ([`Shard::owns`]); the outcome then holds those alone.
    /// Default `None` (every point). The store must hold no point of another shard.
    pub shard: Option<Shard>,
}

/// A point that succeeded.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult<T> {
    pub point: Point,
    pub value: T,
}

/// A point that failed, with the error message.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedPoint {
    pub point: Point,
    pub error: String,
}

/// What a finished sweep produced, sorted by point index.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome<T> {
    /// The points that succeeded.
    pub points: Vec<PointResult<T>>,
    /// The points that failed.
    pub failed: Vec<FailedPoint>,
    /// How many of these were read from the store rather than computed by this call (depends
    /// on the run's history; keep it out of result files).
    pub resumed: usize,
}

/// The message of a cancelled sweep (an [`Error::Io`] of kind `Interrupted` on the store's
/// folder; exit code 1).
pub const CANCELLED: &str = "sweep cancelled";

/// True if `e` is the cancellation error of [`run_sweep`].
pub fn is_cancelled(e: &Error) -> bool {
    matches!(e, Error::Io { source, .. } if source.kind() == std::io::ErrorKind::Interrupted
        && source.to_string().starts_with(CANCELLED))
}

/// A finished point, as the engine holds it before sorting.
pub(crate) enum Done<T> {
    Ok(T),
    Failed(String),
}

/// Runs the sweep over `points` (which must be [`crate::sweep::SweepSpec::points`] of the
/// sweep the store's manifest describes: `points[k].index == k`), skipping the points the store
/// already holds, with `f` computing one point. See the module docs.
pub fn run_sweep<T, F>(
    points: &[Point],
    store: &mut Store,
    opts: &SweepOptions,
    f: F,
) -> Result<SweepOutcome<T>>
where
    T: Serialize + DeserializeOwned + Send,
    F: Fn(&Point) -> Result<T> + Sync,
{
    let dir = store.dir().display().to_string();
    if points.len() != store.manifest().points {
        return Err(Error::input(format!(
            "{dir}: the store's manifest has {} points, the sweep {}",
            store.manifest().points,
            points.len()
        )));
    }
    if let Some((k, _)) = points.iter().enumerate().find(|(k, p)| p.index != *k) {
        return Err(Error::input(format!(
            "sweep points out of order: entry {k} has index {}",
            points[k].index
        )));
    }

    let owned = |index: usize| opts.shard.is_none_or(|s| s.owns(index));
    // What the store already holds (last line wins).
    let mut done: Vec<Option<Done<T>>> = (0..points.len()).map(|_| None).collect();
    for r in store.loaded() {
        if !owned(r.index) {
            let s = opts.shard.expect("only a shard owns fewer than all points");
            return Err(Error::input(format!(
                "{dir}: the log of {} holds point {}, which belongs to {}; the store is not \
                 this shard's",
                s.name(),
                r.index,
                Shard::new(s.owner(r.index), s.count)?.name()
            )));
        }
        let p = points.get(r.index).ok_or_else(|| {
            Error::input(format!(
                "{dir}: the store holds point {} but the sweep has {} points",
                r.index,
                points.len()
            ))
        })?;
        if !same_params(&p.params, &r.params) {
            return Err(Error::input(format!(
                "{dir}: point {} is recorded with parameters {:?}, the sweep has {:?}; the \
                 store is inconsistent with its manifest",
                r.index, r.params, p.params
            )));
        }
        done[r.index] = decode_record(r);
    }
    if opts.retry_failed {
        for d in done.iter_mut() {
            if matches!(d, Some(Done::Failed(_))) {
                *d = None;
            }
        }
    }
    let resumed = done.iter().filter(|d| d.is_some()).count();
    let todo: Vec<&Point> = points
        .iter()
        .filter(|p| owned(p.index) && done[p.index].is_none())
        .collect();
    let total = points.iter().filter(|p| owned(p.index)).count();

    let bar = progress_bar(total, resumed, opts.quiet);
    let failed_count = std::sync::atomic::AtomicUsize::new(
        done.iter()
            .filter(|d| matches!(d, Some(Done::Failed(_))))
            .count(),
    );
    if failed_count.load(Ordering::Relaxed) > 0 {
        bar.set_message(format!("({} failed)", failed_count.load(Ordering::Relaxed)));
    }
    let stop = AtomicBool::new(false);
    let write_error: Mutex<Option<Error>> = Mutex::new(None);
    let cancelled = || {
        opts.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::SeqCst))
    };

    let store_ref: &Store = store;
    let fresh: Vec<Option<(usize, Done<T>)>> = todo
        .par_iter()
        .with_max_len(1)
        .map(|p| {
            if stop.load(Ordering::SeqCst) || cancelled() {
                return None;
            }
            let outcome = match catch_unwind(AssertUnwindSafe(|| f(p))) {
                Ok(Ok(t)) => encode(&t),
                Ok(Err(e)) => Err(e.to_string()),
                Err(panic) => Err(format!("panicked: {}", panic_message(&*panic))),
            };
            let line = match &outcome {
                Ok((text, _)) => log_line(p.index, &p.params, Some(text), None),
                Err(msg) => log_line(p.index, &p.params, None, Some(msg)),
            };
            if let Err(e) = store_ref.append_line(&line) {
                stop.store(true, Ordering::SeqCst);
                write_error
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(e);
                return None;
            }
            if outcome.is_err() {
                let n = failed_count.fetch_add(1, Ordering::Relaxed) + 1;
                bar.set_message(format!("({n} failed)"));
            }
            bar.inc(1);
            Some((
                p.index,
                match outcome {
                    Ok((_, t)) => Done::Ok(t),
                    Err(m) => Done::Failed(m),
                },
            ))
        })
        .collect();

    if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        bar.abandon();
        return Err(e);
    }
    for (index, d) in fresh.into_iter().flatten() {
        done[index] = Some(d);
    }
    let missing = done
        .iter()
        .enumerate()
        .filter(|(k, d)| owned(*k) && d.is_none())
        .count();
    if missing > 0 {
        bar.abandon();
        return Err(Error::Io {
            path: store.dir().to_path_buf(),
            source: std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                format!(
                    "{CANCELLED}: {} of {} points are stored; resume to finish the other {missing}",
                    total - missing,
                    total
                ),
            ),
        });
    }
    bar.finish();

    let mut out = SweepOutcome {
        points: Vec::new(),
        failed: Vec::new(),
        resumed,
    };
    for (p, d) in points.iter().zip(done).filter(|(p, _)| owned(p.index)) {
        match d.expect("every point is done") {
            Done::Ok(value) => out.points.push(PointResult {
                point: p.clone(),
                value,
            }),
            Done::Failed(error) => out.failed.push(FailedPoint {
                point: p.clone(),
                error,
            }),
        }
    }
    Ok(out)
}

/// The result as logged (compact JSON) and as decoded back from that JSON, or the reason it
/// cannot be stored.
fn encode<T: Serialize + DeserializeOwned>(t: &T) -> std::result::Result<(String, T), String> {
    let v = serde_json::to_value(t).map_err(|e| format!("the result cannot be stored: {e}"))?;
    if !v.is_object() {
        return Err(format!(
            "the result cannot be stored: it must be a JSON object (a struct), got {v}"
        ));
    }
    let back: T = serde_json::from_value(v.clone()).map_err(|e| {
        format!(
            "the result cannot be stored: it does not read back from its JSON ({e}); a NaN or \
             infinite number is written as null (use Option<f64> for it)"
        )
    })?;
    let text =
        serde_json::to_string(&v).map_err(|e| format!("the result cannot be stored: {e}"))?;
    Ok((text, back))
}

/// A logged record as a finished point; `None` (run it again) if its result no longer decodes
/// into `T` (the result type changed since it was logged).
pub(crate) fn decode_record<T: DeserializeOwned>(r: &Record) -> Option<Done<T>> {
    match (&r.ok, &r.error) {
        (Some(v), _) => serde_json::from_value::<T>(v.clone()).ok().map(Done::Ok),
        (None, Some(e)) => Some(Done::Failed(e.clone())),
        (None, None) => None,
    }
}

pub(crate) fn same_params(point: &[(String, f64)], recorded: &[(String, f64)]) -> bool {
    point.len() == recorded.len()
        && point.iter().all(|(k, v)| {
            recorded
                .iter()
                .any(|(rk, rv)| rk == k && rv.to_bits() == v.to_bits())
        })
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".into()
    }
}

fn progress_bar(total: usize, done: usize, quiet: bool) -> ProgressBar {
    use std::io::IsTerminal;
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(total as u64), target);
    if let Ok(style) = ProgressStyle::with_template(
        "sweep [{bar:30}] {pos}/{len} points, {elapsed} elapsed, ETA {eta} {msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_position(done as u64);
    // The ETA counts only points computed by this run.
    bar.reset_eta();
    bar
}
