//! `--set PATH=VALUE` overrides and reading single parameters out of a case document.
//!
//! A PATH is a dotted TOML path with `[i]` (0-based) indices for arrays of tables:
//! `speed_rpm`, `disc[1].mass`, `damping.rayleigh.xi1`, `pedestal[0].support.kb1`. The VALUE
//! is parsed as a TOML value (`2e4`, `inf`, `true`, `"right"`, `["y"]`, `{ xi1 = 0.05, xi2 = 0.05 }`);
//! for keys that take a string, a bare word (`to=right`) is accepted as that string.
//!
//! Every path is checked against the schema ([`crate::model::validate::CASE_SCHEMA`]) while it is
//! walked, so an unknown key (with a "did you mean" suggestion), an index past the end of an
//! array of tables, or an index on something that is not an array of tables is an error naming
//! the override. A key that is absent from the file but valid in the schema is created, together
//! with its missing parent tables (`gravity.enabled=false` without a `[gravity]` table).
//! Overrides only change values: entries of arrays of tables are never added or removed, so the
//! file's line/column positions stay valid for everything an override did not touch.

use std::fmt;

use toml_edit::{DocumentMut, Item, TableLike, Value};

use crate::error::{Error, Result};
use crate::model::validate::{suggest, Field, Kind, CASE_SCHEMA};

/// One step of a [`KeyPath`]: a table key or a 0-based index into an array of tables.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Seg {
    Key(String),
    Index(usize),
}

/// A path to a key of a case document, written `pedestal[0].support.kb1`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct KeyPath(pub Vec<Seg>);

impl KeyPath {
    /// The document root (the empty path).
    pub fn root() -> Self {
        KeyPath(Vec::new())
    }

    /// This path extended by a table key.
    pub fn key(&self, key: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Key(key.to_string()));
        p
    }

    /// This path extended by an index into an array of tables.
    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Index(i));
        p
    }

    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }

    /// True if `self` is `other` or one of its ancestors.
    pub fn is_prefix_of(&self, other: &KeyPath) -> bool {
        self.0.len() <= other.0.len() && self.0 == other.0[..self.0.len()]
    }

    /// The path made of the first `n` steps.
    pub fn truncated(&self, n: usize) -> KeyPath {
        KeyPath(self.0[..n.min(self.0.len())].to_vec())
    }

    /// Parses `a.b[2].c`. Keys are bare TOML keys (`A-Za-z0-9_-`); indices are decimal.
    pub fn parse(text: &str) -> std::result::Result<KeyPath, String> {
        let mut segs = Vec::new();
        let mut chars = text.trim().chars().peekable();
        loop {
            let mut key = String::new();
            while let Some(&c) = chars.peek() {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    key.push(c);
                    chars.next();
                } else {
                    break;
                }
            }
            if key.is_empty() {
                return Err(match chars.peek() {
                    Some(c) => format!("bad path `{text}`: expected a key name, found `{c}`"),
                    None => format!("bad path `{text}`: expected a key name at the end"),
                });
            }
            segs.push(Seg::Key(key));
            while chars.peek() == Some(&'[') {
                chars.next();
                let mut digits = String::new();
                while let Some(&c) = chars.peek() {
                    if c.is_ascii_digit() {
                        digits.push(c);
                        chars.next();
                    } else {
                        break;
                    }
                }
                if chars.next() != Some(']') || digits.is_empty() {
                    return Err(format!(
                        "bad path `{text}`: an index is written `[0]`, `[1]`, … (0-based)"
                    ));
                }
                let i = digits
                    .parse::<usize>()
                    .map_err(|_| format!("bad path `{text}`: index `{digits}` is too large"))?;
                segs.push(Seg::Index(i));
            }
            match chars.next() {
                None => break,
                Some('.') => continue,
                Some(c) => {
                    return Err(format!(
                        "bad path `{text}`: unexpected `{c}` (keys are joined by `.`)"
                    ))
                }
            }
        }
        Ok(KeyPath(segs))
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for s in &self.0 {
            match s {
                Seg::Key(k) => {
                    if !first {
                        f.write_str(".")?;
                    }
                    f.write_str(k)?;
                }
                Seg::Index(i) => write!(f, "[{i}]")?,
            }
            first = false;
        }
        Ok(())
    }
}

