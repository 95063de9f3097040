#!/usr/bin/env python3
"""ROSS 3.1.0 reference data for rubsim's new rotor topologies (tests/data/ross_topology.json).

Each case is a rotor file in tests/data/topology/. The ROSS model is built from the file (read with
tomllib), so changing a file changes the reference. The cases:

* cross_coupled:       one rotor on two bearings with cross-coupled stiffness and damping;
* speed_dependent:     one rotor on two bearings whose coefficients are speed tables (speeds_rpm);
* pedestal:            one rotor, one bearing on a pedestal mass with its own support to ground;
* inter_shaft:         LPR inside HPR, linked by an inter-shaft bearing, co-rotating at equal speed;
* inter_shaft_counter: the same rotor counter-rotating at equal speed (speed_ratio = -1).

For each case the script writes the damped lateral eigenvalues at the case's speeds, each with its
whirl sense about +z and its log decrement, and the synchronous forward critical speeds below 12 000 rpm
(damped frequency Im(lambda) / 2pi equal to the excitation frequency, bearing tables following the
speed). It prints sanity checks of the ROSS models themselves. See README.md next to this file.

The helpers that read the rotor file's mesh and build ROSS shafts, disks and gears come from
compare_campbell.py (imported, not copied). Run with Python >= 3.13 and ROSS 3.1.0.
"""

from __future__ import annotations

import argparse
import copy
import datetime
import json
import math
import platform
import sys
import time
import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare_campbell as cc  # noqa: E402  (sets the BLAS thread count before numpy loads)

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.linalg  # noqa: E402
from scipy.interpolate import PchipInterpolator  # noqa: E402

NDOF, RPM, locate = cc.NDOF, cc.RPM, cc.locate
REPO = cc.REPO
DATA = REPO / "tests" / "data" / "topology"
DEFAULT_OUT = REPO / "tests" / "data" / "ross_topology.json"

# Speeds (rpm of the LPR) at which the eigenvalues are tabulated, per case. speed_dependent's tables run
# 0..10000 rpm in steps of 2500: 2500 and 10000 are table points, 1200 and 6200 lie between points,
# 11500 is above the table (linear extrapolation with the end slope).
CASES = {
    "cross_coupled": [0.0, 3000.0, 6000.0, 9000.0],
    "speed_dependent": [0.0, 1200.0, 2500.0, 6200.0, 10000.0, 11500.0],
    "pedestal": [0.0, 5000.0],
    "inter_shaft": [0.0, 3000.0, 6000.0],
    "inter_shaft_counter": [0.0, 3000.0, 6000.0],
}

# Rotor-file key of each ROSS bearing coefficient. f = -K u - C u' with K = [[kxx, kxy], [kyx, kyy]] is
# also ROSS's convention (BearingElement.K adds +K to the left-hand side M u'' + C u' + K u = F).
COEFFICIENT_KEYS = {
    "kxx": "stiffness_xx_n_m",
    "kyy": "stiffness_yy_n_m",
    "kxy": "stiffness_xy_n_m",
    "kyx": "stiffness_yx_n_m",
    "cxx": "damping_xx_n_s_m",
    "cyy": "damping_yy_n_s_m",
    "cxy": "damping_xy_n_s_m",
    "cyx": "damping_yx_n_s_m",
}
DIRECT = ("kxx", "kyy", "cxx", "cyy")  # required; the cross-coupled ones default to 0

# |forward fraction - 1/2| below this is a straight-line orbit within rounding (symmetric supports at rest
# give real eigenvectors, 1e-11 here): whirl 0. Any other mode gets the sign of the comparison, however
# flat its ellipse; forward_fraction in the JSON says how flat.
STRAIGHT_TOL = 1e-6
DEGENERATE_RTOL = 1e-7  # two eigenvalues this close form a double root: any mix is an eigenvector
SCAN_MAX_HZ = 1000.0  # modes followed in the critical-speed scans (ranks above the excitation lines)

rs = None  # the ross module, set in main()


# --------------------------------------------------------------------------------------------------------
# Rotor file -> ROSS elements
# --------------------------------------------------------------------------------------------------------


def coefficient_arguments(entry: dict, where: str, tables: bool = True) -> dict:
    """ROSS BearingElement keyword arguments of one bearing / pedestal / inter-shaft entry.

    A coefficient is a number or, when the entry has `speeds_rpm`, a list of the same length. ROSS gets
    the speed axis in rad/s (`speed=`, the rotor-speed axis of ROSS 3.1.0, interpolated by PCHIP through
    the points, linearly for 2 points, extrapolated linearly with the end slope). kzz = 0: the axial
    direction stays free and its modes are dropped by the DOF-group classification.
    """
    speeds = entry.get("speeds_rpm")
    if speeds is not None and not tables:
        raise ValueError(f"{where}: speed tables are not allowed here (constant coefficients only)")
    if speeds is not None and any(b <= a for a, b in zip(speeds, speeds[1:])):
        raise ValueError(f"{where}: speeds_rpm must be strictly ascending")
    args = {}
    for ross_name, key in COEFFICIENT_KEYS.items():
        if ross_name in DIRECT and key not in entry:
            raise KeyError(f"{where}: {key} is required")
        value = entry.get(key, 0.0)
        if isinstance(value, list):
            if speeds is None or len(value) != len(speeds):
                raise ValueError(f"{where}: {key} is a list but does not match speeds_rpm")
            value = np.array(value, dtype=float)
        else:
            value = float(value)
        args[ross_name] = value
    args["kzz"] = 0.0
    args["speed"] = None if speeds is None else np.array(speeds, dtype=float) * RPM
    return args


def bearing_element(entry: dict, n: int, where: str, n_link: int | None = None, tables: bool = True):
    return rs.BearingElement(n=n, n_link=n_link, tag=where, **coefficient_arguments(entry, where, tables))


def shifted_disks(disks: list, offset: int) -> list:
    """Move disk elements to global ROSS node numbers (node + offset), as MultiRotor does for its driven rotor.

    A DiskElement keeps its node in n, n_l and n_r (plain attributes), so all three move.
    """
    for d in disks:
        d.n = d.n_l = d.n_r = d.n + offset
    return disks


_TWO_LINE_ROTOR = None  # the class, made on first use (it derives from rs.Rotor, so it needs ROSS imported)


