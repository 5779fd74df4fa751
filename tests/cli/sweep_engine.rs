//! The sweep engine with its store and reports: determinism over thread counts, resume after
//! a kill (truncated log, lost lines, cancellation), manifest checks, failing points.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

use rotorfault::sweep::json::parse_exact;
use rotorfault::sweep::report::{points_json, results_table, write_points_json, Col};
use rotorfault::sweep::{
    is_cancelled, run_sweep, Manifest, OpenMode, Point, Store, SweepOptions, SweepOutcome,
    SweepSpec, MANIFEST_FILE, POINTS_LOG,
};
use rotorfault::{Error, Result};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct R {
    verdict: String,
    period: Option<u32>,
    value: f64,
    lyapunov: Option<f64>,
    poincare: Vec<[f64; 2]>,
}

const CASE: &str = "[[disc]]\nnode = 3\nmass = 2.4\n";
const FLAGS: [&str; 2] = ["b=[-1,0.5,2]", "a=0.1:3.3:17"];

fn spec() -> SweepSpec {
    SweepSpec::parse(&FLAGS).unwrap()
}

fn manifest(spec: &SweepSpec) -> Manifest {
    Manifest::new(
        "rig.toml",
        CASE,
        spec,
        serde_json::json!({"node": 26, "method": "exact"}),
    )
}

/// The per-point work: numbers with long decimal expansions, one error, one panic.
fn compute(p: &Point) -> Result<R> {
    let a = p.get("a").unwrap();
    let b = p.get("b").unwrap();
    if p.grid == [1, 5] {
        return Err(Error::numerical(format!("event not located at a = {a}")));
    }
    if p.grid == [2, 11] {
        panic!("index out of bounds at a = {a}");
    }
    let value = a.sin() * b.exp() / 3.0;
    Ok(R {
        verdict: if value > 0.0 { "P1" } else { "chaotic" }.into(),
        period: (value > 0.0).then_some(1 + p.index as u32 % 3),
        value,
        lyapunov: (value < 0.0).then(|| value.ln_1p().abs() * 1e-7),
        poincare: (0..3)
            .map(|k| [(a * k as f64).cos() * 1e-5, (b / 7.0).powi(k) / 3.0])
            .collect(),
    })
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn run<F>(
    threads: usize,
    dir: &Path,
    mode: OpenMode,
    opts: &SweepOptions,
    f: F,
) -> Result<SweepOutcome<R>>
where
    F: Fn(&Point) -> Result<R> + Sync,
{
    let s = spec();
    let f = &f;
    pool(threads).install(|| {
        let mut store = Store::open(dir, &manifest(&s), mode)?;
        run_sweep(&s.points(), &mut store, opts, f)
    })
}

fn quiet() -> SweepOptions {
    SweepOptions {
        quiet: true,
        ..Default::default()
    }
}

fn cols() -> Vec<Col<'static, R>> {
    vec![
        Col::str("verdict", |r: &R| r.verdict.clone()),
        Col::f64("value", |r: &R| r.value),
        Col::opt("period", |r: &R| {
            r.period
                .map(f64::from)
                .ok_or_else(|| "not periodic".to_string())
        }),
    ]
}

/// Both result files as text.
fn files(o: &SweepOutcome<R>) -> (String, String) {
    (
        points_json(o, &[]).unwrap(),
        results_table(o, &cols()).to_csv_string().unwrap(),
    )
}

/// An uninterrupted one-thread run in its own folder (`tag` keeps parallel tests apart).
fn reference(tag: &str) -> (SweepOutcome<R>, (String, String)) {
    let d = tmp(&format!("reference-{tag}"));
    let o = run(1, &d, OpenMode::New, &quiet(), compute).unwrap();
    let f = files(&o);
    (o, f)
}

fn log_lines(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join(POINTS_LOG))
        .unwrap()
        .lines()
        .map(String::from)
        .collect()
}

