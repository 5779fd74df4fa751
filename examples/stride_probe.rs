//! Probe: one study point of the seed, full model, with transient strides 1 and 8 (the section
//! points of the last revolutions), for checking that a stride changes only round-off.
use rotorfault::model::NodeDof;
use rotorfault::reproduce::ma2013::{model_for, studies, Variant};
use rotorfault::solve::{simulate, Initial, Method, RunOptions, StepOptions};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (id, value, transient) = (
        &args[1],
        args[2].parse::<f64>().unwrap(),
        args[3].parse::<usize>().unwrap(),
    );
    let all = studies();
    let study = all.iter().find(|s| s.id == *id).unwrap();
    let (model, speed) = model_for(study, value, &Variant::default()).unwrap();
    let omega = speed * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    for stride in [1u32, 2, 4, 8] {
        let opts = RunOptions {
            step: StepOptions {
                dt: Some(period / 256.0),
                transient_stride: stride,
                ..Default::default()
            },
            n_samples: 256 * 8,
            discard_samples: 256 * transient,
            record: vec![model.dof(26, NodeDof::Y), model.dof(26, NodeDof::Z)],
            ..Default::default()
        };
        let tr = simulate(&sys, Method::Exact, &Initial::Equilibrium, &opts).unwrap();
        let pts: Vec<String> = (0..8)
            .map(|r| {
                format!(
                    "({:.6e},{:.6e})",
                    tr.disp[0][256 * r + 255],
                    tr.disp[1][256 * r + 255]
                )
            })
            .collect();
        println!(
            "stride {stride}: switches {} rec {}: {}",
            tr.switches,
            tr.switches_recorded,
            pts.join(" ")
        );
    }
}
