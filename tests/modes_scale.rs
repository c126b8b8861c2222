//! The lowest modes of large models (issue 12): free-free chains of 10 000 and 100 000 inertias against the
//! closed form, and the damped eigenvalues of a non-proportionally damped 2 000-inertia chain against the dense
//! quadratic eigenproblem of the same matrices (an independent code path: faer's dense eigenvalues of the
//! first-order companion form).

use faer::c64;
use torvib::assembly::Assembly;
use torvib::linear::modes::undamped_modes;
use torvib::linear::{ModeOptions, modes};
use torvib::model::Model;

mod common;
use common::dense_qep_eigenvalues;

/// A free-free chain of `n` inertias `j` [kg·m²] joined by `n − 1` shafts `k` [N·m/rad]; with `damped`, distinct
/// absolute dampers 0.5–0.7 N·m·s/rad and relative dampers 20–32 N·m·s/rad (a pattern of periods 3 and 5, so C
/// is not a combination of K and M).
fn chain(n: usize, j: f64, k: f64, damped: bool) -> Assembly {
    let mut t = format!("name = 'chain {n}'\n");
    for i in 0..n {
        let c = if damped { 0.5 + 0.1 * (i % 3) as f64 } else { 0.0 };
        t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {j}\ndamping = {c}\n");
    }
    for i in 0..n - 1 {
        let c = if damped { 20.0 + 3.0 * (i % 5) as f64 } else { 0.0 };
        t += &format!("[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {k}\ndamping = {c}\n", i + 1);
    }
    Assembly::new(&Model::from_toml(&t, "chain.toml").unwrap_or_else(|e| panic!("{e}")))
}

/// ω_j = 2√(k/J)·sin(jπ/(2N)), j = 0 … N−1: the eigenvalues of the free-free chain's tridiagonal K/J
/// (the discrete string with free ends; e.g. Strang, *Computational Science and Engineering* (2007), §1.5,
/// the matrix B with eigenvalues 2 − 2cos(jπ/N)) [rad/s].
fn closed_form(n: usize, j: f64, k: f64, mode: usize) -> f64 {
    2.0 * (k / j).sqrt() * (mode as f64 * std::f64::consts::PI / (2.0 * n as f64)).sin()
}

