//! The physical coupling model in the virtual test rig, against closed forms and conservation laws.

mod common;

use common::{temp_file, torvib};
use torvib::coupling::hydraulic::rig::{RigOptions, run_point, sweep};
use torvib::coupling::hydraulic::{self, CellModel, HydraulicCoupling, linear, statics};

fn coupling() -> HydraulicCoupling {
    hydraulic::bc_110()
}

#[test]
fn model_statics_equal_the_cantilever_closed_forms() {
    // The condensed cell (modal rigid modes + exact residual flexibility + exact constraints) against the
    // classical cantilever formulas (Roark Table 8.1, 1a), with free and with trapped oil, for the calibrated
    // and the thesis's spring heights.
    for h in [0.0315, 0.0605] {
        let c = coupling().with_spring_height(h);
        let cell = CellModel::new(&c);
        let free = linear::rig_complex_stiffness(&c, &cell, 0.0).re;
        let closed = statics::free_oil_stiffness(&c);
        assert!((free - closed).abs() / closed < 1e-10, "free oil h = {h}: {free} vs {closed}");
        let closed_slit = c.with_discharge_coefficient(0.0);
        let cell = CellModel::new(&closed_slit);
        let trapped = linear::rig_complex_stiffness(&closed_slit, &cell, 1e-3).re;
        let closed = statics::trapped_oil_stiffness(&closed_slit).unwrap();
        assert!((trapped - closed).abs() / closed < 1e-8, "trapped oil h = {h}: {trapped} vs {closed}");
    }
    // a rigid rotation of the whole cell strains nothing and moves no oil
    let c = coupling();
    let cell = CellModel::new(&c);
    let q = cell.rigid_rotation(&c);
    let mut f = vec![0.0; cell.nq()];
    cell.forces(&q, 0.0, &mut f);
    let scale = cell.k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(f.iter().all(|v| v.abs() < 1e-12 * scale), "{f:?}");
    assert!(cell.volume_shift(&q).abs() < 1e-15);
}

#[test]
fn calibrated_spring_height_gives_the_catalogue_static_stiffness() {
    // the thesis's variant calibrates h to C_Tstat at load time (the bundled file's h is fitted to the curves)
    let c = hydraulic::bc_110_thesis();
    assert!(c.spring_height_calibrated);
    let k = statics::free_oil_stiffness(&c);
    assert!((k - 4.7e6).abs() / 4.7e6 < 1e-9);
    // k ∝ h³ for the uniform cantilever: from the thesis's mean height 31.5 mm
    let thesis = c.with_spring_height(0.0315);
    let ratio = (c.spring_height() / 0.0315).powi(3);
    assert!((k / statics::free_oil_stiffness(&thesis) - ratio).abs() / ratio < 1e-12);
}

#[test]
fn rig_at_very_low_frequency_reproduces_the_closed_form_static_stiffness() {
    for h in [0.0315, 0.0605] {
        let c = coupling().with_spring_height(h);
        let p = run_point(&c, 0.1, &RigOptions::default()).unwrap();
        let closed = statics::free_oil_stiffness(&c);
        assert!((p.dynamic_stiffness - closed).abs() / closed < 0.01, "h = {h}: {} vs {closed}", p.dynamic_stiffness);
        assert!(p.convergence < 1e-6);
    }
}

#[test]
fn rig_with_the_slit_closed_gives_springs_plus_trapped_oil() {
    let c = coupling().with_discharge_coefficient(0.0);
    let opts = RigOptions { amplitude_fraction: 1e-3, ..RigOptions::default() };
    for w in [10.0, 100.0] {
        let p = run_point(&c, w, &opts).unwrap();
        let closed = statics::trapped_oil_stiffness(&c).unwrap();
        assert!((p.dynamic_stiffness - closed).abs() / closed < 0.01, "ω = {w}: {} vs {closed}", p.dynamic_stiffness);
    }
}

