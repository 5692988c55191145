"""Hostile input to the Python layer (spec/CONVENTIONS.md §8.1, §9, §11): arrays numpy would
quietly reinterpret, objects the C++ conversion cannot hold, files that are not files, the
conformance runner's request, and the two index spaces of a robot with a mimic joint."""

from __future__ import annotations

import concurrent.futures
import json
import math
import os
import pathlib
import subprocess
import sys

import diffkin as dk
import numpy as np
import pytest
from conftest import conformance_runner

UR5 = dk.load("ur5")
Q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
DIFFKIN = pathlib.Path(sys.executable).with_name("diffkin")

# A mimic follower (joint 2 follows joint 1) before a prismatic joint: q has 2 entries, the
# chain 3 joints, and the second entry of q is the prismatic one.
MIMIC_PRISMATIC = {
    "dh": {
        "convention": "standard",
        "joints": [
            {"type": "revolute", "a": 0.4, "alpha": 0.0, "d": 0.1, "theta": 0.0, "name": "shoulder"},
            {
                "type": "revolute",
                "a": 0.3,
                "alpha": 0.0,
                "d": 0.0,
                "theta": 0.0,
                "name": "elbow",
                "mimic": {"joint": "shoulder", "multiplier": 1.0, "offset": 0.0},
            },
            {"type": "prismatic", "a": 0.0, "alpha": 0.0, "d": 0.05, "theta": 0.0, "name": "slide"},
        ],
    }
}


def planar_mimic_pose(theta: float, slide: float) -> np.ndarray:
    """The closed form of MIMIC_PRISMATIC's pose: two links turned by theta and 2 theta, then
    a slide along z."""
    c1, s1, c2, s2 = math.cos(theta), math.sin(theta), math.cos(2 * theta), math.sin(2 * theta)
    T = np.eye(4)
    T[:2, :2] = [[c2, -s2], [s2, c2]]
    T[:3, 3] = [0.4 * c1 + 0.3 * c2, 0.4 * s1 + 0.3 * s2, 0.1 + 0.05 + slide]
    return T


# ---------------------------------------------------------------------------------------
# Arrays


@pytest.mark.parametrize("call", ["fk", "jacobian", "fk_jacobian", "frames"])
def test_byte_swapped_q_reads_as_its_values(call: str) -> None:
    native = getattr(UR5, call)(Q)
    swapped = getattr(UR5, call)(Q.astype(">f8"))
    for a, b in zip(
        native if isinstance(native, tuple) else [native], swapped if isinstance(swapped, tuple) else [swapped]
    ):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-15)


def test_byte_swapped_batches_read_as_their_values() -> None:
    Q_batch = np.random.default_rng(4).uniform(-1, 1, (19, 6))
    np.testing.assert_allclose(
        UR5.jacobian(Q_batch.astype(">f8"), "body"), UR5.jacobian(Q_batch, "body"), rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        UR5.fk(Q_batch.astype(">f4")), UR5.fk(Q_batch.astype(np.float32).astype(np.float64)), rtol=0, atol=1e-12
    )


def test_byte_swapped_out_is_refused() -> None:
    with pytest.raises(dk.DiffkinError, match=">f8") as error:
        UR5.fk(Q, out=np.zeros((4, 4), ">f8"))
    assert error.value.code == "wrong_type"


@pytest.mark.parametrize(
    "q, what",
    [
        (["0.1"] * 6, "string"),
        ([True] * 6, "bool"),
        ([0.1, 0.2, 0.3, True, 0.5, 0.6], "bool"),
        ([[0.1] * 6, [0.1, 0.2, "0.3", 0.4, 0.5, 0.6]], "string"),
        (np.array(["0.1"] * 6), "<U3"),
        (np.ones(6, dtype=bool), "bool"),
        (Q + 0j, "complex"),
        ([None] * 6, "object"),
        (None, "NoneType"),
        (np.ma.masked_array(Q, mask=[1, 0, 0, 0, 0, 0]), "masked"),
    ],
)
@pytest.mark.parametrize("call", ["fk", "jacobian", "jacobians", "fk_jacobian"])
def test_q_that_is_not_real_numbers_is_refused(call: str, q: object, what: str) -> None:
    with pytest.raises(dk.DiffkinError, match=what) as error:
        getattr(UR5, call)(q)
    assert error.value.code == "wrong_type"


@pytest.mark.parametrize(
    "call",
    [
        lambda q: dk.manipulability(UR5, q),
        lambda q: dk.check(UR5, q),
        lambda q: dk.analysis.hessian(UR5, q),
        lambda q: dk.ik.joint_rates(UR5, q, np.ones(6)),
    ],
)
@pytest.mark.parametrize("q", [Q + 1e-3j, [True] * 6, np.ma.masked_array(Q, mask=[0, 1, 0, 0, 0, 0])])
def test_analysis_refuses_what_the_kinematics_refuses(call, q: object) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        call(q)
    assert error.value.code == "wrong_type"


