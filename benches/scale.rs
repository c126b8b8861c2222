//! Scaling bench (issue 12 item 6): time against model size for the lowest 30 modes, a transfer function (FRF)
//! and a Campbell table, on three model families built in code:
//! - `chain`: a free-free chain, J = 10 kg·m², k = 1e6 N·m/rad, relative damping 10 N·m·s/rad;
//! - `tree`: a trunk with one branch of 10 inertias at every trunk node (n/11 branches; 1 000 branches at
//!   11 000 DOFs), same J, k, c;
//! - `twin`: two engine chains into a gear pair (both pinions 3:1 onto one wheel) and one propeller shaft chain,
//!   with the propeller law, so its Campbell table needs one damped solve per speed.
//!
//! Sizes 1e3, 1e4 and 1e5 DOFs; `TORVIB_SCALE_MAX=1000000` adds 1e6, `TORVIB_SCALE_MAX=10000` stops at 1e4.
//! The FRF takes 100 log-spaced frequencies and the Campbell table 20 speeds (the full 10 000-frequency and
//! 200-speed targets are whole-process runs, see README "Scaling").
//!
//! Run: `cargo bench --bench scale -j 1` (the 1e5 row takes several minutes per family).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use torvib::assembly::Assembly;
use torvib::linear::{self, ModeOptions, OrderLine};
use torvib::model::file::{OperatingEntry, PropellerEntry};
use torvib::model::{Model, ModelBuilder, rpm_to_rad_s};

const J: f64 = 10.0;
const K: f64 = 1e6;
const C: f64 = 10.0;

fn line(mut b: ModelBuilder, prefix: &str, from: Option<&str>, n: usize) -> ModelBuilder {
    for i in 0..n {
        b = b.node(format!("{prefix}{i}"), J);
        let prev = if i == 0 { from.map(str::to_string) } else { Some(format!("{prefix}{}", i - 1)) };
        if let Some(p) = prev {
            b = b.damped_shaft(format!("{prefix}s{i}"), p, format!("{prefix}{i}"), K, C);
        }
    }
    b
}

/// A free-free chain of `n` inertias.
pub fn chain(n: usize) -> Model {
    line(Model::builder(format!("chain {n}")), "n", None, n).build().expect("chain model")
}

/// A trunk of n/11 inertias, each with a branch of 10.
pub fn tree(n: usize) -> Model {
    let trunk = (n / 11).max(1);
    let mut b = line(Model::builder(format!("tree {n}")), "t", None, trunk);
    for t in 0..trunk {
        b = line(b, &format!("b{t}_"), Some(&format!("t{t}")), 10);
    }
    b.build().expect("tree model")
}

/// Two engine chains of n/3 inertias, each ending in a pinion geared 3:1 onto one wheel, and a propeller shaft
/// chain of n/3 inertias from the wheel to the propeller.
pub fn twin(n: usize) -> Model {
    let third = (n / 3).max(2);
    let mut b = Model::builder(format!("twin-engine gearbox {n}"));
    b = line(b, "a", None, third);
    b = line(b, "b", None, third);
    b = b.node("pinion_a", 2.0).node("pinion_b", 2.0).node("wheel", 40.0);
    b = b.damped_shaft("a_out", format!("a{}", third - 1), "pinion_a", K, C);
    b = b.damped_shaft("b_out", format!("b{}", third - 1), "pinion_b", K, C);
    b = b.gear("gear_a", "pinion_a", "wheel", 3.0).gear("gear_b", "pinion_b", "wheel", 3.0);
    b = line(b, "p", Some("wheel"), third);
    let prop = format!("p{}", third - 1);
    b.operating(OperatingEntry {
        rated_power: Some(2.0e6),
        blades: Some(4),
        speed_node: Some(prop.clone()),
        engine_node: Some("a0".into()),
        engine_orders: vec![6.0],
        ..OperatingEntry::new(150.0, 60.0, 150.0)
    })
    .propeller(PropellerEntry::new(prop))
    .build()
    .expect("twin-engine model")
}

fn sizes() -> Vec<usize> {
    let max: f64 = std::env::var("TORVIB_SCALE_MAX").ok().and_then(|v| v.parse().ok()).unwrap_or(1e5);
    [1e3, 1e4, 1e5, 1e6].into_iter().filter(|&n| n <= max).map(|n| n as usize).collect()
}

type Family = (&'static str, fn(usize) -> Model);

const FAMILIES: [Family; 3] = [("chain", chain), ("tree", tree), ("twin", twin)];

fn bench_modes(c: &mut Criterion) {
    let mut g = c.benchmark_group("scale_modes30");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, make) in FAMILIES {
        for n in sizes() {
            let asm = Assembly::new(&make(n));
            let opts = ModeOptions { count: Some(30), ..ModeOptions::default() };
            g.bench_with_input(BenchmarkId::new(name, n), &asm, |b, asm| {
                b.iter(|| black_box(linear::modes(asm, &opts).expect("modes")))
            });
        }
    }
    g.finish();
}

fn bench_frf(c: &mut Criterion) {
    let mut g = c.benchmark_group("scale_frf100");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, make) in FAMILIES {
        for n in sizes() {
            let model = make(n);
            let asm = Assembly::new(&model);
            let last = model.nodes.last().expect("nodes").name.clone();
            let freqs = linear::frequency_grid(0.01, 50.0, 100, true);
            g.bench_with_input(BenchmarkId::new(name, n), &asm, |b, asm| {
                let out = asm.output(&last).expect("output");
                b.iter(|| black_box(linear::transfer(asm, 0.0, 0, &[out], &freqs).expect("transfer")))
            });
        }
    }
    g.finish();
}

fn bench_campbell(c: &mut Criterion) {
    let mut g = c.benchmark_group("scale_campbell20");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, make) in FAMILIES {
        for n in sizes() {
            let asm = Assembly::new(&make(n));
            let speeds: Vec<f64> = (0..20).map(|i| rpm_to_rad_s(10.0 + 7.0 * i as f64)).collect();
            let lines = vec![OrderLine { order: 4.0, ratio: 1.0, label: "order 4".into() }];
            g.bench_with_input(BenchmarkId::new(name, n), &asm, |b, asm| {
                b.iter(|| black_box(linear::campbell(asm, &speeds, 12, &lines).expect("campbell")))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench_modes, bench_frf, bench_campbell);
criterion_main!(benches);
