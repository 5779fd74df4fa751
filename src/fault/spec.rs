//! The `[[fault]]` entries of a case file: one tagged table per fault, its keys set by `type`
//! (schema in `docs/case-file.md`). The model turns each entry into a [`super::ForceElement`]
//! ([`crate::model::Model::faults`]); the engines see only the element.

use serde::{Deserialize, Serialize};

use super::{crack, misalignment, rub};
use crate::model::overrides::KeyPath;
use crate::model::validate::schema::Tagged;

/// The problems of one entry: where (a key path) and what.
pub type Problems = Vec<(KeyPath, String)>;

/// `v > 0` or a problem at `path`.
pub(crate) fn positive(out: &mut Problems, path: KeyPath, v: f64) {
    if v.is_nan() || v <= 0.0 {
        out.push((path, format!("must be positive, got {v}")));
    }
}

/// `v ≥ 0` or a problem at `path`.
pub(crate) fn non_negative(out: &mut Problems, path: KeyPath, v: f64) {
    if v.is_nan() || v < 0.0 {
        out.push((path, format!("must be non-negative, got {v}")));
    }
}

/// `1 ≤ i ≤ n` (when `n` is known) or a problem at `path`; `what` names the range.
pub(crate) fn in_range(out: &mut Problems, path: KeyPath, i: usize, n: Option<usize>, what: &str) {
    if let Some(n) = n {
        if i < 1 || i > n {
            out.push((
                path,
                format!("{what} {i} is out of range: {what}s are 1..={n} (1-based)"),
            ));
        }
    }
}

/// One `[[fault]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum FaultSpec {
    /// Rub-impact on a stator at a node ([`rub::RubSpec`]).
    Rub(rub::RubSpec),
    /// Breathing crack on a shaft element ([`crack::CrackSpec`]).
    Crack(crack::CrackSpec),
    /// Flexible-coupling misalignment at a node ([`misalignment::MisalignmentSpec`]).
    Misalignment(misalignment::MisalignmentSpec),
}

impl FaultSpec {
    /// The `type` of the entry as written in the file.
    pub fn type_name(&self) -> &'static str {
        match self {
            FaultSpec::Rub(_) => "rub",
            FaultSpec::Crack(_) => "crack",
            FaultSpec::Misalignment(_) => "misalignment",
        }
    }

    /// The physics problems of the entry at `p` (signs, ranges), given the number of shaft
    /// nodes and elements when the shaft itself is valid.
    pub fn check(&self, p: &KeyPath, nodes: Option<usize>, elements: Option<usize>) -> Problems {
        match self {
            FaultSpec::Rub(r) => r.check(p, nodes),
            FaultSpec::Crack(c) => c.check(p, elements),
            FaultSpec::Misalignment(m) => m.check(p, nodes),
        }
    }
}

/// The keys of `[[fault]]`, by `type`.
pub static FAULT_SCHEMA: Tagged = Tagged {
    tag: "type",
    default: None,
    variants: &[
        ("rub", rub::SCHEMA),
        ("crack", crack::SCHEMA),
        ("misalignment", misalignment::SCHEMA),
    ],
};
