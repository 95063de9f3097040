//! FMUs generated for other rotors than the default (tests/data/single_stator.toml: one rotor, a
//! rotor–stator seal against a flexible casing, a pedestal; tests/data/dual_two_rubs.toml: an
//! inter-shaft bearing and two unnamed rub sections), through their C functions: the variables follow
//! the rotor file, the library serves the table it builds from the file in its resources, the outputs
//! are the physics' (a bearing's force is −K u at its node, the seal's friction brakes the rotor, a
//! section that never touches reports nothing), the parameters are set and read back, and a rotor
//! file of another layout is refused with the difference named.

mod c_abi;

use c_abi::*;
use rubsim::config::RotorConfig;
use rubsim::fmi::Slave;
use rubsim::fmi::types::*;
use rubsim::fmi::values::{Value, Values};
use rubsim::fmi::variables::{Kind, Table};
use rubsim::fmi2_exports::*;
use rubsim::fmu::RotorSlave;
use rubsim::fmu::interface::RotorInterface;
use rubsim::fmu::variables::{DEFAULT_LPR_SPEED, Meaning};
use rubsim::fmu::vr::ROTOR_FILE;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An FMU's resources as the packager makes them for tests/data/<name>.toml: a fresh folder with
/// the file as `<name>.toml`; and the interface the library builds from it.
struct Generated {
    resources: PathBuf,
    interface: RotorInterface,
}

impl Generated {
    fn new(name: &str, case: &str) -> Generated {
        let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(format!("{name}.toml"));
        let resources = std::env::temp_dir().join(format!("rubsim-generated-{}-{case}", std::process::id()));
        std::fs::create_dir_all(&resources).unwrap();
        let file = format!("{name}.toml");
        std::fs::copy(&source, resources.join(&file)).unwrap();
        let rotor = RotorConfig::from_file(&source).unwrap();
        Generated { interface: RotorInterface::new(&rotor, &file).unwrap(), resources }
    }

    fn table(&self) -> &Table {
        &self.interface.description().table
    }

    fn vr(&self, name: &str) -> u32 {
        self.table().named(name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
    }

    fn instantiate(&self) -> fmi2Component {
        let c = instantiate_in(Some(&self.resources), self.interface.description().guid());
        assert!(!c.is_null(), "the library serves the table of the rotor file in its resources");
        c
    }

    /// Runs `steps` DoSteps of `h` from t = 0 and returns the outputs `names` after each.
    fn run(&self, c: fmi2Component, h: f64, steps: usize, names: &[&str]) -> Vec<Vec<f64>> {
        let refs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        (0..steps)
            .map(|k| {
                assert_eq!(unsafe { fmi2DoStep(c, k as f64 * h, h, FMI2_TRUE) }, OK, "step {k}");
                refs.iter().map(|&vr| get_real(c, vr)).collect()
            })
            .collect()
    }
}

impl Drop for Generated {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.resources);
    }
}

fn get_discrete(c: fmi2Component, vr: u32, boolean: bool) -> i32 {
    let mut x = 0;
    let status = unsafe {
        if boolean { fmi2GetBoolean(c, &vr, 1, &mut x) } else { fmi2GetInteger(c, &vr, 1, &mut x) }
    };
    assert_eq!(status, OK);
    x
}

fn names(table: &Table) -> Vec<&str> {
    table.variables().iter().map(|v| v.name.as_str()).collect()
}

/// That `table` has each of `present` and none of `absent`.
fn assert_names(table: &Table, present: &[&str], absent: &[&str]) {
    let names = names(table);
    for name in present {
        assert!(names.contains(name), "{name} in {names:?}");
    }
    for name in absent {
        assert!(!names.contains(name), "{name}");
    }
}

