"""diffkin.plots: the pictures are written, show what they claim, down to the pixel, and
appear where matplotlib users look for them (plt.show(), Jupyter's inline backend).

Expected geometry comes from the lesson's closed forms for the planar 2R arm.
"""

from __future__ import annotations

import base64
import io
import json
import os
import pathlib
import subprocess
import sys
import textwrap
from collections.abc import Iterator

import diffkin as dk
import matplotlib.pyplot as plt
import numpy as np
import pytest
from conftest import MODELS
from diffkin import plots
from matplotlib.image import imread

L1, L2 = 1.0, 0.8


@pytest.fixture(autouse=True)
def close_figures() -> Iterator[None]:
    """Each test's pyplot figures go when it ends."""
    yield
    plt.close("all")


@pytest.fixture
def arm() -> dk.Robot:
    return dk.load(MODELS / "planar2r.json")


@pytest.fixture
def puma() -> dk.Robot:
    return dk.load(MODELS / "puma560.json")


def test_planar_arms_are_recognised(arm: dk.Robot, puma: dk.Robot) -> None:
    assert plots.is_planar(arm)
    assert plots.is_planar(dk.Robot.from_poe([[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0]], np.eye(4)))  # R then P in xy
    assert not plots.is_planar(puma)
    assert not plots.is_planar(dk.Robot.from_poe([[0, 0, 1, 0, 0, 0.1]], np.eye(4)))  # a screw joint moves along z


def test_joint_axes_of_the_planar_arm(arm: dk.Robot) -> None:
    q = np.array([0.5, -0.3])
    (o_0, z_0), (o_1, z_1) = plots.joint_axes(arm, q)
    np.testing.assert_allclose(o_0, 0.0, atol=1e-15)
    np.testing.assert_allclose(o_1, [L1 * np.cos(q[0]), L1 * np.sin(q[0]), 0], atol=1e-15)
    np.testing.assert_allclose([z_0, z_1], [[0, 0, 1], [0, 0, 1]], atol=1e-15)


def test_joint_axes_of_a_prismatic_joint_slide_along_it() -> None:
    stanford = dk.load(MODELS / "stanford.json")
    q = np.array([0.3, -0.5, 0.4, 0.0, 0.6, 0.0])
    point, direction = plots.joint_axes(stanford, q)[2]
    p_plus, p_minus = (stanford.frames(q + step)[6, :3, 3] for step in (np.eye(6)[2] * 1e-6, -np.eye(6)[2] * 1e-6))
    np.testing.assert_allclose(direction, (p_plus - p_minus) / 2e-6, atol=1e-8)  # the wrist moves along it
    np.testing.assert_array_equal(point, stanford.frames(q)[2, :3, 3])  # standard DH: joint 3 slides along z_2


def test_joint_grid_sets_the_two_joints() -> None:
    Q = plots.joint_grid([0.1, 0.2, 0.3], (0, 2), [[-1.0, 0.0, 1.0], [5.0, 6.0]])
    assert Q.shape == (6, 3)
    np.testing.assert_array_equal(Q[:, 1], 0.2)
    np.testing.assert_array_equal(Q[2 * 2 + 1], [1.0, 0.2, 6.0])


def pixel(ax, path: pathlib.Path, x: float, y: float) -> np.ndarray:
    """The RGB colour, in [0, 1], of the saved picture at the data point (x, y)."""
    image = imread(path)
    column, row_from_bottom = ax.transData.transform((x, y))
    return image[image.shape[0] - 1 - int(round(row_from_bottom)), int(round(column)), :3]


def test_the_arm_at_home_is_drawn_where_it_is(arm: dk.Robot, tmp_path: pathlib.Path) -> None:
    ax = plots.plot_arm(arm, [0.0, 0.0])
    path = tmp_path / "arm.png"
    ax.figure.savefig(path)
    assert imread(path).shape[:2] == (600, 600)
    assert pixel(ax, path, 0.6, 0.0).max() < 0.4  # on link 1, from (0, 0) to (l1, 0)
    assert pixel(ax, path, L1 + 0.6 * L2, 0.0).max() < 0.4  # on link 2
    assert pixel(ax, path, L1, 0.0).min() > 0.9  # the white centre of joint 2's circle, drawn over the link
    assert pixel(ax, path, 0.93, 0.61).min() > 0.8  # above the arm: background
    assert pixel(ax, path, 0.93, -0.61).min() > 0.8


def test_the_arm_in_3d_and_its_screws(puma: dk.Robot, tmp_path: pathlib.Path) -> None:
    q = np.array([0.0, -0.5, 0.8, 0.0, 0.6, 0.0])
    ax = plots.plot_screws(puma, q, plots.plot_arm(puma, q, all_frames=True))
    assert ax.name == "3d"
    for suffix in (".png", ".svg"):
        ax.figure.savefig(tmp_path / f"puma{suffix}")
        assert (tmp_path / f"puma{suffix}").stat().st_size > 10000
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    np.testing.assert_allclose(limits[:, 1] - limits[:, 0], limits[0, 1] - limits[0, 0])  # equal scales


