//! `line_plot`: x–y curves in one or more stacked panels sharing the x axis (amplitude and
//! phase of an unbalance response, time histories of y and z), with legends, optional log-y,
//! vertical markers (resonance peaks) and shaded spans (API 617 separation-margin bands).

use crate::error::Result;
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
}

impl Series {
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            dashed: false,
        }
    }
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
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

/// The corner whose box (`fw` × `fh` of the plot, in normalised units) holds the fewest
/// points; `pts` are normalised to 0..1 (y up).
pub(crate) fn best_corner(pts: &[(f64, f64)], fw: f64, fh: f64) -> Corner {
    let count = |x0: f64, y0: f64| {
        pts.iter()
            .filter(|(x, y)| *x >= x0 && *x <= x0 + fw && *y >= y0 && *y <= y0 + fh)
            .count()
    };
    let cands = [
        (Corner::UpperRight, count(1.0 - fw, 1.0 - fh)),
        (Corner::UpperLeft, count(0.0, 1.0 - fh)),
        (Corner::LowerRight, count(1.0 - fw, 0.0)),
        (Corner::LowerLeft, count(0.0, 0.0)),
    ];
    cands
        .iter()
        .min_by_key(|(_, n)| *n)
        .map(|(c, _)| *c)
        .unwrap_or(Corner::UpperRight)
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

impl Figure for LinePlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DResult<DB> {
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
        let (_, h) = body.dim_in_pixel();
        let x_area = s.tick * 2 + s.label + 20;
        // Equal plot heights: the last panel also carries the x axis.
        let inner = (h.saturating_sub(x_area)) / n as u32;
        let mut rest = body;
        let yranges: Vec<(f64, f64, usize)> = self.panels.iter().map(panel_range).collect();
        let y_area = yranges
            .iter()
            .zip(&self.panels)
            .map(|((a, b, d), p)| {
                if p.log_y {
                    s.tick * 4 + s.label + 22
                } else {
                    y_label_area((*a, *b), *d, &s)
                }
            })
            .max()
            .unwrap_or(100);
        for (pi, p) in self.panels.iter().enumerate() {
            let last = pi + 1 == n;
            let area = if last {
                rest.clone()
            } else {
                let (a, b) = rest.split_vertically(inner);
                rest = b;
                a
            };
            let (ylo, yhi, _) = yranges[pi];
            let mut cb = ChartBuilder::on(&area);
            cb.margin_left(10)
                .margin_right(30)
                .margin_top(if pi == 0 { 8 } else { 14 })
                .margin_bottom(4)
                .y_label_area_size(y_area)
                .x_label_area_size(if last { x_area } else { 0 });
            let top = pi == 0;
            if p.log_y {
                let mut ch =
                    cb.build_cartesian_2d(xr.0..xr.1, (ylo..yhi).log_scale().base(10.0))?;
                self.panel_body(&mut ch, p, pi, last, top, xr, (ylo.log10(), yhi.log10()))?;
            } else {
                let mut ch = cb.build_cartesian_2d(xr.0..xr.1, ylo..yhi)?;
                self.panel_body(&mut ch, p, pi, last, top, xr, (ylo, yhi))?;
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
    fn panel_body<
        'a,
        DB: DrawingBackend + 'a,
        Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
    >(
        &self,
        ch: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
        p: &Panel,
        pi: usize,
        last: bool,
        top: bool,
        xr: (f64, f64),
        yr_t: (f64, f64),
    ) -> DResult<DB> {
        let s = SIZES;
        let xdec = tick_decimals(xr.1 - xr.0);
        let (ylo, yhi, ydec) = panel_range(p);
        let log = p.log_y;
        let xfmt = move |v: &f64| fmt_tick(*v, xdec);
        let yfmt = move |v: &f64| {
            if log {
                fmt_log_tick(*v)
            } else {
                fmt_tick(*v, ydec)
            }
        };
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
        // Bands under everything, then markers.
        for (bi, b) in self.bands.iter().enumerate() {
            let fill = SKY_BLUE.mix(0.22).filled();
            ch.draw_series(std::iter::once(Rectangle::new(
                [(b.x0.min(b.x1), ylo), (b.x0.max(b.x1), yhi)],
                fill,
            )))?;
            if top && !b.label.is_empty() {
                let xm = 0.5 * (b.x0 + b.x1);
                let ytxt = y_at_frac(ylo, yhi, log, 0.97 - 0.07 * (bi % 2) as f64);
                ch.draw_series(std::iter::once(Text::new(
                    b.label.clone(),
                    (xm, ytxt),
                    font_at(s.annotation, HPos::Center, VPos::Top),
                )))?;
            }
        }
        for (mi, m) in self.markers.iter().enumerate() {
            ch.draw_series(DashedLineSeries::new(
                [(m.x, ylo), (m.x, yhi)],
                8,
                5,
                GREY.stroke_width(2),
            ))?;
            if top && !m.label.is_empty() {
                // Right of the line unless near the right edge; stagger to avoid collisions.
                let right = (m.x - xr.0) / (xr.1 - xr.0) < 0.8;
                let ytxt = y_at_frac(ylo, yhi, log, 0.90 - 0.07 * (mi % 3) as f64);
                let dx = (xr.1 - xr.0) * 0.006;
                let (x, hp) = if right {
                    (m.x + dx, HPos::Left)
                } else {
                    (m.x - dx, HPos::Right)
                };
                ch.draw_series(std::iter::once(Text::new(
                    m.label.clone(),
                    (x, ytxt),
                    font_at(s.annotation, hp, VPos::Center),
                )))?;
            }
        }
        let (pw, _) = ch.plotting_area().dim_in_pixel();
        let mut norm_pts = Vec::new();
        for (si, sr) in p.series.iter().enumerate() {
            let color = series_color(si);
            let pts = decimate(&sr.x, &sr.y, pw as usize);
            for &(x, y) in pts.iter().step_by((pts.len() / 400).max(1)) {
                let yt = if log { y.log10() } else { y };
                norm_pts.push((
                    (x - xr.0) / (xr.1 - xr.0),
                    (yt - yr_t.0) / (yr_t.1 - yr_t.0),
                ));
            }
            let style = color.stroke_width(3);
            let anno = if sr.dashed || si >= SERIES.len() {
                ch.draw_series(DashedLineSeries::new(pts, 12, 6, style))?
            } else if pts.len() == 1 {
                ch.draw_series(std::iter::once(Circle::new(pts[0], 4, color.filled())))?
            } else {
                ch.draw_series(LineSeries::new(pts, style))?
            };
            if !sr.label.is_empty() {
                anno.label(sr.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 28, y)], color.stroke_width(3))
                });
            }
        }
        if p.series.iter().any(|s| !s.label.is_empty()) {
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

fn y_at_frac(lo: f64, hi: f64, log: bool, f: f64) -> f64 {
    if log {
        10f64.powf(lo.log10() + f * (hi.log10() - lo.log10()))
    } else {
        lo + f * (hi - lo)
    }
}
