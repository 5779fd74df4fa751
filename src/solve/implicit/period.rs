//! One period of the implicit integrator with its monodromy matrix: the map that shooting on a
//! smooth (or non-smooth but not piecewise-affine) system solves.
//!
//! The map `x₀ ↦ φ_P(t₀, x₀)` is the integrator's own numerical flow over `P`: adaptive Radau
//! IIA steps on quantised lengths `2^{ℓ/4}` (so that a small change of `x₀` keeps the step
//! sequence, and the map is smooth in `x₀` between the rare changes of one step's level), the
//! end state from the quintic Hermite dense output at `t₀ + P`. Its Jacobian is the discrete
//! tangent of the same steps ([`super::ImplicitStepper::set_tangents`]) carried for the `2n`
//! columns of the identity, with the saltation map at located mode switches: the derivative
//! of the numerical map itself, not of the exact flow, so that Newton converges on it to the
//! map's own noise (the stage iteration stops at 3 % of the step tolerance).
//!
//! Its accuracy as the exact monodromy is the integrator's: the multipliers inherit the
//! global error of the flow, `O(rtol)` relative for multipliers of modulus near 1
//! (tests/analysis/continue_smooth.rs measures it on a linear system against `exp(λT)`).

use super::{ImplicitOptions, ImplicitStepper, NonlinearSystem};
use crate::error::{Error, Result};
use crate::solve::{StepEvent, StepOptions};
use faer::Mat;

/// The result of [`period_map`].
#[derive(Debug, Clone)]
pub struct PeriodRun {
    /// `φ_P(t₀, x₀)`.
    pub end: Vec<f64>,
    /// The states `[u; v]` at `t₀ + k·dt`, `k = 1..=steps`, one after the other.
    pub samples: Vec<f64>,
    /// Mode switches over the period.
    pub switches: usize,
    /// `∂φ_P/∂x₀` (2n × 2n) when asked for.
    pub monodromy: Option<Mat<f64>>,
}

/// Run `sys` from `x0` at `t0` over `steps` output steps of `dt` (one orbit period), recording
/// the state at each, with the monodromy matrix when `monodromy` (module documentation).
/// Errors: [`Error::Numerical`] when the integrator fails or the tangent is dropped (a grazing
/// switch on a force jump: the monodromy is unbounded there).
pub fn period_map(
    sys: &NonlinearSystem,
    io: &ImplicitOptions,
    step: &StepOptions,
    t0: f64,
    x0: &[f64],
    steps: u64,
    monodromy: bool,
) -> Result<PeriodRun> {
    let nn = 2 * sys.n();
    let mut st = ImplicitStepper::new(sys, io, step, t0, x0)?;
    if monodromy {
        st.set_tangents(&Mat::<f64>::identity(nn, nn));
    }
    let mut x = vec![0.0; nn];
    let mut samples = Vec::with_capacity(nn * steps as usize);
    let mut switches = 0;
    while st.sample_index() < steps {
        match st.step()? {
            StepEvent::Switch { .. } => switches += 1,
            StepEvent::Sample { .. } => {
                st.state(&mut x);
                samples.extend_from_slice(&x);
            }
        }
    }
    let monodromy = match monodromy {
        false => None,
        true => match st.tangent_matrix_at_output() {
            Some(phi) => Some(phi),
            None => {
                return Err(Error::numerical(format!(
                    "monodromy matrix undefined: {}",
                    st.tangent_lost().unwrap_or("no tangent")
                )))
            }
        },
    };
    Ok(PeriodRun {
        end: x,
        samples,
        switches,
        monodromy,
    })
}
