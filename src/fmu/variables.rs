//! The FMU's variables: the one table, built from a rotor's layout by [`entries`], from which
//! `modelDescription.xml` is written when the FMU is packaged and which the library builds again at
//! fmi2Instantiate to serve every get and set. Each entry says what its variable stands for
//! ([`Meaning`]).
//!
//! A parameter bound to a rotor-file key ([`Meaning::Key`]) takes its start value from the rotor the
//! table is built from and its range from [`crate::config::limits`]; when the master sets it, the
//! value is applied to the rotor file by the same path as `--set key=value` and validated by the same
//! rules, and it reads back from the configuration in use. So the FMU has no validity rule and no
//! default of its own for them.
//!
//! Names: `<disk>_x`, `_y`, `_theta_z` and `unbalance_<disk>` for each disk; for each rub section
//! `<rub>_normal_force`, `_friction_force`, `_<rotor>_torque` for each rotor it acts on,
//! `_penetration`, `_radial_displacement`, `_state`, `_contact`, and its nodes' `<rub>_<rotor>_x`,
//! `_y`, `_theta_z` (a flexible casing ring's `<rub>_casing_x`, `_y`); its parameters are
//! `friction_coefficient`, `clearance`, `coating_modulus` (Liu's law) and `hysteresis_restitution`,
//! prefixed `<rub>_` when there are several sections; `<support>_force_x`, `_force_y` for each
//! support (a bearing's squeeze-film damper is the support `<bearing>-damper`). Value references:
//! [`super::vr`].

use super::layout::{Layout, RubSection, SupportKind};
use super::vr::{self, Body, RubOutput, RubParameter};
use crate::config::{RotorConfig, RotorId, RubKind, limits};
use crate::fmi::variables::{Causality, Kind, Unit, ValueRef, Variability, Variable};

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

/// Where an output is read, by its index in the table's [`Layout`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// x, y or θz (component 0, 1, 2) of disk `disk`.
    Disk {
        disk: usize,
        component: u32,
    },
    /// An output of rub section `section`.
    Rub {
        section: usize,
        output: RubOutput,
    },
    /// The force support `support` exerts on its first node along x (axis 0) or y (1), N.
    SupportForce {
        support: usize,
        axis: u32,
    },
    Angle(RotorId),
    NewtonIterations,
}

/// What a variable stands for.
#[derive(Debug, Clone, PartialEq)]
pub enum Meaning {
    /// Kept by the FMU itself: the inputs and the parameters of the FMU alone.
    Own,
    /// A rotor-file key (`rub.friction_coefficient`): applied like `--set key=value` when set, read
    /// back from the configuration in use.
    Key(String),
    /// A Boolean standing for the two values of a rotor-file key.
    Choice {
        key: &'static str,
        when_true: &'static str,
        when_false: &'static str,
    },
    Output(Output),
}

/// One variable and what it stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub variable: Variable,
    pub meaning: Meaning,
}

fn variable(name: String, vr: ValueRef, description: String, causality: Causality, kind: Kind) -> Variable {
    let variability = match (&causality, &kind) {
        (Causality::Input, _) | (Causality::Output, Kind::Real { .. }) => Variability::Continuous,
        (Causality::Output, _) => Variability::Discrete,
        (Causality::Parameter, _) => Variability::Fixed,
    };
    Variable { name, value_reference: vr, description, causality, variability, kind }
}

/// A Real parameter bound to a rotor-file key: its start from `rotor`, its range from the limits.
fn key_parameter(
    rotor: &RotorConfig,
    name: String,
    vr: ValueRef,
    description: String,
    key: String,
    unit: Option<&'static str>,
) -> Result<Entry, String> {
    let value = rotor.value_at(&key).map_err(|e| format!("the parameter {name}: {e}"))?;
    let start = value
        .as_float()
        .or_else(|| value.as_integer().map(|i| i as f64))
        .ok_or_else(|| format!("the parameter {name}: {key} is not a number"))?;
    let range = limits::range_of(&key).ok_or_else(|| format!("the parameter {name}: {key} has no range"))?;
    let kind = Kind::Real {
        start: Some(start),
        unit,
        display_unit: None,
        min: Some(range.min),
        max: range.max.is_finite().then_some(range.max),
    };
    let description = format!("{description} (rotor file: {key})");
    Ok(Entry {
        variable: variable(name, vr, description, Causality::Parameter, kind),
        meaning: Meaning::Key(key),
    })
}

