//! The breathing crack as a force element on the 8 DOFs of its shaft element.
//!
//! **What loses stiffness.** The element's bending stiffness: its plane matrix `k₄` (Timoshenko,
//! `[v_A, φ_A, v_B, φ_B]`, [`crate::model::element::plane_matrices`]) acts on the `ξ`–x and
//! `η`–x bending planes of the rotating crack frame; the open crack scales it by `(1 − dk_ξ)` and
//! `(1 − dk_η)`. Mass, gyroscopic terms, Rayleigh damping (`β K` uses the healthy shaft) and the
//! shear parameter `Φ` inside `k₄` are unchanged (with shear on, the whole `k₄` is scaled, i.e.
//! bending and shear flexibility alike; with shear off it is exactly `EI → EI(1 − dk)`).
//!
//! **Fixed frame.** The crack-edge normal is `e_ξ = (cos ψ, sin ψ)` in `(y, z)`, with
//! `ψ = φ + β₁ + angle`, `φ` the rotor angle, `β₁` the phase of the first unbalance (the
//! convention of `F = m r Ω² (cos(φ+β), sin(φ+β))`), `e_η = (−sin ψ, cos ψ)`. Per plane DOF `i`
//! of `k₄` the node pair `p_i = (v_y, v_z)` is `(y, z)` for translations and the slopes
//! `(θz, −θy)` for rotations, so the loss is
//!
//! ```text
//! ΔK(ψ) = k₄ ⊗ D(ψ),   D(ψ) = dk_ξ e_ξ e_ξᵀ + dk_η e_η e_ηᵀ
//!       = (dk_ξ + dk_η)/2 · I + (dk_ξ − dk_η)/2 · [[cos 2ψ, sin 2ψ], [sin 2ψ, −cos 2ψ]],
//! f = +h · ΔK(ψ) q
//! ```
//!
//! with the breathing function `0 ≤ h ≤ 1` (1: fully open): `f` is on the right-hand side, so
//! together with the healthy `−K q` of the assembly the element acts as `−(K − h ΔK) q`.
//!
//! **Breathing.** The crack is open when its mouth is in tension. The bending strain at the
//! surface point of direction `n` is `−R n·κ`, `κ` the curvature vector `(y'', z'')`; the
//! element's mean curvature is exactly `κ̄ = Δs/L`, `Δs = s_B − s_A` the difference of the
//! nodal slopes (section rotations) `s = (θz, −θy)` (for the cubic `v` of the element,
//! `∫ v'' dx = v'(L) − v'(0)`). Hence, with `response` breathing (the default),
//!
//! * Gasch hinge: open while `e_ξ·Δs < 0` (mode 1), shut while `e_ξ·Δs ≥ 0` (mode 0); the event
//!   function is `∓ e_ξ·Δs`;
//! * Mayes cosine: `h = (1 − e_ξ·Δs/|Δs|)/2`, i.e. `(1 + cos θ)/2` with `θ` the angle between
//!   the crack mouth and the most stretched fibre (`h = 1/2` at `Δs = 0`).
//!
//! With `angle` breathing the most stretched fibre is taken as the bottom one (weight-dominated
//! sag, `n = −e_y`): Gasch open while `cos ψ < 0`, Mayes `h = (1 − cos ψ)/2` (Gasch 1976;
//! Mayes & Davies 1984).
//!
//! **Jacobian.** `∂f/∂q = h ΔK + (ΔK q) (∂h/∂q)ᵀ`, with `∂h/∂q = 0` for the hinge and the
//! angle law and, for the response Mayes law, `∂h/∂Δs = −(e_ξ − (e_ξ·ŝ) ŝ)/(2|Δs|)`,
//! `ŝ = Δs/|Δs|`; the force does not depend on `q̇`.

use super::{Breathing, BreathingLaw};
use crate::fault::{ForceElement, ForceInput, ForceOutput};

/// Position of the plane DOF `i` of `k₄` in the element vector for the y-plane `(y, θz)` and the
/// z-plane `(z, θy)`, and the sign taking `θy` to the slope `dz/dx = −θy`.
const Y_PLANE: [usize; 4] = [0, 3, 4, 7];
const Z_PLANE: [usize; 4] = [1, 2, 5, 6];
const Z_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// A breathing crack on one shaft element (module documentation).
#[derive(Debug, Clone)]
pub struct CrackElement {
    name: String,
    dofs: Vec<usize>,
    /// The element's plane bending stiffness `k₄` (N/m, N, N·m).
    k4: [[f64; 4]; 4],
    dk_xi: f64,
    dk_eta: f64,
    law: BreathingLaw,
    breathing: Breathing,
    /// `β₁ + angle` (rad).
    angle: f64,
}

impl CrackElement {
    /// A crack on the element whose 8 global DOFs (`[y, z, θy, θz]` of its left then right
    /// node) start at `first_dof`, with plane stiffness `k4`, losses `dk_xi`, `dk_eta` and the
    /// crack-normal angle `angle` (rad) relative to `φ = 0`.
    pub fn new(
        name: String,
        first_dof: usize,
        k4: [[f64; 4]; 4],
        (dk_xi, dk_eta): (f64, f64),
        law: BreathingLaw,
        breathing: Breathing,
        angle: f64,
    ) -> Self {
        CrackElement {
            name,
            dofs: (first_dof..first_dof + 8).collect(),
            k4,
            dk_xi,
            dk_eta,
            law,
            breathing,
            angle,
        }
    }

