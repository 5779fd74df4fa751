//! `line_plot`: x–y curves in one or more stacked panels sharing the x axis (amplitude and
//! phase of an unbalance response, time histories of y and z), with legends, optional log-y,
//! vertical markers (resonance peaks) and shaded spans (API 617 separation-margin bands).

use crate::error::Result;
#[allow(unused_imports)]
use crate::plot::pen::{stroke, stroke_data, Clip, Target};
use crate::plot::render::*;
use crate::plot::style::*;
#[allow(unused_imports)]
use crate::plot::style::{BLACK, BLUE, YELLOW};
use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::path::Path;

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Palette index of the colour (default: the series' own index), so that several series
    /// can share one style (the pieces of a branch). An empty label adds no legend entry.
    pub color: Option<usize>,
}

impl Series {
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            dashed: false,
            color: None,
        }
    }
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    /// Draw in palette colour `i`.
    pub fn color(mut self, i: usize) -> Self {
        self.color = Some(i);
        self
    }
}

/// One panel (its own y axis).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Axis label with unit, e.g. `"Amplitude (µm)"`.
    pub y_label: String,
    pub series: Vec<Series>,
    /// Logarithmic y axis (all values must then be positive).
    pub log_y: bool,
    /// Fixed y range instead of the data range.
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    pub fn new(y_label: impl Into<String>, series: Vec<Series>) -> Self {
        Panel {
            y_label: y_label.into(),
            series,
            ..Default::default()
        }
    }
}

/// A vertical line at `x` with a label (e.g. a critical speed).
#[derive(Debug, Clone, PartialEq)]
pub struct VMarker {
    pub x: f64,
    pub label: String,
}

/// A shaded span `x0..x1` with a label (e.g. an API 617 separation-margin band).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub x0: f64,
    pub x1: f64,
    pub label: String,
}

/// A line figure.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    pub title: String,
    /// Shared x-axis label with unit, e.g. `"Speed (r/min)"`.
    pub x_label: String,
    /// Panels from top to bottom.
    pub panels: Vec<Panel>,
    pub markers: Vec<VMarker>,
    pub bands: Vec<Band>,
    pub x_range: Option<(f64, f64)>,
    /// Pixel size of the PNG (and the SVG view box); default 1200 × 800.
    pub size: (u32, u32),
}

impl LinePlot {
    /// A one-panel plot.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            panels: vec![Panel::new(y_label, series)],
            markers: vec![],
            bands: vec![],
            x_range: None,
            size: (1200, 800),
        }
    }
}

/// The labels of a panel's named series (those with a legend entry), in order.
fn named_labels(p: &Panel) -> impl Iterator<Item = &String> {
    p.series.iter().map(|s| &s.label).filter(|l| !l.is_empty())
}

/// Corner of a plot for a legend.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

impl Corner {
    pub(crate) fn pos(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }
}

/// Points along a normalised polyline at most 0.01 apart (so that occupancy tests see the
/// segments between sparse vertices).
pub(crate) fn densify(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    densify_fine(pts, 0.01)
}

/// Like [`densify`] with a chosen spacing `step` (normalised units), for tests against
/// boxes smaller than the default spacing (a label beside a marker).
pub(crate) fn densify_fine(pts: &[(f64, f64)], step: f64) -> Vec<(f64, f64)> {
    let step = step.max(1e-4);
    let mut out = Vec::with_capacity(pts.len());
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let k = ((d / step).ceil() as usize).clamp(1, 2000);
        for i in 0..k {
            let t = i as f64 / k as f64;
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    }
    if let Some(&l) = pts.last() {
        out.push(l);
    }
    out
}

/// The corner whose box (`fw` × `fh` of the plot, in normalised units) holds the fewest
/// points; `pts` are normalised to 0..1 (y up).
pub(crate) fn best_corner(pts: &[(f64, f64)], fw: f64, fh: f64) -> Corner {
    [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ]
    .into_iter()
    .min_by_key(|&c| corner_count(pts, c, fw, fh))
    .unwrap_or(Corner::UpperRight)
}

