"""Editing inside the playground itself (README.md, "Editing scenes in the page", wired into "The playground
in the browser"), in Debian's Chromium: drag an obstacle of the running scene with the mouse, the simulation's
world follows, Save writes the new position into the scene file with its comments. No skip: without Chromium
or Playwright this fails."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from playwright.sync_api import sync_playwright

from playground.resources import bundled_scenes_dir
from playground.scene import load_scene
from playground.web.app import App, free_port

from .browser import open_page, wait_for
from .test_editor_browser import mouse_drag, screen_point

pytestmark = pytest.mark.browser
SCENES = bundled_scenes_dir()


def test_drag_an_obstacle_in_the_playground_then_save(tmp_path):
    path = tmp_path / "my_scene.yaml"
    shutil.copy(SCENES / "paper_situation_c.yaml", path)
    app = App(path, port=free_port(), start=False)
    try:
        with sync_playwright() as p:
            browser, page, _ = open_page(p, app.url, app.server)
            page.get_by_role("button", name="Save", exact=True).wait_for(state="attached", timeout=20000)
            client = next(iter(app.server.get_clients().values()))
            client.camera.position = (6.5, -0.5, 7.0)  # above obstacle 2, looking down
            client.camera.look_at = (6.5, 0.6, 0.0)
            wait_for(lambda: np.allclose(client.camera.look_at, (6.5, 0.6, 0.0), atol=1e-3), 10.0, "the camera")
            page.wait_for_timeout(1500)
            box = page.locator("canvas").first.bounding_box()

            def at(*q):
                return screen_point(client, box, q)

            def obstacle_2(scene):
                return next(o for o in scene.obstacles if o.name == "obstacle_2")

            # grab obstacle 2's top face (0.4 m) off-centre, clear of the gizmo's handles, pull it 1 m to -x
            mouse_drag(page, at(6.4, 0.5, 0.4), at(5.4, 0.5, 0.4))
            wait_for(lambda: obstacle_2(app.document.scene).x_m < 6.0, 10.0, "the obstacle to move")
            moved = obstacle_2(app.document.scene)
            assert moved.x_m == pytest.approx(5.5, abs=0.15) and moved.y_m == pytest.approx(0.6, abs=0.15)
            # the running simulation's geometry followed the edit
            assert obstacle_2(app.sim.scene) == moved
            sec = app.sim.world.section(0.23)
            assert sec.segments[:, [0, 2]].min() < 6.0  # the base LRF's section has the moved box
            page.get_by_role("button", name="Save", exact=True).click()
            wait_for(lambda: obstacle_2(load_scene(path)).x_m == pytest.approx(moved.x_m), 10.0, "the save")
            text = path.read_text()
            assert "# 0.25 m off the left wall, 0.4 m tall: below the arms' LRF" in text
            assert text.index("obstacle_1") < text.index("obstacle_2")  # key and item order kept
            browser.close()
    finally:
        app.close()
