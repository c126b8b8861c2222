//! Issue 10, items 1 and 7: every count option bounded, every time-domain run budgeted, an ice sequence that
//! cannot begin or end stopped within seconds, `--rtol` in a sane range. Through the binary, each run under a hang
//! guard: a regression that hangs fails the test after [`GUARD`] instead of hanging CI. The numbers asserted are
//! the stated bounds (the library's constants) or physics, not copied from output.

mod common;

use common::{run_guarded, temp_file};
use std::process::Command;
use std::time::Duration;
use torvib::app::limits as lim;
use torvib::transient;

/// Longest a case may take before the guard kills it: far above what any of them needs (each ends within a
/// few seconds in release), far below a hang.
const GUARD: Duration = Duration::from_secs(60);

/// What a guarded run gave.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

/// Run torvib with `args`; kill it and fail the test if it has not ended within [`GUARD`].
fn guarded(args: &[&str]) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_torvib"));
    cmd.args(args);
    let r = run_guarded(cmd, GUARD).unwrap_or_else(|e| panic!("torvib {args:?}: {e}"));
    Run { code: r.code.unwrap_or(-1), stdout: r.stdout, stderr: r.stderr, elapsed: r.elapsed }
}

/// The run ended with `code` and a one-line error on stderr holding every needle.
fn assert_fails(args: &[&str], code: i32, needles: &[&str]) -> Run {
    let r = guarded(args);
    assert_eq!(r.code, code, "torvib {args:?}: stdout {} stderr {}", r.stdout, r.stderr);
    let line = r.stderr.trim_end();
    assert!(!line.contains('\n'), "not one line: {line}");
    assert!(line.starts_with("torvib: error: "), "{line}");
    for n in needles {
        assert!(line.contains(n), "`{n}` missing from: {line}");
    }
    assert!(!line.contains("panicked"), "{line}");
    r
}

/// `n` copies of `value`, comma separated.
fn list(value: &str, n: usize) -> String {
    vec![value; n].join(",")
}

/// The reference drive train with `edit` applied, written beside nothing: its coupling file by absolute path.
fn reference_with(name: &str, edit: impl Fn(String) -> String) -> String {
    let coupling = concat!(env!("CARGO_MANIFEST_DIR"), "/data/bc_110_10_45.toml");
    let text = torvib::model::REFERENCE_MODEL_TOML
        .replace("physical_model = \"bc_110_10_45.toml\"", &format!("physical_model = \"{coupling}\""));
    let edited = edit(text.clone());
    assert_ne!(edited, text, "the edit of {name} changed nothing");
    temp_file(name, &edited).to_str().unwrap().to_string()
}

// ---- counts -------------------------------------------------------------------------------------------------

#[test]
fn campbell_steps_are_bounded() {
    let over = (lim::MAX_SPEED_STEPS + 1).to_string();
    assert_fails(&["campbell", "--steps", &over], 2, &["--steps", &lim::MAX_SPEED_STEPS.to_string(), &over]);
    // the case: 7.8 GB in 15 s before
    let r = assert_fails(&["campbell", "--steps", "1000000000"], 2, &["--steps", "1000000000"]);
    assert!(r.elapsed < Duration::from_secs(5), "{:?}", r.elapsed);
    assert_fails(&["forced", "--steps", &over], 2, &["--steps", &lim::MAX_SPEED_STEPS.to_string()]);
}

#[test]
fn response_points_are_bounded() {
    let over = (lim::MAX_RESPONSE_POINTS + 1).to_string();
    assert_fails(
        &["response", "--input", "engine", "--output", "propeller", "--points", &over],
        2,
        &["--points", &lim::MAX_RESPONSE_POINTS.to_string(), &over],
    );
}

#[test]
fn mode_counts_are_bounded() {
    let over = (lim::MAX_MODE_COUNT + 1).to_string();
    for cmd in ["modes", "campbell"] {
        assert_fails(&[cmd, "--count", &over], 2, &["--count", &lim::MAX_MODE_COUNT.to_string(), &over]);
    }
}

#[test]
fn campbell_order_lines_are_bounded() {
    let orders = list("4", lim::MAX_ORDER_LINES + 1);
    assert_fails(
        &["campbell", "--orders", &orders],
        2,
        &["--orders", &lim::MAX_ORDER_LINES.to_string(), &(lim::MAX_ORDER_LINES + 1).to_string()],
    );
}

