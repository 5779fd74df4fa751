//! Loading and overriding cases: what must work, and where messages point.

use std::path::Path;

use rotorfault::model::load::{load_case, load_case_str, CaseSource};
use rotorfault::model::overrides::{apply_override, case_value};

fn base() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs/good_base.toml"),
    )
    .unwrap()
}

fn sets(s: &[&str]) -> Vec<String> {
    s.iter().map(|x| x.to_string()).collect()
}

fn err(text: &str, overrides: &[&str]) -> String {
    load_case_str(text, "case.toml", &sets(overrides))
        .expect_err("should fail")
        .to_string()
}

#[test]
fn missing_file_names_the_path() {
    let e = load_case(Path::new("/no/such/dir/rig.toml"), &[]).unwrap_err();
    assert!(!e.is_input());
    assert!(e.to_string().starts_with("/no/such/dir/rig.toml: "), "{e}");
}

#[test]
fn overrides_change_values() {
    let case = load_case_str(
        &base(),
        "b",
        &sets(&[
            "pedestal[0].support.kb1=2e5",
            "disc[1].mass=0.6",
            "damping.rayleigh.xi1=0.05",
            "speed_rpm=4500",
            "unbalance[1].phase_deg=180",
            "pedestal[0].support.clearance=1e-4",
        ]),
    )
    .unwrap();
    assert_eq!(case.pedestal[0].support.kb1, Some(2e5));
    assert_eq!(case.disc[1].mass, Some(0.6));
    assert_eq!(case.damping.unwrap().rayleigh.unwrap().xi1, 0.05);
    assert_eq!(case.speed_rpm, Some(4500.0));
    assert_eq!(case.unbalance[1].phase_deg, 180.0);
    assert_eq!(case.pedestal[0].support.clearance, Some(1e-4));
}

#[test]
fn override_creates_absent_valid_keys() {
    let text = base().replace("[gravity]\nenabled = true\ng = 9.81\n", "");
    let case = load_case_str(&text, "b", &[]).unwrap();
    assert!(case.gravity.is_none());
    let case = load_case_str(&text, "b", &sets(&["gravity.enabled=false"])).unwrap();
    let g = case.gravity.unwrap();
    assert!(!g.enabled);
    assert_eq!(g.g, 9.81);
    // A key absent from its table, and a whole table given inline.
    let case = load_case_str(
        &base(),
        "b",
        &sets(&[
            "bearing[0].kyz=1e6",
            "damping.rayleigh={ xi1 = 0.01, xi2 = 0.02 }",
        ]),
    )
    .unwrap();
    assert_eq!(case.bearing[0].linear().unwrap().kyz, 1e6);
    assert_eq!(case.damping.unwrap().rayleigh.unwrap().xi2, 0.02);
}

#[test]
fn override_toggles_models_and_strings() {
    let case = load_case_str(
        &base(),
        "b",
        &sets(&[
            "pedestal[0].support.model=full",
            "pedestal[0].support.kb2=2e8",
            "pedestal[0].support.cb2=200",
        ]),
    )
    .unwrap();
    assert_eq!(case.pedestal[0].support.kb2, Some(2e8));
    // A bare word is taken as a string for string keys; a quoted one too.
    let e = err(&base(), &["bearing[1].to=ground"]);
    assert!(e.contains("pedestal 'right' carries no bearing"), "{e}");
    let e = err(&base(), &["bearing[1].to=\"left\""]);
    assert!(
        e.starts_with("--set bearing[1].to=\"left\": key `bearing[1].to`:"),
        "{e}"
    );
}

#[test]
fn later_override_wins_and_is_named() {
    let e = err(&base(), &["pedestal[0].mass=2", "pedestal[0].mass=-3"]);
    assert_eq!(
        e,
        "--set pedestal[0].mass=-3: key `pedestal[0].mass`: must be positive, got -3"
    );
    assert!(load_case_str(
        &base(),
        "b",
        &sets(&["pedestal[0].mass=-3", "pedestal[0].mass=2"])
    )
    .is_ok());
}

#[test]
fn overriding_a_bad_file_value_fixes_it() {
    let text = base().replace("kb1 = 2e4", "kb1 = -5");
    assert!(err(&text, &[]).starts_with("case.toml:"));
    assert!(load_case_str(&text, "b", &sets(&["pedestal[0].support.kb1=2e4"])).is_ok());
}

