//! What real masters and careless users do to the FMU, through its C functions: speeds and
//! parameters at the ends of their advertised ranges and beyond, a response that leaves the model, a
//! state freed twice, and the outputs at the start. (The cases that could hang or need a real logger
//! run through fmpy in tests/fmu/test_hardening.py.)

mod c_abi;

use c_abi::*;
use rubsim::config::limits::MAX_SPEED_RAD_S;
use rubsim::fmi::types::*;
use rubsim::fmi2_exports::*;
use rubsim::fmu::variables::*;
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
    // 1e6 rad/s (ten million rpm) used to run and report a 31 mm orbit in a 0.12 mm clearance.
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
        // Many states saved and freed: the handles stay recognisable, the memory bounded.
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
    // What MAX_SUBSTEPS allows still runs: 2 s in one DoStep is 1e5 internal steps.
    start(c, None);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.2, 0) }, OK);
    unsafe { fmi2FreeInstance(c) };
}
