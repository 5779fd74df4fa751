//! `spectrum` (amplitude vs order of the running speed, labelled peaks) and `waterfall`
//! (spectrum cascade: one spectrum per parameter value, pseudo-3-D with hidden lines removed).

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

/// Name of a frequency given in orders of the running speed, in the trade's notation:
/// `1X`, `2X`, `1X/2`, `3X/2`, `1X/4`: the fraction k/d with the smallest denominator
/// d ≤ 16 within min(0.01, 1/(4d²)) orders (the tolerance shrinks with d because fractions
/// of large denominators crowd together), `0` for zero, otherwise `1.23X`.
pub fn order_label(order: f64) -> String {
    if !order.is_finite() {
        return String::new();
    }
    if order.abs() < 0.005 {
        return "0".into();
    }
    for d in 1..=16u32 {
        let k = (order * d as f64).round();
        let tol = (0.25 / (d * d) as f64).min(0.01);
        if k != 0.0 && (order - k / d as f64).abs() < tol {
            // Reduced fraction by construction (smallest d first).
            return if d == 1 {
                format!("{}X", k as i64)
            } else {
                format!("{}X/{}", k as i64, d)
            };
        }
    }
    format!("{order:.2}X")
}

/// Which peaks of a spectrum to label.
#[derive(Debug, Clone, PartialEq)]
pub enum Peaks {
    /// No labels.
    None,
    /// Up to `max` local maxima of at least `min_rel` times the largest amplitude, labelled
    /// with [`order_label`].
    Auto { max: usize, min_rel: f64 },
    /// Labels at given orders: `(order, text)`.
    Given(Vec<(f64, String)>),
}

impl Default for Peaks {
    fn default() -> Self {
        Peaks::Auto {
            max: 8,
            min_rel: 0.03,
        }
    }
}

/// An amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumPlot {
    pub title: String,
    /// Frequencies in orders of the running speed (f / f_rot).
    pub order: Vec<f64>,
    /// One-sided amplitudes, e.g. µm.
    pub amplitude: Vec<f64>,
    pub y_label: String,
    /// Draw stems (one vertical line per bin) instead of a line.
    pub stems: bool,
    pub peaks: Peaks,
    /// Right end of the order axis (default: the data's).
    pub max_order: Option<f64>,
    pub size: (u32, u32),
}

impl SpectrumPlot {
    pub fn new(title: impl Into<String>, order: Vec<f64>, amplitude: Vec<f64>) -> Self {
        SpectrumPlot {
            title: title.into(),
            order,
            amplitude,
            y_label: "Amplitude (µm)".into(),
            stems: false,
            peaks: Peaks::default(),
            max_order: None,
            size: (1200, 700),
        }
    }
}

pub const ORDER_AXIS: &str = "Frequency (orders of running speed, 1X)";

fn check_spectrum(f: &str, what: &str, order: &[f64], amp: &[f64]) -> Result<()> {
    check_nonempty(f, what, order.len())?;
    check_same_len(f, what, order.len(), amp.len())?;
    check_finite(f, &format!("{what} order"), order)?;
    check_finite(f, &format!("{what} amplitude"), amp)?;
    Ok(())
}

/// Local maxima ≥ `min_rel`·max, strongest first, at most `max`, at least 0.04 orders apart.
pub(crate) fn find_peaks(order: &[f64], amp: &[f64], max: usize, min_rel: f64) -> Vec<usize> {
    let top = amp.iter().cloned().fold(0.0f64, f64::max);
    if top <= 0.0 {
        return vec![];
    }
    let n = amp.len();
    let mut cand: Vec<usize> = (0..n)
        .filter(|&i| {
            let l = if i > 0 { amp[i - 1] } else { f64::NEG_INFINITY };
            let r = if i + 1 < n {
                amp[i + 1]
            } else {
                f64::NEG_INFINITY
            };
            amp[i] >= l && amp[i] > r && amp[i] >= min_rel * top
        })
        .collect();
    cand.sort_by(|&a, &b| amp[b].total_cmp(&amp[a]));
    let mut out: Vec<usize> = Vec::new();
    for i in cand {
        if out.len() >= max {
            break;
        }
        if out.iter().all(|&j| (order[j] - order[i]).abs() > 0.04) {
            out.push(i);
        }
    }
    out
}