#[test]
fn small_amplitude_loops_match_the_linearised_complex_stiffness() {
    let c = coupling();
    // 1e-5·T_KN keeps the slit laminar (its turbulent term grows with Δp; at 1e-4 κ differs by 0.015 at 2ω0)
    let opts = RigOptions { amplitude_fraction: 1e-5, ..RigOptions::default() };
    let w0 = c.catalogue.characteristic_frequency;
    for w in [0.05 * w0, 0.3 * w0, w0, 2.0 * w0] {
        let p = run_point(&c, w, &opts).unwrap();
        let (k, loss) = p.linearised;
        assert!((p.dynamic_stiffness - k).abs() / k < 0.01, "ω = {w}: K {} vs {k}", p.dynamic_stiffness);
        assert!((p.damping_factor - loss).abs() < 0.01, "ω = {w}: κ {} vs {loss}", p.damping_factor);
    }
}

#[test]
fn energy_balance_closes_over_a_steady_cycle() {
    // work in = slit + modal + limiter dissipation, within 1e-4 relative
    let w0 = coupling().characteristic();
    let cases: Vec<(HydraulicCoupling, f64, f64)> = vec![
        (coupling(), 0.3 * w0, 0.1),
        (coupling(), 1.5 * w0, 0.1),
        (
            // retained flexible modes with modal damping
            coupling().with_spring_modes(2, 0.05),
            w0,
            0.1,
        ),
        (coupling(), 0.01 * w0, 2.2), // 2.2·T_KN/C_Tstat = 0.10 rad > φ_lim: the limiter engages
    ];
    for (c, w, amp) in cases {
        let p = run_point(&c, w, &RigOptions { amplitude_fraction: amp, ..RigOptions::default() }).unwrap();
        let e = p.energy;
        assert!(e.relative_error() < 1e-4, "ω = {w}, amplitude {amp}: {e:?}");
        assert!(e.slit > 0.0);
        if c.modes() > 0 {
            assert!(e.modal > 0.0);
        }
        if amp > 1.0 {
            assert!(p.limiter_engaged && e.limiter > 0.0, "{e:?}");
            assert!(p.twist_range[1] > c.max_twist);
        }
    }
}

trait Omega0 {
    fn characteristic(&self) -> f64;
}
impl Omega0 for HydraulicCoupling {
    fn characteristic(&self) -> f64 {
        self.catalogue.characteristic_frequency
    }
}

#[test]
fn one_scaled_cell_equals_modelling_every_cell() {
    let c = coupling();
    let w = c.characteristic();
    let one = run_point(&c, w, &RigOptions::default()).unwrap();
    let all = run_point(&c, w, &RigOptions { modelled_cells: c.cells(), ..RigOptions::default() }).unwrap();
    for (a, b) in [
        (one.dynamic_stiffness, all.dynamic_stiffness),
        (one.damping_factor, all.damping_factor),
        (one.dissipated_energy, all.dissipated_energy),
    ] {
        assert!((a - b).abs() <= 1e-6 * a.abs(), "{a} vs {b}");
    }
}

