//! The coupling linearised about rest (mean pressure, no twist): its complex dynamic stiffness, analytically.
//!
//! Linearising the chamber state relation ε(p)·V = V0(1 + z/β) (z: the oil content in pressure units) and the
//! slit law (conductance G_s at Δp = 0) gives a first-order relaxation of the pressure difference:
//!
//! ```text
//! Δp = −b·r(ω)·g_pᵀq,   r(ω) = iω/(iω + ω_c),
//! b = (2β_e/V0)/(1 + 2β_e s_p/V0),   ω_c = (2β G_s/V0)·(β_e/β)/(1 + 2β_e s_p/V0)
//! ```
//!
//! (β_e = β_eff at the mean pressure). The oil thus adds the stiffness b·r(ω)·g_p g_pᵀ to the cell: nothing
//! at ω ≪ ω_c (free oil), the trapped-oil stiffness at ω ≫ ω_c, and its loss in between. The cell's dynamic
//! stiffness K_q + b·r·g gᵀ + iωB − ω²M is condensed onto the member angles.

use super::{CellModel, HydraulicCoupling};
use faer::c64;
use faer::prelude::*;

/// The linearised oil relaxation: (b [Pa/m³], ω_c [rad/s]).
pub fn oil_relaxation(c: &HydraulicCoupling, cell: &CellModel) -> (f64, f64) {
    let beta = c.oil.bulk_modulus;
    let be = c.oil.effective_bulk_modulus(c.oil.mean_pressure);
    let v0 = cell.v0;
    let denom = 1.0 + 2.0 * be * cell.sp / v0;
    let b = 2.0 * be / v0 / denom;
    let gs = c.slit().conductance(0.0);
    let wc = 2.0 * beta * gs / v0 * (be / beta) / denom;
    (b, wc)
}

/// Dynamic stiffness matrix of one cell on q = [θ1, θ2, η] at ω (complex, symmetric).
fn cell_dynamic(c: &HydraulicCoupling, cell: &CellModel, omega: f64) -> Mat<c64> {
    let nq = cell.nq();
    let (b, wc) = oil_relaxation(c, cell);
    let r = if wc.is_finite() { c64::new(0.0, omega) / c64::new(wc, omega) } else { c64::new(0.0, 0.0) };
    let r = if omega == 0.0 { c64::new(0.0, 0.0) } else { r };
    Mat::<c64>::from_fn(nq, nq, |x, y| {
        let mut z = c64::new(cell.k[x][y], 0.0) + r * (b * cell.gp[x] * cell.gp[y]);
        if x == y && x >= 2 {
            let m = x - 2;
            z += c64::new(-omega * omega * cell.modal_mass[m], omega * cell.modal_damping[m]);
        }
        z
    })
}

/// 2 × 2 dynamic stiffness of the whole coupling (n cells) between the member angles θ1, θ2, the internal
/// coordinates condensed; member inertias J1, J2 not included [N·m/rad].
pub fn member_dynamic_stiffness(c: &HydraulicCoupling, cell: &CellModel, omega: f64) -> [[c64; 2]; 2] {
    let z = cell_dynamic(c, cell, omega);
    let nq = cell.nq();
    let m = nq - 2;
    let zee = Mat::<c64>::from_fn(m, m, |a, b| z[(2 + a, 2 + b)]);
    let zem = Mat::<c64>::from_fn(m, 2, |a, b| z[(2 + a, b)]);
    let x = zee.partial_piv_lu().solve(&zem);
    let n = c.cells() as f64;
    let mut out = [[c64::new(0.0, 0.0); 2]; 2];
    for a in 0..2 {
        for b in 0..2 {
            let mut v = z[(a, b)];
            for k in 0..m {
                v -= z[(a, 2 + k)] * x[(k, b)];
            }
            out[a][b] = v * n;
        }
    }
    out
}

/// Complex stiffness k*(ω) = T/φ of the coupling with the outer member clamped and a massless inner member
/// (the virtual test rig, thesis §4.3) [N·m/rad].
pub fn rig_complex_stiffness(c: &HydraulicCoupling, cell: &CellModel, omega: f64) -> c64 {
    member_dynamic_stiffness(c, cell, omega)[0][0]
}

/// The linearised rig's periodic response to T_a·sin ωt: complex amplitudes (φ̂ \[rad\], η̂, Δp̂ \[Pa\]) with
/// x(t) = Im(x̂·e^{iωt}).
pub fn rig_linear_response(
    c: &HydraulicCoupling,
    cell: &CellModel,
    omega: f64,
    amplitude: f64,
) -> (c64, Vec<c64>, c64) {
    let z = cell_dynamic(c, cell, omega);
    let m = cell.nq() - 2;
    let zee = Mat::<c64>::from_fn(m, m, |a, b| z[(2 + a, 2 + b)]);
    let ze1 = Mat::<c64>::from_fn(m, 1, |a, _| z[(2 + a, 0)]);
    let x = zee.partial_piv_lu().solve(&ze1);
    let kstar = rig_complex_stiffness(c, cell, omega);
    let phi = c64::new(amplitude, 0.0) / kstar;
    let eta: Vec<c64> = (0..m).map(|k| -x[(k, 0)] * phi).collect();
    // Δp = −b·r·gᵀq, and u from Δp = a·u − b·gᵀq: u = (Δp + b·gᵀq)/a
    let (b, wc) = oil_relaxation(c, cell);
    let r =
        if omega == 0.0 || !wc.is_finite() { c64::new(0.0, 0.0) } else { c64::new(0.0, omega) / c64::new(wc, omega) };
    let gq = phi * cell.gp[0] + eta.iter().enumerate().map(|(k, e)| e * cell.gp[2 + k]).sum::<c64>();
    let dp = -(r * b) * gq;
    (phi, eta, dp)
}
