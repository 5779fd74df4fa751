//! Sharded sweeps through the binary: every split (N = 1, 2, 3, 7, the last with more shards
//! than points) merged by `sweep-merge` gives the unsharded sweep's points.json, CSV and
//! figures byte for byte; missing, unfinished, duplicated and foreign shards are named; a
//! killed shard resumes; `--shard auto` reads Slurm's variables; the `--sbatch` scripts run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rotorfault"))
}

fn seed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ma2013.toml")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-shard-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A short sweep of 5 points (about 0.3 s each here).
fn sweep_args(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = [
        "sweep",
        &seed().display().to_string(),
        "--param",
        "speed_rpm=1000:3000:5",
        "--revs",
        "40",
        "--transient",
        "40",
        "--samples-per-rev",
        "64",
        "--no-lyapunov",
        "--no-floquet",
        "--initial",
        "linear",
        "--threads",
        "1",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.push("--out".into());
    v.push(out.display().to_string());
    v
}

fn run(cmd: &mut Command) -> Output {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{:?}: {}",
        cmd,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn shard(out: &Path, s: &str) -> Output {
    run(bin().args(sweep_args(out)).args(["--shard", s]))
}

fn merge(dir: &Path) -> Output {
    bin().arg("sweep-merge").arg(dir).output().unwrap()
}

/// The unsharded sweep, run once for all tests.
fn whole() -> &'static Path {
    static WHOLE: OnceLock<PathBuf> = OnceLock::new();
    WHOLE.get_or_init(|| {
        let d = tmp("whole");
        run(bin().args(sweep_args(&d)));
        d
    })
}

/// The result files that must be byte-identical (index.html and summary.json hold times).
fn result_files() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(whole())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n == "points.json" || n.ends_with(".csv") || n.ends_with(".png") || n.ends_with(".svg")
        })
        .collect();
    v.sort();
    assert!(v.len() >= 4, "{v:?}"); // points.json, points.csv, 2 figures × 2 formats
    v
}

fn assert_same_results(dir: &Path) {
    for f in result_files() {
        assert!(
            std::fs::read(whole().join(&f)).unwrap() == std::fs::read(dir.join(&f)).unwrap(),
            "{f} of {} differs from the unsharded sweep's",
            dir.display()
        );
    }
}

