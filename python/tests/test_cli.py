"""The diffkin command, run in a subprocess as a user runs it.

Expected values come from the lesson's closed forms for the planar 2R arm (l1 = 1,
l2 = 0.8) or from the library calls the command stands for.
"""

from __future__ import annotations

import csv
import io
import json
import pathlib
import subprocess
import sys
from typing import Any

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS

DIFFKIN = pathlib.Path(sys.executable).with_name("diffkin")
L1, L2 = 1.0, 0.8
Q = np.array([0.5, -0.3])
PUMA_Q = "0,-0.5,0.8,0,0.6,0"


def diffkin(*args: str, cwd: pathlib.Path | None = None) -> subprocess.CompletedProcess[str]:
    """Runs the installed diffkin command with ``args``."""
    return subprocess.run([str(DIFFKIN), *args], capture_output=True, text=True, timeout=120, cwd=cwd)


def succeeds(*args: str) -> str:
    """The standard output of a diffkin run that must exit 0."""
    run = diffkin(*args)
    assert run.returncode == 0, run.stderr
    return run.stdout


def strict_json(text: str) -> Any:
    """``text`` parsed as strict JSON (RFC 8259), as JSON.parse and jq read it: NaN,
    Infinity and -Infinity, which Python's json module reads by default, are refused."""

    def refuse(token: str) -> None:
        raise AssertionError(f"not JSON: the token {token} in {text[:200]!r}")

    return json.loads(text, parse_constant=refuse)


def fails(status: int, *args: str) -> str:
    """The standard error of a diffkin run that must exit with ``status``, with no traceback."""
    run = diffkin(*args)
    assert run.returncode == status, (run.stdout, run.stderr)
    assert "Traceback" not in run.stderr
    return run.stderr


def p_closed_form(q1: float, q2: float) -> np.ndarray:
    """Section 7: the end-effector position of the planar 2R arm."""
    return np.array([L1 * np.cos(q1) + L2 * np.cos(q1 + q2), L1 * np.sin(q1) + L2 * np.sin(q1 + q2), 0.0])


def planar_closed_form(q1: float, q2: float) -> np.ndarray:
    """Section 7: J_planar, rows (omega_z, v_x, v_y)."""
    return np.array(
        [
            [1.0, 1.0],
            [-L1 * np.sin(q1) - L2 * np.sin(q1 + q2), -L2 * np.sin(q1 + q2)],
            [L1 * np.cos(q1) + L2 * np.cos(q1 + q2), L2 * np.cos(q1 + q2)],
        ]
    )


def test_the_command_is_installed_with_the_package() -> None:
    assert DIFFKIN.is_file()
    assert dk.__version__ in succeeds("--version")
    module = subprocess.run([sys.executable, "-m", "diffkin", "models"], capture_output=True, text=True, timeout=120)
    assert module.returncode == 0 and "planar2r" in module.stdout


def test_help_lists_every_subcommand() -> None:
    text = succeeds("--help")
    for command in ("fk", "jacobian", "check", "equivalent", "convert", "models", "manipulability", "plot", "sweep"):
        assert command in text


def test_fk_of_a_builtin_robot_is_the_closed_form() -> None:
    record = strict_json(succeeds("fk", "planar2r", "--q", "0.5,-0.3", "--format", "json"))
    T = np.array(record["T"])
    np.testing.assert_allclose(T[:3, 3], p_closed_form(*Q), atol=1e-15)
    np.testing.assert_allclose(T[:2, :2], [[np.cos(0.2), -np.sin(0.2)], [np.sin(0.2), np.cos(0.2)]], atol=1e-15)
    assert record["q"] == [0.5, -0.3]


def test_q_in_degrees_is_converted_to_radians() -> None:
    record = strict_json(
        succeeds("jacobian", "planar2r", "--q", "30 -20", "--deg", "--frame", "hybrid", "--format", "json")
    )
    q = np.deg2rad([30.0, -20.0])
    np.testing.assert_allclose(record["q"], q, atol=1e-15)
    J_hybrid = np.array(record["J_hybrid"])
    np.testing.assert_allclose(
        J_hybrid[[dk.ANGULAR + 2, dk.LINEAR + 0, dk.LINEAR + 1]], planar_closed_form(*q), atol=1e-15
    )


