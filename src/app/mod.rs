//! The command-line application: argument definitions and the commands, each returning what to print and
//! the exit status. `src/main.rs` only parses, calls [`run`] and prints.

// clap prints these doc comments as `--help`: a unit in brackets is text for the user, not an intra-doc link
#![allow(rustdoc::broken_intra_doc_links)]

mod commands;
pub mod limits;
mod memory;
mod output;

use crate::coupling::hydraulic::rig::calibrate::Parameter;
use crate::report::linear::Shapes;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// The coupling model of a time-domain run (`--coupling`, `--couplings`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CouplingArg {
    /// The physical hydraulic model (the catalogue coupling's `physical_model`).
    Hydraulic,
    /// The classic linear coupling: C_Tstat with the catalogue's damping at one frequency.
    Linear,
}

/// The propeller law's condition (`--condition`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ConditionArg {
    /// Bollard pull (the ice rules' design condition).
    Bollard,
    /// Open water.
    OpenWater,
}

pub use commands::run;

/// The parser of `--parameters`: each comma-separated name is one of [`Parameter::name`]'s. An unknown name is a
/// usage error (exit status 2) told in one line, as the other argument errors are; clap's own invalid-value error
/// would add the list of possible values and a hint on lines of their own.
#[derive(Debug, Clone, Copy)]
pub struct ParameterParser;

impl clap::builder::TypedValueParser for ParameterParser {
    type Value = Parameter;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        _arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<Parameter, clap::Error> {
        let name = value.to_string_lossy();
        Parameter::from_name(&name).ok_or_else(|| {
            let message =
                format!("argument `--parameters`: unknown parameter `{name}`: give {}\n", Parameter::NAMES_IN_WORDS);
            clap::Error::raw(clap::error::ErrorKind::InvalidValue, message).with_cmd(cmd)
        })
    }
}

/// Torsional vibration analysis of marine propulsion drive trains.
#[derive(Debug, Parser)]
#[command(
    name = "torvib",
    version,
    about,
    long_about = None,
    after_help = "Threads: the independent parts of a command (Campbell speeds, response frequencies, forced-response \
                  speeds, rig frequencies, calibration runs, ice-sweep cases) run on RAYON_NUM_THREADS threads \
                  (default: one per core). The results are the same, bit for bit, for any thread count."
)]
pub struct Cli {
    /// The command to run, with its arguments.
    #[command(subcommand)]
    pub command: Command,
}

