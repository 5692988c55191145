"""Validation of array arguments at the edges of the Python API."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from ._errors import DiffkinError


def _holds_non_number(value: Any, depth: int = 3) -> bool:
    """Whether a list or tuple (of lists) holds a bool, a string or bytes, which numpy would
    quietly turn into a number."""
    if isinstance(value, (bool, np.bool_, str, bytes)):
        return True
    if depth == 0 or not isinstance(value, (list, tuple)):
        return False
    return any(_holds_non_number(item, depth - 1) for item in value)


def float_array(
    value: Any, name: str, expected: str = "an array of numbers", code: str = "wrong_type"
) -> NDArray[np.float64]:
    """``value`` as a C-contiguous native float64 array of any shape, or DiffkinError naming
    ``name``: ``code`` for what is not an array, wrong_type for booleans, strings, complex
    numbers, objects or masked entries (which are refused, not converted)."""
    if isinstance(value, np.ma.MaskedArray) and np.ma.is_masked(value):
        raise DiffkinError("wrong_type", f"{name}: expected {expected}, got a masked array with masked entries")
    if _holds_non_number(value):
        raise DiffkinError(
            "wrong_type", f"{name}: expected {expected}, got a {type(value).__name__} holding a bool or a string"
        )
    try:
        natural = np.asarray(value.data if isinstance(value, np.ma.MaskedArray) else value)
    except (TypeError, ValueError):
        raise DiffkinError(code, f"{name}: expected {expected}, got {type(value).__name__}") from None
    if natural.dtype.kind not in "iuf":
        raise DiffkinError(
            "wrong_type",
            f"{name}: expected {expected} (real numbers), got {type(value).__name__} of dtype {natural.dtype}",
        )
    return np.ascontiguousarray(natural, dtype=np.float64)


def as_array(value: Any, shape: tuple[int, ...], name: str) -> NDArray[np.float64]:
    """``value`` as a C-contiguous float64 array of ``shape``, or DiffkinError naming ``name``."""
    array = float_array(value, name)
    if array.shape != shape:
        raise DiffkinError("wrong_shape", f"{name}: expected shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise DiffkinError("non_finite", f"{name}: contains NaN or infinity")
    return array


def core_array(result: object) -> NDArray[np.float64]:
    """A float64 array that the compiled core returned from a binding declared to return
    ``nb::object`` (one case's array or a batch's, by the shape of q), which its stub, made by
    nanobind's stubgen, can only call ``object``."""
    return cast("NDArray[np.float64]", result)
