//! The `[ice]` section of a model file, and the whole rule ice load built from it.
//!
//! ```toml
//! [ice]
//! class = "ICE-1A"            # ice class: IA Super / ICE-1A* / 1AS, IA / ICE-1A / 1A, IB, IC, PC1 … PC7
//! case = 1                    # torque excitation case, 1–4 (default 1)
//! formula = "rule"            # "rule" (with (t0.7/D)^0.6, default) or "thesis" (eqs 2.19–2.20)
//! drive = "fixed_pitch_diesel" # controllable_pitch | fixed_pitch_diesel | fixed_pitch_turbine_or_electric
//! # bollard_speed_rpm = 127.5 # \[rpm\] n at bollard condition; default: the rule's fraction of the rated speed
//! start_time = 5.5            # \[s\] earliest first contact at this time ...
//! # start_angle_deg = 0.0    # \[deg\] ... or once the propeller has turned this far (not both)
//! # ramp_deg = 270.0         # \[deg\] linear amplitude ramps at start and end (default 0: none)
//! # settling_tolerance = 1e-3 # \[-\] the run-up has settled when speed and torques repeat to this
//! # max_settling_time = 150.0 # \[s\] simulated time after the earliest start allowed for settling
//! ```
//!
//! `start_time` and `start_angle_deg` give the *earliest* start: the time domain (`crate::transient`) runs the
//! drive train up until it has settled (see [`DEFAULT_SETTLING_TOLERANCE`]) and then lets the first blade
//! contact come when the propeller angle is ≡ `start_angle_deg` (0 with `start_time`) modulo 360°. A model
//! file must give one of the two (checked when the model is loaded); [`IceParams::build`] alone accepts neither,
//! for the frequency-domain uses of the load.
//!
//! The propeller's dimensions (D, d, P0.7, t0.7) come from the model's `[propeller]` section, the
//! number of blades and the rated speed from `[operating]`; [`IceParams::build`] takes them as
//! arguments.

use serde::{Deserialize, Serialize};

use super::class::IceClass;
use super::error::{IceError, non_negative, positive};
use super::excitation::ExcitationCase;
use super::q_max::{Formula, PropellerDrive, QMax, RulePropeller, q_max};
use super::sequence::IceSequence;

fn default_case() -> u32 {
    1
}

/// Default settling tolerance: the largest change over one propeller revolution of the propeller speed
/// (relative to the bollard speed) and of every element torque (relative to the engine's nominal torque) at which
/// the run-up counts as settled [-].
///
/// Why 1e-3: a residual ringing of relative size ε changes a response torque Q_r ≈ Q_n + ΔQ by at most about
/// ε·Q_n, so 1e-3 keeps Q_r within 0.1 % of its value from a fully settled start, five times inside the 0.5 %
/// the start-independence test asks; on the bundled reference train it is reached at about 9–10 s into the run
/// (the ringing decays by e in about 1.1 s).
pub const DEFAULT_SETTLING_TOLERANCE: f64 = 1e-3;

/// Default simulated time after the earliest start within which the run-up must settle; beyond it the run
/// stops with an error instead of waiting for ever \[s\]. Why 150 s: the reference train settles to 1e-3 about
/// 4 s after its earliest start, but with 12 cells its coupling rests on the twist limiter and the ringing decays
/// with a time constant of about 30 s, reaching 1e-3 after about 80 s.
pub const DEFAULT_MAX_SETTLING_TIME: f64 = 150.0;

/// The `[ice]` section of a model file. Unknown keys are an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IceParams {
    /// Ice class, parsed leniently (`IA`, `ICE-1A`, `1A`, `IA Super`, `ICE-1A*`, `PC5` …) [-].
    pub class: IceClass,
    /// Torque excitation case, 1–4; default 1 [-].
    #[serde(default = "default_case")]
    pub case: u32,
    /// Q_max formula: `rule` (default) or `thesis` [-].
    #[serde(default)]
    pub formula: Formula,
    /// Propeller drive, which sets the default bollard speed: `controllable_pitch`, `fixed_pitch_diesel`
    /// or `fixed_pitch_turbine_or_electric` (aliases `fixed_pitch_turbine`, `fixed_pitch_electric`);
    /// required when `bollard_speed_rpm` is absent [-].
    #[serde(default)]
    pub drive: Option<PropellerDrive>,
    /// Propeller speed n at bollard condition \[rpm\]; default: the drive's fraction of the rated speed
    /// (0.85 for fixed pitch and diesel, else 1).
    #[serde(default)]
    pub bollard_speed_rpm: Option<f64>,
    /// Earliest time of the first blade contact \[s\]; exclusive with `start_angle_deg`.
    #[serde(default)]
    pub start_time: Option<f64>,
    /// Earliest propeller angle of the first blade contact, and its phase: the contact comes at an angle ≡
    /// this modulo 360° \[deg\]; exclusive with `start_time`.
    #[serde(default)]
    pub start_angle_deg: Option<f64>,
    /// Settling tolerance, > 0; default [`DEFAULT_SETTLING_TOLERANCE`] [-].
    #[serde(default)]
    pub settling_tolerance: Option<f64>,
    /// Simulated time after the earliest start allowed for settling, > 0; default
    /// [`DEFAULT_MAX_SETTLING_TIME`] \[s\].
    #[serde(default)]
    pub max_settling_time: Option<f64>,
    /// Length of the linear amplitude ramps at the start and the end of the sequence; 0 for none
    /// (default) \[deg\].
    #[serde(default)]
    pub ramp_deg: f64,
}

