//! Tables, JSON and plots of the coupling model: parameters and derived values, the catalogue, rig sweeps,
//! hysteresis loops, chamber states, studies and the calibration.

use super::plot::{PlotError, PlotResult, Series, Style, line_chart};
use super::table::{Table, num};
use crate::coupling::hydraulic::rig::RigPoint;
use crate::coupling::hydraulic::rig::calibrate::Calibration;
use crate::coupling::hydraulic::rig::studies::{StaticStudy, SweepStudy};
use crate::coupling::hydraulic::{HydraulicCoupling, statics};
use serde_json::{Value, json};

/// The parameter and derived-value table.
pub fn parameters_table(c: &HydraulicCoupling) -> Table {
    let mut t =
        Table::new(format!("{} — parameters and derived values", c.name), &["quantity", "value", "unit", "source"]);
    let mut row = |q: &str, v: f64, u: &str, s: &str| t.row(vec![q.into(), num(v, 6), u.into(), s.into()]);
    row("C_Tstat", c.catalogue.static_stiffness, "N·m/rad", "Table A.1");
    row("omega_0", c.catalogue.characteristic_frequency, "rad/s", "Table A.1");
    row("T_KN", c.catalogue.nominal_torque, "N·m", "Table A.1");
    row("J1, J2", c.catalogue.inner_inertia, "kg·m²", "Table A.1 (J1)");
    row("n_cell", c.cells() as f64, "-", "Table A.2");
    row("r1", c.inner_radius(), "m", "Table A.2");
    row("r2", c.outer_radius(), "m", "Table A.2");
    let hs = if c.spring_height_calibrated { "calibrated to C_Tstat" } else { "eq A.2 / file" };
    row("h (uniform spring)", c.spring_height(), "m", hs);
    for (s, v, u, e) in c.derived_values() {
        row(s, v, u, &format!("eq {e}"));
    }
    row("springs alone (free oil)", statics::free_oil_stiffness(c), "N·m/rad", "closed form");
    if let Some(k) = statics::trapped_oil_stiffness(c) {
        row("springs + trapped oil", k, "N·m/rad", "closed form");
    }
    if let Ok(w) = c.beam().natural_frequency(crate::coupling::hydraulic::beam::Mode::Flexible(1)) {
        row("first free-free spring mode", w, "rad/s", "Euler–Bernoulli");
    }
    row("phi_lim", c.max_twist, "rad", "Table A.2");
    row("C_d", c.discharge_coefficient, "-", "§4.1 / file");
    t
}

/// The `catalogue` JSON points.
pub fn catalogue_json(c: &HydraulicCoupling, omegas: &[f64]) -> Value {
    json!({
        "coupling": c.name,
        "points": omegas.iter().map(|&w| json!({
            "omega_rad_s": w,
            "dynamic_stiffness": c.catalogue.dynamic_stiffness(w),
            "damping_factor": c.catalogue.damping_factor(w),
            "damping_coefficient": c.catalogue.damping_coefficient(w),
        })).collect::<Vec<_>>(),
        "units": {"dynamic_stiffness": "N·m/rad", "damping_factor": "-", "damping_coefficient": "N·m·s/rad"},
    })
}

/// The catalogue table.
pub fn catalogue_table(c: &HydraulicCoupling, omegas: &[f64]) -> Table {
    let mut t = Table::new(
        format!("{} — catalogue (thesis eqs 2.13–2.18, corrected ranges)", c.name),
        &["ω [rad/s]", "ω/ω0 [-]", "C_Tdyn [N·m/rad]", "κ [-]", "b [N·m·s/rad]"],
    );
    for &w in omegas {
        t.row(vec![
            num(w, 5),
            num(w / c.catalogue.characteristic_frequency, 4),
            num(c.catalogue.dynamic_stiffness(w), 6),
            num(c.catalogue.damping_factor(w), 4),
            num(c.catalogue.damping_coefficient(w), 5),
        ]);
    }
    t
}

