//! The misaligned coupling as a force element on `[y, z, θy, θz]` of its node (the model and
//! its formulas: the parent module's documentation).

use crate::fault::{ForceElement, ForceInput, ForceOutput};

/// A misaligned flexible coupling (see [`super`]).
#[derive(Debug, Clone)]
pub struct MisalignmentElement {
    name: String,
    dofs: Vec<usize>,
    /// Lateral and bending stiffness (N/m, N·m/rad).
    k_c: f64,
    k_a: f64,
    /// Offset (m), tilt (rad), direction γ (rad).
    offset: f64,
    tilt: f64,
    direction: f64,
}

impl MisalignmentElement {
    /// A coupling at the node whose `[y, z, θy, θz]` start at `first_dof`.
    pub fn new(
        name: String,
        first_dof: usize,
        (k_c, k_a): (f64, f64),
        (offset, tilt, direction): (f64, f64, f64),
    ) -> Self {
        MisalignmentElement {
            name,
            dofs: (first_dof..first_dof + 4).collect(),
            k_c,
            k_a,
            offset,
            tilt,
            direction,
        }
    }

    /// Centre of the floating member `c(ψ)` (m, in `(y, z)`).
    pub fn centre(&self, psi: f64) -> [f64; 2] {
        let g = self.direction;
        let s = self.offset * (psi - g).cos();
        [s * psi.cos(), s * psi.sin()]
    }

    /// Tilt of the floating member `τ(ψ)` (rad, slopes `(dy/dx, dz/dx)`): `(α/2) e^{iγ}
    /// [1 + (w − r)/(1 − r w)]`, `w = e^{2i(ψ−γ)}`, `r = tan²(α/2)`.
    pub fn tilt(&self, psi: f64) -> [f64; 2] {
        let a = self.tilt;
        let r = (0.5 * a).tan().powi(2);
        let (ws, wc) = (2.0 * (psi - self.direction)).sin_cos();
        // (w − r)/(1 − r w) with w = wc + i ws.
        let (nr, ni) = (wc - r, ws);
        let (dr, di) = (1.0 - r * wc, -r * ws);
        let den = dr * dr + di * di;
        let (qr, qi) = ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den);
        let (gs, gc) = self.direction.sin_cos();
        let (br, bi) = (1.0 + qr, qi);
        let h = 0.5 * a;
        [h * (gc * br - gs * bi), h * (gc * bi + gs * br)]
    }
}

impl ForceElement for MisalignmentElement {
    fn name(&self) -> &str {
        &self.name
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn eval(&self, _mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        let c = self.centre(x.phi);
        let tau = self.tilt(x.phi);
        let q = x.q;
        // q = [y, z, θy, θz]; slopes (θz, −θy).
        out.f[0] += self.k_c * (c[0] - q[0]);
        out.f[1] += self.k_c * (c[1] - q[1]);
        let my = self.k_a * (tau[0] - q[3]);
        let mz = self.k_a * (tau[1] + q[2]);
        out.f[3] += my;
        out.f[2] -= mz;
        out.dfdq[0] -= self.k_c;
        out.dfdq[4 + 1] -= self.k_c;
        out.dfdq[2 * 4 + 2] -= self.k_a;
        out.dfdq[3 * 4 + 3] -= self.k_a;
    }
}
