//! The FMU's variables: the one table from which `modelDescription.xml` is written, against which
//! every get and set is checked, and which says what each parameter is in the rotor file.
//!
//! A parameter bound to a rotor-file key ([`Binding::Key`]) takes its start value from the default
//! rotor and its range from [`crate::config::limits`]; when the master sets it, the value is applied
//! to the rotor file by the same path as `--set key=value` and validated by the same rules, and it
//! reads back from the configuration in use. So the FMU has no validity rule and no default of its
//! own for them.

use crate::config::{RotorConfig, limits};
use crate::fmi::variables::{Causality, Kind, Unit, ValueRef, Variability, Variable};
use std::sync::LazyLock;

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

/// The largest internal step's default, s.
pub const TIME_STEP_START_S: f64 = 2e-5;

/// The largest internal step's range, s: below 1e-7 s a communication step of the default 1e-4 s
/// would take a thousand substeps; above 1e-3 s a step no longer resolves the contact.
pub const TIME_STEP_MIN_S: f64 = 1e-7;
pub const TIME_STEP_MAX_S: f64 = 1e-3;

/// The rub_window's default and range, s.
pub const RUB_WINDOW_START_S: f64 = 0.05;
pub const RUB_WINDOW_MIN_S: f64 = 1e-5;
pub const RUB_WINDOW_MAX_S: f64 = 10.0;

/// The internal steps a single fmi2DoStep may take: ten million, minutes of work even on the default
/// rotor; a longer communication step is refused, with a message.
pub const MAX_SUBSTEPS: f64 = 1e7;

/// What a parameter stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Binding {
    /// Kept by the FMU itself: inputs, outputs, and the parameters of the FMU alone.
    Own,
    /// A rotor-file key (`rub.friction_coefficient`): applied like `--set key=value` when set, read
    /// back from the configuration in use.
    Key(&'static str),
    /// A Boolean standing for the two values of a rotor-file key.
    Choice { key: &'static str, when_true: &'static str, when_false: &'static str },
}

/// One variable and what it stands for.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    pub variable: Variable,
    pub binding: Binding,
}

/// A Real parameter bound to a rotor-file key: start from the default rotor, range from the limits.
fn key_parameter(
    rotor: &RotorConfig,
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    key: &'static str,
    unit: Option<&'static str>,
) -> Entry {
    let value = rotor.value_at(key).expect("every FMU key is in the default rotor");
    let start = value.as_float().or_else(|| value.as_integer().map(|i| i as f64)).expect("a number");
    let range = limits::range_of(key).expect("every FMU key has a range");
    Entry {
        variable: Variable {
            name,
            value_reference,
            description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            kind: Kind::Real {
                start: Some(start),
                unit,
                display_unit: None,
                min: Some(range.min),
                max: range.max.is_finite().then_some(range.max),
            },
        },
        binding: Binding::Key(key),
    }
}

/// A Boolean parameter standing for a rotor-file key's two values: start from the default rotor.
fn choice_parameter(
    rotor: &RotorConfig,
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    binding: Binding,
) -> Entry {
    let Binding::Choice { key, when_true, .. } = binding else { unreachable!("a choice") };
    let value = rotor.value_at(key).expect("every FMU key is in the default rotor");
    Entry {
        variable: Variable {
            name,
            value_reference,
            description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            kind: Kind::Boolean { start: Some(value.as_str() == Some(when_true)) },
        },
        binding,
    }
}

/// A parameter kept by the FMU.
fn own_parameter(
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    kind: Kind,
) -> Entry {
    Entry {
        variable: Variable {
            name,
            value_reference,
            description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            kind,
        },
        binding: Binding::Own,
    }
}

fn input(name: &'static str, value_reference: ValueRef, description: &'static str, start: f64) -> Entry {
    Entry {
        variable: Variable {
            name,
            value_reference,
            description,
            causality: Causality::Input,
            variability: Variability::Continuous,
            kind: Kind::Real {
                start: Some(start),
                unit: Some("rad/s"),
                display_unit: Some("rpm"),
                min: Some(-limits::MAX_SPEED_RAD_S),
                max: Some(limits::MAX_SPEED_RAD_S),
            },
        },
        binding: Binding::Own,
    }
}

