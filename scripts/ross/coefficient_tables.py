#!/usr/bin/env python3
"""Reference values of speed-dependent bearing coefficients, as ROSS 3.1.0 interpolates them.

For a few tables (monotone with unequal spacing, a local extremum, a flat segment, a decreasing table, three
points with a sign change, two points, one point) the script evaluates ROSS's own `BearingElement(...,
speed=...)` through `K(frequency=x, speed=x)[0, 0]` at the nodes, inside every segment and outside the table,
and prints the numbers as the Rust test data of src/model/coefficient_table.rs.

Each ROSS value is also rebuilt from scipy alone, with the rule read in ROSS's `_AxisInterpolator`
(bearing_seal_element.py): `PchipInterpolator` inside the table, outside it the value at the end plus the
PCHIP end derivative times the distance; two points: the straight line (`interp1d`, `fill_value=
"extrapolate"`). The script stops if the two differ by more than 1e-15 relative. The derivative column is
scipy's `PchipInterpolator(...).derivative()` inside and the end slope outside (ROSS has no derivative API).
The last column is PCHIP's own cubic extrapolation, which ROSS does not use; it shows that the test points
outside the table tell the two rules apart.

Run with Python >= 3.13 and ROSS 3.1.0 (see README.md next to this file):

    /tmp/ross-venv/bin/python scripts/ross/coefficient_tables.py
"""

from __future__ import annotations

import platform
import sys
from pathlib import Path

import numpy as np
import scipy
from scipy.interpolate import PchipInterpolator

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compare_campbell import import_ross  # noqa: E402  (the quiet import that checks the 3.1.0 version)

# (name, speeds in rad/s, values); the comments say which branch of scipy's derivative formula each exercises.
TABLES = [
    # Unequal spacing; at the upper end the one-sided estimate has the wrong sign and is set to 0.
    ("monotone_unequal", [100.0, 250.0, 300.0, 600.0, 1000.0], [1.0e7, 1.3e7, 1.35e7, 2.2e7, 2.5e7]),
    # Maximum at 400, minimum at 600 (derivative 0 there); at the upper end |estimate| > 3|slope| is capped.
    ("local_extremum", [50.0, 200.0, 400.0, 600.0, 800.0], [5.0e6, 8.0e6, 9.0e6, 7.0e6, 7.5e6]),
    # Damping with a flat middle; nodes next to a zero slope get derivative 0.
    ("flat_segment", [100.0, 200.0, 300.0, 400.0, 500.0], [2000.0, 3000.0, 3000.0, 3000.0, 4500.0]),
    # Decreasing (negative slopes in the harmonic mean); at the lower end the estimate's sign flips, so 0.
    ("decreasing", [100.0, 300.0, 500.0, 700.0], [9.0e6, 8.8e6, 7.0e6, 6.0e6]),
    # Three points around a maximum, unequal spacing; the upper end derivative is capped at 3x the slope.
    ("three_points", [100.0, 200.0, 400.0], [1.0e6, 3.0e6, 2.0e6]),
    ("two_points", [300.0, 900.0], [1.2e7, 1.5e7]),
    ("one_point", [500.0], [3.0e6]),
]


def evaluation_points(speeds: list[float]) -> list[float]:
    """Every node, 0.25 / 0.5 / 0.8 of each segment, two points below the table (at positive speeds) and
    two above."""
    s = np.asarray(speeds)
    points = list(s)
    for a, b in zip(s[:-1], s[1:]):
        points += [a + f * (b - a) for f in (0.25, 0.5, 0.8)]
    span = s[-1] - s[0] if len(s) > 1 else s[0]
    first_segment = s[1] - s[0] if len(s) > 1 else span
    last_segment = s[-1] - s[-2] if len(s) > 1 else span
    points += [0.5 * s[0], s[0] - 0.3 * first_segment]
    points += [s[-1] + 0.3 * last_segment, 2.0 * s[-1]]
    return sorted(p for p in set(float(p) for p in points) if p >= 0.0)


def rebuilt_from_scipy(speeds, values, x):
    """ROSS's rule rebuilt with scipy: value, derivative, and PCHIP's cubic extrapolation (None if n < 3)."""
    s, v = np.asarray(speeds), np.asarray(values)
    if len(s) == 1:
        return v[0], 0.0, None
    if len(s) == 2:
        slope = (v[1] - v[0]) / (s[1] - s[0])
        return slope * (x - s[0]) + v[0], slope, None
    pchip = PchipInterpolator(s, v, extrapolate=True)
    derivative = pchip.derivative()
    end = min(max(x, s[0]), s[-1])
    slope = float(derivative(end))
    value = float(pchip(end)) + (x - end) * slope
    return value, slope, float(pchip(x))


def main() -> None:
    rs = import_ross()
    print(
        f"// scripts/ross/coefficient_tables.py: ROSS {rs.__version__}, scipy {scipy.__version__}, "
        f"numpy {np.__version__}, Python {platform.python_version()}"
    )
    print("// (speed rad/s, ROSS value, dvalue/dspeed, PCHIP cubic extrapolation or NaN)")
    worst = 0.0
    for name, speeds, values in TABLES:
        bearing = rs.BearingElement(n=0, kxx=values, cxx=values, speed=speeds)
        print(f"Reference {{\n    name: {name!r},".replace("'", '"'))
        print(f"    speeds_rad_s: &{[float(x) for x in speeds]!r},")
        print(f"    values: &{[float(x) for x in values]!r},")
        print("    points: &[")
        for x in evaluation_points(speeds):
            ross_value = float(bearing.K(frequency=x, speed=x)[0, 0])
            ross_damping = float(bearing.C(frequency=x, speed=x)[0, 0])
            value, slope, cubic = rebuilt_from_scipy(speeds, values, x)
            if ross_damping != ross_value:
                sys.exit(f"{name}: kxx and cxx of the same table differ at {x}")
            difference = abs(value - ross_value) / max(abs(ross_value), 1e-300)
            worst = max(worst, difference)
            if difference > 1e-15:
                sys.exit(f"{name} at {x} rad/s: ROSS {ross_value!r}, rebuilt {value!r}")
            cubic_text = "f64::NAN" if cubic is None else repr(cubic)
            print(f"        ({x!r}, {ross_value!r}, {float(slope)!r}, {cubic_text}),")
        print("    ],\n},")
    print(f"// ROSS against the scipy rebuild: largest relative difference {worst:.1e}")


if __name__ == "__main__":
    main()
