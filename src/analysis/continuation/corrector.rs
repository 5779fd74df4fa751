//! The predictor–corrector of continuation: the scaling `D`, the tangent from the bordered
//! system, `F_p` by differences and the pseudo-arclength corrector with its polish (see the
//! module documentation of [`super`]).

use super::{BranchPoint, ContinuationOptions};
use crate::analysis::shooting::PeriodicSystem;
use crate::analysis::shooting::{Eval, Shooter, Shooting, ShootingFailure, ShootingOptions};
use crate::error::{Error, Result};
use crate::solve::RegimeCache;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Largest move (in `z`) of the natural-shooting polish of a corrected point: farther, the
/// polish slid along the branch (next to a fold) and the corrector's point is kept.
pub(super) const POLISH_MOVE: f64 = 1e-6;

/// Outcome of a numerical attempt that may fail without being an error (no convergence, a
/// family value out of its range): the reason.
pub(super) type Attempt<T> = std::result::Result<T, String>;

/// A numerical error (no convergence, a singular matrix, a grazing orbit) becomes a failed
/// attempt; every other error — bad input, I/O — stays an error, so that a mistake is never
/// read as the end of the branch.
pub(super) fn soft<T>(r: Result<T>) -> Result<Attempt<T>> {
    match r {
        Ok(v) => Ok(Ok(v)),
        Err(Error::Numerical(m)) => Ok(Err(m)),
        Err(e) => Err(e),
    }
}

/// The family at `p`: a value it refuses (a case value out of its valid range, an input error
/// at that `p`) is a failed attempt that names the value and the reason, reported in the stop
/// reason if the step cannot be rescued; a numerical error likewise.
pub(super) fn family_at<F: Fn(f64) -> Result<PeriodicSystem>>(
    family: &F,
    p: f64,
) -> Result<Attempt<PeriodicSystem>> {
    match family(p) {
        Ok(sys) => Ok(Ok(sys)),
        Err(Error::Input(m)) => Ok(Err(format!("the family refuses p = {p}: {m}"))),
        Err(e) => soft(Err(e)),
    }
}

/// The diagonal scaling `D` of `y = (x, p)` at one orbit (module documentation).
#[derive(Debug, Clone)]
pub(super) struct Scale {
    pub(super) d: Vec<f64>,
}

impl Scale {
    pub(super) fn at(pt: &BranchPoint, abs_scale: f64, p_scale: f64) -> Self {
        let n = pt.state.len() / 2;
        let x = pt.amplitude.max(1e-3 * pt.size).max(abs_scale);
        let mut d = vec![x; 2 * n + 1];
        for di in &mut d[n..2 * n] {
            *di = pt.omega * x;
        }
        d[2 * n] = p_scale;
        Scale { d }
    }

    pub(super) fn z(&self, y: &[f64]) -> Vec<f64> {
        y.iter().zip(&self.d).map(|(a, d)| a / d).collect()
    }

    pub(super) fn y(&self, z: &[f64]) -> Vec<f64> {
        z.iter().zip(&self.d).map(|(a, d)| a * d).collect()
    }

    /// `D⁻¹ v / ‖D⁻¹ v‖`.
    pub(super) fn unit(&self, v: &[f64]) -> Vec<f64> {
        let z = self.z(v);
        let n = norm(&z);
        z.iter().map(|a| a / n).collect()
    }
}

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(super) fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

pub(super) fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// An accepted point with what the next step needs.
#[derive(Debug, Clone)]
pub(super) struct Node {
    pub(super) pt: BranchPoint,
    /// `∂F/∂p` at the point (empty: natural parameter).
    pub(super) fp: Vec<f64>,
    /// Unit tangent, in `y` coordinates (`D t_z`; empty: natural parameter).
    pub(super) t: Vec<f64>,
}

/// `F_p` and the unit tangent at a point.
pub(super) struct Tangent {
    pub(super) fp: Vec<f64>,
    /// In `y` coordinates.
    pub(super) t: Vec<f64>,
    /// Its `p` component in `z`.
    pub(super) dp_ds: f64,
}

