//! Newmark-β reference integrator (average acceleration, γ = 1/2, β = 1/4) with switch handling.
//!
//! One step of length `h` from `(u, v, a)` at `t` solves
//!
//! ```text
//! (K_r + (2/h) D_r + (4/h²) M) u₁ = f_r + Re(f_h e^{iΩ(t+h)}) + M(4/h² u + 4/h v + a) + D_r(2/h u + v)
//! a₁ = 4/h² (u₁ − u) − 4/h v − a,   v₁ = v + h/2 (a + a₁)
//! ```
//!
//! (Newmark 1959; Géradin & Rixen, *Mechanical Vibrations*, §7.3). It is unconditionally stable
//! and second-order accurate for a smooth field. With switching the field is discontinuous; to
//! keep second order, a step whose end lies across a threshold — or whose cubic Hermite
//! interpolant of `s` dips across it — is not accepted: the crossing fraction `θ` is found by
//! Illinois iteration on *re-steps of length θh from the step start* (started from the root of
//! the Hermite interpolant), the state at the crossing is taken from that re-step, and the
//! integration restarts from the switch instant in the new regime with a consistent
//! acceleration `a = M⁻¹(f − D v − K u)`.
//!
//! The step is `dt/m` with `m = ⌈dt·steps_per_period/T⌉`, so output instants lie on the grid.
//! Steps of non-standard length (at switches) factorise their own effective stiffness: O(n³)
//! allocation-bearing work per switch, acceptable for a reference method.

use super::exact::{Side, StepEvent, StepOptions};
use super::PiecewiseSystem;
use crate::error::{Error, Result};
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;

struct NmRegime {
    regime: Vec<usize>,
    d: Mat<f64>,
    k: Mat<f64>,
    f: Vec<f64>,
    lu: PartialPivLu<f64>,
}

/// `(name, thresholds, stride in the regime list, functional terms)` of one law.
type NmLaw = (String, Vec<f64>, usize, Vec<(usize, f64)>);

/// Newmark integrator data for one system, one step.
pub struct NewmarkIntegrator {
    n: usize,
    omega: f64,
    dt: f64,
    h: f64,
    m: Mat<f64>,
    mlu: PartialPivLu<f64>,
    fh_re: Vec<f64>,
    fh_im: Vec<f64>,
    regimes: Vec<NmRegime>,
    laws: Vec<NmLaw>,
    tol_t: f64,
    opts: StepOptions,
}

fn matvec_add(a: &Mat<f64>, x: &[f64], alpha: f64, out: &mut [f64]) {
    for (j, &xj) in x.iter().enumerate() {
        let c = a.col(j);
        let s = alpha * xj;
        if s != 0.0 {
            for (i, o) in out.iter_mut().enumerate() {
                *o += c[i] * s;
            }
        }
    }
}

fn eff_lu(r_d: &Mat<f64>, r_k: &Mat<f64>, m: &Mat<f64>, h: f64) -> PartialPivLu<f64> {
    let n = m.nrows();
    let a0 = 4.0 / (h * h);
    let a1 = 2.0 / h;
    Mat::<f64>::from_fn(n, n, |i, j| r_k[(i, j)] + a1 * r_d[(i, j)] + a0 * m[(i, j)])
        .partial_piv_lu()
}