/// Splits `PATH=VALUE` at the first `=`.
fn split_spec(spec: &str) -> std::result::Result<(KeyPath, &str), String> {
    let Some((path, value)) = spec.split_once('=') else {
        return Err("expected PATH=VALUE, e.g. `pedestal[0].support.kb1=2e4`".to_string());
    };
    let path = KeyPath::parse(path)?;
    let value = value.trim();
    if value.is_empty() {
        return Err(format!("key `{path}`: missing value after `=`"));
    }
    Ok((path, value))
}

/// Parses the VALUE of an override for a key of kind `kind`.
fn parse_value(raw: &str, kind: Kind, path: &KeyPath) -> std::result::Result<Value, String> {
    match raw.parse::<Value>() {
        Ok(mut v) => {
            v.decor_mut().clear();
            Ok(v)
        }
        Err(_) if matches!(kind, Kind::Text | Kind::Choice(_)) => Ok(Value::from(raw)),
        Err(_) if unit_suffix(raw).is_some() => Err(format!(
            "key `{path}`: `{raw}`: numbers carry no units here; the case is in SI units \
             (m, kg, N/m, N·s/m, Pa·s, r/min for speeds): write `{}`",
            unit_suffix(raw).unwrap_or_default()
        )),
        Err(e) => Err(format!(
            "key `{path}`: `{raw}` is not a TOML value (a number such as 2e4 or inf, \
             true/false, a \"string\"): {}",
            e.message().trim()
        )),
    }
}

/// The number of a value written with a unit after it (`2e4N`, `12 mm`, `0.5kg`), if `raw` is
/// one: its longest numeric prefix, when what follows is letters (a unit), not more digits.
pub(crate) fn unit_suffix(raw: &str) -> Option<&str> {
    let raw = raw.trim();
    let split = (1..=raw.len())
        .rev()
        .filter(|&i| raw.is_char_boundary(i))
        .find(|&i| raw[..i].trim_end().parse::<f64>().is_ok())?;
    let (num, rest) = raw.split_at(split);
    let rest = rest.trim_start();
    let starts_with_unit = rest
        .chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == 'µ' || c == '/' || c == '%');
    (starts_with_unit && !rest.is_empty()).then_some(num.trim_end())
}

/// Applies one `PATH=VALUE` override to `doc`, checking the path against the schema.
///
/// Errors are [`Error::Input`] messages of the form ``--set PATH=VALUE: key `PATH`: what``.
/// The value's type is not checked here; [`crate::model::load::CaseSource::case`] does that for
/// the whole document. Sweeps clone a base document and call this once per changed parameter.
pub fn apply_override(doc: &mut DocumentMut, spec: &str) -> Result<()> {
    apply_override_path(doc, spec).map(|_| ())
}

/// As [`apply_override`], returning the path that was set.
pub(crate) fn apply_override_path(doc: &mut DocumentMut, spec: &str) -> Result<KeyPath> {
    set_in(doc, spec).map_err(|m| Error::input(format!("--set {}: {m}", spec.trim())))
}

