//! What real masters and careless users do to the FMU, through its C functions: speeds and
//! parameters at the ends of their advertised ranges and beyond, a response that leaves the model, a
//! state freed twice, states saved and restored at every step, and the outputs at the start. (The
//! cases that could hang or need a real logger run through fmpy in tests/fmu/test_adversary.py.)

mod c_abi;

use c_abi::*;
use rubsim::config::limits::MAX_SPEED_RAD_S;
use rubsim::fmi::types::*;
use rubsim::fmi2_exports::*;
use rubsim::fmu::vr::*;
use std::ptr::null_mut;

/// Steps of `h` until one does not return fmi2OK or `steps` are done; the status and the time
/// reached.
fn step_until_trouble(c: fmi2Component, h: f64, steps: usize) -> (fmi2Status, f64) {
    for k in 0..steps {
        let status = unsafe { fmi2DoStep(c, k as f64 * h, h, 0) };
        if status != OK {
            return (status, k as f64 * h);
        }
    }
    (OK, steps as f64 * h)
}

#[test]
fn the_speed_inputs_have_a_physical_range() {
    // 1e6 rad/s is ten million rpm: no rotor, and no orbit the 0.12 mm clearance could hold.
    let c = instantiate();
    expect_error_and_reset(c, set_real(c, LPR_SPEED, 1e6), "lpr_speed = 1e6 rad/s");
    expect_error_and_reset(c, set_real(c, HPR_SPEED, -2.0 * MAX_SPEED_RAD_S), "hpr_speed beyond the range");
    // Within the input's range, the HPR following at the ratio −1.2 would exceed it: refused at
    // initialization, with the reason.
    assert_eq!(set_real(c, LPR_SPEED, 0.9 * MAX_SPEED_RAD_S), OK);
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        expect_error_and_reset(c, fmi2ExitInitializationMode(c), "the HPR beyond the range");
    }
    // At the largest speed the model accepts the rotor runs far above its critical speeds and
    // self-centres: a sound, finite response.
    assert_eq!(set_real(c, LPR_SPEED, 0.8 * MAX_SPEED_RAD_S), OK);
    start(c, None);
    assert_eq!(step_until_trouble(c, 1e-3, 50).0, OK);
    assert!(outputs(c).iter().all(|v| v.is_finite()));
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_response_that_leaves_the_contact_law_ends_the_simulation_with_discard() {
    // μ = 2 drives the rub into a friction-driven backward whirl that rolls the seal in the bore,
    // millimetres deep: the step that would penetrate beyond the contact law's 1 mm is retried in
    // shorter pieces, then the simulation ends there (fmi2Discard, fmi2Terminated true,
    // fmi2LastSuccessfulTime where it stopped), the outputs there valid and within the law.
    let c = instantiate();
    assert_eq!(set_real(c, FRICTION, 2.0), OK);
    start(c, None);
    let mut before: fmi2FMUstate = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(c, &mut before), OK) };
    let (status, from) = step_until_trouble(c, 1e-3, 200);
    assert_eq!(status, DISCARD);
    let (mut last, mut terminated) = (f64::NAN, FMI2_FALSE);
    unsafe {
        assert_eq!(fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut last), OK);
        assert_eq!(fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut terminated), OK);
    }
    assert_eq!(terminated, FMI2_TRUE);
    assert!(
        last >= from && last < from + 1e-3,
        "stopped within the failing step: {last} in [{from}, {})",
        from + 1e-3
    );
    let penetration = get_real(c, RUB_PENETRATION);
    assert!(penetration > 0.0 && penetration <= 1e-3, "in contact, within the law: {penetration}");
    assert!(outputs(c).iter().all(|v| v.is_finite()));
    unsafe {
        assert_eq!(fmi2DoStep(c, last, 1e-3, 0), ERROR, "no step after the end");
        // The master may roll back to a saved state and go on from there.
        assert_eq!(fmi2SetFMUstate(c, before), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut before), OK);
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn every_clearance_of_the_advertised_range_initializes() {
    // The seal follows the clearance inside the HPR bore: from 0.1 µm up to the 10 mm that leaves the
    // seal on the LPR shaft.
    for clearance in [1e-7, 1.2e-4, 5e-4, 1e-3, 1e-2] {
        let c = instantiate();
        assert_eq!(set_real(c, CLEARANCE, clearance), OK);
        start(c, None);
        assert_eq!(get_real(c, CLEARANCE), clearance);
        assert_eq!(get_real(c, RUB_PENETRATION), -clearance, "open clearance at rest");
        assert_eq!(step_until_trouble(c, 1e-3, 20).0, OK, "clearance {clearance}");
        unsafe { fmi2FreeInstance(c) };
    }
}

