"""Which SIMD level and how many threads the compiled core uses (spec/CONVENTIONS.md §14)."""

from __future__ import annotations

from . import _core
from ._errors import DiffkinError


def simd() -> str:
    """The SIMD level that batches and single evaluations use: ``"scalar"``, ``"sse2"``,
    ``"avx2"`` or ``"avx512"``. The best that this processor runs unless the environment
    variable ``DIFFKIN_SIMD`` or :func:`set_simd` names a lower one.

    Raises DiffkinError (``unknown_simd_level``, ``unsupported_simd_level``) while
    ``DIFFKIN_SIMD`` names a level it cannot use.
    """
    return _core._simd()


def simd_levels() -> list[str]:
    """The SIMD levels that this build carries and this processor runs, lowest first; the last
    is the default."""
    return _core._simd_levels()


def set_simd(level: str) -> None:
    """Makes every later evaluation, on any thread, use ``level`` (one of :func:`simd_levels`).

    Raises DiffkinError: ``unknown_simd_level`` for a name other than scalar, sse2, avx2 and
    avx512; ``unsupported_simd_level`` for a level that this build does not carry or this
    processor does not run.
    """
    if not isinstance(level, str):
        raise DiffkinError("unknown_simd_level", f"set_simd: expected a level name, got {type(level).__name__}")
    _core._set_simd(level)


def threads() -> int:
    """The number of threads that batches spread over: ``DIFFKIN_THREADS`` where set, else one
    per usable core, or what :func:`set_threads` set."""
    return _core._threads()


def set_threads(n: int) -> None:
    """Makes batches spread over ``n`` threads, the calling thread among them.

    Raises DiffkinError (``out_of_range``) unless 1 <= n <= 1024.
    """
    if isinstance(n, bool) or not isinstance(n, int):
        raise DiffkinError("out_of_range", f"set_threads: expected a whole number of threads, got {n!r}")
    if not 1 <= n <= 1024:
        raise DiffkinError("out_of_range", f"threads: expected 1 to 1024, got {n}")
    _core._set_threads(n)
