//! One spring/chamber cell: the spring's modal model with its exact residual flexibility, its connections
//! to the members, and the chamber volumes — condensed to a few constant matrices.
//!
//! # Kinematics (thesis §3.1–3.3)
//!
//! The spring is a free-free Euler–Bernoulli beam along x ∈ [0, L] from the inner star (r = r1) to the outer
//! member (r = r2), deflected tangentially by w(x) (absolute, positive in the ahead sense). Its connections are
//! the contact with the inner star, w(0) = r1·θ1 (tangential force only), and the clamp in the outer member,
//! w(L) = r2·θ2 and w'(L) = θ2 — exact constraints by default (thesis §3.5 uses stiff springs to avoid a
//! causality conflict; a stiff connection is available and is shown to change nothing in the operating range).
//! The pressure difference Δp = p_A − p_B loads the spring's face at i points x_j (segment centres) with
//! f_j = Δp·A_j, A_j = L·w/i (thesis eqs 3.61–3.63, the spring as i pistons).
//!
//! The beam is represented by its two rigid-body modes and N flexible modes η plus the exact residual
//! flexibility G of the modes above N (module [`crate::coupling::hydraulic::beam`]). With d = [connection dofs c; load points p],
//! u_d = R_dᵀη + G·F_d. Exact constraints give the connection forces
//!
//! ```text
//! F_c = K_e·(P·θ − R_cᵀη − G_cp·A·Δp),   K_e = (G_cc + K_c⁻¹)⁻¹,   P·θ = [r1θ1, r2θ2, θ2]
//! ```
//!
//! and the member torques −Pᵀ·F_c. Chamber A (behind the spring) and B (ahead of it) change volume with the
//! spring's deflection relative to the outer member, S = Σ A_j (w(x_j) − (r1 + x_j)θ2), and with the chamber
//! wall that moves with the inner member (thesis eq 3.54, Q_AT = A_T·r_P·φ̇):
//!
//! ```text
//! V_A = V0 + S − A_T r_P φ = V0 + g_pᵀq + s_p·Δp,   V_B = V0 − g_pᵀq − s_p·Δp,   q = [θ1, θ2, η]
//! ```
//!
//! where s_p ≥ 0 is the chamber's boundary compliance through the spring's residual flexibility. Everything
//! reduces to: a symmetric stiffness K_q on q, the modal masses and dampings, the pressure vector g_p (the
//! pressure's generalised force per unit Δp is exactly g_p, so the model conserves energy), and s_p.

use super::HydraulicCoupling;
use crate::coupling::hydraulic::beam::{Dof, Mode};
use faer::Mat;

/// The condensed constant matrices of one cell.
#[derive(Debug, Clone)]
pub struct CellModel {
    /// Number of modal coordinates (2 rigid + N flexible).
    pub nm: usize,
    /// Modal masses (translation \[kg\], rotation [kg·m²], flexible \[kg\]).
    pub modal_mass: Vec<f64>,
    /// Modal damping (0 for the rigid modes) [N·s/m].
    pub modal_damping: Vec<f64>,
    /// Symmetric stiffness on q = [θ1, θ2, η] (mixed units).
    pub k: Vec<Vec<f64>>,
    /// Pressure vector g_p: ∂V_A/∂q and the generalised force per unit Δp [m³/rad, m²].
    pub gp: Vec<f64>,
    /// Boundary compliance s_p = ∂V_A/∂Δp at fixed q [m³/Pa].
    pub sp: f64,
    /// Initial chamber volume V0 \[m³\].
    pub v0: f64,
    /// Points along the spring for shapes \[m\].
    pub load_positions: Vec<f64>,
}