def two_line_rotor_class():
    """A ROSS Rotor holding two separate shaft lines (LPR nodes 0..N_L-1, HPR nodes N_L..N-1).

    Rotor.__init__ lists its nodes as the left nodes of the elements plus the right node of the last one,
    so the LPR's last node is lost when a second line follows and the matrices come out 6 DOFs short
    (IndexError). MultiRotor has the same problem and solves it by overriding `_set_nodes` (and
    `_fix_nodes_pos` for the axial positions); this class does the same and nothing else. The assembly
    (M0, K0, G0, bearings, n_link blocks) is ROSS's own, and one speed multiplies the whole G, so the model
    is a co-rotating dual rotor at equal speed.
    """

    class _TwoLineRotor(rs.Rotor):
        def __init__(self, *args, line_starts: dict[int, float], **kwargs):
            self._line_starts = line_starts  # first element number of a line -> z of its first node
            super().__init__(*args, **kwargs)

        def _fix_nodes_pos(self, index, node, nodes_pos_l):
            if node in self._line_starts:  # a new line starts here, not at the previous line's end
                nodes_pos_l[index] = self._line_starts[node]

        def _set_nodes(self, df_shaft):
            position = {}
            for n_l, n_r, z_l, z_r in zip(df_shaft.n_l, df_shaft.n_r, df_shaft.nodes_pos_l, df_shaft.nodes_pos_r):
                position[int(n_l)], position[int(n_r)] = float(z_l), float(z_r)
            self.nodes = sorted(position)
            self.nodes_pos = [position[n] for n in self.nodes]
            self.center_line_pos = [0] * len(self.nodes)

    global _TWO_LINE_ROTOR
    if _TWO_LINE_ROTOR is None:
        _TWO_LINE_ROTOR = _TwoLineRotor
    return _TWO_LINE_ROTOR


@dataclass
class Model:
    rotor: object  # ROSS Rotor, _TwoLineRotor or MultiRotor
    description: str  # how the ROSS model is built (goes into the JSON)
    lpr_nodes: list[int]  # global ROSS node of each LPR node
    hpr_nodes: list[int] = field(default_factory=list)
    speed_ratio: float = 1.0  # signed Omega_H / Omega_L (1 for a single rotor)
    pedestals: dict = field(default_factory=dict)  # bearing name -> ROSS point-mass node
    table_bearings: list = field(default_factory=list)  # (name, ROSS BearingElement) with speed tables
    # modes already computed, by rpm; kept on the model (an id() key could be reused by a new
    # model once this one is garbage collected)
    cache: dict = field(default_factory=dict)
    groups: dict | None = None  # DOF groups of the rotor (dof_groups)


def check_file(config: dict, name: str) -> None:
    """The topology rules of the new rotor-file format that this script relies on."""
    single = "hpr" not in config
    if single and "speed_ratio" in config:
        raise ValueError(f"{name}: a single-rotor file must not give speed_ratio")
    if single and config.get("inter_shaft_bearings"):
        raise ValueError(f"{name}: inter-shaft bearings need an [hpr]")
    if "rub" in config:
        # the rub is nonlinear; its modal spring (Liu law at modal_penetration_m) is not part of these cases
        raise ValueError(f"{name}: topology.py models no rub section; omit [rub]")
    damping = config.get("damping", {})
    if any(damping.get(k, 0.0) != 0.0 for k in ("mass_proportional_1_s", "stiffness_proportional_s")):
        raise ValueError(f"{name}: the topology cases use no Rayleigh damping ([damping] zero)")


def build_model(config: dict, materials: dict, co_rotation_via_multirotor: bool = False) -> Model:
    """The ROSS model of a rotor file: Rotor (one rotor or co-rotating pair) or MultiRotor (counter-rotating).

    With co_rotation_via_multirotor, a co-rotating pair (speed_ratio = +1) is built as a MultiRotor whose
    gear ratio is flipped to -1, an independent second assembly used only as a sanity check.
    """
    if "hpr" not in config:
        return single_line_model(config, materials)
    ratio = float(config["speed_ratio"])
    if ratio == 1.0 and not co_rotation_via_multirotor:
        return single_line_model(config, materials)
    if ratio < 0 or (ratio == 1.0 and co_rotation_via_multirotor):
        return multirotor_model(config, materials, flip_to_co_rotation=ratio > 0)
    raise ValueError(f"speed_ratio {ratio}: ROSS 3.1.0 has one speed per Rotor (co-rotation only at +1) and "
                     "MultiRotor counter-rotates; other positive ratios are not expressible")


def single_line_model(config: dict, materials: dict) -> Model:
    """One ROSS Rotor: the LPR alone, or LPR and HPR as two shaft lines of one Rotor (co-rotation at +1).

    Node numbers: LPR nodes 0..N_L-1, HPR nodes N_L..N-1 (HPR elements numbered from N_L, so the node list
    has no gap), then one 3-DOF point-mass node per pedestal, N, N+1, ... in file order (ROSS places a
    node beyond the shaft nodes at DOF 6N + 3(n - N), so these numbers must follow without a gap).
    """
    lines = [("lpr", config["lpr"])] + ([("hpr", config["hpr"])] if "hpr" in config else [])
    shafts, disks, bearings, point_masses = [], [], [], []
    nodes, line_starts = {}, {}
    offset = 0
    for name, shaft in lines:
        count = len(cc.node_positions(shaft))
        nodes[name] = list(range(offset, offset + count))
        elements = cc.shaft_elements(shaft, materials)
        for i, e in enumerate(elements):
            e.n = offset + i
        if offset > 0:
            line_starts[offset] = shaft.get("start_z_m", 0.0) - config["lpr"].get("start_z_m", 0.0)
        shafts += elements
        disks += shifted_disks(cc.disk_elements(shaft), offset)
        offset += count
    next_free = offset  # first point-mass node
    pedestals, table_bearings = {}, []
    for name, shaft in lines:
        for b in shaft.get("bearings", []):
            where = f"{name}.bearings[{b.get('name', '?')}]"
            n = nodes[name][locate(shaft, b)]
            if "pedestal" in b:
                p, next_free = next_free, next_free + 1
                pedestal = b["pedestal"]
                bearing = bearing_element(b, n, where, n_link=p)
                bearings += [bearing, bearing_element(pedestal, p, where + ".pedestal", tables=False)]
                point_masses.append(rs.PointMass(n=p, m=float(pedestal["mass_kg"]), tag=where + " mass"))
                pedestals[b.get("name", where)] = p
            else:
                bearing = bearing_element(b, n, where)
                bearings.append(bearing)
            if "speeds_rpm" in b:
                table_bearings.append((b.get("name", where), bearing))
    for ib in config.get("inter_shaft_bearings", []):
        where = f"inter_shaft_bearings[{ib.get('name', '?')}]"
        a = nodes["lpr"][locate(config["lpr"], ib, "lpr_node", "lpr_z_m")]
        h = nodes["hpr"][locate(config["hpr"], ib, "hpr_node", "hpr_z_m")]
        # n = LPR node, n_link = HPR node: ROSS's block [[K, -K], [-K, K]] on (u_lpr, u_hpr) is exactly
        # f_lpr = -K (u_lpr - u_hpr), f_hpr = -f_lpr (and the same for C)
        bearings.append(bearing_element(ib, a, where, n_link=h, tables=False))

    if len(lines) == 1:
        rotor = rs.Rotor(shafts, disks, bearings, point_masses)
        description = f"ross.Rotor: LPR shaft nodes 0..{offset - 1}"
    else:
        rotor = two_line_rotor_class()(shafts, disks, bearings, point_masses, line_starts=line_starts)
        description = (f"one ross.Rotor with two shaft lines (subclass overriding only _set_nodes and "
                       f"_fix_nodes_pos, as MultiRotor does): LPR nodes {nodes['lpr'][0]}..{nodes['lpr'][-1]}, "
                       f"HPR nodes {nodes['hpr'][0]}..{nodes['hpr'][-1]}; inter-shaft bearings as "
                       f"BearingElement(n=LPR node, n_link=HPR node); one speed for all of G (co-rotation, "
                       f"speed_ratio = +1)")
    description += "".join(f"; pedestal of {k}: BearingElement(n=shaft node, n_link={p}, bearing coefficients) + "
                           f"PointMass(n={p}, m=mass_kg) + BearingElement(n={p}, pedestal coefficients) to ground"
                           for k, p in pedestals.items())
    return Model(rotor, description, nodes["lpr"], nodes.get("hpr", []), float(config.get("speed_ratio", 1.0)),
                 pedestals, table_bearings)


