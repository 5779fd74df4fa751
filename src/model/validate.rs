//! Checks of a case: the schema (keys, types, required keys, finite numbers) on the TOML
//! document, then the physics (signs, ranges, cross references) on the deserialized [`Case`].
//!
//! Both checks return **all** the problems they find, as [`Issue`]s (a key path and what is
//! wrong); [`crate::model::load`] turns each into one line `FILE:LINE:COL: key `PATH`: what`.
//! The physics checks run only when the schema check found nothing, so a typo never cascades
//! into a list of follow-on errors.
//!
//! [`CASE_SCHEMA`] is the one list of valid keys: it mirrors the serde structs of
//! [`crate::model::case`] (a test checks it against serde's own list of fields, so the two cannot
//! drift apart) and drives unknown-key suggestions, type checks and `--set` path checks.

use std::collections::{HashMap, HashSet};

use toml_edit::{Item, TableLike, Value};

use crate::model::case::{
    BearingSpec, Case, DampingSpec, DiscSpec, LoosenessForm, PedestalSpec, ShaftRow,
    SupportLawKind, SupportSpec,
};
use crate::model::overrides::KeyPath;

/// The largest number of shaft elements accepted (a guard against a typo such as `n = 25000`
/// turning an overnight run into an out-of-memory failure).
pub const MAX_ELEMENTS: usize = 10_000;

