//! Slurm batch scripts for a sharded sweep: an array job of N tasks, each running the sweep's
//! own command with `--shard I/N`, and a merge job that waits for all of them.
//!
//! `DIR/sweep.sbatch` runs task `I` as
//!
//! ```text
//! rotorfault sweep CASE .. --shard ${SLURM_ARRAY_TASK_ID}/N --resume --threads ${SLURM_CPUS_PER_TASK:-1}
//! ```
//!
//! with N written into the script rather than read from `SLURM_ARRAY_TASK_COUNT`, so that a
//! task resubmitted alone (`sbatch --array=2 DIR/sweep.sbatch`, an array of one) is still
//! shard 2 of N. `--resume` makes a rerun of a finished task compute nothing. `DIR/merge.sbatch`
//! runs `rotorfault sweep-merge DIR`; it is submitted with `--dependency=afterok:JOB` (it starts
//! once every task has exited 0) and `--kill-on-invalid-dep=yes` (a failed task cancels it
//! instead of leaving it pending forever). Both scripts start in the folder `sweep --sbatch`
//! ran in (`--chdir`), so relative paths in the command mean what they meant there, and write
//! Slurm's output to `DIR/shards/slurm-%A_%a.out` (task) and `slurm-merge-%j.out` (merge).
//! Options from `--sbatch-opt` (`--partition=.. --time=..`) follow ours on `#SBATCH` lines;
//! a `--cpus-per-task` (or `-c`) there replaces our default of one CPU.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::{Error, Result};
use crate::sweep::shard::SHARD_DIR;

/// The array job's script, in the sweep's folder.
pub const SWEEP_SCRIPT: &str = "sweep.sbatch";
/// The merge job's script, in the sweep's folder.
pub const MERGE_SCRIPT: &str = "merge.sbatch";

/// What the two scripts are made of.
#[derive(Debug, Clone)]
pub struct ArrayJob {
    /// The `rotorfault` binary (absolute).
    pub exe: PathBuf,
    /// The folder the jobs start in (absolute): where `sweep --sbatch` ran.
    pub workdir: PathBuf,
    /// The sweep's folder, absolute.
    pub out_dir: PathBuf,
    /// The sweep command after the binary's name (`sweep CASE --param .. --out DIR`), without
    /// the flags the scripts set themselves ([`sweep_command`]).
    pub command: Vec<String>,
    /// Number of array tasks (shards), at least 1.
    pub tasks: usize,
    /// Extra `#SBATCH` options, one per entry ([`split_options`]).
    pub options: Vec<String>,
}

