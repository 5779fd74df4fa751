//! `polar`: the polar (Nyquist) plot of a tracked order vector through a run-up or coast-down —
//! the complex 1X amplitude `X = Re + i Im` as a curve in its plane at equal axis scales, with
//! the speed written at marks along the curve (a resonance is the loop where the marks spread
//! out, the phase turning through 180°).

use crate::error::{Error, Result};
use crate::plot::pen::{stroke_data, Target};
use crate::plot::render::*;
use crate::plot::style::*;
use crate::plot::style::{BLACK, BLUE};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::path::Path;

/// A polar plot: one curve with speed marks.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarPlot {
    pub title: String,
    /// Real and imaginary parts of the vector, one point per tracked revolution.
    pub re: Vec<f64>,
    pub im: Vec<f64>,
    /// Speed of each point (r/min), for the marks.
    pub speed_rpm: Vec<f64>,
    /// Speeds (r/min) at which a mark with its speed is drawn; default (empty): about 8
    /// evenly spaced round speeds over the run.
    pub marks_rpm: Vec<f64>,
    /// Axis names, e.g. `"Re 1X of y (µm)"`.
    pub x_label: String,
    pub y_label: String,
    /// Parts of a reversing run: `(first point, falling speed)`, in order, the first at 0.
    /// Rising parts are drawn solid blue, falling parts dashed green, with a legend; default
    /// (empty): one curve.
    pub segments: Vec<(usize, bool)>,
    pub size: (u32, u32),
}

