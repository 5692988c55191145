"""Checks an implementation's conformance runner against spec/vectors.

    python3 spec/conformance/check.py LANG

Sends every group of every vector file, and every case of spec/vectors/invalid, to
`spec/conformance/run LANG` and compares the answers with the stored peer values and
error codes. A runner in LINE_MODE (one whose start is slow) gets all requests in one
process, `spec/conformance/run LANG --lines` (spec/CONVENTIONS.md §11). Standard library
only; prints 'N passed, N failed' and exits non-zero on any failure.
"""

from __future__ import annotations

import json
import pathlib
import subprocess
import sys

SPEC = pathlib.Path(__file__).resolve().parents[1]
RUN = SPEC / "conformance" / "run"
QUANTITIES = ("T", "J_space", "J_body", "J_hybrid")
LINE_MODE: set[str] = {"octave", "wolfram"}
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
    return (answers + [(missing, -1)] * len(request_texts))[:len(request_texts)]


def run_all(lang: str, request_texts: list[str]) -> list[tuple[dict, int]]:
    if lang in LINE_MODE:
        return run_lines(lang, request_texts)
    return [run(lang, text) for text in request_texts]


def max_difference(a, b) -> float:
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            return float("inf")
        return max((max_difference(x, y) for x, y in zip(a, b)), default=0.0)
    return abs(a - b)


def check_vectors(lang: str) -> tuple[list[str], int]:
    failures, count = [], 0
    groups, requests = [], []
    for path in sorted((SPEC / "vectors").glob("*.json")):
        data = json.loads(path.read_text())
        for group in data["groups"]:
            model = dict(group["model"])
            if "urdf" in model:  # the runner resolves relative paths against its own folder
                model["urdf"] = dict(model["urdf"], path=str(path.parent / model["urdf"]["path"]))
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
    failures = []
    cases, requests = [], []
    for path in sorted((SPEC / "vectors" / "invalid").glob("*.json")):
        for case in json.loads(path.read_text())["cases"]:
            if "input" not in case or case["expected_error"] is None:
                continue  # URDF text and generated models are not requests; each suite runs them
            model = case["input"] if isinstance(case["input"], str) else json.dumps(case["input"])
            q = case.get("q_text") or json.dumps(case.get("q", []))
            cases.append((path, case))
            requests.append('{"model": ' + model + ', "q": ' + q + "}")
    for (path, case), (response, status) in zip(cases, run_all(lang, requests)):
        code = response.get("error", {}).get("code")
        if status != 1 or code != case["expected_error"]:
            failures.append(f"invalid/{path.name}:{case['id']}: expected {case['expected_error']}, "
                            f"got status {status} and {json.dumps(response)[:300]}")
    return failures, len(cases)


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    lang = sys.argv[1]
    vector_failures, vector_count = check_vectors(lang)
    invalid_failures, invalid_count = check_invalid(lang)
    failures = vector_failures + invalid_failures
    for failure in failures:
        print(f"FAIL {failure}")
    total = vector_count + invalid_count
    print(f"conformance-{lang}: {total - len(failures)} passed, {len(failures)} failed")
    return 1 if failures or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
