//! Transfer functions H(jω) from a torque at a node to any output, by a sparse complex LDLᵀ (or LU) of the dynamic
//! stiffness Z(ω) = K + iωC − ω²M + Σ k*_e(ω) per frequency, with the symbolic analysis done once and shared
//! by the threads (frequencies run in parallel, faer sequential inside).

use crate::assembly::{Assembly, Output};
use crate::error::ComputeError;
use crate::la::ZSolverProto;
use crate::la::{LANES, Lane};
use faer::c64;
use rayon::prelude::*;
use std::f64::consts::PI;

/// A transfer function sampled at given frequencies.
#[derive(Debug, Clone)]
pub struct TransferFunction {
    /// Frequencies \[Hz\].
    pub frequency_hz: Vec<f64>,
    /// H(j2πf): output per unit input torque ([rad/(N·m)] for angles, [-] for torques).
    pub values: Vec<c64>,
}

impl TransferFunction {
    /// |H|.
    pub fn magnitude(&self) -> Vec<f64> {
        self.values.iter().map(|z| z.norm()).collect()
    }

    /// arg H \[deg\].
    pub fn phase_deg(&self) -> Vec<f64> {
        self.values.iter().map(|z| z.arg().to_degrees()).collect()
    }
}

/// Evenly spaced (inclusive) or logarithmically spaced frequencies.
pub fn frequency_grid(from: f64, to: f64, points: usize, log: bool) -> Vec<f64> {
    if points == 1 {
        return vec![from];
    }
    (0..points)
        .map(|i| {
            let t = i as f64 / (points - 1) as f64;
            if log { from * (to / from).powf(t) } else { from + (to - from) * t }
        })
        .collect()
}

/// Responses of several outputs to a unit torque at `input_node`, at speed `speed` [rad/s].
pub fn transfer(
    asm: &Assembly,
    speed: f64,
    input_node: usize,
    outputs: &[&Output],
    frequency_hz: &[f64],
) -> Result<Vec<TransferFunction>, ComputeError> {
    let floor = asm.singular_frequency_floor();
    if let Some(&f) = frequency_hz.iter().find(|&&f| 2.0 * PI * f < floor) {
        return Err(ComputeError::failed(
            "transfer function",
            format!(
                "{f} Hz is below {:.3e} Hz, where the free train's dynamic stiffness is singular (rigid-body mode)",
                floor / (2.0 * PI)
            ),
        ));
    }
    let force = asm.unit_torque(input_node);
    let zbase = asm.dynamic_stiffness_base(speed);
    let proto = ZSolverProto::new(&asm.pattern)?;
    let nnz = asm.pattern.nnz();
    let n = asm.n();
    let threads = rayon::current_num_threads().max(1);
    let chunk = frequency_hz.len().div_ceil(threads * 4).max(1);
    let rows: Vec<Vec<c64>> = frequency_hz
        .par_chunks(chunk)
        .map(|fs| -> Result<Vec<Vec<c64>>, ComputeError> {
            let mut solver = proto.solver();
            let mut zl = vec![Lane::ZERO; nnz];
            let mut z = vec![c64::new(0.0, 0.0); nnz];
            let mut x = vec![vec![c64::new(0.0, 0.0); n]; LANES];
            let mut out = Vec::with_capacity(fs.len());
            // LANES frequencies at a time, interleaved in one factorisation pass (the same bits as one by one)
            let mut groups = fs.chunks_exact(LANES);
            for g in groups.by_ref() {
                let omega: [f64; LANES] = std::array::from_fn(|l| 2.0 * PI * g[l]);
                zbase.fill_lanes(&omega, &mut zl);
                for xl in x.iter_mut() {
                    for (xi, bi) in xl.iter_mut().zip(&force) {
                        *xi = c64::new(*bi, 0.0);
                    }
                }
                let mut it = x.iter_mut();
                let mut xs: [&mut [c64]; LANES] =
                    std::array::from_fn(|_| it.next().map(|v| v.as_mut_slice()).unwrap_or_default());
                let results = solver.solve_lanes(&zl, &mut xs);
                for ((&f, r), xl) in g.iter().zip(results).zip(xs.iter()) {
                    r.map_err(|e| at_frequency(e, f))?;
                    out.push(outputs.iter().map(|o| o.value(2.0 * PI * f, xl)).collect());
                }
            }
            for &f in groups.remainder() {
                let w = 2.0 * PI * f;
                zbase.fill(w, &mut z);
                for (xi, bi) in x[0].iter_mut().zip(&force) {
                    *xi = c64::new(*bi, 0.0);
                }
                solver.solve(&z, &mut x[0]).map_err(|e| at_frequency(e, f))?;
                out.push(outputs.iter().map(|o| o.value(w, &x[0])).collect());
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect();
    Ok((0..outputs.len())
        .map(|k| TransferFunction { frequency_hz: frequency_hz.to_vec(), values: rows.iter().map(|r| r[k]).collect() })
        .collect())
}

fn at_frequency(e: ComputeError, f: f64) -> ComputeError {
    ComputeError::failed(
        format!("transfer function at {f} Hz"),
        format!("{e} (a frequency on an undamped resonance, or 0 Hz with a rigid-body mode, makes Z(ω) singular)"),
    )
}
