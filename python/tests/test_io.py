"""URDF import, mimic joints and export: against closed forms and the same robot built
another way (the values of the URDF robots against the peers are in spec/vectors/urdf.json)."""

from __future__ import annotations

import json
import pickle

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS, SPEC, finite_difference, transform

URDF = SPEC / "vectors" / "urdf"


def chain_urdf(extra_follower: str = "") -> str:
    """Three revolute joints about different axes; joint 'c' follows 'a' when asked."""
    mimic = f'<mimic joint="a" {extra_follower}/>' if extra_follower else ""
    return f"""<robot name="three">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0" rpy="0 0.5 0"/><axis xyz="0 1 1"/></joint>
  <joint name="c" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.2 0.1"/><axis xyz="-1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>{mimic}</joint>
  <joint name="flange" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0 0 0.15" rpy="0 0 1.0"/></joint>
</robot>"""


def turn(axis, angle: float) -> np.ndarray:
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return dk.se3.exp(np.concatenate([axis * angle, np.zeros(3)]))


def test_urdf_fk_is_the_product_of_its_origins_and_axes() -> None:
    robot = dk.load_urdf(chain_urdf())
    q = np.array([0.7, -0.4, 0.9])
    expected = (
        transform((0, 0, 0.3), (0.1, 0.2, 0.3))
        @ turn([0, 0, 1], q[0])
        @ transform((0.4, 0, 0), (0, 0.5, 0))
        @ turn([0, 1, 1], q[1])
        @ transform((0, 0.2, 0.1))
        @ turn([-1, 0, 0], q[2])
        @ transform((0, 0, 0.15), (0, 0, 1.0))
    )
    np.testing.assert_allclose(robot.fk(q), expected, atol=1e-14)
    assert robot.name == "three" and robot.joint_names == ["a", "b", "c"]
    np.testing.assert_allclose(robot.limits, [[-2, 2], [-np.inf, np.inf], [-1, 1]])
    frames = robot.frames(q)
    np.testing.assert_allclose(frames[1], transform((0, 0, 0.3), (0.1, 0.2, 0.3)) @ turn([0, 0, 1], q[0]), atol=1e-14)


def test_mimic_columns_add_to_the_leader() -> None:
    free = dk.load_urdf(chain_urdf())
    follower = dk.load_urdf(chain_urdf('multiplier="-1.5" offset="0.2"'))
    assert follower.dof == 2 and follower.chain_size == 3 and follower.joint_names == ["a", "b"]
    assert follower.mimics == [{"joint": "c", "leader": "a", "multiplier": -1.5, "offset": 0.2}]
    q = np.array([0.7, -0.4])
    q_chain = np.array([q[0], q[1], -1.5 * q[0] + 0.2])
    np.testing.assert_allclose(follower.fk(q), free.fk(q_chain), atol=1e-15)
    for frame in ("space", "body", "hybrid"):
        J_free = free.jacobian(q_chain, frame)
        expected = np.column_stack([J_free[:, 0] - 1.5 * J_free[:, 2], J_free[:, 1]])
        np.testing.assert_allclose(follower.jacobian(q, frame), expected, atol=1e-14)


def test_urdf_base_and_tip_select_the_chain() -> None:
    ur5 = dk.load(URDF / "ur5.urdf", base="base_link", tip="tool0")
    assert ur5.dof == 6 and ur5.joint_names[0] == "shoulder_pan_joint"
    wrist = dk.load(URDF / "ur5.urdf", base="base_link", tip="wrist_1_link")
    assert wrist.dof == 4
    with pytest.raises(dk.DiffkinError, match='descendants of "wrist_1_link": .*tool0') as error:
        dk.load(URDF / "ur5.urdf", base="wrist_1_link", tip="shoulder_link")
    assert error.value.code == "not_in_chain"
    with pytest.raises(dk.DiffkinError, match="3 leaves: panda_hand_tcp, panda_leftfinger, panda_rightfinger"):
        dk.load(URDF / "panda.urdf")
    # The right finger's leader is off the chain (an off-chain leader); one missing from the file is an error.
    assert dk.load(URDF / "panda.urdf", tip="panda_rightfinger").variable_names[-1] == "panda_finger_joint1"
    text = (URDF / "panda.urdf").read_text().replace('<mimic joint="panda_finger_joint1" />', '<mimic joint="gone" />')
    with pytest.raises(dk.DiffkinError, match='mimics "gone", which is not in the URDF') as error:
        dk.load_urdf(text, tip="panda_rightfinger")
    assert error.value.code == "bad_mimic"


