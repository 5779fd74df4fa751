//! Damped modal analysis at one spin speed.
//!
//! The eigenvalues `λ = σ ± iω_d` of `A = [[0, I], [−M⁻¹K, −M⁻¹D(Ω)]]`, `D = C1 + C_b + ΩG`.
//! Reported per oscillating mode (ω_d > 0): damped natural frequency `ω_d/2π` (Hz), damping
//! ratio `ξ = −σ/|λ|`, logarithmic decrement `δ = −2πσ/ω_d`, whirl sense and the mode shape.
//! Overdamped (real) eigenvalues are counted but not listed as modes.

use crate::error::{Error, Result};
use crate::linalg;
use crate::model::{LinearSupport, Model, NodeDof};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use serde::Serialize;

/// Sense of whirl of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// With the spin (y → z).
    Forward,
    /// Against the spin.
    Backward,
}

/// One damped mode.
#[derive(Debug, Clone, Serialize)]
pub struct Mode {
    /// Damped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Undamped-equivalent natural frequency `|λ|/2π` (Hz).
    pub natural_frequency_hz: f64,
    pub damping_ratio: f64,
    pub log_decrement: f64,
    pub whirl: Whirl,
    /// Eigenvalue (1/s).
    #[serde(skip)]
    pub eigenvalue: c64,
    /// Complex displacement shape (length ndof), normalised to unit largest translation.
    #[serde(skip)]
    pub shape: Vec<c64>,
}

/// Result of a modal analysis.
#[derive(Debug, Clone, Serialize)]
pub struct Modal {
    pub speed_rpm: f64,
    pub modes: Vec<Mode>,
    /// Number of real (overdamped) eigenvalue pairs not listed (of a truncated analysis: those
    /// below its band).
    pub overdamped: usize,
    /// Number of complex pairs with ξ ≥ [`RESONANT_DAMPING_MAX`] not listed (analyses of the
    /// resonant modes only, see [`Extent`]).
    pub heavily_damped: usize,
}

/// Eigenvalues with `|Im λ| ≤ REAL_EIG_TOL·|λ|` (ξ > 0.9999995) are treated as real (overdamped). The βK part
/// of Rayleigh damping makes the high shaft modes overdamped; their slow roots cluster near
/// `−1/β`, and the computed cluster carries spurious imaginary parts far above ε|λ|.
const REAL_EIG_TOL: f64 = 1e-3;

/// Whirl sense of a displacement shape: forward when the shaft's sections turn y → z, i.e.
/// `w(φ, φ) < 0` for the whirl form `w` of `whirl_form` (`x ∝ Re(φ e^{iωt})`, ω > 0).
pub fn whirl_of(model: &Model, shape: &[c64]) -> Whirl {
    if whirl_form(model, shape, shape).re < 0.0 {
        Whirl::Forward
    } else {
        Whirl::Backward
    }
}

/// Every damped mode at spin `omega` (rad/s), supports in regime `sup`, sorted by frequency
/// (the full state matrix; see [`ModalBasis`] to reuse the basis over speeds or truncate it).
pub fn modal(model: &Model, omega: f64, sup: LinearSupport) -> Result<Modal> {
    ModalBasis::new(model, sup)?.modal(omega, Extent::All)
}

/// How much of the spectrum a modal analysis must deliver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Extent {
    /// Every mode of the model, heavily damped roots included (the full state matrix).
    All,
    /// The lowest `n` resonant modes (`ξ <` [`RESONANT_DAMPING_MAX`]), or all of them if the
    /// model has fewer.
    Lowest(usize),
    /// Every resonant mode with `|λ|` at most this (rad/s).
    Below(f64),
    /// Every complex mode, heavily damped ones included, with `|λ|` at most this (rad/s):
    /// what critical speeds are counted on ([`crate::linear::critical_speeds`]).
    ComplexBelow(f64),
}

/// Dropped coordinates lie at least this factor above every listed `|λ|`.
const BAND_SEPARATION: f64 = 3.0;

