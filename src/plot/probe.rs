//! A recording backend for figure tests: every figure drawn inside [`capture`] is also drawn
//! on a backend that keeps, instead of pixels, what a reader would see: each text with the
//! extent the font reports for it (`layout_box` of the bundled font, anchor and rotation
//! applied, as plotters' own `draw_text` places the glyphs), each filled or stroked rectangle,
//! each circle and each path. Tests then check that no text leaves the canvas, that tick labels
//! exist and do not overlap, that a legend box holds no data, and what an axis shows.
//!
//! Nothing is recorded outside [`capture`], except that with the environment variable
//! [`LAYOUT_ENV`] set every figure also writes `<stem>.layout.json` (the [`Layout`]), so that
//! tests of the command line can check the figures a command draws. The SVG/PNG output is
//! unchanged either way.

/// Environment variable that makes every figure write its `<stem>.layout.json`.
pub const LAYOUT_ENV: &str = "ROTORFAULT_FIGURE_LAYOUT";

use plotters::prelude::*;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// A text as drawn: its string, pixel box `[x0, x1) × [y0, y1)` on the canvas, size and
/// rotation (true when drawn vertically, e.g. a y-axis label).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TextBox {
    pub text: String,
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    pub rotated: bool,
    pub color: (u8, u8, u8),
}

impl TextBox {
    /// True when the two boxes share more than `slack` pixels in both directions.
    pub fn overlaps(&self, o: &TextBox, slack: i32) -> bool {
        self.x0 + slack < o.x1
            && o.x0 + slack < self.x1
            && self.y0 + slack < o.y1
            && o.y0 + slack < self.y1
    }
}

/// A rectangle `(x0, y0)–(x1, y1)` in pixels.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RectMark {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    pub color: (u8, u8, u8),
    pub filled: bool,
}

/// A circle (a marker) in pixels.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CircleMark {
    pub x: i32,
    pub y: i32,
    pub r: u32,
    pub color: (u8, u8, u8),
    pub filled: bool,
}

/// A stroked path in pixels.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PathMark {
    pub points: Vec<(i32, i32)>,
    pub color: (u8, u8, u8),
}

/// Everything one figure drew.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Layout {
    /// The file stem the figure was rendered to.
    pub stem: PathBuf,
    pub size: (u32, u32),
    pub texts: Vec<TextBox>,
    pub rects: Vec<RectMark>,
    pub circles: Vec<CircleMark>,
    pub paths: Vec<PathMark>,
}

impl Layout {
    /// Texts any part of which lies outside the canvas (clipped in the PNG).
    pub fn clipped_texts(&self) -> Vec<&TextBox> {
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        self.texts
            .iter()
            .filter(|t| t.x0 < 0 || t.y0 < 0 || t.x1 > w || t.y1 > h)
            .collect()
    }

    /// Pairs of non-empty texts whose boxes overlap by more than `slack` pixels.
    pub fn overlapping_texts(&self, slack: i32) -> Vec<(&TextBox, &TextBox)> {
        let t: Vec<&TextBox> = self
            .texts
            .iter()
            .filter(|t| !t.text.trim().is_empty())
            .collect();
        let mut out = Vec::new();
        for i in 0..t.len() {
            for j in i + 1..t.len() {
                if t[i].overlaps(t[j], slack) {
                    out.push((t[i], t[j]));
                }
            }
        }
        out
    }

    /// The first text equal to `s` (after trimming).
    pub fn text(&self, s: &str) -> Option<&TextBox> {
        self.texts.iter().find(|t| t.text.trim() == s)
    }

    /// True if some text contains `s`.
    pub fn has_text_containing(&self, s: &str) -> bool {
        self.texts.iter().any(|t| t.text.contains(s))
    }

    /// Texts that parse as numbers once the typographic minus is replaced (tick labels).
    pub fn numeric_texts(&self) -> Vec<&TextBox> {
        self.texts
            .iter()
            .filter(|t| parse_tick(&t.text).is_some())
            .collect()
    }

    /// Legend boxes: stroked rectangles in the legend border grey.
    pub fn legend_boxes(&self) -> Vec<&RectMark> {
        let g = crate::plot::style::LIGHT_GREY;
        self.rects
            .iter()
            .filter(|r| !r.filled && r.color == (g.0, g.1, g.2))
            .collect()
    }

