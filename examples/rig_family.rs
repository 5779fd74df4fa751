//! The family of seed rigs: how much of the seed's Table 4 the unknown geometry explains.
//!
//! `cargo run --release --example rig_family -- [--grid small|full] [--out DIR] [--quick]`
//!
//! Every rig of the family has the seed's two critical speeds: for each choice of the free
//! geometry (shaft diameter, disc diameter and width; the disc bore follows the shaft) the two
//! span lengths (bearing–disc, 7 elements each side, and disc–disc, 11 elements) are fitted with
//! [`rotorfault::fit`] to 1680 and 6450 r/min, undamped as in `docs/seed-rig.md`. The ratio of
//! outer to inner span is then an outcome of the fit, not a free parameter. Each rig runs every
//! Table 4 point of `reproduce ma2013` (same run specification as the full reproduction, without
//! the bifurcation diagrams) with gravity on and off; the shipped rig runs a third time from the
//! static equilibrium at rest (gravity on) to show what the start does.
//!
//! Writes `DIR/family.csv` (one row per run, appended as runs finish), `DIR/runs/*.json` (the
//! Table 4 rows of each run) and `DIR/family.png` (agreement over the family).
//! `--grid small`: the shipped rig plus one-at-a-time changes (5 rigs, 11 runs);
//! `--grid full`: shaft 9/10/11 mm × disc Ø70/75/80 mm × width 20/25/30 mm (27 rigs, 55 runs).
//! `--grid overhang`: the shipped rig and overhangs of 30 and 60 mm beyond the right journal.
//! `--starts`: the shipped rig only, from three starts (linear steady state, rest at the static
//! equilibrium, u = v = 0), gravity on and off. `--only TAG,…` runs just those jobs (tags as in
//! `runs/`, e.g. `d10_D75_w30_nog_linear`), `--append` adds rows to an existing `family.csv`.
//! `--plot-only` redraws the figure from an existing `family.csv`.

use plotters::prelude::*;
use rotorfault::fit::{self, lm, Evaluation, Problem};
use rotorfault::model::case::Direction;
use rotorfault::model::{load_case_str, CaseSource, LinearSupport, Model};
use rotorfault::reproduce::ma2013;
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::Initial;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, Copy)]
struct Rig {
    shaft_od: f64,
    disc_od: f64,
    disc_width: f64,
    /// Shaft beyond the right journal (node 26), m; 0 for none. Three elements appended as a
    /// fourth shaft row (nodes 27–29), so the seed's node numbers are kept: the free end of a
    /// rig's drive side. A left overhang would renumber every node and is not parametrised.
    overhang: f64,
}

const SHIPPED: Rig = Rig {
    shaft_od: 0.010,
    disc_od: 0.075,
    disc_width: 0.025,
    overhang: 0.0,
};

/// Elements of the overhang row.
const OVERHANG_ELEMENTS: usize = 3;

impl Rig {
    fn label(&self) -> String {
        let o = if self.overhang > 0.0 {
            format!("_o{:.0}", self.overhang * 1e3)
        } else {
            String::new()
        };
        format!(
            "d{:.0}_D{:.0}_w{:.0}{o}",
            self.shaft_od * 1e3,
            self.disc_od * 1e3,
            self.disc_width * 1e3
        )
    }
    /// The shipped case text, with the overhang row appended when there is one.
    fn case_text(&self) -> String {
        let mut t = ma2013::CASE_TEXT.to_string();
        if self.overhang > 0.0 {
            let _ = write!(
                t,
                "\n# Overhang beyond the right journal (rig_family)\n[[shaft]]\nlength = {:e}\n\
                 od = {:e}\nmaterial = \"steel\"\nn = {OVERHANG_ELEMENTS}\n",
                self.overhang / OVERHANG_ELEMENTS as f64,
                self.shaft_od
            );
        }
        t
    }
    fn geometry_sets(&self) -> Vec<String> {
        let mut s = Vec::new();
        let rows = if self.overhang > 0.0 { 4 } else { 3 };
        for i in 0..rows {
            s.push(format!("shaft[{i}].od={:e}", self.shaft_od));
        }
        for i in 0..2 {
            s.push(format!("disc[{i}].od={:e}", self.disc_od));
            s.push(format!("disc[{i}].width={:e}", self.disc_width));
            s.push(format!("disc[{i}].id={:e}", self.shaft_od));
        }
        s
    }
}

