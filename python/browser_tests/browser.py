"""Debian's Chromium, headless, driven by Playwright, for the viewer's tests and pictures.

Chromium runs as root here, on a machine whose network is closed: hence no sandbox, no GPU
(WebGL comes from SwiftShader, Chromium's software renderer), and nothing that would reach
out (QUIC, component updates, sync), in a fresh profile each time.
"""

from __future__ import annotations

import contextlib
import io
import os
import pathlib
import tempfile
from collections.abc import Iterator

import numpy as np
from PIL import Image
from playwright.sync_api import BrowserContext, Page, sync_playwright

CHROMIUM = os.environ.get("DIFFKIN_CHROMIUM", "/usr/bin/chromium")
"""The browser: Debian's chromium package (scripts/setup browser), or $DIFFKIN_CHROMIUM."""
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1400, "height": 860}
REPO = pathlib.Path(__file__).resolve().parents[2]
PANDA_READY = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
"""The Panda's "ready" configuration of franka_ros, the pictures' pose."""
SCENE_SIZE = (640, 480)
"""The scene's size in the reference picture, fixed so that the page's fonts do not matter."""


@contextlib.contextmanager
def chromium() -> Iterator[BrowserContext]:
    """A headless Chromium with a fresh profile, closed afterwards."""
    if not os.access(CHROMIUM, os.X_OK):
        raise RuntimeError(
            f"{CHROMIUM}: no such browser; scripts/setup browser installs Debian's chromium (or set DIFFKIN_CHROMIUM)"
        )
    with sync_playwright() as playwright, tempfile.TemporaryDirectory(prefix="diffkin-chromium-") as profile:
        context = playwright.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, headless=True, args=FLAGS, viewport=VIEWPORT
        )
        try:
            yield context
        finally:
            context.close()


def open_viewer(page: Page, url: str) -> None:
    """Loads the viewer's page and waits for its first drawing."""
    page.goto(url)
    page.evaluate("window.diffkinViewer.ready")


def wait_for_draw(page: Page, draws: int) -> None:
    """Waits until the page has drawn more than ``draws`` states."""
    page.wait_for_function(f"window.diffkinViewer.draws > {draws}")


def wait_for_address(page: Page) -> str:
    """The page's address, once it holds the last state drawn (it follows within 250 ms)."""
    page.wait_for_function("!window.diffkinViewer.addressTimer")
    return page.url


def table(page: Page, table_id: str) -> np.ndarray:
    """The full values (data-value) of a table's cells, row by row."""
    rows = page.evaluate(f"""() => [...document.querySelectorAll('#{table_id} tbody tr')]
        .map((tr) => [...tr.querySelectorAll('td')].map((td) => Number(td.dataset.value)))""")
    return np.array(rows)


def row_labels(page: Page, table_id: str) -> list[str]:
    return page.evaluate(f"() => [...document.querySelectorAll('#{table_id} tbody th')].map((th) => th.textContent)")


def scene_picture(page: Page, path: pathlib.Path | None = None) -> bytes:
    """A screenshot of the 3-D scene alone, SCENE_SIZE pixels, without its text labels."""
    width, height = SCENE_SIZE
    page.add_style_tag(
        content=f"#scene {{ flex: none; width: {width}px; height: {height}px; }} .label3d {{ visibility: hidden; }}"
    )
    page.wait_for_function(f"document.querySelector('#scene canvas').width === {width}")
    page.evaluate("() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)))")
    return page.locator("#scene").screenshot(path=path)


PIXEL_TOLERANCE = 48
"""Largest difference (of 255, in any channel) of a pixel that counts as the same."""
DIFFERENT_PIXELS = 0.005
"""Largest fraction of pixels that may differ from the reference picture."""


def picture_difference(a: bytes, b: bytes) -> float:
    """The fraction of pixels of two PNG pictures of one size that differ by more than
    PIXEL_TOLERANCE in some channel (1.0 for pictures of different sizes)."""
    first, second = (np.asarray(Image.open(io.BytesIO(x)).convert("RGB"), dtype=np.int16) for x in (a, b))
    if first.shape != second.shape:
        return 1.0
    return float(np.mean(np.abs(first - second).max(axis=2) > PIXEL_TOLERANCE))
