//! The Craig–Bampton basis of a system: static constraint modes of the boundary DOFs, the
//! lowest fixed-interface modes and the static interior responses to the loads.
//!
//! With the DOFs split into boundary `b` and interior `i`,
//!
//! ```text
//! u = T q,   T = [ I    0    0  ]   q = [ u_b ]
//!                [ Ψ    Φ_m  R  ]       [ η   ]
//! Ψ = −K_ii⁻¹ K_ib,   K_sym,ii Φ = M_ii Φ Λ (Φᵀ M_ii Φ = I, λ ascending),   R = K_ii⁻¹ f_i
//! ```
//!
//! (rows ordered boundary first only for the display; `T` is stored in the physical order). `K`
//! is the regime-independent stiffness of the system (shaft and bearings); the switching laws
//! act only on boundary DOFs, so fixing the boundary removes them and the interior modes are the
//! same in every regime. The columns `R` (the interior's static response to the constant and to
//! the harmonic load with the boundary held, M-orthogonalised against `Φ_m` and each other)
//! make the reduced static response to those loads exact for any number of modes.
//!
//! Source: R. R. Craig & M. C. C. Bampton, "Coupling of substructures for dynamic analyses",
//! *AIAA Journal* 6(7), 1968; the load-dependent vectors after Wilson, Yuan & Dickens,
//! *Earthq. Eng. Struct. Dyn.* 10 (1982).

use crate::error::{Error, Result};
use crate::linalg::{all_finite, mass_normalised_modes};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Relative M-norm under which a load vector is dependent on the kept columns and dropped.
const DEPENDENT_REL: f64 = 1e-11;

/// The modal data of the interior, computed once; [`CbBasis::transformation`] picks `m` modes.
#[derive(Debug, Clone)]
pub struct CbBasis {
    /// Physical DOF indices of the boundary, ascending.
    pub boundary: Vec<usize>,
    /// Physical DOF indices of the interior, ascending.
    pub interior: Vec<usize>,
    /// Constraint modes `Ψ` (n_i × n_b).
    psi: Mat<f64>,
    /// All fixed-interface modes (n_i × n_i, mass-normalised, ascending).
    phi: Mat<f64>,
    /// Their squared undamped frequencies `ω_j²` (rad²/s²).
    pub lambda: Vec<f64>,
    /// Interior mass matrix (for the M-orthogonalisation of the load vectors).
    m_ii: Mat<f64>,
    /// `M_ii φ_j` of every mode, one row per mode (each trial mode count of the certificate
    /// search reuses them instead of forming `n_i²` products per kept mode again).
    m_phi: Vec<Vec<f64>>,
    /// Raw static interior load responses `K_ii⁻¹ f_i` (n_i × n_loads).
    loads: Mat<f64>,
}

impl CbBasis {
    /// Build from the mass `m`, the regime-independent stiffness `k`, the boundary DOFs and the
    /// load vectors whose static interior response joins the basis.
    pub fn new(
        m: &Mat<f64>,
        k: &Mat<f64>,
        boundary: &[usize],
        loads: &[Vec<f64>],
        krylov: usize,
    ) -> Result<Self> {
        Self::new_damped(m, k, &[], boundary, loads, krylov)
    }

