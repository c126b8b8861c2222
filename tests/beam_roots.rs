//! Roots β_n·L of cosh βL · cos βL = 1 against published and mpmath (40-digit) values.

mod beam_support;

use beam_support::{reference_offsets, reference_roots};
use std::f64::consts::FRAC_PI_2;
use torvib::coupling::hydraulic::beam::{BeamError, FrequencyRoot, MAX_MODE_NUMBER, root_kl, roots_kl};

/// The values quoted in DESIGN.md (Blevins Table 8-1 to 15 digits).
#[test]
#[allow(clippy::excessive_precision)] // digits exactly as quoted in DESIGN.md
fn published_first_five_roots() {
    let published = [4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464, 17.278759657399481];
    let computed = roots_kl(5).unwrap();
    for (n, (c, p)) in computed.iter().zip(published).enumerate() {
        let rel = ((c - p) / p).abs();
        println!("mode {}: {c:.17} rel err {rel:.1e}", n + 1);
        assert!(rel <= 1e-15, "mode {}: {c} vs {p}", n + 1);
    }
}

/// All mpmath roots n = 1..1000, 2000, 5000, 10000 (raw equation at adaptive precision), to
/// one ulp (the brief asks for 1e-12; in fact every one is the correctly rounded double).
#[test]
fn mpmath_roots_to_one_ulp() {
    let refs = reference_roots();
    assert!(refs.len() >= 1003);
    let mut worst = (0.0f64, 0);
    let mut exact = 0;
    for &(n, r) in &refs {
        let got = root_kl(n).unwrap();
        exact += usize::from(got == r);
        let rel = ((got - r) / r).abs();
        if rel > worst.0 {
            worst = (rel, n);
        }
    }
    println!(
        "max relative error over {} roots: {:.2e} (mode {}); {exact} equal the rounded reference",
        refs.len(),
        worst.0,
        worst.1
    );
    assert!(worst.0 <= f64::EPSILON, "{worst:?}");
}

/// The offset ε_n from the asymptote, which the stable mode shapes need, against mpmath: the
/// part of λ_n that a 40-digit λ_n cannot show beyond mode ~20.
#[test]
fn offsets_from_asymptote_match_mpmath() {
    let mut worst = 0.0f64;
    for (n, eps) in reference_offsets() {
        let got = FrequencyRoot::new(n).unwrap().offset;
        // below 1e-300 the offset underflows f64 (then λ_n is the asymptote to the last bit)
        let err = (got - eps).abs();
        let rel = if eps.abs() > 1e-300 { err / eps.abs() } else { 0.0 };
        assert!(err <= 1e-14 * eps.abs() + 1e-300, "mode {n}: {got:e} vs {eps:e}");
        worst = worst.max(rel);
    }
    println!("max relative error of the offsets: {worst:.2e}");
}

/// Every root up to mode 100 000 is found, lies in its bracket, and follows the asymptotic law
/// ε_n = (−1)ⁿ⁺¹·2e^{−a_n}(1 + O(e^{−a_n})), which follows from sin ε = ∓ sech(a_n + ε).
/// (The test evaluates e^{−a_n} at the rounded a_n, hence the a_n·ε_mach allowance.)
#[test]
fn asymptotic_law_up_to_mode_100000() {
    let mut previous = 0.0;
    for n in 1..=100_000usize {
        let r = FrequencyRoot::new(n).unwrap();
        let a = (2 * n + 1) as f64 * FRAC_PI_2;
        assert_eq!(r.asymptote, a);
        assert!(r.kl() > previous);
        previous = r.kl();
        let leading = if n % 2 == 1 { 2.0 } else { -2.0 } * (-a).exp();
        if leading.abs() > 1e-290 {
            let dev = (r.offset / leading - 1.0).abs();
            assert!(dev <= 2.5 * (-a).exp() + 1e-15 + a * f64::EPSILON, "mode {n}: {dev:e}");
        } else {
            assert!(r.offset.abs() <= 1e-290, "mode {n}: {:e}", r.offset);
        }
    }
}

/// cos λ_n and sin λ_n from the offset satisfy the frequency equation cos λ cosh λ = 1 and
/// cos² + sin² = 1 (the raw form stays finite up to mode ~200; cosh of the rounded λ_n carries
/// a relative error up to λ_n·ε_mach/2, hence the allowance).
#[test]
fn frequency_equation_holds() {
    for n in 1..=200usize {
        let r = FrequencyRoot::new(n).unwrap();
        let residual = r.cos_kl() * r.kl().cosh() - 1.0;
        assert!(residual.abs() <= 1e-15 + r.kl() * f64::EPSILON, "mode {n}: {residual:e}");
        assert!((r.cos_kl().powi(2) + r.sin_kl().powi(2) - 1.0).abs() <= 4e-16);
        // cos of the rounded λ differs from the exact cos λ by at most λ·ulp
        assert!((r.kl().cos() - r.cos_kl()).abs() <= 2.0 * r.kl() * f64::EPSILON);
    }
}

#[test]
fn mode_zero_and_absurd_modes_are_errors() {
    assert_eq!(root_kl(0), Err(BeamError::ModeNumber { mode: 0 }));
    assert!(roots_kl(0).unwrap().is_empty());
    assert!(root_kl(MAX_MODE_NUMBER).is_ok());
    for mode in [MAX_MODE_NUMBER + 1, usize::MAX] {
        assert_eq!(root_kl(mode), Err(BeamError::ModeTooHigh { mode, max: MAX_MODE_NUMBER }));
    }
}