    /// How much of the plotting area the data fill, `(x, y)`: the pixel extent of every
    /// mark drawn in a colour other than black and the grid grey (data lines, markers, and the
    /// legend samples inside the area), over the extent of the grid lines, which span the
    /// plotting area (for figures with several panels, their union). `None` without grid or
    /// data. An axis that runs to twice the data reads about 0.5.
    pub fn data_fill(&self) -> Option<(f64, f64)> {
        let g = crate::plot::style::GRID;
        let grid = (g.0, g.1, g.2);
        let is_data = |c: (u8, u8, u8)| c != grid && c != (0, 0, 0);
        let bbox = |pts: &mut dyn Iterator<Item = (i32, i32)>| {
            pts.fold(None, |b: Option<(i32, i32, i32, i32)>, (x, y)| {
                Some(match b {
                    None => (x, x, y, y),
                    Some((x0, x1, y0, y1)) => (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
                })
            })
        };
        let gb = bbox(
            &mut self
                .paths
                .iter()
                .filter(|p| p.color == grid)
                .flat_map(|p| p.points.iter().copied()),
        )?;
        let db = bbox(
            &mut self
                .paths
                .iter()
                .filter(|p| is_data(p.color))
                .flat_map(|p| p.points.iter().copied())
                .chain(
                    self.circles
                        .iter()
                        .filter(|c| is_data(c.color))
                        .map(|c| (c.x, c.y)),
                ),
        )?;
        let frac = |d0: i32, d1: i32, g0: i32, g1: i32| (d1 - d0) as f64 / (g1 - g0).max(1) as f64;
        Some((frac(db.0, db.1, gb.0, gb.1), frac(db.2, db.3, gb.2, gb.3)))
    }

    /// Points of paths in colour `c` strictly inside rectangle `r`, skipping the paths that
    /// lie wholly inside it (the legend's own samples).
    pub fn path_points_inside(&self, r: &RectMark, c: (u8, u8, u8)) -> usize {
        let inside = |&(x, y): &(i32, i32)| x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1;
        self.paths
            .iter()
            .filter(|p| p.color == c && !p.points.iter().all(inside))
            .map(|p| p.points.iter().filter(|q| inside(q)).count())
            .sum()
    }
}

/// A tick label's value: plain decimals with `−` or `-`, or `10ⁿ` / `m·10ⁿ` with superscript
/// exponents.
pub fn parse_tick(s: &str) -> Option<f64> {
    let s = s.trim().replace('\u{2212}', "-");
    if let Ok(v) = s.parse::<f64>() {
        return Some(v);
    }
    let sup = "⁰¹²³⁴⁵⁶⁷⁸⁹";
    let (mant, rest) = match s.find("10") {
        Some(i) => (&s[..i], &s[i + 2..]),
        None => return None,
    };
    if rest.is_empty() {
        return None;
    }
    let mut exp = String::new();
    for c in rest.chars() {
        if c == '⁻' {
            exp.push('-');
        } else if let Some(d) = sup.chars().position(|x| x == c) {
            exp.push(char::from_digit(d as u32, 10)?);
        } else {
            return None;
        }
    }
    let e: i32 = exp.parse().ok()?;
    let m = match mant.strip_suffix('·') {
        Some(m) => m.parse::<f64>().ok()?,
        None if mant.is_empty() => 1.0,
        None => return None,
    };
    Some(m * 10f64.powi(e))
}

thread_local! {
    static CAPTURED: RefCell<Option<Vec<Layout>>> = const { RefCell::new(None) };
}

/// Run `f` and return, with its result, the layout of every figure it rendered on this thread.
pub fn capture<R>(f: impl FnOnce() -> R) -> (R, Vec<Layout>) {
    CAPTURED.with(|c| *c.borrow_mut() = Some(Vec::new()));
    let r = f();
    let got = CAPTURED.with(|c| c.borrow_mut().take()).unwrap_or_default();
    (r, got)
}

pub(crate) fn active() -> bool {
    CAPTURED.with(|c| c.borrow().is_some()) || std::env::var_os(LAYOUT_ENV).is_some()
}

/// The `<stem>.layout.json` of a figure.
pub fn layout_path(stem: &Path) -> PathBuf {
    let name = stem
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    stem.with_file_name(format!("{name}.layout.json"))
}

/// Read a `<stem>.layout.json`.
pub fn read_layout(stem: &Path) -> crate::Result<Layout> {
    let p = layout_path(stem);
    let text = std::fs::read_to_string(&p).map_err(|e| crate::Error::Io {
        path: p.clone(),
        source: e,
    })?;
    serde_json::from_str(&text).map_err(|e| crate::Error::input(format!("{}: {e}", p.display())))
}

pub(crate) fn push(layout: Layout) {
    if std::env::var_os(LAYOUT_ENV).is_some() {
        if let Ok(text) = serde_json::to_string(&layout) {
            let _ = crate::io::atomic::write_atomic(&layout_path(&layout.stem), text.as_bytes());
        }
    }
    CAPTURED.with(|c| {
        if let Some(v) = c.borrow_mut().as_mut() {
            v.push(layout);
        }
    });
}

/// Draw `fig` on the recording backend.
pub(crate) fn record<F: crate::plot::render::Figure>(stem: &Path, fig: &F) -> Layout {
    let size = fig.size();
    let mut be = Probe {
        layout: Layout {
            stem: stem.to_path_buf(),
            size,
            ..Default::default()
        },
    };
    {
        let root = (&mut be).into_drawing_area();
        // A drawing error here would have failed the real backends first.
        let _ = fig.draw(&root, crate::plot::pen::Target::Png);
        let _ = root.present();
    }
    be.layout
}

struct Probe {
    layout: Layout,
}

fn rgb(c: BackendColor) -> (u8, u8, u8) {
    c.rgb
}

#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "probe")
    }
}
impl std::error::Error for Never {}

