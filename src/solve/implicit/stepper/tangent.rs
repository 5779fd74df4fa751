//! The discrete tangent of the Radau IIA step, carried alongside the trajectory, and the
//! saltation map at a located mode switch.
//!
//! **Inside a step.** The step maps `(u, v)` to `(U₃, V₃)` through the stage accelerations that
//! solve `R_i(A) = M A_i + C V_i + Ω(t_i) G V_i + K U_i − f(t_i, U_i, V_i) = 0`. Differentiating
//! the stage equations at the converged stages gives the tangent stages `δA`:
//!
//! ```text
//! M δA_i + C̃_i δV_i + K̃_i δU_i = 0,   δV_i = δv + h Σ a_ij δA_j,
//! δU_i = δu + h c_i δv + h² Σ (A²)_ij δA_j,
//! ```
//!
//! `C̃_i = C + Ω(t_i)G − ∂f/∂u̇`, `K̃_i = K − ∂f/∂u` at stage `i` — the same linear structure as
//! the Newton iteration, so it is solved with the step's cached factorisation (one real and one
//! complex back-substitution per iteration). Where the Jacobian is exact (piecewise-affine
//! elements at constant speed) one iteration solves it exactly; otherwise the linear iteration
//! `δA ← δA − E⁻¹ R'(δA)` runs to round-off. The tangent is then exactly the derivative of the
//! numerical map, and its dense output is the same quintic Hermite interpolant applied to
//! `(δu, δv, δa)` at both ends (`δa` the tangent acceleration `M⁻¹(−C̃ δv − K̃ δu)`).
//!
//! **At a switch** of element `e` from mode `m⁻` to `m⁺` on its event function `g`
//! (state continuous, field discontinuous) the perturbation jumps by the saltation matrix
//! (Aizerman & Gantmacher 1958; Leine & Nijmeijer 2004, §3.3)
//!
//! ```text
//! S = I + (F⁺ − F⁻) ∇gᵀ / (∇g·F⁻ + ∂g/∂t),   F⁺ − F⁻ = [0; M⁻¹ Pᵀ Δf],
//! ```
//!
//! `Δf = f_e(m⁺) − f_e(m⁻)` at the switching point. The force trait gives no event gradient,
//! so `∇g` and `∂g/∂t` are central differences of the element's event function. Where the force
//! is continuous (`Δf = 0` at rest, `Δf(q, 0) = 0`) and only the damping jumps along the event
//! normal (`ΔJ_q̇ = −b ∇_q gᵀ`, as for the looseness thresholds, `b = wΔc`, and the rub's contact
//! damping) the ratio is `Δf/ġ = −b` in closed form, bounded at a grazing, as in the exact
//! propagator (docs/theory.md, "The exact solver on the switching surface"). A grazing with a
//! genuine force jump makes `S` unbounded: the tangent is dropped with the reason.

use super::{hermite_vec, ImplicitStepper};
use crate::fault::{ForceInput, ForceOutput};
use faer::c64;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// One perturbation carried by the stepper: `(δu, δv, δa)` at the integration point and the
/// Hermite data of the current segment.
pub(crate) struct TangentCol {
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
    pub da: Vec<f64>,
    pub seg: [Vec<f64>; 6],
}

/// The perturbations carried by the stepper (one for a Lyapunov exponent, `2n` for a
/// monodromy matrix): every column sees the same steps, factorisations and saltations.
pub(crate) struct TangentState {
    pub cols: Vec<TangentCol>,
    /// `false` while the segment predates the tangent.
    pub seg_valid: bool,
    /// Why the tangent was dropped.
    pub lost: Option<String>,
    /// Stage buffers (3n).
    sa: Vec<f64>,
    su: Vec<f64>,
    sv: Vec<f64>,
    sr: Vec<f64>,
}

/// `(c, ∇_q g, ∇_q̇ g)` of a saltation `S δx = δx + [0; M⁻¹Pᵀ c] (∇g·δx)` (element-local).
type Saltation = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The spin and the element Jacobians `(∂f/∂q, ∂f/∂q̇)` (element-local, row-major) at one stage.
type StageJacobian = (f64, Vec<(Vec<f64>, Vec<f64>)>);

/// Relative correction below which a stagnating linear iteration counts as converged: its
/// round-off floor, `cond(E)·ε`, on a stiff model (stiff bearings beside a soft shaft).
const TANGENT_FLOOR: f64 = 1e-9;

