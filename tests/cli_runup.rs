//! `runup --out` writes every figure it lists, the waterfall among them.

use std::path::Path;
use std::process::Command;

#[test]
fn runup_out_writes_the_waterfall_and_lists_it() {
    let dir = std::env::temp_dir().join(format!("rotorfault-runup-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/jeffcott_loose.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_rotorfault"))
        .arg("runup")
        .arg(&case)
        .args(["--from", "1500", "--to", "4000", "--rate", "2000", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for fig in ["bode", "polar", "waterfall", "waterfall_hz"] {
        let png = dir.join(format!("{fig}.png"));
        let size = std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0);
        assert!(size > 10_000, "{fig}.png missing or empty ({size} bytes)");
        assert!(
            index.contains(&format!("{fig}.png")),
            "index.html does not show {fig}"
        );
    }
}
