//! Speed target of issue 9: `torvib calibrate` of the thesis's BC 110/10/45 variant to the catalogue (height,
//! C_d·A, air fraction and slit length; 11 frequencies 0.05 … 1.0·ω0 at 10 % T_KN; rig points in parallel on
//! rayon's pool) — target under 30 s on the 2-core machine. Also the amplitude table of the report (3 frequencies
//! × 4 amplitudes).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use torvib::coupling::hydraulic::rig::calibrate::{CalibrationOptions, calibrate, default_grid};
use torvib::coupling::hydraulic::rig::{RigOptions, amplitude};
use torvib::coupling::hydraulic::{bc_110, bc_110_thesis};

fn calibration(c: &mut Criterion) {
    let start = bc_110_thesis();
    let omegas = default_grid(&start, 1.0, 11);
    let opts = CalibrationOptions::new(&start);
    let mut g = c.benchmark_group("calibrate");
    g.sample_size(10);
    g.bench_function("calibrate_bc110_4_parameters_11_points", |b| {
        b.iter(|| {
            let cal = calibrate(&start, &omegas, &opts, &|_, _, _, _| {}).unwrap();
            assert!(cal.meets_target());
            black_box(cal.cost)
        })
    });
    let calibrated = bc_110();
    let w = amplitude::default_frequencies(&calibrated);
    g.bench_function("amplitude_table_3x4", |b| {
        b.iter(|| {
            let p = amplitude::amplitude_sweep(&calibrated, &w, &amplitude::DEFAULT_AMPLITUDES, &RigOptions::default());
            black_box(p.unwrap().len())
        })
    });
    g.finish();
}

criterion_group!(benches, calibration);
criterion_main!(benches);
