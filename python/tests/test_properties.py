"""Properties over random chains (hypothesis): the exact frame relations, DH equals its
PoE form, every Jacobian against finite differences of FK on SE(3), exp/log round trips."""

from __future__ import annotations

import diffkin as dk
import numpy as np
from conftest import finite_difference
from hypothesis import given, settings
from hypothesis import strategies as st

angles = st.floats(-np.pi, np.pi)
lengths = st.floats(-0.5, 0.5)


@st.composite
def rigid_transforms(draw) -> np.ndarray:
    rotation = dk.so3.exp(draw(st.lists(st.floats(-3, 3), min_size=3, max_size=3)))
    T = np.eye(4)
    T[:3, :3] = rotation
    T[:3, 3] = draw(st.lists(lengths, min_size=3, max_size=3))
    return T


@st.composite
def dh_robots(draw) -> dk.Robot:
    n = draw(st.integers(1, 8))
    joints = [
        {
            "type": draw(st.sampled_from(["revolute", "revolute", "prismatic"])),
            "a": draw(lengths),
            "alpha": draw(angles),
            "d": draw(lengths),
            "theta": draw(angles),
        }
        for _ in range(n)
    ]
    return dk.Robot.from_dh(
        joints,
        convention=draw(st.sampled_from(["standard", "modified"])),
        base=draw(rigid_transforms()),
        tool=draw(rigid_transforms()),
    )


@st.composite
def unit_vectors(draw) -> np.ndarray:
    v = np.array(draw(st.lists(st.floats(-1, 1), min_size=3, max_size=3)))
    return v / np.linalg.norm(v) if np.linalg.norm(v) > 0.1 else np.array([0.0, 0.0, 1.0])


@st.composite
def poe_robots(draw) -> dk.Robot:
    screws = []
    for _ in range(draw(st.integers(1, 8))):
        w = draw(unit_vectors())
        kind = draw(st.sampled_from(["revolute", "screw", "prismatic"]))
        if kind == "prismatic":
            screws.append(np.concatenate([np.zeros(3), w]))
        else:
            r = np.array(draw(st.lists(lengths, min_size=3, max_size=3)))
            pitch = draw(st.floats(-0.5, 0.5)) if kind == "screw" else 0.0
            screws.append(np.concatenate([w, -np.cross(w, r) + pitch * w]))
    return dk.Robot.from_poe(
        screws,
        draw(rigid_transforms()),
        form=draw(st.sampled_from(["space", "body"])),
        base=draw(rigid_transforms()),
        tool=draw(rigid_transforms()),
    )


robots = st.one_of(dh_robots(), poe_robots())


def joint_values(robot: dk.Robot, draw) -> np.ndarray:
    return np.array(draw(st.lists(angles, min_size=robot.dof, max_size=robot.dof)))


@settings(max_examples=150, deadline=None)
@given(robots, st.data())
def test_frame_relations(robot: dk.Robot, data) -> None:
    q = joint_values(robot, data.draw)
    T = robot.fk(q)
    J_space, J_body, J_hybrid = (robot.jacobian(q, f) for f in ("space", "body", "hybrid"))
    np.testing.assert_allclose(J_body, dk.se3.adjoint(dk.se3.inverse(T)) @ J_space, atol=1e-11)
    shift = np.eye(6)
    shift[3:, :3] = -dk.so3.hat(T[:3, 3])
    np.testing.assert_allclose(J_hybrid, shift @ J_space, atol=1e-11)
    rotate = np.kron(np.eye(2), T[:3, :3])
    np.testing.assert_allclose(J_hybrid, rotate @ J_body, atol=1e-11)


@settings(max_examples=100, deadline=None)
@given(robots, st.data(), st.sampled_from(["space", "body", "hybrid"]))
def test_jacobian_matches_finite_differences(robot: dk.Robot, data, frame: str) -> None:
    q = joint_values(robot, data.draw)
    qdot = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=robot.dof, max_size=robot.dof)))
    J = robot.jacobian(q, frame)
    J_fd = finite_difference(robot, q, frame)
    np.testing.assert_allclose(J, J_fd, atol=1e-6)
    np.testing.assert_allclose(J @ qdot, J_fd @ qdot, atol=1e-6)


@settings(max_examples=100, deadline=None)
@given(dh_robots(), st.data(), st.sampled_from(["space", "body"]))
def test_dh_robot_equals_its_poe_form(robot: dk.Robot, data, form: str) -> None:
    poe = robot.to_poe(form)
    q = joint_values(robot, data.draw)
    np.testing.assert_allclose(poe.fk(q), robot.fk(q), atol=1e-11)
    for frame in ("space", "body", "hybrid"):
        np.testing.assert_allclose(poe.jacobian(q, frame), robot.jacobian(q, frame), atol=1e-11)


@settings(max_examples=50, deadline=None)
@given(robots, st.data())
def test_fk_is_the_product_of_exponentials(robot: dk.Robot, data) -> None:
    q = joint_values(robot, data.draw)
    product = np.eye(4)
    for S, qi in zip(robot.screws("space"), q):
        product = product @ dk.se3.exp(S * qi)
    np.testing.assert_allclose(robot.fk(q), robot.base @ product @ robot.home() @ robot.tool, atol=1e-11)


@settings(max_examples=200, deadline=None)
@given(
    unit_vectors(),
    st.sampled_from([0.0, 1e-12, 1e-7, 1e-4, 0.0099, 1e-2, 0.3, 2.0, np.pi - 1e-7, np.pi]),
    st.lists(st.floats(-2, 2), min_size=3, max_size=3),
)
def test_exp_log_round_trips(axis: np.ndarray, angle: float, v: list) -> None:
    R = dk.so3.exp(axis * angle)
    w = dk.so3.log(R)
    assert np.all(np.isfinite(w))
    assert abs(np.linalg.norm(w) - angle) < 1e-9
    np.testing.assert_allclose(dk.so3.exp(w), R, atol=1e-12)
    V = np.concatenate([axis * angle, v])
    T = dk.se3.exp(V)
    np.testing.assert_allclose(dk.se3.exp(dk.se3.log(T)), T, atol=1e-10)
    np.testing.assert_allclose(dk.so3.vee(dk.so3.hat(v)), v)
    np.testing.assert_allclose(dk.se3.vee(dk.se3.hat(V)), V)
