//! Validation of a parsed rotor configuration: every value and every position, all problems at once.

use super::mesh::NODE_TOLERANCE_M;
use super::{DriveKind, FieldError, RotorConfig, RotorId, ShaftConfig};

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

    fn positive(&mut self, field: &str, value: f64) {
        if self.finite(field, value) && value <= 0.0 {
            self.fail(field, format!("must be positive, got {value}"));
        }
    }

    fn non_negative(&mut self, field: &str, value: f64) {
        if self.finite(field, value) && value < 0.0 {
            self.fail(field, format!("must not be negative, got {value}"));
        }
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

    c.finite("speed_ratio", config.speed_ratio);

    if config.materials.is_empty() {
        c.fail("materials", "at least one material is required");
    }
    for (name, material) in &config.materials {
        let path = format!("materials.{name}");
        c.positive(&format!("{path}.youngs_modulus_pa"), material.youngs_modulus_pa);
        c.positive(&format!("{path}.density_kg_m3"), material.density_kg_m3);
        c.poisson(&format!("{path}.poisson_ratio"), material.poisson_ratio);
    }

    c.non_negative("damping.mass_proportional_1_s", config.damping.mass_proportional_1_s);
    c.non_negative("damping.stiffness_proportional_s", config.damping.stiffness_proportional_s);

    let mut meshes_valid = true;
    for rotor in RotorId::BOTH {
        meshes_valid &= check_shaft(&mut c, config, rotor);
    }

    check_rub(&mut c, config, meshes_valid);
    check_integrator(&mut c, config);
    c.errors
}

