"""Reading robots from model files and model objects (spec/CONVENTIONS.md §8)."""

from __future__ import annotations

import json
import os
from typing import Any, Mapping

from ._core import Robot
from ._errors import DiffkinError


def load(path: str | os.PathLike[str]) -> Robot:
    """A robot from a model file.

    Raises:
        DiffkinError: io_error if the file cannot be read; json_syntax with line and column
            for malformed JSON; the codes of spec/CONVENTIONS.md §9 for invalid content.
            Every message starts with the path.
    """
    return Robot._load(os.fspath(path))


def load_json(text: str, source: str = "<string>") -> Robot:
    """A robot from model JSON text; ``source`` names it in error messages."""
    return Robot._load_json(text, source)


def load_model(model: Mapping[str, Any], source: str = "<model>") -> Robot:
    """A robot from a model object already parsed from JSON (a dict)."""
    return Robot._from_model(model, source)


def parse_strict(text: str, source: str) -> Any:
    """Parses JSON, rejecting NaN and Infinity tokens as diffkin does in every language."""

    def reject(token: str) -> Any:
        raise DiffkinError("json_syntax", f"{source}: not well-formed JSON: the token {token} is not JSON")

    try:
        return json.loads(text, parse_constant=reject)
    except json.JSONDecodeError as e:
        raise DiffkinError("json_syntax", f"{source}: not well-formed JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
