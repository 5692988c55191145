"""Every case of every spec/vectors file, whose values come from peer libraries."""

from __future__ import annotations

import json

import diffkin as dk
import numpy as np
import pytest
from conftest import SPEC

FILES = sorted((SPEC / "vectors").glob("*.json"))


def cases():
    for path in FILES:
        data = json.loads(path.read_text())
        for group in data["groups"]:
            for case in group["cases"]:
                yield pytest.param(group["model"], case, data["tolerance"]["abs"], id=f"{path.stem}:{case['id']}")


def test_vector_files_are_present() -> None:
    assert len(FILES) >= 5
    for path in FILES:
        data = json.loads(path.read_text())
        assert data["schema"] == "diffkin-vectors/1"
        assert data["number_of_cases"] == sum(len(g["cases"]) for g in data["groups"])
        flags = {flag for g in data["groups"] for c in g["cases"] for flag in c["flags"]}
        assert flags <= set(data["notes"]), f"{path.name}: flags without a note: {flags - set(data['notes'])}"


def test_the_groups_include_off_chain_leaders_and_moved_variables() -> None:
    # joints.json: the Panda's right finger and Tiago Pro's fingertip lead off the chain; they,
    # the DH follower before a prismatic joint and the mimic arms have variables k whose chain
    # joint is not k.
    off_chain, moved = [], []
    for path in FILES:
        for group in json.loads(path.read_text())["groups"]:
            robot = dk.load_model(group["model"], source=path.name, base_dir=SPEC / "vectors")
            if robot.off_chain:
                off_chain.append(robot.off_chain[0]["name"])
            if robot.variable_names != robot.chain_joint_names[: robot.dof]:
                moved.append(robot.name)
    assert {"panda_finger_joint1", "gripper_left_finger_joint"} <= set(off_chain)
    assert len(moved) >= 4


@pytest.mark.usefixtures("each_simd_level")
@pytest.mark.parametrize("model, case, tol", list(cases()))
def test_case(model: dict, case: dict, tol: float) -> None:
    robot = dk.load_model(model, source=case["id"], base_dir=SPEC / "vectors")
    q = np.array(case["q"])
    np.testing.assert_allclose(robot.fk(q), case["T"], rtol=0, atol=tol)
    for key, frame in (("J_space", "space"), ("J_body", "body"), ("J_hybrid", "hybrid")):
        expected = np.array(case[key])
        np.testing.assert_allclose(robot.jacobian(q, frame), expected, rtol=0, atol=tol, err_msg=key)
        np.testing.assert_allclose(
            robot.jacobian(q, frame, order="vw"),
            np.vstack([expected[3:], expected[:3]]),
            rtol=0,
            atol=tol,
            err_msg=key + " vw",
        )
