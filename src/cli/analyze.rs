//! `analyze`: the run analyses applied to two probe signals read from a CSV file
//! (docs/analyze.md): resampling at equal shaft angles, harmonics, full spectrum, orbit shape,
//! Poincaré section and verdict ([`crate::analysis::measured`]).

use super::args::AnalyzeArgs;
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::analysis::measured::{analyse_measured, MeasuredAnalysis};
use crate::analysis::resample::{
    data_samples_per_rev, keyphasor_marks, regularise_marks, ShaftAngle, MARK_FIT_TOLERANCE,
};
use crate::io::signals::{read_signal_columns, ColumnRef};
use crate::plot::{self, OrbitData, OrbitPlot, PoincarePanel, PoincarePlot};
use serde_json::{json, Value};
use std::path::Path;

/// Fewest samples per revolution accepted for the resampled record.
const MIN_SAMPLES_PER_REV: usize = 8;
/// Revolutions drawn in the orbit (the last ones).
const ORBIT_REVS: usize = 40;
const UM: f64 = 1e6;

/// The signals of the file in SI units and how the shaft angle is known.
struct Input {
    t: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    angle: ShaftAngle,
    names: Vec<String>,
    /// Warnings of the reading.
    notes: Vec<String>,
}

fn read_input(a: &AnalyzeArgs) -> CliResult<Input> {
    let file = a.signals.display();
    let cols: Vec<ColumnRef> = a.columns.split(',').map(ColumnRef::parse).collect();
    if cols.len() != 3 || a.columns.split(',').any(|c| c.trim().is_empty()) {
        return Err(CliError::usage(format!(
            "--columns {}: three columns needed, time, y and z (names or 1-based positions)",
            a.columns
        )));
    }
    let mut want = cols;
    if let Some(k) = &a.keyphasor {
        want.push(ColumnRef::parse(k));
    }
    let data = read_signal_columns(&a.signals, &want)?;
    let t_scale = match a.time_unit.as_str() {
        "ms" => 1e-3,
        "us" => 1e-6,
        _ => 1.0,
    };
    let x_scale = match a.unit.as_str() {
        "mm" => 1e-3,
        "um" => 1e-6,
        _ => 1.0,
    };
    let mut notes = Vec::new();
    let t: Vec<f64> = data.columns[0].iter().map(|v| v * t_scale).collect();
    let y: Vec<f64> = data.columns[1].iter().map(|v| v * x_scale).collect();
    let z: Vec<f64> = data.columns[2].iter().map(|v| v * x_scale).collect();
    let angle = match (a.rpm, &data.columns.get(3)) {
        (Some(rpm), _) => {
            if !(rpm.is_finite() && rpm > 0.0) {
                return Err(CliError::usage(format!(
                    "--rpm {rpm}: the speed must be positive (r/min)"
                )));
            }
            ShaftAngle::Speed { rpm }
        }
        (None, Some(k)) => {
            let marks = keyphasor_marks(&t, k)
                .map_err(|e| CliError::usage(format!("{file}, column `{}`: {e}", data.names[3])))?;
            match regularise_marks(&marks) {
                Some(m) => ShaftAngle::Keyphasor { marks: m },
                None => {
                    notes.push(format!(
                        "keyphasor marks used as found (the speed does not follow a quadratic in \
                         the revolution count within {} % of a revolution): each carries up to \
                         half a sample step of jitter",
                        MARK_FIT_TOLERANCE * 100.0
                    ));
                    ShaftAngle::Keyphasor { marks }
                }
            }
        }
        (None, None) => return Err(CliError::usage("give --rpm RPM or --keyphasor COL")),
    };
    Ok(Input {
        t,
        y,
        z,
        angle,
        names: data.names,
        notes,
    })
}