/// Largest linear iterations of a tangent step (each one solve pair).
const MAX_TANGENT_ITERATIONS: usize = 40;

impl<'s> ImplicitStepper<'s> {
    /// Start carrying the perturbation `y0 = [δu; δv]` from the integration point (the end of
    /// the current step; a sample inside that step sees the start vector).
    pub fn set_tangent(&mut self, y0: &[f64]) {
        self.set_tangents(&Mat::<f64>::from_fn(y0.len(), 1, |i, _| y0[i]));
    }

    /// Start carrying the columns of `y0` (2n × p), e.g. the identity for the monodromy
    /// matrix ([`Self::tangent_matrix_at_output`]), from the integration point.
    pub fn set_tangents(&mut self, y0: &Mat<f64>) {
        let n = self.n;
        let z = || vec![0.0; n];
        let (u, v) = (self.u.clone(), self.v.clone());
        let mut cols = Vec::with_capacity(y0.ncols());
        for c in 0..y0.ncols() {
            let du: Vec<f64> = (0..n).map(|i| y0[(i, c)]).collect();
            let dv: Vec<f64> = (0..n).map(|i| y0[(n + i, c)]).collect();
            let mut da = z();
            self.tangent_acceleration(self.t, &u, &v, &du, &dv, &mut da);
            cols.push(TangentCol {
                du,
                dv,
                da,
                seg: [z(), z(), z(), z(), z(), z()],
            });
        }
        self.tan = Some(Box::new(TangentState {
            cols,
            seg_valid: false,
            lost: None,
            sa: vec![0.0; 3 * n],
            su: vec![0.0; 3 * n],
            sv: vec![0.0; 3 * n],
            sr: vec![0.0; 3 * n],
        }));
    }

    /// The carried perturbations at the last returned instant as the columns of a 2n × p
    /// matrix (from the identity: the monodromy matrix of the numerical map up to there);
    /// `None` when not carried or dropped.
    pub fn tangent_matrix_at_output(&self) -> Option<Mat<f64>> {
        let ts = self.tan.as_ref()?;
        if ts.lost.is_some() {
            return None;
        }
        let n = self.n;
        let mut y = vec![0.0; 2 * n];
        let mut out = Mat::<f64>::zeros(2 * n, ts.cols.len());
        for c in 0..ts.cols.len() {
            self.column_at_output(ts, c, &mut y);
            for (i, x) in y.iter().enumerate() {
                out[(i, c)] = *x;
            }
        }
        Some(out)
    }

    fn column_at_output(&self, ts: &TangentState, c: usize, y: &mut [f64]) {
        let n = self.n;
        let col = &ts.cols[c];
        match (&self.seg, ts.seg_valid) {
            (Some(seg), true) => {
                for d in 0..n {
                    let (a, b) = hermite_vec(&col.seg, seg.h, self.out_theta, d);
                    y[d] = a;
                    y[n + d] = b;
                }
            }
            _ => {
                y[..n].copy_from_slice(&col.du);
                y[n..].copy_from_slice(&col.dv);
            }
        }
    }

    /// Why the tangent was dropped (a grazing on a force jump).
    pub fn tangent_lost(&self) -> Option<&str> {
        self.tan.as_ref().and_then(|t| t.lost.as_deref())
    }

    /// `[δu; δv]` (the first carried column) at the last returned instant; false when not
    /// carried or dropped.
    pub fn tangent_at_output(&self, y: &mut [f64]) -> bool {
        let Some(ts) = self.tan.as_ref() else {
            return false;
        };
        if ts.lost.is_some() || ts.cols.is_empty() {
            return false;
        }
        self.column_at_output(ts, 0, y);
        true
    }

    /// Multiply the carried perturbations (current point and segment data) by `f`.
    pub fn scale_tangent(&mut self, f: f64) {
        if let Some(ts) = self.tan.as_mut() {
            for col in ts.cols.iter_mut() {
                for v in [&mut col.du, &mut col.dv, &mut col.da]
                    .into_iter()
                    .chain(col.seg.iter_mut())
                {
                    v.iter_mut().for_each(|x| *x *= f);
                }
            }
        }
    }