/// What a key holds.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    /// A finite number (TOML integer or float).
    Number,
    /// A finite positive-or-zero number or `inf` (only `clearance`).
    NumberOrInf,
    /// A whole number ≥ 0 (`node`, `n`).
    Count,
    Bool,
    Text,
    /// One of these strings.
    Choice(&'static [&'static str]),
    /// An array of directions, `["y"]` or `["z"]`.
    Directions,
    /// A number or an array of numbers (`[[bearing_table]]`).
    Numbers,
    /// A table (`[x]` or `x = { … }`) with these keys.
    Table(&'static [Field]),
    /// An array of tables (`[[x]]`) with these keys.
    Tables(&'static [Field]),
}

/// One key of a table of the schema.
#[derive(Debug)]
pub struct Field {
    pub key: &'static str,
    pub kind: Kind,
    /// Must be present (serde has no default for it).
    pub required: bool,
}

const fn req(key: &'static str, kind: Kind) -> Field {
    Field {
        key,
        kind,
        required: true,
    }
}
const fn opt(key: &'static str, kind: Kind) -> Field {
    Field {
        key,
        kind,
        required: false,
    }
}

use Kind::{Bool, Choice, Count, Directions, Number, NumberOrInf, Table, Tables, Text};

/// `[[material]]` ([`crate::model::case::MaterialSpec`]).
pub static MATERIAL_SCHEMA: &[Field] = &[
    req("name", Text),
    req("E", Number),
    opt("G", Number),
    req("rho", Number),
    opt("nu", Number),
];
/// `[[shaft]]` ([`ShaftRow`]).
pub static SHAFT_SCHEMA: &[Field] = &[
    req("length", Number),
    req("od", Number),
    opt("id", Number),
    req("material", Text),
    opt("n", Count),
    opt("shear", Bool),
    opt("rotary_inertia", Bool),
    opt("gyroscopic", Bool),
];
/// `[[disc]]` ([`DiscSpec`]).
pub static DISC_SCHEMA: &[Field] = &[
    req("node", Count),
    opt("mass", Number),
    opt("Id", Number),
    opt("Ip", Number),
    opt("od", Number),
    opt("id", Number),
    opt("width", Number),
    opt("material", Text),
];
/// `[[bearing]]` ([`BearingSpec`]).
pub static BEARING_SCHEMA: &[Field] = &[
    req("node", Count),
    req("kyy", Number),
    req("kzz", Number),
    opt("kyz", Number),
    opt("kzy", Number),
    opt("cyy", Number),
    opt("czz", Number),
    opt("cyz", Number),
    opt("czy", Number),
    opt("to", Text),
];
/// `[pedestal.support]` ([`SupportSpec`]).
pub static SUPPORT_SCHEMA: &[Field] = &[
    req("law", Choice(&["linear", "looseness"])),
    opt("model", Choice(&["simplified", "full"])),
    opt("k", Number),
    opt("c", Number),
    opt("kb", Number),
    opt("cb", Number),
    opt("kb1", Number),
    opt("cb1", Number),
    opt("kb2", Number),
    opt("cb2", Number),
    opt("clearance", NumberOrInf),
];
/// `[[pedestal]]` ([`PedestalSpec`]).
pub static PEDESTAL_SCHEMA: &[Field] = &[
    req("name", Text),
    req("mass", Number),
    opt("dofs", Directions),
    req("support", Table(SUPPORT_SCHEMA)),
];
/// `[[unbalance]]` ([`crate::model::case::UnbalanceSpec`]).
pub static UNBALANCE_SCHEMA: &[Field] = &[
    req("node", Count),
    req("mr", Number),
    opt("phase_deg", Number),
];
/// `damping.rayleigh` ([`crate::model::case::RayleighSpec`]).
pub static RAYLEIGH_SCHEMA: &[Field] = &[
    req("xi1", Number),
    req("xi2", Number),
    opt("n1_rpm", Number),
    opt("n2_rpm", Number),
];
/// `[damping]` ([`DampingSpec`]).
pub static DAMPING_SCHEMA: &[Field] = &[
    opt("rayleigh", Table(RAYLEIGH_SCHEMA)),
    opt("alpha", Number),
    opt("beta", Number),
];
/// `[gravity]` ([`crate::model::case::GravitySpec`]).
pub static GRAVITY_SCHEMA: &[Field] = &[opt("enabled", Bool), opt("g", Number)];
/// The whole file ([`Case`]).
pub static CASE_SCHEMA: &[Field] = &[
    opt("name", Text),
    opt("description", Text),
    opt("speed_rpm", Number),
    opt("material", Tables(MATERIAL_SCHEMA)),
    opt("shaft", Tables(SHAFT_SCHEMA)),
    opt("disc", Tables(DISC_SCHEMA)),
    opt("bearing", Tables(BEARING_SCHEMA)),
    opt("pedestal", Tables(PEDESTAL_SCHEMA)),
    opt("unbalance", Tables(UNBALANCE_SCHEMA)),
    opt("damping", Table(DAMPING_SCHEMA)),
    opt("gravity", Table(GRAVITY_SCHEMA)),
    opt("bearing_table", Tables(crate::model::bearing_table::SCHEMA)),
];

/// One problem found in a case: where (a key path) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    pub path: KeyPath,
    pub message: String,
}

impl Issue {
    fn new(path: KeyPath, message: impl Into<String>) -> Self {
        Issue {
            path,
            message: message.into(),
        }
    }
}

/// Levenshtein distance over chars.
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate closest to `word` (edit distance, ignoring case first and using case to break
/// ties), if it is close enough to be a plausible typo.
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lw = word.to_lowercase();
    let len = lw.chars().count();
    let limit = match len {
        0 | 1 => 0,
        2..=4 => 1,
        _ => 2.max(len / 4),
    };
    candidates
        .into_iter()
        .map(|c| (distance(&lw, &c.to_lowercase()), distance(word, c), c))
        .filter(|&(d, _, c)| d <= limit && c != word)
        .min_by_key(|&(d, dc, _)| (d, dc))
        .map(|(_, _, c)| c)
}

fn type_name(item: &Item) -> String {
    match item {
        Item::None => "nothing".into(),
        Item::Table(_) => "a table".into(),
        Item::ArrayOfTables(_) => "an array of tables".into(),
        Item::Value(v) => value_name(v),
    }
}

fn value_name(v: &Value) -> String {
    match v {
        Value::String(s) => format!("the string \"{}\"", s.value()),
        Value::Integer(i) => format!("the integer {}", i.value()),
        Value::Float(f) => format!("the float {}", fmt_num(*f.value())),
        Value::Boolean(b) => format!("the boolean {}", b.value()),
        Value::Datetime(_) => "a date-time".into(),
        Value::Array(_) => "an array".into(),
        Value::InlineTable(_) => "an inline table".into(),
    }
}

