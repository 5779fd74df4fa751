//! The run-up Bode phase unwrapped along the speed axis (issue 11): `phase_unwrapped_*_deg` in
//! the JSON and bode.csv, drawn in bode.png. A linear Jeffcott rotor with its unbalance at
//! −90° passes its critical: the raw phase `arg X` runs from −90° through −180°, where it wraps
//! to +180°; the unwrapped phase must go on to about −270°, as the closed form of the linear
//! response (`unbalance`, sampled finely enough that it cannot alias) does.

use crate::common;
use common::{cli_json as rotorfault, floats};
use std::path::Path;

/// Largest |φ_{k+1} − φ_k| over neighbours whose amplitudes are both above `noise`.
fn largest_step(phase: &[f64], amp: &[f64], noise: f64) -> f64 {
    (1..phase.len())
        .filter(|&k| amp[k] > noise && amp[k - 1] > noise)
        .map(|k| (phase[k] - phase[k - 1]).abs())
        .fold(0.0, f64::max)
}

/// Measured (2026-12-15): the raw phase 2000 → 3400 r/min at 200 r/min/s jumps by 356.48° once
/// (the wrap at the critical); unwrapped, the largest step between revolutions is 4.19°, the
/// first value −94.15° against the closed form's −93.94° (0.21°), the lag growth −171.22°
/// against −171.29° (0.07°); tolerances 3×.
#[test]
fn the_bode_phase_is_unwrapped_along_the_run() {
    let dir = std::env::temp_dir().join(format!("rotorfault-unwrap-{}", std::process::id()));
    let lin = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/cases/jeffcott_linear.toml")
        .display()
        .to_string();
    let set = "unbalance[0].phase_deg=-90";
    let r = rotorfault(&[
        "runup",
        &lin,
        "--set",
        set,
        "--from",
        "2000",
        "--to",
        "3400",
        "--rate",
        "200",
        "--node",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let b = &r["bode"];
    let speed = floats(&b["speed_rpm"]);
    let amp = floats(&b["amplitude_y"]);
    let raw = floats(&b["phase_y_deg"]);
    let un = floats(&b["phase_unwrapped_y_deg"]);
    assert_eq!(un.len(), raw.len());
    let noise = 1e-3 * amp.iter().cloned().fold(0.0, f64::max);
    // The raw phase wraps (so the data exercise the unwrapping) ...
    let raw_step = largest_step(&raw, &amp, noise);
    // ... the unwrapped one does not, and differs from it by whole turns only.
    let un_step = largest_step(&un, &amp, noise);
    let turns = raw
        .iter()
        .zip(&un)
        .map(|(a, b)| {
            let n = (a - b) / 360.0;
            (n - n.round()).abs()
        })
        .fold(0.0, f64::max);
    // Closed form: the linear steady-state phase, 1 r/min apart (under 2° per step here),
    // unwrapped the same way.
    let u = rotorfault(&[
        "unbalance",
        &lin,
        "--set",
        set,
        "--speeds",
        &format!(
            "{:.0}:{:.0}:1",
            speed[0].ceil(),
            speed[speed.len() - 1].floor()
        ),
        "--node",
        "3",
    ]);
    let mut cf = floats(&u["phase_deg"]);
    for k in 1..cf.len() {
        cf[k] -= 360.0 * ((cf[k] - cf[k - 1]) / 360.0).round();
    }
    let cf_growth = cf[cf.len() - 1] - cf[0];
    let growth = un[un.len() - 1] - un[0];
    eprintln!(
        "measured: raw largest step {raw_step:.2}°, unwrapped {un_step:.2}°, whole turns to \
         {turns:.1e}; first unwrapped {:.2}°, growth {growth:.2}° against the closed form's \
         {cf_growth:.2}° (first {:.2}°)",
        un[0], cf[0]
    );
    assert!(raw_step > 300.0, "the raw phase never wrapped: {raw_step}");
    assert!(un_step < 180.0, "{un_step}");
    assert!(turns < 1e-9, "{turns}");
    // Anchored at the lowest speed: the in-phase side, in (−180°, 180°].
    assert!(un[0] > -180.0 && un[0] <= 180.0, "{}", un[0]);
    assert!((un[0] - cf[0]).abs() < 0.65, "{} vs {}", un[0], cf[0]);
    assert!((growth - cf_growth).abs() < 0.21, "{growth} vs {cf_growth}");
    // bode.csv carries the same column beside the raw phase.
    let csv = std::fs::read_to_string(dir.join("bode.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ci, cr) = (col("phase_unwrapped_y_deg"), col("phase_y_deg"));
    assert_eq!(ci, cr + 1, "{header:?}");
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((last[ci] - un[un.len() - 1]).abs() < 1e-9 * un[un.len() - 1].abs().max(1.0));
    std::fs::remove_dir_all(&dir).ok();
}
