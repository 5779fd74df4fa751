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
//! per frequency. The same evaluator applied to the reduced matrices gives the reduced `S`; the
//! full model's `S` comes from [`DirectBoundary`](super::direct::DirectBoundary) (a banded LU of
//! `Z_ii(ω)` per frequency, cheaper than the full interior's eigendecomposition), and
//! [`responses`] takes either through [`BoundaryModel`].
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
use crate::fault::SwitchingLaw;
use crate::linalg::{eigen, ScaledStateSpace};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// A system's boundary dynamic stiffness `S(ω)` and its condensed loads
/// `g(ω) = f_b − Z_bi Z_ii⁻¹ f_i`, evaluated frequency by frequency: by the interior's modes
/// ([`BoundaryStiffness`], the small reduced models) or by direct sparse solves
/// ([`DirectBoundary`](super::direct::DirectBoundary), the full model).
pub trait BoundaryModel {
    /// Boundary DOFs.
    fn nb(&self) -> usize;
    /// Loads.
    fn n_loads(&self) -> usize;
    /// `S(ω)` into the row-major `s` (n_b²) and `g(ω)` into the row-major `g` (n_b × n_loads).
    fn eval_into(&self, w: f64, s: &mut [c64], g: &mut [c64]) -> Result<()>;
    /// `S(ω)` and `g(ω)` as matrices.
    fn evaluate(&self, w: f64) -> Result<(Mat<c64>, Mat<c64>)> {
        let (nb, nl) = (self.nb(), self.n_loads());
        let (mut s, mut g) = (vec![ZERO; nb * nb], vec![ZERO; nb * nl]);
        self.eval_into(w, &mut s, &mut g)?;
        Ok((
            Mat::from_fn(nb, nb, |i, j| s[i * nb + j]),
            Mat::from_fn(nb, nl, |i, l| g[i * nl + l]),
        ))
    }
}

impl BoundaryModel for BoundaryStiffness {
    fn nb(&self) -> usize {
        self.nb
    }
    fn n_loads(&self) -> usize {
        self.loads_b.len()
    }
    fn eval_into(&self, w: f64, s: &mut [c64], g: &mut [c64]) -> Result<()> {
        self.modal_into(w, s, g);
        Ok(())
    }
}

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
    /// The same data laid out for [`BoundaryStiffness::eval`]: per interior mode `j`, the
    /// contiguous rows `[X_bi P]_{·j}`, `[Q X_ib]_{j·}` (n_b each, X = K, M, D) and `[Q f_i]_j`
    /// (one per load).
    flat: Flat,
}

/// Mode-major copies of the modal data (the inner loops of the frequency sweep run over them).
#[derive(Debug, Clone, Default)]
struct Flat {
    left: Vec<[c64; 3]>,
    right: Vec<[c64; 3]>,
    loads: Vec<c64>,
}

impl Flat {
    fn new(bs: &BoundaryStiffness) -> Self {
        let (nb, nm, nl) = (bs.nb, bs.lambda.len(), bs.loads_b.len());
        let mut f = Flat {
            left: Vec::with_capacity(nm * nb),
            right: Vec::with_capacity(nm * nb),
            loads: Vec::with_capacity(nm * nl),
        };
        for j in 0..nm {
            for a in 0..nb {
                f.left.push([bs.lk[(a, j)], bs.lm[(a, j)], bs.ld[(a, j)]]);
                f.right.push([bs.rk[(j, a)], bs.rm[(j, a)], bs.rd[(j, a)]]);
            }
            for l in 0..nl {
                f.loads.push(bs.loads_q[l][j]);
            }
        }
        f
    }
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
                flat: Flat::default(),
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
        let mut out = BoundaryStiffness {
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
            flat: Flat::default(),
        };
        out.flat = Flat::new(&out);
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
        let (nb, nl) = (self.nb, self.loads_b.len());
        let (mut s, mut g) = (vec![ZERO; nb * nb], vec![ZERO; nb * nl]);
        self.modal_into(w, &mut s, &mut g);
        (
            Mat::from_fn(nb, nb, |i, j| s[i * nb + j]),
            Mat::from_fn(nb, nl, |i, l| g[i * nl + l]),
        )
    }

    /// [`BoundaryStiffness::eval`] into row-major buffers `s` (n_b²) and `g` (n_b·n_loads):
    /// the same sums, over contiguous mode-major data and without allocation.
    fn modal_into(&self, w: f64, s: &mut [c64], g: &mut [c64]) {
        let (nb, nl) = (self.nb, self.loads_b.len());
        let jw = c64::new(0.0, w);
        let w2 = w * w;
        for i in 0..nb {
            for j in 0..nb {
                s[i * nb + j] = c64::new(
                    self.kbb[(i, j)] - w2 * self.mbb[(i, j)],
                    w * self.dbb[(i, j)],
                );
            }
            for l in 0..nl {
                g[i * nl + l] = self.loads_b[l][i];
            }
        }
        // x_k − ω² x_m + iω x_d for complex x (the modal coupling at ω).
        let at = |x: &[c64; 3]| x[0] - x[1] * w2 + jw * x[2];
        let mut rcol = vec![ZERO; nb];
        let mut lq = vec![ZERO; nl];
        for (j, &lam) in self.lambda.iter().enumerate() {
            let inv = (jw - lam).inv();
            let right = &self.flat.right[j * nb..(j + 1) * nb];
            for (rc, x) in rcol.iter_mut().zip(right) {
                *rc = at(x) * inv;
            }
            for (q, &f) in lq.iter_mut().zip(&self.flat.loads[j * nl..(j + 1) * nl]) {
                *q = f * inv;
            }
            let left = &self.flat.left[j * nb..(j + 1) * nb];
            for (a, x) in left.iter().enumerate() {
                let l = at(x);
                for (sv, rc) in s[a * nb..(a + 1) * nb].iter_mut().zip(&rcol) {
                    *sv -= l * rc;
                }
                for (gv, q) in g[a * nl..(a + 1) * nl].iter_mut().zip(&lq) {
                    *gv -= l * q;
                }
            }
        }
    }
}

