//! The FMU's variables: the one table from which `modelDescription.xml` is written and against which
//! every get and set is checked. Value references are the constants below; [`super::RotorSlave`]
//! matches on the same constants.

use crate::fmi::variables::{Causality, Kind, Unit, ValueRef, Variability, Variable};

// Inputs.
pub const LPR_SPEED: ValueRef = 0;
pub const HPR_SPEED: ValueRef = 1;
// Parameters.
pub const ROTOR_FILE: ValueRef = 10;
pub const SPEED_RATIO: ValueRef = 11;
pub const HPR_SPEED_FROM_RATIO: ValueRef = 12;
pub const FRICTION: ValueRef = 13;
pub const COATING_MODULUS: ValueRef = 14;
pub const CLEARANCE: ValueRef = 15;
/// Unbalance of D1 … D4: UNBALANCE + 0 … 3.
pub const UNBALANCE: ValueRef = 16;
pub const SHAFT_DAMPING: ValueRef = 20;
pub const TIME_STEP: ValueRef = 21;
pub const NEWMARK_GAMMA: ValueRef = 22;
pub const NEWMARK_BETA: ValueRef = 23;
pub const RUB_WINDOW: ValueRef = 24;
pub const HYSTERESIS_RESTITUTION: ValueRef = 25;
pub const REDUCED_ORDER_MODEL: ValueRef = 26;
pub const REDUCTION_CUTOFF: ValueRef = 27;
/// x, y, θz of D1 … D4, then of the LPR and the HPR rub node: NODE_OUTPUTS + 3 k + {0, 1, 2}.
pub const NODE_OUTPUTS: ValueRef = 100;
pub const RUB_NORMAL_FORCE: ValueRef = 120;
pub const RUB_FRICTION_FORCE: ValueRef = 121;
pub const RUB_LPR_TORQUE: ValueRef = 122;
pub const RUB_HPR_TORQUE: ValueRef = 123;
pub const RUB_PENETRATION: ValueRef = 124;
pub const RUB_RADIAL_DISPLACEMENT: ValueRef = 125;
pub const LPR_ANGLE: ValueRef = 126;
pub const HPR_ANGLE: ValueRef = 127;
pub const RUB_STATE: ValueRef = 130;
pub const RUB_CONTACT: ValueRef = 131;
pub const NEWTON_ITERATIONS: ValueRef = 132;

/// The watched nodes, in the order of [`NODE_OUTPUTS`]: the four disks by name, then the rub nodes.
pub const WATCHED: [&str; 6] = ["D1", "D2", "D3", "D4", "rub_lpr", "rub_hpr"];

/// The default LPR speed: 5600 rpm (continuous rub on the default rotor), rad/s.
pub const DEFAULT_LPR_SPEED: f64 = 5600.0 * std::f64::consts::PI / 30.0;

const fn real(start: f64, unit: &'static str, display: Option<&'static str>) -> Kind {
    Kind::Real { start: Some(start), unit: Some(unit), display_unit: display, min: None, max: None }
}

const fn bounded(start: f64, unit: Option<&'static str>, min: f64, max: f64) -> Kind {
    Kind::Real { start: Some(start), unit, display_unit: None, min: Some(min), max: Some(max) }
}

const fn output(unit: &'static str, display: Option<&'static str>) -> Kind {
    Kind::Real { start: None, unit: Some(unit), display_unit: display, min: None, max: None }
}

const fn parameter(
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    kind: Kind,
) -> Variable {
    Variable {
        name,
        value_reference,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind,
    }
}

const fn continuous_output(
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    kind: Kind,
) -> Variable {
    Variable {
        name,
        value_reference,
        description,
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind,
    }
}

/// x, y, θz outputs of one watched node.
const fn node(names: [&'static str; 3], k: u32, descriptions: [&'static str; 3]) -> [Variable; 3] {
    [
        continuous_output(names[0], NODE_OUTPUTS + 3 * k, descriptions[0], output("m", Some("um"))),
        continuous_output(names[1], NODE_OUTPUTS + 3 * k + 1, descriptions[1], output("m", Some("um"))),
        continuous_output(names[2], NODE_OUTPUTS + 3 * k + 2, descriptions[2], output("rad", None)),
    ]
}

