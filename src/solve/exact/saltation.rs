//! Tangent dynamics carried by the exact stepper, and the saltation matrix at a switch.
//!
//! At a switch on `h(x) = wᵀu − τ = 0` (normal `n = [w; 0]`) the perturbation jumps by
//!
//! ```text
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻),   f⁺ − f⁻ = [0; −M⁻¹ w Δ(k s + c ṡ + f0)],   nᵀ f⁻ = ṡ
//! ```
//!
//! (Aizerman & Gantmacher 1958; Leine & Nijmeijer 2004, §3.3). On the threshold `s = τ`, so
//! `Δ(k s + c ṡ + f0) = (Δk τ + Δf0) + Δc ṡ`. Where the force is continuous (`Δk τ + Δf0 = 0`)
//! the jump of the field is `−M⁻¹ w Δc ṡ` and `ṡ` cancels:
//!
//! ```text
//! S = I − [0; M⁻¹ w Δc] [wᵀ 0],
//! ```
//!
//! bounded and independent of `ṡ`, a grazing included; it is applied in this closed form rather
//! than as a ratio of two round-off-sized numbers. Only a threshold with a force jump has an
//! unbounded `S` at grazing (`ṡ → 0`): there the tangent is dropped and the stepper records why
//! ([`super::ExactStepper::tangent_lost`]).

use super::bases::LawInfo;
use super::search::Root;
use super::ExactPropagator;
use faer::linalg::matmul::matmul;
use faer::{c64, Accum, Mat, Par};

/// Perturbation vectors carried along the trajectory, in the modal coordinates of the current
/// regime.
#[derive(Debug, Clone)]
pub(crate) struct Tangent {
    /// nkmax × p modal coordinates (top `nk` rows used).
    pub z: Mat<c64>,
    /// Time since `z` was last brought up to date.
    pub age: f64,
    pub yc: Mat<c64>,
    pub y: Mat<f64>,
}

impl Tangent {
    /// Perturbations `y0` (2n × p) in the modal coordinates of regime `reg`.
    pub fn new(prop: &ExactPropagator, reg: usize, y0: &Mat<f64>) -> Self {
        let nn = 2 * prop.n;
        let p = y0.ncols();
        let rm = &prop.regimes[reg];
        let mut z = Mat::<c64>::zeros(nn, p);
        let yc = Mat::<c64>::from_fn(nn, p, |i, j| c64::new(y0[(i, j)], 0.0));
        matmul(
            z.as_mut().subrows_mut(0, rm.nk()),
            Accum::Replace,
            rm.w.as_ref(),
            yc.as_ref(),
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        Tangent {
            z,
            age: 0.0,
            yc,
            y: Mat::zeros(nn, p),
        }
    }

    /// Bring the modal coordinates up to date (apply `e^{λ·age}`) and compute the physical
    /// vectors into `y`.
    pub fn materialise(&mut self, prop: &ExactPropagator, reg: usize) {
        let rm = &prop.regimes[reg];
        let nk = rm.nk();
        if self.age != 0.0 {
            for j in 0..nk {
                let e = (rm.lambda[j] * self.age).exp();
                for c in 0..self.z.ncols() {
                    self.z[(j, c)] *= e;
                }
            }
            self.age = 0.0;
        }
        matmul(
            self.yc.as_mut(),
            Accum::Replace,
            rm.vw.as_ref(),
            self.z.as_ref().subrows(0, nk),
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        for c in 0..self.y.ncols() {
            for i in 0..self.y.nrows() {
                self.y[(i, c)] = self.yc[(i, c)].re;
            }
        }
    }

    /// Apply the saltation matrix of the switch `r` of `law` from regime `rold` to `rnew` to the
    /// materialised vectors `y`, then project them into regime combination `new`. `grazing`: the
    /// root has `ṡ ≈ 0`. Fails (with the reason) where `S` is unbounded.
    #[allow(clippy::too_many_arguments)]
    pub fn jump(
        &mut self,
        prop: &ExactPropagator,
        law: &LawInfo,
        r: &Root,
        rold: usize,
        rnew: usize,
        new: usize,
        grazing: bool,
    ) -> std::result::Result<(), String> {
        let n = prop.n;
        let (a, b) = (law.regimes()[rold], law.regimes()[rnew]);
        // Factor of wᵀδu in δv: −Δ(force)/ṡ, in closed form where the force is continuous.
        let factor = if law.continuous[r.bound.th] {
            -(b.c - a.c)
        } else if grazing {
            return Err(format!(
                "grazing switch of {} at t = {:.9} s on its force jump (threshold {:.6e} m, \
                 ṡ = {:.3e} m/s): the saltation matrix is unbounded there",
                law.name(),
                r.t,
                r.bound.tau,
                r.sd
            ));
        } else {
            let jump = (b.k - a.k) * r.s + (b.c - a.c) * r.sd + (b.f0 - a.f0);
            -jump / r.sd
        };
        let p = self.y.ncols();
        for col in 0..p {
            let ns: f64 = law.terms().iter().map(|&(i, c)| c * self.y[(i, col)]).sum();
            for i in 0..n {
                self.y[(n + i, col)] += law.minv_w[i] * factor * ns;
            }
        }
        for col in 0..p {
            for i in 0..2 * n {
                self.yc[(i, col)] = c64::new(self.y[(i, col)], 0.0);
            }
        }
        let rm_new = &prop.regimes[new];
        matmul(
            self.z.as_mut().subrows_mut(0, rm_new.nk()),
            Accum::Replace,
            rm_new.w.as_ref(),
            self.yc.as_ref(),
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        self.age = 0.0;
        Ok(())
    }
}