const ZERO: c64 = c64 { re: 0.0, im: 0.0 };

/// The inverse of the row-major `n × n` matrix `a` into `inv` by Gauss–Jordan elimination with
/// partial pivoting (`a` is overwritten). A zero pivot leaves non-finite entries in `inv`
/// (the caller's singularity test). For the few boundary DOFs of a certificate this is far
/// cheaper than a general factorisation.
fn invert_small(a: &mut [c64], inv: &mut [c64], n: usize) {
    inv.fill(ZERO);
    for i in 0..n {
        inv[i * n + i] = c64::new(1.0, 0.0);
    }
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| a[x * n + c].norm().total_cmp(&a[y * n + c].norm()))
            .unwrap_or(c);
        if p != c {
            for j in 0..n {
                a.swap(p * n + j, c * n + j);
                inv.swap(p * n + j, c * n + j);
            }
        }
        let d = a[c * n + c];
        if d == ZERO {
            inv.fill(c64::new(f64::NAN, f64::NAN));
            return;
        }
        let di = d.inv();
        for j in 0..n {
            a[c * n + j] *= di;
            inv[c * n + j] *= di;
        }
        for r in 0..n {
            if r == c {
                continue;
            }
            let f = a[r * n + c];
            if f == ZERO {
                continue;
            }
            for j in 0..n {
                let (ac, ic) = (a[c * n + j], inv[c * n + j]);
                a[r * n + j] -= f * ac;
                inv[r * n + j] -= f * ic;
            }
        }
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

/// How far the certified band reaches beyond the laws' ringing frequency ([`law_frequency`]).
pub const LAW_BAND_MARGIN: f64 = 1.0;

/// The highest ringing frequency of the switching laws' regimes (rad/s; 0 without laws): per
/// law and regime the Rayleigh quotient of the law's functional direction `w`,
///
/// ```text
/// ω_r² = (wᵀKw + k_r (wᵀw)²) / wᵀMw,
/// ```
///
/// the frequency at which the law's DOFs oscillate on the regime's stiffness with the rest of
/// the structure held (the loose pedestal on its base contact: 2.0 kHz on the seed rig). Every
/// switch excites it, whatever the run's output sampling: a certificate whose band stops
/// below it certifies a reduced model that rings differently after each switch (the seed
/// rig's 16-sample run-up, docs/validation.md).
pub fn law_frequency(m: &Mat<f64>, k: &Mat<f64>, laws: &[SwitchingLaw]) -> f64 {
    let quad = |a: &Mat<f64>, t: &[(usize, f64)]| -> f64 {
        t.iter()
            .flat_map(|&(i, wi)| t.iter().map(move |&(j, wj)| wi * wj * a[(i, j)]))
            .sum()
    };
    let mut top = 0.0f64;
    for law in laws {
        let t = &law.functional.terms;
        let (wmw, wkw) = (quad(m, t), quad(k, t));
        let ww: f64 = t.iter().map(|&(_, w)| w * w).sum();
        if wmw <= 0.0 {
            continue;
        }
        for r in &law.regimes {
            top = top.max(((wkw + r.k * ww * ww) / wmw).max(0.0).sqrt());
        }
    }
    top
}

