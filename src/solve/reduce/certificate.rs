//! The certificate of a reduction: how far the reduced receptances at the boundary DOFs are from
//! the full ones, computed before the run.
//!
//! The laws act only on boundary DOFs, so in every regime `r` the receptance of the boundary is
//!
//! ```text
//! H_r(ω) = (S(ω) + L_r(ω))⁻¹,   S(ω) = Z_bb − Z_bi Z_ii⁻¹ Z_ib,   Z = K − ω²M + iωD,
//! L_r(ω) = Σ_l (k_{l,r} + iω c_{l,r}) w_l w_lᵀ
//! ```
//!
//! with `S` the boundary dynamic stiffness of the structure without the laws (the same for every
//! regime). [`BoundaryStiffness`] evaluates `S(ω)` for many `ω` from one eigendecomposition of the
//! interior's (scaled) first-order form, `Z_ii(ω)⁻¹ = P diag(1/(iω − λ_j)) Q`, at O(n_b²·n_i)
//! per frequency. The same evaluator applied to the reduced matrices gives the reduced `S`.
//!
//! The certificate is the largest, over every regime combination and every frequency of the
//! grid (see [`frequency_grid`]), of the scaled receptance error
//!
//! ```text
//! e_r(ω) = max_{p,q} |H̃_pq − H_pq| / √(|H_pp| |H_qq|)
//! ```
//!
//! (each entry against the geometric mean of its direct receptances), together with the
//! relative error of the boundary response to the system's own harmonic load (unbalance) at `Ω`
//! and to its constant load at `ω = 0`, in every regime.

use crate::error::{Error, Result};
use crate::linalg::{eigen, ScaledStateSpace};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// `S(ω)` and the condensed loads of one system (full or reduced) on its boundary DOFs.
#[derive(Debug, Clone)]
pub struct BoundaryStiffness {
    nb: usize,
    lambda: Vec<c64>,
    /// Boundary blocks of K, M, D (n_b × n_b).
    kbb: Mat<f64>,
    mbb: Mat<f64>,
    dbb: Mat<f64>,
    /// `X_bi P` for X = K, M, D (n_b × 2n_i).
    lk: Mat<c64>,
    lm: Mat<c64>,
    ld: Mat<c64>,
    /// `Q X_ib` for X = K, M, D (2n_i × n_b).
    rk: Mat<c64>,
    rm: Mat<c64>,
    rd: Mat<c64>,
    /// Per load: its boundary part (n_b) and `Q f_i` (2n_i).
    loads_b: Vec<Vec<c64>>,
    loads_q: Vec<Vec<c64>>,
}