def multirotor_model(config: dict, materials: dict, flip_to_co_rotation: bool = False) -> Model:
    """LPR (driving) and HPR (driven) in a ROSS MultiRotor with an inert gear pair; links through its hooks.

    MultiRotor turns the driven rotor at -(n_LPR / n_HPR) x the LPR speed: G = diag(G_L, -i G_H), and the
    HPR's bearing tables are read at i x the LPR speed. The gear pair is there only to define i: the first
    disk of each rotor becomes a GearElement with the same m, Id, Ip, and the mesh stiffness is zero
    (compare_campbell.py checks that this reproduces the rotors alone). MultiRotor assembles each rotor
    separately, so an inter-shaft bearing cannot be an element; its [[K, -K], [-K, K]] (and C) block, taken
    from a ROSS BearingElement(n=LPR node, n_link=HPR node), is added through MultiRotor's coupling hooks
    add_coupling_stiffness / add_coupling_damping (where it adds the gear mesh).

    flip_to_co_rotation sets the mesh's gear ratio to -1 after construction: then G = diag(G_L, +G_H) and
    the HPR bearings are read at -Omega (harmless for constant coefficients). Only a sanity check uses it.
    """
    lpr, hpr = config["lpr"], config["hpr"]
    for name, shaft in (("lpr", lpr), ("hpr", hpr)):
        if any("pedestal" in b for b in shaft.get("bearings", [])):
            # MultiRotor joins the two rotors' matrices block by block with 6 DOFs per node: a 3-DOF
            # point-mass node of the driving rotor would shift every driven DOF
            raise ValueError(f"{name}: pedestals are not supported in a MultiRotor (counter-rotating) model")
    teeth_l, teeth_h = cc.gear_teeth_for(-abs(float(config["speed_ratio"])))
    rotors = []
    for name, shaft, teeth in (("lpr", lpr, teeth_l), ("hpr", hpr, teeth_h)):
        bearings = [bearing_element(b, locate(shaft, b), f"{name}.bearings[{b.get('name', '?')}]")
                    for b in shaft.get("bearings", [])]
        rotors.append(rs.Rotor(cc.shaft_elements(shaft, materials), cc.disk_elements(shaft, teeth), bearings))
    rotor_l, rotor_h = rotors
    gear_l = next(d for d in rotor_l.disk_elements if isinstance(d, rs.GearElement))
    gear_h = next(d for d in rotor_h.disk_elements if isinstance(d, rs.GearElement))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # fake gear geometry: contact-ratio warnings are irrelevant here
        multi = rs.MultiRotor(rotor_l, rotor_h, coupled_nodes=(gear_l.n, gear_h.n), gear_mesh_stiffness=0.0)
    lpr_nodes, hpr_nodes = list(rotor_l.nodes), list(multi.driven_nodes)

    blocks = []
    for ib in config.get("inter_shaft_bearings", []):
        where = f"inter_shaft_bearings[{ib.get('name', '?')}]"
        a = lpr_nodes[locate(lpr, ib, "lpr_node", "lpr_z_m")]
        h = hpr_nodes[locate(hpr, ib, "hpr_node", "hpr_z_m")]
        link = bearing_element(ib, a, where, n_link=h, tables=False)
        dofs = [NDOF * a, NDOF * a + 1, NDOF * a + 2, NDOF * h, NDOF * h + 1, NDOF * h + 2]
        blocks.append((dofs, link.K(0.0), link.C(0.0)))
    mesh_k, mesh_c = multi.add_coupling_stiffness, multi.add_coupling_damping

    def add_links_k(k0):
        k0 = mesh_k(k0)
        for dofs, k, _ in blocks:
            k0[np.ix_(dofs, dofs)] += k
        return k0

    def add_links_c(c0):
        c0 = mesh_c(c0)
        for dofs, _, c in blocks:
            c0[np.ix_(dofs, dofs)] += c
        return c0

    multi.add_coupling_stiffness, multi.add_coupling_damping = add_links_k, add_links_c
    if flip_to_co_rotation:
        multi.mesh.gear_ratio = -multi.mesh.gear_ratio
    ratio = -float(multi.mesh.gear_ratio)
    description = (f"ross.MultiRotor(LPR driving, HPR driven, GearElements {teeth_l}/{teeth_h} teeth on the first "
                   f"disks, gear_mesh_stiffness=0): HPR at {ratio:+g} x LPR speed, G = diag(G_L, {ratio:+g} G_H); "
                   f"LPR nodes {lpr_nodes[0]}..{lpr_nodes[-1]}, HPR nodes {hpr_nodes[0]}..{hpr_nodes[-1]}; "
                   f"inter-shaft bearings: the K and C blocks of BearingElement(n=LPR node, n_link=HPR node) "
                   f"added through add_coupling_stiffness / add_coupling_damping")
    table_bearings = [(b.tag, b) for r in rotors for b in r.bearing_elements if b.speed is not None]
    return Model(multi, description, lpr_nodes, hpr_nodes, ratio, {}, table_bearings)