#[test]
fn one_and_two_threads_give_identical_files() {
    let (o1, f1) = reference("r1");
    let d2 = tmp("two-threads");
    let o2 = run(2, &d2, OpenMode::New, &quiet(), compute).unwrap();
    assert_eq!(o1, o2);
    assert_eq!(f1, files(&o2));
    // And through the atomic writer.
    write_points_json(&d2.join("points.json"), &o2).unwrap();
    assert_eq!(
        std::fs::read_to_string(d2.join("points.json")).unwrap(),
        f1.0
    );

    // Sorted by index, failures recorded, the rest finished.
    assert_eq!(o2.points.len() + o2.failed.len(), 51);
    assert_eq!(o2.failed.len(), 2);
    assert!(o2
        .points
        .windows(2)
        .all(|w| w[0].point.index < w[1].point.index));
    assert!(o2.failed[0]
        .error
        .contains("numerical failure: event not located"));
    assert!(o2.failed[1]
        .error
        .starts_with("panicked: index out of bounds"));
    assert_eq!(o2.resumed, 0);
    // Every line of the log is a complete record.
    assert_eq!(log_lines(&d2).len(), 51);
}

#[test]
fn points_json_has_the_interface_shape() {
    let (o, (json, csv)) = reference("r2");
    let v = parse_exact(&json).unwrap();
    let p0 = &v["points"][0];
    assert_eq!(p0["params"]["b"], -1.0);
    assert_eq!(p0["params"]["a"], 0.1);
    assert_eq!(p0["value"].as_f64().unwrap(), o.points[0].value.value);
    assert_eq!(v["failed"][0]["params"]["a"], o.failed[0].point.params[1].1);
    assert!(v["failed"][1]["error"]
        .as_str()
        .unwrap()
        .contains("panicked"));
    assert_eq!(v.as_object().unwrap().len(), 2, "no wall_s in the file");
    // Params in the order given (b, then a), the result's fields in declaration order.
    let first = json.lines().take(12).collect::<Vec<_>>().join("\n");
    let (ib, ia) = (first.find("\"b\"").unwrap(), first.find("\"a\"").unwrap());
    assert!(ib < ia, "{first}");
    assert!(first.find("\"verdict\"").unwrap() < first.find("\"poincare\"").unwrap());
    // Extra keys (wall_s for sweep --json) come last.
    let with = points_json(&o, &[("wall_s", serde_json::json!(1.5))]).unwrap();
    assert!(with
        .trim_end()
        .trim_end_matches('}')
        .trim_end()
        .ends_with("\"wall_s\": 1.5"));
    // CSV: params, caller columns, error; one row per point in index order.
    let mut rows = csv.lines();
    assert_eq!(
        rows.next().unwrap(),
        "b,a,verdict,value,period,error,status,missing"
    );
    assert_eq!(rows.clone().count(), 51);
    // A failed point: every caller column empty (never NaN), the error, status `failed`.
    let failed_row = rows.clone().nth(o.failed[0].point.index).unwrap();
    assert!(
        failed_row.contains(",,,,numerical failure") && failed_row.ends_with(",failed,"),
        "{failed_row}"
    );
    assert!(!csv.contains("NaN"), "{csv}");
    // A point without a period: an empty cell, the reason in `missing`, status `ok`.
    let k = o
        .points
        .iter()
        .find(|p| p.value.period.is_none())
        .expect("a point without a period")
        .point
        .index;
    let row = rows.nth(k).unwrap();
    assert!(row.ends_with(",,ok,period: not periodic"), "{row}");
}

