//! The same drive train linearised at the bollard operating point, driven by the same ice torque, solved
//! (i) in the time domain by the built-in solver and (ii) in the frequency domain (FFT of the ice torque ×
//! transfer functions, inverse FFT), against the nonlinear run.
//!
//! Linearisation: the time-domain right-hand side, with the engine harmonics off and the ice removed, is
//! differentiated by central differences at the state where the ice begins (x̃' = A·δx̃ + B·u, u the ice torque
//! on the propeller); the torque channels likewise (y = y₀ + C·δx̃). The absolute angle of the reference DOF
//! only integrates its speed and drives nothing once the harmonics are off, so it is dropped. The governor is
//! linearised as it is there (at bollard it saturates, so its gain vanishes). The ice torque is the sequence at
//! the constant speed of the operating point, u(t) = T_ice(ω₀·(t − t₀)): the nonlinear run stretches it in time
//! as the propeller slows, the linear ones cannot.
//!
//! Frequency domain: u is sampled at Δt over a window padded with zeros so that the response has decayed
//! (to below 1e-6 of its peak) before the window ends — the FFT's circular convolution is then the linear one;
//! the remaining tail is reported. H(ω) = C(iωI − A)⁻¹B by the balanced eigen-decomposition of A.

use super::{ChannelKey, CouplingQuantity, TransientOptions, TransientResult, build, channels};
use crate::error::{ComputeError, Error};
use crate::la::dense::balance;
use crate::model::Model;
use crate::solver::{EventDirection, EventSpec, OdeSystem, Radau5, Radau5Options, Rhs, Stop, Tolerance};
use faer::prelude::*;
use faer::{Mat, c64};
use rustfft::FftPlanner;
use std::ops::ControlFlow;

/// The linearised model.
pub struct Linearised {
    /// A (states × states), the reference angle removed.
    pub a: Mat<f64>,
    /// B (states × 1): the ice torque input.
    pub b: Vec<f64>,
    /// C (channels × states) for the torque channels.
    pub c: Mat<f64>,
    /// y₀ of the torque channels [N·m].
    pub y0: Vec<f64>,
    /// The torque channels (C's rows).
    pub keys: Vec<ChannelKey>,
    /// Propeller speed at the operating point [rad/s].
    pub omega0: f64,
    /// The ice torque u(t − t₀) [N·m].
    pub ice: crate::ice::IceSequence,
    /// The propeller node's speed channel, and the engine's torque channel with its torque limit [N·m] (for the
    /// explanation's figures).
    pub mechanisms: Mechanisms,
}

/// Where the explanation finds the figures of each mechanism in the nonlinear run.
#[derive(Debug, Clone, Default)]
pub struct Mechanisms {
    /// The propeller node's speed channel.
    pub propeller_speed: Option<ChannelKey>,
    /// The engine's torque limit [N·m].
    pub engine_torque_limit: Option<f64>,
    /// The physical coupling's figures.
    pub coupling: Option<CouplingFigures>,
}

/// The physical coupling's figures the explanation compares the run with.
#[derive(Debug, Clone)]
pub struct CouplingFigures {
    /// Element name.
    pub name: String,
    /// Limiter angle φ_lim \[rad\].
    pub limiter_angle: f64,
    /// The catalogue's C_Tstat [N·m/rad].
    pub static_stiffness: f64,
    /// The static stiffness of its springs alone (free oil) [N·m/rad].
    pub spring_stiffness: f64,
}

/// Linear responses to the ice torque, and the comparison.
#[derive(Debug, Clone)]
pub struct LinearComparison {
    /// Channel names (torques).
    pub names: Vec<String>,
    /// Times from the first contact \[s\].
    pub time: Vec<f64>,
    /// Linear time-domain responses y₀ + C·δx [N·m] per channel.
    pub time_domain: Vec<Vec<f64>>,
    /// Frequency-domain responses per channel, on the same times [N·m].
    pub frequency_domain: Vec<Vec<f64>>,
    /// FFT length and sampling interval \[s\].
    pub fft: (usize, f64),
    /// Largest response in the last 10 % of the FFT window, relative to the peak response [-].
    pub tail: f64,
    /// (max, min) per channel: nonlinear, linear TD, linear FD [N·m].
    pub peaks: Vec<[(f64, f64); 3]>,
    /// Text explaining where and why the answers differ.
    pub explanation: Vec<String>,
    /// Solver steps of the linear time-domain run.
    pub steps: usize,
}

