//! Speed targets of the linear core (issue 2), measured in release mode:
//! - `modes_chain_1000` / `modes_chain_10000`: the whole `torvib modes --count 30 --json` command on a chain
//!   (process start, TOML parsing, assembly, 30 undamped + 30 damped modes, JSON) — targets 1 s and 3 s;
//! - `transfer_chain_1000_x10000`: a 10 000-frequency transfer function of a 1000-inertia chain — target 1 s;
//! - `campbell_reference_200`: a 200-speed Campbell table of the reference drive train — target 0.2 s.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;
use std::process::Command;
use std::time::Duration;
use torvib::assembly::Assembly;
use torvib::linear::{campbell, default_order_lines, frequency_grid, transfer};
use torvib::model::{Model, reference_model, rpm_to_rad_s};

/// A chain of n inertias (10–16 kg·m², absolute damping 0.5) joined by shafts (1.0–1.4 MN·m/rad, damping 20).
fn chain_toml(n: usize) -> String {
    let mut s = format!("name = 'chain {n}'\n");
    for i in 0..n {
        s += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {}\ndamping = 0.5\n", 10.0 + (i % 7) as f64);
    }
    for i in 0..n - 1 {
        s += &format!(
            "[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {}\ndamping = 20.0\n",
            i + 1,
            1e6 * (1.0 + 0.1 * (i % 5) as f64)
        );
    }
    s
}

fn chain_file(n: usize) -> PathBuf {
    let path = std::env::temp_dir().join(format!("torvib-bench-chain-{n}.toml"));
    std::fs::write(&path, chain_toml(n)).expect("write chain model");
    path
}

fn modes_command(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_torvib");
    let mut g = c.benchmark_group("modes_command");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for n in [1000usize, 10000] {
        let path = chain_file(n);
        g.bench_function(format!("modes_chain_{n}"), |b| {
            b.iter(|| {
                let out = Command::new(exe)
                    .args(["modes", path.to_str().unwrap(), "--count", "30", "--json"])
                    .output()
                    .expect("run torvib");
                assert!(out.status.success());
                black_box(out.stdout.len())
            })
        });
    }
    g.finish();
}

fn transfer_chain(c: &mut Criterion) {
    let model = Model::from_toml(&chain_toml(1000), "chain").unwrap();
    let asm = Assembly::new(&model);
    let out = asm.output("s500").unwrap().clone();
    let freqs = frequency_grid(0.01, 50.0, 10_000, true);
    let mut g = c.benchmark_group("transfer");
    g.sample_size(10);
    g.bench_function("transfer_chain_1000_x10000", |b| {
        b.iter(|| black_box(transfer(&asm, 0.0, 0, &[&out], &freqs).unwrap()))
    });
    g.finish();
}

fn campbell_reference(c: &mut Criterion) {
    let asm = Assembly::new(&reference_model());
    let lines = default_order_lines(&asm);
    let speeds: Vec<f64> = (0..200).map(|i| rpm_to_rad_s(195.0 * i as f64 / 199.0)).collect();
    let mut g = c.benchmark_group("campbell");
    g.sample_size(20);
    g.bench_function("campbell_reference_200", |b| b.iter(|| black_box(campbell(&asm, &speeds, 6, &lines).unwrap())));
    g.finish();
}

criterion_group!(benches, modes_command, transfer_chain, campbell_reference);
criterion_main!(benches);