fn grid(name: &str) -> Vec<Rig> {
    match name {
        "small" => vec![
            SHIPPED,
            Rig {
                shaft_od: 0.009,
                ..SHIPPED
            },
            Rig {
                shaft_od: 0.011,
                ..SHIPPED
            },
            Rig {
                disc_width: 0.020,
                ..SHIPPED
            },
            Rig {
                disc_width: 0.030,
                ..SHIPPED
            },
        ],
        "full" => {
            let mut v = Vec::new();
            for d in [0.009, 0.010, 0.011] {
                for od in [0.070, 0.075, 0.080] {
                    for w in [0.020, 0.025, 0.030] {
                        v.push(Rig {
                            shaft_od: d,
                            disc_od: od,
                            disc_width: w,
                            overhang: 0.0,
                        });
                    }
                }
            }
            v
        }
        "overhang" => vec![
            SHIPPED,
            Rig {
                overhang: 0.030,
                ..SHIPPED
            },
            Rig {
                overhang: 0.060,
                ..SHIPPED
            },
        ],
        other => panic!("--grid {other}: small, full or overhang"),
    }
}

fn seed_source(rig: &Rig) -> CaseSource {
    CaseSource::from_str(&rig.case_text(), "cases/ma2013.toml").expect("shipped case")
}

/// Fits the two spans of `rig` to the seed's undamped critical speeds; returns the sets.
fn fit_spans(rig: &Rig) -> (Vec<String>, [f64; 2], f64) {
    let mut source = seed_source(rig);
    for s in rig.geometry_sets() {
        source.set(&s).expect("geometry override");
    }
    // Undamped critical speeds, as the shipped rig was calibrated (docs/seed-rig.md).
    source.set("damping.rayleigh.xi1=0.0").unwrap();
    source.set("damping.rayleigh.xi2=0.0").unwrap();
    let problem = Problem {
        source,
        params: vec![
            fit::parse_param("shaft[0].length,shaft[2].length=0.005:0.08").unwrap(),
            fit::parse_param("shaft[1].length=0.003:0.06").unwrap(),
        ],
        targets: vec![
            fit::parse_target("critical[1]=1680±1").unwrap(),
            fit::parse_target("critical[2]=6450±1").unwrap(),
        ],
        evaluation: Evaluation {
            support: LinearSupport::Contact,
            speeds_rpm: vec![],
            direction: Direction::Y,
        },
        settings: lm::Settings::default(),
    };
    let t = Instant::now();
    let r = fit::fit(&problem).unwrap_or_else(|e| panic!("{}: fit: {e}", rig.label()));
    assert!(r.converged, "{}: fit did not converge", rig.label());
    let (lo, li) = (r.params[0].value, r.params[1].value);
    let mut sets = rig.geometry_sets();
    for (i, l) in [(0, lo), (1, li), (2, lo)] {
        sets.push(format!("shaft[{i}].length={l:e}"));
    }
    (sets, [lo, li], t.elapsed().as_secs_f64())
}

struct Count {
    agreed: usize,
    compared: usize,
    by_study: Vec<(String, usize, usize)>,
}

