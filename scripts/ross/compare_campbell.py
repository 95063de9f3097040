#!/usr/bin/env python3
"""Independent cross-check of rubsim's modal results with ROSS (ross-rotordynamics 3.1.0).

The rotor is read from the same TOML file rubsim uses (default: rotors/default.toml), and the ROSS models
are built from it, so the comparison follows the file. Compared quantities:

1. undamped natural frequencies of each rotor alone (LPR at the requested LPR speeds, HPR at the
   requested speeds of its own spin), lateral with whirl sense, plus the torsional ones at rest;
2. critical speeds excited by each rotor's own unbalance (1x of its own speed, forward whirl);
3. the coupled dual rotor with the rub treated as a linear x/y spring between the two rub nodes: zero-speed
   frequencies and the crossings with f = Omega_L/2pi (LPR unbalance, +z whirl) and f = |lambda| Omega_L/2pi
   (HPR unbalance, whirl in the HPR's own sense, i.e. -z for a counter-rotating HPR).

rubsim's numbers come from its CLI (`rubsim campbell`), path overridable with the RUBSIM environment
variable. Run with Python >= 3.13 and ROSS 3.1.0 (see README.md next to this file).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import math
import os
import subprocess
import sys
import tempfile
import tomllib
import warnings
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

# The eigenproblems here are small (state matrices of 250-360 rows), where multi-threaded BLAS only adds
# overhead (3-4x slower on a busy 2-core machine); one thread unless the caller says otherwise.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import numpy as np  # noqa: E402  (after the thread settings, which must precede the BLAS load)
import scipy.linalg  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DEFAULT_ROTOR = REPO / "rotors" / "default.toml"
DEFAULT_RUBSIM = REPO / "target" / "release" / "rubsim"
NODE_TOLERANCE_M = 1e-6  # same tolerance rubsim uses to say that a position is a mesh node
RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
SCAN_MAX_HZ = 1000.0  # modes above this are not classified while scanning speeds (lines end near 250 Hz)
_SCAN_CACHE: dict = {}  # (rotor, speed, lpr nodes) -> modes, shared by the +z and -z scans of one model
NDOF = 6  # ROSS 6-DOF node: x, y, z, alpha (about x), beta (about y), theta (torsion)


def import_ross():
    """Import ROSS quietly and refuse any version other than 3.1.0 (2.x has a different API)."""
    # ROSS imports ccp/CoolProp, which prints a long "REFPROP not found" notice from C code at import time;
    # it has nothing to do with rotordynamics, so stdout/stderr are muted at the file-descriptor level.
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import ross  # noqa: PLC0415  (import here so --help works without ROSS)
    finally:
        sys.stdout.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)
    if ross.__version__ != "3.1.0":
        sys.exit(f"this script was written for ross-rotordynamics 3.1.0, found {ross.__version__}")
    return ross


rs = None  # the ross module, set in main()


# --------------------------------------------------------------------------------------------------------
# Rotor file: mesh and positions (mirrors what the file means, independently of rubsim's code)
# --------------------------------------------------------------------------------------------------------


def node_positions(shaft: dict) -> list[float]:
    """Axial position of every node of one rotor: sections are cut into equal elements, front to rear."""
    z = [shaft.get("start_z_m", 0.0)]
    for section in shaft["sections"]:
        for _ in range(section["elements"]):
            z.append(z[-1] + section["length_m"] / section["elements"])
    return z


def rub_section(config: dict) -> dict:
    """The rotor file's one rub section (`[[rub]]`, or a single `[rub]` table): these comparisons model one."""
    sections = config["rub"]
    if isinstance(sections, dict):
        return sections
    if len(sections) != 1:
        sys.exit(f"the ROSS comparisons model one rub section; the rotor file has {len(sections)}")
    return sections[0]


def locate(shaft: dict, item: dict, node_key: str = "node", z_key: str = "z_m") -> int:
    """0-based node index of an item given by a 1-based `node` or an axial position `z_m`."""
    if item.get(node_key) is not None:
        return int(item[node_key]) - 1
    z = item[z_key]
    positions = node_positions(shaft)
    index = int(np.argmin([abs(p - z) for p in positions]))
    if abs(positions[index] - z) > NODE_TOLERANCE_M:
        raise ValueError(f"z = {z} m is not at a mesh node (nearest {positions[index]} m)")
    return index


def make_materials(config: dict) -> dict:
    """ROSS materials from the file; ROSS derives G = E / (2(1 + nu)) from Poisson's ratio, as rubsim does."""
    return {
        name: rs.Material(
            name=f"rubsim_{name}",
            rho=m["density_kg_m3"],
            E=m["youngs_modulus_pa"],
            Poisson=m["poisson_ratio"],
        )
        for name, m in config["materials"].items()
    }


# --------------------------------------------------------------------------------------------------------
# ROSS models
# --------------------------------------------------------------------------------------------------------


