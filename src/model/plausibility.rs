//! Plausibility warnings for a case that is valid but probably not what its author meant.
//!
//! The case file is in SI units. A geometry typed in millimetres (`od = 12`, `length = 50`)
//! passes every schema and physics check — it is a perfectly valid 12 m shaft — and then runs
//! silently with absurd critical speeds. These checks never block a run; the CLI prints them on
//! stderr. Thresholds are far outside machine practice, so a real rotor does not trip them:
//! the largest turbine-generator shafts are about 1.5 m in diameter and 60 m long in all, and
//! a disc is never smaller than the shaft it sits on.

use crate::model::case::Case;

/// Largest shaft diameter (m) accepted without a warning.
const MAX_SHAFT_OD: f64 = 2.0;
/// Largest total shaft length (m) accepted without a warning.
const MAX_SHAFT_LENGTH: f64 = 80.0;
/// Largest disc diameter (m) accepted without a warning.
const MAX_DISC_OD: f64 = 6.0;

/// Warnings for `case`, one sentence each (empty when nothing looks odd).
pub fn warnings(case: &Case) -> Vec<String> {
    let mut out = Vec::new();
    let mm = "the case file takes SI units (m): were millimetres typed?";
    let widest = case.shaft.iter().map(|r| r.od).fold(0.0, f64::max);
    if widest > MAX_SHAFT_OD {
        out.push(format!(
            "shaft outer diameter {widest} m is larger than any machine shaft ({MAX_SHAFT_OD} m); {mm}"
        ));
    }
    let length: f64 = case.shaft.iter().map(|r| r.length * r.n as f64).sum();
    if length > MAX_SHAFT_LENGTH {
        out.push(format!(
            "the shaft is {length} m long in all, longer than any machine rotor \
             ({MAX_SHAFT_LENGTH} m); {mm}"
        ));
    }
    for (i, d) in case.disc.iter().enumerate() {
        let Some(od) = d.od else { continue };
        if od > MAX_DISC_OD {
            out.push(format!(
                "disc[{i}] at node {}: outer diameter {od} m is larger than any machine disc \
                 ({MAX_DISC_OD} m); {mm}",
                d.node
            ));
        }
        if let Some(shaft_od) = shaft_od_at(case, d.node) {
            if od <= shaft_od {
                out.push(format!(
                    "disc[{i}] at node {}: outer diameter {od} m is not larger than the shaft's \
                     {shaft_od} m there; a disc is bigger than its shaft",
                    d.node
                ));
            }
        }
    }
    for (i, f) in case.fault.iter().enumerate() {
        let crate::fault::FaultSpec::Rub(r) = f else {
            continue;
        };
        if let Some(radius) = r.contact_radius(case) {
            if r.clearance > radius {
                out.push(format!(
                    "fault[{i}] (rub) at node {}: clearance {} m is larger than the rotor's radius                      there ({radius} m), wider than any orbit the shaft could make; {mm}",
                    r.node, r.clearance
                ));
            }
        }
    }
    out
}

/// The largest outer diameter of the shaft elements meeting at `node` (1-based).
pub(crate) fn shaft_od_at(case: &Case, node: usize) -> Option<f64> {
    let mut left_node = 1;
    let mut found: Option<f64> = None;
    for row in &case.shaft {
        let right_node = left_node + row.n;
        if (left_node..=right_node).contains(&node) {
            found = Some(found.map_or(row.od, |f: f64| f.max(row.od)));
        }
        left_node = right_node;
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load::load_case_str;

    const CASE: &str = r#"
[[material]]
name = "steel"
E = 2.1e11
rho = 7800.0
nu = 0.3
[[shaft]]
length = 0.05
od = 0.012
material = "steel"
n = 4
[[disc]]
node = 3
od = 0.1
width = 0.02
material = "steel"
[[bearing]]
node = 1
kyy = 1e7
kzz = 1e7
[[bearing]]
node = 5
kyy = 1e7
kzz = 1e7
"#;

    #[test]
    fn an_si_case_has_no_warnings() {
        let case = load_case_str(CASE, "t.toml", &[]).unwrap();
        assert!(warnings(&case).is_empty(), "{:?}", warnings(&case));
    }

    #[test]
    fn a_rub_clearance_wider_than_the_rotor_is_caught() {
        let rub = "\n[[fault]]\ntype = \"rub\"\nnode = 3\nclearance = 1e-4\nstiffness = 1e7\n";
        let text = format!("{CASE}{rub}");
        let case = load_case_str(&text, "t.toml", &[]).unwrap();
        assert!(warnings(&case).is_empty(), "{:?}", warnings(&case));
        // 0.2 m at the Ø0.1 m disc (radius 0.05 m); at node 2 the Ø12 mm shaft's 6 mm.
        for (set, radius) in [
            ("fault[0].clearance=0.2", "0.05 m"),
            ("fault[0].node=2", "0.006 m"),
        ] {
            let sets = [set.to_string(), "fault[0].clearance=0.03".to_string()];
            let sets = if set.contains("node") {
                &sets[..]
            } else {
                &sets[..1]
            };
            let case = load_case_str(&text, "t.toml", sets).unwrap();
            let w = warnings(&case);
            assert!(
                w.iter()
                    .any(|m| m.contains("fault[0] (rub)") && m.contains(radius)),
                "{w:?}"
            );
        }
    }

    #[test]
    fn millimetres_are_caught() {
        let sets = [
            "shaft[0].od=12".to_string(),
            "shaft[0].length=50".to_string(),
        ];
        let case = load_case_str(CASE, "t.toml", &sets).unwrap();
        let w = warnings(&case);
        assert!(
            w.iter().any(|m| m.contains("shaft outer diameter 12 m")),
            "{w:?}"
        );
        assert!(w.iter().any(|m| m.contains("200 m long")), "{w:?}");
        // The 0.1 m disc now sits on a 12 m shaft.
        assert!(
            w.iter().any(|m| m.contains("not larger than the shaft")),
            "{w:?}"
        );
    }
}
