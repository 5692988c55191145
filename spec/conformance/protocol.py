"""The conformance request (spec/CONVENTIONS.md §11) read in Python, for the runners that
run in Python (spec/conformance/runners/python.py and wolfram.py): the model through
diffkin's loader, which answers a bad one with its code, as every runner does, then q and
the frames on links."""

from __future__ import annotations

import diffkin as dk
from diffkin._io import _load_parsed, parse_strict


def read_request(request_text: str) -> tuple[dict, dk.Robot, list]:
    """The request object, its robot and its list of q, each a list of floats.

    Raises:
        DiffkinError: json_syntax, wrong_type, missing_field, unknown_field, the loader's
            codes, q_shape (spec/CONVENTIONS.md §11).
    """
    request = parse_strict(request_text, "<stdin>")
    if not isinstance(request, dict):
        raise dk.DiffkinError("wrong_type", f"<stdin>: expected a request object, got {_json_type(request)}")
    for key in request:
        if key not in ("model", "q", "frames"):
            raise dk.DiffkinError("unknown_field", f"<stdin>: {key}: unknown field (model, q, frames)")
    for key in ("model", "q"):
        if key not in request:
            raise dk.DiffkinError("missing_field", f"<stdin>: {key}: required field is missing")
    robot = _load_parsed(request["model"], "<stdin> model", "")  # parse_strict has checked its nesting and strings
    return request, robot, read_q(request["q"])


def _json_type(value: object) -> str:
    """The JSON type of a parsed value, as a message names it."""
    if value is None:
        return "null"
    for kind, name in ((bool, "a boolean"), (str, "a string"), ((int, float), "a number"), (list, "a list")):
        if isinstance(value, kind):
            return name
    return "an object"


def read_q(qs: object) -> list[list[float]]:
    """The request's q: a list of lists of JSON numbers.

    Raises:
        DiffkinError: q_shape for another nesting, wrong_type for a value that is not a number.
    """
    if not isinstance(qs, list):
        raise dk.DiffkinError("q_shape", f"<stdin>: q: expected a list of joint-value lists, got {_json_type(qs)}")
    out = []
    for k, q in enumerate(qs):
        if not isinstance(q, list):
            raise dk.DiffkinError("q_shape", f"<stdin>: q[{k}]: expected a list of joint values, got {_json_type(q)}")
        for j, x in enumerate(q):
            if isinstance(x, list):
                raise dk.DiffkinError("q_shape", f"<stdin>: q[{k}][{j}]: expected a number, got a list")
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise dk.DiffkinError("wrong_type", f"<stdin>: q[{k}][{j}]: expected a number, got {_json_type(x)}")
        out.append([float(x) for x in q])
    return out


def read_frames(specs: object) -> tuple[list, list]:
    """The links and offsets of the request's frames on links (spec/CONVENTIONS.md §11).

    Raises:
        DiffkinError: wrong_type, unknown_field, missing_field.
    """
    if not isinstance(specs, list):
        raise dk.DiffkinError("wrong_type", "<stdin>: frames: expected a list of frames")
    links, offsets = [], []
    for f, spec in enumerate(specs):
        where = f"<stdin>: frames[{f}]"
        if not isinstance(spec, dict):
            raise dk.DiffkinError("wrong_type", f"{where}: expected an object")
        for key in spec:
            if key not in ("link", "point", "X"):
                raise dk.DiffkinError("unknown_field", f"{where}.{key}: unknown field (link, point, X)")
        if "link" not in spec:
            raise dk.DiffkinError("missing_field", f"{where}.link: required field is missing")
        if "point" in spec and "X" in spec:
            raise dk.DiffkinError("wrong_type", f"{where}: expected point or X, not both")
        link = spec["link"]
        if isinstance(link, bool) or not isinstance(link, (str, int)):
            raise dk.DiffkinError("wrong_type", f"{where}.link: expected a link name or index")
        key = "point" if "point" in spec else "X" if "X" in spec else None
        offset = spec.get(key) if key else None
        if key is not None:
            rows = [offset] if key == "point" else offset  # a point is one row of 3, X four rows of 4
            width, height = (3, 1) if key == "point" else (4, 4)
            if (
                not isinstance(rows, list)
                or len(rows) != height
                or any(not isinstance(row, list) or len(row) != width for row in rows)
            ):
                raise dk.DiffkinError(
                    "wrong_shape", f"{where}.{key}: expected {'3' if key == 'point' else '4 x 4'} numbers"
                )
            if any(isinstance(x, bool) or not isinstance(x, (int, float)) for row in rows for x in row):
                raise dk.DiffkinError("wrong_type", f"{where}.{key}: expected numbers")
        links.append(link)
        offsets.append(offset)
    return links, offsets
