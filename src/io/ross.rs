//! ROSS (Petrobras' open rotordynamics library) `Rotor.save()` files, read and written.
//!
//! A ROSS 2.x file is TOML with one table per element, named `"<Class>_<tag>"`: shaft elements
//! (`L`, `idl/odl/idr/odr`, `n` the 0-based element number, `shear_effects`, `rotary_inertia`,
//! `gyroscopic`, `shear_method_calc`, `alpha`/`beta`, a `material` sub-table with `E`, `G_s`,
//! `rho`), disks (`n` the 0-based node, `m`, `Id`, `Ip`), bearings and seals (coefficient
//! arrays `kxx … czz`, `mxx … mzz`, optionally over `frequency` in rad/s) and point masses.
//!
//! # Axes
//!
//! ROSS has x and y lateral and z along the shaft, spin about +z, forward whirl x → y.
//! rotorfault has x along the shaft, y vertical and z horizontal, spin about +x, forward whirl
//! y → z. The map `(x, y, z)_ROSS → (y, z, x)_rotorfault` is a proper rotation that keeps the
//! spin and the whirl sense: `kxx → kyy`, `kyy → kzz`, `kxy → kyz`, `kyx → kzy` (and the same
//! for damping); ROSS node `i` (0-based) is rotorfault node `i + 1`.
//!
//! # Element formulation
//!
//! Both programs use the Timoshenko element with Cowper's shear coefficient computed from
//! Poisson's ratio; ROSS derives `ν = E/(2G) − 1` from `E` and `G_s`, and the import writes
//! that `ν` with `G` so that both compute the same coefficient.
//!
//! Anything rotorfault cannot represent (tapered elements, axial load or torque, Hutchinson's
//! shear coefficient, added-mass coefficients, axial stiffness, point masses, links to point
//! masses, other element classes) is an error naming the element.
//!
//! # Layered spans
//!
//! ROSS lets several shaft elements share one element number `n` (ROSS's
//! `compressor_example`: a steel core and a sleeve of E = G = 1 psi carrying the impellers'
//! hub mass). It places them on the same two nodes and adds all their matrices. The import
//! writes the stiffest as the `[[shaft]]` row and the others as its `[[shaft.layer]]`s, each
//! assembled as its own Timoshenko element with its own shear parameter Φ, which is what ROSS
//! computes. Layers must have the row's length and switches (otherwise an error naming both
//! elements).
//! Speed-dependent bearing and seal coefficients become `[[bearing_table]]` entries
//! ([`crate::model::bearing_table`]), ROSS's `frequency` (rad/s) written as r/min.

use crate::error::{Error, Result};
use crate::model::{Case, Model};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use toml::{Table, Value};

/// The ROSS version whose file format is written (and the one the fixtures come from).
pub const ROSS_VERSION: &str = "2.3.0";

/// Coefficient keys of a ROSS bearing, in rotorfault's order `yy, zz, yz, zy`.
const MAP: [(&str, &str); 4] = [("xx", "yy"), ("yy", "zz"), ("xy", "yz"), ("yx", "zy")];

