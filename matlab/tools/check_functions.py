"""Flags calls that one of the two languages the package runs in would refuse.

    python3 matlab/tools/check_functions.py matlab

MISS_HIT (mh_lint --matlab, --octave) checks that every file parses in both languages; it
does not know which functions each one has. This checks the code (comments and strings
left out) against two lists: what GNU Octave 7 lacks, found while writing the package or
named in its issue (arguments blocks, string, contains, pagemtimes, import, xmlread, ...),
and what MATLAB lacks (printf, fflush, ...). The conformance runner reads standard input
and is meant for Octave alone, so it may use the second list. Standard library only;
prints each finding as FILE:LINE and exits non-zero when there is one.
"""

from __future__ import annotations

import pathlib
import re
import sys

MISSING_IN_OCTAVE = {
    "arguments",
    "string",
    "strings",
    "contains",
    "pagemtimes",
    "pagetranspose",
    "import",
    "xmlread",
    "isStringScalar",
    "convertStringsToChars",
    "convertCharsToStrings",
    "compose",
    "extractAfter",
    "extractBefore",
    "extractBetween",
    "erase",
    "strip",
    "split",
    "join",
    "newStr",
    "strlength",
    "matches",
    "readstruct",
    "writestruct",
}
MISSING_IN_MATLAB = {
    "printf",
    "puts",
    "fputs",
    "fdisp",
    "fflush",
    "columns",
    "rows",
    "rindex",
    "ostrsplit",
    "print_usage",
    "nthargout",
    "isargout",
    "merge",
    "ifelse",
    "endfunction",
    "endif",
    "endfor",
    "endwhile",
    "stdin",
    "stdout",
    "stderr",
    "unwind_protect",
}
OCTAVE_ONLY = {"tools/diffkin_conformance.m"}
WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
ASSIGNED = re.compile(r"^\s*(?:for\s+)?(\[[^\]]*\]|[A-Za-z_][A-Za-z0-9_]*)[^=]*=(?!=)")


def code_of(line: str) -> str:
    """The line without its strings and its comment."""
    out, k, quote = [], 0, None
    while k < len(line):
        c = line[k]
        if quote:
            if c == quote and line[k + 1 : k + 2] == quote:
                k += 2
                continue
            if c == quote:
                quote = None
            k += 1
            continue
        if c in "%#":
            break
        # a quote opens a string unless it transposes what stands before it
        if c == '"' or (c == "'" and not (out and (out[-1].isalnum() or out[-1] in ")]}_.'"))):
            quote = c
            out.append(" ")
            k += 1
            continue
        out.append(c)
        k += 1
    return "".join(out)


def variables(lines: list[str]) -> set[str]:
    """The names a file assigns or takes as parameters: variables, not calls."""
    names = set()
    for line in lines:
        code = code_of(line)
        if re.match(r"^\s*function\b", code):
            names.update(WORD.findall(code.split("=", 1)[-1].split("(", 1)[-1]))
            names.update(WORD.findall(code.split("=", 1)[0]) if "=" in code else [])
            continue
        match = ASSIGNED.match(code)
        if match:
            names.update(WORD.findall(match.group(1)))
    return names


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "matlab")
    findings = []
    for path in sorted(root.rglob("*.m")):
        relative = path.relative_to(root).as_posix()
        refused = [(MISSING_IN_OCTAVE, "GNU Octave 7 has no")]
        if relative not in OCTAVE_ONLY:
            refused.append((MISSING_IN_MATLAB, "MATLAB has no"))
        lines = path.read_text(encoding="utf-8").splitlines()
        assigned = variables(lines)
        for number, line in enumerate(lines, 1):
            code = code_of(line)
            for word in set(WORD.findall(code)) - assigned:
                if re.search(rf"\.\s*{re.escape(word)}\b", code):  # a field or a package member
                    continue
                for names, why in refused:
                    if word in names:
                        findings.append(f"{path}:{number}: {why} {word}: {line.strip()}")
    for finding in findings:
        print(finding)
    print(f"check_functions: {len(findings)} finding(s) in {root}")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
