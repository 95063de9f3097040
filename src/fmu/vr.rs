//! The value references of the FMU's variables.
//!
//! The global variables have the same reference on every rotor. The first rub section and the first
//! four disks (front to rear) sit where the default rotor's have always been, so its references do not
//! change with the rotor file's layout; further disks, rub sections, the first section's casing ring
//! and every support's force take references in blocks of their own:
//!
//! | references | what |
//! |---|---|
//! | 0–1 | inputs |
//! | 10–27 | global parameters; the first rub section's (13–15, 25); the first four disks' unbalances (16–19) |
//! | 100–132 | the first four disks' motion (100–111); the first rub section's nodes (LPR 112–114, HPR 115–117), forces (120–125), state (130) and contact (131); the angles (126, 127) and Newton iterations (132) |
//! | 100 000 + k | the unbalance of disk k ≥ 4 |
//! | 200 000 + 3k + c | the motion of disk k ≥ 4 |
//! | 300 000 + 10i + p | the parameters of rub section i ≥ 1 |
//! | 400 000 + 20i + o | the outputs of rub section i ≥ 1, and the casing ring of the first |
//! | 500 000 + 2j + a | the force of support j along x (a = 0) and y (a = 1) |

use crate::config::RotorId;
use crate::fmi::variables::ValueRef;

// Inputs.
pub const LPR_SPEED: ValueRef = 0;
pub const HPR_SPEED: ValueRef = 1;
// Global parameters.
pub const ROTOR_FILE: ValueRef = 10;
pub const SPEED_RATIO: ValueRef = 11;
pub const HPR_SPEED_FROM_RATIO: ValueRef = 12;
pub const SHAFT_DAMPING: ValueRef = 20;
pub const TIME_STEP: ValueRef = 21;
pub const NEWMARK_GAMMA: ValueRef = 22;
pub const NEWMARK_BETA: ValueRef = 23;
pub const RUB_WINDOW: ValueRef = 24;
pub const REDUCED_ORDER_MODEL: ValueRef = 26;
pub const REDUCTION_CUTOFF: ValueRef = 27;
// Global outputs.
pub const LPR_ANGLE: ValueRef = 126;
pub const HPR_ANGLE: ValueRef = 127;
pub const NEWTON_ITERATIONS: ValueRef = 132;

// The first rub section's parameters and outputs.
pub const FRICTION: ValueRef = 13;
pub const COATING_MODULUS: ValueRef = 14;
pub const CLEARANCE: ValueRef = 15;
pub const HYSTERESIS_RESTITUTION: ValueRef = 25;
pub const RUB_NORMAL_FORCE: ValueRef = 120;
pub const RUB_FRICTION_FORCE: ValueRef = 121;
pub const RUB_LPR_TORQUE: ValueRef = 122;
pub const RUB_HPR_TORQUE: ValueRef = 123;
pub const RUB_PENETRATION: ValueRef = 124;
pub const RUB_RADIAL_DISPLACEMENT: ValueRef = 125;
pub const RUB_STATE: ValueRef = 130;
pub const RUB_CONTACT: ValueRef = 131;
/// x, y, θz of the first four disks, then of the first rub section's LPR and HPR node:
/// NODE_OUTPUTS + 3 k + {0, 1, 2}.
pub const NODE_OUTPUTS: ValueRef = 100;
/// The unbalance of disk k < 4: UNBALANCE + k.
pub const UNBALANCE: ValueRef = 16;

/// The disks with references among the globals.
const LEGACY_DISKS: u32 = 4;
const DISK_PARAMETERS: ValueRef = 100_000;
const DISK_OUTPUTS: ValueRef = 200_000;
const RUB_PARAMETERS: ValueRef = 300_000;
const RUB_PARAMETER_STRIDE: u32 = 10;
const RUB_OUTPUTS: ValueRef = 400_000;
const RUB_OUTPUT_STRIDE: u32 = 20;
const SUPPORT_OUTPUTS: ValueRef = 500_000;

