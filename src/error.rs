//! Error types shared by the whole crate.
//!
//! Two families matter to a user:
//! - [`InputError`]: the model file or the command line is wrong (exit status 2). Every message is one line
//!   and names the file and the key.
//! - [`ComputeError`]: a computation could not reach its tolerance or could not finish (exit status 1). The
//!   message says what was attempted and what was reached.
//! - [`PlotError`]: a plot could not be drawn; it reaches the user inside [`Error::Plot`] (exit status 1).

use crate::solver::SolverError;
use thiserror::Error;

/// Bad input: a model file, a parameter file or a command-line value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InputError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {reason}")]
    Read {
        /// The path that could not be read, as displayed.
        file: String,
        /// The I/O error's message, e.g. `No such file or directory (os error 2)`.
        reason: String,
    },
    /// The file is not valid TOML.
    #[error("{file}:{line}:{column}: malformed TOML{near}: {message}")]
    Syntax {
        /// Path of the file, or the source name given to the parser (e.g. the bundled model's name).
        file: String,
        /// 1-based line of the error (1 when the parser gives no position).
        line: usize,
        /// 1-based column of the error, in characters (1 when the parser gives no position).
        column: usize,
        /// `` near `…` `` with the offending line trimmed (at most 60 characters) and a leading space, or empty
        /// when that line is blank; printed right after "malformed TOML".
        near: String,
        /// The TOML parser's message, collapsed to one line.
        message: String,
    },
    /// A key is missing, unknown, of the wrong type or has a value that is not allowed.
    #[error("{file}: key `{key}`: {message}")]
    Key {
        /// Path of the file, or the source name given to the parser.
        file: String,
        /// Dotted path of the key, e.g. `operating.rated_speed_rpm` or `inertia[2].inertia`; `(top level)` or
        /// `(document)` when the error concerns the whole file.
        key: String,
        /// What is wrong with it (missing, unknown, wrong type, out of range …), one line.
        message: String,
    },
    /// A command-line argument is not allowed.
    #[error("argument `{argument}`: {message}")]
    Argument {
        /// The argument as the user spells it, e.g. `--shard` or `--coupling`.
        argument: String,
        /// What is wrong with its value, one line.
        message: String,
    },
}

impl InputError {
    /// A key-level error in `file`.
    pub fn key(file: &str, key: impl Into<String>, message: impl Into<String>) -> Self {
        InputError::Key { file: file.to_string(), key: key.into(), message: one_line(message.into()) }
    }

    /// A command-line argument error.
    pub fn argument(argument: impl Into<String>, message: impl Into<String>) -> Self {
        InputError::Argument { argument: argument.into(), message: one_line(message.into()) }
    }
}

