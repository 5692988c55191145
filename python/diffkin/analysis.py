"""Analysis of differential kinematics: verification and the quantities built on the Jacobian.

- :func:`check` compares the Jacobians (and J-dot and the Hessian) with central differences
  of FK on SE(3), or checks *your* Jacobian function and says which frame it is in.
- :func:`equivalent` says whether two descriptions are the same robot.
- :func:`jacobian_dot` and :func:`hessian` in closed form, in all three frames.
- :func:`manipulability`, :func:`manipulability_gradient`, :func:`ellipsoid`,
  :func:`singularities`: measures, their gradients, ellipsoids, lost directions.
- :func:`analytic_jacobian`: d(phi, p)/dq for RPY, ZYX, exponential coordinates and quaternions.

Every function runs on the C++ core (``diffkin::analysis``). Formulas, citations and the
metre/radian trap: docs/analysis.md. Conventions (twist order "wv", frames): spec/CONVENTIONS.md.

    >>> report = dk.check(robot, q)                       # passes, with a table in str(report)
    >>> dk.check(robot, q, jacobian=my_jacobian).matches  # [("hybrid", "wv")]: the frame it is in
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._arrays import core_array, float_array
from ._core import Robot
from ._errors import DiffkinError
from ._types import EllipsoidKind, Frame, Measure, Order, Part, Representation

__all__ = [
    "CheckEntry",
    "CheckReport",
    "Ellipsoid",
    "EquivalenceReport",
    "SingularityReport",
    "analytic_jacobian",
    "check",
    "ellipsoid",
    "equivalent",
    "finite_difference",
    "hessian",
    "jacobian_dot",
    "manipulability",
    "manipulability_gradient",
    "orientation",
    "representation_margin",
    "singularities",
]

PARTS = {"translational": (3, 4, 5), "rotational": (0, 1, 2), "full": (0, 1, 2, 3, 4, 5)}
"""The rows (order wv) of each named part of a Jacobian."""
MEASURES: tuple[Measure, ...] = ("yoshikawa", "condition", "inverse_condition", "min_singular_value", "isotropy")
REPRESENTATIONS: tuple[Representation, ...] = ("rpy", "zyx", "exp", "quat")
SINGULAR_TOLERANCE = 1e-9
"""Relative tolerance on singular values below which a direction counts as lost."""
REPRESENTATION_TOLERANCE = 1e-9
"""Distance to a representation singularity (|cos pitch|, pi - |phi|) that raises."""


# ----------------------------------------------------------------------------------------
# Argument checks (the C++ core checks values again; these give the Python names)


def _joint_array(value: Any, n: int, name: str, batch: bool = True) -> NDArray[np.float64]:
    """``value`` as contiguous float64 of shape (n,) or, when batch, (N, n)."""
    array = float_array(value, name, "an array of joint values", "q_shape")
    if not (array.ndim == 1 or (batch and array.ndim == 2)) or array.shape[-1] != n:
        expected = f"({n},) or (N, {n})" if batch else f"({n},)"
        raise DiffkinError("q_shape", f"{name}: expected shape {expected}, got {array.shape}")
    bad = np.flatnonzero(~np.isfinite(array.reshape(-1)))
    if bad.size:
        index = np.unravel_index(bad[0], array.shape)
        where = ", ".join(str(int(i)) for i in index)
        raise DiffkinError("non_finite", f"{name}[{where}]: expected a finite number, got {array[index]}")
    return array


def _jacobians(value: Any) -> NDArray[np.float64]:
    """A user's (6, n) or (N, 6, n) Jacobian(s) in order wv."""
    J = float_array(value, "J")
    if J.ndim not in (2, 3) or J.shape[-2] != 6 or J.shape[-1] < 1:
        raise DiffkinError("wrong_shape", f"J: expected shape (6, n) or (N, 6, n), got {J.shape}")
    if not np.all(np.isfinite(J)):
        raise DiffkinError("non_finite", "J: contains NaN or infinity")
    return J


