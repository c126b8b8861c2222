//! The `torvib beam` result: JSON contract, physics of its numbers, table, bad input.

use torvib::coupling::hydraulic::beam::{BeamError, BeamReport, MAX_MODES, RectangularBeam};

/// The thesis' spring (Tables A.3–A.4, calibrated height 26.3 mm of its §4.2).
fn thesis_spring() -> RectangularBeam {
    RectangularBeam { length: 0.372, height: 0.0263, width: 0.10, youngs_modulus: 200e9, density: 7850.0 }
}

#[test]
#[allow(clippy::excessive_precision)] // digits exactly as quoted in DESIGN.md
fn json_has_the_contract_fields_with_the_right_physics() {
    let input = thesis_spring();
    let n = 5;
    let report = BeamReport::new(&input, n).unwrap();
    let json: serde_json::Value = serde_json::to_value(&report).unwrap();
    for key in ["roots_kl", "natural_frequencies_rad_s", "end_flexibility", "residual_end_flexibility"] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    let roots: Vec<f64> = serde_json::from_value(json["roots_kl"].clone()).unwrap();
    let published = [4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464, 17.278759657399481];
    assert_eq!(roots.len(), n);
    for (r, p) in roots.iter().zip(published) {
        assert!((r - p).abs() <= 1e-15 * p);
    }
    // ω_n = λ²/L² · H·√(E/(12ρ)) for a rectangle (EI/ρA = E H²/(12ρ))
    let (l, h, w, e, rho) = (input.length, input.height, input.width, input.youngs_modulus, input.density);
    let omegas: Vec<f64> = serde_json::from_value(json["natural_frequencies_rad_s"].clone()).unwrap();
    for (om, lam) in omegas.iter().zip(published) {
        let exact = lam * lam / (l * l) * h * (e / (12.0 * rho)).sqrt();
        assert!((om - exact).abs() <= 1e-14 * exact, "{om} vs {exact}");
    }
    println!("thesis spring (h = 26.3 mm): omega_1 = {:.1} rad/s (thesis §4.2.1 quotes 6148)", omegas[0]);

    let g: [[f64; 4]; 4] = serde_json::from_value(json["end_flexibility"].clone()).unwrap();
    let ei = e * w * h.powi(3) / 12.0;
    // cantilever clamped at 0, tip force P = 1: loads (−1, −L, 1, 0); tip = w(L) − w(0) − L θ(0)
    let f = [-1.0, -l, 1.0, 0.0];
    let resp: Vec<f64> = (0..4).map(|i| (0..4).map(|j| g[i][j] * f[j]).sum()).collect();
    let tip = resp[2] - resp[0] - l * resp[1];
    assert!((tip - l.powi(3) / (3.0 * ei)).abs() < 1e-13 * tip);
    assert!((resp[3] - resp[1] - l * l / (2.0 * ei)).abs() < 1e-13 * resp[3].abs());

    // residual = G − Σ_{n≤N} φφᵀ/k_n with the textbook end values: Y(0) = 2, Y'(0) = −2σβ,
    // Y(L) = 2p, Y'(L) = 2pσβ (p = (−1)ⁿ⁺¹), k_n = EI λ⁴/L³
    let r: [[f64; 4]; 4] = serde_json::from_value(json["residual_end_flexibility"].clone()).unwrap();
    let mut expect = g;
    for (k, lam) in roots.iter().enumerate() {
        let p = if k % 2 == 0 { 1.0 } else { -1.0 };
        let sigma = (lam.cosh() - lam.cos()) / (lam.sinh() - lam.sin());
        let beta = lam / l;
        let phi = [2.0, -2.0 * sigma * beta, 2.0 * p, 2.0 * p * sigma * beta];
        let kn = ei * lam.powi(4) / l.powi(3);
        for i in 0..4 {
            for j in 0..4 {
                expect[i][j] -= phi[i] * phi[j] / kn;
            }
        }
    }
    for i in 0..4 {
        for j in 0..4 {
            let scale = (g[i][i] * g[j][j]).sqrt();
            assert!((r[i][j] - expect[i][j]).abs() < 1e-13 * scale, "({i},{j})");
        }
    }
    // round trip
    let back: BeamReport = serde_json::from_value(json).unwrap();
    assert_eq!(back, report);
}

#[test]
fn table_lists_modes_and_matrices() {
    let report = BeamReport::new(&thesis_spring(), 3).unwrap();
    let table = report.to_table();
    println!("{table}");
    assert!(table.contains("beta_n L"));
    assert!(table.contains("4.730040744862704"));
    assert!(table.contains("10.995607838001671"));
    assert!(!table.contains("14.13716549"));
    assert_eq!(table.matches("theta(L)").count(), 2 + 2); // two headers + two row labels
    assert_eq!(format!("{report}"), table);
}

#[test]
fn zero_modes_leaves_everything_residual() {
    let report = BeamReport::new(&thesis_spring(), 0).unwrap();
    assert!(report.roots_kl.is_empty() && report.natural_frequencies_rad_s.is_empty());
    assert_eq!(report.end_flexibility, report.residual_end_flexibility);
}

#[test]
fn bad_input_is_an_error_naming_the_parameter() {
    let names = ["length", "height", "width", "youngs_modulus", "density"];
    for (k, name) in names.iter().enumerate() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut input = thesis_spring();
            let field = match k {
                0 => &mut input.length,
                1 => &mut input.height,
                2 => &mut input.width,
                3 => &mut input.youngs_modulus,
                _ => &mut input.density,
            };
            *field = bad;
            let err = BeamReport::new(&input, 4).unwrap_err();
            match &err {
                BeamError::InvalidParameter { name: got, value } => {
                    assert_eq!(got, name);
                    assert!(value.to_bits() == bad.to_bits(), "{value} vs {bad}");
                }
                other => panic!("{other:?}"),
            }
            assert!(err.to_string().contains(name), "{err}");
        }
    }
    // each input fine but EI overflows
    let mut huge = thesis_spring();
    huge.youngs_modulus = 1e300;
    huge.height = 1e5;
    assert!(matches!(BeamReport::new(&huge, 1), Err(BeamError::InvalidParameter { .. })));
    assert_eq!(
        BeamReport::new(&thesis_spring(), MAX_MODES + 1).unwrap_err(),
        BeamError::TooManyModes { requested: MAX_MODES + 1, max: MAX_MODES }
    );
}
