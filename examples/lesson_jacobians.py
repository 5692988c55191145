"""The lesson's Sections 3 to 6 on the PUMA 560: the PoE spatial and body Jacobians, the
DH Jacobian of the same robot, and the exact relation between them (docs/lesson.md).

Each diffkin Jacobian is checked against the lesson's formula and against central finite
differences of the DH forward kinematics, written out here in numpy from the DH table of
the built-in model puma560 (models/puma560.json, installed with the package).
Run: python examples/lesson_jacobians.py
"""

import json
from importlib import resources

import diffkin as dk
import numpy as np
from numpy.typing import NDArray

# --8<-- [start:dh]
MODEL_FILE = resources.files("diffkin") / "models" / "puma560.json"
TABLE = json.loads(MODEL_FILE.read_text())["dh"]["joints"]  # standard DH, angles in degrees
ROWS = [(j["a"], np.deg2rad(j["alpha"]), j["d"], np.deg2rad(j["theta"])) for j in TABLE]


def dh_frames(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """0T_0 = I, 0T_1, ..., 0T_n with A_i = Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    frames = [np.eye(4)]
    for (a, alpha, d, theta), q_i in zip(ROWS, q):
        ct, st, ca, sa = np.cos(theta + q_i), np.sin(theta + q_i), np.cos(alpha), np.sin(alpha)
        frames.append(
            frames[-1]
            @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
        )
    return np.array(frames)


def vee(X: NDArray[np.float64]) -> NDArray[np.float64]:
    """(omega, v) of a 4x4 matrix [[ [omega], v ], [0, 0]]."""
    return np.array([X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3]])


def finite_differences(
    q: NDArray[np.float64], h: float = 1e-6
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Per joint, by central differences of dh_frames: V_s from Tdot T^-1, V_b from T^-1 Tdot, and pdot."""
    T = dh_frames(q)[-1]
    T_dots = [(dh_frames(q + h * e)[-1] - dh_frames(q - h * e)[-1]) / (2 * h) for e in np.eye(len(q))]
    V_s = np.array([vee(T_dot @ np.linalg.inv(T)) for T_dot in T_dots]).T
    V_b = np.array([vee(np.linalg.inv(T) @ T_dot) for T_dot in T_dots]).T
    p_dot = np.array([T_dot[:3, 3] for T_dot in T_dots]).T
    return V_s, V_b, p_dot


puma = dk.load("puma560")
q = np.array([0.3, -0.5, 0.8, 0.2, 0.6, -0.4])
T = dh_frames(q)[-1]
assert np.allclose(puma.fk(q), T, atol=1e-12)
V_s, V_b, p_dot = finite_differences(q)
# --8<-- [end:dh]

# --8<-- [start:space]
# Section 2: a revolute joint's home twist is (z, -z x o), from its axis z through o at q = 0.
home = dh_frames(np.zeros(6))
S = np.array([np.concatenate([z, -np.cross(z, o)]) for z, o in zip(home[:-1, :3, 2], home[:-1, :3, 3])])
M = home[-1]
arm = dk.Robot.from_poe(S, M, form="space")

# Section 3: Js = [xi_1, Ad_{T_1} xi_2, ..., Ad_{T_(n-1)} xi_n], T_k = e^{[xi_1] q_1} ... e^{[xi_k] q_k}.
T_k = np.eye(4)
columns = []
for xi, q_k in zip(S, q):
    columns.append(dk.se3.adjoint(T_k) @ xi)
    T_k = T_k @ dk.se3.exp(xi * q_k)
J_space = arm.jacobian(q, frame="space")
assert np.allclose(J_space, np.array(columns).T, atol=1e-12)
assert np.allclose(J_space, V_s, atol=1e-8)  # [V_s] = Tdot T^-1
assert np.allclose(puma.jacobian(q, frame="space"), J_space, atol=1e-12)  # the DH model, same robot
# --8<-- [end:space]

# --8<-- [start:body]
# Section 4, corrected (docs/errata.md, item 3): with B_i = Ad_{M^-1} S_i,
# Jb_i = Ad_{e^{-[B_n] q_n} ... e^{-[B_(i+1)] q_(i+1)}} B_i and Jb_n = B_n.
B = np.array([dk.se3.adjoint(np.linalg.inv(M)) @ xi for xi in S])
arm_body = dk.Robot.from_poe(B, M, form="body")
J_body = arm_body.jacobian(q, frame="body")
later = np.eye(4)
columns = []
for B_i, q_i in zip(B[::-1], q[::-1]):
    columns.append(dk.se3.adjoint(later) @ B_i)
    later = later @ dk.se3.exp(-B_i * q_i)
assert np.allclose(J_body, np.array(columns[::-1]).T, atol=1e-12)
assert np.allclose(J_body, V_b, atol=1e-8)  # [V_b] = T^-1 Tdot
assert np.allclose(J_body, dk.se3.adjoint(np.linalg.inv(T)) @ J_space, atol=1e-12)  # Jb = Ad_{T^-1} Js
# --8<-- [end:body]

# --8<-- [start:dh-jacobian]
# Section 5: the DH column (z_(j-1), z_(j-1) x (o_n - o_(j-1))) of each revolute joint.
frames = dh_frames(q)
z, o, p = frames[:-1, :3, 2], frames[:-1, :3, 3], frames[-1, :3, 3]
J_dh = np.vstack([z.T, np.cross(z, p - o).T])
J_hybrid = puma.jacobian(q, frame="hybrid")
assert np.allclose(J_hybrid, J_dh, atol=1e-12)
assert np.allclose(J_hybrid[3:], p_dot, atol=1e-8)  # the velocity of the end-effector origin
# --8<-- [end:dh-jacobian]

# --8<-- [start:relation]
# Section 6, corrected (docs/errata.md, item 1): the DH Jacobian is not Js; it is Js with
# its reference point moved from the world origin to p, or Jb turned to world axes.
shift = np.block([[np.eye(3), np.zeros((3, 3))], [-dk.so3.hat(p), np.eye(3)]])
R = T[:3, :3]
assert np.abs(J_dh - J_space).max() > 0.5
assert np.allclose(J_dh, shift @ J_space, atol=1e-12)
assert np.allclose(J_dh, np.kron(np.eye(2), R) @ J_body, atol=1e-12)
# They agree only where p = 0: here, with a base that puts the end effector at the world origin.
at_origin = dk.Robot.from_poe(S, M, form="space", base=np.linalg.inv(T))
assert np.allclose(at_origin.fk(q), np.eye(4), atol=1e-12)
assert np.allclose(at_origin.jacobian(q, "hybrid"), at_origin.jacobian(q, "space"), atol=1e-12)
# --8<-- [end:relation]

print("largest |J_dh - J_space|:", np.abs(J_dh - J_space).max().round(4))
print("Sections 3 to 6 checked on the PUMA 560")
