//! Validation of a parsed rotor configuration: every value and every position, all problems at once.

use super::limits;
use super::mesh::NODE_TOLERANCE_M;
use super::{DriveKind, FieldError, RotorConfig, RotorId, ShaftConfig};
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

    c.bounded("speed_ratio", config.speed_ratio);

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

    let mut meshes_valid = true;
    for rotor in RotorId::BOTH {
        meshes_valid &= check_shaft(&mut c, config, rotor);
    }

    if meshes_valid {
        check_unique_sites(&mut c, config);
    }
    check_rub(&mut c, config, meshes_valid);
    check_integrator(&mut c, config);
    c.errors
}

/// What is legal but likely a mistake: one line each, naming the field.
pub(super) fn warnings(config: &RotorConfig) -> Vec<FieldError> {
    let mut warnings = Vec::new();
    for rotor in RotorId::BOTH {
        if config.shaft(rotor).bearings.is_empty() {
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
    for rotor in RotorId::BOTH {
        let key = rotor.key();
        let shaft = config.shaft(rotor);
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
    let shaft = config.shaft(rotor);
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
        c.bounded(&format!("{path}.stiffness_xx_n_m"), bearing.stiffness_xx_n_m);
        c.bounded(&format!("{path}.stiffness_yy_n_m"), bearing.stiffness_yy_n_m);
        c.bounded(&format!("{path}.damping_xx_n_s_m"), bearing.damping_xx_n_s_m);
        c.bounded(&format!("{path}.damping_yy_n_s_m"), bearing.damping_yy_n_s_m);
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

fn check_rub(c: &mut Checker, config: &RotorConfig, meshes_valid: bool) {
    let rub = &config.rub;
    c.bounded("rub.clearance_m", rub.clearance_m);
    if let Some(radius) = rub.seal_radius_m {
        c.bounded("rub.seal_radius_m", radius);
    }
    c.bounded("rub.seal_length_m", rub.seal_length_m);
    c.bounded("rub.seal_youngs_modulus_pa", rub.seal_youngs_modulus_pa);
    c.poisson("rub.seal_poisson_ratio", rub.seal_poisson_ratio);
    c.bounded("rub.coating_youngs_modulus_pa", rub.coating_youngs_modulus_pa);
    c.poisson("rub.coating_poisson_ratio", rub.coating_poisson_ratio);
    c.bounded("rub.friction_coefficient", rub.friction_coefficient);
    c.bounded("rub.modal_penetration_m", rub.modal_penetration_m);
    c.bounded("rub.friction_regularisation_m_s", rub.friction_regularisation_m_s);
    c.bounded("rub.hysteresis_restitution", rub.hysteresis_restitution);
    c.bounded("rub.penetration_limit_m", rub.penetration_limit_m);
    if !meshes_valid {
        return;
    }

    let lpr_node = c.locate("rub.lpr_z_m", &config.lpr, rub.lpr_node, rub.lpr_z_m);
    let hpr_node = c.locate("rub.hpr_z_m", &config.hpr, rub.hpr_node, rub.hpr_z_m);
    let (Some(lpr_node), Some(hpr_node)) = (lpr_node, hpr_node) else { return };

    let lpr_z = config.lpr.node_positions_m()[lpr_node];
    let hpr_z = config.hpr.node_positions_m()[hpr_node];
    if (lpr_z - hpr_z).abs() > NODE_TOLERANCE_M {
        c.fail(
            "rub.hpr_z_m",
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
    let bore_radius = config.bore_radius_m();
    match rub.seal_radius_m {
        Some(seal_radius) => {
            if seal_radius < lpr_outer_radius - NODE_TOLERANCE_M {
                c.fail(
                    "rub.seal_radius_m",
                    format!(
                        "the seal ({seal_radius} m) must not be smaller than the LPR shaft radius there \
                         ({lpr_outer_radius} m)"
                    ),
                );
            }
            let contact_radius = seal_radius + rub.clearance_m;
            if contact_radius > bore_radius + NODE_TOLERANCE_M {
                c.fail(
                    "rub.clearance_m",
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
                    "rub.clearance_m",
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
