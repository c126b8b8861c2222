//! `torvib tva`, the torsional vibration calculation a class society approves: the analysis of
//! [`crate::linear::tva`] set up from a model file.
//!
//! # What is set up
//!
//! - **The excitation** of every speed: [`Model::order_excitations`] (the engine by cylinder at the load of the
//!   propeller law, the `[[excitation]]` list), for normal firing and for each cylinder misfiring in turn.
//! - **The engine cycle**: the `[cylinders]` engine's (two-stroke 2π, four-stroke 4π); for a lumped engine,
//!   four-stroke when an order at the engine's speed is a half order, else two-stroke. Harmonics from a node that
//!   turns at another speed than the engine (a blade order through a gearbox) are asynchronous: they widen the
//!   synthesised extremes by their amplitudes ([`crate::linear::synthesis::synthesise_with_asynchronous`]). A
//!   harmonic at the engine's speed that does not fit the cycle is refused.
//! - **The speeds**: `steps` evenly spaced from the first to the last speed, and at every crossing n_c = ω_j/h of
//!   an elastic mode j with a harmonic h inside that range the speeds n_c·(1 + δ), δ ∈ {0, ±0.3 %, ±1 %, ±3 %},
//!   so that no resonance peak falls between two samples. The last speed defaults to 1.05 × the rated speed, the
//!   top of IACS UR M68's speed range; the first to the smaller of 0.8 × the minimum operating speed and 0.9 ×
//!   the lowest crossing below the last speed (as `torvib forced`), but not below 0.2 × the rated speed
//!   ([`DEFAULT_FLOOR_RATIO`]), where no engine runs.
//! - **The shaft sections**: every element with a section and material ([`crate::model::Element::stress`]).
//! - **The coupling limits** ([`CouplingCheck`]) and **gear hammer** for every gear mesh (with a propeller law).
//!
//! # Damper failure
//!
//! A model with a torsional vibration damper (a linear coupling with `damper = true`: the damper's ring joined to
//! the shaft line by the coupling's spring and damping) gets one more case: normal firing with the damping of
//! every damper removed (a viscous damper that has lost its fluid, or a spring damper without its damping). IACS
//! UR M68 has no clause for it; torvib judges it like a misfire ([`m68::Condition::Misfire`]: barred ranges at any
//! speed, τ ≤ τ_T inside them), a reading the reviewer sees in the case's name.
//!
//! # The verdict
//!
//! FAIL when any of: an M68 assessment fails (normal firing, the worst misfiring cylinder, damper failure); a coupling's
//! vibratory torque or power loss exceeds its permissible value inside the operating speed range; a gear hammer
//! range overlaps the operating speed range. Checks whose limits are not given are reported as not judged.

use crate::assembly::Assembly;
use crate::error::{ComputeError, Error, InputError};
use crate::linear::forced::HarmonicLoad;
use crate::linear::synthesis::{Cycle, fits_cycle};
use crate::linear::tva::{self, Analysis, GearHammer, GearHammerSpec, TorqueMeasure, TvaOptions, VectorSum};
use crate::linear::{ModeOptions, UndampedMode};
use crate::model::{CouplingLimits, ElementKind, Model, rad_s_to_rpm, rpm_to_rad_s};
use crate::rules::m68;
use faer::c64;

/// Relative offsets of the speeds added around each crossing [-].
pub const CROSSING_OFFSETS: [f64; 7] = [-0.03, -0.01, -0.003, 0.0, 0.003, 0.01, 0.03];

/// The lowest first speed by default, as a fraction of the rated speed [-].
pub const DEFAULT_FLOOR_RATIO: f64 = 0.2;

/// The most speeds one analysis takes, base grid and crossings together: the excitation of every speed and
/// condition is held at once (for a 12-cylinder engine with 48 orders about 0.9 GB at this bound) [-].
pub const MAX_SPEEDS: usize = 5_000;

