//! `continue`: a periodic orbit followed over one case parameter by shooting on the exact
//! monodromy matrix (piecewise-affine laws) or on the implicit integrator's period map and its
//! discrete-tangent monodromy (cases with `[[fault]]` elements, or `--integrator implicit`).

use super::args::ContinueArgs;
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::analysis::continuation::sig7;
use crate::analysis::{
    continue_periodic, Bifurcation, Branch, BranchBifurcation, BranchPoint, ContinuationMethod,
    ContinuationOptions, PeriodicSystem, ShootingOptions, StopReason,
};
use crate::model::{CaseSource, Model, NodeDof};
use crate::plot::{self, LinePlot, Panel, Series, VMarker};
use crate::solve::speed::SpeedProfile;
use crate::solve::{
    self, ImplicitOptions, Initial, Method, NonlinearSystem, RunOptions, StepOptions,
};
use serde_json::json;

pub fn continuation(a: ContinueArgs) -> CliResult<()> {
    let (path, range) = a
        .param
        .split_once('=')
        .ok_or_else(|| CliError::usage(format!("--param {}: expected PATH=START:STOP", a.param)))?;
    let (p0, p1) = super::args::parse_any_pair("--param", range)?;
    if a.periods == 0 {
        return Err(CliError::usage("--periods 0: at least one revolution"));
    }
    let mut source = CaseSource::from_file(&a.common.case)?;
    for s in &a.common.set {
        source.set(s)?;
    }
    if let Ok(text) = std::fs::read_to_string(&a.common.case) {
        let case = source.case()?;
        super::provenance::case(&a.common.case, &text, case.name.as_deref(), &a.common.set);
        super::linear_cmds::warn_implausible(&case);
    }
    let is_speed = path == "speed_rpm";
    let speed_of = |case: &crate::model::Case| -> crate::Result<f64> {
        let s = if is_speed {
            case.speed_rpm
        } else {
            a.speed.or(case.speed_rpm)
        };
        s.filter(|s| s.is_finite() && *s > 0.0).ok_or_else(|| {
            crate::Error::input("a positive speed is needed: --speed RPM or speed_rpm in the case")
        })
    };
    let build = |p: f64| -> crate::Result<(Model, f64)> {
        let mut src = source.clone();
        src.set(&format!("{path}={}", crate::sweep::spec::toml_number(p)))?;
        let case = src.case()?;
        let speed = speed_of(&case)?;
        Ok((Model::from_case(&case)?, speed))
    };
    // Bad paths or values fail here, before any work (exit 2).
    let (model0, speed0) = build(p0)?;
    build(p1)?;
    let faults = model0.has_faults();
    let implicit = match a.integrator.as_str() {
        "exact" if faults => {
            let names: Vec<&str> = model0.faults.iter().map(|f| f.name()).collect();
            return Err(CliError::usage(format!(
                "--integrator exact: the exact propagator covers the pedestal laws only; the \
                 case's faults ({}) need --integrator implicit or auto",
                names.join(", ")
            )));
        }
        "exact" => false,
        "implicit" => true,
        _ => faults,
    };
    if implicit && !(a.rtol > 0.0 && a.rtol < 1e-3 && a.atol > 0.0) {
        return Err(CliError::usage(format!(
            "--rtol {} --atol {}: tolerances must be positive, rtol below 1e-3 (shooting \
             converges the orbit to 10 × rtol)",
            a.rtol, a.atol
        )));
    }
    let io = ImplicitOptions {
        rtol: a.rtol,
        atol: a.atol,
        h_max: None,
    };
    let default_node = source.case()?.default_record_node();
    let node = a.node.unwrap_or(default_node);
    if node == 0 || node > model0.n_nodes() {
        return Err(CliError::usage(format!(
            "--node {node}: out of range 1..={}",
            model0.n_nodes()
        )));
    }
    let dof_full = model0.dof(node, NodeDof::Y);
    let out = OutDir::open(a.common.out.as_deref())?;
    let omega0 = speed0 * std::f64::consts::PI / 30.0;
    let full_family = |p: f64| -> crate::Result<_> {
        let (m, s) = build(p)?;
        Ok(m.system(s * std::f64::consts::PI / 30.0))
    };
    let sys0_full = model0.system(omega0);
    // The first guess: the end of a time run at START with the same engine, from
    // `--initial`. A fault case starts by default where `simulate` does, at rest in static
    // equilibrium: its linear steady state ignores the faults' forces, and on a rub it starts
    // the rotor deep inside the stator, from where cases/jeffcott_rub.toml falls into
    // dry-friction backward whirl (15.5 mm peak to peak, 8.6 kN at 2600 r/min) instead of the
    // synchronous rub orbit. The pedestal laws keep the linear steady state (gravity off, the
    // loose pedestal's equilibrium is its kink itself).
    let initial_name = a
        .initial
        .clone()
        .unwrap_or_else(|| if faults { "equilibrium" } else { "linear" }.into());
    let initial = match initial_name.as_str() {
        "zero" => Initial::Zero,
        "linear" => Initial::LinearSteadyState,
        _ => Initial::Equilibrium,
    };
    // One basis for the whole branch (the state is the continuation's unknown, so its
    // coordinates must not change along it): chosen and certified at both ends of the range.
    let record = [dof_full, model0.dof(node, NodeDof::Z)];
    // A fault case's start state at START (full coordinates), where its tangents are sampled.
    let fault_x0 = if faults {
        Some(model0.fault_initial_state(omega0, &initial)?)
    } else {
        None
    };
    let (reduced, faults_reduced, model_info) = if let Some(x0) = &fault_x0 {
        let (m1, s1) = build(p1)?;
        let end = (&m1, s1 * std::f64::consts::PI / 30.0);
        let (r, info) = reduce_fault_branch((&model0, omega0, x0), end, &initial, &record, &a)?;
        (None, r, info)
    } else {
        let r = reduce_for_branch(&sys0_full, &full_family(p1)?, &record, &a.reduce.options())?;
        let info = match &r {
            Some((_, _, info)) => info.clone(),
            None => crate::solve::reduce::ModelInfo::full(
                model0.ndof,
                (a.reduce.reduce == crate::solve::reduce::ReduceChoice::Auto).then(|| {
                    "no reduction is certified below --reduce-tol at both ends of the range".into()
                }),
            ),
        };
        (r, None, info)
    };
    let piecewise = |p: f64| -> crate::Result<_> {
        let sys = full_family(p)?;
        Ok(match &reduced {
            Some((t, boundary, _)) => crate::solve::reduce::project_system(&sys, t, boundary),
            None => sys,
        })
    };
    // A fault case's equations at `p`, on the branch's basis when it is reduced.
    let nonlinear = |p: f64| -> crate::Result<NonlinearSystem> {
        let (m, s) = build(p)?;
        let ns = m.nonlinear_system(SpeedProfile::constant(s * std::f64::consts::PI / 30.0));
        Ok(match &faults_reduced {
            Some(r) => crate::solve::reduce::project_nonlinear(&ns, &r.t, &r.boundary),
            None => ns,
        })
    };
    let bar = Progress(progress_bar(a.common.json, p0, p1));
    let bar = &bar.0;
    bar.set_message("time run to the first orbit".to_string());
    let family = |p: f64| -> crate::Result<PeriodicSystem> {
        bar.set_position(((p - p0) / (p1 - p0) * 1000.0).clamp(0.0, 1000.0) as u64);
        bar.set_message(format!("{path} = {}", sig7(p)));
        if faults {
            return Ok(PeriodicSystem::Implicit(nonlinear(p)?, io));
        }
        let sys = piecewise(p)?;
        Ok(match implicit {
            true => PeriodicSystem::Implicit(NonlinearSystem::from_piecewise(&sys), io),
            false => PeriodicSystem::Exact(sys),
        })
    };
    // The branch's coordinate of a recorded physical DOF.
    let coordinate = |d: usize| match (&reduced, &faults_reduced) {
        (Some((_, boundary, _)), _) => boundary.binary_search(&d).unwrap(),
        (_, Some(r)) => r.coordinate(d).unwrap(),
        _ => d,
    };
    let dof = coordinate(dof_full);
    let period = 2.0 * std::f64::consts::PI / omega0;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 64.0),
            ..Default::default()
        },
        n_samples: 64,
        discard_samples: 64 * a.transient,
        record: vec![],
        ..Default::default()
    };
    // The engine's time run from the state `x0` over `revs` revolutions: its end state.
    let sys0 = if faults { None } else { Some(piecewise(p0)?) };
    let ns0 = if faults { Some(nonlinear(p0)?) } else { None };
    let time_run = |x0: &[f64], revs: usize| -> crate::Result<Vec<f64>> {
        let mut o = opts.clone();
        o.discard_samples = 64 * revs.saturating_sub(1);
        let end = match (&sys0, &ns0) {
            (_, Some(ns)) => {
                solve::implicit::simulate_implicit(ns, &io, x0, &o)?
                    .0
                    .final_state
            }
            (Some(sys0), _) if implicit => {
                let ns = NonlinearSystem::from_piecewise(sys0);
                solve::implicit::simulate_implicit(&ns, &io, x0, &o)?
                    .0
                    .final_state
            }
            (Some(sys0), _) => {
                let n = x0.len() / 2;
                let given = Initial::Given {
                    u: x0[..n].to_vec(),
                    v: x0[n..].to_vec(),
                };
                solve::simulate(sys0, Method::Exact, &given, &o)?.final_state
            }
            (None, None) => unreachable!("a branch has a piecewise or a nonlinear system"),
        };
        Ok(end)
    };
    let x0 = match (&sys0, fault_x0) {
        (Some(sys0), _) => solve::initial_state(sys0, &initial)?,
        (None, Some(x)) => match &faults_reduced {
            Some(r) => r.state(&x),
            None => x,
        },
        (None, None) => unreachable!("a fault case has its start state"),
    };
    let mut x_start = time_run(&x0, a.transient + 1)?;
    // How far off centre the time run ended at the reported node: a start that fell into
    // another attractor (a rub's dry-friction whip) shows as a radius far beyond the clearance.
    let dof_z = coordinate(model0.dof(node, NodeDof::Z));
    let mut copts = ContinuationOptions::new(p0, p1);
    copts.method = match a.method.as_str() {
        "natural" => ContinuationMethod::Natural,
        _ => ContinuationMethod::PseudoArclength,
    };
    copts.shooting = ShootingOptions {
        periods: a.periods,
        ..Default::default()
    };
    if implicit {
        // The implicit map is accurate to its tolerance: shooting converges to 10 × rtol and
        // the arclength corrector hands over at 100 × rtol (docs/theory.md, "Shooting on the
        // implicit integrator").
        copts.shooting.tol = copts.shooting.tol.max(10.0 * a.rtol);
        copts.corrector_tol = copts.corrector_tol.max(100.0 * a.rtol);
    }
    let integrator = if implicit { "implicit" } else { "exact" };
    let mut branch = continue_periodic(family, &x_start, &copts)?;
    // Where the orbit sought is unstable the time run wanders (a P2 or chaotic motion around
    // an unstable P1) and whether Newton converges from its end is luck: the next revolutions
    // are tried as starts before giving up.
    let mut retries = 0;
    while matches!(branch.stop, StopReason::StartFailed(_)) && retries < START_RETRIES {
        x_start = time_run(&x_start, a.periods)?;
        branch = continue_periodic(family, &x_start, &copts)?;
        retries += 1;
    }
    if let StopReason::StartFailed(f) = &branch.stop {
        let start_r = x_start[dof].hypot(x_start[dof_z]);
        return Err(CliError {
            code: 1,
            message: format!(
                "continue: no P{} orbit found at {path} = {p0}: shooting from the end of the \
                 {}-revolution time run started from --initial {initial_name} and from the \
                 ends of its next {START_RETRIES} periods failed (last: {f}; the run ended \
                 {start_r:.4e} m off centre at node {node}); the motion \
                 there may not be P{} (on a rub, a start inside the stator can fall into \
                 dry-friction backward whirl, which is not periodic: try --initial \
                 equilibrium, another --periods, START or --transient)",
                a.periods, a.transient, a.periods
            ),
        });
    }
    bar.finish_and_clear();
    // Every reported number checked first: a NaN would print as `null` or `NaN`.
    for (i, b) in branch.points.iter().enumerate() {
        super::output::require_finite(
            &format!("branch point {i} (p, arclength, amplitude, size, residual)"),
            &[
                b.p,
                b.s,
                b.dof_amplitude[dof],
                b.amplitude,
                b.size,
                b.residual,
            ],
        )?;
    }
    let pts: Vec<serde_json::Value> = branch
        .points
        .iter()
        .map(|b| {
            json!({"p": b.p, "s": b.s, "dp_ds": b.dp_ds, "stable": b.stable,
                   "max_modulus": b.max_modulus, "n_unstable": b.n_unstable,
                   "amplitude_y": b.dof_amplitude[dof], "amplitude": b.amplitude,
                   "size": b.size, "switches": b.switches,
                   "min_crossing_speed": b.min_crossing_speed,
                   "residual": b.residual,
                   "multipliers": b.multipliers.iter().take(4).map(|m| [m.re, m.im])
                       .collect::<Vec<_>>()})
        })
        .collect();
    let bifs: Vec<serde_json::Value> = branch
        .bifurcations
        .iter()
        .map(|b| {
            json!({"p": b.p, "s": b.s, "bracket": [b.bracket.0, b.bracket.1],
                   "s_bracket": [b.s_bracket.0, b.s_bracket.1], "located": b.located,
                   "border_collision": b.border_collision, "description": b.describe(),
                   "kind": b.kind, "turning_point": b.turning_point,
                   "multiplier": [b.multiplier.re, b.multiplier.im],
                   "stable_before": b.stable_before, "stable_after": b.stable_after})
        })
        .collect();
    let segs: Vec<serde_json::Value> = branch
        .segments()
        .iter()
        .map(|s| {
            json!({"p_from": s.p_from, "p_to": s.p_to, "s_from": s.s_from, "s_to": s.s_to,
                   "stable": s.stable})
        })
        .collect();
    let report = json!({"param": path, "periods": a.periods, "method": a.method, "node": node,
                        "integrator": integrator, "initial": initial_name,
                        "rtol": if implicit { json!(a.rtol) } else { json!(null) },
                        "model": model_info,
                        "points": pts, "bifurcations": bifs, "segments": segs,
                        "stop": branch.stop.name(), "stop_reason": branch.stop.describe(),
                        "failed": branch.stop.is_failure()});
    if let Some(out) = out {
        let col = |f: &dyn Fn(&BranchPoint) -> f64| branch.points.iter().map(f).collect();
        out.csv_checked(
            "branch.csv",
            &[
                (path.to_string(), col(&|b| b.p)),
                ("s".into(), col(&|b| b.s)),
                ("dp_ds".into(), col(&|b| b.dp_ds)),
                (
                    format!("amplitude_y_node{node}"),
                    col(&|b| b.dof_amplitude[dof]),
                ),
                ("max_modulus".into(), col(&|b| b.max_modulus)),
                ("stable".into(), col(&|b| if b.stable { 1.0 } else { 0.0 })),
            ],
            // The first point has no slope; |μ| is NaN where shooting gave no multipliers.
            &["dp_ds", "max_modulus"],
        )?;
        plot::line_plot(
            &out.path("branch"),
            &branch_figure(&branch, path, a.periods, node, dof),
        )?;
        out.finish(&report)?;
    }
    if a.common.json {
        print_json(&report);
    } else {
        println!(
            "P{} branch over {path} ({}, {integrator}): {} points; {}",
            a.periods,
            a.method,
            branch.points.len(),
            branch.stop.describe()
        );
        println!("  model: {}", model_info.describe());
        for s in branch.segments() {
            println!(
                "  {} .. {} (arclength {:.4e} .. {:.4e}): {}",
                sig7(s.p_from),
                sig7(s.p_to),
                s.s_from,
                s.s_to,
                if s.stable { "stable" } else { "unstable" }
            );
        }
        for b in &branch.bifurcations {
            println!("  {}", b.describe());
        }
    }
    if branch.stop.is_failure() {
        // The branch so far is written and printed; the run itself did not finish.
        return Err(CliError {
            code: 1,
            message: format!(
                "continue: the P{} branch over {path} did not reach {p1}: {}",
                a.periods,
                branch.stop.describe()
            ),
        });
    }
    Ok(())
}