def shaft_elements(shaft: dict, materials: dict) -> list:
    """Timoshenko elements with shear (ROSS default Cowper/Hutchinson coefficient), rotary inertia, gyroscopics."""
    elements = []
    for section in shaft["sections"]:
        for _ in range(section["elements"]):
            elements.append(
                rs.ShaftElement(
                    L=section["length_m"] / section["elements"],
                    idl=section.get("inner_diameter_m", 0.0),
                    odl=section["outer_diameter_m"],
                    material=materials[section["material"]],
                    shear_effects=True,
                    rotary_inertia=True,
                    gyroscopic=True,
                )
            )
    return elements


def disk_elements(shaft: dict, gear_teeth: int | None = None, gear_module_m: float = 0.005) -> list:
    """Rigid disks lumped at nodes (m, Id, Ip), like rubsim.

    With `gear_teeth`, the first disk becomes a ROSS GearElement with the same m, Id, Ip. That is only there
    because ROSS's MultiRotor (the only two-shaft model in 3.1.0) needs one gear per shaft to define the
    speed ratio; the gear mesh stiffness is set to zero, so the gear adds nothing but the disk itself.
    """
    disks = []
    for i, d in enumerate(shaft.get("disks", [])):
        n = locate(shaft, d)
        args = dict(n=n, m=d["mass_kg"], Id=d["diametral_inertia_kg_m2"], Ip=d["polar_inertia_kg_m2"])
        if gear_teeth is not None and i == 0:
            disks.append(rs.GearElement(**args, n_teeth=gear_teeth, pitch_diameter=gear_module_m * gear_teeth))
        else:
            disks.append(rs.DiskElement(**args))
    if gear_teeth is not None and not disks:
        raise ValueError("a rotor without disks cannot carry the MultiRotor gear")
    return disks


def bearing_elements(shaft: dict) -> list:
    """Linear isotropic/orthotropic bearings, undamped for the undamped eigenproblem, no axial stiffness.

    kzz = 0 leaves the axial direction free: the axial rigid-body mode has zero frequency and ROSS drops it.
    """
    return [
        rs.BearingElement(
            n=locate(shaft, b),
            kxx=b["stiffness_xx_n_m"],
            kyy=b["stiffness_yy_n_m"],
            cxx=0.0,
            cyy=0.0,
            kzz=0.0,
        )
        for b in shaft.get("bearings", [])
    ]


def torsion_clamp(shaft: dict, factor: float) -> list:
    """Emulate rubsim's "fixed" drive (theta_z = 0 at the drive node) with a huge polar inertia there.

    ROSS 3.1.0 has no element with a torsional stiffness to ground (bearings act on x, y, z only), but a
    disk with an enormous Ip at the drive node pins theta_z dynamically: every finite-frequency mode must
    have theta_z -> 0 there. Ip also enters the gyroscopic matrix, so this model is only used at zero speed
    (where G does not matter and the linear torsion modes are speed independent anyway).
    """
    drive = shaft.get("drive", {"kind": "free"})
    if drive["kind"] == "free":
        return []
    if drive["kind"] != "fixed":
        raise ValueError(f"drive kind {drive['kind']!r} is not emulated in ROSS (only fixed or free)")
    n = locate(shaft, drive)
    return [rs.DiskElement(n=n, m=0.0, Id=0.0, Ip=factor, tag=f"torsion clamp {n}")]


def single_rotor(shaft: dict, materials: dict, clamp_inertia: float | None = None):
    """One rotor alone on its own bearings. With clamp_inertia, the drive node is torsionally clamped."""
    disks = disk_elements(shaft)
    if clamp_inertia is not None:
        disks += torsion_clamp(shaft, clamp_inertia)
    return rs.Rotor(shaft_elements(shaft, materials), disks, bearing_elements(shaft))


def gear_teeth_for(speed_ratio: float) -> tuple[int, int]:
    """Tooth counts (driving LPR, driven HPR) whose ratio equals |speed_ratio|.

    ROSS's MultiRotor turns the driven rotor at -(n_driving / n_driven) times the driving speed, i.e. always
    counter-rotating, which is exactly the dual rotor's Omega_H = speed_ratio * Omega_L with speed_ratio < 0.
    """
    if speed_ratio >= 0:
        raise ValueError("ROSS MultiRotor (gears) can only model counter-rotation (speed_ratio < 0)")
    fraction = Fraction(abs(speed_ratio)).limit_denominator(1000)
    scale = max(1, math.ceil(20 / min(fraction.numerator, fraction.denominator)))
    return fraction.numerator * scale, fraction.denominator * scale


@dataclass
class CoupledModel:
    rotor: object  # the ROSS MultiRotor
    lpr_nodes: list[int]  # global ROSS node of each LPR node (0-based local index)
    hpr_nodes: list[int]  # global ROSS node of each HPR node
    gear_ratio: float  # |Omega_H / Omega_L| as ROSS uses it


