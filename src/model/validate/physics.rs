//! The physics checks of a deserialized case: signs, ranges and cross references (see
//! `docs/case-file.md` for the list).

use std::collections::{HashMap, HashSet};

use super::{fmt_num, quoted, suggest, Issue, MAX_ELEMENTS};
use crate::model::case::{
    BearingSpec, Case, DampingSpec, DiscSpec, LoosenessForm, PedestalSpec, ShaftRow,
    SupportLawKind, SupportSpec,
};
use crate::model::overrides::KeyPath;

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
    if let Some(n) = case.record_node {
        c.node(root.key("record_node"), n, Some(case.n_nodes()));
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
        for (j, layer) in row.layer.iter().enumerate() {
            let q = p.key("layer").index(j);
            check_section(&mut c, &q, layer.od, layer.id);
            known_material(&mut c, q.key("material"), &layer.material);
        }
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

    let shaft_elements = nodes.map(|n| n - 1);
    for (i, f) in case.fault.iter().enumerate() {
        let p = root.key("fault").index(i);
        for (path, msg) in f.check(&p, nodes, shaft_elements) {
            c.push(path, msg);
        }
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
    check_section(c, p, row.od, row.id);
    if row.n < 1 {
        c.push(
            p.key("n"),
            "must be at least 1 (the number of elements of this row)",
        );
    }
}

/// An annulus `od > id ≥ 0` (a shaft row or one of its layers).
fn check_section(c: &mut Checker, p: &KeyPath, od: f64, id: f64) {
    c.positive(p.key("od"), od);
    c.non_negative(p.key("id"), id);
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
    for (path, msg) in b.check(p) {
        c.push(path, msg);
    }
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
