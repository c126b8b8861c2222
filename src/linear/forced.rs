//! Steady-state forced response to engine-order excitation across the speed range.
//!
//! Each `[[excitation]]` is a torque T·cos(h·Ω·t + φ) at its node, with h = order × (node speed / speed-node
//! speed). Excitations with the same harmonic h add as phasors; for each h and speed Ω the response is the
//! solution of Z(hΩ)·x = F. The vibratory torque of every element is reported per harmonic, and as the sum of
//! the harmonic amplitudes (an upper bound of the peak vibratory torque, reached when the phases line up).

use super::zsolve::ZSolverProto;
use crate::assembly::{Assembly, OutputKind};
use crate::error::ComputeError;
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

/// Forced response of the model's `[[excitation]]` list at `speeds` [rad/s].
pub fn forced_response(asm: &Assembly, speeds: &[f64]) -> Result<ForcedResponse, ComputeError> {
    let model = &asm.model;
    if model.excitations.is_empty() {
        return Err(ComputeError::failed("forced response", "the model has no [[excitation]]"));
    }
    let mut harmonics: Vec<f64> = Vec::new();
    for x in &model.excitations {
        let h = x.order * model.speed_ratios[x.node];
        if !harmonics.iter().any(|&g| (g - h).abs() <= 1e-12 * h) {
            harmonics.push(h);
        }
    }
    harmonics.sort_by(f64::total_cmp);
    let floor = asm.singular_frequency_floor();
    if let Some(&s) = speeds.iter().find(|&&s| harmonics.first().is_some_and(|h| h * s < floor)) {
        return Err(ComputeError::failed(
            "forced response",
            format!(
                "at {s} rad/s the lowest excitation frequency is below {floor:.3e} rad/s, where the free train's \
                 dynamic stiffness is singular (rigid-body mode)"
            ),
        ));
    }
    let outputs: Vec<usize> = (0..asm.outputs.len())
        .filter(|&i| {
            let o = &asm.outputs[i];
            // the torques; a distributed shaft's bare name repeats its `.from` end
            !matches!(o.kind, OutputKind::NodeAngle | OutputKind::NodeSpeed) && !o.alias
        })
        .collect();
    let forces: Vec<Vec<c64>> = harmonics
        .iter()
        .map(|&h| {
            let mut f = vec![c64::new(0.0, 0.0); asm.n()];
            for x in &model.excitations {
                if (x.order * model.speed_ratios[x.node] - h).abs() <= 1e-12 * h {
                    let (d, s) = asm.node_dof(x.node);
                    f[d] += c64::from_polar(x.amplitude * s, x.phase);
                }
            }
            f
        })
        .collect();
    let proto = ZSolverProto::new(&asm.pattern)?;
    let nnz = asm.pattern.nnz();
    // per speed: [output][harmonic]
    let per_speed: Vec<Vec<Vec<f64>>> = speeds
        .par_iter()
        .map(|&speed| -> Result<Vec<Vec<f64>>, ComputeError> {
            let zb = asm.dynamic_stiffness_base(speed);
            let mut solver = proto.solver();
            let mut z = vec![c64::new(0.0, 0.0); nnz];
            let mut res = vec![vec![0.0; harmonics.len()]; outputs.len()];
            for (hi, &h) in harmonics.iter().enumerate() {
                let w = h * speed;
                zb.fill(w, &mut z);
                let mut x = forces[hi].clone();
                solver.solve(&z, &mut x).map_err(|e| {
                    ComputeError::failed(format!("forced response, harmonic {h} at {speed:.4} rad/s"), e.to_string())
                })?;
                for (oi, &o) in outputs.iter().enumerate() {
                    res[oi][hi] = asm.outputs[o].value(w, &x).norm();
                }
            }
            Ok(res)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let amplitude = (0..outputs.len())
        .map(|oi| (0..harmonics.len()).map(|hi| per_speed.iter().map(|s| s[oi][hi]).collect()).collect())
        .collect();
    Ok(ForcedResponse {
        speeds: speeds.to_vec(),
        harmonics,
        names: outputs.iter().map(|&o| asm.outputs[o].name.clone()).collect(),
        amplitude,
    })
}