fn own(name: &str, vr: ValueRef, description: &str, causality: Causality, kind: Kind) -> Entry {
    Entry { variable: variable(name.into(), vr, description.into(), causality, kind), meaning: Meaning::Own }
}

fn real_range(start: f64, unit: &'static str, min: f64, max: f64) -> Kind {
    Kind::Real { start: Some(start), unit: Some(unit), display_unit: None, min: Some(min), max: Some(max) }
}

fn speed_input(name: &str, vr: ValueRef, description: &str, start: f64) -> Entry {
    let kind = Kind::Real {
        start: Some(start),
        unit: Some("rad/s"),
        display_unit: Some("rpm"),
        min: Some(-limits::MAX_SPEED_RAD_S),
        max: Some(limits::MAX_SPEED_RAD_S),
    };
    own(name, vr, description, Causality::Input, kind)
}

fn output(name: String, vr: ValueRef, description: String, kind: Kind, output: Output) -> Entry {
    Entry {
        variable: variable(name, vr, description, Causality::Output, kind),
        meaning: Meaning::Output(output),
    }
}

fn real_output(name: String, vr: ValueRef, description: String, unit: &'static str, what: Output) -> Entry {
    let display_unit = (unit == "m").then_some("um");
    output(
        name,
        vr,
        description,
        Kind::Real { start: None, unit: Some(unit), display_unit, min: None, max: None },
        what,
    )
}

const COMPONENTS: [(&str, &str, &str); 3] =
    [("x", "x", "m"), ("y", "y", "m"), ("theta_z", "twist θz", "rad")];

/// The inputs and the global parameters, those of the HPR only with one.
fn globals(rotor: &RotorConfig, layout: &Layout, rotor_file: &str) -> Result<Vec<Entry>, String> {
    let has_hpr = layout.rotors.contains(&RotorId::Hpr);
    let mut entries = vec![speed_input(
        "lpr_speed",
        vr::LPR_SPEED,
        "LPR speed Ω_L (signed, +z); held over a communication step, or ramped with its derivative",
        DEFAULT_LPR_SPEED,
    )];
    if has_hpr {
        entries.push(speed_input(
            "hpr_speed",
            vr::HPR_SPEED,
            "HPR speed Ω_H (signed; negative counter-rotates); used only when hpr_speed_from_ratio is false",
            rotor.speed_ratio() * DEFAULT_LPR_SPEED,
        ));
    }
    entries.push(own(
        "rotor_file",
        vr::ROTOR_FILE,
        "Rotor configuration (TOML): a file name in the FMU's resources/ or an absolute path; its disks, rub \
         sections and supports must be those of this FMU's variables",
        Causality::Parameter,
        Kind::String { start: Some(rotor_file.to_string()) },
    ));
    if has_hpr {
        entries.push(key_parameter(
            rotor,
            "speed_ratio".into(),
            vr::SPEED_RATIO,
            "Ω_H / Ω_L when hpr_speed_from_ratio".into(),
            "speed_ratio".into(),
            None,
        )?);
        entries.push(own(
            "hpr_speed_from_ratio",
            vr::HPR_SPEED_FROM_RATIO,
            "true: Ω_H = speed_ratio · Ω_L; false: Ω_H is the hpr_speed input",
            Causality::Parameter,
            Kind::Boolean { start: Some(true) },
        ));
    }
    Ok(entries)
}

