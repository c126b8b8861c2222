//! Sweeps of the transient ice analysis: over ice class, excitation case, speed, the sequence's start angle and
//! random parameters with a fixed seed, run in parallel (rayon) with a progress bar on stderr.
//!
//! Every case has a fixed index in the full cartesian product (then the random cases), and its random values
//! depend only on (seed, index), so a sweep can be split into shards (`--shard I/N` runs the cases with
//! index ≡ I mod N) on separate machines — a Slurm array job (`--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`)
//! or a Kubernetes indexed Job (`--shard $JOB_COMPLETION_INDEX/N`) — and the shards' JSON outputs merge into
//! exactly the table one run gives ([`merge`]).

use super::{CouplingChoice, TransientOptions, run};
use crate::error::{Error, InputError};
use crate::ice::IceClass;
use crate::la::dense::XorShift;
use crate::model::Model;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Ice classes (default: the model's).
    pub classes: Vec<IceClass>,
    /// Excitation cases.
    pub cases: Vec<u32>,
    /// Speed set-point factors [-].
    pub speed_factors: Vec<f64>,
    /// Start angles of the sequence \[deg\].
    pub start_angles_deg: Vec<f64>,
    /// Coupling models.
    pub couplings: Vec<CouplingChoice>,
    /// Additional random cases: start angle uniform in one blade pitch, speed factor uniform in [0.9, 1.0].
    pub random: usize,
    /// Seed of the random cases.
    pub seed: u64,
}

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepCase {
    /// Index in the full sweep.
    pub index: usize,
    /// Ice class (as the rules name it).
    pub class: String,
    /// Excitation case.
    pub case: u32,
    /// Speed factor [-].
    pub speed_factor: f64,
    /// Start angle: the first contact's propeller phase after settling, added to the model's \[deg\].
    pub start_angle_deg: f64,
    /// Coupling: "hydraulic" or "linear@ω".
    pub coupling: String,
    /// Whether the case is one of the random ones.
    pub random: bool,
}

/// The result of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The case.
    pub case: SweepCase,
    /// Q_max [kN·m].
    pub q_max_knm: f64,
    /// Blade impacts.
    pub impacts: u32,
    /// (element, max, min, Q_r) [N·m].
    pub elements: Vec<(String, f64, f64, f64)>,
    /// Limiter engaged during the ice window.
    pub twist_limiter_engaged: bool,
    /// Solver steps.
    pub steps: usize,
    /// Energy balance error [-].
    pub energy_error: f64,
}

/// A sweep's (or a shard's) output document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepOutput {
    /// Model name.
    pub model: String,
    /// Total number of cases in the full sweep.
    pub total_cases: usize,
    /// Shard (index, count).
    pub shard: (usize, usize),
    /// Fingerprint of the canonical model, the sweep's options and the torvib version ([`fingerprint`]); shards
    /// merge only when theirs agree.
    pub fingerprint: String,
    /// Rows of this shard, by case index.
    pub rows: Vec<SweepRow>,
}

fn coupling_label(c: CouplingChoice) -> String {
    match c {
        CouplingChoice::Hydraulic => "hydraulic".into(),
        CouplingChoice::Linear { reference_frequency } => format!("linear@{reference_frequency}"),
    }
}

fn parse_coupling(s: &str) -> CouplingChoice {
    match s.strip_prefix("linear@").and_then(|w| w.parse().ok()) {
        Some(w) => CouplingChoice::Linear { reference_frequency: w },
        None => CouplingChoice::Hydraulic,
    }
}

/// All cases of a sweep, in index order.
pub fn cases(spec: &SweepSpec, blades: u32) -> Vec<SweepCase> {
    let mut out = Vec::new();
    for class in &spec.classes {
        for &case in &spec.cases {
            for &sf in &spec.speed_factors {
                for &a in &spec.start_angles_deg {
                    for &c in &spec.couplings {
                        out.push(SweepCase {
                            index: out.len(),
                            class: class.to_string(),
                            case,
                            speed_factor: sf,
                            start_angle_deg: a,
                            coupling: coupling_label(c),
                            random: false,
                        });
                    }
                }
            }
        }
    }
    let base = out.len();
    for r in 0..spec.random {
        let index = base + r;
        // the random values of a case depend only on (seed, index): identical in any shard
        let mut rng = XorShift::new(spec.seed ^ (0x9e37_79b9_7f4a_7c15u64.wrapping_mul(index as u64 + 1)));
        let u1 = 0.5 * (rng.next_f64() + 1.0);
        let u2 = 0.5 * (rng.next_f64() + 1.0);
        let class = &spec.classes[r % spec.classes.len().max(1)];
        let case = spec.cases[r % spec.cases.len().max(1)];
        let c = spec.couplings[r % spec.couplings.len().max(1)];
        out.push(SweepCase {
            index,
            class: class.to_string(),
            case,
            speed_factor: 0.9 + 0.1 * u2,
            start_angle_deg: u1 * 360.0 / f64::from(blades.max(1)),
            coupling: coupling_label(c),
            random: true,
        });
    }
    out
}