#[test]
fn at_the_start_time_the_clearance_is_open() {
    let c = instantiate();
    start(c, None);
    assert_eq!(get_real(c, RUB_PENETRATION), -1.2e-4);
    assert_eq!(get_real(c, RUB_RADIAL_DISPLACEMENT), 0.0);
    assert_eq!(get_real(c, RUB_NORMAL_FORCE), 0.0);
    let mut contact = FMI2_TRUE;
    unsafe {
        assert_eq!(fmi2GetBoolean(c, &RUB_CONTACT, 1, &mut contact), OK);
        fmi2FreeInstance(c);
    }
    assert_eq!(contact, FMI2_FALSE);
}

#[test]
fn a_state_freed_twice_by_handle_is_recognised_without_reading_it() {
    // fmusim 0.0.39 passes the FMU state itself, not its address, to fmi2FreeFMUstate, and frees it
    // twice. The second call must be recognised from the address alone (the first freed what it
    // points to).
    let c = instantiate();
    start(c, None);
    unsafe {
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        let as_handle = state as *mut fmi2FMUstate;
        assert_eq!(fmi2FreeFMUstate(c, as_handle), OK);
        assert_eq!(fmi2FreeFMUstate(c, as_handle), OK, "the second free of the same handle");
        assert_eq!(fmi2SetFMUstate(c, state), ERROR, "a freed state cannot be restored");
        assert_eq!(fmi2Reset(c), OK);
        // The standard's way, twice: the master's variable is cleared by the first call.
        start(c, None);
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        // Many states saved and freed twice: every handle stays recognisable.
        for _ in 0..1000 {
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut s), OK);
            let h = s as *mut fmi2FMUstate;
            assert_eq!(fmi2FreeFMUstate(c, h), OK);
            assert_eq!(fmi2FreeFMUstate(c, h), OK);
        }
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_long_communication_step_is_refused_at_once() {
    // 1e9 s in steps of 2e-5 s would be 5e13 internal steps.
    let c = instantiate();
    start(c, None);
    let started = std::time::Instant::now();
    expect_error_and_reset(c, unsafe { fmi2DoStep(c, 0.0, 1e9, 0) }, "DoStep(0, 1e9)");
    assert!(started.elapsed().as_secs_f64() < 1.0);
    // What MAX_SUBSTEPS allows still runs: 0.2 s in one DoStep is 1e4 internal steps.
    start(c, None);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.2, 0) }, OK);
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn states_saved_and_restored_at_every_step_are_taken_back() {
    // fmusim adds h to its clock (t += h), fmpy computes t = k h; either way, with a time_step that
    // does not divide h, a state saved after any step restores (directly, and every tenth step
    // through its serialized bytes) and the run goes on as if nothing happened.
    let h = 1e-4;
    let reference = {
        let c = instantiate();
        assert_eq!(set_real(c, TIME_STEP, 3e-5), OK);
        start(c, None);
        let out = run(c, 0.0, h, 150);
        unsafe { fmi2FreeInstance(c) };
        out
    };
    for accumulate in [true, false] {
        let c = instantiate();
        assert_eq!(set_real(c, TIME_STEP, 3e-5), OK);
        start(c, None);
        let mut t = 0.0;
        for (k, expected) in reference.iter().enumerate() {
            unsafe {
                let mut state: fmi2FMUstate = null_mut();
                assert_eq!(fmi2GetFMUstate(c, &mut state), OK, "save at step {k}");
                if k % 10 == 0 {
                    let mut size = 0;
                    assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
                    let mut bytes = vec![0 as fmi2Byte; size];
                    assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size), OK);
                    assert_eq!(fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut state), OK, "step {k}");
                }
                assert_eq!(
                    fmi2SetFMUstate(c, state),
                    OK,
                    "restore at step {k} (accumulated clock: {accumulate})"
                );
                assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
                assert_eq!(fmi2DoStep(c, t, h, 0), OK, "step {k}");
            }
            t = if accumulate { t + h } else { (k + 1) as f64 * h };
            if !accumulate {
                assert_eq!(&outputs(c), expected, "step {k}");
            }
        }
        unsafe { fmi2FreeInstance(c) };
    }
}