/// What to analyse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TvaSettings {
    /// First speed of the speed node \[rpm\]; `None`: the default (module doc).
    pub from_rpm: Option<f64>,
    /// Last speed \[rpm\]; `None`: 1.05 × the rated speed.
    pub to_rpm: Option<f64>,
    /// Evenly spaced speeds, ends included, before the crossings are added [-].
    pub steps: usize,
    /// The torque measure of the stresses.
    pub measure: TorqueMeasure,
}

impl Default for TvaSettings {
    fn default() -> Self {
        TvaSettings { from_rpm: None, to_rpm: None, steps: 201, measure: TorqueMeasure::HalfRange }
    }
}

/// One flexible coupling against its own limits, normal firing.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingCheck {
    /// Index in [`Model::elements`] of the coupling.
    pub element: usize,
    /// Its name.
    pub name: String,
    /// Its limits from the coupling data.
    pub limits: CouplingLimits,
    /// The vibratory torque judged, the half-range over the engine cycle, per speed [N·m].
    pub torque: Vec<f64>,
    /// The vibratory power it dissipates, per speed \[W\]:
    /// P = Σ_h ½·ω_h·Im K*(ω_h)·|φ_h|², φ_h = T_h/K*(ω_h) the twist phasor of harmonic h, K* = C_Tdyn·(1 + iκ).
    pub power_loss: Vec<f64>,
    /// The largest torque inside the operating speed range and its speed ([N·m], \[rpm\]).
    pub peak_torque: (f64, f64),
    /// The largest power loss inside the operating speed range and its speed (\[W\], \[rpm\]).
    pub peak_power_loss: (f64, f64),
    /// peak torque ≤ T_KW; `None` without `permissible_vibratory_torque` or when no speed analysed lies in the
    /// operating range.
    pub torque_pass: Option<bool>,
    /// peak power loss ≤ P_KV; `None` without `permissible_power_loss` or when no speed analysed lies in the
    /// operating range.
    pub power_pass: Option<bool>,
}

/// The whole calculation.
#[derive(Debug, Clone)]
pub struct TvaResults {
    /// The analysis options (cycle, measure, asynchronous harmonics).
    pub options: TvaOptions,
    /// Speeds of the speed node, ascending [rad/s].
    pub speeds: Vec<f64>,
    /// Speeds of the grid excluded below the free train's singular floor [-].
    pub excluded: usize,
    /// The operating speed range of the speed node [rad/s]; `None` without `[operating]`.
    pub operating: Option<[f64; 2]>,
    /// Cylinders of the `[cylinders]` engine (0 for a lumped engine: no misfire) [-].
    pub cylinders: usize,
    /// The engine's load at each speed before clamping to the gas table [-]; empty without `[cylinders]`.
    pub engine_load: Vec<f64>,
    /// The harmonics at the rated speed (per speed-node revolution), ascending [-].
    pub harmonics: Vec<f64>,
    /// The harmonics that do not repeat over the engine cycle (asynchronous) [-].
    pub asynchronous: Vec<f64>,
    /// Normal firing and the worst misfire.
    pub analysis: Analysis,
    /// The undamped modes at the rated speed (for the phase diagrams).
    pub modes: Vec<UndampedMode>,
    /// The phase diagrams of normal firing, for every elastic mode and harmonic whose crossing lies in the
    /// speed range.
    pub phase: Vec<VectorSum>,
    /// Gear hammer per mesh; empty without gears or without a propeller law.
    pub hammer: Vec<GearHammer>,
    /// Why gear hammer was not checked, when the model has gears but it was not.
    pub hammer_skipped: Option<String>,
    /// The couplings with limits.
    pub couplings: Vec<CouplingCheck>,
    /// The dampers (`damper = true`), by name; empty when the model has none.
    pub dampers: Vec<String>,
    /// Per shaft section, normal firing with every damper's damping removed, assessed like a misfire (module
    /// doc); empty without dampers.
    pub damper_failure: Vec<tva::ShaftStress>,
    /// The overall verdict (module doc).
    pub pass: bool,
}

