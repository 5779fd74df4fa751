//! `runup`: a run-up or coast-down at a constant rate, with 1X order tracking (Bode, polar),
//! the resonance peaks and their API 617 amplification factors.

use super::args::RunupArgs;
use super::linear_cmds::build;
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::analysis::order_fraction::{fraction_of, parse_order, OrderRequest};
use crate::analysis::runup_waterfall::{runup_waterfall, runup_waterfall_hz};
use crate::io::{self, NpyArray};
use crate::plot::{self, LinePlot, OrbitData, OrbitPlot, Series};
use crate::runup::{run_runup_with, RunupResult, RunupSpec};
use crate::solve::ImplicitOptions;
use serde_json::{json, Value};

/// Parse and check the flags into a run specification.
/// The run-up asked for; `default_node` is the case's recorded node ([`crate::model::Case::default_record_node`]).
pub fn runup_spec(a: &RunupArgs, n_nodes: usize, default_node: usize) -> CliResult<RunupSpec> {
    let (from, to, rate, profile_rpm) = match &a.profile {
        Some(path) => {
            let table = read_profile(path)?;
            let (t0, n0) = table[0];
            let (t1, n1) = table[table.len() - 1];
            // The mean rate over the speed travelled, reversals included.
            let travel: f64 = table.windows(2).map(|w| (w[1].1 - w[0].1).abs()).sum();
            if travel == 0.0 {
                return Err(CliError::usage(format!(
                    "{}: the profile stays at {n0} r/min; a run-up or coast-down must change \
                     speed",
                    path.display()
                )));
            }
            (n0, n1, travel / (t1 - t0), Some(table))
        }
        None => {
            let (from, to) = (a.from.unwrap_or(f64::NAN), a.to.unwrap_or(f64::NAN));
            (from, to, ramp_rate(a, from, to)?, None)
        }
    };
    let node = a.node.unwrap_or(default_node);
    if node == 0 || node > n_nodes {
        return Err(CliError::usage(format!(
            "--node {node}: out of range 1..={n_nodes}"
        )));
    }
    if !(a.rtol > 0.0 && a.rtol < 1.0 && a.atol > 0.0) {
        return Err(CliError::usage(format!(
            "--rtol {} --atol {}: tolerances must be positive, rtol below 1",
            a.rtol, a.atol
        )));
    }
    let orders = requested_orders(a)?;
    if a.samples_per_rev < 8 {
        return Err(CliError::usage("--samples-per-rev: at least 8"));
    }
    Ok(RunupSpec {
        from_rpm: from,
        to_rpm: to,
        rate_rpm_per_s: rate,
        node,
        samples_per_rev: a.samples_per_rev,
        implicit: ImplicitOptions {
            rtol: a.rtol,
            atol: a.atol,
            h_max: None,
        },
        orders: orders.iter().map(|o| o.order).collect(),
        profile_rpm,
        subharmonics: false,
    })
}

/// `--orders` resolved to fractions (`analysis::order_fraction`): a bad one is a usage error
/// naming the flag and the value.
pub fn requested_orders(a: &RunupArgs) -> CliResult<Vec<OrderRequest>> {
    a.orders
        .iter()
        .map(|s| parse_order(s).map_err(|e| CliError::usage(format!("--orders: {e}"))))
        .collect()
}

/// The rate of the `--from`/`--to` ramp, from `--rate` or `--duration`.
fn ramp_rate(a: &RunupArgs, from: f64, to: f64) -> CliResult<f64> {
    if !(from.is_finite() && to.is_finite() && from > 0.0 && to > 0.0) || from == to {
        return Err(CliError::usage(format!(
            "--from {from} --to {to}: two different positive speeds (r/min) are needed"
        )));
    }
    match (a.rate, a.duration) {
        (Some(r), None) if r.is_finite() && r > 0.0 => Ok(r),
        (None, Some(d)) if d.is_finite() && d > 0.0 => Ok((to - from).abs() / d),
        (Some(_), Some(_)) => Err(CliError::usage("give --rate or --duration, not both")),
        (None, None) => Err(CliError::usage(
            "give --rate RPM_PER_S or --duration S (the ramp from --from to --to), or --profile CSV",
        )),
        (Some(r), _) => Err(CliError::usage(format!("--rate {r}: must be positive"))),
        (_, Some(d)) => Err(CliError::usage(format!("--duration {d}: must be positive"))),
    }
}

