//! The FMI 2.0 C functions, generic over a [`Slave`]; [`export_fmi2!`](crate::export_fmi2) exports them
//! under their C names for one concrete model.
//!
//! Every function checks its pointers, checks the instance's state against its mask, logs what went
//! wrong through the master's logger, and runs inside `catch_unwind`: a panic never crosses the C ABI
//! (it would abort the host); it turns the instance to fmi2Fatal instead.

use super::instance::{Instance, Logger, Mask, Outcome, SavedState, State, masks};
use super::model_description::guid;
use super::types::*;
use super::{LogCategory, Slave};
use std::ffi::{CStr, CString, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// Runs `body` on the instance behind `c` if `function` is allowed now, turning errors into a status
/// and a message, and panics into fmi2Fatal.
///
/// # Safety
/// `c` must be null or a pointer returned by [`instantiate`] for the same `S` and not yet freed.
unsafe fn call<S: Slave>(
    c: fmi2Component,
    function: &str,
    mask: Mask,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> fmi2Status {
    if c.is_null() {
        return Status::Error.code();
    }
    // SAFETY: per this function's contract, c is a live Box<Instance<S>> handed out by instantiate.
    let instance = unsafe { &mut *(c as *mut Instance<S>) };
    if instance.state == State::Fatal {
        return Status::Fatal.code();
    }
    instance.logger.send(Status::Ok, LogCategory::Calls, function);
    if let Err((status, message)) = instance.allowed(function, mask) {
        instance.logger.send(status, LogCategory::Error, &message);
        return status.code();
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(())) => Status::Ok.code(),
        Ok(Err((status, message))) => {
            let category = if status >= Status::Error { LogCategory::Error } else { LogCategory::Warning };
            instance.logger.send(status, category, &message);
            status.code()
        }
        Err(panic) => {
            instance.state = State::Fatal;
            let reason = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.logger.send(
                Status::Fatal,
                LogCategory::Error,
                &format!("{function}: internal error: {reason}"),
            );
            Status::Fatal.code()
        }
    }
}

/// Runs code that has no instance to blame, catching panics.
fn guarded<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// A C string as UTF-8 (None for null or invalid UTF-8).
///
/// # Safety
/// `s` must be null or a NUL-terminated string.
unsafe fn text<'a>(s: fmi2String) -> Option<&'a str> {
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
    guarded(std::ptr::null_mut(), || {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // Copy the callbacks by value: the master's struct may not outlive this call.
        // SAFETY: non-null, and the master passes an fmi2CallbackFunctions.
        let callbacks = unsafe { *functions };
        let name = unsafe { text(instance_name) }.unwrap_or("");
        let logger = Logger {
            instance_name: CString::new(name).unwrap_or_default(),
            callbacks,
            logging_on: logging_on != FMI2_FALSE,
            enabled: None,
        };
        let fail = |message: String| {
            logger.send(Status::Error, LogCategory::Error, &message);
            std::ptr::null_mut()
        };
        if instance_name.is_null() {
            return fail("fmi2Instantiate: instanceName is NULL".into());
        }
        if fmu_type != FMI2_COSIMULATION {
            return fail(format!(
                "fmi2Instantiate: this FMU supports co-simulation only (fmuType {fmu_type})"
            ));
        }
        let expected = guid::<S>();
        match unsafe { text(fmu_guid) } {
            Some(g) if g == expected => {}
            other => return fail(format!("fmi2Instantiate: wrong GUID {other:?}, expected {expected}")),
        }
        let resources = unsafe { text(resource_location) }.and_then(resource_directory);
        match Instance::<S>::new(logger, resources) {
            Ok(instance) => Box::into_raw(Box::new(instance)) as fmi2Component,
            Err(message) => {
                // The logger moved into the failed instance; report through a copy.
                let logger = Logger {
                    instance_name: CString::new(name).unwrap_or_default(),
                    callbacks,
                    logging_on: true,
                    enabled: None,
                };
                logger.send(Status::Error, LogCategory::Error, &format!("fmi2Instantiate: {message}"));
                std::ptr::null_mut()
            }
        }
    })
}

/// fmi2FreeInstance.
///
/// # Safety
/// `c` must be null or an instance of `S` not yet freed.
pub unsafe fn free_instance<S: Slave>(c: fmi2Component) {
    guarded((), || {
        if c.is_null() {
            return;
        }
        // SAFETY: c came from Box::into_raw in instantiate.
        let instance = unsafe { Box::from_raw(c as *mut Instance<S>) };
        for state in &instance.issued_states {
            // SAFETY: every issued pointer is a live Box<SavedState<S>>.
            drop(unsafe { Box::from_raw(*state as *mut SavedState<S>) });
        }
    })
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// Pointers as the FMI standard requires.
pub unsafe fn set_debug_logging<S: Slave>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    count: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, |instance| {
            let mut enabled = std::collections::HashSet::new();
            for k in 0..count {
                if categories.is_null() {
                    return Err((Status::Error, "fmi2SetDebugLogging: categories is NULL".into()));
                }
                let name = text(*categories.add(k)).unwrap_or("");
                let category = LogCategory::ALL.into_iter().find(|c| c.name() == name).ok_or_else(|| {
                    (Status::Error, format!("fmi2SetDebugLogging: unknown log category \"{name}\""))
                })?;
                enabled.insert(category.name());
            }
            instance.logger.logging_on = logging_on != FMI2_FALSE;
            instance.logger.enabled = if count == 0 { None } else { Some(enabled) };
            Ok(())
        })
    }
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
            instance.state = State::InitializationMode;
            Ok(())
        })
    }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn exit_initialization_mode<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2ExitInitializationMode", masks::EXIT_INITIALIZATION_MODE, |instance| match instance
            .exit_initialization_mode()
        {
            Ok(()) => {
                instance.state = State::StepComplete;
                Ok(())
            }
            Err(e) => {
                instance.state = State::Error;
                Err(e)
            }
        })
    }
}

