//! The FMI 2.0 C functions, generic over a [`Slave`]; [`export_fmi2!`](crate::export_fmi2) exports them
//! under their C names for one concrete model.
//!
//! Each function turns its C arguments into Rust ones (checking every pointer) and calls one method
//! of the [`Instance`] through [`Instance::call`], which checks the state, catches panics (a panic
//! never crosses the C ABI: it would abort the host) and applies the error policy.

use super::instance::{Instance, Mask, Outcome, Problem, error, masks};
use super::logger::{Logger, capture_panics};
use super::types::*;
use super::values::Value;
use super::{Candidate, LogCategory, Slave};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Runs `body` on the instance behind `c` as `function`, allowed in the states of `mask`.
///
/// # Safety
/// `c` must be null or a pointer returned by [`instantiate`] for the same `S` and not yet freed, and
/// no other call may run on the same instance meanwhile: not from another thread (FMI 2.0, section
/// 2.1.4) and not from the master's logger callback while the instance logs.
unsafe fn call<S: Slave>(
    c: fmi2Component,
    function: &str,
    mask: Mask,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> fmi2Status {
    if c.is_null() {
        return Status::Error.code();
    }
    // SAFETY: per this function's contract, c is a live Box<Instance<S>> handed out by instantiate,
    // and no other reference to it exists while this call runs.
    let instance = unsafe { &mut *(c as *mut Instance<S>) };
    instance.call(function, mask, body).code()
}

/// A C string as UTF-8 (None for null or invalid UTF-8).
///
/// # Safety
/// `s` must be null or a NUL-terminated string.
unsafe fn text<'a>(s: fmi2String) -> Option<&'a str> {
    // SAFETY: non-null and NUL-terminated per the contract.
    if s.is_null() { None } else { unsafe { CStr::from_ptr(s) }.to_str().ok() }
}

/// The directory of a `file:` resource URI: `file:///p`, `file:/p`, `file://localhost/p`, with or
/// without a trailing slash, percent-decoded.
pub fn resource_directory(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        let slash = after.find('/')?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            decoded.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(decoded).ok()?))
}

/// The interface whose model description has the GUID `given`, among those the FMU's resources
/// offer; the error names each candidate's GUID, or why it could not be made.
fn interface_of<S: Slave>(given: Option<&str>, resources: Option<&Path>) -> Result<S::Interface, String> {
    let candidates = S::interfaces(resources);
    let mut seen = Vec::with_capacity(candidates.len());
    for Candidate { source, interface } in candidates {
        match interface {
            Ok(interface) if Some(S::description(&interface).guid()) == given => return Ok(interface),
            Ok(interface) => seen.push(format!("{source}: {}", S::description(&interface).guid())),
            Err(reason) => seen.push(format!("{source}: {reason}")),
        }
    }
    Err(format!(
        "wrong GUID {given:?}: no interface this FMU can serve has it (the FMU's resources offer {})",
        if seen.is_empty() { "none".to_string() } else { seen.join("; ") }
    ))
}

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// fmi2Instantiate.
///
/// # Safety
/// The pointers must be null or valid as the FMI standard requires.
pub unsafe fn instantiate<S: Slave>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // Copy the callbacks by value: the master's struct may not outlive this call.
    // SAFETY: non-null, and the master passes an fmi2CallbackFunctions.
    let callbacks = unsafe { *functions };
    // SAFETY: the strings are null or NUL-terminated, as the standard requires.
    let (name, given_guid, location) =
        unsafe { (text(instance_name), text(fmu_guid), text(resource_location)) };
    let logger = Logger::new(name.unwrap_or(""), callbacks, logging_on != FMI2_FALSE);
    let made = capture_panics(|| {
        if name.is_none() {
            return Err("instanceName is NULL".to_string());
        }
        if fmu_type != FMI2_COSIMULATION {
            return Err(format!("this FMU supports co-simulation only (fmuType {fmu_type})"));
        }
        let resources = location.and_then(resource_directory);
        if resources.is_none() {
            logger.send(
                Status::Warning,
                LogCategory::Warning,
                &format!(
                    "fmi2Instantiate: the resource location {location:?} is not a file: URI of this machine; \
                     the FMU works without its resources directory"
                ),
            );
        }
        let interface = interface_of::<S>(given_guid, resources.as_deref())?;
        Ok(Box::into_raw(Box::new(Instance::<S>::new(logger.clone(), resources, Arc::new(interface)))))
    });
    match made {
        Ok(Ok(instance)) => instance as fmi2Component,
        Ok(Err(message)) => {
            logger.send(Status::Error, LogCategory::Error, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        }
        Err(panic) => {
            logger.send(
                Status::Fatal,
                LogCategory::Error,
                &format!("fmi2Instantiate: internal error: {panic}"),
            );
            std::ptr::null_mut()
        }
    }
}

