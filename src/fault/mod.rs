//! Fault laws: piecewise-affine connections that switch on a linear functional of the
//! displacement (the pedestal looseness of Ma et al. 2013 now; a bearing clearance or a rub with
//! a gap later is a new constructor here, not a new solver).

mod force;
mod law;
mod looseness;

pub use force::{ForceElement, ForceInput, ForceOutput};
pub use looseness::SwitchingElement;

pub use law::{Functional, Looseness, LoosenessModel, Regime, SwitchingLaw};
