//! Validation of a parsed rotor configuration: every value and every position, all problems at once.

use super::limits;
use super::mesh::NODE_TOLERANCE_M;
use super::{
    Coefficient, Coefficients, DriveKind, FieldError, NormalLaw, RotorConfig, RotorId, RubKind, ShaftConfig,
};
use std::collections::BTreeMap;

/// The largest mesh of one rotor: far finer than any rotor needs, and small enough that building it
/// (validation walks the whole mesh) and integrating it (the integrator keeps several band copies
/// of the matrices, each some hundred bytes an element) stay within a machine's memory.
pub const MAX_ELEMENTS_PER_ROTOR: usize = 200_000;
const MESH_LIMIT_REASON: &str =
    "a rotor's mesh is limited to 200000 elements, since a time response's memory grows with it";

/// Collects field errors with their dotted paths.
struct Checker {
    errors: Vec<FieldError>,
}

impl Checker {
    fn fail(&mut self, field: impl Into<String>, reason: impl Into<String>) {
        self.errors.push(FieldError { field: field.into(), reason: reason.into() });
    }

    /// True when finite; records an error otherwise.
    fn finite(&mut self, field: &str, value: f64) -> bool {
        if value.is_finite() {
            true
        } else {
            self.fail(field, format!("must be a finite number, got {value}"));
            false
        }
    }

    /// Within the accepted range of its key ([`limits::range_of`]); infinite only where the range
    /// reaches infinity (a reduction cutoff of inf keeps every mode).
    fn bounded(&mut self, field: &str, value: f64) {
        let Some(range) = limits::range_of(field) else {
            // A key this code bounds must have a range: a missing one fails every validation.
            return self.fail(field, "no accepted range is declared for this key (a bug in rubsim)");
        };
        if range.contains(value) {
            return;
        }
        // A non-finite value against a finite range is told so (the finite check records it).
        if range.min.is_finite() && range.max.is_finite() && !self.finite(field, value) {
            return;
        }
        self.fail(field, format!("must lie in {range}, got {value}"));
    }

    /// Poisson's ratio of an isotropic material lies in (−1, 0.5).
    fn poisson(&mut self, field: &str, value: f64) {
        if self.finite(field, value) && !(value > -1.0 && value < 0.5) {
            self.fail(field, format!("must lie in (-1, 0.5) for an isotropic material, got {value}"));
        }
    }

    /// Resolves a position; records an error (at `field`) when it is not a node of `shaft`.
    fn locate(
        &mut self,
        field: &str,
        shaft: &ShaftConfig,
        node: Option<usize>,
        z_m: Option<f64>,
    ) -> Option<usize> {
        match shaft.locate(node, z_m) {
            Ok(index) => Some(index),
            Err(reason) => {
                self.fail(field, reason);
                None
            }
        }
    }
}

pub(super) fn check(config: &RotorConfig) -> Vec<FieldError> {
    let mut c = Checker { errors: Vec::new() };

    match (config.speed_ratio, &config.hpr) {
        (Some(ratio), Some(_)) => c.bounded("speed_ratio", ratio),
        (None, Some(_)) => {
            c.fail("speed_ratio", "required with an [hpr]: Ω_H / Ω_L, negative for counter-rotation")
        }
        (Some(_), None) => c.fail("speed_ratio", "only with an [hpr]: a single rotor has no speed ratio"),
        (None, None) => {}
    }

    if config.materials.is_empty() {
        c.fail("materials", "at least one material is required");
    }
    for (name, material) in &config.materials {
        let path = format!("materials.{name}");
        c.bounded(&format!("{path}.youngs_modulus_pa"), material.youngs_modulus_pa);
        c.bounded(&format!("{path}.density_kg_m3"), material.density_kg_m3);
        c.poisson(&format!("{path}.poisson_ratio"), material.poisson_ratio);
    }

    c.bounded("damping.mass_proportional_1_s", config.damping.mass_proportional_1_s);
    c.bounded("damping.stiffness_proportional_s", config.damping.stiffness_proportional_s);
    for (i, band) in config.damping.modal.iter().enumerate() {
        let field = |key: &str| format!("damping.modal[{i}].{key}");
        c.bounded(&field("up_to_hz"), band.up_to_hz);
        c.bounded(&field("damping_ratio"), band.damping_ratio);
        if let Some(before) = i.checked_sub(1).map(|b| &config.damping.modal[b])
            && band.up_to_hz <= before.up_to_hz
        {
            c.fail(
                field("up_to_hz"),
                format!(
                    "must lie above the band before ({} Hz): the bands are listed in ascending frequency",
                    before.up_to_hz
                ),
            );
        }
    }

    let mut meshes_valid = true;
    for rotor in config.rotors() {
        meshes_valid &= check_shaft(&mut c, config, rotor);
    }

    if meshes_valid {
        check_unique_sites(&mut c, config);
    }
    check_inter_shaft_bearings(&mut c, config, meshes_valid);
    for index in 0..config.rub.len() {
        check_rub(&mut c, config, index, meshes_valid);
    }
    check_unique_names(&mut c, config);
    check_integrator(&mut c, config);
    c.errors
}

