//! `torvib`: the command-line front end. Parsing and printing only; the work is in the library.

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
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
