//! Loading a case file: read, apply `--set` overrides, check the schema, deserialize, check the
//! physics. Every problem becomes one line
//!
//! ```text
//! FILE:LINE:COL: key `pedestal[0].support.kb1`: must be non-negative, got -5
//! --set pedestal[0].mass=-1: key `pedestal[0].mass`: must be positive, got -1
//! ```
//!
//! LINE and COL (1-based, COL counted in characters) point at the offending key in the file, or,
//! for a missing key, at the header of the table that lacks it. A problem in a value that came
//! from an override names the override instead. A problem with no place in the file (a missing
//! top-level key) is written `FILE: key `shaft`: …`.
//!
//! All problems of the first failing stage are reported, one per line (at most
//! [`MAX_REPORTED`]): TOML syntax (the first error only), then the schema (unknown keys with a
//! "did you mean", wrong types, missing required keys, non-finite numbers), then the physics
//! ([`crate::model::validate::check_case`]). A later stage runs only if the earlier ones passed.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use toml_edit::{DocumentMut, Item, TableLike, Value};

use crate::error::{Error, Result};
use crate::model::case::Case;
use crate::model::overrides::{apply_override_path, case_value, unit_suffix, KeyPath};
use crate::model::validate::{check_case, check_structure, Issue, CASE_SCHEMA};

/// At most this many problems are listed in one error; the rest are counted.
pub const MAX_REPORTED: usize = 20;

/// Reads, overrides, checks and deserializes a case file.
///
/// `overrides` are `PATH=VALUE` strings as given to `--set`, applied in order (a later one wins).
pub fn load_case(path: &Path, overrides: &[String]) -> Result<Case> {
    let mut src = CaseSource::from_file(path)?;
    for o in overrides {
        src.set(o)?;
    }
    src.case()
}

/// As [`load_case`], from text; `name` stands for the file name in messages.
pub fn load_case_str(text: &str, name: &str, overrides: &[String]) -> Result<Case> {
    let mut src = CaseSource::from_str(text, name)?;
    for o in overrides {
        src.set(o)?;
    }
    src.case()
}

/// A parsed case document with the positions of its keys in the original file, ready to take
/// overrides and to be turned into a checked [`Case`].
///
/// Cloning is cheap enough for a sweep (the document is cloned, the position index shared):
///
/// ```no_run
/// # use rotorfault::model::load::CaseSource;
/// let base = CaseSource::from_file("cases/ma2013.toml".as_ref())?;
/// for kb1 in [2e4, 2e5, 2e6] {
///     let mut point = base.clone();
///     point.set(&format!("pedestal[0].support.kb1={kb1:e}"))?;
///     let case = point.case()?;
///     # let _ = case;
/// }
/// # Ok::<(), rotorfault::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct CaseSource {
    name: String,
    text: Arc<str>,
    doc: DocumentMut,
    index: Arc<PositionIndex>,
    /// Paths set by overrides, with the flag and override text (`--set PATH=VALUE`), in order.
    overrides: Vec<(KeyPath, String)>,
}

