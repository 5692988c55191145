"""Coverage-guided fuzzing of diffkin's readers with atheris (libFuzzer for Python).

    python python/fuzz/fuzz_loaders.py LOADER [libFuzzer options] [corpus folders]

LOADER is ``model`` (``dk.load_json``), ``urdf`` (``dk.load_urdf`` with base and tip None) or
``request`` (``respond`` of the Python conformance runner, spec/conformance/runners/python.py).
The fuzzer's bytes are decoded as UTF-8 with ``surrogateescape``, so bytes that are not
UTF-8 reach the reader as lone surrogates. A ``dk.DiffkinError`` is the expected refusal; any other exception, a crash, or a non-finite
number in what an accepted input gives is a finding: atheris stops and writes the input to
a crash-* file. The diffkin package is instrumented for coverage (the C++ extension is
not: cpp/fuzz fuzzes the same readers there under libFuzzer). ``make test-fuzz`` runs each
loader for a bounded time over the seeds of cpp/fuzz/seeds.py.
"""

import importlib.util
import json
import math
import pathlib
import sys

import atheris

RUNNER = pathlib.Path(__file__).resolve().parents[2] / "spec" / "conformance" / "runners" / "python.py"

with atheris.instrument_imports(include=["diffkin"]):
    import diffkin as dk

    _spec = importlib.util.spec_from_file_location("conformance_python", RUNNER)
    conformance = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(conformance)

LOADERS = ("model", "urdf", "request")


def _evaluate(robot: "dk.Robot") -> None:
    """FK and the three Jacobians of an accepted robot at q = 0 and q_i = 0.1 (i + 1), each finite."""
    for q in ([0.0] * robot.dof, [0.1 * (i + 1) for i in range(robot.dof)]):
        for value in [robot.fk(q)] + [robot.jacobian(q, frame) for frame in ("space", "body", "hybrid")]:
            if not all(math.isfinite(x) for x in value.ravel().tolist()):
                raise AssertionError(f"a non-finite result from finite input at q = {q}")


def _model(text: str) -> None:
    try:
        robot = dk.load_json(text, "<fuzz>")
    except dk.DiffkinError:
        return
    _evaluate(robot)


def _urdf(text: str) -> None:
    try:
        robot = dk.load_urdf(text, None, None, "<fuzz>")
    except dk.DiffkinError:
        return
    _evaluate(robot)


def _request(text: str) -> None:
    response, status = conformance.respond(text)
    if status not in (0, 1) or (status == 1) != ("error" in response):
        raise AssertionError(f"status {status} for the response {response!r}")
    # As the runner writes it; allow_nan=False: a NaN or infinity is a finding.
    json.dumps(response, allow_nan=False)


def main() -> None:
    if len(sys.argv) < 2 or sys.argv[1] not in LOADERS:
        sys.exit(f"usage: {sys.argv[0]} {{{','.join(LOADERS)}}} [libFuzzer options] [corpus folders]")
    read = {"model": _model, "urdf": _urdf, "request": _request}[sys.argv[1]]

    def test_one_input(data: bytes) -> None:
        read(data.decode("utf-8", errors="surrogateescape"))

    atheris.Setup([sys.argv[0]] + sys.argv[2:], test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
