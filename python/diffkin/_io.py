"""Reading and writing robots: model files (spec/CONVENTIONS.md §8), URDF and built-in
models. Model JSON is parsed strictly, checked against spec/model.schema.json with
jsonschema, then checked semantically by the core (unit axes, rigid transforms, ...)."""

from __future__ import annotations

import functools
import json
import os
import pathlib
import re
import stat
from collections.abc import Iterable, Mapping
from typing import Any

import jsonschema

from ._core import Robot
from ._errors import DiffkinError

_PACKAGE = pathlib.Path(__file__).resolve().parent
_ENUM_CODES = {
    "convention": "unknown_convention",
    "type": "unknown_joint_type",
    "form": "unknown_form",
    "angle_unit": "unknown_angle_unit",
}
# At equal depth, report what the C++ and Java readers report first.
_PRIORITY = {"additionalProperties": 0, "required": 1, "oneOf": 3}
# The limits of spec/CONVENTIONS.md §8.1.
MAX_FILE_BYTES = 64 * 1024 * 1024
MAX_DEPTH = 64
_SURROGATE = re.compile("[\ud800-\udfff]")


def _models_dir() -> pathlib.Path:
    """The built-in models: shipped in the package, or the repository's models/ folder."""
    installed = _PACKAGE / "models"
    return installed if installed.is_dir() else _PACKAGE.parents[1] / "models"


def models() -> list[str]:
    """The names of the built-in models, sorted: each loads with ``dk.load(name)``."""
    return sorted(path.stem for path in _models_dir().glob("*.json"))


@functools.cache
def _validator() -> jsonschema.Draft202012Validator:
    schema_path = _PACKAGE / "model.schema.json"
    if not schema_path.exists():
        schema_path = _PACKAGE.parents[1] / "spec" / "model.schema.json"
    return jsonschema.Draft202012Validator(json.loads(schema_path.read_text()))


def _path_string(path: Iterable[str | int]) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "model"


def _schema_error(error: jsonschema.ValidationError, source: str) -> DiffkinError:
    """A jsonschema error as a DiffkinError with the stable code of spec/CONVENTIONS.md §9."""
    path = list(error.absolute_path)
    where = _path_string(path)
    kind = error.validator
    if kind == "required":
        code = "missing_field"
    elif kind == "additionalProperties":
        code = "unknown_field"
    elif kind == "type":
        code = "wrong_type"
    elif kind == "enum" and isinstance(error.instance, str):
        code = _ENUM_CODES.get(str(path[-1]) if path else "", "wrong_type")
    elif kind == "enum":
        code = "wrong_type"  # an enumeration given as a number, a list, ...: §8.1
    elif kind == "oneOf":
        code = "model_form"
    elif kind == "minItems" and error.instance == [] and path and path[-1] in ("joints", "screws"):
        code = "empty_chain"
    else:
        code = "wrong_shape"
    return DiffkinError(code, f"{source}: {where}: {error.message}")


def validate_model(model: Any, source: str = "<model>") -> None:
    """Checks a model object against spec/model.schema.json.

    Raises:
        DiffkinError: missing_field, unknown_field, wrong_type, wrong_shape, model_form,
            empty_chain or an unknown_* code, naming the field path.
    """
    reduced = _distinct_rows(model)
    if reduced is not model and not _validator().is_valid(reduced):
        reduced = model  # report the first error with its index in the model as given
    errors = list(_validator().iter_errors(reduced))
    if errors:
        first = min(errors, key=lambda e: (-len(e.absolute_path), _PRIORITY.get(e.validator, 2)))
        raise _schema_error(first, source)


def _distinct_rows(model: Any) -> Any:
    """The model with each long list of joints or screws cut to its distinct entries, which
    the schema checks as it checks the whole list (a 100 000-joint chain of equal rows is
    checked as one row); the model itself where there is nothing to cut."""
    if not isinstance(model, dict):
        return model
    cut = dict(model)
    for form, key in (("dh", "joints"), ("poe", "joints"), ("poe", "screws")):
        block = cut.get(form)
        rows = block.get(key) if isinstance(block, dict) else None
        if isinstance(rows, list) and len(rows) > 64:
            distinct = list({repr(row): row for row in rows}.values())  # repr tells JSON values apart
            if len(distinct) < len(rows):
                cut[form] = {**cut[form], key: distinct}
    return cut if any(cut.get(form) is not model.get(form) for form in ("dh", "poe")) else model


