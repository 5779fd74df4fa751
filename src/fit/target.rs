//! Fit targets: named linear quantities of a model, parsed from `NAME=VALUE[±SIGMA]`, and
//! evaluated with the public linear API ([`crate::linear`]).
//!
//! | name | quantity | unit |
//! |---|---|---|
//! | `critical[k]` | k-th critical speed, as `rotorfault critical` reports it | r/min |
//! | `mode[k]@RPM` | damped frequency of the k-th forward resonant mode at RPM | Hz |
//! | `damping[k]@RPM` | damping ratio of that mode | – |
//! | `peak_rpm[k]@NODE` | speed of the k-th peak of the unbalance response at NODE | r/min |
//! | `peak_amplitude[k]@NODE` | amplitude (0-peak) of that peak | m |
//!
//! `[k]` is 1-based and defaults to 1 for the peaks; `@NODE` defaults to the node of the first
//! `[[unbalance]]`. SIGMA is absolute, in the target's unit, or relative with `%`
//! (`critical[1]=1680±0.5%`); without it, 1 % of |VALUE|. `+-` stands for `±`.

use crate::error::{Error, Result};
use crate::linear::{self, Extent, ModalBasis, Whirl};
use crate::model::case::Direction;
use crate::model::{LinearSupport, Model};

const RPM: f64 = std::f64::consts::PI / 30.0;

/// Default relative sigma when a target gives none.
pub const DEFAULT_RELATIVE_SIGMA: f64 = 0.01;

/// What a target measures.
#[derive(Debug, Clone, PartialEq)]
pub enum Quantity {
    Critical { k: usize },
    Mode { k: usize, rpm: f64 },
    Damping { k: usize, rpm: f64 },
    PeakRpm { k: usize, node: Option<usize> },
    PeakAmplitude { k: usize, node: Option<usize> },
}

/// One measured value to match.
#[derive(Debug, Clone)]
pub struct Target {
    /// The name as written (`critical[1]`).
    pub name: String,
    pub quantity: Quantity,
    pub value: f64,
    /// Standard deviation in the target's unit (> 0).
    pub sigma: f64,
    /// True if the sigma was not given (1 % of the value).
    pub default_sigma: bool,
}

const FORMS: &str = "critical[k], mode[k]@RPM, damping[k]@RPM, peak_rpm[k]@NODE, \
                     peak_amplitude[k]@NODE";

/// Parses `NAME=VALUE[±SIGMA]`.
pub fn parse_target(spec: &str) -> Result<Target> {
    let bad = |why: String| Error::input(format!("--target {spec}: {why}"));
    let (name, rest) = spec
        .split_once('=')
        .ok_or_else(|| bad("expected NAME=VALUE[±SIGMA]".into()))?;
    let name = name.trim();
    let quantity = parse_name(name).map_err(bad)?;
    let rest = rest.replace("+-", "±");
    let (v, s) = match rest.split_once('±') {
        Some((v, s)) => (v.trim(), Some(s.trim())),
        None => (rest.trim(), None),
    };
    let value: f64 = v
        .parse()
        .map_err(|_| bad(format!("value `{v}` is not a number")))?;
    if !value.is_finite() {
        return Err(bad("value must be finite".into()));
    }
    let (sigma, default_sigma) = match s {
        None => (DEFAULT_RELATIVE_SIGMA * value.abs(), true),
        Some(s) => {
            let (num, rel) = match s.strip_suffix('%') {
                Some(n) => (n.trim(), true),
                None => (s, false),
            };
            let x: f64 = num
                .parse()
                .map_err(|_| bad(format!("sigma `{s}` is not a number")))?;
            (if rel { x / 100.0 * value.abs() } else { x }, false)
        }
    };
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(bad(format!(
            "sigma must be positive and finite, got {sigma} (a zero VALUE needs an absolute ±SIGMA)"
        )));
    }
    Ok(Target {
        name: name.to_string(),
        quantity,
        value,
        sigma,
        default_sigma,
    })
}