/// The most disks and rub sections whose references stay inside their blocks.
pub const MAX_DISKS: usize = ((RUB_PARAMETERS - DISK_OUTPUTS) / 3) as usize;
pub const MAX_RUB_SECTIONS: usize = ((SUPPORT_OUTPUTS - RUB_OUTPUTS) / RUB_OUTPUT_STRIDE) as usize;
pub const MAX_SUPPORTS: usize = ((u32::MAX - SUPPORT_OUTPUTS) / 2) as usize;

/// A rub section's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RubParameter {
    Friction,
    CoatingModulus,
    Clearance,
    HysteresisRestitution,
}

/// What a rub section's node is part of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Rotor(RotorId),
    /// The flexible casing ring of a rotor–stator section.
    Casing,
}

/// A rub section's outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RubOutput {
    NormalForce,
    FrictionForce,
    Torque(RotorId),
    Penetration,
    RadialDisplacement,
    State,
    Contact,
    /// x, y, θz (component 0, 1, 2) of the section's node on `body`.
    Motion(Body, u32),
}

/// The unbalance parameter of disk `k` (front to rear).
pub fn unbalance(k: usize) -> ValueRef {
    let k = k as u32;
    if k < LEGACY_DISKS { UNBALANCE + k } else { DISK_PARAMETERS + k }
}

/// x, y or θz (`component` 0, 1, 2) of disk `k`.
pub fn disk_motion(k: usize, component: u32) -> ValueRef {
    let k = k as u32;
    if k < LEGACY_DISKS { NODE_OUTPUTS + 3 * k + component } else { DISK_OUTPUTS + 3 * k + component }
}

/// A parameter of rub section `i`.
pub fn rub_parameter(i: usize, parameter: RubParameter) -> ValueRef {
    match (i, parameter) {
        (0, RubParameter::Friction) => FRICTION,
        (0, RubParameter::CoatingModulus) => COATING_MODULUS,
        (0, RubParameter::Clearance) => CLEARANCE,
        (0, RubParameter::HysteresisRestitution) => HYSTERESIS_RESTITUTION,
        (i, parameter) => RUB_PARAMETERS + RUB_PARAMETER_STRIDE * i as u32 + parameter as u32,
    }
}

/// An output of rub section `i`.
pub fn rub_output(i: usize, output: RubOutput) -> ValueRef {
    let legacy = match output {
        RubOutput::NormalForce => Some(RUB_NORMAL_FORCE),
        RubOutput::FrictionForce => Some(RUB_FRICTION_FORCE),
        RubOutput::Torque(RotorId::Lpr) => Some(RUB_LPR_TORQUE),
        RubOutput::Torque(RotorId::Hpr) => Some(RUB_HPR_TORQUE),
        RubOutput::Penetration => Some(RUB_PENETRATION),
        RubOutput::RadialDisplacement => Some(RUB_RADIAL_DISPLACEMENT),
        RubOutput::State => Some(RUB_STATE),
        RubOutput::Contact => Some(RUB_CONTACT),
        RubOutput::Motion(Body::Rotor(RotorId::Lpr), c) => Some(NODE_OUTPUTS + 12 + c),
        RubOutput::Motion(Body::Rotor(RotorId::Hpr), c) => Some(NODE_OUTPUTS + 15 + c),
        RubOutput::Motion(Body::Casing, _) => None,
    };
    if i == 0
        && let Some(vr) = legacy
    {
        return vr;
    }
    let offset = match output {
        RubOutput::NormalForce => 0,
        RubOutput::FrictionForce => 1,
        RubOutput::Torque(RotorId::Lpr) => 2,
        RubOutput::Torque(RotorId::Hpr) => 3,
        RubOutput::Penetration => 4,
        RubOutput::RadialDisplacement => 5,
        RubOutput::State => 6,
        RubOutput::Contact => 7,
        RubOutput::Motion(Body::Rotor(RotorId::Lpr), c) => 8 + c,
        RubOutput::Motion(Body::Rotor(RotorId::Hpr), c) => 11 + c,
        RubOutput::Motion(Body::Casing, c) => 14 + c,
    };
    RUB_OUTPUTS + RUB_OUTPUT_STRIDE * i as u32 + offset
}

/// The force of support `j` along x (`axis` 0) or y (1).
pub fn support_force(j: usize, axis: u32) -> ValueRef {
    SUPPORT_OUTPUTS + 2 * j as u32 + axis
}
