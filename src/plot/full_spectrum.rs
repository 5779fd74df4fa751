//! `full_spectrum`: the two-sided spectrum of the complex signal `y + i z` — backward whirl
//! (negative orders) on the left, forward whirl (positive orders) on the right, each line the
//! radius of its circle (Goldman & Muszynska 1999).

use crate::error::{Error, Result};
use crate::plot::pen::{stroke_data, Target};
use crate::plot::render::*;
use crate::plot::spectrum::{find_peaks, order_label, ORDER_AXIS};
use crate::plot::style::*;
use crate::plot::style::{BLACK, BLUE};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::path::Path;

/// A full spectrum: `order` runs from negative (backward) to positive (forward).
#[derive(Debug, Clone, PartialEq)]
pub struct FullSpectrumPlot {
    pub title: String,
    /// Orders of the running speed, ascending, negative for backward whirl.
    pub order: Vec<f64>,
    /// Circle radii (e.g. µm).
    pub amplitude: Vec<f64>,
    pub y_label: String,
    /// The axis runs over `−max_order..max_order` (default: the data's).
    pub max_order: Option<f64>,
    pub size: (u32, u32),
}

impl FullSpectrumPlot {
    pub fn new(title: impl Into<String>, order: Vec<f64>, amplitude: Vec<f64>) -> Self {
        FullSpectrumPlot {
            title: title.into(),
            order,
            amplitude,
            y_label: "Circle radius (µm)".into(),
            max_order: None,
            size: (1200, 700),
        }
    }
}

/// Draw a full spectrum into `<stem>.svg` and `<stem>.png`.
pub fn full_spectrum(stem: &Path, plot: &FullSpectrumPlot) -> Result<FigureFiles> {
    let f = "full spectrum";
    check_nonempty(f, "spectrum", plot.order.len())?;
    check_same_len(f, "spectrum", plot.order.len(), plot.amplitude.len())?;
    check_finite(f, "spectrum order", &plot.order)?;
    check_finite(f, "spectrum amplitude", &plot.amplitude)?;
    if plot.order.windows(2).any(|w| w[1] < w[0]) {
        return Err(Error::input(format!("{f}: orders must be ascending")));
    }
    render(stem, plot)
}

fn signed_label(o: f64) -> String {
    order_label(o).replace('-', "\u{2212}")
}

impl Figure for FullSpectrumPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        let data_hi = self.order.iter().fold(0.0f64, |m, o| m.max(o.abs()));
        let o_hi = self.max_order.unwrap_or(data_hi).max(0.5);
        let a_hi = min_max(&self.amplitude).map(|p| p.1).unwrap_or(1.0);
        let a_hi = if a_hi > 0.0 { 1.15 * a_hi } else { 1.0 };
        let ydec = tick_decimals(a_hi);
        let mut ch = ChartBuilder::on(&body)
            .margin_left(10)
            .margin_right(30)
            .margin_top(8)
            .margin_bottom(4)
            .x_label_area_size(s.tick * 2 + s.label + 20)
            .y_label_area_size(y_label_area((0.0, a_hi), ydec, &s))
            .build_cartesian_2d(-o_hi..o_hi, 0.0..a_hi)?;
        let span = 2.0 * o_hi;
        let integer_ticks = span <= 16.0;
        let xdec = tick_decimals(span);
        ch.configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(GRID)
            .axis_style(BLACK.stroke_width(1))
            .x_label_formatter(&|v| {
                if integer_ticks && (v - v.round()).abs() < 1e-9 {
                    signed_label(*v)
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
            .x_desc(format!("{ORDER_AXIS}: backward < 0 < forward"))
            .y_desc(self.y_label.clone())
            .draw()?;
        let (pw, ph) = ch.plotting_area().dim_in_pixel();
        let keep: Vec<usize> = (0..self.order.len())
            .filter(|&i| self.order[i].abs() <= o_hi)
            .collect();
        let ox: Vec<f64> = keep.iter().map(|&i| self.order[i]).collect();
        let oy: Vec<f64> = keep.iter().map(|&i| self.amplitude[i]).collect();
        let split = ox.partition_point(|&o| o < 0.0);
        let half = (pw as usize / 2).max(1);
        let (bx, by) = (
            &ox[..(split + 1).min(ox.len())],
            &oy[..(split + 1).min(oy.len())],
        );
        stroke_data(&ch, decimate(bx, by, half), VERMILLION, 2, None, tgt)?;
        stroke_data(
            &ch,
            decimate(&ox[split..], &oy[split..], half),
            BLUE,
            2,
            None,
            tgt,
        )?;
        // Side captions.
        let cap = |x: f64, text: &str, h: HPos, c: RGBColor| {
            Text::new(
                text.to_string(),
                (x, a_hi * 0.985),
                (FONT, s.legend)
                    .into_font()
                    .color(&c)
                    .pos(plotters::style::text_anchor::Pos::new(h, VPos::Top)),
            )
        };
        ch.draw_series(std::iter::once(cap(
            -o_hi * 0.98,
            "backward whirl",
            HPos::Left,
            VERMILLION,
        )))?;
        ch.draw_series(std::iter::once(cap(
            o_hi * 0.98,
            "forward whirl",
            HPos::Right,
            BLUE,
        )))?;
        // Peak labels, strongest first, skipping overlaps.
        let px_per_x = pw as f64 / span;
        let px_per_y = ph as f64 / a_hi;
        let mut boxes: Vec<(f64, f64, f64, f64)> = Vec::new();
        // The orders of the signature tables first (1X, 1X/2, 2X, 1X/3, 3X), then by height.
        let key = |o: f64| {
            [1.0, 0.5, 2.0, 1.0 / 3.0, 3.0]
                .iter()
                .position(|k| (o.abs() - k).abs() < 1e-9)
                .unwrap_or(usize::MAX)
        };
        let mut peaks = find_peaks(&ox, &oy, 12, 0.03);
        peaks.sort_by_key(|&i| key(ox[i]));
        for i in peaks {
            let t = signed_label(ox[i]);
            let w = text_width(&t, s.annotation) as f64 + 6.0;
            let cx = (ox[i] + o_hi) * px_per_x;
            let cy = oy[i] * px_per_y + 6.0;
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
                (ox[i], oy[i] + 6.0 / px_per_y),
                font_at(s.annotation, HPos::Center, VPos::Bottom),
            )))?;
        }
        Ok(())
    }
}
