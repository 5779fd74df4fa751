use rotorfault::io::{write_atomic, write_csv, Table};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rotorfault-io-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn csv_round_trips_every_f64_exactly() {
    let vals = vec![
        0.0,
        -0.0,
        1.0 / 3.0,
        1680.0,
        6450.000000000001,
        1e-12,
        -2.2250738585072014e-308,
        5e-324,
        1.7976931348623157e308,
        1e15,
        123456789.12345679,
        0.1 + 0.2,
    ];
    let t = Table::new()
        .with_f64("speed_rpm", vals.clone())
        .with_str("note", (0..vals.len()).map(|i| format!("n{i}")).collect());
    let s = t.to_csv_string().unwrap();
    let mut lines = s.lines();
    assert_eq!(lines.next().unwrap(), "speed_rpm,note");
    for (line, v) in lines.zip(&vals) {
        let field = line.split(',').next().unwrap();
        let back: f64 = field.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{field}");
        assert!(field.len() <= 24, "short representation: {field}");
    }
}

#[test]
fn csv_special_values_and_quoting() {
    let t = Table::new()
        .with_f64("a_um", vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY])
        .with_str(
            "label, with comma",
            vec!["plain".into(), "has \"quote\"".into(), "two\nlines".into()],
        );
    let s = t.to_csv_string().unwrap();
    assert_eq!(
        s,
        "a_um,\"label, with comma\"\nNaN,plain\ninf,\"has \"\"quote\"\"\"\n-inf,\"two\nlines\"\n"
    );
}

#[test]
fn csv_rejects_bad_tables_and_writes_atomically() {
    let d = tmp("csv");
    assert!(Table::new().to_csv_string().is_err());
    let bad = Table::new().with_f64("x", vec![1.0]).with_f64("y", vec![]);
    let e = write_csv(&d.join("bad.csv"), &bad).unwrap_err();
    assert!(e.is_input() && e.to_string().contains("bad.csv"), "{e}");
    assert!(!d.join("bad.csv").exists());
    let dup = Table::new().with_f64("x", vec![]).with_f64("x", vec![]);
    assert!(dup.validate().is_err());
    let good = Table::new().with_f64("speed_rpm", vec![1.0, 2.0]);
    let p = d.join("good.csv");
    write_atomic(&p, b"old").unwrap();
    write_csv(&p, &good).unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "speed_rpm\n1\n2\n");
    // No temporary files left behind.
    let names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["good.csv"]);
    // A missing folder is an I/O error naming the path.
    let e = write_csv(&d.join("nope/x.csv"), &good).unwrap_err();
    assert!(matches!(e, rotorfault::Error::Io { .. }), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}
