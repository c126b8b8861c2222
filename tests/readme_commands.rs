//! The README as a new user meets it:
//! - every shell command in its ```sh blocks runs as printed, in order, in a fresh directory, with `torvib`
//!   (and `cargo run --release --`) resolving to the binary under test (`cargo test` itself, this run, and
//!   `cargo bench` are the only lines not executed);
//! - `cargo run --release --example NAME` runs the example binary that `cargo test` built beside this test;
//! - every ```text block that follows a ```sh block is an excerpt of that block's output: each of its lines is
//!   found in one output line, `…` standing for any text and white space squeezed;
//! - every ```toml block is a model file that `torvib modes` accepts;
//! - the model file reference lists every key the program reads from a model or coupling file, and only those.
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[derive(Debug)]
struct Block {
    lang: String,
    lines: Vec<String>,
}

fn readme() -> String {
    std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap()
}

fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut cur: Option<Block> = None;
    for l in text.lines() {
        let t = l.trim();
        if let Some(lang) = t.strip_prefix("```") {
            match cur.take() {
                Some(b) => out.push(b),
                None => cur = Some(Block { lang: lang.to_string(), lines: Vec::new() }),
            }
            continue;
        }
        if let Some(b) = cur.as_mut() {
            b.lines.push(l.to_string());
        }
    }
    assert!(cur.is_none(), "README: unclosed code block");
    out
}

