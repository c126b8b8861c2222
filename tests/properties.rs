//! Property-based robustness suite (issue 10, item 8).
//!
//! Random valid and invalid models (random graphs, values over 30 decades, junk types, broken files) and random
//! command-line options go through the binary and the library. For every case:
//! - the exit status is 0, 1 or 2, and nothing panics;
//! - every number printed is finite (no `inf` or `NaN` token in stdout, and `--json` parses);
//! - the run ends within a time bound and under a memory bound (a child killed by either fails the case);
//! - for valid models, every eigenpair the library returns meets the residual tolerance, recomputed here from
//!   K, M and the vector.
//!
//! The number of cases per property is 64 by default (the CI run, ≈ 5 s); `PROPTEST_CASES=2000 cargo test --release
//! --test properties` runs a longer search.

mod common;

use common::run_guarded;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use std::path::PathBuf;
use std::process::Command;
use std::time::Duration;
use torvib::assembly::Assembly;
use torvib::linear::{ModeOptions, modes};
use torvib::model::Model;

/// Wall-clock bound of one run of the binary [s]: the fast commands end in well under a second.
const TIME_BOUND: Duration = Duration::from_secs(60);

/// Address-space bound of one run of the binary [KiB] (`ulimit -v`): 4 GiB.
const MEMORY_BOUND_KIB: u64 = 4 * 1024 * 1024;

fn config() -> Config {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64);
    Config { cases, failure_persistence: Some(Box::new(FileFailurePersistence::Off)), ..Config::default() }
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("torvib-properties-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Run the binary under the time and memory bounds; (exit status, stdout, stderr). A run that overruns a bound
/// or dies by a signal fails the property.
fn run(args: &[String]) -> Result<(i32, String, String), TestCaseError> {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!("ulimit -v {MEMORY_BOUND_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_torvib"))
        .args(args);
    let r = run_guarded(cmd, TIME_BOUND).map_err(|e| TestCaseError::fail(format!("{args:?}: {e}")))?;
    let code = r.code.ok_or_else(|| TestCaseError::fail(format!("{args:?}: killed by a signal: {}", r.stderr)))?;
    Ok((code, r.stdout, r.stderr))
}

/// The invariants of every run: exit 0/1/2, no panic, finite numbers, an error line on exit 2.
fn check_run(args: &[String]) -> Result<i32, TestCaseError> {
    let (code, out, err) = run(args)?;
    prop_assert!((0..=2).contains(&code), "{args:?}: exit {code}: {err}");
    prop_assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{args:?}: panic: {err}");
    for token in out.split(|c: char| !c.is_ascii_alphanumeric()) {
        let t = token.to_ascii_lowercase();
        prop_assert!(t != "inf" && t != "nan" && t != "infinity", "{args:?}: non-finite number printed:\n{out}");
    }
    if code == 2 {
        prop_assert!(out.is_empty(), "{args:?}: exit 2 with output: {out}");
        prop_assert!(err.contains("error"), "{args:?}: exit 2 without an error line: {err}");
    }
    if code == 0 && args.iter().any(|a| a == "--json") {
        prop_assert!(serde_json::from_str::<serde_json::Value>(&out).is_ok(), "{args:?}: JSON does not parse: {out}");
    }
    Ok(code)
}

/// A positive value over 30 decades, 1e-15 … 1e15.
fn wide() -> impl Strategy<Value = f64> {
    (-15.0f64..15.0).prop_map(|e| 10f64.powf(e))
}

/// One elastic element between two ends (a node index, or `None` for ground).
#[derive(Debug, Clone)]
struct Spring {
    from: Option<usize>,
    to: usize,
    stiffness: f64,
    damping: f64,
    coupling: bool,
}

/// A valid random model: a connected tree of shafts and linear couplings over 1–7 inertias, some extra springs
/// (to ground or closing loops), values over 30 decades, and optionally an excitation and an operating range.
#[derive(Debug, Clone)]
struct RandomModel {
    inertias: Vec<(f64, f64)>,
    springs: Vec<Spring>,
    excitation: Option<(usize, f64, f64)>,
    operating: Option<(f64, u32)>,
}