/// fmi2Terminate; lenient after an error (masters such as FMIL call it then), which returns fmi2Error
/// quietly.
///
/// # Safety
/// `c` as in [`call`].
pub unsafe fn terminate<S: Slave>(c: fmi2Component) -> fmi2Status {
    if !c.is_null() && unsafe { &*(c as *const Instance<S>) }.state == State::Error {
        return Status::Error.code();
    }
    unsafe {
        call::<S>(c, "fmi2Terminate", masks::TERMINATE, |instance| {
            instance.state = State::Terminated;
            instance.terminated = true;
            Ok(())
        })
    }
}

/// fmi2Reset: back to the state right after fmi2Instantiate, parameters at their defaults.
///
/// # Safety
/// `c` as in [`call`].
pub unsafe fn reset<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2Reset", masks::RESET, |instance| {
            instance.slave = S::instantiate(instance.resources.clone())
                .map_err(|m| (Status::Error, format!("fmi2Reset: {m}")))?;
            instance.state = State::Instantiated;
            instance.time = 0.0;
            instance.start_time = 0.0;
            instance.stop_time = None;
            instance.terminated = false;
            Ok(())
        })
    }
}

/// Pairs of (value reference, value) from C arrays; both may be null when `n` is 0.
///
/// # Safety
/// Non-null pointers must point to `n` elements.
unsafe fn arrays<'a, T>(
    vr: *const fmi2ValueReference,
    n: usize,
    values: *const T,
) -> Option<(&'a [fmi2ValueReference], &'a [T])> {
    if n == 0 {
        return Some((&[], &[]));
    }
    if vr.is_null() || values.is_null() {
        return None;
    }
    Some(unsafe { (std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(values, n)) })
}

macro_rules! setter {
    ($name:ident, $c_name:literal, $c_type:ty, $convert:expr, $method:ident) => {
        /// # Safety
        /// Pointers as the FMI standard requires (`n` elements each).
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $c_type,
        ) -> fmi2Status {
            unsafe {
                call::<S>(c, $c_name, masks::SET, |instance| {
                    let (refs, values) = arrays(vr, n, value)
                        .ok_or((Status::Error, concat!($c_name, ": NULL array").to_string()))?;
                    for (r, v) in refs.iter().zip(values) {
                        instance.$method(*r, $convert(v)?)?;
                    }
                    Ok(())
                })
            }
        }
    };
}

setter!(set_real, "fmi2SetReal", fmi2Real, |v: &f64| Ok::<f64, (Status, String)>(*v), set_real);
setter!(set_integer, "fmi2SetInteger", fmi2Integer, |v: &i32| Ok::<i32, (Status, String)>(*v), set_integer);
setter!(
    set_boolean,
    "fmi2SetBoolean",
    fmi2Boolean,
    |v: &c_int| Ok::<bool, (Status, String)>(*v != FMI2_FALSE),
    set_boolean
);
setter!(
    set_string,
    "fmi2SetString",
    fmi2String,
    |v: &fmi2String| text(*v)
        .map(str::to_owned)
        .ok_or((Status::Error, "fmi2SetString: NULL or non-UTF-8 string".to_string())),
    set_string_owned
);

