"""Inverse kinematics on the same targets, the Python side: the targets themselves, diffkin
from Python, roboticstoolbox's ``ikine_LM`` and ``ik_LM``, and TRAC-IK (PyPI's pytracik).

    python bench/ik/peers.py targets TARGETS.json [--count 10000]
    python bench/ik/peers.py run TARGETS.json RESULTS.json

``targets`` writes, for the UR5 and the Panda (their URDFs, with limits) and the iiwa 14
(the built-in model with KUKA's axis limits), N reachable targets: FK of configurations drawn
uniformly within the limits by a fixed seed; a fixed random start and the nominal start (the
middle of the limits). ``run`` times each solver on each target alone, in CPU time of the process (all its threads:
TRAC-IK runs two) and in wall time, and judges every
answer with diffkin's FK, as bench/ik/ik_bench.cpp does KDL's: success is the pose within
1e-5 m and 1e-5 rad and q within the limits. Every peer's chain is checked against diffkin's
FK before anything is timed.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import tempfile
import time
from collections.abc import Callable
from typing import Any

import diffkin as dk
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
URDF = ROOT / "spec" / "vectors" / "urdf"
SEED = 20
POSITION_TOLERANCE = 1e-5  # m
ROTATION_TOLERANCE = 1e-5  # rad
LIMIT_SLACK = 1e-9
TRACIK_TIMEOUT = 0.05
"""s: TRAC-IK's time limit, wall time. Its default is 5 ms; on a shared machine 5 ms of wall
time can be a tenth of that in CPU time, so it has ten times as long here."""
KUKA_LIMITS_DEG = [170, 120, 170, 120, 170, 120, 175]
"""KUKA LBR iiwa 14 R820 specification: the axis limits A1..A7, degrees (symmetric)."""


def robots() -> dict[str, dk.Robot]:
    iiwa = dk.to_model(dk.load("iiwa14"))
    for joint, limit in zip(iiwa["poe"]["joints"], np.deg2rad(KUKA_LIMITS_DEG)):
        joint["limits"] = [-float(limit), float(limit)]
    return {
        "ur5": dk.load(str(URDF / "ur5.urdf"), base="base_link", tip="tool0"),
        "panda": dk.load(str(URDF / "panda.urdf"), base="panda_link0", tip="panda_link8"),
        "iiwa14": dk.load_model(iiwa),
    }


def write_targets(path: str, count: int) -> None:
    rng = np.random.default_rng(SEED)
    entries = []
    for name, robot in robots().items():
        lower, upper = robot.limits[:, 0], robot.limits[:, 1]
        Q = rng.uniform(lower, upper, (count, robot.dof))
        entries.append(
            {
                "name": name,
                "model": dk.to_model(robot),
                "targets": robot.fk(Q).reshape(count, 16).tolist(),
                "starts": {
                    "random": rng.uniform(lower, upper).tolist(),
                    "nominal": dk.ik.nominal_configuration(robot).tolist(),
                },
            }
        )
    pathlib.Path(path).write_text(json.dumps({"seed": SEED, "count": count, "robots": entries}))


class Judge:
    """Scores answers by diffkin's FK, as ik_bench.cpp does."""

    def __init__(self, robot: dk.Robot) -> None:
        self.robot = robot

    def success(self, q: np.ndarray | None, T_target: np.ndarray) -> tuple[bool, bool]:
        """(the pose reached, the pose reached within the limits)."""
        if q is None or not np.all(np.isfinite(q)):
            return False, False
        T = self.robot.fk(np.asarray(q, dtype=float))
        position = np.linalg.norm(T[:3, 3] - T_target[:3, 3])
        cosine = np.clip((np.trace(T[:3, :3].T @ T_target[:3, :3]) - 1) / 2, -1, 1)
        # arccos loses digits near 0: the angle from the skew part there.
        R = T[:3, :3].T @ T_target[:3, :3]
        angle = (
            np.arcsin(min(1.0, np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2))
            if cosine > 0.5
            else np.arccos(cosine)
        )
        reached = position <= POSITION_TOLERANCE and angle <= ROTATION_TOLERANCE
        box = self.robot.limits
        inside = bool(np.all(q >= box[:, 0] - LIMIT_SLACK) and np.all(q <= box[:, 1] + LIMIT_SLACK))
        return bool(reached), bool(reached and inside)


