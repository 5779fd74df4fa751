//! The schema table of `validate.rs` (used for unknown-key suggestions, type checks and
//! `--set` paths) must agree with the serde structs of `case.rs`: same keys, same required keys.

use rotorfault::model::case::*;
use rotorfault::model::validate::*;

/// A TOML value of the right kind for a field (valid for deserialization, not for physics).
fn sample(kind: Kind) -> String {
    match kind {
        Kind::Number | Kind::NumberOrInf => "1.5".into(),
        Kind::Count => "1".into(),
        Kind::Bool => "true".into(),
        Kind::Text => "\"a\"".into(),
        Kind::Choice(options) => format!("\"{}\"", options[0]),
        Kind::Directions => "[\"y\"]".into(),
        Kind::Numbers => "[1.5, 2.5]".into(),
        Kind::Table(sub) => format!("{{ {} }}", all_fields(sub, None).join(", ")),
        Kind::Tables(sub) => format!("[{{ {} }}]", all_fields(sub, None).join(", ")),
        Kind::TaggedTables(t) => {
            format!("[{{ {} }}]", all_fields(t.variants[0].1, None).join(", "))
        }
    }
}

fn all_fields(fields: &[Field], except: Option<&str>) -> Vec<String> {
    fields
        .iter()
        .filter(|f| Some(f.key) != except)
        .map(|f| format!("{} = {}", f.key, sample(f.kind)))
        .collect()
}

/// Keys serde lists in its "unknown field" message.
fn serde_keys(err: &str) -> Vec<String> {
    let tail = err.split("expected").nth(1).unwrap_or("");
    tail.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn check<T: serde::de::DeserializeOwned>(name: &str, fields: &[Field]) {
    check_keys::<T>(name, fields, None);
}

/// As [`check`], for one variant of a tagged table: `tag = "name"` selects it.
fn check_keys<T: serde::de::DeserializeOwned>(name: &str, fields: &[Field], tag: Option<&str>) {
    // Same key set (serde does not list the tag among the variant's keys).
    let select = tag
        .map(|t| format!("{t} = \"{name}\"\n"))
        .unwrap_or_default();
    let err = toml::from_str::<T>(&format!("{select}zz_not_a_key = 1"))
        .err()
        .unwrap()
        .to_string();
    let mut from_serde = serde_keys(&err);
    let mut ours: Vec<String> = fields
        .iter()
        .filter(|f| Some(f.key) != tag)
        .map(|f| f.key.to_string())
        .collect();
    from_serde.sort();
    ours.sort();
    assert_eq!(
        ours, from_serde,
        "{name}: schema keys differ from serde's ({err})"
    );
    // Everything present deserializes; dropping a key fails exactly when it is required.
    let full = all_fields(fields, None).join("\n");
    if let Err(e) = toml::from_str::<T>(&full) {
        panic!("{name}: all keys present should deserialize: {e}\n{full}");
    }
    for f in fields {
        let text = all_fields(fields, Some(f.key)).join("\n");
        let ok = toml::from_str::<T>(&text).is_ok();
        assert_eq!(
            ok, !f.required,
            "{name}.{}: schema says required = {}, serde disagrees",
            f.key, f.required
        );
    }
}

#[test]
fn schema_matches_serde() {
    check::<MaterialSpec>("material", MATERIAL_SCHEMA);
    check::<ShaftRow>("shaft", SHAFT_SCHEMA);
    check::<ShaftLayer>("layer", LAYER_SCHEMA);
    check::<DiscSpec>("disc", DISC_SCHEMA);
    check::<PedestalSpec>("pedestal", PEDESTAL_SCHEMA);
    check::<SupportSpec>("support", SUPPORT_SCHEMA);
    check::<UnbalanceSpec>("unbalance", UNBALANCE_SCHEMA);
    check::<RayleighSpec>("rayleigh", RAYLEIGH_SCHEMA);
    check::<DampingSpec>("damping", DAMPING_SCHEMA);
    check::<GravitySpec>("gravity", GRAVITY_SCHEMA);
    check::<rotorfault::model::bearing_table::BearingTableSpec>(
        "bearing_table",
        rotorfault::model::bearing_table::SCHEMA,
    );
    check::<Case>("case", CASE_SCHEMA);
}

/// Every `[[fault]]` variant: its schema keys are its serde keys, selected by `type`.
#[test]
fn fault_schema_matches_serde() {
    let t = &rotorfault::fault::FAULT_SCHEMA;
    assert!(!t.variants.is_empty());
    for (name, fields) in t.variants {
        check_keys::<rotorfault::fault::FaultSpec>(name, fields, Some(t.tag));
    }
}

/// Every `[[bearing]]` model: its schema keys are its serde keys, selected by `model`
/// (`"linear"` when absent).
#[test]
fn bearing_schema_matches_serde() {
    let t = &rotorfault::model::bearing::BEARING_SCHEMA;
    assert_eq!(t.default, Some("linear"));
    for (name, fields) in t.variants {
        check_keys::<BearingSpec>(name, fields, Some(t.tag));
    }
    // A bearing file without `model` is the linear bearing it always was.
    let b: BearingSpec = toml::from_str("node = 2\nkyy = 1e7\nkzz = 2e7\ncyy = 5.0").unwrap();
    assert_eq!(b.node, 2);
    assert_eq!(b.to, "ground");
    let c = b.linear().expect("linear by default");
    assert_eq!((c.kyy, c.kzz, c.cyy, c.czz), (1e7, 2e7, 5.0, 0.0));
}
