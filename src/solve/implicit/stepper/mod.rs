//! The Radau IIA stepper on the second-order system, with error control, events and dense
//! output.
//!
//! **Stages.** With stage accelerations `A_j` (j = 1..3) the stage velocities and displacements
//! are `V_i = v + h Σ a_ij A_j` and `U_i = u + h c_i v + h² Σ (A²)_ij A_j`, and the collocation
//! equations are `R_i = M A_i + C(t_i) V_i + K U_i − f(t_i, U_i, V_i) = 0`. Their Newton matrix
//! is `I⊗M + h A⊗C̃ + h² A²⊗K̃` (`C̃ = C + ΩG − ∂f/∂u̇`, `K̃ = K − ∂f/∂u`); with `A = TΛT⁻¹` it
//! is block-diagonal in `W = (T⁻¹⊗I) A`: one real `E₁ = M + hλ₁C̃ + h²λ₁²K̃` and one complex
//! `E₂ = M + hλ₂C̃ + h²λ₂²K̃`, each n×n. No 2n first-order form is ever built.
//!
//! **Factorisations** are cached per (modes of the elements, step level): steps are quantised
//! to `h = 2^{ℓ/8}` s, so a piecewise-affine case refactorises only when it meets a new
//! (regime, level) pair, and its Newton iteration — the Jacobian being exact — takes one
//! solve per step. On a reduced model's dense factorisations, at constant speed, that solve is
//! itself precomputed per pair as an affine map of the step's start ([`affine`]): two dense
//! products and one `sin_cos` per step. Otherwise (smooth nonlinear elements, a varying speed) the simplified Newton
//! iteration runs to convergence and the Jacobian is refreshed when it contracts slowly.
//!
//! **Error.** RADAU5's estimate in second-order form: `r = h(Σ e_i F_i − γ₀ f₀)`,
//! `F_i = (V_i, A_i)`, filtered by `(I − hγ₀J)⁻¹`, which in second-order form is
//! `E₁ e_v = M r_v − hγ₀ K̃ r_u`, `e_u = r_u + hγ₀ e_v`. Weighted RMS norm with
//! `atol + rtol |x|` (velocities: `atol·ω_ref`). Step factor `0.9 err^{−1/4}` in `[0.2, 4]`.
//! After a switch the first step is at most one level above the first step accepted after
//! the last switch into the same modes: the controller's level is that of the old modes, and
//! entering a stiff contact from it was rejected three times per switch on the seed rig.
//!
//! **Dense output and events.** Between step ends the quintic Hermite interpolant on
//! `(u, u̇, ü)` at both ends gives samples exactly at the requested instants. Event functions
//! are checked at θ = ¼, ½, ¾, 1 of each accepted step; the first crossing is found by Illinois
//! iteration on the interpolant, the step is cut there, the element's mode changes and the
//! integration restarts from the interpolated state with a consistent acceleration.

use super::problem::NonlinearSystem;
use super::radau::Tableau;
use super::ImplicitOptions;
use crate::error::{Error, Result};
use crate::fault::ForceInput;
use crate::solve::{StepEvent, StepOptions};
use faer::linalg::solvers::PartialPivLu;
use faer::{c64, Mat};
use std::collections::HashMap;

mod affine;
mod collocation;
mod events;
mod factor;
mod forces;
mod tangent;
use events::{hermite_vec, interpolate, interpolate_all};
use factor::{Factor, Ops};
use tangent::TangentState;

pub(crate) use super::dense::gemv_add;
pub(crate) use collocation::stage_states;

struct ElemInfo {
    dofs: Vec<usize>,
    n_ev: usize,
}

/// Levels above the remembered first step at which the first step after a switch is tried.
const RESTART_PROBE: i64 = 1;

/// Step levels per halving of the step: lengths are quantised to `h = 2^{ℓ/L}` so that a
/// piecewise-affine case meets few (modes, level) pairs to factorise.
const LEVELS: i64 = 8;

/// Step level of a length: `h = 2^{ℓ/L}`, rounded down.
fn level_of(h: f64) -> i64 {
    (LEVELS as f64 * h.log2()).floor() as i64
}
fn h_of(level: i64) -> f64 {
    (level as f64 / LEVELS as f64).exp2()
}

