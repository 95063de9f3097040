"""FMUs generated for other rotors than the default (tests/data/single_stator.toml: one rotor, a
rotor-stator seal on a flexible casing ring; tests/data/dual_two_rubs.toml: an inter-shaft bearing and
two rub sections; the examples rotors/engine.toml and rotors/single_seal.toml) through fmpy and
libcosimpy: their model descriptions are the rotor's and valid,
they ship the rotor file, their outputs are readable and physical, their parameters settable, both
masters agree, and a rotor file of another layout is refused with the difference in the log."""

import math

import numpy as np

from conftest import GENERATED, REPOSITORY

RPM = 2.0 * math.pi / 60.0


def test_a_generated_fmu_validates_and_ships_its_rotor_file(generated):
    for name, run in generated.items():
        assert run("validate").value == [], name
        contents = run("contents").value
        assert contents["rotor_file"] == f"{name}.toml"
        assert contents["resources"] == {f"resources/{name}.toml": GENERATED[name].read_text()}
    names = generated["single_stator"]("contents").value["names"]
    for expected in ["seal_normal_force", "seal_lpr_torque", "seal_casing_x", "unbalance_fan", "clearance", "front_force_x", "rear-pedestal_force_y"]:
        assert expected in names
    for absent in ["hpr_speed", "speed_ratio", "hpr_angle", "coating_modulus", "D1_x", "rub_normal_force"]:
        assert absent not in names
    names = generated["dual_two_rubs"]("contents").value["names"]
    for expected in ["rub1_clearance", "rub2_clearance", "rub2_hpr_x", "IS_force_x", "unbalance_lpr-disk1", "hpr_angle"]:
        assert expected in names


def compare_masters(fmpy, cosim, names):
    """libcosim's rows (after each step) against fmpy's (the outputs at t0 first), to 1e-6."""
    assert cosim["stepped"] == len(fmpy["time"]) - 1
    for k, row in enumerate(cosim["rows"], start=1):
        assert abs(row["time"] - fmpy["time"][k]) < 1e-9
        for name in names:
            a, b = row[name], fmpy[name][k]
            assert abs(a - b) <= 1e-6 * max(abs(b), 1e-9) + 1e-15, f"{name} at {row['time']}: libcosim {a} vs fmpy {b}"


def test_the_single_rotor_rubs_its_seal_through_fmpy_and_libcosimpy(generated):
    # At 5600 rpm, the default speed, the seal touches once its clearance is set to 50 µm.
    run = generated["single_stator"]
    start = {"clearance": 5e-5, "unbalance_fan": 2.5e-4}
    reals = ["hub_x", "hub_y", "front_force_x", "front_force_y", "seal_normal_force", "seal_lpr_torque", "seal_casing_x", "lpr_angle"]
    stop, step = 0.15, 1e-3
    fmpy = run("fmpy_run", stop, step, start, reals + ["seal_contact", "seal_state", "clearance"]).value
    assert fmpy["clearance"][-1] == 5e-5
    assert any(fmpy["seal_contact"]) and max(fmpy["seal_state"]) >= 1
    assert max(fmpy["seal_normal_force"]) > 10.0
    assert max(fmpy["seal_lpr_torque"]) <= 0.0 < -min(fmpy["seal_lpr_torque"]), "the friction brakes the LPR"
    assert max(np.abs(fmpy["seal_casing_x"])) > 1e-6, "the casing ring moves"
    # The front bearing is undamped: f = -K u at the hub, K = [[8e6, 1e6], [1e6, 6e6]] N/m.
    x, y = np.array(fmpy["hub_x"]), np.array(fmpy["hub_y"])
    fx, fy = np.array(fmpy["front_force_x"]), np.array(fmpy["front_force_y"])
    scale = max(np.max(np.abs(fx)), np.max(np.abs(fy)))
    assert scale > 1.0
    assert np.max(np.abs(fx + 8e6 * x + 1e6 * y)) <= 1e-9 * scale
    assert np.max(np.abs(fy + 1e6 * x + 6e6 * y)) <= 1e-9 * scale
    expected_angle = 5600 * RPM * np.array(fmpy["time"])
    assert np.allclose(fmpy["lpr_angle"], expected_angle, rtol=1e-12, atol=1e-12)
    cosim = run("libcosim_run", stop, step, start, reals).value
    compare_masters(fmpy, cosim, reals)