/// The rig table.
pub fn rig_table(points: &[RigPoint]) -> Table {
    let mut t = Table::new(
        "Virtual test rig: periodic steady state, hysteresis measures (eqs 2.7–2.10)",
        &[
            "ω [rad/s]",
            "K [N·m/rad]",
            "κ [-]",
            "K_cat [N·m/rad]",
            "κ_cat [-]",
            "K_lin [N·m/rad]",
            "κ_lin [-]",
            "W [J]",
            "U [J]",
            "cycles",
            "Δcycle [-]",
            "energy err [-]",
        ],
    );
    for p in points {
        t.row(vec![
            num(p.omega, 5),
            num(p.dynamic_stiffness, 6),
            num(p.damping_factor, 4),
            num(p.catalogue.0, 6),
            num(p.catalogue.1, 4),
            num(p.linearised.0, 6),
            num(p.linearised.1, 4),
            num(p.dissipated_energy, 5),
            num(p.max_potential_energy, 5),
            format!("{}", p.cycles),
            format!("{:.1e}", p.convergence),
            format!("{:.1e}", p.energy.relative_error()),
        ]);
    }
    t
}

/// The amplitude table: K and κ of the rig at each (ω, amplitude), against the linearised model (the limit of
/// zero amplitude) and the catalogue (one value per ω, whatever the amplitude).
pub fn amplitude_table(points: &[RigPoint], nominal_torque: f64) -> Table {
    let mut t = Table::new(
        "Amplitude dependence: the rig at several torque amplitudes (the catalogue knows one curve, the linearised model the limit of zero amplitude)",
        &[
            "ω [rad/s]",
            "amplitude [% T_KN]",
            "twist amplitude [mrad]",
            "K [N·m/rad]",
            "κ [-]",
            "K_lin [N·m/rad]",
            "κ_lin [-]",
            "K_cat [N·m/rad]",
            "κ_cat [-]",
            "limiter",
        ],
    );
    for p in points {
        t.row(vec![
            num(p.omega, 5),
            num(100.0 * p.amplitude / nominal_torque, 4),
            num(0.5 * (p.twist_range[1] - p.twist_range[0]) * 1e3, 4),
            num(p.dynamic_stiffness, 6),
            num(p.damping_factor, 4),
            num(p.linearised.0, 6),
            num(p.linearised.1, 4),
            num(p.catalogue.0, 6),
            num(p.catalogue.1, 4),
            if p.limiter_engaged { "engaged".into() } else { "-".into() },
        ]);
    }
    t
}

/// The amplitude table as JSON: one entry per (ω, amplitude).
pub fn amplitude_json(points: &[RigPoint], nominal_torque: f64) -> Value {
    Value::Array(
        points
            .iter()
            .map(|p| {
                json!({
                    "omega_rad_s": p.omega,
                    "amplitude_fraction": p.amplitude / nominal_torque,
                    "torque_amplitude_nm": p.amplitude,
                    "twist_amplitude_rad": 0.5 * (p.twist_range[1] - p.twist_range[0]),
                    "dynamic_stiffness": p.dynamic_stiffness,
                    "damping_factor": p.damping_factor,
                    "linearised": {"dynamic_stiffness": p.linearised.0, "damping_factor": p.linearised.1},
                    "catalogue": {"dynamic_stiffness": p.catalogue.0, "damping_factor": p.catalogue.1},
                    "limiter_engaged": p.limiter_engaged,
                    "cycles": p.cycles,
                    "cycle_to_cycle_change": p.convergence,
                })
            })
            .collect(),
    )
}

