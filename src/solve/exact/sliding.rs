//! Filippov sliding on one or several force jumps at once.
//!
//! On the threshold `s = wᵀu = τ` of a law whose restoring force jumps from
//! `F_a = k_a τ + f0_a` (below) to `F_b = k_b τ + f0_b` (above), the fields on both sides push
//! the motion into the surface when `s̈_b < 0 < s̈_a`. Since `s̈_R = wᵀM⁻¹(r − w F_R)` decreases
//! in `F_R` (`r`: every other force), that is `F_a < F_* < F_b` with the force that holds the
//! motion on the surface (Filippov 1988, §2.4; di Bernardo et al., *Piecewise-smooth Dynamical
//! Systems*, 2008, §2.2).
//!
//! # A set of held laws
//! Let `H` be the laws held at once, law `i ∈ H` on threshold `τ_i` with the one-DOF functional
//! `s_i = c_i u_{p_i}` (distinct DOFs `P = {p_i}`), `W = [c_i e_{p_i}]` (n × k). The constraint
//! forces `F = (F_i)` keep `Wᵀü = 0`; from `M ü = r − W F` they solve the k×k system
//!
//! ```text
//! (Wᵀ M⁻¹ W) F = Wᵀ M⁻¹ r,
//! ```
//!
//! nonsingular since `M` is positive definite and `W` has full rank. Each law's force enters the
//! field additively, so the Filippov set of the 2^k neighbouring fields, restricted to this
//! product structure, is the box `Π_i [F_a,i, F_b,i]` of forces, and the sliding field is the
//! unique member with `Wᵀü = 0`: Utkin's equivalent control (Utkin 1992, ch. 2), which here
//! equals the multilinear Filippov selection of Dieci & Lopez (*Numer. Math.* 117, 2011) because
//! the fields are affine in each law's force separately. The motion slides on all of `H` while
//! `F_a,i < F_i < F_b,i` for every `i`; when one `F_i` leaves its interval law `i` is released
//! into the regime on that side and the others keep sliding.
//!
//! Solved by elimination rather than by forming `Wᵀ M⁻¹ W`: with the free DOFs `r` and
//! `u_P = (τ_i / c_i)` held, the rows `r` are the linear system
//!
//! ```text
//! M_rr ü_r + D_rr u̇_r + K_rr u_r = f_r − K_rP u_P + Re(f_h,r e^{iΩt}),
//! c_i F_i = f_{p_i} − K_{p_i P} u_P + Re(f_h,p_i e^{iΩt}) − M_{p_i r} ü_r − D_{p_i r} u̇_r − K_{p_i r} u_r,
//! ```
//!
//! (the rows `P`; `ü_r` from the first line, so `F` is affine in `[u_r; u̇_r]` and harmonic in
//! time, through `G = M_Pr M_rr⁻¹`). `D`, `K`, `f` are those of the current regimes of the laws
//! not held: these *free laws* keep switching during the sliding motion (their functionals
//! restricted to `r`, the held DOFs' part `s_P` a constant that shifts their thresholds by
//! `−s_P` and their offsets by `k s_P`), and each of their regime combinations has its own `F`
//! map, hence its own exit thresholds. The reduced system is integrated exactly by the same
//! modal propagator; each `F_i` is an *exit law* of it, evaluated in closed form like any `s`.
//! A fully held system (`r` empty) gets one ghost DOF that nothing loads or sees, so the same
//! propagator locates the exits of `F(t)`.
//!
//! # Tangent dynamics
//! A perturbation `δx` is carried through a sliding episode by three maps (derivation and
//! sources in `docs/theory.md`, "Tangent dynamics through sliding"):
//!
//! ```text
//! entry:   δx_r = R δx                 (δu_P, δv_P removed: the limit of chattering, in which
//!                                        the kept DOFs are continuous and see the sliding field)
//! sliding: δx_r(t) = Φ_r(t, t_e) δx_r(t_e)   (the reduced propagator, its free-law saltations
//!                                        included)
//! exit:    δx⁺ = L₀ δx_r               (identity saltation: F_i = F_a,i or F_b,i at the exit,
//!                                        so the field with law i released equals the sliding field)
//! ```
//!
//! with `L₀` the lift with `δu_P = δv_P = 0` ([`SlidingBase::reduce_cols`],
//! [`SlidingBase::lift_cols`]; di Bernardo et al. 2008, ch. 7, for the saltation at exit). A
//! further law joining the set is an entry (its DOF's perturbation removed), a law leaving it an
//! exit into the smaller set.

