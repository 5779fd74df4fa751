//! `mode_shape`: mode shapes along the shaft, normalised, with the frequency in the legend.

use crate::error::{Error, Result};
use crate::plot::line::{line_plot, LinePlot, Panel, Series, VMarker};
use crate::plot::render::*;
use std::path::Path;

/// One mode shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShapeData {
    /// E.g. `"Mode 1 (forward)"`; the legend reads `"<label> — <f> Hz"`.
    pub label: String,
    pub frequency_hz: f64,
    /// Axial positions (m).
    pub x_m: Vec<f64>,
    /// Amplitude at each position (any scale; normalised for the figure).
    pub amplitude: Vec<f64>,
}

/// Mode shapes along the shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShapePlot {
    pub title: String,
    pub modes: Vec<ModeShapeData>,
    /// Positions to mark (bearings, discs), as labelled dashed lines.
    pub markers: Vec<VMarker>,
    pub size: (u32, u32),
}

impl ModeShapePlot {
    pub fn new(title: impl Into<String>, modes: Vec<ModeShapeData>) -> Self {
        ModeShapePlot {
            title: title.into(),
            modes,
            markers: vec![],
            size: (1200, 700),
        }
    }
}

/// Draw mode shapes into `<stem>.svg` and `<stem>.png`. Each shape is divided by its entry of
/// largest magnitude (so that entry becomes +1); an all-zero shape is an error.
pub fn mode_shape(stem: &Path, plot: &ModeShapePlot) -> Result<FigureFiles> {
    let f = "mode_shape";
    check_nonempty(f, "the list of modes", plot.modes.len())?;
    let mut series = Vec::new();
    for m in &plot.modes {
        let what = format!("mode `{}`", m.label);
        check_nonempty(f, &what, m.x_m.len())?;
        check_same_len(f, &what, m.x_m.len(), m.amplitude.len())?;
        check_finite(f, &format!("{what} x"), &m.x_m)?;
        check_finite(f, &format!("{what} amplitude"), &m.amplitude)?;
        check_finite(f, &format!("{what} frequency"), &[m.frequency_hz])?;
        let big = m
            .amplitude
            .iter()
            .copied()
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(0.0);
        if big == 0.0 {
            return Err(Error::input(format!(
                "{f}: {what} is zero everywhere and cannot be normalised"
            )));
        }
        series.push(Series::new(
            format!("{} — {:.1} Hz", m.label, m.frequency_hz),
            m.x_m.clone(),
            m.amplitude.iter().map(|a| a / big).collect(),
        ));
    }
    let mut lp = LinePlot::new(
        plot.title.clone(),
        "Axial position x (m)",
        "Normalised amplitude",
        series,
    );
    lp.panels = vec![Panel {
        y_range: Some((-1.15, 1.15)),
        ..lp.panels.remove(0)
    }];
    lp.markers = plot.markers.clone();
    lp.size = plot.size;
    line_plot(stem, &lp).map_err(|e| match e {
        Error::Input(m) => Error::input(m.replace("line_plot", f)),
        other => other,
    })
}
