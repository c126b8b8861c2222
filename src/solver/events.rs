//! Event location: roots of user functions $g_k(t, x(t))$ found on the dense output.
//!
//! After every accepted step $[t_n, t_{n+1}]$ the event functions are evaluated at the step end.
//! A sign change of $g_k$ in the admitted direction brackets a root, which is then found with
//! Brent's method (`roots::find_root_brent`) on $\varphi(\tau) = g_k(\tau, u(\tau))$, $u$ being the
//! collocation polynomial of the step, to a time tolerance of a few ulps of $t$. The reported time
//! is moved, if needed, to the side of the root where $g_k$ already has its new sign, so that
//! resuming from an event never finds the same root again.

use roots::{Convergency, find_root_brent};

use super::dense_output::DenseOutput;
use super::error::SolverError;
use super::problem::OdeSystem;
use super::stats::SolverStats;

/// Which sign changes of $g_k$ count as an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EventDirection {
    /// $g_k$ goes from negative to non-negative.
    Rising,
    /// $g_k$ goes from positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Both,
}

/// How an event function is treated.
///
/// # Examples
///
/// ```
/// use torvib::solver::{EventDirection, EventSpec};
/// // contact of a twist limiter: stop so that the model can switch to the contact mode
/// let contact = EventSpec { direction: EventDirection::Rising, terminal: true };
/// assert!(contact.terminal);
/// assert_eq!(EventSpec::default().direction, EventDirection::Both);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EventSpec {
    /// Admitted direction of the sign change.
    pub direction: EventDirection,
    /// Stop the integration exactly at the event.
    pub terminal: bool,
}

/// A located event.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Index k of the event function.
    pub index: usize,
    /// Event time, s.
    pub t: f64,
    /// State at the event: for a terminal event the end state of the recomputed step (full
    /// accuracy), otherwise the dense output (accuracy ~ rtol', see `Radau5::interpolate`).
    pub x: Vec<f64>,
    /// `Rising` or `Falling`: the sign change that occurred.
    pub direction: EventDirection,
    /// Whether the integration stopped here.
    pub terminal: bool,
}

/// Event bookkeeping of the solver.
#[derive(Debug, Clone, Default)]
pub(crate) struct EventState {
    pub specs: Vec<EventSpec>,
    /// $g$ at the start of the current step.
    pub g_prev: Vec<f64>,
    pub g_new: Vec<f64>,
    g_tmp: Vec<f64>,
    x_tmp: Vec<f64>,
    pub initialized: bool,
    /// Terminal event just handled whose accurate state is still (by round-off) on the
    /// pre-crossing side: start it from "g = 0" at the next initialisation.
    pub mask: Option<(usize, EventDirection)>,
}

/// Brent stopping rule: the bracket is narrower than `tol` (time, absolute) or g is exactly 0.
struct TimeTol {
    tol: f64,
    max_iter: usize,
}

impl Convergency<f64> for TimeTol {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= self.tol
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= self.max_iter
    }
}

fn crossing(g0: f64, g1: f64, dir: EventDirection) -> Option<EventDirection> {
    let rising = g0 < 0.0 && g1 >= 0.0;
    let falling = g0 > 0.0 && g1 <= 0.0;
    match dir {
        EventDirection::Rising if rising => Some(EventDirection::Rising),
        EventDirection::Falling if falling => Some(EventDirection::Falling),
        EventDirection::Both if rising => Some(EventDirection::Rising),
        EventDirection::Both if falling => Some(EventDirection::Falling),
        _ => None,
    }
}

/// Whether g has its post-crossing sign.
pub(crate) fn after(g: f64, dir: EventDirection) -> bool {
    match dir {
        EventDirection::Rising => g >= 0.0,
        _ => g <= 0.0,
    }
}

impl EventState {
    /// Reads the specifications and evaluates g at the current point.
    pub fn init(&mut self, sys: &mut dyn OdeSystem, t: f64, x: &[f64], stats: &mut SolverStats) {
        let m = sys.n_events();
        self.specs = (0..m).map(|k| sys.event_spec(k)).collect();
        self.g_prev = vec![0.0; m];
        self.g_new = vec![0.0; m];
        self.g_tmp = vec![0.0; m];
        self.x_tmp = vec![0.0; x.len()];
        if m > 0 {
            sys.events(t, x, &mut self.g_prev);
            stats.n_event_evals += 1;
        }
        if let Some((k, dir)) = self.mask.take()
            && k < m
            && !after(self.g_prev[k], dir)
        {
            // the zero-start rule then takes the sign just inside the next step
            self.g_prev[k] = 0.0;
        }
        self.initialized = true;
    }

