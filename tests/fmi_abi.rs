//! The FMU's C functions called directly (the same symbols the cdylib exports): the life cycle, the
//! state machine, invalid input, FMU states, reset, two instances in two threads, and the model
//! description against the checked-in file. Messages to the master's logger are checked by the
//! Python harness (tests/fmu), which has a real C logger.

mod c_abi;

use c_abi::*;
use rubsim::config::RotorConfig;
use rubsim::fmi::Slave;
use rubsim::fmi::types::*;
use rubsim::fmi::variables::Kind;
use rubsim::fmi2_exports::*;
use rubsim::fmu::RotorSlave;
use rubsim::fmu::variables::*;
use rubsim::fmu::vr::*;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Arc;

#[test]
fn checked_in_model_description_is_the_generated_one() {
    let checked_in = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    ))
    .unwrap();
    let description = default_interface().description();
    assert!(
        checked_in == description.xml(),
        "modelDescription/modelDescription.xml is stale: run `cargo run --release --bin package-fmu -- --update-model-description`"
    );
    assert!(checked_in.contains(&format!("guid=\"{}\"", description.guid())));
    // Every parameter and input has a start value (the table refuses shared names and references).
    for v in description.table.variables() {
        let needs_start = v.causality != rubsim::fmi::variables::Causality::Output;
        assert_eq!(v.kind.has_start(), needs_start, "{}", v.name);
    }
}

/// The default rotor's variables as they were before the FMU's table was built from the rotor file
/// (modelDescription/modelDescription.xml of then): masters that stored a reference keep it.
const DEFAULT_ROTOR_REFERENCES: [(&str, u32); 49] = [
    ("lpr_speed", 0),
    ("hpr_speed", 1),
    ("rotor_file", 10),
    ("speed_ratio", 11),
    ("hpr_speed_from_ratio", 12),
    ("friction_coefficient", 13),
    ("coating_modulus", 14),
    ("clearance", 15),
    ("unbalance_D1", 16),
    ("unbalance_D2", 17),
    ("unbalance_D3", 18),
    ("unbalance_D4", 19),
    ("shaft_damping", 20),
    ("time_step", 21),
    ("newmark_gamma", 22),
    ("newmark_beta", 23),
    ("rub_window", 24),
    ("hysteresis_restitution", 25),
    ("reduced_order_model", 26),
    ("reduction_cutoff", 27),
    ("D1_x", 100),
    ("D1_y", 101),
    ("D1_theta_z", 102),
    ("D2_x", 103),
    ("D2_y", 104),
    ("D2_theta_z", 105),
    ("D3_x", 106),
    ("D3_y", 107),
    ("D3_theta_z", 108),
    ("D4_x", 109),
    ("D4_y", 110),
    ("D4_theta_z", 111),
    ("rub_lpr_x", 112),
    ("rub_lpr_y", 113),
    ("rub_lpr_theta_z", 114),
    ("rub_hpr_x", 115),
    ("rub_hpr_y", 116),
    ("rub_hpr_theta_z", 117),
    ("rub_normal_force", 120),
    ("rub_friction_force", 121),
    ("rub_lpr_torque", 122),
    ("rub_hpr_torque", 123),
    ("rub_penetration", 124),
    ("rub_radial_displacement", 125),
    ("lpr_angle", 126),
    ("hpr_angle", 127),
    ("rub_state", 130),
    ("rub_contact", 131),
    ("newton_iterations", 132),
];

