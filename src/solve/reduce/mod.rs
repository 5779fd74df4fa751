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
//! (`samples_per_rev/2 · Ω`) or the laws' ringing frequency, whichever is higher
//! ([`certificate::law_frequency`]: every switch rings it, whatever the output's sampling),
//! and the relative error of the boundary response to the system's
//! harmonic load at `Ω` and its constant load, in every regime. `ReduceChoice::Auto` takes the
//! smallest `m` whose certificate is below the tolerance and the full model when none is
//! (the search stops where the reduced model would no longer be smaller than half the full one);
//! `ReduceChoice::Modes(m)` forces `m` and reports its certificate.
//!
//! Source: R. R. Craig & M. C. C. Bampton, *AIAA Journal* 6(7):1313–1319, 1968.

pub mod basis;
pub mod certificate;
mod choose;
pub mod direct;
pub mod nonlinear;
mod search;

pub use basis::CbBasis;
pub use certificate::{BoundaryModel, BoundaryStiffness, Certificate};
pub use choose::choose;
pub use direct::DirectBoundary;
pub use nonlinear::{
    choose_nonlinear, project_nonlinear, CertifiedAt, NonlinearReduceSpec, ReducedNonlinear,
};

use crate::error::{Error, Result};
use crate::fault::{Functional, SwitchingLaw};
use crate::solve::{Initial, PiecewiseSystem};
use certificate::{
    band_samples_per_rev, certify, frequency_grid, law_frequency, responses, RegimeLoad, Responses,
};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
pub(crate) use search::{largest_tried, smallest_passing};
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
    /// What the certificate covers, when not only the laws of a constant-speed run (run-ups,
    /// smooth fault elements: [`nonlinear`]).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub certifies: Option<String>,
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
            certifies: None,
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
            certifies: None,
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
    /// The screening sub-grid and the full responses there.
    coarse_grid: Vec<f64>,
    full_coarse: Responses,
    n_harmonic_loads: usize,
}

/// Every `COARSE_STRIDE`-th frequency of the grid, the top `1/COARSE_TOP` of the band and the
/// forcing frequency form the screening sub-grid of [`Reducer::smallest_certified`].
const COARSE_STRIDE: usize = 8;
const COARSE_TOP: usize = 16;

impl<'a> Reducer<'a> {
    /// Boundary: every DOF of a law of `sys` and `record`; the certificate's grid resolves
    /// `samples_per_rev` samples per revolution of `sys.omega`.
    pub fn new(sys: &'a PiecewiseSystem, record: &[usize], samples_per_rev: usize) -> Result<Self> {
        Self::new_with(sys, record, samples_per_rev, &[], 0.0, &[])
    }

    /// [`Reducer::new`] with further boundary dynamic stiffnesses certified: each entry of
    /// `tangents` (`(dof_i, dof_j, k, c)` in physical boundary DOFs, adding `k + iωc`) is one
    /// more state, combined with every regime combination of the laws; the band reaches
    /// `ringing` (rad/s) too, as it reaches the laws' own ([`law_frequency`]). Each matrix of
    /// `damping` adds a damping residual block to the basis ([`CbBasis::new_damped`]).
    pub fn new_with(
        sys: &'a PiecewiseSystem,
        record: &[usize],
        samples_per_rev: usize,
        tangents: &[Vec<(usize, usize, f64, f64)>],
        ringing: f64,
        damping: &[&Mat<f64>],
    ) -> Result<Self> {
        Self::build(sys, record, samples_per_rev, tangents, ringing, damping)
    }

    /// This reducer with the interior's *dynamic* response to the harmonic load at `Ω`,
    /// `Z_ii(Ω)⁻¹ f_i` (`Z = K − Ω²M + iΩD`; its real and imaginary parts), in the basis beside
    /// the static one; the full model's side of the certificate (its receptances and load
    /// responses, which do not depend on the basis) is kept. Near a critical speed the static
    /// load vectors reach the interior's response at `Ω` only slowly through the fixed-interface
    /// modes, and the certificate's load term stays above the tolerance (condition 2 of the
    /// seed at 6450 r/min: 1.3e-6 at 52 coordinates; with these two vectors 6.7e-7 at 40).
    /// `None` when the system has no harmonic load.
    pub fn with_dynamic_loads(&self) -> Result<Option<Self>> {
        if self.n_harmonic_loads == 0 {
            return Ok(None);
        }
        let sys = self.sys;
        let mut loads = real_loads(&loads_of(sys).0);
        loads.extend(dynamic_loads(sys, &self.basis.boundary)?);
        let basis = CbBasis::new(&sys.m, &sys.k, &self.basis.boundary, &loads, KRYLOV_BLOCKS)?;
        Ok(Some(Reducer {
            sys,
            basis,
            grid: self.grid.clone(),
            regimes: self.regimes.clone(),
            full: self.full.clone(),
            coarse_grid: self.coarse_grid.clone(),
            full_coarse: self.full_coarse.clone(),
            n_harmonic_loads: self.n_harmonic_loads,
        }))
    }

