//! Event location on the dense output of the accepted step: element event functions evaluated
//! on the quintic Hermite interpolant, their sign changes bracketed and refined, and the
//! interpolant itself for the samples between steps.

use super::{ImplicitStepper, Segment};
use crate::fault::ForceInput;
use crate::solve::implicit::radau::hermite5;

impl<'s> ImplicitStepper<'s> {
    /// Element-local values at fraction `th` of `seg` into `loc.q, loc.qd`.
    fn gather_at(&mut self, e: usize, seg: &Segment, th: f64) {
        let (b, d) = hermite5(th);
        let h = seg.h;
        let w = [1.0, h, h * h, 1.0, h, h * h];
        for (l, &dof) in self.elems[e].dofs.iter().enumerate() {
            let mut q = 0.0;
            let mut qd = 0.0;
            for k in 0..6 {
                q += b[k] * w[k] * seg.x[k][dof];
                qd += d[k] * w[k] * seg.x[k][dof];
            }
            self.loc.q[l] = q;
            self.loc.qd[l] = qd / h;
        }
    }

    /// Event function `j` of element `e` at fraction `th` of `seg`.
    fn event_value(&mut self, e: usize, j: usize, seg: &Segment, th: f64) -> f64 {
        self.event_values(e, seg, th);
        self.loc.g[j]
    }

    fn event_values(&mut self, e: usize, seg: &Segment, th: f64) {
        self.gather_at(e, seg, th);
        let t = seg.t + th * seg.h;
        let (om, _, phi) = self.sys.speed.at(t);
        let m = self.elems[e].dofs.len();
        let x = ForceInput {
            t,
            phi,
            omega: om,
            q: &self.loc.q[..m],
            qd: &self.loc.qd[..m],
        };
        let ne = self.elems[e].n_ev;
        self.sys.elements[e].events(self.modes[e], &x, &mut self.loc.g[..ne]);
    }

    /// The first event in `seg`: `(element, event, θ)`.
    pub(super) fn find_event(&mut self, seg: &Segment) -> Option<(usize, usize, f64)> {
        const CHECKS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
        let mut best: Option<(usize, usize, f64)> = None;
        for e in 0..self.elems.len() {
            let ne = self.elems[e].n_ev;
            if ne == 0 {
                continue;
            }
            // The values at the checks, in a buffer kept across steps (an allocation per step
            // was 1.5 % of an implicit run).
            let mut vals = std::mem::take(&mut self.loc.checks);
            vals.clear();
            vals.resize(ne, [0.0; 5]);
            for (c, &th) in CHECKS.iter().enumerate() {
                self.event_values(e, seg, th);
                for j in 0..ne {
                    vals[j][c] = self.loc.g[j];
                }
            }
            for (j, g) in vals.iter().enumerate() {
                let g0 = g[0];
                let Some(c) = (1..5).find(|&c| g[c] < 0.0 && g[c] < g0 && g[c].is_finite()) else {
                    continue;
                };
                if best.is_some_and(|b| b.2 <= CHECKS[c - 1]) {
                    continue;
                }
                let (mut lo, mut hi) = (CHECKS[c - 1], CHECKS[c]);
                let (mut glo, mut ghi) = (g[c - 1].max(0.0), g[c]);
                let tol = 4.0 * f64::EPSILON;
                let mut kept = 0i32;
                for _ in 0..100 {
                    if hi - lo <= tol {
                        break;
                    }
                    let mut th = lo + (hi - lo) * glo / (glo - ghi);
                    if !(th > lo && th < hi) {
                        th = 0.5 * (lo + hi);
                    }
                    let gv = self.event_value(e, j, seg, th);
                    if gv < 0.0 {
                        hi = th;
                        ghi = gv;
                        if kept == -1 {
                            glo *= 0.5;
                        }
                        kept = -1;
                    } else {
                        lo = th;
                        glo = gv;
                        if kept == 1 {
                            ghi *= 0.5;
                        }
                        kept = 1;
                        if gv == 0.0 {
                            hi = th;
                            break;
                        }
                    }
                }
                if best.is_none_or(|b| hi < b.2) {
                    best = Some((e, j, hi));
                }
            }
            self.loc.checks = vals;
        }
        best
    }
}

pub(super) fn interpolate(seg: &Segment, th: f64, d: usize) -> (f64, f64) {
    hermite_vec(&seg.x, seg.h, th, d)
}

/// Value and time derivative at fraction `th` of a step of length `h` of the quintic Hermite
/// interpolant of the data `x = (u₀, u̇₀, ü₀, u₁, u̇₁, ü₁)`, component `d`.
pub(super) fn hermite_vec(x: &[Vec<f64>; 6], h: f64, th: f64, d: usize) -> (f64, f64) {
    let (b, db) = hermite5(th);
    let w = [1.0, h, h * h, 1.0, h, h * h];
    let mut u = 0.0;
    let mut v = 0.0;
    for k in 0..6 {
        u += b[k] * w[k] * x[k][d];
        v += db[k] * w[k] * x[k][d];
    }
    (u, v / h)
}

pub(super) fn interpolate_all(seg: &Segment, th: f64, u: &mut [f64], v: &mut [f64]) {
    for d in 0..u.len() {
        let (a, b) = interpolate(seg, th, d);
        u[d] = a;
        v[d] = b;
    }
}
