"""The MATLAB and Octave package (matlab/+diffkin, and its compiled file
matlab/src/diffkin_mex.cpp) and the Wolfram Language package (wolfram/Diffkin.wl) against
spec/names.json: the codes their code raises are those the table lists for them, and each
table of ids that they check a name against is the ids of the enumeration of its code.
Read from the sources, so that they run without MATLAB, Octave or Mathics3."""

from __future__ import annotations

import pytest
from names_table import (
    ALL_CODES,
    by_value,
    codes_of,
    difference,
    matlab_codes,
    matlab_tables,
    table_differences,
    wolfram_codes,
    wolfram_tables,
)

LANGUAGES = {"matlab": (matlab_codes, matlab_tables), "wolfram": (wolfram_codes, wolfram_tables)}


@pytest.mark.parametrize("language", LANGUAGES)
def test_the_codes_raised_are_the_tables(language: str) -> None:
    found = by_value(LANGUAGES[language][0]())
    assert found, f"no code found in the {language} sources: the reader no longer sees them"
    problems = difference(language, found, codes_of(language))
    problems += [
        f"{language}: {code!r} at {found[code][0].where()} is no code of spec/names.json"
        for code in found
        if code not in ALL_CODES
    ]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("language", LANGUAGES)
def test_the_tables_of_ids_are_the_tables(language: str) -> None:
    tables = LANGUAGES[language][1]()
    assert tables, f"no table of ids found in the {language} sources: the reader no longer sees them"
    problems = table_differences(language, tables)
    assert not problems, "\n".join(problems)
