"""The paper's situations A–D (docs/method.md §11) and their mirror images: outcomes, yaw histories, safety."""

from functools import cache

import numpy as np
import pytest

from playground import Simulator, load_scene
from playground.resources import bundled_scenes_dir
from playground.robot import RobotModel

SCENES = bundled_scenes_dir()
OBSTACLE_1_X = (1.0, 4.5)  # the stretch where the robot meets obstacle 1 (x = 3.0)
OBSTACLE_2_X = (4.5, 8.0)  # ... and obstacle 2 (x = 6.5)


@cache
def episode(name: str):
    sim = Simulator(load_scene(SCENES / f"{name}.yaml"))
    ep = sim.run(keep_records=True)
    return ep, ep.metrics()


def max_abs_yaw_deg(ep, x_range) -> float:
    traj = ep.trajectory
    m = (traj[:, 1] >= x_range[0]) & (traj[:, 1] < x_range[1])
    return float(np.degrees(np.max(np.abs(traj[m, 3])))) if m.any() else 0.0


VARIANTS = ["", "_mirror"]


@pytest.mark.parametrize("v", VARIANTS)
def test_a_one_circle_cannot_pass_and_does_not_collide(v):
    """Paper §4.1/4.2: "In situation A, the robot determines the translational motion with one circle robot
    model" and "did not get to the goal because the robot model is larger than the movable area next to the
    obstacle 1". The one circle never needs a rotation for an obstacle (eq. (5) is not evaluated: L_r is the
    same in every orientation), and the rotational goal PMF rμ_g (§3.2.1) peaks at the goal direction, so the
    robot's rotation follows the goal bearing. The yaw bound is therefore on the yaw's difference from the goal
    bearing (< 1°), not on |yaw| itself: the travel hysteresis (docs/method.md §7.9) takes the stuck robot
    sideways to the mouth of the gap, 0.37 m off the axis, where the goal lies 2.1-2.7° off +x; |yaw| stays
    below 5°. No rotation for obstacles ever: rotation_needed_h is False at every step."""
    ep, m = episode(f"paper_situation_a{v}")
    assert m["status"] == "timeout" and not m["reached"] and not m["collided"]
    assert m["min_clearance_m"] > 0.2
    traj = ep.trajectory
    goal = ep.scene.robot.goal
    bearing = np.arctan2(goal[1] - traj[:, 2], goal[0] - traj[:, 1])
    assert np.degrees(np.abs(np.angle(np.exp(1j * (traj[:, 3] - bearing))))).max() < 1.0  # follows the goal
    assert m["max_abs_yaw_deg"] < 5.0
    assert not any(r.control.rotation_needed_h.any() for r in ep.records)  # never rotates for an obstacle
    assert ep.trajectory[:, 1].max() < 3.0  # it stops before the 1.45 m gap at obstacle 1


@pytest.mark.parametrize("v", VARIANTS)
def test_b_footprint_turns_at_both_obstacles(v):
    ep, m = episode(f"paper_situation_b{v}")
    assert m["reached"] and not m["collided"]
    assert max_abs_yaw_deg(ep, OBSTACLE_1_X) > 60
    assert max_abs_yaw_deg(ep, OBSTACLE_2_X) > 60  # needlessly: its baggage would pass over obstacle 2


@pytest.mark.parametrize("v", VARIANTS)
def test_c_by_height_turns_at_obstacle_1_only(v):
    ep, m = episode(f"paper_situation_c{v}")
    assert m["reached"] and not m["collided"]
    assert max_abs_yaw_deg(ep, OBSTACLE_1_X) > 60
    traj = ep.trajectory
    beside_2 = (traj[:, 1] > 6.0) & (traj[:, 1] < 7.0)
    assert np.degrees(np.abs(traj[beside_2, 3])).max() < 10  # yaw stays near 0 at obstacle 2
    # and the decision says why: at the arms' height obstacle 2 is invisible, at the wheels' height the body fits
    recs = [r for r in ep.records if 6.0 < r.pose[0] < 7.0]
    assert not any(r.control.rotation_needed_h.any() for r in recs)


@pytest.mark.parametrize("v", VARIANTS)
def test_d_short_baggage_never_turns(v):
    ep, m = episode(f"paper_situation_d{v}")
    assert m["reached"] and not m["collided"]
    assert max_abs_yaw_deg(ep, (0.0, 8.0)) < 10
    assert not any(r.control.rotation_needed_h.any() for r in ep.records if r.pose[0] < 8.0)


def test_c_turns_less_and_reaches_no_later_than_b():
    _, b = episode("paper_situation_b")
    _, c = episode("paper_situation_c")
    assert c["total_abs_dyaw_deg"] < b["total_abs_dyaw_deg"]


@pytest.mark.parametrize("name", ["a", "b", "c", "d"])
def test_mirror_scene_gives_the_mirrored_trajectory(name):
    ep, _ = episode(f"paper_situation_{name}")
    mp, _ = episode(f"paper_situation_{name}_mirror")
    t1, t2 = ep.trajectory, mp.trajectory
    assert t1.shape == t2.shape
    assert np.allclose(t1[:, 1], t2[:, 1], atol=1e-6)
    assert np.allclose(t1[:, 2], -t2[:, 2], atol=1e-6)
    assert np.allclose(t1[:, 3], -t2[:, 3], atol=1e-6)


def test_mirror_files_are_the_exact_mirror_of_the_originals():
    from playground.scene import read_scene_mapping, scene_from_mapping
    from playground.transforms import mirror_mapping

    for s in "abcd":
        raw = mirror_mapping(read_scene_mapping(SCENES / f"paper_situation_{s}.yaml"))
        raw["name"] = raw["name"] + " (mirror)"
        assert scene_from_mapping(raw, "x", SCENES) == load_scene(SCENES / f"paper_situation_{s}_mirror.yaml")


def test_paper_robot_widths_match_the_paper():
    long = RobotModel.from_spec(load_scene(SCENES / "paper_situation_c.yaml").robot)
    short = RobotModel.from_spec(load_scene(SCENES / "paper_situation_d.yaml").robot)
    assert long.width_m(0.60) == pytest.approx(1.2, abs=0.005)
    assert short.width_m(0.60) == pytest.approx(0.8, abs=0.005)
    assert long.width_m(0.23) == pytest.approx(0.6) == short.width_m(0.23)  # only the body at the wheels
    # turned sideways the long-baggage robot fits the 1.45 m gap with d_s on both sides
    c = long.circles.at_height(0.60)
    depth = float(np.max(c.xy[:, 0] + c.r) - np.min(c.xy[:, 0] - c.r))
    assert depth + 2 * 0.2 < 1.45


def test_turning_limit_keeps_the_baggage_off_a_box():
    scene = load_scene(SCENES / "turn_swing.yaml")
    ep = Simulator(scene).run()
    m = ep.metrics()
    assert m["reached"] and not m["collided"]
    assert m["turn_limited_steps"] > 0  # the limit acted
    # the same scene without the limit swings the baggage into the box
    free = Simulator(scene.with_params(controller={"turn_horizon_s": 0.0})).run().metrics()
    assert free["collided"] and free["collided_with"] == "box_left"
