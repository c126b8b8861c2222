//! Campbell table of the bundled reference drive train and the ice-class ±20 % first-blade-order margin verdict.
//!
//! Run: `cargo run --release --example campbell_table`

use torvib::assembly::Assembly;
use torvib::linear::{campbell, default_order_lines, margin_check};
use torvib::model::{rad_s_to_rpm, reference_model, rpm_to_rad_s};
use torvib::report::linear::{campbell_tables, margin_text};

fn main() {
    // the bundled data/reference_drive_train.toml, as `torvib campbell` loads it without --model
    let model = reference_model();
    let asm = Assembly::new(&model);
    println!("{} ({})\n", model.name, model.source);

    // speeds of the speed node (propeller): 0 … 1.3 × the top operating speed, 14 rows
    let op = model.operating.as_ref().expect("the reference model has an [operating] section");
    let top = 1.3 * rad_s_to_rpm(op.max_speed.max(op.rated_speed));
    let steps = 14;
    let speeds: Vec<f64> = (0..steps).map(|i| rpm_to_rad_s(top * i as f64 / (steps - 1) as f64)).collect();
    // the three lowest flexible modes against the engine orders and blade orders Z, 2Z
    let orders = default_order_lines(&asm);
    let c = campbell(&asm, &speeds, 3, &orders).unwrap_or_else(|e| panic!("{e}"));
    let (table, crossings) = campbell_tables(&c);
    print!("{}", table.render());
    println!();
    print!("{}", crossings.render());
    println!();

    // the rules' margin: no blade-order-Z resonance in [0.8·n_min, 1.2·n_max]
    let m = margin_check(&asm, 0.2).unwrap_or_else(|e| panic!("{e}"));
    print!("{}", margin_text(&m));
    println!(
        "Verdict: {} ({} blade-order resonance(s) between {:.1} and {:.1} rpm)",
        if m.pass { "PASS" } else { "FAIL" },
        m.resonances.len(),
        rad_s_to_rpm(m.checked_range[0]),
        rad_s_to_rpm(m.checked_range[1])
    );
}
