"""The SIMD levels and the threads of the compiled core (spec/CONVENTIONS.md §14): which
levels there are, how one is chosen (DIFFKIN_SIMD, set_simd), the thread count
(DIFFKIN_THREADS, set_threads), and the same results at every level."""

from __future__ import annotations

import os
import subprocess
import sys

import diffkin as dk
import numpy as np
import pytest

LEVELS = ["scalar", "sse2", "avx2", "avx512"]


def run_python(code: str, **env: str) -> subprocess.CompletedProcess:
    environment = {
        k: v for k, v in os.environ.items() if k not in ("DIFFKIN_SIMD", "DIFFKIN_THREADS", "DIFFKIN_STREAM_BYTES")
    }
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment | env, timeout=60
    )


def test_levels_are_listed_lowest_first_and_the_best_is_the_default() -> None:
    levels = dk.simd_levels()
    assert levels[0] == "scalar"
    assert levels == sorted(levels, key=LEVELS.index)
    if sys.platform == "linux" and os.uname().machine == "x86_64":
        assert "sse2" in levels
        flags = next(line for line in open("/proc/cpuinfo") if line.startswith("flags")).split()
        assert ("avx2" in levels) == ("avx2" in flags and "fma" in flags)
        assert ("avx512" in levels) == all(f in flags for f in ("avx2", "fma", "avx512f", "avx512dq", "avx512vl"))
    done = run_python("import diffkin; print(diffkin.simd(), *diffkin.simd_levels())")
    chosen, *listed = done.stdout.split()
    assert chosen == listed[-1] == levels[-1]


@pytest.mark.parametrize("level", LEVELS)
def test_the_environment_variable_names_the_level(level: str) -> None:
    done = run_python(
        "import diffkin, numpy\nr = diffkin.load('ur5'); r.jacobian(numpy.zeros((40, 6)))\nprint(diffkin.simd())",
        DIFFKIN_SIMD=level,
    )
    if level in dk.simd_levels():
        assert done.returncode == 0, done.stderr
        assert done.stdout.strip() == level
    else:
        assert done.returncode != 0
        assert "unsupported_simd_level" in done.stderr or "is not among the levels" in done.stderr


def test_an_environment_variable_it_cannot_follow_is_an_error() -> None:
    done = run_python(
        "import diffkin\n"
        "try:\n    diffkin.load('ur5').fk([0.0] * 6)\n"
        "except diffkin.DiffkinError as e:\n    print(e.code, e)\n",
        DIFFKIN_SIMD="avx-512",
    )
    assert done.stdout.startswith(
        'unknown_simd_level DIFFKIN_SIMD: expected one of scalar, sse2, avx2, avx512, got "avx-512"'
    ), done.stdout + done.stderr


def test_set_simd_refuses_unknown_and_unsupported_levels() -> None:
    with pytest.raises(dk.DiffkinError, match="expected one of scalar, sse2, avx2, avx512") as error:
        dk.set_simd("neon")
    assert error.value.code == "unknown_simd_level"
    with pytest.raises(dk.DiffkinError) as error:
        dk.set_simd(2)  # type: ignore[arg-type]
    assert error.value.code == "unknown_simd_level"
    for level in set(LEVELS) - set(dk.simd_levels()):
        with pytest.raises(dk.DiffkinError, match=level) as error:
            dk.set_simd(level)
        assert error.value.code == "unsupported_simd_level"


def test_every_level_gives_the_same_results_to_rounding() -> None:
    before = dk.simd()
    rng = np.random.default_rng(5)
    try:
        for name in ("puma560", "stanford", "panda"):
            robot = dk.load(name)
            Q = rng.uniform(-3, 3, (37, robot.dof))
            dk.set_simd("scalar")
            reference = {frame: robot.jacobian(Q, frame) for frame in ("space", "body", "hybrid")}
            poses = robot.fk(Q)
            for level in dk.simd_levels():
                dk.set_simd(level)
                assert dk.simd() == level
                for frame, J in reference.items():
                    np.testing.assert_allclose(robot.jacobian(Q, frame), J, rtol=0, atol=1e-12, err_msg=level)
                    np.testing.assert_allclose(robot.jacobian(Q[11], frame), J[11], rtol=0, atol=1e-12, err_msg=level)
                np.testing.assert_allclose(robot.fk(Q), poses, rtol=0, atol=1e-12, err_msg=level)
    finally:
        dk.set_simd(before)