/// The highest ringing frequency of closed contacts (rad/s; 0 without): per tangent sample
/// `(i, j, k, c)` of a contact in closed contact ([`crate::fault::ForceElement::closed_states`])
/// and DOF `i` it stiffens (`k_ii > 0`), the Rayleigh quotient of the DOF's unit direction with
/// the contact's stiffness added,
///
/// ```text
/// ω_i² = (K_ii + k_ii) / M_ii,
/// ```
///
/// the contact analogue of [`law_frequency`]: the node ringing on the contact with the rest of
/// the structure held, which every closure excites.
pub fn contact_frequency(
    m: &Mat<f64>,
    k: &Mat<f64>,
    contacts: &[Vec<(usize, usize, f64, f64)>],
) -> f64 {
    contacts
        .iter()
        .flatten()
        .filter(|&&(i, j, kc, _)| i == j && kc > 0.0 && m[(i, i)] > 0.0)
        .map(|&(i, _, kc, _)| ((k[(i, i)] + kc) / m[(i, i)]).sqrt())
        .fold(0.0, f64::max)
}

/// Samples per revolution at `omega` whose band (half of them, in harmonics of `omega`) reaches
/// both the run's own resolution `samples_per_rev` and [`LAW_BAND_MARGIN`] times the laws'
/// ringing frequency `law_omega` (rad/s).
pub fn band_samples_per_rev(omega: f64, samples_per_rev: usize, law_omega: f64) -> usize {
    let laws = (2.0 * LAW_BAND_MARGIN * law_omega / omega).ceil();
    samples_per_rev
        .max(2)
        .max(if laws.is_finite() { laws as usize } else { 0 })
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
    nb: usize,
    nl: usize,
    /// `at[f][r]`: receptance at `grid[f]` in regime `r` (row-major n_b²) and the boundary
    /// responses to the loads (row-major n_b × n_loads); `None`: singular, static only.
    at: Vec<Vec<RegimeResponse>>,
}

/// The receptance and load responses of one regime at one frequency (row-major), `None` where
/// the regime has no static receptance.
type RegimeResponse = Option<(Vec<c64>, Vec<c64>)>;

impl Responses {
    /// The responses at the grid indices `idx` (in that order).
    pub fn subset(&self, idx: &[usize]) -> Responses {
        Responses {
            nb: self.nb,
            nl: self.nl,
            at: idx.iter().map(|&f| self.at[f].clone()).collect(),
        }
    }
}

/// Laws as boundary-local additions per regime combination: entries `(p, q, k, c)` adding
/// `k + iωc` to `S_pq`.
pub type RegimeLoad = Vec<Vec<(usize, usize, f64, f64)>>;

