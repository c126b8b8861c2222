//! Exact elastic flexibility of the free-free beam and its residual part.
//!
//! # Definition
//!
//! The elastic (flexible-mode) flexibility is the Green's function without the rigid modes,
//!
//! ```text
//! G(x, ξ) = Σ_{n≥1} Y_n(x) Y_n(ξ) / k_n,        k_n = EI λ_n⁴ / L³,
//! ```
//!
//! with x- and ξ-derivatives for slope outputs and moment loads (a moment M at ξ enters the
//! modal force as Y_n'(ξ) M, thesis eq 3.28). Physically it is the *inertia-relief* static
//! flexibility: a unit force at ξ is balanced by the d'Alembert load of the rigid-body
//! acceleration it causes, and the displacement is taken mass-orthogonal to both rigid modes.
//!
//! # Closed form (derivation)
//!
//! With s = x/L, t = ξ/L, G = (L³/EI)·g(s, t), where g solves
//!
//! ```text
//! ∂⁴g/∂s⁴ = δ(s − t) − 1 − 12 (s − ½)(t − ½)          (unit force minus its rigid-body part)
//! g'' = g''' = 0 at s = 0, 1                          (free ends)
//! ∫₀¹ g ds = 0,   ∫₀¹ g (s − ½) ds = 0                 (no rigid-body content)
//! ```
//!
//! The right-hand side is δ projected orthogonally to the rigid modes 1 and s − ½
//! (∫(s − ½)² = 1/12), which is what the eigen-expansion over the flexible modes represents.
//! Integrating four times from s = 0 (where g''(0) = g'''(0) = 0 fix two constants; the load is
//! self-equilibrated, so g''(1) = g'''(1) = 0 follow) gives
//!
//! ```text
//! g = (s − t)₊³/6 − s⁴/24 − (t − ½)(s⁵/10 − s⁴/4) + c₁(t) s + c₀(t),
//! ```
//!
//! and the two orthogonality conditions fix c₀, c₁. Since (s − t)₊³/6 = ((s − t)³ + |s − t|³)/12,
//! the result is a free-space kernel plus a smooth polynomial, symmetric in s ↔ t as it must
//! be. In centred coordinates a = s − ½, b = t − ½:
//!
//! ```text
//! g(s, t) = |s − t|³/12 + P(a, b)
//! P = 1/320 − (a² + b²)/16 − (a⁴ + b⁴)/24 + 33ab/560 + (a³b + ab³)/4 − (a⁵b + ab⁵)/10
//! ∂g/∂s    =  (s − t)|s − t|/4 + P_a,  P_a = −a/8 − a³/6 + 33b/560 + (3a²b + b³)/4 − (5a⁴b + b⁵)/10
//! ∂g/∂t    = −(s − t)|s − t|/4 + P_b   (P_b: a ↔ b in P_a)
//! ∂²g/∂s∂t = −|s − t|/2 + 33/560 + 3(a² + b²)/4 − (a⁴ + b⁴)/2
//! ```
//!
//! Dimensional entries: deflection/force (L³/EI)·g [m/N]; slope/force and deflection/moment
//! (L²/EI)·∂g [rad/N = m/(N·m)]; slope/moment (L/EI)·∂²g [rad/(N·m)]. At the ends, e.g.
//! g(0,0) = 1/105, g(1,0) = 1/140, ∂²g/∂s∂t(0,0) = 13/35.
//!
//! The residual flexibility of the modes not retained (thesis eqs 3.46–3.53) is then
//! G − Σ_{n≤N} φ_n φ_nᵀ / k_n, exact, with no truncated tail. Its absolute error stays below
//! ~1e-15·|G| for any N (compensated summation; measured 5e-16 for N up to 10⁴), but the
//! residual itself shrinks like N⁻¹ … N⁻⁴ (slope/moment … deflection at one end under a force
//! at the other), so its *relative* accuracy degrades accordingly: ~1e-8 for the N⁻⁴ entries
//! and ~1e-10 for the N⁻³ ones at N = 100 — irrelevant next to the retained modes' compliance.
//!
//! # References
//!
//! * Karnopp, Margolis, Rosenberg, *System Dynamics*, 5th ed., §10 (residual compliance of a
//!   modal model as the static flexibility minus the retained modal compliances).
//! * Thesis eqs 3.45–3.53 (the residual compliance as a series, truncated there).
//! * Blevins, *Formulas for Natural Frequency and Mode Shape*, Table 8-1 (modes).

use faer::Mat;

use super::error::BeamError;
use super::modes::{FlexibleMode, Mode};
use super::roots::FrequencyRoot;
use super::{FreeFreeBeam, check_position};

/// Which quantity a degree of freedom measures (as output) or which load acts on it (as load).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum DofKind {
    /// Deflection w \[m\]; its conjugate load is a transverse force F [N].
    Deflection,
    /// Slope θ = dw/dx \[rad\]; its conjugate load is a moment M [N·m].
    Slope,
}

