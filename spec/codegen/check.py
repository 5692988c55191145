"""Checks generated code, compiled and run in each language's own toolchain, against
the peers' values in spec/vectors.

    .venv/bin/python spec/codegen/check.py [--all] [--lang c,cpp,java,octave,wolfram]

For each robot (by default one of each form, listed in CI_GROUPS; with --all every group of
every vector file), diffkin.symbolic.codegen writes the pose and each Jacobian (space,
body and hybrid; hybrid in order vw too, and with kept parameters for the planar 2R) in
every language, into build/codegen/LANG. One program per language evaluates every file
at every case's q: gcc (C99), g++ (C++17, Eigen), javac and java, octave-cli, and
Mathics3 (`mathics -q -f`, whose exit status says nothing of syntax errors, so any line
it prints that is not a result fails the check). Every entry must be within 1e-12 of the
stored value. Prints 'codegen-LANG: N passed, N failed' for each language and exits
non-zero on any failure.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field
from fractions import Fraction

import diffkin.symbolic as ds
from diffkin.symbolic.codegen import generate, wolfram_number

ROOT = pathlib.Path(__file__).resolve().parents[2]
VECTORS = ROOT / "spec" / "vectors"
BUILD = ROOT / "build" / "codegen"
TOLERANCE = 1e-12
LANGUAGES = ("c", "cpp", "java", "octave", "wolfram")
CI_GROUPS = {
    "PUMA 560, tilted base and angled tool": "DH standard, base and tool, degrees",
    "Franka Emika Panda": "DH modified, tool",
    "PoE space form: revolute, prismatic and screw joints": "PoE space, base and tool",
    "PoE body form: revolute, prismatic and screw joints": "PoE body",
    "ur5 (URDF)": "URDF",
    "DH standard with mimic joints": "mimic, DH",
    "mimic arm (URDF)": "mimic, URDF",
    "DH modified with a follower before a prismatic joint": "mimic, variable types other than the chain's",
    "panda (URDF), panda_link0 to panda_rightfinger": "off-chain leader, URDF",
}
"""The groups checked without --all: one robot of each form."""


@dataclass
class Job:
    """One generated file: a robot, a frame and an order, and the cases it is run at."""

    name: str
    robot: ds.SymbolicRobot
    frame: str
    order: str
    cases: list[dict]
    parameters: dict[str, float] = field(default_factory=dict)

    def expected(self, case: dict, quantity: str) -> list[float]:
        """The stored T or Jacobian of a case, row-major, in this job's order."""
        rows = case["T"] if quantity == "T" else case[f"J_{self.frame}"]
        if quantity == "J" and self.order == "vw":
            rows = rows[3:] + rows[:3]
        return [x for row in rows for x in row]


def jobs(everything: bool) -> list[Job]:
    """A job per frame of each chosen group, the hybrid frame in order vw for the first,
    and the planar 2R with its link lengths kept as parameters."""
    out: list[Job] = []
    for path in sorted(VECTORS.glob("*.json")):
        for g in json.loads(path.read_text())["groups"]:
            name = g["model"].get("name", "")
            if not everything and name not in CI_GROUPS:
                continue
            robot = ds.load(g["model"], base_dir=path.parent)
            stem = f"r{len({job.robot for job in out}) + 1}"
            out += [Job(f"{stem}_{frame}", robot, frame, "wv", g["cases"]) for frame in ds.FRAMES]
            if path.stem == "planar2r" and "dh" in g["model"]:
                kept = ds.load(g["model"], keep={"l1": "dh.joints[0].a", "l2": "dh.joints[1].a"})
                out.append(Job("planar_kept", kept, "hybrid", "wv", g["cases"], {"l1": 1.0, "l2": 0.8}))
    out.append(Job("r1_vw", out[0].robot, "hybrid", "vw", out[0].cases))
    return out


def java_class(job: Job) -> str:
    return "".join(part.capitalize() for part in job.name.split("_"))


def file_name(job: Job, lang: str) -> str:
    return {
        "c": f"{job.name}.c",
        "cpp": f"{job.name}.hpp",
        "java": f"{java_class(job)}.java",
        "octave": f"{job.name}.m",
        "wolfram": f"{job.name}.wl",
    }[lang]


def function_name(job: Job, lang: str) -> str:
    return java_class(job) if lang == "java" else job.name


def c_array(values: list[float]) -> str:
    return "{" + ", ".join(repr(float(x)) for x in values) + "}"