    /// `out = −(C + Ω(t)G) δv − K δu + Σ Pᵀ(∂f/∂q P δu + ∂f/∂q̇ P δv)` at `(t, u, v)` in the
    /// current modes: the linearised net force.
    fn tangent_force(&mut self, t: f64, u: &[f64], v: &[f64], du: &[f64], dv: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut out = vec![0.0; n];
        self.ops.c.mul_add(dv, -1.0, &mut out);
        self.ops.k.mul_add(du, -1.0, &mut out);
        if let Some(g) = &self.ops.g {
            g.mul_add(dv, -self.sys.speed.omega(t), &mut out);
        }
        let (om, _, phi) = self.sys.speed.at(t);
        for e in 0..self.elems.len() {
            let m = self.eval_element(e, t, (om, phi), u, v);
            let (info, loc) = (&self.elems[e], &self.loc);
            for (i, &di) in info.dofs.iter().enumerate() {
                let mut s = 0.0;
                for (j, &dj) in info.dofs.iter().enumerate() {
                    s += loc.jq[i * m + j] * du[dj] + loc.jv[i * m + j] * dv[dj];
                }
                out[di] += s;
            }
        }
        out
    }

    /// `da = M⁻¹ · tangent_force` (the tangent of the consistent acceleration).
    fn tangent_acceleration(
        &mut self,
        t: f64,
        u: &[f64],
        v: &[f64],
        du: &[f64],
        dv: &[f64],
        da: &mut [f64],
    ) {
        let f = self.tangent_force(t, u, v, du, dv);
        let rhs = Mat::<f64>::from_fn(self.n, 1, |i, _| f[i]);
        let sol = self.m_lu.solve(&rhs);
        for (i, x) in da.iter_mut().enumerate() {
            *x = sol[(i, 0)];
        }
    }

    /// The element Jacobians `(∂f/∂q, ∂f/∂q̇)` (element-local, row-major) at the three
    /// converged stages of the step just solved, with the spin at each stage: evaluated once
    /// per step and shared by every carried column and every linear iteration.
    fn stage_jacobians(&mut self, h: f64) -> Vec<StageJacobian> {
        let n = self.n;
        let (su, sv) = (self.su.clone(), self.sv.clone());
        (0..3)
            .map(|i| {
                let ti = self.t + self.tb.c[i] * h;
                let (om, _, phi) = self.sys.speed.at(ti);
                let r = i * n..(i + 1) * n;
                let jac = (0..self.elems.len())
                    .map(|e| {
                        let m = self.eval_element(e, ti, (om, phi), &su[r.clone()], &sv[r.clone()]);
                        (self.loc.jq[..m * m].to_vec(), self.loc.jv[..m * m].to_vec())
                    })
                    .collect();
                (self.sys.speed.omega(ti), jac)
            })
            .collect()
    }

    /// The tangent of the step just solved (`self.su, self.sv` hold the converged stages,
    /// `self.u, self.v` the start): fills the segment's tangent data of every carried column.
    /// `fac` is the step's factorisation.
    pub(super) fn tangent_step(&mut self, h: f64, fac: &super::Factor) -> crate::error::Result<()> {
        let Some(mut ts) = self.tan.take() else {
            return Ok(());
        };
        if ts.lost.is_some() {
            self.tan = Some(ts);
            return Ok(());
        }
        if let Some(map) = &fac.affine {
            // A piecewise-affine step: the tangent stages are the map's linear part.
            let tb = self.tb.clone();
            let mut finite = true;
            for col in ts.cols.iter_mut() {
                map.tangent_stages(&col.du, &col.dv, &mut ts.sa);
                finite &= ts.sa.iter().all(|x| x.is_finite());
                finish_column(&ts.sa, col, h, &tb);
            }
            ts.seg_valid = finite;
            self.tan = Some(ts);
            return match finite {
                true => Ok(()),
                false => Err(crate::error::Error::numerical(format!(
                    "implicit: the tangent is not finite at t = {:.9} s",
                    self.t
                ))),
            };
        }
        let jac = self.stage_jacobians(h);
        let mut cols = std::mem::take(&mut ts.cols);
        let mut res = Ok(());
        // The cached factorisation may be of a Jacobian far from this step's stages (smooth
        // elements: it is refreshed only when the stage iteration contracts slowly; a contact
        // may open inside the step), and the linear iteration then does not contract.
        for col in cols.iter_mut() {
            res = self.tangent_column(&mut ts, col, h, fac, &jac);
            if res.is_err() {
                break;
            }
        }
        if res.is_err() && !self.exact_jac {
            // The linear iteration did not contract: solve the stage system directly.
            res = self.tangent_direct(&mut ts, &mut cols, h, &jac);
        }
        ts.cols = cols;
        ts.seg_valid = res.is_ok();
        self.tan = Some(ts);
        res
    }

