//! Calibration of the physical coupling model to the manufacturer's curves C_Tdyn(ω) and κ(ω).
//!
//! # The problem
//!
//! The parameters nobody can read off a drawing — the spring height h, the slit's effective orifice area C_d·A,
//! the entrained-air fraction α, the slit's length ℓ in the flow direction (its laminar loss) and the mean chamber
//! pressure p̄ — are fitted by bounded nonlinear least squares to the catalogue at frequencies ω_i (default
//! 0.05 … 1.0·ω0) at the catalogue's test amplitude (10 % T_KN, thesis §4.3). Every residual is divided by its
//! target tolerance,
//!
//! ```text
//! r_K,i = (K_i − C_Tdyn,i)/(tol_K·C_Tdyn,i),    r_κ,i = (κ_i − κ_cat,i)/tol_κ      (tol_K = 0.05, tol_κ = 0.05)
//! ```
//!
//! so that |r| ≤ 1 at every point is the target met, and K and κ weigh alike. K_i and κ_i come from the
//! time-domain rig ([`super::run_point`]): periodic steady states of the nonlinear model, not its linearisation.
//!
//! # The solver
//!
//! Levenberg–Marquardt (MINPACK's `lmder`, the `levenberg-marquardt` crate). Bounds enter by the transformation
//! x = lo + (hi − lo)·(1 + sin u)/2 of MINUIT and lmfit (James, *MINUIT User's Guide*, CERN 2004, §1.3.1), so the
//! optimiser works without constraints on u. The Jacobian is a forward difference in x (step 1e-3 relative),
//! all perturbed rig runs of one Jacobian in parallel, each warm-started from the unperturbed run's periodic state.
//!
//! # What the catalogue does not pin down
//!
//! The Jacobian J_s of the residuals with respect to the relative parameter changes δx_j/s_j (s_j = |x_j|, or
//! the bound width at x_j = 0) at the solution is decomposed, J_s = UΣVᵀ. A small singular value σ_k means the
//! combination v_k of parameter changes hardly changes any residual: the catalogue does not determine it (the
//! thesis's "infinite number of parameter combinations", §4.4). The parameters' correlations come from
//! (J_sᵀJ_s)⁻¹.

use super::{RigOptions, RigPoint, run_point_from};
use crate::coupling::hydraulic::HydraulicCoupling;
use crate::error::{ComputeError, InputError};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;
use std::cell::RefCell;

/// A parameter the calibration can fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// Spring height h (the static stiffness) \[m\].
    SpringHeight,
    /// Effective orifice area C_d·A of the slit (its turbulent loss) \[m²\].
    OrificeArea,
    /// Entrained-air volume fraction α at the mean pressure (the oil's effective bulk modulus) [-].
    AirFraction,
    /// Slit length ℓ in the flow direction (its laminar loss) \[m\].
    SlitLength,
    /// Mean chamber pressure p̄ (absolute) \[Pa\].
    MeanPressure,
}

impl Parameter {
    /// Every parameter, in the order they are applied and printed.
    pub const ALL: [Parameter; 5] = [
        Parameter::SpringHeight,
        Parameter::OrificeArea,
        Parameter::AirFraction,
        Parameter::SlitLength,
        Parameter::MeanPressure,
    ];

    /// The default set: height, orifice area, air fraction and slit length (the mean pressure only where the
    /// amplitude makes the gas nonlinear: ask for it).
    pub const DEFAULT: [Parameter; 4] =
        [Parameter::SpringHeight, Parameter::OrificeArea, Parameter::AirFraction, Parameter::SlitLength];