/// A progress bar cleared however the command ends (an error return included), so that an
/// error message never lands after a half-drawn bar.
struct Progress(indicatif::ProgressBar);

impl Drop for Progress {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// The progress of a branch on a terminal's stderr (hidden under `--json` or off a terminal):
/// the share of START..STOP the parameter has reached, and the value now being solved.
fn progress_bar(quiet: bool, p0: f64, p1: f64) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(1000), target);
    // `wide_msg` is cut to the terminal's width, so the line never wraps.
    let template = format!(
        "continue {}..{} [{{bar:24}}] {{percent:>3}}% {{elapsed:>4}} {{wide_msg}}",
        sig7(p0),
        sig7(p1)
    );
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Short marker label of a bifurcation: `fold`, `PD`, `NS`; `BC→PD` for a border collision
/// landing as a period doubling; a trailing `?` when it is only bracketed, not located.
fn label(b: &BranchBifurcation) -> String {
    let kind = match b.kind {
        Bifurcation::CyclicFold => "fold",
        Bifurcation::PeriodDoubling => "PD",
        Bifurcation::NeimarkSacker => "NS",
    };
    let bc = if b.border_collision { "BC→" } else { "" };
    let q = if b.located { "" } else { "?" };
    format!("{bc}{kind}{q}")
}