impl TvaResults {
    /// The gear hammer ranges that overlap the operating speed range, as (gear name, range index).
    pub fn hammer_in_operating_range(&self) -> Vec<(&str, usize)> {
        let Some([lo, hi]) = self.operating.map(|o| o.map(rad_s_to_rpm)) else { return Vec::new() };
        self.hammer
            .iter()
            .flat_map(|g| {
                g.ranges
                    .iter()
                    .enumerate()
                    .filter(move |(_, r)| r.to_rpm >= lo && r.from_rpm <= hi)
                    .map(move |(i, _)| (g.name.as_str(), i))
            })
            .collect()
    }
}

/// A model error on the command's argument.
fn arg(name: &str, message: String) -> Error {
    InputError::argument(name, message).into()
}

/// The engine cycle: the `[cylinders]` engine's, else four-stroke when an `[[excitation]]` at the engine's speed
/// ratio has a half order.
fn engine_cycle(model: &Model) -> Cycle {
    if let Some(c) = &model.cylinders {
        return c.engine.gas().cycle();
    }
    let engine_ratio = model.operating.as_ref().map_or(1.0, |o| model.speed_ratios[o.engine_node]);
    let half = model.excitations.iter().any(|x| {
        (model.speed_ratios[x.node] - engine_ratio).abs() <= 1e-12 * engine_ratio.abs()
            && !fits_cycle(x.order, Cycle::TwoStroke)
    });
    if half { Cycle::FourStroke } else { Cycle::TwoStroke }
}

/// The ratio of the engine's speed to the speed node's [-].
pub fn engine_ratio(model: &Model) -> f64 {
    match (&model.cylinders, &model.operating) {
        (Some(c), _) => model.speed_ratios[c.connection],
        (None, Some(o)) => model.speed_ratios[o.engine_node],
        (None, None) => 1.0,
    }
}

/// The harmonics of `loads`, and those of them that do not repeat over `cycle` (asynchronous); a harmonic of the
/// engine itself that does not fit is refused.
fn split_harmonics(model: &Model, loads: &[HarmonicLoad], cycle: Cycle) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let se = engine_ratio(model);
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    let of_engine = |h: f64| {
        model.cylinders.as_ref().is_some_and(|c| c.engine.gas().orders().iter().any(|k| near(k * se, h)))
            || model
                .excitations
                .iter()
                .any(|x| near(model.speed_ratios[x.node], se) && near(x.order * model.speed_ratios[x.node], h))
    };
    let all: Vec<f64> = loads.iter().map(|l| l.0).collect();
    let mut asynchronous = Vec::new();
    for &h in all.iter().filter(|&&h| !fits_cycle(h, cycle)) {
        if of_engine(h) {
            return Err(InputError::key(
                &model.source,
                "operating.speed_node",
                format!(
                    "the engine's harmonic {h} (per revolution of the speed node) does not repeat over a {cycle} \
                     cycle of the speed node (the engine turns at {se} × its speed): make `operating.speed_node` \
                     the engine's node for the class calculation"
                ),
            )
            .into());
        }
        asynchronous.push(h);
    }
    Ok((all, asynchronous))
}

/// The model's excitation at speed `speed` [rad/s] with cylinder `misfire` misfiring, its error told with the
/// speed.
fn excitation_at(model: &Model, speed: f64, misfire: Option<usize>) -> Result<Vec<HarmonicLoad>, ComputeError> {
    model.order_excitations(speed, misfire).map_err(|e| {
        ComputeError::failed(
            format!("engine excitation at {} rpm", crate::report::num(rad_s_to_rpm(speed), 6)),
            e.to_string(),
        )
    })
}

/// The speed grid [rad/s]: `steps` from `lo` to `hi`, and the crossings of `modes` with `harmonics` refined
/// (module doc); ascending, without duplicates.
fn speed_grid(lo: f64, hi: f64, steps: usize, modes: &[UndampedMode], harmonics: &[f64]) -> Vec<f64> {
    let mut speeds: Vec<f64> = (0..steps).map(|i| lo + (hi - lo) * i as f64 / (steps - 1) as f64).collect();
    for m in modes.iter().filter(|m| !m.rigid && m.omega > 0.0) {
        for &h in harmonics {
            let nc = m.omega / h;
            if nc > lo && nc < hi {
                speeds.extend(CROSSING_OFFSETS.iter().map(|d| nc * (1.0 + d)).filter(|s| *s > lo && *s < hi));
            }
        }
    }
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
    speeds
}