impl NewmarkIntegrator {
    /// Prepare the integrator: output step from `opts.dt` (default `T/256`), nominal Newmark step
    /// `T/steps_per_period` rounded down to divide the output step.
    pub fn new(sys: &PiecewiseSystem, steps_per_period: usize, opts: &StepOptions) -> Result<Self> {
        let n = sys.n();
        if steps_per_period == 0 {
            return Err(Error::input("Newmark: steps_per_period must be positive"));
        }
        let period = 2.0 * std::f64::consts::PI / sys.omega;
        let dt = match opts.dt {
            Some(dt) => dt,
            None if sys.omega > 0.0 => period / 256.0,
            None => return Err(Error::input("Ω = 0: the output step dt must be given")),
        };
        let href = if sys.omega > 0.0 {
            period / steps_per_period as f64
        } else {
            dt / steps_per_period as f64
        };
        let msub = (dt / href - 1e-9).ceil().max(1.0);
        let h = dt / msub;
        let regimes = sys
            .regime_combinations()
            .into_iter()
            .map(|r| {
                let (d, k, f) = sys.regime_matrices(&r);
                let lu = eff_lu(&d, &k, &sys.m, h);
                NmRegime {
                    regime: r,
                    d,
                    k,
                    f,
                    lu,
                }
            })
            .collect();
        let mut stride = 1;
        let mut laws = Vec::new();
        for law in sys.laws.iter().rev() {
            laws.push((
                law.name.clone(),
                law.thresholds.clone(),
                stride,
                law.functional.terms.clone(),
            ));
            stride *= law.n_regimes();
        }
        laws.reverse();
        let tol_t = opts.time_tolerance * if sys.omega > 0.0 { period } else { dt };
        Ok(NewmarkIntegrator {
            n,
            omega: sys.omega,
            dt,
            h,
            m: sys.m.clone(),
            mlu: sys.m.partial_piv_lu(),
            fh_re: sys.f_harmonic.iter().map(|z| z.re).collect(),
            fh_im: sys.f_harmonic.iter().map(|z| z.im).collect(),
            regimes,
            laws,
            tol_t,
            opts: opts.clone(),
        })
    }

    /// The Newmark step actually used (s).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Output step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    #[allow(clippy::needless_range_loop)]
    fn load(&self, reg: usize, t: f64, out: &mut [f64]) {
        let (sn, cs) = (self.omega * t).sin_cos();
        for i in 0..self.n {
            out[i] = self.regimes[reg].f[i] + self.fh_re[i] * cs - self.fh_im[i] * sn;
        }
    }

    /// Acceleration consistent with the equation of motion in regime `reg`.
    fn accel(&self, reg: usize, t: f64, u: &[f64], v: &[f64], a: &mut [f64]) {
        self.load(reg, t, a);
        let r = &self.regimes[reg];
        matvec_add(&r.k, u, -1.0, a);
        matvec_add(&r.d, v, -1.0, a);
        let rhs = Mat::<f64>::from_fn(self.n, 1, |i, _| a[i]);
        let sol = self.mlu.solve(&rhs);
        for i in 0..self.n {
            a[i] = sol[(i, 0)];
        }
    }

    /// Start a stepper at `t0` in state `x0 = [u; v]`.
    pub fn stepper(&self, t0: f64, x0: &[f64]) -> Result<NewmarkStepper<'_>> {
        let n = self.n;
        if x0.len() != 2 * n {
            return Err(Error::input("Newmark: initial state must have length 2n"));
        }
        let regime: Vec<usize> = self
            .laws
            .iter()
            .map(|(_, th, _, terms)| {
                let s: f64 = terms.iter().map(|&(i, c)| c * x0[i]).sum();
                let sd: f64 = terms.iter().map(|&(i, c)| c * x0[n + i]).sum();
                let mut r = 0;
                for (i, &tau) in th.iter().enumerate() {
                    if s > tau || (s == tau && sd >= 0.0) {
                        r = i + 1;
                    }
                }
                r
            })
            .collect();
        let reg = regime.iter().zip(&self.laws).map(|(&r, l)| r * l.2).sum();
        let u = x0[..n].to_vec();
        let v = x0[n..].to_vec();
        let mut a = vec![0.0; n];
        self.accel(reg, t0, &u, &v, &mut a);
        Ok(NewmarkStepper {
            nm: self,
            reg,
            t0,
            k: 0,
            t: t0,
            u,
            v,
            a,
            u1: vec![0.0; n],
            v1: vec![0.0; n],
            a1: vec![0.0; n],
            rhs: Mat::zeros(n, 1),
            forced: None,
            switches: 0,
            switches_in_step: 0,
        })
    }

    fn s_of(&self, l: usize, u: &[f64]) -> f64 {
        self.laws[l].3.iter().map(|&(i, c)| c * u[i]).sum()
    }

    fn bounds(&self, reg: usize, l: usize) -> [Option<(f64, Side)>; 2] {
        let r = self.regimes[reg].regime[l];
        let th = &self.laws[l].1;
        [
            (r > 0).then(|| (th[r - 1], Side::Lower)),
            (r < th.len()).then(|| (th[r], Side::Upper)),
        ]
    }
}

