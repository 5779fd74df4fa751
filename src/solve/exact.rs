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
//! [`ExactPropagator::time_tolerance`]. Otherwise the interval is halved (left half first, so
//! the first root is found). Fast modes excited by a switch give a large `Q` at first, hence
//! short sub-intervals just after the switch; once they have decayed a whole output step is
//! excluded with one bound evaluation.
//!
//! An interval shorter than the time tolerance on which neither exclusion nor a sign change can
//! be shown is a tangency below resolution (the two roots of a grazing pair are closer than the
//! tolerance); it is counted in [`ExactStepper::unresolved_touches`] and no switch is made.
//!
//! At a switch the regime entered is the neighbour across the crossed threshold (the direction
//! of `ṡ` decides, as in [`crate::fault::SwitchingLaw::regime_at`]). A sliding motion (the fields
//! on both sides push back onto the threshold) shows as repeated switches at the same instant;
//! more than [`StepOptions::max_switches_per_step`] switches inside one output step stop the run
//! with [`Error::Numerical`] giving the time and the law.

use super::modal::{phi1, RegimeModal};
use super::PiecewiseSystem;
use crate::error::{Error, Result};
use faer::linalg::matmul::matmul;
use faer::{c64, Accum, Mat, Par};

/// Most switching laws a system may have for this propagator.
pub const MAX_LAWS: usize = 4;
/// Levels of halving of an output step precomputed per regime.
const NLEV: usize = 24;
/// Deepest halving of a segment in the event search.
const MAXDEPTH: usize = 56;

const ZERO: c64 = c64 { re: 0.0, im: 0.0 };

/// Options of the stepper (not of the output).
#[derive(Debug, Clone)]
pub struct StepOptions {
    /// Output step (s). Default: `None`, one 256th of the forcing period `2π/Ω`.
    pub dt: Option<f64>,
    /// Largest number of switches inside one output step before the run is stopped as a
    /// chattering / sliding motion. Default 64.
    pub max_switches_per_step: usize,
    /// Bound on `Σ|ζ_j|` (≥ the Euclidean norm of `x − x_h`, SI units) above which the motion
    /// is reported as divergent. Default `1e6`.
    pub max_state_norm: f64,
    /// Event time tolerance as a fraction of the forcing period (of `dt` when Ω = 0).
    /// Default `1e-12`.
    pub time_tolerance: f64,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            dt: None,
            max_switches_per_step: 64,
            max_state_norm: 1e6,
            time_tolerance: 1e-12,
        }
    }
}

/// `e^{λ_j h}` and `h φ₁(λ_j h) β_j` for one regime and one length `h`.
#[derive(Debug, Clone)]
pub(crate) struct LevelTable {
    len: f64,
    reg: usize,
    e: Vec<c64>,
    pb: Vec<c64>,
    growth: f64,
}

impl LevelTable {
    fn empty(nmax: usize) -> Self {
        LevelTable {
            len: f64::NAN,
            reg: usize::MAX,
            e: vec![ZERO; nmax],
            pb: vec![ZERO; nmax],
            growth: 1.0,
        }
    }
    fn fill(&mut self, rm: &RegimeModal, reg: usize, len: f64) {
        let nk = rm.nk();
        let mut growth = 1.0f64;
        for j in 0..nk {
            let z = rm.lambda[j] * len;
            let e = z.exp();
            self.e[j] = e;
            self.pb[j] = phi1(z) * len * rm.beta[j];
            growth = growth.max(e.norm());
        }
        self.len = len;
        self.reg = reg;
        self.growth = growth;
    }
}

/// Static data of one switching law.
#[derive(Debug, Clone)]
pub(crate) struct LawInfo {
    pub name: String,
    pub thresholds: Vec<f64>,
    /// `(k, c, f0)` per regime.
    pub regimes: Vec<(f64, f64, f64)>,
    /// Index stride of this law in the regime-combination list.
    pub stride: usize,
    /// `M⁻¹ w` (length n).
    pub minv_w: Vec<f64>,
    /// `(dof, coefficient)` of `w`.
    pub terms: Vec<(usize, f64)>,
}

