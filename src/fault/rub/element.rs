//! The rub-impact force element: a rigid stator ring of radial clearance `δ` around a shaft
//! node, radial penalty contact with damping on the radial velocity, and regularised Coulomb
//! friction against the slip velocity of the contact point.
//!
//! **Geometry.** With the rotor centre `(y, z)` and the stator centre `(y_s, z_s)`,
//! `d = (y − y_s, z − z_s)`, `r = |d|`, the outward normal `n = d / r` and the tangent
//! `t = (−n_z, n_y)` (`n` turned by +90°, the sense y → z of forward whirl and of the spin
//! `Ω > 0`, the unbalance convention `F = m ε Ω² (cos φ, sin φ)`). The penetration is
//! `e = r − δ`, its rate `ṙ = n·ḋ`, and the whirl velocity of the centre along the tangent
//! `v_t = t·ḋ = (d_y ż − d_z ẏ) / r`.
//!
//! **Normal force.** While `e > 0`, `N = k_c e + c_c ṙ` (Kelvin–Voigt on the radial motion
//! only), clamped at `N ≥ 0`: a stator never pulls the rotor.
//!
//! **Friction.** The rotor surface at the contact point moves at `v_t + Ω R` along `t` (`R` the
//! contact radius), the stator is at rest, so the slip velocity is `v_s = v_t + Ω R`, and the
//! Coulomb force on the rotor is `−μ N sgn(v_s) t`. The sign function is regularised as
//! `tanh(v_s / v_ε)` ([`RubElement::slip_velocity`], default [`DEFAULT_SLIP_VELOCITY`]): for
//! `|v_s| ≥ 3 v_ε` the friction is within 0.5 % of Coulomb's; below, the contact sticks
//! through a stiff tangential damper of slope `μ N / v_ε`, which carries stick–slip and the
//! rolling contact of dry-friction whip (`v_s → 0`, backward whirl at `v_t = −Ω R`).
//!
//! The force on the rotor is `f = −N n − μ N s t`, `s = tanh(v_s / v_ε)`.
//!
//! **Modes** (so the integrator locates every impact and lift-off, and the force is smooth
//! inside each mode): 0 open (`e ≤ 0`, no force), 1 closed (`e > 0`, `N > 0`), 2 penetrated but
//! separating fast enough that `k_c e + c_c ṙ ≤ 0` (no force; reached only with `c_c > 0`).
//! Events: mode 0 `g = δ − r` → 1; mode 1 `g₀ = e` → 0, `g₁ = N` → 2; mode 2 `g₀ = e` → 0,
//! `g₁ = −(k_c e + c_c ṙ)` → 1.
//!
//! **Jacobian** (mode 1; closed form, tested against finite differences), with
//! `∂n/∂d = t tᵀ / r`, `∂t/∂d = −n tᵀ / r`, `∂ṙ/∂d = v_t tᵀ / r`, `∂v_t/∂d = −ṙ tᵀ / r`,
//! `s' = (1 − s²) / v_ε`:
//!
//! ```text
//! ∂N/∂d = k_c nᵀ + c_c v_t tᵀ / r,              ∂N/∂ḋ = c_c nᵀ
//! ∂f/∂d = −(n + μ s t) ∂N/∂d − (N / r) t tᵀ + (μ N s / r) n tᵀ + (μ N s' ṙ / r) t tᵀ
//! ∂f/∂ḋ = −(n + μ s t) c_c nᵀ − μ N s' t tᵀ
//! ```
//!
//! **Flexible stator** ([`RubElement::with_stator`], [`super::Stator`]): the element reads the
//! stator's `(y_s, z_s)` too, `d = (y − y_s − y_0, z − z_s − z_0)` with `(y_0, z_0)` the
//! offset, and the slip velocity is that of the rotor surface relative to the (non-spinning)
//! stator, `t·ḋ + Ω R`. The stator carries the reaction `−f`; with `d = q_r − q_s` the
//! Jacobian blocks are `∂f/∂q_r = J`, `∂f/∂q_s = −J` on the rotor and their negatives on the
//! stator (the same for `q̇`).
//!
//! Sources: the model is that of Muszynska, *Rotordynamics* (CRC 2005), ch. 5 (rotor-to-stator
//! rub), and Choy & Padovan, "Non-linear transient analysis of rotor-casing rub events", J.
//! Sound Vib. 113 (1987) 529–545; the friction regularisation is the usual smooth Coulomb law
//! (e.g. Pennestrì et al., Nonlinear Dyn. 83 (2016), review of friction models).

use crate::fault::{ClearanceCircle, ForceElement, ForceInput, ForceOutput};

/// Default regularisation velocity `v_ε` of the friction law (m/s).
pub const DEFAULT_SLIP_VELOCITY: f64 = 1e-3;

/// Open: no contact.
pub const OPEN: usize = 0;
/// Closed: in contact, pushing.
pub const CLOSED: usize = 1;
/// Penetrated but the damped normal force would pull: no force.
pub const LIFTING: usize = 2;

