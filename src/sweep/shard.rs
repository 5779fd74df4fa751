//! Shards: one sweep split into N parts that run apart (the tasks of a Slurm array job, on
//! different machines sharing one file system) and merge into exactly what one machine writes.
//!
//! # The partition
//!
//! Shard `I` of `N` (0-based, as Slurm's `SLURM_ARRAY_TASK_ID`) owns the points whose index
//! `k` satisfies `k mod N = I`: the partition is **interleaved**. Neighbouring points of a
//! sweep cost about the same (a chaotic band is slow, a P1 band fast, and both are contiguous
//! in the parameter), so dealing the points out like cards gives every shard a sample of every
//! band and the shards finish close together; contiguous blocks would give one shard the whole
//! chaotic band. It depends on nothing but `k` and `N`, so any machine computes the same
//! partition, and shard sizes differ by at most one point (`N` above the number of points
//! leaves the last shards empty, which is allowed).
//!
//! # Files
//!
//! Every shard has a store of its own under `DIR/shards/` ([`Shard::files`]):
//! `shard-I-of-N.json` (the sweep's manifest, identical for all shards) and `shard-I-of-N.jsonl`
//! (its point log), written as [`crate::sweep::store`] describes: the manifest atomically,
//! each log line with one `write` and a sync. No two shards write the same file, so they need
//! no lock, and a killed shard resumes from its own log.
//!
//! # Merging
//!
//! [`merge`] reads every shard's manifest and log without changing them, checks that the
//! manifests agree, that each point of the manifest is held by exactly one shard, with the
//! parameters the manifest gives it, and only then returns the outcome, sorted by point index:
//! the same [`SweepOutcome`] the engine returns for the unsharded sweep (results decoded from
//! their logged JSON in both cases), so the reports written from it are byte-identical. A
//! missing shard, an unfinished one, a point held twice or a foreign log is reported by shard
//! name and point ([`is_incomplete`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};
use crate::io::csv::format_f64;
use crate::sweep::engine::SweepOutcome;
use crate::sweep::engine::{decode_record, same_params, Done, FailedPoint, PointResult};
use crate::sweep::spec::{Point, SweepSpec};
use crate::sweep::store::{read_log, read_manifest, Manifest, StoreFiles};

/// The folder, inside the sweep's `--out`, that holds the shards' stores.
pub const SHARD_DIR: &str = "shards";

/// The start of the message of a merge that found the shards incomplete or inconsistent (an
/// [`Error::Io`] of kind `Other` on the sweep's folder; exit code 1).
pub const INCOMPLETE: &str = "cannot merge";

/// Most points named per shard in a merge error.
const NAMED_POINTS: usize = 8;

