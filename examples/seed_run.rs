//! Time one nonlinear run of the seed rig (the whole-run benchmark of docs/performance.md):
//! `cargo run --release --example seed_run -- [RPM] [REVS] [SET...]`; `NEWMARK_STEPS=2048` for Newmark.
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::solve::{simulate, Initial, Method, RunOptions, StepOptions};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rpm: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1680.0);
    let revs: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let sets: Vec<String> = args.iter().skip(3).cloned().collect();
    let case = load_case("cases/ma2013.toml".as_ref(), &sets).unwrap();
    let model = Model::from_case(&case).unwrap();
    let omega = rpm * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let t = std::time::Instant::now();
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = RunOptions {
        step: StepOptions {
            dt: Some(period / 256.0),
            ..Default::default()
        },
        n_samples: revs * 256,
        record: vec![
            model.dof(26, NodeDof::Y),
            model.dof(26, NodeDof::Z),
            model.pedestals[0].dof,
        ],
        ..Default::default()
    };
    let prop = rotorfault::solve::ExactPropagator::new(&sys, &opts.step).unwrap();
    println!(
        "precompute {:.3} s, worst cond {:.3e}",
        t.elapsed().as_secs_f64(),
        prop.worst_condition()
    );
    let t = std::time::Instant::now();
    let method = match std::env::var("NEWMARK_STEPS") {
        Ok(n) => Method::Newmark {
            steps_per_period: n.parse().unwrap(),
        },
        Err(_) => Method::Exact,
    };
    let tr = simulate(&sys, method, &Initial::Equilibrium, &opts).unwrap();
    let w = t.elapsed().as_secs_f64();
    let last = |v: &Vec<f64>| {
        let s = &v[v.len() - 256 * 50..];
        (
            s.iter().cloned().fold(f64::MAX, f64::min),
            s.iter().cloned().fold(f64::MIN, f64::max),
        )
    };
    println!(
        "run {w:.3} s, switches {} ({:.2}/rev)",
        tr.switches,
        tr.switches as f64 / revs as f64
    );
    println!(
        "y26 {:?}  z26 {:?}  yp {:?}",
        last(&tr.disp[0]),
        last(&tr.disp[1]),
        last(&tr.disp[2])
    );
}