def test_of_two_rub_sections_only_the_one_in_reach_rubs_through_both_masters(generated):
    run = generated["dual_two_rubs"]
    start = {"rub2_clearance": 1.5e-3, "unbalance_lpr-disk1": 1.2e-4}
    reals = ["rub1_normal_force", "rub2_normal_force", "rub2_penetration", "IS_force_x", "B2_force_y", "lpr_angle", "hpr_angle"]
    stop, step = 0.2, 1e-3
    fmpy = run("fmpy_run", stop, step, start, reals + ["rub1_state", "rub2_state", "rub2_clearance", "unbalance_lpr-disk1"]).value
    assert fmpy["rub2_clearance"][-1] == 1.5e-3 and fmpy["unbalance_lpr-disk1"][-1] == 1.2e-4
    assert max(fmpy["rub1_normal_force"]) > 1.0 and max(fmpy["rub1_state"]) >= 1
    assert max(fmpy["rub2_normal_force"]) == 0.0 and max(fmpy["rub2_state"]) == 0
    assert max(fmpy["rub2_penetration"]) < -1e-3
    assert max(np.abs(fmpy["IS_force_x"])) > 1.0, "the inter-shaft bearing carries load"
    assert np.allclose(fmpy["hpr_angle"], -1.2 * np.array(fmpy["lpr_angle"]), rtol=1e-12, atol=1e-12)
    cosim = run("libcosim_run", stop, step, start, reals).value
    compare_masters(fmpy, cosim, reals)


def test_a_rotor_file_of_another_layout_is_refused_and_the_log_says_why(generated):
    default = str(REPOSITORY / "rotors" / "default.toml")
    outcome = generated["single_stator"]("fmpy_refused", {"rotor_file": default}).value
    assert outcome["raised"]
    log = outcome["log"]
    assert "does not fit this FMU's variables" in log, log
    assert "rotors: the rotor file has two (LPR and HPR), the FMU's variables are of one (LPR)" in log, log
    assert "disks: the rotor file lacks hub, fan, turbine and has D1, D2, D3, D4" in log, log
    single = str(REPOSITORY / "tests" / "data" / "single_stator.toml")
    outcome = generated["dual_two_rubs"]("fmpy_refused", {"rotor_file": single}).value
    assert outcome["raised"] and "rub sections: the rotor file lacks rub1" in outcome["log"], outcome["log"]
    # libcosim initializes at its first step; libcosimpy 0.0.6 does not catch the error it raises on
    # the FMU's fmi2Error there, so the process ends (std::terminate), after logging the FMU's message.
    cosim = generated["dual_two_rubs"]("libcosim_run", 0.01, 1e-3, {"rotor_file": single}, ["rub1_normal_force"], clean=False)
    assert cosim.returncode != 0 and cosim.value is None
    assert "fmi2ExitInitializationMode: rotor file" in cosim.stderr and "does not fit this FMU's variables" in cosim.stderr


def test_the_example_engine_runs_through_fmpy_and_libcosimpy(generated):
    # rotors/engine.toml at its default 5600 rpm: the seal between the spools and the HP turbine tips
    # against their casing, the fan bearing's squeeze-film damper, the rear frame's pedestal.
    run = generated["engine"]
    reals = [
        "fan_x", "hpt_x", "seal_normal_force", "tip_normal_force", "tip_casing_x", "fan_bearing_force_x",
        "fan_bearing-damper_force_x", "fan_bearing-damper_force_y", "lpt_bearing-pedestal_force_y",
        "inter_shaft_force_x", "hpr_angle",
    ]
    stop, step = 0.1, 1e-3
    fmpy = run("fmpy_run", stop, step, {}, reals + ["seal_state", "tip_state"]).value
    for name in reals:
        assert np.all(np.isfinite(fmpy[name])), name
    for name in ["fan_bearing-damper_force_x", "lpt_bearing-pedestal_force_y", "inter_shaft_force_x"]:
        assert max(np.abs(fmpy[name])) > 1.0, f"{name} carries load"
    cosim = run("libcosim_run", stop, step, {}, reals).value
    compare_masters(fmpy, cosim, reals)


def test_the_example_single_seal_rotor_sets_and_reads_its_parameters_through_fmpy_and_libcosimpy(generated):
    run = generated["single_seal"]
    start = {"clearance": 1e-4, "coating_modulus": 8e9, "unbalance_turbine": 3e-4}
    outputs = ["clearance", "coating_modulus", "unbalance_turbine", "seal_normal_force", "front_force_x", "turbine_x"]
    fmpy = run("fmpy_run", 0.05, 1e-3, start, outputs).value
    assert [fmpy[name][-1] for name in start] == list(start.values())
    assert max(np.abs(fmpy["front_force_x"])) > 1.0 and max(np.abs(fmpy["turbine_x"])) > 1e-7
    reals = ["seal_normal_force", "front_force_x", "turbine_x"]
    cosim = run("libcosim_run", 0.05, 1e-3, start, reals).value
    compare_masters(fmpy, cosim, reals)
