"""diffkin.sweep on a Dask cluster (dask.distributed): the chunks run on the workers, which
write them to the store themselves; the partial reductions are combined on the workers as
the tree of diffkin.sweeps.TreeReducer; the client sees only futures, progress and, at the
end, a small summary.

The client keeps a window of chunks in flight (a few per worker thread) and submits the
next as each one ends, so that its memory and the scheduler's stay flat however many chunks
there are. A chunk is a task with no inputs but the plan: when a worker is lost, the
scheduler runs its chunks again on another (and the plan, itself a task), which rewrite the
same bytes; ``retries`` reruns a chunk that raised.
"""

from __future__ import annotations

import os
import uuid
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _runtime
from . import sweeps as sw
from ._errors import DiffkinError
from ._extras import missing_extra


def _distributed() -> Any:
    try:
        import distributed
    except ModuleNotFoundError as error:
        raise missing_extra(error, "sweep", "a sweep on Dask") from error
    return distributed


def usable_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class _RowsGiven(sw.Samples):
    """A user's in-memory array on the workers: each chunk task brings its own rows, so that
    the plan stays small."""

    count: int
    width: int
    first: int = 0
    given: Any = None

    @property
    def dof(self) -> int:
        return self.width

    def rows(self, start: int, stop: int) -> NDArray[np.float64]:
        if self.given is None or start < self.first or stop > self.first + len(self.given):
            raise DiffkinError("out_of_range", f"samples: rows {start} to {stop} did not come with the chunk")
        return self.given[start - self.first : stop - self.first]

    def at(self, indices: Any) -> NDArray[np.float64]:
        raise DiffkinError("out_of_range", "samples: a user's rows are on the client")

    def spec(self) -> dict[str, Any]:
        return {"kind": "array", "count": self.count}


def _plan(plan: sw.Plan) -> sw.Plan:
    """The plan as a task's result: kept on a worker, and made again from its task if lost."""
    return plan


def _set_threads(threads: dict[str, int], default: int) -> None:
    """Sets this worker's batch threads: its host's share of the cores."""
    distributed = _distributed()
    try:
        host = distributed.comm.get_address_host(distributed.get_worker().address)
    except ValueError:  # not in a worker
        return
    wanted = threads.get(host, default)
    if _runtime.threads() != wanted:
        _runtime.set_threads(wanted)


def _chunk_task(
    plan: sw.Plan, index: int, threads: dict[str, int], default: int, rows: NDArray[np.float64] | None = None
) -> dict[str, Any]:
    """One chunk on a worker: evaluated, written to the store; returns its partial reductions."""
    _set_threads(threads, default)
    if rows is not None:
        assert isinstance(plan.samples, _RowsGiven)  # run sends rows only with the plan of a user's array
        start, _ = plan.bounds(index)
        plan = replace(plan, samples=replace(plan.samples, first=start, given=rows))
    return sw.run_chunk(plan, index)


def _reductions_task(plan: sw.Plan, root: dict[str, Any], q_rows: dict[int, list[float]] | None) -> dict[str, Any]:
    """The reductions of the tree's root, written to the store by a worker; returns their
    summary (JSON: the stats and the voxel map's shape)."""
    if q_rows is not None:
        rows = {int(k): np.array(v) for k, v in q_rows.items()}
        plan = replace(plan, samples=_Known(plan.samples.count, plan.samples.dof, rows))
    return plan.store.write_reductions(plan, root)


@dataclass(frozen=True)
class _Known(sw.Samples):
    """The few configurations of a user's array that the stats name (q_min, q_max)."""

    count: int
    width: int
    known: Any

    @property
    def dof(self) -> int:
        return self.width

    def at(self, indices: Any) -> NDArray[np.float64]:
        return np.stack([self.known[int(i)] for i in np.asarray(indices).reshape(-1)])

    def spec(self) -> dict[str, Any]:
        return {"kind": "array", "count": self.count}


def _stat_indices(root: dict[str, Any]) -> list[int]:
    """The sample indices that the stats of the root name."""
    return sorted(
        {i for name, p in root.items() if name.startswith("stats:") for i in (p.index_min, p.index_max) if i >= 0}
    )


