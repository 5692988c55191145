"""Typed use of diffkin, for ``mypy --strict`` (test_types.py): every call here must check,
and each ``assert_type`` says what the stubs of diffkin._core and the package's annotations
give (a missing stub would give Any, which assert_type refuses). It also runs as a script."""

from __future__ import annotations

import pickle
from typing import Any, assert_type

import diffkin as dk
import numpy as np
from numpy.typing import NDArray

robot = dk.load("puma560")
assert_type(robot, dk.Robot)
q = np.array([0.0, -0.5, 0.8, 0.0, 0.6, 0.0])

assert_type(robot.fk(q), NDArray[np.float64])
assert_type(robot.jacobian(q, frame="hybrid", order="vw"), NDArray[np.float64])
assert_type(robot.jacobian(q, "body"), NDArray[np.float64])
assert_type(robot.frames(q), NDArray[np.float64])
assert_type(robot.screws("body"), NDArray[np.float64])
assert_type(robot.home(), NDArray[np.float64])
assert_type(robot.to_poe("space"), dk.Robot)
assert_type(robot.dof, int)
assert_type(robot.name, str)
assert_type(robot.joint_names, list[str])
assert_type(robot.joint_types, list[str])
assert_type(robot == robot.to_poe(), bool)

frame: dk.Frame = "space"
order: dk.Order = "wv"
J_out = np.empty((6, robot.dof))
assert_type(robot.jacobian(q, frame, order, out=J_out), NDArray[np.float64])

planar = dk.Robot.from_dh([[1.0, 0.0, 0.0, 0.0], [0.8, 0.0, 0.0, 0.0]], convention="standard", name="planar 2R")
screw = dk.Robot.from_poe([[0.0, 0.0, 1.0, 0.0, 0.0, 0.1]], np.eye(4), form="body")
assert_type(planar, dk.Robot)
assert_type(screw, dk.Robot)

report = dk.check(robot, q, frame="hybrid")
assert_type(report, dk.CheckReport)
assert_type(report.passed, bool)
assert_type(dk.equivalent(robot, robot.to_poe()), dk.EquivalenceReport)
assert_type(dk.ellipsoid(planar, [0.5, -0.3], kind="force"), dk.Ellipsoid)
assert_type(dk.hessian(robot, q, "body"), NDArray[np.float64])
assert_type(dk.jacobian_dot(robot, q, np.ones(6), "hybrid", "vw"), NDArray[np.float64])
assert_type(dk.analytic_jacobian(robot, q, "quat"), NDArray[np.float64])
manipulability: Any = dk.manipulability(robot, q, measure="condition", part="full", length=0.5)
steps_by_index = {1: 20, 2: 10}  # a grid's joints in a dict made before the call
steps_by_name = {name: 5 for name in robot.variable_names[:2]}
assert_type(dk.sweeps.Grid(steps_by_index), dk.sweeps.Grid)
assert_type(dk.sweeps.Grid(steps_by_name), dk.sweeps.Grid)

assert_type(dk.models(), list[str])
model = dk.to_model(robot)
assert_type(model, dict[str, Any])
assert_type(dk.to_urdf(robot), str)
assert_type(dk.load_model(model), dk.Robot)

copy = pickle.loads(pickle.dumps(robot))
assert copy == robot