    /// The name on the command line (`--parameters height,area,air,length,pressure`).
    pub fn name(self) -> &'static str {
        match self {
            Parameter::SpringHeight => "height",
            Parameter::OrificeArea => "area",
            Parameter::AirFraction => "air",
            Parameter::SlitLength => "length",
            Parameter::MeanPressure => "pressure",
        }
    }

    /// Every command-line name, for a message: `height, area, air, length or pressure`.
    pub const NAMES_IN_WORDS: &'static str = "height, area, air, length or pressure";

    /// The parameter of a command-line name.
    pub fn from_name(name: &str) -> Option<Parameter> {
        Parameter::ALL.into_iter().find(|p| p.name() == name.trim())
    }

    /// The key in the coupling parameter file.
    pub fn key(self) -> &'static str {
        match self {
            Parameter::SpringHeight => "geometry.spring_height",
            Parameter::OrificeArea => "slit.effective_area",
            Parameter::AirFraction => "oil.air_fraction",
            Parameter::SlitLength => "slit.length",
            Parameter::MeanPressure => "oil.mean_pressure",
        }
    }

    /// Symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Parameter::SpringHeight => "h",
            Parameter::OrificeArea => "C_d·A",
            Parameter::AirFraction => "α",
            Parameter::SlitLength => "ℓ",
            Parameter::MeanPressure => "p̄",
        }
    }

    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::SpringHeight | Parameter::SlitLength => "m",
            Parameter::OrificeArea => "m²",
            Parameter::AirFraction => "-",
            Parameter::MeanPressure => "Pa",
        }
    }

    /// The parameter's value in `c` [unit of the parameter].
    pub fn get(self, c: &HydraulicCoupling) -> f64 {
        match self {
            Parameter::SpringHeight => c.spring_height(),
            Parameter::OrificeArea => c.orifice_area,
            Parameter::AirFraction => c.oil.air_fraction,
            Parameter::SlitLength => c.slit_length,
            Parameter::MeanPressure => c.oil.mean_pressure,
        }
    }

    /// A copy of `c` with the parameter set to `v` (a slit length that followed the spring height keeps
    /// following it).
    pub fn set(self, c: &HydraulicCoupling, v: f64) -> HydraulicCoupling {
        match self {
            Parameter::SpringHeight => {
                let mut m = c.with_spring_height(v);
                m.spring_height_calibrated = false;
                m
            }
            Parameter::OrificeArea => c.with_orifice_area(v),
            Parameter::AirFraction => {
                let mut m = c.clone();
                m.oil.air_fraction = v;
                m
            }
            Parameter::SlitLength => {
                let mut m = c.clone();
                m.slit_length = v;
                m
            }
            Parameter::MeanPressure => {
                let mut m = c.clone();
                m.oil.mean_pressure = v;
                m
            }
        }
    }

    /// The physically possible range (open at a bound that is itself impossible): the spring must fit its cell
    /// (h below the pitch 2π·r1/n and the length r2 − r1), the flow path is no wider than the spring's face, the
    /// air fraction below 0.5 (the file's own limit), the slit no longer than the spring, and the mean pressure
    /// above the vapour pressure and at most 100 MPa.
    pub fn physical_range(self, c: &HydraulicCoupling) -> (f64, f64) {
        let l = c.spring_length();
        match self {
            Parameter::SpringHeight => (0.0, (2.0 * std::f64::consts::PI * c.inner_radius() / c.cells() as f64).min(l)),
            Parameter::OrificeArea => (0.0, l * c.spring_width()),
            Parameter::AirFraction => (0.0, 0.5),
            Parameter::SlitLength => (0.0, l),
            Parameter::MeanPressure => (c.oil.vapour_pressure, 1e8),
        }
    }

    /// Whether `v` is a physically possible value (inside [`Self::physical_range`]; its lower end admitted only
    /// for the air fraction, where 0 is gas-free oil; its upper end only where the file admits it).
    pub fn admits(self, v: f64, c: &HydraulicCoupling) -> bool {
        let (lo, hi) = self.physical_range(c);
        let low_ok = if self == Parameter::AirFraction { v >= lo } else { v > lo };
        let high_ok = match self {
            Parameter::SpringHeight | Parameter::AirFraction => v < hi,
            _ => v <= hi,
        };
        v.is_finite() && low_ok && high_ok
    }

    /// Default bounds about the start value x0: h in [0.5, 1.5]·x0; C_d·A in [0.05, 10]·ΔK_r·w; α in [0, 0.05];
    /// ℓ in [0.1, 10]·x0; p̄ in [1, 50] bar absolute; each clipped to the physical range.
    pub fn default_bounds(self, c: &HydraulicCoupling) -> (f64, f64) {
        let x0 = self.get(c);
        let (lo, hi) = match self {
            Parameter::SpringHeight => (0.5 * x0, 1.5 * x0),
            Parameter::OrificeArea => (0.05 * c.slit_area(), 10.0 * c.slit_area()),
            Parameter::AirFraction => (0.0, 0.05),
            Parameter::SlitLength => (0.1 * x0, 10.0 * x0),
            Parameter::MeanPressure => (1e5, 5e6),
        };
        let (plo, phi) = self.physical_range(c);
        let nudge = 1e-9 * (phi - plo);
        let lo = lo.max(plo);
        let hi = hi.min(phi);
        (if self.admits(lo, c) { lo } else { plo + nudge }, if self.admits(hi, c) { hi } else { phi - nudge })
    }
}

