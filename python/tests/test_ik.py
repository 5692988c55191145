"""diffkin.ik and ``diffkin ik``: inverse kinematics of targets made by FK of random
configurations (the pose checked, not the joints), limits, unreachable and invalid targets,
batches; joint rates against numpy's pseudo-inverse and closed forms, the null-space property
checked by finite differences of FK on the Panda and the iiwa 14.
"""

from __future__ import annotations

import json
import pathlib
import subprocess
import sys

import diffkin as dk
import numpy as np
import pytest
from conftest import SPEC
from hypothesis import given, settings
from hypothesis import strategies as st

DIFFKIN = pathlib.Path(sys.executable).with_name("diffkin")
URDF = SPEC / "vectors" / "urdf"
KUKA_LIMITS_DEG = np.array([170, 120, 170, 120, 170, 120, 175.0])
"""KUKA LBR iiwa 14 R820 specification: the axis limits A1..A7, degrees (symmetric)."""


def iiwa14() -> dk.Robot:
    """The built-in iiwa 14 with KUKA's axis limits."""
    model = dk.to_model(dk.load("iiwa14"))
    limits = np.deg2rad(KUKA_LIMITS_DEG)
    for joint, limit in zip(model["poe"]["joints"], limits):
        joint["limits"] = [-float(limit), float(limit)]
    return dk.load_model(model)


ROBOTS = {
    "ur5": lambda: dk.load(str(URDF / "ur5.urdf"), base="base_link", tip="tool0"),
    "panda": lambda: dk.load(str(URDF / "panda.urdf"), base="panda_link0", tip="panda_link8"),
    "iiwa14": iiwa14,
}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def robot(request: pytest.FixtureRequest) -> dk.Robot:
    return ROBOTS[request.param]()


def within(robot: dk.Robot, n: int, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(robot.limits[:, 0], robot.limits[:, 1], (n, robot.dof))


def pose_errors(T: np.ndarray, T_target: np.ndarray) -> tuple[float, float]:
    """|dp| and the angle of R^T R_target (from the trace), computed here."""
    dp = np.linalg.norm(T[:3, 3] - T_target[:3, 3])
    cosine = (np.trace(T[:3, :3].T @ T_target[:3, :3]) - 1) / 2
    return float(dp), float(np.arccos(np.clip(cosine, -1, 1)))


def assert_within_limits(robot: dk.Robot, q: np.ndarray, limits: np.ndarray | None = None) -> None:
    box = robot.limits if limits is None else limits
    assert np.all(q >= box[:, 0]) and np.all(q <= box[:, 1])


def test_the_module_is_exported() -> None:
    assert dk.ik.solve is not None and "ik" in dk.__all__


def test_targets_made_by_fk_are_reached(robot: dk.Robot) -> None:
    rng = np.random.default_rng(1)
    Q = within(robot, 40, rng)
    for q in Q:
        T_target = robot.fk(q)
        result = dk.ik.solve(robot, T_target)
        assert result.converged and bool(result), str(result)
        T = robot.fk(result.q)
        dp, angle = pose_errors(T, T_target)
        assert dp <= 1e-6 and angle <= 1e-6 * (1 + 1e-6)
        assert result.position_error == pytest.approx(dp, abs=1e-12)
        np.testing.assert_allclose(result.T, T, atol=1e-14)
        assert_within_limits(robot, result.q)
        assert "converged" in str(result)


def test_a_batch_over_threads_reaches_every_target(robot: dk.Robot) -> None:
    rng = np.random.default_rng(2)
    T_targets = robot.fk(within(robot, 200, rng))
    batch = dk.ik.solve(robot, T_targets, threads=0, seed=3)
    assert isinstance(batch, dk.ik.IkBatchResult) and len(batch) == 200
    assert batch.success_rate == 1.0
    reached = robot.fk(batch.q)
    assert np.max(np.linalg.norm(reached[:, :3, 3] - T_targets[:, :3, 3], axis=1)) <= 1e-6
    assert batch.q.shape == (200, robot.dof) and batch.T.shape == (200, 4, 4)
    assert np.all(batch.q >= robot.limits[:, 0]) and np.all(batch.q <= robot.limits[:, 1])
    one_thread = dk.ik.solve(robot, T_targets, threads=1, seed=3)
    np.testing.assert_allclose(one_thread.q, batch.q, atol=1e-12)
    assert batch[7].converged and batch[7].q.shape == (robot.dof,)
    starts = np.repeat(dk.ik.nominal_configuration(robot)[None], 200, axis=0)
    assert dk.ik.solve(robot, T_targets, starts).success_rate == 1.0


def test_position_only_leaves_the_orientation_free(robot: dk.Robot) -> None:
    rng = np.random.default_rng(4)
    for q in within(robot, 15, rng):
        T_target = robot.fk(q)
        T_target[:3, :3] = dk.so3.exp(rng.normal(size=3))
        result = dk.ik.solve(robot, T_target, rows="translational")
        assert result.converged
        assert pose_errors(robot.fk(result.q), T_target)[0] <= 1e-6


def test_a_subset_of_rows_frees_the_turn_about_the_tool_axis() -> None:
    robot = ROBOTS["ur5"]()
    rng = np.random.default_rng(5)
    for q in within(robot, 15, rng):
        T_target = robot.fk(q)
        T_target[:3, :3] = T_target[:3, :3] @ dk.so3.exp(np.array([0.0, 0.0, rng.uniform(-3, 3)]))
        result = dk.ik.solve(robot, T_target, rows=[0, 1, 3, 4, 5], frame="body")
        assert result.converged
        T = robot.fk(result.q)
        assert np.linalg.norm(T[:3, 3] - T_target[:3, 3]) <= 1e-6
        assert T[:3, 2] @ T_target[:3, 2] > 1 - 1e-11


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shrink=st.floats(0.2, 0.9))
def test_limits_are_never_exceeded(seed: int, shrink: float) -> None:
    robot = ROBOTS["panda"]()
    rng = np.random.default_rng(seed)
    middle = robot.limits.mean(axis=1)
    narrow = middle[:, None] + shrink * (robot.limits - middle[:, None])
    T_target = robot.fk(within(robot, 1, rng)[0])  # often outside what the narrow limits allow
    q0 = within(robot, 1, rng)[0]
    result = dk.ik.solve(robot, T_target, q0, limits=narrow, max_restarts=3)
    assert_within_limits(robot, result.q, narrow)
    assert np.all(np.isfinite(result.q)) and np.isfinite(result.position_error)


