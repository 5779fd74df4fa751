//! Filippov sliding on a threshold with a force jump.
//!
//! On the threshold `s = wᵀu = τ` of a law whose restoring force jumps from
//! `F_a = k_a τ + f0_a` (below) to `F_b = k_b τ + f0_b` (above), the fields on both sides push
//! the motion into the surface when `s̈_b < 0 < s̈_a`. Since `s̈_R = wᵀM⁻¹(r − w F_R)` decreases
//! in `F_R` (`r`: every other force), that is `F_a < F_* < F_b` with the force that holds the
//! motion on the surface,
//!
//! ```text
//! F_* = wᵀM⁻¹ r / wᵀM⁻¹w   (the s̈ = 0 member of Filippov's convex combination).
//! ```
//!
//! The sliding motion is the system constrained to `s = τ`, `ṡ = 0`, with the law's force the
//! constraint force `F_*` (Filippov 1988, §2.4; for impact oscillators, di Bernardo et al.,
//! *Piecewise-smooth Dynamical Systems*, 2008, §2.2). For a one-DOF functional `s = c·u_p` it is
//! the linear system of the remaining DOFs `r` with `u_p = τ/c` held:
//!
//! ```text
//! M_rr ü_r + D_rr u̇_r + K_rr u_r = f_r − K_rp τ/c + Re(f_h,r e^{iΩt}),
//! c F_* = f_p − K_pp τ/c + Re(f_h,p e^{iΩt}) − M_pr ü_r − D_pr u̇_r − K_pr u_r,
//! ```
//!
//! so it is integrated exactly by the same modal propagator, with `F_*` — affine in the reduced
//! state and harmonic in time — as the event functional: sliding lasts while
//! `F_a < F_* < F_b`; when `F_*` leaves through `F_a` the motion enters the regime below
//! (`s̈_a < 0`), through `F_b` the regime above.
//!
//! # Tangent dynamics
//! A perturbation `δx` is carried through a sliding episode by three maps (derivation and
//! sources in `docs/theory.md`, "Tangent dynamics through sliding"):
//!
//! ```text
//! entry:   δx_r = R δx                 (δu_p, δv_p removed: the limit of chattering, in which
//!                                        the kept DOFs are continuous and see the sliding field)
//! sliding: δx_r(t) = e^{A_s (t − t_e)} δx_r(t_e)   (the reduced modal propagator, exactly)
//! exit:    δx⁺ = L₀ δx_r               (identity saltation: F_* = F_R at the exit, so the free
//!                                        field of the regime entered equals the sliding field)
//! ```
//!
//! with `L₀` the lift with `δu_p = δv_p = 0` ([`SlidingBase::reduce_cols`],
//! [`SlidingBase::lift_cols`]; di Bernardo et al. 2008, ch. 7, for the saltation at exit).

use super::bases::{LawInfo, ZERO};
use super::{level_tables, ExactPropagator, StepOptions};
use crate::error::{Error, Result};
use crate::fault::{Functional, Regime, SwitchingLaw};
use crate::solve::modal::LawModal;
use crate::solve::PiecewiseSystem;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// The constrained system of one (law, threshold) and its exit functional.
#[derive(Debug, Clone)]
pub(crate) struct SlidingBase {
    /// Propagator of the reduced system; its one law is `F_* − g0` with thresholds
    /// `F_a − g0 < F_b − g0`, and the motion runs in its middle regime.
    pub prop: ExactPropagator,
    /// The held DOF and its value.
    pub p: usize,
    pub u_p: f64,
    /// `F_* = gᵀ x_r + g0 + Re(g_h e^{iΩt})`.
    g: Vec<f64>,
    g0: f64,
    gh: c64,
    pub f_lo: f64,
    pub f_up: f64,
}

