//! `[[bearing]]` entries: a bearing between a shaft node and ground or a pedestal, of one of
//! three models selected by the key `model` (default `"linear"`, so the files written before
//! the key existed keep their meaning):
//!
//! ```toml
//! [[bearing]]                 # linear: 8 coefficients
//! node = 1
//! kyy = 5e8
//! kzz = 2e8                   # kyz, kzy, cyy, czz, cyz, czy default to 0
//!
//! [[bearing]]                 # the same coefficients acting only beyond a radial gap
//! node = 5
//! model = "clearance"
//! radial_clearance = 2e-5     # m, ≥ 0 (0 is the linear bearing)
//! kyy = 5e8
//! kzz = 5e8
//!
//! [[bearing]]                 # Ocvirk short oil-film bearing, π-film cavitation
//! node = 1
//! model = "short"
//! diameter = 0.03             # m
//! length = 0.01               # m; L/D > 1 needs allow_long = true
//! radial_clearance = 5e-5     # m
//! viscosity = 0.02            # Pa·s
//! ```
//!
//! The nonlinear models are force elements ([`crate::fault::ShortBearing`],
//! [`crate::fault::ClearanceBearing`]), not matrices; `docs/theory.md` states their laws.

use serde::{Deserialize, Serialize};

use crate::fault::Problems;
use crate::model::overrides::KeyPath;
use crate::model::validate::fmt_num;

/// `v > 0` (`strict`) or `v ≥ 0`, else a problem at `path` (numbers as the other checks write
/// them).
fn sign(out: &mut Problems, path: KeyPath, v: f64, strict: bool) {
    if v.is_nan() || v < 0.0 || (strict && v == 0.0) {
        let what = if strict { "positive" } else { "non-negative" };
        out.push((path, format!("must be {what}, got {}", fmt_num(v))));
    }
}
use crate::model::validate::schema::{Field, Kind, Tagged};

/// One `[[bearing]]` entry: where it sits and its model.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "toml::Table", into = "BearingWire")]
pub struct BearingSpec {
    /// 1-based shaft node of the journal.
    pub node: usize,
    /// `"ground"` or the name of a pedestal.
    pub to: String,
    pub model: BearingModel,
}

/// The eight coefficients of a linear bearing (N/m, N·s/m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    pub kyy: f64,
    pub kzz: f64,
    pub kyz: f64,
    pub kzy: f64,
    pub cyy: f64,
    pub czz: f64,
    pub cyz: f64,
    pub czy: f64,
}

impl Coefficients {
    /// `[[kyy, kyz], [kzy, kzz]]`.
    pub fn k(&self) -> [[f64; 2]; 2] {
        [[self.kyy, self.kyz], [self.kzy, self.kzz]]
    }
    /// `[[cyy, cyz], [czy, czz]]`.
    pub fn c(&self) -> [[f64; 2]; 2] {
        [[self.cyy, self.cyz], [self.czy, self.czz]]
    }
    /// From the two 2×2 matrices.
    pub fn from_matrices(k: [[f64; 2]; 2], c: [[f64; 2]; 2]) -> Self {
        Coefficients {
            kyy: k[0][0],
            kyz: k[0][1],
            kzy: k[1][0],
            kzz: k[1][1],
            cyy: c[0][0],
            cyz: c[0][1],
            czy: c[1][0],
            czz: c[1][1],
        }
    }
}

/// The physics of a bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BearingModel {
    /// `f = −K r − C ṙ` on the relative journal displacement `r`.
    Linear(Coefficients),
    /// The linear law on the penetration beyond an isotropic radial gap.
    Clearance {
        /// m
        radial_clearance: f64,
        coefficients: Coefficients,
    },
    /// Ocvirk short bearing.
    Short(ShortGeometry),
}

/// Geometry and lubricant of a short oil-film bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortGeometry {
    /// Journal diameter D (m).
    pub diameter: f64,
    /// Land length L (m).
    pub length: f64,
    /// Radial clearance c (m).
    pub radial_clearance: f64,
    /// Dynamic viscosity μ (Pa·s).
    pub viscosity: f64,
    /// Accept L/D > 1 (outside the short-bearing theory).
    pub allow_long: bool,
}