@pytest.mark.parametrize("distance", [3.0, 1e6, 1e200])
def test_an_unreachable_target_gives_the_closest_pose_and_no_nan(distance: float) -> None:
    robot = ROBOTS["ur5"]()
    T_target = np.eye(4)
    T_target[:3, 3] = np.array([1.0, 2.0, 2.0]) / 3 * distance
    result = dk.ik.solve(robot, T_target, max_restarts=5)
    assert not result.converged and not bool(result)
    assert np.all(np.isfinite(result.q)) and np.all(np.isfinite(result.T))
    assert np.isfinite(result.position_error) and np.isfinite(result.rotation_error)
    np.testing.assert_allclose(result.T, robot.fk(result.q), atol=1e-14)
    assert "did not converge" in str(result) and "closest pose" in str(result)
    if distance == 3.0:
        assert result.position_error < pose_errors(robot.fk(dk.ik.nominal_configuration(robot)), T_target)[0]


@pytest.mark.parametrize(
    "T, code",
    [
        (np.diag([1.1, 1.0, 1.0, 1.0]), "not_rigid"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), "not_rigid"),
        (np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0.5, 0, 0, 1]]), "not_rigid"),
        (np.full((4, 4), np.nan), "non_finite"),
        (np.eye(3), "wrong_shape"),
        (np.eye(4)[None, None], "wrong_shape"),
    ],
)
def test_a_target_that_is_not_rigid_is_refused(T: np.ndarray, code: str) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        dk.ik.solve(ROBOTS["ur5"](), T)
    assert error.value.code == code
    assert "target" in str(error.value).lower() or "T_target" in str(error.value)


def test_a_bad_target_in_a_batch_is_named_by_its_index() -> None:
    robot = ROBOTS["ur5"]()
    T = np.repeat(np.eye(4)[None], 5, axis=0)
    T[3, 0, 0] = 2.0
    with pytest.raises(dk.DiffkinError, match=r"targets\[3\]") as error:
        dk.ik.solve(robot, T)
    assert error.value.code == "not_rigid"


@pytest.mark.parametrize(
    "kwargs, code",
    [
        ({"q0": np.zeros(5)}, "q_shape"),
        ({"q0": [np.nan] * 6}, "non_finite"),
        ({"position_tolerance": 0.0}, "out_of_range"),
        ({"rotation_tolerance": float("inf")}, "non_finite"),
        ({"max_iterations": 0}, "out_of_range"),
        ({"max_restarts": 1.5}, "wrong_type"),
        ({"rows": []}, "unknown_part"),
        ({"rows": "sideways"}, "unknown_part"),
        ({"frame": "tool"}, "unknown_frame"),
        ({"limits": np.zeros((6, 3))}, "wrong_shape"),
        ({"limits": np.array([[1.0, 0.0]] * 6)}, "out_of_range"),
        ({"task_weights": [1, 1, 1, 1, 1, 0]}, "out_of_range"),
    ],
)
def test_bad_options_are_refused(kwargs: dict, code: str) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        dk.ik.solve(ROBOTS["ur5"](), np.eye(4), **kwargs)
    assert error.value.code == code


