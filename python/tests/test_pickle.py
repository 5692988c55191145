"""Robots pickle, copy and compare: a copy, in this process or in another one started by
spawn or forkserver, is equal to the original and still passes the peers' vectors.

Expected values come from the peer-generated spec/vectors files and from dk.equivalent's
comparison of motion; equality itself is defined by Robot's docstring.
"""

from __future__ import annotations

import concurrent.futures
import copy
import json
import multiprocessing
import pathlib
import pickle
import shutil

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS, SPEC

VECTORS = SPEC / "vectors"
MIMIC_URDF = """<robot name="gripper">
  <link name="base"/><link name="a_link"/><link name="b_link"/><link name="c_link"/><link name="tip"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="a_link"/><origin xyz="0 0 0.3" rpy="0.1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="b" type="prismatic"><parent link="a_link"/><child link="b_link"/><origin xyz="0.4 0 0"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="c" type="continuous"><parent link="b_link"/><child link="c_link"/><origin xyz="0 0.2 0.1"/>
    <axis xyz="0 -1 0"/><mimic joint="a" multiplier="-1.5" offset="0.2"/></joint>
  <joint name="t" type="fixed"><parent link="c_link"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
</robot>
"""


def robots() -> dict[str, dk.Robot]:
    """Robots made every way the API makes them."""
    base = dk.se3.exp([0.1, -0.2, 0.3, 0.5, 0.0, -0.1])
    tool = dk.se3.exp([0.0, 0.4, 0.0, 0.0, 0.0, 0.12])
    return {
        "built-in DH": dk.load("puma560"),
        "built-in modified DH, degrees": dk.load("panda"),
        "from_dh with base, tool and name": dk.Robot.from_dh(
            [[0.3, 0.2, 0.1, 0.0], [0.5, -1.0, 0.0, 0.4]], convention="modified", base=base, tool=tool, name="two links"
        ),
        "from_poe, body form, screw joint": dk.Robot.from_poe(
            [[0, 0, 1, 0, 0, 0.05], [0, 0, 0, 1, 0, 0]], np.eye(4), form="body", tool=tool
        ),
        "URDF text with limits and a mimic": dk.load_urdf(MIMIC_URDF, source="gripper.urdf"),
        "URDF file between two links": dk.load(VECTORS / "urdf" / "ur5.urdf", base="base_link", tip="tool0"),
        "model naming a URDF, with base and tool": dk.load_model(
            {
                "name": "moved ur10",
                "urdf": {"path": "urdf/ur10.urdf", "base": "base_link", "tip": "tool0"},
                "base": base.tolist(),
                "tool": tool.tolist(),
            },
            base_dir=VECTORS,
        ),
        "to_poe of a URDF robot": dk.load(
            VECTORS / "urdf" / "panda.urdf", base="panda_link0", tip="panda_link8"
        ).to_poe("body"),
    }


ROBOTS = robots()


def same_everything(a: dk.Robot, b: dk.Robot) -> None:
    """Every property of a equals b's, and so do FK, the Jacobians and the frames."""
    assert (a.name, a.dof, a.chain_size, a.joint_names, a.joint_types, a.pitches, a.mimics) == (
        b.name,
        b.dof,
        b.chain_size,
        b.joint_names,
        b.joint_types,
        b.pitches,
        b.mimics,
    )
    np.testing.assert_array_equal(a.limits, b.limits)
    np.testing.assert_array_equal(a.base, b.base)
    np.testing.assert_array_equal(a.tool, b.tool)
    Q = np.random.default_rng(7).uniform(-1.0, 1.0, (5, a.dof))
    # The copy is built by the same steps from the same numbers, so its chain is the same to
    # the bit (a == b), and so are the results of the same code on it.
    for q in Q:
        np.testing.assert_array_equal(a.fk(q), b.fk(q))
        np.testing.assert_array_equal(a.frames(q), b.frames(q))
        for frame in ("space", "body", "hybrid"):
            np.testing.assert_array_equal(a.jacobian(q, frame), b.jacobian(q, frame))


@pytest.mark.parametrize("name", list(ROBOTS))
@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_a_pickled_robot_is_equal_and_the_same(name: str, protocol: int) -> None:
    robot = ROBOTS[name]
    again = pickle.loads(pickle.dumps(robot, protocol=protocol))
    assert again == robot and hash(again) == hash(robot)
    same_everything(again, robot)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_copies_are_equal_and_the_same(name: str) -> None:
    robot = ROBOTS[name]
    for duplicate in (copy.copy(robot), copy.deepcopy(robot), copy.deepcopy([robot, robot])[1]):
        assert duplicate is not robot
        assert duplicate == robot and hash(duplicate) == hash(robot)
        same_everything(duplicate, robot)