/// Output options shared by the commands.
#[derive(Debug, Clone, Args, Default)]
pub struct OutputArgs {
    /// Print one JSON document on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write the main table as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Also write an SVG plot to FILE.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Output options of the commands with a table but no plot.
#[derive(Debug, Clone, Args, Default)]
pub struct TableArgs {
    /// Print one JSON document on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write the main table as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

impl From<&TableArgs> for OutputArgs {
    fn from(t: &TableArgs) -> Self {
        OutputArgs { json: t.json, csv: t.csv.clone(), plot: None }
    }
}

/// Output options of the commands whose result is a document only.
#[derive(Debug, Clone, Args, Default)]
pub struct JsonArgs {
    /// Print one JSON document on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
}

impl From<&JsonArgs> for OutputArgs {
    fn from(t: &JsonArgs) -> Self {
        OutputArgs { json: t.json, csv: None, plot: None }
    }
}

/// Options of the virtual test rig.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Rig")]
pub struct RigArgs {
    /// Frequencies [rad/s], comma separated (default 0.05·ω0 … 2·ω0, 12 points).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub omega_rad_s: Option<Vec<f64>>,
    /// Torque amplitude as a fraction of T_KN.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub amplitude_fraction: f64,
    /// Number of cells (stiffness and nominal torque scale with it).
    #[arg(long)]
    pub cells: Option<usize>,
    /// Discharge coefficient C_d (0 < C_d ≤ 1).
    #[arg(long, allow_negative_numbers = true)]
    pub discharge_coefficient: Option<f64>,
    /// Spring height [m] (overrides the file and its calibration).
    #[arg(long, allow_negative_numbers = true)]
    pub spring_height: Option<f64>,
    /// Solver relative tolerance.
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Steady state: largest cycle-to-cycle change of a state relative to its amplitude.
    #[arg(long, default_value_t = 1e-6)]
    pub steady_tolerance: f64,
    /// Amplitude table instead of a frequency sweep: amplitudes as fractions of T_KN, comma separated (e.g.
    /// 0.01,0.1,0.3,1), at the --omega-rad-s frequencies (default 0.1, 0.5 and 1.0·ω0).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub amplitudes: Option<Vec<f64>>,
    /// No progress on stderr (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

/// Options of the calibration.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Calibration")]
pub struct CalibrateArgs {
    /// Parameters to fit, comma separated: height (h [m]), area (C_d·A [m²]), air (α [-]), length (ℓ [m]),
    /// pressure (p̄ [Pa]).
    #[arg(long, value_delimiter = ',', default_value = "height,area,air,length", value_parser = ParameterParser)]
    pub parameters: Vec<Parameter>,
    /// Bounds of a parameter, NAME=LOWER:UPPER in its SI unit (repeatable), e.g. air=0:0.02.
    #[arg(long = "bound", value_name = "NAME=LO:HI")]
    pub bounds: Vec<String>,
    /// Frequencies [rad/s], comma separated (default: --points evenly spaced from 0.05·ω0 to --to-ratio·ω0).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub omega_rad_s: Option<Vec<f64>>,
    /// Upper end of the default grid as a fraction of ω0 (above 1 fits beyond ω0).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub to_ratio: f64,
    /// Points of the default grid.
    #[arg(long, default_value_t = 11)]
    pub points: usize,
    /// Torque amplitude as a fraction of T_KN (the catalogue's test amplitude: 0.1).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub amplitude_fraction: f64,
    /// Target and residual scale of the stiffness: |K − C_Tdyn|/C_Tdyn.
    #[arg(long, default_value_t = 0.05)]
    pub stiffness_tolerance: f64,
    /// Target and residual scale of the damping factor: |κ − κ_cat|.
    #[arg(long, default_value_t = 0.05)]
    pub damping_tolerance: f64,
    /// Most residual evaluations (each a rig sweep).
    #[arg(long, default_value_t = 60)]
    pub max_evaluations: usize,
    /// Rig solver relative tolerance during the fit.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Rig steady-state tolerance during the fit.
    #[arg(long, default_value_t = 1e-5)]
    pub steady_tolerance: f64,
    /// Write the calibrated coupling file to FILE (the input with the fitted values marked as fitted).
    #[arg(long, value_name = "FILE")]
    pub write: Option<PathBuf>,
    /// No progress on stderr (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

/// Options of the transient ice analysis.
#[derive(Debug, Clone, Args)]
#[command(next_help_heading = "Ice")]
pub struct IceArgs {
    /// Ice class (IA Super, IA, IB, IC, ICE-1A*, ICE-1A, …, PC1–PC7); default the model's `[ice]`.
    #[arg(long)]
    pub class: Option<String>,
    /// Torque excitation case (1–4); default the model's.
    #[arg(long)]
    pub case: Option<u32>,
    /// Coupling model: hydraulic (the physical model) or linear (C_Tstat, damping at 43 rad/s).
    #[arg(long, value_enum, default_value = "hydraulic")]
    pub coupling: CouplingArg,
    /// Damping frequency of the linear coupling [rad/s].
    #[arg(long, default_value_t = crate::transient::COUPLING_REF_DAMPING_FREQUENCY)]
    pub linear_damping_frequency: f64,
    /// Cells of the hydraulic coupling (default the model's).
    #[arg(long)]
    pub cells: Option<usize>,
    /// Propeller law: bollard or open-water.
    #[arg(long, value_enum, default_value = "bollard")]
    pub condition: ConditionArg,
    /// Set-point speeds scaled by this factor.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub speed_factor: f64,
    /// Simulated time after the last contact [s].
    #[arg(long, default_value_t = 2.0)]
    pub after: f64,
    /// Solver relative tolerance.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Skip the linear (time- and frequency-domain) comparison.
    #[arg(long)]
    pub no_linear: bool,
    /// The run-up has settled when speed and element torques repeat over one propeller revolution to this
    /// (relative to the bollard speed and the nominal torque) [-]; default the model's `[ice]`, else 1e-3.
    #[arg(long)]
    pub settling_tolerance: Option<f64>,
    /// Simulated time after the earliest start allowed for settling, then exit 1 [s]; default the model's, else 150.
    #[arg(long)]
    pub max_settling_time: Option<f64>,
    /// Step budget of the run (solver step attempts); once spent, exit 1 with the solver statistics.
    #[arg(long, default_value_t = crate::transient::DEFAULT_MAX_STEPS)]
    pub max_steps: usize,
    /// Wall-clock budget of the run [s]; once spent, exit 1 with the solver statistics.
    #[arg(long, default_value_t = crate::transient::DEFAULT_MAX_WALL_TIME)]
    pub max_wall_time: f64,
    /// No progress on stderr (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

/// Options of the ice sweep.
#[derive(Debug, Clone, Args)]
pub struct IceSweepArgs {
    /// Ice classes, comma separated (default: the model's).
    #[arg(long, value_delimiter = ',')]
    pub classes: Option<Vec<String>>,
    /// Excitation cases, comma separated (default: the model's).
    #[arg(long, value_delimiter = ',')]
    pub cases: Option<Vec<u32>>,
    /// Speed set-point factors, comma separated (default 1).
    #[arg(long, value_delimiter = ',')]
    pub speed_factors: Option<Vec<f64>>,
    /// Start angles: the first contact's propeller phase after settling [deg], comma separated (default 0).
    #[arg(long, value_delimiter = ',')]
    pub start_angles_deg: Option<Vec<f64>>,
    /// Couplings: hydraulic, linear (comma separated; default hydraulic).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub couplings: Option<Vec<CouplingArg>>,
    /// Additional random cases.
    #[arg(long, default_value_t = 0)]
    pub random: usize,
    /// Seed of the random cases.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run only shard I of N (cases with index ≡ I mod N), e.g. `--shard 3/16`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Step budget of each case's run (solver step attempts); once spent, exit 1 with the solver statistics.
    #[arg(long, default_value_t = crate::transient::DEFAULT_MAX_STEPS)]
    pub max_steps: usize,
    /// Wall-clock budget of each case's run [s]; once spent, exit 1 with the solver statistics.
    #[arg(long, default_value_t = crate::transient::DEFAULT_MAX_WALL_TIME)]
    pub max_wall_time: f64,
    /// No progress on stderr (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Undamped and damped natural frequencies, mode shapes and damping ratios.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  torvib modes data/reference_drive_train.toml --speed-rpm 150 --count 6")]
    Modes {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// Operating speed of the speed node [rpm] (propeller damping); default: rated speed, else 0.
        #[arg(long)]
        speed_rpm: Option<f64>,
        /// Number of modes of each kind (lowest first); default: all for small models, 12 otherwise.
        #[arg(long)]
        count: Option<usize>,
        /// Mode shapes in the JSON document: `all` (undamped node angles and damped complex shapes), `nodes`
        /// (the undamped node angles only) or `none` (no shape arrays; for big models).
        #[arg(long, value_enum, default_value_t = Shapes::All)]
        shapes: Shapes,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Campbell table: damped frequencies against speed, order lines and crossing speeds.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  torvib campbell --from-rpm 0 --to-rpm 180 --steps 91 --orders 4,7")]
    Campbell {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// First speed [rpm] (default 0).
        #[arg(long)]
        from_rpm: Option<f64>,
        /// Last speed [rpm] (default 1.3 × the maximum operating speed).
        #[arg(long)]
        to_rpm: Option<f64>,
        /// Number of speeds, evenly spaced, ends included (default 201).
        #[arg(long, default_value_t = 201)]
        steps: usize,
        /// Orders to draw (per speed-node revolution), comma separated; default: the engine orders and the
        /// blade orders Z and 2Z of the model.
        #[arg(long, value_delimiter = ',')]
        orders: Option<Vec<f64>>,
        /// Number of damped modes (default: all for small models, 12 otherwise).
        #[arg(long)]
        count: Option<usize>,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// The ice-class 20 % first blade-order resonance margin; exit status 1 when it fails.
    #[command(after_help = "Example:\n  torvib margin data/reference_drive_train.toml --json")]
    Margin {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Transfer function from a torque at a node to a node angle or an element torque.
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  torvib response --input engine --output shaft.from --from-hz 0.1 --to-hz 50 --points 500 --log"
    )]
    Response {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// Node where the unit torque acts.
        #[arg(long)]
        input: String,
        /// Output: a node (angle), `NODE.speed` (angular speed), an element (torque); `SHAFT.from` / `SHAFT.to`
        /// for the end torques of a distributed shaft.
        #[arg(long)]
        output: String,
        /// First frequency [Hz] (default: a tenth of the first natural frequency).
        #[arg(long)]
        from_hz: Option<f64>,
        /// Last frequency [Hz] (default: 1.5 × the sixth natural frequency, or the highest).
        #[arg(long)]
        to_hz: Option<f64>,
        /// Number of frequencies, ends included.
        #[arg(long, default_value_t = 1000)]
        points: usize,
        /// Logarithmic spacing.
        #[arg(long)]
        log: bool,
        /// Operating speed [rpm] (propeller damping); default: rated speed, else 0.
        #[arg(long)]
        speed_rpm: Option<f64>,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Steady-state vibratory torque in every element for the model's `[[excitation]]` list, across speed.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  torvib forced --from-rpm 48 --to-rpm 180 --steps 133 --plot forced.svg")]
    Forced {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// First speed [rpm] (default: the minimum operating speed × 0.8).
        #[arg(long)]
        from_rpm: Option<f64>,
        /// Last speed [rpm] (default: the maximum operating speed × 1.2).
        #[arg(long)]
        to_rpm: Option<f64>,
        /// Number of speeds.
        #[arg(long, default_value_t = 201)]
        steps: usize,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// The torsional vibration calculation a class society approves: synthesised vibratory torques and shaft
    /// stresses over speed for normal firing and each cylinder misfiring, against IACS UR M68, couplings against
    /// their limits, gear hammer and the phase diagrams; exit status 1 when a check fails.
    #[command(allow_negative_numbers = true)]
    #[command(after_help = "Example:\n  torvib tva data/geared_four_stroke.toml --plot tva.svg")]
    Tva {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// First speed [rpm] (default: 0.8 × the minimum operating speed, or 0.9 × the lowest crossing, not below
        /// 0.2 × the rated speed).
        #[arg(long)]
        from_rpm: Option<f64>,
        /// Last speed [rpm] (default: 1.05 × the rated speed, the top of IACS UR M68's range).
        #[arg(long)]
        to_rpm: Option<f64>,
        /// Evenly spaced speeds; the speeds around every crossing are added.
        #[arg(long, default_value_t = 201)]
        steps: usize,
        /// Judge the sum of the order amplitudes (the conservative option) instead of the half-range.
        #[arg(long)]
        sum_of_amplitudes: bool,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Free-free Euler–Bernoulli beam (rectangular section): roots, frequencies, exact end flexibility and the
    /// residual flexibility of the modes not retained.
    #[command(allow_negative_numbers = true)]
    #[command(
        after_help = "Example:\n  torvib beam --length 0.3 --height 0.0605 --width 0.06 --youngs-modulus 2.1e11 --density 7850 --modes 4"
    )]
    Beam {
        /// Length L [m].
        #[arg(long)]
        length: f64,
        /// Section height H (bending direction) [m].
        #[arg(long)]
        height: f64,
        /// Section width W [m].
        #[arg(long)]
        width: f64,
        /// Young's modulus E [Pa].
        #[arg(long)]
        youngs_modulus: f64,
        /// Density ρ [kg/m³].
        #[arg(long)]
        density: f64,
        /// Retained flexible modes N.
        #[arg(long, default_value_t = 5)]
        modes: usize,
        /// Output options: `--json`.
        #[command(flatten)]
        out: JsonArgs,
    },
    /// The Geislinger catalogue's dynamic stiffness and damping (thesis eqs 2.13–2.18, corrected ranges).
    #[command(after_help = "Example:\n  torvib catalogue data/bc_110_10_45.toml --omega-rad-s 50,200,690")]
    Catalogue {
        /// Coupling parameter file (TOML); the bundled BC 110/10/45 when omitted.
        coupling: Option<PathBuf>,
        /// Frequencies [rad/s], comma separated (default 0.05·ω0 … 2·ω0, 20 points).
        #[arg(long, value_delimiter = ',')]
        omega_rad_s: Option<Vec<f64>>,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// The physical coupling model: parameters, derived values (eqs A.1–A.11), static stiffness limits.
    #[command(after_help = "Example:\n  torvib coupling data/bc_110_10_45.toml")]
    Coupling {
        /// Coupling parameter file (TOML); the bundled BC 110/10/45 when omitted.
        coupling: Option<PathBuf>,
        /// Output options: `--json`, `--csv FILE`.
        #[command(flatten)]
        out: TableArgs,
    },
    /// The virtual test rig: dynamic stiffness and damping of the physical model from hysteresis loops.
    #[command(
        after_help = "Example:\n  torvib rig data/bc_110_10_45.toml --omega-rad-s 69,345,690 --amplitude-fraction 0.1"
    )]
    Rig {
        /// Coupling parameter file (TOML); the bundled BC 110/10/45 when omitted.
        coupling: Option<PathBuf>,
        /// Options of the virtual test rig: frequencies, amplitude, cells, C_d, spring height, tolerances.
        #[command(flatten)]
        rig: RigArgs,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// Fit the parameters a drawing does not give (spring height, slit area C_d·A, air fraction, slit length,
    /// mean pressure) to the catalogue's C_Tdyn(ω) and κ(ω) by bounded least squares on the virtual rig.
    #[command(
        after_help = "Example:\n  torvib calibrate data/bc_110_10_45_thesis.toml --points 6 --write my_coupling.toml\n  \
                      torvib calibrate --parameters height,area,air,length,pressure --bound air=0:0.02"
    )]
    Calibrate {
        /// Coupling parameter file (TOML); the bundled BC 110/10/45 when omitted.
        coupling: Option<PathBuf>,
        /// Options of the fit: parameters, bounds, grid, amplitude, tolerances, output file.
        #[command(flatten)]
        fit: CalibrateArgs,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        out: OutputArgs,
    },
    /// All coupling studies (catalogue sweep, loops, chamber states, static stiffness, C_d, oil) into a folder.
    #[command(after_help = "Example:\n  torvib studies data/bc_110_10_45.toml --out studies")]
    Studies {
        /// Coupling parameter file (TOML); the bundled BC 110/10/45 when omitted.
        coupling: Option<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Fewer frequencies (quick look).
        #[arg(long)]
        quick: bool,
        /// No progress on stderr (it is also hidden when stderr is not a terminal).
        #[arg(long)]
        quiet: bool,
    },
    /// Transient ice analysis: run-up, the rules' ice sequence, peak torques, linear versus nonlinear.
    #[command(after_help = "Example:\n  torvib ice --class IA --case 2 --coupling linear --out ice-case-2")]
    Ice {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// Options of the ice analysis: class, case, coupling model, propeller law, speeds, tolerance.
        #[command(flatten)]
        ice: IceArgs,
        /// Also write the time series (CSV), the plots (SVG) and an HTML page into DIR.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Output options: `--json`, `--csv FILE`, `--plot FILE.svg`.
        #[command(flatten)]
        output: OutputArgs,
    },
    /// A sweep of the transient ice analysis (class, case, speed, start angle, random), in parallel, shardable.
    #[command(
        after_help = "Example:\n  torvib ice-sweep --cases 1,2,3,4 --start-angles-deg 0,45 --json --shard 0/2 > part0.json"
    )]
    IceSweep {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// Options of the sweep: classes, cases, speeds, start angles, couplings, random cases, shard, budgets.
        #[command(flatten)]
        sweep: IceSweepArgs,
        /// Output options: `--json`, `--csv FILE`.
        #[command(flatten)]
        output: TableArgs,
    },
    /// Merge the JSON outputs of `ice-sweep --shard` runs into the full table.
    #[command(after_help = "Example:\n  torvib ice-merge part0.json part1.json --csv sweep.csv")]
    IceMerge {
        /// Shard JSON files.
        files: Vec<PathBuf>,
        /// Output options: `--json`, `--csv FILE`.
        #[command(flatten)]
        output: TableArgs,
    },
    /// Write the full report (HTML with inline SVG plots, and JSON) to a folder.
    #[command(after_help = "Example:\n  torvib report --out report")]
    Report {
        /// Model file (TOML); the bundled reference drive train when omitted.
        model: Option<PathBuf>,
        /// Output folder (created if needed).
        #[arg(long)]
        out: PathBuf,
        /// No progress bar on stderr (it is also hidden when stderr is not a terminal).
        #[arg(long)]
        quiet: bool,
    },
}

impl Command {
    /// The input files the command reads and the output paths it writes, with the option that names each.
    pub(crate) fn paths(&self) -> (Vec<&std::path::Path>, Vec<(&'static str, &std::path::Path, output::Kind)>) {
        use output::Kind::{File, Folder};
        let mut inputs: Vec<&std::path::Path> = Vec::new();
        let mut outputs = Vec::new();
        fn both<'a>(
            outputs: &mut Vec<(&'static str, &'a std::path::Path, output::Kind)>,
            option: &'static str,
            path: &'a Option<PathBuf>,
            kind: output::Kind,
        ) {
            if let Some(p) = path {
                outputs.push((option, p.as_path(), kind));
            }
        }
        let (input, out): (Option<&PathBuf>, Option<&OutputArgs>) = match self {
            Command::Modes { model, out, .. }
            | Command::Campbell { model, out, .. }
            | Command::Margin { model, out }
            | Command::Response { model, out, .. }
            | Command::Forced { model, out, .. }
            | Command::Tva { model, out, .. } => (model.as_ref(), Some(out)),
            Command::Catalogue { coupling, out, .. } | Command::Rig { coupling, out, .. } => {
                (coupling.as_ref(), Some(out))
            }
            Command::Calibrate { coupling, fit, out } => {
                both(&mut outputs, "--write", &fit.write, File);
                (coupling.as_ref(), Some(out))
            }
            Command::Ice { model, out, output, .. } => {
                both(&mut outputs, "--out", out, Folder);
                (model.as_ref(), Some(output))
            }
            Command::Coupling { coupling, out } => {
                both(&mut outputs, "--csv", &out.csv, File);
                (coupling.as_ref(), None)
            }
            Command::IceSweep { model, output, .. } => {
                both(&mut outputs, "--csv", &output.csv, File);
                (model.as_ref(), None)
            }
            Command::IceMerge { files, output } => {
                both(&mut outputs, "--csv", &output.csv, File);
                inputs.extend(files.iter().map(|f| f.as_path()));
                (None, None)
            }
            Command::Studies { coupling, out, .. } => {
                outputs.push(("--out", out.as_path(), Folder));
                (coupling.as_ref(), None)
            }
            Command::Report { model, out, .. } => {
                outputs.push(("--out", out.as_path(), Folder));
                (model.as_ref(), None)
            }
            Command::Beam { .. } => (None, None),
        };
        if let Some(o) = out {
            if let Some(p) = &o.csv {
                outputs.push(("--csv", p.as_path(), File));
            }
            if let Some(p) = &o.plot {
                outputs.push(("--plot", p.as_path(), File));
            }
        }
        inputs.extend(input.map(|p| p.as_path()));
        (inputs, outputs)
    }
}