    fn build(
        sys: &'a PiecewiseSystem,
        record: &[usize],
        samples_per_rev: usize,
        tangents: &[Vec<(usize, usize, f64, f64)>],
        ringing: f64,
        damping: &[&Mat<f64>],
    ) -> Result<Self> {
        let mut boundary: Vec<usize> = sys
            .laws
            .iter()
            .flat_map(|l| l.functional.terms.iter().map(|&(i, _)| i))
            .chain(record.iter().copied())
            .collect();
        boundary.sort_unstable();
        boundary.dedup();
        let (loads, n_harmonic_loads) = loads_of(sys);
        let basis = CbBasis::new_damped(
            &sys.m,
            &sys.k,
            damping,
            &boundary,
            &real_loads(&loads),
            KRYLOV_BLOCKS,
        )?;
        let mut regimes = regime_loads(sys, &basis.boundary);
        let at = |d: usize| {
            basis.boundary.binary_search(&d).map_err(|_| {
                Error::input(format!("reduction: tangent DOF {d} is not a boundary DOF"))
            })
        };
        let mut extra = Vec::new();
        for tan in tangents {
            let local = tan
                .iter()
                .map(|&(i, j, k, c)| Ok((at(i)?, at(j)?, k, c)))
                .collect::<Result<Vec<_>>>()?;
            for combo in &regimes {
                extra.push(combo.iter().copied().chain(local.iter().copied()).collect());
            }
        }
        regimes.extend(extra);
        let law_omega = law_frequency(&sys.m, &sys.k, &sys.laws).max(ringing);
        let grid = frequency_grid(
            sys.omega,
            band_samples_per_rev(sys.omega, samples_per_rev, law_omega),
        );
        // The full side by banded LU per frequency: the modal evaluator's eigendecomposition
        // of the interior's 2n_i first-order form costs more than all its solves (direct.rs),
        // unless no ordering makes the interior narrow.
        let direct = DirectBoundary::new(&sys.m, &sys.d, &sys.k, &basis.boundary, &loads)?;
        let full = if direct.cheaper_than_modal(grid.len()) {
            responses(&direct, &regimes, &grid)?
        } else {
            let modal = BoundaryStiffness::new(&sys.m, &sys.d, &sys.k, &basis.boundary, &loads)?;
            responses(&modal, &regimes, &grid)?
        };
        let nf = grid.len();
        let coarse: Vec<usize> = (0..nf)
            .filter(|&f| f % COARSE_STRIDE == 0 || f == 2 || f + nf.div_ceil(COARSE_TOP) >= nf)
            .collect();
        let coarse_grid = coarse.iter().map(|&f| grid[f]).collect();
        let full_coarse = full.subset(&coarse);
        Ok(Reducer {
            sys,
            basis,
            grid,
            regimes,
            full,
            coarse_grid,
            full_coarse,
            n_harmonic_loads,
        })
    }

    /// The top of the certified frequency band (rad/s).
    pub fn top_frequency(&self) -> f64 {
        self.grid.last().copied().unwrap_or(0.0)
    }

    /// The boundary DOFs (physical, ascending), the first coordinates of every reduction.
    pub fn boundary(&self) -> &[usize] {
        &self.basis.boundary
    }

