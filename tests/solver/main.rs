//! The time integrators: exact event-driven propagator (switching, grazing, sliding, tangent dynamics), Newmark and the implicit integrator.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test solver <file>::`.

#[path = "../common/mod.rs"]
mod common;

mod implicit_band;
mod implicit_tangent;
mod implicit_vs_exact;
mod looseness_law;
mod run_seed_rig;
mod sliding_tangent;
mod sliding_two;
mod solver_exact;
mod solver_newmark;
mod solver_seed_rig;
mod solver_tangent;
mod switching_linear_limit;
mod switching_saltation;
mod switching_sliding;
mod switching_sweep;
mod transient_stride;