/// The responses of `bs` on `grid` in every regime of `regimes`.
pub fn responses<B: BoundaryModel + ?Sized>(
    bs: &B,
    regimes: &RegimeLoad,
    grid: &[f64],
) -> Result<Responses> {
    let (nb, nl) = (bs.nb(), bs.n_loads());
    let finite = |h: &[c64]| h.iter().all(|z| z.re.is_finite() && z.im.is_finite());
    let mut out = Responses {
        nb,
        nl,
        at: Vec::with_capacity(grid.len()),
    };
    let (mut s, mut g) = (vec![ZERO; nb * nb], vec![ZERO; nb * nl]);
    let mut z = vec![ZERO; nb * nb];
    for &w in grid {
        bs.eval_into(w, &mut s, &mut g)?;
        let mut per = Vec::with_capacity(regimes.len());
        for reg in regimes {
            z.copy_from_slice(&s);
            for &(p, q, k, c) in reg {
                z[p * nb + q] += c64::new(k, w * c);
            }
            let mut h = vec![ZERO; nb * nb];
            invert_small(&mut z, &mut h, nb);
            if !finite(&h) {
                if w == 0.0 {
                    // No static receptance in a regime without stiffness (a free pedestal).
                    per.push(None);
                    continue;
                }
                return Err(Error::numerical(format!(
                    "reduction certificate: singular boundary dynamic stiffness at ω = {w} rad/s"
                )));
            }
            let mut u = vec![ZERO; nb * nl];
            for i in 0..nb {
                for l in 0..nl {
                    u[i * nl + l] = (0..nb).map(|k| h[i * nb + k] * g[k * nl + l]).sum();
                }
            }
            per.push(Some((h, u)));
        }
        out.at.push(per);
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
    let (nb, nl) = (full.nb, full.nl);
    for (f, &w) in grid.iter().enumerate() {
        for (r, pf) in full.at[f].iter().enumerate() {
            let (Some((hf, uf)), Some((hr, ur))) = (pf, &reduced.at[f][r]) else {
                continue;
            };
            let (mut e, mut big, mut pointwise) = (0.0f64, 0.0f64, 0.0f64);
            for p in 0..nb {
                for q in 0..nb {
                    let d = (hr[p * nb + q] - hf[p * nb + q]).norm();
                    e = e.max(d);
                    big = big.max(hf[p * nb + q].norm());
                    let scale = (hf[p * nb + p].norm() * hf[q * nb + q].norm()).sqrt();
                    pointwise = pointwise.max(d / scale);
                }
            }
            cert.pointwise = cert.pointwise.max(nan_inf(pointwise));
            let e = nan_inf(e / big);
            if e > cert.receptance {
                cert.receptance = e;
                cert.worst_omega = w;
            }
            for l in 0..nl {
                let at = if l < n_harmonic_loads { omega } else { 0.0 };
                if w != at {
                    continue;
                }
                let top = (0..nb).map(|i| uf[i * nl + l].norm()).fold(0.0, f64::max);
                if top == 0.0 {
                    continue;
                }
                let diff = (0..nb)
                    .map(|i| (ur[i * nl + l] - uf[i * nl + l]).norm())
                    .fold(0.0, f64::max);
                cert.load = cert.load.max(nan_inf(diff / top));
            }
        }
    }
    cert.error = cert.receptance.max(cert.load);
    cert
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fault::{Functional, Regime};

    /// A contact on DOF 0 (`k_c = 400`) of two masses on a spring: `√((k₁ + k_c)/m₁)`; the
    /// off-diagonal and softening entries of a tangent do not count.
    #[test]
    fn contact_frequency_is_the_contact_dofs_rayleigh_quotient() {
        let (m1, m2, k1, kc) = (2.0, 3.0, 50.0, 400.0);
        let m = Mat::from_fn(2, 2, |i, j| [[m1, 0.0], [0.0, m2]][i][j]);
        let k = Mat::from_fn(2, 2, |i, j| [[k1, -k1], [-k1, k1]][i][j]);
        let closed = vec![vec![(0, 0, kc, 1.0), (0, 1, 7.0, 0.0), (1, 1, -9.0, 0.0)]];
        let w = contact_frequency(&m, &k, &closed);
        assert!((w - ((k1 + kc) / m1).sqrt()).abs() < 1e-12 * w, "{w}");
        assert_eq!(contact_frequency(&m, &k, &[]), 0.0);
    }

    /// Two masses on a spring, a law on the first: its ringing frequency with the second held is
    /// `√((k₁ + k_r)/m₁)` in the stiffest regime; a relative functional `u₀ − u₁` (weights ±1)
    /// gives `(wᵀKw + k_r (wᵀw)²)/wᵀMw = (4k₁ + 4k_r)/(m₁ + m₂)`.
    #[test]
    fn law_frequency_is_the_stiffest_regimes_rayleigh_quotient() {
        let (m1, m2, k1) = (2.0, 3.0, 50.0);
        let m = Mat::from_fn(2, 2, |i, j| [[m1, 0.0], [0.0, m2]][i][j]);
        let k = Mat::from_fn(2, 2, |i, j| [[k1, -k1], [-k1, k1]][i][j]);
        let regime = |k: f64| Regime { k, c: 1.0, f0: 0.0 };
        let law = |f: Functional| SwitchingLaw {
            name: "test".into(),
            functional: f,
            thresholds: vec![0.1],
            regimes: vec![regime(0.0), regime(400.0)],
        };
        let w = law_frequency(&m, &k, &[law(Functional::dof(0))]);
        assert!((w - ((k1 + 400.0) / m1).sqrt()).abs() < 1e-12, "{w}");
        let rel = Functional {
            terms: vec![(0, 1.0), (1, -1.0)],
        };
        let w = law_frequency(&m, &k, &[law(rel)]);
        assert!((w - ((4.0 * k1 + 4.0 * 400.0) / (m1 + m2)).sqrt()).abs() < 1e-12);
        assert_eq!(law_frequency(&m, &k, &[]), 0.0);
        // The band: the run's own samples, or twice the ringing over Ω, whichever is more.
        assert_eq!(band_samples_per_rev(10.0, 256, 100.0), 256);
        assert_eq!(band_samples_per_rev(10.0, 16, 100.0), 20);
        assert_eq!(band_samples_per_rev(10.0, 16, 0.0), 16);
    }
}
