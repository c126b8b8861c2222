//! The Radau IIA (s = 3, order 5) tableau as RADAU5 uses it: the collocation nodes, the error estimate's
//! coefficients, the transformation T that diagonalises A⁻¹ and its inverse, and A⁻¹'s eigenvalues. Shared by
//! the stepper ([`super::radau5`]) and the dense output ([`super::dense_output`]), which therefore do not
//! import each other.
//!
//! Reference: Hairer & Wanner, *Solving Ordinary Differential Equations II*, §IV.8 and the RADAU5 Fortran code.

// (T and T^-1 are kept with RADAU5's 20 digits, hence the allow on each constant below.)
pub(crate) const SQ6: f64 = 2.449_489_742_783_178;
/// First collocation node $c_1 = (4 - \sqrt 6)/10$.
pub(crate) const C1: f64 = (4.0 - SQ6) / 10.0;
/// Second collocation node $c_2 = (4 + \sqrt 6)/10$.
pub(crate) const C2: f64 = (4.0 + SQ6) / 10.0;
pub(crate) const C1M1: f64 = C1 - 1.0;
pub(crate) const C2M1: f64 = C2 - 1.0;
pub(crate) const C1MC2: f64 = C1 - C2;
pub(crate) const DD1: f64 = -(13.0 + 7.0 * SQ6) / 3.0;
pub(crate) const DD2: f64 = (-13.0 + 7.0 * SQ6) / 3.0;
pub(crate) const DD3: f64 = -1.0 / 3.0;
// T (eigenvectors of A^{-1}, T32 = 1, T33 = 0) and T^{-1}
#[allow(clippy::excessive_precision)]
pub(crate) const T11: f64 = 9.123_239_487_089_294_279e-2;
#[allow(clippy::excessive_precision)]
pub(crate) const T12: f64 = -0.141_255_295_020_954_208_43;
#[allow(clippy::excessive_precision)]
pub(crate) const T13: f64 = -3.002_919_410_514_742_449_2e-2;
#[allow(clippy::excessive_precision)]
pub(crate) const T21: f64 = 0.241_717_932_707_107_018_96;
#[allow(clippy::excessive_precision)]
pub(crate) const T22: f64 = 0.204_129_352_293_799_931_99;
#[allow(clippy::excessive_precision)]
pub(crate) const T23: f64 = 0.382_942_112_757_261_937_79;
#[allow(clippy::excessive_precision)]
pub(crate) const T31: f64 = 0.966_048_182_615_092_936_19;
#[allow(clippy::excessive_precision)]
pub(crate) const TI11: f64 = 4.325_579_890_063_155_351;
#[allow(clippy::excessive_precision)]
pub(crate) const TI12: f64 = 0.339_199_251_815_809_869_54;
#[allow(clippy::excessive_precision)]
pub(crate) const TI13: f64 = 0.541_770_539_935_874_871_19;
#[allow(clippy::excessive_precision)]
pub(crate) const TI21: f64 = -4.178_718_591_551_904_727_3;
#[allow(clippy::excessive_precision)]
pub(crate) const TI22: f64 = -0.327_682_820_761_062_387_08;
#[allow(clippy::excessive_precision)]
pub(crate) const TI23: f64 = 0.476_623_554_500_550_451_96;
#[allow(clippy::excessive_precision)]
pub(crate) const TI31: f64 = -0.502_872_634_945_786_875_95;
#[allow(clippy::excessive_precision)]
pub(crate) const TI32: f64 = 2.571_926_949_855_605_429_2;
#[allow(clippy::excessive_precision)]
pub(crate) const TI33: f64 = -0.596_039_204_828_224_924_97;

/// Eigenvalues of $A^{-1}$: $\hat\gamma$ (real) and $\hat\alpha \pm i\hat\beta$.
pub(crate) fn eigen_a_inv() -> (f64, f64, f64) {
    let c81 = 81f64.cbrt();
    let c9 = 9f64.cbrt();
    let u1 = (6.0 + c81 - c9) / 30.0;
    let alph = (12.0 - c81 + c9) / 60.0;
    let beta = (c81 + c9) * 3f64.sqrt() / 60.0;
    let cno = alph * alph + beta * beta;
    (1.0 / u1, alph / cno, beta / cno)
}
