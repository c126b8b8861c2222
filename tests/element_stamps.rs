//! One test per element: its frequency-domain stamp equals the Jacobian of its time-domain forces at an
//! operating point (issue 11). This is the property that makes the linear analyses and the time domain one
//! model: K = −∂f/∂u, C = −∂f/∂u̇ for the linear elements, dQ/dω for the propeller law, and for the hydraulic
//! coupling the condensed dynamic stiffness −(F_θ + F_y (iωE − G_y)⁻¹ (G_θ + iω G_θ̇)) of its nonlinear
//! equations linearised by finite differences about rest, against the analytic linearisation
//! ([`torvib::coupling::hydraulic::linear::member_dynamic_stiffness`]).

use faer::c64;
use faer::prelude::*;
use torvib::coupling::CatalogueCoupling;
use torvib::coupling::hydraulic::element::{HydraulicElement, OilBalance};
use torvib::coupling::hydraulic::{bc_110, bc_110_thesis, linear::member_dynamic_stiffness};
use torvib::element::{Element, Spring};
use torvib::shaft::UniformShaft;

/// Central-difference Jacobians (∂f/∂u, ∂f/∂u̇) of an element's time-domain forces at (u, u̇), step `h`.
fn jacobians(e: &dyn Element, u: &[f64], v: &[f64], h: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = u.len();
    let f = |u: &[f64], v: &[f64]| {
        let mut out = vec![0.0; n];
        e.forces(u, v, &mut out);
        out
    };
    let column = |du: bool, j: usize| {
        let (mut up, mut um, mut vp, mut vm) = (u.to_vec(), u.to_vec(), v.to_vec(), v.to_vec());
        if du {
            up[j] += h;
            um[j] -= h;
        } else {
            vp[j] += h;
            vm[j] -= h;
        }
        let (a, b) = (f(&up, &vp), f(&um, &vm));
        (0..n).map(|i| (a[i] - b[i]) / (2.0 * h)).collect::<Vec<f64>>()
    };
    let mut ju = vec![vec![0.0; n]; n];
    let mut jv = vec![vec![0.0; n]; n];
    for j in 0..n {
        let (cu, cv) = (column(true, j), column(false, j));
        for i in 0..n {
            ju[i][j] = cu[i];
            jv[i][j] = cv[i];
        }
    }
    (ju, jv)
}

/// max |A + J| / max |A|: how far the stamp A is from −J.
fn mismatch(stamp: &[Vec<f64>], jac: &[Vec<f64>]) -> f64 {
    let scale = stamp.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    let worst = stamp.iter().flatten().zip(jac.iter().flatten()).fold(0.0f64, |m, (a, j)| m.max((a + j).abs()));
    worst / scale
}

#[test]
fn spring_stamp_is_minus_the_jacobian_of_its_time_domain_torque() {
    let s = Spring { stiffness: 6.0e8, damping: 1.3e3 };
    // the forces are linear: central differences are exact up to rounding at any operating point and step, so
    // the step is large against the rounding of the torque (ε·|f|/h)
    let (ju, jv) = jacobians(&s, &[2.5e-3], &[-0.7], 1e-2);
    let stamp = s.stamp(0.0);
    assert!(mismatch(&stamp.stiffness, &ju) < 1e-9, "K {:?} vs −∂f/∂u {:?}", stamp.stiffness, ju);
    assert!(mismatch(&stamp.damping, &jv) < 1e-9, "C {:?} vs −∂f/∂u̇ {:?}", stamp.damping, jv);
}

