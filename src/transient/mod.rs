//! The drive train under ice in the time domain (issue 4): run-up from rest with the engine's governor, the
//! rules' ice sequence driven by the simulated propeller angle, and the response of every element, with the
//! coupling as the physical hydraulic model or as the classic linear one.

pub mod channels;
pub mod drive_train;
pub mod linearised;
pub mod settle;
pub mod sweep;

use crate::assembly::Assembly;
use crate::error::{ComputeError, Error, InputError, StopReason};
use crate::model::{ElementKind, End, Model};
use crate::solver::{Radau5, Radau5Options, SolverStats, Stop, Tolerance};
pub use channels::{ChannelKey, CouplingQuantity};
pub use drive_train::{
    Contact, DriveTrain, ENERGY_NAMES, EngineLoad, Harmonic, HydraulicPlacement, Load, N_ENERGY, PropellerPart,
    TrainEvent,
};
pub use settle::Settling;
use std::ops::ControlFlow;

/// Default step budget of one time-domain run (step attempts, every phase together): the reference ICE-1A case
/// needs ≈ 9 600 steps, the dearest run the tests make (12 cells resting on the twist limiter through a 28 s
/// run-up) 1.01 million (≈ 30 s in release); five million is room for that and more, ≈ 2–3 minutes of work at
/// ≈ 30–40 µs a step, and a run that needs more is not converging: it ends with exit 1 and its statistics.
pub const DEFAULT_MAX_STEPS: usize = 5_000_000;

/// Default wall-clock budget of one time-domain run \[s\]: the reference case takes ≈ 0.9 s in release (the
/// run-up to the settled start included) and a few seconds in the dev profile; five minutes leaves room for slow
/// machines and tight tolerances while a run that cannot finish still ends, with exit 1 and its statistics.
pub const DEFAULT_MAX_WALL_TIME: f64 = 300.0;

/// Latest earliest start of the ice (`ice.start_time`) \[s\]: a run-up settles within seconds; a later start
/// only simulates the settled train for longer (each simulated second costs ≈ 700 steps).
pub const MAX_START_TIME: f64 = 600.0;

/// Longest wait for the run-up to settle (`ice.max_settling_time`, `--max-settling-time`) \[s\]: the reference
/// train settles in ≈ 9 s; a train that has not settled in ten minutes of simulated time will not.
pub const MAX_SETTLING_TIME: f64 = 600.0;

/// Longest simulated time after the last ice contact (`--after`) \[s\]: the ringing of the slowest flexible mode
/// has decayed within seconds; the time series is stored at 1 ms, so 60 s is ≈ 60 000 samples a channel.
pub const MAX_AFTER_ICE: f64 = 60.0;

/// Once the first contact is armed (at most one propeller revolution ahead), it must come within this many
/// revolution times at the bollard speed [-]; a propeller that turns slower than 1/20 of it is stalled.
pub const CONTACT_WAIT_REVOLUTIONS: f64 = 20.0;

/// The ice sequence must end within this multiple of its duration at the bollard speed [-]: the ice slows the
/// propeller by a few per cent (5.7 % in the reference case); twenty times longer means it has stalled it.
pub const SEQUENCE_SLOWDOWN: f64 = 20.0;

/// Largest simulated time of any run \[s\]: [`MAX_START_TIME`] + [`MAX_SETTLING_TIME`] + the contact, the sequence
/// and [`MAX_AFTER_ICE`] fit well within it; a run beyond it ends with exit 1 whatever kept it going.
pub const MAX_SIMULATED_TIME: f64 = 1800.0;

/// Damping frequency of the classic linear coupling, the thesis's coupling-ref (§5.1): the default of
/// `torvib ice --coupling linear`, of the sweeps and of the report [rad/s].
pub const COUPLING_REF_DAMPING_FREQUENCY: f64 = 43.0;

/// How the coupling is modelled in the time domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CouplingChoice {
    /// The physical hydraulic model (the catalogue coupling's `physical_model`).
    Hydraulic,
    /// C_Tstat with the catalogue's viscous damping κ·C_Tdyn/ω at `reference_frequency` [rad/s] (the thesis's
    /// coupling-ref uses 43 rad/s, §5.1).
    Linear {
        /// ω at which the damping coefficient is taken [rad/s].
        reference_frequency: f64,
    },
}

/// Which propeller law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PropellerCondition {
    /// Open water: absorbs the rated power at rated speed.
    OpenWater,
    /// Bollard condition: absorbs the nominal torque at the bollard speed.
    Bollard,
}

