//! The analyses of a run applied to a measured record (two probe signals from a machine or
//! another code): resampling at equal shaft angles ([`super::resample`]), trimming to the last
//! [`whole_period_revs`] revolutions (so that the lines of P1–P4, P6 motions fall on bins),
//! once-per-revolution Poincaré section, amplitude and full spectra, signatures and the
//! verdict.
//!
//! What a measured signal cannot give: the largest Lyapunov exponent and the Floquet
//! multipliers need the equations of motion (tangent dynamics, monodromy matrix), so the
//! verdict rests on the Poincaré recurrence, the closed-curve and 0–1 tests and the spectral
//! lines ([`super::verdict`]): a period is called from recurrence alone, chaos is never called
//! (it needs a positive exponent), quasi-periodic only with a closed curve *and* a regular
//! 0–1 test (≥ 1000 revolutions). Each such limit is a warning of the result.

use super::resample::{resample, whole_period_revs, AngleRecord, ShaftAngle};
use super::signatures::{FullSpectrum, Signatures};
use super::spectrum::{amplitude_spectrum, Spectrum, Window, DEFAULT_PEAK_THRESHOLD};
use super::verdict::{classify, Classification, Evidence, SpectralEvidence};
use super::PoincareOptions;
use crate::error::Result;

/// Speeds of the revolutions differing by more than this fraction give a warning: the
/// analyses assume a steady state.
pub const SPEED_SPREAD_WARNING: f64 = 0.01;

/// Everything computed from a measured record.
#[derive(Debug, Clone)]
pub struct MeasuredAnalysis {
    /// The record at equal angles (signals `[y, z]`).
    pub record: AngleRecord,
    /// Once-per-revolution `(y, z)` at φ = 2π(k+1).
    pub poincare: Vec<[f64; 2]>,
    pub spectrum_y: Spectrum,
    pub spectrum_z: Spectrum,
    pub full_spectrum: FullSpectrum,
    pub evidence: Evidence,
    pub classification: Classification,
    pub signatures: Signatures,
    pub peak_to_peak: [f64; 2],
    /// What this analysis could not do or assumed, one sentence each.
    pub warnings: Vec<String>,
}

impl MeasuredAnalysis {
    pub fn y(&self) -> &[f64] {
        &self.record.signals[0]
    }
    pub fn z(&self) -> &[f64] {
        &self.record.signals[1]
    }
}

/// Resample `y(t)`, `z(t)` at `samples_per_rev` angles per revolution and analyse them as a
/// run is analysed (module documentation).
pub fn analyse_measured(
    t: &[f64],
    y: &[f64],
    z: &[f64],
    angle: &ShaftAngle,
    samples_per_rev: usize,
) -> Result<MeasuredAnalysis> {
    let mut record = resample(t, &[y, z], angle, samples_per_rev)?;
    record.keep_last(whole_period_revs(record.n_revs));
    let mut warnings = vec![
        "no Lyapunov exponent and no Floquet check for a measured signal (they need the \
         equations of motion): a period rests on the Poincaré recurrence alone and chaos is \
         not called"
            .to_string(),
    ];
    let (lo, hi) = record
        .rev_speed_rpm
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
    if (hi - lo) > SPEED_SPREAD_WARNING * record.speed_rpm {
        warnings.push(format!(
            "the speed varies from {lo:.2} to {hi:.2} r/min over the record: resampled per \
             revolution, but the verdict assumes a steady state"
        ));
    }
    let spr = record.samples_per_rev;
    let (ys, zs) = (&record.signals[0], &record.signals[1]);
    let poincare = super::poincare::once_per_rev(ys, zs, spr);
    let peak_to_peak = [
        super::poincare::peak_to_peak(ys),
        super::poincare::peak_to_peak(zs),
    ];
    let spectrum_y = amplitude_spectrum(ys, spr, Window::Rectangular)?;
    let spectrum_z = amplitude_spectrum(zs, spr, Window::Rectangular)?;
    let full_spectrum = FullSpectrum::from_spectra(&spectrum_y, &spectrum_z)?;
    // The same evidence a run builds (crate::run), without the exponent and the shooting.
    let popts = PoincareOptions {
        scale: Some(
            peak_to_peak[0]
                .hypot(peak_to_peak[1])
                .max(f64::MIN_POSITIVE),
        ),
        ..Default::default()
    };
    let mut evidence = Evidence::from_points(&poincare, &popts, 0)?;
    evidence.spectrum = Some(SpectralEvidence {
        peaks: spectrum_y.peaks(DEFAULT_PEAK_THRESHOLD),
        resolution: 1.0 / record.n_revs as f64,
    });
    if evidence.zero_one.is_none() {
        warnings.push(format!(
            "0–1 test skipped: {} revolutions (it needs at least {})",
            poincare.len(),
            super::zero_one::MIN_SAMPLES
        ));
    }
    let classification = classify(&evidence);
    let signatures =
        Signatures::compute(ys, zs, spr, record.phi0, classification.verdict.period())?;
    Ok(MeasuredAnalysis {
        record,
        poincare,
        spectrum_y,
        spectrum_z,
        full_spectrum,
        evidence,
        classification,
        signatures,
        peak_to_peak,
        warnings,
    })
}
