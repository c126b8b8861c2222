//! Issue 10 item 6: undamped modes of trains whose inertias span 15 decades (1e-6 … 1e9 kg·m²) and whose
//! stiffnesses span many more, grounded and free, on the dense and the Lanczos paths of the symmetric solver.
//!
//! The references are independent of the code under test:
//! - chains: the eigenvalues λ = ω² of M⁻¹K are the squared singular values of the bidiagonal
//!   B = diag(√k_e)·D·M^(-1/2) (D the twist operator), found by Sturm-sequence bisection on its zero-diagonal
//!   Golub–Kahan tridiagonal form. Bisection on that form resolves every singular value to a few ulps
//!   *relative*, however graded the entries (Demmel & Kahan 1990), so it is a reference for the softest modes
//!   of a 15-decade chain, which no method on the assembled K can give (k_ii = Σ k_e is rounded);
//! - two and three inertias: the closed-form characteristic polynomials;
//! - the residuals are recomputed here from the returned mode shapes and the test's own K and M.

mod common;

use torvib::assembly::Assembly;
use torvib::linear::modes::undamped_modes;
use torvib::linear::{ModeOptions, UndampedMode, modes};
use torvib::model::Model;

/// The bound on every eigenpair's relative residual [-].
const RESIDUAL_BOUND: f64 = 1e-10;

/// xorshift64: reproducible random chains without a dependency.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// 10^U(lo, hi).
    fn decades(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(lo + (hi - lo) * self.uniform())
    }
}

/// A chain of inertias `m` [kg·m²] joined by springs `k` [N·m/rad]: grounded (k[0] ties node 0 to ground,
/// k[j] joins j−1 and j) or free (k[j] joins j and j+1).
struct Chain {
    m: Vec<f64>,
    k: Vec<f64>,
    grounded: bool,
}

impl Chain {
    /// Inertias over 10^(-6 … 9) and stiffnesses by a random walk of up to ±`walk` decades per spring, reflected
    /// into 10^(0 … 15): neighbouring springs differ by up to 10^walk, the softest is next to the stiffest.
    fn random(rng: &mut Rng, n: usize, grounded: bool, walk: f64) -> Chain {
        let m = (0..n).map(|_| rng.decades(-6.0, 9.0)).collect();
        let springs = if grounded { n } else { n - 1 };
        let mut lk = 15.0 * rng.uniform();
        let mut k = Vec::with_capacity(springs);
        for _ in 0..springs {
            k.push(10f64.powf(lk));
            lk += walk * (2.0 * rng.uniform() - 1.0);
            lk = if lk < 0.0 {
                -lk
            } else if lk > 15.0 {
                30.0 - lk
            } else {
                lk
            };
        }
        Chain { m, k, grounded }
    }

    fn n(&self) -> usize {
        self.m.len()
    }

    /// (from, to) node indices of spring j; `None` is ground.
    fn ends(&self, j: usize) -> (Option<usize>, usize) {
        if self.grounded { (j.checked_sub(1), j) } else { (Some(j), j + 1) }
    }

    fn toml(&self) -> String {
        let mut t = String::from("name = 'chain'\n");
        for (i, v) in self.m.iter().enumerate() {
            t += &format!("[[inertia]]\nname = 'n{i}'\ninertia = {v:e}\n");
        }
        for (j, v) in self.k.iter().enumerate() {
            let (a, b) = self.ends(j);
            let from = a.map_or("ground".to_string(), |a| format!("n{a}"));
            t += &format!("[[shaft]]\nname = 's{j}'\nfrom = '{from}'\nto = 'n{b}'\nstiffness = {v:e}\n");
        }
        t
    }

    fn assembly(&self) -> Assembly {
        Assembly::new(&Model::from_toml(&self.toml(), "chain.toml").unwrap_or_else(|e| panic!("{e}")))
    }

