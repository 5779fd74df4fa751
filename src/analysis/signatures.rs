//! Diagnostic signatures of a two-probe record: harmonic amplitudes and phases by order, the
//! forward and backward parts of the full spectrum, the orbit's shape, sub- and
//! super-harmonic ratios and the DC shift — the features a diagnostics engineer reads off a
//! machine (Bently & Hatch 2002; Goldman & Muszynska 1999).
//!
//! # Input
//! Two displacement signals `y_n`, `z_n` (same unit, e.g. m) sampled at equal shaft angles,
//! `samples_per_rev` per revolution over a whole number of revolutions, the `n`-th sample at
//! shaft angle `φ_n = φ_0 + 2π n / samples_per_rev` (rad). `φ = 0` is the keyphasor
//! (once-per-revolution mark): for a simulation `φ = Ω t`, the angle of the unbalance forcing
//! `cos(Ωt + β)`.
//!
//! # Harmonics (order tracking on the angle grid)
//! The complex amplitude of order `o` (1X = 1) is the DFT at that order over the last `L`
//! revolutions (`M = L·samples_per_rev` samples, the last ones):
//!
//! ```text
//! X_o = (2/M) Σ_n x_n e^{−i o φ_n},      x ≈ |X_o| cos(o φ + arg X_o)
//! ```
//!
//! exact (to round-off) for a trigonometric polynomial in `φ` below the Nyquist order
//! `samples_per_rev/2` when `L` holds a whole number of periods of every component: `L` is
//! the largest multiple of `m ≤ n_revs` for the first `m` of lcm(6, P), P, 6, 2, 1 not above
//! `n_revs` (P: the motion's period in revolutions when known). Every order is taken over the
//! same `L` revolutions: with `L` a multiple of 6, the 1/2X and 1/3X lines of a P2 or P3
//! motion do not leak into each other or into 1X; a line whose period does not divide `L`
//! (quasi-periodic motion) leaks as in [`super::spectrum`]. Amplitudes are 0-peak; the phase is the cosine phase against the keyphasor
//! at `φ = 0`, the convention of `unbalance` and [`crate::analysis::order_tracking`] (a lag is
//! negative). The phase of a sub-harmonic `p/q` depends on which of `q` keyphasor pulses is
//! called `φ = 0` (the first one of the record's time origin).
//!
//! # Full spectrum (forward and backward whirl)
//! With the complex signal `r = y + i z` (the shaft turns from `y` towards `z`: a positive
//! frequency is forward whirl, as in [`crate::linear::modal::whirl_of`]) and `Y = X_o(y)`,
//! `Z = X_o(z)`, each order is the sum of a forward and a backward circle:
//!
//! ```text
//! r(φ) = R₊ e^{+i o φ} + R₋ e^{−i o φ},    R₊ = (Y + iZ)/2,   R₋ = (Ȳ + iZ̄)/2
//! ```
//!
//! (Goldman & Muszynska, "Application of full spectrum to rotating machinery diagnostics",
//! *Orbit* 20(1), 1999, 17–21; Bently & Hatch, *Fundamentals of Rotating Machinery
//! Diagnostics*, 2002, ch. 8). The orbit of the order is the ellipse with semi-axes
//! `a = |R₊| + |R₋|`, `b = ||R₊| − |R₋||`, major axis at angle `(arg R₊ + arg R₋)/2` from `y`
//! towards `z`, ellipticity `b/a` (0: a line, 1: a circle), precession forward when
//! `|R₊| ≥ |R₋|`, backward otherwise. The full spectrum on every bin comes from the same
//! algebra on the one-sided spectra of `y` and `z` ([`FullSpectrum`]).
//!
//! # Whole orbit, ratios, DC
//! * **Loops**: over one period of the motion (`period_revs` revolutions, the verdict's P`n`)
//!   the sampled orbit's self-crossings and its turning number (net turns of the velocity
//!   vector, positive forward). A forward ellipse has 0 crossings and turning number 1; 1X with
//!   a forward 2X over half its size has an inner loop: 1 crossing, turning number 2 (Bently &
//!   Hatch, ch. 5). Without a period, the crossings of the last revolution and no turning
//!   number.
//! * **Sub-/super-harmonic ratio**: Σ of the semi-major axes `a_k` of the full-spectrum bins
//!   with `0 < order < 1` (resp. `> 1`) whose `a_k` is at least 1 % of the largest one,
//!   divided by the 1X semi-major axis.
//! * **DC shift**: the means of `y` and `z` (static sag, bearing eccentricity, misalignment
//!   preload).

