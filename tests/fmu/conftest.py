"""The harness: each scenario of masters.py runs in its own Python subprocess."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent
REPOSITORY = HERE.parents[1]


@pytest.fixture(scope="session")
def fmu():
    path = Path(os.environ.get("FMU", REPOSITORY / "target" / "rubsim.fmu")).resolve()
    if not path.exists():
        pytest.fail(f"{path} does not exist: build it with `cargo run --release --bin package-fmu`")
    return path


class Outcome:
    def __init__(self, completed):
        self.returncode = completed.returncode
        self.stdout = completed.stdout
        self.stderr = completed.stderr
        lines = [line for line in completed.stdout.splitlines() if line.startswith("RESULT ")]
        self.value = json.loads(lines[-1][len("RESULT "):]) if lines else None


def runner(module, fmu):
    """run(scenario, *args, timeout=, cwd=, clean=) runs <module>.<scenario>(*args) in a subprocess (in
    `cwd`, default tests/fmu) and returns its Outcome; the subprocess must exit cleanly within `timeout`
    seconds (a crash or a hang of the FMU fails the test here) unless `clean` is False (a master
    that aborts on an error it is told of)."""

    def run(scenario, *args, timeout=600, cwd=HERE, clean=True):
        completed = subprocess.run(
            [sys.executable, str(HERE / f"{module}.py"), scenario, json.dumps(list(args))],
            cwd=cwd,
            env={**os.environ, "FMU": str(fmu), "PYTHONPATH": str(HERE)},
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        outcome = Outcome(completed)
        if not clean:
            return outcome
        assert completed.returncode == 0, f"{scenario} exited with {completed.returncode}:\n{completed.stdout}\n{completed.stderr}"
        assert outcome.value is not None, f"{scenario} returned nothing:\n{completed.stdout}\n{completed.stderr}"
        return outcome

    return run


# The rotor files FMUs are generated for in the tests, by name.
GENERATED = {
    "single_stator": REPOSITORY / "tests" / "data" / "single_stator.toml",
    "dual_two_rubs": REPOSITORY / "tests" / "data" / "dual_two_rubs.toml",
    "engine": REPOSITORY / "rotors" / "engine.toml",
    "single_seal": REPOSITORY / "rotors" / "single_seal.toml",
}


@pytest.fixture(scope="session")
def generated(tmp_path_factory):
    """FMUs the packager generates for the rotors of GENERATED (what scripts/build-fmu ROTOR.toml
    makes), by name; each name's scenarios of generated.py run against it: generated[name](scenario, ...)."""
    packager = REPOSITORY / "target" / "release" / "package-fmu"
    if not packager.exists():
        pytest.fail(f"{packager} does not exist: build it with scripts/build-fmu")
    directory = tmp_path_factory.mktemp("generated")
    runners = {}
    for name, rotor in GENERATED.items():
        made = subprocess.run(
            [str(packager), "--rotor", str(rotor), str(directory / f"{name}.fmu")], capture_output=True, text=True
        )
        assert made.returncode == 0, made.stderr
        runners[name] = runner("generated", Path(made.stdout.strip()))
    return runners


@pytest.fixture
def master(fmu):
    """The scenarios of masters.py: what the harness asks of real masters."""
    return runner("masters", fmu)


@pytest.fixture
def adversary(fmu):
    """The scenarios of adversary.py: what careless masters and users do to the FMU."""
    return runner("adversary", fmu)
