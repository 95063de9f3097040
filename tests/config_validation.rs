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
    assert_eq!(rotor.hpr.as_ref().unwrap().bearings.len(), 2);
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
        "must lie in [1e-6, 100], got -1",
    );
    assert_rejected(&edited("clearance_m = 1.2e-4", "clearance_m = nan"), "rub[0].clearance_m", "finite");
    assert_rejected(
        &edited("mass_kg = 8.0", "mass_kg = -8.0"),
        "hpr.disks[0].mass_kg",
        "must lie in [0, 1e5], got -8",
    );
    assert_rejected(
        &edited("friction_coefficient = 0.1", "friction_coefficient = inf"),
        "rub[0].friction_coefficient",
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
        "must lie in [0, 1e15], got -16000000",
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
    assert_rejected(&edited("hpr_z_m = 0.70", "hpr_z_m = 0.65"), "rub[0].hpr_z_m", "must face each other");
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
    assert_rejected(&edited("speed_ratio = -1.2", ""), "speed_ratio", "required with an [hpr]");
    // A key that serde cannot refuse itself (in a table partly flattened from another struct).
    assert_rejected(
        &edited("damping_xx_n_s_m = 1.0e3", "damping_xx_n_s_m = 1.0e3\ndamping_xx_ns_m = 1.0"),
        "lpr.bearings[0].damping_xx_ns_m",
        "unknown key; the keys here are: ",
    );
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
    let with_seal = |radius: &str| {
        edited("clearance_m = 1.2e-4", &format!("clearance_m = 1.2e-4\nseal_radius_m = {radius}"))
    };
    assert_rejected(&with_seal("0.0299"), "rub[0].clearance_m", "must fit inside the HPR");
    assert_rejected(&with_seal("0.015"), "rub[0].seal_radius_m", "LPR shaft radius");
    // Without seal_radius_m the seal follows the clearance inside the 30 mm bore, down to the 20 mm
    // LPR shaft: any clearance up to 10 mm fits.
    for clearance in ["1e-7", "5e-4", "2e-3", "9.9e-3"] {
        let rotor = RotorConfig::from_toml_str(&edited(
            "clearance_m = 1.2e-4",
            &format!("clearance_m = {clearance}"),
        ))
        .unwrap_or_else(|e| panic!("clearance {clearance}: {e}"));
        let clearance: f64 = clearance.parse().unwrap();
        assert_eq!(rotor.seal_radius_m(0), 0.03 - clearance);
    }
    assert_rejected(
        &edited("clearance_m = 1.2e-4", "clearance_m = 1.2e-2"),
        "rub[0].clearance_m",
        "must lie in",
    );
}

#[test]
fn implausible_magnitudes_name_the_field_and_the_accepted_range() {
    // Values whose arithmetic would overflow further down, or mislead ("mass matrix not positive
    // definite" for a 1e308 Pa coating).
    assert_rejected(
        &edited("mass_kg = 10.0", "mass_kg = 1e308"),
        "lpr.disks[0].mass_kg",
        "must lie in [0, 1e5]",
    );
    assert_rejected(
        &edited("coating_youngs_modulus_pa = 1.0e10", "coating_youngs_modulus_pa = 1e308"),
        "rub[0].coating_youngs_modulus_pa",
        "must lie in",
    );
    assert_rejected(
        &edited("friction_coefficient = 0.1", "friction_coefficient = 50"),
        "rub[0].friction_coefficient",
        "must lie in",
    );
    assert_rejected(
        &edited("youngs_modulus_pa = 2.1e11", "youngs_modulus_pa = 1e300"),
        "materials.steel.youngs_modulus_pa",
        "must lie in",
    );
}

#[test]
fn duplicate_names_and_shared_nodes_are_refused() {
    assert_rejected(
        &edited("name = \"D4\"", "name = \"D1\""),
        "lpr.disks[1].name",
        "also the name of lpr.disks[0]",
    );
    assert_rejected(
        &edited("name = \"D3\"", "name = \"D1\""),
        "hpr.disks[1].name",
        "also the name of lpr.disks[0]",
    );
    // D4 moved onto D1's node (z = 0.15 m).
    assert_rejected(&edited("z_m = 0.85", "z_m = 0.15"), "lpr.disks[1]", "already carries lpr.disks[0]");
    // B4 moved onto B1's node.
    assert_rejected(
        &edited("z_m = 1.0\nstiffness_xx_n_m", "z_m = 0.0\nstiffness_xx_n_m"),
        "lpr.bearings[1]",
        "already carries lpr.bearings[0]",
    );
}

#[test]
fn a_rotor_without_bearings_is_legal_but_warned_about() {
    let mut rotor = RotorConfig::default_rotor();
    assert!(rotor.warnings().is_empty());
    rotor.hpr.as_mut().unwrap().bearings.clear();
    rotor.validate().unwrap();
    let warnings = rotor.warnings();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].field, "hpr.bearings");
    assert!(warnings[0].reason.contains("rigid-body"), "{}", warnings[0]);
}

