"""diffkin.symbolic: exact pose and Jacobians, LaTeX, generated code, and the commands.

Expected values come from the peers' vectors (spec/vectors), from the lesson's closed
forms for the planar 2R arm, and from the lesson's own route to the space Jacobian,
[V_s] = T' T^-1 with T' from SymPy's derivative of T, which the derivation under test
does not take (it reads each column off the joint's axis).
"""

from __future__ import annotations

import functools
import json
import os
import pathlib
import re
import subprocess
import sys
import tomllib

import diffkin as dk
import diffkin.symbolic as ds
import numpy as np
import pytest
import symengine as se
import sympy as sp
from conftest import MODELS, REPO, SPEC, conformance_runner
from diffkin.symbolic import _exact
from diffkin.symbolic._chain import read_chain
from diffkin.symbolic.codegen import LANGUAGES, fold_constants, generate, wolfram_number

VECTORS = sorted((SPEC / "vectors").glob("*.json"))
DIFFKIN = pathlib.Path(sys.executable).with_name("diffkin")


# Groups whose derivation takes minutes and gigabytes (Tiago Pro's fingertip: 184 s and 13.7 GB
# on two cores), run by make test-symbolic (DIFFKIN_SYMBOLIC_ALL=1) rather than by make test.
SLOW_GROUPS = {"joints-6"}


def groups() -> list:
    everything = os.environ.get("DIFFKIN_SYMBOLIC_ALL") == "1"
    return [
        pytest.param(path, group, id=f"{path.stem}-{k}")
        for path in VECTORS
        for k, group in enumerate(json.loads(path.read_text())["groups"])
        if everything or f"{path.stem}-{k}" not in SLOW_GROUPS
    ]


@functools.cache
def compiled(arm: ds.SymbolicRobot, frame: str | None, order: str) -> tuple[se.Lambdify, int, int]:
    """SymEngine's numeric function of the expressions, made once per robot, frame and order."""
    matrix = arm.expressions(frame, order)
    return se.Lambdify(list(arm._derivation.q), list(matrix)), matrix.rows, matrix.cols


def evaluate(arm: ds.SymbolicRobot, frame: str | None, q, order: str = "wv") -> np.ndarray:
    """The expressions at q, by SymEngine's numeric evaluation."""
    function, rows, cols = compiled(arm, frame, order)
    return np.asarray(function(np.asarray(q, dtype=float)), dtype=float).reshape(rows, cols)


@pytest.mark.parametrize("path, group", groups())
def test_symbolic_kinematics_equal_the_peers_vectors(path: pathlib.Path, group: dict) -> None:
    arm = ds.load(group["model"], base_dir=path.parent)
    for case in group["cases"]:
        assert np.abs(evaluate(arm, None, case["q"]) - case["T"]).max() <= 1e-12, case["id"]
        for frame in ds.FRAMES:
            expected = np.array(case[f"J_{frame}"])
            assert np.abs(evaluate(arm, frame, case["q"]) - expected).max() <= 1e-12, (case["id"], frame)
        swapped = np.vstack([expected[3:], expected[:3]])
        assert np.abs(evaluate(arm, "hybrid", case["q"], "vw") - swapped).max() <= 1e-12


def space_jacobian_by_derivatives(arm: ds.SymbolicRobot) -> se.Lambdify:
    """The lesson's route as a function of q: column k = vee(dT/dq_k T^-1), from the
    derivative of T (SymEngine's, for speed)."""
    T = arm.expressions(None)
    R, p = T[:3, :3], T[:3, 3]
    R_t = R.T
    T_inv = se.DenseMatrix(
        4,
        4,
        [
            *(list(R_t[0, :]) + [-(R_t[0, :] * p)[0]]),
            *(list(R_t[1, :]) + [-(R_t[1, :] * p)[0]]),
            *(list(R_t[2, :]) + [-(R_t[2, :] * p)[0]]),
            0,
            0,
            0,
            1,
        ],
    )
    entries = []
    for q in arm._derivation.q:
        X = T.diff(q) * T_inv
        entries.append([X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3]])
    return se.Lambdify(list(arm._derivation.q), [entries[k][r] for r in range(6) for k in range(arm.dof)])