/// The state of a Newmark run.
pub struct NewmarkStepper<'p> {
    nm: &'p NewmarkIntegrator,
    reg: usize,
    t0: f64,
    k: u64,
    t: f64,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    u1: Vec<f64>,
    v1: Vec<f64>,
    a1: Vec<f64>,
    rhs: Mat<f64>,
    forced: Option<(usize, Side)>,
    switches: usize,
    switches_in_step: usize,
}

fn d_of(s: f64, tau: f64, side: Side) -> f64 {
    match side {
        Side::Lower => s - tau,
        Side::Upper => tau - s,
    }
}

impl<'p> NewmarkStepper<'p> {
    /// Current time.
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Switches so far.
    pub fn switches(&self) -> usize {
        self.switches
    }
    /// Current regimes.
    pub fn regime(&self) -> &[usize] {
        &self.nm.regimes[self.reg].regime
    }
    /// State `[u; v]`.
    pub fn state(&self, x: &mut [f64]) {
        let n = self.nm.n;
        x[..n].copy_from_slice(&self.u);
        x[n..].copy_from_slice(&self.v);
    }
    /// Displacement and velocity of one DOF.
    pub fn dof(&self, dof: usize) -> (f64, f64) {
        (self.u[dof], self.v[dof])
    }

    /// One Newmark step of length `h` from the current state into `(u1, v1, a1)`.
    fn trial(&mut self, h: f64, lu: Option<&PartialPivLu<f64>>) {
        let nm = self.nm;
        let n = nm.n;
        let r = &nm.regimes[self.reg];
        let a0 = 4.0 / (h * h);
        let a2 = 4.0 / h;
        let a1c = 2.0 / h;
        {
            let rhs = self
                .rhs
                .col_mut(0)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            nm.load(self.reg, self.t + h, rhs);
            for i in 0..n {
                self.u1[i] = a0 * self.u[i] + a2 * self.v[i] + self.a[i];
                self.v1[i] = a1c * self.u[i] + self.v[i];
            }
            matvec_add(&nm.m, &self.u1, 1.0, rhs);
            matvec_add(&r.d, &self.v1, 1.0, rhs);
        }
        let owned;
        let lu = match lu {
            Some(lu) => lu,
            None => {
                owned = eff_lu(&r.d, &r.k, &nm.m, h);
                &owned
            }
        };
        lu.solve_in_place(self.rhs.as_mut());
        for i in 0..n {
            let u1 = self.rhs[(i, 0)];
            let acc = a0 * (u1 - self.u[i]) - a2 * self.v[i] - self.a[i];
            self.v1[i] = self.v[i] + 0.5 * h * (self.a[i] + acc);
            self.u1[i] = u1;
            self.a1[i] = acc;
        }
    }

    fn accept(&mut self, h: f64) {
        std::mem::swap(&mut self.u, &mut self.u1);
        std::mem::swap(&mut self.v, &mut self.v1);
        std::mem::swap(&mut self.a, &mut self.a1);
        self.t += h;
    }