# --------------------------------------------------------------------------------------------------------
# Modes
# --------------------------------------------------------------------------------------------------------


@dataclass
class Modes:
    evalues: np.ndarray  # lateral eigenvalues (rad/s), Im > 0, ascending Im
    forward: np.ndarray  # share of the translational motion whirling about +z (all nodes, pedestals too)
    forward_shaft: np.ndarray  # the same over the shaft nodes only
    whirl: list  # +1 about +z, -1 about -z, 0 undefined (double root, or a straight orbit within rounding)
    log_dec: np.ndarray  # -2 pi Re(lambda) / Im(lambda), as ROSS's run_modal
    lpr_share: np.ndarray  # share of the modal kinetic energy v* M v in the LPR's DOFs
    pedestal_share: np.ndarray  # share in the pedestal masses' DOFs

    @property
    def hz(self) -> np.ndarray:
        return self.evalues.imag / (2 * math.pi)


def dof_groups(rotor) -> dict:
    """Global DOF indices of each family, from the elements' own ROSS mapping (shaft nodes and point masses)."""
    index = {}
    for e in [*rotor.shaft_elements, *rotor.point_mass_elements]:
        index.update(e.dof_global_index)
    shaft_nodes = sorted({int(k.split("_")[1]) for k in index if k.startswith("theta_")})
    all_nodes = sorted({int(k.split("_")[1]) for k in index if k.startswith("x_")})
    group = {
        "lateral": [v for k, v in index.items() if k.split("_")[0] in ("x", "y", "alpha", "beta")],
        "axial": [v for k, v in index.items() if k.startswith("z_")],
        "torsional": [v for k, v in index.items() if k.startswith("theta_")],
        "x": [index[f"x_{n}"] for n in all_nodes],
        "y": [index[f"y_{n}"] for n in all_nodes],
        "shaft": [all_nodes.index(n) for n in shaft_nodes],
        "pedestal": [v for e in rotor.point_mass_elements for v in e.dof_global_index.values()],
    }
    if sorted(group["lateral"] + group["axial"] + group["torsional"]) != list(range(rotor.ndof)):
        raise RuntimeError("the DOF groups do not cover the model's DOFs exactly once")
    return group


def modes_at(model: Model, rpm: float, max_hz: float = SCAN_MAX_HZ) -> Modes:
    """Damped lateral modes of the ROSS model at an LPR speed (rpm) up to max_hz, from ROSS's state matrix.

    rotor.A(speed) is the matrix ROSS's run_modal decomposes (with scipy.linalg.eig); it evaluates every
    bearing table at the rotor speed (frequency = speed, and speed tables follow the speed). Kind by the
    dominant DOF group as in compare_campbell.py (eigen_kinds). Whirl from |X + iY| vs |X - iY| summed
    over the nodes: a node's orbit Re[(X, Y) e^(lambda t)] has a +z circular part |X + iY|/2 and a -z
    part |X - iY|/2, whatever the decay.
    """
    if rpm not in model.cache:
        pairs = eigen_kinds(model, rpm, max(SCAN_MAX_HZ, max_hz))  # also sets model.groups
        groups = model.groups
        mass = model.rotor.M(0.0)  # no bearing mass coefficients: M does not depend on speed
        lpr_dofs = np.concatenate([np.arange(NDOF * n, NDOF * n + NDOF) for n in model.lpr_nodes])
        values, forward, forward_shaft, lpr_share, pedestal_share = [], [], [], [], []
        for lam, v, kind in pairs:
            if kind != "lateral":
                continue
            kinetic = np.real(np.conj(v) * (mass @ v))
            lpr_share.append(kinetic[lpr_dofs].sum() / kinetic.sum())
            pedestal_share.append(kinetic[groups["pedestal"]].sum() / kinetic.sum())
            x, y = v[groups["x"]], v[groups["y"]]
            plus, minus = np.abs(x + 1j * y) ** 2, np.abs(x - 1j * y) ** 2
            s = groups["shaft"]
            values.append(lam)
            forward.append(plus.sum() / (plus.sum() + minus.sum()))
            forward_shaft.append(plus[s].sum() / (plus[s].sum() + minus[s].sum()))
        values = np.array(values)
        whirl = []
        for i, (lam, f) in enumerate(zip(values, forward)):
            double = any(abs(lam - other) <= DEGENERATE_RTOL * abs(lam) for k, other in enumerate(values) if k != i)
            whirl.append(0 if double or abs(f - 0.5) < STRAIGHT_TOL else (1 if f > 0.5 else -1))
        log_dec = -2 * math.pi * values.real / values.imag
        model.cache[rpm] = Modes(values, np.array(forward), np.array(forward_shaft), whirl, log_dec,
                                 np.array(lpr_share), np.array(pedestal_share))
    full = model.cache[rpm]
    n = int(np.sum(full.hz <= max_hz))  # ascending Im: the first n
    return Modes(full.evalues[:n], full.forward[:n], full.forward_shaft[:n], full.whirl[:n], full.log_dec[:n],
                 full.lpr_share[:n], full.pedestal_share[:n])


def eigen_kinds(model: Model, rpm: float, max_hz: float) -> list[tuple[complex, np.ndarray, str]]:
    """All eigenpairs of rotor.A with 0.1 < |lambda| and 0 < Im < max_hz, ascending Im, with their kind.

    |lambda| <= 0.1 rad/s are the rigid-body roots (free axial and torsional motion), dropped as ROSS does.
    Kind: the largest share of |v|^2 among lateral (x, y, alpha, beta), axial (z) and torsional (theta)
    DOFs; in this linear model of cylindrical elements the three families are uncoupled.
    """
    if model.groups is None:
        model.groups = dof_groups(model.rotor)
    evalues, evectors = scipy.linalg.eig(model.rotor.A(rpm * RPM))
    keep = np.where((evalues.imag > 0) & (np.abs(evalues) > 1e-1) & (evalues.imag < 2 * math.pi * max_hz))[0]
    keep = keep[np.argsort(evalues[keep].imag)]
    out = []
    for j in keep:
        v = evectors[: model.rotor.ndof, j]
        power = np.abs(v) ** 2
        shares = {kind: power[model.groups[kind]].sum() for kind in ("lateral", "axial", "torsional")}
        out.append((evalues[j], v, max(shares, key=shares.get)))
    return out


# --------------------------------------------------------------------------------------------------------
# Critical speeds
# --------------------------------------------------------------------------------------------------------


