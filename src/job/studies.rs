//! `torvib studies`: every study of one coupling — the rig against frequency, hysteresis loops and chamber
//! states, the static stiffness against the geometry, and the sweeps against C_d, the bulk modulus and the air.

use crate::coupling::hydraulic::HydraulicCoupling;
use crate::coupling::hydraulic::rig::studies::{StaticStudy, SweepStudy};
use crate::coupling::hydraulic::rig::{self, RigOptions, RigPoint};
use crate::error::Error;

/// The results of every coupling study, in the order the studies page shows them.
pub struct StudiesResults {
    /// The rig at the catalogue frequencies (thesis figs 4.8, 4.9), at the default rig options.
    pub sweep: Vec<RigPoint>,
    /// The rig at 0.1, 0.3, 1 and 2·ω0, for the hysteresis loops and chamber states (figs 4.6, 4.7, 4.11–4.14).
    pub loops: Vec<RigPoint>,
    /// The static stiffness against h, r1 and r2 (figs 4.2–4.4).
    pub statics: Vec<StaticStudy>,
    /// The rig against the discharge coefficient, the bulk modulus and the air fraction, in that order.
    pub sweeps: Vec<SweepStudy>,
}

/// Run every study of coupling `c`: 6 catalogue frequencies with `quick`, else 16. The two rig sweeps show a
/// progress bar on stderr unless `quiet`.
pub fn run(c: &HydraulicCoupling, quick: bool, quiet: bool) -> Result<StudiesResults, Error> {
    let o = RigOptions::default();
    let w = rig::studies::catalogue_frequencies(c, if quick { 6 } else { 16 });
    let sweep = super::rig_sweep(c, &w, &o, quiet)?;
    let w0 = c.catalogue.characteristic_frequency;
    let loops = super::rig_sweep(c, &[0.1 * w0, 0.3 * w0, w0, 2.0 * w0], &o, quiet)?;
    let statics = rig::studies::static_studies(c);
    let sweeps = vec![
        rig::studies::discharge_study(c, &w, &o)?,
        rig::studies::bulk_modulus_study(c, &w, &o)?,
        rig::studies::air_study(c, &w, &o)?,
    ];
    Ok(StudiesResults { sweep, loops, statics, sweeps })
}
