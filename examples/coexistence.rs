//! Coexisting attractors of the seed rig: which orbit a run settles on, over a plane of starts.
//!
//! `cargo run --release --example coexistence -- [OUT_DIR] [SET...]` (default
//! `coexistence-out`, the shipped case: λ = 4, condition 1, 1680 r/min, gravity on).
//!
//! The starts are `u = u_eq + s·Re(U e^{iφ})`, `v = s·Re(iΩ U e^{iφ})`: the static equilibrium
//! plus the linear steady-state harmonic response `U` scaled by `s` and shifted in phase by `φ`
//! against the forcing (`s = 0`: the start at rest, `s = 1, φ = 0`: the linear steady state used
//! by `reproduce`). Each start runs 700 transient + 300 recorded revolutions and is classified
//! as every run is (Poincaré clustering, shooting + Floquet for Pn). Writes `basin.csv` and the
//! verdict map `basin.svg`/`basin.png`.
use rayon::prelude::*;
use rotorfault::model::{load_case, Model};
use rotorfault::plot::{verdict_map, VerdictMap};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::{initial_state, Initial};
use std::fmt::Write as _;
use std::path::PathBuf;

fn main() {
    rotorfault::deterministic();
    let args: Vec<String> = std::env::args().collect();
    let out = PathBuf::from(args.get(1).map_or("coexistence-out", |s| s.as_str()));
    let sets: Vec<String> = args.iter().skip(2).cloned().collect();
    let case = load_case(
        concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml").as_ref(),
        &sets,
    )
    .unwrap_or_else(|e| panic!("case: {e}"));
    let model = Model::from_case(&case).expect("model");
    let rpm = case.speed_rpm.unwrap_or(1680.0);
    let omega = rpm * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let n = model.ndof;
    let eq = initial_state(&sys, &Initial::Equilibrium).expect("equilibrium");
    let lss = initial_state(&sys, &Initial::LinearSteadyState).expect("linear steady state");
    // x_lss − x_eq = [Re U; Re(iΩU)] = [Re U; −Ω Im U].
    let (ur, ui): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|i| (lss[i] - eq[i], -(lss[n + i] - eq[n + i]) / omega))
        .unzip();
    let scales: Vec<f64> = (0..=12).map(|k| 0.125 * k as f64).collect();
    let phases: Vec<f64> = (0..12).map(|k| 30.0 * k as f64).collect();
    let starts: Vec<(usize, usize)> = (0..phases.len())
        .flat_map(|j| (0..scales.len()).map(move |i| (i, j)))
        .collect();
    let t = std::time::Instant::now();
    let verdicts: Vec<String> = starts
        .par_iter()
        .map(|&(i, j)| {
            let (s, phi) = (scales[i], phases[j].to_radians());
            let (c, sn) = (phi.cos(), phi.sin());
            // U e^{iφ}: re = ur c − ui sn, im = ur sn + ui c; Re(iΩ U e^{iφ}) = −Ω im.
            let u = (0..n)
                .map(|k| eq[k] + s * (ur[k] * c - ui[k] * sn))
                .collect();
            let v = (0..n)
                .map(|k| -s * omega * (ur[k] * sn + ui[k] * c))
                .collect();
            let mut spec = RunSpec::new(rpm);
            spec.initial = Initial::Given { u, v };
            spec.transient = 700;
            spec.revs = 300;
            spec.lyapunov = false;
            match run_point(&model, &spec) {
                Ok(r) => r.classification.verdict.to_string(),
                Err(e) => {
                    eprintln!("s = {s}, φ = {}°: {e}", phases[j]);
                    "failed".to_string()
                }
            }
        })
        .collect();
    let wall = t.elapsed().as_secs_f64();
    std::fs::create_dir_all(&out).expect("output directory");
    let mut csv = String::from("scale,phase_deg,verdict\n");
    let mut rows = vec![vec![String::new(); scales.len()]; phases.len()];
    for (&(i, j), v) in starts.iter().zip(&verdicts) {
        writeln!(csv, "{},{},{v}", scales[i], phases[j]).unwrap();
        rows[j][i] = v.clone();
    }
    std::fs::write(out.join("basin.csv"), csv).expect("basin.csv");
    let map = VerdictMap::new(
        format!("Where the runs settle: {} at {rpm} r/min", model.name),
        "start amplitude s (× linear steady state)",
        "start phase φ (deg)",
        scales.clone(),
        phases.clone(),
        rows,
    );
    verdict_map(&out.join("basin"), &map).expect("figure");
    let mut counts = std::collections::BTreeMap::new();
    for v in &verdicts {
        *counts.entry(v.as_str()).or_insert(0) += 1;
    }
    println!(
        "{} starts in {wall:.1} s: {counts:?}; {}",
        verdicts.len(),
        out.join("basin.png").display()
    );
}