pub fn analyze(a: AnalyzeArgs) -> CliResult<()> {
    if let Some(o) = a.max_order {
        if !(o.is_finite() && o > 0.0) {
            return Err(CliError::usage(format!(
                "--max-order {o}: must be a positive order of the running speed"
            )));
        }
    }
    let input = read_input(&a)?;
    let file = a.signals.display().to_string();
    if let ShaftAngle::Keyphasor { marks } = &input.angle {
        if marks.len() < 2 {
            return Err(CliError::usage(format!(
                "{file}, column `{}`: {} keyphasor pulses (at least two are needed)",
                input.names[3],
                marks.len()
            )));
        }
    }
    let data_spr = data_samples_per_rev(&input.t, &input.angle);
    let spr = a.samples_per_rev.unwrap_or(data_spr.round() as usize);
    if spr < MIN_SAMPLES_PER_REV {
        return Err(CliError::usage(format!(
            "{file}: {spr} samples per revolution (the file has {data_spr:.2}); at least \
             {MIN_SAMPLES_PER_REV} are needed"
        )));
    }
    let m = analyse_measured(&input.t, &input.y, &input.z, &input.angle, spr).map_err(|e| {
        let mut c = CliError::from(e);
        c.message = format!("{file}: {}", c.message);
        c
    })?;
    let mut warnings = input.notes.clone();
    warnings.extend(m.warnings.iter().cloned());
    if (spr as f64) < 0.9 * data_spr {
        warnings.push(format!(
            "resampled at {spr} samples per revolution below the file's {data_spr:.1}: content \
             above order {} aliases (no anti-alias filter)",
            spr / 2
        ));
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let rep = report(&a, &input, &m, &warnings);
    if let Some(out) = OutDir::open(a.out.as_deref())? {
        figures(out.dir(), &m, &file, a.max_order)?;
        let h = &m.signatures.harmonics;
        out.csv(
            "harmonics.csv",
            &[
                ("order".into(), h.iter().map(|h| h.order).collect()),
                (
                    "amplitude_y_m".into(),
                    h.iter().map(|h| h.amplitude_y).collect(),
                ),
                (
                    "phase_y_deg".into(),
                    h.iter().map(|h| h.phase_y_deg).collect(),
                ),
                (
                    "amplitude_z_m".into(),
                    h.iter().map(|h| h.amplitude_z).collect(),
                ),
                (
                    "phase_z_deg".into(),
                    h.iter().map(|h| h.phase_z_deg).collect(),
                ),
                ("forward_m".into(), h.iter().map(|h| h.forward).collect()),
                ("backward_m".into(), h.iter().map(|h| h.backward).collect()),
                (
                    "ellipticity".into(),
                    h.iter().map(|h| h.ellipse.ellipticity).collect(),
                ),
            ],
        )?;
        out.finish(&rep)?;
    }
    if a.json {
        print_json(&rep);
    } else {
        print_text(&file, &m);
    }
    Ok(())
}

fn report(a: &AnalyzeArgs, input: &Input, m: &MeasuredAnalysis, warnings: &[String]) -> Value {
    let s = &m.signatures;
    let peaks: Vec<Value> = m
        .spectrum_y
        .peaks(0.01)
        .iter()
        .take(20)
        .map(|p| json!({"order": p.order, "amplitude_m": p.amplitude}))
        .collect();
    json!({
        "file": a.signals.display().to_string(),
        "columns": input.names,
        "speed_rpm": m.record.speed_rpm,
        "speed_from": if a.rpm.is_some() { "rpm" } else { "keyphasor" },
        "samples_per_rev": m.record.samples_per_rev,
        "revolutions": m.record.n_revs,
        "harmonics": s.harmonics,
        "orbit": s.orbit,
        "verdict": m.classification.verdict.to_string(),
        "period": m.classification.verdict.period(),
        "reason": m.classification.reason,
        "distinct_poincare_points": m.evidence.poincare.distinct,
        "zero_one_k": m.evidence.zero_one.as_ref().map(|z| z.k),
        "poincare": m.poincare,
        "peak_to_peak": {"y": m.peak_to_peak[0], "z": m.peak_to_peak[1]},
        "spectrum_peaks_y": peaks,
        "signatures": s,
        "warnings": warnings,
    })
}

fn print_text(file: &str, m: &MeasuredAnalysis) {
    let r = &m.record;
    println!(
        "{file}: {} whole revolutions at {:.2} r/min, {} samples per rev: {} — {}",
        r.n_revs, r.speed_rpm, r.samples_per_rev, m.classification.verdict, m.classification.reason
    );
    println!("  {}", m.signatures.summary_line(UM));
    println!(
        "  {:>6} {:>12} {:>9} {:>12} {:>9} {:>11} {:>11}",
        "order", "y (µm)", "φy (°)", "z (µm)", "φz (°)", "fwd (µm)", "bwd (µm)"
    );
    for h in &m.signatures.harmonics {
        println!(
            "  {:>6} {:>12.4} {:>9.2} {:>12.4} {:>9.2} {:>11.4} {:>11.4}",
            plot::order_label(h.order),
            h.amplitude_y * UM,
            h.phase_y_deg,
            h.amplitude_z * UM,
            h.phase_z_deg,
            h.forward * UM,
            h.backward * UM
        );
    }
}

/// Spectrum of y, full spectrum, orbit (last revolutions, once-per-rev points marked) and
/// Poincaré map.
fn figures(dir: &Path, m: &MeasuredAnalysis, file: &str, max_order: Option<f64>) -> CliResult<()> {
    let name = Path::new(file)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let title = format!("{name}, {:.1} r/min", m.record.speed_rpm);
    let orders = m.spectrum_y.orders();
    let amp: Vec<f64> = m.spectrum_y.amplitude.iter().map(|a| a * UM).collect();
    let shown = max_order.unwrap_or_else(|| crate::figures::content_max_order(&orders, &amp));
    let mut s = plot::SpectrumPlot::new(format!("Spectrum of y, {title}"), orders, amp);
    s.max_order = Some(shown);
    plot::spectrum(&dir.join("spectrum"), &s)?;

    let (fo, fa) = m.full_spectrum.two_sided();
    let mut f = plot::FullSpectrumPlot::new(
        format!("Full spectrum of y + iz, {title}"),
        fo,
        fa.iter().map(|a| a * UM).collect(),
    );
    f.max_order = Some(shown);
    plot::full_spectrum(&dir.join("full_spectrum"), &f)?;

    let spr = m.record.samples_per_rev;
    let shown_revs = ORBIT_REVS.min(m.record.n_revs);
    let tail = |v: &[f64]| {
        crate::figures::tail(v, spr, shown_revs)
            .iter()
            .map(|x| x * UM)
            .collect()
    };
    let mut o = OrbitData::new(
        m.classification.verdict.to_string(),
        tail(m.y()),
        tail(m.z()),
    );
    let pts = &m.poincare[m.poincare.len() - shown_revs..];
    o.mark_y = pts.iter().map(|p| p[0] * UM).collect();
    o.mark_z = pts.iter().map(|p| p[1] * UM).collect();
    plot::orbit(
        &dir.join("orbit"),
        &OrbitPlot::new(
            format!("Orbit, {title} (last {shown_revs} rev, • once per rev)"),
            vec![o],
        ),
    )?;

    let mut p = PoincarePlot::new(
        format!("Poincaré map (once per revolution), {title}"),
        "z (µm)",
        "y (µm)",
        vec![PoincarePanel {
            label: name,
            verdict: m.classification.verdict.to_string(),
            x: m.poincare.iter().map(|p| p[1] * UM).collect(),
            y: m.poincare.iter().map(|p| p[0] * UM).collect(),
        }],
    );
    p.equal_aspect = false;
    plot::poincare(&dir.join("poincare"), &p)?;
    Ok(())
}