/// fmi2FreeInstance.
///
/// # Safety
/// `c` must be null or an instance of `S` not yet freed.
pub unsafe fn free_instance<S: Slave>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: c came from Box::into_raw in instantiate and is freed once (the master's contract).
    let instance = unsafe { Box::from_raw(c as *mut Instance<S>) };
    // A panic in a destructor must not cross the C ABI either; there is no one left to tell.
    let _ = capture_panics(move || drop(instance));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// `c` as in [`call`]; `categories` null or `count` NUL-terminated strings.
pub unsafe fn set_debug_logging<S: Slave>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    count: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if count > 0 && categories.is_null() {
            return Err(error("fmi2SetDebugLogging: categories is NULL"));
        }
        // SAFETY: `count` category strings, per this function's contract.
        let names: Vec<&str> =
            (0..count).map(|k| unsafe { text(*categories.add(k)) }.unwrap_or("")).collect();
        instance.set_debug_logging(logging_on != FMI2_FALSE, &names)
    };
    unsafe { call::<S>(c, "fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, body) }
}

/// fmi2SetupExperiment.
///
/// # Safety
/// `c` as in [`call`].
pub unsafe fn setup_experiment<S: Slave>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: fmi2Boolean,
    stop_time: f64,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2SetupExperiment", masks::SETUP_EXPERIMENT, |instance| {
            instance.setup_experiment(start_time, (stop_time_defined != FMI2_FALSE).then_some(stop_time))
        })
    }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn enter_initialization_mode<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2EnterInitializationMode", masks::ENTER_INITIALIZATION_MODE, |instance| {
            instance.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn exit_initialization_mode<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2ExitInitializationMode", masks::EXIT_INITIALIZATION_MODE, |instance| {
            instance.exit_initialization_mode()
        })
    }
}

/// fmi2Terminate; lenient after an error (masters such as FMIL call it then): fmi2Error, quietly.
///
/// # Safety
/// `c` as in [`call`].
pub unsafe fn terminate<S: Slave>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as in `call`.
    if !c.is_null() && unsafe { &*(c as *const Instance<S>) }.state() == super::instance::State::Error {
        return Status::Error.code();
    }
    unsafe { call::<S>(c, "fmi2Terminate", masks::TERMINATE, |instance| instance.terminate()) }
}

/// fmi2Reset.
///
/// # Safety
/// `c` as in [`call`].
pub unsafe fn reset<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2Reset", masks::RESET, |instance| instance.reset()) }
}

/// (value reference, value) pairs from C arrays; both may be null when `n` is 0.
///
/// # Safety
/// Non-null pointers must point to `n` elements.
unsafe fn arrays<'a, T>(
    function: &str,
    vr: *const fmi2ValueReference,
    n: usize,
    values: *const T,
) -> Outcome<(&'a [fmi2ValueReference], &'a [T])> {
    if n == 0 {
        return Ok((&[], &[]));
    }
    if vr.is_null() || values.is_null() {
        return Err(error(format!("{function}: NULL array")));
    }
    // SAFETY: non-null, `n` elements each per the contract.
    Ok(unsafe { (std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(values, n)) })
}

macro_rules! setter {
    ($name:ident, $c_name:literal, $c_type:ty, $convert:expr) => {
        /// # Safety
        /// `c` as in [`call`]; `vr` and `value` null (with `n` = 0) or `n` elements each.
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $c_type,
        ) -> fmi2Status {
            let body = |instance: &mut Instance<S>| {
                // SAFETY: `n` elements each, per this function's contract.
                let (refs, values) = unsafe { arrays($c_name, vr, n, value) }?;
                for (r, v) in refs.iter().zip(values) {
                    instance.set(*r, $convert(v)?)?;
                }
                Ok(())
            };
            unsafe { call::<S>(c, $c_name, masks::SET, body) }
        }
    };
}