/// Precomputed regime propagators of a [`PiecewiseSystem`] at its speed and one output step.
#[derive(Debug, Clone)]
pub struct ExactPropagator {
    pub(crate) n: usize,
    pub(crate) omega: f64,
    pub(crate) dt: f64,
    pub(crate) regimes: Vec<RegimeModal>,
    levels: Vec<Vec<LevelTable>>,
    pub(crate) laws: Vec<LawInfo>,
    tol_t: f64,
    opts: StepOptions,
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
    /// A switching law changed regime at time `t` (before the next output instant).
    Switch {
        t: f64,
        law: usize,
        from: usize,
        to: usize,
    },
}

#[derive(Debug, Clone, Copy, Default)]
struct Pt {
    s: f64,
    sd: f64,
    q: f64,
}

type Pts = [Pt; MAX_LAWS];

#[derive(Debug, Clone, Copy)]
struct Root {
    t: f64,
    law: usize,
    side: Side,
    sd: f64,
    s: f64,
}

#[derive(Debug, Clone)]
struct Scratch {
    start: Vec<Vec<c64>>,
    mid: Vec<Vec<c64>>,
    lev: Vec<LevelTable>,
    end: Vec<c64>,
    root_z: Vec<c64>,
    x: Vec<f64>,
    xtmp: Vec<f64>,
    touches: usize,
}

/// Perturbation vectors carried along the trajectory (tangent dynamics), in the modal
/// coordinates of the current regime.
#[derive(Debug, Clone)]
struct Tangent {
    /// nkmax × p modal coordinates (top `nk` rows used).
    z: Mat<c64>,
    /// Time since `z` was last brought up to date.
    age: f64,
    yc: Mat<c64>,
    y: Mat<f64>,
}

