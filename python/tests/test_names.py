"""spec/names.json against its schema, spec/CONVENTIONS.md §9, the model schema, the invalid
corpus and the Python package: every id of the table is taken by each call that takes its
enumeration, another name is refused with the enumeration's code, the package's own lists
and types of ids are the table's, and the codes its code raises are the table's for Python."""

from __future__ import annotations

import copy
import importlib
import json
import pathlib
import re
import typing

import diffkin as dk
import jsonschema
import numpy as np
import pytest
from conftest import REPO, SPEC, markdown_tables
from names_table import (
    ALL_CODES,
    ENUMS,
    ERROR_CODES,
    NAMES,
    OTHER_CODES,
    Found,
    bogus,
    by_value,
    codes_of,
    difference,
    flagged,
    ids,
    line_of,
    python_codes,
)

SCHEMA = json.loads((SPEC / "names.schema.json").read_text())
# The smallest models that every model-file enumeration's field (model_field) fits into.
BASE_MODELS = {
    "dh": {
        "dh": {"convention": "standard", "joints": [{"type": "revolute", "a": 0.5, "alpha": 0, "d": 0, "theta": 0}]}
    },
    "poe": {
        "poe": {
            "form": "space",
            "screws": [[0, 0, 1, 0, 0, 0]],
            "M": [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
        }
    },
}


def model_with(enum: str, name: str) -> dict:
    """The base model of the enumeration's model_field with that field set to ``name``."""
    keys = ENUMS[enum]["model_field"].split("/")[1:]
    model = copy.deepcopy(BASE_MODELS["poe" if keys[0] == "poe" else "dh"])
    node = model
    for key in keys[:-1]:
        node = node[int(key)] if isinstance(node, list) else node[key]
    node[keys[-1]] = name
    return model


def refused(call, name: str) -> str | None:
    """The code of the DiffkinError that ``call(name)`` raises; None when it raises none."""
    try:
        call(name)
    except dk.DiffkinError as error:
        return error.code
    return None


def taken(call, name: str) -> str:
    """What ``call(name)`` raises, or "" when it returns."""
    try:
        call(name)
    except dk.DiffkinError as error:
        return f"{error.code}: {error}"
    return ""


# ----------------------------------------------------------------------------------------
# The table itself


def test_the_table_follows_its_schema() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    jsonschema.Draft202012Validator(SCHEMA).validate(NAMES)


def test_ids_and_codes_are_unique_and_every_reference_resolves() -> None:
    codes = [entry["code"] for entry in ERROR_CODES + OTHER_CODES]
    assert len(codes) == len(set(codes)), f"codes listed twice: {sorted({c for c in codes if codes.count(c) > 1})}"
    for name, enum in ENUMS.items():
        names = ids(name)
        assert len(names) == len(set(names)), f"{name}: ids listed twice: {names}"
        assert enum["code"] in {e["code"] for e in ERROR_CODES}, f"{name}: its code {enum['code']!r} is not in §9"
        assert set(enum["types"]) <= set(enum["languages"]), f"{name}: a type in a language that does not take it"
        for entry in enum["ids"]:
            unknown = set(entry.get("flags", [])) - set(NAMES["notes"])
            assert not unknown, f"{name}.{entry['id']}: flags {sorted(unknown)} have no note"
        if "model_field" in enum:
            assert set(ids(name, "reported_only")), f"{name}: a model field that takes none of its ids"
            model_with(name, ids(name)[0])


def section_9() -> list[tuple[str, str]]:
    """The (code, meaning) rows of the table of spec/CONVENTIONS.md §9, in order, the markdown's
    escaped bars read as bars."""
    text = (SPEC / "CONVENTIONS.md").read_text()
    section = re.search(r"^## 9\. Error codes\n(.*?)^## ", text, re.S | re.M)
    assert section, "spec/CONVENTIONS.md has no section '## 9. Error codes'"
    rows = []
    for table in markdown_tables(section.group(1)):
        for cells in table:
            if len(cells) == 2 and cells[0] not in ("code", ""):
                assert re.fullmatch(r"`[a-z0-9_]+`", cells[0]), f"§9: {cells!r}: the code is not one `code`"
                rows.append((cells[0].strip("`"), cells[1]))
    return rows


def test_section_9_is_the_table_of_error_codes() -> None:
    """The same codes, in the same order, with the same meanings."""
    table = [(entry["code"], entry["meaning"]) for entry in ERROR_CODES]
    markdown = section_9()
    in_table, in_markdown = dict(table), dict(markdown)
    problems = [f"§9 lacks {code!r}" for code in in_table.keys() - in_markdown.keys()]
    problems += [f"§9 has {code!r}, which spec/names.json lacks" for code in in_markdown.keys() - in_table.keys()]
    problems += [
        f"{code!r}: §9 says {in_markdown[code]!r}, spec/names.json {meaning!r}"
        for code, meaning in table
        if code in in_markdown and in_markdown[code] != meaning
    ]
    if not problems:
        problems = [
            f"row {i + 1}: §9 has {a[0]!r} where spec/names.json has {b[0]!r}"
            for i, (a, b) in enumerate(zip(markdown, table))
            if a[0] != b[0]
        ][:1]
    assert not problems, "\n".join(problems)


def test_the_invalid_corpus_expects_codes_of_the_table() -> None:
    for path in sorted((SPEC / "vectors" / "invalid").glob("*.json")):
        for case in json.loads(path.read_text())["cases"]:
            code = case["expected_error"]
            assert code is None or code in {e["code"] for e in ERROR_CODES}, f"{path.name}: {case['id']}: {code!r}"


@pytest.mark.parametrize("enum", [name for name, enum in ENUMS.items() if "model_field" in enum])
def test_the_model_schema_takes_the_ids_of_each_model_field(enum: str) -> None:
    validator = jsonschema.Draft202012Validator(json.loads((SPEC / "model.schema.json").read_text()))
    for name in ids(enum, "reported_only"):
        assert validator.is_valid(model_with(enum, name)), f"spec/model.schema.json refuses {enum} {name!r}"
    for name in flagged(enum, "reported_only") + [bogus(enum)]:
        assert not validator.is_valid(model_with(enum, name)), f"spec/model.schema.json takes {enum} {name!r}"


# ----------------------------------------------------------------------------------------
# The Python package: its calls take every id and refuse any other name with the code


@pytest.fixture(scope="module")
def puma() -> dk.Robot:
    return dk.load("puma560")


Q = np.array([0.2, -0.6, 0.9, 0.3, 0.7, -0.4])
TWIST = np.array([0.1, -0.2, 0.3, 0.05, 0.02, -0.01])
DH_ROWS = [[0.5, 0, 0, 0], [0.4, 0, 0, 0]]
M = np.array([[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


PROBED = (
    "frame",
    "order",
    "dh_convention",
    "poe_form",
    "joint_type",
    "angle_unit",
    "measure",
    "part",
    "representation",
    "ellipsoid_kind",
    "secondary",
    "sweep_samples",
    "sweep_quantity",
)


def calls(robot: dk.Robot) -> dict[str, list]:
    """For each enumeration of PROBED, the calls that take one of its names."""
    J = robot.jacobian(Q, "hybrid")
    R = robot.fk(Q)[:3, :3]
    return {
        "frame": [
            lambda f: robot.jacobian(Q, f),
            lambda f: dk.hessian(robot, Q, frame=f),
            lambda f: dk.manipulability(robot, Q, frame=f),
            lambda f: dk.ik.joint_rates(robot, Q, TWIST, frame=f),
        ],
        "order": [
            lambda o: robot.jacobian(Q, "space", o),
            lambda o: dk.analytic_jacobian(robot, Q, order=o),
            lambda o: dk.ik.joint_rates(robot, Q, TWIST, order=o),
        ],
        "dh_convention": [
            lambda c: dk.Robot.from_dh(DH_ROWS, c),
            lambda c: dk.load_model(model_with("dh_convention", c)),
        ],
        "poe_form": [
            lambda f: dk.Robot.from_poe([[0, 0, 1, 0, 0, 0]], M, f),
            robot.to_poe,
            robot.screws,
            lambda f: dk.load_model(model_with("poe_form", f)),
        ],
        "joint_type": [lambda t: dk.load_model(model_with("joint_type", t))],
        "angle_unit": [
            lambda u: dk.Robot.from_dh(DH_ROWS, angle_unit=u),
            lambda u: dk.load_model(model_with("angle_unit", u)),
        ],
        "measure": [
            lambda m: dk.manipulability(robot, Q, m),
            lambda m: dk.manipulability(J, measure=m),
            lambda m: dk.manipulability_gradient(robot, Q, m),
            lambda m: dk.ik.joint_rates(robot, Q, TWIST, secondary="manipulability", measure=m),
        ],
        "part": [
            lambda p: dk.manipulability(robot, Q, part=p),
            lambda p: dk.ellipsoid(J, part=p),
            lambda p: dk.ik.joint_rates(robot, Q, TWIST, rows=p),
        ],
        "representation": [
            lambda r: dk.analytic_jacobian(robot, Q, r),
            lambda r: dk.analysis.orientation(R, r),
            lambda r: dk.analysis.representation_margin(R, r),
        ],
        "ellipsoid_kind": [lambda k: dk.ellipsoid(robot, Q, kind=k), lambda k: dk.ellipsoid(J, kind=k)],
        "secondary": [lambda s: dk.ik.joint_rates(robot, Q, TWIST, secondary=s)],
        "sweep_samples": [lambda s: dk.sweeps.samples_of(f"{s}:4", robot)],
        "sweep_quantity": [lambda q: dk.sweep(robot, "uniform:4", [q], voxel_size=0.5)],
    }


def test_every_enumeration_python_takes_has_its_calls(puma) -> None:
    """A probe below for each enumeration of the table that Python takes, and none for another."""
    assert tuple(calls(puma)) == PROBED
    probed = set(PROBED) | {"simd_level", "sweep_store", "codegen_language"}  # the tests after the next
    assert probed == {name for name, enum in ENUMS.items() if "python" in enum["languages"]}


@pytest.mark.parametrize("enum", PROBED)
def test_the_calls_take_every_id_and_refuse_another_name(enum: str, puma) -> None:
    code = ENUMS[enum]["code"]
    for k, call in enumerate(calls(puma)[enum]):
        for name in ids(enum, "reported_only"):
            if name in flagged(enum, "python_value"):
                assert refused(call, name) == code, f"{enum} call {k}: the string {name!r} is not its Python value"
            else:
                assert not taken(call, name), f"{enum} call {k} refuses {name!r}: {taken(call, name)}"
        for name in flagged(enum, "reported_only") + [bogus(enum)]:
            assert refused(call, name) == code, f"{enum} call {k} refuses {name!r} with {refused(call, name)}"


# What Python takes for each id of a secondary task flagged python_value (the table's note).
SECONDARY_VALUES = {"none": None, "gradient": lambda q: np.zeros_like(q)}


def test_secondary_tasks_given_as_values(puma) -> None:
    assert set(SECONDARY_VALUES) == set(flagged("secondary", "python_value"))
    for name, value in SECONDARY_VALUES.items():
        assert dk.ik.joint_rates(puma, Q, TWIST, secondary=value).qdot.shape == (6,), name


def test_the_simd_levels_are_the_tables() -> None:
    """A level of the table is set, or refused as one this build or processor lacks; another
    name is unknown; the levels in use and offered are the table's."""
    before = dk.simd()
    try:
        for level in ids("simd_level"):
            try:
                dk.set_simd(level)
                assert dk.simd() == level
            except dk.DiffkinError as error:
                assert error.code == "unsupported_simd_level", (level, error.code)
        assert refused(dk.set_simd, bogus("simd_level")) == ENUMS["simd_level"]["code"]
    finally:
        dk.set_simd(before)
    assert set(dk.simd_levels()) <= set(ids("simd_level")) and "scalar" in dk.simd_levels()


def test_the_sweep_stores_are_the_tables() -> None:
    from diffkin._sweep_store import writer_for

    for store in ids("sweep_store"):
        assert writer_for(f"sweep.{store}", ["q"], False).format == store
    code = refused(lambda store: writer_for(f"sweep.{store}", ["q"], False), bogus("sweep_store"))
    assert code == ENUMS["sweep_store"]["code"]


def test_the_codegen_languages_are_the_tables() -> None:
    symbolic = pytest.importorskip("diffkin.symbolic")
    from diffkin.symbolic.codegen import generate

    robot = symbolic.load("planar2r")
    for lang in ids("codegen_language"):
        assert generate(robot, lang, name="arm")
    code = refused(lambda lang: generate(robot, lang, name="arm"), bogus("codegen_language"))
    assert code == ENUMS["codegen_language"]["code"]


def test_the_joint_types_a_robot_reports_are_the_tables() -> None:
    screws = [[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0], [0, 0, 1, 0, 0, 0.1]]
    robot = dk.Robot.from_poe(screws, np.eye(4))
    assert sorted(robot.variable_types) == sorted(ids("joint_type"))
    assert sorted(robot.chain_joint_types) == sorted(ids("joint_type"))


# ----------------------------------------------------------------------------------------
# The Python package: its own lists and types of ids


def strings_of(value) -> list[str]:
    """The ids a Literal type (within a Union too), a tuple or a dictionary's keys spell."""
    if isinstance(value, dict):
        return list(value)
    if isinstance(value, (tuple, list)):
        return list(value)
    return [arg for a in typing.get_args(value) for arg in ([a] if isinstance(a, str) else strings_of(a))]


def attribute(path: str):
    module, _, name = path.rpartition(".")
    return getattr(importlib.import_module(module), name)


# Lists of ids that the package spells out besides its types (the types come from the table).
COPIES = [
    ("diffkin.analysis.MEASURES", "measure"),
    ("diffkin.analysis.REPRESENTATIONS", "representation"),
    ("diffkin.analysis.PARTS", "part"),
    ("diffkin.ik.FRAMES", "frame"),
    ("diffkin.sweeps.FRAMES", "frame"),
    ("diffkin.sweeps.MEASURE_BETTER", "measure"),
    ("diffkin.sweeps.QUANTITIES", "sweep_quantity"),
    ("diffkin.symbolic.FRAMES", "frame"),
    ("diffkin.symbolic.ORDERS", "order"),
    ("diffkin.symbolic.codegen.LANGUAGES", "codegen_language"),
    ("diffkin.viewer.api.TWIST_ROWS", "order"),
    ("diffkin.cli.TWIST_ROWS", "order"),
    ("diffkin.cli.JOINT_LETTERS", "joint_type"),
]
TYPES = [(enum["types"]["python"], name) for name, enum in ENUMS.items() if "python" in enum["types"]]
NEEDS = {"diffkin.symbolic": "symengine", "diffkin.cli": "click"}  # the optional packages of those modules


@pytest.mark.parametrize(("path", "enum"), TYPES + COPIES, ids=[p for p, _ in TYPES + COPIES])
def test_the_packages_lists_and_types_of_ids_are_the_tables(path: str, enum: str) -> None:
    for prefix, needs in NEEDS.items():
        if path.startswith(prefix):
            pytest.importorskip(needs)
    spelt = strings_of(attribute(path))
    assert len(spelt) == len(set(spelt)), f"{path}: {spelt} names an id twice"
    listed = set(ids(enum))
    assert set(spelt) == listed, (
        f"{path}: not in spec/names.json's {enum}: {sorted(set(spelt) - listed)}; "
        f"missing: {sorted(listed - set(spelt))}"
    )


# The options of the command line that take a name of an enumeration; "all" stands for every id.
OPTIONS = {
    "frame": "frame",
    "order": "order",
    "measure": "measure",
    "part": "part",
    "rows": "part",
    "lang": "codegen_language",
}


def test_the_command_lines_choices_are_the_tables() -> None:
    click = pytest.importorskip("click")
    from diffkin.cli import app

    seen = set()
    for command_name, command in app.commands.items():
        for option in command.params:
            if option.name in OPTIONS and isinstance(option.type, click.Choice):
                enum = OPTIONS[option.name]
                choices = set(option.type.choices) - {"all"}
                assert choices == set(ids(enum)), (
                    f"diffkin {command_name} --{option.name}: {sorted(choices)}, spec/names.json's {enum}: {ids(enum)}"
                )
                seen.add(enum)
    assert seen == set(OPTIONS.values())


def test_the_model_readers_codes_of_enumerations_are_the_tables() -> None:
    """diffkin._io maps a field of a model file that the schema refuses to the field's code."""
    from diffkin._io import _ENUM_CODES

    expected = {enum["model_field"].split("/")[-1]: enum["code"] for enum in ENUMS.values() if "model_field" in enum}
    assert _ENUM_CODES == expected


# ----------------------------------------------------------------------------------------
# The Python package: the codes it raises


def test_the_codes_the_python_package_raises_are_the_tables() -> None:
    """Every code that python/diffkin gives a DiffkinError (or a function that raises one with
    it) and every errc code of python/src is listed for Python, and every code listed for Python
    is raised there; the viewer's HTTP codes are other codes listed for Python."""
    from diffkin.viewer import server

    text = pathlib.Path(server.__file__).read_text()
    path = REPO / "python" / "diffkin" / "viewer" / "server.py"
    http = [Found(code, path, line_of(text, text.index(f'"{code}"'))) for code in server.HTTP_CODES.values()]
    found = by_value(python_codes() + http)
    problems = difference("python", found, codes_of("python"))
    problems += [f"python: {code!r} is not a code of spec/names.json" for code in found if code not in ALL_CODES]
    assert not problems, "\n".join(problems)
