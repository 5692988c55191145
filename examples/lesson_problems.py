"""The lesson's Problems 1 to 4 (Section 12), checked numerically (docs/lesson.md).

Problems 1 and 4 on a spatial chain with a revolute, a prismatic and a screw joint, whose
forward kinematics is the PoE product written out here in numpy; Problems 2 and 3 on the
planar 2R arm (l1 = 1, l2 = 0.8), against its closed forms. Velocities from the lesson's
formulas are compared with central finite differences along a joint velocity qdot.
Run: python examples/lesson_problems.py
"""

import diffkin as dk
import numpy as np
from numpy.typing import NDArray

H = 1e-6
"""Step of the central finite differences."""

# --8<-- [start:chain]
S = np.array(
    [
        [0, 0, 1, 0, 0, 0],  # revolute about z through the origin
        [0, 1, 0, -0.4, 0, 0],  # revolute about y through (0, 0, 0.4): v = -omega x r
        [0, 0, 0, 1, 0, 0],  # prismatic along x
        [1, 0, 0, 0.05, 0.4, 0],
    ]
)  # screw about x through (0.5, 0, 0.4), pitch 0.05 m/rad
M = np.array([[0, 0, 1, 0.7], [0, 1, 0, 0], [-1, 0, 0, 0.4], [0, 0, 0, 1.0]], dtype=np.float64)
chain = dk.Robot.from_poe(S, M, form="space")
q = np.array([0.4, -0.7, 0.25, 1.1])
q_dot = np.array([0.3, -1.2, 0.5, 0.8])


def hat(xi: NDArray[np.float64]) -> NDArray[np.float64]:
    """[xi] = [[ [omega], v ], [0, 0]]."""
    w, v = xi[:3], xi[3:]
    return np.array([[0, -w[2], w[1], v[0]], [w[2], 0, -w[0], v[1]], [-w[1], w[0], 0, v[2]], [0, 0, 0, 0]])


def vee(X: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3]])


def exp_unit(xi: NDArray[np.float64], theta: float) -> NDArray[np.float64]:
    """e^{[xi] theta} for a unit screw: |omega| = 1, or omega = 0 and |v| = 1 (Rodrigues)."""
    W = hat(xi)[:3, :3]
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + np.sin(theta) * W + (1 - np.cos(theta)) * W @ W
    T[:3, 3] = (np.eye(3) * theta + (1 - np.cos(theta)) * W + (theta - np.sin(theta)) * W @ W) @ xi[3:]
    return T


def poe(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """T(q) = e^{[xi_1] q_1} ... e^{[xi_n] q_n} M."""
    T = np.eye(4)
    for xi, q_i in zip(S, q):
        T = T @ exp_unit(xi, q_i)
    return T @ M


T = poe(q)
T_dot = (poe(q + H * q_dot) - poe(q - H * q_dot)) / (2 * H)  # d/dt T(q + t qdot) at t = 0
assert np.allclose(chain.fk(q), T, atol=1e-12)
# --8<-- [end:chain]

# --8<-- [start:problem1]
# Problem 1: Tdot T^-1 is a twist, [V_s], and V_s = Js qdot with Js_k = Ad_{T_(k-1)} xi_k.
V_s_hat = T_dot @ np.linalg.inv(T)
assert np.allclose(V_s_hat[:3, :3], -V_s_hat[:3, :3].T, atol=1e-8) and np.allclose(V_s_hat[3], 0)
T_prev, columns = np.eye(4), []
for xi, q_k in zip(S, q):
    columns.append(dk.se3.adjoint(T_prev) @ xi)
    T_prev = T_prev @ exp_unit(xi, q_k)
J_space = chain.jacobian(q, frame="space")
assert np.allclose(J_space, np.array(columns).T, atol=1e-12)
assert np.allclose(J_space @ q_dot, vee(V_s_hat), atol=1e-8)
# --8<-- [end:problem1]

# --8<-- [start:problem4]
# Problem 4: Jb = Ad_{T^-1} Js, and V_b = Jb qdot with [V_b] = T^-1 Tdot.
J_body = chain.jacobian(q, frame="body")
assert np.allclose(J_body, dk.se3.adjoint(np.linalg.inv(T)) @ J_space, atol=1e-12)
assert np.allclose(J_body @ q_dot, vee(np.linalg.inv(T) @ T_dot), atol=1e-8)
# --8<-- [end:problem4]

# --8<-- [start:problem2]
# Problem 2, corrected (docs/errata.md, item 1): Ad_{T_1(q)} moves the *home* twist of
# joint 2 onto its axis at q, (z, -z x o_1(q)); shifted to p, that is the DH column z x (p - o_1).
l1, l2 = 1.0, 0.8
q_2r = np.array([0.5, -0.3])
arm = dk.Robot.from_poe(
    np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -l1, 0]]),
    np.array([[1, 0, 0, l1 + l2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
)
xi2_home = np.array([0, 0, 1, 0, -l1, 0])
z = np.array([0, 0, 1.0])
o_1 = np.array([l1 * np.cos(q_2r[0]), l1 * np.sin(q_2r[0]), 0])
p = o_1 + l2 * np.array([np.cos(q_2r.sum()), np.sin(q_2r.sum()), 0])
T_1 = exp_unit(np.array([0, 0, 1.0, 0, 0, 0]), q_2r[0])
column = dk.se3.adjoint(T_1) @ xi2_home
assert np.allclose(column, np.concatenate([z, -np.cross(z, o_1)]), atol=1e-15)
assert np.allclose(arm.jacobian(q_2r, "space")[:, 1], column, atol=1e-15)
assert np.allclose(column[3:] - np.cross(p, column[:3]), np.cross(z, p - o_1), atol=1e-15)
assert np.allclose(arm.jacobian(q_2r, "hybrid")[3:, 1], np.cross(z, p - o_1), atol=1e-15)
# The lesson transports the twist already taken at q a second time, which misses it:
xi2_at_q = np.concatenate([z, -np.cross(z, o_1)])
assert np.abs(dk.se3.adjoint(T_1) @ xi2_at_q - column).max() > 0.1
# --8<-- [end:problem2]


# --8<-- [start:problem3]
# Problem 3: v = J_planar qdot is the derivative of p(q1, q2).
def p_planar(q1: float, q2: float) -> NDArray[np.float64]:
    return np.array([l1 * np.cos(q1) + l2 * np.cos(q1 + q2), l1 * np.sin(q1) + l2 * np.sin(q1 + q2)])


q_dot_2r = np.array([0.7, -1.1])
p_dot = (p_planar(*(q_2r + H * q_dot_2r)) - p_planar(*(q_2r - H * q_dot_2r))) / (2 * H)
J_planar = np.array(
    [
        [1.0, 1.0],
        [-l1 * np.sin(q_2r[0]) - l2 * np.sin(q_2r.sum()), -l2 * np.sin(q_2r.sum())],
        [l1 * np.cos(q_2r[0]) + l2 * np.cos(q_2r.sum()), l2 * np.cos(q_2r.sum())],
    ]
)
assert np.allclose(J_planar[1:] @ q_dot_2r, p_dot, atol=1e-9)
assert np.allclose(arm.jacobian(q_2r, "hybrid")[[dk.ANGULAR + 2, dk.LINEAR, dk.LINEAR + 1]], J_planar, atol=1e-15)
# --8<-- [end:problem3]

print("Problems 1 to 4 checked")