/// Run the cases of shard `(index, count)` in parallel, with a case counter on stderr (indicatif hides it when
/// stderr is not a terminal).
pub fn run_sweep(
    model: &Model,
    spec: &SweepSpec,
    shard: (usize, usize),
    base: &TransientOptions,
) -> Result<SweepOutput, Error> {
    run_sweep_with(model, spec, shard, base, indicatif::ProgressBar::new(0))
}

/// [`run_sweep`] counting the cases on `bar` (e.g. [`indicatif::ProgressBar::hidden`] for `--quiet`). Every case
/// has the step and wall-clock budgets of `base`.
pub fn run_sweep_with(
    model: &Model,
    spec: &SweepSpec,
    shard: (usize, usize),
    base: &TransientOptions,
    bar: indicatif::ProgressBar,
) -> Result<SweepOutput, Error> {
    let params = model
        .ice_params
        .clone()
        .ok_or_else(|| InputError::key(&model.source, "ice", "missing: a sweep needs the [ice] section"))?;
    let blades = model.operating.as_ref().and_then(|o| o.blades).unwrap_or(1);
    let all = cases(spec, blades);
    let mine: Vec<&SweepCase> = all.iter().filter(|c| c.index % shard.1 == shard.0).collect();
    bar.set_length(mine.len() as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("ice sweep {bar:30} {pos}/{len} cases ({elapsed}, eta {eta})")
    {
        bar.set_style(style);
    }
    let rows: Vec<SweepRow> = mine
        .par_iter()
        .map(|c| -> Result<SweepRow, Error> {
            let mut p = params.clone();
            p.class = c.class.parse().map_err(|e: crate::ice::IceError| e.into_input_error(&model.source))?;
            p.case = c.case;
            let load = model.ice_load(&p)?;
            // the start angle shifts the propeller phase at which the first contact comes once the run-up has settled
            let opts = TransientOptions {
                coupling: parse_coupling(&c.coupling),
                ice: Some(load),
                start_angle: None,
                start_offset: c.start_angle_deg.to_radians(),
                speed_factor: c.speed_factor,
                // the cases run in parallel: one counter of cases, not one spinner each
                progress: None,
                ..base.clone()
            };
            let r = run(model, &opts).map_err(|e| match e {
                // a stopped case names itself: which of the sweep's runs could not finish
                Error::Compute(crate::error::ComputeError::Stopped {
                    context,
                    reason,
                    t,
                    steps,
                    rejected,
                    jacobians,
                    lu,
                }) => Error::Compute(crate::error::ComputeError::Stopped {
                    context: format!(
                        "{context} of sweep case {} ({} case {}, speed × {}, start {}°, {} coupling)",
                        c.index, c.class, c.case, c.speed_factor, c.start_angle_deg, c.coupling
                    ),
                    reason,
                    t,
                    steps,
                    rejected,
                    jacobians,
                    lu,
                }),
                other => other,
            })?;
            bar.inc(1);
            Ok(SweepRow {
                case: (*c).clone(),
                q_max_knm: r.q_max.unwrap_or(0.0) / 1e3,
                impacts: r.impacts.unwrap_or(0),
                elements: r
                    .peaks
                    .iter()
                    .map(|p| (p.name.clone(), p.max_torque, p.min_torque, p.response_torque))
                    .collect(),
                twist_limiter_engaged: r.limiter_engaged.1,
                steps: r.stats.n_steps,
                energy_error: r.energy.relative_error(),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    bar.finish_and_clear();
    Ok(SweepOutput {
        model: model.name.clone(),
        total_cases: all.len(),
        shard,
        fingerprint: fingerprint(model, spec, base),
        rows,
    })
}

/// Fingerprint of a sweep: FNV-1a (64 bit) over the canonical form of the validated model, the sweep's options,
/// the base transient options and the torvib version, as 16 hex digits.
///
/// The canonical form is the `Debug` text of the validated structures (every number in its shortest round-trip
/// form, every list in file order), with the paths the model and its coupling files were read from left out: the
/// same model read from another folder or machine gives the same fingerprint, while two models that merely share
/// a name, or one model swept with other classes, cases, angles or couplings, do not.
pub fn fingerprint(model: &Model, spec: &SweepSpec, base: &TransientOptions) -> String {
    let mut canonical = model.clone();
    canonical.source.clear();
    for e in &mut canonical.elements {
        if let crate::model::ElementKind::CatalogueCoupling(crate::coupling::CouplingRecord {
            physical: Some(c), ..
        }) = &mut e.kind
        {
            c.source.clear();
        }
    }
    // the progress display is no part of the sweep's identity (its Debug text holds the display's state), nor
    // are the budgets: they change no result, they only end a run that cannot finish
    let base = TransientOptions {
        progress: None,
        max_steps: super::DEFAULT_MAX_STEPS,
        max_wall_time: super::DEFAULT_MAX_WALL_TIME,
        ..base.clone()
    };
    let text = format!("torvib {}\n{canonical:?}\n{spec:?}\n{base:?}", env!("CARGO_PKG_VERSION"));
    // FNV-1a 64: offset basis and prime from the FNV reference (Fowler, Noll, Vo; IETF draft-eastlake-fnv)
    let hash =
        text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3));
    format!("{hash:016x}")
}

/// Which sweep a shard output belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepIdentity {
    /// The sweep's number of cases.
    pub cases: usize,
    /// The model's name.
    pub model: String,
    /// The sweep's fingerprint.
    pub fingerprint: String,
}

impl SweepIdentity {
    fn of(s: &SweepOutput) -> Box<Self> {
        Box::new(SweepIdentity { cases: s.total_cases, model: s.model.clone(), fingerprint: s.fingerprint.clone() })
    }
}

/// Why shard outputs do not merge into one sweep.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// No shard outputs were given.
    #[error("no shard outputs to merge")]
    NoShards,
    /// A shard is of another sweep than the first one.
    #[error(
        "shard {}/{} belongs to another sweep ({} cases of `{}`, fingerprint {}; the first shard's: {} cases of \
         `{}`, fingerprint {}): another model, other sweep options or another torvib version",
        shard.0,
        shard.1,
        this.cases,
        this.model,
        this.fingerprint,
        first.cases,
        first.model,
        first.fingerprint
    )]
    OtherSweep {
        /// The shard (I, N).
        shard: (usize, usize),
        /// Its sweep (boxed: the error stays small on the success path).
        this: Box<SweepIdentity>,
        /// The first shard's sweep.
        first: Box<SweepIdentity>,
    },
    /// Case `index` is in none of the shards, or in more than one.
    #[error("case {index} is missing or repeated in the shards")]
    MissingOrRepeated {
        /// The case's index in the sweep.
        index: usize,
    },
    /// The shards hold fewer (or more) cases than the sweep has.
    #[error("the shards hold {held} of {total} cases")]
    Incomplete {
        /// Cases in the shards.
        held: usize,
        /// Cases of the sweep.
        total: usize,
    },
}