/// Formats a number for a message: plain for moderate magnitudes, exponent form otherwise.
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else if v == 0.0 || (1e-3..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Checks `table` (at `path`) against `fields`: unknown keys (with a suggestion), types,
/// non-finite numbers, missing required keys. Appends to `issues`.
pub fn check_structure(
    table: &dyn TableLike,
    fields: &[Field],
    path: &KeyPath,
    issues: &mut Vec<Issue>,
) {
    let mut suggested: HashSet<&str> = HashSet::new();
    for (key, item) in table.iter() {
        let here = path.key(key);
        let Some(field) = fields.iter().find(|f| f.key == key) else {
            let valid: Vec<&str> = fields.iter().map(|f| f.key).collect();
            let hint = match suggest(key, valid.iter().copied()) {
                Some(s) => {
                    suggested.insert(s);
                    format!("; did you mean `{s}`?")
                }
                None => String::new(),
            };
            issues.push(Issue::new(
                here,
                format!("unknown key{hint} (valid here: {})", valid.join(", ")),
            ));
            continue;
        };
        check_item(item, field, &here, issues);
    }
    for f in fields {
        if f.required && !table.contains_key(f.key) && !suggested.contains(f.key) {
            issues.push(Issue::new(path.key(f.key), "missing required key"));
        }
    }
}

fn check_item(item: &Item, field: &Field, here: &KeyPath, issues: &mut Vec<Issue>) {
    let key = field.key;
    let bad = |issues: &mut Vec<Issue>, what: &str| {
        issues.push(Issue::new(
            here.clone(),
            format!("expected {what}, got {}", type_name(item)),
        ))
    };
    match field.kind {
        Tables(sub) => match item {
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    check_structure(t, sub, &here.index(i), issues);
                }
            }
            Item::Value(Value::Array(a)) => {
                for (i, v) in a.iter().enumerate() {
                    match v.as_inline_table() {
                        Some(t) => check_structure(t, sub, &here.index(i), issues),
                        None => issues.push(Issue::new(
                            here.index(i),
                            format!("expected a table, got {}", value_name(v)),
                        )),
                    }
                }
            }
            Item::Table(_) => issues.push(Issue::new(
                here.clone(),
                format!("expected an array of tables: write `[[{key}]]`, not `[{key}]`"),
            )),
            _ => bad(issues, &format!("an array of tables `[[{key}]]`")),
        },
        Table(sub) => match item.as_table_like() {
            Some(t) => check_structure(t, sub, here, issues),
            None => bad(issues, &format!("a table `[{key}]` or `{key} = {{ … }}`")),
        },
        Number | NumberOrInf => match item.as_value() {
            Some(Value::Integer(_)) => {}
            Some(Value::Float(f)) => {
                let v = *f.value();
                let inf_ok = matches!(field.kind, NumberOrInf);
                if v.is_nan() {
                    issues.push(Issue::new(here.clone(), "must be a number, got nan"));
                } else if v.is_infinite() && !(inf_ok && v > 0.0) {
                    let only = if inf_ok {
                        "must be positive or inf"
                    } else {
                        "must be finite (only `clearance` may be `inf`)"
                    };
                    issues.push(Issue::new(
                        here.clone(),
                        format!("{only}, got {}", fmt_num(v)),
                    ));
                }
            }
            _ => bad(issues, "a number"),
        },
        Count => match item.as_value() {
            Some(Value::Integer(i)) if *i.value() < 0 => issues.push(Issue::new(
                here.clone(),
                format!("must be a whole number ≥ 1, got {}", i.value()),
            )),
            Some(Value::Integer(_)) => {}
            _ => bad(issues, "a whole number"),
        },
        Bool => {
            if !matches!(item.as_value(), Some(Value::Boolean(_))) {
                bad(issues, "true or false")
            }
        }
        Text => {
            if !matches!(item.as_value(), Some(Value::String(_))) {
                bad(issues, "a string in quotes")
            }
        }
        Choice(options) => match item.as_value() {
            Some(Value::String(s)) if options.contains(&s.value().as_str()) => {}
            Some(Value::String(s)) => {
                let hint = match suggest(s.value(), options.iter().copied()) {
                    Some(x) => format!("; did you mean \"{x}\"?"),
                    None => String::new(),
                };
                issues.push(Issue::new(
                    here.clone(),
                    format!(
                        "must be one of {}, got \"{}\"{hint}",
                        quoted(options),
                        s.value()
                    ),
                ));
            }
            _ => bad(issues, &format!("one of {}", quoted(options))),
        },
        Directions => match item.as_value() {
            Some(Value::Array(a)) => {
                for v in a.iter() {
                    match v.as_str() {
                        Some("y" | "z") => {}
                        _ => {
                            issues.push(Issue::new(
                                here.clone(),
                                format!(
                                    "directions are \"y\" or \"z\", got {} in the array",
                                    value_name(v)
                                ),
                            ));
                            break;
                        }
                    }
                }
            }
            _ => bad(issues, "an array of directions such as [\"y\"]"),
        },
        Kind::Numbers => match item.as_value() {
            Some(Value::Integer(_) | Value::Float(_)) => {}
            Some(Value::Array(a))
                if a.iter()
                    .all(|v| matches!(v, Value::Integer(_) | Value::Float(_))) => {}
            _ => bad(issues, "a number or an array of numbers"),
        },
    }
}

