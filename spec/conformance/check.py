"""Checks an implementation's conformance runner against spec/vectors.

    python3 spec/conformance/check.py LANG [--only PART[,PART...]] [--frame-cases N]
    python3 spec/conformance/check.py --all

Sends every group of every vector file, every case of spec/vectors/invalid, every raw
request of spec/vectors/requests and every group of spec/vectors/frames (with its
"frames", spec/CONVENTIONS.md §6.7) to `spec/conformance/run LANG` and compares the answers
with the stored peer values, error codes and plain requests' answers. --only limits the
check to some of these parts: vectors, invalid, requests, frames; --frame-cases N sends only
the first N cases of each frames group. The runners are the files of
spec/conformance/runners/; one whose file says `conformance: lines` gets all requests in one
process, `spec/conformance/run LANG --lines` (spec/CONVENTIONS.md §11), and one whose file
says `conformance: slow` gets a sample of SLOW_FRAME_CASES cases of each frames group from
--all, which checks every runner in turn (make test). Standard library only; prints
'N passed, N failed' and exits non-zero on any failure.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import re
import subprocess
import sys

SPEC = pathlib.Path(__file__).resolve().parents[1]
RUN = SPEC / "conformance" / "run"
RUNNERS = SPEC / "conformance" / "runners"
QUANTITIES = ("T", "J_space", "J_body", "J_hybrid")
SLOW_FRAME_CASES = 2
"""The cases of each frames group that --all sends a slow runner."""


def runners() -> dict[str, set[str]]:
    """Each runner of spec/conformance/runners/ (LANG.sh, LANG.py) and what its file says of
    itself on a `conformance: ...` line: lines (it answers --lines), slow."""
    found = {}
    for path in sorted(RUNNERS.iterdir()):
        if path.suffix in (".sh", ".py"):
            said = re.findall(r"^\W*conformance: ([a-z, ]+)$", path.read_text(encoding="utf-8"), re.MULTILINE)
            found[path.stem] = {word.strip() for line in said for word in line.split(",") if word.strip()}
    return found


RUNNER_TRAITS = runners()
"""Each runner found and what its file says of itself."""
LINE_MODE: set[str] = {lang for lang, said in RUNNER_TRAITS.items() if "lines" in said}
"""The languages whose runners take every request in one process (`run LANG --lines`)."""


def run(lang: str, request_text: str) -> tuple[dict, int]:
    done = subprocess.run([str(RUN), lang], input=request_text, capture_output=True, text=True, timeout=600)
    try:
        return json.loads(done.stdout), done.returncode
    except json.JSONDecodeError:
        return {"unreadable": done.stdout[-500:], "stderr": done.stderr[-2000:]}, done.returncode


def run_lines(lang: str, request_texts: list[str]) -> list[tuple[dict, int]]:
    """The answers to all requests from one `run LANG --lines` process: a request per input
    line as a JSON string of its text, an answer per output line as {"status", "response"}."""
    lines = "".join(json.dumps(text) + "\n" for text in request_texts)
    done = subprocess.run([str(RUN), lang, "--lines"], input=lines, capture_output=True, text=True, timeout=3600)
    answers: list[tuple[dict, int]] = []
    for line in done.stdout.splitlines():
        try:
            answer = json.loads(line)
            answers.append((answer["response"], answer["status"]))
        except (json.JSONDecodeError, KeyError, TypeError):
            answers.append(({"unreadable": line[-500:]}, -1))
    missing = {"unreadable": done.stdout[-500:], "stderr": done.stderr[-2000:], "exit": done.returncode}
    return (answers + [(missing, -1)] * len(request_texts))[: len(request_texts)]


def run_all(lang: str, request_texts: list[str]) -> list[tuple[dict, int]]:
    if lang in LINE_MODE:
        return run_lines(lang, request_texts)
    return [run(lang, text) for text in request_texts]


def max_difference(a, b) -> float:
    """The largest entrywise |a - b| of an answer a and a stored value b; infinite where a
    has another shape or is not a number."""
    if isinstance(b, list):
        if not isinstance(a, list) or len(a) != len(b):
            return math.inf
        return max((max_difference(x, y) for x, y in zip(a, b)), default=0.0)
    if isinstance(a, bool) or not isinstance(a, (int, float)):
        return math.inf
    return abs(a - b)


def request_model(path: pathlib.Path, model: dict) -> dict:
    """The model object of a vector file, with a URDF path made absolute: the runner would
    resolve a relative one against its own folder, not the vector file's."""
    model = dict(model)
    if "urdf" in model:
        model["urdf"] = dict(model["urdf"], path=os.path.normpath(path.parent / model["urdf"]["path"]))
    return model