/// Per-element scratch (local DOF values, forces and Jacobians).
#[derive(Default)]
struct Local {
    q: Vec<f64>,
    qd: Vec<f64>,
    f: Vec<f64>,
    jq: Vec<f64>,
    jv: Vec<f64>,
    g: Vec<f64>,
    /// Event values at the checks of one step, per event (`find_event`).
    checks: Vec<[f64; 5]>,
}

/// One accepted step kept for dense output: Hermite data on `[t, t + h]`, used up to `θ_end`.
struct Segment {
    t: f64,
    h: f64,
    th_end: f64,
    x: [Vec<f64>; 6],
    switch: Option<(usize, usize, usize, f64)>,
}

/// A run of the implicit integrator (see the module documentation).
pub struct ImplicitStepper<'s> {
    sys: &'s NonlinearSystem,
    tb: Tableau,
    opts: ImplicitOptions,
    step_opts: StepOptions,
    n: usize,
    dt: f64,
    t0: f64,
    k: u64,
    h_max: f64,
    atol_v: f64,
    exact_jac: bool,
    /// Solve the stages of a step by the precomputed map of [`affine`] where it applies.
    affine_map: bool,
    m_lu: PartialPivLu<f64>,
    ops: Ops,
    elems: Vec<ElemInfo>,
    modes: Vec<usize>,
    // Integrator state.
    t: f64,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    level: i64,
    cache: factor::FactorCache,
    // Stage buffers (3n each, stage-major).
    sa: Vec<f64>,
    sv: Vec<f64>,
    su: Vec<f64>,
    sr: Vec<f64>,
    w1: Mat<f64>,
    w2: Mat<c64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    /// Weights `1/(atol + rtol|x|)` of `[u; v]` at the step's start (Newton's norm).
    wt: Vec<f64>,
    /// Scratch of [`Self::residuals_affine`].
    aff: [Vec<f64>; 4],
    loc: Local,
    seg: Option<Segment>,
    spare: [Vec<f64>; 6],
    out_theta: f64,
    /// The perturbation carried alongside (Lyapunov exponent), when asked for.
    tan: Option<Box<TangentState>>,
    // Counters.
    /// Step-size control: the previous attempt was rejected; `(h, max(err, 0.01))` of the last
    /// accepted step (Gustafsson); refresh the Jacobian at the next step; the length of the
    /// last accepted step when it ended without a switch (its stages then start Newton).
    rejected_last: bool,
    last_accepted: Option<(f64, f64)>,
    refresh_next: bool,
    prev_h: Option<f64>,
    /// Per combination of modes, the level of the first step accepted after the last switch
    /// into it, and whether the current step is such a first step.
    restart: HashMap<Vec<usize>, i64>,
    after_switch: bool,
    switches: usize,
    switches_since_sample: usize,
    n_steps: usize,
    n_rejected: usize,
    n_factor: usize,
}

