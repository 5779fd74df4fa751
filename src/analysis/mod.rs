//! Nonlinear analyses of sampled signals: pure functions, independent of the solver.
//!
//! * [`spectrum`]: one-sided amplitude spectrum on an order axis (1X = running speed), peaks,
//!   cascades for waterfalls.

pub mod spectrum;

pub use spectrum::{
    amplitude_spectrum, cascade, Cascade, Peak, Spectrum, SpectrumAnalyzer, Window,
};
pub mod zero_one;
pub use zero_one::{zero_one_test, ZeroOne};
pub mod poincare;
pub use poincare::{PoincareAnalysis, PoincareOptions};
pub mod floquet;
pub use floquet::{classify_multipliers, Bifurcation, FloquetClassification, FloquetOptions};
