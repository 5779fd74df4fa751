//! The seed paper's studies (§3.1–3.2, Figs. 4–16, Table 4) on the reconstructed rig.
//!
//! Six studies: for each loading condition (1: unbalances 0°/0° at 1680 r/min; 2: 0°/180° at
//! 6450 r/min) the bolt stiffness λ = log10(k_b1/2) inside the clearance (δ1 = ∞), λ with the
//! clearance δ1 = 1 mm, and the speed ratio γ = ω/ω_n1 (ω_n1 = 1680 r/min) at λ = 4. Parameter
//! values are exactly the seed's (Tables 2 and 3); the seed's verdicts are those of Table 4.

use crate::error::{Error, Result};
use crate::model::{load_case_str, Model};
use crate::run::{run_point, RunResult, RunSpec};
use serde::Serialize;

/// The shipped case text.
pub const CASE_TEXT: &str = include_str!("../../cases/ma2013.toml");

/// Seed Table 2: λ and c_b1 (N·s/m); k_b1 = 2·10^λ N/m.
pub const TABLE2: [(f64, f64); 9] = [
    (8.0, 2000.0),
    (7.0, 1000.0),
    (6.0, 500.0),
    (5.0, 250.0),
    (4.0, 125.0),
    (3.0, 62.5),
    (2.0, 31.25),
    (1.0, 15.63),
    (0.0, 7.81),
];

/// c_b1 for any λ: the Table 2 law c_b1 = 7.8125·2^λ (Table 2 rounds to 15.63 and 7.81).
pub fn cb1_of_lambda(lambda: f64) -> f64 {
    TABLE2
        .iter()
        .find(|(l, _)| *l == lambda)
        .map(|(_, c)| *c)
        .unwrap_or(7.8125 * 2f64.powf(lambda))
}

/// What a study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StudyKind {
    /// λ inside the clearance (δ1 = ∞).
    Lambda,
    /// λ with δ1 = 1 mm.
    LambdaClearance,
    /// γ = ω/ω_n1 at λ = 4.
    Gamma,
}

impl StudyKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            StudyKind::Lambda => "lambda",
            StudyKind::LambdaClearance => "lambda-clearance",
            StudyKind::Gamma => "gamma",
        }
    }
}

/// One study of the seed.
#[derive(Debug, Clone)]
pub struct Study {
    pub id: &'static str,
    pub condition: u8,
    pub kind: StudyKind,
    /// Seed figure numbers: spectrum cascade with orbits, Poincaré maps.
    pub fig_cascade: u8,
    pub fig_poincare: u8,
    /// Parameter values and the seed's verdict (Table 4; `None` where it states none).
    pub points: Vec<(f64, Option<&'static str>)>,
    /// The seed's frequency features for each verdict group (Table 4), by value.
    pub features: fn(f64) -> &'static str,
}

/// First critical speed of the seed (r/min), the reference of γ.
pub const N1: f64 = 1680.0;
/// Second critical speed of the seed (r/min).
pub const N2: f64 = 6450.0;

fn feat_c1_lambda(l: f64) -> &'static str {
    match l as i32 {
        3 => "1X/2, 1X, 3X/2, etc.",
        2 => "continuous spectra",
        1 | 0 => "1X",
        _ => "1X, 2X, 3X, etc.",
    }
}
fn feat_c2_lambda(l: f64) -> &'static str {
    match l as i32 {
        4 => "1X/4, 1X/2, 3X/4, etc.",
        3 | 2 => "continuous spectra",
        1 | 0 => "1X",
        _ => "1X, 2X, 3X, etc.",
    }
}
fn feat_c1_clear(_: f64) -> &'static str {
    "continuous spectra"
}
fn feat_c2_clear(_: f64) -> &'static str {
    "1X, 2X, 3X and combination frequencies"
}
fn feat_c1_gamma(g: f64) -> &'static str {
    match (g * 2.0) as i32 {
        1..=4 => "1X, 2X, 3X, etc.",
        7 => "continuous spectra",
        9 => "1X/10, 1X/5, 3X/10, etc.",
        11 => "1X/6, 1X/3, 1X/2, etc.",
        6 | 8 | 10 | 12 => "1X/γ, 2X/γ, etc.",
        _ => "not stated",
    }
}
fn feat_c2_gamma(g: f64) -> &'static str {
    match (g * 2.0) as i32 {
        1..=4 => "1X, 2X, 3X, etc.",
        5 => "1X/8, 1X/4, 3X/8, etc.",
        6 | 8 => "1X/4, 1X/2, 3X/4, etc.",
        7 | 12 => "continuous spectra",
        9 => "1X/10, 1X/5, 3X/10, etc.",
        10 => "1X/16, 1X/8, 3X/16, etc.",
        11 => "1X/6, 1X/3, 1X/2, etc.",
        _ => "not stated",
    }
}

