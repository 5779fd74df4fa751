//! The verdict on a run (P`n`, quasi-periodic, chaotic, transient, undetermined) from the
//! evidence of the other analyses, with a one-line reason.
//!
//! # Decision order
//! 1. **Periodic**: the Poincaré points recur with period `n` and do not drift
//!    ([`PoincareAnalysis::period`]). When a Floquet result is given it must agree: shooting
//!    converged to a P`n` orbit with every multiplier inside the unit circle; a converged but
//!    unstable or different orbit makes the run *undetermined*. A clearly positive Lyapunov
//!    exponent contradicts a period (undetermined). A period above [`HIGH_PERIOD`] needs at least
//!    [`HIGH_PERIOD_MIN_REPEATS`]`·n` samples: with fewer, a high period and chaos cannot be told
//!    apart (undetermined, never "P37" from 120 points).
//! 2. **Chaotic** only when the largest Lyapunov exponent is clearly positive **and** the 0–1
//!    test agrees (`K ≥` [`K_CHAOTIC`]). Either one alone is not enough.
//! 3. **Quasi-periodic** when the points are not drifting, the exponent is ≈ 0, and the points
//!    lie on a closed curve ([`crate::analysis::poincare::CurveTest`]) or the spectral lines are
//!    incommensurate ([`SpectralEvidence::incommensurate`]). Without an exponent, a closed curve
//!    together with a regular 0–1 result (`K ≤` [`K_REGULAR`]) is accepted: two independent
//!    pieces of evidence, and the 0–1 test alone cannot tell periodic from quasi-periodic.
//! 4. **Transient** when the Poincaré points are still drifting (including a period candidate
//!    whose orbit points move: the slow transient near a bifurcation that imitates a period).
//! 5. Otherwise **undetermined**, with the disagreement spelled out.

use super::floquet::{classify_multipliers, FloquetClassification, FloquetOptions};
use super::poincare::{self, PoincareAnalysis, PoincareOptions};
use super::spectrum::Peak;
use super::zero_one::{zero_one_test_scaled, ZeroOne};
use crate::error::{Error, Result};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// Periods above this need [`HIGH_PERIOD_MIN_REPEATS`] repetitions in the record. The seed's
/// highest period is 16 (Table 4); 32 is the next doubling.
pub const HIGH_PERIOD: usize = 32;

/// Repetitions a period above [`HIGH_PERIOD`] must show. A chaotic record of N points has N
/// distinct points and, by chance, near-recurrences at some lag; four clean repetitions of every
/// one of `n > 32` points do not happen by chance.
pub const HIGH_PERIOD_MIN_REPEATS: usize = 4;

/// Half-width (per revolution) of the band of exponents called zero. Finite-time estimates of an
/// exactly zero exponent scatter by ~1/N_rev (10⁻³ for 10³ revolutions); a stable orbit of the
/// seed rig, damped at ξ ≈ 4 %, has λ ≈ −2πξ/γ ≤ −0.04 per revolution for speed ratios γ ≤ 6;
/// chaotic motions of such rotors show λ ~ 0.05–0.5 per revolution. 0.01 (e-folding in 100
/// revolutions) separates the three.
pub const LYAPUNOV_ZERO_BAND: f64 = 0.01;

/// Number of standard uncertainties an exponent must clear to be "clearly" positive or negative.
pub const LYAPUNOV_SIGMAS: f64 = 3.0;

/// The 0–1 test agrees with chaos at `K ≥ 0.8`: Gottwald & Melbourne (2009) report K > 0.9 for
/// chaotic maps with N ≈ 10³–10⁴; weak chaos with short records gives intermediate values, which
/// are not called either way.
pub const K_CHAOTIC: f64 = 0.8;

/// The 0–1 test says regular at `K ≤ 0.2` (periodic and quasi-periodic records of 10³ points
/// give K ≲ 0.1).
pub const K_REGULAR: f64 = 0.2;

/// Largest denominator tried when looking for a common rational structure of the spectral lines.
pub const SPECTRAL_MAX_DENOMINATOR: usize = HIGH_PERIOD;