impl PolarPlot {
    pub fn new(
        title: impl Into<String>,
        re: Vec<f64>,
        im: Vec<f64>,
        speed_rpm: Vec<f64>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        PolarPlot {
            title: title.into(),
            re,
            im,
            speed_rpm,
            marks_rpm: Vec::new(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            segments: Vec::new(),
            size: (1100, 1000),
        }
    }
}

/// Draw `plot` into `<stem>.svg` and `<stem>.png`.
pub fn polar(stem: &Path, plot: &PolarPlot) -> Result<FigureFiles> {
    let f = "polar";
    check_nonempty(f, "the curve", plot.re.len())?;
    check_same_len(f, "im", plot.re.len(), plot.im.len())?;
    check_same_len(f, "speed_rpm", plot.re.len(), plot.speed_rpm.len())?;
    check_finite(f, "re", &plot.re)?;
    check_finite(f, "im", &plot.im)?;
    check_finite(f, "speed_rpm", &plot.speed_rpm)?;
    check_finite(f, "marks", &plot.marks_rpm)?;
    if plot.re.len() < 2 {
        return Err(Error::input("polar: the curve needs at least 2 points"));
    }
    render(stem, plot)
}

/// The indices of the points nearest to the mark speeds (within the run). By default the marks
/// are spread evenly along the curve's length (a resonance loop, where the vector moves fast,
/// gets most of them; a long run near the origin few), at speeds rounded to 10 r/min.
fn mark_points(p: &PolarPlot) -> Vec<(usize, f64)> {
    let (lo, hi) = min_max(&p.speed_rpm).unwrap_or((0.0, 1.0));
    let arc: Vec<f64> = std::iter::once(0.0)
        .chain((1..p.re.len()).scan(0.0, |acc, k| {
            *acc += (p.re[k] - p.re[k - 1]).hypot(p.im[k] - p.im[k - 1]);
            Some(*acc)
        }))
        .collect();
    let total = arc[arc.len() - 1];
    if p.marks_rpm.is_empty() && total > 0.0 {
        const N: usize = 12;
        let mut out: Vec<(usize, f64)> = Vec::new();
        for m in 0..=N {
            let target = total * m as f64 / N as f64;
            let k = arc.partition_point(|&a| a < target).min(arc.len() - 1);
            if out.last().is_none_or(|l| l.0 != k) {
                out.push((k, (p.speed_rpm[k] / 10.0).round() * 10.0));
            }
        }
        return out;
    }
    let marks: Vec<f64> = if p.marks_rpm.is_empty() {
        let step = super::spectrum::nice_step((hi - lo) / 8.0);
        let mut m = Vec::new();
        let mut s = (lo / step).ceil() * step;
        while s <= hi {
            m.push(s);
            s += step;
        }
        m
    } else {
        p.marks_rpm
            .iter()
            .copied()
            .filter(|&s| s >= lo && s <= hi)
            .collect()
    };
    marks
        .into_iter()
        .filter_map(|s| {
            (0..p.speed_rpm.len())
                .min_by(|&a, &b| {
                    (p.speed_rpm[a] - s)
                        .abs()
                        .total_cmp(&(p.speed_rpm[b] - s).abs())
                })
                .map(|k| (k, s))
        })
        .collect()
}

impl Figure for PolarPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB> {
        let s = SIZES;
        let body = title_band(root, &self.title, &s)?;
        // Equal scales: a square data box around the curve and the origin.
        let (x0, x1) = min_max(self.re.iter().chain([&0.0])).unwrap_or((-1.0, 1.0));
        let (y0, y1) = min_max(self.im.iter().chain([&0.0])).unwrap_or((-1.0, 1.0));
        let (x0, x1) = padded(x0, x1, 0.08);
        let (y0, y1) = padded(y0, y1, 0.08);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let half = 0.5 * (x1 - x0).max(y1 - y0);
        let dec = tick_decimals(2.0 * half);
        let ylab_w = y_label_area((cy - half, cy + half), dec, &s);
        let xlab_h = s.tick * 2 + s.label + 12;
        let build = |xr: (f64, f64), yr: (f64, f64)| {
            ChartBuilder::on(&body)
                .margin_left(10)
                .margin_right(30)
                .margin_top(10)
                .margin_bottom(6)
                .x_label_area_size(xlab_h)
                .y_label_area_size(ylab_w)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        };
        let (pw, ph) = build((0.0, 1.0), (0.0, 1.0))?
            .plotting_area()
            .dim_in_pixel();
        let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
        let upp = (2.0 * half / pw).max(2.0 * half / ph);
        let (hx, hy) = (upp * pw / 2.0, upp * ph / 2.0);
        let mut ch = build((cx - hx, cx + hx), (cy - hy, cy + hy))?;
        ch.configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(GRID)
            .axis_style(BLACK.stroke_width(1))
            .x_label_formatter(&|v| fmt_tick(*v, dec))
            .y_label_formatter(&|v| fmt_tick(*v, dec))
            .x_labels(7)
            .y_labels(7)
            .label_style(font(s.tick))
            .axis_desc_style(font(s.label))
            .x_desc(self.x_label.clone())
            .y_desc(self.y_label.clone())
            .draw()?;
        // Axes through the origin.
        ch.draw_series(std::iter::once(PathElement::new(
            vec![(cx - hx, 0.0), (cx + hx, 0.0)],
            GREY.stroke_width(1),
        )))?;
        ch.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, cy - hy), (0.0, cy + hy)],
            GREY.stroke_width(1),
        )))?;
        let pts: Vec<(f64, f64)> = self
            .re
            .iter()
            .copied()
            .zip(self.im.iter().copied())
            .collect();
        if self.segments.is_empty() {
            stroke_data(&ch, pts.clone(), BLUE, 2, None, tgt)?;
        } else {
            for (j, &(k0, down)) in self.segments.iter().enumerate() {
                // Each part starts on the last point of the one before, so the curve is unbroken.
                let k1 = self.segments.get(j + 1).map_or(pts.len(), |s| s.0 + 1);
                let k0 = k0.saturating_sub(1).min(pts.len());
                let piece = pts[k0..k1.min(pts.len())].to_vec();
                if piece.len() < 2 {
                    continue;
                }
                let (col, dash) = if down {
                    (BLUISH_GREEN, Some((10.0, 6.0)))
                } else {
                    (BLUE, None)
                };
                stroke_data(&ch, piece, col, 2, dash, tgt)?;
            }
        }
        // Start (open circle) and end (filled square) of the run.
        ch.draw_series(std::iter::once(Circle::new(
            pts[0],
            7,
            BLACK.stroke_width(2),
        )))?;
        let last = pts[pts.len() - 1];
        let end_px = ch.backend_coord(&last);
        body.draw(&Rectangle::new(
            [(end_px.0 - 6, end_px.1 - 6), (end_px.0 + 6, end_px.1 + 6)],
            BLACK.filled(),
        ))?;
        // Speed marks, labelled outward from the centre of the box; a label that would overlap
        // one already written is left out (its mark stays).
        let mut placed: Vec<(i32, i32)> = Vec::new();
        for (k, sp) in mark_points(self) {
            let (x, y) = pts[k];
            ch.draw_series(std::iter::once(Circle::new((x, y), 5, VERMILLION.filled())))?;
            let (px, py) = ch.backend_coord(&(x, y));
            if placed
                .iter()
                .any(|&(qx, qy)| (qx - px).abs() < 110 && (qy - py).abs() < 2 * s.annotation as i32)
            {
                continue;
            }
            placed.push((px, py));
            let (ox, oy) = ch.backend_coord(&(cx, cy));
            let right = px >= ox;
            let below = py >= oy;
            body.draw(&Text::new(
                format!("{sp:.0} r/min"),
                (
                    px + if right { 10 } else { -10 },
                    py + if below { 10 } else { -10 },
                ),
                font_at(
                    s.annotation,
                    if right { HPos::Left } else { HPos::Right },
                    if below { VPos::Top } else { VPos::Bottom },
                ),
            ))?;
        }
        // Legend of the end markers.
        let (bw, _) = body.dim_in_pixel();
        body.draw(&Text::new(
            "○ start   ■ end   ● speed marks",
            (bw as i32 - 40, 12),
            font_at(s.annotation, HPos::Right, VPos::Top),
        ))?;
        if !self.segments.is_empty() {
            body.draw(&Text::new(
                "solid blue: run-up   dashed green: coast-down",
                (bw as i32 - 40, 12 + 2 * s.annotation as i32),
                font_at(s.annotation, HPos::Right, VPos::Top),
            ))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_fall_on_round_speeds_inside_the_run() {
        let n = 200;
        let sp: Vec<f64> = (0..n).map(|k| 300.0 + 43.5 * k as f64).collect();
        let p = PolarPlot::new(
            "t",
            vec![0.0; n],
            vec![0.0; n],
            sp.clone(),
            "Re (µm)",
            "Im (µm)",
        );
        let m = mark_points(&p);
        assert!(m.len() >= 4 && m.len() <= 12, "{m:?}");
        for (k, s) in m {
            assert!((sp[k] - s).abs() <= 21.75 + 1e-9);
            assert_eq!(s % 1000.0, 0.0);
        }
    }

    /// Along a curve traversed unevenly in speed (a quarter-turn per tenth of the run at the
    /// end), the default marks fall at equal arc lengths.
    #[test]
    fn default_marks_are_even_along_the_curve() {
        let n = 400;
        let th: Vec<f64> = (0..n)
            .map(|k| std::f64::consts::PI * (k as f64 / (n - 1) as f64).powi(4))
            .collect();
        let p = PolarPlot::new(
            "t",
            th.iter().map(|t| t.cos()).collect(),
            th.iter().map(|t| t.sin()).collect(),
            (0..n).map(|k| 1000.0 + 10.0 * k as f64).collect(),
            "x",
            "y",
        );
        let m = mark_points(&p);
        assert_eq!(m.len(), 13);
        let seg = th[n - 1] - th[n - 2];
        for w in m.windows(2) {
            let d = th[w[1].0] - th[w[0].0];
            assert!((d - std::f64::consts::PI / 12.0).abs() <= seg, "{d}");
        }
    }

    #[test]
    fn bad_data_is_an_input_error() {
        let p = PolarPlot::new(
            "t",
            vec![0.0, f64::NAN],
            vec![0.0, 1.0],
            vec![1.0, 2.0],
            "x",
            "y",
        );
        assert!(polar(Path::new("/tmp/never"), &p).is_err());
    }
}