use super::spectrum::{amplitude_spectrum, Spectrum, Window, DEFAULT_PEAK_THRESHOLD};
use crate::error::{Error, Result};
use faer::c64;
use serde::Serialize;
use std::f64::consts::PI;

/// The orders reported, as fractions `(p, q)`: 1/3X, 1/2X, 1X, 3/2X, 2X, 5/2X, 3X, 4X, 5X.
pub const ORDERS: [(u32, u32); 9] = [
    (1, 3),
    (1, 2),
    (1, 1),
    (3, 2),
    (2, 1),
    (5, 2),
    (3, 1),
    (4, 1),
    (5, 1),
];

/// Whirl direction of an orbit: forward (with the spin, `y → z`) or backward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Precession {
    Forward,
    Backward,
}

impl Precession {
    /// Forward when the forward circle is at least as large as the backward one.
    pub fn of(forward: f64, backward: f64) -> Self {
        if forward >= backward {
            Precession::Forward
        } else {
            Precession::Backward
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Precession::Forward => "forward",
            Precession::Backward => "backward",
        }
    }
}

/// The ellipse of one order: `r = R₊ e^{ioφ} + R₋ e^{−ioφ}` (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipse {
    /// Semi-major axis `|R₊| + |R₋|` (signal unit).
    pub semi_major: f64,
    /// Semi-minor axis `||R₊| − |R₋||`.
    pub semi_minor: f64,
    /// `semi_minor / semi_major` (0 for a zero orbit).
    pub ellipticity: f64,
    /// Angle of the major axis from `y` towards `z`, in [−90°, 90°).
    pub major_axis_deg: f64,
    pub precession: Precession,
}

impl Ellipse {
    /// The ellipse of the forward and backward complex amplitudes `R₊`, `R₋`.
    pub fn from_circles(rp: c64, rm: c64) -> Self {
        let (f, b) = (rp.norm(), rm.norm());
        let a = f + b;
        let minor = (f - b).abs();
        let mut ang = 0.5 * (rp.arg() + rm.arg()).to_degrees();
        ang = (ang + 90.0).rem_euclid(180.0) - 90.0;
        Ellipse {
            semi_major: a,
            semi_minor: minor,
            ellipticity: if a > 0.0 { minor / a } else { 0.0 },
            major_axis_deg: ang,
            precession: Precession::of(f, b),
        }
    }
}

/// Amplitudes and phases of one order in `y`, `z` and in the full spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Harmonic {
    /// Order of the running speed (1X = 1).
    pub order: f64,
    /// 0-peak amplitude of `y` and its cosine phase against φ = 0 (degrees).
    pub amplitude_y: f64,
    pub phase_y_deg: f64,
    pub amplitude_z: f64,
    pub phase_z_deg: f64,
    /// Radius `|R₊|` of the forward circle and its phase `arg R₊` (degrees).
    pub forward: f64,
    pub forward_phase_deg: f64,
    /// Radius `|R₋|` of the backward circle and its phase `arg R₋`.
    pub backward: f64,
    pub backward_phase_deg: f64,
    /// The orbit of this order alone.
    pub ellipse: Ellipse,
}

/// The complex amplitude `X_o = (2/M) Σ x_n e^{−i o φ_n}` of order `order` over `x` (module
/// documentation), `φ_n = phi0 + 2π n / samples_per_rev`.
pub fn order_coefficient(x: &[f64], samples_per_rev: usize, phi0: f64, order: f64) -> c64 {
    order_coefficients(&[x], samples_per_rev, phi0, order)[0]
}