#[test]
fn the_default_rotor_keeps_its_names_and_references_and_adds_the_bearing_forces() {
    let table = &default_interface().description().table;
    for (name, vr) in DEFAULT_ROTOR_REFERENCES {
        let variable = table.named(name).unwrap_or_else(|| panic!("{name} is gone"));
        assert_eq!(variable.value_reference, vr, "{name}");
    }
    let new: Vec<&str> = table
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .filter(|name| DEFAULT_ROTOR_REFERENCES.iter().all(|(old, _)| old != name))
        .collect();
    let bearings = ["B1", "B4", "B2", "B3"];
    let forces: Vec<String> =
        bearings.iter().flat_map(|b| [format!("{b}_force_x"), format!("{b}_force_y")]).collect();
    assert_eq!(new, forces, "the only new variables are the bearing forces");
    for name in &forces {
        let vr = table.named(name).unwrap().value_reference;
        assert!(
            DEFAULT_ROTOR_REFERENCES.iter().all(|(_, old)| *old != vr),
            "{name} takes a reference of its own"
        );
    }
}

/// A rotor file in a fresh folder of the temporary directory; returns its absolute path.
fn rotor_file(name: &str, rotor: &RotorConfig) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rubsim-fmi-abi-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rotor.toml");
    std::fs::write(&path, rotor.to_toml_string()).unwrap();
    path
}

fn set_rotor_file(c: fmi2Component, path: &std::path::Path) {
    let text = CString::new(path.to_str().unwrap()).unwrap();
    let value = text.as_ptr();
    assert_eq!(unsafe { fmi2SetString(c, &ROTOR_FILE, 1, &value) }, OK);
}

#[test]
fn parameters_read_back_the_rotor_file_in_use() {
    // A rotor file whose values all differ from the default rotor's (the model description's start
    // values), with D1 and D2 swapped between the rotors: after initialization every parameter bound
    // to a rotor-file key reads the file's value, the unbalances by disk name on either rotor.
    let mut rotor = RotorConfig::default_rotor();
    rotor.speed_ratio = Some(-1.3);
    rotor.rub[0].friction_coefficient = 0.3;
    rotor.rub[0].coating_youngs_modulus_pa = Some(2e10);
    rotor.rub[0].clearance_m = 2e-4;
    rotor.rub[0].hysteresis_restitution = 0.7;
    rotor.damping.stiffness_proportional_s = 5e-5;
    rotor.integrator.reduction_cutoff_hz = 1500.0;
    rotor.lpr.disks[0].name = "D2".into();
    rotor.hpr.as_mut().unwrap().disks[0].name = "D1".into();
    rotor.lpr.disks[0].unbalance_kg_m = 2e-4;
    rotor.hpr.as_mut().unwrap().disks[0].unbalance_kg_m = 3e-4;
    rotor.hpr.as_mut().unwrap().disks[1].unbalance_kg_m = 2.5e-4;
    rotor.lpr.disks[1].unbalance_kg_m = 0.5e-4;
    rotor.validate().unwrap();
    let path = rotor_file("read-back", &rotor);
    let c = instantiate();
    set_rotor_file(c, &path);
    start(c, None);
    let interface = default_interface();
    for variable in interface.description().table.variables() {
        if let Some(Meaning::Key(key)) = interface.meaning(variable.value_reference) {
            let expected = rotor.value_at(key).unwrap().as_float().unwrap();
            let advertised = match variable.kind {
                Kind::Real { start, .. } => start.unwrap(),
                _ => unreachable!("keys are Real parameters"),
            };
            assert_eq!(get_real(c, variable.value_reference), expected, "{}", variable.name);
            if ["newmark_gamma", "newmark_beta"].contains(&variable.name.as_str()) {
                continue; // the same in both files
            }
            assert_ne!(expected, advertised, "{}: the file must differ from the start value", variable.name);
        }
    }
    assert_eq!(get_real(c, UNBALANCE), 3e-4, "D1, on the HPR in this file");
    assert_eq!(get_real(c, UNBALANCE + 1), 2e-4, "D2, on the LPR in this file");
    unsafe { fmi2FreeInstance(c) };
    // Setting D1's unbalance reaches the HPR disk named D1.
    let c = instantiate();
    set_rotor_file(c, &path);
    assert_eq!(set_real(c, UNBALANCE, 7e-4), OK);
    start(c, None);
    assert_eq!(get_real(c, UNBALANCE), 7e-4);
    unsafe { fmi2FreeInstance(c) };
    let _ = std::fs::remove_dir_all(path.parent().unwrap());
}