const D1: [Variable; 3] = node(
    ["D1_x", "D1_y", "D1_theta_z"],
    0,
    ["LP compressor disk D1 (LPR): x", "D1: y", "D1: twist θz relative to the LPR drive"],
);
const D2: [Variable; 3] = node(
    ["D2_x", "D2_y", "D2_theta_z"],
    1,
    ["HP compressor disk D2 (HPR): x", "D2: y", "D2: twist θz relative to the HPR drive"],
);
const D3: [Variable; 3] = node(
    ["D3_x", "D3_y", "D3_theta_z"],
    2,
    ["HP turbine disk D3 (HPR): x", "D3: y", "D3: twist θz relative to the HPR drive"],
);
const D4: [Variable; 3] = node(
    ["D4_x", "D4_y", "D4_theta_z"],
    3,
    ["LP turbine disk D4 (LPR): x", "D4: y", "D4: twist θz (LPR torsion)"],
);
const RUB_LPR: [Variable; 3] = node(
    ["rub_lpr_x", "rub_lpr_y", "rub_lpr_theta_z"],
    4,
    ["LPR rub node (seal): x", "LPR rub node: y", "LPR rub node: twist θz"],
);
const RUB_HPR: [Variable; 3] = node(
    ["rub_hpr_x", "rub_hpr_y", "rub_hpr_theta_z"],
    5,
    ["HPR rub node (coated bore): x", "HPR rub node: y", "HPR rub node: twist θz"],
);

