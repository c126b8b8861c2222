//! Solver options: a plain struct with defaults (Hairer's RADAU5 defaults where they exist).

use super::error::SolverError;
use std::time::Duration;

/// A tolerance that is either one value for all components or one value per component.
///
/// # Examples
///
/// ```
/// use torvib::solver::Tolerance;
/// let a: Tolerance = 1e-8.into();
/// let b = Tolerance::Vector(vec![1e-8, 1e-6, 1e-6]);
/// assert_eq!(a.get(2), 1e-8);
/// assert_eq!(b.get(1), 1e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Tolerance {
    /// The same value for every component.
    Scalar(f64),
    /// One value per component (length n).
    Vector(Vec<f64>),
}

impl Tolerance {
    /// Value for component `i` (the last value if `i` is past the end of a short vector).
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Tolerance::Scalar(v) => *v,
            Tolerance::Vector(v) => v.get(i).or(v.last()).copied().unwrap_or(f64::NAN),
        }
    }

    fn check(&self, name: &'static str, n: usize, allow_zero: bool) -> Result<(), SolverError> {
        let values: &[f64] = match self {
            Tolerance::Scalar(v) => std::slice::from_ref(v),
            Tolerance::Vector(v) => {
                if v.len() != n {
                    return Err(SolverError::DimensionMismatch { what: name, expected: n, got: v.len() });
                }
                v
            }
        };
        for &v in values {
            let bad = !v.is_finite() || v < 0.0 || (!allow_zero && v == 0.0);
            if bad {
                return Err(SolverError::InvalidOption {
                    name,
                    value: v,
                    reason: if allow_zero { "must be finite and >= 0" } else { "must be finite and > 0" },
                });
            }
        }
        Ok(())
    }
}

impl From<f64> for Tolerance {
    fn from(v: f64) -> Self {
        Tolerance::Scalar(v)
    }
}

impl From<Vec<f64>> for Tolerance {
    fn from(v: Vec<f64>) -> Self {
        Tolerance::Vector(v)
    }
}

/// Which linear-algebra path to use for the iteration matrices
/// $(\gamma/h)E - J$ (real) and $((\alpha + i\beta)/h)E - J$ (complex).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearSolver {
    /// Dense LU if no Jacobian pattern is given, if n ≤ `dense_max`, or if n ≤ 200 and the
    /// pattern of $J \cup E \cup I$ has more than 8 entries per column on average (unstructured
    /// patterns fill in: measured 2–7× slower sparse at 20–50 % density, n = 20…80); sparse LU
    /// otherwise (drive-train chains, trees, bands).
    Auto {
        /// Largest n for the dense path regardless of the pattern.
        dense_max: usize,
    },
    /// Always dense LU (faer, partial pivoting).
    Dense,
    /// Always sparse LU (faer, symbolic factorisation once, requires a Jacobian pattern).
    Sparse,
}

impl Default for LinearSolver {
    /// `Auto { dense_max: 12 }`: on the torsional-chain pattern the sparse LU is as fast as the
    /// dense one at n = 10 and 2.3× faster at n = 40 (`lu_crossover` in `benches/solver.rs`).
    fn default() -> Self {
        LinearSolver::Auto { dense_max: 12 }
    }
}

