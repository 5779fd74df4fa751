//! What a reader sees of each figure type (issue 19), from the text extents and marks the
//! plotting layer reports (`plot::probe`): no text leaves the canvas, texts do not overlap,
//! every axis carries tick labels of one style, the tick labels span the data, legends hold no
//! data, light markers are outlined. Each figure is also rendered to PNG and was looked at.

use rotorfault::plot::probe::{capture, parse_tick, Layout};
use rotorfault::plot::{self, *};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-figlayout-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The one layout `f` rendered.
fn one(f: impl FnOnce() -> rotorfault::Result<FigureFiles>) -> Layout {
    let (r, mut l) = capture(f);
    r.unwrap();
    assert_eq!(l.len(), 1);
    l.remove(0)
}

/// Checks every figure passes: nothing clipped, nothing overlapping (2 px of slack for the
/// font's ascent/descent boxes touching), and at least `ticks` numeric labels.
fn readable(l: &Layout, ticks: usize) {
    let clipped = l.clipped_texts();
    assert!(
        clipped.is_empty(),
        "{}: clipped {clipped:?}",
        l.stem.display()
    );
    let over = l.overlapping_texts(2);
    assert!(
        over.is_empty(),
        "{}: overlapping {over:?}",
        l.stem.display()
    );
    let n = l.numeric_texts().len();
    assert!(n >= ticks, "{}: {n} tick labels", l.stem.display());
}

/// Numeric labels in a column (same right edge ± 2 px) or a row (same top ± 2 px), as axes
/// place their ticks: the vertical axis labels are those right-aligned left of the plot.
fn tick_values(l: &Layout, vertical: bool) -> Vec<Vec<f64>> {
    let mut groups: Vec<(i32, Vec<f64>)> = Vec::new();
    for t in l.numeric_texts() {
        let key = if vertical { t.x1 } else { t.y0 };
        let v = parse_tick(&t.text).unwrap();
        match groups.iter_mut().find(|(k, _)| (k - key).abs() <= 2) {
            Some(g) => g.1.push(v),
            None => groups.push((key, vec![v])),
        }
    }
    groups
        .into_iter()
        .map(|(_, v)| v)
        .filter(|v| v.len() >= 3)
        .collect()
}

#[test]
fn line_plot_log_axis_has_several_ticks_of_one_style_and_a_free_legend() {
    // |μ| of a branch: 0.6 … 1.7, where plotters alone put one tick (at 1).
    let x: Vec<f64> = (0..50).map(|i| i as f64).collect();
    let a: Vec<f64> = x.iter().map(|v| 20.0 + v).collect();
    let mu: Vec<f64> = x.iter().map(|v| 0.6 + 1.1 * v / 49.0).collect();
    let mut p = LinePlot::new(
        "Branch",
        "k_b1 (N/m)",
        "y (µm)",
        vec![Series::new("stable", x.clone(), a)],
    );
    let mut mp = Panel::new("largest |μ|", vec![Series::new("stable", x.clone(), mu)]);
    mp.log_y = true;
    p.panels.push(mp);
    let l = one(|| line_plot(&dir("branch_like"), &p));
    readable(&l, 8);
    let mu_ticks: Vec<f64> = l
        .numeric_texts()
        .iter()
        .filter_map(|t| parse_tick(&t.text))
        .filter(|v| {
            [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 2.0]
                .iter()
                .any(|w| (v - w).abs() < 1e-12)
        })
        .collect();
    assert!(mu_ticks.len() >= 3, "log panel ticks: {mu_ticks:?}");
    // One style: a log axis over 10⁻¹ … 10⁵ writes every tick as a power of ten.
    let y: Vec<f64> = x
        .iter()
        .map(|v| 10f64.powf(-1.0 + v / 49.0 * 6.0))
        .collect();
    let mut p = LinePlot::new("Wide", "x", "", vec![]);
    let mut lp = Panel::new("amplitude (µm)", vec![Series::new("a", x.clone(), y)]);
    lp.log_y = true;
    p.panels = vec![lp];
    let l = one(|| line_plot(&dir("wide_log"), &p));
    readable(&l, 5);
    let powers: Vec<&str> = l
        .texts
        .iter()
        .map(|t| t.text.as_str())
        .filter(|t| t.starts_with("10"))
        .collect();
    assert!(powers.len() >= 5, "{powers:?}");
    assert!(
        l.text("1000").is_none() && l.text("100").is_none(),
        "mixed styles"
    );
    // The legend box holds no point of the data curve.
    let p = LinePlot::new(
        "Rising",
        "t (s)",
        "y",
        vec![Series::new(
            "y",
            x.clone(),
            x.iter().map(|v| v * v).collect(),
        )],
    );
    let l = one(|| line_plot(&dir("legend"), &p));
    readable(&l, 6);
    let boxes = l.legend_boxes();
    assert_eq!(boxes.len(), 1);
    let blue = (0, 114, 178);
    assert_eq!(l.path_points_inside(boxes[0], blue), 0);
}

