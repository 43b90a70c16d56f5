"""The web playground without a browser: GUI handles drive the simulation; panels show the step records."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest

from playground.resources import bundled_scenes_dir
from playground.scene import SceneError
from playground.web import panels
from playground.web.app import App, free_port


@pytest.fixture
def app():
    a = App(bundled_scenes_dir() / "paper_situation_c.yaml", port=free_port(), start=False)
    yield a
    a.close()


def test_sliders_change_the_controller_parameters(app):
    c = app.controls
    c.sliders["d_s"].value = 0.35
    assert app.sim.controller.p.d_s == pytest.approx(0.35)
    assert app.sim.scene.controller.d_s == pytest.approx(0.35)
    c.sliders["zeta_deg"].value = 20.0
    assert app.sim.controller.p.zeta_rad == pytest.approx(math.radians(20.0))
    c.sliders["v_max"].value = 0.8
    assert app.sim.controller.limits.v_max == pytest.approx(0.8)
    c.sliders["influence"].value = 3.0
    assert app.sim.controller.p.influence == pytest.approx(3.0)
    # a parameter change is no geometry change: the robot keeps its pose, no rebuild
    assert app.geometry_version == 0


def test_model_and_geometry_sliders_rebuild_but_keep_the_pose(app):
    app.step_once()
    pose = app.sim.pose
    app.controls.model.value = "circle"
    assert app.sim.controller.p.model == "circle"
    assert all(len(c) == 1 for c in app.sim.controller.circles_h)
    hand_before = app.sim.robot.parts[1].shape.bounds
    app.controls.sliders["arm_angle_deg"].value = 5.0
    assert app.sim.scene.robot.arms.angle_rad == pytest.approx(math.radians(5.0))
    assert app.sim.robot.parts[1].shape.bounds != hand_before
    assert app.sim.pose == pose
    assert app.geometry_version == 2


def test_obstacle_folder_height_reaches_another_sensor(app):
    names = {o.name for o in app.sim.scene.obstacles}
    assert "obstacle_2" in names
    idx = [o.name for o in app.sim.scene.obstacles].index("obstacle_2")
    arms = [s.name for s in app.sim.scene.sensors].index("arms")
    assert idx not in set(app.sim.sections[arms].owner.tolist())  # 0.4 m: below the arms' LRF
    folder = app.controls.obstacle_handles[idx]
    height = next(h for h in folder._children.values() if getattr(h, "label", "") == "height [m]")
    height.value = 0.8
    assert app.sim.scene.obstacles[idx].box[2] == pytest.approx(0.8)
    assert idx in set(app.sim.sections[arms].owner.tolist())


def test_play_advances_and_reset_restores_the_start(app):
    start = app.sim.pose
    app.controls.run.value = "Play"
    assert app.playing
    t0 = time.perf_counter()
    app.tick(t0)
    n = app.tick(t0 + 1.0)  # one wall second at x1
    assert n == 20 and app.sim.t_s == pytest.approx(1.0)
    assert app.sim.pose[0] > start[0] + 0.2
    app.controls.run.value = "Pause"
    assert app.tick(t0 + 2.0) == 0
    app.controls.speed.value = "x4"
    app.controls.run.value = "Play"
    app.tick(t0 + 3.0)
    assert app.tick(t0 + 3.5) == 40  # 0.5 s at x4
    app.controls.run.value = "Step"
    assert not app.playing
    app.controls.run.value = "Reset"
    assert app.sim.pose == start and app.sim.t_s == 0.0 and app.sim.status == "running"
    snap = app.snapshot()
    assert len(snap.trail) == 1 and snap.yaw_t == ()


def test_panel_data_equal_the_step_record(app):
    for _ in range(60):
        rec = app.step_once()
    app.push(app.snapshot())
    c = rec.control
    tr = app.controls.plots["translational"].data
    np.testing.assert_array_equal(tr[0], np.degrees(c.phi_rad))
    H = len(c.heights_m)
    for i in range(H):
        np.testing.assert_array_equal(tr[1 + i], c.mu_obstacle_h[i])
    np.testing.assert_array_equal(tr[1 + H], c.mu_obstacle)
    np.testing.assert_array_equal(tr[2 + H], c.mu_goal)
    np.testing.assert_array_equal(tr[3 + H], c.mu_mix)
    k = int(np.argmax(tr[4 + H]))
    assert c.phi_rad[k] == pytest.approx(c.phi_out_rad, abs=1e-9)
    ro = app.controls.plots["rotational"].data
    for i in range(H):
        np.testing.assert_array_equal(ro[1 + i], c.rot_mu_obstacle_h[i])
    np.testing.assert_array_equal(ro[1 + H], c.rot_mu_goal)
    np.testing.assert_array_equal(ro[2 + H], c.rot_mu_mix)
    assert int(np.argmax(ro[4 + H])) == int(np.argmin(np.abs(c.phi_rad - c.psi_ori_rad)))
    # h(ψ) scaled by the window width: same shape, within [0, 1]
    np.testing.assert_allclose(ro[3 + H] / ro[3 + H].max(), c.h / c.h.max())
    assert ro[3 + H].max() <= 1.0 + 1e-9
    yaw = app.controls.plots["yaw"].data
    assert len(yaw[0]) == 60 and yaw[1][-1] == pytest.approx(math.degrees(rec.pose[2]))
    md = app.controls.readout.content
    assert f"{c.movable_width_h[0]:.2f}" in md and f"{c.v:.3f}" in md


def test_a_paused_edit_replots_without_stepping(app):
    app.push(app.snapshot())
    before = np.array(app.controls.plots["translational"].data[1])
    t = app.sim.t_s
    app.controls.sliders["d_s"].value = 0.45
    app.push(app.snapshot())
    after = app.controls.plots["translational"].data[1]
    assert app.sim.t_s == t
    assert not np.array_equal(before, after)


def test_scene_picker_loads_another_scene(app):
    app.controls.scene.value = "paper_situation_a"
    assert app.sim.scene.name == "Paper situation A"
    assert app.controls.model.value == "circle"
    assert app.sim.controller.p.model == "circle"  # syncing the widgets did not apply anything back
    assert len(app.controls.obstacle_handles) == len(app.sim.scene.obstacles)
    app.push(app.snapshot())


def test_bad_parameter_is_refused_with_the_field(app):
    with pytest.raises(SceneError, match="influence"):
        app.set_param("d_s", 2.5)  # influence is 2.0
    assert app.sim.controller.p.d_s == pytest.approx(0.2)
    with pytest.raises(SceneError, match="unknown parameter"):
        app.set_param("nope", 1.0)


def test_status_text_names_the_outcome():
    s = panels.status_markdown("collided", 12.3, -0.01, -0.01, "baggage", "obstacle_2", False, 1.0)
    assert "COLLIDED" in s and "obstacle_2" in s and "baggage" in s and "12.30" in s
    assert "Reached" in panels.status_markdown("reached", 34.25, 0.3, 0.14, "body", "wall_left", False, 1.0)
    assert "Timed out" in panels.status_markdown("timeout", 90, 0.3, 0.14, None, None, False, 1.0)


def test_background_thread_runs_episode_to_the_end_and_stops_cleanly():
    a = App(bundled_scenes_dir() / "paper_situation_d.yaml", port=free_port())
    try:
        a.set_speed(64.0)
        a.play()
        deadline = time.time() + 120  # generous: the machine may be loaded
        while not a.sim.done and time.time() < deadline:
            time.sleep(0.1)
        assert a.sim.status == "reached"
        # the stepper's last push reaches the page after the step that ended the episode: wait for it
        while ("Reached the goal" not in a.controls.status.content or a.playing) and time.time() < deadline:
            time.sleep(0.05)
        assert not a.playing and a.last_error is None and a.pushes > 2
        assert "Reached the goal" in a.controls.status.content
    finally:
        a.close()
    assert not any(t.name == "playground-stepper" and t.is_alive() for t in threading.enumerate())


def test_mesh_scene_builds_and_obstacle_shading_follows_sensor_reach(app):
    from playground.web.scene3d import obstacle_reach, obstacle_rgb

    app.controls.scene.value = "table_top_collision"
    assert app.sim.scene.source.name == "table_top_collision.yaml"
    snap = app.snapshot()
    app.push(snap)  # mesh obstacles go through add_mesh_simple
    reach = obstacle_reach(app.sim)
    assert len(reach) == len(app.sim.scene.obstacles)
    n = len(app.sim.scene.sensors)
    for r in reach:
        rgb = obstacle_rgb(r, n)
        if not r:
            assert rgb == (225, 60, 60)  # invisible to every sensor: red
        elif len(r) == n:
            assert rgb == (150, 150, 155)
    assert app.scene3d.geometry_version == snap.geometry_version


def test_apply_scene_from_an_editor_keeps_the_pose_and_rebuilds_folders(app):
    from dataclasses import replace

    app.step_once()
    pose = app.sim.pose
    scene = app.sim.scene
    moved = replace(scene, obstacles=scene.obstacles[:-1])  # an editor deleted the last obstacle
    app.apply_scene(moved)
    assert app.sim.pose == pose and len(app.sim.scene.obstacles) == len(scene.obstacles) - 1
    assert len(app.controls.obstacle_handles) == len(moved.obstacles)
    app.push(app.snapshot())
    assert app.scene3d.geometry_version == app.geometry_version