def vector_groups() -> list[tuple[str, dict, dict, float]]:
    groups = []
    for path in sorted(VECTORS.glob("*.json")):
        data = json.loads(path.read_text())
        groups += [
            (f"{path.stem}:{k}", group["model"], group["cases"][0], data["tolerance"]["abs"])
            for k, group in enumerate(data["groups"])
        ]
    return groups


@pytest.mark.parametrize("label, model, case, tol", vector_groups(), ids=[g[0] for g in vector_groups()])
def test_an_unpickled_robot_passes_the_peers_vectors(label: str, model: dict, case: dict, tol: float) -> None:
    robot = pickle.loads(pickle.dumps(dk.load_model(model, source=label, base_dir=VECTORS)))
    q = np.array(case["q"])
    np.testing.assert_allclose(robot.fk(q), case["T"], rtol=0, atol=tol)
    for frame in ("space", "body", "hybrid"):
        np.testing.assert_allclose(robot.jacobian(q, frame), case[f"J_{frame}"], rtol=0, atol=tol)


def test_a_robot_pickles_without_the_files_it_came_from(tmp_path: pathlib.Path) -> None:
    shutil.copy(VECTORS / "urdf" / "ur5.urdf", tmp_path / "arm.urdf")
    (tmp_path / "arm.json").write_text(json.dumps({"urdf": {"path": "arm.urdf", "base": "base_link", "tip": "tool0"}}))
    robot = dk.load(tmp_path / "arm.json")
    state = pickle.dumps(robot)
    shutil.rmtree(tmp_path)
    assert pickle.loads(state) == robot


def test_equality_is_the_same_model() -> None:
    puma = dk.load("puma560")
    assert puma == dk.load(MODELS / "puma560.json")  # the same file, reached by name or path
    assert puma == dk.load_model(json.loads((MODELS / "puma560.json").read_text()))
    poe = puma.to_poe("space")
    assert poe != puma and dk.equivalent(poe, puma).equivalent  # the same motion, another model
    assert poe == puma.to_poe("space") and poe != puma.to_poe("body")
    rows = [[0.3, 0.2, 0.1, 0.0], [0.5, -1.0, 0.0, 0.4]]
    assert dk.Robot.from_dh(rows, name="a") == dk.Robot.from_dh(rows, name="a")
    assert dk.Robot.from_dh(rows, name="a") != dk.Robot.from_dh(rows, name="b")
    assert dk.Robot.from_dh(rows) != dk.Robot.from_dh(rows, tool=dk.se3.exp([0, 0, 0, 0, 0, 1e-9]))
    model = json.loads((MODELS / "planar2r.json").read_text())
    renamed, limited = copy.deepcopy(model), copy.deepcopy(model)
    renamed["dh"]["joints"][0]["name"] = "first"
    limited["dh"]["joints"][1]["limits"] = [-1.0, 1.0]
    planar = dk.load_model(model)
    assert planar != dk.load_model(renamed) and planar != dk.load_model(limited)
    assert (puma == "puma560") is False and puma != 1
    assert len({puma, dk.load("puma560"), poe, copy.copy(poe)}) == 2


def test_a_foreign_state_is_refused() -> None:
    state = pickle.dumps(dk.load("planar2r"))
    assert b"diffkin-robot/1" in state
    with pytest.raises(dk.DiffkinError, match="diffkin-robot/9") as error:
        pickle.loads(state.replace(b"diffkin-robot/1", b"diffkin-robot/9"))
    assert error.value.code == "wrong_type"


def evaluate(robot: dk.Robot, Q: np.ndarray) -> tuple[dk.Robot, np.ndarray, np.ndarray]:
    """In a worker process: the robot as it came, and its poses and hybrid Jacobians at Q."""
    return robot, robot.fk(Q), robot.jacobian(Q, "hybrid")


@pytest.mark.parametrize("method", ["spawn", "forkserver"])
def test_robots_go_to_spawned_and_forkserver_workers(method: str) -> None:
    chosen = ["built-in DH", "URDF text with limits and a mimic", "to_poe of a URDF robot"]
    context = multiprocessing.get_context(method)
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        jobs = {
            name: pool.submit(evaluate, ROBOTS[name], np.random.default_rng(3).uniform(-1, 1, (64, ROBOTS[name].dof)))
            for name in chosen
        }
        for name, job in jobs.items():
            robot = ROBOTS[name]
            returned, T, J_hybrid = job.result(timeout=120)
            assert returned == robot
            Q = np.random.default_rng(3).uniform(-1, 1, (64, robot.dof))
            np.testing.assert_allclose(T, robot.fk(Q), rtol=0, atol=1e-12)
            np.testing.assert_allclose(J_hybrid, robot.jacobian(Q, "hybrid"), rtol=0, atol=1e-12)
