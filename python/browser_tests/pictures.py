"""Takes the viewer's pictures anew (make viewer-pictures): the reference picture of the
browser test (python/browser_tests/reference/panda-scene.png, the Panda's scene at its
ready pose) and the README's screenshot (docs/img/viewer-panda.png, the whole page).

Look at both before committing them: the test compares the page with the reference, so a
wrong reference makes a wrong page pass.
"""

from __future__ import annotations

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import diffkin as dk  # noqa: E402
from browser import PANDA_READY, REPO, chromium, open_viewer, scene_picture  # noqa: E402
from diffkin import viewer  # noqa: E402

REFERENCE = REPO / "python" / "browser_tests" / "reference" / "panda-scene.png"
README_PICTURE = REPO / "docs" / "img" / "viewer-panda.png"


def main() -> None:
    with viewer.Viewer(dk.load("panda"), PANDA_READY, key="panda") as running, chromium() as context:
        page = context.new_page()
        open_viewer(page, running.url)
        page.evaluate("() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)))")
        page.screenshot(path=README_PICTURE)
        open_viewer(page, running.url)
        REFERENCE.parent.mkdir(parents=True, exist_ok=True)
        scene_picture(page, REFERENCE)
    for path in (REFERENCE, README_PICTURE):
        print(f"wrote {path.relative_to(REPO)} ({path.stat().st_size // 1024} KiB)")


if __name__ == "__main__":
    main()
