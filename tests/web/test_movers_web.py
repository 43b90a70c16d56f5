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
