//! Steady-state forced response to engine-order excitation across the speed range.
//!
//! Each `[[excitation]]` is a torque T·cos(h·Ω·t + φ) at its node, with h = order × (node speed / speed-node
//! speed). Excitations with the same harmonic h add as phasors; for each h and speed Ω the response is the
//! solution of Z(hΩ)·x = F. The vibratory torque of every element is reported per harmonic, and as the sum of
//! the harmonic amplitudes (an upper bound of the peak vibratory torque, reached when the phases line up).
//!
//! The solve is written once, in [`phasor_response`]: an excitation given generically, per speed, as a list of
//! harmonics with the complex torques at their nodes ([`Excitation`]), and the complex phasor of every output
//! (element torques and node angles) kept per harmonic and speed. [`forced_response`] is that solve with the
//! model's `[[excitation]]` list ([`model_excitation`]) reduced to amplitudes, or, when the excitation depends
//! on the speed (a `[cylinders]` engine, whose gas orders follow the load of the propeller law, or the
//! propeller's blade order `propeller.blade_order_excitation`, f·k·ω_p² at harmonic Z·s_p), with
//! [`Model::order_excitations`] at each speed; the torsional vibration analysis ([`crate::linear::tva`])
//! synthesises the phasors over the engine cycle.
//!
//! # Phasor convention
//!
//! A node torque phasor T at harmonic h is the torque Re[T·e^{ihΩt}] = |T|·cos(hΩt + arg T) [N·m], with Ω the
//! speed node's speed [rad/s] and h the harmonic per speed-node revolution [-]; every output phasor X is
//! Re[X·e^{ihΩt}] in the output's unit.

use crate::assembly::{Assembly, OutputKind};
use crate::error::ComputeError;
use crate::la::ZSolverProto;
use crate::model::Model;
use faer::c64;
use rayon::prelude::*;

/// Vibratory torques of every element output across speeds.
#[derive(Debug, Clone)]
pub struct ForcedResponse {
    /// Speeds of the speed node [rad/s].
    pub speeds: Vec<f64>,
    /// Harmonics h (per speed-node revolution) [-].
    pub harmonics: Vec<f64>,
    /// Output names (element torques; distributed shafts at both ends).
    pub names: Vec<String>,
    /// `amplitude[output][harmonic][speed]` [N·m].
    pub amplitude: Vec<Vec<Vec<f64>>>,
}

impl ForcedResponse {
    /// Σ over harmonics of the amplitude, per output and speed [N·m].
    pub fn total(&self, output: usize) -> Vec<f64> {
        (0..self.speeds.len()).map(|s| self.amplitude[output].iter().map(|h| h[s]).sum()).collect()
    }
}

/// The node torques of one harmonic: h per speed-node revolution [-], and (node index in
/// [`Model::nodes`](crate::model::Model::nodes), torque phasor [N·m]) pairs (module doc for the convention).
pub type HarmonicLoad = (f64, Vec<(usize, c64)>);

/// An excitation: the harmonics and node torques at a speed of the speed node [rad/s]. The engine's gas
/// harmonics depend on the load along the propeller law, so the list may change with the speed.
pub trait Excitation: Fn(f64) -> Vec<HarmonicLoad> + Sync {}

impl<F: Fn(f64) -> Vec<HarmonicLoad> + Sync> Excitation for F {}

/// The response at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedResponse {
    /// The harmonics h of the excitation at this speed (per speed-node revolution), in the order given [-].
    pub harmonics: Vec<f64>,
    /// The node torques of each harmonic, as the excitation gave them: (node, phasor [N·m]).
    pub loads: Vec<Vec<(usize, c64)>>,
    /// `phasors[harmonic][output]`: the complex phasor of each output of [`PhasorResponse::outputs`], in its
    /// unit (N·m for a torque, rad for a node angle).
    pub phasors: Vec<Vec<c64>>,
}

/// The phasor forced response: every output's phasor per harmonic and speed.
#[derive(Debug, Clone, PartialEq)]
pub struct PhasorResponse {
    /// Speeds of the speed node [rad/s].
    pub speeds: Vec<f64>,
    /// Indices in [`Assembly::outputs`] of the outputs kept: node angles and element torques (no node speeds, no
    /// aliases).
    pub outputs: Vec<usize>,
    /// Their names.
    pub names: Vec<String>,
    /// One response per speed, in the order of `speeds`.
    pub per_speed: Vec<SpeedResponse>,
}

