//! The hydraulic coupling as one element of a time-domain model, used as it is by the test rig
//! ([`crate::coupling::hydraulic::rig`]) and by the drive train ([`crate::transient`]): its state layout, the chambers, the slit,
//! the twist limiter with its contact events, and its stored energy.
//!
//! The element joins two members with angles θ1 (inner, engine side) and θ2 (outer). Its own states are, per
//! modelled cell k, one block `[η (nm), η̇ (nm), ζ_A, ζ_B]`: the cell's modal coordinates, their rates, and the
//! chambers' compressed oil volumes in pressure units (see [`crate::coupling::hydraulic::rig`]'s module doc for why ζ). Each modelled
//! cell stands for n/modelled identical cells (thesis eq 3.6).
//!
//! The oil balance of chamber A is ζ̇_A + (β/V0)·g_pᵀq̇ = −(β/V0)·Q with q = [θ1, θ2, η] and Q the slit flow.
//! Whether g_pᵀq̇ is known when the right-hand side is evaluated depends on the host: in the drive train the
//! members have inertia and their rates are states ([`OilBalance::Explicit`]); in the rig the inner member is
//! massless, θ̇1 is implicit, and the term lives in the host's mass matrix ([`OilBalance::InMassMatrix`]).

use super::{CellModel, HydraulicCoupling, SlitLaw};
use crate::solver::{EventDirection, EventSpec};

/// Limiter contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// |φ| < φ_lim.
    Free,
    /// φ ≥ φ_lim.
    Positive,
    /// φ ≤ −φ_lim.
    Negative,
}

impl Contact {
    /// The contact after limiter event `index` fired (0: φ crossed +φ_lim, 1: φ crossed −φ_lim): entering from
    /// free, leaving otherwise.
    pub fn after_event(self, index: usize) -> Contact {
        match (index, self) {
            (0, Contact::Free) => Contact::Positive,
            (1, Contact::Free) => Contact::Negative,
            _ => Contact::Free,
        }
    }
}

/// Pressures, flows and volumes of one cell at one state (for plots and checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChamberState {
    /// p_A, p_B \[Pa\].
    pub pressure: [f64; 2],
    /// V_A, V_B \[m³\].
    pub volume: [f64; 2],
    /// Slit flow A → B of one cell (oil content per time) [m³/s].
    pub flow: f64,
    /// p_A − p_B, computed from the deviations (exact to the last digit) \[Pa\].
    pub pressure_difference: f64,
}

/// How the oil balance's g_pᵀq̇ term enters the cell rates (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OilBalance {
    /// The members' rates [θ̇1, θ̇2] are known [rad/s]: ζ̇_A = −(β/V0)·(Q + g_pᵀq̇).
    Explicit {
        /// θ̇1, θ̇2 [rad/s].
        member_rates: [f64; 2],
    },
    /// The host's mass matrix carries (β/V0)·g_pᵀq̇ on the ζ rows: ζ̇_A + … = −(β/V0)·Q.
    InMassMatrix,
}

/// What the cells put on the members and dissipate, for the whole coupling (every cell).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellLoads {
    /// Generalised force of the springs and the oil on the inner member [N·m].
    pub inner: f64,
    /// Generalised force of the springs and the oil on the outer member [N·m].
    pub outer: f64,
    /// Power dissipated in the slits, Q·(G(p_A) − G(p_B)) per cell, exact for the compressible oil \[W\].
    pub slit_power: f64,
    /// Power dissipated by the springs' modal damping \[W\].
    pub modal_power: f64,
}

/// The hydraulic coupling element: parameters, condensed cell, limiter contact and workspaces.
#[derive(Debug, Clone)]
pub struct HydraulicElement {
    /// Parameters.
    pub model: HydraulicCoupling,
    /// Condensed cell.
    pub cell: CellModel,
    slit: SlitLaw,
    /// Cells modelled explicitly (each weighted n/modelled).
    pub modelled: usize,
    /// Limiter contact.
    pub contact: Contact,
    /// Last pressures per modelled cell (Newton start) \[Pa\].
    pressure_cache: Vec<[f64; 2]>,
    q: Vec<f64>,
    f: Vec<f64>,
}

