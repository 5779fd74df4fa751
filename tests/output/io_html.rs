use rotorfault::io::{write_index, FigureRef, FileLink, HtmlTable, IndexPage, Section};
use std::path::Path;

/// Every `src="…"` and `href="…"` value in the page.
fn refs(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(key) {
            rest = &rest[i + key.len()..];
            let j = rest.find('"').unwrap();
            out.push(rest[..j].to_string());
            rest = &rest[j..];
        }
    }
    out
}

fn unescape_url(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            out.push(u8::from_str_radix(&s[i + 1..i + 3], 16).unwrap());
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).unwrap()
}

#[test]
fn index_references_only_existing_files() {
    let d = std::env::temp_dir().join(format!("rotorfault-io-html-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("figures")).unwrap();
    for f in [
        "figures/orbit lambda.png",
        "figures/orbit lambda.svg",
        "data.csv",
        "data.npz",
    ] {
        std::fs::write(d.join(f), "x").unwrap();
    }
    let page = IndexPage {
        title: "Run <1> & co".into(),
        intro: Some("rotorfault simulate".into()),
        sections: vec![
            Section {
                heading: "Orbits".into(),
                text: Some("Right journal, node 26.".into()),
                figures: vec![FigureRef::new(
                    "figures/orbit lambda",
                    "Orbits for λ = 8 … 0",
                )],
                ..Default::default()
            },
            Section {
                heading: "Verdicts".into(),
                tables: vec![HtmlTable {
                    caption: Some("Table 4".into()),
                    header: vec!["λ".into(), "verdict".into()],
                    rows: vec![vec!["3".into(), "P2".into()]],
                }],
                files: vec![
                    FileLink::new("data.csv", "verdicts"),
                    FileLink::new("data.npz", "arrays"),
                ],
                ..Default::default()
            },
        ],
    };
    let p = write_index(&d, &page).unwrap();
    let html = std::fs::read_to_string(&p).unwrap();
    assert!(html.contains("Run &lt;1&gt; &amp; co"));
    assert!(!html.contains("http://") && !html.contains("https://"));
    let r = refs(&html);
    assert!(r.len() >= 6, "{r:?}");
    for href in r {
        if let Some(anchor) = href.strip_prefix('#') {
            assert!(html.contains(&format!("id=\"{anchor}\"")), "{href}");
            continue;
        }
        let path = unescape_url(&href);
        assert!(!Path::new(&path).is_absolute(), "{href}");
        assert!(d.join(&path).is_file(), "missing {path}");
    }
    // Missing file, absolute path, parent folder: refused, nothing written.
    std::fs::remove_file(&p).unwrap();
    for bad in [
        "missing.csv",
        "/etc/passwd",
        "../data.csv",
        "https://x.org/a.csv",
    ] {
        let mut pg = page.clone();
        pg.sections[1].files.push(FileLink::new(bad, "bad"));
        let e = write_index(&d, &pg).unwrap_err();
        assert!(e.is_input(), "{e}");
        assert!(!d.join("index.html").exists());
    }
    // Ragged table refused.
    let mut pg = page.clone();
    pg.sections[1].tables[0].rows.push(vec!["only one".into()]);
    assert!(write_index(&d, &pg).is_err());
    std::fs::remove_dir_all(&d).unwrap();
}
