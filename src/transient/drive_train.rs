//! The drive train in the time domain: the assembled linear elements, the hydraulic coupling's cells, the
//! engine with its governor, the propeller law and the ice torque, as one ODE for the built-in solver.
//!
//! Physical states: x = [q, v, cells…, I, energy integrals] — q the assembly's DOFs (node angles, shaft modal
//! coordinates), v their rates, per modelled coupling cell [η, η̇, ζ_A, ζ_B] (module [`crate::coupling::hydraulic::rig`]'s
//! compressed volumes), the governor's integrator I, and seven energy integrals (engine work, propeller-law
//! work, ice work, linear damping, slit, spring modal damping and limiter damping).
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

/// Number of energy integrals.
pub const N_ENERGY: usize = 7;

/// Names of the energy integrals.
pub const ENERGY_NAMES: [&str; N_ENERGY] =
    ["engine work", "propeller law", "ice", "linear damping", "slit", "spring modal damping", "limiter damping"];

pub use crate::coupling::hydraulic::element::Contact;

/// The hydraulic coupling inside the train: the shared element and where its members are.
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

/// The drive train ODE.
pub struct DriveTrain {
    /// The linear assembly (without the hydraulic coupling).
    pub asm: Assembly,
    k: Vec<f64>,
    c: Vec<f64>,
    mdiag: Vec<f64>,
    /// DOF count.
    pub nd: usize,
    /// Hydraulic coupling, if any.
    pub coupling: Option<CouplingPart>,
    /// Engine, if any: (engine, (dof, scale)).
    pub engine: Option<(Engine, (usize, f64))>,
    /// Propeller, if any.
    pub propeller: Option<PropellerPart>,
    /// Harmonic excitations (time domain).
    pub harmonics: Vec<Harmonic>,
    /// With the governor off: the engine's constant torque [N·m].
    pub fixed_engine_torque: Option<f64>,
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
    /// Build the ODE. `coupling`: the hydraulic element (name, inner and outer node indices, model).
    pub fn new(
        asm: Assembly,
        coupling: Option<(String, usize, usize, HydraulicCoupling, usize)>,
        engine: Option<Engine>,
        propeller: Option<PropellerPart>,
        harmonics: Vec<Harmonic>,
    ) -> DriveTrain {
        let nd = asm.n();
        let (k, c) = asm.stiffness_damping(0.0, 0.0);
        let pattern: &Pattern = &asm.pattern;
        let mut mdiag = vec![0.0; nd];
        for d in 0..nd {
            mdiag[d] = asm.mass()[pattern.position(d, d).expect("diagonal")];
        }
        let coupling = coupling.map(|(name, a, b, model, modelled)| CouplingPart {
            name,
            element: HydraulicElement::new(&model, modelled),
            inner: asm.node_dof(a),
            outer: asm.node_dof(b),
        });
        let engine = engine.map(|e| {
            let dof = asm.node_dof(e.node);
            (e, dof)
        });
        let mut time_events: Vec<f64> = Vec::new();
        if let Some((e, _)) = &engine {
            time_events.extend(e.schedule.breakpoints().into_iter().filter(|&t| t > 0.0));
        }
        time_events.sort_by(f64::total_cmp);
        let mut sys = DriveTrain {
            nd,
            k,
            c,
            mdiag,
            coupling,
            engine,
            propeller,
            harmonics,
            fixed_engine_torque: None,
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
        self.i_governor() + usize::from(self.engine.is_some()) + N_ENERGY
    }

    /// First state of the coupling element.
    pub fn i_element(&self) -> usize {
        2 * self.nd
    }

    /// First state of modelled cell k.
    pub fn i_cell(&self, k: usize) -> usize {
        self.i_element() + self.coupling.as_ref().map_or(0, |c| c.element.eta(k))
    }

    /// Governor integrator index (== first energy index without an engine).
    pub fn i_governor(&self) -> usize {
        self.i_element() + self.coupling.as_ref().map_or(0, |c| c.element.n_states())
    }

    /// First energy integral index.
    pub fn i_energy(&self) -> usize {
        self.i_governor() + usize::from(self.engine.is_some())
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
        if let Some(c) = &self.coupling {
            let (db, sb) = c.outer;
            let rb = rho[db] * sb;
            for (i, e) in c.element.rigid_rotation().into_iter().enumerate() {
                rho[2 * nd + i] = e * rb;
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
        let nd = self.nd;
        for i in 0..xt.len() {
            x[i] = xt[i];
            if self.rho[i] != 0.0 && i != self.ref_pos && i != self.ref_vel {
                let is_vel = (nd..2 * nd).contains(&i) || self.is_cell_velocity(i);
                x[i] += self.rho[i] * if is_vel { vr } else { qr };
            }
        }
    }

    fn is_cell_velocity(&self, i: usize) -> bool {
        match &self.coupling {
            Some(c) if i >= self.i_element() && i < self.i_governor() => c.element.is_modal_rate(i - self.i_element()),
            _ => false,
        }
    }

    /// Solver state from a physical one.
    pub fn transformed(&self, x: &[f64]) -> Vec<f64> {
        let (qr, vr) = (x[self.ref_pos], x[self.ref_vel]);
        let nd = self.nd;
        let mut xt = x.to_vec();
        for i in 0..x.len() {
            if self.rho[i] != 0.0 && i != self.ref_pos && i != self.ref_vel {
                let is_vel = (nd..2 * nd).contains(&i) || self.is_cell_velocity(i);
                xt[i] -= self.rho[i] * if is_vel { vr } else { qr };
            }
        }
        xt
    }

    /// Node angle \[rad\] and speed [rad/s] from a physical state.
    pub fn node_motion(&self, x: &[f64], dof: (usize, f64)) -> (f64, f64) {
        (x[dof.0] * dof.1, x[self.nd + dof.0] * dof.1)
    }

    /// Chamber state of modelled cell `k` of the hydraulic coupling for a physical state.
    pub fn chamber(&mut self, x: &[f64], k: usize) -> ChamberState {
        let (i0, ig) = (self.i_element(), self.i_governor());
        let c = self.coupling.as_mut().expect("coupling");
        let theta = c.angles(x);
        c.element.chamber(theta, &x[i0..ig], k)
    }

    /// Coupling torques (whole coupling) for a physical state: T1 transmitted from the inner member into the
    /// coupling, T2 delivered by the coupling to the outer member, and the limiter torque on the inner member.
    pub fn coupling_torques(&mut self, x: &[f64]) -> Option<CouplingTorques> {
        let (i0, ig, nd) = (self.i_element(), self.i_governor(), self.nd);
        let c = self.coupling.as_mut()?;
        let theta = c.angles(x);
        let [f1, f2] = c.element.member_forces(theta, &x[i0..ig]);
        let r = c.rates(x, nd);
        let lim = c.element.limiter_torque(theta[0] - theta[1], r[0] - r[1]);
        // forces on the members: inner f1 + lim, outer f2 − lim
        Some(CouplingTorques { inner: -(f1 + lim), outer: f2 - lim, limiter: lim })
    }

    /// Limiter torque on the inner member (spring and damper in contact) [N·m].
    pub fn limiter_torque(&self, x: &[f64]) -> f64 {
        let Some(c) = &self.coupling else { return 0.0 };
        let (th, r) = (c.angles(x), c.rates(x, self.nd));
        c.element.limiter_torque(th[0] - th[1], r[0] - r[1])
    }

    /// Engine torque (governor + harmonics at the engine node are separate): governor torque and integrator
    /// rate for a physical state at t.
    pub fn engine_torque(&self, t: f64, x: &[f64]) -> Option<(f64, f64)> {
        let (e, dof) = self.engine.as_ref()?;
        if let Some(tq) = self.fixed_engine_torque {
            return Some((tq, 0.0));
        }
        let (_, w) = self.node_motion(x, *dof);
        Some(e.governor(t, w, x[self.i_governor()]))
    }

    /// Propeller law torque (absorbed, positive) and ice torque on the propeller (≤ 0) [N·m].
    pub fn propeller_torques(&self, x: &[f64]) -> (f64, f64) {
        let Some(p) = &self.propeller else { return (0.0, 0.0) };
        let (th, w) = self.node_motion(x, p.dof);
        let law = crate::propeller::law_torque(p.law, w);
        let ice = match (&p.ice, p.ice_started) {
            (Some(seq), true) => seq.torque_at_propeller_angle(th),
            _ => 0.0,
        };
        (law, ice)
    }

    /// Right-hand side in physical form: D·ẋ = f (D the diagonal mass matrix).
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
        let mut lin_power = 0.0;
        for d in 0..nd {
            out[nd + d] = -kq[d] - cv[d];
            lin_power += v[d] * cv[d];
        }
        (self.kq, self.cv) = (kq, cv);
        let ie = self.i_energy();
        // engine
        let mut engine_power = 0.0;
        if let Some((e_torque, rate)) = self.engine_torque(t, x) {
            let (_, dof) = self.engine.as_ref().expect("engine");
            let (d, s) = *dof;
            out[nd + d] += s * e_torque;
            engine_power += e_torque * x[nd + d] * s;
            out[self.i_governor()] = rate;
        }
        for h in &self.harmonics {
            let (d, s) = h.dof;
            let th = x[d] * s;
            let tq = h.amplitude * (h.order * th + h.phase).cos();
            out[nd + d] += s * tq;
            engine_power += tq * x[nd + d] * s;
        }
        // propeller
        let (law, ice) = self.propeller_torques(x);
        let (mut law_power, mut ice_power) = (0.0, 0.0);
        if let Some(p) = &self.propeller {
            let (d, s) = p.dof;
            out[nd + d] += s * (ice - law);
            let w = x[nd + d] * s;
            law_power = law * w;
            ice_power = -ice * w;
        }
        // hydraulic coupling: the element's own states, and its loads on the members
        let (mut slit_power, mut modal_power, mut lim_power) = (0.0, 0.0, 0.0);
        let (i0, ig) = (self.i_element(), self.i_governor());
        if let Some(c) = self.coupling.as_mut() {
            let (theta, rates) = (c.angles(x), c.rates(x, nd));
            let balance = OilBalance::Explicit { member_rates: rates };
            let loads = c.element.rates(theta, balance, &x[i0..ig], &mut out[i0..ig]);
            let lim = c.element.limiter_torque(theta[0] - theta[1], rates[0] - rates[1]);
            let ((di, si), (do_, so)) = (c.inner, c.outer);
            out[nd + di] += si * (loads.inner + lim);
            out[nd + do_] += so * (loads.outer - lim);
            slit_power = loads.slit_power;
            modal_power = loads.modal_power;
            lim_power = c.element.limiter_power(rates[0] - rates[1]);
        }
        out[ie] = engine_power;
        out[ie + 1] = law_power;
        out[ie + 2] = ice_power;
        out[ie + 3] = lin_power;
        out[ie + 4] = slit_power;
        out[ie + 5] = modal_power;
        out[ie + 6] = lim_power;
    }

    /// The solver's rates from physical forces f (D·ẋ = f): x̃' = R⁻¹·D⁻¹·f (f is overwritten by ẋ).
    pub fn transformed_rate(&self, f: &mut [f64], out: &mut [f64]) {
        for i in 0..f.len() {
            f[i] /= self.mass_diagonal(i);
        }
        let (qr, vr) = (f[self.ref_pos], f[self.ref_vel]);
        let nd = self.nd;
        for i in 0..f.len() {
            out[i] = f[i];
            if self.rho[i] != 0.0 && i != self.ref_pos && i != self.ref_vel {
                let is_vel = (nd..2 * nd).contains(&i) || self.is_cell_velocity(i);
                out[i] -= self.rho[i] * if is_vel { vr } else { qr };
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
        match &self.coupling {
            Some(c) if i >= self.i_element() && i < self.i_governor() => c.element.mass_diagonal(i - self.i_element()),
            _ => 1.0,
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
        let (i0, ig) = (self.i_element(), self.i_governor());
        if let Some(c) = self.coupling.as_mut() {
            let theta = c.angles(x);
            e += c.element.stored_energy(theta, &x[i0..ig]);
        }
        e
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
    fn n_events(&self) -> usize {
        3 + self.time_events.len()
    }

    fn event_spec(&self, k: usize) -> EventSpec {
        match &self.coupling {
            Some(c) if k < 2 => c.element.limiter_event_spec(k),
            _ => EventSpec { direction: EventDirection::Rising, terminal: true },
        }
    }

    fn events(&mut self, t: f64, xt: &[f64], g: &mut [f64]) {
        let x = self.physical(xt);
        g[0] = -1.0;
        g[1] = -1.0;
        if let Some(c) = &self.coupling {
            let th = c.angles(&x);
            g[..2].copy_from_slice(&c.element.limiter_events(th[0] - th[1]));
        }
        g[2] = -1.0;
        if let Some(p) = &self.propeller
            && let Some(b) = p.next_breakpoint
        {
            let (th, _) = self.node_motion(&x, p.dof);
            g[2] = th - b;
        }
        for (i, &te) in self.time_events.iter().enumerate() {
            g[3 + i] = t - te;
        }
    }
}