impl SlidingBase {
    /// Build the sliding motion on threshold `th` of law `l` of `sys`.
    pub fn new(
        sys: &PiecewiseSystem,
        l: usize,
        th: usize,
        opts: &StepOptions,
        dt: f64,
    ) -> Result<Self> {
        let law = &sys.laws[l];
        let unsupported = |why: &str| {
            Error::numerical(format!(
                "{}: the motion slides on its force jump at {:.6e}, but {why}",
                law.name, law.thresholds[th]
            ))
        };
        if sys.laws.len() != 1 {
            return Err(unsupported(
                "sliding is integrated only for a system with one switching law",
            ));
        }
        if sys.n() < 2 {
            return Err(unsupported(
                "sliding of a one-DOF system is not integrated (nothing moves once it is held)",
            ));
        }
        let (p, coef) = match law.functional.terms[..] {
            [(p, c)] if c != 0.0 => (p, c),
            _ => return Err(unsupported("sliding needs a one-DOF functional s = c·u_p")),
        };
        let tau = law.thresholds[th];
        let (ra, rb) = (law.regimes[th], law.regimes[th + 1]);
        let (f_lo, f_up) = (ra.k * tau + ra.f0, rb.k * tau + rb.f0);
        if f_lo >= f_up {
            return Err(unsupported(
                "the force jump is downward, so no sliding is attracting",
            ));
        }
        let n = sys.n();
        let keep: Vec<usize> = (0..n).filter(|&i| i != p).collect();
        let nr = n - 1;
        let sub = |a: &Mat<f64>| Mat::<f64>::from_fn(nr, nr, |i, j| a[(keep[i], keep[j])]);
        let u_p = tau / coef;
        let (m, d, k) = (sub(&sys.m), sub(&sys.d), sub(&sys.k));
        let f_r: Vec<f64> = keep
            .iter()
            .map(|&i| sys.f_const[i] - sys.k[(i, p)] * u_p)
            .collect();
        let fh_r: Vec<c64> = keep.iter().map(|&i| sys.f_harmonic[i]).collect();
        // G = M_pr M_rr⁻¹ (M symmetric: M_rr Gᵀ = M_rp).
        let gt = m
            .partial_piv_lu()
            .solve(Mat::<f64>::from_fn(nr, 1, |i, _| sys.m[(keep[i], p)]));
        let gdot = |row: &dyn Fn(usize) -> f64| (0..nr).map(|i| gt[(i, 0)] * row(i)).sum::<f64>();
        let mut g = vec![0.0; 2 * nr];
        for j in 0..nr {
            g[j] = (gdot(&|i| k[(i, j)]) - sys.k[(p, keep[j])]) / coef;
            g[nr + j] = (gdot(&|i| d[(i, j)]) - sys.d[(p, keep[j])]) / coef;
        }
        let mut g0 = (sys.f_const[p] - sys.k[(p, p)] * u_p - gdot(&|i| f_r[i])) / coef;
        let mut gh =
            (sys.f_harmonic[p] - (0..nr).map(|i| fh_r[i] * gt[(i, 0)]).sum::<c64>()) / coef;
        if sys.omega == 0.0 {
            g0 += gh.re;
            gh = ZERO;
        }
        let red = PiecewiseSystem {
            m,
            d,
            k,
            laws: Vec::new(),
            omega: sys.omega,
            f_harmonic: fh_r,
            f_const: f_r,
        };
        let mut prop = ExactPropagator::new(
            &red,
            &StepOptions {
                dt: Some(dt),
                ..opts.clone()
            },
        )?;
        // The exit functional as a law of three identical regimes.
        let exit_law = SwitchingLaw {
            name: format!("{} (sliding force)", law.name),
            functional: Functional { terms: Vec::new() },
            thresholds: vec![f_lo - g0, f_up - g0],
            regimes: vec![
                Regime {
                    k: 0.0,
                    c: 0.0,
                    f0: 0.0
                };
                3
            ],
        };
        let mut info = LawInfo::new(
            &exit_law,
            1,
            vec![0.0; nr],
            1e-13 * f_up.abs().max(f_lo.abs()),
        );
        info.active = vec![true, true];
        let rm0 = prop.regimes.pop().expect("one regime");
        let nk = rm0.nk();
        let c: Vec<c64> = (0..nk)
            .map(|j| (0..2 * nr).map(|i| rm0.vw[(i, j)] * g[i]).sum())
            .collect();
        let clam = c
            .iter()
            .zip(&rm0.lambda)
            .map(|(c, l)| (c * l).norm())
            .collect();
        let ah = (0..2 * nr).map(|i| rm0.xh[i] * g[i]).sum::<c64>() + gh;
        let lm = LawModal {
            c,
            clam,
            ah,
            qh: sys.omega * sys.omega * ah.norm(),
        };
        prop.regimes = (0..3)
            .map(|r| {
                let mut rm = rm0.clone();
                rm.regime = vec![r];
                rm.laws = vec![lm.clone()];
                rm
            })
            .collect();
        prop.levels = level_tables(&prop.regimes, dt, 2 * nr);
        prop.laws = vec![info];
        prop.sliding = vec![vec![std::sync::OnceLock::new(), std::sync::OnceLock::new()]];
        prop.fill_bands();
        Ok(SlidingBase {
            prop,
            p,
            u_p,
            g,
            g0,
            gh,
            f_lo,
            f_up,
        })
    }

