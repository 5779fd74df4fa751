//! Certified reduced-order models of a [`PiecewiseSystem`] (Craig–Bampton).
//!
//! The DOFs every switching law reads and the recorded DOFs form the *boundary*; they stay
//! physical coordinates of the reduced model. The rest of the structure is represented by the
//! static constraint modes of the boundary, the lowest `m` fixed-interface modes and the static
//! interior responses to the loads ([`basis`]):
//!
//! ```text
//! u = T q,   M̃ = TᵀMT,  D̃ = TᵀDT,  K̃ = TᵀKT,  f̃ = Tᵀf,   s_l = w_lᵀu = w̃_lᵀq
//! ```
//!
//! A law's functional maps to the same boundary coordinate, so every regime of every law is
//! represented by the one basis, and every engine (exact propagator with its saltation, tangent
//! dynamics and shooting; the implicit and Newmark integrators) runs the reduced
//! [`PiecewiseSystem`] unchanged.
//!
//! **The certificate** ([`certificate`]), computed before the run: the largest scaled error of
//! the reduced boundary receptances against the full ones, over every regime combination and
//! every harmonic and half-harmonic `kΩ/2` up to the run's Nyquist frequency
//! (`samples_per_rev/2 · Ω`), and the relative error of the boundary response to the system's
//! harmonic load at `Ω` and its constant load, in every regime. `ReduceChoice::Auto` takes the
//! smallest `m` whose certificate is below the tolerance and the full model when none is
//! (the search stops where the reduced model would no longer be smaller than half the full one);
//! `ReduceChoice::Modes(m)` forces `m` and reports its certificate.
//!
//! Source: R. R. Craig & M. C. C. Bampton, *AIAA Journal* 6(7):1313–1319, 1968.

pub mod basis;
pub mod certificate;

pub use basis::CbBasis;
pub use certificate::{BoundaryStiffness, Certificate};

use crate::error::{Error, Result};
use crate::fault::{Functional, SwitchingLaw};
use crate::solve::{Initial, PiecewiseSystem};
use certificate::{certify, frequency_grid, responses, RegimeLoad, Responses};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use serde::Serialize;

/// Residual-flexibility blocks in the basis (see [`basis`]).
pub const KRYLOV_BLOCKS: usize = 2;

/// Default tolerance of `ReduceChoice::Auto`.
pub const DEFAULT_TOL: f64 = 1e-6;

/// Which model a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReduceChoice {
    /// The smallest certified reduced model, the full one when none is certified. Default.
    #[default]
    Auto,
    /// The full model.
    Off,
    /// A reduced model with this many fixed-interface modes, whatever its certificate.
    Modes(usize),
}

impl std::str::FromStr for ReduceChoice {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "auto" => Ok(ReduceChoice::Auto),
            "off" | "full" => Ok(ReduceChoice::Off),
            n => n.parse::<usize>().map(ReduceChoice::Modes).map_err(|_| {
                format!("--reduce {n:?}: expected auto, off or a number of interior modes")
            }),
        }
    }
}

impl std::fmt::Display for ReduceChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReduceChoice::Auto => write!(f, "auto"),
            ReduceChoice::Off => write!(f, "off"),
            ReduceChoice::Modes(m) => write!(f, "{m}"),
        }
    }
}

/// The choice and the tolerance of `Auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReduceOptions {
    pub choice: ReduceChoice,
    /// Certificate below which `Auto` reduces (default [`DEFAULT_TOL`]).
    pub tol: f64,
}

impl Default for ReduceOptions {
    fn default() -> Self {
        ReduceOptions {
            choice: ReduceChoice::Auto,
            tol: DEFAULT_TOL,
        }
    }
}

/// `"full"` or `"reduced"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Full,
    Reduced,
}

/// Which model ran (the `"model"` object of the JSON).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ModelInfo {
    pub kind: ModelKind,
    /// Displacement coordinates of the model that ran.
    pub coordinates: usize,
    /// The certificate of the reduced model (0 for the full model).
    pub certified_error: f64,
    /// Fixed-interface modes kept (reduced models).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub interior_modes: Option<usize>,
    /// Why `auto` ran the full model.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reason: Option<String>,
}