/// Draw a spectrum into `<stem>.svg` and `<stem>.png`.
pub fn spectrum(stem: &Path, plot: &SpectrumPlot) -> Result<FigureFiles> {
    let f = "spectrum";
    check_spectrum(f, "spectrum", &plot.order, &plot.amplitude)?;
    if let Peaks::Given(g) = &plot.peaks {
        check_finite(f, "peak orders", &g.iter().map(|p| p.0).collect::<Vec<_>>())?;
    }
    render(stem, plot)
}

impl Figure for SpectrumPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let (o_lo, o_hi) = min_max(&self.order).unwrap_or((0.0, 1.0));
        let o_lo = o_lo.min(0.0);
        let o_hi = self.max_order.unwrap_or(o_hi);
        let (o_lo, o_hi) = if o_hi > o_lo {
            (o_lo, o_hi)
        } else {
            padded(o_lo, o_hi, 0.0)
        };
        let a_hi = min_max(&self.amplitude).map(|p| p.1).unwrap_or(1.0);
        let a_lo = min_max(&self.amplitude)
            .map(|p| p.0.min(0.0))
            .unwrap_or(0.0);
        // Headroom for peak labels.
        let (a_lo, a_hi) = if a_hi > a_lo {
            (a_lo, a_hi + 0.12 * (a_hi - a_lo))
        } else {
            padded(a_lo, a_hi, 0.0)
        };
        let ydec = tick_decimals(a_hi - a_lo);
        let mut ch = ChartBuilder::on(&body)
            .margin_left(10)
            .margin_right(30)
            .margin_top(8)
            .margin_bottom(4)
            .x_label_area_size(s.tick * 2 + s.label + 20)
            .y_label_area_size(y_label_area((a_lo, a_hi), ydec, &s))
            .build_cartesian_2d(o_lo..o_hi, a_lo..a_hi)?;
        let span = o_hi - o_lo;
        let integer_ticks = span <= 12.0;
        let xdec = tick_decimals(span);
        ch.configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(GRID)
            .axis_style(BLACK.stroke_width(1))
            .x_label_formatter(&|v| {
                if integer_ticks && (v - v.round()).abs() < 1e-9 {
                    order_label(*v)
                } else {
                    fmt_tick(*v, xdec)
                }
            })
            .y_label_formatter(&|v| fmt_tick(*v, ydec))
            .x_labels(if integer_ticks {
                (span.ceil() as usize + 1).max(2)
            } else {
                10
            })
            .y_labels(7)
            .label_style(font(s.tick))
            .axis_desc_style(font(s.label))
            .x_desc(ORDER_AXIS)
            .y_desc(self.y_label.clone())
            .draw()?;
        let (pw, ph) = ch.plotting_area().dim_in_pixel();
        let keep: Vec<usize> = (0..self.order.len())
            .filter(|&i| self.order[i] >= o_lo && self.order[i] <= o_hi)
            .collect();
        let ox: Vec<f64> = keep.iter().map(|&i| self.order[i]).collect();
        let oy: Vec<f64> = keep.iter().map(|&i| self.amplitude[i]).collect();
        if self.stems {
            ch.draw_series(
                ox.iter()
                    .zip(&oy)
                    .map(|(&x, &y)| PathElement::new(vec![(x, 0.0), (x, y)], BLUE.stroke_width(2))),
            )?;
            ch.draw_series(
                ox.iter()
                    .zip(&oy)
                    .map(|(&x, &y)| Circle::new((x, y), 3, BLUE.filled())),
            )?;
        } else {
            stroke_data(&ch, decimate(&ox, &oy, pw as usize), BLUE, 2, None, tgt)?;
        }
        let labels: Vec<(f64, f64, String)> = match &self.peaks {
            Peaks::None => vec![],
            Peaks::Auto { max, min_rel } => find_peaks(&ox, &oy, *max, *min_rel)
                .into_iter()
                .map(|i| (ox[i], oy[i], order_label(ox[i])))
                .collect(),
            Peaks::Given(g) => g
                .iter()
                .filter(|(o, _)| *o >= o_lo && *o <= o_hi)
                .map(|(o, t)| {
                    // Height: the largest amplitude within ±0.02 orders.
                    let y = ox
                        .iter()
                        .zip(&oy)
                        .filter(|(x, _)| (**x - o).abs() <= 0.02)
                        .map(|(_, y)| *y)
                        .fold(0.0f64, f64::max);
                    (*o, y, t.clone())
                })
                .collect(),
        };
        // Skip labels whose boxes would overlap a stronger one's.
        let px_per_x = pw as f64 / (o_hi - o_lo);
        let px_per_y = ph as f64 / (a_hi - a_lo);
        let mut boxes: Vec<(f64, f64, f64, f64)> = Vec::new();
        for (x, y, t) in labels {
            let w = text_width(&t, s.annotation) as f64 + 6.0;
            let cx = (x - o_lo) * px_per_x;
            let cy = (y - a_lo) * px_per_y + 6.0;
            let b = (
                cx - w / 2.0,
                cx + w / 2.0,
                cy,
                cy + s.annotation as f64 + 4.0,
            );
            if boxes
                .iter()
                .any(|o| b.0 < o.1 && o.0 < b.1 && b.2 < o.3 && o.2 < b.3)
            {
                continue;
            }
            boxes.push(b);
            ch.draw_series(std::iter::once(Text::new(
                t,
                (x, y + 6.0 / px_per_y),
                font_at(s.annotation, HPos::Center, VPos::Bottom),
            )))?;
        }
        Ok(())
    }
}