impl<'s> ImplicitStepper<'s> {
    /// Start at `t0` from `x0 = [u; v]`; samples every `step.dt` (default: 1/256 of the
    /// forcing period at the largest speed).
    pub fn new(
        sys: &'s NonlinearSystem,
        opts: &ImplicitOptions,
        step: &StepOptions,
        t0: f64,
        x0: &[f64],
    ) -> Result<Self> {
        let n = sys.n();
        if x0.len() != 2 * n {
            return Err(Error::input("implicit: initial state must have length 2n"));
        }
        if !(opts.rtol > 0.0 && opts.atol > 0.0 && opts.rtol < 1.0) {
            return Err(Error::input(format!(
                "implicit: tolerances must be positive (rtol {} < 1, atol {})",
                opts.rtol, opts.atol
            )));
        }
        let w_ref = sys
            .speed
            .max_omega()
            .max(sys.harmonic.as_ref().map_or(0.0, |h| h.0));
        let period = if w_ref > 0.0 {
            2.0 * std::f64::consts::PI / w_ref
        } else {
            f64::INFINITY
        };
        let dt = match step.dt {
            Some(dt) if dt > 0.0 && dt.is_finite() => dt,
            Some(dt) => return Err(Error::input(format!("implicit: output step {dt} s"))),
            None if period.is_finite() => period / 256.0,
            None => return Err(Error::input("Ω = 0: the output step dt must be given")),
        };
        let h_max = opts.h_max.unwrap_or(if period.is_finite() {
            period / 16.0
        } else {
            64.0 * dt
        });
        let m_lu = sys.m.partial_piv_lu();
        let elems: Vec<ElemInfo> = sys
            .elements
            .iter()
            .map(|e| ElemInfo {
                dofs: e.dofs().to_vec(),
                n_ev: e.n_events(),
            })
            .collect();
        if let Some(bad) = elems.iter().flat_map(|e| &e.dofs).find(|&&d| d >= n) {
            return Err(Error::input(format!(
                "implicit: a force element reads DOF {bad} (n = {n})"
            )));
        }
        let mmax = elems.iter().map(|e| e.dofs.len()).max().unwrap_or(0);
        let gmax = elems.iter().map(|e| e.n_ev).max().unwrap_or(0);
        let loc = Local {
            q: vec![0.0; mmax],
            qd: vec![0.0; mmax],
            f: vec![0.0; mmax],
            jq: vec![0.0; mmax * mmax],
            jv: vec![0.0; mmax * mmax],
            g: vec![0.0; gmax],
            checks: Vec::with_capacity(gmax),
        };
        let exact_jac = sys.elements.iter().all(|e| e.piecewise_affine())
            && (sys.gyro.is_none() || sys.speed.is_constant());
        let z = || vec![0.0; n];
        let mut st = ImplicitStepper {
            sys,
            tb: Tableau::radau_iia5(),
            opts: *opts,
            step_opts: step.clone(),
            n,
            dt,
            t0,
            k: 0,
            h_max,
            atol_v: opts.atol * w_ref.max(1.0),
            exact_jac,
            affine_map: false,
            m_lu,
            ops: Ops::new(sys, &elems),
            elems,
            modes: Vec::new(),
            t: t0,
            u: x0[..n].to_vec(),
            v: x0[n..].to_vec(),
            a: z(),
            level: level_of(h_max / 16.0),
            cache: Default::default(),
            sa: vec![0.0; 3 * n],
            sv: vec![0.0; 3 * n],
            su: vec![0.0; 3 * n],
            sr: vec![0.0; 3 * n],
            w1: Mat::zeros(n, 1),
            w2: Mat::zeros(n, 1),
            tmp: z(),
            tmp2: z(),
            wt: vec![0.0; 2 * n],
            aff: [z(), z(), z(), z()],
            loc,
            seg: None,
            spare: [z(), z(), z(), z(), z(), z()],
            out_theta: 0.0,
            tan: None,
            rejected_last: false,
            last_accepted: None,
            refresh_next: false,
            prev_h: None,
            restart: HashMap::new(),
            after_switch: false,
            switches: 0,
            switches_since_sample: 0,
            n_steps: 0,
            n_rejected: 0,
            n_factor: 0,
        };
        st.affine_map = st.affine_map_applies();
        st.modes = st.initial_modes();
        st.consistent_acceleration();
        Ok(st)
    }

    fn initial_modes(&mut self) -> Vec<usize> {
        let (om, _, phi) = self.sys.speed.at(self.t);
        (0..self.elems.len())
            .map(|e| {
                self.gather(e);
                let x = ForceInput {
                    t: self.t,
                    phi,
                    omega: om,
                    q: &self.loc.q[..self.elems[e].dofs.len()],
                    qd: &self.loc.qd[..self.elems[e].dofs.len()],
                };
                self.sys.elements[e].initial_mode(&x)
            })
            .collect()
    }

