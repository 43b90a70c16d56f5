"""The timeline, Compare models, the PMF rings and the offline replay in Debian's Chromium (Playwright), at a
laptop's 1280x720. No skip: if Chromium or Playwright is missing these tests fail."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from playground.resources import bundled_scenes_dir
from playground.scene import load_scene
from playground.sim import Simulator
from playground.web.app import App, free_port

from .browser import wait_for

pytestmark = pytest.mark.browser
SCENE_C = bundled_scenes_dir() / "paper_situation_c.yaml"


@pytest.fixture(scope="module")
def app():
    a = App(SCENE_C, port=free_port())
    yield a
    a.close()


@pytest.fixture(scope="module")
def page(app, browser):
    pg = browser.new_page(viewport={"width": 1280, "height": 720})
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(app.url)
    wait_for(lambda: len(app.server.get_clients()) >= 1, 20.0, "the websocket to connect")
    pg.get_by_text("Play", exact=True).first.wait_for(state="visible", timeout=20000)
    pg._test_errors = errors  # type: ignore[attr-defined]
    yield pg
    pg.close()


def canvas(page) -> np.ndarray:
    png = page.locator("canvas").first.screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def chart(page, uuid: str) -> list[list[float]] | None:
    return page.evaluate(
        "(u) => { const t = window.__viserTestpoints && window.__viserTestpoints.uplots"
        " && window.__viserTestpoints.uplots[u]; return t ? t.chart.data.map(a => Array.from(a)) : null; }",
        uuid,
    )


def test_scrubbing_to_step_k_shows_step_k_of_a_fresh_run(app, page):
    app.reset()
    for _ in range(60):
        app.step_once()
    sim = Simulator(load_scene(SCENE_C))
    recs = [sim.step() for _ in range(60)]
    wait_for(lambda: app.controls.timeline.max == 60 and app.controls.timeline.value == 60, 10.0, "the slider")
    thumb = page.locator(f'[id="{app.controls.timeline._impl.uuid}"] [role="slider"]')
    thumb.wait_for(state="visible", timeout=10000)
    thumb.focus()
    for _ in range(15):
        thumb.press("ArrowLeft")
    wait_for(lambda: app.view_step == 45, 10.0, "the timeline to show step 45")
    rec = recs[44].control  # the step that led to the state after 45 steps
    tr = app.controls.plots["translational"]._impl.uuid
    rot = app.controls.plots["rotational"]._impl.uuid
    yaw = app.controls.plots["yaw"]._impl.uuid
    n_h = len(rec.heights_m)

    def shows_step():
        t, r, y = chart(page, tr), chart(page, rot), chart(page, yaw)
        if not (t and r and y):
            return False
        return (
            all(np.allclose(t[1 + i], rec.mu_obstacle_h[i]) for i in range(n_h))
            and np.allclose(t[n_h + 3], rec.mu_mix)
            and np.allclose(r[n_h + 2], rec.rot_mu_mix)
            and int(np.argmax(y[3])) == 44
        )

    wait_for(shows_step, 10.0, "the charts to show step 45's record")
    page.get_by_text("L_a").first.wait_for(state="attached")
    snap = app.snapshot()
    assert snap.pose == recs[44].next_pose and len(snap.trail) == 46
    # the buttons step along the timeline; Play goes on from the live end
    page.get_by_text("◀ Back", exact=True).first.click()
    wait_for(lambda: app.view_step == 44, 5.0, "one step back")
    page.get_by_text("Forward ▶", exact=True).first.click()
    page.get_by_text("Forward ▶", exact=True).first.click()
    wait_for(lambda: app.view_step == 46, 5.0, "two steps on")
    page.get_by_text("Run from here", exact=True).first.click()
    wait_for(lambda: app.steps == 46 and app.view_step is None, 5.0, "the episode to restart from step 46")
    assert app.sim.pose == recs[45].next_pose
    assert not page._test_errors, page._test_errors


def test_compare_models_on_situation_c(app, page):
    app.reset()
    page.get_by_text("Compare models", exact=True).first.click()
    wait_for(lambda: app.compare and len(app.runs) == 3, 10.0, "three runs")
    app.set_speed(8.0)
    page.get_by_text("Play", exact=True).first.click()
    wait_for(lambda: app.done, 60.0, "every run to end")
    status = {m: sim.status for m, sim, _ in app.runs}
    assert status == {"by_height": "reached", "circle": "timeout", "footprint": "reached"}
    poses = {m: np.array(h.poses) for m, _, h in app.runs}
    assert poses["circle"][:, 0].max() < 2.5  # stops before obstacle 1 (x = 3 m)
    near2 = {
        m: np.degrees(np.abs(p[(p[:, 0] > 6.0) & (p[:, 0] < 7.5), 2]).max()) for m, p in poses.items() if m != "circle"
    }
    assert near2["footprint"] > 45 and near2["by_height"] < 10  # footprint turns at obstacle 2, by_height not
    # the page: the table of the three runs, the yaw of each (Fig. 7), the top view (Fig. 6)
    for m in ("by_height", "circle", "footprint"):
        page.get_by_text(m, exact=True).first.wait_for(state="attached", timeout=10000)
    page.get_by_text("timeout").first.wait_for(state="attached", timeout=10000)
    yaw = app.controls.plots["yaw"]._impl.uuid
    wait_for(
        lambda: (chart(page, yaw) or [[]]) and len(chart(page, yaw)) == 5 and len(chart(page, yaw)[0]) == 1800,
        10.0,
        "the yaw of three runs",
    )
    y = chart(page, yaw)
    # circle never turns for an obstacle: its yaw only follows the goal's bearing, a few degrees at most
    # (tests/test_paper.py, situation A)
    assert np.abs(np.asarray(y[2], dtype=float)).max() < 5.0
    assert page.locator("img").count() >= 1  # the top view
    # the timeline scrubs all runs together
    app.seek(300)
    assert [r.step for r in app.snapshot().runs] == [300, 300, 300]
    wait_for(lambda: int(np.argmax(chart(page, yaw)[4])) == 299, 10.0, "the yaw cursor at step 300")
    app.set_speed(1.0)
    page.get_by_text("Compare models", exact=True).first.click()
    wait_for(lambda: not app.compare and not app.others, 10.0, "compare off")


def test_pmf_rings_stand_at_the_lrf_heights(app, page):
    app.reset()
    for _ in range(30):
        app.step_once()
    page.wait_for_timeout(800)
    before = canvas(page)
    page.get_by_text("View & share", exact=True).first.click()
    page.get_by_text("PMFs around the robot", exact=True).first.click()
    wait_for(lambda: app.scene3d.show_rings, 10.0, "the rings to be switched on")
    snap = app.snapshot()
    heights = [s.height_m for s in app.sim.scene.sensors]
    rings = app.scene3d._rings
    wait_for(lambda: np.any(rings[0].points != 0), 5.0, "the rings to be drawn")
    for i, h in enumerate(heights):
        pts = rings[i].points
        assert rings[i].visible and pts.shape == (90, 2, 3)
        assert np.allclose(pts[:, :, 2], h)
        x, y, _ = snap.sensed_pose
        r = np.hypot(pts[:, 0, 0] - x, pts[:, 0, 1] - y)
        assert r.max() - r.min() > 0.1  # the grade varies round the robot
    page.wait_for_timeout(1500)
    assert np.abs(canvas(page) - before).sum(axis=2).astype(bool).mean() > 0.001, "no ring in the picture"
    page.get_by_text("PMFs around the robot", exact=True).first.click()
    wait_for(lambda: not app.scene3d.show_rings, 5.0, "rings off")


def test_exported_replay_plays_offline(app, browser, tmp_path):
    app.reset()
    for _ in range(120):
        app.step_once()
    path = tmp_path / "replay.html"
    path.write_bytes(app.export_replay())
    ctx = browser.new_context(viewport={"width": 1280, "height": 720})
    asked: list[str] = []

    def block(route):
        asked.append(route.request.url)
        route.abort()

    ctx.route("http://**/*", block)
    ctx.route("https://**/*", block)
    pg = ctx.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(path.as_uri())
    pg.locator("canvas").first.wait_for(state="visible", timeout=20000)
    pg.wait_for_timeout(2000)
    a = canvas(pg)
    assert a.std() > 10 and len(np.unique(a.reshape(-1, 3), axis=0)) > 50, "the replay looks blank"
    pg.wait_for_timeout(2500)
    b = canvas(pg)
    assert np.abs(a - b).sum(axis=2).astype(bool).mean() > 0.0005, "the replay does not move"
    assert not asked and not errors, (asked, errors)
    ctx.close()
