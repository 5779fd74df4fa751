//! The fault catalogue: bearing clearance, short oil-film bearing, crack, misalignment, rub.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test faults <file>::`.

#[path = "../common/mod.rs"]
mod common;
#[path = "../rub/mod.rs"]
mod rub;

mod bearing_clearance;
mod bearing_short;
mod crack_compliance;
mod crack_element;
mod crack_jeffcott;
mod misalignment_coupling;
mod rub_case;
mod rub_element;
mod rub_jeffcott;
mod rub_ring_figure;
mod rub_stator;
mod rub_sweep;
mod short_whirl_onset;
