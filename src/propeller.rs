//! Propeller: inertia (on its node), the propeller law and its geometry for the ice rules.

/// Propeller geometry used by the ice-class rules \[m\].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PropellerGeometry {
    /// Diameter D \[m\].
    pub diameter: Option<f64>,
    /// Hub diameter d \[m\].
    pub hub_diameter: Option<f64>,
    /// Pitch at 0.7 R, P0.7 \[m\].
    pub pitch_07: Option<f64>,
    /// Blade thickness at 0.7 R, t0.7 \[m\].
    pub thickness_07: Option<f64>,
}

/// A propeller on a node, absorbing Q = k·ω·|ω|.
#[derive(Debug, Clone, PartialEq)]
pub struct Propeller {
    /// Index of the node carrying the propeller.
    pub node: usize,
    /// Propeller law coefficient k [N·m·s²/rad²] (open water).
    pub law_coefficient: f64,
    /// Bollard-condition law coefficient [N·m·s²/rad²], if known.
    pub bollard_law_coefficient: Option<f64>,
    /// Geometry for the ice rules.
    pub geometry: PropellerGeometry,
}

/// The propeller law: absorbed torque Q = k·ω·|ω| for law coefficient `k` [N·m·s²/rad²] at propeller speed
/// `omega` [rad/s], in [N·m]. Written once, for the linear core ([`Propeller::torque`]) and the time domain
/// (which picks the open-water or the bollard coefficient).
pub fn law_torque(k: f64, omega: f64) -> f64 {
    k * omega * omega.abs()
}

/// The propeller law's linearised damping dQ/dω = 2k|ω| [N·m·s/rad] (see [`law_torque`]).
pub fn law_damping(k: f64, omega: f64) -> f64 {
    2.0 * k * omega.abs()
}

/// The propeller law as an element on its node (a damper to ground): in the time domain the absorbed torque
/// Q = k·θ̇|θ̇| ([`law_torque`]), in the frequency domain its linearisation dQ/dω = 2k|Ω| at the operating speed
/// Ω of the propeller ([`law_damping`]); the one local coordinate is the node angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerLaw {
    /// Law coefficient k [N·m·s²/rad²].
    pub coefficient: f64,
    /// The propeller's speed per unit speed of the speed node (gear ratios) [-].
    pub speed_ratio: f64,
}

impl crate::element::Element for PropellerLaw {
    fn is_speed_dependent(&self) -> bool {
        self.coefficient > 0.0
    }

    /// At rest: no stiffness, no damping (dQ/dω = 0 at ω = 0).
    fn stamp(&self, omega: f64) -> crate::element::Stamp {
        self.stamp_at_speed(omega, 0.0)
    }

    fn stamp_at_speed(&self, _omega: f64, speed: f64) -> crate::element::Stamp {
        crate::element::Stamp::lumped(0.0, law_damping(self.coefficient, speed * self.speed_ratio))
    }

    fn elastic_forces(&self, _omega: f64, _u: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
    }

    fn strain_energy(&self, _omega: f64, _u: &[f64]) -> f64 {
        0.0
    }

    /// The absorbed torque on the node: −k·θ̇|θ̇| [N·m].
    fn forces(&self, _u: &[f64], u_dot: &[f64], out: &mut [f64]) {
        out[0] = -law_torque(self.coefficient, u_dot[0]);
    }

    fn outputs(
        &self,
        _name: &str,
        _element: usize,
        _map: &[crate::element::Combination],
    ) -> Vec<crate::assembly::Output> {
        Vec::new()
    }
}

impl Propeller {
    /// The propeller law as an element, with the speed ratio of its node `speed_ratio` [-].
    pub fn law(&self, speed_ratio: f64) -> PropellerLaw {
        PropellerLaw { coefficient: self.law_coefficient, speed_ratio }
    }

    /// Absorbed torque Q = k·ω·|ω| at propeller speed ω (open water) [N·m].
    pub fn torque(&self, omega: f64) -> f64 {
        law_torque(self.law_coefficient, omega)
    }

    /// Linearised damping dQ/dω = 2k|ω| at propeller speed ω (open water) [N·m·s/rad].
    pub fn damping(&self, omega: f64) -> f64 {
        law_damping(self.law_coefficient, omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_linearised_damping_is_the_derivative_of_the_law() {
        for w in [-20.0, -1.0, 0.5, 15.7] {
            let (k, h) = (2.3e3, 1e-6 * f64::abs(w));
            let fd = (law_torque(k, w + h) - law_torque(k, w - h)) / (2.0 * h);
            assert!((fd - law_damping(k, w)).abs() <= 1e-8 * law_damping(k, w), "ω = {w}");
        }
        // the law opposes the rotation in both directions
        assert_eq!(law_torque(2.0, -3.0), -18.0);
    }
}
