//! Every figure type renders from synthetic data to a valid SVG and PNG, and degenerate input
//! gives a clear error. Set `ROTORFAULT_PLOT_CHECK=/some/dir` to keep the gallery there for
//! looking at.

use rotorfault::plot::*;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = match std::env::var_os("ROTORFAULT_PLOT_CHECK") {
        Some(d) => PathBuf::from(d).join(name),
        None => std::env::temp_dir().join(format!("rotorfault-plot-{name}-{}", std::process::id())),
    };
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Check both files: SVG well-formed enough, PNG signature and IHDR size.
fn check_files(f: &FigureFiles, min_w: u32, min_h: u32) {
    let svg = std::fs::read_to_string(&f.svg).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        f.svg.display()
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.len() > 1000, "{} too small", f.svg.display());
    assert!(svg.contains("<text"), "SVG has text");
    let png = std::fs::read(&f.png).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{}", f.png.display());
    assert_eq!(&png[12..16], b"IHDR");
    let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert!(w >= min_w && h >= min_h, "{w}×{h}");
    assert!(w <= 4000 && h <= 4000, "{w}×{h}");
    assert!(png.len() > 10_000, "PNG has content");
    // No temporary files next to the figure.
    let dir = f.png.parent().unwrap();
    for e in std::fs::read_dir(dir).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!n.contains(".tmp"), "left over: {n}");
    }
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Two-mode receptance magnitude (µm) and phase (deg) vs speed (r/min).
fn unbalance(n: &[f64], w2_weight: f64) -> (Vec<f64>, Vec<f64>) {
    let modes = [(1680.0, 0.04, 1.0), (6450.0, 0.04, w2_weight)];
    let mut amp = vec![];
    let mut ph = vec![];
    for &s in n {
        let (mut re, mut im) = (0.0, 0.0);
        for &(nc, xi, w) in &modes {
            let r: f64 = s / nc;
            let d = (1.0 - r * r).powi(2) + (2.0 * xi * r).powi(2);
            let f = w * r * r;
            re += f * (1.0 - r * r) / d;
            im += -f * 2.0 * xi * r / d;
        }
        amp.push(8.0 * (re * re + im * im).sqrt() + 1e-3);
        ph.push(im.atan2(re).to_degrees());
    }
    (amp, ph)
}

fn render_lines(d: &Path) -> Vec<FigureFiles> {
    let n = linspace(100.0, 10000.0, 600);
    let (a1, p1) = unbalance(&n, 0.15);
    let (a2, p2) = unbalance(&n, 3.0);
    let mut lp = LinePlot::new(
        "Unbalance response at disc 2 (node 19), y direction",
        "Speed (r/min)",
        "Amplitude (µm, 0-pk)",
        vec![
            Series::new("Condition 1 (0°/0°)", n.clone(), a1),
            Series::new("Condition 2 (0°/180°)", n.clone(), a2).dashed(),
        ],
    );
    lp.panels[0].log_y = true;
    lp.panels.push(Panel::new(
        "Phase (deg)",
        vec![
            Series::new("Condition 1 (0°/0°)", n.clone(), p1),
            Series::new("Condition 2 (0°/180°)", n.clone(), p2).dashed(),
        ],
    ));
    lp.markers = vec![
        VMarker {
            x: 1680.0,
            label: "N1 = 1680 r/min".into(),
        },
        VMarker {
            x: 6450.0,
            label: "N2 = 6450 r/min".into(),
        },
    ];
    lp.bands = vec![
        Band {
            x0: 1680.0 * 0.85,
            x1: 1680.0 * 1.15,
            label: "SM ±15 %".into(),
        },
        Band {
            x0: 6450.0 * 0.85,
            x1: 6450.0 * 1.15,
            label: "SM ±15 %".into(),
        },
    ];
    let a = line_plot(&d.join("unbalance_response"), &lp).unwrap();
    // Time history, long: exercises decimation.
    let t = linspace(0.0, 0.5, 200_000);
    let w = 2.0 * PI * 28.0;
    let y: Vec<f64> = t
        .iter()
        .map(|t| 40.0 * (w * t).cos() + 12.0 * (0.5 * w * t).sin() - 5.0)
        .collect();
    let z: Vec<f64> = t.iter().map(|t| 35.0 * (w * t).sin()).collect();
    let mut th = LinePlot::new(
        "Time history, right journal (node 26)",
        "Time (s)",
        "y (µm)",
        vec![Series::new("", t.clone(), y)],
    );
    th.panels
        .push(Panel::new("z (µm)", vec![Series::new("", t.clone(), z)]));
    let b = line_plot(&d.join("time_history"), &th).unwrap();
    vec![a, b]
}

