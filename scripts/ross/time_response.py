#!/usr/bin/env python3
"""Wall time per simulated second of a rubbing dual-rotor transient: ROSS 3.1.0 against `rubsim bench`.

Why: the performance issue says that ROSS needs about 95 s of wall time per simulated second for a dual rotor
with rotor-rotor rub at dt = 1e-5 s (about 1 ms per step), and about 20 s on its linear `lsim` path. This
script measures that claim and rubsim's own figure in one run on the same machine, and prints the ratio.

The case is the one `rubsim bench` steps: the rotor file (default rotors/default.toml), LPR at 5600 rpm, HPR at
speed_ratio x that (-1.2: counter-rotating), constant speeds, dt = 1e-5 s, Newmark gamma = 1/2, beta = 1/4,
the four disk unbalances, bearing damping, the shafts' Rayleigh damping, and the inter-shaft rub at the rub
nodes (L15 <-> H8 by default).

What is timed in ROSS: a genuine rotor-rotor contact force, no stand-in
-----------------------------------------------------------------------
* Model: the coupled ROSS MultiRotor of compare_campbell.py (imported, not copied), with the rub spring set to
  zero, so the two shafts are joined only by the contact force below. 30 nodes x 6 DOF = 180 DOF for the
  default rotor (rubsim has 5 DOF a node and removes the two clamped drive DOFs: 148).
* Damping, added through MultiRotor's coupling-damping hook (the place where it adds the gear-mesh damping):
  bearing dampers c_xx, c_yy from the file, and alpha M0 + beta K0 of the shafts and disks (ROSS's base
  matrices without bearings). ROSS's own per-element alpha/beta would give the same matrix, but
  compare_campbell's builders leave them at zero.
* Torsion drive: ROSS 3.1.0 has no torsional spring to ground, so a "fixed" drive (theta_z = 0 at the drive
  node) is a stiff torsional spring to ground there (1e3 x the largest torsional diagonal entry of K0), added
  through the coupling-stiffness hook; a "spring" drive uses the file's stiffness. (compare_campbell's huge
  inertia clamp is not used: its Ip would enter the gyroscopic matrix at speed.)
* Unbalance: ROSS's formula (Rotor.unbalance_force_over_time), called once per rotor with that rotor's signed
  speed. MultiRotor's own override is not used: in 3.1.0 it scales the driven rotor's force with the driven
  speed squared but turns it with the DRIVING rotor's angle, so the HPR unbalance would whirl at +Omega_L
  instead of -1.2 Omega_L (checked: it whirls at +586.4 rad/s at 5600 rpm). It is a rigid-phase unbalance:
  unlike rubsim's, its phase does not follow the twist theta_z.
* Rub: a per-step force callback, ROSS's `add_to_RHS` hook of Rotor.run_time_response (the hook ROSS's own
  Rubbing fault uses). It applies model.md section 4.3 between the two rub nodes: Liu's cylindrical contact law
  for the normal force (clearance, seal length, seal and coating moduli from the file; its tangent stiffness
  at the file's modal penetration is printed, 4.7e7 N/m by default), Coulomb friction with the slip from both
  spins and twist rates, equal and opposite on the two shafts, and the friction torques on both theta_z DOFs.
  ROSS's Rubbing fault cannot be used: it is a rotor-stator rub (one shaft element against a fixed ring).

Paths timed (each printed with its name):
1. "ROSS Newmark (simple), rub hook": ROSS's default Newmark, the path ROSS's run_rubbing takes. ROSS computes
   the right-hand side, and so the contact force, once per step from the state at the START of the step
   (explicit in the contact), then solves the linear step with a dense 180 x 180 LU solve (numba). Its cost
   per step therefore does not depend on contact.
2. "ROSS Newmark (robust), rub hook": newmark_type="robust", which re-evaluates the hook inside its Newton
   iterations with a finite-difference Jacobian over the DOFs that carry force, and halves/doubles sub-steps.
   This is implicit in the contact, like rubsim's Newton, and slower.
3. "ROSS Newmark (simple), run-up" and "(robust), run-up": the same two paths with the LPR speed ramping
   linearly from 4500 to 6500 rpm over the run (the HPR at the speed ratio), given to ROSS as a speed array:
   ROSS then forms the gyroscopic and angular-acceleration terms at every step. The hook's slip takes the
   step's speeds. They are compared with `rubsim bench`'s run-up (the same ramp over its timed steps: the
   speed changes at every step; ROSS's cost per step does not depend on how fast the speed changes).
4. "ROSS Newmark, linear" and "ROSS lsim, linear": the same model without the rub hook (unbalance only), through
   ROSS's Newmark and through ROSS's default `run_time_response` path (scipy.signal.lsim on the 360-state
   state-space model). These are only references for the issue's "linear lsim" figure.

rubsim's figure comes from `rubsim bench --sweep-points 2 --sweep-revs 1` (binary target/release/rubsim, or
the RUBSIM environment variable), at the same speed and dt: it starts from rest, steps --rubsim-steps warm-up
steps into continuous rub, then times as many steps on one thread.

Same case? The script also runs `rubsim simulate` from rest at the same speed and dt for the length of the
first ROSS rub run and compares the rub nodes' relative radial displacement r(t) with ROSS's. With the default
rotor they agree to about 0.1 µm out of 120 µm before the first contact and touch first at the same step
(0.032 s); in rub the orbits drift apart by up to about 5 µm (of 134 µm) within 0.1 s.

Caveats: ROSS starts from rest (its Newmark takes no initial state); the default rotor first touches at
0.032 s in both ROSS and rubsim, so about half of the default 0.1 s run is in contact, while rubsim is
timed after 1 s of warm-up, 99 % in contact. The script therefore also prints ROSS's wall time per step for
the steps in and out of contact, from time stamps taken in the hook. The simple path costs the same in and
out of contact, the robust one more in contact. BLAS is limited to one thread (as in compare_campbell.py,
and rubsim's bench is single-threaded); set OPENBLAS_NUM_THREADS before running to change that. Timings on a
busy machine are approximate.

Run with Python >= 3.13 and ROSS 3.1.0 (see README.md next to this file):
    /tmp/ross-venv/bin/python scripts/ross/time_response.py [--duration 0.1]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path

# compare_campbell sets one BLAS thread before numpy loads, so it is imported before numpy.
sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare_campbell  # noqa: E402

import numpy as np  # noqa: E402

NDOF = compare_campbell.NDOF  # ROSS node: x, y, z, alpha, beta, theta (torsion)
X, Y, THETA_Z = 0, 1, 5  # local DOF indices in a ROSS node
FIXED_DRIVE_FACTOR = 1e3  # torsional spring of a "fixed" drive / largest torsional diagonal of K0
JIT_WARMUP_STEPS = 20  # first ROSS call of each path: numba compiles its Newmark kernels
SETUP_STEPS = 2  # second call, almost no steps: its wall time is the per-call setup (matrices, lsim's expm)

rs = None  # the ross module, set in main()


# --------------------------------------------------------------------------------------------------------
# Inter-shaft rub: model.md sections 4.2 (Liu's law) and 4.3 (friction, torques), as a ROSS add_to_RHS hook
# --------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RubParameters:
    clearance_m: float
    seal_radius_m: float  # R_L, the LPR seal's outer radius; the HPR bore is R_H = R_L + clearance
    seal_length_m: float
    effective_modulus_pa: float  # E* of Liu's law: 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
    friction_coefficient: float

    @classmethod
    def from_file(cls, config: dict) -> RubParameters:
        rub = compare_campbell.rub_section(config)
        compliance = ((1 - rub["seal_poisson_ratio"] ** 2) / rub["seal_youngs_modulus_pa"]
                      + (1 - rub["coating_poisson_ratio"] ** 2) / rub["coating_youngs_modulus_pa"])
        seal_radius_m = rub.get("seal_radius_m", bore_radius_m(config) - rub["clearance_m"])
        return cls(rub["clearance_m"], seal_radius_m, rub["seal_length_m"], 1.0 / compliance,
                   rub["friction_coefficient"])

    def normal_force_n(self, penetration_m: float) -> float:
        """Liu et al. (2007): F = (pi/2) E* L d sqrt(d / (2 (clearance + d))) for a penetration d > 0."""
        d = penetration_m
        return 0.5 * math.pi * self.effective_modulus_pa * self.seal_length_m * d * math.sqrt(
            d / (2.0 * (self.clearance_m + d)))

    def tangent_stiffness_n_m(self, penetration_m: float) -> float:
        """dF/dd = (pi/8) E* L sqrt(2 d (3 c + 2 d)^2 / (c + d)^3), the linear rub spring of the modal analysis."""
        d, c = penetration_m, self.clearance_m
        return math.pi / 8.0 * self.effective_modulus_pa * self.seal_length_m * math.sqrt(
            2.0 * d * (3.0 * c + 2.0 * d) ** 2 / (c + d) ** 3)


def bore_radius_m(config: dict) -> float:
    """R_H: the smallest inner radius of the HPR elements at the rub node (as rubsim takes it when the rotor
    file gives no seal_radius_m: the seal then follows the clearance inside the bore)."""
    hpr = config["hpr"]
    node = compare_campbell.locate(hpr, compare_campbell.rub_section(config), "hpr_node", "hpr_z_m")
    inner = []
    element = 0
    for section in hpr["sections"]:
        for _ in range(section["elements"]):
            if element in (node - 1, node):
                inner.append(section.get("inner_diameter_m", 0.0) / 2.0)
            element += 1
    return min(inner)


class InterShaftRubForce:
    """ROSS `add_to_RHS` callback: contact force between the LPR and HPR rub nodes, in global ROSS DOFs.

    ROSS calls it as hook(step, time_step=..., disp_resp=..., velc_resp=..., accl_resp=..., args=...) and adds
    the returned vector (length ndof) to the right-hand side. It also keeps, per step, whether the last
    evaluation was in contact and when the step's first evaluation happened (so the wall time of every step
    is known), and the largest normal force and penetration seen.
    """

    def __init__(self, rub: RubParameters, ndof: int, lpr_node: int, hpr_node: int,
                 lpr_speed_rad_s: float | np.ndarray, hpr_speed_rad_s: float | np.ndarray, n_steps: int):
        self.rub = rub
        self.ndof = ndof
        self.lpr_x, self.lpr_y, self.lpr_twist = (NDOF * lpr_node + i for i in (X, Y, THETA_Z))
        self.hpr_x, self.hpr_y, self.hpr_twist = (NDOF * hpr_node + i for i in (X, Y, THETA_Z))
        # at every step (constant, or a run-up's), signed: negative for the counter-rotating HPR
        self.lpr_speed_rad_s = np.broadcast_to(lpr_speed_rad_s, n_steps)
        self.hpr_speed_rad_s = np.broadcast_to(hpr_speed_rad_s, n_steps)
        self.bore_radius_m = rub.seal_radius_m + rub.clearance_m
        self.in_contact = np.zeros(n_steps, dtype=bool)
        self.step_started_s = np.full(n_steps, np.nan)  # perf_counter at the first call of each step
        self.max_normal_force_n = 0.0
        self.max_penetration_m = 0.0

    def step_wall_us(self, in_contact: bool) -> tuple[float, int]:
        """Mean wall time of the steps that were (or were not) in contact, µs, and how many there were."""
        durations = np.diff(self.step_started_s[1:])  # step k lasts from its first call to step k + 1's
        selected = durations[self.in_contact[1:-1] == in_contact]
        return (1e6 * float(np.mean(selected)) if len(selected) else float("nan")), len(selected)

    def __call__(self, step, time_step=None, disp_resp=None, velc_resp=None, accl_resp=None, args=None):
        force = np.zeros(self.ndof)
        q, v = disp_resp, velc_resp
        dx = q[self.lpr_x] - q[self.hpr_x]  # LPR centre relative to the HPR centre, m
        dy = q[self.lpr_y] - q[self.hpr_y]
        r = math.hypot(dx, dy)
        penetration = r - self.rub.clearance_m
        if step < len(self.in_contact):
            self.in_contact[step] = penetration > 0.0
            if self.step_started_s[step] != self.step_started_s[step]:  # NaN: first call of this step
                self.step_started_s[step] = time.perf_counter()
        if penetration <= 0.0:
            return force
        normal = self.rub.normal_force_n(penetration)
        at = min(step, len(self.lpr_speed_rad_s) - 1)
        nx, ny = dx / r, dy / r  # from the HPR centre towards the LPR centre
        tx, ty = -ny, nx  # +90 degrees about +z
        # LPR surface speed relative to the HPR surface at the contact point, m/s
        slip = ((v[self.lpr_x] - v[self.hpr_x]) * tx + (v[self.lpr_y] - v[self.hpr_y]) * ty
                + (self.lpr_speed_rad_s[at] + v[self.lpr_twist]) * self.rub.seal_radius_m
                - (self.hpr_speed_rad_s[at] + v[self.hpr_twist]) * self.bore_radius_m)
        sense = math.copysign(1.0, slip) if slip != 0.0 else 0.0
        friction = self.rub.friction_coefficient * normal * sense
        fx = -normal * nx - friction * tx  # on the LPR node, N; the HPR node gets the opposite
        fy = -normal * ny - friction * ty
        force[self.lpr_x], force[self.lpr_y] = fx, fy
        force[self.hpr_x], force[self.hpr_y] = -fx, -fy
        force[self.lpr_twist] = -friction * self.rub.seal_radius_m  # N m: brakes the LPR (spins +z)
        force[self.hpr_twist] = friction * self.bore_radius_m  # brakes the HPR (spins -z)
        self.max_normal_force_n = max(self.max_normal_force_n, normal)
        self.max_penetration_m = max(self.max_penetration_m, penetration)
        return force


# --------------------------------------------------------------------------------------------------------
# The ROSS model of the transient: compare_campbell's coupled MultiRotor plus damping and drive clamps
# --------------------------------------------------------------------------------------------------------


@dataclass
class Unbalances:
    nodes: list[int]  # global ROSS nodes of one rotor's unbalanced disks
    kg_m: list[float]
    phase_rad: list[float]


@dataclass
class TransientModel:
    rotor: object  # ROSS MultiRotor
    lpr_rub_node: int  # global ROSS node numbers
    hpr_rub_node: int
    unbalances: dict[str, Unbalances]  # "lpr" and "hpr"
    speed_ratio: float  # signed Omega_H / Omega_L

    def unbalance_force(self, lpr_speed_rad_s: float | np.ndarray, t_s: np.ndarray) -> np.ndarray:
        """Unbalance forces (ndof x len(t)), each rotor's disks turning at that rotor's signed speed (constant,
        or one per time of a run-up, whose angle ROSS integrates).

        The base-class Rotor.unbalance_force_over_time is called on the MultiRotor (same DOF numbering) to
        bypass MultiRotor's override, whose driven-rotor force turns with the driving rotor's angle.
        """
        speeds = {"lpr": lpr_speed_rad_s, "hpr": self.speed_ratio * lpr_speed_rad_s}
        force = np.zeros((self.rotor.ndof, len(t_s)))
        for name, unbalance in self.unbalances.items():
            if unbalance.nodes:
                force += rs.Rotor.unbalance_force_over_time(self.rotor, unbalance.nodes, unbalance.kg_m,
                                                            unbalance.phase_rad, speeds[name], t_s)
        return force


def build_transient_model(config: dict) -> TransientModel:
    materials = compare_campbell.make_materials(config)
    coupled = compare_campbell.coupled_rotor(config, materials, rub_stiffness=0.0)  # no linear rub spring
    multi = coupled.rotor
    if abs(coupled.gear_ratio + config["speed_ratio"]) > 1e-9 * coupled.gear_ratio:
        sys.exit(f"MultiRotor speed ratio -{coupled.gear_ratio} differs from the file's {config['speed_ratio']}")
    shafts = {"lpr": (config["lpr"], coupled.lpr_nodes), "hpr": (config["hpr"], coupled.hpr_nodes)}

    # bearing dampers (compare_campbell's bearings are undamped) and Rayleigh damping of shafts and disks
    damping = config.get("damping", {})
    structural_damping = (damping.get("mass_proportional_1_s", 0.0) * multi.M0
                          + damping.get("stiffness_proportional_s", 0.0) * multi.K0)
    damper_dofs, damper_n_s_m = [], []
    for shaft, nodes in shafts.values():
        for bearing in shaft.get("bearings", []):
            node = nodes[compare_campbell.locate(shaft, bearing)]
            damper_dofs += [NDOF * node + X, NDOF * node + Y]
            damper_n_s_m += [bearing.get("damping_xx_n_s_m", 0.0), bearing.get("damping_yy_n_s_m", 0.0)]

    # torsional drive conditions as springs (and dampers) to ground (ROSS 3.1.0 has no such element)
    largest_torsional_stiffness = float(np.max(np.diag(multi.K0)[THETA_Z::NDOF]))
    clamp_dofs, clamp_n_m_rad = [], []
    for shaft, nodes in shafts.values():
        drive = shaft.get("drive", {"kind": "free"})
        if drive["kind"] == "free":
            continue
        node = nodes[compare_campbell.locate(shaft, drive)]
        clamp_dofs.append(NDOF * node + THETA_Z)
        if drive["kind"] == "fixed":
            clamp_n_m_rad.append(FIXED_DRIVE_FACTOR * largest_torsional_stiffness)
        else:  # "spring"
            clamp_n_m_rad.append(drive["stiffness_n_m_rad"])
            damper_dofs.append(NDOF * node + THETA_Z)
            damper_n_s_m.append(drive.get("damping_n_m_s_rad", 0.0))
    mesh_stiffness_hook = multi.add_coupling_stiffness
    mesh_damping_hook = multi.add_coupling_damping

    def add_drive_springs(k0):
        k0 = mesh_stiffness_hook(k0)
        k0[clamp_dofs, clamp_dofs] += clamp_n_m_rad
        return k0

    def add_bearing_and_structural_damping(c0):
        c0 = mesh_damping_hook(c0) + structural_damping
        c0[damper_dofs, damper_dofs] += damper_n_s_m
        return c0

    multi.add_coupling_damping = add_bearing_and_structural_damping
    multi.add_coupling_stiffness = add_drive_springs

    unbalances = {}
    for name, (shaft, nodes) in shafts.items():
        unbalances[name] = Unbalances([], [], [])
        for disk in shaft.get("disks", []):
            if disk.get("unbalance_kg_m", 0.0) != 0.0:
                unbalances[name].nodes.append(nodes[compare_campbell.locate(shaft, disk)])
                unbalances[name].kg_m.append(disk["unbalance_kg_m"])
                unbalances[name].phase_rad.append(math.radians(disk.get("unbalance_phase_deg", 0.0)))
    rub = compare_campbell.rub_section(config)
    lpr_rub = coupled.lpr_nodes[compare_campbell.locate(config["lpr"], rub, "lpr_node", "lpr_z_m")]
    hpr_rub = coupled.hpr_nodes[compare_campbell.locate(config["hpr"], rub, "hpr_node", "hpr_z_m")]
    return TransientModel(multi, lpr_rub, hpr_rub, unbalances, config["speed_ratio"])


# --------------------------------------------------------------------------------------------------------
# Timing of ROSS's paths
# --------------------------------------------------------------------------------------------------------


@dataclass
class Timing:
    name: str
    steps: int
    wall_s: float  # the timed call, setup included
    setup_s: float  # per-call setup: the wall time of a call of SETUP_STEPS steps
    rub: InterShaftRubForce | None
    rub_gap_m: np.ndarray  # relative radial displacement of the rub nodes at every step, m

    @property
    def us_per_step(self) -> float:
        return 1e6 * max(self.wall_s - self.setup_s, 0.0) / self.steps


def lpr_speeds_rad_s(path: str, speed_rad_s: float, t: np.ndarray) -> float | np.ndarray:
    """The LPR speed of a path: constant, or for a run-up RUN_UP_RPM linearly over the run (ROSS then takes
    the speed array and its derivative for the gyroscopic and the angular-acceleration terms)."""
    if not path.endswith("run-up"):
        return speed_rad_s
    start, stop = (rpm * compare_campbell.RPM for rpm in RUN_UP_RPM)
    return start + (stop - start) * t / t[-1]


def run_ross(model: TransientModel, path: str, speed_rad_s: float, dt_s: float, n_steps: int,
             rub: RubParameters) -> tuple[float, InterShaftRubForce | None, np.ndarray]:
    """One ROSS run of n_steps steps from rest; returns (wall s, the rub hook if any, rub-node gap r in m)."""
    t = np.arange(n_steps + 1) * dt_s
    multi = model.rotor
    speed_rad_s = lpr_speeds_rad_s(path, speed_rad_s, t)
    unbalance = model.unbalance_force(speed_rad_s, t)
    hook, options = None, {}
    if path in ("simple", "robust", "simple run-up", "robust run-up"):
        hook = InterShaftRubForce(rub, multi.ndof, model.lpr_rub_node, model.hpr_rub_node, speed_rad_s,
                                  model.speed_ratio * speed_rad_s, len(t))
        options = dict(method="newmark", add_to_RHS=hook, newmark_type=path.split()[0])
    elif path == "newmark-linear":
        options = dict(method="newmark")
    elif path != "lsim":
        raise ValueError(path)
    started = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = multi.run_time_response(speed_rad_s, unbalance.T, t, **options)
    wall = time.perf_counter() - started
    if not np.all(np.isfinite(result.yout)):
        sys.exit(f"ROSS {path}: the response diverged")
    lpr, hpr = NDOF * model.lpr_rub_node, NDOF * model.hpr_rub_node
    gap = np.hypot(result.yout[:, lpr + X] - result.yout[:, hpr + X], result.yout[:, lpr + Y] - result.yout[:, hpr + Y])
    return wall, hook, gap


def time_ross(model: TransientModel, path: str, name: str, speed_rad_s: float, dt_s: float, duration_s: float,
              rub: RubParameters) -> Timing:
    run_ross(model, path, speed_rad_s, dt_s, JIT_WARMUP_STEPS, rub)  # compiles numba kernels, warms caches
    setup, _, _ = run_ross(model, path, speed_rad_s, dt_s, SETUP_STEPS, rub)
    n_steps = max(round(duration_s / dt_s), 10)
    wall, hook, gap = run_ross(model, path, speed_rad_s, dt_s, n_steps, rub)
    return Timing(name, n_steps, wall, setup, hook, gap)


# --------------------------------------------------------------------------------------------------------
# rubsim's figure
# --------------------------------------------------------------------------------------------------------


@dataclass
class RubsimBench:
    us_per_step: float
    simulated_s_per_wall_s: float
    line: str


@dataclass
class RubsimFigures:
    """rubsim bench's stepping figures: the full and the reduced model, at constant speed and in its run-up."""
    full: RubsimBench
    reduced: RubsimBench | None
    run_up_full: RubsimBench | None
    run_up_reduced: RubsimBench | None

    def against(self, path: str) -> tuple[RubsimBench, RubsimBench | None]:
        """The figures a ROSS path compares with: the run-up's for a run-up, else the constant speed's."""
        if path.endswith("run-up") and self.run_up_full is not None:
            return self.run_up_full, self.run_up_reduced
        return self.full, self.reduced


