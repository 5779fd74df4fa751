//! Shared look: the Okabe–Ito palette, the bundled font, text sizes, tick-label formatting.
//!
//! Okabe, M. & Ito, K. (2008), *Color Universal Design*: eight colours distinguishable under
//! the common colour-vision deficiencies. Lines use them in the order of [`SERIES`], which
//! keeps the weak yellow last; beyond eight series the dash pattern changes as well.

use plotters::style::{FontStyle, RGBColor};

/// Okabe–Ito colours.
pub const BLACK: RGBColor = RGBColor(0, 0, 0);
pub const ORANGE: RGBColor = RGBColor(230, 159, 0);
pub const SKY_BLUE: RGBColor = RGBColor(86, 180, 233);
pub const BLUISH_GREEN: RGBColor = RGBColor(0, 158, 115);
pub const YELLOW: RGBColor = RGBColor(240, 228, 66);
pub const BLUE: RGBColor = RGBColor(0, 114, 178);
pub const VERMILLION: RGBColor = RGBColor(213, 94, 0);
pub const REDDISH_PURPLE: RGBColor = RGBColor(204, 121, 167);
/// Neutral greys for grids, bands and the "no verdict" categories.
pub const GREY: RGBColor = RGBColor(120, 120, 120);
pub const LIGHT_GREY: RGBColor = RGBColor(215, 215, 215);
pub const GRID: RGBColor = RGBColor(232, 232, 232);

/// Series colours in order of use.
pub const SERIES: [RGBColor; 8] = [
    BLUE,
    VERMILLION,
    BLUISH_GREEN,
    ORANGE,
    REDDISH_PURPLE,
    SKY_BLUE,
    BLACK,
    YELLOW,
];

/// Colour of series `i`.
pub fn series_color(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

/// Font family name under which the bundled DejaVu Sans is registered.
pub const FONT: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Register the bundled font with plotters (idempotent, thread-safe). Plotters is built
/// without system fonts, so nothing renders text before this.
pub fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            // The bundled file is a valid TrueType font; a failure here is a build defect.
            if plotters::style::register_font(FONT, style, FONT_BYTES).is_err() {
                panic!("bundled font assets/fonts/DejaVuSans.ttf is not a valid font");
            }
        }
    });
}

/// Text sizes in pixels (for the default 1200-pixel-wide figures).
#[derive(Debug, Clone, Copy)]
pub struct Sizes {
    pub title: u32,
    pub label: u32,
    pub tick: u32,
    pub legend: u32,
    pub panel_title: u32,
    pub annotation: u32,
}

pub const SIZES: Sizes = Sizes {
    title: 30,
    label: 24,
    tick: 19,
    legend: 19,
    panel_title: 21,
    annotation: 17,
};

/// Smaller text for small-multiple panels.
pub const SMALL: Sizes = Sizes {
    title: 30,
    label: 19,
    tick: 16,
    legend: 16,
    panel_title: 19,
    annotation: 15,
};

/// Number of decimals that tick labels need on an axis spanning `span`. Plotters places at
/// most ~10 ticks at 1, 2 or 5 × 10^k; the smallest such step for 10 ticks bounds its step
/// from below, so these decimals are always enough and rarely one too many.
pub fn tick_decimals(span: f64) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 2;
    }
    let raw = span / 10.0;
    let e = 10f64.powf(raw.log10().floor());
    let m = raw / e;
    let step = if m <= 1.0 + 1e-9 {
        e
    } else if m <= 2.0 + 1e-9 {
        2.0 * e
    } else if m <= 5.0 + 1e-9 {
        5.0 * e
    } else {
        10.0 * e
    };
    (-(step.log10() + 1e-9).floor()).clamp(0.0, 8.0) as usize
}

/// Tick label: fixed decimals, true minus sign, no "-0".
pub fn fmt_tick(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v);
    let zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    if zero {
        return s.trim_start_matches('-').to_string();
    }
    if let Some(rest) = s.strip_prefix('-') {
        format!("\u{2212}{rest}")
    } else {
        s
    }
}

/// Tick values of a log axis over `[lo, hi]`: the decades inside it; with fewer than three,
/// also the 2× and 5× multiples; with still fewer than three, every 1…9× multiple — so a short
/// axis (|μ| from 0.5 to 2) carries more than the one tick at 1.
pub fn log_tick_values(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return vec![];
    }
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    for mults in [
        &[1.0][..],
        &[1.0, 2.0, 5.0],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let v: Vec<f64> = (e0..=e1)
            .flat_map(|e| mults.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| inside(*v))
            .collect();
        if v.len() >= 3 || mults.len() == 9 {
            return v;
        }
    }
    vec![]
}