setter!(set_real, "fmi2SetReal", fmi2Real, |v: &f64| Outcome::Ok(Value::Real(*v)));
setter!(set_integer, "fmi2SetInteger", fmi2Integer, |v: &i32| Outcome::Ok(Value::Integer(*v)));
setter!(set_boolean, "fmi2SetBoolean", fmi2Boolean, |v: &c_int| Outcome::Ok(Value::Boolean(
    *v != FMI2_FALSE
)));
setter!(set_string, "fmi2SetString", fmi2String, |v: &fmi2String| {
    // SAFETY: each string is null or NUL-terminated, per the standard.
    unsafe { text(*v) }
        .map(|s| Value::String(s.to_owned()))
        .ok_or_else(|| error("fmi2SetString: NULL or non-UTF-8 string"))
});

macro_rules! getter {
    ($name:ident, $c_name:literal, $c_type:ty, $type_name:literal, $convert:expr) => {
        /// # Safety
        /// `c` as in [`call`]; `vr` and `value` null (with `n` = 0) or `n` elements each.
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $c_type,
        ) -> fmi2Status {
            let body = |instance: &mut Instance<S>| {
                // SAFETY: `n` elements each, per this function's contract.
                let (refs, _) = unsafe { arrays($c_name, vr, n, value as *const $c_type) }?;
                for (k, r) in refs.iter().enumerate() {
                    let got = instance.get(*r, $type_name)?;
                    // SAFETY: `value` holds `n` writable elements (non-null: `arrays` checked it).
                    unsafe { *value.add(k) = $convert(got) };
                }
                Ok(())
            };
            unsafe { call::<S>(c, $c_name, masks::GET, body) }
        }
    };
}

getter!(get_real, "fmi2GetReal", fmi2Real, "Real", |v: Value| v.as_real().unwrap_or(f64::NAN));
getter!(get_integer, "fmi2GetInteger", fmi2Integer, "Integer", |v: Value| v.as_integer().unwrap_or(0));
getter!(get_boolean, "fmi2GetBoolean", fmi2Boolean, "Boolean", |v: Value| {
    if v.as_boolean().unwrap_or(false) { FMI2_TRUE } else { FMI2_FALSE }
});

/// fmi2GetString: the strings stay valid until the next call.
///
/// # Safety
/// `c` as in [`call`]; `vr` and `value` null (with `n` = 0) or `n` elements each.
pub unsafe fn get_string<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        // SAFETY: `n` elements each, per this function's contract.
        let (refs, _) = unsafe { arrays("fmi2GetString", vr, n, value as *const fmi2String) }?;
        let mut strings = Vec::with_capacity(n);
        for r in refs {
            let got = instance.get(*r, "String")?;
            strings.push(CString::new(got.as_str().unwrap_or("").replace('\0', " ")).unwrap_or_default());
        }
        for (k, s) in instance.hand_out_strings(strings).iter().enumerate() {
            // SAFETY: `value` holds `n` writable elements (non-null: `arrays` checked it); the strings
            // live in the instance until the next fmi2GetString.
            unsafe { *value.add(k) = s.as_ptr() };
        }
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2GetString", masks::GET, body) }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn do_step<S: Slave>(
    c: fmi2Component,
    current: f64,
    step: f64,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2DoStep", masks::DO_STEP, |instance| instance.do_step(current, step)) }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn cancel_step<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2CancelStep", masks::CANCEL_STEP, |_| Ok(())) }
}

fn unsupported(function: &str) -> Outcome {
    Err(error(format!("{function} is not supported by this FMU")))
}

/// A status this FMU does not keep: fmi2Discard, as FMI 2.0 (section 2.1.3) asks of a slave "not able
/// to return the required status information"; the instance's state is unchanged.
fn no_such_status(function: &str, kind: c_int) -> Outcome {
    Err(Problem {
        status: Status::Discard,
        message: format!("{function}: this FMU keeps no status of kind {kind} (its steps are synchronous)"),
    })
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_status<S: Slave>(c: fmi2Component, kind: c_int, _value: *mut fmi2Status) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2GetStatus", masks::GET_STATUS, |_| no_such_status("fmi2GetStatus", kind)) }
}

/// fmi2GetRealStatus(fmi2LastSuccessfulTime).
///
/// # Safety
/// `value` must be null or writable.
pub unsafe fn get_real_status<S: Slave>(c: fmi2Component, kind: c_int, value: *mut f64) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return no_such_status("fmi2GetRealStatus", kind);
        }
        if value.is_null() {
            return Err(error("fmi2GetRealStatus: value is NULL"));
        }
        // SAFETY: non-null, and writable per this function's contract.
        unsafe { *value = instance.last_successful_time() };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2GetRealStatus", masks::GET_STATUS, body) }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_integer_status<S: Slave>(c: fmi2Component, kind: c_int, _value: *mut c_int) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetIntegerStatus", masks::GET_STATUS, |_| {
            no_such_status("fmi2GetIntegerStatus", kind)
        })
    }
}

