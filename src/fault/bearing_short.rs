//! The short (Ocvirk) oil-film journal bearing with the π-film (Gümbel, half-Sommerfeld)
//! cavitation boundary, as a force element (`[[bearing]] model = "short"`).
//!
//! **Film.** Journal of radius `R = D/2`, land length `L`, radial clearance `c`, viscosity `μ`,
//! spin Ω; journal centre `r = (y, z) = e (cos ψ, sin ψ)` relative to the housing, `ε = e/c`.
//! With the angle `α = θ − ψ` from the line of centres (θ from +y towards +z, the spin sense) the
//! film is `h = c (1 − ε cos α)`. Dropping the circumferential pressure flow against the axial
//! one (L/D small) the Reynolds equation integrates in closed form with `p(±L/2) = 0`:
//!
//! ```text
//! p(α, x) = (3μ / h³) (x² − L²/4) · 2 (a sin α + b cos α),  a = e (Ω/2 − ψ̇),  b = −ė,
//! ```
//!
//! (Ocvirk 1952; Childs, *Turbomachinery Rotordynamics*, 1993, §3.4; San Andrés, *Modern
//! Lubrication Theory*, notes 4–5). The π film keeps the half circle where `p > 0`, i.e. where
//! `a sin α + b cos α < 0`: `α ∈ (π − β, 2π − β)` with `β = atan2(b, a)`, for any journal
//! velocity. The forces on the journal along and across the line of centres are
//!
//! ```text
//! F_r = (μ R L³ / c³) (a I_sc + b I_cc),   F_t = (μ R L³ / c³) (a I_ss + b I_sc),
//! I_sc = ∫ sin α cos α / Δ³,  I_cc = ∫ cos² α / Δ³,  I_ss = ∫ sin² α / Δ³,  Δ = 1 − ε cos α
//! ```
//!
//! over the π film. Their antiderivatives are the Booker integrals in closed form: with the
//! eccentric anomaly `γ(α)` (`dγ/dα = √(1−ε²)/Δ`, written continuous as
//! `γ = α + 2 atan((k−1) sin α / ((k+1) + (1−k) cos α))`, `k = √((1+ε)/(1−ε))`),
//! `sin γ = √(1−ε²) sin α / Δ` and `J_n = ∫ dα/Δⁿ`:
//!
//! ```text
//! J_1 = γ/s,  J_2 = (γ + ε sin γ)/s³,  J_3 = (γ + 2ε sin γ + ε²(γ + sin γ cos γ)/2)/s⁵,  s = √(1−ε²)
//! I_cc = (J_3 − 2J_2 + J_1)/ε²,  I_ss = J_3 − I_cc,  I_sc = [(1/Δ − 1/(2Δ²))/ε²]
//! ```
//!
//! Below ε = 0.05, where these differences lose digits to cancellation, the same integrals are
//! taken by 24-point Gauss–Legendre quadrature (exact to rounding for so mild an integrand).
//! In steady operation (ė = ψ̇ = 0) the π film gives the classical Ocvirk results,
//! `F_r = −μΩRL³ ε² / (c² (1−ε²)²)`, `F_t = π μΩRL³ ε / (4c² (1−ε²)^{3/2})`.
//!
//! **Jacobian.** The boundaries `π − β` move with the state, but the integrand vanishes on them
//! (they are the zeros of `a sin α + b cos α`), so by Leibniz's rule they do not enter the
//! derivatives. The rest is differentiated exactly by carrying the closed form on dual numbers
//! (`fault::dual`).
//!
//! At `ε ≥ 1` (journal through the wall) the force is NaN: the implicit integrator rejects the
//! step and retries shorter.

use super::dual::Dual;
use super::force::{ForceElement, ForceInput, ForceOutput};
use super::journal::{dual_inputs, Journal, Law2};
use crate::model::case::ShortGeometry;

/// Below this eccentricity ratio the film integrals are taken by quadrature.
const EPS_QUADRATURE: f64 = 0.05;

