//! Rub-impact between the rotor and a stator at one node (`[[fault]] type = "rub"`).

use serde::{Deserialize, Serialize};

use super::spec::{in_range, non_negative, positive, Problems};
use crate::model::overrides::KeyPath;
use crate::model::validate::schema::{Field, Kind};

/// `[[fault]] type = "rub"`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RubSpec {
    /// 1-based shaft node.
    pub node: usize,
    /// Radial gap between rotor and stator at rest (m).
    pub clearance: f64,
    /// Radial contact stiffness (N/m).
    pub stiffness: f64,
    /// Radial contact damping, on the radial velocity only (N·s/m).
    #[serde(default)]
    pub damping: f64,
    /// Coulomb friction coefficient (tangential, against the slip velocity).
    #[serde(default)]
    pub friction: f64,
    /// Stator centre (m), for a partial rub.
    #[serde(default)]
    pub offset_y: f64,
    #[serde(default)]
    pub offset_z: f64,
    /// Contact radius (m); default: disc `od/2` at a disc node, else shaft `od/2`.
    pub radius: Option<f64>,
}

/// The keys of a rub entry.
pub static SCHEMA: &[Field] = &[
    Field::req("type", Kind::Choice(&["rub"])),
    Field::req("node", Kind::Count),
    Field::req("clearance", Kind::Number),
    Field::req("stiffness", Kind::Number),
    Field::opt("damping", Kind::Number),
    Field::opt("friction", Kind::Number),
    Field::opt("offset_y", Kind::Number),
    Field::opt("offset_z", Kind::Number),
    Field::opt("radius", Kind::Number),
];

impl RubSpec {
    /// Signs and ranges of the entry at `p`.
    pub fn check(&self, p: &KeyPath, nodes: Option<usize>) -> Problems {
        let mut out = Vec::new();
        in_range(&mut out, p.key("node"), self.node, nodes, "node");
        positive(&mut out, p.key("clearance"), self.clearance);
        positive(&mut out, p.key("stiffness"), self.stiffness);
        non_negative(&mut out, p.key("damping"), self.damping);
        non_negative(&mut out, p.key("friction"), self.friction);
        if let Some(r) = self.radius {
            positive(&mut out, p.key("radius"), r);
        }
        out
    }
}
