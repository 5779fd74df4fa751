//! The exact event-driven propagator for piecewise-affine systems.
//!
//! Inside one regime the motion is known in closed form (see [`super::modal`]): with modal
//! coordinates `ζ` of `x − x_h(t)`,
//!
//! ```text
//! x(t) = Re(V_w ζ(t)) + Re(X_r e^{iΩt}),   ζ_j(t₀ + τ) = e^{λ_j τ} ζ_j(t₀) + τ φ₁(λ_j τ) β_j.
//! ```
//!
//! One step costs O(n) (elementwise products with precomputed `e^{λh}`, `h φ₁(λh) β`); a
//! recorded DOF costs O(n) per sample; a switch costs O(n²) (back to physical coordinates, then
//! into the new regime's modal coordinates). There is no truncation error: samples at
//! `t₀ + k·dt` are the exact solution up to round-off and the conditioning of `V`.
//!
//! # Events
//! Each switching law `l` has the functional `s_l(t) = wᵀu(t)`, known in closed form along the
//! step. In the current regime the admissible band is `τ_lo ≤ s < τ_up`; the signed distances
//! `d = s − τ_lo` and `d = τ_up − s` must stay positive. An event is the first time one of them
//! becomes negative.
//!
//! Crossings are found by a *branch-and-bound* search that cannot miss a double crossing
//! (grazing) inside a step. On an interval `[a, b]` of length `H` the curvature of `s` is bounded
//! without sampling it:
//!
//! ```text
//! |s̈(t)| ≤ Q = Σ_j |c_j λ_j| |ζ̇_j(a)| max(1, |e^{λ_j H}|) + Ω² |a_h|,
//! ```
//!
//! (because `ζ̇_j(t) = e^{λ_j (t−a)} ζ̇_j(a)`), so `d(a + τ) ≥ d(a) + ḋ(a) τ − Q τ²/2` and
//! likewise backwards from `b`. If the two quadratic lower bounds stay positive over parts of
//! the interval that together cover it, `d` has no root in `[a, b]` (the interval is
//! *excluded*). If `d(b) < 0` and `|ḋ(a)| > Q H`, `d` is monotone and has exactly one root,
//! which is refined by safeguarded Newton iteration with the analytic derivative to
//! [`ExactPropagator::time_tolerance`], started at the root of the cubic Hermite interpolant of
//! `d` on the interval (values and rates at both ends). Otherwise the interval is halved (left
//! half first, so the first root is found). Fast modes excited by a switch give a large `Q` at
//! first, hence short sub-intervals just after the switch; once they have decayed a whole
//! output step is excluded with one bound evaluation. Nothing in this needs the interval to be
//! one output step: an unrecorded transient is crossed in strides of
//! [`StepOptions::transient_stride`] steps ([`ExactStepper::coarse_until`]), and recorded
//! samples are computed ahead in windows of as many, the laws evaluated at the window's end
//! only (docs/theory.md, "Strides over a transient and windows of samples").
//!
//! An interval shorter than the time tolerance on which neither exclusion nor a sign change can
//! be shown is a tangency below resolution (the two roots of a grazing pair are closer than the
//! tolerance); it is counted in [`ExactStepper::unresolved_touches`] and no switch is made.
//!
//! # On the threshold
//! At a transversal crossing the regime entered is the neighbour across the crossed (active)
//! threshold. Where the motion is on a threshold with `ṡ ≈ 0` — a start at rest on the kink, or
//! a grazing root — the regime is chosen from the motion itself (`threshold`): the regime the
//! motion actually enters is the one whose closed-form motion from that state moves into its own
//! band, judged at growing lengths `dt/2^m` until `s − τ` leaves round-off. This is the sign of
//! the first non-vanishing derivative of `s`, evaluated without differentiating. Where both
//! fields push into a threshold with a force jump the motion slides on it (`sliding`).
//! More than [`StepOptions::max_switches_per_step`] switches inside one output step (an
//! accumulation of impacts) end in sliding where the sliding condition holds, and stop the run
//! with [`Error::Numerical`] otherwise.
//!
//! # Layout
//! `bases`: per-regime step tables, laws, bands, evaluation of `s` · `search`: the
//! branch-and-bound event search · `threshold`: the regime choice on a threshold ·
//! `saltation`: the tangent dynamics across a switch · `sliding`: the constrained motion on
//! a force jump · `stepper`: [`ExactStepper`], which drives them.

