//! Run-ups through resonance: Bode plots, jumps, segments.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test runup <file>::`.

#[path = "../common/mod.rs"]
mod common;

mod runup_bode;
mod runup_jeffcott;
mod runup_jump;
mod runup_phase_unwrap;
mod runup_segments;
mod runup_window;