@pytest.mark.parametrize("name", ["planar2r", "stanford", "ur5", "mimic"])
def test_space_jacobian_is_the_derivative_route(name: str) -> None:
    if name == "mimic":
        model = json.loads((SPEC / "vectors" / "joints.json").read_text())["groups"][2]["model"]
        arm = ds.load(model)
    else:
        arm = ds.load(name)
    by_derivatives = space_jacobian_by_derivatives(arm)
    rng = np.random.default_rng(7)
    for _ in range(3):
        q = rng.uniform(-2, 2, arm.dof)
        expected = np.asarray(by_derivatives(q), dtype=float).reshape(6, arm.dof)
        assert np.abs(evaluate(arm, "space", q) - expected).max() <= 1e-12


def exact_home(arm: ds.SymbolicRobot) -> sp.Matrix:
    return arm.fk().subs({q: 0 for q in arm.q})


def rational_matrix(rows) -> sp.Matrix:
    """The peers' values as the short decimals they round to (12 digits), exactly."""
    return sp.Matrix([[sp.Rational(repr(round(x, 12))) for x in row] for row in rows])


def test_quarter_turns_in_radians_are_exact() -> None:
    """The Panda's alpha = +-1.5707963267948966 are pi/2 exactly, as kernel::turn takes them:
    T(0) is the peers' home pose as exact decimals, and no float is left anywhere."""
    panda = ds.load("panda")
    home = json.loads((SPEC / "vectors" / "panda.json").read_text())["groups"][0]["cases"]
    case = next(c for c in home if "zero" in c["flags"])
    assert exact_home(panda) == rational_matrix(case["T"])
    assert not panda.fk().atoms(sp.Float) and not panda.jacobian("body").atoms(sp.Float)


def test_degrees_are_exact_multiples_of_pi() -> None:
    puma = ds.load("puma560")
    T = puma.fk()
    assert not T.atoms(sp.Float)
    assert all(entry.is_Rational for entry in exact_home(puma))
    model = json.loads((SPEC / "vectors" / "joints.json").read_text())["groups"][2]["model"]
    arm = ds.load(model)  # theta 10 deg, a mimic offset of 20 deg, theta 30 deg, alpha +-90 deg
    assert not arm.fk().atoms(sp.Float) and not arm.jacobian("hybrid").atoms(sp.Float)
    home = json.loads((SPEC / "vectors" / "joints.json").read_text())["groups"][2]["cases"][6]
    assert "zero" in home["flags"]
    expected = sp.nsimplify(home["T"][0][0], tolerance=1e-12)  # 0.3000000000000001: 3/10
    assert sp.simplify(exact_home(arm)[0, 0] - expected) == 0


def test_angles_off_a_quarter_turn_stay_as_written() -> None:
    """The UR5 URDF's 1.57079632679 is 5e-12 from pi/2: the core does not snap it, nor does
    the derivation, so cos(157079632679/100000000000) stays."""
    arm = ds.load(SPEC / "vectors" / "urdf" / "ur5.urdf", base="base_link", tip="tool0")
    assert arm.fk().has(sp.cos(sp.Rational("1.57079632679")))
    assert _exact.snapped(1.5707963267948966) == se.pi / 2
    assert _exact.snapped(-3.141592653589793) == -se.pi
    assert _exact.snapped(np.pi / 2 + 1e-14) is None
    assert _exact.rational(0.425) == se.Integer(17) / 40