/// Shard `index` of `count` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Shard {
    /// 0-based, below `count`.
    pub index: usize,
    /// Number of shards, at least 1.
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`; an input error unless `index < count`.
    pub fn new(index: usize, count: usize) -> Result<Shard> {
        if count == 0 {
            return Err(Error::input("a sweep cannot be split into 0 shards"));
        }
        if index >= count {
            return Err(Error::input(format!(
                "shard {index} of {count} does not exist: shards are numbered 0 to {} (0-based, \
                 like SLURM_ARRAY_TASK_ID)",
                count - 1
            )));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/N` (`3/8`), or `auto`, which reads Slurm's array variables from the process
    /// environment ([`Shard::from_slurm`]).
    pub fn parse(text: &str) -> Result<Shard> {
        let t = text.trim();
        if t == "auto" {
            return Shard::from_slurm(|k| std::env::var(k).ok());
        }
        let bad = |why: &str| {
            Error::input(format!(
                "--shard {text}: {why} (expected I/N, 0-based like SLURM_ARRAY_TASK_ID, or auto)"
            ))
        };
        let (i, n) = t.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| bad(&format!("`{i}` is not a whole number")))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(&format!("`{n}` is not a whole number")))?;
        Shard::new(i, n).map_err(|e| bad(&e.to_string()))
    }

    /// The shard of a Slurm array task, from the variables Slurm sets in every task
    /// (`sbatch(1)`, "OUTPUT ENVIRONMENT VARIABLES"): `SLURM_ARRAY_TASK_ID` is the index and
    /// `SLURM_ARRAY_TASK_COUNT` the count. That holds only for an array `0-(N-1)` with step 1,
    /// so `SLURM_ARRAY_TASK_MIN` must be 0, `SLURM_ARRAY_TASK_MAX` must be `N-1` and
    /// `SLURM_ARRAY_TASK_STEP` 1 where they are set. A task resubmitted alone
    /// (`sbatch --array=2 ..`) sees an array `2-2` of one task, from which the count cannot be
    /// read: that is an input error asking for `--shard I/N` (the generated `sweep.sbatch`
    /// always passes `I/N`). `var` looks a variable up (the environment, or a test's map).
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Shard> {
        let read = |k: &str| -> Result<Option<usize>> {
            match var(k) {
                None => Ok(None),
                Some(v) => v.trim().parse().map(Some).map_err(|_| {
                    Error::input(format!("--shard auto: {k}={v} is not a whole number"))
                }),
            }
        };
        let (Some(id), Some(count)) = (
            read("SLURM_ARRAY_TASK_ID")?,
            read("SLURM_ARRAY_TASK_COUNT")?,
        ) else {
            return Err(Error::input(
                "--shard auto: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not both set \
                 (not inside a Slurm array task?); give the shard as --shard I/N",
            ));
        };
        let min = read("SLURM_ARRAY_TASK_MIN")?;
        let max = read("SLURM_ARRAY_TASK_MAX")?;
        let step = read("SLURM_ARRAY_TASK_STEP")?;
        let whole = min.unwrap_or(0) == 0
            && step.unwrap_or(1) == 1
            && max.is_none_or(|m| m + 1 == count)
            && id < count;
        if !whole {
            let show = |v: Option<usize>| v.map_or("unset".to_string(), |v| v.to_string());
            return Err(Error::input(format!(
                "--shard auto: this array is not 0-{} with step 1 (SLURM_ARRAY_TASK_ID={id}, \
                 _COUNT={count}, _MIN={}, _MAX={}, _STEP={}), so the shard count cannot be read \
                 from it (a task resubmitted alone?); give the shard as --shard {id}/N",
                count.saturating_sub(1),
                show(min),
                show(max),
                show(step)
            )));
        }
        Shard::new(id, count)
    }

    /// The shard that owns point `index` in a split into `self.count`: `index mod count`.
    pub fn owner(&self, index: usize) -> usize {
        index % self.count
    }

    /// True if point `index` belongs to this shard.
    pub fn owns(&self, index: usize) -> bool {
        self.owner(index) == self.index
    }

    /// `shard-I-of-N`, the shard's name in files and messages.
    pub fn name(&self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }

    /// The shard's store files, relative to the sweep's folder:
    /// `shards/shard-I-of-N.json` and `shards/shard-I-of-N.jsonl`.
    pub fn files(&self) -> StoreFiles {
        let base = Path::new(SHARD_DIR).join(self.name());
        StoreFiles {
            manifest: base.with_extension("json"),
            log: base.with_extension("jsonl"),
        }
    }

    /// The shard that a file name such as `shard-3-of-7.json` belongs to (with any extension),
    /// if it is one; only the form [`Shard::name`] writes is recognised.
    pub fn from_file_name(name: &str) -> Option<(Shard, &str)> {
        let (stem, ext) = name.split_once('.')?;
        let rest = stem.strip_prefix("shard-")?;
        let (i, n) = rest.split_once("-of-")?;
        let shard = Shard::new(i.parse().ok()?, n.parse().ok()?).ok()?;
        (shard.name() == stem).then_some((shard, ext))
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A merged sweep: its manifest, the spec rebuilt from the manifest's `params`, the outcome
/// and the shards it was read from.
#[derive(Debug)]
pub struct Merged<T> {
    pub manifest: Manifest,
    pub spec: SweepSpec,
    pub outcome: SweepOutcome<T>,
    pub shards: Vec<Shard>,
}

/// True if `e` is a merge's report of incomplete or inconsistent shards (exit code 1).
pub fn is_incomplete(e: &Error) -> bool {
    matches!(e, Error::Io { source, .. } if source.kind() == std::io::ErrorKind::Other
        && source.to_string().starts_with(INCOMPLETE))
}

fn incomplete(dir: &Path, problems: &[String]) -> Error {
    Error::Io {
        path: dir.to_path_buf(),
        source: std::io::Error::other(format!(
            "{INCOMPLETE}: {}; nothing was written",
            problems.join("; ")
        )),
    }
}

/// One shard's store as found on disk.
struct Found {
    shard: Shard,
    manifest: Manifest,
    log: PathBuf,
}

/// Reads and checks every shard of the sweep in `dir` (see the module docs). Nothing is
/// written. Errors: an unreadable folder or file ([`Error::Io`]), a damaged log line or a
/// manifest that is not one ([`Error::Input`]), and the report of missing, unfinished,
/// duplicated or inconsistent shards ([`is_incomplete`]), which names each shard and point.
pub fn merge<T: DeserializeOwned>(dir: &Path) -> Result<Merged<T>> {
    let found = find_shards(dir)?;
    let first = &found[0];
    let mut problems = Vec::new();
    for f in &found[1..] {
        let d = first.manifest.differences(&f.manifest);
        if !d.is_empty() {
            problems.push(format!(
                "{} was started for another sweep than {} ({}); run it again with --overwrite",
                f.shard.name(),
                first.shard.name(),
                d.join("; ")
            ));
        }
    }
    if !problems.is_empty() {
        return Err(incomplete(dir, &problems));
    }
    let manifest = first.manifest.clone();
    let spec = SweepSpec::parse(&manifest.params).map_err(|e| {
        Error::input(format!(
            "{}: the manifest's params do not parse: {e}",
            dir.display()
        ))
    })?;
    let points = spec.points();
    if points.len() != manifest.points {
        return Err(Error::input(format!(
            "{}: the manifest has {} points, its params span {}",
            dir.display(),
            manifest.points,
            points.len()
        )));
    }

    // Who holds each point (a shard's last line for a point wins, as in the engine).
    let mut held: Vec<Vec<(Shard, Done<T>)>> = (0..points.len()).map(|_| Vec::new()).collect();
    for f in &found {
        let (records, _, _) = read_log(&f.log)?;
        let mut last: BTreeMap<usize, &crate::sweep::store::Record> = BTreeMap::new();
        for r in &records {
            last.insert(r.index, r);
        }
        for (&index, r) in &last {
            let name = f.shard.name();
            let Some(p) = points.get(index) else {
                problems.push(format!(
                    "{name} holds point {index}, but the sweep has {} points",
                    points.len()
                ));
                continue;
            };
            if !f.shard.owns(index) {
                problems.push(format!(
                    "{name} holds point {} (a copied or renamed log?), which belongs to \
                     shard-{}-of-{}",
                    describe(p),
                    f.shard.owner(index),
                    f.shard.count
                ));
                continue;
            }
            if !same_params(&p.params, &r.params) {
                problems.push(format!(
                    "{name} holds point {index} with parameters {:?}, the manifest gives {:?}",
                    r.params, p.params
                ));
                continue;
            }
            match decode_record::<T>(r) {
                Some(d) => held[index].push((f.shard, d)),
                None => problems.push(format!(
                    "{name}: the result of point {} does not read back (written by another \
                     version?)",
                    describe(p)
                )),
            }
        }
    }
    problems.extend(duplicates(&points, &held));
    problems.extend(missing(&points, &found, &held));
    if !problems.is_empty() {
        return Err(incomplete(dir, &problems));
    }

    let mut outcome = SweepOutcome {
        points: Vec::new(),
        failed: Vec::new(),
        resumed: points.len(),
    };
    for (p, mut h) in points.into_iter().zip(held) {
        match h.pop().expect("every point is held once").1 {
            Done::Ok(value) => outcome.points.push(PointResult { point: p, value }),
            Done::Failed(error) => outcome.failed.push(FailedPoint { point: p, error }),
        }
    }
    Ok(Merged {
        manifest,
        spec,
        outcome,
        shards: found.iter().map(|f| f.shard).collect(),
    })
}

/// The shards' stores under `dir/shards`, sorted by (count, index); at least one.
fn find_shards(dir: &Path) -> Result<Vec<Found>> {
    let sdir = dir.join(SHARD_DIR);
    let entries = std::fs::read_dir(&sdir).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            Error::input(format!(
                "{}: no shards here ({SHARD_DIR}/ is missing); run `rotorfault sweep .. --shard \
                 I/N --out {}` first (or `--sbatch N`)",
                dir.display(),
                dir.display()
            ))
        } else {
            Error::Io {
                path: sdir.clone(),
                source: e,
            }
        }
    })?;
    let mut manifests = BTreeMap::new();
    let mut logs = BTreeMap::new();
    for entry in entries {
        let entry = entry.map_err(|e| Error::Io {
            path: sdir.clone(),
            source: e,
        })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        match Shard::from_file_name(&name) {
            Some((s, "json")) => {
                manifests.insert(s, entry.path());
            }
            Some((s, "jsonl")) => {
                logs.insert(s, entry.path());
            }
            _ => {}
        }
    }
    if let Some(s) = logs.keys().find(|s| !manifests.contains_key(s)) {
        return Err(incomplete(
            dir,
            &[format!(
                "{} has a log but no manifest, so its points cannot be checked; run it again \
                 with --overwrite",
                s.name()
            )],
        ));
    }
    if manifests.is_empty() {
        return Err(Error::input(format!(
            "{}: no shard stores in {SHARD_DIR}/; run `rotorfault sweep .. --shard I/N` first",
            dir.display()
        )));
    }
    let mut found: Vec<Found> = Vec::new();
    for (shard, path) in manifests {
        found.push(Found {
            shard,
            manifest: read_manifest(&path)?,
            log: path.with_extension("jsonl"),
        });
    }
    found.sort_by_key(|f| (f.shard.count, f.shard.index));
    Ok(found)
}

