//! The virtual coupling test rig (thesis §4.3): outer member clamped, a harmonic torque on the inner member,
//! integrated to a periodic steady state, then the hysteresis loop's measures (thesis eqs 2.7–2.10):
//!
//! - dynamic stiffness K = ΔT/Δφ between the extreme deflections (eq 2.10),
//! - dissipated energy W = ∮T dφ, maximum potential energy U = ½K·φ_a², φ_a = (φ_max − φ_min)/2,
//! - relative damping ψ = W/U (eq 2.7) and damping factor κ = ψ/2π (eq 2.9).
//!
//! A run starts from the linearised steady state (so small-amplitude runs settle at once) and integrates cycle
//! after cycle until the state at successive cycle ends changes by less than the steady tolerance (relative
//! to each state's amplitude); it fails with a clear error if that does not happen within `max_cycles`.
//! Every point reports its cycle count, the final cycle-to-cycle change, the energy balance of its last cycle
//! (work in = slit + modal + limiter dissipation) and the solver statistics.

pub mod amplitude;
pub mod calibrate;
pub mod calibrated_file;
pub mod ode;
pub mod studies;

use crate::coupling::hydraulic::{CellModel, HydraulicCoupling, linear};
use crate::error::ComputeError;
use crate::solver::{Radau5, Radau5Options, SolverStats, Stop, Tolerance};
pub use ode::{ChamberState, Contact, RigSystem};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::ops::ControlFlow;

/// Options of a rig run.
#[derive(Debug, Clone)]
pub struct RigOptions {
    /// Torque amplitude as a fraction of the nominal torque T_KN [-].
    pub amplitude_fraction: f64,
    /// Solver relative tolerance [-].
    pub rtol: f64,
    /// Steady state: largest change of a state between cycle ends, relative to its amplitude [-].
    pub steady_tolerance: f64,
    /// Most cycles before giving up.
    pub max_cycles: usize,
    /// Samples of the loop per cycle.
    pub samples_per_cycle: usize,
    /// Cells modelled explicitly: 1 (one cell, forces scaled by n) or n (every cell).
    pub modelled_cells: usize,
    /// Step budget of one rig run, every cycle together (step attempts); spent: an error with the solver
    /// statistics. Default [`DEFAULT_RIG_MAX_STEPS`].
    pub max_steps: usize,
    /// Wall-clock budget of one rig run \[s\]; spent: an error with the solver statistics. Default
    /// [`DEFAULT_RIG_MAX_WALL_TIME`].
    pub max_wall_time: f64,
}

/// Default step budget of one rig run (step attempts): a point of the default sweep takes a few hundred to a few
/// thousand steps a cycle and settles within tens of cycles; 2 000 000 steps is ≈ 20 s of work and 400 cycles of
/// the stiffest point.
pub const DEFAULT_RIG_MAX_STEPS: usize = 2_000_000;

/// Default wall-clock budget of one rig run \[s\]: a point takes 20 ms … 1 s in release; five minutes means it
/// cannot finish.
pub const DEFAULT_RIG_MAX_WALL_TIME: f64 = 300.0;

impl Default for RigOptions {
    fn default() -> Self {
        RigOptions {
            amplitude_fraction: 0.1,
            rtol: 1e-8,
            steady_tolerance: 1e-6,
            max_cycles: 400,
            samples_per_cycle: 720,
            modelled_cells: 1,
            max_steps: DEFAULT_RIG_MAX_STEPS,
            max_wall_time: DEFAULT_RIG_MAX_WALL_TIME,
        }
    }
}

/// One sample of the steady loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSample {
    /// Time from the start of the cycle \[s\].
    pub t: f64,
    /// Twist φ \[rad\].
    pub twist: f64,
    /// Applied torque T [N·m].
    pub torque: f64,
    /// Chamber state (pressures, volumes, slit flow).
    pub chamber: ChamberState,
}

/// Energy balance of the last cycle \[J\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyBalance {
    /// ∮T dφ.
    pub work_in: f64,
    /// Dissipated in the slit.
    pub slit: f64,
    /// Dissipated by the springs' modal damping.
    pub modal: f64,
    /// Dissipated by the limiter damper.
    pub limiter: f64,
}

impl EnergyBalance {
    /// |work − dissipation|/work [-].
    pub fn relative_error(&self) -> f64 {
        ((self.work_in - self.slit - self.modal - self.limiter) / self.work_in).abs()
    }
}

