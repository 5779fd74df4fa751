//! `campbell`: natural frequencies vs speed, forward and backward whirl, excitation lines
//! (1X, optionally 2X, …) and their crossings (critical speeds), marked and labelled.

use crate::error::{Error, Result};
#[allow(unused_imports)]
use crate::plot::pen::{stroke, stroke_data, Clip, Target};
use crate::plot::render::*;
use crate::plot::style::*;
#[allow(unused_imports)]
use crate::plot::style::{BLACK, BLUE, YELLOW};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::path::Path;

/// Whirl direction of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Whirl {
    Forward,
    Backward,
    /// Planar (no whirl sense, e.g. a pedestal moving vertically only) or not classified:
    /// drawn in grey.
    Other,
}

/// One mode's frequency against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellCurve {
    /// Drawn at the right end of the curve (e.g. `"1F"`, `"2B"`); may be empty.
    pub label: String,
    pub whirl: Whirl,
    pub speed_rpm: Vec<f64>,
    pub freq_hz: Vec<f64>,
}

/// A crossing of a mode with an excitation line.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    pub speed_rpm: f64,
    pub freq_hz: f64,
    pub whirl: Whirl,
    pub label: String,
}

/// A Campbell diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellPlot {
    pub title: String,
    pub curves: Vec<CampbellCurve>,
    /// Excitation orders drawn as lines f = order · n/60 (default `[1.0]`).
    pub orders: Vec<f64>,
    /// Crossings to mark; `None`: computed from the curves and the 1X line by linear
    /// interpolation ([`campbell_crossings`]).
    pub crossings: Option<Vec<Crossing>>,
    /// Upper frequency limit (Hz); default: 5 % above the highest curve.
    pub max_freq_hz: Option<f64>,
    pub size: (u32, u32),
}

impl CampbellPlot {
    pub fn new(title: impl Into<String>, curves: Vec<CampbellCurve>) -> Self {
        CampbellPlot {
            title: title.into(),
            curves,
            orders: vec![1.0],
            crossings: None,
            max_freq_hz: None,
            size: (1200, 800),
        }
    }
}

/// Crossings of every curve with the line f = order · n/60, by linear interpolation between
/// consecutive samples (sign change of f_mode − f_excitation), labelled `"<n> r/min"`.
pub fn campbell_crossings(curves: &[CampbellCurve], order: f64) -> Vec<Crossing> {
    let mut out = Vec::new();
    for c in curves {
        for i in 1..c.speed_rpm.len().min(c.freq_hz.len()) {
            let (n0, n1) = (c.speed_rpm[i - 1], c.speed_rpm[i]);
            let d0 = c.freq_hz[i - 1] - order * n0 / 60.0;
            let d1 = c.freq_hz[i] - order * n1 / 60.0;
            if !(d0.is_finite() && d1.is_finite()) {
                continue;
            }
            if (d0 > 0.0 && d1 <= 0.0) || (d0 < 0.0 && d1 >= 0.0) || (d0 == 0.0 && i == 1) {
                let t = if d0 == d1 { 0.0 } else { d0 / (d0 - d1) };
                let n = n0 + t * (n1 - n0);
                out.push(Crossing {
                    speed_rpm: n,
                    freq_hz: order * n / 60.0,
                    whirl: c.whirl,
                    label: format!("{:.0} r/min", n),
                });
            }
        }
    }
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    out
}

/// Draw a Campbell diagram into `<stem>.svg` and `<stem>.png`.
pub fn campbell(stem: &Path, plot: &CampbellPlot) -> Result<FigureFiles> {
    let f = "campbell";
    check_nonempty(f, "the list of curves", plot.curves.len())?;
    for c in &plot.curves {
        let what = format!("curve `{}`", c.label);
        check_nonempty(f, &what, c.speed_rpm.len())?;
        check_same_len(f, &what, c.speed_rpm.len(), c.freq_hz.len())?;
        check_finite(f, &format!("{what} speed"), &c.speed_rpm)?;
        check_finite(f, &format!("{what} frequency"), &c.freq_hz)?;
    }
    check_finite(f, "orders", &plot.orders)?;
    if let Some(cr) = &plot.crossings {
        for c in cr {
            check_finite(f, "crossing", &[c.speed_rpm, c.freq_hz])?;
        }
    }
    if let Some(m) = plot.max_freq_hz {
        if !(m.is_finite() && m > 0.0) {
            return Err(Error::input(format!(
                "{f}: max_freq_hz must be positive, got {m}"
            )));
        }
    }
    render(stem, plot)
}