/// Reads a ROSS file's text and returns the equivalent rotorfault case file text (TOML).
/// `name` is the file named in messages.
pub fn import_str(text: &str, name: &str) -> Result<String> {
    let doc: Table = toml::from_str(text)
        .map_err(|e| Error::input(format!("{name}: not a TOML file: {}", e.message())))?;
    let mut shafts: Vec<(i64, String, &Table)> = Vec::new();
    let mut disks = Vec::new();
    let mut bearings = Vec::new();
    for (key, v) in &doc {
        let Some(t) = v.as_table() else { continue };
        if key == "parameters" {
            if let Some((k, _)) = t.iter().next() {
                return Err(Error::input(format!(
                    "{name}: [parameters] `{k}`: rotor parameters are not supported"
                )));
            }
            continue;
        }
        let (class, tag) = key.split_once('_').unwrap_or((key.as_str(), ""));
        let el = Element { file: name, key };
        match class {
            "ShaftElement" => shafts.push((el.int(t, "n")?, key.clone(), t)),
            "DiskElement" => disks.push((el, t)),
            "BearingElement" | "SealElement" => bearings.push((el, t)),
            "PointMass" => return Err(el.err("point masses are not supported")),
            _ => {
                return Err(Error::input(format!(
                    "{name}: element `{key}` (class {class}, tag {tag:?}): this ROSS element \
                     class cannot be represented in rotorfault"
                )))
            }
        }
    }
    if shafts.is_empty() {
        return Err(Error::input(format!("{name}: no ShaftElement")));
    }
    shafts.sort_by_key(|s| s.0);
    let mut out = header(name);
    let mut materials: Vec<(String, [f64; 3])> = Vec::new();
    let mut rows = String::new();
    let mut damping: Option<(f64, f64)> = None;
    // Elements sharing an element number `n` are the layers of one span: ROSS adds all
    // their matrices on the same two nodes. The stiffest (largest E·I) becomes the row and
    // the others its `[[shaft.layer]]`s, each keeping its own section and material.
    let mut k = 0usize;
    let mut span = 0i64;
    while k < shafts.len() {
        let n = shafts[k].0;
        let el = Element {
            file: name,
            key: &shafts[k].1,
        };
        if n != span {
            return Err(el.err(&format!(
                "element number n = {n}, expected {span}: the shaft must be one line of \
                 consecutive elements"
            )));
        }
        let mut group: Vec<usize> = (k..shafts.len())
            .take_while(|&j| shafts[j].0 == n)
            .collect();
        k += group.len();
        span += 1;
        let stiffness = |j: usize| -> Result<f64> {
            let (key, t) = (&shafts[j].1, shafts[j].2);
            let el = Element { file: name, key };
            let mt = el.get(t, "material")?.as_table();
            let e = mt.and_then(|m| m.get("E")).and_then(as_f64).unwrap_or(0.0);
            let (od, id) = (el.num(t, "odl")?, el.num(t, "idl")?);
            Ok(e * (od.powi(4) - id.powi(4)))
        };
        let mut ei = Vec::new();
        for &j in &group {
            ei.push((stiffness(j)?, j));
        }
        // Stable sort: among equal stiffness the first (in key order) stays the row.
        ei.sort_by(|a, b| b.0.total_cmp(&a.0));
        group = ei.into_iter().map(|(_, j)| j).collect();
        let (_, core_key, core) = &shafts[group[0]];
        let core_el = Element {
            file: name,
            key: core_key,
        };
        let mut row = shaft_row(&core_el, core, &mut materials)?;
        let flags = |el: &Element, t: &Table| -> Result<[bool; 3]> {
            Ok([
                el.flag(t, "shear_effects")?,
                el.flag(t, "rotary_inertia")?,
                el.flag(t, "gyroscopic")?,
            ])
        };
        let (core_l, core_flags) = (core_el.num(core, "L")?, flags(&core_el, core)?);
        for &j in &group {
            let (_, key, t) = &shafts[j];
            let el = Element { file: name, key };
            let ab = (el.num_or(t, "alpha", 0.0)?, el.num_or(t, "beta", 0.0)?);
            match damping {
                None => damping = Some(ab),
                Some(d) if d != ab => {
                    return Err(el.err(
                        "alpha/beta differ from the first element's: rotorfault has one \
                         proportional damping for the whole rotor",
                    ))
                }
                _ => {}
            }
            if j == group[0] {
                continue;
            }
            let l = el.num(t, "L")?;
            if l != core_l {
                return Err(el.err(&format!(
                    "a layer of span n = {n} with L = {l}, but `{core_key}` on the same span \
                     has L = {core_l}: the layers of a span must have one length"
                )));
            }
            if flags(&el, t)? != core_flags {
                return Err(el.err(&format!(
                    "a layer of span n = {n} whose shear_effects/rotary_inertia/gyroscopic \
                     switches differ from `{core_key}`'s: rotorfault's layers share the row's"
                )));
            }
            row.push_str(&shaft_layer(&el, t, &mut materials)?);
        }
        row.push('\n');
        rows.push_str(&row);
    }
    for (m, [e, g, rho]) in &materials {
        let nu = e / (2.0 * g) - 1.0;
        let _ = writeln!(
            out,
            "[[material]]\nname = {m:?}\nE = {}\nG = {}\nrho = {}\nnu = {}\n",
            num(*e),
            num(*g),
            num(*rho),
            num(nu)
        );
    }
    out.push_str(&rows);
    for (el, t) in &disks {
        let n = el.int(t, "n")?;
        let _ = writeln!(
            out,
            "[[disc]]  # {}\nnode = {}\nmass = {}\nId = {}\nIp = {}\n",
            el.key,
            n + 1,
            num(el.num(t, "m")?),
            num(el.num(t, "Id")?),
            num(el.num(t, "Ip")?)
        );
    }
    for (el, t) in &bearings {
        out.push_str(&bearing(el, t)?);
    }
    if let Some((a, b)) = damping.filter(|&(a, b)| a != 0.0 || b != 0.0) {
        if a != 0.0 && !disks.is_empty() {
            return Err(Error::input(format!(
                "{name}: shaft elements have alpha = {a}: ROSS applies it to the shaft only, \
                 rotorfault's Rayleigh damping also to the discs"
            )));
        }
        let _ = writeln!(out, "[damping]\nalpha = {}\nbeta = {}", num(a), num(b));
    }
    Ok(out)
}

