//! One regression test per defect kind of issue 10, through the binary: strict reading, short numbers, file
//! kinds and sizes, the output contract (checked paths, no partial files, inputs never replaced, stdout errors,
//! PASS told apart from FAIL), singular points and overflow, and shard fingerprints.

mod common;

use common::{temp_file, torvib, two_inertia};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_torvib"))
}

/// A fresh empty folder for one test.
fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("torvib-reliability-{}-{name}", std::process::id()));
    drop(std::fs::remove_dir_all(&dir));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// Exit 2 with one stderr line holding every needle, nothing on stdout, no panic.
fn assert_input_error(args: &[&str], needles: &[&str]) -> String {
    let (code, out, err) = torvib(args);
    assert_eq!(code, 2, "{args:?}: exit {code}, stdout {out}, stderr {err}");
    assert!(out.is_empty(), "{args:?}: stdout {out}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` missing from: {err}");
    }
    err
}

/// The longest run of decimal digits in `s`.
fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0)
}

const FREE: &str = "name = 'free'\n[[inertia]]\nname = 'a'\ninertia = 10.0\n[[inertia]]\nname = 'b'\ninertia = 20.0\n\
    [[shaft]]\nname = 's'\nfrom = 'a'\nto = 'b'\nstiffness = 1.0e6\ndamping = 10.0\n";

// ---- 3. strict file reading ----

#[test]
fn a_sequence_where_a_table_belongs_is_refused_instead_of_bound_by_position() {
    let m = temp_file(
        "positional.toml",
        "name = 'p'\ninertia = [['engine', 9000.0, 730.0], ['prop', 16000.0, 0.0]]\n\
         shaft = [['s', 'engine', 'prop', 1.0e8, 0.0]]\n",
    );
    assert_input_error(&["modes", m.to_str().unwrap()], &["positional.toml", "inertia", "expected a table"]);
}

#[test]
fn a_wrong_type_inside_a_coupling_names_the_innermost_key() {
    let text = two_inertia(
        10.0,
        20.0,
        1e6,
        0.0,
        "[[coupling]]\nname = 'c'\nkind = 'linear'\nfrom = 'a'\nto = 'b'\nstiffness = 'x'\n",
    );
    let m = temp_file("coupling_type.toml", &text);
    assert_input_error(&["modes", m.to_str().unwrap()], &["coupling[0].stiffness"]);
    // a key of another kind of coupling is unknown here, and named as such
    let text = two_inertia(
        10.0,
        20.0,
        1e6,
        0.0,
        "[[coupling]]\nname = 'c'\nkind = 'linear'\nfrom = 'a'\nto = 'b'\nstiffness = 1e6\n\
         characteristic_frequency = 690.0\n",
    );
    let m = temp_file("coupling_other_kind.toml", &text);
    assert_input_error(&["modes", m.to_str().unwrap()], &["coupling[0]", "characteristic_frequency"]);
}

#[test]
fn numbers_in_messages_are_short() {
    // the smallest normal double as a bound, and a 300-digit input
    // a bound computed from the coupling (1e-3·ω0 with ω0 = 690 rad/s) prints as 0.69, not 0.6900000000000001
    assert_input_error(&["catalogue", "--omega-rad-s", "0.1"], &["--omega-rad-s", "0.69 … 13800 rad/s"]);
    let err = assert_input_error(&["ice-sweep", "--speed-factors", "0"], &["--speed-factors"]);
    assert!(longest_digit_run(&err) <= 17, "long number in: {err}");
    let tiny = format!("0.{}1", "0".repeat(299));
    let m = temp_file(
        "tiny.toml",
        &two_inertia(10.0, 20.0, 1e6, 0.0, "").replace("inertia = 10", &format!("inertia = {tiny}")),
    );
    let err = assert_input_error(&["modes", m.to_str().unwrap()], &["inertia[0].inertia", "1e-300"]);
    assert!(longest_digit_run(&err) <= 17, "long number in: {err}");
}

