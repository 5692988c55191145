"""spec/names.json, the one table of the ids of diffkin's enumerations and of its error codes,
and the readers of the sources that the tests hold to it (test_names.py,
test_names_matlab_wolfram.py): each finds the codes a language's code names, and the tables
of ids it spells out, where they are, so that a failure names the file and the line."""

from __future__ import annotations

import ast
import json
import pathlib
import re
from dataclasses import dataclass

from conftest import REPO, SPEC

NAMES = json.loads((SPEC / "names.json").read_text())
ENUMS: dict[str, dict] = NAMES["enums"]
ERROR_CODES: list[dict] = NAMES["error_codes"]
OTHER_CODES: list[dict] = NAMES["other_codes"]
ALL_CODES: dict[str, dict] = {entry["code"]: entry for entry in ERROR_CODES + OTHER_CODES}


def ids(enum: str, without_flag: str | None = None) -> list[str]:
    """The ids of an enumeration of the table, in its order, those flagged ``without_flag`` left out."""
    return [entry["id"] for entry in ENUMS[enum]["ids"] if without_flag not in entry.get("flags", [])]


def flagged(enum: str, flag: str) -> list[str]:
    return [entry["id"] for entry in ENUMS[enum]["ids"] if flag in entry.get("flags", [])]


def codes_of(language: str) -> set[str]:
    """The codes of the table, §9's and the others, that ``language``'s own code names."""
    return {code for code, entry in ALL_CODES.items() if language in entry["languages"]}


def enums_of(language: str) -> dict[str, dict]:
    return {name: enum for name, enum in ENUMS.items() if language in enum["languages"]}


def bogus(enum: str) -> str:
    """A name that is no id of the enumeration (every id joined: longer than each)."""
    return "_".join(ids(enum)) + "_x"


@dataclass(frozen=True)
class Found:
    """A code or a table of ids, and where the source spells it."""

    value: str | tuple[str, ...]
    path: pathlib.Path
    line: int
    code: str = ""

    def where(self) -> str:
        return f"{self.path.relative_to(REPO)}:{self.line}"


def difference(what: str, found: dict[str, list[Found]], expected: set[str]) -> list[str]:
    """Lines naming each code found but not expected (with where) and each expected but not found."""
    lines = [
        f"{what}: {code!r} at {', '.join(f.where() for f in found[code][:3])} is not in spec/names.json "
        f"for this language"
        for code in sorted(set(found) - expected)
    ]
    lines += [
        f"{what}: spec/names.json lists {code!r} for this language, which its code never names"
        for code in sorted(expected - set(found))
    ]
    return lines


def by_value(items: list[Found]) -> dict[str, list[Found]]:
    out: dict[str, list[Found]] = {}
    for item in items:
        out.setdefault(item.value, []).append(item)
    return out


def line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


# ----------------------------------------------------------------------------------------
# Python: the codes of every DiffkinError the package's own code raises