#[test]
fn platform_version_and_guid() {
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(), "default");
    }
    assert!(instantiate_with("{00000000-0000-0000-0000-000000000000}").is_null(), "wrong GUID");
    let name = CString::new("x").unwrap();
    let g = CString::new(default_interface().description().guid()).unwrap();
    let functions = callbacks();
    unsafe {
        assert!(
            fmi2Instantiate(name.as_ptr(), 0, g.as_ptr(), null(), &functions, 0, 0).is_null(),
            "model exchange is refused"
        );
        assert!(
            fmi2Instantiate(name.as_ptr(), FMI2_COSIMULATION, g.as_ptr(), null(), null(), 0, 0).is_null(),
            "NULL callbacks"
        );
        // NULL instance pointers are refused, not dereferenced.
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1e-3, 0), ERROR);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn life_cycle_steps_and_reports_a_rubbing_rotor() {
    let c = instantiate();
    start(c, Some(1.0));
    assert_eq!(get_real(c, LPR_SPEED), DEFAULT_LPR_SPEED);
    assert_eq!(get_real(c, FRICTION), 0.1, "the rotor file's value");
    let mut time = 0.0;
    let h = 1e-3;
    let mut contact_seen = false;
    for k in 0..100 {
        assert_eq!(unsafe { fmi2DoStep(c, time, h, FMI2_TRUE) }, OK, "step {k}");
        time = (k + 1) as f64 * h;
        contact_seen |= get_real(c, RUB_NORMAL_FORCE) > 0.0;
    }
    // 0.1 s at 5600 rpm: the LPR has turned Ω t.
    assert!((get_real(c, LPR_ANGLE) - DEFAULT_LPR_SPEED * 0.1).abs() < 1e-9);
    assert!((get_real(c, HPR_ANGLE) + 1.2 * DEFAULT_LPR_SPEED * 0.1).abs() < 1e-9);
    assert!(contact_seen, "the default rotor rubs at 5600 rpm");
    assert!(get_integer(c, RUB_STATE) >= 1);
    let values = outputs(c);
    assert!(values.iter().all(|v| v.is_finite()));
    assert!(get_real(c, NODE_OUTPUTS + 9).abs() > 1e-6, "D4 moves");
    unsafe {
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn illegal_calls_invalid_values_and_bad_steps_are_errors() {
    let c = instantiate();
    unsafe {
        // Stepping before initialization is an illegal call sequence.
        expect_error_and_reset(c, fmi2DoStep(c, 0.0, 1e-3, 0), "DoStep before initialization");
        expect_error_and_reset(c, fmi2ExitInitializationMode(c), "ExitInitializationMode first");
        // Values: NaN, out of range, wrong type, unknown reference, outputs.
        for (vr, value, what) in [
            (LPR_SPEED, f64::NAN, "NaN input"),
            (LPR_SPEED, 1e6, "an input beyond its range"),
            (FRICTION, -0.5, "negative friction"),
            (CLEARANCE, 1.0, "a 1 m clearance"),
            (9999, 1.0, "an unknown reference"),
            (RUB_NORMAL_FORCE, 1.0, "an output"),
            (HPR_SPEED_FROM_RATIO, 1.0, "a Boolean through SetReal"),
        ] {
            expect_error_and_reset(c, set_real(c, vr, value), what);
        }
        start(c, None);
        // Parameters are fixed once initialized; inputs may change.
        assert_eq!(set_real(c, LPR_SPEED, 500.0), OK);
        expect_error_and_reset(c, set_real(c, FRICTION, 0.2), "a fixed parameter while stepping");
        for (current, step, what) in [
            (0.0, 0.0, "h = 0"),
            (0.0, -1e-3, "h < 0"),
            (0.0, f64::NAN, "h NaN"),
            (0.5, 1e-3, "wrong communication point"),
        ] {
            start(c, None);
            expect_error_and_reset(c, fmi2DoStep(c, current, step, 0), what);
        }
        start(c, None);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), OK, "usable after the reset");
        expect_error_and_reset(c, fmi2EnterInitializationMode(c), "EnterInitializationMode while stepping");
        fmi2FreeInstance(c);
    }
}

