//! The re-projection of a transversal switch as one real matrix per ordered pair of regimes.
//!
//! At a switch from regime `a` to `b` at time `t` the physical state is continuous:
//!
//! ```text
//! x = Re(V_a ζ_a) + Re(X_a ρ),   ζ_b = W_b (x − Re(X_b ρ)),   ρ = e^{iΩt}
//! ```
//!
//! (`V` the weighted eigenvector columns, `W` the rows of `V⁻¹` of the kept modes, `X` the
//! harmonic amplitude; [`super::super::modal`]). Eliminating `x`,
//!
//! ```text
//! ζ_b = W_b Re(V_a) ζ_a.re − W_b Im(V_a) ζ_a.im + W_b Re(X_a − X_b) ρ.re − W_b Im(X_a − X_b) ρ.im
//! ```
//!
//! a real map from `(ζ_a.re, ζ_a.im, ρ.re, ρ.im)` (`2n_a + 2` numbers) to `(ζ_b.re, ζ_b.im)`
//! (`2n_b`). Through `x` a switch cost two passes of `2n × n_k` complex-by-real products (and
//! two `sin_cos`), 18 k instructions on the seed rig's 24-coordinate model and 11 % of a
//! 1000-revolution run; the map is one pass of half the products. The motion is the same to
//! round-off (the products are associated differently). A switch that grazes or enters
//! sliding still forms `x`, which its regime choice reads.

use super::super::modal::RegimeModal;
use faer::{c64, Mat};

/// The map of one ordered pair of regimes: `2n_a + 2` columns of `2n_b` values, the output
/// `(re, im)` pairs interleaved as in a `c64` slice.
#[derive(Debug, Clone)]
pub(crate) struct Transition {
    rows: usize,
    /// Column `2j` (`2j + 1`): the image of `ζ_a[j].re` (`.im`); the last two: of `ρ.re`, `ρ.im`.
    cols: Vec<f64>,
}

impl Transition {
    /// The map from regime `a` to regime `b`.
    pub(crate) fn new(a: &RegimeModal, b: &RegimeModal) -> Self {
        let nn = a.vw.nrows();
        let (na, nb) = (a.nk(), b.nk());
        let vre = Mat::<c64>::from_fn(nn, na, |i, j| a.vw[(i, j)].re.into());
        let vim = Mat::<c64>::from_fn(nn, na, |i, j| a.vw[(i, j)].im.into());
        let dx = Mat::<c64>::from_fn(nn, 2, |i, c| {
            let d = a.xh[i] - b.xh[i];
            if c == 0 { d.re } else { d.im }.into()
        });
        let (pre, pim, ph) = (&b.w * &vre, &b.w * &vim, &b.w * &dx);
        let rows = 2 * nb;
        let mut cols = Vec::with_capacity(rows * (2 * na + 2));
        let mut push = |col: &dyn Fn(usize) -> c64| {
            for r in 0..nb {
                let z = col(r);
                cols.extend([z.re, z.im]);
            }
        };
        for j in 0..na {
            push(&|r| pre[(r, j)]);
            push(&|r| -pim[(r, j)]);
        }
        push(&|r| ph[(r, 0)]);
        push(&|r| -ph[(r, 1)]);
        Transition { rows, cols }
    }

    /// `ζ_b` from `ζ_a` and `ρ = e^{iΩt}`, accumulated in `acc` (length ≥ `2n_b`).
    pub(crate) fn apply(&self, za: &[c64], rho: c64, acc: &mut [f64], zb: &mut [c64]) {
        let rows = self.rows;
        let acc = &mut acc[..rows];
        let (modal, harmonic) = self.cols.split_at(self.cols.len() - 2 * rows);
        let (hre, him) = harmonic.split_at(rows);
        for ((a, &cr), &ci) in acc.iter_mut().zip(hre).zip(him) {
            *a = cr * rho.re + ci * rho.im;
        }
        for (z, pair) in za.iter().zip(modal.chunks_exact(2 * rows)) {
            let (cre, cim) = pair.split_at(rows);
            for ((a, &vr), &vi) in acc.iter_mut().zip(cre).zip(cim) {
                *a += vr * z.re + vi * z.im;
            }
        }
        for (z, p) in zb.iter_mut().zip(acc.chunks_exact(2)) {
            *z = c64::new(p[0], p[1]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fault::{Functional, Looseness, LoosenessModel};
    use crate::solve::PiecewiseSystem;

    /// A 3-DOF chain, gyroscopic-like skew damping, a loose third DOF with two regimes.
    fn chain() -> PiecewiseSystem {
        let law = Looseness {
            model: LoosenessModel::Simplified,
            kb: 40.0,
            cb: 0.4,
            kb1: 5.0,
            cb1: 0.2,
            kb2: 0.0,
            cb2: 0.0,
            clearance: f64::INFINITY,
        }
        .law("pedestal", Functional::dof(2));
        let n = 3;
        PiecewiseSystem {
            m: Mat::from_fn(n, n, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 }),
            d: Mat::from_fn(n, n, |i, j| match (i, j) {
                _ if i == j => 0.05,
                (0, 1) => 0.3,
                (1, 0) => -0.3,
                _ => 0.0,
            }),
            k: Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
                0 => 20.0,
                1 => -8.0,
                _ => 0.0,
            }),
            laws: vec![law],
            omega: 2.1,
            f_harmonic: vec![c64::new(0.4, 0.1), c64::new(0.0, -0.2), c64::new(0.0, 0.0)],
            f_const: vec![0.0, 0.0, -1.0],
        }
    }

    /// The map gives the coordinates of the path through the physical state (physical, then
    /// project) to round-off, both ways between the regimes and at several phases.
    #[test]
    fn the_map_is_the_reprojection_through_the_physical_state() {
        let sys = chain();
        let regs: Vec<RegimeModal> = sys
            .regime_combinations()
            .iter()
            .map(|r| RegimeModal::new(&sys, r).unwrap())
            .collect();
        assert_eq!(regs.len(), 2);
        let nn = 2 * sys.n();
        for (a, b) in [(0, 1), (1, 0), (0, 0)] {
            let (ra, rb) = (&regs[a], &regs[b]);
            let map = Transition::new(ra, rb);
            // A real state: its coordinates in regime a.
            let x0: Vec<f64> = (0..nn).map(|i| (0.7 * i as f64 + 0.3).sin()).collect();
            for t in [0.0, 0.37, 5.9] {
                let mut za = vec![c64::new(0.0, 0.0); ra.nk()];
                let mut tmp = vec![0.0; nn];
                ra.project(&x0, t, sys.omega, &mut tmp, &mut za);
                let mut x = vec![0.0; nn];
                ra.physical(&za, t, sys.omega, &mut x);
                let mut want = vec![c64::new(0.0, 0.0); rb.nk()];
                rb.project(&x, t, sys.omega, &mut tmp, &mut want);
                let mut got = vec![c64::new(0.0, 0.0); rb.nk()];
                let rho = c64::new((sys.omega * t).cos(), (sys.omega * t).sin());
                map.apply(&za, rho, &mut vec![0.0; 2 * nn], &mut got);
                let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for (g, w) in got.iter().zip(&want) {
                    assert!(
                        (g - w).norm() <= 1e-13 * scale,
                        "{a}→{b}, t = {t}: {g} vs {w}"
                    );
                }
            }
        }
    }
}