/// Options of a transient run.
#[derive(Debug, Clone)]
pub struct TransientOptions {
    /// Coupling model.
    pub coupling: CouplingChoice,
    /// Propeller law.
    pub condition: PropellerCondition,
    /// Solver relative tolerance [-].
    pub rtol: f64,
    /// Output interval \[s\].
    pub output_step: f64,
    /// Simulated time after the last ice contact \[s\].
    pub after_ice: f64,
    /// End time when there is no ice \[s\].
    pub end_time: f64,
    /// Coupling cells modelled explicitly.
    pub modelled_cells: usize,
    /// Engine harmonic excitation on (the model's `[[excitation]]`).
    pub harmonics: bool,
    /// Governor on (off: the engine delivers the constant `engine_torque`).
    pub governor: bool,
    /// With the governor off: the engine's constant torque [N·m] (the system is then linear when the coupling
    /// is linear, the propeller has no law and the harmonics are off).
    pub engine_torque: f64,
    /// Replace the model's ice load (sweeps).
    pub ice: Option<crate::ice::IceLoad>,
    /// Earliest start at this propeller angle (and the contact's phase) instead of the model's start \[rad\].
    pub start_angle: Option<f64>,
    /// The first contact's phase is shifted by this much propeller rotation \[rad\] (sweeps over the sequence's
    /// starting angle relative to the crank angle).
    pub start_offset: f64,
    /// Settling tolerance instead of the model's `[ice]` one [-] (see [`crate::ice::DEFAULT_SETTLING_TOLERANCE`]).
    pub settling_tolerance: Option<f64>,
    /// Simulated time after the earliest start allowed for settling instead of the model's \[s\].
    pub max_settling_time: Option<f64>,
    /// Set-point speeds scaled by this factor (sweeps over speed) [-].
    pub speed_factor: f64,
    /// Step budget of the whole run (step attempts); spent: exit 1 with the solver statistics (default
    /// [`DEFAULT_MAX_STEPS`]).
    pub max_steps: usize,
    /// Wall-clock budget of the whole run \[s\]; spent: exit 1 with the solver statistics (default
    /// [`DEFAULT_MAX_WALL_TIME`]).
    pub max_wall_time: f64,
    /// Where to show the run's progress (simulated time, phase, steps); `None` shows nothing.
    pub progress: Option<indicatif::ProgressBar>,
}

impl Default for TransientOptions {
    fn default() -> Self {
        TransientOptions {
            coupling: CouplingChoice::Hydraulic,
            condition: PropellerCondition::Bollard,
            rtol: 1e-6,
            output_step: 1e-3,
            after_ice: 2.0,
            end_time: 10.0,
            modelled_cells: 1,
            harmonics: true,
            governor: true,
            engine_torque: 0.0,
            ice: None,
            start_angle: None,
            start_offset: 0.0,
            settling_tolerance: None,
            max_settling_time: None,
            speed_factor: 1.0,
            max_steps: DEFAULT_MAX_STEPS,
            max_wall_time: DEFAULT_MAX_WALL_TIME,
            progress: None,
        }
    }
}

/// A recorded channel.
#[derive(Debug, Clone)]
pub struct Channel {
    /// What it is.
    pub key: ChannelKey,
    /// Name (element or node, and what): the key's display text.
    pub name: String,
    /// Unit.
    pub unit: &'static str,
    /// Values at the output times.
    pub values: Vec<f64>,
    /// Whether the channel is an element torque (for the peak table).
    pub torque: bool,
}

/// Peak torques of one element during the ice sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakRow {
    /// The torque channel.
    pub key: ChannelKey,
    /// Its name.
    pub name: String,
    /// Largest torque [N·m].
    pub max_torque: f64,
    /// Smallest torque [N·m].
    pub min_torque: f64,
    /// Response torque Q_r = max(|max|, |min|) [N·m].
    pub response_torque: f64,
}

/// The energy balance of a run \[J\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyBalance {
    /// Engine work (governor and harmonic torques).
    pub engine: f64,
    /// Absorbed by the propeller law.
    pub propeller: f64,
    /// Absorbed by the ice.
    pub ice: f64,
    /// Dissipated: linear dampers, slit, spring modal damping, limiter damper.
    pub dissipated: f64,
    /// Change of stored energy (kinetic, strain, oil, limiter).
    pub stored: f64,
}

impl EnergyBalance {
    /// |engine − propeller − ice − dissipated − stored| / engine [-].
    pub fn relative_error(&self) -> f64 {
        ((self.engine - self.propeller - self.ice - self.dissipated - self.stored) / self.engine).abs()
    }
}