/// Plots of K and κ against the amplitude [% T_KN] (log axis), one line per frequency, with the linearised
/// model's value at each frequency as a dashed level.
pub fn amplitude_plots(points: &[RigPoint], nominal_torque: f64, title: &str) -> Result<(String, String), PlotError> {
    use super::plot::{Series, Style, line_chart};
    let mut omegas: Vec<f64> = points.iter().map(|p| p.omega).collect();
    omegas.dedup();
    let mut ks = Vec::new();
    let mut ds = Vec::new();
    for &w in &omegas {
        let pts: Vec<&RigPoint> = points.iter().filter(|p| p.omega == w).collect();
        let a: Vec<f64> = pts.iter().map(|p| 100.0 * p.amplitude / nominal_torque).collect();
        let label = format!("ω = {} rad/s", num(w, 4));
        let lin = format!("linearised, {} rad/s", num(w, 4));
        let k: Vec<f64> = pts.iter().map(|p| p.dynamic_stiffness / 1e6).collect();
        let d: Vec<f64> = pts.iter().map(|p| p.damping_factor).collect();
        let kl: Vec<f64> = pts.iter().map(|p| p.linearised.0 / 1e6).collect();
        let dl: Vec<f64> = pts.iter().map(|p| p.linearised.1).collect();
        ks.push(Series::new(label.clone(), &a, &k, Style::LineMarkers));
        ds.push(Series::new(label, &a, &d, Style::LineMarkers));
        ks.push(Series::new(lin.clone(), &a, &kl, Style::Dashed));
        ds.push(Series::new(lin, &a, &dl, Style::Dashed));
    }
    let k = line_chart(
        &format!("Dynamic stiffness against amplitude — {title}"),
        "torque amplitude [% T_KN]",
        "K [MN·m/rad]",
        &ks,
        true,
    )?;
    let d = line_chart(
        &format!("Damping factor against amplitude — {title}"),
        "torque amplitude [% T_KN]",
        "κ [-]",
        &ds,
        true,
    )?;
    Ok((k, d))
}

/// One rig point as JSON (the contract fields and more).
pub fn rig_point_json(p: &RigPoint) -> Value {
    json!({
        "omega_rad_s": p.omega,
        "dynamic_stiffness": p.dynamic_stiffness,
        "damping_factor": p.damping_factor,
        "dissipated_energy_j": p.dissipated_energy,
        "max_potential_energy_j": p.max_potential_energy,
        "cycles": p.cycles,
        "cycle_to_cycle_change": p.convergence,
        "torque_amplitude_nm": p.amplitude,
        "twist_range_rad": p.twist_range,
        "limiter_engaged": p.limiter_engaged,
        "energy_balance": {
            "work_in_j": p.energy.work_in, "slit_j": p.energy.slit, "modal_j": p.energy.modal,
            "limiter_j": p.energy.limiter, "relative_error": p.energy.relative_error(),
        },
        "catalogue": {"dynamic_stiffness": p.catalogue.0, "damping_factor": p.catalogue.1},
        "linearised": {"dynamic_stiffness": p.linearised.0, "damping_factor": p.linearised.1},
        "solver": {
            "steps": p.stats.n_steps, "rejected": p.stats.n_rejected, "rhs_evaluations": p.stats.n_rhs,
            "jacobians": p.stats.n_jacobian, "factorisations": p.stats.n_lu_real + p.stats.n_lu_complex,
        },
    })
}

/// The `rig` JSON document.
pub fn rig_json(c: &HydraulicCoupling, points: &[RigPoint], steady_tolerance: f64) -> Value {
    json!({
        "coupling": c.name,
        "cells": c.cells(),
        "spring_height_m": c.spring_height(),
        "discharge_coefficient": c.discharge_coefficient,
        "orifice_area_m2": c.orifice_area,
        "air_fraction": c.oil.air_fraction,
        "static_stiffness": statics::free_oil_stiffness(c),
        "trapped_oil_stiffness": statics::trapped_oil_stiffness(c),
        "steady_tolerance": steady_tolerance,
        "points": points.iter().map(rig_point_json).collect::<Vec<_>>(),
    })
}

