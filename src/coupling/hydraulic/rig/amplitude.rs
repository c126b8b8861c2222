//! Amplitude dependence: what the physical model knows and the catalogue does not. The catalogue gives one
//! C_Tdyn(ω) and κ(ω) (at its test amplitude); the model's gas spring and its orifice loss make both depend on
//! the torque amplitude. The rig is run at every (ω, amplitude) pair, all in parallel; as the amplitude goes to
//! zero every point tends to the linearised model (a test shows it).

use super::{RigOptions, RigPoint, run_point};
use crate::coupling::hydraulic::HydraulicCoupling;
use crate::error::ComputeError;
use rayon::prelude::*;

/// The default amplitudes: 1 %, 10 %, 30 % and 100 % of T_KN [-].
pub const DEFAULT_AMPLITUDES: [f64; 4] = [0.01, 0.1, 0.3, 1.0];

/// The default frequencies of the amplitude table: 0.1, 0.5 and 1.0·ω0 [rad/s].
pub fn default_frequencies(c: &HydraulicCoupling) -> Vec<f64> {
    let w0 = c.catalogue.characteristic_frequency;
    vec![0.1 * w0, 0.5 * w0, w0]
}

/// Run the rig at every frequency of `omegas` [rad/s] and every amplitude of `fractions` (of T_KN) [-], in
/// parallel; the result is ordered by frequency, then amplitude.
pub fn amplitude_sweep(
    c: &HydraulicCoupling,
    omegas: &[f64],
    fractions: &[f64],
    opts: &RigOptions,
) -> Result<Vec<RigPoint>, ComputeError> {
    let na = fractions.len();
    (0..omegas.len() * na)
        .into_par_iter()
        .map(|k| {
            let o = RigOptions { amplitude_fraction: fractions[k % na], ..opts.clone() };
            run_point(c, omegas[k / na], &o)
        })
        .collect()
}
