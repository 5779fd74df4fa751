//! The stages of a piecewise-affine step as one precomputed affine map of the step's start.
//!
//! Inside one combination of modes an affine element's force is `f_e0 + J_q u + J_v u̇`, and at
//! constant speed, with the unbalance carried as the fixed-frequency load (as
//! `NonlinearSystem::from_piecewise` builds it; no entry in `unbalances`), the load is
//! `f_c + Re(F e^{iωt})`. The stage
//! equations of the parent module, `M A_i + C̃ V_i + K̃ U_i = f̃(t_i)` with `C̃ = C + ΩG − J_v`,
//! `K̃ = K − J_q`, `f̃ = f_c + f_e0 + Re(F e^{iωt})`, are then linear with constant
//! coefficients: with `V = 1⊗v + h(A⊗I)𝐀` and `U = 1⊗u + h c⊗v + h²(A²⊗I)𝐀`,
//!
//! ```text
//! N 𝐀 = [f̃(t + c_i h)]_i − 1⊗(C̃ v + K̃ u) − h c⊗K̃ v,   N = I⊗M + hA⊗C̃ + h²A²⊗K̃,
//! 𝐀 = P_u u + P_v v + g₀ + cos(ωt) g_c − sin(ωt) g_s,
//! P_u = −N⁻¹(1⊗K̃),  P_v = −N⁻¹(1⊗C̃ + h c⊗K̃),  g₀ = N⁻¹ 1⊗(f_c + f_e0),
//! g_c + i g_s = N⁻¹ [F e^{iω c_i h}]_i,
//! ```
//!
//! `N⁻¹ = (T⊗I) diag(E₁⁻¹, E₂⁻¹, Ē₂⁻¹) (T⁻¹⊗I)` from the factorisation the cache holds for the
//! (modes, step level) pair. The Newton iteration from `A_i = a` on the exact Jacobian solves
//! the same linear system (the parent's `residuals_affine`); the map does it with two dense
//! products of `3n × n` and one `sin_cos` per step, in place of four load and element
//! evaluations, four products, the two stage transforms and the three solves. It is built for
//! the reduced models' dense factorisations only: a finite-element model's band solves cost
//! `O(n·band)` per step, the map `O(n²)`.

use super::factor::Factor;
use super::{gemv_add, ImplicitStepper};
use faer::Mat;

/// `𝐀 = P_u u + P_v v + g₀ + cos(ωt) g_c − sin(ωt) g_s` (module documentation), stage-major.
pub(super) struct AffineStep {
    pu: Mat<f64>,
    pv: Mat<f64>,
    g0: Vec<f64>,
    gc: Vec<f64>,
    gs: Vec<f64>,
    omega: f64,
}

impl AffineStep {
    /// The stage accelerations of the step from `(t, u, v)` into `sa` (`3n`).
    pub(super) fn stages(&self, t: f64, u: &[f64], v: &[f64], sa: &mut [f64]) {
        let (s, c) = (self.omega * t).sin_cos();
        for (((a, g0), gc), gs) in sa.iter_mut().zip(&self.g0).zip(&self.gc).zip(&self.gs) {
            *a = g0 + c * gc - s * gs;
        }
        gemv_add(&self.pu, u, 1.0, sa);
        gemv_add(&self.pv, v, 1.0, sa);
    }

    /// The tangent stages `δ𝐀 = P_u δu + P_v δv` of a perturbation of the start into `sa`:
    /// the load and the offsets drop out of the variational equations.
    pub(super) fn tangent_stages(&self, du: &[f64], dv: &[f64], sa: &mut [f64]) {
        sa.fill(0.0);
        gemv_add(&self.pu, du, 1.0, sa);
        gemv_add(&self.pv, dv, 1.0, sa);
    }
}

impl<'s> ImplicitStepper<'s> {
    /// Whether the stage map applies to this run: every element piecewise affine (the Jacobian
    /// exact), constant speed, and a load of one frequency (`f_c` and the fixed-frequency
    /// load; an entry in `unbalances` keeps the Newton path).
    pub(super) fn affine_map_applies(&self) -> bool {
        self.exact_jac && self.sys.speed.is_constant() && self.sys.unbalances.is_empty()
    }

