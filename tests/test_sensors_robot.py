"""Ray casting against the world's sections and the multi-circle robot model."""

import math

import numpy as np
import pytest
import shapely

from playground.robot import RobotModel, derive_circles, robot_parts
from playground.scene import Arms, Baggage, Body, Circle, ObstacleSpec, Pose2, RobotSpec, SensorSpec
from playground.sensors import Lrf, LrfArray
from playground.world import World, make_solid


def world_of(*boxes):
    return World(
        [
            make_solid(ObstacleSpec(name=f"b{i}", x_m=x, y_m=y, yaw_rad=yaw, box=size))
            for i, (x, y, yaw, size) in enumerate(boxes)
        ]
    )


def test_lrf_beams_cover_the_field_of_view():
    lrf = Lrf(SensorSpec("s", 0.3))
    assert lrf.n_beams == 481
    assert lrf.angles_rad[0] == pytest.approx(-math.radians(120)) and lrf.angles_rad[-1] == pytest.approx(
        math.radians(120)
    )


def test_beam_hits_the_near_face_of_a_box():
    w = world_of((3.0, 0.0, 0.0, (1.0, 1.0, 1.0)))
    lrf = Lrf(SensorSpec("s", 0.3))
    s = lrf.scan(w.section(0.3), (0.5, 0.0, 0.0), None)
    mid = lrf.n_beams // 2
    assert s.hit[mid] and s.ranges_m[mid] == pytest.approx(2.0)
    assert not s.hit[0] and s.ranges_m[0] == 4.0  # nothing there: the range α
    # the same box seen from a turned robot: the beam that points at it hits
    s2 = lrf.scan(w.section(0.3), (3.0, -2.0, math.pi / 2), None)
    assert s2.ranges_m[mid] == pytest.approx(1.5)


def test_a_box_below_the_sensor_is_not_seen():
    w = world_of((2.0, 0.0, 0.0, (0.5, 0.5, 0.2)))
    s = Lrf(SensorSpec("s", 0.3)).scan(w.section(0.3), (0.0, 0.0, 0.0), None)
    assert not s.hit.any() and len(s.points_m) == 0


def test_ray_casting_matches_shapely_on_a_cluttered_section():
    rng = np.random.default_rng(1)
    boxes = [(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0, 3), (0.4, 0.3, 1.0)) for _ in range(15)]
    boxes = [b for b in boxes if math.hypot(b[0], b[1]) > 0.6]
    w = world_of(*boxes)
    spec = SensorSpec("s", 0.5, range_m=4.0, fov_rad=2 * math.pi, resolution_rad=math.radians(3))
    lrf = Lrf(spec)
    pose = (0.1, -0.2, 0.7)
    s = lrf.scan(w.section(0.5), pose, None)
    polys = shapely.union_all([g for _, g in w.footprints_at(0.5)])
    origin = shapely.Point(pose[0], pose[1])
    for a, r, hit in zip(lrf.angles_rad, s.ranges_m, s.hit):
        end = (pose[0] + 4.0 * math.cos(pose[2] + a), pose[1] + 4.0 * math.sin(pose[2] + a))
        inter = shapely.LineString([origin.coords[0], end]).intersection(polys)
        want = origin.distance(inter) if not inter.is_empty else 4.0
        assert r == pytest.approx(want, abs=1e-9)
        assert hit == (want < 4.0)


def test_noise_is_seeded_and_misses_stay_misses():
    w = world_of((2.0, 0.0, 0.0, (0.5, 3.0, 1.0)))
    spec = SensorSpec("s", 0.3, noise_std_m=0.02)
    arr = LrfArray([Lrf(spec)], [w.section(0.3)])
    a = arr.scan((0.0, 0.0, 0.0), np.random.default_rng(4))[0]
    b = arr.scan((0.0, 0.0, 0.0), np.random.default_rng(4))[0]
    clean = arr.scan((0.0, 0.0, 0.0), None)[0]
    assert np.array_equal(a.ranges_m, b.ranges_m)
    assert not np.array_equal(a.ranges_m, clean.ranges_m)
    assert np.array_equal(a.hit, clean.hit)
    assert 0.005 < np.std(a.ranges_m[a.hit] - clean.ranges_m[a.hit]) < 0.04


def test_several_sensors_cast_together_equal_each_alone():
    w = world_of((2.0, 0.5, 0.3, (0.5, 0.6, 0.4)), (1.5, -1.0, 0.0, (0.3, 0.3, 1.0)))
    specs = [SensorSpec("lo", 0.23), SensorSpec("hi", 0.6, resolution_rad=math.radians(1.0), fov_rad=math.pi)]
    lrfs = [Lrf(s) for s in specs]
    both = LrfArray(lrfs, [w.section(0.23), w.section(0.6)]).scan((0.2, 0.1, 0.4), None)
    for lrf, scan, h in zip(lrfs, both, (0.23, 0.6)):
        alone = lrf.scan(w.section(h), (0.2, 0.1, 0.4), None)
        assert np.array_equal(scan.ranges_m, alone.ranges_m)
    assert both[0].hit.sum() > both[1].hit.sum() > 0  # the low box is seen only by the low LRF


