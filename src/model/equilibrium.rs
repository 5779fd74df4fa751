//! Static equilibrium with gravity and the nonlinear bearings at a spin speed.
//!
//! Solves `R(u) = K u − f_g − Σ_e P_eᵀ f_e(P_e u, 0; Ω) = 0` (every force element of
//! [`Model::nonlinear_system`] at rest in the rotating-journal sense: journal velocities zero,
//! spin Ω, rotor angle 0) by Newton's method on the tangent `K − Σ P_eᵀ (∂f_e/∂q) P_e`, with two
//! safeguards: a step never takes a short bearing more than half-way from its position to the
//! bearing wall (ε stays below 1), and a backtracking line search halves a step that does not
//! reduce `‖R‖`. A clearance bearing inside its gap has no stiffness; there its tangent is
//! taken as its contact stiffness `K` (a predictor that moves the journal towards the load).

use faer::linalg::solvers::Solve;
use faer::Mat;
use serde::Serialize;

use super::bearing::Coefficients;
use super::Model;
use crate::error::{Error, Result};
use crate::fault::{ForceInput, ForceOutput};
use crate::solve::speed::SpeedProfile;

/// The static state of one nonlinear bearing.
#[derive(Debug, Clone, Serialize)]
pub struct BearingState {
    /// 1-based journal node.
    pub node: usize,
    /// `"short"` or `"clearance"`.
    pub model: &'static str,
    /// `e/c` (short), `ρ/δ` (clearance; null without a gap).
    pub eccentricity_ratio: Option<f64>,
    /// Angle from the load to the journal displacement, positive in the spin sense (°).
    pub attitude_deg: f64,
    /// Magnitude of the bearing's static reaction (N).
    pub load_n: f64,
    /// Journal displacement relative to its housing (m).
    pub y: f64,
    pub z: f64,
    /// Tangent coefficients at the equilibrium, `−∂F/∂r` and `−∂F/∂ṙ`.
    pub coefficients: CoefficientsJson,
}

/// The eight coefficients, by name.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CoefficientsJson {
    pub kyy: f64,
    pub kyz: f64,
    pub kzy: f64,
    pub kzz: f64,
    pub cyy: f64,
    pub cyz: f64,
    pub czy: f64,
    pub czz: f64,
}

impl From<Coefficients> for CoefficientsJson {
    fn from(c: Coefficients) -> Self {
        CoefficientsJson {
            kyy: c.kyy,
            kyz: c.kyz,
            kzy: c.kzy,
            kzz: c.kzz,
            cyy: c.cyy,
            cyz: c.cyz,
            czy: c.czy,
            czz: c.czz,
        }
    }
}

/// A static equilibrium.
#[derive(Debug, Clone)]
pub struct Equilibrium {
    pub omega: f64,
    /// Global displacement (m, rad).
    pub u: Vec<f64>,
    pub bearings: Vec<BearingState>,
    pub iterations: usize,
}

const MAX_ITER: usize = 200;
/// Converged when the largest residual is this fraction of the largest force term.
const TOL: f64 = 1e-10;