def rubsim_binary() -> str:
    binary = os.environ.get("RUBSIM", str(compare_campbell.DEFAULT_RUBSIM))
    if not Path(binary).exists():
        sys.exit(f"rubsim binary {binary} not found: run `cargo build --release` in {compare_campbell.REPO} "
                 "or set RUBSIM")
    return binary


def run_rubsim_bench(binary: str, rotor_file: Path, speed_rpm: float, dt_s: float, steps: int) -> RubsimFigures:
    """rubsim bench's stepping figures: the full model's, and the reduced-order model's and the run-ups' if
    printed."""
    command = [binary, "bench", "--config", str(rotor_file), "--speed-rpm", repr(speed_rpm), "--dt", repr(dt_s),
               "--steps", str(steps), "--sweep-points", "2", "--sweep-revs", "1"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"rubsim bench failed ({' '.join(command)}):\n{done.stderr}")
    found = {}
    for line in done.stdout.splitlines():
        per_step = re.search(r"([\d.]+)\s*µs/step,", line)
        rate = re.search(r"([\d.]+)\s*simulated s per wall s", line)
        for kind in ("stepping", "reduced stepping"):
            if line.strip().startswith(kind) and per_step and rate:
                found[kind] = RubsimBench(float(per_step.group(1)), float(rate.group(1)), line.strip())
        # "run-up stepping ..., full model: 6.49 µs/step (1.10× the constant speed), ..."
        run_up = re.search(r"^run-up stepping .*, (full|reduced) model: ([\d.]+) µs/step", line.strip())
        if run_up:
            us = float(run_up.group(2))
            found[f"run-up {run_up.group(1)}"] = RubsimBench(us, 1e6 * dt_s / us, line.strip())
    if "stepping" not in found:
        sys.exit(f"could not read the stepping line of rubsim bench:\n{done.stdout}")
    return RubsimFigures(found["stepping"], found.get("reduced stepping"), found.get("run-up full"),
                         found.get("run-up reduced"))