impl HydraulicElement {
    /// The element for `model` with `modelled` cells modelled explicitly (at least one).
    pub fn new(model: &HydraulicCoupling, modelled: usize) -> HydraulicElement {
        let cell = CellModel::new(model);
        let modelled = modelled.max(1);
        let nq = cell.nq();
        HydraulicElement {
            slit: model.slit(),
            modelled,
            contact: Contact::Free,
            pressure_cache: vec![[model.oil.mean_pressure; 2]; modelled],
            q: vec![0.0; nq],
            f: vec![0.0; nq],
            cell,
            model: model.clone(),
        }
    }

    /// Modal coordinates per cell.
    pub fn nm(&self) -> usize {
        self.cell.nm
    }

    /// States per modelled cell: η, η̇, ζ_A, ζ_B.
    pub fn stride(&self) -> usize {
        2 * self.cell.nm + 2
    }

    /// The element's own states (every modelled cell).
    pub fn n_states(&self) -> usize {
        self.modelled * self.stride()
    }

    /// Offset of modelled cell `k`'s first modal coordinate in the element's states.
    pub fn eta(&self, k: usize) -> usize {
        k * self.stride()
    }

    /// Offset of modelled cell `k`'s ζ_A in the element's states (ζ_B follows).
    pub fn zeta(&self, k: usize) -> usize {
        self.eta(k) + 2 * self.cell.nm
    }

    /// Weight of a modelled cell: n/modelled [-].
    pub fn weight(&self) -> f64 {
        self.model.cells() as f64 / self.modelled as f64
    }

    /// True when state `offset` of the element is a modal rate η̇.
    pub fn is_modal_rate(&self, offset: usize) -> bool {
        let off = offset % self.stride();
        off >= self.cell.nm && off < 2 * self.cell.nm
    }

    /// The diagonal of the element's mass matrix: the modal masses on the η̇ rows, 1 elsewhere.
    pub fn mass_diagonal(&self, offset: usize) -> f64 {
        if self.is_modal_rate(offset) { self.cell.modal_mass[offset % self.stride() - self.cell.nm] } else { 1.0 }
    }

    /// Per element state, its displacement under a rigid rotation of the whole coupling by 1 rad (η and η̇
    /// follow; the oil does not).
    pub fn rigid_rotation(&self) -> Vec<f64> {
        let e = self.cell.rigid_rotation(&self.model);
        let nm = self.cell.nm;
        let mut r = vec![0.0; self.n_states()];
        for k in 0..self.modelled {
            let i0 = self.eta(k);
            for m in 0..nm {
                r[i0 + m] = e[2 + m];
                r[i0 + nm + m] = e[2 + m];
            }
        }
        r
    }

    /// Absolute tolerances of the element's states: spring coordinates 1e-10 (m or rad), their rates 1e-8, oil
    /// 1 Pa.
    pub fn absolute_tolerances(&self) -> Vec<f64> {
        (0..self.n_states())
            .map(|i| {
                let off = i % self.stride();
                if off < self.cell.nm {
                    1e-10
                } else if off < 2 * self.cell.nm {
                    1e-8
                } else {
                    1.0
                }
            })
            .collect()
    }

    /// Chamber pressures of modelled cell `k` from the member angles `theta` \[rad\] and the element's states, by
    /// Newton on the deviations δ = p − p̄ ([`CellModel::chamber_deviations`]); leaves the cell's q = [θ1, θ2, η]
    /// in the workspace for the cell forces.
    pub fn chamber(&mut self, theta: [f64; 2], states: &[f64], k: usize) -> ChamberState {
        let nm = self.cell.nm;
        let (ie, iz) = (self.eta(k), self.zeta(k));
        self.q[0] = theta[0];
        self.q[1] = theta[1];
        self.q[2..2 + nm].copy_from_slice(&states[ie..ie + nm]);
        let d = self.cell.volume_shift(&self.q);
        let (v0, sp) = (self.cell.v0, self.cell.sp);
        let oil = &self.model.oil;
        let del = self.cell.chamber_deviations(oil, d, [states[iz], states[iz + 1]], self.pressure_cache[k]);
        let pbar = oil.mean_pressure;
        let p = [pbar + del[0], pbar + del[1]];
        self.pressure_cache[k] = p;
        let dp = del[0] - del[1];
        let up = if dp >= 0.0 { del[0] } else { del[1] };
        let flow = oil.ln_density_ratio_deviation(up).exp() * self.slit.flow(dp);
        ChamberState { pressure: p, volume: [v0 + d + sp * dp, v0 - d - sp * dp], flow, pressure_difference: dp }
    }

