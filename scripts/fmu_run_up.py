#!/usr/bin/env python3
"""Simulate the rubsim FMU with fmpy through a run-up and plot the response.

    scripts/run-fmu [--from-rpm 4500] [--to-rpm 6500] [--duration 2] [--out results/fmu]

The LPR speed ramps linearly (the HPR follows at the speed ratio); the rotor starts at rest at the
first speed. Writes run_up.csv (the speeds, angles, disk and rub node orbits and the rub's outputs at
every communication point) and run_up.png, then tracks the run with `rubsim track` (when
target/release/rubsim is built, as scripts/build-fmu does): tracking.csv and tracking.svg, the 1×LPR
and 1×HPR lines against speed beside the linear unbalance response of the FMU's own rotor file.
"""

import argparse
import math
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np

RPM = 2.0 * math.pi / 60.0
RUBSIM = Path(__file__).resolve().parents[1] / "target" / "release" / "rubsim"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", type=Path)
    parser.add_argument("--from-rpm", type=float, default=4500.0)
    parser.add_argument("--to-rpm", type=float, default=6500.0)
    parser.add_argument("--duration", type=float, default=2.0, help="simulated time, s")
    parser.add_argument("--step", type=float, default=1e-4, help="communication step, s")
    parser.add_argument("--out", type=Path, default=Path("results/fmu"))
    args = parser.parse_args()

    from fmpy import read_model_description, simulate_fmu
    from fmpy.util import write_csv

    description = read_model_description(args.fmu)
    start = {v.name: v.start for v in description.modelVariables}
    clearance, ratio = float(start["clearance"]), float(start["speed_ratio"])
    # hpr_speed is only read when hpr_speed_from_ratio is false; given anyway so that every input has
    # a value.
    ramp = np.array(
        [(0.0, args.from_rpm * RPM, ratio * args.from_rpm * RPM), (args.duration, args.to_rpm * RPM, ratio * args.to_rpm * RPM)],
        dtype=[("time", float), ("lpr_speed", float), ("hpr_speed", float)],
    )
    # What the picture shows, and what tracking reads: the rotor angles and every node's x and y (the
    # disks' and the rub nodes'; a support's force_x is no motion).
    outputs = ["lpr_speed", "D4_theta_z", "rub_radial_displacement", "rub_normal_force", "rub_lpr_torque", "rub_state"]
    outputs += [
        v.name
        for v in description.modelVariables
        if v.causality == "output"
        and (v.name.endswith("_angle") or (v.name.endswith(("_x", "_y")) and "_force_" not in v.name))
    ]
    started = time.time()
    result = simulate_fmu(
        args.fmu,
        stop_time=args.duration,
        step_size=args.step,
        output_interval=args.step,
        input=ramp,
        start_values={"lpr_speed": args.from_rpm * RPM},
        output=outputs,
    )
    wall = time.time() - started

    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / "run_up.csv"
    write_csv(csv_path, result)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result["time"]
    rpm = result["lpr_speed"] / RPM
    fig, axes = plt.subplots(5, 1, figsize=(11, 13), sharex=True)
    axes[0].plot(t, rpm)
    axes[0].set_ylabel("LPR speed (rpm)")
    axes[1].plot(t, result["D4_x"] * 1e6, lw=0.5)
    axes[1].set_ylabel("D4 x (µm)")
    axes[2].plot(t, result["rub_radial_displacement"] * 1e6, lw=0.5, label="r")
    axes[2].axhline(clearance * 1e6, color="k", label="clearance")
    axes[2].set_ylabel("r at rub section (µm)")
    axes[2].legend(loc="upper left")
    axes[3].plot(t, result["rub_normal_force"], lw=0.5, color="tab:red")
    axes[3].set_ylabel("rub normal force (N)")
    axes[4].step(t, result["rub_state"], where="post")
    axes[4].set_yticks([0, 1, 2], ["none", "intermittent", "continuous"])
    axes[4].set_ylabel("rub state")
    axes[4].set_xlabel("time (s)")
    fig.suptitle(f"rubsim FMU in fmpy: run-up {args.from_rpm:.0f} → {args.to_rpm:.0f} rpm in {args.duration} s")
    fig.tight_layout()
    png_path = args.out / "run_up.png"
    fig.savefig(png_path, dpi=110)

    contact = result["rub_state"] > 0
    first = t[contact][0] if contact.any() else None
    print(f"simulated {args.duration} s in {wall:.1f} s wall ({len(t)} communication points of {args.step} s)")
    if first is not None:
        print(f"first rub at t = {first:.3f} s, LPR {rpm[contact][0]:.0f} rpm; largest normal force {result['rub_normal_force'].max():.0f} N")
    else:
        print("no rub during the run-up")
    print(f"results: {csv_path}")
    print(f"picture: {png_path}")
    track(args.fmu, description, start, csv_path, args.out)


def track(fmu, description, start, csv_path, out):
    """Runs `rubsim track` on the run's CSV with the rotor file the FMU ships."""
    if not RUBSIM.exists():
        print(f"no tracking: {RUBSIM} is not built (scripts/build-fmu builds it)")
        return
    rotor_file = out / Path(start["rotor_file"]).name
    with zipfile.ZipFile(fmu) as archive:
        rotor_file.write_bytes(archive.read(f"resources/{start['rotor_file']}"))
    done = subprocess.run([str(RUBSIM), "track", str(csv_path), "--config", str(rotor_file), "--out", str(out)], capture_output=True, text=True)
    print(done.stdout, end="")
    if done.returncode != 0:
        print(f"rubsim track failed: {done.stderr.strip()}")


if __name__ == "__main__":
    sys.exit(main())
