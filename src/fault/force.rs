//! The force-element contract shared by every nonlinear engine.
//!
//! A force element acts on a few DOFs `q = (u[d_1], …, u[d_m])` of the global displacement
//! vector. At time `t`, rotor angle `φ` and spin `Ω` it returns the generalised forces it exerts
//! on those DOFs, entering the equation of motion on the right-hand side,
//!
//! ```text
//! M ü + C(t) u̇ + K u = f_ext(t) + Σ_e P_eᵀ f_e(t, φ, Ω, P_e u, P_e u̇; mode_e)
//! ```
//!
//! (`P_e` picks the element's DOFs), together with the Jacobians `∂f_e/∂q` and `∂f_e/∂q̇` that an
//! implicit method needs for its Newton iteration.
//!
//! **Modes and events.** An element may hold a discrete *mode* (the regime of a piecewise law,
//! contact open or closed, a crack open or shut). Inside one mode its force is smooth; the
//! integrator evaluates it in the mode it holds, even slightly beyond the mode's domain, and
//! asks the element for its *event functions* `g_j(t, q, q̇; mode)`, which are positive while
//! the mode holds. The integrator locates the first instant at which one of them crosses zero
//! from above (dense output, root bracketing), restarts there and asks
//! [`ForceElement::next_mode`] for the mode on the other side. A frozen mode per step keeps the
//! force smooth within every step, so the method keeps its order across switches
//! (Hairer & Wanner, *Solving ODEs II*, §IV.7 and the discontinuity handling of §II.6 of Vol. I).

/// What an element reads at one instant: its DOFs' displacements and velocities, the rotor angle
/// and the spin.
#[derive(Debug, Clone, Copy)]
pub struct ForceInput<'a> {
    /// Time (s).
    pub t: f64,
    /// Rotor angle φ = ∫Ω dt (rad).
    pub phi: f64,
    /// Spin Ω (rad/s).
    pub omega: f64,
    /// Displacements of [`ForceElement::dofs`], in that order (m or rad).
    pub q: &'a [f64],
    /// Velocities of the same DOFs.
    pub qd: &'a [f64],
}

/// Where an element writes its forces and Jacobians (length `m` and `m×m` row-major, `m` the
/// number of DOFs read). The caller zeroes them before the call.
#[derive(Debug)]
pub struct ForceOutput<'a> {
    /// Generalised forces on the element's DOFs (N or N·m), on the right-hand side.
    pub f: &'a mut [f64],
    /// `∂f_i/∂q_j` at `[i·m + j]` (N/m).
    pub dfdq: &'a mut [f64],
    /// `∂f_i/∂q̇_j` at `[i·m + j]` (N·s/m).
    pub dfdqd: &'a mut [f64],
}

/// A nonlinear force element (see the module documentation).
pub trait ForceElement: Send + Sync + std::fmt::Debug {
    /// Name used in messages, e.g. `pedestal "right" support`.
    fn name(&self) -> &str;

    /// Global DOF indices the element reads and loads (`m` of them, distinct).
    fn dofs(&self) -> &[usize];

    /// The mode holding at `x` (start of a run, restart from a given state). Default 0.
    fn initial_mode(&self, x: &ForceInput) -> usize {
        let _ = x;
        0
    }

    /// Forces and Jacobians in `mode` at `x`.
    fn eval(&self, mode: usize, x: &ForceInput, out: &mut ForceOutput);

    /// Number of event functions (constant for the element). Default 0.
    fn n_events(&self) -> usize {
        0
    }

    /// Event functions of `mode` at `x` into `g` (length [`n_events`](Self::n_events)):
    /// positive while the mode holds; `+∞` for an event that cannot fire in this mode.
    fn events(&self, mode: usize, x: &ForceInput, g: &mut [f64]) {
        let _ = (mode, x);
        g.fill(f64::INFINITY);
    }

    /// The mode entered when event `event` of `mode` fires at `x`. Default: unchanged.
    fn next_mode(&self, mode: usize, event: usize, x: &ForceInput) -> usize {
        let _ = (event, x);
        mode
    }

    /// True when, inside each mode, the force is affine in `(q, q̇)` and independent of `t`,
    /// `φ` and `Ω` (a piecewise-affine law): the Jacobian is then constant per mode, a Newton
    /// iteration on it is exact, and the exact propagator can run the same element.
    fn piecewise_affine(&self) -> bool {
        false
    }

    /// For a piecewise-affine law on the system's own DOFs ([`super::SwitchingElement`]): the
    /// law, whose every regime a reduction certifies. Default `None`: the element enters the
    /// certificate through its tangents ([`crate::solve::reduce::nonlinear`]).
    fn switching_law(&self) -> Option<&super::SwitchingLaw> {
        None
    }

    /// For a contact element: the normal contact force (N, ≥ 0; zero out of contact) at `x`, a
    /// function of the state alone, so that a run can report it from its recorded DOFs.
    /// Default `None` (not a contact element).
    fn contact_force(&self, x: &ForceInput) -> Option<f64> {
        let _ = x;
        None
    }

    /// For a contact element on a node's `y, z`: the clearance circle to draw on its orbit.
    /// Default `None`.
    fn clearance_circle(&self) -> Option<ClearanceCircle> {
        None
    }

    /// For a contact element: displacements of its DOFs (`m` values each) with the contact
    /// closed, over the directions it can close in. A reduction certifies the structure at the
    /// element's tangent there, and its band reaches the ringing a closure excites
    /// ([`crate::solve::reduce::nonlinear`]): the contact is usually open at the start, where
    /// the other tangents are sampled. Default: none.
    fn closed_states(&self) -> Vec<Vec<f64>> {
        Vec::new()
    }
}

/// A circular clearance in the `(y, z)` plane of a node: contact when the node's distance from
/// `centre` exceeds `radius`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearanceCircle {
    /// Global DOFs `[y, z]` of the node.
    pub dofs: [usize; 2],
    /// Centre `(y, z)` (m).
    pub centre: [f64; 2],
    /// Radius (m).
    pub radius: f64,
    /// When the circle moves (a flexible stator ring): the positions, in the element's own
    /// [`ForceElement::dofs`], of the ring's `[y, z]`. `centre` is then the ring's rest
    /// position, and a run draws the circle at the ring's mean position over the recorded
    /// samples ([`crate::run::ContactReport`]).
    pub moves_with: Option<[usize; 2]>,
}
