//! Mode shapes against a high-precision textbook evaluation, boundary conditions, and
//! orthonormality / modal stiffness by quadrature.

mod beam_support;

use beam_support::{composite_rule, gauss_legendre, reference_shapes};
use torvib::coupling::hydraulic::beam::{BeamError, FlexibleMode, FreeFreeBeam, Mode};

fn sci(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:.1e}")).collect::<Vec<_>>().join(" ")
}

/// The helpers themselves: Gauss–Legendre integrates x^{2n−1} exactly.
#[test]
fn quadrature_helper_is_exact_on_polynomials() {
    let rule = gauss_legendre(20);
    for k in 0..40 {
        let got: f64 = rule.iter().map(|(x, w)| w * x.powi(k)).sum();
        let exact = if k % 2 == 0 { 2.0 / (k + 1) as f64 } else { 0.0 };
        assert!((got - exact).abs() < 1e-14, "x^{k}: {got}");
    }
}

/// Shapes and slopes (and curvature, third derivative) of modes 1–100, 150, …, 2000 at 12
/// points against mpmath's evaluation of the textbook cosh/sinh form (50 digits after
/// cancellation). Errors are scaled by the derivative's amplitude λ^k (|d^kY/ds^k| ≤ ~2λ^k).
#[test]
fn shapes_match_high_precision_textbook_form() {
    let length = 1.7; // not 1: exercises the x/L scaling
    let rows = reference_shapes();
    assert!(rows.len() >= 100 * 12);
    let mut worst_low = [0.0f64; 4]; // modes 1..=100
    let mut worst_high = [0.0f64; 4]; // 150..=2000
    for row in &rows {
        let mode = FlexibleMode::new(row.mode, length).unwrap();
        let lam = mode.kl();
        let x = if row.s == 1.0 { length } else { row.s * length };
        let v = mode.values(x).unwrap();
        // back to derivatives with respect to s
        let got = [v.shape, v.slope * length, v.curvature * length.powi(2), v.third * length.powi(3)];
        let worst = if row.mode <= 100 { &mut worst_low } else { &mut worst_high };
        for k in 0..4 {
            let err = (got[k] - row.d[k]).abs() / lam.powi(k as i32);
            worst[k] = worst[k].max(err);
        }
    }
    println!("modes 1-100, max scaled error of Y, Y', Y'', Y''': {}", sci(&worst_low));
    println!("modes 150-2000:                                  {}", sci(&worst_high));
    for k in 0..4 {
        assert!(worst_low[k] <= 1e-9, "derivative {k}: {:e}", worst_low[k]);
        assert!(worst_high[k] <= 1e-9, "derivative {k}: {:e}", worst_high[k]);
    }
}

/// The textbook form evaluated in f64 is what the stable form replaces: show it fails by mode
/// 20 near x = L while the stable form does not (guards the motivation, and the data).
#[test]
fn textbook_form_in_f64_loses_digits() {
    let rows = reference_shapes();
    let row = rows.iter().find(|r| r.mode == 20 && r.s == 0.999).unwrap();
    let lam = FlexibleMode::new(20, 1.0).unwrap().kl();
    let sigma = (lam.cosh() - lam.cos()) / (lam.sinh() - lam.sin());
    let u = lam * row.s;
    let naive = u.cosh() + u.cos() - sigma * (u.sinh() + u.sin());
    let stable = FlexibleMode::new(20, 1.0).unwrap().shape(row.s).unwrap();
    println!(
        "mode 20 at s = 0.999: textbook f64 error {:.1e}, stable {:.1e}",
        (naive - row.d[0]).abs(),
        (stable - row.d[0]).abs()
    );
    assert!((naive - row.d[0]).abs() > 1e-6);
    assert!((stable - row.d[0]).abs() < 1e-13);
}

