//! The collocation system of one Radau step: stage states from the stage accelerations, the
//! residuals (general and affine), the simplified Newton iteration in the eigenbasis of `A`,
//! and the filtered embedded error estimate (see the parent module for the equations).

use super::factor::Factor;
use super::ImplicitStepper;
use crate::solve::implicit::radau::Tableau;
use faer::c64;

/// `V_i = v + h Σ a_ij A_j` and `U_i = u + h c_i v + h² Σ (A²)_ij A_j` (module documentation)
/// for the three stage accelerations `sa = [A_1; A_2; A_3]`: the step's own stages and, with
/// the perturbations `(δu, δv, δA)`, the tangent's.
///
/// Run from an AVX2 copy where the CPU has it, as the products of
/// [`crate::solve::implicit::dense`]: each entry takes the same operations in the same order.
pub(crate) fn stage_states(
    tb: &Tableau,
    h: f64,
    uv: (&[f64], &[f64]),
    sa: &[f64],
    su: &mut [f64],
    sv: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if crate::solve::implicit::dense::avx2() {
        // SAFETY: the CPU has AVX2 (checked above).
        return unsafe { stage_states_avx2(tb, h, uv, sa, su, sv) };
    }
    stage_states_body(tb, h, uv, sa, su, sv)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn stage_states_avx2(
    tb: &Tableau,
    h: f64,
    uv: (&[f64], &[f64]),
    sa: &[f64],
    su: &mut [f64],
    sv: &mut [f64],
) {
    stage_states_body(tb, h, uv, sa, su, sv)
}

#[inline(always)]
fn stage_states_body(
    tb: &Tableau,
    h: f64,
    (u, v): (&[f64], &[f64]),
    sa: &[f64],
    su: &mut [f64],
    sv: &mut [f64],
) {
    let n = u.len();
    // Every slice cut to `n` so that the loops index within proven bounds (and vectorise).
    let (v, a0, a1, a2) = (&v[..n], &sa[..n], &sa[n..2 * n], &sa[2 * n..3 * n]);
    let hh = h * h;
    for i in 0..3 {
        let (ai, a2i, hc) = (tb.a[i], tb.a2[i], h * tb.c[i]);
        let svi = &mut sv[i * n..(i + 1) * n];
        let sui = &mut su[i * n..(i + 1) * n];
        for d in 0..n {
            svi[d] = v[d] + h * (ai[0] * a0[d] + ai[1] * a1[d] + ai[2] * a2[d]);
            sui[d] = u[d] + hc * v[d] + hh * (a2i[0] * a0[d] + a2i[1] * a1[d] + a2i[2] * a2[d]);
        }
    }
}

impl<'s> ImplicitStepper<'s> {
    /// Stage velocities and displacements from the stage accelerations.
    pub(super) fn stages(&mut self, h: f64) {
        stage_states(
            &self.tb,
            h,
            (&self.u, &self.v),
            &self.sa,
            &mut self.su,
            &mut self.sv,
        );
    }

    /// Collocation residuals `R_i = −(f_i − C V_i − K U_i) + M A_i` into `sr`.
    pub(super) fn residuals(&mut self, h: f64) {
        let n = self.n;
        let mut f = std::mem::take(&mut self.tmp);
        let (su, sv) = (std::mem::take(&mut self.su), std::mem::take(&mut self.sv));
        for i in 0..3 {
            let ti = self.t + self.tb.c[i] * h;
            self.net_force(ti, &su[i * n..(i + 1) * n], &sv[i * n..(i + 1) * n], &mut f);
            let r = &mut self.sr[i * n..(i + 1) * n];
            for (rd, fd) in r.iter_mut().zip(&f) {
                *rd = -fd;
            }
            self.ops.m.mul_add(&self.sa[i * n..(i + 1) * n], 1.0, r);
        }
        self.su = su;
        self.sv = sv;
        self.tmp = f;
    }

    /// The residuals at the start `A_i = a` of an affine stage system (exact Jacobian) from
    /// three products instead of nine: with `V_i = v + h c_i a` and `U_i = u + h c_i v +
    /// (h c_i)²/2 a` (the rows of `A` sum to `c`, those of `A²` to `c²/2`),
    /// `R_i = p₀ + h c_i (C̄ a + K v) + (h c_i)²/2 K a − f(t_i, U_i, V_i)` with
    /// `p₀ = M a + C̄ v + K u = f(t, u, v)`, the acceleration being consistent at every step
    /// start (an accepted affine step solves its stages to round-off; a start or a switch
    /// recomputes it). `C̄ = C + ΩG`, Ω constant when the Jacobian is exact.
    pub(super) fn residuals_affine(&mut self, h: f64) {
        let n = self.n;
        let [mut p0, mut q1, mut q2, mut fs] = std::mem::take(&mut self.aff);
        let (u, v, a) = (
            std::mem::take(&mut self.u),
            std::mem::take(&mut self.v),
            std::mem::take(&mut self.a),
        );
        self.external_force(self.t, &u, &v, &mut p0);
        q1.fill(0.0);
        q2.fill(0.0);
        self.ops.c.mul_add(&a, 1.0, &mut q1);
        if let Some(g) = &self.ops.g {
            g.mul_add(&a, self.sys.speed.omega(self.t), &mut q1);
        }
        self.ops.k.mul_add(&v, 1.0, &mut q1);
        self.ops.k.mul_add(&a, 1.0, &mut q2);
        (self.u, self.v, self.a) = (u, v, a);
        let (su, sv) = (std::mem::take(&mut self.su), std::mem::take(&mut self.sv));
        for i in 0..3 {
            let hc = h * self.tb.c[i];
            let r = i * n..(i + 1) * n;
            self.external_force(self.t + hc, &su[r.clone()], &sv[r.clone()], &mut fs);
            let (b1, b2) = (hc, 0.5 * hc * hc);
            for (d, rd) in self.sr[r].iter_mut().enumerate() {
                *rd = p0[d] + b1 * q1[d] + b2 * q2[d] - fs[d];
            }
        }
        (self.su, self.sv) = (su, sv);
        self.aff = [p0, q1, q2, fs];
    }

    /// One Newton solve of the stages for step `h`. Returns the contraction rate of the
    /// last iteration (exact Jacobian: 0, its single iteration solves the stages) and the number of iterations, or
    /// `None` when the iteration diverged or did not converge in time.
    ///
    /// The start is the previous step's collocation polynomial of the accelerations (the
    /// quadratic through its stages), extrapolated to the new stages, when that step ended
    /// without a switch (RADAU5's starting values, Hairer & Wanner §IV.8); otherwise the
    /// constant `A_i = a`. An affine stage system (exact Jacobian) is solved in one iteration
    /// from any start.
    pub(super) fn newton(&mut self, h: f64, fac: &Factor) -> Option<(f64, usize)> {
        let n = self.n;
        if let Some(map) = &fac.affine {
            // A piecewise-affine step: the stages as a map of the start (`super::affine`).
            map.stages(self.t, &self.u, &self.v, &mut self.sa);
            if !self.sa.iter().all(|x| x.is_finite()) {
                return None;
            }
            self.stages(h);
            return Some((0.0, 1));
        }
        match self.prev_h.filter(|_| !self.exact_jac) {
            Some(hp) => {
                let c = self.tb.c;
                let mut w = [[0.0; 3]; 3];
                for (i, wi) in w.iter_mut().enumerate() {
                    let th = 1.0 + c[i] * h / hp;
                    for (j, wij) in wi.iter_mut().enumerate() {
                        *wij = (0..3)
                            .filter(|&k| k != j)
                            .map(|k| (th - c[k]) / (c[j] - c[k]))
                            .product();
                    }
                }
                for d in 0..n {
                    let p = [self.sa[d], self.sa[n + d], self.sa[2 * n + d]];
                    for i in 0..3 {
                        self.sa[i * n + d] = w[i][0] * p[0] + w[i][1] * p[1] + w[i][2] * p[2];
                    }
                }
            }
            None => {
                for i in 0..3 {
                    self.sa[i * n..(i + 1) * n].copy_from_slice(&self.a);
                }
            }
        }
        let tb = self.tb.clone();
        let max_it = if self.exact_jac { 1 } else { 10 };
        // The weights of the correction's norm, `1/(atol + rtol|x|)` at the step's start, in
        // one elementwise pass (divisions that pipeline, instead of two per DOF inside the
        // reduction below).
        // An affine system's single iteration needs no norm, only a finite correction.
        let (atol, atol_v, rtol) = (self.opts.atol, self.atol_v, self.opts.rtol);
        if !self.exact_jac {
            for d in 0..n {
                self.wt[d] = 1.0 / (atol + rtol * self.u[d].abs());
                self.wt[n + d] = 1.0 / (atol_v + rtol * self.v[d].abs());
            }
        }
        let mut prev = f64::INFINITY;
        for it in 0..max_it {
            self.stages(h);
            if self.exact_jac {
                self.residuals_affine(h);
            } else {
                self.residuals(h);
            }
            for d in 0..n {
                let r = [self.sr[d], self.sr[n + d], self.sr[2 * n + d]];
                self.w1[(d, 0)] = -(0..3).map(|i| tb.tinv[0][i].re * r[i]).sum::<f64>();
                self.w2[(d, 0)] = -(0..3).map(|i| tb.tinv[1][i] * r[i]).sum::<c64>();
            }
            fac.solve1(&mut self.w1);
            fac.solve2(&mut self.w2);
            let mut norm = 0.0;
            let mut finite = true;
            for d in 0..n {
                let (x1, x2) = (self.w1[(d, 0)], self.w2[(d, 0)]);
                let mut da = [0.0; 3];
                for (i, dai) in da.iter_mut().enumerate() {
                    *dai = tb.t[i][0].re * x1 + 2.0 * (tb.t[i][1] * x2).re;
                    self.sa[i * n + d] += *dai;
                }
                if self.exact_jac {
                    finite &= da.iter().all(|x| x.is_finite());
                    continue;
                }
                let du = h * h * (0..3).map(|j| tb.a2[2][j] * da[j]).sum::<f64>();
                let dv = h * (0..3).map(|j| tb.a[2][j] * da[j]).sum::<f64>();
                norm += (du * self.wt[d]).powi(2) + (dv * self.wt[n + d]).powi(2);
            }
            if self.exact_jac {
                if !finite {
                    return None;
                }
                self.stages(h);
                return Some((0.0, 1));
            }
            let norm = (norm / (2 * n) as f64).sqrt();
            if !norm.is_finite() {
                return None;
            }
            if it > 0 {
                let rate = norm / prev;
                if rate >= 0.9 {
                    return None;
                }
                if rate / (1.0 - rate) * norm < 0.03 {
                    self.stages(h);
                    return Some((rate, it + 1));
                }
                // Hopeless at this rate within the iterations left (RADAU5's test).
                if rate.powi((max_it - 1 - it) as i32) / (1.0 - rate) * norm > 1.0 {
                    return None;
                }
            } else if norm < 1e-12 {
                self.stages(h);
                return Some((0.0, 1));
            }
            prev = norm;
        }
        None
    }

    /// The filtered embedded error estimate of the step just solved (scaled RMS norm).
    pub(super) fn error(&mut self, h: f64, fac: &Factor) -> f64 {
        let n = self.n;
        let tb = &self.tb;
        let l = tb.lambda_re;
        let (mut ru, mut rv) = (
            std::mem::take(&mut self.tmp),
            std::mem::take(&mut self.tmp2),
        );
        for d in 0..n {
            ru[d] = h * ((0..3).map(|i| tb.e[i] * self.sv[i * n + d]).sum::<f64>() - l * self.v[d]);
            rv[d] = h * ((0..3).map(|i| tb.e[i] * self.sa[i * n + d]).sum::<f64>() - l * self.a[d]);
        }
        self.w1.col_mut(0).fill(0.0);
        {
            let w = self
                .w1
                .col_mut(0)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            self.ops.m.mul_add(&rv, 1.0, w);
            fac.ktil.mul_add(&ru, -h * l, w);
        }
        fac.solve1(&mut self.w1);
        // Scaled error components in one elementwise pass, then their sum of squares.
        let (atol, atol_v, rtol) = (self.opts.atol, self.atol_v, self.opts.rtol);
        for d in 0..n {
            let ev = self.w1[(d, 0)];
            let (u1, v1) = (self.su[2 * n + d], self.sv[2 * n + d]);
            ru[d] = (ru[d] + h * l * ev) / (atol + rtol * self.u[d].abs().max(u1.abs()));
            rv[d] = ev / (atol_v + rtol * self.v[d].abs().max(v1.abs()));
        }
        let err: f64 = ru.iter().chain(&rv[..]).map(|e| e * e).sum();
        self.tmp = ru;
        self.tmp2 = rv;
        (err / (2 * n) as f64).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX2 copy and the baseline one give the same bits, and both the textbook sums.
    #[test]
    fn stage_states_copies_agree_bitwise() {
        let tb = Tableau::radau_iia5();
        let (n, h) = (7, 3.7e-4);
        let f = |k: usize, s: f64| (0..k).map(|i| (i as f64 * s).sin()).collect::<Vec<f64>>();
        let (u, v, sa) = (f(n, 0.3), f(n, 1.1), f(3 * n, 0.7));
        let (mut su1, mut sv1) = (vec![0.0; 3 * n], vec![0.0; 3 * n]);
        let (mut su2, mut sv2) = (su1.clone(), sv1.clone());
        stage_states_body(&tb, h, (&u, &v), &sa, &mut su1, &mut sv1);
        stage_states(&tb, h, (&u, &v), &sa, &mut su2, &mut sv2);
        assert_eq!((&su1, &sv1), (&su2, &sv2));
        for i in 0..3 {
            for d in 0..n {
                let a = |j: usize| sa[j * n + d];
                let vi = v[d] + h * (0..3).map(|j| tb.a[i][j] * a(j)).sum::<f64>();
                let ui = u[d]
                    + h * tb.c[i] * v[d]
                    + h * h * (0..3).map(|j| tb.a2[i][j] * a(j)).sum::<f64>();
                assert!((sv1[i * n + d] - vi).abs() <= 1e-15 * (1.0 + vi.abs()));
                assert!((su1[i * n + d] - ui).abs() <= 1e-15 * (1.0 + ui.abs()));
            }
        }
    }
}