fn header(name: &str) -> String {
    let stem = std::path::Path::new(name)
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "ross".into());
    format!(
        "# Imported from the ROSS file {name} by `rotorfault import-ross`.\n\
         # Axes: ROSS (x, y lateral, z axial) -> rotorfault (y, z lateral, x axial): ROSS x is\n\
         # rotorfault y, ROSS y is rotorfault z (kxx -> kyy, kyy -> kzz, kxy -> kyz, kyx -> kzy),\n\
         # the spin and whirl sense are kept. ROSS node i (0-based) is node i + 1 here.\n\
         # Materials: nu = E/(2G) - 1, as ROSS computes it for Cowper's shear coefficient.\n\
         name = {stem:?}\n\n"
    )
}

/// One ROSS element, for messages.
struct Element<'a> {
    file: &'a str,
    key: &'a str,
}

impl Element<'_> {
    fn err(&self, what: &str) -> Error {
        Error::input(format!("{}: element `{}`: {what}", self.file, self.key))
    }
    fn get<'t>(&self, t: &'t Table, k: &str) -> Result<&'t Value> {
        t.get(k).ok_or_else(|| self.err(&format!("missing `{k}`")))
    }
    fn num(&self, t: &Table, k: &str) -> Result<f64> {
        as_f64(self.get(t, k)?).ok_or_else(|| self.err(&format!("`{k}` is not a number")))
    }
    fn num_or(&self, t: &Table, k: &str, d: f64) -> Result<f64> {
        if t.contains_key(k) {
            self.num(t, k)
        } else {
            Ok(d)
        }
    }
    fn int(&self, t: &Table, k: &str) -> Result<i64> {
        self.get(t, k)?
            .as_integer()
            .filter(|&n| n >= 0)
            .ok_or_else(|| self.err(&format!("`{k}` is not a non-negative integer")))
    }
    fn flag(&self, t: &Table, k: &str) -> Result<bool> {
        match t.get(k) {
            None => Ok(true),
            Some(v) => v
                .as_bool()
                .ok_or_else(|| self.err(&format!("`{k}` is not true/false"))),
        }
    }
    /// A coefficient: a number or an array of numbers.
    fn coeffs(&self, t: &Table, k: &str) -> Result<Vec<f64>> {
        match t.get(k) {
            None => Ok(vec![0.0]),
            Some(Value::Array(a)) if !a.is_empty() => a
                .iter()
                .map(|v| as_f64(v).ok_or_else(|| self.err(&format!("`{k}`: not a number"))))
                .collect(),
            Some(v) => as_f64(v)
                .map(|x| vec![x])
                .ok_or_else(|| self.err(&format!("`{k}`: not a number or array"))),
        }
    }
}

fn as_f64(v: &Value) -> Option<f64> {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .filter(|x| x.is_finite())
}

/// Shortest text that reads back as the same `f64`, valid TOML.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'i', 'n']) {
        s
    } else {
        format!("{s}.0")
    }
}

fn shaft_row(el: &Element, t: &Table, materials: &mut Vec<(String, [f64; 3])>) -> Result<String> {
    let (odl, idl) = check_uniform(el, t)?;
    let name = material_name(el, t, materials)?;
    let mut row = format!(
        "[[shaft]]  # {}\nlength = {}\nod = {}\nid = {}\nmaterial = {name:?}\nn = 1\n",
        el.key,
        num(el.num(t, "L")?),
        num(odl),
        num(idl)
    );
    for (ross, ours) in [
        ("shear_effects", "shear"),
        ("rotary_inertia", "rotary_inertia"),
        ("gyroscopic", "gyroscopic"),
    ] {
        if !el.flag(t, ross)? {
            let _ = writeln!(row, "{ours} = false");
        }
    }
    Ok(row)
}