    /// The map of step `h` in the current modes, from `fac` (dense) and the matrices
    /// `C̃ = ct`, `K̃ = kt` it was formed from.
    pub(super) fn affine_step(
        &mut self,
        h: f64,
        fac: &Factor,
        (ct, kt): (&Mat<f64>, &Mat<f64>),
    ) -> AffineStep {
        let n = self.n;
        let c = self.tb.c;
        let mut b = vec![0.0; 3 * n];
        let mut x = vec![0.0; 3 * n];
        let mut pu = Mat::<f64>::zeros(3 * n, n);
        let mut pv = Mat::<f64>::zeros(3 * n, n);
        for j in 0..n {
            for i in 0..3 {
                for d in 0..n {
                    b[i * n + d] = -kt[(d, j)];
                }
            }
            self.apply_ninv(fac, &b, &mut x);
            pu.col_mut(j).iter_mut().zip(&x).for_each(|(p, x)| *p = *x);
            for i in 0..3 {
                for d in 0..n {
                    b[i * n + d] = -ct[(d, j)] - h * c[i] * kt[(d, j)];
                }
            }
            self.apply_ninv(fac, &b, &mut x);
            pv.col_mut(j).iter_mut().zip(&x).for_each(|(p, x)| *p = *x);
        }
        // The constant part: the load's and the elements' forces at u = u̇ = 0.
        let zero = vec![0.0; n];
        let mut f0 = self.sys.f_const.clone();
        self.add_element_forces(self.t, &zero, &zero, &mut f0, None);
        for i in 0..3 {
            b[i * n..(i + 1) * n].copy_from_slice(&f0);
        }
        let mut g0 = vec![0.0; 3 * n];
        self.apply_ninv(fac, &b, &mut g0);
        let (mut gc, mut gs) = (vec![0.0; 3 * n], vec![0.0; 3 * n]);
        let mut omega = 0.0;
        if let Some((w, fh)) = &self.sys.harmonic {
            omega = *w;
            let rot: Vec<(f64, f64)> = c.iter().map(|ci| (w * ci * h).sin_cos()).collect();
            for part in 0..2 {
                for (i, &(s, co)) in rot.iter().enumerate() {
                    for (d, f) in fh.iter().enumerate() {
                        // F e^{iωc_i h}: real part, then imaginary part.
                        b[i * n + d] = match part {
                            0 => f.re * co - f.im * s,
                            _ => f.re * s + f.im * co,
                        };
                    }
                }
                self.apply_ninv(fac, &b, if part == 0 { &mut gc } else { &mut gs });
            }
        }
        AffineStep {
            pu,
            pv,
            g0,
            gc,
            gs,
            omega,
        }
    }

