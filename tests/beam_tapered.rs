//! Tapered spring (height linear h₁ → h₂): exact static elastic flexibility against the
//! uniform closed form, hand-derived tapered-cantilever integrals, reciprocity and the
//! inertia-relief orthogonality.

mod beam_support;

use beam_support::composite_rule;
use torvib::coupling::hydraulic::beam::{BeamError, Dof, TaperedBeam};

fn spring(h1: f64, h2: f64) -> TaperedBeam {
    TaperedBeam { length: 0.372, height_start: h1, height_end: h2, width: 0.1, youngs_modulus: 200e9, density: 7850.0 }
}

/// [`beam_support::clamped`] on the tapered beam, one load.
fn clamped(beam: &TaperedBeam, c: f64, load: (Dof, f64), outputs: &[Dof]) -> Vec<f64> {
    beam_support::clamped(|o, l| beam.flexibility(o, l).unwrap(), c, &[load], outputs)
}

/// ∫₀ᴸ (L − y)^p / h(y)³ dy for h = h₁ + k y, by the substitution h: with
/// L − y = (h₂ − h)/k, ∫ h⁻³ = (h₁⁻² − h₂⁻²)/2, ∫ h⁻² = h₁⁻¹ − h₂⁻¹, ∫ h⁻¹ = ln(h₂/h₁).
fn taper_integral(l: f64, h1: f64, h2: f64, p: i32) -> f64 {
    let k = (h2 - h1) / l;
    let i3 = (h1.powi(-2) - h2.powi(-2)) / 2.0;
    let i2 = 1.0 / h1 - 1.0 / h2;
    let i1 = (h2 / h1).ln();
    match p {
        0 => i3 / k,
        1 => (h2 * i3 - i2) / (k * k),
        _ => (h2 * h2 * i3 - 2.0 * h2 * i2 + i1) / k.powi(3),
    }
}

