//! Poincaré maps, spectra, verdicts, the 0-1 test, Floquet multipliers, shooting and continuation.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test analysis <file>::`.

#[path = "../common/mod.rs"]
mod common;
#[path = "../rub/mod.rs"]
mod rub;

mod analysis_floquet;
mod analysis_poincare;
mod analysis_spectrum;
mod analysis_verdict;
mod analysis_zero_one;
mod continuation_fold;
mod continue_loose_implicit;
mod continue_smooth;
mod order_tracking_fractional;
mod runup_period_detector;
mod shooting_floquet_lyapunov;
mod shooting_linear;
mod shooting_period_doubling;
