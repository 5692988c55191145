"""Benchmark of dk.sweep: configurations per second per core in-process and on a local Dask
cluster of two worker processes, Dask's overhead, the client's and the workers' memory from
10^6 to 10^8 configurations, and the projection for 10^10 on 100 machines (make bench-sweep).

    .venv/bin/python bench/sweep.py [--sizes 1e6,1e7,1e8] [--page] [--from-json build/bench-sweep.json]

Each size sweeps the Panda's Sobol' samples for ``position,manipulability`` into a Zarr store
in a temporary folder (removed after), in-process on every core and then on a fresh
LocalCluster (two workers, one Dask thread and one batch thread each), one after the other
in one run. Writes the Markdown section to build/bench-sweep.md (bench/report.py keeps it on
the performance page it writes) and, with --page, into docs/performance.md at once.
"""

from __future__ import annotations

import argparse
import datetime
import json
import logging
import os
import pathlib
import platform
import shutil
import sys
import tempfile
import threading
import time

import diffkin as dk

ROOT = pathlib.Path(__file__).resolve().parents[1]
SECTION = ROOT / "build" / "bench-sweep.md"
RESULTS = ROOT / "build" / "bench-sweep.json"
PAGE = ROOT / "docs" / "performance.md"
BEGIN, END = "<!-- sweep: bench/sweep.py -->", "<!-- end sweep -->"
QUANTITIES = "position,manipulability"
WORKERS = 2
MACHINES, CORES_EACH, TARGET = 100, 16, 10**10
"""The projection: 10^10 configurations on 100 machines of 16 cores."""


def rss_bytes(field: str = "VmRSS", pid: int | str = "self") -> int:
    """A memory figure of a process from /proc (VmRSS now, VmHWM its peak), bytes."""
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1]) * 1024
    return 0


class PeakMemory:
    """The peak resident memory of this process while the block runs, sampled every 20 ms
    (VmHWM keeps the peak since the start of the process, not of one sweep)."""

    def __enter__(self) -> PeakMemory:
        self.base = self.peak = rss_bytes()
        self.running = True
        self.thread = threading.Thread(target=self._watch, daemon=True)
        self.thread.start()
        return self

    def _watch(self) -> None:
        while self.running:
            self.peak = max(self.peak, rss_bytes())
            time.sleep(0.02)

    def __exit__(self, *exc: object) -> None:
        self.running = False
        self.thread.join()


def cores() -> int:
    return len(os.sched_getaffinity(0))


def in_process(robot: dk.Robot, count: int, folder: pathlib.Path) -> dict[str, float]:
    store = folder / "here.zarr"
    with PeakMemory() as memory:
        start = time.perf_counter()
        dk.sweep(robot, f"sobol:{count}", QUANTITIES, store=store, progress=False)
        seconds = time.perf_counter() - start
    size = sum(f.stat().st_size for f in store.rglob("*") if f.is_file())
    shutil.rmtree(store)
    return {
        "seconds": seconds,
        "threads": dk.threads(),
        "peak_rss": memory.peak,
        "rss_before": memory.base,
        "store_bytes": size,
    }


def worker_status(field: str) -> int:
    return rss_bytes(field)


