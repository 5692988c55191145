"""The Python conformance runner (spec/CONVENTIONS.md §11), run by `spec/conformance/run
python`: reads {"model": <model object>, "q": [[...], ...], "frames": [...]} on standard
input and writes {"results": [{"T", "J_space", "J_body", "J_hybrid", "frames"}, ...]}
(order wv), or {"error": {"code", "message"}} and exit status 1.
"""

from __future__ import annotations

import json
import pathlib
import sys

import diffkin as dk

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from protocol import read_frames, read_request  # noqa: E402  (spec/conformance/protocol.py)


def respond(request_text: str) -> tuple[dict, int]:
    """The response object and exit status for one request."""
    try:
        request, robot, qs = read_request(request_text)
        frames = read_frames(request["frames"]) if "frames" in request else None
        results = []
        for q in qs:
            result = {
                "T": robot.fk(q).tolist(),
                "J_space": robot.jacobian(q, "space").tolist(),
                "J_body": robot.jacobian(q, "body").tolist(),
                "J_hybrid": robot.jacobian(q, "hybrid").tolist(),
            }
            if frames is not None:
                links, offsets = frames
                T, J_space = robot.jacobians(q, "space", links=links, offsets=offsets, poses=True)
                J_body = robot.jacobians(q, "body", links=links, offsets=offsets)
                J_hybrid = robot.jacobians(q, "hybrid", links=links, offsets=offsets)
                result["frames"] = [
                    {
                        "T": T[f].tolist(),
                        "J_space": J_space[f].tolist(),
                        "J_body": J_body[f].tolist(),
                        "J_hybrid": J_hybrid[f].tolist(),
                    }
                    for f in range(len(links))
                ]
            results.append(result)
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
