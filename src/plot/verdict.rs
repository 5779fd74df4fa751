//! `bifurcation` (Poincaré values vs a parameter) and `verdict_map` (verdict categories over
//! two parameters), sharing the verdict categories and their colours.

use crate::analysis::Verdict;
use crate::error::{Error, Result};
use crate::plot::line::VMarker;
#[allow(unused_imports)]
use crate::plot::pen::{stroke, stroke_data, Clip, Target};
use crate::plot::render::*;
use crate::plot::style::*;
#[allow(unused_imports)]
use crate::plot::style::{BLACK, BLUE, YELLOW};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::collections::HashSet;
use std::path::Path;

/// Radius (pixels) of every point of a bifurcation diagram, whatever its verdict.
pub const MARKER_R: f64 = 3.0;

/// Verdict categories as the figures colour them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Category {
    P1,
    P2,
    P3,
    P4,
    /// Period 5 or more.
    P5Plus,
    QuasiPeriodic,
    Chaotic,
    Transient,
    Undetermined,
}

impl Category {
    pub const ALL: [Category; 9] = [
        Category::P1,
        Category::P2,
        Category::P3,
        Category::P4,
        Category::P5Plus,
        Category::QuasiPeriodic,
        Category::Chaotic,
        Category::Transient,
        Category::Undetermined,
    ];

    /// Parse a verdict as the analyses and `--json` write it (`"P1"`, `"P7"`,
    /// `"quasi-periodic"`, `"chaotic"`, `"transient"`, `"undetermined"`), with the one parser
    /// of [`Verdict`]'s `FromStr`; an empty cell (no point there) is undetermined.
    pub fn parse(s: &str) -> Result<Category> {
        let t = s.trim();
        if t.is_empty() {
            return Ok(Category::Undetermined);
        }
        Ok(Category::of(t.parse::<Verdict>()?))
    }

    /// The category of a verdict.
    pub fn of(v: Verdict) -> Category {
        match v {
            Verdict::P(1) => Category::P1,
            Verdict::P(2) => Category::P2,
            Verdict::P(3) => Category::P3,
            Verdict::P(4) => Category::P4,
            Verdict::P(_) => Category::P5Plus,
            Verdict::QuasiPeriodic => Category::QuasiPeriodic,
            Verdict::Chaotic => Category::Chaotic,
            Verdict::Transient => Category::Transient,
            Verdict::Undetermined => Category::Undetermined,
        }
    }

    /// Legend text.
    pub fn label(self) -> &'static str {
        match self {
            Category::P1 => "P1",
            Category::P2 => "P2",
            Category::P3 => "P3",
            Category::P4 => "P4",
            Category::P5Plus => "Pn, n ≥ 5",
            Category::QuasiPeriodic => "quasi-periodic",
            Category::Chaotic => "chaotic",
            Category::Transient => "transient",
            Category::Undetermined => "undetermined",
        }
    }

    /// Short text for map cells.
    pub fn short(self) -> &'static str {
        match self {
            Category::P1 => "P1",
            Category::P2 => "P2",
            Category::P3 => "P3",
            Category::P4 => "P4",
            Category::P5Plus => "Pn",
            Category::QuasiPeriodic => "QP",
            Category::Chaotic => "C",
            Category::Transient => "T",
            Category::Undetermined => "?",
        }
    }

    /// Okabe–Ito colour of the category (greys for the two non-verdicts).
    pub fn color(self) -> RGBColor {
        match self {
            Category::P1 => BLUE,
            Category::P2 => SKY_BLUE,
            Category::P3 => BLUISH_GREEN,
            Category::P4 => YELLOW,
            Category::P5Plus => ORANGE,
            Category::QuasiPeriodic => REDDISH_PURPLE,
            Category::Chaotic => VERMILLION,
            Category::Transient => GREY,
            Category::Undetermined => LIGHT_GREY,
        }
    }

    fn text_color(self) -> RGBColor {
        let RGBColor(r, g, b) = self.color();
        let lum = 0.299 * r as f64 + 0.587 * g as f64 + 0.114 * b as f64;
        if lum > 140.0 {
            BLACK
        } else {
            WHITE
        }
    }
}

/// Rim colour of light markers.
pub(crate) const OUTLINE: RGBColor = RGBColor(90, 90, 90);

/// True for colours too light to read as small dots on white (luma above 180 of 255:
/// Okabe–Ito yellow 213, light grey 215; sky blue 158 and orange 162 stay as they are).
pub(crate) fn is_light(c: RGBColor) -> bool {
    let RGBColor(r, g, b) = c;
    0.299 * r as f64 + 0.587 * g as f64 + 0.114 * b as f64 > 180.0
}

