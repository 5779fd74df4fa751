//! The case file, the finite element model and the linear analyses.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test model <file>::`.

#[path = "../common/mod.rs"]
mod common;

mod bad_inputs;
mod case_load;
mod case_proptest;
mod case_schema;
mod fault_plumbing;
mod linear_analytic;
mod linear_properties;
mod linear_truncation;
mod matrices_energy;
mod ross_bearing_table;
mod ross_import;
mod seed_rig;