fn render_campbell(d: &Path) -> FigureFiles {
    let n = linspace(0.0, 10000.0, 101);
    let mut curves = vec![];
    for (k, (f0, g)) in [(28.0, 0.0012), (107.5, 0.004), (260.0, 0.002)]
        .iter()
        .enumerate()
    {
        let fw: Vec<f64> = n.iter().map(|s| f0 * (1.0 + g * s / 60.0).sqrt()).collect();
        let bw: Vec<f64> = n.iter().map(|s| f0 / (1.0 + g * s / 60.0).sqrt()).collect();
        curves.push(CampbellCurve {
            label: format!("{}F", k + 1),
            whirl: Whirl::Forward,
            speed_rpm: n.clone(),
            freq_hz: fw,
        });
        curves.push(CampbellCurve {
            label: format!("{}B", k + 1),
            whirl: Whirl::Backward,
            speed_rpm: n.clone(),
            freq_hz: bw,
        });
    }
    let mut cp = CampbellPlot::new("Campbell diagram", curves);
    cp.orders = vec![1.0, 2.0];
    cp.max_freq_hz = Some(200.0);
    campbell(&d.join("campbell"), &cp).unwrap()
}

fn orbit_shape(k: usize, n: usize) -> (Vec<f64>, Vec<f64>) {
    let th = linspace(0.0, 4.0 * PI, n);
    let amp = 10.0 * (1.0 + k as f64);
    let y: Vec<f64> = th
        .iter()
        .map(|t| match k % 4 {
            0 => amp * t.cos(),
            1 => (amp * 1.2 * t.cos()).max(-0.6 * amp),
            2 => amp * (t.cos() + 0.4 * (0.5 * t).cos()),
            _ => amp * 0.6 * t.cos() + 0.5 * amp * t / (4.0 * PI),
        })
        .collect();
    let z: Vec<f64> = th.iter().map(|t| amp * 0.8 * t.sin()).collect();
    (y, z)
}

fn render_orbits(d: &Path) -> Vec<FigureFiles> {
    let orbits: Vec<OrbitData> = (0..9)
        .map(|k| {
            let (y, z) = orbit_shape(k, 800);
            let mut o = OrbitData::new(format!("λ = {}", 8 - k), y.clone(), z.clone());
            o.mark_y = vec![y[0], y[400]];
            o.mark_z = vec![z[0], z[400]];
            o
        })
        .collect();
    let a = orbit(
        &d.join("orbits_lambda"),
        &OrbitPlot::new("Orbits of the right journal (node 26)", orbits),
    )
    .unwrap();
    let (y, z) = orbit_shape(1, 800);
    let b = orbit(
        &d.join("orbit_single"),
        &OrbitPlot::new("Orbit, λ = 7", vec![OrbitData::new("node 26", y, z)]),
    )
    .unwrap();
    vec![a, b]
}

/// A synthetic spectrum with lines at the given orders (and amplitudes) on a noise floor.
fn synth_spectrum(lines: &[(f64, f64)], floor: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let o = linspace(0.0, 5.0, 2001);
    let mut s = seed;
    let a = o
        .iter()
        .map(|&x| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let r = (s >> 33) as f64 / (1u64 << 31) as f64;
            let mut v = floor * r;
            for &(c, h) in lines {
                v += h * (-((x - c) / 0.008).powi(2)).exp();
            }
            v
        })
        .collect();
    (o, a)
}

