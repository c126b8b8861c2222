//! The drive train in the time domain: the assembled linear elements, the nonlinear elements with states of
//! their own (the hydraulic couplings' cells), and the loads at the nodes (the engine with its governor, the
//! harmonic excitations, the propeller law with the ice), as one ODE for the built-in solver.
//!
//! Physical states: x = [q, v, element states…, load states…, energy integrals] — q the assembly's DOFs (node
//! angles, shaft modal coordinates), v their rates, per hydraulic coupling and modelled cell [η, η̇, ζ_A, ζ_B]
//! (module [`crate::coupling::hydraulic::rig`]'s compressed volumes), the governor's integrator I, and seven
//! energy integrals (engine work, propeller-law work, ice work, linear damping, slit, spring modal damping and
//! limiter damping). The right-hand side is a loop: the assembly's K·q and C·v, then every load, then every
//! nonlinear element, each adding its torques to the node rows and its power to the energy integrals.
//!
//! The whole train rotates by hundreds of radians while its twists are milliradians, so the solver does not
//! integrate the absolute angles: every rotating coordinate is written relative to the rigid rotation of a
//! reference DOF, x = R·x̃ (x_i = x̃_i + ρ_i·x̃_ref, ρ the rigid-body mode), and tolerances apply to twists.
//! The mass matrix is diagonal, so the solver sees x̃' = R⁻¹·D⁻¹·f(R·x̃) with E = I.

use crate::assembly::Assembly;
use crate::coupling::hydraulic::HydraulicCoupling;
use crate::coupling::hydraulic::element::{ChamberState, HydraulicElement, OilBalance};
use crate::engine::Engine;
use crate::ice::IceSequence;
use crate::la::Pattern;
use crate::solver::{EventDirection, EventSpec, OdeSystem, Rhs};
use std::ops::Range;

/// Number of energy integrals.
pub const N_ENERGY: usize = 7;

/// Names of the energy integrals.
pub const ENERGY_NAMES: [&str; N_ENERGY] =
    ["engine work", "propeller law", "ice", "linear damping", "slit", "spring modal damping", "limiter damping"];

/// Index of each energy integral in [`ENERGY_NAMES`] (the power a part adds to it).
mod energy {
    pub const ENGINE: usize = 0;
    pub const PROPELLER_LAW: usize = 1;
    pub const ICE: usize = 2;
    pub const LINEAR_DAMPING: usize = 3;
    pub const SLIT: usize = 4;
    pub const SPRING_MODAL: usize = 5;
    pub const LIMITER: usize = 6;
}

pub use crate::coupling::hydraulic::element::Contact;

/// A hydraulic coupling to place between two nodes of the train.
#[derive(Debug, Clone)]
pub struct HydraulicPlacement {
    /// Element name.
    pub name: String,
    /// Node of the inner member (engine side).
    pub inner_node: usize,
    /// Node of the outer member.
    pub outer_node: usize,
    /// The physical model.
    pub model: HydraulicCoupling,
    /// Cells modelled explicitly (the rest follow the first).
    pub modelled_cells: usize,
}

/// A hydraulic coupling inside the train: the shared element and where its members are.
#[derive(Debug, Clone)]
pub struct CouplingPart {
    /// Element name.
    pub name: String,
    /// The element (parameters, cell, limiter contact).
    pub element: HydraulicElement,
    /// Inner member (engine side): (dof, scale).
    pub inner: (usize, f64),
    /// Outer member: (dof, scale).
    pub outer: (usize, f64),
    /// Its states in the train's state vector.
    pub states: Range<usize>,
}

impl CouplingPart {
    /// Member angles [θ1, θ2] \[rad\] of a physical state.
    fn angles(&self, x: &[f64]) -> [f64; 2] {
        [x[self.inner.0] * self.inner.1, x[self.outer.0] * self.outer.1]
    }

    /// Member speeds [θ̇1, θ̇2] [rad/s] of a physical state with `nd` DOFs.
    fn rates(&self, x: &[f64], nd: usize) -> [f64; 2] {
        [x[nd + self.inner.0] * self.inner.1, x[nd + self.outer.0] * self.outer.1]
    }

