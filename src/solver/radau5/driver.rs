//! The stepping API of [`Radau5`]: single steps with event location, integration to an end
//! time with a per-step callback, output at requested times, and the recomputation of a step up
//! to a terminal event.

use std::ops::ControlFlow;

use super::Radau5;
use crate::solver::error::SolverError;
use crate::solver::events::{self, Event};
use crate::solver::problem::OdeSystem;
use crate::solver::solution::{Solution, StepOutcome, StepView, Stop};

impl Radau5 {
    /// Takes one accepted step, not beyond `t_stop`, and locates events in it.
    ///
    /// # Input
    ///
    /// * `sys` — the system.
    /// * `t_stop` — the step is shortened to end exactly here if it would pass it, s.
    ///
    /// # Output
    ///
    /// The step's time span and terminal event, if any. On a terminal event the step is
    /// recomputed from its start up to the event (so the state there has full step accuracy,
    /// not dense-output accuracy) and the solver stops there; the next call continues from
    /// there with the step size kept.
    pub fn step(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<StepOutcome, SolverError> {
        self.step_base = self.stats.n_steps;
        self.step_inner(sys, t_stop)
    }

    fn step_inner(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<StepOutcome, SolverError> {
        if t_stop.is_nan() {
            return Err(SolverError::NonFiniteInput { what: "t_stop", index: 0, value: t_stop });
        }
        if t_stop <= self.t {
            return Err(SolverError::InvalidTimeSpan { t: self.t, t_end: t_stop });
        }
        if sys.nstates() != self.n {
            return Err(SolverError::DimensionMismatch { what: "sys.nstates()", expected: self.n, got: sys.nstates() });
        }
        if self.needs_refresh {
            self.refresh(sys)?;
        }
        if !self.events.initialized || self.events.count() != sys.n_events() {
            self.events.init(sys, self.t, &self.y, &mut self.stats);
        }
        let t_prev = self.t;
        let with_events = self.events.count() > 0;
        if with_events {
            // the step may have to be redone up to a terminal event
            self.y_start.copy_from_slice(&self.y);
            self.f0_start.copy_from_slice(&self.f0);
        }
        let reached = self.advance(sys, t_stop)?;
        self.step_events.clear();
        let mut terminal = None;
        if with_events {
            sys.events(self.t, &self.y, &mut self.events.g_new);
            self.stats.n_event_evals += 1;
            self.events.locate(sys, &self.dense, &mut self.stats, &mut self.step_events)?;
            if let Some(p) = self.step_events.iter().position(|e| e.terminal) {
                let t_ev = self.step_events[p].t;
                // keep the events up to the terminal one (and simultaneous ones)
                let keep = self.step_events.iter().take_while(|e| e.t <= t_ev).count();
                self.step_events.truncate(keep);
                let ev = self.step_events[p].clone();
                let ev = self.redo_to_event(sys, t_prev, ev)?;
                self.step_events[p] = ev.clone();
                terminal = Some(ev);
            } else {
                std::mem::swap(&mut self.events.g_prev, &mut self.events.g_new);
            }
        }
        Ok(StepOutcome { t_prev, t: self.t, reached_stop: terminal.is_none() && reached, terminal })
    }

    /// Integrates to `t_end`, calling `on_step` after every accepted step.
    ///
    /// # Input
    ///
    /// * `t_end` — end time, ≥ current time, s.
    /// * `on_step` — sees each accepted step ([`StepView`]: step span, state, dense output,
    ///   events) and may stop the run with `ControlFlow::Break(())`.
    ///
    /// # Output
    ///
    /// [`Stop::Reached`] at `t_end` (the last step is shortened to end exactly there),
    /// [`Stop::Event`] at a terminal event, or [`Stop::Interrupted`].
    ///
    /// # Examples
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// use torvib::solver::{FnSystem, Radau5, Radau5Options};
    /// let mut sys = FnSystem::new(2, |_t: f64, x: &[f64], f: &mut [f64]| {
    ///     f[0] = x[1];
    ///     f[1] = -x[0];
    /// });
    /// let mut s = Radau5::new(&sys, 0.0, &[1.0, 0.0], Radau5Options::default()).unwrap();
    /// let mut steps = 0;
    /// s.integrate(&mut sys, 6.0, |_| { steps += 1; ControlFlow::Continue(()) }).unwrap();
    /// assert_eq!(steps, s.stats().n_accepted);
    /// ```
    pub fn integrate<F>(&mut self, sys: &mut dyn OdeSystem, t_end: f64, mut on_step: F) -> Result<Stop, SolverError>
    where
        F: FnMut(&StepView<'_>) -> ControlFlow<()>,
    {
        if !t_end.is_finite() {
            return Err(SolverError::NonFiniteInput { what: "t_end", index: 0, value: t_end });
        }
        if t_end < self.t {
            return Err(SolverError::InvalidTimeSpan { t: self.t, t_end });
        }
        self.step_base = self.stats.n_steps;
        while self.t < t_end {
            let out = self.step_inner(sys, t_end)?;
            if on_step(&StepView::new(self)).is_break() {
                return Ok(Stop::Interrupted);
            }
            if let Some(ev) = out.terminal {
                return Ok(Stop::Event(ev));
            }
        }
        Ok(Stop::Reached)
    }

    /// Integrates through the sorted output times `t_eval` and returns the dense output there.
    ///
    /// # Input
    ///
    /// * `t_eval` — non-decreasing times ≥ the current time, s. Unless
    ///   [`stop_at_outputs`](crate::solver::Radau5Options::stop_at_outputs) is set, steps are not shortened to
    ///   hit them (except the last one): values come from the collocation polynomial.
    ///
    /// # Output
    ///
    /// A [`Solution`]; on a terminal event it holds the outputs up to the event and
    /// `stop = Stop::Event(..)`, and the solver can be resumed with another call.
    pub fn solve_dense(&mut self, sys: &mut dyn OdeSystem, t_eval: &[f64]) -> Result<Solution, SolverError> {
        let mut prev = self.t;
        for (index, &v) in t_eval.iter().enumerate() {
            if v.is_nan() || v < prev {
                return Err(SolverError::InvalidOutputTimes { index, value: v, t: self.t });
            }
            prev = v;
        }
        let mut ts = Vec::new();
        let mut xs = Vec::new();
        let mut events = Vec::new();
        let mut next = 0;
        while next < t_eval.len() && t_eval[next] == self.t {
            ts.push(self.t);
            xs.push(self.y.clone());
            next += 1;
        }
        let Some(&t_end) = t_eval.last() else {
            return Ok(Solution { t: ts, x: xs, events, stop: Stop::Reached, stats: self.stats });
        };
        let n = self.n;
        let mut stop = Stop::Reached;
        while next < t_eval.len() {
            let target = if self.opts.stop_at_outputs { t_eval[next] } else { t_end };
            stop = self.integrate(sys, target, |step| {
                events.extend_from_slice(step.events());
                while next < t_eval.len() && t_eval[next] <= step.t() {
                    let mut x = vec![0.0; n];
                    if step.interpolate(t_eval[next], &mut x).is_err() {
                        // cannot happen: t_eval[next] lies in the step; keep the end state
                        x.copy_from_slice(step.x());
                    }
                    ts.push(t_eval[next]);
                    xs.push(x);
                    next += 1;
                }
                ControlFlow::Continue(())
            })?;
            if stop != Stop::Reached {
                break;
            }
            // repeated output times equal to the current time
            while next < t_eval.len() && t_eval[next] == self.t {
                ts.push(self.t);
                xs.push(self.y.clone());
                next += 1;
            }
        }
        Ok(Solution { t: ts, x: xs, events, stop, stats: self.stats })
    }
}

impl Radau5 {
    /// Recomputes the last step from its start up to a terminal event, so that the state at
    /// the event has full step accuracy instead of dense-output accuracy, and refines the event
    /// time on the new step's polynomial (near its end, where it is most accurate) until the
    /// accurate state lies on the post-crossing side (at most 3 passes).
    fn redo_to_event(&mut self, sys: &mut dyn OdeSystem, t_start: f64, mut ev: Event) -> Result<Event, SolverError> {
        let t_first = self.t;
        let (k, dir) = (ev.index, ev.direction);
        let mut target = ev.t;
        for pass in 0..3 {
            self.t = t_start;
            self.y.copy_from_slice(&self.y_start);
            self.f0.copy_from_slice(&self.f0_start);
            self.update_scal();
            // the polynomial of the discarded step still passes through (t_start, y_start): it
            // is the Newton predictor of the recomputed step
            while self.t < target {
                self.advance(sys, target)?;
            }
            sys.events(self.t, &self.y, &mut self.events.g_new);
            self.stats.n_event_evals += 1;
            if events::after(self.events.g_new[k], dir) {
                break;
            }
            let span = (self.t, t_first.max(self.t + (self.t - t_start)));
            match self.events.refine(sys, &self.dense, k, dir, span, &mut self.stats) {
                Some(t) if pass < 2 && t > self.t => target = t,
                _ => {
                    self.events.mask = Some((k, dir));
                    break;
                }
            }
        }
        ev.t = self.t;
        ev.x.copy_from_slice(&self.y);
        // re-read events with the (possibly switched) model before the next step
        self.system_changed();
        Ok(ev)
    }
}