/// The parameters of rub section `i` (unprefixed when it is the only one, as the default rotor's).
fn rub_parameters(rotor: &RotorConfig, layout: &Layout, i: usize) -> Result<Vec<Entry>, String> {
    let section = &layout.rubs[i];
    let single = layout.rubs.len() == 1;
    let name = |base: &str| if single { base.to_string() } else { format!("{}_{base}", section.name) };
    let key =
        |field: &str| if single { format!("rub.{field}") } else { format!("rub[{}].{field}", section.name) };
    let which = if single { "the rub section".to_string() } else { format!("rub section {}", section.name) };
    let follows = match section.kind {
        RubKind::RotorRotor => format!(
            "; the seal follows it inside the HPR bore unless the rotor file fixes {}",
            key("seal_radius_m")
        ),
        RubKind::RotorStator => "; the casing ring's radius follows it".to_string(),
    };
    let mut entries = vec![key_parameter(
        rotor,
        name("friction_coefficient"),
        vr::rub_parameter(i, RubParameter::Friction),
        format!("Coulomb friction μ of {which}"),
        key("friction_coefficient"),
        None,
    )?];
    if section.liu {
        let surface = match section.kind {
            RubKind::RotorRotor => "the HPR coating",
            RubKind::RotorStator => "the casing coating",
        };
        entries.push(key_parameter(
            rotor,
            name("coating_modulus"),
            vr::rub_parameter(i, RubParameter::CoatingModulus),
            format!("Elastic modulus of {surface} of {which}"),
            key("coating_youngs_modulus_pa"),
            Some("Pa"),
        )?);
    }
    entries.push(key_parameter(
        rotor,
        name("clearance"),
        vr::rub_parameter(i, RubParameter::Clearance),
        format!("Radial clearance ΔR of {which}{follows}"),
        key("clearance_m"),
        Some("m"),
    )?);
    entries.push(key_parameter(
        rotor,
        name("hysteresis_restitution"),
        vr::rub_parameter(i, RubParameter::HysteresisRestitution),
        format!("Restitution c_e of the Lankarani–Nikravesh contact damping of {which}; 1 is purely elastic contact"),
        key("hysteresis_restitution"),
        None,
    )?);
    Ok(entries)
}

/// The parameters of the model and the integrator.
fn model_parameters(rotor: &RotorConfig, layout: &Layout) -> Result<Vec<Entry>, String> {
    let mut entries = vec![
        key_parameter(
            rotor,
            "shaft_damping".into(),
            vr::SHAFT_DAMPING,
            "Stiffness-proportional Rayleigh damping β of the shafts".into(),
            "damping.stiffness_proportional_s".into(),
            Some("s"),
        )?,
        own(
            "time_step",
            vr::TIME_STEP,
            "Largest internal Newmark step; fmi2DoStep takes equal substeps up to it (and shorter ones where \
             Newton needs them)",
            Causality::Parameter,
            real_range(TIME_STEP_START_S, "s", TIME_STEP_MIN_S, TIME_STEP_MAX_S),
        ),
        key_parameter(
            rotor,
            "newmark_gamma".into(),
            vr::NEWMARK_GAMMA,
            "Newmark γ".into(),
            "integrator.newmark_gamma".into(),
            None,
        )?,
        key_parameter(
            rotor,
            "newmark_beta".into(),
            vr::NEWMARK_BETA,
            "Newmark β".into(),
            "integrator.newmark_beta".into(),
            None,
        )?,
    ];
    if !layout.rubs.is_empty() {
        entries.push(own(
            "rub_window",
            vr::RUB_WINDOW,
            "Window over which each rub section's state judges the rub type",
            Causality::Parameter,
            real_range(RUB_WINDOW_START_S, "s", RUB_WINDOW_MIN_S, RUB_WINDOW_MAX_S),
        ));
    }
    let (key, when_true, when_false) = ("integrator.reduction", "craig_bampton", "full");
    let value = rotor.value_at(key).map_err(|e| e.to_string())?;
    entries.push(Entry {
        variable: variable(
            "reduced_order_model".into(),
            vr::REDUCED_ORDER_MODEL,
            format!(
                "true: integrate the Craig–Bampton reduction (disk and rub nodes physical); false: the full model \
                 (rotor file: {key})"
            ),
            Causality::Parameter,
            Kind::Boolean { start: Some(value.as_str() == Some(when_true)) },
        ),
        meaning: Meaning::Choice { key, when_true, when_false },
    });
    entries.push(key_parameter(
        rotor,
        "reduction_cutoff".into(),
        vr::REDUCTION_CUTOFF,
        "Highest fixed-interface mode the reduced-order model keeps".into(),
        "integrator.reduction_cutoff_hz".into(),
        Some("Hz"),
    )?);
    Ok(entries)
}