    /// Twist θ1 − θ2 \[rad\] of a physical state.
    pub fn twist(&self, x: &[f64]) -> f64 {
        let [a, b] = self.angles(x);
        a - b
    }

    /// Chamber state of modelled cell `k` for a physical state.
    pub fn chamber(&mut self, x: &[f64], k: usize) -> ChamberState {
        let theta = self.angles(x);
        self.element.chamber(theta, &x[self.states.clone()], k)
    }

    /// The torques on the members (whole coupling) for a physical state with `nd` DOFs: T1 transmitted from
    /// the inner member into the coupling, T2 delivered by the coupling to the outer member, and the limiter
    /// torque on the inner member.
    pub fn torques(&mut self, x: &[f64], nd: usize) -> CouplingTorques {
        let theta = self.angles(x);
        let [f1, f2] = self.element.member_forces(theta, &x[self.states.clone()]);
        let r = self.rates(x, nd);
        let lim = self.element.limiter_torque(theta[0] - theta[1], r[0] - r[1]);
        // forces on the members: inner f1 + lim, outer f2 − lim
        CouplingTorques { inner: -(f1 + lim), outer: f2 - lim, limiter: lim }
    }

    /// Its rates and member torques into `out` (D·ẋ = f), its dissipated powers into `power`.
    fn add_rhs(&mut self, x: &[f64], nd: usize, out: &mut [f64], power: &mut [f64; N_ENERGY]) {
        let (theta, rates) = (self.angles(x), self.rates(x, nd));
        let balance = OilBalance::Explicit { member_rates: rates };
        let s = self.states.clone();
        let loads = self.element.rates(theta, balance, &x[s.clone()], &mut out[s]);
        let lim = self.element.limiter_torque(theta[0] - theta[1], rates[0] - rates[1]);
        let ((di, si), (do_, so)) = (self.inner, self.outer);
        out[nd + di] += si * (loads.inner + lim);
        out[nd + do_] += so * (loads.outer - lim);
        power[energy::SLIT] += loads.slit_power;
        power[energy::SPRING_MODAL] += loads.modal_power;
        power[energy::LIMITER] += self.element.limiter_power(rates[0] - rates[1]);
    }
}

/// The hydraulic coupling's torques on its members (whole coupling) [N·m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingTorques {
    /// T1, transmitted from the inner member into the coupling [N·m].
    pub inner: f64,
    /// T2, delivered by the coupling to the outer member [N·m].
    pub outer: f64,
    /// The limiter's torque on the inner member (spring and damper in contact) [N·m].
    pub limiter: f64,
}

/// The engine at its node: the governor (one integrator state) or, with the governor off, a constant torque.
#[derive(Debug, Clone)]
pub struct EngineLoad {
    /// The engine (governor gains, torque limit, speed schedule).
    pub engine: Engine,
    /// (dof, scale) of the engine node.
    pub dof: (usize, f64),
    /// With the governor off: the constant torque it delivers [N·m].
    pub fixed_torque: Option<f64>,
    /// Index of the governor's integrator I in the train's state vector.
    pub state: usize,
}

impl EngineLoad {
    /// Engine torque [N·m] and the integrator's rate [N·m/s] for a physical state with `nd` DOFs at t \[s\].
    pub fn torque(&self, t: f64, x: &[f64], nd: usize) -> (f64, f64) {
        if let Some(tq) = self.fixed_torque {
            return (tq, 0.0);
        }
        let w = x[nd + self.dof.0] * self.dof.1;
        self.engine.governor(t, w, x[self.state])
    }
}

/// The propeller's load.
#[derive(Debug, Clone)]
pub struct PropellerPart {
    /// (dof, scale) of the propeller node.
    pub dof: (usize, f64),
    /// Law coefficient k of Q = k·ω|ω| [N·m·s²/rad²].
    pub law: f64,
    /// The ice sequence (start angle set once the run-up has settled).
    pub ice: Option<IceSequence>,
    /// Whether the sequence is armed (its start angle is known).
    pub ice_started: bool,
    /// Next pulse breakpoint, absolute propeller angle \[rad\].
    pub next_breakpoint: Option<f64>,
}

