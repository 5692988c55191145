"""Type aliases of the names that the API takes (spec/CONVENTIONS.md §7): with them a type
checker refuses a misspelt name, such as ``frame="hybird"``, before the code runs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, Union

Frame = Literal["space", "body", "hybrid"]
"""A Jacobian's frame (spec/CONVENTIONS.md §4)."""
Order = Literal["wv", "vw"]
"""A twist's order: rows (omega, v) or (v, omega) (spec/CONVENTIONS.md §2)."""
Measure = Literal["yoshikawa", "condition", "inverse_condition", "min_singular_value", "isotropy"]
"""A manipulability measure (:func:`diffkin.manipulability`)."""
Representation = Literal["rpy", "zyx", "exp", "quat"]
"""An orientation representation of an analytic Jacobian (:func:`diffkin.analytic_jacobian`)."""
EllipsoidKind = Literal["velocity", "force"]
"""A manipulability ellipsoid's kind (:func:`diffkin.ellipsoid`)."""
PartName = Literal["translational", "rotational", "full"]
"""A named part of a Jacobian's rows (:data:`diffkin.analysis.PARTS`)."""
Part = Union[PartName, Sequence[int]]
"""The rows of a Jacobian that a measure takes: a named part, or row indices in order wv."""
