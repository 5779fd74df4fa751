//! # rotorfault
//!
//! Nonlinear rotordynamics with faults. Data flows one way:
//! case file ([`model::case`]) → FE model ([`model::Model`]) → linear analyses ([`linear`]) or
//! piecewise-linear time integration ([`solve`]) → nonlinear analyses ([`analysis`]) → figures
//! ([`plot`]) and files ([`io`]). The command-line tool ([`cli`]) is a thin layer over these.
//!
//! Conventions (used everywhere, see `docs/theory.md`):
//! * x along the shaft, **y vertical positive up**, z horizontal; spin Ω about +x, turning y
//!   toward z, so forward whirl runs y → z.
//! * Per shaft node 4 DOF `[y, z, θy, θz]`; slopes `dy/dx = θz`, `dz/dx = −θy`.
//! * SI units throughout the library; r/min only at the command line and in file names.

pub mod analysis;
pub mod atlas;
pub mod cli;
pub mod error;
pub mod fault;
pub mod figures;
pub mod fit;
pub mod io;
pub mod linalg;
pub mod linear;
pub mod model;
pub mod plot;
pub mod reproduce;
pub mod run;
pub mod runup;
pub mod solve;
pub mod sweep;

pub use error::{Error, Result};

/// Make dense linear algebra sequential, so that results are bit-identical whatever the number of
/// threads: faer otherwise splits products and factorisations over its pool, and the
/// floating-point sums then depend on the split. rotorfault parallelises over independent runs
/// (speeds, sweep points) instead. Called by the binary at start; library users who need
/// reproducible numbers should call it too.
pub fn deterministic() {
    faer::set_global_parallelism(faer::Par::Seq);
}