def _rows_mask(part: Part) -> int:
    """The bit mask of the rows of a part: a name, or a sequence of row indices (order wv)."""
    if isinstance(part, str):
        if part not in PARTS:
            raise DiffkinError(
                "unknown_part",
                f'part: expected "translational", "rotational", "full" or a '
                f'sequence of rows 0..5 (order wv), got "{part}"',
            )
        rows: Sequence[int] = PARTS[part]
    else:
        try:
            rows = [int(r) for r in part if int(r) == r]
            valid = len(rows) == len(part) and len(rows) > 0 and all(0 <= r <= 5 for r in rows)
        except (TypeError, ValueError):
            valid = False
        if not valid:
            raise DiffkinError(
                "unknown_part",
                f'part: expected "translational", "rotational", "full" or a '
                f"non-empty sequence of rows 0..5 (order wv), got {part!r}",
            )
    return sum(1 << r for r in set(rows))


def _length(length: float | None) -> float:
    return 1.0 if length is None else _positive(length, "length", "length", " in metres")


def _positive(value: float, name: str, noun: str = "number", unit: str = "") -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise DiffkinError("wrong_type", f"{name}: expected a number{unit}, got {type(value).__name__}") from None
    if not math.isfinite(x):
        raise DiffkinError("non_finite", f"{name}: expected a finite number, got {x}")
    if x <= 0.0:
        raise DiffkinError("out_of_range", f"{name}: expected a positive {noun}{unit}, got {x}")
    return x


def _robot(robot: Any, name: str = "robot") -> Robot:
    if not isinstance(robot, Robot):
        raise DiffkinError("wrong_type", f"{name}: expected a diffkin.Robot, got {type(robot).__name__}")
    return robot


def _rotation(R: Any) -> NDArray[np.float64]:
    array = float_array(R, "R", "a (3, 3) rotation")
    if array.shape == (4, 4):
        array = np.ascontiguousarray(array[:3, :3])
    return array


def _sliding(robot: Robot) -> NDArray[np.bool_]:
    """Which joint variables slide (no angular part in their Jacobian column): prismatic joints."""
    J = robot.jacobian(np.zeros(robot.dof), "space")
    return np.linalg.norm(J[:3], axis=0) <= 1e-12


def sampling_limits(robot: Robot) -> NDArray[np.float64]:
    """(n, 2) limits of random configurations: ``robot.limits`` where finite, else [-pi, pi]
    for revolute and screw joints and [-1, 1] m for prismatic ones."""
    n = robot.dof
    sliding = _sliding(robot)
    box = np.column_stack([np.where(sliding, -1.0, -math.pi), np.where(sliding, 1.0, math.pi)])
    limits = getattr(robot, "limits", None)
    if limits is not None:
        limits = np.asarray(limits, dtype=float)
        if limits.shape == (n, 2):
            finite = np.isfinite(limits)
            box = np.where(finite, limits, box)
            box[:, 0] = np.minimum(box[:, 0], box[:, 1])
    return box


def _random_q(robot: Robot, seed: int) -> NDArray[np.float64]:
    box = sampling_limits(robot)
    return np.random.default_rng(seed).uniform(box[:, 0], box[:, 1])


# ----------------------------------------------------------------------------------------
# J-dot, Hessian, finite differences


def jacobian_dot(
    robot: Robot, q: ArrayLike, qdot: ArrayLike, frame: Frame = "space", order: Order = "wv"
) -> NDArray[np.float64]:
    """dJ/dt at (q, qdot) in ``frame``, (6, n), in closed form; batches (N, n) give (N, 6, n).

    space: dJs_i/dt = ad(sum_{k<i} Js_k qdot_k) Js_i; body: dJb_i/dt = ad(Jb_i) sum_{k>i} Jb_k qdot_k;
    hybrid: [[I, 0], [-[p], I]] dJs/dt + [[0, 0], [-[pdot], 0]] Js (docs/analysis.md). Equal to
    Pinocchio's getFrameJacobianTimeVariation (WORLD, LOCAL, LOCAL_WORLD_ALIGNED) and
    roboticstoolbox's jacob0_dot (hybrid), in order "vw".

    Raises:
        DiffkinError: q_shape, non_finite (q, qdot), unknown_frame, unknown_order, mimic_unsupported.
    """
    robot = _robot(robot)
    q = _joint_array(q, robot.dof, "q")
    qdot = _joint_array(qdot, robot.dof, "qdot")
    if qdot.shape != q.shape:
        raise DiffkinError("q_shape", f"qdot: expected the shape of q, {q.shape}, got {qdot.shape}")
    return core_array(_core.analysis_jacobian_dot(robot, q, qdot, frame, order))


