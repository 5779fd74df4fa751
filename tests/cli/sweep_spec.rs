//! `--param` specs: syntax, values, lockstep, products, errors.

use proptest::prelude::*;
use rotorfault::sweep::{SweepSpec, Values};

fn values(flag: &str) -> Vec<f64> {
    let s = SweepSpec::parse(&[flag]).unwrap();
    assert_eq!(s.axes.len(), 1);
    s.axes[0].params[0].values.clone()
}

fn err(flags: &[&str]) -> String {
    let e = SweepSpec::parse(flags).unwrap_err();
    assert!(e.is_input(), "{e}");
    e.to_string()
}

#[test]
fn linear_values_are_the_decimals_they_denote() {
    let v = values("a=0:1:11");
    let want: Vec<f64> = (0..=10)
        .map(|k| format!("0.{k}").parse().unwrap())
        .collect();
    assert_eq!(&v[..10], &want[..10]);
    assert_eq!(v[10], 1.0);
    assert_eq!(
        values("speed_rpm=1000:9000:5"),
        [1000.0, 3000.0, 5000.0, 7000.0, 9000.0]
    );
}

#[test]
fn descending_and_single_values() {
    assert_eq!(
        values("lambda=8:0:9"),
        [8.0, 7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0]
    );
    assert_eq!(values("a=5:7:1"), [5.0]);
    assert_eq!(values("a=5:7:1:log"), [5.0]);
    assert_eq!(values("a=-1:1:3"), [-1.0, 0.0, 1.0]);
}

#[test]
fn log_values_hit_decades_and_octaves_exactly() {
    assert_eq!(
        values("k=2e8:2:9:log"),
        [2e8, 2e7, 2e6, 2e5, 2e4, 2e3, 2e2, 2e1, 2.0]
    );
    assert_eq!(
        values("c=2000:7.8125:9:log"),
        [2000.0, 1000.0, 500.0, 250.0, 125.0, 62.5, 31.25, 15.625, 7.8125]
    );
    assert_eq!(values("x=1:1000:4:log"), [1.0, 10.0, 100.0, 1000.0]);
    assert_eq!(values("x=1e-6:1e-3:4:log"), [1e-6, 1e-5, 1e-4, 1e-3]);
    // Not a whole number of decades or octaves: geometric to rounding.
    let v = values("x=1:3:5:log");
    assert_eq!((v[0], v[4]), (1.0, 3.0));
    let q = 3f64.powf(0.25);
    for k in 1..5 {
        assert!((v[k] / v[k - 1] - q).abs() < 1e-14, "{v:?}");
    }
}

#[test]
fn lockstep_reproduces_table_2() {
    let s = SweepSpec::parse(&[
        "pedestal[0].support.kb1=2e8:2:9:log, pedestal[0].support.cb1=2000:7.8125:9:log",
    ])
    .unwrap();
    assert_eq!(s.len(), 9);
    let pts = s.points();
    assert_eq!(pts.len(), 9);
    for (k, p) in pts.iter().enumerate() {
        let lambda = 8 - k as i32;
        assert_eq!(p.index, k);
        assert_eq!(p.grid, [k]);
        assert_eq!(p.params[0].0, "pedestal[0].support.kb1");
        assert_eq!(p.params[0].1, format!("2e{lambda}").parse::<f64>().unwrap());
        assert_eq!(p.params[1].0, "pedestal[0].support.cb1");
        assert_eq!(p.params[1].1, 2000.0 / 2f64.powi(k as i32));
        assert_eq!(p.get("pedestal[0].support.cb1"), Some(p.params[1].1));
    }
}

#[test]
fn lists_and_mixed_lockstep() {
    assert_eq!(
        values("pedestal[0].support.kb1=[2e4, 2e5,3]"),
        [2e4, 2e5, 3.0]
    );
    let s = SweepSpec::parse(&["disc[1].mass=[1,2,3],unbalance[0].phase_deg=0:180:3"]).unwrap();
    let p = s.points();
    assert_eq!(
        p[2].params,
        [
            ("disc[1].mass".into(), 3.0),
            ("unbalance[0].phase_deg".into(), 180.0)
        ]
    );
    assert!(matches!(s.axes[0].params[0].given, Values::List(_)));
}

#[test]
fn repeated_params_make_a_product_with_x_fastest() {
    let s = SweepSpec::parse(&[
        "speed_rpm=1000:3000:3",
        "pedestal[0].support.clearance=[1e-4,2e-4]",
    ])
    .unwrap();
    assert_eq!(s.shape(), [3, 2]);
    assert_eq!(s.paths(), ["speed_rpm", "pedestal[0].support.clearance"]);
    let p = s.points();
    assert_eq!(p.len(), 6);
    for (n, pt) in p.iter().enumerate() {
        let (i, j) = (n % 3, n / 3);
        assert_eq!(pt.grid, [i, j]);
        assert_eq!(pt.params[0].1, 1000.0 + 1000.0 * i as f64);
        assert_eq!(pt.params[1].1, [1e-4, 2e-4][j]);
    }
}