def coupled_rotor(config: dict, materials: dict, rub_stiffness: float) -> CoupledModel:
    """Both rotors in one ROSS MultiRotor, coupled only by an x/y spring between the rub nodes.

    ROSS 3.1.0 has no CoAxialRotor any more. MultiRotor joins two rotors through a gear mesh and gives the
    driven one the counter-rotating speed and gyroscopic sign we need; its mesh stiffness is set to zero.
    The rub spring is a ROSS BearingElement with n_link (stiffness [K -K; -K K] between two nodes). MultiRotor
    assembles K from each rotor separately, so a link between the two shafts cannot be given as an element;
    it is added through MultiRotor's own coupling-stiffness hook (the place where it adds the gear mesh).
    """
    lpr, hpr = config["lpr"], config["hpr"]
    teeth_l, teeth_h = gear_teeth_for(config["speed_ratio"])
    rotor_l = rs.Rotor(shaft_elements(lpr, materials), disk_elements(lpr, teeth_l), bearing_elements(lpr))
    rotor_h = rs.Rotor(shaft_elements(hpr, materials), disk_elements(hpr, teeth_h), bearing_elements(hpr))
    gear_l = next(d for d in rotor_l.disk_elements if isinstance(d, rs.GearElement))
    gear_h = next(d for d in rotor_h.disk_elements if isinstance(d, rs.GearElement))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # fake gear geometry: contact-ratio warnings are irrelevant here
        multi = rs.MultiRotor(rotor_l, rotor_h, coupled_nodes=(gear_l.n, gear_h.n), gear_mesh_stiffness=0.0)
    lpr_nodes = list(rotor_l.nodes)
    hpr_nodes = list(multi.driven_nodes)

    rub = rub_section(config)
    a = lpr_nodes[locate(lpr, rub, "lpr_node", "lpr_z_m")]
    b = hpr_nodes[locate(hpr, rub, "hpr_node", "hpr_z_m")]
    link = rs.BearingElement(n=a, n_link=b, kxx=rub_stiffness, kyy=rub_stiffness, cxx=0.0, kzz=0.0)
    k_link = link.K(0.0)  # 6x6 on (x, y, z) of node a then node b
    dofs = [NDOF * a, NDOF * a + 1, NDOF * a + 2, NDOF * b, NDOF * b + 1, NDOF * b + 2]
    mesh_hook = multi.add_coupling_stiffness

    def add_rub_spring(k0):
        k0 = mesh_hook(k0)
        k0[np.ix_(dofs, dofs)] += k_link
        return k0

    multi.add_coupling_stiffness = add_rub_spring
    return CoupledModel(multi, lpr_nodes, hpr_nodes, float(multi.mesh.gear_ratio))


# --------------------------------------------------------------------------------------------------------
# Modes: ROSS eigen-solution, then our own classification (kind, whirl sense about +z, dominant rotor)
# --------------------------------------------------------------------------------------------------------


@dataclass
class Mode:
    frequency_hz: float
    kind: str  # "lateral", "torsional" or "axial"
    plus_z: float  # share of the translational motion whirling about +z (1 = pure +z, 0 = pure -z)
    lpr_share: float  # share of the modal kinetic energy in the LPR (1 for a lone LPR, 0 for a lone HPR)
    ross_whirl: str | None  # ROSS's own whirl label, for a sanity check of ours