def test_unit_axes_stay_exact() -> None:
    root_half = float(np.sqrt(0.5))
    assert _exact.unit([se.Integer(0), se.Rational(3, 5), se.Rational(4, 5)]) == [
        0,
        se.Rational(3, 5),
        se.Rational(4, 5),
    ]
    assert _exact.unit([_exact.rational(root_half)] * 2 + [se.Integer(0)]) == [se.sqrt(2) / 2, se.sqrt(2) / 2, 0]
    assert _exact.unit([se.Integer(1), se.Integer(1), se.Integer(0)]) == [1 / se.sqrt(2), 1 / se.sqrt(2), 0]


def lesson_arm() -> ds.SymbolicRobot:
    return ds.load("planar2r", keep={"l1": "dh.joints[0].a", "l2": "dh.joints[1].a"})


def test_kept_parameters_give_the_lessons_planar_jacobian() -> None:
    """Section 7 of the lesson: rows (omega_z, v_x, v_y) of the hybrid Jacobian."""
    arm = lesson_arm()
    l1, l2 = arm.parameters["l1"], arm.parameters["l2"]
    q1, q2 = arm.q
    expected = sp.Matrix(
        [
            [1, 1],
            [-l1 * sp.sin(q1) - l2 * sp.sin(q1 + q2), -l2 * sp.sin(q1 + q2)],
            [l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2), l2 * sp.cos(q1 + q2)],
        ]
    )
    J = arm.jacobian("hybrid", simplify=True)
    assert J[[2, 3, 4], :] == expected
    assert (J[[0, 1, 5], :]).is_zero_matrix
    latex = arm.latex("hybrid", simplify=True)
    assert latex.startswith(r"J_{\mathrm{hybrid}}(q) = \begin{bmatrix}")
    assert r"- l_{1} \sin{\left(q_{1} \right)} - l_{2} \sin{\left(q_{1} + q_{2} \right)}" in latex


def test_the_docs_show_what_derive_prints() -> None:
    """docs/symbolic.md's LaTeX of the planar 2R is the current output, not a copy gone stale."""
    page = (REPO / "docs" / "symbolic.md").read_text()
    blocks = re.findall(r"```latex\n(.*?)\n```", page, re.S)
    arm = lesson_arm()
    assert blocks == [
        arm.latex(None, simplify=True),
        arm.latex("hybrid", simplify=True),
        arm.latex("space", simplify=True),
    ]


