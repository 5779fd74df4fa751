//! The input of the implicit integrator: a second-order system with smooth linear part,
//! prescribed spin and nonlinear force elements.
//!
//! ```text
//! M ü + (C + Ω(t) G) u̇ + K u = f_c + Re(f_h e^{iω_h t}) + f_u(t) + Σ_e P_eᵀ f_e(t, φ, Ω, P_e u, P_e u̇)
//! ```
//!
//! `C` is fixed (Rayleigh, bearings, linear supports), `G` the gyroscopic matrix per unit spin,
//! `f_h` a fixed-frequency harmonic load (a constant-speed [`PiecewiseSystem`] brings its
//! unbalance this way, with `Ω G` already in `C`), and `f_u(t)` the unbalance at varying speed:
//! a mass `m` at radius `r` and angle `θ = φ(t) + β` on the shaft exerts
//!
//! ```text
//! F_y = m r (Ω² cos θ + Ω̇ sin θ),   F_z = m r (Ω² sin θ − Ω̇ cos θ)
//! ```
//!
//! (minus the mass times the acceleration of its centre `r (cos θ, sin θ)`; at constant speed
//! this is the `Re(m r Ω² e^{iθ})` convention of [`crate::model::Model::unbalance_force`]).

use crate::fault::{ForceElement, SwitchingElement};
use crate::solve::speed::SpeedProfile;
use crate::solve::PiecewiseSystem;
use faer::{c64, Mat};
use std::sync::Arc;

/// One unbalance at a node, on its two translational DOFs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnbalanceLoad {
    /// Global DOF of the horizontal-plane `y` and `z` translations.
    pub dof_y: usize,
    pub dof_z: usize,
    /// kg·m
    pub mr: f64,
    /// Angle β of the mass relative to φ = 0 (rad).
    pub phase: f64,
}

/// A nonlinear second-order system (see the module documentation).
#[derive(Debug)]
pub struct NonlinearSystem {
    pub m: Mat<f64>,
    /// Fixed damping (N·s/m).
    pub c: Mat<f64>,
    pub k: Mat<f64>,
    /// Gyroscopic matrix per unit spin, multiplied by Ω(t); `None` when absent (or in `c`).
    pub gyro: Option<Mat<f64>>,
    pub speed: SpeedProfile,
    pub unbalances: Vec<UnbalanceLoad>,
    /// `(ω_h, f_h)`: a fixed-frequency load `Re(f_h e^{iω_h t})`.
    pub harmonic: Option<(f64, Vec<c64>)>,
    pub f_const: Vec<f64>,
    pub elements: Vec<Arc<dyn ForceElement>>,
}

impl NonlinearSystem {
    /// The same equations as a constant-speed piecewise-affine system: its laws become
    /// [`SwitchingElement`]s, its harmonic load stays a fixed-frequency load.
    pub fn from_piecewise(sys: &PiecewiseSystem) -> Self {
        NonlinearSystem {
            m: sys.m.clone(),
            c: sys.d.clone(),
            k: sys.k.clone(),
            gyro: None,
            speed: SpeedProfile::constant(sys.omega),
            unbalances: Vec::new(),
            harmonic: Some((sys.omega, sys.f_harmonic.clone())),
            f_const: sys.f_const.clone(),
            elements: sys
                .laws
                .iter()
                .map(|l| Arc::new(SwitchingElement::new(l.clone())) as Arc<dyn ForceElement>)
                .collect(),
        }
    }

    /// Number of DOF.
    pub fn n(&self) -> usize {
        self.m.nrows()
    }

    /// True when every element is piecewise affine and the speed is constant: the case the
    /// exact propagator covers.
    pub fn piecewise_affine_constant_speed(&self) -> bool {
        self.speed.is_constant() && self.elements.iter().all(|e| e.piecewise_affine())
    }

    /// The external load `f_c + Re(f_h e^{iω_h t}) + f_u(t)` at `t` into `out`.
    pub fn load(&self, t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.f_const);
        if let Some((w, fh)) = &self.harmonic {
            let (s, c) = (w * t).sin_cos();
            for (o, f) in out.iter_mut().zip(fh) {
                *o += f.re * c - f.im * s;
            }
        }
        if !self.unbalances.is_empty() {
            let (om, al, phi) = self.speed.at(t);
            for u in &self.unbalances {
                let (s, c) = (phi + u.phase).sin_cos();
                out[u.dof_y] += u.mr * (om * om * c + al * s);
                out[u.dof_z] += u.mr * (om * om * s - al * c);
            }
        }
    }
}
