//! Upper bounds on every command-line count and range on every tolerance: a value beyond them is bad input (exit
//! 2, naming the option and the bound) instead of hours of work or gigabytes of memory. Each bound says why.

use crate::error::{Error, InputError};

/// Speeds of a Campbell table or a forced-response sweep (`--steps`): one eigen-solution each (≈ 0.26 ms for the
/// reference train, far more for large models); 10 000 speeds resolve far more than a plot's ≈ 1 000 pixels, and
/// the crossings are found by root finding, not by the grid.
pub const MAX_SPEED_STEPS: usize = 10_000;

/// Frequencies of a transfer function (`response --points`): 10 000 points of a 1 000-inertia chain take 0.42 s,
/// so 100 000 is a few seconds and ≈ 10 MB of JSON.
pub const MAX_RESPONSE_POINTS: usize = 100_000;

/// Modes asked for (`--count`): every mode stores a shape over every node, so 1 000 modes of a 10 000-inertia
/// model is 80 MB of shapes (and a Lanczos basis of that size); the default is 12.
pub const MAX_MODE_COUNT: usize = 1_000;

/// Order lines of a Campbell table (`--orders`): each is root-found against every mode; 100 lines are more than a
/// diagram can show.
pub const MAX_ORDER_LINES: usize = 100;

/// Frequencies of the catalogue formulas (`catalogue --omega-rad-s`): closed forms, ≈ 100 bytes of output each.
pub const MAX_CATALOGUE_FREQUENCIES: usize = 100_000;

/// Frequencies of rig runs (`rig`, `calibrate --omega-rad-s`): each is a time-domain run to a periodic steady
/// state (≈ 20 ms … 1 s, more at high ω), and a calibration runs them once per evaluation.
pub const MAX_RIG_FREQUENCIES: usize = 200;

/// Rig runs of an amplitude table (`rig --amplitudes` × frequencies): 1 000 runs are minutes on two cores.
pub const MAX_RIG_RUNS: usize = 1_000;

/// Coupling cells (`--cells`): stiffness and nominal torque scale with the count (the model integrates one cell),
/// so the bound is physical: built Geislinger couplings have 8–40 cells; beyond 1 000 the model stands for no
/// coupling and its limiter stiffness (∝ n) makes the time-domain problem needlessly stiff.
pub const MAX_CELLS: usize = 1_000;

/// Entries of each ice-sweep list (`--classes`, `--cases`, `--speed-factors`, `--start-angles-deg`,
/// `--couplings`) and the random cases (`--random`).
pub const MAX_SWEEP_LIST: usize = 1_000;

/// Cases of one sweep (the product of the lists plus `--random`), over every shard: each is a time-domain run of
/// ≈ 0.2–1 s, so 10 000 cases are hours of CPU; split larger studies into several sweeps.
pub const MAX_SWEEP_CASES: usize = 10_000;

/// Smallest solver relative tolerance of a time-domain run or a rig run (`--rtol`) [-]. The absolute
/// tolerances scale with it (1 J on the energy integrals at 1e-6), so at 1e-12 the energies of the reference case
/// (≈ 5e7 J) would be asked for to 2e-14 of their size — the rounding floor of f64 sums — and RADAU5's internal
/// tolerance 0.1·rtol^(2/3) ≈ 1e-9 leaves its Newton test (10u/rtol') little room. Measured on the reference case
/// with the linear coupling: 26 000 steps at 1e-9, 58 000 at 1e-11.
pub const MIN_RTOL: f64 = 1e-10;

/// Smallest `--rtol` of a time-domain run with the hydraulic coupling [-]: its oil states reach their rounding
/// floor near 1e-8 (reference case: 297 000 steps, 39 % rejected, 36 s at 1e-8; not finished in 120 s at 1e-9).
pub const MIN_RTOL_HYDRAULIC: f64 = 1e-8;

/// Largest `--rtol` [-]: RADAU5's internal tolerance is then 0.1·rtol^(2/3) ≈ 5e-3; coarser results are not worth
/// printing.
pub const MAX_RTOL: f64 = 1e-2;

/// Range of the steady-state tolerance of the rig (`--steady-tolerance`) [-]: below 1e-10 the cycle-to-cycle
/// change is below the solver's own accuracy (≥ [`MIN_RTOL`]); above 0.1 the loop is not steady.
pub const STEADY_TOLERANCE_RANGE: (f64, f64) = (1e-10, 0.1);

/// Range of the settling tolerance of an ice run (`--settling-tolerance`) [-]: the monitor's interpolation error
/// is ≈ 1e-9 of the harmonic's amplitude (so nothing below is measurable); above 0.5 the train has not settled.
pub const SETTLING_TOLERANCE_RANGE: (f64, f64) = (1e-9, 0.5);

/// Range of the calibration's targets (`--stiffness-tolerance`, `--damping-tolerance`) [-]: below 1e-4 the rig's
/// own accuracy at the fit's tolerances (rtol 1e-6, steady 1e-5) dominates; above 1 the target says nothing.
pub const CALIBRATION_TOLERANCE_RANGE: (f64, f64) = (1e-4, 1.0);

/// Largest step budget of a time-domain run (`--max-steps`): 20× the default ([`crate::transient::DEFAULT_MAX_STEPS`]),
/// about an hour of work; the wall-clock budget ([`MAX_WALL_TIME`]) bounds it in time anyway.
pub const MAX_STEP_BUDGET: usize = 100_000_000;

/// Largest wall-clock budget of a time-domain run (`--max-wall-time`) \[s\]: one day.
pub const MAX_WALL_TIME: f64 = 86_400.0;

/// `value` of `option` must lie in 1 … `max` (`what` names the unit counted).
pub fn count(option: &str, value: usize, max: usize, what: &str) -> Result<usize, Error> {
    if value == 0 || value > max {
        return Err(InputError::argument(option, format!("must be 1 … {max} {what}, got {value}")).into());
    }
    Ok(value)
}

/// A list given to `option` must hold 1 … `max` entries.
pub fn list_len<T>(option: &str, list: &[T], max: usize) -> Result<(), Error> {
    if list.is_empty() || list.len() > max {
        return Err(
            InputError::argument(option, format!("give 1 … {max} values (the bound), got {}", list.len())).into()
        );
    }
    Ok(())
}

/// A tolerance given to `option` must lie in `lo` … `hi`.
pub fn tolerance(option: &str, value: f64, (lo, hi): (f64, f64)) -> Result<f64, Error> {
    if !(value.is_finite() && value >= lo && value <= hi) {
        return Err(InputError::argument(option, format!("must lie in {lo:e} … {hi:e}, got {value:e}")).into());
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_name_the_option_and_the_bound() {
        let e = count("--steps", 1_000_000_000, MAX_SPEED_STEPS, "speeds").unwrap_err().to_string();
        assert!(e.contains("--steps") && e.contains("10000") && e.contains("1000000000"), "{e}");
        assert!(count("--steps", 0, 10, "speeds").is_err());
        assert_eq!(count("--steps", 10, 10, "speeds").unwrap(), 10);
        let e = tolerance("--rtol", 1e-12, (MIN_RTOL, MAX_RTOL)).unwrap_err().to_string();
        assert!(e.contains("--rtol") && e.contains("1e-10") && e.contains("1e-12"), "{e}");
        assert!(tolerance("--rtol", f64::NAN, (MIN_RTOL, MAX_RTOL)).is_err());
        assert!(list_len("--orders", &[1.0; 101], MAX_ORDER_LINES).is_err());
        assert!(list_len::<f64>("--orders", &[], MAX_ORDER_LINES).is_err());
    }
}