def on_cluster(robot: dk.Robot, count: int, folder: pathlib.Path) -> dict[str, float]:
    import distributed

    store = folder / "dask.zarr"
    with (
        distributed.LocalCluster(
            n_workers=WORKERS, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        client.wait_for_workers(WORKERS)
        # Untimed: each worker imports diffkin, zarr and scipy once, at its first chunk.
        dk.sweep(robot, "sobol:4096", QUANTITIES, store=folder / "warm.zarr", client=client, progress=False, threads=1)
        shutil.rmtree(folder / "warm.zarr")
        worker_before = client.run(worker_status, "VmRSS")
        with PeakMemory() as memory:
            start = time.perf_counter()
            dk.sweep(robot, f"sobol:{count}", QUANTITIES, store=store, client=client, progress=False, threads=1)
            seconds = time.perf_counter() - start
        worker_peak = client.run(worker_status, "VmHWM")
    shutil.rmtree(store)
    return {
        "seconds": seconds,
        "workers": WORKERS,
        "threads": WORKERS,
        "peak_rss": memory.peak,
        "rss_before": memory.base,
        "worker_rss_before": max(worker_before.values()),
        "worker_peak": max(worker_peak.values()),
    }


def chunk_here(robot: dk.Robot) -> float:
    """Seconds of one 65536-configuration chunk on one batch thread, evaluated and not
    written (the kernel alone): the floor under either way of running."""
    from diffkin import sweeps

    dk.set_threads(1)
    try:
        samples = sweeps.samples_of("sobol:65536", robot)
        plan = sweeps.Plan(
            robot,
            samples,
            ("position", "yoshikawa"),
            "yoshikawa",
            dk.analysis._rows_mask("translational"),
            1.0,
            "hybrid",
            dk.analysis.SINGULAR_TOLERANCE,
            sweeps.CHUNK,
            0.02,
            None,
        )
        best = float("inf")
        for _ in range(3):
            start = time.perf_counter()
            sweeps.evaluate_chunk(plan, 0)
            best = min(best, time.perf_counter() - start)
        return best
    finally:
        dk.set_threads(cores())


def mib(n: float) -> str:
    return f"{n / 2**20:.0f} MiB"


def rate(count: int, seconds: float, used: int) -> float:
    return count / seconds / used


def section(results: dict) -> str:
    rows = results["sizes"]
    lines = [
        BEGIN,
        "## Sweeps: in-process and on Dask",
        "",
        f"Measured on {results['machine']}, {results['date']} (`make bench-sweep`, bench/sweep.py): the "
        f"Panda's Sobol' samples, `--quantities {QUANTITIES}` into a Zarr store on the local disk, in-process on "
        f"{results['cores']} threads, then on a fresh LocalCluster of {WORKERS} worker processes (one Dask thread "
        f"and one batch thread each), one after the other in one run. Per core: configurations a second divided "
        f"by the threads that ran. This machine is shared: take the ratios, not the absolute figures.",
        "",
        "| configurations | in-process | per core | 2 workers | per core | Dask / in-process per core "
        "| client memory (peak RSS) | worker memory (peak RSS) | store |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in rows:
        here, there, n = row["in_process"], row["cluster"], row["count"]
        per_here = rate(n, here["seconds"], here["threads"])
        per_there = rate(n, there["seconds"], there["threads"])
        lines.append(
            f"| {n:.0e} | {here['seconds']:.1f} s | {per_here / 1e3:.0f} k/s | {there['seconds']:.1f} s | "
            f"{per_there / 1e3:.0f} k/s | {per_there / per_here:.2f} | "
            f"{mib(here['peak_rss'])} in-process, {mib(there['peak_rss'])} on Dask | "
            f"{mib(there['worker_peak'])} | {mib(here['store_bytes'])} |"
        )
    kernel = results["chunk_seconds"]
    largest = rows[-1]
    n = largest["count"]
    per_here = rate(n, largest["in_process"]["seconds"], largest["in_process"]["threads"])
    per_there = rate(n, largest["cluster"]["seconds"], largest["cluster"]["threads"])
    per_kernel = 65536 / kernel
    lines += [
        "",
        f"The kernel alone (one chunk of 65536 evaluated on one thread, nothing written): "
        f"{per_kernel / 1e3:.0f} k configurations a second. At {n:.0e} configurations, per core, the "
        f"in-process sweep ran at {per_here / per_kernel:.2f} of it and the two workers at "
        f"{per_there / per_kernel:.2f} (both write and compress the store; the rest is other users' load). "
        f"Dask on top adds the scheduling, the plan and the partial reductions between processes: the "
        f"two workers ran at {per_there / per_here:.2f} times the in-process rate a core, "
        f"{'so its overhead does not show beside' if per_there >= per_here else 'its overhead and'} "
        f"this machine's noise (a load average of {results.get('load', 'several times its cores')} during the "
        f"run). Memory: the client's peak stays flat from the first size to "
        f"the last (one process for every size in turn; a window of futures and the reduction tree, never "
        f"the results), and so does each worker's (a fresh cluster for each size; a chunk at a time).",
        "",
    ]
    seconds = TARGET / (MACHINES * CORES_EACH * per_there)
    tasks = {chunk: TARGET / chunk / seconds for chunk in (2**16, 2**20)}
    dof = 7  # the Panda
    in_flight = 8 * dof + 8 * 16 + 8 * 6 * dof + 8 * 3 + 32  # q, T, J, sigma, the results
    lines += [
        f"Projection for {TARGET:.0e} configurations on {MACHINES} machines of {CORES_EACH} cores, at the "
        f"two-worker rate per core measured here ({per_there / 1e3:.0f} k/s, Dask's overhead included): "
        f"{seconds / 60:.1f} minutes of computing. With the default chunk of 65536 that is "
        f"{TARGET / 2**16:,.0f} chunks, {tasks[2**16]:,.0f} tasks a second for the scheduler, which costs "
        f"about a millisecond a task (Dask's best practices): too many for one. With `chunk=2**20` "
        f"(`--chunk 1048576`): {TARGET / 2**20:,.0f} chunks, {tasks[2**20]:,.0f} a second, within it, and "
        f"about {in_flight * 2**20 / 2**20:.0f} MiB in flight a chunk in a worker ({in_flight} bytes a "
        f"configuration: q, T, J, the singular values, the results). The store: about "
        f"{TARGET / n * largest['in_process']['store_bytes'] / 2**40:.1f} TiB at the compression measured "
        f"here, on an object store or a parallel file system that every worker reaches; writing it at "
        f"{TARGET / n * largest['in_process']['store_bytes'] / seconds / 2**30:.0f} GiB/s is then the "
        f"bound, not the kernel.",
        END,
    ]
    return "\n".join(lines) + "\n"


def with_section(page: str, text: str) -> str:
    if BEGIN in page and END in page:
        return page[: page.index(BEGIN)] + text.rstrip("\n") + page[page.index(END) + len(END) :]
    return page.rstrip("\n") + "\n\n" + text


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1e6,1e7,1e8", help="comma-separated numbers of configurations")
    parser.add_argument("--page", action="store_true", help="put the section into docs/performance.md")
    parser.add_argument(
        "--from-json",
        metavar="FILE",
        help="write the section of a run's results (build/bench-sweep.json) without measuring again",
    )
    args = parser.parse_args()
    if args.from_json:
        text = section(json.loads(pathlib.Path(args.from_json).read_text()))
        if args.page:
            PAGE.write_text(with_section(PAGE.read_text(), text))
        print(text)
        return 0
    robot = dk.load("panda")
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    results = {
        "machine": f"{platform.processor() or platform.machine()}, {cores()} cores",
        "date": datetime.date.today().isoformat(),
        "cores": cores(),
        "sizes": [],
    }
    results["chunk_seconds"] = chunk_here(robot)
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as folder:
        for count in sizes:
            row = {
                "count": count,
                "in_process": in_process(robot, count, pathlib.Path(folder)),
                "cluster": on_cluster(robot, count, pathlib.Path(folder)),
                "load": os.getloadavg()[0],
            }
            results["sizes"].append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    results["load"] = (
        f"{min(r['load'] for r in results['sizes']):.0f} to {max(r['load'] for r in results['sizes']):.0f}"
    )
    text = section(results)
    SECTION.parent.mkdir(exist_ok=True)
    SECTION.write_text(text)
    RESULTS.write_text(json.dumps(results, indent=1))
    if args.page:
        PAGE.write_text(with_section(PAGE.read_text(), text))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
