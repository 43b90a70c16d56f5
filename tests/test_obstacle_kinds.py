"""Cylinder and polygon obstacles: scene fields, sections per height, LRF casting and 3-D ground truth against
values computed by hand; the segment index of large worlds against casting every segment."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from playground.robot import RobotModel
from playground.scene import SceneError, loads_scene
from playground.sensors import INDEX_MIN_SEGMENTS, Lrf, LrfArray
from playground.specs import Body, ObstacleSpec, Pose2, RobotSpec, SensorSpec
from playground.world import PrismSolid, World, cylinder_sides

HEAD = """
name: kinds
robot: {start: {x: 0, y: 0}, goal: {x: 8, y: 0}}
obstacles:
"""


def scene(*obstacles: str):
    return loads_scene(HEAD + "".join(f"  - {o}\n" for o in obstacles), "kinds.yaml")


def test_a_cylinder_is_a_circumscribed_polygon_within_a_millimetre_of_its_circle():
    s = scene("{name: pillar, cylinder: [0.1, 1.0], x: 3.0, y: 0.5, z_min: 0.2}")
    (o,) = s.obstacles
    assert o.kind == "cylinder" and o.cylinder == (0.1, 1.0) and o.z_min_m == 0.2
    solid = PrismSolid.from_spec(o)
    assert (solid.z_min_m, solid.z_max_m) == (0.2, 1.2)
    pts = np.asarray(solid.polygon.exterior.coords)
    d = np.hypot(pts[:, 0] - 3.0, pts[:, 1] - 0.5)
    n = cylinder_sides(0.1)
    assert len(pts) == n + 1 and np.allclose(d, 0.1 / math.cos(math.pi / n))
    assert d.max() - 0.1 <= 1e-3  # the corners stick out by at most 1 mm
    assert shapely.Point(3.0, 0.5).buffer(0.1, 64).difference(solid.polygon).area < 1e-12  # covers the circle
    assert len(solid.segments_at(0.23)) == n and len(solid.segments_at(0.1)) == 0  # sliced by z
    assert solid.footprint_at(1.25) is None and solid.slab_footprint(1.1, 1.3) is not None


def test_the_lrf_sees_a_cylinder_at_its_distance_minus_its_radius():
    s = scene("{name: pillar, cylinder: [0.25, 1.0], x: 2.0, y: 0.0}")
    world = World.from_scene(s)
    lrf = Lrf(SensorSpec("s", 0.5, range_m=4.0, fov_rad=math.radians(240), resolution_rad=math.radians(0.5)))
    scan = lrf.scan(world.section(0.5), (0.0, 0.0, 0.0), None)
    front = int(np.argmin(np.abs(scan.angles_rad)))
    assert scan.ranges_m[front] == pytest.approx(2.0 - 0.25, abs=1e-3)
    # at 30 cm off the axis the beam at angle a meets the circle at the textbook distance
    a = math.atan2(0.2, 2.0)
    k = int(np.argmin(np.abs(scan.angles_rad - a)))
    a = scan.angles_rad[k]
    proj, off = 2.0 * math.cos(a), 2.0 * math.sin(a)
    expect = proj - math.sqrt(0.25**2 - off**2)
    assert scan.ranges_m[k] == pytest.approx(expect, abs=1.5e-3)
    # seen only where it stands: not by a sensor above its top
    high = Lrf(SensorSpec("h", 1.1)).scan(world.section(1.1), (0.0, 0.0, 0.0), None)
    assert not high.hit.any()


def test_a_polygon_prism_with_a_hole_is_placed_sectioned_and_cast():
    # an L-shaped prism with a square hole, placed at (4, 1) and turned by 90 degrees
    s = scene(
        "{name: ell, polygon: [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], holes: [[[0.2, 0.2], "
        "[0.6, 0.2], [0.6, 0.6], [0.2, 0.6]]], height: 0.8, x: 4.0, y: 1.0, yaw_deg: 90}"
    )
    (o,) = s.obstacles
    solid = PrismSolid.from_spec(o)
    assert solid.polygon.area == pytest.approx(3.0 - 0.16)
    assert len(solid.polygon.interiors) == 1
    # (0, 0) -> (4, 1), (2, 0) -> (4, 3) after the turn
    assert shapely.Point(4.0, 3.0).distance(solid.polygon) < 1e-9
    assert solid.polygon.contains(shapely.Point(3.5, 1.5)) is False  # that is the hole: (0.5, 0.5) turned
    assert solid.footprint_at(0.6) is not None and solid.footprint_at(0.9) is None
    assert len(solid.segments_at(0.5)) == 6 + 4 and np.all(solid.sides_at(0.5) == 1)
    # turned and placed, the L covers 2 <= x <= 4 for 1 <= y <= 2 and 3 <= x <= 4 for 2 <= y <= 3: a beam
    # along +x at y = 2.5 from x = 0 meets its face x = 3
    world = World.from_scene(s)
    lrf = Lrf(SensorSpec("s", 0.5, range_m=6.0, fov_rad=math.radians(90), resolution_rad=math.radians(0.25)))
    scan = lrf.scan(world.section(0.5), (0.0, 2.5, 0.0), None)
    front = int(np.argmin(np.abs(scan.angles_rad)))
    assert scan.ranges_m[front] == pytest.approx(3.0, abs=1e-9)
    assert lrf.scan(world.section(0.5), (0.0, 1.5, 0.0), None).ranges_m[front] == pytest.approx(2.0, abs=1e-9)


def test_ground_truth_of_each_kind_is_the_hand_computed_distance():
    robot = RobotModel.from_spec(RobotSpec(start=Pose2(0, 0), goal=(5, 0), body=Body(0.3, 1.2)))
    cyl = World.from_scene(scene("{name: c, cylinder: [0.2, 1.0], x: 1.5, y: 0.0}"))
    d, part, obs = cyl.clearance(robot, (0.0, 0.0, 0.0))
    assert part == "body" and obs == "c"
    assert d == pytest.approx(1.5 - 0.2 - 0.3, abs=2e-3)  # body and cylinder are both polygons
    poly = World.from_scene(scene("{name: p, polygon: [[1, -1], [2, -1], [2, 1], [1, 1]], height: 1.0}"))
    assert poly.clearance(robot, (0.0, 0.0, 0.0))[0] == pytest.approx(0.7, abs=1e-3)
    assert poly.clearance(robot, (0.8, 0.0, 0.0))[0] <= 0.0  # overlaps: a collision
    # a floating polygon above the robot's top is not hit
    over = World.from_scene(scene("{name: p, polygon: [[-1, -1], [1, -1], [1, 1], [-1, 1]], height: 0.1, z_min: 1.3}"))
    assert over.clearance(robot, (0.0, 0.0, 0.0))[0] == math.inf


@pytest.mark.parametrize(
    ("obstacle", "field", "words"),
    [
        ("{name: p, polygon: [[0, 0], [1, 1], [1, 0], [0, 1]], height: 1}", "obstacles[0].polygon", "simple polygon"),
        ("{name: p, polygon: [[0, 0], [1, 0], [2, 0]], height: 1}", "obstacles[0].polygon", "positive area"),
        ("{name: p, polygon: [[0, 0], [1, 0]], height: 1}", "obstacles[0].polygon", "at least 3 points"),
        ("{name: p, polygon: [[0, 0], [1, 0], [1, 1]]}", "obstacles[0].height", "required"),
        (
            "{name: p, polygon: [[0, 0], [1, 0], [1, 1]], height: 1, holes: [[[5, 5], [6, 5], [6, 6]]]}",
            "obstacles[0].holes",
            "inside the polygon",
        ),
        ("{name: c, cylinder: [0.2], x: 1, y: 1}", "obstacles[0].cylinder", "list of 2 numbers"),
        ("{name: c, cylinder: [-0.2, 1], x: 1, y: 1}", "obstacles[0].cylinder[0]", "positive"),
        ("{name: c, cylinder: [0.2, 1], box: [1, 1, 1], x: 1, y: 1}", "obstacles[0]", "exactly one of"),
        ("{name: c, cylinder: [0.2, 1], height: 2, x: 1, y: 1}", "obstacles[0].height", "only with polygon"),
        ("{name: c, cylinder: [0.2, 1], x: 1, y: 1, scale: 2}", "obstacles[0].scale", "only with mesh"),
    ],
)
def test_bad_cylinders_and_polygons_are_one_line_errors_naming_the_field(obstacle, field, words):
    with pytest.raises(SceneError) as e:
        scene(obstacle)
    assert e.value.field_path == field and words in e.value.message
    assert "\n" not in str(e.value) and str(e.value).startswith("kinds.yaml:")


def test_the_segment_index_of_a_large_world_gives_the_ranges_of_casting_every_segment():
    rng = np.random.default_rng(5)
    specs = [
        ObstacleSpec(f"c{i}", float(x), float(y), cylinder=(0.15, 1.0))
        for i, (x, y) in enumerate(rng.uniform(-30, 30, size=(150, 2)))
    ]
    world = World(list(map(PrismSolid.from_spec, specs)))
    sensors = [SensorSpec("a", 0.23), SensorSpec("b", 0.6, range_m=6.0)]
    sec = [world.section(s.height_m) for s in sensors]
    indexed = LrfArray([Lrf(s) for s in sensors], sec)
    assert len(indexed.segments) >= INDEX_MIN_SEGMENTS and indexed.cell_index is not None
    every = LrfArray([Lrf(s) for s in sensors], sec)
    every.cell_index = None
    for x, y, yaw in np.column_stack([rng.uniform(-32, 32, (60, 2)), rng.uniform(-math.pi, math.pi, 60)]):
        for a, b in zip(indexed.scan((x, y, yaw), None), every.scan((x, y, yaw), None)):
            np.testing.assert_array_equal(a.ranges_m, b.ranges_m)
    # and it looks at what is near only: a cell holds a small share of the world's segments
    sizes = np.array([len(v) for v in indexed.cell_index.values()])
    assert np.median(sizes) < 0.2 * len(indexed.segments)


def test_large_footprints_are_cut_into_tiles_that_give_the_same_clearance():
    from playground.world import TILE_M, TILE_VERTICES, tiles

    ring = shapely.Point(0, 0).buffer(20.0, 200).difference(shapely.Point(0, 0).buffer(19.0, 200))
    assert shapely.get_num_coordinates(ring) > TILE_VERTICES
    pieces = tiles(ring)
    assert len(pieces) >= 4 and shapely.union_all(pieces).symmetric_difference(ring).area < 1e-6
    for q in pieces:
        x0, y0, x1, y1 = q.bounds
        assert shapely.get_num_coordinates(q) <= TILE_VERTICES or max(x1 - x0, y1 - y0) <= TILE_M
    rng = np.random.default_rng(1)
    for x, y in rng.uniform(-25, 25, (40, 2)):
        p = shapely.Point(x, y).buffer(0.3)
        assert min(g.distance(p) for g in pieces) == pytest.approx(ring.distance(p), abs=1e-9)


def test_waypoints_are_reached_in_turn_before_the_goal():
    from playground import Simulator

    text = HEAD.replace("goal: {x: 8, y: 0}}", "goal: {x: 0, y: 0}, waypoints: [{x: 3, y: 0}, {x: 3, y: 2}]}")
    text = (
        text.replace("start: {x: 0, y: 0}", "start: {x: 0, y: 0.01}") + "  - {name: far, box: [1, 1, 1], x: 9, y: 9}\n"
    )
    s = loads_scene(text, "w.yaml")
    assert s.robot.goals == ((3.0, 0.0), (3.0, 2.0), (0.0, 0.0))
    sim = Simulator(s)
    seen = []
    while not sim.done:
        rec = sim.step()
        if not seen or seen[-1] != rec.goal_index:
            seen.append(rec.goal_index)
            assert rec.goal_index == 0 or math.dist(rec.pose[:2], s.robot.goals[rec.goal_index - 1]) <= 0.3 + 0.05
    assert seen == [0, 1, 2] and sim.status == "reached"
    assert math.dist(sim.pose[:2], (0.0, 0.0)) <= 0.1
    with pytest.raises(SceneError) as e:
        loads_scene(text.replace("{x: 3, y: 2}", "{x: 9, y: 9}"), "w.yaml")
    assert e.value.field_path == "robot.waypoints[1]" and "inside obstacle 'far'" in e.value.message
