//! Geislinger catalogue coupling: frequency-dependent dynamic stiffness and damping factor.
//!
//! Thesis eqs 2.13–2.18 (Geislinger catalogue 2013), with the corrected damping-factor ranges of DESIGN.md
//! (the ranges are in r = ω/ω0, which makes κ and C_Tdyn continuous):
//!
//! ```text
//! C_Tdyn = C_Tstat·(1 + 0.37 r)        r ≤ 1        (2.13)
//! C_Tdyn = C_Tstat·(1.1 + 0.27 r)      r ≥ 1        (2.14)
//! κ      = 0.02 + 1.1 r                r ≤ 0.3      (2.16)
//! κ      = 0.2 + 0.5 r                 0.3 ≤ r ≤ 1  (2.17)
//! κ      = 0.7                         r ≥ 1        (2.18)
//! b      = κ·C_Tdyn/ω                                (2.15)
//! ```
//!
//! In the frequency domain the coupling is the complex stiffness C_Tdyn(ω)·(1 + iκ(ω)).

use crate::assembly::{Output, OutputKind, TorqueLaw};
use crate::element::{Combination, Element, Spring, Stamp};
use faer::c64;

/// Range of ω/ω0 at which torvib evaluates a coupling's laws and runs its rig [-].
///
/// The catalogue states its laws up to about 2·ω0 and torvib extrapolates them to 20·ω0 (C_Tdyn grows linearly,
/// κ is constant); beyond that they describe nothing. Below 1e-3·ω0 one rig cycle lasts over 6000/ω0 s and the
/// catalogue's damping coefficient κ·C_Tdyn/ω grows without bound.
pub const FREQUENCY_RATIO_RANGE: [f64; 2] = [1e-3, 20.0];

/// Catalogue data of a Geislinger coupling.
#[derive(Debug, Clone, PartialEq)]
pub struct CatalogueCoupling {
    /// Static torsional stiffness C_Tstat [N·m/rad].
    pub static_stiffness: f64,
    /// Characteristic coupling frequency ω0 [rad/s].
    pub characteristic_frequency: f64,
    /// Nominal torque T_KN [N·m].
    pub nominal_torque: f64,
    /// Inner member inertia J1 [kg·m²].
    pub inner_inertia: f64,
    /// Outer member inertia J2 [kg·m²].
    pub outer_inertia: f64,
}

impl CatalogueCoupling {
    /// Dynamic torsional stiffness C_Tdyn(ω), eqs 2.13–2.14 [N·m/rad].
    pub fn dynamic_stiffness(&self, omega: f64) -> f64 {
        let r = omega.abs() / self.characteristic_frequency;
        self.static_stiffness * if r <= 1.0 { 1.0 + 0.37 * r } else { 1.1 + 0.27 * r }
    }

    /// Non-dimensional damping factor κ(ω), eqs 2.16–2.18 with ranges in r = ω/ω0 [-].
    pub fn damping_factor(&self, omega: f64) -> f64 {
        let r = omega.abs() / self.characteristic_frequency;
        if r <= 0.3 {
            0.02 + 1.1 * r
        } else if r <= 1.0 {
            0.2 + 0.5 * r
        } else {
            0.7
        }
    }

    /// Equivalent viscous damping b = κ·C_Tdyn/ω, eq 2.15 [N·m·s/rad]. Infinite at ω = 0.
    pub fn damping_coefficient(&self, omega: f64) -> f64 {
        self.damping_factor(omega) * self.dynamic_stiffness(omega) / omega.abs()
    }

    /// Complex stiffness C_Tdyn(ω)·(1 + iκ(ω)) [N·m/rad]; for ω < 0 the conjugate (a real time response).
    pub fn complex_stiffness(&self, omega: f64) -> c64 {
        let k = self.dynamic_stiffness(omega);
        let z = c64::new(k, k * self.damping_factor(omega));
        if omega < 0.0 { z.conj() } else { z }
    }
}

impl CatalogueCoupling {
    /// The classic linear model of the coupling (the thesis's coupling-ref, §5.1): C_Tstat with the catalogue's
    /// viscous damping κ·C_Tdyn/ω taken at `reference_frequency` [rad/s]; the one place it is built.
    pub fn classic_linear(&self, reference_frequency: f64) -> Spring {
        Spring { stiffness: self.static_stiffness, damping: self.damping_coefficient(reference_frequency) }
    }
}

/// The catalogue coupling as an element: C_Tdyn(ω) with the viscous damping κ·C_Tdyn/ω at ω (0 at ω = 0), and
/// the complex stiffness C_Tdyn(ω)(1 + iκ(ω)) for the frequency domain.
impl Element for CatalogueCoupling {
    fn is_frequency_dependent(&self) -> bool {
        true
    }

    fn stamp(&self, omega: f64) -> Stamp {
        let c = if omega.abs() > 0.0 { self.damping_coefficient(omega) } else { 0.0 };
        Stamp::lumped(self.dynamic_stiffness(omega), c)
    }

    fn complex_stiffness(&self, omega: f64) -> Option<c64> {
        Some(CatalogueCoupling::complex_stiffness(self, omega))
    }

    fn elastic_forces(&self, omega: f64, u: &[f64], out: &mut [f64]) {
        out[0] = self.dynamic_stiffness(omega) * u[0];
    }

    fn strain_energy(&self, omega: f64, u: &[f64]) -> f64 {
        0.5 * self.dynamic_stiffness(omega) * u[0].powi(2)
    }

    fn outputs(&self, name: &str, element: usize, map: &[Combination]) -> Vec<Output> {
        vec![Output {
            name: name.to_string(),
            kind: OutputKind::ElementTorque { element },
            terms: map[0].clone(),
            law: TorqueLaw::Catalogue(self.clone()),
            alias: false,
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bc110() -> CatalogueCoupling {
        // thesis Table A.1
        CatalogueCoupling {
            static_stiffness: 4.7e6,
            characteristic_frequency: 690.0,
            nominal_torque: 218e3,
            inner_inertia: 21.7,
            outer_inertia: 305.0,
        }
    }

    #[test]
    fn laws_are_continuous_at_range_edges() {
        let c = bc110();
        for r in [0.3, 1.0] {
            let w = r * c.characteristic_frequency;
            let (lo, hi) = (w * (1.0 - 1e-12), w * (1.0 + 1e-12));
            assert!((c.damping_factor(lo) - c.damping_factor(hi)).abs() < 1e-9);
            assert!((c.dynamic_stiffness(lo) - c.dynamic_stiffness(hi)).abs() / c.static_stiffness < 1e-9);
        }
        // values at the edges: κ(0.3) = 0.35, κ(1) = 0.7, C_Tdyn(1) = 1.37 C_Tstat
        assert!((c.damping_factor(0.3 * 690.0) - 0.35).abs() < 1e-12);
        assert!((c.damping_factor(690.0) - 0.7).abs() < 1e-12);
        assert!((c.dynamic_stiffness(690.0) / 4.7e6 - 1.37).abs() < 1e-12);
    }
}
