//! The store's exact JSON parser against `serde_json`, and the bit-exact float round trip
//! that `serde_json`'s own parser (without `float_roundtrip`) does not give.

use proptest::prelude::*;
use rotorfault::sweep::json::parse_exact;
use serde_json::json;

#[test]
fn parses_what_serde_json_writes() {
    let v = json!({
        "a": [1, -2, 18446744073709551615u64, -9223372036854775808i64, 0.5, -1.25e-300, 1e300],
        "s": "quote \" backslash \\ slash / tab \t nl \n cr \r ctl \u{1} é ∞ 𝄞",
        "n": null, "t": true, "f": false, "e": {}, "l": [], "nested": {"x": [[{"y": [0]}]]}
    });
    for text in [v.to_string(), serde_json::to_string_pretty(&v).unwrap()] {
        assert_eq!(parse_exact(&text).unwrap(), v, "{text}");
    }
    assert_eq!(
        parse_exact(r#" "\u00e9\ud834\udd1e\/\b\f" "#).unwrap(),
        json!("é𝄞/\u{8}\u{c}")
    );
}

#[test]
fn rejects_malformed_text() {
    for bad in [
        "",
        "{",
        "[1,]",
        "{\"a\":1,}",
        "01",
        "1.",
        ".5",
        "1e",
        "-",
        "+1",
        "tru",
        "nul",
        "\"abc",
        "\"\\x\"",
        "\"\\ud834\"",
        "\"a\u{1}b\"",
        "{1:2}",
        "[1 2]",
        "1 2",
        "1e400",
        "NaN",
        "Infinity",
    ] {
        assert!(parse_exact(bad).is_err(), "{bad:?} was accepted");
    }
    let deep = "[".repeat(200) + &"]".repeat(200);
    assert!(parse_exact(&deep)
        .unwrap_err()
        .contains("nested too deeply"));
}

#[test]
fn serde_json_round_trips_this_double_too() {
    // The store has its own exact parser because serde_json's default one brought this double
    // back one ulp off. Since session 7 serde_json is built with `float_roundtrip`
    // (Cargo.toml), so both are exact; the store keeps its parser (it owes nothing to a
    // feature flag), and this test notices if the feature is ever dropped.
    let x = 1.0715660391465826e-75_f64;
    let text = serde_json::to_string(&x).unwrap();
    let via_serde: f64 = serde_json::from_str(&text).unwrap();
    let exact = parse_exact(&text).unwrap().as_f64().unwrap();
    assert_eq!(exact.to_bits(), x.to_bits());
    assert_eq!(via_serde.to_bits(), x.to_bits());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]
    #[test]
    fn every_finite_double_round_trips_bit_for_bit(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        prop_assume!(x.is_finite());
        let text = serde_json::to_string(&json!({"x": x, "v": [x, -x]})).unwrap();
        let v = parse_exact(&text).unwrap();
        prop_assert_eq!(v["x"].as_f64().unwrap().to_bits(), x.to_bits());
        prop_assert_eq!(v["v"][1].as_f64().unwrap().to_bits(), (-x).to_bits());
    }
}
