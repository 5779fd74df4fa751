//! The Newton matrices of the stepper, `E₁ = M + hλ₁C̃ + h²λ₁²K̃` and the complex `E₂`, built
//! and factorised (band or dense, [`crate::solve::implicit::sparse`]) and cached per (modes,
//! step level); and the system's matrices as sparse or dense products.

use super::{ElemInfo, ImplicitStepper, NonlinearSystem};
use crate::solve::implicit::sparse::{BandLayout, BandLu, Op};
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{c64, Mat};
use std::rc::Rc;

/// The Newton matrices `E₁, E₂` factorised, band or dense (see [`super::sparse`]).
pub(super) enum Lus {
    Dense(PartialPivLu<f64>, PartialPivLu<c64>),
    Band(BandLu<f64>, BandLu<c64>),
}

pub(super) struct Factor {
    lus: Lus,
    pub ktil: Op,
    /// Spin at which `ΩG` entered `C̃`.
    pub omega: f64,
}

impl Factor {
    /// `w ← E₁⁻¹ w` (a column).
    pub(super) fn solve1(&self, w: &mut Mat<f64>) {
        match &self.lus {
            Lus::Dense(e1, _) => e1.solve_in_place(w.as_mut()),
            Lus::Band(e1, _) => {
                e1.solve_in_place(w.col_mut(0).try_as_col_major_mut().unwrap().as_slice_mut())
            }
        }
    }
    /// `w ← E₂⁻¹ w` (a column).
    pub(super) fn solve2(&self, w: &mut Mat<c64>) {
        match &self.lus {
            Lus::Dense(_, e2) => e2.solve_in_place(w.as_mut()),
            Lus::Band(_, e2) => {
                e2.solve_in_place(w.col_mut(0).try_as_col_major_mut().unwrap().as_slice_mut())
            }
        }
    }
}

/// The system's matrices for products, sparse where they are (see [`super::sparse`]), and the
/// band layout of the Newton matrices when they have one.
pub(super) struct Ops {
    pub m: Op,
    pub c: Op,
    pub k: Op,
    pub g: Option<Op>,
    pub band: Option<Rc<BandLayout>>,
}

impl Ops {
    pub(super) fn new(sys: &NonlinearSystem, elems: &[ElemInfo]) -> Self {
        let n = sys.n();
        let mut pat = vec![false; n * n];
        for a in [Some(&sys.m), Some(&sys.c), Some(&sys.k), sys.gyro.as_ref()]
            .into_iter()
            .flatten()
        {
            for j in 0..n {
                for i in 0..n {
                    pat[i * n + j] |= a[(i, j)] != 0.0;
                }
            }
        }
        for e in elems {
            for &i in &e.dofs {
                for &j in &e.dofs {
                    pat[i * n + j] = true;
                }
            }
        }
        Ops {
            m: Op::new(&sys.m),
            c: Op::new(&sys.c),
            k: Op::new(&sys.k),
            g: sys.gyro.as_ref().map(Op::new),
            band: BandLayout::new(n, pat).map(Rc::new),
        }
    }
}

impl<'s> ImplicitStepper<'s> {
    pub(super) fn build_factor(&mut self, h: f64) -> Factor {
        let sys = self.sys;
        let om = sys.speed.omega(self.t);
        let mut ct = sys.c.clone();
        if let Some(g) = &sys.gyro {
            ct = &ct + om * g;
        }
        let mut kt = sys.k.clone();
        let (u, v) = (self.u.clone(), self.v.clone());
        let mut scratch = vec![0.0; self.n];
        self.add_element_forces(self.t, &u, &v, &mut scratch, Some((&mut kt, &mut ct)));
        let (l1, l2) = (self.tb.lambda_re, self.tb.lambda_c);
        let n = self.n;
        let (p, q) = (l2 * h, l2 * l2 * (h * h));
        let e1 =
            |i: usize, j: usize| sys.m[(i, j)] + h * l1 * ct[(i, j)] + h * h * l1 * l1 * kt[(i, j)];
        let e2 =
            |i: usize, j: usize| c64::new(sys.m[(i, j)], 0.0) + p * ct[(i, j)] + q * kt[(i, j)];
        // The band is the union of every pattern C̃, K̃ can take; checked all the same (an
        // element whose Jacobian leaves its DOF block would otherwise be cut silently).
        let band = self
            .ops
            .band
            .as_ref()
            .filter(|b| b.covers(&ct) && b.covers(&kt));
        let lus = match band {
            Some(b) => Lus::Band(BandLu::new(b.clone(), e1), BandLu::new(b.clone(), e2)),
            None => Lus::Dense(
                Mat::<f64>::from_fn(n, n, e1).partial_piv_lu(),
                Mat::<c64>::from_fn(n, n, e2).partial_piv_lu(),
            ),
        };
        self.n_factor += 1;
        Factor {
            lus,
            ktil: Op::new(&kt),
            omega: om,
        }
    }

    /// The factorisation for step `h` at `level` (`None`: a one-off length), refreshed when
    /// `refresh` or when the spin moved more than 2 % since it was made.
    pub(super) fn factor(&mut self, h: f64, level: Option<i64>, refresh: bool) -> Rc<Factor> {
        let om = self.sys.speed.omega(self.t);
        let Some(lv) = level else {
            return Rc::new(self.build_factor(h));
        };
        let key = (self.modes.clone(), lv);
        if let Some(f) = self.cache.get(&key) {
            let stale = !self.exact_jac
                && self.sys.gyro.is_some()
                && (f.omega - om).abs() > 0.02 * om.abs().max(1e-9);
            if !refresh && !stale {
                return f.clone();
            }
        }
        if !self.exact_jac && (refresh || self.cache.len() > 64) {
            self.cache.clear();
        }
        if self.cache.len() > 256 {
            self.cache.clear();
        }
        let f = Rc::new(self.build_factor(h));
        self.cache.insert(key, f.clone());
        f
    }
}
