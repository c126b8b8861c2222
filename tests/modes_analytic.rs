//! Modal analysis against closed forms and published results.

use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, modes};
use torvib::model::Model;

fn model(text: &str) -> Model {
    Model::from_toml(text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn two_inertia_frequency_is_sqrt_k_jsum_over_jprod() {
    let (j1, j2, k): (f64, f64, f64) = (24000.0, 1300.0, 6.0e8);
    let m = model(&format!(
        "name = 't'\n[[inertia]]\nname = 'a'\ninertia = {j1}\n[[inertia]]\nname = 'b'\ninertia = {j2}\n\
         [[shaft]]\nname = 's'\nfrom = 'a'\nto = 'b'\nstiffness = {k}\n"
    ));
    let asm = Assembly::new(&m);
    let r = modes(&asm, &ModeOptions::default()).unwrap();
    let exact = (k * (j1 + j2) / (j1 * j2)).sqrt();
    assert_eq!(r.undamped.len(), 2);
    assert!(r.undamped[0].rigid && r.undamped[0].omega == 0.0);
    let w = r.undamped[1].omega;
    assert!((w - exact).abs() / exact < 1e-13, "{w} vs {exact}");
    // undamped: the damped pair of an undamped system has λ = ±iω
    assert!((r.damped[0].eigenvalue.im - exact).abs() / exact < 1e-12);
    assert!(r.damped[0].eigenvalue.re.abs() < 1e-9 * exact);
    // shape: nodes move in opposite directions in the ratio J2/J1
    let s = &r.undamped[1].shape;
    assert!((s[0] / s[1] + j2 / j1).abs() < 1e-12);
    assert_residuals(&r);
}

#[test]
fn friswell_example_9_7_1_to_printed_digits() {
    // Friswell, Penny, Garvey & Lees (2010), Dynamics of Rotating Machines, Example 9.7.1
    let j = [3.5e-3, 3.5e-3, 3.5e-3, 0.15, 0.05];
    let k = [12e3, 12e3, 14e3, 10e3];
    let mut t = String::from("name = 'friswell'\n");
    for (i, v) in j.iter().enumerate() {
        t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {v}\n");
    }
    for (i, v) in k.iter().enumerate() {
        t += &format!("[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {v}\n", i + 1);
    }
    let asm = Assembly::new(&model(&t));
    let r = modes(&asm, &ModeOptions::default()).unwrap();
    let printed = [0.0, 81.21, 141.21, 378.95, 536.36];
    for (m, p) in r.undamped.iter().zip(printed) {
        let f = m.frequency_hz();
        assert!((f - p).abs() <= 0.005 + 1e-12, "{f} vs {p}");
    }
    assert_residuals(&r);
}

/// Every eigenpair of a result meets the residual bound.
fn assert_residuals(r: &torvib::linear::Modes) {
    for m in &r.undamped {
        assert!(m.residual < 1e-10, "undamped residual {}", m.residual);
    }
    for m in &r.damped {
        assert!(m.residual < 1e-10, "damped residual {}", m.residual);
    }
}

#[test]
fn geared_train_equals_the_train_reduced_to_one_speed_by_hand() {
    // a –k1– b =gear i= c –k2– d, with ω_b = i·ω_c. Referred to the speed of b (hand reduction):
    // J_b' = J_b + J_c/i², k2' = k2/i², J_d' = J_d/i²  (energies ½J_c ω_c² = ½(J_c/i²) ω_b², ½k2 φ_c² = ½(k2/i²) φ_b²)
    let (ja, jb, jc, jd) = (120.0, 8.0, 3.0, 900.0);
    let (k1, k2, i) = (4.0e6, 9.0e5, 3.7);
    let geared = model(&format!(
        "name = 'geared'\n\
         [[inertia]]\nname = 'a'\ninertia = {ja}\ndamping = 15.0\n[[inertia]]\nname = 'b'\ninertia = {jb}\n\
         [[inertia]]\nname = 'c'\ninertia = {jc}\n[[inertia]]\nname = 'd'\ninertia = {jd}\ndamping = 40.0\n\
         [[shaft]]\nname = 's1'\nfrom = 'a'\nto = 'b'\nstiffness = {k1}\ndamping = 30.0\n\
         [[gear]]\nname = 'g'\nfrom = 'b'\nto = 'c'\nratio = {i}\n\
         [[shaft]]\nname = 's2'\nfrom = 'c'\nto = 'd'\nstiffness = {k2}\ndamping = 25.0\n"
    ));
    let i2 = i * i;
    let reduced = model(&format!(
        "name = 'reduced'\n\
         [[inertia]]\nname = 'a'\ninertia = {ja}\ndamping = 15.0\n[[inertia]]\nname = 'bc'\ninertia = {}\n\
         [[inertia]]\nname = 'd'\ninertia = {}\ndamping = {}\n\
         [[shaft]]\nname = 's1'\nfrom = 'a'\nto = 'bc'\nstiffness = {k1}\ndamping = 30.0\n\
         [[shaft]]\nname = 's2'\nfrom = 'bc'\nto = 'd'\nstiffness = {}\ndamping = {}\n",
        jb + jc / i2,
        jd / i2,
        40.0 / i2,
        k2 / i2,
        25.0 / i2
    ));
    let rg = modes(&Assembly::new(&geared), &ModeOptions::default()).unwrap();
    let rr = modes(&Assembly::new(&reduced), &ModeOptions::default()).unwrap();
    assert_residuals(&rg);
    assert_eq!(rg.undamped.len(), 3);
    for (g, r) in rg.undamped.iter().zip(&rr.undamped) {
        assert!((g.omega - r.omega).abs() <= 1e-12 * r.omega.max(1.0), "{} vs {}", g.omega, r.omega);
    }
    for (g, r) in rg.damped.iter().zip(&rr.damped) {
        assert!((g.eigenvalue - r.eigenvalue).norm() <= 1e-11 * r.eigenvalue.norm());
    }
    // physical angles: θ_c = θ_b / i in every mode
    for g in &rg.undamped {
        assert!((g.shape[2] - g.shape[1] / i).abs() < 1e-12);
    }
}

fn shaft_model(end_inertia: f64, modes: usize, grounded: bool) -> String {
    // 18 m, 0.42 m solid steel (the reference shaft line)
    let from = if grounded { "ground" } else { "a" };
    format!(
        "name = 'shaft'\n[[inertia]]\nname = 'a'\ninertia = {end_inertia}\n[[inertia]]\nname = 'b'\ninertia = {end_inertia}\n\
         [[distributed_shaft]]\nname = 's'\nfrom = '{from}'\nto = 'b'\nlength = 18.0\nouter_diameter = 0.42\n\
         shear_modulus = 80.0e9\ndensity = 7850.0\nmodes = {modes}\n{}",
        if grounded { "[[shaft]]\nname = 'tie'\nfrom = 'a'\nto = 'b'\nstiffness = 1.0e-30\n" } else { "" }
    )
}

#[test]
fn uniform_shaft_free_free_frequencies_with_three_retained_modes() {
    let (l, g, rho, d) = (18.0f64, 80.0e9f64, 7850.0f64, 0.42f64);
    let j_shaft = rho * std::f64::consts::PI * d.powi(4) / 32.0 * l;
    // end nodes 1e-9 of the shaft inertia: the continuum is free-free to ~1e-9
    let asm = Assembly::new(&model(&shaft_model(1e-9 * j_shaft, 3, false)));
    let r = modes(&asm, &ModeOptions { count: Some(4), ..ModeOptions::default() }).unwrap();
    assert_residuals(&r);
    let c = (g / rho).sqrt();
    for n in 1..=3 {
        let exact = n as f64 * std::f64::consts::PI / l * c;
        let w = r.undamped[n].omega;
        assert!((w - exact).abs() / exact < 1e-6, "mode {n}: {w} vs {exact}");
    }
}

#[test]
fn uniform_shaft_static_twist_is_exact_with_any_number_of_modes() {
    // held at x = 0 (ground), torque T at x = L: twist T·L/(G·J_p)
    let (l, g, d) = (18.0f64, 80.0e9f64, 0.42f64);
    let gj = g * std::f64::consts::PI * d.powi(4) / 32.0;
    for modes_kept in [0usize, 1, 3, 10] {
        let text = format!(
            "name = 'cantilever'\n[[inertia]]\nname = 'tip'\ninertia = 500.0\n\
             [[distributed_shaft]]\nname = 's'\nfrom = 'ground'\nto = 'tip'\nlength = {l}\nouter_diameter = {d}\n\
             shear_modulus = {g}\ndensity = 7850.0\nmodes = {modes_kept}\n"
        );
        let asm = Assembly::new(&model(&text));
        let tip = asm.model.node_index("tip").unwrap();
        let out = asm.output("tip").unwrap().clone();
        let h = torvib::linear::transfer(&asm, 0.0, tip, &[&out], &[0.0]).unwrap();
        let twist = h[0].values[0].re;
        let exact = l / gj;
        assert!((twist - exact).abs() / exact < 1e-9, "N = {modes_kept}: {twist} vs {exact}");
        assert!(h[0].values[0].im.abs() < 1e-12 * exact);
    }
}

/// Roots of (μa + μb)·z·cos z + (1 − μa·μb·z²)·sin z = 0: the exact frequency equation of a uniform shaft
/// carrying inertias μa·J_s and μb·J_s at its ends (z = ωL/c), found by bisection.
fn end_inertia_roots(mu_a: f64, mu_b: f64, count: usize) -> Vec<f64> {
    let f = |z: f64| (mu_a + mu_b) * z * z.cos() + (1.0 - mu_a * mu_b * z * z) * z.sin();
    let mut roots = Vec::new();
    let (mut a, step) = (1e-6, 1e-3);
    while roots.len() < count {
        let b = a + step;
        if f(a) * f(b) < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 { hi = mid } else { lo = mid }
            }
            roots.push(0.5 * (lo + hi));
        }
        a = b;
    }
    roots
}