/// Largest denominator `q` of an order `p/q` whose phase factors are tabulated over one period.
const TABLE_MAX_DENOMINATOR: usize = 6;

/// [`order_coefficient`] of several records of equal length, sharing the phase factors. For a
/// rational order `p/q` (`q ≤ 6`) the factor `e^{−i o φ_n}` repeats every `q·samples_per_rev`
/// samples, so it is evaluated over one period only and reused (one `sin_cos` per tabulated
/// sample instead of one per sample and record: this was a quarter of a 1000-revolution
/// `simulate`). The first period's factors are bitwise those of the direct formula; later
/// ones are the same values with the argument reduced exactly (the direct formula's argument
/// `o·(φ₀ + step·n)` carries a round-off growing with `n`), so results differ at round-off.
pub fn order_coefficients(
    xs: &[&[f64]],
    samples_per_rev: usize,
    phi0: f64,
    order: f64,
) -> Vec<c64> {
    let step = 2.0 * PI / samples_per_rev as f64;
    let len = xs.first().map_or(0, |x| x.len());
    let factor = |n: usize| {
        let a = -order * (phi0 + step * n as f64);
        c64::new(a.cos(), a.sin())
    };
    let period = (1..=TABLE_MAX_DENOMINATOR)
        .find(|&q| {
            let pq = order * q as f64;
            pq > 0.0 && (pq - pq.round()).abs() <= 1e-12 * pq
        })
        .map(|q| q * samples_per_rev);
    let mut acc = vec![c64::new(0.0, 0.0); xs.len()];
    match period {
        Some(np) => {
            let table: Vec<c64> = (0..np.min(len)).map(factor).collect();
            if let [y, z] = xs {
                // Two records (y and z): both sums in one pass, two independent chains instead
                // of one after the other; each is the same sum in the same order (bitwise).
                let (mut ay, mut az) = (acc[0], acc[1]);
                for (cy, cz) in y.chunks(np).zip(z.chunks(np)) {
                    for ((w, &vy), &vz) in table.iter().zip(cy).zip(cz) {
                        ay += w * vy;
                        az += w * vz;
                    }
                }
                (acc[0], acc[1]) = (ay, az);
            } else {
                for (acc, x) in acc.iter_mut().zip(xs) {
                    for chunk in x.chunks(np) {
                        for (w, &v) in table.iter().zip(chunk) {
                            *acc += w * v;
                        }
                    }
                }
            }
        }
        None => {
            for n in 0..len {
                let w = factor(n);
                for (acc, x) in acc.iter_mut().zip(xs) {
                    *acc += w * x[n];
                }
            }
        }
    }
    let scale = 2.0 / len.max(1) as f64;
    acc.into_iter().map(|a| a * scale).collect()
}

impl Harmonic {
    /// Order `order` of `y`, `z` (whole revolutions, first sample at angle `phi0`).
    pub fn compute(y: &[f64], z: &[f64], samples_per_rev: usize, phi0: f64, order: f64) -> Self {
        let c = order_coefficients(&[y, z], samples_per_rev, phi0, order);
        let (cy, cz) = (c[0], c[1]);
        let (rp, rm) = circles(cy, cz);
        Harmonic {
            order,
            amplitude_y: cy.norm(),
            phase_y_deg: cy.arg().to_degrees(),
            amplitude_z: cz.norm(),
            phase_z_deg: cz.arg().to_degrees(),
            forward: rp.norm(),
            forward_phase_deg: rp.arg().to_degrees(),
            backward: rm.norm(),
            backward_phase_deg: rm.arg().to_degrees(),
            ellipse: Ellipse::from_circles(rp, rm),
        }
    }
}

