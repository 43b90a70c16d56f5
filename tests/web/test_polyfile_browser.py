"""A scene whose walls come from a polygon file (``polygons: FILE``, an imported map), in Debian's Chromium:
the page draws the file's polygons as prisms, and a drag of one of them is refused with a notification that
says where they come from; the scene file is left as it was. No skip: without Chromium or Playwright this
fails."""

from __future__ import annotations

import numpy as np
import pytest
from playwright.sync_api import sync_playwright
from test_mapscene import write_room

from playground.mapscene import import_map
from playground.web.app import App, free_port

from .browser import open_page, wait_for
from .test_editor_browser import mouse_drag, screen_point
from .test_obstacle_kinds_browser import TREE_JS

pytestmark = pytest.mark.browser


def test_a_polygon_file_scene_opens_and_its_polygons_refuse_a_drag(tmp_path):
    out = import_map(
        write_room(tmp_path), tmp_path / "scenes" / "room.yaml", start=(1.0, 2.0, 0.0), goal=(7.0, 2.0),
        robot="body", polygons="file",
    )  # fmt: skip
    before = out.read_text()
    assert "polygons: room.walls.geojson" in before
    app = App(out, port=free_port())
    try:
        with sync_playwright() as p:
            browser, page, errors = open_page(p, app.url, app.server)
            names = {o.name for o in app.document.scene.obstacles}
            assert names == {"map_0", "map_1", "map_2"}
            nodes = list(app.scene3d.prism_groups)
            assert sorted(n for node in nodes for n in app.scene3d.prism_groups[node]) == sorted(names)
            wait_for(
                lambda: all((page.evaluate(TREE_JS, nodes) or {}).get(n) for n in nodes), 20.0, "the prisms in the page"
            )
            assert all(v["type"] == "MeshMessage" for v in page.evaluate(TREE_JS, nodes).values())

            # the pillar (x 2.5-3.5, y 2.2-3.2), dragged 1 m to +x: refused, said so, nothing written
            client = next(iter(app.server.get_clients().values()))
            client.camera.position = (3.0, 0.0, 6.0)
            client.camera.look_at = (3.0, 2.7, 0.0)
            wait_for(lambda: np.allclose(client.camera.look_at, (3.0, 2.7, 0.0), atol=1e-3), 10.0, "the camera")
            page.wait_for_timeout(1500)
            box = page.locator("canvas").first.bounding_box()
            pillar = next(o for o in app.document.scene.obstacles if o.polygon and min(x for x, _ in o.polygon) > 2)
            mouse_drag(page, screen_point(client, box, (3.0, 2.3, 1.5)), screen_point(client, box, (4.0, 2.3, 1.5)))
            page.get_by_text("Edit refused").first.wait_for(timeout=10000)
            assert page.get_by_text("is one of the polygons of").count() >= 1
            assert page.get_by_text("room.walls.geojson").count() >= 1
            now = next(o for o in app.document.scene.obstacles if o.name == pillar.name)
            assert (now.x_m, now.y_m, now.polygon) == (pillar.x_m, pillar.y_m, pillar.polygon)
            assert out.read_text() == before
            assert not errors, errors
            browser.close()
    finally:
        app.close()