/// Run the calculation on `asm` with `settings`.
///
/// # Errors
/// [`InputError`] for a model without excitation or without a speed range, bad speeds or steps; a
/// [`ComputeError`] when an analysis cannot finish.
pub fn run(asm: &Assembly, settings: &TvaSettings) -> Result<TvaResults, Error> {
    let model = &asm.model;
    if !crate::job::report::has_excitation(model) {
        return Err(InputError::key(
            &model.source,
            "excitation",
            "missing: a torsional vibration calculation needs a [cylinders] engine, [[excitation]] entries or a \
             propeller blade-order excitation",
        )
        .into());
    }
    let operating = model.operating.as_ref().map(|o| [o.min_speed, o.max_speed]);
    let rated = model.operating.as_ref().map(|o| o.rated_speed);
    if settings.steps < 2 || settings.steps > MAX_SPEEDS {
        return Err(arg("--steps", format!("must be 2 … {MAX_SPEEDS}, got {}", settings.steps)));
    }
    let cycle = engine_cycle(model);
    let at_rated = model
        .order_excitations(rated.unwrap_or(1.0), None)
        .map_err(|e| ComputeError::failed("engine excitation", e.to_string()))?;
    let (harmonics, asynchronous) = split_harmonics(model, &at_rated, cycle)?;
    let opts = ModeOptions { speed: rated.unwrap_or(0.0), ..ModeOptions::default() };
    let modes = crate::linear::modes::undamped_modes(asm, crate::linear::modes::default_count(asm), &opts)?;
    // the default range (module doc)
    let top = match (settings.to_rpm, rated) {
        (Some(t), _) => t,
        (None, Some(r)) => rad_s_to_rpm(m68::MAX_SPEED_RATIO * r),
        (None, None) => return Err(arg("--to-rpm", "needed: the model has no [operating] rated speed".into())),
    };
    if !top.is_finite() || top <= 0.0 {
        return Err(arg("--to-rpm", format!("must be a finite speed > 0 rpm, got {top}")));
    }
    let lowest_crossing = modes
        .iter()
        .filter(|m| !m.rigid && m.omega > 0.0)
        .flat_map(|m| harmonics.iter().map(move |h| rad_s_to_rpm(m.omega / h)))
        .filter(|&n| n < top)
        .fold(f64::INFINITY, f64::min);
    let bottom = settings.from_rpm.unwrap_or_else(|| {
        let lo = operating.map_or(0.1 * top, |o| 0.8 * rad_s_to_rpm(o[0]));
        let lo = if lowest_crossing.is_finite() { lo.min(0.9 * lowest_crossing) } else { lo };
        // not below a fifth of the rated speed: no engine runs there
        rated.map_or(lo, |r| lo.max(DEFAULT_FLOOR_RATIO * rad_s_to_rpm(r)))
    });
    if !bottom.is_finite() || bottom < 0.0 || bottom >= top {
        return Err(arg("--from-rpm", format!("must be a finite speed ≥ 0 below {top} rpm, got {bottom}")));
    }
    // M68 gives τ_C only up to 1.05·n_0
    let sections: Vec<(usize, m68::ShaftSection, m68::Limits)> = model
        .elements
        .iter()
        .enumerate()
        .filter_map(|(i, e)| e.stress.as_ref().map(|s| (i, s.section, s.limits)))
        .collect();
    if let Some(r) = rated.filter(|_| !sections.is_empty()) {
        let cap = rad_s_to_rpm(m68::MAX_SPEED_RATIO * r);
        if top > cap * (1.0 + 1e-12) {
            return Err(arg(
                "--to-rpm",
                format!(
                    "{top} rpm is above 1.05 × the rated speed ({} rpm), where IACS UR M68 gives no permissible \
                     stress τ_C",
                    crate::report::num(cap, 6)
                ),
            ));
        }
    }
    let mut speeds = speed_grid(rpm_to_rad_s(bottom), rpm_to_rad_s(top), settings.steps, &modes, &harmonics);
    let floor = asm.singular_frequency_floor();
    let lowest_h = harmonics.iter().copied().fold(f64::INFINITY, f64::min);
    let before = speeds.len();
    speeds.retain(|&s| lowest_h * s >= floor);
    let excluded = before - speeds.len();
    if speeds.is_empty() {
        return Err(arg("--from-rpm", "every speed lies below the free train's singular floor".into()));
    }
    if speeds.len() > MAX_SPEEDS {
        return Err(arg(
            "--steps",
            format!("{} speeds with the crossings added, at most {MAX_SPEEDS} are accepted", speeds.len()),
        ));
    }
    let cylinders = model.cylinders.as_ref().map_or(0, |c| c.throws.len());
    // every speed's excitation, once, so that an error stops the run with its speed and the solves only look up
    let table: Vec<Vec<Vec<HarmonicLoad>>> = std::iter::once(None)
        .chain((0..cylinders).map(Some))
        .map(|m| speeds.iter().map(|&s| excitation_at(model, s, m)).collect::<Result<Vec<_>, _>>())
        .collect::<Result<_, _>>()?;
    let excitation = |speed: f64, misfire: Option<usize>| -> Vec<HarmonicLoad> {
        let c = misfire.map_or(0, |i| i + 1);
        // the analysis asks only for the speeds it was given, which are sorted
        let i =
            speeds.binary_search_by(|s| s.total_cmp(&speed)).expect("tva: excitation asked at a speed not analysed");
        table[c][i].clone()
    };
    let options = TvaOptions { cycle, measure: settings.measure, asynchronous: !asynchronous.is_empty() };
    let tva_err = |e: tva::TvaError| Error::from(ComputeError::failed("torsional vibration analysis", e.to_string()));
    let analysis = tva::analyse(asm, &speeds, &options, &excitation, cylinders, &sections).map_err(tva_err)?;
    // phase diagrams at the crossings inside the range
    let (lo, hi) = (speeds[0], speeds[speeds.len() - 1]);
    // the excitation at every crossing speed ω_j/h, evaluated first so that an error stops the run (the lookup
    // below meets the same speeds, formed by the same division)
    let crossings: Vec<f64> = modes
        .iter()
        .filter(|m| !m.rigid && m.omega > 0.0)
        .flat_map(|m| harmonics.iter().map(move |h| m.omega / h))
        .collect();
    let at_crossings: Vec<Vec<HarmonicLoad>> =
        crossings.iter().map(|&s| excitation_at(model, s, None)).collect::<Result<_, _>>()?;
    // a speed not found gives no loads, which phase_diagrams refuses (TvaError::MissingHarmonic)
    let lookup = |speed: f64| {
        crossings.iter().position(|s| s.to_bits() == speed.to_bits()).map_or(Vec::new(), |i| at_crossings[i].clone())
    };
    let phase: Vec<VectorSum> = tva::phase_diagrams(&modes, &harmonics, &lookup)
        .map_err(tva_err)?
        .into_iter()
        .filter(|v| v.speed >= lo && v.speed <= hi)
        .collect();
    let (dampers, damper_failure) = damper_failure(asm, &speeds, &options, &|s| excitation(s, None), &sections)?;
    let (hammer, hammer_skipped) = gear_hammers(asm, &analysis, &options)?;
    let couplings = coupling_checks(asm, &analysis, operating);
    let engine_load = speeds.iter().filter_map(|&s| model.engine_load(s)).collect();
    let mut r = TvaResults {
        options,
        speeds,
        excluded,
        operating,
        cylinders,
        engine_load,
        harmonics,
        asynchronous,
        analysis,
        modes,
        phase,
        hammer,
        hammer_skipped,
        couplings,
        dampers,
        damper_failure,
        pass: true,
    };
    let m68_pass = r
        .analysis
        .normal
        .stresses
        .iter()
        .chain(&r.analysis.misfire)
        .chain(&r.damper_failure)
        .all(|s| s.assessment.verdict.is_pass());
    let coupling_pass = r.couplings.iter().all(|c| c.torque_pass != Some(false) && c.power_pass != Some(false));
    r.pass = m68_pass && coupling_pass && r.hammer_in_operating_range().is_empty();
    Ok(r)
}

