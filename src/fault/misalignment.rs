//! Misalignment of a flexible coupling at one node (`[[fault]] type = "misalignment"`).

use serde::{Deserialize, Serialize};

use super::spec::{in_range, non_negative, positive, Problems};
use crate::model::overrides::KeyPath;
use crate::model::validate::schema::{Field, Kind};

/// Which misalignment.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MisalignmentKind {
    Parallel,
    Angular,
    Combined,
}

/// `[[fault]] type = "misalignment"`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MisalignmentSpec {
    /// 1-based coupling node.
    pub node: usize,
    pub kind: MisalignmentKind,
    /// Parallel offset (m).
    #[serde(default)]
    pub offset: f64,
    /// Angular misalignment (degrees).
    #[serde(default)]
    pub angle_deg: f64,
    /// Coupling stiffness (N/m).
    pub coupling_stiffness: f64,
}

/// The keys of a misalignment entry.
pub static SCHEMA: &[Field] = &[
    Field::req("type", Kind::Choice(&["misalignment"])),
    Field::req("node", Kind::Count),
    Field::req("kind", Kind::Choice(&["parallel", "angular", "combined"])),
    Field::opt("offset", Kind::Number),
    Field::opt("angle_deg", Kind::Number),
    Field::req("coupling_stiffness", Kind::Number),
];

impl MisalignmentSpec {
    /// Signs and ranges of the entry at `p`; the kind's own quantity must be given.
    pub fn check(&self, p: &KeyPath, nodes: Option<usize>) -> Problems {
        let mut out = Vec::new();
        in_range(&mut out, p.key("node"), self.node, nodes, "node");
        positive(
            &mut out,
            p.key("coupling_stiffness"),
            self.coupling_stiffness,
        );
        non_negative(&mut out, p.key("offset"), self.offset);
        let needs_offset = matches!(
            self.kind,
            MisalignmentKind::Parallel | MisalignmentKind::Combined
        );
        let needs_angle = matches!(
            self.kind,
            MisalignmentKind::Angular | MisalignmentKind::Combined
        );
        if needs_offset && self.offset == 0.0 {
            out.push((
                p.key("offset"),
                "a parallel misalignment needs `offset` > 0 (m)".into(),
            ));
        }
        if needs_angle && self.angle_deg == 0.0 {
            out.push((
                p.key("angle_deg"),
                "an angular misalignment needs `angle_deg` ≠ 0".into(),
            ));
        }
        out
    }
}
