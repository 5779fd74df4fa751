//! Minimal loader (replaced by the validating loader).
use super::case::Case;
use crate::error::{Error, Result};
use std::path::Path;

pub fn load_case(path: &Path, overrides: &[String]) -> Result<Case> {
    if !overrides.is_empty() {
        return Err(Error::input("--set is not supported yet"));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io { path: path.into(), source: e })?;
    toml::from_str(&text).map_err(|e| Error::input(format!("{}: {e}", path.display())))
}
