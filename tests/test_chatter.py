"""Travel hysteresis, the FOV margin and the stuck recovery (docs/method.md, "Chatter").

A plain argmax of tμ_mix alternates every step between two near-equal ways round a row of posts: moving along
φ_out turns the goal bearing away from it (and nears the obstacles on that side), so the other way wins the
next step. ``OFF`` switches the additions off, which is the controller as it was before them."""

import math
from pathlib import Path

import numpy as np
import pytest

from playground import Simulator, fpm
from playground.clutter import PAPER_ROBOT
from playground.scene import SceneError, load_scene, scene_from_mapping
from playground.sim import direction_reversals

OFF = {"travel_hold": 0.0, "reverse_penalty": 0.0, "fov_margin_deg": 0.0, "stuck_window": 0.0}
NO_ACCEL = {"accel_max": 0.0, "alpha_max": 0.0}  # the base without acceleration limits, as before them


def robot(controller: dict) -> dict:
    """The paper's robot; with the additions off (``OFF``), also without the acceleration limits."""
    limits = {**PAPER_ROBOT.get("limits", {}), **(NO_ACCEL if controller is OFF else {})}
    return {**PAPER_ROBOT, "limits": limits}


def longest_reversal_run_s(phi_out, dt=0.05) -> float:
    best = run = 0
    for r in direction_reversals(phi_out):
        run = run + 1 if r else 0
        best = max(best, run)
    return best * dt


def posts_row(controller: dict, model: str = "by_height") -> dict:
    """A row of 0.25 m posts across the way (x = 2, y = −1.8 … 1.8), the goal beyond and a little left."""
    obstacles = [
        {"name": "wall_left", "box": [12, 0.1, 1.5], "x": 4, "y": 4.05},
        {"name": "wall_right", "box": [12, 0.1, 1.5], "x": 4, "y": -4.05},
        {"name": "wall_back", "box": [0.1, 8, 1.5], "x": -1.05, "y": 0},
    ]
    for k, y in enumerate(np.arange(-1.8, 1.8 + 1e-9, 0.3)):
        obstacles.append({"name": f"post_{k}", "box": [0.25, 0.25, 1.0], "x": 2.0, "y": round(float(y), 3)})
    return {
        "name": "posts row",
        "robot": {"start": {"x": 0, "y": 0, "yaw_deg": 0}, "goal": {"x": 7.0, "y": 0.3}, **robot(controller)},
        "controller": {"model": model, **controller},
        "sim": {"max_time": 40.0},
        "obstacles": obstacles,
    }


@pytest.mark.parametrize("model", ["by_height", "circle"])
def test_a_row_of_posts_made_the_plain_argmax_chatter_and_the_hysteresis_passes_it(model):
    before = Simulator(scene_from_mapping(posts_row(OFF, model), "x")).run(keep_records=True)
    m = before.metrics()
    assert m["status"] == "timeout"
    phi = [r[5] for r in before.rows]
    assert longest_reversal_run_s(phi) > 10.0 and m["direction_reversals"] > 500
    # the mechanism: during the chatter the two ways' grades are within 1 % of each other
    rec = before.records[-1].control
    far = fpm.angular_distance(rec.phi_rad, rec.phi_out_rad) > math.radians(90)
    best, other = rec.mu_mix.max(), rec.mu_mix[far].max()
    assert other > 0.99 * best

    after = Simulator(scene_from_mapping(posts_row({}, model), "x")).run()
    m = after.metrics()
    assert m["reached"] and not m["collided"]
    assert longest_reversal_run_s([r[5] for r in after.rows]) <= 2.0
    assert m["direction_reversals"] < 10


def blind_sector(controller: dict) -> dict:
    """The goal 140° to the left (outside the ±120° view), a box 0.9 m behind the robot it has never seen."""
    g, b = math.radians(140.0), math.radians(170.0)
    goal = {"x": 6 * math.cos(g), "y": 6 * math.sin(g)}
    behind = {"name": "box_behind", "box": [0.3, 0.3, 1.0], "x": 0.9 * math.cos(b), "y": 0.9 * math.sin(b)}
    return {
        "name": "blind sector",
        "robot": {"start": {"x": 0, "y": 0, "yaw_deg": 0}, "goal": goal, **robot(controller)},
        "controller": {"model": "by_height", **controller},
        "sim": {"max_time": 20.0},
        "obstacles": [behind, {"name": "post_front", "box": [0.3, 0.3, 1.0], "x": 1.2, "y": 0.0}],
    }


def test_travel_along_the_view_edge_backed_into_an_unseen_box_and_the_margin_keeps_off_it():
    before = Simulator(scene_from_mapping(blind_sector(OFF), "x")).run().metrics()
    assert before["collided"] and before["collided_with"] == "box_behind"
    after = Simulator(scene_from_mapping(blind_sector({}), "x")).run().metrics()
    assert not after["collided"] and after["reached"]


def test_travel_weight_favours_the_previous_direction_and_penalises_reversing():
    phi = fpm.direction_grid(math.radians(1.0))
    w = fpm.travel_weight(phi, 0.5, 0.15, math.radians(45.0), 0.3)
    k_prev = int(np.abs(phi - 0.5).argmin())
    assert w[k_prev] == pytest.approx(1.15, abs=0.01)
    assert np.all(w[fpm.angular_distance(phi, 0.5) > math.pi / 2] == pytest.approx(0.7))
    # it only reorders directions: a closed direction (grade 0) stays closed, and v is the plain eq. (4)
    mu = np.where(np.abs(phi - 0.5) < 0.05, 0.0, 0.5)
    phi_out, v, k = fpm.defuzzify_translation(mu, phi, 0.0, 0.5, 0.0, weight=w)
    assert mu[k] > 0 and v == pytest.approx(0.25)