/// Revolutions the harmonics are taken over (module documentation): the largest multiple of
/// the first of lcm(6, P), P, 6, 2, 1 that is at most `n_revs`.
pub fn harmonic_revs(n_revs: usize, period: Option<usize>) -> usize {
    fn gcd(a: usize, b: usize) -> usize {
        if b == 0 {
            a
        } else {
            gcd(b, a % b)
        }
    }
    let mut cands = Vec::new();
    if let Some(p) = period.filter(|&p| p >= 1) {
        cands.push(6 * p / gcd(6, p));
        cands.push(p);
    }
    cands.extend([6, 2, 1]);
    let m = cands.into_iter().find(|&m| m <= n_revs).unwrap_or(1);
    (n_revs / m) * m
}

/// Forward and backward complex amplitudes `R₊ = (Y + iZ)/2`, `R₋ = (Ȳ + iZ̄)/2` of the
/// complex amplitudes `Y`, `Z` of one order in `y` and `z`.
pub fn circles(y: c64, z: c64) -> (c64, c64) {
    let i = c64::new(0.0, 1.0);
    ((y + i * z) * 0.5, (y.conj() + i * z.conj()) * 0.5)
}

/// `(|R₊|, |R₋|)` of bin `k` of the one-sided spectra `sy`, `sz` ([`FullSpectrum::from_spectra`]).
fn bin_radii(sy: &Spectrum, sz: &Spectrum, k: usize) -> (f64, f64) {
    let (rp, rm) = circles(sy.coefficient(k), sz.coefficient(k));
    (rp.norm(), rm.norm())
}

/// The full spectrum on the bins of a record: forward and backward circle radii per order
/// `k / n_revs`, `k = 0..=N/2` (bin 0 is zero: the means are removed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FullSpectrum {
    pub orders: Vec<f64>,
    pub forward: Vec<f64>,
    pub backward: Vec<f64>,
}

impl FullSpectrum {
    /// From the one-sided spectra of `y` and `z` of the same record: on bin `k`,
    /// `Y_k = A_y e^{iφ_y}`, `Z_k = A_z e^{iφ_z}` and [`circles`]. The phases of the one-sided
    /// spectra are against the first sample; the radii do not depend on that origin.
    pub fn from_spectra(sy: &Spectrum, sz: &Spectrum) -> Result<Self> {
        if sy.amplitude.len() != sz.amplitude.len() || sy.n_revs != sz.n_revs {
            return Err(Error::input(
                "full spectrum: the y and z spectra are of different records",
            ));
        }
        let n = sy.amplitude.len();
        let (mut fw, mut bw) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            let (f, b) = bin_radii(sy, sz, k);
            fw.push(f);
            bw.push(b);
        }
        Ok(FullSpectrum {
            orders: sy.orders(),
            forward: fw,
            backward: bw,
        })
    }

    /// The two-sided view: orders `−N/2..=N/2` (negative: backward), amplitudes; for plots.
    pub fn two_sided(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.orders.len();
        let mut o = Vec::with_capacity(2 * n - 1);
        let mut a = Vec::with_capacity(2 * n - 1);
        for k in (1..n).rev() {
            o.push(-self.orders[k]);
            a.push(self.backward[k]);
        }
        for k in 0..n {
            o.push(self.orders[k]);
            a.push(self.forward[k]);
        }
        (o, a)
    }
}

/// A line of the full spectrum: its order and the semi-major axis `|R₊| + |R₋|` of its orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Line {
    pub order: f64,
    pub amplitude: f64,
    pub forward: f64,
    pub backward: f64,
}

/// Shape of the whole orbit and of its 1X part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitShape {
    /// The order whose ellipse the shape describes: the largest line of [`ORDERS`] (1X for an
    /// unbalance response, 2X for a misalignment), so that a vanishing 1X does not report a
    /// meaningless precession.
    pub order: f64,
    /// Of that order's ellipse.
    pub ellipticity: f64,
    /// Of that order's ellipse.
    pub precession: Precession,
    pub semi_major: f64,
    pub semi_minor: f64,
    pub major_axis_deg: f64,
    /// Revolutions of the period the loops were counted over (`None`: not periodic; the last
    /// revolution was used).
    pub period_revs: Option<usize>,
    /// Self-crossings of the sampled orbit over that period.
    pub crossings: usize,
    /// Net turns of the orbit's velocity over the period (positive forward), when periodic.
    pub turning_number: Option<i64>,
    /// `crossings > 0`.
    pub loops: bool,
}