def _strings(node: ast.AST, assigned: dict[str, list[ast.AST]], dicts: dict[str, ast.Dict]) -> list[str] | None:
    """The strings an expression that gives a code can be: a literal, both branches of a
    conditional, a local variable's assignments, a module dictionary's values (its .get
    default too). None for what comes from elsewhere (a parameter, another error's code)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return [node.value]
    if isinstance(node, ast.IfExp):
        body, orelse = _strings(node.body, assigned, dicts), _strings(node.orelse, assigned, dicts)
        return None if body is None or orelse is None else body + orelse
    if isinstance(node, ast.Name) and node.id in assigned:
        out: list[str] = []
        for value in assigned[node.id]:
            out += _strings(value, assigned, dicts) or []
        return out
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Attribute)
        and node.func.attr == "get"
        and isinstance(node.func.value, ast.Name)
        and node.func.value.id in dicts
    ):
        values = [v.value for v in dicts[node.func.value.id].values if isinstance(v, ast.Constant)]
        return values + (_strings(node.args[1], assigned, dicts) or [] if len(node.args) > 1 else [])
    return None


def _code_parameters(trees: dict[pathlib.Path, ast.Module]) -> dict[str, int]:
    """Functions of the package that take a code, and the position of that parameter in a call."""
    out = {"DiffkinError": 0}
    for tree in trees.values():
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef):
                names = [a.arg for a in node.args.posonlyargs + node.args.args]
                if "code" in names:
                    out[node.name] = names.index("code") - (1 if names[0] in ("self", "cls") else 0)
    return out


def _calls_with_codes(calls: list[ast.Call], takes_code: dict[str, int]):
    """The expressions that these calls give as a code."""
    for node in calls:
        name = (
            node.func.id
            if isinstance(node.func, ast.Name)
            else node.func.attr
            if isinstance(node.func, ast.Attribute)
            else ""
        )
        if name in takes_code:
            given = [k.value for k in node.keywords if k.arg == "code"]
            if len(node.args) > takes_code[name]:
                given.append(node.args[takes_code[name]])
            for expression in given:
                yield node, expression


def _assignments(nodes) -> dict[str, list[ast.AST]]:
    assigned: dict[str, list[ast.AST]] = {}
    for node in nodes:
        if isinstance(node, ast.Assign):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    assigned.setdefault(target.id, []).append(node.value)
    return assigned


def python_codes() -> list[Found]:
    """Every code that python/diffkin passes to a DiffkinError or to a function that raises one
    with a code it is given, and every diffkin::errc code of the extension's own code, python/src.
    A name given as the code is looked up among the assignments of its function (or module)."""
    trees = {path: ast.parse(path.read_text()) for path in sorted((REPO / "python" / "diffkin").rglob("*.py"))}
    takes_code = _code_parameters(trees)
    found: dict[tuple, Found] = {}
    for path, tree in trees.items():
        dicts = {
            t.id: node.value
            for node in tree.body
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict)
            for t in node.targets
            if isinstance(t, ast.Name)
        }
        functions = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
        in_functions = {id(c) for f in functions for c in ast.walk(f) if isinstance(c, ast.Call)}
        scopes = [(list(ast.walk(f)), _assignments(ast.walk(f))) for f in functions]
        scopes.append(([c for c in ast.walk(tree) if id(c) not in in_functions], _assignments(tree.body)))
        for nodes, assigned in scopes:
            calls = [n for n in nodes if isinstance(n, ast.Call)]
            for node, expression in _calls_with_codes(calls, takes_code):
                for code in _strings(expression, assigned, dicts) or []:
                    found[(code, path, node.lineno)] = Found(code, path, node.lineno)
    out = list(found.values())
    for path in sorted((REPO / "python" / "src").glob("*.[ch]pp")):
        text = path.read_text()
        out += [Found(m.group(1), path, line_of(text, m.start())) for m in re.finditer(r"\berrc::(\w+)", text)]
    return out


# ----------------------------------------------------------------------------------------
# MATLAB and Octave: M code and the compiled file


def _is_transpose(text: str, i: int) -> bool:
    """Whether the ' at ``i`` of M code is a transpose (after a name, a number or a bracket)."""
    return i > 0 and (text[i - 1].isalnum() or text[i - 1] in ")]}._'")


def _m_string_end(text: str, i: int) -> int:
    """The offset of the quote that ends the M string starting at ``i`` ('' and "" stand for a quote)."""
    quote, j = text[i], i + 1
    while j < len(text) and text[j] != "\n":
        if text[j] == quote and text[j + 1 : j + 2] == quote:
            j += 2
        elif text[j] == quote:
            return j
        else:
            j += 1
    return j


def _without_comments(text: str) -> str:
    """M code without comments, each statement continued over lines (...) on its first line
    and the lines it took left empty, so that line numbers stay."""
    logical: list[str] = []
    pending: list[str] = []
    for line in text.split("\n"):
        code, i, continued = [], 0, False
        while i < len(line):
            c = line[i]
            if c in "'\"" and not (c == "'" and _is_transpose(line, i)):
                end = _m_string_end(line, i)
                code.append(line[i : end + 1])
                i = end + 1
                continue
            if c == "%":
                break
            if line.startswith("...", i):
                continued = True
                break
            code.append(c)
            i += 1
        pending.append("".join(code))
        if not continued:
            logical.append(" ".join(pending))
            logical += [""] * (len(pending) - 1)
            pending = []
    return "\n".join(logical + pending)


