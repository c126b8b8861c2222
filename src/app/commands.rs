//! The commands behind the CLI.

use super::limits as lim;
use super::output::Staged;
use super::{CalibrateArgs, Cli, Command, ConditionArg, CouplingArg, IceArgs, IceSweepArgs, OutputArgs, RigArgs};
use crate::assembly::Assembly;
use crate::coupling::hydraulic::rig::{self, RigOptions};
use crate::coupling::hydraulic::{self, HydraulicCoupling};
use crate::error::{Error, InputError};
use crate::job;
use crate::linear::{self, ModeOptions, OrderLine};
use crate::model::{Model, rad_s_to_rpm, reference_model, rpm_to_rad_s};
use crate::report::coupling as rc;
use crate::report::full::band;
use crate::report::transient as rt;
use crate::report::{Table, linear as rl, num, plot};
use crate::transient::TransientOptions;
use serde_json::json;
use std::path::{Path, PathBuf};

mod tva;

/// What a command prints and its exit status.
#[derive(Debug)]
pub struct Outcome {
    /// Text for stdout (tables); empty when the command has already streamed its JSON document to stdout.
    pub stdout: String,
    /// The failure of streaming the JSON document to stdout, if it failed (e.g. a closed pipe).
    pub write_error: Option<std::io::Error>,
    /// Exit status (0 success, 1 a failed check).
    pub exit: i32,
    /// What the computation reached when it decided a check (e.g. `verdict PASS`), told with a failed write of
    /// stdout so that it is not mistaken for a failed check.
    pub done: Option<String>,
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<Outcome, Error> {
    // outputs are checked before any work, against the inputs (which are never overwritten)
    let (inputs, outputs) = cli.command.paths();
    inputs.iter().for_each(|p| super::output::protect(p));
    for (option, path, kind) in outputs {
        super::output::check(option, path, kind)?;
    }
    match cli.command {
        Command::Modes { model, speed_rpm, count, shapes, out } => modes(model, speed_rpm, count, shapes, &out),
        Command::Campbell { model, from_rpm, to_rpm, steps, orders, count, out } => {
            campbell(model, from_rpm, to_rpm, steps, orders, count, &out)
        }
        Command::Margin { model, out } => margin(model, &out),
        Command::Response { model, input, output, from_hz, to_hz, points, log, speed_rpm, out } => {
            response(model, &input, &output, from_hz, to_hz, points, log, speed_rpm, &out)
        }
        Command::Forced { model, from_rpm, to_rpm, steps, out } => forced(model, from_rpm, to_rpm, steps, &out),
        Command::Tva { model, from_rpm, to_rpm, steps, sum_of_amplitudes, out } => {
            tva::tva(model, from_rpm, to_rpm, steps, sum_of_amplitudes, &out)
        }
        Command::Report { model, out, quiet } => report(model, &out, quiet),
        Command::Ice { model, ice, out, output } => ice_command(model, &ice, out.as_deref(), &output),
        Command::IceSweep { model, sweep, output } => ice_sweep(model, &sweep, &(&output).into()),
        Command::IceMerge { files, output } => ice_merge(&files, &(&output).into()),
        Command::Catalogue { coupling, omega_rad_s, out } => catalogue(coupling, omega_rad_s, &out),
        Command::Coupling { coupling, out } => coupling_info(coupling, &(&out).into()),
        Command::Rig { coupling, rig, out } => rig_command(coupling, &rig, &out),
        Command::Calibrate { coupling, fit, out } => calibrate(coupling, &fit, &out),
        Command::Studies { coupling, out, quick, quiet } => studies(coupling, &out, quick, quiet),
        Command::Beam { length, height, width, youngs_modulus, density, modes, out } => beam(
            crate::coupling::hydraulic::beam::RectangularBeam { length, height, width, youngs_modulus, density },
            modes,
            &(&out).into(),
        ),
    }
}

fn load(path: &Option<PathBuf>) -> Result<Model, Error> {
    let model = match path {
        Some(p) => Model::from_file(p)?,
        None => reference_model(),
    };
    // the coupling parameter files the model names are inputs too
    for (_, h) in &model.physical_couplings() {
        super::output::protect(Path::new(&h.source));
    }
    super::memory::return_freed_memory();
    Ok(model)
}

/// The assembly of a loaded model, sharing it; the assembly's temporaries (element maps, the pattern's entry
/// list) returned to the system afterwards ([`super::memory::return_freed_memory`]).
pub(super) fn assemble(model: &std::sync::Arc<Model>) -> Assembly {
    let asm = Assembly::shared(model.clone());
    super::memory::return_freed_memory();
    asm
}

/// A number option: finite, at least `min`, and within the model files' magnitude bound
/// ([`crate::input::MAGNITUDE_RANGE`]) so that nothing computed from it overflows.
fn finite_arg(name: &str, v: f64, min: f64) -> Result<f64, Error> {
    let max = crate::input::MAGNITUDE_RANGE.1;
    if !v.is_finite() || v < min || v.abs() > max {
        return Err(InputError::argument(name, format!("must be a finite number in {min} … {max:e}, got {v}")).into());
    }
    Ok(v)
}

/// Operating speed [rad/s]: the argument, else the rated speed, else 0.
fn speed(model: &Model, speed_rpm: Option<f64>) -> Result<f64, Error> {
    match speed_rpm {
        Some(v) => Ok(rpm_to_rad_s(finite_arg("--speed-rpm", v, 0.0)?)),
        None => Ok(model.operating.as_ref().map_or(0.0, |o| o.rated_speed)),
    }
}

fn count_arg(count: Option<usize>) -> Result<Option<usize>, Error> {
    count.map(|k| lim::count("--count", k, lim::MAX_MODE_COUNT, "modes")).transpose()
}

/// Refuse a result with a NaN or an infinity in it, naming the field: no such number is printed or written.
fn no_non_finite<T: serde::Serialize>(doc: &T) -> Result<(), Error> {
    non_finite_at(crate::report::finite::first_non_finite(doc))
}

/// The error for a non-finite number at `path` of a document, if there is one.
fn non_finite_at(path: Option<String>) -> Result<(), Error> {
    match path {
        None => Ok(()),
        Some(path) => Err(crate::error::ComputeError::failed(
            "output",
            format!("the result has a non-finite number at `{path}`; nothing was printed or written"),
        )
        .into()),
    }
}

/// Write `doc` as pretty JSON and a newline to stdout through a buffer.
fn write_json<T: serde::Serialize>(doc: &T) -> Result<(), serde_json::Error> {
    use std::io::Write;
    let mut w = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    serde_json::to_writer_pretty(&mut w, doc)?;
    w.write_all(b"\n").and_then(|_| w.flush()).map_err(serde_json::Error::io)
}

/// Write CSV and plot files if asked, then write the JSON to stdout (streamed) or return the text.
fn finish<T: serde::Serialize>(
    out: &OutputArgs,
    text: String,
    doc: T,
    csv: Option<&Table>,
    svg: Option<&dyn Fn() -> plot::PlotResult>,
    exit: i32,
) -> Result<Outcome, Error> {
    finish_check(out, text, doc, csv, svg, exit, None, Staged::default())
}

/// [`finish`] for a command that decides a check; `done` (e.g. `verdict PASS`) goes with any failed write, and
/// `files` are the command's own output files, written together with the CSV and the plot.
#[allow(clippy::too_many_arguments)]
fn finish_check<T: serde::Serialize>(
    out: &OutputArgs,
    text: String,
    doc: T,
    csv: Option<&Table>,
    svg: Option<&dyn Fn() -> plot::PlotResult>,
    exit: i32,
    done: Option<String>,
    files: Staged,
) -> Result<Outcome, Error> {
    no_non_finite(&doc)?;
    emit(out, text, doc, csv, svg, exit, done, files)
}

/// [`finish_check`] for a document already checked for non-finite numbers.
#[allow(clippy::too_many_arguments)]
fn emit<T: serde::Serialize>(
    out: &OutputArgs,
    text: String,
    doc: T,
    csv: Option<&Table>,
    svg: Option<&dyn Fn() -> plot::PlotResult>,
    exit: i32,
    done: Option<String>,
    mut files: Staged,
) -> Result<Outcome, Error> {
    if let Some((row, column)) = csv.and_then(Table::first_infinite_cell) {
        return Err(crate::error::ComputeError::failed(
            "output",
            format!("row {row} of the table has an infinite `{column}`; nothing was printed or written"),
        )
        .into());
    }
    if let Some(path) = &out.csv {
        let t = csv.ok_or_else(|| InputError::argument("--csv", "this command has no table to write"))?;
        files.add(path.clone(), t.to_csv());
    }
    if let Some(path) = &out.plot {
        let draw = svg.ok_or_else(|| InputError::argument("--plot", "this command has no plot"))?;
        let s = draw().map_err(|source| Error::Plot { path: path.display().to_string(), source })?;
        files.add(path.clone(), s);
    }
    files.commit(done.as_deref())?;
    if out.json {
        // streamed: serde writes the document straight into a buffered stdout, so no copy of it (as a String
        // or a serde_json::Value) is ever held
        let written = write_json(&doc);
        if let Err(e) = &written
            && let Some(reason) = e.io_error_kind().is_none().then(|| e.to_string())
        {
            return Err(Error::Output { path: "stdout".into(), reason });
        }
        return Ok(Outcome { stdout: String::new(), exit, done, write_error: written.err().map(std::io::Error::from) });
    }
    Ok(Outcome { stdout: text, exit, done, write_error: None })
}

fn header(model: &Model) -> String {
    format!("{} ({})\n\n", model.name, model.source)
}

fn modes(
    path: Option<PathBuf>,
    speed_rpm: Option<f64>,
    count: Option<usize>,
    shapes: rl::Shapes,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    // a sign of life on a terminal: a 10⁶-DOF model takes seconds to read and tens of seconds to solve
    let bar = phase_spinner("modes");
    bar.set_message("reading the model");
    let model = std::sync::Arc::new(load(&path)?);
    bar.set_message(format!("assembling {} nodes and {} elements", model.nodes.len(), model.elements.len()));
    let asm = assemble(&model);
    let opts = ModeOptions { speed: speed(&model, speed_rpm)?, count: count_arg(count)?, ..ModeOptions::default() };
    let wanted = opts.count.unwrap_or_else(|| linear::modes::default_count(&asm)).min(asm.n());
    bar.set_message(format!("the {wanted} lowest undamped and damped modes of {} DOFs", asm.n()));
    let m = linear::modes(&asm, &opts)?;
    bar.finish_and_clear();
    let (u, d) = rl::modes_tables(&asm, &m);
    let mut text = header(&model);
    text += &u.render();
    text += "\n";
    text += &d.render();
    if !m.real_eigenvalues.is_empty() {
        text += &format!(
            "\nReal eigenvalues [1/s]: {}\n",
            m.real_eigenvalues.iter().map(|v| num(*v, 5)).collect::<Vec<_>>().join(", ")
        );
    }
    text += &format!("All eigenpairs meet the residual tolerance {:.0e}.\n", m.residual_tolerance);
    let names: Vec<String> = model.nodes.iter().map(|n| n.name.clone()).collect();
    let draw =
        || plot::mode_shapes_along_svg(Some(&asm), &m, &names, 6, &format!("Undamped mode shapes — {}", model.name));
    // the tables print the undamped shapes' largest angles but no damped shape: the document checked for
    // non-finite numbers (and not printed) then holds the undamped angles only; the JSON's shapes are checked on
    // their numbers (on the 10⁶-inertia chain the generic walk over 3·10⁷ magnitudes and phases took 8 s)
    let doc = rl::modes_json_with(&asm, &m, if out.json { shapes } else { rl::Shapes::Nodes });
    non_finite_at(doc.first_non_finite())?;
    emit(out, text, doc, Some(&u), Some(&draw), 0, None, Staged::default())
}

/// Speeds evenly spaced, ends included [rad/s].
fn speed_grid(from_rpm: f64, to_rpm: f64, steps: usize) -> Result<Vec<f64>, Error> {
    if steps < 2 {
        return Err(InputError::argument("--steps", format!("must be ≥ 2, got {steps}")).into());
    }
    lim::count("--steps", steps, lim::MAX_SPEED_STEPS, "speeds")?;
    if to_rpm <= from_rpm {
        return Err(
            InputError::argument("--to-rpm", format!("must exceed --from-rpm = {from_rpm}, got {to_rpm}")).into()
        );
    }
    Ok(job::report::speed_grid(from_rpm, to_rpm, steps))
}

/// Remove the grid points at which a free train is singular; returns how many were removed.
fn exclude_singular(grid: &mut Vec<f64>, singular: impl Fn(f64) -> bool) -> usize {
    let before = grid.len();
    grid.retain(|&x| !singular(x));
    before - grid.len()
}

/// The note printed (on stderr and below the table) when grid points were excluded.
fn excluded_note(excluded: usize, why: &str) -> String {
    if excluded == 0 {
        return String::new();
    }
    let note = format!("Note: {excluded} grid point(s) {why} excluded: the response there is singular.\n");
    eprint!("torvib: {note}");
    note
}

fn campbell_data(
    model: &Model,
    asm: &Assembly,
    from_rpm: Option<f64>,
    to_rpm: Option<f64>,
    steps: usize,
    orders: Option<Vec<f64>>,
    count: Option<usize>,
) -> Result<linear::Campbell, Error> {
    let from = finite_arg("--from-rpm", from_rpm.unwrap_or(0.0), 0.0)?;
    let to = finite_arg("--to-rpm", to_rpm.unwrap_or_else(|| job::report::default_top_rpm(model)), 0.0)?;
    let speeds = speed_grid(from, to, steps)?;
    let lines = match orders {
        Some(list) => {
            lim::list_len("--orders", &list, lim::MAX_ORDER_LINES)?;
            let mut l = Vec::new();
            for o in list {
                let o = finite_arg("--orders", o, f64::MIN_POSITIVE)?;
                l.push(OrderLine { order: o, ratio: 1.0, label: format!("order {o}") });
            }
            l
        }
        None => linear::default_order_lines(asm),
    };
    let count = count_arg(count)?.unwrap_or_else(|| linear::modes::default_count(asm));
    Ok(linear::campbell(asm, &speeds, job::report::campbell_mode_count(asm, count), &lines)?)
}

fn campbell(
    path: Option<PathBuf>,
    from_rpm: Option<f64>,
    to_rpm: Option<f64>,
    steps: usize,
    orders: Option<Vec<f64>>,
    count: Option<usize>,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    let model = std::sync::Arc::new(load(&path)?);
    let asm = assemble(&model);
    let c = campbell_data(&model, &asm, from_rpm, to_rpm, steps, orders, count)?;
    let (t, x) = rl::campbell_tables(&c);
    let mut text = header(&model);
    text += &t.render();
    text += "\n";
    text += &x.render();
    let (b, op) = band(&model);
    let draw = || plot::campbell_svg(&c, b, op, &format!("Campbell diagram — {}", model.name));
    finish(out, text, rl::campbell_json(&asm, &c), Some(&t), Some(&draw), 0)
}

fn margin(path: Option<PathBuf>, out: &OutputArgs) -> Result<Outcome, Error> {
    let model = std::sync::Arc::new(load(&path)?);
    let asm = assemble(&model);
    let m = linear::margin_check(&asm, 0.2)?;
    let text = header(&model) + &rl::margin_text(&m);
    let mut t = Table::new("", &["mode", "order", "speed [rpm]", "frequency [Hz]"]);
    for r in &m.resonances {
        t.row(vec![format!("{}", r.mode), num(r.order, 3), num(r.speed_rpm(), 9), num(r.frequency_hz, 9)]);
    }
    let draw = || {
        let lo = m.checked_range[0] * 0.5;
        let hi = m.checked_range[1] * 1.2;
        let speeds: Vec<f64> = (0..201).map(|i| lo + (hi - lo) * i as f64 / 200.0).collect();
        let line = OrderLine {
            order: f64::from(m.blade_order),
            ratio: model.propeller.as_ref().map_or(1.0, |p| model.speed_ratios[p.node]),
            label: format!("blade {}", m.blade_order),
        };
        let count = linear::modes::default_count(&asm).min(8);
        // computed only when the plot is asked for; a failure is the plot's
        let c = linear::campbell(&asm, &speeds, count, &[line])?;
        let (b, op) = band(&model);
        plot::campbell_svg(&c, b, op, &format!("Blade-order margin — {}", model.name))
    };
    let done = format!("verdict {}", if m.pass { "PASS" } else { "FAIL" });
    finish_check(
        out,
        text,
        rl::margin_json(&m),
        Some(&t),
        Some(&draw),
        if m.pass { 0 } else { 1 },
        Some(done),
        Staged::default(),
    )
}

#[allow(clippy::too_many_arguments)]
fn response(
    path: Option<PathBuf>,
    input: &str,
    output: &str,
    from_hz: Option<f64>,
    to_hz: Option<f64>,
    points: usize,
    log: bool,
    speed_rpm: Option<f64>,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    let model = std::sync::Arc::new(load(&path)?);
    let asm = assemble(&model);
    let node = model.node_index(input).ok_or_else(|| {
        let known: Vec<&str> = model.nodes.iter().map(|n| n.name.as_str()).collect();
        InputError::argument("--input", format!("`{input}` is not a node (nodes: {})", known.join(", ")))
    })?;
    let o = asm.output_or_error("--output", output)?.clone();
    lim::count("--points", points, lim::MAX_RESPONSE_POINTS, "frequencies")?;
    let speed = speed(&model, speed_rpm)?;
    let (lo, hi) = match (from_hz, to_hz) {
        (Some(a), Some(b)) => (a, b),
        _ => {
            let und = linear::modes::undamped_modes(&asm, (asm.rigid_modes + 6).min(asm.n()), &ModeOptions::default())?;
            let flex: Vec<f64> = und.iter().filter(|m| !m.rigid).map(|m| m.frequency_hz()).collect();
            let first = flex.first().copied().unwrap_or(1.0);
            let last = flex.last().copied().unwrap_or(10.0);
            (from_hz.unwrap_or(first / 10.0), to_hz.unwrap_or(1.5 * last))
        }
    };
    let lo = finite_arg("--from-hz", lo, 0.0)?;
    let hi = finite_arg("--to-hz", hi, 0.0)?;
    if hi < lo || (points > 1 && hi == lo) {
        return Err(InputError::argument("--to-hz", format!("must exceed --from-hz = {lo}, got {hi}")).into());
    }
    if log && lo <= 0.0 {
        return Err(InputError::argument("--from-hz", "must be > 0 with --log").into());
    }
    let mut freqs = linear::frequency_grid(lo, hi, points, log);
    let floor_hz = asm.singular_frequency_floor() / (2.0 * std::f64::consts::PI);
    let excluded = exclude_singular(&mut freqs, |f| f < floor_hz);
    if freqs.is_empty() {
        return Err(InputError::argument(
            "--to-hz",
            format!("every frequency is below {floor_hz:.3e} Hz, where the free train's receptance is singular"),
        )
        .into());
    }
    let note = excluded_note(excluded, &format!("below {floor_hz:.3e} Hz (the free train's rigid-body mode)"));
    let tf = linear::transfer(&asm, speed, node, &[&o], &freqs)?.remove(0);
    let unit = format!("{}/(N·m)", o.unit());
    let t = rl::transfer_table(&tf, &unit);
    let text = format!(
        "{}Transfer function {} → {} at {} rpm\n{}{note}",
        header(&model),
        input,
        output,
        num(rad_s_to_rpm(speed), 5),
        t.render()
    );
    let draw = || plot::transfer_svg(&tf, log, &format!("{input} → {output}"), &unit);
    finish(out, text, rl::transfer_json(&tf, input, output, &unit, speed), Some(&t), Some(&draw), 0)
}

fn forced(
    path: Option<PathBuf>,
    from_rpm: Option<f64>,
    to_rpm: Option<f64>,
    steps: usize,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    let model = load(&path)?;
    if model.excitations.is_empty() && model.cylinders.is_none() && model.blade_order_harmonic().is_none() {
        return Err(InputError::key(
            &model.source,
            "excitation",
            "missing: a forced response needs at least one [[excitation]] (node, order, amplitude), a [cylinders] \
             engine or a propeller.blade_order_excitation",
        )
        .into());
    }
    let asm = Assembly::new(&model);
    let (dlo, dhi) = model
        .operating
        .as_ref()
        .map_or((0.0, 1000.0), |o| (0.8 * rad_s_to_rpm(o.min_speed), 1.2 * rad_s_to_rpm(o.max_speed)));
    let from = finite_arg("--from-rpm", from_rpm.unwrap_or(dlo), 0.0)?;
    let to = finite_arg("--to-rpm", to_rpm.unwrap_or(dhi), 0.0)?;
    let mut speeds = speed_grid(from, to, steps)?;
    // the lowest excitation frequency at a speed of the grid
    let engine_orders = model.cylinders.iter().flat_map(|c| {
        let ratio = model.speed_ratios[c.connection];
        c.engine.gas().orders().into_iter().map(move |k| k * ratio)
    });
    let lowest_order = model
        .excitations
        .iter()
        .map(|x| x.order * model.speed_ratios[x.node])
        .chain(engine_orders)
        .chain(model.blade_order_harmonic())
        .fold(f64::INFINITY, f64::min);
    let floor = asm.singular_frequency_floor();
    let excluded = exclude_singular(&mut speeds, |s| lowest_order * s < floor);
    if speeds.is_empty() {
        return Err(InputError::argument(
            "--to-rpm",
            format!(
                "every speed is below {:.3e} rpm, where the free train's lowest excitation is singular",
                rad_s_to_rpm(floor / lowest_order)
            ),
        )
        .into());
    }
    let note = excluded_note(
        excluded,
        &format!("below {:.3e} rpm (the free train's rigid-body mode)", rad_s_to_rpm(floor / lowest_order)),
    );
    let fr = linear::forced_response(&asm, &speeds)?;
    let t = rl::forced_table(&fr);
    let text = header(&model) + &t.render() + &note;
    let draw = || plot::forced_svg(&fr, &format!("Vibratory torque — {}", model.name));
    finish(out, text, rl::forced_json(&fr), Some(&t), Some(&draw), 0)
}

fn beam(
    input: crate::coupling::hydraulic::beam::RectangularBeam,
    modes: usize,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    use crate::coupling::hydraulic::beam::BeamError;
    let report = crate::coupling::hydraulic::beam::BeamReport::new(&input, modes).map_err(|e| {
        let arg = match &e {
            BeamError::InvalidParameter { name, .. } => format!("--{}", name.replace('_', "-")),
            BeamError::TooManyModes { .. } | BeamError::ModeTooHigh { .. } => "--modes".into(),
            _ => "beam".into(),
        };
        InputError::argument(arg, e.to_string())
    })?;
    let doc =
        serde_json::to_value(&report).map_err(|e| Error::Output { path: "stdout".into(), reason: e.to_string() })?;
    finish(out, report.to_table(), doc, None, None, 0)
}

fn load_coupling(path: &Option<PathBuf>) -> Result<HydraulicCoupling, Error> {
    match path {
        Some(p) => Ok(HydraulicCoupling::from_file(p)?),
        None => Ok(hydraulic::bc_110()),
    }
}

/// Frequencies from `--omega-rad-s`, or `points` log-spaced from 0.05·ω0 to 2·ω0 [rad/s].
fn omegas(c: &HydraulicCoupling, list: &Option<Vec<f64>>, points: usize, max: usize) -> Result<Vec<f64>, Error> {
    match list {
        Some(l) => {
            lim::list_len("--omega-rad-s", l, max)?;
            let w0 = c.catalogue.characteristic_frequency;
            let [lo, hi] = crate::coupling::catalogue::FREQUENCY_RATIO_RANGE;
            l.iter()
                .map(|&w| {
                    if w.is_finite() && (lo * w0..=hi * w0).contains(&w) {
                        Ok(w)
                    } else {
                        Err(InputError::argument(
                            "--omega-rad-s",
                            format!(
                                "must lie in {} … {} rad/s ({lo} … {hi}·ω0 of this coupling), got {}",
                                crate::error::short(crate::model::round_significant(lo * w0, 6)),
                                crate::error::short(crate::model::round_significant(hi * w0, 6)),
                                crate::error::short(w)
                            ),
                        )
                        .into())
                    }
                })
                .collect()
        }
        None => Ok(rig::studies::catalogue_frequencies(c, points)),
    }
}

fn catalogue(path: Option<PathBuf>, list: Option<Vec<f64>>, out: &OutputArgs) -> Result<Outcome, Error> {
    let c = load_coupling(&path)?;
    let w = omegas(&c, &list, 20, lim::MAX_CATALOGUE_FREQUENCIES)?;
    let t = rc::catalogue_table(&c, &w);
    let draw = || {
        use crate::report::plot::{Series, Style, line_chart, stack};
        let k = line_chart(
            &format!("Catalogue dynamic stiffness — {}", c.name),
            "ω [rad/s]",
            "C_Tdyn [MN·m/rad]",
            &[Series::new(
                "C_Tdyn",
                &w,
                &w.iter().map(|&x| c.catalogue.dynamic_stiffness(x) / 1e6).collect::<Vec<_>>(),
                Style::LineMarkers,
            )],
            false,
        )?;
        let d = line_chart(
            &format!("Catalogue damping factor — {}", c.name),
            "ω [rad/s]",
            "κ [-]",
            &[Series::new(
                "κ",
                &w,
                &w.iter().map(|&x| c.catalogue.damping_factor(x)).collect::<Vec<_>>(),
                Style::LineMarkers,
            )],
            false,
        )?;
        Ok(stack(&[k, d]))
    };
    finish(out, t.render(), rc::catalogue_json(&c, &w), Some(&t), Some(&draw), 0)
}

fn coupling_info(path: Option<PathBuf>, out: &OutputArgs) -> Result<Outcome, Error> {
    let c = load_coupling(&path)?;
    let t = rc::parameters_table(&c);
    let doc = json!({
        "coupling": c.name,
        "derived": c.derived_values().iter().map(|(s, v, u, e)| json!({"symbol": s, "value": v, "unit": u, "equation": e})).collect::<Vec<_>>(),
        "spring_height_m": c.spring_height(),
        "spring_height_calibrated": c.spring_height_calibrated,
        "static_stiffness_free_oil": hydraulic::statics::free_oil_stiffness(&c),
        "static_stiffness_trapped_oil": hydraulic::statics::trapped_oil_stiffness(&c),
        "first_spring_mode_rad_s": c.beam().natural_frequency(crate::coupling::hydraulic::beam::Mode::Flexible(1)).ok(),
    });
    finish(out, t.render(), doc, Some(&t), None, 0)
}

/// The coupling with the rig's overrides applied, and the rig options.
fn rig_setup(path: &Option<PathBuf>, a: &RigArgs) -> Result<(HydraulicCoupling, RigOptions), Error> {
    let mut c = load_coupling(path)?;
    if let Some(n) = a.cells {
        c = c.with_cells(lim::count("--cells", n, lim::MAX_CELLS, "cells")?);
    }
    if let Some(cd) = a.discharge_coefficient {
        if !(cd.is_finite() && (0.0..=1.0).contains(&cd)) {
            return Err(InputError::argument("--discharge-coefficient", format!("must lie in 0 … 1, got {cd}")).into());
        }
        c = c.with_discharge_coefficient(cd);
    }
    if let Some(h) = a.spring_height {
        let h = finite_arg("--spring-height", h, f64::MIN_POSITIVE)?;
        if h >= c.spring_length() || h >= 2.0 * std::f64::consts::PI * c.inner_radius() / c.cells() as f64 {
            return Err(InputError::argument("--spring-height", format!("{h} m does not fit the cell")).into());
        }
        c = c.with_spring_height(h);
        c.spring_height_calibrated = false;
    }
    let amp = finite_arg("--amplitude-fraction", a.amplitude_fraction, f64::MIN_POSITIVE)?;
    let rtol = lim::tolerance("--rtol", a.rtol, (lim::MIN_RTOL, lim::MAX_RTOL))?;
    let steady = lim::tolerance("--steady-tolerance", a.steady_tolerance, lim::STEADY_TOLERANCE_RANGE)?;
    Ok((c, RigOptions { amplitude_fraction: amp, rtol, steady_tolerance: steady, ..RigOptions::default() }))
}

fn rig_command(path: Option<PathBuf>, a: &RigArgs, out: &OutputArgs) -> Result<Outcome, Error> {
    let (c, o) = rig_setup(&path, a)?;
    if let Some(amps) = &a.amplitudes {
        return rig_amplitudes(&c, amps, a, &o, out);
    }
    let w = omegas(&c, &a.omega_rad_s, 12, lim::MAX_RIG_FREQUENCIES)?;
    let pts = job::rig_sweep(&c, &w, &o, a.quiet)?;
    let t = rc::rig_table(&pts);
    let text = format!(
        "{} ({} cells, h = {} mm, C_d·A = {} m², air fraction {}): springs alone {} N·m/rad, with trapped oil {} N·m/rad\n\n{}",
        c.name,
        c.cells(),
        num(c.spring_height() * 1e3, 5),
        num(c.orifice_area, 4),
        num(c.oil.air_fraction, 4),
        num(hydraulic::statics::free_oil_stiffness(&c), 6),
        hydraulic::statics::trapped_oil_stiffness(&c).map_or("-".into(), |k| num(k, 6)),
        t.render()
    );
    let draw = || rc::rig_plots(&pts, &c.name).map(|(k, d)| crate::report::plot::stack(&[k, d]));
    finish(out, text, rc::rig_json(&c, &pts, o.steady_tolerance), Some(&t), Some(&draw), 0)
}

/// `rig --amplitudes`: the rig at every (ω, amplitude).
fn rig_amplitudes(
    c: &HydraulicCoupling,
    amps: &[f64],
    a: &RigArgs,
    o: &RigOptions,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    if amps.is_empty() || amps.len() > 50 {
        return Err(InputError::argument("--amplitudes", "give 1 … 50 amplitudes").into());
    }
    for &x in amps {
        // above 3·T_KN the springs alone twist past the limiter: the rig measures the limiter, not the coupling
        if !(x.is_finite() && x > 0.0 && x <= 3.0) {
            return Err(
                InputError::argument("--amplitudes", format!("each must lie in (0, 3] (of T_KN), got {x}")).into()
            );
        }
    }
    let w = match &a.omega_rad_s {
        Some(_) => omegas(c, &a.omega_rad_s, 3, lim::MAX_RIG_FREQUENCIES)?,
        None => rig::amplitude::default_frequencies(c),
    };
    if w.len() * amps.len() > lim::MAX_RIG_RUNS {
        return Err(InputError::argument(
            "--amplitudes",
            format!("{} amplitudes × {} frequencies exceed {} rig runs", amps.len(), w.len(), lim::MAX_RIG_RUNS),
        )
        .into());
    }
    if !a.quiet {
        eprintln!("rig: {} frequencies × {} amplitudes …", w.len(), amps.len());
    }
    let pts = rig::amplitude::amplitude_sweep(c, &w, amps, o)?;
    let tn = c.catalogue.nominal_torque;
    let t = rc::amplitude_table(&pts, tn);
    let text = format!(
        "{} ({} cells, T_KN = {} N·m): the rig's K and κ against the torque amplitude\n\n{}",
        c.name,
        c.cells(),
        num(tn, 6),
        t.render()
    );
    let doc = json!({"coupling": c.name, "nominal_torque_nm": tn, "amplitude_points": rc::amplitude_json(&pts, tn)});
    let draw = || rc::amplitude_plots(&pts, tn, &c.name).map(|(k, d)| crate::report::plot::stack(&[k, d]));
    finish(out, text, doc, Some(&t), Some(&draw), 0)
}

fn calibrate(path: Option<PathBuf>, a: &CalibrateArgs, out: &OutputArgs) -> Result<Outcome, Error> {
    use rig::calibrate::{Bounded, CalibrationOptions, Parameter};
    let c = load_coupling(&path)?;
    let mut opts = CalibrationOptions::new(&c);
    let mut params = Vec::new();
    for &p in &a.parameters {
        if params.contains(&p) {
            return Err(InputError::argument("--parameters", format!("`{}` is given twice", p.name())).into());
        }
        params.push(p);
    }
    opts.parameters =
        Parameter::ALL.into_iter().filter(|p| params.contains(p)).map(|p| Bounded::default_for(p, &c)).collect();
    for spec in &a.bounds {
        let bad = || InputError::argument("--bound", format!("`{spec}`: write NAME=LOWER:UPPER, e.g. air=0:0.02"));
        let (name, range) = spec.split_once('=').ok_or_else(bad)?;
        let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
        let p = Parameter::from_name(name).ok_or_else(bad)?;
        let b =
            opts.parameters.iter_mut().find(|b| b.parameter == p).ok_or_else(|| {
                InputError::argument("--bound", format!("`{name}` is not among the fitted --parameters"))
            })?;
        b.lower = lo.trim().parse().map_err(|_| bad())?;
        b.upper = hi.trim().parse().map_err(|_| bad())?;
    }
    for b in &opts.parameters {
        b.validate(&c, "--bound")?;
        let v = b.parameter.get(&c);
        if !(b.lower..=b.upper).contains(&v) {
            eprintln!(
                "note: the file's {} = {v} lies outside the bounds {} … {}: the fit starts at the nearest bound",
                b.parameter.key(),
                b.lower,
                b.upper
            );
        }
    }
    let w = match &a.omega_rad_s {
        Some(_) => omegas(&c, &a.omega_rad_s, 11, lim::MAX_RIG_FREQUENCIES)?,
        None => {
            // the catalogue formulas are published to a few ω0; beyond 10·ω0 the rig would only measure the limiter
            let r = a.to_ratio;
            if !(r.is_finite() && r > 0.05 && r <= 10.0) {
                return Err(InputError::argument("--to-ratio", format!("must lie in (0.05, 10], got {r}")).into());
            }
            if !(2..=lim::MAX_RIG_FREQUENCIES).contains(&a.points) {
                return Err(InputError::argument(
                    "--points",
                    format!("must be 2 … {} (rig runs per evaluation), got {}", lim::MAX_RIG_FREQUENCIES, a.points),
                )
                .into());
            }
            rig::calibrate::default_grid(&c, r, a.points)
        }
    };
    opts.rig.amplitude_fraction = finite_arg("--amplitude-fraction", a.amplitude_fraction, f64::MIN_POSITIVE)?;
    opts.rig.rtol = lim::tolerance("--rtol", a.rtol, (lim::MIN_RTOL, lim::MAX_RTOL))?;
    opts.rig.steady_tolerance = lim::tolerance("--steady-tolerance", a.steady_tolerance, lim::STEADY_TOLERANCE_RANGE)?;
    opts.stiffness_tolerance =
        lim::tolerance("--stiffness-tolerance", a.stiffness_tolerance, lim::CALIBRATION_TOLERANCE_RANGE)?;
    opts.damping_tolerance =
        lim::tolerance("--damping-tolerance", a.damping_tolerance, lim::CALIBRATION_TOLERANCE_RANGE)?;
    if !(1..=10_000).contains(&a.max_evaluations) {
        return Err(
            InputError::argument("--max-evaluations", format!("must be 1 … 10000, got {}", a.max_evaluations)).into()
        );
    }
    opts.max_evaluations = a.max_evaluations;
    let quiet = a.quiet || out.json || !std::io::IsTerminal::is_terminal(&std::io::stderr());
    if !a.quiet {
        eprintln!(
            "calibrating {} parameter(s) on {} frequencies: each evaluation is a rig sweep, each Jacobian {} sweeps in parallel …",
            opts.parameters.len(),
            w.len(),
            opts.parameters.len()
        );
    }
    let progress = |k: usize, cost: f64, dk: f64, dd: f64| {
        if !quiet {
            eprintln!("  evaluation {k:>3}: cost {cost:.4e}, worst |ΔK|/K {:.2} %, worst |Δκ| {dd:.4}", 100.0 * dk);
        }
    };
    let cal = rig::calibrate::calibrate(&c, &w, &opts, &progress)?;
    let mut files = Staged::default();
    if let Some(file) = &a.write {
        let original = match &path {
            Some(p) => crate::input::read::read_text(p, crate::input::read::MAX_MODEL_FILE_BYTES)?,
            None => hydraulic::BC_110_TOML.to_string(),
        };
        let command: Vec<String> = std::env::args().skip(1).collect();
        let text = rig::calibrated_file::calibrated_file(&original, &cal, &format!("torvib {}", command.join(" ")))
            .map_err(|e| Error::Output { path: file.display().to_string(), reason: e.to_string() })?;
        files.add(file.clone(), text);
    }
    let text = rc::calibration_text(&cal);
    let t = rc::calibration_table(&cal);
    let draw = || rc::rig_plots(&cal.rig_points, "calibrated").map(|(k, d)| crate::report::plot::stack(&[k, d]));
    let exit = if cal.termination.converged && cal.meets_target() { 0 } else { 1 };
    let done = if exit == 0 { "the fit meets its target" } else { "the fit misses its target" };
    finish_check(out, text, rc::calibration_json(&cal), Some(&t), Some(&draw), exit, Some(done.into()), files)
}

fn studies(path: Option<PathBuf>, dir: &Path, quick: bool, quiet: bool) -> Result<Outcome, Error> {
    let c = load_coupling(&path)?;
    let results = job::studies::run(&c, quick, quiet)?;
    let studies = crate::report::studies::render(&c, &results)
        .map_err(|source| Error::Plot { path: dir.display().to_string(), source })?;
    let mut files = Staged::default();
    files.add(dir.join("index.html"), studies.html);
    for (name, t) in &studies.tables {
        files.add(dir.join(format!("{name}.csv")), t.to_csv());
    }
    files.commit(None)?;
    Ok(Outcome {
        stdout: format!("Studies written to {} (index.html and {} CSV tables)\n", dir.display(), studies.tables.len()),
        exit: 0,
        done: None,
        write_error: None,
    })
}

/// Transient options from the ice arguments (and the ice load for a class/case override).
fn ice_setup(model: &mut Model, a: &IceArgs) -> Result<TransientOptions, Error> {
    use crate::transient::{CouplingChoice, PropellerCondition};
    let coupling = match a.coupling {
        CouplingArg::Hydraulic => CouplingChoice::Hydraulic,
        CouplingArg::Linear => CouplingChoice::Linear {
            reference_frequency: finite_arg(
                "--linear-damping-frequency",
                a.linear_damping_frequency,
                f64::MIN_POSITIVE,
            )?,
        },
    };
    let condition = match a.condition {
        ConditionArg::Bollard => PropellerCondition::Bollard,
        ConditionArg::OpenWater => PropellerCondition::OpenWater,
    };
    let speed_factor = finite_arg("--speed-factor", a.speed_factor, f64::MIN_POSITIVE)?;
    let after = finite_arg("--after", a.after, 0.0)?;
    if after > crate::transient::MAX_AFTER_ICE {
        return Err(InputError::argument(
            "--after",
            format!("must be at most {} s, got {after}", crate::transient::MAX_AFTER_ICE),
        )
        .into());
    }
    // the hydraulic coupling's oil states reach their rounding floor sooner than the linear train
    let min_rtol = if coupling == CouplingChoice::Hydraulic { lim::MIN_RTOL_HYDRAULIC } else { lim::MIN_RTOL };
    let rtol = lim::tolerance("--rtol", a.rtol, (min_rtol, lim::MAX_RTOL))?;
    let max_steps = lim::count("--max-steps", a.max_steps, lim::MAX_STEP_BUDGET, "steps")?;
    wall_time_arg(a.max_wall_time)?;
    if let Some(n) = a.cells {
        let n = lim::count("--cells", n, lim::MAX_CELLS, "cells")?;
        // the catalogue data scale with the physical model: the linear comparison sees the same coupling
        *model = model.with_cells(n);
    }
    let mut ice = None;
    if a.class.is_some() || a.case.is_some() {
        let mut p = model
            .ice_params
            .clone()
            .ok_or_else(|| InputError::argument("--class", "the model has no [ice] section to change"))?;
        if let Some(c) = &a.class {
            p.class = c.parse().map_err(|e: crate::ice::IceError| InputError::argument("--class", e.to_string()))?;
        }
        if let Some(k) = a.case {
            p.case = k;
        }
        ice = Some(model.ice_load(&p).map_err(|e| match e {
            InputError::Key { message, .. } => {
                InputError::argument(if a.case.is_some() { "--case" } else { "--class" }, message)
            }
            other => other,
        })?);
    }
    if model.ice.is_none() && ice.is_none() {
        return Err(InputError::key(
            &model.source,
            "ice",
            "missing: the transient ice analysis needs an [ice] section",
        )
        .into());
    }
    let settling_tolerance = a
        .settling_tolerance
        .map(|v| lim::tolerance("--settling-tolerance", v, lim::SETTLING_TOLERANCE_RANGE))
        .transpose()?;
    let max_settling_time = a
        .max_settling_time
        .map(|v| {
            let v = finite_arg("--max-settling-time", v, f64::MIN_POSITIVE)?;
            if v > crate::transient::MAX_SETTLING_TIME {
                return Err(Error::from(InputError::argument(
                    "--max-settling-time",
                    format!("must be at most {} s, got {v}", crate::transient::MAX_SETTLING_TIME),
                )));
            }
            Ok(v)
        })
        .transpose()?;
    Ok(TransientOptions {
        coupling,
        condition,
        rtol,
        after_ice: after,
        speed_factor,
        ice,
        settling_tolerance,
        max_settling_time,
        max_steps,
        max_wall_time: a.max_wall_time,
        ..TransientOptions::default()
    })
}

fn ice_command(path: Option<PathBuf>, a: &IceArgs, dir: Option<&Path>, out: &OutputArgs) -> Result<Outcome, Error> {
    let mut model = load(&path)?;
    let mut opts = ice_setup(&mut model, a)?;
    opts.progress = Some(run_progress(a.quiet));
    let job::ice::IceAnalysis { run: r, comparison: cmp } = job::ice::analyse(&model, &mut opts, !a.no_linear)?;
    let load = opts.ice.or(model.ice).expect("checked in ice_setup");
    let simplified = rt::simplified_estimate(&model, &load, Some(&r));
    let peaks = rt::peak_table(&r);
    let mut text = header(&model);
    text += &rt::summary_text(&r, &load);
    text += "\n";
    text += &peaks.render();
    if let Some(c) = &cmp {
        text += "\n";
        text += &rt::comparison_table(c).render();
        for line in &c.explanation {
            text += line;
            text += "\n";
        }
    }
    if let Some(s) = &simplified {
        text += "\n";
        for line in &s.text {
            text += line;
            text += "\n";
        }
    }
    let doc = rt::ice_json(&model, &r, &load, cmp.as_ref(), simplified.as_ref());
    let mut files = Staged::default();
    if let Some(d) = dir {
        // the figures' runs are told as the folder's, as their plots are
        let in_dir = |source: crate::report::plot::PlotError| Error::Plot { path: d.display().to_string(), source };
        let figures = job::ice::figure_runs(&model, &r, &opts).map_err(|e| in_dir(e.into()))?;
        for (name, content) in rt::outputs(&model, &r, cmp.as_ref(), &figures).map_err(in_dir)? {
            files.add(d.join(name), content);
        }
        text += &format!("\nTime series, plots and index.html written to {}\n", d.display());
    }
    let draw = || rt::run_up_and_ice_svgs(&r).map(|s| rt::stacked(&s));
    finish_check(out, text, doc, Some(&peaks), Some(&draw), 0, None, files)
}

/// `--max-wall-time` [s], in (0, [`lim::MAX_WALL_TIME`]].
fn wall_time_arg(v: f64) -> Result<f64, Error> {
    if !(v > 0.0 && v <= lim::MAX_WALL_TIME) {
        return Err(InputError::argument(
            "--max-wall-time",
            format!("must lie in (0, {}] s, got {v}", lim::MAX_WALL_TIME),
        )
        .into());
    }
    Ok(v)
}

/// A spinner on stderr naming the phase of a long command (indicatif hides it when stderr is not a terminal).
/// Dropped on an error, it clears its line, so the error message stands alone.
fn phase_spinner(command: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new_spinner().with_finish(indicatif::ProgressFinish::AndClear);
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!("{command} {{spinner}} {{msg}} ({{elapsed}})"))
    {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(250));
    bar
}

