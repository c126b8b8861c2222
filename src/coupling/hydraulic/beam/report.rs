//! The result of `torvib beam`: a rectangular free-free spring's modes and end flexibility.

use std::fmt::{self, Write as _};

use serde::{Deserialize, Serialize};

use super::error::BeamError;
use super::flexibility::Dof;
use super::modal::check_mode_count;
use super::{FreeFreeBeam, check_positive, roots_kl};

/// A uniform beam of rectangular section (the leaf spring), I = W·H³/12, A = W·H.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RectangularBeam {
    /// Length L \[m\].
    pub length: f64,
    /// Section height H, in the bending direction \[m\].
    pub height: f64,
    /// Section width W \[m\].
    pub width: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus: f64,
    /// Density ρ [kg/m³].
    pub density: f64,
}

impl RectangularBeam {
    /// Second moment of area I = W·H³/12 \[m⁴\].
    pub fn second_moment_of_area(&self) -> f64 {
        self.width * self.height.powi(3) / 12.0
    }

    /// Section area A = W·H \[m²\].
    pub fn area(&self) -> f64 {
        self.width * self.height
    }

    /// The free-free beam, after checking every input.
    ///
    /// # Output
    ///
    /// [`BeamError::InvalidParameter`] naming the first input (`length`, `height`, `width`,
    /// `youngs_modulus`, `density`) that is not positive and finite, or a derived EI or ρA that
    /// overflows or underflows.
    pub fn beam(&self) -> Result<FreeFreeBeam, BeamError> {
        check_positive("length", self.length)?;
        check_positive("height", self.height)?;
        check_positive("width", self.width)?;
        check_positive("youngs_modulus", self.youngs_modulus)?;
        check_positive("density", self.density)?;
        let ei = self.youngs_modulus * self.second_moment_of_area();
        check_positive("bending stiffness E·W·H³/12", ei)?;
        let rho_a = self.density * self.area();
        check_positive("mass per length ρ·W·H", rho_a)?;
        FreeFreeBeam::new(self.length, ei, rho_a)
    }
}

/// The `torvib beam` result. Field names are the JSON keys; the four required by the command
/// contract are `roots_kl`, `natural_frequencies_rad_s`, `end_flexibility` and
/// `residual_end_flexibility`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BeamReport {
    /// The inputs, SI.
    pub input: RectangularBeam,
    /// N, the number of flexible modes retained.
    pub modes: usize,
    /// Second moment of area I \[m⁴\].
    pub second_moment_of_area: f64,
    /// Bending stiffness EI [N·m²].
    pub bending_stiffness: f64,
    /// Mass per length ρA [kg/m].
    pub mass_per_length: f64,
    /// Mass ρAL, modal mass of the translation mode and of every flexible mode \[kg\].
    pub mass: f64,
    /// Rotary inertia about the centre ρAL³/12, modal mass of the rotation mode [kg·m²].
    pub rotary_inertia: f64,
    /// β_n·L of the N flexible modes [1].
    pub roots_kl: Vec<f64>,
    /// ω_n of the N flexible modes [rad/s].
    pub natural_frequencies_rad_s: Vec<f64>,
    /// ω_n / 2π \[Hz\].
    pub natural_frequencies_hz: Vec<f64>,
    /// k_n = EI(β_nL)⁴/L³ with the normalisation ∫Y² = L [N/m].
    pub modal_stiffnesses: Vec<f64>,
    /// Order of the rows (outputs) and columns (conjugate loads F, M) of the matrices.
    pub end_dofs: [String; 4],
    /// Exact elastic flexibility at [w(0), θ(0), w(L), θ(L)] under [F(0), M(0), F(L), M(L)]
    /// [m/N, m/(N·m); rad/N, rad/(N·m)].
    pub end_flexibility: [[f64; 4]; 4],
    /// The same with the N retained flexible modes removed [same units].
    pub residual_end_flexibility: [[f64; 4]; 4],
}

impl BeamReport {
    /// Default N of `--modes`.
    pub const DEFAULT_MODES: usize = 5;