    /// Generalised forces of the cell last passed to [`Self::chamber`] at pressure difference `dp` \[Pa\]: [on θ1,
    /// on θ2, on η…] of one cell.
    fn cell_forces(&mut self, dp: f64) -> &[f64] {
        self.cell.forces(&self.q, dp, &mut self.f);
        &self.f
    }

    /// The cells' forces on the members, for the whole coupling (the limiter apart) [N·m].
    pub fn member_forces(&mut self, theta: [f64; 2], states: &[f64]) -> [f64; 2] {
        let w = self.weight();
        let (mut f1, mut f2) = (0.0, 0.0);
        for k in 0..self.modelled {
            let ch = self.chamber(theta, states, k);
            let f = self.cell_forces(ch.pressure_difference);
            f1 += w * f[0];
            f2 += w * f[1];
        }
        [f1, f2]
    }

    /// The rates of the element's states into `out` (length [`Self::n_states`]; the η̇ rows as forces, the
    /// mass matrix's modal masses on the left), and the loads on the members and the dissipated powers.
    pub fn rates(&mut self, theta: [f64; 2], balance: OilBalance, states: &[f64], out: &mut [f64]) -> CellLoads {
        let nm = self.cell.nm;
        let w = self.weight();
        let kb = self.model.oil.bulk_modulus / self.cell.v0;
        let mut loads = CellLoads { inner: 0.0, outer: 0.0, slit_power: 0.0, modal_power: 0.0 };
        for k in 0..self.modelled {
            let ch = self.chamber(theta, states, k);
            let ie = self.eta(k);
            self.cell.forces(&self.q, ch.pressure_difference, &mut self.f);
            loads.inner += w * self.f[0];
            loads.outer += w * self.f[1];
            let mut gq_dot = match balance {
                OilBalance::Explicit { member_rates } => {
                    self.cell.gp[0] * member_rates[0] + self.cell.gp[1] * member_rates[1]
                }
                OilBalance::InMassMatrix => 0.0,
            };
            for m in 0..nm {
                let v = states[ie + nm + m];
                out[ie + m] = v;
                out[ie + nm + m] = self.f[2 + m] - self.cell.modal_damping[m] * v;
                loads.modal_power += w * self.cell.modal_damping[m] * v * v;
                if let OilBalance::Explicit { .. } = balance {
                    gq_dot += self.cell.gp[2 + m] * v;
                }
            }
            let iz = self.zeta(k);
            let rate = kb * (ch.flow + gq_dot);
            out[iz] = -rate;
            out[iz + 1] = rate;
            // ΔG = ∫_{p_B}^{p_A} dp/ε: the flow potential difference (the dissipation per unit content flow)
            loads.slit_power += w * ch.flow * self.model.oil.flow_potential_difference(ch.pressure[0], ch.pressure[1]);
        }
        loads
    }

    /// The ζ rows of the rig's mass matrix for modelled cell `k`: (row offset, column, value) with column
    /// `None` for θ1 and `Some(offset)` for an element state; (β/V0)·g_p with the sign of the chamber.
    pub fn oil_balance_rows(&self, k: usize) -> Vec<(usize, Option<usize>, f64)> {
        let kb = self.model.oil.bulk_modulus / self.cell.v0;
        let (iz, ie) = (self.zeta(k), self.eta(k));
        let mut rows = Vec::new();
        for (row, sign) in [(iz, 1.0), (iz + 1, -1.0)] {
            rows.push((row, None, sign * kb * self.cell.gp[0]));
            for m in 0..self.cell.nm {
                rows.push((row, Some(ie + m), sign * kb * self.cell.gp[2 + m]));
            }
        }
        rows
    }