def test_model_base_and_tool_apply_to_the_urdf_form() -> None:
    base, tool = transform((1, 2, 3), (0.1, 0, 0.4)), transform((0, 0, 0.2), (0, 0.3, 0))
    plain = dk.load(URDF / "ur5.urdf", base="base_link", tip="tool0")
    mounted = dk.load_model(
        {
            "urdf": {"path": "ur5.urdf", "base": "base_link", "tip": "tool0"},
            "base": base.tolist(),
            "tool": tool.tolist(),
        },
        base_dir=URDF,
    )
    q = np.linspace(-1, 1, 6)
    np.testing.assert_allclose(mounted.fk(q), base @ plain.fk(q) @ tool, atol=1e-14)


@pytest.mark.parametrize("name", ["ur5", "panda", "stanford", "iiwa14", "planar3r"])
def test_json_and_urdf_round_trips(name: str, tmp_path) -> None:
    robot = dk.load(name)
    dk.save(robot, tmp_path / "r.json")
    dk.save(robot, tmp_path / "r.urdf")
    again_json = dk.load(tmp_path / "r.json")
    again_urdf = dk.load(tmp_path / "r.urdf", base="base_link", tip="tool0")
    q = np.random.default_rng(1).uniform(-1, 1, robot.dof)
    for again in (again_json, again_urdf):
        np.testing.assert_allclose(again.fk(q), robot.fk(q), atol=1e-12)
        for frame in ("space", "body", "hybrid"):
            np.testing.assert_allclose(again.jacobian(q, frame), robot.jacobian(q, frame), atol=1e-12)
        assert again.joint_names == robot.joint_names
    finite = np.isfinite(robot.limits)
    np.testing.assert_allclose(again_json.limits[finite], robot.limits[finite], atol=1e-15)
    assert json.loads((tmp_path / "r.json").read_text())["poe"]["form"] == "space"


def test_mimic_round_trips(tmp_path) -> None:
    robot = dk.load_urdf(chain_urdf('multiplier="2" offset="0.1"'))
    for suffix in (".json", ".urdf"):
        dk.save(robot, tmp_path / f"m{suffix}")
        again = dk.load(tmp_path / f"m{suffix}", **({"base": "base_link", "tip": "tool0"} if suffix == ".urdf" else {}))
        assert again.mimics == robot.mimics
        np.testing.assert_allclose(again.jacobian([0.3, 0.4], "body"), robot.jacobian([0.3, 0.4], "body"), atol=1e-12)


def test_screw_joints_have_no_urdf() -> None:
    robot = dk.Robot.from_poe([[0, 0, 1, 0, 0, 0.1]], np.eye(4))
    with pytest.raises(dk.DiffkinError) as error:
        dk.to_urdf(robot)
    assert error.value.code == "unsupported_joint"
    assert dk.load_model(dk.to_model(robot)).pitches == pytest.approx([0.1])


def test_dh_joint_fields() -> None:
    model = json.loads((MODELS / "planar2r.json").read_text())
    model["dh"]["joints"][0].update(name="shoulder", limits=[-90, 90])
    model["dh"]["joints"][1].update(name="elbow", mimic={"joint": "shoulder", "multiplier": 0.5, "offset": 10})
    model["angle_unit"] = "deg"
    robot = dk.load_model(model)
    assert robot.dof == 1 and robot.joint_names == ["shoulder"]
    np.testing.assert_allclose(robot.limits, [[-np.pi / 2, np.pi / 2]])
    q1 = 0.4
    q2 = 0.5 * q1 + np.radians(10)
    np.testing.assert_allclose(
        robot.fk([q1])[:2, 3], [np.cos(q1) + 0.8 * np.cos(q1 + q2), np.sin(q1) + 0.8 * np.sin(q1 + q2)], atol=1e-15
    )


