"""The interactive viewer: a page in the browser with the arm in 3-D, a slider per joint,
the three Jacobians as live tables, the screw axes, the manipulability ellipsoids and a
warning near singularities, every number from diffkin through a JSON API on 127.0.0.1.

    >>> viewer = dk.view(robot)          # a script: serves until Ctrl-C
    >>> dk.view(robot, q)                # a Jupyter notebook: the page inline, below the cell

The page and the API: docs/viewer.md; the API's format: spec/CONVENTIONS.md §13.
"""

from __future__ import annotations

import html
import sys
import threading
import urllib.parse
import webbrowser
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

import diffkin as dk

from ..analysis import _joint_array
from . import api
from .server import ViewerServer, page_missing

__all__ = ["Viewer", "view"]


def _in_jupyter() -> bool:
    """Whether this runs in a Jupyter kernel, whose cell outputs show HTML."""
    shell = getattr(sys.modules.get("IPython"), "get_ipython", lambda: None)()
    return type(shell).__name__ == "ZMQInteractiveShell"


def _in_ipython() -> bool:
    return getattr(sys.modules.get("IPython"), "get_ipython", lambda: None)() is not None


def page_url(port: int, robot: str | None = None, q: ArrayLike | None = None, order: str | None = None) -> str:
    """The page's address for a robot key, a configuration and a row order (each optional)."""
    query = {}
    if robot is not None:
        query["robot"] = robot
    if q is not None:
        query["q"] = ",".join(repr(float(x)) for x in np.asarray(q, dtype=float))
    if order is not None:
        query["order"] = order
    return f"http://127.0.0.1:{port}/" + ("?" + urllib.parse.urlencode(query, safe=",") if query else "")


class Viewer:
    """The viewer's server on 127.0.0.1, for one robot (and the built-in models): listening
    once made; :meth:`start` or :meth:`serve` answers, :meth:`stop` ends. :func:`view`
    makes one and opens it.

    Args:
        robot: the robot, served under ``key`` (default: its name in lower case, other
            characters than letters and digits as "-").
        q: (n,) the configuration of ``url`` (radians, metres for prismatic joints);
            default: the page opens at zero, moved into the joint limits.
        port: the port, 0 for a free one.
        log: called with a line per request answered (the client and the request line);
            default: no log.

    ``url`` is the page's address; in a Jupyter notebook the viewer shows itself as the
    page in a frame.

    Raises:
        DiffkinError: wrong_type for a robot that is not a Robot; q_shape, non_finite for
            q; io_error when the port cannot be served or the page is not built.
    """

    def __init__(
        self,
        robot: dk.Robot,
        q: ArrayLike | None = None,
        *,
        key: str | None = None,
        port: int = 0,
        log: Callable[[str], None] | None = None,
    ) -> None:
        if not isinstance(robot, dk.Robot):
            raise dk.DiffkinError("wrong_type", f"view: robot: expected a diffkin.Robot, got {type(robot).__name__}")
        missing = page_missing()
        if missing:
            raise dk.DiffkinError("io_error", f"view: {missing}")
        self.robot = robot
        self.key = key or _key_of(robot)
        self.q = None if q is None else _joint_array(q, robot.dof, "view: q", batch=False)
        try:
            self._server = ViewerServer(api.Robots(self.key, robot), port, log)
        except OSError as error:
            raise dk.DiffkinError(
                "io_error",
                f"127.0.0.1:{port}: cannot serve there: {error.strerror or error}"
                + (" (choose another port, or 0 for a free one)" if port else ""),
            ) from None
        self.port = self._server.port
        self.url = page_url(self.port, self.key, self.q)
        self._thread: threading.Thread | None = None

    def start(self) -> Viewer:
        """Serves in a background thread (a daemon: it ends with the interpreter) and returns."""
        if self._thread is None:
            self._thread = threading.Thread(
                target=self._server.serve_forever, name=f"diffkin-view-{self.port}", daemon=True
            )
            self._thread.start()
        return self

    def serve(self) -> None:
        """Serves in this thread until Ctrl-C (KeyboardInterrupt), then stops."""
        try:
            self._server.serve_forever()
        except KeyboardInterrupt:
            pass
        finally:
            self._server.server_close()

    def stop(self) -> None:
        """Stops serving and closes the port."""
        if self._thread is not None:
            self._server.shutdown()
            self._thread.join()
            self._thread = None
        self._server.server_close()

    def open(self) -> bool:
        """Opens the page in the web browser (Python's webbrowser, which honours $BROWSER)."""
        return webbrowser.open(self.url)

    def __enter__(self) -> Viewer:
        return self.start()

    def __exit__(self, *exc: Any) -> None:
        self.stop()

    def __repr__(self) -> str:
        return f"Viewer({self.robot.name!r}, url={self.url!r})"

    def _repr_html_(self) -> str:
        """The page in a frame, for Jupyter (the browser showing the notebook must reach 127.0.0.1)."""
        return (
            f'<iframe src="{html.escape(self.url)}" title="diffkin viewer: {html.escape(self.robot.name)}" '
            f'width="100%" height="720" style="border: 1px solid #ddd; border-radius: 4px"></iframe>'
        )


def _key_of(robot: dk.Robot) -> str:
    """The robot's key in URLs: its name, lower case, other characters than letters and digits as '-'."""
    key = "".join(c if c.isalnum() else "-" for c in robot.name.lower()).strip("-")
    return key or "robot"


def view(
    robot: dk.Robot,
    q: ArrayLike | None = None,
    *,
    port: int = 0,
    open_browser: bool | None = None,
    block: bool | None = None,
    key: str | None = None,
) -> Viewer:
    """Shows the robot in the interactive viewer: serves its page on 127.0.0.1 and opens it.

    Args:
        robot: the robot. The page can also switch to any built-in model.
        q: (n,) the configuration the page opens at (radians, metres for prismatic joints);
            default: zero, moved into the joint limits.
        port: the port, 0 (the default) for a free one.
        open_browser: open the page in the web browser; default: yes, except in a Jupyter
            notebook, where the returned viewer shows the page inline.
        block: serve until Ctrl-C before returning; default: yes, except in IPython and
            Jupyter, where the server runs in the background until ``viewer.stop()``.
        key: the robot's name in the page's URL (default: from ``robot.name``).

    Returns:
        The :class:`Viewer`, stopped if ``block``.

    Raises:
        DiffkinError: io_error when the port cannot be served or the page is not built;
            q_shape, wrong_type, non_finite for q; wrong_type for a robot that is not a Robot.
    """
    viewer = Viewer(robot, q, key=key, port=port)
    open_browser = not _in_jupyter() if open_browser is None else open_browser
    block = not _in_ipython() if block is None else block
    if not _in_jupyter():
        print(f"diffkin view: {robot.name} at {viewer.url}" + (" (Ctrl-C stops)" if block else ""), flush=True)
    if not block:
        viewer.start()
        if open_browser:
            viewer.open()
        return viewer
    try:
        if open_browser:  # in a thread: a browser command may not return until its window closes
            threading.Thread(target=viewer.open, name="diffkin-view-browser", daemon=True).start()
        viewer.serve()
    except KeyboardInterrupt:  # Ctrl-C before serve() took over
        viewer.stop()
    return viewer
