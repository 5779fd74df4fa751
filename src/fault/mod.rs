//! Faults as force elements behind one contract ([`ForceElement`]): the piecewise-affine
//! switching laws (the pedestal looseness of Ma et al. 2013, [`SwitchingLaw`]) and the
//! `[[fault]]` entries of a case ([`FaultSpec`]: rub, crack, misalignment), one file each. A new
//! fault is a new file here and an arm in [`crate::model::Model`]'s fault builder, not a new
//! solver.

pub mod bearing_clearance;
pub mod bearing_short;
pub mod crack;
mod dual;
mod force;
pub mod journal;
mod law;
mod looseness;
pub mod misalignment;
pub mod rub;
mod spec;

pub use bearing_clearance::ClearanceBearing;
pub use bearing_short::ShortBearing;
pub use force::{ClearanceCircle, ForceElement, ForceInput, ForceOutput};
pub use looseness::SwitchingElement;
pub use rub::RubElement;
pub use spec::{FaultSpec, Problems, FAULT_SCHEMA};

pub use law::{Functional, Looseness, LoosenessModel, Regime, SwitchingLaw};