use super::bases::{Bound, LawInfo, ZERO};
use super::{ExactPropagator, Side, StepOptions};
use crate::error::{Error, Result};
use crate::fault::{Functional, Regime, SwitchingLaw};
use crate::solve::modal::LawModal;
use crate::solve::PiecewiseSystem;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// One law held on a threshold.
#[derive(Debug, Clone)]
pub(crate) struct Held {
    pub law: usize,
    pub th: usize,
    /// The held DOF and its value `τ/c`.
    pub p: usize,
    pub u_p: f64,
    /// The functional's coefficient `c` (`s = c·u_p`).
    pub c: f64,
    /// `F_a`, `F_b`: the law's force on the threshold below and above.
    pub f_lo: f64,
    pub f_up: f64,
}

/// The constraint forces of one regime combination of the free laws,
/// `F_i = g_iᵀ x_r + g0_i + Re(gh_i e^{iΩt})`.
#[derive(Debug, Clone)]
struct ForceMap {
    g: Vec<Vec<f64>>,
    g0: Vec<f64>,
    gh: Vec<c64>,
}

/// The constrained system of a set of held laws, its free laws and its exit functionals.
#[derive(Debug, Clone)]
pub(crate) struct SlidingBase {
    /// Propagator of the reduced system: the free laws, then one exit law per held law (stride
    /// 0, always in its middle regime 1, band `(F_a − g0, F_b − g0)` per free-law combination).
    pub prop: ExactPropagator,
    /// Held laws, by ascending law index.
    pub held: Vec<Held>,
    /// The full law index of each free law of `prop`.
    pub free_laws: Vec<usize>,
    /// The full DOF of each reduced DOF (`None`: the ghost of a fully held system).
    dofs: Vec<Option<usize>>,
    /// The reduced index of each full DOF (`None`: held).
    pos: Vec<Option<usize>>,
    /// Per regime of `prop`.
    maps: Vec<ForceMap>,
}

