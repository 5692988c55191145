"""Pictures of a robot with matplotlib: the arm, its manipulability ellipsoid, the columns
of its space Jacobian as screw axes, and heat maps of manipulability.

Every ``plot_*`` function draws on ``ax``, or, when ``ax`` is None, on a new figure of
pyplot (``plt.figure``), and returns the axes: ``plt.show()`` shows the figure, Jupyter
shows it under its cell, and ``ax.figure.savefig("arm.png")`` writes PNG or SVG
(``plt.close(ax.figure)`` lets it go). Planar arms (see :func:`is_planar`) are drawn in 2D
in the world xy plane, every other robot in 3D. Lengths are in metres, in world
coordinates (spec/CONVENTIONS.md §3).

    >>> ax = plots.plot_arm(robot, q)
    >>> plots.plot_ellipsoid(robot, q, ax=ax)
    >>> plt.show()

matplotlib comes with the extra ``diffkin[plot]``; ``dk.plots`` imports this module.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Literal, TypeGuard

import numpy as np
from numpy.typing import ArrayLike, NDArray

import diffkin as dk
from diffkin._extras import missing_extra
from diffkin._types import EllipsoidKind

try:
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes
except ModuleNotFoundError as error:
    raise missing_extra(error, "plot", "diffkin.plots") from error
if TYPE_CHECKING:
    from matplotlib.collections import Collection
    from mpl_toolkits.mplot3d import Axes3D

LINK_COLOR = "#303030"
"""Colour of the links."""
AXIS_COLOR = "#1f77b4"
"""Colour of the joint axes."""
FRAME_COLORS = ("#d62728", "#2ca02c", "#1f77b4")
"""Colours of a frame's x, y and z axes."""
ELLIPSOID_COLOR = "#ff7f0e"
"""Colour of the manipulability ellipsoid."""
SCREW_COLORS = ("#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f")
"""Colours of the screw axes, joint by joint."""


def is_planar(robot: dk.Robot) -> bool:
    """Whether the robot moves in a plane z = const of the world frame.

    True when at home every revolute joint's axis is along world z and every prismatic
    joint slides in the xy plane (screw joints, with motion along z, are not planar).
    """
    J_space = robot.jacobian(np.zeros(robot.dof), "space")
    omega, v = J_space[dk.ANGULAR : dk.ANGULAR + 3], J_space[dk.LINEAR : dk.LINEAR + 3]
    return bool(np.allclose(omega[:2], 0.0, atol=1e-9) and np.allclose(v[2], 0.0, atol=1e-9))


def new_axes(robot: dk.Robot) -> Axes:
    """Empty axes on a new pyplot figure: 2D for a planar arm, 3D otherwise, with equal scales."""
    figure = plt.figure(figsize=(6.0, 6.0), layout="constrained")
    if is_planar(robot):
        ax = figure.add_subplot()
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, color="#e0e0e0")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    else:
        ax = figure.add_subplot(projection="3d")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
    return ax


def _is_3d(ax: Axes) -> TypeGuard[Axes3D]:
    return ax.name == "3d"


def _xy(point: NDArray[np.float64]) -> tuple[float, float]:
    """The x and y of a world point, the position on 2D axes."""
    return float(point[0]), float(point[1])


def _line(ax: Axes, points: ArrayLike, **style: Any) -> None:
    """Draws a polyline through (k, 3) world points, projected on xy for 2D axes."""
    points = np.asarray(points)
    ax.plot(*(points.T if _is_3d(ax) else points[:, :2].T), **style)


def _arrow(ax: Axes, origin: NDArray[np.float64], direction: NDArray[np.float64], color: str) -> None:
    """Draws ``direction`` as an arrow from ``origin`` (world points)."""
    if _is_3d(ax):
        ax.quiver(*origin, *direction, color=color, linewidth=1.5, arrow_length_ratio=0.2)
    elif np.linalg.norm(direction[:2]) > 1e-12:
        ax.annotate(
            "",
            xy=_xy(origin + direction),
            xytext=_xy(origin),
            arrowprops={"arrowstyle": "->", "color": color, "linewidth": 1.5},
        )


