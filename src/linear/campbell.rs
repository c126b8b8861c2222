//! Campbell tables: damped natural frequencies and damping ratios against speed, order lines, and the crossing
//! speeds found by root finding (Brent, `roots` crate) on f_j(n) − order·r·n/60, re-evaluating the
//! speed-dependent elements (propeller damping, catalogue couplings at each mode's own frequency) at every
//! trial speed.

use super::modes::{ModeOptions, UndampedMode, damped_modes, undamped_modes};
use crate::assembly::Assembly;
use crate::error::ComputeError;
use crate::model::rad_s_to_rpm;
use rayon::prelude::*;
use std::f64::consts::PI;

/// An order line: excitation frequency = order·(speed of its node) = order·ratio·Ω.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderLine {
    /// Order per revolution of the exciting node [-].
    pub order: f64,
    /// Speed of the exciting node relative to the speed node [-].
    pub ratio: f64,
    /// Label for tables ("engine 7", "blade 4").
    pub label: String,
}

impl OrderLine {
    /// Excitation frequency at speed-node speed Ω \[Hz\].
    pub fn frequency_hz(&self, speed: f64) -> f64 {
        self.order * self.ratio * speed / (2.0 * PI)
    }
}

/// The engine orders and the blade orders Z and 2Z of a model's `[operating]` section.
pub fn default_order_lines(asm: &Assembly) -> Vec<OrderLine> {
    let model = &asm.model;
    let mut lines = Vec::new();
    if let Some(op) = &model.operating {
        let er = model.speed_ratios[op.engine_node];
        for &o in &op.engine_orders {
            lines.push(OrderLine { order: o, ratio: er, label: format!("engine {}", fmt_order(o)) });
        }
        if let Some(z) = op.blades {
            let pr = model.propeller.as_ref().map_or(1.0, |p| model.speed_ratios[p.node]);
            for mult in [1u32, 2] {
                let o = f64::from(z * mult);
                lines.push(OrderLine { order: o, ratio: pr, label: format!("blade {}", fmt_order(o)) });
            }
        }
    }
    lines
}

fn fmt_order(o: f64) -> String {
    if o.fract() == 0.0 { format!("{o:.0}") } else { format!("{o}") }
}

/// A resonance: a mode's frequency equals an order line's.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Mode number (1 = lowest damped pair).
    pub mode: usize,
    /// Order [-].
    pub order: f64,
    /// Order-line label.
    pub label: String,
    /// Crossing speed of the speed node [rad/s].
    pub speed: f64,
    /// Frequency at the crossing \[Hz\].
    pub frequency_hz: f64,
}

impl Crossing {
    /// Crossing speed \[rpm\].
    pub fn speed_rpm(&self) -> f64 {
        rad_s_to_rpm(self.speed)
    }
}

/// Campbell table.
#[derive(Debug, Clone)]
pub struct Campbell {
    /// Speeds of the speed node [rad/s].
    pub speeds: Vec<f64>,
    /// Per mode: damped frequency \[Hz\] at each speed (NaN where the mode is overdamped or absent).
    pub frequency_hz: Vec<Vec<f64>>,
    /// Per mode: damping ratio [-] at each speed.
    pub damping_ratio: Vec<Vec<f64>>,
    /// Order lines drawn.
    pub orders: Vec<OrderLine>,
    /// Crossings, sorted by speed.
    pub crossings: Vec<Crossing>,
    /// Relative tolerance of the crossing speeds [-].
    pub crossing_tolerance: f64,
}

/// Damped frequencies \[Hz\] and damping ratios of the lowest `count` pairs at one speed (`und`: the undamped
/// modes, which do not depend on speed).
fn at_speed(
    asm: &Assembly,
    und: &[UndampedMode],
    speed: f64,
    count: usize,
) -> Result<(Vec<f64>, Vec<f64>), ComputeError> {
    let opts = ModeOptions { speed, count: Some(count), ..ModeOptions::default() };
    let (damped, _) = damped_modes(asm, count, und, &opts)?;
    Ok((damped.iter().map(|d| d.frequency_hz()).collect(), damped.iter().map(|d| d.damping_ratio()).collect()))
}

