//! Flexible couplings: linear, Geislinger catalogue data and (issue 3) the physical hydraulic model.

pub mod catalogue;
pub mod hydraulic;

pub use catalogue::CatalogueCoupling;

/// A catalogue coupling as the model holds it: the catalogue data every analysis uses, and the physical
/// (hydraulic) model of the same coupling that the time domain can use instead — one record, so that a change
/// (such as [`crate::model::Model::with_cells`]) reaches both.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingRecord {
    /// Catalogue data (C_Tstat, ω0, T_KN, member inertias).
    pub catalogue: CatalogueCoupling,
    /// The physical model (`physical_model = "…"`), if given (boxed: it is large beside the other elements).
    pub physical: Option<Box<hydraulic::HydraulicCoupling>>,
}