    /// `sys` projected on the basis `t` (its first columns the boundary DOFs) and its
    /// certificate on the whole grid, or on the screening sub-grid when `coarse` (a lower
    /// bound of the whole grid's: the sub-grid is part of it).
    fn certified_projection(
        &self,
        t: &Mat<f64>,
        coarse: bool,
    ) -> Result<(PiecewiseSystem, Certificate)> {
        let system = project_system(self.sys, t, &self.basis.boundary);
        let nb = self.basis.boundary.len();
        let (loads, _) = loads_of(&system);
        let bidx: Vec<usize> = (0..nb).collect();
        let red_bs = BoundaryStiffness::new(&system.m, &system.d, &system.k, &bidx, &loads)?;
        let (grid, full) = if coarse {
            (&self.coarse_grid, &self.full_coarse)
        } else {
            (&self.grid, &self.full)
        };
        let red = responses(&red_bs, &self.regimes, grid)?;
        let certificate = certify(full, &red, grid, self.sys.omega, self.n_harmonic_loads);
        Ok((system, certificate))
    }

    /// The certificate of the basis `t` (first columns the boundary DOFs) for this reducer's
    /// system: on the whole grid, or on the screening sub-grid (a lower bound) when `coarse`.
    pub fn certificate_of(&self, t: &Mat<f64>, coarse: bool) -> Result<Certificate> {
        Ok(self.certified_projection(t, coarse)?.1)
    }

    /// The reduced system on the basis `t` (n × r, first columns the boundary DOFs), certified
    /// on the whole grid; `modes` is reported as its fixed-interface mode count.
    pub fn reduce_on(&self, t: Mat<f64>, modes: usize) -> Result<ReducedSystem> {
        let (system, certificate) = self.certified_projection(&t, false)?;
        Ok(self.assemble(t, system, certificate, modes))
    }

    /// The reduced system of basis `t`, from its projection and certificate.
    fn assemble(
        &self,
        t: Mat<f64>,
        system: PiecewiseSystem,
        certificate: Certificate,
        modes: usize,
    ) -> ReducedSystem {
        let mt = self.sys.m.as_ref() * &t;
        let projector = system.m.partial_piv_lu().solve(mt.transpose().to_owned());
        ReducedSystem {
            system,
            t,
            boundary: self.basis.boundary.clone(),
            modes,
            certificate,
            projector,
        }
    }

    /// The reduced system with `modes` fixed-interface modes, certified.
    pub fn reduce(&self, modes: usize) -> Result<ReducedSystem> {
        let t = self.basis.transformation(modes);
        self.reduce_on(t, modes.min(self.basis.n_interior()))
    }

    /// True when `modes` modes are certified below `tol`: screened on the sub-grid first (a
    /// failure there is a failure on the whole grid), then on the whole grid; with the error
    /// found (the sub-grid's when screened out).
    /// A count that passes leaves its reduced system in `kept` (the search's answer is the last
    /// count that passed: it is not projected and certified a second time).
    fn passes(
        &self,
        modes: usize,
        tol: f64,
        kept: &mut Option<ReducedSystem>,
    ) -> Result<(bool, f64)> {
        let t = self.basis.transformation(modes);
        let (_, c) = self.certified_projection(&t, true)?;
        if c.error > tol {
            return Ok((false, c.error));
        }
        let (system, c) = self.certified_projection(&t, false)?;
        if c.error <= tol {
            let m = modes.min(self.basis.n_interior());
            *kept = Some(self.assemble(t, system, c, m));
        }
        Ok((c.error <= tol, c.error))
    }

    /// The smallest certified reduction under `tol`, searching mode counts while the reduced
    /// model has at most half the full model's coordinates: `Ok(None)` when none is certified,
    /// with the best certificate seen. The mode counts tried and the decisions are those of a
    /// whole-grid certificate at each count (the screening only skips whole-grid evaluations
    /// that would fail).
    pub fn smallest_certified(&self, tol: f64) -> Result<(Option<ReducedSystem>, Option<f64>)> {
        let (n, nb, ni) = (
            self.sys.n(),
            self.basis.boundary.len(),
            self.basis.n_interior(),
        );
        let guess = self.basis.modes_below(self.top_frequency());
        let mut last: Option<ReducedSystem> = None;
        match smallest_passing(n, nb, ni, guess, |m| Ok(self.passes(m, tol, &mut last)?.0))? {
            Some(m) => {
                let keep = match last {
                    Some(r) if r.modes == m.min(ni) => r,
                    _ => self.reduce(m)?,
                };
                let e = keep.certificate.error;
                Ok((Some(keep), Some(e)))
            }
            // None certified: the whole-grid certificate of the largest count tried (the best).
            None => {
                let best = largest_tried(n, nb, ni)
                    .map(|m| {
                        self.certificate_of(&self.basis.transformation(m), false)
                            .map(|c| c.error)
                    })
                    .transpose()?;
                Ok((None, best))
            }
        }
    }
}