#[test]
fn campbell_labels_fit_and_ticks_span_the_axes() {
    let n: Vec<f64> = (0..=24).map(|i| i as f64 * 500.0).collect();
    let curve = |label: &str, w, f0: f64, slope: f64| CampbellCurve {
        label: label.into(),
        whirl: w,
        speed_rpm: n.clone(),
        freq_hz: n.iter().map(|s| f0 + slope * s).collect(),
    };
    let p = CampbellPlot::new(
        "Campbell diagram of test",
        vec![
            curve("1P", plot::Whirl::Other, 15.0, 0.0),
            curve("1F", plot::Whirl::Forward, 30.0, 1e-4),
            curve("1B", plot::Whirl::Backward, 25.0, -1e-4),
            curve("2F", plot::Whirl::Forward, 400.0, 1e-2),
            curve("2B", plot::Whirl::Backward, 400.0, -1e-2),
        ],
    );
    let l = one(|| campbell(&dir("campbell"), &p));
    readable(&l, 10);
    for lab in ["1P", "1F", "1B", "2F", "2B", "Planar mode (no whirl)"] {
        assert!(l.has_text_containing(lab), "{lab} missing");
    }
    // The speed ticks reach both ends of 0…12000 r/min.
    let rows = tick_values(&l, false);
    assert!(
        rows.iter()
            .any(|r| r.contains(&0.0) && r.iter().any(|v| *v >= 10000.0)),
        "{rows:?}"
    );
}

/// Stroked-path pixels (any colour) inside text box `t`, sampling each segment every pixel:
/// a straight excitation line has only its two end vertices.
fn strokes_through(l: &Layout, t: &rotorfault::plot::probe::TextBox) -> usize {
    let inside =
        |x: f64, y: f64| x > t.x0 as f64 && x < t.x1 as f64 && y > t.y0 as f64 && y < t.y1 as f64;
    let mut n = 0;
    for p in &l.paths {
        for w in p.points.windows(2) {
            let (a, b) = (
                (w[0].0 as f64, w[0].1 as f64),
                (w[1].0 as f64, w[1].1 as f64),
            );
            let k = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
            n += (0..=k)
                .map(|i| i as f64 / k as f64)
                .filter(|s| inside(a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)))
                .count();
        }
    }
    n
}

/// The Campbell with `--regime bolts`: the low critical sits among three close
/// low modes (1P, 1B, 1F), where a label right-below the marker lay on the lines. Every
/// crossing label must lie clear of every drawn line.
#[test]
fn campbell_crossing_labels_keep_clear_of_the_lines() {
    let n: Vec<f64> = (0..=100).map(|i| i as f64 * 100.0).collect();
    let curve = |label: &str, w, f0: f64, slope: f64| CampbellCurve {
        label: label.into(),
        whirl: w,
        speed_rpm: n.clone(),
        freq_hz: n.iter().map(|s| f0 + slope * s).collect(),
    };
    let p = CampbellPlot::new(
        "Campbell diagram of ma2013",
        vec![
            curve("1P", plot::Whirl::Other, 12.0, 0.0),
            curve("1B", plot::Whirl::Backward, 25.0, -1e-5),
            curve("1F", plot::Whirl::Forward, 33.4, 1e-5),
            curve("2B", plot::Whirl::Backward, 104.0, -1e-4),
            curve("2F", plot::Whirl::Forward, 106.0, 1e-4),
            curve("3B", plot::Whirl::Backward, 415.0, -9.5e-3),
            curve("3F", plot::Whirl::Forward, 415.0, 1.2e-2),
        ],
    );
    // As the CLI does: the crossings of the critical report, forward modes only.
    let mut p = p;
    p.crossings = Some(
        campbell_crossings(&p.curves, 1.0)
            .into_iter()
            .filter(|c| c.whirl == plot::Whirl::Forward)
            .collect(),
    );
    let l = one(|| campbell(&dir("campbell_bolts"), &p));
    readable(&l, 10);
    let labels: Vec<_> = l
        .texts
        .iter()
        .filter(|t| t.text.ends_with("r/min") && t.text != "Speed (r/min)")
        .collect();
    assert_eq!(labels.len(), 2, "{labels:?}");
    for t in labels {
        let hits = strokes_through(&l, t);
        // Measured: 0 for both labels (the old right-below rule put 2006 r/min on 1B and 1P).
        assert_eq!(hits, 0, "{} lies on {hits} line pixels", t.text);
    }
}