/// `base[k]@at` split into its parts.
fn split_name(name: &str) -> std::result::Result<(&str, Option<usize>, Option<&str>), String> {
    let (head, at) = match name.split_once('@') {
        Some((h, a)) => (h, Some(a.trim())),
        None => (name, None),
    };
    let (base, k) = match head.split_once('[') {
        Some((b, idx)) => {
            let idx = idx
                .strip_suffix(']')
                .ok_or_else(|| format!("`{name}`: unclosed `[`"))?;
            let k: usize = idx
                .trim()
                .parse()
                .map_err(|_| format!("`{name}`: index `{idx}` is not a positive integer"))?;
            if k == 0 {
                return Err(format!("`{name}`: indices are 1-based"));
            }
            (b.trim(), Some(k))
        }
        None => (head.trim(), None),
    };
    Ok((base, k, at))
}

fn parse_name(name: &str) -> std::result::Result<Quantity, String> {
    let (base, k, at) = split_name(name)?;
    let need_k = || k.ok_or_else(|| format!("`{name}`: give the mode, e.g. `{base}[1]`"));
    let rpm = || -> std::result::Result<f64, String> {
        let a = at.ok_or_else(|| format!("`{name}`: give the speed, e.g. `{base}[1]@3000`"))?;
        let v: f64 = a
            .parse()
            .map_err(|_| format!("`{name}`: speed `{a}` is not a number"))?;
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!(
                "`{name}`: speed must be a finite, non-negative r/min"
            ));
        }
        Ok(v)
    };
    let node = || -> std::result::Result<Option<usize>, String> {
        at.map(|a| {
            a.parse::<usize>()
                .map_err(|_| format!("`{name}`: node `{a}` is not a positive integer"))
        })
        .transpose()
    };
    match base {
        "critical" => {
            if at.is_some() {
                return Err(format!("`{name}`: a critical speed takes no `@`"));
            }
            Ok(Quantity::Critical { k: need_k()? })
        }
        "mode" => Ok(Quantity::Mode {
            k: need_k()?,
            rpm: rpm()?,
        }),
        "damping" => Ok(Quantity::Damping {
            k: need_k()?,
            rpm: rpm()?,
        }),
        "peak_rpm" => Ok(Quantity::PeakRpm {
            k: k.unwrap_or(1),
            node: node()?,
        }),
        "peak_amplitude" => Ok(Quantity::PeakAmplitude {
            k: k.unwrap_or(1),
            node: node()?,
        }),
        other => {
            let hint = crate::model::validate::suggest(
                other,
                ["critical", "mode", "damping", "peak_rpm", "peak_amplitude"],
            )
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
            Err(format!("unknown target `{other}`; {hint}known: {FORMS}"))
        }
    }
}

/// How the linear quantities are computed.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Regime of looseness supports (as `--regime`).
    pub support: LinearSupport,
    /// Speed grid of unbalance responses (r/min); peaks are refined between grid points.
    pub speeds_rpm: Vec<f64>,
    /// Direction of unbalance responses.
    pub direction: Direction,
}

/// Checks node and index ranges that do not depend on the fitted parameters.
pub fn check_targets(model: &Model, targets: &[Target], default_node: Option<usize>) -> Result<()> {
    for t in targets {
        let node = match t.quantity {
            Quantity::PeakRpm { node, .. } | Quantity::PeakAmplitude { node, .. } => {
                node.or(default_node).ok_or_else(|| {
                    Error::input(format!(
                        "--target {}: no @NODE and the case has no [[unbalance]] to default to",
                        t.name
                    ))
                })?
            }
            _ => continue,
        };
        if node == 0 || node > model.n_nodes() {
            return Err(Error::input(format!(
                "--target {}: node {node} out of range 1..={}",
                t.name,
                model.n_nodes()
            )));
        }
    }
    Ok(())
}

/// Model values of every target, in order.
pub fn evaluate(
    model: &Model,
    targets: &[Target],
    ev: &Evaluation,
    default_node: Option<usize>,
) -> Result<Vec<f64>> {
    let crit = critical_needed(model, targets, ev)?;
    targets
        .iter()
        .map(|t| match t.quantity {
            Quantity::Critical { k } => Ok(crit[k - 1]),
            Quantity::Mode { k, rpm } => Ok(forward_mode(model, k, rpm, ev)?.0),
            Quantity::Damping { k, rpm } => Ok(forward_mode(model, k, rpm, ev)?.1),
            Quantity::PeakRpm { k, node } => Ok(peak(model, k, node, default_node, ev)?.0),
            Quantity::PeakAmplitude { k, node } => Ok(peak(model, k, node, default_node, ev)?.1),
        })
        .collect()
}

