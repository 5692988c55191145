"""Shared fixtures and helpers for the diffkin tests."""

from __future__ import annotations

import importlib.util
import pathlib
import re
import types

import diffkin as dk
import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SPEC = REPO / "spec"
MODELS = REPO / "models"


def markdown_tables(text: str) -> list[list[list[str]]]:
    """The markdown tables of text, each a list of rows of cells (escaped bars read as bars),
    the separator rows left out."""
    found: list[list[list[str]]] = []
    current: list[list[str]] = []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            cells = [cell.strip().replace("\\|", "|") for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            if not all(re.fullmatch(r":?-+:?", cell) for cell in cells):
                current.append(cells)
        elif current:
            found.append(current)
            current = []
    return found


def conformance_runner(lang: str) -> types.ModuleType:
    """The conformance runner spec/conformance/runners/LANG.py as a module, for its functions."""
    spec = importlib.util.spec_from_file_location(
        f"conformance_{lang}", SPEC / "conformance" / "runners" / f"{lang}.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def finite_difference_of(pose_of, q: np.ndarray, frame: str, h: float = 1e-6) -> np.ndarray:
    """Central differences on SE(3) of a pose T(q), column by column, in the Jacobian's own frame.

    space: log(T(q+h e_i) T(q-h e_i)^-1) / 2h; body: log(T(q-h e_i)^-1 T(q+h e_i)) / 2h;
    hybrid: the space angular part and (p(q+h e_i) - p(q-h e_i)) / 2h.
    """
    columns = []
    for i in range(len(q)):
        step = np.zeros(len(q))
        step[i] = h
        T_plus, T_minus = pose_of(q + step), pose_of(q - step)
        V_space = dk.se3.log(T_plus @ dk.se3.inverse(T_minus)) / (2 * h)
        V_body = dk.se3.log(dk.se3.inverse(T_minus) @ T_plus) / (2 * h)
        p_dot = (T_plus[:3, 3] - T_minus[:3, 3]) / (2 * h)
        columns.append({"space": V_space, "body": V_body, "hybrid": np.concatenate([V_space[:3], p_dot])}[frame])
    return np.array(columns).T


def finite_difference(robot: dk.Robot, q: np.ndarray, frame: str, h: float = 1e-6) -> np.ndarray:
    """finite_difference_of the end-effector pose robot.fk(q)."""
    return finite_difference_of(robot.fk, q, frame, h)


@pytest.fixture(params=dk.simd_levels())
def each_simd_level(request: pytest.FixtureRequest):
    """Runs a test once at every SIMD level this processor has (spec/CONVENTIONS.md §14)."""
    before = dk.simd()
    dk.set_simd(request.param)
    yield request.param
    dk.set_simd(before)


def rot(axis: str, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    R = {
        "x": [[1, 0, 0], [0, c, -s], [0, s, c]],
        "y": [[c, 0, s], [0, 1, 0], [-s, 0, c]],
        "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]],
    }[axis]
    return np.array(R)


def transform(xyz=(0, 0, 0), rpy=(0, 0, 0)) -> np.ndarray:
    """A URDF <origin xyz rpy>: Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll), spec/CONVENTIONS.md §6.4."""
    T = np.eye(4)
    T[:3, :3] = rot("z", rpy[2]) @ rot("y", rpy[1]) @ rot("x", rpy[0])
    T[:3, 3] = xyz
    return T