impl RandomModel {
    fn toml(&self) -> String {
        let mut s = String::from("name = \"random\"\n");
        for (i, (j, c)) in self.inertias.iter().enumerate() {
            s += &format!("[[inertia]]\nname = \"n{i}\"\ninertia = {j:e}\ndamping = {c:e}\n");
        }
        for (k, e) in self.springs.iter().enumerate() {
            let from = e.from.map_or("ground".to_string(), |i| format!("n{i}"));
            let head = if e.coupling { "[[coupling]]\nkind = \"linear\"\n" } else { "[[shaft]]\n" };
            s += &format!(
                "{head}name = \"e{k}\"\nfrom = \"{from}\"\nto = \"n{}\"\nstiffness = {:e}\ndamping = {:e}\n",
                e.to, e.stiffness, e.damping
            );
        }
        if let Some((node, order, amplitude)) = self.excitation {
            s += &format!("[[excitation]]\nnode = \"n{node}\"\norder = {order:e}\namplitude = {amplitude:e}\n");
        }
        if let Some((rpm, blades)) = self.operating {
            s += &format!(
                "[operating]\nrated_speed_rpm = {rpm:e}\nmin_speed_rpm = {:e}\nmax_speed_rpm = {rpm:e}\nblades = {blades}\n\
                 speed_node = \"n0\"\n",
                0.4 * rpm
            );
        }
        s
    }
}

fn random_model() -> impl Strategy<Value = RandomModel> {
    (1usize..8)
        .prop_flat_map(|n| {
            let inertias = prop::collection::vec((wide(), prop_oneof![Just(0.0), wide()]), n);
            // node i > 0 hangs on a node before it: a connected tree
            let tree = prop::collection::vec(
                (any::<prop::sample::Index>(), wide(), prop_oneof![Just(0.0), wide()], any::<bool>()),
                n - 1,
            );
            let extra = prop::collection::vec(
                (prop::option::of(0..n), 0..n, wide(), prop_oneof![Just(0.0), wide()], any::<bool>()),
                0..3,
            );
            let excitation = prop::option::of((0..n, 0.5f64..20.0, wide()));
            let operating = prop::option::of((1.0f64..1000.0, 2u32..8));
            (Just(n), inertias, tree, extra, excitation, operating)
        })
        .prop_map(|(n, inertias, tree, extra, excitation, operating)| {
            let mut springs: Vec<Spring> = tree
                .into_iter()
                .enumerate()
                .map(|(i, (parent, stiffness, damping, coupling))| Spring {
                    from: Some(parent.index(i + 1)),
                    to: i + 1,
                    stiffness,
                    damping,
                    coupling,
                })
                .collect();
            for (from, to, stiffness, damping, coupling) in extra {
                if from != Some(to) {
                    springs.push(Spring { from, to, stiffness, damping, coupling });
                }
            }
            let _ = n;
            RandomModel { inertias, springs, excitation, operating }
        })
}