/// `s` quoted for a POSIX shell: as it is when it holds only safe characters, otherwise in
/// single quotes (a quote inside written `'\''`).
pub fn shell_quote(s: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%^".contains(c);
    if !s.is_empty() && s.chars().all(safe) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The options of `--sbatch-opt` values, split at white space; each must start with `-`.
pub fn split_options<S: AsRef<str>>(values: &[S]) -> Result<Vec<String>> {
    let mut out = Vec::new();
    for v in values {
        for o in v.as_ref().split_whitespace() {
            if !o.starts_with('-') {
                return Err(Error::input(format!(
                    "--sbatch-opt {}: `{o}` is not an sbatch option (write --name=value, e.g. \
                     \"--partition=short --time=2:00:00\")",
                    v.as_ref()
                )));
            }
            out.push(o.to_string());
        }
    }
    Ok(out)
}

/// The sweep command from the process's arguments (after the binary's name), without the
/// flags that the scripts replace: `--sbatch`, `--sbatch-opt`, `--submit`, `--shard`,
/// `--threads`, `--resume`, `--overwrite` and `--json` (which asked for the submission's
/// report in JSON), in either `--flag value` or `--flag=value` form.
pub fn sweep_command<S: AsRef<str>>(args: &[S]) -> Vec<String> {
    const WITH_VALUE: [&str; 4] = ["--sbatch", "--sbatch-opt", "--shard", "--threads"];
    const SWITCHES: [&str; 4] = ["--submit", "--resume", "--overwrite", "--json"];
    let mut out = Vec::new();
    let mut it = args.iter().map(AsRef::as_ref);
    while let Some(a) = it.next() {
        if WITH_VALUE.contains(&a) {
            it.next();
        } else if SWITCHES.contains(&a)
            || WITH_VALUE
                .iter()
                .any(|f| a.strip_prefix(f).is_some_and(|r| r.starts_with('=')))
        {
        } else {
            out.push(a.to_string());
        }
    }
    out
}

/// Paths on `#SBATCH` lines cannot be quoted: refuse those Slurm would misread.
fn check_directive_path(p: &Path) -> Result<String> {
    let s = p.display().to_string();
    if s.chars().any(|c| c.is_whitespace() || c == '%' || c == '"') {
        return Err(Error::input(format!(
            "{s}: a folder for Slurm scripts must not contain white space, `%` or `\"` (sbatch \
             reads it from an #SBATCH line); choose another --out"
        )));
    }
    Ok(s)
}

impl ArrayJob {
    fn header(&self, name: &str, output: &str) -> Result<String> {
        let mut h = String::from("#!/bin/bash\n");
        h.push_str(&format!("#SBATCH --job-name={name}\n"));
        let cpus_given = self
            .options
            .iter()
            .any(|o| o.starts_with("--cpus-per-task") || o.starts_with("-c"));
        if !cpus_given {
            h.push_str("#SBATCH --cpus-per-task=1\n");
        }
        h.push_str(&format!(
            "#SBATCH --chdir={}\n",
            check_directive_path(&self.workdir)?
        ));
        let out = check_directive_path(&self.out_dir.join(SHARD_DIR))?;
        h.push_str(&format!("#SBATCH --output={out}/{output}\n"));
        Ok(h)
    }

    fn options(&self) -> String {
        self.options
            .iter()
            .map(|o| format!("#SBATCH {o}\n"))
            .collect()
    }

    /// The text of `sweep.sbatch` (see the module docs).
    pub fn sweep_script(&self) -> Result<String> {
        let mut s = String::new();
        s.push_str(&self.header("rotorfault-sweep", "slurm-%A_%a.out")?);
        s.push_str(&format!("#SBATCH --array=0-{}\n", self.tasks - 1));
        s.push_str(&self.options());
        s.push_str(&format!(
            "# Written by `rotorfault sweep .. --sbatch {n}`: task I runs shard I of {n}.\n\
             # Resubmit a failed task alone with `sbatch --array=I {script}`; a finished task\n\
             # finds its points stored and computes nothing. Merge: {merge}.\n",
            n = self.tasks,
            script = shell_quote(&self.out_dir.join(SWEEP_SCRIPT).display().to_string()),
            merge = shell_quote(&self.out_dir.join(MERGE_SCRIPT).display().to_string()),
        ));
        s.push_str("set -eu\n");
        let cmd: Vec<String> = std::iter::once(self.exe.display().to_string())
            .chain(self.command.iter().cloned())
            .map(|a| shell_quote(&a))
            .collect();
        s.push_str(&format!(
            "exec {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --resume --threads \"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
            cmd.join(" "),
            self.tasks
        ));
        Ok(s)
    }

    /// The text of `merge.sbatch` (see the module docs).
    pub fn merge_script(&self) -> Result<String> {
        let mut s = String::new();
        s.push_str(&self.header("rotorfault-merge", "slurm-merge-%j.out")?);
        s.push_str("#SBATCH --kill-on-invalid-dep=yes\n");
        s.push_str(&self.options());
        s.push_str(
            "# Written by `rotorfault sweep .. --sbatch N`: merges the shards once all have run.\n",
        );
        s.push_str("set -eu\n");
        s.push_str(&format!(
            "exec {} sweep-merge {}\n",
            shell_quote(&self.exe.display().to_string()),
            shell_quote(&self.out_dir.display().to_string())
        ));
        Ok(s)
    }

    /// The shell commands that submit both jobs, the merge depending on the array.
    pub fn submit_commands(&self) -> String {
        let q = |name: &str| shell_quote(&self.out_dir.join(name).display().to_string());
        format!(
            "jid=$(sbatch --parsable {}) && sbatch --dependency=afterok:$jid {}",
            q(SWEEP_SCRIPT),
            q(MERGE_SCRIPT)
        )
    }
}

/// Submits `script` with `sbatch --parsable` (after `dependency`, a job id, if given) and
/// returns the job id. A missing `sbatch` or a refusal is a runtime error quoting sbatch.
pub fn submit(script: &Path, dependency: Option<&str>) -> Result<String> {
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable");
    if let Some(job) = dependency {
        cmd.arg(format!("--dependency=afterok:{job}"));
    }
    cmd.arg(script);
    let out = cmd.output().map_err(|e| Error::Io {
        path: PathBuf::from("sbatch"),
        source: std::io::Error::new(
            e.kind(),
            format!("cannot run sbatch ({e}); is this a Slurm login node?"),
        ),
    })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    // `--parsable` prints `JOBID` or `JOBID;CLUSTER`.
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if !out.status.success() || id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(Error::Io {
            path: script.to_path_buf(),
            source: std::io::Error::other(format!(
                "sbatch failed ({}): {}{}",
                out.status,
                stdout.trim(),
                String::from_utf8_lossy(&out.stderr).trim()
            )),
        });
    }
    Ok(id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_survives_the_shell() {
        assert_eq!(
            shell_quote("speed_rpm=1000:3000:16"),
            "speed_rpm=1000:3000:16"
        );
        assert_eq!(
            shell_quote("pedestal[0].support.kb1=[1,2]"),
            "'pedestal[0].support.kb1=[1,2]'"
        );
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    #[test]
    fn drops_the_flags_the_scripts_set() {
        let argv = [
            "sweep",
            "c.toml",
            "--param",
            "a=1:2:3",
            "--sbatch",
            "4",
            "--sbatch-opt",
            "--time=1:00",
            "--submit",
            "--threads=2",
            "--resume",
            "--out",
            "d",
        ];
        assert_eq!(
            sweep_command(&argv),
            ["sweep", "c.toml", "--param", "a=1:2:3", "--out", "d"]
        );
    }

    #[test]
    fn scripts_hold_the_shard_and_the_options() {
        let job = ArrayJob {
            exe: "/opt/bin/rotorfault".into(),
            workdir: "/home/u".into(),
            out_dir: "/scratch/u/map".into(),
            command: vec![
                "sweep".into(),
                "rig.toml".into(),
                "--out".into(),
                "map".into(),
            ],
            tasks: 8,
            options: split_options(&["--partition=short --time=2:00:00"]).unwrap(),
        };
        let s = job.sweep_script().unwrap();
        assert!(s.contains("#SBATCH --array=0-7\n"), "{s}");
        assert!(s.contains("#SBATCH --cpus-per-task=1\n"), "{s}");
        assert!(
            s.contains("#SBATCH --partition=short\n#SBATCH --time=2:00:00\n"),
            "{s}"
        );
        assert!(
            s.contains("--shard \"${SLURM_ARRAY_TASK_ID}/8\" --resume"),
            "{s}"
        );
        let m = job.merge_script().unwrap();
        assert!(
            m.contains("exec /opt/bin/rotorfault sweep-merge /scratch/u/map\n"),
            "{m}"
        );
        assert!(split_options(&["short"]).is_err());
    }
}