impl CellModel {
    /// Build the cell's matrices from the coupling's parameters.
    pub fn new(c: &HydraulicCoupling) -> CellModel {
        let beam = c.beam();
        let l = c.spring_length();
        let (r1, r2) = (c.inner_radius(), c.outer_radius());
        let i = c.load_points();
        let xs: Vec<f64> = (0..i).map(|j| (j as f64 + 0.5) * l / i as f64).collect();
        let area = l * c.spring_width() / i as f64;
        let mut dofs = vec![Dof::deflection(0.0), Dof::deflection(l), Dof::slope(l)];
        dofs.extend(xs.iter().map(|&x| Dof::deflection(x)));
        let modal = beam.modal_model(c.modes(), c.modal_damping_ratio(), &dofs).expect("validated beam");
        let nm = modal.modes.len();
        debug_assert_eq!(modal.modes[0], Mode::Translation);
        let r = &modal.mode_matrix; // nm × nd
        let g = &modal.residual_flexibility; // nd × nd
        // K_e = (G_cc + K_c⁻¹)⁻¹
        let mut gcc = Mat::<f64>::from_fn(3, 3, |a, b| g[(a, b)]);
        if let Some(kc) = c.connection {
            for a in 0..3 {
                gcc[(a, a)] += 1.0 / kc[a];
            }
        }
        let ke = invert3(&gcc);
        // A·vectors over the load points
        let a_vec = vec![area; i];
        // G_cp·A (3), G_pc rows
        let gcp_a: Vec<f64> = (0..3).map(|a| (0..i).map(|j| g[(a, 3 + j)] * a_vec[j]).sum()).collect();
        let ke_gcp_a: Vec<f64> = (0..3).map(|a| (0..3).map(|b| ke[a][b] * gcp_a[b]).sum()).collect();
        // P (3 × 2)
        let p = [[r1, 0.0], [0.0, r2], [0.0, 1.0]];
        let nq = 2 + nm;
        let mut k = vec![vec![0.0; nq]; nq];
        // connection energy ½(Pθ − R_cᵀη)ᵀ K_e (Pθ − R_cᵀη): the map B: q → Pθ − R_cᵀη, B (3 × nq)
        let mut bmap = vec![vec![0.0; nq]; 3];
        for a in 0..3 {
            bmap[a][0] = p[a][0];
            bmap[a][1] = p[a][1];
            for m in 0..nm {
                bmap[a][2 + m] = -r[(m, a)];
            }
        }
        for x in 0..nq {
            for y in 0..nq {
                let mut v = 0.0;
                for a in 0..3 {
                    for b in 0..3 {
                        v += bmap[a][x] * ke[a][b] * bmap[b][y];
                    }
                }
                k[x][y] = v;
            }
        }
        for m in 0..nm {
            k[2 + m][2 + m] += modal.stiffnesses[m];
        }
        // pressure vector: generalised force per unit Δp = Bᵀ(K_e G_cp A) + [0, −Σ A_j r_j, R_p A] − wall
        let s_r: f64 = xs.iter().map(|&x| area * (r1 + x)).sum();
        let mut gp = vec![0.0; nq];
        for x in 0..nq {
            gp[x] = (0..3).map(|a| bmap[a][x] * ke_gcp_a[a]).sum::<f64>();
        }
        for m in 0..nm {
            gp[2 + m] += (0..i).map(|j| r[(m, 3 + j)] * a_vec[j]).sum::<f64>();
        }
        gp[1] -= s_r;
        let wall = c.wall_area * c.wall_radius;
        gp[0] -= wall;
        gp[1] += wall;
        // s_p = Aᵀ(G_pp − G_pc K_e G_cp)A
        let mut sp = 0.0;
        for a in 0..i {
            for b in 0..i {
                sp += a_vec[a] * g[(3 + a, 3 + b)] * a_vec[b];
            }
        }
        sp -= (0..3).map(|a| gcp_a[a] * ke_gcp_a[a]).sum::<f64>();
        CellModel {
            nm,
            modal_mass: modal.masses.clone(),
            modal_damping: modal.dampings.clone(),
            k,
            gp,
            sp,
            v0: c.chamber_volume(),
            load_positions: xs,
        }
    }

    /// Number of mechanical coordinates q = [θ1, θ2, η].
    pub fn nq(&self) -> usize {
        2 + self.nm
    }

    /// Generalised elastic forces −K_q·q plus the pressure's g_p·Δp, into `out` (length nq).
    pub fn forces(&self, q: &[f64], dp: f64, out: &mut [f64]) {
        for (x, o) in out.iter_mut().enumerate() {
            let kq: f64 = self.k[x].iter().zip(q).map(|(a, b)| a * b).sum();
            *o = -kq + self.gp[x] * dp;
        }
    }