#[test]
fn the_variables_follow_the_rotor_file() {
    let single = Generated::new("single_stator", "names-single");
    // One rotor: no HPR input, ratio or angle; a linear contact law: no coating modulus; a rigid-body
    // casing ring has no twist.
    assert_names(
        single.table(),
        &[
            "lpr_speed",
            "rotor_file",
            "friction_coefficient",
            "clearance",
            "hysteresis_restitution",
            "unbalance_hub",
            "unbalance_fan",
            "unbalance_turbine",
            "hub_x",
            "fan_theta_z",
            "turbine_y",
            "seal_lpr_x",
            "seal_lpr_theta_z",
            "seal_casing_x",
            "seal_casing_y",
            "seal_normal_force",
            "seal_friction_force",
            "seal_lpr_torque",
            "seal_penetration",
            "seal_radial_displacement",
            "seal_state",
            "seal_contact",
            "front_force_x",
            "rear_force_y",
            "rear-pedestal_force_x",
            "seal-casing_force_y",
            "lpr_angle",
            "newton_iterations",
        ],
        &[
            "hpr_speed",
            "speed_ratio",
            "hpr_speed_from_ratio",
            "hpr_angle",
            "coating_modulus",
            "seal_casing_theta_z",
        ],
    );
    let rotor_file = single.table().find(ROTOR_FILE).unwrap();
    assert_eq!(rotor_file.kind, Kind::String { start: Some("single_stator.toml".into()) });
    // The first rub section and the first disks sit where the default rotor's do.
    assert_eq!(single.vr("seal_normal_force"), rubsim::fmu::vr::RUB_NORMAL_FORCE);
    assert_eq!(single.vr("unbalance_hub"), rubsim::fmu::vr::UNBALANCE);

    let dual = Generated::new("dual_two_rubs", "names-dual");
    assert_names(
        dual.table(),
        &[
            "hpr_speed",
            "speed_ratio",
            "rub1_friction_coefficient",
            "rub1_coating_modulus",
            "rub1_clearance",
            "rub2_friction_coefficient",
            "rub2_coating_modulus",
            "rub2_clearance",
            "rub2_hysteresis_restitution",
            "unbalance_lpr-disk1",
            "unbalance_lpr-disk2",
            "unbalance_D2",
            "lpr-disk1_x",
            "rub1_lpr_x",
            "rub1_hpr_x",
            "rub1_lpr_torque",
            "rub1_hpr_torque",
            "rub2_hpr_x",
            "rub2_hpr_torque",
            "rub2_state",
            "IS_force_x",
            "B1_force_x",
            "B2_force_y",
            "hpr_angle",
        ],
        &["friction_coefficient", "rub2_lpr_x", "rub2_lpr_torque", "rub2_casing_x", "B3_force_x"],
    );
    let names_dual = names(dual.table());
    // Disks front to rear: lpr-disk1 (0.15 m), D2 (0.35), D3 (0.75), lpr-disk2 (0.85).
    let unbalances: Vec<&str> = names_dual.iter().copied().filter(|n| n.starts_with("unbalance_")).collect();
    assert_eq!(unbalances, ["unbalance_lpr-disk1", "unbalance_D2", "unbalance_D3", "unbalance_lpr-disk2"]);
}

#[test]
fn every_key_parameter_starts_at_and_reads_a_value_its_rotor_file_takes() {
    for name in ["single_stator", "dual_two_rubs", "default"] {
        let path = if name == "default" {
            Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors/default.toml")
        } else {
            Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/{name}.toml"))
        };
        let rotor = RotorConfig::from_file(&path).unwrap();
        let interface = RotorInterface::new(&rotor, &format!("{name}.toml")).unwrap();
        let mut keys = 0;
        for variable in interface.description().table.variables() {
            if let Some(Meaning::Key(key)) = interface.meaning(variable.value_reference) {
                let value = rotor.value_at(key).unwrap_or_else(|e| panic!("{name}: {key}: {e}"));
                let Kind::Real { start, .. } = variable.kind else { panic!("{}", variable.name) };
                assert_eq!(value.as_float(), start, "{name}: {}", variable.name);
                let changed = rotor.with_values([(key.as_str(), value)]).unwrap();
                assert_eq!(changed.value_at(key).unwrap().as_float(), start);
                keys += 1;
            }
        }
        assert!(keys >= 8, "{name}: {keys} keys");
    }
}

