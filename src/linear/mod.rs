//! Linear analyses on the assembled system: modes, transfer functions, forced response, Campbell tables,
//! the ice-class resonance margin and the synthesis of harmonic orders over an engine cycle.

pub mod campbell;
pub mod forced;
pub mod margin;
pub mod modes;
pub mod synthesis;
pub mod transfer;
pub mod tva;

pub use campbell::{Campbell, Crossing, OrderLine, campbell, default_order_lines};
pub use forced::{
    Excitation, ForcedResponse, HarmonicLoad, PhasorResponse, SpeedResponse, forced_response, model_excitation,
    phasor_response,
};
pub use margin::{Margin, margin_check};
pub use modes::{DampedMode, ModeOptions, Modes, UndampedMode, modes};
pub use synthesis::{Synthesis, synthesise};
pub use transfer::{TransferFunction, frequency_grid, transfer};