/// Largest estimated relative eigenvalue shift accepted from the dropped coordinates. The
/// first-order estimate was measured within a factor 5 of the true error on the seed rig
/// (tests/model/linear_truncation.rs), so listed eigenvalues are good to ~10⁻⁸.
const TRUNCATION_TOL: f64 = 1e-9;

/// Whether a listed mode's estimated eigenvalue shift `|δλ|` from the dropped coordinates
/// certifies the truncation for it: `|δλ| ≤ TRUNCATION_TOL |λ|` (`TRUNCATION_TOL` = 1e-9). Written
/// so that a NaN estimate (the 0/0 of a defective mode, whose left and right vectors are
/// orthogonal) fails the certificate: `NaN > x` alone is false and would pass it.
pub fn certifies(shift: f64, lambda_norm: f64) -> bool {
    !(shift.is_nan() || shift > TRUNCATION_TOL * lambda_norm)
}

/// Augmentation vectors whose static amplitude (relative to the retained motion) is below this
/// are not worth a coordinate.
const AUGMENT_TOL: f64 = 1e-12;

/// The model's matrices in one M-orthonormal coordinate system `u = Φ q` whose first
/// `retained` coordinates are kept; the scaled state space of [`linalg::ScaledStateSpace`] is
/// formed from them.
struct Coords {
    phi: Mat<f64>,
    /// State scaling `s_j = max(√(Φᵀ K_sym Φ)_jj, s_min)`.
    s: Vec<f64>,
    kt: Mat<f64>,
    ct: Mat<f64>,
    gt: Mat<f64>,
    retained: usize,
    /// Every `|λ|` below this is represented (∞ when nothing is dropped), rad/s.
    band: f64,
}

/// Linear modal analysis of a model with its supports in one regime, prepared once and run at
/// any spin speed: the undamped, non-rotating modes and the model's matrices projected on them,
/// optionally with a certified truncation that makes each speed ~20× cheaper.
///
/// **Full coordinates.** With the mass-normalised modes `Φ` of the symmetric part of `K`
/// (`ΦᵀMΦ = I`, `ΦᵀK_symΦ = Λ = diag(ω_j²)`, [`linalg::mass_normalised_modes`]) the damped
/// problem at spin Ω is `Q(λ) q = (λ² I + λ D̃ + K̃) q = 0`, `D̃ = C̃ + Ω G̃`, `C̃ = ΦᵀCΦ`,
/// `G̃ = ΦᵀGΦ`, `K̃ = ΦᵀKΦ`, solved as the scaled state matrix of [`linalg::ScaledStateSpace`].
///
/// **Truncation** ([`ModalBasis::truncated_to`]). The lowest `m` modes `r` are kept and
/// augmented with the static responses of the dropped modes `t` to the coupling forces of the
/// kept ones (modal truncation augmentation, Dickens & Wilson; Friswell et al., *Dynamics of
/// Rotating Machines*, 2010, §6.7):
///
/// ```text
/// Y = Λ_t⁻¹ [ω_m C̃_tr,  ω_m² G̃_tr,  K̃skew_tr],   Z = orthonormal range of Y (σ > 10⁻¹²)
/// ```
///
/// so that localised bearing and pedestal damping, which couple every mode, are represented
/// exactly in the static limit. Kept coordinates `[E_r, Z]` and their M-orthogonal complement
/// are each rotated to diagonalise `K_sym`, and the Galerkin problem on the kept ones has size
/// `2(m + rank Y)` instead of `2n`.
///
/// Each eigenpair `(λ, q_r)` of the truncated problem is certified by the second-order
/// (Schur-complement) estimate of the eigenvalue shift the dropped coordinates cause,
///
/// ```text
/// δλ ≈ q_rᴴ Q_rt Q_tt⁻¹ Q_tr q_r / q_rᴴ Q'_rr q_r,   Q' = 2λI + D̃,
/// ```
///
/// bounded with Cauchy–Schwarz and `Q_tt` replaced by its diagonal (the dropped coordinates lie
/// above `λ`, where `K̃_tt` dominates; Tisseur & Meerbergen, SIAM Review 43, 2001, §3 for the
/// Schur form). A truncated result is used only when every listed mode has
/// `|δλ| ≤ 10⁻¹⁰ |λ|` and lies a factor 3 below the dropped coordinates; otherwise the full
/// problem is solved. Mode shapes carry the first-order correction `q_t = −Q_tt⁻¹ Q_tr q_r`.
pub struct ModalBasis<'a> {
    model: &'a Model,
    sup: LinearSupport,
    full: Coords,
    reduced: Option<Coords>,
}