    /// [`Self::tangent_step`] for one column.
    fn tangent_column(
        &mut self,
        ts: &mut TangentState,
        col: &mut TangentCol,
        h: f64,
        fac: &super::Factor,
        jac: &[StageJacobian],
    ) -> crate::error::Result<()> {
        let n = self.n;
        let tb = self.tb.clone();
        for i in 0..3 {
            ts.sa[i * n..(i + 1) * n].copy_from_slice(&col.da);
        }
        let mut prev = f64::INFINITY;
        let mut converged = false;
        let (mut last_rel, mut last_rate) = (f64::NAN, f64::NAN);
        let mut f = vec![0.0; n];
        for it in 0..MAX_TANGENT_ITERATIONS {
            // Tangent stages and residuals R'_i = M δA_i − tangent_force_i.
            super::stage_states(&tb, h, (&col.du, &col.dv), &ts.sa, &mut ts.su, &mut ts.sv);
            for (i, (om, ej)) in jac.iter().enumerate() {
                let r = i * n..(i + 1) * n;
                let (du, dv) = (&ts.su[r.clone()], &ts.sv[r.clone()]);
                f.fill(0.0);
                self.ops.c.mul_add(dv, -1.0, &mut f);
                self.ops.k.mul_add(du, -1.0, &mut f);
                if let Some(g) = &self.ops.g {
                    g.mul_add(dv, -om, &mut f);
                }
                for (info, (jq, jv)) in self.elems.iter().zip(ej) {
                    let m = info.dofs.len();
                    for (a, &da) in info.dofs.iter().enumerate() {
                        let mut s = 0.0;
                        for (b, &db) in info.dofs.iter().enumerate() {
                            s += jq[a * m + b] * du[db] + jv[a * m + b] * dv[db];
                        }
                        f[da] += s;
                    }
                }
                let sr = &mut ts.sr[r.clone()];
                for (o, x) in sr.iter_mut().zip(&f) {
                    *o = -x;
                }
                self.ops.m.mul_add(&ts.sa[r], 1.0, sr);
            }
            for d in 0..n {
                let r = [ts.sr[d], ts.sr[n + d], ts.sr[2 * n + d]];
                self.w1[(d, 0)] = -(0..3).map(|i| tb.tinv[0][i].re * r[i]).sum::<f64>();
                self.w2[(d, 0)] = -(0..3).map(|i| tb.tinv[1][i] * r[i]).sum::<c64>();
            }
            fac.solve1(&mut self.w1);
            fac.solve2(&mut self.w2);
            let (mut corr, mut size) = (0.0f64, 0.0f64);
            for d in 0..n {
                let (x1, x2) = (self.w1[(d, 0)], self.w2[(d, 0)]);
                for i in 0..3 {
                    let dai = tb.t[i][0].re * x1 + 2.0 * (tb.t[i][1] * x2).re;
                    ts.sa[i * n + d] += dai;
                    corr = corr.max(dai.abs());
                    size = size.max(ts.sa[i * n + d].abs());
                }
            }
            if !(corr.is_finite() && size.is_finite()) {
                break;
            }
            last_rel = corr / size;
            if self.exact_jac || corr <= 1e-13 * size {
                converged = true;
                break;
            }
            if it > 0 {
                let rate = corr / prev;
                last_rate = rate;
                if rate >= 0.95 {
                    converged = corr <= TANGENT_FLOOR * size;
                    break;
                }
                if rate / (1.0 - rate) * corr <= 1e-12 * size {
                    converged = true;
                    break;
                }
            }
            prev = corr;
        }
        if !converged {
            return Err(crate::error::Error::numerical(format!(
                "implicit: the tangent (variational) iteration did not converge at t = {:.9} s \
                 (last correction {last_rel:.1e} of the tangent, contraction {last_rate:.2})",
                self.t
            )));
        }
        finish_column(&ts.sa, col, h, &tb);
        Ok(())
    }