/// What is legal but likely a mistake: one line each, naming the field.
pub(super) fn warnings(config: &RotorConfig) -> Vec<FieldError> {
    let mut warnings = Vec::new();
    for rotor in config.rotors() {
        let linked = rotor == RotorId::Hpr && !config.inter_shaft_bearings.is_empty();
        if config.shaft(rotor).is_some_and(|shaft| shaft.bearings.is_empty()) && !linked {
            warnings.push(FieldError {
                field: format!("{}.bearings", rotor.key()),
                reason: format!(
                    "none: the {rotor} is free-free laterally; its rigid-body motions (0 Hz) are left out of \
                     the modes, and its unbalance response has no support to bear on"
                ),
            });
        }
    }
    warnings
}

/// Disk names are unique over both rotors (they name CSV columns and FMU outputs), and no node
/// carries two disks or two bearings (combine them into one).
fn check_unique_sites(c: &mut Checker, config: &RotorConfig) {
    let mut names: BTreeMap<String, String> = BTreeMap::new();
    for rotor in config.rotors() {
        let key = rotor.key();
        let shaft = config.shaft(rotor).expect("present");
        let mut disk_nodes: BTreeMap<usize, usize> = BTreeMap::new();
        for (i, disk) in shaft.disks.iter().enumerate() {
            let path = format!("{key}.disks[{i}]");
            let name = config.disk_name(rotor, i);
            if let Some(other) = names.insert(name.clone(), path.clone()) {
                c.fail(
                    format!("{path}.name"),
                    format!("\"{name}\" is also the name of {other}: disk names must be unique"),
                );
            }
            if let Ok(node) = shaft.locate(disk.node, disk.z_m)
                && let Some(other) = disk_nodes.insert(node, i)
            {
                c.fail(
                    path,
                    format!(
                        "node {} already carries {key}.disks[{other}]: combine them into one disk",
                        node + 1
                    ),
                );
            }
        }
        let mut bearing_nodes: BTreeMap<usize, usize> = BTreeMap::new();
        for (i, bearing) in shaft.bearings.iter().enumerate() {
            if let Ok(node) = shaft.locate(bearing.node, bearing.z_m)
                && let Some(other) = bearing_nodes.insert(node, i)
            {
                c.fail(
                    format!("{key}.bearings[{i}]"),
                    format!(
                        "node {} already carries {key}.bearings[{other}]: combine them into one bearing (the \
                         stiffnesses and dampings add)",
                        node + 1
                    ),
                );
            }
        }
    }
}