impl BearingSpec {
    /// The model's name as written in the file.
    pub fn model_name(&self) -> &'static str {
        match self.model {
            BearingModel::Linear(_) => "linear",
            BearingModel::Clearance { .. } => "clearance",
            BearingModel::Short(_) => "short",
        }
    }

    /// The coefficients of a linear bearing, `None` for the nonlinear models.
    pub fn linear(&self) -> Option<&Coefficients> {
        match &self.model {
            BearingModel::Linear(c) => Some(c),
            _ => None,
        }
    }

    /// The coefficients of a linear bearing, mutable (`None` for the nonlinear models).
    pub fn linear_mut(&mut self) -> Option<&mut Coefficients> {
        match &mut self.model {
            BearingModel::Linear(c) => Some(c),
            _ => None,
        }
    }

    /// Signs and ranges of the entry at `p` (the node and `to` are checked by the caller).
    pub fn check(&self, p: &KeyPath) -> Problems {
        let mut out = Vec::new();
        let coefficients = |out: &mut Problems, c: &Coefficients| {
            for (key, v) in [
                ("kyy", c.kyy),
                ("kzz", c.kzz),
                ("cyy", c.cyy),
                ("czz", c.czz),
            ] {
                sign(out, p.key(key), v, false);
            }
        };
        match &self.model {
            BearingModel::Linear(c) => coefficients(&mut out, c),
            BearingModel::Clearance {
                radial_clearance,
                coefficients: c,
            } => {
                sign(
                    &mut out,
                    p.key("radial_clearance"),
                    *radial_clearance,
                    false,
                );
                coefficients(&mut out, c);
            }
            BearingModel::Short(g) => {
                for (key, v) in [
                    ("diameter", g.diameter),
                    ("length", g.length),
                    ("radial_clearance", g.radial_clearance),
                    ("viscosity", g.viscosity),
                ] {
                    sign(&mut out, p.key(key), v, true);
                }
                if g.diameter > 0.0 && g.radial_clearance >= 0.5 * g.diameter {
                    out.push((
                        p.key("radial_clearance"),
                        format!(
                            "must be far below the journal radius {} m (typically c/R ≈ 0.001–0.003), got {} m",
                            fmt_num(0.5 * g.diameter),
                            fmt_num(g.radial_clearance)
                        ),
                    ));
                }
                let ld = g.length / g.diameter;
                if g.diameter > 0.0 && ld > 1.0 && !g.allow_long {
                    out.push((
                        p.key("length"),
                        format!(
                            "L/D = {ld:.3} > 1: the short-bearing (Ocvirk) theory holds for L/D ≲ 0.5 \
                             and overestimates the film forces beyond; set `allow_long = true` to run it anyway"
                        ),
                    ));
                }
            }
        }
        out
    }
}

// ---- the file form ------------------------------------------------------------------------

