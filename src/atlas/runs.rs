//! The runs of the atlas: the healthy rig, then every variant of every template, a steady run
//! at its speed ([`crate::run::run_point`]) and a run-up through the first critical speed
//! ([`crate::runup::run_runup`]), in parallel over the variants (rayon; each run is
//! sequential inside, so the results do not depend on the thread count).

use rayon::prelude::*;

use super::templates::{healthy_case, main_disc, rotor_mass, FaultKind, Rig, Template, Variant};
use crate::error::{Error, Result};
use crate::model::{Case, Model};
use crate::run::{run_point, RunResult, RunSpec};
use crate::runup::{run_runup, RunupResult, RunupSpec};
use crate::solve::{ImplicitOptions, Initial, Method};

/// Revolutions and sampling of the runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Recorded revolutions of a steady run (a multiple of 6, so that 1/2X and 1/3X lines fall
    /// on bins).
    pub revs: usize,
    /// Revolutions discarded first (× the variant's factor).
    pub transient: usize,
    pub samples_per_rev: usize,
    /// Revolutions of a run-up (the rate follows from the range).
    pub runup_revs: f64,
    /// Output samples per revolution of a run-up, at its top speed.
    pub runup_samples_per_rev: usize,
    /// Relative tolerance of the implicit integrator: 1e-4, which keeps the lines of the
    /// signatures (≥ 1 % of the largest) to a fraction of a percent and costs about half the
    /// steps of the default 1e-6 on the seed rig.
    pub rtol: f64,
}

impl Budget {
    /// The atlas: 48 recorded revolutions after 48 (oil whirl: 96 after 144) at 128 samples, run-ups of
    /// 150 revolutions at 32 samples.
    pub fn full() -> Self {
        Budget {
            revs: 48,
            transient: 48,
            samples_per_rev: 128,
            runup_revs: 150.0,
            runup_samples_per_rev: 32,
            rtol: 1e-4,
        }
    }
    /// `--quick` (CI): 24 after 24 revolutions at 64 samples, run-ups of 60 revolutions.
    pub fn quick() -> Self {
        Budget {
            revs: 24,
            transient: 24,
            samples_per_rev: 64,
            runup_revs: 60.0,
            runup_samples_per_rev: 32,
            rtol: 1e-4,
        }
    }

    fn implicit(&self) -> ImplicitOptions {
        ImplicitOptions {
            rtol: self.rtol,
            ..ImplicitOptions::default()
        }
    }
}

/// The orders tracked in a run-up besides 1X, for every fault: 2X and 3X. The sub-harmonics
/// `k/p < 1` are added ([`crate::analysis::runup_period::subharmonic_orders`]), and the common
/// window of every order set to `p` revolutions, where the
/// run's own section shows period `p ≥ 2` ([`crate::analysis::runup_period`]), whatever the
/// fault: the 1X of a period-2 motion then carries none of its 1/2X, and a period-1 run keeps
/// the one-revolution window, whose resolution the crack's 2X resonance in a short run-up
/// needs (a two-revolution mean lowers it by ≈ (2/B)²/3 for a band of B revolutions: on
/// `jeffcott_loose --quick` its peak over the flanks fell from ≥ 1.5 to 1.45).
pub const TRACKED: [f64; 2] = [2.0, 3.0];

/// One variant's runs; a failed run keeps its message (shown as failed, never as a result).
#[derive(Debug)]
pub struct Outcome {
    pub variant: Variant,
    pub steady: std::result::Result<RunResult, String>,
    pub runup: std::result::Result<(RunupSpec, RunupResult), String>,
    /// Wall time of the steady run, and of both runs (s).
    pub steady_s: f64,
    pub wall_s: f64,
}

/// One fault of the atlas: how it was built and its outcomes, or why it was skipped.
#[derive(Debug)]
pub struct FaultSection {
    pub fault: FaultKind,
    pub how: String,
    pub skipped: Option<String>,
    pub outcomes: Vec<Outcome>,
}