impl CaseSource {
    /// Reads and parses `path` (TOML syntax only; the schema is checked by [`Self::case`]).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&text, &path.display().to_string())
    }

    /// Parses `text`; `name` stands for the file name in messages.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str, name: &str) -> Result<Self> {
        let lines = LineIndex::new(text);
        let spanned = toml_edit::Document::parse(text.to_string()).map_err(|e| {
            let at = e
                .span()
                .map(|s| {
                    let (l, c) = lines.line_col(text, s.start);
                    format!(":{l}:{c}")
                })
                .unwrap_or_default();
            let hint = e
                .span()
                .and_then(|s| unit_hint(text, s.start))
                .unwrap_or_default();
            Error::input(format!(
                "{name}{at}: TOML syntax error: {}{hint}",
                one_line(e.message())
            ))
        })?;
        let mut index = PositionIndex::default();
        index.record_table(spanned.as_table(), &KeyPath::root(), text, &lines);
        Ok(CaseSource {
            name: name.to_string(),
            text: Arc::from(text),
            doc: spanned.into_mut(),
            index: Arc::new(index),
            overrides: Vec::new(),
        })
    }

    /// Applies one `--set PATH=VALUE` override (see [`crate::model::overrides`]).
    pub fn set(&mut self, spec: &str) -> Result<()> {
        self.set_from("--set", spec)
    }

    /// As [`Self::set`], for a value that came from command-line flag `flag` (e.g. a sweep's
    /// `--param`): messages about it then name that flag, so the user looks in the right place.
    pub fn set_from(&mut self, flag: &str, spec: &str) -> Result<()> {
        let path = apply_override_path(&mut self.doc, spec).map_err(|e| match e {
            Error::Input(m) if flag != "--set" => Error::Input(match m.strip_prefix("--set ") {
                Some(rest) => format!("{flag} {rest}"),
                None => m,
            }),
            other => other,
        })?;
        self.overrides
            .push((path, format!("{flag} {}", spec.trim())));
        Ok(())
    }

    /// The document, overrides applied.
    pub fn document(&self) -> &DocumentMut {
        &self.doc
    }

    /// The name used for the file in messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A numeric parameter of the document (see [`case_value`]).
    pub fn value(&self, path: &str) -> Option<f64> {
        case_value(&self.doc, path)
    }

    /// Checks the schema, deserializes and checks the physics.
    pub fn case(&self) -> Result<Case> {
        let mut issues = Vec::new();
        check_structure(
            self.doc.as_table(),
            CASE_SCHEMA,
            &KeyPath::root(),
            &mut issues,
        );
        if !issues.is_empty() {
            return Err(self.report(&issues));
        }
        let case: Case = if self.overrides.is_empty() {
            toml::from_str(&self.text).map_err(|e| self.serde_error(&e, true))?
        } else {
            toml::from_str(&self.doc.to_string()).map_err(|e| self.serde_error(&e, false))?
        };
        let issues = check_case(&case);
        if !issues.is_empty() {
            return Err(self.report(&issues));
        }
        Ok(case)
    }

    /// A deserialization error the schema check did not foresee (it should not happen; kept
    /// as a safety net with the best position available).
    fn serde_error(&self, e: &toml::de::Error, original: bool) -> Error {
        let msg = one_line(e.message());
        match (original, e.span()) {
            (true, Some(span)) => {
                let lines = LineIndex::new(&self.text);
                let (l, c) = lines.line_col(&self.text, span.start);
                Error::input(format!("{}:{l}:{c}: {msg}", self.name))
            }
            _ => Error::input(format!("{} (with overrides): {msg}", self.name)),
        }
    }

    fn report(&self, issues: &[Issue]) -> Error {
        let mut lines: Vec<String> = issues
            .iter()
            .take(MAX_REPORTED)
            .map(|i| self.format_issue(i))
            .collect();
        if issues.len() > MAX_REPORTED {
            lines.push(format!(
                "{}: … and {} more problems",
                self.name,
                issues.len() - MAX_REPORTED
            ));
        }
        Error::input(lines.join("\n"))
    }

    /// One line for one issue: `FILE:LINE:COL: key `PATH`: what`.
    pub fn format_issue(&self, issue: &Issue) -> String {
        let key = if issue.path.is_root() {
            String::new()
        } else {
            format!("key `{}`: ", issue.path)
        };
        match self.locate(&issue.path) {
            Origin::File(l, c) => match self.sibling_override(&issue.path) {
                // The file's key may be fine alone: name the override that met it.
                Some(spec) => format!(
                    "{}:{l}:{c}: {key}{} (with {spec} in the same table)",
                    self.name, issue.message
                ),
                None => format!("{}:{l}:{c}: {key}{}", self.name, issue.message),
            },
            Origin::Override(spec) => format!("{spec}: {key}{}", issue.message),
            Origin::Nowhere => format!("{}: {key}{}", self.name, issue.message),
        }
    }

    /// The last override that set another key of the table holding `path`, if any.
    fn sibling_override(&self, path: &KeyPath) -> Option<&str> {
        if path.0.len() < 2 {
            return None;
        }
        let table = path.truncated(path.0.len() - 1);
        self.overrides
            .iter()
            .rev()
            .find(|(o, _)| table.is_prefix_of(o) && o != path)
            .map(|(_, spec)| spec.as_str())
    }

    /// Where a path's value came from: an override that set it (or one of its parents), an
    /// override that created the missing table it lives in, or its position in the file.
    fn locate(&self, path: &KeyPath) -> Origin<'_> {
        for (o, spec) in self.overrides.iter().rev() {
            if o.is_prefix_of(path) {
                return Origin::Override(spec);
            }
        }
        for n in (0..=path.0.len()).rev() {
            let q = path.truncated(n);
            if let Some(&(l, c)) = self.index.positions.get(&q) {
                if n < path.0.len() {
                    // The rest of the path is absent from the file: did an override create it?
                    let created = path.truncated(n + 1);
                    for (o, spec) in self.overrides.iter().rev() {
                        if created.is_prefix_of(o) {
                            return Origin::Override(spec);
                        }
                    }
                }
                return Origin::File(l, c);
            }
            if n == 0 {
                break;
            }
        }
        let first = path.truncated(1);
        for (o, spec) in self.overrides.iter().rev() {
            if !first.is_root() && first.is_prefix_of(o) {
                return Origin::Override(spec);
            }
        }
        Origin::Nowhere
    }
}

