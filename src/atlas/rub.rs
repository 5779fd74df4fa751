//! The rub template of the atlas: a partial (normal-tight) rub at the main disc, run where the
//! literature puts its fractional orders.
//!
//! At the first critical speed a partial rub only truncates the orbit and adds harmonics: the
//! motion stays period-1 (atlas of session 6, at penetrations of 5–30 %). Its sub-harmonics
//! belong to speeds above twice the first critical (Ehrich, *J. Vib. Acoust.* 110 (1988);
//! Muszynska, *Rotordynamics*, 2005; Chu & Zhang, *J. Sound Vib.* 210 (1998)): each
//! contact kicks the rotor, which answers at its natural frequency, stiffened by the part of
//! the period spent in contact; when the speed is near `n` times that frequency the kicks
//! lock to every `n`-th revolution and the motion is period-`n`, 1/nX. With a stator about ten
//! times stiffer than the shaft and contact 20–40 % of the time the stiffened frequency is
//! about 1.2–1.8 ω₁, so 1/2X falls at about 2.4–3.6 N₁ (the scan of `cases/jeffcott_rub.toml`
//! in docs/faults.md, "Rub sub-harmonics", finds P3 at 2.17 N₁ and P2 from 2.4 to 3.6 N₁).
//!
//! The template therefore runs at `N_r = ` [`RUB_SPEED_FACTOR`]` × N₁` (or the running speed,
//! if higher) and places the stator from the healthy 1X orbit there (the linear unbalance
//! response of the healthy rig, whose supports are linear): a ring of radius
//! [`RING_FACTOR`]` · R₁` whose top the healthy orbit would penetrate by a fraction `p` of its
//! diameter. The run-up goes from 0.3 N₁ to
//! `N_r`, through the first critical, [`RUB_RUNUP_FACTOR`] times slower than the budget's, and
//! its 1/2X Bode curve shows where the half order starts.

use super::templates::{checked, FaultKind, Rig, Template, RPM};
use crate::error::{Error, Result};
use crate::fault::rub::RubSpec;
use crate::fault::FaultSpec;
use crate::model::LinearSupport;
use crate::model::NodeDof;

/// Speed of the rub runs as a multiple of the first critical speed.
pub const RUB_SPEED_FACTOR: f64 = 2.8;

/// Radius of the stator ring (its clearance) in healthy orbits `R₁`: large against the orbit,
/// so that the ring is locally a stator segment above the rotor. A ring of `2R₁(1 − p)`
/// (session 6) wraps the orbit closely; at 2.8 N₁ on `jeffcott_loose` the rotor then fell into
/// a synchronous full rub (in contact 100 %, 1X 3.8–5.3 R₁, no fractional order), while the
/// ring of `6 R₁` gives the period-2 bounce (docs/atlas.md).
pub const RING_FACTOR: f64 = 6.0;

/// The rub run-up's revolutions in the budget's ([`super::templates::Variant::runup_factor`]).
/// The period-2 motion sets in only once the contacts lock to every second revolution, which
/// takes tens of revolutions; a run-up must hold it over four periods for its window to
/// follow (`analysis::runup_period`). On `jeffcott_loose --quick` (0.3 → 2.8 N₁) the
/// budget's 60 revolutions showed no period 2 at any severity, 150–240 showed it at s1 and
/// only at some of those rates at s2 and s3 (8–27 revolutions, or none), and 270–420 at all
/// three (at least 21 revolutions; 300: 79, 31, 24). Five times the budget, 0.3 s of CPU per
/// run-up there.
pub const RUB_RUNUP_FACTOR: usize = 5;

/// The three penetrations, as fractions of the healthy orbit's diameter at `N_r`.
pub const PENETRATIONS: [f64; 3] = [0.15, 0.3, 0.5];

impl Rig {
    /// The healthy 1X semi-major axis (m) at `node` and `speed_rpm`, from the linear unbalance
    /// response: `R₊ = (U_y + i U_z)/2`, `R₋ = (Ū_y + i Ū_z)/2`, semi-major `|R₊| + |R₋|`.
    pub fn linear_semi_major(&self, node: usize, speed_rpm: f64) -> Result<f64> {
        let u = crate::linear::unbalance::response_at(
            &self.model,
            speed_rpm * RPM,
            LinearSupport::Contact,
        )?;
        let (uy, uz) = (
            u[self.model.dof(node, NodeDof::Y)],
            u[self.model.dof(node, NodeDof::Z)],
        );
        let i = faer::c64::new(0.0, 1.0);
        let rp = (uy + i * uz) * 0.5;
        let rm = (uy.conj() + i * uz.conj()) * 0.5;
        Ok(rp.norm() + rm.norm())
    }

