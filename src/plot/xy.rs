//! `orbit` and `poincare`: x–y panels (optionally at equal axis scales), alone or as a grid
//! of small multiples with a label per panel.

use crate::error::{Error, Result};
#[allow(unused_imports)]
use crate::plot::pen::{stroke, stroke_data, Clip, Target};
use crate::plot::render::*;
use crate::plot::style::*;
#[allow(unused_imports)]
use crate::plot::style::{BLACK, BLUE, YELLOW};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One orbit: the journal's path in the y–z plane. Drawn with z horizontal and y vertical
/// (up), as seen looking along the shaft.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OrbitData {
    /// Panel title, e.g. `"λ = 3"`.
    pub label: String,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    /// Optional points marked on the orbit (e.g. once-per-revolution samples), `y` and `z`.
    pub mark_y: Vec<f64>,
    pub mark_z: Vec<f64>,
    /// Optional clearance circle `(centre y, centre z, radius)`, in the data's unit, drawn
    /// dashed (a rub's stator; a flexible stator's at the ring's mean position over the
    /// recorded samples, [`crate::run::ContactReport::circle`]).
    pub circle: Option<(f64, f64, f64)>,
    /// Optional path `(y, z)` of a moving clearance circle's centre (a flexible stator ring),
    /// same unit: drawn as a thin line, with the circle again, dotted, at the sample of the
    /// path farthest from the circle's centre (the ring's extreme position).
    pub ring: Option<(Vec<f64>, Vec<f64>)>,
}

impl OrbitData {
    pub fn new(label: impl Into<String>, y: Vec<f64>, z: Vec<f64>) -> Self {
        OrbitData {
            label: label.into(),
            y,
            z,
            ..Default::default()
        }
    }
}

/// One or more orbits.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitPlot {
    pub title: String,
    pub orbits: Vec<OrbitData>,
    /// Unit of the data, used in the axis labels (default `"µm"`).
    pub unit: String,
    /// Columns of the grid (default: about √n).
    pub cols: Option<usize>,
    /// Same scale (units per pixel) in every panel, so sizes compare; default: each panel
    /// fills its box (always at equal y and z scales within a panel).
    pub shared_scale: bool,
}

impl OrbitPlot {
    pub fn new(title: impl Into<String>, orbits: Vec<OrbitData>) -> Self {
        OrbitPlot {
            title: title.into(),
            orbits,
            unit: "µm".into(),
            cols: None,
            shared_scale: false,
        }
    }
}

/// One Poincaré section panel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PoincarePanel {
    /// Parameter label, e.g. `"λ = 2"`.
    pub label: String,
    /// Verdict shown in the panel title, e.g. `"P2"`, `"chaotic"`.
    pub verdict: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// Poincaré maps as small multiples.
#[derive(Debug, Clone, PartialEq)]
pub struct PoincarePlot {
    pub title: String,
    pub panels: Vec<PoincarePanel>,
    /// Axis labels with units, e.g. `"z (µm)"`, `"y (µm)"` or `"y (µm)"`, `"ẏ (mm/s)"`.
    pub x_label: String,
    pub y_label: String,
    /// Equal scales on both axes (for y–z sections).
    pub equal_aspect: bool,
    pub cols: Option<usize>,
}

impl PoincarePlot {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        panels: Vec<PoincarePanel>,
    ) -> Self {
        PoincarePlot {
            title: title.into(),
            panels,
            x_label: x_label.into(),
            y_label: y_label.into(),
            equal_aspect: false,
            cols: None,
        }
    }
}

fn check_xy(f: &str, what: &str, x: &[f64], y: &[f64]) -> Result<()> {
    check_nonempty(f, what, x.len())?;
    check_same_len(f, what, x.len(), y.len())?;
    check_finite(f, &format!("{what} (horizontal)"), x)?;
    check_finite(f, &format!("{what} (vertical)"), y)?;
    Ok(())
}