impl SlidingBase {
    /// Build the sliding motion of `sys` held on the `(law, threshold)` pairs `set`.
    pub fn new(
        sys: &PiecewiseSystem,
        set: &[(usize, usize)],
        opts: &StepOptions,
        dt: f64,
    ) -> Result<Self> {
        let n = sys.n();
        let mut held: Vec<Held> = Vec::new();
        let mut set = set.to_vec();
        set.sort();
        for &(l, th) in &set {
            let law = &sys.laws[l];
            let unsupported = |why: &str| {
                Error::numerical(format!(
                    "{}: the motion slides on its force jump at {:.6e}, but {why}",
                    law.name, law.thresholds[th]
                ))
            };
            let (p, coef) = match law.functional.terms[..] {
                [(p, c)] if c != 0.0 => (p, c),
                _ => return Err(unsupported("sliding needs a one-DOF functional s = c·u_p")),
            };
            if held.iter().any(|h| h.p == p || h.law == l) {
                return Err(unsupported(
                    "another law held at the same time acts on the same DOF",
                ));
            }
            let tau = law.thresholds[th];
            let (ra, rb) = (law.regimes[th], law.regimes[th + 1]);
            let (f_lo, f_up) = (ra.k * tau + ra.f0, rb.k * tau + rb.f0);
            if f_lo >= f_up {
                return Err(unsupported(
                    "the force jump is downward, so no sliding is attracting",
                ));
            }
            held.push(Held {
                law: l,
                th,
                p,
                u_p: tau / coef,
                c: coef,
                f_lo,
                f_up,
            });
        }
        let kh = held.len();
        let pos_of = |i: usize| held.iter().position(|h| h.p == i);
        let free: Vec<usize> = (0..n).filter(|&i| pos_of(i).is_none()).collect();
        let mut dofs: Vec<Option<usize>> = free.iter().map(|&i| Some(i)).collect();
        if dofs.is_empty() {
            dofs.push(None);
        }
        let nr = dofs.len();
        let mut pos = vec![None; n];
        for (a, &i) in free.iter().enumerate() {
            pos[i] = Some(a);
        }
        let u_full = |i: usize| pos_of(i).map_or(0.0, |q| held[q].u_p);
        // The ghost: a damped unit oscillator on the output-step time scale, never loaded.
        let w0 = 1.0 / dt;
        let sub = |a: &Mat<f64>, ghost: f64| {
            Mat::<f64>::from_fn(nr, nr, |i, j| match (dofs[i], dofs[j]) {
                (Some(p), Some(q)) => a[(p, q)],
                _ if i == j => ghost,
                _ => 0.0,
            })
        };
        let in_law = |l: usize| set.iter().any(|&(hl, _)| hl == l);
        let free_laws: Vec<usize> = (0..sys.laws.len()).filter(|&l| !in_law(l)).collect();
        // Free laws on the reduced DOFs: s = s_r + s_P, s_P constant.
        let red_laws: Vec<SwitchingLaw> = free_laws
            .iter()
            .map(|&l| {
                let law = &sys.laws[l];
                let s_p: f64 = law
                    .functional
                    .terms
                    .iter()
                    .map(|&(i, c)| c * u_full(i))
                    .sum();
                SwitchingLaw {
                    name: law.name.clone(),
                    functional: Functional {
                        terms: law
                            .functional
                            .terms
                            .iter()
                            .filter_map(|&(i, c)| pos[i].map(|a| (a, c)))
                            .collect(),
                    },
                    thresholds: law.thresholds.iter().map(|t| t - s_p).collect(),
                    regimes: law
                        .regimes
                        .iter()
                        .map(|r| Regime {
                            f0: r.f0 + r.k * s_p,
                            ..*r
                        })
                        .collect(),
                }
            })
            .collect();
        let valc = |v: &[c64], i: Option<usize>| i.map_or(ZERO, |i| v[i]);
        let k_up = |k: &Mat<f64>, i: usize| (0..n).map(|j| k[(i, j)] * u_full(j)).sum::<f64>();
        let red = PiecewiseSystem {
            m: sub(&sys.m, 1.0),
            d: sub(&sys.d, w0),
            k: sub(&sys.k, w0 * w0),
            laws: red_laws,
            omega: sys.omega,
            f_harmonic: dofs.iter().map(|&i| valc(&sys.f_harmonic, i)).collect(),
            f_const: dofs
                .iter()
                .map(|&i| i.map_or(0.0, |i| sys.f_const[i] - k_up(&sys.k, i)))
                .collect(),
        };
        let mut prop = ExactPropagator::new(
            &red,
            &StepOptions {
                dt: Some(dt),
                ..opts.clone()
            },
        )?;
        // X = M_rr⁻¹ M_rP, so that G = M_Pr M_rr⁻¹ = Xᵀ (M symmetric).
        let m_rp = Mat::<f64>::from_fn(nr, kh, |a, q| val_m(&sys.m, dofs[a], Some(held[q].p)));
        let x = red.m.partial_piv_lu().solve(m_rp);
        let full_free = PiecewiseSystem {
            laws: free_laws.iter().map(|&l| sys.laws[l].clone()).collect(),
            ..sys.clone()
        };
        let maps: Vec<ForceMap> = prop
            .regimes
            .iter()
            .map(|rm| {
                let (d, k, f) = full_free.regime_matrices(&rm.regime);
                let mut map = ForceMap {
                    g: Vec::new(),
                    g0: Vec::new(),
                    gh: Vec::new(),
                };
                for (q, h) in held.iter().enumerate() {
                    let coef = h.c;
                    let xq = |a: usize| x[(a, q)];
                    let mut g = vec![0.0; 2 * nr];
                    for j in 0..nr {
                        let kg: f64 = (0..nr).map(|a| xq(a) * val_m(&k, dofs[a], dofs[j])).sum();
                        let dg: f64 = (0..nr).map(|a| xq(a) * val_m(&d, dofs[a], dofs[j])).sum();
                        g[j] = (kg - val_m(&k, Some(h.p), dofs[j])) / coef;
                        g[nr + j] = (dg - val_m(&d, Some(h.p), dofs[j])) / coef;
                    }
                    let fr = |a: usize| dofs[a].map_or(0.0, |i| f[i] - k_up(&k, i));
                    let mut g0 =
                        (f[h.p] - k_up(&k, h.p) - (0..nr).map(|a| xq(a) * fr(a)).sum::<f64>())
                            / coef;
                    let mut gh = (sys.f_harmonic[h.p]
                        - (0..nr)
                            .map(|a| valc(&sys.f_harmonic, dofs[a]) * xq(a))
                            .sum::<c64>())
                        / coef;
                    if sys.omega == 0.0 {
                        g0 += gh.re;
                        gh = ZERO;
                    }
                    map.g.push(g);
                    map.g0.push(g0);
                    map.gh.push(gh);
                }
                map
            })
            .collect();
        // The exit laws: three identical regimes, stride 0 (they never switch: a crossing of
        // their band ends the sliding motion on that law).
        let nfree = free_laws.len();
        for h in &held {
            let exit_law = SwitchingLaw {
                name: format!("{} (sliding force)", sys.laws[h.law].name),
                functional: Functional { terms: Vec::new() },
                thresholds: vec![h.f_lo, h.f_up],
                regimes: vec![
                    Regime {
                        k: 0.0,
                        c: 0.0,
                        f0: 0.0
                    };
                    3
                ],
            };
            let mut info = LawInfo::new(
                &exit_law,
                0,
                vec![0.0; nr],
                1e-13 * h.f_up.abs().max(h.f_lo.abs()),
            );
            info.active = vec![true, true];
            prop.laws.push(info);
        }
        for (rm, map) in prop.regimes.iter_mut().zip(&maps) {
            let nk = rm.nk();
            for q in 0..kh {
                let g = &map.g[q];
                let c: Vec<c64> = (0..nk)
                    .map(|j| (0..2 * nr).map(|i| rm.vw[(i, j)] * g[i]).sum())
                    .collect();
                let clam = c
                    .iter()
                    .zip(&rm.lambda)
                    .map(|(c, l)| (c * l).norm())
                    .collect();
                let ah = (0..2 * nr).map(|i| rm.xh[i] * g[i]).sum::<c64>() + map.gh[q];
                rm.laws.push(LawModal {
                    c,
                    clam,
                    ah,
                    qh: sys.omega * sys.omega * ah.norm(),
                });
                rm.regime.push(1);
            }
        }
        prop.fill_bands();
        for (b, map) in prop.bands.iter_mut().zip(&maps) {
            for (q, h) in held.iter().enumerate() {
                let bound = |tau: f64, side, th, enter| {
                    Some(Bound {
                        tau,
                        side,
                        th,
                        enter,
                    })
                };
                b[nfree + q] = [
                    bound(h.f_lo - map.g0[q], Side::Lower, 0, 0),
                    bound(h.f_up - map.g0[q], Side::Upper, 1, 2),
                ];
            }
        }
        // The reduced propagator never slides itself: a free law reaching a sliding condition
        // is handed back to the full stepper, which holds it too.
        prop.sys = None;
        prop.sliding = Vec::new();
        Ok(SlidingBase {
            prop,
            held,
            free_laws,
            dofs,
            pos,
            maps,
        })
    }