/// How many of the normalised points `pts` fall in the `fw × fh` box at `corner`.
pub(crate) fn corner_count(pts: &[(f64, f64)], corner: Corner, fw: f64, fh: f64) -> usize {
    let (x0, y0) = match corner {
        Corner::UpperRight => (1.0 - fw, 1.0 - fh),
        Corner::UpperLeft => (0.0, 1.0 - fh),
        Corner::LowerRight => (1.0 - fw, 0.0),
        Corner::LowerLeft => (0.0, 0.0),
    };
    pts.iter()
        .filter(|(x, y)| *x >= x0 && *x <= x0 + fw && *y >= y0 && *y <= y0 + fh)
        .count()
}

/// Draw `plot` into `<stem>.svg` and `<stem>.png`.
///
/// Errors (`Error::Input`): no panels, a panel without series, empty series, x/y lengths that
/// differ, non-finite values, non-positive values on a log axis, non-finite markers or bands.
pub fn line_plot(stem: &Path, plot: &LinePlot) -> Result<FigureFiles> {
    let f = "line_plot";
    check_nonempty(f, "the list of panels", plot.panels.len())?;
    for (pi, p) in plot.panels.iter().enumerate() {
        check_nonempty(f, &format!("panel {pi}"), p.series.len())?;
        for s in &p.series {
            let what = format!("series `{}`", s.label);
            check_nonempty(f, &what, s.x.len())?;
            check_same_len(f, &what, s.x.len(), s.y.len())?;
            check_finite(f, &format!("{what} x"), &s.x)?;
            check_finite(f, &format!("{what} y"), &s.y)?;
            if p.log_y {
                if let Some((i, v)) = s.y.iter().enumerate().find(|(_, v)| **v <= 0.0) {
                    return Err(crate::Error::input(format!(
                        "{f}: {what} has a non-positive value ({v}) at index {i} on a log axis"
                    )));
                }
            }
        }
    }
    let mk: Vec<f64> = plot
        .markers
        .iter()
        .map(|m| m.x)
        .chain(plot.bands.iter().flat_map(|b| [b.x0, b.x1]))
        .collect();
    check_finite(f, "markers/bands", &mk)?;
    if let Some((a, b)) = plot.x_range {
        check_finite(f, "x_range", &[a, b])?;
    }
    render(stem, plot)
}

/// Legend sample segments: one solid line or two dashes, in pixels from the anchor.
pub(crate) fn legend_segments(dashed: bool) -> [(i32, i32); 2] {
    if dashed {
        [(0, 11), (17, 28)]
    } else {
        [(0, 14), (14, 28)]
    }
}

/// Place labels (centre x in pixels, width) in the fewest rows without overlaps.
pub(crate) fn pack_rows(items: &[(f64, f64)], max_rows: usize) -> Vec<usize> {
    let mut rows: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut out = Vec::new();
    for &(cx, w) in items {
        let (a, b) = (cx - w / 2.0 - 4.0, cx + w / 2.0 + 4.0);
        let r = rows
            .iter()
            .position(|row| row.iter().all(|&(c, d)| b <= c || a >= d));
        let r = match r {
            Some(r) => r,
            None if rows.len() < max_rows => {
                rows.push(Vec::new());
                rows.len() - 1
            }
            None => rows.len() - 1,
        };
        rows[r].push((a, b));
        out.push(r);
    }
    out
}