def worker_threads(client: Any, threads: int | None) -> tuple[dict[str, int], int]:
    """Batch threads for each worker host: ``threads`` if given, else the host's cores over
    the Dask threads of its workers (at least 1), so that workers x threads fits the cores."""
    distributed = _distributed()
    if threads is not None:
        return {}, threads
    workers = _workers(client)
    cores = client.run(usable_cores)
    by_host: dict[str, list[int]] = {}
    dask_threads: dict[str, int] = {}
    for address, info in workers.items():
        host = distributed.comm.get_address_host(address)
        by_host.setdefault(host, []).append(int(cores.get(address, 1)))
        dask_threads[host] = dask_threads.get(host, 0) + int(info.get("nthreads", 1))
    shares = {host: max(1, max(c) // max(1, dask_threads[host])) for host, c in by_host.items()}
    return shares, min(shares.values()) if shares else 1


def _workers(client: Any) -> dict[str, Any]:
    """Every worker of the cluster (scheduler_info lists only the first few unless asked)."""
    import inspect

    if "n_workers" in inspect.signature(client.scheduler_info).parameters:
        return dict(client.scheduler_info(n_workers=-1)["workers"])
    return dict(client.scheduler_info()["workers"])


def run(
    plan: sw.Plan, client: Any, split_every: int, bar: Any, threads: int | None, retries: int
) -> tuple[dict[str, Any], int]:
    """Runs ``plan`` on ``client``'s cluster; returns the reductions' summary and the number of workers."""
    distributed = _distributed()
    if not _workers(client):
        try:
            client.wait_for_workers(1, timeout=60)
        except (TimeoutError, OSError) as error:
            raise DiffkinError(
                "no_workers", f"client: the cluster at {client.scheduler.address} has no workers ({error})"
            ) from None
    shares, default = worker_threads(client, threads)
    token = uuid.uuid4().hex[:12]
    given = (
        plan.samples if isinstance(plan.samples, sw.UserArray) and isinstance(plan.samples.array, np.ndarray) else None
    )
    worker_plan = plan if given is None else replace(plan, samples=_RowsGiven(plan.samples.count, plan.samples.dof))
    plan_future = client.submit(_plan, worker_plan, key=f"diffkin-plan-{token}", pure=False)
    nthreads = sum(client.nthreads().values()) or 1
    window = max(4, 3 * nthreads)
    serial = iter(range(1, 1 << 62))

    def combine(*children: Any) -> Any:
        return client.submit(
            sw.combine_partials, *children, key=f"diffkin-combine-{token}-{next(serial)}", pure=False, retries=retries
        )

    tree = sw.TreeReducer(plan.chunks, split_every, combine) if plan.reductions else None
    running = distributed.as_completed()
    index_of: dict[str, int] = {}
    submitted = 0

    def submit() -> None:
        nonlocal submitted
        i = submitted
        start, stop = plan.bounds(i)
        rows = None if given is None else np.ascontiguousarray(given.array[start:stop], dtype=np.float64)
        future = client.submit(
            _chunk_task,
            plan_future,
            i,
            shares,
            default,
            rows,
            key=f"diffkin-chunk-{token}-{i}",
            pure=False,
            retries=retries,
        )
        index_of[future.key] = i
        running.add(future)
        if tree is not None:
            tree.add(future)
        submitted += 1

    try:
        while submitted < min(window, plan.chunks):
            submit()
        for future in running:
            if future.status == "error":
                future.result()  # raises the chunk's error here
            start, stop = plan.bounds(index_of.pop(future.key))
            bar.advance(stop - start)
            del future
            if submitted < plan.chunks:
                submit()
        summary: dict[str, Any] = {}
        if tree is not None:
            q_rows = None
            if given is not None:
                indices = client.submit(_stat_indices, tree.root, key=f"diffkin-indices-{token}", pure=False).result()
                q_rows = {i: given.array[i].tolist() for i in indices}
            summary = client.submit(
                _reductions_task,
                plan_future,
                tree.root,
                q_rows,
                key=f"diffkin-reduce-{token}",
                pure=False,
                retries=retries,
            ).result()
    except BaseException:
        client.cancel(list(running.futures) + ([tree.root] if tree is not None and tree.root is not None else []))
        raise
    return summary, len(_workers(client))