    /// Number of reduced DOFs (the ghost included).
    pub fn nr(&self) -> usize {
        self.dofs.len()
    }

    /// Number of free laws (the exit laws of [`Self::prop`] follow them).
    pub fn n_free(&self) -> usize {
        self.free_laws.len()
    }

    /// The reduced state `[u_r; v_r]` of the full state `x`.
    pub fn reduce(&self, x: &[f64], out: &mut [f64]) {
        let n = x.len() / 2;
        let nr = self.nr();
        for (a, &i) in self.dofs.iter().enumerate() {
            out[a] = i.map_or(0.0, |i| x[i]);
            out[nr + a] = i.map_or(0.0, |i| x[n + i]);
        }
    }

    /// The entry projection of perturbations: the rows of the reduced state of each column of
    /// `y` (2n × p), i.e. the held DOFs' `δu_p` and `δv_p` removed.
    pub fn reduce_cols(&self, y: &Mat<f64>) -> Mat<f64> {
        let n = y.nrows() / 2;
        let nr = self.nr();
        Mat::from_fn(2 * nr, y.ncols(), |a, c| {
            let (half, b) = if a < nr { (0, a) } else { (n, a - nr) };
            self.dofs[b].map_or(0.0, |i| y[(half + i, c)])
        })
    }

