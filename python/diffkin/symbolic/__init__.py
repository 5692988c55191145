"""Exact symbolic kinematics and generated code: the optional extra ``diffkin[symbolic]``.

    import diffkin.symbolic as ds
    arm = ds.load("planar2r", keep={"l1": "dh.joints[0].a", "l2": "dh.joints[1].a"})
    arm.jacobian("hybrid", simplify=True)           # sympy Matrix (6, 2), rows (omega, v)
    print(arm.latex("hybrid", simplify=True))

(examples/symbolic_planar2r.py runs this.)
The pose T(q) and the space, body and hybrid Jacobians (spec/CONVENTIONS.md §4) of any
robot diffkin loads, exact where the model is exact (docs/symbolic.md), derived on SymPy
and SymEngine; code generation for C, C++, Java, MATLAB/Octave and the Wolfram Language
is in :mod:`diffkin.symbolic.codegen`.
"""

from __future__ import annotations

import functools
import os
import pathlib
from collections.abc import Mapping
from typing import Any

import symengine as se
import sympy as sp

import diffkin as dk

from .._errors import DiffkinError
from .._io import _models_dir, parse_strict
from ._chain import Chain, Derivation, derive, read_chain

FRAMES = ("space", "body", "hybrid")
ORDERS = ("wv", "vw")


class SymbolicRobot:
    """A robot's kinematics as exact expressions in its joint variables q1 .. qn.

    Made by :func:`load`. ``q`` are the joint variables (SymPy symbols, radians or metres),
    ``parameters`` the model's numbers kept as symbols, by name. Results are SymPy
    matrices; :func:`diffkin.symbolic.codegen.generate` turns them into code.
    """

    def __init__(self, chain: Chain, robot: dk.Robot) -> None:
        self._chain = chain
        self._derivation: Derivation = derive(chain)
        self.name: str = chain.name or robot.name
        """The robot's name."""
        self.q: tuple[sp.Symbol, ...] = tuple(sp.Symbol(str(s)) for s in self._derivation.q)
        """The joint variables q1 .. qn (spec/CONVENTIONS.md §6.5): the independent chain
        joints and the off-chain leaders, in chain order, an off-chain leader at its first
        follower's place."""
        self.parameters: dict[str, sp.Symbol] = {name: sp.Symbol(name) for name in chain.parameters}
        """The kept parameters by name, in the order they were given."""
        self.variable_names: list[str] = [v.name for v in chain.variables]
        """The name of each joint variable k, the entries of q."""
        self.variable_types: list[str] = [v.type for v in chain.variables]
        """Each joint variable's type: "revolute", "prismatic" or "screw" (an off-chain
        leader's own type, revolute or prismatic)."""
        self.joint_names: list[str] = self.variable_names
        """The names of the entries of q: variable_names, by another name."""
        self.joint_types: list[str] = self.variable_types
        """The types of the entries of q: variable_types, by another name."""
        if len(self.q) != robot.dof or self.variable_names != robot.variable_names:
            raise AssertionError(
                f"{self.name}: the symbolic chain has joint variables {self.variable_names}, "
                f"diffkin's loader {robot.variable_names}"
            )

    @property
    def dof(self) -> int:
        """The number of joint variables n."""
        return len(self.q)

    def expressions(self, frame: str | None, order: str = "wv") -> se.DenseMatrix:
        """T (frame None) or a Jacobian as a SymEngine matrix, the form code generation reads."""
        if frame is None:
            return self._derivation.T
        _check(frame, order)
        return _ordered(self._jacobian_wv(frame), order)

    @functools.cache  # noqa: B019 (a derivation lives as long as its robot's cache entry)
    def _jacobian_wv(self, frame: str) -> se.DenseMatrix:
        return self._derivation.jacobian(frame)

    def fk(self, simplify: bool = False) -> sp.Matrix:
        """T_w_e(q) = base T_chain(q) tool, (4, 4) (spec/CONVENTIONS.md §6); with
        ``simplify``, each entry through ``diffkin.symbolic.simplify``."""
        return _to_sympy(self._derivation.T, simplify)

    def jacobian(self, frame: str = "space", order: str = "wv", simplify: bool = False) -> sp.Matrix:
        """The (6, n) Jacobian in frame "space", "body" or "hybrid" (spec/CONVENTIONS.md §4),
        rows (omega, v) in order "wv", (v, omega) in "vw".

        Raises:
            DiffkinError: unknown_frame, unknown_order.
        """
        return _to_sympy(self.expressions(frame, order), simplify)

    def latex(self, frame: str | None = None, order: str = "wv", simplify: bool = False) -> str:
        """The LaTeX equation ``T(q) = ...`` (frame None) or ``J_{frame}(q) = ...``, a bmatrix."""
        matrix = self.fk(simplify) if frame is None else self.jacobian(frame, order, simplify)
        name = "T" if frame is None else f"J_{{\\mathrm{{{frame}}}}}"
        return f"{name}(q) = " + sp.latex(matrix, mat_str="bmatrix", mat_delim="")

    def __repr__(self) -> str:
        kept = f", parameters={list(self.parameters)}" if self.parameters else ""
        return f"SymbolicRobot(name={self.name!r}, dof={self.dof}{kept})"