/// `5 (speed_rpm=1200)`: a point's index and parameters.
fn describe(p: &Point) -> String {
    let params: Vec<String> = p
        .params
        .iter()
        .map(|(k, v)| format!("{k}={}", format_f64(*v)))
        .collect();
    format!("{} ({})", p.index, params.join(", "))
}

/// `5 (..), 11 (..) and 3 more`.
fn list_points<'a>(points: impl Iterator<Item = &'a Point>) -> String {
    let all: Vec<&Point> = points.collect();
    let mut s: Vec<String> = all.iter().take(NAMED_POINTS).map(|p| describe(p)).collect();
    if all.len() > NAMED_POINTS {
        s.push(format!("and {} more", all.len() - NAMED_POINTS));
    }
    s.join(", ")
}

/// Points held by more than one shard, grouped by the shards that hold them.
fn duplicates<T>(points: &[Point], held: &[Vec<(Shard, Done<T>)>]) -> Vec<String> {
    let mut groups: BTreeMap<Vec<Shard>, Vec<&Point>> = BTreeMap::new();
    for (p, h) in points.iter().zip(held) {
        if h.len() > 1 {
            groups
                .entry(h.iter().map(|(s, _)| *s).collect())
                .or_default()
                .push(p);
        }
    }
    groups
        .into_iter()
        .map(|(shards, pts)| {
            let names: Vec<String> = shards.iter().map(Shard::name).collect();
            format!(
                "duplicated: {} {} hold point(s) {} (shards of different splits in one \
                 folder? remove the stale ones)",
                names.join(" and "),
                if names.len() == 2 { "both" } else { "all" },
                list_points(pts.into_iter())
            )
        })
        .collect()
}