impl ModelInfo {
    /// The full model of `n` DOFs.
    pub fn full(n: usize, reason: Option<String>) -> Self {
        ModelInfo {
            kind: ModelKind::Full,
            coordinates: n,
            certified_error: 0.0,
            interior_modes: None,
            reason,
        }
    }

    /// One line for text summaries.
    pub fn describe(&self) -> String {
        match self.kind {
            ModelKind::Full => match &self.reason {
                Some(r) => format!("full model ({} DOF): {r}", self.coordinates),
                None => format!("full model ({} DOF)", self.coordinates),
            },
            ModelKind::Reduced => format!(
                "reduced model ({} coordinates, {} interior modes), certified error {:.1e}",
                self.coordinates,
                self.interior_modes.unwrap_or(0),
                self.certified_error
            ),
        }
    }
}

/// A reduced system with its map back to the physical DOFs.
#[derive(Debug, Clone)]
pub struct ReducedSystem {
    /// The reduced system; its first `boundary.len()` coordinates are the boundary DOFs.
    pub system: PiecewiseSystem,
    /// `u = T q` (n × r).
    pub t: Mat<f64>,
    /// Physical DOF of each boundary coordinate (ascending).
    pub boundary: Vec<usize>,
    /// Fixed-interface modes kept.
    pub modes: usize,
    pub certificate: Certificate,
    /// `(TᵀMT)⁻¹TᵀM` (r × n), the M-orthogonal projection onto the basis.
    projector: Mat<f64>,
}

impl ReducedSystem {
    /// The reduced coordinate of a physical boundary DOF.
    pub fn coordinate(&self, dof: usize) -> Option<usize> {
        self.boundary.binary_search(&dof).ok()
    }

    /// Physical displacements (or velocities) `T q` of reduced ones.
    pub fn expand(&self, q: &[f64]) -> Vec<f64> {
        let t = &self.t;
        (0..t.nrows())
            .map(|i| (0..t.ncols()).map(|j| t[(i, j)] * q[j]).sum())
            .collect()
    }

    /// The reduced coordinates of physical `u`: the M-orthogonal projection onto the basis
    /// (exact for `u` in its span).
    pub fn project(&self, u: &[f64]) -> Vec<f64> {
        let p = &self.projector;
        (0..p.nrows())
            .map(|i| (0..p.ncols()).map(|j| p[(i, j)] * u[j]).sum())
            .collect()
    }

    /// An initial condition of the full system as one of the reduced system.
    pub fn initial(&self, initial: &Initial) -> Initial {
        match initial {
            Initial::Given { u, v } => Initial::Given {
                u: self.project(u),
                v: self.project(v),
            },
            other => other.clone(),
        }
    }

    /// What ran, for reports.
    pub fn info(&self) -> ModelInfo {
        ModelInfo {
            kind: ModelKind::Reduced,
            coordinates: self.system.n(),
            certified_error: self.certificate.error,
            interior_modes: Some(self.modes),
            reason: None,
        }
    }
}

/// The reduction of one system for one run: interior modal data and the full model's side of
/// the certificate, computed once; [`Reducer::reduce`] builds and certifies one mode count.
#[derive(Debug)]
pub struct Reducer<'a> {
    sys: &'a PiecewiseSystem,
    pub basis: CbBasis,
    grid: Vec<f64>,
    regimes: RegimeLoad,
    full: Responses,
    n_harmonic_loads: usize,
}