#[test]
fn a_physical_model_path_says_how_it_is_resolved_and_what_was_found() {
    let dir = fresh_dir("physical");
    let coupling = "[[coupling]]\nname = 'c'\nkind = 'catalogue'\nfrom = 'a'\nto = 'b'\nstatic_stiffness = 4.7e6\n\
        characteristic_frequency = 690.0\nnominal_torque = 218e3\ninner_inertia = 1.0\nouter_inertia = 1.0\n";
    let missing = dir.join("missing.toml");
    std::fs::write(
        &missing,
        two_inertia(10.0, 20.0, 1e6, 0.0, &format!("{coupling}physical_model = 'nowhere.toml'\n")),
    )
    .unwrap();
    assert_input_error(&["modes", missing.to_str().unwrap()], &["physical_model", "nowhere.toml", "relative to"]);
    let itself = dir.join("itself.toml");
    std::fs::write(&itself, two_inertia(10.0, 20.0, 1e6, 0.0, &format!("{coupling}physical_model = 'itself.toml'\n")))
        .unwrap();
    assert_input_error(&["modes", itself.to_str().unwrap()], &["physical_model", "model file itself"]);
    let folder = dir.join("folder.toml");
    std::fs::write(&folder, two_inertia(10.0, 20.0, 1e6, 0.0, &format!("{coupling}physical_model = '.'\n"))).unwrap();
    assert_input_error(&["modes", folder.to_str().unwrap()], &["physical_model"]);
}

// ---- 1. bounds on what is read ----

#[test]
fn only_regular_files_under_the_size_limit_are_read_as_models() {
    assert_input_error(&["modes", "/dev/zero"], &["/dev/zero", "not a regular file"]);
    let dir = fresh_dir("kinds");
    assert_input_error(&["modes", dir.to_str().unwrap()], &["is a directory"]);
    // a sparse file beyond the 160 MiB limit of a model file is refused by its size, before any byte is read
    let big = dir.join("big.toml");
    std::fs::File::create(&big).unwrap().set_len((160 << 20) + 1).unwrap();
    assert_input_error(&["modes", big.to_str().unwrap()], &["big.toml", "160.0 MiB (167772161 bytes)", "160.0 MiB"]);
    // one above the 64 MiB limit of a document read whole, not in [[inertia]]/[[shaft]] pieces, is refused too
    std::fs::File::create(&big).unwrap().set_len((64 << 20) + 1).unwrap();
    assert_input_error(&["modes", big.to_str().unwrap()], &["big.toml", "64.0 MiB", "read as one document"]);
    assert_input_error(&["ice-merge", big.to_str().unwrap()], &["big.toml"]);
}

// ---- 2. no non-finite number reaches the output ----

#[test]
fn an_input_that_would_overflow_is_refused_naming_its_key() {
    // (written in exponent form: `{}` of 1e300 is a 301-digit TOML integer)
    let m = temp_file("overflow.toml", &FREE.replace("inertia = 10.0", "inertia = 1e-300"));
    assert_input_error(&["modes", m.to_str().unwrap()], &["overflow.toml", "inertia[0].inertia", "1e-300"]);
    let m = temp_file("overflow_j.toml", &FREE.replace("inertia = 20.0", "inertia = 1e300"));
    assert_input_error(&["modes", m.to_str().unwrap()], &["inertia[1].inertia", "1e300"]);
    let m = temp_file("overflow_k.toml", &FREE.replace("stiffness = 1.0e6", "stiffness = 1e300"));
    assert_input_error(&["modes", m.to_str().unwrap()], &["shaft[0].stiffness"]);
    assert_input_error(&["catalogue", "--omega-rad-s", "1e308"], &["--omega-rad-s"]);
    assert_input_error(&["modes", "--speed-rpm", "1e300"], &["--speed-rpm"]);
}

