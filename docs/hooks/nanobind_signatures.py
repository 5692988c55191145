"""A griffe extension for the API reference (mkdocs.yml): the signatures of the compiled
functions of diffkin._core, which griffe's inspection cannot see.

nanobind keeps each function's signature and docstring in ``__nb_signature__`` and writes
the signature as the first line of ``__doc__``; this puts the parameters and the return
annotation into griffe's Function and keeps only the docstring.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

DEF = re.compile(r"^def \w+\((?P<parameters>.*)\)(?: -> (?P<returns>.+))?$", re.DOTALL)


def _split(text: str) -> list[str]:
    """``text`` split at the commas outside brackets."""
    parts, depth, start = [], 0, 0
    for k, char in enumerate(text):
        if char in "([{":
            depth += 1
        elif char in ")]}":
            depth -= 1
        if char == "," and depth == 0:
            parts.append(text[start:k].strip())
            start = k + 1
    return [part for part in [*parts, text[start:].strip()] if part]


def _parameter(text: str) -> griffe.Parameter:
    """A griffe Parameter from ``name: annotation = default``."""
    head, _, default = text.partition(" = ")
    name, _, annotation = head.partition(": ")
    kind = griffe.ParameterKind.positional_or_keyword
    if name.startswith("**"):
        name, kind = name[2:], griffe.ParameterKind.var_keyword
    elif name.startswith("*"):
        name, kind = name[1:], griffe.ParameterKind.var_positional
    return griffe.Parameter(name, annotation=annotation or None, kind=kind, default=default or None)


class NanobindSignatures(griffe.Extension):
    """Reads ``__nb_signature__`` of inspected functions."""

    def on_function_instance(self, *, node: Any, func: griffe.Function, agent: Any, **kwargs: Any) -> None:
        signatures = getattr(getattr(node, "obj", None), "__nb_signature__", None)
        match = DEF.match(signatures[0][0]) if signatures else None
        if match is None:
            return
        func.parameters = griffe.Parameters(*map(_parameter, _split(match["parameters"])))
        func.returns = match["returns"]
        if signatures[0][1] and func.docstring is not None:
            func.docstring.value = signatures[0][1]