fn render_spectra(d: &Path) -> Vec<FigureFiles> {
    let (o, a) = synth_spectrum(
        &[(0.5, 6.0), (1.0, 42.0), (1.5, 4.0), (2.0, 9.0), (3.0, 3.0)],
        0.3,
        1,
    );
    let s1 = spectrum(
        &d.join("spectrum"),
        &SpectrumPlot::new("Spectrum of y, node 26, λ = 3", o, a),
    )
    .unwrap();
    let lines: Vec<WaterfallLine> = (0..9)
        .map(|k| {
            let lam = 8 - k;
            let l: Vec<(f64, f64)> = match lam {
                8 => vec![(1.0, 20.0)],
                4..=7 => vec![(1.0, 20.0 + 3.0 * k as f64), (2.0, 4.0), (3.0, 2.0)],
                3 => vec![(0.5, 8.0), (1.0, 35.0), (1.5, 5.0), (2.0, 6.0)],
                2 => vec![(1.0, 40.0), (0.3, 6.0), (0.7, 5.0), (1.3, 4.0)],
                _ => vec![(1.0, 60.0 + 10.0 * k as f64)],
            };
            let floor = if lam == 2 { 3.0 } else { 0.3 };
            let (o, a) = synth_spectrum(&l, floor, k as u64 + 7);
            WaterfallLine {
                label: format!("λ = {lam}"),
                order: o,
                amplitude: a,
            }
        })
        .collect();
    let w = waterfall(
        &d.join("cascade_lambda"),
        &WaterfallPlot::new(
            "Spectrum cascade, right journal y (node 26)",
            "λ = log₁₀(k_b1/2)",
            lines,
        ),
    )
    .unwrap();
    vec![s1, w]
}

fn render_poincare(d: &Path) -> FigureFiles {
    let mut panels = vec![];
    // P1, P2, quasi-periodic (invariant circle), chaotic (Hénon attractor).
    panels.push(PoincarePanel {
        label: "λ = 4".into(),
        verdict: "P1".into(),
        x: vec![3.0; 50],
        y: vec![-2.0; 50],
    });
    panels.push(PoincarePanel {
        label: "λ = 3".into(),
        verdict: "P2".into(),
        x: (0..100)
            .map(|i| if i % 2 == 0 { 3.0 } else { -1.0 })
            .collect(),
        y: (0..100)
            .map(|i| if i % 2 == 0 { -2.0 } else { 5.0 })
            .collect(),
    });
    let th: Vec<f64> = (0..400).map(|i| i as f64 * 2.0 * PI * 0.618034).collect();
    panels.push(PoincarePanel {
        label: "λ = 2.5".into(),
        verdict: "quasi-periodic".into(),
        x: th.iter().map(|t| 10.0 * t.cos()).collect(),
        y: th.iter().map(|t| 6.0 * t.sin()).collect(),
    });
    let (mut x, mut y) = (0.1, 0.1);
    let (mut hx, mut hy) = (vec![], vec![]);
    for i in 0..3000 {
        let nx = 1.0 - 1.4 * x * x + y;
        y = 0.3 * x;
        x = nx;
        if i > 100 {
            hx.push(20.0 * x);
            hy.push(40.0 * y);
        }
    }
    panels.push(PoincarePanel {
        label: "λ = 2".into(),
        verdict: "chaotic".into(),
        x: hx,
        y: hy,
    });
    let mut pp = PoincarePlot::new(
        "Poincaré maps, right journal (node 26)",
        "z (µm)",
        "y (µm)",
        panels,
    );
    pp.equal_aspect = true;
    poincare(&d.join("poincare_lambda"), &pp).unwrap()
}