def parse_strict(text: str, source: str) -> Any:
    """Parses JSON text by the rules of spec/CONVENTIONS.md §8.1: one leading byte-order
    mark skipped; NaN and Infinity tokens, duplicate keys, nesting deeper than 64 and lone
    surrogates refused (json_syntax); every number read as the nearest double, one beyond
    the double range being infinite, which the model checks refuse as non_finite."""

    def reject(token: str) -> Any:
        raise DiffkinError("json_syntax", f"{source}: not well-formed JSON: the token {token} is not JSON")

    def unique(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        obj = dict(pairs)
        if len(obj) != len(pairs):
            seen: set[str] = set()
            for key, _ in pairs:
                if key in seen:
                    raise DiffkinError(
                        "json_syntax", f"{source}: not well-formed JSON: the key {key!r} is given twice in one object"
                    )
                seen.add(key)
        return obj

    def integer(digits: str) -> int | float:
        return int(digits) if len(digits) <= 18 else float(digits)  # float() has no digit limit

    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        value = json.loads(text, parse_constant=reject, parse_int=integer, object_pairs_hook=unique)
    except json.JSONDecodeError as e:
        raise DiffkinError(
            "json_syntax", f"{source}: not well-formed JSON at line {e.lineno}, column {e.colno}: {e.msg}"
        ) from None
    except RecursionError:
        raise DiffkinError(
            "json_syntax", f"{source}: not well-formed JSON: nested deeper than {MAX_DEPTH} levels"
        ) from None
    _check_depth_and_strings(value, source, "json_syntax")
    return value


def _check_depth_and_strings(value: Any, source: str, code: str) -> None:
    """Refuses nesting deeper than MAX_DEPTH (a list or dict that holds itself included) and
    strings holding lone surrogates, with ``code``."""
    stack = [(value, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, dict):
            items = list(node.items())
            for key, _ in items:
                if _SURROGATE.search(key):
                    raise DiffkinError(code, f"{source}: a key holds a lone surrogate")
            children = [child for _, child in items]
        elif isinstance(node, list):
            children = node
        else:
            if isinstance(node, str) and _SURROGATE.search(node):
                raise DiffkinError(
                    code,
                    f"{source}: a string holds a lone surrogate "
                    f"({node.encode('ascii', 'backslashreplace').decode('ascii')!r})",
                )
            continue
        if depth > MAX_DEPTH:
            raise DiffkinError(code, f"{source}: nested deeper than {MAX_DEPTH} levels")
        stack.extend((child, depth + 1) for child in children if isinstance(child, (dict, list, str)))


def _read(path: pathlib.Path, kind: str = "json") -> str:
    """The text of a model file or URDF: a regular file of at most 64 MiB in UTF-8
    (spec/CONVENTIONS.md §8.1)."""
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            what = (
                "a directory"
                if stat.S_ISDIR(info.st_mode)
                else "a FIFO"
                if stat.S_ISFIFO(info.st_mode)
                else "a device"
                if stat.S_ISCHR(info.st_mode) or stat.S_ISBLK(info.st_mode)
                else "not a regular file"
            )
            raise DiffkinError("io_error", f"{path}: expected a regular file, got {what}")
        if info.st_size > MAX_FILE_BYTES:
            raise DiffkinError("io_error", f"{path}: expected a file of at most 64 MiB, got {info.st_size} bytes")
        data = path.read_bytes()
    except OSError as e:
        raise DiffkinError("io_error", f"{path}: cannot read the file: {e.strerror or e}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        code = "json_syntax" if kind == "json" else "xml_syntax"
        raise DiffkinError(code, f"{path}: not UTF-8 text: byte {e.start} is {data[e.start]:#04x}") from None


def load(path_or_name: str | os.PathLike[str], base: str | None = None, tip: str | None = None) -> Robot:
    """A robot from a model file (.json), a URDF (.urdf, .xml) or a built-in model's name.

    Args:
        path_or_name: a path, or a name of :func:`models` such as ``"ur5"``.
        base, tip: for a URDF, the links the chain runs between (default: the root and
            the only leaf).

    Raises:
        DiffkinError: io_error if it cannot be read (listing the built-in names for an
            unknown name); the codes of spec/CONVENTIONS.md §9 for its content, each
            message starting with the path.
    """
    if not isinstance(path_or_name, (str, os.PathLike)):
        raise DiffkinError(
            "wrong_type", f"path_or_name: expected a path or a model name, got {type(path_or_name).__name__}"
        )
    path = pathlib.Path(path_or_name)
    if not path.exists() and path.suffix == "" and path.parent == pathlib.Path("."):
        if str(path_or_name) not in models():
            raise DiffkinError(
                "io_error", f"{path_or_name}: no such file or built-in model; built-in models: " + ", ".join(models())
            )
        path = _models_dir() / f"{path_or_name}.json"
    if path.suffix in (".urdf", ".xml"):
        return load_urdf(_read(path, "urdf"), base, tip, str(path))
    if base is not None or tip is not None:
        raise DiffkinError("wrong_type", f"{path}: base and tip links apply to URDF files only")
    return load_json(_read(path), str(path), base_dir=str(path.parent))


def _expect_text(text: Any, name: str) -> None:
    if not isinstance(text, str):
        raise DiffkinError("wrong_type", f"{name}: expected a str, got {type(text).__name__}")


def load_urdf(text: str, base: str | None = None, tip: str | None = None, source: str = "<urdf>") -> Robot:
    """A robot from URDF text: the chain from link ``base`` to link ``tip`` (default: the root
    and the only leaf). Fixed joints fold into their neighbours; revolute, continuous and
    prismatic joints keep their names, limits and mimics (spec/CONVENTIONS.md §6.4); a
    follower's leader off the chain becomes an off-chain leader (``robot.off_chain``).

    Raises:
        DiffkinError: xml_syntax, urdf_cycle, urdf_two_parents, urdf_missing_link,
            duplicate_name, not_in_chain (listing the candidate links), unsupported_joint,
            zero_axis, bad_mimic (also for a leader off the chain that is not a revolute,
            continuous or prismatic joint, or that follows another), bad_limits, naming the
            joint or link.
    """
    _expect_text(text, "text")
    if _SURROGATE.search(text):
        raise DiffkinError("xml_syntax", f"{source}: not well-formed XML: the text holds a lone surrogate")
    return Robot._from_urdf(text, base or "", tip or "", source)


def load_json(text: str, source: str = "<string>", base_dir: str | os.PathLike[str] = "") -> Robot:
    """A robot from model JSON text; ``source`` names it in error messages and relative URDF
    paths resolve against ``base_dir``."""
    _expect_text(text, "text")
    return _load_parsed(parse_strict(text, source), source, base_dir)


def load_model(model: Mapping[str, Any], source: str = "<model>", base_dir: str | os.PathLike[str] = "") -> Robot:
    """A robot from a model object already parsed from JSON (a dict)."""
    _check_depth_and_strings(model, source, "wrong_type")
    return _load_parsed(model, source, base_dir)


def _load_parsed(model: Any, source: str, base_dir: str | os.PathLike[str]) -> Robot:
    validate_model(model, source)
    return Robot._from_model(model, source, os.fspath(base_dir))


def to_model(robot: Robot) -> dict[str, Any]:
    """The robot as a model object in PoE space form, with its base, tool, joint names,
    limits, mimics and off-chain leaders (``poe.off_chain``, when it has any):
    ``load_model(to_model(robot))`` is the same robot."""
    return json.loads(robot._to_model_json())


def to_urdf(robot: Robot) -> str:
    """The robot as URDF text, links ``base_link`` to ``tool0``; each off-chain leader is a
    joint from ``base_link`` to a link ``off_chain1``, ``off_chain2``, ..., and the chain
    then hangs from ``base_link`` by a fixed joint to ``chain_base``, named to sort after
    every leader (Pinocchio meets a link's children in the order of their joint names). The
    text reads back as the same robot with ``tip="tool0"``.

    Raises:
        DiffkinError: unsupported_joint for a screw joint, which URDF cannot describe.
    """
    return robot._to_urdf()


def save(robot: Robot, path: str | os.PathLike[str]) -> None:
    """Writes the robot as a model file (.json, PoE form) or a URDF (.urdf), by extension."""
    path = pathlib.Path(path)
    if path.suffix == ".json":
        text = json.dumps(to_model(robot), indent=2) + "\n"
    elif path.suffix == ".urdf":
        text = to_urdf(robot)
    else:
        raise DiffkinError("wrong_type", f"{path}: expected a .json or .urdf file name")
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as e:
        raise DiffkinError("io_error", f"{path}: cannot write the file: {e.strerror or e}") from None