impl<'a> ModalBasis<'a> {
    /// The full basis of `model` with its supports in regime `sup`.
    pub fn new(model: &'a Model, sup: LinearSupport) -> Result<Self> {
        let (c, k) = model.try_linear_matrices(0.0, sup)?;
        Ok(ModalBasis {
            model,
            sup,
            full: full_coords(model, &c, &k)?,
            reduced: None,
        })
    }

    /// The full basis with a certified truncation sized for `extent` (see the type's doc).
    /// `Extent::Lowest(k)` keeps `2k + 8` modes; `Extent::Below(w)` the modes below `4.5 w`.
    pub fn truncated_for(model: &'a Model, sup: LinearSupport, extent: Extent) -> Result<Self> {
        let mut b = Self::new(model, sup)?;
        let n = b.full.retained;
        let m = match extent {
            Extent::All => n,
            Extent::Lowest(k) => 2 * k + 8,
            Extent::Below(w) | Extent::ComplexBelow(w) => {
                let cut = 1.5 * BAND_SEPARATION * w;
                b.full.s.iter().filter(|&&s| s <= cut).count() + 4
            }
        };
        b.truncated_to(m.max(8))?;
        Ok(b)
    }

    /// Keep the lowest `m` modes plus their augmentation (no truncation when `m ≥ n`, or when
    /// the augmented set would not be smaller than half the model).
    pub fn truncated_to(&mut self, m: usize) -> Result<()> {
        let n = self.full.retained;
        self.reduced = None;
        if m < n {
            let c = augmented(self.model, &self.full, m)?;
            if 5 * c.retained <= 3 * n {
                self.reduced = Some(c);
            }
        }
        Ok(())
    }

    /// Coordinates kept by the truncation (the DOF count without one).
    pub fn retained(&self) -> usize {
        self.reduced.as_ref().unwrap_or(&self.full).retained
    }

    /// Damped modes at spin `omega` (rad/s) covering `extent`, sorted by frequency. The
    /// truncated coordinates are used when their result is certified, the full ones otherwise.
    pub fn modal(&self, omega: f64, extent: Extent) -> Result<Modal> {
        if self.model.has_speed_dependent_bearings() {
            // Speed-dependent bearings: the full coordinates of the matrices at this speed.
            let (d, k) = self.model.try_linear_matrices(omega, self.sup)?;
            let c = &d - omega * &self.model.g;
            let at = full_coords(self.model, &c, &k)?;
            return Ok(solve(self.model, &at, omega, extent, false)?
                .expect("full coordinates hold every mode")
                .0);
        }
        if let (Some(c), false) = (&self.reduced, extent == Extent::All) {
            if let Some((modal, _)) = solve(self.model, c, omega, extent, true)? {
                return Ok(modal);
            }
        }
        Ok(solve(self.model, &self.full, omega, extent, false)?
            .expect("full coordinates hold every mode")
            .0)
    }

    /// The truncated coordinates' modes at `omega` with the estimated eigenvalue shift `|δλ|`
    /// (rad/s) of each, whatever the certificate says: what [`ModalBasis::modal`] decides
    /// on, for checking the estimate against the full model. `None` without a truncation or
    /// when its band cannot hold `extent`.
    pub fn truncated_with_estimates(
        &self,
        omega: f64,
        extent: Extent,
    ) -> Result<Option<(Modal, Vec<f64>)>> {
        match &self.reduced {
            Some(c) => solve(self.model, c, omega, extent, false),
            None => Ok(None),
        }
    }
}