/// Dynamic stiffness and damping factor against frequency, model vs catalogue vs linearised (figs 4.8, 4.9).
pub fn rig_plots(points: &[RigPoint], title: &str) -> Result<(String, String), PlotError> {
    let w: Vec<f64> = points.iter().map(|p| p.omega).collect();
    let k = line_chart(
        &format!("Dynamic stiffness — {title}"),
        "ω [rad/s]",
        "K [MN·m/rad]",
        &[
            Series::new(
                "rig (hysteresis loop)",
                &w,
                &points.iter().map(|p| p.dynamic_stiffness / 1e6).collect::<Vec<_>>(),
                Style::LineMarkers,
            ),
            Series::new(
                "catalogue C_Tdyn",
                &w,
                &points.iter().map(|p| p.catalogue.0 / 1e6).collect::<Vec<_>>(),
                Style::Dashed,
            ),
            Series::new(
                "linearised Re k*",
                &w,
                &points.iter().map(|p| p.linearised.0 / 1e6).collect::<Vec<_>>(),
                Style::Line,
            ),
        ],
        false,
    )?;
    let d = line_chart(
        &format!("Damping factor — {title}"),
        "ω [rad/s]",
        "κ [-]",
        &[
            Series::new(
                "rig (ψ/2π)",
                &w,
                &points.iter().map(|p| p.damping_factor).collect::<Vec<_>>(),
                Style::LineMarkers,
            ),
            Series::new("catalogue κ", &w, &points.iter().map(|p| p.catalogue.1).collect::<Vec<_>>(), Style::Dashed),
            Series::new(
                "linearised Im k*/Re k*",
                &w,
                &points.iter().map(|p| p.linearised.1).collect::<Vec<_>>(),
                Style::Line,
            ),
        ],
        false,
    )?;
    Ok((k, d))
}

/// Hysteresis loops (torque against twist) of several points (figs 4.6, 4.7).
pub fn loops_plot(points: &[RigPoint], title: &str) -> PlotResult {
    let series: Vec<Series> = points
        .iter()
        .map(|p| {
            let mut pts: Vec<(f64, f64)> = p.samples.iter().map(|s| (s.twist * 1e3, s.torque / 1e3)).collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            Series { label: format!("ω = {} rad/s", num(p.omega, 4)), points: pts, style: Style::Line }
        })
        .collect();
    line_chart(&format!("Hysteresis loops — {title}"), "twist φ [mrad]", "torque T [kN·m]", &series, false)
}

/// Slit flow, pressure difference and chamber volumes over one cycle (figs 4.11–4.14).
pub fn chamber_plots(points: &[RigPoint], title: &str) -> Result<Vec<String>, PlotError> {
    let phase = |p: &RigPoint| -> Vec<f64> {
        p.samples.iter().map(|s| s.t * p.omega / (2.0 * std::f64::consts::PI) * 360.0).collect()
    };
    let mk =
        |ylabel: &str, name: &str, f: &dyn Fn(&crate::coupling::hydraulic::rig::LoopSample) -> f64| -> PlotResult {
            let series: Vec<Series> = points
                .iter()
                .map(|p| {
                    Series::new(
                        format!("ω = {} rad/s", num(p.omega, 4)),
                        &phase(p),
                        &p.samples.iter().map(f).collect::<Vec<_>>(),
                        Style::Line,
                    )
                })
                .collect();
            line_chart(&format!("{name} — {title}"), "phase of the cycle [deg]", ylabel, &series, false)
        };
    Ok(vec![
        mk("slit flow A→B [L/s]", "Slit flow", &|s| s.chamber.flow * 1e3)?,
        mk("p_A − p_B [bar]", "Pressure difference", &|s| s.chamber.pressure_difference / 1e5)?,
        mk("V_A [cm³]", "Volume of chamber A", &|s| s.chamber.volume[0] * 1e6)?,
        mk("V_B [cm³]", "Volume of chamber B", &|s| s.chamber.volume[1] * 1e6)?,
    ])
}

/// Static-stiffness study table and plot.
pub fn static_study_outputs(s: &StaticStudy, title: &str) -> Result<(Table, String), PlotError> {
    let mut t = Table::new(
        format!("Static stiffness against {}", s.parameter),
        &[&s.parameter, "free oil [N·m/rad]", "trapped oil [N·m/rad]"],
    );
    for i in 0..s.values.len() {
        t.row(vec![num(s.values[i], 5), num(s.free_oil[i], 6), num(s.trapped_oil[i], 6)]);
    }
    let svg = line_chart(
        &format!("Static stiffness — {title}"),
        &s.parameter,
        "stiffness [MN·m/rad]",
        &[
            Series::new(
                "springs alone (free oil)",
                &s.values,
                &s.free_oil.iter().map(|v| v / 1e6).collect::<Vec<_>>(),
                Style::LineMarkers,
            ),
            Series::new(
                "springs + trapped oil",
                &s.values,
                &s.trapped_oil.iter().map(|v| v / 1e6).collect::<Vec<_>>(),
                Style::Line,
            ),
        ],
        false,
    )?;
    Ok((t, svg))
}