#[test]
fn a_status_the_fmu_does_not_keep_is_discard_and_harmless() {
    // FMI 2.0, section 2.1.3: a co-simulation slave "not able to return the required status
    // information" returns fmi2Discard; the instance steps on.
    let c = instantiate();
    start(c, None);
    unsafe {
        let mut status = 0;
        assert_eq!(fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut status), DISCARD);
        let mut real = 0.0;
        assert_eq!(fmi2GetRealStatus(c, FMI2_DO_STEP_STATUS, &mut real), DISCARD);
        assert_eq!(fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut real), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), OK, "still stepping");
        fmi2FreeInstance(c);
    }
}

fn set_derivative(c: fmi2Component, vr: fmi2ValueReference, order: i32, value: f64) -> fmi2Status {
    unsafe { fmi2SetRealInputDerivatives(c, &vr, 1, &order, &value) }
}

#[test]
fn an_input_derivative_ramps_the_speed_from_where_it_was_set() {
    // canInterpolateInputs: a first derivative makes the input a ramp from its value at the time it
    // was set, and the LPR angle is the ramp's exact integral. A master may set the value and the
    // derivative at every communication point, in either order, or once: the same ramp.
    let (speed, rate, h) = (500.0, 2000.0, 1e-3);
    let t = 3.0 * h;
    let ramped = speed * t + 0.5 * rate * t * t;
    for way in ["value then derivative at every point", "derivative then value at every point", "once"] {
        let c = instantiate();
        assert_eq!(set_real(c, LPR_SPEED, speed), OK);
        start(c, None);
        for k in 0..3 {
            let tc = k as f64 * h;
            match way {
                "once" if k > 0 => {}
                "derivative then value at every point" => {
                    assert_eq!(set_derivative(c, LPR_SPEED, 1, rate), OK);
                    assert_eq!(set_real(c, LPR_SPEED, speed + rate * tc), OK);
                }
                _ => {
                    assert_eq!(set_real(c, LPR_SPEED, speed + rate * tc), OK);
                    assert_eq!(set_derivative(c, LPR_SPEED, 1, rate), OK);
                }
            }
            unsafe { assert_eq!(fmi2DoStep(c, tc, h, 0), OK) };
        }
        let angle = get_real(c, LPR_ANGLE);
        assert!((angle - ramped).abs() < 1e-12 * ramped, "{way}: {angle} vs {ramped}");
        unsafe { fmi2FreeInstance(c) };
    }

    // A rate of 0 holds the input again, at its value.
    let c = instantiate();
    assert_eq!(set_real(c, LPR_SPEED, speed), OK);
    start(c, None);
    assert_eq!(set_derivative(c, LPR_SPEED, 1, rate), OK);
    unsafe { assert_eq!(fmi2DoStep(c, 0.0, h, 0), OK) };
    assert_eq!(set_real(c, LPR_SPEED, speed + rate * h), OK);
    assert_eq!(set_derivative(c, LPR_SPEED, 1, 0.0), OK);
    unsafe { assert_eq!(fmi2DoStep(c, h, h, 0), OK) };
    let held = speed * h + 0.5 * rate * h * h + (speed + rate * h) * h;
    assert!((get_real(c, LPR_ANGLE) - held).abs() < 1e-12 * held, "{} vs {held}", get_real(c, LPR_ANGLE));

    // Order 2 and above are accepted and ignored, with a warning; the rest is refused.
    assert_eq!(set_derivative(c, LPR_SPEED, 2, 1.0), 1, "fmi2Warning");
    expect_error_and_reset(c, set_derivative(c, LPR_SPEED, 0, 1.0), "order 0");
    expect_error_and_reset(c, set_derivative(c, LPR_SPEED, 1, f64::NAN), "a NaN derivative");
    expect_error_and_reset(c, set_derivative(c, LPR_ANGLE, 1, 1.0), "the derivative of an output");
    // A ramp that would leave the speed range within the step is refused at the step.
    assert_eq!(set_real(c, LPR_SPEED, 0.8 * MAX_SPEED_RAD_S), OK);
    start(c, None);
    assert_eq!(set_derivative(c, LPR_SPEED, 1, MAX_SPEED_RAD_S), OK);
    expect_error_and_reset(c, unsafe { fmi2DoStep(c, 0.0, 0.5, 0) }, "a ramp beyond the speed range");
    unsafe { fmi2FreeInstance(c) };
}
