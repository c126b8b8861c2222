//! Closed-form statics of the coupling, independent of the modal machinery: classical cantilever formulas
//! (Roark's *Formulas for Stress and Strain*, 7th ed., Table 8.1 case 1a: a cantilever with a point load).
//!
//! With the spring clamped at r2 and pushed at its tip by the inner star, the twist φ deflects the tip by
//! r1·φ relative to the outer member.
//!
//! - **Free oil** (the slit passes the oil freely, Δp = 0): the springs alone,
//!   k = n·r1²/(L³/(3EI) + c_conn), with c_conn the tip, clamp-translation and clamp-rotation compliances of a
//!   stiff connection (0 for exact constraints).
//! - **Trapped oil** (slit closed): the pressure difference Δp = −(2β_eff/V0)·ΔV_A adds the chambers'
//!   stiffness; with the cantilever influence coefficient g(a, b) = m²(3M − m)/(6EI) (a, b measured from the
//!   clamp, m = min, M = max) for the tip and the i pressure points, the tip force P and Δp solve
//!   r1φ = g_tt·P + g_tp·Δp and Δp = −κ(g_tp·P + g_pp·Δp − A_T r_P φ), κ = 2β_eff/V0, and the torque is
//!   n·(r1·P + A_T r_P·Δp).

use super::HydraulicCoupling;

/// Cantilever influence coefficient: deflection at a due to a unit force at b, both from the clamp [m/N].
fn influence(a: f64, b: f64, ei: f64) -> f64 {
    let (m, big) = if a < b { (a, b) } else { (b, a) };
    m * m * (3.0 * big - m) / (6.0 * ei)
}

/// Static stiffness of the springs alone (free oil) [N·m/rad].
pub fn free_oil_stiffness(c: &HydraulicCoupling) -> f64 {
    let l = c.spring_length();
    let ei = c.youngs_modulus() * c.second_moment();
    let mut compliance = l.powi(3) / (3.0 * ei);
    if let Some([kt, kc, kr]) = c.connection {
        compliance += 1.0 / kt + 1.0 / kc + l * l / kr;
    }
    c.cells() as f64 * c.inner_radius().powi(2) / compliance
}

/// Static stiffness with the slit closed (springs plus trapped oil), linearised about the mean pressure;
/// `None` for a stiff connection (the closed form is for exact constraints) [N·m/rad].
pub fn trapped_oil_stiffness(c: &HydraulicCoupling) -> Option<f64> {
    if c.connection.is_some() {
        return None;
    }
    let l = c.spring_length();
    let ei = c.youngs_modulus() * c.second_moment();
    let i = c.load_points();
    let area = l * c.spring_width() / i as f64;
    // load points at segment centres x_j, measured from the clamp: ξ_j = L − x_j
    let xi: Vec<f64> = (0..i).map(|j| l - (j as f64 + 0.5) * l / i as f64).collect();
    let gtt = influence(l, l, ei);
    let gtp: f64 = xi.iter().map(|&x| area * influence(l, x, ei)).sum();
    let mut gpp = 0.0;
    for &a in &xi {
        for &b in &xi {
            gpp += area * area * influence(a, b, ei);
        }
    }
    let kappa = 2.0 * c.oil.effective_bulk_modulus(c.oil.mean_pressure) / c.chamber_volume();
    let wall = c.wall_area * c.wall_radius;
    let r1 = c.inner_radius();
    // φ = 1: Δp·[1 + κ(g_pp − g_tp²/g_tt)] = κ·(wall − g_tp·r1/g_tt)
    let dp = kappa * (wall - gtp * r1 / gtt) / (1.0 + kappa * (gpp - gtp * gtp / gtt));
    let p = (r1 - gtp * dp) / gtt;
    Some(c.cells() as f64 * (r1 * p + wall * dp))
}

/// Spring height h giving static stiffness `target` with free oil (inverting k ∝ h³ for exact constraints,
/// by bisection with a stiff connection) \[m\].
pub fn height_for_static_stiffness(c: &HydraulicCoupling, target: f64) -> f64 {
    let f = |h: f64| free_oil_stiffness(&c.with_spring_height(h)) - target;
    let (mut lo, mut hi) = (1e-5 * c.spring_length(), c.spring_length());
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if f(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    (lo * hi).sqrt()
}
