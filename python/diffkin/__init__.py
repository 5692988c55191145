"""diffkin: differential kinematics of serial manipulators.

Forward kinematics and the space, body and hybrid geometric Jacobians of robots described
by DH parameters (standard or modified) or product-of-exponentials screws, on a compiled
C++ core. Conventions (twist order, frames, DH): spec/CONVENTIONS.md.

    >>> import diffkin as dk
    >>> robot = dk.load("puma560")                        # a built-in model, by name
    >>> J_hybrid = robot.jacobian(q, frame="hybrid")      # (6, n), rows (omega, v)

``import diffkin`` needs numpy and jsonschema alone; ``dk.plots`` (matplotlib) comes with
the extra ``diffkin[plot]`` and the ``diffkin`` command (Click, rich) with ``diffkin[cli]``;
sweeps on Dask into Zarr or Parquet (``dk.sweep``) with ``diffkin[sweep]``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from . import _core
from ._errors import DiffkinError

_core._register_error_type(DiffkinError)

from . import analysis, ik, se3, so3, sweeps  # noqa: E402
from ._core import Robot  # noqa: E402
from ._io import load, load_json, load_model, load_urdf, models, save, to_model, to_urdf, validate_model  # noqa: E402
from ._runtime import set_simd, set_threads, simd, simd_levels, threads  # noqa: E402
from ._types import Frame, Order  # noqa: E402
from .analysis import (  # noqa: E402
    CheckReport,
    Ellipsoid,
    EquivalenceReport,
    SingularityReport,  # noqa: E402
    analytic_jacobian,
    check,
    ellipsoid,
    equivalent,
    hessian,
    jacobian_dot,
    manipulability,
    manipulability_gradient,
    singularities,
)
from .sweeps import open_sweep, sweep  # noqa: E402

ANGULAR = 0
"""Row offset of the angular half (omega) of a twist in order "wv"."""
LINEAR = 3
"""Row offset of the linear half (v) of a twist in order "wv"."""

__version__ = "0.1.0"
__all__ = [
    "ANGULAR",
    "LINEAR",
    "DiffkinError",
    "Frame",
    "Order",
    "Robot",
    "load",
    "load_json",
    "load_model",
    "load_urdf",
    "models",
    "save",
    "se3",
    "set_simd",
    "set_threads",
    "simd",
    "simd_levels",
    "so3",
    "threads",
    "to_model",
    "to_urdf",
    "validate_model",
]
__all__ += [
    "CheckReport",
    "Ellipsoid",
    "EquivalenceReport",
    "SingularityReport",
    "analysis",
    "analytic_jacobian",
    "check",
    "ellipsoid",
    "equivalent",
    "hessian",
    "jacobian_dot",
    "manipulability",
    "manipulability_gradient",
    "singularities",
]
__all__ += ["ik", "view"]
__all__ += ["open_sweep", "sweep", "sweeps"]

if TYPE_CHECKING:
    from . import plots  # noqa: F401 (the name for type checkers; __getattr__ loads it)
else:

    def __getattr__(name: str) -> object:
        """``dk.plots``, ``dk.view`` and ``dk.viewer``, imported on first use: the pictures need
        matplotlib (``diffkin[plot]``), and the viewer's server stays out of ``import diffkin``.
        (Hidden from type checkers, which see the import above instead, so that they still
        refuse a misspelt name.)"""
        if name == "plots":
            return importlib.import_module(".plots", __name__)
        if name in ("view", "viewer"):
            viewer = importlib.import_module(".viewer", __name__)  # not "from . import": that asks this hook again
            return viewer.view if name == "view" else viewer
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