/// One spectrum of a cascade.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallLine {
    /// Label at the line's right end, e.g. `"λ = 3"`.
    pub label: String,
    pub order: Vec<f64>,
    pub amplitude: Vec<f64>,
}

/// A spectrum cascade: lines from front (first) to back (last).
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallPlot {
    pub title: String,
    pub lines: Vec<WaterfallLine>,
    /// Name of the parameter axis, e.g. `"λ = log₁₀(k_b1/2)"`.
    pub param_label: String,
    pub z_label: String,
    /// Right end of the order axis (default: the largest order in the data).
    pub max_order: Option<f64>,
    /// Name of the horizontal axis when it is not in orders (e.g. `"frequency (Hz)"`): the
    /// `order` data are then plain values, ticked with numbers. Default `None` (orders).
    pub x_axis: Option<String>,
    /// Amplitude ceiling; larger values are clipped (default: the largest amplitude).
    pub z_max: Option<f64>,
    pub size: (u32, u32),
}

impl WaterfallPlot {
    pub fn new(
        title: impl Into<String>,
        param_label: impl Into<String>,
        lines: Vec<WaterfallLine>,
    ) -> Self {
        WaterfallPlot {
            title: title.into(),
            lines,
            param_label: param_label.into(),
            z_label: "Amplitude (µm)".into(),
            max_order: None,
            x_axis: None,
            z_max: None,
            size: (1200, 900),
        }
    }
}

/// Draw a spectrum cascade into `<stem>.svg` and `<stem>.png`.
///
/// Oblique projection: the order axis runs along the front edge, the parameter recedes up and
/// to the right (first line in front), amplitude is vertical on one common scale. Lines are
/// drawn back to front, each over a white fill, so nearer lines hide the ones behind.
pub fn waterfall(stem: &Path, plot: &WaterfallPlot) -> Result<FigureFiles> {
    let f = "waterfall";
    check_nonempty(f, "the list of lines", plot.lines.len())?;
    for l in &plot.lines {
        check_spectrum(f, &format!("line `{}`", l.label), &l.order, &l.amplitude)?;
    }
    if let Some(z) = plot.z_max {
        if !(z.is_finite() && z > 0.0) {
            return Err(Error::input(format!(
                "{f}: z_max must be positive, got {z}"
            )));
        }
    }
    render(stem, plot)
}