    /// The tangent stages of every column by one direct solve of the 3n × 3n stage system
    /// `Σ_j [δ_ij M + h a_ij C̃_i + h² (A²)_ij K̃_i] δA_j = −C̃_i δv − K̃_i (δu + h c_i δv)`
    /// with each stage's own Jacobians: the fallback when the linear iteration on the step's
    /// factorisation does not contract (the Jacobian changes too much across the step, e.g. a
    /// contact that opens inside it).
    fn tangent_direct(
        &mut self,
        ts: &mut TangentState,
        cols: &mut [TangentCol],
        h: f64,
        jac: &[StageJacobian],
    ) -> crate::error::Result<()> {
        let n = self.n;
        let tb = self.tb.clone();
        let sys = self.sys;
        // C̃_i, K̃_i (global) at each stage.
        let mut ct = Vec::with_capacity(3);
        let mut kt = Vec::with_capacity(3);
        for (om, ej) in jac {
            let mut c = sys.c.clone();
            if let Some(g) = &sys.gyro {
                c = &c + *om * g;
            }
            let mut k = sys.k.clone();
            for (info, (jq, jv)) in self.elems.iter().zip(ej) {
                let m = info.dofs.len();
                for (a, &da) in info.dofs.iter().enumerate() {
                    for (b, &db) in info.dofs.iter().enumerate() {
                        k[(da, db)] -= jq[a * m + b];
                        c[(da, db)] -= jv[a * m + b];
                    }
                }
            }
            ct.push(c);
            kt.push(k);
        }
        let big = Mat::<f64>::from_fn(3 * n, 3 * n, |r, q| {
            let (i, a) = (r / n, r % n);
            let (j, b) = (q / n, q % n);
            let m = if i == j { sys.m[(a, b)] } else { 0.0 };
            m + h * tb.a[i][j] * ct[i][(a, b)] + h * h * tb.a2[i][j] * kt[i][(a, b)]
        });
        let lu = big.partial_piv_lu();
        let rhs = Mat::<f64>::from_fn(3 * n, cols.len(), |r, c| {
            let (i, a) = (r / n, r % n);
            let col = &cols[c];
            let mut s = 0.0;
            for b in 0..n {
                let du = col.du[b] + h * tb.c[i] * col.dv[b];
                s -= ct[i][(a, b)] * col.dv[b] + kt[i][(a, b)] * du;
            }
            s
        });
        let x = lu.solve(&rhs);
        for (c, col) in cols.iter_mut().enumerate() {
            for r in 0..3 * n {
                ts.sa[r] = x[(r, c)];
            }
            if !ts.sa.iter().all(|v| v.is_finite()) {
                return Err(crate::error::Error::numerical(format!(
                    "implicit: the tangent stage system is singular at t = {:.9} s",
                    self.t
                )));
            }
            finish_column(&ts.sa, col, h, &tb);
        }
        Ok(())
    }

    /// After a step without a switch: the tangent at the step end becomes the current one.
    pub(super) fn tangent_to_end(&mut self) {
        if let Some(ts) = self.tan.as_mut() {
            if ts.lost.is_none() && ts.seg_valid {
                for col in ts.cols.iter_mut() {
                    col.du.copy_from_slice(&col.seg[3]);
                    col.dv.copy_from_slice(&col.seg[4]);
                    col.da.copy_from_slice(&col.seg[5]);
                }
            }
        }
    }

