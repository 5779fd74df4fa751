//! Parameter sweeps: parallel, resumable, deterministic.
//!
//! A sweep is built from `--param` specs ([`spec`]), which span a list of [`Point`]s. The
//! engine ([`engine::run_sweep`]) computes the unfinished points in parallel with a caller's
//! closure, logging each one to a [`Store`] ([`store`]) as soon as it finishes, and returns
//! the results sorted by point index. [`report`] writes `points.json` and the CSV table.
//! [`shard`] splits a sweep into N interleaved shards run apart (a Slurm array job, scripts
//! from [`slurm`]) and merges their stores into the outcome of the unsharded sweep.
//! Nothing here knows about rotors.
//!
//! ```no_run
//! use rotorfault::sweep::{run_sweep, Manifest, OpenMode, Store, SweepOptions, SweepSpec};
//! # #[derive(serde::Serialize, serde::Deserialize)] struct R { y: f64 }
//! let spec = SweepSpec::parse(&["speed_rpm=1000:9000:81"])?;
//! let points = spec.points();
//! let manifest = Manifest::new("rig.toml", "case text", &spec, serde_json::json!({}));
//! let mut store = Store::open("out/sweep".as_ref(), &manifest, OpenMode::Resume)?;
//! let outcome = run_sweep(&points, &mut store, &SweepOptions::default(), |p| {
//!     Ok(R { y: p.params[0].1.sqrt() })
//! })?;
//! rotorfault::sweep::report::write_points_json("out/sweep/points.json".as_ref(), &outcome)?;
//! # Ok::<(), rotorfault::Error>(())
//! ```
//!
//! # A kill test at the command line (for the CLI integrator)
//!
//! The engine is tested in-process (cancellation flag, truncated logs). The end-to-end test
//! belongs with the binary: start `rotorfault sweep CASE --param .. --out DIR` with
//! `std::process::Command` on a sweep whose points take a noticeable time, poll
//! `DIR/points.jsonl` until it has a few lines, `child.kill()` (SIGKILL: no clean-up runs), then
//! run the same command with `--resume` and check that (1) it exits 0, (2) the lines present
//! before the kill were not recomputed (their count is the outcome's `resumed`, or compare the
//! log's first lines, which are never rewritten), and (3) `DIR/points.json` is byte-identical to
//! the one of an uninterrupted run in another folder. Also: the same `--resume` with a changed
//! `--param` or `--set` must exit 2 with the "cannot resume" message.

pub mod engine;
pub mod json;
pub mod report;
pub mod shard;
pub mod slurm;
pub mod spec;
pub mod store;

pub use engine::{
    is_cancelled, run_sweep, FailedPoint, PointResult, SweepOptions, SweepOutcome, CANCELLED,
};
pub use shard::{merge, Shard};
pub use spec::{Axis, ParamSpec, Point, SweepSpec, Values};
pub use store::{Manifest, OpenMode, Store, StoreFiles, MANIFEST_FILE, POINTS_LOG};