def excitations(model: Model) -> list[tuple[str, float, int]]:
    """(exciting rotor, |Omega_r / Omega_L|, whirl sense about +z of its unbalance) for each rotor.

    A co-rotating HPR at +1 excites the LPR's own line in the same sense, so it adds nothing; a
    counter-rotating HPR excites f = |speed_ratio| Omega_L / 2pi whirling about -z.
    """
    lines = [("lpr", 1.0, 1)]
    if model.hpr_nodes and model.speed_ratio < 0:
        lines.append(("hpr", abs(model.speed_ratio), -1))
    return lines


def critical_speeds(model: Model, max_rpm: float, step_rpm: float) -> tuple[list[dict], list[dict]]:
    """Crossings of the lateral eigenvalues with each excitation line f = slope * Omega_L / 2pi.

    The k-th lateral mode by ascending Im(lambda) (both whirl senses together) is continuous in speed, and
    a branch meets the line exactly when one rank does, so every crossing is found on the scan and refined
    by Brent's method (compare_campbell.campbell_crossings). Ranking all lateral modes rather than one
    whirl family avoids modes that change family with speed (elliptical orbits on anisotropic bearings).
    The mode at the crossing is then classified: it is a critical speed of the rotor whose line it is on
    and whose spin sense it whirls in (with speed_ratio = -1 both rotors share one line and the whirl
    tells them apart). Returns (critical speeds, other crossings).
    """
    grid = np.arange(step_rpm, max_rpm + 0.5 * step_rpm, step_rpm)
    critical, other = [], []
    for slope in sorted({line[1] for line in excitations(model)}):
        senses = {sense: rotor for rotor, s, sense in excitations(model) if s == slope}
        for rpm, hz in cc.campbell_crossings(lambda r: list(modes_at(model, r).hz), slope, grid):
            modes = modes_at(model, rpm)
            k = int(np.argmin(np.abs(modes.hz - hz)))
            if abs(modes.hz[k] - hz) > 1e-8 * hz:
                # a rank whose mode left the list (e.g. turned overdamped) would jump: not a real crossing
                raise RuntimeError(f"no lateral mode at the crossing {rpm:.3f} rpm, {hz:.3f} Hz")
            row = {
                "excitation": senses.get(modes.whirl[k], "/".join(senses.values())),
                "lpr_speed_rpm": rpm,
                "frequency_hz": float(modes.hz[k]),
                "mode_index": k,
                "whirl": modes.whirl[k],
                "forward_fraction": float(modes.forward[k]),
                "log_decrement": float(modes.log_dec[k]),
                "eigenvalue": [float(modes.evalues[k].real), float(modes.evalues[k].imag)],
            }
            if model.hpr_nodes:
                row["lpr_energy_fraction"] = float(modes.lpr_share[k])
            if model.pedestals:
                row["pedestal_energy_fraction"] = float(modes.pedestal_share[k])
            (critical if modes.whirl[k] in senses else other).append(row)
    return critical, other


def ross_native_criticals(model: Model, max_rpm: float, num_modes: int) -> tuple[np.ndarray, int]:
    """ROSS's own run_critical_speed (Newton per sorted mode on Omega = wd_i(Omega)): a second opinion.

    Its Newton iteration sometimes runs away on a high mode ("Failed to converge"); then fewer modes are
    asked for. Returns (critical speeds in rpm up to max_rpm, num_modes that worked).
    """
    for count in sorted({num_modes, 24, 16}, reverse=True):
        if count > num_modes:
            continue
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                result = model.rotor.run_critical_speed(num_modes=count, rtol=1e-10)
        except RuntimeError:
            continue
        wd = np.asarray(result.wd()) / RPM
        return wd[(wd > 0) & (wd <= max_rpm)], count
    return np.array([]), 0


# --------------------------------------------------------------------------------------------------------
# Sanity checks of the ROSS models
# --------------------------------------------------------------------------------------------------------


def closest_relative(a: np.ndarray, b: np.ndarray) -> float:
    """max over a of min over b of |a_i - b_j| / |a_i| (how well b contains every value of a)."""
    if len(a) == 0:
        return 0.0
    return float(max(np.min(np.abs(b - x)) / abs(x) for x in a))


def paired_relative(a: np.ndarray, b: np.ndarray) -> float:
    """max |a_k - b_k| / |a_k| over equally long, equally sorted lists (inf if the lengths differ)."""
    if len(a) != len(b):
        return math.inf
    return float(np.max(np.abs(a - b) / np.abs(a))) if len(a) else 0.0


def check_against_run_modal(model: Model, rpm: float, checks: dict, name: str) -> None:
    """Our eig of rotor.A against ROSS's run_modal(sparse=False): eigenvalues, log dec and whirl labels."""
    ours = modes_at(model, rpm, max_hz=400.0)
    modal = model.rotor.run_modal(rpm * RPM, num_modes=2 * model.rotor.ndof, sparse=False)
    count = len(modal.wd)
    ross_values = modal.evalues[:count]
    diff = closest_relative(ours.evalues, ross_values)
    ross_log_dec = np.array([modal.log_dec[int(np.argmin(np.abs(ross_values - lam)))] for lam in ours.evalues])
    log_dec_diff = float(np.max(np.abs(ross_log_dec - ours.log_dec))) if len(ours.log_dec) else 0.0
    labels = modal.whirl_direction()
    compared = disagree = 0
    for lam, w in zip(ours.evalues, ours.whirl):
        label = labels[int(np.argmin(np.abs(ross_values - lam)))]
        if w != 0 and label in ("Forward", "Backward"):  # ROSS says "Mixed" for orbits it cannot call
            compared += 1
            disagree += (label == "Forward") != (w > 0)
    print(f"  [{name}] eig(rotor.A) vs run_modal at {rpm:.0f} rpm: eigenvalues {diff:.1e}, "
          f"log dec {log_dec_diff:.1e} (absolute), whirl labels disagreeing {disagree} of {compared}")
    checks[f"run_modal_vs_eig_{rpm:.0f}rpm"] = {"max_relative": diff, "log_dec_max_abs": log_dec_diff,
                                                "whirl_compared": compared, "whirl_disagreements": disagree}


