//! Named outputs of an assembly: node angles and element torques as linear functionals of the DOFs.

use crate::coupling::CatalogueCoupling;
use faer::c64;

/// What an output measures.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputKind {
    /// Angle of a node \[rad\].
    NodeAngle,
    /// Angular speed of a node (vibratory part) [rad/s].
    NodeSpeed,
    /// Torque transmitted by a lumped element, k·φ + c·φ̇ with φ = θ_from − θ_to [N·m].
    ElementTorque {
        /// Index in [`Model::elements`](crate::model::Model::elements) of the shaft or coupling.
        element: usize,
    },
    /// Torque at one end of a distributed shaft (positive when transmitted from `from` to `to`) [N·m].
    ShaftEndTorque {
        /// Index in [`Model::elements`](crate::model::Model::elements) of the distributed shaft.
        element: usize,
        /// `false` for the torque at the `from` end (output `NAME` and `NAME.from`), `true` for the torque
        /// delivered at the `to` end (output `NAME.to`).
        to_end: bool,
    },
}

/// How the DOF combination becomes the output at frequency ω.
#[derive(Debug, Clone, PartialEq)]
pub enum TorqueLaw {
    /// The combination is the output.
    Direct,
    /// iω times the combination (a rate).
    Rate,
    /// (k + iωc)·φ with φ the combination (the twist).
    Spring {
        /// The element's torsional stiffness k [N·m/rad].
        stiffness: f64,
        /// The element's viscous damping c [N·m·s/rad].
        damping: f64,
    },
    /// C_Tdyn(ω)(1 + iκ(ω))·φ.
    Catalogue(CatalogueCoupling),
}

/// A named output.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Name used on the command line (`--output NAME`).
    pub name: String,
    /// What it measures.
    pub kind: OutputKind,
    /// The DOF combination (twist for lumped elements).
    pub terms: Vec<(usize, f64)>,
    /// The factor applied to the combination.
    pub law: TorqueLaw,
    /// Another name for an output listed beside it (a distributed shaft's bare `NAME` repeats `NAME.from`):
    /// analyses that report every output leave it out.
    pub alias: bool,
}

impl Output {
    /// Unit of the output.
    pub fn unit(&self) -> &'static str {
        match self.kind {
            OutputKind::NodeAngle => "rad",
            OutputKind::NodeSpeed => "rad/s",
            _ => "N·m",
        }
    }

    /// The factor multiplying the combination at ω.
    pub fn factor(&self, omega: f64) -> c64 {
        match &self.law {
            TorqueLaw::Direct => c64::new(1.0, 0.0),
            TorqueLaw::Rate => c64::new(0.0, omega),
            TorqueLaw::Spring { stiffness, damping } => c64::new(*stiffness, omega * damping),
            TorqueLaw::Catalogue(cat) => cat.complex_stiffness(omega),
        }
    }

    /// Output phasor for a DOF phasor vector at ω.
    pub fn value(&self, omega: f64, q: &[c64]) -> c64 {
        let s: c64 = self.terms.iter().map(|&(d, c)| q[d] * c).sum();
        self.factor(omega) * s
    }

    /// Output of a real DOF vector at a static state (ω = 0; damping plays no part).
    pub fn static_value(&self, q: &[f64]) -> f64 {
        self.law_value(self.combination(q), 0.0)
    }

    /// Output of a time-domain state with DOF angles `q` and DOF speeds `qdot`: the combination, its rate, or
    /// the element torque k·φ + c·φ̇ (a catalogue coupling with its static stiffness, as the linear time domain
    /// models it).
    pub fn time_value(&self, q: &[f64], qdot: &[f64]) -> f64 {
        self.law_value(self.combination(q), self.combination(qdot))
    }

    fn combination(&self, q: &[f64]) -> f64 {
        self.terms.iter().map(|&(d, c)| q[d] * c).sum()
    }

    /// The real torque law of a combination `s` and its rate `r`: the one place it is written.
    fn law_value(&self, s: f64, r: f64) -> f64 {
        match &self.law {
            TorqueLaw::Direct => s,
            TorqueLaw::Rate => r,
            TorqueLaw::Spring { stiffness, damping } => stiffness * s + damping * r,
            TorqueLaw::Catalogue(cat) => cat.static_stiffness * s,
        }
    }
}
