//! Roots λ_n = β_n·L of the free-free frequency equation cosh λ · cos λ = 1 (thesis eq 3.19).
//!
//! Why not solve the equation as written: cosh λ reaches 1e14 by mode 10 and overflows near
//! mode 225, so the function value says nothing about closeness to the root. The roots sit
//! exponentially close to the asymptotes a_n = (2n+1)π/2, so we solve for the offset
//! ε = λ_n − a_n instead. With cos(a_n + ε) = −(−1)ⁿ sin ε the equation becomes
//!
//! ```text
//! sin ε = (−1)ⁿ⁺¹ sech(a_n + ε),        so ε = (−1)ⁿ⁺¹ sech(a_n) · z,  z = 1 + O(e^{−a_n}).
//! ```
//!
//! The scaled unknown z is solved by Brent's method from the `roots` crate on the bracket
//! [0.5, 1.5] (the scaled function is increasing and O(1) there for every n), so its absolute
//! tolerance 1e-15 is a relative tolerance on ε — ε itself runs down to 1e-290 and below.
//! Beyond a_n ≈ 668 (mode ~212), sech(a_n) < 1e-290 and ε = ±sech(a_n) is exact to the last
//! bit (the correction is e^{−a_n} relative), and for a_n > 745 it underflows to 0: λ_n is then
//! the asymptote to the last bit, which is the correct answer, not an accident. The offset gives
//! cos λ_n = −(−1)ⁿ sin ε and sin λ_n = (−1)ⁿ cos ε exactly, which the stable mode shapes use;
//! `cos(λ_n)` of a rounded λ_n would carry an absolute error of ~λ_n·1e-16, more than cos λ_n
//! itself beyond mode ~10.

use std::f64::consts::FRAC_PI_2;

use roots::{SimpleConvergency, find_root_brent};

use super::error::BeamError;

/// Highest flexible mode number accepted (2⁴⁰ ≈ 1.1e12): there λ_n·ε_mach ≈ 4e-4 rad of
/// phase, beyond which mode shapes in f64 mean little (and 2n + 1 must not overflow).
pub const MAX_MODE_NUMBER: usize = 1 << 40;

/// π/2 − `FRAC_PI_2` (the low part of π/2 in double-double).
const FRAC_PI_2_LO: f64 = 6.123_233_995_736_766e-17;

/// Tolerance on the scaled offset z = |ε|/sech(a_n) ≈ 1, in x and in the O(1) function value
/// (its rounding noise is ~3e-16).
const Z_TOLERANCE: f64 = 1e-15;

/// Below this sech(a_n) (a_n > 668) the offset is its leading term to the last bit.
const SMALLEST_SCALE: f64 = 1e-290;

/// One root λ_n = β_n·L of cosh λ · cos λ = 1, kept as asymptote plus offset.
///
/// # Examples
///
/// ```
/// use torvib::coupling::hydraulic::beam::FrequencyRoot;
/// let r = FrequencyRoot::new(1).unwrap();
/// assert!((r.kl() - 4.730040744862704).abs() < 1e-14);
/// assert!((r.kl().cosh() * r.cos_kl() - 1.0).abs() < 1e-13);
/// ```
///
/// # References
///
/// * Blevins R.D., *Formulas for Natural Frequency and Mode Shape*, Table 8-1 (free-free beam).
/// * Thesis eq 3.19 (frequency equation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyRoot {
    /// Flexible mode number n ≥ 1 (the rigid-body modes have λ = 0 and are not counted) [1].
    pub mode: usize,
    /// The asymptote a_n = (2n+1)π/2 [1].
    pub asymptote: f64,
    /// The offset ε = λ_n − a_n, of sign (−1)ⁿ⁺¹ and size ≈ 2e^{−a_n} [1].
    pub offset: f64,
}