    /// At a switch of element `e` from mode `from` (still held) to `to` at fraction `th` of the
    /// step of length `h`: interpolate the tangent to the switching instant and apply the
    /// saltation map. `self.t, self.u, self.v` are the switching point and `self.a` the
    /// acceleration in mode `from` there. The tangent acceleration is refreshed by
    /// [`Self::tangent_after_switch`] once the mode has changed.
    pub(super) fn tangent_at_switch(
        &mut self,
        e: usize,
        j: usize,
        from: usize,
        to: usize,
        h: f64,
        th: f64,
    ) {
        let Some(mut ts) = self.tan.take() else {
            return;
        };
        if ts.lost.is_some() || !ts.seg_valid {
            self.tan = Some(ts);
            return;
        }
        let n = self.n;
        for col in ts.cols.iter_mut() {
            for d in 0..n {
                let (a, b) = hermite_vec(&col.seg, h, th, d);
                col.du[d] = a;
                col.dv[d] = b;
            }
        }
        match self.saltation(e, j, from, to) {
            Ok(None) => {}
            Ok(Some((c, gq, gv))) => {
                // δv += M⁻¹Pᵀ c (∇_q g · δq + ∇_q̇ g · δq̇), the same jump for every column.
                let dofs = &self.elems[e].dofs;
                let mut rhs = Mat::<f64>::zeros(n, 1);
                for (l, &d) in dofs.iter().enumerate() {
                    rhs[(d, 0)] += c[l];
                }
                let x = self.m_lu.solve(&rhs);
                for col in ts.cols.iter_mut() {
                    let proj: f64 = dofs
                        .iter()
                        .enumerate()
                        .map(|(l, &d)| gq[l] * col.du[d] + gv[l] * col.dv[d])
                        .sum();
                    for d in 0..n {
                        col.dv[d] += x[(d, 0)] * proj;
                    }
                }
            }
            Err(why) => ts.lost = Some(why),
        }
        self.tan = Some(ts);
    }

    /// The tangent acceleration in the new mode after a switch (the segment's data now belong
    /// to the part before the switch and are no longer used for samples).
    pub(super) fn tangent_after_switch(&mut self) {
        let Some(mut ts) = self.tan.take() else {
            return;
        };
        if ts.lost.is_none() {
            let (u, v) = (self.u.clone(), self.v.clone());
            for col in ts.cols.iter_mut() {
                let mut da = vec![0.0; self.n];
                self.tangent_acceleration(self.t, &u, &v, &col.du, &col.dv, &mut da);
                col.da = da;
            }
        }
        self.tan = Some(ts);
    }

