"""People who walk in the page, without a browser: the 3-D scene's mover nodes are where the core's closed
form puts them at the time shown (live, scrubbed, Compare models), their paths are drawn, and an edit of a mover
reaches the running simulation."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from playground.resources import bundled_scenes_dir
from playground.web.app import App, free_port
from playground.web.scene3d import mover_path_segments


@pytest.fixture
def app(tmp_path):
    path = tmp_path / "oncoming.yaml"
    shutil.copy(bundled_scenes_dir() / "movers_corridor_oncoming.yaml", path)
    a = App(path, port=free_port(), start=False)
    yield a
    a.close()


def shown(app) -> np.ndarray:
    app.push(app.snapshot())
    return np.asarray(app.scene3d.mover_frames["person"].position, dtype=float)


def test_the_mover_node_follows_the_time_on_show(app):
    assert shown(app) == pytest.approx([11.5, 0.75, 0.0])
    recs = [app.step_once() for _ in range(60)]
    assert shown(app)[:2] == pytest.approx(app.sim.movers.positions(3.0)[0]) and shown(app)[0] == pytest.approx(9.5)
    # the step record's mover_xy is where it was when the robot sensed: one step earlier than the robot's time
    assert recs[-1].mover_xy[0] == pytest.approx(app.sim.movers.positions(59 * 0.05)[0])
    app.seek(30)
    assert shown(app)[:2] == pytest.approx(app.sim.movers.positions(1.5)[0])
    app.seek(60)
    assert shown(app)[0] == pytest.approx(9.5)
    segs = mover_path_segments(app.sim.scene.movers[0])
    assert len(segs) == len(app.sim.scene.movers[0].path) - 1 and np.all(segs[:, :, 2] > 0)


def test_compare_models_shows_the_movers_at_the_shared_time(app):
    app.set_compare(True)
    for _ in range(40):
        app.step_once()
    assert shown(app)[:2] == pytest.approx(app.sim.movers.positions(2.0)[0])
    app.seek(20)
    assert shown(app)[:2] == pytest.approx(app.sim.movers.positions(1.0)[0])
    assert all(r.sim.movers.names == ("person",) for r in app.others)


def test_a_mover_edit_reaches_the_simulation_and_the_page(app):
    app.document.set_mover("person", speed=2.0)
    assert app.sim.movers.tracks[0].spec.speed_mps == 2.0
    for _ in range(40):
        app.step_once()
    assert shown(app)[0] == pytest.approx(11.5 - 2.0 * 1.0)  # 2 m/s for the 1 s after its start delay
    name = app.editor.doc.add_mover()
    assert len(app.sim.movers) == 2
    shown(app)
    assert set(app.scene3d.mover_frames) == {"person", name} and app._movers_bound == app.scene3d.movers_version


def test_the_page_draws_the_memory_and_the_moving_hits_as_the_record_holds_them(tmp_path):
    """movers_overtaking: a person passes the robot. The hits the record judges moving are magenta, the
    remembered points grey, every one of them drawn (up to MEMORY_MAX)."""
    from playground.web.scene3d import HIT_STRIDE, MEMORY_MAX, MOVING_RGB

    path = tmp_path / "overtaking.yaml"
    shutil.copy(bundled_scenes_dir() / "movers_overtaking.yaml", path)
    a = App(path, port=free_port(), start=False)
    try:
        magenta = 0
        for _ in range(200):
            rec = a.step_once()
            a.push(a.snapshot())
            colors = np.asarray(a.scene3d._hits.colors)
            expected = 0  # the moving hits among the beams drawn (every HIT_STRIDE-th)
            for scan, m in zip(rec.scans, rec.control.moving_h):
                beams = np.zeros(len(scan.angles_rad), bool)
                beams[scan.hit] = m
                expected += int(beams[::HIT_STRIDE].sum())
            assert int((colors == MOVING_RGB).all(axis=1).sum()) == expected
            magenta += expected > 0
            pts = np.asarray(a.scene3d._memory.points)
            n_old = sum(len(u) - len(s.points_m) for u, s in zip(rec.control.points_h, rec.scans))
            assert pts.shape == (MEMORY_MAX, 3)
            sx, sy, _ = rec.pose
            away = np.hypot(pts[:, 0] - sx, pts[:, 1] - sy) > 1e-3
            assert int(away.sum()) == min(n_old, MEMORY_MAX)
        assert magenta > 20
    finally:
        a.close()