/// The motion of a run. Serialises to `"P1"`, `"P2"`, …, `"quasi-periodic"`, `"chaotic"`,
/// `"transient"`, `"undetermined"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// Periodic with period `n` revolutions (`n ≥ 1`).
    P(usize),
    QuasiPeriodic,
    Chaotic,
    Transient,
    Undetermined,
}

impl Verdict {
    /// The verdict string of the `--json` interface.
    pub fn as_str(&self) -> std::borrow::Cow<'static, str> {
        match self {
            Verdict::P(n) => format!("P{n}").into(),
            Verdict::QuasiPeriodic => "quasi-periodic".into(),
            Verdict::Chaotic => "chaotic".into(),
            Verdict::Transient => "transient".into(),
            Verdict::Undetermined => "undetermined".into(),
        }
    }

    /// The period in revolutions, for `P(n)`.
    pub fn period(&self) -> Option<usize> {
        match self {
            Verdict::P(n) => Some(*n),
            _ => None,
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.as_str())
    }
}

impl std::str::FromStr for Verdict {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "quasi-periodic" => Verdict::QuasiPeriodic,
            "chaotic" => Verdict::Chaotic,
            "transient" => Verdict::Transient,
            "undetermined" => Verdict::Undetermined,
            _ => match s.strip_prefix('P').and_then(|d| d.parse::<usize>().ok()) {
                Some(n) if n >= 1 && !s[1..].starts_with('+') && !s[1..].starts_with('0') => {
                    Verdict::P(n)
                }
                _ => return Err(Error::input(format!("unknown verdict {s:?}"))),
            },
        })
    }
}

impl Serialize for Verdict {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&self.as_str())
    }
}

impl<'de> Deserialize<'de> for Verdict {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Largest Lyapunov exponent of a run, filled by the caller (the tangent dynamics live in the
/// solver). Serialises as `{"per_s": .., "per_rev": .., "uncertainty_per_rev": ..}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lyapunov {
    /// Exponent per second (1/s).
    pub per_s: f64,
    /// Exponent per revolution (`per_s · 2π/Ω`).
    pub per_rev: f64,
    /// Standard uncertainty of `per_rev` (e.g. spread of the finite-time estimates over blocks
    /// of the record divided by √blocks).
    pub uncertainty_per_rev: f64,
}

impl Lyapunov {
    /// `λ − 3σ > band`.
    pub fn clearly_positive(&self) -> bool {
        self.per_rev - LYAPUNOV_SIGMAS * self.uncertainty_per_rev > LYAPUNOV_ZERO_BAND
    }
    /// `λ + 3σ < −band`.
    pub fn clearly_negative(&self) -> bool {
        self.per_rev + LYAPUNOV_SIGMAS * self.uncertainty_per_rev < -LYAPUNOV_ZERO_BAND
    }
    /// `|λ| ≤ band + 3σ` with `σ ≤ band` (a zero is only claimed when the estimate is precise
    /// enough to be distinguished from the stable and chaotic ranges).
    pub fn about_zero(&self) -> bool {
        self.uncertainty_per_rev <= LYAPUNOV_ZERO_BAND
            && self.per_rev.abs() <= LYAPUNOV_ZERO_BAND + LYAPUNOV_SIGMAS * self.uncertainty_per_rev
    }
}

/// Result of a shooting run (filled by the caller), checked here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FloquetEvidence {
    /// Period (revolutions) of the orbit shooting looked for.
    pub period: usize,
    /// Shooting converged.
    pub converged: bool,
    /// Multipliers `(re, im)` of the converged orbit's monodromy matrix.
    pub multipliers: Vec<(f64, f64)>,
}

impl FloquetEvidence {
    /// Stability and critical multipliers.
    pub fn classification(&self) -> FloquetClassification {
        classify_multipliers(&self.multipliers, &FloquetOptions::default())
    }
}

/// The significant spectral lines of a run and the spectrum's resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectralEvidence {
    /// Lines, e.g. from [`crate::analysis::spectrum::Spectrum::peaks`].
    pub peaks: Vec<Peak>,
    /// Resolution in orders (1 / n_revs).
    pub resolution: f64,
}