impl<'a> Reducer<'a> {
    /// Boundary: every DOF of a law of `sys` and `record`; the certificate's grid resolves
    /// `samples_per_rev` samples per revolution of `sys.omega`.
    pub fn new(sys: &'a PiecewiseSystem, record: &[usize], samples_per_rev: usize) -> Result<Self> {
        let mut boundary: Vec<usize> = sys
            .laws
            .iter()
            .flat_map(|l| l.functional.terms.iter().map(|&(i, _)| i))
            .chain(record.iter().copied())
            .collect();
        boundary.sort_unstable();
        boundary.dedup();
        let (loads, n_harmonic_loads) = loads_of(sys);
        let real_loads: Vec<Vec<f64>> = loads
            .iter()
            .flat_map(|f| {
                [
                    f.iter().map(|z| z.re).collect::<Vec<f64>>(),
                    f.iter().map(|z| z.im).collect(),
                ]
            })
            .collect();
        let basis = CbBasis::new(&sys.m, &sys.k, &boundary, &real_loads, KRYLOV_BLOCKS)?;
        let regimes = regime_loads(sys, &basis.boundary);
        let grid = frequency_grid(sys.omega, samples_per_rev.max(2));
        let full_bs = BoundaryStiffness::new(&sys.m, &sys.d, &sys.k, &basis.boundary, &loads)?;
        let full = responses(&full_bs, &regimes, &grid)?;
        Ok(Reducer {
            sys,
            basis,
            grid,
            regimes,
            full,
            n_harmonic_loads,
        })
    }

    /// The reduced system with `modes` fixed-interface modes, certified.
    pub fn reduce(&self, modes: usize) -> Result<ReducedSystem> {
        let sys = self.sys;
        let t = self.basis.transformation(modes);
        let nb = self.basis.boundary.len();
        let proj = |a: &Mat<f64>| t.transpose() * a * &t;
        let mut m = proj(&sys.m);
        let r = m.nrows();
        // Round-off asymmetry would upset the Cholesky factor of the mass matrix.
        for i in 0..r {
            for j in 0..i {
                let s = 0.5 * (m[(i, j)] + m[(j, i)]);
                m[(i, j)] = s;
                m[(j, i)] = s;
            }
        }
        let proj_vec = |f: &[f64]| -> Vec<f64> {
            (0..r)
                .map(|j| (0..sys.n()).map(|i| t[(i, j)] * f[i]).sum())
                .collect()
        };
        let re: Vec<f64> = sys.f_harmonic.iter().map(|z| z.re).collect();
        let im: Vec<f64> = sys.f_harmonic.iter().map(|z| z.im).collect();
        let (fr, fi) = (proj_vec(&re), proj_vec(&im));
        let laws = sys
            .laws
            .iter()
            .map(|l| SwitchingLaw {
                functional: Functional {
                    terms: l
                        .functional
                        .terms
                        .iter()
                        .map(|&(i, c)| (self.basis.boundary.binary_search(&i).unwrap(), c))
                        .collect(),
                },
                ..l.clone()
            })
            .collect();
        let system = PiecewiseSystem {
            d: proj(&sys.d),
            k: proj(&sys.k),
            m,
            laws,
            omega: sys.omega,
            f_harmonic: fr.iter().zip(&fi).map(|(&a, &b)| c64::new(a, b)).collect(),
            f_const: proj_vec(&sys.f_const),
        };
        let (loads, _) = loads_of(&system);
        let bidx: Vec<usize> = (0..nb).collect();
        let red_bs = BoundaryStiffness::new(&system.m, &system.d, &system.k, &bidx, &loads)?;
        let red = responses(&red_bs, &self.regimes, &self.grid)?;
        let certificate = certify(
            &self.full,
            &red,
            &self.grid,
            sys.omega,
            self.n_harmonic_loads,
        );
        let mt = sys.m.as_ref() * &t;
        let projector = system.m.partial_piv_lu().solve(mt.transpose().to_owned());
        Ok(ReducedSystem {
            system,
            t,
            boundary: self.basis.boundary.clone(),
            modes: modes.min(self.basis.n_interior()),
            certificate,
            projector,
        })
    }

