//! Built-in implicit solver for stiff systems $E\,\dot x = f(t, x)$ (issue 3, item 3).
//!
//! * Method: Radau IIA of order 5 ([`Radau5`]), L-stable, stiffly accurate, after Hairer &
//!   Wanner's RADAU5 — the right choice for drive trains, whose lightly damped stiff shaft modes
//!   put eigenvalues near the imaginary axis far out where BDF3–5 are unstable.
//! * $E$: constant, sparse, possibly singular (index-1 DAEs); identity by default.
//! * Newton on the Jacobian given analytically on a fixed [`SparsityPattern`] or by finite
//!   differences with [`ColumnColouring`]; Jacobian and LU reuse; dense or sparse (faer) LU.
//! * Dense output, output at requested times, event location with terminal events and resume.
//!
//! # Examples
//!
//! ```
//! use torvib::solver::{solve, OdeSystem, Radau5Options, Rhs, SparsityPattern};
//! /// Stiff 2-mass spring: soft spring to ground, stiff damped coupling.
//! struct TwoMass { k: f64, c: f64 }
//! impl Rhs for TwoMass {
//!     fn nstates(&self) -> usize { 4 }
//!     fn rhs(&mut self, _t: f64, x: &[f64], f: &mut [f64]) {
//!         let coupling = self.k * (x[1] - x[0]) + self.c * (x[3] - x[2]);
//!         f[0] = x[2];
//!         f[1] = x[3];
//!         f[2] = -x[0] + coupling;
//!         f[3] = -coupling;
//!     }
//! }
//! impl OdeSystem for TwoMass {
//!     fn jacobian_pattern(&self) -> Option<SparsityPattern> {
//!         SparsityPattern::new(4, vec![(0, 2), (1, 3), (2, 0), (2, 1), (2, 2), (2, 3),
//!                                      (3, 0), (3, 1), (3, 2), (3, 3)]).ok()
//!     }
//! }
//! let mut sys = TwoMass { k: 1e10, c: 1e3 };
//! let opts = Radau5Options { rtol: 1e-6.into(), atol: 1e-9.into(), ..Default::default() };
//! let sol = solve(&mut sys, 0.0, &[1.0, 1.0, 0.0, 0.0], &[10.0], opts).unwrap();
//! // mpmath reference (tests/data/solver/mass_spring_reference.txt): q1(10) = 0.70534790635346
//! assert!((sol.x[0][0] - 0.705_347_906_353_463_7).abs() < 1e-5);
//! ```
//!
//! # References
//!
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II. Stiff and
//! Differential-Algebraic Problems*, 2nd ed., Springer 1996, §IV.8.

// Index loops over several parallel arrays read better than zipped iterators in the kernels.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

mod dense_output;
mod error;
mod events;
mod jacobian;
mod linear_solver;
mod options;
mod problem;
mod radau5;
mod solution;
mod sparsity;
mod stats;
mod tableau;

pub use error::SolverError;
pub use events::{Event, EventDirection, EventSpec};
pub use jacobian::{ColumnColouring, FdJacobian, fd_jacobian};
pub use options::{LinearSolver, Radau5Options, Tolerance};
pub use problem::{FnSystem, MassMatrix, OdeSystem, Rhs};
pub use radau5::Radau5;
pub use solution::{Solution, StepOutcome, StepView, Stop, solve};
pub use sparsity::SparsityPattern;
pub use stats::SolverStats;