#[test]
fn resume_after_a_kill_matches_an_uninterrupted_run() {
    let (reference, ref_files) = reference("r3");
    let d = tmp("resume");
    run(2, &d, OpenMode::New, &quiet(), compute).unwrap();
    // Simulate a kill: keep 20 lines, lose two of them, and cut the 21st mid-line.
    let lines = log_lines(&d);
    let mut text = String::new();
    for (n, l) in lines.iter().take(20).enumerate() {
        if n != 4 && n != 8 {
            text.push_str(l);
            text.push('\n');
        }
    }
    text.push_str(&lines[20][..lines[20].len() / 2]);
    std::fs::write(d.join(POINTS_LOG), &text).unwrap();

    let calls = AtomicUsize::new(0);
    let counted = |p: &Point| {
        calls.fetch_add(1, Ordering::SeqCst);
        compute(p)
    };
    let s = spec();
    let counted = &counted;
    let (o, dropped) = pool(2).install(|| {
        let mut store = Store::open(&d, &manifest(&s), OpenMode::Resume).unwrap();
        assert_eq!(store.loaded().len(), 18);
        let dropped = store.dropped_tail();
        (
            run_sweep(&s.points(), &mut store, &quiet(), counted).unwrap(),
            dropped,
        )
    });
    assert!(dropped);
    assert_eq!(o.resumed, 18);
    assert_eq!(calls.load(Ordering::SeqCst), 51 - 18);
    assert_eq!(
        (&o.points, &o.failed),
        (&reference.points, &reference.failed)
    );
    assert_eq!(files(&o), ref_files);
    // The half line was cut: the log is whole lines again, one per point.
    let lines = log_lines(&d);
    assert_eq!(lines.len(), 51);
    for l in &lines {
        parse_exact(l).unwrap();
    }
    // Resuming a finished sweep computes nothing.
    let o = run(1, &d, OpenMode::Resume, &quiet(), |_| {
        panic!("nothing to do")
    })
    .unwrap();
    assert_eq!(o.resumed, 51);
    assert_eq!(files(&o), ref_files);
}

#[test]
fn cancelled_sweep_resumes_to_the_same_result() {
    let (_, ref_files) = reference("r4");
    let d = tmp("cancel");
    let cancel = Arc::new(AtomicBool::new(false));
    let opts = SweepOptions {
        quiet: true,
        cancel: Some(cancel.clone()),
        ..Default::default()
    };
    let worker = {
        let d = d.clone();
        std::thread::spawn(move || {
            run(2, &d, OpenMode::New, &opts, |p| {
                std::thread::sleep(Duration::from_millis(20));
                compute(p)
            })
        })
    };
    // Stop it once a few points are on disk.
    let start = std::time::Instant::now();
    while std::fs::read_to_string(d.join(POINTS_LOG)).map_or(0, |t| t.lines().count()) < 5 {
        assert!(start.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(2));
    }
    cancel.store(true, Ordering::SeqCst);
    let err = worker.join().unwrap().unwrap_err();
    assert!(is_cancelled(&err), "{err}");
    assert!(err.to_string().contains("sweep cancelled"), "{err}");
    let stored = log_lines(&d).len();
    assert!((5..51).contains(&stored), "{stored} points stored");

    let o = run(2, &d, OpenMode::Resume, &quiet(), compute).unwrap();
    assert_eq!(o.resumed, stored);
    assert_eq!(files(&o), ref_files);
}

#[test]
fn a_mismatched_manifest_is_refused() {
    let d = tmp("mismatch");
    run(1, &d, OpenMode::New, &quiet(), compute).unwrap();
    let open = |m: &Manifest, mode| Store::open(&d, m, mode).unwrap_err().to_string();

    let other = SweepSpec::parse(&["b=[-1,0.5,2]", "a=0.1:3.3:18"]).unwrap();
    let m = open(&manifest(&other), OpenMode::Resume);
    assert!(m.contains("cannot resume"), "{m}");
    assert!(
        m.contains("--param b=[-1,0.5,2] --param a=0.1:3.3:17 vs now"),
        "{m}"
    );
    assert!(m.contains("51 points vs now 54"), "{m}");

    let mut changed = manifest(&spec());
    changed.options = serde_json::json!({"node": 19, "method": "exact"});
    let m = open(&changed, OpenMode::Resume);
    // Each differing option is named with both values; equal ones are not listed.
    assert!(m.contains("option `node`: 26 vs now 19"), "{m}");
    assert!(!m.contains("`method`"), "{m}");

    let changed = Manifest::new(
        "rig.toml",
        "[[disc]]\nnode = 4\n",
        &spec(),
        manifest(&spec()).options,
    );
    assert!(open(&changed, OpenMode::Resume).contains("case `rig.toml`"));

    // Without resume, a store with points is not silently reused or clobbered.
    let m = open(&manifest(&spec()), OpenMode::New);
    assert!(
        m.contains("already holds a sweep") && m.contains("--resume"),
        "{m}"
    );
    // Overwrite starts again.
    let o = run(1, &d, OpenMode::Overwrite, &quiet(), compute).unwrap();
    assert_eq!(o.resumed, 0);
    assert_eq!(log_lines(&d).len(), 51);
    // The manifest is plain JSON.
    let mv = parse_exact(&std::fs::read_to_string(d.join(MANIFEST_FILE)).unwrap()).unwrap();
    assert_eq!(mv["points"], 51);
    assert_eq!(mv["params"][1], "a=0.1:3.3:17");
}

