//! Natural frequencies [Hz] and eigen residuals of inertia chains; two inertias checked with ω = √(k(J1+J2)/(J1·J2)).
//!
//! Run: `cargo run --release --example chain_modes`

use std::f64::consts::PI;
use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, Modes, modes};
use torvib::model::Model;

/// A free-free chain of inertias `j` [kg·m²] joined by shafts of stiffness `k` [N·m/rad], as model TOML.
fn chain_toml(name: &str, j: &[f64], k: &[f64]) -> String {
    let mut t = format!("name = '{name}'\n");
    for (i, v) in j.iter().enumerate() {
        t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {v}\n");
    }
    for (i, v) in k.iter().enumerate() {
        t += &format!("[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {v}\n", i + 1);
    }
    t
}

fn analyse(name: &str, j: &[f64], k: &[f64]) -> Modes {
    let model = Model::from_toml(&chain_toml(name, j, k), "chain_modes.rs").unwrap_or_else(|e| panic!("{e}"));
    let asm = Assembly::new(&model);
    let r = modes(&asm, &ModeOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    println!("{name}: J = {j:?} kg·m², k = {k:?} N·m/rad");
    println!("  {:>4}  {:>14}  {:>14}  {:>10}", "mode", "f [Hz]", "ω [rad/s]", "residual [-]");
    for (i, m) in r.undamped.iter().enumerate() {
        let kind = if m.rigid { " (rigid)" } else { "" };
        println!("  {:>4}  {:>14.6}  {:>14.6}  {:>10.1e}{kind}", i, m.frequency_hz(), m.omega, m.residual);
    }
    r
}

fn main() {
    // two inertias: one flexible mode with a closed form
    let (j1, j2, k) = (24000.0, 1300.0, 6.0e8);
    let r = analyse("two-inertia", &[j1, j2], &[k]);
    let exact = (k * (j1 + j2) / (j1 * j2)).sqrt();
    let w = r.undamped[1].omega;
    println!(
        "  closed form ω = √(k(J1+J2)/(J1·J2)) = {exact:.9} rad/s = {:.9} Hz; torvib {w:.9} rad/s; rel. error {:.1e}",
        exact / (2.0 * PI),
        ((w - exact) / exact).abs()
    );
    println!();
    // Friswell, Penny, Garvey & Lees (2010), Example 9.7.1: printed 0, 81.21, 141.21, 378.95, 536.36 Hz
    let r =
        analyse("five-inertia (Friswell Ex. 9.7.1)", &[3.5e-3, 3.5e-3, 3.5e-3, 0.15, 0.05], &[12e3, 12e3, 14e3, 10e3]);
    let printed = [0.0, 81.21, 141.21, 378.95, 536.36];
    let worst = r.undamped.iter().zip(printed).map(|(m, p)| (m.frequency_hz() - p).abs()).fold(0.0, f64::max);
    println!("  largest difference from the printed frequencies: {worst:.4} Hz (printed to 0.01 Hz)");
    let max_res = r.undamped.iter().map(|m| m.residual).chain(r.damped.iter().map(|m| m.residual)).fold(0.0, f64::max);
    println!("  largest eigen residual (undamped and damped): {max_res:.1e} (tolerance {:.0e})", r.residual_tolerance);
}