def isotropic_pairs_check(config: dict, materials: dict, checks: dict) -> None:
    """cross_coupled with the cross terms set to 0 and kyy = kxx, cyy = cxx: the classic FW/BW pairs.

    Expected: at rest every root is double (a circular mode of either sense); at speed the pairs split into
    one circular forward and one circular backward whirl (forward fraction exactly 0 or 1).
    """
    iso = copy.deepcopy(config)
    for b in iso["lpr"]["bearings"]:
        for key in ("stiffness_xy_n_m", "stiffness_yx_n_m", "damping_xy_n_s_m", "damping_yx_n_s_m"):
            b[key] = 0.0
        b["stiffness_yy_n_m"], b["damping_yy_n_s_m"] = b["stiffness_xx_n_m"], b["damping_xx_n_s_m"]
    model = build_model(iso, materials)
    rest = modes_at(model, 0.0, max_hz=400.0).evalues
    pair_gap = float(np.max(np.abs(rest[0::2] - rest[1::2]) / np.abs(rest[0::2]))) if len(rest) % 2 == 0 else math.inf
    spin = modes_at(model, 3000.0, max_hz=400.0)
    circularity = float(np.max(np.minimum(spin.forward, 1 - spin.forward)))
    fw, bw = spin.whirl.count(1), spin.whirl.count(-1)
    print(f"  [cross_coupled] isotropic, no cross terms: 0 rpm {len(rest)} roots in pairs, max pair gap "
          f"{pair_gap:.1e}; 3000 rpm: {fw} FW + {bw} BW, max |orbit - circle| (min(f, 1 - f)) {circularity:.1e}")
    checks["isotropic_without_cross_terms"] = {"pair_gap_0rpm": pair_gap, "circularity_3000rpm": circularity,
                                               "forward_3000rpm": fw, "backward_3000rpm": bw}


def speed_table_check(config: dict, materials: dict, speeds: list[float], checks: dict) -> None:
    """speed_dependent: at each speed the model equals constant coefficients interpolated independently.

    Our own interpolation of the file's tables: scipy's PchipInterpolator on the rpm axis (PCHIP is
    invariant to scaling the axis, so rpm vs ROSS's rad/s does not matter), linear for 2 points, and
    linear extrapolation with the end slope of the interpolant outside.
    """
    def own(table_rpm, values, rpm):
        x, y = np.asarray(table_rpm, float), np.asarray(values, float)
        if len(x) == 2:
            slope = (y[1] - y[0]) / (x[1] - x[0])
            return float(y[0] + slope * (rpm - x[0]))
        p = PchipInterpolator(x, y)
        if rpm < x[0]:
            return float(y[0] + p.derivative()(x[0]) * (rpm - x[0]))
        if rpm > x[-1]:
            return float(y[-1] + p.derivative()(x[-1]) * (rpm - x[-1]))
        return float(p(rpm))

    model = build_model(config, materials)
    ross_bearings = dict(model.table_bearings)
    worst, worst_coefficient = 0.0, 0.0
    for rpm in speeds:
        frozen = copy.deepcopy(config)
        for b in frozen["lpr"]["bearings"]:
            table = b.pop("speeds_rpm", None)
            if table is None:
                continue
            for ross_name, key in COEFFICIENT_KEYS.items():
                if isinstance(b.get(key), list):
                    b[key] = own(table, b[key], rpm)
                    ross_value = float(getattr(ross_bearings[b["name"]], f"{ross_name}_interpolated")(speed=rpm * RPM))
                    worst_coefficient = max(worst_coefficient, abs(ross_value - b[key]) / abs(b[key]))
        ours = modes_at(build_model(frozen, materials), rpm, max_hz=400.0).evalues
        theirs = modes_at(model, rpm, max_hz=400.0).evalues
        worst = max(worst, paired_relative(ours, theirs))
    print(f"  [speed_dependent] tables vs constant coefficients from our own PCHIP / end-slope extrapolation at "
          f"{', '.join(f'{s:.0f}' for s in speeds)} rpm: max relative difference of the coefficients "
          f"{worst_coefficient:.1e}, of the eigenvalues {worst:.1e}")
    checks["tables_vs_own_interpolation"] = {"max_relative": worst, "coefficients_max_relative": worst_coefficient}


def pedestal_check(config: dict, materials: dict, checks: dict) -> None:
    """pedestal: a very stiff support reproduces the bearing grounded directly (error ~ k_bearing / k_support)."""
    grounded = copy.deepcopy(config)
    for b in grounded["lpr"]["bearings"]:
        b.pop("pedestal", None)
    reference = modes_at(build_model(grounded, materials), 5000.0, max_hz=400.0).evalues
    result = {}
    for k_support in (1e10, 1e11, 1e12):
        stiff = copy.deepcopy(config)
        for b in stiff["lpr"]["bearings"]:
            if "pedestal" in b:
                b["pedestal"]["stiffness_xx_n_m"] = b["pedestal"]["stiffness_yy_n_m"] = k_support
        values = modes_at(build_model(stiff, materials), 5000.0, max_hz=400.0).evalues
        result[f"{k_support:.0e}"] = paired_relative(reference, values)
    print("  [pedestal] support stiffness -> grounded bearing (5000 rpm, all modes below 400 Hz): max relative "
          "difference " + ", ".join(f"{v:.1e} at k_s = {k} N/m" for k, v in result.items()))
    checks["stiff_support_vs_grounded"] = result


