#!/usr/bin/env python3
"""Couple the rubsim FMU with a speed controller written in Python: the master sets the LPR speed
from the controller at every communication step.

    .venv/bin/python scripts/fmu_speed_controller.py target/rubsim.fmu [--out results/fmu]

The "engine" is a first-order spool, J dΩ/dt = T_drive − c Ω, driven by a PI controller that tracks a
speed demand stepping from 4800 to 6200 rpm. A rub protection reads the FMU's rub_state output: while
the rub is continuous, the demand is pulled back by 100 rpm per 0.05 s until it clears (at most by
1000 rpm: a full annular rub that survives that is one to trip the engine for). The rub's
friction torque (rub_lpr_torque, read from the FMU) loads the spool too.
"""

import argparse
import math
from pathlib import Path

RPM = 2.0 * math.pi / 60.0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", type=Path)
    parser.add_argument("--duration", type=float, default=3.0)
    parser.add_argument("--step", type=float, default=2e-4)
    parser.add_argument("--out", type=Path, default=Path("results/fmu"))
    args = parser.parse_args()

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(args.fmu)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(args.fmu), modelIdentifier="rubsim", instanceName="rotor")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)

    # Spool and controller (SI units): inertia, drag, PI gains.
    inertia, drag = 0.5, 0.02
    kp, ki = 2.0, 8.0
    speed = 4800.0 * RPM
    integral = drag * speed / ki  # start in equilibrium
    fmu.setReal([vr["lpr_speed"]], [speed])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()

    rows = []
    pulled_back = 0.0
    last_pull = -1.0
    t, h = 0.0, args.step
    while t < args.duration - 1e-12:
        demand = (4800.0 if t < 0.5 else 6200.0) * RPM - pulled_back
        rub_state, = fmu.getInteger([vr["rub_state"]])
        friction_torque, = fmu.getReal([vr["rub_lpr_torque"]])
        if rub_state == 2 and t - last_pull >= 0.05 and pulled_back < 1000.0 * RPM:
            pulled_back += 100.0 * RPM
            last_pull = t
        error = demand - speed
        integral += error * h
        drive = kp * error + ki * integral
        # Spool dynamics, explicit Euler at the communication step; the rub brakes the spool.
        speed += h * (drive - drag * speed + friction_torque) / inertia
        fmu.setReal([vr["lpr_speed"]], [speed])
        fmu.doStep(t, h)
        t += h
        d4x, r, force = fmu.getReal([vr["D4_x"], vr["rub_radial_displacement"], vr["rub_normal_force"]])
        rows.append((t, demand / RPM, speed / RPM, d4x, r, force, rub_state))
    fmu.terminate()
    fmu.freeInstance()

    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / "speed_controller.csv"
    with open(csv_path, "w") as f:
        f.write("time_s,demand_rpm,lpr_speed_rpm,D4_x_m,rub_radial_displacement_m,rub_normal_force_n,rub_state\n")
        for row in rows:
            f.write(",".join(str(v) for v in row) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = list(zip(*rows))
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    axes[0].plot(columns[0], columns[1], "k--", label="demand")
    axes[0].plot(columns[0], columns[2], label="LPR speed")
    axes[0].set_ylabel("rpm")
    axes[0].legend()
    axes[1].plot(columns[0], [x * 1e6 for x in columns[4]], lw=0.5)
    axes[1].set_ylabel("r at rub section (µm)")
    axes[2].step(columns[0], columns[6], where="post")
    axes[2].set_yticks([0, 1, 2], ["none", "intermittent", "continuous"])
    axes[2].set_xlabel("time (s)")
    fig.suptitle("Speed control with rub protection, the rotor as an FMU")
    fig.tight_layout()
    png_path = args.out / "speed_controller.png"
    fig.savefig(png_path, dpi=110)
    print(f"final speed {rows[-1][2]:.0f} rpm (demand pulled back by {pulled_back / RPM:.0f} rpm)")
    print(f"results: {csv_path}")
    print(f"picture: {png_path}")


if __name__ == "__main__":
    main()
