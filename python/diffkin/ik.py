"""The Jacobian at work: resolved-rate motion and numerical inverse kinematics.

- :func:`joint_rates`: the joint velocities that make a desired twist, by damped least
  squares with a damping that rises near singularities, joint and task weights, a secondary
  task in the null space (joint centring, manipulability, or your gradient) and joint
  velocity limits.
- :func:`solve`: inverse kinematics of a pose (or a position, or any subset of the six rows)
  by Levenberg-Marquardt on the pose error, within the joint limits, with random restarts;
  a batch of targets ``(N, 4, 4)`` runs over threads.

Both run on the C++ core (``diffkin::ik``, cpp/include/diffkin/ik.hpp). Formulas and
examples: docs/ik.md; the pose error and its frames: spec/CONVENTIONS.md §12.

    >>> result = dk.ik.solve(robot, T_target)             # IkResult: converged, q, errors
    >>> qdot = dk.ik.joint_rates(robot, q, twist, secondary="centering").qdot
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._arrays import float_array
from ._core import Robot
from ._errors import DiffkinError
from .analysis import MEASURES, Part, _joint_array, _length, _positive, _robot, _rows_mask

__all__ = ["IkBatchResult", "IkResult", "RateResult", "joint_rates", "nominal_configuration", "solve"]

FRAMES = ("space", "body", "hybrid")
ANGULAR_ROWS = 0b000111
"""The bit mask of the angular rows (order wv)."""

Secondary = Union[None, str, Callable[[NDArray[np.float64]], ArrayLike]]


def _limits(limits: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    if limits is None:
        return None
    array = float_array(limits, "limits", "an (n, 2) array of joint limits")
    if array.shape != (n, 2):
        raise DiffkinError("wrong_shape", f"limits: expected shape ({n}, 2), got {array.shape}")
    return array


def _task_weights(weights: ArrayLike | None) -> NDArray[np.float64]:
    if weights is None:
        return np.ones(6)
    array = float_array(weights, "task_weights", "6 positive numbers (order wv)")
    if array.shape != (6,):
        raise DiffkinError("wrong_shape", f"task_weights: expected shape (6,), got {array.shape}")
    return array


def _optional_vector(values: ArrayLike | None, n: int, name: str) -> NDArray[np.float64] | None:
    if values is None:
        return None
    array = float_array(values, name, f"{n} positive numbers")
    if array.shape != (n,):
        raise DiffkinError("wrong_shape", f"{name}: expected shape ({n},), got {array.shape}")
    return array


def _count(value: Any, name: str, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise DiffkinError("wrong_type", f"{name}: expected an integer, got {type(value).__name__}")
    if value < least:
        raise DiffkinError("out_of_range", f"{name}: expected an integer >= {least}, got {value}")
    return int(value)


def _frame(frame: str | None, mask: int) -> str:
    if frame is None:  # a position alone is the position difference, in world axes
        return "body" if mask & ANGULAR_ROWS else "hybrid"
    if frame not in FRAMES:
        raise DiffkinError("unknown_frame", f'frame: expected "space", "body" or "hybrid", got "{frame}"')
    return frame


def nominal_configuration(robot: Robot, limits: ArrayLike | None = None) -> NDArray[np.float64]:
    """The middle of the joint limits (``limits`` (n, 2), else the robot's), 0 for an unlimited
    joint and the bound nearest 0 for a joint limited on one side: :func:`solve`'s default start."""
    robot = _robot(robot)
    return _core.ik_nominal(robot, _limits(limits, robot.dof))


@dataclass(frozen=True)
class IkResult:
    """The outcome of one inverse-kinematics solve.

    ``q`` (n,) is within the limits; ``T`` (4, 4) is FK at ``q``, the pose reached. When
    ``converged`` is False they are the closest configuration found over every attempt, and
    ``position_error`` (m, ``|p_target - p|``) and ``rotation_error`` (rad, the angle of
    ``R^T R_target``) say how far it is. ``iterations`` counts the Levenberg-Marquardt steps
    of all attempts; ``restart`` is the attempt ``q`` comes from (0: from ``q0``).
    ``bool(result)`` is ``converged``.
    """

    converged: bool
    q: NDArray[np.float64]
    T: NDArray[np.float64]
    position_error: float
    rotation_error: float
    iterations: int
    restart: int

    def __bool__(self) -> bool:
        return self.converged

    def __str__(self) -> str:
        errors = f"position error {self.position_error:.3g} m, rotation error {self.rotation_error:.3g} rad"
        if self.converged:
            return f"converged in {self.iterations} iterations (attempt {self.restart}): {errors}"
        return (
            f"did not converge in {self.iterations} iterations: the closest pose found (attempt "
            f"{self.restart}) has {errors}"
        )


@dataclass(frozen=True)
class IkBatchResult:
    """The outcomes of N solves: the fields of :class:`IkResult` with a leading axis N
    (``converged`` a boolean array). ``result[i]`` is target i's :class:`IkResult`."""

    converged: NDArray[np.bool_]
    q: NDArray[np.float64]
    T: NDArray[np.float64]
    position_error: NDArray[np.float64]
    rotation_error: NDArray[np.float64]
    iterations: NDArray[np.int64]
    restart: NDArray[np.int64]

    def __len__(self) -> int:
        return len(self.converged)

    def __getitem__(self, i: int) -> IkResult:
        return IkResult(
            bool(self.converged[i]),
            self.q[i],
            self.T[i],
            float(self.position_error[i]),
            float(self.rotation_error[i]),
            int(self.iterations[i]),
            int(self.restart[i]),
        )

    @property
    def success_rate(self) -> float:
        """The fraction of targets that converged."""
        return float(np.mean(self.converged)) if len(self) else 1.0


def _targets(T_target: Any) -> NDArray[np.float64]:
    T = float_array(T_target, "T_target", "a (4, 4) pose or an (N, 4, 4) array of poses")
    if T.ndim not in (2, 3) or T.shape[-2:] != (4, 4):
        raise DiffkinError("wrong_shape", f"T_target: expected shape (4, 4) or (N, 4, 4), got {T.shape}")
    return T


def solve(
    robot: Robot,
    T_target: ArrayLike,
    q0: ArrayLike | None = None,
    *,
    rows: Part = "full",
    frame: str | None = None,
    position_tolerance: float = 1e-6,
    rotation_tolerance: float = 1e-6,
    max_iterations: int = 100,
    max_restarts: int = 100,
    stall_iterations: int = 10,
    seed: int = 0,
    limits: ArrayLike | None = None,
    damping: float = 1e-8,
    task_weights: ArrayLike | None = None,
    threads: int = 0,
) -> IkResult | IkBatchResult:
    """Inverse kinematics of the pose ``T_target`` (4, 4), or of N poses (N, 4, 4) at once.

    Levenberg-Marquardt on the pose error ``e`` (spec/CONVENTIONS.md §12): each step solves
    ``(J^T W J + (E + damping) I) dq = J^T W e`` with ``E = e^T W e / 2`` (Sugihara 2011) over
    the selected ``rows``, and clamps the iterate into the joint limits. An attempt ends when
    it converges, stalls (its error not down by a tenth in ``stall_iterations`` steps) or
    spends ``max_iterations``; then the next starts from a configuration drawn uniformly
    within the limits, up to ``max_restarts`` times.

    Args:
        robot: the robot.
        T_target: the target pose T_w_e, (4, 4), or (N, 4, 4) for a batch; rigid.
        q0: the start, (n,), or (N, n) for one per target; default :func:`nominal_configuration`.
            Clamped into the limits.
        rows: "full" (the pose), "translational" (the position), "rotational", or a sequence
            of row indices of the error (order wv: 0-2 omega, 3-5 v).
        frame: the frame of the error and the Jacobian: "body", ``log(T^-1 T_target)`` with
            Jb, the SE(3) log in end-effector coordinates; "space", ``log(T_target T^-1)``
            with Js; "hybrid", ``(log(R_target R^T), p_target - p)`` with Jh. Default
            "body", and "hybrid" (the position difference) when ``rows`` has no angular row.
        position_tolerance: converged when the selected rows of the position difference, in
            end-effector axes (body) or world axes (space, hybrid), have a norm within this (m)
        rotation_tolerance: and those of the rotation vector within this (rad).
        max_iterations: the steps of one attempt.
        max_restarts: the random restarts after the attempt from ``q0``.
        stall_iterations: the steps over which an attempt must cut its error by a tenth.
        seed: the restarts' random stream (in a batch, target i takes a stream of its own,
            so its result does not depend on the threads).
        limits: (n, 2) joint limits to respect; default ``robot.limits`` (inf: no limit).
        damping: the bias ``w_N`` of the damping.
        task_weights: W, 6 positive weights of the error rows (order wv).
        threads: cores for a batch (0: all).

    Returns:
        :class:`IkResult`, or :class:`IkBatchResult` for a batch. An unreachable target is
        not an error: it gives ``converged=False`` with the closest pose found, never NaN.

    Raises:
        DiffkinError: not_rigid or non_finite (a target that is not a rigid transform),
            wrong_shape (T_target, limits, task_weights), q_shape or non_finite (q0),
            out_of_range (a tolerance, count, weight or limits out of range), unknown_part,
            unknown_frame.
    """
    robot = _robot(robot)
    n = robot.dof
    T = _targets(T_target)
    limits_array = _limits(limits, n)
    if q0 is None:
        start = nominal_configuration(robot, limits_array)
    else:
        start = _joint_array(q0, n, "q0", batch=T.ndim == 3)
        if start.ndim == 2 and len(start) != len(T):
            raise DiffkinError("q_shape", f"q0: expected shape ({n},) or ({len(T)}, {n}), got {start.shape}")
    mask = _rows_mask(rows)
    frame = _frame(frame, mask)
    _count(threads, "threads", 0)
    q, T_reached, converged, iterations, restart, position, rotation = _core.ik_solve(
        robot,
        T,
        start,
        frame,
        mask,
        _positive(position_tolerance, "position_tolerance", unit=" in metres"),
        _positive(rotation_tolerance, "rotation_tolerance", unit=" in radians"),
        _count(max_iterations, "max_iterations", 1),
        _count(max_restarts, "max_restarts", 0),
        _count(stall_iterations, "stall_iterations", 1),
        _count(seed, "seed", 0) % 2**64,
        limits_array,
        _finite(damping, "damping"),
        _task_weights(task_weights),
        threads,
    )
    if T.ndim == 2:
        return IkResult(
            bool(converged[0]),
            q,
            T_reached,
            float(position[0]),
            float(rotation[0]),
            int(iterations[0]),
            int(restart[0]),
        )
    return IkBatchResult(
        converged,
        q,
        T_reached,
        position,
        rotation,
        np.array(iterations, dtype=np.int64),
        np.array(restart, dtype=np.int64),
    )


@dataclass(frozen=True)
class RateResult:
    """Joint rates and what went into them.

    ``qdot`` (n,): the joint velocities (rad/s, m/s for prismatic joints). ``sigma_min``: the
    smallest singular value of the weighted task Jacobian; ``damping``: the lambda used (0:
    the exact pseudo-inverse); ``rank``: the singular values above 1e-9 of the largest;
    ``scale``: the factor the velocity limits applied to every rate (1: none).
    """

    qdot: NDArray[np.float64]
    sigma_min: float
    damping: float
    rank: int
    scale: float


def joint_rates(
    robot: Robot,
    q: ArrayLike,
    twist: ArrayLike,
    frame: str = "hybrid",
    order: str = "wv",
    *,
    rows: Part = "full",
    max_damping: float = 0.05,
    singular_threshold: float = 0.05,
    joint_weights: ArrayLike | None = None,
    task_weights: ArrayLike | None = None,
    secondary: Secondary = None,
    gain: float = 1.0,
    limits: ArrayLike | None = None,
    measure: str = "yoshikawa",
    measure_part: Part = "translational",
    length: float | None = None,
    velocity_limits: ArrayLike | None = None,
) -> RateResult:
    """The joint rates that make ``twist`` at ``q``: resolved-rate motion by damped least squares.

    With ``J~ = W_x^1/2 J W_q^-1/2 = sum_i s_i u_i v_i^T`` (the selected rows, weighted) and
    ``V~ = W_x^1/2 V``::

        qdot = W_q^-1/2 [ sum_i s_i (u_i . V~) / (s_i^2 + lambda^2) v_i  +  N~ z~ ]

    where ``lambda^2 = (1 - (s_min / singular_threshold)^2) max_damping^2`` while ``s_min``
    is below ``singular_threshold``, else 0 (Nakamura and Hanafusa 1986; Chiaverini 1997);
    ``N~`` projects onto the exact null space of ``J~``, so the secondary motion ``z~ = -gain
    W_q^-1/2 grad h`` never disturbs the twist, damped or not; then, where a rate exceeds its
    velocity limit, every rate is scaled by one factor (the motion keeps its direction).

    Args:
        robot: the robot.
        q: the configuration, (n,).
        twist: V, 6 values in ``frame`` (spec/CONVENTIONS.md §4), halves in ``order``.
        frame: "space", "body" or "hybrid".
        order: "wv" or "vw".
        rows: the rows of the twist to track (order wv), as in :func:`solve`; the rest are free.
        max_damping: the damping at a singularity.
        singular_threshold: the smallest singular value below which the damping rises.
        joint_weights: (n,) positive; the rates minimise ``qdot^T W_q qdot`` among those that
            track the twist.
        task_weights: 6 positive weights of the twist's rows (order wv).
        secondary: None; "centering" (descend ``1/2 sum ((q_i - c_i) / (u_i - l_i))^2`` over
            the joints with finite ``limits``; Liegeois 1977); "manipulability" (ascend
            ``measure``, descend it for "condition"); or a function ``q -> grad h`` (n,) of
            your cost h to descend.
        gain: k >= 0 of the secondary motion.
        limits: (n, 2) limits of "centering"; default ``robot.limits``.
        measure: the manipulability measure of "manipulability" (see :func:`diffkin.manipulability`).
        measure_part: its rows.
        length: its characteristic length (m), for a part that mixes metres and radians.
        velocity_limits: (n,) positive limits of ``|qdot_i|``.

    Raises:
        DiffkinError: q_shape, non_finite (q, twist, the gradient), wrong_shape (twist,
            weights, limits, the gradient's result), out_of_range, unknown_part,
            unknown_frame, unknown_order, unknown_secondary, unknown_measure,
            mimic_unsupported (manipulability of a robot with mimic joints).
    """
    robot = _robot(robot)
    n = robot.dof
    q_array = _joint_array(q, n, "q", batch=False)
    V = float_array(twist, "twist", "6 numbers")
    if V.shape != (6,):
        raise DiffkinError("wrong_shape", f"twist: expected shape (6,), got {V.shape}")
    if not np.all(np.isfinite(V)):
        raise DiffkinError("non_finite", "twist: contains NaN or infinity")
    gradient = None
    if secondary is None:
        name = "none"
    elif callable(secondary):
        name, gradient = "gradient", secondary
    elif isinstance(secondary, str) and secondary in ("centering", "manipulability"):
        name = secondary
    else:
        raise DiffkinError(
            "unknown_secondary",
            f'secondary: expected "centering", "manipulability", a function or None, got {secondary!r}',
        )
    if name == "manipulability" and measure not in MEASURES:
        raise DiffkinError("unknown_measure", f'measure: expected one of {", ".join(MEASURES)}, got "{measure}"')
    qdot, sigma_min, damping, rank, scale = _core.ik_joint_rates(
        robot,
        q_array,
        V,
        frame,
        order,
        _rows_mask(rows),
        _finite(max_damping, "max_damping"),
        _finite(singular_threshold, "singular_threshold"),
        _optional_vector(joint_weights, n, "joint_weights"),
        _task_weights(task_weights),
        name,
        _finite(gain, "gain"),
        _limits(limits, n),
        measure,
        _rows_mask(measure_part),
        _length(length),
        "hybrid",
        gradient,
        _optional_vector(velocity_limits, n, "velocity_limits"),
    )
    return RateResult(qdot, float(sigma_min), float(damping), int(rank), float(scale))


def _finite(value: Any, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise DiffkinError("wrong_type", f"{name}: expected a number, got {type(value).__name__}") from None
    if not math.isfinite(x):
        raise DiffkinError("non_finite", f"{name}: expected a finite number, got {x}")
    return x