/// A parameter to fit, with its bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounded {
    /// Which parameter.
    pub parameter: Parameter,
    /// Lower bound [unit of the parameter].
    pub lower: f64,
    /// Upper bound [unit of the parameter].
    pub upper: f64,
}

impl Bounded {
    /// `parameter` with its default bounds for `c`.
    pub fn default_for(parameter: Parameter, c: &HydraulicCoupling) -> Self {
        let (lower, upper) = parameter.default_bounds(c);
        Bounded { parameter, lower, upper }
    }

    /// Check the bounds against the physical range; `argument` names where they came from (for the message).
    pub fn validate(&self, c: &HydraulicCoupling, argument: &str) -> Result<(), InputError> {
        let (lo, hi) = (self.lower, self.upper);
        let p = self.parameter;
        if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
            return Err(InputError::argument(
                argument,
                format!("{}: bounds must be finite with lower < upper, got {lo} … {hi}", p.name()),
            ));
        }
        if !p.admits(lo, c) || !p.admits(hi, c) {
            let (plo, phi) = p.physical_range(c);
            return Err(InputError::argument(
                argument,
                format!(
                    "{}: bounds {lo} … {hi} {} leave the physical range of {} ({}), {plo} … {phi}",
                    p.name(),
                    p.unit(),
                    p.key(),
                    p.symbol()
                ),
            ));
        }
        Ok(())
    }
}

/// A target: dynamic stiffness [N·m/rad] and damping factor [-] at a frequency [rad/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// ω [rad/s].
    pub omega: f64,
    /// K [N·m/rad].
    pub dynamic_stiffness: f64,
    /// κ [-].
    pub damping_factor: f64,
}

/// The catalogue's values at `omegas` [rad/s] as targets.
pub fn catalogue_targets(c: &HydraulicCoupling, omegas: &[f64]) -> Vec<Target> {
    omegas
        .iter()
        .map(|&w| Target {
            omega: w,
            dynamic_stiffness: c.catalogue.dynamic_stiffness(w),
            damping_factor: c.catalogue.damping_factor(w),
        })
        .collect()
}

/// The default frequency grid: `points` frequencies evenly spaced from 0.05·ω0 to `to_ratio`·ω0 [rad/s].
pub fn default_grid(c: &HydraulicCoupling, to_ratio: f64, points: usize) -> Vec<f64> {
    let w0 = c.catalogue.characteristic_frequency;
    let (a, b) = (0.05 * w0, to_ratio * w0);
    let n = points.max(2);
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// Options of a calibration.
#[derive(Debug, Clone)]
pub struct CalibrationOptions {
    /// The parameters to fit and their bounds.
    pub parameters: Vec<Bounded>,
    /// The rig's options (amplitude, tolerances) for every evaluation.
    pub rig: RigOptions,
    /// Stiffness target: |K − C_Tdyn|/C_Tdyn at most this [-] (also the residuals' scale).
    pub stiffness_tolerance: f64,
    /// Damping target: |κ − κ_cat| at most this [-] (also the residuals' scale).
    pub damping_tolerance: f64,
    /// Most residual evaluations (rig sweeps), Jacobian sweeps not counted.
    pub max_evaluations: usize,
    /// Relative tolerance of the optimiser on the cost and on the parameters (MINPACK's ftol, xtol) [-].
    pub tolerance: f64,
}

impl CalibrationOptions {
    /// Default options for `c`: the default parameters and bounds, the rig at 10 % T_KN with tolerances loose
    /// enough for the fit (rtol 1e-6, steady 1e-5: the residuals then carry noise far below the 1e-3 of the
    /// finite differences), targets 5 % and 0.05, 60 evaluations, tolerance 1e-3 (the residuals' own noise from the rig's tolerances is
    /// about 1e-4 of a target).
    pub fn new(c: &HydraulicCoupling) -> Self {
        CalibrationOptions {
            parameters: Parameter::DEFAULT.iter().map(|&p| Bounded::default_for(p, c)).collect(),
            rig: RigOptions { rtol: 1e-6, steady_tolerance: 1e-5, ..RigOptions::default() },
            stiffness_tolerance: 0.05,
            damping_tolerance: 0.05,
            max_evaluations: 60,
            tolerance: 1e-3,
        }
    }
}

/// A fitted parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fitted {
    /// Which parameter, with its bounds.
    pub bounds: Bounded,
    /// The start value [unit of the parameter].
    pub start: f64,
    /// The fitted value [unit of the parameter].
    pub value: f64,
    /// Whether the value sits at a bound (within 0.2 % of the bound width: stage 2 starts 0.1 % inside).
    pub at_bound: bool,
}

