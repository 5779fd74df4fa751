//! Certified reduction of a [`NonlinearSystem`]: run-ups (`Ω(t)`, gyroscopic `Ω(t)G`) and the
//! case's `[[fault]]` force elements on the implicit integrator.
//!
//! The boundary is every DOF a force element reads (pedestal laws and faults), every DOF an
//! unbalance loads and the recorded DOFs; they stay physical coordinates, so every element
//! acts on exactly the coordinates it acts on in the full model (its forces are the same
//! functions of them) and an unbalance stays a point load. With the Craig–Bampton basis `T`
//! of [`super::basis`]:
//!
//! ```text
//! M̃ = TᵀMT,  C̃ = TᵀCT,  K̃ = TᵀKT,  G̃ = TᵀGT (times Ω(t)),  f̃ = Tᵀf
//! ```
//!
//! **What is certified.** The structure as the elements see it: the boundary receptances
//! `H_r(ω) = (S(ω) + L_r(ω))⁻¹` (see [`super::certificate`]) at several speeds of the run
//! (`D = C + Ω_s G`), on the grid `kΩ_s/2` up to the Nyquist frequency of the largest speed,
//! in every regime of every piecewise-affine law and, for a smooth element (crack,
//! misalignment, rub, oil film), at its tangent `L = −∂f/∂q − iω ∂f/∂q̇` sampled at the start
//! state over 8 shaft angles, and for a contact element (a rub) also at its tangent in closed
//! contact ([`ForceElement::closed_states`]): the contact is usually open at the start. Every
//! closure rings the node on the contact's stiffness, so the band also reaches that ringing
//! ([`super::certificate::contact_frequency`]), as it reaches a piecewise law's. A smooth
//! element's force away from those tangents is not part of the certificate: it acts on
//! physical coordinates, so only the structure's receptance is in error, and that error is
//! what the certificate bounds. [`ModelInfo::certifies`] says this per run.

use std::sync::Arc;

use super::{project_system, ModelInfo, ModelKind, ReduceChoice, ReduceOptions, Reducer};
use crate::error::{Error, Result};
use crate::fault::{ClearanceCircle, ForceElement, ForceInput, ForceOutput, SwitchingLaw};
use crate::solve::implicit::{NonlinearSystem, UnbalanceLoad};
use crate::solve::PiecewiseSystem;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// Shaft angles at which a smooth element's tangent enters the certificate.
const TANGENT_ANGLES: usize = 8;

/// A force element acting on reduced coordinates: the wrapped element with its DOFs renumbered
/// (its forces and Jacobians are unchanged, they are local to its DOFs).
#[derive(Debug)]
struct Renumbered {
    inner: Arc<dyn ForceElement>,
    dofs: Vec<usize>,
    circle: Option<ClearanceCircle>,
}

impl ForceElement for Renumbered {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn dofs(&self) -> &[usize] {
        &self.dofs
    }
    fn initial_mode(&self, x: &ForceInput) -> usize {
        self.inner.initial_mode(x)
    }
    fn eval(&self, mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        self.inner.eval(mode, x, out)
    }
    fn n_events(&self) -> usize {
        self.inner.n_events()
    }
    fn events(&self, mode: usize, x: &ForceInput, g: &mut [f64]) {
        self.inner.events(mode, x, g)
    }
    fn next_mode(&self, mode: usize, event: usize, x: &ForceInput) -> usize {
        self.inner.next_mode(mode, event, x)
    }
    fn piecewise_affine(&self) -> bool {
        self.inner.piecewise_affine()
    }
    fn contact_force(&self, x: &ForceInput) -> Option<f64> {
        self.inner.contact_force(x)
    }
    fn clearance_circle(&self) -> Option<ClearanceCircle> {
        self.circle
    }
}

/// A reduced [`NonlinearSystem`] with its map back to the physical DOFs.
#[derive(Debug)]
pub struct ReducedNonlinear {
    /// The reduced system; its first `boundary.len()` coordinates are the boundary DOFs.
    pub system: NonlinearSystem,
    /// `u = T q` (n × r).
    pub t: Mat<f64>,
    /// Physical DOF of each boundary coordinate (ascending).
    pub boundary: Vec<usize>,
    pub info: ModelInfo,
    /// `(TᵀMT)⁻¹TᵀM` (r × n).
    projector: Mat<f64>,
}

impl ReducedNonlinear {
    /// The reduced coordinate of a physical boundary DOF.
    pub fn coordinate(&self, dof: usize) -> Option<usize> {
        self.boundary.binary_search(&dof).ok()
    }

