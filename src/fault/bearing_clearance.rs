//! A bearing with radial clearance (`[[bearing]] model = "clearance"`): the linear bearing's
//! stiffness and damping act on the journal's penetration beyond an isotropic radial gap δ, as
//! in a worn rolling-element bearing or a loose bush.
//!
//! With the relative journal displacement `r` (`ρ = |r|`), the penetration is
//!
//! ```text
//! d = r (1 − δ/ρ)  for ρ > δ,   d = 0  for ρ ≤ δ,
//! ḋ = ṙ (1 − δ/ρ) + r δ (r·ṙ)/ρ³,
//! F = −K d − C ḋ   (K, C the bearing's 2×2 coefficient matrices).
//! ```
//!
//! The stiffness part is continuous at the gap (`d → 0`); the damping part jumps by
//! `−C r̂ r̂ᵀ ṙ` (the impact damping of the radial approach), so the contact is a mode with an
//! event: mode 0 free (`g = δ − ρ > 0`), mode 1 in contact (`g = ρ − δ > 0`). With δ = 0 the law
//! is the linear bearing `F = −K r − C ṙ` exactly and has no event. Jacobians are the exact
//! derivatives of `F` in its mode (dual numbers, `fault::dual`).

use super::force::{ClearanceCircle, ForceElement, ForceInput, ForceOutput};
use super::journal::{dual_inputs, Journal, Law2};
use crate::model::case::Coefficients;

/// The clearance law's force and Jacobians in contact (mode 1), or zero when free.
pub fn clearance_force(
    k: &Coefficients,
    delta: f64,
    contact: bool,
    r: [f64; 2],
    v: [f64; 2],
) -> Law2 {
    if !contact {
        return Law2 {
            f: [0.0; 2],
            dr: [[0.0; 2]; 2],
            dv: [[0.0; 2]; 2],
        };
    }
    let [y, z, vy, vz] = dual_inputs(r, v);
    let (d, dd) = if delta == 0.0 {
        ([y, z], [vy, vz])
    } else {
        let rho = (y * y + z * z).sqrt();
        let f = 1.0 - delta / rho;
        let rv = (y * vy + z * vz) * delta / rho.powi(3);
        ([y * f, z * f], [vy * f + y * rv, vz * f + z * rv])
    };
    let (km, cm) = (k.k(), k.c());
    let fy = -(d[0] * km[0][0] + d[1] * km[0][1] + dd[0] * cm[0][0] + dd[1] * cm[0][1]);
    let fz = -(d[0] * km[1][0] + d[1] * km[1][1] + dd[0] * cm[1][0] + dd[1] * cm[1][1]);
    Law2::from_duals(fy, fz)
}

/// A bearing with radial clearance on a journal ([`clearance_force`]).
#[derive(Debug, Clone)]
pub struct ClearanceBearing {
    name: String,
    pub coefficients: Coefficients,
    /// δ (m).
    pub radial_clearance: f64,
    pub journal: Journal,
}

impl ClearanceBearing {
    pub fn new(name: String, coefficients: Coefficients, delta: f64, journal: Journal) -> Self {
        ClearanceBearing {
            name,
            coefficients,
            radial_clearance: delta,
            journal,
        }
    }

    fn rho(&self, x: &ForceInput) -> f64 {
        let (r, _) = self.journal.relative(x);
        r[0].hypot(r[1])
    }
}

impl ForceElement for ClearanceBearing {
    fn name(&self) -> &str {
        &self.name
    }
    fn dofs(&self) -> &[usize] {
        &self.journal.dofs
    }
    fn initial_mode(&self, x: &ForceInput) -> usize {
        usize::from(self.radial_clearance == 0.0 || self.rho(x) > self.radial_clearance)
    }
    fn eval(&self, mode: usize, x: &ForceInput, out: &mut ForceOutput) {
        let (r, v) = self.journal.relative(x);
        let law = clearance_force(&self.coefficients, self.radial_clearance, mode == 1, r, v);
        self.journal.scatter(&law, out);
    }
    fn n_events(&self) -> usize {
        1
    }
    fn events(&self, mode: usize, x: &ForceInput, g: &mut [f64]) {
        let delta = self.radial_clearance;
        g[0] = if delta == 0.0 {
            f64::INFINITY
        } else if mode == 0 {
            delta - self.rho(x)
        } else {
            self.rho(x) - delta
        };
    }
    fn next_mode(&self, mode: usize, _event: usize, _x: &ForceInput) -> usize {
        1 - mode.min(1)
    }

    /// The magnitude of the bearing force `|K d + C ḋ|` beyond the gap (`ρ > δ`), zero inside
    /// it: the load the worn bearing carries while the journal touches (with δ = 0, the linear
    /// bearing's force, always in contact).
    fn contact_force(&self, x: &ForceInput) -> Option<f64> {
        let delta = self.radial_clearance;
        let (r, v) = self.journal.relative(x);
        let contact = delta == 0.0 || r[0].hypot(r[1]) > delta;
        let law = clearance_force(&self.coefficients, delta, contact, r, v);
        Some(law.f[0].hypot(law.f[1]))
    }