/// Read a `--profile` table: rows `t_s,rpm`, an optional header line, `#` comments and blank
/// lines skipped; times strictly increasing and speeds positive (checked here with the file and
/// line named). The speed may reverse: the run-up splits the run there into monotone parts.
fn read_profile(path: &std::path::Path) -> CliResult<Vec<(f64, f64)>> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::usage(format!("--profile {name}: {e}")))?;
    let mut rows: Vec<(f64, f64)> = Vec::new();
    let mut past_first_line = false;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let nums: Option<Vec<f64>> = cells.iter().map(|c| c.parse::<f64>().ok()).collect();
        let Some(nums) = nums.filter(|v| v.len() == 2) else {
            // A header names its columns: no cell of it is a number.
            let header = cells.iter().all(|c| c.parse::<f64>().is_err());
            if !past_first_line && cells.len() == 2 && header {
                past_first_line = true; // the header line
                continue;
            }
            return Err(CliError::usage(format!(
                "{name}:{}: expected two numbers `t_s,rpm`, found `{line}`",
                i + 1
            )));
        };
        past_first_line = true;
        let (t, n) = (nums[0], nums[1]);
        if !(t.is_finite() && n.is_finite() && n > 0.0) {
            return Err(CliError::usage(format!(
                "{name}:{}: time {t} s and speed {n} r/min must be finite, the speed positive",
                i + 1
            )));
        }
        if let Some(&(tp, _)) = rows.last() {
            if t <= tp {
                return Err(CliError::usage(format!(
                    "{name}:{}: times must increase ({tp} s, then {t} s)",
                    i + 1
                )));
            }
        }
        rows.push((t, n));
    }
    if rows.len() < 2 {
        return Err(CliError::usage(format!(
            "{name}: a speed profile needs at least two rows `t_s,rpm`"
        )));
    }
    Ok(rows)
}

/// Why a resonance peak has no amplification factor (`af` is `null` then).
const AF_UNDEFINED: &str = "the response does not fall to peak/√2 on both sides inside the run, \
     or the half-power band has zero width";

/// A resonance peak in the JSON: `af` is `null` with `af_undefined` saying why.
fn peak_json(p: &crate::analysis::order_tracking::BodePeak) -> Value {
    // speed_rpm, amplitude, af, half_power_rpm, and the evidence of the peak rule.
    let mut v = serde_json::to_value(p).unwrap_or(Value::Null);
    if p.af.is_none() {
        v["af_undefined"] = json!(af_undefined(p));
    }
    v
}

/// Why a peak has no amplification factor: unreliable (its reason), or no half-power band.
fn af_undefined(p: &crate::analysis::order_tracking::BodePeak) -> String {
    match (&p.reason, p.reliable) {
        (Some(r), false) => format!("not a reliable resonance: {r}"),
        _ => AF_UNDEFINED.to_string(),
    }
}