def summary(solver: str, seconds: list[float], wall: float, reached: int, success: int, **extra: Any) -> dict[str, Any]:
    t = np.sort(np.array(seconds))
    N = len(t)
    return {
        "solver": solver,
        "targets": N,
        "reached": reached,
        "success": success,
        "mean_s": float(t.mean()),
        "median_s": float(t[N // 2]),
        "p99_s": float(t[min(N - 1, int(0.99 * N))]),
        "max_s": float(t[-1]),
        "wall_mean_s": wall / N,
        **extra,
    }


def timed(
    name: str, targets: np.ndarray, judge: Judge, solve: Callable[[int, np.ndarray], np.ndarray | None], **extra: Any
) -> dict[str, Any]:
    seconds, wall, reached, success = [], 0.0, 0, 0
    for i, T in enumerate(targets):
        start_wall, start = time.perf_counter(), time.process_time()
        q = solve(i, T)
        seconds.append(time.process_time() - start)
        wall += time.perf_counter() - start_wall
        r, s = judge.success(q, T)
        reached += r
        success += s
    return summary(name, seconds, wall, reached, success, **extra)


def chain_transforms(robot: dk.Robot) -> list[np.ndarray]:
    """F_1, ..., F_n, F_end of T(q) = F_1 Rz(q_1) F_2 ... Rz(q_n) F_end, from the space screws
    and the home pose (revolute joints): each joint frame has z along its axis."""
    frames, previous = [], np.eye(4)
    for screw in robot.screws("space"):
        w, v = screw[:3], screw[3:]
        helper = np.array([1.0, 0, 0]) if abs(w[0]) < 0.9 else np.array([0, 1.0, 0])
        x = helper - helper @ w * w
        x /= np.linalg.norm(x)
        G = np.eye(4)
        G[:3, :3] = np.column_stack([x, np.cross(w, x), w])
        G[:3, 3] = np.cross(w, v)
        frames.append(np.linalg.inv(previous) @ G)
        previous = G
    frames.append(np.linalg.inv(previous) @ robot.home())
    return frames


def rtb_ets(robot: dk.Robot) -> Any:
    import roboticstoolbox as rtb

    frames = chain_transforms(robot)
    ets = rtb.ET.SE3(frames[0])
    for F in frames[1:]:
        ets = ets * rtb.ET.Rz() * rtb.ET.SE3(F)
    ets.qlim = robot.limits.T.copy()
    return ets


def quaternion_xyzw(R: np.ndarray) -> tuple[float, float, float, float]:
    """A unit quaternion (x, y, z, w) of R by Shepperd's method."""
    trace = np.trace(R)
    if trace > 0:
        s = 2 * np.sqrt(1 + trace)
        return (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2 * np.sqrt(1 + R[i, i] - R[j, j] - R[k, k])
    xyz = [0.0, 0.0, 0.0]
    xyz[i] = s / 4
    xyz[j] = (R[j, i] + R[i, j]) / s
    xyz[k] = (R[k, i] + R[i, k]) / s
    return xyz[0], xyz[1], xyz[2], (R[k, j] - R[j, k]) / s


def run(targets_path: str, results_path: str, only: list[str] | None = None) -> None:
    """Times every solver on the targets of each robot (of ``only``, when given)."""
    data = json.loads(pathlib.Path(targets_path).read_text())
    try:
        import pytracik
    except ImportError:
        pytracik = None
    results = []
    for entry in data["robots"]:
        name = entry["name"]
        if only and name not in only:
            continue
        robot = dk.load_model(entry["model"])
        targets = np.array(entry["targets"]).reshape(-1, 4, 4)
        judge = Judge(robot)
        ets = rtb_ets(robot)
        probe = np.array(entry["starts"]["random"])
        assert np.max(np.abs(ets.eval(probe) - robot.fk(probe))) < 1e-12, f"roboticstoolbox's chain of {name} differs"
        tracik = None
        if pytracik is not None:
            with tempfile.TemporaryDirectory() as folder:
                urdf = pathlib.Path(folder) / f"{name}.urdf"
                dk.save(robot, str(urdf))
                tracik = pytracik.TRAC_IK(
                    "base_link", "tool0", urdf.read_text(), TRACIK_TIMEOUT, 1e-6, pytracik.SolveType.Speed
                )
            assert np.max(np.abs(pytracik.fk(tracik, probe) - robot.fk(probe))) < 1e-9, (
                f"TRAC-IK's chain of {name} differs"
            )
        for start_name in ("random", "nominal"):
            q0 = np.array(entry["starts"][start_name])
            solvers = []
            solvers.append(timed("diffkin (Python)", targets, judge, lambda i, T: dk.ik.solve(robot, T, q0, seed=i).q))
            # E = e^T e / 2 below 1e-12: |e| below 1.4e-6, the 1e-6 of the others' tolerances.
            solvers.append(
                timed(
                    "roboticstoolbox ikine_LM", targets, judge, lambda i, T: ets.ikine_LM(T, q0=q0, tol=1e-12, seed=i).q
                )
            )
            solvers.append(
                timed(
                    "roboticstoolbox ik_LM", targets, judge, lambda i, T: np.asarray(ets.ik_LM(T, q0=q0, tol=1e-12)[0])
                )
            )
            if tracik is not None:
                quaternions = [quaternion_xyzw(T[:3, :3]) for T in targets]

                def trac(i: int, T: np.ndarray) -> np.ndarray | None:
                    x, y, z, w = quaternions[i]
                    answer = pytracik.ik(tracik, q0, T[0, 3], T[1, 3], T[2, 3], x, y, z, w)
                    return np.asarray(answer[1:]) if answer[0] >= 0 else None

                solvers.append(timed(f"TRAC-IK (Speed, {TRACIK_TIMEOUT * 1e3:.0f} ms)", targets, judge, trac))
            results.append({"robot": name, "start": start_name, "solvers": solvers})
            print(f"peers.py: {name} from the {start_name} start done", file=sys.stderr)
    versions = {"diffkin": dk.__version__}
    import roboticstoolbox

    versions["roboticstoolbox"] = roboticstoolbox.__version__
    try:
        from importlib.metadata import version

        versions["pytracik"] = version("pytracik")
    except Exception:  # noqa: BLE001 - not installed
        versions["pytracik"] = None
    pathlib.Path(results_path).write_text(json.dumps({"versions": versions, "results": results}, indent=1))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    make = sub.add_parser("targets")
    make.add_argument("path")
    make.add_argument("--count", type=int, default=10000)
    timing = sub.add_parser("run")
    timing.add_argument("targets")
    timing.add_argument("results")
    timing.add_argument("--robots", nargs="+", help="only these robots (for runs side by side)")
    args = parser.parse_args()
    if args.command == "targets":
        write_targets(args.path, args.count)
    else:
        run(args.targets, args.results, args.robots)
    return 0


if __name__ == "__main__":
    sys.exit(main())