impl BoundaryStiffness {
    /// From `M, D, K` (n × n), the boundary DOF indices and loads (each of length n).
    pub fn new(
        m: &Mat<f64>,
        d: &Mat<f64>,
        k: &Mat<f64>,
        boundary: &[usize],
        loads: &[Vec<c64>],
    ) -> Result<Self> {
        let n = m.nrows();
        let interior: Vec<usize> = (0..n).filter(|i| !boundary.contains(i)).collect();
        let (nb, ni) = (boundary.len(), interior.len());
        let sub = |a: &Mat<f64>, r: &[usize], c: &[usize]| {
            Mat::<f64>::from_fn(r.len(), c.len(), |i, j| a[(r[i], c[j])])
        };
        let (kbb, mbb, dbb) = (
            sub(k, boundary, boundary),
            sub(m, boundary, boundary),
            sub(d, boundary, boundary),
        );
        let cplx =
            |a: &Mat<f64>| Mat::<c64>::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)].into());
        let loads_b: Vec<Vec<c64>> = loads
            .iter()
            .map(|f| boundary.iter().map(|&b| f[b]).collect())
            .collect();
        if ni == 0 {
            let z = |r: usize, c: usize| Mat::<c64>::zeros(r, c);
            return Ok(BoundaryStiffness {
                nb,
                lambda: vec![],
                kbb,
                mbb,
                dbb,
                lk: z(nb, 0),
                lm: z(nb, 0),
                ld: z(nb, 0),
                rk: z(0, nb),
                rm: z(0, nb),
                rd: z(0, nb),
                loads_b,
                loads_q: vec![vec![]; loads.len()],
            });
        }
        let ss = ScaledStateSpace::new(
            &sub(m, &interior, &interior),
            &sub(d, &interior, &interior),
            &sub(k, &interior, &interior),
        )
        .map_err(|e| Error::numerical(format!("reduction certificate: {e}")))?;
        let (lambda, v) = eigen(&ss.a)?;
        // u_i = Φ S⁻¹ x₁ = Φ S⁻¹ V₁ ζ; the forcing enters x₂ through Φᵀ, and ζ = V⁻¹ x.
        // Only the products with the boundary coupling blocks are needed: the left ones
        // X_bi Φ S⁻¹ V₁ (n_b rows) and the right ones V⁻¹ [0; Φᵀ X_ib] (a solve with
        // 3 n_b + n_loads right-hand sides), never V⁻¹ itself.
        let phis = Mat::<f64>::from_fn(ni, ni, |i, j| ss.phi[(i, j)] / ss.s[j]);
        let v1 = v.subrows(0, ni).to_owned();
        let left = |a: &Mat<f64>| cplx(&(sub(a, boundary, &interior) * &phis)) * &v1;
        let lu = v.partial_piv_lu();
        let phit = ss.phi.transpose().to_owned();
        let right_of = |x: Mat<f64>| {
            let rhs = phit.as_ref() * x;
            let mut full = Mat::<c64>::zeros(2 * ni, rhs.ncols());
            for j in 0..rhs.ncols() {
                for i in 0..ni {
                    full[(ni + i, j)] = rhs[(i, j)].into();
                }
            }
            lu.solve(&full)
        };
        let right = |a: &Mat<f64>| right_of(sub(a, &interior, boundary));
        let loads_q = loads
            .iter()
            .map(|f| {
                // Complex load: real and imaginary parts separately.
                let re = right_of(Mat::<f64>::from_fn(ni, 1, |i, _| f[interior[i]].re));
                let im = right_of(Mat::<f64>::from_fn(ni, 1, |i, _| f[interior[i]].im));
                (0..2 * ni)
                    .map(|j| re[(j, 0)] + c64::new(0.0, 1.0) * im[(j, 0)])
                    .collect()
            })
            .collect();
        let out = BoundaryStiffness {
            nb,
            lambda,
            kbb,
            mbb,
            dbb,
            lk: left(k),
            lm: left(m),
            ld: left(d),
            rk: right(k),
            rm: right(m),
            rd: right(d),
            loads_b,
            loads_q,
        };
        let finite = |a: &Mat<c64>| {
            (0..a.ncols()).all(|j| {
                (0..a.nrows()).all(|i| a[(i, j)].re.is_finite() && a[(i, j)].im.is_finite())
            })
        };
        if !(finite(&out.lk) && finite(&out.rk) && finite(&out.ld) && finite(&out.rd)) {
            return Err(Error::numerical(
                "reduction certificate: non-finite interior modal data",
            ));
        }
        Ok(out)
    }

    /// `S(ω)` (n_b × n_b) and the condensed loads `f_b − Z_bi Z_ii⁻¹ f_i` (one column each).
    pub fn eval(&self, w: f64) -> (Mat<c64>, Mat<c64>) {
        let nb = self.nb;
        let jw = c64::new(0.0, w);
        let zc = |k: f64, m: f64, d: f64| c64::new(k - w * w * m, w * d);
        let mut s = Mat::<c64>::from_fn(nb, nb, |i, j| {
            zc(self.kbb[(i, j)], self.mbb[(i, j)], self.dbb[(i, j)])
        });
        let nl = self.loads_b.len();
        let mut g = Mat::<c64>::from_fn(nb, nl, |i, l| self.loads_b[l][i]);
        let w2 = c64::new(w * w, 0.0);
        for (j, &lam) in self.lambda.iter().enumerate() {
            let inv = (jw - lam).inv();
            let rcol: Vec<c64> = (0..nb)
                .map(|c| (self.rk[(j, c)] - w2 * self.rm[(j, c)] + jw * self.rd[(j, c)]) * inv)
                .collect();
            for a in 0..nb {
                let l = self.lk[(a, j)] - w2 * self.lm[(a, j)] + jw * self.ld[(a, j)];
                for (c, rc) in rcol.iter().enumerate() {
                    s[(a, c)] -= l * rc;
                }
                for lo in 0..nl {
                    g[(a, lo)] -= l * self.loads_q[lo][j] * inv;
                }
            }
        }
        (s, g)
    }
}

/// The frequency grid of a run at `Ω` resolving `samples_per_rev` samples per revolution:
/// `ω = k Ω/2`, `k = 0 … samples_per_rev` (every harmonic and half-harmonic up to the Nyquist
/// frequency `samples_per_rev/2 · Ω`).
pub fn frequency_grid(omega: f64, samples_per_rev: usize) -> Vec<f64> {
    (0..=samples_per_rev)
        .map(|k| k as f64 * omega / 2.0)
        .collect()
}

/// What a certificate found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    /// The certified error: the largest of the terms below.
    pub error: f64,
    /// Largest relative receptance error `max_pq |H̃_pq − H_pq| / max_pq |H_pq|` over the
    /// frequencies and regimes.
    pub receptance: f64,
    /// Diagnostic (not part of `error`): the largest pointwise scaled error
    /// `|H̃_pq − H_pq| / √(|H_pp||H_qq|)` over frequencies and regimes.
    pub pointwise: f64,
    /// Largest relative error of the boundary response to the harmonic and constant loads.
    pub load: f64,
    /// The frequency (rad/s) of the largest receptance error.
    pub worst_omega: f64,
}

