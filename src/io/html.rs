//! `index.html`: one self-contained page showing a run's figures, tables and data files.
//!
//! The page has inline CSS only and no scripts, fonts or other external resources, so it works
//! offline straight from the folder. Every reference is a relative path inside the folder;
//! [`write_index`] refuses absolute paths, `..`, URLs and files that do not exist, so the page
//! never shows a broken image or link.

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use std::fmt::Write as _;
use std::path::{Component, Path, PathBuf};

/// A figure written as `<stem>.png` and `<stem>.svg` (as the `plot` functions do). The page
/// shows the PNG (the exact raster that was checked) and links both.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureRef {
    /// Path relative to the folder, without extension, e.g. `"figures/cascade_lambda"`.
    pub stem: String,
    pub caption: String,
}

impl FigureRef {
    pub fn new(stem: impl Into<String>, caption: impl Into<String>) -> Self {
        FigureRef {
            stem: stem.into(),
            caption: caption.into(),
        }
    }
}

/// A table of strings with a header row.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlTable {
    pub caption: Option<String>,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// A link to a data file (CSV, NPZ, JSON ...), relative to the folder.
#[derive(Debug, Clone, PartialEq)]
pub struct FileLink {
    pub path: String,
    pub description: String,
}

impl FileLink {
    pub fn new(path: impl Into<String>, description: impl Into<String>) -> Self {
        FileLink {
            path: path.into(),
            description: description.into(),
        }
    }
}

/// One section of the page: heading, optional paragraph, figures, tables, files.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    pub heading: String,
    pub text: Option<String>,
    pub figures: Vec<FigureRef>,
    pub tables: Vec<HtmlTable>,
    pub files: Vec<FileLink>,
}

/// The whole page.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IndexPage {
    pub title: String,
    /// A paragraph under the title (e.g. the command that produced the run).
    pub intro: Option<String>,
    pub sections: Vec<Section>,
}

/// Inline script: after `load`, sets `data-images-ok` on `<body>` and logs failures to the console.
const IMAGE_CHECK: &str = "<script>window.addEventListener('load',function(){var im=document.images,bad=[];\
for(var i=0;i<im.length;i++){if(!im[i].complete||im[i].naturalWidth===0){bad.push(im[i].getAttribute('src'));}}\
document.body.setAttribute('data-images',String(im.length));\
document.body.setAttribute('data-images-ok',bad.length===0?'true':'false');\
if(bad.length){console.error('images failed to load: '+bad.join(' '));}});</script>\n";

const CSS: &str = "\
body{font-family:'DejaVu Sans',Verdana,Helvetica,Arial,sans-serif;margin:0 auto;max-width:1300px;\
padding:1.5em 2em 3em;color:#1a1a1a;background:#fff;line-height:1.45}\
h1{font-size:1.6em;border-bottom:2px solid #0072B2;padding-bottom:.3em}\
h2{font-size:1.25em;margin-top:2em;color:#0b3d5c}\
.figs{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:1.2em}\
figure{margin:0;border:1px solid #ddd;border-radius:4px;padding:.6em;background:#fafafa}\
figure img{width:100%;height:auto;display:block;background:#fff}\
figcaption{font-size:.92em;margin-top:.4em}\
figcaption .fmt{color:#555;font-size:.9em;margin-left:.5em}\
table{border-collapse:collapse;margin:1em 0;font-size:.92em}\
caption{text-align:left;font-weight:bold;padding-bottom:.3em}\
th,td{border:1px solid #ccc;padding:.25em .7em;text-align:left}\
th{background:#e8f1f8}tr:nth-child(even) td{background:#f6f6f6}\
ul.files{padding-left:1.2em}code{font-family:'DejaVu Sans Mono',monospace;font-size:.95em}\
a{color:#0060a0}";

fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// Percent-encode a relative path for an `href`/`src` attribute (keeps `/`).
fn url(path: &str) -> String {
    let mut o = String::new();
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~/".contains(&b) {
            o.push(b as char);
        } else {
            let _ = write!(o, "%{b:02X}");
        }
    }
    o
}

/// Check that `rel` is a plain relative path inside `dir` naming an existing file.
fn check_ref(dir: &Path, rel: &str) -> Result<PathBuf> {
    let p = Path::new(rel);
    let bad = rel.is_empty()
        || rel.contains("://")
        || rel.contains('\\')
        || p.components()
            .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir));
    if bad {
        return Err(Error::input(format!(
            "index.html: `{rel}` is not a relative path inside the output folder"
        )));
    }
    let full = dir.join(p);
    if !full.is_file() {
        return Err(Error::input(format!(
            "index.html: referenced file `{rel}` does not exist in {}",
            dir.display()
        )));
    }
    Ok(full)
}