/// Linearise at the operating point where the ice begins in `nonlinear` (re-run without harmonics and ice).
pub fn linearise(model: &Model, opts: &TransientOptions, nonlinear: &TransientResult) -> Result<Linearised, Error> {
    let x0 = nonlinear
        .state_at_ice
        .clone()
        .ok_or_else(|| ComputeError::failed("linearisation", "the nonlinear run has no ice sequence"))?;
    let t0 = nonlinear.ice_window.map_or(0.0, |w| w[0]);
    let lin_opts = TransientOptions { harmonics: false, ..opts.clone() };
    let mut dt = build(model, &lin_opts)?;
    let p = dt.propeller().ok_or_else(|| ComputeError::failed("linearisation", "no propeller"))?.clone();
    let seq = p.ice.ok_or_else(|| ComputeError::failed("linearisation", "no ice load"))?;
    if let Some(pp) = dt.propeller_mut() {
        pp.ice = None;
        pp.next_breakpoint = None;
    }
    let n_all = dt.n();
    let ie = dt.i_energy();
    let xt0 = dt.transformed(&x0);
    let keep: Vec<usize> = (0..ie).filter(|&i| i != dt.reference_position()).collect();
    let n = keep.len();
    let scale: Vec<f64> =
        (0..n_all).map(|i| dt.atol.get(i).copied().unwrap_or(1.0) * 1e3 + 1e-6 * xt0[i].abs()).collect();
    let mut f = |x: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; n_all];
        dt.rhs(t0, x, &mut out);
        out
    };
    let mut a = Mat::<f64>::zeros(n, n);
    for (jj, &j) in keep.iter().enumerate() {
        let h = scale[j];
        let mut xp = xt0.clone();
        xp[j] += h;
        let mut xm = xt0.clone();
        xm[j] -= h;
        let (fp, fm) = (f(&xp), f(&xm));
        for (ii, &i) in keep.iter().enumerate() {
            a[(ii, jj)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    // B: a unit torque on the propeller node, through D⁻¹ and R⁻¹
    let (dp, sp) = p.dof;
    let mut force = vec![0.0; n_all];
    force[dt.nd + dp] = sp;
    let mut b_all = vec![0.0; n_all];
    dt.transformed_rate(&mut force, &mut b_all);
    let b: Vec<f64> = keep.iter().map(|&i| b_all[i]).collect();
    // outputs
    let keys_all = channels::keys(&dt);
    let torque_idx: Vec<usize> = (0..keys_all.len())
        .filter(|&k| keys_all[k].is_element_torque() && keys_all[k] != ChannelKey::EngineTorque)
        .collect();
    let y = |dt: &mut super::DriveTrain, xt: &[f64]| -> Vec<f64> {
        let x = dt.physical(xt);
        let v = channels::values(dt, t0, &x);
        torque_idx.iter().map(|&k| v[k]).collect()
    };
    let y0 = y(&mut dt, &xt0);
    let mut c = Mat::<f64>::zeros(torque_idx.len(), n);
    for (jj, &j) in keep.iter().enumerate() {
        let h = scale[j];
        let mut xp = xt0.clone();
        xp[j] += h;
        let mut xm = xt0.clone();
        xm[j] -= h;
        let (yp, ym) = (y(&mut dt, &xp), y(&mut dt, &xm));
        for k in 0..torque_idx.len() {
            c[(k, jj)] = (yp[k] - ym[k]) / (2.0 * h);
        }
    }
    let omega0 = x0[dt.nd + dp] * sp;
    Ok(Linearised {
        a,
        b,
        c,
        y0,
        keys: torque_idx.iter().map(|&k| keys_all[k].clone()).collect(),
        omega0,
        ice: seq.with_start_angle(0.0),
        mechanisms: Mechanisms {
            propeller_speed: model
                .propeller
                .as_ref()
                .map(|p| ChannelKey::NodeSpeed { node: model.nodes[p.node].name.clone() }),
            engine_torque_limit: model.engine.as_ref().map(|e| e.torque_limit),
            coupling: model.physical_coupling().map(|(i, c)| CouplingFigures {
                name: model.elements[i].name.clone(),
                limiter_angle: c.max_twist,
                static_stiffness: c.catalogue.static_stiffness,
                spring_stiffness: crate::coupling::hydraulic::statics::free_oil_stiffness(c),
            }),
        },
    })
}

/// The linear ODE δx' = A·δx + B·u(t) with the ice pulse boundaries as time events.
struct LinearSystem<'a> {
    lin: &'a Linearised,
    breaks: Vec<f64>,
}

impl LinearSystem<'_> {
    fn input(&self, t: f64) -> f64 {
        self.lin.ice.torque_at_angle(self.lin.omega0 * t)
    }
}

