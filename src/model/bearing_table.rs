//! Speed-dependent bearings: `[[bearing_table]]`, linear coefficients tabulated over the spin
//! speed (as fluid-film bearings and seals are given by their makers and by ROSS), between a
//! shaft node and ground.
//!
//! ```toml
//! [[bearing_table]]
//! node = 1
//! speed_rpm = [1000.0, 2000.0, 3000.0, 4000.0]
//! kyy = [1.1e8, 1.3e8, 1.5e8, 1.6e8]     # N/m; kzz, kyz, kzy likewise
//! cyy = [1.9e5, 1.8e5, 1.7e5, 1.6e5]     # N·s/m; czz, cyz, czy likewise
//! ```
//!
//! Every analysis at spin Ω evaluates the coefficients at Ω (synchronous evaluation, as ROSS
//! does): `K_b(Ω)`, `C_b(Ω)` enter the linear matrices, the modal analyses and the nonlinear
//! system. Missing coefficients are zero; a coefficient may be one number (constant).
//!
//! Interpolation over `speed_rpm` follows ROSS's rules by table length: one point is a
//! constant, two are a straight line, three a parabola (scipy's `interp1d` of kind 1 and 2,
//! extrapolated), four or more ROSS's `scipy.interpolate.UnivariateSpline(frequency, y)`: the
//! cubic smoothing spline of FITPACK at the default smoothing `s = m` (squared residuals in SI
//! units summed up to the number of points), fitted over rad/s and extrapolated with its end
//! polynomials ([`crate::model::smoothing_spline`], the same algorithm step by step; checked
//! against scipy in tests/model/ross_bearing_table.rs). It departs from interpolation by about
//! √m N/m or N·s/m: nothing for the main coefficients, a few per cent for coefficients of
//! order 100, and a table whose least-squares cubic is within `s` is that cubic.

use crate::model::overrides::KeyPath;
use crate::model::smoothing_spline::SmoothingSpline;
use crate::model::validate::{Field, Kind};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// Coefficient names, in the order of [`BearingTable::curves`].
pub const COEFFS: [&str; 8] = ["kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz"];

/// One number or one number per speed.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum Coefficient {
    Constant(f64),
    Table(Vec<f64>),
}

impl Default for Coefficient {
    fn default() -> Self {
        Coefficient::Constant(0.0)
    }
}

/// A `[[bearing_table]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BearingTableSpec {
    pub node: usize,
    /// Speeds of the table (r/min), strictly increasing.
    pub speed_rpm: Coefficient,
    #[serde(default)]
    pub kyy: Coefficient,
    #[serde(default)]
    pub kzz: Coefficient,
    #[serde(default)]
    pub kyz: Coefficient,
    #[serde(default)]
    pub kzy: Coefficient,
    #[serde(default)]
    pub cyy: Coefficient,
    #[serde(default)]
    pub czz: Coefficient,
    #[serde(default)]
    pub cyz: Coefficient,
    #[serde(default)]
    pub czy: Coefficient,
}

impl BearingTableSpec {
    /// The table's speeds (r/min).
    pub fn speeds(&self) -> Vec<f64> {
        match &self.speed_rpm {
            Coefficient::Constant(v) => vec![*v],
            Coefficient::Table(v) => v.clone(),
        }
    }

    fn coefficient(&self, name: &str) -> &Coefficient {
        match name {
            "kyy" => &self.kyy,
            "kyz" => &self.kyz,
            "kzy" => &self.kzy,
            "kzz" => &self.kzz,
            "cyy" => &self.cyy,
            "cyz" => &self.cyz,
            "czy" => &self.czy,
            _ => &self.czz,
        }
    }
}

const fn field(key: &'static str, kind: Kind, required: bool) -> Field {
    Field {
        key,
        kind,
        required,
    }
}

