"""The built-in models: each loads by name, and its home pose is the one its maker's
datasheet dimensions give (closed forms of the dimensions quoted in each file's source)."""

from __future__ import annotations

import json

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS

BUILT_IN = ["iiwa14", "irb120", "panda", "planar2r", "planar3r", "puma560", "stanford", "ur10", "ur5"]


def test_models_lists_the_model_files() -> None:
    assert dk.models() == sorted(p.stem for p in MODELS.glob("*.json"))
    assert set(BUILT_IN) <= set(dk.models())


@pytest.mark.parametrize("name", BUILT_IN)
def test_each_model_loads_by_name_and_cites_its_source(name: str) -> None:
    robot = dk.load(name)
    model = json.loads((MODELS / f"{name}.json").read_text())
    assert len(model["source"]) > 40
    np.testing.assert_array_equal(
        robot.jacobian(np.full(robot.dof, 0.3)), dk.load(MODELS / f"{name}.json").jacobian(np.full(robot.dof, 0.3))
    )


def test_unknown_name_lists_the_models() -> None:
    with pytest.raises(dk.DiffkinError, match="built-in models: iiwa14, irb120") as error:
        dk.load("ur55")
    assert error.value.code == "io_error"


def home_position(name: str) -> np.ndarray:
    return dk.load(name).fk(np.zeros(dk.load(name).dof))[:3, 3]


def test_ur_home_positions() -> None:
    # Stretched out along -x: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
    np.testing.assert_allclose(
        home_position("ur5"), [-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465], atol=1e-15
    )
    np.testing.assert_allclose(
        home_position("ur10"), [-0.612 - 0.5723, -(0.163941 + 0.0922), 0.1273 - 0.1157], atol=1e-15
    )


def test_iiwa14_is_upright_at_home() -> None:
    T = dk.load("iiwa14").fk(np.zeros(7))
    expected = np.eye(4)
    expected[2, 3] = 0.36 + 0.42 + 0.40 + 0.126
    np.testing.assert_allclose(T, expected, atol=1e-15)


def test_irb120_calibration_position() -> None:
    T = dk.load("irb120").fk(np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [0.302 + 0.072, 0.0, 0.290 + 0.270 + 0.070], atol=1e-15)
    np.testing.assert_allclose(T[:3, 2], [1.0, 0.0, 0.0], atol=1e-15)


def test_planar3r_is_planar() -> None:
    robot = dk.load("planar3r")
    q = np.array([0.3, -0.5, 0.9])
    angles = np.cumsum(q)
    p = np.array([np.sum([1.0, 0.8, 0.5] * np.cos(angles)), np.sum([1.0, 0.8, 0.5] * np.sin(angles)), 0.0])
    np.testing.assert_allclose(robot.fk(q)[:3, 3], p, atol=1e-15)


def test_limits_and_names_are_read_in_degrees() -> None:
    robot = dk.load("irb120")
    assert robot.joint_names == [f"axis{i}" for i in range(1, 7)]
    np.testing.assert_allclose(robot.limits[2], np.radians([-110.0, 70.0]))
    assert np.all(np.isinf(dk.load("planar2r").limits))


URDF = MODELS.parent / "spec" / "vectors" / "urdf"


@pytest.mark.parametrize(
    "name, urdf, base, tip",
    [
        ("ur5", "ur5.urdf", "base_link", "tool0"),
        ("ur10", "ur10.urdf", "base_link", "tool0"),
        ("panda", "panda.urdf", "panda_link0", "panda_link8"),
    ],
)
def test_built_in_models_are_their_urdfs_up_to_base_and_tool(name: str, urdf: str, base: str, tip: str) -> None:
    """example-robot-data's URDF of the same robot: equal once a constant base and tool
    offset are allowed. The UR URDFs turn base_link half a turn about z and tool0 against
    the DH frame 6; the Panda's DH model ends at the flange, panda_link8."""
    built_in, from_urdf = dk.load(name), dk.load(URDF / urdf, base=base, tip=tip)
    report = dk.equivalent(built_in, from_urdf, samples=50, base_offset=True, tool_offset=True)
    assert report.equivalent, str(report)
    if name.startswith("ur"):
        assert not dk.equivalent(built_in, from_urdf, samples=5).equivalent
