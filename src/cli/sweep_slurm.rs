//! `sweep .. --sbatch N [--sbatch-opt ..] [--submit]`: the Slurm scripts of a sharded sweep
//! (see [`crate::sweep::slurm`]), written into the sweep's folder and optionally submitted.

use std::path::{Path, PathBuf};

use super::args::SweepArgs;
use super::{CliError, CliResult};
use crate::io::atomic::write_atomic;
use crate::sweep::shard::SHARD_DIR;
use crate::sweep::slurm::{self, ArrayJob, MERGE_SCRIPT, SWEEP_SCRIPT};
use crate::sweep::store::read_manifest;
use crate::sweep::{Manifest, Shard};

/// Writes `DIR/sweep.sbatch` and `DIR/merge.sbatch` for `tasks` shards of the sweep whose
/// manifest is `manifest`, then submits them (`--submit`) or prints how to.
pub fn write_scripts(
    a: &SweepArgs,
    dir: &Path,
    manifest: &Manifest,
    tasks: usize,
) -> CliResult<()> {
    if tasks == 0 {
        return Err(CliError::usage(
            "--sbatch 0: an array job needs at least one task",
        ));
    }
    if a.resume && a.overwrite {
        return Err(CliError::usage(
            "--resume and --overwrite exclude each other",
        ));
    }
    let io_err = |path: &Path, e: std::io::Error| crate::Error::Io {
        path: path.to_path_buf(),
        source: e,
    };
    let cwd = std::env::current_dir().map_err(|e| io_err(Path::new("."), e))?;
    let out_dir = cwd.join(dir);
    let shards = out_dir.join(SHARD_DIR);
    std::fs::create_dir_all(&shards).map_err(|e| io_err(&shards, e))?;
    check_existing(&shards, manifest, tasks, a.overwrite)?;
    let exe = std::env::current_exe().map_err(|e| io_err(Path::new("rotorfault"), e))?;
    let argv: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    let job = ArrayJob {
        exe,
        workdir: cwd,
        out_dir: out_dir.clone(),
        command: slurm::sweep_command(&argv),
        tasks,
        options: slurm::split_options(&a.sbatch_opt)?,
    };
    let sweep_path = out_dir.join(SWEEP_SCRIPT);
    let merge_path = out_dir.join(MERGE_SCRIPT);
    write_atomic(&sweep_path, job.sweep_script()?.as_bytes())?;
    write_atomic(&merge_path, job.merge_script()?.as_bytes())?;
    if a.submit {
        let array = slurm::submit(&sweep_path, None)?;
        let merge = slurm::submit(&merge_path, Some(&array))?;
        if a.common.json {
            println!(
                "{}",
                serde_json::json!({"array_job": array, "merge_job": merge, "tasks": tasks,
                    "dir": out_dir.display().to_string()})
            );
        } else {
            println!(
                "sweep: submitted array job {array} ({tasks} tasks) and merge job {merge} \
                 (after {array} succeeds); results in {}",
                out_dir.display()
            );
        }
    } else if a.common.json {
        println!(
            "{}",
            serde_json::json!({"sweep_script": sweep_path.display().to_string(),
                "merge_script": merge_path.display().to_string(), "tasks": tasks,
                "submit": job.submit_commands()})
        );
    } else {
        println!(
            "sweep: wrote {} ({tasks} tasks) and {}; submit both with\n  {}",
            sweep_path.display(),
            merge_path.display(),
            job.submit_commands()
        );
    }
    Ok(())
}

/// Shard stores already in `shards` must be of this sweep and this split; `--overwrite`
/// removes those that are not (and, to start afresh, those that are).
fn check_existing(
    shards: &Path,
    manifest: &Manifest,
    tasks: usize,
    overwrite: bool,
) -> CliResult<()> {
    let entries = std::fs::read_dir(shards).map_err(|e| crate::Error::Io {
        path: shards.to_path_buf(),
        source: e,
    })?;
    let mut stale: Vec<(Shard, PathBuf, String)> = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some((s, ext)) = Shard::from_file_name(&name) else {
            continue;
        };
        if !matches!(ext, "json" | "jsonl") {
            continue;
        }
        let why = if s.count != tasks {
            Some(format!("a split into {}", s.count))
        } else if ext == "json" {
            let m = read_manifest(&entry.path())?;
            let d = m.differences(manifest);
            (!d.is_empty()).then(|| format!("another sweep ({})", d.join("; ")))
        } else {
            None
        };
        if overwrite || why.is_some() {
            stale.push((s, entry.path(), why.unwrap_or_else(|| "--overwrite".into())));
        }
    }
    if stale.is_empty() {
        return Ok(());
    }
    if overwrite {
        for (_, path, _) in &stale {
            std::fs::remove_file(path).map_err(|e| crate::Error::Io {
                path: path.clone(),
                source: e,
            })?;
        }
        return Ok(());
    }
    let names: Vec<String> = stale
        .iter()
        .map(|(s, _, why)| format!("{} ({why})", s.name()))
        .collect();
    Err(CliError::usage(format!(
        "{} holds shards of {}; discard them with --overwrite or choose another --out",
        shards.display(),
        names.join(", ")
    )))
}
