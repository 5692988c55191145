"""The types that diffkin declares (the stub of diffkin._core made by nanobind's stubgen,
py.typed, the package's annotations) pass ``mypy --strict`` for the examples and
typed_usage.py, and catch what they must: a misspelt frame or order is a type error."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import diffkin as dk
from conftest import REPO

TESTS = pathlib.Path(__file__).resolve().parent
CACHE = REPO / "build" / "mypy-cache"


def mypy(cwd: pathlib.Path, *paths: pathlib.Path) -> subprocess.CompletedProcess[str]:
    """``mypy --strict`` on ``paths``, run in ``cwd`` outside the checkout, so that it reads
    the installed package and its stubs as a user's project does."""
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(CACHE), "--no-error-summary", *map(str, paths)],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
    )


def test_the_stub_and_the_marker_are_installed() -> None:
    package = pathlib.Path(dk.__file__).parent
    assert (package / "py.typed").is_file()
    stub = (package / "_core.pyi").read_text()
    assert "class Robot" in stub
    assert "frame: Literal['space', 'body', 'hybrid'] = 'space'" in stub, "jacobian's frame is not a Literal"


def test_the_examples_and_the_typed_usage_pass_mypy_strict(tmp_path: pathlib.Path) -> None:
    run = mypy(tmp_path, *sorted((REPO / "examples").glob("*.py")), TESTS / "typed_usage.py")
    assert run.returncode == 0, run.stdout + run.stderr


def test_a_misspelt_frame_or_order_fails_the_type_check(tmp_path: pathlib.Path) -> None:
    wrong = tmp_path / "wrong.py"
    wrong.write_text(
        'import numpy as np\nimport diffkin as dk\n\nrobot = dk.load("ur5")\n'
        'J = robot.jacobian(np.zeros(6), frame="hybird")\n'
        'J = robot.jacobian(np.zeros(6), "space", order="wb")\n'
        'report = dk.check(robot, frame="sapce")\n'
    )
    run = mypy(tmp_path, wrong)
    assert run.returncode == 1
    errors = [line for line in run.stdout.splitlines() if ": error: " in line]
    assert [line.split(":")[1] for line in errors] == ["5", "6", "7"], run.stdout
    assert all("[arg-type]" in line for line in errors) and "Literal['hybird']" in errors[0], run.stdout


def test_the_typed_usage_runs(tmp_path: pathlib.Path) -> None:
    run = subprocess.run(
        [sys.executable, str(TESTS / "typed_usage.py")], capture_output=True, text=True, timeout=120, cwd=tmp_path
    )
    assert run.returncode == 0, run.stderr