/// `ma2013::run_study` on the rig's own case text (the overhang row is not an override).
fn run_study(
    text: &str,
    study: &ma2013::Study,
    sets: &[String],
    base: &RunSpec,
) -> Vec<ma2013::PointOutcome> {
    use rayon::prelude::*;
    study
        .points
        .par_iter()
        .map(|&(value, _)| {
            let (mut s, speed) = study.overrides(value);
            s.extend(sets.iter().cloned());
            let built =
                load_case_str(text, "cases/ma2013.toml", &s).and_then(|c| Model::from_case(&c));
            let mut spec = base.clone();
            spec.speed_rpm = speed;
            ma2013::PointOutcome {
                value,
                speed_rpm: speed,
                result: built.and_then(|m| run_point(&m, &spec)),
            }
        })
        .collect()
}

fn run_table4(rig: &Rig, sets: &[String], initial: Initial, quick: bool) -> (Count, String) {
    let mut spec = RunSpec::new(ma2013::N1);
    spec.initial = initial;
    if quick {
        spec.transient = 200;
        spec.revs = 1000;
        spec.lyapunov_revs = 200;
    } else {
        spec.transient = 500;
        spec.revs = 1200;
        spec.lyapunov_revs = 400;
    }
    use rayon::prelude::*;
    let text = rig.case_text();
    let studies = ma2013::studies();
    let rows: Vec<Vec<ma2013::Table4Row>> = studies
        .par_iter()
        .map(|s| ma2013::table4_rows(s, &run_study(&text, s, sets, &spec)))
        .collect();
    let mut count = Count {
        agreed: 0,
        compared: 0,
        by_study: Vec::new(),
    };
    for (s, r) in studies.iter().zip(&rows) {
        let c = r.iter().filter(|x| x.agree.is_some()).count();
        let a = r.iter().filter(|x| x.agree == Some(true)).count();
        count.agreed += a;
        count.compared += c;
        count
            .by_study
            .push((format!("C{}-{}", s.condition, s.kind.as_str()), a, c));
    }
    let flat: Vec<&ma2013::Table4Row> = rows.iter().flatten().collect();
    let json = serde_json::to_string_pretty(&flat).expect("rows serialise");
    (count, json)
}

