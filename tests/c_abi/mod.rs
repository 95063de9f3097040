//! Calling the FMU's C functions directly (the same symbols the cdylib exports), for the tests of
//! the FMI layer.
#![allow(dead_code)]

use rubsim::fmi::types::*;
use rubsim::fmi::variables::Table;
use rubsim::fmi2_exports::*;
use rubsim::fmu::interface::RotorInterface;
use rubsim::fmu::vr::*;
use std::ffi::CString;
use std::path::Path;
use std::ptr::{null, null_mut};

pub const OK: fmi2Status = 0;
pub const ERROR: fmi2Status = 3;
pub const DISCARD: fmi2Status = 2;

pub fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    }
}

/// The default rotor's interface (what an instance without a resource location serves).
pub fn default_interface() -> &'static RotorInterface {
    static INTERFACE: std::sync::OnceLock<RotorInterface> = std::sync::OnceLock::new();
    INTERFACE.get_or_init(RotorInterface::default_rotor)
}

/// An instance of the interface with `guid_text`, its resources in `resources` (none: no resource
/// location); null when refused.
pub fn instantiate_in(resources: Option<&Path>, guid_text: &str) -> fmi2Component {
    let name = CString::new("test").unwrap();
    let guid_c = CString::new(guid_text).unwrap();
    let location = resources.map(|dir| CString::new(format!("file://{}", dir.display())).unwrap());
    let functions = callbacks();
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_COSIMULATION,
            guid_c.as_ptr(),
            location.as_ref().map_or(null(), |l| l.as_ptr()),
            &functions,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    }
}

pub fn instantiate_with(guid_text: &str) -> fmi2Component {
    instantiate_in(None, guid_text)
}

pub fn instantiate() -> fmi2Component {
    let c = instantiate_with(default_interface().description().guid());
    assert!(!c.is_null());
    c
}

pub fn set_real(c: fmi2Component, vr: fmi2ValueReference, value: f64) -> fmi2Status {
    unsafe { fmi2SetReal(c, &vr, 1, &value) }
}

pub fn get_real(c: fmi2Component, vr: fmi2ValueReference) -> f64 {
    let mut value = f64::NAN;
    assert_eq!(unsafe { fmi2GetReal(c, &vr, 1, &mut value) }, OK, "get {vr}");
    value
}

pub fn get_integer(c: fmi2Component, vr: fmi2ValueReference) -> i32 {
    let mut value = -1;
    assert_eq!(unsafe { fmi2GetInteger(c, &vr, 1, &mut value) }, OK);
    value
}

pub fn start(c: fmi2Component, stop: Option<f64>) {
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, stop.is_some() as fmi2Boolean, stop.unwrap_or(0.0)),
            OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
}

/// The Real outputs of `table`, in its order.
pub fn real_outputs(table: &Table) -> Vec<fmi2ValueReference> {
    table
        .variables()
        .iter()
        .filter(|v| v.causality == rubsim::fmi::variables::Causality::Output && v.kind.type_name() == "Real")
        .map(|v| v.value_reference)
        .collect()
}

/// The values of the Real outputs of `table`.
pub fn outputs_of(c: fmi2Component, table: &Table) -> Vec<f64> {
    let refs = real_outputs(table);
    let mut values = vec![0.0; refs.len()];
    assert_eq!(unsafe { fmi2GetReal(c, refs.as_ptr(), refs.len(), values.as_mut_ptr()) }, OK);
    values
}

pub fn outputs(c: fmi2Component) -> Vec<f64> {
    outputs_of(c, &default_interface().description().table)
}

/// Expects `status` to be fmi2Error, then that the instance is in the Error state (a DoStep is an
/// illegal call sequence there), and resets it.
pub fn expect_error_and_reset(c: fmi2Component, status: fmi2Status, what: &str) {
    assert_eq!(status, ERROR, "{what}");
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), ERROR, "{what}: the instance is in the Error state");
        let mut x = 0.0;
        assert_eq!(fmi2GetReal(c, &LPR_SPEED, 1, &mut x), OK, "{what}: getters still answer");
        assert_eq!(fmi2Reset(c), OK, "{what}: reset recovers");
    }
}

/// Runs `steps` steps of `h` from the instance's current time and returns the outputs after each.
pub fn run(c: fmi2Component, from: f64, h: f64, steps: usize) -> Vec<Vec<f64>> {
    (0..steps)
        .map(|k| {
            assert_eq!(unsafe { fmi2DoStep(c, from + k as f64 * h, h, 0) }, OK);
            outputs(c)
        })
        .collect()
}