#[test]
fn positions_point_at_the_key() {
    // Dotted keys inside an array-of-tables entry, indented.
    let text = base().replace(
        "[pedestal.support]\nlaw = \"looseness\"\nmodel = \"simplified\"\nkb = 2e8\ncb = 200.0\nkb1 = 2e4",
        "support.law = \"looseness\"\nsupport.model = \"simplified\"\nsupport.kb = 2e8\nsupport.cb = 200.0\n   support.kb1 = -2e4",
    )
    .replace("\ncb1 = 125.0\nclearance = inf", "\nsupport.cb1 = 125.0\nsupport.clearance = inf");
    // The column is that of `kb1` within the dotted key `support.kb1`.
    let e = err(&text, &[]);
    let line = text.lines().position(|l| l.contains("kb1 = -2e4")).unwrap() + 1;
    assert_eq!(
        e,
        format!(
            "case.toml:{line}:12: key `pedestal[0].support.kb1`: must be non-negative, got -20000"
        )
    );
    // A key inside an inline table.
    let text = base().replace("xi1 = 0.04", "xi = 0.04");
    let e = err(&text, &[]);
    let line = text.lines().position(|l| l.contains("xi = 0.04")).unwrap() + 1;
    let col = text.lines().nth(line - 1).unwrap().find("xi =").unwrap() + 1;
    assert!(
        e.starts_with(&format!(
            "case.toml:{line}:{col}: key `damping.rayleigh.xi`: unknown key; did you mean `xi1`?"
        )),
        "{e}"
    );
    // Columns count characters, not bytes.
    let text = base().replace(
        "rayleigh = { xi1 = 0.04, xi2 = 0.04 }",
        "rayleigh = { \"ξ\" = 1, xi1 = 0.04, xi2 = 0.04, n1_rpm = \"x\" }",
    );
    let e = err(&text, &[]);
    let line = text.lines().position(|l| l.contains("n1_rpm")).unwrap() + 1;
    let l = text.lines().nth(line - 1).unwrap();
    let col = l[..l.find("n1_rpm").unwrap()].chars().count() + 1;
    let lines: Vec<&str> = e.lines().collect();
    assert!(
        lines[0].contains("key `damping.rayleigh.ξ`: unknown key"),
        "{e}"
    );
    assert!(
        lines[1].starts_with(&format!(
            "case.toml:{line}:{col}: key `damping.rayleigh.n1_rpm`: expected a number"
        )),
        "{e}"
    );
}

#[test]
fn all_physics_problems_one_per_line() {
    let text = base()
        .replace("kb1 = 2e4", "kb1 = -5")
        .replace("g = 9.81", "g = -1");
    let e = err(&text, &[]);
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines.len(), 2, "{e}");
    assert!(lines[0].contains("pedestal[0].support.kb1"));
    assert!(lines[1].contains("gravity.g"));
}

#[test]
fn inline_arrays_of_tables_work() {
    let text = base().replace(
        "[[unbalance]]\nnode = 8\nmr = 1.56e-4\nphase_deg = 0.0\n\n[[unbalance]]\nnode = 19\nmr = 1.56e-4\nphase_deg = 0.0\n",
        "unbalance = [{ node = 8, mr = 1.56e-4 }, { node = 19, mr = 1.56e-4, phase_deg = 180.0 }]\n",
    );
    // Root keys must precede tables: move it to the top.
    let text = format!(
        "unbalance = [{{ node = 8, mr = 1.56e-4 }}, {{ node = 19, mr = 1.56e-4, phase_deg = 180.0 }}]\n{}",
        text.replace("unbalance = [{ node = 8, mr = 1.56e-4 }, { node = 19, mr = 1.56e-4, phase_deg = 180.0 }]\n", "")
    );
    let case = load_case_str(&text, "b", &sets(&["unbalance[0].phase_deg=90"])).unwrap();
    assert_eq!(case.unbalance[0].phase_deg, 90.0);
    assert_eq!(case.unbalance[1].phase_deg, 180.0);
    let e = err(&text, &["unbalance[1].mr=nan"]);
    assert!(e.contains("must be a number, got nan"), "{e}");
}

#[test]
fn sweep_clones_a_source() {
    let base_src = CaseSource::from_str(&base(), "b").unwrap();
    let mut cases = Vec::new();
    for kb1 in [2e3, 2e4, 2e5] {
        let mut p = base_src.clone();
        p.set(&format!("pedestal[0].support.kb1={kb1:e}")).unwrap();
        assert_eq!(p.value("pedestal[0].support.kb1"), Some(kb1));
        cases.push(p.case().unwrap());
    }
    assert_eq!(cases[2].pedestal[0].support.kb1, Some(2e5));
    assert_eq!(base_src.value("pedestal[0].support.kb1"), Some(2e4));
}

#[test]
fn document_level_api() {
    let mut doc: toml_edit::DocumentMut = base().parse().unwrap();
    assert_eq!(case_value(&doc, "shaft[0].n"), Some(25.0));
    assert_eq!(case_value(&doc, "damping.rayleigh.xi2"), Some(0.04));
    assert_eq!(
        case_value(&doc, "pedestal[0].support.clearance"),
        Some(f64::INFINITY)
    );
    assert_eq!(case_value(&doc, "pedestal[0].name"), None);
    assert_eq!(case_value(&doc, "disc[7].mass"), None);
    assert_eq!(case_value(&doc, "nonsense..path"), None);
    apply_override(&mut doc, "disc[1].Ip=4e-4").unwrap();
    assert_eq!(case_value(&doc, "disc[1].Ip"), Some(4e-4));
    let e = apply_override(&mut doc, "disc[1].Iq=4e-4")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("did you mean `Id`?") || e.contains("did you mean `Ip`?"),
        "{e}"
    );
    assert!(load_case_str(&doc.to_string(), "b", &[]).is_ok());
}

#[test]
fn created_subtable_stays_with_its_entry() {
    // A table created inside the first of two [[pedestal]] entries must not be printed after
    // the second one (where TOML would attach it to the wrong pedestal).
    let mut doc: toml_edit::DocumentMut = "[[pedestal]]\nname = \"a\"\nmass = 1.0\n\n\
        [[pedestal]]\nname = \"b\"\nmass = 2.0\n[pedestal.support]\nlaw = \"linear\"\n"
        .parse()
        .unwrap();
    apply_override(&mut doc, "pedestal[0].support.law=looseness").unwrap();
    let v: toml::Value = toml::from_str(&doc.to_string()).unwrap();
    let peds = v["pedestal"].as_array().unwrap();
    assert_eq!(peds[0]["support"]["law"].as_str(), Some("looseness"));
    assert_eq!(peds[1]["support"]["law"].as_str(), Some("linear"));
}