def test_kept_parameters_of_poe_and_urdf_models() -> None:
    poe = ds.load(
        {
            "poe": {
                "form": "space",
                "screws": [[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1.0, 0]],
                "M": [[1, 0, 0, 1.8], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
            }
        },
        keep={"L": "poe.M[0][3]"},
    )
    assert poe.fk()[0, 3].has(poe.parameters["L"])
    ur5 = ds.load(
        SPEC / "vectors" / "urdf" / "ur5.urdf",
        base="base_link",
        tip="tool0",
        keep={"d1": "urdf.joints[shoulder_pan_joint].origin.xyz[2]"},
    )
    assert ur5.fk()[2, 3].has(ur5.parameters["d1"])


def test_bad_input_gets_the_loaders_codes() -> None:
    with pytest.raises(dk.DiffkinError) as e:
        ds.load("planar2r", keep={"l9": "dh.joints[5].a"})
    assert e.value.code == "unknown_field" and "dh.joints[5].a" in str(e.value)
    with pytest.raises(dk.DiffkinError) as e:
        ds.load("planar2r", keep={"q1": "dh.joints[0].a"})
    assert e.value.code == "wrong_type"
    with pytest.raises(dk.DiffkinError) as e:
        ds.load({"poe": {"form": "space", "screws": [[0, 0, 2, 0, 0, 0]], "M": np.eye(4).tolist()}})
    assert e.value.code == "bad_screw_axis"
    with pytest.raises(dk.DiffkinError) as e:
        ds.load("no_such_robot")
    assert e.value.code == "io_error"
    arm = ds.load("planar2r")
    with pytest.raises(dk.DiffkinError) as e:
        arm.jacobian("world")
    assert e.value.code == "unknown_frame"
    with pytest.raises(dk.DiffkinError) as e:
        generate(arm, "java", name="not a class")
    assert e.value.code == "wrong_type"


# Two robots with an off-chain leader "finger" (spec/CONVENTIONS.md §6.5), each with a follower
# before an independent joint, so that the variables are (finger, a). DH: a planar 2R arm whose
# first joint follows finger as finger / 2 + 1/10. PoE: a slide along x that follows finger as
# -finger + 1/100, a turn about z, then a slide along y that follows finger as 2 finger.
OFF_CHAIN_DH = {
    "dh": {
        "convention": "standard",
        "joints": [
            {
                "type": "revolute",
                "a": 1.0,
                "alpha": 0.0,
                "d": 0.0,
                "theta": 0.0,
                "name": "b",
                "mimic": {"joint": "finger", "multiplier": 0.5, "offset": 0.1},
            },
            {"type": "revolute", "a": 0.8, "alpha": 0.0, "d": 0.0, "theta": 0.0, "name": "a"},
        ],
        "off_chain": [{"name": "finger", "type": "revolute", "limits": [-1.0, 1.0]}],
    }
}
OFF_CHAIN_POE = {
    "poe": {
        "form": "space",
        "screws": [[0, 0, 0, 1, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 1, 0]],
        "M": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]],
        "joints": [
            {"name": "f1", "mimic": {"joint": "finger", "multiplier": -1.0, "offset": 0.01}},
            {"name": "a"},
            {"name": "f2", "mimic": {"joint": "finger", "multiplier": 2.0}},
        ],
        "off_chain": [{"name": "finger", "type": "prismatic", "limits": [0.0, 0.04]}],
    }
}