/// Legend text of one value of a study parameter named "name symbol [unit]": "symbol = value unit"
/// ("β = 1.57e9 Pa", "C_d = 0.6"); the first word when the name has no symbol.
fn parameter_value(parameter: &str, v: f64) -> String {
    let (name, unit) = match parameter.split_once('[') {
        Some((n, u)) => (n.trim(), u.trim_end_matches(']').trim()),
        None => (parameter.trim(), ""),
    };
    let words: Vec<&str> = name.split_whitespace().collect();
    let symbol = if words.len() > 1 { words[words.len() - 1] } else { words.first().copied().unwrap_or("") };
    let unit = if unit.is_empty() || unit == "-" { String::new() } else { format!(" {unit}") };
    format!("{symbol} = {}{unit}", num(v, 3))
}

/// Sweep-study table (K, κ per value and frequency) and plots.
pub fn sweep_study_outputs(s: &SweepStudy, title: &str) -> Result<(Table, Vec<String>), PlotError> {
    let mut t = Table::new(
        format!("Rig sweep against {}", s.parameter),
        &[&s.parameter, "ω [rad/s]", "K [N·m/rad]", "κ [-]", "W [J]", "U [J]"],
    );
    for (v, pts) in &s.runs {
        for p in pts {
            t.row(vec![
                num(*v, 4),
                num(p.omega, 5),
                num(p.dynamic_stiffness, 6),
                num(p.damping_factor, 4),
                num(p.dissipated_energy, 5),
                num(p.max_potential_energy, 5),
            ]);
        }
    }
    let series = |f: &dyn Fn(&RigPoint) -> f64| -> Vec<Series> {
        s.runs
            .iter()
            .map(|(v, pts)| {
                Series::new(
                    parameter_value(&s.parameter, *v),
                    &pts.iter().map(|p| p.omega).collect::<Vec<_>>(),
                    &pts.iter().map(f).collect::<Vec<_>>(),
                    Style::LineMarkers,
                )
            })
            .collect()
    };
    let mut ks = series(&|p| p.dynamic_stiffness / 1e6);
    if let Some((_, pts)) = s.runs.first() {
        ks.push(Series::new(
            "catalogue",
            &pts.iter().map(|p| p.omega).collect::<Vec<_>>(),
            &pts.iter().map(|p| p.catalogue.0 / 1e6).collect::<Vec<_>>(),
            Style::Dashed,
        ));
    }
    let mut ds = series(&|p| p.damping_factor);
    if let Some((_, pts)) = s.runs.first() {
        ds.push(Series::new(
            "catalogue",
            &pts.iter().map(|p| p.omega).collect::<Vec<_>>(),
            &pts.iter().map(|p| p.catalogue.1).collect::<Vec<_>>(),
            Style::Dashed,
        ));
    }
    let svgs = vec![
        line_chart(
            &format!("Dynamic stiffness against {} — {title}", s.parameter),
            "ω [rad/s]",
            "K [MN·m/rad]",
            &ks,
            false,
        )?,
        line_chart(&format!("Damping factor against {} — {title}", s.parameter), "ω [rad/s]", "κ [-]", &ds, false)?,
        line_chart(
            &format!("Dissipated energy against {} — {title}", s.parameter),
            "ω [rad/s]",
            "W [J]",
            &series(&|p| p.dissipated_energy),
            false,
        )?,
    ];
    Ok((t, svgs))
}

