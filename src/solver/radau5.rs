//! The Radau IIA method of order 5 (three stages) with step size control, after Hairer & Wanner's
//! RADAU5.
//!
//! One step from $(t_n, x_n)$ with step size $h$ solves the collocation equations for the stage
//! increments $Z = (z_1, z_2, z_3)$, $z_i \approx x(t_n + c_i h) - x_n$:
//!
//! $$ (I_3 \otimes E)\,Z = h\,(A \otimes I_n)\,F(Z), \qquad
//!    F(Z)_i = f(t_n + c_i h,\; x_n + z_i), $$
//!
//! with $c = ((4-\sqrt6)/10,\ (4+\sqrt6)/10,\ 1)$ and $x_{n+1} = x_n + z_3$ (stiffly accurate).
//! The simplified Newton iteration uses one Jacobian $J \approx \partial f/\partial x(t_n, x_n)$.
//! $A^{-1}$ has one real eigenvalue $\hat\gamma$ and a complex pair $\hat\alpha \pm i\hat\beta$;
//! in the eigenbasis, $W = (T^{-1} \otimes I) Z$, the $3n$-dimensional linear system splits into
//!
//! $$ \Big(\frac{\hat\gamma}{h} E - J\Big)\,\Delta w_1 = r_1, \qquad
//!    \Big(\frac{\hat\alpha + i\hat\beta}{h} E - J\Big)(\Delta w_2 + i\,\Delta w_3) = r_2 + i r_3, $$
//!
//! one real and one complex n×n system (see [`linear_solver`](super::linear_solver)).
//! The error estimate is the filtered embedded estimate
//!
//! $$ \mathrm{err} = \Big(\frac{\hat\gamma}{h} E - J\Big)^{-1}
//!    \Big(f(t_n, x_n) + \frac{1}{h} E\,(e_1 z_1 + e_2 z_2 + e_3 z_3)\Big), $$
//!
//! $e = (-(13 + 7\sqrt6)/3,\ (-13 + 7\sqrt6)/3,\ -1/3)$, which behaves like $O(h^4)$ for
//! non-stiff components and stays bounded for stiff ones; after a rejected (or the first) step an
//! err ≥ 1 is re-filtered once with $f(t_n, x_n + \mathrm{err})$. The new step size is
//! $h\,\min(f_{max}, \max(f_{min}, \mathrm{fac}\,\mathrm{err}^{-1/4}))$ with the safety factor
//! $\mathrm{fac}$ lowered when Newton needed many iterations, combined with Gustafsson's
//! predictive controller. The Jacobian is reused while Newton contracts fast, and the LU
//! factors while $h$ changes by less than the keep-h band.
//!
//! # References
//!
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II. Stiff and
//! Differential-Algebraic Problems*, 2nd ed., Springer 1996, §IV.8 (implementation of implicit
//! Runge–Kutta methods: transformation, simplified Newton, stopping criterion, error estimation
//! (8.19)–(8.20), step size selection and Gustafsson's controller (8.21)–(8.25)); §IV.5 (Radau
//! IIA). K. Gustafsson, *Control-theoretic techniques for stepsize selection in implicit
//! Runge–Kutta methods*, ACM TOMS 20 (1994) 496–517.

use faer::c64;

use super::dense_output::DenseOutput;
use super::error::SolverError;
use super::events::{Event, EventState};
use super::jacobian::JacobianStore;
use super::linear_solver::{IterationMatrices, Layout, Singular};
use super::options::{Checked, LinearSolver, Radau5Options, UROUND};
use super::problem::{MassMatrix, OdeSystem, check_finite};
use super::sparsity::SparsityPattern;
use super::stats::SolverStats;

mod driver;

use super::tableau::*;

/// Consecutive Newton failures at one time before giving up with
/// [`SolverError::NewtonDivergence`].
const MAX_NEWTON_FAILURES: usize = 50;
/// Singular factorisations in a row before [`SolverError::SingularMatrix`] (RADAU5: 5).
const MAX_SINGULAR: usize = 5;

/// Why a Newton iteration was abandoned.
#[derive(Debug, Clone, Copy, PartialEq)]
enum NewtonFail {
    /// Contraction rate ≥ 0.99.
    Diverged,
    /// Not converged within the iteration limit.
    NotConverged,
    /// Converging, but too slowly: retry with h multiplied by this factor.
    Slow(f64),
    /// The right-hand side returned NaN or ∞.
    NonFinite,
    /// Finite right-hand side but non-finite solution: singular matrix.
    Singular,
}

