"""spec/LAYOUT.md, the map of where each concept lives, against the tree: every file it names
exists, and every file of each language's library is on it."""

from __future__ import annotations

import pathlib
import re

import pytest
from conftest import markdown_tables

REPO = pathlib.Path(__file__).resolve().parents[2]
LAYOUT = REPO / "spec" / "LAYOUT.md"

# The files of each language's library that the map must place, as globs under the root.
LIBRARY = {
    "C++": ["**/*"],
    "Java": ["*.java"],
    "Python": ["diffkin/*.py", "diffkin/py.typed", "diffkin/symbolic/*.py", "diffkin/viewer/*.py", "src/*"],
    "MATLAB/Octave": ["+diffkin/**/*.m", "src/*"],
    "Wolfram Language": ["*.wl", "*.py"],
}


def names_in(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def layout() -> tuple[dict[str, pathlib.Path], list[str], list[list[str]]]:
    """The root of each language, the header of the map and its rows."""
    roots_table, map_table = markdown_tables(LAYOUT.read_text(encoding="utf-8"))
    roots = {row[0]: REPO / names_in(row[1])[0] for row in roots_table[1:]}
    return roots, map_table[0], map_table[1:]


def resolve(root: pathlib.Path, name: str) -> pathlib.Path | None:
    """A name under the language's root, or else under the repository's root; None if neither."""
    for base in (root, REPO):
        if (base / name).exists():
            return base / name
    return None


def column(header: list[str], language: str) -> int:
    assert header.count(language) == 1, f"LAYOUT.md: expected one column for {language}, got {header}"
    return header.index(language)


def test_the_map_has_a_root_and_a_column_for_each_language() -> None:
    roots, header, rows = layout()
    assert set(roots) == set(LIBRARY)
    for language, root in roots.items():
        assert root.is_dir(), f"LAYOUT.md: the root of {language}, {root}, is not a folder"
        column(header, language)
    assert rows and all(len(row) == len(header) for row in rows), "LAYOUT.md: a row with another number of cells"


def test_every_file_on_the_map_exists() -> None:
    roots, header, rows = layout()
    missing = []
    for language, root in roots.items():
        k = column(header, language)
        for row in rows:
            for name in names_in(row[k]):
                if resolve(root, name) is None:
                    missing.append(f"{language} '{name}' (row '{row[0]}')")
    assert not missing, "LAYOUT.md names files that do not exist: " + "; ".join(missing)


@pytest.mark.parametrize("language", sorted(LIBRARY))
def test_every_library_file_is_on_the_map(language: str) -> None:
    roots, header, rows = layout()
    root, k = roots[language], column(header, language)
    placed: set[pathlib.Path] = set()
    for row in rows:
        for entry in names_in(row[k]):
            path = resolve(root, entry)
            if path is not None:
                placed |= {path} | ({p for p in path.rglob("*") if p.is_file()} if path.is_dir() else set())
    files = {
        p for pattern in LIBRARY[language] for p in root.glob(pattern) if p.is_file() and "__pycache__" not in p.parts
    }
    unplaced = sorted(str(p.relative_to(root)) for p in files - placed)
    assert not unplaced, f"LAYOUT.md: {language} files on no row: {unplaced}"