/// All signatures of a record. See the module documentation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Signatures {
    pub samples_per_rev: usize,
    pub n_revs: usize,
    /// Revolutions (the last ones) the harmonics are taken over ([`harmonic_revs`]).
    pub harmonic_revs: usize,
    /// Harmonics of [`ORDERS`].
    pub harmonics: Vec<Harmonic>,
    pub orbit: OrbitShape,
    /// Σ sub-synchronous semi-major axes / 1X semi-major axis (`None` without a 1X line).
    pub subharmonic_ratio: Option<f64>,
    /// Σ super-synchronous semi-major axes / 1X semi-major axis.
    pub superharmonic_ratio: Option<f64>,
    /// The largest sub-synchronous line of the full spectrum above 1 % (oil whirl at
    /// 0.42–0.49X, rub and looseness at 1/2X, 1/3X).
    pub largest_subsynchronous: Option<Line>,
    /// Means of `y` and `z` (signal unit).
    pub dc_y: f64,
    pub dc_z: f64,
}

impl Signatures {
    /// Signatures of `y`, `z` (whole revolutions of `samples_per_rev` samples, first sample at
    /// shaft angle `phi0` rad); `period_revs` is the motion's period in revolutions when known
    /// (the verdict's P`n`), for the loop count.
    pub fn compute(
        y: &[f64],
        z: &[f64],
        samples_per_rev: usize,
        phi0: f64,
        period_revs: Option<usize>,
    ) -> Result<Self> {
        Self::compute_with_spectra(y, z, samples_per_rev, phi0, period_revs, None)
    }

    /// [`Self::compute`] given the rectangular-window amplitude spectra of `y` and `z`
    /// (`amplitude_spectrum(y, samples_per_rev, Window::Rectangular)`, likewise `z`) when the
    /// caller has them already: a run reports both, and recomputing them was two more
    /// transforms of the whole record. `None` computes them here. Spectra of other records
    /// are refused.
    pub fn compute_with_spectra(
        y: &[f64],
        z: &[f64],
        samples_per_rev: usize,
        phi0: f64,
        period_revs: Option<usize>,
        spectra: Option<(&Spectrum, &Spectrum)>,
    ) -> Result<Self> {
        if y.len() != z.len() {
            return Err(Error::input(format!(
                "signatures: y has {} samples, z {}",
                y.len(),
                z.len()
            )));
        }
        if samples_per_rev < 4 || y.is_empty() || y.len() % samples_per_rev != 0 {
            return Err(Error::input(format!(
                "signatures: {} samples is not a whole number of revolutions of {samples_per_rev} \
                 (≥ 4) samples",
                y.len()
            )));
        }
        if !phi0.is_finite() || y.iter().chain(z).any(|v| !v.is_finite()) {
            return Err(Error::numerical(
                "signatures: a sample or the angle is not finite",
            ));
        }
        let n_revs = y.len() / samples_per_rev;
        let revs = harmonic_revs(n_revs, period_revs);
        let skip = (n_revs - revs) * samples_per_rev;
        let phi_start = phi0 + 2.0 * PI * (n_revs - revs) as f64;
        let harmonics: Vec<Harmonic> = ORDERS
            .iter()
            .map(|&(p, q)| {
                let o = p as f64 / q as f64;
                Harmonic::compute(&y[skip..], &z[skip..], samples_per_rev, phi_start, o)
            })
            .collect();
        let one = harmonics
            .iter()
            .find(|h| h.order == 1.0)
            .expect("1X is one of ORDERS");
        let own;
        let (sy, sz) = match spectra {
            Some((sy, sz)) => {
                let fits = |s: &Spectrum| {
                    s.n_revs == n_revs
                        && s.samples_per_rev == samples_per_rev
                        && s.window == Window::Rectangular
                };
                if !(fits(sy) && fits(sz)) {
                    return Err(Error::input(format!(
                        "signatures: the given spectra ({} and {} revolutions of {} and {} \
                         samples) are not the rectangular-window spectra of this record ({n_revs} \
                         of {samples_per_rev})",
                        sy.n_revs, sz.n_revs, sy.samples_per_rev, sz.samples_per_rev
                    )));
                }
                (sy, sz)
            }
            None => {
                own = (
                    amplitude_spectrum(y, samples_per_rev, Window::Rectangular)?,
                    amplitude_spectrum(z, samples_per_rev, Window::Rectangular)?,
                );
                (&own.0, &own.1)
            }
        };
        let (sub, sup, largest) = ratios::of_spectra(sy, sz, one.ellipse.semi_major, n_revs)?;
        let period = period_revs.filter(|&p| p >= 1 && p <= n_revs.min(MAX_LOOP_PERIOD));
        let span = period.unwrap_or(1) * samples_per_rev;
        let (ty, tz) = (&y[y.len() - span..], &z[z.len() - span..]);
        // The dominant order (1X on ties: it comes first among equals by the ≥ below).
        let dom = harmonics.iter().fold(one, |best, h| {
            if h.ellipse.semi_major > best.ellipse.semi_major {
                h
            } else {
                best
            }
        });
        let e = dom.ellipse;
        let cross = crossings(ty, tz, period.is_some());
        let orbit = OrbitShape {
            order: dom.order,
            ellipticity: e.ellipticity,
            precession: e.precession,
            semi_major: e.semi_major,
            semi_minor: e.semi_minor,
            major_axis_deg: e.major_axis_deg,
            period_revs: period,
            crossings: cross,
            turning_number: period.map(|_| turning_number(ty, tz)),
            loops: cross > 0,
        };
        Ok(Signatures {
            samples_per_rev,
            n_revs,
            harmonic_revs: revs,
            harmonics,
            orbit,
            subharmonic_ratio: sub,
            superharmonic_ratio: sup,
            largest_subsynchronous: largest,
            dc_y: sy.mean,
            dc_z: sz.mean,
        })
    }