fn quoted(options: &[&str]) -> String {
    options
        .iter()
        .map(|o| format!("\"{o}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Collects physics issues of a deserialized case.
struct Checker {
    issues: Vec<Issue>,
}

impl Checker {
    fn push(&mut self, path: KeyPath, msg: impl Into<String>) {
        self.issues.push(Issue::new(path, msg));
    }
    fn positive(&mut self, path: KeyPath, v: f64) {
        if v.is_nan() || v <= 0.0 {
            self.push(path, format!("must be positive, got {}", fmt_num(v)));
        }
    }
    fn non_negative(&mut self, path: KeyPath, v: f64) {
        if v.is_nan() || v < 0.0 {
            self.push(path, format!("must be non-negative, got {}", fmt_num(v)));
        }
    }
    fn node(&mut self, path: KeyPath, node: usize, nodes: Option<usize>) {
        match nodes {
            Some(n) if node < 1 || node > n => self.push(
                path,
                format!("node {node} is out of range: shaft nodes are 1..={n} (1-based)"),
            ),
            _ => {}
        }
    }
}

/// Checks the physics of a case whose structure is valid. See `docs/case-file.md` for the list.
pub fn check_case(case: &Case) -> Vec<Issue> {
    let mut c = Checker { issues: Vec::new() };
    let root = KeyPath::root();

    if let Some(s) = case.speed_rpm {
        c.non_negative(root.key("speed_rpm"), s);
    }

    // Materials.
    let mut materials: HashMap<&str, usize> = HashMap::new();
    for (i, m) in case.material.iter().enumerate() {
        let p = root.key("material").index(i);
        if m.name.trim().is_empty() {
            c.push(p.key("name"), "must not be empty");
        } else if let Some(j) = materials.insert(m.name.as_str(), i) {
            c.push(
                p.key("name"),
                format!(
                    "material \"{}\" is already defined by material[{j}]",
                    m.name
                ),
            );
        }
        c.positive(p.key("E"), m.e);
        if let Some(g) = m.g {
            c.positive(p.key("G"), g);
        }
        c.positive(p.key("rho"), m.rho);
        if !(m.nu > -1.0 && m.nu < 0.5) {
            c.push(
                p.key("nu"),
                format!(
                    "Poisson's ratio must be in (-1, 0.5), got {}",
                    fmt_num(m.nu)
                ),
            );
        }
    }
    let names: Vec<&str> = case.material.iter().map(|m| m.name.as_str()).collect();
    let known_material = |c: &mut Checker, path: KeyPath, name: &str| {
        if !materials.contains_key(name) {
            let msg = if names.is_empty() {
                format!("unknown material \"{name}\": no [[material]] is defined")
            } else {
                let hint = match suggest(name, names.iter().copied()) {
                    Some(s) => format!("; did you mean \"{s}\"?"),
                    None => String::new(),
                };
                format!(
                    "unknown material \"{name}\"{hint} (defined: {})",
                    quoted(&names)
                )
            };
            c.push(path, msg);
        }
    };

    // Shaft.
    let mut elements: usize = 0;
    if case.shaft.is_empty() {
        c.push(
            root.key("shaft"),
            "at least one [[shaft]] row is required (no shaft, no rotor)",
        );
    }
    for (i, row) in case.shaft.iter().enumerate() {
        let p = root.key("shaft").index(i);
        check_shaft(&mut c, &p, row);
        known_material(&mut c, p.key("material"), &row.material);
        elements = elements.saturating_add(row.n);
    }
    if elements > MAX_ELEMENTS {
        c.push(
            root.key("shaft"),
            format!("{elements} shaft elements in total; at most {MAX_ELEMENTS} are supported"),
        );
    }
    // Nodes are 1..=N with N = elements + 1; unknown (no check) without a shaft.
    // Node ranges are not checked when the shaft itself is broken (no cascade of errors).
    let shaft_ok = !case.shaft.is_empty() && case.shaft.iter().all(|r| r.n >= 1);
    let nodes = (shaft_ok && elements <= MAX_ELEMENTS).then_some(elements + 1);

    for (i, d) in case.disc.iter().enumerate() {
        let p = root.key("disc").index(i);
        c.node(p.key("node"), d.node, nodes);
        check_disc(&mut c, &p, d, &known_material);
    }

    // Pedestals before bearings, which refer to them.
    let mut pedestals: HashMap<&str, usize> = HashMap::new();
    for (i, ped) in case.pedestal.iter().enumerate() {
        let p = root.key("pedestal").index(i);
        if ped.name.trim().is_empty() {
            c.push(p.key("name"), "must not be empty");
        } else if ped.name == "ground" {
            c.push(
                p.key("name"),
                "\"ground\" is reserved (bearings use `to = \"ground\"` for the base)",
            );
        } else if let Some(j) = pedestals.insert(ped.name.as_str(), i) {
            c.push(
                p.key("name"),
                format!(
                    "pedestal name \"{}\" is already used by pedestal[{j}]; names must be unique",
                    ped.name
                ),
            );
        }
        check_pedestal(&mut c, &p, ped);
    }
    for (i, t) in case.bearing_table.iter().enumerate() {
        let p = root.key("bearing_table").index(i);
        c.node(p.key("node"), t.node, nodes);
        for (path, msg) in crate::model::bearing_table::check(t, &p) {
            c.push(path, msg);
        }
    }
    let ped_names: Vec<&str> = case.pedestal.iter().map(|p| p.name.as_str()).collect();
    let mut carried: HashSet<&str> = HashSet::new();
    let mut unresolved = false;
    for (i, b) in case.bearing.iter().enumerate() {
        let p = root.key("bearing").index(i);
        c.node(p.key("node"), b.node, nodes);
        check_bearing(&mut c, &p, b);
        if b.to != "ground" {
            if pedestals.contains_key(b.to.as_str()) {
                carried.insert(b.to.as_str());
            } else {
                unresolved = true;
                let mut options = vec!["ground"];
                options.extend(ped_names.iter().copied());
                let hint = match suggest(&b.to, options.iter().copied()) {
                    Some(s) => format!("; did you mean \"{s}\"?"),
                    None => String::new(),
                };
                c.push(
                    p.key("to"),
                    format!(
                        "\"{}\" is neither \"ground\" nor a pedestal name{hint} (pedestals: {})",
                        b.to,
                        if ped_names.is_empty() {
                            "none".to_string()
                        } else {
                            quoted(&ped_names)
                        }
                    ),
                );
            }
        }
    }
    for (i, ped) in case.pedestal.iter().enumerate() {
        // Skipped if some bearing names an unknown pedestal: that is the error to fix first.
        if !unresolved && !ped.name.is_empty() && !carried.contains(ped.name.as_str()) {
            c.push(
                root.key("pedestal").index(i).key("name"),
                format!(
                    "pedestal '{}' carries no bearing (give a [[bearing]] `to = \"{}\"`)",
                    ped.name, ped.name
                ),
            );
        }
    }

    for (i, u) in case.unbalance.iter().enumerate() {
        let p = root.key("unbalance").index(i);
        c.node(p.key("node"), u.node, nodes);
        c.non_negative(p.key("mr"), u.mr);
    }

    if let Some(d) = &case.damping {
        check_damping(&mut c, &root.key("damping"), d);
    }
    if let Some(g) = &case.gravity {
        c.non_negative(root.key("gravity").key("g"), g.g);
    }
    c.issues
}

fn check_shaft(c: &mut Checker, p: &KeyPath, row: &ShaftRow) {
    c.positive(p.key("length"), row.length);
    c.positive(p.key("od"), row.od);
    c.non_negative(p.key("id"), row.id);
    if row.od > 0.0 && row.id >= 0.0 && row.id >= row.od {
        c.push(
            p.key("id"),
            format!(
                "inner diameter {} must be smaller than od = {}",
                fmt_num(row.id),
                fmt_num(row.od)
            ),
        );
    }
    if row.n < 1 {
        c.push(
            p.key("n"),
            "must be at least 1 (the number of elements of this row)",
        );
    }
}

fn check_disc(
    c: &mut Checker,
    p: &KeyPath,
    d: &DiscSpec,
    known_material: &impl Fn(&mut Checker, KeyPath, &str),
) {
    let geometry: Vec<&str> = [
        ("od", d.od.is_some()),
        ("id", d.id.is_some()),
        ("width", d.width.is_some()),
        ("material", d.material.is_some()),
    ]
    .iter()
    .filter(|x| x.1)
    .map(|x| x.0)
    .collect();
    if let Some(m) = d.mass {
        if let Some(first) = geometry.first() {
            c.push(
                p.key(first),
                "a disc is given either by `mass`, `Id`, `Ip` or by `od`, `width`, `material` \
                 (and `id`), not both",
            );
            return;
        }
        c.positive(p.key("mass"), m);
        for (key, v) in [("Id", d.id_inertia), ("Ip", d.ip_inertia)] {
            match v {
                Some(v) => c.non_negative(p.key(key), v),
                None => c.push(
                    p.key(key),
                    "missing: a disc given by `mass` needs `Id` and `Ip` (kg·m², 0 for a point mass)",
                ),
            }
        }
        return;
    }
    if geometry.is_empty() {
        c.push(
            p.key("mass"),
            "missing: give `mass`, `Id`, `Ip`, or the geometry `od`, `width`, `material`",
        );
        return;
    }
    for key in ["Id", "Ip"] {
        let given = if key == "Id" {
            d.id_inertia.is_some()
        } else {
            d.ip_inertia.is_some()
        };
        if given {
            c.push(
                p.key(key),
                "a disc given by geometry gets its inertia from it; give `mass` to set `Id`/`Ip`",
            );
        }
    }
    for (key, v) in [("od", d.od), ("width", d.width)] {
        match v {
            Some(v) => c.positive(p.key(key), v),
            None => c.push(
                p.key(key),
                "missing: a disc given by geometry needs `od`, `width` and `material`",
            ),
        }
    }
    let id = d.id.unwrap_or(0.0);
    c.non_negative(p.key("id"), id);
    if let Some(od) = d.od {
        if od > 0.0 && id >= 0.0 && id >= od {
            c.push(
                p.key("id"),
                format!(
                    "inner diameter {} must be smaller than od = {}",
                    fmt_num(id),
                    fmt_num(od)
                ),
            );
        }
    }
    match &d.material {
        Some(m) => known_material(c, p.key("material"), m),
        None => c.push(
            p.key("material"),
            "missing: a disc given by geometry needs `od`, `width` and `material`",
        ),
    }
}

fn check_bearing(c: &mut Checker, p: &KeyPath, b: &BearingSpec) {
    c.non_negative(p.key("kyy"), b.kyy);
    c.non_negative(p.key("kzz"), b.kzz);
    c.non_negative(p.key("cyy"), b.cyy);
    c.non_negative(p.key("czz"), b.czz);
}

fn check_pedestal(c: &mut Checker, p: &KeyPath, ped: &PedestalSpec) {
    c.positive(p.key("mass"), ped.mass);
    match ped.dofs.len() {
        0 => c.push(
            p.key("dofs"),
            "a pedestal needs one direction, [\"y\"] or [\"z\"]",
        ),
        1 => {}
        _ => c.push(
            p.key("dofs"),
            "two-DOF pedestals are not supported yet; give one direction, [\"y\"] or [\"z\"]",
        ),
    }
    check_support(c, &p.key("support"), &ped.support);
}

fn check_support(c: &mut Checker, p: &KeyPath, s: &SupportSpec) {
    let looseness_keys = [
        ("model", s.model.is_some()),
        ("kb", s.kb.is_some()),
        ("cb", s.cb.is_some()),
        ("kb1", s.kb1.is_some()),
        ("cb1", s.cb1.is_some()),
        ("kb2", s.kb2.is_some()),
        ("cb2", s.cb2.is_some()),
        ("clearance", s.clearance.is_some()),
    ];
    let full = s.model == Some(LoosenessForm::Full);
    type Needed<'a> = Vec<(&'a str, Option<f64>)>;
    let (foreign, needed, other): (Vec<&str>, Needed, &str) = match s.law {
        SupportLawKind::Linear => (
            looseness_keys.iter().filter(|k| k.1).map(|k| k.0).collect(),
            vec![("k", s.k), ("c", s.c)],
            "looseness",
        ),
        SupportLawKind::Looseness => {
            let mut needed = vec![("kb", s.kb), ("cb", s.cb), ("kb1", s.kb1), ("cb1", s.cb1)];
            if full {
                needed.push(("kb2", s.kb2));
                needed.push(("cb2", s.cb2));
            } else {
                // Allowed but unused by the simplified model (so `--set ….model=full` can toggle).
                for (key, v) in [("kb2", s.kb2), ("cb2", s.cb2)] {
                    if let Some(v) = v {
                        c.non_negative(p.key(key), v);
                    }
                }
            }
            let foreign = [("k", s.k.is_some()), ("c", s.c.is_some())]
                .iter()
                .filter(|k| k.1)
                .map(|k| k.0)
                .collect();
            (foreign, needed, "linear")
        }
    };
    if let Some(first) = foreign.first() {
        let own = match s.law {
            SupportLawKind::Linear => "a linear support takes only `k` and `c`".to_string(),
            SupportLawKind::Looseness => format!(
                "the {} looseness law takes kb, cb, kb1, cb1{}, clearance",
                if full { "full" } else { "simplified" },
                if full { ", kb2, cb2" } else { "" }
            ),
        };
        let keys: Vec<String> = foreign.iter().map(|k| format!("`{k}`")).collect();
        c.push(
            p.key(first),
            format!(
                "{} belong{} to `law = \"{other}\"`; {own}",
                keys.join(", "),
                if keys.len() == 1 { "s" } else { "" }
            ),
        );
    }
    let missing: Vec<&str> = needed
        .iter()
        .filter(|k| k.1.is_none())
        .map(|k| k.0)
        .collect();
    for (key, v) in &needed {
        if let Some(v) = v {
            c.non_negative(p.key(key), *v);
        }
    }
    if let Some(first) = missing.first() {
        let law = match s.law {
            SupportLawKind::Linear => "`law = \"linear\"`".to_string(),
            SupportLawKind::Looseness if full => {
                "the full looseness law (`model = \"full\"`)".into()
            }
            SupportLawKind::Looseness => "the simplified looseness law".into(),
        };
        let keys: Vec<String> = missing.iter().map(|k| format!("`{k}`")).collect();
        c.push(
            p.key(first),
            format!("missing {}: {law} needs {}", keys.join(", "), {
                let all: Vec<String> = needed.iter().map(|k| format!("`{}`", k.0)).collect();
                all.join(", ")
            }),
        );
    }
    if s.law == SupportLawKind::Looseness {
        match s.clearance {
            Some(d) if d.is_nan() || d <= 0.0 => c.push(
                p.key("clearance"),
                format!("must be positive (or inf), got {}", fmt_num(d)),
            ),
            Some(_) => {}
            None => c.push(
                p.key("clearance"),
                "missing: the looseness law needs δ1 (m), or `inf` if it is never reached",
            ),
        }
    }
}

fn check_damping(c: &mut Checker, p: &KeyPath, d: &DampingSpec) {
    let explicit = d.alpha.is_some() || d.beta.is_some();
    match (&d.rayleigh, explicit) {
        (Some(_), true) => {
            let key = if d.alpha.is_some() { "alpha" } else { "beta" };
            c.push(
                p.key(key),
                "give either `rayleigh = { xi1, xi2 }` or `alpha` and `beta`, not both",
            );
        }
        (None, false) => c.push(
            p.clone(),
            "give `rayleigh = { xi1 = …, xi2 = … }` or `alpha` and `beta` (or drop [damping])",
        ),
        (None, true) => {
            for (key, v) in [("alpha", d.alpha), ("beta", d.beta)] {
                match v {
                    Some(v) => c.non_negative(p.key(key), v),
                    None => c.push(
                        p.key(key),
                        "missing: explicit Rayleigh damping needs both `alpha` (1/s) and `beta` (s)",
                    ),
                }
            }
        }
        (Some(r), false) => {
            let p = p.key("rayleigh");
            for (key, v) in [("xi1", r.xi1), ("xi2", r.xi2)] {
                if !(0.0..1.0).contains(&v) {
                    c.push(
                        p.key(key),
                        format!("damping ratio must be in [0, 1), got {}", fmt_num(v)),
                    );
                }
            }
            match (r.n1_rpm, r.n2_rpm) {
                (None, None) => {}
                (Some(n1), Some(n2)) => {
                    c.positive(p.key("n1_rpm"), n1);
                    c.positive(p.key("n2_rpm"), n2);
                    if n1 > 0.0 && n2 > 0.0 && n1 >= n2 {
                        c.push(
                            p.key("n2_rpm"),
                            format!(
                                "must be greater than n1_rpm = {}, got {}",
                                fmt_num(n1),
                                fmt_num(n2)
                            ),
                        );
                    }
                }
                (Some(_), None) => c.push(
                    p.key("n2_rpm"),
                    "missing: give both `n1_rpm` and `n2_rpm`, or neither",
                ),
                (None, Some(_)) => c.push(
                    p.key("n1_rpm"),
                    "missing: give both `n1_rpm` and `n2_rpm`, or neither",
                ),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        let keys = ["mass", "Id", "Ip", "od", "id", "width", "material", "node"];
        assert_eq!(suggest("mas", keys), Some("mass"));
        assert_eq!(suggest("Mass", keys), Some("mass"));
        assert_eq!(suggest("ID", keys), Some("Id"));
        assert_eq!(suggest("matrial", keys), Some("material"));
        assert_eq!(suggest("stiffness", keys), None);
        assert_eq!(suggest("x", keys), None);
    }

    #[test]
    fn numbers_format() {
        assert_eq!(fmt_num(-5.0), "-5");
        assert_eq!(fmt_num(2e4), "20000");
        assert_eq!(fmt_num(1.56e-4), "1.56e-4");
        assert_eq!(fmt_num(2e8), "2e8");
    }
}