/// The rub between a shaft node and a rigid stator (see the module documentation).
#[derive(Debug, Clone)]
pub struct RubElement {
    name: String,
    /// Global DOFs `[y, z]` of the node, then `[y_s, z_s]` of a flexible stator.
    dofs: Vec<usize>,
    /// Radial clearance δ (m).
    pub clearance: f64,
    /// Contact stiffness `k_c` (N/m) and damping `c_c` (N·s/m).
    pub stiffness: f64,
    pub damping: f64,
    /// Coulomb coefficient μ.
    pub friction: f64,
    /// Stator centre `(y_0, z_0)` at rest (m).
    pub offset: [f64; 2],
    /// Contact radius `R` (m).
    pub radius: f64,
    /// Regularisation velocity `v_ε` (m/s).
    pub slip_velocity: f64,
}

/// The contact kinematics at one state.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics {
    /// Distance of the rotor centre from the stator centre (m).
    pub r: f64,
    /// Outward normal and tangent.
    pub n: [f64; 2],
    pub t: [f64; 2],
    /// Penetration `r − δ` (m), radial and tangential velocity (m/s).
    pub e: f64,
    pub rdot: f64,
    pub vt: f64,
    /// Slip velocity `v_t + Ω R` (m/s).
    pub slip: f64,
    /// Undamped-clamped normal force `k_c e + c_c ṙ` (N; may be negative).
    pub n_raw: f64,
}

impl RubElement {
    /// A rub at the node whose `y, z` DOFs are `dofs`; parameters as in the fields.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: impl Into<String>,
        dofs: [usize; 2],
        clearance: f64,
        stiffness: f64,
        damping: f64,
        friction: f64,
        offset: [f64; 2],
        radius: f64,
    ) -> Self {
        RubElement {
            name: name.into(),
            dofs: dofs.to_vec(),
            clearance,
            stiffness,
            damping,
            friction,
            offset,
            radius,
            slip_velocity: DEFAULT_SLIP_VELOCITY,
        }
    }

    /// The same rub on a flexible stator whose global DOFs are `stator = [y_s, z_s]`
    /// (module documentation).
    pub fn with_stator(mut self, stator: [usize; 2]) -> Self {
        self.dofs.truncate(2);
        self.dofs.extend_from_slice(&stator);
        self
    }

    /// True when the element reads a flexible stator's DOFs.
    pub fn has_stator(&self) -> bool {
        self.dofs.len() == 4
    }

    /// The contact kinematics at `x` (`q = [y, z]`, `q̇ = [ẏ, ż]`, then `[y_s, z_s]` and
    /// their rates with a flexible stator).
    pub fn kinematics(&self, x: &ForceInput) -> Kinematics {
        let (qr, vr) = if self.has_stator() {
            (
                [x.q[0] - x.q[2], x.q[1] - x.q[3]],
                [x.qd[0] - x.qd[2], x.qd[1] - x.qd[3]],
            )
        } else {
            ([x.q[0], x.q[1]], [x.qd[0], x.qd[1]])
        };
        let dy = qr[0] - self.offset[0];
        let dz = qr[1] - self.offset[1];
        let r = dy.hypot(dz);
        // At the stator centre the normal is undefined and no contact is possible (δ > 0).
        let n = if r > 0.0 {
            [dy / r, dz / r]
        } else {
            [1.0, 0.0]
        };
        let t = [-n[1], n[0]];
        let rdot = n[0] * vr[0] + n[1] * vr[1];
        let vt = t[0] * vr[0] + t[1] * vr[1];
        let e = r - self.clearance;
        Kinematics {
            r,
            n,
            t,
            e,
            rdot,
            vt,
            slip: vt + x.omega * self.radius,
            n_raw: self.stiffness * e + self.damping * rdot,
        }
    }

    /// The normal contact force `N ≥ 0` (N) at `x`: a function of the state alone (the modes
    /// follow the state).
    pub fn normal_force(&self, x: &ForceInput) -> f64 {
        let k = self.kinematics(x);
        if k.e > 0.0 {
            k.n_raw.max(0.0)
        } else {
            0.0
        }
    }

    fn mode_at(&self, k: &Kinematics) -> usize {
        if k.e <= 0.0 {
            OPEN
        } else if k.n_raw > 0.0 {
            CLOSED
        } else {
            LIFTING
        }
    }
}