fn set_in(doc: &mut DocumentMut, spec: &str) -> std::result::Result<KeyPath, String> {
    let (path, raw) = split_spec(spec)?;
    // Group the path into (key, optional index) steps.
    let mut steps: Vec<(String, Option<usize>)> = Vec::new();
    for s in &path.0 {
        match s {
            Seg::Key(k) => steps.push((k.clone(), None)),
            Seg::Index(i) => {
                let last = steps.last_mut().expect("a parsed path starts with a key");
                if last.1.is_some() {
                    return Err(format!(
                        "key `{path}`: nested indices are not in the schema"
                    ));
                }
                last.1 = Some(*i);
            }
        }
    }

    let mut table: &mut dyn TableLike = doc.as_table_mut();
    let mut fields: &[Field] = CASE_SCHEMA;
    let mut walked = KeyPath::root();
    let n = steps.len();
    for (step, (key, idx)) in steps.into_iter().enumerate() {
        let last = step + 1 == n;
        let here = walked.key(&key);
        let Some(field) = fields.iter().find(|f| f.key == key) else {
            let valid: Vec<&str> = fields.iter().map(|f| f.key).collect();
            let hint = match suggest(&key, valid.iter().copied()) {
                Some(s) => format!("; did you mean `{s}`?"),
                None => String::new(),
            };
            return Err(format!(
                "key `{here}`: unknown key{hint} (valid here: {})",
                valid.join(", ")
            ));
        };
        let kind = match field.kind {
            Kind::TaggedTables(tagged) => {
                match idx.and_then(|i| table.get(&key).and_then(|t| entry(t, i))) {
                    // The keys of an existing entry are those of its variant.
                    Some(entry) => Kind::Tables(
                        tagged
                            .fields_of(entry)
                            .map_err(|m| format!("key `{}`: {m}", here.index(idx.unwrap_or(0))))?,
                    ),
                    None => Kind::Tables(tagged.variants[0].1),
                }
            }
            k => k,
        };
        match (kind, idx) {
            (Kind::Tables(sub), Some(i)) => {
                let len = table.get(&key).map(entries_len).unwrap_or(0);
                if i >= len {
                    return Err(format!(
                        "key `{}`: no such entry: the case has {len} [[{key}]] entr{} \
                         (indices are 0-based{})",
                        here.index(i),
                        if len == 1 { "y" } else { "ies" },
                        if len > 0 {
                            format!(", 0..={}", len - 1)
                        } else {
                            String::new()
                        }
                    ));
                }
                if last {
                    return Err(format!(
                        "key `{}`: is a whole [[{key}]] entry; set one of its keys, e.g. `{}.{}`",
                        here.index(i),
                        here.index(i),
                        sub[0].key
                    ));
                }
                let item = table.get_mut(&key).expect("length checked above");
                table = entry_mut(item, i).ok_or_else(|| {
                    format!(
                        "key `{}`: entry is not a table, cannot set keys in it",
                        here.index(i)
                    )
                })?;
                fields = sub;
                walked = here.index(i);
            }
            (Kind::Tables(sub), None) => {
                return Err(format!(
                    "key `{here}`: is an array of tables; give an index, e.g. `{key}[0].{}`",
                    sub[0].key
                ));
            }
            (_, Some(_)) => {
                return Err(format!(
                    "key `{here}`: is not an array of tables; remove the `[…]` index"
                ));
            }
            (Kind::Table(sub), None) if !last => {
                match table.get(&key) {
                    None => {
                        table.insert(&key, Item::Table(toml_edit::Table::new()));
                    }
                    Some(item) if item.is_table_like() => {}
                    Some(_) => {
                        return Err(format!(
                            "key `{here}`: is not a table in the file, cannot set keys in it"
                        ))
                    }
                }
                table = table
                    .get_mut(&key)
                    .and_then(Item::as_table_like_mut)
                    .expect("ensured above");
                fields = sub;
                walked = here;
            }
            (kind, None) if !last => {
                let _ = kind;
                return Err(format!(
                    "key `{here}`: is a single value, not a table; nothing below it to set"
                ));
            }
            (kind, None) => {
                let value = parse_value(raw, kind, &here)?;
                if let Kind::Table(_) = kind {
                    if !value.is_inline_table() {
                        return Err(format!(
                            "key `{here}`: is a table; set one of its keys, \
                             or give an inline table `{{ … }}`"
                        ));
                    }
                }
                match table.get_mut(&key) {
                    Some(Item::Value(old)) => {
                        let decor = old.decor().clone();
                        *old = value;
                        *old.decor_mut() = decor;
                    }
                    Some(item) => *item = Item::Value(value),
                    None => {
                        table.insert(&key, Item::Value(value));
                    }
                }
                return Ok(here);
            }
        }
    }
    unreachable!("the last step returns or errs")
}

/// Number of entries of an array of tables (`[[x]]` or `x = [{…}, …]`).
fn entries_len(item: &Item) -> usize {
    match item {
        Item::ArrayOfTables(a) => a.len(),
        Item::Value(Value::Array(a)) => a.len(),
        _ => 0,
    }
}