#[test]
fn a_generated_fmu_reports_its_seal_and_bearing_forces() {
    let fmu = Generated::new("single_stator", "seal");
    // Without its resources the library cannot build this FMU's table: refused.
    assert!(instantiate_in(None, fmu.interface.description().guid()).is_null());
    let c = fmu.instantiate();
    // The seal touches at 5600 rpm once its clearance is halved to 50 µm.
    assert_eq!(set_real(c, fmu.vr("clearance"), 5e-5), OK);
    assert_eq!(set_real(c, fmu.vr("unbalance_fan"), 2.5e-4), OK);
    start(c, None);
    assert_eq!(get_real(c, fmu.vr("clearance")), 5e-5, "read back from the rotor file in use");
    assert_eq!(get_real(c, fmu.vr("unbalance_fan")), 2.5e-4);
    assert_eq!(get_real(c, fmu.vr("friction_coefficient")), 0.15, "not set: the rotor file's");
    assert_eq!(get_real(c, fmu.vr("lpr_speed")), DEFAULT_LPR_SPEED);
    let names = [
        "hub_x",
        "hub_y",
        "front_force_x",
        "front_force_y",
        "seal_normal_force",
        "seal_friction_force",
        "seal_lpr_torque",
        "seal_casing_x",
        "seal_casing_y",
        "rear-pedestal_force_x",
        "seal-casing_force_x",
    ];
    let rows = fmu.run(c, 1e-3, 200, &names);
    let column = |name: &str| {
        let k = names.iter().position(|n| *n == name).unwrap();
        rows.iter().map(|r| r[k]).collect::<Vec<f64>>()
    };
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    // The front bearing is undamped: its force on the hub is −K u, K = [[8e6, 1e6], [1e6, 6e6]] N/m.
    let (x, y) = (column("hub_x"), column("hub_y"));
    let (fx, fy) = (column("front_force_x"), column("front_force_y"));
    let scale = fx.iter().chain(&fy).fold(0.0f64, |m, f| m.max(f.abs()));
    assert!(scale > 1.0, "the bearing carries the unbalance: {scale} N");
    for k in 0..rows.len() {
        assert!((fx[k] + 8e6 * x[k] + 1e6 * y[k]).abs() <= 1e-9 * scale, "f_x at step {k}");
        assert!((fy[k] + 1e6 * x[k] + 6e6 * y[k]).abs() <= 1e-9 * scale, "f_y at step {k}");
    }
    // The seal rubs; its friction brakes the LPR spinning about +z; the casing ring is pushed.
    let (normal, torque) = (column("seal_normal_force"), column("seal_lpr_torque"));
    assert!(normal.iter().any(|&f| f > 10.0), "the seal touches");
    assert!(torque.iter().all(|&t| t <= 0.0) && torque.iter().any(|&t| t < 0.0));
    for (n, f) in normal.iter().zip(column("seal_friction_force")) {
        assert!((f.abs() - 0.15 * n).abs() <= 1e-6 * n.max(1.0), "μ F_n");
    }
    assert!(column("seal_casing_x").iter().any(|x| x.abs() > 1e-6), "the casing ring moves");
    assert!(column("seal-casing_force_x").iter().any(|f| f.abs() > 1.0));
    assert!(column("rear-pedestal_force_x").iter().any(|f| f.abs() > 1.0));
    assert!(get_discrete(c, fmu.vr("seal_state"), false) >= 1);
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn of_two_rub_sections_the_one_out_of_reach_reports_nothing() {
    let fmu = Generated::new("dual_two_rubs", "two-rubs");
    let c = fmu.instantiate();
    assert_eq!(set_real(c, fmu.vr("rub2_clearance"), 1.5e-3), OK);
    assert_eq!(set_real(c, fmu.vr("unbalance_lpr-disk1"), 1.2e-4), OK);
    start(c, None);
    assert_eq!(get_real(c, fmu.vr("rub2_clearance")), 1.5e-3);
    assert_eq!(get_real(c, fmu.vr("rub1_clearance")), 3e-5, "the file's");
    assert_eq!(get_real(c, fmu.vr("unbalance_lpr-disk1")), 1.2e-4, "an unnamed disk, by its default name");
    let names =
        ["rub1_normal_force", "rub2_normal_force", "rub2_penetration", "IS_force_x", "rub1_hpr_torque"];
    let rows = fmu.run(c, 1e-3, 300, &names);
    assert!(rows.iter().any(|r| r[0] > 1.0), "rub1 touches");
    assert!(rows.iter().all(|r| r[1] == 0.0 && r[2] < -1e-3), "rub2 never does");
    assert!(rows.iter().any(|r| r[3].abs() > 1.0), "the inter-shaft bearing carries load");
    assert!(rows.iter().any(|r| r[4] != 0.0), "rub1's friction acts on the HPR");
    assert!(get_discrete(c, fmu.vr("rub1_state"), false) >= 1);
    assert_eq!(get_discrete(c, fmu.vr("rub2_state"), false), 0);
    assert_eq!(get_discrete(c, fmu.vr("rub2_contact"), true), FMI2_FALSE);
    unsafe { fmi2FreeInstance(c) };
}

/// The message of loading `rotor` (written next to the FMU's resources) into `fmu`, through the
/// slave (the C functions return fmi2Error and log it).
fn refusal(fmu: &Generated, rotor: &str) -> String {
    let path = fmu.resources.join("other.toml");
    std::fs::write(&path, rotor).unwrap();
    struct Quiet;
    impl rubsim::fmi::Log for Quiet {
        fn log(&mut self, _: rubsim::fmi::LogCategory, _: &str) {}
    }
    let interface = Arc::new(fmu.interface.clone());
    let mut values = Values::new(interface.description().table.clone());
    values.set(ROTOR_FILE, Value::String(path.display().to_string()), 0.0);
    let mut slave = RotorSlave::instantiate(interface, Some(fmu.resources.clone()));
    let message = slave.initialize(&values, 0.0, &mut Quiet).expect_err("refused");
    // The same through the C functions.
    let c = fmu.instantiate();
    let text = CString::new(path.to_str().unwrap()).unwrap();
    let value = text.as_ptr();
    unsafe {
        assert_eq!(fmi2SetString(c, &ROTOR_FILE, 1, &value), OK);
        assert_eq!(fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), ERROR, "{message}");
        fmi2FreeInstance(c);
    }
    message
}

