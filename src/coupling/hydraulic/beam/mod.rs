//! Euler–Bernoulli free-free beam: exact modes, modal parameters and the exact elastic
//! (residual) flexibility — the radial leaf springs of a Geislinger coupling (thesis §3.2).
//!
//! # What is here
//!
//! * [`FrequencyRoot`], [`root_kl`], [`roots_kl`]: roots β_n·L of cosh βL · cos βL = 1 for any n
//!   (mode 10⁵ as accurate as mode 1).
//! * [`FlexibleMode`], [`Mode`], [`ModeValues`]: mode shapes, slopes, curvature and shear in a
//!   cancellation-free form, normalised to ∫₀ᴸ Y² dx = L, sign Y_n(0) = +2.
//! * [`FreeFreeBeam`]: natural frequencies, modal masses, stiffnesses and damping, plus
//!   [`FreeFreeBeam::flexibility`] (exact closed form), [`FreeFreeBeam::residual_flexibility`],
//!   [`FreeFreeBeam::mode_matrix`] (r₁ of thesis eq 3.41) and [`FreeFreeBeam::modal_model`].
//! * [`BeamReport`]: the `torvib beam` command's result (JSON + table).
//! * [`TaperedBeam`]: linearly tapered spring, exact static elastic flexibility (thesis §6.2).
//!
//! # Conventions
//!
//! * x ∈ [0, L] along the beam; w(x) the transverse deflection \[m\]; θ = dw/dx the slope \[rad\].
//! * Work conjugacy: a force F at ξ does work F·w(ξ); a moment M at ξ does work M·θ(ξ), so a
//!   positive M turns the beam towards positive θ. Force and deflection point the same way.
//! * Matrices are indexed [output, load]; an output [`Dof`] of kind `Deflection`/`Slope`
//!   pairs with a load of kind force/moment at the same kind of index.
//! * SI throughout.
//!
//! # Examples
//!
//! ```
//! use torvib::coupling::hydraulic::beam::{Dof, FreeFreeBeam};
//! // steel strip 0.2 m long, EI = 2.1e11·0.05·0.01³/12, ρA = 7850·0.05·0.01
//! let beam = FreeFreeBeam::new(0.2, 2.1e11 * 0.05 * 1e-6 / 12.0, 7850.0 * 5e-4).unwrap();
//! let ends = Dof::end_dofs(beam.length());
//! let g = beam.flexibility(&ends, &ends).unwrap(); // 4×4 [m/N, rad/N; m/(N·m), rad/(N·m)]
//! // cantilever clamped at x = 0, tip force P: loads (−P, −P·L, P, 0) are in equilibrium
//! let (p, l) = (1.0, beam.length());
//! let f = [-p, -p * l, p, 0.0];
//! let w = |i: usize| (0..4).map(|j| g[(i, j)] * f[j]).sum::<f64>();
//! let tip = w(2) - w(0) - l * w(1); // remove the rigid motion that clamps x = 0
//! let exact = p * l.powi(3) / (3.0 * beam.bending_stiffness());
//! assert!((tip - exact).abs() < 1e-12 * exact);
//! ```
//!
//! The coupling model's spring: a finite-mode model at evenly spaced points, and the command's
//! report.
//!
//! ```
//! use torvib::coupling::hydraulic::beam::{BeamReport, Dof, RectangularBeam};
//! let input = RectangularBeam { length: 0.372, height: 0.0263, width: 0.10,
//!                               youngs_modulus: 200e9, density: 7850.0 };
//! let beam = input.beam().unwrap();
//! let dofs = Dof::evenly_spaced_pairs(beam.length(), 6); // [w(x1), θ(x1), …, w(x6), θ(x6)]
//! let model = beam.modal_model(2, 0.01, &dofs).unwrap(); // rigid + 2 flexible modes
//! assert_eq!(model.mode_matrix.nrows(), 4); // r₁: 4 modes × 12 dofs
//! assert_eq!(model.residual_flexibility.ncols(), 12);
//! let report = BeamReport::new(&input, BeamReport::DEFAULT_MODES).unwrap();
//! let json = serde_json::to_string_pretty(&report).unwrap(); // `torvib beam --json`
//! assert!(json.contains("\"end_flexibility\""));
//! let table = report.to_table(); // `torvib beam`
//! assert!(table.contains("beta_n L"));
//! ```
//!
//! # References
//!
//! * Blevins R.D., *Formulas for Natural Frequency and Mode Shape*, Van Nostrand Reinhold, 1979,
//!   Table 8-1.
//! * Karnopp D.C., Margolis D.L., Rosenberg R.C., *System Dynamics: Modeling, Simulation, and
//!   Control of Mechatronic Systems*, 5th ed., Wiley 2012, ch. 10 (modal bond graphs, residual
//!   compliance).
//! * The source thesis (`shared/reference`), §3.2, eqs 3.8–3.53.

// Unit tags such as `[m]` or `[kg]` (DESIGN.md convention) read as intra-doc links to rustdoc.
#![allow(rustdoc::broken_intra_doc_links)]

mod error;
mod flexibility;
mod modal;
mod modes;
mod report;
mod roots;
mod tapered;

pub use error::BeamError;
pub use flexibility::{Dof, DofKind};
pub use modal::{MAX_MODES, ModalModel};
pub use modes::{FlexibleMode, Mode, ModeValues};
pub use report::{BeamReport, RectangularBeam};
pub use roots::{FrequencyRoot, MAX_MODE_NUMBER, root_kl, roots_kl};
pub use tapered::TaperedBeam;