def _m_arguments(text: str, start: int) -> list[str]:
    """The top-level arguments of the M call whose "(" is at ``start``."""
    depth, i, current, args = 0, start, [], []
    while i < len(text):
        c = text[i]
        if c in "'\"" and not (c == "'" and _is_transpose(text, i)):
            end = _m_string_end(text, i)
            current.append(text[i : end + 1])
            i = end + 1
            continue
        if c in "([{":
            depth += 1
            if depth == 1:
                i += 1
                continue
        elif c in ")]}":
            depth -= 1
            if depth == 0:
                args.append("".join(current).strip())
                return [a for a in args if a]
        elif c == "," and depth == 1:
            args.append("".join(current).strip())
            current = []
            i += 1
            continue
        current.append(c)
        i += 1
    raise AssertionError(f"no ) closes the call at offset {start}")


def _m_string(arg: str) -> str | None:
    m = re.fullmatch(r"'([^']*)'|\"([^\"]*)\"", arg.strip())
    return None if m is None else (m.group(1) if m.group(1) is not None else m.group(2))


def _m_cell(arg: str) -> tuple[str, ...] | None:
    m = re.fullmatch(r"\{(.*)\}", arg.strip(), re.S)
    if m is None:
        return None
    items = [_m_string(item) for item in re.split(r"\s*,\s*", m.group(1).strip())]
    return None if None in items else tuple(items)


M_FILES = sorted((REPO / "matlab" / "+diffkin").rglob("*.m"))
MEX = REPO / "matlab" / "src" / "diffkin_mex.cpp"


def _m_sources() -> dict[pathlib.Path, str]:
    return {path: _without_comments(path.read_text()) for path in M_FILES}


def _m_code_parameters(sources: dict[pathlib.Path, str]) -> dict[str, int]:
    out = {}
    for text in sources.values():
        for m in re.finditer(r"^\s*function\s+(?:[^=\n]*=\s*)?(\w+)\s*\(([^)]*)\)", text, re.M):
            params = [p.strip() for p in m.group(2).split(",")]
            if "code" in params:
                out[m.group(1)] = params.index("code")
    return out


def _m_calls(sources: dict[pathlib.Path, str], names: set[str]):
    """Every call of a function of these names (also as pkg.name), as (path, line, arguments)."""
    pattern = re.compile(r"(?<![\w.])(?:[\w]+\.)*(" + "|".join(sorted(names)) + r")\s*\(")
    for path, text in sources.items():
        for m in pattern.finditer(text):
            if re.match(r"\s*function\b", text[text.rfind("\n", 0, m.start()) + 1 : m.start()]):
                continue  # the declaration
            yield path, line_of(text, m.start()), m.group(1), _m_arguments(text, m.end() - 1)


def matlab_codes() -> list[Found]:
    """Every code that the M code raises (given to a function that takes a code, or spelt as
    an identifier 'diffkin:<code>') and that diffkin_mex.cpp raises itself."""
    sources = _m_sources()
    takes_code = _m_code_parameters(sources)
    found = []
    for path, line, name, args in _m_calls(sources, set(takes_code)):
        code = _m_string(args[takes_code[name]]) if len(args) > takes_code[name] else None
        if code is not None:
            found.append(Found(code, path, line))
    for path, text in sources.items():
        found += [
            Found(m.group(1), path, line_of(text, m.start())) for m in re.finditer(r"['\"]diffkin:(\w+)['\"]", text)
        ]
    text = MEX.read_text()
    found += [
        Found(m.group(1), MEX, line_of(text, m.start()))
        for m in re.finditer(r"\b(?:fail\(|failure = \{)\"(\w+)\"", text)
    ]
    return found


