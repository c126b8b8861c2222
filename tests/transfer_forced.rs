//! Transfer functions, forced response, catalogue couplings and the descriptor form against closed forms.

mod common;

use common::two_inertia;
use faer::c64;
use std::f64::consts::PI;
use torvib::assembly::Assembly;
use torvib::coupling::CatalogueCoupling;
use torvib::linear::{ModeOptions, forced_response, frequency_grid, modes, transfer};
use torvib::model::{Model, rpm_to_rad_s};

fn asm(text: &str) -> Assembly {
    Assembly::new(&Model::from_toml(text, "test.toml").unwrap_or_else(|e| panic!("{e}")))
}

/// Two inertias joined by a complex stiffness z(ω), torque at `a`: (θ_a, θ_b) per unit torque.
fn two_dof(j1: f64, j2: f64, z: c64, w: f64) -> (c64, c64) {
    let d11 = z - w * w * j1;
    let d22 = z - w * w * j2;
    let det = d11 * d22 - z * z;
    (d22 / det, z / det)
}

#[test]
fn two_inertia_transfer_functions_match_the_closed_form() {
    let (j1, j2, k, c) = (9000.0, 16000.0, 1.4e7, 2.0e4);
    let a = asm(&two_inertia(j1, j2, k, c, ""));
    let outs = [a.output("a").unwrap(), a.output("b").unwrap(), a.output("s").unwrap(), a.output("b.speed").unwrap()];
    let freqs = frequency_grid(0.05, 40.0, 4000, true);
    let tf = transfer(&a, 0.0, 0, &outs, &freqs).unwrap();
    let mut worst: f64 = 0.0;
    for (i, &f) in freqs.iter().enumerate() {
        let w = 2.0 * PI * f;
        let z = c64::new(k, w * c);
        let (ta, tb) = two_dof(j1, j2, z, w);
        let torque = z * (ta - tb);
        let speed = c64::new(0.0, w) * tb;
        for (got, want) in
            [(tf[0].values[i], ta), (tf[1].values[i], tb), (tf[2].values[i], torque), (tf[3].values[i], speed)]
        {
            worst = worst.max((got - want).norm() / want.norm());
        }
    }
    assert!(worst < 1e-11, "worst relative error {worst}");
    // linear spacing includes both ends
    let g = frequency_grid(1.0, 2.0, 5, false);
    assert_eq!(g, vec![1.0, 1.25, 1.5, 1.75, 2.0]);
}

const CATALOGUE: &str = "name = 'cat'\n\
    [[inertia]]\nname = 'a'\ninertia = 9000.0\n[[inertia]]\nname = 'b'\ninertia = 16000.0\n\
    [[coupling]]\nname = 'c'\nkind = 'catalogue'\nfrom = 'a'\nto = 'b'\nstatic_stiffness = 14.1e6\n\
    characteristic_frequency = 690.0\nnominal_torque = 654e3\ninner_inertia = 21.7\nouter_inertia = 305.0\n";

fn bc110x3() -> CatalogueCoupling {
    CatalogueCoupling {
        static_stiffness: 14.1e6,
        characteristic_frequency: 690.0,
        nominal_torque: 654e3,
        inner_inertia: 21.7,
        outer_inertia: 305.0,
    }
}

#[test]
fn catalogue_coupling_transfer_uses_the_complex_stiffness_at_each_frequency() {
    let a = asm(CATALOGUE);
    let (j1, j2) = (9021.7, 16305.0);
    let cat = bc110x3();
    let outs = [a.output("b").unwrap(), a.output("c").unwrap()];
    let freqs = frequency_grid(0.1, 250.0, 500, true);
    let tf = transfer(&a, 0.0, 0, &outs, &freqs).unwrap();
    for (i, &f) in freqs.iter().enumerate() {
        let w = 2.0 * PI * f;
        let z = cat.complex_stiffness(w);
        let (ta, tb) = two_dof(j1, j2, z, w);
        assert!((tf[0].values[i] - tb).norm() / tb.norm() < 1e-11);
        let torque = z * (ta - tb);
        assert!((tf[1].values[i] - torque).norm() / torque.norm() < 1e-11);
    }
}