def test_threads_can_be_set() -> None:
    before = dk.threads()
    assert before >= 1
    robot = dk.load("ur5")
    Q = np.random.default_rng(6).uniform(-3, 3, (5000, 6))
    expected = robot.jacobian(Q)
    try:
        for n in (1, 3):
            dk.set_threads(n)
            assert dk.threads() == n
            np.testing.assert_array_equal(robot.jacobian(Q), expected)
    finally:
        dk.set_threads(before)
    for bad in (0, -1, 1025, 2.5, True, "2"):
        with pytest.raises(dk.DiffkinError) as error:
            dk.set_threads(bad)  # type: ignore[arg-type]
        assert error.value.code == "out_of_range"


def test_the_environment_variable_sets_the_threads() -> None:
    done = run_python("import diffkin; print(diffkin.threads())", DIFFKIN_THREADS="3")
    assert done.stdout.strip() == "3", done.stderr
    done = run_python(
        "import diffkin\ntry:\n    diffkin.threads()\nexcept diffkin.DiffkinError as e:\n    print(e.code, e)\n",
        DIFFKIN_THREADS="all",
    )
    assert done.stdout.startswith(
        'out_of_range DIFFKIN_THREADS: expected a whole number of threads from 1 to 1024, got "all"'
    ), done.stdout + done.stderr


STREAMED = """
import diffkin, numpy
for name in ("ur5", "panda", "puma560"):
    robot = diffkin.load(name)
    Q = numpy.random.default_rng(7).uniform(-3, 3, (4 * 16 + 3, robot.dof))  # packs at every level, and a rest
    for frame in ("space", "body", "hybrid"):
        T, J = robot.fk_jacobian(Q, frame)
        Jonly = robot.jacobian(Q, frame)
        for k, q in enumerate(Q):
            Tk, Jk = robot.fk_jacobian(q, frame)
            assert numpy.abs(T[k] - Tk).max() <= 1e-12 and numpy.abs(J[k] - Jk).max() <= 1e-12, (name, frame, k)
            assert numpy.abs(Jonly[k] - Jk).max() <= 1e-12, (name, frame, k)
print("streamed", diffkin.simd())
"""


@pytest.mark.parametrize("level", LEVELS)
def test_streamed_results_equal_the_single_path(level: str) -> None:
    """DIFFKIN_STREAM_BYTES=0 streams every batch: the non-temporal stores, their staging and
    the rest of a batch give the single path's results (1e-12) at every level."""
    if level not in dk.simd_levels():
        pytest.skip(f"this processor has no {level}")
    done = run_python(STREAMED, DIFFKIN_SIMD=level, DIFFKIN_STREAM_BYTES="0")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["streamed", level]


@pytest.mark.parametrize("text", ["8M", "-1", "+5", " 5", "\t5", "1e6", "99999999999999999999999"])
def test_a_stream_threshold_it_cannot_read_is_an_error(text: str) -> None:
    done = run_python(
        "import diffkin, numpy\n"
        "try:\n    diffkin.load('ur5').jacobian(numpy.zeros((40, 6)))\n"
        "except diffkin.DiffkinError as e:\n    print(e.code, e)\n",
        DIFFKIN_STREAM_BYTES=text,
    )
    assert (
        done.stdout.strip() == f'out_of_range DIFFKIN_STREAM_BYTES: expected a whole number of bytes, got "{text}"'
    ), done.stdout + done.stderr
