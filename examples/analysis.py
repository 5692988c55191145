"""The examples of docs/analysis.md, each asserting its result (make test runs this file)."""

import math

import diffkin as dk
import numpy as np
from numpy.typing import NDArray

# --- Check the Jacobians against finite differences of FK ------------------------------
puma = dk.load("puma560")
q = np.array([0.1, -0.5, 0.8, 0.3, 0.6, -0.2])

report = dk.check(puma, q)  # J, J-dot and the Hessian, three frames
assert report.passed
print(report)  # a table: error / tolerance per column

# --- Check your own Jacobian, and find out which frame it is in ------------------------
arm = dk.load("planar2r")  # the lesson's planar 2R, l1 = 1, l2 = 0.8
q_arm = np.array([0.5, -0.3])


def my_dh_jacobian(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """The DH column formula (z_{j-1}, z_{j-1} x (o_n - o_{j-1})), written by hand."""
    frames = arm.frames(q)
    p = frames[-1][:3, 3]
    return np.array([np.concatenate([T[:3, 2], np.cross(T[:3, 2], p - T[:3, 3])]) for T in frames[:-1]]).T


claimed = dk.check(arm, q_arm, jacobian=my_dh_jacobian, frame="space")  # the lesson's Section 6 claim
assert not claimed.passed  # refuted: it is not the space Jacobian
found = dk.check(arm, q_arm, jacobian=my_dh_jacobian)  # no frame: compare with all
assert found.matches == [("hybrid", "wv")]  # it is the hybrid one

# --- Are two descriptions the same robot? ----------------------------------------------
assert dk.equivalent(puma, puma.to_poe("body")).equivalent
base = np.eye(4)
base[:3, 3] = [0.5, 0.0, 0.2]  # the same arm on another base
moved = dk.Robot.from_poe(puma.screws("space"), puma.home(), base=base)
assert not dk.equivalent(puma, moved).equivalent
fitted = dk.equivalent(puma, moved, base_offset=True)
assert fitted.equivalent and fitted.base_offset is not None and np.allclose(fitted.base_offset, base)

# --- Manipulability: translational by default; the metre/radian trap -------------------
XY = [dk.LINEAR, dk.LINEAR + 1]  # the planar arm's rows v_x, v_y
w = dk.manipulability(arm, q_arm)  # Yoshikawa, translational rows
assert math.isclose(w, 1.0 * 0.8 * abs(math.sin(-0.3)), abs_tol=1e-12)  # l1 l2 |sin q2|
assert math.isclose(dk.manipulability(arm, q_arm, "yoshikawa", XY), w, abs_tol=1e-15)
kappa = dk.manipulability(puma, q, "condition")
assert kappa > 1 and math.isclose(dk.manipulability(puma, q, "inverse_condition"), 1 / kappa)
full = dk.manipulability(puma, q, "isotropy", "full", length=0.5)  # L = 0.5 m scales v
assert 0 < full <= 1
gradient = dk.manipulability_gradient(arm, q_arm, "yoshikawa", XY)  # (n,), from the Hessian
assert np.allclose(gradient, [0.0, 1.0 * 0.8 * math.cos(-0.3) * math.copysign(1, math.sin(-0.3))])

# --- Ellipsoids: axes are the left singular vectors ------------------------------------
velocity = dk.ellipsoid(arm, q_arm, "velocity")
force = dk.ellipsoid(arm, q_arm, "force")
assert np.allclose(force.lengths[:2], 1 / velocity.lengths[:2])
assert velocity.lengths[2] == 0.0  # a planar arm's ellipse is flat along z

# --- Singularities ---------------------------------------------------------------------
s = dk.singularities(arm, [0.7, 0.0], part=XY)  # q2 = 0: stretched out
assert s.singular and s.rank == 1
assert np.allclose(s.lost_directions[XY, 0], [math.cos(0.7), math.sin(0.7)])  # radial
wrist = dk.singularities(puma, [0.4, -0.9, 0.6, 1.1, 0.0, -0.5])  # q5 = 0
assert wrist.rank == 5 and wrist.joints_involved == [3, 5]  # joints 4 and 6

# --- J-dot and the Hessian -------------------------------------------------------------
qdot = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])
J_dot = dk.jacobian_dot(puma, q, qdot, frame="hybrid")  # (6, n)
H = dk.hessian(puma, q, frame="hybrid")  # (n, 6, n), H[k] = dJ/dq_k
assert np.allclose(J_dot, np.einsum("krc,k->rc", H, qdot))
h = 1e-6
assert np.allclose(
    J_dot, (puma.jacobian(q + h * qdot, "hybrid") - puma.jacobian(q - h * qdot, "hybrid")) / (2 * h), atol=1e-8
)

# --- Analytic Jacobians and representation singularities -------------------------------
J_rpy = dk.analytic_jacobian(puma, q, "rpy")  # rows (roll, pitch, yaw rates, pdot)
J_quat = dk.analytic_jacobian(puma, q, "quat")  # (7, n)
assert J_rpy.shape == (6, 6) and J_quat.shape == (7, 6)
pitcher = dk.Robot.from_poe([[0, 1, 0, 0, 0, 0]], np.eye(4))  # R = Ry(q): pitch = q
try:
    dk.analytic_jacobian(pitcher, [math.pi / 2], "zyx")
    raise AssertionError("ZYX Euler angles are singular at pitch = pi/2")
except dk.DiffkinError as error:
    assert error.code == "representation_singular"
assert dk.analytic_jacobian(pitcher, [math.pi / 2], "quat").shape == (7, 1)  # no singularity
print("examples/analysis.py: every example holds")
