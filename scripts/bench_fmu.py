#!/usr/bin/env python3
"""FMU DoStep overhead through fmpy: the same simulated segment of continuous rub run at a 1e-4 s
communication step and in one DoStep, with the FMU's internal step at 1e-5 s.

    .venv/bin/python scripts/bench_fmu.py target/rubsim.fmu [--segment 0.2]

The rotor runs at 5600 rpm LPR (the `rubsim bench` case) from rest for a warm-up second, by which time
it rubs continuously; the state is saved there (fmi2GetFMUstate). The segment is then simulated twice
from that state: in DoSteps of h = 1e-4 s (10 internal steps each; every DoStep also sets the speed
input and reads every output, as a master coupling the FMU to other models would), and in a single
DoStep (the solver alone behind the FMI call). The ratio of the two wall times is the cost of the
master–FMU traffic; both runs must end in the same state, bit for bit (same internal steps).

Then fmpy's own driver, `simulate_fmu`, on its own time grid (t_k = k · 1e-4 s, so h = t_{k+1} − t_k
varies in its last bits), for one simulated second from rest: with the LPR speed as a ramp input
4500 → 6500 rpm (the master's controller driving the speed), at constant speed, and in one
communication step (the solver alone behind fmpy). The ramp's wall time is given as a multiple of the
one-step run's. Last, the same ramp through fmpy's FMU2Slave with the ramp's slope sent at every
communication point (fmi2SetRealInputDerivatives): the FMU then ramps the speed within each step
instead of holding it (simulate_fmu's set_input_derivatives fails in fmpy 0.3.x on an FMU with one
continuous input). (fmpy warns that the input hpr_speed is missing: it is unused, the HPR follows the
speed ratio.)
"""

import argparse
import math
import time
from pathlib import Path

RPM = 2.0 * math.pi / 60.0
RAMP_RPM = (4500.0, 6500.0)  # the run-up of `rubsim bench`


def simulate_fmu_figures(fmu_path, duration, communication_step, internal_step, speed_rpm):
    """Wall s per simulated s of fmpy.simulate_fmu from rest: (ramp input, constant speed, one step).

    The FMU is unzipped and its model description read once, so that the figures time the runs, not
    fmpy's setup."""
    import fmpy
    import numpy as np

    unzipped = fmpy.extract(fmu_path)
    description = fmpy.read_model_description(unzipped)

    ramp = np.array([(0.0, RAMP_RPM[0] * RPM), (duration, RAMP_RPM[1] * RPM)],
                    dtype=[("time", np.float64), ("lpr_speed", np.float64)])
    constant = {"time_step": internal_step, "lpr_speed": speed_rpm * RPM}

    def timed(**options):
        began = time.perf_counter()
        fmpy.simulate_fmu(unzipped, stop_time=duration, model_description=description, validate=False,
                          **options)
        return (time.perf_counter() - began) / duration

    return (
        timed(output_interval=communication_step, input=ramp, start_values={"time_step": internal_step}),
        timed(output_interval=communication_step, start_values=constant),
        timed(output_interval=duration, start_values=constant),
        ramp_with_derivatives(unzipped, description, duration, communication_step, internal_step),
    )