    /// ω_j [rad/s], ascending (rigid-body 0 first for a free chain), by Sturm bisection on the Golub–Kahan form
    /// of B. Its off-diagonal is √(k/m) of each (spring, node) incidence in chain order; a free chain's B has
    /// one column more than rows, which a trailing zero completes (the rigid-body singular value 0).
    fn sturm_frequencies(&self) -> Vec<f64> {
        let n = self.n();
        let mut e = Vec::with_capacity(2 * n);
        for j in 0..self.k.len() {
            let (a, b) = self.ends(j);
            // grounded: node j's pairs (k_j, m_j), (k_{j+1}, m_j); free: spring j's (k_j, m_j), (k_j, m_{j+1})
            if let Some(a) = a {
                e.push((self.k[j] / self.m[a]).sqrt());
            }
            e.push((self.k[j] / self.m[b]).sqrt());
        }
        if !self.grounded {
            e.push(0.0);
        }
        // the Golub–Kahan matrix of order 2n has eigenvalues ±ω_j: ω_j is where the count below x passes n + j
        let count_below = |x: f64| {
            let mut d = -x;
            let mut c = usize::from(d < 0.0);
            for &ei in &e {
                if d == 0.0 {
                    d = -f64::MIN_POSITIVE;
                }
                d = -x - ei * ei / d;
                c += usize::from(d < 0.0);
            }
            c
        };
        // Gershgorin: every |eigenvalue| is below the largest sum of two neighbouring off-diagonals
        let top = 1.01 * e.windows(2).map(|w| w[0] + w[1]).fold(e[0], f64::max);
        (0..n)
            .map(|j| {
                let (mut lo, mut hi) = (top * 1e-150, top);
                if count_below(lo) > n + j {
                    return 0.0;
                }
                // geometric bisection: relative, so the softest mode is found to the same digits as the stiffest
                while hi > lo * (1.0 + 4.0 * f64::EPSILON) {
                    let mid = (lo * hi).sqrt();
                    if count_below(mid) > n + j { hi = mid } else { lo = mid }
                }
                (lo * hi).sqrt()
            })
            .collect()
    }

    /// K·x from the springs [N·m].
    fn k_times(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        for (j, kj) in self.k.iter().enumerate() {
            let (a, b) = self.ends(j);
            let twist = x[b] - a.map_or(0.0, |a| x[a]);
            out[b] += kj * twist;
            if let Some(a) = a {
                out[a] -= kj * twist;
            }
        }
        out
    }

    /// ‖K‖_F of the assembled stiffness matrix [N·m/rad].
    fn k_frobenius(&self) -> f64 {
        let n = self.n();
        let mut diag = vec![0.0; n];
        let mut off = 0.0;
        for (j, kj) in self.k.iter().enumerate() {
            let (a, b) = self.ends(j);
            diag[b] += kj;
            if let Some(a) = a {
                diag[a] += kj;
                off += 2.0 * kj * kj;
            }
        }
        (diag.iter().map(|d| d * d).sum::<f64>() + off).sqrt()
    }

    /// (‖Kx − λMx‖/(‖K‖_F‖x‖), ‖Kx − λMx‖/((‖K‖_F + λ‖M‖_F)‖x‖)) of a returned mode, from its node shape: the
    /// code's definition and the standard normwise backward error.
    fn residuals(&self, mode: &UndampedMode) -> (f64, f64) {
        let x = &mode.shape;
        let lambda = mode.omega * mode.omega;
        let kx = self.k_times(x);
        let r = kx.iter().zip(x).zip(&self.m).map(|((a, xi), mi)| (a - lambda * mi * xi).powi(2)).sum::<f64>().sqrt();
        let xn = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mn = self.m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let kn = self.k_frobenius();
        (r / (kn * xn), r / ((kn + lambda * mn) * xn))
    }
}

/// Worst figures of a set of checked modes.
#[derive(Default, Debug)]
struct Worst {
    frequency: f64,
    reported_residual: f64,
    recomputed_residual: f64,
    backward_error: f64,
    modes: usize,
}

