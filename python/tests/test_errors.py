"""Bad input: the invalid corpus of spec/vectors/invalid and messages that say where."""

from __future__ import annotations

import json

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS, SPEC

CORPUS = [
    case
    for path in sorted((SPEC / "vectors" / "invalid").glob("*.json"))
    for case in json.loads(path.read_text())["cases"]
]


def generated_model(spec: dict) -> dict:
    """The model a corpus case's "generate" entry describes."""
    assert spec["kind"] == "dh_chain"
    row = {"type": "revolute", "a": spec["a"], "alpha": spec["alpha"], "d": 0.0, "theta": 0.0}
    return {"dh": {"convention": "standard", "joints": [row] * spec["joints"]}}


def evaluate(case: dict) -> None:
    """Loads the case's URDF, model (raw text or object) or generated model, and evaluates
    its q (default: q = 0 for a generated model)."""
    source = f"{case['id']}.json"
    if "urdf" in case:
        robot = dk.load_urdf(case["urdf"], case.get("base"), case.get("tip"), source=f"{case['id']}.urdf")
    elif "generate" in case:
        robot = dk.load_model(generated_model(case["generate"]), source)
    else:
        model = case["input"]
        robot = dk.load_json(model, source) if isinstance(model, str) else dk.load_model(model, source)
    qs = case["q"] if "q" in case else json.loads(case["q_text"]) if "q_text" in case else [np.zeros(robot.dof)]
    for q in qs:
        assert np.all(np.isfinite(robot.jacobian(q, "hybrid"))) and np.all(np.isfinite(robot.fk(q)))
    if "same_as" in case:  # an odd spelling of a plain model (spec/CONVENTIONS.md §8.1)
        plain = dk.load_model(case["same_as"], f"{case['id']} same_as")
        for q in (np.zeros(robot.dof), 0.1 * np.arange(1, robot.dof + 1)):
            np.testing.assert_allclose(robot.fk(q), plain.fk(q), rtol=0, atol=1e-12)
            for frame in ("space", "body", "hybrid"):
                np.testing.assert_allclose(robot.jacobian(q, frame), plain.jacobian(q, frame), rtol=0, atol=1e-12)


def test_corpus_is_present() -> None:
    assert len(CORPUS) >= 25


@pytest.mark.parametrize("case", CORPUS, ids=[c["id"] for c in CORPUS])
def test_invalid_case(case: dict) -> None:
    if case["expected_error"] is None:
        evaluate(case)
        return
    with pytest.raises(dk.DiffkinError) as error:
        evaluate(case)
    assert error.value.code == case["expected_error"], str(error.value)
    assert isinstance(error.value, ValueError)


def test_messages_name_the_file_and_field(tmp_path) -> None:
    path = tmp_path / "arm.json"
    path.write_text(
        json.dumps(
            {"poe": {"form": "space", "screws": [[0, 0, 1, 0, 0, 0], [0, 0, 0.5, 0, 0, 0]], "M": np.eye(4).tolist()}}
        )
    )
    with pytest.raises(dk.DiffkinError, match=r"arm\.json: poe\.screws\[1\]: .*0\.5") as error:
        dk.load(path)
    assert error.value.code == "bad_screw_axis"


def test_syntax_errors_give_line_and_column(tmp_path) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{\n  "dh": {\n    "convention": "standard",\n    "joints": [,]\n  }\n}\n')
    with pytest.raises(dk.DiffkinError, match=r"broken\.json: .*line 4, column 16") as error:
        dk.load(path)
    assert error.value.code == "json_syntax"


def test_missing_file() -> None:
    with pytest.raises(dk.DiffkinError, match="no/such/robot.json") as error:
        dk.load("no/such/robot.json")
    assert error.value.code == "io_error"


@pytest.mark.parametrize(
    "q, code",
    [
        ([0.1] * 5, "q_shape"),
        (np.zeros((2, 3, 6)), "q_shape"),
        ([0.1, 0.2, np.nan, 0, 0, 0], "non_finite"),
        ([0.1, 0.2, np.inf, 0, 0, 0], "non_finite"),
        (["a"] * 6, "wrong_type"),
        (np.zeros((4, 5)), "q_shape"),
    ],
)
def test_bad_q(q, code: str) -> None:
    robot = dk.load(MODELS / "puma560.json")
    for call in (robot.fk, robot.frames, lambda q: robot.jacobian(q, "body")):
        with pytest.raises(dk.DiffkinError) as error:
            call(q)
        assert error.value.code == code


def test_nan_in_a_batch_names_the_joint() -> None:
    robot = dk.load(MODELS / "puma560.json")
    q = np.zeros((3, 6))
    q[2, 4] = np.nan
    with pytest.raises(dk.DiffkinError, match=r"q\[2\]\[4\]"):
        robot.jacobian(q)


@pytest.mark.parametrize("kwargs, code", [({"frame": "world"}, "unknown_frame"), ({"order": "xyz"}, "unknown_order")])
def test_bad_frame_and_order(kwargs: dict, code: str) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        dk.load(MODELS / "planar2r.json").jacobian([0, 0], **kwargs)
    assert error.value.code == code


@pytest.mark.parametrize(
    "call, code",
    [
        (lambda: dk.Robot.from_dh([[1, 0, 0, 0]], convention="craig"), "unknown_convention"),
        (lambda: dk.Robot.from_dh([[1, 0, 0, np.nan]]), "non_finite"),
        (lambda: dk.Robot.from_dh([[1, 0, 0, 0]], tool=np.eye(3)), "wrong_shape"),
        (lambda: dk.Robot.from_poe([[0, 0, 1, 0, 0, 0]], np.eye(4), form="spatial"), "unknown_form"),
        (lambda: dk.Robot.from_poe([[0, 0, 1, 0, 0, 0]], 2 * np.eye(4)), "not_rigid"),
        (lambda: dk.Robot.from_poe(np.zeros((0, 6)), np.eye(4)), "empty_chain"),
        (lambda: dk.so3.log(np.ones((3, 3))), "not_rigid"),
        (lambda: dk.se3.exp([1, 2, 3]), "wrong_shape"),
        (lambda: dk.se3.adjoint(np.full((4, 4), np.nan)), "non_finite"),
        (lambda: dk.so3.hat("abc"), "wrong_type"),
    ],
)
def test_constructor_and_group_errors(call, code: str) -> None:
    with pytest.raises(dk.DiffkinError) as error:
        call()
    assert error.value.code == code
