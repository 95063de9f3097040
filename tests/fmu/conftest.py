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


@pytest.fixture
def master(fmu):
    """master(scenario, *args) runs masters.<scenario>(*args) in a subprocess and returns its Outcome;
    the subprocess must exit cleanly (a crash of the FMU fails the test here)."""

    def run(scenario, *args, timeout=600):
        completed = subprocess.run(
            [sys.executable, str(HERE / "masters.py"), scenario, json.dumps(list(args))],
            cwd=HERE,
            env={**os.environ, "FMU": str(fmu)},
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        outcome = Outcome(completed)
        assert completed.returncode == 0, f"{scenario} exited with {completed.returncode}:\n{completed.stdout}\n{completed.stderr}"
        assert outcome.value is not None, f"{scenario} returned nothing:\n{completed.stdout}\n{completed.stderr}"
        return outcome

    return run