def modes_of(rotor, speed_rad_s: float, lpr_nodes=None, scan: bool = False, num_modes: int = 40) -> list[Mode]:
    """Undamped modes of a ROSS model at one speed, classified for the comparison.

    By default the eigen-solution is ROSS's run_modal (full solver, sparse=False), which also gives ROSS's
    own whirl label. run_modal builds a plotting shape for every mode, which costs about 0.3 s a call, so
    the Campbell scans (`scan=True`) take the eigenvalues of ROSS's state matrix rotor.A(speed) directly;
    that is the very matrix run_modal decomposes (with scipy.linalg.eig), minus the plotting.

    Kind: the eigenvector's largest share among lateral (x, y, alpha, beta), axial (z) and torsional
    (theta) DOFs; in this linear model of cylindrical elements the three families are uncoupled, so the
    split is clear-cut. Whirl: a node moving as Re[(X, Y) e^{i w t}] has a +z (counter-clockwise seen from
    +z) circular part of amplitude |X + iY|/2 and a -z part |X - iY|/2.
    """
    if scan:
        key = (id(rotor), speed_rad_s, None if lpr_nodes is None else tuple(lpr_nodes))
        if key in _SCAN_CACHE:
            return _SCAN_CACHE[key]
        evalues, evectors = scipy.linalg.eig(rotor.A(speed_rad_s))
        # ROSS drops |lambda| <= 0.1 (rigid-body modes) too; far-away modes are not needed while scanning
        keep = np.where((evalues.imag > 0) & (np.abs(evalues) > 1e-1) & (evalues.imag < SCAN_MAX_HZ * 2 * np.pi))[0]
        keep = keep[np.argsort(evalues[keep].imag)]
        evalues, evectors, ross_whirl = evalues[keep], evectors[:, keep], [None] * len(keep)
    else:
        modal = rotor.run_modal(speed_rad_s, num_modes=2 * num_modes, sparse=False)
        count = len(modal.wd)
        evalues, evectors, ross_whirl = modal.evalues[:count], modal.evectors[:, :count], modal.whirl_direction()
    m_matrix = rotor.M(0.0, speed_rad_s)
    n_nodes = rotor.ndof // NDOF
    lpr_dofs = None
    if lpr_nodes is not None:
        lpr_dofs = np.concatenate([np.arange(NDOF * n, NDOF * n + NDOF) for n in lpr_nodes])
    modes = []
    for j, value in enumerate(evalues):
        if value.imag <= 0:
            continue
        flat = evectors[: rotor.ndof, j]
        v = flat.reshape(n_nodes, NDOF)
        power = np.abs(v) ** 2
        shares = {
            "lateral": power[:, [0, 1, 3, 4]].sum(),
            "axial": power[:, 2].sum(),
            "torsional": power[:, 5].sum(),
        }
        kind = max(shares, key=shares.get)
        x, y = v[:, 0], v[:, 1]
        plus = np.sum(np.abs(x + 1j * y) ** 2)
        minus = np.sum(np.abs(x - 1j * y) ** 2)
        plus_z = float(plus / (plus + minus)) if plus + minus > 0 else float("nan")
        kinetic = np.real(np.conj(flat) * (m_matrix @ flat))
        lpr_share = 1.0 if lpr_dofs is None else float(kinetic[lpr_dofs].sum() / kinetic.sum())
        modes.append(Mode(value.imag / (2 * math.pi), kind, plus_z, lpr_share, ross_whirl[j]))
    if scan:
        _SCAN_CACHE[key] = modes
    return modes


def lateral(modes: list[Mode], sense: str | None = None) -> list[Mode]:
    """Lateral modes sorted by frequency, optionally only those whirling "+z" or "-z"."""
    picked = [m for m in modes if m.kind == "lateral"]
    if sense == "+z":
        picked = [m for m in picked if m.plus_z > 0.5]
    elif sense == "-z":
        picked = [m for m in picked if m.plus_z < 0.5]
    return sorted(picked, key=lambda m: m.frequency_hz)


def check_whirl_convention(modes: list[Mode]) -> None:
    """Our +z test must agree with ROSS's own Forward/Backward label for a rotor spinning about +z."""
    for m in lateral(modes):
        expected = "Forward" if m.plus_z > 0.5 else "Backward"
        if m.ross_whirl in ("Forward", "Backward") and m.ross_whirl != expected:
            raise RuntimeError(f"whirl convention mismatch at {m.frequency_hz:.3f} Hz: ROSS says {m.ross_whirl}")


# --------------------------------------------------------------------------------------------------------
# Critical speeds: crossings of a Campbell branch with an excitation line
# --------------------------------------------------------------------------------------------------------


def campbell_crossings(branch_frequencies, slope: float, rpm_grid: np.ndarray) -> list[tuple[float, float]]:
    """Speeds where the k-th branch of a family meets f = slope * Omega / 2pi.

    `branch_frequencies(rpm)` returns the sorted frequencies (Hz) of one whirl family (e.g. all +z lateral
    modes) at a speed. The k-th sorted frequency is continuous in speed, so each sign change of
    f_k - slope * rpm / 60 on the grid is refined with Brent's method. Returns (rpm, Hz) pairs.
    """
    def gap(k, rpm):
        f = branch_frequencies(rpm)
        return f[k] - slope * rpm / 60.0 if k < len(f) else float("nan")

    samples = [branch_frequencies(r) for r in rpm_grid]
    count = min(len(s) for s in samples)
    found = []
    for k in range(count):
        g = [s[k] - slope * r / 60.0 for s, r in zip(samples, rpm_grid)]
        for i in range(len(rpm_grid) - 1):
            if g[i] > 0 >= g[i + 1] or g[i] < 0 <= g[i + 1]:
                rpm = brentq(lambda r: gap(k, r), rpm_grid[i], rpm_grid[i + 1], xtol=1e-7, rtol=1e-12)
                found.append((rpm, slope * rpm / 60.0))
    return sorted(found)