/// A degree of freedom: a position on the beam and a kind.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dof {
    /// Position along the beam, 0 ≤ x ≤ L \[m\].
    pub position: f64,
    /// Deflection (force) or slope (moment).
    pub kind: DofKind,
}

impl Dof {
    /// Deflection w(x) (force load) at `position` \[m\].
    pub fn deflection(position: f64) -> Self {
        Self { position, kind: DofKind::Deflection }
    }

    /// Slope θ(x) (moment load) at `position` \[m\].
    pub fn slope(position: f64) -> Self {
        Self { position, kind: DofKind::Slope }
    }

    /// `[w(0), θ(0), w(L), θ(L)]` for a beam of length `length` \[m\]: the `torvib beam` order.
    pub fn end_dofs(length: f64) -> [Dof; 4] {
        [Dof::deflection(0.0), Dof::slope(0.0), Dof::deflection(length), Dof::slope(length)]
    }

    /// `[w(x₁), θ(x₁), w(x₂), θ(x₂), …]`: the column order of the thesis' r₁ (eq 3.41) \[m\].
    pub fn pairs(positions: &[f64]) -> Vec<Dof> {
        positions.iter().flat_map(|&x| [Dof::deflection(x), Dof::slope(x)]).collect()
    }

    /// [`Dof::pairs`] at `count` evenly spaced points x_j = j·L/(count − 1), both ends included
    /// (`count` = 1 gives the centre, 0 nothing) \[m\].
    pub fn evenly_spaced_pairs(length: f64, count: usize) -> Vec<Dof> {
        let positions: Vec<f64> = match count {
            0 => Vec::new(),
            1 => vec![0.5 * length],
            _ => (0..count)
                .map(|j| {
                    if j + 1 == count {
                        length // exactly L, not L·(1 − ulp)
                    } else {
                        length * j as f64 / (count - 1) as f64
                    }
                })
                .collect(),
        };
        Dof::pairs(&positions)
    }

    fn is_slope(&self) -> bool {
        self.kind == DofKind::Slope
    }
}

impl FreeFreeBeam {
    /// The exact elastic flexibility between `outputs` and `loads` (closed form, see module
    /// docs).
    ///
    /// # Input
    ///
    /// * `outputs` — where deflections/slopes are read.
    /// * `loads` — where forces (at `Deflection` dofs) and moments (at `Slope` dofs) act.
    ///
    /// # Output
    ///
    /// Matrix `outputs.len() × loads.len()`, entry (i, j) = response i per unit load j:
    /// [m/N], [rad/N], [m/(N·m)] or [rad/(N·m)]. Symmetric when `outputs == loads`. Error
    /// [`BeamError::PositionOutsideBeam`] for a position outside [0, L].
    ///
    /// # Examples
    ///
    /// ```
    /// use torvib::coupling::hydraulic::beam::{Dof, FreeFreeBeam};
    /// let beam = FreeFreeBeam::new(1.0, 1.0, 1.0).unwrap();
    /// let g = beam.flexibility(&[Dof::deflection(0.0)], &[Dof::deflection(0.0)]).unwrap();
    /// assert!((g[(0, 0)] - 1.0 / 105.0).abs() < 1e-16);
    /// ```
    ///
    /// # References
    ///
    /// Karnopp, Margolis, Rosenberg, *System Dynamics*, §10 (static flexibility of a free body).
    pub fn flexibility(&self, outputs: &[Dof], loads: &[Dof]) -> Result<Mat<f64>, BeamError> {
        self.check_dofs(outputs)?;
        self.check_dofs(loads)?;
        let l = self.length();
        Ok(Mat::from_fn(outputs.len(), loads.len(), |i, j| {
            let (o, f) = (outputs[i], loads[j]);
            self.scale(o, f) * unit_kernel(o.position / l, f.position / l, o.is_slope(), f.is_slope())
        }))
    }