/// `sys` projected on the basis `t` (n × r) whose first `boundary.len()` columns are the unit
/// vectors of the physical DOFs `boundary` (ascending): `TᵀMT, TᵀDT, TᵀKT, Tᵀf`, the laws'
/// functionals renumbered to the boundary coordinates.
pub fn project_system(sys: &PiecewiseSystem, t: &Mat<f64>, boundary: &[usize]) -> PiecewiseSystem {
    let proj = |a: &Mat<f64>| t.transpose() * a * t;
    let mut m = proj(&sys.m);
    symmetrise(&mut m);
    let re: Vec<f64> = sys.f_harmonic.iter().map(|z| z.re).collect();
    let im: Vec<f64> = sys.f_harmonic.iter().map(|z| z.im).collect();
    let (fr, fi) = (project_vec(t, &re), project_vec(t, &im));
    let laws = sys
        .laws
        .iter()
        .map(|l| SwitchingLaw {
            functional: Functional {
                terms: l
                    .functional
                    .terms
                    .iter()
                    .map(|&(i, c)| (boundary.binary_search(&i).unwrap(), c))
                    .collect(),
            },
            ..l.clone()
        })
        .collect();
    PiecewiseSystem {
        d: proj(&sys.d),
        k: proj(&sys.k),
        m,
        laws,
        omega: sys.omega,
        f_harmonic: fr.iter().zip(&fi).map(|(&a, &b)| c64::new(a, b)).collect(),
        f_const: project_vec(t, &sys.f_const),
    }
}

/// Round-off asymmetry would upset the Cholesky factor of the mass matrix.
fn symmetrise(m: &mut Mat<f64>) {
    for i in 0..m.nrows() {
        for j in 0..i {
            let s = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = s;
            m[(j, i)] = s;
        }
    }
}

/// `Tᵀ f`.
fn project_vec(t: &Mat<f64>, f: &[f64]) -> Vec<f64> {
    (0..t.ncols())
        .map(|j| (0..t.nrows()).map(|i| t[(i, j)] * f[i]).sum())
        .collect()
}

/// The loads of a system as complex vectors: the harmonic load (when non-zero) first, then the
/// constant load (when non-zero); with the number of harmonic ones.
/// Loads `g` whose static interior responses `K_ii⁻¹ g` are the real and imaginary parts of
/// the dynamic one, `z = Z_ii(Ω)⁻¹ f_i`: `g_i = K_ii Re z`, `K_ii Im z` (zero on the boundary),
/// so that [`CbBasis`] takes them in as it takes the static load vectors.
fn dynamic_loads(sys: &PiecewiseSystem, boundary: &[usize]) -> Result<Vec<Vec<f64>>> {
    let n = sys.n();
    let interior: Vec<usize> = (0..n)
        .filter(|i| boundary.binary_search(i).is_err())
        .collect();
    let ni = interior.len();
    let w = sys.omega;
    let z = Mat::<c64>::from_fn(ni, ni, |i, j| {
        let (p, q) = (interior[i], interior[j]);
        c64::new(sys.k[(p, q)] - w * w * sys.m[(p, q)], w * sys.d[(p, q)])
    });
    let f = Mat::<c64>::from_fn(ni, 1, |i, _| sys.f_harmonic[interior[i]]);
    let x = z.partial_piv_lu().solve(f);
    if !(0..ni).all(|i| x[(i, 0)].re.is_finite() && x[(i, 0)].im.is_finite()) {
        return Err(Error::numerical(
            "reduction: the interior's dynamic stiffness at Ω is singular",
        ));
    }
    let out = [|c: c64| c.re, |c: c64| c.im].map(|part| {
        let mut g = vec![0.0; n];
        for &p in &interior {
            g[p] = (0..ni)
                .map(|j| sys.k[(p, interior[j])] * part(x[(j, 0)]))
                .sum();
        }
        g
    });
    Ok(out.to_vec())
}

/// The real and imaginary parts of each load, the static load vectors of the basis.
fn real_loads(loads: &[Vec<c64>]) -> Vec<Vec<f64>> {
    loads
        .iter()
        .flat_map(|f| {
            [
                f.iter().map(|z| z.re).collect::<Vec<f64>>(),
                f.iter().map(|z| z.im).collect(),
            ]
        })
        .collect()
}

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
