//! Figures of the trade built from run results: orbit, spectrum, Poincaré map, time history,
//! spectrum cascade. Glue between [`crate::run`] and [`crate::plot`] (which takes plain data).

use crate::error::Result;
use crate::plot::{self, LinePlot, OrbitData, OrbitPlot, PoincarePanel, PoincarePlot, Series};
use crate::run::RunResult;
use std::path::Path;

/// Revolutions of the recorded part drawn in orbits and time histories (the last ones).
pub const SHOWN_REVS: usize = 40;

const UM: f64 = 1e6;

/// The last `revs` revolutions of a signal.
pub fn tail(v: &[f64], spr: usize, revs: usize) -> &[f64] {
    let n = (revs * spr).min(v.len());
    &v[v.len() - n..]
}

/// Orbit of the node over the last revolutions, Poincaré points marked.
pub fn orbit_data(r: &RunResult, label: &str) -> OrbitData {
    let spr = r.samples_per_rev;
    let shown = SHOWN_REVS.min(r.poincare.len());
    let mut o = OrbitData::new(
        label,
        tail(&r.y, spr, shown).iter().map(|v| v * UM).collect(),
        tail(&r.z, spr, shown).iter().map(|v| v * UM).collect(),
    );
    let pts = &r.poincare[r.poincare.len() - shown..];
    o.mark_y = pts.iter().map(|p| p[0] * UM).collect();
    o.mark_z = pts.iter().map(|p| p[1] * UM).collect();
    o
}

/// Poincaré panel `(z, y)` in µm with the verdict.
pub fn poincare_panel(r: &RunResult, label: &str) -> PoincarePanel {
    PoincarePanel {
        label: label.into(),
        verdict: r.classification.verdict.to_string(),
        x: r.poincare.iter().map(|p| p[1] * UM).collect(),
        y: r.poincare.iter().map(|p| p[0] * UM).collect(),
    }
}

/// The four figures of one run: orbit, spectrum (y), Poincaré map, time history.
pub fn run_figures(dir: &Path, r: &RunResult, title: &str) -> Result<()> {
    let node = r.spec_node;
    let o = OrbitPlot::new(
        format!("Orbit of node {node}, {title} (last {SHOWN_REVS} rev, • once per rev)"),
        vec![orbit_data(r, &r.classification.verdict.to_string())],
    );
    plot::orbit(&dir.join("orbit"), &o)?;

    let orders = r.spectrum_y.orders();
    let amp: Vec<f64> = r.spectrum_y.amplitude.iter().map(|a| a * UM).collect();
    let mut s =
        plot::SpectrumPlot::new(format!("Spectrum of y, node {node}, {title}"), orders, amp);
    s.max_order = Some(4.0);
    plot::spectrum(&dir.join("spectrum"), &s)?;

    let mut p = PoincarePlot::new(
        format!("Poincaré map of node {node}, {title}"),
        "z (µm)",
        "y (µm)",
        vec![poincare_panel(r, title)],
    );
    p.equal_aspect = false;
    plot::poincare(&dir.join("poincare"), &p)?;

    let spr = r.samples_per_rev;
    let revs = 10.min(r.poincare.len());
    let t0 = tail(&r.t, spr, revs)[0];
    let t: Vec<f64> = tail(&r.t, spr, revs)
        .iter()
        .map(|t| (t - t0) * 1e3)
        .collect();
    let mut series = vec![
        Series::new(
            "y (node)",
            t.clone(),
            tail(&r.y, spr, revs).iter().map(|v| v * UM).collect(),
        ),
        Series::new(
            "z (node)",
            t.clone(),
            tail(&r.z, spr, revs).iter().map(|v| v * UM).collect(),
        ),
    ];
    if let Some(yp) = &r.yp {
        series.push(
            Series::new(
                "y_p (pedestal)",
                t.clone(),
                tail(yp, spr, revs).iter().map(|v| v * UM).collect(),
            )
            .dashed(),
        );
    }
    let h = LinePlot::new(
        format!("Time history, {title} (last {revs} rev)"),
        "Time (ms)",
        "Displacement (µm)",
        series,
    );
    plot::line_plot(&dir.join("time_history"), &h)?;
    Ok(())
}