/// The full (mass-normalised, undamped) coordinates of damping `c` (without gyroscopics) and
/// stiffness `k`.
fn full_coords(model: &Model, c: &Mat<f64>, k: &Mat<f64>) -> Result<Coords> {
    let (phi, lam) = linalg::mass_normalised_modes(&model.m, k)?;
    let s = linalg::state_scaling(&lam);
    let kt = phi.transpose() * k * &phi;
    let ct = phi.transpose() * c * &phi;
    let gt = phi.transpose() * &model.g * &phi;
    if !linalg::all_finite(&kt) || !linalg::all_finite(&ct) || !linalg::all_finite(&gt) {
        return Err(Error::numerical("non-finite projected matrices"));
    }
    let n = lam.len();
    let full = Coords {
        phi,
        s,
        kt,
        ct,
        gt,
        retained: n,
        band: f64::INFINITY,
    };
    Ok(full)
}

/// The truncated, augmented coordinates of `full` keeping its lowest `m` modes.
fn augmented(model: &Model, full: &Coords, m: usize) -> Result<Coords> {
    let n = full.retained;
    let nt = n - m;
    let lam = |j: usize| full.s[j] * full.s[j];
    let w_m = full.s[m - 1].max(1.0);
    let k = &model.k;
    let skew = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] - k[(j, i)]));
    let kskew = if skew.norm_max() > 0.0 {
        full.phi.transpose() * skew * &full.phi
    } else {
        Mat::zeros(n, n)
    };
    let blocks = [(&full.ct, w_m), (&full.gt, w_m * w_m), (&kskew, 1.0)];
    let y = Mat::<f64>::from_fn(nt, 3 * m, |i, j| {
        let (mat, scale) = blocks[j / m];
        scale * mat[(m + i, j % m)] / lam(m + i)
    });
    // The full SVD's left vectors: the range of Y, then its complement in the dropped space.
    let svd = y
        .svd()
        .map_err(|e| Error::numerical(format!("SVD of the augmentation failed: {e:?}")))?;
    let p = (0..nt.min(3 * m))
        .take_while(|&i| svd.S()[i] > AUGMENT_TOL)
        .count();
    let (z, zc) = (svd.U().subcols(0, p), svd.U().subcols(p, nt - p));
    // Rotate each part to diagonalise Λ_t: Zᵀ Λ_t Z and Z_cᵀ Λ_t Z_c.
    let lt = |a: faer::MatRef<f64>| {
        let la = Mat::<f64>::from_fn(nt, a.ncols(), |i, j| lam(m + i) * a[(i, j)]);
        a.transpose() * la
    };
    let (ez, vz) = sym_eigen(&lt(z))?;
    let (ec, vc) = sym_eigen(&lt(zc))?;
    let mut u = Mat::<f64>::zeros(nt, nt);
    u.as_mut().subcols_mut(0, p).copy_from(z * vz);
    u.as_mut().subcols_mut(p, nt - p).copy_from(zc * vc);
    // The new coordinates are blockdiag(I_m, U) of the old ones.
    let rot = |x: &Mat<f64>| {
        let mut out = x.clone();
        let xt_r = u.transpose() * x.as_ref().submatrix(m, 0, nt, m);
        let xr_t = x.as_ref().submatrix(0, m, m, nt) * &u;
        let xtt = u.transpose() * x.as_ref().submatrix(m, m, nt, nt) * &u;
        out.as_mut().submatrix_mut(m, 0, nt, m).copy_from(xt_r);
        out.as_mut().submatrix_mut(0, m, m, nt).copy_from(xr_t);
        out.as_mut().submatrix_mut(m, m, nt, nt).copy_from(xtt);
        out
    };
    let mut phi = full.phi.clone();
    phi.as_mut()
        .subcols_mut(m, nt)
        .copy_from(full.phi.as_ref().subcols(m, nt) * &u);
    let s_min = 1e-6 * full.s[n - 1];
    let s = (0..m)
        .map(|j| full.s[j])
        .chain(ez.iter().chain(&ec).map(|&l| l.max(0.0).sqrt().max(s_min)))
        .collect();
    Ok(Coords {
        phi,
        s,
        kt: rot(&full.kt),
        ct: rot(&full.ct),
        gt: rot(&full.gt),
        retained: m + p,
        band: ec
            .first()
            .map_or(f64::INFINITY, |&l| l.max(0.0).sqrt() / BAND_SEPARATION),
    })
}

