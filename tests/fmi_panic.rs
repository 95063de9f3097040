//! A panic inside a model never crosses the C ABI and never reaches the master's stderr: the FMI
//! layer turns it into fmi2Fatal and keeps its message for the logger. Shown with a model of one
//! input whose step panics when the input is negative.

use rubsim::fmi::ffi;
use rubsim::fmi::logger::capture_panics;
use rubsim::fmi::model_description::Description;
use rubsim::fmi::types::*;
use rubsim::fmi::values::{Value, Values};
use rubsim::fmi::variables::{Causality, Kind, Table, ValueRef, Variability, Variable};
use rubsim::fmi::{Candidate, Log, ModelInfo, Slave, StepFailure};
use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::sync::Arc;

struct Panicky;

/// One input u.
fn description() -> Description {
    let info = ModelInfo {
        model_name: "panicky".into(),
        model_identifier: "panicky".into(),
        description: "steps panic on a negative input".into(),
        author: "tests".into(),
        version: "0".into(),
        generation_tool: "tests".into(),
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
    };
    let u = Variable {
        name: "u".into(),
        value_reference: 0,
        description: "input".into(),
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: Kind::Real { start: Some(1.0), unit: None, display_unit: None, min: None, max: None },
    };
    Description::new(info, &[], Table::new(vec![u]).unwrap())
}

impl Slave for Panicky {
    type State = ();
    type Interface = Description;
    fn description(interface: &Description) -> &Description {
        interface
    }
    fn interfaces(_: Option<&std::path::Path>) -> Vec<Candidate<Description>> {
        vec![Candidate { source: "the test".into(), interface: Ok(description()) }]
    }
    fn instantiate(_: Arc<Description>, _: Option<std::path::PathBuf>) -> Self {
        Panicky
    }
    fn initialize(&mut self, _: &Values, _: f64, _: &mut dyn Log) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, values: &Values, _: f64, _: f64, _: &mut dyn Log) -> Result<(), StepFailure> {
        assert!(values.real(0) >= 0.0, "a negative input reached the model");
        Ok(())
    }
    fn get(&self, _: &Values, _: ValueRef) -> Option<Value> {
        None
    }
    fn save(&self) {}
    fn started(_: &()) -> bool {
        true
    }
    fn restore(&mut self, _: &Values, _: f64, _: &(), _: &mut dyn Log) -> Result<(), String> {
        Ok(())
    }
}

/// Instantiates, initializes, sets u = −1 and steps: the step panics inside the model.
fn panic_through_the_c_functions() -> [fmi2Status; 3] {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    let (name, id) = (CString::new("p").unwrap(), CString::new(description().guid()).unwrap());
    unsafe {
        let c = ffi::instantiate::<Panicky>(
            name.as_ptr(),
            FMI2_COSIMULATION,
            id.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(ffi::setup_experiment::<Panicky>(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(ffi::enter_initialization_mode::<Panicky>(c), 0);
        assert_eq!(ffi::exit_initialization_mode::<Panicky>(c), 0);
        assert_eq!(ffi::set_real::<Panicky>(c, &0, 1, &-1.0), 0);
        let step = ffi::do_step::<Panicky>(c, 0.0, 0.1, 0);
        // After a fatal error every call answers fmi2Fatal; only fmi2FreeInstance is left.
        let again = ffi::do_step::<Panicky>(c, 0.0, 0.1, 0);
        let reset = ffi::reset::<Panicky>(c);
        ffi::free_instance::<Panicky>(c);
        [step, again, reset]
    }
}

#[test]
fn a_panic_in_the_model_is_fmi2fatal() {
    assert_eq!(panic_through_the_c_functions(), [Status::Fatal.code(); 3]);
}

#[test]
fn a_caught_panic_keeps_its_message_and_place() {
    let caught = capture_panics(|| -> u32 { panic!("the bearing fell off") }).unwrap_err();
    assert!(caught.contains("the bearing fell off"), "{caught}");
    assert!(caught.contains("tests/fmi_panic.rs:"), "where it happened: {caught}");
    assert_eq!(capture_panics(|| 7), Ok(7));
}

/// Runs the test `name` of this binary in a child process with `RUBSIM_PANIC_CHILD` set (the test
/// harness would otherwise capture what it prints); returns the child's stderr.
fn stderr_of_child(name: &str) -> String {
    let child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([name, "--exact", "--nocapture", "--test-threads=1"])
        .env("RUBSIM_PANIC_CHILD", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&child.stdout);
    assert!(child.status.success() && stdout.contains("1 passed"), "the child ran {name}: {stdout}");
    String::from_utf8_lossy(&child.stderr).into_owned()
}

fn in_child() -> bool {
    std::env::var_os("RUBSIM_PANIC_CHILD").is_some()
}

#[test]
fn a_panic_in_the_model_prints_nothing_on_stderr() {
    if in_child() {
        assert_eq!(panic_through_the_c_functions(), [Status::Fatal.code(); 3]);
        return;
    }
    let stderr = stderr_of_child("a_panic_in_the_model_prints_nothing_on_stderr");
    assert!(!stderr.contains("panicked") && !stderr.contains("negative input"), "{stderr}");
}

#[test]
fn a_panic_outside_an_fmi_call_still_reaches_the_previous_hook() {
    // The hook the FMI layer installs silences only the panics inside its calls: a Rust host's own
    // panic after an FMI call is printed as before.
    if in_child() {
        assert_eq!(panic_through_the_c_functions(), [Status::Fatal.code(); 3]);
        let outside = std::panic::catch_unwind(|| panic!("the host's own panic")).unwrap_err();
        assert_eq!(outside.downcast_ref::<&str>(), Some(&"the host's own panic"));
        return;
    }
    let stderr = stderr_of_child("a_panic_outside_an_fmi_call_still_reaches_the_previous_hook");
    assert!(stderr.contains("panicked") && stderr.contains("the host's own panic"), "{stderr}");
    assert!(!stderr.contains("negative input"), "{stderr}");
}