/// Checks one rotor; returns whether its mesh is sound enough to locate positions on it.
fn check_shaft(c: &mut Checker, config: &RotorConfig, rotor: RotorId) -> bool {
    let key = rotor.key();
    let shaft = config.shaft(rotor).expect("present");
    let before = c.errors.len();

    c.bounded(&format!("{key}.start_z_m"), shaft.start_z_m);
    if shaft.sections.is_empty() {
        c.fail(format!("{key}.sections"), "at least one shaft section is required");
    }
    for (i, section) in shaft.sections.iter().enumerate() {
        let path = format!("{key}.sections[{i}]");
        c.bounded(&format!("{path}.length_m"), section.length_m);
        c.bounded(&format!("{path}.outer_diameter_m"), section.outer_diameter_m);
        c.bounded(&format!("{path}.inner_diameter_m"), section.inner_diameter_m);
        if section.inner_diameter_m >= section.outer_diameter_m {
            c.fail(
                format!("{path}.inner_diameter_m"),
                format!(
                    "must be smaller than outer_diameter_m ({} m), got {} m",
                    section.outer_diameter_m, section.inner_diameter_m
                ),
            );
        }
        if section.elements == 0 {
            c.fail(format!("{path}.elements"), "must be at least 1");
        }
        if section.elements > MAX_ELEMENTS_PER_ROTOR {
            c.fail(
                format!("{path}.elements"),
                format!(
                    "must be at most {MAX_ELEMENTS_PER_ROTOR} ({MESH_LIMIT_REASON}), got {}",
                    section.elements
                ),
            );
        }
        if !config.materials.contains_key(&section.material) {
            let known: Vec<&str> = config.materials.keys().map(String::as_str).collect();
            c.fail(
                format!("{path}.material"),
                format!("unknown material \"{}\"; defined: {}", section.material, known.join(", ")),
            );
        }
    }
    let total: usize = shaft.sections.iter().map(|s| s.elements).fold(0, usize::saturating_add);
    if total > MAX_ELEMENTS_PER_ROTOR && shaft.sections.iter().all(|s| s.elements <= MAX_ELEMENTS_PER_ROTOR) {
        c.fail(
            format!("{key}.sections"),
            format!("the rotor has {total} elements in all, more than {MAX_ELEMENTS_PER_ROTOR} ({MESH_LIMIT_REASON})"),
        );
    }
    if c.errors.len() > before {
        return false; // positions cannot be checked on a broken mesh
    }

    for (i, disk) in shaft.disks.iter().enumerate() {
        let path = format!("{key}.disks[{i}]");
        c.locate(&path, shaft, disk.node, disk.z_m);
        c.bounded(&format!("{path}.mass_kg"), disk.mass_kg);
        c.bounded(&format!("{path}.polar_inertia_kg_m2"), disk.polar_inertia_kg_m2);
        c.bounded(&format!("{path}.diametral_inertia_kg_m2"), disk.diametral_inertia_kg_m2);
        c.bounded(&format!("{path}.unbalance_kg_m"), disk.unbalance_kg_m);
        c.finite(&format!("{path}.unbalance_phase_deg"), disk.unbalance_phase_deg);
    }
    for (i, bearing) in shaft.bearings.iter().enumerate() {
        let path = format!("{key}.bearings[{i}]");
        c.locate(&path, shaft, bearing.node, bearing.z_m);
        check_coefficients(c, &path, &bearing.coefficients, true);
        if let Some(pedestal) = &bearing.pedestal {
            let path = format!("{path}.pedestal");
            c.bounded(&format!("{path}.mass_kg"), pedestal.mass_kg);
            if pedestal.mass_kg.is_finite() && pedestal.mass_kg <= 0.0 {
                c.fail(
                    format!("{path}.mass_kg"),
                    "must be positive: a massless pedestal is a bearing in series",
                );
            }
            check_coefficients(c, &path, &pedestal.coefficients, false);
        }
        if let Some(damper) = &bearing.squeeze_film_damper {
            let path = format!("{path}.squeeze_film_damper");
            for (key, value) in [
                ("radius_m", damper.radius_m),
                ("land_length_m", damper.land_length_m),
                ("clearance_m", damper.clearance_m),
                ("viscosity_pa_s", damper.viscosity_pa_s),
                ("modal_eccentricity_ratio", damper.modal_eccentricity_ratio),
            ] {
                c.bounded(&format!("{path}.{key}"), value);
            }
            if damper.land_length_m > damper.radius_m {
                c.fail(
                    format!("{path}.land_length_m"),
                    "must be at most the radius (L/D ≤ 0.5): the short-land film model holds there only",
                );
            }
        }
    }

    let drive = &shaft.drive;
    let path = format!("{key}.drive");
    c.locate(&path, shaft, drive.node, drive.z_m);
    match drive.kind {
        DriveKind::Spring => {
            match drive.stiffness_n_m_rad {
                Some(k) => c.bounded(&format!("{path}.stiffness_n_m_rad"), k),
                None => c.fail(format!("{path}.stiffness_n_m_rad"), "required when kind = \"spring\""),
            }
            if let Some(d) = drive.damping_n_m_s_rad {
                c.bounded(&format!("{path}.damping_n_m_s_rad"), d);
            }
        }
        DriveKind::Fixed | DriveKind::Free => {
            for (field, value) in [
                ("stiffness_n_m_rad", drive.stiffness_n_m_rad),
                ("damping_n_m_s_rad", drive.damping_n_m_s_rad),
            ] {
                if value.is_some() {
                    c.fail(format!("{path}.{field}"), "only allowed with kind = \"spring\"");
                }
            }
        }
    }
    true
}

