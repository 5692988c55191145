"""The lesson's planar 2R arm of Sections 7 and 8 (docs/lesson.md), with the remark of
docs/errata.md item 2: Section 7's J_planar is the hybrid Jacobian, and the program of
Section 8 prints a different matrix, the spatial Jacobian.

l1 = 1, l2 = 0.8, q = (0.5, -0.3). Run: python examples/lesson_planar2r.py
"""

import diffkin as dk
import numpy as np
from numpy.typing import NDArray

# --8<-- [start:closed-form]
l1, l2 = 1.0, 0.8
q = np.array([0.5, -0.3])


def p_planar(q1: float, q2: float) -> NDArray[np.float64]:
    """Section 7: the end-effector position."""
    return np.array([l1 * np.cos(q1) + l2 * np.cos(q1 + q2), l1 * np.sin(q1) + l2 * np.sin(q1 + q2), 0.0])


def J_planar(q1: float, q2: float) -> NDArray[np.float64]:
    """Section 7: rows (omega_z, v_x, v_y), by differentiating p_planar by hand."""
    return np.array(
        [
            [1.0, 1.0],
            [-l1 * np.sin(q1) - l2 * np.sin(q1 + q2), -l2 * np.sin(q1 + q2)],
            [l1 * np.cos(q1) + l2 * np.cos(q1 + q2), l2 * np.cos(q1 + q2)],
        ]
    )


arm = dk.Robot.from_dh([[l1, 0, 0, 0], [l2, 0, 0, 0]], convention="standard")  # rows (a, alpha, d, theta)
planar = [dk.ANGULAR + 2, dk.LINEAR + 0, dk.LINEAR + 1]  # the rows omega_z, v_x, v_y of a 6 x n Jacobian
assert np.allclose(arm.fk(q)[:3, 3], p_planar(*q), atol=1e-15)
J_hybrid = arm.jacobian(q, frame="hybrid")
assert np.allclose(J_hybrid[planar], J_planar(*q), atol=1e-15)
# --8<-- [end:closed-form]


# --8<-- [start:section8]
# Section 8's program, as the lesson prints it: its spatial_jacobian is the PoE formula.
def skew3(w: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def adjoint(T: NDArray[np.float64]) -> NDArray[np.float64]:
    R, p = T[:3, :3], T[:3, 3]
    return np.block([[R, np.zeros((3, 3))], [skew3(p) @ R, R]])


def exp_twist(
    xi: NDArray[np.float64], theta: float
) -> NDArray[np.float64]:  # right for a unit omega only (docs/errata.md, item 4)
    w, v = xi[:3], xi[3:]
    w_hat = skew3(w)
    R = np.eye(3) + np.sin(theta) * w_hat + (1 - np.cos(theta)) * w_hat @ w_hat
    V = np.eye(3) * theta + (1 - np.cos(theta)) * w_hat + (theta - np.sin(theta)) * w_hat @ w_hat
    return np.block([[R, (V @ v)[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])


def spatial_jacobian(xi_list: list[NDArray[np.float64]], q: NDArray[np.float64]) -> NDArray[np.float64]:
    Js, T_prev = np.zeros((6, len(xi_list))), np.eye(4)
    for j, xi in enumerate(xi_list):
        Js[:, j] = adjoint(T_prev) @ xi
        T_prev = T_prev @ exp_twist(xi, q[j])
    return Js


xi_list = [np.array([0, 0, 1.0, 0, 0, 0]), np.array([0, 0, 1.0, 0, -l1, 0])]
Js_lesson = spatial_jacobian(xi_list, q)
J_space = arm.jacobian(q, frame="space")
assert np.allclose(Js_lesson, J_space, atol=1e-15)  # it prints Js ...
assert np.allclose(J_space[3:, 0], 0.0)  # ... whose first column has v = 0,
assert np.abs(J_space[planar] - J_planar(*q)).max() > 0.5  # ... which is not J_planar
p = arm.fk(q)[:3, 3]
assert np.allclose(
    J_space[planar][1:] + np.outer([-p[1], p[0]], J_space[planar][0]), J_planar(*q)[1:], atol=1e-15
)  # v + omega x p: moved to the end effector
# --8<-- [end:section8]

# --8<-- [start:singular]
# Where the arm stretches out or folds back (q2 = 0 or pi), det J_v = l1 l2 sin q2 vanishes,
# and with it Yoshikawa's manipulability sqrt(det(J_v J_v^T)) = |det J_v|.
for q2 in np.linspace(-np.pi, np.pi, 13):
    J_v = arm.jacobian(np.array([0.4, q2]), "hybrid")[planar][1:]
    assert np.isclose(np.linalg.det(J_v), l1 * l2 * np.sin(q2), atol=1e-15)
    assert np.isclose(dk.manipulability(arm, [0.4, q2]), l1 * l2 * abs(np.sin(q2)), atol=1e-15)
# --8<-- [end:singular]

np.set_printoptions(precision=4, suppress=True)
print("J_planar = J_hybrid rows (omega_z, v_x, v_y):\n", J_hybrid[planar])
print("Section 8 prints J_space rows (omega_z, v_x, v_y):\n", J_space[planar])
