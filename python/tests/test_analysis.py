"""diffkin.analysis: the peer vectors of spec/vectors/analysis, finite differences, closed forms
of known singularities, check() catching wrong Jacobians, equivalent(), and input errors."""

from __future__ import annotations

import json
import math

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS, SPEC
from hypothesis import given, settings
from hypothesis import strategies as st

ANALYSIS = SPEC / "vectors" / "analysis"
FRAMES = ("space", "body", "hybrid")
MEASURES = ("yoshikawa", "condition", "inverse_condition", "min_singular_value", "isotropy")
REPRESENTATIONS = ("rpy", "zyx", "exp", "quat")
XY = [dk.LINEAR, dk.LINEAR + 1]
L1, L2 = 1.0, 0.8
UR5_ROWS = [
    (0.0, math.pi / 2, 0.089159, 0.0),
    (-0.425, 0.0, 0.0, 0.0),
    (-0.39225, 0.0, 0.0, 0.0),
    (0.0, math.pi / 2, 0.10915, 0.0),
    (0.0, -math.pi / 2, 0.09465, 0.0),
    (0.0, 0.0, 0.0823, 0.0),
]
UR5_A2, UR5_A3, UR5_D5 = -0.425, -0.39225, 0.09465


def swap(J: np.ndarray) -> np.ndarray:
    """Order wv <-> vw along the row axis (axis -2)."""
    return np.concatenate([J[..., 3:, :], J[..., :3, :]], axis=-2)


def load_vectors(stem: str) -> dict:
    return json.loads((ANALYSIS / f"{stem}.json").read_text())


def vector_cases(stem: str):
    """(model, case, tolerance) of every case; the tests build the robot (parameters hold no Robot)."""
    data = load_vectors(stem)
    for group in data["groups"]:
        for case in group["cases"]:
            yield pytest.param(group["model"], case, data["tolerance"]["abs"], id=case["id"])


def ur5() -> dk.Robot:
    return dk.Robot.from_dh(UR5_ROWS, name="UR5")


def model_paths() -> list:
    return sorted(MODELS.glob("*.json"))


def model_robots() -> list[dk.Robot]:
    return [dk.load(path) for path in model_paths()]


