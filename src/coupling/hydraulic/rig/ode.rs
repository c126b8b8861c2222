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

use crate::coupling::hydraulic::element::{HydraulicElement, OilBalance};
use crate::coupling::hydraulic::{CellModel, HydraulicCoupling};
use crate::solver::{EventSpec, MassMatrix, OdeSystem, Rhs};

pub use crate::coupling::hydraulic::element::{ChamberState, Contact};

/// The rig's DAE: the hydraulic element between the driven inner member and the clamped outer one.
pub struct RigSystem {
    /// The coupling element (parameters, cell, limiter contact).
    pub element: HydraulicElement,
    /// Torque amplitude T_a [N·m].
    pub amplitude: f64,
    /// Frequency ω [rad/s].
    pub omega: f64,
    /// State scales: the solver integrates ξ = x/scale (every state O(1), so finite-difference increments
    /// and tolerances mean the same for all of them).
    scale: Vec<f64>,
    /// Scale of the torque balance (the algebraic row) [N·m].
    torque_scale: f64,
    xbuf: Vec<f64>,
}

impl RigSystem {
    /// A rig for `coupling` driven at `omega` with amplitude `amplitude`, one cell modelled and scaled by n.
    pub fn new(coupling: &HydraulicCoupling, amplitude: f64, omega: f64) -> Self {
        Self::with_cells(coupling, amplitude, omega, 1)
    }

    /// A rig modelling `modelled` cells explicitly, each weighted n/modelled.
    pub fn with_cells(coupling: &HydraulicCoupling, amplitude: f64, omega: f64, modelled: usize) -> Self {
        let element = HydraulicElement::new(coupling, modelled);
        let n = 1 + element.n_states() + 4;
        RigSystem {
            scale: vec![1.0; n],
            torque_scale: amplitude.max(1e-300),
            xbuf: vec![0.0; n],
            element,
            amplitude,
            omega,
        }
    }

    /// The coupling's parameters.
    pub fn coupling(&self) -> &HydraulicCoupling {
        &self.element.model
    }

    /// The condensed cell.
    pub fn cell(&self) -> &CellModel {
        &self.element.cell
    }

    /// Limiter contact.
    pub fn contact(&self) -> Contact {
        self.element.contact
    }

    /// Modal coordinates count.
    pub fn nm(&self) -> usize {
        self.element.nm()
    }

    /// Index of the first modal coordinate of modelled cell `k`.
    pub fn ieta(&self, k: usize) -> usize {
        1 + self.element.eta(k)
    }

    /// Index of ζ_A of modelled cell `k` (ζ_B follows).
    pub fn izeta(&self, k: usize) -> usize {
        1 + self.element.zeta(k)
    }

    /// Index of ζ_A of the first cell.
    pub fn iz(&self) -> usize {
        self.izeta(0)
    }

    /// Index of the first energy integral W.
    pub fn iw(&self) -> usize {
        1 + self.element.n_states()
    }

    /// Applied torque T(t) [N·m].
    pub fn torque(&self, t: f64) -> f64 {
        self.amplitude * (self.omega * t).sin()
    }

    /// dT/dt [N·m/s].
    fn torque_rate(&self, t: f64) -> f64 {
        self.amplitude * self.omega * (self.omega * t).cos()
    }

    /// Chamber pressures of the first cell ([`HydraulicElement::chamber`]; θ2 = 0 in the rig).
    pub fn chamber(&mut self, x: &[f64]) -> ChamberState {
        self.chamber_of(x, 0)
    }

    /// [`Self::chamber`] of modelled cell `k`.
    pub fn chamber_of(&mut self, x: &[f64], k: usize) -> ChamberState {
        let iw = self.iw();
        self.element.chamber([x[0], 0.0], &x[1..iw], k)
    }

    /// Torque of the coupling on its inner member, per the whole coupling (springs, oil, limiter spring)
    /// [N·m]; the applied torque balances it in the rig.
    pub fn coupling_torque(&mut self, x: &[f64]) -> f64 {
        let iw = self.iw();
        let [f1, _] = self.element.member_forces([x[0], 0.0], &x[1..iw]);
        -(self.element.limiter_spring(x[0]) + f1)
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
        let iw = self.iw();
        // the ζ rows' (β/V0)·g_pᵀq̇ is in the mass matrix (θ̇1 is implicit)
        let loads = self.element.rates([x[0], 0.0], OilBalance::InMassMatrix, &x[1..iw], &mut out[1..iw]);
        // inner member: 0 (or b·φ̇ in contact) = T + n·F₁ + T_lim,spring
        let balance = self.torque(t) + self.element.limiter_spring(x[0]) + loads.inner;
        out[0] = balance;
        let b_lim = self.element.model.limiter_damping();
        let phi_dot = if self.element.contact != Contact::Free && b_lim > 0.0 { balance / b_lim } else { 0.0 };
        out[iw] = -x[0] * self.torque_rate(t);
        out[iw + 1] = loads.slit_power;
        out[iw + 2] = loads.modal_power;
        out[iw + 3] = self.element.limiter_power(phi_dot);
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
        let n = self.n();
        let el = &self.element;
        let mut diag = vec![1.0; n];
        diag[0] = if el.contact == Contact::Free {
            0.0
        } else {
            el.model.limiter_damping() * self.scale[0] / self.torque_scale
        };
        for i in 0..el.n_states() {
            diag[1 + i] = el.mass_diagonal(i);
        }
        let mut entries: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        let mut values = diag;
        // ζ rows: ±(β/V0)·g_p on θ1 and η, in scaled units
        for k in 0..el.modelled {
            for (row, col, v) in el.oil_balance_rows(k) {
                let (row, col) = (1 + row, col.map_or(0, |c| 1 + c));
                entries.push((row, col));
                values.push(v * self.scale[col] / self.scale[row]);
            }
        }
        let pattern = crate::solver::SparsityPattern::new(n, entries).ok()?;
        MassMatrix::new(pattern, values).ok()
    }

    fn n_events(&self) -> usize {
        2
    }

    fn event_spec(&self, k: usize) -> EventSpec {
        self.element.limiter_event_spec(k)
    }

    fn events(&mut self, _t: f64, xi: &[f64], g: &mut [f64]) {
        g[..2].copy_from_slice(&self.element.limiter_events(xi[0] * self.scale[0]));
    }
}
