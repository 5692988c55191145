"""MkDocs hooks of the diffkin documentation (mkdocs.yml): text that the pages take from the
repository, and pictures drawn by diffkin.plots, all made anew on every build.

Directives, each alone on a line of a page:

    <!-- section spec/CONVENTIONS.md "### Which diffkin call reproduces a peer's Jacobian" -->
        that section of the file, up to the next heading of its level or higher;
    <!-- between FILE "START LINE" "END LINE" LANGUAGE -->
        the lines strictly between the two marker lines, dedented, as a code block;
    <!-- run diffkin ARGS... -->
        the command and what it prints, as a console block.

A directive that finds nothing, or a command that fails, stops the build, and so does an
API reference (api.md) that leaves out a public name of the package. A link from a
page to a repository file outside docs/, such as ``../examples/errata.py``, leads to a
copy of that file in the site, under source/.
"""

from __future__ import annotations

import inspect
import io
import pathlib
import posixpath
import re
import shlex
import subprocess
import sys
import textwrap

import diffkin as dk
import matplotlib.pyplot as plt
import numpy as np
from diffkin import plots
from mkdocs.config.defaults import MkDocsConfig
from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files
from mkdocs.structure.pages import Page

REPO = pathlib.Path(__file__).resolve().parents[2]
DIFFKIN = pathlib.Path(sys.executable).with_name("diffkin")
SECTION = re.compile(r'^<!-- section (?P<path>\S+) "(?P<heading>#+ [^"]+)" -->$', re.MULTILINE)
BETWEEN = re.compile(
    r'^<!-- between (?P<path>\S+) "(?P<start>[^"]+)" "(?P<end>[^"]+)" (?P<lang>\w+) -->$', re.MULTILINE
)
RUN = re.compile(r"^<!-- run (?P<command>diffkin .+?) -->$", re.MULTILINE)
LINK = re.compile(r"\]\((?P<target>\.\./[^)#\s]+)\)")
SOURCE = "source"
"""The folder of the site that holds the repository files linked from the pages."""


def _read(path: str, page: Page) -> list[str]:
    try:
        return (REPO / path).read_text().splitlines()
    except OSError as error:
        raise PluginError(f"{page.file.src_uri}: cannot read {path}: {error.strerror}") from None


def _section(match: re.Match[str], page: Page) -> str:
    """The lines of a heading's section."""
    lines, heading = _read(match["path"], page), match["heading"]
    if heading not in lines:
        raise PluginError(f"{page.file.src_uri}: no heading {heading!r} in {match['path']}")
    start, level = lines.index(heading), len(heading) - len(heading.lstrip("#"))
    end = next((k for k in range(start + 1, len(lines)) if re.match(rf"^#{{1,{level}}} ", lines[k])), len(lines))
    return "\n".join(lines[start:end]).strip() + "\n"


def _between(match: re.Match[str], page: Page) -> str:
    """A code block of the lines between two marker lines."""
    lines = _read(match["path"], page)
    stripped = [line.strip() for line in lines]
    if match["start"] not in stripped or match["end"] not in stripped:
        raise PluginError(f"{page.file.src_uri}: no lines {match['start']!r} ... {match['end']!r} in {match['path']}")
    body = lines[stripped.index(match["start"]) + 1 : stripped.index(match["end"])]
    return f"```{match['lang']}\n{textwrap.dedent(chr(10).join(body))}\n```\n"


def _run(match: re.Match[str], page: Page) -> str:
    """A console block of a diffkin command and its output, run from the repository root."""
    args = shlex.split(match["command"])[1:]
    run = subprocess.run([str(DIFFKIN), *args], capture_output=True, text=True, cwd=REPO, timeout=300)
    if run.returncode != 0:
        raise PluginError(f"{page.file.src_uri}: {match['command']} exited {run.returncode}: {run.stderr.strip()}")
    return f"```console\n$ {match['command']}\n{run.stdout.rstrip()}\n```\n"


def _repository_file(src_uri: str, target: str) -> str | None:
    """The repository path of a link target outside docs/, if it is a file."""
    path = posixpath.normpath(posixpath.join("docs", posixpath.dirname(src_uri), target))
    return path if not path.startswith(("docs/", "../")) and (REPO / path).is_file() else None