    /// A full state `[u; u̇]` (2n) as a reduced one (2r): the M-orthogonal projection of both
    /// halves (exact for states in the basis' span).
    pub fn state(&self, x: &[f64]) -> Vec<f64> {
        let (p, n) = (&self.projector, self.t.nrows());
        let half = |u: &[f64]| -> Vec<f64> {
            (0..p.nrows())
                .map(|i| (0..n).map(|j| p[(i, j)] * u[j]).sum())
                .collect()
        };
        let mut out = half(&x[..n]);
        out.extend(half(&x[n..2 * n]));
        out
    }
}

/// What the certificate of a nonlinear reduction covers. The piecewise-affine laws among the
/// system's elements ([`ForceElement::switching_law`]) are certified in every regime; every
/// other element at its tangents.
#[derive(Debug, Clone)]
pub struct NonlinearReduceSpec<'a> {
    /// DOFs the run records (kept physical).
    pub record: &'a [usize],
    /// Speeds (rad/s, > 0) at which the certificate is computed; the largest sets the band.
    pub speeds: &'a [f64],
    /// Output samples per revolution at the largest speed (the band is half of it).
    pub samples_per_rev: usize,
    /// The start state (2n), where the smooth elements' tangents are sampled.
    pub x0: &'a [f64],
    /// Further systems the same basis must hold on (the other end of a continuation range),
    /// each certified at its own speed and start state. Their elements and unbalances must act
    /// on the same DOFs as the system's.
    pub also: &'a [CertifiedAt<'a>],
}

/// A further system a reduction's basis is certified on ([`NonlinearReduceSpec::also`]).
#[derive(Debug, Clone, Copy)]
pub struct CertifiedAt<'a> {
    pub system: &'a NonlinearSystem,
    /// Speed (rad/s, > 0).
    pub speed: f64,
    /// Its start state (2n).
    pub x0: &'a [f64],
}

/// The DOFs a reduction of `ns` keeps physical: every element's, every unbalance's and `record`.
fn boundary_of(ns: &NonlinearSystem, record: &[usize]) -> Vec<usize> {
    let mut keep: Vec<usize> = record.to_vec();
    for e in &ns.elements {
        keep.extend_from_slice(e.dofs());
    }
    for u in &ns.unbalances {
        keep.extend([u.dof_y, u.dof_z]);
    }
    keep.sort_unstable();
    keep.dedup();
    keep
}

/// The piecewise-affine laws among the elements of `ns`.
fn laws_of(ns: &NonlinearSystem) -> Vec<SwitchingLaw> {
    ns.elements
        .iter()
        .filter_map(|e| e.switching_law().cloned())
        .collect()
}

