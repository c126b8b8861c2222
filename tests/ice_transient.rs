//! The drive train under ice in the time domain (issue 4): exactness against a matrix exponential, the energy
//! balance, the thesis's chapter-5 findings for the reference drive train, sweeps and shards, bad input.
mod common;

use common::{temp_file, torvib};
use torvib::coupling::hydraulic::statics::{free_oil_stiffness, trapped_oil_stiffness};
use torvib::model::{ElementKind, Model, reference_model};
use torvib::transient::sweep::{SweepSpec, merge, run_sweep};
use torvib::transient::{CouplingChoice, TransientOptions, TransientResult, run};

fn linear_ref() -> CouplingChoice {
    CouplingChoice::Linear { reference_frequency: 43.0 }
}

/// exp(Z) of a small dense matrix by scaling and squaring of the Taylor series (terms to machine precision).
fn expm(z: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = z.len();
    let norm = z.iter().map(|r| r.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max);
    let s = (norm / 0.25).log2().ceil().max(0.0) as i32;
    let scale = 0.5f64.powi(s);
    let a: Vec<Vec<f64>> = z.iter().map(|r| r.iter().map(|v| v * scale).collect()).collect();
    let mul = |x: &[Vec<f64>], y: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..n).map(|i| (0..n).map(|j| (0..n).map(|k| x[i][k] * y[k][j]).sum()).collect()).collect()
    };
    let mut sum: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect()).collect();
    let mut term = sum.clone();
    for k in 1..30 {
        term = mul(&term, &a).into_iter().map(|r| r.into_iter().map(|v| v / k as f64).collect()).collect();
        for i in 0..n {
            for j in 0..n {
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        sum = mul(&sum, &sum);
    }
    sum
}

/// With a linear coupling, no governor (constant engine torque), no propeller law and no harmonics the drive
/// train is the linear ODE M·q̈ + C·q̇ + K·q = e·T₀; its exact response from rest is the last column of
/// exp([[A, b], [0, 0]]·t). The nonlinear solver must reproduce it to within its tolerance.
#[test]
fn linear_coupling_without_governor_reproduces_the_matrix_exponential_response() {
    let (j, d_a) = ([9000.0, 335.0, 16000.0], 730.0);
    let (k, c) = ([4.7e6, 2.0e8], [1.2e4, 3.0e3]);
    let t0 = 2.0e5;
    let text = format!(
        "name = 'three'\n\
         [[inertia]]\nname = 'a'\ninertia = {}\ndamping = {d_a}\n\
         [[inertia]]\nname = 'b'\ninertia = {}\n\
         [[inertia]]\nname = 'p'\ninertia = {}\n\
         [[coupling]]\nname = 'cpl'\nkind = 'linear'\nfrom = 'a'\nto = 'b'\nstiffness = {}\ndamping = {}\n\
         [[shaft]]\nname = 'sh'\nfrom = 'b'\nto = 'p'\nstiffness = {}\ndamping = {}\n\
         [engine]\nnode = 'a'\nnominal_torque = 3.0e5\ngovernor_proportional = 0.0\ngovernor_integral = 0.0\n\
         speed_schedule = [[0.0, 100.0]]\n",
        j[0], j[1], j[2], k[0], c[0], k[1], c[1]
    );
    let model = Model::from_toml(&text, "three.toml").unwrap();
    let rtol = 1e-9;
    let opts = TransientOptions {
        coupling: linear_ref(),
        governor: false,
        engine_torque: t0,
        harmonics: false,
        end_time: 2.0,
        rtol,
        ..TransientOptions::default()
    };
    let r = run(&model, &opts).unwrap();

    // A = [[0, I], [−M⁻¹K, −M⁻¹C]], b = [0; M⁻¹·e·T₀], augmented by the constant input
    let kk = [[k[0], -k[0], 0.0], [-k[0], k[0] + k[1], -k[1]], [0.0, -k[1], k[1]]];
    let cc = [[c[0] + d_a, -c[0], 0.0], [-c[0], c[0] + c[1], -c[1]], [0.0, -c[1], c[1]]];
    let mut z = vec![vec![0.0; 7]; 7];
    for i in 0..3 {
        z[i][3 + i] = 1.0;
        for m in 0..3 {
            z[3 + i][m] = -kk[i][m] / j[i];
            z[3 + i][3 + m] = -cc[i][m] / j[i];
        }
    }
    z[3][6] = t0 / j[0];
    let speeds: Vec<&[f64]> = ["a speed", "b speed", "p speed"]
        .iter()
        .map(|n| r.channel(n).unwrap_or_else(|| panic!("channel {n}")).values.as_slice())
        .collect();
    let twist = [&r.channel("cpl twist").unwrap().values, &r.channel("sh twist").unwrap().values];
    let (mut worst_speed, mut worst_twist) = (0.0f64, 0.0f64);
    let final_speed = t0 / d_a * (1.0 - (-d_a * 2.0 / j.iter().sum::<f64>()).exp());
    let twist_scale = t0 / k[0];
    for (idx, &t) in r.time.iter().enumerate().step_by(25) {
        let e: Vec<Vec<f64>> = expm(&z.iter().map(|row| row.iter().map(|v| v * t).collect()).collect::<Vec<_>>());
        let x: Vec<f64> = (0..6).map(|i| e[i][6]).collect();
        for n in 0..3 {
            worst_speed = worst_speed.max((speeds[n][idx] - x[3 + n]).abs() / final_speed);
        }
        worst_twist = worst_twist.max((twist[0][idx] - (x[0] - x[1])).abs() / twist_scale);
        worst_twist = worst_twist.max((twist[1][idx] - (x[1] - x[2])).abs() / twist_scale);
    }
    println!(
        "exact linear response: {} outputs, worst speed error {worst_speed:.2e} of {final_speed:.3} rad/s, worst \
         twist error {worst_twist:.2e} of {twist_scale:.3e} rad, rtol {rtol:e}, {} steps",
        r.time.len(),
        r.stats.n_steps
    );
    assert!(r.time.len() > 1000);
    assert!(worst_speed < 100.0 * rtol, "speed error {worst_speed:e}");
    assert!(worst_twist < 1000.0 * rtol, "twist error {worst_twist:e}");
}

fn reference_run(coupling: CouplingChoice, cells: Option<usize>) -> (Model, TransientResult) {
    let base = reference_model();
    let model = match cells {
        Some(n) => base.with_cells(n),
        None => base,
    };
    let r = run(&model, &TransientOptions { coupling, ..TransientOptions::default() }).unwrap();
    (model, r)
}

/// Engine work = propeller absorption + ice work + dissipation + change of stored energy, over the whole run.
#[test]
fn energy_balance_of_the_reference_drive_train_closes_for_both_couplings() {
    for coupling in [CouplingChoice::Hydraulic, linear_ref()] {
        let (_, r) = reference_run(coupling, None);
        let e = &r.energy;
        println!(
            "{}: engine {:.6} MJ = propeller {:.6} + ice {:.6} + dissipated {:.6} + stored {:.6} MJ, error {:.2e}",
            r.coupling,
            e.engine / 1e6,
            e.propeller / 1e6,
            e.ice / 1e6,
            e.dissipated / 1e6,
            e.stored / 1e6,
            e.relative_error()
        );
        let closure = (e.engine - e.propeller - e.ice - e.dissipated - e.stored).abs() / e.engine;
        assert!(closure <= 1e-4, "{}: balance error {closure:e}", r.coupling);
        assert!(e.engine > 1e7 && e.propeller > 0.5 * e.engine && e.dissipated > 0.0 && e.ice > 0.0);
    }
}

fn max_abs_in(r: &TransientResult, name: &str, window: [f64; 2]) -> f64 {
    let ch = r.channel(name).unwrap_or_else(|| panic!("channel {name}"));
    r.time
        .iter()
        .zip(&ch.values)
        .filter(|(t, _)| **t >= window[0] && **t <= window[1])
        .map(|(_, v)| v.abs())
        .fold(0.0, f64::max)
}

/// Thesis §5.2–5.3: with 12 cells the twist limiter is reached under the mean torque before full power.
/// Statics: the nominal engine torque over the 12-cell static stiffness exceeds the limiter's free twist.
#[test]
fn twelve_cells_reach_the_twist_limiter_under_the_mean_torque_before_full_power() {
    let model = reference_model().with_cells(12);
    let (i, h) = &model.physical_couplings()[0];
    let ElementKind::CatalogueCoupling(cat) = &model.elements[*i].kind else { panic!("catalogue coupling") };
    let nominal = model.engine.as_ref().unwrap().nominal_torque;
    let static_twist = nominal / cat.catalogue.static_stiffness;
    println!(
        "12 cells: T_nom {:.2} kN·m / C_Tstat {:.3} MN·m/rad = {static_twist:.4} rad > φ_lim {:.3} rad \
         (physical free-oil stiffness {:.3} MN·m/rad)",
        nominal / 1e3,
        cat.catalogue.static_stiffness / 1e6,
        h.max_twist,
        free_oil_stiffness(h) / 1e6
    );
    assert!((cat.catalogue.static_stiffness - 4.7e6).abs() < 1.0, "thesis Table A.1: 4.7 MN·m/rad for 12 cells");
    assert!(static_twist > h.max_twist);
    assert!(nominal / free_oil_stiffness(h) > h.max_twist);

    // resting on the limiter, the 12-cell train's ringing decays with a time constant of about 30 s; the finding is
    // about the run-up, so a loose settling tolerance keeps the test short
    let opts = TransientOptions { settling_tolerance: Some(1e-2), ..TransientOptions::default() };
    let r = run(&model, &opts).unwrap();
    let first = r.limiter_first_contact.expect("the limiter is reached");
    let ice_start = r.ice_window.unwrap()[0];
    // full power: the engine power T·ω first reaches 99 % of its value when the ice begins
    let tq = &r.channel("engine torque").unwrap().values;
    let w = &r.channel("engine speed").unwrap().values;
    let i_ice = r.time.iter().position(|t| *t >= ice_start).unwrap();
    let p_ice = tq[i_ice] * w[i_ice];
    let full_power = (0..i_ice).find(|&i| tq[i] * w[i] >= 0.99 * p_ice).map(|i| r.time[i]).unwrap();
    let twist_at_ice = r.channel("coupling twist").unwrap().values[i_ice];
    println!(
        "12 cells: first limiter contact at {first:.3} s; full power ({:.3} MW) from {full_power:.3} s; ice from \
         {ice_start:.3} s, coupling twist then {twist_at_ice:.4} rad",
        p_ice / 1e6
    );
    assert!(first < full_power && full_power < ice_start);
    assert!(twist_at_ice >= h.max_twist, "in contact under the mean torque");
    assert!(r.limiter_engaged.0 && r.limiter_engaged.1);
}

/// Thesis §5.4–5.5, figs 5.11–5.18: with 36 cells at ICE-1A case 1 the limiter is not reached; T1 and T2 differ
/// during the impacts only by the coupling's internal dynamics; the oil stiffens the coupling under the load.
#[test]
fn thirty_six_cells_at_ice_1a_case_1_findings_of_thesis_chapter_5() {
    let (model, r) = reference_run(CouplingChoice::Hydraulic, None);
    let (_, h) = &model.physical_couplings()[0];
    let window = r.ice_window.unwrap();
    let twist = max_abs_in(&r, "coupling twist", window);
    let t1 = max_abs_in(&r, "coupling T1 (engine side)", window);
    println!(
        "36 cells, ICE-1A case 1: Q_max {:.3} kN·m, {} impacts, max coupling twist {twist:.5} rad vs φ_lim {:.3} rad, \
         limiter engaged: {}",
        r.q_max.unwrap() / 1e3,
        r.impacts.unwrap(),
        h.max_twist,
        r.limiter_engaged.1
    );
    // statics bound: the peak torque over the free-oil stiffness is an upper bound of the twist
    let kf = free_oil_stiffness(h);
    assert!(twist <= 1.05 * t1 / kf, "twist {twist} vs T/K_free {}", t1 / kf);
    assert!(twist < h.max_twist && !r.limiter_engaged.1);

    // T1 − T2: the torque stored in the coupling's internal dynamics (springs' modal mass, oil), small
    let ch = |n: &str| r.channel(n).unwrap().values.clone();
    let (t1s, t2s, ice, dp, tw) = (
        ch("coupling T1 (engine side)"),
        ch("coupling T2 (propeller side)"),
        ch("ice torque"),
        ch("coupling p_A − p_B"),
        ch("coupling twist"),
    );
    let in_win: Vec<usize> = (0..r.time.len()).filter(|&i| r.time[i] >= window[0] && r.time[i] <= window[1]).collect();
    let diff = in_win.iter().map(|&i| (t1s[i] - t2s[i]).abs()).fold(0.0, f64::max);
    let range = in_win.iter().map(|&i| t2s[i]).fold(f64::MIN, f64::max)
        - in_win.iter().map(|&i| t2s[i]).fold(f64::MAX, f64::min);
    println!(
        "T1 − T2 during the ice: up to {:.3} kN·m = {:.2} % of the T2 range {:.2} kN·m",
        diff / 1e3,
        100.0 * diff / range,
        range / 1e3
    );
    assert!(diff < 0.05 * range && diff > 0.0);

    // impacts: with α_i = 360°/Z the blade pulses touch, so an impact is where the ice torque exceeds 5 % of
    // its peak; take the third (thesis fig 5.14)
    let q_peak = in_win.iter().map(|&i| ice[i].abs()).fold(0.0, f64::max);
    let mut impacts: Vec<(usize, usize)> = Vec::new();
    let mut start = None;
    for &i in &in_win {
        match (ice[i].abs() > 0.05 * q_peak, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                impacts.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    assert!(impacts.len() >= 3, "{} impacts seen", impacts.len());
    let (a, b) = impacts[2];
    let peak = (a..b).min_by(|&x, &y| ice[x].total_cmp(&ice[y])).unwrap();
    // apparent stiffness over the loading: ΔT2/Δφ from the contact to the peak
    let k_load = (t2s[peak] - t2s[a]) / (tw[peak] - tw[a]);
    let kt = trapped_oil_stiffness(h).unwrap();
    let dp_peak = dp[peak].abs();
    let dp_max = (a..b).map(|i| dp[i].abs()).fold(0.0, f64::max);
    println!(
        "third impact {:.4}–{:.4} s: apparent stiffness over the loading {:.3} MN·m/rad, between the free-oil {:.3} \
         and trapped-oil {:.3} MN·m/rad; |p_A − p_B| {:.3} MPa at the ice peak vs {:.3} MPa max in the impact",
        r.time[a],
        r.time[b],
        k_load / 1e6,
        kf / 1e6,
        kt / 1e6,
        dp_peak / 1e6,
        dp_max / 1e6
    );
    assert!(k_load > kf && k_load < kt, "apparent stiffness {k_load:e} outside ({kf:e}, {kt:e})");
    // thesis §5.5: the pressure difference has fallen from its maximum by the time the ice load peaks
    assert!(dp_peak < dp_max);
}

/// A sweep gives identical results for the same seed, and its shards merge into the single run's table.
#[test]
fn sweep_is_deterministic_and_shards_merge_into_the_single_run() {
    let model = reference_model();
    let spec = SweepSpec {
        classes: vec!["IA".parse().unwrap()],
        cases: vec![1, 2],
        speed_factors: vec![1.0],
        start_angles_deg: vec![0.0, 45.0],
        couplings: vec![linear_ref()],
        random: 1,
        seed: 7,
    };
    let base = TransientOptions { after_ice: 0.5, ..TransientOptions::default() };
    let one = run_sweep(&model, &spec, (0, 1), &base).unwrap();
    let again = run_sweep(&model, &spec, (0, 1), &base).unwrap();
    assert_eq!(one.rows.len(), 5);
    let json = |o: &torvib::transient::sweep::SweepOutput| serde_json::to_string(o).unwrap();
    assert_eq!(json(&one), json(&again), "same seed, same results");
    let parts = [run_sweep(&model, &spec, (1, 2), &base).unwrap(), run_sweep(&model, &spec, (0, 2), &base).unwrap()];
    let merged = merge(&parts).unwrap();
    assert_eq!(json(&merged), json(&one));
    assert!(merge(&parts[..1]).is_err(), "a missing shard is an error");
    // case 2 has the larger Q_max (C_q 1.0 vs 0.75)
    let q: Vec<f64> = one.rows.iter().filter(|r| !r.case.random).map(|r| r.q_max_knm).collect();
    assert!(q.iter().all(|&v| v > 0.0));
}

#[test]
fn ice_json_holds_the_contract_fields() {
    let (code, out, err) = torvib(&["ice", "--coupling", "linear", "--no-linear", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["q_max_knm", "class", "case", "impacts", "elements", "twist_limiter_engaged"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["q_max_knm"].as_f64().unwrap() - 85.396).abs() < 1e-3);
    let el = v["elements"].as_array().unwrap();
    assert!(el.iter().any(|e| e["name"] == "shaft.from"));
    for e in el {
        assert!(e["max_torque"].as_f64().unwrap() >= e["min_torque"].as_f64().unwrap());
    }
}

fn assert_exit_2(args: &[&str], needle: &str) {
    let (code, out, err) = torvib(args);
    assert_eq!(code, 2, "args {args:?}: stdout {out} stderr {err}");
    assert!(err.contains(needle), "args {args:?}: stderr {err:?} lacks {needle:?}");
    assert_eq!(err.trim().lines().count(), 1, "one-line error: {err}");
}

#[test]
fn bad_ice_input_exits_2_with_a_clear_message() {
    assert_exit_2(&["ice", "--class", "XX"], "XX");
    assert_exit_2(&["ice", "--case", "7"], "case");
    assert_exit_2(&["ice", "--speed-factor", "-1"], "speed");
    let text = torvib::model::REFERENCE_MODEL_TOML
        .replace("thickness_07 = 0.17     # [m] t0.7", "")
        .replace("physical_model = \"bc_110_10_45.toml\"", "")
        .replace("cells = 36 ", "");
    let path = temp_file("no_t07.toml", &text);
    assert_exit_2(&["ice", path.to_str().unwrap(), "--coupling", "linear"], "thickness_07");
    // no [engine]: the propeller would never reach speed; an input error naming the key, not a failed run
    let text = torvib::model::REFERENCE_MODEL_TOML
        .replace("physical_model = \"bc_110_10_45.toml\"", "")
        .replace("cells = 36 ", "");
    let start = text.find("[engine]").unwrap();
    let end = text.find("[ice]").unwrap();
    let path = temp_file("no_engine.toml", &format!("{}{}", &text[..start], &text[end..]));
    assert_exit_2(&["ice", path.to_str().unwrap(), "--coupling", "linear"], "key `engine`");
}

/// The reference train with its coupling split into two hydraulic couplings in series, each of twice the cells
/// (the pair is as stiff as the one), joined by a 50 kg·m² intermediate flange.
fn tandem_reference() -> Model {
    let dir = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{dir}/data/reference_drive_train.toml")).unwrap();
    let one = text[text.find("[[coupling]]").unwrap()..text.find("[[distributed_shaft]]").unwrap()].to_string();
    let physical = format!("physical_model = \"{dir}/data/bc_110_10_45.toml\"");
    let half = |name: &str, from: &str, to: &str| {
        one.replace("name = \"coupling\"", &format!("name = \"{name}\""))
            .replace("from = \"engine\"", &format!("from = \"{from}\""))
            .replace("to = \"flange\"", &format!("to = \"{to}\""))
            .replace("static_stiffness = 14.1e6", "static_stiffness = 28.2e6")
            .replace("nominal_torque = 654.0e3", "nominal_torque = 1308.0e3")
            .replace("cells = 36", "cells = 72")
            .replace("physical_model = \"bc_110_10_45.toml\"", &physical)
    };
    let pair = format!(
        "[[inertia]]\nname = \"intermediate\"\ninertia = 50.0\n\n{}{}",
        half("coupling A", "engine", "intermediate"),
        half("coupling B", "intermediate", "flange")
    );
    let text = text.replace(&one, &pair);
    assert!(text.contains("coupling B"), "the reference file's coupling entry moved: update the test's edit");
    Model::from_toml(&text, "tandem reference").expect("the tandem train is valid")
}

#[test]
fn every_hydraulic_coupling_of_a_train_is_simulated_and_energy_still_balances() {
    let model = tandem_reference();
    assert_eq!(model.physical_couplings().len(), 2);
    let r = run(&model, &TransientOptions::default()).unwrap();
    assert!(r.coupling.matches("hydraulic").count() == 2, "both couplings modelled: {}", r.coupling);
    for name in ["coupling A", "coupling B"] {
        for q in ["T1 (engine side)", "T2 (propeller side)", "twist", "p_A − p_B", "limiter contact"] {
            assert!(r.channel(&format!("{name} {q}")).is_some(), "channel `{name} {q}`");
        }
    }
    let e = &r.energy;
    let closure = (e.engine - e.propeller - e.ice - e.dissipated - e.stored).abs() / e.engine;
    println!("tandem: engine {:.6} MJ, balance error {closure:.2e}", e.engine / 1e6);
    assert!(closure <= 1e-4, "balance error {closure:e}");
    // in series the two transmit the same mean torque over the settled revolution before the ice: the
    // intermediate flange's mean acceleration is zero there (J·θ̈ = T2,A − T1,B)
    let t0 = r.ice_window.expect("the ice came")[0];
    let w = r.channel("propeller speed").unwrap();
    let k0 = r.time.partition_point(|t| *t < t0);
    let period = std::f64::consts::TAU / w.values[k0].abs();
    let mean = |n: &str| {
        let c = r.channel(n).unwrap();
        let v: Vec<f64> =
            r.time.iter().zip(&c.values).filter(|(t, _)| **t >= t0 - period && **t < t0).map(|(_, v)| *v).collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (out_a, in_b) = (mean("coupling A T2 (propeller side)"), mean("coupling B T1 (engine side)"));
    println!("mean torque before the ice: A delivers {out_a:.1} N·m, B takes {in_b:.1} N·m");
    assert!((out_a - in_b).abs() <= 1e-3 * out_a.abs(), "A delivers {out_a} N·m, B takes {in_b} N·m");
}
