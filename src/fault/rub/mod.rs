//! Rub-impact between the rotor and a stator at one node (`[[fault]] type = "rub"`): the case
//! entry ([`RubSpec`]) and the force element ([`RubElement`], the model and its equations).

mod element;
mod stator;

pub use element::{Kinematics, RubElement, CLOSED, DEFAULT_SLIP_VELOCITY, LIFTING, OPEN};
pub use stator::Stator;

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
    /// Flexible stator ([`Stator`]): its mass (kg), isotropic stiffness to ground (N/m) and
    /// damping to ground (N·s/m). Mass and stiffness together, or none (rigid stator).
    pub stator_mass: Option<f64>,
    pub stator_stiffness: Option<f64>,
    pub stator_damping: Option<f64>,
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
    Field::opt("stator_mass", Kind::Number),
    Field::opt("stator_stiffness", Kind::Number),
    Field::opt("stator_damping", Kind::Number),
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
        match (self.stator_mass, self.stator_stiffness) {
            (Some(m), Some(k)) => {
                positive(&mut out, p.key("stator_mass"), m);
                positive(&mut out, p.key("stator_stiffness"), k);
                if let Some(c) = self.stator_damping {
                    non_negative(&mut out, p.key("stator_damping"), c);
                }
            }
            (None, None) => {
                if self.stator_damping.is_some() {
                    out.push((
                        p.key("stator_damping"),
                        "a flexible stator needs `stator_mass` and `stator_stiffness` too \
                         (without them the stator is rigid)"
                            .to_string(),
                    ));
                }
            }
            (Some(_), None) => out.push((
                p.key("stator_mass"),
                "a flexible stator needs `stator_stiffness` too (a stator free of ground \
                 drifts away)"
                    .to_string(),
            )),
            (None, Some(_)) => out.push((
                p.key("stator_stiffness"),
                "a flexible stator needs `stator_mass` too (a massless stator is not \
                 modelled: give its ring's mass)"
                    .to_string(),
            )),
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

    /// The flexible stator's `(m_s, k_s, c_s)`, when the entry has one.
    pub fn stator(&self) -> Option<(f64, f64, f64)> {
        match (self.stator_mass, self.stator_stiffness) {
            (Some(m), Some(k)) => Some((m, k, self.stator_damping.unwrap_or(0.0))),
            _ => None,
        }
    }

    /// The force element of the entry; `dofs` are the node's global `[y, z]` DOFs, `stator`
    /// the flexible stator's `[y_s, z_s]` DOFs if it has one, and `radius` the contact
    /// radius ([`RubSpec::contact_radius`]).
    pub fn element(
        &self,
        name: impl Into<String>,
        dofs: [usize; 2],
        stator: Option<[usize; 2]>,
        radius: f64,
    ) -> RubElement {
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
        if let Some(s) = stator {
            e = e.with_stator(s);
        }
        e
    }
}
