"""The Panda's hand follows a circle by resolved rates, the null space keeping it from its limits.

Each step of 10 ms asks diffkin.ik.joint_rates for the joint rates that make the circle's
twist plus a correction of the pose error (hybrid frame: omega and the hand's velocity in
world axes), with the joint-centring secondary task in the null space, and integrates them.
The same motion without the secondary task drifts along the self-motion of the arm, joint
3 (the upper arm, started 0.4 rad from its limit) nearer its limit; with it, joint 3 turns
back toward the middle of its range while the hand stays on the circle. Then diffkin.ik.solve finds a configuration for a point of the circle
from scratch. Run by `make test`, which checks every assertion.

    python examples/ik_circle.py
"""

from __future__ import annotations

import pathlib

import diffkin as dk
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
panda = dk.load(str(ROOT / "spec" / "vectors" / "urdf" / "panda.urdf"), base="panda_link0", tip="panda_link8")
lower, upper = panda.limits[:, 0], panda.limits[:, 1]

q_start = np.array([0.0, -0.3, 2.5, -2.0, 0.0, 1.8, 0.8])  # joint 3 at 0.4 rad from its limit of 2.8973
T_start = panda.fk(q_start)
radius, period, dt = 0.1, 4.0, 0.01  # m, s, s
center = T_start[:3, 3] - np.array([0.0, radius, 0.0])
gain = 10.0  # 1/s: the pose error's correction


def circle(t: float) -> tuple[np.ndarray, np.ndarray]:
    """The hand's position and velocity on the circle (world axes, in the y-z plane) at time t."""
    a, w = 2 * np.pi * t / period, 2 * np.pi / period
    p = center + radius * np.array([0.0, np.cos(a), np.sin(a)])
    v = radius * w * np.array([0.0, -np.sin(a), np.cos(a)])
    return p, v


def follow(secondary: str | None) -> tuple[np.ndarray, float]:
    """Two turns of the circle; the configurations and the largest distance from the circle."""
    q, path, worst = q_start.copy(), [q_start.copy()], 0.0
    for step in range(int(2 * period / dt)):
        t = step * dt
        T = panda.fk(q)
        p_desired, v_desired = circle(t)
        omega = gain * dk.so3.log(T_start[:3, :3] @ T[:3, :3].T)  # hold the hand's orientation
        v = v_desired + gain * (p_desired - T[:3, 3])
        rates = dk.ik.joint_rates(
            panda,
            q,
            np.concatenate([omega, v]),
            "hybrid",
            secondary=secondary,
            gain=10.0,
            velocity_limits=np.full(7, 2.0),
        )
        q = q + dt * rates.qdot
        path.append(q.copy())
        worst = max(worst, float(np.linalg.norm(panda.fk(q)[:3, 3] - circle(t + dt)[0])))
    return np.array(path), worst


def margin(path: np.ndarray) -> np.ndarray:
    """Each joint's smallest distance to a limit along the path, as a fraction of its range."""
    return np.asarray(np.minimum(path - lower, upper - path).min(axis=0) / (upper - lower))


def centring_cost(q: np.ndarray) -> float:
    """1/2 sum ((q_i - c_i) / (u_i - l_i))^2: what the secondary task descends."""
    return 0.5 * float(np.sum(((q - (lower + upper) / 2) / (upper - lower)) ** 2))


plain, plain_error = follow(None)
centred, centred_error = follow("centering")
print(
    f"largest distance from the circle: {plain_error * 1e3:.3f} mm without the secondary task, "
    f"{centred_error * 1e3:.3f} mm with joint centring"
)
print(f"joint 3 at the end: {plain[-1, 2]:.3f} rad without, {centred[-1, 2]:.3f} rad with (limit {upper[2]:.4f})")
print("smallest margin to a limit per joint (fraction of the range), without:", np.round(margin(plain), 3))
print("                                                               with:   ", np.round(margin(centred), 3))

print(
    f"centring cost: {centring_cost(q_start):.4f} at the start, {centring_cost(plain[-1]):.4f} at the end "
    f"without, {centring_cost(centred[-1]):.4f} with"
)

assert plain_error < 1e-3 and centred_error < 1e-3  # the hand stays on the circle, within a millimetre
assert np.all(centred >= lower) and np.all(centred <= upper)
assert centred[-1, 2] < q_start[2] - 0.4 < plain[-1, 2]  # the upper arm turned back toward the middle
assert margin(centred)[2] > margin(plain)[2]  # and came no nearer its limit, where it did without
assert centring_cost(centred[-1]) < centring_cost(q_start) < centring_cost(plain[-1])

# A point of the circle by inverse kinematics, from the middle of the limits.
T_target = T_start.copy()
T_target[:3, 3] = circle(1.0)[0]
result = dk.ik.solve(panda, T_target)
print("IK of a point of the circle:", result)
assert result.converged and result.position_error <= 1e-6 and result.rotation_error <= 1e-6
assert np.all(result.q >= lower) and np.all(result.q <= upper)
