//! The rotor model: case file, elements, assembly.

pub mod case;
pub mod load;
pub mod overrides;
pub mod validate;