/// Eigenvalues (ascending) and vectors of a symmetric matrix.
fn sym_eigen(a: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    let e = a
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| Error::numerical(format!("symmetric eigenproblem failed: {e:?}")))?;
    Ok(((0..a.nrows()).map(|i| e.S()[i]).collect(), e.U().to_owned()))
}

/// The eigenvalues of one set of coordinates, sorted and chosen for an [`Extent`].
struct Chosen {
    /// `(column of the eigenvector, λ)` of the modes to list, by ascending frequency.
    list: Vec<(usize, c64)>,
    overdamped: usize,
    heavily_damped: usize,
}

/// Choose what `extent` asks for from the eigenvalues `vals` of coordinates with band `band`
/// (rad/s): everything for [`Extent::All`]; otherwise the resonant modes
/// (ξ < [`RESONANT_DAMPING_MAX`]) — the lowest `k`, or those with `|λ| ≤ w` — with the other
/// complex roots counted as heavily damped. `None` when the band cannot hold them.
fn choose(vals: &[c64], band: f64, extent: Extent) -> Option<Chosen> {
    let mut overdamped = 0;
    let mut list = Vec::new();
    for (j, &lam) in vals.iter().enumerate() {
        if lam.norm() > band {
            continue;
        }
        if lam.im.abs() <= REAL_EIG_TOL * lam.norm() {
            overdamped += 1;
        } else if lam.im > 0.0 {
            list.push((j, lam));
        }
    }
    list.sort_by(|a, b| a.1.im.total_cmp(&b.1.im));
    let before = list.len();
    if !matches!(extent, Extent::All | Extent::ComplexBelow(_)) {
        list.retain(|(_, lam)| -lam.re / lam.norm() < RESONANT_DAMPING_MAX);
    }
    let heavily_damped = before - list.len();
    match extent {
        Extent::All => {}
        Extent::Lowest(k) if list.len() >= k => list.truncate(k),
        // Fewer resonant modes than asked for: all of them, when nothing was dropped.
        Extent::Lowest(_) if band.is_finite() => return None,
        Extent::Lowest(_) => {}
        Extent::Below(w) | Extent::ComplexBelow(w) if w <= band => {
            list.retain(|(_, lam)| lam.norm() <= w)
        }
        Extent::Below(_) | Extent::ComplexBelow(_) => return None,
    }
    Some(Chosen {
        list,
        overdamped: overdamped / 2,
        heavily_damped,
    })
}

/// Modal analysis at spin `omega` in the retained coordinates of `c`. `None` when the
/// coordinates are truncated and cannot certify what `extent` asks for.
/// With `certify`, `None` also when a listed mode's estimated shift exceeds
/// [`TRUNCATION_TOL`]; the estimated shifts `|δλ|` of the listed modes come with the modes (empty
/// in full coordinates).
fn solve(
    model: &Model,
    c: &Coords,
    omega: f64,
    extent: Extent,
    certify: bool,
) -> Result<Option<(Modal, Vec<f64>)>> {
    let m = c.retained;
    let s = &c.s[..m];
    let dt = Mat::<f64>::from_fn(m, m, |i, j| c.ct[(i, j)] + omega * c.gt[(i, j)]);
    let a = linalg::scaled_state_matrix(s, &c.kt, &dt)?;
    let (vals, vecs) = linalg::eigen(&a)?;
    let Some(chosen) = choose(&vals, c.band, extent) else {
        return Ok(None);
    };
    let cols: Vec<usize> = chosen.list.iter().map(|&(j, _)| j).collect();
    let left = left_eigenvectors(c, &vecs, &cols)?;
    let mut modes = Vec::with_capacity(cols.len());
    let mut shifts = Vec::new();
    for (k, &(j, lam)) in chosen.list.iter().enumerate() {
        let q: Vec<c64> = (0..m).map(|i| vecs[(i, j)] / s[i]).collect();
        let qt = match &left {
            Some(y) => {
                let p: Vec<c64> = (0..m).map(|i| y[(m + i, k)]).collect();
                let (shift, qt) = dropped_coordinates(c, omega, lam, &q, &p)?;
                if certify && !certifies(shift, lam.norm()) {
                    return Ok(None);
                }
                shifts.push(shift);
                qt
            }
            None => vec![],
        };
        modes.push(mode(model, c, lam, &q, &qt));
    }
    split_degenerate_pairs(model, &mut modes);
    Ok(Some((
        Modal {
            speed_rpm: omega * 30.0 / std::f64::consts::PI,
            modes,
            overdamped: chosen.overdamped,
            heavily_damped: chosen.heavily_damped,
        },
        shifts,
    )))
}