impl Rhs for LinearSystem<'_> {
    fn nstates(&self) -> usize {
        self.lin.b.len()
    }
    fn rhs(&mut self, t: f64, x: &[f64], out: &mut [f64]) {
        let u = self.input(t);
        let n = x.len();
        for i in 0..n {
            let mut s = self.lin.b[i] * u;
            for j in 0..n {
                s += self.lin.a[(i, j)] * x[j];
            }
            out[i] = s;
        }
    }
}

impl OdeSystem for LinearSystem<'_> {
    fn n_events(&self) -> usize {
        self.breaks.len()
    }
    fn event_spec(&self, _k: usize) -> EventSpec {
        EventSpec { direction: EventDirection::Rising, terminal: true }
    }
    fn events(&mut self, t: f64, _x: &[f64], g: &mut [f64]) {
        for (k, b) in self.breaks.iter().enumerate() {
            g[k] = t - b;
        }
    }
}

/// Solve the linearised model both ways and compare with the nonlinear run.
pub fn compare(
    lin: &Linearised,
    nonlinear: &TransientResult,
    after: f64,
    dt_out: f64,
) -> Result<LinearComparison, Error> {
    let n = lin.b.len();
    let duration = lin.ice.duration() / lin.omega0;
    let t_end = duration + after;
    let steps_out = (t_end / dt_out).ceil() as usize + 1;
    let time: Vec<f64> = (0..steps_out).map(|k| k as f64 * dt_out).collect();
    // (i) time domain
    let breaks: Vec<f64> =
        lin.ice.breakpoints().iter().map(|b| b / lin.omega0).filter(|&t| t > 0.0 && t < t_end).collect();
    let mut sys = LinearSystem { lin, breaks };
    let opts = Radau5Options {
        rtol: Tolerance::Scalar(1e-8),
        atol: Tolerance::Scalar(1e-12),
        max_steps: 2_000_000,
        ..Radau5Options::default()
    };
    let mut solver =
        Radau5::new(&sys, 0.0, &vec![0.0; n], opts).map_err(|e| ComputeError::solver("linear time domain", e))?;
    let mut states: Vec<Vec<f64>> = Vec::with_capacity(steps_out);
    let mut next = 0usize;
    loop {
        let stop = solver
            .integrate(&mut sys, t_end, |view| {
                while next < steps_out && time[next] <= view.t() + 1e-12 {
                    let mut xs = vec![0.0; n];
                    if view.interpolate(time[next].min(view.t()), &mut xs).is_ok() {
                        states.push(xs);
                    }
                    next += 1;
                }
                ControlFlow::Continue(())
            })
            .map_err(|e| ComputeError::solver("linear time domain", e))?;
        match stop {
            Stop::Event(_) => solver.system_changed(),
            _ => break,
        }
    }
    while states.len() < steps_out {
        states.push(solver.x().to_vec());
    }
    let nout = lin.keys.len();
    let mut time_domain = vec![vec![0.0; steps_out]; nout];
    for (k, s) in states.iter().enumerate() {
        for o in 0..nout {
            time_domain[o][k] = lin.y0[o] + (0..n).map(|j| lin.c[(o, j)] * s[j]).sum::<f64>();
        }
    }
    // (ii) frequency domain
    let fd = frequency_domain(lin, t_end, dt_out)?;
    let (frequency_domain, tail, len) = (fd.responses, fd.tail, fd.fft.0);
    // peaks over the same window: nonlinear from its first contact
    let t0 = nonlinear.ice_window.map_or(0.0, |w| w[0]);
    let mut peaks = Vec::new();
    for (o, key) in lin.keys.iter().enumerate() {
        let nl = nonlinear.channel_by(key).map_or((f64::NAN, f64::NAN), |c| {
            let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
            for (t, v) in nonlinear.time.iter().zip(&c.values) {
                if *t >= t0 && *t <= t0 + t_end {
                    hi = hi.max(*v);
                    lo = lo.min(*v);
                }
            }
            (hi, lo)
        });
        let mm = |s: &[f64]| s.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(h, l), &v| (h.max(v), l.min(v)));
        peaks.push([nl, mm(&time_domain[o]), mm(&frequency_domain[o])]);
    }
    let explanation = explain(lin, nonlinear, &peaks);
    Ok(LinearComparison {
        names: lin.keys.iter().map(ChannelKey::to_string).collect(),
        time,
        time_domain,
        frequency_domain,
        fft: (len, dt_out),
        tail,
        peaks,
        explanation,
        steps: solver.stats().n_steps,
    })
}

