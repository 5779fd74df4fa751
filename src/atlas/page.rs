//! The atlas' files: per run the spectrum, full spectrum, orbit and Bode plot (`fig/`), the
//! signature table as CSV, `index.html` with one section per fault (the four figures side by
//! side for each severity) under the signature table, and the JSON summary.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::{json, Value};

use super::runs::{Atlas, Outcome};
use super::table::Row;
use crate::analysis::signatures::FullSpectrum;
use crate::error::Result;
use crate::io::atomic::write_atomic;
use crate::plot::{self, LinePlot, OrbitPlot, Panel, Series, VMarker};

const UM: f64 = 1e6;

/// The figure stems (relative to the folder, without extension) of one outcome.
#[derive(Debug, Clone, Default)]
pub struct Figures {
    pub spectrum: Option<String>,
    pub full_spectrum: Option<String>,
    pub orbit: Option<String>,
    pub bode: Option<String>,
    /// Amplitude against time through a run-up's dwell at its top speed (oil whirl): a Bode
    /// plot against speed folds the whole dwell onto one speed.
    pub dwell: Option<String>,
}

impl Figures {
    /// Every stem written.
    pub fn stems(&self) -> Vec<&String> {
        [
            &self.spectrum,
            &self.full_spectrum,
            &self.orbit,
            &self.bode,
            &self.dwell,
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

/// Draw the four figures of an outcome into `dir/fig/`; a figure whose run failed is absent.
pub fn outcome_figures(dir: &Path, o: &Outcome, n1: f64) -> Result<Figures> {
    let v = &o.variant;
    let stem = format!("fig/{}_s{}", v.fault.slug(), v.severity);
    let title = if v.severity == 0 {
        format!("{}, {:.0} r/min", v.fault.title(), v.speed_rpm)
    } else {
        format!(
            "{} s{}, {:.0} r/min",
            v.fault.slug(),
            v.severity,
            v.speed_rpm
        )
    };
    let mut f = Figures::default();
    let size = (900, 600);
    if let Ok(r) = &o.steady {
        let orders = r.spectrum_y.orders();
        let amp: Vec<f64> = r.spectrum_y.amplitude.iter().map(|a| a * UM).collect();
        let shown = crate::figures::content_max_order(&orders, &amp);
        let mut s = plot::SpectrumPlot::new(
            format!("Spectrum of y, node {}, {title}", v.node),
            orders,
            amp,
        );
        s.max_order = Some(shown);
        s.size = size;
        let name = format!("{stem}_spectrum");
        plot::spectrum(&dir.join(&name), &s)?;
        f.spectrum = Some(name);

        let full = FullSpectrum::from_spectra(&r.spectrum_y, &r.spectrum_z)?;
        let (fo, fa) = full.two_sided();
        let mut p = plot::FullSpectrumPlot::new(
            format!("Full spectrum of y + iz, node {}, {title}", v.node),
            fo,
            fa.iter().map(|a| a * UM).collect(),
        );
        p.max_order = Some(shown);
        p.size = size;
        let name = format!("{stem}_full_spectrum");
        plot::full_spectrum(&dir.join(&name), &p)?;
        f.full_spectrum = Some(name);

        let o = OrbitPlot::new(
            format!("Orbit of node {}, {title}", v.node),
            vec![crate::figures::orbit_data(
                r,
                &r.classification.verdict.to_string(),
            )],
        );
        let name = format!("{stem}_orbit");
        plot::orbit(&dir.join(&name), &o)?;
        f.orbit = Some(name);
    }
    if let Ok((spec, r)) = &o.runup {
        let um = |x: &[f64]| x.iter().map(|a| a * UM).collect::<Vec<f64>>();
        let mut amp = vec![Series::new(
            "1X",
            r.bode_y.speed_rpm.clone(),
            um(&r.bode_y.amplitude),
        )];
        // A sub-harmonic fault draws the sub-harmonic its run tracked (the run's own period),
        // if any: each period's largest over its stretch (`WindowChoice::leading`: 2X/5 for a
        // P5 whirl at 0.396X, not 1X/5), and of those the largest over the run.
        let peak = |k: f64| {
            r.orders
                .iter()
                .find(|o| o.order == k)
                .map_or(0.0, |o| o.y.amplitude.iter().copied().fold(0.0, f64::max))
        };
        let ord = match v.fault.bode_order() {
            Some(k) if k < 1.0 => r
                .window
                .leading
                .iter()
                .copied()
                .max_by(|a, b| peak(*a).total_cmp(&peak(*b))),
            k => k,
        };
        if let Some(t) = ord.and_then(|k| r.orders.iter().find(|o| o.order == k)) {
            amp.push(
                Series::new(
                    plot::order_label(t.order),
                    t.y.speed_rpm.clone(),
                    um(&t.y.amplitude),
                )
                .dashed(),
            );
        }
        // A log axis: the fault's order is often 1 % of 1X (a crack's 2X at N₁/2), invisible
        // on a linear one. Values below 1e-4 of the largest are clipped to that floor.
        clip_to_floor(&mut amp, 1e-4);
        let mut b = LinePlot::new(
            format!(
                "Bode plot of y (log amplitude), node {}, run-up at {:.0} r/min/s",
                v.node, spec.rate_rpm_per_s
            ),
            "speed (r/min)",
            "0-peak (µm)",
            amp,
        );
        b.panels[0].log_y = true;
        // Unwrapped along the run, as `runup` draws it: the lag of a response past a critical
        // grows beyond −180° instead of jumping to +180° where arg X wraps.
        b.panels.push(Panel::new(
            "1X phase, unwrapped (°)",
            vec![Series::new(
                "1X",
                r.bode_y.speed_rpm.clone(),
                r.bode_y.phase_unwrapped_deg(),
            )],
        ));
        let (lo, hi) = (
            spec.from_rpm.min(spec.to_rpm),
            spec.from_rpm.max(spec.to_rpm),
        );
        let mut marks = vec![(n1, "N₁".to_string())];
        if let Some(k) = ord.filter(|&k| k > 1.0) {
            marks.push((n1 / k, format!("N₁/{k:.0}")));
        }
        b.markers = marks
            .into_iter()
            .filter(|(x, _)| *x > lo && *x < hi)
            .map(|(x, label)| VMarker { x, label })
            .collect();
        b.size = size;
        let name = format!("{stem}_bode");
        plot::line_plot(&dir.join(&name), &b)?;
        f.bode = Some(name);
        if let Some((d, tr)) = super::table::dwell_with_track(spec, r) {
            let name = format!("{stem}_dwell");
            plot::line_plot(&dir.join(&name), &dwell_plot(v.node, &tr, &d, size))?;
            f.dwell = Some(name);
        }
    }
    Ok(f)
}

/// The run-up of a variant with a dwell against time: 1X and the non-synchronous rest of y
/// (log) over the dwell's window ([`super::table::dwell_track`]), the speed below, the dwell
/// shaded, its growth in the title.
fn dwell_plot(
    node: usize,
    tr: &crate::analysis::order_tracking::Tracked,
    d: &super::table::Dwell,
    size: (u32, u32),
) -> LinePlot {
    let t = &tr.time_s;
    let um = |x: &[f64]| x.iter().map(|a| a * UM).collect::<Vec<f64>>();
    let mut amp = vec![
        Series::new(
            format!("1X over {}-rev windows", d.window_revs),
            t.clone(),
            um(&tr.amplitude),
        ),
        Series::new(
            "non-1X: all of y but 1X",
            t.clone(),
            um(&super::table::non_synchronous(tr)),
        )
        .dashed(),
    ];
    let top = clip_to_floor(&mut amp, 1e-5);
    // Whole decades, with two and a half above the largest value for the legend (on a log axis
    // the plot adds no headroom of its own, and the legend covered the ramp's curves).
    let lo = amp
        .iter()
        .flat_map(|s| s.y.iter())
        .copied()
        .fold(f64::INFINITY, f64::min);
    let decade = |x: f64, up: bool| {
        let e = x.log10();
        10f64.powf(if up { e.ceil() } else { e.floor() })
    };
    let y_range =
        (lo.is_finite() && top > 0.0).then(|| (decade(lo, false), decade(top * 300.0, true)));
    let mut p = LinePlot::new(
        format!(
            "Dwell at {:.0} r/min ({:.0} rev), node {node}: non-1X {} → {} µm, {:.1} e-folds",
            d.rpm,
            d.revolutions,
            sig3(d.start_m * UM),
            sig3(d.end_m * UM),
            d.efolds,
        ),
        "time (s)",
        "y, 0-peak (µm)",
        amp,
    );
    p.panels[0].log_y = true;
    p.panels[0].y_range = y_range;
    p.panels.push(Panel::new(
        "speed (r/min)",
        vec![Series::new("speed", t.clone(), tr.speed_rpm.clone())],
    ));
    p.bands.push(plot::Band {
        x0: d.from_s,
        x1: d.to_s,
        label: format!(
            "dwell; {:.1} e-folds in its last quarter",
            d.efolds_last_quarter
        ),
    });
    p.size = size;
    p
}

/// Three significant digits (`0.0261`, `534`).
fn sig3(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return format!("{x}");
    }
    let dec = (2 - x.log10().floor() as i32).max(0) as usize;
    format!("{x:.dec$}")
}

/// Raise every value of `amp` to `rel` times the largest (1e-6 if all are zero), for a log
/// axis; returns the largest.
fn clip_to_floor(amp: &mut [Series], rel: f64) -> f64 {
    let top = amp
        .iter()
        .flat_map(|s| s.y.iter())
        .copied()
        .fold(0.0, f64::max);
    let floor = if top > 0.0 { rel * top } else { 1e-6 };
    for s in amp.iter_mut() {
        s.y.iter_mut().for_each(|y| *y = y.max(floor));
    }
    top
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// After `load`, `<body>` gets `data-images` and `data-images-ok` (read by `.ci/check-index`),
/// and a failed image is logged as a console error.
const IMAGE_CHECK: &str = "<script>window.addEventListener('load',function(){var im=document.images,bad=[];\
for(var i=0;i<im.length;i++){if(!im[i].complete||im[i].naturalWidth===0){bad.push(im[i].getAttribute('src'));}}\
document.body.setAttribute('data-images',String(im.length));\
document.body.setAttribute('data-images-ok',bad.length===0?'true':'false');\
if(bad.length){console.error('images failed to load: '+bad.join(' '));}});</script>\n";

const CSS: &str = "\
body{font-family:'DejaVu Sans',Verdana,Helvetica,Arial,sans-serif;margin:0 auto;max-width:1900px;\
padding:1.2em 1.5em 3em;color:#1a1a1a;background:#fff;line-height:1.4}\
h1{font-size:1.5em;border-bottom:2px solid #0072B2;padding-bottom:.3em}\
h2{font-size:1.2em;margin-top:2em;color:#0b3d5c;border-bottom:1px solid #ccc}\
.sev{display:grid;grid-template-columns:repeat(4,minmax(0,1fr));gap:.5em;margin:.4em 0 1em}\
.sevhead{font-weight:bold;margin-top:.8em}\
figure{margin:0;border:1px solid #ddd;padding:.3em;background:#fafafa}\
figure img{width:100%;height:auto;display:block;background:#fff}\
.failed{background:#fde8e8;border:1px solid #d55e00;padding:.5em;margin:.4em 0}\
.skipped{background:#f3f3f3;border:1px solid #999;padding:.5em}\
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}\
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}\
th{background:#e8f1f8}td.yes{background:#e3f4e3}td.no{background:#fde8e8}\
td.partly{background:#fff5d6}code{font-family:'DejaVu Sans Mono',monospace}";

fn verdict_class(v: &str) -> &'static str {
    if v.starts_with("yes") {
        "yes"
    } else if v.starts_with("partly") {
        "partly"
    } else {
        "no"
    }
}

/// The signature table's cell for a row's severities: each severity's computed text.
fn shown(row: &Row) -> String {
    if let Some(why) = &row.skipped {
        return format!("skipped: {why}");
    }
    row.severities
        .iter()
        .map(|s| {
            let what = match (&s.check, s.failed.first()) {
                (Some(c), _) => format!("{}{}", c.text, if c.met { " ✓" } else { " ✗" }),
                (None, Some(e)) => format!("FAILED: {e}"),
                (None, None) => "—".into(),
            };
            if s.severity == 0 {
                what
            } else {
                format!("s{} ({}): {what}", s.severity, s.label)
            }
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

fn dominant(row: &Row) -> String {
    // The dominant orders of the most severe run that ran.
    row.severities
        .iter()
        .rev()
        .find_map(|s| s.measures.as_ref())
        .map(|m| {
            m.dominant
                .iter()
                .map(|l| {
                    format!(
                        "{}{} ({:.2}×1X)",
                        plot::order_label(l.order),
                        if l.backward_share > 0.5 { " bw" } else { "" },
                        l.ratio_to_1x
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

/// The signature table as CSV (one line per fault and severity).
pub fn table_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "fault,severity,label,speed_rpm,node,expectation,met,characteristic_value,shown,\
         one_x_um,two_x_um,half_x_um,subharmonic_ratio,superharmonic_ratio,backward_fraction,\
         largest_subsynchronous_order,verdict,failed\n",
    );
    let q = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
    let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.6e}"));
    for r in rows {
        if let Some(why) = &r.skipped {
            let _ = writeln!(
                s,
                "{},,,,,{},skipped,,{},,,,,,,,,",
                r.fault,
                q(r.expectation),
                q(why)
            );
            continue;
        }
        for v in &r.severities {
            let m = v.measures.as_ref();
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.fault,
                v.severity,
                q(&v.label),
                v.speed_rpm,
                v.node,
                q(r.expectation),
                v.check
                    .as_ref()
                    .map_or("failed", |c| if c.met { "yes" } else { "no" }),
                num(v.check.as_ref().map(|c| c.value)),
                q(&v.check.as_ref().map_or(String::new(), |c| c.text.clone())),
                num(m.map(|m| m.one_x_m * UM)),
                num(m.map(|m| m.two_x_m * UM)),
                num(m.map(|m| m.half_x_m * UM)),
                num(m.and_then(|m| m.subharmonic_ratio)),
                num(m.and_then(|m| m.superharmonic_ratio)),
                num(m.map(|m| m.backward_fraction)),
                num(m.and_then(|m| m.largest_subsynchronous.as_ref().map(|l| l.order))),
                m.map_or(String::new(), |m| q(&m.verdict)),
                q(&v.failed.join("; "))
            );
        }
    }
    s
}

/// Write `dir/index.html`: the signature table, then one section per fault.
pub fn write_page(
    dir: &Path,
    atlas: &Atlas,
    rows: &[Row],
    figs: &[Vec<Figures>],
    command: &str,
) -> Result<()> {
    let mut h = String::new();
    let title = format!("rotorfault fault atlas — {}", atlas.name);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
        t = esc(&title)
    );
    let b = &atlas.budget;
    let _ = writeln!(
        h,
        "<p><code>{}</code></p><p>Running speed {:.0} r/min; first critical speed of the healthy \
         rig N₁ = {:.0} r/min; rotor mass M = {:.3} kg; main disc at node {}. Steady runs: {} \
         revolutions recorded after {} (×3 for oil whirl) at {} samples per revolution, from the \
         linear steady state; run-ups: {:.0} revolutions from 0.3 N₁ to max(1.3 N₁, 1.05 N) (oil \
         whirl: to its speed, then a dwell there; rub: to its speed, over five times as many \
         revolutions) at a constant rate, tracked at 1X, 2X and 3X, and at every k/p below 1X over \
         a window of p revolutions where the run's own section shows period p (the Bode draws the \
         largest of them). {} \
         faults × severities ran in {:.1} s wall.</p>",
        esc(command),
        atlas.speed_rpm,
        atlas.n1_rpm,
        atlas.mass,
        atlas.main_disc,
        b.revs,
        b.transient,
        b.samples_per_rev,
        b.runup_revs,
        rows.iter().map(|r| r.severities.len()).sum::<usize>(),
        atlas.wall_s
    );
    if !atlas.healthy_notes.is_empty() {
        let _ = writeln!(
            h,
            "<p>Healthy rig: {}.</p>",
            esc(&atlas.healthy_notes.join("; "))
        );
    }
    h.push_str(
        "<h2>Signature table</h2>\n<p>Computed from the runs: the handbook expectation of each \
         fault, the number that tests it (its threshold in the last column), each severity's \
         value (✓ met, ✗ not), the dominant lines of the most severe run (semi-major axes of the \
         full spectrum; bw: backward), and whether the characteristic number grows with the \
         severity.</p>\n<table>\n<thead><tr><th>fault</th><th>handbook</th><th>met</th>\
         <th>what the simulations showed</th><th>dominant lines (most severe)</th>\
         <th>grows with severity</th><th>test</th></tr></thead>\n<tbody>\n",
    );
    for r in rows {
        let mono = match r.monotone {
            Some(true) => "yes",
            Some(false) => "no",
            None => "—",
        };
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{}\">{}</a></td><td>{}</td><td class=\"{}\">{}</td><td>{}</td>\
             <td>{}</td><td>{mono}</td><td>{}</td></tr>",
            r.fault,
            esc(r.title),
            esc(r.expectation),
            verdict_class(&r.verdict),
            esc(&r.verdict),
            esc(&shown(r)),
            esc(&dominant(r)),
            esc(r.criterion)
        );
    }
    h.push_str(
        "</tbody></table>\n<p>Files: <a href=\"signature_table.csv\">signature_table.csv</a>, \
         <a href=\"summary.json\">summary.json</a>.</p>\n",
    );
    for ((s, r), f) in atlas.sections.iter().zip(rows).zip(figs) {
        let _ = writeln!(
            h,
            "<section id=\"{}\">\n<h2>{}</h2>",
            r.fault,
            esc(s.fault.title())
        );
        if let Some(why) = &s.skipped {
            let _ = writeln!(h, "<p class=\"skipped\">Skipped: {}</p>", esc(why));
            h.push_str("</section>\n");
            continue;
        }
        let _ = writeln!(
            h,
            "<p>{}</p><p>Handbook: {}. Test: {}.</p>",
            esc(&s.how),
            esc(r.expectation),
            esc(r.criterion)
        );
        for (sev, figs) in r.severities.iter().zip(f) {
            let head = if sev.severity == 0 {
                format!(
                    "{}, {:.0} r/min, node {}",
                    sev.label, sev.speed_rpm, sev.node
                )
            } else {
                format!(
                    "Severity {}: {}, {:.0} r/min, node {}",
                    sev.severity, sev.label, sev.speed_rpm, sev.node
                )
            };
            let res = match &sev.check {
                Some(c) => format!(
                    " — {} ({}){}",
                    c.text,
                    if c.met { "met" } else { "not met" },
                    sev.measures
                        .as_ref()
                        .map(|m| format!("; {}, {} precession", m.verdict, m.precession))
                        .unwrap_or_default()
                ),
                None => String::new(),
            };
            let _ = writeln!(
                h,
                "<div class=\"sevhead\">{}{}</div>",
                esc(&head),
                esc(&res)
            );
            for e in &sev.failed {
                let _ = writeln!(h, "<div class=\"failed\">FAILED — {}</div>", esc(e));
            }
            if !figs.stems().is_empty() {
                h.push_str("<div class=\"sev\">\n");
                for stem in figs.stems() {
                    let png = format!("{stem}.png");
                    let _ = writeln!(
                        h,
                        "<figure><a href=\"{png}\"><img src=\"{png}\" alt=\"{}\"></a></figure>",
                        esc(stem)
                    );
                }
                h.push_str("</div>\n");
            }
        }
        h.push_str("</section>\n");
    }
    h.push_str(IMAGE_CHECK);
    h.push_str("</body>\n</html>\n");
    write_atomic(&dir.join("index.html"), h.as_bytes())
}

/// The JSON summary: the rig, the budget, the rows with every severity's results.
pub fn summary(atlas: &Atlas, rows: &[Row], figs: &[Vec<Figures>]) -> Value {
    let faults: Vec<Value> = rows
        .iter()
        .zip(figs)
        .zip(&atlas.sections)
        .map(|((r, f), s)| {
            let mut v = serde_json::to_value(r).unwrap_or(Value::Null);
            if let Some(o) = v.as_object_mut() {
                o.insert("how".into(), json!(s.how));
                o.insert(
                    "figures".into(),
                    json!(f
                        .iter()
                        .map(|x| x
                            .stems()
                            .iter()
                            .map(|s| format!("{s}.png"))
                            .collect::<Vec<_>>())
                        .collect::<Vec<_>>()),
                );
            }
            v
        })
        .collect();
    let b = &atlas.budget;
    json!({
        "name": atlas.name,
        "speed_rpm": atlas.speed_rpm,
        "n1_rpm": atlas.n1_rpm,
        "rotor_mass_kg": atlas.mass,
        "main_disc": atlas.main_disc,
        "healthy_notes": atlas.healthy_notes,
        "budget": {"revs": b.revs, "transient": b.transient, "samples_per_rev": b.samples_per_rev,
                   "runup_revs": b.runup_revs, "runup_samples_per_rev": b.runup_samples_per_rev},
        "faults": faults,
        "wall_s": atlas.wall_s,
        "complete": true,
    })
}

/// Every file the page refers to exists (images and data files but `summary.json`, written
/// last by the caller).
pub fn check_written(dir: &Path, figs: &[Vec<Figures>]) -> Result<()> {
    for f in figs.iter().flatten() {
        for s in f.stems() {
            let p = dir.join(format!("{s}.png"));
            if !p.is_file() {
                return Err(crate::Error::numerical(format!(
                    "atlas: figure {} was not written",
                    p.display()
                )));
            }
        }
    }
    Ok(())
}
