//! Linear rotordynamics: modal analysis, critical speeds, Campbell diagram, unbalance response.

mod calibration;
mod campbell;
mod critical;
pub mod modal;
mod stability;
pub mod unbalance;

pub use campbell::{campbell, Campbell};
pub use critical::{critical_speeds, critical_speeds_detailed, critical_speeds_with};
pub use modal::{modal, Extent, Modal, ModalBasis, Mode, Whirl};
pub use stability::{stability_threshold, Threshold};
pub use unbalance::{response_at, unbalance_response, Peak, UnbalanceResponse};