#[test]
fn poincare_and_orbit_keep_their_tick_labels_inside() {
    // Values whose right-most tick label is long (the clipped Poincaré tick).
    let k: Vec<f64> = (0..300).map(|i| i as f64 * 0.1).collect();
    let panel = PoincarePanel {
        label: "1200 r/min".into(),
        verdict: "chaotic".into(),
        x: k.iter().map(|t| -123.456 + 40.0 * t.sin()).collect(),
        y: k.iter().map(|t| 1234.5 + 0.03 * (1.7 * t).cos()).collect(),
    };
    let p = PoincarePlot::new("Poincaré map of node 3", "y (µm)", "ẏ (mm/s)", vec![panel]);
    let l = one(|| poincare(&dir("poincare"), &p));
    readable(&l, 6);
    let o = OrbitPlot::new(
        "Orbit",
        vec![OrbitData::new(
            "P1",
            k.iter().map(|t| 50.0 * t.cos()).collect(),
            k.iter().map(|t| 0.2 * t.sin()).collect(),
        )],
    );
    let l = one(|| orbit(&dir("orbit"), &o));
    readable(&l, 6);
}

/// A `:log` sweep (k_b1 = 2 … 2e8 N/m) is drawn on a log axis labelled in the values: ticks
/// 10¹ … 10⁸ at log₁₀ positions, equally spaced, none of plotters' linear labels (the
/// exponents 1 … 8) left; the verdict map labels both log axes the same way.
#[test]
fn log_sweeps_are_labelled_in_the_values() {
    let e: Vec<f64> = (0..41)
        .map(|i| 2f64.log10() + 8.0 * i as f64 / 40.0)
        .collect();
    let cols: Vec<BifurcationColumn> = e
        .iter()
        .map(|&p| BifurcationColumn {
            param: p,
            values: vec![p * 10.0],
            verdict: Some("P1".into()),
        })
        .collect();
    let mut b = BifurcationPlot::new("Bifurcation (test)", "k_b1 (N/m)", "y (µm)", cols);
    b.color_by_verdict = true;
    b.x_log = true;
    let l = one(|| bifurcation(&dir("bifurcation_log"), &b));
    readable(&l, 8);
    let rows = tick_values(&l, false);
    let want: Vec<f64> = (1..=8).map(|n| 10f64.powi(n)).collect();
    let xs = rows
        .iter()
        .find(|r| r.len() == want.len())
        .expect("x ticks");
    for (a, b) in xs.iter().zip(&want) {
        assert!((a / b - 1.0).abs() < 1e-12, "{xs:?}");
    }
    // Equally spaced decades.
    let px: Vec<i32> = (1..=8)
        .map(|n| {
            let t = l.text(&rotorfault::plot::style::fmt_log_tick_in(
                10f64.powi(n),
                false,
            ));
            let t = t.expect("decade label");
            (t.x0 + t.x1) / 2
        })
        .collect();
    let d: Vec<i32> = px.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(d.iter().all(|v| (v - d[0]).abs() <= 2), "{px:?}");
    let mut m = VerdictMap::new(
        "Map",
        "k_b1 (N/m)",
        "c_b1 (N·s/m)",
        e[..9].to_vec(),
        (0..7).map(|i| 1.0 + 0.5 * i as f64).collect(),
        vec![vec!["P1".to_string(); 9]; 7],
    );
    m.x_log = true;
    m.y_log = true;
    let l = one(|| verdict_map(&dir("map_log"), &m));
    readable(&l, 4);
    assert!(
        l.text("10²").is_some() && l.text("10⁴").is_some(),
        "{:?}",
        l.texts
    );
}

#[test]
fn bifurcation_light_markers_are_outlined() {
    let cols: Vec<BifurcationColumn> = (0..40)
        .map(|i| {
            let p = i as f64 * 0.1;
            let (v, verdict) = if i < 20 {
                (vec![1.0 + p], "P1")
            } else {
                ([1.0, 2.0, 3.0, 4.0].iter().map(|v| v + p).collect(), "P4")
            };
            BifurcationColumn {
                param: p,
                values: v,
                verdict: Some(verdict.into()),
            }
        })
        .collect();
    let mut b = BifurcationPlot::new("Bifurcation of test, node 3", "λ", "y (µm)", cols);
    b.color_by_verdict = true;
    let l = one(|| bifurcation(&dir("bifurcation"), &b));
    readable(&l, 8);
    let yellow = (240, 228, 66);
    let dots: Vec<_> = l
        .circles
        .iter()
        .filter(|c| c.color == yellow && c.filled)
        .collect();
    assert!(!dots.is_empty());
    for d in &dots {
        let rim = l.circles.iter().any(|c| {
            c.x == d.x
                && c.y == d.y
                && c.r > d.r
                && c.filled
                && (c.color.0 as u32 + c.color.1 as u32 + c.color.2 as u32) < 400
        });
        assert!(
            rim,
            "yellow marker at ({}, {}) without a dark rim",
            d.x, d.y
        );
    }
    // Blue P1 markers need no rim, and are as large as the rimmed light ones (they were a
    // pixel smaller, so P1 read lighter than P4 in a diagram).
    let blue = (0, 114, 178);
    let p1 = l.circles.iter().find(|c| c.color == blue).unwrap();
    assert!(!l
        .circles
        .iter()
        .any(|c| c.x == p1.x && c.y == p1.y && c.r > p1.r));
    let outer = l
        .circles
        .iter()
        .filter(|c| c.color != yellow && c.color != blue)
        .map(|c| c.r)
        .max()
        .unwrap();
    assert_eq!(p1.r, outer, "P1 radius {} against the rim's {outer}", p1.r);
    assert_eq!(p1.r as f64, rotorfault::plot::verdict::MARKER_R);
}

