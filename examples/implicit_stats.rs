//! Work counters of the implicit integrator on the seed rig (λ = 4, 1680 r/min):
//! `cargo run --release --example implicit_stats -- REVS RTOL ATOL`; or of a case with
//! `[[fault]]` elements as `simulate --method implicit --no-lyapunov` runs it:
//! `implicit_stats CASE.toml RPM TRANSIENT REVS [equilibrium|linear] [RTOL]`.
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::solve::implicit::{simulate_implicit, NonlinearSystem};
use rotorfault::solve::speed::SpeedProfile;
use rotorfault::solve::{initial_state, ImplicitOptions, Initial, RunOptions, StepOptions};

/// The counters of a fault case's run (the transient is integrated, as `simulate` does).
fn case_stats(args: &[String]) {
    let path = std::path::Path::new(&args[1]);
    let rpm: f64 = args[2].parse().unwrap();
    let transient: usize = args[3].parse().unwrap();
    let revs: usize = args[4].parse().unwrap();
    let initial = match args.get(5).map(String::as_str) {
        Some("linear") => Initial::LinearSteadyState,
        _ => Initial::Equilibrium,
    };
    let rtol: f64 = args.get(6).map_or(1e-6, |s| s.parse().unwrap());
    let case = load_case(path, &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let omega = rpm * std::f64::consts::PI / 30.0;
    let ns = model.nonlinear_system(SpeedProfile::constant(omega));
    let x0 = model.fault_initial_state(omega, &initial).unwrap();
    let period = 2.0 * std::f64::consts::PI / omega;
    let node = case.default_record_node();
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 256.0),
            ..Default::default()
        },
        discard_samples: 256 * transient,
        n_samples: 256 * revs,
        record: vec![model.dof(node, NodeDof::Y)],
        ..Default::default()
    };
    let io = ImplicitOptions {
        rtol,
        ..Default::default()
    };
    let t = std::time::Instant::now();
    let (tr, st) = simulate_implicit(&ns, &io, &x0, &opts).unwrap();
    let (lo, hi) = tr.disp[0]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    println!(
        "{} at {rpm} r/min, {transient}+{revs} rev: {:.3} s wall, {st:?}, rejected {:.1} % of \
         attempts, y peak-to-peak {:.6e} m",
        args[1],
        t.elapsed().as_secs_f64(),
        100.0 * st.rejected as f64 / (st.steps + st.rejected) as f64,
        hi - lo
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).is_some_and(|a| a.ends_with(".toml")) {
        return case_stats(&args);
    }
    let revs: usize = args.get(1).map_or(20, |s| s.parse().unwrap());
    let rtol: f64 = args.get(2).map_or(1e-7, |s| s.parse().unwrap());
    let atol: f64 = args.get(3).map_or(1e-11, |s| s.parse().unwrap());
    let case = load_case(std::path::Path::new("cases/ma2013.toml"), &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let ns = NonlinearSystem::from_piecewise(&sys);
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 256.0),
            ..Default::default()
        },
        n_samples: 256 * revs,
        record: vec![model.dof(26, NodeDof::Y)],
        ..Default::default()
    };
    let io = ImplicitOptions {
        rtol,
        atol,
        h_max: None,
    };
    let t = std::time::Instant::now();
    let (tr, stats) = simulate_implicit(&ns, &io, &x0, &opts).unwrap();
    let wall = t.elapsed().as_secs_f64();
    let ex = rotorfault::solve::simulate(
        &sys,
        rotorfault::solve::Method::Exact,
        &Initial::Equilibrium,
        &opts,
    )
    .unwrap();
    let (lo, hi) = ex.disp[0]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let err = (0..revs)
        .map(|r| (tr.disp[0][(r + 1) * 256 - 1] - ex.disp[0][(r + 1) * 256 - 1]).abs())
        .fold(0.0, f64::max)
        / (hi - lo);
    println!(
        "{revs} revs: implicit {wall:.3} s, {stats:?}, switches {} (exact {}); Poincaré y difference {err:.2e} of the orbit size",
        tr.switches, ex.switches
    );
}
