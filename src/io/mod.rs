//! Output files (and the one input of measured signals, [`signals`]): atomic writes, CSV, NumPy `.npz`, `summary.json`, `index.html`.
//!
//! Everything here takes plain data (numbers, strings, paths) and knows nothing about the
//! rotor model or the solvers. Every writer goes through [`atomic`]: the bytes are written to a
//! temporary file in the destination folder, flushed to disk (`fsync`) and renamed over the
//! destination, so a reader never sees a half-written file and a killed run leaves either the
//! old file or the new one.
//!
//! A run folder is marked incomplete while the run is in progress ([`RunFolder`]): an
//! `INCOMPLETE` marker is written first, `summary.json` is written last with
//! `"complete": true`, and only then is the marker removed.

pub mod atomic;
pub mod csv;
pub mod html;
pub mod npz;
pub mod ross;
pub mod signals;
pub mod summary;

pub use atomic::{commit_temp, temp_path_for, write_atomic, write_atomic_with};
pub use csv::{write_csv, Column, ColumnData, Table};
pub use html::{write_index, FigureRef, FileLink, HtmlTable, IndexPage, Section};
pub use npz::{crc32, npy_bytes, npz_bytes, write_npz, NpyArray};
pub use summary::{write_summary, RunFolder, INCOMPLETE_MARKER, SUMMARY_FILE};
