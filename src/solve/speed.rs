//! Prescribed spin-speed profiles Ω(t) and the rotor angle φ(t) = ∫₀ᵗ Ω dτ.
//!
//! A profile is piecewise linear in time between knots `(t_k, Ω_k)` and constant outside them:
//! a constant speed (one knot), a linear ramp (two knots) or a table. Inside a segment
//!
//! ```text
//! Ω(t) = Ω_k + α_k (t − t_k),   α_k = (Ω_{k+1} − Ω_k)/(t_{k+1} − t_k),
//! φ(t) = φ_k + Ω_k (t − t_k) + α_k (t − t_k)²/2,
//! ```
//!
//! so φ is exact (no quadrature). The knots are breakpoints of the angular acceleration α = Ω̇:
//! integrators stop on them (see [`SpeedProfile::breakpoints`]).

use crate::error::{Error, Result};

/// r/min → rad/s.
pub const RPM: f64 = std::f64::consts::PI / 30.0;

/// A speed profile Ω(t) (rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    /// Knot times (s), strictly ascending.
    t: Vec<f64>,
    /// Speeds at the knots (rad/s).
    w: Vec<f64>,
    /// φ at the knots (rad), φ(t_0) = Ω_0 t_0 (constant speed before the first knot, from 0).
    phi: Vec<f64>,
}

impl SpeedProfile {
    /// Constant speed `omega` (rad/s).
    pub fn constant(omega: f64) -> Self {
        SpeedProfile {
            t: vec![0.0],
            w: vec![omega],
            phi: vec![0.0],
        }
    }

    /// Linear ramp from `w0` at `t0` to `w1` at `t1` (rad/s, s), constant outside.
    pub fn ramp(t0: f64, w0: f64, t1: f64, w1: f64) -> Result<Self> {
        Self::table(&[(t0, w0), (t1, w1)])
    }

