//! Calibrate the reconstructed seed rig (docs/seed-rig.md): find the element lengths of the
//! outer spans (bearing to disc, 7 elements each) and of the span between the discs
//! (11 elements) so that the first two critical speeds are 1680 and 6450 r/min.
//!
//! `cargo run --release --example calibrate_ma2013`
use rotorfault::linear::critical_speeds;
use rotorfault::model::case::ShaftRow;
use rotorfault::model::{Case, Model};

fn crit(base: &Case, la: f64, lb: f64) -> [f64; 2] {
    let mut case = base.clone();
    let row = |length: f64, n: usize| ShaftRow {
        length,
        n,
        ..base.shaft[0].clone()
    };
    case.shaft = vec![row(la, 7), row(lb, 11), row(la, 7)];
    case.damping = None;
    let model = Model::from_case(&case).unwrap();
    let c = critical_speeds(&model, 500.0, 12000.0).unwrap();
    [c[0], c[1]]
}

fn main() {
    let text = std::fs::read_to_string("cases/ma2013.toml").unwrap();
    let base: Case = toml::from_str(&text).unwrap();
    let target = [1680.0, 6450.0];
    let (mut la, mut lb) = (0.02, 0.02);
    for it in 0..12 {
        let c = crit(&base, la, lb);
        let r = [c[0] / target[0] - 1.0, c[1] / target[1] - 1.0];
        println!(
            "it {it}: la = {la:.6} m, lb = {lb:.6} m -> {:.2}, {:.2} r/min",
            c[0], c[1]
        );
        if r[0].abs() < 1e-5 && r[1].abs() < 1e-5 {
            break;
        }
        // Newton on log-lengths with a finite-difference Jacobian of log-speeds.
        let h = 1e-3;
        let ca = crit(&base, la * (1.0 + h), lb);
        let cb = crit(&base, la, lb * (1.0 + h));
        let j = [
            [(ca[0] / c[0]).ln() / h, (cb[0] / c[0]).ln() / h],
            [(ca[1] / c[1]).ln() / h, (cb[1] / c[1]).ln() / h],
        ];
        let f = [(target[0] / c[0]).ln(), (target[1] / c[1]).ln()];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let da = (f[0] * j[1][1] - f[1] * j[0][1]) / det;
        let db = (j[0][0] * f[1] - j[1][0] * f[0]) / det;
        la *= da.clamp(-0.3, 0.3).exp();
        lb *= db.clamp(-0.3, 0.3).exp();
    }
}
