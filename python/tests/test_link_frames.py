"""Frames on links (spec/CONVENTIONS.md §6.7): link names, named frames, jacobians() of every
link and of points from one walk, fk_jacobian, against finite differences on SE(3), closed
forms, the relations of §4 and the vectors of spec/vectors/frames (from Pinocchio)."""

from __future__ import annotations

import json
import pickle

import diffkin as dk
import numpy as np
import pytest
from conftest import SPEC, finite_difference_of, transform

URDF = SPEC / "vectors" / "urdf"
X_ON_LINK = np.array([[0.0, -1.0, 0.0, 0.05], [1.0, 0.0, 0.0, -0.1], [0.0, 0.0, 1.0, 0.2], [0, 0, 0, 1.0]])


def pose_of(robot: dk.Robot, link: int, offset: np.ndarray | None):
    """The frame's pose through robot.frames(q), a walk apart from jacobians()."""
    X = np.eye(4)
    if offset is not None and offset.shape == (3,):
        X[:3, 3] = offset
    elif offset is not None:
        X = offset
    return lambda q: robot.frames(q)[link] @ X


@pytest.mark.parametrize("name", ["panda", "ur5", "puma560", "stanford", "iiwa14"])
@pytest.mark.parametrize("frame", ["space", "body", "hybrid"])
def test_every_link_and_points_match_finite_differences(name: str, frame: str) -> None:
    robot = dk.load(name)
    rng = np.random.default_rng(19)
    q = rng.uniform(-np.pi, np.pi, robot.dof)
    links = list(range(robot.chain_size + 1)) + [robot.link_names[2], robot.chain_size]
    offsets = [None] * (robot.chain_size + 1) + [np.array([0.1, -0.2, 0.3]), X_ON_LINK]
    T, J = robot.jacobians(q, frame, links=links, offsets=offsets, poses=True)
    assert J.shape == (len(links), 6, robot.dof) and T.shape == (len(links), 4, 4)
    indices = list(range(robot.chain_size + 1)) + [2, robot.chain_size]
    for f, (link, offset) in enumerate(zip(indices, offsets)):
        pose = pose_of(robot, link, offset)
        np.testing.assert_allclose(T[f], pose(q), atol=1e-12)
        np.testing.assert_allclose(J[f], finite_difference_of(pose, q, frame), atol=1e-7, err_msg=f"frame {f}")


def test_default_is_every_link_and_batches_equal_single_calls() -> None:
    robot = dk.load("panda")
    rng = np.random.default_rng(3)
    Q = rng.uniform(-2, 2, (21, robot.dof))
    J = robot.jacobians(Q, "body", "vw")
    assert J.shape == (21, robot.chain_size, 6, robot.dof)
    for k in range(len(Q)):
        np.testing.assert_allclose(J[k], robot.jacobians(Q[k], "body", "vw"), atol=1e-12)
    # A DH robot's end effector is its last link frame moved by the tool (CONVENTIONS 6.6).
    J_tool = robot.jacobians(Q, "body", "vw", links=[robot.chain_size], offsets=[robot.tool])
    np.testing.assert_allclose(J_tool[:, 0], robot.jacobian(Q, "body", "vw"), atol=1e-12)


def test_planar_point_in_closed_form() -> None:
    robot = dk.Robot.from_dh(
        [
            {"type": "revolute", "a": 1.0, "alpha": 0, "d": 0, "theta": 0},
            {"type": "revolute", "a": 1.5, "alpha": 0, "d": 0, "theta": 0},
        ]
    )
    q1, q2, r = 0.4, -1.1, 0.3
    J = robot.jacobian([q1, q2], "hybrid", link="link1", offset=[r - 1.0, 0, 0])
    expected = np.zeros((6, 2))
    expected[2, 0], expected[3, 0], expected[4, 0] = 1.0, -r * np.sin(q1), r * np.cos(q1)
    np.testing.assert_allclose(J, expected, atol=1e-15)


def test_relations_of_section_four_hold_for_every_frame() -> None:
    robot = dk.load("ur5")
    q = np.random.default_rng(5).uniform(-3, 3, robot.dof)
    T, Js = robot.jacobians(q, "space", poses=True)
    Jb, Jh = robot.jacobians(q, "body"), robot.jacobians(q, "hybrid")
    for f in range(robot.chain_size):
        np.testing.assert_allclose(Jb[f], dk.se3.adjoint(dk.se3.inverse(T[f])) @ Js[f], atol=1e-12)
        shifted = Js[f].copy()
        shifted[3:] -= dk.so3.hat(T[f][:3, 3]) @ Js[f][:3]
        np.testing.assert_allclose(Jh[f], shifted, atol=1e-12)