    /// A table of `(t, Ω)` points (s, rad/s), linear between them, constant outside.
    pub fn table(points: &[(f64, f64)]) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::input("speed profile: no points"));
        }
        for (k, &(t, w)) in points.iter().enumerate() {
            if !t.is_finite() || !w.is_finite() || w < 0.0 {
                return Err(Error::input(format!(
                    "speed profile point {k}: (t = {t}, Ω = {w}) must be finite with Ω ≥ 0"
                )));
            }
            if k > 0 && t <= points[k - 1].0 {
                return Err(Error::input(format!(
                    "speed profile point {k}: times must increase strictly ({} then {t})",
                    points[k - 1].0
                )));
            }
        }
        let t: Vec<f64> = points.iter().map(|p| p.0).collect();
        let w: Vec<f64> = points.iter().map(|p| p.1).collect();
        let mut phi = vec![w[0] * t[0]];
        for k in 1..t.len() {
            let h = t[k] - t[k - 1];
            phi.push(phi[k - 1] + 0.5 * (w[k - 1] + w[k]) * h);
        }
        Ok(SpeedProfile { t, w, phi })
    }

    /// A table of `(t, r/min)` points.
    pub fn table_rpm(points: &[(f64, f64)]) -> Result<Self> {
        let p: Vec<(f64, f64)> = points.iter().map(|&(t, n)| (t, n * RPM)).collect();
        Self::table(&p)
    }

    /// True for a single speed.
    pub fn is_constant(&self) -> bool {
        self.w.iter().all(|&w| w == self.w[0])
    }

    /// Segment index `k` with `t_k ≤ t < t_{k+1}`; `None` before the first knot.
    fn segment(&self, t: f64) -> Option<usize> {
        if t < self.t[0] {
            return None;
        }
        Some(self.t.partition_point(|&tk| tk <= t) - 1)
    }

    /// `(Ω, α, φ)` at `t`: speed (rad/s), angular acceleration (rad/s²), angle (rad).
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        match self.segment(t) {
            None => (self.w[0], 0.0, self.w[0] * t),
            Some(k) if k + 1 == self.t.len() => {
                (self.w[k], 0.0, self.phi[k] + self.w[k] * (t - self.t[k]))
            }
            Some(k) => {
                let a = (self.w[k + 1] - self.w[k]) / (self.t[k + 1] - self.t[k]);
                let d = t - self.t[k];
                (
                    self.w[k] + a * d,
                    a,
                    self.phi[k] + self.w[k] * d + 0.5 * a * d * d,
                )
            }
        }
    }

    /// Ω(t) (rad/s).
    pub fn omega(&self, t: f64) -> f64 {
        self.at(t).0
    }

    /// Knot times where α jumps (every knot of a non-constant profile).
    pub fn breakpoints(&self) -> &[f64] {
        if self.t.len() > 1 {
            &self.t
        } else {
            &[]
        }
    }

    /// Largest speed of the profile (rad/s).
    pub fn max_omega(&self) -> f64 {
        self.w.iter().cloned().fold(0.0, f64::max)
    }

    /// The time at which the rotor angle reaches `phi` (rad); φ must be non-decreasing, so
    /// `None` where it is not reached (or where the speed is zero).
    pub fn time_at_angle(&self, phi: f64) -> Option<f64> {
        let n = self.t.len();
        if phi < self.phi[0] {
            return (self.w[0] > 0.0).then(|| phi / self.w[0]);
        }
        let k = self.phi.partition_point(|&p| p <= phi) - 1;
        let d = phi - self.phi[k];
        if k + 1 == n {
            return (self.w[k] > 0.0).then(|| self.t[k] + d / self.w[k]);
        }
        let a = (self.w[k + 1] - self.w[k]) / (self.t[k + 1] - self.t[k]);
        let w = self.w[k];
        // ½ a τ² + w τ − d = 0, the root in [0, t_{k+1} − t_k], written stably.
        let disc = w * w + 2.0 * a * d;
        if disc < 0.0 {
            return None;
        }
        let tau = 2.0 * d / (w + disc.sqrt());
        tau.is_finite().then(|| self.t[k] + tau)
    }

    /// Time at which the profile first reaches the speed `omega` (rad/s) on a monotone
    /// segment; `None` if never.
    pub fn time_at_speed(&self, omega: f64) -> Option<f64> {
        if self.t.len() == 1 {
            return (self.w[0] == omega).then_some(self.t[0]);
        }
        for k in 0..self.t.len() - 1 {
            let (a, b) = (self.w[k], self.w[k + 1]);
            if (a - omega) * (b - omega) <= 0.0 && a != b {
                return Some(self.t[k] + (omega - a) / (b - a) * (self.t[k + 1] - self.t[k]));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ is the integral of Ω: a fine trapezoidal sum of Ω(t) (exact on each linear piece
    /// away from the knots) agrees, and Ω̇ is the slope.
    #[test]
    fn angle_is_the_integral_of_speed() {
        let p = SpeedProfile::table(&[(0.5, 10.0), (1.5, 110.0), (2.0, 60.0)]).unwrap();
        let n = 30_000;
        let (t0, t1) = (0.0, 3.0);
        let h = (t1 - t0) / n as f64;
        let mut phi = p.at(t0).2;
        for k in 0..n {
            let (a, b) = (t0 + k as f64 * h, t0 + (k + 1) as f64 * h);
            phi += 0.5 * h * (p.omega(a) + p.omega(b));
        }
        // Trapezoid error only in the three knot-straddling intervals: ≤ |Δα| h²/8 ≈ 2e-6.
        assert!((phi - p.at(t1).2).abs() < 1e-5, "{phi} vs {}", p.at(t1).2);
        assert_eq!(p.at(1.0).1, 100.0);
        assert_eq!(p.at(1.75).1, -100.0);
        assert_eq!(p.at(2.5).1, 0.0);
        assert!((p.time_at_speed(60.0).unwrap() - 1.0).abs() < 1e-12);
        for &t in &[0.2, 0.9, 1.7, 2.6] {
            let back = p.time_at_angle(p.at(t).2).unwrap();
            assert!((back - t).abs() < 1e-12, "{t} → {back}");
        }
    }

    #[test]
    fn bad_tables_are_refused() {
        assert!(SpeedProfile::table(&[]).is_err());
        assert!(SpeedProfile::table(&[(1.0, 1.0), (1.0, 2.0)]).is_err());
        assert!(SpeedProfile::table(&[(0.0, -1.0)]).is_err());
    }
}
