//! The oil: compressibility with entrained air and a vapour-pressure floor, and the slit flow laws.
//!
//! # Compressibility (thesis eqs 2.23–2.27)
//!
//! The chamber holds oil with a volume fraction α of free gas (entrained air, plus a tiny cavitation-nucleus
//! fraction α_n so the floor exists without air) at the mean pressure p̄. The gas is isothermal at its partial
//! pressure above the vapour pressure p_v, so the mixture's compressibility is
//!
//! ```text
//! 1/β_eff(p) = 1/β + α·(p̄ − p_v)/(p − p_v)²          (eq 2.27 with V_air/V = α(p̄ − p_v)/(p − p_v))
//! ```
//!
//! and its density relative to the mean state, ε = ρ/ρ̄, follows d ln ε = dp/β_eff:
//!
//! ```text
//! ln ε(p) = (p − p̄)/β + α·(1 − (p̄ − p_v)/(p − p_v)).
//! ```
//!
//! As p → p_v the gas expands without bound (ε → 0): the pressure of an expanding chamber cannot fall below the
//! vapour pressure, however fast the volume grows.
//!
//! # Chamber state and energy
//!
//! A chamber's state is its oil content c = m/ρ̄ (the volume its oil fills at the mean pressure); the pressure
//! follows from ε(p) = c/V. The stored energy E(c, V) satisfies ∂E/∂V = −p and ∂E/∂c = G(p) with
//! G(p) = ∫_{p̄}^{p} dp'/ε(p'), so a slit that moves oil content at the rate q from A to B dissipates exactly
//! q·(G(p_A) − G(p_B)) — the energy balance closes to integration accuracy, not to O(p/β).
//!
//! # Slit flow (thesis eqs 3.66–3.67)
//!
//! The gap between the spring tip and the inner star is a slit of height h (the radial clearance ΔK_r),
//! width w (the spring width) and length ℓ in the flow direction (default: the spring height at its tip).
//!
//! - `LaminarTurbulent` (default): the pressure drop of a short slit as the sum of the viscous (plane
//!   Poiseuille) and the inertial (orifice) losses, Δp = R_l·Q + R_t·Q·|Q| with R_l = 12μℓ/(w h³) and
//!   R_t = ρ/(2 (C_d A)²), A = w·h. Laminar at low Reynolds number, the orifice law at high, smooth between
//!   (transition at Q* = R_l/R_t). Merritt, *Hydraulic Control Systems* (Wiley 1967), §3.2 (orifice flow) and
//!   §3.4 (laminar flow between parallel plates); the series sum of the two losses is the standard short-tube
//!   model (e.g. Idelchik, *Handbook of Hydraulic Resistance*, 3rd ed., §4-1).
//! - `Orifice`: Q = C_d A √(2|Δp|/ρ)·sign Δp (eq 3.66), regularised below a transition pressure Δp_r as
//!   Q = C_d A √(2/ρ)·Δp/(Δp² + Δp_r²)^{1/4} (Ellman & Piché 1999, "A two regime orifice flow formula for
//!   numerical simulation", J. Dyn. Sys. Meas. Control 121).
//! - `Arctan`: the thesis's regularisation Q = C_d A ((2/π)·a·arctan(sΔp) + bΔp) (eq 3.67), with a, s, b
//!   fitted by least squares to the orifice law over |Δp| ≤ Δp_fit (the thesis fitted them by eye).

use crate::la::quadrature;
use serde::{Deserialize, Serialize};

/// Oil properties and the chamber's mean state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Oil {
    /// Density ρ̄ at the mean pressure [kg/m³].
    pub density: f64,
    /// Kinematic viscosity ν [m²/s].
    pub kinematic_viscosity: f64,
    /// Bulk modulus of the gas-free oil β \[Pa\].
    pub bulk_modulus: f64,
    /// Free gas (entrained air) volume fraction at the mean pressure α [-].
    pub air_fraction: f64,
    /// Cavitation-nucleus gas fraction α_n added to α so the vapour-pressure floor always exists [-].
    pub nucleus_fraction: f64,
    /// Vapour pressure p_v (absolute) \[Pa\].
    pub vapour_pressure: f64,
    /// Mean chamber pressure p̄ (absolute; the oil supply pressure) \[Pa\].
    pub mean_pressure: f64,
}