impl ExactPropagator {
    /// Precompute every regime of `sys` (eigendecomposition, harmonic response, step tables).
    ///
    /// Fails with [`Error::Numerical`] if a regime's state matrix is too close to defective for
    /// an accurate diagonalisation (see [`super::modal::MAX_EIGENVECTOR_CONDITION`]), if the
    /// dynamic stiffness is singular at Ω, or if the system has more than [`MAX_LAWS`] laws.
    pub fn new(sys: &PiecewiseSystem, opts: &StepOptions) -> Result<Self> {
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
        for law in &sys.laws {
            if law.thresholds.windows(2).any(|w| w[0] >= w[1])
                || law.thresholds.iter().any(|t| !t.is_finite())
                || law.regimes.len() != law.thresholds.len() + 1
            {
                return Err(Error::input(format!(
                    "switching law {:?}: thresholds must be finite and ascending, with one more \
                     regime than thresholds",
                    law.name
                )));
            }
        }
        let combos = sys.regime_combinations();
        let regimes = combos
            .iter()
            .map(|r| RegimeModal::new(sys, r))
            .collect::<Result<Vec<_>>>()?;
        let nmax = 2 * n;
        let levels = regimes
            .iter()
            .enumerate()
            .map(|(ri, rm)| {
                (0..NLEV)
                    .map(|m| {
                        let mut t = LevelTable::empty(nmax);
                        t.fill(rm, ri, dt / f64::powi(2.0, m as i32));
                        t
                    })
                    .collect()
            })
            .collect();
        let mlu = faer::linalg::solvers::Solve::solve(&sys.m.partial_piv_lu(), {
            let mut w = Mat::<f64>::zeros(n, sys.laws.len());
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
            laws.push(LawInfo {
                name: law.name.clone(),
                thresholds: law.thresholds.clone(),
                regimes: law.regimes.iter().map(|r| (r.k, r.c, r.f0)).collect(),
                stride,
                minv_w: (0..n).map(|i| mlu[(i, l)]).collect(),
                terms: law.functional.terms.clone(),
            });
            stride *= law.n_regimes();
        }
        laws.reverse();
        let tol_t = opts.time_tolerance * if sys.omega > 0.0 { period } else { dt };
        Ok(ExactPropagator {
            n,
            omega: sys.omega,
            dt,
            regimes,
            levels,
            laws,
            tol_t,
            opts: opts.clone(),
        })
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
    /// [`PiecewiseSystem::regime_at`] of the state.
    pub fn stepper(&self, t0: f64, x0: &[f64]) -> Result<ExactStepper<'_>> {
        let n = self.n;
        if x0.len() != 2 * n {
            return Err(Error::input(format!(
                "initial state has length {}, expected 2n = {}",
                x0.len(),
                2 * n
            )));
        }
        if !x0.iter().all(|v| v.is_finite()) {
            return Err(Error::input("initial state is not finite"));
        }
        let regime: Vec<usize> = self
            .laws
            .iter()
            .map(|l| {
                let s: f64 = l.terms.iter().map(|&(i, c)| c * x0[i]).sum();
                let sd: f64 = l.terms.iter().map(|&(i, c)| c * x0[n + i]).sum();
                let mut r = 0;
                for (i, &tau) in l.thresholds.iter().enumerate() {
                    if s > tau || (s == tau && sd >= 0.0) {
                        r = i + 1;
                    }
                }
                r
            })
            .collect();
        let reg = self.regime_index(&regime);
        let nn = 2 * n;
        let mut sc = Scratch {
            start: vec![vec![ZERO; nn]; MAXDEPTH + 1],
            mid: vec![vec![ZERO; nn]; MAXDEPTH + 1],
            lev: (0..=MAXDEPTH).map(|_| LevelTable::empty(nn)).collect(),
            end: vec![ZERO; nn],
            root_z: vec![ZERO; nn],
            x: vec![0.0; nn],
            xtmp: vec![0.0; nn],
            touches: 0,
        };
        let mut zeta = vec![ZERO; nn];
        let nk = self.regimes[reg].nk();
        self.regimes[reg].project(x0, t0, self.omega, &mut sc.xtmp, &mut zeta[..nk]);
        Ok(ExactStepper {
            prop: self,
            reg,
            t0,
            k: 0,
            t: t0,
            at_sample: true,
            forced: None,
            zeta,
            last: None,
            sc,
            switches: 0,
            switches_in_step: 0,
            tangent: None,
        })
    }

    /// Evaluate `(s, ṡ, q)` of every law at modal state `z` (regime `reg`) and time `t`.
    fn eval(&self, reg: usize, z: &[c64], t: f64) -> Pts {
        let rm = &self.regimes[reg];
        let nk = rm.nk();
        let (sn, cs) = (self.omega * t).sin_cos();
        let rot = c64::new(cs, sn);
        let mut out = [Pt::default(); MAX_LAWS];
        for (l, lm) in rm.laws.iter().enumerate() {
            let (mut s, mut sd, mut q) = (0.0, 0.0, 0.0);
            let c = &lm.c[..nk];
            let clam = &lm.clam[..nk];
            let lam = &rm.lambda[..nk];
            let beta = &rm.beta[..nk];
            let z = &z[..nk];
            for j in 0..nk {
                let zd = lam[j] * z[j] + beta[j];
                s += c[j].re * z[j].re - c[j].im * z[j].im;
                sd += c[j].re * zd.re - c[j].im * zd.im;
                q += clam[j] * (zd.re.abs() + zd.im.abs());
            }
            let h = lm.ah * rot;
            s += h.re;
            sd -= self.omega * h.im;
            out[l] = Pt {
                s,
                sd,
                q: q + lm.qh,
            };
        }
        out
    }

    /// The admissible-band distances of law `l` in regime `reg`: `(τ, sign)` per side.
    fn bounds(&self, reg: usize, l: usize) -> [Option<(f64, Side)>; 2] {
        let r = self.regimes[reg].regime[l];
        let th = &self.laws[l].thresholds;
        [
            (r > 0).then(|| (th[r - 1], Side::Lower)),
            (r < th.len()).then(|| (th[r], Side::Upper)),
        ]
    }
}

fn dist(p: &Pt, tau: f64, side: Side) -> (f64, f64) {
    match side {
        Side::Lower => (p.s - tau, p.sd),
        Side::Upper => (tau - p.s, -p.sd),
    }
}

/// Time over which `g0 + g1 τ − q τ²/2` stays positive (`g0 ≥ 0`).
fn reach(g0: f64, g1: f64, q: f64) -> f64 {
    if q <= 0.0 {
        return if g1 >= 0.0 { f64::INFINITY } else { g0 / -g1 };
    }
    let s = (g1 * g1 + 2.0 * q * g0).sqrt();
    if g1 <= 0.0 {
        let den = s - g1;
        if den > 0.0 {
            2.0 * g0 / den
        } else {
            0.0
        }
    } else {
        (g1 + s) / q
    }
}

enum Status {
    Excluded,
    CrossMono,
    Unknown,
}

/// The state of an exact run: position in time, regime, modal coordinates, scratch.
#[derive(Debug, Clone)]
pub struct ExactStepper<'p> {
    prop: &'p ExactPropagator,
    reg: usize,
    t0: f64,
    k: u64,
    t: f64,
    at_sample: bool,
    /// The bound crossed at the current instant (its distance is taken as exactly 0).
    forced: Option<(usize, Side)>,
    zeta: Vec<c64>,
    last: Option<Pts>,
    sc: Scratch,
    switches: usize,
    switches_in_step: usize,
    tangent: Option<Tangent>,
}

