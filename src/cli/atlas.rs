//! `atlas`: the fault atlas of a case's rig ([`crate::atlas`]).

use super::args::AtlasArgs;
use super::output::{print_json, OutDir};
use super::{CliError, CliResult};
use crate::atlas::{self, page, Budget};
use crate::model::load::load_case;

pub fn atlas(a: AtlasArgs) -> CliResult<()> {
    let case = load_case(&a.case, &a.set)?;
    if let Ok(text) = std::fs::read_to_string(&a.case) {
        super::provenance::case(&a.case, &text, case.name.as_deref(), &a.set);
    }
    super::linear_cmds::warn_implausible(&case);
    let speed = match a.speed.or(case.speed_rpm) {
        Some(s) if s.is_finite() && s > 0.0 => s,
        Some(s) => return Err(CliError::usage(format!("--speed {s}: must be positive"))),
        None => {
            return Err(CliError::usage(format!(
                "{}: no running speed: give --speed RPM or `speed_rpm` in the case",
                a.case.display()
            )))
        }
    };
    let budget = if a.quick {
        Budget::quick()
    } else {
        Budget::full()
    };
    let out = OutDir::open(Some(&a.out))?.expect("--out is required");
    std::fs::create_dir_all(out.path("fig")).map_err(|e| crate::Error::Io {
        path: out.path("fig"),
        source: e,
    })?;
    let threads = a.threads.map(|n| n.max(1));
    super::provenance::threads(threads.unwrap_or_else(rayon::current_num_threads));
    let progress = |line: &str| eprintln!("atlas: {line}");
    eprintln!(
        "atlas: {} at {speed:.0} r/min{}",
        a.case.display(),
        if a.quick { " (--quick)" } else { "" }
    );
    let run = || atlas::run_atlas(&case, speed, &budget, progress);
    let atl = match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| CliError::usage(format!("--threads {n}: {e}")))?
            .install(run)?,
        None => run()?,
    };
    let rows: Vec<atlas::Row> = atl
        .sections
        .iter()
        .map(|s| atlas::row(s, atl.n1_rpm))
        .collect();
    let mut figs = Vec::new();
    for s in &atl.sections {
        let mut v = Vec::new();
        for o in &s.outcomes {
            v.push(page::outcome_figures(out.dir(), o, atl.n1_rpm)?);
        }
        figs.push(v);
    }
    page::check_written(out.dir(), &figs)?;
    crate::io::atomic::write_atomic(
        &out.path("signature_table.csv"),
        page::table_csv(&rows).as_bytes(),
    )?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    page::write_page(out.dir(), &atl, &rows, &figs, &command)?;
    let summary = page::summary(&atl, &rows, &figs);
    let index = out.path("index.html");
    out.finish(&summary)?;
    if a.json {
        print_json(&summary);
    } else {
        println!(
            "{}: fault atlas at {speed:.0} r/min (N1 = {:.0} r/min), {:.1} s",
            atl.name, atl.n1_rpm, atl.wall_s
        );
        for r in &rows {
            println!("  {:<13} {:<14} {}", r.fault, r.verdict, r.expectation);
        }
        println!("  page: {}", index.display());
    }
    Ok(())
}