impl Oil {
    /// Dynamic viscosity μ = ρν [Pa·s].
    pub fn dynamic_viscosity(&self) -> f64 {
        self.density * self.kinematic_viscosity
    }

    fn alpha(&self) -> f64 {
        self.air_fraction + self.nucleus_fraction
    }

    /// Effective bulk modulus β_eff(p) \[Pa\] (0 at and below the vapour pressure).
    pub fn effective_bulk_modulus(&self, p: f64) -> f64 {
        let d = p - self.vapour_pressure;
        if d <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 / self.bulk_modulus + self.alpha() * (self.mean_pressure - self.vapour_pressure) / (d * d))
    }

    /// ln ε(p), the log of the density relative to the mean state [-]; −∞ at the vapour pressure.
    pub fn ln_density_ratio(&self, p: f64) -> f64 {
        let d = p - self.vapour_pressure;
        if d <= 0.0 {
            return f64::NEG_INFINITY;
        }
        (p - self.mean_pressure) / self.bulk_modulus
            + self.alpha() * (1.0 - (self.mean_pressure - self.vapour_pressure) / d)
    }

    /// ln ε at p = p̄ + δ, computed from the deviation δ without cancellation [-]; −∞ at or below p_v.
    pub fn ln_density_ratio_deviation(&self, delta: f64) -> f64 {
        let d0 = self.mean_pressure - self.vapour_pressure;
        let d = d0 + delta;
        if d <= 0.0 {
            return f64::NEG_INFINITY;
        }
        delta / self.bulk_modulus + self.alpha() * delta / d
    }

    /// ε(p) = ρ/ρ̄ [-].
    pub fn density_ratio(&self, p: f64) -> f64 {
        self.ln_density_ratio(p).exp()
    }

    /// Pressure for a density ratio ε \[Pa\], by Newton on y = ln(p − p_v) (always above p_v).
    pub fn pressure_for_density_ratio(&self, eps: f64) -> f64 {
        let target = eps.ln();
        let pv = self.vapour_pressure;
        let mut y =
            (self.mean_pressure - pv + self.bulk_modulus * (eps - 1.0)).max(1e-6 * (self.mean_pressure - pv)).ln();
        for _ in 0..100 {
            let p = pv + y.exp();
            let r = self.ln_density_ratio(p) - target;
            // d ln ε / dy = (dp/dy)/β_eff = (p − p_v)/β_eff
            let slope = (p - pv) / self.effective_bulk_modulus(p);
            let step = (r / slope).clamp(-2.0, 2.0);
            y -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        pv + y.exp()
    }

    /// G(p) = ∫_{p̄}^{p} dp'/ε(p') \[Pa\], by 16-point Gauss–Legendre on sub-intervals (energy bookkeeping only).
    pub fn flow_potential(&self, p: f64) -> f64 {
        quadrature::composite(|x| 1.0 / self.density_ratio(x), self.mean_pressure, p, 16, 8)
    }

    /// G(p_a) − G(p_b) = ∫_{p_b}^{p_a} dp/ε(p) \[Pa\] (one 16-point Gauss–Legendre panel: 1/ε is nearly linear in p
    /// away from the vapour pressure; two panels close to it).
    pub fn flow_potential_difference(&self, pa: f64, pb: f64) -> f64 {
        let near_vapour = pa.min(pb) < 10.0 * self.vapour_pressure + 0.1 * self.mean_pressure;
        quadrature::composite(|x| 1.0 / self.density_ratio(x), pb, pa, 16, if near_vapour { 8 } else { 1 })
    }
}

/// Which slit flow law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SlitLawKind {
    /// Laminar plus orifice losses in series (default).
    #[default]
    LaminarTurbulent,
    /// Regularised orifice law (eq 3.66).
    Orifice,
    /// The thesis's arctan form (eq 3.67), fitted to the orifice law.
    Arctan,
}