/// The calibration's text: fitted values, the fit at every frequency, the sensitivities and correlations, and
/// which combinations the catalogue does not pin down.
pub fn calibration_text(c: &Calibration) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let verdict = if c.meets_target() { "MEETS" } else { "MISSES" };
    let _ = writeln!(
        s,
        "Calibration of {} to the catalogue: {verdict} the target (|ΔK|/C_Tdyn ≤ {} %, |Δκ| ≤ {}) — worst {:.2} % and {:.4}",
        c.coupling.name,
        num(100.0 * c.tolerances[0], 3),
        num(c.tolerances[1], 3),
        100.0 * c.worst_stiffness_error(),
        c.worst_damping_error()
    );
    let _ = writeln!(
        s,
        "Optimiser: Levenberg–Marquardt, {} ({}); {} residual evaluations, {} Jacobians, {} rig runs; cost Σr² = {:.4e}",
        if c.termination.converged { "converged" } else { "NOT CONVERGED" },
        c.termination.reason,
        c.evaluations,
        c.jacobians,
        c.rig_runs,
        c.cost
    );
    let _ = writeln!(
        s,
        "Static stiffness of the fitted springs (free oil): {} N·m/rad against the catalogue's C_Tstat {} N·m/rad ({:+.2} %)\n",
        num(c.static_stiffness(), 6),
        num(c.coupling.catalogue.static_stiffness, 6),
        100.0 * (c.static_stiffness() / c.coupling.catalogue.static_stiffness - 1.0)
    );
    let mut p =
        Table::new("Fitted parameters", &["parameter", "key", "start", "fitted", "lower", "upper", "unit", "note"]);
    for f in &c.parameters {
        p.row(vec![
            f.bounds.parameter.symbol().into(),
            f.bounds.parameter.key().into(),
            num(f.start, 5),
            num(f.value, 6),
            num(f.bounds.lower, 4),
            num(f.bounds.upper, 4),
            f.bounds.parameter.unit().into(),
            if f.at_bound { "AT A BOUND".into() } else { String::new() },
        ]);
    }
    let _ = writeln!(s, "{}", p.render());
    let _ = writeln!(s, "{}", calibration_table(c).render());
    let names: Vec<String> = c
        .parameters
        .iter()
        .map(|f| format!("δ{}/{}", f.bounds.parameter.symbol(), f.bounds.parameter.symbol()))
        .collect();
    let mut head = vec!["σ [-]".to_string()];
    head.extend(names.iter().cloned());
    let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut t = Table::new(
        "Sensitivities: singular values σ of the Jacobian of the normalised residuals with respect to relative parameter changes, and their combinations",
        &head_ref,
    );
    for k in &c.sensitivities {
        let mut row = vec![num(k.singular_value, 4)];
        row.extend(k.direction.iter().map(|v| format!("{v:+.3}")));
        t.row(row);
    }
    let _ = writeln!(s, "{}", t.render());
    let _ = writeln!(s, "{}", undetermined_text(c));
    let mut head = vec!["correlation".to_string()];
    head.extend(c.parameters.iter().map(|f| f.bounds.parameter.symbol().to_string()));
    let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut r = Table::new("Parameter correlations (from (JᵀJ)⁻¹)", &head_ref);
    for (f, row) in c.parameters.iter().zip(&c.correlations) {
        let mut cells = vec![f.bounds.parameter.symbol().to_string()];
        cells.extend(row.iter().map(|v| if v.is_finite() { format!("{v:+.3}") } else { "-".into() }));
        r.row(cells);
    }
    let _ = write!(s, "{}", r.render());
    s
}

/// The combinations the catalogue does not pin down, in words: every singular value below 1 % of the largest
/// (a change along it of 100 % moves the normalised residuals by less than 0.01 of the best-determined one).
pub fn undetermined_text(c: &Calibration) -> String {
    let Some(top) = c.sensitivities.first().map(|k| k.singular_value) else { return String::new() };
    let weak: Vec<String> = c
        .sensitivities
        .iter()
        .filter(|k| k.singular_value < 1e-2 * top)
        .map(|k| {
            let terms: Vec<String> = c
                .parameters
                .iter()
                .zip(&k.direction)
                .filter(|(_, v)| v.abs() >= 0.1)
                .map(|(f, v)| format!("{v:+.2}·δ{0}/{0}", f.bounds.parameter.symbol()))
                .collect();
            format!("{} (σ = {:.2e}, {:.1e} of the largest)", terms.join(" "), k.singular_value, k.singular_value / top)
        })
        .collect();
    if weak.is_empty() {
        format!(
            "Every combination of the fitted parameters is determined by the catalogue curves (smallest σ = {:.2e}, {:.1e} of the largest).",
            c.sensitivities.last().map_or(0.0, |k| k.singular_value),
            c.sensitivities.last().map_or(0.0, |k| k.singular_value) / top
        )
    } else {
        format!(
            "Not pinned down by the catalogue (the curves hardly change along these combinations): {}.",
            weak.join("; ")
        )
    }
}