    /// The harmonic of `order` (exact match of the [`ORDERS`] value).
    pub fn harmonic(&self, order: f64) -> Option<&Harmonic> {
        self.harmonics.iter().find(|h| h.order == order)
    }

    /// One line for a text summary: 1X, 2X, 1/2X semi-major axes (in µm for a signal in m)
    /// and the precession of the largest order.
    pub fn summary_line(&self, to_um: f64) -> String {
        let a = |o: f64| {
            self.harmonic(o)
                .map(|h| format!("{:.3}", h.ellipse.semi_major * to_um))
                .unwrap_or_else(|| "n/a".into())
        };
        format!(
            "1X {} µm, 2X {} µm, 1X/2 {} µm (semi-major axes); {} (largest) {} precession, ellipticity {:.3}{}",
            a(1.0),
            a(2.0),
            a(0.5),
            order_name(self.orbit.order),
            self.orbit.precession.as_str(),
            self.orbit.ellipticity,
            if self.orbit.loops { "; orbit loops" } else { "" }
        )
    }
}

/// `1X`, `2X`, `1X/2`, `3X/2` for a summary line.
fn order_name(o: f64) -> String {
    let (p, q) = ORDERS
        .iter()
        .copied()
        .find(|&(p, q)| p as f64 / q as f64 == o)
        .unwrap_or((0, 1));
    match (p, q) {
        (0, _) => format!("{o:.3}X"),
        (1, 1) => "1X".into(),
        (p, 1) => format!("{p}X"),
        (1, q) => format!("1X/{q}"),
        (p, q) => format!("{p}X/{q}"),
    }
}

/// Longest period (revolutions) over which loops are counted (O(M²) in the samples).
pub const MAX_LOOP_PERIOD: usize = 16;

#[path = "signatures_ratios.rs"]
mod ratios;

