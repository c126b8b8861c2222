//! Model files: TOML (serde) → a validated, typed [`Model`].
//!
//! A drive train is a graph of named nodes (rotating inertias) joined by elements (shafts, distributed shafts,
//! couplings) and gears. The reserved node name `ground` is a fixed (non-rotating) end. Every key is
//! documented with its unit, default and an example in the README's "Model file reference".
//!
//! A model can also be written in code with [`Model::builder`] ([`ModelBuilder`]): it fills the same
//! [`file`](mod@file) sections and goes through the same validation, with the same messages.

mod builder;
mod cylinders;
pub mod file;
mod validate;

pub use builder::{BUILDER_SOURCE, ModelBuilder, PhysicalModel};
pub use cylinders::{BladeOrder, CylinderTrain, EngineLoad, OrderExcitation, ShaftStress};

pub use crate::input::{MAGNITUDE_RANGE, read};

use crate::coupling::CouplingRecord;
use crate::error::InputError;
use crate::propeller::Propeller;
use crate::shaft::UniformShaft;
use std::f64::consts::PI;

/// The reserved name of the fixed reference.
pub const GROUND: &str = "ground";

/// rpm → rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * PI / 30.0
}

/// rad/s → rpm, rounded to 13 significant digits so that speeds given in rpm come back as written (the
/// round trip through rad/s costs an ulp or two; no speed torvib computes is finer than 1e-12 relative).
pub fn rad_s_to_rpm(w: f64) -> f64 {
    round_significant(w * 30.0 / PI, 13)
}

/// Round to `digits` significant decimal digits.
pub fn round_significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - e);
    if scale.is_finite() && scale > 0.0 { (x * scale).round() / scale } else { x }
}

/// A validated drive-train model.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Name given in the file.
    pub name: String,
    /// Where the model came from (file path or "<bundled …>"), for messages.
    pub source: String,
    /// Nodes (rotating inertias); element and gear ends index into this list.
    pub nodes: Vec<Node>,
    /// Elastic elements.
    pub elements: Vec<Element>,
    /// Rigid gear meshes.
    pub gears: Vec<Gear>,
    /// Operating range, if given.
    pub operating: Option<Operating>,
    /// Propeller, if given.
    pub propeller: Option<Propeller>,
    /// The propeller's blade-order excitation (`propeller.blade_order_excitation`), if given: it acts on the node
    /// of [`Model::propeller`] and scales with its law ([`Model::order_excitations`]).
    pub blade_order: Option<BladeOrder>,
    /// Harmonic excitations.
    pub excitations: Vec<Excitation>,
    /// Steady speed of every node relative to the speed node (gear ratios applied) [-].
    pub speed_ratios: Vec<f64>,
    /// Engine with governor, if given.
    pub engine: Option<crate::engine::Engine>,
    /// The rules' ice load, if given.
    pub ice: Option<crate::ice::IceLoad>,
    /// The `[ice]` section as written (for sweeps that change class or case).
    pub ice_params: Option<crate::ice::IceParams>,
    /// The engine by cylinder (`[cylinders]`), if given: its throws are nodes of [`Model::nodes`].
    pub cylinders: Option<CylinderTrain>,
}

/// A rotating inertia.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Name.
    pub name: String,
    /// Total polar inertia, own plus what attached elements add (coupling members) [kg·m²].
    pub inertia: f64,
    /// Absolute damping to ground [N·m·s/rad].
    pub damping: f64,
}

/// One end of an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// A node, by index.
    Node(usize),
    /// The fixed reference.
    Ground,
}

/// An elastic element between two ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Name (unique among elements and nodes).
    pub name: String,
    /// The `from` end (twist φ = θ_from − θ_to).
    pub from: End,
    /// The `to` end.
    pub to: End,
    /// What it is.
    pub kind: ElementKind,
    /// The section and material of the IACS UR M68 stress check, if given (shafts only).
    pub stress: Option<ShaftStress>,
    /// The coupling's own limits, if it is a catalogue coupling.
    pub limits: Option<CouplingLimits>,
    /// The largest torque the element may carry in a transient event such as an ice impact (the file's
    /// `maximum_torque`; for a flexible coupling the manufacturer's T_Kmax, for a shaft the designer's
    /// permissible peak torque), if given [N·m].
    pub maximum_torque: Option<f64>,
    /// True for a torsional vibration damper (`damper = true` on a linear coupling): the class calculation adds
    /// the damper-failure case, this element's damping removed ([`crate::job::tva`]).
    pub damper: bool,
}