/// Cantilever clamped at the thick end x = 0 (and, mirrored, at x = L): tip force P gives
/// w = P∫(L − y)²/EI, θ = P∫(L − y)/EI; tip moment M gives w = M∫(L − y)/EI, θ = M∫1/EI.
#[test]
fn tapered_cantilever_against_hand_integrals() {
    let mut worst = 0.0f64;
    for (h1, h2) in [(0.046, 0.017), (0.04, 0.002), (0.01, 0.03)] {
        let beam = spring(h1, h2);
        let l = beam.length;
        let c = beam.youngs_modulus * beam.width / 12.0; // EI = c h³
        let tip = [Dof::deflection(l), Dof::slope(l)];
        let r = clamped(&beam, 0.0, (Dof::deflection(l), 1.0), &tip);
        let exact = [taper_integral(l, h1, h2, 2) / c, taper_integral(l, h1, h2, 1) / c];
        for k in 0..2 {
            worst = worst.max(((r[k] - exact[k]) / exact[k]).abs());
        }
        let r = clamped(&beam, 0.0, (Dof::slope(l), 1.0), &tip);
        let exact = [taper_integral(l, h1, h2, 1) / c, taper_integral(l, h1, h2, 0) / c];
        for k in 0..2 {
            worst = worst.max(((r[k] - exact[k]) / exact[k]).abs());
        }
        // clamped at x = L, force at 0: the mirror image (h₁ ↔ h₂), slope changes sign
        let r = clamped(&beam, l, (Dof::deflection(0.0), 1.0), &[Dof::deflection(0.0), Dof::slope(0.0)]);
        let exact = [taper_integral(l, h2, h1, 2) / c, -taper_integral(l, h2, h1, 1) / c];
        for k in 0..2 {
            worst = worst.max(((r[k] - exact[k]) / exact[k]).abs());
        }
        let mean = beam.mean_height_beam().unwrap();
        println!(
            "h {h1} -> {h2} m: cantilever tip stiffness tapered {:.4e} N/m, mean-height beam {:.4e} N/m",
            1.0 / (taper_integral(l, h1, h2, 2) / c),
            3.0 * mean.bending_stiffness() / l.powi(3)
        );
    }
    println!("tapered cantilevers: max relative error {worst:.1e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// h₁ = h₂: the integration reproduces the uniform closed form.
#[test]
fn uniform_limit_equals_closed_form() {
    let beam = spring(0.0263, 0.0263);
    let l = beam.length;
    let dofs = Dof::pairs(&[0.0, 0.2 * l, 0.5 * l, 0.83 * l, l]);
    let gt = beam.flexibility(&dofs, &dofs).unwrap();
    let gu = beam.mean_height_beam().unwrap().flexibility(&dofs, &dofs).unwrap();
    let mut worst = 0.0f64;
    for i in 0..dofs.len() {
        for j in 0..dofs.len() {
            let scale = (gu[(i, i)] * gu[(j, j)]).sqrt();
            worst = worst.max((gt[(i, j)] - gu[(i, j)]).abs() / scale);
        }
    }
    println!("uniform limit: max deviation from the closed form {worst:.1e}");
    assert!(worst < 1e-13);
}

/// Maxwell–Betti G = Gᵀ and no rigid-body content: ∫μ w dx = 0, ∫μ (x − x_c) w dx = 0.
#[test]
fn reciprocity_and_mass_orthogonality() {
    let beam = spring(0.046, 0.017);
    let l = beam.length;
    let dofs = Dof::pairs(&[0.0, 0.31 * l, 0.64 * l, l]);
    let g = beam.flexibility(&dofs, &dofs).unwrap();
    let mut worst_sym = 0.0f64;
    for i in 0..dofs.len() {
        for j in 0..dofs.len() {
            let scale = (g[(i, i)] * g[(j, j)]).sqrt();
            worst_sym = worst_sym.max((g[(i, j)] - g[(j, i)]).abs() / scale);
        }
    }
    let xc = beam.centre_of_mass();
    let mut worst_rigid = 0.0f64;
    for load in &dofs {
        let xi = load.position;
        let mut pts = composite_rule(0.0, xi, 4, 12);
        pts.extend(composite_rule(xi, l, 4, 12));
        let outs: Vec<Dof> = pts.iter().map(|&(x, _)| Dof::deflection(x)).collect();
        let w = beam.flexibility(&outs, &[*load]).unwrap();
        let (mut m0, mut m1, mut scale) = (0.0, 0.0, 0.0);
        for (k, &(x, wt)) in pts.iter().enumerate() {
            let mu = beam.mass_per_length(x);
            m0 += wt * mu * w[(k, 0)];
            m1 += wt * mu * (x - xc) * w[(k, 0)];
            scale += wt * mu * w[(k, 0)].abs();
        }
        worst_rigid = worst_rigid.max(m0.abs() / scale).max(m1.abs() / (scale * l));
    }
    println!("tapered: reciprocity {worst_sym:.1e}, rigid-body content {worst_rigid:.1e}");
    assert!(worst_sym < 1e-13 && worst_rigid < 1e-12);
    // mass properties by quadrature
    let pts = composite_rule(0.0, l, 2, 8);
    let m: f64 = pts.iter().map(|&(x, w)| w * beam.mass_per_length(x)).sum();
    let s: f64 = pts.iter().map(|&(x, w)| w * beam.mass_per_length(x) * x).sum();
    assert!((beam.mass() - m).abs() < 1e-14 * m);
    assert!((beam.centre_of_mass() - s / m).abs() < 1e-14 * l);
}

#[test]
fn bad_tapered_input_is_an_error() {
    let ok = [Dof::deflection(0.0)];
    for (name, set) in [
        ("height_end", (|b: &mut TaperedBeam| b.height_end = 0.0) as fn(&mut TaperedBeam)),
        ("height_start", |b| b.height_start = f64::NAN),
        ("length", |b| b.length = -1.0),
        ("width", |b| b.width = f64::INFINITY),
        ("youngs_modulus", |b| b.youngs_modulus = 0.0),
        ("density", |b| b.density = -7850.0),
    ] {
        let mut b = spring(0.046, 0.017);
        set(&mut b);
        match b.flexibility(&ok, &ok) {
            Err(BeamError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    assert!(matches!(
        spring(0.046, 0.017).flexibility(&[Dof::slope(0.5)], &ok),
        Err(BeamError::PositionOutsideBeam { .. })
    ));
}
