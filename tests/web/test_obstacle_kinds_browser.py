"""Cylinders and polygon prisms in the playground, in Debian's Chromium: the page gets a cylinder node and one
merged mesh of the prisms; the mouse drags a polygon out of the merged mesh and clicks it to select it; the
"Add cylinder" button adds one to the document and to the page's 3-D scene. No skip: without Chromium or
Playwright this fails."""

from __future__ import annotations

import numpy as np
import pytest
from playwright.sync_api import sync_playwright

from playground.web.app import App, free_port

from .browser import open_page, wait_for
from .test_editor_browser import mouse_drag, screen_point

pytestmark = pytest.mark.browser

SCENE = """\
# a post and a yard with a hole
name: Kinds browser test
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 8.0, y: 0.0}
obstacles:
  - {name: post, cylinder: [0.3, 1.0], x: 3.0, y: 1.2}   # a round post
  - name: yard
    height: 0.5
    polygon: [[4.5, -2.5], [7.0, -2.5], [7.0, -0.8], [4.5, -0.8]]
    holes: [[[5.2, -2.0], [6.3, -2.0], [6.3, -1.3], [5.2, -1.3]]]
"""

#: the page's own scene tree (viser's E2E shim): node name -> message type and the props asked for
TREE_JS = """(names) => { const t = window.__viserSceneTree; if (!t) return null; const s = t.getState();
  const out = {}; for (const n of names) { const node = s[n];
    out[n] = node ? {type: node.message.type, radius: node.message.props.radius ?? null,
                     height: node.message.props.height ?? null,
                     n_vertices: node.message.props.vertices ? node.message.props.vertices.length / 3 : null}
                  : null; }
  return out; }"""


def test_cylinder_and_polygon_in_the_page_drag_click_and_add_cylinder(tmp_path):
    path = tmp_path / "kinds.yaml"
    path.write_text(SCENE, encoding="utf-8")
    app = App(path, port=free_port())  # its thread pushes every change to the page (paused)
    try:
        with sync_playwright() as p:
            browser, page, errors = open_page(p, app.url, app.server)
            page.get_by_role("button", name="Add cylinder", exact=True).wait_for(state="attached", timeout=20000)
            (node,) = app.scene3d.prism_groups  # the yard's merged prism node
            assert app.scene3d.prism_groups[node] == ("yard",)

            def tree(*names):
                return page.evaluate(TREE_JS, list(names))

            # 1. the page has the cylinder as a cylinder and the prism as a mesh
            wait_for(
                lambda: (tree("/world/obstacles/post", node) or {}).get(node) is not None,
                20.0,
                "the obstacle nodes in the page",
            )
            got = tree("/world/obstacles/post", node)
            assert got["/world/obstacles/post"] == {
                "type": "CylinderMessage",
                "radius": 0.3,
                "height": 1.0,
                "n_vertices": None,
            }
            assert got[node]["type"] == "MeshMessage" and got[node]["n_vertices"] >= 16  # 8 corners, 2 caps

            # 2. drag the yard out of the merged mesh: grab its south side's top (clear of the label), pull 1 m -x
            client = next(iter(app.server.get_clients().values()))
            client.camera.position = (5.5, -4.0, 7.0)  # above the yard, looking down
            client.camera.look_at = (5.5, -1.65, 0.0)
            wait_for(lambda: np.allclose(client.camera.look_at, (5.5, -1.65, 0.0), atol=1e-3), 10.0, "the camera")
            page.wait_for_timeout(1500)
            box = page.locator("canvas").first.bounding_box()

            def at(*q):
                return screen_point(client, box, q)

            def yard():
                return next(o for o in app.document.scene.obstacles if o.name == "yard")

            mouse_drag(page, at(6.0, -2.25, 0.5), at(5.0, -2.25, 0.5))
            wait_for(lambda: yard().x_m < -0.5, 10.0, "the yard to move")
            assert yard().x_m == pytest.approx(-1.0, abs=0.15) and yard().y_m == pytest.approx(0.0, abs=0.15)
            assert app.editor.selected == "yard"
            assert yard().polygon[0] == (4.5, -2.5)  # its points as written: x, y offset them
            assert app.sim.world.obstacle_at_point(3.7, -2.2, 0.0, 0.4) == "yard"  # the simulation followed

            # 3. a click on the merged mesh selects the polygon under the pointer
            app.editor.select(None)
            page.wait_for_timeout(1000)
            page.mouse.click(*at(5.0, -1.0, 0.5))  # the moved yard's north side
            wait_for(lambda: app.editor.selected == "yard", 10.0, "the click to select the yard")

            # 4. Add cylinder: in the document (a free spot), in the simulation and in the page
            page.get_by_role("button", name="Add cylinder", exact=True).click()
            wait_for(lambda: "cylinder" in app.document.obstacle_names(), 10.0, "the cylinder to be added")
            c = app.document.scene.obstacles[-1]
            assert c.name == "cylinder" and c.cylinder == (0.25, 1.0) and app.editor.selected == "cylinder"
            assert app.sim.scene == app.document.scene
            assert "cylinder: [0.25, 1.0]" in app.document.to_yaml()
            wait_for(
                lambda: (tree("/world/obstacles/cylinder") or {}).get("/world/obstacles/cylinder") is not None,
                10.0,
                "the new cylinder in the page",
            )
            assert tree("/world/obstacles/cylinder")["/world/obstacles/cylinder"]["radius"] == 0.25
            assert "# a round post" in app.document.to_yaml()
            assert not errors, errors
            browser.close()
    finally:
        app.close()