fn sys_input(lin: &Linearised, t: f64) -> f64 {
    lin.ice.torque_at_angle(lin.omega0 * t)
}

/// The written explanation of the differences, generated from the runs' own numbers: which element differs most
/// and by how much, and each mechanism with the figure that shows whether it acted — the propeller slowing (its
/// speed drop and the propeller law's torque change), the coupling's amplitude-dependent stiffness (its apparent
/// stiffness through the ice against C_Tstat), the limiter (largest twist against φ_lim) and the governor (the
/// engine torque against its limit).
fn explain(lin: &Linearised, nonlinear: &TransientResult, peaks: &[[(f64, f64); 3]]) -> Vec<String> {
    let mut out = Vec::new();
    let mut worst = (0.0f64, String::new(), 0.0f64);
    let mut td_fd: f64 = 0.0;
    for (p, key) in peaks.iter().zip(&lin.keys) {
        let [nl, td, fd] = *p;
        let range = (nl.0 - nl.1).abs().max(1.0);
        let d = ((td.0 - nl.0).abs().max((td.1 - nl.1).abs())) / range;
        td_fd = td_fd.max(((td.0 - fd.0).abs().max((td.1 - fd.1).abs())) / range);
        if d > worst.0 {
            let q_nl = nl.0.abs().max(nl.1.abs());
            let q_td = td.0.abs().max(td.1.abs());
            worst = (d, key.to_string(), (q_td - q_nl) / q_nl.max(1.0));
        }
    }
    out.push(format!(
        "The linear time-domain and frequency-domain answers agree to {:.2e} of the torque range: they solve the same linear model two ways (an integrator, and FFT × H(jω) with zero padding).",
        td_fd
    ));
    out.push(format!(
        "The nonlinear run differs most in `{}`: by {:.1} % of its torque range during the ice sequence; the linear model's Q_r there is {:+.2} % of the nonlinear one.",
        worst.1,
        100.0 * worst.0,
        100.0 * worst.2
    ));
    let [t0, t1] = nonlinear.ice_window.unwrap_or([0.0, f64::INFINITY]);
    let m = &lin.mechanisms;
    // (1) the propeller slowing
    if let Some((_, lo)) = m.propeller_speed.as_ref().and_then(|k| nonlinear.channel_range(k, t0, t1)) {
        let drop = 1.0 - lo / lin.omega0;
        out.push(format!(
            "Why (1), the propeller slowing: under the ice its speed falls from {} to {} rpm ({:.2} %), so the ice sequence, which follows the propeller angle, stretches by as much and the propeller law's torque (∝ ω²) falls by up to {:.2} %; the linear models hold {} rpm.",
            crate::report::num(lin.omega0 * 30.0 / std::f64::consts::PI, 5),
            crate::report::num(lo * 30.0 / std::f64::consts::PI, 5),
            100.0 * drop,
            100.0 * (1.0 - (1.0 - drop).powi(2)),
            crate::report::num(lin.omega0 * 30.0 / std::f64::consts::PI, 5)
        ));
    }
    // (2) the coupling
    match &m.coupling {
        Some(cf) if nonlinear.coupling.starts_with("hydraulic") => {
            let (lim, kstat, springs) = (&cf.limiter_angle, &cf.static_stiffness, &cf.spring_stiffness);
            let key = |quantity| ChannelKey::Coupling { element: cf.name.clone(), quantity };
            let torque = nonlinear.channel_range(&key(CouplingQuantity::OuterTorque), t0, t1);
            let twist = nonlinear.channel_range(&key(CouplingQuantity::Twist), t0, t1);
            if let (Some((th, tl)), Some((ph, pl))) = (torque, twist) {
                let k = if ph > pl { (th - tl) / (ph - pl) } else { f64::NAN };
                out.push(format!(
                    "(2) the hydraulic coupling: through the ice its torque swings {} kN·m ({} … {}) over a twist of {} mrad, an apparent stiffness of {} MN·m/rad against C_Tstat = {} MN·m/rad ({:+.1} %) and {} MN·m/rad of its springs alone: the oil adds {:+.1} %, how much depending on the swing's amplitude and speed (the coupling section's amplitude table), while the linearised model keeps its small-amplitude stiffness and damping;",
                    crate::report::num((th - tl) / 1e3, 4),
                    crate::report::num(tl / 1e3, 4),
                    crate::report::num(th / 1e3, 4),
                    crate::report::num((ph - pl) * 1e3, 4),
                    crate::report::num(k / 1e6, 4),
                    crate::report::num(kstat / 1e6, 4),
                    100.0 * (k / kstat - 1.0),
                    crate::report::num(springs / 1e6, 4),
                    100.0 * (k / springs - 1.0)
                ));
            }
            // (3) the limiter
            if let Some((ph, pl)) = twist {
                let big = ph.abs().max(pl.abs());
                out.push(if nonlinear.limiter_engaged.1 {
                    format!(
                        "(3) the twist limiter engaged during the sequence (largest twist {} mrad, φ_lim = {} mrad): its contact stiffness is a nonlinearity the linear model does not have;",
                        crate::report::num(big * 1e3, 4),
                        crate::report::num(lim * 1e3, 4)
                    )
                } else {
                    format!(
                        "(3) the twist limiter did not engage (largest twist {} mrad, {:.0} % of φ_lim = {} mrad), so it plays no part;",
                        crate::report::num(big * 1e3, 4),
                        100.0 * big / lim,
                        crate::report::num(lim * 1e3, 4)
                    )
                });
            }
        }
        _ => out.push(
            "(2) the coupling is linear in all three runs, so it is not a source of difference here, nor (3) a twist limiter;".into(),
        ),
    }
    // (4) the governor
    if let (Some(limit), Some((hi, lo))) =
        (m.engine_torque_limit, nonlinear.channel_range(&ChannelKey::EngineTorque, t0, t1))
    {
        let off = (limit - lo) / limit;
        out.push(if off > 1e-3 {
            format!(
                "(4) the governor: the engine torque ranges {} … {} kN·m against its limit {} kN·m — it comes off the limit by up to {:.1} % when the speed drops, which its linearisation at the limit (no gain) cannot do.",
                crate::report::num(lo / 1e3, 5),
                crate::report::num(hi / 1e3, 5),
                crate::report::num(limit / 1e3, 5),
                100.0 * off
            )
        } else {
            format!(
                "(4) the governor stays at its torque limit {} kN·m through the ice (the engine torque ranges {} … {} kN·m), as its linearisation assumes: it plays no part.",
                crate::report::num(limit / 1e3, 5),
                crate::report::num(lo / 1e3, 5),
                crate::report::num(hi / 1e3, 5)
            )
        });
    }
    out
}