/// Schema of a `[[bearing_table]]` entry (the key checks of [`crate::model::load`]).
pub static SCHEMA: &[Field] = &[
    field("node", Kind::Count, true),
    field("speed_rpm", Kind::Numbers, true),
    field("kyy", Kind::Numbers, false),
    field("kzz", Kind::Numbers, false),
    field("kyz", Kind::Numbers, false),
    field("kzy", Kind::Numbers, false),
    field("cyy", Kind::Numbers, false),
    field("czz", Kind::Numbers, false),
    field("cyz", Kind::Numbers, false),
    field("czy", Kind::Numbers, false),
];

/// Physics checks of entry `p`: problems with the key they concern.
pub fn check(t: &BearingTableSpec, p: &KeyPath) -> Vec<(KeyPath, String)> {
    let mut out = Vec::new();
    let s = &t.speeds();
    if s.is_empty() {
        out.push((p.key("speed_rpm"), "must list at least one speed".into()));
    } else if s.iter().any(|v| !v.is_finite() || *v < 0.0) {
        out.push((
            p.key("speed_rpm"),
            "speeds must be finite and non-negative (r/min)".into(),
        ));
    } else if s.windows(2).any(|w| w[1] <= w[0]) {
        out.push((
            p.key("speed_rpm"),
            "speeds must be strictly increasing".into(),
        ));
    }
    for name in COEFFS {
        match t.coefficient(name) {
            Coefficient::Table(v) if v.len() != s.len() => out.push((
                p.key(name),
                format!(
                    "has {} values for {} speeds: give one per speed, or one number",
                    v.len(),
                    s.len()
                ),
            )),
            Coefficient::Table(v) if v.iter().any(|x| !x.is_finite()) => {
                out.push((p.key(name), "values must be finite".into()))
            }
            Coefficient::Constant(x) if !x.is_finite() => {
                out.push((p.key(name), "must be finite".into()))
            }
            _ => {}
        }
    }
    for name in ["kyy", "kzz", "cyy", "czz"] {
        let neg = match t.coefficient(name) {
            Coefficient::Constant(x) => *x < 0.0,
            Coefficient::Table(v) => v.iter().any(|x| *x < 0.0),
        };
        if neg {
            out.push((
                p.key(name),
                "direct coefficients must be non-negative".into(),
            ));
        }
    }
    out
}

/// Interpolation of one coefficient over speed (see the module docs).
#[derive(Debug, Clone)]
pub struct Curve {
    x: Vec<f64>,
    y: Vec<f64>,
    /// ROSS's smoothing spline over rad/s (≥ 4 points).
    spline: Option<SmoothingSpline>,
}

/// r/min to rad/s, the unit ROSS fits its splines in.
fn rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

impl Curve {
    /// The curve through `(x, y)`; `x` strictly increasing, same length, at least one point.
    pub fn new(x: &[f64], y: &[f64]) -> Curve {
        let spline = (x.len() >= 4).then(|| {
            let w: Vec<f64> = x.iter().map(|&r| rad_s(r)).collect();
            SmoothingSpline::fit(&w, y, x.len() as f64)
        });
        Curve {
            x: x.to_vec(),
            y: y.to_vec(),
            spline,
        }
    }

    /// Value at `s` r/min (extrapolated beyond the table with the end pieces).
    pub fn at(&self, s: f64) -> f64 {
        let (x, y) = (&self.x, &self.y);
        if let Some(sp) = &self.spline {
            return sp.at(rad_s(s));
        }
        match x.len() {
            1 => y[0],
            2 => y[0] + (y[1] - y[0]) * (s - x[0]) / (x[1] - x[0]),
            _ => {
                let l = |i: usize, j: usize, k: usize| {
                    (s - x[j]) * (s - x[k]) / ((x[i] - x[j]) * (x[i] - x[k]))
                };
                y[0] * l(0, 1, 2) + y[1] * l(1, 0, 2) + y[2] * l(2, 0, 1)
            }
        }
    }
}