/// The model a nonlinear run uses under `opts`: the reduced system or `None` for the full one,
/// and what ran (with what is certified in [`ModelInfo::certifies`]).
pub fn choose_nonlinear(
    ns: &NonlinearSystem,
    spec: &NonlinearReduceSpec,
    opts: &ReduceOptions,
) -> Result<(Option<ReducedNonlinear>, ModelInfo)> {
    let n = ns.n();
    if opts.choice == ReduceChoice::Off {
        return Ok((None, ModelInfo::full(n, None)));
    }
    if let ReduceChoice::Auto = opts.choice {
        if opts.tol.is_nan() || opts.tol <= 0.0 {
            return Err(Error::input(format!(
                "--reduce-tol {}: must be positive",
                opts.tol
            )));
        }
    }
    // Every (system, speed, start) the certificate covers: the system at each speed, then the
    // further systems.
    let points: Vec<CertifiedAt> = spec
        .speeds
        .iter()
        .map(|&speed| CertifiedAt {
            system: ns,
            speed,
            x0: spec.x0,
        })
        .chain(spec.also.iter().copied())
        .collect();
    if spec.speeds.is_empty()
        || points
            .iter()
            .any(|p| !(p.speed.is_finite() && p.speed > 0.0))
    {
        return Err(Error::input(
            "reduction: the certificate needs positive speeds",
        ));
    }
    let top = points.iter().map(|p| p.speed).fold(0.0, f64::max);
    let keep = boundary_of(ns, spec.record);
    for p in spec.also {
        if p.system.n() != n || boundary_of(p.system, spec.record) != keep {
            let why = "the faults' DOFs change over the range: one basis cannot keep them all \
                       physical"
                .to_string();
            return match opts.choice {
                ReduceChoice::Auto => Ok((None, ModelInfo::full(n, Some(why)))),
                _ => Err(Error::input(format!("--reduce: {why}"))),
            };
        }
    }
    // The tangents and closed contacts of every system, each certified on every system.
    let mut tangents = Vec::new();
    let mut contacts = Vec::new();
    let mut ringing = 0.0f64;
    for (i, p) in points.iter().enumerate() {
        if points[..i].iter().any(|q| std::ptr::eq(q.system, p.system)) {
            continue;
        }
        tangents.extend(tangent_samples(p.system, p.x0, top));
        let c = closed_samples(p.system, top);
        ringing = ringing.max(super::certificate::contact_frequency(
            &p.system.m,
            &p.system.k,
            &c,
        ));
        contacts.extend(c);
    }
    let n_open = tangents.len();
    tangents.extend(contacts.iter().cloned());
    let laws = laws_of(ns);
    let systems: Vec<PiecewiseSystem> = points
        .iter()
        .map(|p| certificate_system(p.system, &laws_of(p.system), p.speed))
        .collect();
    // The damping residual blocks of C and G: with the discs' DOFs on the boundary (their
    // unbalance loads), the undamped fixed-interface modes alone leave a certificate floor
    // near 3e-6 that no mode count lowers; with the blocks it is 4e-8 (docs/validation.md).
    // Only the first system's basis is used; the others supply their side of the certificate.
    let mut damping = vec![&ns.c];
    if let Some(g) = &ns.gyro {
        damping.push(g);
    }
    // The grid of each speed reaches the band of the largest.
    let reducers = match systems
        .iter()
        .map(|sys| {
            let spr = (spec.samples_per_rev as f64 * top / sys.omega).ceil() as usize;
            Reducer::new_with(sys, &keep, spr, &tangents, ringing, &damping)
        })
        .collect::<Result<Vec<_>>>()
    {
        Ok(r) => r,
        Err(Error::Numerical(why)) if opts.choice == ReduceChoice::Auto => {
            return Ok((None, ModelInfo::full(n, Some(why))))
        }
        Err(e) => return Err(e),
    };
    let r0 = &reducers[0];
    let (nb, ni) = (r0.boundary().len(), r0.basis.n_interior());
    let worst = |m: usize, coarse: bool| -> Result<f64> {
        let t = r0.basis.transformation(m);
        let mut e = 0.0f64;
        for r in &reducers {
            e = e.max(r.certificate_of(&t, coarse)?.error);
        }
        Ok(e)
    };
    let modes = match opts.choice {
        ReduceChoice::Modes(m) => {
            if m > ni {
                return Err(Error::input(format!(
                    "--reduce {m}: the model has only {ni} interior DOFs (at most {ni} modes)"
                )));
            }
            m
        }
        _ => {
            let passes = |m: usize| -> Result<bool> {
                Ok(worst(m, true)? <= opts.tol && worst(m, false)? <= opts.tol)
            };
            let top = reducers
                .iter()
                .map(|r| r.top_frequency())
                .fold(0.0, f64::max);
            let guess = r0.basis.modes_below(top);
            match super::smallest_passing(n, nb, ni, guess, passes)? {
                Some(m) => m,
                None => {
                    let best = super::largest_tried(n, nb, ni)
                        .map(|m| worst(m, false))
                        .transpose()?;
                    let why = format!(
                        "no reduction of at most {} coordinates is certified below {:.1e} \
                         (best {:.1e})",
                        n / 2,
                        opts.tol,
                        best.unwrap_or(f64::INFINITY)
                    );
                    return Ok((None, ModelInfo::full(n, Some(why))));
                }
            }
        }
    };
    let t = r0.basis.transformation(modes);
    if opts.choice == ReduceChoice::Auto && t.ncols() >= n {
        // The boundary, the modes and the residual vectors of the tangents and of the damping
        // can fill the whole space on a small model (the 28-DOF crack rotor): that is the full
        // model in other coordinates, not a reduction.
        let why = format!(
            "the smallest certified basis spans the whole model ({} of {n} coordinates: the \
             boundary, {modes} interior mode{} and the residual vectors); nothing would be \
             dropped",
            t.ncols(),
            if modes == 1 { "" } else { "s" }
        );
        return Ok((None, ModelInfo::full(n, Some(why))));
    }
    let error = worst(modes, false)?;
    // The band certified: the run's resolution or the laws' ringing, whichever is higher.
    let band = reducers
        .iter()
        .map(|r| r.top_frequency())
        .fold(0.0, f64::max);
    let boundary = r0.boundary().to_vec();
    let system = project_nonlinear(ns, &t, &boundary);
    let mt = ns.m.as_ref() * &t;
    let projector = system.m.partial_piv_lu().solve(mt.transpose().to_owned());
    let rpm = |w: f64| w * 30.0 / std::f64::consts::PI;
    let lo = points.iter().map(|p| p.speed).fold(f64::INFINITY, f64::min);
    let smooth: Vec<&str> = ns
        .elements
        .iter()
        .filter(|e| e.switching_law().is_none())
        .map(|e| e.name())
        .collect();
    let speeds = match spec.speeds.len() {
        1 => "1 speed".to_string(),
        k => format!("{k} speeds"),
    };
    let at = match spec.also.len() {
        0 => speeds,
        k => format!(
            "{speeds} and on {k} further system{} with the same basis",
            if k == 1 { "" } else { "s" }
        ),
    };
    let range = match (rpm(lo).round(), rpm(top).round()) {
        (a, b) if a == b => format!("{a:.0} r/min"),
        (a, b) => format!("{a:.0}–{b:.0} r/min"),
    };
    let mut certifies = format!(
        "boundary receptances at {at} ({range}) up to {:.0} Hz",
        band / (2.0 * std::f64::consts::PI),
    );
    if !laws.is_empty() {
        certifies.push_str(&format!(
            ", every regime of the {} piecewise-affine laws",
            laws.len()
        ));
    }
    if !smooth.is_empty() {
        // A contact open at the start has a zero tangent there: say so rather than count none.
        let sampled = match n_open {
            0 => "with no tangent at the start (open there)".to_string(),
            k => format!(
                "at their tangent at the start over {TANGENT_ANGLES} shaft angles ({k} tangent \
                 sample{})",
                if k == 1 { "" } else { "s" }
            ),
        };
        certifies.push_str(&format!(
            "; {} {sampled}; their forces act on physical coordinates",
            smooth.join(", "),
        ));
    }
    if !contacts.is_empty() {
        certifies.push_str(&format!(
            "; closed contact at {} tangent samples, the band reaching its ringing at {:.0} Hz",
            contacts.len(),
            ringing / (2.0 * std::f64::consts::PI)
        ));
    }
    let info = ModelInfo {
        kind: ModelKind::Reduced,
        coordinates: t.ncols(),
        certified_error: error,
        interior_modes: Some(modes),
        reason: None,
        certifies: Some(certifies),
    };
    Ok((
        Some(ReducedNonlinear {
            system,
            t,
            boundary,
            info: info.clone(),
            projector,
        }),
        info,
    ))
}

