//! Strokes in pixel space: clipping to the plot, dashing, and a raster-safe thick pen.
//!
//! Why not plotters' own thick lines: its bitmap backend fills a polygon outlining the whole
//! path, so wherever a path overlaps itself (an orbit traced twice, a min/max-decimated time
//! history, a clipped flat segment) the even-odd fill cancels and the line vanishes. For PNG
//! we therefore draw 1-pixel lines under a small disc of offsets (exact for any path); for
//! SVG one `<polyline>` per run. Both are clipped to the plotting area first, so curves that
//! leave a fixed axis range never spill over the axes.

use crate::plot::render::DResult;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::*;

/// What the drawing is for: vector (SVG) or raster (PNG).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    Svg,
    Png,
}

/// A clipping rectangle in pixels, `x0 ≤ x ≤ x1`, `y0 ≤ y ≤ y1`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Clip {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

/// Pixel coordinates of data points, relative to the chart's plotting area, and the area's
/// own clip rectangle.
pub(crate) fn chart_pixels<'a, DB, X, Y>(
    ch: &ChartContext<'a, DB, Cartesian2d<X, Y>>,
    pts: impl IntoIterator<Item = (X::ValueType, Y::ValueType)>,
) -> (Vec<(f64, f64)>, Clip)
where
    DB: DrawingBackend + 'a,
    X: Ranged,
    Y: Ranged,
{
    let area = ch.plotting_area();
    let (bx, by) = area.get_base_pixel();
    let (w, h) = area.dim_in_pixel();
    let px = pts
        .into_iter()
        .map(|p| {
            let (x, y) = ch.backend_coord(&p);
            ((x - bx) as f64, (y - by) as f64)
        })
        .collect();
    (
        px,
        Clip {
            x0: 0.0,
            y0: 0.0,
            x1: w as f64 - 1.0,
            y1: h as f64 - 1.0,
        },
    )
}

