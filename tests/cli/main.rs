//! The command line as a user runs it: simulate, sweep, continue, runup, analyze, atlas, fit.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test cli <file>::`.

#[path = "../common/mod.rs"]
mod common;

mod cli;
mod cli_analyze;
mod cli_atlas;
mod cli_continue_rub;
mod cli_first_hour;
mod cli_nan_audit;
mod cli_runup;
mod fit_cli;
mod fit_recover;
mod sweep_engine;
mod sweep_json;
mod sweep_shard;
mod sweep_spec;
