//! Reproductions of published studies on the shipped cases. `ma2013`: every study of Ma, Huang,
//! Zhang & Niu (2013) on the reconstructed rig `cases/ma2013.toml`.

pub mod ma2013;
