//! The sections of `torvib report` beyond the linear core: the coupling (catalogue, linearised model, rig,
//! hysteresis loops), the ice cases 1–4 of the model's class, and the solver statistics.

use super::coupling as rc;
use super::html::Section;
use super::transient as rt;
use super::{Table, num};
use crate::coupling::hydraulic::rig::{self, RigOptions};
use crate::error::{ComputeError, Error};
use crate::model::Model;
use crate::transient::linearised::{LinearComparison, run_comparison};
use crate::transient::{COUPLING_REF_DAMPING_FREQUENCY, CouplingChoice, TransientOptions, TransientResult};
use rayon::prelude::*;
use serde_json::{Value, json};

fn out_err(e: String) -> Error {
    ComputeError::failed("report", e).into()
}

/// The coupling's rig runs that do not depend on the ice: the frequency sweep and the amplitude table at the
/// default amplitudes (run beside the ice cases).
pub struct CouplingRuns {
    /// The rig at 10 frequencies from 0.05·ω0 to 2·ω0 at 10 % T_KN.
    pub sweep: Vec<rig::RigPoint>,
    /// The rig at 0.1, 0.5, 1.0·ω0 and the default amplitudes.
    pub amplitudes: Vec<rig::RigPoint>,
}

/// The coupling's rig runs; `None` without a physical coupling.
pub fn coupling_runs(model: &Model) -> Result<Option<CouplingRuns>, Error> {
    let Some((_, c)) = model.physical_coupling() else { return Ok(None) };
    let opts = RigOptions::default();
    let omegas = rig::studies::catalogue_frequencies(c, 10);
    let (sweep, amplitudes) = rayon::join(
        || rig::sweep(c, &omegas, &opts),
        || {
            let w = rig::amplitude::default_frequencies(c);
            rig::amplitude::amplitude_sweep(c, &w, &rig::amplitude::DEFAULT_AMPLITUDES, &opts)
        },
    );
    Ok(Some(CouplingRuns { sweep: sweep?, amplitudes: amplitudes? }))
}

/// The coupling section: the catalogue's C_Tdyn and κ, the linearised physical model and the time-domain rig
/// at 10 frequencies from 0.05·ω0 to 2·ω0, with hysteresis loops, and the rig's K and κ against the torque
/// amplitude (1, 10, 30 and 100 % T_KN, and `ice_amplitude` — the largest vibratory torque amplitude of the
/// coupling in the ice cases, as a fraction of T_KN — when given) at 0.1, 0.5 and 1.0·ω0. `None` when the model
/// has no physical coupling.
pub fn coupling_section(
    model: &Model,
    runs: Option<CouplingRuns>,
    ice_amplitude: Option<f64>,
) -> Result<Option<(Section, Value)>, Error> {
    let (Some((i, c)), Some(runs)) = (model.physical_coupling(), runs) else { return Ok(None) };
    let opts = RigOptions::default();
    let pts = runs.sweep;
    let (k_svg, d_svg) = rc::rig_plots(&pts, &c.name).map_err(out_err)?;
    let loops = rc::loops_plot(&pts, &c.name).map_err(out_err)?;
    let mut amps = rig::amplitude::DEFAULT_AMPLITUDES.to_vec();
    let mut amp_pts = runs.amplitudes;
    if let Some(a) = ice_amplitude.filter(|a| a.is_finite() && *a > 0.0 && *a <= 3.0) {
        let w = rig::amplitude::default_frequencies(c);
        let extra = rig::amplitude::amplitude_sweep(c, &w, &[a], &opts)?;
        amps.push(a);
        amps.sort_by(f64::total_cmp);
        amp_pts.extend(extra);
        // by frequency, then amplitude, as the table and the plots read them
        amp_pts.sort_by(|x, y| x.omega.total_cmp(&y.omega).then(x.amplitude.total_cmp(&y.amplitude)));
    }
    let tn = c.catalogue.nominal_torque;
    let (ak_svg, ad_svg) = rc::amplitude_plots(&amp_pts, tn, &c.name).map_err(out_err)?;
    let section = Section {
        title: format!("Coupling `{}`: dynamic stiffness and damping", model.elements[i].name),
        text: vec![
            format!(
                "{} with {} cells (h = {} mm, C_d·A = {} mm², apparent C_d = {}, air fraction {}): springs alone {} MN·m/rad, with trapped oil {} MN·m/rad.",
                c.name,
                c.cells,
                num(c.spring_height * 1e3, 5),
                num(c.orifice_area * 1e6, 4),
                num(c.discharge_coefficient, 3),
                num(c.oil.air_fraction, 3),
                num(crate::coupling::hydraulic::statics::free_oil_stiffness(c) / 1e6, 5),
                crate::coupling::hydraulic::statics::trapped_oil_stiffness(c).map_or("-".into(), |k| num(k / 1e6, 5))
            ),
            format!(
                "Rig: sinusoidal torque of {} % of T_KN about zero, each point integrated to a periodic steady state \
                 (cycle-to-cycle change below {:.0e}); stiffness and κ from the loop's energies. Catalogue: thesis \
                 eqs 2.13–2.18 with the corrected ranges. Linearised: the model's small-amplitude complex stiffness.",
                num(opts.amplitude_fraction * 100.0, 3),
                opts.steady_tolerance
            ),
            amplitude_sentence(&amp_pts, &amps, tn, ice_amplitude),
        ],
        svgs: vec![k_svg, d_svg, loops, ak_svg, ad_svg],
        tables: vec![rc::rig_table(&pts).render(), rc::amplitude_table(&amp_pts, tn).render()],
    };
    let mut doc = rc::rig_json(c, &pts, opts.steady_tolerance);
    doc["amplitude_points"] = rc::amplitude_json(&amp_pts, tn);
    doc["ice_amplitude_fraction"] = ice_amplitude.map_or(Value::Null, |a| serde_json::json!(a));
    Ok(Some((section, doc)))
}

