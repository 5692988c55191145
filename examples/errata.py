"""The lesson's four errata (docs/errata.md), shown and checked with diffkin calls.

Planar 2R arm, l1 = 1, l2 = 0.8, q = (0.5, -0.3). Run: python examples/errata.py
"""

import diffkin as dk
import numpy as np

q = np.array([0.5, -0.3])
S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]])  # space screws, rows (omega, v)
M = np.array([[1, 0, 0, 1.8], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
arm = dk.Robot.from_poe(S, M, form="space")
arm_dh = dk.Robot.from_dh([[1.0, 0, 0, 0], [0.8, 0, 0, 0]], convention="standard")
planar = [dk.ANGULAR + 2, dk.LINEAR + 0, dk.LINEAR + 1]  # rows omega_z, v_x, v_y

# 1. The DH z x (o_n - o_j) Jacobian is the hybrid one, not the PoE spatial one.
J_space = arm.jacobian(q, frame="space")
J_hybrid = arm_dh.jacobian(q, frame="hybrid")
print("J_space rows (omega_z, v_x, v_y):\n", J_space[planar].round(4))
print("J_hybrid rows (omega_z, v_x, v_y):\n", J_hybrid[planar].round(4))
assert np.allclose(J_space[planar], [[1.0, 1.0], [0.0, 0.4794], [0.0, -0.8776]], atol=1e-4)
assert np.allclose(J_hybrid[planar], [[1.0, 1.0], [-0.6384, -0.1589], [1.6616, 0.7841]], atol=1e-4)
p = arm.fk(q)[:3, 3]
shift = np.eye(6)
shift[3:, :3] = -dk.so3.hat(p)
assert np.allclose(shift @ J_space, J_hybrid, atol=1e-14)  # J_hybrid = [[I, 0], [-[p], I]] Js
R = arm.fk(q)[:3, :3]
assert np.allclose(np.kron(np.eye(2), R) @ arm.jacobian(q, "body"), J_hybrid, atol=1e-14)
# Problem 2, corrected: Ad_{T_1(q)} transports the *home* twist once.
T_1 = dk.se3.exp(S[0] * q[0])
assert np.allclose(dk.se3.adjoint(T_1) @ S[1], J_space[:, 1], atol=1e-15)

# 2. Section 7's J_planar is rows (omega_z, v_x, v_y) of the hybrid Jacobian; Section 8's
#    program prints Js, whose first column has v = 0.
l1, l2 = 1.0, 0.8
J_planar = np.array(
    [
        [1, 1],
        [-l1 * np.sin(q[0]) - l2 * np.sin(q.sum()), -l2 * np.sin(q.sum())],
        [l1 * np.cos(q[0]) + l2 * np.cos(q.sum()), l2 * np.cos(q.sum())],
    ]
)
assert np.allclose(J_hybrid[planar], J_planar, atol=1e-15)
assert np.allclose(J_space[3:, 0], 0.0)

# 3. Body Jacobian columns: Jb_i = Ad_{e^-[B_n]q_n ... e^-[B_(i+1)]q_(i+1)} B_i.
body = arm.to_poe(form="body")
B = body.screws("body")
J_body = body.jacobian(q, frame="body")
correct = dk.se3.adjoint(dk.se3.exp(-B[1] * q[1])) @ B[0]
lesson = dk.se3.adjoint(dk.se3.exp(-B[0] * q[0])) @ B[0]
print("Jb column 1:", J_body[:, 0].round(4), " the lesson's formula gives:", lesson.round(4))
assert np.allclose(J_body[:, 0], correct, atol=1e-14)
assert np.allclose(correct, [0, 0, 1, -0.2955, 1.7553, 0], atol=1e-4)
assert np.allclose(lesson, [0, 0, 1, 0, 1.8, 0], atol=1e-12)
assert np.allclose(J_body, dk.se3.adjoint(dk.se3.inverse(arm.fk(q))) @ J_space, atol=1e-14)

# 4. A screw with a non-unit omega is rejected, not silently renormalised.
try:
    dk.Robot.from_poe([[0, 0, 2, 0, -2, 0]], M)
    raise AssertionError("a non-unit screw was accepted")
except dk.DiffkinError as error:
    print("non-unit screw:", error.code, "-", error)
    assert error.code == "bad_screw_axis"
# se3.exp itself is exact for any |omega|: e^{[2S] t} = e^{[S] 2t}.
assert np.allclose(dk.se3.exp(2 * S[1] * 0.4), dk.se3.exp(S[1] * 0.8), atol=1e-15)
print("all four errata checked")
