"""Validation of array arguments at the edges of the Python API."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._errors import DiffkinError


def as_array(value: Any, shape: tuple[int, ...], name: str) -> NDArray[np.float64]:
    """``value`` as a C-contiguous float64 array of ``shape``, or DiffkinError naming ``name``."""
    try:
        array = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise DiffkinError("wrong_type", f"{name}: expected an array of numbers, got {type(value).__name__}") from None
    if array.shape != shape:
        raise DiffkinError("wrong_shape", f"{name}: expected shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise DiffkinError("non_finite", f"{name}: contains NaN or infinity")
    return array
