//! Free-free mode shapes in a numerically stable form, and the rigid-body modes.
//!
//! # The textbook form and why it fails
//!
//! Blevins' free-free mode (thesis eq 3.20 up to a factor −1/σ) is
//!
//! ```text
//! Y_n(x) = cosh βx + cos βx − σ_n (sinh βx + sin βx),   σ_n = (cosh λ − cos λ)/(sinh λ − sin λ),
//! ```
//!
//! with λ = β_n L. Near x = L the two hyperbolic terms are ~e^λ/2 each and cancel to O(1):
//! about log10(e^λ/2) digits are lost, i.e. all of them beyond mode ~10.
//!
//! # The stable form used here
//!
//! Write u = βx and e = e^{−λ}. Then cosh u − σ sinh u = e^{−u} + (1 − σ) sinh u, and
//! (1 − σ) = 2 D e with D = (cos λ − sin λ − e)/(1 − e² − 2e sin λ), so exactly
//!
//! ```text
//! Y    =  cos u − σ sin u + P e^{−u} + D e^{−(λ−u)}
//! Y'/β = −sin u − σ cos u − P e^{−u} + D e^{−(λ−u)}
//! Y''/β² = −cos u + σ sin u + P e^{−u} + D e^{−(λ−u)}
//! Y'''/β³ =  sin u + σ cos u − P e^{−u} + D e^{−(λ−u)}
//! ```
//!
//! with P = (1 + σ)/2 and σ = (1 + e² − 2e cos λ)/(1 − e² − 2e sin λ). Every term is O(1): no
//! cancellation at any λ. cos λ and sin λ come exactly from the root's offset
//! ([`FrequencyRoot::cos_kl`]). The free ends are satisfied identically
//! (Y''(0) = −1 + P + De = 0, Y'''(0) = σ − P + De = 0 because 2De = 1 − σ). For x > L/2 the
//! mode is evaluated at L − x and reflected, Y_n(L − x) = (−1)ⁿ⁺¹ Y_n(x), so both ends are
//! equally accurate.
//!
//! # Normalisation and sign
//!
//! ∫₀ᴸ Y_n² dx = L (Blevins' normalisation), so the modal mass is ρA·L for every flexible mode.
//! Sign: Y_n(0) = +2; then Y_n(L) = 2(−1)ⁿ⁺¹ and Y_n'(0) = −2σ_n β_n.
//!
//! # References
//!
//! * Blevins R.D., *Formulas for Natural Frequency and Mode Shape*, Table 8-1, free-free beam.
//! * Thesis eqs 3.14–3.22 (general solution, free boundary conditions, mode and rigid modes).

use super::error::BeamError;
use super::roots::FrequencyRoot;

/// A mode of the free-free beam: one of the two rigid-body modes or flexible mode n ≥ 1.
///
/// The rigid-body shapes are those of thesis eqs 3.21–3.22: translation Y = 1 [1] and rotation
/// about the centre Y = x − L/2 \[m\] (its amplitude is then a rotation \[rad\]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    /// Rigid translation, Y = 1.
    Translation,
    /// Rigid rotation about the beam centre, Y = x − L/2.
    Rotation,
    /// Flexible mode n ≥ 1 (n = 1 is the lowest, λ₁ = 4.7300…).
    Flexible(usize),
}

impl Mode {
    /// The two rigid-body modes followed by flexible modes 1 ..= `flexible`, the row order of the
    /// thesis' transformer matrix r₁ (eqs 3.41, 4.1).
    pub fn with_rigid(flexible: usize) -> Vec<Mode> {
        let mut modes = vec![Mode::Translation, Mode::Rotation];
        modes.extend((1..=flexible).map(Mode::Flexible));
        modes
    }
}

/// Values of a mode shape and its first three derivatives at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeValues {
    /// Deflection shape Y (Blevins normalisation; \[m\] for the rotation mode) [1].
    pub shape: f64,
    /// Slope dY/dx [1/m].
    pub slope: f64,
    /// Curvature d²Y/dx² (bending moment / EI per unit modal amplitude) [1/m²].
    pub curvature: f64,
    /// Third derivative d³Y/dx³ (shear force / EI per unit modal amplitude) [1/m³].
    pub third: f64,
}

/// Flexible mode n of a free-free beam of length L, ready to evaluate anywhere on [0, L].
///
/// # Examples
///
/// ```
/// use torvib::coupling::hydraulic::beam::FlexibleMode;
/// let m = FlexibleMode::new(100, 2.0).unwrap(); // mode 100 of a 2 m beam
/// let end = m.values(2.0).unwrap();
/// assert!((end.shape - (-2.0)).abs() < 1e-12); // Y_n(L) = 2(−1)^(n+1)
/// assert!(end.curvature.abs() * 2.0f64.powi(2) < 1e-9 * m.kl().powi(2)); // free end
/// ```
///
/// # References
///
/// * Blevins, *Formulas for Natural Frequency and Mode Shape*, Table 8-1.
/// * Thesis eq 3.20 (same mode, scaled by −1/σ_n there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexibleMode {
    root: FrequencyRoot,
    length: f64,
    sigma: f64,
    p: f64,
    d: f64,
}

