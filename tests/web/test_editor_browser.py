"""The scene editor end to end in Debian's Chromium through Playwright: drag an obstacle with the mouse in
the page, save, and the file on disk has the new position; an invalid upload shows its error in the page and
writes nothing. No skip: without Chromium or Playwright these tests fail."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import viser
from playwright.sync_api import sync_playwright

from playground.editing import SceneDocument
from playground.scene import load_scene
from playground.web.app import free_port
from playground.web.editor import Editor

pytestmark = pytest.mark.browser

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]

SCENE = """\
# a crate to drag about
name: Editor test
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
obstacles:
  - {name: crate, box: [1.2, 1.2, 0.6], x: 3.0, y: 1.5}   # keep this comment
"""


def wait_for(cond, timeout=15.0, what="condition"):
    end = time.time() + timeout
    while time.time() < end:
        if cond():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")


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
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        pg = browser.new_page(viewport={"width": 1280, "height": 800})
        pg.goto(f"http://127.0.0.1:{editor.server.get_port()}")
        wait_for(lambda: len(editor.server.get_clients()) >= 1, 20.0, "the websocket to connect")
        pg.get_by_role("button", name="Save", exact=True).wait_for(state="visible", timeout=20000)
        yield pg
        browser.close()


def screen_point(client, canvas_box, point) -> tuple[float, float]:
    """Where a world point is in the page: the client's own camera (OpenCV convention: +z looks, +y down)."""
    cam = client.camera
    w, x, y, z = cam.wxyz
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    p = R.T @ (np.asarray(point, float) - np.asarray(cam.position, float))
    f = (canvas_box["height"] / 2) / math.tan(cam.fov / 2)
    return (canvas_box["x"] + canvas_box["width"] / 2 + f * p[0] / p[2],
            canvas_box["y"] + canvas_box["height"] / 2 + f * p[1] / p[2])


def test_drag_obstacle_with_the_mouse_then_save(editor, page):
    client = next(iter(editor.server.get_clients().values()))
    wait_for(lambda: np.allclose(client.camera.look_at, (3.0, 1.5, 0.0), atol=1e-3), 10.0, "the camera")
    page.wait_for_timeout(1000)  # the first frames (software WebGL)
    box = page.locator("canvas").first.bounding_box()
    # grab the crate's top face left of and below its centre (clear of the gizmo's handles, which point to +x, +y)
    x0, y0 = screen_point(client, box, (2.8, 1.3, 0.6))
    x1, y1 = screen_point(client, box, (1.8, 0.8, 0.6))  # 1 m to -x, 0.5 m to -y
    page.mouse.move(x0, y0)
    page.mouse.down()
    for i in range(1, 13):
        page.mouse.move(x0 + (x1 - x0) * i / 12, y0 + (y1 - y0) * i / 12)
        page.wait_for_timeout(40)
    page.mouse.up()

    def crate():
        return next(o for o in editor.doc.scene.obstacles if o.name == "crate")

    wait_for(lambda: crate().x_m < 2.5, 10.0, "the crate to move")
    assert editor.selected == "crate"
    o = crate()
    assert o.x_m == pytest.approx(2.0, abs=0.15) and o.y_m == pytest.approx(1.0, abs=0.15)
    assert editor.doc.dirty
    page.get_by_role("button", name="Save", exact=True).click()
    path = editor.folder / "edit_me.yaml"
    wait_for(lambda: load_scene(path).obstacles[0].x_m < 2.5, 10.0, "the file to be saved")
    saved = load_scene(path).obstacles[0]
    assert (saved.x_m, saved.y_m) == pytest.approx((o.x_m, o.y_m))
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
    assert "obstacles[0].box[0]" in editor.last_message
    assert editor.doc.scene == scene_before
    assert {p.name: p.read_bytes() for p in editor.folder.iterdir()} == before