/// Runs of white space as one space: table columns may widen without changing a number.
fn squeeze(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// One excerpt line matches an output line when its `…`-separated pieces appear in it in order (white space
/// squeezed).
fn matches(excerpt: &str, line: &str) -> bool {
    let line = squeeze(line);
    let mut rest = line.as_str();
    for piece in excerpt.split('…').map(squeeze).filter(|p| !p.is_empty()) {
        match rest.find(&piece) {
            Some(i) => rest = &rest[i + piece.len()..],
            None => return false,
        }
    }
    true
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("torvib-readme-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn excerpt_matching_honours_the_ellipsis_and_the_order() {
    assert!(matches("2   5.52527 … engine +1.000", "2            5.52527    34.7  1e-17  engine +1.000, x"));
    assert!(!matches("engine … 5.52527", "2            5.52527    engine"));
    assert!(!matches("5.52528", "2            5.52527"));
    assert!(!matches("1 2", "12"));
}

#[test]
fn readme_shell_commands_run_as_printed_and_print_the_excerpts() {
    let bl = blocks(&readme());
    let dir = scratch("sh");
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_torvib"), bin.join("torvib")).unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    // target/<profile>/deps/readme_commands-HASH → target/<profile>/examples
    let examples = std::env::current_exe().unwrap().parent().unwrap().parent().unwrap().join("examples");
    let (mut ran, mut excerpts) = (0, 0);
    for (i, b) in bl.iter().enumerate() {
        if b.lang != "sh" {
            continue;
        }
        let mut last = String::new();
        for line in b.lines.iter().map(|l| l.trim()).filter(|l| !l.is_empty() && !l.starts_with('#')) {
            // the test and benchmark commands, also behind environment assignments (`PROPTEST_CASES=… cargo test`)
            let bare: Vec<&str> =
                line.split_whitespace().skip_while(|w| w.contains('=') && !w.starts_with('-')).collect();
            if bare.starts_with(&["cargo", "test"]) || bare.starts_with(&["cargo", "bench"]) {
                continue;
            }
            let cmd = match line.strip_prefix("cargo run --release --example ") {
                // the examples are built by `cargo test` beside this test's own profile directory
                Some(name) => {
                    let exe = examples.join(name.trim());
                    assert!(exe.exists(), "example binary {} not built (run the whole `cargo test`)", exe.display());
                    exe.display().to_string()
                }
                None => line.replace("cargo run --release -- ", "torvib "),
            };
            assert!(
                cmd.starts_with("torvib ") || cmd.starts_with(&examples.display().to_string()),
                "a README command this test cannot run: {line}"
            );
            let out = Command::new("sh").args(["-c", &cmd]).current_dir(&dir).env("PATH", &path).output().unwrap();
            let code = out.status.code().unwrap_or(-1);
            // exit 1 is a documented verdict (a failed margin check), not an error
            assert!(code == 0 || code == 1, "`{line}` exited {code}: {}", String::from_utf8_lossy(&out.stderr));
            last += &String::from_utf8_lossy(&out.stdout);
            ran += 1;
        }
        if let Some(next) = bl.get(i + 1).filter(|n| n.lang == "text") {
            for ex in next.lines.iter().filter(|l| !l.trim().is_empty()) {
                assert!(
                    last.lines().any(|l| matches(ex, l)),
                    "README excerpt line not in the output of block {i}'s commands:\n{ex}\n--- output:\n{last}"
                );
                excerpts += 1;
            }
        }
    }
    assert!(ran >= 12, "README commands run: {ran}");
    assert!(excerpts >= 30, "README excerpt lines checked: {excerpts}");
    assert!(dir.join("report/index.html").exists());
    assert!(dir.join("campbell.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn readme_toml_examples_are_valid_models() {
    let dir = scratch("toml");
    let mut n = 0;
    for b in blocks(&readme()).iter().filter(|b| b.lang == "toml") {
        let file = dir.join(format!("example{n}.toml"));
        std::fs::write(&file, b.lines.join("\n")).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_torvib")).arg("modes").arg(&file).output().unwrap();
        assert!(out.status.success(), "README TOML example {n}: {}", String::from_utf8_lossy(&out.stderr));
        n += 1;
    }
    assert!(n >= 1);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The serde field names of every struct that a model or coupling file is read into (the structs that reject
/// unknown keys), plus the `kind` tag of `[[coupling]]`.
fn keys_in_source() -> BTreeSet<String> {
    let mut keys = BTreeSet::from(["kind".to_string()]);
    for f in ["src/model/file.rs", "src/ice/params.rs", "src/coupling/hydraulic/params.rs"] {
        let text = std::fs::read_to_string(Path::new(ROOT).join(f)).unwrap();
        let mut inside = false;
        for l in text.lines() {
            let t = l.trim();
            if t.starts_with("#[serde(") && (t.contains("deny_unknown_fields")) {
                inside = true;
            } else if l == "}" {
                inside = false;
            } else if inside && !t.starts_with("//") && !t.starts_with('#') && t.ends_with(',') {
                let t = t.strip_prefix("pub ").unwrap_or(t);
                if let Some((name, _)) = t.split_once(": ")
                    && name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                {
                    keys.insert(name.to_string());
                }
            }
        }
    }
    keys
}

#[test]
fn model_file_reference_lists_every_key_and_only_real_keys() {
    let text = readme();
    let start = text.find("## Model file reference").expect("README: no model file reference");
    let end = start + 3 + text[start + 3..].find("\n## ").unwrap();
    let section = &text[start..end];
    let source = keys_in_source();
    assert!(source.len() > 80, "keys found in the source: {source:?}");
    // sections ([[inertia]], [oil], …) may appear as headings; fields in backticks
    for k in &source {
        let listed = section.contains(&format!("`{k}`"))
            || section.contains(&format!("[{k}]"))
            || section.contains(&format!("[[{k}]]"));
        assert!(listed, "the README's model file reference does not list the key `{k}`");
    }
    // the first column of every table holds keys the program reads
    let mut rows = 0;
    for row in section.lines().filter(|l| l.starts_with("| `")) {
        let first = row.split('|').nth(1).unwrap();
        for k in first.split(',').map(|k| k.trim().trim_matches('`')) {
            assert!(source.contains(k), "the README lists `{k}`, which no file struct reads");
            rows += 1;
        }
    }
    assert!(rows > 80, "key rows in the README's tables: {rows}");
}