fn main() {
    rotorfault::deterministic();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let out = PathBuf::from(flag("--out").unwrap_or_else(|| "out/rig-family".into()));
    let grid_name = flag("--grid").unwrap_or_else(|| "small".into());
    let quick = args.iter().any(|a| a == "--quick");
    std::fs::create_dir_all(out.join("runs")).expect("output folder");
    let csv = out.join("family.csv");
    if args.iter().any(|a| a == "--plot-only") {
        plot(&csv, &out.join("family.png"));
        return;
    }
    let append = args.iter().any(|a| a == "--append");
    let mut f = if append {
        std::fs::OpenOptions::new()
            .append(true)
            .open(&csv)
            .expect("--append: family.csv")
    } else {
        let mut f = std::fs::File::create(&csv).expect("family.csv");
        writeln!(
            f,
            "rig,shaft_od_mm,disc_od_mm,disc_width_mm,outer_elem_mm,inner_elem_mm,outer_to_inner,\
             gravity,initial,agreed,compared,by_study,fit_s,run_s"
        )
        .unwrap();
        f
    };
    let total = Instant::now();
    // Jobs in order of value: the shipped case as it is (no fit: its lengths are its own
    // calibration, 22.8/15.0 mm) with gravity on and off, the other rigs, the start at rest last.
    let mut jobs: Vec<(Rig, bool, Initial)> = Vec::new();
    if args.iter().any(|a| a == "--starts") {
        // The start alone, on the shipped rig: the linear steady state (reproduce's), the
        // static equilibrium at rest, and u = v = 0, with gravity on and off.
        for gravity in [true, false] {
            for initial in [
                Initial::LinearSteadyState,
                Initial::Equilibrium,
                Initial::Zero,
            ] {
                jobs.push((SHIPPED, gravity, initial));
            }
        }
    } else {
        for rig in grid(&grid_name) {
            jobs.push((rig, true, Initial::LinearSteadyState));
            jobs.push((rig, false, Initial::LinearSteadyState));
        }
        jobs.push((SHIPPED, true, Initial::Equilibrium));
    }
    let init_name = |i: &Initial| match i {
        Initial::Equilibrium => "rest",
        Initial::Zero => "zero",
        _ => "linear",
    };
    let tag_of = |rig: &Rig, gravity: bool, i: &Initial| {
        format!(
            "{}_{}_{}",
            rig.label(),
            if gravity { "g" } else { "nog" },
            init_name(i)
        )
    };
    // `--only TAG,TAG`: just these jobs (e.g. the ones a previous run did not reach).
    if let Some(only) = flag("--only") {
        let keep: Vec<&str> = only.split(',').collect();
        jobs.retain(|(r, g, i)| keep.contains(&tag_of(r, *g, i).as_str()));
        assert!(!jobs.is_empty(), "--only {only}: no such job");
    }
    let mut fitted: Vec<(String, Vec<String>, [f64; 2], f64)> = Vec::new();
    for (rig, gravity, initial) in jobs {
        let label = rig.label();
        let (sets, [lo, li], fit_s) = if label == SHIPPED.label() {
            (Vec::new(), [0.0228, 0.015], 0.0)
        } else if let Some(f) = fitted.iter().find(|f| f.0 == label) {
            (f.1.clone(), f.2, f.3)
        } else {
            let (sets, l, fit_s) = fit_spans(&rig);
            eprintln!(
                "{label}: spans {:.4} / {:.4} mm per element (fit {fit_s:.2} s)",
                l[0] * 1e3,
                l[1] * 1e3
            );
            fitted.push((label.clone(), sets.clone(), l, fit_s));
            (sets, l, fit_s)
        };
        let mut s = sets.clone();
        s.push(format!("gravity.enabled={gravity}"));
        let init = init_name(&initial);
        let tag = tag_of(&rig, gravity, &initial);
        let t = Instant::now();
        let (count, json) = run_table4(&rig, &s, initial, quick);
        let run_s = t.elapsed().as_secs_f64();
        std::fs::write(out.join("runs").join(format!("{tag}.json")), json).unwrap();
        let mut by = String::new();
        for (name, a, c) in &count.by_study {
            let _ = write!(by, "{name}:{a}/{c} ");
        }
        writeln!(
            f,
            "{label},{},{},{},{:.6},{:.6},{:.5},{},{init},{},{},{},{fit_s:.2},{run_s:.1}",
            rig.shaft_od * 1e3,
            rig.disc_od * 1e3,
            rig.disc_width * 1e3,
            lo * 1e3,
            li * 1e3,
            7.0 * lo / (11.0 * li),
            if gravity { "on" } else { "off" },
            count.agreed,
            count.compared,
            by.trim(),
        )
        .unwrap();
        f.flush().unwrap();
        eprintln!("{tag}: {}/{} ({run_s:.0} s)", count.agreed, count.compared);
    }
    eprintln!("total {:.0} s", total.elapsed().as_secs_f64());
    plot(&csv, &out.join("family.png"));
}