/// Constant mass matrix as the solver stores it.
#[derive(Debug, Clone, PartialEq)]
struct Mass {
    pattern: SparsityPattern,
    values: Vec<f64>,
}

/// The Radau IIA (order 5) solver for $E\dot x = f(t, x)$.
///
/// The object holds the state $(t, x)$, the step size, the Jacobian and LU factors, the dense
/// output of the last step and the event state, so integration can be continued — after reaching
/// an end time, after a terminal event, or after [`set_state`](Self::set_state) — with all of it
/// reused where still valid. The system is passed to every call, so the caller may switch the
/// model's discrete mode between calls.
///
/// # Examples
///
/// ```
/// use torvib::solver::{FnSystem, Radau5, Radau5Options, Stop};
/// // stiff linear test equation x' = -1000 (x - cos t)
/// let mut sys = FnSystem::new(1, |t: f64, x: &[f64], f: &mut [f64]| f[0] = -1000.0 * (x[0] - t.cos()));
/// let mut solver = Radau5::new(&sys, 0.0, &[1.0], Radau5Options::default()).unwrap();
/// let stop = solver.integrate(&mut sys, 1.0, |_step| std::ops::ControlFlow::Continue(())).unwrap();
/// assert_eq!(stop, Stop::Reached);
/// assert_eq!(solver.t(), 1.0);
/// // exact solution approaches cos t + sin t / 1000 - ...
/// assert!((solver.x()[0] - 1f64.cos()).abs() < 1e-3);
/// ```
///
/// # References
///
/// E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996,
/// §IV.8 (RADAU5).
pub struct Radau5 {
    n: usize,
    opts: Radau5Options,
    tol: Checked,
    gamma: f64,
    alpha: f64,
    beta: f64,
    // state
    t: f64,
    y: Vec<f64>,
    f0: Vec<f64>,
    h: f64,
    h_set: bool,
    h_before_clip: f64,
    first: bool,
    restart: bool,
    reject: bool,
    needs_refresh: bool,
    faccon: f64,
    theta: f64,
    h_acc: f64,
    err_acc: f64,
    n_acc_ctrl: usize,
    n_sing: usize,
    scal: Vec<f64>,
    // Newton work
    z: [Vec<f64>; 3],
    w: [Vec<f64>; 3],
    fz: [Vec<f64>; 3],
    tmp: Vec<f64>,
    cwork: Vec<c64>,
    y_start: Vec<f64>,
    f0_start: Vec<f64>,
    // structure
    jac: JacobianStore,
    mass: Option<Mass>,
    lin: IterationMatrices,
    need_jac: bool,
    jac_fresh: bool,
    lu_h: Option<f64>,
    dense: DenseOutput,
    events: EventState,
    step_events: Vec<Event>,
    stats: SolverStats,
    /// `stats.n_steps` when the current `integrate`/`step` call started (for `max_steps`).
    step_base: usize,
    /// When the solver was created (for `wall_time_budget`).
    created: std::time::Instant,
}

impl Radau5 {
    /// Creates a solver at $(t_0, x_0)$.
    ///
    /// # Input
    ///
    /// * `sys` — the system (its Jacobian pattern and mass matrix are read here).
    /// * `t0` — initial time, s.
    /// * `x0` — initial state, length `sys.nstates()`, consistent with the algebraic equations
    ///   if E is singular.
    /// * `options` — see [`Radau5Options`].
    ///
    /// # Output
    ///
    /// The solver, or an error for a wrong length, a non-finite value, an invalid option or
    /// pattern. Nothing is evaluated yet.
    pub fn new(sys: &dyn OdeSystem, t0: f64, x0: &[f64], options: Radau5Options) -> Result<Self, SolverError> {
        let n = sys.nstates();
        if x0.len() != n {
            return Err(SolverError::DimensionMismatch { what: "x0", expected: n, got: x0.len() });
        }
        if !t0.is_finite() {
            return Err(SolverError::NonFiniteInput { what: "t0", index: 0, value: t0 });
        }
        check_finite("x0", x0)?;
        let tol = options.check(n)?;
        let (jac, mass, lin) = build_structure(sys, n, &options)?;
        let (gamma, alpha, beta) = eigen_a_inv();
        let h0 = options.h0.unwrap_or(0.0);
        Ok(Self {
            n,
            h: h0,
            h_set: options.h0.is_some(),
            opts: options,
            tol,
            gamma,
            alpha,
            beta,
            t: t0,
            y: x0.to_vec(),
            f0: vec![0.0; n],
            h_before_clip: 0.0,
            first: true,
            restart: true,
            reject: false,
            needs_refresh: true,
            faccon: 1.0,
            theta: 0.0,
            h_acc: 0.0,
            err_acc: 1e-2,
            n_acc_ctrl: 0,
            n_sing: 0,
            scal: vec![0.0; n],
            z: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            w: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            fz: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            tmp: vec![0.0; n],
            cwork: vec![c64::new(0.0, 0.0); n],
            y_start: vec![0.0; n],
            f0_start: vec![0.0; n],
            jac,
            mass,
            lin,
            need_jac: true,
            jac_fresh: false,
            lu_h: None,
            dense: DenseOutput::new(n),
            events: EventState::default(),
            step_events: Vec::new(),
            stats: SolverStats::default(),
            step_base: 0,
            created: std::time::Instant::now(),
        })
    }

