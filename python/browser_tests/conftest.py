"""Fixtures of the viewer's browser tests: one viewer of the Panda, one headless Chromium,
and a fresh page per test that fails the test on any console error, uncaught exception,
failed request or request to another address than the viewer's."""

from __future__ import annotations

import pathlib
import sys

import diffkin as dk
import pytest
from diffkin import viewer as dk_viewer

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from browser import PANDA_READY, chromium  # noqa: E402


@pytest.fixture(scope="session")
def viewer():
    """The Panda's viewer, at its ready pose, on a free port."""
    with dk_viewer.Viewer(dk.load("panda"), PANDA_READY, key="panda") as running:
        yield running


@pytest.fixture(scope="session")
def context():
    with chromium() as context:
        yield context


class Watch:
    """What a page did that a working viewer never does."""

    def __init__(self, origin: str) -> None:
        self.origin = origin
        self.problems: list[str] = []
        self.warnings: list[str] = []
        self.expected: list[str] = []  # console errors a test provokes, by a part of their text

    def console(self, message) -> None:
        if message.type == "error" and any(text in message.text for text in self.expected):
            self.warnings.append(message.text)
        elif message.type == "error":
            self.problems.append(f"console error: {message.text}")
        elif message.type == "warning":
            self.warnings.append(message.text)

    def request(self, request) -> None:
        if not (request.url.startswith(self.origin) or request.url.startswith("data:")):
            self.problems.append(f"request outside the viewer: {request.url}")

    def failed(self, request) -> None:
        self.problems.append(f"request failed: {request.url} ({request.failure})")


@pytest.fixture()
def page(context, viewer):
    page = context.new_page()
    watch = Watch(f"http://127.0.0.1:{viewer.port}/")
    page.on("console", watch.console)
    page.on("pageerror", lambda error: watch.problems.append(f"uncaught: {error}"))
    page.on("request", watch.request)
    page.on("requestfailed", watch.failed)
    page.watch = watch
    yield page
    page.close()
    assert not watch.problems, watch.problems
