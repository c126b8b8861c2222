//! The virtual test rig as a differential-algebraic system for the built-in solver.
//!
//! The outer member is clamped (θ2 = 0); the inner member is massless (the thesis leaves the member inertias
//! out, §4.3, so the loop shows the coupling alone) and carries the harmonic torque T(t) = T_a·sin ωt, so its
//! angle is algebraic: 0 = T(t) + n·F₁(q, Δp) + T_lim(φ). In limiter contact the limiter's damper b·φ̇ makes it
//! differential (E = b on that row): the mass matrix changes at the contact events, which the solver reads
//! after each terminal event.
//!
//! States: x = [θ1, η (nm), η̇ (nm), ζ_A, ζ_B, W, D_slit, D_modal, D_lim]. ζ is a chamber's compressed oil
//! volume in pressure units: its oil content is c_A = V0 + g_pᵀq + ζ_A·V0/β (c_B = V0 − g_pᵀq + ζ_B·V0/β), so
//! that ζ stays of the order of the pressure even when the oil flows freely and the contents change by
//! percent — the pressure then follows from ln ε(p_A) = ln(1 + (ζ_A V0/β − s_pΔp)/V_A) with no cancellation.
//! The oil balance ċ_A = −q becomes ζ̇_A + (β/V0)·g_pᵀq̇ = −(β/V0)·q: a constant, non-diagonal mass matrix,
//! because the massless inner member's θ̇1 appears there. The last four are energy integrals: W = −∫φ·Ṫ dt (over a period equal to ∮T dφ, the work put in), and the energy dissipated by
//! the slit (q·(G(p_A) − G(p_B)), exact for the compressible oil), the modal damping and the limiter damper.

use crate::coupling::hydraulic::{CellModel, HydraulicCoupling, SlitLaw};
use crate::solver::{EventDirection, EventSpec, MassMatrix, OdeSystem, Rhs};

/// Limiter contact state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// |φ| < φ_lim.
    Free,
    /// φ ≥ φ_lim.
    Positive,
    /// φ ≤ −φ_lim.
    Negative,
}

/// The rig's DAE.
pub struct RigSystem {
    /// Coupling parameters.
    pub coupling: HydraulicCoupling,
    /// Condensed cell.
    pub cell: CellModel,
    slit: SlitLaw,
    /// Torque amplitude T_a [N·m].
    pub amplitude: f64,
    /// Frequency ω [rad/s].
    pub omega: f64,
    /// Limiter contact.
    pub contact: Contact,
    /// Cells modelled explicitly (1: one cell scaled by n; n: every cell).
    pub modelled: usize,
    /// Last pressures per modelled cell (Newton start) \[Pa\].
    pressure_cache: Vec<[f64; 2]>,
    q: Vec<f64>,
    f: Vec<f64>,
    /// State scales: the solver integrates ξ = x/scale (every state O(1), so finite-difference increments
    /// and tolerances mean the same for all of them).
    scale: Vec<f64>,
    /// Scale of the torque balance (the algebraic row) [N·m].
    torque_scale: f64,
    xbuf: Vec<f64>,
}

/// Pressures, flows and volumes at one state (for plots and checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChamberState {
    /// p_A, p_B \[Pa\].
    pub pressure: [f64; 2],
    /// V_A, V_B \[m³\].
    pub volume: [f64; 2],
    /// Slit flow A → B (oil content per time) [m³/s].
    pub flow: f64,
    /// p_A − p_B, computed from the deviations (exact to the last digit) \[Pa\].
    pub pressure_difference: f64,
}

impl RigSystem {
    /// A rig for `coupling` driven at `omega` with amplitude `amplitude`, one cell modelled and scaled by n.
    pub fn new(coupling: &HydraulicCoupling, amplitude: f64, omega: f64) -> Self {
        Self::with_cells(coupling, amplitude, omega, 1)
    }

    /// A rig modelling `modelled` cells explicitly, each weighted n/modelled.
    pub fn with_cells(coupling: &HydraulicCoupling, amplitude: f64, omega: f64, modelled: usize) -> Self {
        let cell = CellModel::new(coupling);
        let nq = cell.nq();
        let modelled = modelled.max(1);
        let n = 1 + modelled * (2 * cell.nm + 2) + 4;
        RigSystem {
            modelled,
            scale: vec![1.0; n],
            torque_scale: amplitude.max(1e-300),
            xbuf: vec![0.0; n],
            slit: coupling.slit(),
            coupling: coupling.clone(),
            cell,
            amplitude,
            omega,
            contact: Contact::Free,
            pressure_cache: vec![[coupling.oil.mean_pressure; 2]; modelled],
            q: vec![0.0; nq],
            f: vec![0.0; nq],
        }
    }