/// fmi2GetBooleanStatus(fmi2Terminated).
///
/// # Safety
/// `value` must be null or writable.
pub unsafe fn get_boolean_status<S: Slave>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if kind != FMI2_TERMINATED {
            return no_such_status("fmi2GetBooleanStatus", kind);
        }
        if value.is_null() {
            return Err(error("fmi2GetBooleanStatus: value is NULL"));
        }
        // SAFETY: non-null, and writable per this function's contract.
        unsafe { *value = if instance.terminated() { FMI2_TRUE } else { FMI2_FALSE } };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2GetBooleanStatus", masks::GET_STATUS, body) }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_string_status<S: Slave>(
    c: fmi2Component,
    kind: c_int,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetStringStatus", masks::GET_STATUS, |_| {
            no_such_status("fmi2GetStringStatus", kind)
        })
    }
}

/// # Safety
/// `c` as in [`call`]; `vr`, `order` and `value` null (with `n` = 0) or `n` elements each.
pub unsafe fn set_real_input_derivatives<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let function = "fmi2SetRealInputDerivatives";
    let body = |instance: &mut Instance<S>| {
        // SAFETY: `n` elements each, per this function's contract.
        let (refs, orders) = unsafe { arrays(function, vr, n, order) }?;
        // SAFETY: as above.
        let (_, values) = unsafe { arrays(function, vr, n, value) }?;
        let entries: Vec<_> = refs.iter().zip(orders).zip(values).map(|((r, o), v)| (*r, *o, *v)).collect();
        instance.set_input_derivatives(&entries)
    };
    unsafe { call::<S>(c, function, masks::SET_INPUT_DERIVATIVES, body) }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_real_output_derivatives<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetRealOutputDerivatives", masks::GET_OUTPUT_DERIVATIVES, |_| {
            unsupported("fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder is 0)")
        })
    }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_directional_derivative<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetDirectionalDerivative", masks::DIRECTIONAL_DERIVATIVE, |_| {
            unsupported("fmi2GetDirectionalDerivative (providesDirectionalDerivative is false)")
        })
    }
}

/// fmi2GetFMUstate: reuses `*state` when it is a live state of this instance (as the standard asks).
///
/// # Safety
/// `c` as in [`call`]; `state` null or pointing to an fmi2FMUstate.
pub unsafe fn get_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if state.is_null() {
            return Err(error("fmi2GetFMUstate: FMUstate is NULL"));
        }
        // SAFETY: non-null, the master's fmi2FMUstate per this function's contract; its value is only
        // compared with the handles this instance owns.
        let reuse = unsafe { *state };
        let handle = instance.get_fmu_state(reuse);
        // SAFETY: as above, writable.
        unsafe { *state = handle };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2GetFMUstate", masks::FMU_STATE, body) }
}

/// fmi2SetFMUstate: the handle is looked up among this instance's states before it is used.
///
/// # Safety
/// `c` as in [`call`]; `state` is only compared as an address.
pub unsafe fn set_fmu_state<S: Slave>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2SetFMUstate", masks::FMU_STATE, |instance| instance.set_fmu_state(state)) }
}

/// fmi2FreeFMUstate. Some masters pass the state itself instead of its address: a pointer that is the
/// address of one of this instance's states (live or freed) is taken as the state, and only other
/// pointers are read as the master's fmi2FMUstate variable.
///
/// # Safety
/// `c` as in [`call`]; `state` null, a state of this instance, or pointing to an fmi2FMUstate.
pub unsafe fn free_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if state.is_null() {
            return Ok(());
        }
        if instance.is_fmu_state(state as *const c_void) {
            return instance.free_fmu_state(state as *const c_void);
        }
        // SAFETY: not one of this instance's states, so the master's fmi2FMUstate variable per this
        // function's contract.
        let handle = unsafe { *state };
        if handle.is_null() {
            return Ok(());
        }
        instance.free_fmu_state(handle)?;
        // SAFETY: as above, writable.
        unsafe { *state = std::ptr::null_mut() };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2FreeFMUstate", masks::FMU_STATE, body) }
}