#[test]
fn parameters_override_the_rotor_file_and_reset_restores_the_defaults() {
    let c = instantiate();
    unsafe {
        assert_eq!(set_real(c, FRICTION, 0.25), OK);
        assert_eq!(set_real(c, UNBALANCE + 3, 3e-4), OK);
        start(c, None);
        assert_eq!(get_real(c, FRICTION), 0.25);
        assert_eq!(get_real(c, UNBALANCE + 3), 3e-4);
        assert_eq!(get_real(c, COATING_MODULUS), 1e10, "not set: the rotor file's");
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), OK);
        assert_eq!(fmi2Reset(c), OK);
        start(c, None);
        assert_eq!(get_real(c, FRICTION), 0.1);
        assert_eq!(get_real(c, UNBALANCE + 3), 1e-4);
        assert_eq!(get_real(c, LPR_ANGLE), 0.0, "back at rest");
        // A rotor file that does not exist fails the initialization with an error.
        assert_eq!(fmi2Reset(c), OK);
        let vr = ROTOR_FILE;
        let name = CString::new("no-such-rotor.toml").unwrap();
        let value = name.as_ptr();
        assert_eq!(fmi2SetString(c, &vr, 1, &value), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(fmi2Terminate(c), ERROR, "quietly refused in the error state");
        assert_eq!(fmi2Reset(c), OK, "reset recovers from the error state");
        fmi2FreeInstance(c);
    }
}

#[test]
fn fmu_states_replay_bit_for_bit_and_serialize() {
    let c = instantiate();
    start(c, None);
    let h = 5e-4;
    run(c, 0.0, h, 40);
    let mut state: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        assert!(!state.is_null());
    }
    // A run-up from here: the inputs change every step.
    let ramp = |c: fmi2Component| -> Vec<Vec<f64>> {
        (0..40)
            .map(|k| {
                assert_eq!(set_real(c, LPR_SPEED, DEFAULT_LPR_SPEED + 2.0 * k as f64), OK);
                assert_eq!(unsafe { fmi2DoStep(c, 0.02 + k as f64 * h, h, 0) }, OK);
                outputs(c)
            })
            .collect()
    };
    let first = ramp(c);
    unsafe {
        assert_eq!(fmi2SetFMUstate(c, state), OK);
    }
    assert_eq!(ramp(c), first, "replay after fmi2SetFMUstate");

    // Serialize, restore into a fresh instance, replay there.
    let mut size = 0usize;
    let bytes = unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size), OK);
        assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1), ERROR, "wrong size");
        bytes
    };
    let other = instantiate();
    start(other, None);
    let mut restored: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2DeSerializeFMUstate(other, bytes.as_ptr(), size, &mut restored), OK);
        assert_eq!(fmi2SetFMUstate(other, restored), OK);
    }
    assert_eq!(ramp(other), first, "replay in another instance from the serialized state");
    unsafe {
        // Garbage and foreign states are refused, not dereferenced.
        let garbage = [7 as fmi2Byte; 64];
        let mut none: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(other, garbage.as_ptr(), garbage.len(), &mut none), ERROR);
        assert_eq!(fmi2SetFMUstate(other, state), ERROR, "a state of the other instance");
        let mut dangling = 0x1234usize as fmi2FMUstate;
        assert_eq!(fmi2FreeFMUstate(other, &mut dangling), ERROR);
        assert_eq!(fmi2FreeFMUstate(other, &mut restored), OK);
        assert!(restored.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        fmi2FreeInstance(c);
        fmi2FreeInstance(other);
    }
}