/// Every number `runup` reports or writes, checked before anything is printed or written (a
/// NaN would be `null` in the JSON, i.e. "missing"): a non-finite one is a numerical failure
/// (exit 1) naming the quantity and its index.
pub fn check_finite_runup(r: &RunupResult) -> CliResult<()> {
    use super::output::require_finite;
    for (what, v) in [
        ("time", &r.t),
        ("speed", &r.speed_rpm),
        ("y", &r.y),
        ("z", &r.z),
        ("vy", &r.vy),
        ("vz", &r.vz),
    ] {
        require_finite(what, v)?;
    }
    let mut tracks = vec![("1X", &r.bode_y, &r.bode_z, &r.peaks)];
    let names: Vec<String> = r.orders.iter().map(|o| format!("{}X", o.order)).collect();
    for (o, n) in r.orders.iter().zip(&names) {
        tracks.push((n.as_str(), &o.y, &o.z, &o.peaks));
    }
    for (order, y, z, peaks) in tracks {
        for (dir, t) in [("y", y), ("z", z)] {
            require_finite(&format!("{order} speed of {dir}"), &t.speed_rpm)?;
            require_finite(&format!("{order} amplitude of {dir}"), &t.amplitude)?;
            require_finite(&format!("{order} phase of {dir}"), &t.phase_deg)?;
        }
        for (i, p) in peaks.iter().enumerate() {
            let mut v = vec![p.speed_rpm, p.amplitude];
            v.extend(p.af);
            v.extend(p.half_power_rpm.iter().flatten());
            require_finite(
                &format!(
                    "{order} peak {} (speed, amplitude, AF, half-power speeds)",
                    i + 1
                ),
                &v,
            )?;
        }
    }
    Ok(())
}

