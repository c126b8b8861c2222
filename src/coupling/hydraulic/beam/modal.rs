//! The finite-mode model of the spring: retained modes, their parameters, the transformer r₁
//! and the residual flexibility (thesis §3.2.2–3.2.4, figure 3.13).

use faer::Mat;

use super::error::BeamError;
use super::flexibility::Dof;
use super::modes::Mode;
use super::{FreeFreeBeam, check_damping_ratio};

/// Largest number of flexible modes accepted in one model or report (a guard against absurd
/// allocations; the roots and shapes themselves work for any n).
pub const MAX_MODES: usize = 100_000;

/// Finite-mode model: M η̈ + R η̇ + K η = r₁ F, outputs r₁ᵀ η plus the residual
/// flexibility times F (thesis eqs 3.30, 3.43, 3.50).
///
/// Rows of [`ModalModel::mode_matrix`] and entries of the vectors follow [`ModalModel::modes`]:
/// translation, rotation, then flexible modes 1 ..= N.
#[derive(Debug, Clone)]
pub struct ModalModel {
    /// Modes in row order: the two rigid-body modes, then flexible modes 1 ..= N.
    pub modes: Vec<Mode>,
    /// The dofs (columns of r₁, rows and columns of the residual flexibility).
    pub dofs: Vec<Dof>,
    /// Natural frequency of each mode, 0 for the rigid ones [rad/s].
    pub natural_frequencies: Vec<f64>,
    /// Modal mass m_n (thesis eq 3.25): \[kg\], the rotation mode [kg·m²].
    pub masses: Vec<f64>,
    /// Modal stiffness k_n = m_n ω_n² (thesis eq 3.26), 0 for the rigid modes [N/m].
    pub stiffnesses: Vec<f64>,
    /// Modal damping b_n = 2 ξ ω_n m_n (thesis eq 3.42), 0 for the rigid modes [N·s/m].
    pub dampings: Vec<f64>,
    /// r₁ (thesis eq 3.41): modes × dofs, shape at deflection dofs and slope at slope dofs.
    pub mode_matrix: Mat<f64>,
    /// Exact residual flexibility of the flexible modes above N, dofs × dofs [m/N, rad/N,
    /// m/(N·m), rad/(N·m)].
    pub residual_flexibility: Mat<f64>,
}

impl FreeFreeBeam {
    /// The finite-mode model with `retained` flexible modes at `dofs`, every flexible mode
    /// damped with ratio `damping_ratio`.
    ///
    /// # Input
    ///
    /// * `retained` — N flexible modes kept (0 ≤ N ≤ [`MAX_MODES`]); N = 0 gives the thesis'
    ///   rigid spring with all flexibility residual (its §4.2.1, eq 4.1).
    /// * `damping_ratio` — ξ ≥ 0 for every flexible mode [1].
    /// * `dofs` — output/load points, e.g. [`Dof::evenly_spaced_pairs`].
    ///
    /// # Examples
    ///
    /// ```
    /// use torvib::coupling::hydraulic::beam::{Dof, FreeFreeBeam};
    /// let beam = FreeFreeBeam::new(0.3, 50.0, 2.0).unwrap();
    /// let model = beam.modal_model(3, 0.01, &Dof::evenly_spaced_pairs(0.3, 5)).unwrap();
    /// assert_eq!(model.mode_matrix.nrows(), 5); // 2 rigid + 3 flexible
    /// assert_eq!(model.mode_matrix.ncols(), 10); // 5 points × (w, θ)
    /// ```
    pub fn modal_model(&self, retained: usize, damping_ratio: f64, dofs: &[Dof]) -> Result<ModalModel, BeamError> {
        check_mode_count(retained)?;
        check_damping_ratio(damping_ratio)?;
        let modes = Mode::with_rigid(retained);
        let mut natural_frequencies = Vec::with_capacity(modes.len());
        let mut masses = Vec::with_capacity(modes.len());
        let mut stiffnesses = Vec::with_capacity(modes.len());
        let mut dampings = Vec::with_capacity(modes.len());
        for &mode in &modes {
            let m = self.modal_mass(mode)?;
            let (w, k) = match mode {
                Mode::Flexible(n) => {
                    let kl = super::root_kl(n)?;
                    (self.frequency_of_root(kl), self.stiffness_of_root(kl))
                }
                Mode::Translation | Mode::Rotation => (0.0, 0.0),
            };
            natural_frequencies.push(w);
            masses.push(m);
            stiffnesses.push(k);
            dampings.push(2.0 * damping_ratio * w * m);
        }
        Ok(ModalModel {
            mode_matrix: self.mode_matrix(&modes, dofs)?,
            residual_flexibility: self.residual_flexibility(dofs, dofs, retained)?,
            modes,
            dofs: dofs.to_vec(),
            natural_frequencies,
            masses,
            stiffnesses,
            dampings,
        })
    }
}

/// `Ok` if `count` ≤ [`MAX_MODES`].
pub(crate) fn check_mode_count(count: usize) -> Result<(), BeamError> {
    if count > MAX_MODES { Err(BeamError::TooManyModes { requested: count, max: MAX_MODES }) } else { Ok(()) }
}