def test_arrays_without_masked_entries_and_integer_arrays_are_read() -> None:
    np.testing.assert_array_equal(UR5.fk(np.ma.masked_array(Q)), UR5.fk(Q))
    np.testing.assert_array_equal(UR5.fk(np.arange(6)), UR5.fk(np.arange(6.0)))


def test_a_nul_inside_a_frame_name_is_refused() -> None:
    with pytest.raises(dk.DiffkinError, match=r"space\\x00junk") as error:
        UR5.jacobian(Q, "space\0junk")
    assert error.value.code == "unknown_frame"
    with pytest.raises(dk.DiffkinError) as error:
        UR5.jacobian(Q, "hybrid", "wv\0")
    assert error.value.code == "unknown_order"


@pytest.mark.parametrize("q", [[0.1, 0.2, 0.3, 0.4, 0.5, 2e100], [-1e300, 0, 0, 0, 0, 0]])
def test_joint_values_beyond_1e100_are_refused(q: list[float]) -> None:
    for Q_in in (q, [q] * 9):
        with pytest.raises(dk.DiffkinError, match="1e100|1e\\+100") as error:
            UR5.fk(Q_in)
        assert error.value.code == "out_of_range"


def test_a_pose_never_overflows_from_accepted_input() -> None:
    slide = dk.load_model(
        {
            "dh": {
                "convention": "standard",
                "joints": [{"type": "prismatic", "a": 0.0, "alpha": 0.0, "d": 0.0, "theta": 0.0}] * 3,
            }
        }
    )
    T = slide.fk([1e100, 1e100, 1e100])
    assert np.all(np.isfinite(T)) and T[2, 3] == pytest.approx(3e100)
    with pytest.raises(dk.DiffkinError) as error:
        slide.fk([1e308, 0, 0])
    assert error.value.code == "out_of_range"


# ---------------------------------------------------------------------------------------
# Python objects given as models


def test_a_list_that_holds_itself_is_refused() -> None:
    screws: list = []
    screws.append(screws)
    with pytest.raises(dk.DiffkinError, match="levels") as error:
        dk.Robot.from_poe(screws, np.eye(4))
    assert error.value.code == "wrong_type"


def test_deeply_nested_lists_are_refused() -> None:
    joints: list = [0.0]
    for _ in range(10_000):
        joints = [joints]
    with pytest.raises(dk.DiffkinError) as error:
        dk.Robot.from_dh(joints)
    assert error.value.code == "wrong_type"
    with pytest.raises(dk.DiffkinError) as error:
        dk.load_model({"dh": {"convention": "standard", "joints": joints}})
    assert error.value.code in ("wrong_type", "json_syntax")


def test_integers_beyond_the_double_range_are_non_finite() -> None:
    with pytest.raises(dk.DiffkinError) as error:
        dk.Robot.from_dh([[10**400, 0, 0, 0]])
    assert error.value.code == "non_finite"
    model = {
        "dh": {
            "convention": "standard",
            "joints": [{"type": "revolute", "a": 10**5000, "alpha": 0, "d": 0, "theta": 0}],
        }
    }
    with pytest.raises(dk.DiffkinError) as error:
        dk.load_model(model)
    assert error.value.code == "non_finite"


def test_strings_with_lone_surrogates_are_refused() -> None:
    model = {
        "dh": {
            "convention": "standard",
            "joints": [{"type": "revolute", "a": 1, "alpha": 0, "d": 0, "theta": 0, "name": "j\ud800"}],
        }
    }
    with pytest.raises(dk.DiffkinError) as error:
        dk.load_model(model)
    assert error.value.code in ("wrong_type", "json_syntax")
    with pytest.raises(dk.DiffkinError) as error:
        dk.load_urdf('<robot name="a\udc00"/>')
    assert error.value.code == "xml_syntax"


@pytest.mark.parametrize("call", [dk.load, dk.load_json, dk.load_urdf, dk.load_model])
def test_none_is_a_wrong_type_not_a_type_error(call) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        call(None)
    assert error.value.code == "wrong_type"


# ---------------------------------------------------------------------------------------
# Files


def test_a_fifo_is_refused_without_reading(tmp_path: pathlib.Path) -> None:
    fifo = tmp_path / "robot.json"
    os.mkfifo(fifo)
    program = (
        "import diffkin as dk, sys\n"
        "try:\n    dk.load(sys.argv[1])\nexcept dk.DiffkinError as e:\n    print(e.code, e)\n"
    )
    done = subprocess.run([sys.executable, "-c", program, str(fifo)], capture_output=True, text=True, timeout=120)
    assert done.stdout.startswith("io_error") and "FIFO" in done.stdout, done.stdout + done.stderr


@pytest.mark.parametrize("path, what", [("/dev/zero", "device"), ("/tmp", "directory")])
def test_devices_and_directories_are_refused(path: str, what: str) -> None:
    with pytest.raises(dk.DiffkinError, match=what) as error:
        dk.load(path)
    assert error.value.code == "io_error"