/// The checks shared by a row and a layer: uniform, unloaded, Cowper's shear coefficient.
fn check_uniform(el: &Element, t: &Table) -> Result<(f64, f64)> {
    let (idl, odl, idr, odr) = (
        el.num(t, "idl")?,
        el.num(t, "odl")?,
        el.num(t, "idr")?,
        el.num(t, "odr")?,
    );
    if idl != idr || odl != odr {
        return Err(el.err(&format!(
            "tapered element (idl {idl}, odl {odl}, idr {idr}, odr {odr}): rotorfault's shaft \
             elements are uniform"
        )));
    }
    for k in ["axial_force", "torque"] {
        if el.num_or(t, k, 0.0)? != 0.0 {
            return Err(el.err(&format!("`{k}` is not zero: rotorfault has no axial load")));
        }
    }
    if let Some(m) = t.get("shear_method_calc").and_then(|v| v.as_str()) {
        if m != "cowper" {
            return Err(el.err(&format!(
                "shear_method_calc = {m:?}: rotorfault uses Cowper's shear coefficient only"
            )));
        }
    }
    Ok((odl, idl))
}

/// The name of an element's material, registered in `materials` (a new name when the same
/// name comes with other properties).
fn material_name(
    el: &Element,
    t: &Table,
    materials: &mut Vec<(String, [f64; 3])>,
) -> Result<String> {
    let mt = el
        .get(t, "material")?
        .as_table()
        .ok_or_else(|| el.err("`material` is not a table"))?;
    let props = [el.num(mt, "E")?, el.num(mt, "G_s")?, el.num(mt, "rho")?];
    let base = mt
        .get("name")
        .and_then(|v| v.as_str())
        .unwrap_or("material")
        .to_string();
    Ok(match materials.iter().find(|(_, p)| *p == props) {
        Some((n, _)) => n.clone(),
        None => {
            let mut n = base.clone();
            let mut k = 2;
            while materials.iter().any(|(m, _)| *m == n) {
                n = format!("{base}-{k}");
                k += 1;
            }
            materials.push((n.clone(), props));
            n
        }
    })
}

/// A `[[shaft.layer]]` of the row written just before.
fn shaft_layer(el: &Element, t: &Table, materials: &mut Vec<(String, [f64; 3])>) -> Result<String> {
    let (od, id) = check_uniform(el, t)?;
    let name = material_name(el, t, materials)?;
    Ok(format!(
        "[[shaft.layer]]  # {}\nod = {}\nid = {}\nmaterial = {name:?}\n",
        el.key,
        num(od),
        num(id)
    ))
}

fn bearing(el: &Element, t: &Table) -> Result<String> {
    if t.contains_key("n_link") {
        return Err(el.err("linked to a point mass (`n_link`): not supported"));
    }
    let n = el.int(t, "n")?;
    let zero = |k: &str, why: &str| -> Result<()> {
        if el.coeffs(t, k)?.iter().any(|x| *x != 0.0) {
            return Err(el.err(&format!("`{k}` is not zero: {why}")));
        }
        Ok(())
    };
    for k in ["mxx", "myy", "mxy", "myx", "mzz"] {
        zero(k, "rotorfault bearings have no added mass")?;
    }
    for k in ["kzz", "czz"] {
        zero(k, "rotorfault has no axial DOF")?;
    }
    let mut coeffs = Vec::new();
    for kind in ["k", "c"] {
        for (ross, ours) in MAP {
            coeffs.push((
                format!("{kind}{ours}"),
                el.coeffs(t, &format!("{kind}{ross}"))?,
            ));
        }
    }
    let constant = coeffs.iter().all(|(_, v)| v.iter().all(|x| *x == v[0]));
    if constant {
        let mut s = format!("[[bearing]]  # {}\nnode = {}\n", el.key, n + 1);
        for (k, v) in &coeffs {
            let _ = writeln!(s, "{k} = {}", num(v[0]));
        }
        s.push('\n');
        return Ok(s);
    }
    // Speed-dependent: a table over ROSS's `frequency` (rad/s), evaluated at the spin speed.
    let freq = el.coeffs(t, "frequency")?;
    let mut s =
        format!(
        "[[bearing_table]]  # {} (ROSS frequency in rad/s as r/min)\nnode = {}\nspeed_rpm = {}\n",
        el.key,
        n + 1,
        array(&freq.iter().map(|w| w * 30.0 / std::f64::consts::PI).collect::<Vec<_>>())
    );
    for (k, v) in &coeffs {
        if v.len() != freq.len() && v.len() != 1 {
            return Err(el.err(&format!(
                "`{k}` has {} values for {} frequencies",
                v.len(),
                freq.len()
            )));
        }
        let _ = writeln!(
            s,
            "{k} = {}",
            if v.len() == 1 { num(v[0]) } else { array(v) }
        );
    }
    s.push('\n');
    Ok(s)
}