pub(crate) mod bases;
pub(crate) mod saltation;
pub(crate) mod search;
pub(crate) mod sliding;
pub(crate) mod stepper;
pub(crate) mod threshold;
mod transition;

pub use stepper::ExactStepper;

use super::modal::RegimeModal;
use super::PiecewiseSystem;
use crate::error::{Error, Result};
use bases::{Bound, LawInfo, LevelTable};
use std::sync::OnceLock;
use transition::Transition;

/// Most switching laws a system may have for this propagator.
pub const MAX_LAWS: usize = 4;
/// Levels of halving of an output step precomputed per regime.
pub(crate) const NLEV: usize = 24;
/// Deepest halving of a segment in the event search.
pub(crate) const MAXDEPTH: usize = 56;

/// Options of the stepper (not of the output).
#[derive(Debug, Clone)]
pub struct StepOptions {
    /// Output step (s). Default: `None`, one 256th of the forcing period `2π/Ω`.
    pub dt: Option<f64>,
    /// Largest number of switches inside one output step before the motion is taken as an
    /// accumulation of impacts: it then slides where the sliding condition holds, else the run
    /// stops. Default 64.
    pub max_switches_per_step: usize,
    /// Bound on `Σ|ζ_j|` (≥ the Euclidean norm of `x − x_h`, SI units) above which the motion
    /// is reported as divergent. Default `1e6`.
    pub max_state_norm: f64,
    /// Event time tolerance as a fraction of the forcing period (of `dt` when Ω = 0).
    /// Default `1e-12`.
    pub time_tolerance: f64,
    /// Output steps per step over a transient that is not recorded
    /// ([`ExactStepper::coarse_until`]): a power of two from 1 to 64. Default 8. The event
    /// search is exact on any segment, so this changes only the round-off of the transient,
    /// and most of its cost, which is the per-sample evaluation of the laws.
    pub transient_stride: u32,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            dt: None,
            max_switches_per_step: 64,
            max_state_norm: 1e6,
            time_tolerance: 1e-12,
            transient_stride: 8,
        }
    }
}

/// The sliding base of one set of held (law, threshold) pairs, built on first use.
type SlidingCell = OnceLock<std::result::Result<sliding::SlidingBase, String>>;

/// Precomputed regime propagators of a [`PiecewiseSystem`] at its speed and one output step.
#[derive(Debug, Clone)]
pub struct ExactPropagator {
    pub(crate) n: usize,
    pub(crate) omega: f64,
    pub(crate) dt: f64,
    pub(crate) regimes: Vec<RegimeModal>,
    /// `levels[reg][i]`: the step table of regime `reg` for `dt·2^coarse / 2^i`; the output
    /// step's own tables start at `i = coarse` ([`Self::level`]).
    pub(crate) levels: Vec<Vec<LevelTable>>,
    /// `log₂` of [`StepOptions::transient_stride`].
    pub(crate) coarse: usize,
    pub(crate) laws: Vec<LawInfo>,
    /// `bands[reg][l]`: the admissible band of law `l` in regime combination `reg`.
    pub(crate) bands: Vec<[[Option<Bound>; 2]; MAX_LAWS]>,
    pub(crate) tol_t: f64,
    pub(crate) opts: StepOptions,
    /// The system, kept when some threshold has a force jump (sliding may be needed there).
    pub(crate) sys: Option<Box<PiecewiseSystem>>,
    /// Per set of held (law, threshold) pairs, by the mixed-radix code of
    /// [`ExactPropagator::sliding_base`].
    pub(crate) sliding: Vec<SlidingCell>,
    /// `transitions[a · n_reg + b]`: the modal map of a switch from regime `a` to `b`, built on
    /// first use ([`Self::transition`]).
    transitions: Vec<OnceLock<Transition>>,
}

/// One side of the admissible band of a law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// `s ≥ τ_lo`; crossing it enters the regime below.
    Lower,
    /// `s < τ_up`; crossing it enters the regime above.
    Upper,
}

