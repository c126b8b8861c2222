//! Linear analyses on the assembled system: modes, transfer functions, forced response, Campbell tables and
//! the ice-class resonance margin.

pub mod campbell;
pub mod forced;
pub mod margin;
pub mod modes;
pub mod transfer;
mod zsolve;

pub use campbell::{Campbell, Crossing, OrderLine, campbell, default_order_lines};
pub use forced::{ForcedResponse, forced_response};
pub use margin::{Margin, margin_check};
pub use modes::{DampedMode, ModeOptions, Modes, UndampedMode, modes};
pub use transfer::{TransferFunction, frequency_grid, transfer};