/// The result of a transient run.
#[derive(Debug, Clone)]
pub struct TransientResult {
    /// Output times \[s\].
    pub time: Vec<f64>,
    /// Recorded channels.
    pub channels: Vec<Channel>,
    /// Peak table over the ice window.
    pub peaks: Vec<PeakRow>,
    /// Ice window (first contact, last contact + after_ice) \[s\].
    pub ice_window: Option<[f64; 2]>,
    /// Time of the last ice contact \[s\].
    pub ice_end: Option<f64>,
    /// Q_max [N·m].
    pub q_max: Option<f64>,
    /// Number of blade impacts.
    pub impacts: Option<u32>,
    /// Limiter contact at any time, and during the ice window.
    pub limiter_engaged: (bool, bool),
    /// Time the limiter first engaged \[s\].
    pub limiter_first_contact: Option<f64>,
    /// Energy balance over the whole run.
    pub energy: EnergyBalance,
    /// Solver statistics.
    pub stats: SolverStats,
    /// The physical state when the ice began (the operating point for the linearisation).
    pub state_at_ice: Option<Vec<f64>>,
    /// When the ice began after the run-up settled, and the ringing left then.
    pub settling: Option<Settling>,
    /// Coupling description.
    pub coupling: String,
}

impl TransientResult {
    /// A channel by name (as printed; see [`ChannelKey`]'s display).
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// A channel by key.
    pub fn channel_by(&self, key: &ChannelKey) -> Option<&Channel> {
        self.channels.iter().find(|c| c.key == *key)
    }

    /// The twist of element `element`, a linear element's or a hydraulic coupling's.
    pub fn twist(&self, element: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| {
            c.key.element() == Some(element)
                && matches!(
                    c.key,
                    ChannelKey::Twist { .. } | ChannelKey::Coupling { quantity: CouplingQuantity::Twist, .. }
                )
        })
    }

    /// (max, min) of a channel over the times t0 ≤ t ≤ t1 \[s\] (in the channel's unit); `None` when the channel
    /// does not exist or has no sample there.
    pub fn channel_range(&self, key: &ChannelKey, t0: f64, t1: f64) -> Option<(f64, f64)> {
        let c = self.channel_by(key)?;
        let (hi, lo) = self
            .time
            .iter()
            .zip(&c.values)
            .filter(|(t, _)| **t >= t0 && **t <= t1)
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(h, l), (_, v)| (h.max(*v), l.min(*v)));
        (hi >= lo).then_some((hi, lo))
    }
}

