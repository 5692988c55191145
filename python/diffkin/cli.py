"""The ``diffkin`` command: the kinematics of a robot from the terminal.

    diffkin fk puma560 --q 0,-0.5,0.8,0,0.6,0
    diffkin jacobian planar2r --q 30,-20 --deg --frame hybrid --format json

ROBOT is a built-in name (``diffkin models`` lists them), a model file (.json), or a URDF
with ``--base`` and ``--tip`` link names. ``--q`` takes the joint values separated by
commas or spaces, in radians (metres for prismatic joints), or in degrees with ``--deg``;
without it, q = 0. Output is an aligned table, or ``--format json|csv`` for scripts; JSON
and CSV carry full precision and q in radians. Conventions: spec/CONVENTIONS.md.

Exit status: 0 on success; 1 for a diffkin error, printed as the one line
``diffkin: error [code]: message`` on standard error; 2 for a usage error; 3 when
``check`` fails, ``equivalent`` finds the robots different or ``ik`` does not converge.
"""

from __future__ import annotations

import csv
import json
import math
import pathlib
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

import diffkin as dk
from diffkin._extras import EXTRAS, missing_extra
from diffkin._types import Frame, Measure, Order, PartName  # click.Choice passes the commands one of these names

try:
    import click
    from rich import box
    from rich.console import Console
    from rich.table import Table
except ModuleNotFoundError as error:
    raise missing_extra(error, "cli", "the diffkin command") from error
if TYPE_CHECKING:
    import distributed
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FAILED = 3
"""Exit status of a check that failed, of robots that are not equivalent, of an IK that did not converge."""

TWIST_ROWS = {
    "wv": ("omega_x", "omega_y", "omega_z", "v_x", "v_y", "v_z"),
    "vw": ("v_x", "v_y", "v_z", "omega_x", "omega_y", "omega_z"),
}
"""Row labels of a Jacobian in each order (spec/CONVENTIONS.md §2)."""


class JointValues(click.ParamType):
    """A vector of numbers written as ``0.1,-0.5,0.3`` or ``"0.1 -0.5 0.3"``."""

    name = "q1,q2,..."

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> NDArray[np.float64]:
        if isinstance(value, np.ndarray):
            return value
        text = str(value).strip()
        tokens = [token.strip() for token in text.split(",")] if "," in text else text.split()
        if not tokens or tokens == [""]:
            self.fail("expected numbers separated by commas, e.g. 0.1,-0.5,0.3", param, ctx)
        numbers = []
        for k, token in enumerate(tokens):
            if not token:
                self.fail(f"{text!r}: value {k + 1} is empty", param, ctx)
            try:
                numbers.append(float(token))
            except ValueError:
                self.fail(f"{token!r} is not a number", param, ctx)
        return np.array(numbers)


def joint_values(robot: dk.Robot, q: NDArray[np.float64] | None, deg: bool) -> NDArray[np.float64]:
    """q in radians and metres: zeros when not given; degrees converted for non-prismatic joints."""
    if q is None:
        return np.zeros(robot.dof)
    if len(q) != robot.dof:
        raise dk.DiffkinError("q_shape", f"--q: {robot.name} has {robot.dof} joints, got {len(q)} values")
    if not deg:
        return q
    angular = np.array([kind != "prismatic" for kind in robot.variable_types])
    return np.where(angular, np.deg2rad(q), q)


def _cell(value: Any, precision: int) -> str:
    """A table cell: floats rounded to ``precision`` decimals, without a sign on zero."""
    if isinstance(value, (float, np.floating)):
        text = f"{value:.{precision}f}"
        return text[1:] if text.startswith("-") and float(text) == 0 else text
    return str(value)