/// Campbell table over `speeds` (speed node, [rad/s]) for the lowest `count` damped pairs.
pub fn campbell(asm: &Assembly, speeds: &[f64], count: usize, orders: &[OrderLine]) -> Result<Campbell, ComputeError> {
    let und = undamped_modes(asm, (count + asm.rigid_modes).min(asm.n()), &ModeOptions::default())?;
    // without the propeller law nothing in the damped problem depends on speed: one solve serves every speed
    // (the same bits a solve per speed would give, since the solve is deterministic)
    let rows: Vec<(Vec<f64>, Vec<f64>)> = if asm.is_speed_dependent() || speeds.is_empty() {
        speeds.par_iter().map(|&s| at_speed(asm, &und, s, count)).collect::<Result<Vec<_>, _>>()?
    } else {
        vec![at_speed(asm, &und, speeds[0], count)?; speeds.len()]
    };
    let nmodes = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let mut frequency_hz = vec![vec![f64::NAN; speeds.len()]; nmodes];
    let mut damping_ratio = vec![vec![f64::NAN; speeds.len()]; nmodes];
    for (i, (f, z)) in rows.iter().enumerate() {
        for j in 0..f.len() {
            frequency_hz[j][i] = f[j];
            damping_ratio[j][i] = z[j];
        }
    }
    let tol = 1e-12;
    // brackets (mode, line, interval) first, then the root finding in parallel
    let mut brackets = Vec::new();
    let mut crossings = Vec::new();
    for (j, fj) in frequency_hz.iter().enumerate() {
        for (l, line) in orders.iter().enumerate() {
            let g = |i: usize| fj[i] - line.frequency_hz(speeds[i]);
            for i in 0..speeds.len().saturating_sub(1) {
                let (ga, gb) = (g(i), g(i + 1));
                if !(ga.is_finite() && gb.is_finite()) {
                    continue;
                }
                // a root on a grid point is counted once, in the interval it starts
                if ga == 0.0 || (ga > 0.0) != (gb > 0.0) && gb != 0.0 {
                    brackets.push((j, l, i, ga, gb));
                }
            }
            // a root exactly at the last grid point
            if let Some(last) = speeds.len().checked_sub(1)
                && g(last) == 0.0
            {
                crossings.push(Crossing {
                    mode: j + 1,
                    order: line.order,
                    label: line.label.clone(),
                    speed: speeds[last],
                    frequency_hz: fj[last],
                });
            }
        }
    }
    let refined: Vec<Crossing> = brackets
        .par_iter()
        .map(|&(j, l, i, ga, gb)| -> Result<Crossing, ComputeError> {
            let line = &orders[l];
            let (speed, f) = refine(asm, &und, j, count, line, (speeds[i], speeds[i + 1]), (ga, gb), tol)?;
            Ok(Crossing { mode: j + 1, order: line.order, label: line.label.clone(), speed, frequency_hz: f })
        })
        .collect::<Result<Vec<_>, _>>()?;
    crossings.extend(refined);
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(Campbell {
        speeds: speeds.to_vec(),
        frequency_hz,
        damping_ratio,
        orders: orders.to_vec(),
        crossings,
        crossing_tolerance: tol,
    })
}

/// Relative x-convergence for `roots` (its `SimpleConvergency` is absolute).
struct Relative {
    rtol: f64,
    max_iter: usize,
}

impl roots::Convergency<f64> for Relative {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= self.rtol * x1.abs().max(x2.abs())
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= self.max_iter
    }
}

/// The crossing speed in [a, b] (and the mode's frequency there \[Hz\]) by Brent's method on
/// g(n) = f_j(n) − f_line(n). With speed-dependent elements f_j(n) is re-evaluated at every trial speed by
/// continuing the mode's eigenpair from the bracket (polishing), with a full solve as the fallback.
#[allow(clippy::too_many_arguments)]
fn refine(
    asm: &Assembly,
    und: &[UndampedMode],
    mode: usize,
    count: usize,
    line: &OrderLine,
    (a, b): (f64, f64),
    (ga, gb): (f64, f64),
    tol: f64,
) -> Result<(f64, f64), ComputeError> {
    let fa = ga + line.frequency_hz(a);
    let fb = gb + line.frequency_hz(b);
    if ga == 0.0 {
        return Ok((a, fa));
    }
    if gb == 0.0 {
        return Ok((b, fb));
    }
    // catalogue couplings alone do not make the damped frequencies speed-dependent; the propeller law does
    if !asm.is_speed_dependent() {
        // f_j is the same at every speed: the root of a linear function
        let mut conv = Relative { rtol: tol, max_iter: 200 };
        let root = roots::find_root_brent(a, b, |s| fa - line.frequency_hz(s), &mut conv);
        return root.map(|s| (s, fa)).map_err(|e| brent_failure(mode, line, a, b, e));
    }
    let opts = ModeOptions { speed: a, count: Some(count), ..ModeOptions::default() };
    let (damped, _) = damped_modes(asm, count, und, &opts)?;
    let start = damped.get(mode).ok_or_else(|| ComputeError::failed("Campbell crossing", "mode vanished"))?;
    let lu = std::cell::RefCell::new(crate::la::ZSolver::new(&asm.pattern)?);
    let current = std::cell::RefCell::new(crate::la::qep::QepPair {
        value: start.eigenvalue,
        vector: start.vector.clone(),
        residual: start.residual,
    });
    let failure = std::cell::RefCell::new(None::<ComputeError>);
    let band = (fa.min(fb) - (fa - fb).abs() - 1e-9 * fa.abs(), fa.max(fb) + (fa - fb).abs() + 1e-9 * fa.abs());
    let f_at = |s: f64| -> Result<f64, ComputeError> {
        let guess = current.borrow().clone();
        if let Some(p) = super::modes::continue_pair(asm, s, &mut lu.borrow_mut(), guess)? {
            let f = p.value.im / (2.0 * PI);
            if f >= band.0 && f <= band.1 {
                *current.borrow_mut() = p;
                return Ok(f);
            }
        }
        // fall back to a full solve at this speed
        let (f, _) = at_speed(asm, und, s, count)?;
        f.get(mode).copied().ok_or_else(|| ComputeError::failed("Campbell crossing", "mode vanished"))
    };
    let g = |s: f64| -> f64 {
        match f_at(s) {
            Ok(f) => f - line.frequency_hz(s),
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                f64::NAN
            }
        }
    };
    let mut conv = Relative { rtol: tol, max_iter: 200 };
    let root = roots::find_root_brent(a, b, g, &mut conv);
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    let s = root.map_err(|e| brent_failure(mode, line, a, b, e))?;
    let f = f_at(s)?;
    Ok((s, f))
}

fn brent_failure(mode: usize, line: &OrderLine, a: f64, b: f64, e: roots::SearchError) -> ComputeError {
    ComputeError::failed(
        format!("Campbell crossing of mode {} with {}", mode + 1, line.label),
        format!("root finding between {:.6} and {:.6} rpm failed: {e:?}", rad_s_to_rpm(a), rad_s_to_rpm(b)),
    )
}