fn logistic_attractor(r: f64) -> (Vec<f64>, String) {
    let mut x = 0.5;
    for _ in 0..2000 {
        x = r * x * (1.0 - x);
    }
    let mut v = vec![];
    for _ in 0..200 {
        x = r * x * (1.0 - x);
        v.push(x);
    }
    let mut period = None;
    for p in 1..=32 {
        if (0..200 - p).all(|i| (v[i] - v[i + p]).abs() < 1e-6) {
            period = Some(p);
            break;
        }
    }
    let verdict = match period {
        Some(p) => format!("P{p}"),
        None => "chaotic".into(),
    };
    (v, verdict)
}

fn render_bifurcation(d: &Path) -> Vec<FigureFiles> {
    let cols: Vec<BifurcationColumn> = linspace(2.8, 4.0, 800)
        .into_iter()
        .map(|r| {
            let (v, verdict) = logistic_attractor(r);
            BifurcationColumn {
                param: r,
                values: v.iter().map(|x| 100.0 * (x - 0.5)).collect(),
                verdict: Some(verdict),
            }
        })
        .collect();
    let mut bp = BifurcationPlot::new(
        "Bifurcation diagram (synthetic: logistic map)",
        "Parameter r",
        "y at Poincaré section (µm)",
        cols,
    );
    bp.color_by_verdict = true;
    bp.marks = vec![
        VMarker {
            x: 3.0,
            label: "r = 3".into(),
        },
        VMarker {
            x: 3.449,
            label: "3.449".into(),
        },
        VMarker {
            x: 3.5,
            label: "3.5".into(),
        },
    ];
    let a = bifurcation(&d.join("bifurcation"), &bp).unwrap();
    // Verdict map over (r, a damping-like second parameter).
    let xs = linspace(2.8, 4.0, 25);
    let ys = linspace(0.0, 1.0, 12);
    let verdicts: Vec<Vec<String>> = ys
        .iter()
        .map(|&q| {
            xs.iter()
                .map(|&r| {
                    if q > 0.9 && r > 3.7 {
                        "transient".to_string()
                    } else if q < 0.08 && r > 3.8 {
                        "undetermined".to_string()
                    } else if (0.45..0.55).contains(&q) && r > 3.6 {
                        "quasi-periodic".to_string()
                    } else {
                        logistic_attractor(r - 0.1 * q).1
                    }
                })
                .collect()
        })
        .collect();
    let vm = VerdictMap::new(
        "Motion over (r, q), synthetic",
        "Parameter r",
        "Parameter q",
        xs,
        ys,
        verdicts,
    );
    let b = verdict_map(&d.join("verdict_map"), &vm).unwrap();
    vec![a, b]
}

fn render_modes(d: &Path) -> FigureFiles {
    let x = linspace(0.0, 0.75, 26);
    let modes = (1..=3)
        .map(|k| ModeShapeData {
            label: format!("Mode {k}, forward"),
            frequency_hz: [28.0, 107.5, 260.0][k - 1],
            x_m: x.clone(),
            amplitude: x
                .iter()
                .map(|xi| 3.0 * (k as f64 * PI * (xi + 0.05) / 0.85).sin())
                .collect(),
        })
        .collect();
    let mut mp = ModeShapePlot::new("Mode shapes at 0 r/min", modes);
    mp.markers = vec![
        VMarker {
            x: 0.03,
            label: "bearing 1".into(),
        },
        VMarker {
            x: 0.25,
            label: "disc 1".into(),
        },
        VMarker {
            x: 0.54,
            label: "disc 2".into(),
        },
        VMarker {
            x: 0.75,
            label: "bearing 2".into(),
        },
    ];
    mode_shape(&d.join("mode_shapes"), &mp).unwrap()
}

#[test]
fn gallery_renders_every_figure_type() {
    let d = out_dir("gallery");
    let mut all = render_lines(&d);
    all.push(render_campbell(&d));
    all.extend(render_orbits(&d));
    all.extend(render_spectra(&d));
    all.push(render_poincare(&d));
    all.extend(render_bifurcation(&d));
    all.push(render_modes(&d));
    assert_eq!(all.len(), 11);
    for f in &all {
        check_files(f, 600, 500);
    }
    // Long series are decimated: the SVG of 200 000 samples stays small.
    let th = std::fs::metadata(&all[1].svg).unwrap().len();
    assert!(th < 400_000, "time-history SVG is {th} bytes");
    if std::env::var_os("ROTORFAULT_PLOT_CHECK").is_none() {
        std::fs::remove_dir_all(&d).unwrap();
    }
}

