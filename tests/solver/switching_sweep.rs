//! Issue 10: a λ sweep of the seed rig with the clearance δ1 = 1 mm (the simplified law's force
//! jump is in reach) under both gravity settings has no failed point.

use rotorfault::model::{load_case, Model};
use rotorfault::run::{run_point, RunSpec};

#[test]
fn lambda_sweep_with_clearance_has_no_failed_point() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml");
    let mut failed = Vec::new();
    for gravity in ["true", "false"] {
        for lambda in [0.0f64, 2.0, 4.0, 6.0, 8.0] {
            let sets = vec![
                format!("gravity.enabled={gravity}"),
                "pedestal[0].support.clearance=1e-3".to_string(),
                format!("pedestal[0].support.kb1={}", 2.0 * 10f64.powf(lambda)),
                format!("pedestal[0].support.cb1={}", 7.8125 * 2f64.powf(lambda)),
            ];
            let m = Model::from_case(&load_case(path.as_ref(), &sets).unwrap()).unwrap();
            let mut s = RunSpec::new(1680.0);
            s.revs = 60;
            s.transient = 60;
            s.lyapunov_revs = 40;
            match run_point(&m, &s) {
                Ok(r) => println!(
                    "gravity {gravity}, λ = {lambda}: {} ({} switches, slid {} s)",
                    r.classification.verdict, r.switches, r.sliding_s
                ),
                Err(e) => failed.push(format!("gravity {gravity}, λ = {lambda}: {e}")),
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}
