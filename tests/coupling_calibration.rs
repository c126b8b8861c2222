//! Issue 9: the physical coupling calibrated to the coupling it models.
//!
//! - the bundled (calibrated) BC 110/10/45 meets the catalogue within 5 % of C_Tdyn and 0.05 of κ at every point
//!   of 0.05 … 1.0·ω0 (the catalogue: thesis eqs 2.13–2.18 with the corrected ranges), and the thesis's variant
//!   does not (the reason for the calibration);
//! - the calibration recovers known parameters from curves that the rig itself made;
//! - the amplitude dependence tends to the linearised model as the amplitude goes to zero;
//! - bad bounds and impossible fits end with the exit statuses of the contract.

use std::process::Command;
use torvib::coupling::hydraulic::rig::calibrate::{
    Bounded, CalibrationOptions, Parameter, Target, calibrate_to, default_grid,
};
use torvib::coupling::hydraulic::rig::{RigOptions, amplitude, sweep};
use torvib::coupling::hydraulic::{self, HydraulicCoupling};

fn torvib(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_torvib")).args(args).output().expect("run torvib");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn calibrated_bundled_coupling_meets_the_catalogue_within_5_percent_and_0_05() {
    let c = hydraulic::bc_110();
    let w = default_grid(&c, 1.0, 11);
    let pts = sweep(&c, &w, &RigOptions::default()).unwrap();
    for p in &pts {
        // the catalogue's C_Tdyn = C_Tstat(1 + 0.37 r), κ piecewise linear in r (thesis eqs 2.13, 2.16–2.17)
        let r = p.omega / 690.0;
        let k_cat = 4.7e6 * (1.0 + 0.37 * r);
        let kappa_cat = if r <= 0.3 { 0.02 + 1.1 * r } else { 0.2 + 0.5 * r };
        let dk = (p.dynamic_stiffness - k_cat) / k_cat;
        let dd = p.damping_factor - kappa_cat;
        assert!(dk.abs() <= 0.05, "ω = {}: K {} against {k_cat} ({:+.2} %)", p.omega, p.dynamic_stiffness, 100.0 * dk);
        assert!(dd.abs() <= 0.05, "ω = {}: κ {} against {kappa_cat} ({dd:+.4})", p.omega, p.damping_factor);
        assert!(p.convergence < 1e-6 && p.energy.relative_error() < 1e-6);
    }
    // every fitted value is marked as fitted, with the command that fitted it
    for key in ["spring_height", "air_fraction", "effective_area", "length"] {
        let line = hydraulic::BC_110_TOML.lines().find(|l| l.starts_with(&format!("{key} ="))).expect(key);
        assert!(line.contains("FITTED by `torvib calibrate"), "{line}");
    }
    // the thesis's variant, uncalibrated, is far off at ω0 (κ ≈ 2 against 0.70): what the calibration repairs
    let thesis = sweep(&hydraulic::bc_110_thesis(), &[690.0], &RigOptions::default()).unwrap();
    assert!(thesis[0].damping_factor > 1.5, "{}", thesis[0].damping_factor);
}

#[test]
fn calibration_recovers_known_height_orifice_area_and_air_from_rig_curves() {
    // the truth: the thesis variant's geometry with a known height, C_d·A and air fraction; its curves are made
    // by the rig itself (tight tolerances), then the fit starts elsewhere and must find them again to 1 %
    let base = hydraulic::bc_110_thesis();
    let truth = Parameter::AirFraction
        .set(&Parameter::OrificeArea.set(&Parameter::SpringHeight.set(&base, 0.0612), 1.2e-4), 4.0e-3);
    let w = default_grid(&truth, 1.0, 6);
    let exact = RigOptions { rtol: 1e-8, steady_tolerance: 1e-7, ..RigOptions::default() };
    let targets: Vec<Target> = sweep(&truth, &w, &exact)
        .unwrap()
        .iter()
        .map(|p| Target { omega: p.omega, dynamic_stiffness: p.dynamic_stiffness, damping_factor: p.damping_factor })
        .collect();
    let start = Parameter::AirFraction
        .set(&Parameter::OrificeArea.set(&Parameter::SpringHeight.set(&base, 0.058), 2.0e-4), 2.5e-3);
    let mut opts = CalibrationOptions::new(&start);
    opts.parameters = [Parameter::SpringHeight, Parameter::OrificeArea, Parameter::AirFraction]
        .iter()
        .map(|&p| Bounded::default_for(p, &start))
        .collect();
    opts.tolerance = 1e-6;
    opts.rig = RigOptions { rtol: 1e-7, steady_tolerance: 1e-6, ..RigOptions::default() };
    let cal = calibrate_to(&start, &targets, &opts, &|_, _, _, _| {}).unwrap();
    let expect = [0.0612, 1.2e-4, 4.0e-3];
    for (f, want) in cal.parameters.iter().zip(expect) {
        let rel = (f.value - want) / want;
        assert!(rel.abs() < 0.01, "{}: {} against {want} ({:+.3} %)", f.bounds.parameter.name(), f.value, 100.0 * rel);
    }
    assert!(cal.termination.converged, "{:?}", cal.termination);
    assert_eq!(cal.sensitivities.len(), 3);
}