    /// The reduced state `[u_r; v_r]` of the full state `x`.
    pub fn reduce(&self, x: &[f64], out: &mut [f64]) {
        let n = x.len() / 2;
        let mut k = 0;
        for (i, &xi) in x.iter().enumerate() {
            if i != self.p && i != n + self.p {
                out[k] = xi;
                k += 1;
            }
        }
    }

    /// The entry projection of perturbations: the rows of the reduced state of each column of
    /// `y` (2n × p), i.e. `δu_p` and `δv_p` removed.
    pub fn reduce_cols(&self, y: &Mat<f64>) -> Mat<f64> {
        let n = y.nrows() / 2;
        let full = |i: usize| {
            let (half, j) = if i < n - 1 { (0, i) } else { (n, i - (n - 1)) };
            half + if j < self.p { j } else { j + 1 }
        };
        Mat::from_fn(2 * (n - 1), y.ncols(), |i, c| y[(full(i), c)])
    }

    /// Reduced perturbations `yr` (2n_r × p) as full ones into `y` (2n × p): `δu_p = δv_p = 0`.
    pub fn lift_cols(&self, yr: &Mat<f64>, y: &mut Mat<f64>) {
        let nr = yr.nrows() / 2;
        let n = nr + 1;
        for c in 0..yr.ncols() {
            for i in 0..n {
                let (u, v) = match self.reduced_dof(i) {
                    None => (0.0, 0.0),
                    Some(j) => (yr[(j, c)], yr[(nr + j, c)]),
                };
                y[(i, c)] = u;
                y[(n + i, c)] = v;
            }
        }
    }

    /// The full state of the reduced state `xr` (`u_p = τ/c`, `v_p = 0`).
    pub fn lift(&self, xr: &[f64], out: &mut [f64]) {
        let nr = xr.len() / 2;
        let n = nr + 1;
        for i in 0..n {
            let (u, v) = self.pair(xr, i);
            out[i] = u;
            out[n + i] = v;
        }
    }

    /// Displacement and velocity of full DOF `i` from the reduced state.
    fn pair(&self, xr: &[f64], i: usize) -> (f64, f64) {
        let nr = xr.len() / 2;
        match self.reduced_dof(i) {
            None => (self.u_p, 0.0),
            Some(j) => (xr[j], xr[nr + j]),
        }
    }

    /// The reduced index of full DOF `i` (`None` for the held one).
    pub fn reduced_dof(&self, i: usize) -> Option<usize> {
        use std::cmp::Ordering::*;
        match i.cmp(&self.p) {
            Less => Some(i),
            Equal => None,
            Greater => Some(i - 1),
        }
    }

    /// The constraint force `F_*` at reduced state `xr` and time `t`.
    pub fn force(&self, xr: &[f64], t: f64) -> f64 {
        let omega = self.prop.omega;
        let rot = c64::new((omega * t).cos(), (omega * t).sin());
        self.g.iter().zip(xr).map(|(g, x)| g * x).sum::<f64>() + self.g0 + (self.gh * rot).re
    }
}

impl ExactPropagator {
    /// The sliding base of threshold `th` of law `l`, built on first use.
    pub(crate) fn sliding_base(&self, l: usize, th: usize) -> Result<&SlidingBase> {
        let sys = self.sys.as_ref().ok_or_else(|| {
            Error::numerical(format!(
                "{}: sliding requested on a threshold without a force jump",
                self.laws[l].name()
            ))
        })?;
        self.sliding[l][th]
            .get_or_init(|| {
                SlidingBase::new(sys, l, th, &self.opts, self.dt).map_err(|e| match e {
                    Error::Numerical(m) | Error::Input(m) => m,
                    other => other.to_string(),
                })
            })
            .as_ref()
            .map_err(|e| Error::numerical(e.clone()))
    }
}