# ----------------------------------------------------------------------------------------
# Joint rates


def test_joint_rates_are_the_minimum_norm_rates_that_make_the_twist(robot: dk.Robot) -> None:
    rng = np.random.default_rng(6)
    for frame in ("space", "body", "hybrid"):
        for q in within(robot, 6, rng):
            V = rng.normal(size=6)
            rates = dk.ik.joint_rates(robot, q, V, frame)
            J = robot.jacobian(q, frame)
            if rates.sigma_min < 0.05:
                continue
            assert rates.damping == 0.0 and rates.scale == 1.0
            np.testing.assert_allclose(rates.qdot, np.linalg.pinv(J) @ V, atol=1e-9)
            assert rates.sigma_min == pytest.approx(np.linalg.svd(J, compute_uv=False)[-1], abs=1e-10)


def test_the_order_of_the_twist_is_respected() -> None:
    robot = ROBOTS["panda"]()
    q = dk.ik.nominal_configuration(robot)
    V = np.array([0.1, -0.2, 0.3, 0.05, 0.02, -0.04])
    wv = dk.ik.joint_rates(robot, q, V, "body").qdot
    vw = dk.ik.joint_rates(robot, q, np.concatenate([V[3:], V[:3]]), "body", "vw").qdot
    np.testing.assert_allclose(wv, vw, atol=1e-14)


def test_damping_follows_the_smallest_singular_value_at_the_ur5_wrist() -> None:
    robot = ROBOTS["ur5"]()
    V = np.array([0.1, 0.2, -0.1, 0.05, -0.05, 0.1])
    for q5 in (0.02, 0.0):
        q = np.array([0.2, -1.0, 1.2, 0.3, q5, 0.4])
        rates = dk.ik.joint_rates(robot, q, V)
        J = robot.jacobian(q, "hybrid")
        s = np.linalg.svd(J, compute_uv=False)[-1]
        lam2 = (1 - (s / 0.05) ** 2) * 0.05**2
        assert rates.damping == pytest.approx(np.sqrt(lam2), abs=1e-9)
        expected = J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(6), V)
        np.testing.assert_allclose(rates.qdot, expected, rtol=1e-7, atol=1e-9)


def centring_cost(robot: dk.Robot, q: np.ndarray) -> float:
    middle, span = robot.limits.mean(axis=1), robot.limits[:, 1] - robot.limits[:, 0]
    return 0.5 * float(np.sum(((q - middle) / span) ** 2))


@pytest.mark.parametrize("name", ["panda", "iiwa14"])
@pytest.mark.parametrize("secondary", ["centering", "manipulability", "gradient"])
def test_the_secondary_task_stays_in_the_null_space(name: str, secondary: str) -> None:
    robot = ROBOTS[name]()
    rng = np.random.default_rng(7)
    q_pose = within(robot, 1, rng)[0]
    costs = {
        "centering": lambda q: centring_cost(robot, q),
        "manipulability": lambda q: -dk.manipulability(robot, q),
        "gradient": lambda q: 0.5 * float(np.sum((q - q_pose) ** 2)),
    }
    task = (lambda q: q - q_pose) if secondary == "gradient" else secondary
    for q in within(robot, 6, rng):
        V = 0.1 * rng.normal(size=6)
        qdot_task = dk.ik.joint_rates(robot, q, V).qdot
        qdot_null = dk.ik.joint_rates(robot, q, V, secondary=task, gain=0.5).qdot - qdot_task
        assert np.linalg.norm(qdot_null) > 1e-8
        J = robot.jacobian(q, "hybrid")
        assert np.linalg.norm(J @ qdot_null) <= 1e-10 * np.linalg.norm(qdot_null)
        # The end effector stands still along the secondary motion: central differences of
        # FK on SE(3) along it vanish with the step.
        t = 1e-4
        moved = dk.se3.log(robot.fk(q + t * qdot_null) @ dk.se3.inverse(robot.fk(q - t * qdot_null)))
        assert np.linalg.norm(moved) / (2 * t) <= 1e-6 * np.linalg.norm(qdot_null)
        step = 1e-3 / np.linalg.norm(qdot_null)
        assert costs[secondary](q + step * qdot_null) < costs[secondary](q)