impl SpectralEvidence {
    /// The smallest `m ≤` [`SPECTRAL_MAX_DENOMINATOR`] such that every line lies within half a
    /// bin of a multiple of `1/m` (a P`m` motion has its lines at orders `j/m`; the peak of an
    /// off-bin line is at most half a bin away). `None` if no line or none fits.
    pub fn common_denominator(&self) -> Option<usize> {
        if self.peaks.is_empty() {
            return None;
        }
        let half_bin = 0.5 * self.resolution * (1.0 + 1e-9) + 1e-12;
        (1..=SPECTRAL_MAX_DENOMINATOR).find(|&m| {
            self.peaks.iter().all(|p| {
                let x = p.order * m as f64;
                (x - x.round()).abs() <= half_bin * m as f64
            })
        })
    }

    /// At least two lines and no common denominator: the lines are not harmonics of one
    /// sub-harmonic of order ≥ 1/32. With coarse resolution (Δ ≳ 1/32²) any frequency is close to
    /// some `j/m` (Dirichlet), so this test only detects incommensurability in long records; it
    /// never calls a P`m ≤ 32` spectrum incommensurate.
    pub fn incommensurate(&self) -> bool {
        self.peaks.len() >= 2 && self.common_denominator().is_none()
    }
}

/// Everything the classifier looks at. Serialisable for the CLI's JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    pub poincare: PoincareAnalysis,
    pub lyapunov: Option<Lyapunov>,
    pub zero_one: Option<ZeroOne>,
    pub spectrum: Option<SpectralEvidence>,
    pub floquet: Option<FloquetEvidence>,
}

impl Evidence {
    /// Poincaré analysis of `points` and the 0–1 test on coordinate `observable` of them; the
    /// caller adds the Lyapunov exponent, spectrum and Floquet results.
    pub fn from_points<P: AsRef<[f64]>>(
        points: &[P],
        opts: &PoincareOptions,
        observable: usize,
    ) -> Result<Self> {
        let poincare = poincare::analyse(points, opts)?;
        if observable >= poincare.dim {
            return Err(Error::input(format!(
                "evidence: observable {observable} out of range for points of dimension {}",
                poincare.dim
            )));
        }
        let phi: Vec<f64> = points.iter().map(|p| p.as_ref()[observable]).collect();
        let zero_one = zero_one_test_scaled(&phi, poincare.scale);
        Ok(Self {
            poincare,
            lyapunov: None,
            // "Constant" relative to the orbit (the Poincaré analysis's scale), not to |mean|.
            zero_one,
            spectrum: None,
            floquet: None,
        })
    }
}

/// A verdict and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    pub verdict: Verdict,
    pub reason: String,
}

fn done(verdict: Verdict, reason: String) -> Classification {
    Classification { verdict, reason }
}

fn lyap_str(l: &Option<Lyapunov>) -> String {
    match l {
        Some(l) => format!("λ = {:.3e} ± {:.1e} /rev", l.per_rev, l.uncertainty_per_rev),
        None => "no Lyapunov exponent".into(),
    }
}

fn k_str(z: &Option<ZeroOne>) -> String {
    match z {
        Some(z) => format!("0–1 K = {:.2}", z.k),
        None => "no 0–1 test".into(),
    }
}

