//! The rotor model: case file (schema, loading with located messages, overrides), elements,
//! assembly.

mod assembly;
pub mod bearing;
pub mod bearing_table;
pub mod case;
pub mod element;
pub mod equilibrium;
pub mod load;
mod nonlinear;
pub mod nonlinear_bearing;
pub mod overrides;
pub mod plausibility;
pub mod smoothing_spline;
pub mod validate;

pub use assembly::{
    rayleigh_coefficients, LinearSupport, Model, NodeDof, Pedestal, Rayleigh, Support, Unbalance,
};
pub use case::Case;
pub use load::{load_case, load_case_str, CaseSource};
