"""Validation of array arguments at the edges of the Python API."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._errors import DiffkinError


def float_array(value: Any, name: str, expected: str = "an array of numbers",
                code: str = "wrong_type") -> NDArray[np.float64]:
    """``value`` as a C-contiguous float64 array of any shape, or DiffkinError(code) naming ``name``."""
    try:
        return np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise DiffkinError(code, f"{name}: expected {expected}, got {type(value).__name__}") from None


def as_array(value: Any, shape: tuple[int, ...], name: str) -> NDArray[np.float64]:
    """``value`` as a C-contiguous float64 array of ``shape``, or DiffkinError naming ``name``."""
    array = float_array(value, name)
    if array.shape != shape:
        raise DiffkinError("wrong_shape", f"{name}: expected shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise DiffkinError("non_finite", f"{name}: contains NaN or infinity")
    return array