/// Fraction of the axes' width and height the legend box takes.
const LEGEND_W: f64 = 0.36;
const LEGEND_H: f64 = 0.32;

/// True when some corner of the axes `n_lo..n_hi × f_lo..f_hi` is free of curves and of the
/// excitation lines, room for the legend.
fn legend_corner_is_free(plot: &CampbellPlot, n_lo: f64, n_hi: f64, f_lo: f64, f_hi: f64) -> bool {
    let nrm = |x: f64, y: f64| ((x - n_lo) / (n_hi - n_lo), (y - f_lo) / (f_hi - f_lo));
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for c in &plot.curves {
        let line: Vec<(f64, f64)> = c
            .speed_rpm
            .iter()
            .zip(&c.freq_hz)
            .map(|(&n, &f)| nrm(n, f))
            .collect();
        pts.extend(crate::plot::line::densify(&line));
    }
    for &o in plot.orders.iter().filter(|o| **o > 0.0) {
        let n0 = n_lo.max(0.0);
        let line = [nrm(n0, o * n0 / 60.0), nrm(n_hi, o * n_hi / 60.0)];
        pts.extend(crate::plot::line::densify(&line));
    }
    let corner = crate::plot::line::best_corner(&pts, LEGEND_W, LEGEND_H);
    crate::plot::line::corner_count(&pts, corner, LEGEND_W, LEGEND_H) == 0
}

fn whirl_style(w: Whirl) -> (RGBColor, bool, &'static str) {
    match w {
        Whirl::Forward => (BLUE, false, "Forward whirl"),
        Whirl::Backward => (VERMILLION, true, "Backward whirl"),
        Whirl::Other => (GREY, false, "Planar mode (no whirl)"),
    }
}