def ross_native_critical(rotor, max_own_rpm: float, num_modes: int = 16) -> list[tuple[float, float]]:
    """ROSS's own run_critical_speed (Newton on each sorted mode: Omega = w_i(Omega)), forward lateral only.

    It tracks modes by sort index, so it is a second opinion next to the Campbell crossing. Its whirl label
    comes from per-node orbit tests and sometimes says "Mixed" for a clean circular mode (seen for the LPR's
    2nd pair, whose BW/FW frequencies are 1.5 Hz apart), so each critical is re-classified here: the lateral
    mode at the critical frequency must whirl +z (forward for a rotor spinning about +z).
    Returns (rotor's own speed in rpm, frequency in Hz).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = rotor.run_critical_speed(num_modes=num_modes, rtol=1e-10)
    keep = []
    for w in result.wd():  # rad/s: speed == frequency at a synchronous critical
        if not 0 < w / RPM <= max_own_rpm:
            continue
        hz = w / (2 * math.pi)
        candidates = [m for m in lateral(modes_of(rotor, w, scan=True)) if abs(m.frequency_hz - hz) < 1e-6 * hz]
        if candidates and candidates[0].plus_z > 0.5:
            keep.append((w / RPM, hz))
    return sorted(keep)


# --------------------------------------------------------------------------------------------------------
# rubsim side
# --------------------------------------------------------------------------------------------------------


def run_rubsim(binary: str, rotor_file: Path, out: Path, rub_stiffness: float, extra: list[str]) -> None:
    command = [binary, "campbell", "--config", str(rotor_file), "--rub-stiffness-n-m", repr(rub_stiffness),
               "--out", str(out), *extra]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"rubsim failed ({' '.join(command)}):\n{done.stderr}")


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rubsim_modes(rows: list[dict], case: str, lpr_rpm: float) -> list[dict]:
    # The CSV gives speeds to 1e-3 rpm.
    return [r for r in rows if r["case"] == case and abs(float(r["lpr_speed_rpm"]) - lpr_rpm) <= 5e-4 + 1e-12 * lpr_rpm]


def rubsim_sorted(rows: list[dict], kind: str, whirl_key: str | None = None, whirl: str | None = None):
    picked = [r for r in rows if r["kind"] == kind and (whirl is None or r[whirl_key] == whirl)]
    return sorted(float(r["frequency_hz"]) for r in picked)


@dataclass
class Row:
    section: str
    quantity: str
    rubsim: float | None
    ross: float | None
    unit: str

    def rel(self) -> float | None:
        if self.rubsim is None or self.ross is None:
            return None
        return (self.ross - self.rubsim) / self.rubsim


def pair_rows(section: str, name: str, unit: str, rub_values: list[float], ross_values: list[float]) -> list[Row]:
    """One row per rank: the k-th rubsim value against the k-th ROSS value of the same family.

    The rubsim list sets the length (it holds what rubsim reports); a missing ROSS value shows as "-".
    """
    return [
        Row(section, f"{name} {k + 1}", value, ross_values[k] if k < len(ross_values) else None, unit)
        for k, value in enumerate(rub_values)
    ]


def distinct(values: list[float], rtol: float = 1e-6) -> list[float]:
    """At zero speed an isotropic rotor has double lateral roots: keep one of each pair."""
    out = []
    for v in sorted(values):
        if not out or abs(v - out[-1]) > rtol * abs(v):
            out.append(v)
    return out


# --------------------------------------------------------------------------------------------------------
# The comparison, one function per part
# --------------------------------------------------------------------------------------------------------


@dataclass
class Setup:
    config: dict
    materials: dict
    ratio: float  # |speed ratio|: HPR spin per LPR spin
    rub_k: float
    grid: np.ndarray  # LPR speeds (rpm) scanned for Campbell crossings
    max_rpm: float
    max_hz: float
    rubsim: RubsimResults


class RubsimResults:
    """rubsim's CLI output: one full run (critical speeds, zero-speed modes), 2-point runs for exact speeds."""

    def __init__(self, binary: str, rotor_file: Path, rub_k: float, max_rpm: float):
        if not Path(binary).exists():
            sys.exit(f"rubsim binary {binary} not found: run `cargo build --release` in {REPO} or set RUBSIM")
        self.binary, self.rotor_file, self.rub_k = binary, rotor_file, rub_k
        self.work = Path(tempfile.mkdtemp(prefix="rubsim-ross-"))
        run_rubsim(binary, rotor_file, self.work / "full", rub_k, ["--max-rpm", repr(max_rpm)])
        self.full = read_csv(self.work / "full" / "campbell.csv")
        self.critical = [r for r in read_csv(self.work / "full" / "critical_speeds.csv") if r["critical"] == "true"]

    def modes_at(self, case: str, lpr_rpm: float) -> list[dict]:
        """rubsim's modes of one case at exactly this LPR speed (a grid 0..speed of 2 points)."""
        if lpr_rpm == 0.0:
            return rubsim_modes(self.full, case, 0.0)
        out = self.work / f"at_{lpr_rpm:.6f}"
        if not out.exists():
            run_rubsim(self.binary, self.rotor_file, out, self.rub_k,
                       ["--min-rpm", "0", "--max-rpm", repr(lpr_rpm), "--points", "2"])
        return rubsim_modes(read_csv(out / "campbell.csv"), case, lpr_rpm)

    def criticals(self, case: str, excitation: str, column: str = "lpr_speed_rpm") -> list[float]:
        """Rows flagged critical by rubsim: forward whirl in the exciting rotor's own sense."""
        return [float(r[column]) for r in self.critical if r["case"] == case and r["excitation"] == excitation]


