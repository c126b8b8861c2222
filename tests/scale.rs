//! Issue 12: sweeps that give the same bits on any number of threads, the sweep solver against a closed form
//! on a long chain, and `modes --shapes`.

mod common;

use common::{temp_file, torvib};
use rayon::ThreadPoolBuilder;
use serde_json::Value;
use torvib::assembly::Assembly;
use torvib::coupling::hydraulic::{self, rig};
use torvib::linear::{self, OrderLine};
use torvib::model::{Model, reference_model, rpm_to_rad_s};
use torvib::transient::sweep::{SweepSpec, run_sweep};
use torvib::transient::{CouplingChoice, TransientOptions};

/// `f` run in a 1-thread pool and in a 2-thread pool.
fn one_and_two_threads<T: Send>(f: impl Fn() -> T + Sync) -> (T, T) {
    let one = ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let two = ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    assert_eq!(two.install(rayon::current_num_threads), 2);
    (one.install(&f), two.install(&f))
}

/// A free-free chain of `n` inertias `j` joined by shafts `k` with relative damping `c`.
fn chain(n: usize, j: f64, k: f64, c: f64) -> Model {
    let mut b = Model::builder(format!("chain of {n}"));
    for i in 0..n {
        b = b.node(format!("n{i}"), j);
    }
    for i in 0..n - 1 {
        b = b.damped_shaft(format!("s{i}"), format!("n{i}"), format!("n{}", i + 1), k, c);
    }
    b.build().unwrap()
}

/// `Debug` prints every f64 in its shortest round-trip form, so equal texts mean equal bits.
fn bits<T: std::fmt::Debug>(v: &T) -> String {
    format!("{v:?}")
}

#[test]
fn campbell_forced_and_transfer_are_identical_on_one_and_two_threads() {
    let model = reference_model();
    let asm = Assembly::new(&model);
    assert!(asm.is_speed_dependent(), "the reference train has the propeller law: one solve per speed");
    let speeds: Vec<f64> = (0..41).map(|i| rpm_to_rad_s(10.0 + 4.0 * i as f64)).collect();
    let lines = vec![OrderLine { order: 4.0, ratio: 1.0, label: "blade 4".into() }];
    let (a, b) = one_and_two_threads(|| linear::campbell(&asm, &speeds, 4, &lines).unwrap());
    assert!(!a.crossings.is_empty(), "the test should cover the crossing refinement too");
    assert_eq!(bits(&a.frequency_hz), bits(&b.frequency_hz));
    assert_eq!(bits(&a.damping_ratio), bits(&b.damping_ratio));
    assert_eq!(bits(&a.crossings), bits(&b.crossings));

    let (a, b) = one_and_two_threads(|| linear::forced_response(&asm, &speeds[5..]).unwrap());
    assert_eq!(bits(&a.amplitude), bits(&b.amplitude));

    let freqs = linear::frequency_grid(0.1, 60.0, 1999, true);
    let out = asm.output("shaft.from").unwrap();
    let input = model.node_index("engine").unwrap();
    let (a, b) = one_and_two_threads(|| linear::transfer(&asm, rpm_to_rad_s(120.0), input, &[out], &freqs).unwrap());
    assert_eq!(bits(&a[0].values), bits(&b[0].values));

    // a long chain: the LDLᵀ path, frequency blocks split differently on 1 and 2 threads
    let long = chain(800, 10.0, 1e6, 10.0);
    let asm = Assembly::new(&long);
    let out = asm.output("n799").unwrap();
    let freqs = linear::frequency_grid(0.01, 90.0, 777, true);
    let (a, b) = one_and_two_threads(|| linear::transfer(&asm, 0.0, 0, &[out], &freqs).unwrap());
    assert_eq!(bits(&a[0].values), bits(&b[0].values));
}

#[test]
fn rig_sweep_and_ice_sweep_are_identical_on_one_and_two_threads() {
    let c = hydraulic::bc_110();
    let opts = rig::RigOptions::default();
    let omegas = [69.0, 345.0, 690.0];
    let (a, b) = one_and_two_threads(|| rig::sweep(&c, &omegas, &opts).unwrap());
    for (p, q) in a.iter().zip(&b) {
        let key = |p: &rig::RigPoint| {
            bits(&(p.dynamic_stiffness, p.damping_factor, p.dissipated_energy, p.cycles, p.convergence, &p.samples))
        };
        assert_eq!(key(p), key(q), "rig at {} rad/s", p.omega);
    }

    let model = reference_model();
    let spec = SweepSpec {
        classes: vec!["IA".parse().unwrap(), "IB".parse().unwrap()],
        cases: vec![1],
        speed_factors: vec![1.0],
        start_angles_deg: vec![0.0, 45.0],
        couplings: vec![CouplingChoice::Linear { reference_frequency: 43.0 }],
        random: 0,
        seed: 1,
    };
    let base = TransientOptions { after_ice: 0.5, ..TransientOptions::default() };
    let (a, b) =
        one_and_two_threads(|| serde_json::to_string(&run_sweep(&model, &spec, (0, 1), &base).unwrap()).unwrap());
    assert_eq!(a, b);
}