def test_fk_jacobian_gives_both_from_one_call() -> None:
    robot = dk.load("ur5")
    rng = np.random.default_rng(8)
    q, Q = rng.uniform(-3, 3, robot.dof), rng.uniform(-3, 3, (9, robot.dof))
    T, J = robot.fk_jacobian(q, "hybrid")
    np.testing.assert_allclose(T, robot.fk(q), atol=1e-12)  # fk and jacobian walk with different needs
    np.testing.assert_array_equal(J, robot.jacobian(q, "hybrid"))
    T, J = robot.fk_jacobian(Q, "body", "vw")
    np.testing.assert_allclose(T, robot.fk(Q), atol=1e-12)
    np.testing.assert_allclose(J, robot.jacobian(Q, "body", "vw"), atol=1e-12)
    out = (np.empty((4, 4)), np.empty((6, robot.dof)))
    T, J = robot.fk_jacobian(q, link="link3", offset=[0, 0, 0.1], out=out)
    assert T is out[0] and J is out[1]
    np.testing.assert_allclose(J, robot.jacobian(q, link=3, offset=[0, 0, 0.1]), atol=0)
    np.testing.assert_allclose(T, pose_of(robot, 3, np.array([0, 0, 0.1]))(q), atol=1e-12)


def test_urdf_links_and_named_frames() -> None:
    robot = dk.load(URDF / "panda.urdf", base="panda_link0", tip="panda_link8")
    assert robot.link_names == [f"panda_link{i}" for i in range(8)]
    named = {f["name"]: f for f in robot.named_frames}
    assert {"panda_link8", "panda_hand", "panda_hand_tcp"} <= set(named)
    assert not {"panda_leftfinger", "panda_rightfinger"} & set(named)
    assert named["panda_hand"]["link"] == "panda_link7"
    q = np.random.default_rng(2).uniform(-2, 2, robot.dof)
    np.testing.assert_allclose(robot.jacobian(q, "body", link="panda_link8"), robot.jacobian(q, "body"), atol=1e-12)
    J_hand = robot.jacobian(q, "hybrid", link="panda_hand", offset=[0, 0, 0.1])

    def pose(x: np.ndarray) -> np.ndarray:
        return T_at(robot, x, "panda_hand", np.array([0, 0, 0.1]))

    np.testing.assert_allclose(J_hand, finite_difference_of(pose, q, "hybrid"), atol=1e-7)
    copy = pickle.loads(pickle.dumps(robot))
    assert copy.link_names == robot.link_names and [f["name"] for f in copy.named_frames] == list(named)


def test_links_above_the_base_are_named_frames_on_it() -> None:
    robot = dk.load(URDF / "mounted_arm.urdf", base="base_link", tip="flange")
    assert robot.link_names == ["base_link", "link1"]
    assert [(f["name"], f["link"]) for f in robot.named_frames] == [
        ("flange", "link1"),
        ("pedestal", "base_link"),
        ("world", "base_link"),
        ("camera", "base_link"),
    ]
    world_pedestal = transform([0.5, -0.2, 0.1], [0.1, 0.2, 0.3])
    pedestal_base = transform([0, 0, 0.8], [0, 0, 1.2])
    world_camera = transform([1.5, 0, 2], [3.0, 0.4, 0])
    expected = {
        "pedestal": np.linalg.inv(pedestal_base),
        "world": np.linalg.inv(world_pedestal @ pedestal_base),
        "camera": np.linalg.inv(world_pedestal @ pedestal_base) @ world_camera,
    }
    named = {f["name"]: f["T_link_frame"] for f in robot.named_frames}
    for name, T_base_frame in expected.items():
        np.testing.assert_allclose(named[name], T_base_frame, atol=1e-12, err_msg=name)
    q = np.array([0.7])
    for frame in ("space", "body", "hybrid"):
        T, J = robot.jacobians(q, frame, links=list(expected), poses=True)
        np.testing.assert_allclose(T, np.array(list(expected.values())), atol=1e-12)
        assert not J.any(), frame  # rigid with the base: no joint moves them
    # From the world, the arm's pose is the one of the fixed origins down to it.
    from_world = dk.load(URDF / "mounted_arm.urdf", base="world", tip="flange")
    np.testing.assert_allclose(np.linalg.inv(named["world"]) @ robot.fk(q), from_world.fk(q), atol=1e-12)
    assert "world" not in {f["name"] for f in from_world.named_frames}


def test_followers_count_only_before_the_frame() -> None:
    robot = dk.load(URDF / "mimic_arm.urdf")
    assert (robot.dof, robot.chain_size) == (3, 4)
    q = np.array([0.3, -0.7, 0.25])
    links = [1, 2, 3, 4, "link3", "tool0"]
    offsets = [None, None, None, None, np.array([0.1, 0.2, -0.1]), None]
    for frame in ("space", "body", "hybrid"):
        T, J = robot.jacobians(q, frame, links=links, offsets=offsets, poses=True)
        for f in range(len(links)):

            def pose(x: np.ndarray, f: int = f) -> np.ndarray:
                return T_at(robot, x, links[f], offsets[f])

            np.testing.assert_allclose(J[f], finite_difference_of(pose, q, frame), atol=1e-7, err_msg=f"frame {f}")
    np.testing.assert_allclose(robot.jacobian(q, "hybrid", link="tool0"), robot.jacobian(q, "hybrid"), atol=1e-12)