/// Options of [`Radau5`](super::Radau5). Construct with `Radau5Options::default()` and override
/// fields; every field is validated when the solver is created.
///
/// # Tolerances
///
/// The local error estimate (order 3, see [`Radau5`](super::Radau5)) is kept below
/// $\mathrm{atol}_i' + \mathrm{rtol}_i' |x_i|$ in the RMS norm with the transformed tolerances of
/// RADAU5, $\mathrm{rtol}' = 0.1\,\mathrm{rtol}^{2/3}$ and
/// $\mathrm{atol}' = \mathrm{rtol}'\,\mathrm{atol}/\mathrm{rtol}$, chosen by Hairer & Wanner so
/// that the *global* error is of the order of `rtol` (measured in `tests/solver_convergence.rs`:
/// slope 0.82–0.93, error 0.06–1.1 rtol for rtol = 1e-4 … 1e-10). Over many periods of a lightly
/// damped oscillation the global error grows with the number of periods: 320 periods of the
/// 40-state chain's top mode end at 35 rtol (= 3.5 rtol'), so choose rtol accordingly. Dense
/// output and events are accurate to about rtol', not rtol. On very stiff forced problems
/// (Prothero–Robinson, |hλ| ≫ 1) the estimate sees only part of the order-reduced error
/// (stage order 3): errors up to ~30 rtol were measured there at rtol ≤ 1e-8.
///
/// The keep-h band [1.0, 1.2] is RADAU5's default; Hairer suggests [0.99, 2] for large systems
/// (on the 40-state chain: 25 % less time, half the LU factorisations, 13 % more steps).
///
/// # Examples
///
/// ```
/// use torvib::solver::{Radau5Options, Tolerance};
/// let opts = Radau5Options {
///     rtol: 1e-6.into(),
///     atol: Tolerance::Vector(vec![1e-9, 1e-9, 1e-6, 1e-6]),
///     max_steps: 10_000,
///     ..Default::default()
/// };
/// assert_eq!(opts.safety, 0.9);
/// ```
///
/// # References
///
/// E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996,
/// §IV.8 (step size control, Newton stopping rule, parameters of RADAU5).
#[derive(Debug, Clone, PartialEq)]
pub struct Radau5Options {
    /// Relative tolerance (dimensionless), > 0. Default 1e-6.
    pub rtol: Tolerance,
    /// Absolute tolerance, in the unit of each state, > 0. Default 1e-8.
    pub atol: Tolerance,
    /// Initial step size, s. `None`: estimated from $f(t_0, x_0)$ (E = I) or 1e-6 (E ≠ I).
    pub h0: Option<f64>,
    /// Largest step size, s. Default ∞.
    pub hmax: f64,
    /// Step attempts allowed per `integrate` / `solve_dense` / `step` call (a long run may be
    /// continued with another call). Default 100 000.
    pub max_steps: usize,
    /// Step attempts allowed over the solver's whole life, every call together, so that a run made of many
    /// short calls (an event loop) is bounded too; spent: [`SolverError::StepBudget`]. Default `None` (only
    /// `max_steps` per call).
    pub step_budget: Option<usize>,
    /// Wall-clock time allowed from the solver's creation, checked before every step attempt: a run whose
    /// steps turn out far dearer than planned ends instead of hanging; spent: [`SolverError::WallTimeBudget`].
    /// Default `None`.
    pub wall_time_budget: Option<Duration>,
    /// Newton iterations per step before the step is retried with h/2. Default 7.
    pub max_newton_iter: usize,
    /// Newton stopping tolerance relative to the error tolerance (`None`:
    /// $\max(10u/\mathrm{rtol}', \min(0.03, \sqrt{\mathrm{rtol}'}))$ as in RADAU5).
    pub newton_tol: Option<f64>,
    /// Safety factor of the step size prediction, in (0.001, 1). Default 0.9.
    pub safety: f64,
    /// Jacobian is recomputed after a step whose Newton contraction rate exceeds this. Default
    /// 0.001 (cheap Jacobians); use ~0.1 when Jacobian evaluations are expensive.
    pub jac_reuse_theta: f64,
    /// The step size (and LU) is kept when $h_{new}/h \in$ [`keep_h_low`, `keep_h_high`].
    /// Defaults 1.0 and 1.2.
    pub keep_h_low: f64,
    /// Upper end of the keep-h band, ≥ 1.
    pub keep_h_high: f64,
    /// Smallest step size ratio $h_{new}/h$ per step. Default 0.2.
    pub fac_min: f64,
    /// Largest step size ratio $h_{new}/h$ per step. Default 8.
    pub fac_max: f64,
    /// Gustafsson's predictive step size controller (otherwise the classical one). Default true.
    pub predictive_controller: bool,
    /// Start each Newton iteration from zero instead of the extrapolated collocation polynomial.
    pub zero_start: bool,
    /// Linear algebra path. Default `Auto { dense_max: 12 }`.
    pub linear_solver: LinearSolver,
    /// [`solve_dense`](super::Radau5::solve_dense) / [`solve`](super::solve): end a step exactly
    /// at every output time (full step accuracy, ~rtol) instead of evaluating the dense output
    /// there (accuracy of the local error estimate, i.e. of $\mathrm{rtol}'$, up to ~20× worse
    /// than rtol at tight tolerances). Default false.
    pub stop_at_outputs: bool,
    /// Integrate with this constant step size, s, without error control (for convergence
    /// studies). A Newton failure then is an error. Default `None`.
    pub fixed_step: Option<f64>,
}