def inter_shaft_checks(config: dict, materials: dict, checks: dict, name: str) -> None:
    """Link 0 gives the two rotors alone; co-rotation built two independent ways agrees; rest is sign-free."""
    ratio = float(config["speed_ratio"])
    free = copy.deepcopy(config)
    for ib in free.get("inter_shaft_bearings", []):
        for key in COEFFICIENT_KEYS.values():
            ib[key] = 0.0
    lpr_alone = {k: v for k, v in free.items() if k not in ("hpr", "speed_ratio", "inter_shaft_bearings")}
    hpr_alone = {k: v for k, v in lpr_alone.items() if k != "lpr"} | {"lpr": free["hpr"]}
    worst = 0.0
    for rpm in (0.0, 3000.0):
        both = modes_at(build_model(free, materials), rpm, max_hz=400.0)
        alone_l = modes_at(build_model(lpr_alone, materials), rpm, max_hz=400.0)
        # the HPR alone spins about +z in its own Rotor; at a negative ratio its whirl is mirrored, which
        # changes no eigenvalue (Im > 0 is listed either way), so |ratio| x the LPR speed is compared
        alone_h = modes_at(build_model(hpr_alone, materials), abs(ratio) * rpm, max_hz=400.0)
        union = np.concatenate([alone_l.evalues, alone_h.evalues])
        union = union[np.argsort(union.imag)]
        worst = max(worst, paired_relative(union, both.evalues))
    print(f"  [{name}] link coefficients 0 vs LPR alone + HPR alone (0, 3000 rpm): max relative {worst:.1e}")
    checks["zero_link_vs_rotors_alone"] = {"max_relative": worst}

    if ratio == 1.0:
        one = modes_at(build_model(config, materials), 3000.0, max_hz=400.0)
        two = modes_at(build_model(config, materials, co_rotation_via_multirotor=True), 3000.0, max_hz=400.0)
        diff = paired_relative(one.evalues, two.evalues)
        print(f"  [{name}] co-rotation as one Rotor vs MultiRotor with gear ratio flipped to -1 (3000 rpm): "
              f"max relative {diff:.1e}")
        checks["one_rotor_vs_flipped_multirotor_3000rpm"] = {"max_relative": diff}
    if ratio == -1.0:
        # the counter-rotating MultiRotor against a second construction: the co-rotating one-Rotor model
        # with its HPR gyroscopic block negated (G is block-diagonal by rotor: the link has no G), which is
        # G = diag(G_L, -G_H) with the inter-shaft bearing assembled by ROSS's n_link instead of the hooks
        same = copy.deepcopy(config)
        same["speed_ratio"] = 1.0
        mirrored = build_model(same, materials)
        hpr_dofs = np.concatenate([np.arange(NDOF * n, NDOF * n + NDOF) for n in mirrored.hpr_nodes])
        mirrored.rotor.G0[np.ix_(hpr_dofs, hpr_dofs)] *= -1.0
        a = modes_at(build_model(config, materials), 3000.0, max_hz=400.0)
        b = modes_at(mirrored, 3000.0, max_hz=400.0)
        diff = paired_relative(a.evalues, b.evalues)
        print(f"  [{name}] MultiRotor vs one Rotor with the HPR's G block negated (3000 rpm): max relative "
              f"{diff:.1e}, whirl labels equal: {a.whirl == b.whirl}")
        checks["multirotor_vs_negated_hpr_gyroscopics_3000rpm"] = {"max_relative": diff,
                                                                  "same_whirl": a.whirl == b.whirl}
    counter = copy.deepcopy(config)
    counter["speed_ratio"] = -abs(ratio) if ratio > 0 else abs(ratio)
    if abs(counter["speed_ratio"]) == 1.0:  # the opposite sense at rest: G does not act, same eigenvalues
        a = modes_at(build_model(config, materials), 0.0, max_hz=400.0).evalues
        b = modes_at(build_model(counter, materials), 0.0, max_hz=400.0).evalues
        diff = paired_relative(a, b)
        print(f"  [{name}] at rest, speed_ratio {ratio:+g} vs {counter['speed_ratio']:+g} (the other ROSS "
              f"model): max relative {diff:.1e}")
        checks["rest_independent_of_rotation_sense"] = {"max_relative": diff}


# --------------------------------------------------------------------------------------------------------
# One case
# --------------------------------------------------------------------------------------------------------


def run_case(name: str, speeds: list[float], args) -> dict:
    path = DATA / f"{name}.toml"
    config = tomllib.loads(path.read_text())
    check_file(config, path.name)
    materials = cc.make_materials(config)
    model = build_model(config, materials)
    started = time.time()
    print(f"\n{name} ({path.relative_to(REPO)}): {model.description}")

    per_speed = []
    for rpm in speeds:
        modes = modes_at(model, rpm, max_hz=args.max_hz)
        above = modes_at(model, rpm, max_hz=SCAN_MAX_HZ).hz
        margin_above = float(above[len(modes.hz)]) if len(above) > len(modes.hz) else None
        entry = {
            "lpr_speed_rpm": rpm,
            "eigenvalues_rad_s": [[float(v.real), float(v.imag)] for v in modes.evalues],
            "whirl": modes.whirl,
            "forward_fraction": [float(f) for f in modes.forward],
            "log_decrement": [float(d) for d in modes.log_dec],
            "next_lateral_mode_above_cutoff_hz": margin_above,
        }
        if model.hpr_nodes:
            entry["lpr_energy_fraction"] = [float(x) for x in modes.lpr_share]
        if model.pedestals:
            entry["pedestal_energy_fraction"] = [float(x) for x in modes.pedestal_share]
        if model.hpr_nodes:
            entry["hpr_speed_rpm"] = model.speed_ratio * rpm
        if model.table_bearings:  # ROSS's interpolated coefficients, to check an interpolation on its own
            entry["bearing_coefficients"] = {
                tag: {c: float(getattr(b, f"{c}_interpolated")(speed=rpm * RPM)) for c in COEFFICIENT_KEYS}
                for tag, b in model.table_bearings
            }
        per_speed.append(entry)
        ambiguous = sum(1 for w in modes.whirl if w == 0)
        # how clear the whirl labels are: the flattest labelled orbit, the roundest unlabelled one
        labelled = min((abs(f - 0.5) for f, w in zip(modes.forward, modes.whirl) if w != 0), default=0.5)
        unlabelled = max((abs(f - 0.5) for f, w in zip(modes.forward, modes.whirl) if w == 0), default=0.0)
        mixed = sum(1 for f, g in zip(modes.forward, modes.forward_shaft) if (f - 0.5) * (g - 0.5) < 0)
        print(f"  {rpm:7.0f} rpm: {len(modes.hz)} lateral modes up to {args.max_hz:.0f} Hz "
              f"(highest {modes.hz[-1]:.2f} Hz, next {margin_above} Hz); whirl undefined for {ambiguous}; "
              f"|forward fraction - 1/2| >= {labelled:.1e} labelled, <= {unlabelled:.1e} unlabelled"
              + (f"; {mixed} mode(s) whose shaft-only whirl differs" if mixed else ""))
        print("           Hz (whirl F/B/?): " + " ".join(f"{h:.2f}{'?FB'[w]}" for h, w in zip(modes.hz, modes.whirl)))
        if model.pedestals:
            print("           pedestal energy share: " + " ".join(f"{x:.2f}" for x in modes.pedestal_share))
        if model.hpr_nodes:
            print("           LPR energy share: " + " ".join(f"{x:.2f}" for x in modes.lpr_share))

    critical, other = critical_speeds(model, args.max_rpm, args.step_rpm)
    for c in critical:
        print(f"  critical ({c['excitation']} unbalance): {c['lpr_speed_rpm']:.3f} rpm, {c['frequency_hz']:.3f} Hz, "
              f"mode {c['mode_index']}, forward fraction {c['forward_fraction']:.3f}, log dec {c['log_decrement']:.4f}")
    for c in other:
        print(f"  (crossing with {c['excitation']} line, not forward: {c['lpr_speed_rpm']:.3f} rpm, "
              f"whirl {c['whirl']})")

    checks = {}
    check_against_run_modal(model, speeds[-1], checks, name)
    if not args.skip_native:
        # ROSS's own critical-speed search (Newton on Omega = wd_i(Omega) for each sorted mode, all kinds,
        # any whirl, the driving speed's line only) is a second opinion: each of our crossings of the line
        # f = Omega_L / 2pi must be among its damped (wd) results
        native, count = ross_native_criticals(model, args.max_rpm, args.native_modes)
        ours = np.array([c["lpr_speed_rpm"] for c in critical + other
                         if abs(c["frequency_hz"] - c["lpr_speed_rpm"] / 60.0) < 1e-6 * c["frequency_hz"]])
        diff = closest_relative(ours, native) if len(native) else math.inf
        extra = []
        for w in native:  # ROSS roots that are not lateral crossings of ours: say what kind of mode they are
            if len(ours) and np.min(np.abs(ours - w)) < 1e-6 * w:
                continue
            lam, _, kind = min(eigen_kinds(model, float(w), SCAN_MAX_HZ), key=lambda e: abs(e[0].imag - w * RPM))
            extra.append(f"{w:.3f} rpm: {kind}")
        print(f"  [{name}] run_critical_speed (num_modes {count}, wd, rtol 1e-10): "
              f"{', '.join(f'{w:.3f}' for w in sorted(native))} rpm; ours ({len(ours)}) within {diff:.1e} of them"
              + (f"; the others are {', '.join(extra)}" if extra else ""))
        checks["run_critical_speed_contains_ours"] = {"max_relative": diff, "num_modes": count}
    if name == "cross_coupled":
        isotropic_pairs_check(config, materials, checks)
    elif name == "speed_dependent":
        speed_table_check(config, materials, speeds, checks)
    elif name == "pedestal":
        pedestal_check(config, materials, checks)
    elif model.hpr_nodes:
        inter_shaft_checks(config, materials, checks, name)
    print(f"  ({time.time() - started:.0f} s)")

    return {
        "rotor_file": str(path.relative_to(REPO)),
        "title": config.get("title", ""),
        "ross_model": model.description,
        "speed_ratio": config.get("speed_ratio"),
        "speeds": per_speed,
        "critical_speeds": critical,
        "other_synchronous_crossings": other,
        "sanity_checks": checks,
    }