/// Merge shard outputs into the full table; fails if a case is missing or repeated, or the shards disagree.
pub fn merge(parts: &[SweepOutput]) -> Result<SweepOutput, MergeError> {
    let first = parts.first().ok_or(MergeError::NoShards)?;
    let total = first.total_cases;
    let mut rows: Vec<SweepRow> = Vec::with_capacity(total);
    for p in parts {
        if p.total_cases != total || p.model != first.model || p.fingerprint != first.fingerprint {
            return Err(MergeError::OtherSweep {
                shard: p.shard,
                this: SweepIdentity::of(p),
                first: SweepIdentity::of(first),
            });
        }
        rows.extend(p.rows.iter().cloned());
    }
    rows.sort_by_key(|r| r.case.index);
    for (i, r) in rows.iter().enumerate() {
        if r.case.index != i {
            return Err(MergeError::MissingOrRepeated { index: i });
        }
    }
    if rows.len() != total {
        return Err(MergeError::Incomplete { held: rows.len(), total });
    }
    Ok(SweepOutput {
        model: first.model.clone(),
        total_cases: total,
        shard: (0, 1),
        fingerprint: first.fingerprint.clone(),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::reference_model;

    fn spec() -> SweepSpec {
        SweepSpec {
            classes: vec!["IA".parse().unwrap()],
            cases: vec![1],
            speed_factors: vec![1.0],
            start_angles_deg: vec![0.0],
            couplings: vec![CouplingChoice::Hydraulic],
            random: 0,
            seed: 1,
        }
    }

    #[test]
    fn the_fingerprint_ignores_where_the_model_was_read_from_and_sees_every_change_of_model_or_options() {
        let base = TransientOptions::default();
        let model = reference_model();
        let fp = fingerprint(&model, &spec(), &base);
        assert_eq!(fp.len(), 16);
        let mut moved = model.clone();
        moved.source = "/elsewhere/reference_drive_train.toml".into();
        assert_eq!(fingerprint(&moved, &spec(), &base), fp, "the same model in another folder");
        // the smallest change of one inertia (one unit in the last place) is another model
        let mut changed = model.clone();
        changed.nodes[0].inertia = f64::from_bits(changed.nodes[0].inertia.to_bits() + 1);
        assert_ne!(fingerprint(&changed, &spec(), &base), fp);
        let mut other = spec();
        other.start_angles_deg = vec![15.0];
        assert_ne!(fingerprint(&model, &other, &base), fp);
        let mut other = spec();
        other.seed = 2;
        assert_ne!(fingerprint(&model, &other, &base), fp);
    }
}