def hessian(robot: Robot, q: ArrayLike, frame: Frame = "space", order: Order = "wv") -> NDArray[np.float64]:
    """The kinematic Hessian, (n, 6, n) with ``H[k] = dJ/dq_k`` (column i of H[k] is dJ_i/dq_k),
    so that ``dJ/dt = sum_k H[k] qdot_k``; batches (N, n) give (N, n, 6, n).

    space: dJs_i/dq_k = ad(Js_k) Js_i for k < i, else 0; body: ad(Jb_i) Jb_k for k > i, else 0;
    hybrid from the space form by the point shift (docs/analysis.md). roboticstoolbox's
    hessian0 has this layout (order "vw"); Pinocchio's getJointKinematicHessian is
    (6, n, n) with the derivative index last.

    Raises:
        DiffkinError: q_shape, non_finite, unknown_frame, unknown_order, mimic_unsupported.
    """
    robot = _robot(robot)
    return core_array(_core.analysis_hessian(robot, _joint_array(q, robot.dof, "q"), frame, order))


def finite_difference(
    robot: Robot, q: ArrayLike, frame: Frame = "space", order: Order = "wv", steps: ArrayLike | None = None
) -> NDArray[np.float64]:
    """Central differences of FK on SE(3), (6, n): the reference of :func:`check`.

    space: log(T(q + h e_i) T(q - h e_i)^-1) / 2h; body: log(T(q - h e_i)^-1 T(q + h e_i)) / 2h;
    hybrid: the space angular part and (p(q + h e_i) - p(q - h e_i)) / 2h. ``steps`` (n,)
    defaults to 1e-5 rad for revolute and screw joints and 1e-3 m for prismatic joints.
    """
    robot = _robot(robot)
    q = _joint_array(q, robot.dof, "q", batch=False)
    if steps is not None:
        steps = _joint_array(steps, robot.dof, "steps", batch=False)
    return _core.analysis_finite_difference(robot, q, frame, order, steps)


# ----------------------------------------------------------------------------------------
# Manipulability, ellipsoids, singularities


def _task_jacobians(robot_or_J: Any, q: Any, frame: Frame) -> tuple[NDArray[np.float64], Robot | None]:
    if isinstance(robot_or_J, Robot):
        if q is None:
            raise DiffkinError("q_shape", f"q: expected shape ({robot_or_J.dof},) or (N, {robot_or_J.dof}), got None")
        return robot_or_J.jacobian(_joint_array(q, robot_or_J.dof, "q"), frame), robot_or_J
    if q is not None:
        raise DiffkinError("wrong_type", "q: give q with a Robot, not with a Jacobian")
    return _jacobians(robot_or_J), None


def manipulability(
    robot: Robot | ArrayLike,
    q: ArrayLike | None = None,
    measure: Measure = "yoshikawa",
    part: Part = "translational",
    length: float | None = None,
    frame: Frame = "hybrid",
    *,
    link: str | int | None = None,
    offset: ArrayLike | None = None,
) -> Any:
    """A manipulability measure of the task rows of the Jacobian at q: a float, or (N,) for a batch.

    ``robot`` may also be a (6, n) or (N, 6, n) Jacobian (order wv), without q.

    Measures of the task Jacobian A with singular values s_1 >= ... >= s_p, p = min(rows, n):
    ``"yoshikawa"`` sqrt(det(A A^T)) = prod s_i (Yoshikawa 1985); ``"condition"`` s_1 / s_p
    (inf at a singularity); ``"inverse_condition"`` s_p / s_1; ``"min_singular_value"`` s_p
    (Klein and Blaho 1987); ``"isotropy"`` the geometric over the arithmetic mean of s_i^2
    (Kim and Khosla 1991).

    ``part``: ``"translational"`` (the default, rows v: m/s per rad/s), ``"rotational"``
    (rows omega), ``"full"`` (all six: mixes metres and radians, so the value changes with
    the unit of length; give ``length``, a characteristic length in metres that divides
    the linear rows), or a sequence of row indices in order wv, e.g. ``[dk.LINEAR, dk.LINEAR + 1]``
    for a planar arm. ``frame``: the Jacobian measured; "hybrid" and "body" give the same
    values, "space" measures the velocity of the point at the world origin.

    ``link`` and ``offset``: the Jacobian of a link, a named frame, or a point or frame fixed on
    one (``Robot.jacobian``; spec/CONVENTIONS.md §6.7) instead of the end effector's.

    Raises:
        DiffkinError: unknown_measure, unknown_part, out_of_range (length), q_shape,
            non_finite, unknown_frame, wrong_shape (J); not_in_chain, out_of_range,
            wrong_type, wrong_shape, not_rigid for link and offset.
    """
    mask, scale = _rows_mask(part), _length(length)
    if link is not None or offset is not None:
        robot = _robot(robot)
        if q is None:
            raise DiffkinError("q_shape", f"q: expected shape ({robot.dof},) or (N, {robot.dof}), got None")
        J = robot.jacobian(_joint_array(q, robot.dof, "q"), frame, link=link, offset=offset)
        return _core.analysis_measure_of_jacobians(J, measure, mask, scale)
    if isinstance(robot, Robot):
        q_array = _joint_array(q, robot.dof, "q") if q is not None else None
        if q_array is None:
            raise DiffkinError("q_shape", f"q: expected shape ({robot.dof},) or (N, {robot.dof}), got None")
        return _core.analysis_manipulability(robot, q_array, measure, mask, scale, frame)
    J, _ = _task_jacobians(robot, q, frame)
    return _core.analysis_measure_of_jacobians(J, measure, mask, scale)


