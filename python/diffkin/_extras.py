"""The optional parts of diffkin and the extras of python/pyproject.toml that install them:
``import diffkin`` needs numpy and jsonschema alone."""

from __future__ import annotations

EXTRAS = {
    "plot": ("matplotlib",),
    "cli": ("click", "rich"),
    "sweep": ("dask", "distributed", "zarr", "scipy", "pyarrow", "rich"),
}
"""The packages that each extra installs."""


def missing_extra(error: ModuleNotFoundError, extra: str, what: str) -> ImportError:
    """The error to raise when importing ``what`` failed with ``error``: one that names the
    extra to install when the missing module is one of its packages, else ``error`` itself
    (something else is broken)."""
    module = (error.name or "").partition(".")[0]
    if module not in EXTRAS[extra]:
        return error
    return ImportError(f"{what} needs {module}, which is not installed: pip install 'diffkin[{extra}]'", name=module)