impl<'p> ExactStepper<'p> {
    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Index of the last output instant reached (`t₀ + k·dt`).
    pub fn sample_index(&self) -> u64 {
        self.k
    }
    /// Length of the state `[u; v]` (2n).
    pub fn state_len(&self) -> usize {
        2 * self.prop.n
    }
    /// Current regimes, one per law.
    pub fn regime(&self) -> &[usize] {
        &self.prop.regimes[self.reg].regime
    }
    /// Switches made so far.
    pub fn switches(&self) -> usize {
        self.switches
    }
    /// Intervals shorter than the time tolerance where a tangency could be neither excluded
    /// nor resolved into two crossings (no switch was made there).
    pub fn unresolved_touches(&self) -> usize {
        self.sc.touches
    }

    /// Physical state `[u; v]` at the current time into `x` (length 2n). O(n²).
    pub fn state(&self, x: &mut [f64]) {
        let rm = &self.prop.regimes[self.reg];
        rm.physical(&self.zeta[..rm.nk()], self.t, self.prop.omega, x);
    }

    /// Displacement and velocity of DOF `dof` at the current time. O(n).
    pub fn dof(&self, dof: usize) -> (f64, f64) {
        let rm = &self.prop.regimes[self.reg];
        let n = self.prop.n;
        let nk = rm.nk();
        let (sn, cs) = (self.prop.omega * self.t).sin_cos();
        let rot = c64::new(cs, sn);
        let mut u = (rm.xh[dof] * rot).re;
        let mut v = (rm.xh[n + dof] * rot).re;
        let vw = rm.vw.as_ref();
        for (j, z) in self.zeta[..nk].iter().enumerate() {
            let a = vw[(dof, j)];
            let b = vw[(n + dof, j)];
            u += a.re * z.re - a.im * z.im;
            v += b.re * z.re - b.im * z.im;
        }
        (u, v)
    }

