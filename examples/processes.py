"""A robot in worker processes: it pickles, so it goes to multiprocessing workers of any
start method (here spawn, as on macOS and Windows), to joblib, Dask or Ray, and comes back
equal. Run: python examples/processes.py"""

import multiprocessing
import pickle

import diffkin as dk
import numpy as np
from numpy.typing import NDArray


def jacobians(robot: dk.Robot, Q: NDArray[np.float64]) -> NDArray[np.float64]:
    """In a worker: the hybrid Jacobians of a batch of configurations."""
    return robot.jacobian(Q, "hybrid")


if __name__ == "__main__":
    robot = dk.load("ur5")
    assert pickle.loads(pickle.dumps(robot)) == robot  # the same model: name, joints, chain

    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (4, 1000, 6))  # four batches
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        J_hybrid = pool.starmap(jacobians, [(robot, Q_k) for Q_k in Q])
    assert np.allclose(J_hybrid, robot.jacobian(Q.reshape(-1, 6), "hybrid").reshape(4, 1000, 6, 6), atol=1e-12)
    print(f"{len(J_hybrid)} batches of {len(Q[0])} hybrid Jacobians of {robot.name} from 2 spawned workers")
