"""Run-up tracking of an FMU run: the CSV fmpy writes of a run-up, tracked by `rubsim track`, gives the
1×LPR and 1×HPR lines `rubsim simulate` tracks of the same run (same rotor, time step and sampling),
so an FMU user gets the rig-style curves of the same physics. (That the tracked lines follow the
linear unbalance response is tests/run_up.rs.)"""

import csv
import subprocess

import numpy as np

from conftest import REPOSITORY

RUBSIM = REPOSITORY / "target" / "release" / "rubsim"


def tracked(path):
    """tracking.csv as {(line, probe): (lpr rpm, semi-major m, linear semi-major m, x lag deg)} arrays."""
    curves = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            key = (row["line"], row["probe"])
            curves.setdefault(key, []).append(
                (
                    float(row["lpr_speed_rpm"]),
                    float(row["semi_major_m"]),
                    float(row["linear_semi_major_m"]),
                    float(row["x_phase_lag_deg"] or "nan"),
                )
            )
    return {key: np.array(rows) for key, rows in curves.items()}


def rubsim(*args):
    done = subprocess.run([str(RUBSIM), *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_an_fmu_run_up_is_tracked_as_rubsim_simulate_tracks_the_same_run(master, tmp_path):
    stop, step, time_step, to_rpm, clearance = 1.0, 5e-4, 5e-5, 4000.0, 0.01
    history = tmp_path / "fmu_run_up.csv"
    rows = master("fmpy_record_run_up", stop, step, time_step, to_rpm, clearance, str(history)).value
    assert rows == round(stop / step) + 1
    opened = f"rub.clearance_m={clearance}"
    printed = rubsim("track", str(history), "--set", opened, "-o", str(tmp_path / "fmu"))
    assert "1×LPR" in printed and "1×HPR" in printed
    rubsim(
        "simulate", "--set", opened, "--run-up", f"0:3000,{stop}:{to_rpm:.0f}", "--dt", str(time_step),
        "--record-every", str(round(step / time_step)), "-o", str(tmp_path / "simulate"),
    )
    fmu, simulate = tracked(tmp_path / "fmu" / "tracking.csv"), tracked(tmp_path / "simulate" / "tracking.csv")
    # The FMU's names (D1_x, rub_lpr_x) are read as the simulate's (D1_x_m, rub_lpr_L15_x_m).
    assert set(fmu) == set(simulate)
    assert ("lpr", "D4") in fmu and ("hpr", "D2") in fmu and ("lpr", "rub") in fmu
    for key, ours in fmu.items():
        theirs = simulate[key]
        assert abs(len(ours) - len(theirs)) <= 1, key
        if not theirs[:, 2].any():
            continue  # a line that does not reach the probe in the linear system: noise on both sides
        scale = theirs[:, 1].max()
        # fmpy holds each speed over a communication step where simulate ramps it, so the two runs
        # cross the critical speed a little differently: they part by 0.3 % there (0.6 % at the rub
        # section's relative motion, where the HPR line is small beside the LPR's passing through its
        # critical), and by 1e-5 elsewhere.
        amplitude = np.interp(ours[:, 0], theirs[:, 0], theirs[:, 1])
        inside = (ours[:, 0] > theirs[0, 0]) & (ours[:, 0] < theirs[-1, 0])
        assert inside.sum() > 10, key
        error = np.abs(ours[inside, 1] - amplitude[inside]).max() / scale
        assert error < 1e-2, f"{key}: the tracked amplitudes part by {error:.2e} of the largest"
        # The phase lags, where the line stands out (the FMU's angles keep the sense of each rotor's
        # turning): the same points, taken in order.
        count = min(len(ours), len(theirs))
        strong = (ours[:count, 1] > 0.05 * scale) & (theirs[:count, 1] > 0.05 * scale)
        assert strong.sum() > 10, key
        lag = np.mod(ours[:count, 3] - theirs[:count, 3], 360.0)[strong]
        assert np.minimum(lag, 360.0 - lag).max() < 2.0, f"{key}: the x phase lags part by up to {lag.max():.2f}°"