/// The constant-speed linear structure of `ns` at `omega` with the laws `laws`, the unbalance
/// load at that speed and the constant load: what the certificate compares at one speed.
fn certificate_system(ns: &NonlinearSystem, laws: &[SwitchingLaw], omega: f64) -> PiecewiseSystem {
    let n = ns.n();
    let mut d = ns.c.clone();
    if let Some(g) = &ns.gyro {
        d += g * faer::Scale(omega);
    }
    let mut f_harmonic = vec![c64::new(0.0, 0.0); n];
    for u in &ns.unbalances {
        // m r Ω² (cos(Ωt + β), sin(Ωt + β)) = Re(m r Ω² e^{iβ} (1, −i) e^{iΩt}).
        let a = c64::new(u.phase.cos(), u.phase.sin()) * (u.mr * omega * omega);
        f_harmonic[u.dof_y] += a;
        f_harmonic[u.dof_z] += a * c64::new(0.0, -1.0);
    }
    if let Some((_, fh)) = &ns.harmonic {
        for (f, h) in f_harmonic.iter_mut().zip(fh) {
            *f += h;
        }
    }
    PiecewiseSystem {
        m: ns.m.clone(),
        d,
        k: ns.k.clone(),
        laws: laws.to_vec(),
        omega,
        f_harmonic,
        f_const: ns.f_const.clone(),
    }
}

/// The tangents of every contact element in closed contact ([`ForceElement::closed_states`]):
/// at rest there, at shaft angle 0 and spin `omega`.
fn closed_samples(ns: &NonlinearSystem, omega: f64) -> Vec<Vec<(usize, usize, f64, f64)>> {
    let mut out = Vec::new();
    for e in &ns.elements {
        for q in e.closed_states() {
            let qd = vec![0.0; q.len()];
            out.extend(tangent_at(e.as_ref(), &q, &qd, 0.0, omega));
        }
    }
    out
}