#[test]
fn two_instances_in_two_threads_are_independent() {
    // Each thread runs its own instance at its own speed; the results equal a lone run.
    let lone = |speed: f64| -> Vec<Vec<f64>> {
        let c = instantiate();
        assert_eq!(set_real(c, LPR_SPEED, speed), OK);
        start(c, None);
        let out = run(c, 0.0, 1e-3, 30);
        unsafe { fmi2FreeInstance(c) };
        out
    };
    let expected = [lone(500.0), lone(600.0)];
    let handles: Vec<_> =
        [500.0, 600.0].into_iter().map(|speed| std::thread::spawn(move || lone(speed))).collect();
    for (handle, expected) in handles.into_iter().zip(expected) {
        assert_eq!(handle.join().unwrap(), expected);
    }
}

#[test]
fn every_variable_can_be_read_with_its_type() {
    let c = instantiate();
    start(c, None);
    for v in default_interface().description().table.variables() {
        let vr = v.value_reference;
        unsafe {
            let status = match v.kind.type_name() {
                "Real" => {
                    let mut x = 0.0;
                    fmi2GetReal(c, &vr, 1, &mut x)
                }
                "Integer" => {
                    let mut x = 0;
                    fmi2GetInteger(c, &vr, 1, &mut x)
                }
                "Boolean" => {
                    let mut x = 0;
                    fmi2GetBoolean(c, &vr, 1, &mut x)
                }
                _ => {
                    let mut x: fmi2String = null();
                    let status = fmi2GetString(c, &vr, 1, &mut x);
                    assert_eq!(CStr::from_ptr(x).to_str().unwrap(), "default.toml");
                    status
                }
            };
            assert_eq!(status, OK, "{}", v.name);
        }
    }
    // The wrong type is refused.
    for v in
        default_interface().description().table.variables().iter().filter(|v| v.kind.type_name() != "Real")
    {
        let mut x = 0.0;
        let vr = v.value_reference;
        expect_error_and_reset(c, unsafe { fmi2GetReal(c, &vr, 1, &mut x) }, &v.name);
        start(c, None);
    }
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn the_reduced_order_model_is_a_parameter() {
    // The same run-in on the full model and on the Craig–Bampton model chosen by the Boolean
    // parameter: the disk and rub-node outputs agree to a fraction of a per cent (through the first
    // contacts), and the reduced instance's states replay like the full one's.
    let full = instantiate();
    let reduced = instantiate();
    let on: fmi2Boolean = FMI2_TRUE;
    unsafe {
        expect_error_and_reset(reduced, set_real(reduced, REDUCTION_CUTOFF, 0.5), "below the 1 Hz minimum");
        assert_eq!(fmi2SetBoolean(reduced, &REDUCED_ORDER_MODEL, 1, &on), OK);
        assert_eq!(set_real(reduced, REDUCTION_CUTOFF, 2000.0), OK);
    }
    start(full, None);
    start(reduced, None);
    let mut chosen: fmi2Boolean = FMI2_FALSE;
    unsafe { assert_eq!(fmi2GetBoolean(reduced, &REDUCED_ORDER_MODEL, 1, &mut chosen), OK) };
    assert_eq!(chosen, FMI2_TRUE);
    let h = 5e-4;
    let (a, b) = (run(full, 0.0, h, 80), run(reduced, 0.0, h, 80));
    let node_outputs = 0..18; // D1 … D4 and the rub nodes come first among the Real outputs
    let scale = a.iter().flat_map(|o| o[node_outputs.clone()].to_vec()).fold(0.0f64, |m, x| m.max(x.abs()));
    let deviation = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| node_outputs.clone().map(move |i| (x[i] - y[i]).abs()))
        .fold(0.0f64, f64::max);
    let real_outputs = real_outputs(&default_interface().description().table);
    let force = real_outputs.iter().position(|vr| *vr == RUB_NORMAL_FORCE).unwrap();
    assert!(real_outputs[..18].iter().all(|vr| (NODE_OUTPUTS..NODE_OUTPUTS + 18).contains(vr)));
    assert!(a.iter().filter(|o| o[force] > 0.0).count() > 10, "the run rubs");
    assert!(deviation < 5e-3 * scale, "outputs differ by {deviation:e} of {scale:e}");

    let mut state: fmi2FMUstate = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(reduced, &mut state), OK) };
    let first = run(reduced, 0.04, h, 10);
    unsafe { assert_eq!(fmi2SetFMUstate(reduced, state), OK) };
    assert_eq!(run(reduced, 0.04, h, 10), first, "replay of the reduced model");
    // Serialized and restored into the full-model instance: it rebuilds the reduced model (the
    // parameters come with the state) and its carried Newton matrix, and replays the same.
    let bytes = unsafe {
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(reduced, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(reduced, state, bytes.as_mut_ptr(), size), OK);
        bytes
    };
    let mut restored: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2DeSerializeFMUstate(full, bytes.as_ptr(), bytes.len(), &mut restored), OK);
        assert_eq!(fmi2SetFMUstate(full, restored), OK);
        assert_eq!(fmi2FreeFMUstate(full, &mut restored), OK);
    }
    assert_eq!(run(full, 0.04, h, 10), first, "replay in another instance from the serialized state");
    unsafe {
        assert_eq!(fmi2FreeFMUstate(reduced, &mut state), OK);
        fmi2FreeInstance(full);
        fmi2FreeInstance(reduced);
    }
}