impl FlexibleMode {
    /// Prepares flexible mode `mode` (n ≥ 1) of a beam of length `length` \[m\].
    ///
    /// # Output
    ///
    /// Errors: [`BeamError::InvalidParameter`] for a non-positive or non-finite length,
    /// [`BeamError::ModeNumber`] for n = 0.
    pub fn new(mode: usize, length: f64) -> Result<Self, BeamError> {
        super::check_positive("length", length)?;
        Ok(Self::from_root(FrequencyRoot::new(mode)?, length))
    }

    /// Builds the mode from an already computed root (length already validated).
    pub(crate) fn from_root(root: FrequencyRoot, length: f64) -> Self {
        let e = (-root.kl()).exp();
        let (c, s) = (root.cos_kl(), root.sin_kl());
        let den = 1.0 - e * e - 2.0 * e * s; // (sinh λ − sin λ)·2e^{−λ}
        let sigma = (1.0 + e * e - 2.0 * e * c) / den;
        let d = (c - s - e) / den;
        Self { root, length, sigma, p: 0.5 * (1.0 + sigma), d }
    }

    /// Mode number n ≥ 1.
    pub fn mode(&self) -> usize {
        self.root.mode
    }

    /// The root λ_n = β_n·L [1].
    pub fn kl(&self) -> f64 {
        self.root.kl()
    }

    /// The root with its offset from the asymptote.
    pub fn root(&self) -> FrequencyRoot {
        self.root
    }

    /// Wavenumber β_n = λ_n / L [1/m].
    pub fn wavenumber(&self) -> f64 {
        self.root.kl() / self.length
    }

    /// Blevins' σ_n = (cosh λ − cos λ)/(sinh λ − sin λ), → 1 exponentially [1].
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Beam length L \[m\].
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Shape, slope, curvature and third derivative at `x` (0 ≤ x ≤ L) \[m\].
    ///
    /// # Output
    ///
    /// [`ModeValues`] in [1], [1/m], [1/m²], [1/m³]; accurate to ~1e-13 (relative to the
    /// amplitudes 2, 2β, 2β², 2β³) up to mode 1000, the phase error λ·1e-16 growing slowly beyond.
    /// Error [`BeamError::PositionOutsideBeam`] for x outside [0, L] or NaN.
    pub fn values(&self, x: f64) -> Result<ModeValues, BeamError> {
        super::check_position(x, self.length)?;
        let [y0, y1, y2, y3] = self.unit_values(x);
        let l = self.length;
        Ok(ModeValues { shape: y0, slope: y1 / l, curvature: y2 / (l * l), third: y3 / (l * l * l) })
    }

    /// Deflection shape Y_n(x) [1].
    pub fn shape(&self, x: f64) -> Result<f64, BeamError> {
        Ok(self.values(x)?.shape)
    }

    /// Slope dY_n/dx [1/m].
    pub fn slope(&self, x: f64) -> Result<f64, BeamError> {
        Ok(self.values(x)?.slope)
    }

    /// Y and its first three derivatives with respect to s = x/L, at 0 ≤ x ≤ L (unchecked).
    ///
    /// Beyond the centre it evaluates at s' = (L − x)/L — exact subtraction there — and reflects
    /// with the parity, so both ends keep full precision.
    pub(crate) fn unit_values(&self, x: f64) -> [f64; 4] {
        let l = self.length;
        if x > 0.5 * l {
            let v = self.values_near_origin((l - x) / l);
            let p = self.root.parity();
            [p * v[0], -p * v[1], p * v[2], -p * v[3]]
        } else {
            self.values_near_origin(x / l)
        }
    }

    /// The stable form at s ∈ [0, 1/2], derivatives with respect to s.
    fn values_near_origin(&self, s: f64) -> [f64; 4] {
        let lam = self.root.kl();
        let u = lam * s;
        let (sn, cs) = u.sin_cos();
        let a = self.p * (-u).exp(); // decays from x = 0
        let b = self.d * (-(lam - u)).exp(); // decays from x = L
        let sg = self.sigma;
        [
            cs - sg * sn + a + b,
            lam * (-sn - sg * cs - a + b),
            lam * lam * (-cs + sg * sn + a + b),
            lam * lam * lam * (sn + sg * cs - a + b),
        ]
    }
}

impl super::FreeFreeBeam {
    /// Flexible mode `mode` (n ≥ 1) of this beam.
    pub fn flexible_mode(&self, mode: usize) -> Result<FlexibleMode, BeamError> {
        Ok(FlexibleMode::from_root(FrequencyRoot::new(mode)?, self.length()))
    }

    /// Shape, slope, curvature and third derivative of any mode at `x` \[m\].
    ///
    /// # Output
    ///
    /// For [`Mode::Translation`]: (1, 0, 0, 0); for [`Mode::Rotation`]: (x − L/2, 1, 0, 0);
    /// flexible modes as [`FlexibleMode::values`]. Errors for x outside [0, L] or n = 0.
    pub fn mode_values(&self, mode: Mode, x: f64) -> Result<ModeValues, BeamError> {
        super::check_position(x, self.length())?;
        match mode {
            Mode::Translation => Ok(ModeValues { shape: 1.0, slope: 0.0, curvature: 0.0, third: 0.0 }),
            Mode::Rotation => Ok(ModeValues { shape: x - 0.5 * self.length(), slope: 1.0, curvature: 0.0, third: 0.0 }),
            Mode::Flexible(n) => self.flexible_mode(n)?.values(x),
        }
    }
}