/// A spinner on stderr showing a time-domain run's phase, simulated time and steps (hidden with `--quiet`; indicatif
/// hides it too when stderr is not a terminal).
fn run_progress(quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    if let Ok(style) = indicatif::ProgressStyle::with_template("ice {spinner} {msg} ({elapsed})") {
        bar.set_style(style);
    }
    // ticks from its own thread: a sign of life even while one step is slow
    bar.enable_steady_tick(std::time::Duration::from_millis(250));
    bar
}

fn ice_sweep(path: Option<PathBuf>, a: &IceSweepArgs, out: &OutputArgs) -> Result<Outcome, Error> {
    use crate::transient::CouplingChoice;
    use crate::transient::sweep::{SweepSpec, run_sweep_with};
    let model = load(&path)?;
    let params = model
        .ice_params
        .clone()
        .ok_or_else(|| InputError::key(&model.source, "ice", "missing: a sweep needs an [ice] section"))?;
    let IceSweepArgs { classes, cases, speed_factors, start_angles_deg, couplings, random, seed, shard, .. } =
        a.clone();
    for (option, len) in [
        ("--classes", classes.as_ref().map(Vec::len)),
        ("--cases", cases.as_ref().map(Vec::len)),
        ("--speed-factors", speed_factors.as_ref().map(Vec::len)),
        ("--start-angles-deg", start_angles_deg.as_ref().map(Vec::len)),
        ("--couplings", couplings.as_ref().map(Vec::len)),
    ] {
        if let Some(n) = len {
            lim::count(option, n, lim::MAX_SWEEP_LIST, "values")?;
        }
    }
    if random > lim::MAX_SWEEP_LIST {
        return Err(
            InputError::argument("--random", format!("must be at most {}, got {random}", lim::MAX_SWEEP_LIST)).into()
        );
    }
    let classes = match classes {
        Some(l) => l
            .iter()
            .map(|c| c.parse().map_err(|e: crate::ice::IceError| InputError::argument("--classes", e.to_string())))
            .collect::<Result<Vec<_>, _>>()?,
        None => vec![params.class],
    };
    let cases = cases.unwrap_or(vec![params.case]);
    for &k in &cases {
        let mut p = params.clone();
        p.case = k;
        model.ice_load(&p).map_err(|e| match e {
            InputError::Key { message, .. } => InputError::argument("--cases", message),
            other => other,
        })?;
    }
    let speed_factors = speed_factors.unwrap_or(vec![1.0]);
    for &s in &speed_factors {
        finite_arg("--speed-factors", s, f64::MIN_POSITIVE)?;
    }
    let start_angles_deg = start_angles_deg.unwrap_or(vec![0.0]);
    for &a in &start_angles_deg {
        // a phase: 0 … 360° covers every start; larger angles only lose precision in the phase arithmetic
        if !(a.is_finite() && (0.0..=360.0).contains(&a)) {
            return Err(
                InputError::argument("--start-angles-deg", format!("each must lie in 0 … 360 [deg], got {a}")).into()
            );
        }
    }
    let couplings: Vec<CouplingChoice> = couplings
        .unwrap_or(vec![CouplingArg::Hydraulic])
        .iter()
        .map(|c| match c {
            CouplingArg::Hydraulic => CouplingChoice::Hydraulic,
            CouplingArg::Linear => {
                CouplingChoice::Linear { reference_frequency: crate::transient::COUPLING_REF_DAMPING_FREQUENCY }
            }
        })
        .collect();
    let shard = match shard {
        None => (0, 1),
        Some(s) => {
            let bad = || InputError::argument("--shard", format!("must be I/N with 0 ≤ I < N, got `{s}`"));
            let (i, n) = s.split_once('/').ok_or_else(bad)?;
            let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
            if n == 0 || i >= n {
                return Err(bad().into());
            }
            (i, n)
        }
    };
    let total = classes.len() * cases.len() * speed_factors.len() * start_angles_deg.len() * couplings.len() + random;
    if total > lim::MAX_SWEEP_CASES {
        return Err(InputError::argument(
            "--classes × --cases × --speed-factors × --start-angles-deg × --couplings + --random",
            format!(
                "the sweep has {total} cases, above the bound of {} cases (each is a time-domain run); split the study \
                 into several sweeps",
                lim::MAX_SWEEP_CASES
            ),
        )
        .into());
    }
    let spec = SweepSpec { classes, cases, speed_factors, start_angles_deg, couplings, random, seed };
    let bar = if a.quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
    let base = TransientOptions {
        max_steps: lim::count("--max-steps", a.max_steps, lim::MAX_STEP_BUDGET, "steps")?,
        max_wall_time: wall_time_arg(a.max_wall_time)?,
        ..TransientOptions::default()
    };
    let result = run_sweep_with(&model, &spec, shard, &base, bar)?;
    let t = rt::sweep_table(&result);
    finish(out, t.render(), &result, Some(&t), None, 0)
}