def simplify(expression: sp.Expr) -> sp.Expr:
    """A simpler equal form of one expression: SymPy's trigsimp, which gathers products of
    sines and cosines of joint variables into sines and cosines of their sums."""
    return sp.trigsimp(expression)


def _to_sympy(matrix: se.DenseMatrix, simplified: bool) -> sp.Matrix:
    out = sp.Matrix(matrix.rows, matrix.cols, [sp.sympify(e) for e in matrix])
    return out.applyfunc(simplify) if simplified else out


def _ordered(J: se.DenseMatrix, order: str) -> se.DenseMatrix:
    """J (order wv) in ``order``: "vw" swaps the two 3-row halves (spec/CONVENTIONS.md §2)."""
    if order == "wv":
        return J
    rows = [J[3:, :], J[:3, :]]
    return se.DenseMatrix(6, J.cols, [rows[k][i, j] for k in range(2) for i in range(3) for j in range(J.cols)])


def _check(frame: str, order: str) -> None:
    if frame not in FRAMES:
        raise DiffkinError("unknown_frame", f"frame: expected space, body or hybrid, got {frame!r}")
    if order not in ORDERS:
        raise DiffkinError("unknown_order", f"order: expected wv or vw, got {order!r}")


def load(
    robot: str | os.PathLike[str] | Mapping[str, Any] | dk.Robot,
    base: str | None = None,
    tip: str | None = None,
    keep: Mapping[str, str] | None = None,
    base_dir: str | os.PathLike[str] = "",
) -> SymbolicRobot:
    """The symbolic kinematics of a robot: a model file, a URDF (between links ``base`` and
    ``tip``), a built-in model's name, a model object (a dict; relative URDF paths against
    ``base_dir``), or a :class:`diffkin.Robot`.

    The numbers come from the description itself, the decimals its author wrote, so they
    stay exact (docs/symbolic.md); a Robot made in code gives its PoE export's numbers.
    ``keep`` maps parameter names to the paths of numbers kept as symbols, e.g.
    ``{"l1": "dh.joints[0].a"}`` or ``{"d1": "urdf.joints[shoulder_pan_joint].origin.xyz[2]"}``.

    Raises:
        DiffkinError: every code of diffkin's loaders (the description is loaded by them
            first); unknown_field for a kept path that names no number of the model.
    """
    model, source, folder = _model_of(robot, base, tip, base_dir)
    arm = dk.load_model(model, source, folder)
    return SymbolicRobot(read_chain(model, source, folder, keep), arm)


def _model_of(robot: Any, base: str | None, tip: str | None, base_dir: Any) -> tuple[dict[str, Any], str, str]:
    """The model object of a robot argument, the name of its source and its folder."""
    if isinstance(robot, dk.Robot):
        return dk.to_model(robot), robot.name or "<Robot>", ""
    if isinstance(robot, Mapping):
        return dict(robot), "<model>", os.fspath(base_dir)
    path = pathlib.Path(robot)
    if not path.exists() and path.suffix == "" and path.parent == pathlib.Path("."):
        if str(robot) not in dk.models():
            raise DiffkinError(
                "io_error", f"{robot}: no such file or built-in model; built-in models: " + ", ".join(dk.models())
            )
        path = _models_dir() / f"{robot}.json"
    if path.suffix in (".urdf", ".xml"):
        urdf = {"path": path.name, **({"base": base} if base else {}), **({"tip": tip} if tip else {})}
        return {"urdf": urdf}, str(path), str(path.parent)
    if base is not None or tip is not None:
        raise DiffkinError("wrong_type", f"{path}: base and tip links apply to URDF files only")
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise DiffkinError("io_error", f"{path}: cannot read the file: {e.strerror or e}") from None
    model = parse_strict(text, str(path))
    if not isinstance(model, dict):
        dk.validate_model(model, str(path))
    return model, str(path), str(path.parent)


__all__ = ["FRAMES", "ORDERS", "SymbolicRobot", "load", "simplify"]