/// The fit at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointFit {
    /// ω [rad/s].
    pub omega: f64,
    /// The rig's K [N·m/rad].
    pub dynamic_stiffness: f64,
    /// The target's K [N·m/rad].
    pub target_stiffness: f64,
    /// The rig's κ [-].
    pub damping_factor: f64,
    /// The target's κ [-].
    pub target_damping: f64,
}

impl PointFit {
    /// (K − K_target)/K_target [-].
    pub fn stiffness_error(&self) -> f64 {
        (self.dynamic_stiffness - self.target_stiffness) / self.target_stiffness
    }

    /// κ − κ_target [-].
    pub fn damping_error(&self) -> f64 {
        self.damping_factor - self.target_damping
    }
}

/// One combination of parameter changes and how strongly the curves respond to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// Singular value σ of the scaled Jacobian: the change of the normalised residuals per unit relative change
    /// along the combination [-].
    pub singular_value: f64,
    /// The combination: relative change of each fitted parameter, in the order of [`Calibration::parameters`]
    /// (a unit vector) [-].
    pub direction: Vec<f64>,
}

/// Why the optimiser stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Termination {
    /// Whether it converged (MINPACK's ftol, xtol or gtol test).
    pub converged: bool,
    /// In words.
    pub reason: String,
}

/// The calibration result.
#[derive(Debug, Clone)]
pub struct Calibration {
    /// The fitted parameters.
    pub parameters: Vec<Fitted>,
    /// The fit at every frequency.
    pub points: Vec<PointFit>,
    /// The rig points of the fitted model.
    pub rig_points: Vec<RigPoint>,
    /// Sum of squared normalised residuals [-].
    pub cost: f64,
    /// The targets' tolerances (stiffness relative, damping absolute) [-].
    pub tolerances: [f64; 2],
    /// The sensitivities, largest singular value first.
    pub sensitivities: Vec<Sensitivity>,
    /// Correlation matrix of the fitted parameters (from (J_sᵀJ_s)⁻¹; NaN where J_sᵀJ_s is singular) [-].
    pub correlations: Vec<Vec<f64>>,
    /// Residual evaluations (rig sweeps).
    pub evaluations: usize,
    /// Jacobian evaluations (each a parallel batch of one rig sweep per parameter).
    pub jacobians: usize,
    /// Rig runs in all.
    pub rig_runs: usize,
    /// Why the optimiser stopped.
    pub termination: Termination,
    /// The calibrated coupling.
    pub coupling: HydraulicCoupling,
}

impl Calibration {
    /// Worst |K − C_Tdyn|/C_Tdyn over the grid [-].
    pub fn worst_stiffness_error(&self) -> f64 {
        self.points.iter().map(|p| p.stiffness_error().abs()).fold(0.0, f64::max)
    }

    /// Worst |κ − κ_cat| over the grid [-].
    pub fn worst_damping_error(&self) -> f64 {
        self.points.iter().map(|p| p.damping_error().abs()).fold(0.0, f64::max)
    }

    /// Whether every point meets both targets.
    pub fn meets_target(&self) -> bool {
        self.worst_stiffness_error() <= self.tolerances[0] && self.worst_damping_error() <= self.tolerances[1]
    }

    /// The static stiffness of the springs alone (free oil) of the calibrated model [N·m/rad].
    pub fn static_stiffness(&self) -> f64 {
        crate::coupling::hydraulic::statics::free_oil_stiffness(&self.coupling)
    }
}