/// The amplitude paragraph, from the run's own numbers: how K and κ move between the smallest and the largest
/// amplitude at each frequency.
fn amplitude_sentence(pts: &[rig::RigPoint], amps: &[f64], tn: f64, ice: Option<f64>) -> String {
    let changes: Vec<String> = pts
        .chunks(amps.len())
        .filter_map(|ch| {
            let (a, b) = (ch.first()?, ch.last()?);
            Some(format!(
                "at {} rad/s K goes from {} to {} MN·m/rad and κ from {} to {}",
                num(a.omega, 4),
                num(a.dynamic_stiffness / 1e6, 4),
                num(b.dynamic_stiffness / 1e6, 4),
                num(a.damping_factor, 3),
                num(b.damping_factor, 3)
            ))
        })
        .collect();
    format!(
        "Amplitude dependence — what the physical model knows and the catalogue does not: the same rig at {} % of \
         T_KN{}. From {} % to {} % T_KN {}. Two effects make it: the entrained air's gas spring is stiffer in \
         compression than in expansion, and the slit's orifice loss grows with the flow. As the amplitude goes to zero \
         every point tends to the linearised model. The rig's torque swings about zero: the mean torque of a running \
         drive train is not applied.",
        amps.iter().map(|a| num(100.0 * a, 3)).collect::<Vec<_>>().join(", "),
        ice.map_or(String::new(), |a| format!(
            " ({} % is the largest vibratory torque amplitude of the coupling in the ice cases below, half its \
             peak-to-peak)",
            num(100.0 * a, 3)
        )),
        num(100.0 * pts.first().map_or(0.0, |p| p.amplitude / tn), 3),
        num(100.0 * pts.last().map_or(0.0, |p| p.amplitude / tn), 3),
        changes.join("; ")
    )
}

/// The largest vibratory torque amplitude of the physical coupling during the ice windows of `cases` — half the
/// peak-to-peak of its propeller-side torque — as a fraction of the coupling's T_KN (the drive train's coupling,
/// all its cells) [-].
pub fn ice_coupling_amplitude(model: &Model, cases: &[IceCaseResult]) -> Option<f64> {
    let (i, c) = model.physical_coupling()?;
    let name = format!("{} T2 (propeller side)", model.elements[i].name);
    cases
        .iter()
        .filter_map(|k| {
            let [a, b] = k.run.ice_window?;
            let (hi, lo) = k.run.channel_range(&name, a, b)?;
            (hi > lo).then(|| 0.5 * (hi - lo) / c.catalogue.nominal_torque)
        })
        .reduce(f64::max)
}

/// One ice case: the nonlinear run, its linearisation, and the run with the classic linear coupling.
pub struct IceCaseResult {
    /// Case number (1–4).
    pub case: u32,
    /// The load.
    pub load: crate::ice::IceLoad,
    /// Nonlinear run.
    pub run: TransientResult,
    /// Linear versus nonlinear.
    pub comparison: LinearComparison,
    /// The same case with the classic linear coupling (C_Tstat, damping at [`COUPLING_REF_DAMPING_FREQUENCY`]);
    /// `None` when the model has no physical coupling (the two runs would be the same).
    pub classic: Option<TransientResult>,
}

