"""Exact numbers from a model's numbers (docs/symbolic.md, "Exact numbers").

A number in a model file is the decimal the author wrote, so it becomes that decimal as
an exact rational (0.425 -> 17/40). Angles within 1e-15 of a multiple of pi/2 become that
multiple exactly, as kernel::turn (cpp/include/diffkin/kernel/chain.hpp) takes them; angles in
degrees become d pi / 180. Numbers the user names as parameters become symbols.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

import symengine as se
import sympy as sp

from .._errors import DiffkinError

SNAP = 1e-15
"""Angles whose cosine or sine is within this of 0 are exact multiples of pi/2, and
rotation entries within it of 0 or +-1 are exactly that (kernel::turn)."""

ZERO = 1e-12
"""A pitch or an angular screw part this small is zero (so3::kZeroTolerance)."""

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9]*$")


def rational(value: Any) -> se.Basic:
    """The decimal a number was written as, exactly: ints as integers, floats through
    their shortest representation (repr), strings as the decimal they spell."""
    if isinstance(value, bool):
        raise TypeError("a boolean is not a number")
    if isinstance(value, int):
        return se.Integer(value)
    fraction = Fraction(value if isinstance(value, str) else repr(float(value)))
    return se.Integer(fraction.numerator) / se.Integer(fraction.denominator)


def snapped(value: float) -> se.Basic | None:
    """k pi / 2 when value is within SNAP of it (by its cosine or sine), else None."""
    if abs(math.cos(value)) <= SNAP or abs(math.sin(value)) <= SNAP:
        return se.Integer(round(value / (math.pi / 2))) * se.pi / 2
    return None


class Numbers:
    """Reads a model's numbers exactly, replacing the ones named in ``keep`` by symbols.

    ``keep`` maps a parameter's name to the path of a number in the model, written as the
    error messages write field paths (``dh.joints[0].a``, ``poe.M[0][3]``, ``base[2][3]``,
    ``urdf.joints[elbow_joint].origin.xyz[2]``). A kept symbol stands for the number as
    the file writes it (degrees where the file's angles are in degrees).
    """

    def __init__(self, keep: Mapping[str, str] | None, source: str) -> None:
        self.source = source
        self.symbols: dict[str, se.Symbol] = {}
        self._by_path: dict[str, str] = {}
        for name, path in (keep or {}).items():
            if not isinstance(name, str) or not _IDENTIFIER.match(name) or name[0] == "q" and name[1:].isdigit():
                raise DiffkinError(
                    "wrong_type",
                    f"keep: {name!r}: a parameter's name must be a letter followed by "
                    f"letters or digits, and not q1, q2, ... (the joint variables)",
                )
            if path in self._by_path:
                raise DiffkinError("duplicate_name", f"keep: {path} is kept twice, as {self._by_path[path]} and {name}")
            self._by_path[str(path)] = name
        self._used: set[str] = set()

    def check_all_used(self) -> None:
        """Raises unknown_field for a kept path that names no number of the model."""
        for path, name in self._by_path.items():
            if path not in self._used:
                raise DiffkinError(
                    "unknown_field", f"{self.source}: keep {name}={path}: the model has no number at {path}"
                )

    def _kept(self, path: str) -> se.Symbol | None:
        name = self._by_path.get(path)
        if name is None:
            return None
        self._used.add(path)
        return self.symbols.setdefault(name, se.Symbol(name))

    def number(self, value: Any, path: str) -> se.Basic:
        """A length, a ratio or an offset: exact, or its parameter."""
        return self._kept(path) or rational(value)

    def angle(self, value: Any, path: str, degrees: bool) -> se.Basic:
        """An angle in radians: value pi / 180 for degrees, else the multiple of pi/2 it is
        within SNAP of, else value exactly; or its parameter (in the file's unit)."""
        kept = self._kept(path)
        if degrees:
            return (kept if kept is not None else rational(value)) * se.pi / 180
        if kept is not None:
            return kept
        exact = snapped(float(value))
        return exact if exact is not None else rational(value)

    def entry(self, value: Any, path: str) -> se.Basic:
        """A rotation entry: 0 or +-1 when within SNAP of it, else exact; or its parameter."""
        kept = self._kept(path)
        if kept is not None:
            return kept
        for target in (0, 1, -1):
            if abs(float(value) - target) <= SNAP:
                return se.Integer(target)
        return rational(value)

    def transform(self, rows: Sequence[Sequence[Any]], path: str) -> se.DenseMatrix:
        """A 4x4 rigid transform: rotation entries through entry(), the translation exact."""
        out = se.eye(4)
        for i in range(3):
            for j in range(4):
                where = f"{path}[{i}][{j}]"
                out[i, j] = self.entry(rows[i][j], where) if j < 3 else self.number(rows[i][j], where)
        return out


def unit(vector: Sequence[se.Basic]) -> list[se.Basic]:
    """The vector scaled to unit length exactly. A vector of unit length is kept; one whose
    entries are decimals of square roots (0.7071067811865476) is read as those roots when
    that makes it unit; any other is divided by its exact norm."""
    vector = list(vector)
    if any(e.free_symbols for e in vector):
        return vector
    norm2 = sum((e * e for e in vector), se.Integer(0))
    if norm2 == 1:
        return vector
    recognised = [se.sympify(sp.nsimplify(float(e), [sp.sqrt(2), sp.sqrt(3)], tolerance=SNAP)) for e in vector]
    if sum((e * e for e in recognised), se.Integer(0)).expand() == 1:
        return recognised
    norm = se.sqrt(norm2)
    return [e / norm for e in vector]