/// The receptance from one end of a uniform free-free chain to the other, by the exact modal sum: the path
/// Laplacian L has eigenvalues μ_j = 4 sin²(jπ/2N) and eigenvectors cos(jπ(i + ½)/N), and
/// Z(ω) = (k + iωc)·L − ω²J·I, so H_{0,N−1} = Σ_j φ_j(0)φ_j(N−1)/(‖φ_j‖²((k + iωc)μ_j − ω²J)).
#[test]
fn chain_receptance_equals_the_exact_modal_sum_near_and_between_resonances() {
    let (n, j, k, c) = (1000usize, 10.0, 1e6, 10.0);
    let model = chain(n, j, k, c);
    let asm = Assembly::new(&model);
    let out = asm.output(&format!("n{}", n - 1)).unwrap();
    let pi = std::f64::consts::PI;
    let w1 = 2.0 * (k / j).sqrt() * (pi / (2.0 * n as f64)).sin();
    let w5 = 2.0 * (k / j).sqrt() * (5.0 * pi / (2.0 * n as f64)).sin();
    // on the first two resonances (ζ ≈ 5e-7: Z is nearly singular there), just beside them, and between
    let omegas = [0.3 * w1, w1 * (1.0 - 1e-7), w1, w1 * (1.0 + 1e-6), 1.5 * w1, w5, 0.5 * (w5 + w1)];
    let freqs: Vec<f64> = omegas.iter().map(|w| w / (2.0 * pi)).collect();
    let tf = linear::transfer(&asm, 0.0, 0, &[out], &freqs).unwrap();
    for (i, &w) in omegas.iter().enumerate() {
        let a = num_complex::Complex::new(k, w * c);
        let mut h = num_complex::Complex::new(-1.0 / (w * w * j * n as f64), 0.0);
        for m in 1..n {
            let th = m as f64 * pi / n as f64;
            let mu = 4.0 * (th / 2.0).sin().powi(2);
            let phi = (th * 0.5).cos() * (th * (n as f64 - 0.5)).cos();
            h += phi / ((a * mu - w * w * j) * (n as f64 / 2.0));
        }
        // Z is normal (L is real symmetric), so its 2-norm condition number is the ratio of its extreme
        // eigenvalues; a backward-stable solve errs by at most a few ε·κ (κ ≈ 4e10 on the resonance)
        let eig = |mu: f64| (a * mu - w * w * j).norm();
        let mus = (0..n).map(|m| 4.0 * (m as f64 * pi / (2.0 * n as f64)).sin().powi(2));
        let (lo, hi) = mus.fold((f64::INFINITY, 0.0f64), |(lo, hi), mu| (lo.min(eig(mu)), hi.max(eig(mu))));
        let kappa = hi / lo;
        let got = tf[0].values[i];
        let rel = (got - h).norm() / h.norm();
        let tol = 1e-10 + 16.0 * f64::EPSILON * kappa;
        assert!(
            rel < tol,
            "ω = {w} rad/s: {got} vs exact {h} (relative {rel:.1e}, κ {kappa:.1e}, tolerance {tol:.1e})"
        );
    }
}

fn modes_json(args: &[&str]) -> Value {
    let (code, out, err) = torvib(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

/// Remove the `shape` arrays of the undamped and/or damped modes.
fn without_shapes(mut d: Value, undamped: bool, damped: bool) -> Value {
    for (list, drop) in [("undamped", undamped), ("damped", damped)] {
        if drop {
            for m in d[list].as_array_mut().unwrap() {
                m.as_object_mut().unwrap().remove("shape");
            }
        }
    }
    d
}

#[test]
fn modes_shapes_option_only_leaves_out_shapes() {
    let model = temp_file("shapes_chain.toml", &{
        let mut s = String::from("name = \"six inertias\"\n");
        for i in 0..6 {
            s += &format!("[[inertia]]\nname = \"n{i}\"\ninertia = 10.0\n");
        }
        for i in 0..5 {
            s += &format!(
                "[[shaft]]\nname = \"s{i}\"\nfrom = \"n{i}\"\nto = \"n{}\"\nstiffness = 1e6\ndamping = 10.0\n",
                i + 1
            );
        }
        s
    });
    let path = model.to_str().unwrap();
    let all = modes_json(&["modes", path, "--json"]);
    // the default is `all`: the document of the contract, every shape in it
    assert_eq!(all, modes_json(&["modes", path, "--json", "--shapes", "all"]));
    for key in ["undamped", "damped", "real_eigenvalues"] {
        assert!(all.get(key).is_some(), "missing {key}");
    }
    let u = all["undamped"].as_array().unwrap();
    assert_eq!(u.len(), 6);
    // the rigid-body mode: every angle +1; the flexible ones: ω_j = 2√(k/J)·sin(jπ/2N)
    assert!(u[0]["rigid"].as_bool().unwrap());
    for s in u[0]["shape"].as_array().unwrap() {
        assert!((s["angle"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    }
    for (jm, m) in u.iter().enumerate().skip(1) {
        let w = 2.0 * (1e6f64 / 10.0).sqrt() * (jm as f64 * std::f64::consts::PI / 12.0).sin();
        assert!((m["omega_rad_s"].as_f64().unwrap() / w - 1.0).abs() < 1e-9, "mode {jm}");
        assert_eq!(m["shape"].as_array().unwrap().len(), 6);
        assert!(m["shape"][0]["node"] == "n0" && m["shape"][0]["angle"].is_number());
    }
    assert!(all["damped"][0]["shape"][0]["magnitude"].is_number());

    let none = modes_json(&["modes", path, "--json", "--shapes", "none"]);
    assert!(!serde_json::to_string(&none).unwrap().contains("\"shape\""), "no shape arrays with none");
    assert_eq!(none, without_shapes(all.clone(), true, true));

    let nodes = modes_json(&["modes", path, "--json", "--shapes", "nodes"]);
    assert!(nodes["undamped"].as_array().unwrap().iter().all(|m| m["shape"].is_array()));
    assert!(nodes["damped"].as_array().unwrap().iter().all(|m| m.get("shape").is_none()));
    assert_eq!(nodes, without_shapes(all, false, true));

    let (code, _, err) = torvib(&["modes", path, "--json", "--shapes", "some"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--shapes") && err.contains("none, nodes, all"), "{err}");
}