/// Left eigenvectors `y_j` (`y_jᴴ A = λ_j y_jᴴ`, rows of `V⁻¹`) of the state matrix for the
/// eigenvector columns `cols` of `vecs`, when coordinates were dropped (`None` otherwise).
/// For `A = [[0, S], [−K̃S⁻¹, −D̃]]` the lower half `p = y₂` is the left eigenvector of
/// `Q(λ)`: `pᴴ(λ²I + λD̃ + K̃) = 0`.
fn left_eigenvectors(c: &Coords, vecs: &Mat<c64>, cols: &[usize]) -> Result<Option<Mat<c64>>> {
    if c.retained == c.kt.nrows() || cols.is_empty() {
        return Ok(None);
    }
    let e = Mat::<c64>::from_fn(vecs.nrows(), cols.len(), |i, k| {
        c64::new(f64::from(i == cols[k]), 0.0)
    });
    let y = vecs.partial_piv_lu().solve_adjoint(&e);
    if !all_finite_c(&y) {
        return Err(Error::numerical("defective truncated eigenproblem"));
    }
    Ok(Some(y))
}

fn all_finite_c(a: &Mat<c64>) -> bool {
    a.col_iter()
        .all(|col| col.iter().all(|v| v.re.is_finite() && v.im.is_finite()))
}

/// The dropped coordinates' first-order amplitudes `q_t = −Q_tt⁻¹ Q_tr q` for the eigenvalue
/// `λ` (right and left vectors `q`, `p` in the retained coordinates of `c`), and the
/// eigenvalue shift `|δλ| = |pᴴ Q_rt Q_tt⁻¹ Q_tr q| / |pᴴ Q'_rr q|` they cause (see
/// [`ModalBasis`]).
fn dropped_coordinates(
    c: &Coords,
    omega: f64,
    lam: c64,
    q: &[c64],
    p: &[c64],
) -> Result<(f64, Vec<c64>)> {
    let (n, m) = (c.kt.nrows(), q.len());
    let d = |i: usize, j: usize| c.ct[(i, j)] + omega * c.gt[(i, j)];
    let qq = |i: usize, j: usize| lam * d(i, j) + c.kt[(i, j)];
    let nt = n - m;
    let qtt = Mat::<c64>::from_fn(nt, nt, |a, b| {
        qq(m + a, m + b)
            + if a == b {
                lam * lam
            } else {
                c64::new(0.0, 0.0)
            }
    });
    let v = Mat::<c64>::from_fn(nt, 1, |t, _| {
        (0..m).map(|i| qq(m + t, i) * q[i]).sum::<c64>()
    });
    let w = qtt.partial_piv_lu().solve(&v);
    if !all_finite_c(&w) {
        return Err(Error::numerical("singular dropped-coordinate block"));
    }
    let mut num = c64::new(0.0, 0.0);
    for t in 0..nt {
        let u: c64 = (0..m).map(|i| p[i].conj() * qq(i, m + t)).sum();
        num += u * w[(t, 0)];
    }
    let mut den = c64::new(0.0, 0.0);
    for i in 0..m {
        let r: c64 = 2.0 * lam * q[i] + (0..m).map(|j| d(i, j) * q[j]).sum::<c64>();
        den += p[i].conj() * r;
    }
    Ok((
        num.norm() / den.norm(),
        (0..nt).map(|t| -w[(t, 0)]).collect(),
    ))
}

