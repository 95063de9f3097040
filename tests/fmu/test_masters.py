"""The FMU through real FMI masters: fmpy 0.3.32 and libcosimpy 0.0.6 (each call in a subprocess)."""

import math

import numpy as np

RPM = 2.0 * math.pi / 60.0
ERROR = 3


def test_fmpy_validate_finds_no_problems(master):
    assert master("validate").value == []


def test_fmpy_run_up_and_libcosimpy_agree(master):
    stop, step = 0.3, 1e-4
    fmpy = master("fmpy_run_up", stop, step).value
    time = np.array(fmpy["time"])
    assert len(time) == round(stop / step) + 1
    assert abs(time[-1] - stop) < 1e-12
    # The input table ramps 3000 -> 7000 rpm; fmpy sets the value interpolated at t before the step
    # from t and holds it over the step (the row at t + h shows it), so the LPR angle is the
    # rectangle-rule integral of the held speeds.
    speeds = np.array(fmpy["lpr_speed"])
    held = 3000 * RPM + (7000 - 3000) * RPM * time[:-1] / stop
    assert np.allclose(speeds[1:], held, rtol=1e-12)
    expected_angle = np.concatenate([[0.0], np.cumsum(held * step)])
    assert np.allclose(fmpy["lpr_angle"], expected_angle, rtol=1e-9, atol=1e-9)
    assert np.allclose(fmpy["hpr_angle"], -1.2 * expected_angle, rtol=1e-9, atol=1e-9)
    for name in ["D4_x", "D4_y", "D4_theta_z", "rub_normal_force", "rub_radial_displacement"]:
        assert np.all(np.isfinite(fmpy[name])), name
    assert max(fmpy["D4_x"]) > 1e-6, "the disk responds to its unbalance"

    cosim = master("libcosim_run_up", stop, step).value
    assert len(cosim) == len(time) - 1
    for row, k in zip(cosim, range(1, len(time))):
        assert abs(row["time"] - time[k]) < 1e-9
        for name in ["D4_x", "D4_y", "D4_theta_z", "rub_normal_force", "rub_radial_displacement", "lpr_angle"]:
            a, b = row[name], fmpy[name][k]
            assert abs(a - b) <= 1e-6 * max(abs(b), 1e-9) + 1e-15, f"{name} at {time[k]}: libcosim {a} vs fmpy {b}"


def test_fmpy_input_derivatives_ramp_the_speed_within_each_step(master):
    # With set_input_derivatives fmpy also sends the table's slope at each communication point
    # (canInterpolateInputs): the FMU ramps the speed over the step instead of holding it, so the
    # LPR angle is the exact integral of the linear run-up, not the rectangle rule of the held speeds.
    stop, step = 0.3, 1e-4
    ramped = master("fmpy_run_up_with_derivatives", stop, step).value
    time = np.array(ramped["time"])
    assert len(time) == round(stop / step) + 1
    slope = (7000 - 3000) * RPM / stop
    exact = 3000 * RPM * time + 0.5 * slope * time**2
    assert np.allclose(ramped["lpr_angle"], exact, rtol=1e-9, atol=1e-9)
    assert np.allclose(ramped["hpr_angle"], -1.2 * exact, rtol=1e-9, atol=1e-9)
    held = master("fmpy_run_up", stop, step).value
    # The held speeds lag the ramp by half a step on average: the angles part by about slope h t / 2.
    lag = np.array(held["lpr_angle"]) - exact
    assert abs(lag[-1] + 0.5 * slope * step * stop) < 1e-3 * slope * step * stop
    for name in ["D4_x", "D4_y", "rub_normal_force"]:
        assert np.all(np.isfinite(ramped[name])), name


def test_the_reduced_order_model_is_a_parameter_fmpy_sets(master):
    # The same run-up on the full and on the Craig–Bampton model (reduced_order_model = true as a
    # start value): the disk orbit and the rub gap agree to a fraction of their size.
    stop, step = 0.3, 1e-4
    full = master("fmpy_run_up", stop, step).value
    reduced = master("fmpy_run_up", stop, step, True).value
    for name in ["D4_x", "D4_y", "rub_radial_displacement"]:
        a, b = np.array(full[name]), np.array(reduced[name])
        size = np.max(np.abs(a))
        assert size > 1e-6, name
        assert np.max(np.abs(a - b)) < 1e-2 * size, f"{name}: {np.max(np.abs(a - b))} of {size}"


def test_bad_calls_return_fmi2error_and_log_why(master):
    outcome = master("fmpy_log_of_bad_calls")
    bad = ["doStep before init", "NaN input", "friction out of range", "h = 0", "h < 0", "wrong communication point"]
    expected = {name: ERROR for name in bad}
    # After an fmi2Error the instance is in the Error state: a step is an illegal call sequence.
    expected.update({name + ": then": ERROR for name in bad})
    expected["good step"] = "ok"
    assert outcome.value == expected
    log = outcome.stdout
    assert "called in state Error" in log
    assert "illegal call sequence" in log
    assert "lpr_speed must be finite" in log
    assert "friction_coefficient = 5 is out of its range" in log
    assert "step size must be positive" in log
    assert "communication point 0.3 is not the FMU's time 0" in log


def test_out_of_range_start_value_is_reported_through_the_logger(master):
    outcome = master("fmpy_messages", 0.01).value
    assert outcome["raised"]
    assert any("time_step" in " ".join(m) and "out of its range" in " ".join(m) for m in outcome["messages"]), outcome


def test_state_save_restore_and_serialization_replay_bit_for_bit(master):
    outcome = master("state_replay", 0.02, 0.04).value
    assert len(outcome["first"]) == 40
    assert outcome["first"] == outcome["second"], "fmi2SetFMUstate replay"
    assert outcome["first"] == outcome["third"], "replay from the serialized state in another instance"
    assert outcome["bytes"] > 1000


def test_reset_returns_to_the_instantiated_defaults(master):
    outcome = master("reset_restores_defaults").value
    friction, speed, angle = outcome["before"]
    assert friction == 0.3 and speed == 400.0 and angle > 0.0
    friction, speed, angle = outcome["after"]
    assert friction == 0.1 and abs(speed - 5600 * RPM) < 1e-9 and angle == 0.0


def test_wrong_guid_is_refused(master):
    outcome = master("wrong_guid")
    assert outcome.value != "instantiated"
    assert "wrong GUID" in outcome.stdout


def test_fifty_load_unload_cycles_leave_nothing_behind(master):
    outcome = master("load_unload", 50).value
    assert outcome["mapped"] == [], "the library must unmap at dlclose (no threads, no TLS destructors)"
    assert outcome["threads"] == outcome["baseline_threads"], "no thread left by the FMU"
    assert outcome["python_threads"] == 1


def test_two_instances_at_once(master):
    for threaded in (False, True):
        outcome = master("two_instances", threaded).value
        assert outcome["pair"][0] == outcome["lone"][0]
        assert outcome["pair"][1] == outcome["lone"][1]
        assert outcome["lone"][0] != outcome["lone"][1]
