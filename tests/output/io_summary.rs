use rotorfault::io::{RunFolder, INCOMPLETE_MARKER, SUMMARY_FILE};

#[test]
fn run_folder_marks_incomplete_until_finished() {
    let d = std::env::temp_dir().join(format!("rotorfault-io-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    // A stale summary from an earlier run is removed at the start.
    std::fs::write(d.join(SUMMARY_FILE), "{\"complete\": true}").unwrap();
    let run = RunFolder::create(&d).unwrap();
    assert!(d.join(INCOMPLETE_MARKER).is_file());
    assert!(!d.join(SUMMARY_FILE).exists());
    std::fs::write(run.path("data.csv"), "x\n1\n").unwrap();
    let p = run
        .finish(&serde_json::json!({"verdict": "P2", "period": 2}))
        .unwrap();
    assert!(!d.join(INCOMPLETE_MARKER).exists());
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    assert_eq!(v["complete"], true);
    assert_eq!(v["verdict"], "P2");
    // A failed run keeps the marker and says complete: false.
    let run = RunFolder::create(&d).unwrap();
    let p = run.fail("solver diverged").unwrap();
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    assert_eq!(v["complete"], false);
    assert_eq!(v["error"], "solver diverged");
    assert!(d.join(INCOMPLETE_MARKER).exists());
    // A summary must be an object.
    let run = RunFolder::create(&d).unwrap();
    assert!(run.finish(&[1, 2, 3]).is_err());
    std::fs::remove_dir_all(&d).unwrap();
}