/// When the milling sequence begins.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IceStart {
    /// At this time \[s\]: the simulation records the propeller angle then and calls
    /// [`IceSequence::with_start_angle`].
    Time(f64),
    /// At this propeller angle \[rad\].
    Angle(f64),
}

/// Everything the rules define for one propeller, class and case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IceLoad {
    /// The ice class.
    pub class: IceClass,
    /// The excitation case.
    pub case: ExcitationCase,
    /// The formula used for Q_max.
    pub formula: Formula,
    /// Q_max and its branch.
    pub q_max: QMax,
    /// The torque sequence (start angle set when the start is an angle).
    pub sequence: IceSequence,
    /// When it may begin at the earliest, if given.
    pub start: Option<IceStart>,
    /// Settling tolerance [-] (see [`DEFAULT_SETTLING_TOLERANCE`]).
    pub settling_tolerance: f64,
    /// Simulated time after the earliest start allowed for settling \[s\].
    pub max_settling_time: f64,
}

impl IceParams {
    /// The propeller speed at bollard condition \[rps\].
    ///
    /// # Input
    /// * `rated_speed_rpm` — nominal propeller speed n_n \[rpm\].
    pub fn bollard_speed_rps(&self, rated_speed_rpm: f64) -> Result<f64, IceError> {
        match (self.bollard_speed_rpm, self.drive) {
            (Some(rpm), _) => Ok(positive("ice.bollard_speed_rpm", rpm, "[rpm]")? / 60.0),
            (None, Some(drive)) => {
                let n_n = positive("operating.rated_speed_rpm", rated_speed_rpm, "[rpm]")? / 60.0;
                drive.bollard_speed_rps(n_n)
            }
            (None, None) => Err(IceError::MissingDrive),
        }
    }

    /// When the sequence begins, if the section says so.
    pub fn start(&self) -> Result<Option<IceStart>, IceError> {
        match (self.start_time, self.start_angle_deg) {
            (Some(time), Some(angle_deg)) => Err(IceError::TwoStarts { time, angle_deg }),
            (Some(t), None) => Ok(Some(IceStart::Time(non_negative("ice.start_time", t, "[s]")?))),
            (None, Some(a)) => {
                if !a.is_finite() {
                    return Err(IceError::NotPositive { parameter: "ice.start_angle_deg", value: a, unit: "[deg]" });
                }
                Ok(Some(IceStart::Angle(a.to_radians())))
            }
            (None, None) => Ok(None),
        }
    }

    /// Q_max and the torque sequence for a propeller.
    ///
    /// # Input
    /// * `propeller` — D, d, P0.7, t0.7 \[m\] (from `[propeller]`).
    /// * `rated_speed_rpm` — nominal propeller speed \[rpm\] (from `[operating]`).
    /// * `blades` — number of blades Z (from `[operating]`).
    ///
    /// # Examples
    /// ```
    /// use torvib::ice::{IceParams, RulePropeller};
    /// let params: IceParams = toml::from_str(r#"
    ///     class = "ICE-1A"
    ///     case = 1
    ///     drive = "fixed_pitch_diesel"
    /// "#).unwrap();
    /// let prop = RulePropeller { diameter: 4.6, hub_diameter: 1.2, pitch_07: 3.7, thickness_07: Some(0.17) };
    /// let load = params.build(&prop, 150.0, 4).unwrap();
    /// assert!((load.q_max.knm() - 85.396).abs() < 1e-3);
    /// assert_eq!(load.sequence.impacts(), 12);
    /// ```
    pub fn build(&self, propeller: &RulePropeller, rated_speed_rpm: f64, blades: u32) -> Result<IceLoad, IceError> {
        let case = ExcitationCase::new(self.class.edition(), self.case)?;
        let n = self.bollard_speed_rps(rated_speed_rpm)?;
        let q = q_max(self.class, propeller, n, self.formula)?;
        let mut sequence =
            IceSequence::new(q.torque, blades, case.excitation(blades)?, self.class.milling_revolutions())?;
        let ramp = non_negative("ice.ramp_deg", self.ramp_deg, "[deg]")?;
        if ramp > 0.0 {
            sequence = sequence.with_ramp(ramp.to_radians())?;
        }
        let start = self.start()?;
        if let Some(IceStart::Angle(theta)) = start {
            sequence = sequence.with_start_angle(theta);
        }
        let settling_tolerance =
            positive("ice.settling_tolerance", self.settling_tolerance.unwrap_or(DEFAULT_SETTLING_TOLERANCE), "[-]")?;
        let max_settling_time =
            positive("ice.max_settling_time", self.max_settling_time.unwrap_or(DEFAULT_MAX_SETTLING_TIME), "[s]")?;
        Ok(IceLoad {
            class: self.class,
            case,
            formula: self.formula,
            q_max: q,
            sequence,
            start,
            settling_tolerance,
            max_settling_time,
        })
    }
}