def finite_or_null(value: Any) -> Any:
    """``value`` with every number that is not finite replaced by None: JSON has no infinity
    and no NaN (RFC 8259), and where diffkin gives one (the condition number at a
    singularity, docs/cli.md) the command writes null."""
    if isinstance(value, dict):
        return {key: finite_or_null(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_null(item) for item in value]
    if isinstance(value, (float, np.floating)) and not math.isfinite(value):
        return None
    return value


def emit(
    fmt: str, header: Sequence[str], rows: Sequence[Sequence[Any]], record: dict[str, Any], title: str, precision: int
) -> None:
    """Prints one result as an aligned table, a strict JSON object (``record``, numbers that
    are not finite as null) or CSV (``header`` and ``rows``)."""
    if fmt == "json":
        click.echo(json.dumps(finite_or_null(record), allow_nan=False))
    elif fmt == "csv":
        writer = csv.writer(sys.stdout, lineterminator="\n")
        writer.writerow(header)
        writer.writerows([repr(float(x)) if isinstance(x, (float, np.floating)) else x for x in row] for row in rows)
    else:
        table = Table(*header, box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
        for column, first in zip(table.columns, rows[0] if rows else ()):
            column.justify = "right" if isinstance(first, (int, float, np.number)) else "left"
        for row in rows:
            table.add_row(*(_cell(x, precision) for x in row))
        console = Console(highlight=False, width=None if sys.stdout.isatty() else 1000)
        console.print(title, soft_wrap=True)
        console.print(table)


def _q_text(q: NDArray[np.float64], precision: int) -> str:
    return "(" + ", ".join(_cell(float(x), precision) for x in q) + ")"


def robot_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """ROBOT and the URDF link options."""
    command = click.option("--tip", metavar="LINK", help="URDF only: the end-effector link.")(command)
    command = click.option("--base", metavar="LINK", help="URDF only: the base link.")(command)
    return click.argument("robot")(command)


def q_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """--q and --deg."""
    command = click.option("--deg", is_flag=True, help="--q is in degrees (prismatic joints stay in metres).")(command)
    return click.option("--q", type=JointValues(), help="Joint values, e.g. 0.1,-0.5,0.3 (default: all zero).")(command)


def output_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """--format and --precision."""
    command = click.option(
        "--precision", type=click.IntRange(0, 17), default=4, show_default=True, help="Decimals in tables."
    )(command)
    return click.option(
        "--format",
        "fmt",
        type=click.Choice(["table", "json", "csv"]),
        default="table",
        show_default=True,
        help="Output format.",
    )(command)


def picture_path(ctx: click.Context, param: click.Parameter, value: str | None) -> str | None:
    """Checks that a picture's file name ends in .png or .svg."""
    if value is not None and pathlib.Path(value).suffix.lower() not in (".png", ".svg"):
        raise click.BadParameter(f"{value}: the picture's name must end in .png or .svg", ctx, param)
    return value


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(dk.__version__, prog_name="diffkin")
def app() -> None:
    """Differential kinematics of serial manipulators: FK, Jacobians, checks, pictures.

    ROBOT is a built-in name (see `diffkin models`), a model file, or a URDF with
    --base and --tip. Conventions: spec/CONVENTIONS.md.
    """


@app.command()
@robot_options
@q_options
@output_options
def fk(
    robot: str, base: str | None, tip: str | None, q: NDArray[np.float64] | None, deg: bool, fmt: str, precision: int
) -> None:
    """The end-effector pose T_w_e(q): columns x_e, y_e, z_e and the position p."""
    arm = dk.load(robot, base=base, tip=tip)
    q = joint_values(arm, q, deg)
    T_w_e = arm.fk(q)
    rows = [[label, *map(float, T_w_e[i])] for i, label in enumerate(("x", "y", "z", ""))]
    emit(
        fmt,
        ["row", "x_e", "y_e", "z_e", "p"],
        rows,
        {"robot": arm.name, "q": q.tolist(), "T": T_w_e.tolist()},
        f"T_w_e of {arm.name} at q = {_q_text(q, precision)}",
        precision,
    )


@app.command()
@robot_options
@q_options
@click.option(
    "--frame",
    type=click.Choice(["space", "body", "hybrid"]),
    default="space",
    show_default=True,
    help="space: [V_s] = Tdot T^-1; body: Ad(T^-1) Js; hybrid: the DH z x (o_n - o_j) form.",
)
@click.option(
    "--order", type=click.Choice(["wv", "vw"]), default="wv", show_default=True, help="Rows (omega, v) or (v, omega)."
)
@output_options
def jacobian(
    robot: str,
    base: str | None,
    tip: str | None,
    q: NDArray[np.float64] | None,
    deg: bool,
    frame: Frame,
    order: Order,
    fmt: str,
    precision: int,
) -> None:
    """The 6 x n geometric Jacobian in the space, body or hybrid frame (spec/CONVENTIONS.md §4)."""
    arm = dk.load(robot, base=base, tip=tip)
    q = joint_values(arm, q, deg)
    J = arm.jacobian(q, frame, order)
    rows = [[label, *map(float, J[i])] for i, label in enumerate(TWIST_ROWS[order])]
    record = {"robot": arm.name, "q": q.tolist(), "frame": frame, "order": order, f"J_{frame}": J.tolist()}
    emit(
        fmt,
        ["row", *(f"q_{j + 1}" for j in range(arm.dof))],
        rows,
        record,
        f"J_{frame} of {arm.name} at q = {_q_text(q, precision)}, order {order}",
        precision,
    )


@app.command()
@robot_options
@q_options
@click.option("--tolerance", type=float, help="Largest accepted error of every entry (default: tied to each step).")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the random q when --q is not given.")
@output_options
def check(
    robot: str,
    base: str | None,
    tip: str | None,
    q: NDArray[np.float64] | None,
    deg: bool,
    tolerance: float | None,
    seed: int,
    fmt: str,
    precision: int,
) -> None:
    """Checks the Jacobians, J-dot and the Hessian against central finite differences of FK.

    Without --q the check runs at a random configuration within the joint limits. Exit
    status 3 when it fails. See diffkin.check.
    """
    arm = dk.load(robot, base=base, tip=tip)
    report = dk.check(arm, None if q is None else joint_values(arm, q, deg), tolerance=tolerance, seed=seed)
    if fmt == "table":
        click.echo(str(report).rstrip())
    else:
        rows = [
            [e.quantity, e.frame, e.order, c + 1, float(e.errors[c]), float(e.tolerances[c]), e.passed]
            for e in report.entries
            for c in range(len(e.errors))
        ]
        record = {
            "robot": arm.name,
            "q": report.q.tolist(),
            "passed": report.passed,
            "entries": [
                {
                    "quantity": e.quantity,
                    "frame": e.frame,
                    "order": e.order,
                    "passed": e.passed,
                    "errors": e.errors.tolist(),
                    "tolerances": e.tolerances.tolist(),
                }
                for e in report.entries
            ],
        }
        emit(fmt, ["quantity", "frame", "order", "column", "error", "tolerance", "passed"], rows, record, "", precision)
    if not report.passed:
        click.get_current_context().exit(FAILED)


@app.command()
@click.argument("robot_a")
@click.argument("robot_b")
@click.option(
    "--samples", type=click.IntRange(1), default=100, show_default=True, help="Random configurations compared."
)
@click.option("--base-offset", is_flag=True, help="Allow a constant transform before the chain.")
@click.option("--tool-offset", is_flag=True, help="Allow a constant transform after the chain.")
@click.option("--tolerance", type=float, default=1e-9, show_default=True, help="Largest accepted difference.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the random configurations.")
@output_options
def equivalent(
    robot_a: str,
    robot_b: str,
    samples: int,
    base_offset: bool,
    tool_offset: bool,
    tolerance: float,
    seed: int,
    fmt: str,
    precision: int,
) -> None:
    """Whether two robots have the same FK and Jacobians. Exit status 3 when they differ.

    Each of ROBOT_A and ROBOT_B is a built-in name, a model file or a URDF (between its
    root and its only leaf). See diffkin.equivalent.
    """
    report = dk.equivalent(
        dk.load(robot_a),
        dk.load(robot_b),
        samples,
        base_offset=base_offset,
        tool_offset=tool_offset,
        seed=seed,
        tolerance=tolerance,
    )
    if fmt == "table":
        click.echo(str(report).rstrip())
    else:
        record = {
            "equivalent": report.equivalent,
            "reason": report.reason,
            "errors": report.errors,
            "worst_error": report.worst_error,
            "worst_q": None if report.worst_q is None else report.worst_q.tolist(),
        }
        emit(
            fmt,
            ["quantity", "max_difference"],
            [[name, float(error)] for name, error in report.errors.items()],
            record,
            "",
            precision,
        )
    if not report.equivalent:
        click.get_current_context().exit(FAILED)


@app.command()
@click.argument("source")
@click.argument("target", type=click.Path(dir_okay=False, writable=True))
@click.option("--base", metavar="LINK", help="URDF source only: the base link.")
@click.option("--tip", metavar="LINK", help="URDF source only: the end-effector link.")
def convert(source: str, target: str, base: str | None, tip: str | None) -> None:
    """Converts a robot to a model file (.json, PoE screws) or a URDF (.urdf), by TARGET's extension.

    SOURCE is a ROBOT: a built-in name, a DH or PoE model file, or a URDF.
    """
    dk.save(dk.load(source, base=base, tip=tip), target)


JOINT_LETTERS = {"revolute": "R", "prismatic": "P", "screw": "H"}


@app.command()
@output_options
def models(fmt: str, precision: int) -> None:
    """The built-in robots, usable as ROBOT by name."""
    robots = {name: dk.load(name) for name in dk.models()}
    rows = [
        [name, arm.name, arm.dof, "".join(JOINT_LETTERS[kind] for kind in arm.variable_types)]
        for name, arm in robots.items()
    ]
    record = {
        "models": [
            {"name": name, "robot": arm.name, "dof": arm.dof, "joints": arm.variable_types}
            for name, arm in robots.items()
        ]
    }
    emit(
        fmt,
        ["name", "robot", "dof", "joints"],
        rows,
        record,
        "Built-in robots (joints: R revolute, P prismatic, H screw)",
        precision,
    )


def measure_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """--measure and --part of a manipulability."""
    command = click.option(
        "--part",
        type=click.Choice(list(dk.analysis.PARTS)),
        default="translational",
        show_default=True,
        help="The rows of the Jacobian measured.",
    )(command)
    return click.option(
        "--measure",
        type=click.Choice(dk.analysis.MEASURES),
        default="yoshikawa",
        show_default=True,
        help="yoshikawa: sqrt det(A A^T); condition: s_max / s_min; inverse_condition: "
        "s_min / s_max; min_singular_value: s_min; isotropy (see diffkin.manipulability).",
    )(command)


@app.command()
@robot_options
@q_options
@measure_options
@click.option("--length", type=float, help="For --part full: a characteristic length (m) that divides the linear rows.")
@click.option(
    "--frame",
    type=click.Choice(["space", "body", "hybrid"]),
    default="hybrid",
    show_default=True,
    help="The Jacobian measured.",
)
@output_options
def manipulability(
    robot: str,
    base: str | None,
    tip: str | None,
    q: NDArray[np.float64] | None,
    deg: bool,
    measure: Measure,
    part: PartName,
    length: float | None,
    frame: Frame,
    fmt: str,
    precision: int,
) -> None:
    """A manipulability measure of the Jacobian at q."""
    arm = dk.load(robot, base=base, tip=tip)
    q = joint_values(arm, q, deg)
    value = float(dk.manipulability(arm, q, measure=measure, part=part, length=length, frame=frame))
    record = {"robot": arm.name, "q": q.tolist(), "measure": measure, "part": part, "frame": frame, "value": value}
    emit(
        fmt,
        ["measure", "part", "frame", "value"],
        [[measure, part, frame, value]],
        record,
        f"Manipulability of {arm.name} at q = {_q_text(q, precision)}",
        precision,
    )


@app.command()
@robot_options
@q_options
@click.option("-o", "--output", required=True, callback=picture_path, help="The picture, .png or .svg.")
@click.option(
    "--ellipsoid",
    is_flag=True,
    help="Add the velocity manipulability ellipsoid at the end effector (an ellipse for planar arms).",
)
@click.option("--screws", is_flag=True, help="Add the columns of the space Jacobian drawn as screw axes.")
def plot(
    robot: str,
    base: str | None,
    tip: str | None,
    q: NDArray[np.float64] | None,
    deg: bool,
    output: str,
    ellipsoid: bool,
    screws: bool,
) -> None:
    """Draws the arm at q: links, joint axes and frames; planar arms in their plane."""
    from . import plots

    arm = dk.load(robot, base=base, tip=tip)
    q = joint_values(arm, q, deg)
    ax = plots.plot_arm(arm, q)
    if ellipsoid:
        plots.plot_ellipsoid(arm, q, ax=ax)
    if screws:
        plots.plot_screws(arm, q, ax=ax)
    save_picture(ax, output)


def save_picture(ax: Axes, path: str) -> None:
    """Writes the figure of axes that diffkin.plots drew on a new pyplot figure."""
    cast("Figure", ax.figure).savefig(path)  # a Figure, not a SubFigure (which has no savefig)


class JointList(click.ParamType):
    """Joints counted from 1, written as ``1,2,3`` or ``"1 2 3"``."""

    name = "j1,j2,..."

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> tuple[int, ...]:
        if isinstance(value, tuple):
            return value
        tokens = str(value).replace(",", " ").split()
        try:
            joints = tuple(int(token) for token in tokens)
        except ValueError:
            self.fail(f"{value!r}: expected joint numbers from 1 separated by commas, e.g. 1,2", param, ctx)
        if not joints or min(joints) < 1:
            self.fail(f"{value!r}: expected joint numbers from 1 separated by commas, e.g. 1,2", param, ctx)
        if len(set(joints)) != len(joints):
            self.fail(f"{value!r}: different joints, each once", param, ctx)
        return joints


def sweep_samples(
    arm: dk.Robot,
    samples: str,
    joints: tuple[int, ...],
    limits: tuple[float, float] | None,
    steps: int,
    q_fixed: NDArray[np.float64],
    deg: bool,
    seed: int,
) -> Any:
    """What --samples, --joints, --range, --steps, --q and --seed ask for."""
    kind, _, count = samples.partition(":")
    if kind.lower() != "grid":
        if samples.lower().endswith(".npy"):
            return np.load(samples, mmap_mode="r")
        return samples
    if max(joints) > arm.dof:
        raise click.BadParameter(f"{','.join(map(str, joints))}: joints of 1..{arm.dof}", param_hint="--joints")
    per_joint = int(float(count)) if count else steps
    swept = [j - 1 for j in joints]
    if limits:
        values: dict[int, NDArray[np.float64]] = {}
        for j in swept:
            lo, hi = np.deg2rad(limits) if deg and arm.variable_types[j] != "prismatic" else limits
            values[j] = np.linspace(lo, hi, per_joint)
        return dk.sweeps.Grid(values, q=q_fixed)
    return dk.sweeps.Grid(swept, steps=per_joint, q=q_fixed)


def sweep_picture(result: Any, picture: str, space: str) -> None:
    """The picture of a sweep: the workspace atlas of its voxels, or the heat map of a
    measure over a grid of two joints."""
    from . import plots

    if result.voxels is not None:
        ax = plots.plot_workspace_atlas(result.voxels, result.robot)
    else:
        grid = result.samples if isinstance(result.samples, dk.sweeps.Grid) else None
        measures = [m for m in dk.analysis.MEASURES if m in result]
        if grid is None or len(grid.shape) != 2 or not measures:
            raise click.UsageError(
                "--plot draws the voxels of a sweep (--quantities ...,voxels), or a measure over a "
                "grid of two joints (--joints i,j); this sweep has neither"
            )
        measure = result.measure if result.measure in measures else measures[0]
        Q = np.asarray(result["q"][:]) if "q" in result else grid.rows(0, grid.count)
        ax = plots.plot_manipulability_map(
            result.robot,
            Q,
            np.asarray(result[measure][:]),
            joints=grid._indices,
            space=space,
            label=measure,
            log=measure == "condition",
        )
    save_picture(ax, picture)


@app.command()
@click.argument("robot")
@click.option("--base", metavar="LINK", help="URDF only: the base link.")
@click.option("--tip", metavar="LINK", help="URDF only: the end-effector link.")
@q_options
@click.option(
    "--samples",
    default="grid",
    show_default=True,
    help="grid (over --joints, --steps values each), grid:N, uniform:N or sobol:N (N such as 1e8, within "
    "the joint limits, --seed), or a .npy file of (N, n) configurations.",
)
@click.option(
    "--joints",
    type=JointList(),
    default="1,2",
    show_default=True,
    help="The joints of a grid, counted from 1, e.g. 1,2 or 2,3,5; the others are held at --q.",
)
@click.option(
    "--range",
    "limits",
    nargs=2,
    type=float,
    help="LO HI of every joint of a grid, degrees with --deg (default: each joint's limits; where it has "
    "none, -pi pi, or -1 1 m for a prismatic joint).",
)
@click.option("--steps", type=click.IntRange(1, 100000), default=60, show_default=True, help="Grid values per joint.")
@click.option("--seed", type=click.IntRange(0), default=0, show_default=True, help="Seed of uniform and sobol samples.")
@click.option(
    "--quantities",
    default="q,position,manipulability",
    show_default=True,
    help="Comma-separated: q, pose, position, J_space, J_body, J_hybrid (and J_..._vw), manipulability "
    "(the --measure), yoshikawa, condition, inverse_condition, min_singular_value, isotropy, singular, "
    "rank; the reductions voxels and stats (of --measure, or voxels:condition).",
)
@measure_options
@click.option(
    "--frame",
    type=click.Choice(["space", "body", "hybrid"]),
    default="hybrid",
    show_default=True,
    help="The Jacobian measured.",
)
@click.option("--voxel-size", type=float, help="Edge of the voxels in m (default: about 1/40 of the arm's length).")
@click.option(
    "--chunk",
    type=click.IntRange(1),
    default=dk.sweeps.CHUNK,
    show_default=True,
    help="Configurations a chunk: the unit of work and of writing.",
)
@click.option(
    "-o",
    "--output",
    default="-",
    show_default=True,
    help="A Zarr store (.zarr), Parquet files (.parquet) or CSV (.csv; - for standard output).",
)
@click.option("--overwrite", is_flag=True, help="Replace an existing store of a sweep.")
@click.option("--scheduler", metavar="tcp://HOST:PORT", help="Run on the Dask cluster of this scheduler.")
@click.option("--workers", type=click.IntRange(1), help="Run on a local Dask cluster of this many worker processes.")
@click.option(
    "--threads", type=click.IntRange(1), help="Batch threads in each Dask worker (default: its share of the cores)."
)
@click.option(
    "--plot",
    "picture",
    callback=picture_path,
    help="A picture, .png or .svg: the workspace atlas of the voxels, or a heat map over two joints.",
)
@click.option(
    "--space",
    type=click.Choice(["auto", "joint", "workspace"]),
    default="auto",
    show_default=True,
    help="A heat map over the two joint values or over the end-effector positions; auto: workspace for planar arms.",
)
def sweep(
    robot: str,
    base: str | None,
    tip: str | None,
    q: NDArray[np.float64] | None,
    deg: bool,
    samples: str,
    joints: tuple[int, ...],
    limits: tuple[float, float] | None,
    steps: int,
    seed: int,
    quantities: str,
    measure: Measure,
    part: PartName,
    frame: Frame,
    voxel_size: float | None,
    chunk: int,
    output: str,
    overwrite: bool,
    scheduler: str | None,
    workers: int | None,
    threads: int | None,
    picture: str | None,
    space: str,
) -> None:
    """Quantities at many configurations, in-process or on Dask, into a store (see diffkin.sweep).

    ROBOT is a robot, or a store written by diffkin sweep to draw with --plot. Without
    -o, CSV on standard output (columns q_1 ... q_n, x, y, z and the measure by default).

        diffkin sweep panda --samples sobol:1e8 --quantities position,manipulability,voxels -o panda.zarr --workers 2
        diffkin sweep panda.zarr --plot atlas.png
    """
    from . import _sweep_store

    if _sweep_store.is_store(robot):
        if picture is None:
            raise click.UsageError(f"{robot} is a sweep's store: give --plot FILE to draw it")
        sweep_picture(dk.open_sweep(robot), picture, space)
        return
    if scheduler and workers:
        raise click.UsageError("give --scheduler (a running cluster) or --workers (a local one), not both")
    arm = dk.load(robot, base=base, tip=tip)
    chosen = sweep_samples(arm, samples, joints, limits, steps, joint_values(arm, q, deg), deg, seed)
    with _dask_client(scheduler, workers) as client:
        result = dk.sweep(
            arm,
            chosen,
            quantities,
            store=output,
            client=client,
            measure=measure,
            part=part,
            frame=frame,
            voxel_size=voxel_size,
            seed=seed,
            chunk=chunk,
            overwrite=overwrite,
            threads=threads,
        )
    if picture:
        sweep_picture(result, picture, space)


class _dask_client:
    """A Dask client of the --scheduler cluster, of a local cluster of --workers processes, or None."""

    def __init__(self, scheduler: str | None, workers: int | None) -> None:
        self.scheduler, self.workers = scheduler, workers
        self.client: distributed.Client | None = None
        self.cluster: distributed.LocalCluster | None = None

    def __enter__(self) -> Any:
        if self.scheduler is None and self.workers is None:
            return None
        try:
            import distributed
        except ModuleNotFoundError as error:
            raise missing_extra(error, "sweep", "diffkin sweep --scheduler and --workers") from error
        import logging

        if self.workers:
            self.cluster = distributed.LocalCluster(
                n_workers=self.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.ERROR,
            )
            self.client = distributed.Client(self.cluster)
        else:
            self.client = distributed.Client(self.scheduler, timeout="30s")
        return self.client

    def __exit__(self, *exc: Any) -> None:
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def pose_matrix(values: NDArray[np.float64], deg: bool) -> NDArray[np.float64]:
    """A target pose from --pose: 3 numbers (a position), 6 (x, y, z, roll, pitch, yaw with
    R = Rz(yaw) Ry(pitch) Rx(roll), the URDF rpy), 7 (x, y, z and a unit quaternion w, x, y,
    z), 12 (the top three rows of T) or 16 (T, row by row)."""
    n = len(values)
    T = np.eye(4)
    if n in (12, 16):
        T[: n // 4] = values.reshape(n // 4, 4)
        return T
    if n not in (3, 6, 7):
        raise dk.DiffkinError(
            "wrong_shape",
            f"--pose: expected 3, 6, 7, 12 or 16 numbers (x,y,z; x,y,z,roll,pitch,yaw; "
            f"x,y,z,qw,qx,qy,qz; or T's rows), got {n}",
        )
    T[:3, 3] = values[:3]
    if n == 6:
        roll, pitch, yaw = np.deg2rad(values[3:]) if deg else values[3:]
        T[:3, :3] = (
            dk.so3.exp(np.array([0.0, 0.0, yaw]))
            @ dk.so3.exp(np.array([0.0, pitch, 0.0]))
            @ dk.so3.exp(np.array([roll, 0.0, 0.0]))
        )
    elif n == 7:
        w, x, y, z = values[3:]
        norm = float(np.sqrt(w * w + x * x + y * y + z * z))
        if abs(norm - 1.0) > 1e-9:
            raise dk.DiffkinError(
                "not_rigid", f"--pose: the quaternion (w, x, y, z) must be unit, got |q| = {norm:.17g}"
            )
        T[:3, :3] = [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    return T


@app.command(name="ik")
@robot_options
@click.option(
    "--pose",
    "pose",
    type=JointValues(),
    required=True,
    help="The target: x,y,z (a position); x,y,z,roll,pitch,yaw; x,y,z,qw,qx,qy,qz; or the 12 or 16 "
    "entries of T_w_e row by row. Metres and radians (degrees with --deg).",
)
@click.option("--q0", type=JointValues(), help="The start (default: the middle of the joint limits).")
@click.option("--deg", is_flag=True, help="Angles of --pose and --q0, and the q printed, in degrees.")
@click.option(
    "--rows",
    type=click.Choice(["full", "translational", "rotational"]),
    help="The rows of the pose error to reach (default: translational for a position, else full).",
)
@click.option(
    "--frame",
    type=click.Choice(["body", "space", "hybrid"]),
    help="The frame of the pose error (default: body; hybrid for a position; spec/CONVENTIONS.md §12).",
)
@click.option("--tolerance", type=float, default=1e-6, show_default=True, help="Position tolerance (m).")
@click.option("--rotation-tolerance", type=float, default=1e-6, show_default=True, help="Rotation tolerance (rad).")
@click.option("--max-iterations", type=click.IntRange(1), default=100, show_default=True, help="Steps of each attempt.")
@click.option(
    "--restarts",
    type=click.IntRange(0),
    default=100,
    show_default=True,
    help="Random restarts within the joint limits.",
)
@click.option("--seed", type=click.IntRange(0), default=0, show_default=True, help="Seed of the restarts.")
@output_options
def ik_command(
    robot: str,
    base: str | None,
    tip: str | None,
    pose: NDArray[np.float64],
    q0: NDArray[np.float64] | None,
    deg: bool,
    rows: PartName | None,
    frame: str | None,
    tolerance: float,
    rotation_tolerance: float,
    max_iterations: int,
    restarts: int,
    seed: int,
    fmt: str,
    precision: int,
) -> None:
    """Inverse kinematics: joint values that reach the pose --pose (see diffkin.ik.solve).

    Levenberg-Marquardt on the pose error within the joint limits, with random restarts.
    Exit status 3 when it does not converge; the closest pose found is printed then.
    """
    arm = dk.load(robot, base=base, tip=tip)
    T_target = pose_matrix(pose, deg)
    if rows is None:
        rows = "translational" if len(pose) == 3 else "full"
    start = None if q0 is None else joint_values(arm, q0, deg)
    result = dk.ik.solve(
        arm,
        T_target,
        start,
        rows=rows,
        frame=frame,
        position_tolerance=tolerance,
        rotation_tolerance=rotation_tolerance,
        max_iterations=max_iterations,
        max_restarts=restarts,
        seed=seed,
    )
    angular = np.array([kind != "prismatic" for kind in arm.variable_types])
    shown = np.where(angular, np.rad2deg(result.q), result.q) if deg else result.q
    record = {
        "robot": arm.name,
        "target": T_target.tolist(),
        "rows": rows,
        "converged": result.converged,
        "q": result.q.tolist(),
        "T": result.T.tolist(),
        "position_error": result.position_error,
        "rotation_error": result.rotation_error,
        "iterations": result.iterations,
        "restart": result.restart,
    }
    emit(
        fmt,
        ["joint", "q"],
        [[name, float(x)] for name, x in zip(arm.variable_names, shown)],
        record,
        f"IK of {arm.name}: {result}",
        precision,
    )
    if not result.converged:
        click.get_current_context().exit(FAILED)


def _symbolic() -> Any:
    """diffkin.symbolic, or a usage error naming the extra that brings it."""
    try:
        import diffkin.symbolic
        import diffkin.symbolic.codegen  # noqa: F401
    except ImportError as error:
        raise click.ClickException(
            f"this command needs the extra diffkin[symbolic] (pip install 'diffkin[symbolic]'): {error}"
        ) from None
    return diffkin.symbolic


def parameters_kept(ctx: click.Context, param: click.Parameter, value: Sequence[str]) -> dict[str, str]:
    """--keep NAME=PATH, repeated, as a dict from names to field paths."""
    kept: dict[str, str] = {}
    for item in value:
        name, sep, path = item.partition("=")
        if not sep or not name or not path:
            raise click.BadParameter(f"{item!r}: expected NAME=PATH, e.g. l1=dh.joints[0].a", ctx, param)
        kept[name] = path
    return kept


def keep_option(command: Callable[..., Any]) -> Callable[..., Any]:
    """--keep NAME=PATH."""
    return click.option(
        "--keep",
        multiple=True,
        metavar="NAME=PATH",
        callback=parameters_kept,
        help="Keep the model's number at PATH as the symbol NAME, e.g. l1=dh.joints[0].a or "
        "d1=urdf.joints[shoulder_pan_joint].origin.xyz[2] (repeatable).",
    )(command)


FRAME_HELP = "space: [V_s] = Tdot T^-1; body: Ad(T^-1) Js; hybrid: the DH z x (o_n - o_j) form."


@app.command()
@robot_options
@q_options
@click.option(
    "--port",
    type=click.IntRange(0, 65535),
    default=0,
    show_default=True,
    help="The port on 127.0.0.1; 0 for a free one.",
)
@click.option("--no-browser", is_flag=True, help="Do not open the page; only print its address.")
def view(
    robot: str, base: str | None, tip: str | None, q: NDArray[np.float64] | None, deg: bool, port: int, no_browser: bool
) -> None:
    """Serves the interactive viewer on 127.0.0.1 and opens it in the browser; Ctrl-C stops.

    The page shows the arm in 3-D with a slider per joint, the space, body and hybrid
    Jacobians, the screw axes, the manipulability ellipsoids and a warning near
    singularities, every number from diffkin through a JSON API (docs/viewer.md).
    """
    from . import viewer

    arm = dk.load(robot, base=base, tip=tip)
    key = robot if robot in dk.models() else pathlib.Path(robot).stem
    viewer.view(
        arm,
        None if q is None else joint_values(arm, q, deg),
        port=port,
        open_browser=not no_browser,
        block=True,
        key=key,
    )
    click.echo("diffkin view: stopped", err=True)


@app.command()
@robot_options
@click.option(
    "--lang",
    type=click.Choice(["c", "cpp", "java", "octave", "wolfram"]),
    required=True,
    help="C99, C++17 with Eigen, Java, MATLAB/Octave or the Wolfram Language.",
)
@click.option(
    "--frame", type=click.Choice(["space", "body", "hybrid"]), default="hybrid", show_default=True, help=FRAME_HELP
)
@click.option(
    "--order", type=click.Choice(["wv", "vw"]), default="wv", show_default=True, help="Rows (omega, v) or (v, omega)."
)
@click.option("--name", help="The functions' (Java: the class's) name; default: FILE's stem, else the robot's.")
@keep_option
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, writable=True, allow_dash=True),
    default="-",
    help="The file to write (default: standard output).",
)
def codegen(
    robot: str,
    base: str | None,
    tip: str | None,
    lang: str,
    frame: str,
    order: str,
    name: str | None,
    keep: dict[str, str],
    output: str,
) -> None:
    """Generated code for the pose T(q) and one Jacobian, with shared subexpressions.

    C writes ROBOT_fk and ROBOT_jacobian_FRAME; C++ a header with fk and jacobian_FRAME in
    a namespace (fixed-size Eigen, allocation-free); Java a class with fk and
    jacobianFrame; Octave one function [J, T] = NAME(q) for MATLAB and Simulink; the
    Wolfram Language NameFK[q] and NameJacobianFrame[q]. See docs/symbolic.md.
    """
    symbolic = _symbolic()
    arm = symbolic.load(robot, base=base, tip=tip, keep=keep)
    if name is None:
        stem = pathlib.Path(output).stem if output != "-" else pathlib.Path(robot).stem
        name = "".join(p[:1].upper() + p[1:] for p in stem.replace("-", "_").split("_")) if lang == "java" else stem
    text = symbolic.codegen.generate(arm, lang, frame, order, name)
    with click.open_file(output, "w") as out:
        out.write(text)


@app.command()
@robot_options
@click.option(
    "--frame",
    type=click.Choice(["space", "body", "hybrid", "all"]),
    default="all",
    show_default=True,
    help="The Jacobian shown with T; all: the three of them.",
)
@click.option(
    "--order", type=click.Choice(["wv", "vw"]), default="wv", show_default=True, help="Rows (omega, v) or (v, omega)."
)
@click.option("--latex", is_flag=True, help="LaTeX equations (bmatrix) instead of plain expressions.")
@click.option(
    "--simplify", is_flag=True, help="Gather sines and cosines of sums (SymPy's trigsimp; slow for 6 joints)."
)
@keep_option
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, writable=True, allow_dash=True),
    default="-",
    help="The file to write (default: standard output).",
)
def derive(
    robot: str,
    base: str | None,
    tip: str | None,
    frame: str,
    order: str,
    latex: bool,
    simplify: bool,
    keep: dict[str, str],
    output: str,
) -> None:
    """The exact pose T(q) and Jacobians, as expressions or LaTeX (docs/symbolic.md)."""
    symbolic = _symbolic()
    arm = symbolic.load(robot, base=base, tip=tip, keep=keep)
    frames: list[str | None] = [None] + (["space", "body", "hybrid"] if frame == "all" else [frame])
    parts = []
    for which in frames:
        if latex:
            parts.append(arm.latex(which, order, simplify))
            continue
        matrix = arm.fk(simplify) if which is None else arm.jacobian(which, order, simplify)
        label = "T" if which is None else f"J_{which}"
        rows = TWIST_ROWS[order] if which is not None else ("x", "y", "z", "")
        lines = [f"{label}[{r + 1},{c + 1}] = {matrix[r, c]}" for r in range(matrix.rows) for c in range(matrix.cols)]
        parts.append(
            f"# {label}(q) of {arm.name}, q = ({', '.join(map(str, arm.q))})"
            + (f", rows {', '.join(rows)}" if which is not None else "")
            + "\n"
            + "\n".join(lines)
        )
    with click.open_file(output, "w") as out:
        out.write("\n\n".join(parts) + "\n")


def _error_line(error: Exception) -> str:
    """The one line printed for a diffkin or operating-system error."""
    if isinstance(error, dk.DiffkinError):
        return f"diffkin: error [{error.code}]: {error}"
    where = f"{error.filename}: " if isinstance(error, OSError) and error.filename else ""
    return f"diffkin: error [io_error]: {where}{getattr(error, 'strerror', None) or error}"


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line ``argv`` (default: sys.argv[1:]) and returns its exit status."""
    try:
        status = app.main(args=argv, prog_name="diffkin", standalone_mode=False)
    except click.ClickException as error:
        error.show()
        return error.exit_code
    except click.Abort:
        click.echo("diffkin: aborted", err=True)
        return 1
    except (dk.DiffkinError, OSError) as error:
        click.echo(_error_line(error), err=True)
        return 1
    except ImportError as error:  # an extra that is not installed, e.g. matplotlib for plot
        if not any(error.name in packages for packages in EXTRAS.values()):
            raise
        click.echo(f"diffkin: error: {error}", err=True)
        return 1
    return status if isinstance(status, int) else 0