enum Origin<'a> {
    File(usize, usize),
    Override(&'a str),
    Nowhere,
}

/// A hint for a syntax error on a line such as `kb1 = 2e4N`: a number written with a unit.
fn unit_hint(text: &str, at: usize) -> Option<String> {
    let start = text[..at.min(text.len())].rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].lines().next()?;
    let value = line.split_once('=')?.1;
    let value = value.split('#').next()?.trim();
    let num = unit_suffix(value)?;
    Some(format!(
        "; numbers carry no units here: the case is in SI units (m, kg, N/m, N·s/m, Pa·s, \
         r/min for speeds): write `{num}`"
    ))
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Byte offsets of line starts, for 1-based line/column (columns counted in characters).
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    fn line_col(&self, text: &str, offset: usize) -> (usize, usize) {
        let offset = offset.min(text.len());
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let col = text.as_bytes()[start..offset]
            .iter()
            .filter(|&&b| (b & 0xC0) != 0x80)
            .count()
            + 1;
        (line, col)
    }
}

/// 1-based (line, column) of every key, table header and array-of-tables entry of the file.
#[derive(Debug, Default)]
struct PositionIndex {
    positions: HashMap<KeyPath, (usize, usize)>,
}

impl PositionIndex {
    fn put(
        &mut self,
        path: KeyPath,
        span: Option<std::ops::Range<usize>>,
        text: &str,
        li: &LineIndex,
    ) {
        if let Some(s) = span {
            self.positions
                .entry(path)
                .or_insert_with(|| li.line_col(text, s.start));
        }
    }

    fn record_table(&mut self, table: &dyn TableLike, path: &KeyPath, text: &str, li: &LineIndex) {
        for (key, item) in table.iter() {
            let here = path.key(key);
            // A table is best located by its (first) `[header]`; anything else by its key.
            match item {
                Item::Table(t) => self.put(here.clone(), t.span(), text, li),
                Item::ArrayOfTables(a) => {
                    self.put(here.clone(), a.get(0).and_then(|t| t.span()), text, li)
                }
                _ => {}
            }
            let key_span = table.get_key_value(key).and_then(|(k, _)| k.span());
            self.put(here.clone(), key_span, text, li);
            match item {
                Item::Table(t) => self.record_table(t, &here, text, li),
                Item::ArrayOfTables(a) => {
                    for (i, t) in a.iter().enumerate() {
                        self.put(here.index(i), t.span(), text, li);
                        self.record_table(t, &here.index(i), text, li);
                    }
                }
                Item::Value(Value::InlineTable(t)) => self.record_table(t, &here, text, li),
                Item::Value(Value::Array(a)) => {
                    for (i, v) in a.iter().enumerate() {
                        self.put(here.index(i), v.span(), text, li);
                        if let Some(t) = v.as_inline_table() {
                            self.record_table(t, &here.index(i), text, li);
                        }
                    }
                }
                _ => {}
            }
        }
    }
}