def manipulability_gradient(
    robot: Robot,
    q: ArrayLike,
    measure: Measure = "yoshikawa",
    part: Part = "translational",
    length: float | None = None,
    frame: Frame = "hybrid",
) -> NDArray[np.float64]:
    """d(measure)/dq, (n,) (or (N, n) for a batch), of :func:`manipulability`, from the Hessian:
    d(s_i)/dq_j = u_i^T (dA/dq_j) v_i (docs/analysis.md). roboticstoolbox's jacobm is the
    Yoshikawa case.

    Raises:
        DiffkinError: not_differentiable at a singular configuration (a zero singular value),
            and for condition, inverse_condition and min_singular_value where their extreme
            singular value is repeated; the errors of :func:`manipulability`; mimic_unsupported.
    """
    robot = _robot(robot)
    q = _joint_array(q, robot.dof, "q")
    return core_array(_core.analysis_gradient(robot, q, measure, _rows_mask(part), _length(length), frame))


@dataclass(frozen=True)
class Ellipsoid:
    """A velocity or force ellipsoid in the task space of k rows (order wv, task units).

    ``axes[:, i]`` (unit) is the i-th left singular vector of the task Jacobian; its
    half-length is ``lengths[i]``: the singular value for the velocity ellipsoid
    {J qdot : |qdot| <= 1}, its inverse (inf where it is zero) for the force ellipsoid
    {F : |J^T F| <= 1}. Ordered by decreasing singular value; k values (zero beyond n).
    """

    kind: str
    axes: NDArray[np.float64]
    lengths: NDArray[np.float64]
    singular_values: NDArray[np.float64]


def ellipsoid(
    robot: Robot | ArrayLike,
    q: ArrayLike | None = None,
    kind: EllipsoidKind = "velocity",
    part: Part = "translational",
    length: float | None = None,
    frame: Frame = "hybrid",
) -> Ellipsoid:
    """The velocity (``kind="velocity"``) or force (``"force"``) ellipsoid of the task rows of
    the Jacobian at q: axes and half-lengths (Yoshikawa 1985). ``robot`` may be a (6, n)
    Jacobian instead; ``part``, ``length`` and ``frame`` as in :func:`manipulability`.

    Raises:
        DiffkinError: unknown_ellipsoid, and the errors of :func:`manipulability`.
    """
    J, _ = _task_jacobians(robot, q, frame)
    if J.ndim != 2:
        raise DiffkinError("q_shape", "q: ellipsoid takes one configuration, not a batch")
    axes, lengths, singular_values = _core.analysis_ellipsoid(J, kind, _rows_mask(part), _length(length))
    return Ellipsoid(kind, axes, lengths, singular_values)