impl Default for Radau5Options {
    fn default() -> Self {
        Self {
            rtol: Tolerance::Scalar(1e-6),
            atol: Tolerance::Scalar(1e-8),
            h0: None,
            hmax: f64::INFINITY,
            max_steps: 100_000,
            step_budget: None,
            wall_time_budget: None,
            max_newton_iter: 7,
            newton_tol: None,
            safety: 0.9,
            jac_reuse_theta: 0.001,
            keep_h_low: 1.0,
            keep_h_high: 1.2,
            fac_min: 0.2,
            fac_max: 8.0,
            predictive_controller: true,
            zero_start: false,
            linear_solver: LinearSolver::default(),
            stop_at_outputs: false,
            fixed_step: None,
        }
    }
}

/// Unit round-off used in the step size and Newton criteria (RADAU5 uses 1e-16).
pub(crate) const UROUND: f64 = 1e-16;

/// Options after validation, with the internal (transformed) tolerances.
#[derive(Debug, Clone)]
pub(crate) struct Checked {
    pub rtol: Vec<f64>,
    pub atol: Vec<f64>,
    pub fnewt: f64,
}

fn bad(name: &'static str, value: f64, reason: &'static str) -> SolverError {
    SolverError::InvalidOption { name, value, reason }
}

impl Radau5Options {
    /// Validates all fields for a system of `n` states and computes the internal tolerances.
    pub(crate) fn check(&self, n: usize) -> Result<Checked, SolverError> {
        self.rtol.check("rtol", n, false)?;
        self.atol.check("atol", n, false)?;
        if let Some(h0) = self.h0
            && !(h0.is_finite() && h0 > 0.0)
        {
            return Err(bad("h0", h0, "must be finite and > 0"));
        }
        if self.hmax.is_nan() || self.hmax <= 0.0 {
            return Err(bad("hmax", self.hmax, "must be > 0"));
        }
        if self.max_steps == 0 {
            return Err(bad("max_steps", 0.0, "must be >= 1"));
        }
        if self.step_budget == Some(0) {
            return Err(bad("step_budget", 0.0, "must be >= 1"));
        }
        if let Some(w) = self.wall_time_budget
            && w.is_zero()
        {
            return Err(bad("wall_time_budget", 0.0, "must be > 0 s"));
        }
        if self.max_newton_iter == 0 {
            return Err(bad("max_newton_iter", 0.0, "must be >= 1"));
        }
        if !(self.safety > 0.001 && self.safety < 1.0) {
            return Err(bad("safety", self.safety, "must lie in (0.001, 1)"));
        }
        if !(self.jac_reuse_theta.is_finite() && self.jac_reuse_theta < 1.0) {
            return Err(bad("jac_reuse_theta", self.jac_reuse_theta, "must be < 1"));
        }
        if !(self.keep_h_low > 0.0 && self.keep_h_low <= 1.0) {
            return Err(bad("keep_h_low", self.keep_h_low, "must lie in (0, 1]"));
        }
        if !(self.keep_h_high >= 1.0 && self.keep_h_high.is_finite()) {
            return Err(bad("keep_h_high", self.keep_h_high, "must be finite and >= 1"));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return Err(bad("fac_min", self.fac_min, "must lie in (0, 1]"));
        }
        if !(self.fac_max >= 1.0 && self.fac_max.is_finite()) {
            return Err(bad("fac_max", self.fac_max, "must be finite and >= 1"));
        }
        if let Some(h) = self.fixed_step
            && !(h.is_finite() && h > 0.0)
        {
            return Err(bad("fixed_step", h, "must be finite and > 0"));
        }
        let mut rtol = Vec::with_capacity(n);
        let mut atol = Vec::with_capacity(n);
        for i in 0..n {
            let r = self.rtol.get(i);
            if r <= 10.0 * UROUND {
                return Err(bad("rtol", r, "must exceed 1e-15"));
            }
            // RADAU5's transformation: the order-3 error estimate is asked for 0.1 rtol^(2/3)
            // so that the order-5 global error comes out near rtol.
            let rt = 0.1 * r.powf(2.0 / 3.0);
            rtol.push(rt);
            atol.push(rt * self.atol.get(i) / r);
        }
        let tolst = rtol.first().copied().unwrap_or(1e-6);
        let fnewt = match self.newton_tol {
            Some(v) => {
                if !(v.is_finite() && v > UROUND / tolst) {
                    return Err(bad("newton_tol", v, "must be finite and > 1e-16/rtol'"));
                }
                v
            }
            None => (10.0 * UROUND / tolst).max(0.03f64.min(tolst.sqrt())),
        };
        Ok(Checked { rtol, atol, fnewt })
    }
}
