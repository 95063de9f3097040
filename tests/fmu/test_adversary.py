"""The FMU against careless masters and users (issue 10): each scenario in a subprocess with a
timeout, so that a hang or a crash fails the test instead of the suite."""

import os
from pathlib import Path

import pytest

ERROR, DISCARD = 3, 2


def test_a_rotor_file_in_the_working_directory_does_not_replace_the_fmus(adversary, tmp_path):
    (tmp_path / "default.toml").write_text("speed_ratio = 0.5\n")
    outcome = adversary("rotor_file_in_the_working_directory", cwd=tmp_path, timeout=120).value
    assert outcome["status"] == 0
    assert outcome["speed_ratio"] == -1.2
    assert "rotor file: " in outcome["log"] and "resources/default.toml" in outcome["log"], outcome["log"]


@pytest.mark.parametrize(
    "target, replacement",
    [
        ("time_step", 0.0),
        ("time_step", 1e-300),
        ("time_step", "nan"),
        ("time_step", -1e-5),
        ("rub_window", "nan"),
        ("time", "nan"),
        ("time", "inf"),
    ],
)
def test_a_doctored_saved_state_is_refused_like_a_setter_would_refuse_it(adversary, target, replacement):
    outcome = adversary("doctored_state", target, replacement, timeout=120).value
    refused = outcome["deserialize"] == ERROR or outcome.get("restore") == ERROR
    assert refused, outcome
    if target == "time":
        assert "saved clock is not valid" in outcome["log"], outcome["log"]
    else:
        assert f"{target} " in outcome["log"] and ("out of its range" in outcome["log"] or "must be finite" in outcome["log"]), outcome["log"]


def test_an_endless_communication_step_is_refused_at_once(adversary):
    outcome = adversary("endless_communication_step", 1e9, timeout=60).value
    assert outcome["status"] == ERROR
    assert "internal steps" in outcome["log"] and "take shorter communication steps" in outcome["log"], outcome["log"]


@pytest.mark.parametrize("kind", ["fifo", "/dev/zero", "directory"])
def test_a_rotor_file_that_is_not_a_regular_file_is_refused_at_once(adversary, tmp_path, kind):
    if kind == "fifo":
        path = tmp_path / "rotor.toml"
        os.mkfifo(path)
    elif kind == "directory":
        path = tmp_path
    else:
        path = kind
    outcome = adversary("rotor_file_that_is_not_a_file", str(path), timeout=60).value
    assert outcome["status"] == ERROR
    assert "not a regular file" in outcome["log"], outcome["log"]


def test_a_simulation_that_cannot_go_on_ends_gracefully_where_it_got(adversary):
    outcome = adversary("simulation_that_cannot_go_on", 0.2, timeout=120).value
    time = outcome["time"]
    # fmpy stops at fmi2LastSuccessfulTime, well before the stop time, after the rub began.
    assert 0.02 < time[-1] < 0.2, time[-1]
    assert max(outcome["penetration"]) > 0.0
    assert "the simulation ends at t = " in outcome["log"], outcome["log"]
    assert "a smaller time_step will not help" in outcome["log"], outcome["log"]


def test_internal_steps_that_fail_are_retried_in_shorter_pieces(adversary, tmp_path):
    # With at most 4 Newton iterations, a few internal steps of 2e-4 s in the rub need more and fail;
    # their halves converge. The run completes, and follows a run whose Newton may iterate freely.
    default = (Path(__file__).parents[2] / "rotors" / "default.toml").read_text()
    strict = tmp_path / "strict.toml"
    strict.write_text(default + "\n[integrator]\nnewton_max_iterations = 4\n")
    retried = adversary("steps_that_need_shorter_pieces", str(strict), 2e-4, 0.3, timeout=300).value
    reference = adversary("steps_that_need_shorter_pieces", str(Path(__file__).parents[2] / "rotors" / "default.toml"), 2e-4, 0.3, timeout=300).value
    assert retried["statuses"] == [0] * 300 and reference["statuses"] == [0] * 300
    assert "Newton did not converge in 4 iterations" in retried["log"], retried["log"]
    assert "failed and were retried in halves" in retried["log"], retried["log"]
    assert "retried" not in reference["log"]
    assert max(row[2] for row in retried["d4"]) > 0.0, "the run rubs"
    size = max(abs(row[0]) for row in reference["d4"])
    deviation = max(abs(a[0] - b[0]) for a, b in zip(retried["d4"], reference["d4"]))
    assert deviation < 0.02 * size, (deviation, size)


def test_a_speed_beyond_the_inputs_range_is_refused_with_its_range(adversary):
    outcome = adversary("speed_beyond_its_range", 1e6, timeout=60).value
    assert outcome["status"] == ERROR
    assert "lpr_speed = 1000000 is out of its range" in outcome["log"], outcome["log"]


def test_a_rotor_of_20000_elements_initializes_in_linear_memory(adversary, tmp_path):
    # The default rotor's mesh refined 714 times (100 008 DOFs): dense matrices would need 5 × 80 GB.
    default = (Path(__file__).parents[2] / "rotors" / "default.toml").read_text()
    fine = default.replace("elements = 20", "elements = 14280").replace("elements = 8", "elements = 5720")
    assert fine != default
    path = tmp_path / "fine.toml"
    path.write_text(fine)
    full = adversary("fine_mesh", str(path), False, timeout=300).value
    assert full["initialize"] == 0 and full["step"] == 0, full["log"]
    assert "100008 free DOFs" in full["log"], full["log"]
    assert full["peak_mib"] < 1024, full["peak_mib"]
    # The Craig–Bampton reduction is dense inside: refused with the reason, nothing allocated.
    reduced = adversary("fine_mesh", str(path), True, timeout=300).value
    assert reduced["initialize"] == ERROR
    assert "limited to" in reduced["log"] and "integrator.reduction" in reduced["log"], reduced["log"]
    assert reduced["peak_mib"] < 1024, reduced["peak_mib"]