    /// Reduced perturbations `yr` (2n_r × p) as full ones into `y` (2n × p): `δu_P = δv_P = 0`.
    pub fn lift_cols(&self, yr: &Mat<f64>, y: &mut Mat<f64>) {
        let nr = self.nr();
        let n = self.pos.len();
        for c in 0..yr.ncols() {
            for i in 0..n {
                let (u, v) = match self.pos[i] {
                    None => (0.0, 0.0),
                    Some(j) => (yr[(j, c)], yr[(nr + j, c)]),
                };
                y[(i, c)] = u;
                y[(n + i, c)] = v;
            }
        }
    }

    /// The full state of the reduced state `xr` (held DOFs at `τ/c`, at rest).
    pub fn lift(&self, xr: &[f64], out: &mut [f64]) {
        let n = self.pos.len();
        for i in 0..n {
            let (u, v) = self.pair(xr, i);
            out[i] = u;
            out[n + i] = v;
        }
    }

    /// Displacement and velocity of full DOF `i` from the reduced state.
    fn pair(&self, xr: &[f64], i: usize) -> (f64, f64) {
        let nr = self.nr();
        match self.pos[i] {
            None => (self.held_value(i), 0.0),
            Some(j) => (xr[j], xr[nr + j]),
        }
    }

    /// The reduced index of full DOF `i` (`None` for a held one).
    pub fn reduced_dof(&self, i: usize) -> Option<usize> {
        self.pos[i]
    }

    /// The value of held DOF `i` (0 if it is not held).
    pub fn held_value(&self, i: usize) -> f64 {
        self.held.iter().find(|h| h.p == i).map_or(0.0, |h| h.u_p)
    }

    /// The constraint force `F_q` of held law `q` at reduced state `xr`, time `t`, in regime
    /// `reg` of [`Self::prop`].
    pub fn force(&self, q: usize, reg: usize, xr: &[f64], t: f64) -> f64 {
        let map = &self.maps[reg];
        let omega = self.prop.omega;
        let rot = c64::new((omega * t).cos(), (omega * t).sin());
        map.g[q].iter().zip(xr).map(|(g, x)| g * x).sum::<f64>() + map.g0[q] + (map.gh[q] * rot).re
    }

    /// The regime of every law of the full system, from the regime combination `reg` of
    /// [`Self::prop`] (held laws: the regime below their threshold).
    pub fn full_regime(&self, reg: usize, n_laws: usize) -> Vec<usize> {
        let sub = &self.prop.regimes[reg].regime;
        let mut out = vec![0; n_laws];
        for (j, &l) in self.free_laws.iter().enumerate() {
            out[l] = sub[j];
        }
        for h in &self.held {
            out[h.law] = h.th;
        }
        out
    }
}

/// `a[(i, j)]`, zero when either index is the ghost.
fn val_m(a: &Mat<f64>, i: Option<usize>, j: Option<usize>) -> f64 {
    match (i, j) {
        (Some(i), Some(j)) => a[(i, j)],
        _ => 0.0,
    }
}

impl ExactPropagator {
    /// The sliding base of the `(law, threshold)` pairs `set` (at most one threshold per law),
    /// built on first use.
    pub(crate) fn sliding_base(&self, set: &[(usize, usize)]) -> Result<&SlidingBase> {
        let what = || {
            set.iter()
                .map(|&(l, _)| self.laws[l].name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let sys = self.sys.as_ref().ok_or_else(|| {
            Error::numerical(format!(
                "{}: sliding requested on a threshold without a force jump",
                what()
            ))
        })?;
        // Mixed-radix code: digit l is 0 (free) or th + 1 (held on threshold th).
        let mut code = 0;
        for (l, law) in self.laws.iter().enumerate() {
            let digit = set
                .iter()
                .find(|&&(hl, _)| hl == l)
                .map_or(0, |&(_, th)| th + 1);
            code = code * (law.thresholds().len() + 1) + digit;
        }
        let cell = self.sliding.get(code).ok_or_else(|| {
            Error::numerical(format!("{}: no sliding table for this set", what()))
        })?;
        cell.get_or_init(|| {
            SlidingBase::new(sys, set, &self.opts, self.dt).map_err(|e| match e {
                Error::Numerical(m) | Error::Input(m) => m,
                other => other.to_string(),
            })
        })
        .as_ref()
        .map_err(|e| Error::numerical(e.clone()))
    }
}
