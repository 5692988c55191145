"""Runs the benchmarks side by side and writes docs/performance.md with its plots.

    python bench/report.py --cpp build/bench/diffkin_bench --python .venv-peers/bin/python
    python bench/report.py --octave-only        (make bench-octave: that section alone)

`make bench` builds what this needs and calls it. The C++ binary times diffkin, Pinocchio
and KDL in one process (Google Benchmark, medians of repetitions); bench/python/bench.py
times the Python APIs in one process. The page reports each time and its ratio to
Pinocchio's, with the machine and the versions.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import pathlib
import platform
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
IMAGES = DOCS / "img"


BATCH_SIZES = (8, 64, 512, 4096, 32768, 262144)
# The targets of the batched kernel at every SIMD level, as ratios to Pinocchio's time for one
# configuration (FK + hybrid Jacobian) of the same robot in the same run: UR5, one thread, 512
# and 4096 configurations.
TARGET_J_ONLY = 0.06
TARGET_J_AND_T = 0.08
TARGET_PANDA_SLACK = 1.10  # the Panda's ratios within 10% of the UR5's
TARGET_FLOOR = 1.5  # 262144 configurations on all cores, over the memory floor
TARGET_SMALL = 1.1  # batches of 1 to 3 over the single call
TARGET_NATIVE = 1.05  # the dispatched build over a -march=native one
NATIVE_FILTER = r"^(single/hybrid/ur5/diffkin/{level}|batch/(jacobian-only|hybrid)/ur5/diffkin/{level}/threads:1/(512|4096)/real_time)$"


def run_cpp(binary: str, benchmark_filter: str | None = None, repetitions: int = 5) -> dict:
    """Medians of every C++ benchmark: per configuration for batches (ns), per call otherwise,
    in wall time (`name`) and in the processor time of the calling thread (`cpu:name`), which
    other work on a shared machine inflates far less. Also the binary's context."""
    command = [
        binary,
        "--benchmark_format=json",
        f"--benchmark_repetitions={repetitions}",
        "--benchmark_report_aggregates_only=true",
        "--benchmark_min_time=0.2s",
    ]
    if benchmark_filter:
        command.append(f"--benchmark_filter={benchmark_filter}")
    out = subprocess.run(command, capture_output=True, text=True, check=True)
    report = json.loads(out.stdout)
    context = report["context"]
    times: dict = {
        "stream_threshold_bytes": float(context.get("stream_threshold_bytes", 0)),
        "simd_levels": context.get("simd_levels", "").split(", "),
        "threads": int(context.get("threads", 1)),
    }
    for entry in report["benchmarks"]:
        if entry.get("aggregate_name") != "median":
            continue
        name = entry["run_name"].removesuffix("/real_time")
        unit = {"ns": 1, "us": 1e3, "ms": 1e6}[entry["time_unit"]]
        per = float(name.rsplit("/", 1)[1]) if name.startswith(("batch/", "memory/")) else 1.0
        times[name] = entry["real_time"] * unit / per
        times["cpu:" + name] = entry["cpu_time"] * unit / per
    return times