def family(rotor, sense: str, factor: float = 1.0, lpr_nodes=None):
    """Sorted frequencies of one whirl family of `rotor` as a function of LPR rpm (the model spins at factor x)."""
    return lambda rpm: [m.frequency_hz for m in lateral(modes_of(rotor, factor * rpm * RPM, lpr_nodes, scan=True), sense)]


def compare_alone_frequencies(setup: Setup, lpr_alone, hpr_alone, lpr_rpms, hpr_rpms) -> list[Row]:
    """Lateral frequencies of each rotor alone, rank by rank within each whirl family."""
    rows = []
    for case, rotor, speeds, own_factor, rub_case, whirl_key in (
        ("LPR alone", lpr_alone, lpr_rpms, 1.0, "lpr_alone", "whirl_lpr"),
        ("HPR alone", hpr_alone, hpr_rpms, setup.ratio, "hpr_alone", "whirl_hpr"),
    ):
        for own_rpm in speeds:
            ross_modes = modes_of(rotor, own_rpm * RPM)
            rub = setup.rubsim.modes_at(rub_case, own_rpm / own_factor)
            section = f"{case}, {own_rpm:.0f} rpm (own spin), Hz"
            if own_rpm == 0.0:
                # at rest the whirl sense is undefined (double roots): compare the distinct frequencies
                ours = distinct([m.frequency_hz for m in lateral(ross_modes)])
                theirs = [f for f in distinct(rubsim_sorted(rub, "lateral")) if f <= setup.max_hz]
                rows += pair_rows(section, "bending", "Hz", theirs, ours)
                continue
            check_whirl_convention(ross_modes)
            # each rotor spins about +z in its own ROSS model, so FW = +z; rubsim labels whirl in its own sense
            for whirl, sense in (("FW", "+z"), ("BW", "-z")):
                ours = [m.frequency_hz for m in lateral(ross_modes, sense)]
                theirs = [f for f in rubsim_sorted(rub, "lateral", whirl_key, whirl) if f <= setup.max_hz]
                rows += pair_rows(section, whirl, "Hz", theirs, ours)
    return rows


def compare_torsion(setup: Setup, clamp_factor: float) -> list[Row]:
    """Torsional frequencies at rest, the drive node clamped by a huge inertia (see torsion_clamp)."""
    rows = []
    for case, shaft, rub_case in (("LPR", setup.config["lpr"], "lpr_alone"), ("HPR", setup.config["hpr"], "hpr_alone")):
        clamp = clamp_factor * single_rotor(shaft, setup.materials).Ip
        ours = [m.frequency_hz for m in modes_of(single_rotor(shaft, setup.materials, clamp), 0.0)
                if m.kind == "torsional"]
        # the same with a 100 times smaller clamp shows that the emulation has converged
        looser = [m.frequency_hz for m in modes_of(single_rotor(shaft, setup.materials, clamp / 100), 0.0)
                  if m.kind == "torsional"]
        theirs = sorted(float(r["frequency_hz"]) for r in setup.rubsim.modes_at(rub_case, 0.0)
                        if r["kind"] == "torsional")
        rows += pair_rows(f"{case} alone, torsion at rest (drive clamped), Hz", "torsion", "Hz", theirs, ours)
        spread = max(abs(a - b) / a for a, b in zip(ours, looser)) if ours else float("nan")
        print(f"{case} torsion clamp: Ip = {clamp:.3g} kg m^2; a 100x smaller clamp moves it by {spread:.1e}")
    return rows