def test_velocity_limits_scale_every_rate_alike() -> None:
    robot = ROBOTS["panda"]()
    q = dk.ik.nominal_configuration(robot)
    V = np.array([0.5, -0.4, 0.3, 0.4, 0.3, -0.2])
    limits = np.full(7, 0.2)
    free = dk.ik.joint_rates(robot, q, V).qdot
    limited = dk.ik.joint_rates(robot, q, V, velocity_limits=limits)
    assert limited.scale < 1
    assert np.all(np.abs(limited.qdot) <= limits * (1 + 1e-12))
    np.testing.assert_allclose(limited.qdot, limited.scale * free, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, code",
    [
        ({"twist": np.zeros(5)}, "wrong_shape"),
        ({"twist": [np.nan] * 6}, "non_finite"),
        ({"secondary": "elbow_up"}, "unknown_secondary"),
        ({"secondary": lambda q: np.zeros(3)}, "wrong_shape"),
        ({"secondary": lambda q: np.full(7, np.inf)}, "non_finite"),
        ({"secondary": lambda q: "no"}, "wrong_type"),
        ({"joint_weights": np.zeros(7)}, "out_of_range"),
        ({"velocity_limits": np.ones(3)}, "wrong_shape"),
        ({"frame": "tool"}, "unknown_frame"),
        ({"order": "xy"}, "unknown_order"),
        ({"secondary": "manipulability", "measure": "volume"}, "unknown_measure"),
    ],
)
def test_bad_rate_input_is_refused(kwargs: dict, code: str) -> None:
    robot = ROBOTS["panda"]()
    arguments = {"twist": np.zeros(6), **kwargs}
    twist = arguments.pop("twist")
    with pytest.raises(dk.DiffkinError) as error:
        dk.ik.joint_rates(robot, dk.ik.nominal_configuration(robot), twist, **arguments)
    assert error.value.code == code


# ----------------------------------------------------------------------------------------
# The command


def diffkin(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(DIFFKIN), *args], capture_output=True, text=True, timeout=120)


def test_the_command_reaches_a_pose_given_by_position_and_rpy() -> None:
    robot = dk.load("puma560")
    q = np.array([0.3, -0.6, 0.9, 0.2, 0.7, -0.4])
    T = robot.fk(q)
    roll, pitch, yaw = np.arctan2(T[2, 1], T[2, 2]), -np.arcsin(T[2, 0]), np.arctan2(T[1, 0], T[0, 0])
    pose = ",".join(repr(float(x)) for x in (*T[:3, 3], roll, pitch, yaw))
    run = diffkin("ik", "puma560", f"--pose={pose}", "--format", "json")
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    assert record["converged"]
    dp, angle = pose_errors(robot.fk(np.array(record["q"])), T)
    assert dp <= 1e-6 and angle <= 1e-6
    table = diffkin("ik", "puma560", f"--pose={pose}")
    assert table.returncode == 0 and "converged" in table.stdout and "joint1" in table.stdout


def test_the_command_takes_a_matrix_a_quaternion_and_a_position() -> None:
    robot = dk.load("ur5")
    T = robot.fk(np.array([0.4, -1.2, 1.0, -0.5, 1.1, 0.3]))
    matrix = ",".join(repr(float(x)) for x in T.reshape(-1))
    record = json.loads(diffkin("ik", "ur5", f"--pose={matrix}", "--format", "json").stdout)
    assert pose_errors(robot.fk(np.array(record["q"])), T)[0] <= 1e-6
    w = np.sqrt(1 + np.trace(T[:3, :3])) / 2
    quaternion = (w, (T[2, 1] - T[1, 2]) / (4 * w), (T[0, 2] - T[2, 0]) / (4 * w), (T[1, 0] - T[0, 1]) / (4 * w))
    text = ",".join(repr(float(x)) for x in (*T[:3, 3], *quaternion))
    record = json.loads(diffkin("ik", "ur5", f"--pose={text}", "--format", "json").stdout)
    assert max(pose_errors(robot.fk(np.array(record["q"])), T)) <= 1e-6
    position = ",".join(repr(float(x)) for x in T[:3, 3])
    record = json.loads(diffkin("ik", "ur5", f"--pose={position}", "--format", "json").stdout)
    assert record["rows"] == "translational"
    assert pose_errors(robot.fk(np.array(record["q"])), T)[0] <= 1e-6


def test_the_command_reports_an_unreachable_pose_with_status_3() -> None:
    run = diffkin("ik", "ur5", "--pose", "5,5,5", "--restarts", "2", "--format", "json")
    assert run.returncode == 3, run.stderr
    record = json.loads(run.stdout)
    assert not record["converged"] and np.isfinite(record["position_error"])


@pytest.mark.parametrize(
    "pose, code",
    [
        ("1,0,0,0,0,1,0,0,0,0,2,0,0,0,0,1", "not_rigid"),
        ("0.1,0.2,0.3,0.9,0,0,0", "not_rigid"),
        ("1,2,3,4", "wrong_shape"),
    ],
)
def test_the_command_refuses_a_target_that_is_not_rigid(pose: str, code: str) -> None:
    run = diffkin("ik", "ur5", "--pose", pose)
    assert run.returncode == 1
    assert run.stderr.startswith(f"diffkin: error [{code}]") and "Traceback" not in run.stderr