#[test]
fn distributed_shaft_stamp_is_minus_the_jacobian_of_its_element_wise_forces() {
    // a hollow steel shaft with 4 retained modes and modal damping: the stamp is assembled from K_r and Φ, the
    // forces from the residual twists d = θ_ends − Φη and the modal stiffnesses, two different routes
    let s = UniformShaft {
        length: 7.5,
        outer_diameter: 0.42,
        inner_diameter: 0.12,
        shear_modulus: 8.1e10,
        density: 7850.0,
        modes: 4,
        damping_ratio: 0.02,
    };
    let n = s.local_size();
    assert_eq!(n, 2 + 5);
    let u: Vec<f64> = (0..n).map(|i| 1e-3 * (1.0 + i as f64).sin()).collect();
    let v: Vec<f64> = (0..n).map(|i| 0.1 * (2.0 + i as f64).cos()).collect();
    // linear forces: a step large against their rounding (see the spring)
    let (ju, jv) = jacobians(&s, &u, &v, 1e-2);
    let stamp = s.stamp(0.0);
    let (mk, mc) = (mismatch(&stamp.stiffness, &ju), mismatch(&stamp.damping, &jv));
    assert!(mk < 1e-8, "K against −∂f/∂u: {mk:.2e}");
    assert!(mc < 1e-8, "C against −∂f/∂u̇: {mc:.2e}");
    // and the strain energy's gradient is the elastic force (energy conservation of the time domain)
    let mut f = vec![0.0; n];
    s.elastic_forces(0.0, &u, &mut f);
    for j in 0..n {
        let h = 1e-7;
        let (mut up, mut um) = (u.clone(), u.clone());
        up[j] += h;
        um[j] -= h;
        let g = (s.strain_energy(0.0, &up) - s.strain_energy(0.0, &um)) / (2.0 * h);
        let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!((g - f[j]).abs() < 1e-6 * scale, "∂V/∂u_{j} = {g} against K·u = {}", f[j]);
    }
}

#[test]
fn catalogue_coupling_stamp_at_a_frequency_is_its_complex_stiffness_and_the_classic_coupling_its_jacobian() {
    // thesis Table A.1: BC 110/10/45, C_Tstat = 4.7 MN·m/rad, ω0 = 38 rad/s
    let c = CatalogueCoupling {
        static_stiffness: 4.7e6,
        characteristic_frequency: 38.0,
        nominal_torque: 1.1e5,
        inner_inertia: 117.0,
        outer_inertia: 144.0,
    };
    for w in [5.0, 38.0, 43.0, 120.0] {
        // Z(ω) = K(ω) + iωC(ω) of the stamp equals the catalogue's C_Tdyn(1 + iκ) (eqs 2.13–2.18)
        let s = c.stamp(w);
        let z = c.complex_stiffness(w);
        let from_stamp = c64::new(s.stiffness[0][0], w * s.damping[0][0]);
        assert!((from_stamp - z).norm() <= 1e-14 * z.norm(), "ω = {w}: {from_stamp} against {z}");
        // the classic linear coupling at that reference frequency is the time-domain element whose Jacobian is
        // C_Tstat and κC_Tdyn/ω (thesis §5.1)
        let classic = c.classic_linear(w);
        let (ju, jv) = jacobians(&classic, &[1e-3], &[0.2], 1e-6);
        assert!((-ju[0][0] - c.static_stiffness).abs() < 1e-8 * c.static_stiffness);
        let b = c.damping_factor(w) * c.dynamic_stiffness(w) / w;
        assert!((-jv[0][0] - b).abs() < 1e-8 * b, "ω = {w}: {} against κC_Tdyn/ω = {b}", -jv[0][0]);
    }
    // at rest the catalogue element's own time-domain forces have the stamp at ω = 0 as their Jacobian
    let (ju, jv) = jacobians(&c, &[1e-3], &[0.2], 1e-6);
    let s0 = c.stamp(0.0);
    assert!(mismatch(&s0.stiffness, &ju) < 1e-9);
    assert!(jv[0][0].abs() < 1e-9 && s0.damping[0][0] == 0.0);
}

