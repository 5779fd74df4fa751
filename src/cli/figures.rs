//! Figures of the linear commands, from library results to plot descriptions.

use super::output::OutDir;
use super::CliResult;
use crate::linear::{Campbell, UnbalanceResponse, Whirl};
use crate::plot::{
    self, Band, CampbellCurve, CampbellPlot, Crossing, LinePlot, Panel, Series, VMarker,
};

/// Campbell diagram: forward and backward modes sorted separately at each speed, so that a
/// forward curve crossing a backward one does not swap labels.
pub fn campbell(out: &OutDir, c: &Campbell) -> CliResult<()> {
    let mut curves = Vec::new();
    for (sense, tag, style) in [
        (Whirl::Forward, "F", plot::Whirl::Forward),
        (Whirl::Backward, "B", plot::Whirl::Backward),
    ] {
        let per_speed: Vec<Vec<f64>> = c
            .frequencies_hz
            .iter()
            .zip(&c.whirl)
            .map(|(f, w)| {
                f.iter()
                    .zip(w)
                    .filter(|(_, w)| **w == sense)
                    .map(|(f, _)| *f)
                    .collect()
            })
            .collect();
        let n = per_speed.iter().map(|f| f.len()).min().unwrap_or(0);
        for j in 0..n {
            curves.push(CampbellCurve {
                label: format!("{}{tag}", j + 1),
                whirl: style,
                speed_rpm: c.speeds_rpm.clone(),
                freq_hz: per_speed.iter().map(|f| f[j]).collect(),
            });
        }
    }
    let mut p = CampbellPlot::new("Campbell diagram", curves);
    p.crossings = Some(
        c.critical_speeds_rpm
            .iter()
            .map(|&n| Crossing {
                speed_rpm: n,
                freq_hz: n / 60.0,
                whirl: plot::Whirl::Forward,
                label: format!("{n:.0} r/min"),
            })
            .collect(),
    );
    plot::campbell(&out.path("campbell"), &p)?;
    Ok(())
}

/// Unbalance response: amplitude (µm, log) over phase (degrees), peaks marked with AF, the
/// operating range and its API 617 margins shaded.
pub fn unbalance(
    out: &OutDir,
    r: &UnbalanceResponse,
    what: &str,
    operating: Option<(f64, f64)>,
) -> CliResult<()> {
    let amp: Vec<f64> = r.amplitude.iter().map(|a| (a * 1e6).max(1e-12)).collect();
    let mut top = Panel::new(
        "Amplitude (µm, 0-peak)",
        vec![Series::new(what, r.speeds_rpm.clone(), amp)],
    );
    top.log_y = true;
    let bottom = Panel::new(
        "Phase (deg)",
        vec![Series::new(what, r.speeds_rpm.clone(), r.phase_deg.clone())],
    );
    let mut p = LinePlot::new(
        format!("Unbalance response, {what}"),
        "Speed (r/min)",
        "",
        vec![],
    );
    p.panels = vec![top, bottom];
    p.markers = r
        .peaks
        .iter()
        .map(|pk| VMarker {
            x: pk.speed_rpm,
            label: match pk.amplification_factor {
                Some(af) => format!("{:.0} r/min, AF {af:.1}", pk.speed_rpm),
                None => format!("{:.0} r/min", pk.speed_rpm),
            },
        })
        .collect();
    if let Some((lo, hi)) = operating {
        p.bands.push(Band {
            x0: lo,
            x1: hi,
            label: "operating range".into(),
        });
    }
    plot::line_plot(&out.path("unbalance_response"), &p)?;
    Ok(())
}