#[test]
fn shaft_between_heavy_inertias_converges_to_the_continuum_as_modes_are_added() {
    let (l, g, rho, d) = (18.0f64, 80.0e9f64, 7850.0f64, 0.42f64);
    let j_shaft = rho * std::f64::consts::PI * d.powi(4) / 32.0 * l;
    let (ja, jb) = (335.0, 16000.0);
    let c = (g / rho).sqrt();
    let exact: Vec<f64> = end_inertia_roots(ja / j_shaft, jb / j_shaft, 3).iter().map(|z| z * c / l).collect();
    // Truncating the modes above N with the exact static residual leaves an O(N⁻³) error (the neglected
    // dynamic part Σ_{n>N} ω²/ω_n⁴ of the truncated modes): check monotone convergence and that order.
    let mut previous = f64::INFINITY;
    let mut errors = Vec::new();
    for kept in [1usize, 2, 3, 5, 10, 20, 40, 80, 160] {
        let text = format!(
            "name = 'ends'\n[[inertia]]\nname = 'a'\ninertia = {ja}\n[[inertia]]\nname = 'b'\ninertia = {jb}\n\
             [[distributed_shaft]]\nname = 's'\nfrom = 'a'\nto = 'b'\nlength = {l}\nouter_diameter = {d}\n\
             shear_modulus = {g}\ndensity = {rho}\nmodes = {kept}\n"
        );
        let asm = Assembly::new(&model(&text));
        let r = modes(&asm, &ModeOptions { count: Some(4), ..ModeOptions::default() }).unwrap();
        assert_residuals(&r);
        let err = (1..=3).map(|j| (r.undamped[j].omega - exact[j - 1]).abs() / exact[j - 1]).fold(0.0, f64::max);
        assert!(err < previous, "N = {kept}: error {err} did not decrease from {previous}");
        previous = err;
        errors.push((kept as f64, err));
    }
    let (n1, e1) = errors[errors.len() - 3];
    let (n2, e2) = errors[errors.len() - 1];
    let order = (e1 / e2).ln() / (n2 / n1).ln();
    assert!((2.7..3.3).contains(&order), "observed order {order}");
    assert!(previous < 1e-6, "160 retained modes: error {previous}");
}