fn ice_merge(files: &[PathBuf], out: &OutputArgs) -> Result<Outcome, Error> {
    use crate::transient::sweep::{SweepOutput, merge};
    if files.is_empty() {
        return Err(InputError::argument("FILES", "give the shard JSON files to merge").into());
    }
    let mut parts = Vec::new();
    for f in files {
        let file = f.display().to_string();
        let text = crate::input::read::read_text(f, crate::input::read::MAX_SHARD_FILE_BYTES)?;
        let part: SweepOutput = serde_json::from_str(&text)
            .map_err(|e| InputError::key(&file, "(document)", format!("not an ice-sweep JSON output: {e}")))?;
        parts.push(part);
    }
    if let Some(i) = parts.iter().position(|p| p.fingerprint != parts[0].fingerprint) {
        return Err(InputError::argument(
            "FILES",
            format!(
                "`{}` (fingerprint {}, model `{}`) and `{}` (fingerprint {}, model `{}`) are shards of different \
                 sweeps: another model, other sweep options or another torvib version",
                files[i].display(),
                parts[i].fingerprint,
                parts[i].model,
                files[0].display(),
                parts[0].fingerprint,
                parts[0].model
            ),
        )
        .into());
    }
    let merged = merge(&parts).map_err(|e| InputError::argument("FILES", e.to_string()))?;
    let t = rt::sweep_table(&merged);
    finish(out, t.render(), &merged, Some(&t), None, 0)
}