    /// Take one accepted step (with retries) from the current state and set the segment.
    fn advance(&mut self) -> Result<()> {
        let n = self.n;
        let mut refresh = std::mem::take(&mut self.refresh_next);
        loop {
            let mut level = self.level.min(level_of(self.h_max));
            let mut h = h_of(level);
            let mut lv = Some(level);
            let mut landing = None;
            if let Some(&bp) = self.sys.speed.breakpoints().iter().find(|&&b| b > self.t) {
                if bp - self.t < h * (1.0 + 1e-9) {
                    h = bp - self.t;
                    lv = None;
                    landing = Some(bp);
                }
            }
            if h < 1e-14 * self.t.abs().max(1.0) {
                return Err(Error::numerical(format!(
                    "implicit: step size underflow at t = {:.9} s (h = {h:e})",
                    self.t
                )));
            }
            let nf = self.n_factor;
            let fac = self.factor(h, lv, refresh);
            let fresh = self.n_factor > nf;
            refresh = false;
            let Some((rate, iters)) = self.newton(h, &fac) else {
                self.n_rejected += 1;
                self.rejected_last = true;
                self.prev_h = None;
                if !self.exact_jac && !fresh {
                    // A stale Jacobian: refresh it at the same length before cutting the step
                    // (RADAU5 does the same); cutting at once starts an accept-reject cycle.
                    refresh = true;
                    continue;
                }
                self.level = level - LEVELS;
                continue;
            };
            let err = self.error(h, &fac);
            if !err.is_finite() {
                self.n_rejected += 1;
                self.rejected_last = true;
                self.prev_h = None;
                self.level = level - LEVELS;
                continue;
            }
            // Safety factor lowered when Newton needed many iterations (RADAU5), and
            // Gustafsson's predictive controller (Hairer & Wanner §IV.8, eq. 8.21): the
            // smaller of the standard and the predicted factor, which damps the growth that
            // runs into the next rejection.
            let safe = (0.9 * 21.0 / (iters as f64 + 20.0)).min(0.9);
            // x^{-1/4} as two square roots (a `powf` per step was 1.6 % of an implicit run;
            // the factor is quantised to a level next, so the last bit does not matter).
            let mut fac_h = (safe / err.max(1e-10).sqrt().sqrt()).clamp(0.2, 4.0);
            if err > 1.0 {
                self.n_rejected += 1;
                self.rejected_last = true;
                self.prev_h = None;
                self.level = level_of(h * fac_h).min(level - 1);
                continue;
            }
            // A one-off length (landing on a breakpoint) is not the controller's choice: it
            // neither enters nor uses the predictive history, so that the level after the
            // landing is the one before it, as with a plain ramp.
            if lv.is_some() {
                if let Some((h_acc, err_acc)) = self.last_accepted {
                    let g = safe * (h / h_acc) * (err_acc / (err * err).max(1e-20)).sqrt().sqrt();
                    fac_h = fac_h.min(g.clamp(0.2, 4.0));
                }
                self.last_accepted = Some((h, err.max(1e-2)));
            }
            if self.rejected_last {
                fac_h = fac_h.min(1.0);
            }
            self.rejected_last = false;
            if !self.exact_jac && rate > 0.5 {
                // Slow contraction: the Jacobian for the next step is made fresh.
                self.refresh_next = true;
            }
            // Accepted: the proposed next level (no growth right after a one-off length).
            level = level_of(h * fac_h);
            if lv.is_none() {
                level = level.min(self.level);
            }
            self.level = level;
            self.n_steps += 1;
            if std::mem::take(&mut self.after_switch) {
                match self.restart.get_mut(&self.modes) {
                    Some(l) => *l = level_of(h),
                    None => {
                        self.restart.insert(self.modes.clone(), level_of(h));
                    }
                }
            }
            // Segment: start data, end data.
            let mut x = std::mem::take(&mut self.spare);
            x[0].copy_from_slice(&self.u);
            x[1].copy_from_slice(&self.v);
            x[2].copy_from_slice(&self.a);
            x[3].copy_from_slice(&self.su[2 * n..]);
            x[4].copy_from_slice(&self.sv[2 * n..]);
            x[5].copy_from_slice(&self.sa[2 * n..]);
            let mut seg = Segment {
                t: self.t,
                h,
                th_end: 1.0,
                x,
                switch: None,
            };
            self.tangent_step(h, &fac)?;
            let event = self.find_event(&seg);
            match event {
                None => {
                    self.tangent_to_end();
                    self.u.copy_from_slice(&seg.x[3]);
                    self.v.copy_from_slice(&seg.x[4]);
                    self.a.copy_from_slice(&seg.x[5]);
                    // Land exactly on a breakpoint (so that it is not met again).
                    self.t = landing.unwrap_or(seg.t + h);
                    self.prev_h = Some(h);
                }
                Some((e, j, th)) => {
                    self.prev_h = None;
                    seg.th_end = th;
                    let mut u = std::mem::take(&mut self.u);
                    let mut v = std::mem::take(&mut self.v);
                    interpolate_all(&seg, th, &mut u, &mut v);
                    self.u = u;
                    self.v = v;
                    self.t = seg.t + th * h;
                    self.gather(e);
                    let (om, _, phi) = self.sys.speed.at(self.t);
                    let m = self.elems[e].dofs.len();
                    let xin = ForceInput {
                        t: self.t,
                        phi,
                        omega: om,
                        q: &self.loc.q[..m],
                        qd: &self.loc.qd[..m],
                    };
                    let from = self.modes[e];
                    let to = self.sys.elements[e].next_mode(from, j, &xin);
                    if self.tan.is_some() {
                        // The field before the switch at the switching point, then the jump.
                        self.consistent_acceleration();
                        self.tangent_at_switch(e, j, from, to, h, th);
                    }
                    self.modes[e] = to;
                    // The first step in the new modes: no longer than the first step accepted
                    // after the last switch into them (the new modes' fast dynamics, a
                    // contact's ringing, start there; the controller's level is the old
                    // modes').
                    if let Some(&l) = self.restart.get(&self.modes) {
                        self.level = self.level.min(l + RESTART_PROBE);
                    }
                    self.after_switch = true;
                    self.consistent_acceleration();
                    self.tangent_after_switch();
                    self.switches += 1;
                    self.switches_since_sample += 1;
                    seg.switch = Some((e, from, to, self.t));
                    if self.switches_since_sample > self.step_opts.max_switches_per_step {
                        return Err(Error::numerical(format!(
                            "implicit: {} switched more than {} times between two samples \
                             near t = {:.12} s: sliding or chattering motion",
                            self.sys.elements[e].name(),
                            self.step_opts.max_switches_per_step,
                            self.t
                        )));
                    }
                }
            }
            let norm = self
                .u
                .iter()
                .chain(&self.v)
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt();
            if !norm.is_finite() || norm > self.step_opts.max_state_norm {
                return Err(Error::numerical(format!(
                    "implicit: the state diverged or is not finite at t = {:.9} s",
                    self.t
                )));
            }
            if let Some(old) = self.seg.replace(seg) {
                self.spare = old.x;
            } else {
                self.spare = Default::default();
                for s in self.spare.iter_mut() {
                    *s = vec![0.0; n];
                }
            }
            return Ok(());
        }
    }