def matlab_tables() -> list[Found]:
    """The tables of ids that the MATLAB code checks a name against, each with the code of
    its error: a cell of ids given to a choice, or assigned to ids or compared with strcmp
    before the raise that refuses another name; and diffkin_mex's comparisons before its fail."""
    sources = _m_sources()
    found = []
    for path, line, _, args in _m_calls(sources, {"choice"}):
        table, code = _m_cell(args[1]), _m_string(args[2])
        assert table is not None and code is not None, f"{path}:{line}: a choice of {args}"
        found.append(Found(table, path, line, code))
    cells = re.compile(r"^\s*ids\s*=\s*(\{[^}]*\})\s*;|\bstrcmp\([^;]*?,\s*(\{\s*'[^}]*\})\s*\)", re.M)
    for path, text in sources.items():
        for m in cells.finditer(text):
            raised = re.compile(r"raise\(\s*'(\w+)'").search(text, m.end())
            table = _m_cell(m.group(1) or m.group(2))
            assert table is not None and raised is not None, f"{path}:{line_of(text, m.start())}: ids without a raise"
            found.append(Found(table, path, line_of(text, m.start()), raised.group(1)))
    text = MEX.read_text()
    for m in re.finditer(r"((?:\s*if \(id == \"\w+\"\) return [^;]+;)+)\s*fail\(\"(\w+)\"", text):
        found.append(
            Found(tuple(re.findall(r"id == \"(\w+)\"", m.group(1))), MEX, line_of(text, m.start()), m.group(2))
        )
    return found


# ----------------------------------------------------------------------------------------
# The Wolfram Language package

WOLFRAM = REPO / "wolfram" / "Diffkin.wl"


def wolfram_codes() -> list[Found]:
    """Every code of a Failure that the package makes, itself or through its fail."""
    text = WOLFRAM.read_text()
    return [
        Found(m.group(1), WOLFRAM, line_of(text, m.start()))
        for m in re.finditer(r"\b(?:fail|Failure)\[\s*\"(\w+)\"", text)
    ]


def wolfram_tables() -> list[Found]:
    """The lists of ids a name is a member of, each with the code of the next Failure."""
    text = WOLFRAM.read_text()
    found = []
    for m in re.finditer(r"MemberQ\[\{((?:\s*\"\w+\"\s*,?)+)\}", text):
        failure = re.compile(r"\b(?:fail|Failure)\[\s*\"(\w+)\"").search(text, m.end())
        assert failure is not None, f"{WOLFRAM}:{line_of(text, m.start())}: a list of ids without a Failure"
        found.append(
            Found(tuple(re.findall(r"\"(\w+)\"", m.group(1))), WOLFRAM, line_of(text, m.start()), failure.group(1))
        )
    return found


def table_differences(language: str, tables: list[Found]) -> list[str]:
    """Each table of ids that is not its enumeration's (the enumeration of its code, among
    those of the language; its ids flagged reported_only left out), and each enumeration that
    the table lists for the language and that no table spells out."""
    problems, seen = [], set()
    for table in tables:
        candidates = [name for name, enum in enums_of(language).items() if enum["code"] == table.code]
        matches = [name for name in candidates if set(table.value) == set(ids(name, "reported_only"))]
        if matches:
            seen.update(matches)
            if len(table.value) != len(set(table.value)):
                problems.append(f"{table.where()}: {table.value} names an id twice")
        elif candidates:
            listed = ids(candidates[0], "reported_only")
            problems.append(
                f"{table.where()}: the ids {list(table.value)} of {table.code} are not those of "
                f"spec/names.json's {candidates[0]}, {listed}: missing "
                f"{sorted(set(listed) - set(table.value))}, not in the table "
                f"{sorted(set(table.value) - set(listed))}"
            )
        else:
            problems.append(
                f"{table.where()}: the ids {list(table.value)} are refused with {table.code}, the code of "
                f"no {language} enumeration of spec/names.json"
            )
    problems += [
        f"spec/names.json: the {language} enumeration {name} ({enum['code']}) is spelt out nowhere in the "
        f"{language} code"
        for name, enum in enums_of(language).items()
        if name not in seen
    ]
    return problems