#[test]
fn propeller_stamp_is_the_derivative_of_the_propeller_law_the_drive_train_integrates() {
    // the bundled reference train: its assembly's propeller damping at the operating speed against the
    // derivative of the time domain's torque law Q = k·ω|ω| at the propeller's speed (gear ratio applied)
    let model = torvib::model::reference_model();
    let asm = torvib::assembly::Assembly::new(&model);
    let p = model.propeller.as_ref().expect("the reference train has a propeller");
    let ratio = model.speed_ratios[p.node];
    for speed in [6.0, 12.0, 15.7] {
        let w = speed * ratio;
        let h = 1e-6 * w;
        let dq = (torvib::propeller::law_torque(p.law_coefficient, w + h)
            - torvib::propeller::law_torque(p.law_coefficient, w - h))
            / (2.0 * h);
        let stamp = asm.propeller_damping(speed);
        assert!((stamp - dq).abs() < 1e-8 * dq, "speed {speed} rad/s: stamp {stamp} against dQ/dω {dq}");
        // the element itself: its stamp at this speed against the Jacobian of its own time-domain torque
        let law = p.law(ratio);
        let (ju, jv) = jacobians(&law, &[0.3], &[w], 1e-6 * w);
        let c = law.stamp_at_speed(0.0, speed).damping;
        assert!(ju[0][0] == 0.0, "the propeller law has no stiffness");
        assert!(mismatch(&c, &jv) < 1e-8, "speed {speed} rad/s: stamp {c:?} against −∂f/∂θ̇ {jv:?}");
    }
}

/// The hydraulic element's linearisation about rest by central differences: the condensed dynamic stiffness on
/// the member angles at ω.
fn hydraulic_dynamic_stiffness_by_differences(el: &mut HydraulicElement, omegas: &[f64]) -> Vec<[[c64; 2]; 2]> {
    let ns = el.n_states();
    // the full argument z = [θ1, θ2, θ̇1, θ̇2, y]; steps by kind: angles, rates, spring coordinates, oil
    let mut step = vec![1e-8, 1e-8, 1e-6, 1e-6];
    for i in 0..ns {
        let off = i % el.stride();
        step.push(if off < el.nm() {
            1e-9
        } else if off < 2 * el.nm() {
            1e-7
        } else {
            1e-2
        });
    }
    let eval = |el: &mut HydraulicElement, z: &[f64]| -> (Vec<f64>, [f64; 2]) {
        let mut out = vec![0.0; ns];
        let balance = OilBalance::Explicit { member_rates: [z[2], z[3]] };
        let loads = el.rates([z[0], z[1]], balance, &z[4..], &mut out);
        (out, [loads.inner, loads.outer])
    };
    let nz = 4 + ns;
    let mut g = vec![vec![0.0; nz]; ns];
    let mut fm = vec![vec![0.0; nz]; 2];
    for j in 0..nz {
        let (mut zp, mut zm) = (vec![0.0; nz], vec![0.0; nz]);
        zp[j] = step[j];
        zm[j] = -step[j];
        let ((gp, fp), (gm, fmm)) = (eval(el, &zp), eval(el, &zm));
        for i in 0..ns {
            g[i][j] = (gp[i] - gm[i]) / (2.0 * step[j]);
        }
        for i in 0..2 {
            fm[i][j] = (fp[i] - fmm[i]) / (2.0 * step[j]);
        }
    }
    omegas
        .iter()
        .map(|&w| {
            let iw = c64::new(0.0, w);
            // (iωE − G_y) ŷ = (G_θ + iω G_θ̇) θ̂
            let a = Mat::<c64>::from_fn(ns, ns, |i, j| {
                let e = if i == j { el.mass_diagonal(i) } else { 0.0 };
                iw * e - c64::new(g[i][4 + j], 0.0)
            });
            let rhs = Mat::<c64>::from_fn(ns, 2, |i, b| c64::new(g[i][b], 0.0) + iw * g[i][2 + b]);
            let y = a.partial_piv_lu().solve(&rhs);
            let mut z = [[c64::new(0.0, 0.0); 2]; 2];
            for a in 0..2 {
                for b in 0..2 {
                    let mut v = c64::new(fm[a][b], 0.0);
                    for k in 0..ns {
                        v += y[(k, b)] * fm[a][4 + k];
                    }
                    z[a][b] = -v;
                }
            }
            z
        })
        .collect()
}