@dataclass(frozen=True)
class SingularityReport:
    """What the task Jacobian A loses at a configuration (docs/analysis.md).

    ``singular_values``: the min(k, n) singular values, descending. ``rank``: how many exceed
    ``tolerance * s_1``. ``lost_directions`` (6, m): unit twists (order wv, zero outside the
    task rows) with u^T A = 0, that the end effector cannot make. ``null_directions`` (n, m'):
    unit joint velocities with A qdot = 0 (self-motions of a redundant arm included).
    ``joints_involved``: the joints that some null direction moves (by more than 1e-6).
    """

    rank: int
    singular: bool
    singular_values: NDArray[np.float64]
    lost_directions: NDArray[np.float64]
    null_directions: NDArray[np.float64]
    joints_involved: list[int]
    tolerance: float

    def __str__(self) -> str:
        values = ", ".join(f"{s:.3g}" for s in self.singular_values)
        state = "singular" if self.singular else "not singular"
        return (
            f"{state}: rank {self.rank}, singular values ({values}); "
            f"{self.lost_directions.shape[1]} lost task direction(s), {self.null_directions.shape[1]} null "
            f"direction(s), joints involved {self.joints_involved}"
        )


def singularities(
    robot: Robot | ArrayLike,
    q: ArrayLike | None = None,
    tolerance: float = SINGULAR_TOLERANCE,
    part: Part = "full",
    frame: Frame = "hybrid",
) -> SingularityReport:
    """Singularity analysis at q: rank, singular values, lost task directions, null joint
    directions and the joints involved. ``part`` picks the task rows (all six by default; the
    rows ``[dk.LINEAR, dk.LINEAR + 1]`` for the position of a planar arm); ``robot`` may be a
    (6, n) Jacobian instead.

    Raises:
        DiffkinError: out_of_range (tolerance), and the errors of :func:`manipulability`.
    """
    J, _ = _task_jacobians(robot, q, frame)
    if J.ndim != 2:
        raise DiffkinError("q_shape", "q: singularities takes one configuration, not a batch")
    r = _core.analysis_singularities(J, _rows_mask(part), _positive(tolerance, "tolerance"))
    return SingularityReport(
        r["rank"],
        r["singular"],
        r["singular_values"],
        r["lost_directions"],
        r["null_directions"],
        list(r["joints_involved"]),
        float(tolerance),
    )


# ----------------------------------------------------------------------------------------
# Analytic Jacobians


def orientation(R: ArrayLike, representation: Representation = "rpy") -> NDArray[np.float64]:
    """The orientation coordinates of a rotation R (3, 3) (or of the rotation of a pose (4, 4)).

    ``"rpy"``: (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy, roboticstoolbox
    "rpy/zyx"); ``"zyx"``: (alpha, beta, gamma) with R = Rz(alpha) Ry(beta) Rx(gamma), the same
    angles reversed; ``"exp"``: log R, |phi| in [0, pi]; ``"quat"``: (w, x, y, z), w >= 0.

    Raises:
        DiffkinError: unknown_representation, wrong_shape, not_rigid, non_finite.
    """
    return _core.analysis_orientation(_rotation(R), representation)


def representation_margin(R: ArrayLike, representation: Representation = "rpy") -> float:
    """The distance of R from the representation's own singularity: |cos(pitch)| for "rpy"
    and "zyx" (gimbal lock at pitch = +-pi/2), pi - |log R| for "exp" (log is not unique at
    |phi| = pi), inf for "quat" (no singularity)."""
    return float(_core.analysis_representation_margin(_rotation(R), representation))


def analytic_jacobian(
    robot: Robot,
    q: ArrayLike,
    representation: Representation = "rpy",
    order: Order = "wv",
    tolerance: float = REPRESENTATION_TOLERANCE,
) -> NDArray[np.float64]:
    """The analytic Jacobian d(phi, p)/dq at q: (6, n), or (7, n) for ``"quat"``; batches (N, n)
    give (N, ., n). Rows in ``order``: "wv" is (phi, p), "vw" is (p, phi) (roboticstoolbox's
    jacob0_analytical). phi = :func:`orientation` of the end-effector rotation; the phi rows
    are E(phi)^-1 omega from the hybrid Jacobian (docs/analysis.md).

    Raises:
        DiffkinError: representation_singular naming q where the representation is singular
            (:func:`representation_margin` <= tolerance): pitch = +-pi/2 for "rpy" and "zyx",
            |phi| = pi for "exp"; "quat" never is. Also unknown_representation, unknown_order,
            q_shape, non_finite, out_of_range (tolerance).
    """
    robot = _robot(robot)
    q = _joint_array(q, robot.dof, "q")
    return core_array(
        _core.analysis_analytic_jacobian(robot, q, representation, order, _positive(tolerance, "tolerance"))
    )


