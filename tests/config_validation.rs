//! Rotor files: the default one round-trips, and every kind of bad input is rejected with an error that
//! names the field and says why.

use rubsim::config::{ConfigError, DEFAULT_ROTOR_TOML, RotorConfig};

/// The default file with one text replacement; the replacement must apply.
fn edited(from: &str, to: &str) -> String {
    assert!(DEFAULT_ROTOR_TOML.contains(from), "the default rotor file has no `{from}`");
    DEFAULT_ROTOR_TOML.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    RotorConfig::from_toml_str(text).expect_err("must be rejected").to_string()
}

fn assert_rejected(text: &str, field: &str, reason: &str) {
    let message = error_of(text);
    assert!(message.contains(field), "error must name `{field}`: {message}");
    assert!(message.contains(reason), "error must say `{reason}`: {message}");
}

#[test]
fn default_rotor_is_valid_and_round_trips() {
    let rotor = RotorConfig::default_rotor();
    assert_eq!(rotor.lpr.disks.len(), 2);
    assert_eq!(rotor.hpr.bearings.len(), 2);
    let again = RotorConfig::from_toml_str(&rotor.to_toml_string()).unwrap();
    assert_eq!(again, rotor);
    // The file in the repository is the embedded one.
    let on_disk =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/rotors/default.toml")).unwrap();
    assert_eq!(on_disk, DEFAULT_ROTOR_TOML);
}

#[test]
fn negative_and_non_finite_numbers_are_rejected() {
    assert_rejected(
        &edited("length_m = 1.0", "length_m = -1.0"),
        "lpr.sections[0].length_m",
        "must be positive",
    );
    assert_rejected(&edited("clearance_m = 1.2e-4", "clearance_m = nan"), "rub.clearance_m", "finite");
    assert_rejected(
        &edited("mass_kg = 8.0", "mass_kg = -8.0"),
        "hpr.disks[0].mass_kg",
        "must not be negative",
    );
    assert_rejected(
        &edited("friction_coefficient = 0.1", "friction_coefficient = inf"),
        "rub.friction_coefficient",
        "finite",
    );
    assert_rejected(&edited("speed_ratio = -1.2", "speed_ratio = nan"), "speed_ratio", "finite");
    assert_rejected(
        &edited("poisson_ratio = 0.3", "poisson_ratio = 0.7"),
        "materials.steel.poisson_ratio",
        "(-1, 0.5)",
    );
    assert_rejected(
        &edited("stiffness_xx_n_m = 1.6e7", "stiffness_xx_n_m = -1.6e7"),
        "hpr.bearings[0].stiffness_xx_n_m",
        "must not be negative",
    );
}

#[test]
fn inner_diameter_must_be_below_outer() {
    assert_rejected(
        &edited("inner_diameter_m = 0.060", "inner_diameter_m = 0.080"),
        "hpr.sections[0].inner_diameter_m",
        "must be smaller than outer_diameter_m",
    );
}

#[test]
fn positions_must_be_nodes_on_the_shaft() {
    assert_rejected(&edited("z_m = 0.85", "z_m = 1.85"), "lpr.disks[1]", "off the shaft");
    assert_rejected(
        &edited("z_m = 0.85", "z_m = 0.86"),
        "lpr.disks[1]",
        "not at a mesh node; the nearest is node 18",
    );
    assert_rejected(&edited("z_m = 0.45", "z_m = 0.2"), "hpr.bearings[0]", "off the shaft");
    assert_rejected(&edited("z_m = 0.45", "node = 40"), "hpr.bearings[0]", "node 40 does not exist");
    assert_rejected(&edited("z_m = 0.45", "z_m = 0.45\nnode = 3"), "hpr.bearings[0]", "not both");
    assert_rejected(&edited("hpr_z_m = 0.70", "hpr_z_m = 0.65"), "rub.hpr_z_m", "must face each other");
}

#[test]
fn unknown_keys_and_materials_are_rejected() {
    let message = error_of(&edited("mass_kg = 10.0", "mass_kg = 10.0\nmas_kg = 1.0"));
    assert!(message.contains("unknown field `mas_kg`"), "{message}");
    assert!(message.contains("line"), "parse errors say where: {message}");
    assert_rejected(
        &edited("material = \"steel\"", "material = \"titanium\""),
        "lpr.sections[0].material",
        "unknown material \"titanium\"",
    );
    let message = error_of(&edited("speed_ratio = -1.2", ""));
    assert!(message.contains("missing field `speed_ratio`"), "{message}");
}

#[test]
fn drive_and_rub_geometry_are_checked() {
    assert_rejected(
        &edited("kind = \"fixed\"", "kind = \"spring\""),
        "lpr.drive.stiffness_n_m_rad",
        "required when kind = \"spring\"",
    );
    assert_rejected(
        &edited("kind = \"fixed\"", "kind = \"fixed\"\nstiffness_n_m_rad = 1e4"),
        "lpr.drive.stiffness_n_m_rad",
        "only allowed",
    );
    assert_rejected(
        &edited("seal_radius_m = 0.02988", "seal_radius_m = 0.0299"),
        "rub.clearance_m",
        "must fit inside the HPR",
    );
    assert_rejected(
        &edited("seal_radius_m = 0.02988", "seal_radius_m = 0.015"),
        "rub.seal_radius_m",
        "LPR shaft radius",
    );
}

#[test]
fn all_problems_are_reported_at_once() {
    let text =
        edited("length_m = 1.0", "length_m = -1.0").replacen("clearance_m = 1.2e-4", "clearance_m = 0.0", 1);
    match RotorConfig::from_toml_str(&text) {
        Err(ConfigError::Invalid(errors)) => {
            let fields: Vec<&str> = errors.iter().map(|e| e.field.as_str()).collect();
            assert!(
                fields.contains(&"lpr.sections[0].length_m") && fields.contains(&"rub.clearance_m"),
                "{fields:?}"
            );
        }
        other => panic!("expected validation errors, got {other:?}"),
    }
}
