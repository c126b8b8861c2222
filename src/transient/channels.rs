//! The recorded channels of a transient run: what each one is ([`ChannelKey`], a typed key that also gives the
//! channel's display name, unit and whether it enters the peak-torque table), and their values at a state.

use super::drive_train::{Contact, DriveTrain};
use crate::assembly::OutputKind;
use crate::model::End;
use std::fmt;

/// A quantity of a hydraulic coupling recorded in the time domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CouplingQuantity {
    /// T1, transmitted from the inner member (engine side) into the coupling [N·m].
    InnerTorque,
    /// T2, delivered by the coupling to the outer member (propeller side) [N·m].
    OuterTorque,
    /// Twist θ1 − θ2 \[rad\].
    Twist,
    /// Chamber pressure p_A of the first modelled cell \[Pa\].
    PressureA,
    /// Chamber pressure p_B of the first modelled cell \[Pa\].
    PressureB,
    /// p_A − p_B \[Pa\].
    PressureDifference,
    /// Flow through the slits of all cells [m³/s].
    SlitFlow,
    /// Chamber volume V_A of the first modelled cell \[m³\].
    VolumeA,
    /// Chamber volume V_B of the first modelled cell \[m³\].
    VolumeB,
    /// The limiter's torque on the inner member [N·m].
    LimiterTorque,
    /// 1 while the limiter is in contact, 0 otherwise [-].
    LimiterContact,
}

impl CouplingQuantity {
    /// Every quantity, in the order they are recorded.
    pub const ALL: [CouplingQuantity; 11] = [
        CouplingQuantity::InnerTorque,
        CouplingQuantity::OuterTorque,
        CouplingQuantity::Twist,
        CouplingQuantity::PressureA,
        CouplingQuantity::PressureB,
        CouplingQuantity::PressureDifference,
        CouplingQuantity::SlitFlow,
        CouplingQuantity::VolumeA,
        CouplingQuantity::VolumeB,
        CouplingQuantity::LimiterTorque,
        CouplingQuantity::LimiterContact,
    ];

    fn label(self) -> &'static str {
        match self {
            CouplingQuantity::InnerTorque => "T1 (engine side)",
            CouplingQuantity::OuterTorque => "T2 (propeller side)",
            CouplingQuantity::Twist => "twist",
            CouplingQuantity::PressureA => "p_A",
            CouplingQuantity::PressureB => "p_B",
            CouplingQuantity::PressureDifference => "p_A − p_B",
            CouplingQuantity::SlitFlow => "slit flow",
            CouplingQuantity::VolumeA => "V_A",
            CouplingQuantity::VolumeB => "V_B",
            CouplingQuantity::LimiterTorque => "limiter torque",
            CouplingQuantity::LimiterContact => "limiter contact",
        }
    }

    fn unit(self) -> &'static str {
        match self {
            CouplingQuantity::InnerTorque | CouplingQuantity::OuterTorque | CouplingQuantity::LimiterTorque => "N·m",
            CouplingQuantity::Twist => "rad",
            CouplingQuantity::PressureA | CouplingQuantity::PressureB | CouplingQuantity::PressureDifference => "Pa",
            CouplingQuantity::SlitFlow => "m³/s",
            CouplingQuantity::VolumeA | CouplingQuantity::VolumeB => "m³",
            CouplingQuantity::LimiterContact => "-",
        }
    }
}

/// What a recorded channel is. Its [`Display`](fmt::Display) is the channel's name in tables, plots and JSON.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ChannelKey {
    /// Speed of a node [rad/s].
    NodeSpeed {
        /// Node name.
        node: String,
    },
    /// A torque output of the assembly (a lumped element's torque, a distributed shaft's end torque) [N·m].
    Torque {
        /// The element's name.
        element: String,
        /// Output name (as `--output NAME`): the element's name, or `NAME.from`/`NAME.to` for a distributed
        /// shaft.
        output: String,
    },
    /// Twist θ_from − θ_to of a linear element \[rad\].
    Twist {
        /// Element name.
        element: String,
    },
    /// A quantity of a hydraulic coupling.
    Coupling {
        /// Element name.
        element: String,
        /// Which quantity.
        quantity: CouplingQuantity,
    },
    /// The engine's torque [N·m].
    EngineTorque,
    /// The governor's speed set-point [rad/s].
    EngineSetpoint,
    /// The propeller law's absorbed torque [N·m].
    PropellerLawTorque,
    /// The ice torque on the propeller [N·m].
    IceTorque,
}