/// Free ends (Y'' = Y''' = 0) and the end values Y(0) = 2, Y(L) = 2(−1)ⁿ⁺¹ of Blevins'
/// normalisation, for modes 1 … 10 000 (the textbook form gives these exactly at both ends).
#[test]
fn free_end_conditions_up_to_mode_10000() {
    let length = 0.35;
    let mut worst = [0.0f64; 4];
    for n in (1..=200).chain((300..=10_000).step_by(97)) {
        let m = FlexibleMode::new(n, length).unwrap();
        let b = m.wavenumber();
        let parity = if n % 2 == 1 { 1.0 } else { -1.0 };
        for (x, y_end) in [(0.0, 2.0), (length, 2.0 * parity)] {
            let v = m.values(x).unwrap();
            worst[0] = worst[0].max((v.shape - y_end).abs());
            worst[1] = worst[1].max((v.slope.abs() / b - 2.0 * m.sigma()).abs());
            worst[2] = worst[2].max(v.curvature.abs() / (b * b));
            worst[3] = worst[3].max(v.third.abs() / (b * b * b));
        }
    }
    println!("end errors |Y - (+-2)|, |Y'/b| - 2 sigma, |Y''|/b^2, |Y'''|/b^3: {}", sci(&worst));
    assert!(worst.iter().all(|&e| e <= 1e-13), "{worst:?}");
}

/// ∫₀ᴸ Y_m Y_n dx = L δ_mn, ∫ Y_n dx = 0, ∫ (x − L/2) Y_n dx = 0 and
/// ∫ EI Y_m'' Y_n'' dx = k_n δ_mn (Rayleigh quotient ⇒ k_n = m_n ω_n²), modes 1–100, by
/// composite 20-point Gauss–Legendre quadrature (exact to rounding for these integrands).
#[test]
fn orthonormality_and_modal_stiffness_by_quadrature() {
    let (length, ei, rho_a) = (0.8, 3.0e3, 2.5);
    let beam = FreeFreeBeam::new(length, ei, rho_a).unwrap();
    let count = 100;
    let pts = composite_rule(0.0, length, 300, 20);
    let modes: Vec<FlexibleMode> = (1..=count).map(|n| beam.flexible_mode(n).unwrap()).collect();
    let vals: Vec<Vec<(f64, f64)>> = modes
        .iter()
        .map(|m| {
            pts.iter()
                .map(|&(x, _)| {
                    let v = m.values(x).unwrap();
                    (v.shape, v.curvature)
                })
                .collect()
        })
        .collect();
    let (mut mass_err, mut stiff_err, mut rigid_err) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..count {
        let k_i = beam.modal_stiffness(Mode::Flexible(i + 1)).unwrap();
        let m_i = beam.modal_mass(Mode::Flexible(i + 1)).unwrap();
        for j in 0..=i {
            let k_j = beam.modal_stiffness(Mode::Flexible(j + 1)).unwrap();
            let (mut m, mut k) = (0.0, 0.0);
            for (q, &(_, w)) in pts.iter().enumerate() {
                m += w * rho_a * vals[i][q].0 * vals[j][q].0;
                k += w * ei * vals[i][q].1 * vals[j][q].1;
            }
            let (m_exact, k_exact) = if i == j { (m_i, k_i) } else { (0.0, 0.0) };
            mass_err = mass_err.max((m - m_exact).abs() / m_i);
            stiff_err = stiff_err.max((k - k_exact).abs() / (k_i * k_j).sqrt());
        }
        let trans: f64 = pts.iter().zip(&vals[i]).map(|((_, w), v)| w * v.0).sum();
        let rot: f64 = pts.iter().zip(&vals[i]).map(|((x, w), v)| w * (x - length / 2.0) * v.0).sum();
        rigid_err = rigid_err.max(trans.abs() / length).max(rot.abs() / length.powi(2));
    }
    println!("modes 1-{count}: mass orthonormality {mass_err:.1e}, stiffness {stiff_err:.1e}, rigid {rigid_err:.1e}");
    assert!(mass_err < 1e-12 && stiff_err < 1e-12 && rigid_err < 1e-12);
    // modal mass = ρA·L under this normalisation
    assert_eq!(beam.modal_mass(Mode::Flexible(3)).unwrap(), rho_a * length);
}

