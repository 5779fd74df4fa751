//! Exact tangent dynamics: monodromy matrices and the largest Lyapunov exponent.
//!
//! Inside a regime a perturbation obeys `δẋ = A_r δx`, so it is propagated exactly by
//! `e^{A_r τ} = V e^{Λτ} V⁻¹` (in the modal coordinates of the regime, elementwise). At a switch
//! on `h(x) = wᵀu − τ = 0` (normal `n = [w; 0]`, state continuous, field discontinuous) the
//! perturbation jumps by the saltation matrix (Aizerman & Gantmacher 1958; Leine & Nijmeijer,
//! *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*, 2004, §3.3)
//!
//! ```text
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻),   f⁺ − f⁻ = [0; −M⁻¹ w Δ(k s + c ṡ + f0)],   nᵀ f⁻ = ṡ.
//! ```
//!
//! Where the restoring force is continuous the jump is `−M⁻¹wΔc ṡ` and `S = I − [0; M⁻¹wΔc][wᵀ 0]`
//! is bounded, grazings included (applied in that closed form, see
//! [`super::exact::saltation`]). A grazing switch on a force jump (`ṡ → 0` with a non-zero
//! jump) makes `S` unbounded, and a sliding motion leaves the smooth flow: there the tangent is
//! dropped; the Lyapunov exponent of the run is then *undefined* with the reason
//! ([`Lyapunov::undefined`]), not an error, and the monodromy matrix is an
//! [`Error::Numerical`] with the reason.

use super::exact::{ExactPropagator, ExactStepper, StepEvent};
use crate::error::{Error, Result};
use faer::Mat;

/// The monodromy (state-transition) matrix of a span and the end state.
#[derive(Debug, Clone)]
pub struct Monodromy {
    /// `∂x(t0 + span)/∂x(t0)`, 2n × 2n.
    pub phi: Mat<f64>,
    /// `x(t0 + span)`, `[u; v]`.
    pub final_state: Vec<f64>,
    /// Switches within the span.
    pub switches: usize,
}

/// Options of the Lyapunov-exponent estimate.
#[derive(Debug, Clone)]
pub struct LyapunovOptions {
    /// Output steps between renormalisations of the perturbation vector. Default 256 (one
    /// forcing period at the default output step).
    pub renormalise_every: usize,
    /// Renormalisation intervals run (and discarded) first, letting the perturbation align
    /// with the most unstable direction. Default 50.
    pub discard_intervals: usize,
    /// Renormalisation intervals averaged. Default 200.
    pub intervals: usize,
}

impl Default for LyapunovOptions {
    fn default() -> Self {
        LyapunovOptions {
            renormalise_every: 256,
            discard_intervals: 50,
            intervals: 200,
        }
    }
}

/// Largest Lyapunov exponent.
#[derive(Debug, Clone)]
pub struct Lyapunov {
    /// Exponent (1/s).
    pub per_s: f64,
    /// Exponent per forcing period `2π/Ω` (`per_s · T`; NaN when Ω = 0).
    pub per_period: f64,
    /// Running estimate (1/s) after each averaged interval.
    pub history: Vec<f64>,
    /// Final state of the trajectory.
    pub final_state: Vec<f64>,
    /// Why the exponent is undefined (a force-jump grazing or sliding dropped the tangent);
    /// `per_s` and `per_period` are NaN then.
    pub undefined: Option<String>,
}

impl ExactPropagator {
    /// The monodromy matrix over `steps` output steps from `(t0, x0)`: the product of the
    /// regime propagators `e^{A_r τ}` and the saltation matrices of the switches in between.
    pub fn monodromy(&self, t0: f64, x0: &[f64], steps: u64) -> Result<Monodromy> {
        let nn = 2 * self.n;
        let mut st = self.stepper(t0, x0)?;
        st.set_tangent(&Mat::<f64>::identity(nn, nn));
        let mut switches = 0;
        while st.sample_index() < steps {
            if let StepEvent::Switch { .. } = st.step()? {
                switches += 1;
            }
        }
        let phi = match st.tangent() {
            Some(phi) => phi.clone(),
            None => {
                return Err(Error::numerical(format!(
                    "monodromy matrix undefined: {}",
                    st.tangent_lost().unwrap_or("no tangent")
                )))
            }
        };
        let mut final_state = vec![0.0; nn];
        st.state(&mut final_state);
        Ok(Monodromy {
            phi,
            final_state,
            switches,
        })
    }