/// The eight coefficients of a support at `path`; `tables` says whether they may be tabulated
/// against `speeds_rpm`.
fn check_coefficients(c: &mut Checker, path: &str, coefficients: &Coefficients, tables: bool) {
    let speeds = coefficients.speeds_rpm.as_deref();
    match speeds {
        Some(_) if !tables => {
            c.fail(format!("{path}.speeds_rpm"), "only a bearing's own coefficients may depend on speed")
        }
        Some([]) => c.fail(format!("{path}.speeds_rpm"), "must list at least one speed"),
        Some(speeds) => {
            for (i, &speed) in speeds.iter().enumerate() {
                c.bounded(&format!("{path}.speeds_rpm[{i}]"), speed);
            }
            if speeds.windows(2).any(|pair| pair[0] >= pair[1] || pair[1].is_nan()) {
                c.fail(format!("{path}.speeds_rpm"), "must be strictly ascending");
            }
        }
        None => {}
    }
    for (key, coefficient) in coefficients.named() {
        let field = format!("{path}.{key}");
        if let Coefficient::Table(values) = coefficient {
            match speeds {
                None if tables => {
                    c.fail(&field, "a list of values needs `speeds_rpm`, the speeds they are given at")
                }
                None => c.fail(&field, "must be a number here (no speed dependence)"),
                Some(speeds) if speeds.len() != values.len() => c.fail(
                    &field,
                    format!("has {} values for the {} speeds of speeds_rpm", values.len(), speeds.len()),
                ),
                Some(_) => {}
            }
        }
        for (i, &value) in coefficient.values().iter().enumerate() {
            let entry = match coefficient {
                Coefficient::Constant(_) => field.clone(),
                Coefficient::Table(_) => format!("{field}[{i}]"),
            };
            c.bounded(&entry, value);
        }
    }
}

fn check_inter_shaft_bearings(c: &mut Checker, config: &RotorConfig, meshes_valid: bool) {
    for (i, bearing) in config.inter_shaft_bearings.iter().enumerate() {
        let path = format!("inter_shaft_bearings[{i}]");
        check_coefficients(c, &path, &bearing.coefficients, false);
        c.bounded(&format!("{path}.radial_clearance_m"), bearing.radial_clearance_m);
        let Some(hpr) = &config.hpr else {
            c.fail(&path, "an inter-shaft bearing needs both rotors: there is no [hpr]");
            continue;
        };
        if meshes_valid {
            c.locate(&format!("{path}.lpr_z_m"), &config.lpr, bearing.lpr_node, bearing.lpr_z_m);
            c.locate(&format!("{path}.hpr_z_m"), hpr, bearing.hpr_node, bearing.hpr_z_m);
        }
    }
}

/// A name given to a disk, bearing or rub section: it becomes part of CSV columns, file names, FMU
/// variables and dotted keys (`disks[<name>]`), so letters, digits, `_` and `-` only.
fn check_name(c: &mut Checker, path: String, name: &str) {
    if !name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-') {
        c.fail(
            format!("{path}.name"),
            format!("\"{name}\" may hold letters, digits, '_' and '-' only (it names outputs and files)"),
        );
    }
}

