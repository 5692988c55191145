"""Benchmarks of diffkin.symbolic: derivation and code generation time for the UR5 and the
Panda, and the generated C++ UR5 hybrid Jacobian against diffkin's generic single path,
in one run (make bench-symbolic).

    .venv/bin/python bench/symbolic.py [--page]

Writes the Markdown section to build/bench-symbolic.md (bench/report.py puts it on the
performance page it writes) and, with --page, into docs/performance.md at once.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import subprocess
import sys
import time

import diffkin.symbolic as ds
from diffkin.symbolic.codegen import LANGUAGES, generate

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "bench-symbolic"
SECTION = ROOT / "build" / "bench-symbolic.md"
PAGE = ROOT / "docs" / "performance.md"
BEGIN, END = "<!-- symbolic: bench/symbolic.py -->", "<!-- end symbolic -->"
ROBOTS = {"UR5 (DH, models/ur5.json)": "ur5", "Panda (modified DH, models/panda.json)": "panda"}
REPEATS = 5


def best_of(function, repeats: int = REPEATS) -> float:
    """The smallest wall time of ``repeats`` calls, in seconds (this machine is shared)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def derive_all(name: str) -> None:
    """Load, then T and the three Jacobians as SymPy matrices."""
    arm = ds.load(name)
    arm.fk()
    for frame in ds.FRAMES:
        arm.jacobian(frame)


def python_timings() -> list[list[str]]:
    rows = []
    for label, name in ROBOTS.items():
        derive = best_of(lambda: derive_all(name))
        generation = {
            lang: best_of(lambda lang=lang: generate(ds.load(name), lang, "hybrid", name="arm")) for lang in LANGUAGES
        }
        rows.append([label, f"{derive * 1e3:.0f} ms", *(f"{generation[lang] * 1e3:.0f} ms" for lang in LANGUAGES)])
    return rows


def cpp_timings() -> dict[str, float]:
    """Builds bench/cpp/codegen_bench.cpp against freshly generated headers and returns the
    median time per call of each benchmark, in ns."""
    BUILD.mkdir(parents=True, exist_ok=True)
    (BUILD / "ur5_dh.hpp").write_text(generate(ds.load("ur5"), "cpp", "hybrid", name="ur5_dh"))
    urdf = ds.load(ROOT / "spec" / "vectors" / "urdf" / "ur5.urdf", base="base_link", tip="tool0")
    (BUILD / "ur5_urdf.hpp").write_text(generate(urdf, "cpp", "hybrid", name="ur5_urdf"))
    binary = BUILD / "codegen_bench"
    # The flags of diffkin's own benchmark (bench/CMakeLists.txt): -O3 -march=native.
    subprocess.run(
        [
            "g++",
            "-std=c++17",
            "-O3",
            "-march=native",
            "-DNDEBUG",
            f"-I{ROOT / 'cpp' / 'include'}",
            "-I/usr/include/eigen3",
            f"-I{BUILD}",
            f'-DDIFFKIN_MODELS_DIR="{ROOT / "models"}"',
            f'-DDIFFKIN_SPEC_DIR="{ROOT / "spec"}"',
            str(ROOT / "bench" / "cpp" / "codegen_bench.cpp"),
            "-o",
            str(binary),
            "-lbenchmark",
            "-ltinyxml2",
            "-lpthread",
        ],
        check=True,
    )
    done = subprocess.run(
        [
            str(binary),
            "--benchmark_format=json",
            "--benchmark_repetitions=7",
            "--benchmark_enable_random_interleaving=true",
            "--benchmark_min_time=0.2",
        ],
        check=True,
        capture_output=True,
        text=True,
    )
    medians = {}
    for entry in json.loads(done.stdout)["benchmarks"]:
        if entry.get("aggregate_name") == "median":
            medians[entry["run_name"]] = entry["real_time"] * {"ns": 1.0, "us": 1e3}[entry["time_unit"]]
    return medians


def section(python_rows: list[list[str]], cpp: dict[str, float]) -> str:
    load = os.getloadavg()[0]
    lines = [
        BEGIN,
        "## Symbolic Jacobians and generated code",
        "",
        "`make bench-symbolic` (bench/symbolic.py, bench/cpp/codegen_bench.cpp); machine: "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, load average {load:.2f} at the end.",
        "",
        "Derivation: `diffkin.symbolic.load` and T(q) with the three Jacobians as SymPy matrices. "
        'Generation: `generate(..., frame="hybrid")`, shared subexpressions (SymEngine\'s cse) and '
        "printing, for each language. Best of 5 runs.",
        "",
        "| robot | derivation | " + " | ".join(LANGUAGES) + " |",
        "|---|" + "---|" * (len(LANGUAGES) + 1),
    ]
    lines += ["| " + " | ".join(row) + " |" for row in python_rows]
    lines += [
        "",
        "The hybrid Jacobian of the UR5 per call in C++: the header `diffkin codegen --lang cpp "
        "--frame hybrid` writes, against diffkin's generic single path (`Robot::jacobian` with a kept "
        "`Workspace`) in the same binary, medians of 7 interleaved repetitions; g++ -O3 -march=native. "
        "Target: at most 0.6 of the generic path.",
        "",
        "| model | generated | generic | generated / generic |",
        "|---|---|---|---|",
    ]
    for model in ("ur5-dh", "ur5-urdf"):
        generated, generic = cpp[f"generated/{model}/hybrid"], cpp[f"generic/{model}/hybrid"]
        lines.append(f"| {model} | {generated:.0f} ns | {generic:.0f} ns | {generated / generic:.2f} |")
    lines += ["", END, ""]
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--page", action="store_true", help="also put the section into docs/performance.md")
    args = parser.parse_args()
    text = section(python_timings(), cpp_timings())
    SECTION.parent.mkdir(parents=True, exist_ok=True)
    SECTION.write_text(text)
    if args.page:
        page = PAGE.read_text()
        if BEGIN in page:
            page = page[: page.index(BEGIN)] + text + page[page.index(END) + len(END) + 1 :]
        else:
            page = page.rstrip("\n") + "\n\n" + text
        PAGE.write_text(page)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
