"""The Wolfram Language conformance runner (spec/CONVENTIONS.md §11): the kinematics come
from wolfram/Diffkin.wl, evaluated by one Mathics3 process for all requests.

    spec/conformance/run wolfram < request.json
    spec/conformance/run wolfram --lines < requests.lines

One Mathics3 process answers every request (--lines), and Mathics3 is slow: check.py --all
sends a sample of the frames cases.
conformance: lines, slow

Models are read by diffkin's loader, which answers a bad model with its error and code,
as every runner does; a URDF robot goes to the package as the loader's PoE export (with
poe.off_chain for a follower's leader off the chain). The package gets the model object
itself (DH rows or PoE screws, angle unit, base, tool, mimics, off-chain leaders) and q as
they came, and checks q itself (q_shape, non_finite). Frames on links (spec/CONVENTIONS.md
§6.7) are read by the loader too, which resolves a link's name and a named frame to the
link's index k and T_link_frame: the package gets {k, X}, X = T_link_frame times the point's
or X's transform, and computes the frames from the chain. A PoE robot's link frames are no
part of its screws: the package gets them as poe.link_frames, the loader's frames(q) at
q = 0 (a URDF's link frames, a PoE model's joint frames), and DH robots none, since the DH
frames are their link frames. Mathics3 runs the program as `mathics -q -f FILE` and exits 0 even after a syntax error, so every line it
prints must be an answer: anything else fails the requests it could belong to.
"""

from __future__ import annotations

import json
import math
import pathlib
import re
import subprocess
import sys
import tempfile
from typing import Any

import diffkin as dk
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[3]
sys.path.insert(0, str(REPO / "spec" / "conformance"))
from protocol import read_frames, read_request  # noqa: E402  (spec/conformance/protocol.py)

PACKAGE = REPO / "wolfram" / "Diffkin.wl"
MATHICS = pathlib.Path(sys.executable).with_name("mathics")
QUANTITIES = ("T", "J_space", "J_body", "J_hybrid")


def wolfram(value: Any) -> str:
    """A JSON value as Wolfram Language input: objects as associations, numbers as machine
    numbers (6.1`*^-17: a plain 6.1e-17 would read as 6.1 E - 17), infinities as Infinity."""
    if isinstance(value, dict):
        return "<|" + ", ".join(f"{wolfram(str(k))} -> {wolfram(v)}" for k, v in value.items()) + "|>"
    if isinstance(value, list):
        return "{" + ", ".join(wolfram(v) for v in value) + "}"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, bool):
        return "True" if value else "False"
    if value is None:
        return "Null"
    if isinstance(value, int):
        return str(value)
    if math.isnan(value):
        return "Indeterminate"
    if math.isinf(value):
        return "Infinity" if value > 0 else "-Infinity"
    mantissa, _, exponent = repr(float(value)).partition("e")
    return mantissa + "`" + (f"*^{int(exponent)}" if exponent else "")


_NUMBER = re.compile(r"(-?\d+(?:\.\d*)?)(?:\*\^(-?\d+))?")


def from_wolfram(text: str) -> Any:
    """Nested lists of numbers in InputForm ({0., 1.5*^-17}) as Python lists of floats."""

    def number(match: re.Match[str]) -> str:
        mantissa, exponent = match.groups()
        return repr(float(mantissa + (f"e{exponent}" if exponent else "")))

    return json.loads(_NUMBER.sub(number, text.replace("{", "[").replace("}", "]")))


def frames_on_links(robot: dk.Robot, specs: object) -> list[tuple[int, Any]]:
    """The request's frames as (k, X) for the package: the index of the link each is on and
    T_link_frame times the point's or X's transform ("identity" for a link frame itself).
    Raises what diffkin's own frames would for a bad frame."""
    links, offsets = read_frames(specs)
    robot.jacobians(np.zeros(robot.dof), "space", links=links, offsets=offsets)  # diffkin's checks and errors
    named = {frame["name"]: frame for frame in robot.named_frames}
    out = []
    for link, offset in zip(links, offsets):
        if isinstance(link, int):
            k, T_link_frame = link, None
        elif link in robot.link_names:
            k, T_link_frame = robot.link_names.index(link), None
        else:
            k, T_link_frame = robot.link_names.index(named[link]["link"]), np.asarray(named[link]["T_link_frame"])
        if isinstance(offset, list) and len(offset) == 3:
            step = np.eye(4)
            step[:3, 3] = offset
        else:
            step = None if offset is None else np.asarray(offset, dtype=float)
        X = T_link_frame if step is None else step if T_link_frame is None else T_link_frame @ step
        out.append((k, "identity" if X is None else X.tolist()))
    return out