/// A computation that could not finish or could not meet its tolerance.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ComputeError {
    /// A linear system was singular (or numerically so).
    #[error("{context}: the matrix is singular: {detail}")]
    Singular {
        /// What was being solved, e.g. "sparse LU".
        context: String,
        /// The solver's description of the failure (e.g. the pivot or the factorisation error).
        detail: String,
    },
    /// An eigenpair did not meet the residual tolerance.
    #[error(
        "{context}: eigenpair {index} (λ = {re:.6e} {im:+.6e}i) has residual {residual:.2e}, above the tolerance {tolerance:.1e}"
    )]
    EigenResidual {
        /// Which eigenproblem: "undamped modes" or "damped modes".
        context: String,
        /// 1-based number of the mode in ascending order of frequency (undamped: rigid-body modes included).
        index: usize,
        /// Real part of the eigenvalue λ: ω² for an undamped mode [rad²/s²], the decay rate (negative when
        /// damped) for a damped mode [1/s].
        re: f64,
        /// Imaginary part of the eigenvalue λ: 0 for an undamped mode, the damped natural frequency for a damped
        /// mode [rad/s].
        im: f64,
        /// The pair's relative residual, ‖K·x − λ·M·x‖/(‖K‖_F·‖x‖) or ‖Q(λ)·x‖/(‖K‖_F·‖x‖) for the damped
        /// (quadratic) problem [-].
        residual: f64,
        /// The largest relative residual accepted ([`ModeOptions::residual_tolerance`]) [-].
        ///
        /// [`ModeOptions::residual_tolerance`]: crate::linear::ModeOptions::residual_tolerance
        tolerance: f64,
    },
    /// An iterative method did not converge.
    #[error("{context}: did not converge after {iterations} iterations (reached {reached:.2e}, wanted {wanted:.1e})")]
    NoConvergence {
        /// What was iterated, e.g. "self-consistent frequency of damped mode 2" or "rig at ω = 69 rad/s: periodic
        /// steady state".
        context: String,
        /// Number of iterations (or, for the rig, of excitation cycles) done before giving up.
        iterations: usize,
        /// Relative change at the last iteration (NaN when it was not measured) [-].
        reached: f64,
        /// The relative tolerance that was wanted [-].
        wanted: f64,
    },
    /// A time-domain run that stopped before its end — a budget spent, a limit of simulated time passed, the
    /// solver failed — with the solver's work up to there.
    #[error(
        "{context}: {reason}; solver statistics: t = {t:.6} s reached, {steps} steps ({rejected} rejected), \
         {jacobians} Jacobians, {lu} LU factorisations"
    )]
    Stopped {
        /// What was run, e.g. "transient" or "rig at ω = 69 rad/s".
        context: String,
        /// Why it stopped.
        reason: StopReason,
        /// Simulated time reached \[s\].
        t: f64,
        /// Step attempts (accepted + rejected).
        steps: usize,
        /// Rejected step attempts.
        rejected: usize,
        /// Jacobian evaluations.
        jacobians: usize,
        /// LU factorisations (real and complex).
        lu: usize,
    },
    /// The implicit solver failed outright (at its setup, or a run without a budget of its own).
    #[error("{context}: {source}")]
    Solver {
        /// What was being solved, e.g. "rig at ω = 69 rad/s" or "linear time domain".
        context: String,
        /// The solver's failure, with its values.
        #[source]
        source: SolverError,
    },
    /// Any other numerical failure, described.
    #[error("{context}: {detail}")]
    Failed {
        /// What was attempted, e.g. "damped mode 3".
        context: String,
        /// What went wrong, in words.
        detail: String,
    },
}

impl ComputeError {
    /// A generic failure with context.
    pub fn failed(context: impl Into<String>, detail: impl Into<String>) -> Self {
        ComputeError::Failed { context: context.into(), detail: detail.into() }
    }

    /// The solver failed while `context` was being solved.
    pub fn solver(context: impl Into<String>, source: SolverError) -> Self {
        ComputeError::Solver { context: context.into(), source }
    }

    /// A time-domain run stopped at time `t` \[s\] for `reason`, with the solver's counters `stats`.
    pub fn stopped(
        context: impl Into<String>,
        reason: impl Into<StopReason>,
        t: f64,
        stats: &crate::solver::SolverStats,
    ) -> Self {
        ComputeError::Stopped {
            context: context.into(),
            reason: reason.into(),
            t,
            steps: stats.n_steps,
            rejected: stats.n_rejected,
            jacobians: stats.n_jacobian,
            lu: stats.n_lu_real + stats.n_lu_complex,
        }
    }
}

/// Why a time-domain run stopped before its end ([`ComputeError::Stopped`]).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StopReason {
    /// The solver gave up: a budget spent, a step too small, the Newton iteration diverged …
    // one line, long numbers short: the reason is printed inside the one-line Stopped message
    #[error("{}", one_line(.0.to_string()))]
    Solver(#[source] SolverError),
    /// A limit of the run itself (e.g. the simulated time allowed for settling), in words, one line.
    #[error("{0}")]
    Limit(String),
}

impl From<SolverError> for StopReason {
    fn from(e: SolverError) -> Self {
        StopReason::Solver(e)
    }
}

impl From<String> for StopReason {
    fn from(s: String) -> Self {
        StopReason::Limit(one_line(s))
    }
}

impl From<&str> for StopReason {
    fn from(s: &str) -> Self {
        StopReason::Limit(one_line(s.to_string()))
    }
}

/// A plot that could not be drawn.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PlotError {
    /// The drawing backend refused (a range it cannot draw).
    #[error("plot: {detail}")]
    Backend {
        /// The backend's error, as it describes itself (its type is neither `Clone` nor comparable).
        detail: String,
    },
    /// The legend fits neither inside the plot nor beside it.
    #[error("plot: no room for the legend")]
    NoRoomForLegend,
    /// The numbers to draw could not be computed (a plot whose data are computed only when it is asked for).
    #[error(transparent)]
    Data(Box<Error>),
}