#[test]
fn degenerate_inputs_give_clear_errors() {
    let d = out_dir("degenerate");
    let stem = d.join("bad");
    let nan = vec![1.0, f64::NAN, 3.0];
    let e = line_plot(
        &stem,
        &LinePlot::new(
            "t",
            "x",
            "y",
            vec![Series::new("s", vec![1.0, 2.0, 3.0], nan.clone())],
        ),
    )
    .unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("non-finite") && e.to_string().contains("index 1"),
        "{e}"
    );
    assert!(line_plot(&stem, &LinePlot::new("t", "x", "y", vec![])).is_err());
    assert!(line_plot(
        &stem,
        &LinePlot::new("t", "x", "y", vec![Series::new("s", vec![], vec![])])
    )
    .is_err());
    assert!(line_plot(
        &stem,
        &LinePlot::new(
            "t",
            "x",
            "y",
            vec![Series::new("s", vec![1.0], vec![1.0, 2.0])]
        )
    )
    .is_err());
    let mut lg = LinePlot::new(
        "t",
        "x",
        "y",
        vec![Series::new("s", vec![1.0, 2.0], vec![0.0, 1.0])],
    );
    lg.panels[0].log_y = true;
    assert!(line_plot(&stem, &lg)
        .unwrap_err()
        .to_string()
        .contains("log"));
    assert!(campbell(&stem, &CampbellPlot::new("t", vec![])).is_err());
    assert!(orbit(
        &stem,
        &OrbitPlot::new("t", vec![OrbitData::new("a", nan.clone(), vec![0.0; 3])])
    )
    .is_err());
    assert!(spectrum(&stem, &SpectrumPlot::new("t", vec![], vec![])).is_err());
    assert!(waterfall(&stem, &WaterfallPlot::new("t", "λ", vec![])).is_err());
    assert!(poincare(
        &stem,
        &PoincarePlot::new("t", "x", "y", vec![PoincarePanel::default()])
    )
    .is_err());
    assert!(bifurcation(
        &stem,
        &BifurcationPlot::new(
            "t",
            "x",
            "y",
            vec![BifurcationColumn {
                param: 1.0,
                values: vec![],
                verdict: None
            }]
        )
    )
    .is_err());
    assert!(bifurcation(
        &stem,
        &BifurcationPlot::new(
            "t",
            "x",
            "y",
            vec![BifurcationColumn {
                param: f64::NAN,
                values: vec![1.0],
                verdict: None
            }]
        )
    )
    .is_err());
    let vm = VerdictMap::new(
        "t",
        "x",
        "y",
        vec![1.0, 2.0],
        vec![1.0],
        vec![vec!["P1".into(), "banana".into()]],
    );
    assert!(verdict_map(&stem, &vm)
        .unwrap_err()
        .to_string()
        .contains("banana"));
    let vm = VerdictMap::new(
        "t",
        "x",
        "y",
        vec![1.0, 1.0],
        vec![1.0],
        vec![vec!["P1".into(), "P1".into()]],
    );
    assert!(verdict_map(&stem, &vm).is_err());
    let zero = ModeShapeData {
        label: "m".into(),
        frequency_hz: 1.0,
        x_m: vec![0.0, 1.0],
        amplitude: vec![0.0, 0.0],
    };
    assert!(mode_shape(&stem, &ModeShapePlot::new("t", vec![zero])).is_err());
    // Nothing was written for any of them.
    assert!(!stem.with_extension("svg").exists() && !stem.with_extension("png").exists());

    // Constant data and single points draw (padded ranges), they do not fail.
    let c = line_plot(
        &d.join("const"),
        &LinePlot::new(
            "Constant",
            "x",
            "y",
            vec![Series::new("c", vec![1.0, 2.0, 3.0], vec![5.0; 3])],
        ),
    )
    .unwrap();
    check_files(&c, 600, 500);
    let one = line_plot(
        &d.join("one"),
        &LinePlot::new(
            "One point",
            "x",
            "y",
            vec![Series::new("p", vec![2.0], vec![0.0])],
        ),
    )
    .unwrap();
    check_files(&one, 600, 500);
    let o = orbit(
        &d.join("const_orbit"),
        &OrbitPlot::new(
            "Still",
            vec![OrbitData::new("a", vec![1.0; 5], vec![0.0; 5])],
        ),
    )
    .unwrap();
    check_files(&o, 600, 500);
    let s = spectrum(
        &d.join("zero_spec"),
        &SpectrumPlot::new("Zero", vec![0.0, 1.0, 2.0], vec![0.0; 3]),
    )
    .unwrap();
    check_files(&s, 600, 500);
    let w = waterfall(
        &d.join("one_line"),
        &WaterfallPlot::new(
            "One line",
            "λ",
            vec![WaterfallLine {
                label: "λ = 1".into(),
                order: vec![0.0, 1.0, 2.0],
                amplitude: vec![0.0, 1.0, 0.0],
            }],
        ),
    )
    .unwrap();
    check_files(&w, 600, 500);
    let vm = VerdictMap::new(
        "Single",
        "x",
        "y",
        vec![1.0],
        vec![2.0],
        vec![vec!["P3".into()]],
    );
    check_files(&verdict_map(&d.join("single_map"), &vm).unwrap(), 600, 500);
    if std::env::var_os("ROTORFAULT_PLOT_CHECK").is_none() {
        std::fs::remove_dir_all(&d).unwrap();
    }
}