    /// Start carrying `p` perturbation vectors, the columns of `y0` (2n × p), from now.
    pub fn set_tangent(&mut self, y0: &Mat<f64>) {
        let nn = 2 * self.prop.n;
        let p = y0.ncols();
        let rm = &self.prop.regimes[self.reg];
        let nk = rm.nk();
        let mut z = Mat::<c64>::zeros(nn, p);
        let yc = Mat::<c64>::from_fn(nn, p, |i, j| c64::new(y0[(i, j)], 0.0));
        matmul(
            z.as_mut().subrows_mut(0, nk),
            Accum::Replace,
            rm.w.as_ref(),
            yc.as_ref(),
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        self.tangent = Some(Tangent {
            z,
            age: 0.0,
            yc,
            y: Mat::zeros(nn, p),
        });
    }

    /// The perturbation vectors at the current time (2n × p), or `None` if none are carried.
    pub fn tangent(&mut self) -> Option<&Mat<f64>> {
        let reg = self.reg;
        let prop = self.prop;
        let tg = self.tangent.as_mut()?;
        tangent_materialise(prop, reg, tg);
        Some(&tg.y)
    }

    /// Scale every carried perturbation vector by `f` (renormalisation).
    pub fn scale_tangent(&mut self, f: f64) {
        if let Some(tg) = self.tangent.as_mut() {
            for j in 0..tg.z.ncols() {
                for i in 0..tg.z.nrows() {
                    tg.z[(i, j)] *= f;
                }
            }
        }
    }

    /// Advance to the next output instant or to the first switch before it, whichever comes
    /// first.
    pub fn step(&mut self) -> Result<StepEvent> {
        let prop = self.prop;
        let t_next = self.t0 + (self.k + 1) as f64 * prop.dt;
        let h = t_next - self.t;
        let reg = self.reg;
        let rm = &prop.regimes[reg];
        let nk = rm.nk();
        if h <= 0.0 {
            return Ok(self.finish_sample(t_next, None));
        }
        let full = self.at_sample;
        // ζ at the end of the segment.
        if !full {
            fill_level(&mut self.sc.lev[0], rm, reg, h);
        }
        {
            let tab = if full {
                &prop.levels[reg][0]
            } else {
                &self.sc.lev[0]
            };
            let za = &self.zeta[..nk];
            let zb = &mut self.sc.end[..nk];
            for j in 0..nk {
                zb[j] = tab.e[j] * za[j] + tab.pb[j];
            }
        }
        let fa = match (full, self.last) {
            (true, Some(p)) => p,
            _ => prop.eval(reg, &self.zeta, self.t),
        };
        let fb = prop.eval(reg, &self.sc.end, t_next);
        self.sc.start[0][..nk].copy_from_slice(&self.zeta[..nk]);
        let ctx = Ctx {
            prop,
            reg,
            full,
            seg: h,
        };
        let root = search(&ctx, &mut self.sc, 0, self.t, h, fa, fb, self.forced)?;
        match root {
            None => {
                std::mem::swap(&mut self.zeta, &mut self.sc.end);
                if let Some(tg) = self.tangent.as_mut() {
                    tg.age += h;
                }
                self.check_state(t_next, &fb)?;
                Ok(self.finish_sample(t_next, Some(fb)))
            }
            Some(r) => self.switch(r),
        }
    }

    fn finish_sample(&mut self, t_next: f64, fb: Option<Pts>) -> StepEvent {
        self.k += 1;
        self.t = t_next;
        self.at_sample = true;
        self.forced = None;
        self.switches_in_step = 0;
        self.last = fb;
        StepEvent::Sample {
            k: self.k,
            t: t_next,
        }
    }

    fn check_state(&self, t: f64, pts: &Pts) -> Result<()> {
        let nk = self.prop.regimes[self.reg].nk();
        let bad_s = pts[..self.prop.laws.len()]
            .iter()
            .any(|p| !(p.s.is_finite() && p.sd.is_finite()));
        let check_all = bad_s || self.k % 64 == 0;
        if check_all {
            let norm: f64 = self.zeta[..nk]
                .iter()
                .map(|z| z.re.abs() + z.im.abs())
                .sum();
            if !norm.is_finite() || norm > self.prop.opts.max_state_norm {
                return Err(Error::numerical(format!(
                    "exact propagator: the state diverged (modal norm {norm:.3e} > {:.1e}) at \
                     t = {t:.9} s in regime {:?}",
                    self.prop.opts.max_state_norm,
                    self.regime()
                )));
            }
        }
        Ok(())
    }

    fn switch(&mut self, r: Root) -> Result<StepEvent> {
        let prop = self.prop;
        let n = prop.n;
        let old = self.reg;
        let law = &prop.laws[r.law];
        let rold = prop.regimes[old].regime[r.law];
        let rnew = match r.side {
            Side::Lower => rold - 1,
            Side::Upper => rold + 1,
        };
        let new = old - rold * law.stride + rnew * law.stride;
        self.switches_in_step += 1;
        self.switches += 1;
        if self.switches_in_step > prop.opts.max_switches_per_step {
            return Err(Error::numerical(format!(
                "switching law {:?} switched more than {} times within one output step near \
                 t = {:.12} s (threshold {:?} side, regime {} ↔ {}): a sliding or chattering \
                 motion, which the exact propagator does not integrate",
                law.name, prop.opts.max_switches_per_step, r.t, r.side, rold, rnew
            )));
        }
        // Physical state at the switch, then the new regime's modal coordinates.
        let rm_old = &prop.regimes[old];
        let rm_new = &prop.regimes[new];
        rm_old.physical(
            &self.sc.root_z[..rm_old.nk()],
            r.t,
            prop.omega,
            &mut self.sc.x,
        );
        let nk_new = rm_new.nk();
        rm_new.project(
            &self.sc.x,
            r.t,
            prop.omega,
            &mut self.sc.xtmp,
            &mut self.zeta[..nk_new],
        );
        // Tangent: bring to the switch instant, apply the saltation matrix, re-project.
        if let Some(tg) = self.tangent.as_mut() {
            tg.age += r.t - self.t;
            tangent_materialise(prop, old, tg);
            // Jump of the field: Δf = [0; −M⁻¹w Δ(k s + c ṡ + f0)].
            let (k0, c0, f00) = law.regimes[rold];
            let (k1, c1, f01) = law.regimes[rnew];
            let jump = (k1 - k0) * r.s + (c1 - c0) * r.sd + (f01 - f00);
            let ah = prop.regimes[old].laws[r.law].ah.norm();
            let scale_sd = prop.omega.max(1.0 / prop.dt) * ah.max(r.s.abs()).max(1e-300);
            if r.sd.abs() <= 1e-10 * scale_sd && jump != 0.0 {
                return Err(Error::numerical(format!(
                    "switching law {:?}: grazing switch at t = {:.12} s (ṡ = {:.3e}); the \
                     saltation matrix is unbounded",
                    law.name, r.t, r.sd
                )));
            }
            let p = tg.y.ncols();
            for col in 0..p {
                let ns: f64 = law.terms.iter().map(|&(i, c)| c * tg.y[(i, col)]).sum();
                let f = -jump * ns / r.sd;
                for i in 0..n {
                    tg.y[(n + i, col)] += law.minv_w[i] * f;
                }
            }
            for col in 0..p {
                for i in 0..2 * n {
                    tg.yc[(i, col)] = c64::new(tg.y[(i, col)], 0.0);
                }
            }
            matmul(
                tg.z.as_mut().subrows_mut(0, nk_new),
                Accum::Replace,
                rm_new.w.as_ref(),
                tg.yc.as_ref(),
                c64::new(1.0, 0.0),
                Par::Seq,
            );
            tg.age = 0.0;
        }
        self.reg = new;
        self.t = r.t;
        self.at_sample = false;
        self.forced = Some((
            r.law,
            match r.side {
                Side::Lower => Side::Upper,
                Side::Upper => Side::Lower,
            },
        ));
        self.last = None;
        Ok(StepEvent::Switch {
            t: r.t,
            law: r.law,
            from: rold,
            to: rnew,
        })
    }
}

/// Bring the tangent's modal coordinates up to date (apply `e^{λ·age}`) and compute the physical
/// vectors into `tg.y`.
fn tangent_materialise(prop: &ExactPropagator, reg: usize, tg: &mut Tangent) {
    let rm = &prop.regimes[reg];
    let nk = rm.nk();
    if tg.age != 0.0 {
        for j in 0..nk {
            let e = (rm.lambda[j] * tg.age).exp();
            for c in 0..tg.z.ncols() {
                tg.z[(j, c)] *= e;
            }
        }
        tg.age = 0.0;
    }
    matmul(
        tg.yc.as_mut(),
        Accum::Replace,
        rm.vw.as_ref(),
        tg.z.as_ref().subrows(0, nk),
        c64::new(1.0, 0.0),
        Par::Seq,
    );
    for c in 0..tg.y.ncols() {
        for i in 0..tg.y.nrows() {
            tg.y[(i, c)] = tg.yc[(i, c)].re;
        }
    }
}

fn fill_level(t: &mut LevelTable, rm: &RegimeModal, reg: usize, len: f64) {
    if t.len != len || t.reg != reg {
        t.fill(rm, reg, len);
    }
}

struct Ctx<'a> {
    prop: &'a ExactPropagator,
    reg: usize,
    full: bool,
    seg: f64,
}