def same_case_check(binary: str, rotor_file: Path, speed_rpm: float, dt_s: float, ross: Timing,
                    clearance_m: float) -> str:
    """Is it the same case? `rubsim simulate` from rest at the same speed and dt, against ROSS's rub-node gap.

    rubsim writes a subsampled response.csv; its samples are matched to ROSS's steps by time. Before the first
    contact both are linear and must agree closely; after it, the contact laws' different time treatment
    (explicit in ROSS's simple Newmark, Newton in rubsim) lets the orbits drift apart slowly.
    """
    with tempfile.TemporaryDirectory(prefix="rubsim-ross-time-") as out:
        command = [binary, "simulate", "--config", str(rotor_file), "--speed-rpm", repr(speed_rpm), "--dt",
                   repr(dt_s), "--duration-s", repr(ross.steps * dt_s), "--record-from-s", "0", "--out", out]
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            return f"  (rubsim simulate failed, no check: {done.stderr.strip()[:300]})"
        rows = compare_campbell.read_csv(Path(out) / "response.csv")
    t_s = np.array([float(r["time_s"]) for r in rows])
    rubsim_gap = np.array([float(r["rub_radial_displacement_m"]) for r in rows])
    steps = np.round(t_s / dt_s).astype(int)
    keep = steps < len(ross.rub_gap_m)
    t_s, rubsim_gap, ross_gap = t_s[keep], rubsim_gap[keep], ross.rub_gap_m[steps[keep]]
    touching = rubsim_gap > clearance_m
    rubsim_first = t_s[np.argmax(touching)] if touching.any() else float("nan")
    ross_touching = ross.rub_gap_m > clearance_m
    ross_first = np.argmax(ross_touching) * dt_s if ross_touching.any() else float("nan")
    before = t_s < rubsim_first if touching.any() else np.ones_like(t_s, dtype=bool)
    difference_um = 1e6 * np.abs(ross_gap - rubsim_gap)

    def when(t: float) -> str:
        return "none in the run" if math.isnan(t) else f"{t:.5f} s"

    return (f"  rub-node gap r(t) against `rubsim simulate` from rest, same speed and dt ({len(t_s)} samples):\n"
            f"  before the first contact max |r_ROSS - r_rubsim| = {difference_um[before].max():.2f} µm "
            f"(max r {1e6 * rubsim_gap[before].max():.1f} µm); first contact at {when(ross_first)} (ROSS) and "
            f"{when(rubsim_first)} (rubsim, sampled every {t_s[1] - t_s[0]:.0e} s);\n"
            f"  over the whole run max |r_ROSS - r_rubsim| = {difference_um.max():.2f} µm; at the end "
            f"r = {1e6 * ross_gap[-1]:.1f} µm (ROSS) and {1e6 * rubsim_gap[-1]:.1f} µm (rubsim); in contact "
            f"{100 * ross_touching[1:].mean():.0f} % (ROSS) and {100 * touching.mean():.0f} % (rubsim) of the time")


