//! The element abstraction: what every elastic element of a drive train provides to both domains.
//!
//! An element acts on its *local coordinates* u: the twist φ = θ_from − θ_to for a lumped element (a shaft, a
//! linear or catalogue coupling), or [θ_from, θ_to, η_0 … η_N] for a distributed shaft, whose modal coordinates
//! η are DOFs of their own. The assembly ([`crate::assembly`]) maps u to the global DOFs (gear ratios
//! included) and loops over the elements; each element gives:
//!
//! - its frequency-domain **stamp** K, C, M on u at frequency ω ([`Element::stamp`]), and its complex stiffness
//!   when it depends on frequency ([`Element::complex_stiffness`]);
//! - its **time-domain forces** f(u, u̇) on u ([`Element::forces`]); the stamp is their Jacobian, K = −∂f/∂u and
//!   C = −∂f/∂u̇ (a test per element shows it);
//! - its **strain energy** and elastic forces summed from its own stiffnesses, without the cancellation of the
//!   assembled K ([`Element::strain_energy`], [`Element::elastic_forces`]);
//! - its named **outputs** ([`Element::outputs`]).
//!
//! The nonlinear elements of the time domain have their own modules with the same four parts: the hydraulic
//! coupling ([`crate::coupling::hydraulic::element`], with internal states and events) and the propeller law
//! ([`crate::propeller`]).

use crate::assembly::Output;
use faer::c64;

/// A small dense matrix on an element's local coordinates, row-major.
pub type LocalMatrix = Vec<Vec<f64>>;

/// A linear combination Σ coeff·q_dof of global DOFs.
pub type Combination = Vec<(usize, f64)>;

/// An element's linear stamp on its local coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Stamp {
    /// Stiffness K (torque per unit twist for a lumped element) [N·m/rad].
    pub stiffness: LocalMatrix,
    /// Viscous damping C [N·m·s/rad].
    pub damping: LocalMatrix,
    /// Mass M [kg·m²].
    pub mass: LocalMatrix,
}

impl Stamp {
    /// The stamp of a lumped element: 1 × 1 stiffness and damping, no mass.
    pub fn lumped(stiffness: f64, damping: f64) -> Stamp {
        Stamp { stiffness: vec![vec![stiffness]], damping: vec![vec![damping]], mass: vec![vec![0.0]] }
    }
}

/// What an elastic element provides to the assembly and to the time domain (see the module doc).
pub trait Element: std::fmt::Debug + Send + Sync {
    /// Number of modal DOFs the element adds to the model (0 for a lumped element).
    fn modal_dofs(&self) -> usize {
        0
    }

    /// Number of local coordinates: 1 (the twist) for a lumped element, 2 + the modal DOFs otherwise.
    fn local_size(&self) -> usize {
        match self.modal_dofs() {
            0 => 1,
            n => 2 + n,
        }
    }

    /// Whether the stamp depends on frequency.
    fn is_frequency_dependent(&self) -> bool {
        false
    }

    /// The stamp K, C, M on the local coordinates at frequency `omega` [rad/s] (ω only matters for a
    /// frequency-dependent element; at ω = 0 its damping is 0).
    fn stamp(&self, omega: f64) -> Stamp;

    /// Whether the stamp depends on the operating speed (the propeller law's linearisation).
    fn is_speed_dependent(&self) -> bool {
        false
    }

    /// The stamp at frequency `omega` [rad/s] and operating speed `speed` of the speed node [rad/s]; the
    /// stamp at ω for the elements that do not depend on speed.
    fn stamp_at_speed(&self, omega: f64, _speed: f64) -> Stamp {
        self.stamp(omega)
    }

    /// The complex stiffness k*(ω) of a frequency-dependent lumped element, torque per unit twist [N·m/rad]
    /// (`None` for the others, whose Z(ω) is K + iωC − ω²M of the stamp).
    fn complex_stiffness(&self, _omega: f64) -> Option<c64> {
        None
    }

    /// Elastic forces K(ω)·u on the local coordinates, summed from the element's own stiffnesses [N·m].
    fn elastic_forces(&self, omega: f64, u: &[f64], out: &mut [f64]);

    /// Strain energy ½uᵀK(ω)u, summed without cancellation \[J\].
    fn strain_energy(&self, omega: f64, u: &[f64]) -> f64;

    /// Time-domain generalised forces on the local coordinates at coordinates `u` and rates `u_dot`:
    /// f = −K(0)·u − C(0)·u̇ for the linear elements [N·m].
    fn forces(&self, u: &[f64], u_dot: &[f64], out: &mut [f64]) {
        self.elastic_forces(0.0, u, out);
        let c = self.stamp(0.0).damping;
        for (a, o) in out.iter_mut().enumerate() {
            *o = -*o - c[a].iter().zip(u_dot).map(|(c, v)| c * v).sum::<f64>();
        }
    }

    /// The element's named outputs: `name` its name, `element` its index in the model, `map` its local
    /// coordinates as combinations of global DOFs.
    fn outputs(&self, name: &str, element: usize, map: &[Combination]) -> Vec<Output>;
}

/// A lumped torsional spring with viscous damping: a `[[shaft]]`, a linear `[[coupling]]`, or the classic linear
/// model of a catalogue coupling ([`crate::coupling::CatalogueCoupling::classic_linear`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// Torsional stiffness, torque per unit twist φ = θ_from − θ_to [N·m/rad].
    pub stiffness: f64,
    /// Viscous damping, torque per unit twist rate φ̇ [N·m·s/rad].
    pub damping: f64,
}

impl Element for Spring {
    fn stamp(&self, _omega: f64) -> Stamp {
        Stamp::lumped(self.stiffness, self.damping)
    }

    fn elastic_forces(&self, _omega: f64, u: &[f64], out: &mut [f64]) {
        out[0] = self.stiffness * u[0];
    }

    fn strain_energy(&self, _omega: f64, u: &[f64]) -> f64 {
        0.5 * self.stiffness * u[0].powi(2)
    }

    fn outputs(&self, name: &str, element: usize, map: &[Combination]) -> Vec<Output> {
        use crate::assembly::{OutputKind, TorqueLaw};
        vec![Output {
            name: name.to_string(),
            kind: OutputKind::ElementTorque { element },
            terms: map[0].clone(),
            law: TorqueLaw::Spring { stiffness: self.stiffness, damping: self.damping },
            alias: false,
        }]
    }
}
