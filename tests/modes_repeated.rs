//! Repeated eigenvalues: a hub with B equal branches has every eigenvalue of one branch held at the hub
//! B − 1 times over. One Krylov sequence holds one direction of each eigenspace, so a Lanczos method finds the
//! copies late or never; torvib counts the eigenvalues below its highest found one by the inertia of K − cM
//! (Sylvester) and restarts until none is missing (issue 12: the 10 001-DOF tree of peers/scale lost 14 of 29
//! copies that way, every residual at 1e-15).

use faer::c64;
use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, modes};
use torvib::model::Model;

mod common;

const BRANCHES: usize = 300;
const LENGTH: usize = 10;
const J: f64 = 10.0;
const K: f64 = 1.0e6;
/// Relative damping of every shaft, a fixed ratio to its stiffness: C = βK, β = 1e-5 s [N·m·s/rad].
const C: f64 = 10.0;

/// A hub of 50 kg·m² and `BRANCHES` equal branches, each `LENGTH` inertias J joined by shafts K (the first from
/// the hub); every shaft damped by C when `damped`.
fn hub_and_branches(damped: bool) -> Assembly {
    let mut t = String::from("name = 'hub and equal branches'\n[[inertia]]\nname = 'hub'\ninertia = 50.0\n");
    for b in 0..BRANCHES {
        for i in 1..=LENGTH {
            t += &format!("[[inertia]]\nname = 'b{b}_{i}'\ninertia = {J}\n");
        }
    }
    let c = if damped { C } else { 0.0 };
    for b in 0..BRANCHES {
        for i in 1..=LENGTH {
            let from = if i == 1 { "hub".to_string() } else { format!("b{b}_{}", i - 1) };
            t += &format!(
                "[[shaft]]\nname = 's{b}_{i}'\nfrom = '{from}'\nto = 'b{b}_{i}'\nstiffness = {K}\ndamping = {c}\n"
            );
        }
    }
    Assembly::new(&Model::from_toml(&t, "tree.toml").unwrap_or_else(|e| panic!("{e}")))
}

/// The lowest eigenvalue of one branch with the hub held: a fixed–free chain of L equal inertias and springs,
/// ω₁ = 2√(k/J)·sin(π/(2(2L + 1))) (e.g. Strang, *Computational Science and Engineering* (2007), §1.5: the
/// fixed–free second-difference matrix has eigenvalues 2 − 2cos((2j − 1)π/(2L + 1))) [rad/s]. Any difference of
/// two branches in this shape leaves the hub at rest, so it is an eigenvalue of the tree B − 1 times over; the
/// in-phase motions of all branches and the second branch mode (140.7 rad/s) lie above it, so the 30 lowest
/// modes are the rigid-body mode and 29 copies of ω₁.
fn branch_omega() -> f64 {
    2.0 * (K / J).sqrt() * (std::f64::consts::PI / (2.0 * (2 * LENGTH + 1) as f64)).sin()
}