fn data(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/{name}.toml")))
        .unwrap()
}

#[test]
fn a_rotor_file_of_another_layout_is_refused_naming_the_difference() {
    let single = Generated::new("single_stator", "refused-single");
    let message = refusal(&single, rubsim::config::DEFAULT_ROTOR_TOML);
    assert!(message.contains("does not fit this FMU's variables"), "{message}");
    assert!(
        message
            .contains("rotors: the rotor file has two (LPR and HPR), the FMU's variables are of one (LPR)"),
        "{message}"
    );
    assert!(
        message.contains(
            "disks: the rotor file lacks hub, fan, turbine and has D1, D2, D3, D4, which the FMU has no variables for"
        ),
        "{message}"
    );
    assert!(
        message.contains("rub sections: the rotor file lacks seal (rotor–stator, LPR, flexible casing"),
        "{message}"
    );
    assert!(
        message.contains("supports: the rotor file lacks front, rear, rear-pedestal, seal-casing and has B1"),
        "{message}"
    );

    let dual = Generated::new("dual_two_rubs", "refused-dual");
    let text = data("dual_two_rubs");
    let renamed = text.replacen("name = \"D3\"", "name = \"HPT\"", 1);
    let message = refusal(&dual, &renamed);
    assert!(
        message.ends_with(
            "variables: disks: the rotor file lacks D3 and has HPT, which the FMU has no variables for"
        ),
        "{message}"
    );
    // rub2 against a flexible casing: other outputs (its casing ring) and another support.
    let flexible = format!("{text}\n[rub.casing]\nmass_kg = 5.0\nstiffness_n_m = 3.0e7\n");
    let message = refusal(&dual, &flexible);
    assert!(
        message.contains(
            "lacks rub2 (rotor–stator, HPR, Liu's law) and has rub2 (rotor–stator, HPR, flexible casing"
        ),
        "{message}"
    );
    assert!(
        message.ends_with("supports: the rotor file has rub2-casing, which the FMU has no variables for"),
        "{message}"
    );
    let one_rub = &text[..text.rfind("[[rub]]").unwrap()];
    let message = refusal(&dual, one_rub);
    assert!(message.contains("and has rub (rotor–rotor"), "the one section left is called rub: {message}");
}