impl ChannelKey {
    /// Unit of the channel's values.
    pub fn unit(&self) -> &'static str {
        match self {
            ChannelKey::NodeSpeed { .. } | ChannelKey::EngineSetpoint => "rad/s",
            ChannelKey::Twist { .. } => "rad",
            ChannelKey::Coupling { quantity, .. } => quantity.unit(),
            ChannelKey::Torque { .. }
            | ChannelKey::EngineTorque
            | ChannelKey::PropellerLawTorque
            | ChannelKey::IceTorque => "N·m",
        }
    }

    /// The element the channel belongs to, if any.
    pub fn element(&self) -> Option<&str> {
        match self {
            ChannelKey::Torque { element, .. }
            | ChannelKey::Twist { element }
            | ChannelKey::Coupling { element, .. } => Some(element),
            _ => None,
        }
    }

    /// The torque of a lumped element (a linear or classic coupling, a shaft spring) named `element`.
    pub fn lumped_torque(element: &str) -> ChannelKey {
        ChannelKey::Torque { element: element.to_string(), output: element.to_string() }
    }

    /// Whether the channel is a torque transmitted by an element or delivered by the engine (the peak table and
    /// the settling criterion use these).
    pub fn is_element_torque(&self) -> bool {
        matches!(
            self,
            ChannelKey::Torque { .. }
                | ChannelKey::EngineTorque
                | ChannelKey::Coupling { quantity: CouplingQuantity::InnerTorque | CouplingQuantity::OuterTorque, .. }
        )
    }
}

impl fmt::Display for ChannelKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChannelKey::NodeSpeed { node } => write!(f, "{node} speed"),
            ChannelKey::Torque { output, .. } => f.write_str(output),
            ChannelKey::Twist { element } => write!(f, "{element} twist"),
            ChannelKey::Coupling { element, quantity } => write!(f, "{element} {}", quantity.label()),
            ChannelKey::EngineTorque => f.write_str("engine torque"),
            ChannelKey::EngineSetpoint => f.write_str("engine speed set-point"),
            ChannelKey::PropellerLawTorque => f.write_str("propeller law torque"),
            ChannelKey::IceTorque => f.write_str("ice torque"),
        }
    }
}

/// The channels of a drive train, in the order of [`values`].
pub fn keys(dt: &DriveTrain) -> Vec<ChannelKey> {
    let mut out = Vec::new();
    let model = &dt.asm.model;
    for n in &model.nodes {
        out.push(ChannelKey::NodeSpeed { node: n.name.clone() });
    }
    for o in dt.asm.outputs.iter().filter(|o| recorded(o)) {
        let element = match o.kind {
            OutputKind::ElementTorque { element } | OutputKind::ShaftEndTorque { element, .. } => {
                model.elements[element].name.clone()
            }
            OutputKind::NodeAngle | OutputKind::NodeSpeed => unreachable!("node outputs are recorded as speeds"),
        };
        out.push(ChannelKey::Torque { element, output: o.name.clone() });
    }
    // the assembly holds the linear elements only: the hydraulic couplings report their own twist below
    for e in &model.elements {
        out.push(ChannelKey::Twist { element: e.name.clone() });
    }
    for c in &dt.couplings {
        for quantity in CouplingQuantity::ALL {
            out.push(ChannelKey::Coupling { element: c.name.clone(), quantity });
        }
    }
    if dt.engine().is_some() {
        out.push(ChannelKey::EngineTorque);
        out.push(ChannelKey::EngineSetpoint);
    }
    if dt.propeller().is_some() {
        out.push(ChannelKey::PropellerLawTorque);
        out.push(ChannelKey::IceTorque);
    }
    out
}

/// Whether an assembly output is recorded as a torque channel: element torques, not node motions (recorded as
/// speeds) nor aliases (a distributed shaft's bare name repeats its `.from` end).
fn recorded(o: &crate::assembly::Output) -> bool {
    !matches!(o.kind, OutputKind::NodeAngle | OutputKind::NodeSpeed) && !o.alias
}

/// The channels' values at physical state `x` and time `t` \[s\], in the order of [`keys`].
pub fn values(dt: &mut DriveTrain, t: f64, x: &[f64]) -> Vec<f64> {
    let nd = dt.nd;
    let mut out = Vec::new();
    for i in 0..dt.asm.model.nodes.len() {
        let dof = dt.asm.node_dof(i);
        out.push(x[nd + dof.0] * dof.1);
    }
    for o in dt.asm.outputs.iter().filter(|o| recorded(o)) {
        out.push(o.time_value(&x[..nd], &x[nd..2 * nd]));
    }
    for e in &dt.asm.model.elements {
        let angle = |end: &End| match *end {
            End::Node(i) => {
                let dof = dt.asm.node_dof(i);
                x[dof.0] * dof.1
            }
            End::Ground => 0.0,
        };
        out.push(angle(&e.from) - angle(&e.to));
    }
    for c in &mut dt.couplings {
        let tq = c.torques(x, nd);
        let ch = c.chamber(x, 0);
        let n = c.element.model.cells() as f64;
        let [p_a, p_b] = ch.pressure;
        let [v_a, v_b] = ch.volume;
        out.extend([tq.inner, tq.outer, c.twist(x), p_a, p_b, ch.pressure_difference, n * ch.flow, v_a, v_b]);
        out.push(tq.limiter);
        out.push(if c.element.contact == Contact::Free { 0.0 } else { 1.0 });
    }
    if let Some(e) = dt.engine() {
        out.push(e.torque(t, x, nd).0);
        out.push(e.engine.schedule.setpoint(t));
    }
    if let Some(p) = dt.propeller() {
        let (law, ice) = p.torques(x, nd);
        out.push(law);
        out.push(ice);
    }
    out
}