/// The result of one rig frequency.
#[derive(Debug, Clone)]
pub struct RigPoint {
    /// ω [rad/s].
    pub omega: f64,
    /// Torque amplitude [N·m].
    pub amplitude: f64,
    /// K = ΔT/Δφ [N·m/rad].
    pub dynamic_stiffness: f64,
    /// κ = ψ/2π [-].
    pub damping_factor: f64,
    /// W = ∮T dφ \[J\].
    pub dissipated_energy: f64,
    /// U = ½Kφ_a² \[J\].
    pub max_potential_energy: f64,
    /// φ_min, φ_max \[rad\].
    pub twist_range: [f64; 2],
    /// Cycles integrated.
    pub cycles: usize,
    /// Cycle-to-cycle change of the last cycle (relative to the amplitudes) [-].
    pub convergence: f64,
    /// Energy balance of the last cycle.
    pub energy: EnergyBalance,
    /// Catalogue values (C_Tdyn, κ) at ω.
    pub catalogue: (f64, f64),
    /// Linearised model's complex stiffness: (Re k*, Im k*/Re k*).
    pub linearised: (f64, f64),
    /// Whether the limiter was engaged in the last cycle.
    pub limiter_engaged: bool,
    /// The last cycle's samples.
    pub samples: Vec<LoopSample>,
    /// Solver statistics of the whole run.
    pub stats: SolverStats,
    /// The physical state at the end of the last cycle (a phase-zero state of the periodic solution; a warm start
    /// for [`run_point_from`] at nearby parameters).
    pub final_state: Vec<f64>,
}

fn solver_error(omega: f64) -> impl Fn(crate::solver::SolverError) -> ComputeError {
    move |e| ComputeError::solver(format!("rig at ω = {omega} rad/s"), e)
}

/// Run the rig at one frequency, starting on the linearised steady state.
pub fn run_point(c: &HydraulicCoupling, omega: f64, opts: &RigOptions) -> Result<RigPoint, ComputeError> {
    run_point_from(c, omega, opts, None)
}

