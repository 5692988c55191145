"""The lesson's planar 2R arm and its four errata (../shared/reference/ERRATA.md), against
closed forms."""

from __future__ import annotations

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS

L1, L2 = 1.0, 0.8
Q = np.array([0.5, -0.3])


def planar_closed_form(q1: float, q2: float) -> np.ndarray:
    """Section 7: rows (omega_z, v_x, v_y), differentiated by hand from p(q1, q2)."""
    return np.array(
        [
            [1.0, 1.0],
            [-L1 * np.sin(q1) - L2 * np.sin(q1 + q2), -L2 * np.sin(q1 + q2)],
            [L1 * np.cos(q1) + L2 * np.cos(q1 + q2), L2 * np.cos(q1 + q2)],
        ]
    )


def planar_rows(J: np.ndarray) -> np.ndarray:
    return J[[dk.ANGULAR + 2, dk.LINEAR + 0, dk.LINEAR + 1]]


@pytest.fixture
def arm() -> dk.Robot:
    return dk.load(MODELS / "planar2r.json")


@pytest.fixture
def arm_poe() -> dk.Robot:
    return dk.Robot.from_poe(
        [[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -L1, 0]], [[1, 0, 0, L1 + L2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    )


@pytest.mark.parametrize("q", [Q, np.zeros(2), np.array([np.pi, 0.2]), np.array([-2.0, 1.5])])
def test_section7_planar_jacobian_is_the_hybrid_one(arm: dk.Robot, arm_poe: dk.Robot, q: np.ndarray) -> None:
    for robot in (arm, arm_poe):
        np.testing.assert_allclose(planar_rows(robot.jacobian(q, "hybrid")), planar_closed_form(*q), atol=1e-14)


def test_erratum1_space_jacobian_is_not_the_dh_one(arm: dk.Robot, arm_poe: dk.Robot) -> None:
    for robot in (arm, arm_poe):
        J_space, J_hybrid = robot.jacobian(Q, "space"), robot.jacobian(Q, "hybrid")
        np.testing.assert_allclose(planar_rows(J_space), [[1, 1], [0, np.sin(0.5)], [0, -np.cos(0.5)]], atol=1e-14)
        np.testing.assert_allclose(planar_rows(J_hybrid), [[1, 1], [-0.6384, -0.1589], [1.6616, 0.7841]], atol=1e-4)
        assert np.abs(J_space - J_hybrid).max() > 0.5
        p = robot.fk(Q)[:3, 3]
        shift = np.eye(6)
        shift[3:, :3] = -dk.so3.hat(p)
        np.testing.assert_allclose(J_hybrid, shift @ J_space, atol=1e-14)


def test_erratum1_problem2_transports_the_home_twist_once(arm_poe: dk.Robot) -> None:
    xi2_home = np.array([0, 0, 1, 0, -L1, 0])
    T1 = dk.se3.exp(np.array([0, 0, 1, 0, 0, 0]) * Q[0])
    z, o1 = np.array([0, 0, 1.0]), np.array([L1 * np.cos(Q[0]), L1 * np.sin(Q[0]), 0])
    column = np.concatenate([z, -np.cross(z, o1)])
    np.testing.assert_allclose(dk.se3.adjoint(T1) @ xi2_home, column, atol=1e-15)
    np.testing.assert_allclose(arm_poe.jacobian(Q, "space")[:, 1], column, atol=1e-14)
    p = arm_poe.fk(Q)[:3, 3]
    np.testing.assert_allclose(arm_poe.jacobian(Q, "hybrid")[3:, 1], np.cross(z, p - o1), atol=1e-14)


def test_erratum2_section8_prints_the_space_jacobian(arm_poe: dk.Robot) -> None:
    J_space = arm_poe.jacobian(Q, "space")
    np.testing.assert_array_equal(J_space[3:, 0], 0.0)
    assert np.abs(planar_rows(J_space) - planar_closed_form(*Q)).max() > 0.5


def test_erratum3_body_columns_use_the_later_joints(arm: dk.Robot) -> None:
    body = arm.to_poe("body")
    B = body.screws("body")
    np.testing.assert_allclose(B, [[0, 0, 1, 0, L1 + L2, 0], [0, 0, 1, 0, L2, 0]], atol=1e-15)
    J_body = body.jacobian(Q, "body")
    correct = dk.se3.adjoint(dk.se3.exp(-B[1] * Q[1])) @ B[0]
    np.testing.assert_allclose(correct, [0, 0, 1, L1 * np.sin(Q[1]), L2 + L1 * np.cos(Q[1]), 0], atol=1e-15)
    np.testing.assert_allclose(J_body[:, 0], correct, atol=1e-14)
    np.testing.assert_allclose(J_body[:, 1], B[1], atol=1e-14)
    lesson_formula = dk.se3.adjoint(dk.se3.exp(-B[0] * Q[0])) @ B[0]
    np.testing.assert_allclose(lesson_formula, [0, 0, 1, 0, 1.8, 0], atol=1e-15)
    assert np.abs(lesson_formula - J_body[:, 0]).max() > 0.2


def test_erratum4_non_unit_screws(arm_poe: dk.Robot) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        dk.Robot.from_poe([[0, 0, 2, 0, -2, 0]], np.eye(4))
    assert error.value.code == "bad_screw_axis"
    S = np.array([0, 0, 1, 0, -L1, 0])
    np.testing.assert_allclose(dk.se3.exp(2 * S * 0.4), dk.se3.exp(S * 0.8), atol=1e-15)