/// The damper-failure case: the names of the dampers and, per shaft section, the stresses of normal firing with
/// every damper's damping removed, assessed like a misfire; nothing without dampers.
fn damper_failure(
    asm: &Assembly,
    speeds: &[f64],
    options: &TvaOptions,
    excitation: &(impl Fn(f64) -> Vec<HarmonicLoad> + Sync),
    sections: &[(usize, m68::ShaftSection, m68::Limits)],
) -> Result<(Vec<String>, Vec<tva::ShaftStress>), Error> {
    let model: &crate::model::Model = &asm.model;
    let dampers: Vec<usize> = (0..model.elements.len()).filter(|&i| model.elements[i].damper).collect();
    if dampers.is_empty() {
        return Ok((Vec::new(), Vec::new()));
    }
    let mut failed: crate::model::Model = model.clone();
    for &i in &dampers {
        // only linear couplings take the key
        if let ElementKind::LinearCoupling { damping, .. } = &mut failed.elements[i].kind {
            *damping = 0.0;
        }
    }
    let fasm = Assembly::new(&failed);
    let fail = |e: String| Error::from(ComputeError::failed("damper failure", e));
    let response = crate::linear::phasor_response(&fasm, speeds, excitation).map_err(|e| fail(e.to_string()))?;
    let elements = tva::synthesise_elements_with(&fasm, &response, options.cycle, options.asynchronous)
        .map_err(|e| fail(e.to_string()))?;
    let stresses = tva::shaft_stresses(&fasm, &elements, speeds, sections, m68::Condition::Misfire, options.measure)
        .map_err(|e| fail(e.to_string()))?;
    Ok((dampers.iter().map(|&i| model.elements[i].name.clone()).collect(), stresses))
}

