//! Stability of a periodic orbit from its Floquet multipliers, and the type of bifurcation the
//! critical multipliers announce.
//!
//! The multipliers `μ_i` are the eigenvalues of the monodromy matrix `Φ(T)` of a period-`T`
//! orbit (for a P`n` orbit of a rotor, `T = n` revolutions; the shooting solver provides `Φ` as
//! the product of regime propagators and saltation matrices). The orbit is asymptotically stable
//! when every `|μ_i| < 1`. A multiplier leaving the unit circle (Seydel, *Practical Bifurcation and
//! Stability Analysis*, 3rd ed., 2010, §7.4; Nayfeh & Balachandran, *Applied Nonlinear Dynamics*,
//! 1995, §5.4):
//! * through **+1**: cyclic fold (saddle-node of cycles; also symmetry-breaking / transcritical,
//!   which the multipliers alone cannot tell apart);
//! * through **−1**: period doubling (a P`2n` orbit is born or dies);
//! * as a **complex pair** `e^{±iθ}`: Neimark–Sacker (secondary Hopf): a torus, i.e.
//!   quasi-periodic motion (or phase locking if `θ/2π` is rational of small denominator).
//!
//! Trivial multiplier: the rotor under unbalance is a **forced, non-autonomous** system whose
//! period is fixed by the forcing, so no multiplier is trivially +1 and all are used. For an
//! autonomous system (self-excited whirl with unknown period) the flow direction gives one exact
//! +1 multiplier; set [`FloquetOptions::autonomous`] to drop the multiplier nearest +1.
//!
//! In a non-smooth system (the looseness law) multipliers can also jump across the unit circle at
//! a grazing bifurcation; the classification still names the crossing direction.

use serde::{Deserialize, Serialize};

/// Default width of the band around the unit circle in which a multiplier is "critical". Shooting
/// converges the orbit to ~10⁻¹⁰ and the monodromy matrix's eigenvalues are then accurate to
/// ~10⁻⁸; 10⁻³ flags an orbit as near-bifurcation well before the crossing (a multiplier of
/// modulus 0.999 means a transient decaying only over ~10³ periods, which time integration
/// mistakes for a different motion).
pub const DEFAULT_CRITICAL_TOL: f64 = 1e-3;

/// A Floquet multiplier as a complex number. Implemented for `(re, im)` pairs and `faer::c64`.
pub trait Multiplier: Copy {
    /// `(re, im)`.
    fn re_im(self) -> (f64, f64);
}

impl Multiplier for (f64, f64) {
    fn re_im(self) -> (f64, f64) {
        self
    }
}

impl Multiplier for [f64; 2] {
    fn re_im(self) -> (f64, f64) {
        (self[0], self[1])
    }
}

impl Multiplier for faer::c64 {
    fn re_im(self) -> (f64, f64) {
        (self.re, self.im)
    }
}

/// Options of [`classify_multipliers`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FloquetOptions {
    /// Critical band: multipliers with `|μ| ≥ 1 − tol` are reported (default
    /// [`DEFAULT_CRITICAL_TOL`]). Also the tolerance on `|Im μ| / |μ|` for "real".
    pub tol: f64,
    /// Drop the multiplier nearest +1 (autonomous systems only; default false).
    pub autonomous: bool,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        Self {
            tol: DEFAULT_CRITICAL_TOL,
            autonomous: false,
        }
    }
}

/// How a critical multiplier crosses the unit circle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Bifurcation {
    /// Real multiplier at +1: cyclic fold.
    CyclicFold,
    /// Real multiplier at −1: period doubling.
    PeriodDoubling,
    /// Complex pair on the circle: Neimark–Sacker (torus).
    NeimarkSacker,
}

/// A multiplier in the critical band (one per complex pair, the one with `Im μ > 0`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalMultiplier {
    pub re: f64,
    pub im: f64,
    pub modulus: f64,
    /// Argument θ (rad) in [0, π].
    pub angle: f64,
    pub kind: Bifurcation,
    /// `|μ| > 1`: already crossed (the orbit is unstable through it).
    pub outside: bool,
}

/// Stability and critical multipliers of a periodic orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FloquetClassification {
    /// All used multipliers strictly inside the unit circle.
    pub stable: bool,
    /// Largest modulus.
    pub max_modulus: f64,
    /// Multipliers with `|μ| ≥ 1 − tol`, by decreasing modulus.
    pub critical: Vec<CriticalMultiplier>,
    /// Multipliers used (after dropping the trivial one if autonomous).
    pub n_used: usize,
}

impl FloquetClassification {
    /// The kind of the dominant critical multiplier, if any.
    pub fn leading_bifurcation(&self) -> Option<Bifurcation> {
        self.critical.first().map(|c| c.kind)
    }
}

/// Classify multipliers (see the module documentation). Non-finite multipliers make the orbit
/// unstable (`max_modulus = ∞`) and are not listed as critical.
pub fn classify_multipliers<M: Multiplier>(
    multipliers: &[M],
    opts: &FloquetOptions,
) -> FloquetClassification {
    let mut mu: Vec<(f64, f64)> = multipliers.iter().map(|m| m.re_im()).collect();
    if opts.autonomous && !mu.is_empty() {
        let (i, _) = mu
            .iter()
            .enumerate()
            .map(|(i, &(re, im))| (i, (re - 1.0).hypot(im)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("non-empty");
        mu.remove(i);
    }
    let mut max_modulus = 0.0_f64;
    let mut critical = Vec::new();
    for &(re, im) in &mu {
        let r = re.hypot(im);
        if !r.is_finite() {
            max_modulus = f64::INFINITY;
            continue;
        }
        max_modulus = max_modulus.max(r);
        if r < 1.0 - opts.tol || im < 0.0 && im.abs() > opts.tol * r {
            // Inside the band, or the lower member of a complex pair (listed once).
            continue;
        }
        let kind = if im.abs() <= opts.tol * r {
            if re > 0.0 {
                Bifurcation::CyclicFold
            } else {
                Bifurcation::PeriodDoubling
            }
        } else {
            Bifurcation::NeimarkSacker
        };
        critical.push(CriticalMultiplier {
            re,
            im,
            modulus: r,
            angle: im.atan2(re).abs(),
            kind,
            outside: r > 1.0,
        });
    }
    critical.sort_by(|a, b| b.modulus.total_cmp(&a.modulus));
    FloquetClassification {
        stable: max_modulus < 1.0,
        max_modulus,
        critical,
        n_used: mu.len(),
    }
}