def T_at(robot: dk.Robot, q: np.ndarray, link, offset) -> np.ndarray:
    """The pose of a frame by name or index, through frames(q) and named_frames."""
    X = np.eye(4)
    if isinstance(link, str):
        named = {f["name"]: f for f in robot.named_frames}
        if link in named:
            X, link = named[link]["T_link_frame"], robot.link_names.index(named[link]["link"])
        else:
            link = robot.link_names.index(link)
    if offset is not None:
        X = X @ np.block([[np.eye(3), offset.reshape(3, 1)], [np.zeros((1, 3)), np.ones((1, 1))]])
    return robot.frames(q)[link] @ X


@pytest.mark.parametrize(
    "links, offsets, code",
    [
        (["no_such_link"], None, "not_in_chain"),
        ([7], None, "out_of_range"),
        ([-1], None, "out_of_range"),
        ([True], None, "wrong_type"),
        ([1.5], None, "wrong_type"),
        ("link1", None, "wrong_type"),
        (["link1"], [[0, 0]], "wrong_shape"),
        (["link1"], [np.eye(3)], "wrong_shape"),
        (["link1"], [[0, np.nan, 0]], "non_finite"),
        (["link1"], [np.diag([1.0, 2.0, 1.0, 1.0])], "not_rigid"),
        (["link1"], [None, None], "wrong_shape"),
        (None, [None], "wrong_type"),
    ],
)
def test_bad_frames_are_refused_with_their_codes(links, offsets, code: str) -> None:
    robot = dk.load("ur5")
    with pytest.raises(dk.DiffkinError) as error:
        robot.jacobians(np.zeros(6), links=links, offsets=offsets)
    assert error.value.code == code


def test_unknown_name_lists_the_names() -> None:
    robot = dk.load("ur5")
    with pytest.raises(dk.DiffkinError, match="link3"):
        robot.jacobian(np.zeros(6), link="elbow")


def frame_vectors() -> list:
    params = []
    for path in sorted((SPEC / "vectors" / "frames").glob("*.json")):
        data = json.loads(path.read_text())
        for g, group in enumerate(data["groups"]):
            params.append(pytest.param(data["tolerance"]["abs"], group, path.parent, id=f"{path.stem}-{g}"))
    return params


def test_frame_vectors_exist() -> None:
    assert list(frame_vectors()), "spec/vectors/frames holds no vectors"


@pytest.mark.parametrize("tolerance, group, directory", frame_vectors())
def test_frame_vectors(tolerance: float, group: dict, directory) -> None:
    robot = dk.load_model(group["model"], base_dir=directory)
    links = [spec["link"] for spec in group["frames"]]
    offsets = [
        np.array(spec.get("point", spec.get("X"))) if ("point" in spec or "X" in spec) else None
        for spec in group["frames"]
    ]
    for case in group["cases"]:
        for frame in ("space", "body", "hybrid"):
            T, J = robot.jacobians(case["q"], frame, links=links, offsets=offsets, poses=True)
            for f, expected in enumerate(case["frames"]):
                np.testing.assert_allclose(J[f], expected[f"J_{frame}"], atol=tolerance, err_msg=f"{case['id']} {f}")
                np.testing.assert_allclose(T[f], expected["T"], atol=tolerance)


def test_manipulability_and_check_take_a_frame_on_a_link() -> None:
    robot = dk.load(URDF / "panda.urdf", base="panda_link0", tip="panda_link8")
    q = np.random.default_rng(4).uniform(-2, 2, robot.dof)
    J = robot.jacobian(q, "hybrid", link="panda_link5", offset=[0.0, 0.05, 0.1])
    singular_values = np.linalg.svd(J[3:], compute_uv=False)
    assert dk.manipulability(robot, q, link="panda_link5", offset=[0.0, 0.05, 0.1]) == pytest.approx(
        np.prod(singular_values), rel=1e-12
    )
    report = dk.check(robot, q, link="panda_hand", offset=[0, 0, 0.1])
    assert report.passed and {e.quantity for e in report.entries} == {"jacobian"}
    # A Jacobian that is the end effector's, not the point's, fails the check of the point.
    wrong = dk.check(robot, q, link="panda_link4", jacobian=lambda x: robot.jacobian(x, "hybrid"), frame="hybrid")
    assert not wrong.passed
    right = dk.check(
        robot, q, link="panda_link4", jacobian=lambda x: robot.jacobian(x, "hybrid", link="panda_link4"), frame="hybrid"
    )
    assert right.passed
    with pytest.raises(dk.DiffkinError) as error:
        dk.check(robot, q, offset=[0, 0, 0.1])
    assert error.value.code == "wrong_type"