#[test]
fn many_short_do_steps_end_where_one_long_one_does() {
    // DoSteps of 1e-4 s and one DoStep over the same 20 ms take the same internal steps of 1e-5 s, so
    // they must end in the same state bit for bit: nothing in a step may depend on how the clock's
    // round-off accumulated over the DoSteps.
    let c = instantiate();
    assert_eq!(set_real(c, TIME_STEP, 1e-5), OK);
    start(c, None);
    let (warm_up, segment, h) = (0.3, 0.02, 1e-4);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, warm_up, 0) }, OK);
    let mut state: fmi2FMUstate = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(c, &mut state), OK) };
    let short = run(c, warm_up, h, (segment / h) as usize).pop().unwrap();
    unsafe { assert_eq!(fmi2SetFMUstate(c, state), OK) };
    assert_eq!(unsafe { fmi2DoStep(c, warm_up, segment, 0) }, OK);
    assert_eq!(outputs(c), short);
    unsafe {
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_refused_state_restore_leaves_the_instance_as_it_was() {
    // A state whose carried Newton matrix has the wrong size (a corrupted or foreign state) is
    // refused, and the instance keeps its own model, state and outputs: it steps on as if the call
    // had not been made.
    struct Quiet;
    impl rubsim::fmi::Log for Quiet {
        fn log(&mut self, _: rubsim::fmi::LogCategory, _: &str) {}
    }
    let interface = Arc::new(default_interface().clone());
    let values = rubsim::fmi::values::Values::new(interface.description().table.clone());
    let mut slave = RotorSlave::instantiate(interface, None);
    slave.initialize(&values, 0.0, &mut Quiet).unwrap();
    slave.do_step(&values, 0.0, 0.01, &mut Quiet).unwrap();
    let before = slave.save();
    let mut broken = before.clone();
    broken.as_mut().unwrap().state.newton_jacobian = vec![1.0; 7];
    let error = slave.restore(&values, 0.01, &broken, &mut Quiet).unwrap_err();
    assert!(error.contains("does not fit"), "{error}");
    assert!(slave.save() == before, "the instance is unchanged");
    let mut non_finite = before.clone();
    non_finite.as_mut().unwrap().state.v[3] = f64::NAN;
    let error = slave.restore(&values, 0.01, &non_finite, &mut Quiet).unwrap_err();
    assert!(error.contains("non-finite"), "{error}");
    assert!(slave.save() == before, "the instance is unchanged");
    slave.do_step(&values, 0.01, 0.01, &mut Quiet).unwrap();
}
