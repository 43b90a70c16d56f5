"""The scene editor end to end in Debian's Chromium through Playwright: drag an obstacle with the mouse in
the page, save, and the file on disk has the new position; an invalid upload shows its error in the page and
writes nothing. No skip: without Chromium or Playwright these tests fail."""

from __future__ import annotations

import math

import numpy as np
import pytest
import viser
from playwright.sync_api import sync_playwright

from playground.editing import SceneDocument
from playground.scene import load_scene
from playground.web.app import free_port
from playground.web.editor import Editor

from .browser import open_page, wait_for

pytestmark = pytest.mark.browser

SCENE = """\
# a crate to drag about
name: Editor test
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
obstacles:
  - {name: crate, box: [1.2, 1.2, 0.6], x: 3.0, y: 1.5}   # keep this comment
"""


@pytest.fixture(scope="module")
def editor(tmp_path_factory):
    folder = tmp_path_factory.mktemp("scenes")
    (folder / "edit_me.yaml").write_text(SCENE, encoding="utf-8")
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    server.initial_camera.position = (3.0, -3.0, 7.0)  # above, looking down at the crate
    server.initial_camera.look_at = (3.0, 1.5, 0.0)
    server.scene.add_grid("/floor", width=12, height=8, position=(3.0, 0.0, 0.0))
    ed = Editor(server, SceneDocument.open(folder / "edit_me.yaml"))
    ed.folder = folder
    yield ed
    server.stop()


@pytest.fixture(scope="module")
def page(editor):
    with sync_playwright() as p:
        browser, pg, _ = open_page(p, f"http://127.0.0.1:{editor.server.get_port()}", editor.server, (1100, 700))
        pg.get_by_role("button", name="Save", exact=True).wait_for(state="visible", timeout=20000)
        yield pg
        browser.close()


def screen_point(client, canvas_box, point) -> tuple[float, float]:
    """Where a world point is in the page: the client's own camera (OpenCV convention: +z looks, +y down)."""
    cam = client.camera
    w, x, y, z = cam.wxyz
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    p = R.T @ (np.asarray(point, float) - np.asarray(cam.position, float))
    f = (canvas_box["height"] / 2) / math.tan(cam.fov / 2)
    return (
        canvas_box["x"] + canvas_box["width"] / 2 + f * p[0] / p[2],
        canvas_box["y"] + canvas_box["height"] / 2 + f * p[1] / p[2],
    )


def mouse_drag(page, a, b, steps=5):
    page.mouse.move(*a)
    page.mouse.down()
    for i in range(1, steps + 1):  # each move waits for a frame of software WebGL: few steps
        page.mouse.move(a[0] + (b[0] - a[0]) * i / steps, a[1] + (b[1] - a[1]) * i / steps)
    page.mouse.up()


def test_drag_obstacle_and_gizmo_with_the_mouse_then_save(editor, page):
    client = next(iter(editor.server.get_clients().values()))
    wait_for(lambda: np.allclose(client.camera.look_at, (3.0, 1.5, 0.0), atol=1e-3), 10.0, "the camera")
    page.wait_for_timeout(1000)  # the first frames (software WebGL)
    box = page.locator("canvas").first.bounding_box()

    def at(*p):
        return screen_point(client, box, p)

    def crate():
        return next(o for o in editor.doc.scene.obstacles if o.name == "crate")

    # 1. drag the crate itself (a node drag): grab its top face left of and below the centre (clear of the
    # gizmo, whose handles point to +x and +y) and pull it 1 m to -x and 0.5 m to -y
    mouse_drag(page, at(2.8, 1.3, 0.6), at(1.8, 0.8, 0.6))
    wait_for(lambda: crate().x_m < 2.5, 10.0, "the crate to move")
    assert editor.selected == "crate"
    o = crate()
    assert o.x_m == pytest.approx(2.0, abs=0.15) and o.y_m == pytest.approx(1.0, abs=0.15)
    # 2. drag the transform gizmo's x arrow where it reaches past the crate's edge: pulled 0.6 m along +x and
    # 0.4 m along +y, the arrow moves the crate along x only (a drag of the crate itself would follow y too)
    page.wait_for_timeout(500)
    tip = o.x_m + 0.8 * editor.gizmo.scale
    assert tip > o.x_m + 0.6 + 0.1, "the arrow should reach past the crate"
    mouse_drag(page, at(tip, o.y_m, 0.6), at(tip + 0.6, o.y_m + 0.4, 0.6))
    wait_for(lambda: crate().x_m > o.x_m + 0.3, 10.0, "the gizmo drag to move the crate")
    moved = crate()
    assert moved.x_m == pytest.approx(o.x_m + 0.6, abs=0.15)
    assert moved.y_m == pytest.approx(o.y_m, abs=0.02) and moved.yaw_rad == pytest.approx(0.0, abs=1e-6)
    assert editor.doc.dirty
    # 3. save: the file on disk has the new position, and the comments
    page.get_by_role("button", name="Save", exact=True).click()
    path = editor.folder / "edit_me.yaml"
    wait_for(lambda: load_scene(path).obstacles[0].x_m == pytest.approx(moved.x_m), 10.0, "the file to be saved")
    saved = load_scene(path).obstacles[0]
    assert (saved.x_m, saved.y_m) == pytest.approx((moved.x_m, moved.y_m))
    text = path.read_text()
    assert "# keep this comment" in text and "# a crate to drag about" in text
    page.get_by_text("Saved edit_me.yaml").wait_for(timeout=5000)


def test_invalid_upload_shows_the_error_and_writes_nothing(editor, page, tmp_path):
    before = {p.name: p.read_bytes() for p in editor.folder.iterdir()}
    scene_before = editor.doc.scene
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCENE.replace("box: [1.2, 1.2, 0.6]", "box: [-1.2, 1.2, 0.6]"), encoding="utf-8")
    page.locator(f'[id="file_upload_{editor.upload_btn._impl.uuid}"]').set_input_files(str(bad))
    page.get_by_text("expected a positive number, got -1.2").first.wait_for(timeout=10000)
    page.get_by_text("Edit refused").first.wait_for(timeout=5000)  # and a notification
    assert "obstacles[0].box[0]" in editor.last_message
    assert editor.doc.scene == scene_before
    assert {p.name: p.read_bytes() for p in editor.folder.iterdir()} == before