/// Names are of the allowed characters, and bearings (to ground, and inter-shaft) and rub sections
/// have unique ones: they name outputs.
fn check_unique_names(c: &mut Checker, config: &RotorConfig) {
    for rotor in config.rotors() {
        let shaft = config.shaft(rotor).expect("present");
        for (i, disk) in shaft.disks.iter().enumerate() {
            check_name(c, format!("{}.disks[{i}]", rotor.key()), &disk.name);
        }
        for (i, bearing) in shaft.bearings.iter().enumerate() {
            check_name(c, format!("{}.bearings[{i}]", rotor.key()), &bearing.name);
        }
    }
    for (i, bearing) in config.inter_shaft_bearings.iter().enumerate() {
        check_name(c, format!("inter_shaft_bearings[{i}]"), &bearing.name);
    }
    for (i, rub) in config.rub.iter().enumerate() {
        check_name(c, format!("rub[{i}]"), &rub.name);
    }
    let mut bearings = Vec::new();
    for rotor in config.rotors() {
        for i in 0..config.shaft(rotor).map_or(0, |s| s.bearings.len()) {
            bearings.push((config.bearing_name(rotor, i), format!("{}.bearings[{i}]", rotor.key())));
        }
    }
    for i in 0..config.inter_shaft_bearings.len() {
        bearings.push((config.inter_shaft_bearing_name(i), format!("inter_shaft_bearings[{i}]")));
    }
    check_unique(c, "bearing names", bearings);
    let rubs = (0..config.rub.len()).map(|i| (config.rub_name(i), format!("rub[{i}]"))).collect();
    check_unique(c, "rub section names", rubs);
}

/// Each (name, path) of `named` has a name no earlier one has; `what` says which names in the message.
fn check_unique(c: &mut Checker, what: &str, named: Vec<(String, String)>) {
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    for (name, path) in named {
        if let Some(other) = seen.insert(name.clone(), path.clone()) {
            c.fail(
                format!("{path}.name"),
                format!("\"{name}\" is also the name of {other}: {what} must be unique"),
            );
        }
    }
}

/// The keys of rub section `index` that belong to the other kind, or to another normal law.
fn check_rub_keys(c: &mut Checker, config: &RotorConfig, index: usize) {
    let rub = &config.rub[index];
    let path = format!("rub[{index}]");
    let only = |c: &mut Checker, present: bool, key: &str, when: &str| {
        if present {
            c.fail(format!("{path}.{key}"), format!("only for {when}"));
        }
    };
    let rotor_rotor = rub.kind == RubKind::RotorRotor;
    for (key, present) in [
        ("lpr_node", rub.lpr_node.is_some()),
        ("lpr_z_m", rub.lpr_z_m.is_some()),
        ("hpr_node", rub.hpr_node.is_some()),
        ("hpr_z_m", rub.hpr_z_m.is_some()),
    ] {
        only(c, present && !rotor_rotor, key, "kind = \"rotor_rotor\"");
    }
    for (key, present) in [
        ("rotor", rub.rotor.is_some()),
        ("node", rub.node.is_some()),
        ("z_m", rub.z_m.is_some()),
        ("casing", rub.casing.is_some()),
    ] {
        only(c, present && rotor_rotor, key, "kind = \"rotor_stator\"");
    }
    let liu = rub.normal_law == NormalLaw::Liu;
    for (key, value) in [
        ("seal_length_m", rub.seal_length_m),
        ("seal_youngs_modulus_pa", rub.seal_youngs_modulus_pa),
        ("seal_poisson_ratio", rub.seal_poisson_ratio),
        ("coating_youngs_modulus_pa", rub.coating_youngs_modulus_pa),
        ("coating_poisson_ratio", rub.coating_poisson_ratio),
    ] {
        match value {
            Some(_) if !liu => only(c, true, key, "normal_law = \"liu\""),
            None if liu => {
                c.fail(format!("{path}.{key}"), "required with normal_law = \"liu\" (the default)")
            }
            _ => {}
        }
    }
    match (rub.contact_stiffness, liu) {
        (Some(_), true) => {
            only(c, true, "contact_stiffness", "normal_law = \"linear\" or \"lankarani_nikravesh\"")
        }
        (None, false) => c.fail(format!("{path}.contact_stiffness"), "required with this normal_law"),
        _ => {}
    }
    if rub.normal_law != NormalLaw::LankaraniNikravesh && rub.contact_exponent != 1.5 {
        only(c, true, "contact_exponent", "normal_law = \"lankarani_nikravesh\"");
    }
}

