"""Every link's Jacobian, and the pose with the Jacobian, against Pinocchio and MuJoCo in one run.

    .venv-peers/bin/python bench/frames.py --cpp build/bench/diffkin_bench [--page]

C++: `Robot::jacobians` of every link frame against Pinocchio's `computeJointJacobians` and
`getFrameJacobian` of each link, and against MuJoCo's `mj_kinematics`, `mj_comPos` and
`mj_jacSite` of each link (the `links/` benchmarks of diffkin_bench, which check all three
against each other to 1e-12 first), on the UR5, the Panda and random chains of 6 to 100
joints. Python: `robot.fk_jacobian(q)` against Pinocchio's `computeFrameJacobian`, one call
each, and `robot.jacobians(q)` against Pinocchio's calls for every link. With --page, writes
its section of docs/performance.md (bench/report.py keeps it).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import pathlib
import subprocess
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "python"))
import diffkin as dk  # noqa: E402

import bench as python_bench  # noqa: E402  (bench/python/bench.py)

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "performance.md"
BEGIN, END = "<!-- frames: bench/frames.py -->", "<!-- end frames -->"
MODELS = ["ur5", "panda", "chain6", "chain12", "chain25", "chain50", "chain100"]


def run_cpp(binary: str, repetitions: int = 5) -> dict[str, float]:
    """Median real time (ns) of each links/ benchmark."""
    done = subprocess.run(
        [
            binary,
            "--benchmark_filter=^links/",
            "--benchmark_format=json",
            f"--benchmark_repetitions={repetitions}",
            "--benchmark_report_aggregates_only=true",
            "--benchmark_min_time=0.2s",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    out = {}
    for b in json.loads(done.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            unit = {"ns": 1.0, "us": 1e3, "ms": 1e6}[b["time_unit"]]
            out[b["run_name"]] = b["real_time"] * unit
    return out


def run_python() -> dict[str, dict[str, float]]:
    """Seconds per call: fk_jacobian and every link's Jacobians, diffkin and Pinocchio."""
    import pinocchio as pin

    results = {}
    for name, (file, base, tip) in python_bench.ROBOTS.items():
        robot = dk.load(python_bench.URDF / file, base=base, tip=tip)
        full = pin.buildModelFromUrdf(str(python_bench.URDF / file))
        locked = [j for j in range(1, full.njoints) if full.names[j] not in robot.joint_names]
        model = pin.buildReducedModel(full, locked, pin.neutral(full))
        data, frame = model.createData(), model.getFrameId(tip)
        links = [model.getFrameId(link) for link in robot.link_names[1:]]
        q = np.linspace(0.2, -0.6, robot.dof)

        def pinocchio_links() -> list[np.ndarray]:
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            return [pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED) for f in links]

        T, J = robot.fk_jacobian(q, "hybrid", "vw")
        python_bench.check(
            name, "Pinocchio", pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED), J
        )
        python_bench.check(name, "Pinocchio", data.oMf[frame].homogeneous, T)
        python_bench.check(name, "Pinocchio", np.array(pinocchio_links()), robot.jacobians(q, "hybrid", "vw"))
        out = (np.empty((4, 4)), np.empty((6, robot.dof)))
        results[name] = {
            "diffkin fk_jacobian": python_bench.per_call(lambda: robot.fk_jacobian(q, "hybrid")),
            "diffkin fk_jacobian out": python_bench.per_call(lambda: robot.fk_jacobian(q, "hybrid", out=out)),
            "diffkin jacobian": python_bench.per_call(lambda: robot.jacobian(q, "hybrid")),
            "pinocchio computeFrameJacobian": python_bench.per_call(
                lambda: pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
            ),
            "diffkin jacobians": python_bench.per_call(lambda: robot.jacobians(q, "hybrid")),
            "pinocchio every link": python_bench.per_call(pinocchio_links),
        }
    return results