    /// The rub template (module documentation).
    pub(super) fn rub(&self) -> Result<Template> {
        let node = self.main_disc;
        let (_, mean) = self
            .orbit_at(node)
            .ok_or_else(|| Error::input(format!("no healthy orbit at node {node}")))?;
        let speed = (RUB_SPEED_FACTOR * self.n1_rpm).max(self.speed_rpm);
        let r1 = self.linear_semi_major(node, speed)?;
        if !(r1.is_finite() && r1 > 0.0) {
            return Err(Error::input(format!(
                "the healthy orbit at node {node} and {speed:.0} r/min is zero: no clearance can \
                 be set relative to it"
            )));
        }
        let k_c = 10.0 * self.k_ref();
        let m = self
            .model
            .discs
            .iter()
            .find(|d| d.0 == node)
            .map_or(self.mass, |d| d.1.mass);
        let damping = 2.0 * 0.05 * (k_c * m).sqrt();
        // A partial (normal-tight) rub: a large ring, locally a stator segment above the
        // rotor, whose top is (1 − 2p)R₁ above the healthy mean position, so that the top of
        // the healthy orbit (+R₁) penetrates it by 2pR₁, the fraction p of its diameter.
        let mut variants = Vec::new();
        let clearance = RING_FACTOR * r1;
        for (s, p) in PENETRATIONS.iter().enumerate() {
            let mut c = self.case.clone();
            let offset_y = mean[0] + r1 * (1.0 - 2.0 * p) - clearance;
            c.fault.push(FaultSpec::Rub(RubSpec {
                node,
                clearance,
                stiffness: k_c,
                damping,
                friction: 0.1,
                offset_y,
                offset_z: mean[1],
                radius: None,
                slip_velocity: None,
                stator_mass: None,
                stator_stiffness: None,
                stator_damping: None,
            }));
            checked(&c, "rub")?;
            let mut v = self.variant(
                FaultKind::Rub,
                s + 1,
                format!(
                    "penetration {:.0} % of 2R₁ (top gap {:.3} µm) at {speed:.0} r/min",
                    100.0 * p,
                    (1.0 - 2.0 * p) * r1 * 1e6
                ),
                c,
            );
            v.speed_rpm = speed;
            v.runup_rpm = (0.3 * self.n1_rpm, speed);
            v.transient_factor = 3;
            v.runup_factor = RUB_RUNUP_FACTOR;
            variants.push(v);
        }
        Ok(Template::Variants {
            how: format!(
                "A partial rub at node {node} (the main disc), run at N_r = {RUB_SPEED_FACTOR} N₁ \
                 = {speed:.0} r/min (N₁ = {:.0} r/min): at the first critical a partial rub stays \
                 period-1, its fractional orders belong above 2 N₁, where the contacts lock to \
                 every second or third revolution (Ehrich 1988; Muszynska 2005; Chu & Zhang \
                 1998). A stator ring of radius c = {RING_FACTOR} R₁ = {:.3} µm (R₁ = {:.3} µm, \
                 the healthy 1X semi-major axis there at N_r: a ring large against the orbit, \
                 locally a stator segment above the rotor) whose top is (1 − 2p) R₁ above the \
                 healthy mean position, so that the healthy orbit would enter it at the top by \
                 a fraction p of its diameter. Contact stiffness k_c = 10 M ω₁² = {k_c:.3e} N/m (M = {:.3} kg), 5 % \
                 contact damping, friction μ = 0.1. Severity: p = {}; the run-up goes from 0.3 \
                 N₁ to N_r in {RUB_RUNUP_FACTOR} times the budget's revolutions, so that the \
                 period-2 motion holds over four periods and chooses the tracking window.",
                self.n1_rpm,
                clearance * 1e6,
                r1 * 1e6,
                self.mass,
                PENETRATIONS.map(|p| format!("{:.0} %", 100.0 * p)).join(", "),
            ),
            variants,
        })
    }
}