def harness_c(jobs_: list[Job]) -> str:
    lines = ["#include <stdio.h>"]
    for job in jobs_:
        n, extra = job.robot.dof, "".join(", double" for _ in job.parameters)
        lines += [
            f"void {job.name}_fk(const double q[{n}]{extra}, double T[16]);",
            f"void {job.name}_jacobian_{job.frame}(const double q[{n}]{extra}, double J[{6 * n}]);",
        ]
    lines += [
        "static void print(const char* job, int k, const char* what, const double* x, int count) {",
        '  printf("%s %d %s", job, k, what);',
        '  for (int i = 0; i < count; ++i) printf(" %.17g", x[i]);',
        '  printf("\\n");',
        "}",
        "int main(void) {",
        "  double T[16], J[6 * 64];",
    ]
    for job in jobs_:
        args = "".join(f", {v!r}" for v in job.parameters.values())
        for k, case in enumerate(job.cases):
            lines += [
                f"  {{ const double q[] = {c_array(case['q'])};",
                f'    {job.name}_fk(q{args}, T); print("{job.name}", {k}, "T", T, 16);',
                f'    {job.name}_jacobian_{job.frame}(q{args}, J); print("{job.name}", {k}, "J", J, '
                f"{6 * job.robot.dof}); }}",
            ]
    return "\n".join(lines + ["  return 0;", "}", ""])


def harness_cpp(jobs_: list[Job]) -> str:
    lines = ["#include <cstdio>", "#include <Eigen/Core>"] + [f'#include "{job.name}.hpp"' for job in jobs_]
    lines += [
        "template <class M> void print(const char* job, int k, const char* what, const M& x) {",
        '  std::printf("%s %d %s", job, k, what);',
        '  for (int r = 0; r < x.rows(); ++r) for (int c = 0; c < x.cols(); ++c) std::printf(" %.17g", x(r, c));',
        '  std::printf("\\n");',
        "}",
        "int main() {",
    ]
    for job in jobs_:
        n = job.robot.dof
        args = "".join(f", {v!r}" for v in job.parameters.values())
        for k, case in enumerate(job.cases):
            lines += [
                f"  {{ Eigen::Matrix<double, {n}, 1> q; q << {', '.join(repr(float(x)) for x in case['q'])};",
                "    Eigen::Matrix4d T;",
                f"    Eigen::Matrix<double, 6, {n}> J;",
                f'    {job.name}::fk(q{args}, T); print("{job.name}", {k}, "T", T);',
                f'    {job.name}::jacobian_{job.frame}(q{args}, J); print("{job.name}", {k}, "J", J); }}',
            ]
    return "\n".join(lines + ["  return 0;", "}", ""])


def harness_java(jobs_: list[Job]) -> str:
    lines = [
        "public final class Harness {",
        "  static void print(String job, int k, String what, double[] x) {",
        '    StringBuilder out = new StringBuilder(job + " " + k + " " + what);',
        "    for (double v : x) out.append(' ').append(Double.toString(v));",
        "    System.out.println(out);",
        "  }",
        "  public static void main(String[] args) {",
    ]
    for job in jobs_:
        cls, n = java_class(job), job.robot.dof
        params = "".join(f", {v!r}" for v in job.parameters.values())
        method = "jacobian" + job.frame.capitalize()
        for k, case in enumerate(job.cases):
            lines += [
                f"    {{ double[] q = {c_array(case['q'])}; double[] T = new double[16]; "
                f"double[] J = new double[{6 * n}];",
                f'      {cls}.fk(q{params}, T); print("{job.name}", {k}, "T", T);',
                f'      {cls}.{method}(q{params}, J); print("{job.name}", {k}, "J", J); }}',
            ]
    return "\n".join(lines + ["  }", "}", ""])


def harness_octave(jobs_: list[Job]) -> str:
    lines = [
        "1;",
        "function show(job, k, what, x)",
        "  printf('%s %d %s%s\\n', job, k, what, sprintf(' %.17g', x.'));",
        "end",
    ]
    for job in jobs_:
        params = "".join(f", {v!r}" for v in job.parameters.values())
        for k, case in enumerate(job.cases):
            q = "[" + ", ".join(repr(float(x)) for x in case["q"]) + "]"
            lines += [
                f"[J, T] = {job.name}({q}{params});",
                f"show('{job.name}', {k}, 'T', T);",
                f"show('{job.name}', {k}, 'J', J);",
            ]
    return "\n".join(lines + [""])


def wolfram_base(job: Job) -> str:
    parts = job.name.split("_")
    return parts[0] + "".join(p.capitalize() for p in parts[1:])


def harness_wolfram(jobs_: list[Job], folder: pathlib.Path) -> str:
    lines = ['show[job_, k_, what_, x_] := Print[job, " ", k, " ", what, " ", ToString[Flatten[x], InputForm]];']
    for job in jobs_:
        base = wolfram_base(job)
        params = "".join(f", {wolfram_number(v)}" for v in job.parameters.values())
        lines.append(f'Get["{folder / file_name(job, "wolfram")}"];')
        for k, case in enumerate(job.cases):
            q = "{" + ", ".join(wolfram_number(x) for x in case["q"]) + "}"
            lines += [
                f'show["{job.name}", {k}, "T", {base}FK[{q}{params}]];',
                f'show["{job.name}", {k}, "J", {base}Jacobian{job.frame.capitalize()}[{q}{params}]];',
            ]
    return "\n".join(lines + [""])


def run(command: list[str], cwd: pathlib.Path) -> subprocess.CompletedProcess[str]:
    """Runs a toolchain command; a missing tool is a failure, with its name."""
    if shutil.which(command[0]) is None and not pathlib.Path(command[0]).exists():
        raise RuntimeError(f"{command[0]} is not installed (scripts/setup symbolic installs it)")
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=900)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {done.returncode}:\n{done.stdout[-3000:]}{done.stderr[-3000:]}")
    return done