/// The JSON report (DESIGN.md "Round 2 interfaces", `runup --json`), plus `method` and the
/// integrator's work counters.
/// Each tracked order gives its `fraction` and how it was asked for: `requested` (the text of
/// `--orders`) and `snapped` (a decimal taken as the fraction). The CLI tracks only the orders
/// asked for; the window (`window_revs`, `window`) comes from the run's own periods.
pub fn report(spec: &RunupSpec, r: &RunupResult, requested: &[OrderRequest]) -> Value {
    let peaks: Vec<Value> = r.peaks.iter().map(peak_json).collect();
    let orders: Vec<Value> = r
        .orders
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let asked = requested.get(i).filter(|q| q.order == o.order);
            json!({
                "order": o.order,
                "fraction": fraction_of(o.order),
                "requested": asked.map(|q| q.requested.clone()),
                "snapped": asked.is_some_and(|q| q.snapped),
                "speed_rpm": o.y.speed_rpm,
                "amplitude_y": o.y.amplitude,
                "phase_y_deg": o.y.phase_deg,
                "amplitude_z": o.z.amplitude,
                "phase_z_deg": o.z.phase_deg,
                "peaks": o.peaks.iter().map(peak_json).collect::<Vec<_>>(),
                "unreliable_peaks": o.unreliable_peaks.iter().map(peak_json).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "node": spec.node,
        "from_rpm": spec.from_rpm,
        "to_rpm": spec.to_rpm,
        "rate_rpm_per_s": spec.rate_rpm_per_s,
        "profile": spec.profile_rpm.as_ref().map(|p| {
            p.iter().map(|&(t, n)| json!({"t_s": t, "rpm": n})).collect::<Vec<_>>()
        }),
        "bode": {
            "speed_rpm": r.bode_y.speed_rpm,
            "amplitude_y": r.bode_y.amplitude,
            "phase_y_deg": r.bode_y.phase_deg,
            "amplitude_z": r.bode_z.amplitude,
            "phase_z_deg": r.bode_z.phase_deg,
            "phase_unwrapped_y_deg": r.bode_y.phase_unwrapped_deg(),
            "phase_unwrapped_z_deg": r.bode_z.phase_unwrapped_deg(),
            "sync_fraction": r.sync_fraction,
        },
        "peaks": peaks,
        "unreliable_peaks": r.unreliable_peaks.iter().map(peak_json).collect::<Vec<_>>(),
        "segments": r.segments.iter().map(|g| json!({
            "direction": if g.up { "up" } else { "down" },
            "from_rpm": g.from_rpm,
            "to_rpm": g.to_rpm,
            "t0_s": g.t0,
            "t1_s": g.t1,
            "revolutions": [g.revs.start, g.revs.end],
            "peaks": g.peaks.iter().map(peak_json).collect::<Vec<_>>(),
            "unreliable_peaks": g.unreliable_peaks.iter().map(peak_json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "orders": orders,
        "window_revs": r.window.revs,
        "window": r.window.reason,
        "periods": r.window.periods,
        "period_stretches": r.window.stretches,
        "method": "implicit",
        "model": r.model,
        "steps": r.stats.steps,
        "rejected_steps": r.stats.rejected,
        "switches": r.stats.switches,
        "wall_s": r.wall_s,
    })
}

pub fn runup(a: RunupArgs) -> CliResult<()> {
    let (case, model) = build(&a.common)?;
    let spec = runup_spec(&a, model.n_nodes(), case.default_record_node())?;
    let requested = requested_orders(&a)?;
    for o in requested.iter().filter(|o| o.snapped && a.common.json) {
        eprintln!(
            "note: --orders {} is taken as {} = {:.6} (within {} of it; the order tracked)",
            o.requested,
            o.fraction,
            o.order,
            crate::analysis::order_fraction::SNAP_TOL
        );
    }
    let out = OutDir::open(a.common.out.as_deref())?;
    let bar = progress_bar(a.common.json);
    let r = run_runup_with(&model, &spec, &a.reduce.options(), |f| {
        bar.set_position((f * 1000.0) as u64)
    })?;
    bar.finish_and_clear();
    check_finite_runup(&r)?;
    let rep = report(&spec, &r, &requested);
    if let Some(out) = out {
        write_files(&out, &r)?;
        write_figures(&out, &spec, &r, &a.orbit_at)?;
        write_index(&out, &spec, &r)?;
        out.finish(&rep)?;
    }
    if a.common.json {
        print_json(&rep);
    } else {
        println!(
            "{}: {} {} → {} r/min at {:.1} r/min/s, node {}: {} steps, {:.1} s",
            model.name,
            if r.segments.len() > 1 {
                "reversing run"
            } else if spec.to_rpm > spec.from_rpm {
                "run-up"
            } else {
                "coast-down"
            },
            spec.from_rpm,
            spec.to_rpm,
            spec.rate_rpm_per_s,
            spec.node,
            r.stats.steps,
            r.wall_s
        );
        println!("  model: {}", r.model.describe());
        println!("  tracking window: {}", r.window.reason);
        for o in requested.iter().filter(|o| o.snapped) {
            println!("  order {} tracked as {}", o.requested, o.fraction);
        }
        if r.segments.len() > 1 {
            for g in &r.segments {
                println!(
                    "  {} {:.0} → {:.0} r/min ({:.2}–{:.2} s): 1X peaks at {}",
                    if g.up { "run-up" } else { "coast-down" },
                    g.from_rpm,
                    g.to_rpm,
                    g.t0,
                    g.t1,
                    if g.peaks.is_empty() {
                        "none".to_string()
                    } else {
                        g.peaks
                            .iter()
                            .map(|p| format!("{:.0}", p.speed_rpm))
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                );
            }
        }
        for p in &r.peaks {
            println!(
                "  peak at {:.0} r/min: 1X {:.3} µm, AF {}",
                p.speed_rpm,
                p.amplitude * 1e6,
                p.af.map_or("-".into(), |x| format!("{x:.2}"))
            );
        }
        for p in &r.unreliable_peaks {
            println!(
                "  unreliable maximum at {:.0} r/min: 1X {:.3} µm, no AF: {}",
                p.speed_rpm,
                p.amplitude * 1e6,
                p.reason.as_deref().unwrap_or("")
            );
        }
        for o in &r.orders {
            for p in &o.peaks {
                println!(
                    "  peak at {:.0} r/min: {}X {:.3} µm",
                    p.speed_rpm,
                    o.order,
                    p.amplitude * 1e6
                );
            }
            for p in &o.unreliable_peaks {
                println!(
                    "  unreliable maximum at {:.0} r/min: {}X {:.3} µm: {}",
                    p.speed_rpm,
                    o.order,
                    p.amplitude * 1e6,
                    p.reason.as_deref().unwrap_or("")
                );
            }
        }
    }
    Ok(())
}

fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(1000), target);
    if let Ok(style) =
        ProgressStyle::with_template("runup [{bar:30}] {percent}%, {elapsed} elapsed, ETA {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn write_files(out: &OutDir, r: &RunupResult) -> CliResult<()> {
    io::write_npz(
        &out.path("timeseries.npz"),
        &[
            NpyArray::vector("t_s", r.t.clone()),
            NpyArray::vector("speed_rpm", r.speed_rpm.clone()),
            NpyArray::vector("y_m", r.y.clone()),
            NpyArray::vector("z_m", r.z.clone()),
            NpyArray::vector("vy_m_s", r.vy.clone()),
            NpyArray::vector("vz_m_s", r.vz.clone()),
        ],
    )?;
    out.table_checked(
        "bode.csv",
        &io::Table::new()
            .with_f64("speed_rpm", r.bode_y.speed_rpm.clone())
            .with_f64("amplitude_y_m", r.bode_y.amplitude.clone())
            .with_f64("phase_y_deg", r.bode_y.phase_deg.clone())
            .with_f64("phase_unwrapped_y_deg", r.bode_y.phase_unwrapped_deg())
            .with_f64("amplitude_z_m", r.bode_z.amplitude.clone())
            .with_f64("phase_z_deg", r.bode_z.phase_deg.clone())
            .with_f64("phase_unwrapped_z_deg", r.bode_z.phase_unwrapped_deg())
            .with_f64("sync_fraction", r.sync_fraction.clone()),
    )?;
    // A peak without an amplification factor: an empty `af` cell, the reason in `missing`.
    out.table_checked(
        "peaks.csv",
        &io::Table::new()
            .with_f64("speed_rpm", r.peaks.iter().map(|p| p.speed_rpm).collect())
            .with_f64("amplitude_m", r.peaks.iter().map(|p| p.amplitude).collect())
            .with_opt_f64("af", r.peaks.iter().map(|p| p.af).collect())
            .with_str(
                "missing",
                r.peaks
                    .iter()
                    .map(|p| {
                        if p.af.is_none() {
                            format!("af: {}", af_undefined(p))
                        } else {
                            String::new()
                        }
                    })
                    .collect(),
            ),
    )?;
    Ok(())
}

const UM: f64 = 1e6;

/// The Bode amplitude and phase series: y solid, z dashed; for a reversing run one pair per
/// monotone part, the run-up parts in one colour and the coast-down parts in another, each
/// style named once in the legend.
fn bode_series(r: &RunupResult) -> (Vec<Series>, Vec<Series>) {
    let (b, bz) = (&r.bode_y, &r.bode_z);
    // The phase is drawn unwrapped along the run (no 360° jumps where arg X wraps).
    let (py, pz) = (b.phase_unwrapped_deg(), bz.phase_unwrapped_deg());
    let um = |v: &[f64]| v.iter().map(|x| x * UM).collect::<Vec<f64>>();
    let one = r.segments.len() <= 1;
    let (mut amp, mut phase) = (Vec::new(), Vec::new());
    let mut named = [false; 2];
    for g in &r.segments {
        let rg = g.revs.clone();
        if rg.is_empty() {
            continue;
        }
        let c = usize::from(!g.up); // legend slot; colour: blue up, green down
        let col = if g.up { 0 } else { 2 };
        let label = |dir: &str| {
            if one {
                dir.to_string()
            } else if named[c] {
                String::new()
            } else {
                format!("{dir}, {}", if g.up { "run-up" } else { "coast-down" })
            }
        };
        let (ly, lz) = (label("y"), label("z"));
        named[c] = true;
        let x = b.speed_rpm[rg.clone()].to_vec();
        let (cy, cz) = if one { (0, 1) } else { (col, col) };
        amp.push(Series::new(ly.clone(), x.clone(), um(&b.amplitude[rg.clone()])).color(cy));
        amp.push(
            Series::new(lz.clone(), x.clone(), um(&bz.amplitude[rg.clone()]))
                .dashed()
                .color(cz),
        );
        phase.push(Series::new(ly, x.clone(), py[rg.clone()].to_vec()).color(cy));
        phase.push(Series::new(lz, x, pz[rg].to_vec()).dashed().color(cz));
    }
    (amp, phase)
}

fn write_figures(
    out: &OutDir,
    spec: &RunupSpec,
    r: &RunupResult,
    orbit_at: &[f64],
) -> CliResult<()> {
    let b = &r.bode_y;
    let um = |v: &[f64]| v.iter().map(|x| x * UM).collect::<Vec<f64>>();
    let (amp_series, phase_series) = bode_series(r);
    let mut bode = LinePlot::new(
        format!("Bode plot, 1X at node {} (order tracking)", spec.node),
        "speed (r/min)",
        "1X amplitude (µm, 0-peak)",
        amp_series,
    );
    bode.panels
        .push(plot::Panel::new("1X phase, unwrapped (deg)", phase_series));
    plot::line_plot(&out.path("bode"), &bode)?;
    if !r.orders.is_empty() {
        let mut series = vec![Series::new("1X", b.speed_rpm.clone(), um(&b.amplitude))];
        for o in &r.orders {
            series.push(Series::new(
                format!("{}X", o.order),
                o.y.speed_rpm.clone(),
                um(&o.y.amplitude),
            ));
        }
        let plot = LinePlot::new(
            format!("Tracked orders of y at node {}", spec.node),
            "speed (r/min)",
            "amplitude (µm, 0-peak)",
            series,
        );
        plot::line_plot(&out.path("orders"), &plot)?;
    }
    let mut polar = plot::PolarPlot::new(
        format!("Polar plot of the 1X vector of y at node {}", spec.node),
        b.coeff.iter().map(|c| c.re * UM).collect(),
        b.coeff.iter().map(|c| c.im * UM).collect(),
        b.speed_rpm.clone(),
        "Re 1X of y (µm)",
        "Im 1X of y (µm)",
    );
    if r.segments.len() > 1 {
        polar.segments = r.segments.iter().map(|g| (g.revs.start, !g.up)).collect();
    }
    plot::polar(&out.path("polar"), &polar)?;
    // Waterfall: order spectra of 8-revolution windows along the ramp (at most 30 lines).
    let spr = spec.samples_per_rev.clamp(16, 64);
    let slices = runup_waterfall(&r.t, &r.y, &r.profile, 8, spr, 30)?;
    let lines = slices
        .iter()
        .map(|s| plot::WaterfallLine {
            label: format!("{:.0}", s.speed_rpm),
            order: s.order.clone(),
            amplitude: um(&s.amplitude),
        })
        .collect();
    let mut wf = plot::WaterfallPlot::new(
        format!(
            "Waterfall of y at node {} (8-revolution windows)",
            spec.node
        ),
        "speed (r/min)",
        lines,
    );
    wf.max_order = Some((spr / 2).min(6) as f64);
    plot::waterfall(&out.path("waterfall"), &wf)?;
    write_waterfall_hz(out, spec, r)?;
    // Orbits over one revolution around chosen speeds (default: the peaks, at the time of each,
    // which a reversing run needs: a speed is passed more than once).
    let at: Vec<(f64, Option<f64>)> = if orbit_at.is_empty() {
        r.peaks
            .iter()
            .map(|p| (p.speed_rpm, b.time_s.get(p.index).copied()))
            .collect()
    } else {
        orbit_at.iter().map(|&s| (s, None)).collect()
    };
    let mut orbits = Vec::new();
    for &(s, when) in &at {
        let Some(t) = when.or_else(|| r.profile.time_at_speed(s * crate::solve::speed::RPM)) else {
            continue;
        };
        let period = 60.0 / s;
        let k0 = ((t - 0.5 * period) / r.dt).max(0.0) as usize;
        let k1 = (((t + 0.5 * period) / r.dt) as usize).min(r.t.len());
        if k1 > k0 + 2 {
            orbits.push(OrbitData::new(
                format!("{s:.0} r/min"),
                um(&r.y[k0..k1]),
                um(&r.z[k0..k1]),
            ));
        }
    }
    if !orbits.is_empty() {
        plot::orbit(
            &out.path("orbits"),
            &OrbitPlot::new(format!("Orbits of node {}", spec.node), orbits),
        )?;
    }
    Ok(())
}

/// The waterfall in Hz: spectra of fixed-time windows (16 revolutions at the geometric mean
/// speed of the run), up to 3× the largest running frequency.
fn write_waterfall_hz(out: &OutDir, spec: &RunupSpec, r: &RunupResult) -> CliResult<()> {
    let (lo, hi) = r
        .speed_rpm
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &n| (l.min(n), h.max(n)));
    let window_s = 16.0 * 60.0 / (lo.max(1.0) * hi).sqrt();
    let slices = runup_waterfall_hz(&r.t, &r.y, &r.profile, window_s, 30)?;
    let lines = slices
        .iter()
        .map(|s| plot::WaterfallLine {
            label: format!("{:.0}", s.speed_rpm),
            order: s.freq_hz.clone(),
            amplitude: s.amplitude.iter().map(|a| a * UM).collect(),
        })
        .collect();
    let mut wf = plot::WaterfallPlot::new(
        format!(
            "Waterfall of y at node {} in Hz ({:.2} s windows)",
            spec.node, window_s
        ),
        "speed (r/min)",
        lines,
    );
    wf.x_axis = Some("frequency (Hz)".into());
    wf.max_order = Some(3.0 * hi / 60.0);
    plot::waterfall(&out.path("waterfall_hz"), &wf)?;
    Ok(())
}

fn write_index(out: &OutDir, spec: &RunupSpec, r: &RunupResult) -> CliResult<()> {
    use crate::io::{FigureRef, FileLink, HtmlTable, IndexPage, Section};
    let rows = r
        .peaks
        .iter()
        .map(|p| {
            vec![
                format!("{:.0}", p.speed_rpm),
                format!("{:.3}", p.amplitude * UM),
                p.af.map_or("-".into(), |x| format!("{x:.2}")),
            ]
        })
        .collect();
    let mut figures = vec![
        FigureRef::new("bode", "Bode plot: 1X amplitude and phase vs speed"),
        FigureRef::new("polar", "Polar (Nyquist) plot of the 1X vector of y"),
        FigureRef::new(
            "waterfall",
            "Waterfall: order spectra of y along the speed ramp",
        ),
        FigureRef::new(
            "waterfall_hz",
            "Waterfall in Hz: spectra of y in fixed-time windows (natural frequencies stay, \
             order lines fan out)",
        ),
    ];
    if out.path("orders.png").exists() {
        figures.push(FigureRef::new(
            "orders",
            "Amplitudes of the tracked orders of y vs speed",
        ));
    }
    if out.path("orbits.png").exists() {
        figures.push(FigureRef::new("orbits", "Orbits over one revolution"));
    }
    let page = IndexPage {
        title: format!(
            "rotorfault runup — {} → {} r/min at {}{:.1} r/min/s",
            spec.from_rpm,
            spec.to_rpm,
            if spec.profile_rpm.is_some() {
                "a mean "
            } else {
                ""
            },
            spec.rate_rpm_per_s
        ),
        intro: Some(format!(
            "Node {}; implicit Radau IIA, {} steps, {} switches, {:.1} s.",
            spec.node, r.stats.steps, r.stats.switches, r.wall_s
        )),
        sections: vec![Section {
            heading: "Response".into(),
            text: None,
            figures,
            tables: vec![HtmlTable {
                caption: Some("Resonance peaks (API 617 half-power amplification factor)".into()),
                header: vec!["speed (r/min)".into(), "1X (µm)".into(), "AF".into()],
                rows,
            }],
            files: vec![
                FileLink::new("timeseries.npz", "time, speed, y, z and velocities"),
                FileLink::new("bode.csv", "1X amplitude and phase per revolution"),
                FileLink::new("peaks.csv", "resonance peaks"),
            ],
        }],
    };
    io::write_index(out.dir(), &page)?;
    Ok(())
}