/// Calibrate `c` to the catalogue at frequencies `omegas` [rad/s].
///
/// # Input
/// `c` the start (its values of the fitted parameters are the start values); `omegas` the grid; `opts` the
/// parameters, bounds and tolerances; `progress` is called after every residual evaluation with (evaluation,
/// cost, worst |ΔK|/K, worst |Δκ|).
///
/// # Output
/// The fitted parameters, the residual at every frequency, the sensitivities and correlations. A fit that stops
/// without converging is still returned (its [`Calibration::termination`] says so); a rig run that fails is an
/// error.
pub fn calibrate(
    c: &HydraulicCoupling,
    omegas: &[f64],
    opts: &CalibrationOptions,
    progress: &(dyn Fn(usize, f64, f64, f64) + Sync),
) -> Result<Calibration, ComputeError> {
    calibrate_to(c, &catalogue_targets(c, omegas), opts, progress)
}

/// Calibrate `c` to given targets (for tests: curves the rig itself made).
pub fn calibrate_to(
    c: &HydraulicCoupling,
    targets: &[Target],
    opts: &CalibrationOptions,
    progress: &(dyn Fn(usize, f64, f64, f64) + Sync),
) -> Result<Calibration, ComputeError> {
    if opts.parameters.is_empty() {
        return Err(ComputeError::failed("calibration", "no parameters to fit"));
    }
    let start: Vec<f64> = opts.parameters.iter().map(|b| b.parameter.get(c).clamp(b.lower, b.upper)).collect();
    // Stage 1: the linearised model (analytic, microseconds per evaluation) fitted to the same targets gives the
    // start of stage 2; the transformation's derivative vanishes at a bound, so start 1 % of the width inside.
    let inside: Vec<f64> = start
        .iter()
        .zip(&opts.parameters)
        .map(|(&x, b)| x.clamp(b.lower + 0.01 * (b.upper - b.lower), b.upper - 0.01 * (b.upper - b.lower)))
        .collect();
    let linear_start = linear_fit(c, targets, opts, &inside);
    let problem = Problem {
        base: c.clone(),
        targets: targets.to_vec(),
        opts: opts.clone(),
        u: DVector::from_iterator(start.len(), linear_start.iter().zip(&opts.parameters).map(|(&x, b)| to_u(x, b))),
        state: RefCell::new(State::default()),
        progress,
    };
    let lm = LevenbergMarquardt::new()
        .with_ftol(opts.tolerance)
        .with_xtol(opts.tolerance)
        .with_patience(opts.max_evaluations.div_ceil(opts.parameters.len() + 1).max(1));
    let (problem, report) = lm.minimize(problem);
    let state = problem.state.into_inner();
    if let Some(e) = state.error {
        return Err(e);
    }
    let best = state.best.ok_or_else(|| ComputeError::failed("calibration", "no evaluation succeeded"))?;
    let termination = Termination {
        converged: report.termination.was_successful(),
        reason: match &report.termination {
            levenberg_marquardt::TerminationReason::User(s) => s.to_string(),
            t => format!("{t:?}"),
        },
    };
    let x: Vec<f64> = best.x.clone();
    let coupling = apply(c, &opts.parameters, &x);
    // the sensitivities at the best point: a forward-difference Jacobian in relative parameter changes
    let scales = relative_scales(&x, &opts.parameters);
    let (jac, runs) = jacobian_x(c, targets, opts, &x, &best.points, &best.residuals, &scales)?;
    let (sensitivities, correlations) = analyse(&jac);
    let parameters = opts
        .parameters
        .iter()
        .zip(&x)
        .zip(&start)
        .map(|((b, &v), &s)| Fitted {
            bounds: *b,
            start: s,
            value: v,
            at_bound: (v - b.lower).abs().min((b.upper - v).abs()) <= 2e-3 * (b.upper - b.lower),
        })
        .collect();
    let points = best
        .points
        .iter()
        .zip(targets)
        .map(|(p, t)| PointFit {
            omega: t.omega,
            dynamic_stiffness: p.dynamic_stiffness,
            target_stiffness: t.dynamic_stiffness,
            damping_factor: p.damping_factor,
            target_damping: t.damping_factor,
        })
        .collect();
    Ok(Calibration {
        parameters,
        points,
        rig_points: best.points,
        cost: best.residuals.iter().map(|r| r * r).sum(),
        tolerances: [opts.stiffness_tolerance, opts.damping_tolerance],
        sensitivities,
        correlations,
        evaluations: state.evaluations,
        jacobians: state.jacobians,
        rig_runs: state.rig_runs + runs,
        termination,
        coupling,
    })
}