/// Checks every mode of `chain` against the Sturm reference (relative frequency error ≤ `frequency_tol`), the
/// rigid-body flag and ω = 0 of a free chain, and the residual bound on both the reported and the recomputed
/// residual; returns the worst figures.
fn check_chain(chain: &Chain, count: usize, frequency_tol: f64, worst: &mut Worst) {
    let asm = chain.assembly();
    let found = undamped_modes(&asm, count, &ModeOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let reference = chain.sturm_frequencies();
    assert_eq!(found.len(), count.min(chain.n()));
    for (j, (mode, exact)) in found.iter().zip(&reference).enumerate() {
        let rigid = !chain.grounded && j == 0;
        assert_eq!(mode.rigid, rigid, "mode {j}: rigid flag");
        if rigid {
            assert_eq!(mode.omega, 0.0);
        } else {
            let err = (mode.omega - exact).abs() / exact;
            assert!(err <= frequency_tol, "mode {j}: ω {:e} against Sturm {exact:e}, {err:.2e}", mode.omega);
            worst.frequency = worst.frequency.max(err);
        }
        let (recomputed, backward) = chain.residuals(mode);
        assert!(mode.residual <= RESIDUAL_BOUND, "mode {j}: reported residual {:e}", mode.residual);
        assert!(recomputed <= RESIDUAL_BOUND, "mode {j}: recomputed residual {recomputed:e}");
        worst.reported_residual = worst.reported_residual.max(mode.residual);
        worst.recomputed_residual = worst.recomputed_residual.max(recomputed);
        worst.backward_error = worst.backward_error.max(backward);
        worst.modes += 1;
    }
}

#[test]
fn sturm_reference_reproduces_the_two_inertia_closed_form() {
    // the reference itself, against ω² = k(1/J1 + 1/J2) (free) and k/J (grounded)
    let free = Chain { m: vec![1e-6, 1e9], k: vec![1e15], grounded: false };
    let w = free.sturm_frequencies();
    let exact = (1e15f64 * (1.0 / 1e-6 + 1.0 / 1e9)).sqrt();
    assert_eq!(w[0], 0.0);
    assert!((w[1] - exact).abs() / exact < 1e-15, "{} vs {exact}", w[1]);
    let grounded = Chain { m: vec![1e9], k: vec![1.0], grounded: true };
    let w = grounded.sturm_frequencies();
    assert!((w[0] - 1e-9f64.sqrt()).abs() / 1e-9f64.sqrt() < 1e-15);
}

#[test]
fn grounded_chains_over_15_decades_match_sturm_bisection_to_1e_13_dense_path() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut worst = Worst::default();
    for _ in 0..30 {
        let n = 3 + (40.0 * rng.uniform()) as usize;
        let chain = Chain::random(&mut rng, n, true, 5.0);
        check_chain(&chain, n, 1e-13, &mut worst);
    }
    println!("grounded, dense: {worst:?}");
}

#[test]
fn free_chains_over_15_decades_match_sturm_bisection_to_1e_13_dense_path() {
    let mut rng = Rng(0x0fed_cba9_8765_4321);
    let mut worst = Worst::default();
    for _ in 0..30 {
        let n = 3 + (40.0 * rng.uniform()) as usize;
        let chain = Chain::random(&mut rng, n, false, 5.0);
        check_chain(&chain, n, 1e-13, &mut worst);
    }
    println!("free, dense: {worst:?}");
}

#[test]
fn lanczos_path_450_dof_chains_over_15_decades_match_sturm_to_1e_12_with_residuals_below_1e_10() {
    // n = 450 > DENSE_LIMIT (400): sparse Cholesky shift-invert Lanczos, 12 lowest modes. Inertias over 15
    // decades, stiffnesses wandering over 15 decades along the chain with neighbours within 10^0.5 of each other.
    let mut rng = Rng(0x5151_2727_abab_3939);
    let mut worst = Worst::default();
    for grounded in [true, false] {
        for _ in 0..2 {
            let chain = Chain::random(&mut rng, 450, grounded, 0.5);
            check_chain(&chain, 12, LANCZOS_FREQUENCY_TOL, &mut worst);
        }
    }
    println!("Lanczos: {worst:?}");
}

#[test]
fn dense_path_400_dof_chains_with_neighbouring_springs_1e5_apart_match_sturm_to_1e_12() {
    // the assembled K rounds k_ii = k_stiff + k_soft to ε·k_stiff: a grounding spring that moved the softest
    // eigenvalues of such chains by up to 94 % and mixed them with the rigid-body mode (measured before the
    // element-wise correction of the shift-inverted solves; residuals were at 1e-17 all the same)
    let mut rng = Rng(0x5151_2727_abab_3939);
    let mut worst = Worst::default();
    for grounded in [true, false] {
        for n in [150, 400] {
            let chain = Chain::random(&mut rng, n, grounded, 5.0);
            // measured: 1.3e-13 here, 3.6e-13 the worst of 48 such chains
            check_chain(&chain, 12, 1e-12, &mut worst);
        }
    }
    println!("dense, walk 5: {worst:?}");
}