impl Figure for CampbellPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let (n_lo, n_hi) =
            min_max(self.curves.iter().flat_map(|c| c.speed_rpm.iter())).unwrap_or((0.0, 1.0));
        let (n_lo, n_hi) = if n_hi > n_lo {
            (n_lo.min(0.0), n_hi)
        } else {
            padded(n_lo, n_hi, 0.0)
        };
        let f_max_data = min_max(self.curves.iter().flat_map(|c| c.freq_hz.iter()))
            .map(|(_, b)| b)
            .unwrap_or(1.0);
        let f_lo = 0.0f64.min(
            min_max(self.curves.iter().flat_map(|c| c.freq_hz.iter()))
                .map(|(a, _)| a)
                .unwrap_or(0.0),
        );
        let f_hi = self.max_freq_hz.unwrap_or_else(|| {
            let f_hi = if f_max_data > 0.0 {
                1.05 * f_max_data
            } else {
                1.0
            };
            // Curves that fill every corner would lie under the legend: raise the top so the
            // curves stay in the lower part and the legend has a free upper corner.
            if legend_corner_is_free(self, n_lo, n_hi, f_lo, f_hi) {
                f_hi
            } else {
                f_lo + (f_max_data - f_lo) / (1.0 - LEGEND_H - 0.04)
            }
        });
        let xdec = tick_decimals(n_hi - n_lo);
        let ydec = tick_decimals(f_hi - f_lo);
        let right_labels = self.curves.iter().any(|c| !c.label.is_empty());
        let mut ch = ChartBuilder::on(&body)
            .margin_left(10)
            .margin_right(if right_labels { 70 } else { 30 })
            .margin_top(8)
            .margin_bottom(4)
            .x_label_area_size(s.tick * 2 + s.label + 20)
            .y_label_area_size(y_label_area((f_lo, f_hi), ydec, &s))
            .build_cartesian_2d(n_lo..n_hi, f_lo..f_hi)?;
        ch.configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(GRID)
            .axis_style(BLACK.stroke_width(1))
            .x_label_formatter(&|v| fmt_tick(*v, xdec))
            .y_label_formatter(&|v| fmt_tick(*v, ydec))
            .x_labels(9)
            .y_labels(8)
            .label_style(font(s.tick))
            .axis_desc_style(font(s.label))
            .x_desc("Speed (r/min)")
            .y_desc("Natural frequency (Hz)")
            .draw()?;
        // Excitation lines (clipped to the plot by the pen).
        let mut norm: Vec<(f64, f64)> = Vec::new();
        let nrm = |x: f64, y: f64| ((x - n_lo) / (n_hi - n_lo), (y - f_lo) / (f_hi - f_lo));
        for (k, &o) in self.orders.iter().enumerate() {
            if o <= 0.0 {
                continue;
            }
            let n0 = n_lo.max(0.0);
            let n_end = n_hi.min(60.0 * f_hi / o);
            let color = if k == 0 { BLACK } else { GREY };
            let dashed = k > 0;
            stroke_data(
                &ch,
                [(n0, o * n0 / 60.0), (n_hi, o * n_hi / 60.0)],
                color,
                2,
                dashed.then_some((4.0, 5.0)),
                tgt,
            )?;
            for i in 0..=20 {
                let n = n0 + (n_end - n0) * i as f64 / 20.0;
                norm.push(nrm(n, o * n / 60.0));
            }
            let label = crate::plot::spectrum::order_label(o);
            ch.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(label.clone())
                .legend(move |(x, y)| {
                    let [a, b] = crate::plot::line::legend_segments(dashed);
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(a.0, 0), (a.1, 0)], color.stroke_width(2))
                        + PathElement::new(vec![(b.0, 0), (b.1, 0)], color.stroke_width(2))
                });
            // Name the line at its end, inside the plot.
            // Leaving through the right edge: above-left of the end (clear of the rising
            // line); through the top: right of the end.
            let (h, v, txt) = if n_end >= n_hi {
                (HPos::Right, VPos::Bottom, format!("{label} "))
            } else {
                (HPos::Left, VPos::Top, format!("  {label}"))
            };
            ch.draw_series(std::iter::once(Text::new(
                txt,
                (n_end, o * n_end / 60.0),
                font_at(s.annotation, h, v),
            )))?;
        }
        let mut seen = [false; 3];
        let mut ends: Vec<(f64, f64, String, RGBColor)> = Vec::new();
        for c in &self.curves {
            let (color, dashed, name) = whirl_style(c.whirl);
            let pts: Vec<(f64, f64)> = c
                .speed_rpm
                .iter()
                .copied()
                .zip(c.freq_hz.iter().copied())
                .collect();
            norm.extend(pts.iter().map(|&(x, y)| nrm(x, y)));
            stroke_data(
                &ch,
                pts.clone(),
                color,
                3,
                dashed.then_some((12.0, 6.0)),
                tgt,
            )?;
            let idx = c.whirl as usize;
            if !seen[idx] {
                seen[idx] = true;
                ch.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                    .label(name)
                    .legend(move |(x, y)| {
                        let [a, b] = crate::plot::line::legend_segments(dashed);
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(a.0, 0), (a.1, 0)], color.stroke_width(3))
                            + PathElement::new(vec![(b.0, 0), (b.1, 0)], color.stroke_width(3))
                    });
            }
            if let Some(&(xe, ye)) = pts.last() {
                if !c.label.is_empty() && ye <= f_hi && ye >= f_lo {
                    ends.push((xe, ye, c.label.clone(), color));
                }
            }
        }
        // Curve labels at the right end, pushed apart vertically.
        ends.sort_by(|a, b| a.1.total_cmp(&b.1));
        let min_gap = (f_hi - f_lo) * (s.annotation as f64 + 4.0)
            / ch.plotting_area().dim_in_pixel().1.max(1) as f64;
        let mut last_y = f64::NEG_INFINITY;
        for (xe, ye, label, color) in ends {
            let y = ye.max(last_y + min_gap);
            last_y = y;
            ch.draw_series(std::iter::once(Text::new(
                format!(" {label}"),
                (xe, y),
                (FONT, s.annotation).into_font().color(&color).pos(
                    plotters::style::text_anchor::Pos::new(HPos::Left, VPos::Center),
                ),
            )))?;
        }
        let crossings = self
            .crossings
            .clone()
            .unwrap_or_else(|| campbell_crossings(&self.curves, 1.0));
        let any_forward = crossings.iter().any(|c| c.whirl != Whirl::Backward);
        let mut first = [true; 2];
        let (pw, ph) = ch.plotting_area().dim_in_pixel();
        let (dx, dy) = (
            10.0 * (n_hi - n_lo) / pw.max(1) as f64,
            8.0 * (f_hi - f_lo) / ph.max(1) as f64,
        );
        // What a crossing label must not cover: every curve and excitation line, densified
        // per line (finer than the label's height).
        let step = 0.4 * s.annotation as f64 / ph.max(1) as f64;
        let mut obstacles: Vec<(f64, f64)> = Vec::new();
        for c in &self.curves {
            let pts: Vec<(f64, f64)> = c
                .speed_rpm
                .iter()
                .zip(&c.freq_hz)
                .map(|(&x, &y)| nrm(x, y))
                .collect();
            obstacles.extend(crate::plot::line::densify_fine(&pts, step));
        }
        for &o in self.orders.iter().filter(|&&o| o > 0.0) {
            let n0 = n_lo.max(0.0);
            let ends = [nrm(n0, o * n0 / 60.0), nrm(n_hi, o * n_hi / 60.0)];
            obstacles.extend(crate::plot::line::densify_fine(&ends, step));
        }
        // Label boxes placed so far, normalised (x0, y0, x1, y1), plus every marker as a
        // point box, so no label covers another crossing's marker.
        let mut placed: Vec<(f64, f64, f64, f64)> = crossings
            .iter()
            .map(|c| {
                let (x, y) = nrm(c.speed_rpm, c.freq_hz);
                let (rx, ry) = (7.0 / pw.max(1) as f64, 7.0 / ph.max(1) as f64);
                (x - rx, y - ry, x + rx, y + ry)
            })
            .collect();
        for c in crossings.iter() {
            if c.freq_hz > f_hi || c.freq_hz < f_lo {
                continue;
            }
            let backward = c.whirl == Whirl::Backward;
            let style = if backward {
                BLACK.stroke_width(2)
            } else {
                BLACK.filled()
            };
            ch.draw_series(std::iter::once(Circle::new(
                (c.speed_rpm, c.freq_hz),
                7,
                style,
            )))?;
            let k = backward as usize;
            if first[k] {
                first[k] = false;
                let a = ch.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?;
                if backward {
                    a.label("Backward crossing")
                        .legend(|(x, y)| Circle::new((x + 14, y), 7, BLACK.stroke_width(2)));
                } else {
                    a.label("Critical speed (1X crossing)")
                        .legend(|(x, y)| Circle::new((x + 14, y), 7, BLACK.filled()));
                }
            }
            // Label forward crossings (the ones unbalance excites) in the free quadrant
            // around the marker: the one whose box meets the fewest drawn curves, markers
            // and earlier labels (below-right first, where the rising 1X leaves room).
            if !backward || !any_forward {
                let (ax, ay) = nrm(c.speed_rpm, c.freq_hz);
                let bw = text_width(&c.label, s.annotation) as f64 / pw.max(1) as f64;
                let bh = 1.3 * s.annotation as f64 / ph.max(1) as f64;
                let (ox, oy) = (dx / (n_hi - n_lo), dy / (f_hi - f_lo));
                let q = free_quadrant((ax, ay), (ox, oy), (bw, bh), &obstacles, &placed);
                let (hp, vp) = q.anchor();
                let (sx, sy) = q.signs();
                ch.draw_series(std::iter::once(Text::new(
                    c.label.clone(),
                    (c.speed_rpm + sx * dx, c.freq_hz + sy * dy),
                    font_at(s.annotation, hp, vp),
                )))?;
                let b = q.label_box((ax, ay), (ox, oy), (bw, bh));
                placed.push(b);
                // The legend keeps clear of the label too.
                norm.extend([(b.0, b.1), (b.2, b.1), (b.0, b.3), (b.2, b.3)]);
                norm.push(((b.0 + b.2) / 2.0, (b.1 + b.3) / 2.0));
            }
        }
        let corner =
            crate::plot::line::best_corner(&crate::plot::line::densify(&norm), LEGEND_W, LEGEND_H);
        ch.configure_series_labels()
            .position(corner.pos())
            .margin(12)
            .legend_area_size(36)
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT_GREY)
            .label_font(font(s.legend))
            .draw()?;
        Ok(())
    }
}