/// The scale s_j of each parameter for relative changes: |x_j|, or the bound width where x_j is (nearly) 0.
fn relative_scales(x: &[f64], params: &[Bounded]) -> Vec<f64> {
    x.iter()
        .zip(params)
        .map(|(&v, b)| if v.abs() > 1e-3 * (b.upper - b.lower) { v.abs() } else { b.upper - b.lower })
        .collect()
}

/// The linearised model's K and κ at the targets' frequencies (the coupling linearised about rest,
/// [`crate::coupling::hydraulic::linear::rig_complex_stiffness`]), as normalised residuals.
fn linear_residuals(c: &HydraulicCoupling, targets: &[Target], opts: &CalibrationOptions) -> Vec<f64> {
    let cell = crate::coupling::hydraulic::CellModel::new(c);
    let mut r = Vec::with_capacity(2 * targets.len());
    for t in targets {
        let k = crate::coupling::hydraulic::linear::rig_complex_stiffness(c, &cell, t.omega);
        r.push((k.re - t.dynamic_stiffness) / (opts.stiffness_tolerance * t.dynamic_stiffness));
        r.push((k.im / k.re - t.damping_factor) / opts.damping_tolerance);
    }
    r
}

/// Stage 1: fit the linearised model (Levenberg–Marquardt, central differences in u); the parameters it cannot
/// see (the orifice area: the turbulent loss vanishes at Δp = 0) stay at their start. Returns x.
fn linear_fit(c: &HydraulicCoupling, targets: &[Target], opts: &CalibrationOptions, start: &[f64]) -> Vec<f64> {
    struct Linear<'a> {
        c: &'a HydraulicCoupling,
        targets: &'a [Target],
        opts: &'a CalibrationOptions,
        params: Vec<Bounded>,
        u: DVector<f64>,
    }
    impl Linear<'_> {
        fn r(&self, u: &DVector<f64>) -> DVector<f64> {
            let x: Vec<f64> = u.iter().zip(&self.params).map(|(&u, b)| to_x(u, b)).collect();
            DVector::from_vec(linear_residuals(&apply(self.c, &self.params, &x), self.targets, self.opts))
        }
    }
    impl LeastSquaresProblem<f64, Dyn, Dyn> for Linear<'_> {
        type ResidualStorage = Owned<f64, Dyn>;
        type JacobianStorage = Owned<f64, Dyn, Dyn>;
        type ParameterStorage = Owned<f64, Dyn>;
        fn set_params(&mut self, u: &DVector<f64>) {
            self.u.copy_from(u);
        }
        fn params(&self) -> DVector<f64> {
            self.u.clone()
        }
        fn residuals(&self) -> Option<DVector<f64>> {
            let r = self.r(&self.u);
            r.iter().all(|v| v.is_finite()).then_some(r)
        }
        fn jacobian(&self) -> Option<DMatrix<f64>> {
            let m = 2 * self.targets.len();
            let mut j = DMatrix::zeros(m, self.u.len());
            for k in 0..self.u.len() {
                let h = 1e-6;
                let (mut up, mut um) = (self.u.clone(), self.u.clone());
                up[k] += h;
                um[k] -= h;
                let d = (self.r(&up) - self.r(&um)) / (2.0 * h);
                j.set_column(k, &d);
            }
            j.iter().all(|v| v.is_finite()).then_some(j)
        }
    }
    let seen: Vec<usize> =
        (0..opts.parameters.len()).filter(|&k| opts.parameters[k].parameter != Parameter::OrificeArea).collect();
    if seen.is_empty() {
        return start.to_vec();
    }
    let fixed = apply(c, &opts.parameters, start);
    let params: Vec<Bounded> = seen.iter().map(|&k| opts.parameters[k]).collect();
    let u = DVector::from_iterator(seen.len(), seen.iter().map(|&k| to_u(start[k], &opts.parameters[k])));
    let problem = Linear { c: &fixed, targets, opts, params: params.clone(), u };
    let (problem, _) = LevenbergMarquardt::new().with_patience(200).minimize(problem);
    let mut x = start.to_vec();
    for (i, &k) in seen.iter().enumerate() {
        // keep stage 2's start off the bounds, where the transformation's derivative vanishes
        let b = &params[i];
        x[k] = to_x(problem.u[i], b).clamp(b.lower + 1e-3 * (b.upper - b.lower), b.upper - 1e-3 * (b.upper - b.lower));
    }
    x
}

/// x = lo + (hi − lo)(1 + sin u)/2.
fn to_x(u: f64, b: &Bounded) -> f64 {
    b.lower + (b.upper - b.lower) * 0.5 * (1.0 + u.sin())
}