fn output(
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    variability: Variability,
    kind: Kind,
) -> Entry {
    Entry {
        variable: Variable {
            name,
            value_reference,
            description,
            causality: Causality::Output,
            variability,
            kind,
        },
        binding: Binding::Own,
    }
}

fn real_output(
    name: &'static str,
    value_reference: ValueRef,
    description: &'static str,
    unit: &'static str,
) -> Entry {
    let display_unit = (unit == "m").then_some("um");
    let kind = Kind::Real { start: None, unit: Some(unit), display_unit, min: None, max: None };
    output(name, value_reference, description, Variability::Continuous, kind)
}

/// x, y, θz of the watched node `k`.
fn node_outputs(k: u32, names: [&'static str; 3], descriptions: [&'static str; 3]) -> [Entry; 3] {
    let vr = NODE_OUTPUTS + 3 * k;
    [
        real_output(names[0], vr, descriptions[0], "m"),
        real_output(names[1], vr + 1, descriptions[1], "m"),
        real_output(names[2], vr + 2, descriptions[2], "rad"),
    ]
}

fn unbalance(
    rotor: &RotorConfig,
    k: u32,
    name: &'static str,
    key: &'static str,
    description: &'static str,
) -> Entry {
    key_parameter(rotor, name, UNBALANCE + k, description, key, Some("kg.m"))
}

/// Variables in the table.
pub const VARIABLE_COUNT: usize = 49;

/// The table, in the order of the model description. Held in place, not on the heap: a library
/// unloaded by dlclose frees no static, so a static must leave nothing allocated.
pub static ENTRIES: LazyLock<[Entry; VARIABLE_COUNT]> = LazyLock::new(entries);

/// The variables of [`ENTRIES`], as the FMI layer takes them.
pub static VARIABLES: LazyLock<[Variable; VARIABLE_COUNT]> = LazyLock::new(|| ENTRIES.map(|e| e.variable));