/// First crossing in `[a, a+h]` (node at depth `m`, start state in `sc.start[m]`).
#[allow(clippy::too_many_arguments)]
fn search(
    ctx: &Ctx,
    sc: &mut Scratch,
    m: usize,
    a: f64,
    h: f64,
    fa: Pts,
    fb: Pts,
    forced: Option<(usize, Side)>,
) -> Result<Option<Root>> {
    let prop = ctx.prop;
    let growth = if ctx.full && m < NLEV {
        prop.levels[ctx.reg][m].growth
    } else {
        // Level tables of this depth were filled by the parent (or by `step` for m = 0).
        sc.lev[m].growth
    };
    let mut n_open = 0;
    let mut mono: Option<(usize, Side)> = None;
    let mut crossing: Option<(usize, Side)> = None;
    for l in 0..prop.laws.len() {
        let q = fa[l].q * growth;
        for (tau, side) in prop.bounds(ctx.reg, l).into_iter().flatten() {
            let (mut da, dda) = dist(&fa[l], tau, side);
            if forced == Some((l, side)) || da < 0.0 {
                da = 0.0;
            }
            let (db, ddb) = dist(&fb[l], tau, side);
            let status = if db < 0.0 {
                if crossing.is_none() {
                    crossing = Some((l, side));
                }
                if dda.abs() > q * h {
                    Status::CrossMono
                } else {
                    Status::Unknown
                }
            } else if reach(da, dda, q) + reach(db, -ddb, q) >= h {
                Status::Excluded
            } else {
                Status::Unknown
            };
            match status {
                Status::Excluded => {}
                Status::CrossMono => {
                    n_open += 1;
                    mono = Some((l, side));
                }
                Status::Unknown => n_open += 1,
            }
        }
    }
    if n_open == 0 {
        return Ok(None);
    }
    if n_open == 1 {
        if let Some((l, side)) = mono {
            return refine(ctx, sc, m, a, h, l, side, &fa, &fb).map(Some);
        }
    }
    if h <= prop.tol_t || m >= MAXDEPTH {
        return match crossing {
            Some((l, side)) => refine(ctx, sc, m, a, h, l, side, &fa, &fb).map(Some),
            None => {
                sc.touches += 1;
                Ok(None)
            }
        };
    }
    // Halve: the midpoint state from the level-(m+1) table.
    let h2 = 0.5 * h;
    let rm = &prop.regimes[ctx.reg];
    let nk = rm.nk();
    let use_pre = ctx.full && m + 1 < NLEV;
    if !use_pre {
        let len = ctx.seg / f64::powi(2.0, (m + 1) as i32);
        fill_level(&mut sc.lev[m + 1], rm, ctx.reg, len);
    }
    {
        let tab = if use_pre {
            &prop.levels[ctx.reg][m + 1]
        } else {
            &sc.lev[m + 1]
        };
        let (za, zm) = (&sc.start[m], &mut sc.mid[m]);
        for j in 0..nk {
            zm[j] = tab.e[j] * za[j] + tab.pb[j];
        }
    }
    let amid = a + h2;
    let fm = prop.eval(ctx.reg, &sc.mid[m], amid);
    {
        let (lo, hi) = sc.start.split_at_mut(m + 1);
        hi[0][..nk].copy_from_slice(&lo[m][..nk]);
    }
    if let Some(r) = search(ctx, sc, m + 1, a, h2, fa, fm, forced)? {
        return Ok(Some(r));
    }
    {
        let (za, zm) = (&mut sc.start[m + 1], &sc.mid[m]);
        za[..nk].copy_from_slice(&zm[..nk]);
    }
    search(ctx, sc, m + 1, amid, h2, fm, fb, None)
}

