//! The fault atlas (`rotorfault atlas CASE --out DIR`): the healthy rig of a case and each
//! fault of the catalogue (looseness, rub, breathing crack, coupling misalignment, oil whirl on
//! short oil-film bearings, bearing clearance) at three severities derived from the rig, each
//! run at the running speed and in a run-up through the first critical speed, and the
//! signature table a diagnostics engineer reads — computed from the runs, with the handbook
//! expectation it is checked against.
//!
//! The flow: [`templates`] builds the variants as in-memory case edits, [`runs`] runs them in
//! parallel, [`table`] computes the signatures and checks, [`page`] writes the figures, the
//! table (CSV), `index.html` and the JSON summary. `docs/atlas.md` describes each template.

pub mod oil_whirl;
pub mod page;
mod rub;
pub mod runs;
pub mod table;
pub mod templates;

pub use runs::{run_atlas, Atlas, Budget, FaultSection, Outcome};
pub use table::{row, Row};
pub use templates::FaultKind;