fn array(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// A `[[bearing_table]]` as a ROSS bearing with coefficients over `frequency` (rad/s).
fn table_element(k: usize, t: &crate::model::bearing_table::BearingTableSpec) -> String {
    use crate::model::bearing_table::Coefficient;
    let speeds = t.speeds();
    let expand = |c: &Coefficient| match c {
        Coefficient::Constant(v) => vec![*v; speeds.len()],
        Coefficient::Table(v) => v.clone(),
    };
    let mut c: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for (ross, ours) in MAP {
        let (kv, cv) = match ours {
            "yy" => (&t.kyy, &t.cyy),
            "zz" => (&t.kzz, &t.czz),
            "yz" => (&t.kyz, &t.cyz),
            _ => (&t.kzy, &t.czy),
        };
        c.insert(format!("k{ross}"), expand(kv));
        c.insert(format!("c{ross}"), expand(cv));
    }
    for z in ["kzz", "czz", "mxx", "mxy", "myx", "myy", "mzz"] {
        c.insert(z.into(), vec![0.0; speeds.len()]);
    }
    c.insert(
        "frequency".into(),
        speeds
            .iter()
            .map(|r| r * std::f64::consts::PI / 30.0)
            .collect(),
    );
    let mut s = format!("[\"BearingElement_Bearing {k}\"]\n");
    for (key, v) in &c {
        let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
        let _ = writeln!(s, "{key} = [ {},]", items.join(", "));
    }
    let _ = writeln!(
        s,
        "n = {}\nscale_factor = 1\ntag = \"Bearing {k}\"\n",
        t.node - 1
    );
    s
}

/// A ROSS file written from a case, with what ROSS cannot hold named.
#[derive(Debug, Clone)]
pub struct Export {
    pub text: String,
    pub warnings: Vec<String>,
}

/// Writes the ROSS `Rotor.save()` file of a case (the inverse of [`import_str`] for the part
/// ROSS can hold; `[[bearing_table]]` entries become bearings over `frequency`). Pedestals,
/// their laws and bearings on them, unbalances, gravity and Rayleigh damping with an α term
/// (which ROSS would apply to the shaft only) are named in the warnings; bearings on a
/// pedestal are written to ground; `[[fault]]` entries are named and not written.
pub fn export(case: &Case, model: &Model) -> Result<Export> {
    let mut w = Vec::new();
    let mut out = String::from(
        "# Written by `rotorfault export-ross` in the format of ROSS's Rotor.save().\n\
         # Axes: rotorfault (x axial, y, z lateral) -> ROSS (z axial, x, y lateral).\n\n",
    );
    let _ = writeln!(out, "ross_version = {ROSS_VERSION:?}\n\n[parameters]\n");
    let (alpha, beta) = (model.rayleigh.alpha, model.rayleigh.beta);
    if alpha != 0.0 && !model.discs.is_empty() {
        w.push(format!(
            "Rayleigh damping alpha = {alpha}: ROSS applies a shaft element's alpha to the shaft \
             only, rotorfault also to the discs; written on the shaft elements"
        ));
    }
    let mut el = 0usize; // element tag: counts layers too
    let mut span = 0usize; // ROSS's element number `n`, shared by the layers of a span
    let mut mats = String::new();
    let material = |name: &str| {
        case.material
            .iter()
            .find(|m| m.name == name)
            .ok_or_else(|| Error::input(format!("unknown material {name:?}")))
    };
    for row in &case.shaft {
        let mut sections = vec![(row.od, row.id, material(&row.material)?)];
        for layer in &row.layer {
            sections.push((layer.od, layer.id, material(&layer.material)?));
        }
        for (_, _, m) in &sections {
            let g = m.g.unwrap_or(m.e / (2.0 * (1.0 + m.nu)));
            let msg = format!(
                "material {:?}: nu = {} differs from E/(2G) - 1 = {}, which ROSS uses for the \
                 shear coefficient",
                m.name,
                m.nu,
                m.e / (2.0 * g) - 1.0
            );
            if (m.e / (2.0 * g) - 1.0 - m.nu).abs() > 1e-12 && !w.contains(&msg) {
                w.push(msg);
            }
        }
        for _ in 0..row.n {
            for &(od, id, m) in &sections {
                let g = m.g.unwrap_or(m.e / (2.0 * (1.0 + m.nu)));
                let tag = format!("ShaftElement {el}");
                let _ = writeln!(
                    out,
                    "[\"ShaftElement_{tag}\"]\nL = {}\nidl = {}\nodl = {}\nidr = {}\nodr = {}\n\
                     n = {span}\naxial_force = 0\ntorque = 0\nshear_effects = {}\n\
                     rotary_inertia = {}\ngyroscopic = {}\nshear_method_calc = \"cowper\"\n\
                     tag = {tag:?}\nalpha = {}\nbeta = {}\n",
                    num(row.length),
                    num(id),
                    num(od),
                    num(id),
                    num(od),
                    row.shear,
                    row.rotary_inertia,
                    row.gyroscopic,
                    num(alpha),
                    num(beta)
                );
                let _ = writeln!(
                    mats,
                    "[\"ShaftElement_{tag}\".material]\nname = {:?}\nrho = {}\nE = {}\nG_s = {}\n",
                    m.name,
                    num(m.rho),
                    num(m.e),
                    num(g)
                );
                el += 1;
            }
            span += 1;
        }
    }
    for (k, (node, d)) in model.discs.iter().enumerate() {
        let _ = writeln!(
            out,
            "[\"DiskElement_Disk {k}\"]\nn = {}\nm = {}\nId = {}\nIp = {}\ntag = \"Disk {k}\"\n\
             scale_factor = 1.0\n",
            node - 1,
            num(d.mass),
            num(d.id),
            num(d.ip)
        );
    }
    for (k, b) in case.bearing.iter().enumerate() {
        let Some(b_lin) = b.linear() else {
            return Err(crate::error::Error::input(format!(
                "bearing {k} at node {}: model \"{}\" is nonlinear and has no ROSS bearing \
                 element; linearise it first (`rotorfault equilibrium CASE --json` gives its \
                 coefficients at a speed)",
                b.node,
                b.model_name()
            )));
        };
        if b.to != "ground" {
            w.push(format!(
                "bearing {k} at node {}: on pedestal {:?}, written to ground",
                b.node, b.to
            ));
        }
        let mut c: BTreeMap<String, f64> = BTreeMap::new();
        for (ross, ours) in MAP {
            let (kv, cv) = match ours {
                "yy" => (b_lin.kyy, b_lin.cyy),
                "zz" => (b_lin.kzz, b_lin.czz),
                "yz" => (b_lin.kyz, b_lin.cyz),
                _ => (b_lin.kzy, b_lin.czy),
            };
            c.insert(format!("k{ross}"), kv);
            c.insert(format!("c{ross}"), cv);
        }
        for z in ["kzz", "czz", "mxx", "mxy", "myx", "myy", "mzz"] {
            c.insert(z.into(), 0.0);
        }
        let _ = writeln!(out, "[\"BearingElement_Bearing {k}\"]");
        for (key, v) in &c {
            let _ = writeln!(out, "{key} = [ {},]", num(*v));
        }
        let _ = writeln!(
            out,
            "n = {}\nscale_factor = 1\ntag = \"Bearing {k}\"\n",
            b.node - 1
        );
    }
    for (j, t) in case.bearing_table.iter().enumerate() {
        out.push_str(&table_element(case.bearing.len() + j, t));
    }
    for p in &case.pedestal {
        w.push(format!(
            "pedestal {:?} (mass {} kg, {:?} support law): ROSS cannot hold it, not written",
            p.name, p.mass, p.support.law
        ));
    }
    if !case.unbalance.is_empty() {
        w.push(format!(
            "{} unbalance(s): not part of a ROSS rotor file, not written",
            case.unbalance.len()
        ));
    }
    if model.gravity.is_some() {
        w.push("gravity: not part of a ROSS rotor file, not written".into());
    }
    for (i, f) in case.fault.iter().enumerate() {
        // ROSS keeps faults (its rubbing, crack, misalignment classes) outside the rotor file.
        w.push(format!(
            "fault[{i}] (type \"{}\"): faults are not part of a ROSS rotor file, not written",
            f.type_name()
        ));
    }
    out.push_str(&mats);
    Ok(Export {
        text: out,
        warnings: w,
    })
}
