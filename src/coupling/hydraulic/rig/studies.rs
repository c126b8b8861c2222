//! Parameter studies of the physical coupling model (thesis chapter 4), as data: each returns the numbers a
//! table or a plot shows.

use super::{RigOptions, RigPoint, sweep};
use crate::coupling::hydraulic::{HydraulicCoupling, statics};
use crate::error::ComputeError;

/// Frequencies of the catalogue comparison: 0.05·ω0 … 2·ω0 (thesis figs 4.8, 4.9) [rad/s].
pub fn catalogue_frequencies(c: &HydraulicCoupling, points: usize) -> Vec<f64> {
    let w0 = c.catalogue.characteristic_frequency;
    let (a, b) = (0.05f64, 2.0f64);
    (0..points).map(|i| w0 * a * (b / a).powf(i as f64 / (points - 1).max(1) as f64)).collect()
}

/// Static stiffness (free oil, trapped oil) against one geometric parameter (thesis figs 4.2–4.4).
#[derive(Debug, Clone)]
pub struct StaticStudy {
    /// Parameter name and unit, e.g. "spring height h \[m\]".
    pub parameter: String,
    /// Parameter values.
    pub values: Vec<f64>,
    /// Springs alone [N·m/rad].
    pub free_oil: Vec<f64>,
    /// Springs and trapped oil [N·m/rad].
    pub trapped_oil: Vec<f64>,
}

/// Static stiffness against the spring height h, the inner radius r1 and the outer radius r2 (±30 % around the
/// model's values, 21 points each).
pub fn static_studies(c: &HydraulicCoupling) -> Vec<StaticStudy> {
    let span = |x: f64| -> Vec<f64> { (0..21).map(|i| x * (0.7 + 0.6 * i as f64 / 20.0)).collect() };
    let mut out = Vec::new();
    let make = |name: &str, values: Vec<f64>, set: &dyn Fn(&HydraulicCoupling, f64) -> HydraulicCoupling| StaticStudy {
        parameter: name.to_string(),
        free_oil: values.iter().map(|&v| statics::free_oil_stiffness(&set(c, v))).collect(),
        trapped_oil: values.iter().map(|&v| statics::trapped_oil_stiffness(&set(c, v)).unwrap_or(f64::NAN)).collect(),
        values,
    };
    out.push(make("spring height h [m]", span(c.spring_height()), &|c, v| c.with_spring_height(v)));
    let r1s: Vec<f64> =
        span(c.inner_radius()).into_iter().filter(|&r| r < c.outer_radius() - 2.0 * c.spring_height()).collect();
    out.push(make("inner radius r1 [m]", r1s, &|c, v| c.with_radii(v, c.outer_radius())));
    let r2s: Vec<f64> =
        span(c.outer_radius()).into_iter().filter(|&r| r > c.inner_radius() + 2.0 * c.spring_height()).collect();
    out.push(make("outer radius r2 [m]", r2s, &|c, v| c.with_radii(c.inner_radius(), v)));
    out
}

/// Rig sweeps for several values of one parameter.
#[derive(Debug, Clone)]
pub struct SweepStudy {
    /// What varies, e.g. "C_d".
    pub parameter: String,
    /// (value, points) per value.
    pub runs: Vec<(f64, Vec<RigPoint>)>,
}

/// Rig sweeps with C_d = 0.5, 0.6, 0.7 (thesis figs 4.16–4.18).
pub fn discharge_study(c: &HydraulicCoupling, omegas: &[f64], opts: &RigOptions) -> Result<SweepStudy, ComputeError> {
    let mut runs = Vec::new();
    for cd in [0.5, 0.6, 0.7] {
        runs.push((cd, sweep(&c.with_discharge_coefficient(cd), omegas, opts)?));
    }
    Ok(SweepStudy { parameter: "discharge coefficient C_d [-]".into(), runs })
}

/// Rig sweeps with the oil's bulk modulus at 0.5, 1 and 1.5 × its value.
pub fn bulk_modulus_study(
    c: &HydraulicCoupling,
    omegas: &[f64],
    opts: &RigOptions,
) -> Result<SweepStudy, ComputeError> {
    let mut runs = Vec::new();
    for f in [0.5, 1.0, 1.5] {
        let mut m = c.clone();
        m.oil.bulk_modulus *= f;
        runs.push((m.oil.bulk_modulus, sweep(&m, omegas, opts)?));
    }
    Ok(SweepStudy { parameter: "bulk modulus β [Pa]".into(), runs })
}

/// Rig sweeps with entrained air fractions 0, 0.1 % and 1 % at the mean pressure (thesis eqs 2.26–2.27).
pub fn air_study(c: &HydraulicCoupling, omegas: &[f64], opts: &RigOptions) -> Result<SweepStudy, ComputeError> {
    let mut runs = Vec::new();
    for a in [0.0, 0.001, 0.01] {
        let mut m = c.clone();
        m.oil.air_fraction = a;
        runs.push((a, sweep(&m, omegas, opts)?));
    }
    Ok(SweepStudy { parameter: "air fraction α [-]".into(), runs })
}
