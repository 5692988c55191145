"""Runs the benchmarks side by side and writes docs/performance.md with its plots.

    python bench/report.py --cpp build/bench/diffkin_bench --python .venv-peers/bin/python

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
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
IMAGES = DOCS / "img"


BATCH_SIZES = (8, 64, 512, 4096, 32768, 262144)
# The batched target, 30 ns per UR5 configuration on a machine where Pinocchio takes 282 ns
# for one (FK + hybrid Jacobian), as a ratio to Pinocchio's time in the same run.
PINOCCHIO_REFERENCE_NS = 282
BATCH_TARGET = 30 / PINOCCHIO_REFERENCE_NS


def run_cpp(binary: str) -> dict[str, float]:
    """Median real time per iteration (ns) of every C++ benchmark, and items per second."""
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_min_time=0.2s"],
                         capture_output=True, text=True, check=True)
    report = json.loads(out.stdout)
    times = {"stream_threshold_bytes": float(report["context"]["stream_threshold_bytes"])}
    for entry in report["benchmarks"]:
        if entry.get("aggregate_name") != "median":
            continue
        name = entry["run_name"].removesuffix("/real_time")
        if "items_per_second" in entry:
            times[name] = 1e9 / entry["items_per_second"]  # ns per configuration
        else:
            times[name] = entry["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[entry["time_unit"]]
    return times


def run_java(jar: pathlib.Path) -> dict[str, float] | None:
    """JMH's time (ns/op) and allocation (B/op) of one UR5 hybrid Jacobian, if the jar exists."""
    if not jar.exists():
        return None
    result = ROOT / "build" / "jmh.json"
    subprocess.run(["java", "-jar", str(jar), "-f", "2", "-wi", "3", "-i", "5", "-w", "1s", "-r", "1s",
                    "-prof", "gc", "-rf", "json", "-rff", str(result)], capture_output=True, text=True, check=True)
    entry = json.loads(result.read_text())[0]
    return {"ns": entry["primaryMetric"]["score"], "error": entry["primaryMetric"]["scoreError"],
            "bytes": entry["secondaryMetrics"]["gc.alloc.rate.norm"]["score"]}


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
    for threads in ("1", "all"):
        axes.plot(sizes, [cpp.get(f"batch/hybrid/ur5/diffkin/threads:{threads}/{N}") for N in sizes], "o-",
                  label=f"C++, threads: {threads}")
    floor_sizes = [N for N in sizes if cpp.get(f"memory/hybrid/ur5/threads:all/{N}")]
    axes.plot(floor_sizes, [cpp[f"memory/hybrid/ur5/threads:all/{N}"] for N in floor_sizes], "x",
              label="writing the results alone, all cores")
    python_batch = python_results["batch"]["ur5"]
    axes.plot([1000, 10000, 100000], [python_batch[f"diffkin/{N}"] * 1e9 for N in (1000, 10000, 100000)], "s--",
              label="Python")
    axes.axhline(cpp["single/hybrid/ur5/diffkin"], color="grey", linestyle=":", label="one configuration, C++")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("configurations in the batch")
    axes.set_ylabel("ns per configuration")
    axes.legend()
    axes.set_title("UR5 FK + hybrid Jacobian in batches")
    figure.tight_layout()
    figure.savefig(IMAGES / "performance-batch.png", dpi=120)