fn report(path: Option<PathBuf>, dir: &Path, quiet: bool) -> Result<Outcome, Error> {
    let model = load(&path)?;
    let bar = if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(4) };
    if let Ok(style) = indicatif::ProgressStyle::with_template("report {bar:30} {pos}/{len} {msg} ({elapsed})") {
        bar.set_style(style);
    }
    // a stage ends where the next begins: four steps, the last the rendering
    let progress = |stage: job::report::Stage| {
        if stage != job::report::Stage::Linear {
            bar.inc(1);
        }
        bar.set_message(stage.label());
    };
    let results = job::report::build(&model, &progress)?;
    bar.inc(1);
    bar.set_message("plots");
    let pages = crate::report::full::render(&results, &dir.display().to_string())?;
    bar.inc(1);
    bar.finish_and_clear();
    no_non_finite(&pages.doc)?;
    let mut files = Staged::default();
    files.add(dir.join("index.html"), pages.html);
    let json = serde_json::to_string_pretty(&pages.doc)
        .map_err(|e| Error::Output { path: dir.join("report.json").display().to_string(), reason: e.to_string() })?;
    files.add(dir.join("report.json"), json + "\n");
    files.commit(None)?;
    let text = pages.text + &format!("\nReport written to {} (index.html, report.json)\n", dir.display());
    Ok(Outcome { stdout: text, exit: 0, done: None, write_error: None })
}