def _label(ax: Axes, point: NDArray[np.float64], text: str, color: str, below: bool = False) -> None:
    """Writes ``text`` next to a world point, above and right of it, or below and right."""
    if _is_3d(ax):
        ax.text(*point, text, color=color, fontsize=9)
    else:
        ax.annotate(
            text, _xy(point), xytext=(8, -14 if below else 6), textcoords="offset points", color=color, fontsize=9
        )


def _equal_scale(ax: Axes) -> None:
    """Refits the limits to all data, with equal scales on every axis of 3D axes."""
    ax.relim()
    ax.autoscale(True)
    ax.autoscale_view()
    if not _is_3d(ax):
        return
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    center, radius = limits.mean(axis=1), (limits[:, 1] - limits[:, 0]).max() / 2
    ax.set_xlim3d(center[0] - radius, center[0] + radius)
    ax.set_ylim3d(center[1] - radius, center[1] + radius)
    ax.set_zlim3d(center[2] - radius, center[2] + radius)
    ax.set_box_aspect((1.0, 1.0, 1.0))


def arm_size(robot: dk.Robot, q: ArrayLike) -> float:
    """The largest distance from the base to a link frame or the end effector at q, in metres (1 if 0)."""
    points = np.vstack([robot.frames(q)[:, :3, 3], robot.fk(q)[:3, 3]])
    size = float(np.linalg.norm(points - points[0], axis=1).max())
    return size if size > 1e-9 else 1.0