    /// The limiter's spring torque on the inner member at twist φ = θ1 − θ2 \[rad\] (whole coupling) [N·m].
    pub fn limiter_spring(&self, phi: f64) -> f64 {
        let k = self.model.limiter_stiffness();
        let lim = self.model.max_twist;
        match self.contact {
            Contact::Free => 0.0,
            Contact::Positive => -k * (phi - lim),
            Contact::Negative => -k * (phi + lim),
        }
    }

    /// The limiter's torque on the inner member, spring and damper, at twist φ \[rad\] and twist rate φ̇ [rad/s]
    /// [N·m].
    pub fn limiter_torque(&self, phi: f64, phi_dot: f64) -> f64 {
        match self.contact {
            Contact::Free => 0.0,
            _ => self.limiter_spring(phi) - self.model.limiter_damping() * phi_dot,
        }
    }

    /// Power dissipated by the limiter's damper at twist rate φ̇ [rad/s] \[W\].
    pub fn limiter_power(&self, phi_dot: f64) -> f64 {
        if self.contact == Contact::Free { 0.0 } else { self.model.limiter_damping() * phi_dot * phi_dot }
    }

    /// The limiter spring's stored energy at twist φ \[rad\] \[J\].
    pub fn limiter_energy(&self, phi: f64) -> f64 {
        let lim = self.model.max_twist;
        let k = self.model.limiter_stiffness();
        match self.contact {
            Contact::Free => 0.0,
            Contact::Positive => 0.5 * k * (phi - lim).powi(2),
            Contact::Negative => 0.5 * k * (phi + lim).powi(2),
        }
    }

    /// The two limiter event functions at twist φ \[rad\]: (φ − φ_lim)/φ_lim and (−φ − φ_lim)/φ_lim.
    pub fn limiter_events(&self, phi: f64) -> [f64; 2] {
        let lim = self.model.max_twist;
        [(phi - lim) / lim, (-phi - lim) / lim]
    }

    /// The spec of limiter event `k` (0 or 1): entering contact is rising, leaving is falling; terminal.
    pub fn limiter_event_spec(&self, k: usize) -> EventSpec {
        let entering = !matches!((k, self.contact), (0, Contact::Positive) | (1, Contact::Negative));
        EventSpec { direction: if entering { EventDirection::Rising } else { EventDirection::Falling }, terminal: true }
    }

    /// Energy stored in the cells (springs' strain and modal kinetic energy, the oil's compression) and in the
    /// limiter spring, whole coupling \[J\].
    pub fn stored_energy(&mut self, theta: [f64; 2], states: &[f64]) -> f64 {
        let nm = self.cell.nm;
        let w = self.weight();
        let mut e = 0.0;
        for k in 0..self.modelled {
            let ch = self.chamber(theta, states, k);
            let ie = self.eta(k);
            let mut ek = self.cell.strain_energy(&self.q);
            for m in 0..nm {
                ek += 0.5 * self.cell.modal_mass[m] * states[ie + nm + m] * states[ie + nm + m];
            }
            // oil: E = c·∫_{p̄}^{p} p/(ε β_eff) dp for each chamber, c its oil content
            let oil = &self.model.oil;
            for j in 0..2 {
                let content = ch.volume[j] * oil.density_ratio(ch.pressure[j]);
                ek += content * oil_energy_integral(oil, ch.pressure[j]);
            }
            e += w * ek;
        }
        e + self.limiter_energy(theta[0] - theta[1])
    }
}

/// ∫_{p̄}^{p} p'/(ε(p')·β_eff(p')) dp' by 8-point Gauss–Legendre (degree 15) on 8 panels \[Pa\]: enough for
/// this smooth integrand.
fn oil_energy_integral(oil: &super::Oil, p: f64) -> f64 {
    let f = |x: f64| x / (oil.density_ratio(x) * oil.effective_bulk_modulus(x));
    crate::la::quadrature::composite(f, oil.mean_pressure, p, 8, 8)
}