/// Evaluate the modal state at `a + tau` from the node start `sc.start[m]` into `out`, and
/// return `(s, ṡ)` of law `l`.
fn eval_at(ctx: &Ctx, start: &[c64], a: f64, tau: f64, l: usize, out: &mut [c64]) -> (f64, f64) {
    let rm = &ctx.prop.regimes[ctx.reg];
    let nk = rm.nk();
    for j in 0..nk {
        let z = rm.lambda[j] * tau;
        out[j] = z.exp() * start[j] + phi1(z) * tau * rm.beta[j];
    }
    let p = ctx.prop.eval(ctx.reg, out, a + tau);
    (p[l].s, p[l].sd)
}

/// Locate the root of the distance to bound `(l, side)` in `[a, a+h]`, where it is
/// non-negative at `a` and negative at `a + h`: safeguarded Newton with the analytic
/// derivative, bisection when Newton leaves the bracket. The modal state at the root is left in
/// `sc.root_z`.
#[allow(clippy::too_many_arguments)]
fn refine(
    ctx: &Ctx,
    sc: &mut Scratch,
    m: usize,
    a: f64,
    h: f64,
    l: usize,
    side: Side,
    fa: &Pts,
    fb: &Pts,
) -> Result<Root> {
    let prop = ctx.prop;
    let tau_th = prop
        .bounds(ctx.reg, l)
        .into_iter()
        .flatten()
        .find(|b| b.1 == side)
        .map(|b| b.0)
        .expect("bound exists");
    let (da, _) = dist(&fa[l], tau_th, side);
    let (db, _) = dist(&fb[l], tau_th, side);
    let da = da.max(0.0);
    let (mut lo, mut hi) = (0.0f64, h);
    // Secant start.
    let mut x = if da - db > 0.0 {
        h * da / (da - db)
    } else {
        0.5 * h
    };
    let tol = prop.tol_t;
    let mut last = (f64::NAN, f64::NAN);
    for _ in 0..100 {
        let start = &sc.start[m];
        let (s, sd) = eval_at(ctx, start, a, x, l, &mut sc.root_z);
        let (d, dd) = match side {
            Side::Lower => (s - tau_th, sd),
            Side::Upper => (tau_th - s, -sd),
        };
        last = (s, sd);
        if d >= 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= tol {
            break;
        }
        let newton = x - d / dd;
        if newton.is_finite() && (newton - x).abs() <= 0.25 * tol {
            // Converged: the Newton point (kept inside the bracket).
            x = newton.clamp(lo, hi);
            let (s, sd) = eval_at(ctx, &sc.start[m], a, x, l, &mut sc.root_z);
            last = (s, sd);
            break;
        }
        x = if newton > lo && newton < hi && newton.is_finite() {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    if !(last.0.is_finite() && last.1.is_finite()) {
        return Err(Error::numerical(format!(
            "switching law {:?}: event location produced a non-finite value near t = {} s",
            prop.laws[l].name,
            a + x
        )));
    }
    Ok(Root {
        t: a + x,
        law: l,
        side,
        s: last.0,
        sd: last.1,
    })
}