    /// The smallest certified reduction under `tol`, searching mode counts while the reduced
    /// model has at most half the full model's coordinates: `Ok(None)` when none is certified,
    /// with the best certificate seen.
    pub fn smallest_certified(&self, tol: f64) -> Result<(Option<ReducedSystem>, Option<f64>)> {
        let n = self.sys.n();
        let nb = self.basis.boundary.len();
        let ni = self.basis.n_interior();
        let mut best: Option<f64> = None;
        let mut last_fail = 0usize;
        let mut m = 2usize;
        while m <= ni && nb + m <= n / 2 {
            let red = self.reduce(m)?;
            let e = red.certificate.error;
            best = Some(best.map_or(e, |b: f64| b.min(e)));
            if e <= tol {
                // Bisect down between the last failing count and this one.
                let (mut lo, mut hi, mut keep) = (last_fail, m, red);
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    let r = self.reduce(mid)?;
                    if r.certificate.error <= tol {
                        hi = mid;
                        keep = r;
                    } else {
                        lo = mid;
                    }
                }
                return Ok((Some(keep), best));
            }
            last_fail = m;
            m = (m * 3).div_ceil(2).max(m + 2);
        }
        Ok((None, best))
    }
}

/// The loads of a system as complex vectors: the harmonic load (when non-zero) first, then the
/// constant load (when non-zero); with the number of harmonic ones.
fn loads_of(sys: &PiecewiseSystem) -> (Vec<Vec<c64>>, usize) {
    let mut loads = Vec::new();
    let mut nh = 0;
    if sys.f_harmonic.iter().any(|z| z.norm() > 0.0) {
        loads.push(sys.f_harmonic.clone());
        nh = 1;
    }
    if sys.f_const.iter().any(|&f| f != 0.0) {
        loads.push(sys.f_const.iter().map(|&f| c64::new(f, 0.0)).collect());
    }
    (loads, nh)
}

/// Per regime combination, the laws' additions to the boundary dynamic stiffness.
fn regime_loads(sys: &PiecewiseSystem, boundary: &[usize]) -> RegimeLoad {
    sys.regime_combinations()
        .iter()
        .map(|combo| {
            let mut out = Vec::new();
            for (law, &r) in sys.laws.iter().zip(combo) {
                let reg = law.regimes[r];
                for &(i, wi) in &law.functional.terms {
                    for &(j, wj) in &law.functional.terms {
                        let (p, q) = (
                            boundary.binary_search(&i).unwrap(),
                            boundary.binary_search(&j).unwrap(),
                        );
                        out.push((p, q, reg.k * wi * wj, reg.c * wi * wj));
                    }
                }
            }
            out
        })
        .collect()
}

/// The model a run uses under `opts`: the reduced system (with its report) or `None` for the
/// full one, and what ran. `record` are the DOFs the run records; `samples_per_rev` its
/// resolution. A reduction that cannot be built (a singular interior) falls back to the full
/// model under `Auto` and is an error under `Modes`.
pub fn choose(
    sys: &PiecewiseSystem,
    record: &[usize],
    samples_per_rev: usize,
    opts: &ReduceOptions,
) -> Result<(Option<ReducedSystem>, ModelInfo)> {
    let n = sys.n();
    match opts.choice {
        ReduceChoice::Off => Ok((None, ModelInfo::full(n, None))),
        ReduceChoice::Modes(m) => {
            let red = Reducer::new(sys, record, samples_per_rev)?;
            let ni = red.basis.n_interior();
            if m > ni {
                return Err(Error::input(format!(
                    "--reduce {m}: the model has only {ni} interior DOFs (at most {ni} modes)"
                )));
            }
            let r = red.reduce(m)?;
            let info = r.info();
            Ok((Some(r), info))
        }
        ReduceChoice::Auto => {
            if opts.tol.is_nan() || opts.tol <= 0.0 {
                return Err(Error::input(format!(
                    "--reduce-tol {}: must be positive",
                    opts.tol
                )));
            }
            let red = match Reducer::new(sys, record, samples_per_rev) {
                Ok(r) => r,
                Err(Error::Numerical(why)) => return Ok((None, ModelInfo::full(n, Some(why)))),
                Err(e) => return Err(e),
            };
            match red.smallest_certified(opts.tol)? {
                (Some(r), _) => {
                    let info = r.info();
                    Ok((Some(r), info))
                }
                (None, best) => Ok((
                    None,
                    ModelInfo::full(
                        n,
                        Some(format!(
                            "no reduction of at most {} coordinates is certified below {:.1e} \
                             (best {:.1e})",
                            n / 2,
                            opts.tol,
                            best.unwrap_or(f64::INFINITY)
                        )),
                    ),
                )),
            }
        }
    }
}