def compare_alone_criticals(setup: Setup, lpr_alone, hpr_alone) -> tuple[list[Row], dict]:
    """Forward criticals of each rotor alone under its own unbalance, two ways in ROSS."""
    ratio, rub = setup.ratio, setup.rubsim
    lpr_crit = campbell_crossings(family(lpr_alone, "+z"), 1.0, setup.grid)
    # the HPR alone spins about +z at ratio x the LPR speed; its own unbalance line is f = ratio * f_L
    hpr_crit = campbell_crossings(family(hpr_alone, "+z", ratio), ratio, setup.grid)
    lpr_native = ross_native_critical(lpr_alone, setup.max_rpm)
    hpr_native = ross_native_critical(hpr_alone, setup.max_rpm * ratio)
    sec = "Critical speeds of each rotor alone (own unbalance, forward), LPR speed in rpm"
    rows = (
        pair_rows(sec, "LPR, Campbell crossing", "rpm", rub.criticals("lpr_alone", "LPR"), [c[0] for c in lpr_crit])
        + pair_rows(sec, "LPR, run_critical_speed", "rpm", rub.criticals("lpr_alone", "LPR"),
                    [c[0] for c in lpr_native])
        + pair_rows(sec, "HPR, Campbell crossing", "rpm", rub.criticals("hpr_alone", "HPR"), [c[0] for c in hpr_crit])
        + pair_rows(sec, "HPR, run_critical_speed", "rpm", rub.criticals("hpr_alone", "HPR"),
                    [c[0] / ratio for c in hpr_native])
    )
    return rows, {"LPR alone, LPR unbalance": lpr_crit, "HPR alone, HPR unbalance": hpr_crit}


def compare_coupled(setup: Setup, lpr_alone, hpr_alone) -> tuple[list[Row], dict]:
    """The dual rotor with the rub spring: zero-speed frequencies, crossings and who carries each mode."""
    ratio, rub, k = setup.ratio, setup.rubsim, setup.rub_k
    model = coupled_rotor(setup.config, setup.materials, k)
    if abs(model.gear_ratio - ratio) > 1e-9 * ratio:
        print(f"warning: gear ratio {model.gear_ratio} only approximates |speed ratio| {ratio}")

    # sanity check of the two-shaft model: without the spring it must be the two rotors alone side by side
    free = coupled_rotor(setup.config, setup.materials, 0.0)
    probe = 5000.0
    union = sorted([m.frequency_hz for m in lateral(modes_of(lpr_alone, probe * RPM))]
                   + [m.frequency_hz for m in lateral(modes_of(hpr_alone, ratio * probe * RPM))])
    both = [m.frequency_hz for m in lateral(modes_of(free.rotor, probe * RPM, free.lpr_nodes))]
    n = min(len(union), len(both), 20)
    print(f"MultiRotor check (spring 0, LPR {probe:.0f} rpm): max |f_coupled - f_alone| / f = "
          f"{max(abs(a - b) / a for a, b in zip(union[:n], both[:n])):.1e} over the lowest {n} lateral modes")

    ours0 = distinct([m.frequency_hz for m in lateral(modes_of(model.rotor, 0.0, model.lpr_nodes))])
    theirs0 = [f for f in distinct(rubsim_sorted(rub.modes_at("coupled_rub", 0.0), "lateral")) if f <= setup.max_hz]
    rows = pair_rows(f"Coupled, rub spring {k:.3g} N/m, 0 rpm, Hz", "coupled", "Hz", theirs0, ours0)

    # LPR unbalance whirls +z at Omega_L; HPR unbalance whirls in the HPR's sense (-z) at ratio x Omega_L
    crit_l = campbell_crossings(family(model.rotor, "+z", 1.0, model.lpr_nodes), 1.0, setup.grid)
    crit_h = campbell_crossings(family(model.rotor, "-z", 1.0, model.lpr_nodes), ratio, setup.grid)
    sec = f"Coupled critical speeds, rub spring {k:.3g} N/m, LPR speed in rpm"
    rows += pair_rows(sec, "LPR unb. (+z whirl)", "rpm", rub.criticals("coupled_rub", "LPR"), [c[0] for c in crit_l])
    rows += pair_rows(sec, "HPR unb. (-z whirl)", "rpm", rub.criticals("coupled_rub", "HPR"), [c[0] for c in crit_h])

    # which rotor carries the mode at each crossing: LPR share of the modal kinetic energy (rubsim's measure)
    def share_at(crossings, sense):
        shares = []
        for rpm, hz in crossings:
            candidates = lateral(modes_of(model.rotor, rpm * RPM, model.lpr_nodes, scan=True), sense)
            shares.append(min(candidates, key=lambda m: abs(m.frequency_hz - hz)).lpr_share)
        return shares

    sec = "Coupled crossings: LPR share of the modal kinetic energy"
    rows += pair_rows(sec, "LPR unb.", "-", rub.criticals("coupled_rub", "LPR", "lpr_energy_fraction"),
                      share_at(crit_l, "+z"))
    rows += pair_rows(sec, "HPR unb.", "-", rub.criticals("coupled_rub", "HPR", "lpr_energy_fraction"),
                      share_at(crit_h, "-z"))
    return rows, {"coupled, LPR unbalance (+z)": crit_l, "coupled, HPR unbalance (-z)": crit_h}


