//! Rub-impact between the rotor and a stator at one node (`[[fault]] type = "rub"`): the case
//! entry ([`RubSpec`]) and the force element ([`RubElement`], the model and its equations).

mod element;

pub use element::{Kinematics, RubElement, CLOSED, DEFAULT_SLIP_VELOCITY, LIFTING, OPEN};

use serde::{Deserialize, Serialize};

use crate::model::case::Case;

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
    /// Regularisation velocity `v_ε` of the friction law `tanh(v_slip/v_ε)` (m/s); default
    /// [`DEFAULT_SLIP_VELOCITY`].
    pub slip_velocity: Option<f64>,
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
    Field::opt("slip_velocity", Kind::Number),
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
        if let Some(v) = self.slip_velocity {
            positive(&mut out, p.key("slip_velocity"), v);
        }
        for (key, v) in [("offset_y", self.offset_y), ("offset_z", self.offset_z)] {
            if !v.is_finite() {
                out.push((p.key(key), format!("must be finite, got {v}")));
            }
        }
        out
    }

    /// The contact radius `R` (m): `radius`, else the disc's `od/2` at the node, else the
    /// shaft's (largest adjacent) `od/2`; `None` when neither is known (a disc given by its
    /// mass alone on a node the shaft does not reach).
    pub fn contact_radius(&self, case: &Case) -> Option<f64> {
        self.radius
            .or_else(|| {
                case.disc
                    .iter()
                    .find(|d| d.node == self.node)
                    .and_then(|d| d.od)
                    .map(|od| od / 2.0)
            })
            .or_else(|| crate::model::plausibility::shaft_od_at(case, self.node).map(|od| od / 2.0))
    }

    /// The force element of the entry; `dofs` are the node's global `[y, z]` DOFs and
    /// `radius` the contact radius ([`RubSpec::contact_radius`]).
    pub fn element(&self, name: impl Into<String>, dofs: [usize; 2], radius: f64) -> RubElement {
        let mut e = RubElement::new(
            name,
            dofs,
            self.clearance,
            self.stiffness,
            self.damping,
            self.friction,
            [self.offset_y, self.offset_z],
            radius,
        );
        if let Some(v) = self.slip_velocity {
            e.slip_velocity = v;
        }
        e
    }
}
