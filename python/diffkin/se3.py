"""Rigid motions and twists. Twists are ordered (omega, v): spec/CONVENTIONS.md §2."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._arrays import as_array


def hat(V: ArrayLike) -> NDArray[np.float64]:
    """[V] for V = (omega, v): the (4, 4) matrix [[ [omega], v ], [0, 0]]."""
    return _core.se3_hat(as_array(V, (6,), "V"))


def vee(X: ArrayLike) -> NDArray[np.float64]:
    """vee([V]) = V, (6,), in order (omega, v)."""
    return _core.se3_vee(as_array(X, (4, 4), "X"))[:, 0]


def exp(V: ArrayLike) -> NDArray[np.float64]:
    """e^[V], (4, 4), for any twist V = (omega, v); |omega| need not be 1."""
    return _core.se3_exp(as_array(V, (6,), "V"))


def log(T: ArrayLike) -> NDArray[np.float64]:
    """log T: the twist V, (6,), with |omega| in [0, pi] and exp(V) = T.

    Raises:
        DiffkinError: not_rigid unless T is a rigid transform within 1e-9.
    """
    return _core.se3_log(as_array(T, (4, 4), "T"))[:, 0]


def adjoint(T: ArrayLike) -> NDArray[np.float64]:
    """Ad_T = [[R, 0], [[p] R, R]], (6, 6), so that V_a = Ad_{T_a_b} V_b."""
    return _core.se3_adjoint(as_array(T, (4, 4), "T"))


def inverse(T: ArrayLike) -> NDArray[np.float64]:
    """T^-1 = [[R^T, -R^T p], [0, 1]], (4, 4)."""
    return _core.se3_inverse(as_array(T, (4, 4), "T"))