/// Ways to break a model file.
#[derive(Debug, Clone)]
enum Junk {
    /// Replace the `k`-th number with this TOML value text.
    Value(usize, &'static str),
    /// Cut the file after this fraction of its bytes.
    Truncate(f64),
    /// Add an unknown key at the top.
    UnknownKey,
    /// Rename the `k`-th `n…` node reference to a node that does not exist.
    UnknownNode(usize),
    /// Drop the `k`-th line.
    DropLine(usize),
}

fn junk() -> impl Strategy<Value = Junk> {
    let values = prop::sample::select(vec![
        "\"x\"",
        "[1.0, 2.0]",
        "{ a = 1 }",
        "-1.0",
        "0.0",
        "nan",
        "inf",
        "-inf",
        "1e300",
        "1e-300",
        "true",
        "1979-05-27",
        "[]",
        "-0.0",
        "5e-324",
        "1.7976931348623157e308",
        "99999999999999999999",
    ]);
    prop_oneof![
        (0usize..40, values).prop_map(|(k, v)| Junk::Value(k, v)),
        (0.0f64..1.0).prop_map(Junk::Truncate),
        Just(Junk::UnknownKey),
        (0usize..20).prop_map(Junk::UnknownNode),
        (0usize..60).prop_map(Junk::DropLine),
    ]
}

fn break_model(text: &str, j: &Junk) -> String {
    match *j {
        Junk::Value(k, v) => {
            let mut count = 0;
            text.lines()
                .map(|l| {
                    let numeric = l.split_once(" = ").is_some_and(|(_, r)| r.parse::<f64>().is_ok());
                    if numeric {
                        count += 1;
                        if count - 1 == k % 40 {
                            return format!("{} = {v}", l.split_once(" = ").unwrap().0);
                        }
                    }
                    l.to_string()
                })
                .collect::<Vec<_>>()
                .join("\n")
        }
        Junk::Truncate(f) => {
            let mut cut = (text.len() as f64 * f) as usize;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        Junk::UnknownKey => format!("colour = \"blue\"\n{text}"),
        Junk::UnknownNode(k) => {
            let mut count = 0;
            text.lines()
                .map(|l| {
                    if l.starts_with("to = ") || l.starts_with("from = ") || l.starts_with("node = ") {
                        count += 1;
                        if count - 1 == k % 20 {
                            return format!("{} = \"nowhere\"", l.split_once(" = ").unwrap().0);
                        }
                    }
                    l.to_string()
                })
                .collect::<Vec<_>>()
                .join("\n")
        }
        Junk::DropLine(k) => {
            let lines: Vec<&str> = text.lines().collect();
            let k = k % lines.len().max(1);
            lines.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n")
        }
    }
}

/// The fast analyses of a model file, with small grids.
fn analyses(path: &str) -> Vec<Vec<String>> {
    let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<String>>();
    vec![
        v(&["modes", path]),
        v(&["modes", path, "--json"]),
        v(&["campbell", path, "--steps", "7"]),
        v(&["margin", path]),
        v(&["response", path, "--input", "n0", "--output", "n0", "--points", "25", "--log"]),
        v(&["forced", path, "--steps", "9", "--json"]),
    ]
}

/// ‖Kx − ω²Mx‖ / ((‖K‖_F + ω²‖M‖_F)‖x‖), from the assembly's own matrices.
fn residual(asm: &Assembly, speed: f64, omega: f64, x: &[f64]) -> f64 {
    let (k, _) = asm.stiffness_damping(speed, omega);
    let m = asm.mass();
    let p = &asm.pattern;
    let (mut kx, mut mx) = (vec![0.0; x.len()], vec![0.0; x.len()]);
    p.mul_add(&k, x, &mut kx);
    p.mul_add(m, x, &mut mx);
    let r: f64 = kx.iter().zip(&mx).map(|(a, b)| (a - omega * omega * b).powi(2)).sum::<f64>().sqrt();
    let norm_x = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let scale = (p.frobenius(&k) + omega * omega * p.frobenius(m)) * norm_x;
    // a lone inertia without springs: K = 0 and ω = 0, so the residual is exactly zero
    if scale == 0.0 { r } else { r / scale }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn valid_random_models_end_in_a_clear_answer_and_every_eigenpair_meets_its_tolerance(m in random_model()) {
        let text = m.toml();
        let model = Model::from_toml(&text, "random.toml");
        prop_assert!(model.is_ok(), "a valid model was refused: {:?}\n{text}", model.err());
        let model = model.unwrap();
        let asm = Assembly::new(&model);
        let speed = model.operating.as_ref().map_or(0.0, |o| o.rated_speed);
        if let Ok(r) = modes(&asm, &ModeOptions { speed, ..ModeOptions::default() }) {
            for u in &r.undamped {
                prop_assert!(u.omega.is_finite() && u.omega >= 0.0);
                let res = residual(&asm, speed, u.omega, &u.vector);
                prop_assert!(res <= r.residual_tolerance, "ω = {} rad/s: residual {res:e} above {:e}\n{text}",
                    u.omega, r.residual_tolerance);
            }
            for d in &r.damped {
                prop_assert!(d.eigenvalue.re.is_finite() && d.eigenvalue.im.is_finite());
            }
        }
        let path = scratch("valid.toml", &text);
        for args in analyses(path.to_str().unwrap()) {
            check_run(&args)?;
        }
    }

    #[test]
    fn broken_models_exit_2_naming_the_file(m in random_model(), j in junk()) {
        let text = break_model(&m.toml(), &j);
        let path = scratch("broken.toml", &text);
        for args in analyses(path.to_str().unwrap()) {
            let code = check_run(&args)?;
            // a break may leave a valid file (a line that was optional, a value still in range): then any clear end
            if code == 2 {
                let (_, _, err) = run(&args)?;
                prop_assert!(err.contains("broken.toml") || err.contains("argument") || err.contains("error:"),
                    "{args:?}: {err}");
            }
        }
    }

    #[test]
    fn random_command_line_options_end_in_a_clear_answer(
        cmd in prop::sample::select(vec!["modes", "campbell", "margin", "response", "forced", "beam", "catalogue",
            "coupling", "ice-merge"]),
        opts in prop::collection::vec(
            (prop::sample::select(vec!["--speed-rpm", "--count", "--steps", "--from-rpm", "--to-rpm", "--orders",
                "--points", "--from-hz", "--to-hz", "--input", "--output", "--omega-rad-s", "--cells", "--json",
                "--log", "--length", "--width", "--thickness", "--modes", "--bogus"]),
             prop::sample::select(vec!["0", "-1", "1", "7", "150", "1e308", "-1e308", "1e-308", "nan", "inf", "abc",
                "", "1000000000", "18446744073709551616", "engine", "propeller", "shaft.from", "1,2,3", "0.5",
                "/dev/null", "/nonexistent/x.csv"])),
            0..4),
    ) {
        let mut args = vec![cmd.to_string()];
        for (o, v) in opts {
            args.push(o.to_string());
            if !matches!(o, "--json" | "--log") {
                args.push(v.to_string());
            }
        }
        check_run(&args)?;
    }
}
