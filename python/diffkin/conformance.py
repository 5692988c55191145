"""The conformance runner's Python side (spec/CONVENTIONS.md §11).

Reads {"model": <model object>, "q": [[...], ...]} on standard input and writes
{"results": [{"T", "J_space", "J_body", "J_hybrid"}, ...]} (order wv), or
{"error": {"code", "message"}} and exit status 1.
"""

from __future__ import annotations

import json
import sys

import diffkin as dk
from diffkin._io import parse_strict


def read_request(request_text: str) -> tuple[dict, dk.Robot, list]:
    """The request's model object, its robot and its list of q (each as it came).

    Raises:
        DiffkinError: json_syntax, wrong_type, missing_field, the loader's codes, q_shape.
    """
    request = parse_strict(request_text, "<stdin>")
    if not isinstance(request, dict):
        raise dk.DiffkinError("wrong_type", "<stdin>: expected a request object")
    for key in ("model", "q"):
        if key not in request:
            raise dk.DiffkinError("missing_field", f"<stdin>: {key}: required field is missing")
    robot = dk.load_model(request["model"], source="<stdin> model")
    if not isinstance(request["q"], list):
        raise dk.DiffkinError("q_shape", "<stdin>: q: expected a list of joint-value lists")
    return request["model"], robot, request["q"]


def respond(request_text: str) -> tuple[dict, int]:
    """The response object and exit status for one request."""
    try:
        _, robot, qs = read_request(request_text)
        results = [{"T": robot.fk(q).tolist(),
                    "J_space": robot.jacobian(q, "space").tolist(),
                    "J_body": robot.jacobian(q, "body").tolist(),
                    "J_hybrid": robot.jacobian(q, "hybrid").tolist()} for q in qs]
    except dk.DiffkinError as e:
        return {"error": {"code": e.code, "message": str(e)}}, 1
    return {"results": results}, 0


def main() -> int:
    response, status = respond(sys.stdin.read())
    json.dump(response, sys.stdout)
    sys.stdout.write("\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