/// x, y, θz of rub section `i`'s node on each body it has.
fn rub_motion(layout: &Layout, i: usize) -> Vec<Entry> {
    let section = &layout.rubs[i];
    let mut bodies: Vec<(Body, String, &str)> =
        section.rotors.iter().map(|&r| (Body::Rotor(r), r.key().to_string(), r.name())).collect();
    if section.casing {
        bodies.push((Body::Casing, "casing".into(), "casing ring"));
    }
    let mut entries = Vec::new();
    for (body, key, label) in bodies {
        // A casing ring moves in x and y only.
        let components = if body == Body::Casing { &COMPONENTS[..2] } else { &COMPONENTS[..] };
        for (c, (suffix, what, unit)) in components.iter().enumerate() {
            let output = RubOutput::Motion(body, c as u32);
            entries.push(real_output(
                format!("{}_{key}_{suffix}", section.name),
                vr::rub_output(i, output),
                format!("Rub section {}, its {label} node: {what}", section.name),
                unit,
                Output::Rub { section: i, output },
            ));
        }
    }
    entries
}

/// The forces, torques and gap of rub section `i`.
fn rub_forces(section: &RubSection, i: usize) -> Vec<Entry> {
    let name = &section.name;
    let mut quantities = vec![
        (
            RubOutput::NormalForce,
            "normal_force".to_string(),
            format!("Normal force F_n of rub section {name}"),
            "N",
        ),
        (
            RubOutput::FrictionForce,
            "friction_force".into(),
            format!("Friction force μ F_n of rub section {name} (signed along the slip)"),
            "N",
        ),
    ];
    for &rotor in &section.rotors {
        quantities.push((
            RubOutput::Torque(rotor),
            format!("{}_torque", rotor.key()),
            format!(
                "Friction torque of rub section {name} on the {} about +z (of the sign opposite to the slip)",
                rotor.name()
            ),
            "N.m",
        ));
    }
    quantities.push((
        RubOutput::Penetration,
        "penetration".into(),
        format!("Penetration δ = r − ΔR of rub section {name} (negative: open clearance)"),
        "m",
    ));
    quantities.push((
        RubOutput::RadialDisplacement,
        "radial_displacement".into(),
        format!("Relative radial displacement r of the nodes of rub section {name}"),
        "m",
    ));
    quantities
        .into_iter()
        .map(|(output, suffix, description, unit)| {
            let what = Output::Rub { section: i, output };
            real_output(format!("{name}_{suffix}"), vr::rub_output(i, output), description, unit, what)
        })
        .collect()
}

/// The state and the contact flag of rub section `i`.
fn rub_status(section: &RubSection, i: usize) -> [Entry; 2] {
    [
        output(
            format!("{}_state", section.name),
            vr::rub_output(i, RubOutput::State),
            format!(
                "Rub type of rub section {} over the last rub_window: 0 none, 1 intermittent, 2 continuous",
                section.name
            ),
            Kind::Integer { start: None, min: Some(0), max: Some(2) },
            Output::Rub { section: i, output: RubOutput::State },
        ),
        output(
            format!("{}_contact", section.name),
            vr::rub_output(i, RubOutput::Contact),
            format!("The nodes of rub section {} are in contact now", section.name),
            Kind::Boolean { start: None },
            Output::Rub { section: i, output: RubOutput::Contact },
        ),
    ]
}

