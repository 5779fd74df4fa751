//! Time integration of piecewise-affine systems.

pub mod system;

pub use system::PiecewiseSystem;