/// Draw orbits into `<stem>.svg` and `<stem>.png`: one panel per orbit, z horizontal,
/// y vertical, equal scales.
pub fn orbit(stem: &Path, plot: &OrbitPlot) -> Result<FigureFiles> {
    let f = "orbit";
    check_nonempty(f, "the list of orbits", plot.orbits.len())?;
    for o in &plot.orbits {
        let what = format!("orbit `{}`", o.label);
        check_xy(f, &what, &o.z, &o.y)?;
        check_same_len(f, &format!("{what} marks"), o.mark_z.len(), o.mark_y.len())?;
        check_finite(f, &format!("{what} marks"), &o.mark_y)?;
        check_finite(f, &format!("{what} marks"), &o.mark_z)?;
    }
    let mut panels: Vec<XyPanel> = plot
        .orbits
        .iter()
        .map(|o| XyPanel {
            title: o.label.clone(),
            x: o.z.clone(),
            y: o.y.clone(),
            line: true,
            mark_x: o.mark_z.clone(),
            mark_y: o.mark_y.clone(),
            free_scale: false,
            circle: o.circle.map(|(cy, cz, r)| (cz, cy, r)),
            ring: o.ring.clone().map(|(y, z)| (z, y)),
        })
        .collect();
    // At equal scales an orbit much flatter than it is tall (a vertical looseness motion) is a
    // line; a lone orbit then gets a second panel, stretched to show its shape, saying so.
    if let [o] = plot.orbits.as_slice() {
        if let Some(title) = stretched_title(o) {
            let mut p = panels[0].clone();
            p.title = title;
            p.free_scale = true;
            p.circle = None;
            p.ring = None;
            panels.push(p);
        }
    }
    let g = XyGrid {
        title: plot.title.clone(),
        x_label: format!("z ({})", plot.unit),
        y_label: format!("y ({})", plot.unit),
        panels,
        equal: true,
        shared_scale: plot.shared_scale,
        cols: plot.cols,
    };
    render(stem, &g)
}

/// Draw Poincaré maps into `<stem>.svg` and `<stem>.png`, one panel per parameter value, each
/// titled `"<label> — <verdict>"`.
pub fn poincare(stem: &Path, plot: &PoincarePlot) -> Result<FigureFiles> {
    let f = "poincare";
    check_nonempty(f, "the list of panels", plot.panels.len())?;
    for p in &plot.panels {
        check_xy(f, &format!("panel `{}`", p.label), &p.x, &p.y)?;
    }
    let panels = plot
        .panels
        .iter()
        .map(|p| XyPanel {
            title: {
                let head = match (p.label.is_empty(), p.verdict.is_empty()) {
                    (false, false) => format!("{} — {}", p.label, p.verdict),
                    (false, true) => p.label.clone(),
                    (true, _) => p.verdict.clone(),
                };
                format!("{head}  ({} points)", p.x.len())
            },
            x: p.x.clone(),
            y: p.y.clone(),
            line: false,
            free_scale: false,
            mark_x: vec![],
            mark_y: vec![],
            circle: None,
            ring: None,
        })
        .collect();
    let g = XyGrid {
        title: plot.title.clone(),
        x_label: plot.x_label.clone(),
        y_label: plot.y_label.clone(),
        panels,
        equal: plot.equal_aspect,
        shared_scale: false,
        cols: plot.cols,
    };
    if g.panels.is_empty() {
        return Err(Error::input("poincare: no panels"));
    }
    render(stem, &g)
}

#[derive(Clone)]
pub(crate) struct XyPanel {
    title: String,
    x: Vec<f64>,
    y: Vec<f64>,
    line: bool,
    mark_x: Vec<f64>,
    mark_y: Vec<f64>,
    /// Each axis fills the panel even when the grid draws at equal scales.
    free_scale: bool,
    /// A circle `(centre x, centre y, radius)` drawn dashed and included in the data box.
    circle: Option<(f64, f64, f64)>,
    /// The circle's centre path `(x, y)` when it moves ([`OrbitData::ring`]).
    ring: Option<(Vec<f64>, Vec<f64>)>,
}

