//! Parameter sweeps: parallel, resumable, deterministic.
//!
//! A sweep is built from `--param` specs ([`spec`]), which span a list of [`Point`]s.

pub mod json;
pub mod spec;

pub use spec::{Axis, ParamSpec, Point, SweepSpec, Values};
