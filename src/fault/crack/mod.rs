//! A breathing transverse crack on one shaft element (`[[fault]] type = "crack"`): the entry
//! ([`CrackSpec`]), the depth → loss ratios of the strip method ([`compliance`]) and the force
//! element ([`CrackElement`]). Theory: docs/theory.md, "Breathing crack".

use serde::{Deserialize, Serialize};

pub mod compliance;
mod element;

pub use element::CrackElement;

use super::spec::{in_range, Problems};
use crate::model::overrides::KeyPath;
use crate::model::validate::schema::{Field, Kind};

/// How the crack opens and closes.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum BreathingLaw {
    /// Switching (hinge) crack: fully open or shut (Gasch 1976).
    #[default]
    Gasch,
    /// Smooth cosine breathing (Mayes & Davies 1984).
    Mayes,
}

/// What decides how far the crack is open.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum Breathing {
    /// From the response: open while the crack mouth is in tension, judged from the mean
    /// curvature of the cracked element in the crack frame ([`CrackElement`]).
    #[default]
    Response,
    /// From the rotor angle alone: open while the crack mouth faces down (a weight-dominated
    /// sag, the classic assumption).
    Angle,
}

/// `[[fault]] type = "crack"`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CrackSpec {
    /// 1-based shaft element.
    pub element: usize,
    /// Crack depth a/D.
    pub depth: Option<f64>,
    /// Stiffness-loss ratios in the rotating frame (alternative to `depth`).
    pub dk_xi: Option<f64>,
    pub dk_eta: Option<f64>,
    #[serde(default)]
    pub law: BreathingLaw,
    /// Opening judged from the response (default) or from the angle.
    #[serde(default)]
    pub breathing: Breathing,
    /// Crack edge relative to the first unbalance (degrees).
    #[serde(default)]
    pub angle_deg: f64,
}

/// The keys of a crack entry.
pub static SCHEMA: &[Field] = &[
    Field::req("type", Kind::Choice(&["crack"])),
    Field::req("element", Kind::Count),
    Field::opt("depth", Kind::Number),
    Field::opt("dk_xi", Kind::Number),
    Field::opt("dk_eta", Kind::Number),
    Field::opt("law", Kind::Choice(&["gasch", "mayes"])),
    Field::opt("breathing", Kind::Choice(&["response", "angle"])),
    Field::opt("angle_deg", Kind::Number),
];

impl CrackSpec {
    /// Ranges of the entry at `p`: the element exists, and the crack is given either by
    /// `depth` in (0, [`compliance::MAX_DEPTH`]] or by both loss ratios in [0, 1).
    pub fn check(&self, p: &KeyPath, elements: Option<usize>) -> Problems {
        let mut out = Vec::new();
        in_range(
            &mut out,
            p.key("element"),
            self.element,
            elements,
            "element",
        );
        match (self.depth, self.dk_xi, self.dk_eta) {
            (Some(d), None, None) => {
                if !(d > 0.0 && d <= compliance::MAX_DEPTH) {
                    out.push((
                        p.key("depth"),
                        format!(
                            "must be in (0, {}] (a/D, the range of the strip-method compliance), \
                             got {d}; give `dk_xi` and `dk_eta` for a deeper crack",
                            compliance::MAX_DEPTH
                        ),
                    ));
                }
            }
            (None, Some(x), Some(e)) => {
                for (k, v) in [("dk_xi", x), ("dk_eta", e)] {
                    if !(0.0..1.0).contains(&v) {
                        out.push((p.key(k), format!("must be in [0, 1), got {v}")));
                    }
                }
            }
            (Some(_), _, _) => out.push((
                p.key("depth"),
                "give either `depth` or both `dk_xi` and `dk_eta`, not both".into(),
            )),
            (None, _, _) => out.push((
                p.clone(),
                "give the crack by `depth` (a/D) or by both `dk_xi` and `dk_eta`".into(),
            )),
        }
        out
    }
}
