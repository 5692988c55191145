"""Where a sweep's results go (diffkin.sweeps): this process's memory, a Zarr v3 store, a
directory of Parquet files, or CSV. Each writer is made on the client (``create``), writes
chunks wherever they are evaluated (``write_chunk``, on Dask in the workers: the writers
pickle as their path), writes the reductions once (``write_reductions``) and is marked
complete by the client (``finish``).

A chunk's write is idempotent: the same chunk written again gives the same bytes, which is
what lets Dask run a lost worker's chunks again.
"""

from __future__ import annotations

import csv
import json
import math
import os
import pathlib
import shutil
import sys
import uuid
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import __version__, _runtime
from . import sweeps as sw
from ._core import Robot
from ._errors import DiffkinError
from ._extras import missing_extra

ZARR_ARRAYS = ""
"""The group of the per-configuration arrays in a Zarr store: its root."""


def _zarr() -> Any:
    try:
        import zarr
    except ModuleNotFoundError as error:
        raise missing_extra(error, "sweep", "a sweep's Zarr store") from error
    return zarr


def _arrow() -> tuple[Any, Any]:
    try:
        import pyarrow
        import pyarrow.parquet
    except ModuleNotFoundError as error:
        raise missing_extra(error, "sweep", "a sweep's Parquet files") from error
    return pyarrow, pyarrow.parquet


def robot_state(robot: Robot) -> list[Any]:
    """The robot as JSON: its pickled state (format tag, description)."""
    tag, description = robot.__getstate__()
    return [tag, json.loads(description)]


def robot_of_state(state: Sequence[Any]) -> Robot:
    robot = Robot.__new__(Robot)
    robot.__setstate__((state[0], json.dumps(state[1])))
    return robot


def attributes(plan: sw.Plan, complete: bool, **more: Any) -> dict[str, Any]:
    """The sweep's description, kept in the store: what it swept and how."""
    return {
        "format": sw.FORMAT,
        "diffkin": __version__,
        "robot": robot_state(plan.robot),
        "samples": plan.samples.spec(),
        "count": plan.samples.count,
        "quantities": list(plan.quantities),
        "measure": plan.measure,
        "rows": sw.rows_of_mask(plan.mask),
        "length": plan.length,
        "frame": plan.frame,
        "singular_tolerance": plan.singular_tolerance,
        "chunk": plan.chunk,
        "voxel_size": plan.voxel_size,
        "simd": _runtime.simd(),
        "complete": complete,
        **more,
    }


def table_columns(name: str, dof: int) -> list[str]:
    """The flat columns of a quantity in a table (Parquet, CSV): q_1 .. q_n, x y z,
    pose_R_C and J_FRAME_R_C (row, column from 0), one column for a scalar."""
    shape, _ = sw.quantity_layout(name, dof)
    if name == "q":
        return [f"q_{j + 1}" for j in range(dof)]
    if name == "position":
        return ["x", "y", "z"]
    if len(shape) == 2:
        return [f"{name}_{r}_{c}" for r in range(shape[0]) for c in range(shape[1])]
    return [name]


def writer_for(path: str | None, quantities: Sequence[str], on_dask: bool) -> Writer:
    """The writer of a store path: None (memory), ``*.zarr``, ``*.parquet``, ``*.csv`` or
    ``-`` (CSV to standard output)."""
    reductions = [q for q in quantities if q.partition(":")[0] in sw.REDUCTIONS]
    if path is None:
        return MemoryWriter()
    suffix = pathlib.PurePosixPath(path.rstrip("/")).suffix.lower()
    if path == "-" or suffix == ".csv":
        if on_dask or reductions:
            what = "a sweep on Dask" if on_dask else f"the reductions {', '.join(reductions)}"
            raise DiffkinError(
                "unknown_store",
                f"store {path}: CSV takes the rows of an in-process sweep, not {what}; give a .zarr or .parquet store",
            )
        return CsvWriter(path)
    if suffix == ".zarr":
        _zarr()
        return ZarrWriter(path)
    if suffix == ".parquet":
        _arrow()
        return ParquetWriter(path)
    raise DiffkinError(
        "unknown_store",
        f"store {path}: expected a name ending in .zarr (Zarr), .parquet (Parquet) "
        f"or .csv, got {suffix or 'no extension'}",
    )