    /// The gap circle about the housing, when the housing is ground (a journal on a pedestal
    /// moves relative to a moving housing: its absolute orbit has no fixed circle).
    fn clearance_circle(&self) -> Option<ClearanceCircle> {
        (self.journal.dofs.len() == 2 && self.radial_clearance > 0.0).then(|| ClearanceCircle {
            dofs: [self.journal.dofs[0], self.journal.dofs[1]],
            centre: [0.0; 2],
            radius: self.radial_clearance,
            moves_with: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coeffs() -> Coefficients {
        Coefficients {
            kyy: 5e7,
            kzz: 3e7,
            kyz: 1e6,
            kzy: -2e6,
            cyy: 800.0,
            czz: 600.0,
            cyz: 30.0,
            czy: 20.0,
        }
    }

    /// With no gap the law is the linear bearing.
    #[test]
    fn zero_gap_is_linear() {
        let k = coeffs();
        let (r, v) = ([1e-5, -2e-5], [0.01, 0.03]);
        let law = clearance_force(&k, 0.0, true, r, v);
        let (km, cm) = (k.k(), k.c());
        for i in 0..2 {
            let f = -(km[i][0] * r[0] + km[i][1] * r[1] + cm[i][0] * v[0] + cm[i][1] * v[1]);
            assert!((law.f[i] - f).abs() <= 1e-12 * f.abs());
            for j in 0..2 {
                assert_eq!(law.dr[i][j], -km[i][j]);
                assert_eq!(law.dv[i][j], -cm[i][j]);
            }
        }
    }

    /// In contact, the Jacobians against central differences; free, nothing.
    #[test]
    fn jacobian_matches_finite_differences() {
        let k = coeffs();
        let delta = 2e-5;
        let (r, v) = ([2.5e-5, -1.5e-5], [0.02, -0.01]);
        let law = clearance_force(&k, delta, true, r, v);
        let mut worst = 0.0f64;
        for j in 0..4 {
            let h = if j < 2 { 1e-10 } else { 1e-6 };
            let (mut rp, mut vp, mut rm, mut vm) = (r, v, r, v);
            if j < 2 {
                rp[j] += h;
                rm[j] -= h;
            } else {
                vp[j - 2] += h;
                vm[j - 2] -= h;
            }
            let fp = clearance_force(&k, delta, true, rp, vp);
            let fm = clearance_force(&k, delta, true, rm, vm);
            for i in 0..2 {
                let fd = (fp.f[i] - fm.f[i]) / (2.0 * h);
                let an = if j < 2 {
                    law.dr[i][j]
                } else {
                    law.dv[i][j - 2]
                };
                let unit = if j < 2 { 5e7 } else { 800.0 };
                worst = worst.max((fd - an).abs() / unit);
            }
        }
        // Measured 2e-7 relative (differences of a force of ~1e3 N at h = 1e-10 m).
        assert!(worst < 1e-6, "worst {worst}");
        let free = clearance_force(&k, delta, false, [1e-5, 0.0], v);
        assert_eq!(free.f, [0.0; 2]);
    }

    /// Event functions: positive inside the mode, zero on the gap circle, and the contact mode
    /// is entered from free and left back.
    #[test]
    fn events_mark_the_gap() {
        let j = Journal::new(0, 1, None);
        let e = ClearanceBearing::new("t".into(), coeffs(), 1e-5, j);
        let at = |q: [f64; 2], mode: usize| {
            let qd = [0.0; 2];
            let x = ForceInput {
                t: 0.0,
                phi: 0.0,
                omega: 100.0,
                q: &q,
                qd: &qd,
            };
            let mut g = [0.0];
            e.events(mode, &x, &mut g);
            (e.initial_mode(&x), g[0])
        };
        let (m_in, g_in) = at([3e-6, 4e-6], 0);
        assert_eq!(m_in, 0);
        assert!((g_in - 5e-6).abs() < 1e-18);
        let (m_out, g_out) = at([6e-6, 1e-5], 1);
        assert_eq!(m_out, 1);
        assert!((g_out - (6e-6f64.hypot(1e-5) - 1e-5)).abs() < 1e-18);
        assert!(at([6e-6, 8e-6], 1).1.abs() < 1e-18);
        let x = ForceInput {
            t: 0.0,
            phi: 0.0,
            omega: 0.0,
            q: &[0.0; 2],
            qd: &[0.0; 2],
        };
        assert_eq!(e.next_mode(0, 0, &x), 1);
        assert_eq!(e.next_mode(1, 0, &x), 0);
    }
}