#[test]
fn coupling_frequency_counts_are_bounded() {
    // ω0 of the bundled coupling is ≈ 69 rad/s: 100 rad/s lies inside the catalogue's range
    let rig = list("100", lim::MAX_RIG_FREQUENCIES + 1);
    let bound = lim::MAX_RIG_FREQUENCIES.to_string();
    assert_fails(&["rig", "--omega-rad-s", &rig], 2, &["--omega-rad-s", &bound]);
    assert_fails(&["calibrate", "--omega-rad-s", &rig], 2, &["--omega-rad-s", &bound]);
    // the rig runs of an amplitude table: amplitudes × frequencies
    let amps = list("0.1", 11);
    let w = list("100", lim::MAX_RIG_RUNS / 10);
    assert_fails(
        &["rig", "--amplitudes", &amps, "--omega-rad-s", &w],
        2,
        &["--amplitudes", &lim::MAX_RIG_RUNS.to_string()],
    );
    // the catalogue's closed forms: more values than one argument may hold (128 KiB), so repeated options
    let n = lim::MAX_CATALOGUE_FREQUENCIES + 1;
    let chunk = list("100", n / 5);
    let rest = list("100", n - 4 * (n / 5));
    let args = [
        "catalogue",
        "--omega-rad-s",
        &chunk,
        "--omega-rad-s",
        &chunk,
        "--omega-rad-s",
        &chunk,
        "--omega-rad-s",
        &chunk,
        "--omega-rad-s",
        &rest,
    ];
    assert_fails(&args, 2, &["--omega-rad-s", &lim::MAX_CATALOGUE_FREQUENCIES.to_string(), &n.to_string()]);
}

#[test]
fn coupling_cells_are_bounded() {
    let over = (lim::MAX_CELLS + 1).to_string();
    for cmd in [&["rig", "--cells", &over][..], &["ice", "--cells", &over][..]] {
        assert_fails(cmd, 2, &["--cells", &lim::MAX_CELLS.to_string(), &over]);
    }
}

#[test]
fn ice_sweep_lists_random_cases_and_total_cases_are_bounded() {
    let n = lim::MAX_SWEEP_LIST + 1;
    let bound = lim::MAX_SWEEP_LIST.to_string();
    for (option, value) in [
        ("--start-angles-deg", list("0", n)),
        ("--speed-factors", list("1", n)),
        ("--cases", list("1", n)),
        ("--classes", list("IA", n)),
        ("--couplings", list("linear", n)),
    ] {
        assert_fails(&["ice-sweep", option, &value], 2, &[option, &bound, &n.to_string()]);
    }
    assert_fails(&["ice-sweep", "--random", &n.to_string()], 2, &["--random", &bound]);
    // every list within its bound, their product above the bound on cases
    let per = lim::MAX_SWEEP_CASES / lim::MAX_SWEEP_LIST + 1;
    let total = per * lim::MAX_SWEEP_LIST;
    assert!(total > lim::MAX_SWEEP_CASES);
    let angles = list("0", per);
    let speeds = list("1", lim::MAX_SWEEP_LIST);
    assert_fails(
        &["ice-sweep", "--start-angles-deg", &angles, "--speed-factors", &speeds],
        2,
        &[&total.to_string(), &lim::MAX_SWEEP_CASES.to_string()],
    );
}

// ---- ice sequences that cannot begin or end --------------------------------------------------------------------

#[test]
fn a_start_angle_beyond_one_revolution_is_refused_at_once() {
    // the case ran without end: a phase is a propeller angle within one revolution
    let r = assert_fails(&["ice-sweep", "--start-angles-deg", "1e308"], 2, &["--start-angles-deg", "360", "1e308"]);
    assert!(r.elapsed < Duration::from_secs(5), "{:?}", r.elapsed);
    assert_fails(&["ice-sweep", "--start-angles-deg=-1"], 2, &["--start-angles-deg", "360"]);
}

#[test]
fn an_ice_section_without_a_start_names_both_keys() {
    let path = reference_with("no_start.toml", |t| t.replace("start_time = 6.0", ""));
    for cmd in ["ice", "ice-sweep", "modes"] {
        let r = assert_fails(&[cmd, &path], 2, &["ice.start_time", "start_angle_deg", "required"]);
        assert!(r.elapsed < Duration::from_secs(5), "{:?}", r.elapsed);
    }
}