/// The receptances `H_r(ω)` of every regime and the boundary responses to the loads at every
/// frequency of a grid (the full model's side of a certificate, computed once).
#[derive(Debug, Clone)]
pub struct Responses {
    /// `h[f][r]`: receptance at `grid[f]` in regime `r` (`None`: singular, static only).
    h: Vec<Vec<Option<Mat<c64>>>>,
    /// `u[f][r]`: boundary responses to the loads (one column each).
    u: Vec<Vec<Option<Mat<c64>>>>,
}

/// Laws as boundary-local additions per regime combination: entries `(p, q, k, c)` adding
/// `k + iωc` to `S_pq`.
pub type RegimeLoad = Vec<Vec<(usize, usize, f64, f64)>>;

/// The responses of `bs` on `grid` in every regime of `regimes`.
pub fn responses(bs: &BoundaryStiffness, regimes: &RegimeLoad, grid: &[f64]) -> Result<Responses> {
    let nb = bs.nb;
    let eye = Mat::<c64>::identity(nb, nb);
    let finite = |h: &Mat<c64>| {
        (0..h.ncols())
            .all(|j| (0..h.nrows()).all(|i| h[(i, j)].re.is_finite() && h[(i, j)].im.is_finite()))
    };
    let mut out = Responses {
        h: Vec::with_capacity(grid.len()),
        u: Vec::with_capacity(grid.len()),
    };
    for &w in grid {
        let (s, g) = bs.eval(w);
        let mut hs = Vec::with_capacity(regimes.len());
        let mut us = Vec::with_capacity(regimes.len());
        for reg in regimes {
            let mut z = s.clone();
            for &(p, q, k, c) in reg {
                z[(p, q)] += c64::new(k, w * c);
            }
            let h = z.full_piv_lu().solve(&eye);
            if !finite(&h) {
                if w == 0.0 {
                    // No static receptance in a regime without stiffness (a free pedestal).
                    hs.push(None);
                    us.push(None);
                    continue;
                }
                return Err(Error::numerical(format!(
                    "reduction certificate: singular boundary dynamic stiffness at ω = {w} rad/s"
                )));
            }
            us.push(Some(&h * &g));
            hs.push(Some(h));
        }
        out.h.push(hs);
        out.u.push(us);
    }
    Ok(out)
}

/// Compare the reduced responses with the full ones (same grid, regimes and boundary order).
/// Load `l` counts at `omega` when `l < n_harmonic_loads` and at `ω = 0` otherwise.
pub fn certify(
    full: &Responses,
    reduced: &Responses,
    grid: &[f64],
    omega: f64,
    n_harmonic_loads: usize,
) -> Certificate {
    let mut cert = Certificate {
        error: 0.0,
        receptance: 0.0,
        load: 0.0,
        worst_omega: 0.0,
        pointwise: 0.0,
    };
    let nan_inf = |e: f64| if e.is_nan() { f64::INFINITY } else { e };
    for (f, &w) in grid.iter().enumerate() {
        for (r, hf) in full.h[f].iter().enumerate() {
            let (Some(hf), Some(hr)) = (hf, &reduced.h[f][r]) else {
                continue;
            };
            let nb = hf.nrows();
            let (mut e, mut big, mut pointwise) = (0.0f64, 0.0f64, 0.0f64);
            for p in 0..nb {
                for q in 0..nb {
                    let d = (hr[(p, q)] - hf[(p, q)]).norm();
                    e = e.max(d);
                    big = big.max(hf[(p, q)].norm());
                    let scale = (hf[(p, p)].norm() * hf[(q, q)].norm()).sqrt();
                    pointwise = pointwise.max(d / scale);
                }
            }
            cert.pointwise = cert.pointwise.max(nan_inf(pointwise));
            let e = nan_inf(e / big);
            if e > cert.receptance {
                cert.receptance = e;
                cert.worst_omega = w;
            }
            let (Some(uf), Some(ur)) = (&full.u[f][r], &reduced.u[f][r]) else {
                continue;
            };
            for l in 0..uf.ncols() {
                let at = if l < n_harmonic_loads { omega } else { 0.0 };
                if w != at {
                    continue;
                }
                let top = (0..nb).map(|i| uf[(i, l)].norm()).fold(0.0, f64::max);
                if top == 0.0 {
                    continue;
                }
                let diff = (0..nb)
                    .map(|i| (ur[(i, l)] - uf[(i, l)]).norm())
                    .fold(0.0, f64::max);
                cert.load = cert.load.max(nan_inf(diff / top));
            }
        }
    }
    cert.error = cert.receptance.max(cert.load);
    cert
}