fn entries() -> [Entry; VARIABLE_COUNT] {
    let rotor = &RotorConfig::default_rotor();
    let speed_ratio = rotor.speed_ratio();
    let mut entries = vec![
        input(
            "lpr_speed",
            LPR_SPEED,
            "LPR speed Ω_L (signed, +z); held over a communication step",
            DEFAULT_LPR_SPEED,
        ),
        input(
            "hpr_speed",
            HPR_SPEED,
            "HPR speed Ω_H (signed; negative counter-rotates); used only when hpr_speed_from_ratio is false",
            speed_ratio * DEFAULT_LPR_SPEED,
        ),
        own_parameter(
            "rotor_file",
            ROTOR_FILE,
            "Rotor configuration (TOML): a file name in the FMU's resources/ or an absolute path",
            Kind::String { start: Some("default.toml") },
        ),
        key_parameter(
            rotor,
            "speed_ratio",
            SPEED_RATIO,
            "Ω_H / Ω_L when hpr_speed_from_ratio (rotor file: speed_ratio)",
            "speed_ratio",
            None,
        ),
        own_parameter(
            "hpr_speed_from_ratio",
            HPR_SPEED_FROM_RATIO,
            "true: Ω_H = speed_ratio · Ω_L; false: Ω_H is the hpr_speed input",
            Kind::Boolean { start: Some(true) },
        ),
        key_parameter(
            rotor,
            "friction_coefficient",
            FRICTION,
            "Coulomb friction μ of the rub (rotor file: rub.friction_coefficient)",
            "rub.friction_coefficient",
            None,
        ),
        key_parameter(
            rotor,
            "coating_modulus",
            COATING_MODULUS,
            "Elastic modulus of the HPR coating (rotor file: rub.coating_youngs_modulus_pa)",
            "rub.coating_youngs_modulus_pa",
            Some("Pa"),
        ),
        key_parameter(
            rotor,
            "clearance",
            CLEARANCE,
            "Radial clearance ΔR of the rub section; the seal follows it inside the HPR bore unless the \
             rotor file fixes rub.seal_radius_m (rotor file: rub.clearance_m)",
            "rub.clearance_m",
            Some("m"),
        ),
        unbalance(
            rotor,
            0,
            "unbalance_D1",
            "disks[D1].unbalance_kg_m",
            "Unbalance m·e of D1 (rotor file: disks[D1].unbalance_kg_m, the disk named D1 on either rotor)",
        ),
        unbalance(
            rotor,
            1,
            "unbalance_D2",
            "disks[D2].unbalance_kg_m",
            "Unbalance m·e of D2 (rotor file: disks[D2].unbalance_kg_m, the disk named D2 on either rotor)",
        ),
        unbalance(
            rotor,
            2,
            "unbalance_D3",
            "disks[D3].unbalance_kg_m",
            "Unbalance m·e of D3 (rotor file: disks[D3].unbalance_kg_m, the disk named D3 on either rotor)",
        ),
        unbalance(
            rotor,
            3,
            "unbalance_D4",
            "disks[D4].unbalance_kg_m",
            "Unbalance m·e of D4 (rotor file: disks[D4].unbalance_kg_m, the disk named D4 on either rotor)",
        ),
        key_parameter(
            rotor,
            "shaft_damping",
            SHAFT_DAMPING,
            "Stiffness-proportional Rayleigh damping β of the shafts (rotor file: damping.stiffness_proportional_s)",
            "damping.stiffness_proportional_s",
            Some("s"),
        ),
        own_parameter(
            "time_step",
            TIME_STEP,
            "Largest internal Newmark step; fmi2DoStep takes equal substeps up to it (and shorter ones \
             where Newton needs them)",
            Kind::Real {
                start: Some(TIME_STEP_START_S),
                unit: Some("s"),
                display_unit: None,
                min: Some(TIME_STEP_MIN_S),
                max: Some(TIME_STEP_MAX_S),
            },
        ),
        key_parameter(
            rotor,
            "newmark_gamma",
            NEWMARK_GAMMA,
            "Newmark γ (rotor file: integrator.newmark_gamma)",
            "integrator.newmark_gamma",
            None,
        ),
        key_parameter(
            rotor,
            "newmark_beta",
            NEWMARK_BETA,
            "Newmark β (rotor file: integrator.newmark_beta)",
            "integrator.newmark_beta",
            None,
        ),
        own_parameter(
            "rub_window",
            RUB_WINDOW,
            "Window over which rub_state judges the rub type",
            Kind::Real {
                start: Some(RUB_WINDOW_START_S),
                unit: Some("s"),
                display_unit: None,
                min: Some(RUB_WINDOW_MIN_S),
                max: Some(RUB_WINDOW_MAX_S),
            },
        ),
        key_parameter(
            rotor,
            "hysteresis_restitution",
            HYSTERESIS_RESTITUTION,
            "Restitution c_e of the Lankarani–Nikravesh contact damping; 1 is purely elastic contact \
             (rotor file: rub.hysteresis_restitution)",
            "rub.hysteresis_restitution",
            None,
        ),
        choice_parameter(
            rotor,
            "reduced_order_model",
            REDUCED_ORDER_MODEL,
            "true: integrate the Craig–Bampton reduction (disk and rub nodes physical); false: the full model \
             (rotor file: integrator.reduction)",
            Binding::Choice { key: "integrator.reduction", when_true: "craig_bampton", when_false: "full" },
        ),
        key_parameter(
            rotor,
            "reduction_cutoff",
            REDUCTION_CUTOFF,
            "Highest fixed-interface mode the reduced-order model keeps (rotor file: integrator.reduction_cutoff_hz)",
            "integrator.reduction_cutoff_hz",
            Some("Hz"),
        ),
    ];
    entries.extend(node_outputs(
        0,
        ["D1_x", "D1_y", "D1_theta_z"],
        ["LP compressor disk D1 (LPR): x", "D1: y", "D1: twist θz relative to the LPR drive"],
    ));
    entries.extend(node_outputs(
        1,
        ["D2_x", "D2_y", "D2_theta_z"],
        ["HP compressor disk D2 (HPR): x", "D2: y", "D2: twist θz relative to the HPR drive"],
    ));
    entries.extend(node_outputs(
        2,
        ["D3_x", "D3_y", "D3_theta_z"],
        ["HP turbine disk D3 (HPR): x", "D3: y", "D3: twist θz relative to the HPR drive"],
    ));
    entries.extend(node_outputs(
        3,
        ["D4_x", "D4_y", "D4_theta_z"],
        ["LP turbine disk D4 (LPR): x", "D4: y", "D4: twist θz (LPR torsion)"],
    ));
    entries.extend(node_outputs(
        4,
        ["rub_lpr_x", "rub_lpr_y", "rub_lpr_theta_z"],
        ["LPR rub node (seal): x", "LPR rub node: y", "LPR rub node: twist θz"],
    ));
    entries.extend(node_outputs(
        5,
        ["rub_hpr_x", "rub_hpr_y", "rub_hpr_theta_z"],
        ["HPR rub node (coated bore): x", "HPR rub node: y", "HPR rub node: twist θz"],
    ));
    entries.extend([
        real_output("rub_normal_force", RUB_NORMAL_FORCE, "Rub normal force F_n", "N"),
        real_output(
            "rub_friction_force",
            RUB_FRICTION_FORCE,
            "Rub friction force μ F_n (signed along the slip)",
            "N",
        ),
        real_output(
            "rub_lpr_torque",
            RUB_LPR_TORQUE,
            "Friction torque on the LPR about +z (negative brakes it)",
            "N.m",
        ),
        real_output(
            "rub_hpr_torque",
            RUB_HPR_TORQUE,
            "Friction torque on the HPR about +z (positive brakes a counter-rotating HPR)",
            "N.m",
        ),
        real_output(
            "rub_penetration",
            RUB_PENETRATION,
            "Penetration δ = r − ΔR (negative: open clearance)",
            "m",
        ),
        real_output(
            "rub_radial_displacement",
            RUB_RADIAL_DISPLACEMENT,
            "Relative radial displacement r of the rub nodes",
            "m",
        ),
        real_output("lpr_angle", LPR_ANGLE, "LPR rotation angle Θ_L = ∫Ω_L dt", "rad"),
        real_output("hpr_angle", HPR_ANGLE, "HPR rotation angle Θ_H = ∫Ω_H dt", "rad"),
        output(
            "rub_state",
            RUB_STATE,
            "Rub type over the last rub_window: 0 none, 1 intermittent, 2 continuous",
            Variability::Discrete,
            Kind::Integer { start: None, min: Some(0), max: Some(2) },
        ),
        output(
            "rub_contact",
            RUB_CONTACT,
            "The rub nodes are in contact now",
            Variability::Discrete,
            Kind::Boolean { start: None },
        ),
        output(
            "newton_iterations",
            NEWTON_ITERATIONS,
            "Newton iterations of the last internal step (a diagnostic)",
            Variability::Discrete,
            Kind::Integer { start: None, min: None, max: None },
        ),
    ]);
    let count = entries.len();
    entries.try_into().unwrap_or_else(|_| panic!("VARIABLE_COUNT is {VARIABLE_COUNT}, the table has {count}"))
}

/// What the parameter `vr` stands for.
pub fn binding(vr: ValueRef) -> Binding {
    ENTRIES.iter().find(|e| e.variable.value_reference == vr).map_or(Binding::Own, |e| e.binding)
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ReductionMethod;

    #[test]
    fn every_binding_names_a_value_the_rotor_file_takes() {
        let rotor = RotorConfig::default_rotor();
        for entry in ENTRIES.iter() {
            match entry.binding {
                Binding::Key(key) => {
                    let value = rotor.value_at(key).unwrap();
                    rotor.with_values([(key, value)]).unwrap();
                }
                Binding::Choice { key, when_true, when_false } => {
                    let method = |text: &str| {
                        rotor
                            .with_values([(key, toml::Value::String(text.into()))])
                            .unwrap()
                            .integrator
                            .reduction
                    };
                    assert_eq!(key, "integrator.reduction");
                    assert_eq!(method(when_true), ReductionMethod::CraigBampton);
                    assert_eq!(method(when_false), ReductionMethod::Full);
                }
                Binding::Own => {}
            }
        }
    }
}