#[test]
fn lanczos_path_keeps_residuals_below_1e_10_with_neighbouring_springs_up_to_1e5_apart() {
    // issue 10: with neighbours up to 10× apart a 450-DOF free chain exited 1 (residual 2.09e-9 at pair 3).
    // Known limit, stated in the README: on this path the softest frequencies of such chains can still be off
    // by up to 7e-2 relative (measured against Sturm, 1 000 DOFs, neighbours 10× apart) with residuals below
    // 1e-10 — the normwise residual does not see the assembled K's rounding.
    let mut rng = Rng(0x5151_2727_abab_3939);
    let mut worst = 0.0f64;
    for (n, walk) in [(450, 1.0), (450, 5.0), (1000, 2.0)] {
        for grounded in [true, false] {
            for _ in 0..3 {
                let chain = Chain::random(&mut rng, n, grounded, walk);
                let found = undamped_modes(&chain.assembly(), 12, &ModeOptions::default())
                    .unwrap_or_else(|e| panic!("n {n}, walk {walk}, grounded {grounded}: {e}"));
                assert_eq!(found.len(), 12);
                for (j, mode) in found.iter().enumerate() {
                    let (recomputed, _) = chain.residuals(mode);
                    assert!(
                        mode.residual <= RESIDUAL_BOUND && recomputed <= RESIDUAL_BOUND,
                        "mode {j}: {recomputed:e}"
                    );
                    worst = worst.max(recomputed);
                }
            }
        }
    }
    println!("Lanczos, walks 1–5: worst recomputed residual {worst:e}");
}

/// Relative frequency agreement with Sturm on the Lanczos path [-] (measured: 1.9e-15).
const LANCZOS_FREQUENCY_TOL: f64 = 1e-12;

#[test]
fn two_and_three_inertias_at_the_extremes_match_their_closed_forms() {
    // two inertias, free: ω² = k(J1 + J2)/(J1 J2)
    for (j1, j2, k) in [(1e-6, 1e9, 1e15), (1e-6, 1e9, 1.0), (1e9, 1e9, 1e-3), (1e-6, 1e-6, 1e15)] {
        let chain = Chain { m: vec![j1, j2], k: vec![k], grounded: false };
        let r = undamped_modes(&chain.assembly(), 2, &ModeOptions::default()).unwrap();
        let exact = (k * (j1 + j2) / (j1 * j2)).sqrt();
        assert!(r[0].rigid && r[0].omega == 0.0);
        assert!((r[1].omega - exact).abs() / exact < 1e-14, "{j1} {j2} {k}: {} vs {exact}", r[1].omega);
        assert!(r[1].residual <= RESIDUAL_BOUND);
    }
    // three inertias, free: J1J2J3 ω⁴ − (k1J3(J1 + J2) + k2J1(J2 + J3)) ω² + k1k2(J1 + J2 + J3) = 0
    for (j, k) in [([1e9, 1e-6, 1e3], [1e15, 1.0]), ([1e-6, 1e9, 1e-6], [1.0, 1e15]), ([1e-6, 1.0, 1e9], [1e3, 1e12])] {
        let chain = Chain { m: j.to_vec(), k: k.to_vec(), grounded: false };
        let r = undamped_modes(&chain.assembly(), 3, &ModeOptions::default()).unwrap();
        let a = j[0] * j[1] * j[2];
        let b = -(k[0] * j[2] * (j[0] + j[1]) + k[1] * j[0] * (j[1] + j[2]));
        let c = k[0] * k[1] * (j[0] + j[1] + j[2]);
        // the root pair without cancellation: q = −(b − √(b² − 4ac))/2 (b < 0), roots q/a and c/q
        let q = -0.5 * (b - (b * b - 4.0 * a * c).sqrt());
        let mut w2 = [c / q, q / a];
        w2.sort_by(f64::total_cmp);
        assert!(r[0].rigid);
        for (mode, exact) in r[1..].iter().zip(w2.map(f64::sqrt)) {
            assert!((mode.omega - exact).abs() / exact < 1e-13, "{j:?} {k:?}: {} vs {exact}", mode.omega);
            assert!(mode.residual <= RESIDUAL_BOUND);
        }
    }
}

