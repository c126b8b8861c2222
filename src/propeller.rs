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

impl Propeller {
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