#[test]
fn an_engine_at_rest_is_refused_before_any_integration() {
    // start_time = 0 with a set-point of 0 rpm: the propeller never turns, the sequence cannot begin
    let path = reference_with("at_rest.toml", |t| {
        t.replace("start_time = 6.0", "start_time = 0.0")
            .replace("speed_schedule = [[0.0, 75.0], [2.5, 150.0]]", "speed_schedule = [[0.0, 0.0]]")
    });
    let r = assert_fails(&["ice", &path], 2, &["engine.speed_schedule", "0 rpm", "cannot begin"]);
    assert!(r.elapsed < Duration::from_secs(5), "{:?}", r.elapsed);
}

#[test]
fn an_earliest_start_at_rest_waits_for_the_settled_run_up_and_ends() {
    // start_time = 0: the engine is at rest then, but the contact comes only once the run-up has settled, at
    // full speed; the run ends (before: over 590 s with no output)
    let path = reference_with("start_0.toml", |t| t.replace("start_time = 6.0", "start_time = 0.0"));
    let r = guarded(&["ice", &path, "--coupling", "linear", "--no-linear", "--json", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let first = doc["ice_start"]["first_contact_s"].as_f64().unwrap();
    // the schedule reaches full speed at 2.5 s, and settling takes at least one propeller revolution beyond
    assert!(first > 2.5, "first contact at {first} s");
    assert!(first >= doc["ice_start"]["settled_at_s"].as_f64().unwrap());
}

#[test]
fn an_ice_sequence_that_stalls_the_propeller_ends_with_the_reason() {
    // an engine limited to 20 kN·m against ≈ 382 kN·m of propeller load at the bollard speed: the run-up settles
    // at a crawl, and the ice then holds the propeller; the run stops SEQUENCE_SLOWDOWN× the sequence's
    // duration after the first contact
    let path = reference_with("weak.toml", |t| {
        t.replace("speed_schedule = [[0.0, 75.0]", "torque_limit = 20.0e3\nspeed_schedule = [[0.0, 75.0]")
    });
    let r = assert_fails(
        &["ice", &path, "--coupling", "linear", "--no-linear", "--quiet"],
        1,
        &["cannot end", &format!("{}×", transient::SEQUENCE_SLOWDOWN), "solver statistics", "steps"],
    );
    assert!(r.elapsed < Duration::from_secs(30), "{:?}", r.elapsed);
}

#[test]
fn simulated_times_beyond_their_stated_limits_are_refused() {
    let after = (transient::MAX_AFTER_ICE * 2.0).to_string();
    assert_fails(&["ice", "--after", &after], 2, &["--after", &transient::MAX_AFTER_ICE.to_string()]);
    let settle = (transient::MAX_SETTLING_TIME * 2.0).to_string();
    assert_fails(
        &["ice", "--max-settling-time", &settle],
        2,
        &["--max-settling-time", &transient::MAX_SETTLING_TIME.to_string()],
    );
    let late = format!("start_time = {}", transient::MAX_START_TIME * 2.0);
    let path = reference_with("late.toml", |t| t.replace("start_time = 6.0", &late));
    assert_fails(&["ice", &path], 2, &["ice.start_time", &transient::MAX_START_TIME.to_string()]);
    // the stated limits fit within the run's limit of simulated time
    const {
        assert!(
            transient::MAX_START_TIME + transient::MAX_SETTLING_TIME + transient::MAX_AFTER_ICE
                < transient::MAX_SIMULATED_TIME
        )
    };
}

// ---- the integrator ---------------------------------------------------------------------------------------------

#[test]
fn rtol_outside_its_range_is_refused_naming_the_bound() {
    let floor = format!("{:e}", lim::MIN_RTOL_HYDRAULIC);
    // the case ran 340 s with no sign of life
    let r = assert_fails(&["ice", "--rtol", "1e-12"], 2, &["--rtol", &floor, "1e-12"]);
    assert!(r.elapsed < Duration::from_secs(5), "{:?}", r.elapsed);
    assert_fails(&["ice", "--coupling", "linear", "--rtol", "1e-12"], 2, &["--rtol", &format!("{:e}", lim::MIN_RTOL)]);
    assert_fails(&["ice", "--rtol", "0.5"], 2, &["--rtol", &format!("{:e}", lim::MAX_RTOL)]);
    for cmd in ["rig", "calibrate"] {
        assert_fails(&[cmd, "--rtol", "1e-12"], 2, &["--rtol", &format!("{:e}", lim::MIN_RTOL)]);
    }
}

#[test]
fn a_spent_step_budget_exits_1_with_the_solver_statistics() {
    // the reference case needs ≈ 10 000 steps: 1 000 is spent during the run-up
    let r = assert_fails(
        &["ice", "--max-steps", "1000", "--quiet"],
        1,
        &["step budget spent", "1000 step attempts", "solver statistics", "1001 steps", "Jacobians"],
    );
    assert!(r.elapsed < Duration::from_secs(10), "{:?}", r.elapsed);
    assert_fails(
        &["ice-sweep", "--max-steps", "500", "--quiet"],
        1,
        &["sweep case 0", "step budget spent", "500 step attempts", "solver statistics"],
    );
    let over = (lim::MAX_STEP_BUDGET + 1).to_string();
    assert_fails(&["ice", "--max-steps", &over], 2, &["--max-steps", &lim::MAX_STEP_BUDGET.to_string()]);
    assert_fails(&["ice", "--max-steps", "0"], 2, &["--max-steps"]);
}

#[test]
fn a_spent_wall_clock_budget_exits_1_with_the_solver_statistics() {
    let r = assert_fails(
        &["ice", "--max-wall-time", "0.2", "--quiet"],
        1,
        &["wall-clock budget spent", "of 0.2 s", "solver statistics", "Jacobians"],
    );
    // checked before every step attempt: it ends a step after the budget, plus the loading
    assert!(r.elapsed < Duration::from_secs(10), "{:?}", r.elapsed);
    assert_fails(&["ice-sweep", "--max-wall-time", "0.1", "--quiet"], 1, &["wall-clock budget spent"]);
    let over = (lim::MAX_WALL_TIME * 2.0).to_string();
    assert_fails(&["ice", "--max-wall-time", &over], 2, &["--max-wall-time", &lim::MAX_WALL_TIME.to_string()]);
    assert_fails(&["ice", "--max-wall-time", "0"], 2, &["--max-wall-time"]);
}

#[test]
fn no_progress_display_reaches_a_stderr_that_is_not_a_terminal() {
    // stderr is a pipe here: the spinner hides itself, and --quiet hides it anyway; no control characters
    for extra in [&[][..], &["--quiet"][..]] {
        let mut args = vec!["ice", "--coupling", "linear", "--no-linear"];
        args.extend_from_slice(extra);
        let r = guarded(&args);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert!(!r.stderr.contains('\r') && !r.stderr.contains('\u{1b}'), "{:?}", r.stderr);
    }
}

// ---- the library's budgets, for the runs the CLI does not expose ---------------------------------------------

#[test]
fn every_time_domain_run_has_budgets_by_default() {
    let t = transient::TransientOptions::default();
    assert_eq!((t.max_steps, t.max_wall_time), (transient::DEFAULT_MAX_STEPS, transient::DEFAULT_MAX_WALL_TIME));
    let r = torvib::coupling::hydraulic::rig::RigOptions::default();
    assert_eq!(
        (r.max_steps, r.max_wall_time),
        (
            torvib::coupling::hydraulic::rig::DEFAULT_RIG_MAX_STEPS,
            torvib::coupling::hydraulic::rig::DEFAULT_RIG_MAX_WALL_TIME
        )
    );
    // a rig run (rig, calibrate, studies) with its budget spent: the statistics in the error
    let c = torvib::coupling::hydraulic::bc_110();
    let opts = torvib::coupling::hydraulic::rig::RigOptions { max_steps: 200, ..Default::default() };
    let e = torvib::coupling::hydraulic::rig::run_point(&c, 69.0, &opts).unwrap_err().to_string();
    assert!(e.contains("step budget spent") && e.contains("200 step attempts") && e.contains("201 steps"), "{e}");
    let opts = torvib::coupling::hydraulic::rig::RigOptions { max_wall_time: 1e-3, ..Default::default() };
    let e = torvib::coupling::hydraulic::rig::run_point(&c, 69.0, &opts).unwrap_err().to_string();
    assert!(e.contains("wall-clock budget spent") && e.contains("solver statistics"), "{e}");
}