def prepared(request_text: str) -> tuple[str | None, tuple[dict, int] | None]:
    """The request as Wolfram Language arguments (model, qs, frames), or its answer where
    diffkin's loader already rejects it."""
    try:
        request, robot, qs = read_request(request_text)
        model = request["model"]
        if "urdf" in model:
            model = dk.to_model(robot)
        frames = frames_on_links(robot, request["frames"]) if "frames" in request else []
        if frames and "poe" in model:
            link_frames = robot.frames(np.zeros(robot.dof))[1:]
            model = dict(model, poe=dict(model["poe"], link_frames=[T.tolist() for T in link_frames]))
    except dk.DiffkinError as e:
        return None, ({"error": {"code": e.code, "message": str(e)}}, 1)
    return f"{wolfram(model)}, {wolfram(qs)}, {wolfram([list(frame) for frame in frames])}", None


PROGRAM = """Get["{package}"];
quantities[k_] := {{k["T"], k["J_space"], k["J_body"], k["J_hybrid"]}};
answer[model_, qs_, frames_] := Module[{{robot = DiffkinRobot[model], results, failed}},
  results = If[Head[robot] === Failure, {{robot}}, DiffkinKinematics[robot, #, frames] & /@ qs];
  failed = Select[results, Head[#] === Failure &];
  If[failed =!= {{}},
    "ERROR " <> failed[[1, 1]] <> " " <> failed[[1, 2]]["MessageTemplate"],
    "RESULT " <> ToString[N[If[frames === {{}}, quantities /@ results,
      Append[quantities[#], quantities /@ #["frames"]] & /@ results]], InputForm]]];
"""
# Mathics3's Check takes Print's output for a message, so the answer is printed outside it.


def respond_all(request_texts: list[str]) -> list[tuple[dict, int]]:
    """The answers to all requests, from one Mathics3 process."""
    answers: list[tuple[dict, int] | None] = []
    calls = []
    for k, text in enumerate(request_texts):
        arguments, answer = prepared(text)
        answers.append(answer)
        if arguments is not None:
            calls.append(f'Print["#{k} ", Check[answer[{arguments}], "MESSAGE"]];')
    if calls:
        with tempfile.TemporaryDirectory() as folder:
            program = pathlib.Path(folder) / "requests.wl"
            program.write_text(PROGRAM.format(package=PACKAGE) + "\n".join(calls) + "\n", encoding="utf-8")
            done = subprocess.run([str(MATHICS), "-q", "-f", str(program)], capture_output=True, text=True)
        stray = []
        for line in done.stdout.splitlines():
            index, _, rest = line.partition(" ")
            kind, _, payload = rest.partition(" ")
            index = index[1:] if index.startswith("#") else ""
            if kind in ("RESULT", "ERROR", "MESSAGE") and index.isdigit() and int(index) < len(answers):
                k = int(index)
                if kind == "RESULT":
                    results = []
                    for values in from_wolfram(payload):
                        results.append(dict(zip(QUANTITIES, values)))
                        if len(values) > len(QUANTITIES):  # the frames on links
                            results[-1]["frames"] = [dict(zip(QUANTITIES, frame)) for frame in values[len(QUANTITIES)]]
                    answers[k] = ({"results": results}, 0)
                elif kind == "ERROR":
                    code, _, message = payload.partition(" ")
                    answers[k] = ({"error": {"code": code, "message": message}}, 1)
                else:  # a message while answering: whatever was printed is not to be trusted
                    answers[k] = ({"error": {"code": "wolfram_message", "message": "; ".join(stray)[-2000:]}}, 1)
            else:
                stray.append(line)
        for k, answer in enumerate(answers):
            if answer is None:
                answers[k] = (
                    {
                        "error": {
                            "code": "wolfram_failed",
                            "message": "Mathics3 printed no answer: " + "; ".join(stray + [done.stderr])[-2000:],
                        }
                    },
                    1,
                )
        if stray:
            print("\n".join(stray), file=sys.stderr)
    return [a for a in answers if a is not None]


def main() -> int:
    # Mathics3, the extra diffkin[symbolic], in .venv (a second run only checks).
    subprocess.run([str(REPO / "scripts" / "setup"), "symbolic"], stdout=sys.stderr, check=True)
    if sys.argv[1:] == ["--lines"]:
        texts = [json.loads(line) for line in sys.stdin if line.strip()]
        for response, status in respond_all(texts):
            print(json.dumps({"status": status, "response": response}))
        return 0
    ((response, status),) = respond_all([sys.stdin.read()])
    print(json.dumps(response))
    return status


if __name__ == "__main__":
    sys.exit(main())