    /// Computes the report for `input` with `modes` retained flexible modes.
    ///
    /// # Output
    ///
    /// Errors: [`BeamError::InvalidParameter`] for a bad input (named),
    /// [`BeamError::TooManyModes`] beyond [`super::MAX_MODES`].
    ///
    /// # Examples
    ///
    /// ```
    /// use torvib::coupling::hydraulic::beam::{BeamReport, RectangularBeam};
    /// let input = RectangularBeam { length: 0.2, height: 0.01, width: 0.05,
    ///                               youngs_modulus: 2.1e11, density: 7850.0 };
    /// let report = BeamReport::new(&input, 3).unwrap();
    /// let json = serde_json::to_string(&report).unwrap();
    /// assert!(json.contains("\"residual_end_flexibility\""));
    /// println!("{report}"); // the plain-text table
    /// ```
    pub fn new(input: &RectangularBeam, modes: usize) -> Result<Self, BeamError> {
        let beam = input.beam()?;
        check_mode_count(modes)?;
        let roots = roots_kl(modes)?;
        let frequencies: Vec<f64> = roots.iter().map(|&kl| beam.frequency_of_root(kl)).collect();
        let ends = Dof::end_dofs(beam.length());
        let g = beam.flexibility(&ends, &ends)?;
        let r = beam.residual_flexibility(&ends, &ends, modes)?;
        Ok(Self {
            input: *input,
            modes,
            second_moment_of_area: input.second_moment_of_area(),
            bending_stiffness: beam.bending_stiffness(),
            mass_per_length: beam.mass_per_length(),
            mass: beam.mass(),
            rotary_inertia: beam.rotary_inertia(),
            natural_frequencies_hz: frequencies.iter().map(|w| w / std::f64::consts::TAU).collect(),
            modal_stiffnesses: roots.iter().map(|&kl| beam.stiffness_of_root(kl)).collect(),
            roots_kl: roots,
            natural_frequencies_rad_s: frequencies,
            end_dofs: ["w(0)", "theta(0)", "w(L)", "theta(L)"].map(String::from),
            end_flexibility: std::array::from_fn(|i| std::array::from_fn(|j| g[(i, j)])),
            residual_end_flexibility: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
        })
    }

    /// The plain-text table printed by `torvib beam` without `--json`.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let i = &self.input;
        // write! into a String cannot fail
        let _ = writeln!(
            s,
            "Free-free Euler-Bernoulli beam: L = {} m, H = {} m, W = {} m, E = {:e} Pa, rho = {} kg/m^3",
            i.length, i.height, i.width, i.youngs_modulus, i.density
        );
        let _ = writeln!(
            s,
            "EI = {:.6e} N m^2, rho A = {:.6e} kg/m, mass = {:.6e} kg, J_centre = {:.6e} kg m^2",
            self.bending_stiffness, self.mass_per_length, self.mass, self.rotary_inertia
        );
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{:>5}  {:>20}  {:>16}  {:>16}  {:>16}",
            "mode", "beta_n L", "omega [rad/s]", "f [Hz]", "k_n [N/m]"
        );
        for n in 0..self.modes {
            let _ = writeln!(
                s,
                "{:>5}  {:>20}  {:>16.6e}  {:>16.6e}  {:>16.6e}",
                n + 1,
                self.roots_kl[n],
                self.natural_frequencies_rad_s[n],
                self.natural_frequencies_hz[n],
                self.modal_stiffnesses[n]
            );
        }
        for (title, m) in [
            ("Exact end flexibility (elastic, free-free)", &self.end_flexibility),
            ("Residual end flexibility (retained modes removed)", &self.residual_end_flexibility),
        ] {
            let _ = writeln!(s);
            let _ =
                writeln!(s, "{title}, rows [w(0), theta(0), w(L), theta(L)], columns [F(0), M(0), F(L), M(L)], SI:");
            for (name, row) in self.end_dofs.iter().zip(m) {
                let _ = write!(s, "{name:>9}");
                for v in row {
                    let _ = write!(s, "  {v:>14.6e}");
                }
                let _ = writeln!(s);
            }
        }
        s
    }
}

impl fmt::Display for BeamReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_table())
    }
}