impl ForceElement for RubElement {
    fn name(&self) -> &str {
        &self.name
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn initial_mode(&self, x: &ForceInput) -> usize {
        self.mode_at(&self.kinematics(x))
    }

    fn eval(&self, mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        if mode != CLOSED {
            return;
        }
        let kin = self.kinematics(x);
        let Kinematics {
            r,
            n,
            t,
            rdot,
            vt,
            slip,
            n_raw: nf,
            ..
        } = kin;
        let (kc, cc, mu) = (self.stiffness, self.damping, self.friction);
        let s = (slip / self.slip_velocity).tanh();
        let sp = (1.0 - s * s) / self.slip_velocity;
        // Force direction per unit N: a = n + μ s t.
        let a = [n[0] + mu * s * t[0], n[1] + mu * s * t[1]];
        let f = [-nf * a[0], -nf * a[1]];
        let r = r.max(f64::MIN_POSITIVE);
        // ∂N/∂d and ∂N/∂ḋ.
        let dn_dq = [
            kc * n[0] + cc * vt * t[0] / r,
            kc * n[1] + cc * vt * t[1] / r,
        ];
        let dn_dv = [cc * n[0], cc * n[1]];
        let (mut jq, mut jv) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
        for i in 0..2 {
            for j in 0..2 {
                let tt = t[i] * t[j];
                jq[i][j] = -a[i] * dn_dq[j] - nf / r * tt
                    + mu * nf * s / r * n[i] * t[j]
                    + mu * nf * sp * rdot / r * tt;
                jv[i][j] = -a[i] * dn_dv[j] - mu * nf * sp * tt;
            }
        }
        // Rotor block (+1) and, with a stator, its DOFs (−1) in d = q_r − q_s; the stator
        // carries −f.
        let m = self.dofs.len();
        let sign = |i: usize| if i < 2 { 1.0 } else { -1.0 };
        for i in 0..m {
            out.f[i] += sign(i) * f[i % 2];
            for j in 0..m {
                let sg = sign(i) * sign(j);
                out.dfdq[i * m + j] += sg * jq[i % 2][j % 2];
                out.dfdqd[i * m + j] += sg * jv[i % 2][j % 2];
            }
        }
    }

    fn n_events(&self) -> usize {
        2
    }

    fn events(&self, mode: usize, x: &ForceInput, g: &mut [f64]) {
        let k = self.kinematics(x);
        match mode {
            OPEN => {
                g[0] = -k.e;
                g[1] = f64::INFINITY;
            }
            CLOSED => {
                g[0] = k.e;
                // Without damping N = k_c e vanishes with e: one event (g₀) suffices.
                g[1] = if self.damping > 0.0 {
                    k.n_raw
                } else {
                    f64::INFINITY
                };
            }
            _ => {
                g[0] = k.e;
                g[1] = -k.n_raw;
            }
        }
    }

    fn next_mode(&self, mode: usize, event: usize, x: &ForceInput) -> usize {
        match (mode, event) {
            (OPEN, _) => {
                // Entering at e = 0: N = c_c ṙ, pushing unless the rotor grazes outward-still.
                if self.kinematics(x).n_raw >= 0.0 || self.damping == 0.0 {
                    CLOSED
                } else {
                    LIFTING
                }
            }
            (_, 0) => OPEN,
            (CLOSED, _) => LIFTING,
            _ => CLOSED,
        }
    }

    fn contact_force(&self, x: &ForceInput) -> Option<f64> {
        Some(self.normal_force(x))
    }

    fn clearance_circle(&self) -> Option<ClearanceCircle> {
        Some(ClearanceCircle {
            dofs: [self.dofs[0], self.dofs[1]],
            centre: self.offset,
            radius: self.clearance,
            moves_with: self.has_stator().then_some([2, 3]),
        })
    }

    /// The rotor on the stator at `CLOSED_DIRECTIONS` angles, pressed in by
    /// `CLOSED_DEPTH` of the clearance (a flexible stator at rest).
    fn closed_states(&self) -> Vec<Vec<f64>> {
        let r = self.clearance * (1.0 + CLOSED_DEPTH);
        (0..CLOSED_DIRECTIONS)
            .map(|a| {
                let th = 2.0 * std::f64::consts::PI * a as f64 / CLOSED_DIRECTIONS as f64;
                let mut q = vec![0.0; self.dofs.len()];
                q[0] = self.offset[0] + r * th.cos();
                q[1] = self.offset[1] + r * th.sin();
                q
            })
            .collect()
    }
}

/// Directions of contact at which a rub's closed tangent is sampled ([`RubElement::closed_states`]).
pub const CLOSED_DIRECTIONS: usize = 8;

/// Penetration of a closed sample state, as a fraction of the clearance: deep enough to be in
/// contact, shallow enough that the contact stiffness dominates the tangent.
pub const CLOSED_DEPTH: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;

    /// Every closed sample state is in contact (the closed mode, a positive normal force),
    /// on the clearance circle pressed in by `CLOSED_DEPTH`, with and without a stator.
    #[test]
    fn closed_states_are_in_contact() {
        let plain = RubElement::new("rub", [4, 5], 3.5e-4, 8e5, 20.0, 0.05, [1e-5, -2e-5], 0.04);
        let flexible = plain.clone().with_stator([8, 9]);
        for rub in [plain, flexible] {
            let states = rub.closed_states();
            assert_eq!(states.len(), CLOSED_DIRECTIONS);
            for q in &states {
                assert_eq!(q.len(), rub.dofs().len());
                let qd = vec![0.0; q.len()];
                let x = ForceInput {
                    t: 0.0,
                    phi: 0.0,
                    omega: 300.0,
                    q,
                    qd: &qd,
                };
                let k = rub.kinematics(&x);
                assert!((k.e - CLOSED_DEPTH * rub.clearance).abs() < 1e-12 * rub.clearance);
                assert_eq!(rub.initial_mode(&x), CLOSED);
                assert!(rub.normal_force(&x) > 0.0);
            }
        }
    }
}