/// The variable table.
pub static VARIABLES: [Variable; 49] = [
    Variable {
        name: "lpr_speed",
        value_reference: LPR_SPEED,
        description: "LPR speed Ω_L (signed, +z); held over a communication step",
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: real(DEFAULT_LPR_SPEED, "rad/s", Some("rpm")),
    },
    Variable {
        name: "hpr_speed",
        value_reference: HPR_SPEED,
        description: "HPR speed Ω_H (signed; negative counter-rotates); used only when hpr_speed_from_ratio is false",
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: real(-1.2 * DEFAULT_LPR_SPEED, "rad/s", Some("rpm")),
    },
    parameter(
        "rotor_file",
        ROTOR_FILE,
        "Rotor configuration (TOML): a file in the FMU's resources/ or an absolute path",
        Kind::String { start: Some("default.toml") },
    ),
    parameter(
        "speed_ratio",
        SPEED_RATIO,
        "Ω_H / Ω_L when hpr_speed_from_ratio (the rotor file's value unless set)",
        bounded(-1.2, None, -10.0, 10.0),
    ),
    parameter(
        "hpr_speed_from_ratio",
        HPR_SPEED_FROM_RATIO,
        "true: Ω_H = speed_ratio · Ω_L; false: Ω_H is the hpr_speed input",
        Kind::Boolean { start: Some(true) },
    ),
    parameter(
        "friction_coefficient",
        FRICTION,
        "Coulomb friction μ of the rub (the rotor file's unless set)",
        bounded(0.1, None, 0.0, 2.0),
    ),
    parameter(
        "coating_modulus",
        COATING_MODULUS,
        "Elastic modulus of the HPR coating (the rotor file's unless set)",
        bounded(1e10, Some("Pa"), 1e6, 1e13),
    ),
    parameter(
        "clearance",
        CLEARANCE,
        "Radial clearance ΔR of the rub section (the rotor file's unless set)",
        bounded(1.2e-4, Some("m"), 1e-7, 1e-2),
    ),
    parameter(
        "unbalance_D1",
        UNBALANCE,
        "Unbalance m·e of D1 (the rotor file's unless set)",
        bounded(1e-4, Some("kg.m"), 0.0, 1.0),
    ),
    parameter(
        "unbalance_D2",
        UNBALANCE + 1,
        "Unbalance m·e of D2 (the rotor file's unless set)",
        bounded(1.5e-4, Some("kg.m"), 0.0, 1.0),
    ),
    parameter(
        "unbalance_D3",
        UNBALANCE + 2,
        "Unbalance m·e of D3 (the rotor file's unless set)",
        bounded(1.5e-4, Some("kg.m"), 0.0, 1.0),
    ),
    parameter(
        "unbalance_D4",
        UNBALANCE + 3,
        "Unbalance m·e of D4 (the rotor file's unless set)",
        bounded(1e-4, Some("kg.m"), 0.0, 1.0),
    ),
    parameter(
        "shaft_damping",
        SHAFT_DAMPING,
        "Stiffness-proportional Rayleigh damping β of the shafts (the rotor file's unless set)",
        bounded(9e-5, Some("s"), 0.0, 1e-2),
    ),
    parameter(
        "time_step",
        TIME_STEP,
        "Largest internal Newmark step; DoStep takes equal substeps up to it",
        bounded(2e-5, Some("s"), 1e-7, 1e-3),
    ),
    parameter(
        "newmark_gamma",
        NEWMARK_GAMMA,
        "Newmark γ (the rotor file's unless set)",
        bounded(0.5, None, 0.5, 1.0),
    ),
    parameter(
        "newmark_beta",
        NEWMARK_BETA,
        "Newmark β (the rotor file's unless set)",
        bounded(0.25, None, 1e-6, 0.5),
    ),
    parameter(
        "rub_window",
        RUB_WINDOW,
        "Window over which rub_state judges the rub type",
        bounded(0.05, Some("s"), 1e-5, 10.0),
    ),
    parameter(
        "hysteresis_restitution",
        HYSTERESIS_RESTITUTION,
        "Restitution of the Lankarani–Nikravesh contact damping; 0 means purely elastic contact",
        bounded(0.0, None, 0.0, 1.0),
    ),
    parameter(
        "reduced_order_model",
        REDUCED_ORDER_MODEL,
        "true: integrate the Craig–Bampton reduction (disk and rub nodes physical); false: the full model \
         (the rotor file's choice unless set)",
        Kind::Boolean { start: Some(false) },
    ),
    parameter(
        "reduction_cutoff",
        REDUCTION_CUTOFF,
        "Highest fixed-interface mode the reduced-order model keeps (the rotor file's unless set)",
        bounded(2000.0, Some("Hz"), 1.0, 1e9),
    ),
    D1[0],
    D1[1],
    D1[2],
    D2[0],
    D2[1],
    D2[2],
    D3[0],
    D3[1],
    D3[2],
    D4[0],
    D4[1],
    D4[2],
    RUB_LPR[0],
    RUB_LPR[1],
    RUB_LPR[2],
    RUB_HPR[0],
    RUB_HPR[1],
    RUB_HPR[2],
    continuous_output("rub_normal_force", RUB_NORMAL_FORCE, "Rub normal force F_n", output("N", None)),
    continuous_output(
        "rub_friction_force",
        RUB_FRICTION_FORCE,
        "Rub friction force μ F_n (signed along the slip)",
        output("N", None),
    ),
    continuous_output(
        "rub_lpr_torque",
        RUB_LPR_TORQUE,
        "Friction torque on the LPR about +z (negative brakes it)",
        output("N.m", None),
    ),
    continuous_output(
        "rub_hpr_torque",
        RUB_HPR_TORQUE,
        "Friction torque on the HPR about +z (positive brakes a counter-rotating HPR)",
        output("N.m", None),
    ),
    continuous_output(
        "rub_penetration",
        RUB_PENETRATION,
        "Penetration δ = r − ΔR (negative: open clearance)",
        output("m", Some("um")),
    ),
    continuous_output(
        "rub_radial_displacement",
        RUB_RADIAL_DISPLACEMENT,
        "Relative radial displacement r of the rub nodes",
        output("m", Some("um")),
    ),
    continuous_output("lpr_angle", LPR_ANGLE, "LPR rotation angle Θ_L = ∫Ω_L dt", output("rad", None)),
    continuous_output("hpr_angle", HPR_ANGLE, "HPR rotation angle Θ_H = ∫Ω_H dt", output("rad", None)),
    Variable {
        name: "rub_state",
        value_reference: RUB_STATE,
        description: "Rub type over the last rub_window: 0 none, 1 intermittent, 2 continuous",
        causality: Causality::Output,
        variability: Variability::Discrete,
        kind: Kind::Integer { start: None, min: Some(0), max: Some(2) },
    },
    Variable {
        name: "rub_contact",
        value_reference: RUB_CONTACT,
        description: "The rub nodes are in contact now",
        causality: Causality::Output,
        variability: Variability::Discrete,
        kind: Kind::Boolean { start: None },
    },
    Variable {
        name: "newton_iterations",
        value_reference: NEWTON_ITERATIONS,
        description: "Newton iterations of the last internal step (a diagnostic)",
        causality: Causality::Output,
        variability: Variability::Discrete,
        kind: Kind::Integer { start: None, min: None, max: None },
    },
];

pub static UNITS: [Unit; 9] = [
    Unit { name: "rad/s", base: &[("s", -1), ("rad", 1)], display: &[("rpm", 30.0 / std::f64::consts::PI)] },
    Unit { name: "m", base: &[("m", 1)], display: &[("um", 1e6)] },
    Unit { name: "rad", base: &[("rad", 1)], display: &[] },
    Unit { name: "N", base: &[("kg", 1), ("m", 1), ("s", -2)], display: &[] },
    Unit { name: "N.m", base: &[("kg", 1), ("m", 2), ("s", -2)], display: &[] },
    Unit { name: "Pa", base: &[("kg", 1), ("m", -1), ("s", -2)], display: &[] },
    Unit { name: "kg.m", base: &[("kg", 1), ("m", 1)], display: &[] },
    Unit { name: "s", base: &[("s", 1)], display: &[] },
    Unit { name: "Hz", base: &[("s", -1)], display: &[] },
];