/// Agreement count over the full grid, as heat maps: one panel per shaft diameter (columns)
/// and gravity setting (rows), one cell per disc diameter × disc width, the count written in
/// it; the shipped rig's cell outlined. Runs from the linear start without overhang only (the
/// starts and overhangs are tables in docs/reproduction.md); a rig run twice counts its last row.
fn plot(csv: &Path, png: &Path) {
    use std::collections::HashMap;
    rotorfault::plot::style::ensure_font();
    let text = std::fs::read_to_string(csv).expect("family.csv");
    // (d, D, w, gravity on) → agreed, in mm.
    let mut count: HashMap<(i64, i64, i64, bool), usize> = HashMap::new();
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        if c.len() < 11 || c[8] != "linear" || c[0].contains("_o") {
            continue;
        }
        let mm = |s: &str| s.parse::<f64>().map(|v| v.round() as i64).unwrap_or(-1);
        if let Ok(a) = c[9].parse() {
            count.insert((mm(c[1]), mm(c[2]), mm(c[3]), c[7] == "on"), a);
        }
    }
    let (ds, dos, ws) = ([9i64, 10, 11], [70i64, 75, 80], [20i64, 25, 30]);
    let root = BitMapBackend::new(png, (1200, 820)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let (head, body) = root.split_vertically(90);
    let top = plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Top,
    );
    head.draw_text(
        "Table 4 agreement (points of 50) over the family of seed rigs",
        &("sans-serif", 26).into_text_style(&head).pos(top),
        (600, 14),
    )
    .unwrap();
    head.draw_text(
        "every rig has the seed's 1680/6450 r/min (spans fitted); shaft d, disc diameter D and width w in mm; darker: more points agree; outlined: the shipped rig",
        &("sans-serif", 16).into_text_style(&head).pos(top),
        (600, 56),
    )
    .unwrap();
    let panels = body.split_evenly((2, 3));
    let centre = plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    );
    let shade = |a: usize| {
        let t = ((a as f64 - 18.0) / 12.0).clamp(0.0, 1.0);
        let mix = |lo: f64, hi: f64| (lo + (hi - lo) * t).round() as u8;
        (
            RGBColor(mix(222.0, 8.0), mix(235.0, 48.0), mix(247.0, 107.0)),
            t > 0.55,
        )
    };
    for (k, panel) in panels.iter().enumerate() {
        let (gravity, d) = (k < 3, ds[k % 3]);
        let mut ch = ChartBuilder::on(panel)
            .caption(
                format!("d = {d} mm, gravity {}", if gravity { "on" } else { "off" }),
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(64)
            .build_cartesian_2d((0..2i32).into_segmented(), (0..2i32).into_segmented())
            .unwrap();
        let seg = |v: &SegmentValue<i32>, names: &[i64]| match v {
            SegmentValue::CenterOf(i) if (0..3).contains(i) => names[*i as usize].to_string(),
            _ => String::new(),
        };
        ch.configure_mesh()
            .disable_mesh()
            .x_desc("w (mm)")
            .y_desc("D (mm)")
            .x_label_formatter(&|v| seg(v, &ws))
            .y_label_formatter(&|v| seg(v, &dos))
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .unwrap();
        for (j, od) in dos.iter().enumerate() {
            for (i, w) in ws.iter().enumerate() {
                let (i, j) = (i as i32, j as i32);
                let cell = [
                    (SegmentValue::Exact(i), SegmentValue::Exact(j)),
                    (SegmentValue::Exact(i + 1), SegmentValue::Exact(j + 1)),
                ];
                let Some(&a) = count.get(&(d, *od, *w, gravity)) else {
                    ch.draw_series(std::iter::once(Rectangle::new(
                        cell,
                        RGBColor(245, 245, 245).filled(),
                    )))
                    .unwrap();
                    ch.draw_series(std::iter::once(Text::new(
                        "not run",
                        (SegmentValue::CenterOf(i), SegmentValue::CenterOf(j)),
                        ("sans-serif", 15)
                            .into_font()
                            .color(&RGBColor(120, 120, 120)),
                    )))
                    .unwrap();
                    continue;
                };
                let (fill, dark) = shade(a);
                ch.draw_series(std::iter::once(Rectangle::new(cell.clone(), fill.filled())))
                    .unwrap();
                let ink = if dark { WHITE } else { BLACK };
                ch.draw_series(std::iter::once(Text::new(
                    a.to_string(),
                    (SegmentValue::CenterOf(i), SegmentValue::CenterOf(j)),
                    ("sans-serif", 24).into_font().color(&ink).pos(centre),
                )))
                .unwrap();
                if (d, *od, *w) == (10, 75, 25) {
                    ch.draw_series(std::iter::once(Rectangle::new(cell, BLACK.stroke_width(4))))
                        .unwrap();
                }
            }
        }
    }
    root.present().unwrap();
}