fn check_rub(c: &mut Checker, config: &RotorConfig, index: usize, meshes_valid: bool) {
    let rub = &config.rub[index];
    let path = format!("rub[{index}]");
    let field = |key: &str| format!("{path}.{key}");
    check_rub_keys(c, config, index);
    c.bounded(&field("clearance_m"), rub.clearance_m);
    if let Some(radius) = rub.seal_radius_m {
        c.bounded(&field("seal_radius_m"), radius);
    }
    for (key, value) in [
        ("seal_length_m", rub.seal_length_m),
        ("seal_youngs_modulus_pa", rub.seal_youngs_modulus_pa),
        ("coating_youngs_modulus_pa", rub.coating_youngs_modulus_pa),
        ("contact_stiffness", rub.contact_stiffness),
    ] {
        if let Some(value) = value {
            c.bounded(&field(key), value);
        }
    }
    for (key, value) in
        [("seal_poisson_ratio", rub.seal_poisson_ratio), ("coating_poisson_ratio", rub.coating_poisson_ratio)]
    {
        if let Some(value) = value {
            c.poisson(&field(key), value);
        }
    }
    c.bounded(&field("contact_exponent"), rub.contact_exponent);
    c.bounded(&field("friction_coefficient"), rub.friction_coefficient);
    c.bounded(&field("modal_penetration_m"), rub.modal_penetration_m);
    c.bounded(&field("friction_regularisation_m_s"), rub.friction_regularisation_m_s);
    c.bounded(&field("hysteresis_restitution"), rub.hysteresis_restitution);
    c.bounded(&field("penetration_limit_m"), rub.penetration_limit_m);
    if let Some(casing) = &rub.casing {
        c.bounded(&field("casing.mass_kg"), casing.mass_kg);
        if casing.mass_kg.is_finite() && casing.mass_kg <= 0.0 {
            c.fail(field("casing.mass_kg"), "must be positive (leave out [casing] for a rigid casing)");
        }
        c.bounded(&field("casing.stiffness_n_m"), casing.stiffness_n_m);
        c.bounded(&field("casing.damping_n_s_m"), casing.damping_n_s_m);
    }
    if !meshes_valid {
        return;
    }
    match rub.kind {
        RubKind::RotorRotor => check_rotor_rotor_site(c, config, index),
        RubKind::RotorStator => check_rotor_stator_site(c, config, index),
    }
}

fn check_rotor_stator_site(c: &mut Checker, config: &RotorConfig, index: usize) {
    let rub = &config.rub[index];
    let path = format!("rub[{index}]");
    let Some(rotor) = rub.rotor else {
        return c.fail(format!("{path}.rotor"), "required with kind = \"rotor_stator\": \"lpr\" or \"hpr\"");
    };
    let Some(shaft) = config.shaft(rotor) else {
        return c.fail(format!("{path}.rotor"), "there is no [hpr]");
    };
    let Some(node) = c.locate(&format!("{path}.z_m"), shaft, rub.node, rub.z_m) else { return };
    let shaft_radius =
        shaft.sections_at_node(node).iter().map(|s| s.outer_diameter_m / 2.0).fold(0.0, f64::max);
    if let Some(radius) = rub.seal_radius_m
        && radius.is_finite()
        && radius < shaft_radius - NODE_TOLERANCE_M
    {
        c.fail(
            format!("{path}.seal_radius_m"),
            format!("the contact surface ({radius} m) must not be smaller than the shaft radius there ({shaft_radius} m)"),
        );
    }
}

