"""Sweeps of many configurations: samples, per-configuration quantities and reductions,
in-process on the batch kernel or on a Dask cluster, written to a Zarr store or Parquet.

    >>> result = dk.sweep(robot, dk.sweeps.Sobol(10**6), ["position", "manipulability", "voxels"],
    ...                   store="atlas.zarr")
    >>> result.voxels.best                  # the best manipulability in each reached voxel

The samples are split into chunks of ``chunk`` configurations (65536 by default). Each chunk
is evaluated on its own, from the samples' definition alone (a random chunk is drawn from
its seed and its first index, wherever it runs), written to the store, and reduced to a
small partial result; the partials are combined as a tree of fixed shape (``split_every``
children a node). A sweep on Dask runs the same function on each chunk and combines the
same tree, so its store equals the in-process one bit for bit (docs/sweeps.md).

``import diffkin`` needs none of this module's optional packages: Sobol samples need scipy,
stores need zarr (or pyarrow for Parquet), the progress bar rich and a cluster
dask.distributed, all brought by the extra ``diffkin[sweep]``.
"""

from __future__ import annotations

import math
import os
import pathlib
import pickle
import shutil
import time
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._arrays import core_array
from ._core import Robot
from ._errors import DiffkinError
from ._extras import missing_extra
from .analysis import MEASURES, SINGULAR_TOLERANCE, _joint_array, _length, _positive, _rows_mask, sampling_limits

if TYPE_CHECKING:
    from .analysis import Frame, Order, Part

__all__ = [
    "CHUNK",
    "Grid",
    "QUANTITIES",
    "SPLIT_EVERY",
    "Samples",
    "Sobol",
    "Stats",
    "SweepResult",
    "Uniform",
    "UserArray",
    "VoxelMap",
    "open_sweep",
    "sweep",
]

CHUNK = 65536
"""Configurations a chunk by default: 2^16, so that Sobol chunks start on a power of two."""
SPLIT_EVERY = 8
"""Children of each node of the reduction tree by default."""
FORMAT = "diffkin-sweep/1"
"""The format tag of a sweep's store (its attribute ``diffkin.format``)."""

MEASURE_BETTER = {
    "yoshikawa": "max",
    "condition": "min",
    "inverse_condition": "max",
    "min_singular_value": "max",
    "isotropy": "max",
}
"""Which end of each manipulability measure is better: the condition number is best at 1."""

FRAMES: tuple[Frame, ...] = ("space", "body", "hybrid")
JACOBIANS = tuple(f"J_{frame}{suffix}" for frame in FRAMES for suffix in ("", "_vw"))
"""The Jacobian quantities: ``J_space``, ``J_body``, ``J_hybrid`` (rows (omega, v)) and the
same with ``_vw`` (rows (v, omega)); spec/CONVENTIONS.md §4."""
PER_CONFIGURATION = ("q", "pose", "position", *JACOBIANS, *MEASURES, "manipulability", "singular", "rank")
"""Quantities with one value a configuration: q itself, the pose T_w_e (4, 4), the
end-effector position (3,), the Jacobians (6, n), the measures of :func:`diffkin.manipulability`
(``manipulability`` is the sweep's ``measure``), whether the task Jacobian is singular, its rank."""
REDUCTIONS = ("voxels", "stats")
"""Quantities that reduce the whole sweep: ``voxels`` (the reached voxels, how often each is
reached and the best measure in each) and ``stats`` (count, min, max and mean of a measure),
each of the sweep's ``measure`` or, as ``voxels:condition``, of a named one."""
QUANTITIES = PER_CONFIGURATION + REDUCTIONS


# ----------------------------------------------------------------------------------------
# Samples