impl XyPanel {
    /// The circle at the ring's position farthest from the circle's (mean) centre, if any.
    fn extreme_circle(&self) -> Option<(f64, f64, f64)> {
        let (c, (x, y)) = (self.circle?, self.ring.as_ref()?);
        x.iter()
            .zip(y)
            .max_by(|a, b| {
                let d = |p: (&f64, &f64)| (p.0 - c.0).hypot(p.1 - c.1);
                d(*a).total_cmp(&d(*b))
            })
            .map(|(&px, &py)| (px, py, c.2))
    }
}

/// Points of a circle `(cx, cy, r)`, closed.
fn circle_points((cx, cy, r): (f64, f64, f64)) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 180.0;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// Ratio of the spans below which an equal-scale orbit reads as a line.
const FLAT_ORBIT: f64 = 0.01;

/// Title of the stretched companion panel of orbit `o`, if its spans differ by more than
/// 1/[`FLAT_ORBIT`] (and neither is zero: a straight line has no shape to show).
fn stretched_title(o: &OrbitData) -> Option<String> {
    let span = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        hi - lo
    };
    let (sy, sz) = (span(&o.y), span(&o.z));
    if !(sy > 0.0 && sz > 0.0) || sy.min(sz) >= FLAT_ORBIT * sy.max(sz) {
        return None;
    }
    let (axis, k) = if sz < sy {
        ("z", sy / sz)
    } else {
        ("y", sz / sy)
    };
    Some(format!(
        "{} — {axis} stretched ×{k:.0} (unequal scales)",
        o.label
    ))
}

pub(crate) struct XyGrid {
    title: String,
    x_label: String,
    y_label: String,
    panels: Vec<XyPanel>,
    equal: bool,
    shared_scale: bool,
    cols: Option<usize>,
}

const PANEL_W: u32 = 440;
const PANEL_H: u32 = 440;

impl XyGrid {
    fn sizes(&self) -> Sizes {
        if self.panels.len() == 1 {
            SIZES
        } else {
            SMALL
        }
    }
}

