//! Rendering machinery shared by all figures: one drawing routine, generic over the backend,
//! run once for SVG and once for PNG; input checks; axis ranges; decimation.

use crate::error::{Error, Result};
use crate::io::atomic::{commit_temp, temp_path_for, write_atomic};
use crate::plot::pen::Target;
use crate::plot::style::{ensure_font, fmt_tick, text_width, Sizes, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The two files of one figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFiles {
    pub svg: PathBuf,
    pub png: PathBuf,
}

/// Drawing errors of backend `DB`.
pub(crate) type DErr<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;
pub(crate) type DResult<DB> = std::result::Result<(), DErr<DB>>;

/// A figure that can draw itself on any backend.
pub(crate) trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, tgt: Target) -> DResult<DB>;
}

fn draw_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(format!("drawing failed: {e}")),
    }
}

/// `<stem>.svg` and `<stem>.png`.
pub fn figure_paths(stem: &Path) -> FigureFiles {
    let name = stem
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    FigureFiles {
        svg: stem.with_file_name(format!("{name}.svg")),
        png: stem.with_file_name(format!("{name}.png")),
    }
}

/// Draw `fig` into `<stem>.svg` and `<stem>.png`, each written atomically.
pub(crate) fn render<F: Figure>(stem: &Path, fig: &F) -> Result<FigureFiles> {
    ensure_font();
    let files = figure_paths(stem);
    if stem.file_name().is_none() {
        return Err(Error::input(format!(
            "figure path `{}` has no file name",
            stem.display()
        )));
    }
    let size = fig.size();
    // SVG: into a string, then atomically to disk.
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(&files.svg, e))?;
        fig.draw(&root, Target::Svg)
            .map_err(|e| draw_err(&files.svg, e))?;
        root.present().map_err(|e| draw_err(&files.svg, e))?;
    }
    write_atomic(&files.svg, svg.as_bytes())?;
    // PNG: the encoder picks the format from the extension, which the temp name keeps.
    let tmp = temp_path_for(&files.png);
    let res = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(&files.png, e))?;
        fig.draw(&root, Target::Png)
            .map_err(|e| draw_err(&files.png, e))?;
        root.present().map_err(|e| draw_err(&files.png, e))?;
        Ok(())
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit_temp(&tmp, &files.png)?;
    if crate::plot::probe::active() {
        crate::plot::probe::push(crate::plot::probe::record(stem, fig));
    }
    Ok(files)
}

/// Error unless every value is finite.
pub(crate) fn check_finite(fig: &str, what: &str, v: &[f64]) -> Result<()> {
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Error::input(format!(
            "{fig}: {what} has a non-finite value ({x}) at index {i}"
        )));
    }
    Ok(())
}

/// Error if `v` is empty.
pub(crate) fn check_nonempty(fig: &str, what: &str, n: usize) -> Result<()> {
    if n == 0 {
        return Err(Error::input(format!("{fig}: {what} is empty")));
    }
    Ok(())
}

pub(crate) fn check_same_len(fig: &str, what: &str, a: usize, b: usize) -> Result<()> {
    if a != b {
        return Err(Error::input(format!(
            "{fig}: {what}: lengths differ ({a} and {b})"
        )));
    }
    Ok(())
}

/// Min and max of finite values (None if there are none).
pub(crate) fn min_max<'a>(v: impl IntoIterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &x in v {
        if x.is_finite() {
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// A displayable range from data limits: padded by `pad` of the span on each side; a range
/// narrower than 1e-6 of the values (constant data, or a periodic Poincaré point repeated with
/// round-off scatter, which would otherwise be blown up into a line of dots) becomes ±5 % of
/// the value (±1 around zero).
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    if span <= 1e-6 * scale || span == 0.0 {
        let h = if scale > 0.0 { 0.05 * scale } else { 1.0 };
        return (lo - h, hi + h);
    }
    (lo - pad * span, hi + pad * span)
}