/// A slit flow law Q(Δp) with its parameters resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum SlitLaw {
    /// Δp = R_l Q + R_t Q|Q|.
    LaminarTurbulent {
        /// Laminar resistance R_l = 12μℓ/(w h³) [Pa·s/m³].
        laminar: f64,
        /// Turbulent resistance R_t = ρ/(2(C_d A)²) [Pa·s²/m⁶].
        turbulent: f64,
    },
    /// Q = k·Δp/(Δp² + Δp_r²)^{1/4}, k = C_d A √(2/ρ).
    Orifice {
        /// C_d A √(2/ρ) [m³/s/√Pa].
        coefficient: f64,
        /// Regularisation pressure Δp_r \[Pa\].
        transition: f64,
    },
    /// Q = C_d A((2/π) a arctan(sΔp) + bΔp).
    Arctan {
        /// C_d·A \[m²\].
        cd_area: f64,
        /// a [m/s].
        a: f64,
        /// s [1/Pa].
        s: f64,
        /// b [m/(s·Pa)].
        b: f64,
    },
    /// No flow (slit closed).
    Closed,
}

impl SlitLaw {
    /// Volumetric flow from A to B for Δp = p_A − p_B [m³/s].
    pub fn flow(&self, dp: f64) -> f64 {
        match *self {
            SlitLaw::LaminarTurbulent { laminar, turbulent } => {
                2.0 * dp / (laminar + (laminar * laminar + 4.0 * turbulent * dp.abs()).sqrt())
            }
            SlitLaw::Orifice { coefficient, transition } => {
                coefficient * dp / (dp * dp + transition * transition).sqrt().sqrt()
            }
            SlitLaw::Arctan { cd_area, a, s, b } => {
                cd_area * (2.0 / std::f64::consts::PI * a * (s * dp).atan() + b * dp)
            }
            SlitLaw::Closed => 0.0,
        }
    }

    /// dQ/dΔp at Δp [m³/(s·Pa)].
    pub fn conductance(&self, dp: f64) -> f64 {
        match *self {
            SlitLaw::LaminarTurbulent { laminar, turbulent } => {
                let q = self.flow(dp);
                1.0 / (laminar + 2.0 * turbulent * q.abs())
            }
            SlitLaw::Orifice { coefficient, transition } => {
                let r2 = dp * dp + transition * transition;
                coefficient * (r2 - 0.5 * dp * dp) / r2.powf(1.25)
            }
            SlitLaw::Arctan { cd_area, a, s, b } => {
                cd_area * (2.0 / std::f64::consts::PI * a * s / (1.0 + s * s * dp * dp) + b)
            }
            SlitLaw::Closed => 0.0,
        }
    }

    /// Build a law from its kind and the slit's geometry and oil.
    ///
    /// `gap` h \[m\], `width` w \[m\], `length` ℓ \[m\] (the laminar loss), `cd_area` the effective orifice area
    /// C_d·A \[m²\] (the turbulent loss), `fit_pressure` Δp_fit / Δp_r \[Pa\].
    pub fn new(
        kind: SlitLawKind,
        oil: &Oil,
        gap: f64,
        width: f64,
        length: f64,
        cd_area: f64,
        fit_pressure: f64,
    ) -> SlitLaw {
        if cd_area == 0.0 {
            return SlitLaw::Closed;
        }
        match kind {
            SlitLawKind::LaminarTurbulent => SlitLaw::LaminarTurbulent {
                laminar: 12.0 * oil.dynamic_viscosity() * length / (width * gap.powi(3)),
                turbulent: oil.density / (2.0 * cd_area.powi(2)),
            },
            SlitLawKind::Orifice => {
                SlitLaw::Orifice { coefficient: cd_area * (2.0 / oil.density).sqrt(), transition: fit_pressure * 1e-3 }
            }
            SlitLawKind::Arctan => {
                let (a, s, b) = fit_arctan(oil.density, fit_pressure);
                SlitLaw::Arctan { cd_area, a, s, b }
            }
        }
    }
}