def joint_axes(robot: dk.Robot, q: ArrayLike) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Each joint's axis at q as (point, unit direction), in world coordinates.

    The direction is the column's omega (revolute, screw) or v (prismatic) of J_space
    (spec/CONVENTIONS.md §4). The point is where the axis comes closest to a link frame's
    origin: the joint's own frame origin, which lies on the axis for DH and PoE robots
    alike. A prismatic joint's axis is only a direction; its point is the origin of the
    first of frames[i - 1], frames[i], ... on whose z axis joint i slides.
    """
    frames_w, J_space = robot.frames(q), robot.jacobian(q, "space")
    origins, z_axes = frames_w[:, :3, 3], frames_w[:, :3, 2]
    axes = []
    for i in range(robot.dof):
        omega, v = J_space[dk.ANGULAR : dk.ANGULAR + 3, i], J_space[dk.LINEAR : dk.LINEAR + 3, i]
        if np.linalg.norm(omega) > 1e-12:
            on_axis = np.cross(omega, v)  # the axis point nearest the world origin, |omega| = 1
            feet = on_axis + np.outer((origins - on_axis) @ omega, omega)
            axes.append((feet[np.argmin(np.linalg.norm(origins - feet, axis=1))], omega))
        else:
            sliding = [k for k in range(i, len(frames_w)) if abs(z_axes[k] @ v) > 1 - 1e-9]
            axes.append((origins[sliding[0] if sliding else i], v))
    return axes


def plot_frame(ax: Axes, T_w_f: ArrayLike, length: float, label: str = "") -> Axes:
    """Draws frame f as a triad of arrows, x red, y green, z blue, each ``length`` metres long."""
    T_w_f = np.asarray(T_w_f)
    for k, color in enumerate(FRAME_COLORS):
        _arrow(ax, T_w_f[:3, 3], length * T_w_f[:3, k], color)
    if label:
        _label(ax, T_w_f[:3, 3], label, LINK_COLOR)
    return ax


def plot_arm(robot: dk.Robot, q: ArrayLike, ax: Axes | None = None, *, all_frames: bool = False) -> Axes:
    """Draws the arm at q: links through the frame origins, joint axes, base and end-effector frames.

    Args:
        robot: the robot.
        q: (n,) joint values in radians (metres for prismatic joints).
        ax: axes to draw on; None for new ones (:func:`new_axes`).
        all_frames: also draw every link frame of ``robot.frames(q)`` (spec/CONVENTIONS.md §6.4).

    Returns:
        The axes. Revolute axes of a planar arm, normal to the picture, are drawn as circles.
    """
    ax = new_axes(robot) if ax is None else ax
    frames_w = robot.frames(q)
    T_w_e = robot.fk(q)
    size = arm_size(robot, q)
    _line(
        ax,
        np.vstack([frames_w[:, :3, 3], T_w_e[:3, 3]]),
        color=LINK_COLOR,
        linewidth=3,
        solid_capstyle="round",
        zorder=2,
    )
    for i, (point, direction) in enumerate(joint_axes(robot, q)):
        prismatic = robot.variable_types[i] == "prismatic"
        if _is_3d(ax) or prismatic:
            ends = [point - 0.12 * size * direction, point + 0.12 * size * direction]
            _line(ax, ends, color=AXIS_COLOR, linewidth=1.5, linestyle="--", zorder=3)
        else:
            ax.plot(
                *point[:2],
                marker="o",
                markersize=10,
                markerfacecolor="white",
                markeredgecolor=AXIS_COLOR,
                markeredgewidth=2,
                zorder=4,
            )
        _label(ax, point, str(i + 1), AXIS_COLOR)
    shown = frames_w if all_frames else frames_w[:1]
    for k, T_w_f in enumerate(shown):
        plot_frame(ax, T_w_f, 0.15 * size, "base" if k == 0 else "")
    plot_frame(ax, T_w_e, 0.15 * size, "e")
    ax.set_title(f"{robot.name}, q = ({', '.join(f'{x:.3g}' for x in np.asarray(q, dtype=float))})")
    _equal_scale(ax)
    return ax


def plot_ellipsoid(
    robot: dk.Robot,
    q: ArrayLike,
    ax: Axes | None = None,
    *,
    kind: EllipsoidKind = "velocity",
    part: Literal["translational", "rotational"] = "translational",
    scale: float = 1.0,
) -> Axes:
    """Draws the manipulability ellipsoid at the end-effector origin; an ellipse for planar arms.

    The ellipsoid is ``{J qdot : |qdot| <= 1}`` for ``kind="velocity"``, with J the
    ``part="translational"`` (m/s per rad/s) or ``"rotational"`` rows of the hybrid
    Jacobian: its semi-axes are the singular values of J. ``kind="force"`` gives the force
    ellipsoid, whose unbounded axes at a singularity are left out; see
    :func:`diffkin.ellipsoid`. The semi-axes are drawn multiplied by ``scale``, so that by
    default 1 m/s reads as 1 m.

    Raises:
        DiffkinError: unknown_part for a part other than translational or rotational.
    """
    if part not in ("translational", "rotational"):
        raise dk.DiffkinError("unknown_part", f"plot_ellipsoid: part must be translational or rotational, got {part!r}")
    ax = new_axes(robot) if ax is None else ax
    ellipsoid = dk.ellipsoid(robot, q, kind=kind, part=part)
    center = robot.fk(q)[:3, 3]
    lengths = np.asarray(ellipsoid.lengths, dtype=float)
    bounded = np.flatnonzero(np.isfinite(lengths))  # a force ellipsoid is unbounded where J is singular
    semi_axes = np.zeros((3, 3))  # columns
    semi_axes[:, : len(bounded)] = np.asarray(ellipsoid.axes)[:, bounded] * (scale * lengths[bounded])
    if _is_3d(ax):
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 40), np.linspace(0, np.pi, 20))
        sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
        surface = center[:, None, None] + np.einsum("ik,kab->iab", semi_axes, sphere)
        ax.plot_wireframe(*surface, color=ELLIPSOID_COLOR, linewidth=0.5, alpha=0.7)
    else:
        in_plane = np.argsort(-np.linalg.norm(semi_axes[:2], axis=0))[:2]
        t = np.linspace(0, 2 * np.pi, 200)
        curve = center[:, None] + semi_axes[:, in_plane] @ np.stack([np.cos(t), np.sin(t)])
        ax.plot(*curve[:2], color=ELLIPSOID_COLOR, linewidth=2, zorder=5)
        ax.fill(*curve[:2], color=ELLIPSOID_COLOR, alpha=0.15, zorder=1)
    _equal_scale(ax)
    return ax


def plot_screws(robot: dk.Robot, q: ArrayLike, ax: Axes | None = None) -> Axes:
    """Draws each column of J_space at q as its screw axis, labelled S_i with its pitch.

    A revolute or screw column (omega, v), |omega| = 1, is the line through omega x v with
    direction omega and pitch omega . v; a prismatic column (0, v) is the direction v, drawn
    as an arrow. For planar arms, axes normal to the picture are drawn as a dot (omega
    towards the viewer) or a cross (away from the viewer).
    """
    ax = new_axes(robot) if ax is None else ax
    J_space = robot.jacobian(q, "space")
    size = arm_size(robot, q)
    for i, (point, direction) in enumerate(joint_axes(robot, q)):
        color = SCREW_COLORS[i % len(SCREW_COLORS)]
        omega, v = J_space[dk.ANGULAR : dk.ANGULAR + 3, i], J_space[dk.LINEAR : dk.LINEAR + 3, i]
        pitch = float(omega @ v)
        text = f"S{i + 1}" + (f" (h = {pitch:.3g} m/rad)" if abs(pitch) > 1e-12 else "")
        tip = point + 0.3 * size * direction
        if robot.variable_types[i] == "prismatic":
            _arrow(ax, point, tip - point, color)
        elif _is_3d(ax):
            _line(ax, [point - 0.3 * size * direction, tip], color=color, linewidth=1.5)
            _arrow(ax, point, 0.15 * size * direction, color)
        else:
            tip = point
            ax.plot(
                *point[:2],
                marker="o",
                markersize=16,
                markerfacecolor="none",
                markeredgecolor=color,
                markeredgewidth=1.5,
                zorder=6,
            )
            ax.plot(*point[:2], marker="." if direction[2] > 0 else "x", markersize=8, color=color, zorder=6)
        _label(ax, tip, text, color, below=True)
    _equal_scale(ax)
    return ax


def joint_grid(q: ArrayLike, joints: Sequence[int], values: Sequence[ArrayLike]) -> NDArray[np.float64]:
    """The (k_i k_j, n) configurations that set joints (i, j), counted from 0, to every pair of values.

    ``values`` holds the (k_i,) values of joint i and the (k_j,) values of joint j; the
    other joints keep their values in q. Row ``a k_j + b`` has ``q_i = values[0][a]`` and
    ``q_j = values[1][b]``.
    """
    i, j = joints
    grid_i, grid_j = np.meshgrid(np.asarray(values[0], dtype=float), np.asarray(values[1], dtype=float), indexing="ij")
    Q = np.tile(np.asarray(q, dtype=float), (grid_i.size, 1))
    Q[:, i], Q[:, j] = grid_i.ravel(), grid_j.ravel()
    return Q


def plot_manipulability_map(
    robot: dk.Robot,
    Q: ArrayLike,
    values: ArrayLike,
    *,
    joints: Sequence[int] = (0, 1),
    space: str = "auto",
    label: str = "manipulability",
    log: bool = False,
    ax: Axes | None = None,
) -> Axes:
    """A heat map of ``values`` (N,) at the configurations Q (N, n) of :func:`joint_grid`.

    Args:
        space: ``"joint"`` for a map over the two swept joint values, ``"workspace"`` for a
            map over the end-effector positions (x, y), ``"auto"`` for workspace when
            :func:`is_planar` and joint otherwise.
        joints: the two swept joints of Q, counted from 0.
        label: the colour bar's label.
        log: a logarithmic colour scale, for condition numbers that grow without bound
            near a singularity. Values that are not finite are left blank.
    """
    Q, values = np.asarray(Q, dtype=float), np.asarray(values, dtype=float)
    workspace = space == "workspace" or (space == "auto" and is_planar(robot))
    if ax is None:
        ax = plt.figure(figsize=(6.5, 5.5), layout="constrained").add_subplot()
    finite = np.isfinite(values)  # a condition number is infinite at a singularity: left blank
    image: Collection
    if workspace:
        positions = robot.fk(Q[finite])[:, :3, 3]
        cells = int(np.clip(np.sqrt(len(Q)) / 2, 10, 60))  # about four configurations per cell
        image = ax.hexbin(
            positions[:, 0],
            positions[:, 1],
            C=values[finite],
            gridsize=cells,
            reduce_C_function=np.mean,
            cmap="viridis",
            norm="log" if log else None,
        )
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{label} of {robot.name} over its workspace")
    else:
        i, j = joints
        shape = (len(np.unique(Q[:, i])), len(np.unique(Q[:, j])))
        image = ax.pcolormesh(
            Q[:, i].reshape(shape),
            Q[:, j].reshape(shape),
            np.ma.masked_where(~finite, values).reshape(shape),
            shading="auto",
            cmap="viridis",
            norm="log" if log else None,
        )
        units = ["m" if kind == "prismatic" else "rad" for kind in robot.variable_types]
        ax.set_xlabel(f"q_{i + 1} [{units[i]}]")
        ax.set_ylabel(f"q_{j + 1} [{units[j]}]")
        ax.set_title(f"{label} of {robot.name}")
    ax.figure.colorbar(image, ax=ax, label=label)
    return ax


def plot_workspace_atlas(
    voxels: dk.sweeps.VoxelMap, robot: dk.Robot | None = None, *, fig: plt.Figure | None = None
) -> Axes:
    """The workspace atlas of a sweep's voxels (:attr:`diffkin.sweeps.SweepResult.voxels`):
    the reached voxels in 3-D, cut open at y = 0 so that the inside shows, and the best
    measure seen from the side (over y) and from above (over z), each pixel the best voxel
    along its line of sight. Colours: the voxel's best measure (the largest; the smallest
    for the condition number). Returns the 3-D axes.
    """
    if fig is None:
        fig = plt.figure(figsize=(12, 4.6), layout="constrained")
    better = np.fmax if voxels.better == "max" else np.fmin
    best = voxels.best
    finite = best[np.isfinite(best)]
    norm = None
    if voxels.measure == "condition" and finite.size:
        from matplotlib.colors import LogNorm

        norm = LogNorm(vmin=max(float(finite.min()), 1.0), vmax=float(finite.max()))
    lo = float(finite.min()) if finite.size else 0.0
    hi = float(finite.max()) if finite.size else 1.0
    cmap = "viridis" if voxels.better == "max" else "viridis_r"
    ax3d = fig.add_subplot(1, 3, 1, projection="3d")
    centres = voxels.centers()
    values = best[voxels.count > 0]
    shown = centres[:, 1] <= 0.0  # the half at y <= 0: a cut through the base's xz plane
    ax3d.scatter(
        centres[shown, 0],
        centres[shown, 1],
        centres[shown, 2],
        c=values[shown],
        cmap=cmap,
        norm=norm,
        vmin=None if norm else lo,
        vmax=None if norm else hi,
        s=4,
        marker="s",
        linewidths=0,
        alpha=0.9,
    )
    ax3d.set_xlabel("x [m]")
    ax3d.set_ylabel("y [m]")
    ax3d.set_zlabel("z [m]")
    ax3d.set_box_aspect(np.ptp(centres, axis=0) + voxels.size if len(centres) else (1, 1, 1))
    ax3d.set_title("reached voxels, cut at y = 0")
    extent_of = [(voxels.origin[a], voxels.origin[a] + voxels.size * voxels.count.shape[a]) for a in range(3)]
    image = None
    for column, (axis, (u, v)) in enumerate(((1, (0, 2)), (2, (0, 1))), start=2):
        ax = fig.add_subplot(1, 3, column)
        projected = better.reduce(best, axis=axis)  # NaN (no voxel) is skipped by fmax and fmin
        image = ax.imshow(
            projected.T,
            origin="lower",
            cmap=cmap,
            norm=norm,
            vmin=None if norm else lo,
            vmax=None if norm else hi,
            interpolation="nearest",
            extent=(*extent_of[u], *extent_of[v]),
        )
        names = "xyz"
        ax.set_xlabel(f"{names[u]} [m]")
        ax.set_ylabel(f"{names[v]} [m]")
        ax.set_title(f"best {voxels.measure} over {names[axis]}")
        ax.set_aspect("equal")
    label = f"best {voxels.measure} in the voxel"
    if image is not None:
        fig.colorbar(image, ax=fig.axes[1:], label=label, shrink=0.9)
    name = robot.name if robot is not None else "the robot"
    fig.suptitle(
        f"Workspace of {name}: {np.count_nonzero(voxels.count)} voxels of {voxels.size * 100:.3g} cm, "
        f"{voxels.volume:.3g} m^3 reached"
    )
    return ax3d