/// Self-crossings of the polyline through `(y_n, z_n)` (closed back to its start when
/// `closed`): pairs of non-adjacent segments that intersect properly.
pub fn crossings(y: &[f64], z: &[f64], closed: bool) -> usize {
    let n = y.len();
    let segs = if closed { n } else { n.saturating_sub(1) };
    let p = |i: usize| (y[i % n], z[i % n]);
    let mut count = 0;
    for i in 0..segs {
        let (a, b) = (p(i), p(i + 1));
        for j in i + 2..segs {
            if closed && i == 0 && j == segs - 1 {
                continue; // adjacent through the closing point
            }
            if segments_cross(a, b, p(j), p(j + 1)) {
                count += 1;
            }
        }
    }
    count
}

fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Proper intersection (each segment's ends strictly on both sides of the other's line).
fn segments_cross(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Net turns of the velocity (segment direction) of the closed polyline `(y_n, z_n)`, positive
/// for turning `y → z`: the sum of the wrapped angles between successive non-zero segments,
/// over 2π, rounded.
pub fn turning_number(y: &[f64], z: &[f64]) -> i64 {
    let n = y.len();
    let dirs: Vec<f64> = (0..n)
        .filter_map(|i| {
            let (dy, dz) = (y[(i + 1) % n] - y[i], z[(i + 1) % n] - z[i]);
            (dy != 0.0 || dz != 0.0).then(|| dz.atan2(dy))
        })
        .collect();
    if dirs.len() < 2 {
        return 0;
    }
    let mut total = 0.0;
    for i in 0..dirs.len() {
        let d = dirs[(i + 1) % dirs.len()] - dirs[i];
        total += (d + PI).rem_euclid(2.0 * PI) - PI;
    }
    (total / (2.0 * PI)).round() as i64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y, z of `Σ (R₊ e^{ioφ} + R₋ e^{−ioφ})` on the angle grid.
    fn orbit(
        parts: &[(f64, c64, c64)],
        spr: usize,
        revs: usize,
        phi0: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        (0..spr * revs)
            .map(|n| {
                let phi = phi0 + 2.0 * PI * n as f64 / spr as f64;
                let mut r = c64::new(0.0, 0.0);
                for &(o, rp, rm) in parts {
                    r += rp * c64::from_polar(1.0, o * phi) + rm * c64::from_polar(1.0, -o * phi);
                }
                (r.re, r.im)
            })
            .unzip()
    }

    #[test]
    fn circles_of_a_pure_forward_and_backward_whirl() {
        let (y, z) = orbit(&[(1.0, c64::new(2.0, 0.0), c64::new(0.0, 0.0))], 64, 3, 0.0);
        let s = Signatures::compute(&y, &z, 64, 0.0, Some(1)).unwrap();
        let h = s.harmonic(1.0).unwrap();
        // Round-off only: measured errors ≤ 4.5e-16 here and below; tolerance 2e-15.
        assert!(
            (h.forward - 2.0).abs() < 2e-15 && h.backward < 2e-15,
            "{h:?}"
        );
        assert_eq!(s.orbit.precession, Precession::Forward);
        assert!((s.orbit.ellipticity - 1.0).abs() < 2e-15);
        assert_eq!(s.orbit.turning_number, Some(1));
        assert_eq!(s.orbit.crossings, 0);
        let (y, z) = orbit(&[(1.0, c64::new(0.0, 0.0), c64::new(0.0, 1.5))], 64, 3, 0.0);
        let s = Signatures::compute(&y, &z, 64, 0.0, Some(1)).unwrap();
        assert_eq!(s.orbit.precession, Precession::Backward);
        assert_eq!(s.orbit.turning_number, Some(-1));
    }

    /// Without 1X (a misalignment's 2X alone) the shape is that of the largest order, not the
    /// meaningless precession of a zero 1X ellipse.
    #[test]
    fn the_shape_follows_the_largest_order() {
        let (y, z) = orbit(&[(2.0, c64::new(1.0, 0.0), c64::new(0.0, 0.0))], 64, 3, 0.0);
        let s = Signatures::compute(&y, &z, 64, 0.0, Some(1)).unwrap();
        assert_eq!(s.orbit.order, 2.0);
        assert_eq!(s.orbit.precession, Precession::Forward);
        assert!(
            s.summary_line(1.0).contains("2X (largest) forward"),
            "{}",
            s.summary_line(1.0)
        );
    }

    #[test]
    fn an_inner_loop_is_one_crossing_and_turning_number_two() {
        // r = e^{iφ} + a e^{2iφ}: r' ∝ 1 + 2a e^{iφ} winds once more about 0 when a > 1/2.
        for (a, cross, turn) in [(0.7, 1, 2), (0.3, 0, 1)] {
            let (y, z) = orbit(
                &[
                    (1.0, c64::new(1.0, 0.0), c64::new(0.0, 0.0)),
                    (2.0, c64::new(a, 0.0), c64::new(0.0, 0.0)),
                ],
                256,
                2,
                0.0,
            );
            let s = Signatures::compute(&y, &z, 256, 0.0, Some(1)).unwrap();
            assert_eq!(s.orbit.crossings, cross, "a = {a}");
            assert_eq!(s.orbit.turning_number, Some(turn), "a = {a}");
            assert!((s.superharmonic_ratio.unwrap() - a).abs() < 2e-15);
        }
    }

    #[test]
    fn full_spectrum_bins_agree_with_the_order_coefficients() {
        let parts = [
            (1.0, c64::new(1.0, 0.5), c64::new(-0.2, 0.1)),
            (0.5, c64::new(0.0, 0.3), c64::new(0.1, 0.0)),
        ];
        let (y, z) = orbit(&parts, 32, 6, 0.3);
        let sy = amplitude_spectrum(&y, 32, Window::Rectangular).unwrap();
        let sz = amplitude_spectrum(&z, 32, Window::Rectangular).unwrap();
        let f = FullSpectrum::from_spectra(&sy, &sz).unwrap();
        // Bins at 1X (k = 6) and 1X/2 (k = 3); measured agreement ~1e-16.
        assert!((f.forward[6] - parts[0].1.norm()).abs() < 2e-15);
        assert!((f.backward[6] - parts[0].2.norm()).abs() < 2e-15);
        assert!((f.forward[3] - 0.3).abs() < 2e-15 && (f.backward[3] - 0.1).abs() < 2e-15);
        let (o, a) = f.two_sided();
        assert_eq!(o.len(), 2 * f.orders.len() - 1);
        let k = o.iter().position(|&x| x == -1.0).unwrap();
        assert!((a[k] - parts[0].2.norm()).abs() < 2e-15);
    }

    #[test]
    fn sub_harmonics_do_not_leak_in_a_record_of_29_revolutions() {
        // 1X, 1X/2 and 1X/3 over 29 revolutions: the harmonics are taken over the last 24
        // (a multiple of 6), where each line is a whole number of periods.
        let parts = [
            (1.0, c64::new(1.0, 0.2), c64::new(0.1, 0.0)),
            (0.5, c64::new(0.0, 0.4), c64::new(0.0, 0.0)),
            (1.0 / 3.0, c64::new(0.2, 0.0), c64::new(0.0, 0.1)),
        ];
        let (y, z) = orbit(&parts, 32, 29, 0.7);
        let s = Signatures::compute(&y, &z, 32, 0.7, None).unwrap();
        assert_eq!(s.harmonic_revs, 24);
        for (o, rp, rm) in parts {
            let h = s
                .harmonics
                .iter()
                .find(|h| (h.order - o).abs() < 1e-12)
                .unwrap();
            // Measured ≤ 1.1e-15.
            assert!((h.forward - rp.norm()).abs() < 4e-15, "{h:?}");
            assert!((h.backward - rm.norm()).abs() < 4e-15, "{h:?}");
        }
        assert_eq!(harmonic_revs(29, Some(4)), 24);
        assert_eq!(harmonic_revs(29, Some(5)), 25);
        assert_eq!(harmonic_revs(5, None), 4);
    }
}