/// Gear hammer of every mesh, from the propeller law's mean torque; the reason when the model has gears but no
/// propeller law or no rated speed.
fn gear_hammers(
    asm: &Assembly,
    analysis: &Analysis,
    options: &TvaOptions,
) -> Result<(Vec<GearHammer>, Option<String>), Error> {
    let model = &asm.model;
    if model.gears.is_empty() {
        return Ok((Vec::new(), None));
    }
    let (Some(p), Some(o)) = (&model.propeller, &model.operating) else {
        return Ok((Vec::new(), Some("needs a [propeller] and an [operating] rated speed for the mean torque".into())));
    };
    let sp = model.speed_ratios[p.node];
    let q_rated = crate::propeller::law_torque(p.law_coefficient, sp * o.rated_speed).abs();
    if q_rated <= 0.0 {
        return Ok((Vec::new(), Some("the propeller law absorbs no torque at the rated speed".into())));
    }
    let mut out = Vec::new();
    for (g, gear) in model.gears.iter().enumerate() {
        // the power balance: Q·ω_p = T·ω_from
        let sign = if engine_drives_from_side(model, g) { 1.0 } else { -1.0 };
        let spec = GearHammerSpec {
            gear: g,
            rated_mean_torque: sign * q_rated * sp.abs() / model.speed_ratios[gear.from].abs(),
            rated_speed: o.rated_speed,
        };
        let h = tva::gear_hammer_with(asm, &analysis.normal.response, options.cycle, options.asynchronous, &spec)
            .map_err(|e| ComputeError::failed("gear hammer", e.to_string()))?;
        out.push(h);
    }
    Ok((out, None))
}