/// Build the time-domain ODE of a model (exposed for the linearisation and the tests).
pub fn build(model: &Model, opts: &TransientOptions) -> Result<DriveTrain, Error> {
    if opts.governor && model.engine.is_none() {
        // without an engine the propeller never reaches speed and the ice sequence never begins
        return Err(InputError::key(
            &model.source,
            "engine",
            "missing: the time-domain analysis needs an `[engine]` section (governor and speed schedule)",
        )
        .into());
    }
    let mut m = model.clone();
    let mut hydraulic = Vec::new();
    // the catalogue coupling becomes the physical model or the linear reference
    let cat: Vec<usize> =
        (0..m.elements.len()).filter(|&i| matches!(m.elements[i].kind, ElementKind::CatalogueCoupling(_))).collect();
    for &i in cat.iter().rev() {
        let ElementKind::CatalogueCoupling(c) = m.elements[i].kind.clone() else { continue };
        match opts.coupling {
            CouplingChoice::Linear { reference_frequency: w } => {
                let classic = c.catalogue.classic_linear(w);
                m.elements[i].kind =
                    ElementKind::LinearCoupling { stiffness: classic.stiffness, damping: classic.damping };
            }
            CouplingChoice::Hydraulic => {
                let phys = c.physical.clone().map(|h| *h).ok_or_else(|| {
                    InputError::key(
                        &model.source,
                        format!("coupling `{}`.physical_model", m.elements[i].name),
                        "missing: the hydraulic coupling needs a physical model file",
                    )
                })?;
                let (End::Node(a), End::Node(b)) = (m.elements[i].from, m.elements[i].to) else {
                    return Err(
                        InputError::key(&model.source, "coupling", "a hydraulic coupling must join two nodes").into()
                    );
                };
                hydraulic.push(HydraulicPlacement {
                    name: m.elements[i].name.clone(),
                    inner_node: a,
                    outer_node: b,
                    model: phys,
                    modelled_cells: opts.modelled_cells,
                });
                m.elements.remove(i);
            }
        }
    }
    // the propeller damping of the linear core is replaced by the nonlinear law
    let propeller = m.propeller.clone();
    let asm = Assembly::new(&Model { propeller: None, ..m.clone() });
    let mut engine = m.engine.clone();
    if let Some(e) = engine.as_mut() {
        for p in &mut e.schedule.points {
            p.1 *= opts.speed_factor;
        }
        if !opts.governor {
            e.proportional = 0.0;
            e.integral = 0.0;
        }
    }
    let ice = opts.ice.or(model.ice);
    let prop = match &propeller {
        Some(p) => {
            let law = match opts.condition {
                PropellerCondition::OpenWater => p.law_coefficient,
                PropellerCondition::Bollard => p.bollard_law_coefficient.ok_or_else(|| {
                    InputError::key(
                        &model.source,
                        "propeller.bollard_law_coefficient",
                        "missing, and it cannot be derived (needs the engine's nominal torque and the rated speed)",
                    )
                })?,
            };
            Some(PropellerPart {
                dof: asm.node_dof(p.node),
                law,
                ice: ice.map(|load| load.sequence),
                ice_started: false,
                next_breakpoint: None,
            })
        }
        None => None,
    };
    // the couplings in the model's order (collected from the last)
    hydraulic.reverse();
    // the loads in the order their torques are added: the engine, its harmonics, the propeller
    let mut loads = Vec::new();
    if let Some(engine) = engine {
        let dof = asm.node_dof(engine.node);
        let fixed_torque = (!opts.governor).then_some(opts.engine_torque);
        loads.push(Load::Engine(EngineLoad { engine, dof, fixed_torque, state: 0 }));
    }
    if opts.harmonics {
        loads.extend(m.excitations.iter().map(|x| {
            Load::Harmonic(Harmonic {
                dof: asm.node_dof(x.node),
                order: x.order,
                amplitude: x.amplitude,
                phase: x.phase,
            })
        }));
    }
    loads.extend(prop.map(Load::Propeller));
    let mut dt = DriveTrain::new(asm, hydraulic, loads);
    dt.atol = tolerances(&dt);
    Ok(dt)
}

/// Absolute tolerances per transformed state: twists to 1e-9 rad, rates 1e-7 rad/s, spring coordinates 1e-10 m,
/// oil 1 Pa, energies 1 J, the governor 1 N·m.
fn tolerances(dt: &DriveTrain) -> Vec<f64> {
    let n = dt.n();
    let nd = dt.nd;
    let mut a = vec![1.0; n];
    for d in 0..nd {
        a[d] = 1e-9;
        a[nd + d] = 1e-7;
    }
    for c in &dt.couplings {
        a[c.states.clone()].copy_from_slice(&c.element.absolute_tolerances());
    }
    a
}

fn compute(context: &str) -> impl Fn(crate::solver::SolverError) -> Error + '_ {
    move |e| ComputeError::solver(context, e).into()
}