#[test]
fn every_split_merges_to_the_unsharded_files() {
    for n in [1, 2, 3, 7] {
        let dir = tmp(&format!("split{n}"));
        for i in 0..n {
            shard(&dir, &format!("{i}/{n}"));
        }
        // Shards leave the folder's result files alone.
        assert!(!dir.join("points.json").exists());
        let out = merge(&dir);
        assert!(
            out.status.success(),
            "N = {n}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_same_results(&dir);
        // Shards 5 and 6 of 7 own no point: their logs are empty.
        if n == 7 {
            assert_eq!(
                std::fs::read(dir.join("shards/shard-6-of-7.jsonl")).unwrap(),
                b""
            );
        }
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A failed merge exits 1 and writes nothing into the folder.
fn assert_refused(dir: &Path, fragments: &[&str]) {
    let list = || {
        let mut v: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        v.sort();
        v
    };
    let before = list();
    let out = merge(dir);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    for f in fragments {
        assert!(err.contains(f), "`{f}` not in: {err}");
    }
    assert_eq!(
        before,
        list(),
        "a refused merge wrote into {}",
        dir.display()
    );
}

#[test]
fn missing_duplicated_and_foreign_shards_are_named() {
    let dir = tmp("bad");
    for i in [0, 2] {
        shard(&dir, &format!("{i}/3"));
    }
    // Shard 1 of 3 (points 1 and 4) never ran.
    assert_refused(
        &dir,
        &[
            "shard-1-of-3 (missing",
            "1 (speed_rpm=1500)",
            "4 (speed_rpm=3000)",
            "nothing was written",
        ],
    );
    // It ran but was cut after its first point.
    shard(&dir, "1/3");
    let log = dir.join("shards/shard-1-of-3.jsonl");
    let text = std::fs::read_to_string(&log).unwrap();
    let first = text.lines().next().unwrap().to_string();
    std::fs::write(&log, format!("{first}\n")).unwrap();
    assert_refused(&dir, &["shard-1-of-3 (unfinished"]);
    // Finished again by a resume; then a stale shard of another split duplicates points.
    run(bin()
        .args(sweep_args(&dir))
        .args(["--shard", "1/3", "--resume"]));
    shard(&dir, "1/2");
    assert_refused(
        &dir,
        &[
            "duplicated: shard-1-of-2 and shard-1-of-3",
            "3 (speed_rpm=2500)",
        ],
    );
    for ext in ["json", "jsonl"] {
        std::fs::remove_file(dir.join(format!("shards/shard-1-of-2.{ext}"))).unwrap();
    }
    // A log line copied into another shard's log.
    let log0 = dir.join("shards/shard-0-of-3.jsonl");
    let line = std::fs::read_to_string(&log).unwrap();
    let mut text0 = std::fs::read_to_string(&log0).unwrap();
    text0.push_str(line.lines().next().unwrap());
    text0.push('\n');
    std::fs::write(&log0, text0).unwrap();
    assert_refused(
        &dir,
        &[
            "shard-0-of-3 holds point 1 (speed_rpm=1500)",
            "belongs to shard-1-of-3",
        ],
    );
}

#[test]
fn a_killed_shard_resumes_to_the_same_result() {
    let dir = tmp("killed");
    let log = dir.join("shards/shard-0-of-2.jsonl");
    let mut child = bin()
        .args(sweep_args(&dir))
        .args(["--shard", "0/2"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    let lines = |p: &Path| {
        std::fs::read_to_string(p)
            .map(|s| s.lines().count())
            .unwrap_or(0)
    };
    while lines(&log) < 1 && t.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL: no clean-up
    child.wait().unwrap();
    let before = std::fs::read_to_string(&log).unwrap();
    let kept = before.lines().count();
    assert!(
        (1..3).contains(&kept),
        "the kill should land mid-shard (3 points): {kept} lines"
    );
    let out = run(bin()
        .args(sweep_args(&dir))
        .args(["--shard", "0/2", "--resume", "--json"]));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["points"], 3, "{summary}");
    assert_eq!(summary["resumed"], kept, "{summary}");
    // The lines logged before the kill are kept, not recomputed.
    assert!(std::fs::read_to_string(&log).unwrap().starts_with(&before));
    shard(&dir, "1/2");
    assert!(merge(&dir).status.success());
    assert_same_results(&dir);
}

#[test]
fn shard_auto_reads_the_slurm_array_variables() {
    let dir = tmp("auto");
    for i in 0..2 {
        run(bin()
            .args(sweep_args(&dir))
            .args(["--shard", "auto"])
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .env("SLURM_ARRAY_TASK_MIN", "0")
            .env("SLURM_ARRAY_TASK_MAX", "1")
            .env("SLURM_ARRAY_TASK_STEP", "1"));
    }
    assert!(merge(&dir).status.success());
    assert_same_results(&dir);
    // A task resubmitted alone (`--array=1`) cannot tell the count.
    let out = bin()
        .args(sweep_args(&dir))
        .args(["--shard", "auto", "--resume"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "1")
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .env("SLURM_ARRAY_TASK_MAX", "1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--shard 1/N"), "{}", stderr(&out));
}

#[test]
fn sbatch_scripts_run_the_shards_and_the_merge() {
    let dir = tmp("sbatch");
    let out = run(bin().args(sweep_args(&dir)).args([
        "--sbatch",
        "2",
        "--sbatch-opt",
        "--time=5:00 --partition=short",
    ]));
    let msg = String::from_utf8_lossy(&out.stdout);
    assert!(msg.contains("sbatch --dependency=afterok:$jid"), "{msg}");
    let script = std::fs::read_to_string(dir.join("sweep.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-1\n",
        "#SBATCH --cpus-per-task=1\n",
        "#SBATCH --time=5:00\n#SBATCH --partition=short\n",
        "--shard \"${SLURM_ARRAY_TASK_ID}/2\" --resume",
    ] {
        assert!(script.contains(line), "`{line}` not in:\n{script}");
    }
    let merge_script = std::fs::read_to_string(dir.join("merge.sbatch")).unwrap();
    assert!(
        merge_script.contains("--kill-on-invalid-dep=yes"),
        "{merge_script}"
    );
    // Run them as Slurm would (the #SBATCH lines are comments to bash), from the same folder.
    let task = |i: usize| {
        run(Command::new("bash")
            .arg(dir.join("sweep.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_CPUS_PER_TASK", "1"))
    };
    task(0);
    task(1);
    run(Command::new("bash").arg(dir.join("merge.sbatch")));
    assert_same_results(&dir);
    // A finished task run again computes nothing and leaves its log alone.
    let log = std::fs::read(dir.join("shards/shard-1-of-2.jsonl")).unwrap();
    let again = task(1);
    let msg = String::from_utf8_lossy(&again.stdout);
    assert!(msg.contains("2 points (0 failed, 2 resumed)"), "{msg}");
    assert_eq!(
        std::fs::read(dir.join("shards/shard-1-of-2.jsonl")).unwrap(),
        log
    );
}

#[test]
fn a_sharded_2d_map_merges_to_the_same_verdict_map() {
    let args = |out: &Path| {
        let mut v = sweep_args(out);
        v[3] = "speed_rpm=1000:3000:3".into();
        v.splice(
            4..4,
            [
                "--param".to_string(),
                "pedestal[0].support.kb1=[2e4,2e3]".into(),
            ],
        );
        v
    };
    let (one, split) = (tmp("map-one"), tmp("map-split"));
    run(bin().args(args(&one)));
    for i in 0..4 {
        run(bin()
            .args(args(&split))
            .args(["--shard", &format!("{i}/4")]));
    }
    assert!(merge(&split).status.success());
    for f in [
        "points.json",
        "points.csv",
        "verdict_map.png",
        "verdict_map.svg",
    ] {
        assert!(
            std::fs::read(one.join(f)).unwrap() == std::fs::read(split.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// The library path without the binary: shards run by `run_sweep` with `SweepOptions::shard`,
/// merged by `sweep::merge`, give the engine's unsharded outcome, failed points included.
#[test]
fn library_shards_merge_to_the_engine_outcome_with_failed_points() {
    use rotorfault::sweep::report::points_json;
    use rotorfault::sweep::{
        merge, run_sweep, Manifest, OpenMode, Point, Shard, Store, SweepOptions, SweepSpec,
    };

    #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
    struct R {
        y: f64,
        label: String,
    }
    fn f(p: &Point) -> rotorfault::Result<R> {
        let a = p.get("a").unwrap();
        if p.index == 4 {
            return Err(rotorfault::Error::numerical(format!("no orbit at a = {a}")));
        }
        Ok(R {
            y: a.sin() / 3.0 * p.get("b").unwrap(),
            label: format!("P{}", p.index % 3 + 1),
        })
    }
    let spec = SweepSpec::parse(&["a=0.1:3.3:11", "b=[1,2]"]).unwrap();
    let points = spec.points();
    let m = Manifest::new("x.toml", "case text", &spec, serde_json::json!({"revs": 1}));
    let mut store = Store::open(&tmp("lib-whole"), &m, OpenMode::New).unwrap();
    let whole = run_sweep(&points, &mut store, &SweepOptions::default(), f).unwrap();
    assert_eq!(whole.failed.len(), 1);
    for n in [1, 4, 30] {
        let dir = tmp(&format!("lib-{n}"));
        for i in 0..n {
            let s = Shard::new(i, n).unwrap();
            let mut st = Store::open_files(&dir, &s.files(), &m, OpenMode::New).unwrap();
            let opts = SweepOptions {
                shard: Some(s),
                ..Default::default()
            };
            let o = run_sweep(&points, &mut st, &opts, f).unwrap();
            let idx = o.points.iter().map(|p| p.point.index);
            assert!(idx
                .chain(o.failed.iter().map(|p| p.point.index))
                .all(|k| s.owns(k)));
        }
        let merged = merge::<R>(&dir).unwrap();
        assert_eq!(
            points_json(&merged.outcome, &[]).unwrap(),
            points_json(&whole, &[]).unwrap(),
            "N = {n}"
        );
    }
}