/// Liang–Barsky clip of one segment; None if it lies outside.
fn clip_segment(a: (f64, f64), b: (f64, f64), c: &Clip) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (p, q) in [
        (-dx, a.0 - c.x0),
        (dx, c.x1 - a.0),
        (-dy, a.1 - c.y0),
        (dy, c.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Split a polyline into the runs that lie inside `c`.
pub(crate) fn clip_polyline(pts: &[(f64, f64)], c: &Clip) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    if pts.len() == 1 {
        let p = pts[0];
        if p.0 >= c.x0 && p.0 <= c.x1 && p.1 >= c.y0 && p.1 <= c.y1 {
            runs.push(vec![p]);
        }
        return runs;
    }
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], c) {
            Some((a, b)) => {
                if cur
                    .last()
                    .is_none_or(|l| (l.0 - a.0).abs() > 1e-9 || (l.1 - a.1).abs() > 1e-9)
                {
                    if cur.len() > 1 {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    runs.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        runs.push(cur);
    }
    runs
}

/// Cut a polyline into dashes of `on` pixels separated by `off` pixels.
fn dashes(pts: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = vec![pts[0]];
    let mut drawing = true;
    let mut left = on;
    for w in pts.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while seg > left {
            let t = left / seg;
            let m = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if drawing {
                cur.push(m);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![m];
            }
            drawing = !drawing;
            seg -= left;
            a = m;
            left = if drawing { on } else { off };
        }
        left -= seg;
        if drawing {
            cur.push(b);
        }
    }
    if drawing && cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Offsets of a raster pen of `width` pixels.
fn pen_offsets(width: u32) -> Vec<(i32, i32)> {
    match width {
        0 | 1 => vec![(0, 0)],
        2 => vec![(0, 0), (1, 0), (0, 1), (1, 1)],
        w => {
            let r = w as f64 / 2.0;
            let k = r.ceil() as i32;
            let mut v = Vec::new();
            for dy in -k..=k {
                for dx in -k..=k {
                    if ((dx * dx + dy * dy) as f64) <= r * r {
                        v.push((dx, dy));
                    }
                }
            }
            v
        }
    }
}

/// Split a pixel path so that no horizontal segment runs right to left: plotters-bitmap
/// (0.3.7) fills a one-pixel-wide horizontal line as the rectangle from its first pixel to one
/// past its last, which is empty for a one-pixel step to the left, so a curve drawn leftwards
/// with about one point per pixel vanished. Such segments become two-point paths of their own,
/// reversed.
pub(crate) fn left_to_right(ip: &[(i32, i32)]) -> Vec<Vec<(i32, i32)>> {
    let mut paths: Vec<Vec<(i32, i32)>> = vec![ip[..1].to_vec()];
    for w in ip.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a.1 == b.1 && a.0 > b.0 {
            paths.push(vec![b, a]);
            paths.push(vec![b]);
        } else {
            paths.last_mut().expect("non-empty").push(b);
        }
    }
    paths.retain(|p| p.len() > 1);
    paths
}

/// Stroke `pts` (pixels relative to `area`) clipped to `clip`, solid or dashed (`(on, off)`
/// in pixels).
pub(crate) fn stroke<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pts: &[(f64, f64)],
    clip: &Clip,
    color: RGBColor,
    width: u32,
    dash: Option<(f64, f64)>,
    tgt: Target,
) -> DResult<DB> {
    for run in clip_polyline(pts, clip) {
        let pieces = match dash {
            Some((on, off)) if run.len() > 1 => dashes(&run, on, off),
            _ => vec![run],
        };
        for piece in pieces {
            // Drop consecutive duplicates at pixel resolution.
            let mut ip: Vec<(i32, i32)> = Vec::with_capacity(piece.len());
            for &(x, y) in &piece {
                let p = (x.round() as i32, y.round() as i32);
                if ip.last() != Some(&p) {
                    ip.push(p);
                }
            }
            if ip.len() == 1 {
                ip.push(ip[0]);
            }
            match tgt {
                Target::Svg => {
                    area.draw(&PathElement::new(ip, color.stroke_width(width)))?;
                }
                Target::Png => {
                    for path in left_to_right(&ip) {
                        for (dx, dy) in pen_offsets(width) {
                            let shifted: Vec<(i32, i32)> =
                                path.iter().map(|&(x, y)| (x + dx, y + dy)).collect();
                            area.draw(&PathElement::new(shifted, color.stroke_width(1)))?;
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

/// Stroke data points on a 2-D chart (clipped to its plotting area).
#[allow(clippy::too_many_arguments)]
pub(crate) fn stroke_data<'a, DB, X, Y>(
    ch: &ChartContext<'a, DB, Cartesian2d<X, Y>>,
    pts: impl IntoIterator<Item = (X::ValueType, Y::ValueType)>,
    color: RGBColor,
    width: u32,
    dash: Option<(f64, f64)>,
    tgt: Target,
) -> DResult<DB>
where
    DB: DrawingBackend + 'a,
    X: Ranged,
    Y: Ranged,
{
    let (px, clip) = chart_pixels(ch, pts);
    let area = ch.plotting_area().strip_coord_spec();
    stroke(&area, &px, &clip, color, width, dash, tgt)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A horizontal curve drawn right to left with one point per pixel covers its whole row
    /// in a bitmap (it vanished before `left_to_right`).
    #[test]
    fn leftward_one_pixel_steps_are_drawn() {
        let (w, h) = (64u32, 16u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            let pts: Vec<(f64, f64)> = (0..50).rev().map(|x| (x as f64 + 5.0, 8.0)).collect();
            let clip = Clip {
                x0: 0.0,
                y0: 0.0,
                x1: w as f64 - 1.0,
                y1: h as f64 - 1.0,
            };
            stroke(&root, &pts, &clip, RGBColor(0, 0, 0), 1, None, Target::Png).unwrap();
            root.present().unwrap();
        }
        let dark = (5..55)
            .filter(|&x| buf[((8 * w + x) * 3) as usize] == 0)
            .count();
        assert_eq!(dark, 50);
        // The split keeps every segment, horizontal ones turned left to right.
        let ip = [(3, 1), (2, 1), (1, 1), (1, 2), (0, 2), (4, 3)];
        let paths = left_to_right(&ip);
        let segs: usize = paths.iter().map(|p| p.len() - 1).sum();
        assert_eq!(segs, ip.len() - 1);
        for p in &paths {
            for s in p.windows(2) {
                assert!(s[0].1 != s[1].1 || s[0].0 <= s[1].0, "{p:?}");
            }
        }
    }
}
