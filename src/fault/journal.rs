//! The common frame of the nonlinear bearings: a two-dimensional law `F(r, ṙ, Ω)` on the
//! journal's displacement relative to its housing, `r = (y_j − y_h, z_j − z_h)`, the housing
//! being ground or a one-direction pedestal. The law's force acts on the journal and its
//! reaction on the pedestal: `f = Lᵀ F`, `∂f/∂q = Lᵀ (∂F/∂r) L`, `∂f/∂q̇ = Lᵀ (∂F/∂ṙ) L` with
//! `r = L q`.

use super::dual::Dual;
use super::force::{ForceInput, ForceOutput};

/// A journal's DOFs and the map `r = L q`.
#[derive(Debug, Clone)]
pub struct Journal {
    /// Global DOFs: journal y, journal z, then the pedestal's DOF if any.
    pub dofs: Vec<usize>,
    /// Column `j` of `L`: what DOF `j` adds to `(r_y, r_z)`.
    pub l: Vec<[f64; 2]>,
}

/// A force with its Jacobians with respect to `r` and `ṙ` (row: force component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law2 {
    pub f: [f64; 2],
    pub dr: [[f64; 2]; 2],
    pub dv: [[f64; 2]; 2],
}

impl Law2 {
    /// From the two force components carried as duals over `(r_y, r_z, ṙ_y, ṙ_z)`.
    pub fn from_duals(fy: Dual, fz: Dual) -> Self {
        Law2 {
            f: [fy.v, fz.v],
            dr: [[fy.d[0], fy.d[1]], [fz.d[0], fz.d[1]]],
            dv: [[fy.d[2], fy.d[3]], [fz.d[2], fz.d[3]]],
        }
    }
}

impl Journal {
    /// The journal's DOFs `(y, z)` on ground, or with the pedestal DOF `pedestal` moving the
    /// housing in direction `dir` (0: y, 1: z).
    pub fn new(y: usize, z: usize, pedestal: Option<(usize, usize)>) -> Self {
        let mut dofs = vec![y, z];
        let mut l = vec![[1.0, 0.0], [0.0, 1.0]];
        if let Some((p, dir)) = pedestal {
            dofs.push(p);
            let mut col = [0.0; 2];
            col[dir] = -1.0;
            l.push(col);
        }
        Journal { dofs, l }
    }

    /// `(r, ṙ)` at `x`.
    pub fn relative(&self, x: &ForceInput) -> ([f64; 2], [f64; 2]) {
        let mut r = [0.0; 2];
        let mut v = [0.0; 2];
        for (j, col) in self.l.iter().enumerate() {
            for a in 0..2 {
                r[a] += col[a] * x.q[j];
                v[a] += col[a] * x.qd[j];
            }
        }
        (r, v)
    }

    /// Adds `Lᵀ F` and its Jacobians to `out`.
    pub fn scatter(&self, law: &Law2, out: &mut ForceOutput) {
        let m = self.dofs.len();
        for i in 0..m {
            let li = self.l[i];
            out.f[i] += li[0] * law.f[0] + li[1] * law.f[1];
            for j in 0..m {
                let lj = self.l[j];
                let mut jr = 0.0;
                let mut jv = 0.0;
                for a in 0..2 {
                    for b in 0..2 {
                        jr += li[a] * law.dr[a][b] * lj[b];
                        jv += li[a] * law.dv[a][b] * lj[b];
                    }
                }
                out.dfdq[i * m + j] += jr;
                out.dfdqd[i * m + j] += jv;
            }
        }
    }
}

/// The four inputs `(r_y, r_z, ṙ_y, ṙ_z)` as dual variables.
pub fn dual_inputs(r: [f64; 2], v: [f64; 2]) -> [Dual; 4] {
    [
        Dual::var(r[0], 0),
        Dual::var(r[1], 1),
        Dual::var(v[0], 2),
        Dual::var(v[1], 3),
    ]
}
