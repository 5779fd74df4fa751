//! The sub- and super-harmonic ratios of [`super::Signatures`] and its largest sub-synchronous
//! line, from the full spectrum (forward and backward circle radii, [`super::FullSpectrum`]).

use super::{bin_radii, Line, DEFAULT_PEAK_THRESHOLD};
use crate::analysis::spectrum::Spectrum;
use crate::error::{Error, Result};

/// Sub-, super-harmonic ratios and the largest sub-synchronous line (module documentation of
/// [`super`]) of the full spectrum of `sy`, `sz`: the lines whose semi-major axis
/// `a_k = |R₊| + |R₋|` is at least [`DEFAULT_PEAK_THRESHOLD`] of the largest, below `1 − ½` bin
/// (sub) or above `1 + ½` bin (super) of order 1, summed and divided by `one_x`.
///
/// Bitwise the ratios of [`super::FullSpectrum::from_spectra`] (`ratios`, in the tests),
/// without forming the whole full spectrum (two `sin_cos` and two `hypot` per bin, and three
/// vectors of the record's length): since `Y = R₊ + conj(R₋)` and `iZ = R₊ − conj(R₋)`,
/// `max(A_y, A_z) ≤ a_k ≤ A_y + A_z` on every bin. So the largest `a` is at least
/// `max_k max(A_y, A_z)`, and a bin with `A_y + A_z` below the threshold of that bound (with a
/// relative margin of 1e-12 for the rounding of both sides)
/// can neither be the largest nor reach the threshold: only the other bins are evaluated, by
/// the same formula ([`bin_radii`]) and in the same order.
pub(super) fn of_spectra(
    sy: &Spectrum,
    sz: &Spectrum,
    one_x: f64,
    n_revs: usize,
) -> Result<(Option<f64>, Option<f64>, Option<Line>)> {
    if sy.amplitude.len() != sz.amplitude.len() || sy.n_revs != sz.n_revs {
        return Err(Error::input(
            "full spectrum: the y and z spectra are of different records",
        ));
    }
    let (ay, az) = (&sy.amplitude, &sz.amplitude);
    let low = ay
        .iter()
        .zip(az)
        .map(|(y, z)| y.max(*z))
        .fold(0.0, f64::max);
    let cut = DEFAULT_PEAK_THRESHOLD * low * (1.0 - 1e-12);
    let bins: Vec<(usize, f64, f64)> = (0..ay.len())
        .filter(|&k| (ay[k] + az[k]) * (1.0 + 1e-12) >= cut)
        .map(|k| {
            let (f, b) = bin_radii(sy, sz, k);
            (k, f, b)
        })
        .collect();
    // The bins left out are all below the threshold (`a_k < cut ≤ threshold · max a`).
    let top = bins.iter().map(|&(_, f, b)| f + b).fold(0.0, f64::max);
    let thr = DEFAULT_PEAK_THRESHOLD * top;
    let half_bin = 0.5 / n_revs as f64;
    let (mut sub, mut sup) = (0.0, 0.0);
    let mut largest: Option<Line> = None;
    for &(k, f, b) in bins.iter().filter(|&&(k, _, _)| k >= 1) {
        let a = f + b;
        if top <= 0.0 || a < thr {
            continue;
        }
        let o = sy.order(k);
        if o < 1.0 - half_bin {
            sub += a;
            if largest.is_none_or(|l| a > l.amplitude) {
                largest = Some(Line {
                    order: o,
                    amplitude: a,
                    forward: f,
                    backward: b,
                });
            }
        } else if o > 1.0 + half_bin {
            sup += a;
        }
    }
    let ratio = |s: f64| (one_x > 0.0).then(|| s / one_x);
    Ok((ratio(sub), ratio(sup), largest))
}

/// The ratios of a formed full spectrum (the definition [`of_spectra`] is checked against).
#[cfg(test)]
fn ratios(
    full: &super::FullSpectrum,
    one_x: f64,
    n_revs: usize,
) -> (Option<f64>, Option<f64>, Option<Line>) {
    let major: Vec<f64> = full
        .forward
        .iter()
        .zip(&full.backward)
        .map(|(f, b)| f + b)
        .collect();
    let top = major.iter().copied().fold(0.0, f64::max);
    let thr = DEFAULT_PEAK_THRESHOLD * top;
    let half_bin = 0.5 / n_revs as f64;
    let (mut sub, mut sup) = (0.0, 0.0);
    let mut largest: Option<Line> = None;
    for (k, &a) in major.iter().enumerate().skip(1) {
        if top <= 0.0 || a < thr {
            continue;
        }
        let o = full.orders[k];
        if o < 1.0 - half_bin {
            sub += a;
            if largest.is_none_or(|l| a > l.amplitude) {
                largest = Some(Line {
                    order: o,
                    amplitude: a,
                    forward: full.forward[k],
                    backward: full.backward[k],
                });
            }
        } else if o > 1.0 + half_bin {
            sup += a;
        }
    }
    let ratio = |s: f64| (one_x > 0.0).then(|| s / one_x);
    (ratio(sub), ratio(sup), largest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::spectrum::{amplitude_spectrum, Window};
    use std::f64::consts::PI;

    /// Bitwise the ratios of the formed full spectrum: lines at, just above and just below the
    /// threshold, sub- and super-harmonic, forward and backward, on a noise floor; and the
    /// zero record.
    #[test]
    fn pruned_ratios_are_those_of_the_full_spectrum() {
        let (spr, revs) = (32, 12);
        let mut seed = 0x1234_5678_9abc_def1u64;
        let mut noise = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-9
        };
        // (order, forward radius, backward radius): 1X, lines at 1 % of it and around it.
        let lines = [
            (1.0, 1.0, 0.3),
            (0.5, 0.01, 0.003),
            (1.0 / 3.0, 0.0099, 0.0),
            (2.0, 0.0, 0.0101),
            (1.5, 0.013, 0.0),
        ];
        let (mut y, mut z) = (Vec::new(), Vec::new());
        for n in 0..spr * revs {
            let phi = 2.0 * PI * n as f64 / spr as f64;
            let (mut re, mut im) = (noise(), noise());
            for &(o, f, b) in &lines {
                re += f * (o * phi).cos() + b * (o * phi).cos();
                im += f * (o * phi).sin() - b * (o * phi).sin();
            }
            y.push(re);
            z.push(im);
        }
        for (y, z) in [
            (y.clone(), z.clone()),
            (vec![0.0; y.len()], vec![0.0; z.len()]),
        ] {
            let sy = amplitude_spectrum(&y, spr, Window::Rectangular).unwrap();
            let sz = amplitude_spectrum(&z, spr, Window::Rectangular).unwrap();
            let full = super::super::FullSpectrum::from_spectra(&sy, &sz).unwrap();
            for one_x in [1.3, 0.0] {
                let want = ratios(&full, one_x, revs);
                let got = of_spectra(&sy, &sz, one_x, revs).unwrap();
                assert_eq!(format!("{got:?}"), format!("{want:?}"));
                assert_eq!(got, want);
            }
        }
    }
}