/// Convenience: run the nonlinear case and the linear comparison with the same options.
pub fn run_comparison(model: &Model, opts: &TransientOptions) -> Result<(TransientResult, LinearComparison), Error> {
    let nl = super::run(model, opts)?;
    let lin = linearise(model, opts, &nl)?;
    let cmp = compare(&lin, &nl, opts.after_ice, opts.output_step)?;
    Ok((nl, cmp))
}

/// The linear frequency-domain answer: FFT of the ice torque, times H(jω), inverse FFT.
pub struct FrequencyDomain {
    /// y₀ + y(t) per torque channel on the output times k·Δt, k < ⌈t_end/Δt⌉ + 1 [N·m].
    pub responses: Vec<Vec<f64>>,
    /// FFT length and sampling interval \[s\].
    pub fft: (usize, f64),
    /// Largest response in the last 10 % of the FFT window, relative to the peak response [-].
    pub tail: f64,
}

/// Frequency-domain response of the linearised model to its ice torque over `t_end` seconds, sampled every
/// `dt_out` seconds.
///
/// H(jω) = C·V·(jω − Λ)⁻¹·V⁻¹·B from the balanced eigen-decomposition of A; the window is zero-padded until
/// the slowest mode has decayed to 1e-6 (so the circular convolution is the transient response), and rounded
/// up to a power of two.
pub fn frequency_domain(lin: &Linearised, t_end: f64, dt_out: f64) -> Result<FrequencyDomain, Error> {
    let n = lin.b.len();
    let nout = lin.keys.len();
    let steps_out = (t_end / dt_out).ceil() as usize + 1;
    let (ab, d) = balance(&lin.a);
    let eig = ab.eigen().map_err(|e| ComputeError::failed("linear frequency domain", format!("{e:?}")))?;
    let lam: Vec<c64> = (0..n).map(|i| eig.S()[i]).collect();
    let v = Mat::<c64>::from_fn(n, n, |i, j| eig.U()[(i, j)] * d[i]);
    let bc = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(lin.b[i], 0.0));
    let vb = v.partial_piv_lu().solve(&bc);
    let cv = Mat::<c64>::from_fn(nout, n, |o, i| (0..n).map(|j| v[(j, i)] * lin.c[(o, j)]).sum());
    let slowest = lam.iter().map(|l| -l.re).filter(|r| *r > 1e-9).fold(f64::INFINITY, f64::min);
    if !(slowest.is_finite() && slowest > 0.0) || lam.iter().any(|l| l.re > 1e-9) {
        return Err(ComputeError::failed("linear frequency domain", "the linearised drive train is not stable").into());
    }
    // window: the response decays like e^{−σt}: pad until e^{−σ·T_pad} < 1e-6
    let pad = (1e-6f64).ln().abs() / slowest;
    let total = t_end + pad;
    let len = ((total / dt_out).ceil() as usize).next_power_of_two();
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(len);
    let inv = planner.plan_fft_inverse(len);
    let mut u: Vec<c64> = (0..len).map(|k| c64::new(sys_input(lin, k as f64 * dt_out), 0.0)).collect();
    fwd.process(&mut u);
    // residues r_oi = (C·V)_oi·(V⁻¹·B)_i; H_o(s) = Σ_i r_oi/(s − λ_i). The input is real, so Y(−jω) = conj Y(jω):
    // evaluate the bins 0 … N/2 once for all channels and mirror the rest.
    let res: Vec<Vec<c64>> = (0..nout).map(|o| (0..n).map(|i| cv[(o, i)] * vb[(i, 0)]).collect()).collect();
    let mut yks: Vec<Vec<c64>> = vec![vec![c64::new(0.0, 0.0); len]; nout];
    let mut g = vec![c64::new(0.0, 0.0); n];
    for k in 0..=len / 2 {
        // FFT bin k ↔ ω = 2πk/(N Δt)
        let w = 2.0 * std::f64::consts::PI * k as f64 / (len as f64 * dt_out);
        let s = c64::new(0.0, w);
        for i in 0..n {
            let d = s - lam[i];
            // a mode at λ = 0 (a conserved quantity, e.g. the total oil) is unobservable in the torques: skip
            g[i] = if d.norm_sqr() > 1e-24 * (1.0 + lam[i].norm_sqr()) { d.inv() } else { c64::new(0.0, 0.0) };
        }
        for o in 0..nout {
            let h: c64 = res[o].iter().zip(&g).map(|(r, gi)| r * gi).sum();
            let y = h * u[k];
            yks[o][k] = y;
            if k > 0 && k < len - k {
                yks[o][len - k] = y.conj();
            }
        }
    }
    let mut responses = vec![vec![0.0; steps_out]; nout];
    let mut tail: f64 = 0.0;
    for (o, mut yk) in yks.into_iter().enumerate() {
        inv.process(&mut yk);
        let scale = 1.0 / len as f64;
        let peak = yk.iter().map(|z| (z.re * scale).abs()).fold(0.0f64, f64::max).max(1e-300);
        let t_tail = yk[len - len / 10..].iter().map(|z| (z.re * scale).abs()).fold(0.0f64, f64::max);
        tail = tail.max(t_tail / peak);
        for k in 0..steps_out {
            responses[o][k] = lin.y0[o] + yk[k].re * scale;
        }
    }
    Ok(FrequencyDomain { responses, fft: (len, dt_out), tail })
}