    /// D = g_pᵀq, the volume change of chamber A at Δp = 0 \[m³\].
    pub fn volume_shift(&self, q: &[f64]) -> f64 {
        self.gp.iter().zip(q).map(|(a, b)| a * b).sum()
    }

    /// The rigid rotation of the whole cell by 1 rad: θ1 = θ2 = 1, η_T = r_c, η_R = 1.
    pub fn rigid_rotation(&self, c: &HydraulicCoupling) -> Vec<f64> {
        let mut q = vec![0.0; self.nq()];
        q[0] = 1.0;
        q[1] = 1.0;
        q[2] = c.inner_radius() + 0.5 * c.spring_length();
        q[3] = 1.0;
        q
    }

    /// Strain energy ½qᵀK_q q of the condensed cell (connection, residual and modal parts) \[J\].
    pub fn strain_energy(&self, q: &[f64]) -> f64 {
        let mut e = 0.0;
        for x in 0..q.len() {
            for y in 0..q.len() {
                e += q[x] * self.k[x][y] * q[y];
            }
        }
        0.5 * e
    }
}

fn invert3(m: &Mat<f64>) -> [[f64; 3]; 3] {
    let a = |i: usize, j: usize| m[(i, j)];
    let det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0))
        + a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    let mut inv = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
            let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
            inv[i][j] = (a(r0, c0) * a(r1, c1) - a(r0, c1) * a(r1, c0)) / det;
        }
    }
    inv
}

impl CellModel {
    /// Chamber pressure deviations δ = p − p̄ [δ_A, δ_B] \[Pa\] of one cell from its volume shift `d` \[m³\], its compressed-oil states
    /// ζ [-] and a starting guess \[Pa\], by Newton on the deviations δ = p − p̄, the steps limited so that p stays
    /// above the vapour pressure: ln ε(p_A) = ln(1 + (ζ_A V0/β − s_pΔp)/V_A), ln ε(p_B) = ln(1 + (ζ_B V0/β +
    /// s_pΔp)/V_B). Shared by the rig and the drive train.
    pub fn chamber_deviations(&self, oil: &super::oil::Oil, d: f64, compressed: [f64; 2], guess: [f64; 2]) -> [f64; 2] {
        let (v0, sp) = (self.v0, self.sp);
        let beta = oil.bulk_modulus;
        let pbar = oil.mean_pressure;
        let room = pbar - oil.vapour_pressure;
        let zeta = [compressed[0] * v0 / beta, compressed[1] * v0 / beta];
        let mut del = [guess[0] - pbar, guess[1] - pbar];
        for _ in 0..80 {
            let dp = del[0] - del[1];
            let va = v0 + d + sp * dp;
            let vb = v0 - d - sp * dp;
            let r = [
                oil.ln_density_ratio_deviation(del[0]) - ((zeta[0] - sp * dp) / va).ln_1p(),
                oil.ln_density_ratio_deviation(del[1]) - ((zeta[1] + sp * dp) / vb).ln_1p(),
            ];
            let de = [1.0 / oil.effective_bulk_modulus(pbar + del[0]), 1.0 / oil.effective_bulk_modulus(pbar + del[1])];
            let a = sp / va;
            let b = sp / vb;
            let j = [[de[0] + a, -a], [-b, de[1] + b]];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let mut step = [(j[1][1] * r[0] - j[0][1] * r[1]) / det, (-j[1][0] * r[0] + j[0][0] * r[1]) / det];
            // stay above the vapour pressure: at most half the way down to it per step
            for kk in 0..2 {
                let floor = -(room + del[kk]);
                if -step[kk] < 0.5 * floor {
                    step[kk] = -0.5 * floor;
                }
            }
            del[0] -= step[0];
            del[1] -= step[1];
            let scale = del[0].abs().max(del[1].abs()).max(1e-300);
            if step[0].abs().max(step[1].abs()) <= 4.0 * f64::EPSILON * scale {
                break;
            }
        }
        del
    }
}
