//! Certified reduced-order models against the full model.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test reduce <file>::`.

#[path = "../common/mod.rs"]
mod common;

mod reduce_certificate;
mod reduce_convergence;
mod reduce_direct;
mod reduce_faults;
mod reduce_reproduce;
mod reduce_runup_continue;