/// Least-squares fit of (2/π)a·arctan(sΔp) + bΔp to √(2|Δp|/ρ)·sign Δp on 0 ≤ Δp ≤ Δp_fit: for each trial s
/// the best (a, b) is linear least squares; s is found by golden-section search on the residual.
fn fit_arctan(rho: f64, dp_fit: f64) -> (f64, f64, f64) {
    let n = 400;
    let pts: Vec<f64> = (1..=n).map(|i| dp_fit * (i as f64 / n as f64).powi(2)).collect();
    let target: Vec<f64> = pts.iter().map(|&p| (2.0 * p / rho).sqrt()).collect();
    let solve_ab = |s: f64| -> (f64, f64, f64) {
        // minimise Σ (a·u + b·v − y)², u = (2/π)arctan(sp), v = p
        let (mut suu, mut suv, mut svv, mut suy, mut svy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (&p, &y) in pts.iter().zip(&target) {
            let u = 2.0 / std::f64::consts::PI * (s * p).atan();
            suu += u * u;
            suv += u * p;
            svv += p * p;
            suy += u * y;
            svy += p * y;
        }
        let det = suu * svv - suv * suv;
        let a = (suy * svv - svy * suv) / det;
        let b = (suu * svy - suv * suy) / det;
        let r: f64 = pts
            .iter()
            .zip(&target)
            .map(|(&p, &y)| (a * 2.0 / std::f64::consts::PI * (s * p).atan() + b * p - y).powi(2))
            .sum();
        (a, b, r)
    };
    // search log10(s·Δp_fit) in [−1, 4]
    let (mut lo, mut hi) = (-1.0f64, 4.0f64);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let m1 = hi - g * (hi - lo);
        let m2 = lo + g * (hi - lo);
        let r1 = solve_ab(10f64.powf(m1) / dp_fit).2;
        let r2 = solve_ab(10f64.powf(m2) / dp_fit).2;
        if r1 < r2 {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    let s = 10f64.powf(0.5 * (lo + hi)) / dp_fit;
    let (a, b, _) = solve_ab(s);
    (a, s, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oil() -> Oil {
        Oil {
            density: 890.0,
            kinematic_viscosity: 11.5e-6,
            bulk_modulus: 1.57e9,
            air_fraction: 0.0,
            nucleus_fraction: 1e-7,
            vapour_pressure: 1e3,
            mean_pressure: 3e5,
        }
    }

    #[test]
    fn pressure_inverts_density_ratio_and_stays_above_vapour() {
        let o = oil();
        for p in [2e3, 1e4, 3e5, 5e6, 3e7] {
            let e = o.density_ratio(p);
            let back = o.pressure_for_density_ratio(e);
            assert!((back - p).abs() <= 1e-9 * p, "{p} → {e} → {back}");
        }
        let p = o.pressure_for_density_ratio(0.5);
        assert!(p > o.vapour_pressure && p < 1.1 * o.vapour_pressure + 1e3);
        assert!((o.density_ratio(o.mean_pressure) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn laminar_turbulent_law_has_both_limits() {
        let law = SlitLaw::new(SlitLawKind::LaminarTurbulent, &oil(), 0.9e-3, 0.1, 0.03, 0.6 * 0.9e-3 * 0.1, 1e6);
        let SlitLaw::LaminarTurbulent { laminar, turbulent } = law else { panic!() };
        // laminar limit Q = Δp/R_l (first correction −R_t·Δp/R_l² relative), orifice limit Q = √(Δp/R_t)
        let dp = 1.0;
        let rel = (law.flow(dp) - dp / laminar) / (dp / laminar);
        let first = -turbulent * dp / (laminar * laminar);
        assert!((rel - first).abs() < 1e-3 * first.abs(), "{rel} vs {first}");
        let dp = 1e9;
        assert!((law.flow(dp) - (dp / turbulent).sqrt()).abs() / (dp / turbulent).sqrt() < 2e-2);
        // conductance by central difference
        for dp in [-3e5f64, -10.0, 0.0, 50.0, 2e6] {
            let h = 1e-6 * (1.0 + dp.abs());
            let fd = (law.flow(dp + h) - law.flow(dp - h)) / (2.0 * h);
            assert!((fd - law.conductance(dp)).abs() <= 1e-6 * law.conductance(dp).abs());
        }
    }
}
