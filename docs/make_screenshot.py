"""Take the README's screenshots of the playground: `python docs/make_screenshot.py [OUT.png]`
(and editing.png beside it).

Starts the playground in-process on a free port (paper situation C), runs it to t = 9 s (the robot turned to
pass obstacle 1), and photographs the page in Debian's headless Chromium, without the notice viser shows when
WebGL renders in software.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from playwright.sync_api import sync_playwright  # noqa: E402

from playground.resources import bundled_scenes_dir  # noqa: E402
from playground.web.app import App, free_port  # noqa: E402
from tests.web.browser import ARGS, CHROMIUM  # noqa: E402 - the browser tests' own Chromium and flags


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "playground.png"
    app = App(bundled_scenes_dir() / "paper_situation_c.yaml", port=free_port(), start=False)
    try:
        while app.sim.t_s < 9.0:
            app.step_once()
        app.push(app.snapshot())
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            page = browser.new_page(viewport={"width": 1600, "height": 1000})
            page.goto(app.url)
            page.wait_for_timeout(6000)
            page.evaluate("""() => {
                const all = [...document.querySelectorAll('div')].filter(
                    el => el.textContent.trim().startsWith('Software WebGL rendering detected'));
                const deepest = all.filter(el => !all.some(o => o !== el && el.contains(o)));
                for (let el of deepest) {
                    const card = el.closest('[role="alert"]') || el.parentElement.parentElement;
                    card.style.visibility = 'hidden';
                }
            }""")
            page.wait_for_timeout(1000)
            page.screenshot(path=str(out))
            # the editing workflow: obstacle 1 selected (gizmo on it), the Edit folder in view
            app.editor.select("obstacle_1")
            client = next(iter(app.server.get_clients().values()))
            client.camera.position = (4.6, -3.0, 2.6)
            client.camera.look_at = (3.0, -0.6, 0.3)
            page.get_by_role("button", name="Save as", exact=True).scroll_into_view_if_needed()
            page.wait_for_timeout(4000)
            page.screenshot(path=str(out.with_name("editing.png")))
            browser.close()
    finally:
        app.close()
    print(f"wrote {out} and {out.with_name('editing.png')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
