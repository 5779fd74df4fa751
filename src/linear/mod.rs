//! Linear rotordynamics: modal analysis, critical speeds, Campbell diagram, unbalance response.

mod critical;
pub mod modal;

pub use critical::{critical_speeds, critical_speeds_with};
pub use modal::{modal, Modal, Mode, Whirl};
