"""scripts/study_dask.py: `rubsim study` with each case a task on the workers of a dask.distributed
cluster (a LocalCluster of two worker processes, reached through its scheduler address), its results
gathered into one folder and summary: the same files, byte for byte, as the study run on one machine,
each case run by a worker of that cluster."""

import json
import subprocess
import sys
from pathlib import Path

from dask.distributed import LocalCluster

REPOSITORY = Path(__file__).resolve().parents[2]
SCRIPT = REPOSITORY / "scripts" / "study_dask.py"
RUBSIM = REPOSITORY / "target" / "release" / "rubsim"
# Two cases, two speeds each, up and down: a second or two of sweeping.
OPTIONS = [
    "--friction", "0.1,0.2", "--coating-modulus-pa", "1e10", "--min-rpm", "5000", "--max-rpm", "5600",
    "--points", "2", "--transient-revs", "10", "--record-revs", "10", "--steps-per-rev", "256",
]


def files(folder):
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_study_runs_its_cases_on_the_workers_of_a_dask_cluster(tmp_path):
    local = tmp_path / "local"
    done = subprocess.run([str(RUBSIM), "study", *OPTIONS, "--out", str(local)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr

    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, local_directory=tmp_path / "dask"
    )
    try:
        distributed = tmp_path / "distributed"
        report = tmp_path / "ran.json"
        done = subprocess.run(
            [sys.executable, str(SCRIPT), "--scheduler", cluster.scheduler_address, "--json", str(report), "--",
             *OPTIONS, "--out", str(distributed)],
            capture_output=True, text=True, timeout=300,
        )
        assert done.returncode == 0, f"{done.stdout}\n{done.stderr}"
        workers = set(cluster.scheduler_info["workers"])
    finally:
        cluster.close()

    ran = json.loads(report.read_text())
    assert [c["folder"] for c in ran["cases"]] == ["mu0.1_E1e10", "mu0.2_E1e10"]
    assert all(c["worker"] in workers for c in ran["cases"]), (ran, workers)
    assert "study_summary.csv" in done.stdout
    # Every case's tables, pictures and result, and the study's summary and map, as one machine writes them.
    ours, theirs = files(distributed), files(local)
    assert set(ours) == set(theirs)
    for name in ["study_summary.csv", "study_rub_map.svg", "mu0.2_E1e10/sweep_summary.csv", "mu0.1_E1e10/sweep_result.postcard"]:
        assert name in ours, name
    for name, data in ours.items():
        assert data == theirs[name], name


def test_a_bad_option_fails_before_the_cluster_is_asked(tmp_path):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--scheduler", "tcp://127.0.0.1:1", "--", "--friction", "0.1,0.1"],
        capture_output=True, text=True, timeout=60, cwd=tmp_path,
    )
    assert done.returncode != 0
    assert "--friction" in done.stderr