# ----------------------------------------------------------------------------------------
# check


@dataclass(frozen=True)
class CheckEntry:
    """One checked quantity in one frame: ``errors[c]`` is the largest |entry - reference| of
    column c ("jacobian", "jacobian_dot") or of the block dJ/dq_c ("hessian")."""

    quantity: str
    frame: str
    order: str
    errors: NDArray[np.float64]
    tolerances: NDArray[np.float64]
    passed: bool


@dataclass(frozen=True)
class CheckReport:
    """The result of :func:`check`. ``str(report)`` is a table of every entry."""

    passed: bool
    q: NDArray[np.float64]
    qdot: NDArray[np.float64]
    steps: NDArray[np.float64]
    """Central-difference step of each joint (rad or m)."""
    jacobian_dot_step: float
    """The step t along qdot of the J-dot check (s)."""
    tolerance: float | None
    """The absolute tolerance asked for, or None: tied to each step."""
    entries: tuple[CheckEntry, ...]
    matches: list[tuple[str, str]]
    """The (frame, order) pairs that a user Jacobian matched."""
    notes: list[str]
    text: str = field(repr=False)

    def errors(self, quantity: str = "jacobian", frame: Frame = "space", order: Order = "wv") -> NDArray[np.float64]:
        """The per-column errors of one entry, e.g. ``report.errors("hessian", "body")``."""
        for entry in self.entries:
            if (entry.quantity, entry.frame, entry.order) == (quantity, frame, order):
                return entry.errors
        raise KeyError(f"no entry ({quantity!r}, {frame!r}, {order!r}) in this report")

    def __str__(self) -> str:
        return self.text


def check(
    robot: Robot,
    q: ArrayLike | None = None,
    *,
    tolerance: float | None = None,
    seed: int = 0,
    qdot: ArrayLike | None = None,
    jacobian: Callable[[NDArray[np.float64]], ArrayLike] | None = None,
    jacobian_dot: Callable[[NDArray[np.float64], NDArray[np.float64]], ArrayLike] | None = None,
    hessian: Callable[[NDArray[np.float64]], ArrayLike] | None = None,
    frame: Frame | None = None,
    order: Order = "wv",
    link: str | int | None = None,
    offset: ArrayLike | None = None,
) -> CheckReport:
    """Verifies Jacobians against central differences of FK on SE(3), column by column.

    Without functions it checks diffkin's own Jacobians in the three frames against
    :func:`finite_difference` (``log(T(q + h e_i) T(q - h e_i)^-1) / 2h`` in the frame that
    matches), and :func:`jacobian_dot` and :func:`hessian` against central differences of the
    checked Jacobian, along qdot and along each joint. ``frame`` limits it to one frame.

    To check your own code, pass ``jacobian=fn`` (``fn(q) -> (6, n)``) and the ``frame`` and
    ``order`` it claims; without ``frame`` it is compared with every frame and order, and
    ``report.matches`` says which it is. ``jacobian_dot=fn(q, qdot)`` and ``hessian=fn(q)``
    ((n, 6, n), H[k] = dJ/dq_k) need ``frame``.

    Steps: 1e-5 rad (revolute, screw), 1e-3 m (prismatic); along qdot t = 1e-5 / max|qdot|.
    Tolerance of each column: 100 (h^2 + eps/h)(1 + L), h^2 dropped for prismatic joints, L the
    robot's reach (m) at q; J-dot's times max(1, max|qdot|). ``tolerance`` replaces it.
    ``q`` defaults to a random configuration within ``robot.limits`` (where finite; else
    [-pi, pi], [-1, 1] m) drawn with ``seed``; ``qdot`` to uniform [-1, 1] from ``seed``.

    ``link`` and ``offset`` check the Jacobian of a link, a named frame, or a point or frame
    fixed on one (``Robot.jacobian``; spec/CONVENTIONS.md §6.7) against central differences
    of that frame's pose; J-dot and the Hessian, which are the end effector's, are then not
    checked (a note says so), and a ``jacobian=fn`` is compared with that frame's.

    Raises:
        DiffkinError: q_shape, non_finite, out_of_range (tolerance), unknown_frame,
            unknown_order, wrong_shape (a function's result); not_in_chain, out_of_range,
            wrong_type, wrong_shape, not_rigid for link and offset, wrong_type for
            jacobian_dot or hessian with link.
    """
    robot = _robot(robot)
    q = _random_q(robot, seed) if q is None else _joint_array(q, robot.dof, "q", batch=False)
    if qdot is not None:
        qdot = _joint_array(qdot, robot.dof, "qdot", batch=False)
    absolute = 0.0 if tolerance is None else _positive(tolerance, "tolerance")
    for name, fn in (("jacobian", jacobian), ("jacobian_dot", jacobian_dot), ("hessian", hessian)):
        if fn is not None and not callable(fn):
            raise DiffkinError("wrong_type", f"{name}: expected a function, got {type(fn).__name__}")
    if link is None and offset is not None:
        raise DiffkinError("wrong_type", "offset: given without link")
    on_link = robot._frame_on_link(link, offset) if link is not None else None
    r = _core.analysis_check(
        robot, q, qdot, absolute, int(seed) % (1 << 64), jacobian, jacobian_dot, hessian, frame, order, on_link
    )
    entries = tuple(
        CheckEntry(e["quantity"], e["frame"], e["order"], e["errors"], e["tolerances"], bool(e["passed"]))
        for e in r["entries"]
    )
    return CheckReport(
        bool(r["passed"]),
        r["q"],
        r["qdot"],
        r["steps"],
        float(r["jacobian_dot_step"]),
        tolerance,
        entries,
        [tuple(m) for m in r["matches"]],
        list(r["notes"]),
        r["text"],
    )


