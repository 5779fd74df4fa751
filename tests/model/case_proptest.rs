//! Fuzzing the loader: mutations of the good reference case, and random overrides, must give
//! `Ok` or an `Err` with a non-empty message per line — never a panic.

use proptest::prelude::*;
use proptest::sample::Index;

use rotorfault::model::load::load_case_str;

const BASE: &str = include_str!("../bad_inputs/good_base.toml");

#[derive(Debug, Clone)]
enum Mutation {
    Delete(Index),
    Duplicate(Index),
    Swap(Index),
    Insert(Index, char),
    ReplaceNumber(Index, String),
    DropLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:e}")),
        any::<i64>().prop_map(|v| v.to_string()),
        (-1e3..1e3f64).prop_map(|v| format!("{v}")),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("nan".to_string()),
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("99999999999999999999".to_string()),
        Just("1e400".to_string()),
        Just("\"7\"".to_string()),
        Just("true".to_string()),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        // Weighted towards mutations that keep the TOML parseable, so that the schema and
        // physics checks are exercised, not only the parser.
        1 => any::<Index>().prop_map(Mutation::Delete),
        1 => any::<Index>().prop_map(Mutation::Duplicate),
        1 => any::<Index>().prop_map(Mutation::Swap),
        1 => (
            any::<Index>(),
            prop::sample::select(vec![
                '[', ']', '{', '}', '=', '"', '.', ',', '#', '\n', '-', '+', 'e', '0', '9', 'x',
                ' ', 'é', '\'',
            ])
        )
            .prop_map(|(i, c)| Mutation::Insert(i, c)),
        8 => (any::<Index>(), number()).prop_map(|(i, n)| Mutation::ReplaceNumber(i, n)),
        3 => any::<Index>().prop_map(Mutation::DropLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
    ]
}

/// Spans of numbers in the text (a run of number characters after `= ` or `, `).
fn number_spans(chars: &[char]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start_ok = i > 0 && (chars[i - 1] == ' ' || chars[i - 1] == '=');
        if start_ok && (c.is_ascii_digit() || c == '-' || c == 'i') {
            let s = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || "+-.".contains(chars[i]))
            {
                i += 1;
            }
            spans.push((s, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    if chars.is_empty() {
        return String::new();
    }
    match m {
        Mutation::Delete(i) => {
            chars.remove(i.index(chars.len()));
        }
        Mutation::Duplicate(i) => {
            let k = i.index(chars.len());
            chars.insert(k, chars[k]);
        }
        Mutation::Swap(i) => {
            let k = i.index(chars.len());
            if k + 1 < chars.len() {
                chars.swap(k, k + 1);
            }
        }
        Mutation::Insert(i, c) => {
            let k = i.index(chars.len() + 1);
            chars.insert(k, *c);
        }
        Mutation::ReplaceNumber(i, n) => {
            let spans = number_spans(&chars);
            if !spans.is_empty() {
                let (s, e) = spans[i.index(spans.len())];
                chars.splice(s..e, n.chars());
            }
        }
        Mutation::DropLine(i) | Mutation::DuplicateLine(i) | Mutation::SwapLines(i, _) => {
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            let k = i.index(lines.len());
            match m {
                Mutation::DropLine(_) => {
                    lines.remove(k);
                }
                Mutation::DuplicateLine(_) => {
                    let l = lines[k].clone();
                    lines.insert(k, l);
                }
                Mutation::SwapLines(_, j) => {
                    let j = j.index(lines.len());
                    lines.swap(k, j);
                }
                _ => unreachable!(),
            }
            return lines.join("\n");
        }
    }
    chars.into_iter().collect()
}

fn check_result(r: rotorfault::Result<rotorfault::model::case::Case>) -> Result<(), TestCaseError> {
    if let Err(e) = r {
        let msg = e.to_string();
        prop_assert!(!msg.trim().is_empty());
        for line in msg.lines() {
            prop_assert!(!line.trim().is_empty(), "empty line in {msg:?}");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn mutated_case_never_panics(ms in prop::collection::vec(mutation(), 1..6)) {
        let mut text = BASE.to_string();
        for m in &ms {
            text = apply(&text, m);
        }
        check_result(load_case_str(&text, "fuzz.toml", &[]))?;
    }

    #[test]
    fn random_overrides_never_panic(
        path in prop::sample::select(vec![
            "speed_rpm", "name", "disc[0].mass", "disc[1].mass", "disc[9].mass", "disc.mass",
            "pedestal[0].support.kb1", "pedestal[0].support", "pedestal[0]", "pedestal[0].dofs",
            "pedestal[0].support.law", "pedestal[0].support.model", "damping.rayleigh.xi1",
            "damping.rayleigh", "damping", "gravity.enabled", "gravity.g", "shaft[0].n",
            "bearing[1].to", "x.y.z", "material[0].E", "unbalance[1].node", "speed_rpm.x",
            "a[0][1]", "", "[0]", "disc[99999999999999999999999].mass",
        ]),
        value in prop_oneof![
            number(),
            Just("".to_string()),
            Just("full".to_string()),
            Just("[\"y\", \"z\"]".to_string()),
            Just("{ xi1 = 0.1 }".to_string()),
            Just("{ xi1 = 0.1, xi2 = 0.2 }".to_string()),
            Just("=".to_string()),
            Just("[[".to_string()),
            "[ -~]{0,12}",
        ],
    ) {
        let spec = format!("{path}={value}");
        check_result(load_case_str(BASE, "fuzz.toml", &[spec]))?;
    }
}

#[test]
fn base_is_good() {
    assert!(load_case_str(BASE, "base", &[]).is_ok());
}