    /// Modal coordinates count.
    pub fn nm(&self) -> usize {
        self.cell.nm
    }

    /// Index of the first modal coordinate of modelled cell `k`.
    pub fn ieta(&self, k: usize) -> usize {
        1 + k * (2 * self.cell.nm + 2)
    }

    /// Index of ζ_A of modelled cell `k` (ζ_B follows).
    pub fn izeta(&self, k: usize) -> usize {
        self.ieta(k) + 2 * self.cell.nm
    }

    /// Index of ζ_A of the first cell.
    pub fn iz(&self) -> usize {
        self.izeta(0)
    }

    /// Index of the first energy integral W.
    pub fn iw(&self) -> usize {
        1 + self.modelled * (2 * self.cell.nm + 2)
    }

    /// Weight of a modelled cell: n/modelled.
    fn weight(&self) -> f64 {
        self.coupling.cells as f64 / self.modelled as f64
    }

    /// Applied torque T(t) [N·m].
    pub fn torque(&self, t: f64) -> f64 {
        self.amplitude * (self.omega * t).sin()
    }

    /// dT/dt [N·m/s].
    fn torque_rate(&self, t: f64) -> f64 {
        self.amplitude * self.omega * (self.omega * t).cos()
    }

    /// Chamber pressures from the compressed volumes ζ and the mechanical state, by Newton on the deviations
    /// δ = p − p̄, the steps limited so that p stays above the vapour pressure:
    /// ln ε(p_A) = ln(1 + (ζ_A V0/β − s_pΔp)/V_A), ln ε(p_B) = ln(1 + (ζ_B V0/β + s_pΔp)/V_B).
    pub fn chamber(&mut self, x: &[f64]) -> ChamberState {
        self.chamber_of(x, 0)
    }

    /// [`Self::chamber`] of modelled cell `k` (also leaves that cell's q in `self.q`).
    pub fn chamber_of(&mut self, x: &[f64], k: usize) -> ChamberState {
        let nm = self.cell.nm;
        let ie = self.ieta(k);
        self.q[0] = x[0];
        self.q[1] = 0.0;
        self.q[2..2 + nm].copy_from_slice(&x[ie..ie + nm]);
        let d = self.cell.volume_shift(&self.q);
        let iz = self.izeta(k);
        let (v0, sp) = (self.cell.v0, self.cell.sp);
        let oil = &self.coupling.oil;
        let del = self.cell.chamber_deviations(oil, d, [x[iz], x[iz + 1]], self.pressure_cache[k]);
        let pbar = oil.mean_pressure;
        let p = [pbar + del[0], pbar + del[1]];
        let dp = del[0] - del[1];
        let vol = [v0 + d + sp * dp, v0 - d - sp * dp];
        self.pressure_cache[k] = p;
        let up = if dp >= 0.0 { del[0] } else { del[1] };
        let flow = oil.ln_density_ratio_deviation(up).exp() * self.slit.flow(dp);
        ChamberState { pressure: p, volume: vol, flow, pressure_difference: dp }
    }

    /// Torque of the coupling on its inner member, per the whole coupling (springs, oil, limiter spring)
    /// [N·m]; the applied torque balances it in the rig.
    pub fn coupling_torque(&mut self, x: &[f64]) -> f64 {
        let mut t = self.limiter_spring(x[0]);
        for k in 0..self.modelled {
            let ch = self.chamber_of(x, k);
            self.cell.forces(&self.q, ch.pressure_difference, &mut self.f);
            t += self.weight() * self.f[0];
        }
        -t
    }

    /// The limiter's spring torque on the inner member (whole coupling) [N·m].
    fn limiter_spring(&self, phi: f64) -> f64 {
        let k = self.coupling.limiter_stiffness();
        let lim = self.coupling.max_twist;
        match self.contact {
            Contact::Free => 0.0,
            Contact::Positive => -k * (phi - lim),
            Contact::Negative => -k * (phi + lim),
        }
    }

    /// Number of states.
    pub fn n(&self) -> usize {
        self.iw() + 4
    }

    /// Set the state scales (physical x = ξ·scale).
    pub fn set_scales(&mut self, scale: Vec<f64>) {
        assert_eq!(scale.len(), self.n());
        self.scale = scale;
    }

    /// Physical state from the solver's scaled state.
    pub fn physical(&self, xi: &[f64]) -> Vec<f64> {
        xi.iter().zip(&self.scale).map(|(a, b)| a * b).collect()
    }

    /// Scaled state from a physical one.
    pub fn scaled(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(&self.scale).map(|(a, b)| a / b).collect()
    }