impl Model {
    /// The static equilibrium at spin `omega` (rad/s), see the module documentation. Fails
    /// with [`Error::Numerical`] if Newton's method does not converge.
    pub fn equilibrium(&self, omega: f64) -> Result<Equilibrium> {
        let ns = self.nonlinear_system(SpeedProfile::constant(omega));
        // The flexible stators' DOFs included.
        let n = ns.k.nrows();
        // Residual and tangent at u.
        let eval = |u: &[f64], tangent: bool| -> (Vec<f64>, Option<Mat<f64>>, f64) {
            // The residual's scale: the largest load or internal force term (round-off in
            // `K u` of a stiff shaft sets the floor of what can be resolved).
            let mut scale = ns.f_const.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let mut r: Vec<f64> = (0..n)
                .map(|i| {
                    let mut s = -ns.f_const[i];
                    for j in 0..n {
                        let t = ns.k[(i, j)] * u[j];
                        scale = scale.max(t.abs());
                        s += t;
                    }
                    s
                })
                .collect();
            let mut jac = tangent.then(|| ns.k.clone());
            for e in &ns.elements {
                let dofs = e.dofs();
                let m = dofs.len();
                let q: Vec<f64> = dofs.iter().map(|&d| u[d]).collect();
                let qd = vec![0.0; m];
                let x = ForceInput {
                    t: 0.0,
                    phi: 0.0,
                    omega,
                    q: &q,
                    qd: &qd,
                };
                let mode = e.initial_mode(&x);
                let (mut f, mut jq, mut jv) = (vec![0.0; m], vec![0.0; m * m], vec![0.0; m * m]);
                e.eval(
                    mode,
                    &x,
                    &mut ForceOutput {
                        f: &mut f,
                        dfdq: &mut jq,
                        dfdqd: &mut jv,
                    },
                );
                for (i, &di) in dofs.iter().enumerate() {
                    r[di] -= f[i];
                    scale = scale.max(f[i].abs());
                }
                if let Some(jac) = jac.as_mut() {
                    for (i, &di) in dofs.iter().enumerate() {
                        for (j, &dj) in dofs.iter().enumerate() {
                            jac[(di, dj)] -= jq[i * m + j];
                        }
                    }
                }
            }
            if let Some(jac) = jac.as_mut() {
                self.free_journal_predictor(u, jac);
            }
            let norm = r.iter().fold(0.0f64, |a, b| {
                if a.is_nan() || b.is_nan() {
                    f64::NAN
                } else {
                    a.max(b.abs())
                }
            });
            (r, jac, norm / scale.max(f64::MIN_POSITIVE))
        };
        let mut u = vec![0.0; n];
        let (mut res, _, mut rel) = eval(&u, false);
        for it in 0..MAX_ITER {
            if rel < TOL {
                return Ok(self.equilibrium_at(omega, u, it));
            }
            let (_, jac, _) = eval(&u, true);
            let jac = jac.expect("tangent requested");
            let rhs = Mat::<f64>::from_fn(n, 1, |i, _| -res[i]);
            let step = jac.full_piv_lu().solve(&rhs);
            let du: Vec<f64> = (0..n).map(|i| step[(i, 0)]).collect();
            if !du.iter().all(|x| x.is_finite()) {
                return Err(Error::numerical(format!(
                    "static equilibrium at {:.1} r/min: singular tangent (a free journal?)",
                    omega * 30.0 / std::f64::consts::PI
                )));
            }
            let mut t = self.wall_limit(&u, &du);
            let mut accepted = false;
            for _ in 0..30 {
                let trial: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + t * b).collect();
                let (r2, _, rel2) = eval(&trial, false);
                if rel2.is_finite() && (rel2 < rel || rel2 < TOL) {
                    u = trial;
                    res = r2;
                    rel = rel2;
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
            if !accepted {
                // No decrease along the Newton direction: take the limited step anyway (the
                // piecewise laws may need it to change mode).
                let trial: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + t * b).collect();
                let (r2, _, rel2) = eval(&trial, false);
                if !rel2.is_finite() {
                    break;
                }
                u = trial;
                res = r2;
                rel = rel2;
            }
        }
        Err(Error::numerical(format!(
            "static equilibrium at {:.1} r/min: Newton did not converge in {MAX_ITER} iterations \
             (relative residual {rel:.1e})",
            omega * 30.0 / std::f64::consts::PI
        )))
    }

    /// Adds the contact stiffness of every clearance bearing whose journal is free inside its
    /// gap (zero tangent there) to `jac`: the predictor that moves it towards the load.
    fn free_journal_predictor(&self, u: &[f64], jac: &mut Mat<f64>) {
        use super::nonlinear_bearing::NonlinearKind;
        let zero = vec![0.0; self.ndof];
        for b in &self.nonlinear_bearings {
            let NonlinearKind::Clearance(c) = &b.kind else {
                continue;
            };
            let (r, _) = b.relative(u, &zero);
            if c.radial_clearance == 0.0 || r[0].hypot(r[1]) > c.radial_clearance {
                continue;
            }
            let kb = c.coefficients.k();
            let j = b.journal();
            for (ci, &i) in j.l.iter().zip(&j.dofs) {
                for (cj, &jj) in j.l.iter().zip(&j.dofs) {
                    for a in 0..2 {
                        for bb in 0..2 {
                            jac[(i, jj)] += ci[a] * kb[a][bb] * cj[bb];
                        }
                    }
                }
            }
        }
    }