    /// Root of event `k` on `dense` in [a, b], where g(a) has the pre-crossing and g(b) the
    /// post-crossing sign for `dir` (b may lie beyond the step: the cubic is extrapolated a
    /// little). `None` if [a, b] does not bracket a crossing.
    pub fn refine(
        &mut self,
        sys: &mut dyn OdeSystem,
        dense: &DenseOutput,
        k: usize,
        dir: EventDirection,
        (a, b): (f64, f64),
        stats: &mut SolverStats,
    ) -> Option<f64> {
        let (x_tmp, g_tmp) = (&mut self.x_tmp, &mut self.g_tmp);
        let mut evals = 0usize;
        let mut phi = |tau: f64| -> f64 {
            dense.eval(tau, x_tmp);
            sys.events(tau, x_tmp, g_tmp);
            evals += 1;
            g_tmp[k]
        };
        let (ga, gb) = (phi(a), phi(b));
        let t = if !after(ga, dir) && after(gb, dir) && !ga.is_nan() {
            let tol = 4.0 * f64::EPSILON * a.abs().max(b.abs()) + 1e-15 * (b - a);
            Some(root_in(&mut phi, a, b, gb, dir, tol))
        } else {
            None
        };
        stats.n_event_evals += evals;
        t
    }

    pub fn count(&self) -> usize {
        self.specs.len()
    }

    /// Finds all events in the step covered by `dense` (g_new must hold g at the step end).
    /// Appends them to `found` in time order.
    pub fn locate(
        &mut self,
        sys: &mut dyn OdeSystem,
        dense: &DenseOutput,
        stats: &mut SolverStats,
        found: &mut Vec<Event>,
    ) -> Result<(), SolverError> {
        let (a, b) = (dense.t_left, dense.t_right);
        let start = found.len();
        for k in 0..self.specs.len() {
            let spec = self.specs[k];
            let (mut g0, g1) = (self.g_prev[k], self.g_new[k]);
            if g0.is_nan() || g1.is_nan() {
                return Err(SolverError::EventLocation {
                    index: k,
                    t_left: a,
                    t_right: b,
                    reason: "event function is NaN",
                });
            }
            let (x_tmp, g_tmp) = (&mut self.x_tmp, &mut self.g_tmp);
            let mut evals = 0usize;
            let mut phi = |tau: f64| -> f64 {
                dense.eval(tau, x_tmp);
                sys.events(tau, x_tmp, g_tmp);
                evals += 1;
                g_tmp[k]
            };
            let tol = 4.0 * f64::EPSILON * a.abs().max(b.abs()) + 1e-15 * (b - a);
            // g = 0 at the step start (start, resume or set_state on a root): take the sign with
            // which g leaves zero, just inside the step, so a crossing later in the step counts
            let mut left = a;
            if g0 == 0.0 && g1 != 0.0 {
                left = a + (1e-9 * (b - a)).max(2.0 * tol);
                if left < b {
                    g0 = phi(left);
                }
            }
            let Some(dir) = crossing(g0, g1, spec.direction) else {
                stats.n_event_evals += evals;
                continue;
            };
            let t_ev = root_in(&mut phi, left, b, g1, dir, tol);
            stats.n_event_evals += evals;
            stats.n_events += 1;
            let mut x = vec![0.0; self.x_tmp.len()];
            dense.eval(t_ev, &mut x);
            found.push(Event { index: k, t: t_ev, x, direction: dir, terminal: spec.terminal });
        }
        found[start..].sort_by(|p, q| p.t.total_cmp(&q.t).then(p.index.cmp(&q.index)));
        Ok(())
    }
}

/// Brent on [a, b] (g(b) = `gb` post-crossing), then moved to the post-crossing side of the
/// root (at most to b, where the sign is known).
fn root_in(phi: &mut impl FnMut(f64) -> f64, a: f64, b: f64, gb: f64, dir: EventDirection, tol: f64) -> f64 {
    let mut conv = TimeTol { tol, max_iter: 200 };
    let mut t_ev = if gb == 0.0 {
        b
    } else {
        match find_root_brent(a, b, &mut *phi, &mut conv) {
            Ok(r) => r.clamp(a, b),
            Err(_) => bisect(a, b, phi, dir, tol),
        }
    };
    if !after(phi(t_ev), dir) {
        let mut d = tol.max(f64::EPSILON * t_ev.abs());
        loop {
            let cand = (t_ev + d).min(b);
            if cand >= b || after(phi(cand), dir) {
                t_ev = cand;
                break;
            }
            d *= 2.0;
        }
    }
    t_ev
}

/// Fallback if Brent fails: plain bisection keeping the bracket.
fn bisect(mut a: f64, mut b: f64, phi: &mut impl FnMut(f64) -> f64, dir: EventDirection, tol: f64) -> f64 {
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let m = 0.5 * (a + b);
        if after(phi(m), dir) {
            b = m;
        } else {
            a = m;
        }
    }
    b
}