impl PhasorResponse {
    /// Position in [`PhasorResponse::outputs`] of the assembly output `output`.
    pub fn position(&self, output: usize) -> Option<usize> {
        self.outputs.iter().position(|&o| o == output)
    }
}

/// True for the outputs that are element torques (not node angles or speeds, not aliases).
pub(crate) fn is_torque(o: &crate::assembly::Output) -> bool {
    // a distributed shaft's bare name repeats its `.from` end
    !matches!(o.kind, OutputKind::NodeAngle | OutputKind::NodeSpeed) && !o.alias
}

/// Check one speed's excitation: finite harmonics above the singular floor, nodes that exist, finite torques.
fn check_loads(asm: &Assembly, speed: f64, loads: &[HarmonicLoad], floor: f64) -> Result<(), ComputeError> {
    let context = || format!("forced response, excitation at {speed:.4} rad/s");
    for (h, torques) in loads {
        if !h.is_finite() || *h <= 0.0 {
            return Err(ComputeError::failed(context(), format!("harmonic {h}: it must be a finite number > 0")));
        }
        if h * speed < floor {
            return Err(ComputeError::failed(
                "forced response",
                format!(
                    "at {speed} rad/s the lowest excitation frequency is below {floor:.3e} rad/s, where the free \
                     train's dynamic stiffness is singular (rigid-body mode)"
                ),
            ));
        }
        for &(node, t) in torques {
            if node >= asm.model.nodes.len() {
                return Err(ComputeError::failed(
                    context(),
                    format!("harmonic {h}: node {node} does not exist ({} nodes)", asm.model.nodes.len()),
                ));
            }
            if !t.re.is_finite() || !t.im.is_finite() {
                return Err(ComputeError::failed(
                    context(),
                    format!("harmonic {h}: the torque at node {node} is {t}, it must be finite"),
                ));
            }
        }
    }
    Ok(())
}

/// The phasor forced response at `speeds` [rad/s] of the speed node to `excitation`: for each speed Ω and each
/// harmonic h it gives, the solution of Z(hΩ)·x = F and the phasor of every kept output (see
/// [`PhasorResponse::outputs`]).
///
/// Each speed is solved on its own (rayon over speeds), so the result is the same for any thread count; an error is
/// the one of the lowest failing speed in the order given.
pub fn phasor_response(
    asm: &Assembly,
    speeds: &[f64],
    excitation: &impl Excitation,
) -> Result<PhasorResponse, ComputeError> {
    let outputs: Vec<usize> = (0..asm.outputs.len())
        .filter(|&i| {
            let o = &asm.outputs[i];
            !matches!(o.kind, OutputKind::NodeSpeed) && !o.alias
        })
        .collect();
    solve_speeds(asm, speeds, excitation, &outputs).map(|per_speed| PhasorResponse {
        speeds: speeds.to_vec(),
        names: outputs.iter().map(|&o| asm.outputs[o].name.clone()).collect(),
        outputs,
        per_speed,
    })
}

/// The solve of [`phasor_response`] for the outputs `outputs` (indices in [`Assembly::outputs`]).
fn solve_speeds(
    asm: &Assembly,
    speeds: &[f64],
    excitation: &impl Excitation,
    outputs: &[usize],
) -> Result<Vec<SpeedResponse>, ComputeError> {
    let floor = asm.singular_frequency_floor();
    let proto = ZSolverProto::new(&asm.pattern)?;
    let nnz = asm.pattern.nnz();
    speeds
        .par_iter()
        .map(|&speed| -> Result<SpeedResponse, ComputeError> {
            let loads = excitation(speed);
            check_loads(asm, speed, &loads, floor)?;
            let zb = asm.dynamic_stiffness_base(speed);
            let mut solver = proto.solver();
            let mut z = vec![c64::new(0.0, 0.0); nnz];
            let mut phasors = Vec::with_capacity(loads.len());
            for (h, torques) in &loads {
                let w = h * speed;
                zb.fill(w, &mut z);
                let mut x = vec![c64::new(0.0, 0.0); asm.n()];
                for &(node, t) in torques {
                    let (d, s) = asm.node_dof(node);
                    x[d] += if s == 1.0 { t } else { t * s };
                }
                solver.solve(&z, &mut x).map_err(|e| {
                    ComputeError::failed(format!("forced response, harmonic {h} at {speed:.4} rad/s"), e.to_string())
                })?;
                phasors.push(outputs.iter().map(|&o| asm.outputs[o].value(w, &x)).collect());
            }
            let (harmonics, loads) = loads.into_iter().unzip();
            Ok(SpeedResponse { harmonics, loads, phasors })
        })
        .collect::<Vec<_>>()
        // the first failure in speed order, whichever thread met it first
        .into_iter()
        .collect()
}

