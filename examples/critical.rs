//! Print the critical speeds of a case: `cargo run --release --example critical -- CASE`.
use rotorfault::linear::critical_speeds;
use rotorfault::model::{Case, Model};
fn main() {
    let path = std::env::args().nth(1).expect("case path");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut case: Case = toml::from_str(&text).unwrap();
    case.damping = None;
    let t = std::time::Instant::now();
    let model = Model::from_case(&case).unwrap();
    let c = critical_speeds(&model, 100.0, 20000.0).unwrap();
    println!("{c:?}  ({:.3} s)", t.elapsed().as_secs_f64());
    let t = std::time::Instant::now();
    let m = rotorfault::linear::modal(&model, 176.0, Default::default()).unwrap();
    println!("modal: {:.2} ms", t.elapsed().as_secs_f64() * 1e3);
    for md in m.modes.iter().take(8) {
        println!(
            "{:10.3} Hz xi={:.4} {:?}",
            md.frequency_hz, md.damping_ratio, md.whirl
        );
    }
}