def _source_link(match: re.Match[str], page: Page) -> str:
    path = _repository_file(page.file.src_uri, match["target"])
    if path is None:
        return match[0]
    return f"]({posixpath.relpath(f'{SOURCE}/{path}', posixpath.dirname(page.file.src_uri) or '.')})"


def on_page_markdown(markdown: str, page: Page, config: MkDocsConfig, files: Files) -> str:
    """Replaces the section, between and run directives of a page, and its links to repository files."""
    markdown = SECTION.sub(lambda m: _section(m, page), markdown)
    markdown = BETWEEN.sub(lambda m: _between(m, page), markdown)
    markdown = RUN.sub(lambda m: _run(m, page), markdown)
    return LINK.sub(lambda m: _source_link(m, page), markdown)


API_MODULES = (dk.analysis, dk.se3, dk.so3, plots)
"""The modules whose public functions api.md documents besides the package's own names."""
ANCHOR = re.compile(r'\bid="(?P<id>diffkin[\w.]*)"')


def _public_api() -> dict[str, set[str]]:
    """Every public name of the API, each with the anchors under which api.md may document it:
    the package's names (a re-exported function under its own module too), the public
    methods and properties of Robot, and the public functions of the API_MODULES."""
    names: dict[str, set[str]] = {}
    for name in dk.__all__:
        module = getattr(getattr(dk, name), "__module__", None)
        names[f"diffkin.{name}"] = {f"diffkin.{name}"} | ({f"{module}.{name}"} if module else set())
    for name in dir(dk.Robot):
        if not name.startswith("_"):
            names[f"diffkin.Robot.{name}"] = {f"diffkin.Robot.{name}"}
    for module in API_MODULES:
        for name, value in vars(module).items():
            if not name.startswith("_") and inspect.isfunction(value) and value.__module__ == module.__name__:
                names[f"{module.__name__}.{name}"] = {f"{module.__name__}.{name}"}
    return names


def on_post_page(output: str, page: Page, config: MkDocsConfig) -> str:
    """Fails the build when the API reference leaves out a public function, class or constant."""
    if page.file.src_uri == "api.md":
        anchors = {match["id"] for match in ANCHOR.finditer(output)}
        missing = sorted(name for name, ids in _public_api().items() if not ids & anchors)
        if missing:
            raise PluginError(f"api.md: the API reference does not document {', '.join(missing)}")
    return output


def _planar2r_arm() -> object:
    arm, q = dk.load("planar2r"), np.array([0.5, -0.3])
    return plots.plot_ellipsoid(arm, q, plots.plot_screws(arm, q, plots.plot_arm(arm, q)))


def _puma_arm() -> object:
    puma, q = dk.load("puma560"), np.array([0.0, -0.5, 0.8, 0.0, 0.6, 0.0])
    return plots.plot_screws(puma, q, plots.plot_arm(puma, q))


def _planar2r_heat_map() -> object:
    arm = dk.load("planar2r")
    Q = plots.joint_grid([0.0, 0.0], (0, 1), 2 * [np.linspace(-np.pi, np.pi, 121)])
    return plots.plot_manipulability_map(arm, Q, dk.manipulability(arm, Q), label="yoshikawa")


PICTURES = {
    "img/planar2r.svg": _planar2r_arm,
    "img/puma560.svg": _puma_arm,
    "img/planar2r-manipulability.png": _planar2r_heat_map,
}
"""The pictures of the pages, by their path in the site, and what draws each."""


def on_files(files: Files, config: MkDocsConfig) -> Files:
    """Adds the PICTURES, and the repository files that the pages link to, to the site."""
    for path, draw in PICTURES.items():
        buffer = io.BytesIO()
        figure = draw().figure
        figure.savefig(buffer, format=pathlib.Path(path).suffix[1:])
        plt.close(figure)
        files.append(File.generated(config, path, content=buffer.getvalue()))
    linked = {
        _repository_file(page.src_uri, match["target"])
        for page in files.documentation_pages()
        for match in LINK.finditer(page.content_string)
    }
    for path in sorted(linked - {None}):
        files.append(File.generated(config, f"{SOURCE}/{path}", content=(REPO / path).read_bytes()))
    return files