#[test]
fn rotor_files_that_are_not_regular_files_or_too_large_are_refused() {
    // A FIFO would block the read forever, /dev/zero never ends.
    let dir = std::env::temp_dir().join(format!("rubsim-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("rotor.fifo");
    let _ = std::fs::remove_file(&fifo);
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for path in [fifo.as_path(), std::path::Path::new("/dev/zero"), dir.as_path()] {
        let message = RotorConfig::from_file(path).unwrap_err().to_string();
        assert!(message.contains("not a regular file"), "{}: {message}", path.display());
    }
    let large = dir.join("large.toml");
    std::fs::write(&large, vec![b'#'; (rubsim::config::MAX_ROTOR_FILE_BYTES + 1) as usize]).unwrap();
    let message = RotorConfig::from_file(&large).unwrap_err().to_string();
    assert!(message.contains("larger than"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn all_problems_are_reported_at_once() {
    let text =
        edited("length_m = 1.0", "length_m = -1.0").replacen("clearance_m = 1.2e-4", "clearance_m = 0.0", 1);
    match RotorConfig::from_toml_str(&text) {
        Err(ConfigError::Invalid(errors)) => {
            let fields: Vec<&str> = errors.iter().map(|e| e.field.as_str()).collect();
            assert!(
                fields.contains(&"lpr.sections[0].length_m") && fields.contains(&"rub[0].clearance_m"),
                "{fields:?}"
            );
        }
        other => panic!("expected validation errors, got {other:?}"),
    }
}

#[test]
fn an_absurd_mesh_is_refused_before_it_is_built() {
    // 10⁹ elements would allocate gigabytes in the validation's own walk over the mesh.
    assert_rejected(
        &edited("elements = 20", "elements = 1000000000"),
        "lpr.sections[0].elements",
        "must be at most 200000",
    );
    let mut rotor = RotorConfig::default_rotor();
    let mut section = rotor.hpr.as_mut().unwrap().sections[0].clone();
    section.elements = 150_000;
    rotor.hpr.as_mut().unwrap().sections = vec![section.clone(), section];
    let message = rotor.validate().unwrap_err().to_string();
    assert!(message.contains("hpr.sections: the rotor has 300000 elements in all"), "{message}");
}

#[test]
fn newmark_settings_must_be_unconditionally_stable() {
    // 2β ≥ γ ≥ 1/2: β = 0.01 would run, with most steps through the contact diverging.
    assert_rejected(
        &edited("# [integrator]", "[integrator]\nnewmark_beta = 0.01"),
        "integrator.newmark_beta",
        "must lie in [0.25, 0.5]",
    );
    assert_rejected(
        &edited("# [integrator]", "[integrator]\nnewmark_gamma = 0.8\nnewmark_beta = 0.3"),
        "integrator.newmark_beta",
        "must be at least newmark_gamma / 2 = 0.4",
    );
    RotorConfig::from_toml_str(&edited(
        "# [integrator]",
        "[integrator]\nnewmark_gamma = 0.6\nnewmark_beta = 0.3025",
    ))
    .unwrap();
}

#[test]
fn a_disk_can_be_named_on_either_rotor() {
    let rotor = RotorConfig::default_rotor().with_overrides(&["disks[D3].unbalance_kg_m=4e-4"]).unwrap();
    assert_eq!(rotor.hpr.as_ref().unwrap().disks[1].unbalance_kg_m, 4e-4);
    assert_eq!(rotor.value_at("disks[D1].mass_kg").unwrap().as_float(), Some(10.0));
    let message = RotorConfig::default_rotor()
        .with_overrides(&["disks[D9].unbalance_kg_m=1e-4"])
        .unwrap_err()
        .to_string();
    assert!(message.contains("neither rotor has a disk named \"D9\""), "{message}");
}

#[test]
fn names_that_would_break_outputs_are_refused() {
    // A name becomes a CSV column, a file name (rub_map_<name>.svg) and an FMU variable.
    assert_rejected(&edited("name = \"D4\"", "name = \"D4,x\""), "lpr.disks[1].name", "letters, digits");
    assert_rejected(
        &edited("[[rub]]\n", "[[rub]]\nname = \"../escaped\"\n"),
        "rub[0].name",
        "letters, digits",
    );
}

#[test]
fn modal_damping_bands_must_ascend_and_hold_ratios_up_to_critical() {
    let bands = |text: &str| {
        edited("stiffness_proportional_s = 9.0e-5\n", &format!("stiffness_proportional_s = 9.0e-5\n{text}"))
    };
    let two = "[[damping.modal]]\nup_to_hz = 500.0\ndamping_ratio = 0.02\n[[damping.modal]]\nup_to_hz = 300.0\ndamping_ratio = 0.01\n";
    assert_rejected(&bands(two), "damping.modal[1].up_to_hz", "above the band before (500 Hz)");
    let over = "[[damping.modal]]\nup_to_hz = 500.0\ndamping_ratio = 1.5\n";
    assert_rejected(&bands(over), "damping.modal[0].damping_ratio", "must lie in [0, 1], got 1.5");
    let unknown = "[[damping.modal]]\nup_to_hz = 500.0\nratio = 0.02\n";
    assert!(error_of(&bands(unknown)).contains("ratio"), "{}", error_of(&bands(unknown)));
    let good =
        RotorConfig::from_toml_str(&bands("[[damping.modal]]\nup_to_hz = 500.0\ndamping_ratio = 0.02\n"))
            .unwrap();
    assert_eq!(good.damping.modal.len(), 1);
    // A single band is addressed without its index, as every list of one.
    let set = good.with_overrides(&["damping.modal.damping_ratio=0.05"]).unwrap();
    assert_eq!(set.damping.modal[0].damping_ratio, 0.05);
}