/// Classify a run (see the module documentation for the order of the tests).
pub fn classify(e: &Evidence) -> Classification {
    use Verdict::*;
    let p = &e.poincare;
    let lyap = e.lyapunov;
    let lpos = lyap.is_some_and(|l| l.clearly_positive());
    let lzero = lyap.is_some_and(|l| l.about_zero());

    // 1. Periodic.
    if let Some(n) = p.period {
        if n > HIGH_PERIOD && p.n_samples < HIGH_PERIOD_MIN_REPEATS * n {
            return done(
                Undetermined,
                format!(
                    "points recur with period {n} but only {} samples (< {}·{n}): a period this high \
                     cannot be told from chaos; run longer",
                    p.n_samples, HIGH_PERIOD_MIN_REPEATS
                ),
            );
        }
        if lpos {
            return done(
                Undetermined,
                format!(
                    "Poincaré points recur with period {n} but {} is clearly positive: evidence disagrees",
                    lyap_str(&lyap)
                ),
            );
        }
        let base = format!(
            "{} recur{} with period {n} (residual {:.1e}, drift {:.1e} of the orbit size)",
            match p.distinct {
                1 => "1 Poincaré point".to_string(),
                k => format!("{k} Poincaré points"),
            },
            if p.distinct == 1 { "s" } else { "" },
            p.recurrence_residual,
            p.class_drift
        );
        return match &e.floquet {
            Some(f) if f.converged => {
                let fc = f.classification();
                if f.period != n {
                    done(
                        Undetermined,
                        format!("{base}, but shooting converged to a P{} orbit", f.period),
                    )
                } else if !fc.stable {
                    done(
                        Undetermined,
                        format!(
                            "{base}, but the P{n} orbit found by shooting is unstable (max |μ| = {:.4})",
                            fc.max_modulus
                        ),
                    )
                } else {
                    done(
                        P(n),
                        format!(
                            "{base}; confirmed by shooting, max |μ| = {:.4}",
                            fc.max_modulus
                        ),
                    )
                }
            }
            Some(_) => done(
                P(n),
                format!("{base}; shooting did not converge (Poincaré evidence only)"),
            ),
            None => done(P(n), base),
        };
    }

    // 2. Chaotic.
    if lpos {
        return match &e.zero_one {
            Some(z) if z.k >= K_CHAOTIC => done(
                Chaotic,
                format!(
                    "{} and {} agree; {} distinct Poincaré points{}",
                    lyap_str(&lyap),
                    k_str(&e.zero_one),
                    p.distinct,
                    if p.distinct_capped { "+" } else { "" }
                ),
            ),
            Some(_) => done(
                Undetermined,
                format!(
                    "{} is clearly positive but {} does not confirm chaos",
                    lyap_str(&lyap),
                    k_str(&e.zero_one)
                ),
            ),
            None => done(
                Undetermined,
                format!(
                    "{} is clearly positive but the 0–1 test is unavailable ({} samples < {})",
                    lyap_str(&lyap),
                    p.n_samples,
                    super::zero_one::MIN_SAMPLES
                ),
            ),
        };
    }

    // 3. Quasi-periodic.
    let closed = p.curve.is_some_and(|c| c.closed);
    let incommensurate = e.spectrum.as_ref().is_some_and(|s| s.incommensurate());
    if !p.drifting && (closed || incommensurate) {
        let what = match (closed, incommensurate) {
            (true, true) => "points on a closed curve and incommensurate spectral lines",
            (true, false) => "points on a closed curve",
            _ => "incommensurate spectral lines",
        };
        if lzero {
            return done(QuasiPeriodic, format!("{what}, {} (≈ 0)", lyap_str(&lyap)));
        }
        if lyap.is_none() && closed && e.zero_one.as_ref().is_some_and(|z| z.k <= K_REGULAR) {
            return done(
                QuasiPeriodic,
                format!(
                    "{what} and {} (regular); {}",
                    k_str(&e.zero_one),
                    lyap_str(&lyap)
                ),
            );
        }
    }

    // 4. Transient.
    if p.drifting {
        let why = match p.candidate_period {
            Some(m) => format!(
                "points recur with period {m} but the orbit points drift by {:.1e} of the orbit size \
                 between the two halves",
                p.class_drift
            ),
            None => format!(
                "centroid shift {:.2e}, spread ratio {:.3} between the two halves",
                p.centroid_shift, p.spread_ratio
            ),
        };
        return done(Transient, format!("still drifting: {why}; run longer"));
    }

    // 5. Undetermined.
    done(
        Undetermined,
        format!(
            "evidence disagrees or is missing: {} distinct points{}, no period ≤ {} within tolerance \
             (best {} at residual {:.1e}), closed curve: {}, incommensurate lines: {}, {}, {}",
            p.distinct,
            if p.distinct_capped { "+" } else { "" },
            p.max_period_searched,
            p.best_n,
            p.recurrence_residual,
            closed,
            incommensurate,
            lyap_str(&lyap),
            k_str(&e.zero_one)
        ),
    )
}