def test_fov_taper_falls_to_zero_at_the_view_edge():
    phi = fpm.direction_grid(math.radians(1.0))
    t = fpm.fov_taper(phi, math.radians(240.0), math.radians(20.0))
    assert t[np.abs(phi) <= math.radians(99.5)].min() == 1.0
    assert t[np.abs(phi) >= math.radians(120)].max() == 0.0
    assert t[int(np.abs(phi - math.radians(110)).argmin())] == pytest.approx(0.5, abs=0.06)


def test_the_stuck_recovery_is_recorded():
    # the paper's situation A robot cannot pass anywhere: it gets stuck, and says so
    from playground import load_scene

    scene = load_scene("paper_situation_a")
    ep = Simulator(scene).run(keep_records=True)
    m = ep.metrics()
    assert m["stuck_s"] > 0 and m["recoveries"] >= 1
    assert any(r.control.recovery == "switch" for r in ep.records)


@pytest.mark.parametrize(
    "key,value",
    [
        ("travel_hold", 1.5),
        ("accel_max", -1.0),
        ("reverse_penalty", -0.1),
        ("fov_margin_deg", 120),
        ("stuck_window", -1),
        ("recovery", 100),
        ("travel_hold_deg", 0),
    ],
)
def test_new_parameters_are_validated(key, value):
    mp = posts_row({} if key == "accel_max" else {key: value})
    if key == "accel_max":
        mp["robot"]["limits"] = {key: value}
    with pytest.raises(SceneError, match=key):
        scene_from_mapping(mp, "x")


def test_the_command_keeps_the_acceleration_limits_of_the_base():
    """docs/method.md §7.9: the velocity vector grows by at most accel_max·dt a step (braking is never limited)
    and ω changes by at most alpha_max·dt unless the turning limit cuts it; the record keeps the FPM's φ_out."""
    scene = scene_from_mapping(posts_row({}, "footprint"), "x")
    lim, dt = scene.robot.limits, scene.sim.dt
    ep = Simulator(scene).run(keep_records=True)
    rows = np.array([r[:8] for r in ep.rows])
    vel = rows[:, 4:5] * np.column_stack([np.cos(rows[:, 3] + rows[:, 5]), np.sin(rows[:, 3] + rows[:, 5])])
    speed = np.hypot(*vel.T)
    assert np.all(np.diff(speed) <= lim.accel_max * dt + 1e-9)
    dw = np.abs(np.diff(rows[:, 6]))
    free = np.array([not r.control.turn_limited for r in ep.records[1:]])
    assert np.all(dw[free] <= lim.alpha_max * dt + 1e-9)
    assert any(r.control.phi_out_rad != r.control.phi_cmd_rad for r in ep.records)  # the limit did act


def test_the_command_never_goes_where_the_obstacle_grade_is_zero():
    """Any motion stays in what the sensors see or the memory holds: v_cmd ≤ eq. (4) of tμ_o(φ_cmd)."""
    scene = scene_from_mapping(blind_sector({}), "x")
    lim = scene.robot.limits
    ep = Simulator(scene).run(keep_records=True)
    for r in ep.records:
        c = r.control
        k = int(np.abs(fpm.wrap(c.phi_rad - c.phi_cmd_rad)).argmin())
        assert c.v_cmd <= c.mu_obstacle[k] * (lim.v_max - lim.v_min) + lim.v_min + 1e-9


def test_mirror_ties_go_to_the_goal_side():
    phi = fpm.direction_grid(math.radians(1.0))
    score = np.where(np.abs(np.abs(phi) - math.radians(40)) < 1e-9, 1.0, 0.5)  # two equal peaks at ±40°
    left = fpm.best_direction(score, phi, 0.0, goal_rad=math.radians(5))
    right = fpm.best_direction(score, phi, 0.0, goal_rad=math.radians(-5))
    assert phi[left] == pytest.approx(math.radians(40)) and phi[right] == pytest.approx(math.radians(-40))


DATA = Path(__file__).parent / "data"


def test_a_slow_robot_no_longer_slides_into_a_post_it_forgot():
    """tests/data/posts_blind_slide.yaml (seed 4086 of the posts fields): remembering by time alone, the robot,
    slowed for seconds among the posts, slides sideways into a post behind it, outside its ±120° view, last seen
    seconds before; remembering by travel (the default, docs/method.md §7.5) it keeps the post and does not."""
    path = DATA / "posts_blind_slide.yaml"
    sim = Simulator(load_scene(path, overrides=["controller.memory_travel=0", "controller.memory_spacing=0"]))
    recs = []
    while not sim.done:
        recs.append(sim.step())
    assert sim.status == "collided" and recs[-1].nearest_obstacle == "post_4"
    post = next(o for o in sim.scene.obstacles if o.name == "post_4")
    x, y, yaw = recs[-1].next_pose
    bearing = math.degrees(fpm.wrap(math.atan2(post.y_m - y, post.x_m - x) - yaw))
    assert abs(bearing) > 120.0  # it hit what it could not see
    seen = [
        r.t_s
        for r in recs
        if abs(math.degrees(fpm.wrap(math.atan2(post.y_m - r.pose[1], post.x_m - r.pose[0]) - r.pose[2]))) <= 120
    ]
    assert recs[-1].t_s - max(seen) > 2.0  # longer ago than memory: 2 s
    ep = Simulator(load_scene(path)).run()
    assert ep.status != "collided"
    assert ep.metrics()["min_clearance_m"] > 0.0