# --------------------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------------------

# The run-up of `rubsim bench`: the LPR speed from the first to the second, linearly.
RUN_UP_RPM = (4500.0, 6500.0)

PATHS = {
    "simple": "ROSS Newmark (simple, default), rub hook: contact explicit, evaluated at the step start",
    "robust": "ROSS Newmark (robust), rub hook: contact inside Newton (finite-difference Jacobian)",
    "simple run-up": (f"ROSS Newmark (simple), run-up {RUN_UP_RPM[0]:.0f} -> {RUN_UP_RPM[1]:.0f} rpm (a speed "
                      "array), rub hook"),
    "robust run-up": f"ROSS Newmark (robust), run-up {RUN_UP_RPM[0]:.0f} -> {RUN_UP_RPM[1]:.0f} rpm, rub hook",
    "newmark-linear": "ROSS Newmark, linear (no rub, unbalance only)",
    "lsim": "ROSS lsim, linear (no rub, unbalance only; run_time_response's default path)",
}


def main() -> None:
    global rs
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rotor", type=Path, default=compare_campbell.DEFAULT_ROTOR,
                        help="rotor TOML (default: %(default)s)")
    parser.add_argument("--speed-rpm", type=float, default=5600.0, help="LPR speed, rpm (default: %(default)s)")
    parser.add_argument("--dt", type=float, default=1e-5, help="time step, s (default: %(default)s)")
    parser.add_argument("--duration", type=float, default=0.1,
                        help="simulated time of the simple-Newmark rub run, s (default: %(default)s; the default "
                             "rotor first touches at 0.032 s)")
    parser.add_argument("--robust-duration", type=float, default=0.1,
                        help="simulated time of the robust-Newmark rub run, s; 0 skips it (default: %(default)s)")
    parser.add_argument("--run-up-duration", type=float, default=0.1,
                        help=f"simulated time of the simple- and robust-Newmark run-ups {RUN_UP_RPM[0]:.0f} -> "
                             f"{RUN_UP_RPM[1]:.0f} rpm with the rub, s; 0 skips them (default: %(default)s)")
    parser.add_argument("--linear-duration", type=float, default=0.1,
                        help="simulated time of the linear Newmark and lsim runs, s; 0 skips them "
                             "(default: %(default)s)")
    parser.add_argument("--rubsim-steps", type=int, default=100000,
                        help="rubsim bench: warm-up steps, then as many timed steps (default: %(default)s)")
    args = parser.parse_args()

    binary = rubsim_binary()  # fail before the long ROSS runs
    rs = compare_campbell.rs = compare_campbell.import_ross()
    config = tomllib.loads(args.rotor.read_text())
    speed_rad_s = args.speed_rpm * compare_campbell.RPM
    rub = RubParameters.from_file(config)
    started = time.perf_counter()
    model = build_transient_model(config)
    build_s = time.perf_counter() - started

    print(f"ROSS {rs.__version__} (numpy {np.__version__}), rotor file {args.rotor}, {os.cpu_count()} CPUs, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}")
    print(f"case: LPR {args.speed_rpm:g} rpm, HPR {model.speed_ratio * args.speed_rpm:g} rpm, dt = {args.dt:g} s, "
          f"from rest; ROSS MultiRotor with {model.rotor.ndof} DOF (built in {build_s:.1f} s)")
    modal_penetration = compare_campbell.rub_section(config).get("modal_penetration_m", 1e-5)
    print(f"rub: ROSS nodes {model.lpr_rub_node} (LPR) <-> {model.hpr_rub_node} (HPR), clearance "
          f"{rub.clearance_m:g} m, Liu law with E* = {rub.effective_modulus_pa:.4g} Pa (tangent stiffness "
          f"{rub.tangent_stiffness_n_m(modal_penetration):.3g} N/m at {modal_penetration:g} m), "
          f"mu = {rub.friction_coefficient:g}, friction torques on both shafts")
    print("unbalance: ROSS's Rotor formula per rotor at its signed speed (MultiRotor's override would turn the HPR "
          "unbalance with the LPR's angle); bearing and Rayleigh damping and drive clamps through MultiRotor's hooks")
    print("timed: a genuine rotor-rotor contact force through ROSS's add_to_RHS hook (no stand-in); the linear "
          "runs are references only\n")

    runs = [("simple", args.duration), ("robust", args.robust_duration), ("simple run-up", args.run_up_duration),
            ("robust run-up", args.run_up_duration), ("newmark-linear", args.linear_duration),
            ("lsim", args.linear_duration)]
    timings = []
    for path, duration in runs:
        if duration <= 0:
            continue
        timing = time_ross(model, path, PATHS[path], speed_rad_s, args.dt, duration, rub)
        timings.append((path, timing))
        print(f"{timing.name}:\n  {timing.steps} steps ({timing.steps * args.dt:g} simulated s) in "
              f"{timing.wall_s:.2f} s wall, of which {timing.setup_s:.2f} s per-call setup: "
              f"{timing.us_per_step:.0f} µs/step, {timing.us_per_step * 1e-6 / args.dt:.1f} s wall per simulated s")
        if timing.rub is not None:
            in_contact_us, in_contact_steps = timing.rub.step_wall_us(True)
            free_us, free_steps = timing.rub.step_wall_us(False)
            contact = (f"{in_contact_steps} steps in contact at {in_contact_us:.0f} µs/step, max normal force "
                       f"{timing.rub.max_normal_force_n:.0f} N, max penetration "
                       f"{1e6 * timing.rub.max_penetration_m:.1f} µm" if in_contact_steps else "no step in contact")
            print(f"  {contact}; {free_steps} steps out of contact at {free_us:.0f} µs/step")

    figures = run_rubsim_bench(binary, args.rotor, args.speed_rpm, args.dt, args.rubsim_steps)
    print(f"\nrubsim bench (same speed and dt; {args.rubsim_steps} warm-up steps from rest, then "
          f"{args.rubsim_steps} timed on one thread; its run-up ramps {RUN_UP_RPM[0]:.0f} -> {RUN_UP_RPM[1]:.0f} "
          f"rpm over the timed steps):")
    for bench in (figures.full, figures.reduced, figures.run_up_full, figures.run_up_reduced):
        if bench is not None:
            print(f"  {bench.line}")
    simple = next((t for path, t in timings if path == "simple"), None)
    if simple is not None:
        print(f"\nSame case? {simple.name.split(':')[0]}:")
        print(same_case_check(binary, args.rotor, args.speed_rpm, args.dt, simple, rub.clearance_m))

    print("\nRatio ROSS / rubsim, measured in this run (the same at equal dt per step and per simulated s; a ROSS "
          "run-up against rubsim's run-up):")
    for path, timing in timings:
        bench, reduced = figures.against(path)
        rubsim_wall_per_simulated_s = bench.us_per_step * 1e-6 / args.dt
        ross_wall_per_simulated_s = timing.us_per_step * 1e-6 / args.dt
        line = (f"  {timing.name}:\n    {ross_wall_per_simulated_s:.1f} s / {rubsim_wall_per_simulated_s:.2f} s "
                f"per simulated s = {timing.us_per_step / bench.us_per_step:.0f}x")
        if timing.rub is not None:
            in_contact_us, steps = timing.rub.step_wall_us(True)
            if steps:
                line += (f"; steps in contact only: {in_contact_us * 1e-6 / args.dt:.1f} s per simulated s = "
                         f"{in_contact_us / bench.us_per_step:.0f}x")
        print(line)
        if reduced is not None:
            print(f"    against rubsim's reduced-order (Craig–Bampton) model, {reduced.us_per_step:.2f} µs/step: "
                  f"{timing.us_per_step / reduced.us_per_step:.0f}x")
    print("\nNotes: ROSS starts from rest (its Newmark takes no initial state), so part of its run is before the "
          "first contact; rubsim is timed after its warm-up, mostly in contact. ROSS's unbalance does not follow "
          "the twist. Wall-clock timings on a shared 2-core machine: approximate.")


if __name__ == "__main__":
    main()