#[test]
fn hydraulic_coupling_linearised_in_the_time_domain_equals_its_frequency_domain_dynamic_stiffness() {
    // the bundled BC 110/10/45 (calibrated) and the thesis's variant, over the catalogue's frequency range
    // (ω0 = 38 rad/s): the nonlinear element's equations linearised by differences against the analytic
    // linearisation the frequency domain uses
    let omegas = [2.0, 20.0, 38.0, 100.0, 400.0];
    for c in [bc_110(), bc_110_thesis()] {
        let mut el = HydraulicElement::new(&c, 1);
        let fd = hydraulic_dynamic_stiffness_by_differences(&mut el, &omegas);
        let mut worst = 0.0f64;
        for (w, zf) in omegas.iter().zip(&fd) {
            let za = member_dynamic_stiffness(&c, &el.cell, *w);
            let scale = za[0][0].norm();
            for a in 0..2 {
                for b in 0..2 {
                    let d = (zf[a][b] - za[a][b]).norm() / scale;
                    worst = worst.max(d);
                    assert!(
                        d < 1e-6,
                        "{} at ω = {w} rad/s: Z[{a}][{b}] by differences {} against analytic {} ({d:.2e})",
                        c.name,
                        zf[a][b],
                        za[a][b]
                    );
                }
            }
        }
        println!("{}: worst relative difference of Z over ω = {omegas:?} rad/s: {worst:.2e}", c.name);
    }
}

/// The reference train with a 3:1 reduction gear between the flange and a gear wheel (the shaft line turns
/// slower), so that the gear's speed ratio enters every node's DOF map.
fn geared_reference_text() -> String {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/reference_drive_train.toml"))
        .expect("bundled reference train");
    let text = text.replace(
        "[[distributed_shaft]]\nname = \"shaft\"\nfrom = \"flange\"",
        "[[inertia]]\nname = \"wheel\"\ninertia = 120.0\n\n[[gear]]\nname = \"gearbox\"\nfrom = \"flange\"\nto = \"wheel\"\n\
         ratio = 3.0\n\n[[distributed_shaft]]\nname = \"shaft\"\nfrom = \"wheel\"",
    );
    assert!(text.contains("[[gear]]"), "the reference file's shaft entry moved: update the test's edit");
    // the physical model's file is resolved next to the model: point at the bundled one
    text.replace(
        "physical_model = \"bc_110_10_45.toml\"",
        &format!("physical_model = \"{}/data/bc_110_10_45.toml\"", env!("CARGO_MANIFEST_DIR")),
    )
}

