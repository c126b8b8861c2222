//! The ice-class 20 % resonance-margin check.
//!
//! Finnish-Swedish Ice Class Rules 2017 (TRAFICOM/4795/03.04.01.00/2019), §6.5.3, DNV Rules for Ships Pt.6
//! Ch.6 §2 (ICE classes) and IACS UR I3 §I3.6: a torsional vibration analysis in the time domain is required
//! when there is a first blade-order (order Z) torsional resonance within the operating speed range extended
//! 20 % above the maximum and 20 % below the minimum operating speed.
//!
//! torvib treats the widened range [0.8·n_min, 1.2·n_max] as **closed**: a resonance on its edge — within a
//! relative 1e-9 of it, the root-finding tolerance — counts as inside, and the check fails (the conservative
//! reading). Resonance speeds come from the Campbell crossings (root finding, not a grid).

use super::campbell::{Crossing, OrderLine, campbell};
use super::modes::{ModeOptions, undamped_modes};
use crate::assembly::Assembly;
use crate::error::{Error, InputError};

/// Relative tolerance on the edges of the widened range [-].
pub const EDGE_TOLERANCE: f64 = 1e-9;

/// Result of the margin check.
#[derive(Debug, Clone)]
pub struct Margin {
    /// Blade order Z [-].
    pub blade_order: u32,
    /// Operating range of the speed node [rad/s].
    pub operating_range: [f64; 2],
    /// Widened range checked [rad/s].
    pub checked_range: [f64; 2],
    /// Margin (0.2) [-].
    pub margin: f64,
    /// Blade-order resonances inside the widened range.
    pub resonances: Vec<Crossing>,
    /// True when there is none.
    pub pass: bool,
}

/// Check the first blade-order resonance margin `margin` (0.2 for the rules).
pub fn margin_check(asm: &Assembly, margin: f64) -> Result<Margin, Error> {
    let model = &asm.model;
    let op = model.operating.as_ref().ok_or_else(|| {
        InputError::key(&model.source, "operating", "missing: the margin check needs the [operating] range")
    })?;
    let z = op.blades.ok_or_else(|| {
        InputError::key(&model.source, "operating.blades", "missing: the margin check needs the number of blades")
    })?;
    let ratio = model.propeller.as_ref().map_or(1.0, |p| model.speed_ratios[p.node]);
    let line = OrderLine { order: f64::from(z), ratio, label: format!("blade {z}") };
    let lo = (1.0 - margin) * op.min_speed;
    let hi = (1.0 + margin) * op.max_speed;
    // enough modes to reach above the highest blade-order frequency of the widened range
    let fmax = line.frequency_hz(hi);
    let mut count = 8usize.min(asm.n());
    loop {
        let und = undamped_modes(asm, count, &ModeOptions::default())?;
        let top = und.last().map_or(0.0, |m| m.frequency_hz());
        if top > 1.5 * fmax || count >= asm.n() {
            break;
        }
        count = (2 * count).min(asm.n());
    }
    let flexible = count.saturating_sub(asm.rigid_modes).max(1);
    // grid a little beyond both edges, so that edge crossings are bracketed
    let (a, b) = (lo * (1.0 - 0.01), hi * (1.0 + 0.01));
    let steps = 201;
    let speeds: Vec<f64> = (0..steps).map(|i| a + (b - a) * i as f64 / (steps - 1) as f64).collect();
    let table = campbell(asm, &speeds, flexible, std::slice::from_ref(&line)).map_err(Error::from)?;
    let resonances: Vec<Crossing> = table
        .crossings
        .into_iter()
        .filter(|c| c.speed >= lo * (1.0 - EDGE_TOLERANCE) && c.speed <= hi * (1.0 + EDGE_TOLERANCE))
        .collect();
    let pass = resonances.is_empty();
    Ok(Margin {
        blade_order: z,
        operating_range: [op.min_speed, op.max_speed],
        checked_range: [lo, hi],
        margin,
        resonances,
        pass,
    })
}