#[test]
fn resume_of_a_folder_without_a_store_starts_afresh() {
    let d = tmp("resume-fresh");
    let o = run(2, &d, OpenMode::Resume, &quiet(), compute).unwrap();
    assert_eq!(o.resumed, 0);
    assert_eq!(files(&o), reference("r5").1);
}

#[test]
fn a_damaged_line_in_the_middle_is_an_error_naming_it() {
    let d = tmp("damaged");
    run(1, &d, OpenMode::New, &quiet(), compute).unwrap();
    let mut lines = log_lines(&d);
    lines[3] = "{\"index\":3,\"par".into();
    std::fs::write(d.join(POINTS_LOG), lines.join("\n") + "\n").unwrap();
    let e = Store::open(&d, &manifest(&spec()), OpenMode::Resume).unwrap_err();
    assert!(
        e.to_string().contains("points.jsonl:4: damaged line"),
        "{e}"
    );
    // A damaged *last* line (a power cut mid-write) is dropped instead.
    lines.swap(3, 50);
    std::fs::write(d.join(POINTS_LOG), lines.join("\n") + "\n").unwrap();
    let store = Store::open(&d, &manifest(&spec()), OpenMode::Resume).unwrap();
    assert_eq!(store.loaded().len(), 50);
    assert!(store.dropped_tail());
}

#[test]
fn failed_points_can_be_retried_and_bad_results_are_failures() {
    let d = tmp("retry");
    let o = run(2, &d, OpenMode::New, &quiet(), compute).unwrap();
    assert_eq!(o.failed.len(), 2);
    // Retrying with a fixed closure: only the two failed points run; the last line wins.
    let calls = AtomicUsize::new(0);
    let fixed = |p: &Point| {
        calls.fetch_add(1, Ordering::SeqCst);
        let mut q = p.clone();
        q.grid = vec![0, 0];
        compute(&q)
    };
    let opts = SweepOptions {
        quiet: true,
        retry_failed: true,
        ..Default::default()
    };
    let o = run(2, &d, OpenMode::Resume, &opts, fixed).unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 2);
    assert!(o.failed.is_empty());
    assert_eq!(o.points.len(), 51);
    assert_eq!(log_lines(&d).len(), 53);
    let o2 = run(1, &d, OpenMode::Resume, &quiet(), compute).unwrap();
    assert_eq!(
        (o2.resumed, &o2.points, &o2.failed),
        (51, &o.points, &o.failed)
    );

    // NaN in a plain f64 cannot be stored (JSON writes null): a failed point saying so.
    let d = tmp("nan");
    let o = run(1, &d, OpenMode::New, &quiet(), |p| {
        let mut r = compute(&Point {
            grid: vec![0, 0],
            ..p.clone()
        })?;
        if p.index == 7 {
            r.value = f64::NAN;
        }
        Ok(r)
    })
    .unwrap();
    assert_eq!(o.failed.len(), 1);
    assert_eq!(o.failed[0].point.index, 7);
    assert!(o.failed[0].error.contains("NaN"), "{}", o.failed[0].error);
}

#[test]
fn log_lines_are_single_json_objects_in_a_fixed_layout() {
    let d = tmp("layout");
    run(1, &d, OpenMode::New, &quiet(), compute).unwrap();
    let lines = log_lines(&d);
    // One thread: lines in index order.
    assert!(
        lines[0].starts_with("{\"index\":0,\"params\":{\"b\":-1.0,\"a\":0.1},\"ok\":{"),
        "{}",
        lines[0]
    );
    assert!(lines[0].ends_with(",\"error\":null}"), "{}", lines[0]);
    let failed = &lines[5 * 3 + 1];
    assert!(
        failed.contains("\"ok\":null,\"error\":\"numerical failure"),
        "{failed}"
    );
}