/// A legend of category swatches, drawn at the top left of `area`.
pub(crate) fn category_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    present: &[Category],
    s: &Sizes,
) -> DResult<DB> {
    let top = 30;
    area.draw(&Text::new(
        "Motion",
        (10, top),
        font_at(s.legend, HPos::Left, VPos::Top),
    ))?;
    for (k, c) in present.iter().enumerate() {
        let y = top + 40 + k as i32 * (s.legend as i32 + 14);
        let sw = [(10, y), (40, y + s.legend as i32)];
        area.draw(&Rectangle::new(sw, c.color().filled()))?;
        area.draw(&Rectangle::new(sw, BLACK.stroke_width(1)))?;
        area.draw(&Text::new(
            c.label(),
            (50, y + s.legend as i32 / 2),
            font_at(s.legend, HPos::Left, VPos::Center),
        ))?;
    }
    Ok(())
}

/// Width of [`category_legend`] for these categories.
pub(crate) fn category_legend_width(present: &[Category], s: &Sizes) -> u32 {
    present
        .iter()
        .map(|c| text_width(c.label(), s.legend))
        .max()
        .unwrap_or(80)
        .max(text_width("Motion", s.legend))
        + 70
}

/// Poincaré values at one parameter value.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationColumn {
    pub param: f64,
    /// E.g. y of the once-per-revolution samples (may be empty for a failed point).
    pub values: Vec<f64>,
    /// Verdict at this parameter (used when colouring by verdict).
    pub verdict: Option<String>,
}

/// A bifurcation diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationPlot {
    pub title: String,
    /// Parameter axis label, e.g. `"γ = ω/ω_n1"`.
    pub x_label: String,
    /// Value axis label, e.g. `"y at Poincaré section (µm)"`.
    pub y_label: String,
    pub columns: Vec<BifurcationColumn>,
    /// Parameter values to mark (e.g. the seed's), as dashed vertical lines.
    pub marks: Vec<VMarker>,
    /// Colour points by verdict (legend of categories) instead of one colour.
    pub color_by_verdict: bool,
    /// The parameters are log₁₀ of the swept values (a `:log` sweep): the x axis is labelled
    /// in the values themselves (`10³`, `2·10⁴`), at decades or 1-2-5 steps.
    pub x_log: bool,
    pub size: (u32, u32),
}

impl BifurcationPlot {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        columns: Vec<BifurcationColumn>,
    ) -> Self {
        BifurcationPlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            columns,
            marks: vec![],
            color_by_verdict: false,
            x_log: false,
            size: (1200, 800),
        }
    }
}

/// Draw a bifurcation diagram into `<stem>.svg` and `<stem>.png`. Points are merged at pixel
/// resolution (so the SVG stays small for dense sweeps) and drawn as 3-pixel dots.
pub fn bifurcation(stem: &Path, plot: &BifurcationPlot) -> Result<FigureFiles> {
    let f = "bifurcation";
    check_nonempty(f, "the list of columns", plot.columns.len())?;
    let total: usize = plot.columns.iter().map(|c| c.values.len()).sum();
    check_nonempty(f, "the set of Poincaré values", total)?;
    for c in &plot.columns {
        check_finite(f, "parameter", &[c.param])?;
        check_finite(f, &format!("values at parameter {}", c.param), &c.values)?;
        if plot.color_by_verdict {
            Category::parse(c.verdict.as_deref().unwrap_or(""))
                .map_err(|e| Error::input(format!("{f}: at parameter {}: {e}", c.param)))?;
        }
    }
    check_finite(
        f,
        "marks",
        &plot.marks.iter().map(|m| m.x).collect::<Vec<_>>(),
    )?;
    render(stem, plot)
}

impl BifurcationPlot {
    fn category(&self, c: &BifurcationColumn) -> Category {
        if self.color_by_verdict {
            Category::parse(c.verdict.as_deref().unwrap_or("")).unwrap_or(Category::Undetermined)
        } else {
            Category::P1
        }
    }
}