impl<S: Slave> Instance<S> {
    fn set_string_owned(&mut self, vr: fmi2ValueReference, value: String) -> Outcome {
        self.set_string(vr, &value)
    }
}

macro_rules! getter {
    ($name:ident, $c_name:literal, $c_type:ty, $type_name:literal, $get:expr) => {
        /// # Safety
        /// Pointers as the FMI standard requires (`n` elements each).
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $c_type,
        ) -> fmi2Status {
            unsafe {
                call::<S>(c, $c_name, masks::GET, |instance| {
                    if n == 0 {
                        return Ok(());
                    }
                    if vr.is_null() || value.is_null() {
                        return Err((Status::Error, concat!($c_name, ": NULL array").to_string()));
                    }
                    let refs = std::slice::from_raw_parts(vr, n);
                    let out = std::slice::from_raw_parts_mut(value, n);
                    for (r, o) in refs.iter().zip(out.iter_mut()) {
                        instance.checked(*r, $type_name, false)?;
                        *o = $get(instance, *r);
                    }
                    Ok(())
                })
            }
        }
    };
}

getter!(get_real, "fmi2GetReal", fmi2Real, "Real", |i: &mut Instance<S>, r| i.slave.get_real(r));
getter!(get_integer, "fmi2GetInteger", fmi2Integer, "Integer", |i: &mut Instance<S>, r| i
    .slave
    .get_integer(r));
getter!(get_boolean, "fmi2GetBoolean", fmi2Boolean, "Boolean", |i: &mut Instance<S>, r| if i
    .slave
    .get_boolean(r)
{
    FMI2_TRUE
} else {
    FMI2_FALSE
});

/// fmi2GetString: the strings stay valid until the next call.
///
/// # Safety
/// Pointers as the FMI standard requires.
pub unsafe fn get_string<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetString", masks::GET, |instance| {
            if n == 0 {
                return Ok(());
            }
            if vr.is_null() || value.is_null() {
                return Err((Status::Error, "fmi2GetString: NULL array".into()));
            }
            let refs = std::slice::from_raw_parts(vr, n);
            let mut strings = Vec::with_capacity(n);
            for r in refs {
                instance.checked(*r, "String", false)?;
                strings
                    .push(CString::new(instance.slave.get_string(*r).replace('\0', " ")).unwrap_or_default());
            }
            let out = std::slice::from_raw_parts_mut(value, n);
            for (o, s) in out.iter_mut().zip(&strings) {
                *o = s.as_ptr();
            }
            instance.strings = strings;
            Ok(())
        })
    }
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
    Err((Status::Error, format!("{function} is not supported by this FMU")))
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_status<S: Slave>(c: fmi2Component, _kind: c_int, _value: *mut fmi2Status) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2GetStatus", masks::GET_STATUS, |_| unsupported("fmi2GetStatus")) }
}

/// fmi2GetRealStatus(fmi2LastSuccessfulTime).
///
/// # Safety
/// `value` must be null or writable.
pub unsafe fn get_real_status<S: Slave>(c: fmi2Component, kind: c_int, value: *mut f64) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetRealStatus", masks::GET_STATUS, |instance| {
            if kind != FMI2_LAST_SUCCESSFUL_TIME || value.is_null() {
                return unsupported("fmi2GetRealStatus with this status kind");
            }
            *value = instance.time;
            Ok(())
        })
    }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_integer_status<S: Slave>(c: fmi2Component, _kind: c_int, _value: *mut c_int) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetIntegerStatus", masks::GET_STATUS, |_| unsupported("fmi2GetIntegerStatus"))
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
    unsafe {
        call::<S>(c, "fmi2GetBooleanStatus", masks::GET_STATUS, |instance| {
            if kind != FMI2_TERMINATED || value.is_null() {
                return unsupported("fmi2GetBooleanStatus with this status kind");
            }
            *value = if instance.terminated { FMI2_TRUE } else { FMI2_FALSE };
            Ok(())
        })
    }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn get_string_status<S: Slave>(
    c: fmi2Component,
    _kind: c_int,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe { call::<S>(c, "fmi2GetStringStatus", masks::GET_STATUS, |_| unsupported("fmi2GetStringStatus")) }
}

/// # Safety
/// `c` as in [`call`].
pub unsafe fn set_real_input_derivatives<S: Slave>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2SetRealInputDerivatives", masks::SET_INPUT_DERIVATIVES, |_| {
            unsupported("fmi2SetRealInputDerivatives (canInterpolateInputs is false)")
        })
    }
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

