//! Probe of issue 10 (two loose pedestals): switches per revolution, per law, per output step and
//! the shortest time between events. `cargo run --release --example twolaw_probe -- [REVS] [VERBOSE_FROM_REV]`.
use rotorfault::model::{load_case, Model};
use rotorfault::solve::{initial_state, ExactPropagator, Initial, StepEvent, StepOptions};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let revs: u64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(400);
    let verbose_from: u64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(u64::MAX);
    let path = "tests/cases/jeffcott_two_loose.toml";
    let m = Model::from_case(&load_case(path.as_ref(), &[]).unwrap()).unwrap();
    let omega = 2800.0 * std::f64::consts::PI / 30.0;
    let sys = m.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let p = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(period / 256.0),
            ..Default::default()
        },
    )
    .unwrap();
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let mut st = p.stepper(0.0, &x0).unwrap();
    let mut rev = 0;
    let (mut sw_rev, mut touches_prev) = (0usize, 0usize);
    let mut per_law = [0usize; 2];
    let mut max_in_step = 0usize;
    let mut in_step = 0usize;
    let mut last_t = 0.0f64;
    let mut min_gap = f64::MAX;
    let t0 = std::time::Instant::now();
    while st.sample_index() < revs * 256 {
        let ev = st.step().unwrap();
        match ev {
            StepEvent::Sample { k, .. } => {
                max_in_step = max_in_step.max(in_step);
                in_step = 0;
                if k % 256 == 0 {
                    rev += 1;
                    let tch = st.unresolved_touches();
                    if rev % 10 == 0 || rev >= verbose_from {
                        println!("rev {rev}: switches {sw_rev} (law0 {} law1 {}), max/step {max_in_step}, min gap {min_gap:.3e}, touches +{}, slid {:.4}, wall {:.2} s",
                            per_law[0], per_law[1], tch - touches_prev, st.sliding_time(), t0.elapsed().as_secs_f64());
                    }
                    touches_prev = tch;
                    sw_rev = 0;
                    per_law = [0; 2];
                    max_in_step = 0;
                    min_gap = f64::MAX;
                }
            }
            StepEvent::Switch { t, law, from, to } => {
                sw_rev += 1;
                per_law[law] += 1;
                in_step += 1;
                min_gap = min_gap.min(t - last_t);
                if rev >= verbose_from {
                    println!(
                        "  t={t:.15} law {law} {from}->{to} held {:?} gap {:.3e}",
                        st.sliding_laws(),
                        t - last_t
                    );
                }
                last_t = t;
            }
        }
    }
    println!(
        "total switches {} touches {} slid {}",
        st.switches(),
        st.unresolved_touches(),
        st.sliding_time()
    );
}
