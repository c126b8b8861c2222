//! `torvib`: the command-line front end. Parsing and printing only; the work is in the library.

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    keep_freed_memory();
    let cli = torvib::app::Cli::parse();
    match torvib::app::run(cli) {
        Ok(outcome) => {
            // a JSON document was streamed to stdout by the command itself; text is written here
            let written = match outcome.write_error {
                Some(e) => Err(e),
                None => {
                    let mut out = std::io::stdout().lock();
                    out.write_all(outcome.stdout.as_bytes()).and_then(|_| out.flush())
                }
            };
            match written {
                Ok(()) => ExitCode::from(u8::try_from(outcome.exit).unwrap_or(1)),
                // a closed pipe (e.g. `| head`): the reader wanted no more, so end quietly
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                    ExitCode::from(u8::try_from(outcome.exit).unwrap_or(1))
                }
                Err(e) => {
                    let done = outcome.done.map(|d| format!(" (the computation finished, {d})")).unwrap_or_default();
                    eprintln!("torvib: error: stdout: cannot write: {e}{done}");
                    ExitCode::from(1)
                }
            }
        }
        Err(e) => {
            eprintln!("torvib: error: {}", torvib::error::short_numbers(&e.to_string()));
            ExitCode::from(u8::try_from(e.exit_status()).unwrap_or(1))
        }
    }
}

/// Keep freed memory in the process instead of returning it to the system at once. glibc's malloc maps every
/// block above its threshold (128 KiB, raised dynamically up to 32 MiB) with mmap and unmaps it on free, and
/// trims the heap top beyond 128 KiB: the eigensolvers of a 100 000-DOF model allocate and free vectors of
/// about 1 MB thousands of times, each new one paid for by a page fault per 4 KiB. Measured on `modes
/// --count 30` of a 100 000-inertia chain (2-core machine, loaded): 9.6–10.1 s → 7.4–8.0 s, peak memory
/// 525 → 554 MB. Free memory above 128 MiB at the top of a heap is still returned: each rayon thread's arena
/// keeps what it freed otherwise, and at 10⁶ DOFs (vectors of 8 MB) that was 0.4 GB of the peak (3.99 → 3.55
/// GB for `modes --count 30` of the 10⁶ chain, the time unchanged).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_freed_memory() {
    // SAFETY: mallopt only sets allocator parameters; it is called before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 256 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 128 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}
