"""Rotations: hat, vee, exp and log of SO(3). Conventions: spec/CONVENTIONS.md §2."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._arrays import as_array


def hat(w: ArrayLike) -> NDArray[np.float64]:
    """[w]: the (3, 3) skew matrix with hat(w) @ x = cross(w, x)."""
    return _core.so3_hat(as_array(w, (3,), "w"))


def vee(W: ArrayLike) -> NDArray[np.float64]:
    """vee([w]) = w, (3,), read from the lower triangle of W."""
    return _core.so3_vee(as_array(W, (3, 3), "W"))[:, 0]


def exp(w: ArrayLike) -> NDArray[np.float64]:
    """e^[w]: the (3, 3) rotation by |w| radians about w / |w|."""
    return _core.so3_exp(as_array(w, (3,), "w"))


def log(R: ArrayLike) -> NDArray[np.float64]:
    """log R: the rotation vector w, (3,), with |w| in [0, pi]; exact near 0 and pi.

    Raises:
        DiffkinError: not_rigid unless R is a rotation within 1e-9.
    """
    return _core.so3_log(as_array(R, (3, 3), "R"))[:, 0]