/// The harmonics h of the model's `[[excitation]]` list (order × node speed ratio), each once, ascending [-].
fn excitation_harmonics(model: &Model) -> Vec<f64> {
    let mut harmonics: Vec<f64> = Vec::new();
    for x in &model.excitations {
        let h = x.order * model.speed_ratios[x.node];
        if !harmonics.iter().any(|&g| (g - h).abs() <= 1e-12 * h) {
            harmonics.push(h);
        }
    }
    harmonics.sort_by(f64::total_cmp);
    harmonics
}

/// The model's `[[excitation]]` list as an [`Excitation`]: each T·cos(order·Ω_node·t + φ) is the torque phasor
/// T·e^{iφ} at its node in harmonic h = order × (node speed / speed-node speed); excitations with the same h
/// (within 1e-12 relative) share one harmonic, ascending in h. The same at every speed.
pub fn model_excitation(model: &Model) -> impl Excitation + use<> {
    let loads: Vec<HarmonicLoad> = excitation_harmonics(model)
        .into_iter()
        .map(|h| {
            let torques = model
                .excitations
                .iter()
                .filter(|x| (x.order * model.speed_ratios[x.node] - h).abs() <= 1e-12 * h)
                .map(|x| (x.node, c64::from_polar(x.amplitude, x.phase)))
                .collect();
            (h, torques)
        })
        .collect();
    move |_speed: f64| loads.clone()
}

/// Forced response of the model's excitations at `speeds` [rad/s]: the amplitudes of the phasor response
/// ([`phasor_response`] with [`model_excitation`], or with [`Model::order_excitations`] at each speed when the
/// model has `[cylinders]` or a propeller blade order).
pub fn forced_response(asm: &Assembly, speeds: &[f64]) -> Result<ForcedResponse, ComputeError> {
    let model = &asm.model;
    if model.excitations.is_empty() && model.cylinders.is_none() && model.blade_order_harmonic().is_none() {
        return Err(ComputeError::failed(
            "forced response",
            "the model has no [[excitation]], no [cylinders] and no propeller.blade_order_excitation",
        ));
    }
    let outputs: Vec<usize> = (0..asm.outputs.len()).filter(|&i| is_torque(&asm.outputs[i])).collect();
    let (harmonics, per_speed) = if model.cylinders.is_none() && model.blade_order_harmonic().is_none() {
        (excitation_harmonics(model), solve_speeds(asm, speeds, &model_excitation(model), &outputs)?)
    } else {
        // the engine by cylinder: its gas and inertia orders at the load of each speed (the propeller law), with
        // the [[excitation]] list and the propeller's blade order (∝ ω_p²); the orders are the gas table's and Z·s_p
        // at every speed, so the harmonics are too
        let loads = |speed: f64| {
            model.order_excitations(speed, None).map_err(|e| {
                ComputeError::failed(format!("forced response at {speed:.4} rad/s"), format!("engine excitation: {e}"))
            })
        };
        // once per speed, before the solves, so that an error stops the sweep with its speed
        let per_speed = speeds.iter().map(|&s| loads(s)).collect::<Result<Vec<_>, _>>()?;
        let harmonics: Vec<f64> = per_speed.first().map_or(Vec::new(), |l| l.iter().map(|(h, _)| *h).collect());
        let at = |speed: f64| {
            speeds.iter().position(|s| s.to_bits() == speed.to_bits()).map_or(Vec::new(), |i| per_speed[i].clone())
        };
        (harmonics, solve_speeds(asm, speeds, &at, &outputs)?)
    };
    let amplitude = (0..outputs.len())
        .map(|oi| (0..harmonics.len()).map(|hi| per_speed.iter().map(|s| s.phasors[hi][oi].norm()).collect()).collect())
        .collect();
    Ok(ForcedResponse {
        speeds: speeds.to_vec(),
        harmonics,
        names: outputs.iter().map(|&o| asm.outputs[o].name.clone()).collect(),
        amplitude,
    })
}
