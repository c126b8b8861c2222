//! Speed targets of issue 3: a 20-frequency rig sweep of the reference coupling (BC 110/10/45, calibrated
//! spring, 10 % of T_KN, each point to a periodic steady state), on one core — target 5 s.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use torvib::coupling::hydraulic::bc_110;
use torvib::coupling::hydraulic::rig::{RigOptions, run_point, studies::catalogue_frequencies};

fn rig_sweep(c: &mut Criterion) {
    let coupling = bc_110();
    let omegas = catalogue_frequencies(&coupling, 20);
    let opts = RigOptions::default();
    let mut g = c.benchmark_group("rig");
    g.sample_size(10);
    // sequential on purpose: the target is for one core
    g.bench_function("rig_sweep_20_one_core", |b| {
        b.iter(|| {
            let pts: Vec<_> = omegas.iter().map(|&w| run_point(&coupling, w, &opts).unwrap()).collect();
            black_box(pts.len())
        })
    });
    g.finish();
}

criterion_group!(benches, rig_sweep);
criterion_main!(benches);