    /// Current time, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn x(&self) -> &[f64] {
        &self.y
    }

    /// Step size the next step will try, s (0 before the first step if `h0` was not given).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Work counters since creation.
    pub fn stats(&self) -> &SolverStats {
        &self.stats
    }

    /// Whether the sparse LU path is in use (otherwise dense).
    pub fn uses_sparse_lu(&self) -> bool {
        self.lin.is_sparse()
    }

    /// Events located in the last step.
    pub fn step_events(&self) -> &[Event] {
        &self.step_events
    }

    /// Start of the last accepted step, s (equals [`t`](Self::t) before the first step).
    pub fn t_prev(&self) -> f64 {
        if self.dense.valid { self.dense.t_left } else { self.t }
    }

    /// Evaluates the dense output (collocation polynomial of the last step) at `t`.
    ///
    /// # Input
    ///
    /// * `t` — a time in [`t_prev()`](Self::t_prev), [`t()`](Self::t)], s.
    /// * `out` — receives x(t), length n.
    ///
    /// # Output
    ///
    /// [`SolverError::OutsideLastStep`] outside the last step, `DimensionMismatch` for a wrong
    /// `out` length. Accuracy: $O(h^4)$ locally, comparable to the local error estimate.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), SolverError> {
        if out.len() != self.n {
            return Err(SolverError::DimensionMismatch { what: "out", expected: self.n, got: out.len() });
        }
        if t == self.t {
            out.copy_from_slice(&self.y);
            return Ok(());
        }
        if !self.dense.contains(t) {
            return Err(SolverError::OutsideLastStep { t, t_left: self.t_prev(), t_right: self.t });
        }
        self.dense.eval(t, out);
        Ok(())
    }

    /// Replaces the state (e.g. a velocity jump at an impact). The step size is kept; the
    /// Jacobian, $f(t, x)$ and the event functions are re-evaluated before the next step.
    ///
    /// # Output
    ///
    /// An error for a wrong length or non-finite value (the state is then unchanged).
    pub fn set_state(&mut self, t: f64, x: &[f64]) -> Result<(), SolverError> {
        if x.len() != self.n {
            return Err(SolverError::DimensionMismatch { what: "x", expected: self.n, got: x.len() });
        }
        if !t.is_finite() {
            return Err(SolverError::NonFiniteInput { what: "t", index: 0, value: t });
        }
        check_finite("x", x)?;
        self.t = t;
        self.y.copy_from_slice(x);
        self.dense.valid = false;
        self.system_changed();
        Ok(())
    }

    /// Tells the solver that the model changed (discrete mode switch): before the next step it
    /// re-reads the Jacobian pattern, mass matrix and event specifications (rebuilding the LU
    /// structure only if they differ), and re-evaluates $f$, the Jacobian and the events.
    /// Called automatically after a terminal event.
    pub fn system_changed(&mut self) {
        self.needs_refresh = true;
        self.events.initialized = false;
    }

    // -----------------------------------------------------------------------------------------

    /// Re-reads the structure if it changed, evaluates f(t, x), invalidates the Jacobian.
    fn refresh(&mut self, sys: &mut dyn OdeSystem) -> Result<(), SolverError> {
        let pattern = sys.jacobian_pattern();
        let mass = sys.mass_matrix();
        let mass_same = match (&self.mass, &mass) {
            (None, None) => true,
            (Some(a), Some(b)) => a.pattern == *b.pattern() && a.values == b.values(),
            _ => false,
        };
        if pattern.as_ref() != self.jac.pattern() || !mass_same || sys.has_jacobian() != self.jac.analytic {
            let (jac, mass, lin) = build_structure(sys, self.n, &self.opts)?;
            self.jac = jac;
            self.mass = mass;
            self.lin = lin;
        }
        self.eval_rhs(sys, self.t, true)?;
        self.update_scal();
        self.need_jac = true;
        self.jac_fresh = false;
        self.lu_h = None;
        self.restart = true;
        self.n_acc_ctrl = 0;
        self.faccon = 1.0;
        if !self.h_set {
            self.h = self.initial_step(sys);
            self.h_set = true;
        }
        self.needs_refresh = false;
        Ok(())
    }

    /// f0 = f(t, y); with `strict`, a non-finite value is an error.
    fn eval_rhs(&mut self, sys: &mut dyn OdeSystem, t: f64, strict: bool) -> Result<(), SolverError> {
        sys.rhs(t, &self.y, &mut self.f0);
        self.stats.n_rhs += 1;
        if strict && let Some(index) = self.f0.iter().position(|v| !v.is_finite()) {
            return Err(SolverError::NonFiniteRhs { t, index });
        }
        Ok(())
    }

    fn update_scal(&mut self) {
        for i in 0..self.n {
            self.scal[i] = self.tol.atol[i] + self.tol.rtol[i] * self.y[i].abs();
        }
    }

    fn rms_scaled(&self, v: &[f64]) -> f64 {
        let s: f64 = v.iter().zip(&self.scal).map(|(a, s)| (a / s) * (a / s)).sum();
        (s / self.n.max(1) as f64).sqrt()
    }

    /// Starting step size: for E = I, the Hairer–Wanner estimate from f(t0, x0) and one explicit
    /// Euler probe (error estimator order 3); 1e-6 for E ≠ I, as in RADAU5.
    fn initial_step(&mut self, sys: &mut dyn OdeSystem) -> f64 {
        let h = if let Some(h) = self.opts.fixed_step {
            h
        } else if self.mass.is_some() || self.n == 0 {
            1e-6
        } else {
            let d0 = self.rms_scaled(&self.y);
            let d1 = self.rms_scaled(&self.f0);
            let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
            for i in 0..self.n {
                self.tmp[i] = self.y[i] + h0 * self.f0[i];
            }
            sys.rhs(self.t + h0, &self.tmp, &mut self.fz[0]);
            self.stats.n_rhs += 1;
            for i in 0..self.n {
                self.fz[1][i] = self.fz[0][i] - self.f0[i];
            }
            let d2 = self.rms_scaled(&self.fz[1]) / h0;
            let dm = d1.max(d2);
            let h1 = if !dm.is_finite() {
                h0 * 1e-3
            } else if dm <= 1e-15 {
                (h0 * 1e-3).max(1e-6)
            } else {
                (0.01 / dm).powf(0.25)
            };
            h1.min(100.0 * h0)
        };
        h.min(self.opts.hmax)
    }

    fn compute_jacobian(&mut self, sys: &mut dyn OdeSystem) {
        let n_rhs = self.jac.evaluate(sys, self.t, &mut self.y, &self.f0, &mut self.tmp);
        self.stats.n_rhs += n_rhs;
        self.stats.n_rhs_jacobian += n_rhs;
        self.stats.n_jacobian += 1;
        self.need_jac = false;
        self.jac_fresh = true;
        self.lu_h = None;
    }

    fn factorize(&mut self, h: f64) -> Result<(), Singular> {
        let mass = self.mass.as_ref().map(|m| m.values.as_slice());
        self.stats.n_lu_real += 1;
        self.lin.factor_real(&self.jac.values, mass, self.gamma / h)?;
        self.stats.n_lu_complex += 1;
        self.lin.factor_complex(&self.jac.values, mass, self.alpha / h, self.beta / h)?;
        self.lu_h = Some(h);
        Ok(())
    }

    /// out = E v (E = I if no mass matrix).
    fn mass_mul(mass: Option<&Mass>, v: &[f64], out: &mut [f64]) {
        match mass {
            None => out.copy_from_slice(v),
            Some(m) => {
                out.fill(0.0);
                for (&(i, j), &e) in m.pattern.entries().iter().zip(&m.values) {
                    out[i] += e * v[j];
                }
            }
        }
    }

    /// Newton starting values from the previous collocation polynomial (or zero).
    fn starting_values(&mut self, h: f64) {
        let zero = self.first || self.restart || self.opts.zero_start || !self.dense.valid;
        if zero {
            for k in 0..3 {
                self.z[k].fill(0.0);
                self.w[k].fill(0.0);
            }
            return;
        }
        let c = [C1, C2, 1.0];
        for k in 0..3 {
            self.dense.eval(self.t + c[k] * h, &mut self.z[k]);
            for i in 0..self.n {
                self.z[k][i] -= self.y[i];
            }
        }
        for i in 0..self.n {
            let (a1, a2, a3) = (self.z[0][i], self.z[1][i], self.z[2][i]);
            self.w[0][i] = TI11 * a1 + TI12 * a2 + TI13 * a3;
            self.w[1][i] = TI21 * a1 + TI22 * a2 + TI23 * a3;
            self.w[2][i] = TI31 * a1 + TI32 * a2 + TI33 * a3;
        }
    }

    /// Simplified Newton iteration for the stage increments; returns the iteration count.
    fn newton(&mut self, sys: &mut dyn OdeSystem, h: f64) -> Result<usize, NewtonFail> {
        let n = self.n;
        let nit = self.opts.max_newton_iter;
        let fnewt = self.tol.fnewt;
        let allow_slow_exit = self.opts.fixed_step.is_none();
        let (fac1, alphn, betan) = (self.gamma / h, self.alpha / h, self.beta / h);
        let c = [C1, C2, 1.0];
        self.faccon = self.faccon.max(UROUND).powf(0.8);
        self.theta = self.opts.jac_reuse_theta.abs();
        let mut newt = 0usize;
        let mut dynold = 0.0f64;
        let mut thqold = 0.0f64;
        loop {
            if newt >= nit {
                return Err(NewtonFail::NotConverged);
            }
            for k in 0..3 {
                for i in 0..n {
                    self.tmp[i] = self.y[i] + self.z[k][i];
                }
                sys.rhs(self.t + c[k] * h, &self.tmp, &mut self.fz[k]);
            }
            self.stats.n_rhs += 3;
            let finite = self.fz.iter().all(|v| v.iter().all(|x| x.is_finite()));
            if !finite {
                return Err(NewtonFail::NonFinite);
            }
            // transformed residuals r = (T^-1 ⊗ I) F, then subtract (Λ ⊗ E) W
            for i in 0..n {
                let (a1, a2, a3) = (self.fz[0][i], self.fz[1][i], self.fz[2][i]);
                self.z[0][i] = TI11 * a1 + TI12 * a2 + TI13 * a3;
                self.z[1][i] = TI21 * a1 + TI22 * a2 + TI23 * a3;
                self.z[2][i] = TI31 * a1 + TI32 * a2 + TI33 * a3;
            }
            // fz now free: hold E w_k
            for k in 0..3 {
                Self::mass_mul(self.mass.as_ref(), &self.w[k], &mut self.fz[k]);
            }
            for i in 0..n {
                let (s1, s2, s3) = (-self.fz[0][i], -self.fz[1][i], -self.fz[2][i]);
                self.z[0][i] += s1 * fac1;
                self.z[1][i] += s2 * alphn - s3 * betan;
                self.z[2][i] += s3 * alphn + s2 * betan;
            }
            self.lin.solve_real(&mut self.z[0]);
            for i in 0..n {
                self.cwork[i] = c64::new(self.z[1][i], self.z[2][i]);
            }
            self.lin.solve_complex(&mut self.cwork);
            for i in 0..n {
                self.z[1][i] = self.cwork[i].re;
                self.z[2][i] = self.cwork[i].im;
            }
            self.stats.n_solve_real += 1;
            self.stats.n_solve_complex += 1;
            self.stats.n_newton_iter += 1;
            newt += 1;
            let mut dyno = 0.0;
            for i in 0..n {
                let s = self.scal[i];
                dyno += (self.z[0][i] / s).powi(2) + (self.z[1][i] / s).powi(2) + (self.z[2][i] / s).powi(2);
            }
            let dyno = (dyno / (3 * n.max(1)) as f64).sqrt();
            if !dyno.is_finite() {
                return Err(NewtonFail::Singular);
            }
            if newt > 1 && newt < nit {
                let thq = dyno / dynold;
                self.theta = if newt == 2 { thq } else { (thq * thqold).sqrt() };
                thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let left = (nit - 1 - newt) as i32;
                    let dyth = self.faccon * dyno * self.theta.powi(left) / fnewt;
                    if dyth >= 1.0 && allow_slow_exit {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let hhfac = 0.8 * qnewt.powf(-1.0 / (4.0 + left as f64));
                        return Err(NewtonFail::Slow(hhfac));
                    }
                } else {
                    return Err(NewtonFail::Diverged);
                }
            }
            dynold = dyno.max(UROUND);
            for i in 0..n {
                let f1 = self.w[0][i] + self.z[0][i];
                let f2 = self.w[1][i] + self.z[1][i];
                let f3 = self.w[2][i] + self.z[2][i];
                self.w[0][i] = f1;
                self.w[1][i] = f2;
                self.w[2][i] = f3;
                self.z[0][i] = T11 * f1 + T12 * f2 + T13 * f3;
                self.z[1][i] = T21 * f1 + T22 * f2 + T23 * f3;
                self.z[2][i] = T31 * f1 + f2;
            }
            if self.faccon * dyno <= fnewt {
                return Ok(newt);
            }
        }
    }

    /// Filtered error estimate (RADAU5's ESTRAD), scaled RMS norm.
    fn error_estimate(&mut self, sys: &mut dyn OdeSystem, h: f64) -> f64 {
        let n = self.n;
        let (hee1, hee2, hee3) = (DD1 / h, DD2 / h, DD3 / h);
        // fz[0] = (e·z)/h, fz[1] = E fz[0], fz[2] = estimate
        for i in 0..n {
            self.fz[0][i] = hee1 * self.z[0][i] + hee2 * self.z[1][i] + hee3 * self.z[2][i];
        }
        let (v, rest) = self.fz.split_at_mut(1);
        let (ev, est) = rest.split_at_mut(1);
        Self::mass_mul(self.mass.as_ref(), &v[0], &mut ev[0]);
        for i in 0..n {
            est[0][i] = ev[0][i] + self.f0[i];
        }
        self.lin.solve_real(&mut est[0]);
        self.stats.n_solve_real += 1;
        let mut err = self.rms_scaled(&self.fz[2]).max(1e-10);
        if err >= 1.0 && (self.first || self.reject || self.restart) {
            for i in 0..n {
                self.tmp[i] = self.y[i] + self.fz[2][i];
            }
            sys.rhs(self.t, &self.tmp, &mut self.fz[0]);
            self.stats.n_rhs += 1;
            for i in 0..n {
                self.fz[2][i] = self.fz[0][i] + self.fz[1][i];
            }
            self.lin.solve_real(&mut self.fz[2]);
            self.stats.n_solve_real += 1;
            err = self.rms_scaled(&self.fz[2]).max(1e-10);
        }
        if err.is_finite() { err } else { 1e10 }
    }

    /// The life-long budgets: step attempts (the counter is already incremented for this attempt) and wall-clock
    /// time since creation.
    fn check_budgets(&self) -> Result<(), SolverError> {
        if let Some(budget) = self.opts.step_budget
            && self.stats.n_steps > budget
        {
            return Err(SolverError::StepBudget { t: self.t, budget });
        }
        if let Some(budget) = self.opts.wall_time_budget {
            let elapsed = self.created.elapsed();
            if elapsed > budget {
                return Err(SolverError::WallTimeBudget {
                    t: self.t,
                    elapsed: elapsed.as_secs_f64(),
                    budget: budget.as_secs_f64(),
                });
            }
        }
        Ok(())
    }

    /// Step attempts until one is accepted. Returns whether the step ended at `t_stop`.
    fn advance(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<bool, SolverError> {
        let fixed = self.opts.fixed_step;
        let nit = self.opts.max_newton_iter;
        let safe = self.opts.safety;
        let cfac = safe * (1 + 2 * nit) as f64;
        let (facl, facr) = (1.0 / self.opts.fac_min, 1.0 / self.opts.fac_max);
        let thet = self.opts.jac_reuse_theta;
        let mut newton_failures = 0usize;
        let mut last_was_newton = false;
        loop {
            let mut h = self.h.min(self.opts.hmax);
            let mut last = false;
            if self.t + h * 1.0001 >= t_stop {
                self.h_before_clip = h;
                h = t_stop - self.t;
                last = true;
            }
            if self.need_jac {
                self.compute_jacobian(sys);
            }
            if self.lu_h != Some(h) && self.factorize(h).is_err() {
                {
                    self.stats.n_singular += 1;
                    self.n_sing += 1;
                    if self.n_sing >= MAX_SINGULAR || fixed.is_some() {
                        return Err(SolverError::SingularMatrix { t: self.t, h, count: self.n_sing });
                    }
                    self.lu_h = None;
                    self.h = 0.5 * h;
                    self.reject = true;
                    if !self.jac_fresh {
                        self.need_jac = true;
                    }
                    continue;
                }
            }
            self.stats.n_steps += 1;
            if self.stats.n_steps - self.step_base > self.opts.max_steps {
                return Err(SolverError::TooManySteps { t: self.t, max_steps: self.opts.max_steps });
            }
            self.check_budgets()?;
            if 0.1 * h.abs() <= self.t.abs() * UROUND || h <= f64::MIN_POSITIVE {
                return Err(if last_was_newton {
                    SolverError::NewtonDivergence { t: self.t, h, failures: newton_failures }
                } else {
                    SolverError::StepSizeTooSmall { t: self.t, h }
                });
            }
            self.starting_values(h);
            let newt = match self.newton(sys, h) {
                Ok(k) => k,
                Err(fail) => {
                    self.stats.n_rejected += 1;
                    self.stats.n_newton_failures += 1;
                    newton_failures += 1;
                    last_was_newton = true;
                    if fail == NewtonFail::Singular {
                        self.stats.n_singular += 1;
                        self.n_sing += 1;
                        if self.n_sing >= MAX_SINGULAR {
                            return Err(SolverError::SingularMatrix { t: self.t, h, count: self.n_sing });
                        }
                    }
                    if fixed.is_some() || newton_failures >= MAX_NEWTON_FAILURES {
                        return Err(SolverError::NewtonDivergence { t: self.t, h, failures: newton_failures });
                    }
                    let factor = match fail {
                        NewtonFail::Slow(f) => f,
                        _ => 0.5,
                    };
                    self.h = h * factor;
                    self.reject = true;
                    if !self.jac_fresh {
                        self.need_jac = true;
                    }
                    continue;
                }
            };
            let err = if fixed.is_some() { 0.0 } else { self.error_estimate(sys, h) };
            let fac = safe.min(cfac / (newt + 2 * nit) as f64);
            let mut quot = facr.max(facl.min(err.powf(0.25) / fac));
            let mut hnew = h / quot;
            if err >= 1.0 {
                // rejected by the error test
                last_was_newton = false;
                self.stats.n_rejected += 1;
                self.reject = true;
                self.h = if self.first { 0.1 * h } else { hnew };
                if !self.jac_fresh {
                    self.need_jac = true;
                }
                continue;
            }
            // accepted
            self.stats.n_accepted += 1;
            if self.opts.predictive_controller && fixed.is_none() {
                if self.n_acc_ctrl > 0 {
                    let facgus = (self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / safe;
                    let facgus = facr.max(facl.min(facgus));
                    quot = quot.max(facgus);
                    hnew = h / quot;
                }
                self.h_acc = h;
                self.err_acc = err.max(1e-2);
            }
            self.n_acc_ctrl += 1;
            let t_old = self.t;
            let t_new = if last { t_stop } else { t_old + h };
            for i in 0..self.n {
                self.y[i] += self.z[2][i];
            }
            self.dense.update(&self.y, [&self.z[0], &self.z[1], &self.z[2]], t_old, t_new, h);
            self.t = t_new;
            self.update_scal();
            self.first = false;
            self.restart = false;
            self.jac_fresh = false;
            self.n_sing = 0;
            self.eval_rhs(sys, t_new, false)?;
            hnew = hnew.min(self.opts.hmax);
            if self.reject {
                hnew = hnew.min(h);
            }
            self.reject = false;
            self.need_jac = self.theta > thet;
            if let Some(hf) = fixed {
                self.h = hf;
            } else if last {
                // continue after t_stop with the step size the clipped step interrupted
                self.h = if hnew >= h { hnew.max(self.h_before_clip) } else { hnew };
            } else {
                let qt = hnew / h;
                let keep = self.theta <= thet && qt >= self.opts.keep_h_low && qt <= self.opts.keep_h_high;
                self.h = if keep { h } else { hnew };
            }
            return Ok(last);
        }
    }
}

impl std::fmt::Debug for Radau5 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Radau5")
            .field("n", &self.n)
            .field("t", &self.t)
            .field("x", &self.y)
            .field("h", &self.h)
            .field("sparse_lu", &self.lin.is_sparse())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// Jacobian store, mass matrix and iteration matrices for `sys`.
fn build_structure(
    sys: &dyn OdeSystem,
    n: usize,
    opts: &Radau5Options,
) -> Result<(JacobianStore, Option<Mass>, IterationMatrices), SolverError> {
    let pattern = sys.jacobian_pattern();
    if let Some(p) = &pattern
        && p.n() != n
    {
        return Err(SolverError::DimensionMismatch { what: "Jacobian pattern dimension", expected: n, got: p.n() });
    }
    let mass = match sys.mass_matrix() {
        None => None,
        Some(m) => {
            let m: MassMatrix = m;
            if m.pattern().n() != n {
                return Err(SolverError::DimensionMismatch {
                    what: "mass matrix dimension",
                    expected: n,
                    got: m.pattern().n(),
                });
            }
            Some(Mass { pattern: m.pattern().clone(), values: m.values().to_vec() })
        }
    };
    let sparse = match opts.linear_solver {
        LinearSolver::Dense => false,
        LinearSolver::Sparse => true,
        LinearSolver::Auto { dense_max } => match &pattern {
            None => false,
            Some(p) => {
                // entries of J ∪ E ∪ I, upper bound (duplicates counted twice)
                let nnz = p.nnz() + mass.as_ref().map_or(0, |m| m.pattern.nnz()) + n;
                n > dense_max && (n > 200 || nnz <= 8 * n)
            }
        },
    };
    let jac = JacobianStore::new(n, pattern, sys.has_jacobian());
    let layout = Layout { n, jac: jac.pattern(), mass: mass.as_ref().map(|m| &m.pattern) };
    let lin = if sparse {
        IterationMatrices::sparse(&layout).map_err(|_| SolverError::SingularMatrix {
            t: f64::NAN,
            h: f64::NAN,
            count: 0,
        })?
    } else {
        IterationMatrices::dense(&layout)
    };
    Ok((jac, mass, lin))
}

#[cfg(test)]
mod budget_tests {
    use super::*;
    use crate::solver::FnSystem;
    use std::ops::ControlFlow;
    use std::time::Duration;

    /// A lightly damped oscillator over many periods: thousands of steps at a tight tolerance.
    fn oscillator() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
        FnSystem::new(2, |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = -100.0 * x[0] - 0.01 * x[1];
        })
    }

    #[test]
    fn the_step_budget_counts_every_call_and_stops_with_the_time_reached() {
        let mut sys = oscillator();
        let opts = Radau5Options { rtol: 1e-8.into(), step_budget: Some(50), ..Default::default() };
        let mut s = Radau5::new(&sys, 0.0, &[1.0, 0.0], opts).unwrap();
        // many short calls: max_steps per call alone would never stop this loop early
        let mut end = 0.0;
        let err = loop {
            end += 0.05;
            match s.integrate(&mut sys, end, |_| ControlFlow::Continue(())) {
                Ok(_) => assert!(end < 100.0, "the budget was not enforced across calls"),
                Err(e) => break e,
            }
        };
        match err {
            SolverError::StepBudget { t, budget } => {
                assert_eq!(budget, 50);
                assert!(t > 0.0 && t < end, "{t}");
                assert_eq!(s.t(), t);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(s.stats().n_steps, 51, "the attempt over the budget is counted, none after it");
    }

    #[test]
    fn the_wall_time_budget_ends_a_run_that_would_take_longer() {
        let mut sys = oscillator();
        let opts = Radau5Options {
            rtol: 1e-10.into(),
            max_steps: usize::MAX,
            wall_time_budget: Some(Duration::from_millis(20)),
            ..Default::default()
        };
        let mut s = Radau5::new(&sys, 0.0, &[1.0, 0.0], opts).unwrap();
        let started = std::time::Instant::now();
        let err = s.integrate(&mut sys, 1e9, |_| ControlFlow::Continue(())).unwrap_err();
        let SolverError::WallTimeBudget { t, elapsed, budget } = err else { panic!("{err:?}") };
        assert!(elapsed > 0.02 && budget == 0.02, "{elapsed} {budget}");
        assert!(t > 0.0 && t < 1e9);
        // checked before every step attempt: it ends within a few steps of the budget
        assert!(started.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn budgets_of_zero_are_invalid_options() {
        let sys = oscillator();
        let zero_steps = Radau5Options { step_budget: Some(0), ..Default::default() };
        assert!(matches!(
            Radau5::new(&sys, 0.0, &[1.0, 0.0], zero_steps),
            Err(SolverError::InvalidOption { name: "step_budget", .. })
        ));
        let zero_time = Radau5Options { wall_time_budget: Some(Duration::ZERO), ..Default::default() };
        assert!(matches!(
            Radau5::new(&sys, 0.0, &[1.0, 0.0], zero_time),
            Err(SolverError::InvalidOption { name: "wall_time_budget", .. })
        ));
    }
}
