//! Errors of the free-free beam module.

use thiserror::Error;

/// What can go wrong when building or evaluating a free-free beam.
///
/// Every variant carries the offending value, so that a command-line front end can print it as
/// it came in.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BeamError {
    /// A dimension, material constant or derived section property is zero, negative, NaN or
    /// infinite.
    #[error("{name} must be positive and finite, got {value}")]
    InvalidParameter {
        /// Name of the parameter as the user knows it (e.g. `"length"`, `"youngs_modulus"`).
        name: &'static str,
        /// The value given (or derived).
        value: f64,
    },

    /// A point (output or load) lies outside the beam `0 ≤ x ≤ L` or is not finite.
    #[error("position {position} m lies outside the beam [0, {length}] m")]
    PositionOutsideBeam {
        /// The position asked for \[m\].
        position: f64,
        /// The beam length \[m\].
        length: f64,
    },

    /// Flexible modes are numbered from 1; mode 0 does not exist.
    #[error("flexible modes are numbered from 1, got mode {mode}")]
    ModeNumber {
        /// The mode number asked for.
        mode: usize,
    },

    /// A mode number beyond which f64 cannot resolve the mode's phase (λ_n·ε_mach ≳ 1e-4).
    #[error("mode {mode} is beyond the highest supported mode number {max}")]
    ModeTooHigh {
        /// The mode number asked for.
        mode: usize,
        /// The highest mode number accepted.
        max: usize,
    },

    /// More modes than this module accepts in one call (guards against absurd allocations).
    #[error("{requested} modes requested, at most {max} are supported")]
    TooManyModes {
        /// The number of modes asked for.
        requested: usize,
        /// The largest number accepted.
        max: usize,
    },

    /// A modal damping ratio is negative or not finite.
    #[error("damping ratio must be finite and non-negative, got {value}")]
    InvalidDampingRatio {
        /// The ratio given [1].
        value: f64,
    },

    /// The root finder did not reach the requested accuracy (never seen; reported, not hidden).
    #[error("root {mode} of cosh(x)·cos(x) = 1 did not converge ({reason})")]
    RootNotConverged {
        /// Number of the root (flexible mode number).
        mode: usize,
        /// What the root finder reported.
        reason: String,
    },
}