impl DrawingBackend for &mut Probe {
    type ErrorType = Never;
    fn get_size(&self) -> (u32, u32) {
        self.layout.size
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Never>> {
        Ok(())
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Never>> {
        Ok(())
    }
    fn draw_pixel(
        &mut self,
        _: BackendCoord,
        _: BackendColor,
    ) -> Result<(), DrawingErrorKind<Never>> {
        Ok(())
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Never>> {
        if style.color().alpha > 0.0 {
            self.layout.paths.push(PathMark {
                points: vec![a, b],
                color: rgb(style.color()),
            });
        }
        Ok(())
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Never>> {
        if style.color().alpha > 0.0 {
            self.layout.rects.push(RectMark {
                x0: a.0.min(b.0),
                y0: a.1.min(b.1),
                x1: a.0.max(b.0),
                y1: a.1.max(b.1),
                color: rgb(style.color()),
                filled: fill,
            });
        }
        Ok(())
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Never>> {
        if style.color().alpha > 0.0 {
            self.layout.paths.push(PathMark {
                points: path.into_iter().collect(),
                color: rgb(style.color()),
            });
        }
        Ok(())
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        c: BackendCoord,
        r: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Never>> {
        if style.color().alpha > 0.0 {
            self.layout.circles.push(CircleMark {
                x: c.0,
                y: c.1,
                r,
                color: rgb(style.color()),
                filled: fill,
            });
        }
        Ok(())
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        _: I,
        _: &S,
    ) -> Result<(), DrawingErrorKind<Never>> {
        Ok(())
    }
    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Never>> {
        use plotters_backend::text_anchor::{HPos, VPos};
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let Ok(((min_x, min_y), (max_x, max_y))) = style.layout_box(text) else {
            return Ok(());
        };
        let (width, height) = (max_x - min_x, max_y - min_y);
        // As plotters-backend's default draw_text: offset by the anchor, then rotate about
        // the anchor point.
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let t = style.transform();
        let corners = [(dx, dy), (dx + width, dy + height)].map(|(x, y)| {
            let (x, y) = t.transform(x, y);
            (pos.0 + x, pos.1 + y)
        });
        self.layout.texts.push(TextBox {
            text: text.to_string(),
            x0: corners[0].0.min(corners[1].0),
            y0: corners[0].1.min(corners[1].1),
            x1: corners[0].0.max(corners[1].0),
            y1: corners[0].1.max(corners[1].1),
            rotated: !matches!(t, FontTransform::None | FontTransform::Rotate180),
            color: rgb(style.color()),
        });
        Ok(())
    }
    fn blit_bitmap(
        &mut self,
        _: BackendCoord,
        _: (u32, u32),
        _: &[u8],
    ) -> Result<(), DrawingErrorKind<Never>> {
        Ok(())
    }
}