/// A log-axis range from positive data limits, widened to whole or half decades.
pub(crate) fn log_range(lo: f64, hi: f64) -> (f64, f64) {
    let (mut a, mut b) = (lo.log10(), hi.log10());
    if b - a < 1e-9 {
        a -= 0.5;
        b += 0.5;
    }
    let a = (a * 2.0).floor() / 2.0;
    let b = (b * 2.0).ceil() / 2.0;
    (10f64.powf(a), 10f64.powf(b))
}

/// Reduce a long curve with monotone x to at most ~2·`buckets` points by keeping each
/// bucket's first, min, max and last point (preserves peaks and the envelope).
pub(crate) fn decimate(x: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = x.len();
    let monotone = x.windows(2).all(|w| w[1] >= w[0]);
    if n <= 4 * buckets || !monotone || buckets == 0 {
        return x.iter().copied().zip(y.iter().copied()).collect();
    }
    let (x0, x1) = (x[0], x[n - 1]);
    let w = (x1 - x0) / buckets as f64;
    let mut out = Vec::with_capacity(4 * buckets + 2);
    let mut i = 0;
    while i < n {
        let b = if w > 0.0 {
            (((x[i] - x0) / w) as usize).min(buckets - 1)
        } else {
            0
        };
        let mut j = i;
        let (mut imin, mut imax) = (i, i);
        while j < n {
            let bj = if w > 0.0 {
                (((x[j] - x0) / w) as usize).min(buckets - 1)
            } else {
                0
            };
            if bj != b {
                break;
            }
            if y[j] < y[imin] {
                imin = j;
            }
            if y[j] > y[imax] {
                imax = j;
            }
            j += 1;
        }
        let last = j - 1;
        let mut idx = [i, imin, imax, last];
        idx.sort_unstable();
        let mut prev = usize::MAX;
        for k in idx {
            if k != prev {
                out.push((x[k], y[k]));
                prev = k;
            }
        }
        i = j;
    }
    out
}

/// Width in pixels needed left of a plot for tick labels of a linear axis over `range` plus
/// a rotated axis label.
pub(crate) fn y_label_area(range: (f64, f64), decimals: usize, s: &Sizes) -> u32 {
    let w = [range.0, range.1, 0.5 * (range.0 + range.1)]
        .iter()
        .map(|v| text_width(&fmt_tick(*v, decimals), s.tick))
        .max()
        .unwrap_or(40);
    w + s.label + 22
}

/// Draw a figure title centred in the top band of `area`; returns the area below it.
pub(crate) fn title_band<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    s: &Sizes,
) -> std::result::Result<DrawingArea<DB, Shift>, DErr<DB>> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let h = s.title * 2;
    let (top, rest) = area.split_vertically(h);
    let (w, _) = top.dim_in_pixel();
    // Shrink a long title to fit the canvas (with a margin of one title height each side).
    let room = w.saturating_sub(2 * s.title).max(1);
    let need = super::style::text_width(title, s.title).max(1);
    let px = if need > room {
        // No floor at half size: a title that long would run off the canvas (the figure
        // tests' text extents catch that); 9 px is the least that stays legible.
        (s.title * room / need).max(9)
    } else {
        s.title
    };
    top.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, h as i32 / 2),
        (FONT, px)
            .into_font()
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            )),
    ))?;
    Ok(rest)
}

/// Text style helper.
pub(crate) fn font(px: u32) -> TextStyle<'static> {
    (FONT, px).into_font().color(&BLACK)
}

/// Anchored text style helper.
pub(crate) fn font_at(
    px: u32,
    h: plotters::style::text_anchor::HPos,
    v: plotters::style::text_anchor::VPos,
) -> TextStyle<'static> {
    (FONT, px)
        .into_font()
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(h, v))
}

/// Grid of `n` panels in `cols` columns (rows as needed).
pub(crate) fn grid_dims(n: usize, cols: Option<usize>) -> (usize, usize) {
    let cols = cols
        .unwrap_or_else(|| (n as f64).sqrt().ceil() as usize)
        .clamp(1, n.max(1));
    let rows = n.div_ceil(cols).max(1);
    (rows, cols)
}