/// Run ice cases 1–4 of the model's `[ice]` class in parallel. `None` without an `[ice]` or an `[engine]`
/// section.
pub fn ice_cases(model: &Model) -> Result<Option<Vec<IceCaseResult>>, Error> {
    let Some(params) = model.ice_params.clone() else { return Ok(None) };
    if model.engine.is_none() {
        return Ok(None);
    }
    let out: Result<Vec<IceCaseResult>, Error> = (1..=4u32)
        .into_par_iter()
        .map(|case| {
            let mut p = params.clone();
            p.case = case;
            let load = model.ice_load(&p)?;
            let opts = TransientOptions { ice: Some(load), ..TransientOptions::default() };
            let (run, comparison) = run_comparison(model, &opts)?;
            let classic = if model.physical_couplings().is_empty() {
                None
            } else {
                let coupling = CouplingChoice::Linear { reference_frequency: COUPLING_REF_DAMPING_FREQUENCY };
                Some(crate::transient::run(model, &TransientOptions { coupling, ..opts })?)
            };
            Ok(IceCaseResult { case, load, run, comparison, classic })
        })
        .collect();
    out.map(Some)
}

/// Why the classic coupling answers as it does, from the two runs' own figures: the coupling's twist swing through
/// the ice in each run (the same torque swing over a larger twist is a softer coupling).
fn classic_mechanism(model: &Model, physical: &TransientResult, classic: &TransientResult) -> String {
    let Some((i, _)) = model.physical_coupling() else { return String::new() };
    let name = format!("{} twist", model.elements[i].name);
    let swing = |r: &TransientResult| {
        let [a, b] = r.ice_window?;
        r.channel_range(&name, a, b).map(|(hi, lo)| hi - lo)
    };
    match (swing(physical), swing(classic)) {
        (Some(p), Some(c)) if p > 0.0 && c > 0.0 => format!(
            " Through the ice the physical coupling twists {} mrad peak to peak and the classic one {} mrad ({:+.1} %): \
             the classic coupling (C_Tstat and one viscous damping) is the {} of the two, and the shaft line's torques \
             follow the difference only as far as the coupling's share of the train's flexibility.",
            num(p * 1e3, 4),
            num(c * 1e3, 4),
            100.0 * (c / p - 1.0),
            if c > p { "softer" } else { "stiffer" }
        ),
        _ => String::new(),
    }
}

/// Sections for the ice cases, their JSON, and the solver statistics table.
pub fn ice_sections(model: &Model, cases: &[IceCaseResult]) -> Result<(Vec<Section>, Value, Table), Error> {
    let mut sections = Vec::new();
    let mut docs = Vec::new();
    let mut stats = Table::new(
        "Solver statistics (Radau IIA, order 5) and energy balance of the ice runs",
        &["run", "steps", "rejected", "RHS evaluations", "Jacobians", "LU (real + complex)", "energy balance error"],
    );
    for c in cases {
        let r = &c.run;
        let simplified = rt::simplified_estimate(model, &c.load, Some(r));
        let mut text = vec![rt::summary_text(r, &c.load)];
        text.extend(c.comparison.explanation.iter().cloned());
        if let Some(s) = &simplified {
            text.extend(s.text.iter().cloned());
        }
        let mut svgs = rt::run_up_and_ice_svgs(r).map_err(out_err)?;
        svgs.extend(rt::motion_svgs(model, r).map_err(out_err)?);
        svgs.extend(rt::comparison_svgs(r, &c.comparison).map_err(out_err)?.into_iter().take(2));
        let mut tables = vec![rt::peak_table(r).render(), rt::comparison_table(&c.comparison).render()];
        let mut doc = rt::ice_json(model, r, &c.load, Some(&c.comparison), simplified.as_ref());
        if let Some(k) = &c.classic {
            let change = rt::largest_q_r_change(r, k)
                .map_or("-".into(), |(name, d)| format!("by at most {} % (in `{name}`)", num(d * 100.0, 3)));
            text.push(format!(
                "Physical versus classic coupling: the same case with the coupling as C_Tstat and the catalogue's \
                 viscous damping κ·C_Tdyn/ω at {COUPLING_REF_DAMPING_FREQUENCY} rad/s (the thesis's coupling-ref) \
                 changes the response torques Q_r {change}.{}",
                classic_mechanism(model, r, k)
            ));
            tables.push(rt::classic_table(r, k).render());
            svgs.push(rt::classic_svg(r, k).map_err(out_err)?);
            doc["classic_linear_coupling"] = rt::ice_json(model, k, &c.load, None, None);
        }
        sections.push(Section { title: format!("Ice class {}, case {}", c.load.class, c.case), text, svgs, tables });
        docs.push(doc);
        for run in std::iter::once(r).chain(&c.classic) {
            let s = &run.stats;
            stats.row(vec![
                format!("ice case {} ({})", c.case, run.coupling),
                s.n_steps.to_string(),
                s.n_rejected.to_string(),
                s.n_rhs.to_string(),
                s.n_jacobian.to_string(),
                format!("{} + {}", s.n_lu_real, s.n_lu_complex),
                format!("{:.1e}", run.energy.relative_error()),
            ]);
        }
    }
    Ok((sections, json!(docs), stats))
}
