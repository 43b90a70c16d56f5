"""End to end in Debian's Chromium through Playwright: the page connects, renders, and drives the server.

No skip: if Chromium or Playwright is missing these tests fail."""

from __future__ import annotations

import io
import threading

import numpy as np
import pytest
from PIL import Image

from playground.resources import bundled_scenes_dir
from playground.web.app import App, free_port

from .browser import wait_for

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def app():
    a = App(bundled_scenes_dir() / "paper_situation_c.yaml", port=free_port())
    yield a
    a.close()


@pytest.fixture(scope="module")
def page(app, browser):
    pg = browser.new_page(viewport={"width": 1280, "height": 800})
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    sockets = []
    pg.on("websocket", lambda ws: sockets.append(ws))
    pg.goto(app.url)
    # the websocket must connect: the server sees a client and the page shows the GUI it sent
    wait_for(lambda: len(app.server.get_clients()) >= 1, 20.0, "the websocket to connect")
    pg.get_by_text("Play", exact=True).first.wait_for(state="visible", timeout=20000)
    assert sockets, "the page opened no websocket"
    pg._test_errors = errors  # type: ignore[attr-defined]
    yield pg
    pg.close()


def canvas_png(page) -> np.ndarray:
    png = page.locator("canvas").first.screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def chart_data(page, uuid: str, series: int) -> list[float]:
    return page.evaluate(
        "([u, k]) => { const t = window.__viserTestpoints && window.__viserTestpoints.uplots"
        " && window.__viserTestpoints.uplots[u]; return t ? Array.from(t.chart.data[k]) : null; }",
        [uuid, series],
    )


def test_page_connects_and_canvas_is_not_blank(page):
    page.wait_for_timeout(1500)
    img = canvas_png(page)
    assert img.shape[0] > 100 and img.shape[1] > 100
    colours = len(np.unique(img.reshape(-1, 3), axis=0))
    assert img.std() > 10 and colours > 50, f"canvas looks blank ({colours} colours, std {img.std():.1f})"
    assert not page._test_errors, page._test_errors


def test_play_moves_the_robot(app, page):
    app.reset()
    start = app.sim.pose
    before = canvas_png(page)
    page.get_by_text("Play", exact=True).first.click()
    wait_for(lambda: app.sim.t_s > 1.5, 15.0, "the simulation to advance")
    page.get_by_text("Pause", exact=True).first.click()
    wait_for(lambda: not app.playing, 5.0, "pause")
    assert app.sim.pose[0] > start[0] + 0.3
    page.wait_for_timeout(800)
    after = canvas_png(page)
    assert np.abs(after - before).sum(axis=2).astype(bool).mean() > 0.001, "the picture did not change"


def test_d_s_slider_changes_server_and_plot(app, page):
    app.reset()
    uuid = app.controls.plots["translational"]._impl.uuid
    slider = app.controls.sliders["d_s"]
    arms = 2  # series 2: tμo at the arms' height
    wait_for(lambda: chart_data(page, uuid, arms) is not None, 10.0, "the translational chart")
    page.wait_for_timeout(500)
    before = chart_data(page, uuid, arms)
    d0 = app.sim.scene.controller.d_s
    thumb = page.locator(f'[id="{slider._impl.uuid}"] [role="slider"]')
    thumb.focus()
    for _ in range(10):
        thumb.press("ArrowRight")
    wait_for(lambda: app.sim.scene.controller.d_s > d0 + 0.05, 10.0, "the server's d_s to change")
    assert app.sim.controller.p.d_s == pytest.approx(app.sim.scene.controller.d_s)
    expected = app.snapshot().control.mu_obstacle_h[1]
    wait_for(lambda: np.allclose(chart_data(page, uuid, arms), expected), 10.0, "the plot to show the new PMF")
    assert not np.allclose(before, expected)


def test_scene_picker_loads_another_scene(app, page):
    page.get_by_text("Scene", exact=True).first.wait_for()
    field = page.locator(f'[id="{app.controls.scene._impl.uuid}"]')
    if field.count() == 0:
        field = page.get_by_role("textbox").filter(has=page.locator("xpath=.")).nth(0)
    field.click()
    page.get_by_role("option", name="paper_situation_a", exact=True).click()
    wait_for(lambda: app.sim.scene.name == "Paper situation A", 10.0, "scene A to load")
    wait_for(lambda: app.controls.model.value == "circle", 5.0, "the model picker to follow")


def test_two_tabs_see_one_state_and_a_closed_tab_leaves_nothing_running(app, browser, page):
    threads = threading.active_count()
    n = len(app.server.get_clients())
    pg = browser.new_page()
    pg.goto(app.url)
    wait_for(lambda: len(app.server.get_clients()) == n + 1, 20.0, "the second tab to connect")
    pg.get_by_text("Step", exact=True).first.wait_for(state="visible", timeout=20000)
    app.reset()
    for _ in range(3):  # step in the second tab ...
        pg.get_by_text("Step", exact=True).first.click()
    wait_for(lambda: app.sim.steps == 3, 10.0, "three steps")
    text = f"t = {app.sim.t_s:.2f} s"
    # ... and the first tab shows the same episode state
    page.get_by_text(text).first.wait_for(state="visible", timeout=10000)
    pg.get_by_text(text).first.wait_for(state="visible", timeout=10000)
    pg.close()
    wait_for(lambda: len(app.server.get_clients()) == n, 20.0, "the closed tab to disconnect")
    wait_for(lambda: threading.active_count() <= threads, 10.0, "no thread left behind")
    assert app._thread is not None and app._thread.is_alive()  # the one stepping thread is still there
