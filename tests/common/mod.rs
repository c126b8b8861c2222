//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// Write `text` to a fresh temporary file named `name` and return its path.
pub fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("torvib-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Run the torvib binary; returns (exit status, stdout, stderr).
pub fn torvib(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_torvib")).args(args).output().expect("run torvib");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A two-inertia model text with optional extra TOML appended.
pub fn two_inertia(j1: f64, j2: f64, k: f64, c: f64, extra: &str) -> String {
    format!(
        "name = 'two'\n[[inertia]]\nname = 'a'\ninertia = {j1}\n[[inertia]]\nname = 'b'\ninertia = {j2}\n\
         [[shaft]]\nname = 's'\nfrom = 'a'\nto = 'b'\nstiffness = {k}\ndamping = {c}\n{extra}"
    )
}

/// What a run under [`run_guarded`] gave.
pub struct Guarded {
    /// Exit status; `None` when a signal ended the process.
    pub code: Option<i32>,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
    /// Wall-clock time of the run.
    pub elapsed: std::time::Duration,
}

/// Run `cmd` with both pipes read while it runs (a full pipe must not stall it); kill it and return `Err`
/// if it has not ended within `limit` (a hang).
pub fn run_guarded(mut cmd: Command, limit: std::time::Duration) -> Result<Guarded, String> {
    use std::io::Read;
    use std::process::Stdio;
    let started = std::time::Instant::now();
    let mut child = cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("start");
    let read = |mut p: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut s = Vec::new();
            drop(p.read_to_end(&mut s));
            String::from_utf8_lossy(&s).into_owned()
        })
    };
    let t_out = read(Box::new(child.stdout.take().unwrap()));
    let t_err = read(Box::new(child.stderr.take().unwrap()));
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > limit {
            drop(child.kill());
            drop(child.wait());
            return Err(format!("still running after {limit:?}: killed (a hang)"));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    Ok(Guarded {
        code: status.code(),
        stdout: t_out.join().unwrap(),
        stderr: t_err.join().unwrap(),
        elapsed: started.elapsed(),
    })
}

/// Every eigenvalue of λ²M + λC + K from the dense 2n × 2n companion form [[0, I], [−M⁻¹K, −M⁻¹C]]
/// (lumped, diagonal M) [1/s].
pub fn dense_qep_eigenvalues(asm: &torvib::assembly::Assembly) -> Vec<faer::c64> {
    let (k, c) = asm.stiffness_damping(0.0, 0.0);
    let p = &asm.pattern;
    let (kd, cd, md) = (p.to_dense(&k), p.to_dense(&c), p.to_dense(asm.mass()));
    let n = kd.nrows();
    for jj in 0..n {
        for i in 0..n {
            assert!(i == jj || md[(i, jj)] == 0.0, "lumped M expected");
        }
    }
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |r, col| match (r < n, col < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(col - n == r)),
        (false, true) => -kd[(r - n, col)] / md[(r - n, r - n)],
        (false, false) => -cd[(r - n, col - n)] / md[(r - n, r - n)],
    });
    a.eigenvalues().unwrap_or_else(|e| panic!("{e:?}"))
}