#[test]
fn free_chain_with_a_1e9_end_mass_matches_grounding_that_end_to_1e_5() {
    // the rest of the train weighs at most ~1e3 kg·m² (a physical difference of about J/1e9 ≤ 1e-6)
    let mut rng = Rng(0x7777_1111_3333_5555);
    for _ in 0..10 {
        let n = 3 + (20.0 * rng.uniform()) as usize;
        let m: Vec<f64> = (0..n).map(|_| rng.decades(-6.0, 3.0)).collect();
        let k: Vec<f64> = (0..n).map(|_| rng.decades(0.0, 12.0)).collect();
        let grounded = Chain { m: m.clone(), k: k.clone(), grounded: true };
        // the same train with node 0's ground replaced by a free 1e9 kg·m² mass in front
        let free = Chain { m: [vec![1e9], m].concat(), k, grounded: false };
        let mut worst = Worst::default();
        check_chain(&grounded, n, 1e-13, &mut worst);
        check_chain(&free, n + 1, 1e-13, &mut worst);
        let g = undamped_modes(&grounded.assembly(), n, &ModeOptions::default()).unwrap();
        let f = undamped_modes(&free.assembly(), n + 1, &ModeOptions::default()).unwrap();
        for (a, b) in g.iter().zip(&f[1..]) {
            assert!((a.omega - b.omega).abs() / a.omega < 1e-5, "ground {} vs 1e9 mass {}", a.omega, b.omega);
        }
    }
}

/// A disc on a distributed shaft whose other end is `end` ("ground" or a 1e9 kg·m² mass).
fn shaft_model(end: &str, disc: f64, retained: usize) -> String {
    let mass = if end == "ground" { String::new() } else { format!("[[inertia]]\nname = '{end}'\ninertia = 1.0e9\n") };
    format!(
        "name = 'shaft on {end}'\n{mass}[[inertia]]\nname = 'disc'\ninertia = {disc:e}\n\
         [[distributed_shaft]]\nname = 'shaft'\nfrom = '{end}'\nto = 'disc'\nlength = 18.0\nouter_diameter = 0.42\n\
         shear_modulus = 80.0e9\ndensity = 7850.0\nmodes = {retained}\n"
    )
}

#[test]
fn distributed_shaft_on_a_1e9_mass_matches_the_same_shaft_on_ground_for_0_to_10_retained_modes() {
    // issue 10: `modes` exited 1 ("residual 2.2e-10 above 1e-10") for every retained-mode count up to 10
    for disc in [1e-6, 1e3] {
        for retained in 0..=10 {
            let on_ground = Assembly::new(&Model::from_toml(&shaft_model("ground", disc, retained), "g.toml").unwrap());
            let on_mass = Assembly::new(&Model::from_toml(&shaft_model("mass", disc, retained), "m.toml").unwrap());
            let g =
                modes(&on_ground, &ModeOptions::default()).unwrap_or_else(|e| panic!("ground, N = {retained}: {e}"));
            let f = modes(&on_mass, &ModeOptions::default()).unwrap_or_else(|e| panic!("1e9, N = {retained}: {e}"));
            assert!(f.undamped[0].rigid && !g.undamped[0].rigid);
            assert_eq!(f.undamped.len(), g.undamped.len() + 1);
            for (a, b) in g.undamped.iter().zip(&f.undamped[1..]) {
                let d = (a.omega - b.omega).abs() / a.omega;
                assert!(d < 1e-5, "disc {disc}, N = {retained}: ground {} vs 1e9 mass {}, {d:.1e}", a.omega, b.omega);
            }
            for m in g.undamped.iter().chain(&f.undamped) {
                assert!(m.residual <= RESIDUAL_BOUND, "disc {disc}, N = {retained}: residual {:e}", m.residual);
            }
            for m in g.damped.iter().chain(&f.damped) {
                assert!(m.residual <= RESIDUAL_BOUND, "disc {disc}, N = {retained}: damped residual {:e}", m.residual);
            }
        }
    }
}

