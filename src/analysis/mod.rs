//! Nonlinear analyses of sampled signals: pure functions, independent of the solver.
//!
//! * [`spectrum`]: one-sided amplitude spectrum on an order axis (1X = running speed), peaks,
//!   cascades for waterfalls.
//! * [`poincare`]: distinct points, period, drift and closed-curve tests of a once-per-revolution
//!   sequence.
//! * [`zero_one`]: the 0–1 test for chaos (Gottwald & Melbourne).
//! * [`floquet`]: stability and bifurcation type from Floquet multipliers.
//! * [`verdict`]: P`n` / quasi-periodic / chaotic / transient / undetermined from all of the
//!   above, with the reason.

pub mod floquet;
pub mod poincare;
pub mod spectrum;
pub mod verdict;
pub mod zero_one;

pub use floquet::{classify_multipliers, Bifurcation, FloquetClassification, FloquetOptions};
pub use poincare::{PoincareAnalysis, PoincareOptions};
pub use spectrum::{
    amplitude_spectrum, cascade, Cascade, Peak, Spectrum, SpectrumAnalyzer, Window,
};
pub use verdict::{
    classify, Classification, Evidence, FloquetEvidence, Lyapunov, SpectralEvidence, Verdict,
};
pub use zero_one::{zero_one_test, ZeroOne};