def check_vectors(lang: str) -> tuple[list[str], int]:
    failures, count = [], 0
    groups, requests = [], []
    for path in sorted((SPEC / "vectors").glob("*.json")):
        data = json.loads(path.read_text())
        for group in data["groups"]:
            model = request_model(path, group["model"])
            groups.append((path, data["tolerance"]["abs"], group))
            requests.append(json.dumps({"model": model, "q": [c["q"] for c in group["cases"]]}))
    for (path, tol, group), (response, status) in zip(groups, run_all(lang, requests)):
        results = response.get("results", [])
        if status != 0 or len(results) != len(group["cases"]):
            failures.append(f"{path.name}: status {status}: {json.dumps(response)[:500]}")
            continue
        for case, result in zip(group["cases"], results):
            count += 1
            errors = {key: max_difference(result.get(key), case[key]) for key in QUANTITIES}
            wrong = {key: error for key, error in errors.items() if not error <= tol}
            if wrong:
                failures.append(f"{path.name}:{case['id']}: differs from the peers by {wrong}")
    return failures, count


def check_invalid(lang: str) -> tuple[list[str], int]:
    """Every model case of spec/vectors/invalid: refused with its code, or, for a case with
    "same_as", answered as the plain model is (spec/CONVENTIONS.md §8.1)."""
    cases, requests = [], []
    for path in sorted((SPEC / "vectors" / "invalid").glob("*.json")):
        for case in json.loads(path.read_text())["cases"]:
            if "input" not in case or (case["expected_error"] is None and "same_as" not in case):
                continue  # URDF text and generated models are not requests; each suite runs them
            model = case["input"] if isinstance(case["input"], str) else json.dumps(case["input"])
            if model.startswith("\ufeff"):
                continue  # a byte-order mark starts a file, not a value inside a request: each suite loads it as a file
            q = case.get("q_text") or json.dumps(case.get("q", []))
            if case["expected_error"] is None:
                q = json.dumps(sample_q(case["same_as"]))
            cases.append((path, case))
            requests.append('{"model": ' + model + ', "q": ' + q + "}")
            if case["expected_error"] is None:
                requests.append('{"model": ' + json.dumps(case["same_as"]) + ', "q": ' + q + "}")
    return judge(lang, "invalid", cases, requests), len(cases)


def sample_q(model: dict) -> list[list[float]]:
    """q = 0 and q_i = 0.1 (i + 1) for a DH or PoE model object."""
    n = len(model["dh"]["joints"]) if "dh" in model else len(model["poe"]["screws"])
    return [[0.0] * n, [0.1 * (i + 1) for i in range(n)]]


def same_answers(where: str, odd: tuple[dict, int], plain: tuple[dict, int]) -> list[str]:
    """A failure unless both requests were answered (status 0) with results within 1e-12."""
    (odd_response, odd_status), (plain_response, plain_status) = odd, plain
    if odd_status != 0 or plain_status != 0:
        return [
            f"{where}: expected an answer, got status {odd_status} ({describe(odd_response)}); "
            f"the plain request: status {plain_status} ({describe(plain_response)})"
        ]
    pairs = list(zip(odd_response.get("results", []), plain_response.get("results", [])))
    if not pairs or len(pairs) != len(plain_response.get("results", [])):
        return [
            f"{where}: expected {len(plain_response.get('results', []))} results, got {json.dumps(odd_response)[:200]}"
        ]
    worst = max(max_difference(a.get(key), b[key]) for a, b in pairs for key in QUANTITIES)
    return [] if worst <= 1e-12 else [f"{where}: differs from the plain request's answer by {worst}"]


