"""What each extra of python/pyproject.toml brings: ``import diffkin`` works without
matplotlib, Click and rich, and what needs them says which extra to install.

Each case runs a fresh interpreter in which the packages of an extra cannot be imported
(``sys.modules[name] = None`` makes ``import name`` fail as if it were not installed).
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import textwrap

EXTRA_PACKAGES = ("matplotlib", "click", "rich")


def run_without(packages: tuple[str, ...], code: str, cwd: pathlib.Path) -> subprocess.CompletedProcess[str]:
    """Runs ``code`` in a new interpreter, in ``cwd``, where ``packages`` are missing."""
    block = "".join(f"sys.modules[{name!r}] = None\n" for name in packages)
    script = "import sys\n" + block + textwrap.dedent(code)
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, cwd=cwd)


def test_the_library_needs_no_extra(tmp_path: pathlib.Path) -> None:
    run = run_without(
        EXTRA_PACKAGES,
        """
        import numpy as np
        import diffkin as dk

        robot = dk.load("puma560")
        q = np.array([0.0, -0.5, 0.8, 0.0, 0.6, 0.0])
        assert robot.fk(q).shape == (4, 4) and robot.jacobian(q, "hybrid", "vw").shape == (6, 6)
        assert dk.check(robot, q).passed
        dk.manipulability(robot, q), dk.ellipsoid(robot, q), dk.equivalent(robot, robot.to_poe())
        dk.save(robot, "puma.urdf")
        assert dk.equivalent(dk.load("puma.urdf"), robot, base_offset=True, tool_offset=True).equivalent
        print(sorted(name for name, module in sys.modules.items()
                     if module is not None and name.partition(".")[0] in ("matplotlib", "click", "rich")))
        """,
        tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[]"


def test_the_pictures_name_the_plot_extra(tmp_path: pathlib.Path) -> None:
    run = run_without(
        ("matplotlib",),
        """
        import diffkin as dk
        for attempt in (lambda: dk.plots, lambda: __import__("diffkin.plots")):
            try:
                attempt()
            except ImportError as error:
                print(error)
            else:
                raise SystemExit("imported without matplotlib")
        """,
        tmp_path,
    )
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines == ["diffkin.plots needs matplotlib, which is not installed: pip install 'diffkin[plot]'"] * 2


def test_the_command_names_the_cli_extra(tmp_path: pathlib.Path) -> None:
    for missing in (("click",), ("rich",)):
        run = run_without(missing, "from diffkin._command import main; sys.exit(main(['models']))", tmp_path)
        assert run.returncode == 1 and run.stdout == ""
        assert run.stderr == (
            f"diffkin: error: the diffkin command needs {missing[0]}, which is not installed: "
            "pip install 'diffkin[cli]'\n"
        )


def test_the_command_without_matplotlib(tmp_path: pathlib.Path) -> None:
    run = run_without(
        ("matplotlib",), "from diffkin._command import main; sys.exit(main(['fk', 'planar2r']))", tmp_path
    )
    assert run.returncode == 0 and "T_w_e of planar 2R" in run.stdout, run.stderr
    run = run_without(
        ("matplotlib",),
        "from diffkin._command import main; sys.exit(main(['plot', 'planar2r', '-o', 'arm.png']))",
        tmp_path,
    )
    assert run.returncode == 1 and not (tmp_path / "arm.png").exists()
    assert run.stderr == (
        "diffkin: error: diffkin.plots needs matplotlib, which is not installed: pip install 'diffkin[plot]'\n"
    )