impl Figure for BifurcationPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let mut present: Vec<Category> = if self.color_by_verdict {
            self.columns.iter().map(|c| self.category(c)).collect()
        } else {
            vec![]
        };
        present.sort();
        present.dedup();
        let (plot_area, legend_area) = if self.color_by_verdict {
            let (bw, _) = body.dim_in_pixel();
            let (a, b) = body.split_horizontally(bw - category_legend_width(&present, &s));
            (a, Some(b))
        } else {
            (body.clone(), None)
        };
        let (p0, p1) = min_max(self.columns.iter().map(|c| &c.param)).unwrap_or((0.0, 1.0));
        let (x0, x1) = padded(p0, p1, 0.02);
        let (v0, v1) =
            min_max(self.columns.iter().flat_map(|c| c.values.iter())).unwrap_or((0.0, 1.0));
        let (y0, y1) = padded(v0, v1, 0.05);
        let xdec = tick_decimals(x1 - x0);
        let ydec = tick_decimals(y1 - y0);
        // Mark labels in rows above the plot.
        let y_area = y_label_area((y0, y1), ydec, &s);
        let (aw, _) = plot_area.dim_in_pixel();
        let plot_w = aw as f64 - y_area as f64 - 40.0;
        let items: Vec<(f64, f64)> = self
            .marks
            .iter()
            .map(|m| {
                (
                    (m.x - x0) / (x1 - x0) * plot_w,
                    text_width(&m.label, s.annotation) as f64,
                )
            })
            .collect();
        let rows = crate::plot::line::pack_rows(&items, 3);
        let n_rows = if self.marks.iter().any(|m| !m.label.is_empty()) {
            rows.iter().map(|r| r + 1).max().unwrap_or(0) as u32
        } else {
            0
        };
        let row_h = s.annotation + 8;
        let mut ch = ChartBuilder::on(&plot_area)
            .margin_left(10)
            .margin_right(30)
            .margin_top(8 + n_rows * row_h)
            .margin_bottom(4)
            .x_label_area_size(s.tick * 2 + s.label + 20)
            .y_label_area_size(y_area)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        ch.configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(GRID)
            .axis_style(BLACK.stroke_width(1))
            .x_label_formatter(&|v| log_blank(*v, xdec, self.x_log))
            .y_label_formatter(&|v| fmt_tick(*v, ydec))
            .x_labels(if self.x_log { 0 } else { 10 })
            .y_labels(8)
            .label_style(font(s.tick))
            .axis_desc_style(font(s.label))
            .x_desc(self.x_label.clone())
            .y_desc(self.y_label.clone())
            .draw()?;
        if self.x_log {
            log_ticks(&plot_area, &ch, LogAxis::X, (x0, x1), (y0, y1), true)?;
        }
        let (bx, by) = plot_area.get_base_pixel();
        let (_, top) = ch.plotting_area().get_base_pixel();
        for (m, &r) in self.marks.iter().zip(&rows) {
            stroke_data(&ch, [(m.x, y0), (m.x, y1)], GREY, 2, Some((6.0, 5.0)), tgt)?;
            if !m.label.is_empty() {
                let (px, _) = ch.backend_coord(&(m.x, y0));
                plot_area.draw(&Text::new(
                    m.label.clone(),
                    (px - bx, top - by - 6 - r as i32 * row_h as i32),
                    font_at(s.annotation, HPos::Center, VPos::Bottom),
                ))?;
            }
        }
        // Merge points on a 2-pixel grid (per category; dots are 6 pixels wide) to keep the
        // SVG small for dense sweeps.
        let (pw, ph) = ch.plotting_area().dim_in_pixel();
        let (pw, ph) = (pw as f64, ph as f64);
        let mut seen: HashSet<(i64, i64, usize)> = HashSet::new();
        let mut pts: Vec<Vec<(f64, f64)>> = vec![Vec::new(); Category::ALL.len()];
        for c in &self.columns {
            let cat = self.category(c);
            let ci = Category::ALL.iter().position(|k| *k == cat).unwrap_or(0);
            let xp = ((c.param - x0) / (x1 - x0) * pw / 2.0).round() as i64;
            for &v in &c.values {
                let yp = ((v - y0) / (y1 - y0) * ph / 2.0).round() as i64;
                if seen.insert((xp, yp, ci)) {
                    pts[ci].push((c.param, v));
                }
            }
        }
        for (ci, list) in pts.iter().enumerate() {
            let color = if self.color_by_verdict {
                Category::ALL[ci].color()
            } else {
                BLACK
            };
            // Every marker is a disc of radius MARKER_R, so no verdict looks heavier than
            // another. Light colours (yellow P4, the light-grey "undetermined") vanish on white:
            // their disc is a dark rim with the colour one pixel inside.
            let inner = if is_light(color) {
                ch.draw_series(
                    list.iter()
                        .map(move |&(x, y)| Circle::new((x, y), MARKER_R, OUTLINE.filled())),
                )?;
                MARKER_R - 1.0
            } else {
                MARKER_R
            };
            ch.draw_series(
                list.iter()
                    .map(move |&(x, y)| Circle::new((x, y), inner, color.filled())),
            )?;
        }
        if let Some(la) = legend_area {
            category_legend(&la, &present, &s)?;
        }
        Ok(())
    }
}