#[test]
fn uniform_chain_with_proportional_damping_matches_closed_form_dense_and_sparse() {
    // N equal inertias J joined by N−1 springs k, absolute damping c on each (C = (c/J)·M):
    // ω_j = 2√(k/J)·sin(jπ/(2N)), λ_j = −c/(2J) ± i√(ω_j² − (c/2J)²)
    for n in [30usize, 600] {
        let (j, k, c) = (2.0f64, 5.0e5f64, 0.4f64);
        let mut t = String::from("name = 'chain'\n");
        for i in 0..n {
            t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {j}\ndamping = {c}\n");
        }
        for i in 0..n - 1 {
            t += &format!("[[shaft]]\nname = 's{i}'\nfrom = 'n{i}'\nto = 'n{}'\nstiffness = {k}\n", i + 1);
        }
        let asm = Assembly::new(&model(&t));
        let want = 12;
        let r = modes(&asm, &ModeOptions { count: Some(want), ..ModeOptions::default() }).unwrap();
        assert_residuals(&r);
        assert_eq!(r.undamped.len(), want);
        for (jj, m) in r.undamped.iter().enumerate() {
            let exact = 2.0 * (k / j).sqrt() * (jj as f64 * std::f64::consts::PI / (2.0 * n as f64)).sin();
            assert!(
                (m.omega - exact).abs() <= 1e-10 * exact.max(1e-300) + 1e-9,
                "n = {n}, mode {jj}: {} vs {exact}",
                m.omega
            );
        }
        assert!(r.damped.len() >= want - 1);
        let a = c / (2.0 * j);
        for (jj, m) in r.damped.iter().take(want - 1).enumerate() {
            let w = 2.0 * (k / j).sqrt() * ((jj + 1) as f64 * std::f64::consts::PI / (2.0 * n as f64)).sin();
            let exact = faer::c64::new(-a, (w * w - a * a).sqrt());
            assert!(
                (m.eigenvalue - exact).norm() <= 1e-10 * exact.norm(),
                "n = {n}, pair {jj}: {:?} vs {exact:?}",
                m.eigenvalue
            );
        }
    }
}