def print_table(rows: list[Row]) -> None:
    print(f"\nComparison rubsim vs ROSS {rs.__version__} (undamped), {datetime.date.today().isoformat()}")
    current = None
    width = max(len(r.quantity) for r in rows)
    for r in rows:
        if r.section != current:
            current = r.section
            print(f"\n{current}")
            print(f"  {'':<{width}} {'rubsim':>12} {'ROSS':>12} {'ROSS/rubsim-1':>14}")
        rel = r.rel()
        flag = "  <-- more than 0.1 %" if rel is not None and abs(rel) > 1e-3 else ""
        print(f"  {r.quantity:<{width}} {fmt(r.rubsim):>12} {fmt(r.ross):>12} "
              f"{'-' if rel is None else f'{rel:+.1e}':>14}{flag}")


def fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.4f}"


def main() -> None:
    global rs
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rotor", type=Path, default=DEFAULT_ROTOR, help="rotor TOML (default: %(default)s)")
    parser.add_argument("--rub-stiffness-n-m", type=float, default=5e7, help="coupled-case rub spring, N/m")
    parser.add_argument("--lpr-rpm", type=float, nargs="+", default=[0.0, 5000.0, 10000.0],
                        help="LPR speeds for the LPR-alone frequencies")
    parser.add_argument("--hpr-rpm", type=float, nargs="+", default=[0.0, 5000.0],
                        help="HPR own-spin speeds for the HPR-alone frequencies")
    parser.add_argument("--max-rpm", type=float, default=12000.0, help="highest LPR speed for critical speeds")
    parser.add_argument("--step-rpm", type=float, default=100.0, help="Campbell scan step before refinement")
    parser.add_argument("--max-hz", type=float, default=400.0, help="highest frequency listed in the table")
    parser.add_argument("--clamp-factor", type=float, default=1e7,
                        help="torsion clamp inertia as a multiple of the rotor's polar inertia")
    parser.add_argument("--skip-coupled", action="store_true", help="compare the rotors alone only")
    parser.add_argument("--csv", type=Path, help="also write the comparison table to this CSV file")
    args = parser.parse_args()

    rs = import_ross()
    config = tomllib.loads(args.rotor.read_text())
    rubsim = RubsimResults(os.environ.get("RUBSIM", str(DEFAULT_RUBSIM)), args.rotor, args.rub_stiffness_n_m,
                           args.max_rpm)
    setup = Setup(
        config=config,
        materials=make_materials(config),
        ratio=abs(config["speed_ratio"]),
        rub_k=args.rub_stiffness_n_m,
        grid=np.arange(args.step_rpm, args.max_rpm + 0.5 * args.step_rpm, args.step_rpm),
        max_rpm=args.max_rpm,
        max_hz=args.max_hz,
        rubsim=rubsim,
    )
    print(f"ROSS {rs.__version__}, rotor file {args.rotor}, speed ratio {config['speed_ratio']}, "
          f"rub spring {setup.rub_k:.4g} N/m, rubsim {rubsim.binary}")

    lpr_alone = single_rotor(config["lpr"], setup.materials)
    hpr_alone = single_rotor(config["hpr"], setup.materials)

    # the Campbell scans use ROSS's state matrix directly (fast path); it must give run_modal's frequencies
    slow = [m.frequency_hz for m in modes_of(lpr_alone, 5000.0 * RPM)][:20]
    fast = [m.frequency_hz for m in modes_of(lpr_alone, 5000.0 * RPM, scan=True)][:20]
    print(f"scan path vs run_modal (LPR, 5000 rpm, lowest 20 modes): max relative difference "
          f"{max(abs(a - b) / a for a, b in zip(slow, fast)):.1e}")

    rows = compare_alone_frequencies(setup, lpr_alone, hpr_alone, args.lpr_rpm, args.hpr_rpm)
    rows += compare_torsion(setup, args.clamp_factor)
    crit_rows, crossings = compare_alone_criticals(setup, lpr_alone, hpr_alone)
    rows += crit_rows
    if not args.skip_coupled:
        coupled_rows, coupled_crossings = compare_coupled(setup, lpr_alone, hpr_alone)
        rows += coupled_rows
        crossings.update(coupled_crossings)

    print_table(rows)
    print("\nROSS critical speeds (Campbell crossings): LPR rpm [HPR rpm for HPR unbalance] (Hz)")
    for name, found in crossings.items():
        hpr_excited = "HPR unbalance" in name
        print(f"  {name}: " + ", ".join(
            f"{rpm:.1f}" + (f" [{rpm * setup.ratio:.1f}]" if hpr_excited else "") + f" ({hz:.2f})"
            for rpm, hz in found))
    worst = max((abs(r.rel()) for r in rows if r.rel() is not None), default=float("nan"))
    print(f"\nlargest |relative difference|: {worst:.1e}  (rubsim outputs kept in {rubsim.work})")

    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["section", "quantity", "unit", "rubsim", "ross", "relative_difference"])
            for r in rows:
                writer.writerow([r.section, r.quantity, r.unit, r.rubsim, r.ross, r.rel()])


if __name__ == "__main__":
    main()