impl PropellerPart {
    /// Propeller angle \[rad\] of a physical state.
    pub fn angle(&self, x: &[f64]) -> f64 {
        x[self.dof.0] * self.dof.1
    }

    /// Propeller law torque (absorbed, positive) and ice torque on the propeller (≤ 0) [N·m] for a physical
    /// state with `nd` DOFs.
    pub fn torques(&self, x: &[f64], nd: usize) -> (f64, f64) {
        let (th, w) = (self.angle(x), x[nd + self.dof.0] * self.dof.1);
        let law = crate::propeller::law_torque(self.law, w);
        let ice = match (&self.ice, self.ice_started) {
            (Some(seq), true) => seq.torque_at_propeller_angle(th),
            _ => 0.0,
        };
        (law, ice)
    }
}

/// One harmonic excitation torque A·cos(order·θ + φ) at a node.
#[derive(Debug, Clone, Copy)]
pub struct Harmonic {
    /// (dof, scale).
    pub dof: (usize, f64),
    /// Order [-].
    pub order: f64,
    /// Amplitude [N·m].
    pub amplitude: f64,
    /// Phase \[rad\].
    pub phase: f64,
}

/// An external torque at a node of the train.
#[derive(Debug, Clone)]
pub enum Load {
    /// The engine and its governor.
    Engine(EngineLoad),
    /// A harmonic excitation (engine orders).
    Harmonic(Harmonic),
    /// The propeller law and the ice.
    Propeller(PropellerPart),
}

impl Load {
    /// Number of states of its own (the governor's integrator).
    fn n_states(&self) -> usize {
        usize::from(matches!(self, Load::Engine(_)))
    }

    /// Its torque into the node rows of `out` (D·ẋ = f), its own states' rates, and its power into `power`.
    fn add_rhs(&self, t: f64, x: &[f64], nd: usize, out: &mut [f64], power: &mut [f64; N_ENERGY]) {
        match self {
            Load::Engine(e) => {
                let (tq, rate) = e.torque(t, x, nd);
                let (d, s) = e.dof;
                out[nd + d] += s * tq;
                power[energy::ENGINE] += tq * x[nd + d] * s;
                out[e.state] = rate;
            }
            Load::Harmonic(h) => {
                let (d, s) = h.dof;
                let tq = h.amplitude * (h.order * (x[d] * s) + h.phase).cos();
                out[nd + d] += s * tq;
                power[energy::ENGINE] += tq * x[nd + d] * s;
            }
            Load::Propeller(p) => {
                let (law, ice) = p.torques(x, nd);
                let (d, s) = p.dof;
                out[nd + d] += s * (ice - law);
                let w = x[nd + d] * s;
                power[energy::PROPELLER_LAW] += law * w;
                power[energy::ICE] += -ice * w;
            }
        }
    }
}

/// What a state event of the drive train means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainEvent {
    /// The twist of hydraulic coupling `coupling` (an index into [`DriveTrain::couplings`]) crossed +φ_lim
    /// (`event` 0) or −φ_lim (1): its limiter makes or leaves contact, see [`Contact::after_event`].
    Limiter {
        /// Index of the coupling.
        coupling: usize,
        /// 0 or 1, as [`HydraulicElement::limiter_events`].
        event: usize,
    },
    /// The propeller reached the next breakpoint of the ice sequence.
    IceBreakpoint,
    /// A step of the engine's speed schedule.
    Schedule,
}

/// The drive train ODE.
#[derive(Debug, Clone)]
pub struct DriveTrain {
    /// The linear assembly (without the hydraulic couplings and the propeller law).
    pub asm: Assembly,
    k: Vec<f64>,
    c: Vec<f64>,
    mdiag: Vec<f64>,
    /// DOF count.
    pub nd: usize,
    /// The nonlinear elements with states of their own: the hydraulic couplings.
    pub couplings: Vec<CouplingPart>,
    /// The loads at the nodes, in the order their torques are added.
    pub loads: Vec<Load>,
    /// First energy integral.
    i_energy: usize,
    /// Rigid-frame ratios ρ per physical state (0 for non-rotating states), and the reference indices.
    rho: Vec<f64>,
    ref_pos: usize,
    ref_vel: usize,
    /// Absolute time events (schedule steps) \[s\].
    pub time_events: Vec<f64>,
    xbuf: Vec<f64>,
    /// Workspaces K·q and C·v, allocated once (the right-hand side runs ~10⁵ times a run).
    kq: Vec<f64>,
    cv: Vec<f64>,
    fbuf: Vec<f64>,
    /// The solver's absolute tolerance floor per transformed state (from the twist scale).
    pub atol: Vec<f64>,
}