/// How the run models its couplings, for the result's header.
fn coupling_description(dt: &DriveTrain, choice: CouplingChoice) -> String {
    match choice {
        CouplingChoice::Hydraulic if dt.couplings.is_empty() => "linear elements only".to_string(),
        CouplingChoice::Hydraulic => dt
            .couplings
            .iter()
            .map(|c| {
                format!(
                    "hydraulic ({} cells, h = {:.2} mm, C_d·A = {:.4e} m²)",
                    c.element.model.cells(),
                    c.element.model.spring_height() * 1e3,
                    c.element.model.orifice_area
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        CouplingChoice::Linear { reference_frequency } => {
            format!("linear (C_Tstat, damping at {reference_frequency} rad/s)")
        }
    }
}

/// What a run has passed so far: the ice sequence's first and last contact, the limiter's contacts, the end time.
#[derive(Debug, Default)]
struct Milestones {
    /// The first ice contact \[s\].
    ice_begin: Option<f64>,
    /// The last ice contact \[s\].
    ice_end: Option<f64>,
    /// The physical state at the first contact.
    state_at_ice: Option<Vec<f64>>,
    /// The limiter's first contact \[s\].
    first_contact: Option<f64>,
    /// Whether a limiter was in contact during the ice window.
    contact_in_ice: bool,
    /// Whether a limiter was in contact at any time.
    any_contact: bool,
    /// The settling found when the ice began.
    settling: Option<Settling>,
}

impl Milestones {
    /// Act on state event `ev` of the drive train (its physical state `x`): switch a limiter's contact, advance
    /// the ice sequence to its next breakpoint. Returns the run's end time once the last contact is known.
    fn on_event(
        &mut self,
        dt: &mut DriveTrain,
        index: usize,
        t: f64,
        x: &[f64],
        waiter: Option<&mut settle::Waiter>,
        after_ice: f64,
    ) -> Option<f64> {
        let in_contact = |dt: &DriveTrain| dt.couplings.iter().any(|c| c.element.contact != Contact::Free);
        match dt.event(index) {
            TrainEvent::Limiter { coupling, event } => {
                let c = &mut dt.couplings[coupling].element;
                c.contact = c.contact.after_event(event);
                if c.contact != Contact::Free {
                    self.any_contact = true;
                    self.first_contact.get_or_insert(t);
                    if self.ice_begin.is_some_and(|b| t >= b) && self.ice_end.is_none_or(|e| t <= e + after_ice) {
                        self.contact_in_ice = true;
                    }
                }
                None
            }
            TrainEvent::IceBreakpoint => {
                let contact_now = in_contact(dt);
                let p = dt.propeller_mut().expect("an ice breakpoint needs the propeller");
                let seq = p.ice.as_ref().expect("a breakpoint is set only with an ice sequence");
                let th = p.angle(x);
                p.next_breakpoint = seq.next_breakpoint_after(th - seq.start_angle()).map(|b| b + seq.start_angle());
                if self.ice_begin.is_none() {
                    self.ice_begin = Some(t);
                    self.state_at_ice = Some(x.to_vec());
                    self.contact_in_ice |= contact_now;
                    self.settling = waiter.and_then(|w| w.finish(t, th));
                }
                p.next_breakpoint.is_none().then(|| {
                    self.ice_end = Some(t);
                    t + after_ice
                })
            }
            // schedule steps: the solver restarts on the discontinuity
            TrainEvent::Schedule => None,
        }
    }
}

/// The peak-torque table: the largest and smallest value of every element-torque channel over `[a, b]` \[s\].
fn peak_table(time: &[f64], channels: &[Channel], [a, b]: [f64; 2]) -> Vec<PeakRow> {
    channels
        .iter()
        .filter(|c| c.torque)
        .map(|c| {
            let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
            for (t, v) in time.iter().zip(&c.values) {
                if *t >= a && *t <= b {
                    hi = hi.max(*v);
                    lo = lo.min(*v);
                }
            }
            PeakRow {
                key: c.key.clone(),
                name: c.name.clone(),
                max_torque: hi,
                min_torque: lo,
                response_torque: hi.abs().max(lo.abs()),
            }
        })
        .collect()
}

/// Run the drive train from rest through the run-up, the ice sequence and `after_ice` seconds after it.
pub fn run(model: &Model, opts: &TransientOptions) -> Result<TransientResult, Error> {
    let mut dt = build(model, opts)?;
    let coupling_desc = coupling_description(&dt, opts.coupling);
    let n = dt.n();
    let x0 = vec![0.0; n];
    let (max_steps, wall) = budgets(opts)?;
    let options = Radau5Options {
        rtol: Tolerance::Scalar(opts.rtol),
        atol: Tolerance::Vector(dt.atol.iter().map(|a| a * opts.rtol / 1e-6).collect()),
        // the run's budgets hold over every call together; one call may use all of it (the life-long budget
        // fires first and names itself)
        max_steps: usize::MAX,
        step_budget: Some(max_steps),
        wall_time_budget: Some(wall),
        ..Radau5Options::default()
    };
    let mut solver = Radau5::new(&dt, 0.0, &x0, options).map_err(compute("transient: solver setup"))?;
    let stopped = |s: &Radau5, reason: StopReason| -> Error {
        ComputeError::stopped("transient", reason, s.t(), s.stats()).into()
    };
    let limits = RunLimits::new(model, opts);
    // end time: the ice sequence's end is known once it starts (its duration in angle at the bollard speed is
    // only an estimate before): integrate to a provisional end and extend
    let keys = channels::keys(&dt);
    let mut time = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); keys.len()];
    let mut next_out = 0usize;
    let mut t_end = if dt.propeller().is_some_and(|p| p.ice.is_some()) { f64::INFINITY } else { opts.end_time };
    let mut passed = Milestones::default();
    let stored0 = dt.stored_energy(&x0);
    let mut waiter = waiter(model, opts, &dt, &keys)?;
    let mut next_sample = 0usize;
    // a provisional horizon while the sequence's end is unknown; short while waiting for the train to settle, so
    // that the contact is armed soon after the criterion holds
    let horizon = |t: f64, waiting: bool| t + if waiting { 0.25 } else { 1.0 };
    let mut armed: Option<(f64, f64, f64)> = None;
    loop {
        let waiting = waiter.as_ref().is_some_and(settle::Waiter::sampling);
        let target = if t_end.is_finite() { t_end } else { horizon(solver.t(), waiting) };
        let phase = match (passed.ice_begin, passed.ice_end) {
            (None, _) if waiting => "run-up, waiting to settle",
            (Some(_), None) => "ice sequence",
            (Some(_), Some(_)) => "after the ice",
            _ => "run",
        };
        let stop = {
            let mut recorded: Vec<(f64, Vec<f64>)> = Vec::new();
            let mut monitored: Vec<(f64, Vec<f64>)> = Vec::new();
            let out_dt = opts.output_step;
            let stop = solver
                .integrate(&mut dt, target, |view| {
                    // a sign of life every 64 accepted steps (indicatif limits the redraws)
                    if let Some(bar) = &opts.progress
                        && view.stats().n_accepted % 64 == 0
                    {
                        bar.set_message(format!(
                            "{phase}: t = {:.3} s simulated, {} steps ({} rejected)",
                            view.t(),
                            view.stats().n_steps,
                            view.stats().n_rejected
                        ));
                    }
                    while waiting && (next_sample as f64) * settle::SAMPLE_STEP <= view.t() + 1e-12 {
                        let ts = next_sample as f64 * settle::SAMPLE_STEP;
                        let mut xs = vec![0.0; n];
                        if ts >= view.t_prev() - 1e-12 && view.interpolate(ts.min(view.t()), &mut xs).is_ok() {
                            monitored.push((ts, xs));
                        }
                        next_sample += 1;
                    }
                    while (next_out as f64) * out_dt <= view.t() + 1e-12 {
                        let ts = next_out as f64 * out_dt;
                        if ts >= view.t_prev() - 1e-12 {
                            let mut xs = vec![0.0; n];
                            if view.interpolate(ts.min(view.t()), &mut xs).is_ok() {
                                recorded.push((ts, xs));
                            }
                        }
                        next_out += 1;
                    }
                    ControlFlow::Continue(())
                })
                .map_err(|e| stopped(&solver, e.into()))?;
            for (ts, xs) in recorded {
                let x = dt.physical(&xs);
                time.push(ts);
                for (c, v) in values.iter_mut().zip(channels::values(&mut dt, ts, &x)) {
                    c.push(v);
                }
            }
            if let Some(w) = waiter.as_mut() {
                for (ts, xs) in monitored {
                    let x = dt.physical(&xs);
                    let theta = dt.propeller().map_or(0.0, |p| p.angle(&x));
                    w.sample(ts, theta, &channels::values(&mut dt, ts, &x));
                }
                if let Some(reason) = w.overdue(solver.t()) {
                    return Err(stopped(&solver, reason.into()));
                }
                // settled: the first contact at the next propeller angle at the start phase
                let x = dt.physical(solver.x());
                if let Some(p) = dt.propeller_mut()
                    && let Some(angle) = w.arm(p.angle(&x))
                    && let Some(seq) = p.ice.take()
                {
                    p.ice = Some(seq.with_start_angle(angle));
                    p.ice_started = true;
                    p.next_breakpoint = Some(angle);
                    armed = Some((solver.t(), p.angle(&x), angle));
                    solver.system_changed();
                }
            }
            stop
        };
        match stop {
            Stop::Reached | Stop::Interrupted => {
                if t_end.is_finite() && solver.t() >= t_end {
                    break;
                }
            }
            Stop::Event(ev) => {
                let x = dt.physical(&ev.x);
                if let Some(end) = passed.on_event(&mut dt, ev.index, ev.t, &x, waiter.as_mut(), opts.after_ice) {
                    t_end = end;
                }
                solver.system_changed();
            }
        }
        // a run that cannot begin or end its ice sequence stops here, within its stated simulated time
        let theta = dt.propeller().map_or(0.0, |p| p.angle(&dt.physical(solver.x())));
        if let Some(reason) = limits.exceeded(solver.t(), theta, armed, passed.ice_begin, passed.ice_end) {
            return Err(stopped(&solver, reason.into()));
        }
    }
    let xf = dt.physical(solver.x());
    let ie = dt.i_energy();
    let stored = dt.stored_energy(&xf) - stored0;
    let energy = EnergyBalance {
        engine: xf[ie],
        propeller: xf[ie + 1],
        ice: xf[ie + 2],
        dissipated: xf[ie + 3] + xf[ie + 4] + xf[ie + 5] + xf[ie + 6],
        stored,
    };
    let channels: Vec<Channel> = keys
        .into_iter()
        .zip(values)
        .map(|(key, values)| Channel {
            name: key.to_string(),
            unit: key.unit(),
            torque: key.is_element_torque(),
            key,
            values,
        })
        .collect();
    let window =
        passed.ice_begin.map(|b| [b, passed.ice_end.map_or(solver.t(), |e| (e + opts.after_ice).min(solver.t()))]);
    let peaks = window.map_or_else(Vec::new, |w| peak_table(&time, &channels, w));
    let ice = dt.propeller().and_then(|p| p.ice.as_ref());
    Ok(TransientResult {
        time,
        channels,
        peaks,
        ice_window: window,
        ice_end: passed.ice_end,
        q_max: ice.map(|s| s.q_max()),
        impacts: ice.map(|s| s.impacts()),
        limiter_engaged: (passed.any_contact, passed.contact_in_ice),
        limiter_first_contact: passed.first_contact,
        energy,
        stats: *solver.stats(),
        state_at_ice: passed.state_at_ice,
        settling: passed.settling,
        coupling: coupling_desc,
    })
}

/// The run's step budget and wall-clock budget, validated.
fn budgets(opts: &TransientOptions) -> Result<(usize, std::time::Duration), Error> {
    if opts.max_steps == 0 {
        return Err(InputError::argument("--max-steps", "must be ≥ 1").into());
    }
    let wall = std::time::Duration::try_from_secs_f64(opts.max_wall_time)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| InputError::argument("--max-wall-time", format!("must be > 0 s, got {}", opts.max_wall_time)))?;
    Ok((opts.max_steps, wall))
}

