//! `sweep-merge DIR`: the shards of a sweep merged into the files the unsharded sweep writes.

use super::args::SweepMergeArgs;
use super::output::OutDir;
use super::sweep::{publish, SweepAbout, SweepPoint};
use super::{CliError, CliResult};
use crate::sweep::shard::{self, is_incomplete};

/// Checks every shard in `DIR/shards/` (each point present exactly once, one sweep), then
/// writes `points.json`, `points.csv`, the figures, `index.html` and `summary.json` as
/// `sweep` does: byte-identical `points.json`, CSV and figures. A missing, unfinished or
/// duplicated shard is reported by name with its points, exit 1, nothing written.
pub fn sweep_merge(a: SweepMergeArgs) -> CliResult<()> {
    let start = std::time::Instant::now();
    let merged = shard::merge::<SweepPoint>(&a.dir).map_err(|e| {
        let incomplete = is_incomplete(&e);
        let mut err = CliError::from(e);
        if incomplete {
            err.code = 1;
        }
        err
    })?;
    let revs = merged
        .manifest
        .options
        .get("revs")
        .and_then(serde_json::Value::as_u64)
        .ok_or_else(|| {
            CliError::usage(format!(
                "{}: the shards' manifest has no `revs` option: not written by `rotorfault sweep`",
                a.dir.display()
            ))
        })? as usize;
    let out = OutDir::open(Some(&a.dir))?.expect("folder given");
    if !a.json {
        let names: Vec<String> = merged.shards.iter().map(|s| s.name()).collect();
        println!("sweep-merge: {} shards ({})", names.len(), names.join(", "));
    }
    let subject = match merged
        .manifest
        .options
        .get("node_ran")
        .and_then(|n| n.as_u64())
    {
        Some(n) => format!("{}, node {n}", merged.manifest.case_name),
        None => merged.manifest.case_name.clone(),
    };
    publish(
        out,
        &merged.spec,
        &merged.outcome,
        &SweepAbout {
            params: &merged.manifest.params.join(" × "),
            revs,
            // The engine that ran, as the sweep recorded it in the manifest.
            method: merged
                .manifest
                .options
                .get("method_ran")
                .and_then(serde_json::Value::as_str)
                .unwrap_or("exact"),
            subject: &subject,
        },
        start,
        a.json,
    )
}