def section(cpp: dict[str, float], python: dict[str, dict[str, float]], load: float) -> str:
    lines = [
        BEGIN,
        "",
        "## Every link's Jacobian, and the pose with the Jacobian",
        "",
        f"`make bench-frames` ({datetime.date.today().isoformat()}, {python_bench_processor()}, one thread, "
        f"load average {load:.2f} at the start). Pinocchio and MuJoCo are the C++ libraries of their PyPI "
        "wheels, and `diffkin_bench` checks that their Jacobians and diffkin's agree to 1e-12 before it times "
        "them.",
        "",
        "Every link frame's hybrid Jacobian (C++): diffkin's `Robot::jacobians` with `link_frames()` against "
        "Pinocchio's `computeJointJacobians`, `updateFramePlacements` and `getFrameJacobian(LOCAL_WORLD_ALIGNED)` of "
        "each link, and against MuJoCo's `mj_kinematics`, `mj_comPos` and `mj_jacSite` of a site at each link's "
        "origin (the chain written as MJCF, a body a joint). The target is a ratio to Pinocchio of at most 0.5.",
        "",
        "| robot | joints | diffkin (ns) | Pinocchio (ns) | MuJoCo (ns) | diffkin / Pinocchio | diffkin / MuJoCo |",
        "|---|---|---|---|---|---|---|",
    ]
    for model in MODELS:
        ours, pinocchio = cpp.get(f"links/hybrid/{model}/diffkin"), cpp.get(f"links/hybrid/{model}/pinocchio")
        mujoco = cpp.get(f"links/hybrid/{model}/mujoco")
        joints = {"ur5": 6, "panda": 7}.get(model, model.removeprefix("chain"))
        if ours and pinocchio and mujoco:
            lines.append(
                f"| {model} | {joints} | {ours:.0f} | {pinocchio:.0f} | {mujoco:.0f} | {ours / pinocchio:.2f} | "
                f"{ours / mujoco:.2f} |"
            )
    lines += [
        "",
        "From Python, one call each (microseconds): the pose with the hybrid Jacobian "
        "(`robot.fk_jacobian(q)`, and with `out=(T, J)` given, which creates no arrays; the target is at most "
        "0.4 of Pinocchio's `computeFrameJacobian`, which gives both), and every link's Jacobian "
        "(`robot.jacobians(q)`; Pinocchio: `computeJointJacobians`, `updateFramePlacements` and a "
        "`getFrameJacobian` per link).",
        "",
        "| robot | `fk_jacobian` | with `out=` | `jacobian` | Pinocchio `computeFrameJacobian` | ratio | "
        "ratio with `out=` | `jacobians` | Pinocchio, every link | ratio |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, t in python.items():
        pinocchio = t["pinocchio computeFrameJacobian"]
        lines.append(
            f"| {name} | {t['diffkin fk_jacobian'] * 1e6:.2f} | {t['diffkin fk_jacobian out'] * 1e6:.2f} | "
            f"{t['diffkin jacobian'] * 1e6:.2f} | {pinocchio * 1e6:.2f} | "
            f"{t['diffkin fk_jacobian'] / pinocchio:.2f} | {t['diffkin fk_jacobian out'] / pinocchio:.2f} | "
            f"{t['diffkin jacobians'] * 1e6:.2f} | {t['pinocchio every link'] * 1e6:.2f} | "
            f"{t['diffkin jacobians'] / t['pinocchio every link']:.2f} |"
        )
    lines += ["", END]
    return "\n".join(lines)


def python_bench_processor() -> str:
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "an unknown processor"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", required=True, help="the diffkin_bench binary")
    parser.add_argument("--page", action="store_true", help="write the section of docs/performance.md")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    text = section(run_cpp(args.cpp), run_python(), load)
    print(text)
    if args.page:
        page = PAGE.read_text()
        if BEGIN in page and END in page:
            page = page[: page.index(BEGIN)] + text + page[page.index(END) + len(END) :]
        else:
            page = page.rstrip("\n") + "\n\n" + text + "\n"
        PAGE.write_text(page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
