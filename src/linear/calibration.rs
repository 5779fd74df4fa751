//! A case's model with its Rayleigh damping resolved: the corrected seed Eq. 7
//! ([`rayleigh_coefficients`]) at the case's `n1_rpm`, `n2_rpm`, or at the model's own first two
//! critical speeds when they are not given, which is why this lives in `linear` (the model layer
//! does not compute critical speeds).

use super::critical::critical_speeds;
use crate::error::{Error, Result};
use crate::model::{rayleigh_coefficients, Case, Model, Rayleigh};

impl Model {
    /// Build a model from a case, its `[damping]` resolved (see the module documentation).
    /// The case should have been validated ([`crate::model::load`]); this still refuses what
    /// it cannot build, without panicking.
    pub fn from_case(case: &Case) -> Result<Model> {
        Model::with_rayleigh(case, |m| resolve_rayleigh(case, m))
    }
}

/// The Rayleigh coefficients a case asks for (none: the undamped `α = β = 0`).
fn resolve_rayleigh(case: &Case, model: &Model) -> Result<Rayleigh> {
    let Some(d) = &case.damping else {
        return Ok(model.rayleigh);
    };
    if let Some(r) = &d.rayleigh {
        let (n1, n2) = match (r.n1_rpm, r.n2_rpm) {
            (Some(a), Some(b)) => (a, b),
            _ => {
                let crit = critical_speeds(model, 0.0, 1.0e5)?;
                if crit.len() < 2 {
                    return Err(Error::input(
                        "damping.rayleigh: the model has fewer than two critical speeds below \
                         100000 r/min; give n1_rpm and n2_rpm",
                    ));
                }
                (r.n1_rpm.unwrap_or(crit[0]), r.n2_rpm.unwrap_or(crit[1]))
            }
        };
        if !(n2 > n1 && n1 > 0.0) {
            return Err(Error::input(format!(
                "damping.rayleigh: need 0 < n1 < n2, got {n1} and {n2} r/min"
            )));
        }
        let (alpha, beta) = rayleigh_coefficients(n1, n2, r.xi1, r.xi2);
        return Ok(Rayleigh {
            alpha,
            beta,
            fitted: Some([n1, n2, r.xi1, r.xi2]),
        });
    }
    Ok(Rayleigh {
        alpha: d.alpha.unwrap_or(0.0),
        beta: d.beta.unwrap_or(0.0),
        fitted: None,
    })
}
