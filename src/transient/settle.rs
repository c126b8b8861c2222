//! Has the run-up settled? The drive train at its operating point is periodic in the propeller angle (the engine's
//! harmonic excitation makes the torques vary within a revolution, but they repeat from one revolution to the
//! next), so the criterion compares every monitored value with its value one propeller revolution earlier:
//!
//! ```text
//! m(t) = max over the last revolution, s ∈ [t − T_rev, t], of  max_i |x_i(θ(s)) − x_i(θ(s) − 2π)| / X_i
//! ```
//!
//! with x_i the propeller speed (X = the bollard speed) and every element torque (X = the engine's nominal
//! torque), θ the propeller angle, and values one revolution back interpolated linearly in θ between samples.
//! The run-up has settled when m(t) ≤ the tolerance.

use std::collections::VecDeque;
use std::f64::consts::TAU;

/// Sampling interval of the monitor \[s\]: 1 ms resolves the 7th engine order at full speed with ≈ 60 samples
/// per period, so the linear interpolation one revolution back errs by < 1e-3 of the harmonic's amplitude.
pub const SAMPLE_STEP: f64 = 1e-3;

/// One monitor sample.
#[derive(Debug, Clone)]
struct Sample {
    /// Time \[s\].
    t: f64,
    /// Propeller angle \[rad\].
    theta: f64,
    /// Monitored values (SI).
    values: Vec<f64>,
    /// Largest scaled change from one revolution earlier and the value it is in; `None` while there is no
    /// sample a revolution back.
    change: Option<(f64, usize)>,
}

/// The settling monitor.
#[derive(Debug, Clone)]
pub struct Monitor {
    /// Names of the monitored values.
    names: Vec<String>,
    /// Reference scale of each value (SI).
    scales: Vec<f64>,
    samples: VecDeque<Sample>,
}

impl Monitor {
    /// A monitor of values named `names`, each judged relative to its `scales` entry (same unit).
    pub fn new(names: Vec<String>, scales: Vec<f64>) -> Monitor {
        Monitor { names, scales, samples: VecDeque::new() }
    }

    /// Add the sample at time `t` \[s\], propeller angle `theta` \[rad\] (non-decreasing in time).
    pub fn push(&mut self, t: f64, theta: f64, values: Vec<f64>) {
        let back = theta - TAU;
        let change = self.at_angle(back).map(|old| {
            values
                .iter()
                .zip(&old)
                .zip(&self.scales)
                .enumerate()
                .map(|(i, ((v, o), s))| ((v - o).abs() / s, i))
                .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
        });
        self.samples.push_back(Sample { t, theta, values, change });
        // two revolutions of history are enough: the changes of the last one compare with the one before
        while self.samples.len() > 2 && self.samples[1].theta < theta - 2.0 * TAU {
            self.samples.pop_front();
        }
    }

    /// The monitored values at propeller angle `theta`, interpolated between samples; `None` outside the history.
    fn at_angle(&self, theta: f64) -> Option<Vec<f64>> {
        let k = self.samples.partition_point(|s| s.theta < theta);
        if k == 0 || k == self.samples.len() {
            return None;
        }
        let (a, b) = (&self.samples[k - 1], &self.samples[k]);
        let f = if b.theta > a.theta { (theta - a.theta) / (b.theta - a.theta) } else { 0.0 };
        Some(a.values.iter().zip(&b.values).map(|(x, y)| x + f * (y - x)).collect())
    }

    /// The settling measure m over the last revolution [-] and the name of the value that sets it; `None` until
    /// two revolutions have been sampled.
    pub fn measure(&self) -> Option<(f64, &str)> {
        let last = self.samples.back()?;
        let mut worst = (0.0, 0);
        for s in self.samples.iter().rev().take_while(|s| s.theta >= last.theta - TAU) {
            let c = s.change?;
            if c.0 > worst.0 {
                worst = c;
            }
        }
        Some((worst.0, &self.names[worst.1]))
    }

    /// Time of the latest sample \[s\].
    pub fn last_time(&self) -> Option<f64> {
        self.samples.back().map(|s| s.t)
    }
}