/// What [`ExactStepper::step`] stopped at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepEvent {
    /// Reached the next output instant `t₀ + k·dt`.
    Sample { k: u64, t: f64 },
    /// A switching law changed regime at time `t` (before the next output instant). Entering
    /// and leaving a sliding motion are switches too (`from == to` on entering).
    Switch {
        t: f64,
        law: usize,
        from: usize,
        to: usize,
    },
}

impl ExactPropagator {
    /// Precompute every regime of `sys` (eigendecomposition, harmonic response, step tables).
    ///
    /// Fails with [`Error::Numerical`] if a regime's state matrix is too close to defective for
    /// an accurate diagonalisation (see [`super::modal::MAX_EIGENVECTOR_CONDITION`]), if the
    /// dynamic stiffness is singular at Ω, or if the system has more than [`MAX_LAWS`] laws.
    pub fn new(sys: &PiecewiseSystem, opts: &StepOptions) -> Result<Self> {
        Self::build(sys, opts, &mut |s, r| RegimeModal::new(s, r))
    }

    /// [`ExactPropagator::new`] taking each regime's modal data from `cache` when its inputs
    /// are bitwise those of an entry (the same propagator, without the repeated
    /// eigendecompositions of regimes a parameter does not enter).
    pub fn new_cached(
        sys: &PiecewiseSystem,
        opts: &StepOptions,
        cache: &mut super::regime_cache::RegimeCache,
    ) -> Result<Self> {
        Self::build(sys, opts, &mut |s, r| cache.get(s, r))
    }

