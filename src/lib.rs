//! torvib: torsional vibration analysis of marine propulsion drive trains.
//!
//! SI units inside (radians, rad/s, N·m, kg·m²); non-SI only at the edges and in names.
//!
//! # A guided tour
//!
//! 1. **A model**: [`model::Model::from_toml`] or [`model::Model::from_file`] validates a drive-train file (every
//!    key in the README's "Model file reference"); [`model::reference_model`] is the bundled synthetic ICE-1A vessel.
//!    [`input`] reads every file format alike (regular files under a size limit, tables only where tables belong,
//!    one-line errors naming the file, the key and the line).
//! 2. **Assembly**: [`assembly::Assembly::new`] maps nodes, gears and the modal coordinates of distributed shafts
//!    ([`shaft`], [`beam`]) to DOFs and builds M, C, K on one sparse pattern.
//! 3. **Linear analyses** ([`linear`]): `modes`, `campbell`, `margin_check`, transfer functions and the forced
//!    response, each returning a result struct with its residuals.
//! 4. **The coupling** ([`coupling`]): the catalogue's C_Tdyn and κ, and the physical hydraulic model
//!    ([`coupling::hydraulic`]) with its statics and linearisation; [`rig`] measures it in the time domain.
//! 5. **Ice** ([`ice`]): the rules' Q_max and torque sequences; [`engine`] and [`propeller`] the sources and sinks;
//!    [`transient::run`] the drive train from rest through the ice, [`transient::linearised`] the linear answers,
//!    [`transient::sweep`] sweeps and shards.
//! 6. **The solver** ([`solver`]): Radau IIA (order 5) with events, dense output and statistics.
//! 7. **The main jobs** ([`job`]): `job::report::build` runs every analysis of `torvib report` and returns one
//!    result struct; `job::studies::run` and `job::ice` do the same for the coupling studies and an ice case.
//! 8. **Output** ([`report`]): renders results as tables, JSON, SVG plots and HTML pages, and runs nothing;
//!    [`app`] is the command line (it parses, calls a job or an analysis, and prints).
//!
//! `cargo run --release --example chain_modes` (and `campbell_table`, `coupling_rig`, `ice_case`) shows each step
//! in under 100 lines.

// Every public item is documented, physical quantities with their unit (clippy -D warnings enforces it).
#![warn(missing_docs)]
// Index loops over matrices read like the mathematics they implement.
#![allow(clippy::needless_range_loop)]

pub mod beam;
pub mod error;
pub mod ice;
pub mod input;
pub mod job;
pub mod la;
pub mod solver;

pub use error::{ComputeError, Error, InputError};
pub mod app;
pub mod assembly;
pub mod coupling;
pub mod engine;
pub mod linear;
pub mod model;
pub mod propeller;
pub mod report;
pub mod rig;
pub mod shaft;
pub mod transient;