def joints_group_model(name: str) -> dict:
    """The model of the group of spec/vectors/joints.json whose name is ``name``."""
    groups = json.loads((SPEC / "vectors" / "joints.json").read_text())["groups"]
    return next(group["model"] for group in groups if group["model"].get("name") == name)


FOLLOWER_BEFORE_PRISMATIC = "DH modified with a follower before a prismatic joint"


def test_variables_and_chain_joints_are_indexed_apart() -> None:
    # Chain joints turn, coupled (follows turn), slide, wrist; the variables turn, slide, wrist.
    robot = dk.load_model(joints_group_model(FOLLOWER_BEFORE_PRISMATIC))
    assert robot.dof == 3 and robot.chain_size == 4
    assert robot.has_followers
    assert robot.variable_names == ["turn", "slide", "wrist"]
    assert robot.variable_types == ["revolute", "prismatic", "revolute"]
    assert robot.variable_pitches == [0.0, 0.0, 0.0]
    assert robot.chain_joint_names == ["turn", "coupled", "slide", "wrist"]
    assert robot.chain_joint_types == ["revolute", "revolute", "prismatic", "revolute"]
    assert robot.chain_joint_pitches == [0.0] * 4
    assert (robot.joint_names, robot.joint_types, robot.pitches) == (
        robot.variable_names,
        robot.variable_types,
        robot.variable_pitches,
    )
    assert robot.off_chain == []
    assert robot.mimics == [
        {"joint": "coupled", "leader": "turn", "multiplier": 0.5, "offset": pytest.approx(np.deg2rad(10))}
    ]
    # angle_unit "deg" turns the revolute limits into radians; the slide's stay in metres.
    np.testing.assert_allclose(robot.limits[:2], [np.deg2rad([-170.0, 170.0]), [0.0, 0.8]], rtol=0, atol=1e-15)
    assert np.all(np.isinf(robot.limits[2]))
    # Random configurations, IK's start and the sampling box follow the variables' types.
    box = dk.analysis.sampling_limits(robot)
    np.testing.assert_array_equal(box[2], [-np.pi, np.pi])
    assert "joints=rpr" in repr(robot)


def test_off_chain_leader_of_the_panda_right_finger() -> None:
    robot = dk.load(SPEC / "vectors" / "urdf" / "panda.urdf", base="panda_link0", tip="panda_rightfinger")
    assert robot.off_chain == [{"name": "panda_finger_joint1", "type": "prismatic", "limits": [0.0, 0.04]}]
    assert robot.dof == 8 and robot.chain_size == 8 and robot.has_followers
    assert robot.variable_names == [f"panda_joint{i}" for i in range(1, 8)] + ["panda_finger_joint1"]
    assert robot.chain_joint_names == [f"panda_joint{i}" for i in range(1, 8)] + ["panda_finger_joint2"]
    assert robot.variable_types[7] == "prismatic" and robot.chain_joint_types[7] == "prismatic"
    assert robot.mimics == [
        {"joint": "panda_finger_joint2", "leader": "panda_finger_joint1", "multiplier": 1.0, "offset": 0.0}
    ]
    np.testing.assert_array_equal(robot.limits[7], [0.0, 0.04])
    # The leader's column is its follower's chain column (multiplier 1): that of the same
    # chain with the follower made independent, and the finite differences of fk.
    free = dk.load_urdf(
        (URDF / "panda.urdf").read_text().replace('<mimic joint="panda_finger_joint1" />', ""),
        "panda_link0",
        "panda_rightfinger",
    )
    assert free.variable_names[7] == "panda_finger_joint2" and not free.has_followers
    q = np.random.default_rng(15).uniform(-1, 1, 8)
    q[7] = 0.02
    for frame in ("space", "body", "hybrid"):
        J = robot.jacobian(q, frame)
        np.testing.assert_allclose(J, free.jacobian(q, frame), rtol=0, atol=1e-14)
        np.testing.assert_allclose(J, finite_difference(robot, q, frame), rtol=0, atol=1e-7)
    assert np.all(robot.jacobian(q, link="panda_link7")[:, 7] == 0.0)
    with pytest.raises(dk.DiffkinError) as error:
        dk.jacobian_dot(robot, q, np.ones(8))
    assert error.value.code == "mimic_unsupported"


ODD = "a&b<c>\"d'"