/// The first propeller angle after `theta` that is ≡ `phase` modulo 2π \[rad\].
pub fn next_angle_at_phase(theta: f64, phase: f64) -> f64 {
    // a margin of 1e-6 rad keeps the event ahead of the solver's current angle
    phase + TAU * ((theta + 1e-6 - phase) / TAU).ceil()
}

/// When the ice began and how settled the train was.
#[derive(Debug, Clone, PartialEq)]
pub struct Settling {
    /// Settling tolerance [-].
    pub tolerance: f64,
    /// Simulated time after the earliest start allowed for settling \[s\].
    pub max_time: f64,
    /// Time of the earliest start (the model's `start_time`, or when the propeller passed `start_angle_deg`) \[s\].
    pub earliest_time: f64,
    /// Time the criterion first held \[s\].
    pub settled_time: f64,
    /// The measure then [-].
    pub measure_at_settled: f64,
    /// Time of the first blade contact \[s\].
    pub start_time: f64,
    /// Propeller angle at the first contact, from rest \[rad\].
    pub start_angle: f64,
    /// The contact's phase: the start angle modulo 2π \[rad\].
    pub phase: f64,
    /// The ringing left: the measure over the revolution before the first contact [-].
    pub measure_at_start: f64,
    /// The value that sets it.
    pub worst: String,
}

/// The earliest start of the ice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Earliest {
    /// At this time \[s\].
    Time(f64),
    /// Once the propeller angle reaches this \[rad\].
    Angle(f64),
}

/// The run-up's wait for a settled operating point, and the first contact it then arms.
///
/// Why a fixed phase: the engine's harmonics are periodic in the crank angle and the settled train is periodic in
/// it too, so the state at a given propeller angle modulo 2π is the same whenever the contact comes; letting the
/// first contact come at the first angle ≡ the phase after settling makes the state at the contact, and so Q_r,
/// independent of the earliest start (up to the ringing left, which the tolerance bounds).
#[derive(Debug, Clone)]
pub struct Waiter {
    monitor: Monitor,
    /// Channel indices monitored: the propeller speed first, then the element torques.
    channels: Vec<usize>,
    earliest: Earliest,
    earliest_time: Option<f64>,
    phase: f64,
    tolerance: f64,
    max_time: f64,
    settled: Option<(f64, f64)>,
    armed: bool,
    done: bool,
}

