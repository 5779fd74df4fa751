//! Force evaluation of the stepper: the force elements gathered on their DOFs, their sum with
//! the linear part, and the consistent acceleration after a start or a mode change.

use super::ImplicitStepper;
use crate::fault::{ForceInput, ForceOutput};
use faer::linalg::solvers::Solve;
use faer::Mat;

impl<'s> ImplicitStepper<'s> {
    /// Local values of element `e` from the current state into `loc.q, loc.qd`.
    pub(super) fn gather(&mut self, e: usize) {
        for (l, &d) in self.elems[e].dofs.iter().enumerate() {
            self.loc.q[l] = self.u[d];
            self.loc.qd[l] = self.v[d];
        }
    }

    /// Evaluate element `e` in its current mode at `(t, u, v)`, with `(Ω, φ)` at `t`: its local
    /// forces and Jacobians into `loc.f`, `loc.jq`, `loc.jv`. Returns its DOF count.
    pub(super) fn eval_element(
        &mut self,
        e: usize,
        t: f64,
        (om, phi): (f64, f64),
        u: &[f64],
        v: &[f64],
    ) -> usize {
        let info = &self.elems[e];
        let m = info.dofs.len();
        let loc = &mut self.loc;
        for (l, &d) in info.dofs.iter().enumerate() {
            loc.q[l] = u[d];
            loc.qd[l] = v[d];
        }
        loc.f[..m].fill(0.0);
        loc.jq[..m * m].fill(0.0);
        loc.jv[..m * m].fill(0.0);
        let x = ForceInput {
            t,
            phi,
            omega: om,
            q: &loc.q[..m],
            qd: &loc.qd[..m],
        };
        self.sys.elements[e].eval(
            self.modes[e],
            &x,
            &mut ForceOutput {
                f: &mut loc.f[..m],
                dfdq: &mut loc.jq[..m * m],
                dfdqd: &mut loc.jv[..m * m],
            },
        );
        m
    }

    /// Add the element forces at `(t, u, v)` in the current modes to `out`; with `jac`, add
    /// `−∂f/∂u` to `kt` and `−∂f/∂v` to `ct` too.
    pub(super) fn add_element_forces(
        &mut self,
        t: f64,
        u: &[f64],
        v: &[f64],
        out: &mut [f64],
        mut jac: Option<(&mut Mat<f64>, &mut Mat<f64>)>,
    ) {
        let (om, _, phi) = self.sys.speed.at(t);
        for e in 0..self.elems.len() {
            let m = self.eval_element(e, t, (om, phi), u, v);
            let (info, loc) = (&self.elems[e], &self.loc);
            for (l, &d) in info.dofs.iter().enumerate() {
                out[d] += loc.f[l];
            }
            if let Some((kt, ct)) = jac.as_mut() {
                for (i, &di) in info.dofs.iter().enumerate() {
                    for (j, &dj) in info.dofs.iter().enumerate() {
                        kt[(di, dj)] -= loc.jq[i * m + j];
                        ct[(di, dj)] -= loc.jv[i * m + j];
                    }
                }
            }
        }
    }

    /// The load and the element forces `f(t) + Σ f_e` at `(t, u, v)` into `out` (no linear
    /// part).
    pub(super) fn external_force(&mut self, t: f64, u: &[f64], v: &[f64], out: &mut [f64]) {
        self.sys.load(t, out);
        self.add_element_forces(t, u, v, out, None);
    }

    /// Total force `f(t) + Σ f_e − C v − Ω G v − K u` at `(t, u, v)` into `out`.
    pub(super) fn net_force(&mut self, t: f64, u: &[f64], v: &[f64], out: &mut [f64]) {
        self.sys.load(t, out);
        let mut tmp = std::mem::take(&mut self.tmp2);
        tmp.fill(0.0);
        self.add_element_forces(t, u, v, &mut tmp, None);
        for (o, x) in out.iter_mut().zip(&tmp) {
            *o += x;
        }
        self.tmp2 = tmp;
        self.ops.c.mul_add(v, -1.0, out);
        self.ops.k.mul_add(u, -1.0, out);
        if let Some(g) = &self.ops.g {
            g.mul_add(v, -self.sys.speed.omega(t), out);
        }
    }

    /// `a = M⁻¹ (f − C v − K u)` at the current state and modes.
    pub(super) fn consistent_acceleration(&mut self) {
        let (u, v) = (self.u.clone(), self.v.clone());
        let mut f = vec![0.0; self.n];
        self.net_force(self.t, &u, &v, &mut f);
        let rhs = Mat::<f64>::from_fn(self.n, 1, |i, _| f[i]);
        let sol = self.m_lu.solve(&rhs);
        for i in 0..self.n {
            self.a[i] = sol[(i, 0)];
        }
    }
}
