"""The entry point of the ``diffkin`` command (python/pyproject.toml, ``python -m diffkin``):
the command of diffkin.cli, or, where Click or rich is missing, one line that names the
extra to install (``pip install 'diffkin[cli]'``) and exit status 1."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from ._extras import EXTRAS


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line ``argv`` (default: sys.argv[1:]) and returns its exit status."""
    try:
        from .cli import main as run
    except ImportError as error:
        if error.name not in EXTRAS["cli"]:
            raise
        print(f"diffkin: error: {error}", file=sys.stderr)
        return 1
    return run(argv)