impl Figure for LinePlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let xr = self.x_range.unwrap_or_else(|| {
            let (lo, hi) = min_max(
                self.panels
                    .iter()
                    .flat_map(|p| p.series.iter().flat_map(|s| s.x.iter())),
            )
            .unwrap_or((0.0, 1.0));
            let (a, b) = padded(lo, hi, 0.0);
            if hi > lo {
                (lo, hi)
            } else {
                (a, b)
            }
        });
        let n = self.panels.len();
        let (bw, h) = body.dim_in_pixel();
        let x_area = s.tick * 2 + s.label + 20;
        let mut yranges: Vec<(f64, f64, usize)> = self.panels.iter().map(panel_range).collect();
        // If every corner of the first panel holds data, raise its (linear) top so that the
        // legend gets an empty band instead of covering curves.
        if let Some(p0) = self.panels.first() {
            let labelled = p0.series.iter().filter(|s| !s.label.is_empty()).count();
            if labelled > 0 && !p0.log_y {
                let (lo, hi, _) = yranges[0];
                let fh = 0.1 + 0.07 * p0.series.len() as f64;
                let pts: Vec<(f64, f64)> = p0
                    .series
                    .iter()
                    .flat_map(|s| {
                        densify(
                            &s.x.iter()
                                .zip(&s.y)
                                .map(|(&x, &y)| ((x - xr.0) / (xr.1 - xr.0), (y - lo) / (hi - lo)))
                                .collect::<Vec<_>>(),
                        )
                    })
                    .collect();
                let c = best_corner(&pts, 0.32, fh);
                let (fx, fy) = match c {
                    Corner::UpperRight => (1.0 - 0.32, 1.0 - fh),
                    Corner::UpperLeft => (0.0, 1.0 - fh),
                    Corner::LowerRight => (1.0 - 0.32, 0.0),
                    Corner::LowerLeft => (0.0, 0.0),
                };
                let occupied = pts
                    .iter()
                    .any(|(x, y)| *x >= fx && *x <= fx + 0.32 && *y >= fy && *y <= fy + fh);
                if occupied {
                    let new_hi = hi + (hi - lo) * fh / (1.0 - fh);
                    yranges[0] = (lo, new_hi, tick_decimals(new_hi - lo));
                }
            }
        }
        let y_area = yranges
            .iter()
            .zip(&self.panels)
            .map(|((a, b, d), p)| {
                if p.log_y {
                    let t = log_tick_values(*a, *b);
                    let plain = log_axis_plain(&t);
                    let w = t
                        .iter()
                        .map(|v| text_width(&fmt_log_tick_in(*v, plain), s.tick))
                        .max()
                        .unwrap_or(40);
                    w + s.label + 22
                } else {
                    y_label_area((*a, *b), *d, &s)
                }
            })
            .max()
            .unwrap_or(100);
        // Label rows above the first panel for markers and bands.
        let plot_w = bw as f64 - y_area as f64 - 40.0;
        let to_px = |x: f64| (x - xr.0) / (xr.1 - xr.0) * plot_w;
        let mut items: Vec<(f64, f64)> = Vec::new();
        for m in &self.markers {
            if !m.label.is_empty() {
                items.push((to_px(m.x), text_width(&m.label, s.annotation) as f64));
            }
        }
        for b in &self.bands {
            if !b.label.is_empty() {
                items.push((
                    to_px(0.5 * (b.x0 + b.x1)),
                    text_width(&b.label, s.annotation) as f64,
                ));
            }
        }
        let rows = pack_rows(&items, 3);
        let n_rows = rows.iter().map(|r| r + 1).max().unwrap_or(0) as u32;
        let strip = n_rows * (s.annotation + 8);
        let inner = (h.saturating_sub(x_area + strip)) / n as u32;
        let mut rest = body;
        for (pi, p) in self.panels.iter().enumerate() {
            let last = pi + 1 == n;
            let area = if last {
                rest.clone()
            } else {
                let (a, b) = rest.split_vertically(inner + if pi == 0 { strip } else { 0 });
                rest = b;
                a
            };
            let (ylo, yhi, _) = yranges[pi];
            let mut cb = ChartBuilder::on(&area);
            cb.margin_left(10)
                .margin_right(30)
                .margin_top(if pi == 0 { 8 + strip } else { 14 })
                .margin_bottom(4)
                .y_label_area_size(y_area)
                .x_label_area_size(if last { x_area } else { 0 });
            // A lower panel repeats the legend only when its named series differ.
            let legend = pi == 0 || named_labels(&self.panels[0]).ne(named_labels(p));
            let rows_here = if pi == 0 { Some(&rows[..]) } else { None };
            if p.log_y {
                let mut ch =
                    cb.build_cartesian_2d(xr.0..xr.1, (ylo..yhi).log_scale().base(10.0))?;
                self.panel_body(
                    &mut ch,
                    &area,
                    p,
                    pi,
                    last,
                    legend,
                    rows_here,
                    xr,
                    (ylo.log10(), yhi.log10()),
                    yranges[pi],
                    tgt,
                )?;
            } else {
                let mut ch = cb.build_cartesian_2d(xr.0..xr.1, ylo..yhi)?;
                self.panel_body(
                    &mut ch,
                    &area,
                    p,
                    pi,
                    last,
                    legend,
                    rows_here,
                    xr,
                    (ylo, yhi),
                    yranges[pi],
                    tgt,
                )?;
            }
        }
        Ok(())
    }
}