    /// The largest step fraction `t ≤ 1` keeping every short bearing at most half-way from
    /// its position to the wall.
    fn wall_limit(&self, u: &[f64], du: &[f64]) -> f64 {
        let zero = vec![0.0; self.ndof];
        let mut t = 1.0f64;
        for b in &self.nonlinear_bearings {
            let Some(g) = b.short() else { continue };
            let c = g.radial_clearance;
            let (r0, _) = b.relative(u, &zero);
            let (dr, _) = b.relative(du, &zero);
            let e0 = r0[0].hypot(r0[1]) / c;
            let limit = 0.5 * (1.0 + e0) * c;
            // Largest s with |r0 + s dr| ≤ limit (quadratic in s).
            let (a, bq, cq) = (
                dr[0] * dr[0] + dr[1] * dr[1],
                2.0 * (r0[0] * dr[0] + r0[1] * dr[1]),
                r0[0] * r0[0] + r0[1] * r0[1] - limit * limit,
            );
            if a > 0.0 {
                let s = (-bq + (bq * bq - 4.0 * a * cq).max(0.0).sqrt()) / (2.0 * a);
                t = t.min(s.max(0.0));
            }
        }
        t
    }

    fn equilibrium_at(&self, omega: f64, u: Vec<f64>, iterations: usize) -> Equilibrium {
        let zero = vec![0.0; self.ndof];
        let bearings = self
            .nonlinear_bearings
            .iter()
            .map(|b| {
                let (r, _) = b.relative(&u, &zero);
                let law = b.law(r, [0.0; 2], omega);
                // The load on the bearing is minus the film force on the journal.
                let w = [-law.f[0], -law.f[1]];
                let load = w[0].hypot(w[1]);
                let attitude = if load > 0.0 && r[0].hypot(r[1]) > 0.0 {
                    (w[0] * r[1] - w[1] * r[0])
                        .atan2(w[0] * r[0] + w[1] * r[1])
                        .to_degrees()
                } else {
                    0.0
                };
                let (model, ratio) = match b.short() {
                    Some(g) => ("short", Some(r[0].hypot(r[1]) / g.radial_clearance)),
                    None => {
                        let delta = match &b.kind {
                            super::nonlinear_bearing::NonlinearKind::Clearance(c) => {
                                c.radial_clearance
                            }
                            _ => 0.0,
                        };
                        ("clearance", (delta > 0.0).then(|| r[0].hypot(r[1]) / delta))
                    }
                };
                BearingState {
                    node: b.node,
                    model,
                    eccentricity_ratio: ratio,
                    attitude_deg: attitude,
                    load_n: load,
                    y: r[0],
                    z: r[1],
                    coefficients: b.tangent(r, omega).into(),
                }
            })
            .collect();
        Equilibrium {
            omega,
            u,
            bearings,
            iterations,
        }
    }
}

impl Model {
    /// The initial state `[u; v]` of a run at spin `omega` on the implicit integrator. Without
    /// nonlinear bearings: [`crate::solve::initial_state`] of the piecewise system (the faults'
    /// forces are not in it). With them, the bearings carry the rotor, so the start is built on
    /// [`Model::equilibrium`]: `Equilibrium` is it at rest, `LinearSteadyState` adds the
    /// harmonic response of the model linearised there ([`Model::try_linear_matrices`]).
    pub fn fault_initial_state(
        &self,
        omega: f64,
        initial: &crate::solve::Initial,
    ) -> Result<Vec<f64>> {
        use crate::solve::Initial;
        if self.nonlinear_bearings.is_empty() {
            return Ok(
                self.state_with_stators(crate::solve::initial_state(&self.system(omega), initial)?)
            );
        }
        let n = self.ndof_with_stators();
        match initial {
            Initial::Zero | Initial::Given { .. } => {
                Ok(self
                    .state_with_stators(crate::solve::initial_state(&self.system(omega), initial)?))
            }
            Initial::Equilibrium => {
                let mut u = self.equilibrium(omega)?.u;
                u.resize(2 * n, 0.0);
                Ok(u)
            }
            Initial::LinearSteadyState => {
                let u = self.equilibrium(omega)?.u;
                let (d, k) = self.try_linear_matrices(omega, super::LinearSupport::Contact)?;
                let mut uh = crate::solve::modal::harmonic_amplitude(
                    &self.m,
                    &d,
                    &k,
                    omega,
                    &self.unbalance_force(omega),
                    "the model linearised at its equilibrium",
                )?;
                // The stators (uncoupled without contact) have no harmonic response.
                uh.resize(n, faer::c64::new(0.0, 0.0));
                let mut x: Vec<f64> = u.iter().zip(&uh).map(|(a, h)| a + h.re).collect();
                x.extend(uh.iter().map(|h| -omega * h.im));
                Ok(x)
            }
        }
    }
}