def evaluate(lang: str, jobs_: list[Job], folder: pathlib.Path) -> str:
    """Writes the harness of one language, builds and runs it, and returns its output."""
    eigen = "/usr/include/eigen3"
    if lang == "c":
        (folder / "harness.c").write_text(harness_c(jobs_))
        sources = ["harness.c"] + [file_name(job, "c") for job in jobs_]
        run(["gcc", "-std=c99", "-O1", "-Wall", "-Werror", "-o", "harness", *sources, "-lm"], folder)
        return run([str(folder / "harness")], folder).stdout
    if lang == "cpp":
        (folder / "harness.cpp").write_text(harness_cpp(jobs_))
        run(
            ["g++", "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror", "-I", eigen, "-o", "harness", "harness.cpp"],
            folder,
        )
        return run([str(folder / "harness")], folder).stdout
    if lang == "java":
        (folder / "Harness.java").write_text(harness_java(jobs_))
        run(
            [
                "javac",
                "-Xlint:all",
                "-Werror",
                "-d",
                "classes",
                "Harness.java",
                *(file_name(job, "java") for job in jobs_),
            ],
            folder,
        )
        return run(["java", "-cp", "classes", "Harness"], folder).stdout
    if lang == "octave":
        (folder / "harness.m").write_text(harness_octave(jobs_))
        return run(["octave-cli", "--no-gui", "--norc", "--quiet", "harness.m"], folder).stdout
    (folder / "harness.wl").write_text(harness_wolfram(jobs_, folder))
    mathics = pathlib.Path(sys.executable).with_name("mathics")
    return run([str(mathics), "-q", "-f", "harness.wl"], folder).stdout


def number(token: str) -> float:
    """A printed number: C's %.17g, Java's Double.toString, Octave's, or the Wolfram
    Language's InputForm (2.5*^-17, exact 17/40)."""
    token = token.replace("*^", "e")
    return float(Fraction(token)) if "/" in token else float(token)


def compare(lang: str, jobs_: list[Job], output: str) -> tuple[int, list[str]]:
    """The number of results that match and the failures, one line each."""
    by_name = {job.name: job for job in jobs_}
    seen: set[tuple[str, int, str]] = set()
    passed, failures = 0, []
    for line in output.splitlines():
        parts = line.replace("{", " ").replace("}", " ").replace(",", " ").split()
        if len(parts) < 4 or parts[0] not in by_name or parts[2] not in ("T", "J"):
            failures.append(f"{lang}: unexpected output: {line[:300]}")
            continue
        job, k, quantity = by_name[parts[0]], int(parts[1]), parts[2]
        case = job.cases[k]
        seen.add((job.name, k, quantity))
        expected = job.expected(case, quantity)
        try:
            got = [number(t) for t in parts[3:]]
        except ValueError:
            failures.append(f"{lang}: {job.name} {case['id']} {quantity}: unreadable {line[:300]}")
            continue
        error = (
            max((abs(a - b) for a, b in zip(got, expected)), default=0.0) if len(got) == len(expected) else float("inf")
        )
        if error <= TOLERANCE:
            passed += 1
        else:
            failures.append(
                f"{lang}: {file_name(job, lang)} at {case['id']}: {quantity} differs from the vectors by "
                f"{error:.3g} ({len(got)} of {len(expected)} entries)"
            )
    for job in jobs_:
        for k, case in enumerate(job.cases):
            for quantity in ("T", "J"):
                if (job.name, k, quantity) not in seen:
                    failures.append(f"{lang}: {file_name(job, lang)} at {case['id']}: no {quantity} printed")
    return passed, failures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--all", action="store_true", help="every group of every vector file")
    parser.add_argument("--lang", default=",".join(LANGUAGES), help="comma-separated languages")
    args = parser.parse_args()
    languages = [lang for lang in args.lang.split(",") if lang]
    unknown = set(languages) - set(LANGUAGES)
    if unknown:
        parser.error(f"unknown languages {sorted(unknown)}; expected {', '.join(LANGUAGES)}")
    started = time.perf_counter()
    all_jobs = jobs(args.all)
    status = 0
    for lang in languages:
        folder = BUILD / lang
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        for job in all_jobs:
            (folder / file_name(job, lang)).write_text(
                generate(job.robot, lang, job.frame, job.order, name=function_name(job, lang))
            )
        try:
            passed, failures = compare(lang, all_jobs, evaluate(lang, all_jobs, folder))
        except (RuntimeError, subprocess.TimeoutExpired) as error:
            passed, failures = 0, [f"{lang}: {error}"]
        for failure in failures:
            print(f"FAIL {failure}")
        print(
            f"codegen-{lang}: {passed} passed, {len(failures)} failed "
            f"({len(all_jobs)} files, {time.perf_counter() - started:.0f} s so far)"
        )
        status = status or (1 if failures or passed == 0 else 0)
    return status


if __name__ == "__main__":
    sys.exit(main())