def off_chain_closed_form(form: str, q) -> tuple[np.ndarray, np.ndarray]:
    """T and J_hybrid of OFF_CHAIN_DH or OFF_CHAIN_POE at q = (finger, a), by hand."""
    s, t = q
    if form == "dh":  # Rz(x) Tx(1) Rz(t) Tx(0.8), x = s / 2 + 1/10
        x = s / 2 + 0.1
        angle, p = x + t, [np.cos(x) + 0.8 * np.cos(x + t), np.sin(x) + 0.8 * np.sin(x + t), 0.0]
        J = np.array(
            [[0, 0], [0, 0], [0.5, 1], [-0.5 * p[1], -0.8 * np.sin(x + t)], [0.5 * p[0], 0.8 * np.cos(x + t)], [0, 0]]
        )
    else:  # Tx(x1) Rz(t) Ty(x3) Tz(0.5), x1 = 1/100 - s, x3 = 2 s
        x1, x3 = 0.01 - s, 2 * s
        angle, p = t, [x1 - x3 * np.sin(t), x3 * np.cos(t), 0.5]
        J = np.array(
            [[0, 0], [0, 0], [0, 1], [-1 - 2 * np.sin(t), -x3 * np.cos(t)], [2 * np.cos(t), -x3 * np.sin(t)], [0, 0]]
        )
    T = np.eye(4)
    T[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    T[:3, 3] = p
    return T, J


@pytest.mark.parametrize("form", ["dh", "poe"])
def test_an_off_chain_leader_is_a_variable_at_its_first_followers_place(form: str) -> None:
    model = OFF_CHAIN_DH if form == "dh" else OFF_CHAIN_POE
    arm = ds.load(model)
    assert arm.variable_names == ["finger", "a"] and arm.dof == 2
    assert arm.variable_types == ["revolute" if form == "dh" else "prismatic", "revolute"]
    for q in ([0.3, -0.7], [-0.02, 1.9]):
        T, J = off_chain_closed_form(form, q)
        assert np.abs(evaluate(arm, None, q) - T).max() <= 1e-12
        assert np.abs(evaluate(arm, "hybrid", q) - J).max() <= 1e-12
    by_derivatives = space_jacobian_by_derivatives(arm)
    q = [0.4, -1.1]
    assert np.abs(evaluate(arm, "space", q) - np.asarray(by_derivatives(q), dtype=float).reshape(6, 2)).max() <= 1e-12
    assert "q: the 2 joint variables q1, q2 (finger, a)" in generate(arm, "c", name="arm")


def test_the_chain_reads_off_chain_leaders_of_a_urdf_in_the_variables_order() -> None:
    """The Panda's right finger: the seven arm joints, then panda_finger_joint1, which is off
    the chain (spec/CONVENTIONS.md §6.5); Tiago Pro's fingertip: two followers of one leader."""
    panda = read_chain(
        {"urdf": {"path": "panda.urdf", "base": "panda_link0", "tip": "panda_rightfinger"}},
        "panda",
        str(SPEC / "vectors" / "urdf"),
        None,
    )
    assert [v.name for v in panda.variables] == [f"panda_joint{k}" for k in range(1, 8)] + ["panda_finger_joint1"]
    assert panda.variables[-1].type == "prismatic" and panda.variables[-1].chain_index is None
    assert [j.leader for j in panda.joints][-1] == "panda_finger_joint1"
    tiago = read_chain(
        {"urdf": {"path": "tiago_pro.urdf", "base": "base_footprint", "tip": "gripper_left_fingertip_left_link"}},
        "tiago",
        str(SPEC / "vectors" / "urdf"),
        None,
    )
    assert [v.name for v in tiago.variables][-1] == "gripper_left_finger_joint" and len(tiago.variables) == 9
    assert [j.leader for j in tiago.joints].count("gripper_left_finger_joint") == 2


def test_the_chain_rejects_off_chain_leaders_with_the_loaders_codes(tmp_path: pathlib.Path) -> None:
    """Every case of spec/vectors/invalid/off_chain.json, read by the symbolic chain itself."""
    corpus = json.loads((SPEC / "vectors" / "invalid" / "off_chain.json").read_text())
    assert len(corpus["cases"]) == corpus["number_of_cases"]
    for case in corpus["cases"]:
        if "urdf" in case:
            (tmp_path / "robot.urdf").write_text(case["urdf"])
            model = {"urdf": {"path": "robot.urdf", "base": case["base"], "tip": case["tip"]}}
        else:
            model = case["input"]
        with pytest.raises(dk.DiffkinError) as e:
            read_chain(model, "<model>", str(tmp_path), None)
        assert e.value.code == case["expected_error"], (case["id"], str(e.value))
        assert str(e.value).startswith("<model>: "), case["id"]


def test_a_robot_made_in_code_derives_from_its_export() -> None:
    robot = dk.Robot.from_dh([(1.0, 0.0, 0.0, 0.0), (0.8, 0.0, 0.0, 0.0)])
    arm = ds.load(robot)
    q = [0.5, -0.3]
    assert np.abs(evaluate(arm, "hybrid", q) - robot.jacobian(np.array(q), "hybrid")).max() <= 1e-12


def test_constants_fold_into_correctly_rounded_doubles() -> None:
    x = se.Symbol("x")
    folded = fold_constants(se.cos(se.Rational(3, 10)) * x + se.sqrt(2) + x**2 + se.Rational(17, 40))
    numbers = [float(a) for a in sp.sympify(folded).atoms(sp.Float)]
    assert np.cos(0.3) in numbers and np.sqrt(2) + 0.425 in numbers
    assert sp.sympify(folded).has(sp.Symbol("x") ** 2)


def test_generated_numbers_are_never_integer_division_or_e_notation_in_wolfram() -> None:
    """Java's 1/20000 is 0 and the Wolfram Language reads 6.1e-17 as 6.1 E - 17."""
    arm = ds.load(
        {
            "dh": {
                "convention": "standard",
                "joints": [
                    {"type": "revolute", "a": 0.00005, "alpha": 0.3, "d": 0.0, "theta": 0.0},
                    {"type": "revolute", "a": 1e-17, "alpha": 0.0, "d": 0.0, "theta": 0.0},
                ],
            }
        }
    )
    for lang in ("c", "cpp", "java", "octave"):
        text = generate(arm, lang, name="Arm")
        body = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith(("//", "%", "*", "/*")))
        assert not re.search(r"(?<![\w.])\d+/\d+", body), lang
        assert "5e-05" in body, lang
    wolfram = generate(arm, "wolfram", name="arm")
    code = "\n".join(line for line in wolfram.splitlines() if not line.startswith("(*"))
    assert not re.search(r"\de[-+]?\d", code)
    assert "1/20000" in code  # exact rationals stay exact there
    assert wolfram_number(6.1e-17) == "6.1`*^-17" and wolfram_number(0.5) == "0.5`"