/// The limits of simulated time of the phases after the run-up: the armed first contact, the sequence, the run.
struct RunLimits {
    /// One propeller revolution at the bollard speed \[s\] (∞ without ice).
    revolution: f64,
    /// The sequence's length \[rad\].
    sequence: f64,
}

impl RunLimits {
    fn new(model: &Model, opts: &TransientOptions) -> RunLimits {
        match opts.ice.or(model.ice) {
            Some(load) => RunLimits {
                revolution: 1.0 / (load.q_max.bollard_speed_rps * opts.speed_factor),
                sequence: load.sequence.duration(),
            },
            None => RunLimits { revolution: f64::INFINITY, sequence: 0.0 },
        }
    }

    /// Why the run must stop at time `t` \[s\] with the propeller at `theta` \[rad\], if it must: `armed` is (time
    /// \[s\], propeller angle \[rad\], the contact's angle \[rad\]) once the first contact is armed.
    fn exceeded(
        &self,
        t: f64,
        theta: f64,
        armed: Option<(f64, f64, f64)>,
        ice_begin: Option<f64>,
        ice_end: Option<f64>,
    ) -> Option<String> {
        if let (Some((ta, th0, contact)), None) = (armed, ice_begin) {
            let wait = CONTACT_WAIT_REVOLUTIONS * self.revolution;
            if t > ta + wait {
                return Some(format!(
                    "the ice sequence cannot begin: its first contact, armed at t = {ta:.3} s for propeller angle \
                     {:.1}°, was not reached within {wait:.2} s ({CONTACT_WAIT_REVOLUTIONS} revolutions at the bollard \
                     speed): the propeller turned {:.1}° of the {:.1}° to it",
                    contact.to_degrees(),
                    (theta - th0).to_degrees(),
                    (contact - th0).to_degrees()
                ));
            }
        }
        if let (Some(b), None, Some((_, _, contact))) = (ice_begin, ice_end, armed) {
            let allowed = SEQUENCE_SLOWDOWN * self.sequence / std::f64::consts::TAU * self.revolution;
            if t > b + allowed {
                return Some(format!(
                    "the ice sequence cannot end: {allowed:.2} s ({SEQUENCE_SLOWDOWN}× its duration at the bollard \
                     speed) after its first contact at t = {b:.3} s the propeller has milled {:.1}° of its {:.1}° \
                     (the ice stalls it)",
                    (theta - contact).to_degrees(),
                    self.sequence.to_degrees()
                ));
            }
        }
        (t > MAX_SIMULATED_TIME)
            .then(|| format!("the simulated time passed its limit of {MAX_SIMULATED_TIME} s before the run could end"))
    }
}