/// (lo, hi, decimals) of a panel's y axis.
fn panel_range(p: &Panel) -> (f64, f64, usize) {
    if let Some((a, b)) = p.y_range {
        return (a, b, tick_decimals(b - a));
    }
    let (lo, hi) = min_max(p.series.iter().flat_map(|s| s.y.iter())).unwrap_or((0.0, 1.0));
    if p.log_y {
        let (a, b) = log_range(lo, hi);
        (a, b, 0)
    } else {
        let (a, b) = padded(lo, hi, 0.05);
        (a, b, tick_decimals(b - a))
    }
}

impl LinePlot {
    #[allow(clippy::too_many_arguments)]
    fn panel_body<'a, DB, Y>(
        &self,
        ch: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
        panel: &DrawingArea<DB, Shift>,
        p: &Panel,
        pi: usize,
        last: bool,
        legend: bool,
        label_rows: Option<&[usize]>,
        xr: (f64, f64),
        yr_t: (f64, f64),
        yr_full: (f64, f64, usize),
        tgt: Target,
    ) -> DResult<DB>
    where
        DB: DrawingBackend + 'a,
        Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
    {
        let s = SIZES;
        let xdec = tick_decimals(xr.1 - xr.0);
        let (ylo, yhi, ydec) = yr_full;
        let log = p.log_y;
        let xfmt = move |v: &f64| fmt_tick(*v, xdec);
        // On a log axis plotters' own labels are blanked (its grid stays): ours are drawn below.
        let yfmt = move |v: &f64| {
            if log {
                String::new()
            } else {
                fmt_tick(*v, ydec)
            }
        };
        // A log axis gets its own ticks (plotters' may leave a short axis with one) and one
        // label style for all of them.
        let log_ticks = if log {
            log_tick_values(ylo, yhi)
        } else {
            vec![]
        };
        let plain = log_axis_plain(&log_ticks);
        {
            let mut mesh = ch.configure_mesh();
            mesh.light_line_style(TRANSPARENT)
                .bold_line_style(GRID)
                .axis_style(BLACK.stroke_width(1))
                .x_label_formatter(&xfmt)
                .y_label_formatter(&yfmt)
                .x_labels(9)
                .y_labels(if last && pi == 0 { 9 } else { 6 })
                .label_style(font(s.tick))
                .axis_desc_style(font(s.label))
                .y_desc(p.y_label.clone());
            if last {
                mesh.x_desc(self.x_label.clone());
            } else {
                mesh.x_label_formatter(&|_| String::new());
            }
            mesh.draw()?;
        }
        if log {
            let (bx, by) = panel.get_base_pixel();
            let (pw, _) = ch.plotting_area().dim_in_pixel();
            for &v in &log_ticks {
                let (x, y) = ch.backend_coord(&(xr.0, v));
                let (x, y) = (x - bx, y - by);
                panel.draw(&PathElement::new(
                    vec![(x + 1, y), (x + pw as i32 - 1, y)],
                    GRID.stroke_width(1),
                ))?;
                panel.draw(&PathElement::new(
                    vec![(x - 5, y), (x, y)],
                    BLACK.stroke_width(1),
                ))?;
                panel.draw(&Text::new(
                    fmt_log_tick_in(v, plain),
                    (x - 8, y),
                    font_at(s.tick, HPos::Right, VPos::Center),
                ))?;
            }
        }
        // Bands under everything, then markers; their labels in the strip above panel 0.
        for b in &self.bands {
            ch.draw_series(std::iter::once(Rectangle::new(
                [(b.x0.min(b.x1), ylo), (b.x0.max(b.x1), yhi)],
                SKY_BLUE.mix(0.22).filled(),
            )))?;
        }
        for m in &self.markers {
            stroke_data(ch, [(m.x, ylo), (m.x, yhi)], GREY, 2, Some((8.0, 5.0)), tgt)?;
        }
        if let Some(rows) = label_rows {
            let (bx, by) = panel.get_base_pixel();
            let (_, top) = ch.plotting_area().get_base_pixel();
            let labels = self
                .markers
                .iter()
                .filter(|m| !m.label.is_empty())
                .map(|m| (m.x, m.label.clone()))
                .chain(
                    self.bands
                        .iter()
                        .filter(|b| !b.label.is_empty())
                        .map(|b| (0.5 * (b.x0 + b.x1), b.label.clone())),
                );
            let row_h = (s.annotation + 8) as i32;
            for ((x, label), &r) in labels.zip(rows) {
                let (px, _) = ch.backend_coord(&(x, ylo));
                // Keep the label inside the panel horizontally.
                let half = text_width(&label, s.annotation) as i32 / 2 + 4;
                let (pw_all, _) = panel.dim_in_pixel();
                let px = (px - bx).clamp(half, pw_all as i32 - half) + bx;
                // Row 0 nearest the plot.
                let y = top - by - 6 - r as i32 * row_h;
                panel.draw(&Text::new(
                    label,
                    (px - bx, y),
                    font_at(s.annotation, HPos::Center, VPos::Bottom),
                ))?;
            }
        }
        let (pw, _) = ch.plotting_area().dim_in_pixel();
        let mut norm_pts = Vec::new();
        for (si, sr) in p.series.iter().enumerate() {
            let color = series_color(sr.color.unwrap_or(si));
            let pts = decimate(&sr.x, &sr.y, pw as usize);
            let norm: Vec<(f64, f64)> = pts
                .iter()
                .step_by((pts.len() / 400).max(1))
                .map(|&(x, y)| {
                    let yt = if log { y.log10() } else { y };
                    (
                        (x - xr.0) / (xr.1 - xr.0),
                        (yt - yr_t.0) / (yr_t.1 - yr_t.0),
                    )
                })
                .collect();
            norm_pts.extend(densify(&norm));
            let dashed = sr.dashed || (sr.color.is_none() && si >= SERIES.len());
            let width = if pts.len() > pw as usize { 2 } else { 3 };
            if pts.len() == 1 {
                ch.draw_series(std::iter::once(Circle::new(pts[0], 5, color.filled())))?;
            } else {
                stroke_data(ch, pts, color, width, dashed.then_some((12.0, 6.0)), tgt)?;
            }
            if !sr.label.is_empty() {
                ch.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                    .label(sr.label.clone())
                    .legend(move |(x, y)| {
                        let [a, b] = legend_segments(dashed);
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(a.0, 0), (a.1, 0)], color.stroke_width(3))
                            + PathElement::new(vec![(b.0, 0), (b.1, 0)], color.stroke_width(3))
                    });
            }
        }
        if legend && p.series.iter().any(|s| !s.label.is_empty()) {
            let corner = best_corner(&norm_pts, 0.32, 0.1 + 0.07 * p.series.len() as f64);
            ch.configure_series_labels()
                .position(corner.pos())
                .margin(12)
                .legend_area_size(36)
                .background_style(WHITE.mix(0.9))
                .border_style(LIGHT_GREY)
                .label_font(font(s.legend))
                .draw()?;
        }
        Ok(())
    }
}
