//! Figures of the trade built from run results: orbit, spectrum, Poincaré map, time history,
//! spectrum cascade. Glue between [`crate::run`] and [`crate::plot`] (which takes plain data).

use crate::error::Result;
use crate::plot::{
    self, LinePlot, OrbitData, OrbitPlot, Panel, PoincarePanel, PoincarePlot, Series,
};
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
    o.circle = r
        .contacts
        .iter()
        .find_map(|c| c.circle)
        .map(|c| (c.centre[0] * UM, c.centre[1] * UM, c.radius * UM));
    // A flexible stator: the ring centre's path over the same revolutions as the orbit.
    o.ring = r
        .contacts
        .iter()
        .find(|c| c.circle.is_some())
        .and_then(|c| c.ring_path.as_ref())
        .map(|[y, z]| {
            let um = |v: &[f64]| v.iter().map(|x| x * UM).collect::<Vec<f64>>();
            (um(tail(y, spr, shown)), um(tail(z, spr, shown)))
        });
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

/// Smallest order drawn by default: the harmonics a looseness fault always shows.
const MIN_SHOWN_ORDER: f64 = 4.5;
/// Components above this fraction of the largest one decide how far the spectrum is drawn.
const SHOWN_FRACTION: f64 = 0.01;

/// How far (in orders) a spectrum is drawn by default: half an order past the highest
/// component above 1 % of the largest, and never less than 4.5, so that 1X–4X and every
/// harmonic that impacts add are whole on the axis.
pub fn content_max_order(orders: &[f64], amp: &[f64]) -> f64 {
    let peak = amp.iter().copied().fold(0.0, f64::max);
    let highest = orders
        .iter()
        .zip(amp)
        .filter(|&(o, a)| *o > 0.0 && *a >= SHOWN_FRACTION * peak && peak > 0.0)
        .map(|(o, _)| *o)
        .fold(0.0, f64::max);
    let top = orders.last().copied().unwrap_or(MIN_SHOWN_ORDER);
    (highest.round() + 0.5).max(MIN_SHOWN_ORDER).min(top)
}

/// The four figures of one run: orbit, spectrum (y), Poincaré map, time history. The spectrum
/// runs to `max_order` (default: from its content, [`content_max_order`]).
/// The Poincaré map shows `section` ([`crate::analysis::poincare::SectionPlane`]).
pub fn run_figures(
    dir: &Path,
    r: &RunResult,
    title: &str,
    max_order: Option<f64>,
    section: crate::analysis::poincare::SectionPlane,
) -> Result<()> {
    let node = r.spec_node;
    let o = OrbitPlot::new(
        format!("Orbit of node {node}, {title} (last {SHOWN_REVS} rev, • once per rev)"),
        vec![orbit_data(r, &r.classification.verdict.to_string())],
    );
    plot::orbit(&dir.join("orbit"), &o)?;

    let orders = r.spectrum_y.orders();
    let amp: Vec<f64> = r.spectrum_y.amplitude.iter().map(|a| a * UM).collect();
    let shown = max_order.unwrap_or_else(|| content_max_order(&orders, &amp));
    let mut s =
        plot::SpectrumPlot::new(format!("Spectrum of y, node {node}, {title}"), orders, amp);
    s.max_order = Some(shown);
    plot::spectrum(&dir.join("spectrum"), &s)?;

    let (xl, yl) = section.labels();
    let mut panel = poincare_panel(r, title);
    (panel.x, panel.y) = section.points([&r.y, &r.z, &r.vy, &r.vz], r.samples_per_rev);
    let mut p = PoincarePlot::new(
        format!("Poincaré map of node {node}, {title}"),
        xl,
        yl,
        vec![panel],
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
    let y = tail(&r.y, spr, revs);
    let series = vec![
        Series::new(
            format!("y (node {node})"),
            t.clone(),
            y.iter().map(|v| v * UM).collect(),
        ),
        Series::new(
            format!("z (node {node})"),
            t.clone(),
            tail(&r.z, spr, revs).iter().map(|v| v * UM).collect(),
        ),
    ];
    let mut h = LinePlot::new(
        format!("Time history of node {node}, {title} (last {revs} rev)"),
        "Time (ms)",
        "Displacement (µm)",
        series,
    );
    if let Some(yp) = &r.yp {
        // A second panel: on a stiff bearing the node's y and the pedestal's y_p coincide, so
        // one panel would hide one under the other. Their difference is what the bearing sees.
        let yp = tail(yp, spr, revs);
        h.panels.push(Panel::new(
            "Pedestal (µm)",
            vec![
                Series::new(
                    "y_p (pedestal)",
                    t.clone(),
                    yp.iter().map(|v| v * UM).collect(),
                ),
                Series::new(
                    format!("y − y_p (node {node} relative)"),
                    t.clone(),
                    y.iter().zip(yp).map(|(a, b)| (a - b) * UM).collect(),
                )
                .dashed(),
            ],
        ));
    }
    if !r.contacts.is_empty() {
        // The contact elements' normal forces under the motion that makes them.
        h.panels.push(Panel::new(
            "Normal contact force (N)",
            r.contacts
                .iter()
                .map(|c| {
                    Series::new(
                        c.name.clone(),
                        t.clone(),
                        tail(&c.force_n, spr, revs).to_vec(),
                    )
                })
                .collect(),
        ));
    }
    plot::line_plot(&dir.join("time_history"), &h)?;
    Ok(())
}