#[test]
fn the_same_layout_in_another_order_and_with_other_values_is_taken() {
    // The disks listed the other way round and another clearance: the same variables by name.
    let fmu = Generated::new("single_stator", "reordered");
    let text = data("single_stator");
    let fan = text.find("[[lpr.disks]]\nname = \"fan\"").unwrap();
    let turbine = text.find("[[lpr.disks]]\nname = \"turbine\"").unwrap();
    let bearings = text.find("# Undamped").unwrap();
    let reordered = format!(
        "{}{}{}{}",
        &text[..fan],
        &text[turbine..bearings],
        &text[fan..turbine],
        &text[bearings..].replace("clearance_m = 1.0e-4", "clearance_m = 7.0e-5")
    );
    let path = fmu.resources.join("reordered.toml");
    std::fs::write(&path, reordered).unwrap();
    let c = fmu.instantiate();
    let name = CString::new("reordered.toml").unwrap();
    let value = name.as_ptr();
    assert_eq!(unsafe { fmi2SetString(c, &ROTOR_FILE, 1, &value) }, OK);
    start(c, None);
    assert_eq!(get_real(c, fmu.vr("clearance")), 7e-5, "the file loaded");
    let rows = fmu.run(c, 1e-3, 50, &["fan_x", "turbine_x"]);
    assert!(rows.iter().any(|r| r[0] != r[1]));
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_rotor_without_rub_sections_has_no_rub_variables_and_runs() {
    let mut rotor = RotorConfig::default_rotor();
    rotor.rub.clear();
    let resources = std::env::temp_dir().join(format!("rubsim-generated-{}-no-rub", std::process::id()));
    std::fs::create_dir_all(&resources).unwrap();
    std::fs::write(resources.join("no_rub.toml"), rotor.to_toml_string()).unwrap();
    let interface = RotorInterface::new(&rotor, "no_rub.toml").unwrap();
    let table = &interface.description().table;
    assert!(table.variables().iter().all(|v| !v.name.starts_with("rub") && !v.name.contains("friction")));
    assert!(table.named("B3_force_x").is_some() && table.named("D4_x").is_some());
    let c = instantiate_in(Some(&resources), interface.description().guid());
    assert!(!c.is_null());
    start(c, None);
    let d4 = table.named("D4_x").unwrap().value_reference;
    let mut moved = false;
    for k in 0..50 {
        assert_eq!(unsafe { fmi2DoStep(c, k as f64 * 1e-3, 1e-3, FMI2_TRUE) }, OK);
        moved |= get_real(c, d4).abs() > 1e-6;
    }
    assert!(moved, "D4 answers its unbalance");
    assert!(outputs_of(c, table).iter().all(|v| v.is_finite()));
    unsafe { fmi2FreeInstance(c) };
    let _ = std::fs::remove_dir_all(&resources);
}

#[test]
fn the_example_engine_reports_its_squeeze_film_damper_force() {
    // rotors/engine.toml with a light disk on the fan bearing's node (z = 0), whose x, y are the
    // journal's: the damper's output is the film force at the journal's motion relative to ground.
    let mut rotor =
        RotorConfig::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors/engine.toml")).unwrap();
    let mut journal = rotor.lpr.disks[0].clone();
    (journal.name, journal.z_m, journal.mass_kg, journal.unbalance_kg_m) =
        ("journal".into(), Some(0.0), 0.1, 0.0);
    (journal.polar_inertia_kg_m2, journal.diametral_inertia_kg_m2) = (1e-4, 5e-5);
    rotor.lpr.disks.push(journal);
    rotor.validate().unwrap();
    let resources = std::env::temp_dir().join(format!("rubsim-generated-{}-engine", std::process::id()));
    std::fs::create_dir_all(&resources).unwrap();
    std::fs::write(resources.join("engine.toml"), rotor.to_toml_string()).unwrap();
    let interface = RotorInterface::new(&rotor, "engine.toml").unwrap();
    let table = &interface.description().table;
    let vr = |name: &str| table.named(name).unwrap_or_else(|| panic!("no {name}")).value_reference;
    let c = instantiate_in(Some(&resources), interface.description().guid());
    assert!(!c.is_null());
    start(c, None);
    let (warm_up, h) = (0.05, 1e-6);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, warm_up, FMI2_TRUE) }, OK);
    let read = |c| [get_real(c, vr("journal_x")), get_real(c, vr("journal_y"))];
    let mut journal = vec![read(c)];
    let mut force = [0.0; 2];
    for k in 0..2 {
        assert_eq!(unsafe { fmi2DoStep(c, warm_up + k as f64 * h, h, FMI2_TRUE) }, OK);
        journal.push(read(c));
        if k == 0 {
            force = [
                get_real(c, vr("fan_bearing-damper_force_x")),
                get_real(c, vr("fan_bearing-damper_force_y")),
            ];
            let spring = [get_real(c, vr("fan_bearing_force_x")), get_real(c, vr("fan_bearing_force_y"))];
            // The bearing's own coefficients are the damper's centring spring, 5e6 N/m, undamped.
            assert_eq!(spring, [-5e6 * journal[1][0], -5e6 * journal[1][1]]);
        }
    }
    // The journal's velocity at the middle sample: (u(t + h) − u(t − h)) / 2h, which the trapezoidal
    // Newmark rule makes the mean of the rates there to O(h²).
    let rate = [0, 1].map(|i| (journal[2][i] - journal[0][i]) / (2.0 * h));
    let site = rubsim::model::Model::new(&rotor).unwrap().dampers[0].clone();
    assert_eq!(site.name, "fan_bearing-damper");
    let expected = site.damper.evaluate(journal[1], rate).unwrap().force_n;
    let scale = expected[0].hypot(expected[1]);
    assert!(scale > 1.0, "the film carries load: {scale} N");
    for i in 0..2 {
        assert!((force[i] - expected[i]).abs() < 1e-4 * scale, "{force:?} against {expected:?}");
    }
    assert!(force[0] * rate[0] + force[1] * rate[1] < 0.0, "the film dissipates");
    unsafe { fmi2FreeInstance(c) };
    let _ = std::fs::remove_dir_all(&resources);
}