/// The whole atlas.
#[derive(Debug)]
pub struct Atlas {
    pub name: String,
    pub speed_rpm: f64,
    pub n1_rpm: f64,
    pub main_disc: usize,
    pub mass: f64,
    /// What the healthy rig changed from the case.
    pub healthy_notes: Vec<String>,
    pub sections: Vec<FaultSection>,
    pub budget: Budget,
    pub wall_s: f64,
}

fn steady_spec(v: &Variant, b: &Budget) -> RunSpec {
    let mut s = RunSpec::new(v.speed_rpm);
    s.revs = b.revs * v.revs_factor;
    s.transient = (b.transient * v.transient_factor).max(v.growth_revs);
    s.samples_per_rev = b.samples_per_rev;
    s.node = v.node;
    s.method = Method::Auto(b.implicit());
    s.initial = Initial::LinearSteadyState;
    s.lyapunov = false;
    s.floquet = false;
    s
}

/// The run-up of a variant: its range in `b.runup_revs · v.runup_factor` revolutions,
/// `revs = (N₂² − N₁²) / (120 · rate)` for a constant rate in r/min/s; then, for a variant with
/// [`Variant::growth_revs`], a dwell of that many revolutions at the top speed (a speed table),
/// so that a self-excited whirl that sets in near the top has the time to grow that the ramp
/// does not give it.
pub fn runup_spec(v: &Variant, b: &Budget) -> RunupSpec {
    let (from, to) = v.runup_rpm;
    let revs = b.runup_revs * v.runup_factor as f64;
    let rate = (to * to - from * from).abs() / (120.0 * revs);
    let profile_rpm = (v.growth_revs > 0).then(|| {
        let t_ramp = (to - from).abs() / rate;
        let t_dwell = v.growth_revs as f64 * 60.0 / to;
        vec![(0.0, from), (t_ramp, to), (t_ramp + t_dwell, to)]
    });
    RunupSpec {
        from_rpm: from,
        to_rpm: to,
        rate_rpm_per_s: rate,
        node: v.node,
        samples_per_rev: b.runup_samples_per_rev,
        implicit: b.implicit(),
        orders: TRACKED.to_vec(),
        profile_rpm,
        subharmonics: true,
    }
}

fn message(e: Error) -> String {
    e.to_string()
}

/// Run one variant (steady, then run-up).
pub fn run_variant(v: Variant, b: &Budget) -> Outcome {
    let start = std::time::Instant::now();
    let model = Model::from_case(&v.case).map_err(message);
    let steady = model
        .as_ref()
        .map_err(Clone::clone)
        .and_then(|m| run_point(m, &steady_spec(&v, b)).map_err(message));
    let steady_s = start.elapsed().as_secs_f64();
    let rs = runup_spec(&v, b);
    let runup = model
        .as_ref()
        .map_err(Clone::clone)
        .and_then(|m| run_runup(m, &rs, |_| {}).map_err(message))
        .map(|r| (rs, r));
    Outcome {
        variant: v,
        steady,
        runup,
        steady_s,
        wall_s: start.elapsed().as_secs_f64(),
    }
}