    /// Residual flexibility of the flexible modes above `retained`: G − Σ_{n=1}^{N} φ_n φ_nᵀ/k_n,
    /// computed from the closed form (thesis eq 3.50 without truncating its series).
    ///
    /// # Input
    ///
    /// * `outputs`, `loads` — as for [`FreeFreeBeam::flexibility`].
    /// * `retained` — N, the number of flexible modes kept as dynamic states (0 ≤ N ≤
    ///   [`super::MAX_MODES`]).
    ///
    /// # Output
    ///
    /// Matrix `outputs.len() × loads.len()`, units as [`FreeFreeBeam::flexibility`].
    pub fn residual_flexibility(&self, outputs: &[Dof], loads: &[Dof], retained: usize) -> Result<Mat<f64>, BeamError> {
        super::modal::check_mode_count(retained)?;
        let g = self.flexibility(outputs, loads)?;
        let l = self.length();
        let (no, nl) = (outputs.len(), loads.len());
        // column-major running sums, started at the closed form
        let mut acc: Vec<Compensated> = (0..no * nl).map(|k| Compensated::new(g[(k % no, k / no)])).collect();
        for n in 1..=retained {
            let mode = FlexibleMode::from_root(FrequencyRoot::new(n)?, l);
            let phi = |d: &Dof| mode.unit_values(d.position)[usize::from(d.is_slope())];
            let phi_out: Vec<f64> = outputs.iter().map(phi).collect();
            let phi_load: Vec<f64> = loads.iter().map(phi).collect();
            let inv_k = mode.kl().powi(-4); // dimensionless 1/k_n
            for j in 0..nl {
                for i in 0..no {
                    let term = phi_out[i] * phi_load[j] * inv_k * self.scale(outputs[i], loads[j]);
                    acc[j * no + i].add(-term);
                }
            }
        }
        Ok(Mat::from_fn(no, nl, |i, j| acc[j * no + i].value()))
    }

    /// The modal transformer r₁ of thesis eq 3.41: entry (m, j) is the shape (for a
    /// `Deflection` dof) or slope (for a `Slope` dof) of `modes\[m\]` at `dofs[j]`.
    ///
    /// # Output
    ///
    /// Matrix `modes.len() × dofs.len()`: [1] and [1/m] for flexible modes and translation,
    /// \[m\] and [1] for the rotation mode. Errors for positions outside [0, L] or mode 0.
    pub fn mode_matrix(&self, modes: &[Mode], dofs: &[Dof]) -> Result<Mat<f64>, BeamError> {
        self.check_dofs(dofs)?;
        let mut r1 = Mat::<f64>::zeros(modes.len(), dofs.len());
        for (m, &mode) in modes.iter().enumerate() {
            let flexible = match mode {
                Mode::Flexible(n) => Some(self.flexible_mode(n)?),
                _ => None,
            };
            for (j, d) in dofs.iter().enumerate() {
                let v = match &flexible {
                    Some(f) => f.values(d.position)?,
                    None => self.mode_values(mode, d.position)?,
                };
                r1[(m, j)] = if d.is_slope() { v.slope } else { v.shape };
            }
        }
        Ok(r1)
    }

    /// L^{3−a−b}/EI: the dimensional factor of the unit kernel ∂ₛᵃ∂ₜᵇ g.
    fn scale(&self, output: Dof, load: Dof) -> f64 {
        let power = 3 - i32::from(output.is_slope()) - i32::from(load.is_slope());
        self.length().powi(power) / self.bending_stiffness()
    }

    fn check_dofs(&self, dofs: &[Dof]) -> Result<(), BeamError> {
        dofs.iter().try_for_each(|d| check_position(d.position, self.length()))
    }
}

/// ∂ₛᵃ ∂ₜᵇ g(s, t) of the unit free-free beam (L = EI = 1), a = `ds`, b = `dt` (see module docs).
pub(crate) fn unit_kernel(s: f64, t: f64, ds: bool, dt: bool) -> f64 {
    let (a, b) = (s - 0.5, t - 0.5);
    let d = s - t;
    let ad = d.abs();
    const C: f64 = 33.0 / 560.0;
    match (ds, dt) {
        (false, false) => {
            let (a2, b2) = (a * a, b * b);
            ad * ad * ad / 12.0 + 1.0 / 320.0 - (a2 + b2) / 16.0 - (a2 * a2 + b2 * b2) / 24.0
                + C * a * b
                + a * b * (a2 + b2) / 4.0
                - a * b * (a2 * a2 + b2 * b2) / 10.0
        }
        (true, false) => d * ad / 4.0 + partial(a, b),
        (false, true) => -d * ad / 4.0 + partial(b, a),
        (true, true) => {
            let (a2, b2) = (a * a, b * b);
            -ad / 2.0 + C + 0.75 * (a2 + b2) - 0.5 * (a2 * a2 + b2 * b2)
        }
    }
}

/// ∂P/∂a at centred coordinates (a, b).
fn partial(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    -a / 8.0 - a * a2 / 6.0 + 33.0 / 560.0 * b + (3.0 * a2 * b + b * b2) / 4.0
        - (5.0 * a2 * a2 * b + b * b2 * b2) / 10.0
}

/// Neumaier-compensated running sum.
#[derive(Clone, Copy)]
struct Compensated {
    sum: f64,
    carry: f64,
}

impl Compensated {
    fn new(v: f64) -> Self {
        Self { sum: v, carry: 0.0 }
    }
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.carry += (self.sum - t) + x;
        } else {
            self.carry += (x - t) + self.sum;
        }
        self.sum = t;
    }
    fn value(&self) -> f64 {
        self.sum + self.carry
    }
}