#[test]
fn distributed_shaft_between_1e_minus_6_end_discs_gives_every_mode_below_1e_10() {
    // issue 10: this failed unless `--count` skipped the stiff extra pairs; here all modes are asked for
    for retained in [0, 3, 10] {
        let text = format!(
            "name = 'light ends'\n[[inertia]]\nname = 'a'\ninertia = 1e-6\n[[inertia]]\nname = 'b'\ninertia = 1e-6\n\
             [[distributed_shaft]]\nname = 'shaft'\nfrom = 'a'\nto = 'b'\nlength = 18.0\nouter_diameter = 0.42\n\
             shear_modulus = 80.0e9\ndensity = 7850.0\nmodes = {retained}\n"
        );
        let asm = Assembly::new(&Model::from_toml(&text, "light.toml").unwrap());
        let r = modes(&asm, &ModeOptions { count: Some(asm.n()), ..ModeOptions::default() })
            .unwrap_or_else(|e| panic!("N = {retained}: {e}"));
        assert_eq!(r.undamped.len(), asm.n());
        assert!(r.undamped[0].rigid);
        // the shaft's own first free-free mode, ω = π/L·√(G/ρ), stays below the 1e-6 end discs' extra modes
        let first = std::f64::consts::PI / 18.0 * (80.0e9f64 / 7850.0).sqrt();
        if retained > 0 {
            assert!((r.undamped[1].omega - first).abs() / first < 1e-6, "N = {retained}: {}", r.undamped[1].omega);
        }
        for m in &r.undamped {
            assert!(m.residual <= RESIDUAL_BOUND, "N = {retained}: residual {:e}", m.residual);
        }
        for m in &r.damped {
            assert!(m.residual <= RESIDUAL_BOUND, "N = {retained}: damped residual {:e}", m.residual);
        }
    }
}

#[test]
fn cli_modes_on_a_1e9_end_mass_reports_residuals_below_1e_10_and_the_grounded_frequencies() {
    let mass = common::temp_file("wide_mass.toml", &shaft_model("mass", 1e3, 6));
    let ground = common::temp_file("wide_ground.toml", &shaft_model("ground", 1e3, 6));
    let run = |path: &std::path::Path| {
        let (code, out, err) = common::torvib(&["modes", path.to_str().unwrap(), "--json"]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let (f, g) = (run(&mass), run(&ground));
    let list = |v: &serde_json::Value, key: &str| v[key].as_array().unwrap().clone();
    for doc in [&f, &g] {
        for m in list(doc, "undamped").iter().chain(&list(doc, "damped")) {
            let r = m["residual"].as_f64().unwrap();
            assert!(r <= RESIDUAL_BOUND, "{m}");
        }
    }
    let hz = |v: &serde_json::Value| -> Vec<f64> {
        list(v, "undamped")
            .iter()
            .filter(|m| m["rigid"] == false)
            .map(|m| m["frequency_hz"].as_f64().unwrap())
            .collect()
    };
    let (hf, hg) = (hz(&f), hz(&g));
    assert_eq!(hf.len(), hg.len());
    for (a, b) in hg.iter().zip(&hf) {
        assert!((a - b).abs() / a < 1e-5, "ground {a} Hz vs 1e9 mass {b} Hz");
    }
}

#[test]
fn lanczos_path_wide_range_chain_modes_are_bit_identical_on_one_and_two_threads() {
    // a 450-DOF free chain over 15 decades: its pairs are refined (corrected solves, clusters), the groups of
    // pairs on several threads; the thread count must not change a bit of any result
    let mut rng = Rng(0x5151_2727_abab_3939);
    let chain = Chain::random(&mut rng, 450, false, 0.5);
    let asm = chain.assembly();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap_or_else(|e| panic!("{e}"))
            .install(|| undamped_modes(&asm, 12, &ModeOptions::default()).unwrap_or_else(|e| panic!("{e}")))
    };
    let (one, two) = (run(1), run(2));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(one.len(), 12);
    for (j, (a, b)) in one.iter().zip(&two).enumerate() {
        assert_eq!(a.omega.to_bits(), b.omega.to_bits(), "mode {j}: ω");
        assert_eq!(a.residual.to_bits(), b.residual.to_bits(), "mode {j}: residual");
        assert_eq!(bits(&a.vector), bits(&b.vector), "mode {j}: vector");
        assert_eq!(bits(&a.shape), bits(&b.shape), "mode {j}: shape");
    }
    // against the Sturm reference, so that the two runs are not equally wrong
    for (j, (mode, exact)) in one.iter().zip(chain.sturm_frequencies()).enumerate().skip(1) {
        assert!(
            (mode.omega - exact).abs() <= LANCZOS_FREQUENCY_TOL * exact,
            "mode {j}: {} against {exact}",
            mode.omega
        );
    }
}
