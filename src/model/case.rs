//! The case file: TOML, SI units, node numbers 1-based (schema in `docs/case-file.md`).
//!
//! These structs mirror the file one to one; [`crate::model::Model::from_case`] turns a
//! validated case into matrices. Choices are parsed into enums here so that the library never
//! compares strings.

use serde::{Deserialize, Serialize};

pub use super::bearing::{BearingModel, BearingSpec, Coefficients, ShortGeometry};

/// A whole case file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name, used in titles.
    pub name: Option<String>,
    pub description: Option<String>,
    /// Default running speed for `simulate`/`sweep` (r/min); the CLI's `--speed` overrides it.
    pub speed_rpm: Option<f64>,
    /// Node (1-based) recorded and classified by `simulate`/`sweep` unless `--node` is given;
    /// default [`Case::default_record_node`].
    pub record_node: Option<usize>,
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
    #[serde(default)]
    pub shaft: Vec<ShaftRow>,
    #[serde(default)]
    pub disc: Vec<DiscSpec>,
    #[serde(default)]
    pub bearing: Vec<BearingSpec>,
    #[serde(default)]
    pub pedestal: Vec<PedestalSpec>,
    #[serde(default)]
    pub unbalance: Vec<UnbalanceSpec>,
    pub damping: Option<DampingSpec>,
    pub gravity: Option<GravitySpec>,
    /// Speed-dependent bearings ([`crate::model::bearing_table`]).
    #[serde(default)]
    pub bearing_table: Vec<crate::model::bearing_table::BearingTableSpec>,
    /// Faults other than the pedestal looseness (`[[fault]]`, [`crate::fault::FaultSpec`]).
    #[serde(default)]
    pub fault: Vec<crate::fault::FaultSpec>,
}

/// An isotropic material. `G = E / (2(1+ν))` unless `G` is given.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub name: String,
    /// Young's modulus (Pa).
    #[serde(rename = "E")]
    pub e: f64,
    /// Shear modulus (Pa).
    #[serde(rename = "G")]
    pub g: Option<f64>,
    /// Density (kg/m³).
    pub rho: f64,
    /// Poisson's ratio (also sets the Timoshenko shear coefficient).
    #[serde(default = "default_nu")]
    pub nu: f64,
}

impl Case {
    /// Number of pedestals (each owns one DOF appended after the shaft DOF).
    pub fn pedestals_len(&self) -> usize {
        self.pedestal.len()
    }
    /// Number of shaft nodes, `Σ n + 1` over the shaft rows (0 without rows).
    pub fn n_nodes(&self) -> usize {
        let n: usize = self.shaft.iter().map(|r| r.n).sum();
        if n == 0 {
            0
        } else {
            n + 1
        }
    }

    /// The node recorded by default: `record_node`, else the node of the first bearing that
    /// stands on a pedestal (the journal next to the fault: a pedestal's support is its
    /// switching law), else the last node.
    pub fn default_record_node(&self) -> usize {
        self.record_node
            .or_else(|| {
                self.bearing
                    .iter()
                    .find(|b| self.pedestal.iter().any(|p| p.name == b.to))
                    .map(|b| b.node)
            })
            .unwrap_or_else(|| self.n_nodes().max(1))
    }
}

fn default_nu() -> f64 {
    0.3
}
fn default_one() -> usize {
    1
}
fn default_true() -> bool {
    true
}

/// One row of shaft elements, left to right: `n` equal elements of `length` each.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ShaftRow {
    /// Length of each element of this row (m).
    pub length: f64,
    /// Outer diameter (m).
    pub od: f64,
    /// Inner diameter (m), 0 for a solid shaft.
    #[serde(default)]
    pub id: f64,
    pub material: String,
    #[serde(default = "default_one")]
    pub n: usize,
    /// Timoshenko shear deformation (false: Euler–Bernoulli).
    #[serde(default = "default_true")]
    pub shear: bool,
    #[serde(default = "default_true")]
    pub rotary_inertia: bool,
    #[serde(default = "default_true")]
    pub gyroscopic: bool,
    /// Further concentric sections on the same elements (`[[shaft.layer]]`): each adds its own
    /// Timoshenko element matrices to this row's, as ROSS does for shaft elements that share
    /// an element number (a sleeve or an impeller hub's mass). Empty for a plain shaft.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub layer: Vec<ShaftLayer>,
}

/// One layer of a layered shaft row: its own section and material over the row's length,
/// element count and switches (shear, rotary inertia, gyroscopic).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ShaftLayer {
    /// Outer diameter (m).
    pub od: f64,
    /// Inner diameter (m).
    #[serde(default)]
    pub id: f64,
    pub material: String,
}

/// A rigid disc at a node, given by mass properties or by geometry and material.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DiscSpec {
    pub node: usize,
    /// kg
    pub mass: Option<f64>,
    /// Diametral moment of inertia (kg·m²).
    #[serde(rename = "Id")]
    pub id_inertia: Option<f64>,
    /// Polar moment of inertia (kg·m²).
    #[serde(rename = "Ip")]
    pub ip_inertia: Option<f64>,
    /// Geometry (m) and material, used when `mass` is absent.
    pub od: Option<f64>,
    pub id: Option<f64>,
    pub width: Option<f64>,
    pub material: Option<String>,
}

/// A support mass with its own DOF, connected to the base by `support`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PedestalSpec {
    pub name: String,
    /// kg
    pub mass: f64,
    /// The pedestal's DOF; one direction, `["y"]` (the seed) or `["z"]`.
    #[serde(default = "default_dofs")]
    pub dofs: Vec<Direction>,
    pub support: SupportSpec,
}

fn default_dofs() -> Vec<Direction> {
    vec![Direction::Y]
}