/// The vertical amplitude at `node` (DOF `dof`) and the largest |μ| (log axis) against the
/// parameter, stable parts solid and unstable parts dashed, one series per piece (a branch that
/// turns back at a fold draws back over itself), bifurcations as vertical markers.
fn branch_figure(branch: &Branch, path: &str, periods: usize, node: usize, dof: usize) -> LinePlot {
    // A positive parameter spanning a decade or more is drawn in log₁₀ (like a `:log` sweep).
    let (lo, hi) = branch
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q.p), b.max(q.p))
        });
    let log = lo > 0.0 && hi / lo >= 10.0;
    let axis = |p: f64| if log { p.log10() } else { p };
    let quantity = crate::model::case::quantity_label(path);
    let x_label = if log {
        format!("log₁₀ {quantity}")
    } else {
        quantity.clone()
    };
    let name = quantity.split(" (").next().unwrap_or(&quantity).to_string();
    let mut amp = Vec::new();
    let mut modulus = Vec::new();
    let (mut seen_stable, mut seen_unstable) = (false, false);
    for piece in branch.pieces() {
        let (name, color, seen) = if piece.stable {
            ("stable", 0, &mut seen_stable)
        } else {
            ("unstable", 1, &mut seen_unstable)
        };
        let name = if *seen { "" } else { name };
        *seen = true;
        let style = |s: Series| {
            let s = s.color(color);
            if piece.stable {
                s
            } else {
                s.dashed()
            }
        };
        let x: Vec<f64> = piece.points.iter().map(|b| axis(b.p)).collect();
        let y: Vec<f64> = piece
            .points
            .iter()
            .map(|b| b.dof_amplitude[dof] * 1e6)
            .collect();
        amp.push(style(Series::new(name, x, y)));
        // |μ| on a log axis: positive, finite values only.
        let (x, y): (Vec<f64>, Vec<f64>) = piece
            .points
            .iter()
            .filter(|b| b.max_modulus.is_finite() && b.max_modulus > 0.0)
            .map(|b| (axis(b.p), b.max_modulus))
            .unzip();
        if !x.is_empty() {
            modulus.push(style(Series::new(name, x, y)));
        }
    }
    modulus.push(
        Series::new("", vec![axis(lo), axis(hi)], vec![1.0, 1.0])
            .color(6)
            .dashed(),
    );
    let mut lp = LinePlot::new(
        format!("P{periods} branch in {name}: stable (solid) and unstable (dashed) orbits"),
        x_label,
        format!("y amplitude, node {node} (µm)"),
        amp,
    );
    let mut mp = Panel::new("largest |μ|", modulus);
    mp.log_y = true;
    lp.panels.push(mp);
    lp.markers = branch
        .bifurcations
        .iter()
        .map(|b| VMarker {
            x: axis(b.p),
            label: label(b),
        })
        .collect();
    lp
}