/// A map of verdicts over two parameters: `verdicts[j][i]` is the verdict at `(x[i], y[j])`.
#[derive(Debug, Clone, PartialEq)]
pub struct VerdictMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Parameter values along x (strictly monotone).
    pub x: Vec<f64>,
    /// Parameter values along y (strictly monotone).
    pub y: Vec<f64>,
    /// One row per y value, one entry per x value (verdict strings, see [`Category::parse`]).
    pub verdicts: Vec<Vec<String>>,
    /// Write the short verdict in each cell (when cells are big enough).
    pub annotate: bool,
    /// `x` (`y`) holds log₁₀ of the swept values: that axis is labelled in the values
    /// themselves, as on [`BifurcationPlot::x_log`].
    pub x_log: bool,
    pub y_log: bool,
    pub size: (u32, u32),
}

impl VerdictMap {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        verdicts: Vec<Vec<String>>,
    ) -> Self {
        VerdictMap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
            verdicts,
            annotate: true,
            x_log: false,
            y_log: false,
            size: (1200, 850),
        }
    }
}

fn check_monotone(f: &str, what: &str, v: &[f64]) -> Result<()> {
    check_nonempty(f, what, v.len())?;
    check_finite(f, what, v)?;
    let inc = v.windows(2).all(|w| w[1] > w[0]);
    let dec = v.windows(2).all(|w| w[1] < w[0]);
    if !(inc || dec) {
        return Err(Error::input(format!(
            "{f}: {what} values must be strictly monotone"
        )));
    }
    Ok(())
}