#[test]
fn stiff_connection_converges_to_the_exact_constraints() {
    // The thesis connects the spring through stiff springs (§3.5) of the limiter's stiffness (§4.1.2). As
    // those springs stiffen, the rig converges to torvib's exact constraints: the difference falls like
    // 1/stiffness. At the thesis's own values the clamp's translation compliance (≈ 2 % of the spring's) is
    // not negligible: it lets the whole spring rotate and sweep more oil (κ up to ≈ 9 % higher at 0.05·ω0).
    let exact = coupling();
    let w = [0.05 * exact.characteristic(), 0.5 * exact.characteristic()];
    let a = sweep(&exact, &w, &RigOptions::default()).unwrap();
    let thesis = HydraulicCoupling::from_toml(
        &hydraulic::BC_110_TOML.replace("connection = \"exact\"", "connection = \"stiff\""),
        "stiff.toml",
    )
    .unwrap();
    let [kt, kc, kr] = thesis.connection.unwrap();
    let mut previous = f64::INFINITY;
    for factor in [1.0, 10.0, 100.0, 1000.0] {
        let text = hydraulic::BC_110_TOML.replace(
            "connection = \"exact\"",
            &format!(
                "connection = \"stiff\"\ntip_stiffness = {}\nclamp_stiffness = {}\nclamp_rotation_stiffness = {}",
                kt * factor,
                kc * factor,
                kr * factor
            ),
        );
        let stiff = HydraulicCoupling::from_toml(&text, "stiff.toml").unwrap();
        let b = sweep(&stiff, &w, &RigOptions::default()).unwrap();
        let diff = a
            .iter()
            .zip(&b)
            .map(|(p, q)| {
                ((p.dynamic_stiffness - q.dynamic_stiffness) / p.dynamic_stiffness)
                    .abs()
                    .max(((p.damping_factor - q.damping_factor) / p.damping_factor).abs())
            })
            .fold(0.0, f64::max);
        assert!(diff < previous, "×{factor}: {diff} did not fall below {previous}");
        if factor >= 1000.0 {
            assert!(diff < 1e-3, "×{factor}: {diff}");
        }
        if factor > 1.0 {
            // about 1/stiffness
            assert!(diff < 0.3 * previous, "×{factor}: {diff} vs {previous}");
        }
        previous = diff;
    }
}

#[test]
fn trends_the_thesis_reports() {
    // Thesis §4.3–4.4: K and κ rise with frequency below ω0; a larger C_d lowers the stiffness gradient.
    // torvib finds: with the calibrated spring (h ≈ 60.5 mm) κ rises monotonically below ω0 and K at ω0
    // exceeds the static stiffness, though K first dips by < 1 % (the spring's tip inertia on the massless
    // inner member); with the thesis's spring (h = 31.5 mm) K rises monotonically, while κ peaks near 0.25·ω0
    // (the physical slit law; the thesis's arctan law kept rising). Those are asserted as found.
    let base = coupling();
    let w0 = base.characteristic();
    let w: Vec<f64> = (1..=8).map(|i| w0 * i as f64 / 8.0).collect();
    let opts = RigOptions::default();
    let calibrated = sweep(&base, &w, &opts).unwrap();
    for pair in calibrated.windows(2) {
        assert!(pair[1].damping_factor > pair[0].damping_factor, "κ rises at ω = {}", pair[1].omega);
    }
    let kstat = statics::free_oil_stiffness(&base);
    assert!(calibrated.last().unwrap().dynamic_stiffness > kstat);
    let thesis = base.with_spring_height(0.0315);
    let thin = sweep(&thesis, &w, &opts).unwrap();
    for pair in thin.windows(2) {
        assert!(pair[1].dynamic_stiffness > pair[0].dynamic_stiffness, "K rises at ω = {}", pair[1].omega);
    }
    // larger C_d, lower stiffness gradient (K(ω0) − K(ω0/8)), for both springs
    for c in [&base, &thesis] {
        let grad = |cd: f64| {
            let p = sweep(&c.with_discharge_coefficient(cd), &[w0 / 8.0, w0], &opts).unwrap();
            p[1].dynamic_stiffness - p[0].dynamic_stiffness
        };
        let (g5, g6, g7) = (grad(0.5), grad(0.6), grad(0.7));
        assert!(g5 > g6 && g6 > g7, "{g5} {g6} {g7}");
    }
}

