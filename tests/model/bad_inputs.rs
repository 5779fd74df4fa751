//! The bad-input suite: every `tests/bad_inputs/NN_*.toml` is the reference case
//! `good_base.toml` with one thing broken. Its leading comments say what to expect:
//!
//! ```text
//! # set: PATH=VALUE        (optional, repeatable: --set overrides to apply)
//! # expect: FRAGMENT       (repeatable: each must occur in the error message)
//! # expect-at: LINE[:COL]  (optional: the first line of the message must start FILE:LINE[:COL]:)
//! ```
//!
//! Each must fail to load with an input error (never a panic), one problem per line.

use std::path::{Path, PathBuf};

use rotorfault::model::load::load_case;

struct Expect {
    sets: Vec<String>,
    fragments: Vec<String>,
    at: Option<String>,
}

fn expectations(text: &str) -> Expect {
    let mut e = Expect {
        sets: Vec::new(),
        fragments: Vec::new(),
        at: None,
    };
    for line in text.lines().take_while(|l| l.starts_with('#')) {
        if let Some(s) = line.strip_prefix("# set: ") {
            e.sets.push(s.trim().to_string());
        } else if let Some(s) = line.strip_prefix("# expect: ") {
            e.fragments.push(s.trim().to_string());
        } else if let Some(s) = line.strip_prefix("# expect-at: ") {
            e.at = Some(s.trim().to_string());
        }
    }
    e
}

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

fn bad_cases() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy().into_owned();
            n.ends_with(".toml") && n.as_bytes()[0].is_ascii_digit()
        })
        .collect();
    v.sort();
    v
}

#[test]
fn good_base_loads() {
    let case = load_case(&dir().join("good_base.toml"), &[]).expect("good_base.toml must load");
    assert_eq!(case.shaft[0].n, 25);
    assert_eq!(case.disc.len(), 2);
    assert_eq!(case.bearing[1].to, "right");
    assert_eq!(case.pedestal[0].support.clearance, Some(f64::INFINITY));
    assert_eq!(case.unbalance[1].mr, 1.56e-4);
    assert!(case.gravity.as_ref().unwrap().enabled);
}

#[test]
fn every_bad_input_fails_with_its_message() {
    let cases = bad_cases();
    assert!(cases.len() >= 30, "only {} bad cases", cases.len());
    let mut failures = Vec::new();
    for path in &cases {
        let text = std::fs::read_to_string(path).unwrap();
        let e = expectations(&text);
        let label = path.file_name().unwrap().to_string_lossy().into_owned();
        if e.fragments.is_empty() {
            failures.push(format!("{label}: no `# expect:` line"));
            continue;
        }
        let err = match load_case(path, &e.sets) {
            Ok(_) => {
                failures.push(format!("{label}: loaded without error"));
                continue;
            }
            Err(err) => err,
        };
        if !err.is_input() {
            failures.push(format!("{label}: not an input error: {err}"));
        }
        let msg = err.to_string();
        for f in &e.fragments {
            if !msg.contains(f.as_str()) {
                failures.push(format!("{label}: message lacks `{f}`:\n    {msg}"));
            }
        }
        if let Some(at) = &e.at {
            let first = msg.lines().next().unwrap_or("");
            let want = format!("{}:{at}:", path.display());
            if !first.starts_with(&want) {
                failures.push(format!(
                    "{label}: expected to start `{want}`, got:\n    {first}"
                ));
            }
        }
        for line in msg.lines() {
            if line.trim().is_empty() {
                failures.push(format!("{label}: empty line in message:\n{msg}"));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// Prints every message, for eyeballing: `cargo test --release --test model bad_inputs:: -- --nocapture show`.
#[test]
fn show_messages() {
    for path in bad_cases() {
        let text = std::fs::read_to_string(&path).unwrap();
        let e = expectations(&text);
        if let Err(err) = load_case(&path, &e.sets) {
            println!("{err}");
        }
    }
}