#[test]
fn amplitude_dependence_tends_to_the_linearised_model_as_the_amplitude_goes_to_zero() {
    let c: HydraulicCoupling = hydraulic::bc_110();
    let w = [345.0, 690.0];
    let amps = [1e-3, 1e-2, 1e-1];
    let pts = amplitude::amplitude_sweep(&c, &w, &amps, &RigOptions::default()).unwrap();
    for chunk in pts.chunks(amps.len()) {
        let dev: Vec<(f64, f64)> = chunk
            .iter()
            .map(|p| {
                (
                    (p.dynamic_stiffness - p.linearised.0).abs() / p.linearised.0,
                    (p.damping_factor - p.linearised.1).abs(),
                )
            })
            .collect();
        // the deviation shrinks with the amplitude, and at 0.1 % T_KN it is below 1e-3 in both measures
        assert!(dev[0].0 < dev[1].0 && dev[1].0 < dev[2].0, "{dev:?}");
        assert!(dev[0].1 < dev[1].1 && dev[1].1 < dev[2].1, "{dev:?}");
        assert!(dev[0].0 < 1e-3 && dev[0].1 < 1e-3, "{dev:?}");
    }
}

#[test]
fn calibrate_rejects_bounds_outside_the_physical_range_with_exit_2() {
    for (args, needle) in [
        (vec!["calibrate", "--bound", "air=-0.1:0.02"], "air"),
        (vec!["calibrate", "--bound", "height=0:0.07"], "geometry.spring_height"),
        (vec!["calibrate", "--bound", "area=1e-5:1"], "slit.effective_area"),
        (vec!["calibrate", "--bound", "air=0.02:0.01"], "lower < upper"),
        (vec!["calibrate", "--parameters", "height,viscosity"], "viscosity"),
        (vec!["calibrate", "--bound", "pressure=2e5:3e5"], "not among the fitted"),
        (vec!["rig", "--amplitudes", "0,0.1"], "--amplitudes"),
    ] {
        let (code, _, err) = torvib(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn an_impossible_fit_exits_1_with_the_best_residuals() {
    // bounds that exclude every solution: almost gas-free oil cannot give the catalogue's soft trapped oil
    let (code, out, err) = torvib(&[
        "calibrate",
        "data/bc_110_10_45_thesis.toml",
        "--parameters",
        "air",
        "--bound",
        "air=0:1e-5",
        "--points",
        "4",
        "--max-evaluations",
        "8",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(out.contains("MISSES the target"), "{out}");
    assert!(out.contains("The fit at every frequency"), "{out}");
    assert!(out.contains("AT A BOUND"), "{out}");
}

#[test]
fn slit_takes_either_discharge_coefficient_or_effective_area() {
    let both = hydraulic::BC_110_THESIS_TOML
        .replace("discharge_coefficient = 0.6", "discharge_coefficient = 0.6\neffective_area = 5e-5");
    let e = HydraulicCoupling::from_toml(&both, "t.toml").unwrap_err().to_string();
    assert!(e.contains("slit.effective_area") && e.contains("not both"), "{e}");
    let area = hydraulic::BC_110_THESIS_TOML.replace("discharge_coefficient = 0.6", "effective_area = 1.8e-4");
    let c = HydraulicCoupling::from_toml(&area, "t.toml").unwrap();
    // the apparent discharge coefficient C_d·A/(ΔK_r·w) with ΔK_r·w = 0.9 mm × 0.1 m (thesis Table A.1)
    assert!((c.discharge_coefficient - 2.0).abs() < 1e-12);
    let huge = hydraulic::BC_110_THESIS_TOML.replace("discharge_coefficient = 0.6", "effective_area = 1.0");
    let e = HydraulicCoupling::from_toml(&huge, "t.toml").unwrap_err().to_string();
    assert!(e.contains("slit.effective_area"), "{e}");
}