/// The inverse of [`to_x`] on u ∈ [−π/2, π/2].
fn to_u(x: f64, b: &Bounded) -> f64 {
    (2.0 * (x - b.lower) / (b.upper - b.lower) - 1.0).clamp(-1.0, 1.0).asin()
}

/// dx/du.
fn dx_du(u: f64, b: &Bounded) -> f64 {
    (b.upper - b.lower) * 0.5 * u.cos()
}

fn apply(c: &HydraulicCoupling, params: &[Bounded], x: &[f64]) -> HydraulicCoupling {
    let mut m = c.clone();
    for (b, &v) in params.iter().zip(x) {
        m = b.parameter.set(&m, v);
    }
    m
}

fn residuals(points: &[RigPoint], targets: &[Target], opts: &CalibrationOptions) -> Vec<f64> {
    let mut r = Vec::with_capacity(2 * points.len());
    for (p, t) in points.iter().zip(targets) {
        r.push((p.dynamic_stiffness - t.dynamic_stiffness) / (opts.stiffness_tolerance * t.dynamic_stiffness));
        r.push((p.damping_factor - t.damping_factor) / opts.damping_tolerance);
    }
    r
}

/// Rig sweeps of several models at the targets' frequencies, all runs in one parallel batch, each warm-started
/// from `warm` (the same frequency) when given.
fn sweeps(
    models: &[HydraulicCoupling],
    targets: &[Target],
    rig: &RigOptions,
    warm: Option<&[RigPoint]>,
) -> Result<Vec<Vec<RigPoint>>, ComputeError> {
    let nt = targets.len();
    let flat: Vec<RigPoint> = (0..models.len() * nt)
        .into_par_iter()
        .map(|k| {
            let (m, i) = (k / nt, k % nt);
            run_point_from(&models[m], targets[i].omega, rig, warm.map(|w| &w[i]))
        })
        .collect::<Result<_, _>>()?;
    let mut out = Vec::with_capacity(models.len());
    let mut it = flat.into_iter();
    for _ in 0..models.len() {
        out.push(it.by_ref().take(nt).collect());
    }
    Ok(out)
}

/// Forward-difference Jacobian of the residuals in the scaled parameters x_j/s_j, and the rig runs it took.
#[allow(clippy::too_many_arguments)]
fn jacobian_x(
    c: &HydraulicCoupling,
    targets: &[Target],
    opts: &CalibrationOptions,
    x: &[f64],
    base_points: &[RigPoint],
    base: &[f64],
    scales: &[f64],
) -> Result<(DMatrix<f64>, usize), ComputeError> {
    let np = x.len();
    let steps: Vec<f64> = (0..np)
        .map(|j| {
            let b = &opts.parameters[j];
            let h = 1e-3 * scales[j];
            // step inwards when the forward step would leave the bounds
            if x[j] + h > b.upper { -h } else { h }
        })
        .collect();
    let models: Vec<HydraulicCoupling> = (0..np)
        .map(|j| {
            let mut xp = x.to_vec();
            xp[j] += steps[j];
            apply(c, &opts.parameters, &xp)
        })
        .collect();
    let runs = sweeps(&models, targets, &opts.rig, Some(base_points))?;
    let mut jac = DMatrix::zeros(base.len(), np);
    for (j, pts) in runs.iter().enumerate() {
        let r = residuals(pts, targets, opts);
        for i in 0..base.len() {
            jac[(i, j)] = (r[i] - base[i]) / steps[j] * scales[j];
        }
    }
    Ok((jac, np * targets.len()))
}

/// Singular values and directions of the scaled Jacobian, and the correlation matrix.
fn analyse(jac: &DMatrix<f64>) -> (Vec<Sensitivity>, Vec<Vec<f64>>) {
    let np = jac.ncols();
    let svd = jac.clone().svd(false, true);
    let vt = svd.v_t.expect("requested");
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let sensitivities = order
        .iter()
        .map(|&k| {
            let mut d: Vec<f64> = (0..np).map(|j| vt[(k, j)]).collect();
            // sign: the largest component positive
            let big = d.iter().cloned().fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
            if big < 0.0 {
                d.iter_mut().for_each(|v| *v = -*v);
            }
            Sensitivity { singular_value: svd.singular_values[k], direction: d }
        })
        .collect();
    let jtj = jac.transpose() * jac;
    let correlations = match jtj.clone().try_inverse() {
        Some(cov) if cov.iter().all(|v| v.is_finite()) => {
            (0..np).map(|a| (0..np).map(|b| cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt()).collect()).collect()
        }
        _ => vec![vec![f64::NAN; np]; np],
    };
    (sensitivities, correlations)
}