/// The short-bearing film force on the journal (N) and its Jacobians at relative displacement
/// `r`, velocity `v` and spin `omega` (see the module documentation).
pub fn short_force(g: &ShortGeometry, r: [f64; 2], v: [f64; 2], omega: f64) -> Law2 {
    let c = g.radial_clearance;
    let [mut y, z, vy, vz] = dual_inputs(r, v);
    // The line of centres is undefined at the centre: move off it by 1e-9 c (forces there
    // are O(ε), so this changes nothing measurable).
    if r[0] * r[0] + r[1] * r[1] < (1e-9 * c).powi(2) {
        y = y + 1e-9 * c;
    }
    let e = (y * y + z * z).sqrt();
    let eps = e / c;
    if eps.v >= 1.0 {
        let nan = Dual::c(f64::NAN);
        return Law2::from_duals(nan, nan);
    }
    let (ry, rz) = (y / e, z / e);
    let e_dot = ry * vy + rz * vz;
    let e_psi_dot = ry * vz - rz * vy;
    let a = e * (0.5 * omega) - e_psi_dot;
    let b = -e_dot;
    // Film boundaries: their motion does not enter the derivatives (module documentation).
    let beta = b.v.atan2(a.v);
    let a1 = std::f64::consts::PI - beta;
    let (isc, icc, iss) = if eps.v < EPS_QUADRATURE {
        integrals_quadrature(eps, a1)
    } else {
        let lo = antiderivatives(eps, a1);
        let hi = antiderivatives(eps, a1 + std::f64::consts::PI);
        (hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])
    };
    let scale = g.viscosity * 0.5 * g.diameter * g.length.powi(3) / c.powi(3);
    let fr = (a * isc + b * icc) * scale;
    let ft = (a * iss + b * isc) * scale;
    // Back to (y, z): r̂ = (ry, rz), t̂ = (−rz, ry).
    Law2::from_duals(fr * ry - ft * rz, fr * rz + ft * ry)
}

/// `[I_sc, I_cc, I_ss]` antiderivatives at `alpha` (module documentation).
fn antiderivatives(eps: Dual, alpha: f64) -> [Dual; 3] {
    let (sa, ca) = alpha.sin_cos();
    let delta = 1.0 - eps * ca;
    let s = (1.0 - eps * eps).sqrt();
    let k = ((1.0 + eps) / (1.0 - eps)).sqrt();
    let gamma = ((k - 1.0) * sa / ((k + 1.0) + (1.0 - k) * ca)).atan() * 2.0 + alpha;
    let sg = s * sa / delta;
    let cg = (ca - eps) / delta;
    let j1 = gamma / s;
    let j2 = (gamma + eps * sg) / s.powi(3);
    let j3 = (gamma + 2.0 * eps * sg + eps * eps * (gamma + sg * cg) * 0.5) / s.powi(5);
    let e2 = eps * eps;
    let icc = (j3 - 2.0 * j2 + j1) / e2;
    let iss = j3 - icc;
    let isc = (delta.recip() - (delta * delta * 2.0).recip()) / e2;
    [isc, icc, iss]
}

/// `(I_sc, I_cc, I_ss)` over `[a1, a1 + π]` by Gauss–Legendre quadrature.
fn integrals_quadrature(eps: Dual, a1: f64) -> (Dual, Dual, Dual) {
    let half = 0.5 * std::f64::consts::PI;
    let mut out = (Dual::c(0.0), Dual::c(0.0), Dual::c(0.0));
    for (x, w) in gauss_legendre_24() {
        let alpha = a1 + half * (x + 1.0);
        let (sa, ca) = alpha.sin_cos();
        let inv = (1.0 - eps * ca).powi(3).recip() * (w * half);
        out.0 = out.0 + inv * (sa * ca);
        out.1 = out.1 + inv * (ca * ca);
        out.2 = out.2 + inv * (sa * sa);
    }
    out
}