/// Rigid-body modes: masses by quadrature (mass, rotary inertia about the centre), shapes.
#[test]
fn rigid_body_modes() {
    let (length, rho_a) = (1.3, 4.0);
    let beam = FreeFreeBeam::new(length, 10.0, rho_a).unwrap();
    let pts = composite_rule(0.0, length, 4, 8);
    for (mode, units) in [(Mode::Translation, "kg"), (Mode::Rotation, "kg m^2")] {
        let q: f64 = pts.iter().map(|&(x, w)| w * rho_a * beam.mode_values(mode, x).unwrap().shape.powi(2)).sum();
        let m = beam.modal_mass(mode).unwrap();
        println!("{mode:?}: modal mass {m} {units}, quadrature {q}");
        assert!((q - m).abs() < 1e-14 * m);
        assert_eq!(beam.natural_frequency(mode).unwrap(), 0.0);
        assert_eq!(beam.modal_stiffness(mode).unwrap(), 0.0);
        assert_eq!(beam.modal_damping(mode, 0.05).unwrap(), 0.0);
    }
    assert_eq!(beam.mass(), rho_a * length);
    assert!((beam.rotary_inertia() - rho_a * length.powi(3) / 12.0).abs() < 1e-15);
    let r = beam.mode_values(Mode::Rotation, 0.2).unwrap();
    assert_eq!((r.shape, r.slope), (0.2 - 0.65, 1.0));
}

/// ω_n = λ_n²/L²·√(EI/ρA) against the textbook expression for a steel strip, and the modal
/// damping b_n = 2 ξ ω_n m_n.
#[test]
fn natural_frequencies_and_damping() {
    // 200 mm × 50 mm × 10 mm steel strip: ω_n = λ²/L² · H·√(E/(12ρ))
    let (l, h, w, e, rho) = (0.2, 0.01f64, 0.05, 2.1e11, 7850.0);
    let beam = FreeFreeBeam::new(l, e * w * h.powi(3) / 12.0, rho * w * h).unwrap();
    for (n, lam) in [(1, 4.730040744862704f64), (2, 7.853204624095838)] {
        let expected = lam * lam / (l * l) * h * (e / (12.0 * rho)).sqrt();
        let got = beam.natural_frequency(Mode::Flexible(n)).unwrap();
        assert!((got - expected).abs() < 1e-14 * expected, "{got} vs {expected}");
        let b = beam.modal_damping(Mode::Flexible(n), 0.02).unwrap();
        assert!((b - 2.0 * 0.02 * expected * rho * w * h * l).abs() < 1e-13 * b);
        let k = beam.modal_stiffness(Mode::Flexible(n)).unwrap();
        assert!((k - rho * w * h * l * expected * expected).abs() < 1e-13 * k);
    }
}

#[test]
fn bad_mode_queries_are_errors() {
    let beam = FreeFreeBeam::new(1.0, 1.0, 1.0).unwrap();
    assert_eq!(FlexibleMode::new(0, 1.0).unwrap_err(), BeamError::ModeNumber { mode: 0 });
    assert!(matches!(FlexibleMode::new(1, -1.0), Err(BeamError::InvalidParameter { name: "length", .. })));
    let m = beam.flexible_mode(3).unwrap();
    for x in [-1e-9, 1.0 + 1e-9, f64::NAN, f64::INFINITY] {
        assert!(matches!(m.values(x), Err(BeamError::PositionOutsideBeam { .. })));
        assert!(beam.mode_values(Mode::Translation, x).is_err());
    }
    assert!(beam.modal_mass(Mode::Flexible(0)).is_err());
    assert!(beam.natural_frequency(Mode::Flexible(0)).is_err());
    for ratio in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(beam.modal_damping(Mode::Flexible(1), ratio), Err(BeamError::InvalidDampingRatio { .. })));
    }
}
