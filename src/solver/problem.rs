//! The trait chain a model implements to be integrated: [`Rhs`] (required) and [`OdeSystem`]
//! (optional Jacobian, mass matrix and event functions, all with defaults).
//!
//! The solver integrates
//!
//! $$ E\,\dot x = f(t, x), \qquad x(t_0) = x_0, $$
//!
//! with a constant, possibly singular mass matrix $E$ (identity unless [`OdeSystem::mass_matrix`]
//! says otherwise). A singular $E$ gives a differential-algebraic system; it must be of index 1
//! and the initial values must be consistent.

use super::error::SolverError;
use super::events::EventSpec;
use super::sparsity::SparsityPattern;

/// The right-hand side $f(t, x)$ and the number of states. The only required part of a system.
///
/// # Examples
///
/// ```
/// use torvib::solver::{OdeSystem, Rhs};
/// /// Two inertias joined by a shaft: x = [θ1, θ2, ω1, ω2].
/// struct Shaft { j1: f64, j2: f64, k: f64, c: f64 }
/// impl Rhs for Shaft {
///     fn nstates(&self) -> usize { 4 }
///     fn rhs(&mut self, _t: f64, x: &[f64], f: &mut [f64]) {
///         let m = self.k * (x[1] - x[0]) + self.c * (x[3] - x[2]);
///         f[0] = x[2];
///         f[1] = x[3];
///         f[2] = m / self.j1;
///         f[3] = -m / self.j2;
///     }
/// }
/// impl OdeSystem for Shaft {} // finite-difference Jacobian, E = I, no events
/// ```
pub trait Rhs {
    /// Number of states n.
    fn nstates(&self) -> usize;

    /// Evaluates $f(t, x)$ into `f` (length n). `&mut self` lets a model cache or count.
    fn rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]);
}

/// Optional structure of a system. Every method has a default, so `impl OdeSystem for M {}` is
/// enough for a model that only provides [`Rhs`].
///
/// * Jacobian: give [`jacobian_pattern`](Self::jacobian_pattern) to enable sparse finite
///   differences with column colouring (and the sparse LU for large n); additionally return `true`
///   from [`has_jacobian`](Self::has_jacobian) and fill [`jacobian`](Self::jacobian) to use an
///   analytic Jacobian.
/// * Mass matrix: [`mass_matrix`](Self::mass_matrix), constant.
/// * Events: [`n_events`](Self::n_events), [`event_spec`](Self::event_spec),
///   [`events`](Self::events).
///
/// The pattern, mass matrix and event specifications are read when the solver is created and
/// after each terminal event or [`Radau5::system_changed`](super::Radau5::system_changed) call, so
/// a model may switch discrete modes (and its event functions) between integration calls.
pub trait OdeSystem: Rhs {
    /// Structurally non-zero entries of $\partial f/\partial x$, or `None` for a dense Jacobian.
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        None
    }

    /// Whether [`jacobian`](Self::jacobian) is implemented (otherwise finite differences are used).
    fn has_jacobian(&self) -> bool {
        false
    }

    /// Fills the analytic Jacobian $\partial f/\partial x$ at $(t, x)$.
    ///
    /// `values[k]` is the entry `jacobian_pattern().entries()[k]`; without a pattern, `values` is
    /// the dense n×n matrix by columns, `values[i + j n]` = $\partial f_i/\partial x_j$.
    fn jacobian(&mut self, t: f64, x: &[f64], values: &mut [f64]) {
        let _ = (t, x, values);
    }

    /// The constant mass matrix $E$, or `None` for the identity.
    fn mass_matrix(&self) -> Option<MassMatrix> {
        None
    }

    /// Number of event functions $g_k(t, x)$.
    fn n_events(&self) -> usize {
        0
    }

    /// Direction and terminal flag of event `k`.
    fn event_spec(&self, k: usize) -> EventSpec {
        let _ = k;
        EventSpec::default()
    }

    /// Evaluates all event functions $g_k(t, x)$ into `g` (length [`n_events`](Self::n_events)).
    /// An event occurs where $g_k$ changes sign.
    fn events(&mut self, t: f64, x: &[f64], g: &mut [f64]) {
        let _ = (t, x, g);
    }
}

/// A constant mass matrix $E$ on a sparsity pattern.
///
/// # Examples
///
/// ```
/// use torvib::solver::MassMatrix;
/// // index-1 DAE: the last equation is algebraic
/// let e = MassMatrix::diagonal(&[1.0, 1.0, 0.0]).unwrap();
/// assert_eq!(e.pattern().n(), 3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MassMatrix {
    pattern: SparsityPattern,
    values: Vec<f64>,
}

impl MassMatrix {
    /// Builds $E$ from a pattern and one value per pattern entry.
    ///
    /// # Output
    ///
    /// [`SolverError::DimensionMismatch`] if the lengths differ, [`SolverError::NonFiniteInput`]
    /// for a NaN or infinite value.
    pub fn new(pattern: SparsityPattern, values: Vec<f64>) -> Result<Self, SolverError> {
        if values.len() != pattern.nnz() {
            return Err(SolverError::DimensionMismatch {
                what: "mass matrix values",
                expected: pattern.nnz(),
                got: values.len(),
            });
        }
        check_finite("mass matrix values", &values)?;
        Ok(Self { pattern, values })
    }

    /// A diagonal mass matrix (zeros on the diagonal mark algebraic equations).
    pub fn diagonal(diag: &[f64]) -> Result<Self, SolverError> {
        Self::new(SparsityPattern::diagonal(diag.len()), diag.to_vec())
    }

    /// The pattern.
    pub fn pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    /// The values, one per pattern entry.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

/// Adapter turning a closure `f(t, x, dx)` into a system (dense FD Jacobian, E = I, no events).
///
/// # Examples
///
/// ```
/// use torvib::solver::{solve, FnSystem, Radau5Options};
/// let mut sys = FnSystem::new(1, |_t: f64, x: &[f64], f: &mut [f64]| f[0] = -x[0]);
/// let sol = solve(&mut sys, 0.0, &[1.0], &[1.0], Radau5Options::default()).unwrap();
/// assert!((sol.x[0][0] - (-1.0f64).exp()).abs() < 1e-5);
/// ```
pub struct FnSystem<F> {
    n: usize,
    f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// Wraps `f` for a system with `n` states.
    pub fn new(n: usize, f: F) -> Self {
        Self { n, f }
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> Rhs for FnSystem<F> {
    fn nstates(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        (self.f)(t, x, dx)
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {}

pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<(), SolverError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(SolverError::NonFiniteInput { what, index, value: v[index] }),
        None => Ok(()),
    }
}