impl Figure for WaterfallPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let (w, h) = body.dim_in_pixel();
        let (w, h) = (w as f64, h as f64);
        let n = self.lines.len();
        let o_max_data = min_max(self.lines.iter().flat_map(|l| l.order.iter()))
            .map(|p| p.1)
            .unwrap_or(1.0);
        let o_lo = min_max(self.lines.iter().flat_map(|l| l.order.iter()))
            .map(|p| p.0.min(0.0))
            .unwrap_or(0.0);
        let mut o_hi = self.max_order.unwrap_or(o_max_data);
        if o_hi <= o_lo {
            o_hi = o_lo + 1.0;
        }
        let z_data = min_max(self.lines.iter().flat_map(|l| l.amplitude.iter()))
            .map(|p| p.1)
            .unwrap_or(1.0);
        let z_hi = self
            .z_max
            .unwrap_or(if z_data > 0.0 { z_data } else { 1.0 });
        let zdec = tick_decimals(z_hi);
        let label_w = self
            .lines
            .iter()
            .map(|l| text_width(&l.label, s.annotation))
            .max()
            .unwrap_or(40)
            .max(text_width(&self.param_label, s.label) / 2) as f64;
        let left = (text_width(&fmt_tick(z_hi, zdec), s.tick) + s.label + 30) as f64;
        let right = label_w + 30.0;
        let top = 20.0 + s.label as f64;
        let bottom = (s.tick * 2 + s.label + 24) as f64;
        let depth_x = if n > 1 {
            0.22 * (w - left - right)
        } else {
            0.0
        };
        let depth_y = if n > 1 {
            0.50 * (h - top - bottom)
        } else {
            0.0
        };
        let front_w = w - left - right - depth_x;
        let z_h = h - top - bottom - depth_y;
        let y0 = h - bottom;
        let t_of = |i: usize| {
            if n > 1 {
                i as f64 / (n - 1) as f64
            } else {
                0.0
            }
        };
        let px = |o: f64, i: usize| left + (o - o_lo) / (o_hi - o_lo) * front_w + t_of(i) * depth_x;
        let py = |z: f64, i: usize| y0 - t_of(i) * depth_y - z.clamp(0.0, z_hi) / z_hi * z_h;
        let p = |x: f64, y: f64| (x.round() as i32, y.round() as i32);

        // Floor: outline and order grid lines receding in depth.
        let span = o_hi - o_lo;
        let step = if self.x_axis.is_some() {
            nice_step(span / 8.0)
        } else if span <= 3.0 {
            0.5
        } else if span <= 12.0 {
            1.0
        } else {
            (span / 10.0).ceil()
        };
        let mut o = (o_lo / step).ceil() * step;
        let mut ticks = Vec::new();
        while o <= o_hi + 1e-9 {
            ticks.push(o);
            o += step;
        }
        for &t in &ticks {
            body.draw(&PathElement::new(
                vec![p(px(t, 0), py(0.0, 0)), p(px(t, n - 1), py(0.0, n - 1))],
                GRID.stroke_width(1),
            ))?;
        }
        // Amplitude axis at the front left, with a faint back-wall edge.
        body.draw(&PathElement::new(
            vec![p(left, y0), p(left, y0 - z_h)],
            BLACK.stroke_width(1),
        ))?;
        body.draw(&PathElement::new(
            vec![p(left, y0), p(left + depth_x, y0 - depth_y)],
            GREY.stroke_width(1),
        ))?;
        let zstep = nice_step(z_hi / 5.0);
        let mut z = 0.0;
        while z <= z_hi * (1.0 + 1e-9) {
            let y = py(z, 0);
            body.draw(&PathElement::new(
                vec![p(left - 6.0, y), p(left, y)],
                BLACK.stroke_width(1),
            ))?;
            body.draw(&Text::new(
                fmt_tick(z, tick_decimals(zstep * 8.0)),
                p(left - 9.0, y),
                font_at(s.tick, HPos::Right, VPos::Center),
            ))?;
            z += zstep;
        }
        body.draw(&Text::new(
            self.z_label.clone(),
            p(
                left - (text_width(&fmt_tick(z_hi, zdec), s.tick) as f64) - 22.0,
                y0 - z_h / 2.0,
            ),
            font_at(s.label, HPos::Center, VPos::Center).transform(FontTransform::Rotate270),
        ))?;
        // Spectra, back to front.
        let buckets = front_w.max(50.0) as usize;
        for i in (0..n).rev() {
            let l = &self.lines[i];
            let idx: Vec<usize> = (0..l.order.len())
                .filter(|&k| l.order[k] >= o_lo && l.order[k] <= o_hi)
                .collect();
            let xs: Vec<f64> = idx.iter().map(|&k| l.order[k]).collect();
            let zs: Vec<f64> = idx.iter().map(|&k| l.amplitude[k]).collect();
            let pts: Vec<(i32, i32)> = decimate(&xs, &zs, buckets)
                .into_iter()
                .map(|(o, z)| p(px(o, i), py(z, i)))
                .collect();
            let base_l = p(px(o_lo, i), py(0.0, i));
            let base_r = p(px(o_hi, i), py(0.0, i));
            let mut poly = vec![base_l];
            if let Some(&first) = pts.first() {
                poly.push((first.0, base_l.1));
            }
            poly.extend(pts.iter().copied());
            if let Some(&last) = pts.last() {
                poly.push((last.0, base_r.1));
            }
            poly.push(base_r);
            body.draw(&Polygon::new(poly, WHITE.filled()))?;
            body.draw(&PathElement::new(
                vec![base_l, base_r],
                GREY.stroke_width(1),
            ))?;
            let fpts: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x as f64, y as f64)).collect();
            let clip = Clip {
                x0: 0.0,
                y0: 0.0,
                x1: w,
                y1: h,
            };
            stroke(&body, &fpts, &clip, BLUE, 2, None, tgt)?;
            body.draw(&Text::new(
                l.label.clone(),
                (base_r.0 + 8, base_r.1),
                font_at(s.annotation, HPos::Left, VPos::Center),
            ))?;
        }
        // Order axis along the front edge.
        body.draw(&PathElement::new(
            vec![p(px(o_lo, 0), y0), p(px(o_hi, 0), y0)],
            BLACK.stroke_width(1),
        ))?;
        for &t in &ticks {
            let x = px(t, 0);
            body.draw(&PathElement::new(
                vec![p(x, y0), p(x, y0 + 6.0)],
                BLACK.stroke_width(1),
            ))?;
            let txt = if self.x_axis.is_some() {
                fmt_tick(t, tick_decimals(step * 8.0))
            } else if (t - t.round()).abs() < 1e-9 || step < 1.0 {
                order_label(t)
            } else {
                fmt_tick(t, 1)
            };
            body.draw(&Text::new(
                txt,
                p(x, y0 + 9.0),
                font_at(s.tick, HPos::Center, VPos::Top),
            ))?;
        }
        body.draw(&Text::new(
            self.x_axis.as_deref().unwrap_or(ORDER_AXIS),
            p(left + front_w / 2.0, y0 + s.tick as f64 + 24.0),
            font_at(s.label, HPos::Center, VPos::Top),
        ))?;
        // Parameter axis name above the back line's label.
        // Right-aligned to the figure edge so that long names are never cut off.
        body.draw(&Text::new(
            self.param_label.clone(),
            p(w - 12.0, py(0.0, n - 1) - s.annotation as f64 - 10.0),
            font_at(s.label, HPos::Right, VPos::Bottom),
        ))?;
        Ok(())
    }
}

/// 1, 2 or 5 times a power of ten, at least `x`.
pub(crate) fn nice_step(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(x.log10().floor());
    let m = x / e;
    let k = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    k * e
}
