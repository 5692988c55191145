"""diffkin's Python API against Pinocchio, roboticstoolbox, modern_robotics and, when it is
installed, pytorch_kinematics, in one process: FK plus the hybrid Jacobian of the UR5 and
Panda URDFs (spec/vectors/urdf), one configuration at a time and in batches.

    .venv-peers/bin/python bench/python/bench.py > results.json

diffkin must be importable (the peers' environment gets it from scripts/setup peers). Every
peer's Jacobian is checked against diffkin's before it is timed. Times are the median of
several repeats, in seconds per configuration.
"""

from __future__ import annotations

import importlib.metadata
import json
import pathlib
import sys
import timeit
import warnings

import diffkin as dk
import numpy as np

URDF = pathlib.Path(__file__).resolve().parents[2] / "spec" / "vectors" / "urdf"
ROBOTS = {"ur5": ("ur5.urdf", "base_link", "tool0"), "panda": ("panda.urdf", "panda_link0", "panda_link8")}


def per_call(function, *, budget: float = 0.25, repeats: int = 7) -> float:
    """The median time of one call, over repeats of about `budget` seconds each."""
    number = max(1, int(budget / max(timeit.timeit(function, number=3) / 3, 1e-9)))
    return float(np.median(timeit.repeat(function, number=number, repeat=repeats)) / number)


def check(name: str, peer: str, expected: np.ndarray, actual: np.ndarray, tol: float = 1e-9) -> None:
    error = np.abs(np.asarray(actual) - expected).max()
    if not error < tol:
        sys.exit(f"bench.py: {peer} and diffkin differ by {error:.3e} on {name}")


def pinocchio_peer(path: pathlib.Path, tip: str, joints: list[str]):
    import pinocchio as pin

    full = pin.buildModelFromUrdf(str(path))
    locked = [j for j in range(1, full.njoints) if full.names[j] not in joints]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    data, frame = model.createData(), model.getFrameId(tip)
    return lambda q: pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)


def rtb_peer(path: pathlib.Path, tip: str):
    import roboticstoolbox as rtb

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ets = rtb.Robot.URDF(str(path)).ets(end=tip)
    return lambda q: ets.jacob0(q)


def mr_peer(robot: dk.Robot):
    import modern_robotics as mr

    S, M = robot.screws("space").T, robot.home()

    def jacobian(q):
        T = mr.FKinSpace(M, S, q)
        J = mr.JacobianSpace(S, q)
        J[3:] -= np.cross(T[:3, 3], J[:3].T).T  # the hybrid Jacobian from Js, [[I, 0], [-[p], I]]
        return J

    return jacobian


def pytorch_kinematics_peer(path: pathlib.Path, tip: str):
    import torch

    torch.set_default_dtype(torch.float64)  # before the import: else its constants are float32
    import pytorch_kinematics as pk

    chain = pk.build_serial_chain_from_urdf(path.read_bytes(), tip).to(dtype=torch.float64)
    return lambda Q: chain.jacobian(torch.as_tensor(Q)).numpy()


def versions() -> dict[str, str]:
    out = {"diffkin": dk.__version__, "numpy": np.__version__, "python": sys.version.split()[0]}
    for package in ("pin", "roboticstoolbox-python", "modern_robotics", "pytorch-kinematics", "torch"):
        try:
            out[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            pass
    return out


def main() -> None:
    results = {"versions": versions(), "single": {}, "batch": {}}
    rng = np.random.default_rng(0)
    for name, (file, base, tip) in ROBOTS.items():
        robot = dk.load(URDF / file, base=base, tip=tip)
        q = np.linspace(0.2, -0.6, robot.dof)
        J_vw = robot.jacobian(q, "hybrid", "vw")
        J_wv = robot.jacobian(q, "hybrid")
        peers = {"diffkin": (lambda q=q: robot.jacobian(q, "hybrid"))}
        pin_jacobian = pinocchio_peer(URDF / file, tip, robot.joint_names)
        check(name, "Pinocchio", J_vw, pin_jacobian(q))
        peers["pinocchio"] = lambda q=q: pin_jacobian(q)
        rtb_jacobian = rtb_peer(URDF / file, tip)
        check(name, "roboticstoolbox", J_vw, rtb_jacobian(q))
        peers["roboticstoolbox"] = lambda q=q: rtb_jacobian(q)
        mr_jacobian = mr_peer(robot)
        check(name, "modern_robotics", J_wv, mr_jacobian(q))
        peers["modern_robotics"] = lambda q=q: mr_jacobian(q)
        results["single"][name] = {peer: per_call(f) for peer, f in peers.items()}
        batch = {}
        for N in (1000, 10000, 100000):
            Q = rng.uniform(-np.pi, np.pi, (N, robot.dof))
            batch[f"diffkin/{N}"] = per_call(lambda Q=Q: robot.jacobian(Q, "hybrid"), budget=0.3, repeats=5) / N
            out = np.empty((N, 6, robot.dof))
            batch[f"diffkin-out/{N}"] = (
                per_call(lambda Q=Q, out=out: robot.jacobian(Q, "hybrid", out=out), budget=0.3, repeats=5) / N
            )
        try:
            pk_jacobian = pytorch_kinematics_peer(URDF / file, tip)
            Q = rng.uniform(-np.pi, np.pi, (1000, robot.dof))
            # pytorch_kinematics reads a URDF's rpy angles as float32 (its urdf.py), whatever
            # the chain's dtype: its Jacobians are off by about 2e-8.
            check(name, "pytorch_kinematics", robot.jacobian(Q, "hybrid", "vw"), pk_jacobian(Q), tol=1e-7)
            batch["pytorch_kinematics/1000"] = per_call(lambda Q=Q: pk_jacobian(Q), budget=0.3, repeats=5) / 1000
        except ImportError:
            batch["pytorch_kinematics/1000"] = None
        results["batch"][name] = batch
    json.dump(results, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
