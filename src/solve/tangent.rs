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
//! `solve::exact::saltation`). A grazing switch on a force jump (`ṡ → 0` with a non-zero
//! jump) that the motion crosses makes `S` unbounded: there the tangent is dropped; the Lyapunov
//! exponent of the run is then *undefined* with the reason ([`Lyapunov::undefined`]), not an
//! error, and the monodromy matrix is an [`Error::Numerical`] with the reason. A sliding motion
//! carries the tangent: the entry projection removes `δu_p`, `δv_p`, the reduced modal propagator
//! carries the rest exactly, and the exit saltation is the identity (see
//! `solve::exact::sliding` and `docs/theory.md`), so a sliding orbit has two zero multipliers.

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
    /// Why the exponent is undefined (a crossing grazing of a force jump dropped the tangent);
    /// `per_s` and `per_period` are NaN then.
    pub undefined: Option<String>,
}

/// The tangent matrix a stepper carries since `set_tangent(I)` (the monodromy matrix of the span
/// stepped so far), or the numerical error that says why it was dropped (a crossing grazing of a
/// force jump makes the saltation matrix unbounded, see the module comment). One place for
/// [`ExactPropagator::monodromy`] and the shooting solver's flow evaluation.
pub(crate) fn tangent_matrix(st: &mut ExactStepper<'_>) -> Result<Mat<f64>> {
    match st.tangent() {
        Some(phi) => Ok(phi.clone()),
        None => Err(Error::numerical(format!(
            "monodromy matrix undefined: {}",
            st.tangent_lost().unwrap_or("no tangent")
        ))),
    }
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
        let phi = tangent_matrix(&mut st)?;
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

/// A stepper that carries one perturbation vector alongside its trajectory: the exact
/// propagator (exact tangent flow and saltation) and the implicit integrator (the discrete
/// tangent of its Radau step and saltation at located switches).
pub(crate) trait TangentCarrier {
    fn sample_index(&self) -> u64;
    fn time(&self) -> f64;
    fn state_len(&self) -> usize;
    fn state(&self, x: &mut [f64]);
    /// Start carrying `y0` (length `state_len`).
    fn start_tangent(&mut self, y0: &[f64]);
    /// Euclidean norm of the perturbation at the last returned instant; `None` when dropped.
    fn tangent_norm(&mut self) -> Option<f64>;
    fn scale_tangent(&mut self, f: f64);
    fn tangent_lost(&self) -> Option<&str>;
}

impl TangentCarrier for ExactStepper<'_> {
    fn sample_index(&self) -> u64 {
        ExactStepper::sample_index(self)
    }
    fn time(&self) -> f64 {
        ExactStepper::time(self)
    }
    fn state_len(&self) -> usize {
        ExactStepper::state_len(self)
    }
    fn state(&self, x: &mut [f64]) {
        ExactStepper::state(self, x)
    }
    fn start_tangent(&mut self, y0: &[f64]) {
        self.set_tangent(&Mat::<f64>::from_fn(y0.len(), 1, |i, _| y0[i]));
    }
    fn tangent_norm(&mut self) -> Option<f64> {
        let y = self.tangent()?;
        Some(
            (0..y.nrows())
                .map(|i| y[(i, 0)].powi(2))
                .sum::<f64>()
                .sqrt(),
        )
    }
    fn scale_tangent(&mut self, f: f64) {
        ExactStepper::scale_tangent(self, f)
    }
    fn tangent_lost(&self) -> Option<&str> {
        ExactStepper::tangent_lost(self)
    }
}

impl TangentCarrier for super::implicit::ImplicitStepper<'_> {
    fn sample_index(&self) -> u64 {
        super::implicit::ImplicitStepper::sample_index(self)
    }
    fn time(&self) -> f64 {
        super::implicit::ImplicitStepper::time(self)
    }
    fn state_len(&self) -> usize {
        2 * self.n_dof()
    }
    fn state(&self, x: &mut [f64]) {
        super::implicit::ImplicitStepper::state(self, x)
    }
    fn start_tangent(&mut self, y0: &[f64]) {
        self.set_tangent(y0);
    }
    fn tangent_norm(&mut self) -> Option<f64> {
        let mut y = vec![0.0; 2 * self.n_dof()];
        self.tangent_at_output(&mut y)
            .then(|| y.iter().map(|x| x * x).sum::<f64>().sqrt())
    }
    fn scale_tangent(&mut self, f: f64) {
        super::implicit::ImplicitStepper::scale_tangent(self, f)
    }
    fn tangent_lost(&self) -> Option<&str> {
        super::implicit::ImplicitStepper::tangent_lost(self)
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
    pub(crate) fn start<S: TangentCarrier>(st: &mut S, opts: &LyapunovOptions) -> Result<Self> {
        if opts.renormalise_every == 0 || opts.intervals == 0 {
            return Err(Error::input(
                "Lyapunov: renormalise_every and intervals must be positive",
            ));
        }
        let nn = st.state_len();
        // Deterministic pseudo-random unit vector (LCG).
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut y0 = vec![0.0; nn];
        for y in y0.iter_mut() {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            *y = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
        let nrm = y0.iter().map(|y| y * y).sum::<f64>().sqrt();
        y0.iter_mut().for_each(|y| *y /= nrm);
        st.start_tangent(&y0);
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
    pub(crate) fn after_step<S: TangentCarrier>(&mut self, st: &mut S) -> Result<()> {
        if self.finished() || st.sample_index() < self.next {
            return Ok(());
        }
        let Some(norm) = st.tangent_norm() else {
            self.lost = Some(
                st.tangent_lost()
                    .unwrap_or("tangent not carried")
                    .to_string(),
            );
            return Ok(());
        };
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
    pub(crate) fn finish<S: TangentCarrier>(self, st: &S, omega: f64) -> Result<Lyapunov> {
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
