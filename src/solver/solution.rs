//! What the stepping API returns: step outcomes, stop reasons, the per-step view given to
//! callbacks, and the [`Solution`] of [`solve`] / [`Radau5::solve_dense`].

use super::error::SolverError;
use super::events::Event;
use super::options::Radau5Options;
use super::problem::OdeSystem;
use super::radau5::Radau5;
use super::stats::SolverStats;

/// What the last [`Radau5::step`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOutcome {
    /// Start of the step, s.
    pub t_prev: f64,
    /// End of the step (the event time for a terminal event), s.
    pub t: f64,
    /// The step ended exactly at the requested `t_stop`.
    pub reached_stop: bool,
    /// The terminal event that ended the step, if any.
    pub terminal: Option<Event>,
}

/// Why [`Radau5::integrate`] returned.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The end time was reached.
    Reached,
    /// A terminal event stopped the integration (the solver state is at the event).
    Event(Event),
    /// The step callback returned `ControlFlow::Break`.
    Interrupted,
}

/// Read-only view of the solver after an accepted step, passed to the
/// [`Radau5::integrate`] callback.
pub struct StepView<'a> {
    solver: &'a Radau5,
}

impl<'a> StepView<'a> {
    pub(crate) fn new(solver: &'a Radau5) -> Self {
        Self { solver }
    }
    /// Start of the step, s.
    pub fn t_prev(&self) -> f64 {
        self.solver.t_prev()
    }
    /// End of the step, s.
    pub fn t(&self) -> f64 {
        self.solver.t()
    }
    /// State at the end of the step.
    pub fn x(&self) -> &[f64] {
        self.solver.x()
    }
    /// Dense output inside the step, see [`Radau5::interpolate`].
    pub fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), SolverError> {
        self.solver.interpolate(t, out)
    }
    /// Events located in this step (non-terminal ones, and the terminal one last).
    pub fn events(&self) -> &[Event] {
        self.solver.step_events()
    }
    /// Work counters so far.
    pub fn stats(&self) -> &SolverStats {
        self.solver.stats()
    }
}

/// Output of [`Radau5::solve_dense`] and [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Output times reached, s (a prefix of `t_eval` if a terminal event stopped the run).
    pub t: Vec<f64>,
    /// States at `t`.
    pub x: Vec<Vec<f64>>,
    /// All events located, in time order.
    pub events: Vec<Event>,
    /// Why the integration stopped.
    pub stop: Stop,
    /// Work counters.
    pub stats: SolverStats,
}

/// Integrates `sys` from $(t_0, x_0)$ through the output times `t_eval` with a new [`Radau5`].
///
/// # Input
///
/// * `t0`, `x0` — initial time (s) and state.
/// * `t_eval` — sorted output times ≥ `t0`, s; the integration ends at the last one.
/// * `options` — see [`Radau5Options`].
///
/// # Output
///
/// The [`Solution`] (states at `t_eval`, events, stop reason, statistics) or the first error.
///
/// # Examples
///
/// ```
/// use torvib::solver::{solve, FnSystem, Radau5Options};
/// // Van der Pol, mu = 10
/// let mut vdp = FnSystem::new(2, |_t: f64, x: &[f64], f: &mut [f64]| {
///     f[0] = x[1];
///     f[1] = 10.0 * (1.0 - x[0] * x[0]) * x[1] - x[0];
/// });
/// let sol = solve(&mut vdp, 0.0, &[2.0, 0.0], &[1.0, 2.0], Radau5Options::default()).unwrap();
/// assert_eq!(sol.t, vec![1.0, 2.0]);
/// assert_eq!(sol.stats.n_steps, sol.stats.n_accepted + sol.stats.n_rejected);
/// ```
///
/// # References
///
/// E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., §IV.8.
pub fn solve(
    sys: &mut dyn OdeSystem,
    t0: f64,
    x0: &[f64],
    t_eval: &[f64],
    options: Radau5Options,
) -> Result<Solution, SolverError> {
    let mut solver = Radau5::new(sys, t0, x0, options)?;
    solver.solve_dense(sys, t_eval)
}