    /// Advance to the next output instant or the next switch before it.
    pub fn step(&mut self) -> Result<StepEvent> {
        loop {
            if let Some(seg) = &mut self.seg {
                let ts = self.t0 + (self.k + 1) as f64 * self.dt;
                let t_end = seg.t + seg.th_end * seg.h;
                if ts <= t_end {
                    self.k += 1;
                    self.out_theta = ((ts - seg.t) / seg.h).clamp(0.0, 1.0);
                    self.switches_since_sample = 0;
                    return Ok(StepEvent::Sample { k: self.k, t: ts });
                }
                if let Some((e, from, to, t)) = seg.switch.take() {
                    self.out_theta = seg.th_end;
                    return Ok(StepEvent::Switch {
                        t,
                        law: e,
                        from,
                        to,
                    });
                }
            }
            self.advance()?;
        }
    }

    /// Displacement and velocity of one DOF at the last returned instant.
    pub fn dof(&self, d: usize) -> (f64, f64) {
        match &self.seg {
            Some(seg) => interpolate(seg, self.out_theta, d),
            None => (self.u[d], self.v[d]),
        }
    }

    /// State `[u; v]` at the last returned instant.
    pub fn state(&self, x: &mut [f64]) {
        let n = self.n;
        for d in 0..n {
            let (u, v) = self.dof(d);
            x[d] = u;
            x[n + d] = v;
        }
    }

    /// Time of the last returned instant.
    pub fn time(&self) -> f64 {
        match &self.seg {
            Some(seg) => seg.t + self.out_theta * seg.h,
            None => self.t,
        }
    }

    /// Index `k` of the last returned sample `t0 + k·dt` (0 before the first).
    pub fn sample_index(&self) -> u64 {
        self.k
    }

    /// Number of DOF.
    pub fn n_dof(&self) -> usize {
        self.n
    }

    /// Current modes, one per element.
    pub fn modes(&self) -> &[usize] {
        &self.modes
    }

    /// Counters: (accepted steps, rejected steps, factorisations, switches).
    pub fn stats(&self) -> StepperStats {
        StepperStats {
            steps: self.n_steps,
            rejected: self.n_rejected,
            factorisations: self.n_factor,
            switches: self.switches,
        }
    }
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct StepperStats {
    pub steps: usize,
    pub rejected: usize,
    pub factorisations: usize,
    pub switches: usize,
}
