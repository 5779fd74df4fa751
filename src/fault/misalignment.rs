//! Misalignment of a flexible coupling at one node (`[[fault]] type = "misalignment"`): the
//! entry ([`MisalignmentSpec`]) and the force element ([`MisalignmentElement`]).
//!
//! **Model.** The coupling joins the rotor's hub at node `node` to the driver's hub through a
//! floating member, with a lateral stiffness `k_c` (`coupling_stiffness`, N/m) and a bending
//! stiffness `k_a` (`angular_stiffness`, N·m/rad). With the driver's axis offset by `δ`
//! (`offset`) and/or tilted by `α` (`angle_deg`) in the direction `γ` (`direction_deg`, from
//! `+y` towards `+z`), the kinematics of the floating member (an Oldham-type coupling: its
//! centre sits where the two hubs' slots cross) put its centre, at rotor angle `ψ = φ`, at
//!
//! ```text
//! c(ψ) = δ cos(ψ − γ) e(ψ) = (δ/2) [e(γ) + e(2ψ − γ)],   e(x) = (cos x, sin x),
//! ```
//!
//! a circle of diameter `δ` run through twice per revolution. Its tilt follows the same law
//! with the nonuniform transmission of a Cardan joint at angle `α` (`tan ψ₂ = tan ψ / cos α`),
//! which in complex form (`y + i z`, `w = e^{2i(ψ−γ)}`, `r = tan²(α/2)`) is
//!
//! ```text
//! τ(ψ) = (α/2) e^{iγ} [1 + (w − r)/(1 − r w)]
//!      = (α/2) e^{iγ} [(1 − r) + (1 − r²) Σ_{n≥1} r^{n−1} w^n]:
//! ```
//!
//! a static part and the even harmonics `2nX` with amplitudes `(α/2)(1 − r²) r^{n−1}`. The
//! coupling pulls the hub towards the floating member:
//!
//! ```text
//! (F_y, F_z) = k_c (c(ψ) − (y, z)),   (M_y', M_z') = k_a (τ(ψ) − (θz, −θy)),
//! ```
//!
//! `M'` the moments conjugate to the slopes `(dy/dx, dz/dx) = (θz, −θy)`, so the generalised
//! forces are `f_θz = M_y'`, `f_θy = −M_z'`. The static parts `k_c δ/2` and `k_a α(1 − r)/2` are
//! the preload the misalignment puts on the bearings (they move the static equilibrium); the
//! `2X` force amplitude is `k_c δ/2` (parallel) and the `2X` moment `k_a α (1 − r²)/2`
//! (angular). The coupling's own stiffness `k_c`, `k_a` is part of the element (the Jacobian
//! `−k_c`, `−k_a` on its DOFs): do not model the coupling again as a bearing.
//!
//! Sekhar & Prabhu (*J. Sound Vib.* 185 (1995) 655–671) represent misalignment the same way,
//! as the 2X reaction forces and moments of the coupling on a FE rotor plus its static preload;
//! the kinematic law above is this file's own statement of those forces (not their equations).
//!
//! **Assumptions and omissions.** Small misalignment (`δ` and `α` enter linearly, apart from
//! the Cardan factor `r`), no torque dependence (the reaction of a torque-loaded coupling,
//! `T tan α`, is not modelled), and no axial or torsional DOFs in this model: the axial 2X
//! force and axial vibration that misalignment is known for, and the torsional 2X of the
//! Cardan transmission, are not computed; only their lateral (radial and bending) effect is.

use serde::{Deserialize, Serialize};

use super::spec::{in_range, non_negative, positive, Problems};
use crate::model::overrides::KeyPath;
use crate::model::validate::schema::{Field, Kind};

mod element;
pub use element::MisalignmentElement;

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
    /// Direction of the driver's offset and tilt, from `+y` towards `+z` (degrees, default 0).
    #[serde(default)]
    pub direction_deg: f64,
    /// Lateral coupling stiffness (N/m).
    pub coupling_stiffness: f64,
    /// Bending (angular) coupling stiffness (N·m/rad); needed by an angular misalignment.
    pub angular_stiffness: Option<f64>,
}

/// The keys of a misalignment entry.
pub static SCHEMA: &[Field] = &[
    Field::req("type", Kind::Choice(&["misalignment"])),
    Field::req("node", Kind::Count),
    Field::req("kind", Kind::Choice(&["parallel", "angular", "combined"])),
    Field::opt("offset", Kind::Number),
    Field::opt("angle_deg", Kind::Number),
    Field::opt("direction_deg", Kind::Number),
    Field::req("coupling_stiffness", Kind::Number),
    Field::opt("angular_stiffness", Kind::Number),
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
        if !needs_angle && self.angle_deg != 0.0 {
            out.push((
                p.key("angle_deg"),
                "a parallel misalignment has no angle: use kind = \"combined\"".into(),
            ));
        }
        if !needs_offset && self.offset != 0.0 {
            out.push((
                p.key("offset"),
                "an angular misalignment has no offset: use kind = \"combined\"".into(),
            ));
        }
        if self.angle_deg.is_nan() || self.angle_deg.abs() >= 10.0 {
            out.push((
                p.key("angle_deg"),
                format!(
                    "must be below 10 degrees in magnitude (a small misalignment), got {}",
                    self.angle_deg
                ),
            ));
        }
        match self.angular_stiffness {
            Some(k) => positive(&mut out, p.key("angular_stiffness"), k),
            None if needs_angle => out.push((
                p.key("angular_stiffness"),
                "an angular misalignment needs the coupling's `angular_stiffness` (N·m/rad)".into(),
            )),
            None => {}
        }
        if !self.direction_deg.is_finite() {
            out.push((
                p.key("direction_deg"),
                format!("must be finite, got {}", self.direction_deg),
            ));
        }
        out
    }
}