/// A flexible coupling's limits from the manufacturer's data (issue 13 item 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingLimits {
    /// The nominal torque T_KN [N·m].
    pub nominal_torque: f64,
    /// The permissible continuous vibratory torque T_KW (amplitude), if given [N·m].
    pub permissible_vibratory_torque: Option<f64>,
    /// The permissible continuous power loss P_KV, if given \[W\].
    pub permissible_power_loss: Option<f64>,
}

/// Element physics.
#[derive(Debug, Clone, PartialEq)]
pub enum ElementKind {
    /// Lumped shaft (`[[shaft]]`): a torsional spring with relative viscous damping.
    Shaft {
        /// Torsional stiffness, torque per unit twist φ = θ_from − θ_to [N·m/rad].
        stiffness: f64,
        /// Relative viscous damping, torque per unit twist rate φ̇ (0 when not given) [N·m·s/rad].
        damping: f64,
    },
    /// Uniform distributed shaft.
    DistributedShaft(UniformShaft),
    /// Linear coupling (`[[coupling]]` with `kind = "linear"`): constant stiffness and viscous damping.
    LinearCoupling {
        /// Torsional stiffness, torque per unit twist φ = θ_from − θ_to [N·m/rad].
        stiffness: f64,
        /// Viscous damping, torque per unit twist rate φ̇ (0 when not given) [N·m·s/rad].
        damping: f64,
    },
    /// Geislinger catalogue coupling (frequency-dependent), with its physical model if given.
    CatalogueCoupling(CouplingRecord),
}

impl ElementKind {
    /// Short label for tables.
    pub fn label(&self) -> &'static str {
        match self {
            ElementKind::Shaft { .. } => "shaft",
            ElementKind::DistributedShaft(_) => "distributed shaft",
            ElementKind::LinearCoupling { .. } => "linear coupling",
            ElementKind::CatalogueCoupling(_) => "catalogue coupling",
        }
    }

    /// The element's physics behind the [`crate::element::Element`] interface, for the assembly.
    pub fn element(&self) -> std::sync::Arc<dyn crate::element::Element> {
        use crate::element::Spring;
        match self {
            ElementKind::Shaft { stiffness, damping } | ElementKind::LinearCoupling { stiffness, damping } => {
                std::sync::Arc::new(Spring { stiffness: *stiffness, damping: *damping })
            }
            ElementKind::DistributedShaft(s) => std::sync::Arc::new(s.clone()),
            ElementKind::CatalogueCoupling(c) => std::sync::Arc::new(c.catalogue.clone()),
        }
    }

    /// True when the element's properties depend on frequency.
    pub fn is_frequency_dependent(&self) -> bool {
        matches!(self, ElementKind::CatalogueCoupling(_))
    }
}

/// A rigid gear mesh: ω_from = ratio·ω_to.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// Name.
    pub name: String,
    /// Driving node.
    pub from: usize,
    /// Driven node.
    pub to: usize,
    /// Speed ratio ω_from/ω_to [-].
    pub ratio: f64,
}

/// Operating range and excitation orders.
#[derive(Debug, Clone, PartialEq)]
pub struct Operating {
    /// Rated speed of the speed node [rad/s].
    pub rated_speed: f64,
    /// Minimum operating speed [rad/s].
    pub min_speed: f64,
    /// Maximum operating speed [rad/s].
    pub max_speed: f64,
    /// Rated power \[W\].
    pub rated_power: Option<f64>,
    /// Number of propeller blades Z.
    pub blades: Option<u32>,
    /// Engine orders (per revolution of the engine node) [-].
    pub engine_orders: Vec<f64>,
    /// Node whose speed the operating speeds are.
    pub speed_node: usize,
    /// Node at engine speed.
    pub engine_node: usize,
}

/// A harmonic torque T·cos(order·Ω_node·t + phase) at a node.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Node index.
    pub node: usize,
    /// Order per revolution of that node [-].
    pub order: f64,
    /// Amplitude [N·m].
    pub amplitude: f64,
    /// Phase \[rad\].
    pub phase: f64,
}