/// Run the rig at one frequency, starting from `start` (the [`RigPoint::final_state`] of a run at the same ω and
/// nearby parameters: the periodic state is then reached in a few cycles) or, with `None`, from the linearised
/// steady state. A start from a run in limiter contact, or of another state size, falls back to the linearised
/// one.
pub fn run_point_from(
    c: &HydraulicCoupling,
    omega: f64,
    opts: &RigOptions,
    start: Option<&RigPoint>,
) -> Result<RigPoint, ComputeError> {
    let amplitude = opts.amplitude_fraction * c.catalogue.nominal_torque;
    let mut sys = RigSystem::with_cells(c, amplitude, omega, opts.modelled_cells);
    let cell: CellModel = sys.cell().clone();
    let nm = cell.nm;
    let n = sys.n();
    let iw = sys.iw();
    // start on the linearised steady state, x(0) = Im x̂
    let (phi, eta, dp) = linear::rig_linear_response(c, &cell, omega, amplitude);
    // compressed volumes (pressure units) from the pressure difference, δp_A = −δp_B = Δp/2:
    // ζ_A = (β/β_e)·Δp/2 + β·s_p·Δp/V0 (directly, not as the small difference of the large contents)
    let be = c.oil.effective_bulk_modulus(c.oil.mean_pressure);
    let beta = c.oil.bulk_modulus;
    let zeta = dp * (0.5 * beta / be + beta * cell.sp / cell.v0);
    // scales from the linear amplitudes (the solver integrates ξ = x/scale)
    let amp_phi = phi.norm();
    let mut scale = vec![1.0; n];
    let mut x0 = vec![0.0; n];
    x0[0] = phi.im;
    scale[0] = amp_phi;
    // The spring's own modes (rigid modes on the connection stiffness, flexible modes) are far faster than
    // the drive: their velocities are quasi-static, and the rounding of the large, nearly balanced connection
    // forces sets a floor of ~ε·ω_s²·η on their accelerations. Velocity scales of ω_s·η keep the tolerance
    // above that floor (a position accuracy of rtol·η is a velocity accuracy of rtol·ω_s·η for those modes).
    let omega_s = (0..nm).map(|m| (cell.k[2 + m][2 + m] / cell.modal_mass[m]).sqrt()).fold(0.0f64, f64::max);
    // When the oil flows freely ζ is the small remainder of the large content and volume rates, which cancel
    // to about ε times the trapped-oil pressure: keep its scale at least 1e-3 of that pressure.
    let (b_oil, _) = linear::oil_relaxation(c, &cell);
    let gq = phi * cell.gp[0] + eta.iter().enumerate().map(|(k, e)| e * cell.gp[2 + k]).sum::<faer::c64>();
    let trapped = b_oil * gq.norm() * beta / (2.0 * be);
    let zeta_scale = zeta.norm().max(1e-3 * trapped).max(1e-9 * c.oil.mean_pressure);
    for k in 0..sys.element.modelled {
        let ie = sys.ieta(k);
        for m in 0..nm {
            x0[ie + m] = eta[m].im;
            x0[ie + nm + m] = (eta[m] * faer::c64::new(0.0, omega)).im;
            scale[ie + m] = eta[m].norm().max(1e-30);
            scale[ie + nm + m] = (omega.max(omega_s) * eta[m].norm()).max(1e-30);
        }
        let iz = sys.izeta(k);
        x0[iz] = zeta.im;
        x0[iz + 1] = -zeta.im;
        scale[iz] = zeta_scale;
        scale[iz + 1] = zeta_scale;
    }
    let w_est = (PI * amplitude * amp_phi).max(1e-12);
    for k in 0..4 {
        scale[iw + k] = w_est;
    }
    sys.set_scales(scale);
    if let Some(p) = start
        && p.omega == omega
        && !p.limiter_engaged
        && p.final_state.len() == n
    {
        x0.copy_from_slice(&p.final_state);
        x0[iw..].fill(0.0);
    }
    consistent_twist(&mut sys, &mut x0)?;
    let wall = std::time::Duration::try_from_secs_f64(opts.max_wall_time).ok().filter(|d| !d.is_zero());
    let options = Radau5Options {
        rtol: Tolerance::Scalar(opts.rtol),
        atol: Tolerance::Scalar(1e-3 * opts.rtol),
        // the run's budget holds over every cycle's call together (the life-long budget fires first)
        max_steps: usize::MAX,
        step_budget: Some(opts.max_steps.max(1)),
        wall_time_budget: Some(wall.ok_or_else(|| {
            ComputeError::failed("rig", format!("max_wall_time must be > 0 s, got {}", opts.max_wall_time))
        })?),
        ..Radau5Options::default()
    };
    let xi0 = sys.scaled(&x0);
    let mut solver = Radau5::new(&sys, 0.0, &xi0, options).map_err(solver_error(omega))?;
    let period = 2.0 * PI / omega;
    let mut previous_end = xi0.clone();
    let mut convergence = f64::INFINITY;
    for cycle in 1..=opts.max_cycles {
        let t_start = (cycle - 1) as f64 * period;
        let t_end = cycle as f64 * period;
        let aux_start: Vec<f64> = sys.physical(solver.x())[iw..iw + 4].to_vec();
        let mut amp = vec![0.0f64; iw];
        let mut samples: Vec<(f64, Vec<f64>)> = Vec::with_capacity(opts.samples_per_cycle);
        let mut next_sample = 0usize;
        let mut engaged = sys.contact() != Contact::Free;
        loop {
            let stop = solver
                .integrate(&mut sys, t_end, |view| {
                    for (i, a) in amp.iter_mut().enumerate() {
                        *a = a.max(view.x()[i].abs());
                    }
                    while next_sample < opts.samples_per_cycle {
                        let ts = t_start + period * next_sample as f64 / opts.samples_per_cycle as f64;
                        if ts > view.t() {
                            break;
                        }
                        if ts >= view.t_prev() {
                            let mut xs = vec![0.0; n];
                            if view.interpolate(ts, &mut xs).is_ok() {
                                samples.push((ts, xs));
                            }
                        }
                        next_sample += 1;
                    }
                    ControlFlow::Continue(())
                })
                .map_err(|e| {
                    ComputeError::stopped(format!("rig at ω = {omega} rad/s"), e, solver.t(), solver.stats())
                })?;
            match stop {
                Stop::Reached | Stop::Interrupted => break,
                Stop::Event(ev) => {
                    sys.element.contact = sys.element.contact.after_event(ev.index);
                    engaged = true;
                }
            }
        }
        let x_end = solver.x().to_vec(); // scaled: the change is relative to each state's scale
        convergence = (0..iw)
            .map(|i| (x_end[i] - previous_end[i]).abs() / amp[i].max(1e-300))
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        previous_end = x_end.clone();
        if convergence < opts.steady_tolerance && cycle >= 2 {
            let xe = sys.physical(&x_end);
            let energy = EnergyBalance {
                work_in: xe[iw] - aux_start[0],
                slit: xe[iw + 1] - aux_start[1],
                modal: xe[iw + 2] - aux_start[2],
                limiter: xe[iw + 3] - aux_start[3],
            };
            let samples = samples.into_iter().map(|(t, x)| (t, sys.physical(&x))).collect();
            let mut point =
                measure(&mut sys, omega, amplitude, cycle, convergence, energy, engaged, samples, &solver, c);
            point.final_state = xe;
            return Ok(point);
        }
    }
    Err(ComputeError::NoConvergence {
        context: format!("rig at ω = {omega} rad/s: periodic steady state"),
        iterations: opts.max_cycles,
        reached: convergence,
        wanted: opts.steady_tolerance,
    })
}