    /// The right-hand side in physical units (row 0: the torque balance [N·m]).
    pub fn rhs_physical(&mut self, t: f64, x: &[f64], out: &mut [f64]) {
        let nm = self.cell.nm;
        let w = self.weight();
        let beta = self.coupling.oil.bulk_modulus;
        let iw = self.iw();
        let mut balance = self.torque(t) + self.limiter_spring(x[0]);
        let (mut slit_power, mut modal_power) = (0.0, 0.0);
        for k in 0..self.modelled {
            let ch = self.chamber_of(x, k);
            self.cell.forces(&self.q, ch.pressure_difference, &mut self.f);
            balance += w * self.f[0];
            let ie = self.ieta(k);
            for m in 0..nm {
                let v = x[ie + nm + m];
                out[ie + m] = v;
                out[ie + nm + m] = self.f[2 + m] - self.cell.modal_damping[m] * v;
                modal_power += w * self.cell.modal_damping[m] * v * v;
            }
            // ζ̇_A + (β/V0)·g_pᵀq̇ = −(β/V0)·q (the q̇ part is in the mass matrix)
            let iz = self.izeta(k);
            let rate = beta / self.cell.v0 * ch.flow;
            out[iz] = -rate;
            out[iz + 1] = rate;
            // ΔG = ∫_{p_B}^{p_A} dp/ε: the flow potential difference (the dissipation per unit content flow)
            let dg = self.coupling.oil.flow_potential_difference(ch.pressure[0], ch.pressure[1]);
            slit_power += w * ch.flow * dg;
        }
        // inner member: 0 (or b·φ̇ in contact) = T + n·F₁ + T_lim,spring
        out[0] = balance;
        let b_lim = self.coupling.limiter_damping();
        let phi_dot = if self.contact != Contact::Free && b_lim > 0.0 { balance / b_lim } else { 0.0 };
        out[iw] = -x[0] * self.torque_rate(t);
        out[iw + 1] = slit_power;
        out[iw + 2] = modal_power;
        out[iw + 3] = b_lim * phi_dot * phi_dot;
    }
}

impl Rhs for RigSystem {
    fn nstates(&self) -> usize {
        self.n()
    }

    fn rhs(&mut self, t: f64, xi: &[f64], out: &mut [f64]) {
        let mut x = std::mem::take(&mut self.xbuf);
        for i in 0..xi.len() {
            x[i] = xi[i] * self.scale[i];
        }
        self.rhs_physical(t, &x, out);
        out[0] /= self.torque_scale;
        for i in 1..out.len() {
            out[i] /= self.scale[i];
        }
        self.xbuf = x;
    }
}

impl OdeSystem for RigSystem {
    fn mass_matrix(&self) -> Option<MassMatrix> {
        let nm = self.cell.nm;
        let n = self.n();
        let mut diag = vec![1.0; n];
        diag[0] = if self.contact == Contact::Free {
            0.0
        } else {
            self.coupling.limiter_damping() * self.scale[0] / self.torque_scale
        };
        for k in 0..self.modelled {
            let ie = self.ieta(k);
            for m in 0..nm {
                diag[ie + nm + m] = self.cell.modal_mass[m];
            }
        }
        let mut entries: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        let mut values = diag;
        // ζ rows: ±(β/V0)·g_p on θ1 and η, in scaled units
        let kb = self.coupling.oil.bulk_modulus / self.cell.v0;
        for k in 0..self.modelled {
            let iz = self.izeta(k);
            let ie = self.ieta(k);
            for (row, sign) in [(iz, 1.0), (iz + 1, -1.0)] {
                let mut cols = vec![(0usize, self.cell.gp[0])];
                for m in 0..nm {
                    cols.push((ie + m, self.cell.gp[2 + m]));
                }
                for (col, g) in cols {
                    entries.push((row, col));
                    values.push(sign * kb * g * self.scale[col] / self.scale[row]);
                }
            }
        }
        let pattern = crate::solver::SparsityPattern::new(n, entries).ok()?;
        MassMatrix::new(pattern, values).ok()
    }

    fn n_events(&self) -> usize {
        2
    }

    fn event_spec(&self, k: usize) -> EventSpec {
        // g0 = φ − φ_lim, g1 = −φ − φ_lim: entering contact is rising, leaving is falling
        let entering = !matches!((k, self.contact), (0, Contact::Positive) | (1, Contact::Negative));
        EventSpec { direction: if entering { EventDirection::Rising } else { EventDirection::Falling }, terminal: true }
    }

    fn events(&mut self, _t: f64, xi: &[f64], g: &mut [f64]) {
        let lim = self.coupling.max_twist;
        let phi = xi[0] * self.scale[0];
        g[0] = (phi - lim) / lim;
        g[1] = (-phi - lim) / lim;
    }
}