/// A mode from its coordinates `q_r` (retained) and `q_t` (correction) in `c`.
fn mode(model: &Model, c: &Coords, lam: c64, q: &[c64], qt: &[c64]) -> Mode {
    let mut shape = vec![c64::new(0.0, 0.0); model.ndof];
    for (j, qj) in q.iter().chain(qt).enumerate() {
        for (i, u) in shape.iter_mut().enumerate() {
            *u += c.phi[(i, j)] * qj;
        }
    }
    normalise(model, &mut shape);
    let wn = lam.norm();
    Mode {
        frequency_hz: lam.im / (2.0 * std::f64::consts::PI),
        natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
        damping_ratio: -lam.re / wn,
        log_decrement: -2.0 * std::f64::consts::PI * lam.re / lam.im,
        whirl: whirl_of(model, &shape),
        eigenvalue: lam,
        shape,
    }
}

/// Modes damped beyond this ratio are not resonances: they are counted in modal results but
/// left out of critical speeds and Campbell diagrams. (API 617 calls a peak critically damped
/// below AF = 2.5, i.e. ξ ≳ 0.2; the heavily damped roots that gyroscopic coupling turns complex
/// at high speed have ξ ≈ 1.)
pub const RESONANT_DAMPING_MAX: f64 = 0.5;

impl Modal {
    /// The modes with `ξ < RESONANT_DAMPING_MAX`.
    pub fn resonant(&self) -> impl Iterator<Item = &Mode> {
        self.modes
            .iter()
            .filter(|m| m.damping_ratio < RESONANT_DAMPING_MAX)
    }
}

/// Forward-whirl damped frequencies (rad/s) and damping ratios of every complex mode below
/// `2Ω` at spin `omega` (heavily damped ones included), ascending in frequency: the kernel of
/// critical-speed computations. A mode's damping ratio crossing
/// [`RESONANT_DAMPING_MAX`] is not a crossing of 1X, so the count of forward modes below 1X
/// does not filter on it.
pub fn forward_modes(basis: &ModalBasis, omega: f64) -> Result<Vec<(f64, f64)>> {
    Ok(basis
        .modal(omega, Extent::ComplexBelow(2.0 * omega))?
        .modes
        .iter()
        .filter(|m| m.whirl == Whirl::Forward)
        .map(|m| (m.eigenvalue.im, m.damping_ratio))
        .collect())
}

/// Forward-whirl damped frequencies (rad/s) of [`forward_modes`].
pub fn forward_frequencies(basis: &ModalBasis, omega: f64) -> Result<Vec<f64>> {
    Ok(forward_modes(basis, omega)?
        .into_iter()
        .map(|m| m.0)
        .collect())
}

/// Ellipticity of a mode shape, `κ = |w(φ, φ)| / N` with the whirl form `w` of
/// [`whirl_of`] and `N = ½ Σ (|φ_y|² + |φ_z|²) + ½ ℓ² Σ (|φ_y'|² + |φ_z'|²)`, the same
/// weights: 1 for circular whirl, 0 for a planar mode (the shaft moving in one plane, as on a
/// pedestal that moves vertically only), since `|Im(ā b)| ≤ (|a|² + |b|²)/2` at every node.
pub fn ellipticity(model: &Model, shape: &[c64]) -> f64 {
    let len = model.node_x.last().unwrap_or(&0.0) - model.node_x.first().unwrap_or(&0.0);
    let l2 = (len / std::f64::consts::PI).powi(2);
    let mut n = 0.0;
    for node in 1..=model.n_nodes() {
        for (d, wgt) in [
            (NodeDof::Y, 1.0),
            (NodeDof::Z, 1.0),
            (NodeDof::ThetaY, l2),
            (NodeDof::ThetaZ, l2),
        ] {
            n += 0.5 * wgt * shape[model.dof(node, d)].norm_sqr();
        }
    }
    if n > 0.0 {
        (whirl_form(model, shape, shape).re.abs() / n).min(1.0)
    } else {
        0.0
    }
}

/// Relative eigenvalue distance below which two modes are one degenerate pair.
const DEGENERATE_TOL: f64 = 1e-8;