/// Checks one rotor; returns whether its mesh is sound enough to locate positions on it.
fn check_shaft(c: &mut Checker, config: &RotorConfig, rotor: RotorId) -> bool {
    let key = rotor.key();
    let shaft = config.shaft(rotor);
    let before = c.errors.len();

    c.finite(&format!("{key}.start_z_m"), shaft.start_z_m);
    if shaft.sections.is_empty() {
        c.fail(format!("{key}.sections"), "at least one shaft section is required");
    }
    for (i, section) in shaft.sections.iter().enumerate() {
        let path = format!("{key}.sections[{i}]");
        c.positive(&format!("{path}.length_m"), section.length_m);
        c.positive(&format!("{path}.outer_diameter_m"), section.outer_diameter_m);
        c.non_negative(&format!("{path}.inner_diameter_m"), section.inner_diameter_m);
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
        if !config.materials.contains_key(&section.material) {
            let known: Vec<&str> = config.materials.keys().map(String::as_str).collect();
            c.fail(
                format!("{path}.material"),
                format!("unknown material \"{}\"; defined: {}", section.material, known.join(", ")),
            );
        }
    }
    if c.errors.len() > before {
        return false; // positions cannot be checked on a broken mesh
    }

    for (i, disk) in shaft.disks.iter().enumerate() {
        let path = format!("{key}.disks[{i}]");
        c.locate(&path, shaft, disk.node, disk.z_m);
        c.non_negative(&format!("{path}.mass_kg"), disk.mass_kg);
        c.non_negative(&format!("{path}.polar_inertia_kg_m2"), disk.polar_inertia_kg_m2);
        c.non_negative(&format!("{path}.diametral_inertia_kg_m2"), disk.diametral_inertia_kg_m2);
        c.non_negative(&format!("{path}.unbalance_kg_m"), disk.unbalance_kg_m);
        c.finite(&format!("{path}.unbalance_phase_deg"), disk.unbalance_phase_deg);
    }
    for (i, bearing) in shaft.bearings.iter().enumerate() {
        let path = format!("{key}.bearings[{i}]");
        c.locate(&path, shaft, bearing.node, bearing.z_m);
        c.non_negative(&format!("{path}.stiffness_xx_n_m"), bearing.stiffness_xx_n_m);
        c.non_negative(&format!("{path}.stiffness_yy_n_m"), bearing.stiffness_yy_n_m);
        c.non_negative(&format!("{path}.damping_xx_n_s_m"), bearing.damping_xx_n_s_m);
        c.non_negative(&format!("{path}.damping_yy_n_s_m"), bearing.damping_yy_n_s_m);
    }

    let drive = &shaft.drive;
    let path = format!("{key}.drive");
    c.locate(&path, shaft, drive.node, drive.z_m);
    match drive.kind {
        DriveKind::Spring => {
            match drive.stiffness_n_m_rad {
                Some(k) => c.positive(&format!("{path}.stiffness_n_m_rad"), k),
                None => c.fail(format!("{path}.stiffness_n_m_rad"), "required when kind = \"spring\""),
            }
            if let Some(d) = drive.damping_n_m_s_rad {
                c.non_negative(&format!("{path}.damping_n_m_s_rad"), d);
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
    c.positive("rub.clearance_m", rub.clearance_m);
    c.positive("rub.seal_radius_m", rub.seal_radius_m);
    c.positive("rub.seal_length_m", rub.seal_length_m);
    c.positive("rub.seal_youngs_modulus_pa", rub.seal_youngs_modulus_pa);
    c.poisson("rub.seal_poisson_ratio", rub.seal_poisson_ratio);
    c.positive("rub.coating_youngs_modulus_pa", rub.coating_youngs_modulus_pa);
    c.poisson("rub.coating_poisson_ratio", rub.coating_poisson_ratio);
    c.non_negative("rub.friction_coefficient", rub.friction_coefficient);
    c.non_negative("rub.modal_penetration_m", rub.modal_penetration_m);
    c.positive("rub.friction_regularisation_m_s", rub.friction_regularisation_m_s);
    if let Some(restitution) = rub.hysteresis_restitution
        && c.finite("rub.hysteresis_restitution", restitution)
        && !(restitution > 0.0 && restitution <= 1.0)
    {
        c.fail("rub.hysteresis_restitution", format!("must lie in (0, 1], got {restitution}"));
    }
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

    // The seal sits on the LPR shaft, and the coated contact surface R_H = R_L + ΔR inside the HPR bore.
    if rub.seal_radius_m.is_finite() && rub.clearance_m.is_finite() {
        let lpr_outer_radius = config
            .lpr
            .sections_at_node(lpr_node)
            .iter()
            .map(|s| s.outer_diameter_m / 2.0)
            .fold(0.0, f64::max);
        if rub.seal_radius_m < lpr_outer_radius - NODE_TOLERANCE_M {
            c.fail(
                "rub.seal_radius_m",
                format!(
                    "the seal ({} m) must not be smaller than the LPR shaft radius there ({lpr_outer_radius} m)",
                    rub.seal_radius_m
                ),
            );
        }
        let hpr_bore_radius = config
            .hpr
            .sections_at_node(hpr_node)
            .iter()
            .map(|s| s.inner_diameter_m / 2.0)
            .fold(f64::INFINITY, f64::min);
        let contact_radius = rub.seal_radius_m + rub.clearance_m;
        if contact_radius > hpr_bore_radius + NODE_TOLERANCE_M {
            c.fail(
                "rub.clearance_m",
                format!(
                    "seal radius + clearance = {contact_radius} m exceeds the HPR bore radius there \
                     ({hpr_bore_radius} m): the LPR seal must fit inside the HPR"
                ),
            );
        }
    }
}

fn check_integrator(c: &mut Checker, config: &RotorConfig) {
    let integrator = &config.integrator;
    let gamma = integrator.newmark_gamma;
    if c.finite("integrator.newmark_gamma", gamma) && !(0.5..=1.0).contains(&gamma) {
        c.fail(
            "integrator.newmark_gamma",
            format!("must lie in [0.5, 1] (below 1/2 the scheme is unstable), got {gamma}"),
        );
    }
    let beta = integrator.newmark_beta;
    if c.finite("integrator.newmark_beta", beta) && !(beta > 0.0 && beta <= 0.5) {
        c.fail("integrator.newmark_beta", format!("must lie in (0, 0.5] (an implicit scheme), got {beta}"));
    }
    let tolerance = integrator.newton_tolerance;
    if c.finite("integrator.newton_tolerance", tolerance) && !(tolerance > 0.0 && tolerance < 1.0) {
        c.fail("integrator.newton_tolerance", format!("must lie in (0, 1), got {tolerance}"));
    }
    if integrator.newton_max_iterations == 0 {
        c.fail("integrator.newton_max_iterations", "must be at least 1");
    }
    let cutoff = integrator.reduction_cutoff_hz;
    if cutoff.is_nan() || cutoff <= 0.0 {
        c.fail(
            "integrator.reduction_cutoff_hz",
            format!("must be positive (inf keeps every mode), got {cutoff}"),
        );
    }
}