#[test]
fn speeds_beyond_a_bearing_table_are_logged_once() {
    // tests/data/topology/speed_dependent.toml tabulates its bearings from 0 to 10000 rpm; the
    // master drives the LPR at 11500 rpm.
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/topology/speed_dependent.toml");
    let rotor = RotorConfig::from_file(&source).unwrap();
    let interface = Arc::new(RotorInterface::new(&rotor, "speed_dependent.toml").unwrap());
    let resources = std::env::temp_dir().join(format!("rubsim-generated-{}-table", std::process::id()));
    std::fs::create_dir_all(&resources).unwrap();
    std::fs::copy(&source, resources.join("speed_dependent.toml")).unwrap();
    struct Kept(Vec<String>);
    impl rubsim::fmi::Log for Kept {
        fn log(&mut self, category: rubsim::fmi::LogCategory, message: &str) {
            if category == rubsim::fmi::LogCategory::Warning {
                self.0.push(message.to_string());
            }
        }
    }
    let mut values = Values::new(interface.description().table.clone());
    let lpr_speed = interface.description().table.named("lpr_speed").unwrap().value_reference;
    values.set(lpr_speed, Value::Real(11500.0 * std::f64::consts::PI / 30.0), 0.0);
    let mut slave = RotorSlave::instantiate(interface, Some(resources.clone()));
    let mut log = Kept(Vec::new());
    slave.initialize(&values, 0.0, &mut log).unwrap();
    for k in 0..3 {
        assert!(slave.do_step(&values, k as f64 * 1e-3, 1e-3, &mut log).is_ok());
    }
    let warned: Vec<&String> = log.0.iter().filter(|m| m.contains("leave its table")).collect();
    // Each of the two bearings once, however many steps.
    assert_eq!(warned.len(), 2, "{:?}", log.0);
    assert!(warned[0].contains("bearing B1") && warned[0].contains("0.0 to 1047.2 rad/s"), "{}", warned[0]);
    let _ = std::fs::remove_dir_all(&resources);
}
