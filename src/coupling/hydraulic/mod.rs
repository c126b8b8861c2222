//! The Geislinger coupling as a physical model (thesis chapter 3): radial leaf springs with exact modes and
//! residual flexibility, oil chambers with pressure states, the slit between them, and the twist limiter.
//!
//! - [`params`]: the parameter file and the derived geometry (thesis Tables A.1–A.6, eqs A.1–A.11);
//! - [`oil`]: compressibility (air, vapour-pressure floor) and the slit flow laws;
//! - [`cell`]: one spring/chamber cell condensed to constant matrices;
//! - [`element`]: the coupling as one time-domain element (cells, chambers, slit, limiter and its events,
//!   energy), used as it is by the rig and the drive train;
//! - [`statics`]: closed-form static stiffness (free oil, trapped oil), for tests and calibration.
//!
//! n identical cells deform alike (thesis eq 3.6): one cell is modelled and its forces scaled by n (shown by
//! a test to equal modelling every cell).

pub mod beam;
pub mod cell;
pub mod element;
pub mod linear;
pub mod oil;
pub mod params;
pub mod rig;
pub mod statics;

pub use cell::CellModel;
pub use oil::{Oil, SlitLaw, SlitLawKind};
pub use params::HydraulicCoupling;

/// The bundled parameter file of the BC 110/10/45 UC/L coupling: the thesis's geometry (Tables A.1–A.6)
/// calibrated to the catalogue curves by `torvib calibrate` (the fitted values are marked in the file).
pub const BC_110_TOML: &str = include_str!("../../../data/bc_110_10_45.toml");

/// Name of the bundled parameter file in messages.
pub const BC_110_SOURCE: &str = "data/bc_110_10_45.toml (bundled)";

/// The thesis's variant of the BC 110/10/45 file: its geometry, oil and slit as the thesis gives them, the spring
/// height calibrated to C_Tstat at load time, nothing fitted to the catalogue curves.
pub const BC_110_THESIS_TOML: &str = include_str!("../../../data/bc_110_10_45_thesis.toml");

/// Name of the thesis's variant file in messages.
pub const BC_110_THESIS_SOURCE: &str = "data/bc_110_10_45_thesis.toml (bundled)";

/// The thesis's variant of the BC 110/10/45 coupling (uncalibrated oil and slit).
pub fn bc_110_thesis() -> HydraulicCoupling {
    HydraulicCoupling::from_toml(BC_110_THESIS_TOML, BC_110_THESIS_SOURCE).expect("bundled coupling file is valid")
}

/// The bundled (calibrated) BC 110/10/45 coupling.
pub fn bc_110() -> HydraulicCoupling {
    HydraulicCoupling::from_toml(BC_110_TOML, BC_110_SOURCE).expect("bundled coupling file is valid")
}