    fn build(
        sys: &PiecewiseSystem,
        opts: &StepOptions,
        regime: &mut dyn FnMut(&PiecewiseSystem, &[usize]) -> Result<RegimeModal>,
    ) -> Result<Self> {
        let n = sys.n();
        if sys.laws.len() > MAX_LAWS {
            return Err(Error::input(format!(
                "the exact propagator handles at most {MAX_LAWS} switching laws, got {}",
                sys.laws.len()
            )));
        }
        let period = if sys.omega > 0.0 {
            2.0 * std::f64::consts::PI / sys.omega
        } else {
            f64::NAN
        };
        let dt = match opts.dt {
            Some(dt) => dt,
            None if sys.omega > 0.0 => period / 256.0,
            None => {
                return Err(Error::input(
                    "Ω = 0: the output step dt must be given (no forcing period)",
                ))
            }
        };
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::input(format!(
                "output step dt = {dt} must be positive"
            )));
        }
        let stride = opts.transient_stride;
        if !(1..=64).contains(&stride) || !stride.is_power_of_two() {
            return Err(Error::input(format!(
                "transient stride {stride} must be a power of two from 1 to 64"
            )));
        }
        for law in &sys.laws {
            if law.thresholds.windows(2).any(|w| w[0] >= w[1])
                || law.thresholds.iter().any(|t| !t.is_finite())
                || law.regimes.len() != law.thresholds.len() + 1
            {
                return Err(Error::input(format!(
                    "{}: thresholds must be finite and ascending, with one more \
                     regime than thresholds",
                    law.name
                )));
            }
        }
        let combos = sys.regime_combinations();
        let regimes = combos
            .iter()
            .map(|r| regime(sys, r))
            .collect::<Result<Vec<_>>>()?;
        let coarse = stride.trailing_zeros() as usize;
        let levels = level_tables(&regimes, dt * f64::from(stride), coarse + NLEV, 2 * n);
        let mlu = faer::linalg::solvers::Solve::solve(&sys.m.partial_piv_lu(), {
            let mut w = faer::Mat::<f64>::zeros(n, sys.laws.len());
            for (l, law) in sys.laws.iter().enumerate() {
                for &(i, c) in &law.functional.terms {
                    w[(i, l)] += c;
                }
            }
            w
        });
        let mut stride = 1;
        let mut laws: Vec<LawInfo> = Vec::new();
        for (l, law) in sys.laws.iter().enumerate().rev() {
            // Round-off size of s − τ: relative to the thresholds and the harmonic amplitudes.
            // 1e-12, not 1e-13: after a sliding exit the closed-form s of a pedestal of
            // tests/cases/jeffcott_two_loose.toml read 6.8·(1e-13·scale) above δ1 while both
            // fields pushed it down, and those round-off crossings stopped the run.
            let scale = law
                .thresholds
                .iter()
                .map(|t| t.abs())
                .chain(regimes.iter().map(|r| r.laws[l].ah.norm()))
                .fold(0.0, f64::max);
            laws.push(LawInfo::new(
                law,
                stride,
                (0..n).map(|i| mlu[(i, l)]).collect(),
                1e-12 * scale,
            ));
            stride *= law.n_regimes();
        }
        laws.reverse();
        let jumps = laws
            .iter()
            .any(|l| l.active.iter().zip(&l.continuous).any(|(&a, &c)| a && !c));
        let n_sets = if jumps {
            laws.iter().map(|l| l.thresholds().len() + 1).product()
        } else {
            0
        };
        let sliding = (0..n_sets).map(|_| OnceLock::new()).collect();
        let tol_t = opts.time_tolerance * if sys.omega > 0.0 { period } else { dt };
        let n_reg = regimes.len();
        let mut prop = ExactPropagator {
            n,
            omega: sys.omega,
            dt,
            regimes,
            levels,
            coarse,
            laws,
            bands: Vec::new(),
            tol_t,
            opts: opts.clone(),
            sys: jumps.then(|| Box::new(sys.clone())),
            sliding,
            transitions: (0..n_reg * n_reg).map(|_| OnceLock::new()).collect(),
        };
        prop.fill_bands();
        Ok(prop)
    }

    /// The modal map of a transversal switch from regime `a` to regime `b`.
    pub(crate) fn transition(&self, a: usize, b: usize) -> &Transition {
        let n_reg = self.regimes.len();
        self.transitions[a * n_reg + b]
            .get_or_init(|| Transition::new(&self.regimes[a], &self.regimes[b]))
    }

    /// Recompute the band table from the laws and regimes.
    pub(crate) fn fill_bands(&mut self) {
        self.bands = self
            .regimes
            .iter()
            .map(|rm| {
                let mut b = [[None; 2]; MAX_LAWS];
                for (l, law) in self.laws.iter().enumerate() {
                    b[l] = law.band(rm.regime[l]);
                }
                b
            })
            .collect();
    }

    /// The step table of regime `reg` for `dt/2^m` (`m < NLEV`).
    pub(crate) fn level(&self, reg: usize, m: usize) -> &LevelTable {
        &self.levels[reg][self.coarse + m]
    }

    /// Output step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Absolute event-time tolerance (s).
    pub fn time_tolerance(&self) -> f64 {
        self.tol_t
    }

    /// Largest eigenvector condition number over the regimes.
    pub fn worst_condition(&self) -> f64 {
        self.regimes.iter().map(|r| r.condition).fold(0.0, f64::max)
    }

    /// Index of a regime combination in the precomputed list.
    pub(crate) fn regime_index(&self, regime: &[usize]) -> usize {
        regime
            .iter()
            .zip(&self.laws)
            .map(|(&r, l)| r * l.stride)
            .sum()
    }

    /// Start a stepper at time `t0` in state `x0 = [u; v]` (length 2n). The regime is
    /// [`crate::fault::SwitchingLaw::regime_at`] of the state off the thresholds; on a
    /// threshold it is the regime the motion enters (`exact::threshold`), or a sliding motion.
    pub fn stepper(&self, t0: f64, x0: &[f64]) -> Result<ExactStepper<'_>> {
        ExactStepper::start(self, t0, x0)
    }
}

/// The step tables of every regime for `len/2^m`, `m < count`.
pub(crate) fn level_tables(
    regimes: &[RegimeModal],
    len: f64,
    count: usize,
    nmax: usize,
) -> Vec<Vec<LevelTable>> {
    regimes
        .iter()
        .enumerate()
        .map(|(ri, rm)| {
            (0..count)
                .map(|m| {
                    let mut t = LevelTable::empty(nmax);
                    t.fill(rm, ri, len / f64::powi(2.0, m as i32));
                    t
                })
                .collect()
        })
        .collect()
}
