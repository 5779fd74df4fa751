//! `import-ross` and `export-ross`: ROSS `Rotor.save()` files to and from case files.

use super::args::{ExportRossArgs, ImportRossArgs};
use super::linear_cmds::build;
use super::{CliError, CliResult};
use crate::io::{ross, write_atomic};

pub fn import_ross(a: ImportRossArgs) -> CliResult<()> {
    let text = std::fs::read_to_string(&a.rotor).map_err(|e| crate::Error::Io {
        path: a.rotor.clone(),
        source: e,
    })?;
    let name = a.rotor.display().to_string();
    let case = ross::import_str(&text, &name)?;
    // The written case must load: check it as `rotorfault` will read it.
    crate::model::load_case_str(&case, &name, &[])
        .and_then(|c| crate::model::Model::from_case(&c))
        .map_err(|e| CliError {
            code: 1,
            message: format!("the imported case does not build (a bug of the import): {e}"),
        })?;
    match &a.out {
        Some(p) => {
            write_atomic(p, case.as_bytes())?;
            eprintln!("rotorfault: wrote {}", p.display());
        }
        None => print!("{case}"),
    }
    Ok(())
}

pub fn export_ross(a: ExportRossArgs) -> CliResult<()> {
    let out =
        a.common.out.clone().ok_or_else(|| {
            CliError::usage("export-ross needs --out ROTOR.toml (the file to write)")
        })?;
    let (case, model) = build(&a.common)?;
    let e = ross::export(&case, &model)?;
    for w in &e.warnings {
        eprintln!("rotorfault: warning: {w}");
    }
    write_atomic(&out, e.text.as_bytes())?;
    eprintln!("rotorfault: wrote {}", out.display());
    Ok(())
}