def off_chain_robot() -> dk.Robot:
    """Joint 'knuckle' follows the off-chain 'finger', 'slide' the off-chain thumb; odd names."""
    joints = [
        {"type": "revolute", "a": 0.3, "alpha": 0.4, "d": 0.1, "theta": 0.2, "name": "shoulder", "limits": [-2, 2]},
        {
            "type": "revolute",
            "a": 0.2,
            "alpha": -0.7,
            "d": 0.0,
            "theta": 0.5,
            "name": "knuckle",
            "mimic": {"joint": "finger", "multiplier": -0.5, "offset": 0.25},
        },
        {
            "type": "prismatic",
            "a": 0.1,
            "alpha": 1.1,
            "d": 0.2,
            "theta": -0.3,
            "name": "slide",
            "limits": [0, 0.3],
            "mimic": {"joint": "thumb " + ODD, "multiplier": 2.0, "offset": 0.01},
        },
    ]
    off_chain = [
        {"name": "thumb " + ODD, "type": "prismatic", "limits": [0.0, 0.04]},
        {"name": "finger", "type": "revolute", "limits": [-0.5, 0.5]},
    ]
    return dk.Robot.from_dh(joints, name="hand " + ODD, off_chain=off_chain)


def test_off_chain_leaders_take_their_first_followers_place() -> None:
    robot = off_chain_robot()
    assert robot.variable_names == ["shoulder", "finger", "thumb " + ODD]
    assert robot.variable_types == ["revolute", "revolute", "prismatic"]
    assert [leader["name"] for leader in robot.off_chain] == ["finger", "thumb " + ODD]
    free = dk.Robot.from_dh(
        [
            [0.3, 0.4, 0.1, 0.2],
            [0.2, -0.7, 0.0, 0.5],
            {"type": "prismatic", "a": 0.1, "alpha": 1.1, "d": 0.2, "theta": -0.3},
        ]
    )
    q = np.array([0.4, -0.3, 0.02])
    q_chain = np.array([q[0], -0.5 * q[1] + 0.25, 2.0 * q[2] + 0.01])
    np.testing.assert_allclose(robot.fk(q), free.fk(q_chain), rtol=0, atol=1e-15)
    J_chain = free.jacobian(q_chain)
    np.testing.assert_allclose(robot.jacobian(q), J_chain * [1.0, -0.5, 2.0], rtol=0, atol=1e-14)


def test_off_chain_round_trips(tmp_path) -> None:
    robot = off_chain_robot()
    model = dk.to_model(robot)
    assert model["poe"]["off_chain"] == [
        {"name": "finger", "type": "revolute", "limits": [-0.5, 0.5]},
        {"name": "thumb " + ODD, "type": "prismatic", "limits": [0.0, 0.04]},
    ]
    assert "off_chain" not in dk.to_model(dk.load("ur5"))["poe"]
    dk.validate_model(model)
    dk.save(robot, tmp_path / "hand.urdf")
    from_urdf = dk.load(tmp_path / "hand.urdf", tip="tool0")
    from_poe = dk.Robot.from_poe(
        robot.screws(),
        robot.home(),
        base=robot.base,
        tool=robot.tool,
        name=robot.name,
        joints=model["poe"]["joints"],
        off_chain=model["poe"]["off_chain"],
    )
    q = np.array([-0.6, 0.2, 0.03])
    for again in (dk.load_model(model), from_urdf, from_poe, pickle.loads(pickle.dumps(robot))):
        assert again.off_chain == robot.off_chain
        assert again.mimics == robot.mimics
        assert (again.variable_names, again.chain_joint_names) == (robot.variable_names, robot.chain_joint_names)
        np.testing.assert_array_equal(again.limits, robot.limits)
        np.testing.assert_allclose(again.fk(q), robot.fk(q), rtol=0, atol=1e-12)
        for frame in ("space", "body", "hybrid"):
            np.testing.assert_allclose(again.jacobian(q, frame), robot.jacobian(q, frame), rtol=0, atol=1e-12)
    assert pickle.loads(pickle.dumps(robot)) == robot
    assert dk.load_model(model) == dk.load_model(model)
    other = dk.to_model(robot)
    other["poe"]["off_chain"][0]["limits"] = [-0.5, 0.4]
    assert dk.load_model(other) != dk.load_model(model)