def test_files_over_64_mib_are_refused(tmp_path: pathlib.Path) -> None:
    big = tmp_path / "big.json"
    with open(big, "wb") as f:
        f.truncate(64 * 1024 * 1024 + 1)  # sparse: no disk used
    with pytest.raises(dk.DiffkinError, match="64 MiB") as error:
        dk.load(big)
    assert error.value.code == "io_error"


def test_a_model_file_that_is_not_utf8_is_a_syntax_error(tmp_path: pathlib.Path) -> None:
    path = tmp_path / "latin1.json"
    path.write_bytes(b'{"name": "caf\xe9", "dh": {"convention": "standard", "joints": []}}')
    with pytest.raises(dk.DiffkinError, match="0xe9") as error:
        dk.load(path)
    assert error.value.code == "json_syntax"


def test_a_byte_order_mark_is_skipped_in_files(tmp_path: pathlib.Path) -> None:
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + (pathlib.Path(dk._io._models_dir()) / "ur5.json").read_bytes())
    np.testing.assert_array_equal(dk.load(path).fk(Q), UR5.fk(Q))


# ---------------------------------------------------------------------------------------
# Errors across processes


def _raise_in_worker(code: str) -> None:
    raise dk.DiffkinError(code, f"from a worker: {code}")


def test_an_error_in_a_worker_process_arrives_as_a_diffkin_error() -> None:
    with concurrent.futures.ProcessPoolExecutor(max_workers=1) as pool:
        with pytest.raises(dk.DiffkinError, match="from a worker") as error:
            pool.submit(_raise_in_worker, "not_rigid").result(timeout=120)
    assert error.value.code == "not_rigid"


# ---------------------------------------------------------------------------------------
# The conformance runner's request (§11)

conformance = conformance_runner("python")


@pytest.mark.parametrize(
    "q_text, code",
    [
        ("[[true, 0, 0]]", "wrong_type"),
        ('[["0.1", 0, 0]]', "wrong_type"),
        ("[[null, 0, 0]]", "wrong_type"),
        ("[[[0.1], [0], [0]]]", "q_shape"),
        ("[0.1, 0, 0]", "q_shape"),
        ("[[0.1, 0]]", "q_shape"),
        ('"0.1"', "q_shape"),
    ],
)
def test_the_runner_reads_q_strictly(q_text: str, code: str) -> None:
    model = json.dumps(
        {
            "dh": {
                "convention": "standard",
                "joints": [{"type": "revolute", "a": 1.0, "alpha": 0.0, "d": 0.0, "theta": 0.0}] * 3,
            }
        }
    )
    response, status = conformance.respond('{"model": ' + model + ', "q": ' + q_text + "}")
    assert (status, response["error"]["code"]) == (1, code)


def test_the_runner_refuses_fields_it_does_not_define() -> None:
    response, status = conformance.respond('{"model": {"dh": {}}, "q": [], "Q": []}')
    assert (status, response["error"]["code"]) == (1, "unknown_field")


# ---------------------------------------------------------------------------------------
# Chain joints and joint variables


def test_per_variable_properties_follow_q_not_the_chain() -> None:
    robot = dk.load_model(MIMIC_PRISMATIC)
    assert (robot.dof, robot.chain_size) == (2, 3)
    assert robot.joint_names == ["shoulder", "slide"]
    assert robot.joint_types == ["revolute", "prismatic"]
    assert robot.pitches == [0.0, 0.0]
    np.testing.assert_allclose(robot.fk([0.3, 0.2]), planar_mimic_pose(0.3, 0.2), rtol=0, atol=1e-12)


def test_deg_converts_only_the_angular_entries_of_q(tmp_path: pathlib.Path) -> None:
    path = tmp_path / "mimic.json"
    path.write_text(json.dumps(MIMIC_PRISMATIC))
    done = subprocess.run(
        [str(DIFFKIN), "fk", str(path), "--q", "30,0.5", "--deg", "--format", "json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    np.testing.assert_allclose(
        np.array(json.loads(done.stdout)["T"]), planar_mimic_pose(math.radians(30), 0.5), rtol=0, atol=1e-9
    )


@pytest.mark.parametrize("text", ["1,,2", "1,2,", ",1,2"])
def test_the_command_refuses_empty_joint_values(text: str) -> None:
    done = subprocess.run([str(DIFFKIN), "fk", "planar2r", "--q", text], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert "empty" in done.stderr and "Traceback" not in done.stderr


def test_a_long_chain_reports_its_bad_row_by_index() -> None:
    row = {"type": "revolute", "a": 0.01, "alpha": 0.3, "d": 0.0, "theta": 0.0}
    rows = [dict(row) for _ in range(5000)]
    rows[3777] = {**row, "alpah": 0.3}
    with pytest.raises(dk.DiffkinError, match=r"dh\.joints\[3777\]") as error:
        dk.load_model({"dh": {"convention": "standard", "joints": rows}})
    assert error.value.code == "unknown_field"
    rows[3777] = {**row, "a": "0.01"}
    with pytest.raises(dk.DiffkinError, match=r"dh\.joints\[3777\]\.a") as error:
        dk.load_model({"dh": {"convention": "standard", "joints": rows}})
    assert error.value.code == "wrong_type"