class Samples:
    """Configurations to sweep, defined so that any chunk can be made on its own.

    Subclasses: :class:`Grid`, :class:`Uniform`, :class:`Sobol` and :class:`UserArray`.
    ``count`` is the number of configurations; :meth:`rows` makes rows ``start .. stop - 1``
    as a (stop - start, dof) array of float64, the same on any machine.
    """

    count: int

    def bind(self, robot: Robot) -> Samples:
        """These samples for ``robot``: its limits and dof filled in, checked. Raises DiffkinError."""
        raise NotImplementedError

    def rows(self, start: int, stop: int) -> NDArray[np.float64]:
        """Configurations ``start`` to ``stop - 1``, (stop - start, dof)."""
        raise NotImplementedError

    def at(self, indices: ArrayLike) -> NDArray[np.float64]:
        """The configurations of the given sample indices, (len(indices), dof): made again
        from the samples' definition, a block of 1024 rows around each."""
        indices = np.asarray(indices, dtype=np.int64).reshape(-1)
        out = np.empty((len(indices), self.dof))
        block = 1024
        for first in np.unique(indices // block):
            start = int(first) * block
            rows = self.rows(start, min(self.count, start + block))
            chosen = indices // block == first
            out[chosen] = rows[indices[chosen] - start]
        return out

    @property
    def dof(self) -> int:
        raise NotImplementedError

    def spec(self) -> dict[str, Any]:
        """The definition as JSON (a store's ``diffkin.samples``): ``samples_of_spec`` makes it again."""
        raise NotImplementedError


def _count(value: Any, name: str) -> int:
    """A number of samples: a whole number >= 1, also written as a float such as 1e8."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise DiffkinError("out_of_range", f"{name}: expected a whole number of samples, got {value!r}") from None
    if not math.isfinite(number) or number != math.floor(number) or number < 1:
        raise DiffkinError("out_of_range", f"{name}: expected a whole number of samples >= 1, got {value!r}")
    return int(number)


def _seed(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise DiffkinError("out_of_range", f"seed: expected a whole number >= 0, got {value!r}")
    return int(value)


def _box(robot: Robot, limits: ArrayLike | None, name: str) -> NDArray[np.float64]:
    """(dof, 2) sampling box: ``limits`` where given, else :func:`diffkin.analysis.sampling_limits`."""
    if limits is None:
        return sampling_limits(robot)
    box = np.array(limits, dtype=float)
    if box.shape != (robot.dof, 2):
        raise DiffkinError("wrong_shape", f"{name}.limits: expected shape ({robot.dof}, 2), got {box.shape}")
    if not np.all(np.isfinite(box)):
        raise DiffkinError("non_finite", f"{name}.limits: expected finite limits, got {box.tolist()}")
    bad = np.flatnonzero(box[:, 0] > box[:, 1])
    if bad.size:
        j = int(bad[0])
        raise DiffkinError("bad_limits", f"{name}.limits[{j}]: lower {box[j, 0]} > upper {box[j, 1]}")
    return box


@dataclass(frozen=True)
class Grid(Samples):
    """A grid over some joints, the others held at ``q``.

    ``joints``: joint indices (from 0) or names, each swept over ``steps`` values from its
    lower to its upper sampling limit (:func:`diffkin.analysis.sampling_limits`); or a
    mapping from joints to a number of steps or to the values themselves. Row ``r`` is the
    row-major (C order) index of the grid: the last joint varies fastest, as in
    :func:`diffkin.plots.joint_grid`.

        >>> dk.sweeps.Grid({1: 100, 3: np.linspace(-1, 1, 21)}, q=q0)
    """

    # Mapping is invariant in its keys: a dict[int, ...] is no Mapping[int | str, ...], so each is named
    joints: Sequence[int | str] | Mapping[int, Any] | Mapping[str, Any] | Mapping[int | str, Any]
    steps: int = 60
    q: Any = None
    _indices: tuple[int, ...] = field(default=(), repr=False)
    _values: tuple[NDArray[np.float64], ...] = field(default=(), repr=False)
    _q: Any = field(default=None, repr=False)

    def bind(self, robot: Robot) -> Grid:
        names = robot.variable_names
        items = (
            list(self.joints.items()) if isinstance(self.joints, Mapping) else [(j, self.steps) for j in self.joints]
        )
        if not items:
            raise DiffkinError("out_of_range", "Grid.joints: expected at least one joint")
        box = sampling_limits(robot)
        indices, values = [], []
        for joint, spec in items:
            if isinstance(joint, str):
                if joint not in names:
                    raise DiffkinError(
                        "not_in_chain",
                        f"Grid.joints: {robot.name} has no joint {joint!r}; its joints: {', '.join(names)}",
                    )
                j = names.index(joint)
            elif isinstance(joint, (int, np.integer)) and not isinstance(joint, bool) and 0 <= joint < robot.dof:
                j = int(joint)
            else:
                raise DiffkinError(
                    "out_of_range", f"Grid.joints: expected joint indices 0..{robot.dof - 1} or names, got {joint!r}"
                )
            if j in indices:
                raise DiffkinError("duplicate_name", f"Grid.joints: joint {j} ({names[j]}) is given twice")
            if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
                if spec < 1:
                    raise DiffkinError("out_of_range", f"Grid: joint {j} ({names[j]}): expected steps >= 1, got {spec}")
                grid = np.linspace(box[j, 0], box[j, 1], int(spec))
            else:
                grid = _joint_array(spec, int(np.size(spec)), f"Grid: joint {j} ({names[j]}) values", batch=False)
                if grid.size < 1:
                    raise DiffkinError("out_of_range", f"Grid: joint {j} ({names[j]}): expected at least one value")
            indices.append(j)
            values.append(np.array(grid, dtype=float))
        q = np.zeros(robot.dof) if self.q is None else _joint_array(self.q, robot.dof, "Grid.q", batch=False).copy()
        return replace(self, _indices=tuple(indices), _values=tuple(values), _q=q)

    @property
    def count(self) -> int:  # type: ignore[override]
        return int(np.prod([len(v) for v in self._values])) if self._values else 0

    @property
    def dof(self) -> int:
        return len(self._q)

    @property
    def shape(self) -> tuple[int, ...]:
        """The number of values of each swept joint."""
        return tuple(len(v) for v in self._values)

    def rows(self, start: int, stop: int) -> NDArray[np.float64]:
        Q = np.tile(self._q, (stop - start, 1))
        digits = np.unravel_index(np.arange(start, stop, dtype=np.int64), self.shape)
        for j, grid, digit in zip(self._indices, self._values, digits):
            Q[:, j] = grid[digit]
        return Q

    def spec(self) -> dict[str, Any]:
        return {
            "kind": "grid",
            "joints": list(self._indices),
            "values": [v.tolist() for v in self._values],
            "q": self._q.tolist(),
        }


def _philox_uniform(key: NDArray[np.uint64], first: int, words: int) -> NDArray[np.float64]:
    """``words`` uniform doubles in [0, 1) from word ``first`` on of the Philox-4x64 stream
    of ``key``: the counter jumps to the word's block (4 words a block), so that a chunk is
    drawn without the ones before it. (x >> 11) 2^-53 is numpy's own Generator.random."""
    generator = np.random.Philox(key=key)
    generator.advance(first // 4)
    skip = first % 4
    raw = generator.random_raw(words + skip)[skip:]
    return (raw >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)


@dataclass(frozen=True)
class Uniform(Samples):
    """``count`` configurations drawn uniformly within the limits (``limits`` (dof, 2), or
    :func:`diffkin.analysis.sampling_limits`).

    Joint j of sample i is ``lo + u (hi - lo)`` with u the word ``i dof + j`` of the
    Philox-4x64 stream keyed by ``SeedSequence(seed)``: each sample is the same whatever the
    chunk size and wherever its chunk runs.
    """

    count: int
    seed: int = 0
    limits: Any = None
    _box: Any = field(default=None, repr=False)

    def bind(self, robot: Robot) -> Uniform:
        return replace(
            self,
            count=_count(self.count, "Uniform.count"),
            seed=_seed(self.seed),
            _box=_box(robot, self.limits, "Uniform"),
        )

    @property
    def dof(self) -> int:
        return len(self._box)

    def rows(self, start: int, stop: int) -> NDArray[np.float64]:
        # numpy's stub types generate_state as uint32 | uint64 whatever dtype it is asked for
        key = cast("NDArray[np.uint64]", np.random.SeedSequence(self.seed).generate_state(2, np.uint64))
        u = _philox_uniform(key, start * self.dof, (stop - start) * self.dof).reshape(stop - start, self.dof)
        lo, hi = self._box[:, 0], self._box[:, 1]
        return lo + u * (hi - lo)

    def spec(self) -> dict[str, Any]:
        return {"kind": "uniform", "count": self.count, "seed": self.seed, "limits": self._box.tolist()}


SOBOL_BLOCK = 2**32
"""Points of one scrambled Sobol' sequence (scipy's 32-bit generator, which fast-forwards);
more samples take the next block from a scramble of its own."""


@dataclass(frozen=True)
class Sobol(Samples):
    """``count`` points of a scrambled Sobol' sequence (scipy.stats.qmc.Sobol, LMS and
    digital shift, 32 bits) within the limits, as :class:`Uniform` takes them.

    Sample i is point ``i mod 2^32`` of the sequence scrambled by
    ``default_rng([seed, i // 2^32])``, reached by fast-forwarding: each chunk is made on its
    own. Chunks of a power of two (the default 65536) starting at multiples of it are whole
    (t, m, s)-nets, which keeps the sequence's balance. Needs scipy (``diffkin[sweep]``).
    """

    count: int
    seed: int = 0
    limits: Any = None
    _box: Any = field(default=None, repr=False)

    def bind(self, robot: Robot) -> Sobol:
        _scipy_qmc()
        return replace(
            self, count=_count(self.count, "Sobol.count"), seed=_seed(self.seed), _box=_box(robot, self.limits, "Sobol")
        )

    @property
    def dof(self) -> int:
        return len(self._box)

    def rows(self, start: int, stop: int) -> NDArray[np.float64]:
        qmc = _scipy_qmc()
        parts = []
        position = start
        while position < stop:
            block = position // SOBOL_BLOCK
            end = min(stop, (block + 1) * SOBOL_BLOCK)
            sampler = qmc.Sobol(self.dof, scramble=True, bits=32, rng=np.random.default_rng([self.seed, block]))
            if position > block * SOBOL_BLOCK:  # scipy refuses to fast-forward by 0
                sampler.fast_forward(position - block * SOBOL_BLOCK)
            with warnings.catch_warnings():  # the balance warning for a chunk that is not a power of two
                warnings.simplefilter("ignore", UserWarning)
                parts.append(sampler.random(end - position))
            position = end
        u = np.concatenate(parts) if len(parts) > 1 else parts[0]
        lo, hi = self._box[:, 0], self._box[:, 1]
        return lo + u * (hi - lo)

    def spec(self) -> dict[str, Any]:
        return {"kind": "sobol", "count": self.count, "seed": self.seed, "limits": self._box.tolist()}


def _scipy_qmc() -> Any:
    try:
        from scipy.stats import qmc
    except ModuleNotFoundError as error:
        raise missing_extra(error, "sweep", "Sobol samples") from error
    return qmc


@dataclass(frozen=True)
class UserArray(Samples):
    """The rows of a user's (N, dof) array: numpy (a memory map too) or a zarr array, which
    workers read a chunk at a time from its store."""

    array: Any

    def bind(self, robot: Robot) -> UserArray:
        shape = getattr(self.array, "shape", None)
        if shape is None:
            array = _joint_array(self.array, robot.dof, "samples")
            if array.ndim != 2:
                raise DiffkinError("q_shape", f"samples: expected shape (N, {robot.dof}), got {array.shape}")
            return UserArray(array)
        if len(shape) != 2 or shape[1] != robot.dof or shape[0] < 1:
            raise DiffkinError("q_shape", f"samples: expected shape (N, {robot.dof}) with N >= 1, got {tuple(shape)}")
        if isinstance(self.array, np.ndarray):
            bad = np.flatnonzero(~np.isfinite(np.asarray(self.array, dtype=float)).all(axis=1))
            if bad.size:
                raise DiffkinError(
                    "non_finite",
                    f"samples[{int(bad[0])}]: expected finite joint values, "
                    f"got {np.asarray(self.array[bad[0]]).tolist()}",
                )
        return self

    @property
    def count(self) -> int:  # type: ignore[override]
        return int(self.array.shape[0])

    @property
    def dof(self) -> int:
        return int(self.array.shape[1])

    def rows(self, start: int, stop: int) -> NDArray[np.float64]:
        Q = np.ascontiguousarray(self.array[start:stop], dtype=np.float64)
        bad = np.flatnonzero(~np.isfinite(Q).all(axis=1))
        if bad.size:
            raise DiffkinError(
                "non_finite", f"samples[{start + int(bad[0])}]: expected finite joint values, got {Q[bad[0]].tolist()}"
            )
        return Q

    def at(self, indices: ArrayLike) -> NDArray[np.float64]:
        indices = np.asarray(indices, dtype=np.int64).reshape(-1)
        return (
            np.stack([self.rows(int(i), int(i) + 1)[0] for i in indices]) if len(indices) else np.empty((0, self.dof))
        )

    def spec(self) -> dict[str, Any]:
        return {"kind": "array", "count": self.count}


def samples_of(value: Any, robot: Robot, seed: int = 0, steps: int = 60) -> Samples:
    """Samples from what :func:`sweep` takes: a :class:`Samples`, an (N, dof) array, or a
    string ``"grid"`` (every joint, ``steps`` each), ``"grid:N"``, ``"uniform:N"`` or
    ``"sobol:N"`` (N also as 1e8), bound to ``robot``. Raises DiffkinError (unknown_samples)."""
    if isinstance(value, Samples):
        return value.bind(robot)
    if isinstance(value, str):
        kind, _, count = value.partition(":")
        kind = kind.strip().lower()
        if kind == "grid":
            per_joint = _count(count, f"samples {value!r}") if count else steps
            return Grid(list(range(robot.dof)), steps=per_joint).bind(robot)
        if kind in ("uniform", "sobol") and count:
            sampler = Uniform if kind == "uniform" else Sobol
            return sampler(_count(count, f"samples {value!r}"), seed=seed).bind(robot)
        raise DiffkinError(
            "unknown_samples",
            f'samples: expected "grid", "grid:N", "uniform:N", "sobol:N" '
            f"(N such as 1e6) or an (N, {robot.dof}) array, got {value!r}",
        )
    if isinstance(value, (np.ndarray, list, tuple)) or hasattr(value, "shape"):
        return UserArray(value).bind(robot)
    raise DiffkinError(
        "unknown_samples",
        f'samples: expected a diffkin.sweeps.Samples, a string such as "sobol:1e6" '
        f"or an (N, {robot.dof}) array, got {type(value).__name__}",
    )


def samples_of_spec(spec: Mapping[str, Any], robot: Robot) -> Samples | None:
    """The samples a store's ``diffkin.samples`` describes (None for a user's array)."""
    kind = spec["kind"]
    if kind == "grid":
        return Grid(dict(zip(spec["joints"], [np.array(v) for v in spec["values"]])), q=spec["q"]).bind(robot)
    if kind in ("uniform", "sobol"):
        sampler = Uniform if kind == "uniform" else Sobol
        return sampler(spec["count"], seed=spec["seed"], limits=spec["limits"]).bind(robot)
    return None


# ----------------------------------------------------------------------------------------
# Quantities


def _quantity_names(quantities: str | Iterable[str], measure: str) -> tuple[str, ...]:
    """The quantities asked for, checked and in the store's names: ``manipulability`` becomes
    the sweep's measure, ``voxels`` and ``stats`` become ``voxels:MEASURE`` and ``stats:MEASURE``."""
    if isinstance(quantities, str):
        quantities = [q for q in quantities.replace(" ", ",").split(",") if q]
    names: list[str] = []
    for quantity in quantities:
        if not isinstance(quantity, str):
            raise DiffkinError("unknown_quantity", f"quantities: expected names, got {quantity!r}")
        base, _, of = quantity.partition(":")
        if base in REDUCTIONS:
            of = measure if of in ("", "manipulability") else of
            if of not in MEASURES:
                raise DiffkinError(
                    "unknown_quantity",
                    f"quantities: {quantity!r}: {base} of a measure, expected one of "
                    f"{', '.join(MEASURES)} or manipulability, got {of!r}",
                )
            name = f"{base}:{of}"
        elif quantity in PER_CONFIGURATION:
            name = measure if quantity == "manipulability" else quantity
        else:
            raise DiffkinError(
                "unknown_quantity",
                f"quantities: unknown quantity {quantity!r}; expected any of "
                f"{', '.join(QUANTITIES)} (voxels and stats also as voxels:MEASURE)",
            )
        if name not in names:
            names.append(name)
    if not names:
        raise DiffkinError("unknown_quantity", "quantities: expected at least one quantity")
    return tuple(names)


def _jacobian_of(name: str) -> tuple[Frame, Order]:
    """(frame, order) of a Jacobian quantity such as ``J_hybrid_vw``, a name of JACOBIANS."""
    frame, _, order = name[2:].partition("_")
    return cast("Frame", frame), "vw" if order else "wv"  # JACOBIANS' names are made from FRAMES


def quantity_layout(name: str, dof: int) -> tuple[tuple[int, ...], str]:
    """The shape of one configuration's value of a per-configuration quantity, and its dtype."""
    if name == "q":
        return (dof,), "float64"
    if name == "pose":
        return (4, 4), "float64"
    if name == "position":
        return (3,), "float64"
    if name in JACOBIANS:
        return (6, dof), "float64"
    if name == "singular":
        return (), "bool"
    if name == "rank":
        return (), "uint8"
    return (), "float64"


def measures_of_singular_values(s: NDArray[np.float64], measure: str) -> NDArray[np.float64]:
    """A manipulability measure of each row of singular values s (N, p), descending: the
    formulas of :func:`diffkin.manipulability` (docs/analysis.md)."""
    largest, smallest = s[:, 0], s[:, -1]
    with np.errstate(divide="ignore", invalid="ignore"):
        if measure == "yoshikawa":
            return np.prod(s, axis=1)
        if measure == "condition":
            return np.where(smallest == 0.0, np.inf, largest / smallest)
        if measure == "inverse_condition":
            return np.where(largest == 0.0, 0.0, smallest / largest)
        if measure == "min_singular_value":
            return smallest.copy()
        p = s.shape[1]
        ratio = np.exp(2.0 * np.sum(np.log(s), axis=1) / p) / (np.sum(s * s, axis=1) / p)
        return np.where(smallest == 0.0, 0.0, np.minimum(1.0, ratio))


# ----------------------------------------------------------------------------------------
# Reductions: partial results of chunks, combined in a tree of fixed shape


VOXEL_BITS = 21
"""Bits of each voxel coordinate in a voxel's packed id: +-2^20 voxels on each axis."""
_VOXEL_OFFSET = 1 << (VOXEL_BITS - 1)


@dataclass
class VoxelPartial:
    """The voxels a set of configurations reaches: packed ids (sorted, unique), how many
    configurations reach each, the best measure in each and the index of the first sample
    that has it."""

    ids: NDArray[np.int64]
    count: NDArray[np.int64]
    best: NDArray[np.float64]
    best_index: NDArray[np.int64]


def _reduce_voxels(
    ids: NDArray[np.int64], count: NDArray[np.int64], value: NDArray[np.float64], index: NDArray[np.int64], better: str
) -> VoxelPartial:
    """Groups entries by voxel: counts summed, the best value kept (max or min, exact in any
    order) and, among entries with it, the smallest sample index: the same whatever order
    the entries come in."""
    order = np.argsort(ids)  # any order: every result below is the same whatever the order in a group
    ids, count, value, index = ids[order], count[order], value[order], index[order]
    starts = np.flatnonzero(np.concatenate([[True], ids[1:] != ids[:-1]])) if len(ids) else np.zeros(0, np.int64)
    extreme = np.maximum if better == "max" else np.minimum
    best = extreme.reduceat(value, starts) if len(ids) else value
    group = np.cumsum(np.concatenate([[False], ids[1:] != ids[:-1]])) if len(ids) else index
    candidate = np.where(value == best[group], index, np.iinfo(np.int64).max)
    return VoxelPartial(
        ids[starts],
        np.add.reduceat(count, starts) if len(ids) else count,
        best,
        np.minimum.reduceat(candidate, starts) if len(ids) else index,
    )


def voxel_ids(positions: NDArray[np.float64], size: float) -> NDArray[np.int64]:
    """Packed ids of the voxels (cubes of edge ``size`` aligned with the world origin) that
    hold each position (N, 3)."""
    cells = np.floor(positions / size)
    if cells.size and np.abs(cells).max() >= _VOXEL_OFFSET:
        raise DiffkinError(
            "out_of_range",
            f"voxel_size: {size} m makes more than 2^{VOXEL_BITS} voxels an axis "
            f"(a position {np.abs(positions).max():.3g} m from the origin)",
        )
    c = cells.astype(np.int64) + _VOXEL_OFFSET
    return (c[:, 0] << (2 * VOXEL_BITS)) | (c[:, 1] << VOXEL_BITS) | c[:, 2]


def voxel_cells(ids: NDArray[np.int64]) -> NDArray[np.int64]:
    """The (N, 3) integer voxel coordinates of packed ids."""
    mask = (1 << VOXEL_BITS) - 1
    return np.stack([(ids >> (2 * VOXEL_BITS)) & mask, (ids >> VOXEL_BITS) & mask, ids & mask], axis=1) - _VOXEL_OFFSET


@dataclass
class StatsPartial:
    """Count, sum, min and max (with the first sample index of each) of a measure's finite
    values, and how many were not finite (a condition number at a singularity)."""

    count: int
    nonfinite: int
    total: float
    min: float
    max: float
    index_min: int
    index_max: int


def _stats_of(values: NDArray[np.float64], start: int) -> StatsPartial:
    finite = np.isfinite(values)
    kept = values[finite]
    if not kept.size:
        return StatsPartial(0, int(values.size), 0.0, math.inf, -math.inf, -1, -1)
    where = np.flatnonzero(finite)
    i_min, i_max = int(np.argmin(kept)), int(np.argmax(kept))
    return StatsPartial(
        int(kept.size),
        int(values.size - kept.size),
        float(np.sum(kept)),
        float(kept[i_min]),
        float(kept[i_max]),
        start + int(where[i_min]),
        start + int(where[i_max]),
    )


def _combine_stats(parts: Sequence[StatsPartial]) -> StatsPartial:
    """Combines in the order given: the sum is added up child by child, so that the same tree
    gives the same bits; min and max keep the first sample index on ties."""
    out = replace(parts[0])
    for p in parts[1:]:
        out.count += p.count
        out.nonfinite += p.nonfinite
        out.total += p.total
        if p.min < out.min or (p.min == out.min and 0 <= p.index_min < out.index_min):
            out.min, out.index_min = p.min, p.index_min
        if p.max > out.max or (p.max == out.max and 0 <= p.index_max < out.index_max):
            out.max, out.index_max = p.max, p.index_max
    return out


def combine_partials(*parts: dict[str, Any]) -> dict[str, Any]:
    """The partial result of consecutive chunks (or tree nodes), from theirs, in order."""
    if len(parts) == 1:
        return parts[0]
    out: dict[str, Any] = {}
    for name in parts[0]:
        children = [p[name] for p in parts]
        if name.startswith("voxels:"):
            better = MEASURE_BETTER[name.partition(":")[2]]
            out[name] = _reduce_voxels(
                np.concatenate([c.ids for c in children]),
                np.concatenate([c.count for c in children]),
                np.concatenate([c.best for c in children]),
                np.concatenate([c.best_index for c in children]),
                better,
            )
        else:
            out[name] = _combine_stats(children)
    return out


class TreeReducer:
    """Combines ``leaves`` partial results, given in index order, as a tree: level 0 holds the
    leaves, and each group of ``split_every`` consecutive nodes of a level (the last group
    may be smaller) becomes one node of the next, until one is left. ``combine(*children)``
    makes a node; a group of one child is that child. Holds at most ``split_every`` nodes a
    level, so memory stays bounded; the Dask driver runs the same tree on futures."""

    def __init__(self, leaves: int, split_every: int, combine: Callable[..., Any]) -> None:
        self.split_every, self.combine = split_every, combine
        self.sizes = [leaves]
        while self.sizes[-1] > 1:
            self.sizes.append(-(-self.sizes[-1] // split_every))
        self.pending: list[list[Any]] = [[] for _ in self.sizes]
        self.seen = [0] * len(self.sizes)
        self.root: Any = None

    def add(self, node: Any, level: int = 0) -> None:
        """The next node of ``level``, in order."""
        if self.sizes[level] == 1:
            self.root = node
            return
        self.pending[level].append(node)
        self.seen[level] += 1
        if len(self.pending[level]) == self.split_every or self.seen[level] == self.sizes[level]:
            group, self.pending[level] = self.pending[level], []
            self.add(group[0] if len(group) == 1 else self.combine(*group), level + 1)


# ----------------------------------------------------------------------------------------
# The plan: what every chunk needs, pickled once to each worker


@dataclass(frozen=True)
class Plan:
    """A sweep as its chunks see it. Picklable (the robot through its description)."""

    robot: Robot
    samples: Samples
    quantities: tuple[str, ...]
    measure: str
    mask: int
    length: float
    frame: Frame
    singular_tolerance: float
    chunk: int
    voxel_size: float
    store: Any  # a diffkin._sweep_store writer, or None for the memory of this process

    @property
    def chunks(self) -> int:
        return -(-self.samples.count // self.chunk)

    @property
    def per_configuration(self) -> tuple[str, ...]:
        return tuple(q for q in self.quantities if q in PER_CONFIGURATION)

    @property
    def reductions(self) -> tuple[str, ...]:
        return tuple(q for q in self.quantities if q.partition(":")[0] in REDUCTIONS)

    @property
    def singular_values_count(self) -> int:
        return min(bin(self.mask).count("1"), self.robot.dof)

    def bounds(self, index: int) -> tuple[int, int]:
        start = index * self.chunk
        return start, min(self.samples.count, start + self.chunk)


def evaluate_chunk(plan: Plan, index: int) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
    """Chunk ``index``: its per-configuration quantities (name: (m, ...) arrays) and its
    partial reductions (name: VoxelPartial or StatsPartial)."""
    start, stop = plan.bounds(index)
    robot = plan.robot
    Q = plan.samples.rows(start, stop)
    wanted = set(plan.per_configuration)
    measures_needed = {q.partition(":")[2] for q in plan.reductions} | (wanted & set(MEASURES))
    out: dict[str, NDArray[Any]] = {}
    if "q" in wanted:
        out["q"] = Q
    T = robot.fk(Q) if wanted & {"pose", "position"} or any(q.startswith("voxels:") for q in plan.reductions) else None
    if T is not None and "pose" in wanted:
        out["pose"] = T
    jacobians: dict[tuple[Frame, Order], NDArray[np.float64]] = {}
    for name in sorted(wanted & set(JACOBIANS)):
        jacobians[_jacobian_of(name)] = out[name] = robot.jacobian(Q, *_jacobian_of(name))
    values: dict[str, NDArray[np.float64]] = {}
    if measures_needed or wanted & {"singular", "rank"}:
        J_task = jacobians.get((plan.frame, "wv"))
        if J_task is None:
            J_task = robot.jacobian(Q, plan.frame, "wv")
        s = core_array(_core.analysis_task_singular_values(J_task, plan.mask, plan.length))
        del J_task
        for measure in sorted(measures_needed):
            values[measure] = measures_of_singular_values(s, measure)
        if wanted & {"singular", "rank"}:
            threshold = plan.singular_tolerance * s[:, :1]
            rank = np.count_nonzero((s > threshold) & (s[:, :1] > 0.0), axis=1)
            if "singular" in wanted:
                out["singular"] = rank < s.shape[1]
            if "rank" in wanted:
                out["rank"] = rank.astype(np.uint8)
    for measure in wanted & set(MEASURES):
        out[measure] = values[measure]
    if "position" in wanted:
        assert T is not None  # fk ran: position was wanted
        out["position"] = np.ascontiguousarray(T[:, :3, 3])
    partial: dict[str, Any] = {}
    for name in plan.reductions:
        kind, _, measure = name.partition(":")
        if kind == "voxels":
            assert T is not None  # fk ran: a voxel map was wanted
            ids = voxel_ids(T[:, :3, 3], plan.voxel_size)
            partial[name] = _reduce_voxels(
                ids,
                np.ones(len(ids), np.int64),
                values[measure],
                np.arange(start, stop, dtype=np.int64),
                MEASURE_BETTER[measure],
            )
        else:
            partial[name] = _stats_of(values[measure], start)
    return out, partial


def run_chunk(plan: Plan, index: int) -> dict[str, Any]:
    """Evaluates chunk ``index``, writes it to the plan's store and returns its partial
    reductions: what a worker runs. Writing the same chunk again writes the same bytes, so a
    chunk that is run twice (a worker lost after it ran) leaves the store as once."""
    values, partial = evaluate_chunk(plan, index)
    plan.store.write_chunk(plan, index, values)
    return partial


# ----------------------------------------------------------------------------------------
# Results


@dataclass(frozen=True)
class VoxelMap:
    """The reached workspace: voxels of edge ``size`` (m) aligned with the world origin, over
    the box of those reached. ``count[i, j, k]`` configurations reach the voxel whose lower
    corner is ``origin + size (i, j, k)``; ``best`` is the best ``measure`` among them (the
    largest, or the smallest for the condition number; NaN where none), ``best_index`` the
    first sample that has it (-1 where none): ``result.samples.at(best_index)`` gives its q."""

    measure: str
    better: str
    size: float
    origin: NDArray[np.float64]
    count: NDArray[np.int64]
    best: NDArray[np.float64]
    best_index: NDArray[np.int64]

    @property
    def reached(self) -> NDArray[np.bool_]:
        return self.count > 0

    @property
    def volume(self) -> float:
        """The volume of the reached voxels, m^3: an estimate of the reachable volume from above
        at the voxel scale, that the sweep's samples approach from below."""
        return float(np.count_nonzero(self.count)) * self.size**3

    def centers(self) -> NDArray[np.float64]:
        """(M, 3) centres of the reached voxels, in the order of ``np.nonzero(self.count)``."""
        return self.origin + self.size * (np.argwhere(self.count > 0) + 0.5)


def voxel_map(partial: VoxelPartial, measure: str, size: float) -> VoxelMap:
    """The dense map of a sweep's voxels, over the box of the reached ones."""
    cells = voxel_cells(partial.ids)
    if not len(cells):
        empty = np.zeros((0, 0, 0))
        return VoxelMap(
            measure, MEASURE_BETTER[measure], size, np.zeros(3), empty.astype(np.int64), empty, empty.astype(np.int64)
        )
    lo = cells.min(axis=0)
    shape = tuple(int(x) for x in cells.max(axis=0) - lo + 1)
    at = tuple((cells - lo).T)
    count, best, best_index = np.zeros(shape, np.int64), np.full(shape, np.nan), np.full(shape, -1, np.int64)
    count[at], best[at], best_index[at] = partial.count, partial.best, partial.best_index
    return VoxelMap(measure, MEASURE_BETTER[measure], size, lo * size, count, best, best_index)


@dataclass(frozen=True, eq=False)
class Stats:
    """A measure over the sweep: over its ``count`` finite values the ``min``, ``max`` and
    ``mean``, the first sample indices and configurations of the min and max; ``nonfinite``
    values (a condition number at a singularity) are left out of all of them and counted."""

    measure: str
    count: int
    nonfinite: int
    min: float
    max: float
    mean: float
    index_min: int
    index_max: int
    q_min: NDArray[np.float64] | None
    q_max: NDArray[np.float64] | None

    def __eq__(self, other: object) -> bool:
        """Equal in every field, bit for bit (NaN equal to NaN)."""
        if not isinstance(other, Stats):
            return NotImplemented
        return self.to_json() == other.to_json() and math.isnan(self.mean) == math.isnan(other.mean)

    def to_json(self) -> dict[str, Any]:
        def number(x: float) -> float | None:
            return x if math.isfinite(x) else None

        return {
            "measure": self.measure,
            "count": self.count,
            "nonfinite": self.nonfinite,
            "min": number(self.min),
            "max": number(self.max),
            "mean": number(self.mean),
            "index_min": self.index_min,
            "index_max": self.index_max,
            "q_min": None if self.q_min is None else self.q_min.tolist(),
            "q_max": None if self.q_max is None else self.q_max.tolist(),
        }

    @staticmethod
    def from_json(d: Mapping[str, Any]) -> Stats:
        def number(x: float | None, default: float) -> float:
            return default if x is None else float(x)

        return Stats(
            d["measure"],
            int(d["count"]),
            int(d["nonfinite"]),
            number(d["min"], math.inf),
            number(d["max"], -math.inf),
            number(d["mean"], math.nan),
            int(d["index_min"]),
            int(d["index_max"]),
            None if d["q_min"] is None else np.array(d["q_min"]),
            None if d["q_max"] is None else np.array(d["q_max"]),
        )


def stats_of(partial: StatsPartial, measure: str, samples: Samples | None) -> Stats:
    mean = partial.total / partial.count if partial.count else math.nan
    q_min = q_max = None
    if partial.count and samples is not None:
        q_min, q_max = samples.at([partial.index_min, partial.index_max])
    return Stats(
        measure,
        partial.count,
        partial.nonfinite,
        partial.min,
        partial.max,
        mean,
        partial.index_min,
        partial.index_max,
        q_min,
        q_max,
    )


class SweepResult:
    """What a sweep made: ``result[name]`` is a per-configuration quantity ((N, ...) numpy
    array in memory, or a zarr array read as it is sliced; a Parquet table's column as numpy),
    ``result["manipulability"]`` the sweep's measure; ``voxels`` and ``stats`` the reductions.

    Attributes: robot, samples (None for a user's array read back from a store), count,
    quantities, measure, part (the rows measured, order wv), frame, chunk, path (None in
    memory), format ("memory", "zarr", "parquet" or "csv"), complete, seconds (of the run),
    workers (Dask workers, 0 in-process).
    """

    def __init__(
        self,
        *,
        robot: Robot,
        samples: Samples | None,
        count: int,
        quantities: Sequence[str],
        measure: str,
        rows: Sequence[int],
        frame: str,
        chunk: int,
        path: str | None,
        format: str,
        arrays: Mapping[str, Any],
        reductions: Mapping[str, Any],
        complete: bool = True,
        seconds: float = math.nan,
        workers: int = 0,
        attrs: Mapping[str, Any] | None = None,
    ) -> None:
        self.robot, self.samples, self.count, self.quantities = robot, samples, count, tuple(quantities)
        self.measure, self.rows, self.frame, self.chunk = measure, tuple(rows), frame, chunk
        self.path, self.format, self.complete, self.seconds, self.workers = path, format, complete, seconds, workers
        self._arrays, self.reductions = dict(arrays), dict(reductions)
        self.attrs = dict(attrs or {})

    def __getitem__(self, name: str) -> Any:
        if name == "manipulability":
            name = self.measure
        if name not in self._arrays:
            raise KeyError(f"{name!r}: this sweep has {', '.join(self._arrays) or 'no per-configuration quantity'}")
        return self._arrays[name]

    def __contains__(self, name: object) -> bool:
        return (self.measure if name == "manipulability" else name) in self._arrays

    def keys(self) -> list[str]:
        """The per-configuration quantities."""
        return list(self._arrays)

    @property
    def voxels(self) -> VoxelMap | None:
        """The voxel map of the sweep's measure, else the first one; None without one."""
        maps = [v for k, v in self.reductions.items() if k.startswith("voxels:")]
        preferred = self.reductions.get(f"voxels:{self.measure}")
        return preferred if preferred is not None else (maps[0] if maps else None)

    @property
    def stats(self) -> dict[str, Stats]:
        """Stats of each measure asked for, by measure name."""
        return {k.partition(":")[2]: v for k, v in self.reductions.items() if k.startswith("stats:")}

    def __repr__(self) -> str:
        where = self.path or "memory"
        return (
            f"SweepResult({self.robot.name}: {self.count} configurations, {', '.join(self.quantities)}; "
            f"{self.format} {where}{'' if self.complete else ', incomplete'})"
        )


# ----------------------------------------------------------------------------------------
# The sweep


def _measure_name(measure: str) -> str:
    if measure not in MEASURES:
        raise DiffkinError("unknown_measure", f"measure: expected one of {', '.join(MEASURES)}, got {measure!r}")
    return measure


def default_voxel_size(robot: Robot) -> float:
    """A voxel edge for ``robot``: about 1/40 of the distance from its base to its end
    effector along the chain at home (frame origins), rounded down to 1, 2 or 5 times a
    power of ten (a 0.9 m arm gets 2 cm)."""
    origins = robot.frames(np.zeros(robot.dof))[:, :3, 3]
    extent = float(np.sum(np.linalg.norm(np.diff(origins, axis=0), axis=1))) or 1.0
    raw = extent / 40
    power = 10.0 ** math.floor(math.log10(raw))
    return max(m for m in (1.0, 2.0, 5.0) if m * power <= raw * (1 + 1e-12)) * power


def _check_picklable(plan: Plan) -> None:
    """Refuses, before any work, a plan that cannot go to Dask workers: pickle, then cloudpickle
    as Dask falls back to."""
    try:
        pickle.dumps(plan.robot)
    except Exception as first:  # any failure to pickle is the user's error to report
        try:
            import cloudpickle

            cloudpickle.dumps(plan.robot)
        except Exception:  # noqa: BLE001
            raise DiffkinError(
                "not_picklable",
                f"robot: {plan.robot.name} ({type(plan.robot).__name__}) does not "
                f"pickle, so it cannot go to the Dask workers: {first}",
            ) from None
    try:
        pickle.dumps(plan.samples)
    except Exception as error:  # noqa: BLE001
        raise DiffkinError(
            "not_picklable",
            f"samples: {type(plan.samples).__name__} does not pickle, so it cannot go to the Dask workers: {error}",
        ) from None


def _human(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.1f} EiB"  # never: the loop returns


def result_bytes(plan: Plan) -> int:
    """The bytes of the per-configuration results, uncompressed: what a store may need."""
    per = 0
    for name in plan.per_configuration:
        shape, dtype = quantity_layout(name, plan.robot.dof)
        per += int(np.prod(shape, dtype=np.int64)) * np.dtype(dtype).itemsize
    return per * plan.samples.count


def _available_memory() -> int | None:
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def _check_room(plan: Plan, path: str | None) -> None:
    """Refuses, before any work, results that cannot fit where they go (uncompressed size)."""
    need = result_bytes(plan)
    per = need // plan.samples.count
    if path is None:
        free = _available_memory()
        if free is not None and need > free:
            raise DiffkinError(
                "no_space",
                f"sweep: {plan.samples.count} configurations x {per} bytes = {_human(need)} "
                f"of results do not fit in the {_human(free)} of free memory; give store= "
                f"to write them to disk, or sweep fewer configurations or quantities",
            )
        return
    if "://" in path:
        return  # an object store: no free space to ask
    parent = pathlib.Path(path).resolve().parent
    while not parent.exists():
        parent = parent.parent
    free = shutil.disk_usage(parent).free
    if need > free:
        raise DiffkinError(
            "no_space",
            f"store {path}: {plan.samples.count} configurations x {per} bytes = "
            f"{_human(need)} of results (before compression) do not fit in the "
            f"{_human(free)} free on {parent}; sweep fewer configurations or quantities, "
            f"or write elsewhere",
        )


class _Progress:
    """A progress bar on standard error (rich), or a user's callback(done, total)."""

    def __init__(self, progress: bool | None | Callable[[int, int], None], total: int, title: str) -> None:
        self.callback = progress if callable(progress) else None
        self.total, self.done, self.bar, self.task = total, 0, None, None
        if self.callback is None and progress is not False:
            try:
                from rich.console import Console
                from rich.progress import (
                    BarColumn,
                    MofNCompleteColumn,
                    Progress,
                    TextColumn,
                    TimeElapsedColumn,
                    TimeRemainingColumn,
                )
            except ModuleNotFoundError as error:
                if progress:
                    raise missing_extra(error, "sweep", "the sweep's progress bar") from error
                return
            console = Console(stderr=True)
            if progress or console.is_terminal:
                self.bar = Progress(
                    TextColumn("{task.description}"),
                    BarColumn(),
                    MofNCompleteColumn(),
                    TimeElapsedColumn(),
                    TimeRemainingColumn(),
                    console=console,
                    transient=True,
                )
                self.bar.start()
                self.task = self.bar.add_task(title, total=total)

    def advance(self, configurations: int) -> None:
        self.done += configurations
        if self.callback is not None:
            self.callback(self.done, self.total)
        elif self.bar is not None and self.task is not None:  # the bar has its task from its start
            self.bar.advance(self.task, configurations)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def sweep(
    robot: Robot,
    samples: Any = "grid",
    quantities: str | Sequence[str] = ("position", "manipulability"),
    *,
    store: str | os.PathLike[str] | None = None,
    client: Any = None,
    measure: str = "yoshikawa",
    part: Part = "translational",
    length: float | None = None,
    frame: Frame = "hybrid",
    singular_tolerance: float = SINGULAR_TOLERANCE,
    voxel_size: float | None = None,
    seed: int = 0,
    chunk: int = CHUNK,
    split_every: int = SPLIT_EVERY,
    overwrite: bool = False,
    progress: bool | None | Callable[[int, int], None] = None,
    threads: int | None = None,
    retries: int = 3,
) -> SweepResult:
    """Evaluates ``quantities`` at many configurations of ``robot``, chunk by chunk.

    Args:
        samples: a :class:`Grid` over any joints, :class:`Uniform` or :class:`Sobol` samples
            within the limits (seeded: each chunk is made on its own, the same anywhere), an
            (N, dof) array or zarr array, or the strings ``"grid"``, ``"grid:N"``,
            ``"uniform:N"``, ``"sobol:N"`` (N such as 1e8; random ones with ``seed``).
        quantities: names from :data:`QUANTITIES` (or one string, comma-separated): ``q``,
            ``pose`` (4, 4), ``position`` (3,), ``J_space``, ``J_body``, ``J_hybrid`` (6, n;
            rows (omega, v), or (v, omega) with the suffix ``_vw``), the measures
            ``yoshikawa``, ``condition``, ``inverse_condition``, ``min_singular_value``,
            ``isotropy`` and ``manipulability`` (= ``measure``), ``singular`` (bool: the task
            Jacobian has a singular value <= ``singular_tolerance`` times its largest),
            ``rank``; and the reductions ``voxels`` (the reached voxels of edge ``voxel_size``
            with the count and best measure in each) and ``stats`` (count, min, max, mean),
            of ``measure`` or, as ``voxels:condition``, of another.
        store: where the results go as they come: a directory ``*.zarr`` (Zarr v3, one
            array per quantity chunked as the sweep, the reductions under ``reductions/``),
            ``*.parquet`` (a directory of one Parquet file a chunk, flat columns, voxels in a
            file of their own) or ``*.csv`` (in-process only, no reductions); a URL such as
            ``s3://bucket/atlas.zarr`` with fsspec. None keeps them in this process's memory
            (in-process only). An existing store is refused unless ``overwrite``.
        client: a ``dask.distributed.Client``: the chunks run on its workers, which write
            them to ``store`` themselves (a path they all reach); nothing but the small
            partial reductions and a summary comes back. None runs in this process.
        measure, part, length, frame: the measure (:func:`diffkin.manipulability`) of the
            task rows ``part`` of the ``frame`` Jacobian that ``manipulability``, ``voxels``
            and ``stats`` take, and whose rows ``singular`` and ``rank`` judge.
        chunk: configurations a chunk (a power of two keeps Sobol's balance); the unit of
            work, of writing and of the reduction tree, whose nodes have ``split_every``
            children. The same chunk and split_every give the same bits in-process and on
            any cluster of the same SIMD level (docs/sweeps.md).
        progress: a bar on standard error (None: when it is a terminal), or a function
            called with (configurations done, total) after each chunk.
        threads: threads of the batch kernel in each Dask worker (default: the worker
            host's cores shared among its workers); in-process, ``dk.threads()``.
        retries: how often Dask runs a chunk again after it raised (a lost worker's chunks
            run again anyway, as Dask recomputes lost results).

    Returns:
        A :class:`SweepResult`, reading from the store when there is one.

    Raises:
        DiffkinError: before any work: unknown_quantity, unknown_samples, unknown_measure,
            unknown_part, unknown_frame, out_of_range (counts, chunk, sizes), q_shape,
            non_finite, bad_limits, no_space (results larger than the free disk or memory),
            not_picklable (a robot or samples that cannot go to Dask workers), store_exists,
            unknown_store, no_store (Dask without a store), wrong_type.
        ImportError: naming ``diffkin[sweep]`` when a package it needs is missing.
    """
    if not isinstance(robot, Robot):
        raise DiffkinError("wrong_type", f"robot: expected a diffkin.Robot, got {type(robot).__name__}")
    measure = _measure_name(measure)
    names = _quantity_names(quantities, measure)
    if frame not in FRAMES:
        raise DiffkinError("unknown_frame", f'frame: expected "space", "body" or "hybrid", got {frame!r}')
    mask, scale = _rows_mask(part), _length(length)
    tolerance = _positive(singular_tolerance, "singular_tolerance")
    chunk = _count(chunk, "chunk")
    split_every = _count(split_every, "split_every")
    if split_every < 2:
        raise DiffkinError("out_of_range", f"split_every: expected at least 2, got {split_every}")
    size = (
        default_voxel_size(robot) if voxel_size is None else _positive(voxel_size, "voxel_size", "length", " in metres")
    )
    bound = samples_of(samples, robot, seed=_seed(seed))
    path = None if store is None else os.fspath(store)
    from . import _sweep_store

    writer = _sweep_store.writer_for(path, names, client is not None)
    plan = Plan(robot, bound, names, measure, mask, scale, frame, tolerance, chunk, size, writer)
    _check_room(plan, path)
    if client is not None:
        if path is None:
            raise DiffkinError(
                "no_store",
                "store: a sweep on Dask writes its results to a store that every worker "
                'reaches (store="sweep.zarr"); they are never gathered on the client',
            )
        _check_picklable(plan)
    if threads is not None:
        threads = _count(threads, "threads")
    writer.create(plan, overwrite)
    started = time.perf_counter()
    bar = _Progress(progress, bound.count, f"sweep of {robot.name}")
    try:
        if client is None:
            summary, workers = _run_here(plan, split_every, bar), 0
        else:
            from . import _sweep_dask

            summary, workers = _sweep_dask.run(plan, client, split_every, bar, threads, retries)
    finally:
        bar.close()
    seconds = time.perf_counter() - started
    writer.finish(plan, summary, seconds, workers)
    return writer.result(plan, seconds, workers)


def _run_here(plan: Plan, split_every: int, bar: _Progress) -> dict[str, Any]:
    """The chunks in turn in this process, the batch kernel on all its threads; then the
    reductions, written. Returns their summary."""
    tree = TreeReducer(plan.chunks, split_every, combine_partials) if plan.reductions else None
    for index in range(plan.chunks):
        partial = run_chunk(plan, index)
        if tree is not None:
            tree.add(partial)
        start, stop = plan.bounds(index)
        bar.advance(stop - start)
    return plan.store.write_reductions(plan, tree.root) if tree is not None else {}


def open_sweep(path: str | os.PathLike[str], *, incomplete: bool = False) -> SweepResult:
    """The sweep stored at ``path`` (a ``.zarr`` or ``.parquet`` directory written by
    :func:`sweep`), its arrays read as they are sliced.

    Raises:
        DiffkinError: not_a_sweep (no diffkin sweep there), incomplete_sweep (a sweep that
            did not finish, unless ``incomplete``).
    """
    from . import _sweep_store

    return _sweep_store.open_store(os.fspath(path), incomplete)


def rows_of_mask(mask: int) -> list[int]:
    """The rows (order wv) of a bit mask of rows."""
    return [r for r in range(6) if mask >> r & 1]