/// A transverse direction.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Hash)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Y,
    Z,
}

/// Pedestal-to-base connection.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    pub law: SupportLawKind,
    /// Looseness form (default simplified, the seed's working model).
    pub model: Option<LoosenessForm>,
    /// Linear law: stiffness (N/m) and damping (N·s/m).
    pub k: Option<f64>,
    pub c: Option<f64>,
    /// Looseness law (seed Eqs. 2–4).
    pub kb: Option<f64>,
    pub cb: Option<f64>,
    pub kb1: Option<f64>,
    pub cb1: Option<f64>,
    pub kb2: Option<f64>,
    pub cb2: Option<f64>,
    /// δ1 (m); `inf` where it is never reached.
    pub clearance: Option<f64>,
}

#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SupportLawKind {
    Linear,
    Looseness,
}

#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum LoosenessForm {
    Simplified,
    Full,
}

/// An unbalance `m·r` at a node: `F_y = m r Ω² cos(Ωt + φ)`, `F_z = m r Ω² sin(Ωt + φ)`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UnbalanceSpec {
    pub node: usize,
    /// kg·m
    pub mr: f64,
    #[serde(default)]
    pub phase_deg: f64,
}

/// Proportional (Rayleigh) damping `C1 = α M + β K` of the shaft and discs.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// From modal damping ratios at the first two critical speeds (corrected seed Eq. 7).
    pub rayleigh: Option<RayleighSpec>,
    /// Explicit coefficients (1/s and s); exclusive with `rayleigh`.
    pub alpha: Option<f64>,
    pub beta: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RayleighSpec {
    pub xi1: f64,
    pub xi2: f64,
    /// Critical speeds to use (r/min); computed from the model (without C1) when absent.
    pub n1_rpm: Option<f64>,
    pub n2_rpm: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GravitySpec {
    #[serde(default = "default_true")]
    pub enabled: bool,
    #[serde(default = "default_g")]
    pub g: f64,
}

fn default_g() -> f64 {
    9.81
}

/// The quantity and unit a case path stands for, for axis labels: `speed_rpm` → `speed (r/min)`,
/// `pedestal[0].support.kb1` → `k_b1 (N/m)`, `fault[0].friction` → `friction coefficient` (not
/// μ: the branch figure's multipliers are μ); an unknown key gives the path itself. A key
/// shared by several tables (`clearance`, `damping`) is named for the table it is in.
pub fn quantity_label(path: &str) -> String {
    let key = path.rsplit('.').next().unwrap_or(path);
    let key = key.split('[').next().unwrap_or(key);
    let table = path.split(['[', '.']).next().unwrap_or("");
    let fault = match key {
        "clearance" => Some("fault clearance (m)"),
        "stiffness" => Some("contact stiffness (N/m)"),
        "damping" => Some("contact damping (N·s/m)"),
        "friction" => Some("friction coefficient"),
        "depth" => Some("crack depth a/D"),
        "angle_deg" => Some("crack angle (°)"),
        "stator_mass" => Some("stator mass (kg)"),
        "stator_stiffness" => Some("stator stiffness (N/m)"),
        "stator_damping" => Some("stator damping (N·s/m)"),
        _ => None,
    };
    if let (Some(q), "fault") = (fault, table) {
        return q.to_string();
    }
    let q = match key {
        "radial_clearance" => "bearing radial clearance (m)",
        "clearance" if table != "pedestal" => "clearance (m)",
        "speed_rpm" => "speed (r/min)",
        "kb" => "k_b (N/m)",
        "kb1" => "k_b1 (N/m)",
        "kb2" => "k_b2 (N/m)",
        "cb" => "c_b (N·s/m)",
        "cb1" => "c_b1 (N·s/m)",
        "cb2" => "c_b2 (N·s/m)",
        "clearance" => "clearance δ1 (m)",
        "mass" => "mass (kg)",
        "kyy" => "k_yy (N/m)",
        "kzz" => "k_zz (N/m)",
        "kyz" => "k_yz (N/m)",
        "kzy" => "k_zy (N/m)",
        "cyy" => "c_yy (N·s/m)",
        "czz" => "c_zz (N·s/m)",
        "cyz" => "c_yz (N·s/m)",
        "czy" => "c_zy (N·s/m)",
        "mr" => "unbalance m·r (kg·m)",
        "phase_deg" => "unbalance phase (°)",
        "E" => "E (Pa)",
        "G" => "G (Pa)",
        "rho" => "density (kg/m³)",
        "od" => "outer diameter (m)",
        "id" => "inner diameter (m)",
        "length" => "length (m)",
        "width" => "width (m)",
        "xi1" => "ξ1",
        "xi2" => "ξ2",
        "alpha" => "Rayleigh α (1/s)",
        "beta" => "Rayleigh β (s)",
        _ => return path.to_string(),
    };
    q.to_string()
}

#[cfg(test)]
mod tests {
    use super::quantity_label;

    /// A key shared by several tables is labelled for its own: δ1 is the pedestal's clearance.
    #[test]
    fn labels_name_the_table_of_a_shared_key() {
        assert_eq!(quantity_label("speed_rpm"), "speed (r/min)");
        assert_eq!(
            quantity_label("pedestal[0].support.clearance"),
            "clearance δ1 (m)"
        );
        assert_eq!(quantity_label("fault[0].clearance"), "fault clearance (m)");
        assert_eq!(quantity_label("fault[1].friction"), "friction coefficient");
        assert_eq!(
            quantity_label("bearing[0].radial_clearance"),
            "bearing radial clearance (m)"
        );
        assert_eq!(quantity_label("pedestal[0].support.kb1"), "k_b1 (N/m)");
        assert_eq!(quantity_label("disc[0].unknown"), "disc[0].unknown");
    }
}