    /// The loss ratios `(dk_ξ, dk_η)`.
    pub fn losses(&self) -> (f64, f64) {
        (self.dk_xi, self.dk_eta)
    }

    /// `e_ξ` at rotor angle `phi`.
    fn normal(&self, phi: f64) -> [f64; 2] {
        let (s, c) = (phi + self.angle).sin_cos();
        [c, s]
    }

    /// `Δs = s_B − s_A`, slopes `(θz, −θy)`.
    fn slope_jump(q: &[f64]) -> [f64; 2] {
        [q[7] - q[3], -(q[6] - q[2])]
    }

    /// `∂Δs/∂q` as two sparse rows: (index, coefficient).
    const SLOPE_JUMP_ROWS: [[(usize, f64); 2]; 2] = [[(7, 1.0), (3, -1.0)], [(6, -1.0), (2, 1.0)]];

    /// The fixed-frame loss matrix `ΔK(ψ)` (8×8, row-major).
    pub fn loss_matrix(&self, phi: f64) -> [[f64; 8]; 8] {
        let e = self.normal(phi);
        let t = [-e[1], e[0]];
        let mut d = [[0.0; 2]; 2];
        for a in 0..2 {
            for b in 0..2 {
                d[a][b] = self.dk_xi * e[a] * e[b] + self.dk_eta * t[a] * t[b];
            }
        }
        let pos = |plane: usize, i: usize| {
            if plane == 0 {
                (Y_PLANE[i], 1.0)
            } else {
                (Z_PLANE[i], Z_SIGN[i])
            }
        };
        let mut out = [[0.0; 8]; 8];
        for i in 0..4 {
            for j in 0..4 {
                for (a, row) in d.iter().enumerate() {
                    for (b, &dab) in row.iter().enumerate() {
                        let (r, sr) = pos(a, i);
                        let (c, sc) = pos(b, j);
                        out[r][c] += self.k4[i][j] * dab * sr * sc;
                    }
                }
            }
        }
        out
    }

    /// The open fraction `h` in `mode` and its gradient `∂h/∂q` (8).
    pub fn breathing_at(&self, mode: usize, phi: f64, q: &[f64]) -> (f64, [f64; 8]) {
        let mut grad = [0.0; 8];
        let e = self.normal(phi);
        let h = match (self.law, self.breathing) {
            (BreathingLaw::Gasch, _) => mode as f64,
            (BreathingLaw::Mayes, Breathing::Angle) => 0.5 * (1.0 - e[0]),
            (BreathingLaw::Mayes, Breathing::Response) => {
                let ds = Self::slope_jump(q);
                let n = ds[0].hypot(ds[1]);
                if n == 0.0 {
                    0.5
                } else {
                    let sh = [ds[0] / n, ds[1] / n];
                    let c = e[0] * sh[0] + e[1] * sh[1];
                    for (a, row) in Self::SLOPE_JUMP_ROWS.iter().enumerate() {
                        let dh = -(e[a] - c * sh[a]) / (2.0 * n);
                        for &(k, coef) in row {
                            grad[k] += dh * coef;
                        }
                    }
                    0.5 * (1.0 - c)
                }
            }
        };
        (h, grad)
    }

    /// The hinge criterion `c`: open while `c < 0`.
    fn opening(&self, x: &ForceInput) -> f64 {
        let e = self.normal(x.phi);
        match self.breathing {
            Breathing::Response => {
                let ds = Self::slope_jump(x.q);
                e[0] * ds[0] + e[1] * ds[1]
            }
            Breathing::Angle => e[0],
        }
    }
}

impl ForceElement for CrackElement {
    fn name(&self) -> &str {
        &self.name
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn initial_mode(&self, x: &ForceInput) -> usize {
        match self.law {
            BreathingLaw::Gasch => usize::from(self.opening(x) < 0.0),
            BreathingLaw::Mayes => 0,
        }
    }

    fn eval(&self, mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        let dk = self.loss_matrix(x.phi);
        let (h, grad) = self.breathing_at(mode, x.phi, x.q);
        let mut dkq = [0.0; 8];
        for (i, row) in dk.iter().enumerate() {
            dkq[i] = row.iter().zip(x.q).map(|(a, b)| a * b).sum();
        }
        for i in 0..8 {
            out.f[i] += h * dkq[i];
            for j in 0..8 {
                out.dfdq[i * 8 + j] += h * dk[i][j] + dkq[i] * grad[j];
            }
        }
    }

    fn n_events(&self) -> usize {
        match self.law {
            BreathingLaw::Gasch => 1,
            BreathingLaw::Mayes => 0,
        }
    }

    fn events(&self, mode: usize, x: &ForceInput, g: &mut [f64]) {
        if self.law == BreathingLaw::Gasch {
            let c = self.opening(x);
            g[0] = if mode == 1 { -c } else { c };
        } else {
            g.fill(f64::INFINITY);
        }
    }

    fn next_mode(&self, mode: usize, _event: usize, _x: &ForceInput) -> usize {
        1 - mode.min(1)
    }
}
