"""People who walk, in Debian's Chromium (Playwright): a scene with a mover shows the mover's node (a
translucent cylinder with its name, its path as a line) where the core says it is, moving as the episode
plays and going back when the timeline scrubs back. No skip: without Chromium or Playwright this fails."""

from __future__ import annotations

import io
import shutil

import numpy as np
import pytest
from PIL import Image
from playwright.sync_api import sync_playwright

from playground.resources import bundled_scenes_dir
from playground.web.app import App, free_port

from .browser import open_page, wait_for

pytestmark = pytest.mark.browser

#: the page's own scene tree (viser's E2E shim) and its three.js objects: a node's type, props and where the
#: page has drawn it (the object's position), or null
NODE_JS = """(n) => { const t = window.__viserSceneTree, m = window.__viserMutable; if (!t || !m) return null;
  const node = t.getState()[n]; if (!node) return null; const obj = m.nodeRefFromName[n];
  const p = node.message.props;
  return {type: node.message.type, position: obj ? [obj.position.x, obj.position.y, obj.position.z] : null,
          props: {radius: p.radius ?? null, height: p.height ?? null, opacity: p.opacity ?? null,
                  text: p.text ?? null}}; }"""


def test_a_mover_moves_in_the_page_between_two_times(tmp_path):
    path = tmp_path / "oncoming.yaml"
    shutil.copy(bundled_scenes_dir() / "movers_corridor_oncoming.yaml", path)
    app = App(path, port=free_port())
    try:
        with sync_playwright() as p:
            browser, page, errors = open_page(p, app.url, app.server, (1280, 720))
            page.get_by_text("Play", exact=True).first.wait_for(state="visible", timeout=20000)

            def node(name):
                return page.evaluate(NODE_JS, name)

            def where():
                n = node("/movers/person")
                return None if n is None or n["position"] is None else n["position"]

            # at the start: the person stands at its first waypoint (it starts after 1 s)
            wait_for(lambda: where() is not None, 20.0, "the mover's node in the page")
            assert where() == pytest.approx([11.5, 0.75, 0.0], abs=1e-6)
            body = node("/movers/person/body")
            assert body["type"] == "CylinderMessage" and body["props"]["radius"] == 0.25
            assert body["props"]["height"] == 1.7 and 0 < body["props"]["opacity"] < 1
            assert node("/movers/person/label")["props"]["text"] == "person"
            assert node("/mover_paths/person")["type"] == "LineSegmentsMessage"
            before = np.asarray(
                Image.open(io.BytesIO(page.locator("canvas").first.screenshot())).convert("RGB"), dtype=np.int16
            )

            # play about 3 s: the page's node is where the core's closed form puts the person then
            page.get_by_text("Play", exact=True).first.click()
            wait_for(lambda: app.sim.t_s > 3.0, 20.0, "the simulation to advance")
            page.get_by_text("Pause", exact=True).first.click()
            wait_for(lambda: not app.playing, 5.0, "pause")
            t = app.sim.t_s
            x, y = app.sim.movers.positions(t)[0]
            assert x < 11.5 - 1.5  # walked 1 m/s for t - 1 s
            wait_for(lambda: where() is not None and abs(where()[0] - x) < 1e-6, 10.0, "the node at the time shown")
            assert where() == pytest.approx([x, y, 0.0], abs=1e-6)
            page.wait_for_timeout(800)
            after = np.asarray(
                Image.open(io.BytesIO(page.locator("canvas").first.screenshot())).convert("RGB"), dtype=np.int16
            )
            assert np.abs(after - before).sum(axis=2).astype(bool).mean() > 0.001, "the picture did not change"

            # the timeline scrubbed back to step 10 (0.5 s: before its start delay): back at its first waypoint
            app.seek(10)
            wait_for(lambda: where() is not None and abs(where()[0] - 11.5) < 1e-6, 10.0, "the node scrubbed back")
            # and forward again to step 50 (2.5 s: 1.5 m walked)
            app.seek(50)
            wait_for(lambda: where() is not None and abs(where()[0] - 10.0) < 1e-6, 10.0, "the node at step 50")
            assert not errors, errors
            browser.close()
    finally:
        app.close()
