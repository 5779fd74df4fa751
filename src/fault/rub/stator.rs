//! The flexible stator of a rub (`stator_mass`, `stator_stiffness`, `stator_damping` on a
//! `[[fault]] type = "rub"` entry): a rigid ring of mass `m_s` on an isotropic spring `k_s` and
//! dashpot `c_s` to ground, with two translational DOFs `(y_s, z_s)`,
//!
//! ```text
//! m_s ÿ_s + c_s ẏ_s + k_s y_s = −f_y,    m_s z̈_s + c_s ż_s + k_s z_s = −f_z
//! ```
//!
//! where `f` is the contact force on the rotor ([`super::RubElement`], which then acts on the
//! relative displacement rotor − stator): the stator carries the reaction. `(y_s, z_s)` are
//! measured from the stator's static position (its own weight is carried by its mounting;
//! `offset_y`, `offset_z` place that position), so gravity does not load them. The stator
//! DOFs follow the shaft and pedestal DOFs, two per flexible stator in fault order
//! ([`crate::model::Model::stators`]). Without contact a stator is uncoupled from the rotor:
//! the linear analyses (whose linear model has the contact open) leave its DOFs out, and its
//! own modes `√(k_s/m_s)` are not rotor modes.
//!
//! Source: the two-mass rotor–stator rub model of Muszynska, *Rotordynamics* (CRC 2005), §5.3
//! (rotor and stator lateral modes coupled through the contact), and of Childs,
//! *Turbomachinery Rotordynamics* (Wiley 1993), §7.2.

/// A rub entry's flexible stator, resolved onto the model's DOFs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stator {
    /// Index of the `[[fault]]` entry (0-based).
    pub fault: usize,
    /// 1-based node of the rub.
    pub node: usize,
    /// Global DOFs `[y_s, z_s]`.
    pub dofs: [usize; 2],
    /// `m_s` (kg), `k_s` (N/m), `c_s` (N·s/m), the same in y and z.
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
}

impl Stator {
    /// The stator's undamped natural frequency `√(k_s/m_s)` (rad/s).
    pub fn natural_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }
}