    /// Largest Lyapunov exponent along the trajectory from `(t0, x0)`, by renormalised exact
    /// tangent propagation (Benettin et al. 1980) of one perturbation vector (a fixed
    /// pseudo-random start, Euclidean norm of `[δu; δv]`).
    pub fn lyapunov(&self, t0: f64, x0: &[f64], opts: &LyapunovOptions) -> Result<Lyapunov> {
        let mut st = self.stepper(t0, x0)?;
        let mut b = Benettin::start(&mut st, opts)?;
        while !b.finished() {
            st.step()?;
            b.after_step(&mut st)?;
        }
        b.finish(&st, self.omega)
    }
}

/// The running Benettin estimate carried by a stepper: one perturbation vector, renormalised
/// every `renormalise_every` output steps; the first `discard_intervals` intervals align it
/// with the most unstable direction, the next `intervals` are averaged. Shared by
/// [`ExactPropagator::lyapunov`] and the one-pass run of [`super::simulate_exact`].
pub(crate) struct Benettin {
    every: u64,
    discard: usize,
    intervals: usize,
    done: usize,
    next: u64,
    t_start: f64,
    sum_log: f64,
    time: f64,
    history: Vec<f64>,
    lost: Option<String>,
}

impl Benettin {
    /// Start carrying a fixed pseudo-random unit perturbation on `st` from now.
    pub(crate) fn start(st: &mut ExactStepper, opts: &LyapunovOptions) -> Result<Self> {
        if opts.renormalise_every == 0 || opts.intervals == 0 {
            return Err(Error::input(
                "Lyapunov: renormalise_every and intervals must be positive",
            ));
        }
        let nn = st.state_len();
        // Deterministic pseudo-random unit vector (LCG).
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut y0 = Mat::<f64>::zeros(nn, 1);
        for i in 0..nn {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            y0[(i, 0)] = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
        let nrm = (0..nn).map(|i| y0[(i, 0)].powi(2)).sum::<f64>().sqrt();
        for i in 0..nn {
            y0[(i, 0)] /= nrm;
        }
        st.set_tangent(&y0);
        Ok(Benettin {
            every: opts.renormalise_every as u64,
            discard: opts.discard_intervals,
            intervals: opts.intervals,
            done: 0,
            next: st.sample_index() + opts.renormalise_every as u64,
            t_start: st.time(),
            sum_log: 0.0,
            time: 0.0,
            history: Vec::with_capacity(opts.intervals),
            lost: None,
        })
    }

    /// Every interval has been run.
    pub(crate) fn finished(&self) -> bool {
        self.lost.is_some() || self.done >= self.discard + self.intervals
    }

    /// Call after every step: renormalises at the end of each interval.
    pub(crate) fn after_step(&mut self, st: &mut ExactStepper) -> Result<()> {
        if self.finished() || st.sample_index() < self.next {
            return Ok(());
        }
        let Some(y) = st.tangent() else {
            self.lost = Some(
                st.tangent_lost()
                    .unwrap_or("tangent not carried")
                    .to_string(),
            );
            return Ok(());
        };
        let norm = (0..y.nrows())
            .map(|i| y[(i, 0)].powi(2))
            .sum::<f64>()
            .sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(Error::numerical(format!(
                "Lyapunov: perturbation norm {norm} at t = {} s",
                st.time()
            )));
        }
        st.scale_tangent(1.0 / norm);
        if self.done >= self.discard {
            self.sum_log += norm.ln();
            self.time += st.time() - self.t_start;
            self.history.push(self.sum_log / self.time);
        }
        self.done += 1;
        self.next += self.every;
        self.t_start = st.time();
        Ok(())
    }

    /// The estimate over the averaged intervals run so far (at least one).
    pub(crate) fn finish(self, st: &ExactStepper, omega: f64) -> Result<Lyapunov> {
        let mut final_state = vec![0.0; st.state_len()];
        st.state(&mut final_state);
        if let Some(why) = self.lost.or_else(|| st.tangent_lost().map(str::to_string)) {
            return Ok(Lyapunov {
                per_s: f64::NAN,
                per_period: f64::NAN,
                history: self.history,
                final_state,
                undefined: Some(why),
            });
        }
        if self.history.is_empty() {
            return Err(Error::input(format!(
                "Lyapunov: the run ended before the first averaged interval ({} of {} \
                 alignment intervals done)",
                self.done, self.discard
            )));
        }
        let per_s = self.sum_log / self.time;
        Ok(Lyapunov {
            per_s,
            per_period: if omega > 0.0 {
                per_s * 2.0 * std::f64::consts::PI / omega
            } else {
                f64::NAN
            },
            history: self.history,
            final_state,
            undefined: None,
        })
    }
}