/// Solve the algebraic balance for θ1 at t = 0 (the applied torque is zero there) by Newton.
fn consistent_twist(sys: &mut RigSystem, x: &mut [f64]) -> Result<(), ComputeError> {
    for _ in 0..50 {
        let r = sys.coupling_torque(x) - sys.torque(0.0);
        let h = 1e-7 * x[0].abs().max(1e-9);
        let mut xp = x.to_vec();
        xp[0] += h;
        let d = (sys.coupling_torque(&xp) - sys.torque(0.0) - r) / h;
        let step = r / d;
        x[0] -= step;
        if step.abs() <= 1e-14 * x[0].abs().max(1e-12) {
            return Ok(());
        }
    }
    Err(ComputeError::failed("rig", "could not find a consistent initial twist"))
}

#[allow(clippy::too_many_arguments)]
fn measure(
    sys: &mut RigSystem,
    omega: f64,
    amplitude: f64,
    cycles: usize,
    convergence: f64,
    energy: EnergyBalance,
    engaged: bool,
    raw: Vec<(f64, Vec<f64>)>,
    solver: &Radau5,
    c: &HydraulicCoupling,
) -> RigPoint {
    let t0 = raw.first().map_or(0.0, |s| s.0);
    let samples: Vec<LoopSample> = raw
        .iter()
        .map(|(t, x)| LoopSample { t: t - t0, twist: x[0], torque: sys.torque(*t), chamber: sys.chamber(x) })
        .collect();
    // extreme deflections, refined by a parabola through the neighbours of the extreme sample
    let extreme = |sign: f64| -> (f64, f64) {
        let n = samples.len();
        let (k, _) = samples.iter().enumerate().fold((0, f64::NEG_INFINITY), |(bk, bv), (i, s)| {
            if sign * s.twist > bv { (i, sign * s.twist) } else { (bk, bv) }
        });
        let (a, b, cc) = (samples[(k + n - 1) % n].twist, samples[k].twist, samples[(k + 1) % n].twist);
        let denom = a - 2.0 * b + cc;
        let off = if denom != 0.0 { 0.5 * (a - cc) / denom } else { 0.0 };
        let dt = if n > 1 { samples[1].t - samples[0].t } else { 0.0 };
        let t = raw[k].0 + off * dt;
        let phi = b - 0.25 * (a - cc) * off;
        (phi, sys.torque(t))
    };
    let (phi_max, t_at_max) = extreme(1.0);
    let (phi_min_neg, t_at_min) = extreme(-1.0);
    let phi_min = phi_min_neg;
    let k = (t_at_max - t_at_min) / (phi_max - phi_min);
    let phi_a = 0.5 * (phi_max - phi_min);
    let u = 0.5 * k * phi_a * phi_a;
    let w = energy.work_in;
    let psi = w / u;
    let cell = sys.cell().clone();
    let ks = linear::rig_complex_stiffness(c, &cell, omega);
    RigPoint {
        omega,
        amplitude,
        dynamic_stiffness: k,
        damping_factor: psi / (2.0 * PI),
        dissipated_energy: w,
        max_potential_energy: u,
        twist_range: [phi_min, phi_max],
        cycles,
        convergence,
        energy,
        catalogue: (c.catalogue.dynamic_stiffness(omega), c.catalogue.damping_factor(omega)),
        linearised: (ks.re, ks.im / ks.re),
        limiter_engaged: engaged,
        samples,
        stats: *solver.stats(),
        final_state: Vec::new(),
    }
}

/// Run the rig at several frequencies, in parallel.
pub fn sweep(c: &HydraulicCoupling, omegas: &[f64], opts: &RigOptions) -> Result<Vec<RigPoint>, ComputeError> {
    omegas.par_iter().map(|&w| run_point(c, w, opts)).collect()
}