    /// Advance to the next output instant or the first switch before it.
    pub fn step(&mut self) -> Result<StepEvent> {
        let nm = self.nm;
        let t_next = self.t0 + (self.k + 1) as f64 * nm.dt;
        loop {
            let remaining = t_next - self.t;
            if remaining <= nm.tol_t {
                self.t = t_next;
                self.k += 1;
                self.forced = None;
                self.switches_in_step = 0;
                let bad = self.u.iter().chain(&self.v).any(|x| !x.is_finite())
                    || self
                        .u
                        .iter()
                        .chain(&self.v)
                        .map(|x| x * x)
                        .sum::<f64>()
                        .sqrt()
                        > nm.opts.max_state_norm;
                if bad {
                    return Err(Error::numerical(format!(
                        "Newmark: the state diverged or is not finite at t = {t_next:.9} s"
                    )));
                }
                return Ok(StepEvent::Sample {
                    k: self.k,
                    t: t_next,
                });
            }
            // Step to the next grid point (grid relative to the output instants).
            let nsub = ((remaining / nm.h) - 1e-9).ceil().max(1.0);
            let frac = remaining - (nsub - 1.0) * nm.h;
            let regular = (frac - nm.h).abs() <= 1e-9 * nm.h;
            let h = if regular { nm.h } else { frac };
            if regular {
                self.trial(h, Some(&nm.regimes[self.reg].lu));
            } else {
                self.trial(h, None);
            }
            if let Some((l, side, theta_hi)) = self.detect(h) {
                return self.locate_and_switch(l, side, h, theta_hi);
            }
            self.accept(h);
            self.forced = None;
        }
    }

    /// A crossing in the trial step of length `h`: `(law, side, fraction bracketing the first
    /// root from above)`.
    fn detect(&self, h: f64) -> Option<(usize, Side, f64)> {
        let nm = self.nm;
        let mut best: Option<(usize, Side, f64)> = None;
        for l in 0..nm.laws.len() {
            let terms = &nm.laws[l].3;
            let s0 = nm.s_of(l, &self.u);
            let s1 = nm.s_of(l, &self.u1);
            let sd0: f64 = terms.iter().map(|&(i, c)| c * self.v[i]).sum();
            let sd1: f64 = terms.iter().map(|&(i, c)| c * self.v1[i]).sum();
            for (tau, side) in nm.bounds(self.reg, l).into_iter().flatten() {
                let sign = if side == Side::Lower { 1.0 } else { -1.0 };
                let mut d0 = d_of(s0, tau, side);
                if self.forced == Some((l, side)) || d0 < 0.0 {
                    d0 = 0.0;
                }
                let d1 = d_of(s1, tau, side);
                let (g0, g1) = (sign * sd0 * h, sign * sd1 * h);
                let theta = if d1 < 0.0 {
                    Some(1.0)
                } else {
                    // Cubic Hermite p(θ) = d0 H00 + g0 H10 + d1 H01 + g1 H11: its minima.
                    hermite_dip(d0, g0, d1, g1)
                };
                if let Some(th) = theta {
                    if best.is_none_or(|b| th < b.2) {
                        best = Some((l, side, th));
                    }
                }
            }
        }
        best
    }

