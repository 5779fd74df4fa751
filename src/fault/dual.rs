//! Forward-mode dual numbers with four derivative directions: the Jacobians of the bearing
//! laws are the exact derivatives of their closed-form forces (the same expressions, carried
//! with their differentials; Griewank & Walther, *Evaluating Derivatives*, 2nd ed., 2008,
//! ch. 3), so a force and its Jacobian cannot disagree.

// The product and quotient rules use `+` and `*` inside `Mul` and `Div`: that is the point.
#![allow(clippy::suspicious_arithmetic_impl)]

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `v + Σ d_i ε_i` with `ε_i ε_j = 0`: a value and its gradient with respect to four inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    pub v: f64,
    pub d: [f64; 4],
}

impl Dual {
    /// A constant.
    pub fn c(v: f64) -> Self {
        Dual { v, d: [0.0; 4] }
    }
    /// Input number `i` (0..4) with value `v`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = [0.0; 4];
        d[i] = 1.0;
        Dual { v, d }
    }
    /// `g(self)` given `g(v)` and `g'(v)`.
    fn chain(self, g: f64, dg: f64) -> Self {
        Dual {
            v: g,
            d: self.d.map(|x| dg * x),
        }
    }
    pub fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s)
    }
    pub fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos())
    }
    pub fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    pub fn atan(self) -> Self {
        self.chain(self.v.atan(), 1.0 / (1.0 + self.v * self.v))
    }
    pub fn recip(self) -> Self {
        self.chain(1.0 / self.v, -1.0 / (self.v * self.v))
    }
    pub fn powi(self, n: i32) -> Self {
        self.chain(self.v.powi(n), n as f64 * self.v.powi(n - 1))
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: std::array::from_fn(|i| self.d[i] + o.d[i]),
        }
    }
}
impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: std::array::from_fn(|i| self.d[i] - o.d[i]),
        }
    }
}
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: std::array::from_fn(|i| self.d[i] * o.v + self.v * o.d[i]),
        }
    }
}
impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        self * o.recip()
    }
}
impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl Add<f64> for Dual {
    type Output = Dual;
    fn add(self, o: f64) -> Dual {
        Dual {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Sub<f64> for Dual {
    type Output = Dual;
    fn sub(self, o: f64) -> Dual {
        self + (-o)
    }
}
impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, o: f64) -> Dual {
        Dual {
            v: self.v * o,
            d: self.d.map(|x| x * o),
        }
    }
}
impl Div<f64> for Dual {
    type Output = Dual;
    fn div(self, o: f64) -> Dual {
        self * (1.0 / o)
    }
}
impl Add<Dual> for f64 {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        o + self
    }
}
impl Sub<Dual> for f64 {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        -o + self
    }
}
impl Div<Dual> for f64 {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        o.recip() * self
    }
}
impl Mul<Dual> for f64 {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        o * self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derivatives of a composite expression against central differences.
    #[test]
    fn derivatives_match_finite_differences() {
        let f = |x: Dual, y: Dual| ((x * y).sin() + (x / y).atan()).sqrt() * (1.0 - x).powi(3);
        let (x0, y0) = (0.3, 1.7);
        let g = f(Dual::var(x0, 0), Dual::var(y0, 1));
        let h = 1e-6;
        let fx =
            (f(Dual::c(x0 + h), Dual::c(y0)).v - f(Dual::c(x0 - h), Dual::c(y0)).v) / (2.0 * h);
        let fy =
            (f(Dual::c(x0), Dual::c(y0 + h)).v - f(Dual::c(x0), Dual::c(y0 - h)).v) / (2.0 * h);
        // Central differences at h = 1e-6 are good to ~1e-10 here.
        assert!((g.d[0] - fx).abs() < 1e-8, "{} vs {fx}", g.d[0]);
        assert!((g.d[1] - fy).abs() < 1e-8, "{} vs {fy}", g.d[1]);
    }
}