/// The rig: healthy case and model, running speed, first critical speed, the healthy orbits at
/// the probe nodes.
pub fn rig(case: &Case, speed_rpm: f64, b: &Budget) -> Result<(Rig, Vec<String>)> {
    let source = Model::from_case(case)?;
    let (hcase, notes) = healthy_case(case, &source, speed_rpm)?;
    let model = Model::from_case(&hcase)?;
    let hi = 10.0 * speed_rpm.max(1000.0);
    let n1_rpm = crate::linear::critical_speeds(&model, 30.0, hi)?
        .first()
        .copied()
        .ok_or_else(|| {
            Error::input(format!(
                "the healthy rig has no critical speed below {hi:.0} r/min: the atlas runs up \
                 through the first one"
            ))
        })?;
    let (disc, _) = main_disc(&hcase, &model);
    let mass = rotor_mass(&hcase, &model);
    let mut rig = Rig {
        case: hcase,
        model,
        speed_rpm,
        n1_rpm,
        mass,
        main_disc: disc,
        healthy_at: vec![],
        whirl_orbit: super::oil_whirl::WHIRL_ORBIT,
        growth_efolds: super::oil_whirl::GROWTH_EFOLDS,
    };
    let probes = Rig::probe_nodes(&rig.case, &rig.model);
    let healthy = rig.healthy();
    let runs: Vec<Result<(usize, f64, [f64; 2])>> = probes
        .par_iter()
        .map(|&n| {
            let mut v = healthy.clone();
            v.node = n;
            let r = run_point(&rig.model, &steady_spec(&v, b))?;
            let s = r.signatures()?;
            let one = s.harmonic(1.0).map_or(0.0, |h| h.ellipse.semi_major);
            Ok((n, one, [s.dc_y, s.dc_z]))
        })
        .collect();
    rig.healthy_at = runs.into_iter().collect::<Result<_>>()?;
    Ok((rig, notes))
}

/// Build and run the atlas of `case` at `speed_rpm`; `progress(line)` reports each finished
/// variant.
pub fn run_atlas(
    case: &Case,
    speed_rpm: f64,
    b: &Budget,
    progress: impl Fn(&str) + Sync,
) -> Result<Atlas> {
    let start = std::time::Instant::now();
    if !(speed_rpm.is_finite() && speed_rpm > 0.0) {
        return Err(Error::input(format!(
            "atlas: speed {speed_rpm} r/min must be positive"
        )));
    }
    let (rig, healthy_notes) = rig(case, speed_rpm, b)?;
    let templates: Vec<(FaultKind, Template)> = FaultKind::ALL
        .iter()
        .map(|&f| (f, rig.template(f, case)))
        .collect();
    let jobs: Vec<(usize, Variant)> = templates
        .iter()
        .enumerate()
        .flat_map(|(i, (_, t))| match t {
            Template::Variants { variants, .. } => {
                variants.iter().cloned().map(|v| (i, v)).collect::<Vec<_>>()
            }
            Template::Skipped(_) => vec![],
        })
        .collect();
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let outcomes: Vec<(usize, Outcome)> = jobs
        .into_par_iter()
        .map(|(i, v)| {
            let o = run_variant(v, b);
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let state = match (&o.steady, &o.runup) {
                (Ok(_), Ok(_)) => "ok".to_string(),
                (Err(e), _) | (_, Err(e)) => format!("FAILED: {e}"),
            };
            progress(&format!(
                "[{k}/{total}] {} s{} ({}) {:.1} s (steady {:.1} s): {state}",
                o.variant.fault.slug(),
                o.variant.severity,
                o.variant.label,
                o.wall_s,
                o.steady_s
            ));
            (i, o)
        })
        .collect();
    let mut sections: Vec<FaultSection> = templates
        .into_iter()
        .map(|(fault, t)| match t {
            Template::Variants { how, .. } => FaultSection {
                fault,
                how,
                skipped: None,
                outcomes: vec![],
            },
            Template::Skipped(why) => FaultSection {
                fault,
                how: String::new(),
                skipped: Some(why),
                outcomes: vec![],
            },
        })
        .collect();
    for (i, o) in outcomes {
        sections[i].outcomes.push(o);
    }
    Ok(Atlas {
        name: case.name.clone().unwrap_or_else(|| "case".into()),
        speed_rpm,
        n1_rpm: rig.n1_rpm,
        main_disc: rig.main_disc,
        mass: rig.mass,
        healthy_notes,
        sections,
        budget: *b,
        wall_s: start.elapsed().as_secs_f64(),
    })
}
