//! The rotor model: case file, elements, assembly.

pub mod case;