@pytest.mark.parametrize("lang", LANGUAGES)
def test_generated_code_names_its_parameters(lang: str) -> None:
    text = generate(lesson_arm(), lang, "hybrid", name="Planar")
    assert {
        "c": "double l1, double l2",
        "cpp": "double l1, double l2",
        "java": "double l1, double l2",
        "octave": "(q, l1, l2)",
        "wolfram": "l1_?NumericQ, l2_?NumericQ",
    }[lang] in text


def test_the_extra_is_in_the_development_requirements() -> None:
    extra = tomllib.loads((REPO / "python" / "pyproject.toml").read_text())["project"]["optional-dependencies"][
        "symbolic"
    ]
    requirements = (REPO / "python" / "requirements-dev.txt").read_text().split()
    assert set(extra) <= set(requirements)


def run_diffkin(*args: str, cwd: pathlib.Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(DIFFKIN), *args], capture_output=True, text=True, timeout=300, cwd=cwd)


def test_the_codegen_and_derive_commands(tmp_path: pathlib.Path) -> None:
    run = run_diffkin("codegen", "planar2r", "--lang", "java", "-o", "Planar.java", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "public final class Planar {" in (tmp_path / "Planar.java").read_text()
    run = run_diffkin(
        "codegen", str(MODELS / "ur5.json"), "--lang", "octave", "--frame", "body", "-o", "ur5_body.m", cwd=tmp_path
    )
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "ur5_body.m").read_text().startswith("function [J_body, T] = ur5_body(q)")
    run = run_diffkin(
        "derive",
        "planar2r",
        "--latex",
        "--simplify",
        "--frame",
        "hybrid",
        "--keep",
        "l1=dh.joints[0].a",
        "--keep",
        "l2=dh.joints[1].a",
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert r"l_{1} \cos{\left(q_{1} \right)} + l_{2} \cos{\left(q_{1} + q_{2} \right)}" in run.stdout
    for args, code in (
        (["derive", "planar2r", "--keep", "l9=dh.joints[4].a"], "[unknown_field]"),
        (["codegen", "missing.json", "--lang", "c"], "[io_error]"),
    ):
        run = run_diffkin(*args, cwd=tmp_path)
        assert run.returncode == 1 and code in run.stderr and "Traceback" not in run.stderr
    run = run_diffkin("derive", "planar2r", "--keep", "l1", cwd=tmp_path)
    assert run.returncode == 2 and "NAME=PATH" in run.stderr


def mathics_lines(folder: pathlib.Path, program: list[str], count: int) -> list[str]:
    """The lines Mathics3 prints running program, which must be count lines: anything else
    is a message."""
    (folder / "program.wl").write_text("\n".join(program) + "\n")
    run = subprocess.run(
        [str(pathlib.Path(sys.executable).with_name("mathics")), "-q", "-f", "program.wl"],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=folder,
    )
    lines = run.stdout.splitlines()
    assert len(lines) == count, run.stdout + run.stderr
    return lines


def test_the_wolfram_package_routes_agree(tmp_path: pathlib.Path) -> None:
    """wolfram/Diffkin.wl: J_space factored (Ad of each joint's twist) equals J_space with
    every dT/dq_k T^-1 multiplied out, for a DH arm with a prismatic joint and a PoE arm
    with mimic-free screw joints; and the errata's planar 2R values (docs/errata.md)."""
    wl = conformance_runner("wolfram")  # the runner's JSON-to-Wolfram conversion

    stanford = json.loads((MODELS / "stanford.json").read_text())
    book = json.loads((SPEC / "vectors" / "modern_robotics.json").read_text())["groups"][0]["model"]
    program = [f'Get["{REPO / "wolfram" / "Diffkin.wl"}"];']
    for k, (model, q) in enumerate(((stanford, [0.3, -0.5, 0.7, 0.2, 0.9, -0.4]), (book, [0.2, 1.1, 0.1, 1.2]))):
        program += [
            f"robot{k} = DiffkinRobot[{wl.wolfram(model)}];",
            f'Print["{k} ", ToString[N[Max[Abs[DiffkinSpaceJacobianByProducts[robot{k}, {wl.wolfram(q)}] - '
            f'DiffkinJacobian[robot{k}, {wl.wolfram(q)}, "space"]]]], InputForm]];',
        ]
    planar = json.loads((MODELS / "planar2r.json").read_text())
    program += [
        f"planar = DiffkinRobot[{wl.wolfram(planar)}];",
        'Print["hybrid ", ToString[N[DiffkinJacobian[planar, {0.5`, -0.3`}, "hybrid"][[4 ;; 5]]], InputForm]];',
    ]
    lines = mathics_lines(tmp_path, program, 3)
    assert all(wl.from_wolfram(line.split(" ", 1)[1]) <= 1e-12 for line in lines[:2]), lines
    hybrid = np.array(wl.from_wolfram(lines[2].split(" ", 1)[1]))
    assert np.abs(hybrid - [[-0.6384, -0.1589], [1.6616, 0.7841]]).max() <= 1e-4


def test_the_wolfram_package_gives_frames_on_links(tmp_path: pathlib.Path) -> None:
    """DiffkinFrames (spec/CONVENTIONS.md §6.7) of the planar 2R, from its DH rows and from its
    PoE screws with poe.link_frames, against the closed forms: link 1, a point on link 2 and
    the base; and its Failures."""
    wl = conformance_runner("wolfram")

    planar = json.loads((MODELS / "planar2r.json").read_text())
    shift = lambda x: [[1, 0, 0, x], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]  # noqa: E731
    poe = {"poe": {"form": "space", "screws": [[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], "M": shift(1.8)}}
    linked = {"poe": dict(poe["poe"], link_frames=[shift(1.0), shift(1.8)])}
    q = [0.5, -0.3]
    frames = [[1, "identity"], [2, shift(0.1)], [0, "identity"]]
    program = [f'Get["{REPO / "wolfram" / "Diffkin.wl"}"];']
    for name, model in (("dh", planar), ("poe", linked)):
        program += [
            f"robot = DiffkinRobot[{wl.wolfram(model)}];",
            f'Print["{name} ", ToString[N[{{#["T"], #["J_hybrid"], #["J_body"]}} & /@ '
            f"DiffkinFrames[robot, {wl.wolfram(q)}, {wl.wolfram(frames)}]], InputForm]];",
        ]
    failing = [(planar, [[3, "identity"]]), (planar, [[1, [[1, 0], [0, 1]]]]), (poe, [[1, "identity"]])]
    for model, bad in failing:
        program += [
            f"f = DiffkinFrames[DiffkinRobot[{wl.wolfram(model)}], {wl.wolfram(q)}, {wl.wolfram(bad)}];",
            'Print["bad ", f[[1]], " ", f[[2]]["MessageTemplate"]];',
        ]
    lines = mathics_lines(tmp_path, program, 5)
    c1, s1, c12, s12 = np.cos(0.5), np.sin(0.5), np.cos(0.2), np.sin(0.2)
    o1, tip = np.array([c1, s1, 0]), np.array([c1 + 0.9 * c12, s1 + 0.9 * s12, 0])
    z = np.array([0, 0, 1.0])

    def hybrid(*origins):  # the columns (z, z x (p - o_j)) of the joints before the frame, zero after
        columns = [np.concatenate([z, np.cross(z, origins[0] - o)]) for o in origins[1:]]
        return np.column_stack(columns + [np.zeros(6)] * (2 - len(columns)))

    def rot(angle, origin):
        T = np.eye(4)
        T[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
        T[:3, 3] = origin
        return T

    expected = [
        (rot(0.5, o1), hybrid(o1, np.zeros(3))),
        (rot(0.2, tip), hybrid(tip, np.zeros(3), o1)),
        (np.eye(4), np.zeros((6, 2))),
    ]
    for line in lines[:2]:
        got = wl.from_wolfram(line.split(" ", 1)[1])
        for (T, J_hybrid, J_body), (T_expected, J_expected) in zip(got, expected, strict=True):
            R = T_expected[:3, :3]
            np.testing.assert_allclose(T, T_expected, atol=1e-12, err_msg=line[:3])
            np.testing.assert_allclose(J_hybrid, J_expected, atol=1e-12, err_msg=line[:3])
            np.testing.assert_allclose(J_body, np.kron(np.eye(2), R.T) @ J_expected, atol=1e-12, err_msg=line[:3])
    assert lines[2].startswith("bad out_of_range frames: link 3 is not in 0 ... 2"), lines[2]
    assert lines[3].startswith("bad wrong_shape frames: X of link 1: expected 4 x 4"), lines[3]
    assert lines[4].startswith("bad missing_field frames: link 1: a PoE model gives link frames only with"), lines[4]


def test_the_wolfram_package_reads_off_chain_leaders(tmp_path: pathlib.Path) -> None:
    """wolfram/Diffkin.wl orders the variables as spec/CONVENTIONS.md §6.5 says (an off-chain
    leader at its first follower's place) and sums the followers' columns, for dh.off_chain
    and poe.off_chain; a mimic of no joint is a Failure with code bad_mimic."""
    wl = conformance_runner("wolfram")

    q = [0.3, -0.7]
    program = [f'Get["{REPO / "wolfram" / "Diffkin.wl"}"];']
    for form, model in (("dh", OFF_CHAIN_DH), ("poe", OFF_CHAIN_POE)):
        program += [
            f"robot = DiffkinRobot[{wl.wolfram(model)}];",
            f'Print["{form} ", ToString[DiffkinVariableNames[robot], InputForm]];',
            f'Print["{form} ", ToString[N[{{DiffkinFK[robot, {wl.wolfram(q)}], '
            f'DiffkinJacobian[robot, {wl.wolfram(q)}, "hybrid"]}}], InputForm]];',
        ]
    missing = {"dh": {**OFF_CHAIN_DH["dh"], "off_chain": []}}
    program += [
        f"bad = DiffkinRobot[{wl.wolfram(missing)}];",
        'Print["bad ", bad[[1]], " ", bad[[2]]["MessageTemplate"]];',
    ]
    lines = mathics_lines(tmp_path, program, 5)
    for k, form in enumerate(("dh", "poe")):
        assert lines[2 * k] == f'{form} {{"finger", "a"}}'
        T, J = wl.from_wolfram(lines[2 * k + 1].split(" ", 1)[1])
        expected_T, expected_J = off_chain_closed_form(form, q)
        assert np.abs(np.array(T) - expected_T).max() <= 1e-12 and np.abs(np.array(J) - expected_J).max() <= 1e-12
    assert lines[4].startswith('bad bad_mimic a mimic\'s joint "finger"'), lines[4]