def page(cpp: dict[str, float], python_results: dict, java: dict[str, float] | None, command: str) -> str:
    lines = ["# Performance", "",
             "Measured side by side with the peers, in one run on one machine; the ratio is diffkin's time over "
             "Pinocchio's (smaller is faster). These are 2-core machines shared with other work, so absolute "
             "times drift between runs; the ratios, taken in the same process, are what to compare.", "",
             f"- Machine: {machine()}", f"- Versions: {versions(python_results)}",
             f"- Date: {datetime.date.today().isoformat()}", f"- Command: `{command}` (`make bench`)", "",
             "## C++, one configuration: FK plus the Jacobian", "",
             "The UR5 and Franka Panda from example-robot-data's URDFs (the Panda's finger joints locked in "
             "Pinocchio's model). diffkin's `jacobian()` computes the end-effector pose with the Jacobian; "
             "Pinocchio's `computeFrameJacobian` and KDL's `ChainFkSolverPos_recursive` + `ChainJntToJacSolver` "
             "likewise. Target: at most 0.5 of Pinocchio's time.", "",
             "| robot | Jacobian | diffkin | Pinocchio | KDL | diffkin / Pinocchio |", "|---|---|---|---|---|---|"]
    for robot in ("ur5", "panda"):
        for frame in ("hybrid", "space"):
            d, p, k = (cpp.get(f"single/{frame}/{robot}/{peer}") for peer in ("diffkin", "pinocchio", "kdl"))
            lines.append(f"| {robot} | {frame} | {ns(d)} | {ns(p)} | {ns(k) if frame == 'hybrid' else 'n/a'} | {ratio(d, p)} |")
        d, p = cpp.get(f"single/fk/{robot}/diffkin"), cpp.get(f"single/fk/{robot}/pinocchio")
        lines.append(f"| {robot} | FK only | {ns(d)} | {ns(p)} | | {ratio(d, p)} |")
    lines += ["", "## C++, chains of 6 to 100 joints", "",
              "Seeded random chains of revolute joints (the same chain for every library). The time per joint "
              "stays about constant: the cost is linear in the number of joints.", "",
              "| joints | diffkin | per joint | Pinocchio | KDL | diffkin / Pinocchio |", "|---|---|---|---|---|---|"]
    for n in (6, 12, 25, 50, 100):
        d, p, k = (cpp.get(f"single/hybrid/chain{n}/{peer}") for peer in ("diffkin", "pinocchio", "kdl"))
        lines.append(f"| {n} | {ns(d)} | {d / n:.1f} ns | {ns(p)} | {ns(k)} | {ratio(d, p)} |")
    lines += ["", "![time per joint against the number of joints](img/performance-dof.png)", "",
              "## C++, batches", "",
              "`Robot::jacobian_batch`: FK and the hybrid Jacobian of N UR5 configurations, SIMD across "
              "configurations (`std::experimental::simd`, 8 doubles with AVX-512) and the cores of a kept thread "
              "pool (`ThreadPool`). The walk (this one and the single path's) takes each link in the modified DH "
              "form Tx(a) Rx(alpha), joint frames moved along their axes to the common normals (30 multiply-adds "
              "a joint, fewer where alpha is a quarter turn), and register "
              "transposes turn each pack of results into whole rows of the row-major output. Each result equals "
              "the single path's to 1e-12 (tests/test_batch.cpp). Time per configuration; a core's time is the "
              "wall time times the cores used (one worker per 256 configurations, at most all cores; the threads take "
              "blocks of 128 configurations in turn). Target: 30 ns per configuration per core for the UR5 "
              f"on a 2-core Xeon where Pinocchio takes {PINOCCHIO_REFERENCE_NS} ns for one configuration: as a "
              f"ratio taken in the same run, at most {BATCH_TARGET:.3f} of Pinocchio's time for one configuration.",
              "",
              "| output | configurations | 1 thread | / Pinocchio | all cores, wall | all cores, per core | "
              "writing the results alone, all cores |", "|---|---|---|---|---|---|---|"]
    cores = os.cpu_count() or 1
    pinocchio_ur5 = cpp.get("single/hybrid/ur5/pinocchio")
    for kind, label in (("hybrid", "J and T"), ("jacobian-only", "J only")):
        for N in BATCH_SIZES:
            one = cpp.get(f'batch/{kind}/ur5/diffkin/threads:1/{N}')
            wall = cpp.get(f'batch/{kind}/ur5/diffkin/threads:all/{N}')
            used = max(1, min(cores, N // 256))
            floor = cpp.get(f'memory/{kind}/ur5/threads:all/{N}')
            lines.append(f"| {label} | {N} | {ns(one)} | {ratio(one, pinocchio_ur5, 3)} | {ns(wall)} | "
                         f"{ns(wall * used) if wall else 'n/a'} ({used} of {cores}) | {ns(floor) if floor else ''} |")
    lines += ["", "\"J and T\" writes the Jacobians and the poses (`jacobian_batch(Q, N, frame, J, T)`), \"J only\" "
              "the Jacobians, as Python's `robot.jacobian(Q)` does. \"/ Pinocchio\" is the one-thread time over "
              "Pinocchio's for one UR5 configuration (hybrid) in this run. Results of more than a quarter of the L3 "
              f"cache ({cpp['stream_threshold_bytes'] / 2**20:.0f} MiB here; UR5: 416 bytes a configuration with T, "
              "288 without) are written with non-temporal stores, whole cache lines at a time. There memory "
              "bandwidth, shared by the cores, bounds the time: the last column is the time the same number of "
              "bytes takes to write with non-temporal stores and nothing else (`memory/...` in the benchmark), on "
              "all cores.", "",
              "The four cases of the targets, J and T, one thread, and the ratio to Pinocchio's time for one "
              f"configuration of the same robot and Jacobian in this run (target: at most {BATCH_TARGET:.3f}):", "",
              "| robot | Jacobian | 512 | 4096 | 32768 |", "|---|---|---|---|---|"]
    for robot in ("ur5", "panda"):
        for frame in ("hybrid", "space"):
            pinocchio = cpp.get(f"single/{frame}/{robot}/pinocchio")
            cells = []
            for N in (512, 4096, 32768):
                time = cpp.get(f"batch/{frame}/{robot}/diffkin/threads:1/{N}")
                cells.append(f"{ns(time)} ({ratio(time, pinocchio, 3)})")
            lines.append(f"| {robot} | {frame} | " + " | ".join(cells) + " |")
    lines += ["", "![time per configuration against the batch size](img/performance-batch.png)", "",
              "## Python", "",
              "`robot.jacobian(q, \"hybrid\")` against Pinocchio's `computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)`, "
              "roboticstoolbox's `ETS.jacob0` and modern_robotics' `FKinSpace` + `JacobianSpace`, one configuration "
              "per call, in one process. Target: at most Pinocchio's time.", "",
              "| robot | diffkin | Pinocchio | roboticstoolbox | modern_robotics | diffkin / Pinocchio |",
              "|---|---|---|---|---|---|"]
    for robot, times in python_results["single"].items():
        t = {peer: value * 1e9 for peer, value in times.items()}
        lines.append(f"| {robot} | {ns(t['diffkin'])} | {ns(t['pinocchio'])} | {ns(t['roboticstoolbox'])} | "
                     f"{ns(t['modern_robotics'])} | {ratio(t['diffkin'], t['pinocchio'])} |")
    lines += ["", "Batches: `robot.jacobian(Q)` for Q of shape (N, n), the GIL released, a new result array each "
              "call, and `robot.jacobian(Q, out=J)` into one kept array, against the C++ batch (target: at most "
              "twice the C++ time per configuration).", "",
              "| robot | N | Python, per configuration | with `out=` | C++ (J only, all cores, 32768) | Python / C++ "
              "| with `out=` / C++ |", "|---|---|---|---|---|---|---|"]
    for robot, batch in python_results["batch"].items():
        cpp_batch = cpp.get(f"batch/jacobian-only/{robot}/diffkin/threads:all/32768")
        for N in (1000, 10000, 100000):
            value, kept = batch[f"diffkin/{N}"] * 1e9, batch[f"diffkin-out/{N}"] * 1e9
            lines.append(f"| {robot} | {N} | {ns(value)} | {ns(kept)} | {ns(cpp_batch)} | {ratio(value, cpp_batch)} | "
                         f"{ratio(kept, cpp_batch)} |")
        pk = batch.get("pytorch_kinematics/1000")
        mine = batch["diffkin/1000"] * 1e9
        lines.append(f"| {robot} | pytorch_kinematics (CPU, float64), 1000 | "
                     f"{ns(pk * 1e9) if pk else 'not installed'} | | | diffkin / pytorch_kinematics: "
                     f"{ratio(mine, pk * 1e9, 3) if pk else 'n/a'} | |")
    lines += ["", "A new result array of more than 32 MiB (glibc's largest threshold for taking memory straight "
              "from the system) comes as fresh pages, which the system clears at first touch, at each call: that "
              "is the cost of the new array where the two Python columns part (the Panda's 100000 Jacobians are "
              "33.6 MB). `out=` keeps one array.", "",
              "pytorch_kinematics reads a URDF's `rpy` angles as float32 (its `urdf.py`) whatever the chain's "
              "dtype, so its float64 Jacobians differ from diffkin's, Pinocchio's and roboticstoolbox's by about "
              "2e-8; the benchmark checks it to 1e-7, the other peers to 1e-9."]
    lines += ["", "## Java", "",
              "JMH (`java/bench`, `-prof gc`, two forks) on one hybrid Jacobian of the standard-DH UR5 "
              "(models/ur5.json), against the C++ time of the same robot in the same run "
              "(`single/hybrid/ur5-dh`). Targets: at most 1.5 times the C++ time, about 0 B/op.", ""]
    if java:
        cpp_ur5 = cpp.get("single/hybrid/ur5-dh/diffkin")
        lines += ["| Java | allocation | C++ | Java / C++ |", "|---|---|---|---|",
                  f"| {java['ns']:.0f} ± {java['error']:.0f} ns | {java['bytes']:.3f} B/op | {ns(cpp_ur5)} | "
                  f"{ratio(java['ns'], cpp_ur5)} |"]
    else:
        lines.append("Not measured: the JMH jar is missing (`cd java && mvn -q -f bench/pom.xml package`).")
    return "\n".join(lines) + "\n"


def symbolic_section() -> str:
    """The page's section of make bench-symbolic (bench/symbolic.py), kept as it last wrote it."""
    old = (DOCS / "performance.md").read_text() if (DOCS / "performance.md").exists() else ""
    begin, end = "<!-- symbolic: bench/symbolic.py -->", "<!-- end symbolic -->"
    if begin not in old or end not in old:
        return ""
    return "\n" + old[old.index(begin):old.index(end) + len(end)] + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", required=True, help="the diffkin_bench binary")
    parser.add_argument("--python", default=sys.executable, help="a Python with diffkin and the peers")
    args = parser.parse_args()
    command = f"python bench/report.py --cpp {args.cpp} --python {args.python}"
    cpp = run_cpp(args.cpp)
    python_results = json.loads(subprocess.run([args.python, str(ROOT / "bench" / "python" / "bench.py")],
                                               capture_output=True, text=True, check=True).stdout)
    java = run_java(ROOT / "java" / "target" / "bench" / "benchmarks.jar")
    plots(cpp, python_results)
    (DOCS / "performance.md").write_text(page(cpp, python_results, java, command) + symbolic_section())
    (ROOT / "build").mkdir(exist_ok=True)
    (ROOT / "build" / "bench-results.json").write_text(json.dumps({"cpp": cpp, "python": python_results}, indent=1))
    print((DOCS / "performance.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