/// Points no shard holds, grouped by the shard(s) that should hold them: one per split count
/// present. A shard without files is named as missing, one with files as unfinished.
fn missing<T>(points: &[Point], found: &[Found], held: &[Vec<(Shard, Done<T>)>]) -> Vec<String> {
    let mut counts: Vec<usize> = found.iter().map(|f| f.shard.count).collect();
    counts.dedup();
    let present = |s: &Shard| found.iter().any(|f| f.shard == *s);
    let mut groups: BTreeMap<Vec<Shard>, Vec<&Point>> = BTreeMap::new();
    for (p, h) in points.iter().zip(held) {
        if h.is_empty() {
            let owners = counts
                .iter()
                .map(|&n| Shard {
                    index: p.index % n,
                    count: n,
                })
                .collect();
            groups.entry(owners).or_default().push(p);
        }
    }
    groups
        .into_iter()
        .map(|(owners, pts)| {
            let names: Vec<String> = owners
                .iter()
                .map(|s| {
                    if present(s) {
                        format!("{} (unfinished: resume it)", s.name())
                    } else {
                        format!("{} (missing: never started)", s.name())
                    }
                })
                .collect();
            format!(
                "{} of {}: point(s) {}",
                pts.len(),
                names.join(" or "),
                list_points(pts.into_iter())
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_partition_covers_every_point_once() {
        for n in 1..9 {
            let mut seen = vec![0; 23];
            for i in 0..n {
                let s = Shard::new(i, n).unwrap();
                for (k, c) in seen.iter_mut().enumerate() {
                    if s.owns(k) {
                        *c += 1;
                    }
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "N = {n}: {seen:?}");
        }
        let s = Shard::new(2, 7).unwrap();
        let own: Vec<usize> = (0..23).filter(|&k| s.owns(k)).collect();
        assert_eq!(own, [2, 9, 16]);
    }

    #[test]
    fn parses_i_of_n_and_names() {
        assert_eq!(Shard::parse("3/8").unwrap(), Shard { index: 3, count: 8 });
        for bad in ["8/8", "3", "a/4", "1/0", "-1/4"] {
            assert!(Shard::parse(bad).unwrap_err().is_input(), "{bad}");
        }
        let s = Shard::new(3, 12).unwrap();
        assert_eq!(s.name(), "shard-3-of-12");
        assert_eq!(
            Shard::from_file_name("shard-3-of-12.jsonl"),
            Some((s, "jsonl"))
        );
        for other in ["shard-03-of-12.json", "shard-12-of-12.json", "points.jsonl"] {
            assert_eq!(Shard::from_file_name(other), None, "{other}");
        }
    }

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn reads_slurm_array_variables() {
        // What Slurm 22.05 sets in task 2 of `--array=0-3` (seen in a real job, see
        // docs/cluster.md).
        let full = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
            ("SLURM_ARRAY_TASK_STEP", "1"),
        ];
        assert_eq!(
            Shard::from_slurm(env(&full)).unwrap(),
            Shard { index: 2, count: 4 }
        );
        // The same task resubmitted alone (`--array=2`): an array 2-2 of one task.
        let alone = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
            ("SLURM_ARRAY_TASK_MAX", "2"),
            ("SLURM_ARRAY_TASK_STEP", "1"),
        ];
        let e = Shard::from_slurm(env(&alone)).unwrap_err().to_string();
        assert!(e.contains("--shard 2/N"), "{e}");
        // An array 1-4 is not 0-based.
        let shifted = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
        ];
        assert!(Shard::from_slurm(env(&shifted)).is_err());
        let e = Shard::from_slurm(env(&[])).unwrap_err().to_string();
        assert!(e.contains("SLURM_ARRAY_TASK_ID"), "{e}");
    }
}