/// The six studies with the seed's parameter values and Table 4 verdicts.
pub fn studies() -> Vec<Study> {
    let lam = |v: &[(f64, &'static str)]| v.iter().map(|&(x, s)| (x, Some(s))).collect();
    vec![
        Study {
            id: "c1-lambda",
            condition: 1,
            kind: StudyKind::Lambda,
            fig_cascade: 5,
            fig_poincare: 6,
            points: lam(&[
                (8.0, "P1"),
                (7.0, "P1"),
                (6.0, "P1"),
                (5.0, "P1"),
                (4.0, "P1"),
                (3.0, "P2"),
                (2.0, "chaotic"),
                (1.0, "P1"),
                (0.0, "P1"),
            ]),
            features: feat_c1_lambda,
        },
        Study {
            id: "c1-lambda-clearance",
            condition: 1,
            kind: StudyKind::LambdaClearance,
            fig_cascade: 7,
            fig_poincare: 8,
            points: lam(&[
                (3.0, "chaotic"),
                (2.0, "chaotic"),
                (1.0, "chaotic"),
                (0.0, "chaotic"),
            ]),
            features: feat_c1_clear,
        },
        Study {
            id: "c1-gamma",
            condition: 1,
            kind: StudyKind::Gamma,
            fig_cascade: 9,
            fig_poincare: 10,
            points: vec![
                (0.5, Some("P1")),
                (1.0, Some("P1")),
                (1.5, Some("P1")),
                (2.0, Some("P1")),
                (2.5, None),
                (3.0, Some("P3")),
                (3.5, Some("chaotic")),
                (4.0, Some("P4")),
                (4.5, Some("P10")),
                (5.0, Some("P5")),
                (5.5, Some("P6")),
                (6.0, Some("P6")),
            ],
            features: feat_c1_gamma,
        },
        Study {
            id: "c2-lambda",
            condition: 2,
            kind: StudyKind::Lambda,
            fig_cascade: 11,
            fig_poincare: 12,
            points: lam(&[
                (8.0, "P1"),
                (7.0, "P1"),
                (6.0, "P1"),
                (5.0, "P1"),
                (4.0, "P4"),
                (3.0, "chaotic"),
                (2.0, "chaotic"),
                (1.0, "P1"),
                (0.0, "P1"),
            ]),
            features: feat_c2_lambda,
        },
        Study {
            id: "c2-lambda-clearance",
            condition: 2,
            kind: StudyKind::LambdaClearance,
            fig_cascade: 13,
            fig_poincare: 14,
            points: lam(&[
                (4.0, "quasi-periodic"),
                (3.0, "quasi-periodic"),
                (2.0, "quasi-periodic"),
                (1.0, "quasi-periodic"),
                (0.0, "quasi-periodic"),
            ]),
            features: feat_c2_clear,
        },
        Study {
            id: "c2-gamma",
            condition: 2,
            kind: StudyKind::Gamma,
            fig_cascade: 15,
            fig_poincare: 16,
            points: vec![
                (0.5, Some("P1")),
                (1.0, Some("P1")),
                (1.5, Some("P1")),
                (2.0, Some("P1")),
                (2.5, Some("P8")),
                (3.0, Some("P4")),
                (3.5, Some("chaotic")),
                (4.0, Some("P4")),
                (4.5, Some("P10")),
                (5.0, Some("P16")),
                (5.5, Some("P6")),
                (6.0, Some("chaotic")),
            ],
            features: feat_c2_gamma,
        },
    ]
}

impl Study {
    /// The `--set` overrides of one parameter value, and the running speed (r/min).
    pub fn overrides(&self, value: f64) -> (Vec<String>, f64) {
        let mut sets = Vec::new();
        if self.condition == 2 {
            sets.push("unbalance[1].phase_deg=180".to_string());
        }
        let base_speed = if self.condition == 1 { N1 } else { N2 };
        let (lambda, clearance, speed) = match self.kind {
            StudyKind::Lambda => (value, "inf".to_string(), base_speed),
            StudyKind::LambdaClearance => (value, "1e-3".to_string(), base_speed),
            StudyKind::Gamma => (4.0, "inf".to_string(), value * N1),
        };
        sets.push(format!(
            "pedestal[0].support.kb1={:e}",
            2.0 * 10f64.powf(lambda)
        ));
        sets.push(format!(
            "pedestal[0].support.cb1={:e}",
            cb1_of_lambda(lambda)
        ));
        sets.push(format!("pedestal[0].support.clearance={clearance}"));
        (sets, speed)
    }

    /// Axis label of the study's parameter.
    pub fn param_label(&self) -> &'static str {
        match self.kind {
            StudyKind::Gamma => "γ = ω/ω_n1",
            _ => "λ = log10(k_b1/2)",
        }
    }
}

/// Choices the seed leaves open, applied on top of every study point.
#[derive(Debug, Clone, Default)]
pub struct Variant {
    /// Extra overrides, e.g. `gravity.enabled=false` or `pedestal[0].support.model=full`.
    pub sets: Vec<String>,
}

/// Build the model of one study point.
pub fn model_for(study: &Study, value: f64, variant: &Variant) -> Result<(Model, f64)> {
    let (mut sets, speed) = study.overrides(value);
    sets.extend(variant.sets.iter().cloned());
    let case = load_case_str(CASE_TEXT, "cases/ma2013.toml", &sets)?;
    Ok((Model::from_case(&case)?, speed))
}

/// One point's result, or why it failed.
pub struct PointOutcome {
    pub value: f64,
    pub speed_rpm: f64,
    pub result: std::result::Result<RunResult, Error>,
}

/// Run all points of a study (in parallel; results in the study's order).
pub fn run_study(study: &Study, variant: &Variant, base: &RunSpec) -> Vec<PointOutcome> {
    use rayon::prelude::*;
    study
        .points
        .par_iter()
        .map(|&(value, _)| {
            let built = model_for(study, value, variant);
            match built {
                Ok((model, speed)) => {
                    let mut spec = base.clone();
                    spec.speed_rpm = speed;
                    PointOutcome {
                        value,
                        speed_rpm: speed,
                        result: run_point(&model, &spec),
                    }
                }
                // The speed is known without the model (never a NaN for "unknown").
                Err(e) => PointOutcome {
                    value,
                    speed_rpm: study.overrides(value).1,
                    result: Err(e),
                },
            }
        })
        .collect()
}

/// A row of the side-by-side Table 4.
#[derive(Debug, Clone, Serialize)]
pub struct Table4Row {
    pub condition: u8,
    pub study: &'static str,
    pub value: f64,
    pub speed_rpm: f64,
    pub seed: Option<&'static str>,
    pub seed_features: &'static str,
    pub ours: String,
    pub agree: Option<bool>,
    pub reason: String,
    pub lyapunov_per_rev: Option<f64>,
    pub zero_one_k: Option<f64>,
    pub distinct_poincare_points: Option<usize>,
    pub dominant_lines: String,
    /// The model that ran (`None` for a failed run).
    pub model: Option<crate::solve::reduce::ModelInfo>,
    /// Why the verdict is borderline ([`BORDERLINE`]): the full model's own verdict is not
    /// robust there, so a difference between `--reduce auto` and `off` is expected.
    pub borderline: Option<&'static str>,
    /// Why a value of a run that succeeded is missing (`null` in the JSON, an empty cell in the
    /// CSV): `"lyapunov_per_rev: …"`, `"zero_one_k: …"`. A failed run's `reason` says why.
    pub missing: Vec<String>,
}

/// Points of Table 4 whose verdict is **borderline**: the full model's own verdict moves under a
/// relative change of the start of 1e-12 … 1e-9, far below the reduced model's certified error
/// (~7e-7), so neither the reduced model nor a rebuild of the full one can be expected to
/// reproduce it (session 6 measurements; checked by
/// `tests/reduce/reduce_reproduce.rs::the_other_differing_points_are_borderline_for_the_full_model`
/// and `where_verdicts_differ_the_full_model_is_not_robust_either`). `(study id, value, why)`.
pub const BORDERLINE: &[(&str, f64, &str)] = &[
    (
        "c1-lambda",
        1.0,
        "a stable P1 orbit coexists with a chaotic attractor and the start lies on the boundary \
         of their basins: the full model reads transient, chaotic or P1 under 1e-12 changes of \
         the start",
    ),
    (
        "c1-lambda-clearance",
        1.0,
        "a long transient whose end moves: the full model's verdict changes under 1e-9 changes \
         of the start",
    ),
    (
        "c2-gamma",
        5.0,
        "the Lyapunov exponent sits on the edge of the zero band: the full model reads \
         undetermined, transient or quasi-periodic under 1e-12 changes of the start",
    ),
];

/// Why the verdict of `study` at `value` is borderline ([`BORDERLINE`]), if it is.
pub fn borderline(study: &str, value: f64) -> Option<&'static str> {
    BORDERLINE
        .iter()
        .find(|&&(id, v, _)| id == study && v == value)
        .map(|&(_, _, why)| why)
}