/// A uniform Euler–Bernoulli beam with both ends free.
///
/// # Examples
///
/// ```
/// use torvib::coupling::hydraulic::beam::{FreeFreeBeam, Mode};
/// let beam = FreeFreeBeam::new(1.0, 1.0, 1.0).unwrap(); // L, EI, ρA all 1
/// let w1 = beam.natural_frequency(Mode::Flexible(1)).unwrap();
/// assert!((w1 - 4.730040744862704f64.powi(2)).abs() < 1e-12);
/// assert_eq!(beam.modal_mass(Mode::Flexible(7)).unwrap(), 1.0); // ρA·L
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FreeFreeBeam {
    length: f64,
    bending_stiffness: f64,
    mass_per_length: f64,
}

impl FreeFreeBeam {
    /// A free-free beam from its length L \[m\], bending stiffness EI [N·m²] and mass per
    /// length ρA [kg/m].
    ///
    /// # Output
    ///
    /// [`BeamError::InvalidParameter`] naming the first parameter that is not positive and
    /// finite.
    pub fn new(length: f64, bending_stiffness: f64, mass_per_length: f64) -> Result<Self, BeamError> {
        check_positive("length", length)?;
        check_positive("bending_stiffness", bending_stiffness)?;
        check_positive("mass_per_length", mass_per_length)?;
        Ok(Self { length, bending_stiffness, mass_per_length })
    }

    /// Length L \[m\].
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Bending stiffness EI [N·m²].
    pub fn bending_stiffness(&self) -> f64 {
        self.bending_stiffness
    }

    /// Mass per unit length ρA [kg/m].
    pub fn mass_per_length(&self) -> f64 {
        self.mass_per_length
    }

    /// Total mass ρA·L, the modal mass of the translation mode \[kg\].
    pub fn mass(&self) -> f64 {
        self.mass_per_length * self.length
    }

    /// Rotary inertia about the centre ρA·L³/12, the modal mass of the rotation mode (no
    /// section rotary inertia: Euler–Bernoulli) [kg·m²].
    pub fn rotary_inertia(&self) -> f64 {
        self.mass() * self.length * self.length / 12.0
    }

    /// Natural frequency ω_n = (β_nL)²/L² · √(EI/ρA) (thesis eq 3.12); 0 for the rigid modes
    /// [rad/s].
    pub fn natural_frequency(&self, mode: Mode) -> Result<f64, BeamError> {
        match mode {
            Mode::Translation | Mode::Rotation => Ok(0.0),
            Mode::Flexible(n) => Ok(self.frequency_of_root(root_kl(n)?)),
        }
    }

    /// Modal mass m_n = ∫₀ᴸ ρA Y_n² dx (thesis eq 3.25): ρA·L for flexible modes and translation
    /// \[kg\]; ρA·L³/12 for the rotation mode [kg·m²].
    pub fn modal_mass(&self, mode: Mode) -> Result<f64, BeamError> {
        match mode {
            Mode::Translation => Ok(self.mass()),
            Mode::Rotation => Ok(self.rotary_inertia()),
            Mode::Flexible(n) if n == 0 => Err(BeamError::ModeNumber { mode: n }),
            Mode::Flexible(_) => Ok(self.mass()),
        }
    }

    /// Modal stiffness k_n = m_n ω_n² = EI (β_nL)⁴ / L³ (thesis eq 3.26); 0 for the rigid modes
    /// [N/m].
    pub fn modal_stiffness(&self, mode: Mode) -> Result<f64, BeamError> {
        match mode {
            Mode::Translation | Mode::Rotation => Ok(0.0),
            Mode::Flexible(n) => Ok(self.stiffness_of_root(root_kl(n)?)),
        }
    }

    /// Modal damping coefficient b_n = 2 ξ_n ω_n m_n (thesis eq 3.42) for damping ratio
    /// `ratio` ξ_n ≥ 0 [1]; 0 for the rigid modes [N·s/m].
    pub fn modal_damping(&self, mode: Mode, ratio: f64) -> Result<f64, BeamError> {
        check_damping_ratio(ratio)?;
        Ok(2.0 * ratio * self.natural_frequency(mode)? * self.modal_mass(mode)?)
    }

    /// ω for a root λ = βL [rad/s].
    pub(crate) fn frequency_of_root(&self, kl: f64) -> f64 {
        let l = self.length;
        kl * kl / (l * l) * (self.bending_stiffness / self.mass_per_length).sqrt()
    }

    /// k = EI λ⁴ / L³ for a root λ = βL [N/m].
    pub(crate) fn stiffness_of_root(&self, kl: f64) -> f64 {
        self.bending_stiffness * kl.powi(4) / self.length.powi(3)
    }
}

/// `Ok` if `value` is positive and finite, else the error naming it.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), BeamError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(BeamError::InvalidParameter { name, value }) }
}

/// `Ok` if 0 ≤ x ≤ L (NaN rejected).
pub(crate) fn check_position(x: f64, length: f64) -> Result<(), BeamError> {
    if (0.0..=length).contains(&x) { Ok(()) } else { Err(BeamError::PositionOutsideBeam { position: x, length }) }
}

/// `Ok` if the damping ratio is finite and non-negative.
pub(crate) fn check_damping_ratio(value: f64) -> Result<(), BeamError> {
    if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(BeamError::InvalidDampingRatio { value }) }
}