/// The critical speeds up to the highest index asked for: searched below 1.5× the largest
/// critical target, the range doubled (up to 64×) until enough are found.
fn critical_needed(model: &Model, targets: &[Target], ev: &Evaluation) -> Result<Vec<f64>> {
    let mut kmax = 0;
    let mut vmax = 0.0f64;
    for t in targets {
        if let Quantity::Critical { k } = t.quantity {
            kmax = kmax.max(k);
            vmax = vmax.max(t.value.abs());
        }
    }
    if kmax == 0 {
        return Ok(Vec::new());
    }
    let mut hi = (1.5 * vmax).max(1000.0);
    for _ in 0..7 {
        let c = linear::critical_speeds_with(model, 1.0, hi, ev.support)?;
        if c.len() >= kmax {
            return Ok(c);
        }
        hi *= 2.0;
    }
    Err(Error::numerical(format!(
        "the model has fewer than {kmax} critical speeds below {:.0} r/min",
        hi / 2.0
    )))
}

/// (frequency Hz, damping ratio) of the k-th forward resonant mode at `rpm`.
fn forward_mode(model: &Model, k: usize, rpm: f64, ev: &Evaluation) -> Result<(f64, f64)> {
    // Forward and backward modes alternate: 2k + 4 resonant modes hold the k-th forward one
    // unless the model has fewer.
    let extent = Extent::Lowest(2 * k + 4);
    let basis = ModalBasis::truncated_for(model, ev.support, extent)?;
    let m = basis.modal(rpm * RPM, extent)?;
    let found = m
        .resonant()
        .filter(|md| md.whirl == Whirl::Forward)
        .nth(k - 1)
        .map(|md| (md.frequency_hz, md.damping_ratio));
    found.ok_or_else(|| {
        Error::numerical(format!(
            "the model has fewer than {k} forward resonant modes at {rpm} r/min"
        ))
    })
}

/// (speed r/min, amplitude m) of the k-th peak of the unbalance response.
fn peak(
    model: &Model,
    k: usize,
    node: Option<usize>,
    default_node: Option<usize>,
    ev: &Evaluation,
) -> Result<(f64, f64)> {
    let node = node
        .or(default_node)
        .ok_or_else(|| Error::input("a peak target needs @NODE"))?;
    let dof = model.dir_dof(node, ev.direction);
    let resp = linear::unbalance_response(model, &ev.speeds_rpm, dof, ev.support, None)?;
    resp.peaks
        .get(k - 1)
        .map(|p| (p.speed_rpm, p.amplitude))
        .ok_or_else(|| {
            Error::numerical(format!(
                "the unbalance response at node {node} has {} peak(s) on the speed grid, not {k}",
                resp.peaks.len()
            ))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse() {
        let t = parse_target("critical[2]=6450±10").unwrap();
        assert_eq!(t.quantity, Quantity::Critical { k: 2 });
        assert_eq!((t.value, t.sigma), (6450.0, 10.0));
        let t = parse_target("mode[1]@3000=28.5+-0.5%").unwrap();
        assert_eq!(t.quantity, Quantity::Mode { k: 1, rpm: 3000.0 });
        assert!((t.sigma - 0.1425).abs() < 1e-12);
        let t = parse_target("peak_rpm=1700").unwrap();
        assert_eq!(t.quantity, Quantity::PeakRpm { k: 1, node: None });
        assert!(t.default_sigma && (t.sigma - 17.0).abs() < 1e-12);
        let t = parse_target("peak_amplitude[2]@19=1e-4±1e-5").unwrap();
        assert_eq!(
            t.quantity,
            Quantity::PeakAmplitude {
                k: 2,
                node: Some(19)
            }
        );
    }

    #[test]
    fn bad_names_are_explained() {
        let e = |s: &str| parse_target(s).unwrap_err().to_string();
        assert!(e("critcal[1]=1").contains("did you mean `critical`"));
        assert!(e("critical=1").contains("give the mode"));
        assert!(e("critical[0]=1").contains("1-based"));
        assert!(e("mode[1]=1").contains("give the speed"));
        assert!(e("critical[1]=abc").contains("not a number"));
        assert!(e("critical[1]=1±0").contains("sigma must be positive"));
        assert!(e("critical[1]").contains("NAME=VALUE"));
    }
}