/// Calibration table: the fit at every frequency.
pub fn calibration_table(c: &Calibration) -> Table {
    let mut t = Table::new(
        "The fit at every frequency (rig at the catalogue amplitude against the catalogue)",
        &["ω [rad/s]", "ω/ω0 [-]", "K [N·m/rad]", "C_Tdyn [N·m/rad]", "ΔK/C_Tdyn [%]", "κ [-]", "κ_cat [-]", "Δκ [-]"],
    );
    let w0 = c.coupling.catalogue.characteristic_frequency;
    for p in &c.points {
        t.row(vec![
            num(p.omega, 5),
            num(p.omega / w0, 3),
            num(p.dynamic_stiffness, 6),
            num(p.target_stiffness, 6),
            format!("{:+.2}", 100.0 * p.stiffness_error()),
            num(p.damping_factor, 4),
            num(p.target_damping, 4),
            format!("{:+.4}", p.damping_error()),
        ]);
    }
    t
}

/// Calibration JSON.
pub fn calibration_json(c: &Calibration) -> Value {
    json!({
        "coupling": c.coupling.name,
        "meets_target": c.meets_target(),
        "tolerances": {"stiffness_relative": c.tolerances[0], "damping_factor": c.tolerances[1]},
        "worst_stiffness_error": c.worst_stiffness_error(),
        "worst_damping_error": c.worst_damping_error(),
        "converged": c.termination.converged,
        "termination": c.termination.reason,
        "cost": c.cost,
        "evaluations": c.evaluations,
        "jacobians": c.jacobians,
        "rig_runs": c.rig_runs,
        "static_stiffness": c.static_stiffness(),
        "parameters": c.parameters.iter().map(|f| json!({
            "name": f.bounds.parameter.name(),
            "key": f.bounds.parameter.key(),
            "symbol": f.bounds.parameter.symbol(),
            "unit": f.bounds.parameter.unit(),
            "start": f.start,
            "value": f.value,
            "lower": f.bounds.lower,
            "upper": f.bounds.upper,
            "at_bound": f.at_bound,
        })).collect::<Vec<_>>(),
        "points": c.points.iter().map(|p| json!({
            "omega_rad_s": p.omega,
            "dynamic_stiffness": p.dynamic_stiffness,
            "catalogue_dynamic_stiffness": p.target_stiffness,
            "stiffness_error": p.stiffness_error(),
            "damping_factor": p.damping_factor,
            "catalogue_damping_factor": p.target_damping,
            "damping_error": p.damping_error(),
        })).collect::<Vec<_>>(),
        "sensitivities": c.sensitivities.iter().map(|k| json!({
            "singular_value": k.singular_value,
            "direction": k.direction,
        })).collect::<Vec<_>>(),
        "correlations": c.correlations.iter().map(|r| r.iter().map(|v| if v.is_finite() { json!(v) } else { Value::Null }).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "undetermined": undetermined_text(c),
        "rig": c.rig_points.iter().map(rig_point_json).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn report_study_legend_names_symbol_and_unit() {
        assert_eq!(super::parameter_value("bulk modulus β [Pa]", 1.57e9), "β = 1.57e9 Pa");
        assert_eq!(super::parameter_value("discharge coefficient C_d [-]", 0.6), "C_d = 0.600");
        assert_eq!(super::parameter_value("x", 2.0), "x = 2.00");
    }
}
