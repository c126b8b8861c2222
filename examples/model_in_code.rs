//! A geared drive train written in code, without TOML, and its modes; a mistake gets the model file's message.
//!
//! Run: `cargo run --release --example model_in_code`

use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, modes};
use torvib::model::file::{DistributedShaftEntry, OperatingEntry, PropellerEntry};
use torvib::model::{Model, rad_s_to_rpm};

fn main() {
    // engine → elastic coupling → gearbox (3:1 reduction) → 12 m shaft line → propeller
    let model = Model::builder("geared train in code")
        .damped_node("engine", 1200.0, 150.0) // [kg·m²], [N·m·s/rad] to ground
        .node("pinion", 15.0)
        .node("wheel", 140.0)
        .node("propeller", 9000.0) // entrained water included
        .coupling_linear("coupling", "engine", "pinion", 2.0e6, 1.5e3) // [N·m/rad], [N·m·s/rad]
        .gear("gearbox", "pinion", "wheel", 3.0) // ω_pinion = 3·ω_wheel
        .distributed_shaft(DistributedShaftEntry::new("shaft", "wheel", "propeller", 12.0, 0.30, 80.0e9, 7850.0))
        .operating(OperatingEntry {
            rated_power: Some(1.5e6), // [W]
            blades: Some(4),
            speed_node: Some("propeller".into()),
            engine_node: Some("engine".into()),
            engine_orders: vec![6.0],
            ..OperatingEntry::new(200.0, 80.0, 200.0) // propeller rpm
        })
        .propeller(PropellerEntry::new("propeller"))
        .build()
        .unwrap_or_else(|e| panic!("{e}"));

    let rated = model.operating.as_ref().map_or(0.0, |o| o.rated_speed);
    let asm = Assembly::new(&model);
    let r = modes(&asm, &ModeOptions { speed: rated, ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    println!("{}: {} nodes, {} elements, {} DOFs", model.name, model.nodes.len(), model.elements.len(), asm.n());
    println!("  {:>4}  {:>12}  {:>12}  {:>10}", "mode", "f [Hz]", "ω [rad/s]", "residual");
    for (i, m) in r.undamped.iter().enumerate() {
        let kind = if m.rigid { " (rigid)" } else { "" };
        println!("  {i:>4}  {:>12.4}  {:>12.4}  {:>10.1e}{kind}", m.frequency_hz(), m.omega, m.residual);
    }
    println!("damped modes at {} rpm (propeller):", rad_s_to_rpm(rated));
    for m in &r.damped {
        println!("  f = {:>10.4} Hz   ζ = {:.4}", m.frequency_hz(), m.damping_ratio());
    }

    // a mistake is reported as the file's would be, with the key the file would have
    let err = Model::builder("typo")
        .node("engine", 1200.0)
        .node("propeller", 9000.0)
        .shaft("shaft", "engine", "propellor", 1e7)
        .build()
        .unwrap_err();
    println!("{err}");
}