impl Figure for XyGrid {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = grid_dims(self.panels.len(), self.cols);
        if self.panels.len() == 1 {
            return (900, 900);
        }
        let title = if self.title.is_empty() {
            0
        } else {
            SIZES.title * 2
        };
        (cols as u32 * PANEL_W, rows as u32 * PANEL_H + title)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = self.sizes();
        let body = title_band(root, &self.title, &SIZES)?;
        let (rows, cols) = grid_dims(self.panels.len(), self.cols);
        let cells = body.split_evenly((rows, cols));
        // Data boxes (centre, half spans) per panel.
        let boxes: Vec<((f64, f64), (f64, f64))> = self
            .panels
            .iter()
            .map(|p| {
                let (cx, cy): (Vec<f64>, Vec<f64>) = p
                    .circle
                    .into_iter()
                    .chain(p.extreme_circle())
                    .flat_map(|c| [(c.0 - c.2, c.1 - c.2), (c.0 + c.2, c.1 + c.2)])
                    .unzip();
                let (x0, x1) =
                    min_max(p.x.iter().chain(&p.mark_x).chain(&cx)).unwrap_or((0.0, 1.0));
                let (y0, y1) =
                    min_max(p.y.iter().chain(&p.mark_y).chain(&cy)).unwrap_or((0.0, 1.0));
                let (x0, x1) = padded(x0, x1, 0.06);
                let (y0, y1) = padded(y0, y1, 0.06);
                (
                    (0.5 * (x0 + x1), 0.5 * (y0 + y1)),
                    (0.5 * (x1 - x0), 0.5 * (y1 - y0)),
                )
            })
            .collect();
        let shared_half = boxes
            .iter()
            .map(|b| b.1 .0.max(b.1 .1))
            .fold(0.0f64, f64::max);
        for (k, p) in self.panels.iter().enumerate() {
            let cell = &cells[k];
            let area = title_band(
                cell,
                &p.title,
                &Sizes {
                    title: s.panel_title,
                    ..s
                },
            )?;
            let ((cx, cy), (hx, hy)) = boxes[k];
            // Tick decimals from the largest plausible span.
            let span_guess = 2.0
                * if self.shared_scale {
                    shared_half
                } else {
                    hx.max(hy)
                };
            let dec = tick_decimals(span_guess / 1.6);
            let ylab_w = y_label_area((cy - span_guess, cy + span_guess), dec, &s);
            let xlab_h = s.tick * 2 + s.label + 12;
            let build = |xr: (f64, f64), yr: (f64, f64)| {
                ChartBuilder::on(&area)
                    .margin_left(6)
                    .margin_right(18)
                    .margin_top(4)
                    .margin_bottom(4)
                    .x_label_area_size(xlab_h)
                    .y_label_area_size(ylab_w)
                    .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            };
            let (pw, ph) = build((0.0, 1.0), (0.0, 1.0))?
                .plotting_area()
                .dim_in_pixel();
            let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
            let (hx, hy) = if self.equal && !p.free_scale {
                // Units per pixel equal on both axes.
                let half = if self.shared_scale {
                    shared_half
                } else {
                    hx.max(hy)
                };
                let upp = if self.shared_scale {
                    2.0 * half / pw.min(ph)
                } else {
                    (2.0 * hx / pw).max(2.0 * hy / ph)
                };
                (upp * pw / 2.0, upp * ph / 2.0)
            } else {
                (hx, hy)
            };
            let xr = (cx - hx, cx + hx);
            let yr = (cy - hy, cy + hy);
            let xdec = tick_decimals(2.0 * hx);
            let ydec = tick_decimals(2.0 * hy);
            let mut ch = build(xr, yr)?;
            let nx = ((pw / (text_width(&fmt_tick(cx + hx, xdec), s.tick) as f64 * 2.2)) as usize)
                .clamp(3, 7);
            ch.configure_mesh()
                .light_line_style(TRANSPARENT)
                .bold_line_style(GRID)
                .axis_style(BLACK.stroke_width(1))
                .x_label_formatter(&|v| fmt_tick(*v, xdec))
                .y_label_formatter(&|v| fmt_tick(*v, ydec))
                .x_labels(nx)
                .y_labels(6)
                .label_style(font(s.tick))
                .axis_desc_style(font(s.label))
                .x_desc(self.x_label.clone())
                .y_desc(self.y_label.clone())
                .draw()?;
            if let Some(c) = p.circle {
                stroke_data(&ch, circle_points(c), VERMILLION, 2, Some((8.0, 5.0)), tgt)?;
            }
            // A moving ring: its centre's path and the circle at its extreme position.
            if let Some((x, y)) = &p.ring {
                let pts: Vec<(f64, f64)> = x.iter().copied().zip(y.iter().copied()).collect();
                stroke_data(&ch, pts, VERMILLION, 1, None, tgt)?;
            }
            if let Some(c) = p.extreme_circle() {
                stroke_data(&ch, circle_points(c), VERMILLION, 1, Some((2.0, 4.0)), tgt)?;
            }
            if p.line {
                let pts: Vec<(f64, f64)> = p.x.iter().copied().zip(p.y.iter().copied()).collect();
                stroke_data(&ch, pts, BLUE, 2, None, tgt)?;
                ch.draw_series(
                    p.mark_x
                        .iter()
                        .zip(&p.mark_y)
                        .map(|(&x, &y)| Circle::new((x, y), 4, BLACK.filled())),
                )?;
            } else {
                // Few distinct points (periodic motion) are drawn large enough to see.
                let mut distinct: Vec<(i64, i64)> =
                    p.x.iter()
                        .zip(&p.y)
                        .map(|(&x, &y)| ((x / hx * 500.0) as i64, (y / hy * 500.0) as i64))
                        .collect();
                distinct.sort_unstable();
                distinct.dedup();
                let r = match distinct.len() {
                    0..=64 => 5,
                    65..=2000 => 2,
                    _ => 1,
                };
                ch.draw_series(
                    p.x.iter()
                        .zip(&p.y)
                        .map(|(&x, &y)| Circle::new((x, y), r, BLUE.filled())),
                )?;
            }
        }
        Ok(())
    }
}