impl FrequencyRoot {
    /// Finds root number `mode` (n ≥ 1) of cosh λ · cos λ = 1.
    ///
    /// # Input
    ///
    /// * `mode` — flexible mode number n ≥ 1.
    ///
    /// # Output
    ///
    /// The root, relative accuracy about 2e-16 in λ_n and 1e-15 in the offset ε.
    /// Errors: [`BeamError::ModeNumber`] for n = 0, [`BeamError::ModeTooHigh`] beyond
    /// [`MAX_MODE_NUMBER`]; [`BeamError::RootNotConverged`] if Brent's
    /// method fails (not observed for any n).
    pub fn new(mode: usize) -> Result<Self, BeamError> {
        if mode == 0 {
            return Err(BeamError::ModeNumber { mode });
        }
        if mode > MAX_MODE_NUMBER {
            return Err(BeamError::ModeTooHigh { mode, max: MAX_MODE_NUMBER });
        }
        let asymptote = asymptote_of(mode);
        // fl(a_n) is off by up to half an ulp, which e^{−a} would turn into a relative error of
        // a·1e-16 in ε (6e-14 at mode 200); correct to first order.
        let rounding = asymptote_rounding(mode, asymptote);
        let side = -minus_one_pow(mode); // sign of ε: (−1)ⁿ⁺¹
        // |ε| ≈ sech(a_n) (1 + O(sech)); d sech/da = −sech·tanh
        let scale = sech(asymptote) * (1.0 - asymptote.tanh() * rounding);
        if scale < SMALLEST_SCALE {
            // ε = ±sech(a)(1 + O(e^{−a})) with e^{−a} < 1e-290: the leading term is exact in f64.
            return Ok(Self { mode, asymptote, offset: side * scale });
        }
        // ε = side·scale·z with z = 1 + O(scale): an O(1) root, so absolute tolerances are right.
        let q = |z: f64| {
            let delta = side * scale * z;
            (scale * z).sin() / scale - sech_ratio(asymptote, delta)
        };
        let mut conv = SimpleConvergency { eps: Z_TOLERANCE, max_iter: 100 };
        let z = find_root_brent(0.5, 1.5, q, &mut conv)
            .map_err(|e| BeamError::RootNotConverged { mode, reason: e.to_string() })?;
        // roots 0.0.8's Brent may return its previous iterate on the x-test: verify.
        if q(z).abs() > 8.0 * Z_TOLERANCE {
            return Err(BeamError::RootNotConverged { mode, reason: format!("residual {:e} at z = {z}", q(z)) });
        }
        let offset = side * scale * z;
        Ok(Self { mode, asymptote, offset })
    }

    /// The root λ_n = β_n·L, a_n + ε with the rounding of a_n added back (so that λ_n is
    /// correctly rounded, not one ulp off) [1].
    pub fn kl(&self) -> f64 {
        self.asymptote + (asymptote_rounding(self.mode, self.asymptote) + self.offset)
    }

    /// cos λ_n = −(−1)ⁿ sin ε, exact to rounding even where cos of the rounded λ_n is not [1].
    pub fn cos_kl(&self) -> f64 {
        -self.parity_sign() * self.offset.sin()
    }

    /// sin λ_n = (−1)ⁿ cos ε [1].
    pub fn sin_kl(&self) -> f64 {
        self.parity_sign() * self.offset.cos()
    }

    /// Symmetry of the mode about the beam centre: +1 for odd n (symmetric), −1 for even n [1].
    pub fn parity(&self) -> f64 {
        -self.parity_sign()
    }

    /// (−1)ⁿ.
    fn parity_sign(&self) -> f64 {
        minus_one_pow(self.mode)
    }
}

/// β_n·L of flexible mode `mode` (n ≥ 1).
///
/// # Examples
///
/// ```
/// let kl = torvib::coupling::hydraulic::beam::root_kl(2).unwrap();
/// assert!((kl - 7.853204624095838).abs() < 1e-14);
/// ```
pub fn root_kl(mode: usize) -> Result<f64, BeamError> {
    Ok(FrequencyRoot::new(mode)?.kl())
}

/// β_n·L of the flexible modes n = 1 ..= `count` [1].
pub fn roots_kl(count: usize) -> Result<Vec<f64>, BeamError> {
    (1..=count).map(root_kl).collect()
}

/// fl((2n+1)·π/2) [1].
fn asymptote_of(mode: usize) -> f64 {
    (2 * mode + 1) as f64 * FRAC_PI_2
}

/// (2n+1)·π/2 − fl((2n+1)·π/2), from the exact product residual and the low part of π/2 [1].
fn asymptote_rounding(mode: usize, asymptote: f64) -> f64 {
    let k = (2 * mode + 1) as f64;
    k.mul_add(FRAC_PI_2, -asymptote) + k * FRAC_PI_2_LO
}

/// (−1)ⁿ.
fn minus_one_pow(n: usize) -> f64 {
    if n.is_multiple_of(2) { 1.0 } else { -1.0 }
}

/// sech x = 2e^{−x}/(1 + e^{−2x}) for x > 0, without overflow.
fn sech(x: f64) -> f64 {
    let e = (-x).exp();
    2.0 * e / (1.0 + e * e)
}

/// sech(a + δ)/sech(a) = e^{−δ}(1 + e^{−2a})/(1 + e^{−2(a+δ)}) for a > 0, |δ| small.
fn sech_ratio(a: f64, delta: f64) -> f64 {
    let e2 = (-2.0 * a).exp();
    (-delta).exp() * (1.0 + e2) / (1.0 + e2 * (-2.0 * delta).exp())
}