/// Nodes and weights of the 24-point Gauss–Legendre rule on [−1, 1] (Newton on P_24 from
/// the Chebyshev guesses; Press et al., *Numerical Recipes*, §4.6).
fn gauss_legendre_24() -> [(f64, f64); 24] {
    const N: usize = 24;
    let mut out = [(0.0, 0.0); N];
    for (i, o) in out.iter_mut().enumerate() {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (N as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=N {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = N as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        *o = (x, 2.0 / ((1.0 - x * x) * dp * dp));
    }
    out
}

/// A short oil-film bearing on a journal ([`short_force`]).
#[derive(Debug, Clone)]
pub struct ShortBearing {
    name: String,
    pub geometry: ShortGeometry,
    pub journal: Journal,
}

impl ShortBearing {
    pub fn new(name: String, geometry: ShortGeometry, journal: Journal) -> Self {
        ShortBearing {
            name,
            geometry,
            journal,
        }
    }
}

impl ForceElement for ShortBearing {
    fn name(&self) -> &str {
        &self.name
    }
    fn dofs(&self) -> &[usize] {
        &self.journal.dofs
    }
    fn eval(&self, _mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        let (r, v) = self.journal.relative(x);
        let law = short_force(&self.geometry, r, v, x.omega);
        self.journal.scatter(&law, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> ShortGeometry {
        ShortGeometry {
            diameter: 0.03,
            length: 0.01,
            radial_clearance: 5e-5,
            viscosity: 0.02,
            allow_long: false,
        }
    }

    /// The closed-form integrals against the quadrature over several film positions and ε.
    #[test]
    fn closed_form_integrals_match_quadrature() {
        let mut worst = 0.0f64;
        for &eps in &[0.01, 0.05, 0.2, 0.5, 0.8, 0.95] {
            for &a1 in &[0.0, 1.0, 3.0, 4.5, -2.0] {
                let cf = {
                    let lo = antiderivatives(Dual::c(eps), a1);
                    let hi = antiderivatives(Dual::c(eps), a1 + std::f64::consts::PI);
                    [hi[0].v - lo[0].v, hi[1].v - lo[1].v, hi[2].v - lo[2].v]
                };
                // Reference: 16 panels of the 24-point rule (the integrand peaks at ε = 0.8).
                let mut q = [0.0; 3];
                let rule = gauss_legendre_24();
                let w = std::f64::consts::PI / 16.0;
                for p in 0..16 {
                    for (x, wt) in rule {
                        let alpha = a1 + w * (p as f64 + 0.5 * (x + 1.0));
                        let (sa, ca) = alpha.sin_cos();
                        let inv = 0.5 * w * wt / (1.0 - eps * ca).powi(3);
                        q[0] += inv * sa * ca;
                        q[1] += inv * ca * ca;
                        q[2] += inv * sa * sa;
                    }
                }
                if eps <= EPS_QUADRATURE {
                    // The element's own one-panel rule where it is used.
                    let g = integrals_quadrature(Dual::c(eps), a1);
                    for (x, y) in [g.0.v, g.1.v, g.2.v].iter().zip(q) {
                        worst = worst.max((x - y).abs() / (1.0 + y.abs()));
                    }
                }
                for (x, y) in cf.iter().zip(q) {
                    worst = worst.max((x - y).abs() / (1.0 + y.abs()));
                }
            }
        }
        // Measured 4e-13 (cancellation in the closed form at ε = 0.05).
        assert!(worst < 1e-11, "worst {worst}");
    }

    /// Steady π film: the classical Ocvirk radial and tangential forces.
    #[test]
    fn steady_forces_are_ocvirk() {
        let g = geometry();
        let omega = 300.0;
        let c = g.radial_clearance;
        let k0 = g.viscosity * omega * 0.5 * g.diameter * g.length.powi(3) / (c * c);
        for &eps in &[0.02, 0.3, 0.7, 0.9] {
            // Journal at angle 40° from +y.
            let psi = 40f64.to_radians();
            let law = short_force(
                &g,
                [eps * c * psi.cos(), eps * c * psi.sin()],
                [0.0; 2],
                omega,
            );
            let fr = law.f[0] * psi.cos() + law.f[1] * psi.sin();
            let ft = -law.f[0] * psi.sin() + law.f[1] * psi.cos();
            let fr0 = -k0 * eps * eps / (1.0 - eps * eps).powi(2);
            let ft0 = std::f64::consts::PI * k0 * eps / (4.0 * (1.0 - eps * eps).powf(1.5));
            // Measured ~1e-14 relative.
            assert!(
                (fr - fr0).abs() <= 1e-10 * fr0.abs().max(1e-3 * ft0),
                "{fr} {fr0}"
            );
            assert!((ft - ft0).abs() <= 1e-10 * ft0, "{ft} {ft0}");
        }
    }

    /// The dual-number Jacobian against central differences of the force.
    #[test]
    fn jacobian_matches_finite_differences() {
        let g = geometry();
        let c = g.radial_clearance;
        let omega = 400.0;
        let states = [
            ([0.3 * c, -0.5 * c], [0.01, 0.02]),
            ([-0.02 * c, 0.01 * c], [0.003, -0.001]),
            ([0.1 * c, 0.75 * c], [-0.02, 0.0]),
        ];
        let mut worst = 0.0f64;
        for (r, v) in states {
            let law = short_force(&g, r, v, omega);
            let scale = law.f[0].hypot(law.f[1]);
            for j in 0..4 {
                let h = if j < 2 { 1e-6 * c } else { 1e-6 * omega * c };
                let mut rp = r;
                let mut vp = v;
                let mut rm = r;
                let mut vm = v;
                if j < 2 {
                    rp[j] += h;
                    rm[j] -= h;
                } else {
                    vp[j - 2] += h;
                    vm[j - 2] -= h;
                }
                let (fp, fm) = (
                    short_force(&g, rp, vp, omega),
                    short_force(&g, rm, vm, omega),
                );
                for i in 0..2 {
                    let fd = (fp.f[i] - fm.f[i]) / (2.0 * h);
                    let an = if j < 2 {
                        law.dr[i][j]
                    } else {
                        law.dv[i][j - 2]
                    };
                    let unit = scale / if j < 2 { c } else { omega * c };
                    worst = worst.max((fd - an).abs() / unit);
                }
            }
        }
        // Measured 3e-9 of force/clearance (truncation of the differences).
        assert!(worst < 1e-7, "worst {worst}");
    }
}