def run_native(dispatched: str, native: str, level: str, rounds: int = 3) -> dict[str, tuple[float, float]]:
    """The UR5's single call and one-thread batches at `level` from the dispatched binary and
    the -march=native one, run alternately `rounds` times: each name's median processor time
    in each, (dispatched, native)."""
    pattern = NATIVE_FILTER.format(level=level)
    runs: dict[str, list[list[float]]] = {}
    for _ in range(rounds):
        for k, binary in enumerate((dispatched, native)):
            for name, value in run_cpp(binary, pattern, repetitions=3).items():
                if name.startswith("cpu:"):
                    runs.setdefault(name[4:], [[], []])[k].append(value)
    median = lambda values: sorted(values)[len(values) // 2] if values else None  # noqa: E731
    return {name: (median(a), median(b)) for name, (a, b) in runs.items()}


def run_java(jar: pathlib.Path) -> dict[str, float] | None:
    """JMH's time (ns/op) and allocation (B/op) of one UR5 hybrid Jacobian, if the jar exists."""
    if not jar.exists():
        return None
    result = ROOT / "build" / "jmh.json"
    subprocess.run(
        [
            "java",
            "-jar",
            str(jar),
            "-f",
            "2",
            "-wi",
            "3",
            "-i",
            "5",
            "-w",
            "1s",
            "-r",
            "1s",
            "-prof",
            "gc",
            "-rf",
            "json",
            "-rff",
            str(result),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    entry = json.loads(result.read_text())[0]
    return {
        "ns": entry["primaryMetric"]["score"],
        "error": entry["primaryMetric"]["scoreError"],
        "bytes": entry["secondaryMetrics"]["gc.alloc.rate.norm"]["score"],
    }


OCTAVE_SECTION = "## MATLAB and GNU Octave"


def run_octave() -> dict | None:
    """bench/octave/bench.m's times (s) in GNU Octave, or None without octave-cli."""
    if not shutil.which("octave-cli"):
        return None
    done = subprocess.run(
        [
            "octave-cli",
            "--no-history",
            "--quiet",
            "-p",
            str(ROOT / "matlab"),
            "-p",
            str(ROOT / "build" / "octave"),
            str(ROOT / "bench" / "octave" / "bench.m"),
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def python_ur5() -> dict[str, float]:
    """diffkin's Python call on the robot of bench/octave/bench.m, timed as bench/python/bench.py
    times it: the hybrid Jacobian of q = linspace(0.2, -0.6, 6), and a batch of 1000 (s)."""
    sys.path.insert(0, str(ROOT / "bench" / "python"))
    import diffkin as dk
    import numpy as np

    import bench as python_bench  # noqa: E402 (bench/python/bench.py, for its timing)

    robot = dk.load(python_bench.URDF / "ur5.urdf", base="base_link", tip="tool0")
    q = np.linspace(0.2, -0.6, robot.dof)
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (1000, robot.dof))
    return {
        "single": python_bench.per_call(lambda: robot.jacobian(q, "hybrid")),
        "batch": python_bench.per_call(lambda: robot.jacobian(Q, "hybrid"), budget=0.3, repeats=5) / 1000,
    }


def octave_section(octave: dict | None, python: dict[str, float]) -> list[str]:
    """The MATLAB/Octave section: the package's UR5 calls beside diffkin's Python call."""
    lines = [
        OCTAVE_SECTION,
        "",
        "`bench/octave/bench.m` in GNU Octave (`octave-cli`) on the UR5 URDF (`base_link` to `tool0`): the "
        "hybrid Jacobian of one configuration per call, and per configuration for a batch of 1000, beside "
        'diffkin\'s Python call of the same robot (`robot.jacobian(q, "hybrid")`) in the same run. The '
        "M path is the package's own code (`robot.withBackend('m')`, and `diffkin.chain.jacobian(chain, q, "
        "...)`, the fixed-size function of MATLAB Function blocks, without the method call); the compiled "
        "path calls the C++ library through `diffkin_mex` (`robot.jacobian` on a compiled robot, and the "
        "handle of `robot.jacobianFunction('hybrid')`, which skips Octave's method call and property "
        "reads, and the compiled file's own call, which also skips the handle's). Targets: a compiled call "
        "under 10 us, a pure-M batch under 10 us a configuration.",
        "",
    ]
    if not octave:
        return lines + ["Not measured: `octave-cli` is missing (`scripts/setup octave`)."]
    lines += [
        f"Octave {octave['octave']}.",
        "",
        "| call | path | Octave | Python | Octave / Python |",
        "|---|---|---|---|---|",
    ]
    rows = [
        ("`robot.jacobian(q, 'hybrid')`", "M", "single_m", "single"),
        ("`diffkin.chain.jacobian(chain, q, 'hybrid', 'wv')`", "M", "single_chain", "single"),
        ("`robot.jacobian(q, 'hybrid')`", "compiled", "single_compiled", "single"),
        ("`J = robot.jacobianFunction('hybrid'); J(q)`", "compiled", "single_function", "single"),
        ("`diffkin_mex('jacobian', robot.compiledId(), q, 'hybrid', 'wv')`", "compiled", "single_raw", "single"),
        ("`robot.jacobian(Q, 'hybrid')`, 1000 configurations, per configuration", "M", "batch1000_m", "batch"),
        (
            "`robot.jacobian(Q, 'hybrid')`, 1000 configurations, per configuration",
            "compiled",
            "batch1000_compiled",
            "batch",
        ),
    ]
    for call, path, key, reference in rows:
        mine, theirs = octave[key] * 1e9, python[reference] * 1e9
        lines.append(f"| {call} | {path} | {ns(mine)} | {ns(theirs)} | {ratio(mine, theirs, 1)} |")
    lines += [
        "",
        f"Octave's interpreter sets the single calls' times: in this run a method call that returns a property "
        f"(`robot.chain()`) took {ns(octave['method_call'] * 1e9)} and a property read (`robot.Dof`) "
        f"{ns(octave['property_read'] * 1e9)}, which `robot.jacobian` pays before the compiled file starts, "
        "and the M walk is about 25 statements of small-array arithmetic. The M batch walks the chain once "
        "for all configurations, element-wise on 3N-by-4 stacked poses; the compiled batch is the C++ "
        "`jacobian_batch` (SIMD across configurations, threads across cores).",
    ]
    return lines


def octave_only() -> int:
    """Measures the Octave section alone, with this Python's diffkin, and puts it into docs/performance.md."""
    octave = run_octave()
    section = octave_section(octave, python_ur5())
    section.insert(2, f"Measured on {machine()}, {datetime.date.today().isoformat()} (`make bench-octave`).")
    section.insert(3, "")
    path = DOCS / "performance.md"
    text = path.read_text()
    start = text.find(OCTAVE_SECTION)
    end = text.find("\n## ", start + 1) if start >= 0 else -1
    body = "\n".join(section) + "\n"
    text = (
        text.rstrip("\n") + "\n\n" + body if start < 0 else text[:start] + body + (text[end + 1 :] if end >= 0 else "")
    )
    path.write_text(text)
    print(body)
    return 0


def machine() -> str:
    model = "unknown processor"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0]
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}; load average {load:.2f} at the start"


def versions(python_results: dict) -> str:
    def dpkg(package: str) -> str:
        done = subprocess.run(["dpkg-query", "-W", "-f=${Version}", package], capture_output=True, text=True)
        return done.stdout or "?"

    gxx = subprocess.run(["g++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    parts = [f"{name} {version}" for name, version in python_results["versions"].items()]
    parts += [f"KDL {dpkg('liborocos-kdl-dev')}", f"Google Benchmark {dpkg('libbenchmark-dev')}", gxx]
    return ", ".join(parts)


def ratio(a: float | None, b: float | None, digits: int = 2) -> str:
    return f"{a / b:.{digits}f}" if a and b else "n/a"


def ns(value: float | None) -> str:
    if value is None:
        return "n/a"
    return f"{value:.0f} ns" if value < 1e4 else f"{value / 1e3:.1f} us"


def plots(cpp: dict[str, float], python_results: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    IMAGES.mkdir(exist_ok=True)
    dofs = [6, 12, 25, 50, 100]
    figure, axes = plt.subplots(figsize=(6, 4))
    for peer, style in (("diffkin", "o-"), ("pinocchio", "s--"), ("kdl", "^:")):
        times = [cpp.get(f"single/hybrid/chain{n}/{peer}") for n in dofs]
        axes.plot(dofs, [t / n for t, n in zip(times, dofs)], style, label=peer)
    axes.set_xlabel("joints")
    axes.set_ylabel("FK + hybrid Jacobian, ns per joint")
    axes.set_yscale("log")
    axes.legend()
    axes.set_title("Time per joint against chain length (C++)")
    figure.tight_layout()
    figure.savefig(IMAGES / "performance-dof.png", dpi=120)
    figure, axes = plt.subplots(figsize=(6, 4))
    sizes = list(BATCH_SIZES)
    best = cpp["simd_levels"][-1]
    for threads in ("1", "all"):
        axes.plot(
            sizes,
            [cpp.get(f"batch/hybrid/ur5/diffkin/{best}/threads:{threads}/{N}") for N in sizes],
            "o-",
            label=f"C++ ({best}), threads: {threads}",
        )
    floor_sizes = [N for N in sizes if cpp.get(f"memory/hybrid/ur5/threads:all/{N}")]
    axes.plot(
        floor_sizes,
        [cpp[f"memory/hybrid/ur5/threads:all/{N}"] for N in floor_sizes],
        "x",
        label="writing the results alone, all cores",
    )
    python_batch = python_results["batch"]["ur5"]
    axes.plot(
        [1000, 10000, 100000],
        [python_batch[f"diffkin/{N}"] * 1e9 for N in (1000, 10000, 100000)],
        "s--",
        label="Python",
    )
    axes.axhline(cpp["single/hybrid/ur5/diffkin"], color="grey", linestyle=":", label="one configuration, C++")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("configurations in the batch")
    axes.set_ylabel("ns per configuration")
    axes.legend()
    axes.set_title("UR5 FK + hybrid Jacobian in batches")
    figure.tight_layout()
    figure.savefig(IMAGES / "performance-batch.png", dpi=120)


def batch_section(cpp: dict, native: dict[str, tuple[float, float]] | None) -> list[str]:
    """The batched kernel at every SIMD level this processor runs, against the targets."""
    levels = cpp["simd_levels"]
    best = levels[-1]
    cores = os.cpu_count() or 1
    pinocchio = {robot: cpp.get(f"cpu:single/hybrid/{robot}/pinocchio") for robot in ("ur5", "panda")}

    def cell(time: float | None, reference: float | None, target: float | None = None) -> str:
        if not time:
            return "n/a"
        if not reference:
            return ns(time)
        mark = "" if target is None else (" ✓" if time / reference <= target else " ✗")
        return f"{ns(time)} ({time / reference:.3f}{mark})"

    lines = [
        "### Batches",
        "",
        "`Robot::jacobian_batch`: FK and the Jacobians of N configurations, SIMD across configurations and "
        "threads across the cores of a kept pool (`ThreadPool`). One build carries every SIMD level of the "
        "kernel and runs the best one the processor has (spec/CONVENTIONS.md §14); each level is measured "
        f"here: {', '.join(levels)} on this processor ({processor()}), `{best}` the default. The walk (this one "
        "and the single path's) takes each link in the modified DH form Tx(a) Rx(alpha), joint frames moved "
        "along their axes to the common normals, tests one word of step bits a link, is compiled with its "
        "loops unrolled for chains of 6 and 7 joints, and register transposes turn each pack of results into "
        "whole rows of the row-major output. Each result equals the single path's to 1e-12 at every level "
        "(tests/test_batch.cpp, tests/test_simd.cpp).",
        "",
        "One-thread times are the calling thread's processor time per configuration (Google Benchmark's CPU "
        "time), which the other work of these shared machines inflates far less than the wall time; the ratio "
        "in brackets is over Pinocchio's processor time for one configuration of the same robot (FK + hybrid "
        "Jacobian, `computeFrameJacobian`) in this run. Targets, at every level: the UR5's Jacobians alone "
        f"at most {TARGET_J_ONLY} of Pinocchio's one configuration, with the poses at most {TARGET_J_AND_T}, "
        f"the Panda's within {round((TARGET_PANDA_SLACK - 1) * 100)}% of the UR5's ratios (✓ met, ✗ not).",
        "",
        "| level | robot | J only, 512 | J only, 4096 | J and T, 512 | J and T, 4096 |",
        "|---|---|---|---|---|---|",
    ]
    for level in levels:
        for robot in ("ur5", "panda"):
            cells = []
            for kind, target in (("jacobian-only", TARGET_J_ONLY), ("hybrid", TARGET_J_AND_T)):
                for N in (512, 4096):
                    time = cpp.get(f"cpu:batch/{kind}/{robot}/diffkin/{level}/threads:1/{N}")
                    if robot == "panda":
                        ur5 = cpp.get(f"cpu:batch/{kind}/ur5/diffkin/{level}/threads:1/{N}")
                        target = ur5 / pinocchio["ur5"] * TARGET_PANDA_SLACK if ur5 and pinocchio["ur5"] else None
                    cells.append(cell(time, pinocchio[robot], target))
            lines.append(f"| {level} | {robot} | " + " | ".join(cells) + " |")
    lines += [
        "",
        f"The UR5 at the default level (`{best}`) from 8 to 262144 configurations: one thread (processor "
        "time), all threads (wall time; a thread takes part for every 256 configurations), and the time that "
        "writing the same bytes with non-temporal stores and nothing else takes on all threads (`memory/...`, "
        f"the floor of results past the caches; target at 262144: at most {TARGET_FLOOR} times the floor).",
        "",
        "| output | configurations | 1 thread | all threads, wall | memory floor, all threads | over the floor |",
        "|---|---|---|---|---|---|",
    ]
    for kind, label in (("hybrid", "J and T"), ("jacobian-only", "J only")):
        for N in BATCH_SIZES:
            one = cpp.get(f"cpu:batch/{kind}/ur5/diffkin/{best}/threads:1/{N}")
            wall = cpp.get(f"batch/{kind}/ur5/diffkin/{best}/threads:all/{N}")
            floor = cpp.get(f"memory/{kind}/ur5/threads:all/{N}")
            over = ""
            if floor and wall:
                over = f"{wall / floor:.2f}" + ((" ✓" if wall / floor <= TARGET_FLOOR else " ✗") if N == 262144 else "")
            lines.append(f"| {label} | {N} | {ns(one)} | {ns(wall)} | {ns(floor) if floor else ''} | {over} |")
    lines += [
        "",
        '"J and T" writes the Jacobians and the poses (`jacobian_batch(Q, N, frame, J, T)`), "J only" '
        "the Jacobians, as Python's `robot.jacobian(Q)` does. Results of more than a quarter of the L3 cache, "
        f"at most 8 MiB ({cpp['stream_threshold_bytes'] / 2**20:.0f} MiB here; `DIFFKIN_STREAM_BYTES` sets "
        "another; UR5: 416 bytes a configuration with T, 288 without), are written with non-temporal stores, "
        "whole cache lines at a time.",
        "",
        f"Two threads against one (`{best}`, wall time): the efficiency is the one-thread time over twice the "
        "two-thread time (1 is perfect).",
    ]
    if cores >= 2:
        lines += [
            "",
            "| output | configurations | 1 thread, wall | 2 threads, wall | efficiency |",
            "|---|---|---|---|---|",
        ]
        for kind, label in (("hybrid", "J and T"), ("jacobian-only", "J only")):
            for N in (512, 4096):
                one = cpp.get(f"batch/{kind}/ur5/diffkin/{best}/threads:1/{N}")
                two = cpp.get(f"batch/{kind}/ur5/diffkin/{best}/threads:all/{N}")
                lines.append(
                    f"| {label} | {N} | {ns(one)} | {ns(two)} | {ratio(one, 2 * two) if one and two else 'n/a'} |"
                )
    lines += [
        "",
        f"Batches of 1 to 3 configurations (J only, one thread) over the single call at the same level "
        f"(target: at most {TARGET_SMALL}):",
        "",
        "| level | single call | 1 | 2 | 3 |",
        "|---|---|---|---|---|",
    ]
    for level in levels:
        single = cpp.get(f"cpu:single/hybrid/ur5/diffkin/{level}")
        cells = [
            cell(cpp.get(f"cpu:batch/jacobian-only/ur5/diffkin/{level}/threads:1/{N}"), single, TARGET_SMALL)
            for N in (1, 2, 3)
        ]
        lines.append(f"| {level} | {ns(single)} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "The other cases, J and T, one thread, the ratio over Pinocchio's one configuration of the same robot "
        f"and Jacobian (`{best}`):",
        "",
        "| robot | Jacobian | 512 | 4096 | 32768 |",
        "|---|---|---|---|---|",
    ]
    for robot, frame in (("ur5", "space"), ("panda", "hybrid"), ("panda", "space")):
        reference = cpp.get(f"cpu:single/{frame}/{robot}/pinocchio")
        cells = [
            cell(cpp.get(f"cpu:batch/{frame}/{robot}/diffkin/{best}/threads:1/{N}"), reference)
            for N in (512, 4096, 32768)
        ]
        lines.append(f"| {robot} | {frame} | " + " | ".join(cells) + " |")
    if native:
        lines += [
            "",
            f"The dispatched build (every level, the best chosen at run time) against one compiled with "
            f"`-march=native` and `DIFFKIN_SIMD_DISPATCH=0` (this processor's level alone, the direct path), at "
            f"`{best}`, the two binaries run in turn three times, medians of processor time (target: at most "
            f"{TARGET_NATIVE}):",
            "",
            "| benchmark | dispatched | -march=native | dispatched / native |",
            "|---|---|---|---|",
        ]
        for name, (dispatched, direct) in sorted(native.items()):
            mark = " ✓" if dispatched and direct and dispatched / direct <= TARGET_NATIVE else " ✗"
            lines.append(f"| `{name}` | {ns(dispatched)} | {ns(direct)} | {ratio(dispatched, direct, 3)}{mark} |")
    return lines


def processor() -> str:
    for line in (
        pathlib.Path("/proc/cpuinfo").read_text().splitlines() if pathlib.Path("/proc/cpuinfo").exists() else []
    ):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown processor"


# The C++ sections come one block per processor, each between these markers, so that a run on
# another processor (an AVX2-only one, an AVX-512 one) adds its own block and keeps the others.
CPP_BEGIN, CPP_END = "<!-- cpp: {} -->", "<!-- end cpp: {} -->"
PLOTS = [
    "![time per joint against the number of joints](img/performance-dof.png)",
    "",
    "![time per configuration against the batch size](img/performance-batch.png)",
]


def cpp_block(cpp: dict, native: dict[str, tuple[float, float]] | None, note: str) -> list[str]:
    """This processor's C++ block: one configuration, chains of 6 to 100 joints, batches."""
    name = processor()
    lines = [
        CPP_BEGIN.format(name),
        f"## C++ on {name} ({', '.join(cpp['simd_levels'])})",
        "",
        note,
        "",
        "### One configuration: FK plus the Jacobian",
        "",
        "The UR5 and Franka Panda from example-robot-data's URDFs (the Panda's finger joints locked in "
        "Pinocchio's model). diffkin's `jacobian()` computes the end-effector pose with the Jacobian; "
        "Pinocchio's `computeFrameJacobian` and KDL's `ChainFkSolverPos_recursive` + `ChainJntToJacSolver` "
        "likewise; times are the calling thread's processor time per call, diffkin at its default SIMD level "
        f"(`{cpp['simd_levels'][-1]}`). Target: at most 0.5 of Pinocchio's time.",
        "",
        "| robot | Jacobian | diffkin | Pinocchio | KDL | diffkin / Pinocchio |",
        "|---|---|---|---|---|---|",
    ]
    for robot in ("ur5", "panda"):
        for frame in ("hybrid", "space"):
            d, p, k = (cpp.get(f"cpu:single/{frame}/{robot}/{peer}") for peer in ("diffkin", "pinocchio", "kdl"))
            lines.append(
                f"| {robot} | {frame} | {ns(d)} | {ns(p)} | {ns(k) if frame == 'hybrid' else 'n/a'} | {ratio(d, p)} |"
            )
        d, p = cpp.get(f"cpu:single/fk/{robot}/diffkin"), cpp.get(f"cpu:single/fk/{robot}/pinocchio")
        lines.append(f"| {robot} | FK only | {ns(d)} | {ns(p)} | | {ratio(d, p)} |")
    lines += [
        "",
        "### Chains of 6 to 100 joints",
        "",
        "Seeded random chains of revolute joints (the same chain for every library). The time per joint "
        "stays about constant: the cost is linear in the number of joints.",
        "",
        "| joints | diffkin | per joint | Pinocchio | KDL | diffkin / Pinocchio |",
        "|---|---|---|---|---|---|",
    ]
    for n in (6, 12, 25, 50, 100):
        d, p, k = (cpp.get(f"cpu:single/hybrid/chain{n}/{peer}") for peer in ("diffkin", "pinocchio", "kdl"))
        lines.append(f"| {n} | {ns(d)} | {d / n:.1f} ns | {ns(p)} | {ns(k)} | {ratio(d, p)} |")
    lines += [""] + batch_section(cpp, native) + ["", CPP_END.format(name)]
    return lines


def cpp_blocks(page_text: str) -> list[tuple[str, str]]:
    """The page's C++ blocks in order, as (processor, text with its markers)."""
    blocks, at = [], 0
    head = CPP_BEGIN.split("{}")[0]
    while (start := page_text.find(head, at)) >= 0:
        name = page_text[start + len(head) : page_text.index(" -->", start)]
        end = page_text.index(CPP_END.format(name), start) + len(CPP_END.format(name))
        blocks.append((name, page_text[start:end]))
        at = end
    return blocks


def with_cpp_block(page_text: str, block: list[str]) -> str:
    """The page with this processor's C++ block put in place of its earlier one, or after the
    other processors' blocks; the others stay as they are."""
    name, text = processor(), "\n".join(block)
    blocks = cpp_blocks(page_text)
    if not blocks:
        raise SystemExit("report.py: docs/performance.md has no C++ block to put this run beside")
    for other, old in blocks:
        if other == name:
            return page_text.replace(old, text)
    last = blocks[-1][1]
    return page_text.replace(last, last + "\n\n" + text)


def page(
    cpp: dict,
    python_results: dict,
    java: dict[str, float] | None,
    command: str,
    old_page: str,
    octave: dict | None = None,
    native: dict[str, tuple[float, float]] | None = None,
) -> str:
    """The whole page from a run of every benchmark, keeping the C++ blocks of other processors
    from `old_page`."""
    lines = [
        "# Performance",
        "",
        "Measured side by side with the peers, in one run on one machine; the ratio is diffkin's time over "
        "Pinocchio's (smaller is faster). These are 2-core machines shared with other work, so absolute "
        "times drift between runs; the ratios, taken in the same process, are what to compare.",
        "",
        f"- Machine: {machine()}",
        f"- Versions: {versions(python_results)}",
        f"- Date: {datetime.date.today().isoformat()}",
        f"- Command: `{command}` (`make bench`)",
        "",
    ]
    note = (
        f"From `make bench` ({datetime.date.today().isoformat()}), the run named at the top of the page, "
        "which also drew the plots below."
    )
    kept = [text for name, text in cpp_blocks(old_page) if name != processor()]
    lines += ["\n\n".join(kept + ["\n".join(cpp_block(cpp, native, note))]), ""] + PLOTS
    lines += [
        "",
        "## Python",
        "",
        '`robot.jacobian(q, "hybrid")` against Pinocchio\'s `computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)`, '
        "roboticstoolbox's `ETS.jacob0` and modern_robotics' `FKinSpace` + `JacobianSpace`, one configuration "
        "per call, in one process. Target: at most Pinocchio's time.",
        "",
        "| robot | diffkin | Pinocchio | roboticstoolbox | modern_robotics | diffkin / Pinocchio |",
        "|---|---|---|---|---|---|",
    ]
    for robot, times in python_results["single"].items():
        t = {peer: value * 1e9 for peer, value in times.items()}
        lines.append(
            f"| {robot} | {ns(t['diffkin'])} | {ns(t['pinocchio'])} | {ns(t['roboticstoolbox'])} | "
            f"{ns(t['modern_robotics'])} | {ratio(t['diffkin'], t['pinocchio'])} |"
        )
    lines += [
        "",
        "Batches: `robot.jacobian(Q)` for Q of shape (N, n), the GIL released, a new result array each "
        "call, and `robot.jacobian(Q, out=J)` into one kept array, against the C++ batch (target: at most "
        "twice the C++ time per configuration).",
        "",
        "| robot | N | Python, per configuration | with `out=` | C++ (J only, all cores, 32768) | Python / C++ "
        "| with `out=` / C++ |",
        "|---|---|---|---|---|---|---|",
    ]
    for robot, batch in python_results["batch"].items():
        cpp_batch = cpp.get(f"batch/jacobian-only/{robot}/diffkin/{cpp['simd_levels'][-1]}/threads:all/32768")
        for N in (1000, 10000, 100000):
            value, kept = batch[f"diffkin/{N}"] * 1e9, batch[f"diffkin-out/{N}"] * 1e9
            lines.append(
                f"| {robot} | {N} | {ns(value)} | {ns(kept)} | {ns(cpp_batch)} | {ratio(value, cpp_batch)} | "
                f"{ratio(kept, cpp_batch)} |"
            )
        pk = batch.get("pytorch_kinematics/1000")
        mine = batch["diffkin/1000"] * 1e9
        lines.append(
            f"| {robot} | pytorch_kinematics (CPU, float64), 1000 | "
            f"{ns(pk * 1e9) if pk else 'not installed'} | | | diffkin / pytorch_kinematics: "
            f"{ratio(mine, pk * 1e9, 3) if pk else 'n/a'} | |"
        )
    lines += [
        "",
        "A new result array of more than 32 MiB (glibc's largest threshold for taking memory straight "
        "from the system) comes as fresh pages, which the system clears at first touch, at each call: that "
        "is the cost of the new array where the two Python columns part (the Panda's 100000 Jacobians are "
        "33.6 MB). `out=` keeps one array.",
        "",
        "pytorch_kinematics reads a URDF's `rpy` angles as float32 (its `urdf.py`) whatever the chain's "
        "dtype, so its float64 Jacobians differ from diffkin's, Pinocchio's and roboticstoolbox's by about "
        "2e-8; the benchmark checks it to 1e-7, the other peers to 1e-9.",
    ]
    lines += [
        "",
        "## Java",
        "",
        "JMH (`java/bench`, `-prof gc`, two forks) on one hybrid Jacobian of the standard-DH UR5 "
        "(models/ur5.json), against the C++ time of the same robot in the same run "
        "(`single/hybrid/ur5-dh`). Targets: at most 1.5 times the C++ time, about 0 B/op.",
        "",
    ]
    if java:
        cpp_ur5 = cpp.get("single/hybrid/ur5-dh/diffkin")
        lines += [
            "| Java | allocation | C++ | Java / C++ |",
            "|---|---|---|---|",
            f"| {java['ns']:.0f} ± {java['error']:.0f} ns | {java['bytes']:.3f} B/op | {ns(cpp_ur5)} | "
            f"{ratio(java['ns'], cpp_ur5)} |",
        ]
    else:
        lines.append("Not measured: the JMH jar is missing (`cd java && mvn -q -f bench/pom.xml package`).")
    python_single = python_results["single"]["ur5"]["diffkin"]
    lines += [""] + octave_section(
        octave, {"single": python_single, "batch": python_results["batch"]["ur5"]["diffkin/1000"]}
    )
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------------------
# Inverse kinematics (make bench-ik): bench/ik/ik_bench.cpp (diffkin and KDL in C++) and
# bench/ik/peers.py (diffkin from Python, roboticstoolbox, TRAC-IK) on the same targets.

IK_TITLE = "## Inverse kinematics"
IK_PEERS = ("KDL LMA", "KDL NR_JL", "roboticstoolbox ikine_LM", "roboticstoolbox ik_LM", "TRAC-IK (Speed, 50 ms)")


def run_ik(binary: str) -> dict:
    """Writes the targets, runs both sides on them and merges their results."""
    build = ROOT / "build"
    build.mkdir(exist_ok=True)
    peers = ROOT / "bench" / "ik" / "peers.py"
    targets, cpp, python = build / "ik-targets.json", build / "ik-cpp.json", build / "ik-python.json"
    subprocess.run([sys.executable, str(peers), "targets", str(targets)], check=True)
    subprocess.run([binary, str(targets), str(cpp)], check=True)
    subprocess.run([sys.executable, str(peers), "run", str(targets), str(python)], check=True)
    python_results = json.loads(python.read_text())
    merged = {(r["robot"], r["start"]): r["solvers"] for r in json.loads(cpp.read_text())}
    for r in python_results["results"]:
        merged[(r["robot"], r["start"])] += r["solvers"]
    count = len(json.loads(targets.read_text())["robots"][0]["targets"])
    return {
        "versions": python_results["versions"],
        "count": count,
        "results": [{"robot": robot, "start": start, "solvers": solvers} for (robot, start), solvers in merged.items()],
    }


def us(seconds: float) -> str:
    return f"{seconds * 1e6:.1f} us" if seconds < 1e-3 else f"{seconds * 1e3:.2f} ms"


def ik_section(ik: dict) -> str:
    versions = ", ".join(f"{name} {version}" for name, version in ik["versions"].items() if version)
    kdl = subprocess.run(
        ["dpkg-query", "-W", "-f=${Version}", "liborocos-kdl-dev"], capture_output=True, text=True
    ).stdout
    lines = [
        IK_TITLE,
        "",
        f"{ik['count']:,} reachable targets a robot, the same for every solver: FK of configurations drawn "
        "uniformly within the joint limits (the UR5's and the Panda's URDFs, the iiwa 14 with KUKA's axis "
        "limits), solved from one fixed random start and from the nominal start (the middle of the limits; "
        "for the UR5 its stretched, singular zero). Every answer is judged by diffkin's FK: a success is the "
        'pose within 1e-5 m and 1e-5 rad with q within the limits; "pose reached" counts the pose alone '
        "(KDL's LMA knows no limits). Each solver is asked for about 1e-6: diffkin's tolerances 1e-6 m and "
        "1e-6 rad with up to 100 restarts; LMA with unit weights and E < 1e-12; NR_JL eps 1e-6 and 100 "
        "iterations; roboticstoolbox tol 1e-12 on its E = e^T e / 2 (its defaults: 30 iterations, 100 "
        "searches); TRAC-IK eps 1e-6 and 50 ms (its default is 5 ms of wall time, a fraction of that in CPU "
        "time on a loaded machine). Each solve is timed alone, in CPU time of the process (every thread: "
        "TRAC-IK runs two), because these machines are shared and their wall time measures the other work "
        "too; the wall-time mean is the last but one column. The C++ solvers are called from C++ (diffkin "
        "compiled there for the x86-64 baseline, as Debian's KDL is, whose library would otherwise run "
        "diffkin's -march=native instances of Eigen's templates), the Python ones through their Python calls "
        "(diffkin's package built with -march=native); the batch is `solve_batch` on all cores, its time "
        "shared out over the targets. The last column is the mean CPU time over the fastest peer's mean for the "
        "same robot and start (target: at most 0.5; success target: 99.5%).",
        "",
        f"- Versions: {versions}, KDL {kdl or '?'}",
        f"- Machine: {machine()}",
        f"- Command: `make bench-ik`, {datetime.date.today().isoformat()}; load "
        f"average {os.getloadavg()[0]:.2f} at the end",
        "",
        "| robot | start | solver | success | pose reached | mean (CPU) | p99 (CPU) | mean (wall) | "
        "mean / fastest peer |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for entry in ik["results"]:
        solvers = entry["solvers"]
        fastest = min(s["mean_s"] for s in solvers if s["solver"] in IK_PEERS)
        for s in solvers:
            lines.append(
                f"| {entry['robot']} | {entry['start']} | {s['solver']} | "
                f"{100 * s['success'] / s['targets']:.2f}% | {100 * s['reached'] / s['targets']:.2f}% | "
                f"{us(s['mean_s'])} | {us(s['p99_s'])} | {us(s['wall_mean_s'])} | "
                f"{s['mean_s'] / fastest:.3f} |"
            )
    lines += [
        "",
        "diffkin restarts an attempt that stalls (its error not down by a tenth in 10 steps) from a "
        'configuration drawn within the limits; "diffkin, no restarts" is its one attempt from the start, '
        "as KDL's solvers make. TRAC-IK runs KDL's NR_JL and an SQP solver in two threads until one succeeds "
        "or its time is up; it reads the URDF's limits as float32 (-2.8973000049591064 for the Panda's -2.8973), so "
        "an answer it puts at a bound can lie 5e-9 rad outside the limits, past the judge's 1e-9: most of the "
        "gap between its success and its poses reached. roboticstoolbox's `ik_LM` is its C++ solver, "
        "`ikine_LM` the Python one.",
    ]
    return "\n".join(lines) + "\n"


def with_ik_section(page_text: str, section: str) -> str:
    """The page with its inverse-kinematics section (up to the next ## heading) replaced or added."""
    start = page_text.find(IK_TITLE + "\n")
    if start < 0:
        return page_text.rstrip("\n") + "\n\n" + section
    end = page_text.find("\n## ", start + len(IK_TITLE))
    return page_text[:start] + section + (page_text[end + 1 :] if end >= 0 else "")


def kept_ik_section() -> str:
    """The page's inverse-kinematics section as make bench-ik last wrote it, for a run without --ik."""
    old = (DOCS / "performance.md").read_text() if (DOCS / "performance.md").exists() else ""
    start = old.find(IK_TITLE + "\n")
    if start < 0:
        return ""
    ends = [i for i in (old.find("\n## ", start + len(IK_TITLE)), old.find("\n<!-- ", start)) if i >= 0]
    return old[start : min(ends) + 1] if ends else old[start:]


def symbolic_section() -> str:
    """The page's section of make bench-symbolic (bench/symbolic.py), kept as it last wrote it."""
    return kept_section("<!-- symbolic: bench/symbolic.py -->", "<!-- end symbolic -->")


def kept_section(begin: str, end: str) -> str:
    """A section of the page that another script writes, kept as it last wrote it."""
    old = (DOCS / "performance.md").read_text() if (DOCS / "performance.md").exists() else ""
    if begin not in old or end not in old:
        return ""
    return "\n" + old[old.index(begin) : old.index(end) + len(end)] + "\n"


def sweep_section() -> str:
    """The page's section of make bench-sweep (bench/sweep.py), kept as it last wrote it."""
    return kept_section("<!-- sweep: bench/sweep.py -->", "<!-- end sweep -->")


def frames_section() -> str:
    """The page's section of make bench-frames (bench/frames.py), kept as it last wrote it."""
    return kept_section("<!-- frames: bench/frames.py -->", "<!-- end frames -->")


def cpp_only(binary: str | None, from_json: str | None) -> int:
    """Measures the C++ benchmarks alone (or reads them from `from_json`) and puts their sections
    in the page, saying that they come from a run of their own."""
    if from_json:
        results = json.loads(pathlib.Path(from_json).read_text())
        cpp, native = results["cpp"], results.get("native")
        load = results.get("load", [None])[0]
    else:
        if not binary:
            sys.exit("report.py: --cpp-only needs --cpp or --from-json")
        load = os.getloadavg()[0]
        cpp = run_cpp(binary)
        native_binary = pathlib.Path(binary).with_name("diffkin_bench_native")
        native = run_native(binary, str(native_binary), cpp["simd_levels"][-1]) if native_binary.exists() else None
    note = (
        f"From a run of the C++ benchmarks alone (`python bench/report.py --cpp-only`, "
        f"{datetime.date.today().isoformat()}, load average {load:.2f} at the start); the plots and the "
        "other sections come from the run named at the top of the page."
    )
    block = cpp_block(cpp, native, note)
    page_text = (DOCS / "performance.md").read_text()
    (DOCS / "performance.md").write_text(with_cpp_block(page_text, block))
    print("\n".join(block))
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", help="the diffkin_bench binary")
    parser.add_argument("--python", default=sys.executable, help="a Python with diffkin and the peers")
    parser.add_argument(
        "--octave-only",
        action="store_true",
        help="measure the MATLAB/Octave section alone (with this Python's diffkin) and put it in the page",
    )
    parser.add_argument("--ik", help="the ik_bench binary: add the inverse-kinematics section")
    parser.add_argument("--ik-only", action="store_true", help="rewrite only the inverse-kinematics section")
    parser.add_argument(
        "--cpp-only",
        action="store_true",
        help="rewrite only the C++ sections (one configuration, chains, batches); the plots stay",
    )
    parser.add_argument(
        "--from-json", help="with --cpp-only: the results of an earlier run ({'cpp': ..., 'native': ...})"
    )
    if "--octave-only" in sys.argv:
        return octave_only()
    args = parser.parse_args()
    if args.ik_only:
        if not args.ik:
            parser.error("--ik-only needs --ik")
        section = ik_section(run_ik(args.ik))
        (DOCS / "performance.md").write_text(with_ik_section((DOCS / "performance.md").read_text(), section))
        print(section)
        return 0
    if args.cpp_only:
        return cpp_only(args.cpp, args.from_json)
    if not args.cpp:
        parser.error("--cpp is required")
    command = f"python bench/report.py --cpp {args.cpp} --python {args.python}"
    cpp = run_cpp(args.cpp)
    native_binary = pathlib.Path(args.cpp).with_name("diffkin_bench_native")
    native = run_native(args.cpp, str(native_binary), cpp["simd_levels"][-1]) if native_binary.exists() else None
    python_results = json.loads(
        subprocess.run(
            [args.python, str(ROOT / "bench" / "python" / "bench.py")], capture_output=True, text=True, check=True
        ).stdout
    )
    java = run_java(ROOT / "java" / "target" / "bench" / "benchmarks.jar")
    octave = run_octave()
    plots(cpp, python_results)
    ik = ik_section(run_ik(args.ik)) if args.ik else kept_ik_section()
    old_page = (DOCS / "performance.md").read_text() if (DOCS / "performance.md").exists() else ""
    text = (
        page(cpp, python_results, java, command, old_page, octave, native)
        + symbolic_section()
        + sweep_section()
        + frames_section()
    )
    if ik:
        text = with_ik_section(text, ik)
    (DOCS / "performance.md").write_text(text)
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "bench-results.json").write_text(json.dumps({"cpp": cpp, "python": python_results}, indent=1))
    print((DOCS / "performance.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