/// The variable table of `rotor`, whose layout is `layout`, shipped as `rotor_file` (the start value
/// of the rotor_file parameter), in the order of the model description.
pub fn entries(rotor: &RotorConfig, layout: &Layout, rotor_file: &str) -> Result<Vec<Entry>, String> {
    if layout.disks.len() > vr::MAX_DISKS
        || layout.rubs.len() > vr::MAX_RUB_SECTIONS
        || layout.supports.len() > vr::MAX_SUPPORTS
    {
        return Err(format!(
            "the FMU takes at most {} disks, {} rub sections and {} supports",
            vr::MAX_DISKS,
            vr::MAX_RUB_SECTIONS,
            vr::MAX_SUPPORTS
        ));
    }
    let mut entries = globals(rotor, layout, rotor_file)?;
    for i in 0..layout.rubs.len() {
        entries.extend(rub_parameters(rotor, layout, i)?);
    }
    for (k, disk) in layout.disks.iter().enumerate() {
        entries.push(key_parameter(
            rotor,
            format!("unbalance_{}", disk.name),
            vr::unbalance(k),
            format!("Unbalance m·e of disk {}, on whichever rotor carries it", disk.name),
            format!("disks[{}].unbalance_kg_m", disk.name),
            Some("kg.m"),
        )?);
    }
    entries.extend(model_parameters(rotor, layout)?);
    for (k, disk) in layout.disks.iter().enumerate() {
        for (c, (suffix, what, unit)) in COMPONENTS.iter().enumerate() {
            let relative = if c == 2 { " relative to its rotor's drive" } else { "" };
            entries.push(real_output(
                format!("{}_{suffix}", disk.name),
                vr::disk_motion(k, c as u32),
                format!("Disk {} ({} in the packaged rotor): {what}{relative}", disk.name, disk.rotor.name()),
                unit,
                Output::Disk { disk: k, component: c as u32 },
            ));
        }
    }
    for i in 0..layout.rubs.len() {
        entries.extend(rub_motion(layout, i));
    }
    for (i, section) in layout.rubs.iter().enumerate() {
        entries.extend(rub_forces(section, i));
    }
    for (j, support) in layout.supports.iter().enumerate() {
        let name = &support.name;
        for (axis, along) in ["x", "y"].into_iter().enumerate() {
            let description = match support.kind {
                SupportKind::Linear => {
                    format!("Force of support {name} on its first node (the shaft's), along {along}")
                }
                SupportKind::Damper => format!(
                    "Film force of squeeze-film damper {name} on its journal, along {along} (in parallel with its \
                     bearing's own force)"
                ),
            };
            entries.push(real_output(
                format!("{name}_force_{along}"),
                vr::support_force(j, axis as u32),
                description,
                "N",
                Output::SupportForce { support: j, axis: axis as u32 },
            ));
        }
    }
    for &rotor in &layout.rotors {
        let (vr, symbol) = match rotor {
            RotorId::Lpr => (vr::LPR_ANGLE, "Θ_L = ∫Ω_L dt"),
            RotorId::Hpr => (vr::HPR_ANGLE, "Θ_H = ∫Ω_H dt"),
        };
        entries.push(real_output(
            format!("{}_angle", rotor.key()),
            vr,
            format!("{} rotation angle {symbol}", rotor.name()),
            "rad",
            Output::Angle(rotor),
        ));
    }
    for (i, section) in layout.rubs.iter().enumerate() {
        entries.extend(rub_status(section, i));
    }
    entries.push(output(
        "newton_iterations".into(),
        vr::NEWTON_ITERATIONS,
        "Newton iterations of the last internal step (a diagnostic)".into(),
        Kind::Integer { start: None, min: None, max: None },
        Output::NewtonIterations,
    ));
    Ok(entries)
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