/// A converged corrector: the orbit, its parameter, the map `φ_P` there and the bordered
/// Newton steps it took (the polish not counted).
pub(super) struct Corrected {
    pub(super) s: Shooting,
    pub(super) p: f64,
    pub(super) end: Vec<f64>,
    pub(super) newton: usize,
}

/// One map evaluation inside the corrector.
pub(super) struct Trial {
    pub(super) sh: Shooter,
    pub(super) ev: Eval,
    pub(super) g: Vec<f64>,
    pub(super) gnorm: f64,
}

/// Arclength by the scaled chord from a point `a`: `s_a + P‖D_a⁻¹(y − y_a)‖`.
pub(super) struct Chord {
    pub(super) s: f64,
    pub(super) y: Vec<f64>,
    pub(super) scale: Scale,
    pub(super) p_scale: f64,
}

impl Chord {
    pub(super) fn new<F: Fn(f64) -> Result<PeriodicSystem>>(
        ctx: &Ctx<'_, F>,
        a: &BranchPoint,
    ) -> Self {
        Chord {
            s: a.s,
            y: a.y(),
            scale: ctx.scale(a),
            p_scale: ctx.p_scale,
        }
    }

    pub(super) fn to(&self, q: &BranchPoint) -> f64 {
        self.s + self.p_scale * norm(&self.scale.z(&sub(&q.y(), &self.y)))
    }
}

/// A point inside a step, at arclength `sigma` of the step.
#[derive(Debug, Clone)]
pub(super) struct Probe {
    pub(super) pt: BranchPoint,
    pub(super) sigma: f64,
}

pub(super) struct Ctx<'a, F> {
    pub(super) family: &'a F,
    pub(super) opts: &'a ContinuationOptions,
    /// `P`.
    pub(super) p_scale: f64,
    pub(super) dir: f64,
    /// Modal data of the regimes the parameter does not enter, shared by every set-up.
    pub(super) regimes: std::cell::RefCell<RegimeCache>,
}