impl From<ComputeError> for PlotError {
    fn from(e: ComputeError) -> Self {
        PlotError::Data(Box::new(e.into()))
    }
}

impl From<Error> for PlotError {
    fn from(e: Error) -> Self {
        PlotError::Data(Box::new(e))
    }
}

/// Every error a torvib library call can return.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// Bad input (exit status 2).
    #[error(transparent)]
    Input(#[from] InputError),
    /// A computation could not finish (exit status 1).
    #[error(transparent)]
    Compute(#[from] ComputeError),
    /// Writing an output file failed (exit status 1).
    #[error("{path}: cannot write: {reason}")]
    Output {
        /// The file or folder that could not be written, or `stdout`.
        path: String,
        /// The reason, from the I/O error or the serialiser.
        reason: String,
    },
    /// A plot for an output file or folder could not be drawn (exit status 1).
    #[error("{path}: cannot write: {source}")]
    Plot {
        /// The file or folder the plot was for.
        path: String,
        /// Why it could not be drawn.
        #[source]
        source: PlotError,
    },
    /// A plot of a page could not be drawn, told by the page's name (exit status 1).
    #[error("{page}: {source}")]
    Page {
        /// The page, e.g. `report`.
        page: String,
        /// Why the plot could not be drawn.
        #[source]
        source: PlotError,
    },
}

impl Error {
    /// The process exit status this error maps to: 2 for bad input, 1 otherwise.
    pub fn exit_status(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            _ => 1,
        }
    }
}

/// Collapse a message to one line (error messages from parsers may contain newlines), with its long numbers
/// in short form ([`short_numbers`]).
pub fn one_line(s: String) -> String {
    let s = if s.contains('\n') { s.split_whitespace().collect::<Vec<_>>().join(" ") } else { s };
    short_numbers(&s)
}

/// A number for a message: plain when that is short (`0.25`, `1200`), else in exponent form (`1e-308`,
/// `2.5e20`), never the 300 digits Rust's `{}` prints for 1e-308.
pub fn short(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 12 || !x.is_finite() { plain } else { format!("{x:e}") }
}

/// Rewrite each long decimal number in a message (more than 17 characters, as Rust's `{}` prints 1e-308 or
/// 1e300) in the short form of [`short`]. A number counts only when it stands alone: not part of a path or a
/// name (no letter, `_`, `/`, `\` or file extension next to it).
pub fn short_numbers(s: &str) -> String {
    let b = s.as_bytes();
    let glued = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'/' || c == b'\\';
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    let mut copied = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !glued(b[i - 1]) && b[i - 1] != b'.') {
            let start = i;
            let mut j = i;
            while j < b.len()
                && (b[j].is_ascii_digit() || (b[j] == b'.' && j + 1 < b.len() && b[j + 1].is_ascii_digit()))
            {
                j += 1;
            }
            let extension = b[j..].first() == Some(&b'.') && b.get(j + 1).is_some_and(|&c| glued(c));
            let alone = j == b.len() || !glued(b[j]) && !extension;
            if alone
                && j - start > 17
                && let Ok(x) = s[start..j].parse::<f64>()
            {
                out.push_str(&s[copied..start]);
                out.push_str(&short(x));
                copied = j;
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out.push_str(&s[copied..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_in_messages_are_shortened_and_paths_are_not() {
        let tiny = format!("must be ≥ {}, got {}", f64::MIN_POSITIVE, 1e300);
        assert!(tiny.len() > 300);
        assert_eq!(short_numbers(&tiny), "must be ≥ 2.2250738585072014e-308, got 1e300");
        assert_eq!(short_numbers("got 0.25 and 1200"), "got 0.25 and 1200");
        let path = "/tmp/run_123456789012345678901234/model.toml: 1234567890123456789012.toml";
        assert_eq!(short_numbers(path), path);
        assert_eq!(short(1e-308), "1e-308");
        assert_eq!(short(0.001), "0.001");
        assert_eq!(short(123456.5), "123456.5");
    }
}