#[test]
fn singular_points_of_a_free_train_are_excluded_with_a_note() {
    let m = temp_file("free_response.toml", FREE);
    let p = m.to_str().unwrap();
    let (code, out, err) =
        torvib(&["response", p, "--input", "a", "--output", "b", "--from-hz", "0", "--to-hz", "10", "--points", "11"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("excluded") && out.contains("excluded"), "no note: {err} / {out}");
    let (code, out, err) = torvib(&[
        "response",
        p,
        "--input",
        "a",
        "--output",
        "b",
        "--from-hz",
        "0",
        "--to-hz",
        "10",
        "--points",
        "11",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = doc["frequency_hz"].as_array().expect("frequency_hz");
    assert_eq!(f.len(), 10, "the 0 Hz point is left out, the other ten stay");
    assert!(f.iter().all(|x| x.as_f64().unwrap() > 0.0));
    // only the singular point asked for: nothing left to compute is bad input
    assert_input_error(
        &["response", p, "--input", "a", "--output", "b", "--from-hz", "0", "--to-hz", "0", "--points", "1"],
        &["--to-hz", "singular"],
    );
    let forced =
        temp_file("free_forced.toml", &format!("{FREE}[[excitation]]\nnode = 'a'\norder = 1.0\namplitude = 1000.0\n"));
    let (code, out, err) =
        torvib(&["forced", forced.to_str().unwrap(), "--from-rpm", "0", "--to-rpm", "100", "--steps", "11"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("excluded") && out.contains("excluded"), "no note: {err} / {out}");
}

#[test]
fn forced_without_excitations_names_the_key() {
    let m = temp_file("no_excitation.toml", FREE);
    assert_input_error(&["forced", m.to_str().unwrap()], &["no_excitation.toml", "excitation"]);
}

// ---- 4. output contract ----

#[test]
fn csv_and_plot_are_offered_only_where_they_work() {
    let (_, help, _) = torvib(&["beam", "--help"]);
    assert!(!help.contains("--csv") && !help.contains("--plot"), "{help}");
    let (code, _, err) = torvib(&["beam", "--csv", "x.csv"]);
    assert_eq!(code, 2, "{err}");
    for cmd in ["coupling", "ice-sweep", "ice-merge"] {
        let (_, help, _) = torvib(&[cmd, "--help"]);
        assert!(!help.contains("--plot"), "{cmd}: {help}");
    }
}

#[test]
fn output_paths_are_checked_before_the_computation() {
    let dir = fresh_dir("checked");
    let blocker = dir.join("blocker");
    std::fs::write(&blocker, "a file where a folder is needed").unwrap();
    let target = blocker.join("out.csv");
    // `ice` would run for seconds before writing; the bad path ends it first
    let err = assert_input_error(&["ice", "--csv", target.to_str().unwrap()], &["--csv", "not a folder"]);
    assert!(!err.contains("ice run"), "{err}");
    assert_input_error(&["modes", "--csv", dir.to_str().unwrap()], &["--csv", "is a folder"]);
    assert_eq!(listing(&dir), vec!["blocker"]);
}

#[test]
fn the_input_model_is_never_overwritten() {
    let dir = fresh_dir("input");
    let m = dir.join("model.toml");
    std::fs::write(&m, FREE).unwrap();
    let p = m.to_str().unwrap();
    assert_input_error(&["modes", p, "--csv", p], &["--csv", "input"]);
    // the same file through a symbolic link and a longer path
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&m, &link).unwrap();
    assert_input_error(&["modes", p, "--csv", link.to_str().unwrap()], &["--csv", "input"]);
    let dotted = dir.join(".").join("model.toml");
    assert_input_error(&["modes", p, "--plot", dotted.to_str().unwrap()], &["--plot", "input"]);
    assert_eq!(std::fs::read_to_string(&m).unwrap(), FREE);
}

#[test]
fn a_failed_write_leaves_no_partial_file_behind() {
    let dir = fresh_dir("partial");
    let csv = dir.join("modes.csv");
    // the CSV is staged, the plot's device refuses the bytes: neither file appears, no temporary is left
    let (code, out, err) = torvib(&["modes", "--csv", csv.to_str().unwrap(), "--plot", "/dev/full"]);
    assert_eq!(code, 1, "{out} {err}");
    assert!(err.contains("none of the command's files were written"), "{err}");
    assert!(listing(&dir).is_empty(), "left behind: {:?}", listing(&dir));
    // and an existing file keeps its old content
    std::fs::write(&csv, "old\n").unwrap();
    let (code, _, _) = torvib(&["modes", "--csv", csv.to_str().unwrap(), "--plot", "/dev/full"]);
    assert_eq!(code, 1);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "old\n");
    assert_eq!(listing(&dir), vec!["modes.csv"]);
    let (code, _, err) = torvib(&["modes", "--csv", csv.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&csv).unwrap().contains("frequency"));
}

#[test]
fn a_pass_verdict_with_a_failed_write_is_told_apart_from_a_fail() {
    // blade order 4 at 150 rpm: 62.8 rad/s; a two-inertia train (1 + 1 kg·m²) with its mode at 3× that passes
    let blade = 4.0 * 150.0 * std::f64::consts::PI / 30.0;
    let operating = "[operating]\nrated_speed_rpm = 150.0\nmin_speed_rpm = 60.0\nmax_speed_rpm = 150.0\nblades = 4\n\
        speed_node = 'b'\n";
    // ω_n² = k (1/J₁ + 1/J₂) = 2k
    let passes = temp_file("passes_margin.toml", &two_inertia(1.0, 1.0, (3.0 * blade).powi(2) / 2.0, 0.0, operating));
    let p = passes.to_str().unwrap();
    let (code, out, err) = torvib(&["margin", p]);
    assert_eq!(code, 0, "{out} {err}");
    assert!(out.contains("PASS"), "{out}");
    let (code, out, err) = torvib(&["margin", p, "--csv", "/dev/full"]);
    assert_eq!(code, 1, "{out} {err}");
    assert!(err.contains("torvib: error:") && err.contains("verdict PASS"), "{err}");
    // a FAIL verdict (the mode at the blade frequency at rated speed): exit 1 as well, but no error line, and the
    // verdict on stdout
    let fails = temp_file("fails_margin.toml", &two_inertia(1.0, 1.0, blade.powi(2) / 2.0, 0.0, operating));
    let (code, out, err) = torvib(&["margin", fails.to_str().unwrap()]);
    assert_eq!(code, 1, "{out} {err}");
    assert!(out.contains("FAIL") && !err.contains("torvib: error:"), "{out} / {err}");
}

#[test]
fn a_stdout_write_error_exits_1_and_a_closed_pipe_ends_quietly() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = bin().args(["modes"]).stdout(full).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("stdout"), "{err}");
    // the reader goes away before the output is written (a large output, so the pipe fills)
    let mut child = bin()
        .args(["response", "--input", "engine", "--output", "propeller", "--points", "50000", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("error"), "{err}");
}

// ---- 5. shard fingerprints ----

#[test]
fn shards_of_two_models_that_share_a_name_are_not_merged() {
    let dir = fresh_dir("shards");
    let a = dir.join("a.toml");
    let b = dir.join("b.toml");
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/reference_drive_train.toml")).unwrap();
    let coupling = concat!(env!("CARGO_MANIFEST_DIR"), "/data/bc_110_10_45.toml");
    let text = text.replace("physical_model = \"bc_110_10_45.toml\"", &format!("physical_model = \"{coupling}\""));
    std::fs::write(&a, &text).unwrap();
    // the same name, one inertia 1 % larger
    let changed = text.replace("inertia = 16000.0", "inertia = 16160.0");
    assert_ne!(changed, text);
    std::fs::write(&b, changed).unwrap();
    let shard = |model: &Path, s: &str, out: &Path| {
        let o = bin()
            .args(["ice-sweep", model.to_str().unwrap(), "--cases", "1,2", "--shard", s, "--json"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::write(out, o.stdout).unwrap();
    };
    let (pa, pb) = (dir.join("a0.json"), dir.join("b1.json"));
    shard(&a, "0/2", &pa);
    shard(&b, "1/2", &pb);
    assert_input_error(&["ice-merge", pa.to_str().unwrap(), pb.to_str().unwrap()], &["fingerprint", "b1.json"]);
}