fn assert_chain_modes_match_closed_form(n: usize, count: usize) {
    let (j, k) = (10.0, 1.0e6);
    let asm = chain(n, j, k, false);
    let found = undamped_modes(&asm, count, &ModeOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(found.len(), count);
    assert!(found[0].rigid && found[0].omega == 0.0, "the rigid-body mode comes first");
    for (mode, m) in found.iter().enumerate() {
        assert!(m.residual <= 1e-10, "n = {n}, mode {mode}: residual {:e}", m.residual);
        if mode == 0 {
            continue;
        }
        let exact = closed_form(n, j, k, mode);
        assert!(
            (m.omega - exact).abs() <= 1e-9 * exact,
            "n = {n}, mode {mode}: {} rad/s against {exact} rad/s (relative {:e})",
            m.omega,
            (m.omega - exact).abs() / exact
        );
    }
}

#[test]
fn free_free_chain_of_10000_inertias_lowest_30_modes_equal_the_closed_form_to_1e9() {
    assert_chain_modes_match_closed_form(10_000, 30);
}

#[test]
fn free_free_chain_of_100000_inertias_lowest_12_modes_equal_the_closed_form_to_1e9() {
    assert_chain_modes_match_closed_form(100_000, 12);
}

#[test]
fn damped_chain_of_2000_inertias_non_proportional_equals_the_dense_qep_to_1e9() {
    let n = 2000;
    let asm = chain(n, 10.0, 1.0e6, true);
    let count = 20;
    let r =
        modes(&asm, &ModeOptions { count: Some(count), ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.damped.len(), count);
    for m in &r.damped {
        assert!(m.residual <= 1e-10, "damped residual {:e}", m.residual);
    }
    let dense = dense_qep_eigenvalues(&asm);
    // the dense problem's pairs with Im λ > 0, by frequency: the sparse route must give the lowest ones
    let mut upper: Vec<c64> = dense.iter().copied().filter(|l| l.im > 1e-8 * l.norm()).collect();
    upper.sort_by(|a, b| a.im.total_cmp(&b.im));
    for (i, m) in r.damped.iter().enumerate() {
        let want = upper[i];
        let rel = (m.eigenvalue - want).norm() / want.norm();
        assert!(rel <= 1e-9, "pair {}: {:?} against the dense {:?} (relative {rel:e})", i + 1, m.eigenvalue, want);
    }
    // the real eigenvalues: the rigid-body zero and the decay of the whole train on its absolute dampers,
    // −Σc_i/ΣJ_i = −1199.9/20000 to first order (the coupling to the flexible modes moves it by ~3e-10 relative:
    // 2.0e-11 1/s at 1 000, 10 000 and 2 000 inertias alike). The dense eigenvalues' absolute error is about
    // ε‖A‖ = 2.2e-16 · 4e5 ≈ 1e-10 1/s, 1.5e-9 of this small value: it is checked to 5e-9 there, and to 1e-8
    // against the first-order value
    let mut real: Vec<f64> = dense.iter().filter(|l| l.im.abs() <= 1e-8 * l.norm().max(1e-300)).map(|l| l.re).collect();
    real.sort_by(|a, b| b.total_cmp(a));
    assert_eq!(r.real_eigenvalues.len(), 2);
    assert!(
        r.real_eigenvalues[0].abs() <= 1e-12 && real[0].abs() <= 1e-9,
        "{:?} / {:?}",
        r.real_eigenvalues,
        &real[..2]
    );
    let first_order = -1199.9 / 20000.0;
    let rel0 = (r.real_eigenvalues[1] - first_order).abs() / first_order.abs();
    assert!(rel0 <= 1e-8, "decay rate {} against −Σc/ΣJ = {first_order} (relative {rel0:e})", r.real_eigenvalues[1]);
    let rel = (r.real_eigenvalues[1] - real[1]).abs() / real[1].abs();
    assert!(rel <= 5e-9, "decay rate {} against the dense {} (relative {rel:e})", r.real_eigenvalues[1], real[1]);
}

/// The damped chain of [`chain`] (J = 10 kg·m², k = 1e6 N·m/rad, the same dampers) built in process, for sizes
/// whose TOML text would dominate the test.
fn damped_chain_model(n: usize) -> Model {
    let mut b = Model::builder(format!("chain {n}"));
    for i in 0..n {
        b = b.damped_node(format!("n{i}"), 10.0, 0.5 + 0.1 * (i % 3) as f64);
    }
    for i in 0..n - 1 {
        b = b.damped_shaft(format!("s{i}"), format!("n{i}"), format!("n{}", i + 1), 1.0e6, 20.0 + 3.0 * (i % 5) as f64);
    }
    b.build().unwrap_or_else(|e| panic!("{e}"))
}

/// The chain of the scale comparison (`peers/scale/gen_chain.py`, the "light damping"): J = 10 kg·m²,
/// k = 1e6 N·m/rad, relative dampers c = 10 N·m·s/rad on every shaft and nothing to ground, built in process.
fn light_chain_model(n: usize) -> Model {
    let mut b = Model::builder(format!("chain {n}"));
    for i in 0..n {
        b = b.damped_node(format!("n{i}"), 10.0, 0.0);
    }
    for i in 0..n - 1 {
        b = b.damped_shaft(format!("s{i}"), format!("n{i}"), format!("n{}", i + 1), 1.0e6, 10.0);
    }
    b.build().unwrap_or_else(|e| panic!("{e}"))
}

/// The 1 000 000-inertia chain of the scale comparison (issue 12 target: under 60 s and 4 GB for 30 + 30 modes),
/// built in process, so the figure is the solver's alone (the CLI reads its 141 MB TOML too, in pieces, in about
/// 8 s). C = (c/k)·K, so each damped pair is its undamped mode's: λ² + (c/k)ω²λ + ω² = 0. Ignored: a minute; run
/// with `cargo test --release --test modes_scale -- --ignored --nocapture`.
///
/// Measured on 2026-12-25: the damped values within 7.4e-10 of the closed form, modes in 43 s.
#[test]
#[ignore]
fn chain_of_1000000_inertias_30_undamped_and_30_damped_modes_with_residuals_and_closed_form() {
    let n = 1_000_000;
    let (j, k, c) = (10.0, 1.0e6, 10.0);
    let model = light_chain_model(n);
    let started = std::time::Instant::now();
    let asm = Assembly::new(&model);
    let assembled = started.elapsed();
    let r = modes(&asm, &ModeOptions { count: Some(30), ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    println!("1e6 chain: assembly {assembled:?}, modes {:?}", started.elapsed() - assembled);
    assert_eq!((r.undamped.len(), r.damped.len()), (30, 30));
    for (mode, m) in r.undamped.iter().enumerate().skip(1) {
        assert!(m.residual <= 1e-10);
        let exact = closed_form(n, j, k, mode);
        assert!((m.omega - exact).abs() <= 1e-9 * exact, "mode {mode}: {} vs {exact}", m.omega);
    }
    let mut worst: f64 = 0.0;
    for (i, d) in r.damped.iter().enumerate() {
        assert!(d.residual <= 1e-10, "damped {}: residual {:e}", i + 1, d.residual);
        let w = closed_form(n, j, k, i + 1);
        let a = c / k * w * w;
        let exact = c64::new(-0.5 * a, (w * w - 0.25 * a * a).sqrt());
        let rel = (d.eigenvalue - exact).norm() / exact.norm();
        worst = worst.max(rel);
        assert!(rel <= 1e-9, "damped {}: {} against {exact} (relative {rel:e})", i + 1, d.eigenvalue);
    }
    println!("1e6 chain: damped eigenvalues within {worst:e} of the closed form");
}

#[test]
fn relative_dampers_only_give_the_closed_form_damped_pairs_and_an_exact_double_zero() {
    // A free chain with equal relative dampers c only: C = (c/k)·K, so the damped pairs are the undamped modes'
    // λ_j = −cμ_j/(2J) ± i·√(kμ_j/J − (cμ_j/(2J))²), μ_j = 4 sin²(jπ/(2N)) (the closed form above with
    // proportional damping), and the rigid-body mode is a defective double zero (λ = 0 twice, one eigenvector).
    // Rounding splits that zero into a wandering pair ±√ε·ω; it must be reported as the double zero, not as a
    // spurious pair (the Arnoldi route gave ±2.9e-6 rad/s, one of them unstable-looking, at 10 000 inertias).
    let (n, j, k, c) = (2_000usize, 10.0, 1.0e6, 10.0);
    let mut t = format!("name = 'chain {n}'\n");
    for i in 0..n {
        t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {j}\n");
    }
    for i in 0..n - 1 {
        t += &format!("[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {k}\ndamping = {c}\n", i + 1);
    }
    let asm = Assembly::new(&Model::from_toml(&t, "chain.toml").unwrap_or_else(|e| panic!("{e}")));
    let r = modes(&asm, &ModeOptions { count: Some(20), ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.real_eigenvalues, vec![0.0, 0.0], "the rigid-body double zero, exactly");
    assert!(r.damped.len() >= 19);
    for (i, m) in r.damped.iter().enumerate() {
        let mode = i + 1;
        let mu = 4.0 * (mode as f64 * std::f64::consts::PI / (2.0 * n as f64)).sin().powi(2);
        let re = -c * mu / (2.0 * j);
        let exact = c64::new(re, (k * mu / j - re * re).sqrt());
        let err = (m.eigenvalue - exact).norm() / exact.norm();
        assert!(m.residual <= 1e-10, "pair {mode}: residual {:e}", m.residual);
        assert!(err <= 1e-9, "pair {mode}: {} against {exact} (relative {err:e})", m.eigenvalue);
    }
}

/// Runs `f` on a pool of `threads` threads.
fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap_or_else(|e| panic!("{e}")).install(f)
}

#[test]
fn undamped_modes_of_the_10000_inertia_chain_are_bit_identical_on_one_and_two_threads() {
    // the pairs are checked, judged and refined on several threads, each pair on its own: the thread count
    // must not change a bit of any frequency, residual, vector or shape
    let asm = chain(10_000, 10.0, 1.0e6, false);
    let run = |threads| on_threads(threads, || undamped_modes(&asm, 30, &ModeOptions::default()).unwrap());
    let (one, two) = (run(1), run(2));
    assert_eq!(one.len(), 30);
    assert_eq!(one.len(), two.len());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (j, (a, b)) in one.iter().zip(&two).enumerate() {
        assert_eq!(a.omega.to_bits(), b.omega.to_bits(), "mode {j}: ω");
        assert_eq!(a.residual.to_bits(), b.residual.to_bits(), "mode {j}: residual");
        assert_eq!(bits(&a.vector), bits(&b.vector), "mode {j}: vector");
        assert_eq!(bits(&a.shape), bits(&b.shape), "mode {j}: shape");
        assert_eq!(a.rigid, b.rigid);
    }
    // and they are the chain's modes (closed form), so the comparison is not between two wrong answers
    for (mode, m) in one.iter().enumerate().skip(1) {
        let exact = closed_form(10_000, 10.0, 1.0e6, mode);
        assert!((m.omega - exact).abs() <= 1e-9 * exact, "mode {mode}: {} against {exact}", m.omega);
    }
}

/// The damped modes do not depend on the number of threads: the projection's tall products are summed over
/// fixed blocks of rows and its per-column work (sparse products, preconditioner solves, residuals) is one
/// column per task, so one and two threads give the same bits. 20 000 inertias: more than one block of rows.
#[test]
fn damped_modes_of_a_20000_inertia_chain_are_bit_identical_on_one_and_two_threads() {
    let asm = Assembly::new(&damped_chain_model(20_000));
    let run = |threads: usize| {
        on_threads(threads, || modes(&asm, &ModeOptions { count: Some(12), ..ModeOptions::default() }))
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.damped.len(), 12);
    let bits = |z: &c64| (z.re.to_bits(), z.im.to_bits());
    for (i, (a, b)) in one.damped.iter().zip(&two.damped).enumerate() {
        assert!(a.residual <= 1e-10, "pair {}: residual {:e}", i + 1, a.residual);
        assert_eq!(
            bits(&a.eigenvalue),
            bits(&b.eigenvalue),
            "pair {}: {} against {}",
            i + 1,
            a.eigenvalue,
            b.eigenvalue
        );
        assert_eq!(a.residual.to_bits(), b.residual.to_bits(), "pair {}: residual", i + 1);
        assert_eq!(a.vector.len(), b.vector.len());
        assert!(a.vector.iter().zip(&b.vector).all(|(x, y)| bits(x) == bits(y)), "pair {}: vector", i + 1);
    }
    let real = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(real(&one.real_eigenvalues), real(&two.real_eigenvalues));
}