#[test]
fn canonical_text_ignores_spelling() {
    let a = SweepSpec::parse(&["a = 1e3:2000:3 , b=[1, 2.50,3]"]).unwrap();
    let b = SweepSpec::parse(&["a=1000:2e3:3,b=[1,2.5,3]"]).unwrap();
    assert_eq!(a.canonical(), b.canonical());
    assert_eq!(a.canonical(), ["a=1000:2000:3,b=[1,2.5,3]"]);
    let c = SweepSpec::parse(&["k=2e8:2:9:log"]).unwrap();
    assert_eq!(c.canonical(), ["k=200000000:2:9:log"]);
    // The canonical text parses to the same sweep.
    assert_eq!(SweepSpec::parse(&c.canonical()).unwrap(), c);
}

#[test]
fn overrides_parse_back_exactly() {
    let s = SweepSpec::parse(&["speed_rpm=[3000]", "x=[2.5e-5]", "y=[0.1]", "z=[1e20]"]).unwrap();
    let o = s.points()[0].overrides();
    assert_eq!(o, ["speed_rpm=3000", "x=2.5e-5", "y=1e-1", "z=1e20"]);
    for (text, (_, v)) in o.iter().zip(&s.points()[0].params) {
        let back: f64 = text.split_once('=').unwrap().1.parse().unwrap();
        assert_eq!(back, *v);
    }
}

#[test]
fn errors_name_the_flag_and_the_problem() {
    assert!(err(&[]).contains("at least one --param"));
    let cases: &[(&str, &str)] = &[
        ("speed_rpm", "expected PATH=START:STOP:COUNT"),
        ("speed_rpm=", "missing values"),
        ("speed_rpm=1:2", "expected START:STOP:COUNT"),
        ("speed_rpm=1:2:3:4:5", "expected START:STOP:COUNT"),
        ("speed_rpm=1:2:0", "COUNT must be at least 1"),
        ("speed_rpm=1:2:2.5", "COUNT `2.5` must be a whole number"),
        ("speed_rpm=1:2:-3", "COUNT `-3` must be a whole number"),
        ("speed_rpm=a:2:3", "START `a` is not a number"),
        ("speed_rpm=1:inf:3", "STOP `inf` must be finite"),
        (
            "speed_rpm=0:10:3:log",
            "log spacing needs START and STOP > 0",
        ),
        (
            "speed_rpm=1:-10:3:log",
            "log spacing needs START and STOP > 0",
        ),
        ("speed_rpm=1:10:3:lin", "unknown spacing `lin`"),
        ("speed_rpm=[]", "the value list is empty"),
        ("speed_rpm=[1,,2]", "list value `` is not a number"),
        ("speed_rpm=[1,2", "unbalanced `[`"),
        ("speed_rpm=1:2:3]", "unbalanced `]`"),
        ("speed_rpm=[1,nan]", "must be finite"),
        ("disc[x].mass=1:2:3", "bad path"),
        (
            "a=1:2:3,b=1:2:4",
            "same number of values: `a` has 3, `b` has 4",
        ),
        ("a=1:2:3,", "empty spec"),
    ];
    for (flag, want) in cases {
        let m = err(&[flag]);
        assert!(m.starts_with(&format!("--param {flag}:")), "{flag}: {m}");
        assert!(m.contains(want), "{flag}: {m}");
    }
    assert!(err(&["a=1:2:3", "a=[1]"]).contains("`a` is swept twice"));
    assert!(err(&["a=1:2:3,a=4:5:3"]).contains("`a` is swept twice"));
    assert!(err(&["a=1:2:4000", "b=1:2:4000"]).contains("more than the limit"));
}

proptest! {
    #[test]
    fn linear_ranges_are_monotone_with_exact_ends(
        start in -1e6f64..1e6, stop in -1e6f64..1e6, count in 1usize..200
    ) {
        let v = values(&format!("p={start:e}:{stop:e}:{count}"));
        prop_assert_eq!(v.len(), count);
        prop_assert_eq!(v[0], start);
        if count > 1 {
            prop_assert_eq!(v[count - 1], stop);
        }
        for w in v.windows(2) {
            if start <= stop { prop_assert!(w[0] <= w[1]); } else { prop_assert!(w[0] >= w[1]); }
        }
    }

    #[test]
    fn log_ranges_are_monotone_with_exact_ends(
        a in -8f64..8.0, b in -8f64..8.0, count in 1usize..100
    ) {
        let (start, stop) = (10f64.powf(a), 10f64.powf(b));
        let v = values(&format!("p={start:e}:{stop:e}:{count}:log"));
        prop_assert_eq!(v.len(), count);
        prop_assert_eq!(v[0], start);
        if count > 1 {
            prop_assert_eq!(v[count - 1], stop);
        }
        for w in v.windows(2) {
            prop_assert!(w[0] > 0.0);
            if start <= stop { prop_assert!(w[0] <= w[1]); } else { prop_assert!(w[0] >= w[1]); }
        }
    }
}