fn check_rotor_rotor_site(c: &mut Checker, config: &RotorConfig, index: usize) {
    let rub = &config.rub[index];
    let path = format!("rub[{index}]");
    let Some(hpr) = &config.hpr else {
        return c.fail(
            format!("{path}.kind"),
            "a rotor–rotor rub needs both rotors: there is no [hpr] (a single rotor rubs with kind = \"rotor_stator\")",
        );
    };
    let lpr_node = c.locate(&format!("{path}.lpr_z_m"), &config.lpr, rub.lpr_node, rub.lpr_z_m);
    let hpr_node = c.locate(&format!("{path}.hpr_z_m"), hpr, rub.hpr_node, rub.hpr_z_m);
    let (Some(lpr_node), Some(hpr_node)) = (lpr_node, hpr_node) else { return };

    let lpr_z = config.lpr.node_positions_m()[lpr_node];
    let hpr_z = hpr.node_positions_m()[hpr_node];
    if (lpr_z - hpr_z).abs() > NODE_TOLERANCE_M {
        c.fail(
            format!("{path}.hpr_z_m"),
            format!(
                "the rub nodes must face each other: LPR node at z = {lpr_z} m, HPR node at z = {hpr_z} m"
            ),
        );
    }
    if !rub.clearance_m.is_finite() || rub.seal_radius_m.is_some_and(|r| !r.is_finite()) {
        return;
    }

    // The seal sits on the LPR shaft, and its surface R_L = R_H − ΔR inside the coated HPR bore R_H.
    let lpr_outer_radius =
        config.lpr.sections_at_node(lpr_node).iter().map(|s| s.outer_diameter_m / 2.0).fold(0.0, f64::max);
    let bore_radius = config.hpr_bore_radius_m(index);
    match rub.seal_radius_m {
        Some(seal_radius) => {
            if seal_radius < lpr_outer_radius - NODE_TOLERANCE_M {
                c.fail(
                    format!("{path}.seal_radius_m"),
                    format!(
                        "the seal ({seal_radius} m) must not be smaller than the LPR shaft radius there \
                         ({lpr_outer_radius} m)"
                    ),
                );
            }
            let contact_radius = seal_radius + rub.clearance_m;
            if contact_radius > bore_radius + NODE_TOLERANCE_M {
                c.fail(
                    format!("{path}.clearance_m"),
                    format!(
                        "seal radius + clearance = {contact_radius} m exceeds the HPR bore radius there \
                         ({bore_radius} m): the LPR seal must fit inside the HPR (leave out seal_radius_m to \
                         have it follow the clearance)"
                    ),
                );
            }
        }
        None => {
            let seal_radius = bore_radius - rub.clearance_m;
            if seal_radius < lpr_outer_radius - NODE_TOLERANCE_M {
                c.fail(
                    format!("{path}.clearance_m"),
                    format!(
                        "the HPR bore radius there ({bore_radius} m) less the clearance ({} m) leaves a seal \
                         radius of {seal_radius} m, smaller than the LPR shaft radius ({lpr_outer_radius} m): \
                         the clearance can be at most {} m",
                        rub.clearance_m,
                        bore_radius - lpr_outer_radius
                    ),
                );
            }
        }
    }
}

fn check_integrator(c: &mut Checker, config: &RotorConfig) {
    let integrator = &config.integrator;
    c.bounded("integrator.newmark_gamma", integrator.newmark_gamma);
    c.bounded("integrator.newmark_beta", integrator.newmark_beta);
    // Newmark's scheme is unconditionally stable for 2β ≥ γ ≥ 1/2; below it a step longer than the
    // stable limit of the contact's stiff mode diverges, at any Newton tolerance.
    if integrator.newmark_beta.is_finite()
        && integrator.newmark_gamma.is_finite()
        && 2.0 * integrator.newmark_beta < integrator.newmark_gamma
    {
        c.fail(
            "integrator.newmark_beta",
            format!(
                "must be at least newmark_gamma / 2 = {} for an unconditionally stable scheme, got {}",
                integrator.newmark_gamma / 2.0,
                integrator.newmark_beta
            ),
        );
    }
    c.bounded("integrator.newton_tolerance", integrator.newton_tolerance);
    c.bounded("integrator.newton_max_iterations", integrator.newton_max_iterations as f64);
    c.bounded("integrator.reduction_cutoff_hz", integrator.reduction_cutoff_hz);
}