/// Whether `state` is an FMU state this instance handed out and has not freed.
fn issued<S: Slave>(instance: &Instance<S>, state: fmi2FMUstate) -> bool {
    !state.is_null() && instance.issued_states.contains(&(state as usize))
}

/// fmi2GetFMUstate: reuses `*state` when it is one of ours (as the standard asks).
///
/// # Safety
/// `state` must be null or point to an fmi2FMUstate.
pub unsafe fn get_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2GetFMUstate", masks::FMU_STATE, |instance| {
            if state.is_null() {
                return Err((Status::Error, "fmi2GetFMUstate: FMUstate is NULL".into()));
            }
            let saved = instance.save();
            if issued(instance, *state) {
                *(*state as *mut SavedState<S>) = saved;
            } else {
                let pointer = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
                instance.issued_states.insert(pointer as usize);
                *state = pointer;
            }
            Ok(())
        })
    }
}

/// # Safety
/// `state` is checked against the states handed out before it is used.
pub unsafe fn set_fmu_state<S: Slave>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2SetFMUstate", masks::FMU_STATE, |instance| {
            if !issued(instance, state) {
                return Err((Status::Error, "fmi2SetFMUstate: not an FMU state of this instance".into()));
            }
            let saved = &*(state as *const SavedState<S>);
            // restore() borrows the instance mutably and the saved state immutably: clone the latter.
            let copy = SavedState::<S> { state: saved.state, time: saved.time, model: saved.model.clone() };
            instance.restore(&copy)
        })
    }
}

/// fmi2FreeFMUstate. Some masters pass the state itself instead of its address; that is accepted
/// too (the pointer is recognised among the issued ones, never dereferenced blindly).
///
/// # Safety
/// `state` must be null or point to readable memory of pointer size.
pub unsafe fn free_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2FreeFMUstate", masks::FMU_STATE, |instance| {
            if state.is_null() {
                return Ok(());
            }
            let direct = state as fmi2FMUstate;
            let pointer = if issued(instance, direct) {
                direct
            } else if (*state).is_null() {
                return Ok(());
            } else if issued(instance, *state) {
                let p = *state;
                *state = std::ptr::null_mut();
                p
            } else {
                return Err((Status::Error, "fmi2FreeFMUstate: not an FMU state of this instance".into()));
            };
            instance.issued_states.remove(&(pointer as usize));
            drop(Box::from_raw(pointer as *mut SavedState<S>));
            Ok(())
        })
    }
}

/// # Safety
/// `size` must be null or writable.
pub unsafe fn serialized_fmu_state_size<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2SerializedFMUstateSize", masks::FMU_STATE, |instance| {
            if !issued(instance, state) || size.is_null() {
                return Err((Status::Error, "fmi2SerializedFMUstateSize: unknown state or NULL size".into()));
            }
            *size = Instance::<S>::serialize(&*(state as *const SavedState<S>)).len();
            Ok(())
        })
    }
}

/// # Safety
/// `bytes` must be null or writable for `size` bytes.
pub unsafe fn serialize_fmu_state<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2SerializeFMUstate", masks::FMU_STATE, |instance| {
            if !issued(instance, state) || bytes.is_null() {
                return Err((Status::Error, "fmi2SerializeFMUstate: unknown state or NULL buffer".into()));
            }
            let data = Instance::<S>::serialize(&*(state as *const SavedState<S>));
            if data.len() != size {
                return Err((
                    Status::Error,
                    format!("fmi2SerializeFMUstate: buffer of {size} bytes, the state has {}", data.len()),
                ));
            }
            std::ptr::copy_nonoverlapping(data.as_ptr() as *const c_char, bytes, size);
            Ok(())
        })
    }
}

/// # Safety
/// `bytes` must be readable for `size` bytes; `state` null or pointing to an fmi2FMUstate.
pub unsafe fn deserialize_fmu_state<S: Slave>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call::<S>(c, "fmi2DeSerializeFMUstate", masks::FMU_STATE, |instance| {
            if bytes.is_null() || state.is_null() {
                return Err((Status::Error, "fmi2DeSerializeFMUstate: NULL argument".into()));
            }
            let data = std::slice::from_raw_parts(bytes as *const u8, size);
            let saved = Instance::<S>::deserialize(data)
                .map_err(|m| (Status::Error, format!("fmi2DeSerializeFMUstate: {m}")))?;
            if issued(instance, *state) {
                *(*state as *mut SavedState<S>) = saved;
            } else {
                let pointer = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
                instance.issued_states.insert(pointer as usize);
                *state = pointer;
            }
            Ok(())
        })
    }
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
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::set_real_input_derivatives::<S>(c) }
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
