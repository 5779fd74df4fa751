//! Files and figures: CSV, NPZ, HTML, summaries, plots.
//!
//! One test binary per area (each `tests/<area>/*.rs` a module): one link instead of one
//! per file, and the area's tests run in parallel. Run one file's tests with
//! `cargo test --release --test output <file>::`.

#[path = "../common/mod.rs"]
mod common;

mod figure_ranges;
mod figures_layout;
mod io_csv;
mod io_html;
mod io_npz;
mod io_summary;
mod plot_figures;