impl DriveTrain {
    /// Build the ODE: the assembly `asm` (without the hydraulic couplings), the hydraulic couplings placed
    /// between its nodes, and the loads. The engine's governor state is allocated here (its
    /// [`EngineLoad::state`] is overwritten).
    pub fn new(asm: Assembly, couplings: Vec<HydraulicPlacement>, mut loads: Vec<Load>) -> DriveTrain {
        let nd = asm.n();
        let (k, c) = asm.stiffness_damping(0.0, 0.0);
        let pattern: &Pattern = &asm.pattern;
        let mdiag: Vec<f64> = (0..nd).map(|d| asm.mass()[pattern.position(d, d).expect("diagonal")]).collect();
        // states: [q, v], the elements' states, the loads' states, the energy integrals
        let mut next = 2 * nd;
        let couplings: Vec<CouplingPart> = couplings
            .into_iter()
            .map(|p| {
                let element = HydraulicElement::new(&p.model, p.modelled_cells);
                let states = next..next + element.n_states();
                next = states.end;
                CouplingPart {
                    name: p.name,
                    element,
                    inner: asm.node_dof(p.inner_node),
                    outer: asm.node_dof(p.outer_node),
                    states,
                }
            })
            .collect();
        for load in &mut loads {
            if let Load::Engine(e) = load {
                e.state = next;
            }
            next += load.n_states();
        }
        let mut time_events: Vec<f64> = Vec::new();
        for load in &loads {
            if let Load::Engine(e) = load {
                time_events.extend(e.engine.schedule.breakpoints().into_iter().filter(|&t| t > 0.0));
            }
        }
        time_events.sort_by(f64::total_cmp);
        let mut sys = DriveTrain {
            nd,
            k,
            c,
            mdiag,
            couplings,
            loads,
            i_energy: next,
            rho: Vec::new(),
            ref_pos: 0,
            ref_vel: nd,
            time_events,
            xbuf: Vec::new(),
            kq: vec![0.0; nd],
            cv: vec![0.0; nd],
            fbuf: Vec::new(),
            atol: Vec::new(),
            asm,
        };
        sys.rigid_frame();
        let n = sys.n();
        sys.xbuf = vec![0.0; n];
        sys.fbuf = vec![0.0; n];
        sys
    }

    /// Number of states.
    pub fn n(&self) -> usize {
        self.i_energy + N_ENERGY
    }

    /// First energy integral index (the integrals are in the order of [`ENERGY_NAMES`]).
    pub fn i_energy(&self) -> usize {
        self.i_energy
    }

    /// The engine, if any.
    pub fn engine(&self) -> Option<&EngineLoad> {
        self.loads.iter().find_map(|l| if let Load::Engine(e) = l { Some(e) } else { None })
    }

    /// The propeller, if any.
    pub fn propeller(&self) -> Option<&PropellerPart> {
        self.loads.iter().find_map(|l| if let Load::Propeller(p) = l { Some(p) } else { None })
    }

    /// The propeller, if any, to arm or advance its ice sequence.
    pub fn propeller_mut(&mut self) -> Option<&mut PropellerPart> {
        self.loads.iter_mut().find_map(|l| if let Load::Propeller(p) = l { Some(p) } else { None })
    }