/// The wait for a settled run-up before the ice, when there is an ice sequence.
fn waiter(
    model: &Model,
    opts: &TransientOptions,
    dt: &DriveTrain,
    keys: &[ChannelKey],
) -> Result<Option<settle::Waiter>, Error> {
    let (Some(p), Some(load)) = (dt.propeller(), opts.ice.or(model.ice)) else { return Ok(None) };
    if p.ice.is_none() {
        return Ok(None);
    }
    let (earliest, phase) = match (opts.start_angle, load.start) {
        (Some(a), _) | (None, Some(crate::ice::IceStart::Angle(a))) => (settle::Earliest::Angle(a), a),
        (None, Some(crate::ice::IceStart::Time(t))) => (settle::Earliest::Time(t), 0.0),
        (None, None) => (settle::Earliest::Time(0.0), 0.0),
    };
    let positive = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(Error::from(InputError::key(&model.source, key, format!("must be finite and > 0, got {v}"))))
        }
    };
    let tolerance = positive("ice.settling_tolerance", opts.settling_tolerance.unwrap_or(load.settling_tolerance))?;
    let max_time = positive("ice.max_settling_time", opts.max_settling_time.unwrap_or(load.max_settling_time))?;
    let node = model.propeller.as_ref().map_or(0, |q| q.node);
    let speed_key = ChannelKey::NodeSpeed { node: model.nodes[node].name.clone() };
    let speed = keys.iter().position(|k| *k == speed_key).unwrap_or(0);
    let bollard = load.q_max.bollard_speed_rps * std::f64::consts::TAU;
    let nominal = dt.engine().map_or(load.q_max.torque, |e| e.engine.nominal_torque);
    if max_time > MAX_SETTLING_TIME {
        return Err(InputError::key(
            &model.source,
            "ice.max_settling_time",
            format!("must be at most {MAX_SETTLING_TIME} s, got {max_time}"),
        )
        .into());
    }
    if let settle::Earliest::Time(t0) = earliest
        && t0 > MAX_START_TIME
    {
        return Err(InputError::key(
            &model.source,
            "ice.start_time",
            format!("must be at most {MAX_START_TIME} s (the run-up settles within seconds), got {t0}"),
        )
        .into());
    }
    // the propeller turns only if the engine's set-point does not end at rest
    let Some(engine) = dt.engine().map(|e| &e.engine).filter(|_| opts.governor) else {
        return Ok(Some(waiter_for(keys, speed, bollard, nominal, earliest, phase, opts, tolerance, max_time)));
    };
    let last = engine.schedule.points.last().map_or(0.0, |p| p.1);
    if last <= 0.0 {
        return Err(InputError::key(
            &model.source,
            "engine.speed_schedule",
            format!(
                "the set-point ends at {} rpm: the engine comes to rest, the propeller does not turn and the ice \
                 sequence cannot begin",
                crate::model::rad_s_to_rpm(last)
            ),
        )
        .into());
    }
    if let settle::Earliest::Angle(a) = earliest {
        // twice the highest set-point, at the propeller, for the whole settling time: an angle beyond is never reached
        let top = engine.schedule.points.iter().map(|p| p.1).fold(0.0, f64::max);
        let node = model.engine.as_ref().map_or(0, |e| e.node);
        let prop = model.propeller.as_ref().map_or(node, |q| q.node);
        let ratio = model.speed_ratios[prop] / model.speed_ratios[node];
        let reach = 2.0 * top * ratio.abs() * max_time;
        if a.abs() > reach {
            return Err(InputError::key(
                &model.source,
                "ice.start_angle_deg",
                format!(
                    "{}° is never reached: the propeller turns at most {:.0}° within max_settling_time = {max_time} s \
                     (twice the highest set-point speed)",
                    a.to_degrees(),
                    reach.to_degrees()
                ),
            )
            .into());
        }
    }
    Ok(Some(waiter_for(keys, speed, bollard, nominal, earliest, phase, opts, tolerance, max_time)))
}

#[allow(clippy::too_many_arguments)]
fn waiter_for(
    keys: &[ChannelKey],
    speed: usize,
    bollard: f64,
    nominal: f64,
    earliest: settle::Earliest,
    phase: f64,
    opts: &TransientOptions,
    tolerance: f64,
    max_time: f64,
) -> settle::Waiter {
    settle::Waiter::new(keys, speed, bollard, nominal, earliest, phase + opts.start_offset, tolerance, max_time)
}