fn entry_mut(item: &mut Item, i: usize) -> Option<&mut dyn TableLike> {
    match item {
        Item::ArrayOfTables(a) => a.get_mut(i).map(|t| t as &mut dyn TableLike),
        Item::Value(Value::Array(a)) => a
            .get_mut(i)
            .and_then(Value::as_inline_table_mut)
            .map(|t| t as &mut dyn TableLike),
        _ => None,
    }
}

fn entry(item: &Item, i: usize) -> Option<&dyn TableLike> {
    match item {
        Item::ArrayOfTables(a) => a.get(i).map(|t| t as &dyn TableLike),
        Item::Value(Value::Array(a)) => a
            .get(i)
            .and_then(Value::as_inline_table)
            .map(|t| t as &dyn TableLike),
        _ => None,
    }
}

/// The item at `path` in `root`, if present.
pub(crate) fn item_at<'a>(root: &'a dyn TableLike, path: &KeyPath) -> Option<&'a Item> {
    let mut table = root;
    let mut item: Option<&Item> = None;
    let mut segs = path.0.iter().peekable();
    while let Some(seg) = segs.next() {
        match seg {
            Seg::Key(k) => {
                if let Some(it) = item {
                    table = it.as_table_like()?;
                }
                item = Some(table.get(k)?);
            }
            Seg::Index(i) => {
                let t = entry(item?, *i)?;
                segs.peek()?; // a whole entry is not a value
                table = t;
                item = None;
            }
        }
    }
    item
}

/// Reads a numeric parameter (`pedestal[0].support.kb1`) from a case document: floats and
/// integers as `f64`; `None` if the path is malformed, absent or not a number.
pub fn case_value(doc: &DocumentMut, path: &str) -> Option<f64> {
    let path = KeyPath::parse(path).ok()?;
    let v = item_at(doc.as_table(), &path)?.as_value()?;
    match v {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_round_trip() {
        for p in [
            "speed_rpm",
            "disc[1].mass",
            "pedestal[0].support.kb1",
            "a[0][1]",
        ] {
            assert_eq!(KeyPath::parse(p).unwrap().to_string(), p);
        }
        for bad in ["", "a.", ".a", "a[x]", "a[0", "a b", "a]"] {
            assert!(KeyPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn set_creates_and_replaces() {
        let mut doc: DocumentMut = "[[disc]]\nnode = 2\nmass = 1.0 # kg\n".parse().unwrap();
        apply_override(&mut doc, "disc[0].mass=3").unwrap();
        apply_override(&mut doc, "gravity.enabled=false").unwrap();
        apply_override(&mut doc, "damping.rayleigh.xi1=0.1").unwrap();
        apply_override(&mut doc, "name=rig").unwrap();
        assert_eq!(case_value(&doc, "disc[0].mass"), Some(3.0));
        assert_eq!(case_value(&doc, "damping.rayleigh.xi1"), Some(0.1));
        let text = doc.to_string();
        assert!(text.contains("mass = 3 # kg"), "{text}");
        assert!(text.contains("enabled = false"), "{text}");
        assert!(text.contains("name = \"rig\""), "{text}");
    }

    #[test]
    fn set_rejects_bad_paths() {
        let mut doc: DocumentMut = "[[disc]]\nnode = 2\nmass = 1.0\n".parse().unwrap();
        let e = |s: &str, doc: &mut DocumentMut| apply_override(doc, s).unwrap_err().to_string();
        assert!(e("disc[1].mass=2", &mut doc).contains("no such entry"));
        assert!(e("disc[0].mas=2", &mut doc).contains("did you mean `mass`"));
        assert!(e("disc.mass=2", &mut doc).contains("give an index"));
        assert!(e("gravity[0].g=2", &mut doc).contains("not an array of tables"));
        assert!(e("speed_rpm.x=2", &mut doc).contains("single value"));
        assert!(e("disc[0].mass", &mut doc).contains("PATH=VALUE"));
        assert!(e("disc[0].mass=", &mut doc).contains("missing value"));
        assert!(e("disc[0].mass=abc", &mut doc).contains("not a TOML value"));
        let m = e("disc[0].mass=2e4N", &mut doc);
        assert!(
            m.contains("numbers carry no units") && m.contains("write `2e4`"),
            "{m}"
        );
        let m = e("disc[0].mass=12 kg", &mut doc);
        assert!(m.contains("write `12`"), "{m}");
    }
}
