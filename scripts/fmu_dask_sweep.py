#!/usr/bin/env python3
"""A friction-coefficient sweep of the rubsim FMU with Dask, after fmpy's parameter-variation example:
each Dask partition instantiates the FMU once and, for each parameter value, resets it, sets the
parameter, initializes and steps. The same code runs on a laptop (threads or processes) or on a Dask
cluster (pass a scheduler address).

    .venv/bin/python scripts/fmu_dask_sweep.py target/rubsim.fmu [--workers 2] [--scheduler processes]
    .venv/bin/python scripts/fmu_dask_sweep.py target/rubsim.fmu --scheduler tcp://10.0.0.5:8786

--scheduler picks where the partitions run:
  threads        a pool of --workers threads in this process (the FMU's instances are independent,
                 and fmpy releases the GIL inside the FMU's calls)
  processes      a pool of --workers local processes (the default)
  synchronous    one partition after the other in this process (for debugging)
  tcp://HOST:PORT, or any other address dask.distributed.Client accepts: the scheduler of a running
                 Dask cluster (started with `dask scheduler` and `dask worker`, or a LocalCluster); the
                 cluster's own workers run the partitions, and the workers need fmpy and the FMU at the
                 same absolute path (the path is resolved here and sent as it is)

--workers is the number of partitions the sweep is cut into, that is, how many FMU instances run at
once. With threads or processes it is also the size of the local pool. With a scheduler address it
starts nothing: it defaults to the number of worker threads the cluster has, and a smaller number
leaves some of them idle.

The function run on the workers is defined here, in __main__; Dask serialises it by value
(cloudpickle), so the workers do not need this script on their path.
"""

import argparse
import json
import math
import os
import shutil
import threading
import time
from pathlib import Path

RPM = 2.0 * math.pi / 60.0
LOCAL_SCHEDULERS = ("processes", "threads", "synchronous")


def where():
    """Who runs this partition: the address of the dask.distributed worker, or process and thread."""
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"pid {os.getpid()} thread {threading.get_ident()}"


def simulate_partition(frictions, fmu_path, speed_rpm, duration, step):
    """One Dask partition: one FMU instance, reset between the parameter values."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    frictions = list(frictions)
    if not frictions:
        return []
    # Not validated here: lxml's schema parser is not thread-safe, and partitions on a threaded
    # scheduler would parse the schema at once ("Document is not valid XML Schema"); the model
    # description is validated by the harness's own fmpy test.
    description = read_model_description(fmu_path, validate=False)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    directory = extract(fmu_path)
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory, modelIdentifier="rubsim", instanceName="sweep")
    fmu.instantiate()
    worker = where()
    results = []
    steps = int(round(duration / step))
    # The statistics are over the second half of the run, past the start-up transient.
    settled = steps // 2
    for mu in frictions:
        fmu.reset()
        fmu.setupExperiment(startTime=0.0)
        fmu.setReal([vr["friction_coefficient"], vr["lpr_speed"]], [mu, speed_rpm * RPM])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        r_max, f_max, continuous = 0.0, 0.0, 0
        for k in range(steps):
            fmu.doStep(k * step, step)
            r, force = fmu.getReal([vr["rub_radial_displacement"], vr["rub_normal_force"]])
            state, = fmu.getInteger([vr["rub_state"]])
            if k >= settled:
                r_max, f_max = max(r_max, r), max(f_max, force)
                continuous += state == 2
        results.append((mu, r_max, f_max, continuous / max(steps - settled, 1), worker))
    fmu.terminate()
    fmu.freeInstance()
    # A long-lived cluster worker runs many partitions: leave no extracted FMU behind.
    shutil.rmtree(directory, ignore_errors=True)
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", type=Path, help="the FMU; with a scheduler address, a path the cluster's workers can read")
    parser.add_argument("--frictions", default="0.0,0.05,0.1,0.15,0.2,0.25", help="comma-separated friction coefficients (default: %(default)s)")
    parser.add_argument("--speed-rpm", type=float, default=5600.0, help="LPR speed (default: %(default)s)")
    parser.add_argument("--duration", type=float, default=0.5, help="simulated seconds per value (default: %(default)s)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step in seconds (default: %(default)s)")
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help="partitions, i.e. FMU instances at once; with threads or processes also the local pool's size "
        "(default 2); with a scheduler address the cluster's workers run them (default: its number of worker threads)",
    )
    parser.add_argument(
        "--scheduler",
        default="processes",
        help="processes, threads, synchronous, or the address of a dask.distributed scheduler such as "
        "tcp://host:8786 (default: %(default)s)",
    )
    parser.add_argument("--json", type=Path, help="also write the results, with the worker that ran each, to this file")
    args = parser.parse_args()
    if args.workers is not None and args.workers < 1:
        parser.error("--workers must be at least 1")

    import dask
    import dask.bag as db

    frictions = [float(x) for x in args.frictions.split(",")]
    fmu_path = str(args.fmu.resolve())

    def sweep(partitions):
        bag = db.from_sequence(frictions, npartitions=partitions)
        return bag.map_partitions(simulate_partition, fmu_path, args.speed_rpm, args.duration, args.step)

    started = time.time()
    if args.scheduler in LOCAL_SCHEDULERS:
        partitions = args.workers or 2
        # chunksize=1: the local process pool otherwise hands a batch of tasks to one worker, and a
        # handful of long partitions would run one after the other.
        with dask.config.set(scheduler=args.scheduler, num_workers=partitions, chunksize=1):
            results = sweep(partitions).compute()
    else:
        try:
            from dask.distributed import Client
        except ImportError as e:
            raise SystemExit(f"--scheduler {args.scheduler} needs dask.distributed: pip install -r scripts/requirements.txt ({e})")

        with Client(args.scheduler) as client:
            partitions = args.workers or max(sum(client.nthreads().values()), 1)
            results = sweep(partitions).compute()
    wall = time.time() - started

    results = sorted(results)
    workers = sorted({worker for *_, worker in results})
    print(
        f"{len(frictions)} runs of {args.duration} s at {args.speed_rpm} rpm in {partitions} partitions "
        f"on {args.scheduler} ({len(workers)} workers ran them): {wall:.1f} s wall"
    )
    print(f"{'mu':>6} {'r_max (um)':>11} {'F_max (N)':>10} {'continuous rub':>15}  worker")
    for mu, r_max, f_max, continuous, worker in results:
        print(f"{mu:6.2f} {r_max * 1e6:11.1f} {f_max:10.1f} {100 * continuous:14.0f} %  {worker}")
    if args.json:
        rows = [dict(zip(("mu", "r_max", "f_max", "continuous", "worker"), row)) for row in results]
        args.json.write_text(json.dumps({"scheduler": args.scheduler, "partitions": partitions, "results": rows}, indent=1))


if __name__ == "__main__":
    main()
