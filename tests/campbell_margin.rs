//! Campbell crossings by root finding and the ice-class 20 % margin check.

mod common;

use common::{temp_file, torvib, two_inertia};
use std::f64::consts::PI;
use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, OrderLine, campbell, margin_check, modes};
use torvib::model::{Model, rpm_to_rad_s};

fn asm(text: &str) -> Assembly {
    Assembly::new(&Model::from_toml(text, "test.toml").unwrap_or_else(|e| panic!("{e}")))
}

fn grid(from_rpm: f64, to_rpm: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| rpm_to_rad_s(from_rpm + (to_rpm - from_rpm) * i as f64 / (n - 1) as f64)).collect()
}

#[test]
fn crossings_of_a_speed_independent_model_are_60_f_over_order() {
    // five inertias, relative damping, no propeller: nothing depends on speed
    let mut t = String::from("name = 'chain'\n");
    for (i, j) in [9000.0, 30.0, 200.0, 50.0, 16000.0].iter().enumerate() {
        t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {j}\ndamping = 50.0\n");
    }
    for (i, k) in [1.4e7, 3.0e8, 2.0e8, 1.3e7].iter().enumerate() {
        t += &format!("[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {k}\ndamping = 1e3\n", i + 1);
    }
    let a = asm(&t);
    let r = modes(&a, &ModeOptions::default()).unwrap();
    let lines: Vec<OrderLine> =
        [1.0, 4.0, 7.0, 14.0].iter().map(|&o| OrderLine { order: o, ratio: 1.0, label: format!("{o}") }).collect();
    let c = campbell(&a, &grid(0.0, 6000.0, 37), 4, &lines).unwrap();
    assert!(!c.crossings.is_empty());
    for x in &c.crossings {
        let f = r.damped[x.mode - 1].frequency_hz();
        let exact = 60.0 * f / x.order;
        assert!((x.speed_rpm() - exact).abs() / exact < 1e-9, "{} vs {exact}", x.speed_rpm());
    }
    // every mode below the highest line at 6000 rpm crosses every line whose top exceeds it
    for (j, m) in r.damped.iter().take(4).enumerate() {
        for l in &lines {
            let crosses = l.order * 6000.0 / 60.0 > m.frequency_hz();
            let found = c.crossings.iter().any(|x| x.mode == j + 1 && x.order == l.order);
            assert_eq!(crosses, found, "mode {} order {}", j + 1, l.order);
        }
    }
}

#[test]
fn crossings_with_speed_dependent_propeller_damping_satisfy_the_resonance_condition() {
    let a = Assembly::new(&torvib::model::reference_model());
    let lines = torvib::linear::default_order_lines(&a);
    let c = campbell(&a, &grid(0.0, 200.0, 41), 3, &lines).unwrap();
    assert!(c.crossings.len() >= 8);
    for x in &c.crossings {
        // re-evaluate the modes at the crossing speed: f_mode(n) = order·ratio·n/60
        let r = modes(&a, &ModeOptions { speed: x.speed, count: Some(4), ..ModeOptions::default() }).unwrap();
        let f = r.damped[x.mode - 1].frequency_hz();
        let line = lines.iter().find(|l| l.label == x.label).unwrap();
        let want = line.frequency_hz(x.speed);
        assert!((f - want).abs() / want < 1e-9, "{}: {f} vs {want}", x.label);
    }
}

#[test]
fn geared_blade_order_line_uses_the_propeller_shaft_speed() {
    // engine –k– gear (ratio 3) – propeller shaft; speed node = engine; blade order 4 at propeller speed
    let t = "name = 'g'\n\
        [[inertia]]\nname = 'eng'\ninertia = 400.0\n[[inertia]]\nname = 'pinion'\ninertia = 5.0\n\
        [[inertia]]\nname = 'wheel'\ninertia = 60.0\n[[inertia]]\nname = 'prop'\ninertia = 3000.0\n\
        [[shaft]]\nname = 's1'\nfrom = 'eng'\nto = 'pinion'\nstiffness = 2.0e6\n\
        [[gear]]\nname = 'gb'\nfrom = 'pinion'\nto = 'wheel'\nratio = 3.0\n\
        [[shaft]]\nname = 's2'\nfrom = 'wheel'\nto = 'prop'\nstiffness = 8.0e6\n\
        [operating]\nrated_speed_rpm = 900.0\nmin_speed_rpm = 300.0\nmax_speed_rpm = 900.0\nblades = 4\nspeed_node = 'eng'\n\
        [propeller]\nnode = 'prop'\nlaw_coefficient = 0.0\n";
    let a = asm(t);
    let lines = torvib::linear::default_order_lines(&a);
    let blade = lines.iter().find(|l| l.label == "blade 4").unwrap();
    assert!((blade.ratio - 1.0 / 3.0).abs() < 1e-15);
    let r = modes(&a, &ModeOptions::default()).unwrap();
    let c = campbell(&a, &grid(0.0, 20000.0, 21), 2, std::slice::from_ref(blade)).unwrap();
    for x in &c.crossings {
        let exact = 60.0 * r.damped[x.mode - 1].frequency_hz() / (4.0 / 3.0);
        assert!((x.speed_rpm() - exact).abs() / exact < 1e-9);
    }
    assert_eq!(c.crossings.len(), 2);
}

