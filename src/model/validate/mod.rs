//! Checks of a case: the schema (keys, types, required keys, finite numbers) on the TOML
//! document, then the physics (signs, ranges, cross references) on the deserialized
//! [`Case`](crate::model::Case).
//!
//! Both checks return **all** the problems they find, as [`Issue`]s (a key path and what is
//! wrong); [`crate::model::load`] turns each into one line `FILE:LINE:COL: key `PATH`: what`.
//! The physics checks run only when the schema check found nothing, so a typo never cascades
//! into a list of follow-on errors.
//!
//! [`CASE_SCHEMA`] is the one list of valid keys: it mirrors the serde structs of
//! [`crate::model::case`] (a test checks it against serde's own list of fields, so the two cannot
//! drift apart) and drives unknown-key suggestions, type checks and `--set` path checks.
//!
//! Layout: [`schema`] (the key list and the structure check on the TOML document) and
//! `physics` (the checks on the deserialized case, [`check_case`]).

mod physics;
pub mod schema;

pub use physics::check_case;
pub use schema::*;

use crate::model::overrides::KeyPath;

/// The largest number of shaft elements accepted (a guard against a typo such as `n = 25000`
/// turning an overnight run into an out-of-memory failure).
pub const MAX_ELEMENTS: usize = 10_000;

/// One problem found in a case: where (a key path) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    pub path: KeyPath,
    pub message: String,
}

impl Issue {
    pub(crate) fn new(path: KeyPath, message: impl Into<String>) -> Self {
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
/// ties), if it is close enough to be a plausible typo; else a candidate that is `word` with its
/// unit or qualifier left off (`speed` → `speed_rpm`, `phase` → `phase_deg`).
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let candidates: Vec<&'a str> = candidates.into_iter().collect();
    typo(word, candidates.iter().copied()).or_else(|| {
        let stem = format!("{}_", word.to_lowercase());
        let mut longer = candidates
            .iter()
            .copied()
            .filter(|c| word.len() >= 2 && c.to_lowercase().starts_with(&stem));
        // Only an unambiguous completion is a suggestion.
        match (longer.next(), longer.next()) {
            (Some(c), None) => Some(c),
            _ => None,
        }
    })
}

fn typo<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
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

/// `"a", "b"` for a message.
pub(crate) fn quoted(options: &[&str]) -> String {
    options
        .iter()
        .map(|o| format!("\"{o}\""))
        .collect::<Vec<_>>()
        .join(", ")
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
        // A key with its unit left off.
        let top = ["name", "speed_rpm", "material", "shaft", "disc"];
        assert_eq!(suggest("speed", top), Some("speed_rpm"));
        assert_eq!(
            suggest("phase", ["node", "mr", "phase_deg"]),
            Some("phase_deg")
        );
        // Ambiguous completions are no suggestion.
        assert_eq!(suggest("k", ["k_a", "k_b"]), None);
    }

    #[test]
    fn numbers_format() {
        assert_eq!(fmt_num(-5.0), "-5");
        assert_eq!(fmt_num(2e4), "20000");
        assert_eq!(fmt_num(1.56e-4), "1.56e-4");
        assert_eq!(fmt_num(2e8), "2e8");
    }
}