class Writer:
    """The interface of the writers; see the module's docstring."""

    format = ""

    def create(self, plan: sw.Plan, overwrite: bool) -> None:
        raise NotImplementedError

    def write_chunk(self, plan: sw.Plan, index: int, values: Mapping[str, NDArray[Any]]) -> None:
        raise NotImplementedError

    def write_reductions(self, plan: sw.Plan, root: Mapping[str, Any]) -> dict[str, Any]:
        """Writes the reductions of the tree's root partial (a sweep has at least one chunk, so
        the tree has a root); returns them as JSON (small)."""
        summary: dict[str, Any] = {}
        reductions = self.reductions_of(plan, root)
        for name, value in reductions.items():
            summary[name] = (
                value.to_json()
                if isinstance(value, sw.Stats)
                else {
                    "shape": list(value.count.shape),
                    "origin": value.origin.tolist(),
                    "size": value.size,
                    "better": value.better,
                    "measure": value.measure,
                }
            )
        self.save_reductions(plan, reductions)
        return summary

    def reductions_of(self, plan: sw.Plan, root: Mapping[str, Any]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for name in plan.reductions:
            kind, _, measure = name.partition(":")
            partial = root[name]
            if kind == "voxels":
                out[name] = sw.voxel_map(partial, measure, plan.voxel_size)
            else:
                out[name] = sw.stats_of(partial, measure, plan.samples)
        return out

    def save_reductions(self, plan: sw.Plan, reductions: Mapping[str, Any]) -> None:
        raise NotImplementedError

    def finish(self, plan: sw.Plan, summary: Mapping[str, Any], seconds: float, workers: int) -> None:
        raise NotImplementedError

    def result(self, plan: sw.Plan, seconds: float, workers: int) -> sw.SweepResult:
        raise NotImplementedError


def _result(
    plan: sw.Plan,
    path: str | None,
    fmt: str,
    arrays: Mapping[str, Any],
    reductions: Mapping[str, Any],
    seconds: float,
    workers: int,
    complete: bool = True,
) -> sw.SweepResult:
    return sw.SweepResult(
        robot=plan.robot,
        samples=plan.samples,
        count=plan.samples.count,
        quantities=plan.quantities,
        measure=plan.measure,
        rows=sw.rows_of_mask(plan.mask),
        frame=plan.frame,
        chunk=plan.chunk,
        path=path,
        format=fmt,
        arrays=arrays,
        reductions=reductions,
        complete=complete,
        seconds=seconds,
        workers=workers,
    )


# ----------------------------------------------------------------------------------------
# Memory and CSV


class MemoryWriter(Writer):
    """The results in numpy arrays of this process (in-process sweeps only)."""

    format = "memory"

    def create(self, plan: sw.Plan, overwrite: bool) -> None:
        self.arrays: dict[str, NDArray[Any]] = {}
        for name in plan.per_configuration:
            shape, dtype = sw.quantity_layout(name, plan.robot.dof)
            self.arrays[name] = np.empty((plan.samples.count, *shape), dtype=dtype)
        self.reductions: dict[str, Any] = {}

    def write_chunk(self, plan: sw.Plan, index: int, values: Mapping[str, NDArray[Any]]) -> None:
        start, stop = plan.bounds(index)
        for name, value in values.items():
            self.arrays[name][start:stop] = value

    def save_reductions(self, plan: sw.Plan, reductions: Mapping[str, Any]) -> None:
        self.reductions = dict(reductions)

    def finish(self, plan: sw.Plan, summary: Mapping[str, Any], seconds: float, workers: int) -> None:
        pass

    def result(self, plan: sw.Plan, seconds: float, workers: int) -> sw.SweepResult:
        return _result(plan, None, self.format, self.arrays, self.reductions, seconds, workers)


class CsvWriter(MemoryWriter):
    """Rows as CSV (columns of :func:`table_columns`), written chunk by chunk in order, and
    kept in memory too (for the command's heat map)."""

    format = "csv"

    def __init__(self, path: str) -> None:
        self.path = path

    def create(self, plan: sw.Plan, overwrite: bool) -> None:
        super().create(plan, overwrite)
        self.file = sys.stdout if self.path == "-" else open(self.path, "w", newline="")  # noqa: SIM115
        self.csv = csv.writer(self.file, lineterminator="\n")
        self.csv.writerow([c for name in plan.per_configuration for c in table_columns(name, plan.robot.dof)])

    def write_chunk(self, plan: sw.Plan, index: int, values: Mapping[str, NDArray[Any]]) -> None:
        super().write_chunk(plan, index, values)
        columns = [
            np.asarray(values[name]).reshape(len(next(iter(values.values()))), -1) for name in plan.per_configuration
        ]
        for row in zip(*(c.tolist() for c in columns)):
            self.csv.writerow([repr(x) if isinstance(x, float) else int(x) for part in row for x in part])

    def finish(self, plan: sw.Plan, summary: Mapping[str, Any], seconds: float, workers: int) -> None:
        if self.file is sys.stdout:
            self.file.flush()
        else:
            self.file.close()

    def result(self, plan: sw.Plan, seconds: float, workers: int) -> sw.SweepResult:
        return _result(plan, None if self.path == "-" else self.path, self.format, self.arrays, {}, seconds, workers)


# ----------------------------------------------------------------------------------------
# Zarr


_OPEN: dict[str, Any] = {}
"""The arrays of the stores this process writes, by the writer's token: opened once a
process, so that a worker reads each array's metadata once a sweep."""


def _exists(path: str) -> bool:
    return "://" not in path and os.path.exists(path)


def _clear(path: str, marker: str, overwrite: bool) -> None:
    """Makes room for a new store at ``path``: refuses an existing one unless ``overwrite``,
    and never removes what is not a sweep (no ``marker`` file in it)."""
    if not _exists(path):
        return
    if not overwrite:
        raise DiffkinError(
            "store_exists",
            f"store {path}: already exists; remove it, choose another name, or "
            f"overwrite it (overwrite=True, --overwrite)",
        )
    target = pathlib.Path(path)
    if target.is_dir() and not any(target.iterdir()):
        return
    if not (target / marker).is_file() or (marker == "zarr.json" and _sweep_attributes_zarr(path) is None):
        raise DiffkinError(
            "store_exists",
            f"store {path}: exists and is not a diffkin sweep, so it is not "
            f"overwritten; remove it or choose another name",
        )
    shutil.rmtree(target)


def _sweep_attributes_zarr(path: str) -> dict[str, Any] | None:
    try:
        attrs = json.loads((pathlib.Path(path) / "zarr.json").read_text()).get("attributes", {})
    except (OSError, ValueError):
        return None
    found = attrs.get("diffkin")
    return found if isinstance(found, dict) and found.get("format") == sw.FORMAT else None


class ZarrWriter(Writer):
    """A Zarr v3 group: one array a per-configuration quantity, shape (N, ...), chunked as
    the sweep (one chunk file a sweep chunk, so that workers never write the same file);
    floats start as NaN, so that a chunk never written reads as NaN. The reductions go
    under ``reductions/``, the description to the group's attribute ``diffkin``."""

    format = "zarr"

    def __init__(self, path: str) -> None:
        self.path, self.token = path, uuid.uuid4().hex

    def _codecs(self) -> dict[str, Any]:
        # Blosc LZ4 with byte shuffle: a fifth of zstd's time at a similar size for these floats.
        from zarr.codecs import BloscCodec

        return {"compressors": [BloscCodec(cname="lz4", clevel=5, shuffle="shuffle")]}

    def create(self, plan: sw.Plan, overwrite: bool) -> None:
        zarr = _zarr()
        _clear(self.path, "zarr.json", overwrite)
        group = zarr.open_group(self.path, mode="w", attributes={"diffkin": attributes(plan, False)})
        for name in plan.per_configuration:
            shape, dtype = sw.quantity_layout(name, plan.robot.dof)
            fill = {"float64": np.nan, "bool": False, "uint8": 0}[dtype]
            group.create_array(
                name,
                shape=(plan.samples.count, *shape),
                chunks=(plan.chunk, *shape),
                dtype=dtype,
                fill_value=fill,
                **self._codecs(),
            )

    def _arrays(self) -> dict[str, Any]:
        arrays = _OPEN.get(self.token)
        if arrays is None:
            group = _zarr().open_group(self.path, mode="r+")
            arrays = _OPEN[self.token] = dict(group.arrays())
        return arrays

    def write_chunk(self, plan: sw.Plan, index: int, values: Mapping[str, NDArray[Any]]) -> None:
        start, stop = plan.bounds(index)
        arrays = self._arrays()
        for name, value in values.items():
            arrays[name][start:stop] = value

    def save_reductions(self, plan: sw.Plan, reductions: Mapping[str, Any]) -> None:
        zarr = _zarr()
        group = zarr.open_group(self.path, mode="r+")
        stats = {}
        for name, value in reductions.items():
            kind, _, measure = name.partition(":")
            if kind == "stats":
                stats[measure] = value.to_json()
                continue
            voxels = group.require_group(f"reductions/voxels/{measure}")
            voxels.attrs.update(
                {"size": value.size, "origin": value.origin.tolist(), "better": value.better, "measure": measure}
            )
            for array_name in ("count", "best", "best_index"):
                data = getattr(value, array_name)
                voxels.create_array(array_name, data=data, chunks=data.shape or (1,), overwrite=True, **self._codecs())
        if stats:
            group.require_group("reductions/stats").attrs.update(stats)

    def finish(self, plan: sw.Plan, summary: Mapping[str, Any], seconds: float, workers: int) -> None:
        group = _zarr().open_group(self.path, mode="r+")
        group.attrs.update({"diffkin": attributes(plan, True, seconds=seconds, workers=workers)})
        _OPEN.pop(self.token, None)

    def result(self, plan: sw.Plan, seconds: float, workers: int) -> sw.SweepResult:
        return open_store(self.path, False)


def _open_zarr(path: str, incomplete: bool) -> sw.SweepResult:
    zarr = _zarr()
    try:
        group = zarr.open_group(path, mode="r")
    except (FileNotFoundError, ValueError, KeyError) as error:
        raise DiffkinError("not_a_sweep", f"{path}: not a Zarr store ({error})") from None
    attrs = group.attrs.asdict().get("diffkin")
    if not isinstance(attrs, dict) or attrs.get("format") != sw.FORMAT:
        raise DiffkinError(
            "not_a_sweep",
            f"{path}: a Zarr store without a diffkin sweep (no attribute diffkin with format {sw.FORMAT})",
        )
    _check_complete(path, attrs, incomplete)
    robot = robot_of_state(attrs["robot"])
    arrays = {name: group[name] for name in attrs["quantities"] if name in sw.PER_CONFIGURATION}
    reductions: dict[str, Any] = {}
    for name in attrs["quantities"]:
        kind, _, measure = name.partition(":")
        if kind == "voxels" and f"reductions/voxels/{measure}" in group:
            v = group[f"reductions/voxels/{measure}"]
            reductions[name] = sw.VoxelMap(
                measure,
                v.attrs["better"],
                float(v.attrs["size"]),
                np.array(v.attrs["origin"]),
                v["count"][...],
                v["best"][...],
                v["best_index"][...],
            )
        elif kind == "stats" and "reductions/stats" in group:
            reductions[name] = sw.Stats.from_json(group["reductions/stats"].attrs[measure])
    return _stored_result(path, "zarr", attrs, robot, arrays, reductions)


def _check_complete(path: str, attrs: Mapping[str, Any], incomplete: bool) -> None:
    if not attrs.get("complete") and not incomplete:
        raise DiffkinError(
            "incomplete_sweep",
            f"{path}: the sweep that writes it did not finish (it stopped, or runs "
            f"still); open_sweep(..., incomplete=True) reads what is there, "
            f"with NaN where a chunk was not written",
        )


def _stored_result(
    path: str,
    fmt: str,
    attrs: Mapping[str, Any],
    robot: Robot,
    arrays: Mapping[str, Any],
    reductions: Mapping[str, Any],
) -> sw.SweepResult:
    return sw.SweepResult(
        robot=robot,
        samples=sw.samples_of_spec(attrs["samples"], robot),
        count=int(attrs["count"]),
        quantities=attrs["quantities"],
        measure=attrs["measure"],
        rows=attrs["rows"],
        frame=attrs["frame"],
        chunk=int(attrs["chunk"]),
        path=path,
        format=fmt,
        arrays=arrays,
        reductions=reductions,
        complete=bool(attrs.get("complete")),
        seconds=float(attrs.get("seconds", math.nan)),
        workers=int(attrs.get("workers", 0)),
        attrs=attrs,
    )


# ----------------------------------------------------------------------------------------
# Parquet


PARQUET_META = "diffkin.json"
"""The description of a Parquet sweep, beside its files."""


def _filesystem(path: str) -> tuple[Any, str]:
    _arrow()  # pyarrow is there, or the error that names diffkin[sweep]
    import pyarrow.fs

    if "://" in path:
        return pyarrow.fs.FileSystem.from_uri(path)
    return pyarrow.fs.LocalFileSystem(), os.path.abspath(path)


class ParquetWriter(Writer):
    """A directory of Parquet files: ``part-00000012.parquet`` holds chunk 12, with the
    column ``index`` (the sample index) and the flat columns of :func:`table_columns`; the
    voxels go to ``voxels-MEASURE.parquet`` (the reached ones: i, j, k, their centres x, y,
    z, count, best, best_index), the description and the stats to ``diffkin.json``."""

    format = "parquet"

    def __init__(self, path: str) -> None:
        self.path = path

    def _write_meta(self, meta: Mapping[str, Any]) -> None:
        fs, root = _filesystem(self.path)
        with fs.open_output_stream(f"{root}/{PARQUET_META}") as out:
            out.write(json.dumps(meta, allow_nan=False).encode())

    def create(self, plan: sw.Plan, overwrite: bool) -> None:
        _clear(self.path, PARQUET_META, overwrite)
        fs, root = _filesystem(self.path)
        fs.create_dir(root, recursive=True)
        self._write_meta(attributes(plan, False))

    def write_chunk(self, plan: sw.Plan, index: int, values: Mapping[str, NDArray[Any]]) -> None:
        pyarrow, parquet = _arrow()
        start, stop = plan.bounds(index)
        columns: dict[str, Any] = {"index": np.arange(start, stop, dtype=np.int64)}
        for name in plan.per_configuration:
            flat = np.asarray(values[name]).reshape(stop - start, -1)
            for c, column in enumerate(table_columns(name, plan.robot.dof)):
                columns[column] = np.ascontiguousarray(flat[:, c])
        fs, root = _filesystem(self.path)
        parquet.write_table(pyarrow.table(columns), f"{root}/part-{index:08d}.parquet", filesystem=fs)

    def save_reductions(self, plan: sw.Plan, reductions: Mapping[str, Any]) -> None:
        pyarrow, parquet = _arrow()
        fs, root = _filesystem(self.path)
        for name, value in reductions.items():
            kind, _, measure = name.partition(":")
            if kind != "voxels":
                continue
            cells = np.argwhere(value.count > 0)
            at = tuple(cells.T)
            lo = np.rint(value.origin / value.size).astype(np.int64)
            centres = value.origin + value.size * (cells + 0.5)
            table = pyarrow.table(
                {
                    "i": cells[:, 0] + lo[0],
                    "j": cells[:, 1] + lo[1],
                    "k": cells[:, 2] + lo[2],
                    "x": centres[:, 0],
                    "y": centres[:, 1],
                    "z": centres[:, 2],
                    "count": value.count[at],
                    "best": value.best[at],
                    "best_index": value.best_index[at],
                }
            )
            parquet.write_table(table, f"{root}/voxels-{measure}.parquet", filesystem=fs)

    def finish(self, plan: sw.Plan, summary: Mapping[str, Any], seconds: float, workers: int) -> None:
        self._write_meta(attributes(plan, True, seconds=seconds, workers=workers, reductions=dict(summary)))

    def result(self, plan: sw.Plan, seconds: float, workers: int) -> sw.SweepResult:
        return open_store(self.path, False)


class ParquetColumns:
    """A quantity of a Parquet sweep, read into numpy on first use (``np.asarray`` or a slice)."""

    def __init__(self, path: str, name: str, dof: int, count: int) -> None:
        self.path, self.name, self.dof = path, name, dof
        shape, self.dtype = sw.quantity_layout(name, dof)
        self.shape = (count, *shape)
        self._data: NDArray[Any] | None = None

    def read(self) -> NDArray[Any]:
        if self._data is None:
            _, parquet = _arrow()
            import pyarrow.fs

            fs, root = _filesystem(self.path)
            files = sorted(
                info.path
                for info in fs.get_file_info(pyarrow.fs.FileSelector(root))
                if os.path.basename(info.path).startswith("part-")
            )
            columns = table_columns(self.name, self.dof)
            parts = [parquet.read_table(f, columns=columns, filesystem=fs) for f in files]
            flat = np.column_stack([np.concatenate([p[c].to_numpy() for p in parts]) for c in columns])
            self._data = flat.reshape(self.shape).astype(self.dtype)
        return self._data

    def __array__(self, dtype: Any = None, copy: Any = None) -> NDArray[Any]:
        data = self.read()
        return data if dtype is None else data.astype(dtype)

    def __getitem__(self, key: Any) -> Any:
        return self.read()[key]

    def __len__(self) -> int:
        return self.shape[0]


def _open_parquet(path: str, incomplete: bool) -> sw.SweepResult:
    fs, root = _filesystem(path)
    try:
        with fs.open_input_stream(f"{root}/{PARQUET_META}") as stream:
            attrs = json.loads(stream.read().decode())
    except (OSError, ValueError) as error:
        raise DiffkinError("not_a_sweep", f"{path}: no diffkin sweep ({PARQUET_META}: {error})") from None
    if attrs.get("format") != sw.FORMAT:
        raise DiffkinError("not_a_sweep", f"{path}: {PARQUET_META} is not of format {sw.FORMAT}")
    _check_complete(path, attrs, incomplete)
    robot = robot_of_state(attrs["robot"])
    arrays = {
        name: ParquetColumns(path, name, robot.dof, int(attrs["count"]))
        for name in attrs["quantities"]
        if name in sw.PER_CONFIGURATION
    }
    reductions: dict[str, Any] = {}
    _, parquet = _arrow()
    for name, summary in attrs.get("reductions", {}).items():
        kind, _, measure = name.partition(":")
        if kind == "stats":
            reductions[name] = sw.Stats.from_json(summary)
            continue
        table = parquet.read_table(f"{root}/voxels-{measure}.parquet", filesystem=fs)
        size, shape, origin = float(summary["size"]), tuple(summary["shape"]), np.array(summary["origin"])
        lo = np.rint(origin / size).astype(np.int64)
        at = tuple(np.stack([table[c].to_numpy() for c in "ijk"], axis=1).T - lo[:, None])
        count, best, best_index = np.zeros(shape, np.int64), np.full(shape, np.nan), np.full(shape, -1, np.int64)
        count[at], best[at], best_index[at] = (
            table["count"].to_numpy(),
            table["best"].to_numpy(),
            table["best_index"].to_numpy(),
        )
        reductions[name] = sw.VoxelMap(measure, summary["better"], size, origin, count, best, best_index)
    return _stored_result(path, "parquet", attrs, robot, arrays, reductions)


def is_store(path: str) -> bool:
    """Whether ``path`` holds a diffkin sweep (Zarr or Parquet) on this file system."""
    target = pathlib.Path(path)
    return target.is_dir() and ((target / PARQUET_META).is_file() or _sweep_attributes_zarr(path) is not None)


def open_store(path: str, incomplete: bool) -> sw.SweepResult:
    """The sweep at ``path`` (see diffkin.sweeps.open_sweep)."""
    if "://" not in path and not os.path.exists(path):
        raise DiffkinError("not_a_sweep", f"{path}: no such file or directory")
    if path.rstrip("/").lower().endswith(".parquet") or (pathlib.Path(path) / PARQUET_META).is_file():
        return _open_parquet(path, incomplete)
    return _open_zarr(path, incomplete)