impl Waiter {
    /// A wait for the channels `keys` (the element torques among them) with `speed` the propeller speed channel's index;
    /// `bollard_speed` [rad/s] and `nominal_torque` [N·m] scale the changes.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        keys: &[super::ChannelKey],
        speed: usize,
        bollard_speed: f64,
        nominal_torque: f64,
        earliest: Earliest,
        phase: f64,
        tolerance: f64,
        max_time: f64,
    ) -> Waiter {
        let mut channels = vec![speed];
        channels.extend((0..keys.len()).filter(|&k| keys[k].is_element_torque()));
        let scales = channels.iter().map(|&k| if k == speed { bollard_speed } else { nominal_torque }).collect();
        let monitor = Monitor::new(channels.iter().map(|&k| keys[k].to_string()).collect(), scales);
        let earliest_time = match earliest {
            Earliest::Time(t) => Some(t),
            Earliest::Angle(_) => None,
        };
        Waiter {
            monitor,
            channels,
            earliest,
            earliest_time,
            phase,
            tolerance,
            max_time,
            settled: None,
            armed: false,
            done: false,
        }
    }

    /// Whether the monitor still wants samples (until the first contact).
    pub fn sampling(&self) -> bool {
        !self.done
    }

    /// A sample at time `t` \[s\], propeller angle `theta` \[rad\] with every channel's value `values`.
    pub fn sample(&mut self, t: f64, theta: f64, values: &[f64]) {
        self.monitor.push(t, theta, self.channels.iter().map(|&k| values[k]).collect());
        if let Earliest::Angle(a) = self.earliest
            && self.earliest_time.is_none()
            && theta >= a
        {
            self.earliest_time = Some(t);
        }
        if self.settled.is_none()
            && self.earliest_time.is_some_and(|e| t >= e)
            && let Some((m, _)) = self.monitor.measure()
            && m <= self.tolerance
        {
            self.settled = Some((t, m));
        }
    }

    /// Once settled and not yet armed: the propeller angle of the first contact, the first after `theta` \[rad\]
    /// (the solver's current angle) at the phase; the contact is then armed.
    pub fn arm(&mut self, theta: f64) -> Option<f64> {
        if self.armed || self.settled.is_none() {
            return None;
        }
        self.armed = true;
        let from = match self.earliest {
            Earliest::Angle(a) => theta.max(a - 1e-6),
            Earliest::Time(_) => theta,
        };
        Some(next_angle_at_phase(from, self.phase))
    }

    /// An error message once `t` \[s\] is past the time allowed for settling.
    pub fn overdue(&self, t: f64) -> Option<String> {
        if self.settled.is_some() || t <= self.earliest_time.unwrap_or(0.0) + self.max_time {
            return None;
        }
        let left = self.monitor.measure().map_or("not measured".to_string(), |(m, name)| {
            format!("the change over one propeller revolution is still {m:.2e} (in `{name}`)")
        });
        Some(match self.earliest_time {
            Some(e) => format!(
                "the drive train did not settle within max_settling_time = {} s after the earliest start at {e} s \
                 (t = {t:.3} s): {left}, above settling_tolerance = {:e}",
                self.max_time, self.tolerance
            ),
            None => format!(
                "the propeller did not reach the earliest start angle within max_settling_time = {} s (t = {t:.3} s)",
                self.max_time
            ),
        })
    }

    /// The record of the start, at the first contact at time `t` \[s\] and propeller angle `theta` \[rad\];
    /// sampling stops.
    pub fn finish(&mut self, t: f64, theta: f64) -> Option<Settling> {
        self.done = true;
        let (settled_time, measure_at_settled) = self.settled?;
        // an angle a rounding error off a whole turn has the phase 0
        let phase = theta.rem_euclid(TAU);
        let phase = if phase < 1e-9 || TAU - phase < 1e-9 { 0.0 } else { phase };
        let (measure_at_start, worst) =
            self.monitor.measure().map_or((f64::NAN, String::new()), |(m, n)| (m, n.into()));
        Some(Settling {
            tolerance: self.tolerance,
            max_time: self.max_time,
            earliest_time: self.earliest_time.unwrap_or(settled_time),
            settled_time,
            measure_at_settled,
            start_time: t,
            start_angle: theta,
            phase,
            measure_at_start,
            worst,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_signal_measures_zero_and_a_decaying_ringing_its_size() {
        // θ = ω t; x = 7th order harmonic (periodic in θ) + a ringing e^{−t} sin(2π·3.3 t)
        let w = 13.0;
        let run = |ringing: f64| {
            let mut m = Monitor::new(vec!["x".into()], vec![1.0]);
            for k in 0..2000 {
                let t = k as f64 * SAMPLE_STEP;
                let th = w * t;
                let x = (7.0 * th).cos() + ringing * (-t).exp() * (TAU * 3.3 * t).sin();
                m.push(t, th, vec![x]);
            }
            m.measure().map(|(v, _)| v).unwrap()
        };
        // periodic: only the interpolation error, (Δθ·7)²/8 of the amplitude
        let h = 7.0 * w * SAMPLE_STEP;
        assert!(run(0.0) <= h * h / 8.0 * 1.01, "{}", run(0.0));
        // ringing of size r: the change over a revolution is at most 2r and more than r·|…| here
        let r = 1e-2;
        let m = run(r);
        assert!(m > 0.5 * r * (-2.0f64).exp() && m < 2.0 * r, "{m}");
        assert_eq!(next_angle_at_phase(7.0, 1.0), 1.0 + TAU);
        assert_eq!(next_angle_at_phase(0.5, 1.0), 1.0);
    }
}
