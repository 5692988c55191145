"""The viewer's JSON API: what the page shows, computed by diffkin (spec/CONVENTIONS.md §13).

Functions here take parsed query parameters and return JSON-ready dicts; the server
(:mod:`diffkin.viewer.server`) only routes and encodes them. Every number comes from the
diffkin calls named in each field's description; the page draws them and computes none.

    GET /api/robots                      the robots served and the default one
    GET /api/robot?robot=panda           joints, limits, slider ranges, the default q
    GET /api/state?robot=panda&q=0,...   T, frames, the three Jacobians, screw axes,
                                         ellipsoids, manipulability, singularity
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

import diffkin as dk
from diffkin import plots
from diffkin._types import EllipsoidKind, Frame, Order

NEAR_SINGULAR = 0.02
"""s_min / s_max of the watched rows below which the page warns: from about 7 degrees
before the wrist singularity of the PUMA 560 (8 for the UR5), and 5.5 degrees before the
planar 2R's stretched arm."""
INVOLVED = 0.1
"""Entry of a unit joint motion from which its joint counts as involved in a singularity."""
RANK_TOLERANCE = dk.analysis.SINGULAR_TOLERANCE
"""Relative tolerance of the numerical rank reported beside the warning."""
MEASURES = dk.analysis.MEASURES
FRAMES: tuple[Frame, ...] = ("space", "body", "hybrid")
ELLIPSOIDS: tuple[EllipsoidKind, ...] = ("velocity", "force")
"""The ellipsoids of a state: :func:`diffkin.ellipsoid` of each kind."""
TWIST_ROWS = {
    "wv": ("omega_x", "omega_y", "omega_z", "v_x", "v_y", "v_z"),
    "vw": ("v_x", "v_y", "v_z", "omega_x", "omega_y", "omega_z"),
}
"""Row labels of a twist in each order (spec/CONVENTIONS.md §2)."""

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_NON_FINITE = re.compile(r"[+-]?(nan|inf|infinity)", re.IGNORECASE)