    fn locate_and_switch(
        &mut self,
        l: usize,
        side: Side,
        h: f64,
        theta_hi: f64,
    ) -> Result<StepEvent> {
        let nm = self.nm;
        let tau = nm
            .bounds(self.reg, l)
            .into_iter()
            .flatten()
            .find(|b| b.1 == side)
            .unwrap()
            .0;
        let d_at = |st: &mut Self, theta: f64| -> f64 {
            st.trial(theta * h, None);
            d_of(nm.s_of(l, &st.u1), tau, side)
        };
        let mut lo = 0.0f64;
        let mut dlo = d_of(nm.s_of(l, &self.u), tau, side).max(0.0);
        if self.forced == Some((l, side)) {
            dlo = 0.0;
        }
        let mut hi = theta_hi;
        let mut dhi = d_at(self, hi);
        if dhi >= 0.0 {
            // The Hermite dip was not confirmed by a real re-step: take the step as it is.
            self.trial(h, None);
            self.accept(h);
            self.forced = None;
            return self.step();
        }
        let tol = nm.tol_t / h;
        let mut side_kept = 0i32;
        let mut theta = hi;
        for _ in 0..60 {
            theta = if dlo - dhi > 0.0 {
                lo + (hi - lo) * dlo / (dlo - dhi)
            } else {
                0.5 * (lo + hi)
            };
            if !(theta > lo && theta < hi) {
                theta = 0.5 * (lo + hi);
            }
            let d = d_at(self, theta);
            if d < 0.0 {
                hi = theta;
                dhi = d;
                if side_kept == -1 {
                    dlo *= 0.5;
                }
                side_kept = -1;
            } else {
                lo = theta;
                dlo = d;
                if side_kept == 1 {
                    dhi *= 0.5;
                }
                side_kept = 1;
                if d == 0.0 {
                    break;
                }
            }
            if hi - lo <= tol {
                break;
            }
        }
        // Accept the re-step to the crossing (the last trial was at `theta`).
        let t_sw = self.t + theta * h;
        self.accept(theta * h);
        self.t = t_sw;
        let rold = nm.regimes[self.reg].regime[l];
        let rnew = match side {
            Side::Lower => rold - 1,
            Side::Upper => rold + 1,
        };
        let stride = nm.laws[l].2;
        self.reg = self.reg - rold * stride + rnew * stride;
        let (u, v) = (self.u.clone(), self.v.clone());
        let mut a = vec![0.0; nm.n];
        nm.accel(self.reg, t_sw, &u, &v, &mut a);
        self.a = a;
        self.forced = Some((
            l,
            match side {
                Side::Lower => Side::Upper,
                Side::Upper => Side::Lower,
            },
        ));
        self.switches += 1;
        self.switches_in_step += 1;
        if self.switches_in_step > nm.opts.max_switches_per_step {
            return Err(Error::numerical(format!(
                "Newmark: {} switched more than {} times in one output step near \
                 t = {t_sw:.12} s: sliding or chattering motion",
                nm.laws[l].0, nm.opts.max_switches_per_step
            )));
        }
        Ok(StepEvent::Switch {
            t: t_sw,
            law: l,
            from: rold,
            to: rnew,
        })
    }
}

/// First interior minimum of the cubic Hermite interpolant on `[0, 1]` with values `d0, d1 ≥ 0`
/// and scaled slopes `g0, g1` at which the interpolant is negative: returns that fraction.
fn hermite_dip(d0: f64, g0: f64, d1: f64, g1: f64) -> Option<f64> {
    // p(θ) = d0 + g0 θ + c2 θ² + c3 θ³
    let c2 = -3.0 * d0 - 2.0 * g0 + 3.0 * d1 - g1;
    let c3 = 2.0 * d0 + g0 - 2.0 * d1 + g1;
    // p'(θ) = g0 + 2 c2 θ + 3 c3 θ²
    let p = |t: f64| d0 + t * (g0 + t * (c2 + t * c3));
    let mut roots = [f64::NAN; 2];
    if c3.abs() < 1e-300 {
        if c2 != 0.0 {
            roots[0] = -g0 / (2.0 * c2);
        }
    } else {
        let disc = 4.0 * c2 * c2 - 12.0 * c3 * g0;
        if disc >= 0.0 {
            let sq = disc.sqrt();
            roots[0] = (-2.0 * c2 - sq) / (6.0 * c3);
            roots[1] = (-2.0 * c2 + sq) / (6.0 * c3);
        }
    }
    let mut best: Option<f64> = None;
    for r in roots {
        if r > 0.0 && r < 1.0 && p(r) < 0.0 && best.is_none_or(|b| r < b) {
            best = Some(r);
        }
    }
    best
}