impl<F: Fn(f64) -> Result<PeriodicSystem>> Ctx<'_, F> {
    pub(super) fn scale(&self, pt: &BranchPoint) -> Scale {
        Scale::at(pt, self.opts.shooting.abs_scale, self.p_scale)
    }

    pub(super) fn shooter(&self, p: f64) -> Result<Attempt<Shooter>> {
        let sys = attempt!(family_at(self.family, p));
        let mut cache = self.regimes.borrow_mut();
        // No stall test here: from a predictor past a fold, a slow Newton may be crossing onto
        // the branch's other part (the natural method's jump), and the step control handles
        // a failure anyway.
        let opts = ShootingOptions {
            stall_window: 0,
            ..self.opts.shooting.clone()
        };
        soft(Shooter::of_cached(sys, &opts, &mut cache))
    }

    /// Natural-parameter shooting at `p` from `x_pred`.
    pub(super) fn shoot(&self, p: f64, x_pred: &[f64]) -> Result<Attempt<Shooting>> {
        let sh = attempt!(self.shooter(p));
        let s = attempt!(soft(sh.solve(x_pred)));
        if s.converged {
            Ok(Ok(s))
        } else {
            Ok(Err(s
                .failure
                .map(|f| f.to_string())
                .unwrap_or_else(|| "not converged".into())))
        }
    }

    /// The bordered scaled Jacobian `[D_x⁻¹(Φ − I)D_x, D_x⁻¹F_p P; rᵀ]`.
    pub(super) fn bordered(phi: &Mat<f64>, fp: &[f64], scale: &Scale, r: &[f64]) -> Mat<f64> {
        let nn = fp.len();
        let d = &scale.d;
        Mat::<f64>::from_fn(nn + 1, nn + 1, |i, j| {
            if i == nn {
                r[j]
            } else if j == nn {
                fp[i] * d[nn] / d[i]
            } else {
                let e = phi[(i, j)] - if i == j { 1.0 } else { 0.0 };
                e * d[j] / d[i]
            }
        })
    }

    /// `F_p` at `(x, p)` (module documentation): the forward difference from the centre value
    /// `centre = φ_P(x; p)` (backward where the family fails at `p + δ`), or without it the
    /// central difference (one-sided where the family fails on one side).
    pub(super) fn fp(
        &self,
        x: &[f64],
        p: f64,
        centre: Option<&[f64]>,
    ) -> Result<Attempt<Vec<f64>>> {
        let delta = self.opts.fd_step * p.abs().max(self.p_scale);
        let side = |q: f64| -> Result<Attempt<Vec<f64>>> {
            let sh = attempt!(self.shooter(q));
            soft(sh.flow(x))
        };
        let diff = |a: &[f64], b: &[f64], d: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(u, v)| (u - v) / d).collect()
        };
        let fp = match centre {
            Some(c) => match side(p + delta)? {
                Ok(a) => diff(&a, c, delta),
                Err(_) => {
                    let b = attempt!(side(p - delta));
                    diff(c, &b, delta)
                }
            },
            None => match (side(p + delta)?, side(p - delta)?) {
                (Ok(a), Ok(b)) => diff(&a, &b, 2.0 * delta),
                (Ok(a), Err(_)) => diff(&a, &attempt!(side(p)), delta),
                (Err(_), Ok(b)) => diff(&attempt!(side(p)), &b, delta),
                (Err(m), Err(_)) => return Ok(Err(format!("∂F/∂p: the map fails at p ± δ: {m}"))),
            },
        };
        if fp.iter().all(|v| v.is_finite()) {
            Ok(Ok(fp))
        } else {
            Ok(Err("∂F/∂p is not finite".into()))
        }
    }

    /// `F_p` and the unit tangent (in `y`, and its `dp/ds`) at the converged orbit `sh` at `p`
    /// (`centre`: the map there, if known), bordered with `reference` (a direction in `y`;
    /// `None`: the direction of continuation).
    pub(super) fn tangent(
        &self,
        sh: &Shooting,
        p: f64,
        pt: &BranchPoint,
        centre: Option<&[f64]>,
        reference: Option<&[f64]>,
    ) -> Result<Attempt<Tangent>> {
        let nn = sh.state.len();
        let fp = attempt!(self.fp(&sh.state, p, centre));
        let scale = self.scale(pt);
        let r = match reference {
            Some(t) => scale.unit(t),
            None => {
                let mut r = vec![0.0; nn + 1];
                r[nn] = self.dir;
                r
            }
        };
        let j = Self::bordered(&sh.monodromy, &fp, &scale, &r);
        let rhs = Mat::<f64>::from_fn(nn + 1, 1, |i, _| if i == nn { 1.0 } else { 0.0 });
        let t = j.partial_piv_lu().solve(&rhs);
        let t: Vec<f64> = (0..=nn).map(|i| t[(i, 0)]).collect();
        let n = norm(&t);
        if !(n.is_finite() && n > 0.0) {
            return Ok(Err(
                "the bordered Jacobian is singular (a branch point?)".into()
            ));
        }
        let tz: Vec<f64> = t.iter().map(|v| v / n).collect();
        Ok(Ok(Tangent {
            fp,
            t: scale.y(&tz),
            dp_ds: tz[nn],
        }))
    }

    /// The pseudo-arclength corrector from `y_pred` on the hyperplane through it normal to
    /// `normal` (unit, in `scale`'s `z`), with `F_p` held at its forward difference at the
    /// predictor (`fresh`; `fp` where that fails) or at `fp`.
    pub(super) fn correct(
        &self,
        y_pred: &[f64],
        normal: &[f64],
        scale: &Scale,
        fp: &[f64],
        fresh: bool,
    ) -> Result<Attempt<Corrected>> {
        let so = &self.opts.shooting;
        let nn = y_pred.len() - 1;
        let eval = |y: &[f64]| -> Result<Attempt<Trial>> {
            let sh = attempt!(self.shooter(y[nn]));
            let ev = attempt!(soft(sh.eval(&y[..nn])));
            let g: Vec<f64> = (0..nn).map(|i| ev.end[i] - y[i]).collect();
            let gnorm = sh.norm(&g);
            Ok(Ok(Trial { sh, ev, g, gnorm }))
        };
        let mut y = y_pred.to_vec();
        let Trial {
            mut sh,
            mut ev,
            mut g,
            mut gnorm,
        } = attempt!(eval(&y));
        let fp = match fresh {
            true => match self.fp(&y[..nn], y[nn], Some(&ev.end))? {
                Ok(f) => f,
                Err(_) => fp.to_vec(),
            },
            false => fp.to_vec(),
        };
        let mut fp = fp;
        let mut evaluations = 1;
        let mut iterations = 0;
        let ctol = self.opts.corrector_tol.max(so.tol);
        loop {
            if gnorm <= ctol * ev.size.max(so.abs_scale) {
                // Polish at this p with its one propagator (module documentation).
                let x = &y[..nn];
                let polished = sh.solve_from(x, ev.clone())?;
                if polished.converged && norm(&scale.z(&sub(&polished.state, x))) <= POLISH_MOVE {
                    let mut s = polished;
                    s.iterations += iterations;
                    s.evaluations += evaluations;
                    let end = s.state.clone();
                    return Ok(Ok(Corrected {
                        s,
                        p: y[nn],
                        end,
                        newton: iterations,
                    }));
                }
                let end = ev.end.clone();
                let s = sh.report(x, ev, gnorm, iterations, evaluations)?;
                return Ok(Ok(Corrected {
                    s,
                    p: y[nn],
                    end,
                    newton: iterations,
                }));
            }
            if iterations >= so.max_iterations {
                return Ok(Err(ShootingFailure::MaxIterations.to_string()));
            }
            let j = Self::bordered(&ev.phi, &fp, scale, normal);
            let off = dot(normal, &scale.z(&sub(&y, y_pred)));
            let rhs =
                Mat::<f64>::from_fn(
                    nn + 1,
                    1,
                    |i, _| {
                        if i == nn {
                            -off
                        } else {
                            -g[i] / scale.d[i]
                        }
                    },
                );
            let dz = j.partial_piv_lu().solve(&rhs);
            let dz: Vec<f64> = (0..=nn).map(|i| dz[(i, 0)]).collect();
            if !dz.iter().all(|v| v.is_finite()) {
                return Ok(Err("the bordered Jacobian is singular".into()));
            }
            let dy = scale.y(&dz);
            iterations += 1;
            let mut lambda = 1.0;
            let mut accepted = None;
            while lambda >= so.min_damping {
                let yt: Vec<f64> = y.iter().zip(&dy).map(|(a, d)| a + lambda * d).collect();
                evaluations += 1;
                if let Ok(t) = eval(&yt)? {
                    if t.gnorm.is_finite() && t.gnorm <= (1.0 - 1e-4 * lambda) * gnorm {
                        accepted = Some((yt, t));
                        break;
                    }
                }
                lambda *= 0.5;
            }
            match accepted {
                Some((yt, t)) => {
                    // A poor contraction means a stale F_p column: refresh it here.
                    let slow = lambda < 1.0 || t.gnorm > 0.25 * gnorm;
                    y = yt;
                    Trial { sh, ev, g, gnorm } = t;
                    if slow && gnorm > ctol * ev.size.max(so.abs_scale) {
                        if let Ok(f) = self.fp(&y[..nn], y[nn], Some(&ev.end))? {
                            fp = f;
                        }
                    }
                }
                None => return Ok(Err(ShootingFailure::LineSearch.to_string())),
            }
        }
    }
}