/// The whirl form (Hermitian), summed over the nodes on the translations `(y, z)` and on the
/// slopes `(y', z') = (θz, −θy)` weighted by `ℓ²`, `ℓ = L/π` for a shaft of length `L`:
///
/// ```text
/// w(p, q) = Σ [conj(p_y) q_z − conj(p_z) q_y] / 2i + ℓ² Σ [conj(p_y') q_z' − conj(p_z') q_y'] / 2i
/// ```
///
/// `w(φ, φ) = Σ Im(conj(φ_y) φ_z) + ℓ² Σ Im(conj(φ_y') φ_z')` is negative for forward whirl.
/// The slopes carry the whirl of tilt modes, whose translations are round-off.
fn whirl_form(model: &Model, p: &[c64], q: &[c64]) -> c64 {
    let len = model.node_x.last().unwrap_or(&0.0) - model.node_x.first().unwrap_or(&0.0);
    let l2 = (len / std::f64::consts::PI).powi(2);
    let mut s = c64::new(0.0, 0.0);
    for node in 1..=model.n_nodes() {
        let (iy, iz) = (model.dof(node, NodeDof::Y), model.dof(node, NodeDof::Z));
        let (ity, itz) = (
            model.dof(node, NodeDof::ThetaY),
            model.dof(node, NodeDof::ThetaZ),
        );
        s += p[iy].conj() * q[iz] - p[iz].conj() * q[iy];
        // y' = θz, z' = −θy.
        s += (p[itz].conj() * (-q[ity]) - (-p[ity]).conj() * q[itz]) * l2;
    }
    s * c64::new(0.0, -0.5)
}

/// An isotropic rotor at rest has degenerate pairs whose eigenvectors are an arbitrary basis
/// of the pair's plane (often two planar modes). Rotate each pair to its pure forward and pure
/// backward circular combinations (the eigenvectors of the whirl form restricted to the pair),
/// so that whirl counts and critical speeds are well defined.
fn split_degenerate_pairs(model: &Model, modes: &mut [Mode]) {
    let mut i = 0;
    while i + 1 < modes.len() {
        let (l1, l2) = (modes[i].eigenvalue, modes[i + 1].eigenvalue);
        let gap = (l1 - l2).norm();
        if gap.is_nan() || gap > DEGENERATE_TOL * l1.norm() {
            i += 1;
            continue;
        }
        let (a, b) = (modes[i].shape.clone(), modes[i + 1].shape.clone());
        let p = whirl_form(model, &a, &a).re;
        let r = whirl_form(model, &b, &b).re;
        let q = whirl_form(model, &a, &b);
        let disc = (0.25 * (p - r) * (p - r) + q.norm_sqr()).sqrt();
        for (k, mu) in [0.5 * (p + r) - disc, 0.5 * (p + r) + disc]
            .into_iter()
            .enumerate()
        {
            // Eigenvector of [[p, q], [q̄, r]] for μ.
            let (c1, c2) = if q.norm() > 0.0 {
                (q, c64::new(mu - p, 0.0))
            } else if (mu - p).abs() <= (mu - r).abs() {
                (c64::new(1.0, 0.0), c64::new(0.0, 0.0))
            } else {
                (c64::new(0.0, 0.0), c64::new(1.0, 0.0))
            };
            let mut shape: Vec<c64> = a.iter().zip(&b).map(|(x, y)| c1 * x + c2 * y).collect();
            normalise(model, &mut shape);
            modes[i + k].whirl = whirl_of(model, &shape);
            modes[i + k].shape = shape;
        }
        i += 2;
    }
}

/// Scale a shape so that its largest translational component is 1 (real, positive).
fn normalise(model: &Model, shape: &mut [c64]) {
    let mut best = c64::new(0.0, 0.0);
    for node in 1..=model.n_nodes() {
        for d in [NodeDof::Y, NodeDof::Z] {
            let v = shape[model.dof(node, d)];
            if v.norm() > best.norm() {
                best = v;
            }
        }
    }
    if best.norm() > 0.0 {
        let inv = best.inv();
        for v in shape.iter_mut() {
            *v *= inv;
        }
    }
}