def test_the_heat_map_of_the_planar_arm(arm: dk.Robot, tmp_path: pathlib.Path) -> None:
    Q = plots.joint_grid([0.0, 0.0], (0, 1), [np.linspace(-np.pi, np.pi, 41), np.linspace(-3.0, 3.0, 31)])
    yoshikawa = L1 * L2 * np.abs(np.sin(Q[:, 1]))  # sqrt det(J_v J_v^T) of the 2R arm
    for space in ("workspace", "joint"):
        ax = plots.plot_manipulability_map(arm, Q, yoshikawa, space=space, label="yoshikawa")
        ax.figure.savefig(tmp_path / f"{space}.png")
        assert (tmp_path / f"{space}.png").stat().st_size > 10000
        assert ax.get_xlabel() == ("x [m]" if space == "workspace" else "q_1 [rad]")


def test_the_ellipse_of_the_planar_arm_has_the_singular_values(arm: dk.Robot, tmp_path: pathlib.Path) -> None:
    q = np.array([0.5, -0.3])
    ax = plots.plot_ellipsoid(arm, q)
    curve = ax.lines[0].get_xydata() - arm.fk(q)[:2, 3]
    J_v = np.array(
        [
            [-L1 * np.sin(q[0]) - L2 * np.sin(q.sum()), -L2 * np.sin(q.sum())],
            [L1 * np.cos(q[0]) + L2 * np.cos(q.sum()), L2 * np.cos(q.sum())],
        ]
    )
    U, sigma, _ = np.linalg.svd(J_v)
    np.testing.assert_allclose(
        np.linalg.norm((curve @ U) / sigma, axis=1), 1.0, atol=1e-12
    )  # on {J_v qdot : |qdot| = 1}
    np.testing.assert_allclose(np.linalg.norm(curve, axis=1).max(), sigma[0], atol=1e-12)
    ax.figure.savefig(tmp_path / "ellipse.svg")
    assert (tmp_path / "ellipse.svg").stat().st_size > 5000


def test_new_figures_belong_to_pyplot(arm: dk.Robot) -> None:
    """plt.show() shows the figures that pyplot manages: every plot made without ax."""
    q = np.array([0.5, -0.3])
    Q = plots.joint_grid(q, (0, 1), 2 * [np.linspace(-1.0, 1.0, 5)])
    drawn = [
        plots.plot_arm(arm, q),
        plots.plot_ellipsoid(arm, q),
        plots.plot_screws(arm, q),
        plots.plot_manipulability_map(arm, Q, np.ones(len(Q))),
    ]
    assert sorted(plt.get_fignums()) == sorted(ax.figure.number for ax in drawn)
    assert len(set(plt.get_fignums())) == 4
    assert plots.plot_screws(arm, q, ax=drawn[0]) is drawn[0] and len(plt.get_fignums()) == 4  # ax given: no new figure


def test_the_arm_appears_inline_in_jupyter(tmp_path: pathlib.Path) -> None:
    """A notebook cell that draws the arm shows it as a PNG under the cell (IPython with
    matplotlib's inline backend, matplotlib_inline, as Jupyter runs it)."""
    script = textwrap.dedent("""
        import json
        from IPython.core.interactiveshell import InteractiveShell
        from IPython.core.pylabtools import activate_matplotlib
        from IPython.utils.capture import capture_output
        from matplotlib_inline.backend_inline import configure_inline_support

        # What %matplotlib inline does in a Jupyter kernel, less the GUI event loop that this
        # plain shell lacks: interactive pyplot on the inline backend, and the hook that
        # shows the cell's figures when the cell ends.
        shell = InteractiveShell.instance()
        backend = "module://matplotlib_inline.backend_inline"
        activate_matplotlib(backend)
        configure_inline_support(shell, backend)
        with capture_output() as captured:
            result = shell.run_cell("import diffkin as dk\\n"
                                    "ax = dk.plots.plot_arm(dk.load('planar2r'), [0.0, 0.0])")
        result.raise_error()
        images = [output.data["image/png"] for output in captured.outputs if "image/png" in output.data]
        with open("shown.json", "w") as out:
            json.dump(images, out)
        """)
    environment = {key: value for key, value in os.environ.items() if key != "MPLBACKEND"}
    environment["IPYTHONDIR"] = str(tmp_path / "ipython")
    run = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, cwd=tmp_path, env=environment
    )
    assert run.returncode == 0, run.stderr
    shown = json.loads((tmp_path / "shown.json").read_text())
    assert len(shown) == 1, run.stdout  # the cell's one figure, shown once
    image = imread(io.BytesIO(base64.b64decode(shown[0])), format="png")[:, :, :3]
    assert min(image.shape[:2]) > 200
    links = np.all(np.abs(image - 0x30 / 255) < 0.05, axis=2)  # plots.LINK_COLOR, the links' grey
    assert links.sum() > 300  # two links 1.8 m long and 3 points wide across some 300 pixels
    assert np.all(image > 0.9, axis=2).mean() > 0.5  # mostly background


def test_dk_plots_needs_no_import_of_its_own(tmp_path: pathlib.Path) -> None:
    run = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys, diffkin as dk\n"
            "assert 'diffkin.plots' not in sys.modules and 'matplotlib' not in sys.modules\n"
            "print(dk.plots.plot_arm.__name__, 'diffkin.plots' in sys.modules)",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["plot_arm", "True"]
