//! Nonlinear analyses of sampled signals: pure functions, independent of the solver.
//!
//! * [`spectrum`]: one-sided amplitude spectrum on an order axis (1X = running speed), peaks,
//!   cascades for waterfalls.
//! * [`poincare`]: distinct points, period, drift and closed-curve tests of a once-per-revolution
//!   sequence.
//! * [`zero_one`]: the 0–1 test for chaos (Gottwald & Melbourne).
//! * [`shooting`]: periodic orbits by Newton shooting on the exact monodromy matrix, with
//!   their Floquet multipliers.
//! * [`continuation`]: a branch of periodic orbits over a parameter by pseudo-arclength (through
//!   folds) or natural-parameter continuation, its stable and unstable parts and located
//!   bifurcations.
//! * [`floquet`]: stability and bifurcation type from Floquet multipliers.
//! * [`signatures`]: harmonic amplitudes and phases by order, forward/backward full spectrum,
//!   orbit shape (ellipticity, precession, loops), sub-/super-harmonic ratios, DC shift.
//! * [`resample`], [`measured`]: a measured record at equal shaft angles (constant speed or a
//!   keyphasor), and every analysis above applied to it.
//! * [`order_fraction`]: orders as written (`1/3`, `0.3333`), resolved to fractions `p/q`.
//! * [`runup_period`]: the period of a run-up's motion revolution by revolution, and the
//!   order-tracking window it calls for.
//! * [`verdict`]: P`n` / quasi-periodic / chaotic / transient / undetermined from all of the
//!   above, with the reason.

pub mod continuation;
pub mod floquet;
pub mod measured;
pub mod order_fraction;
pub mod order_tracking;
pub mod poincare;
pub mod resample;
pub mod runup_period;
pub mod runup_waterfall;
pub mod shooting;
pub mod signatures;
pub mod spectrum;
pub mod verdict;
pub mod zero_one;

pub use continuation::{
    continue_branch, continue_branch_with, continue_periodic, Branch, BranchBifurcation,
    BranchPiece, BranchPoint, BranchSegment, ContinuationMethod, ContinuationOptions, StopReason,
};
pub use floquet::{classify_multipliers, Bifurcation, FloquetClassification, FloquetOptions};
pub use poincare::{PoincareAnalysis, PoincareOptions};
pub use shooting::{shoot, PeriodicSystem, Shooter, Shooting, ShootingFailure, ShootingOptions};
pub use spectrum::{
    amplitude_spectra, amplitude_spectrum, cascade, Cascade, Peak, Spectrum, SpectrumAnalyzer,
    Window,
};
pub use verdict::{
    classify, Classification, Evidence, FloquetEvidence, Lyapunov, SpectralEvidence, Verdict,
};
pub use zero_one::{zero_one_test, zero_one_test_scaled, ZeroOne};