def finite_or_none(value: Any) -> Any:
    """``value`` (nested lists of floats) with every infinity replaced by None (JSON null)."""
    if isinstance(value, list):
        return [finite_or_none(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _floats(array: Any) -> Any:
    """A numpy array or scalar as nested lists of Python floats, infinities as None."""
    return finite_or_none(np.asarray(array, dtype=float).tolist())


# ----------------------------------------------------------------------------------------
# Query parameters


def check_parameters(where: str, query: Mapping[str, Sequence[str]], allowed: Sequence[str]) -> dict[str, str]:
    """The parameters of a query string as one value each.

    Raises:
        DiffkinError: unknown_field for a parameter that ``where`` does not take,
            wrong_type for one given twice.
    """
    values = {}
    for name, given in query.items():
        if name not in allowed:
            expected = ", ".join(allowed) if allowed else "no parameters"
            raise dk.DiffkinError("unknown_field", f"{where}: unknown parameter {name!r}; expected {expected}")
        if len(given) != 1:
            raise dk.DiffkinError("wrong_type", f"{where}: {name}: expected one value, got {len(given)}")
        values[name] = given[0]
    return values


def parse_q(text: str, robot: dk.Robot, where: str = "q") -> NDArray[np.float64]:
    """Joint values written ``0.1,-0.5,0.3`` (radians, metres for prismatic joints).

    Raises:
        DiffkinError: q_shape for another count than ``robot.dof``; wrong_type for a token
            that is not a decimal number; non_finite for nan, inf or a number that overflows.
    """
    tokens = [token.strip() for token in text.split(",")] if text.strip() else []
    if len(tokens) != robot.dof:
        raise dk.DiffkinError("q_shape", f"{where}: {robot.name} has {robot.dof} joints, got {len(tokens)} values")
    q = np.empty(robot.dof)
    for i, token in enumerate(tokens):
        if _NON_FINITE.fullmatch(token):
            raise dk.DiffkinError("non_finite", f"{where}[{i}]: expected a finite number, got {token!r}")
        if not _NUMBER.fullmatch(token):
            raise dk.DiffkinError("wrong_type", f"{where}[{i}]: expected a number such as -0.25 or 1e-3, got {token!r}")
        q[i] = float(token)
        if not math.isfinite(q[i]):
            raise dk.DiffkinError("non_finite", f"{where}[{i}]: {token} overflows a double")
    return q


def parse_order(text: str) -> Order:
    """``wv`` or ``vw``.

    Raises:
        DiffkinError: unknown_order.
    """
    if text not in TWIST_ROWS:
        raise dk.DiffkinError("unknown_order", f'order: expected "wv" or "vw", got {text!r}')
    return cast("Order", text)  # one of TWIST_ROWS' keys, checked above


# ----------------------------------------------------------------------------------------
# What each robot's page measures


def measure_rows(robot: dk.Robot) -> list[int]:
    """Rows (order wv) of the ellipsoids and the manipulability measures: the translational
    rows (v_x, v_y, v_z) of the hybrid Jacobian, or (v_x, v_y) for a planar arm, whose v_z
    row is always zero."""
    linear = dk.LINEAR
    return [linear, linear + 1] if plots.is_planar(robot) else [linear, linear + 1, linear + 2]


def singularity_rows(robot: dk.Robot) -> list[int]:
    """Rows (order wv) that the singularity warning watches: all six for a spatial arm of
    six or more joints, the translational rows for fewer; (omega_z, v_x, v_y) for a planar
    arm of three or more joints, (v_x, v_y) for fewer."""
    if plots.is_planar(robot):
        planar = [dk.LINEAR, dk.LINEAR + 1]
        return [dk.ANGULAR + 2, *planar] if robot.dof >= 3 else planar
    return list(range(6)) if robot.dof >= 6 else [dk.LINEAR, dk.LINEAR + 1, dk.LINEAR + 2]


def default_q(robot: dk.Robot) -> NDArray[np.float64]:
    """The configuration a page opens at without ``q``: zero, moved into each joint's limits."""
    limits = robot.limits
    return np.clip(np.zeros(robot.dof), limits[:, 0], limits[:, 1])


def robot_info(key: str, robot: dk.Robot) -> dict[str, Any]:
    """``GET /api/robot``: the robot's joints and what the page needs to build its controls.

    ``joints[i].limits`` are ``robot.limits`` (null where unlimited); ``joints[i].range``
    is the slider's range, ``dk.analysis.sampling_limits`` (the limits, or [-pi, pi] rad
    and [-1, 1] m where there are none). ``size`` is :func:`reach`, in metres.
    """
    q = default_q(robot)
    ranges = dk.analysis.sampling_limits(robot)
    joints = [
        {"name": name, "type": kind, "pitch": pitch, "limits": _floats(limits), "range": _floats(span)}
        for name, kind, pitch, limits, span in zip(
            robot.variable_names, robot.variable_types, robot.variable_pitches, robot.limits, ranges
        )
    ]
    return {
        "robot": key,
        "name": robot.name,
        "dof": robot.dof,
        "chain_size": robot.chain_size,
        "planar": plots.is_planar(robot),
        "joints": joints,
        "q": _floats(q),
        "size": reach(robot),
        "measure_rows": measure_rows(robot),
        "singularity_rows": singularity_rows(robot),
        "near_singular": NEAR_SINGULAR,
        "version": dk.__version__,
    }


def _reorder(twists: NDArray[np.float64], order: str) -> NDArray[np.float64]:
    """(6, k) twists in order wv, written in ``order``."""
    return (
        twists if order == "wv" else np.vstack([twists[dk.LINEAR : dk.LINEAR + 3], twists[dk.ANGULAR : dk.ANGULAR + 3]])
    )


def _ellipsoid(
    robot: dk.Robot, q: NDArray[np.float64], kind: EllipsoidKind, rows: list[int], center: NDArray[np.float64]
) -> dict[str, Any]:
    """An ellipsoid of the translational rows as world axes: axes[:, i] (3,) unit, lengths[i]."""
    ellipsoid = dk.ellipsoid(robot, q, kind=kind, part=rows)
    k = len(rows)
    axes, lengths = np.zeros((3, 3)), np.zeros(3)
    axes[[r - dk.LINEAR for r in rows], :k] = ellipsoid.axes
    lengths[:k] = ellipsoid.lengths
    if k == 2:  # a planar arm's ellipse: its normal is world z, with no extent
        axes[2, 2] = 1.0
    return {
        "center": _floats(center),
        "axes": _floats(axes),
        "lengths": _floats(lengths),
        "singular_values": _floats(ellipsoid.singular_values),
    }


def _screw_axes(robot: dk.Robot, q: NDArray[np.float64], J_space: NDArray[np.float64]) -> list[dict[str, Any]]:
    """Each J_space column as its screw axis: a point on it and its direction
    (:func:`diffkin.plots.joint_axes`), and its pitch omega . v (null for prismatic joints)."""
    axes = []
    for i, (point, direction) in enumerate(plots.joint_axes(robot, q)):
        omega, v = J_space[dk.ANGULAR : dk.ANGULAR + 3, i], J_space[dk.LINEAR : dk.LINEAR + 3, i]
        prismatic = robot.variable_types[i] == "prismatic"
        axes.append(
            {
                "joint": robot.variable_names[i],
                "type": robot.variable_types[i],
                "point": _floats(point),
                "direction": _floats(direction),
                "pitch": None if prismatic else float(omega @ v),
            }
        )
    return axes


def reach(robot: dk.Robot) -> float:
    """The arm's reach (m): the length of the polyline from the base through the link
    frames' origins to the end effector, at the default q with every prismatic joint at the
    end of its slider range farther from zero; about as far as the sliders take the end
    effector from the base. The page frames its camera and scales its drawings by it, and
    it divides the linear rows of the singularity watch, so that the ratio of singular
    values does not change with the unit of length (docs/analysis.md)."""
    q = default_q(robot)
    ranges = dk.analysis.sampling_limits(robot)
    for i, kind in enumerate(robot.variable_types):
        if kind == "prismatic":
            q[i] = max(ranges[i], key=abs)
    points = np.vstack([robot.frames(q)[:, :3, 3], robot.fk(q)[:3, 3]])
    length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    return length if length > 1e-9 else 1.0


def _singularity(robot: dk.Robot, q: NDArray[np.float64], J_hybrid: NDArray[np.float64], order: str) -> dict[str, Any]:
    """The warning: dk.singularities of :func:`singularity_rows` of J_hybrid (linear rows
    divided by :func:`reach`) at the tolerance NEAR_SINGULAR.

    ``joints_involved`` are the joints that the joint motions of the lost singular values
    (the first columns of ``null_directions``, before the self-motions of a redundant arm)
    move by at least INVOLVED of their unit length.
    """
    rows = singularity_rows(robot)
    J_scaled = J_hybrid.copy()
    J_scaled[dk.LINEAR : dk.LINEAR + 3] /= reach(robot)
    report = dk.singularities(J_scaled, tolerance=NEAR_SINGULAR, part=rows)
    s = np.asarray(report.singular_values)
    full_rank = min(len(rows), robot.dof)
    motions = np.asarray(report.null_directions)[:, : full_rank - report.rank]
    involved = [int(j) for j in np.flatnonzero(np.abs(motions).max(axis=1, initial=0.0) >= INVOLVED)]
    return {
        "rows": rows,
        "length": reach(robot),
        "near": bool(report.singular),
        "ratio": float(s[-1] / s[0]) if s[0] > 0 else 0.0,
        "threshold": NEAR_SINGULAR,
        "rank": int(np.count_nonzero(s > RANK_TOLERANCE * s[0])),
        "full_rank": full_rank,
        "singular_values": _floats(s),
        "lost_directions": _floats(_reorder(np.asarray(report.lost_directions), order).T),
        "joint_motions": _floats(motions.T),
        "joints_involved": involved,
        "joint_names_involved": [robot.variable_names[j] for j in involved],
    }


def state(key: str, robot: dk.Robot, q: NDArray[np.float64], order: Order = "wv") -> dict[str, Any]:
    """``GET /api/state``: everything the page shows at q, twists in ``order``.

    ``T`` is ``robot.fk(q)``, ``frames`` ``robot.frames(q)``, ``J_space``, ``J_body`` and
    ``J_hybrid`` ``robot.jacobian(q, frame, order)``; ``screws`` the columns of J_space as
    axes; ``ellipsoids`` ``dk.ellipsoid`` (velocity and force) of :func:`measure_rows` of
    the hybrid Jacobian, centred at the end effector; ``manipulability`` each measure of
    ``dk.manipulability`` on the same rows; ``singularity`` the warning (:func:`_singularity`). Infinite values (a condition number or a force ellipsoid's
    half-length at a singularity) are null.
    """
    T_w_e = robot.fk(q)
    J_space = robot.jacobian(q, "space")
    rows = measure_rows(robot)
    record: dict[str, Any] = {
        "robot": key,
        "name": robot.name,
        "q": _floats(q),
        "order": order,
        "rows": list(TWIST_ROWS[order]),
        "T": _floats(T_w_e),
        "frames": _floats(robot.frames(q)),
    }
    for frame in FRAMES:
        record[f"J_{frame}"] = _floats(robot.jacobian(q, frame, order))
    record["screws"] = _screw_axes(robot, q, J_space)
    record["ellipsoids"] = {kind: _ellipsoid(robot, q, kind, rows, T_w_e[:3, 3]) for kind in ELLIPSOIDS}
    record["manipulability"] = {
        "rows": rows,
        "frame": "hybrid",
        **{m: _floats(dk.manipulability(robot, q, measure=m, part=rows)) for m in MEASURES},
    }
    record["singularity"] = _singularity(robot, q, robot.jacobian(q, "hybrid"), order)
    return record


class Robots:
    """The robots a server answers for: the one it was started with, under ``key``, and
    every built-in model by name (loaded on first use)."""

    def __init__(self, key: str, robot: dk.Robot, loader: Callable[[str], dk.Robot] = dk.load) -> None:
        self.default = key
        self._robots = {key: robot}
        self._loader = loader
        self.keys = [key] + [name for name in dk.models() if name != key]

    def get(self, key: str | None) -> tuple[str, dk.Robot]:
        """The robot named ``key`` (the default one for None).

        Raises:
            DiffkinError: io_error for a name that is neither the served robot nor a
                built-in model, listing the names that are.
        """
        key = self.default if key is None else key
        if key not in self.keys:
            raise dk.DiffkinError("io_error", f"robot: no robot {key!r} here; robots: " + ", ".join(self.keys))
        if key not in self._robots:
            self._robots[key] = self._loader(key)
        return key, self._robots[key]

    def listing(self) -> dict[str, Any]:
        """``GET /api/robots``."""
        entries = []
        for key in self.keys:
            _, robot = self.get(key)
            entries.append({"robot": key, "name": robot.name, "dof": robot.dof})
        return {"default": self.default, "robots": entries}