    /// The rigid-body rotation of every DOF relative to the reference DOF.
    fn rigid_frame(&mut self) {
        let nd = self.nd;
        let model = &self.asm.model;
        let ref_node = model.operating.as_ref().map_or(0, |o| o.speed_node);
        let (ref_dof, ref_scale) = self.asm.node_dof(ref_node);
        let mut rho = vec![0.0; self.n()];
        for (d, dof) in self.asm.dofs.iter().enumerate() {
            let r = match dof {
                crate::assembly::Dof::Node { node } => {
                    model.speed_ratios[*node] / model.speed_ratios[ref_node] * ref_scale
                }
                crate::assembly::Dof::ShaftMode { element, mode } => {
                    if *mode == 0 {
                        match model.elements[*element].from {
                            crate::model::End::Node(i) => {
                                model.speed_ratios[i] / model.speed_ratios[ref_node] * ref_scale
                            }
                            crate::model::End::Ground => 0.0,
                        }
                    } else {
                        0.0
                    }
                }
            };
            rho[d] = r;
            rho[nd + d] = r;
        }
        if self.asm.rigid_modes == 0 {
            rho.iter_mut().for_each(|r| *r = 0.0);
        }
        for c in &self.couplings {
            let (db, sb) = c.outer;
            let rb = rho[db] * sb;
            for (i, e) in c.element.rigid_rotation().into_iter().enumerate() {
                rho[c.states.start + i] = e * rb;
            }
        }
        self.ref_pos = ref_dof;
        self.ref_vel = nd + ref_dof;
        self.rho = rho;
    }

    /// Physical state from the solver's state.
    pub fn physical(&self, xt: &[f64]) -> Vec<f64> {
        let mut x = xt.to_vec();
        self.to_physical(xt, &mut x);
        x
    }

    fn to_physical(&self, xt: &[f64], x: &mut [f64]) {
        let (qr, vr) = (xt[self.ref_pos], xt[self.ref_vel]);
        for i in 0..xt.len() {
            x[i] = xt[i];
            if self.rho[i] != 0.0 && i != self.ref_pos && i != self.ref_vel {
                x[i] += self.rho[i] * if self.is_velocity(i) { vr } else { qr };
            }
        }
    }

    /// Whether state `i` is a rate (follows the reference speed in the rigid frame) rather than an angle.
    fn is_velocity(&self, i: usize) -> bool {
        let nd = self.nd;
        if (nd..2 * nd).contains(&i) {
            return true;
        }
        self.couplings.iter().any(|c| c.states.contains(&i) && c.element.is_modal_rate(i - c.states.start))
    }

    /// Solver state from a physical one.
    pub fn transformed(&self, x: &[f64]) -> Vec<f64> {
        let (qr, vr) = (x[self.ref_pos], x[self.ref_vel]);
        let mut xt = x.to_vec();
        for i in 0..x.len() {
            if self.rho[i] != 0.0 && i != self.ref_pos && i != self.ref_vel {
                xt[i] -= self.rho[i] * if self.is_velocity(i) { vr } else { qr };
            }
        }
        xt
    }

    /// Node angle \[rad\] and speed [rad/s] from a physical state.
    pub fn node_motion(&self, x: &[f64], dof: (usize, f64)) -> (f64, f64) {
        (x[dof.0] * dof.1, x[self.nd + dof.0] * dof.1)
    }

    /// Right-hand side in physical form: D·ẋ = f (D the diagonal mass matrix): the assembly, then every load,
    /// then every nonlinear element.
    pub fn rhs_physical(&mut self, t: f64, x: &[f64], out: &mut [f64]) {
        let nd = self.nd;
        let pattern = &self.asm.pattern;
        out.iter_mut().for_each(|v| *v = 0.0);
        // q̇ = v; M v̇ = −Kq − Cv + F
        let (q, v) = (&x[..nd], &x[nd..2 * nd]);
        out[..nd].copy_from_slice(v);
        let (mut kq, mut cv) = (std::mem::take(&mut self.kq), std::mem::take(&mut self.cv));
        kq.iter_mut().chain(cv.iter_mut()).for_each(|y| *y = 0.0);
        pattern.mul_add(&self.k, q, &mut kq);
        pattern.mul_add(&self.c, v, &mut cv);
        let mut power = [0.0; N_ENERGY];
        for d in 0..nd {
            out[nd + d] = -kq[d] - cv[d];
            power[energy::LINEAR_DAMPING] += v[d] * cv[d];
        }
        (self.kq, self.cv) = (kq, cv);
        for load in &self.loads {
            load.add_rhs(t, x, nd, out, &mut power);
        }
        for c in &mut self.couplings {
            c.add_rhs(x, nd, out, &mut power);
        }
        let ie = self.i_energy;
        out[ie..ie + N_ENERGY].copy_from_slice(&power);
    }

