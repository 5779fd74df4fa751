//! Where the time of one reduced run of the seed rig goes (docs/performance.md, "Reduced
//! models"): `cargo run --release --example reduce_timing -- [RPM] [REVS] [auto|off|N] [SET...]`.
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::solve::reduce::{choose, ReduceChoice, ReduceOptions};
use rotorfault::solve::{simulate_exact, ExactPropagator, Initial, RunOptions, StepOptions};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rpm: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1680.0);
    let revs: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let choice: ReduceChoice = args.get(3).map(|s| s.parse().unwrap()).unwrap_or_default();
    let sets: Vec<String> = args.iter().skip(4).cloned().collect();
    let t = Instant::now();
    let case = load_case("cases/ma2013.toml".as_ref(), &sets).unwrap();
    let model = Model::from_case(&case).unwrap();
    let omega = rpm * std::f64::consts::PI / 30.0;
    let full = model.system(omega);
    println!("model {:.3} s", t.elapsed().as_secs_f64());
    let record = vec![
        model.dof(26, NodeDof::Y),
        model.dof(26, NodeDof::Z),
        model.pedestals[0].dof,
    ];
    let t = Instant::now();
    let opts = ReduceOptions {
        choice,
        ..Default::default()
    };
    let (red, info) = choose(&full, &record, 256, &opts).unwrap();
    println!(
        "reduction + certificate {:.3} s: {}",
        t.elapsed().as_secs_f64(),
        info.describe()
    );
    let (sys, record) = match &red {
        Some(r) => (
            &r.system,
            record.iter().map(|&d| r.coordinate(d).unwrap()).collect(),
        ),
        None => (&full, record),
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let ropts = RunOptions {
        step: StepOptions {
            dt: Some(period / 256.0),
            ..Default::default()
        },
        n_samples: revs * 256,
        record,
        ..Default::default()
    };
    let t = Instant::now();
    let prop = ExactPropagator::new(sys, &ropts.step).unwrap();
    println!("propagator {:.3} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let tr = simulate_exact(&prop, sys, &Initial::Equilibrium, &ropts).unwrap();
    println!(
        "run {:.3} s, {} switches; last yp {:.9e}",
        t.elapsed().as_secs_f64(),
        tr.switches,
        tr.disp[2].last().unwrap()
    );
}
