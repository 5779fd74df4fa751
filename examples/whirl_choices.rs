//! The oil-whirl template's two measured choices, varied one at a time: the largest 1X orbit
//! the whirl starts from (0.1, 0.25, 0.5 c) and the e-foldings of growth of the steady
//! transient and the run-up's dwell (7, 14, 21). For each: the row's verdict and, per severity,
//! the check, the steady verdict, the largest sub-synchronous line, the revolutions of growth
//! and what the dwell showed (docs/atlas.md, "Oil whirl: the measured choices").
//!
//! `cargo run --release --example whirl_choices -- tests/cases/jeffcott_loose.toml --quick`

use rayon::prelude::*;
use rotorfault::atlas::templates::{FaultKind, Template};
use rotorfault::atlas::{runs, table, Budget, FaultSection};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().ok_or("usage: whirl_choices CASE [--quick]")?;
    let quick = args.iter().any(|a| a == "--quick");
    let case = rotorfault::model::load::load_case(std::path::Path::new(path), &[])?;
    let speed = case.speed_rpm.ok_or("the case has no speed_rpm")?;
    let b = if quick {
        Budget::quick()
    } else {
        Budget::full()
    };
    let (mut rig, _) = runs::rig(&case, speed, &b)?;
    for (orbit, efolds) in [
        (0.25, 14.0),
        (0.1, 14.0),
        (0.5, 14.0),
        (0.25, 7.0),
        (0.25, 21.0),
    ] {
        rig.whirl_orbit = orbit;
        rig.growth_efolds = efolds;
        let start = std::time::Instant::now();
        let Template::Variants { variants, .. } = rig.template(FaultKind::OilWhirl, &case) else {
            println!("orbit {orbit} c, {efolds} e-folds: skipped");
            continue;
        };
        let growth: Vec<usize> = variants.iter().map(|v| v.growth_revs).collect();
        let outcomes: Vec<_> = variants
            .into_par_iter()
            .map(|v| runs::run_variant(v, &b))
            .collect();
        let sec = FaultSection {
            fault: FaultKind::OilWhirl,
            how: String::new(),
            skipped: None,
            outcomes,
        };
        let row = table::row(&sec, rig.n1_rpm);
        println!(
            "orbit ≤ {orbit} c, {efolds} e-folds: {} ({:.1} s wall)",
            row.verdict,
            start.elapsed().as_secs_f64()
        );
        for (s, g) in row.severities.iter().zip(growth) {
            let m = s.measures.as_ref();
            let line = m.and_then(|m| m.largest_subsynchronous.as_ref());
            let dwell = s.runup.as_ref().and_then(|r| r.dwell.as_ref());
            println!(
                "  s{}: {g} rev growth; {}; verdict {}; 1X {:.2} µm; largest sub-sync {}; dwell {}{}",
                s.severity,
                s.check
                    .as_ref()
                    .map_or("no check".into(), |c| format!("{} met={}", c.text, c.met)),
                m.map_or("-".into(), |m| m.verdict.clone()),
                m.map_or(f64::NAN, |m| m.one_x_m * 1e6),
                line.map_or("none".into(), |l| format!(
                    "{:.3}X at {:.2} × 1X",
                    l.order, l.ratio_to_1x
                )),
                dwell.map_or("-".into(), |d| format!(
                    "non-1X {:.3} → {:.3} µm, {:.1} e-folds (last quarter {:.2})",
                    d.start_m * 1e6,
                    d.end_m * 1e6,
                    d.efolds,
                    d.efolds_last_quarter
                )),
                if s.failed.is_empty() {
                    String::new()
                } else {
                    format!("; FAILED {:?}", s.failed)
                }
            );
        }
    }
    Ok(())
}