/// Samples per revolution whose Nyquist band the branch's reduction is certified over (the
/// resolution of the time run that starts the branch).
const BRANCH_SAMPLES_PER_REV: usize = 64;

/// Further starts of the first orbit, one period of the time run apart, when shooting from
/// its end fails.
const START_RETRIES: usize = 8;

/// The model of a fault case's branch: its nonlinear system at START (`model0`, spin `omega0`
/// in rad/s, start state `x0`) reduced under `--reduce`
/// ([`crate::solve::reduce::choose_nonlinear`]: the faults', the pedestal laws', the
/// unbalances' and the recorded DOFs physical), with the same basis certified at STOP (`end`:
/// its model and spin, at its start from `initial`). `None` for the full model; what ran
/// either way.
fn reduce_fault_branch(
    (model0, omega0, x0): (&Model, f64, &[f64]),
    (model1, omega1): (&Model, f64),
    initial: &Initial,
    record: &[usize],
    a: &ContinueArgs,
) -> CliResult<(
    Option<crate::solve::reduce::ReducedNonlinear>,
    crate::solve::reduce::ModelInfo,
)> {
    use crate::solve::reduce::{choose_nonlinear, CertifiedAt, NonlinearReduceSpec};
    let ns0 = model0.nonlinear_system(SpeedProfile::constant(omega0));
    let ns1 = model1.nonlinear_system(SpeedProfile::constant(omega1));
    let x1 = model1.fault_initial_state(omega1, initial)?;
    let (r, mut info) = choose_nonlinear(
        &ns0,
        &NonlinearReduceSpec {
            record,
            speeds: &[omega0],
            samples_per_rev: BRANCH_SAMPLES_PER_REV,
            x0,
            also: &[CertifiedAt {
                system: &ns1,
                speed: omega1,
                x0: &x1,
            }],
        },
        &a.reduce.options(),
    )?;
    if let Some(c) = info.certifies.as_mut() {
        c.push_str(
            "; one basis for the branch, certified at both ends of the range (the further \
             system is STOP's); amplitude and size are in the reduced coordinates",
        );
    }
    Ok((r, info))
}

