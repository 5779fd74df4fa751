//! Figures of the linear commands, from library results to plot descriptions.

use super::output::OutDir;
use super::CliResult;
use crate::linear::{Campbell, UnbalanceResponse, Whirl};
use crate::plot::{
    self, Band, CampbellCurve, CampbellPlot, Crossing, LinePlot, Panel, Series, VMarker,
};

/// Campbell diagram: forward, backward and planar modes sorted separately at each speed, so
/// that a forward curve crossing a backward one does not swap labels. Planar modes (a pedestal
/// moving vertically only, [`crate::linear::Campbell::planar_flags`]) have no whirl sense: they
/// are named `1P`, `2P`, … and drawn grey, so that `1F`/`1B` stay the pairs of one mode.
pub fn campbell(out: &OutDir, c: &Campbell, case_name: &str) -> CliResult<()> {
    let planar = c.planar_flags();
    let mut curves = Vec::new();
    for (sense, tag, style) in [
        (Some(Whirl::Forward), "F", plot::Whirl::Forward),
        (Some(Whirl::Backward), "B", plot::Whirl::Backward),
        (None, "P", plot::Whirl::Other),
    ] {
        let per_speed: Vec<Vec<f64>> = c
            .frequencies_hz
            .iter()
            .zip(&c.whirl)
            .zip(&planar)
            .map(|((f, w), p)| {
                f.iter()
                    .zip(w)
                    .zip(p)
                    .filter(|((_, w), p)| match sense {
                        Some(s) => !**p && **w == s,
                        None => **p,
                    })
                    .map(|((f, _), _)| *f)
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
    let mut p = CampbellPlot::new(format!("Campbell diagram of {case_name}"), curves);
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

/// Mode shapes along the shaft: each complex shape is turned so that its largest translation
/// is real, and the real part of that direction (y or z, whichever moves more) is drawn — the
/// shaft's deflection at the instant of largest amplitude. Bearings and discs are marked.
pub fn mode_shapes(
    out: &OutDir,
    model: &crate::model::Model,
    modes: &[crate::linear::modal::Mode],
    speed_rpm: f64,
) -> CliResult<()> {
    use crate::model::NodeDof;
    let nodes = 1..=model.n_nodes();
    let shapes = modes
        .iter()
        .enumerate()
        .map(|(i, md)| {
            let along = |d: NodeDof| -> Vec<faer::c64> {
                nodes.clone().map(|n| md.shape[model.dof(n, d)]).collect()
            };
            let (y, z) = (along(NodeDof::Y), along(NodeDof::Z));
            let peak = |v: &[faer::c64]| v.iter().map(|c| c.norm()).fold(0.0, f64::max);
            let (dir, v) = if peak(&y) >= peak(&z) {
                ("y", y)
            } else {
                ("z", z)
            };
            let big = v
                .iter()
                .copied()
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap_or(faer::c64::new(1.0, 0.0));
            let turn = big.conj() / big.norm().max(f64::MIN_POSITIVE);
            plot::ModeShapeData {
                label: format!(
                    "Mode {} ({}, {dir})",
                    i + 1,
                    format!("{:?}", md.whirl).to_lowercase()
                ),
                frequency_hz: md.frequency_hz,
                x_m: model.node_x.clone(),
                amplitude: v.iter().map(|c| (c * turn).re).collect(),
            }
        })
        .collect();
    let mut p = plot::ModeShapePlot::new(
        format!("Mode shapes of {} at {speed_rpm} r/min", model.name),
        shapes,
    );
    for &n in &model.bearing_nodes {
        p.markers.push(VMarker {
            x: model.node_x[n - 1],
            label: format!("bearing (node {n})"),
        });
    }
    for (n, _) in &model.discs {
        p.markers.push(VMarker {
            x: model.node_x[*n - 1],
            label: format!("disc (node {n})"),
        });
    }
    plot::mode_shape(&out.path("mode_shapes"), &p)?;
    Ok(())
}