impl Model {
    /// Read and validate a model file.
    pub fn from_file(path: &std::path::Path) -> Result<Model, InputError> {
        let file = path.display().to_string();
        let text = read::read_text(path, read::MAX_MODEL_FILE_IN_PIECES_BYTES)?;
        let raw = validate::read(&text, &file)?;
        drop(text); // not held while the model is built
        validate::validate(raw, &file)
    }

    /// Parse and validate model text; `source` names it in messages.
    pub fn from_toml(text: &str, source: &str) -> Result<Model, InputError> {
        validate::parse(text, source)
    }

    /// Index of a node by name.
    pub fn node_index(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// Index of an element by name.
    pub fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name == name)
    }

    /// Name of an end.
    pub fn end_name(&self, end: End) -> &str {
        match end {
            End::Node(i) => &self.nodes[i].name,
            End::Ground => GROUND,
        }
    }

    /// True when some element depends on frequency.
    pub fn has_frequency_dependence(&self) -> bool {
        self.elements.iter().any(|e| e.kind.is_frequency_dependent())
    }

    /// The ice load for other `[ice]` parameters (class, case …) on this model's propeller.
    pub fn ice_load(&self, params: &crate::ice::IceParams) -> Result<crate::ice::IceLoad, InputError> {
        let p = self
            .propeller
            .as_ref()
            .ok_or_else(|| InputError::key(&self.source, "propeller", "missing: the ice load needs the propeller"))?;
        let o = self
            .operating
            .as_ref()
            .ok_or_else(|| InputError::key(&self.source, "operating", "missing: the ice load needs the rated speed"))?;
        let z = o.blades.ok_or_else(|| {
            InputError::key(&self.source, "operating.blades", "missing: the ice load needs the number of blades")
        })?;
        let rule = crate::ice::RulePropeller::try_from(&p.geometry).map_err(|e| e.into_input_error(&self.source))?;
        let rated_rpm = rad_s_to_rpm(o.rated_speed * self.speed_ratios[p.node]);
        params.build(&rule, rated_rpm, z).map_err(|e| e.into_input_error(&self.source))
    }

    /// The model with every physical coupling's cell count changed to `cells`: the hydraulic model and the
    /// catalogue data of its element are scaled alike (stiffness and nominal torque ∝ cells), so the linear
    /// coupling and the linear comparison see the same coupling as the time domain.
    pub fn with_cells(&self, cells: usize) -> Model {
        let mut m = self.clone();
        for e in &mut m.elements {
            if let ElementKind::CatalogueCoupling(CouplingRecord { catalogue: c, physical: Some(h) }) = &mut e.kind {
                let f = cells as f64 / h.cells() as f64;
                c.static_stiffness *= f;
                c.nominal_torque *= f;
                **h = h.with_cells(cells);
            }
        }
        m
    }

    /// The first catalogue coupling with a physical model: (element index, model).
    pub fn physical_coupling(&self) -> Option<(usize, &crate::coupling::hydraulic::HydraulicCoupling)> {
        self.physical_couplings().into_iter().next()
    }

    /// The physical (hydraulic) models of the catalogue couplings that have one: (element index, model), in
    /// element order.
    pub fn physical_couplings(&self) -> Vec<(usize, &crate::coupling::hydraulic::HydraulicCoupling)> {
        self.elements
            .iter()
            .enumerate()
            .filter_map(|(i, e)| match &e.kind {
                ElementKind::CatalogueCoupling(CouplingRecord { physical: Some(h), .. }) => Some((i, h.as_ref())),
                _ => None,
            })
            .collect()
    }

    /// Propeller node speed for a speed-node speed [rad/s].
    pub fn propeller_speed(&self, speed: f64) -> Option<f64> {
        self.propeller.as_ref().map(|p| speed * self.speed_ratios[p.node])
    }
}

/// The bundled reference drive train (synthetic ICE-1A vessel), as TOML text.
pub const REFERENCE_MODEL_TOML: &str = include_str!("../../data/reference_drive_train.toml");

/// Name used for the bundled reference model in messages.
pub const REFERENCE_MODEL_SOURCE: &str = "data/reference_drive_train.toml (bundled)";

/// The bundled reference drive train.
pub fn reference_model() -> Model {
    // The bundled file is checked by the test suite; a failure here is a build defect, not user input.
    Model::from_toml(REFERENCE_MODEL_TOML, REFERENCE_MODEL_SOURCE).expect("bundled reference model is valid")
}