/// Whether a log axis with these ticks is labelled in plain decimals (every tick in
/// [0.01, 10⁴)) rather than powers of ten: one style per axis, never `1000` beside `10⁴`.
pub fn log_axis_plain(ticks: &[f64]) -> bool {
    ticks
        .iter()
        .all(|&v| (1e-2 * (1.0 - 1e-9)..1e4 * (1.0 - 1e-9)).contains(&v))
}

/// Tick label on a log axis in the axis' style ([`log_axis_plain`]): plain (`0.02`, `500`)
/// or powers of ten (`10⁻⁶`, `2·10⁴`).
pub fn fmt_log_tick_in(v: f64, plain: bool) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let e = v.log10();
    let n = (e + 1e-9).floor() as i64;
    let m = v / 10f64.powi(n as i32);
    if plain {
        // Just enough decimals for the leading digit.
        return fmt_tick(v, (-n).max(0) as usize);
    }
    if (m - 1.0).abs() < 1e-6 {
        format!("10{}", superscript(n))
    } else {
        format!("{}·10{}", fmt_tick(m, 0), superscript(n))
    }
}

/// Tick label for a log axis: `10⁻⁶`-style at decades, a short mantissa form elsewhere.
/// Labels a lone value; an axis uses [`fmt_log_tick_in`] with one style for all its ticks.
pub fn fmt_log_tick(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let e = v.log10();
    let er = e.round();
    if (e - er).abs() < 1e-9 {
        let n = er as i64;
        if (-2..=3).contains(&n) {
            return fmt_tick(v, (-n).max(0) as usize);
        }
        return format!("10{}", superscript(n));
    }
    let m = v / 10f64.powf(e.floor());
    let n = e.floor() as i64;
    if (-2..=3).contains(&n) {
        fmt_tick(v, (-n).max(0) as usize)
    } else {
        format!("{}·10{}", fmt_tick(m, 0), superscript(n))
    }
}

/// `v` to three significant digits as `m·10ⁿ` (`1.26·10⁴`, `10⁸`), plain where
/// `10⁻² ≤ |v| < 10³` (`5.02`, `126`): the row labels of a cascade over decades.
pub fn fmt_sig3_pow10(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mut n = v.abs().log10().floor() as i64;
    let mut m = (v / 10f64.powi(n as i32) * 100.0).round() / 100.0;
    if m.abs() >= 10.0 {
        m /= 10.0;
        n += 1;
    }
    let trim = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (-2..=2).contains(&n) {
        let dec = (2 - n).max(0) as usize;
        return trim(format!("{:.dec$}", m * 10f64.powi(n as i32)));
    }
    let ms = trim(format!("{m:.2}"));
    match ms.as_str() {
        "1" => format!("10{}", superscript(n)),
        "-1" => format!("−10{}", superscript(n)),
        _ => format!("{}·10{}", ms.replace('-', "−"), superscript(n)),
    }
}

fn superscript(n: i64) -> String {
    let digits = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(digits[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Approximate width in pixels of `text` at `px` (DejaVu Sans averages ~0.6 em).
pub fn text_width(text: &str, px: u32) -> u32 {
    (text.chars().count() as f64 * px as f64 * 0.62).ceil() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig3_labels_over_decades() {
        let l: Vec<String> = [
            2.0, 5.024, 12.62, 200.0, 1262.0, 126_191.0, 2e8, 9.996e3, 0.05,
        ]
        .iter()
        .map(|v| fmt_sig3_pow10(*v))
        .collect();
        assert_eq!(
            l,
            [
                "2",
                "5.02",
                "12.6",
                "200",
                "1.26·10³",
                "1.26·10⁵",
                "2·10⁸",
                "10⁴",
                "0.05"
            ]
        );
    }

    /// One style per axis: an axis reaching 10⁴ writes 1000 as 10³, and an axis inside
    /// [0.01, 10⁴) writes plain numbers (the issue's `10⁴` beside `1000`).
    #[test]
    fn log_axis_labels_share_one_style() {
        let t = log_tick_values(50.0, 2e5);
        assert_eq!(t, vec![100.0, 1000.0, 1e4, 1e5]);
        assert!(!log_axis_plain(&t));
        let l: Vec<String> = t.iter().map(|v| fmt_log_tick_in(*v, false)).collect();
        assert_eq!(l, ["10²", "10³", "10⁴", "10⁵"]);
        let t = log_tick_values(0.3, 3.0);
        assert_eq!(t, vec![0.5, 1.0, 2.0]);
        assert!(log_axis_plain(&t));
        let l: Vec<String> = t.iter().map(|v| fmt_log_tick_in(*v, true)).collect();
        assert_eq!(l, ["0.5", "1", "2"]);
        // A span under one octave still gets three ticks.
        assert_eq!(log_tick_values(0.75, 1.4).len(), 3);
        assert_eq!(fmt_log_tick_in(2e-6, false), "2·10⁻⁶");
    }
}
