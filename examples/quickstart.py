"""The README's Python example, run by the tests."""

import diffkin as dk
import numpy as np

robot = dk.load("puma560")  # a built-in model (standard DH), by name
q = np.array([0.0, -0.5, 0.8, 0.0, 0.6, 0.0])  # radians

T_w_e = robot.fk(q)  # (4, 4) end-effector pose
J_space = robot.jacobian(q, frame="space")  # (6, 6), rows (omega, v)
J_hybrid = robot.jacobian(q, frame="hybrid", order="vw")  # = Pinocchio LOCAL_WORLD_ALIGNED, roboticstoolbox jacob0

Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (1000, 6))
J_batch = robot.jacobian(Q, frame="body")  # (1000, 6, 6)
robot.jacobian(Q, frame="body", out=J_batch)  # the same, into an array you keep

poe = robot.to_poe(form="space")  # the same robot as PoE screws
assert np.allclose(poe.jacobian(q, frame="space"), J_space)
print(poe.screws("space").round(4))