    /// The saltation data of a switch of element `e` on event `j`, `from → to`, at the current
    /// point: `Some((c, ∇_q g, ∇_q̇ g))` with `S δx = δx + [0; M⁻¹Pᵀ c] (∇g·δx)` (`c = Δf/ġ`, or
    /// `−b` in the closed form), `None` when the field does not change, `Err` at a grazing on a
    /// force jump.
    fn saltation(
        &mut self,
        e: usize,
        j: usize,
        from: usize,
        to: usize,
    ) -> std::result::Result<Option<Saltation>, String> {
        let el = self.sys.elements[e].clone();
        let dofs = self.elems[e].dofs.clone();
        let m = dofs.len();
        let q: Vec<f64> = dofs.iter().map(|&d| self.u[d]).collect();
        let qd: Vec<f64> = dofs.iter().map(|&d| self.v[d]).collect();
        let qdd: Vec<f64> = dofs.iter().map(|&d| self.a[d]).collect();
        let t = self.t;
        let speed = &self.sys.speed;
        let eval = |mode: usize, qd: &[f64]| {
            let (om, _, phi) = speed.at(t);
            let (mut f, mut jq, mut jv) = (vec![0.0; m], vec![0.0; m * m], vec![0.0; m * m]);
            el.eval(
                mode,
                &ForceInput {
                    t,
                    phi,
                    omega: om,
                    q: &q,
                    qd,
                },
                &mut ForceOutput {
                    f: &mut f,
                    dfdq: &mut jq,
                    dfdqd: &mut jv,
                },
            );
            (f, jv)
        };
        let zero = vec![0.0; m];
        let (fm, jvm) = eval(from, &qd);
        let (fp, jvp) = eval(to, &qd);
        let (f0m, _) = eval(from, &zero);
        let (f0p, _) = eval(to, &zero);
        let inf = |x: &[f64]| x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let df: Vec<f64> = (0..m).map(|l| fp[l] - fm[l]).collect();
        let djv: Vec<f64> = (0..m * m).map(|l| jvp[l] - jvm[l]).collect();
        let df_rest: Vec<f64> = (0..m).map(|l| f0p[l] - f0m[l]).collect();
        let fscale = inf(&fm) + inf(&fp) + inf(&f0m) + inf(&f0p);
        if inf(&df) <= 1e-14 * fscale && inf(&djv) <= 1e-14 * inf(&jvm).max(inf(&jvp)) {
            return Ok(None);
        }
        // Event gradient by central differences (g is evaluated in the mode it belongs to).
        let gval = |qq: &[f64], qqd: &[f64], tt: f64| {
            let (om, _, phi) = speed.at(tt);
            let mut g = vec![0.0; el.n_events()];
            el.events(
                from,
                &ForceInput {
                    t: tt,
                    phi,
                    omega: om,
                    q: qq,
                    qd: qqd,
                },
                &mut g,
            );
            g[j]
        };
        let qs = inf(&q).max(1e-9);
        let vs = inf(&qd).max(1e-9);
        let mut gq = vec![0.0; m];
        let mut gv = vec![0.0; m];
        let (mut qp, mut qdp) = (q.clone(), qd.clone());
        for l in 0..m {
            let hq = 1e-6 * q[l].abs().max(qs);
            qp[l] = q[l] + hq;
            let a = gval(&qp, &qd, t);
            qp[l] = q[l] - hq;
            let b = gval(&qp, &qd, t);
            qp[l] = q[l];
            gq[l] = (a - b) / (2.0 * hq);
            let hv = 1e-6 * qd[l].abs().max(vs);
            qdp[l] = qd[l] + hv;
            let a = gval(&q, &qdp, t);
            qdp[l] = qd[l] - hv;
            let b = gval(&q, &qdp, t);
            qdp[l] = qd[l];
            gv[l] = (a - b) / (2.0 * hv);
        }
        let ht = 1e-6 * self.dt;
        let gt = (gval(&q, &qd, t + ht) - gval(&q, &qd, t - ht)) / (2.0 * ht);
        let terms: Vec<f64> = (0..m)
            .flat_map(|l| [gq[l] * qd[l], gv[l] * qdd[l]])
            .chain([gt])
            .collect();
        let gdot: f64 = terms.iter().sum();
        let gscale = inf(&terms);
        let gnorm = inf(&gq);
        // Closed form: continuous force, g a function of q alone, ΔJ_q̇ = −b ∇_q gᵀ.
        let continuous = inf(&df_rest) <= 1e-10 * fscale.max(f64::MIN_POSITIVE);
        // (An event function that reads neither q̇ nor t has differences exactly zero there.)
        let q_only = inf(&gv) == 0.0 && gt == 0.0;
        if continuous && q_only && gnorm > 0.0 {
            let g2: f64 = gq.iter().map(|x| x * x).sum();
            let b: Vec<f64> = (0..m)
                .map(|i| -(0..m).map(|k| djv[i * m + k] * gq[k]).sum::<f64>() / g2)
                .collect();
            let res = (0..m * m)
                .map(|l| (djv[l] + b[l / m] * gq[l % m]).abs())
                .fold(0.0f64, f64::max);
            if res <= 1e-6 * inf(&djv) {
                let c: Vec<f64> = b.iter().map(|x| -x).collect();
                return Ok(Some((c, gq, gv)));
            }
        }
        if gdot.is_nan() || gdot.abs() <= 1e-9 * gscale {
            return Err(format!(
                "grazing switch of {} at t = {t:.12} s (ġ = {gdot:.3e}, terms of size \
                 {gscale:.3e}) on a force jump: the saltation matrix is unbounded",
                el.name()
            ));
        }
        let c: Vec<f64> = df.iter().map(|x| x / gdot).collect();
        Ok(Some((c, gq, gv)))
    }
}

/// The segment data of a column from its converged tangent stages `sa` (δU₃, δV₃; δA₃ is the
/// tangent acceleration at the end: the method is stiffly accurate and the collocation
/// equation holds at c₃ = 1).
fn finish_column(sa: &[f64], col: &mut TangentCol, h: f64, tb: &super::Tableau) {
    let n = col.du.len();
    for d in 0..n {
        let (a0, a1, a2) = (sa[d], sa[n + d], sa[2 * n + d]);
        col.seg[0][d] = col.du[d];
        col.seg[1][d] = col.dv[d];
        col.seg[2][d] = col.da[d];
        col.seg[3][d] = col.du[d]
            + h * col.dv[d]
            + h * h * (tb.a2[2][0] * a0 + tb.a2[2][1] * a1 + tb.a2[2][2] * a2);
        col.seg[4][d] = col.dv[d] + h * (tb.a[2][0] * a0 + tb.a[2][1] * a1 + tb.a[2][2] * a2);
        col.seg[5][d] = a2;
    }
}