# ---- the robot model (paper §2, docs/method.md §3)

PAPER_ROBOT = RobotSpec(
    start=Pose2(0, 0), goal=(5, 0), body=Body(0.3, 1.2), arms=Arms(math.radians(20.0)), baggage=Baggage(length_m=1.15)
)


def test_model_circles_cover_every_part():
    parts = robot_parts(PAPER_ROBOT)
    assert [p.name for p in parts] == ["body", "arm_left", "arm_right", "baggage"]
    circles = derive_circles(parts)
    for part in parts:
        mid = 0.5 * (part.z_min_m + part.z_max_m)
        c = circles.at_height(mid)
        # every point of the part's outline (every 5 mm) lies in some circle at the part's height
        pts = shapely.get_coordinates(part.shape.segmentize(0.005))
        excess = np.hypot(pts[:, None, 0] - c.xy[None, :, 0], pts[:, None, 1] - c.xy[None, :, 1]) - c.r
        assert excess.min(axis=1).max() <= 1e-9, part.name


def test_long_baggage_is_split_into_circles_no_larger_than_the_body():
    m = RobotModel.from_spec(PAPER_ROBOT)
    at_arms = m.circles.at_height(0.6)
    assert len(at_arms) == 6  # body, two arms, three for the baggage
    assert at_arms.r.max() == pytest.approx(0.3)
    assert np.all(at_arms.r[1:] <= 0.3)
    assert len(m.circles.at_height(0.23)) == 1 and m.circles.at_height(0.23).is_multi is False
    assert m.enclosing.r[0] >= 0.58  # mode circle: one circle around everything


def test_explicit_circles_replace_the_derived_model():
    spec = RobotSpec(
        start=Pose2(0, 0), goal=(5, 0), circles=(Circle(0, 0, 0.3, 0, 1.2), Circle(0.2, 0.5, 0.1, 0.5, 0.7))
    )
    m = RobotModel.from_spec(spec)
    assert len(m.circles) == 2 and m.width_m(0.6) == pytest.approx(0.9)


def test_mode_circle_encloses_explicit_circles_wider_than_the_body():
    """With explicit circles, mode ``circle``'s one circle encloses the model, not just the parts: a robot whose
    model is wider than its body must not pass, in mode circle, a gap its own model cannot."""
    from playground.controller import Controller
    from playground.specs import ControllerParams, Limits

    model = (Circle(0, 0, 0.3, 0, 1.2), Circle(0.0, 0.55, 0.15, 0.5, 0.7), Circle(0.0, -0.55, 0.15, 0.5, 0.7))
    m = RobotModel.from_spec(RobotSpec(start=Pose2(0, 0), goal=(5, 0), circles=model))
    (cx, cy), r = m.enclosing.xy[0], m.enclosing.r[0]
    for c in model:
        assert math.hypot(c.x_m - cx, c.y_m - cy) + c.r_m <= r + 1e-12
    assert r >= 0.7 - 1e-9
    ctrl = Controller(ControllerParams(model="circle"), m, [0.23, 0.6], Limits())
    assert all(c.r[0] == r for c in ctrl.circles_h)


def test_arm_angle_moves_the_hands_and_the_baggage():
    narrow = RobotModel.from_spec(RobotSpec(start=Pose2(0, 0), goal=(5, 0), arms=Arms(0.0), baggage=Baggage()))
    wide = RobotModel.from_spec(
        RobotSpec(start=Pose2(0, 0), goal=(5, 0), arms=Arms(math.radians(40)), baggage=Baggage())
    )
    assert wide.width_m(0.6) > narrow.width_m(0.6) + 0.3  # baggage length follows the hands


@pytest.mark.parametrize(
    "scene_file", ["paper_situation_c.yaml", "suite/mesh_table_across.yaml", "suite/clutter_a.yaml"]
)
def test_skipping_segments_seen_from_behind_changes_no_range(scene_file):
    """The LRFs cast only against segments that face the sensor: along the whole episode, the ranges are those
    of casting against every segment (to rounding at a corner both segments meet)."""
    import copy

    from playground.resources import bundled_scenes_dir
    from playground.scene import load_scene
    from playground.sim import Simulator

    sim = Simulator(load_scene(bundled_scenes_dir() / scene_file))
    every = copy.copy(sim.lrf_array)
    every.seg_any_side = np.ones_like(sim.lrf_array.seg_any_side)
    poses = []
    while not sim.done and len(poses) < 400:
        poses.append(sim.pose)
        sim.step()
    for pose in poses[::3]:
        for a, b in zip(sim.lrf_array.scan(pose, None), every.scan(pose, None)):
            np.testing.assert_allclose(a.ranges_m, b.ranges_m, rtol=0, atol=1e-12)
            assert np.array_equal(a.hit, b.hit)