def random_robot(seed: int) -> dk.Robot:
    """A random DH (standard or modified) or PoE (space or body, with screw and prismatic
    joints) robot with a random base and tool."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))

    def pose() -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = dk.so3.exp(rng.normal(size=3))
        T[:3, 3] = rng.normal(size=3) * 0.5
        return T

    kind = seed % 3
    if kind < 2:
        joints = [
            {
                "type": "prismatic" if rng.random() < 0.25 else "revolute",
                "a": rng.uniform(-0.5, 0.5),
                "alpha": rng.uniform(-3, 3),
                "d": rng.uniform(-0.5, 0.5),
                "theta": rng.uniform(-3, 3),
            }
            for _ in range(n)
        ]
        return dk.Robot.from_dh(joints, convention="standard" if kind == 0 else "modified", base=pose(), tool=pose())
    screws = []
    for _ in range(n):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        r = rng.normal(size=3)
        choice = rng.integers(0, 4)
        if choice == 0:
            screws.append(np.concatenate([np.zeros(3), w]))
        else:
            pitch = 0.3 * rng.normal() if choice == 1 else 0.0
            screws.append(np.concatenate([w, -np.cross(w, r) + pitch * w]))
    return dk.Robot.from_poe(screws, pose(), form="space" if seed % 2 else "body", base=pose(), tool=pose())


def random_q(robot: dk.Robot, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(-math.pi, math.pi, robot.dof)


def fd_jacobian_derivative(
    robot: dk.Robot, q: np.ndarray, frame: str, direction: np.ndarray, h: float = 1e-6
) -> np.ndarray:
    return (robot.jacobian(q + h * direction, frame) - robot.jacobian(q - h * direction, frame)) / (2 * h)


# ----------------------------------------------------------------------------------------
# The vector files


def test_vector_files_explain_themselves() -> None:
    files = sorted(ANALYSIS.glob("*.json"))
    assert {path.stem for path in files} >= {"jacobian_dot", "hessian", "manipulability", "analytic_jacobian"}
    for path in files:
        data = json.loads(path.read_text())
        assert data["schema"] == "diffkin-analysis-vectors/1"
        assert data["generator"] == "spec/generate_analysis_vectors.py"
        assert {"pin", "rtb"} <= set(data["peers"])
        assert data["number_of_cases"] == sum(len(g["cases"]) for g in data["groups"])
        flags = {flag for g in data["groups"] for c in g["cases"] for flag in c["flags"]}
        assert flags <= set(data["notes"]), f"{path.name}: flags without a note: {flags - set(data['notes'])}"
        names = {g["model"]["name"] for g in data["groups"]}
        assert {"planar 2R", "PUMA 560", "Franka Emika Panda", "Stanford arm", "UR5"} <= names
        for g in data["groups"]:
            for c in g["cases"]:
                assert c["id"] and c["comment"] and c["agreed_by"]


@pytest.mark.parametrize("model, case, tol", list(vector_cases("jacobian_dot")))
def test_jacobian_dot_vectors(model: dict, case: dict, tol: float) -> None:
    robot = dk.load_model(model, source=case["id"])
    for frame in FRAMES:
        expected = np.array(case[f"Jdot_{frame}"])
        np.testing.assert_allclose(
            dk.jacobian_dot(robot, case["q"], case["qdot"], frame), expected, rtol=0, atol=tol, err_msg=frame
        )
        np.testing.assert_allclose(
            dk.jacobian_dot(robot, case["q"], case["qdot"], frame, order="vw"),
            swap(expected),
            rtol=0,
            atol=tol,
            err_msg=frame + " vw",
        )
    assert len(case["agreed_by"]["Jdot_hybrid"]) >= 2


@pytest.mark.parametrize("model, case, tol", list(vector_cases("hessian")))
def test_hessian_vectors(model: dict, case: dict, tol: float) -> None:
    robot = dk.load_model(model, source=case["id"])
    for frame in FRAMES:
        expected = np.array(case[f"H_{frame}"])
        assert expected.shape == (robot.dof, 6, robot.dof)
        np.testing.assert_allclose(dk.hessian(robot, case["q"], frame), expected, rtol=0, atol=tol, err_msg=frame)
        np.testing.assert_allclose(dk.hessian(robot, case["q"], frame, order="vw"), swap(expected), rtol=0, atol=tol)


@pytest.mark.parametrize("model, case, tol", list(vector_cases("manipulability")))
def test_manipulability_vectors(model: dict, case: dict, tol: float) -> None:
    robot = dk.load_model(model, source=case["id"])
    q = np.array(case["q"])
    np.testing.assert_allclose(robot.jacobian(q, "hybrid"), case["J_hybrid"], rtol=0, atol=tol)
    assert dk.singularities(robot, q).rank == case["rank"]
    assert dk.singularities(robot, q).singular == (case["rank"] < min(6, robot.dof))
    if case["rank"] < min(6, robot.dof):
        assert "singular" in case["flags"]
    for task in case["tasks"]:
        part, length = task["part"], task["length"]
        for measure in MEASURES:
            value = dk.manipulability(robot, q, measure, part, length)
            expected = task["measures"][measure]
            if expected is None:  # a singular task: infinite condition number, isotropy zero up to rounding
                assert value > 1e12 if measure == "condition" else value < 1e-4, (measure, part)
            else:
                assert value == pytest.approx(expected, abs=tol), (measure, part, length)
        singular_values = dk.ellipsoid(robot, q, part=part, length=length).singular_values
        np.testing.assert_allclose(
            singular_values[: len(task["singular_values"])], task["singular_values"], rtol=0, atol=tol
        )
        if "yoshikawa_gradient" in task:
            np.testing.assert_allclose(
                dk.manipulability_gradient(robot, q, "yoshikawa", part), task["yoshikawa_gradient"], rtol=0, atol=tol
            )


@pytest.mark.parametrize("model, case, tol", list(vector_cases("analytic_jacobian")))
def test_analytic_jacobian_vectors(model: dict, case: dict, tol: float) -> None:
    robot = dk.load_model(model, source=case["id"])
    errors = case.get("expected_error", {})
    for representation in REPRESENTATIONS:
        if representation in errors:
            with pytest.raises(dk.DiffkinError) as error:
                dk.analytic_jacobian(robot, case["q"], representation)
            assert error.value.code == errors[representation]
            continue
        expected = np.array(case[f"J_{representation}"])
        np.testing.assert_allclose(
            dk.analytic_jacobian(robot, case["q"], representation), expected, rtol=0, atol=tol, err_msg=representation
        )
        m = 4 if representation == "quat" else 3
        reordered = np.vstack([expected[m:], expected[:m]])
        np.testing.assert_allclose(
            dk.analytic_jacobian(robot, case["q"], representation, order="vw"), reordered, rtol=0, atol=tol
        )


# ----------------------------------------------------------------------------------------
# J-dot, Hessian and gradients against finite differences


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10**6))
def test_jacobian_dot_and_hessian_match_finite_differences(seed: int) -> None:
    robot = random_robot(seed)
    rng = np.random.default_rng(seed)
    q, qdot = random_q(robot, rng), rng.uniform(-1, 1, robot.dof)
    for frame in FRAMES:
        H = dk.hessian(robot, q, frame)
        Jdot = dk.jacobian_dot(robot, q, qdot, frame)
        np.testing.assert_allclose(Jdot, fd_jacobian_derivative(robot, q, frame, qdot), rtol=0, atol=1e-6)
        np.testing.assert_allclose(Jdot, np.einsum("krc,k->rc", H, qdot), rtol=0, atol=1e-12)
        for k in range(robot.dof):
            np.testing.assert_allclose(
                H[k],
                fd_jacobian_derivative(robot, q, frame, np.eye(robot.dof)[k]),
                rtol=0,
                atol=1e-6,
                err_msg=f"{frame} H[{k}]",
            )


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6))
def test_frame_relations_hold_for_the_derivatives(seed: int) -> None:
    """Jb = Ad(T^-1) Js gives dJb/dt = Ad(T^-1) (dJs/dt - ad(V_s) Js), V_s = Js qdot."""
    robot = random_robot(seed)
    rng = np.random.default_rng(seed + 1)
    q, qdot = random_q(robot, rng), rng.uniform(-1, 1, robot.dof)
    J_space = robot.jacobian(q, "space")
    w, v = J_space[:3] @ qdot, J_space[3:] @ qdot
    ad = np.block([[dk.so3.hat(w), np.zeros((3, 3))], [dk.so3.hat(v), dk.so3.hat(w)]])
    expected = dk.se3.adjoint(dk.se3.inverse(robot.fk(q))) @ (dk.jacobian_dot(robot, q, qdot, "space") - ad @ J_space)
    np.testing.assert_allclose(dk.jacobian_dot(robot, q, qdot, "body"), expected, rtol=0, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from(MEASURES), st.sampled_from(["translational", "rotational", "full"]))
def test_manipulability_gradients_match_finite_differences(seed: int, measure: str, part: str) -> None:
    robot = random_robot(seed)
    rng = np.random.default_rng(seed)
    q = random_q(robot, rng)
    length = 0.7 if part == "full" else None
    try:
        gradient = dk.manipulability_gradient(robot, q, measure, part, length)
    except dk.DiffkinError as error:
        assert error.code == "not_differentiable"
        return
    h = 1e-6
    value = dk.manipulability(robot, q, measure, part, length)
    fd = np.array(
        [
            (
                dk.manipulability(robot, q + h * e, measure, part, length)
                - dk.manipulability(robot, q - h * e, measure, part, length)
            )
            / (2 * h)
            for e in np.eye(robot.dof)
        ]
    )
    np.testing.assert_allclose(gradient, fd, rtol=1e-5, atol=1e-6 * max(1.0, abs(value)))


def test_gradient_of_the_planar_arm_is_the_closed_form() -> None:
    arm = dk.load(MODELS / "planar2r.json")
    q = np.array([0.4, 1.1])
    assert dk.manipulability(arm, q, "yoshikawa", XY) == pytest.approx(L1 * L2 * abs(math.sin(q[1])), abs=1e-15)
    np.testing.assert_allclose(
        dk.manipulability_gradient(arm, q, "yoshikawa", XY), [0.0, L1 * L2 * math.cos(q[1])], atol=1e-14
    )
    # The translational rows include v_z = 0: the measure is that of the two directions it reaches.
    assert dk.manipulability(arm, q) == pytest.approx(L1 * L2 * abs(math.sin(q[1])), abs=1e-15)


def test_gradients_are_not_defined_at_a_singularity() -> None:
    arm = dk.load(MODELS / "planar2r.json")
    for measure in MEASURES:
        with pytest.raises(dk.DiffkinError, match="singular") as error:
            dk.manipulability_gradient(arm, [0.3, 0.0], measure, XY)
        assert error.value.code == "not_differentiable"


# ----------------------------------------------------------------------------------------
# Manipulability measures and ellipsoids


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6))
def test_measures_are_their_closed_forms(seed: int) -> None:
    robot = random_robot(seed)
    q = random_q(robot, np.random.default_rng(seed))
    J = robot.jacobian(q, "hybrid")
    for part, rows in dk.analysis.PARTS.items():
        s = np.linalg.svd(J[list(rows)], compute_uv=False)
        if s[-1] <= 1e-9 * s[0]:  # a singular task: the measures are zero (or infinite) up to rounding
            assert dk.manipulability(robot, q, "yoshikawa", part) <= 1e-9 * max(1.0, s[0]) ** len(s)
            assert dk.manipulability(robot, q, "inverse_condition", part) <= 1e-9
            assert dk.manipulability(robot, q, "condition", part) >= 1e9
            assert dk.manipulability(robot, q, "isotropy", part) <= 1e-5
            continue
        expected = {
            "yoshikawa": np.prod(s),
            "inverse_condition": s[-1] / s[0],
            "min_singular_value": s[-1],
            "isotropy": np.prod(s**2) ** (1 / len(s)) / np.mean(s**2),
        }
        for measure, value in expected.items():
            assert dk.manipulability(robot, q, measure, part) == pytest.approx(value, rel=1e-9, abs=1e-12)
            assert dk.manipulability(J, measure=measure, part=part) == pytest.approx(value, rel=1e-9, abs=1e-12)
        if s[-1] > 1e-6 * s[0]:
            assert dk.manipulability(robot, q, "condition", part) == pytest.approx(s[0] / s[-1], rel=1e-9)
        if len(rows) <= robot.dof:
            gram = J[list(rows)] @ J[list(rows)].T
            assert dk.manipulability(robot, q, "yoshikawa", part) == pytest.approx(
                math.sqrt(max(np.linalg.det(gram), 0.0)), abs=1e-7
            )


def test_body_and_hybrid_measures_agree_and_space_does_not() -> None:
    puma = dk.load(MODELS / "puma560.json")
    q = np.array([0.2, -0.6, 0.9, 0.3, 0.7, -0.4])
    for measure in MEASURES:
        assert dk.manipulability(puma, q, measure, frame="body") == pytest.approx(dk.manipulability(puma, q, measure))
    assert dk.manipulability(puma, q, frame="space") != pytest.approx(dk.manipulability(puma, q), rel=1e-3)


def test_the_characteristic_length_removes_the_unit_of_length() -> None:
    """Full-Jacobian measures change with the unit of length; with L in the same unit they do not."""
    puma = dk.load(MODELS / "puma560.json")
    in_mm = dk.Robot.from_dh(
        [
            [1000 * a, alpha, 1000 * d, theta]
            for a, alpha, d, theta in (
                (0.0, math.pi / 2, 0.67183, 0.0),
                (0.4318, 0.0, 0.0, 0.0),
                (0.0203, -math.pi / 2, 0.15005, 0.0),
                (0.0, math.pi / 2, 0.4318, 0.0),
                (0.0, -math.pi / 2, 0.0, 0.0),
                (0.0, 0.0, 0.0, 0.0),
            )
        ]
    )
    q = np.array([0.2, -0.6, 0.9, 0.3, 0.7, -0.4])
    for measure in MEASURES:
        unscaled_m, unscaled_mm = (
            dk.manipulability(puma, q, measure, "full"),
            dk.manipulability(in_mm, q, measure, "full"),
        )
        assert unscaled_m != pytest.approx(unscaled_mm, rel=1e-3), measure
        assert dk.manipulability(puma, q, measure, "full", length=0.5) == pytest.approx(
            dk.manipulability(in_mm, q, measure, "full", length=500.0), rel=1e-9
        ), measure


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from(["translational", "rotational", "full"]))
def test_ellipsoid_axes_are_the_singular_vectors(seed: int, part: str) -> None:
    robot = random_robot(seed)
    q = random_q(robot, np.random.default_rng(seed))
    A = robot.jacobian(q, "hybrid")[list(dk.analysis.PARTS[part])]
    velocity, force = dk.ellipsoid(robot, q, "velocity", part), dk.ellipsoid(robot, q, "force", part)
    k = A.shape[0]
    U, s, _ = np.linalg.svd(A)
    s_full = np.concatenate([s, np.zeros(k - len(s))])
    np.testing.assert_allclose(velocity.axes.T @ velocity.axes, np.eye(k), atol=1e-12)
    np.testing.assert_allclose(velocity.lengths, s_full, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(velocity.axes, force.axes)
    with np.errstate(divide="ignore"):
        np.testing.assert_allclose(force.lengths[s_full > 1e-9], 1 / s_full[s_full > 1e-9], rtol=1e-9)
    distinct = [i for i in range(len(s)) if all(abs(s[i] - s[j]) > 1e-6 for j in range(len(s)) if j != i)]
    for i in distinct:
        if s[i] > 1e-9:
            assert abs(abs(U[:, i] @ velocity.axes[:, i]) - 1.0) < 1e-6
            np.testing.assert_allclose(A @ A.T @ velocity.axes[:, i], s[i] ** 2 * velocity.axes[:, i], atol=1e-9)


def test_planar_ellipse_is_flat_along_z() -> None:
    arm = dk.load(MODELS / "planar2r.json")
    velocity, force = dk.ellipsoid(arm, [0.5, -0.3]), dk.ellipsoid(arm, [0.5, -0.3], kind="force")
    assert velocity.lengths[2] == 0.0 and math.isinf(force.lengths[2])
    np.testing.assert_allclose(abs(velocity.axes[:, 2]), [0, 0, 1], atol=1e-15)


def test_batches_equal_single_calls() -> None:
    puma = dk.load(MODELS / "puma560.json")
    rng = np.random.default_rng(4)
    Q, Qdot = rng.uniform(-3, 3, (5, 6)), rng.uniform(-1, 1, (5, 6))
    np.testing.assert_allclose(
        dk.manipulability(puma, Q, "isotropy"), [dk.manipulability(puma, q, "isotropy") for q in Q]
    )
    np.testing.assert_allclose(dk.manipulability(puma.jacobian(Q, "hybrid")), [dk.manipulability(puma, q) for q in Q])
    np.testing.assert_allclose(
        dk.jacobian_dot(puma, Q, Qdot, "body"), [dk.jacobian_dot(puma, q, v, "body") for q, v in zip(Q, Qdot)]
    )
    np.testing.assert_allclose(dk.hessian(puma, Q, "hybrid"), [dk.hessian(puma, q, "hybrid") for q in Q])
    np.testing.assert_allclose(
        dk.analytic_jacobian(puma, Q, "quat"), [dk.analytic_jacobian(puma, q, "quat") for q in Q]
    )
    np.testing.assert_allclose(dk.manipulability_gradient(puma, Q), [dk.manipulability_gradient(puma, q) for q in Q])


# ----------------------------------------------------------------------------------------
# Known singularities


def test_planar_2r_at_q2_zero_loses_the_radial_direction() -> None:
    arm = dk.load(MODELS / "planar2r.json")
    q1 = 0.7
    report = dk.singularities(arm, [q1, 0.0], part=XY)
    assert report.singular and report.rank == 1
    radial = np.zeros(6)
    radial[XY] = [math.cos(q1), math.sin(q1)]
    np.testing.assert_allclose(report.lost_directions[:, 0], radial, atol=1e-12)
    null = np.array([L2, -(L1 + L2)]) / math.hypot(L2, L1 + L2)
    assert abs(abs(report.null_directions[:, 0] @ null) - 1) < 1e-12
    assert report.joints_involved == [0, 1]
    assert not dk.singularities(arm, [q1, 0.4], part=XY).singular
    # In all six rows the 2R is never singular: the rank is its two joints.
    assert dk.singularities(arm, [q1, 0.0]).rank == 2


def test_puma_wrist_singularity_q5_zero() -> None:
    puma = dk.load(MODELS / "puma560.json")
    q = np.array([0.4, -0.9, 0.6, 1.1, 0.0, -0.5])
    report = dk.singularities(puma, q)
    assert report.singular and report.rank == 5
    np.testing.assert_allclose(report.null_directions[:, 0], np.array([0, 0, 0, 1, 0, -1]) / math.sqrt(2), atol=1e-12)
    assert report.joints_involved == [3, 5]
    J = puma.jacobian(q, "hybrid")
    u = report.lost_directions[:, 0]
    assert np.linalg.norm(u) == pytest.approx(1.0) and np.abs(u @ J).max() < 1e-12
    assert not dk.singularities(puma, q + 0.1).singular


def ur5_shoulder_q() -> np.ndarray:
    q3, c = 1.0, 0.05
    z = UR5_A2 + UR5_A3 * complex(math.cos(q3), math.sin(q3))
    q2 = math.acos(c / abs(z)) - math.atan2(z.imag, z.real)
    return np.array([0.4, q2, q3, math.asin(-c / UR5_D5) - q2 - q3, 0.9, -0.7])


def ur5_det(q: np.ndarray) -> float:
    """det J = -a2 a3 s3 s5 (a2 c2 + a3 c23 + d5 s234)."""
    return (
        -UR5_A2
        * UR5_A3
        * math.sin(q[2])
        * math.sin(q[4])
        * (UR5_A2 * math.cos(q[1]) + UR5_A3 * math.cos(q[1] + q[2]) + UR5_D5 * math.sin(q[1] + q[2] + q[3]))
    )


@pytest.mark.parametrize(
    "name, q, joints",
    [
        ("wrist", np.array([0.3, -1.1, 1.4, -0.6, 0.0, 0.8]), [1, 2, 3, 5]),
        ("elbow", np.array([0.3, -1.1, 0.0, -0.6, 0.9, 0.8]), [1, 2, 3]),
        ("shoulder", ur5_shoulder_q(), None),
    ],
)
def test_ur5_singularities(name: str, q: np.ndarray, joints: list[int] | None) -> None:
    arm = ur5()
    assert ur5_det(q) == pytest.approx(0.0, abs=1e-15)
    report = dk.singularities(arm, q)
    assert report.singular and report.rank == 5, name
    J = arm.jacobian(q, "hybrid")
    assert np.abs(J @ report.null_directions[:, 0]).max() < 1e-12
    assert np.abs(report.lost_directions[:, 0] @ J).max() < 1e-12
    if joints is not None:
        assert report.joints_involved == joints
    nearby = q + np.array([0.0, 0.05, 0.05, 0.05, 0.05, 0.0])
    assert not dk.singularities(arm, nearby).singular
    assert np.linalg.det(arm.jacobian(nearby, "hybrid")) == pytest.approx(ur5_det(nearby), abs=1e-12)


def test_redundant_arm_has_a_self_motion() -> None:
    panda = dk.load(MODELS / "panda.json")
    report = dk.singularities(panda, [0.1, -0.4, 0.3, -1.9, 0.2, 1.6, 0.5])
    assert not report.singular and report.rank == 6 and report.null_directions.shape == (7, 1)
    assert report.lost_directions.shape == (6, 0)


# ----------------------------------------------------------------------------------------
# Analytic Jacobians


def rotation(axis: str, angle: float) -> np.ndarray:
    return dk.so3.exp(angle * np.eye(3)["xyz".index(axis)])


@settings(max_examples=50, deadline=None)
@given(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))
def test_orientation_coordinates_are_independent_closed_forms(yaw: float, pitch: float, roll: float) -> None:
    R = rotation("z", yaw) @ rotation("y", pitch) @ rotation("x", roll)
    np.testing.assert_allclose(dk.analysis.orientation(R, "rpy"), [roll, pitch, yaw], atol=1e-9)
    np.testing.assert_allclose(dk.analysis.orientation(R, "zyx"), [yaw, pitch, roll], atol=1e-9)
    phi = dk.analysis.orientation(R, "exp")
    np.testing.assert_allclose(dk.so3.exp(phi), R, atol=1e-12)
    w, x, y, z = dk.analysis.orientation(R, "quat")
    quaternion_R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    np.testing.assert_allclose(quaternion_R, R, atol=1e-12)
    assert w >= 0
    assert dk.analysis.representation_margin(R, "zyx") == pytest.approx(math.cos(pitch), abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from(REPRESENTATIONS))
def test_analytic_jacobian_matches_finite_differences_of_the_representation(seed: int, representation: str) -> None:
    robot = random_robot(seed)
    q = random_q(robot, np.random.default_rng(seed))
    R = robot.fk(q)[:3, :3]
    if dk.analysis.representation_margin(R, representation) < 1e-3:
        return
    J_a = dk.analytic_jacobian(robot, q, representation)
    h = 1e-6
    for i in range(robot.dof):
        e = np.eye(robot.dof)[i] * h
        phi_plus = dk.analysis.orientation(robot.fk(q + e), representation)
        phi_minus = dk.analysis.orientation(robot.fk(q - e), representation)
        if representation in ("rpy", "zyx"):
            phi_minus = phi_plus - np.mod(phi_plus - phi_minus + np.pi, 2 * np.pi) + np.pi
        if representation == "quat" and phi_plus @ phi_minus < 0:
            phi_minus = -phi_minus
        p_dot = (robot.fk(q + e)[:3, 3] - robot.fk(q - e)[:3, 3]) / (2 * h)
        m = len(phi_plus)
        np.testing.assert_allclose(J_a[:m, i], (phi_plus - phi_minus) / (2 * h), atol=2e-5, err_msg=f"column {i}")
        np.testing.assert_allclose(J_a[m:, i], p_dot, atol=1e-6)


def test_zyx_is_singular_at_pitch_plus_minus_half_pi() -> None:
    arm = dk.Robot.from_poe([[0, 1, 0, 0, 0, 0]], np.eye(4))  # R = Ry(q): the pitch is q
    for pitch in (math.pi / 2, -math.pi / 2):
        for representation in ("zyx", "rpy"):
            with pytest.raises(dk.DiffkinError, match=r"q = \[.*pitch") as error:
                dk.analytic_jacobian(arm, [pitch], representation)
            assert error.value.code == "representation_singular"
        assert dk.analytic_jacobian(arm, [pitch], "quat").shape == (7, 1)
        assert np.all(np.isfinite(dk.analytic_jacobian(arm, [pitch], "exp")))
    near = dk.analytic_jacobian(arm, [math.pi / 2 - 1e-6], "zyx")
    assert np.all(np.isfinite(near)) and near[1, 0] == pytest.approx(1.0)
    # |cos(pitch)| = 1e-7 is within a larger tolerance
    with pytest.raises(dk.DiffkinError):
        dk.analytic_jacobian(arm, [math.pi / 2 - 1e-7], "zyx", tolerance=1e-6)


def test_exponential_coordinates_are_singular_at_a_half_turn() -> None:
    arm = dk.Robot.from_poe([[0, 0, 1, 0, 0, 0]], np.eye(4))
    with pytest.raises(dk.DiffkinError, match="not unique") as error:
        dk.analytic_jacobian(arm, [math.pi], "exp")
    assert error.value.code == "representation_singular"
    np.testing.assert_allclose(dk.analytic_jacobian(arm, [0.0], "exp")[:3, 0], [0, 0, 1], atol=1e-15)
    assert dk.analysis.representation_margin(np.eye(3), "quat") == math.inf


# ----------------------------------------------------------------------------------------
# check


@pytest.mark.parametrize("path", model_paths(), ids=lambda p: p.stem)
def test_check_passes_on_every_model(path) -> None:
    robot = dk.load(path)
    for seed in range(3):
        report = dk.check(robot, seed=seed)
        assert report.passed, str(report)
        quantities = {entry.quantity for entry in report.entries}
        assert "jacobian" in quantities
        assert len(report.steps) == robot.dof
    text = str(dk.check(robot))
    assert "PASSED" in text and "jacobian" in text


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6))
def test_check_passes_on_random_robots(seed: int) -> None:
    robot = random_robot(seed)
    report = dk.check(robot, random_q(robot, np.random.default_rng(seed)), seed=seed)
    assert report.passed, str(report)
    assert {(e.quantity, e.frame) for e in report.entries} == {
        (q, f) for q in ("jacobian", "jacobian_dot", "hessian") for f in FRAMES
    }


def test_check_catches_a_space_jacobian_given_as_hybrid() -> None:
    puma = dk.load(MODELS / "puma560.json")
    q = np.array([0.1, -0.5, 0.8, 0.3, 0.6, -0.2])
    report = dk.check(puma, q, jacobian=lambda x: puma.jacobian(x, "space"), frame="hybrid")
    assert not report.passed
    assert report.errors("jacobian", "hybrid").max() > 0.1
    assert "FAIL" in str(report)
    identified = dk.check(puma, q, jacobian=lambda x: puma.jacobian(x, "space"))
    assert identified.passed and identified.matches == [("space", "wv")]
    assert dk.check(puma, q, jacobian=lambda x: puma.jacobian(x, "hybrid", "vw")).matches == [("hybrid", "vw")]
    assert dk.check(puma, q, jacobian=lambda x: puma.jacobian(x, "hybrid"), frame="hybrid").passed


def test_check_settles_the_lessons_section_6_claim() -> None:
    """The lesson: 'Js^PoE = Js^DH'. The DH column formula is the hybrid Jacobian, not the space one."""
    arm = dk.load(MODELS / "planar2r.json")
    q = np.array([0.5, -0.3])

    def dh_column_formula(x: np.ndarray) -> np.ndarray:
        frames = arm.frames(x)
        p = frames[-1][:3, 3]
        columns = []
        for T in frames[:-1]:
            z, o = T[:3, 2], T[:3, 3]
            columns.append(np.concatenate([z, np.cross(z, p - o)]))
        return np.array(columns).T

    assert not dk.check(arm, q, jacobian=dh_column_formula, frame="space").passed
    assert dk.check(arm, q, jacobian=dh_column_formula).matches == [("hybrid", "wv")]


def test_check_catches_a_jacobian_dot_without_its_pdot_term() -> None:
    """A hybrid J-dot missing [[0, 0], [-[pdot], 0]] Js (the kind of term mj_jacDot lacked)."""
    puma = dk.load(MODELS / "puma560.json")
    q, qdot = np.array([0.1, -0.5, 0.8, 0.3, 0.6, -0.2]), np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.2])

    def incomplete(x: np.ndarray, v: np.ndarray) -> np.ndarray:
        shift = np.eye(6)
        shift[3:, :3] = -dk.so3.hat(puma.fk(x)[:3, 3])
        return shift @ dk.jacobian_dot(puma, x, v, "space")

    assert not dk.check(puma, q, qdot=qdot, jacobian_dot=incomplete, frame="hybrid").passed
    assert dk.check(
        puma, q, qdot=qdot, jacobian_dot=lambda x, v: dk.jacobian_dot(puma, x, v, "hybrid"), frame="hybrid"
    ).passed
    transposed = dk.check(puma, q, hessian=lambda x: dk.hessian(puma, x, "space").transpose(2, 1, 0), frame="space")
    assert not transposed.passed
    assert dk.check(puma, q, hessian=lambda x: dk.hessian(puma, x, "body"), frame="body").passed


def test_check_reports_steps_and_tolerances_by_joint_type() -> None:
    stanford = dk.load(MODELS / "stanford.json")
    report = dk.check(stanford, [0.1, 0.2, 0.6, 0.3, 0.4, 0.5])
    np.testing.assert_allclose(report.steps, [1e-5, 1e-5, 1e-3, 1e-5, 1e-5, 1e-5])
    tolerances = report.entries[0].tolerances
    assert tolerances[2] < tolerances[0]  # FK is affine in a prismatic joint: no h^2 term
    assert dk.check(stanford, [0.1, 0.2, 0.6, 0.3, 0.4, 0.5], tolerance=1e-3).entries[0].tolerances[0] == 1e-3


def test_check_draws_q_within_the_limits() -> None:
    arm = dk.load(MODELS / "planar2r.json")
    report = dk.check(arm, seed=3)
    assert np.all(np.abs(report.q) <= math.pi)
    np.testing.assert_array_equal(report.q, dk.check(arm, seed=3).q)


# ----------------------------------------------------------------------------------------
# equivalent


def test_a_dh_robot_is_equivalent_to_its_poe_forms() -> None:
    for robot in model_robots():
        for form in ("space", "body"):
            report = dk.equivalent(robot, robot.to_poe(form), samples=30)
            assert report.equivalent, (robot.name, str(report))
            assert report.worst_error < 1e-12 and set(report.errors) == {"T", "J_space", "J_body", "J_hybrid"}


def test_a_perturbed_robot_is_not_equivalent() -> None:
    rows = [list(row) for row in UR5_ROWS]
    rows[2][0] += 1e-3
    report = dk.equivalent(ur5(), dk.Robot.from_dh(rows))
    assert not report.equivalent and report.worst_error > 1e-4
    assert report.worst_q is not None and report.worst_q.shape == (6,)
    assert "differ" in report.reason and "NOT EQUIVALENT" in str(report)
    other = dk.equivalent(ur5(), dk.load(MODELS / "panda.json"))
    assert not other.equivalent and "joint" in other.reason


def test_a_different_base_is_equivalent_with_base_offset() -> None:
    puma = dk.load(MODELS / "puma560.json")
    base = np.eye(4)
    base[:3, :3] = dk.so3.exp([0.2, -0.5, 0.9])
    base[:3, 3] = [0.3, -0.2, 1.0]
    moved = dk.Robot.from_poe(puma.screws("space"), puma.home(), base=base)
    assert not dk.equivalent(puma, moved).equivalent
    report = dk.equivalent(puma, moved, base_offset=True)
    assert report.equivalent, str(report)
    np.testing.assert_allclose(report.base_offset, base, atol=1e-12)
    assert report.tool_offset is None


def test_base_and_tool_offsets_together() -> None:
    rng = np.random.default_rng(8)
    for robot in (
        dk.load(MODELS / "puma560.json"),
        dk.load(MODELS / "planar2r.json"),
        dk.load(MODELS / "stanford.json"),
    ):
        base, tool = np.eye(4), np.eye(4)
        base[:3, :3], tool[:3, :3] = dk.so3.exp(rng.normal(size=3)), dk.so3.exp(rng.normal(size=3))
        base[:3, 3], tool[:3, 3] = rng.normal(size=3), rng.normal(size=3) * 0.1
        poe = robot.to_poe("space")
        moved = dk.Robot.from_poe(poe.screws("space"), poe.home(), base=base, tool=tool)
        assert not dk.equivalent(robot, moved, tool_offset=True).equivalent
        report = dk.equivalent(robot, moved, base_offset=True, tool_offset=True, samples=40)
        assert report.equivalent, (robot.name, str(report))


# ----------------------------------------------------------------------------------------
# Errors


def test_bad_arguments_raise_stable_codes() -> None:
    puma = dk.load(MODELS / "puma560.json")
    q = np.zeros(6)
    cases = [
        (lambda: dk.manipulability(puma, q, "volume"), "unknown_measure", "measure"),
        (lambda: dk.manipulability(puma, q, part="linear"), "unknown_part", "part"),
        (lambda: dk.manipulability(puma, q, part=[7]), "unknown_part", "part"),
        (lambda: dk.manipulability(puma, q, part="full", length=0.0), "out_of_range", "length"),
        (lambda: dk.manipulability(puma, q, part="full", length=math.nan), "non_finite", "length"),
        (lambda: dk.manipulability(puma, np.zeros(5)), "q_shape", "q"),
        (lambda: dk.manipulability(puma, [0, 0, math.nan, 0, 0, 0]), "non_finite", r"q\[2\]"),
        (lambda: dk.manipulability(puma, q, frame="world"), "unknown_frame", "frame"),
        (lambda: dk.manipulability(np.zeros((5, 6))), "wrong_shape", "J"),
        (lambda: dk.jacobian_dot(puma, q, np.zeros(5)), "q_shape", "qdot"),
        (lambda: dk.jacobian_dot(puma, q, [0, 0, 0, math.inf, 0, 0]), "non_finite", "qdot"),
        (lambda: dk.jacobian_dot(puma, q, q, order="xy"), "unknown_order", "order"),
        (lambda: dk.hessian(puma, q, "local"), "unknown_frame", "frame"),
        (lambda: dk.ellipsoid(puma, q, kind="acceleration"), "unknown_ellipsoid", "kind"),
        (lambda: dk.singularities(puma, q, tolerance=-1.0), "out_of_range", "tolerance"),
        (lambda: dk.analytic_jacobian(puma, q, "euler"), "unknown_representation", "representation"),
        (lambda: dk.analysis.orientation(np.ones((3, 3)), "rpy"), "not_rigid", "R"),
        (lambda: dk.check(puma, q, tolerance=-1.0), "out_of_range", "tolerance"),
        (lambda: dk.check(puma, q, jacobian=lambda x: np.zeros((6, 5))), "wrong_shape", r"jacobian\(q\)"),
        (lambda: dk.check(puma, q, jacobian_dot=lambda x, v: np.zeros((6, 6))), "unknown_frame", "frame"),
        (lambda: dk.check(puma, np.zeros(7)), "q_shape", "q"),
        (lambda: dk.equivalent(puma, puma, samples=0), "out_of_range", "samples"),
        (lambda: dk.equivalent(puma, "puma560"), "wrong_type", "b"),
        (
            lambda: dk.manipulability_gradient(puma, [0.4, -0.9, 0.6, 1.1, 0.0, -0.5], part="full"),
            "not_differentiable",
            "singular",
        ),
    ]
    for call, code, where in cases:
        with pytest.raises(dk.DiffkinError, match=where) as error:
            call()
        assert error.value.code == code, (code, str(error.value))
        assert isinstance(error.value, ValueError)
