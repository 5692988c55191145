"""diffkin: differential kinematics of serial manipulators.

Forward kinematics and the space, body and hybrid geometric Jacobians of robots described
by DH parameters (standard or modified) or product-of-exponentials screws, on a compiled
C++ core. Conventions (twist order, frames, DH): spec/CONVENTIONS.md.

    >>> import diffkin as dk
    >>> robot = dk.load("models/puma560.json")
    >>> J_hybrid = robot.jacobian(q, frame="hybrid")      # (6, n), rows (omega, v)
"""

from ._errors import DiffkinError
from . import _core

_core._register_error_type(DiffkinError)

from ._core import Robot  # noqa: E402
from ._io import load, load_json, load_model, load_urdf, models, save, to_model, to_urdf, validate_model  # noqa: E402
from ._runtime import set_simd, set_threads, simd, simd_levels, threads  # noqa: E402
from . import se3, so3  # noqa: E402
from . import analysis  # noqa: E402
from .analysis import (CheckReport, Ellipsoid, EquivalenceReport, SingularityReport,  # noqa: E402
                       analytic_jacobian, check, ellipsoid, equivalent, hessian, jacobian_dot,
                       manipulability, manipulability_gradient, singularities)

ANGULAR = 0
"""Row offset of the angular half (omega) of a twist in order "wv"."""
LINEAR = 3
"""Row offset of the linear half (v) of a twist in order "wv"."""

__version__ = "0.1.0"
__all__ = ["ANGULAR", "LINEAR", "DiffkinError", "Robot", "load", "load_json", "load_model", "load_urdf", "models", "save", "se3", "set_simd",
           "set_threads", "simd", "simd_levels", "so3", "threads", "to_model", "to_urdf", "validate_model"]
__all__ += ["CheckReport", "Ellipsoid", "EquivalenceReport", "SingularityReport", "analysis", "analytic_jacobian",
            "check", "ellipsoid", "equivalent", "hessian", "jacobian_dot", "manipulability", "manipulability_gradient",
            "singularities"]