def test_degrees_leave_prismatic_joints_in_metres() -> None:
    stanford = dk.load(MODELS / "stanford.json")
    q_deg = np.array([10.0, 20.0, 0.3, 40.0, 50.0, 60.0])
    record = strict_json(succeeds("fk", "stanford", "--q", ",".join(map(str, q_deg)), "--deg", "--format", "json"))
    expected = np.where(np.array(stanford.joint_types) == "prismatic", q_deg, np.deg2rad(q_deg))
    np.testing.assert_allclose(record["q"], expected, atol=1e-15)


def test_degrees_follow_the_variables_not_the_chain_joints(tmp_path: pathlib.Path) -> None:
    # Chain joints turn, coupled (a follower), slide, wrist; q = (turn, slide, wrist): the
    # second entry of q is the prismatic slide although chain joint 2 is revolute.
    groups = json.loads((MODELS.parent / "spec" / "vectors" / "joints.json").read_text())["groups"]
    model = next(
        g["model"] for g in groups if g["model"].get("name") == "DH modified with a follower before a prismatic joint"
    )
    path = tmp_path / "follower.json"
    path.write_text(json.dumps(model))
    in_degrees = strict_json(succeeds("fk", str(path), "--q", "30,0.5,20", "--deg", "--format", "json"))
    q = [float(np.deg2rad(30.0)), 0.5, float(np.deg2rad(20.0))]
    in_radians = strict_json(succeeds("fk", str(path), "--q", ",".join(map(repr, q)), "--format", "json"))
    np.testing.assert_allclose(in_degrees["q"], q, rtol=0, atol=1e-15)
    np.testing.assert_allclose(in_degrees["T"], in_radians["T"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(in_radians["T"], dk.load(path).fk(q), rtol=0, atol=1e-15)


@pytest.mark.parametrize("frame", ["space", "body", "hybrid"])
@pytest.mark.parametrize("order", ["wv", "vw"])
def test_jacobian_json_is_the_library_call(frame: str, order: str) -> None:
    record = strict_json(
        succeeds("jacobian", "puma560", "--q", PUMA_Q, "--frame", frame, "--order", order, "--format", "json")
    )
    puma = dk.load(MODELS / "puma560.json")
    q = np.array([float(x) for x in PUMA_Q.split(",")])
    assert (record["frame"], record["order"]) == (frame, order)
    np.testing.assert_array_equal(record[f"J_{frame}"], puma.jacobian(q, frame, order))


def test_jacobian_table_is_aligned_and_labelled() -> None:
    lines = succeeds("jacobian", "planar2r", "--q", "0.5,-0.3", "--frame", "hybrid").splitlines()
    assert "J_hybrid of planar 2R" in lines[0]
    rows = {line.split()[0]: line for line in lines if line.split() and line.split()[0].startswith(("omega", "v_"))}
    assert list(rows) == ["omega_x", "omega_y", "omega_z", "v_x", "v_y", "v_z"]
    assert len({len(line.rstrip()) for line in rows.values()}) == 1  # right-aligned numbers end in one column
    expected = planar_closed_form(*Q)
    assert rows["v_x"].split()[1:] == [f"{expected[1, 0]:.4f}", f"{expected[1, 1]:.4f}"]


def test_jacobian_csv_has_a_header_and_full_precision() -> None:
    rows = list(
        csv.reader(
            io.StringIO(succeeds("jacobian", "planar2r", "--q", "0.5,-0.3", "--frame", "hybrid", "--format", "csv"))
        )
    )
    assert rows[0] == ["row", "q_1", "q_2"]
    by_label = {row[0]: [float(x) for x in row[1:]] for row in rows[1:]}
    np.testing.assert_allclose(by_label["v_y"], planar_closed_form(*Q)[2], atol=1e-15)


def test_q_defaults_to_home() -> None:
    record = strict_json(succeeds("fk", "planar2r", "--format", "json"))
    np.testing.assert_allclose(np.array(record["T"])[:3, 3], [L1 + L2, 0, 0], atol=1e-15)


def test_models_lists_the_builtin_robots() -> None:
    record = strict_json(succeeds("models", "--format", "json"))
    names = {model["name"]: model for model in record["models"]}
    assert {"planar2r", "puma560", "panda", "stanford"} <= set(names)
    assert names["stanford"]["joints"][2] == "prismatic"
    assert "planar2r" in succeeds("models")


def test_a_model_file_is_a_robot() -> None:
    record = strict_json(succeeds("fk", str(MODELS / "planar2r.json"), "--q", "0.5,-0.3", "--format", "json"))
    np.testing.assert_allclose(np.array(record["T"])[:3, 3], p_closed_form(*Q), atol=1e-15)


@pytest.mark.parametrize("suffix", [".json", ".urdf"])
def test_convert_writes_a_robot_with_the_same_kinematics(tmp_path: pathlib.Path, suffix: str) -> None:
    target = tmp_path / f"stanford{suffix}"
    succeeds("convert", "stanford", str(target))
    converted, stanford = dk.load(target), dk.load(MODELS / "stanford.json")
    q = np.random.default_rng(1).uniform(-1.5, 1.5, (20, 6))
    np.testing.assert_allclose(converted.fk(q), stanford.fk(q), atol=1e-12)
    np.testing.assert_allclose(converted.jacobian(q, "body"), stanford.jacobian(q, "body"), atol=1e-12)
    again = tmp_path / "again.json"
    succeeds("convert", str(target), str(again))
    np.testing.assert_allclose(dk.load(again).jacobian(q, "hybrid"), stanford.jacobian(q, "hybrid"), atol=1e-12)


def test_urdf_with_base_and_tip(tmp_path: pathlib.Path) -> None:
    urdf = tmp_path / "planar2r.urdf"
    urdf.write_text("""<robot name="planar2r">
  <link name="base"/><link name="link1"/><link name="link2"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="e" type="fixed"><parent link="link2"/><child link="tool"/><origin xyz="0.8 0 0"/></joint>
</robot>
""")
    record = strict_json(
        succeeds("fk", str(urdf), "--base", "base", "--tip", "tool", "--q", "0.5,-0.3", "--format", "json")
    )
    np.testing.assert_allclose(np.array(record["T"])[:3, 3], p_closed_form(*Q), atol=1e-12)


def test_errors_are_one_line_and_exit_1(tmp_path: pathlib.Path) -> None:
    missing = fails(1, "fk", str(tmp_path / "nothing.json"))
    assert missing.startswith("diffkin: error [io_error]: ") and missing.count("\n") == 1
    assert fails(1, "fk", "no-such-robot").startswith("diffkin: error [io_error]: no-such-robot")
    assert fails(1, "fk", "planar2r", "--q", "0.5").startswith("diffkin: error [q_shape]: ")
    assert fails(1, "fk", "planar2r", "--q", "nan,0").startswith("diffkin: error [non_finite]: ")
    broken = tmp_path / "broken.json"
    broken.write_text('{"name": "x", "dh": ')
    assert fails(1, "jacobian", str(broken)).startswith("diffkin: error [json_syntax]: ")
    unknown = tmp_path / "unknown.json"
    unknown.write_text(
        '{"dh": {"convention": "standard", "joints": [{"type": "revolute", "a": 1, "alpah": 0, "d": 0, "theta": 0}]}}'
    )
    assert fails(1, "fk", str(unknown)).startswith("diffkin: error [unknown_field]: ")
    unwritable = fails(1, "plot", "planar2r", "-o", str(tmp_path / "no" / "such" / "arm.png"))
    assert unwritable.startswith("diffkin: error [io_error]: ") and unwritable.count("\n") == 1


def test_usage_errors_exit_2() -> None:
    assert "'x' is not a number" in fails(2, "fk", "planar2r", "--q", "0.5,x")
    assert "--frame" in fails(2, "jacobian", "planar2r", "--frame", "world")
    assert ".png or .svg" in fails(2, "plot", "planar2r", "-o", "arm.jpg")
    assert "No such command" in fails(2, "fkk", "planar2r")
    assert "Missing argument" in fails(2, "fk")


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_plot_writes_the_picture(tmp_path: pathlib.Path, suffix: str) -> None:
    for robot, q in (("planar2r", "0.5,-0.3"), ("stanford", "0.3,-0.5,0.4,0,0.6,0")):
        picture = tmp_path / f"{robot}{suffix}"
        succeeds("plot", robot, "--q", q, "--screws", "-o", str(picture))
        head = picture.read_bytes()[:200]
        assert picture.stat().st_size > 5000
        assert head.startswith(b"\x89PNG") if suffix == ".png" else b"<svg" in picture.read_bytes()[:2000]


def test_plot_with_the_ellipse(tmp_path: pathlib.Path) -> None:
    picture = tmp_path / "arm.png"
    succeeds("plot", "planar2r", "--q", "0.5,-0.3", "--ellipsoid", "-o", str(picture))
    assert picture.stat().st_size > 5000


def test_manipulability_of_the_planar_arm_is_l1_l2_sin_q2() -> None:
    record = strict_json(succeeds("manipulability", "planar2r", "--q", "0.5,-0.3", "--format", "json"))
    assert record["value"] == pytest.approx(L1 * L2 * abs(np.sin(-0.3)), abs=1e-12)  # |det J_v| of J_planar
    assert "--measure" in fails(2, "manipulability", "planar2r", "--measure", "dexterity")


def test_sweep_writes_the_csv_and_the_heat_map(tmp_path: pathlib.Path) -> None:
    table, picture = tmp_path / "sweep.csv", tmp_path / "heat.png"
    succeeds("sweep", "planar2r", "--steps", "21", "-o", str(table), "--plot", str(picture))
    rows = list(csv.reader(table.open()))
    assert rows[0] == ["q_1", "q_2", "x", "y", "z", "yoshikawa"]
    values = np.array(rows[1:], dtype=float)
    assert len(values) == 21 * 21
    np.testing.assert_allclose(values[:, 5], L1 * L2 * np.abs(np.sin(values[:, 1])), atol=1e-12)
    np.testing.assert_allclose(values[:, 2:5], [p_closed_form(*q) for q in values[:, :2]], atol=1e-14)
    assert picture.read_bytes().startswith(b"\x89PNG") and picture.stat().st_size > 5000


def test_sweep_to_standard_output_over_chosen_joints_in_degrees() -> None:
    rows = list(
        csv.reader(
            io.StringIO(
                succeeds("sweep", "puma560", "--joints", "2,3", "--steps", "3", "--range", "-90", "90", "--deg")
            )
        )
    )
    values = np.array(rows[1:], dtype=float)
    assert len(values) == 9
    np.testing.assert_allclose(sorted(set(values[:, 1])), np.deg2rad([-90, 0, 90]), atol=1e-15)
    np.testing.assert_array_equal(values[:, [0, 3, 4, 5]], 0.0)
    assert "different joints, each once" in fails(2, "sweep", "planar2r", "--joints", "1,1")


def test_check_passes_for_builtin_robots() -> None:
    for robot in ("planar2r", "stanford"):
        assert "PASSED" in succeeds("check", robot)
    record = strict_json(succeeds("check", "puma560", "--q", PUMA_Q, "--format", "json"))
    assert record["passed"] and record["q"] == [float(x) for x in PUMA_Q.split(",")]
    assert {(e["quantity"], e["frame"]) for e in record["entries"]} >= {
        ("jacobian", f) for f in ("space", "body", "hybrid")
    }


def test_a_failed_check_exits_3() -> None:
    run = diffkin("check", "puma560", "--q", PUMA_Q, "--tolerance", "1e-30")
    assert run.returncode == 3 and "FAILED" in run.stdout


def test_equivalent_dh_and_its_poe_conversion(tmp_path: pathlib.Path) -> None:
    converted = tmp_path / "puma_poe.json"
    succeeds("convert", "puma560", str(converted))
    assert "EQUIVALENT" in succeeds("equivalent", "puma560", str(converted))
    record = strict_json(succeeds("equivalent", "puma560", str(converted), "--format", "json"))
    assert record["equivalent"] and max(record["errors"].values()) < 1e-9
    fails(3, "equivalent", "puma560", "stanford")


def test_json_is_strict_where_a_number_is_not_finite() -> None:
    """At q = 0 the planar arm is stretched out along x: its translational Jacobian is
    [[0, 0], [l1 + l2, l2]], of rank 1, so the condition number is infinite and JSON gets null."""
    singular = strict_json(
        succeeds("manipulability", "planar2r", "--q", "0,0", "--measure", "condition", "--format", "json")
    )
    assert singular["value"] is None and singular["measure"] == "condition"
    regular = strict_json(
        succeeds("manipulability", "planar2r", "--q", "0.5,-0.3", "--measure", "condition", "--format", "json")
    )
    J_v = planar_closed_form(0.5, -0.3)[1:]
    assert regular["value"] == pytest.approx(np.linalg.cond(J_v), rel=1e-12)
    different = strict_json(diffkin("equivalent", "puma560", "planar2r", "--format", "json").stdout)
    assert different["equivalent"] is False