#[test]
fn order_labels_use_the_trade_notation() {
    assert_eq!(order_label(1.0), "1X");
    assert_eq!(order_label(2.0), "2X");
    assert_eq!(order_label(0.5), "1X/2");
    assert_eq!(order_label(1.5), "3X/2");
    assert_eq!(order_label(0.25), "1X/4");
    assert_eq!(order_label(0.1), "1X/10");
    assert_eq!(order_label(0.0), "0");
    assert_eq!(order_label(0.3333), "1X/3");
    assert_eq!(order_label(0.4375), "7X/16");
    assert_eq!(order_label(0.437), "7X/16");
    assert_eq!(order_label(0.4286), "3X/7");
    assert_eq!(order_label(1.234), "1.23X");
}

#[test]
fn campbell_crossings_interpolate_the_1x_line() {
    let c = CampbellCurve {
        label: "1F".into(),
        whirl: Whirl::Forward,
        speed_rpm: vec![0.0, 3000.0],
        freq_hz: vec![28.0, 28.0],
    };
    let x = campbell_crossings(&[c], 1.0);
    assert_eq!(x.len(), 1);
    assert!((x[0].speed_rpm - 1680.0).abs() < 1e-9);
    assert_eq!(x[0].label, "1680 r/min");
}

#[test]
fn verdict_categories_parse() {
    assert_eq!(Category::parse("P1").unwrap(), Category::P1);
    assert_eq!(Category::parse("P4").unwrap(), Category::P4);
    // One parser with the analyses' `Verdict`: what `--json` writes, nothing else.
    assert!(Category::parse("p4").is_err());
    assert!(Category::parse("qp").is_err());
    assert_eq!(Category::parse("").unwrap(), Category::Undetermined);
    assert_eq!(Category::parse("P16").unwrap(), Category::P5Plus);
    assert_eq!(
        Category::parse("quasi-periodic").unwrap(),
        Category::QuasiPeriodic
    );
    assert_eq!(Category::parse("chaotic").unwrap(), Category::Chaotic);
    assert_eq!(Category::parse("transient").unwrap(), Category::Transient);
    assert_eq!(
        Category::parse("undetermined").unwrap(),
        Category::Undetermined
    );
    assert!(Category::parse("P0").is_err());
    assert!(Category::parse("periodic").is_err());
}