#[test]
fn derived_values_follow_the_thesis_equations() {
    // thesis Table A.3 from Tables A.1–A.2 by eqs A.1–A.8, and the corrected eq A.11 (DESIGN.md errata)
    let c = coupling().with_spring_height(0.0315);
    assert!((c.spring_length() - 0.372).abs() < 1e-15);
    assert!((c.spring_area() - 0.00315).abs() < 1e-15);
    assert!((c.second_moment() - 0.1 * 0.0315f64.powi(3) / 12.0).abs() < 1e-20);
    assert!((c.slit_area() - 0.00009).abs() < 1e-18);
    assert!((c.chamber_volume() - 0.000538).abs() < 1e-15);
    // K_max = n·r_B²·A_B·E/L_B with r_B = 0.135 + 0.012, A_B = 0.02·0.10: 1.0372e10 (thesis: 7.056e10 without r_B)
    let kmax = 12.0 * 0.147f64.powi(2) * 0.02 * 0.10 * 200e9 / 0.010;
    assert!((c.limiter_stiffness_max() - kmax).abs() / kmax < 1e-14);
    assert!((kmax - 1.0372e10).abs() / 1.0372e10 < 1e-4);
}

#[test]
fn bad_parameter_files_exit_2_naming_the_key() {
    let good = hydraulic::BC_110_THESIS_TOML;
    let cases = [
        ("negative_r1.toml", good.replace("inner_radius = 0.135", "inner_radius = -0.135"), "geometry.inner_radius"),
        ("r2_le_r1.toml", good.replace("outer_radius = 0.507", "outer_radius = 0.1"), "geometry.outer_radius"),
        (
            "height.toml",
            good.replace("calibrate_spring_height = true", "spring_height = 0.09"),
            "geometry.spring_height",
        ),
        (
            "cd.toml",
            good.replace("discharge_coefficient = 0.6", "discharge_coefficient = 1.7"),
            "slit.discharge_coefficient",
        ),
        (
            "cd_neg.toml",
            good.replace("discharge_coefficient = 0.6", "discharge_coefficient = -0.2"),
            "slit.discharge_coefficient",
        ),
        ("unknown.toml", good.replace("[slit]", "[slit]\ncolour = 1"), "slit.colour"),
        ("missing.toml", good.replace("bulk_modulus = 1.57e9", ""), "oil.bulk_modulus"),
    ];
    for (name, text, key) in cases {
        let path = temp_file(name, &text);
        for cmd in ["coupling", "rig", "catalogue"] {
            let (code, out, err) = torvib(&[cmd, path.to_str().unwrap()]);
            assert_eq!(code, 2, "{cmd} {name}: {out} {err}");
            assert_eq!(err.lines().count(), 1, "{err}");
            assert!(err.contains(name) && err.contains(key), "{name}: {err}");
        }
    }
}

#[test]
fn rig_json_has_the_contract_fields() {
    let (code, out, err) = torvib(&["rig", "--omega-rad-s", "50,300", "--json"]);
    assert_eq!(code, 0, "{err}");
    let d: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(d["static_stiffness"].as_f64().unwrap() > 0.0);
    let pts = d["points"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    for p in pts {
        for k in [
            "omega_rad_s",
            "dynamic_stiffness",
            "damping_factor",
            "dissipated_energy_j",
            "max_potential_energy_j",
            "cycles",
        ] {
            assert!(p[k].is_number(), "{k}");
        }
        for k in ["dynamic_stiffness", "damping_factor"] {
            assert!(p["catalogue"][k].is_number() && p["linearised"][k].is_number());
        }
    }
    let (code, out, _) = torvib(&["catalogue", "--omega-rad-s", "69,690,1380", "--json"]);
    assert_eq!(code, 0);
    let d: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = &d["points"][1];
    assert!((p["dynamic_stiffness"].as_f64().unwrap() - 1.37 * 4.7e6).abs() < 1e-6);
    assert!((p["damping_factor"].as_f64().unwrap() - 0.7).abs() < 1e-12);
    assert!((p["damping_coefficient"].as_f64().unwrap() - 0.7 * 1.37 * 4.7e6 / 690.0).abs() < 1e-6);
}