impl IndexPage {
    /// Every relative path the page refers to, in page order.
    pub fn referenced_files(&self) -> Vec<String> {
        let mut v = Vec::new();
        for s in &self.sections {
            for f in &s.figures {
                v.push(format!("{}.png", f.stem));
                v.push(format!("{}.svg", f.stem));
            }
            for f in &s.files {
                v.push(f.path.clone());
            }
        }
        v
    }

    /// The HTML text, after checking that every referenced file exists under `dir`.
    pub fn render(&self, dir: &Path) -> Result<String> {
        for r in self.referenced_files() {
            check_ref(dir, &r)?;
        }
        for s in &self.sections {
            for (ti, t) in s.tables.iter().enumerate() {
                if let Some((ri, r)) = t
                    .rows
                    .iter()
                    .enumerate()
                    .find(|(_, r)| !t.header.is_empty() && r.len() != t.header.len())
                {
                    return Err(Error::input(format!(
                        "index.html: section `{}`, table {ti}: row {ri} has {} cells, header has {}",
                        s.heading,
                        r.len(),
                        t.header.len()
                    )));
                }
            }
        }
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
            esc(&self.title),
            esc(&self.title)
        );
        if let Some(i) = &self.intro {
            let _ = writeln!(h, "<p>{}</p>", esc(i));
        }
        if self.sections.len() > 1 {
            h.push_str("<nav><ul>\n");
            for (k, s) in self.sections.iter().enumerate() {
                let _ = writeln!(h, "<li><a href=\"#s{k}\">{}</a></li>", esc(&s.heading));
            }
            h.push_str("</ul></nav>\n");
        }
        for (k, s) in self.sections.iter().enumerate() {
            let _ = writeln!(h, "<section id=\"s{k}\">\n<h2>{}</h2>", esc(&s.heading));
            if let Some(t) = &s.text {
                let _ = writeln!(h, "<p>{}</p>", esc(t));
            }
            if !s.figures.is_empty() {
                h.push_str("<div class=\"figs\">\n");
                for f in &s.figures {
                    let png = url(&format!("{}.png", f.stem));
                    let svg = url(&format!("{}.svg", f.stem));
                    let _ = writeln!(
                        h,
                        "<figure><a href=\"{png}\"><img src=\"{png}\" alt=\"{cap}\" loading=\"lazy\"></a>\
                         <figcaption>{cap}<span class=\"fmt\">[<a href=\"{svg}\">SVG</a> · \
                         <a href=\"{png}\">PNG</a>]</span></figcaption></figure>",
                        cap = esc(&f.caption)
                    );
                }
                h.push_str("</div>\n");
            }
            for t in &s.tables {
                h.push_str("<table>\n");
                if let Some(c) = &t.caption {
                    let _ = writeln!(h, "<caption>{}</caption>", esc(c));
                }
                if !t.header.is_empty() {
                    h.push_str("<thead><tr>");
                    for c in &t.header {
                        let _ = write!(h, "<th>{}</th>", esc(c));
                    }
                    h.push_str("</tr></thead>\n");
                }
                h.push_str("<tbody>\n");
                for r in &t.rows {
                    h.push_str("<tr>");
                    for c in r {
                        let _ = write!(h, "<td>{}</td>", esc(c));
                    }
                    h.push_str("</tr>\n");
                }
                h.push_str("</tbody></table>\n");
            }
            if !s.files.is_empty() {
                h.push_str("<ul class=\"files\">\n");
                for f in &s.files {
                    let _ = writeln!(
                        h,
                        "<li><a href=\"{}\"><code>{}</code></a> — {}</li>",
                        url(&f.path),
                        esc(&f.path),
                        esc(&f.description)
                    );
                }
                h.push_str("</ul>\n");
            }
            h.push_str("</section>\n");
        }
        // Self-check for headless browsers (CI): after load, mark whether every image decoded.
        h.push_str(IMAGE_CHECK);
        h.push_str("</body>\n</html>\n");
        Ok(h)
    }
}

/// Write `dir/index.html` for `page`, atomically; returns its path. Fails (without writing)
/// if a referenced file is missing or a path is not relative to `dir`.
pub fn write_index(dir: &Path, page: &IndexPage) -> Result<PathBuf> {
    let html = page.render(dir)?;
    let path = dir.join("index.html");
    write_atomic(&path, html.as_bytes())?;
    Ok(path)
}