    /// `x = N⁻¹ b` for stage-major `b` (`3n`), through the block-diagonal form in `T`.
    fn apply_ninv(&mut self, fac: &Factor, b: &[f64], x: &mut [f64]) {
        let n = self.n;
        let tb = &self.tb;
        for d in 0..n {
            let r = [b[d], b[n + d], b[2 * n + d]];
            self.w1[(d, 0)] = (0..3).map(|i| tb.tinv[0][i].re * r[i]).sum::<f64>();
            self.w2[(d, 0)] = (0..3).map(|i| tb.tinv[1][i] * r[i]).sum();
        }
        fac.solve1(&mut self.w1);
        fac.solve2(&mut self.w2);
        for d in 0..n {
            let (x1, x2) = (self.w1[(d, 0)], self.w2[(d, 0)]);
            for i in 0..3 {
                x[i * n + d] = tb.t[i][0].re * x1 + 2.0 * (tb.t[i][1] * x2).re;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{h_of, ImplicitStepper};
    use crate::model::{load_case, Model, NodeDof};
    use crate::solve::implicit::{ImplicitOptions, NonlinearSystem};
    use crate::solve::reduce::Reducer;
    use crate::solve::StepOptions;

    /// The seed rig at 1680 r/min reduced to 14 interior modes (the size `simulate` chooses),
    /// as the implicit integrator's system, and its node-26 y DOF in reduced coordinates.
    fn seed_reduced() -> (NonlinearSystem, usize) {
        let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml"));
        let model = Model::from_case(&load_case(path, &[]).unwrap()).unwrap();
        let sys = model.system(1680.0 * std::f64::consts::PI / 30.0);
        let y26 = model.dof(26, NodeDof::Y);
        let red = Reducer::new(&sys, &[y26], 256).unwrap().reduce(14).unwrap();
        let d = red.coordinate(y26).unwrap();
        (NonlinearSystem::from_piecewise(&red.system), d)
    }

    fn stepper(sys: &NonlinearSystem, map: bool) -> ImplicitStepper<'_> {
        let x0 = vec![0.0; 2 * sys.n()];
        let mut st = ImplicitStepper::new(
            sys,
            &ImplicitOptions::default(),
            &StepOptions::default(),
            0.0,
            &x0,
        )
        .unwrap();
        assert!(st.affine_map, "the map applies to the seed rig");
        st.affine_map = map;
        st
    }

    /// In each regime of the looseness, from a state one revolution into a run, the map's
    /// stages equal those of the Newton iteration on the exact Jacobian to round-off (≤ 2.6e-14
    /// of the largest measured).
    #[test]
    fn the_map_gives_the_newton_stages_in_every_regime() {
        let (sys, _) = seed_reduced();
        let mut st = stepper(&sys, true);
        for _ in 0..300 {
            st.step().unwrap();
        }
        for mode in 0..2 {
            st.modes = vec![mode];
            st.consistent_acceleration();
            for level in [st.level - 8, st.level, st.level + 8] {
                let h = h_of(level);
                st.affine_map = true;
                let with = st.build_factor(h);
                assert!(with.affine.is_some());
                st.affine_map = false;
                let without = st.build_factor(h);
                assert!(without.affine.is_none());
                st.newton(h, &with).unwrap();
                let (sa, su) = (st.sa.clone(), st.su.clone());
                st.newton(h, &without).unwrap();
                for (x, y) in [(&sa, &st.sa), (&su, &st.su)] {
                    let size = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let diff = x
                        .iter()
                        .zip(y)
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                    assert!(
                        size > 0.0 && diff <= 1e-12 * size,
                        "mode {mode}, h {h:e}: {diff:e} of {size:e}"
                    );
                }
            }
        }
    }

    /// Twenty revolutions from rest, with and without the map: the same steps, rejections
    /// and switches, and the same samples to 1e-10 of the motion's size (6.8e-12 measured).
    #[test]
    fn a_run_with_the_map_follows_the_run_without() {
        let (sys, d) = seed_reduced();
        let (mut a, mut b) = (stepper(&sys, true), stepper(&sys, false));
        let (mut diff, mut size) = (0.0f64, 0.0f64);
        while a.sample_index() < 20 * 256 {
            let (ea, eb) = (a.step().unwrap(), b.step().unwrap());
            assert_eq!(std::mem::discriminant(&ea), std::mem::discriminant(&eb));
            assert_eq!(a.sample_index(), b.sample_index());
            let (ya, yb) = (a.dof(d).0, b.dof(d).0);
            diff = diff.max((ya - yb).abs());
            size = size.max(yb.abs());
        }
        assert_eq!(a.stats(), b.stats());
        assert!(a.stats().switches > 100, "{:?}", a.stats());
        assert!(diff <= 1e-10 * size, "{diff:e} of {size:e}");
    }

    /// The monodromy-style tangent (every unit perturbation of the start) carried through
    /// ten revolutions, switches and their saltations included, with and without the map:
    /// the same matrix to 1e-9 of its largest entry (2.1e-10 measured).
    #[test]
    fn the_tangent_of_the_map_is_the_tangent_of_the_newton_step() {
        let (sys, _) = seed_reduced();
        let (mut a, mut b) = (stepper(&sys, true), stepper(&sys, false));
        for st in [&mut a, &mut b] {
            while st.sample_index() < 256 {
                st.step().unwrap();
            }
            st.set_tangents(&faer::Mat::<f64>::identity(2 * sys.n(), 2 * sys.n()));
            while st.sample_index() < 11 * 256 {
                st.step().unwrap();
            }
        }
        let (ya, yb) = (
            a.tangent_matrix_at_output().unwrap(),
            b.tangent_matrix_at_output().unwrap(),
        );
        let size = (0..yb.ncols())
            .flat_map(|j| (0..yb.nrows()).map(move |i| (i, j)))
            .fold(0.0f64, |m, (i, j)| m.max(yb[(i, j)].abs()));
        let diff = (0..yb.ncols())
            .flat_map(|j| (0..yb.nrows()).map(move |i| (i, j)))
            .fold(0.0f64, |m, (i, j)| m.max((ya[(i, j)] - yb[(i, j)]).abs()));
        assert!(a.stats().switches > 50 && a.stats() == b.stats());
        assert!(size > 0.0 && diff <= 1e-9 * size, "{diff:e} of {size:e}");
    }
}