#[derive(Default)]
struct Best {
    x: Vec<f64>,
    residuals: Vec<f64>,
    points: Vec<RigPoint>,
    cost: f64,
}

#[derive(Default)]
struct State {
    /// The last evaluation: (u, residuals, rig points) — the Jacobian is taken where the residuals were.
    last: Option<(Vec<f64>, Vec<f64>, Vec<RigPoint>)>,
    best: Option<Best>,
    evaluations: usize,
    jacobians: usize,
    rig_runs: usize,
    error: Option<ComputeError>,
}

struct Problem<'a> {
    base: HydraulicCoupling,
    targets: Vec<Target>,
    opts: CalibrationOptions,
    u: DVector<f64>,
    state: RefCell<State>,
    progress: &'a (dyn Fn(usize, f64, f64, f64) + Sync),
}

impl Problem<'_> {
    fn x(&self) -> Vec<f64> {
        self.u.iter().zip(&self.opts.parameters).map(|(&u, b)| to_x(u, b)).collect()
    }

    /// Residuals and rig points at the current u (cached: MINPACK asks for the Jacobian where it last evaluated).
    fn evaluate(&self) -> Option<(Vec<f64>, Vec<RigPoint>)> {
        let u: Vec<f64> = self.u.iter().copied().collect();
        {
            let st = self.state.borrow();
            if st.error.is_some() {
                return None;
            }
            if let Some((lu, r, p)) = &st.last
                && *lu == u
            {
                return Some((r.clone(), p.clone()));
            }
            if st.evaluations >= self.opts.max_evaluations {
                return None;
            }
        }
        let x = self.x();
        let model = apply(&self.base, &self.opts.parameters, &x);
        let warm = self.state.borrow().best.as_ref().map(|b| b.points.clone());
        let result = sweeps(std::slice::from_ref(&model), &self.targets, &self.opts.rig, warm.as_deref());
        let mut st = self.state.borrow_mut();
        st.evaluations += 1;
        st.rig_runs += self.targets.len();
        let points = match result {
            Ok(mut v) => v.remove(0),
            Err(e) => {
                st.error = Some(e);
                return None;
            }
        };
        let r = residuals(&points, &self.targets, &self.opts);
        let cost: f64 = r.iter().map(|v| v * v).sum();
        let worst_k = points
            .iter()
            .zip(&self.targets)
            .map(|(p, t)| ((p.dynamic_stiffness - t.dynamic_stiffness) / t.dynamic_stiffness).abs())
            .fold(0.0, f64::max);
        let worst_d = points
            .iter()
            .zip(&self.targets)
            .map(|(p, t)| (p.damping_factor - t.damping_factor).abs())
            .fold(0.0, f64::max);
        (self.progress)(st.evaluations, cost, worst_k, worst_d);
        if st.best.as_ref().is_none_or(|b| cost < b.cost) {
            st.best = Some(Best { x, residuals: r.clone(), points: points.clone(), cost });
        }
        st.last = Some((u, r.clone(), points.clone()));
        Some((r, points))
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, u: &DVector<f64>) {
        self.u.copy_from(u);
    }

    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.evaluate().map(|(r, _)| DVector::from_vec(r))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let (r, points) = self.evaluate()?;
        let x = self.x();
        let scales = relative_scales(&x, &self.opts.parameters);
        let result = jacobian_x(&self.base, &self.targets, &self.opts, &x, &points, &r, &scales);
        let mut st = self.state.borrow_mut();
        st.jacobians += 1;
        match result {
            Ok((mut jac, runs)) => {
                st.rig_runs += runs;
                // back from x_j/s_j to u_j: ∂r/∂u = ∂r/∂(x/s)·(dx/du)/s
                for j in 0..x.len() {
                    let f = dx_du(self.u[j], &self.opts.parameters[j]) / scales[j];
                    for i in 0..jac.nrows() {
                        jac[(i, j)] *= f;
                    }
                }
                Some(jac)
            }
            Err(e) => {
                st.error = Some(e);
                None
            }
        }
    }
}