/// Cell edges around monotone centres (midpoints, ends extended by half a step).
fn edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    if n == 1 {
        let h = if v[0] != 0.0 { 0.5 * v[0].abs() } else { 0.5 };
        return vec![v[0] - h, v[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    for w in v.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    e
}

/// Draw a verdict map into `<stem>.svg` and `<stem>.png`, categorical colours with a legend of
/// the categories present.
pub fn verdict_map(stem: &Path, map: &VerdictMap) -> Result<FigureFiles> {
    let f = "verdict_map";
    check_monotone(f, "x", &map.x)?;
    check_monotone(f, "y", &map.y)?;
    check_same_len(
        f,
        "rows of verdicts vs y values",
        map.verdicts.len(),
        map.y.len(),
    )?;
    for (j, row) in map.verdicts.iter().enumerate() {
        check_same_len(
            f,
            &format!("row {j} of verdicts vs x values"),
            row.len(),
            map.x.len(),
        )?;
        for (i, v) in row.iter().enumerate() {
            Category::parse(v).map_err(|e| Error::input(format!("{f}: cell ({i}, {j}): {e}")))?;
        }
    }
    render(stem, map)
}

impl Figure for VerdictMap {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let cats: Vec<Vec<Category>> = self
            .verdicts
            .iter()
            .map(|r| {
                r.iter()
                    .map(|v| Category::parse(v).unwrap_or(Category::Undetermined))
                    .collect()
            })
            .collect();
        let mut present: Vec<Category> = cats.iter().flatten().copied().collect();
        present.sort();
        present.dedup();
        let legend_w = category_legend_width(&present, &s);
        let (bw, _) = body.dim_in_pixel();
        let (plot_area, legend_area) = body.split_horizontally(bw - legend_w);
        let ex = edges(&self.x);
        let ey = edges(&self.y);
        let (x0, x1) = min_max(&ex).unwrap_or((0.0, 1.0));
        let (y0, y1) = min_max(&ey).unwrap_or((0.0, 1.0));
        let xdec = tick_decimals(x1 - x0);
        let ydec = tick_decimals(y1 - y0);
        let mut ch = ChartBuilder::on(&plot_area)
            .margin_left(10)
            .margin_right(20)
            .margin_top(8)
            .margin_bottom(4)
            .x_label_area_size(s.tick * 2 + s.label + 20)
            .y_label_area_size(y_label_area((y0, y1), ydec, &s))
            .build_cartesian_2d(x0..x1, y0..y1)?;
        ch.configure_mesh()
            .disable_mesh()
            .axis_style(BLACK.stroke_width(1))
            .x_label_formatter(&|v| log_blank(*v, xdec, self.x_log))
            .y_label_formatter(&|v| log_blank(*v, ydec, self.y_log))
            .x_labels(if self.x_log { 0 } else { 10 })
            .y_labels(if self.y_log { 0 } else { 8 })
            .label_style(font(s.tick))
            .axis_desc_style(font(s.label))
            .x_desc(self.x_label.clone())
            .y_desc(self.y_label.clone())
            .draw()?;
        if self.x_log {
            log_ticks(&plot_area, &ch, LogAxis::X, (x0, x1), (y0, y1), false)?;
        }
        if self.y_log {
            log_ticks(&plot_area, &ch, LogAxis::Y, (x0, x1), (y0, y1), false)?;
        }
        let (pw, ph) = ch.plotting_area().dim_in_pixel();
        let cell_w = pw as f64 / self.x.len() as f64;
        let cell_h = ph as f64 / self.y.len() as f64;
        let annotate = self.annotate && cell_w >= 28.0 && cell_h >= 18.0;
        for (j, row) in cats.iter().enumerate() {
            for (i, c) in row.iter().enumerate() {
                ch.draw_series(std::iter::once(Rectangle::new(
                    [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                    c.color().filled(),
                )))?;
                if annotate {
                    // Periodic cells show their period (P8, P16), others the short name.
                    let text = if *c == Category::P5Plus {
                        self.verdicts[j][i].trim().to_ascii_uppercase()
                    } else {
                        c.short().to_string()
                    };
                    ch.draw_series(std::iter::once(Text::new(
                        text,
                        (self.x[i], self.y[j]),
                        (FONT, s.annotation.min((cell_h * 0.6) as u32).max(10))
                            .into_font()
                            .color(&c.text_color())
                            .pos(plotters::style::text_anchor::Pos::new(
                                HPos::Center,
                                VPos::Center,
                            )),
                    )))?;
                }
            }
        }
        // Thin white cell borders when cells are large enough to separate.
        if cell_w >= 8.0 && cell_h >= 8.0 {
            for &e in &ex {
                ch.draw_series(std::iter::once(PathElement::new(
                    vec![(e, y0), (e, y1)],
                    WHITE.stroke_width(1),
                )))?;
            }
            for &e in &ey {
                ch.draw_series(std::iter::once(PathElement::new(
                    vec![(x0, e), (x1, e)],
                    WHITE.stroke_width(1),
                )))?;
            }
        }
        category_legend(&legend_area, &present, &s)?;
        Ok(())
    }
}

/// plotters' own tick label, blanked on a log axis (ours are drawn by [`log_ticks`]).
fn log_blank(v: f64, dec: usize, log: bool) -> String {
    if log {
        String::new()
    } else {
        fmt_tick(v, dec)
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum LogAxis {
    X,
    Y,
}

/// Ticks of a log axis whose data are log₁₀ of the values: marks at `log₁₀ t` for the ticks
/// `t` of [`log_tick_values`], labelled `t` in one style ([`fmt_log_tick_in`]), with grid
/// lines when `grid`.
fn log_ticks<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ch: &ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    axis: LogAxis,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    grid: bool,
) -> DResult<DB> {
    let s = SIZES;
    let (lo, hi) = match axis {
        LogAxis::X => (x0, x1),
        LogAxis::Y => (y0, y1),
    };
    let ticks = log_tick_values(10f64.powf(lo), 10f64.powf(hi));
    let plain = log_axis_plain(&ticks);
    let (bx, by) = area.get_base_pixel();
    for t in ticks {
        let e = t.log10();
        let (a, b) = match axis {
            LogAxis::X => ((e, y0), (e, y1)),
            LogAxis::Y => ((x0, e), (x1, e)),
        };
        let (pa, pb) = (ch.backend_coord(&a), ch.backend_coord(&b));
        let (pa, pb) = ((pa.0 - bx, pa.1 - by), (pb.0 - bx, pb.1 - by));
        if grid {
            area.draw(&PathElement::new(vec![pa, pb], GRID.stroke_width(1)))?;
        }
        let label = fmt_log_tick_in(t, plain);
        match axis {
            LogAxis::X => {
                area.draw(&PathElement::new(
                    vec![pa, (pa.0, pa.1 + 5)],
                    BLACK.stroke_width(1),
                ))?;
                area.draw(&Text::new(
                    label,
                    (pa.0, pa.1 + 8),
                    font_at(s.tick, HPos::Center, VPos::Top),
                ))?;
            }
            LogAxis::Y => {
                area.draw(&PathElement::new(
                    vec![(pa.0 - 5, pa.1), pa],
                    BLACK.stroke_width(1),
                ))?;
                area.draw(&Text::new(
                    label,
                    (pa.0 - 8, pa.1),
                    font_at(s.tick, HPos::Right, VPos::Center),
                ))?;
            }
        }
    }
    Ok(())
}