#[test]
fn catalogue_modes_are_self_consistent() {
    // ω solves ω² = C_Tdyn(ω)·(J1+J2)/(J1·J2): solved here by bisection, independently of the library
    let a = asm(CATALOGUE);
    let (j1, j2) = (9021.7, 16305.0);
    let cat = bc110x3();
    let jr = j1 * j2 / (j1 + j2);
    let h = |w: f64| w * w * jr - cat.dynamic_stiffness(w);
    let (mut lo, mut hi) = (1.0, 500.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if h(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let exact = 0.5 * (lo + hi);
    let r = modes(&a, &ModeOptions::default()).unwrap();
    let u = &r.undamped[1];
    assert!((u.omega - exact).abs() / exact < 1e-11, "{} vs {exact}", u.omega);
    assert!(u.iterations >= 2);
    // damped: λ²J_r + λ·κC/ω + C = 0 with ω = Im λ (equivalent viscous damping at the mode's own frequency)
    let mut w = exact;
    let mut lam = c64::new(0.0, 0.0);
    for _ in 0..200 {
        let k = cat.dynamic_stiffness(w);
        let b = cat.damping_coefficient(w);
        let disc = c64::new(b * b - 4.0 * jr * k, 0.0).sqrt();
        lam = (c64::new(-b, 0.0) + disc) / (2.0 * jr);
        w = lam.im;
    }
    let d = &r.damped[0];
    assert!((d.eigenvalue - lam).norm() / lam.norm() < 1e-10, "{:?} vs {lam:?}", d.eigenvalue);
    assert!(d.residual < 1e-10);
}

#[test]
fn forced_response_is_the_transfer_function_times_the_excitation() {
    let (j1, j2, k, c) = (9000.0, 16000.0, 1.4e7, 2.0e4);
    let extra = "[operating]\nrated_speed_rpm = 150.0\nmin_speed_rpm = 60.0\nmax_speed_rpm = 150.0\n\
                 [[excitation]]\nnode = 'a'\norder = 7.0\namplitude = 3819.7\nphase_deg = 30.0\n";
    let a = asm(&two_inertia(j1, j2, k, c, extra));
    let speeds: Vec<f64> = (0..50).map(|i| rpm_to_rad_s(20.0 + 3.0 * i as f64)).collect();
    let fr = forced_response(&a, &speeds).unwrap();
    assert_eq!(fr.harmonics, vec![7.0]);
    let s = fr.names.iter().position(|n| n == "s").unwrap();
    for (i, &speed) in speeds.iter().enumerate() {
        let w = 7.0 * speed;
        let z = c64::new(k, w * c);
        let (ta, tb) = two_dof(j1, j2, z, w);
        let want = (z * (ta - tb)).norm() * 3819.7;
        let got = fr.amplitude[s][0][i];
        assert!((got - want).abs() / want < 1e-11);
    }
}

#[test]
fn descriptor_eigenvalues_are_the_damped_eigenvalues() {
    let a = Assembly::new(&torvib::model::reference_model());
    let speed = rpm_to_rad_s(150.0);
    // evaluate the catalogue coupling at the first mode's frequency and compare with that mode
    let r = modes(&a, &ModeOptions { speed, ..ModeOptions::default() }).unwrap();
    let w1 = r.damped[0].eigenvalue.im;
    let d = a.descriptor(speed, w1, &[0]);
    let e = d.e.to_dense();
    let am = d.a.to_dense();
    let g = am.generalized_eigen(&e).unwrap();
    let n = e.nrows();
    let lams: Vec<c64> = (0..n).map(|i| g.S_a()[i] / g.S_b()[i]).collect();
    let target = r.damped[0].eigenvalue;
    let best = lams.iter().map(|l| (l - target).norm()).fold(f64::INFINITY, f64::min);
    assert!(best / target.norm() < 1e-9, "nearest {best}");
    assert_eq!(d.b.nrows(), n);
}