/// True when the engine lies on the `from` side of gear `g`: reached from its `from` node through the elements
/// and the other gears without crossing `g` (a `[[gear]]` may be written from either side).
fn engine_drives_from_side(model: &Model, g: usize) -> bool {
    let engine = match (&model.cylinders, &model.operating) {
        (Some(c), _) => c.connection,
        (None, Some(o)) => o.engine_node,
        (None, None) => return true,
    };
    let gear = &model.gears[g];
    let mut seen = vec![false; model.nodes.len()];
    let mut stack = vec![gear.from];
    seen[gear.from] = true;
    while let Some(n) = stack.pop() {
        let mut visit = |m: usize| {
            if !seen[m] && m != gear.to {
                seen[m] = true;
                stack.push(m);
            }
        };
        for e in &model.elements {
            match (e.from, e.to) {
                (crate::model::End::Node(a), crate::model::End::Node(b)) if a == n => visit(b),
                (crate::model::End::Node(a), crate::model::End::Node(b)) if b == n => visit(a),
                _ => {}
            }
        }
        for other in model.gears.iter().enumerate().filter(|(h, _)| *h != g).map(|(_, o)| o) {
            if other.from == n {
                visit(other.to);
            } else if other.to == n {
                visit(other.from);
            }
        }
    }
    seen[engine]
}

/// The complex stiffness of coupling element `e` at ω [rad/s] [N·m/rad]; `None` for other elements.
fn coupling_stiffness(model: &Model, e: usize, omega: f64) -> Option<c64> {
    match &model.elements[e].kind {
        ElementKind::CatalogueCoupling(c) => Some(c.catalogue.complex_stiffness(omega)),
        ElementKind::LinearCoupling { stiffness, damping } => Some(c64::new(*stiffness, omega * damping)),
        _ => None,
    }
}

/// The coupling checks of every element with limits (normal firing).
fn coupling_checks(asm: &Assembly, analysis: &Analysis, operating: Option<[f64; 2]>) -> Vec<CouplingCheck> {
    let model = &asm.model;
    let resp = &analysis.normal.response;
    let mut out = Vec::new();
    for (e, el) in model.elements.iter().enumerate() {
        let Some(limits) = el.limits else { continue };
        let Some(t) = analysis.normal.elements.iter().find(|t| t.element == e) else { continue };
        let Some(pos) = resp.position(t.output) else { continue };
        let power_loss: Vec<f64> = resp
            .per_speed
            .iter()
            .zip(&resp.speeds)
            .map(|(s, &speed)| {
                s.harmonics
                    .iter()
                    .zip(&s.phasors)
                    .map(|(&h, p)| {
                        let w = h * speed;
                        coupling_stiffness(model, e, w).map_or(0.0, |k| {
                            let twist = p[pos] / k;
                            0.5 * w * k.im * twist.norm_sqr()
                        })
                    })
                    .sum()
            })
            .collect();
        let inside = |i: usize| operating.is_none_or(|[lo, hi]| resp.speeds[i] >= lo && resp.speeds[i] <= hi);
        let peak = |v: &[f64]| {
            (0..v.len())
                .filter(|&i| inside(i))
                .fold(None, |b: Option<usize>, i| match b {
                    Some(j) if v[j] >= v[i] => Some(j),
                    _ => Some(i),
                })
                .map_or((0.0, 0.0), |i| (v[i], rad_s_to_rpm(resp.speeds[i])))
        };
        let peak_torque = peak(&t.half_range);
        let peak_power_loss = peak(&power_loss);
        // judged only when the analysis reached into the operating range
        let judged = (0..resp.speeds.len()).any(inside);
        out.push(CouplingCheck {
            element: e,
            name: el.name.clone(),
            limits,
            torque: t.half_range.clone(),
            torque_pass: limits.permissible_vibratory_torque.filter(|_| judged).map(|p| peak_torque.0 <= p),
            power_pass: limits.permissible_power_loss.filter(|_| judged).map(|p| peak_power_loss.0 <= p),
            power_loss,
            peak_torque,
            peak_power_loss,
        });
    }
    out
}
