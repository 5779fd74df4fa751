//! The rotor model: case file, elements, assembly.

mod assembly;
pub mod load;
pub mod case;
pub mod element;

pub use assembly::{
    rayleigh_coefficients, LinearSupport, Model, NodeDof, Pedestal, Rayleigh, Support, Unbalance,
};
pub use case::Case;
