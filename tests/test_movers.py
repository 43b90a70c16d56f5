"""Movers (people who walk): positions by hand, what the LRF sees of them, collisions reported as a mover's,
determinism, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from playground import Simulator, loads_scene
from playground.movers import MoverTrack, cast_circles
from playground.scene import SceneError
from playground.specs import MoverSpec

HEAD = """
name: movers
robot: {start: {x: 0, y: 0}, goal: {x: 8, y: 0}, limits: {v_max: %s}}
obstacles: []
movers:
"""


def scene(*movers: str, v_max: float = 0.5, extra: str = ""):
    return loads_scene(HEAD % v_max + "".join(f"  - {m}\n" for m in movers) + extra, "movers.yaml")


def test_a_mover_crosses_the_robots_path_when_computed_by_hand():
    # from (4, 2) to (4, -2) at 0.5 m/s after a 1 s delay: it crosses y = 0 at t = 1 + 2 / 0.5 = 5 s
    tr = MoverTrack(MoverSpec("p", speed_mps=0.5, path=((4.0, 2.0), (4.0, -2.0)), start_delay_s=1.0))
    assert tr.position(0.0) == (4.0, 2.0) and tr.position(1.0) == (4.0, 2.0)
    assert tr.position(5.0) == pytest.approx((4.0, 0.0))
    assert tr.position(20.0) == pytest.approx((4.0, -2.0))  # once: it stays at the end
    bf = MoverTrack(MoverSpec("b", speed_mps=1.0, path=((0.0, 0.0), (2.0, 0.0)), mode="back_and_forth"))
    assert bf.position(3.0) == pytest.approx((1.0, 0.0)) and bf.position(4.5) == pytest.approx((0.5, 0.0))
    loop = MoverTrack(MoverSpec("l", speed_mps=1.0, path=((0.0, 0.0), (2.0, 0.0), (2.0, 2.0)), mode="loop"))
    # the loop is 2 + 2 + sqrt(8) long; at 5 m it is 1 m back along the diagonal from (2, 2)
    assert loop.position(5.0) == pytest.approx((2 - math.sqrt(0.5), 2 - math.sqrt(0.5)))


def test_a_random_walk_is_seeded_and_stays_in_its_region():
    a = MoverTrack(MoverSpec("w", speed_mps=1.3, region=(1.0, -1.0, 4.0, 2.0), seed=4), horizon_s=60)
    b = MoverTrack(MoverSpec("w", speed_mps=1.3, region=(1.0, -1.0, 4.0, 2.0), seed=4), horizon_s=60)
    c = MoverTrack(MoverSpec("w", speed_mps=1.3, region=(1.0, -1.0, 4.0, 2.0), seed=5), horizon_s=60)
    pts = np.array([a.position(t) for t in np.arange(0, 60, 0.05)])
    assert np.array_equal(pts, np.array([b.position(t) for t in np.arange(0, 60, 0.05)]))
    assert not np.array_equal(pts, np.array([c.position(t) for t in np.arange(0, 60, 0.05)]))
    assert pts[:, 0].min() >= 1.0 and pts[:, 0].max() <= 4.0 and pts[:, 1].min() >= -1.0 and pts[:, 1].max() <= 2.0
    step = np.hypot(*np.diff(pts, axis=0).T)
    assert step.max() <= 1.3 * 0.05 + 1e-9  # it walks at its speed (a reflection only turns it)


def test_the_lrf_sees_a_mover_where_it_is():
    r = cast_circles((0.0, 0.0), np.array([0.0, 0.05, math.pi]), np.array([[3.0, 0.0]]), np.array([0.25]))
    assert r[0] == pytest.approx(2.75) and r[2] == math.inf
    proj, off = 3 * math.cos(0.05), 3 * math.sin(0.05)
    assert r[1] == pytest.approx(proj - math.sqrt(0.25**2 - off**2))
    s = scene("{name: walker, path: [[3, 2], [3, -2]], speed: 1.0}")
    sim = Simulator(s)
    for _ in range(40):  # 2 s: the walker is at (3, 0) when the robot senses at t = 2 s
        sim.step()
    rec = sim.step()
    assert rec.t_s == pytest.approx(2.0) and rec.mover_xy[0] == pytest.approx((3.0, 0.0))
    x, y, yaw = rec.pose
    for scan in rec.scans:  # both LRFs (0.23, 0.60 m) are below its 1.7 m
        world = np.column_stack(
            [
                x + np.cos(yaw) * scan.points_m[:, 0] - np.sin(yaw) * scan.points_m[:, 1],
                y + np.sin(yaw) * scan.points_m[:, 0] + np.cos(yaw) * scan.points_m[:, 1],
            ]
        )
        d = np.hypot(world[:, 0] - 3.0, world[:, 1])
        assert len(d) > 10 and np.all(np.abs(d - 0.25) < 1e-9)  # every hit lies on the walker's circle


def test_a_mover_walking_into_a_robot_that_stands_is_the_movers_collision():
    s = scene("{name: runner, path: [[0, 3], [0, -3]], speed: 1.5}", v_max=0.001)
    ep = Simulator(s).run()
    m = ep.metrics()
    assert m["status"] == "collided" and m["collided_with"] == "runner" and m["collided_by_mover"] is True
    assert m["min_mover_clearance_m"] <= 0.0
    # the robot driving into a mover that stands still is the robot's collision
    still = scene("{name: statue, path: [[2.0, 0]]}", extra="controller: {influence: 0.5, d_s: 0.0}\n")
    m2 = Simulator(still).run().metrics()
    if m2["status"] == "collided":
        assert m2["collided_with"] == "statue" and m2["collided_by_mover"] is False
    else:  # it saw the statue and stayed clear
        assert m2["min_mover_clearance_m"] > 0


def test_same_seed_same_trajectory_of_robot_and_movers():
    text = "{name: w, region: [2, -2, 6, 2], seed: 3, speed: 1.2}"
    runs = []
    for _ in range(2):
        sim = Simulator(scene(text, extra="sim: {max_time: 10}\n"))
        recs = []
        while not sim.done:
            recs.append(sim.step())
        runs.append((np.array([r.pose for r in recs]), np.array([r.mover_xy for r in recs])))
    assert len(runs[0][0]) > 20
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


@pytest.mark.parametrize(
    ("mover", "field", "words"),
    [
        ("{name: p, path: [[0, 3]], region: [0, 0, 1, 1]}", "movers[0]", "exactly one of"),
        ("{name: p}", "movers[0]", "exactly one of"),
        ("{name: p, region: [2, 0, 1, 1]}", "movers[0].region", "x_min < x_max"),
        ("{name: p, path: [[0, 3]], mode: sideways}", "movers[0].mode", "expected one of once, loop, back_and_forth"),
        ("{name: p, path: [[0, 3]], speed: -1}", "movers[0].speed", ">= 0"),
        ("{name: p, path: [[0, 3]], legs: 2}", "movers[0].legs", "unknown field"),
    ],
)
def test_bad_movers_are_one_line_errors_naming_the_field(mover, field, words):
    with pytest.raises(SceneError) as e:
        scene(mover)
    assert e.value.field_path == field and words in e.value.message and "\n" not in str(e.value)


def test_an_edit_of_the_movers_alone_reaches_the_running_episode():
    s = scene("{name: walker, path: [[3, 2], [3, -2]], speed: 1.0}")
    sim = Simulator(s)
    for _ in range(10):
        sim.step()
    import dataclasses

    faster = dataclasses.replace(s, movers=(dataclasses.replace(s.movers[0], speed_mps=2.0),))
    sim.set_scene(faster)
    assert sim.movers.positions(1.0)[0] == pytest.approx((3.0, 0.0))  # 2 m at 2 m/s: at the middle after 1 s
    assert sim.steps == 10  # the episode goes on