#[test]
fn spectra_maps_and_mode_shapes_are_readable() {
    let order: Vec<f64> = (0..=400).map(|i| i as f64 * 0.025).collect();
    let amp: Vec<f64> = order
        .iter()
        .map(|o| {
            if (o - o.round()).abs() < 1e-9 && *o > 0.0 {
                10.0 / o
            } else {
                0.01
            }
        })
        .collect();
    let l = one(|| {
        spectrum(
            &dir("spectrum"),
            &SpectrumPlot::new("Spectrum", order.clone(), amp.clone()),
        )
    });
    readable(&l, 6);
    let lines: Vec<WaterfallLine> = (0..6)
        .map(|k| WaterfallLine {
            label: format!("{}", 1000 + 500 * k),
            order: order.clone(),
            amplitude: amp.iter().map(|a| a * (1.0 + k as f64 * 0.2)).collect(),
        })
        .collect();
    let l = one(|| {
        waterfall(
            &dir("cascade"),
            &WaterfallPlot::new("Cascade", "speed (r/min)", lines),
        )
    });
    readable(&l, 4);
    let fo: Vec<f64> = (-200..=200).map(|i| i as f64 * 0.025).collect();
    let fa: Vec<f64> = fo
        .iter()
        .map(|o| {
            if (o.abs() - 1.0).abs() < 1e-9 {
                5.0
            } else {
                0.01
            }
        })
        .collect();
    let l = one(|| {
        full_spectrum(
            &dir("full"),
            &FullSpectrumPlot::new("Full spectrum", fo, fa),
        )
    });
    readable(&l, 4);
    let x: Vec<f64> = (0..=6).map(|i| i as f64).collect();
    let y: Vec<f64> = (0..=6).map(|i| i as f64 * 1000.0).collect();
    let v: Vec<Vec<String>> = y
        .iter()
        .map(|yy| {
            x.iter()
                .map(|xx| if xx * 1000.0 < *yy { "P1" } else { "chaotic" }.to_string())
                .collect()
        })
        .collect();
    let l = one(|| {
        verdict_map(
            &dir("map"),
            &VerdictMap::new("Map", "λ", "k (N/m)", x, y, v),
        )
    });
    readable(&l, 8);
    let xs: Vec<f64> = (0..=20).map(|i| i as f64 * 0.05).collect();
    let m = ModeShapePlot::new(
        "Mode shapes",
        vec![ModeShapeData {
            label: "Mode 1 (forward, y)".into(),
            frequency_hz: 30.0,
            x_m: xs.clone(),
            amplitude: xs
                .iter()
                .map(|x| (std::f64::consts::PI * x).sin())
                .collect(),
        }],
    );
    let l = one(|| mode_shape(&dir("modes"), &m));
    readable(&l, 5);
}

/// The helper itself: a text past the canvas edge is reported, one inside is not.
#[test]
fn the_probe_sees_a_clipped_title() {
    // 44 characters on a 300-pixel canvas: too long at the 30-pixel title size.
    let long = "A title too long for the width of the canvas";
    let mut p = LinePlot::new(
        long,
        "x",
        "y",
        vec![Series::new("", vec![0.0, 1.0], vec![0.0, 1.0])],
    );
    p.size = (300, 300);
    let l = one(|| line_plot(&dir("narrow"), &p));
    // The title shrinks to fit (title_band; it used to stop at half size and run off the
    // edges), so it is not clipped …
    assert!(l.clipped_texts().iter().all(|t| t.text != long));
    // … and a layout with a text moved off the canvas is caught.
    let mut bad = l.clone();
    let t = bad.texts.iter_mut().find(|t| t.text == long).unwrap();
    t.x1 = bad.size.0 as i32 + 5;
    assert_eq!(bad.clipped_texts().len(), 1);
}
