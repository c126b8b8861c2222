//! Scaling of the modal analysis (issue 12): the lowest 30 undamped modes and 30 damped pairs of free-free
//! chains of 1 000, 10 000 and 100 000 inertias (J = 10 kg·m², k = 1 MN·m/rad, distinct light dampers), in
//! process (assembly done outside the timing; no TOML, no output).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, modes};
use torvib::model::Model;

/// The chain of `n` inertias with absolute dampers 0.5–0.7 and relative dampers 20–32 N·m·s/rad.
fn chain(n: usize) -> Assembly {
    let mut t = format!("name = 'chain {n}'\n");
    for i in 0..n {
        t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = 10.0\ndamping = {}\n", 0.5 + 0.1 * (i % 3) as f64);
    }
    for i in 0..n - 1 {
        t += &format!(
            "[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = 1.0e6\ndamping = {}\n",
            i + 1,
            20.0 + 3.0 * (i % 5) as f64
        );
    }
    Assembly::new(&Model::from_toml(&t, "chain.toml").expect("chain model"))
}

fn modes_scale(c: &mut Criterion) {
    let mut g = c.benchmark_group("modes_scale");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for n in [1_000usize, 10_000, 100_000] {
        let asm = chain(n);
        let opts = ModeOptions { count: Some(30), ..ModeOptions::default() };
        g.bench_function(format!("modes_30_chain_{n}"), |b| b.iter(|| black_box(modes(&asm, &opts).unwrap())));
    }
    g.finish();
}

criterion_group!(benches, modes_scale);
criterion_main!(benches);