# ----------------------------------------------------------------------------------------
# equivalent


@dataclass(frozen=True)
class EquivalenceReport:
    """The result of :func:`equivalent`. ``errors``: the largest entrywise difference of "T",
    "J_space", "J_body" and "J_hybrid" over the samples; ``worst_q``: where the difference was
    largest; ``base_offset``, ``tool_offset``: the fitted X and Y with T_b(q) = X T_a(q) Y
    (None unless allowed)."""

    equivalent: bool
    reason: str
    worst_q: NDArray[np.float64] | None
    worst_error: float
    errors: dict[str, float]
    base_offset: NDArray[np.float64] | None
    tool_offset: NDArray[np.float64] | None
    samples: int
    tolerance: float
    text: str = field(repr=False)

    def __str__(self) -> str:
        return self.text


def equivalent(
    a: Robot,
    b: Robot,
    samples: int = 100,
    *,
    base_offset: bool = False,
    tool_offset: bool = False,
    seed: int = 0,
    tolerance: float = 1e-9,
) -> EquivalenceReport:
    """Whether ``a`` and ``b`` are the same robot: FK and the three Jacobians agree within
    ``tolerance`` at ``samples`` random configurations within the joint limits of ``a``
    (``a.limits`` where finite, else [-pi, pi] and [-1, 1] m).

    With ``base_offset`` and/or ``tool_offset`` it first fits constant transforms X, Y with
    T_b(q) = X T_a(q) Y (from the first sample, or for both from the body Jacobians and a
    Gauss-Newton refinement) and compares X T_a Y and the Jacobians that follow from it.
    Robots with different numbers of joints are not equivalent (``reason`` says why).

    Raises:
        DiffkinError: wrong_type (not robots), out_of_range (samples < 1, tolerance <= 0).
    """
    a, b = _robot(a, "a"), _robot(b, "b")
    try:
        count = int(samples)
    except (TypeError, ValueError):
        raise DiffkinError("wrong_type", f"samples: expected an integer, got {type(samples).__name__}") from None
    if count != samples or count < 1:
        raise DiffkinError("out_of_range", f"samples: expected an integer >= 1, got {samples!r}")
    limits = np.ascontiguousarray(sampling_limits(a))
    r = _core.analysis_equivalent(
        a,
        b,
        count,
        bool(base_offset),
        bool(tool_offset),
        int(seed) % (1 << 64),
        _positive(tolerance, "tolerance"),
        limits if a.dof == b.dof else None,
    )
    return EquivalenceReport(
        bool(r["equivalent"]),
        r["reason"],
        r["worst_q"],
        float(r["worst_error"]),
        dict(r["errors"]),
        r["base_offset"] if base_offset else None,
        r["tool_offset"] if tool_offset else None,
        count,
        float(tolerance),
        r["text"],
    )