fn ground() -> String {
    "ground".to_string()
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "model", rename_all = "lowercase")]
enum BearingWire {
    Linear(LinearWire),
    Clearance(ClearanceWire),
    Short(ShortWire),
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LinearWire {
    node: usize,
    kyy: f64,
    kzz: f64,
    #[serde(default)]
    kyz: f64,
    #[serde(default)]
    kzy: f64,
    #[serde(default)]
    cyy: f64,
    #[serde(default)]
    czz: f64,
    #[serde(default)]
    cyz: f64,
    #[serde(default)]
    czy: f64,
    #[serde(default = "ground")]
    to: String,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct ClearanceWire {
    node: usize,
    radial_clearance: f64,
    kyy: f64,
    kzz: f64,
    #[serde(default)]
    kyz: f64,
    #[serde(default)]
    kzy: f64,
    #[serde(default)]
    cyy: f64,
    #[serde(default)]
    czz: f64,
    #[serde(default)]
    cyz: f64,
    #[serde(default)]
    czy: f64,
    #[serde(default = "ground")]
    to: String,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct ShortWire {
    node: usize,
    diameter: f64,
    length: f64,
    radial_clearance: f64,
    viscosity: f64,
    #[serde(default)]
    allow_long: bool,
    #[serde(default = "ground")]
    to: String,
}

macro_rules! coefficients_of {
    ($w:expr) => {
        Coefficients {
            kyy: $w.kyy,
            kzz: $w.kzz,
            kyz: $w.kyz,
            kzy: $w.kzy,
            cyy: $w.cyy,
            czz: $w.czz,
            cyz: $w.cyz,
            czy: $w.czy,
        }
    };
}

impl TryFrom<toml::Table> for BearingSpec {
    type Error = String;
    fn try_from(mut t: toml::Table) -> Result<Self, String> {
        if !t.contains_key("model") {
            t.insert("model".into(), toml::Value::String("linear".into()));
        }
        let wire = BearingWire::deserialize(toml::Value::Table(t)).map_err(|e| e.to_string())?;
        Ok(match wire {
            BearingWire::Linear(w) => BearingSpec {
                node: w.node,
                model: BearingModel::Linear(coefficients_of!(w)),
                to: w.to,
            },
            BearingWire::Clearance(w) => BearingSpec {
                node: w.node,
                model: BearingModel::Clearance {
                    radial_clearance: w.radial_clearance,
                    coefficients: coefficients_of!(w),
                },
                to: w.to,
            },
            BearingWire::Short(w) => BearingSpec {
                node: w.node,
                model: BearingModel::Short(ShortGeometry {
                    diameter: w.diameter,
                    length: w.length,
                    radial_clearance: w.radial_clearance,
                    viscosity: w.viscosity,
                    allow_long: w.allow_long,
                }),
                to: w.to,
            },
        })
    }
}

impl From<BearingSpec> for BearingWire {
    fn from(b: BearingSpec) -> Self {
        let (node, to) = (b.node, b.to);
        match b.model {
            BearingModel::Linear(c) => BearingWire::Linear(LinearWire {
                node,
                kyy: c.kyy,
                kzz: c.kzz,
                kyz: c.kyz,
                kzy: c.kzy,
                cyy: c.cyy,
                czz: c.czz,
                cyz: c.cyz,
                czy: c.czy,
                to,
            }),
            BearingModel::Clearance {
                radial_clearance,
                coefficients: c,
            } => BearingWire::Clearance(ClearanceWire {
                node,
                radial_clearance,
                kyy: c.kyy,
                kzz: c.kzz,
                kyz: c.kyz,
                kzy: c.kzy,
                cyy: c.cyy,
                czz: c.czz,
                cyz: c.cyz,
                czy: c.czy,
                to,
            }),
            BearingModel::Short(g) => BearingWire::Short(ShortWire {
                node,
                diameter: g.diameter,
                length: g.length,
                radial_clearance: g.radial_clearance,
                viscosity: g.viscosity,
                allow_long: g.allow_long,
                to,
            }),
        }
    }
}

// ---- schema -------------------------------------------------------------------------------

use Kind::{Bool, Choice, Count, Number, Text};

/// `[[bearing]]` with `model = "linear"` (or no `model`).
pub static LINEAR_SCHEMA: &[Field] = &[
    Field::opt("model", Choice(&["linear"])),
    Field::req("node", Count),
    Field::req("kyy", Number),
    Field::req("kzz", Number),
    Field::opt("kyz", Number),
    Field::opt("kzy", Number),
    Field::opt("cyy", Number),
    Field::opt("czz", Number),
    Field::opt("cyz", Number),
    Field::opt("czy", Number),
    Field::opt("to", Text),
];

/// `[[bearing]]` with `model = "clearance"`.
pub static CLEARANCE_SCHEMA: &[Field] = &[
    Field::req("model", Choice(&["clearance"])),
    Field::req("node", Count),
    Field::req("radial_clearance", Number),
    Field::req("kyy", Number),
    Field::req("kzz", Number),
    Field::opt("kyz", Number),
    Field::opt("kzy", Number),
    Field::opt("cyy", Number),
    Field::opt("czz", Number),
    Field::opt("cyz", Number),
    Field::opt("czy", Number),
    Field::opt("to", Text),
];

/// `[[bearing]]` with `model = "short"`.
pub static SHORT_SCHEMA: &[Field] = &[
    Field::req("model", Choice(&["short"])),
    Field::req("node", Count),
    Field::req("diameter", Number),
    Field::req("length", Number),
    Field::req("radial_clearance", Number),
    Field::req("viscosity", Number),
    Field::opt("allow_long", Bool),
    Field::opt("to", Text),
];

/// The keys of `[[bearing]]`, by `model` (default `"linear"`).
pub static BEARING_SCHEMA: Tagged = Tagged {
    tag: "model",
    default: Some("linear"),
    variants: &[
        ("linear", LINEAR_SCHEMA),
        ("clearance", CLEARANCE_SCHEMA),
        ("short", SHORT_SCHEMA),
    ],
};