    /// The solver's rates from physical forces f (D·ẋ = f): x̃' = R⁻¹·D⁻¹·f (f is overwritten by ẋ).
    pub fn transformed_rate(&self, f: &mut [f64], out: &mut [f64]) {
        for i in 0..f.len() {
            f[i] /= self.mass_diagonal(i);
        }
        let (qr, vr) = (f[self.ref_pos], f[self.ref_vel]);
        for i in 0..f.len() {
            out[i] = f[i];
            if self.rho[i] != 0.0 && i != self.ref_pos && i != self.ref_vel {
                out[i] -= self.rho[i] * if self.is_velocity(i) { vr } else { qr };
            }
        }
    }

    /// Index of the transformed reference angle (the speed node's DOF).
    pub fn reference_position(&self) -> usize {
        self.ref_pos
    }

    /// Diagonal of the physical mass matrix D.
    fn mass_diagonal(&self, i: usize) -> f64 {
        let nd = self.nd;
        if (nd..2 * nd).contains(&i) {
            return self.mdiag[i - nd];
        }
        match self.couplings.iter().find(|c| c.states.contains(&i)) {
            Some(c) => c.element.mass_diagonal(i - c.states.start),
            None => 1.0,
        }
    }

    /// Stored energy of a physical state: kinetic, strain, the cells' strain and oil, the limiter spring \[J\].
    pub fn stored_energy(&mut self, x: &[f64]) -> f64 {
        let nd = self.nd;
        let mut e = 0.0;
        for d in 0..nd {
            e += 0.5 * self.mdiag[d] * x[nd + d] * x[nd + d];
        }
        // the assembly's strain energy: element by element from twists, the same K as `self.k` (built at ω = 0)
        e += self.asm.strain_energy(0.0, &x[..nd]);
        for c in &mut self.couplings {
            let theta = c.angles(x);
            e += c.element.stored_energy(theta, &x[c.states.clone()]);
        }
        e
    }

    /// What state event `index` means.
    pub fn event(&self, index: usize) -> TrainEvent {
        let limiters = 2 * self.couplings.len();
        if index < limiters {
            TrainEvent::Limiter { coupling: index / 2, event: index % 2 }
        } else if index == limiters && self.propeller().is_some() {
            TrainEvent::IceBreakpoint
        } else {
            TrainEvent::Schedule
        }
    }
}

impl Rhs for DriveTrain {
    fn nstates(&self) -> usize {
        self.n()
    }

    fn rhs(&mut self, t: f64, xt: &[f64], out: &mut [f64]) {
        let mut x = std::mem::take(&mut self.xbuf);
        self.to_physical(xt, &mut x);
        let mut f = std::mem::take(&mut self.fbuf);
        self.rhs_physical(t, &x, &mut f);
        self.transformed_rate(&mut f, out);
        self.xbuf = x;
        self.fbuf = f;
    }
}

impl OdeSystem for DriveTrain {
    /// Two limiter events per hydraulic coupling, the propeller's next ice breakpoint, the schedule's steps.
    fn n_events(&self) -> usize {
        2 * self.couplings.len() + usize::from(self.propeller().is_some()) + self.time_events.len()
    }

    fn event_spec(&self, k: usize) -> EventSpec {
        match self.event(k) {
            TrainEvent::Limiter { coupling, event } => self.couplings[coupling].element.limiter_event_spec(event),
            _ => EventSpec { direction: EventDirection::Rising, terminal: true },
        }
    }

    fn events(&mut self, t: f64, xt: &[f64], g: &mut [f64]) {
        let x = self.physical(xt);
        let mut k = 0;
        for c in &self.couplings {
            g[k..k + 2].copy_from_slice(&c.element.limiter_events(c.twist(&x)));
            k += 2;
        }
        if let Some(p) = self.propeller() {
            g[k] = p.next_breakpoint.map_or(-1.0, |b| p.angle(&x) - b);
            k += 1;
        }
        for (i, &te) in self.time_events.iter().enumerate() {
            g[k + i] = t - te;
        }
    }
}