#[test]
fn thirty_lowest_modes_of_a_hub_with_300_equal_branches_are_29_copies_of_the_branch_mode() {
    let asm = hub_and_branches(false);
    let r = modes(&asm, &ModeOptions { count: Some(30), ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    let w = branch_omega();
    assert_eq!(r.undamped.len(), 30);
    assert!(r.undamped[0].rigid);
    for (i, m) in r.undamped.iter().enumerate().skip(1) {
        assert!(m.residual <= 1e-10, "mode {}: residual {:e}", i + 1, m.residual);
        assert!((m.omega - w).abs() <= 1e-9 * w, "mode {}: {} rad/s against the copy {w} rad/s", i + 1, m.omega);
    }
    // 29 independent copies: M-orthogonal to each other and to the rigid-body mode to 1e-6, so their Gram matrix is
    // the identity to 3e-5 and of full rank (which vectors of a repeated eigenvalue's space come out is arbitrary,
    // and the Newton refinement of each copy moves it within that space by up to ~1e-8)
    let mass = asm.mass();
    let p = &asm.pattern;
    for a in 0..30 {
        let mut ma = vec![0.0; asm.n()];
        p.mul_add(mass, &r.undamped[a].vector, &mut ma);
        let na: f64 = ma.iter().zip(&r.undamped[a].vector).map(|(x, y)| x * y).sum();
        for b in a + 1..30 {
            let v = &r.undamped[b].vector;
            let nb: f64 = {
                let mut mb = vec![0.0; asm.n()];
                p.mul_add(mass, v, &mut mb);
                mb.iter().zip(v).map(|(x, y)| x * y).sum()
            };
            let cross: f64 = ma.iter().zip(v).map(|(x, y)| x * y).sum();
            assert!(cross.abs() <= 1e-6 * (na * nb).sqrt(), "modes {} and {}: xᵀMy = {cross:e}", a + 1, b + 1);
        }
    }
    // undamped: every damped pair is ±iω of an undamped one
    assert_eq!(r.damped.len(), 30);
    for (i, d) in r.damped.iter().take(29).enumerate() {
        assert!(d.residual <= 1e-10, "damped pair {}: residual {:e}", i + 1, d.residual);
        assert!((d.eigenvalue - c64::new(0.0, w)).norm() <= 1e-9 * w, "damped pair {}: {:?}", i + 1, d.eigenvalue);
    }
}

#[test]
fn damped_copies_of_a_hub_with_300_equal_stiffness_proportionally_damped_branches_equal_the_closed_form() {
    // C = βK: each undamped mode ω gives λ² + βω²λ + ω² = 0, λ = −βω²/2 ± iω√(1 − (βω/2)²)
    let asm = hub_and_branches(true);
    let r = modes(&asm, &ModeOptions { count: Some(30), ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    let (w, beta) = (branch_omega(), C / K);
    let want = c64::new(-beta * w * w / 2.0, w * (1.0 - (beta * w / 2.0).powi(2)).sqrt());
    for (i, d) in r.damped.iter().take(29).enumerate() {
        assert!(d.residual <= 1e-10, "damped pair {}: residual {:e}", i + 1, d.residual);
        assert!(
            (d.eigenvalue - want).norm() <= 1e-9 * want.norm(),
            "pair {}: {:?} against {want:?}",
            i + 1,
            d.eigenvalue
        );
    }
}

/// The tree of `peers/scale/gen_branched.py` with `branches` branches: a hub of 50 kg·m², branch b of 10
/// inertias J = 10(1 + 0.1(b mod 7)) kg·m² (seven groups of equal branches, each eigenvalue of a group repeated
/// once per member less one), shafts k = 1e6(1 + 0.05(i mod 3)) N·m/rad with relative dampers of 10 N·m·s/rad
/// and an absolute damper of 5 N·m·s/rad at every tip: C is no combination of K and M.
fn tip_damped_tree(branches: usize) -> Assembly {
    let mut t = String::from("name = 'tree with tip dampers'\n[[inertia]]\nname = 'hub'\ninertia = 50.0\n");
    for b in 0..branches {
        for i in 1..=LENGTH {
            let (j, c) = (10.0 * (1.0 + 0.1 * (b % 7) as f64), if i == LENGTH { 5.0 } else { 0.0 });
            t += &format!("[[inertia]]\nname = 'b{b}_{i}'\ninertia = {j}\ndamping = {c}\n");
        }
    }
    for b in 0..branches {
        for i in 1..=LENGTH {
            let from = if i == 1 { "hub".to_string() } else { format!("b{b}_{}", i - 1) };
            let k = 1.0e6 * (1.0 + 0.05 * (i % 3) as f64);
            t += &format!(
                "[[shaft]]\nname = 's{b}_{i}'\nfrom = '{from}'\nto = 'b{b}_{i}'\nstiffness = {k}\ndamping = 10.0\n"
            );
        }
    }
    Assembly::new(&Model::from_toml(&t, "tree.toml").unwrap_or_else(|e| panic!("{e}")))
}

#[test]
fn damped_pairs_of_a_tip_damped_tree_with_repeated_eigenvalues_equal_the_dense_qep_to_1e9() {
    // 60 branches, 601 DOFs: the sparse route (above 400), whose inverse iteration factorises Q(λ) of a hub with
    // 60 neighbours; the companion form of the same matrices solved densely is the reference
    let asm = tip_damped_tree(60);
    let count = 30;
    let r =
        modes(&asm, &ModeOptions { count: Some(count), ..ModeOptions::default() }).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.damped.len(), count);
    let dense = common::dense_qep_eigenvalues(&asm);
    let mut upper: Vec<c64> = dense.iter().copied().filter(|l| l.im > 1e-8 * l.norm()).collect();
    upper.sort_by(|a, b| a.im.total_cmp(&b.im));
    for (i, m) in r.damped.iter().enumerate() {
        assert!(m.residual <= 1e-10, "pair {}: residual {:e}", i + 1, m.residual);
        let rel = (m.eigenvalue - upper[i]).norm() / upper[i].norm();
        assert!(rel <= 1e-9, "pair {}: {:?} against the dense {:?} (relative {rel:e})", i + 1, m.eigenvalue, upper[i]);
    }
}
