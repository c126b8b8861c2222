//! Errors of the implicit solver.
//!
//! Every failure is reported with the values that caused it, so that a caller (or a log) can tell
//! a bad input from a problem the method cannot solve to the requested tolerance. The solver never
//! returns a number it could not certify against the tolerance: it returns one of these instead.

use thiserror::Error;

/// Everything that can go wrong when setting up or running the solver.
///
/// # Examples
///
/// ```
/// use torvib::solver::{FnSystem, Radau5, Radau5Options, SolverError};
/// let sys = FnSystem::new(1, |_t: f64, x: &[f64], f: &mut [f64]| f[0] = -x[0]);
/// let err = Radau5::new(&sys, 0.0, &[1.0, 2.0], Radau5Options::default()).unwrap_err();
/// assert!(matches!(err, SolverError::DimensionMismatch { expected: 1, got: 2, .. }));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolverError {
    /// A vector has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// The length the system requires.
        expected: usize,
        /// The length given.
        got: usize,
    },

    /// An input value is NaN or infinite.
    #[error("{what}[{index}] = {value} is not finite")]
    NonFiniteInput {
        /// Which input.
        what: &'static str,
        /// Component index (0 for scalars).
        index: usize,
        /// The offending value.
        value: f64,
    },

    /// An option is out of its admissible range.
    #[error("option {name} = {value} is invalid: {reason}")]
    InvalidOption {
        /// Option field name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is required.
        reason: &'static str,
    },

    /// The requested end time lies before the current time (only forward integration is supported).
    #[error("end time {t_end} lies before the current time {t}")]
    InvalidTimeSpan {
        /// Current time of the solver, s.
        t: f64,
        /// Requested end time, s.
        t_end: f64,
    },

    /// Requested output times are not sorted or lie before the current time.
    #[error("output time t_eval[{index}] = {value} is not sorted or lies before t = {t}")]
    InvalidOutputTimes {
        /// Index into `t_eval`.
        index: usize,
        /// The offending time, s.
        value: f64,
        /// Current time of the solver, s.
        t: f64,
    },

    /// A sparsity pattern entry is out of range or repeated.
    #[error("sparsity pattern entry {index} = ({row}, {col}) is {reason} (n = {n})")]
    InvalidPattern {
        /// Entry index.
        index: usize,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// System size.
        n: usize,
        /// "out of range" or "a duplicate".
        reason: &'static str,
    },

    /// The right-hand side returned NaN or infinity at the initial point.
    #[error("right-hand side component {index} is not finite at t = {t}")]
    NonFiniteRhs {
        /// Time of the evaluation, s.
        t: f64,
        /// Component index.
        index: usize,
    },

    /// The step size fell below the resolution of t: the tolerance cannot be met here.
    #[error("step size too small at t = {t}: h = {h} (tolerance cannot be met)")]
    StepSizeTooSmall {
        /// Time reached, s.
        t: f64,
        /// Rejected step size, s.
        h: f64,
    },

    /// More steps than `max_steps` were needed.
    #[error("too many steps: {max_steps} steps taken and t = {t} reached")]
    TooManySteps {
        /// Time reached, s.
        t: f64,
        /// The limit that was hit.
        max_steps: usize,
    },

    /// The step budget over the solver's life ([`Radau5Options::step_budget`]) was spent.
    ///
    /// [`Radau5Options::step_budget`]: crate::solver::Radau5Options::step_budget
    #[error("step budget spent: {budget} step attempts taken, t = {t:.6} s reached")]
    StepBudget {
        /// Time reached, s.
        t: f64,
        /// The budget that was spent (step attempts).
        budget: usize,
    },

    /// The wall-clock budget ([`Radau5Options::wall_time_budget`]) was spent.
    ///
    /// [`Radau5Options::wall_time_budget`]: crate::solver::Radau5Options::wall_time_budget
    #[error("wall-clock budget spent: {elapsed:.2} s of {budget} s, t = {t:.6} s reached")]
    WallTimeBudget {
        /// Time reached, s.
        t: f64,
        /// Wall-clock time since the solver's creation, s.
        elapsed: f64,
        /// The budget, s.
        budget: f64,
    },

    /// The iteration matrix was singular repeatedly (5 times), even after halving the step.
    #[error("iteration matrix repeatedly singular at t = {t} (h = {h}, {count} singular factorizations)")]
    SingularMatrix {
        /// Time reached, s.
        t: f64,
        /// Last step size tried, s.
        h: f64,
        /// Number of singular factorizations so far.
        count: usize,
    },

    /// The simplified Newton iteration failed repeatedly (or, with a fixed step, once).
    #[error("Newton iteration diverged at t = {t} (h = {h}, {failures} consecutive failures)")]
    NewtonDivergence {
        /// Time reached, s.
        t: f64,
        /// Last step size tried, s.
        h: f64,
        /// Consecutive failures at this time.
        failures: usize,
    },

    /// An event function returned NaN or the root could not be bracketed.
    #[error("event {index} could not be located in [{t_left}, {t_right}]: {reason}")]
    EventLocation {
        /// Event index.
        index: usize,
        /// Left end of the step, s.
        t_left: f64,
        /// Right end of the step, s.
        t_right: f64,
        /// What went wrong.
        reason: &'static str,
    },

    /// `interpolate` was asked for a time outside the last step.
    #[error("t = {t} is outside the last step [{t_left}, {t_right}]")]
    OutsideLastStep {
        /// Requested time, s.
        t: f64,
        /// Start of the last accepted step, s.
        t_left: f64,
        /// End of the last accepted step, s.
        t_right: f64,
    },
}