def ramp_with_derivatives(unzipped, description, duration, communication_step, internal_step):
    """Wall s per simulated s of the ramp through FMU2Slave, value and slope at every communication
    point on fmpy's grid (t_k = k h), every output read."""
    from fmpy.fmi2 import FMU2Slave

    vr = {v.name: v.valueReference for v in description.modelVariables}
    outputs = [v.valueReference for v in description.modelVariables if v.causality == "output" and v.type == "Real"]
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=unzipped, modelIdentifier="rubsim", instanceName="ramp")
    start, slope = RAMP_RPM[0] * RPM, (RAMP_RPM[1] - RAMP_RPM[0]) * RPM / duration
    began = time.perf_counter()
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["lpr_speed"], vr["time_step"]], [start, internal_step])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    steps = round(duration / communication_step)
    for k in range(steps):
        t, next_t = k * communication_step, (k + 1) * communication_step
        fmu.setReal([vr["lpr_speed"]], [start + slope * t])
        fmu.setRealInputDerivatives([vr["lpr_speed"]], [1], [slope])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=next_t - t)
        fmu.getReal(outputs)
    fmu.terminate()
    fmu.freeInstance()
    return (time.perf_counter() - began) / duration


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", type=Path)
    parser.add_argument("--speed-rpm", type=float, default=5600.0)
    parser.add_argument("--warm-up", type=float, default=1.0, help="simulated s before the timed segment")
    parser.add_argument("--segment", type=float, default=0.2, help="simulated s timed")
    parser.add_argument("--communication-step", type=float, default=1e-4)
    parser.add_argument("--internal-step", type=float, default=1e-5)
    parser.add_argument("--grid-duration", type=float, default=1.0,
                        help="simulated s of each simulate_fmu run on fmpy's grid (0 skips them)")
    args = parser.parse_args()

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(args.fmu)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    outputs = [v.valueReference for v in description.modelVariables if v.causality == "output" and v.type == "Real"]
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(args.fmu), modelIdentifier="rubsim", instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    speed = args.speed_rpm * RPM
    fmu.setReal([vr["lpr_speed"], vr["time_step"]], [speed, args.internal_step])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()

    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=args.warm_up)
    start_time = args.warm_up
    saved = fmu.getFMUstate()
    steps = round(args.segment / args.communication_step)
    h = args.segment / steps

    began = time.perf_counter()
    t = start_time
    contact = 0
    for k in range(steps):
        fmu.setReal([vr["lpr_speed"]], [speed])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t = start_time + (k + 1) * h
        fmu.getReal(outputs)  # read as a coupled master would; the values are not needed here
        contact += fmu.getBoolean([vr["rub_contact"]])[0]
    stepped_s = time.perf_counter() - began
    end_stepped = fmu.getReal(outputs)

    fmu.setFMUstate(saved)
    began = time.perf_counter()
    fmu.doStep(currentCommunicationPoint=start_time, communicationStepSize=args.segment)
    single_s = time.perf_counter() - began
    end_single = fmu.getReal(outputs)
    fmu.freeFMUstate(saved)
    fmu.terminate()
    fmu.freeInstance()

    internal_steps = round(args.segment / args.internal_step)
    same = end_stepped == end_single
    print(f"FMU through fmpy at {args.speed_rpm:.0f} rpm, internal step {args.internal_step:g} s, "
          f"in contact at {100.0 * contact / steps:.0f} % of the communication points:")
    print(f"  {steps} DoSteps of {h:g} s (set input, step, get {len(outputs) + 1} outputs): "
          f"{stepped_s / args.segment:.3f} s wall per simulated s, "
          f"{1e6 * stepped_s / internal_steps:.2f} µs per internal step")
    print(f"  one DoStep of {args.segment:g} s: {single_s / args.segment:.3f} s wall per simulated s, "
          f"{1e6 * single_s / internal_steps:.2f} µs per internal step")
    print(f"  DoStep overhead at h = {h:g} s: {stepped_s / single_s:.2f}x the solver alone; "
          f"end states {'identical' if same else 'DIFFERENT'}")
    if not same:
        raise SystemExit("the two runs of the segment disagree")

    if args.grid_duration > 0:
        ramp, constant, single, derivatives = simulate_fmu_figures(
            args.fmu, args.grid_duration, args.communication_step, args.internal_step, args.speed_rpm)
        print(f"fmpy.simulate_fmu from rest over {args.grid_duration:g} s on its own grid (output_interval "
              f"{args.communication_step:g} s), internal step {args.internal_step:g} s:")
        print(f"  ramp input {RAMP_RPM[0]:.0f} -> {RAMP_RPM[1]:.0f} rpm: {ramp:.3f} s wall per simulated s, "
              f"{ramp / single:.2f}x the solver alone")
        print(f"  constant {args.speed_rpm:.0f} rpm: {constant:.3f} s wall per simulated s, "
              f"{constant / single:.2f}x the solver alone")
        print(f"  the solver alone (one communication step of {args.grid_duration:g} s at {args.speed_rpm:.0f} rpm): "
              f"{single:.3f} s wall per simulated s")
        print(f"  the ramp through FMU2Slave with its slope at every communication point "
              f"(fmi2SetRealInputDerivatives): {derivatives:.3f} s wall per simulated s, "
              f"{derivatives / single:.2f}x the solver alone")


if __name__ == "__main__":
    main()
