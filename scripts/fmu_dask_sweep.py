#!/usr/bin/env python3
"""A friction-coefficient sweep of the rubsim FMU with Dask, after fmpy's parameter-variation example:
each Dask partition instantiates the FMU once and, for each parameter value, resets it, sets the
parameter, initializes and steps. The same code runs on a laptop (threads or processes) or on a Dask
cluster (pass a scheduler address).

    .venv/bin/python scripts/fmu_dask_sweep.py target/rubsim.fmu [--workers 2] [--scheduler processes]
"""

import argparse
import math
import time
from pathlib import Path

RPM = 2.0 * math.pi / 60.0


def simulate_partition(frictions, fmu_path, speed_rpm, duration, step):
    """One Dask partition: one FMU instance, reset between the parameter values."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(fmu_path), modelIdentifier="rubsim", instanceName="sweep")
    fmu.instantiate()
    results = []
    for mu in frictions:
        fmu.reset()
        fmu.setupExperiment(startTime=0.0)
        fmu.setReal([vr["friction_coefficient"], vr["lpr_speed"]], [mu, speed_rpm * RPM])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        r_max, f_max, continuous = 0.0, 0.0, 0
        steps = int(round(duration / step))
        for k in range(steps):
            fmu.doStep(k * step, step)
            r, force = fmu.getReal([vr["rub_radial_displacement"], vr["rub_normal_force"]])
            state, = fmu.getInteger([vr["rub_state"]])
            if k >= steps // 2:
                r_max, f_max = max(r_max, r), max(f_max, force)
                continuous += state == 2
        results.append((mu, r_max, f_max, continuous / (steps - steps // 2)))
    fmu.terminate()
    fmu.freeInstance()
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", type=Path)
    parser.add_argument("--frictions", default="0.0,0.05,0.1,0.15,0.2,0.25")
    parser.add_argument("--speed-rpm", type=float, default=5600.0)
    parser.add_argument("--duration", type=float, default=0.5)
    parser.add_argument("--step", type=float, default=1e-3)
    parser.add_argument("--workers", type=int, default=2, help="Dask partitions")
    parser.add_argument("--scheduler", default="processes", help="processes, threads, synchronous, or a scheduler address")
    args = parser.parse_args()

    import dask
    import dask.bag as db

    frictions = [float(x) for x in args.frictions.split(",")]
    bag = db.from_sequence(frictions, npartitions=args.workers)
    work = bag.map_partitions(simulate_partition, str(args.fmu.resolve()), args.speed_rpm, args.duration, args.step)
    started = time.time()
    if args.scheduler in ("processes", "threads", "synchronous"):
        # chunksize=1: the local process pool otherwise hands a batch of tasks to one worker, and a
        # handful of long partitions would run one after the other.
        with dask.config.set(scheduler=args.scheduler, num_workers=args.workers, chunksize=1):
            results = work.compute()
    else:
        from dask.distributed import Client

        with Client(args.scheduler):
            results = work.compute()
    wall = time.time() - started
    print(f"{len(frictions)} runs of {args.duration} s at {args.speed_rpm} rpm on {args.workers} {args.scheduler} workers: {wall:.1f} s wall")
    print(f"{'mu':>6} {'r_max (um)':>11} {'F_max (N)':>10} {'continuous rub':>15}")
    for mu, r_max, f_max, continuous in sorted(results):
        print(f"{mu:6.2f} {r_max * 1e6:11.1f} {f_max:10.1f} {100 * continuous:14.0f} %")


if __name__ == "__main__":
    main()