/// A speed-dependent bearing of the model, ready to evaluate.
#[derive(Debug, Clone)]
pub struct BearingTable {
    /// 1-based shaft node.
    pub node: usize,
    /// Global DOF of the node's y and z.
    pub dofs: [usize; 2],
    /// Curves of [`COEFFS`], over r/min.
    pub curves: Vec<Curve>,
}

impl BearingTable {
    /// The table of `spec` at the node whose y DOF is `dof_y` (z is the next one).
    pub fn new(spec: &BearingTableSpec, dof_y: usize) -> BearingTable {
        let s = &spec.speeds();
        let curves = COEFFS
            .iter()
            .map(|name| match spec.coefficient(name) {
                Coefficient::Constant(v) => Curve::new(&s[..1], &[*v]),
                Coefficient::Table(v) => Curve::new(s, v),
            })
            .collect();
        BearingTable {
            node: spec.node,
            dofs: [dof_y, dof_y + 1],
            curves,
        }
    }

    /// `(K, C)` 2×2 on `(y, z)` at spin `omega` (rad/s).
    pub fn at(&self, omega: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let rpm = omega * 30.0 / std::f64::consts::PI;
        let v: Vec<f64> = self.curves.iter().map(|c| c.at(rpm)).collect();
        ([[v[0], v[1]], [v[2], v[3]]], [[v[4], v[5]], [v[6], v[7]]])
    }

    /// Adds `K_b(Ω)` to `k` and `C_b(Ω)` to `c`.
    pub fn add_to(&self, omega: f64, k: &mut Mat<f64>, c: &mut Mat<f64>) {
        let (kb, cb) = self.at(omega);
        for a in 0..2 {
            for b in 0..2 {
                k[(self.dofs[a], self.dofs[b])] += kb[a][b];
                c[(self.dofs[a], self.dofs[b])] += cb[a][b];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_by_length_reproduce_their_polynomials() {
        let cubic = |s: f64| 2.0 - 0.3 * s + 0.05 * s * s - 0.004 * s.powi(3);
        let xs = [0.0, 1.0, 2.5, 4.0, 4.5, 7.0];
        let ys: Vec<f64> = xs.iter().map(|&s| cubic(s)).collect();
        let c = Curve::new(&xs, &ys);
        // Not-a-knot splines reproduce cubics exactly, extrapolation included. Measured: 4e-15.
        for s in [-1.0, 0.3, 2.0, 3.9, 5.5, 9.0] {
            assert!(
                (c.at(s) - cubic(s)).abs() < 1e-12,
                "{s}: {}",
                c.at(s) - cubic(s)
            );
        }
        let quad = |s: f64| 1.0 + 2.0 * s - 0.5 * s * s;
        let c = Curve::new(&xs[..3], &[quad(0.0), quad(1.0), quad(2.5)]);
        for s in [-2.0, 0.7, 3.0] {
            assert!((c.at(s) - quad(s)).abs() < 1e-12);
        }
        let c = Curve::new(&[1.0, 3.0], &[10.0, 20.0]);
        assert_eq!(c.at(2.0), 15.0);
        assert_eq!(c.at(5.0), 30.0);
        assert_eq!(Curve::new(&[1.0], &[7.0]).at(100.0), 7.0);
    }

    #[test]
    fn spline_interpolates_non_polynomial_data() {
        let xs: Vec<f64> = (0..9).map(|i| 400.0 + 90.0 * i as f64).collect();
        let ys: Vec<f64> = xs.iter().map(|x| 1e8 * (1.0 + (x / 300.0).sin())).collect();
        let c = Curve::new(&xs, &ys);
        for (x, y) in xs.iter().zip(&ys) {
            // Measured: 1.5e-8 of 1e8 (round-off of the dense solve).
            assert!((c.at(*x) - y).abs() < 1e-6 * 1e8, "{x}");
        }
    }
}