/// A label's side of its marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quadrant {
    BelowRight,
    AboveLeft,
    BelowLeft,
    AboveRight,
}

impl Quadrant {
    const ALL: [Quadrant; 4] = [
        Quadrant::BelowRight,
        Quadrant::AboveLeft,
        Quadrant::BelowLeft,
        Quadrant::AboveRight,
    ];

    /// Signs of the offset from the marker, (x, y) with y up.
    fn signs(self) -> (f64, f64) {
        match self {
            Quadrant::BelowRight => (1.0, -1.0),
            Quadrant::AboveLeft => (-1.0, 1.0),
            Quadrant::BelowLeft => (-1.0, -1.0),
            Quadrant::AboveRight => (1.0, 1.0),
        }
    }

    /// The text anchor that grows the text away from the marker.
    fn anchor(self) -> (HPos, VPos) {
        let (sx, sy) = self.signs();
        (
            if sx > 0.0 { HPos::Left } else { HPos::Right },
            if sy > 0.0 { VPos::Bottom } else { VPos::Top },
        )
    }

    /// The label's box (x0, y0, x1, y1) in normalised plot units for a marker at `a`,
    /// offset `o` and box size `b`.
    fn label_box(self, a: (f64, f64), o: (f64, f64), b: (f64, f64)) -> (f64, f64, f64, f64) {
        let (sx, sy) = self.signs();
        let (x, y) = (a.0 + sx * o.0, a.1 + sy * o.1);
        let (x0, x1) = if sx > 0.0 { (x, x + b.0) } else { (x - b.0, x) };
        let (y0, y1) = if sy > 0.0 { (y, y + b.1) } else { (y - b.1, y) };
        (x0, y0, x1, y1)
    }
}

/// The quadrant around a marker at `a` whose label box meets the fewest `obstacles`
/// (normalised curve points) and earlier `placed` boxes; a box leaving the plot counts as
/// blocked. Ties keep the order of [`Quadrant::ALL`].
fn free_quadrant(
    a: (f64, f64),
    o: (f64, f64),
    b: (f64, f64),
    obstacles: &[(f64, f64)],
    placed: &[(f64, f64, f64, f64)],
) -> Quadrant {
    let cost = |q: Quadrant| -> usize {
        let (x0, y0, x1, y1) = q.label_box(a, o, b);
        if x0 < 0.0 || y0 < 0.0 || x1 > 1.0 || y1 > 1.0 {
            return usize::MAX / 2;
        }
        let hits = obstacles
            .iter()
            .filter(|(x, y)| *x >= x0 && *x <= x1 && *y >= y0 && *y <= y1)
            .count();
        let clash = placed
            .iter()
            .filter(|p| p.0 < x1 && x0 < p.2 && p.1 < y1 && y0 < p.3)
            .count();
        hits + 1000 * clash
    };
    Quadrant::ALL
        .into_iter()
        .min_by_key(|&q| cost(q))
        .unwrap_or(Quadrant::BelowRight)
}