def check_requests(lang: str) -> tuple[list[str], int]:
    """Every raw request of spec/vectors/requests: refused with its code, or answered as its
    "same_as" request is (spec/CONVENTIONS.md §11)."""
    cases, requests = [], []
    for path in sorted((SPEC / "vectors" / "requests").glob("*.json")):
        for case in json.loads(path.read_text())["cases"]:
            cases.append((path, case))
            requests.append(case["request"])
            if case["expected_error"] is None:
                requests.append(case["same_as"])
    return judge(lang, "requests", cases, requests), len(cases)


def judge(lang: str, folder: str, cases: list, requests: list[str]) -> list[str]:
    """The failures among the answers to `requests`: one request per case that expects an
    error code, two (the odd one, then its plain "same_as") per case that expects none."""
    failures = []
    answers = iter(run_all(lang, requests))
    for path, case in cases:
        response, status = next(answers)
        where = f"{folder}/{path.name}:{case['id']}"
        if case["expected_error"] is None:
            failures += same_answers(where, (response, status), next(answers))
            continue
        code = response.get("error", {}).get("code") if isinstance(response.get("error"), dict) else None
        if status != 1 or code != case["expected_error"]:
            failures.append(f"{where}: expected {case['expected_error']}, got status {status} and {describe(response)}")
    return failures


def describe(response: dict) -> str:
    """A runner's answer in a line: its error, or the end of what it wrote to stderr."""
    if isinstance(response.get("error"), dict):
        return json.dumps(response["error"])[:500]
    if "stderr" in response:
        stderr = response["stderr"].strip().splitlines()
        return f"output {response.get('unreadable', '')[:200]!r}; stderr ends: " + " | ".join(stderr[-3:])[-400:]
    return json.dumps(response)[:500]


def frame_shape_error(results: list, frame_count: int) -> str | None:
    """Why the results of a frames request cannot be compared entry by entry, or None."""
    for k, result in enumerate(results):
        frames = result.get("frames") if isinstance(result, dict) else None
        if not isinstance(frames, list) or len(frames) != frame_count:
            got = "none" if frames is None else f"{type(frames).__name__} {json.dumps(frames)[:100]}"
            return f'results[{k}] has no "frames" list of {frame_count} entries (got {got})'
        if not all(isinstance(frame, dict) for frame in frames):
            return f'results[{k}]["frames"] is not a list of objects'
    return None


