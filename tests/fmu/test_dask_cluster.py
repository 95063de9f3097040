"""scripts/fmu_dask_sweep.py against a real dask.distributed cluster.

The cluster is a LocalCluster of two worker processes; the sweep runs as a subprocess of its own (with
a timeout, as every master of conftest.py does) that connects to the cluster's scheduler address, so
the function it sends is serialised from the script's __main__ and runs in the workers' processes.
A crash of the FMU kills a worker process, not pytest.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from dask.distributed import Client, LocalCluster

SCRIPT = Path(__file__).parents[2] / "scripts" / "fmu_dask_sweep.py"
FRICTIONS = [0.0, 0.1, 0.2, 0.3]
# Long enough for the rotor to reach the stator at the script's default speed, short enough that each
# sweep takes about a second.
DURATION = 0.2


@pytest.fixture(scope="module")
def cluster(request, tmp_path_factory):
    cluster = LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        local_directory=tmp_path_factory.mktemp("dask-workers"),
    )
    request.addfinalizer(cluster.close)
    return cluster


def executed_counts(cluster):
    """How many tasks each worker of the cluster has run in its lifetime, by address."""
    with Client(cluster, timeout="30s") as client:
        return client.run(lambda dask_worker: dask_worker.state.executed_count)


def sweep(fmu, tmp_path, scheduler, *options):
    output = tmp_path / f"sweep-{len(list(tmp_path.iterdir()))}.json"
    completed = subprocess.run(
        [
            sys.executable,
            str(SCRIPT),
            str(fmu),
            "--scheduler",
            scheduler,
            "--frictions",
            ",".join(map(str, FRICTIONS)),
            "--duration",
            str(DURATION),
            "--json",
            str(output),
            *options,
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert completed.returncode == 0, f"--scheduler {scheduler} exited with {completed.returncode}:\n{completed.stdout}\n{completed.stderr}"
    return json.loads(output.read_text()), completed.stdout


def values(report):
    """The physical results of a sweep, without who ran them."""
    return [(row["mu"], row["r_max"], row["f_max"], row["continuous"]) for row in report["results"]]


def test_the_sweep_runs_on_the_workers_of_a_dask_cluster(fmu, tmp_path, cluster):
    before = executed_counts(cluster)
    report, stdout = sweep(fmu, tmp_path, cluster.scheduler_address)
    after = executed_counts(cluster)

    # Without --workers the sweep is cut into one partition per worker thread of the cluster.
    assert report["partitions"] == sum(w["nthreads"] for w in cluster.scheduler_info["workers"].values()) == 2
    assert [row["mu"] for row in report["results"]] == FRICTIONS
    for row in report["results"]:
        assert all(math.isfinite(row[name]) for name in ["r_max", "f_max", "continuous"]), row
        assert row["r_max"] > 0.0, row
        assert row["f_max"] >= 0.0, "the rub contact pushes, it never pulls"
        assert 0.0 <= row["continuous"] <= 1.0, row
    assert any(row["f_max"] > 0.0 for row in report["results"]), "the rotor reaches the stator at this speed"
    # The friction coefficient reached the FMU on the workers: it changes the response.
    assert len({(row["r_max"], row["f_max"]) for row in report["results"]}) > 1

    # Every partition ran in a worker of this cluster, as the workers themselves report, and the
    # scheduler's side agrees: those workers executed tasks during the sweep.
    ran_on = {row["worker"] for row in report["results"]}
    assert ran_on <= set(cluster.scheduler_info["workers"]), ran_on
    for address in ran_on:
        assert after[address] > before[address], (address, before, after)
    assert sum(after.values()) - sum(before.values()) >= report["partitions"]
    for address in ran_on:
        assert address in stdout

    # The FMU is deterministic and reset before every value: a local thread pool, with the values cut
    # into other partitions, gives the same numbers bit for bit.
    local, _ = sweep(fmu, tmp_path, "threads", "--workers", "3")
    assert local["partitions"] == 3
    assert values(local) == values(report)
    assert not ({row["worker"] for row in local["results"]} & set(cluster.scheduler_info["workers"]))


def test_workers_sets_the_partitions_on_a_cluster(fmu, tmp_path, cluster):
    report, _ = sweep(fmu, tmp_path, cluster.scheduler_address, "--workers", "3")
    assert report["partitions"] == 3
    assert [row["mu"] for row in report["results"]] == FRICTIONS
    assert {row["worker"] for row in report["results"]} <= set(cluster.scheduler_info["workers"])
