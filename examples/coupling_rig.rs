//! Virtual test rig on the bundled BC 110/10/45 coupling: dynamic stiffness [MN·m/rad] and damping κ vs the catalogue.
//!
//! Run: `cargo run --release --example coupling_rig`

use std::time::Instant;
use torvib::coupling::hydraulic::rig::studies::catalogue_frequencies;
use torvib::coupling::hydraulic::rig::{RigOptions, sweep};
use torvib::coupling::hydraulic::{bc_110, statics};

fn main() {
    let c = bc_110();
    let opts = RigOptions::default();
    println!(
        "{}: {} cells, ω0 = {} rad/s, T_KN = {:.1} kN·m, C_Tstat = {:.3} MN·m/rad (springs alone {:.3} MN·m/rad)",
        c.name,
        c.cells(),
        c.catalogue.characteristic_frequency,
        c.catalogue.nominal_torque / 1e3,
        c.catalogue.static_stiffness / 1e6,
        statics::free_oil_stiffness(&c) / 1e6
    );
    println!(
        "Torque amplitude {:.0} % of T_KN = {:.1} kN·m, run to a periodic steady state (tolerance {:.0e})\n",
        100.0 * opts.amplitude_fraction,
        opts.amplitude_fraction * c.catalogue.nominal_torque / 1e3,
        opts.steady_tolerance
    );
    // four frequencies from 0.05·ω0 to 2·ω0, log-spaced (the catalogue comparison's range)
    let omegas = catalogue_frequencies(&c, 4);
    let start = Instant::now();
    let points = sweep(&c, &omegas, &opts).unwrap_or_else(|e| panic!("{e}"));
    let elapsed = start.elapsed().as_secs_f64();
    println!(
        "{:>10} {:>8} {:>16} {:>8} {:>18} {:>8} {:>7} {:>12}",
        "ω [rad/s]", "f [Hz]", "K [MN·m/rad]", "κ [-]", "K_cat [MN·m/rad]", "κ_cat", "cycles", "energy err"
    );
    for p in &points {
        println!(
            "{:>10.2} {:>8.3} {:>16.4} {:>8.4} {:>18.4} {:>8.4} {:>7} {:>12.1e}",
            p.omega,
            p.omega / (2.0 * std::f64::consts::PI),
            p.dynamic_stiffness / 1e6,
            p.damping_factor,
            p.catalogue.0 / 1e6,
            p.catalogue.1,
            p.cycles,
            p.energy.relative_error()
        );
    }
    println!("\n{} frequencies in {elapsed:.2} s (K = ΔT/Δφ, κ = ψ/2π from the steady hysteresis loop)", points.len());
}
