//! Campbell diagram: damped natural frequencies against spin speed, with the 1X crossings.

use super::critical::refine;
use super::modal::{Extent, ModalBasis, Whirl};
use crate::error::Result;
use crate::model::{LinearSupport, Model};
use serde::Serialize;

/// Frequencies of the lowest modes at each speed.
#[derive(Debug, Clone, Serialize)]
pub struct Campbell {
    pub speeds_rpm: Vec<f64>,
    /// `frequencies_hz[i][j]`: j-th mode (ascending) at speed i.
    pub frequencies_hz: Vec<Vec<f64>>,
    pub whirl: Vec<Vec<Whirl>>,
    pub damping_ratio: Vec<Vec<f64>>,
    /// Ellipticity of each mode's shape ([`super::modal::ellipticity`]): 1 circular whirl,
    /// 0 planar; below `PLANAR_ELLIPTICITY` a mode is planar, its whirl sense a matter of
    /// round-off (a pedestal moving vertically only).
    pub ellipticity: Vec<Vec<f64>>,
    /// Forward-whirl crossings with 1X inside the speed range (r/min).
    pub critical_speeds_rpm: Vec<f64>,
}

/// Campbell diagram over `speeds_rpm` (ascending) with the lowest `n_modes` resonant modes
/// (`ξ <` [`super::modal::RESONANT_DAMPING_MAX`]); speeds are
/// computed in parallel (each speed is independent, results are in input order).
pub fn campbell(
    model: &Model,
    speeds_rpm: &[f64],
    n_modes: usize,
    sup: LinearSupport,
) -> Result<Campbell> {
    use rayon::prelude::*;
    let basis = ModalBasis::truncated_for(model, sup, Extent::Lowest(n_modes))?;
    let per: Vec<_> = speeds_rpm
        .par_iter()
        .map(|&n| {
            let m = basis.modal(n * std::f64::consts::PI / 30.0, Extent::Lowest(n_modes))?;
            let modes: Vec<_> = m.resonant().take(n_modes).collect();
            let ell: Vec<f64> = modes
                .iter()
                .map(|m| super::modal::ellipticity(model, &m.shape))
                .collect();
            Ok((
                (
                    modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>(),
                    modes.iter().map(|m| m.whirl).collect::<Vec<_>>(),
                    modes.iter().map(|m| m.damping_ratio).collect::<Vec<_>>(),
                ),
                ell,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    let (mut per, ellipticity): (Vec<_>, Vec<_>) = per.into_iter().unzip();
    label_rest_by_continuity(speeds_rpm, &mut per);
    let critical_speeds_rpm = crossings(&basis, speeds_rpm, &per)?;
    let mut c = Campbell {
        speeds_rpm: speeds_rpm.to_vec(),
        frequencies_hz: vec![],
        whirl: vec![],
        damping_ratio: vec![],
        ellipticity,
        critical_speeds_rpm,
    };
    for (f, w, z) in per {
        c.frequencies_hz.push(f);
        c.whirl.push(w);
        c.damping_ratio.push(z);
    }
    Ok(c)
}

/// Ellipticity below which a mode can count as planar ([`Campbell::planar_flags`]).
pub const PLANAR_ELLIPTICITY: f64 = 0.05;
/// A planar mode's ellipticity is also below this fraction of the median of its speed's
/// modes: on anisotropic supports every mode starts planar at rest and gains ellipticity with
/// speed (the seed with `bolts`: 0.066 for the first rotor mode at 3000 r/min, 0.004 for the
/// pedestal's vertical mode, median 0.37), so an absolute threshold alone would call slow
/// rotor modes planar.
pub const PLANAR_FRACTION_OF_MEDIAN: f64 = 0.1;

impl Campbell {
    /// `planar[i][j]`: mode j at speed i is planar — its ellipticity below both
    /// `PLANAR_ELLIPTICITY` and `PLANAR_FRACTION_OF_MEDIAN` × the median at that speed. At
    /// rest every mode on anisotropic supports is planar; a speed-0 column takes the flags of
    /// the next speed (the limit Ω → 0⁺, as the whirl labels do), so that a curve keeps one
    /// name along the speed axis.
    pub fn planar_flags(&self) -> Vec<Vec<bool>> {
        let mut p: Vec<Vec<bool>> = self
            .ellipticity
            .iter()
            .map(|e| {
                let mut sorted = e.clone();
                sorted.sort_by(f64::total_cmp);
                let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
                let limit = PLANAR_ELLIPTICITY.min(PLANAR_FRACTION_OF_MEDIAN * median);
                e.iter().map(|&k| k < limit).collect()
            })
            .collect();
        if p.len() > 1 && self.speeds_rpm[0] == 0.0 && p[0].len() == p[1].len() {
            p[0] = p[1].clone();
        }
        p
    }
}

/// At rest a rotor on anisotropic supports has planar modes, whose whirl sense is the sign of
/// round-off. A speed-0 column takes the whirl labels of the next speed's modes in the same
/// frequency order (the limit Ω → 0⁺ of the curves).
fn label_rest_by_continuity(speeds_rpm: &[f64], per: &mut [(Vec<f64>, Vec<Whirl>, Vec<f64>)]) {
    if speeds_rpm.len() > 1 && speeds_rpm[0] == 0.0 && per[0].1.len() == per[1].1.len() {
        per[0].1 = per[1].1.clone();
    }
}

/// Forward 1X crossings bracketed on the Campbell grid itself (a change in the number of listed
/// forward modes below 1X between neighbouring speeds), then refined like
/// [`super::critical_speeds`]. Crossings of modes beyond the listed ones are not sought.
fn crossings(
    basis: &ModalBasis,
    speeds_rpm: &[f64],
    per: &[(Vec<f64>, Vec<Whirl>, Vec<f64>)],
) -> Result<Vec<f64>> {
    let below = |i: usize| {
        let (f, w, _) = &per[i];
        f.iter()
            .zip(w)
            .filter(|(f, w)| **w == Whirl::Forward && **f < speeds_rpm[i] / 60.0)
            .count()
    };
    let rad = std::f64::consts::PI / 30.0;
    let mut out = Vec::new();
    for i in 1..speeds_rpm.len() {
        if below(i) > below(i - 1) && speeds_rpm[i - 1] > 0.0 {
            if let Some(w) = refine(basis, speeds_rpm[i - 1] * rad, speeds_rpm[i] * rad)? {
                out.push(w / rad);
            }
        }
    }
    Ok(out)
}