/// Why the run's Lyapunov exponent and 0–1 result are missing, where they are.
fn missing_of(r: &RunResult) -> Vec<String> {
    let warned = |key: &str| r.warnings.iter().find(|w| w.contains(key)).cloned();
    let mut out = Vec::new();
    if r.lyapunov.is_none() {
        let why = r
            .lyapunov_undefined
            .as_ref()
            .map(|w| format!("undefined: {w}"))
            .or_else(|| warned("Lyapunov"))
            .unwrap_or_else(|| "not computed".into());
        out.push(format!("lyapunov_per_rev: {why}"));
    }
    if r.evidence.zero_one.is_none() {
        let why = warned("0–1").unwrap_or_else(|| "not run".into());
        out.push(format!("zero_one_k: {why}"));
    }
    out
}

/// Table 4 rows of a study's outcomes.
pub fn table4_rows(study: &Study, outcomes: &[PointOutcome]) -> Vec<Table4Row> {
    study
        .points
        .iter()
        .zip(outcomes)
        .map(|(&(value, seed), o)| {
            let (ours, reason, lyap, k, distinct, lines, missing) = match &o.result {
                Ok(r) => (
                    r.classification.verdict.to_string(),
                    r.classification.reason.clone(),
                    r.lyapunov.map(|l| l.per_rev),
                    r.evidence.zero_one.as_ref().map(|z| z.k),
                    Some(r.evidence.poincare.distinct),
                    dominant_lines(r),
                    missing_of(r),
                ),
                Err(e) => (
                    "failed".into(),
                    e.to_string(),
                    None,
                    None,
                    None,
                    String::new(),
                    Vec::new(),
                ),
            };
            Table4Row {
                condition: study.condition,
                study: study.kind.as_str(),
                value,
                speed_rpm: o.speed_rpm,
                seed,
                seed_features: (study.features)(value),
                agree: seed.map(|s| s == ours),
                ours,
                reason,
                lyapunov_per_rev: lyap,
                zero_one_k: k,
                distinct_poincare_points: distinct,
                dominant_lines: lines,
                model: o.result.as_ref().ok().map(|r| r.model.clone()),
                borderline: borderline(study.id, value),
                missing,
            }
        })
        .collect()
}

/// The strongest spectral lines of y, as order labels ("1X, 2X, 1X/2").
pub fn dominant_lines(r: &RunResult) -> String {
    let mut peaks = r.spectrum_y.peaks(0.05);
    peaks.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
    peaks
        .iter()
        .take(5)
        .map(|p| crate::plot::order_label(p.order))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every borderline mark names a point of a study (a renamed study or a moved value would
    /// otherwise drop the mark silently), and no other point is marked.
    #[test]
    fn borderline_marks_name_table4_points() {
        let all = studies();
        for &(id, value, _) in BORDERLINE {
            let s = all.iter().find(|s| s.id == id).expect(id);
            assert!(s.points.iter().any(|p| p.0 == value), "{id} {value}");
        }
        let marked: usize = all
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .filter(|p| borderline(s.id, p.0).is_some())
                    .count()
            })
            .sum();
        assert_eq!(marked, 3);
    }
}
