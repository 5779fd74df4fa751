//! The Newton matrices of the stepper, `E₁ = M + hλ₁C̃ + h²λ₁²K̃` and the complex `E₂`, built
//! and factorised (band or dense, [`crate::solve::implicit::sparse`]) and cached per (modes,
//! step level); and the system's matrices as sparse or dense products.

use super::{gemv_add, ElemInfo, ImplicitStepper, NonlinearSystem};
use crate::solve::implicit::dense::cgemv;
use crate::solve::implicit::sparse::{BandLayout, BandLu, Op};
use faer::linalg::solvers::DenseSolveCore;
use faer::{c64, Mat};
use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::rc::Rc;

/// The Newton matrices `E₁, E₂` factorised: band LU (a finite-element model), or the explicit
/// inverses of dense ones (a reduced model's modal matrices).
///
/// A dense `E` is inverted once per (modes, step level) — tens of times a run — and applied
/// hundreds of thousands of times, so each solve is one product `E⁻¹w` (`n²` multiply-adds in
/// contiguous columns, which vectorise) instead of two triangular solves with their row
/// permutation (the same count in dependent chains, through a library call that allocates
/// its scratch). The inverse is formed from the partial-pivoting LU; its forward error,
/// like the LU solve's, is of order `κ(E)·ε` (Higham, *Accuracy and Stability of Numerical
/// Algorithms*, §14.1), far below the integrator's tolerances.
pub(super) enum Lus {
    Inverse {
        e1: Mat<f64>,
        /// `E₂⁻¹ = R + iI` as its real and imaginary parts.
        e2: [Mat<f64>; 2],
        /// `[Re w, Im w, Re out, Im out]` scratch.
        work: RefCell<[Vec<f64>; 4]>,
    },
    Band(BandLu<f64>, BandLu<c64>),
}

pub(super) struct Factor {
    lus: Lus,
    /// The stages of a piecewise-affine step as a map of its start ([`super::affine`]).
    pub affine: Option<super::affine::AffineStep>,
    pub ktil: Op,
    /// Spin at which `ΩG` entered `C̃`.
    pub omega: f64,
}

impl Factor {
    /// `w ← E₁⁻¹ w` (a column).
    pub(super) fn solve1(&self, w: &mut Mat<f64>) {
        let w = w.col_mut(0).try_as_col_major_mut().unwrap().as_slice_mut();
        match &self.lus {
            Lus::Inverse { e1, work, .. } => {
                let x = &mut work.borrow_mut()[0];
                x.copy_from_slice(w);
                w.fill(0.0);
                gemv_add(e1, x, 1.0, w);
            }
            Lus::Band(e1, _) => e1.solve_in_place(w),
        }
    }
    /// `w ← E₂⁻¹ w` (a column).
    pub(super) fn solve2(&self, w: &mut Mat<c64>) {
        let w = w.col_mut(0).try_as_col_major_mut().unwrap().as_slice_mut();
        match &self.lus {
            Lus::Inverse {
                e2: [r, i], work, ..
            } => {
                let [xr, xi, yr, yi] = &mut *work.borrow_mut();
                for (k, z) in w.iter().enumerate() {
                    (xr[k], xi[k]) = (z.re, z.im);
                }
                cgemv((r, i), (xr, xi), (yr, yi));
                for (k, z) in w.iter_mut().enumerate() {
                    *z = c64::new(yr[k], yi[k]);
                }
            }
            Lus::Band(_, e2) => e2.solve_in_place(w),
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
            None => {
                let inv2 = Mat::<c64>::from_fn(n, n, e2).partial_piv_lu().inverse();
                Lus::Inverse {
                    e1: Mat::<f64>::from_fn(n, n, e1).partial_piv_lu().inverse(),
                    e2: [
                        Mat::from_fn(n, n, |i, j| inv2[(i, j)].re),
                        Mat::from_fn(n, n, |i, j| inv2[(i, j)].im),
                    ],
                    work: RefCell::new(std::array::from_fn(|_| vec![0.0; n])),
                }
            }
        };
        self.n_factor += 1;
        let dense = matches!(lus, Lus::Inverse { .. });
        let mut f = Factor {
            lus,
            affine: None,
            ktil: Op::new(&kt),
            omega: om,
        };
        if self.affine_map && dense {
            f.affine = Some(self.affine_step(h, &f, (&ct, &kt)));
        }
        f
    }

    /// The factorisation for step `h` at `level` (`None`: a one-off length), refreshed when
    /// `refresh` or when the spin moved more than 2 % since it was made.
    pub(super) fn factor(&mut self, h: f64, level: Option<i64>, refresh: bool) -> Rc<Factor> {
        let om = self.sys.speed.omega(self.t);
        let Some(lv) = level else {
            return Rc::new(self.build_factor(h));
        };
        if let Some(f) = self.cache.get(&self.modes, lv) {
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
        self.cache.insert(&self.modes, lv, f.clone());
        f
    }
}

/// Factorisations by (modes, level), looked up without allocating: the modes index a map of
/// levels (a lookup per step attempt; a `(Vec, level)` key cloned the modes each time), and
/// the last pair found is compared first (most attempts repeat it; hashing the modes cost
/// 2 % of an implicit run).
#[derive(Default)]
pub(super) struct FactorCache {
    by_modes: HashMap<Vec<usize>, BTreeMap<i64, Rc<Factor>>>,
    len: usize,
    last: Option<(Vec<usize>, i64, Rc<Factor>)>,
}

impl FactorCache {
    fn get(&mut self, modes: &[usize], level: i64) -> Option<&Rc<Factor>> {
        let hit = matches!(&self.last, Some((m, l, _)) if *l == level && m[..] == *modes);
        if !hit {
            let f = self.by_modes.get(modes)?.get(&level)?.clone();
            self.remember(modes, level, f);
        }
        self.last.as_ref().map(|(_, _, f)| f)
    }
    fn remember(&mut self, modes: &[usize], level: i64, f: Rc<Factor>) {
        match &mut self.last {
            Some((m, l, g)) => {
                m.clear();
                m.extend_from_slice(modes);
                (*l, *g) = (level, f);
            }
            None => self.last = Some((modes.to_vec(), level, f)),
        }
    }
    fn insert(&mut self, modes: &[usize], level: i64, f: Rc<Factor>) {
        let levels = match self.by_modes.get_mut(modes) {
            Some(l) => l,
            None => self.by_modes.entry(modes.to_vec()).or_default(),
        };
        if levels.insert(level, f.clone()).is_none() {
            self.len += 1;
        }
        self.remember(modes, level, f);
    }
    fn len(&self) -> usize {
        self.len
    }
    fn clear(&mut self) {
        self.by_modes.clear();
        self.len = 0;
        self.last = None;
    }
}