    /// [`CbBasis::new`] with one more residual block per matrix of `damping`: the interior's
    /// static response `K_ii⁻¹ (D_ii Ψ + D_ib)` to the damping (or gyroscopic) force of a
    /// boundary velocity, which the undamped fixed-interface modes represent only slowly when
    /// `D` is large on the interior (bearings, discs' gyroscopic coupling).
    pub fn new_damped(
        m: &Mat<f64>,
        k: &Mat<f64>,
        damping: &[&Mat<f64>],
        boundary: &[usize],
        loads: &[Vec<f64>],
        krylov: usize,
    ) -> Result<Self> {
        let n = m.nrows();
        let mut boundary = boundary.to_vec();
        boundary.sort_unstable();
        boundary.dedup();
        if let Some(&bad) = boundary.iter().find(|&&b| b >= n) {
            return Err(Error::input(format!(
                "reduction: boundary DOF {bad} out of range (n = {n})"
            )));
        }
        let interior: Vec<usize> = (0..n)
            .filter(|i| boundary.binary_search(i).is_err())
            .collect();
        let (ni, nb) = (interior.len(), boundary.len());
        let sub = |a: &Mat<f64>, r: &[usize], c: &[usize]| {
            Mat::<f64>::from_fn(r.len(), c.len(), |i, j| a[(r[i], c[j])])
        };
        let k_ii = sub(k, &interior, &interior);
        let k_ib = sub(k, &interior, &boundary);
        let m_ii = sub(m, &interior, &interior);
        let lu = k_ii.full_piv_lu();
        let mut psi = lu.solve(&k_ib);
        psi *= -1.0;
        let f = Mat::<f64>::from_fn(ni, loads.len(), |i, j| loads[j][interior[i]]);
        let r = lu.solve(&f);
        // A singular K_ii (an interior part free to move with the boundary held) gives no
        // constraint modes: check the solve.
        let resid = &k_ii * &psi + &k_ib;
        let scale = k_ib.norm_max().max(k_ii.norm_max() * psi.norm_max());
        if !all_finite(&psi) || !all_finite(&r) || resid.norm_max() > 1e-8 * scale.max(1e-300) {
            return Err(Error::numerical(
                "reduction: the interior stiffness K_ii is singular (some part of the structure \
                 is free with the boundary DOFs held); no constraint modes",
            ));
        }
        let (phi, lambda) = mass_normalised_modes(&m_ii, &k_ii)?;
        // Residual-flexibility (Krylov) blocks: the interior's static response to the inertia
        // load of a boundary acceleration, (M_ii Ψ + M_ib), then to the inertia of that.
        let m_ib = sub(m, &interior, &boundary);
        let mut block = &m_ii * &psi + &m_ib;
        let mut r = r;
        for d in damping {
            let x = lu.solve(sub(d, &interior, &interior) * &psi + sub(d, &interior, &boundary));
            if all_finite(&x) {
                let mut grown = Mat::<f64>::zeros(ni, r.ncols() + nb);
                grown.subcols_mut(0, r.ncols()).copy_from(&r);
                grown.subcols_mut(r.ncols(), nb).copy_from(&x);
                r = grown;
            }
        }
        for _ in 0..krylov {
            let x = lu.solve(&block);
            if !all_finite(&x) {
                break;
            }
            let mut grown = Mat::<f64>::zeros(ni, r.ncols() + nb);
            grown.subcols_mut(0, r.ncols()).copy_from(&r);
            grown.subcols_mut(r.ncols(), nb).copy_from(&x);
            r = grown;
            block = &m_ii * &x;
        }
        let m_phi = (0..ni)
            .map(|j| {
                let c: Vec<f64> = (0..ni).map(|i| phi[(i, j)]).collect();
                m_times(&m_ii, &c)
            })
            .collect();
        Ok(CbBasis {
            boundary,
            interior,
            psi,
            phi,
            lambda,
            m_ii,
            m_phi,
            loads: r,
        })
    }

    /// The number of fixed-interface modes with a frequency at most `omega` (rad/s).
    pub fn modes_below(&self, omega: f64) -> usize {
        self.lambda.iter().filter(|&&l| l <= omega * omega).count()
    }

    /// Number of interior DOFs (the most fixed-interface modes there are).
    pub fn n_interior(&self) -> usize {
        self.interior.len()
    }

    /// The transformation `T` (n × r) with `modes` fixed-interface modes and the independent
    /// load vectors; columns: boundary DOFs (in [`CbBasis::boundary`] order), modes, loads.
    pub fn transformation(&self, modes: usize) -> Mat<f64> {
        let (ni, nb) = (self.interior.len(), self.boundary.len());
        let n = ni + nb;
        let mm = modes.min(ni);
        // Interior columns: modes, then M-orthonormalised load vectors.
        let mut cols: Vec<Vec<f64>> = (0..mm)
            .map(|j| (0..ni).map(|i| self.phi[(i, j)]).collect())
            .collect();
        // M_ii times each kept column, for the M-inner products.
        let mcol = |c: &[f64]| m_times(&self.m_ii, c);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut mcols: Vec<Vec<f64>> = self.m_phi[..mm].to_vec();
        for l in 0..self.loads.ncols() {
            let mut x: Vec<f64> = (0..ni).map(|i| self.loads[(i, l)]).collect();
            let norm0 = dot(&x, &mcol(&x)).sqrt();
            if norm0 == 0.0 || !norm0.is_finite() {
                continue;
            }
            // Two passes of Gram–Schmidt in the M_ii inner product.
            for _ in 0..2 {
                for (c, mc) in cols.iter().zip(&mcols) {
                    let p = dot(mc, &x);
                    for (xi, ci) in x.iter_mut().zip(c) {
                        *xi -= p * ci;
                    }
                }
            }
            let mx = mcol(&x);
            let norm = dot(&x, &mx).sqrt();
            if norm > DEPENDENT_REL * norm0 {
                cols.push(x.iter().map(|v| v / norm).collect());
                mcols.push(mx.iter().map(|v| v / norm).collect());
            }
        }
        let r = nb + cols.len();
        let mut t = Mat::<f64>::zeros(n, r);
        for (j, &b) in self.boundary.iter().enumerate() {
            t[(b, j)] = 1.0;
            for (i, &di) in self.interior.iter().enumerate() {
                t[(di, j)] = self.psi[(i, j)];
            }
        }
        for (c, col) in cols.iter().enumerate() {
            for (i, &di) in self.interior.iter().enumerate() {
                t[(di, nb + c)] = col[i];
            }
        }
        t
    }
}

/// `M c` (row by row, in column order).
fn m_times(m: &Mat<f64>, c: &[f64]) -> Vec<f64> {
    let n = c.len();
    (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * c[j]).sum())
        .collect()
}