/// The tangent `(dof_i, dof_j, −∂f_i/∂q_j, −∂f_i/∂q̇_j)` of `e` at its DOFs' `q`, `q̇` and shaft
/// angle `phi`, in the mode holding there; `None` where it is zero (an open contact) or not
/// finite.
fn tangent_at(
    e: &dyn ForceElement,
    q: &[f64],
    qd: &[f64],
    phi: f64,
    omega: f64,
) -> Option<Vec<(usize, usize, f64, f64)>> {
    let d = e.dofs();
    let m = d.len();
    let x = ForceInput {
        t: phi / omega,
        phi,
        omega,
        q,
        qd,
    };
    let (mut f, mut dq, mut dqd) = (vec![0.0; m], vec![0.0; m * m], vec![0.0; m * m]);
    let mode = e.initial_mode(&x);
    e.eval(
        mode,
        &x,
        &mut ForceOutput {
            f: &mut f,
            dfdq: &mut dq,
            dfdqd: &mut dqd,
        },
    );
    let jac = || dq.iter().chain(&dqd);
    if jac().all(|v| *v == 0.0) || !jac().all(|v| v.is_finite()) {
        return None;
    }
    let mut s = Vec::with_capacity(m * m);
    for i in 0..m {
        for j in 0..m {
            s.push((d[i], d[j], -dq[i * m + j], -dqd[i * m + j]));
        }
    }
    Some(s)
}

/// The tangents `(dof_i, dof_j, −∂f_i/∂q_j, −∂f_i/∂q̇_j)` of every smooth element at the start
/// state `x0`, over [`TANGENT_ANGLES`] shaft angles at spin `omega`; all-zero samples (an open
/// contact) are dropped.
fn tangent_samples(
    ns: &NonlinearSystem,
    x0: &[f64],
    omega: f64,
) -> Vec<Vec<(usize, usize, f64, f64)>> {
    let n = ns.n();
    let mut out = Vec::new();
    for e in ns.elements.iter().filter(|e| e.switching_law().is_none()) {
        let d = e.dofs();
        let q: Vec<f64> = d
            .iter()
            .map(|&i| x0.get(i).copied().unwrap_or(0.0))
            .collect();
        let qd: Vec<f64> = d
            .iter()
            .map(|&i| x0.get(n + i).copied().unwrap_or(0.0))
            .collect();
        for a in 0..TANGENT_ANGLES {
            let phi = 2.0 * std::f64::consts::PI * a as f64 / TANGENT_ANGLES as f64;
            out.extend(tangent_at(e.as_ref(), &q, &qd, phi, omega));
        }
    }
    out
}

/// `ns` projected on `t` (first columns: the unit vectors of `boundary`), its elements and
/// unbalances renumbered to the boundary coordinates.
pub fn project_nonlinear(
    ns: &NonlinearSystem,
    t: &Mat<f64>,
    boundary: &[usize],
) -> NonlinearSystem {
    let coord = |d: usize| {
        boundary
            .binary_search(&d)
            .expect("element DOF on the boundary")
    };
    let proj = |a: &Mat<f64>| t.transpose() * a * t;
    // The matrices and loads through the piecewise projection (same symmetrisation of M).
    let ps = PiecewiseSystem {
        m: ns.m.clone(),
        d: ns.c.clone(),
        k: ns.k.clone(),
        laws: vec![],
        omega: 0.0,
        f_harmonic: ns
            .harmonic
            .as_ref()
            .map(|(_, f)| f.clone())
            .unwrap_or_else(|| vec![c64::new(0.0, 0.0); ns.n()]),
        f_const: ns.f_const.clone(),
    };
    let red = project_system(&ps, t, boundary);
    let elements = ns
        .elements
        .iter()
        .map(|e| {
            Arc::new(Renumbered {
                inner: e.clone(),
                dofs: e.dofs().iter().map(|&d| coord(d)).collect(),
                circle: e.clearance_circle().and_then(|c| {
                    let y = boundary.binary_search(&c.dofs[0]).ok()?;
                    let z = boundary.binary_search(&c.dofs[1]).ok()?;
                    Some(ClearanceCircle { dofs: [y, z], ..c })
                }),
            }) as Arc<dyn ForceElement>
        })
        .collect();
    NonlinearSystem {
        m: red.m,
        c: red.d,
        k: red.k,
        gyro: ns.gyro.as_ref().map(proj),
        speed: ns.speed.clone(),
        unbalances: ns
            .unbalances
            .iter()
            .map(|u| UnbalanceLoad {
                dof_y: coord(u.dof_y),
                dof_z: coord(u.dof_z),
                ..*u
            })
            .collect(),
        harmonic: ns.harmonic.as_ref().map(|(w, _)| (*w, red.f_harmonic)),
        f_const: red.f_const,
        elements,
    }
}