def check_frames(lang: str, cases_per_group: int | None = None) -> tuple[list[str], int, int]:
    """Sends every group of spec/vectors/frames with its "frames" (and its first
    cases_per_group cases, or all) and compares each case's frames with the stored values.
    Returns the failure messages, the number of failed cases (a group that fails as a whole
    fails all its cases, in one message) and the number of cases."""
    failures, failed, count = [], 0, 0
    groups, requests = [], []
    for path in sorted((SPEC / "vectors" / "frames").glob("*.json")):
        data = json.loads(path.read_text())
        for group in data["groups"]:
            group = dict(group, cases=group["cases"][:cases_per_group])
            groups.append((path, data["tolerance"]["abs"], group))
            requests.append(
                json.dumps(
                    {
                        "model": request_model(path, group["model"]),
                        "q": [c["q"] for c in group["cases"]],
                        "frames": group["frames"],
                    }
                )
            )
    for (path, tol, group), (response, status) in zip(groups, run_all(lang, requests)):
        cases = group["cases"]
        count += len(cases)
        label = f"frames/{path.name}: {group['model'].get('name', 'group')} ({len(cases)} cases)"
        results = response.get("results")
        if status != 0 or not isinstance(results, list) or len(results) != len(cases):
            failures.append(f"{label}: status {status}: {describe(response)}")
            failed += len(cases)
            continue
        shape_error = frame_shape_error(results, len(group["frames"]))
        if shape_error:
            failures.append(f"{label}: {shape_error}")
            failed += len(cases)
            continue
        for case, result in zip(cases, results):
            wrong = []
            for index, (spec, expected, got) in enumerate(zip(group["frames"], case["frames"], result["frames"])):
                errors = {key: max_difference(got.get(key), expected[key]) for key in QUANTITIES}
                errors = {key: error for key, error in errors.items() if not error <= tol}
                if errors:
                    wrong.append(f"frame {index} {json.dumps(spec)[:80]}: {errors}")
            if wrong:
                failed += 1
                more = f"; and {len(wrong) - 3} more frames" if len(wrong) > 3 else ""
                failures.append(
                    f"frames/{path.name}:{case['id']}: differs from the peers in " + "; ".join(wrong[:3]) + more
                )
    return failures, failed, count


PARTS = ("vectors", "invalid", "requests", "frames")


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("lang", nargs="?", help="the implementation: " + ", ".join(RUNNER_TRAITS))
    parser.add_argument("--all", action="store_true", help="check every runner of spec/conformance/runners/ in turn")
    parser.add_argument(
        "--only",
        metavar="PART[,PART...]",
        default=",".join(PARTS),
        help="check only these parts: " + ", ".join(PARTS) + " (default: all)",
    )
    parser.add_argument(
        "--frame-cases", type=int, metavar="N", help="send only the first N cases of each frames group (default: all)"
    )
    args = parser.parse_args()
    if args.all == (args.lang is not None):
        parser.error("expected LANG or --all")
    if args.lang is not None and args.lang not in RUNNER_TRAITS:
        parser.error(f"LANG: expected one of {', '.join(RUNNER_TRAITS)}, got {args.lang!r}")
    if args.frame_cases is not None and args.frame_cases < 1:
        parser.error(f"--frame-cases: expected a whole number of cases from 1, got {args.frame_cases}")
    parts = [part for part in args.only.split(",") if part]
    unknown = [part for part in parts if part not in PARTS]
    if unknown or not parts:
        parser.error(f"--only: expected parts among {', '.join(PARTS)}, got {args.only!r}")
    if args.all:
        status = 0
        for lang, said in RUNNER_TRAITS.items():
            frame_cases = args.frame_cases or (SLOW_FRAME_CASES if "slow" in said else None)
            status |= check(lang, parts, frame_cases)
        return status
    return check(args.lang, parts, args.frame_cases)


def check(lang: str, parts: list[str], frame_cases: int | None) -> int:
    """Checks one runner on `parts`; prints its failures and counts, returns the exit status."""
    failures, failed, total = [], 0, 0
    if "vectors" in parts:
        vector_failures, vector_count = check_vectors(lang)
        failures, failed, total = failures + vector_failures, failed + len(vector_failures), total + vector_count
    if "invalid" in parts:
        invalid_failures, invalid_count = check_invalid(lang)
        failures, failed, total = failures + invalid_failures, failed + len(invalid_failures), total + invalid_count
    if "requests" in parts:
        request_failures, request_count = check_requests(lang)
        failures, failed, total = failures + request_failures, failed + len(request_failures), total + request_count
    if "frames" in parts:
        frame_failures, frame_failed, frame_count = check_frames(lang, frame_cases)
        failures, failed, total = failures + frame_failures, failed + frame_failed, total + frame_count
    for failure in failures:
        print(f"FAIL {failure}")
    print(f"conformance-{lang}: {total - failed} passed, {failed} failed")
    return 1 if failures or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