/// A two-inertia model whose only flexible mode has frequency f [Hz], with Z = 4 and range 60–150 rpm.
fn margin_model(f: f64) -> String {
    let (j1, j2) = (9000.0, 16000.0);
    let w = 2.0 * PI * f;
    let k = w * w * j1 * j2 / (j1 + j2);
    two_inertia(
        j1,
        j2,
        k,
        0.0,
        "[operating]\nrated_speed_rpm = 150.0\nmin_speed_rpm = 60.0\nmax_speed_rpm = 150.0\nblades = 4\n",
    )
}

fn run_margin(f: f64, name: &str) -> (i32, serde_json::Value) {
    let path = temp_file(name, &margin_model(f));
    let (code, out, err) = torvib(&["margin", path.to_str().unwrap(), "--json"]);
    assert!(err.is_empty() || code != 2, "{err}");
    (code, serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}")))
}

#[test]
fn margin_fails_inside_the_widened_range_and_passes_outside() {
    // resonance at 100 rpm: f = 4·100/60 Hz
    let (code, doc) = run_margin(4.0 * 100.0 / 60.0, "inside.toml");
    assert_eq!(code, 1);
    assert_eq!(doc["pass"], false);
    let r = &doc["resonances"][0];
    assert!((r["speed_rpm"].as_f64().unwrap() - 100.0).abs() < 1e-9 * 100.0);
    assert_eq!(doc["blade_order"], 4);
    assert_eq!(doc["checked_range_rpm"][0].as_f64().unwrap(), 48.0);
    assert!((doc["checked_range_rpm"][1].as_f64().unwrap() - 180.0).abs() < 1e-12);
    // moved to 200 rpm: outside [48, 180]
    let (code, doc) = run_margin(4.0 * 200.0 / 60.0, "outside.toml");
    assert_eq!(code, 0);
    assert_eq!(doc["pass"], true);
    assert_eq!(doc["resonances"].as_array().unwrap().len(), 0);
    // below the range: 40 rpm
    let (code, _) = run_margin(4.0 * 40.0 / 60.0, "below.toml");
    assert_eq!(code, 0);
}

#[test]
fn margin_edges_are_closed_a_resonance_at_exactly_20_percent_beyond_fails() {
    // exactly 1.2 × 150 = 180 rpm and 0.8 × 60 = 48 rpm: inside (documented: the widened range is closed)
    for (rpm, name) in [(180.0, "edge_hi.toml"), (48.0, "edge_lo.toml")] {
        let (code, doc) = run_margin(4.0 * rpm / 60.0, name);
        assert_eq!(code, 1, "{rpm} rpm");
        assert_eq!(doc["pass"], false);
    }
    // a relative 1e-6 beyond either edge: outside
    for (rpm, name) in [(180.0 * (1.0 + 1e-6), "beyond_hi.toml"), (48.0 * (1.0 - 1e-6), "beyond_lo.toml")] {
        let (code, doc) = run_margin(4.0 * rpm / 60.0, name);
        assert_eq!(code, 0, "{rpm} rpm");
        assert_eq!(doc["pass"], true);
    }
}

#[test]
fn reference_drive_train_needs_a_transient_analysis() {
    // its first mode (≈ 5.5 Hz) meets the blade order inside 48–180 rpm: exactly why issue 4 exists
    let a = Assembly::new(&torvib::model::reference_model());
    let m = margin_check(&a, 0.2).unwrap();
    assert!(!m.pass);
    let r = modes(&a, &ModeOptions { speed: m.resonances[0].speed, ..ModeOptions::default() }).unwrap();
    let f = r.damped[0].frequency_hz();
    assert!((m.resonances[0].speed_rpm() - 60.0 * f / 4.0).abs() < 1e-6);
}