/// The basis of a reduced branch: chosen by `opts` at the start of the range (`sys0`) and
/// certified there and at its end (`sys1`) with the same basis; `None` for the full model.
/// Returns `T`, the boundary DOFs and what ran.
#[allow(clippy::type_complexity)]
fn reduce_for_branch(
    sys0: &crate::solve::PiecewiseSystem,
    sys1: &crate::solve::PiecewiseSystem,
    record: &[usize],
    opts: &crate::solve::reduce::ReduceOptions,
) -> CliResult<Option<(faer::Mat<f64>, Vec<usize>, crate::solve::reduce::ModelInfo)>> {
    use crate::solve::reduce::{ReduceChoice, Reducer};
    let spr = BRANCH_SAMPLES_PER_REV;
    let modes = match opts.choice {
        ReduceChoice::Off => return Ok(None),
        ReduceChoice::Modes(m) => m,
        ReduceChoice::Auto => {
            let (r, _) = crate::solve::reduce::choose(sys0, record, spr, opts)?;
            match r {
                Some(r) => r.modes,
                None => return Ok(None),
            }
        }
    };
    let r0 = Reducer::new(sys0, record, spr)?;
    if modes > r0.basis.n_interior() {
        return Err(CliError::usage(format!(
            "--reduce {modes}: the model has only {} interior DOFs",
            r0.basis.n_interior()
        )));
    }
    let red = r0.reduce(modes)?;
    let r1 = Reducer::new(sys1, record, spr)?;
    let e1 = r1.certificate_of(&red.t, false)?.error;
    let mut info = red.info();
    info.certified_error = info.certified_error.max(e1);
    info.certifies = Some(format!(
        "one basis for the branch, certified at both ends of the range up to {} harmonics; \
         amplitude and size are in the reduced coordinates",
        spr / 2
    ));
    if opts.choice == ReduceChoice::Auto && info.certified_error > opts.tol {
        return Ok(None);
    }
    Ok(Some((red.t.clone(), red.boundary.clone(), info)))
}