/// # Safety
/// `c` as in [`call`]; `size` null or writable; `state` is only compared as an address.
pub unsafe fn serialized_fmu_state_size<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if size.is_null() {
            return Err(error("fmi2SerializedFMUstateSize: size is NULL"));
        }
        let bytes = instance
            .serialize_fmu_state(state)
            .map_err(|p| error(format!("fmi2SerializedFMUstateSize: {}", p.message)))?;
        // SAFETY: non-null, and writable per this function's contract.
        unsafe { *size = bytes.len() };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2SerializedFMUstateSize", masks::FMU_STATE, body) }
}

/// # Safety
/// `c` as in [`call`]; `bytes` null or writable for `size` bytes; `state` is only compared as an
/// address.
pub unsafe fn serialize_fmu_state<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if bytes.is_null() {
            return Err(error("fmi2SerializeFMUstate: NULL buffer"));
        }
        let data = instance
            .serialize_fmu_state(state)
            .map_err(|p| error(format!("fmi2SerializeFMUstate: {}", p.message)))?;
        if data.len() != size {
            return Err(error(format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes, the state has {}",
                data.len()
            )));
        }
        // SAFETY: `bytes` is writable for `size` = data.len() bytes per this function's contract, and
        // cannot overlap the Vec just allocated.
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr() as *const c_char, bytes, size) };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2SerializeFMUstate", masks::FMU_STATE, body) }
}

/// # Safety
/// `c` as in [`call`]; `bytes` null or readable for `size` bytes; `state` null or pointing to an
/// fmi2FMUstate.
pub unsafe fn deserialize_fmu_state<S: Slave>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |instance: &mut Instance<S>| {
        if bytes.is_null() || state.is_null() {
            return Err(error("fmi2DeSerializeFMUstate: NULL argument"));
        }
        // SAFETY: non-null and readable for `size` bytes per this function's contract.
        let data = unsafe { std::slice::from_raw_parts(bytes as *const u8, size) };
        // SAFETY: non-null, the master's fmi2FMUstate; its value is only compared with the handles
        // this instance owns.
        let reuse = unsafe { *state };
        let handle = instance.deserialize_fmu_state(data, reuse)?;
        // SAFETY: as above, writable.
        unsafe { *state = handle };
        Ok(())
    };
    unsafe { call::<S>(c, "fmi2DeSerializeFMUstate", masks::FMU_STATE, body) }
}

/// Exports the 34 FMI 2.0 co-simulation functions for the [`Slave`] type given.
#[macro_export]
macro_rules! export_fmi2 {
    ($slave:ty) => {
        /// The exported FMI 2.0 functions. They are `unsafe` C entry points: callers must pass the
        /// pointers the FMI 2.0 standard prescribes (the functions check for NULL and for instances
        /// and FMU states they did not hand out).
        #[allow(clippy::missing_safety_doc)]
        pub mod fmi2_exports {
            use super::*;
            use std::ffi::c_int;
            use $crate::fmi::ffi;
            use $crate::fmi::types::*;
            type S = $slave;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                ffi::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                ffi::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::set_debug_logging::<S>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: c_int,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { ffi::instantiate::<S>(name, kind, guid, resources, functions, visible, logging) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { ffi::free_instance::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                td: fmi2Boolean,
                tol: f64,
                start: f64,
                sd: fmi2Boolean,
                stop: f64,
            ) -> fmi2Status {
                unsafe { ffi::setup_experiment::<S>(c, td, tol, start, sd, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::enter_initialization_mode::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::exit_initialization_mode::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::terminate::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::reset::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_real::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::get_integer::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::get_boolean::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::get_string::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::set_real::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::set_integer::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::set_boolean::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::set_string::<S>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { ffi::get_fmu_state::<S>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                unsafe { ffi::set_fmu_state::<S>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { ffi::free_fmu_state::<S>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { ffi::serialized_fmu_state_size::<S>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { ffi::serialize_fmu_state::<S>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { ffi::deserialize_fmu_state::<S>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknown: *const fmi2ValueReference,
                _n_unknown: usize,
                _known: *const fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_directional_derivative::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::set_real_input_derivatives::<S>(c, vr, n, order, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_real_output_derivatives::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: f64,
                h: f64,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::do_step::<S>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::cancel_step::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: c_int,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { ffi::get_status::<S>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: c_int,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_real_status::<S>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: c_int,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::get_integer_status::<S>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: c_int,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::get_boolean_status::<S>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: c_int,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::get_string_status::<S>(c, kind, v) }
            }
        }
    };
}