#[test]
fn engine_gear_and_propeller_in_the_drive_train_ode_linearise_to_the_frequency_domain_assembly() {
    // The whole time-domain train with the classic coupling, the governor off (the engine delivers a constant
    // torque, as the frequency domain takes it: an inertia with no stiffness or damping of its own) and no
    // harmonics: its right-hand side D·ẋ = f linearised by central differences about a turning state must be
    // −K and −C of the frequency domain's assembly of the same model, with the open-water propeller's damping
    // dQ/dω at that speed, through the gear's DOF map.
    use torvib::transient::{CouplingChoice, PropellerCondition, TransientOptions, build};
    let path = std::env::temp_dir().join(format!("torvib-stamps-{}-geared.toml", std::process::id()));
    std::fs::write(&path, geared_reference_text()).unwrap();
    let model = torvib::model::Model::from_file(&path).expect("the geared reference train is valid");
    let reference_frequency = 43.0;
    let opts = TransientOptions {
        coupling: CouplingChoice::Linear { reference_frequency },
        condition: PropellerCondition::OpenWater,
        governor: false,
        engine_torque: 2.0e5,
        harmonics: false,
        ice: None,
        ..TransientOptions::default()
    };
    let mut dt = build(&model, &opts).expect("the time-domain train");
    // the frequency domain's model: the catalogue coupling as the classic linear one, the same assembly
    let mut linear = model.clone();
    for e in &mut linear.elements {
        if let torvib::model::ElementKind::CatalogueCoupling(c) = &e.kind {
            let s = c.catalogue.classic_linear(reference_frequency);
            e.kind = torvib::model::ElementKind::LinearCoupling { stiffness: s.stiffness, damping: s.damping };
        }
    }
    let asm = torvib::assembly::Assembly::new(&linear);
    let nd = dt.nd;
    assert_eq!(asm.n(), nd, "the same DOFs in both domains");
    // a turning state: the rigid rotation at 12 rad/s of the speed node, small twists and vibration speeds
    let speed = 12.0;
    let mut x = vec![0.0; dt.n()];
    let mut rng = torvib::la::dense::XorShift::new(11);
    for (i, node) in model.nodes.iter().enumerate() {
        let (d, s) = asm.node_dof(i);
        let ratio = model.speed_ratios[i];
        assert!(ratio > 0.0, "node {} turns with the speed node", node.name);
        x[d] = (0.7 + 1e-3 * rng.next_f64()) * ratio / s;
        x[nd + d] = speed * ratio / s;
    }
    for d in 0..nd {
        x[nd + d] += 1e-2 * (rng.next_f64() - 0.5);
    }
    let rhs = |dt: &mut torvib::transient::DriveTrain, x: &[f64]| {
        let mut f = vec![0.0; x.len()];
        dt.rhs_physical(0.0, x, &mut f);
        f
    };
    // the assembly's propeller damping at the state's own speed of the speed node (vibration included)
    let speed_node = model.operating.as_ref().expect("the reference train has [operating]").speed_node;
    let (ds, ss) = asm.node_dof(speed_node);
    let speed = x[nd + ds] * ss / model.speed_ratios[speed_node];
    let (k, c) = asm.stiffness_damping(speed, 0.0);
    let (kd, cd) = (asm.pattern.to_dense(&k), asm.pattern.to_dense(&c));
    let scale_k = (0..nd).flat_map(|i| (0..nd).map(move |j| (i, j))).fold(0.0f64, |m, (i, j)| m.max(kd[(i, j)].abs()));
    let scale_c = (0..nd).flat_map(|i| (0..nd).map(move |j| (i, j))).fold(0.0f64, |m, (i, j)| m.max(cd[(i, j)].abs()));
    let (mut worst_k, mut worst_c) = (0.0f64, 0.0f64);
    for j in 0..nd {
        for (block, h) in [(0usize, 1e-4), (nd, 1e-3)] {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[block + j] += h;
            xm[block + j] -= h;
            let (fp, fm) = (rhs(&mut dt, &xp), rhs(&mut dt, &xm));
            for i in 0..nd {
                let jac = (fp[nd + i] - fm[nd + i]) / (2.0 * h);
                if block == 0 {
                    worst_k = worst_k.max((jac + kd[(i, j)]).abs() / scale_k);
                } else {
                    worst_c = worst_c.max((jac + cd[(i, j)]).abs() / scale_c);
                }
            }
        }
    }
    // the forces are linear in q and quadratic in v (the propeller law): central differences are exact up to
    // rounding, ε·|f|/h relative to the largest entry
    eprintln!("geared train, {nd} DOFs: |∂f/∂q + K| ≤ {worst_k:.2e}·max|K|, |∂f/∂v + C| ≤ {worst_c:.2e}·max|C|");
    assert!(worst_k < 1e-7, "∂f/∂q against −K: worst {worst_k:.2e} of max |K|");
    assert!(worst_c < 1e-7, "∂f/∂v against −C: worst {worst_c:.2e} of max |C|");
    // the engine row is in the loop above: with its constant torque it adds no stiffness or damping, as in the
    // frequency domain, where it is its node's inertia alone (the governor, a PI law on the speed with a time
    // constant of seconds, is left out of the torsional analyses by convention and only the time domain has it)
    let e = dt.engine().expect("the reference train has an engine");
    assert_eq!(e.fixed_torque, Some(opts.engine_torque));
}