NOTES = {
    "units": "eigenvalues [Re, Im] in rad/s; speeds in rpm (LPR speed; hpr_speed_rpm = speed_ratio x LPR speed); "
             "frequencies in Hz",
    "eigenvalues": "damped lateral eigenvalues lambda of ROSS's state matrix rotor.A(speed) (first-order form of "
                   "M q'' + (C + Omega G) q' + K q = 0, no Rayleigh damping, bearings damp), only Im > 0, sorted by "
                   "ascending Im, up to max_frequency_hz. Axial and torsional modes are dropped by the dominant DOF "
                   "group of the eigenvector (ROSS's shafts have 6 DOFs per node, torsion free, kzz = 0).",
    "whirl": "+1: the orbit turns about +z (from +x towards +y, the LPR's spin sense), -1: about -z, from "
             "sum |X + iY|^2 vs sum |X - iY|^2 over the translational DOFs of all nodes (shaft nodes and pedestal "
             "masses). forward_fraction = sum |X + iY|^2 / (sum |X + iY|^2 + sum |X - iY|^2). whirl = 0 "
             "(undefined) for a double root (relative gap <= 1e-7, any mix is an eigenvector) or when "
             "|forward_fraction - 0.5| < 1e-6 (a straight orbit within rounding: symmetric supports at rest). "
             "A flat ellipse still gets its sign: check forward_fraction before relying on whirl.",
    "energy_fractions": "lpr_energy_fraction (dual rotors) and pedestal_energy_fraction (pedestal cases): share of "
                        "the modal kinetic energy Re(conj(v) . M v) in the LPR's and in the pedestal masses' DOFs",
    "node_numbers": "ross_model gives ROSS's 0-based node numbers; rotor files number nodes from 1 per rotor",
    "log_decrement": "-2 pi Re(lambda) / Im(lambda) (ROSS's 2 pi zeta / sqrt(1 - zeta^2)); negative = unstable",
    "bearing_coefficients": "ROSS's interpolated coefficients of the bearings with speed tables at that speed "
                            "(N/m, N s/m)",
    "critical_speeds": "LPR speeds where Im(lambda) / 2pi of a lateral mode equals the excitation frequency "
                       "|Omega_r| / 2pi of rotor r's unbalance (r = lpr: Omega_L; r = hpr: |speed_ratio| Omega_L, "
                       "listed for a counter-rotating HPR only, since a co-rotating HPR at +1 excites the LPR's "
                       "own line in the same sense) and the mode whirls in r's spin sense (about +z for the LPR, "
                       "about -z for a counter-rotating HPR); bearing tables follow the speed. Found on a scan "
                       "of the lateral modes ranked by Im(lambda) (step_rpm) and refined with Brent's method "
                       "(1e-7 rpm). mode_index: 0-based index into that speed's eigenvalue list. "
                       "other_synchronous_crossings: crossings whose mode whirls the other way or is undefined.",
}


def main() -> None:
    global rs
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="JSON file to write (default: %(default)s)")
    parser.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES), help="cases to run")
    parser.add_argument("--max-hz", type=float, default=400.0, help="highest frequency listed")
    parser.add_argument("--max-rpm", type=float, default=12000.0, help="highest LPR speed for critical speeds")
    parser.add_argument("--step-rpm", type=float, default=25.0, help="critical-speed scan step before refinement")
    parser.add_argument("--skip-native", action="store_true", help="skip ROSS's run_critical_speed check")
    parser.add_argument("--native-modes", type=int, default=40, help="num_modes for run_critical_speed")
    args = parser.parse_args()

    rs = cc.import_ross()  # refuses any ROSS other than 3.1.0
    cc.rs = rs
    print(f"ROSS {rs.__version__}, Python {platform.python_version()}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}")

    output = {
        "generator": "scripts/ross/topology.py",
        "ross_version": rs.__version__,
        "python_version": platform.python_version(),
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
        "date": datetime.date.today().isoformat(),
        "max_frequency_hz": args.max_hz,
        "critical_speed_max_rpm": args.max_rpm,
        "critical_speed_scan_step_rpm": args.step_rpm,
        "notes": NOTES,
        "cases": {},
    }
    for name in args.cases:
        output["cases"][name] = run_case(name, CASES[name], args)
    args.out.write_text(json.dumps(output, indent=1) + "\n")
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
