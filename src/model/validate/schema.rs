//! The schema of a case file: every valid key with its kind ([`CASE_SCHEMA`], mirroring the
//! serde structs of [`crate::model::case`]), and the structure check of a TOML document against
//! it (unknown keys with a suggestion, types, non-finite numbers, missing keys).

use std::collections::HashSet;

use toml_edit::{Item, TableLike, Value};

use super::{fmt_num, quoted, suggest, Issue};
use crate::model::overrides::KeyPath;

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
    /// An array of tables whose keys depend on the value of a tag key (`[[fault]]` by its
    /// `type`, `[[bearing]]` by its `model`).
    TaggedTables(&'static Tagged),
}

/// The variants of a [`Kind::TaggedTables`]: the tag key, its value when absent (`None`: the
/// tag is required) and the keys of each variant (the tag itself included).
#[derive(Debug)]
pub struct Tagged {
    pub tag: &'static str,
    pub default: Option<&'static str>,
    pub variants: &'static [(&'static str, &'static [Field])],
}

impl Tagged {
    /// The keys of the variant `table` selects, or the message saying why none is.
    pub fn fields_of(
        &self,
        table: &dyn TableLike,
    ) -> std::result::Result<&'static [Field], String> {
        let names: Vec<&str> = self.variants.iter().map(|v| v.0).collect();
        let value = match table.get(self.tag) {
            None => match self.default {
                Some(d) => d.to_string(),
                None => {
                    return Err(format!(
                        "missing required key `{}` (one of {})",
                        self.tag,
                        quoted(&names)
                    ))
                }
            },
            Some(item) => match item.as_str() {
                Some(v) => v.to_string(),
                None => {
                    return Err(format!(
                        "`{}` must be one of {}, got {}",
                        self.tag,
                        quoted(&names),
                        type_name(item)
                    ))
                }
            },
        };
        match self.variants.iter().find(|v| v.0 == value) {
            Some(v) => Ok(v.1),
            None => {
                let hint = match suggest(&value, names.iter().copied()) {
                    Some(x) => format!("; did you mean \"{x}\"?"),
                    None => String::new(),
                };
                Err(format!(
                    "`{}` must be one of {}, got \"{value}\"{hint}",
                    self.tag,
                    quoted(&names)
                ))
            }
        }
    }
}

/// One key of a table of the schema.
#[derive(Debug)]
pub struct Field {
    pub key: &'static str,
    pub kind: Kind,
    /// Must be present (serde has no default for it).
    pub required: bool,
}

impl Field {
    /// A key that must be present.
    pub const fn req(key: &'static str, kind: Kind) -> Field {
        Field {
            key,
            kind,
            required: true,
        }
    }
    /// A key that may be absent.
    pub const fn opt(key: &'static str, kind: Kind) -> Field {
        Field {
            key,
            kind,
            required: false,
        }
    }
}
const fn req(key: &'static str, kind: Kind) -> Field {
    Field::req(key, kind)
}
const fn opt(key: &'static str, kind: Kind) -> Field {
    Field::opt(key, kind)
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
/// `[[shaft]]` ([`ShaftRow`](crate::model::case::ShaftRow)).
pub static SHAFT_SCHEMA: &[Field] = &[
    req("length", Number),
    req("od", Number),
    opt("id", Number),
    req("material", Text),
    opt("n", Count),
    opt("shear", Bool),
    opt("rotary_inertia", Bool),
    opt("gyroscopic", Bool),
    opt("layer", Tables(LAYER_SCHEMA)),
];
/// `[[shaft.layer]]` ([`crate::model::case::ShaftLayer`]).
pub static LAYER_SCHEMA: &[Field] = &[req("od", Number), opt("id", Number), req("material", Text)];
/// `[[disc]]` ([`DiscSpec`](crate::model::case::DiscSpec)).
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
/// `[pedestal.support]` ([`SupportSpec`](crate::model::case::SupportSpec)).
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
/// `[[pedestal]]` ([`PedestalSpec`](crate::model::case::PedestalSpec)).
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
/// `[damping]` ([`DampingSpec`](crate::model::case::DampingSpec)).
pub static DAMPING_SCHEMA: &[Field] = &[
    opt("rayleigh", Table(RAYLEIGH_SCHEMA)),
    opt("alpha", Number),
    opt("beta", Number),
];
/// `[gravity]` ([`crate::model::case::GravitySpec`]).
pub static GRAVITY_SCHEMA: &[Field] = &[opt("enabled", Bool), opt("g", Number)];
/// The whole file ([`Case`](crate::model::Case)).
pub static CASE_SCHEMA: &[Field] = &[
    opt("name", Text),
    opt("description", Text),
    opt("speed_rpm", Number),
    opt("record_node", Count),
    opt("material", Tables(MATERIAL_SCHEMA)),
    opt("shaft", Tables(SHAFT_SCHEMA)),
    opt("disc", Tables(DISC_SCHEMA)),
    opt(
        "bearing",
        Kind::TaggedTables(&crate::model::bearing::BEARING_SCHEMA),
    ),
    opt("pedestal", Tables(PEDESTAL_SCHEMA)),
    opt("unbalance", Tables(UNBALANCE_SCHEMA)),
    opt("damping", Table(DAMPING_SCHEMA)),
    opt("gravity", Table(GRAVITY_SCHEMA)),
    opt("bearing_table", Tables(crate::model::bearing_table::SCHEMA)),
    opt("fault", Kind::TaggedTables(&crate::fault::FAULT_SCHEMA)),
];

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

/// Each entry of a tagged array of tables against the keys of its variant.
fn check_tagged(item: &Item, tagged: &Tagged, key: &str, here: &KeyPath, issues: &mut Vec<Issue>) {
    let one = |t: &dyn TableLike, at: KeyPath, issues: &mut Vec<Issue>| match tagged.fields_of(t) {
        Ok(fields) => check_structure(t, fields, &at, issues),
        Err(m) => {
            let at = if t.contains_key(tagged.tag) {
                at.key(tagged.tag)
            } else {
                at
            };
            issues.push(Issue::new(at, m))
        }
    };
    match item {
        Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                one(t, here.index(i), issues);
            }
        }
        Item::Value(Value::Array(a)) => {
            for (i, v) in a.iter().enumerate() {
                match v.as_inline_table() {
                    Some(t) => one(t, here.index(i), issues),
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
        _ => issues.push(Issue::new(
            here.clone(),
            format!(
                "expected an array of tables `[[{key}]]`, got {}",
                type_name(item)
            ),
        )),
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
        Kind::TaggedTables(tagged) => check_tagged(item, tagged, key, here, issues),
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
