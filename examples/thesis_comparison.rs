//! The thesis-versus-torvib table for the Geislinger BC 110/10/45 coupling (issue 3, item 6).
//!
//! Run: `cargo run --release --example thesis_comparison`
//!
//! Thesis values: Vik (2014), §4.1.4 (static stiffness 10.98 MN·m/rad at h = 31.5 mm), §4.2 (h = 26.3 mm for
//! 4.7 MN·m/rad), §4.2.1 (first spring natural frequency 6148 rad/s), §4.4.1 (C_d = 0.7), §4.1.2 and eq A.11
//! (limiter 7.056e10 N·m/rad, bumper one third of it). The calibration to the catalogue starts from the thesis's
//! variant file (data/bc_110_10_45_thesis.toml) and fits h, C_d·A, the air fraction and the slit length.

use torvib::coupling::hydraulic::beam::Mode;
use torvib::coupling::hydraulic::rig::calibrate::{CalibrationOptions, calibrate, default_grid};
use torvib::coupling::hydraulic::{bc_110_thesis, statics};
use torvib::report::{Table, num};

fn main() {
    let c = bc_110_thesis();
    let thesis_h = c.with_spring_height(0.0315);
    let free = statics::free_oil_stiffness(&thesis_h);
    let trapped = statics::trapped_oil_stiffness(&thesis_h).unwrap_or(f64::NAN);
    // heights for 4.7 MN·m/rad: springs alone (torvib's static) and with trapped oil (the thesis's "static")
    let h_free = statics::height_for_static_stiffness(&c, 4.7e6);
    let h_trapped = {
        let f = |h: f64| statics::trapped_oil_stiffness(&c.with_spring_height(h)).unwrap_or(f64::NAN) - 4.7e6;
        let (mut lo, mut hi) = (1e-3, 0.06);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    let w1 = |h: f64| c.with_spring_height(h).beam().natural_frequency(Mode::Flexible(1)).unwrap_or(f64::NAN);
    let omegas = default_grid(&c, 1.0, 11);
    let fit = calibrate(&c, &omegas, &CalibrationOptions::new(&c), &|_, _, _, _| {}).expect("calibration");

    let mut t = Table::new(
        "Thesis (Vik 2014) versus torvib, Geislinger BC 110/10/45, 12 cells",
        &["quantity", "thesis", "torvib", "why they differ"],
    );
    t.row(vec![
        "static stiffness at h = 31.5 mm [MN·m/rad]".into(),
        "10.98".into(),
        format!("{} (springs alone); {} with trapped oil", num(free / 1e6, 4), num(trapped / 1e6, 4)),
        "the thesis's 0.1–1 rad/s test kept the oil trapped through its regularised slit law; a laminar slit lets it flow, so the static stiffness is the springs' alone (beam theory: n·3EI·r1²/L³)".into(),
    ]);
    t.row(vec![
        "spring height for C_Tstat = 4.7 MN·m/rad [mm]".into(),
        "26.3".into(),
        format!(
            "{} (springs alone); {} on the thesis's trapped-oil basis",
            num(h_free * 1e3, 4),
            num(h_trapped * 1e3, 4)
        ),
        "same reason: torvib calibrates h to the springs alone (free oil)".into(),
    ]);
    t.row(vec![
        "first spring natural frequency [rad/s]".into(),
        "6148 (h = 26.3 mm)".into(),
        format!("{} at 26.3 mm; {} at the calibrated {} mm", num(w1(0.0263), 5), num(w1(h_free), 5), num(h_free * 1e3, 4)),
        "free-free Euler–Bernoulli ω1 = 4.730²/L²·√(EI/ρA): 6148 rad/s corresponds to h ≈ 26.1 mm; either way far above the operating range, so no flexible mode is retained".into(),
    ]);
    let value = |k: usize| fit.parameters[k].value;
    t.row(vec![
        "fit to the catalogue C_Tdyn(ω), κ(ω), 0.05 … 1.0·ω0 at 10 % T_KN".into(),
        "C_d = 0.7 by eye, \"comparable\" curves (§4.4)".into(),
        format!(
            "h = {} mm, C_d·A = {} mm² (apparent C_d {}), air {} %, ℓ = {} mm: worst {} % in K, {} in κ",
            num(value(0) * 1e3, 4),
            num(value(1) * 1e6, 4),
            num(value(1) / c.slit_area(), 3),
            num(value(2) * 100.0, 3),
            num(value(3) * 1e3, 4),
            num(100.0 * fit.worst_stiffness_error(), 3),
            num(fit.worst_damping_error(), 3)
        ),
        "the thesis's oil traps far too stiff a volume (κ ≈ 2 at ω0); about 0.5 % entrained air (§4.5: the effect its model leaves out) softens it to the catalogue's; the slit's loss comes out mostly laminar".into(),
    ]);
    t.row(vec![
        "twist limiter stiffness K_max / K_bump [N·m/rad]".into(),
        "7.056e10 / 2.35e10".into(),
        format!("{:.4e} / {:.4e}", c.limiter_stiffness_max(), c.limiter_stiffness()),
        "eq A.11 lacks a factor r_B: K_max = n·r_B²·A_B·E/L_B with r_B = r1 + 0.012 m (DESIGN.md errata)".into(),
    ]);
    print!("{}", t.render());
    println!("\nCalibration residuals:");
    print!("{}", torvib::report::coupling::calibration_table(&fit).render());
}
