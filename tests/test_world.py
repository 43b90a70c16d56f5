"""The world (docs/method.md §2, §3): sections per height, slab footprints, caching, 3-D ground truth, mesh assets."""

from __future__ import annotations

import importlib.util
import math

import numpy as np
import pytest
import shapely
import trimesh
from shapely.geometry import Point, box

from playground.resources import bundled_assets_dir, bundled_scenes_dir
from playground.robot import RobotModel
from playground.scene import (
    Arms,
    Baggage,
    Body,
    ObstacleSpec,
    Pose2,
    RobotSpec,
    SensorSpec,
    load_scene,
    loads_scene,
    resolve_asset,
)
from playground.sensors import Lrf
from playground.sim import Simulator
from playground.world import BoxSolid, MeshSolid, World

ASSETS = bundled_assets_dir()
TABLE = ASSETS / "table.glb"
SHELF = ASSETS / "shelf.glb"
SENSOR_HEIGHTS = (0.23, 0.60)


def same_area(a, b, tol=1e-9) -> bool:
    """Two regions are the same: their symmetric difference has no area."""
    return a is not None and b is not None and a.symmetric_difference(b).area < tol


def corners(seg: np.ndarray) -> set[tuple[float, float]]:
    return {(round(float(x), 9), round(float(y), 9)) for x, y in seg.reshape(-1, 2)}


def table_legs(x: float = 0.0, y: float = 0.0, quarter_turns: int = 0):
    """The four 0.05 m legs of assets/table.glb (outer faces 0.10 m in from the 1.6 x 1.0 top's edges)."""
    legs = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            cx, cy = sx * 0.675, sy * 0.375
            if quarter_turns % 2:
                cx, cy = -cy, cx
            legs.append(box(x + cx - 0.025, y + cy - 0.025, x + cx + 0.025, y + cy + 0.025))
    return shapely.union_all(legs)


# ---------------------------------------------------------------------------------------------- boxes


def test_box_section_has_the_exact_corners_at_every_height_it_spans():
    solid = BoxSolid(ObstacleSpec("b", x_m=1.0, y_m=2.0, box=(2.0, 1.0, 0.5)))
    seg = solid.segments_at(0.23)
    assert seg.shape == (4, 4)
    assert corners(seg) == {(0.0, 1.5), (2.0, 1.5), (2.0, 2.5), (0.0, 2.5)}
    # closed: the segments' ends chain into the outline
    assert np.allclose(seg[:, 2:], np.roll(seg[:, :2], -1, axis=0))
    assert same_area(solid.footprint_at(0.23), box(0.0, 1.5, 2.0, 2.5))
    assert len(solid.segments_at(0.5)) == 4  # its top face still counts
    assert len(solid.segments_at(0.60)) == 0 and solid.footprint_at(0.60) is None


def test_box_yaw_turns_its_section_about_its_centre():
    solid = BoxSolid(ObstacleSpec("b", x_m=1.0, y_m=0.0, yaw_rad=math.pi / 2, box=(2.0, 1.0, 0.5)))
    assert corners(solid.segments_at(0.3)) == {(0.5, -1.0), (1.5, -1.0), (1.5, 1.0), (0.5, 1.0)}


def test_box_with_z_min_is_a_floating_plate_seen_only_at_its_own_height():
    plate = BoxSolid(ObstacleSpec("plate", x_m=0.0, y_m=0.0, box=(1.0, 1.0, 0.05), z_min_m=0.70))
    assert (plate.z_min_m, plate.z_max_m) == (0.70, pytest.approx(0.75))
    for h in SENSOR_HEIGHTS:
        assert len(plate.segments_at(h)) == 0 and plate.footprint_at(h) is None
    assert corners(plate.segments_at(0.72)) == {(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)}
    assert plate.slab_footprint(0.0, 0.70) is None  # touching from below is not overlapping
    assert plate.slab_footprint(0.75, 1.2) is None
    assert same_area(plate.slab_footprint(0.0, 1.2), box(-0.5, -0.5, 0.5, 0.5))
    assert same_area(plate.slab_footprint(0.5, 0.71), box(-0.5, -0.5, 0.5, 0.5))


def test_world_section_keeps_each_segment_owner_and_is_cached():
    scene = loads_scene("""
name: two boxes
robot: {start: {x: 0, y: 0}, goal: {x: 5, y: 0}}
obstacles:
  - {name: low, box: [0.4, 0.4, 0.4], x: 2.0, y: 1.0}
  - {name: tall, box: [0.4, 0.4, 1.0], x: 3.0, y: -1.0}
  - {name: plate, box: [0.4, 0.4, 0.05], z_min: 0.7, x: 4.0, y: 1.0}
""")
    world = World.from_scene(scene)
    low = world.section(0.23)
    assert low.segments.shape == (8, 4) and sorted(set(low.owner.tolist())) == [0, 1]
    assert corners(low.segments[low.owner == 0]) == {(1.8, 0.8), (2.2, 0.8), (2.2, 1.2), (1.8, 1.2)}
    high = world.section(0.60)
    assert high.owner.tolist() == [1, 1, 1, 1]
    assert corners(high.segments) == {(2.8, -1.2), (3.2, -1.2), (3.2, -0.8), (2.8, -0.8)}
    assert set(np.round(high.bounds[:, [0, 2]].ravel(), 9)) == {2.8, 3.2}
    assert set(np.round(high.bounds[:, [1, 3]].ravel(), 9)) == {-1.2, -0.8}
    # cached per height and per slab: the same objects come back, not recomputed copies
    assert world.section(0.23) is low
    assert world.section(0.60) is high
    assert world.slab(0.0, 1.2) is world.slab(0.0, 1.2)
    assert world.slab(0.0, 1.2).names == ("low", "tall", "plate")
    assert world.slab(0.5, 0.69).names == ("tall",)


# ---------------------------------------------------------------------------------------------- meshes


def table(x=0.0, y=0.0, yaw_deg=0.0, z_min=0.0, scale=1.0) -> MeshSolid:
    return MeshSolid(
        ObstacleSpec("table", x_m=x, y_m=y, yaw_rad=math.radians(yaw_deg), mesh=TABLE, z_min_m=z_min, scale=scale)
    )


def test_table_asset_loads_as_one_mesh_standing_on_the_floor():
    mesh = trimesh.load(TABLE, force="mesh")
    assert isinstance(mesh, trimesh.Trimesh)
    assert np.allclose(mesh.bounds, [[-0.8, -0.5, 0.0], [0.8, 0.5, 0.75]], atol=1e-6)
    solid = table()
    assert (solid.z_min_m, solid.z_max_m) == (0.0, 0.75)


@pytest.mark.parametrize("h", SENSOR_HEIGHTS)
def test_table_section_at_both_sensor_heights_is_only_its_four_legs(h):
    solid = table(x=2.0, y=0.0, yaw_deg=90.0)
    legs = table_legs(2.0, 0.0, quarter_turns=1)
    fp = solid.footprint_at(h)
    assert fp.geom_type == "MultiPolygon" and len(fp.geoms) == 4
    assert same_area(fp, legs)
    assert np.allclose(fp.bounds, (1.6, -0.7, 2.4, 0.7))
    seg = solid.segments_at(h)
    # every segment lies on a leg's outline, and together they go once round all four legs
    ends = shapely.points(seg.reshape(-1, 2))
    assert np.all(shapely.distance(ends, legs.boundary) < 1e-9)
    assert np.hypot(seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]).sum() == pytest.approx(4 * 0.2)


def test_table_top_is_seen_only_between_0_70_and_0_75():
    solid = table(x=2.0, y=0.0, yaw_deg=90.0)
    top = box(1.5, -0.8, 2.5, 0.8)
    for h in (0.70, 0.72, 0.75):  # closed like a box: its underside and its top face count
        assert same_area(solid.footprint_at(h), top)
        assert np.allclose(
            shapely.bounds(shapely.multipoints(solid.segments_at(h).reshape(-1, 2))), (1.5, -0.8, 2.5, 0.8)
        )
    assert solid.footprint_at(0.76) is None and len(solid.segments_at(0.76)) == 0


def test_table_slab_footprints_reach_the_top_only_in_slabs_above_0_70():
    solid = table()
    top = box(-0.8, -0.5, 0.8, 0.5)
    assert same_area(solid.slab_footprint(0.0, 0.70), table_legs())  # the mesh's float32 0.69999999 is 0.70
    assert same_area(solid.slab_footprint(0.5, 0.70), table_legs())
    assert same_area(solid.slab_footprint(0.0, 0.23), table_legs())
    assert same_area(solid.slab_footprint(0.5, 0.75), top)  # the baggage's range
    assert same_area(solid.slab_footprint(0.0, 1.2), top)  # the body's range
    assert same_area(solid.slab_footprint(0.69, 0.71), top)
    assert solid.slab_footprint(0.75, 1.2) is None


def test_mesh_pose_scale_and_z_min_move_the_sections():
    turned = table(x=-1.0, y=3.0, yaw_deg=30.0)
    assert same_area(
        turned.footprint_at(0.72),
        shapely.affinity.translate(shapely.affinity.rotate(box(-0.8, -0.5, 0.8, 0.5), 30.0, origin=(0, 0)), -1.0, 3.0),
        tol=1e-5,
    )
    raised = table(z_min=0.1)
    assert (raised.z_min_m, raised.z_max_m) == (pytest.approx(0.1), pytest.approx(0.85))
    assert same_area(raised.footprint_at(0.72), table_legs())
    assert same_area(raised.footprint_at(0.82), box(-0.8, -0.5, 0.8, 0.5))
    big = table(scale=2.0)
    assert big.z_max_m == pytest.approx(1.5)
    assert same_area(big.footprint_at(1.45), box(-1.6, -1.0, 1.6, 1.0))


def test_shelf_body_overhangs_its_kick_plate_so_the_lower_lrf_sees_less():
    mesh = trimesh.load(SHELF, force="mesh")
    assert np.allclose(mesh.bounds, [[-0.6, -0.2, 0.0], [0.6, 0.2, 1.5]], atol=1e-6)
    shelf = MeshSolid(ObstacleSpec("shelf", x_m=0.0, y_m=0.0, mesh=SHELF))
    kick, body = shelf.footprint_at(0.23), shelf.footprint_at(0.60)
    assert same_area(kick, box(-0.55, -0.2, 0.55, 0.1))  # recessed 0.10 m at the front (+y), 0.05 m at the sides
    assert same_area(body, box(-0.6, -0.2, 0.6, 0.2))
    assert body.contains(kick) and kick.area < body.area
    assert same_area(shelf.footprint_at(1.4), body)
    # the kick plate's top face and the body's underside meet at 0.30: closed there
    assert same_area(shelf.footprint_at(0.30), body)
    assert same_area(shelf.slab_footprint(0.0, 0.30), kick)


def test_lower_lrf_sees_the_recessed_kick_plate_farther_and_narrower_than_the_arms_lrf_sees_the_body():
    # turned 90°: the shelf's front (+y) faces the robot at the origin; body front at x = 1.8, kick plate at 1.9
    world = World([MeshSolid(ObstacleSpec("shelf", x_m=2.0, y_m=0.0, yaw_rad=math.pi / 2, mesh=SHELF))])
    scans = {h: Lrf(SensorSpec(f"h{h}", h)).scan(world.section(h), (0.0, 0.0, 0.0), None) for h in SENSOR_HEIGHTS}
    ahead = {h: float(sc.ranges_m[np.argmin(np.abs(sc.angles_rad))]) for h, sc in scans.items()}
    assert ahead[0.23] == pytest.approx(1.9, abs=1e-9) and ahead[0.60] == pytest.approx(1.8, abs=1e-9)
    low, high = scans[0.23].points_m, scans[0.60].points_m
    assert np.ptp(low[:, 1]) < 1.1 + 1e-9 < np.ptp(high[:, 1]) <= 1.2 + 1e-9  # 1.1 m wide vs 1.2 m
    assert len(low) < len(high)


def test_mesh_parts_are_sectioned_even_odd_so_a_ring_keeps_its_hole(tmp_path):
    """A ring (a table apron seen from above) must not fill its hole; overlapping parts still unite."""
    ring = trimesh.creation.annulus(r_min=0.3, r_max=0.5, height=0.4)
    island = trimesh.creation.box(extents=[0.2, 0.2, 0.4])
    overlap = trimesh.creation.box(extents=[0.3, 0.3, 0.4])
    overlap.apply_translation([0.5, 0.0, 0.0])
    mesh = trimesh.util.concatenate([ring, island, overlap])
    mesh.apply_translation([0.0, 0.0, 0.2])
    path = tmp_path / "ring.glb"
    mesh.export(path)
    solid = MeshSolid(ObstacleSpec("ring", x_m=0.0, y_m=0.0, mesh=path))
    for fp in (solid.footprint_at(0.23), solid.slab_footprint(0.0, 1.0)):
        assert not fp.contains(Point(0.2, 0.0))  # in the hole
        assert fp.contains(Point(0.0, 0.0))  # the island in the hole
        assert fp.contains(Point(0.4, 0.0)) and fp.contains(Point(0.6, 0.0))  # ring, and the box across it


def test_mesh_assets_are_what_make_assets_writes(tmp_path):
    spec = importlib.util.spec_from_file_location("make_assets", ASSETS / "make_assets.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    written = mod.main(tmp_path)
    assert sorted(p.name for p in written) == ["shelf.glb", "table.glb"]
    for p in written:
        assert p.read_bytes() == (ASSETS / p.name).read_bytes(), f"assets/{p.name} is stale: run make_assets.py"


def test_mesh_paths_resolve_next_to_the_scene_then_project_root_then_assets(tmp_path):
    assert resolve_asset("table.glb", tmp_path) == TABLE.resolve()
    assert resolve_asset("assets/table.glb", tmp_path) == TABLE.resolve()
    own = tmp_path / "table.glb"
    own.write_bytes(SHELF.read_bytes())
    assert resolve_asset("table.glb", tmp_path) == own.resolve()  # the scene's folder comes first
    assert resolve_asset(str(TABLE), None) == TABLE.resolve()
    assert resolve_asset("no_such.glb", tmp_path) is None
    scene_file = tmp_path / "s.yaml"
    scene_file.write_text(
        "name: s\nrobot: {start: {x: 0, y: 0}, goal: {x: 3, y: 0}}\n"
        "obstacles: [{name: t, mesh: table.glb, x: 1.5, y: 3}]\n"
    )
    assert load_scene(scene_file).obstacles[0].mesh == own.resolve()


# ---------------------------------------------------------------------------------------------- 3-D ground truth


def carrying_robot() -> RobotModel:
    """Body 0.3 m x 1.2 m; arms at 0.60 m straight ahead; baggage 1.2 m long, x 0.25..0.45, z 0.5..0.75."""
    spec = RobotSpec(
        start=Pose2(0.0, 0.0),
        goal=(5.0, 0.0),
        body=Body(0.3, 1.2),
        arms=Arms(),
        baggage=Baggage(length_m=1.2, depth_m=0.2, z_min_m=0.5, z_max_m=0.75),
    )
    return RobotModel.from_spec(spec)


def world_of(*specs: ObstacleSpec) -> World:
    return World([BoxSolid(s) for s in specs])


# robot frame (0.35, 0.5) is under the baggage's left end and 0.24 m from the body; at pose (1, 1, 90°) it is the
# world point (0.5, 1.35)
POSE = (1.0, 1.0, math.pi / 2)


def post(sz: float, z_min: float = 0.0) -> ObstacleSpec:
    return ObstacleSpec("post", x_m=0.5, y_m=1.35, box=(0.1, 0.1, sz), z_min_m=z_min)


def test_a_part_collides_only_where_z_ranges_overlap_and_footprints_intersect():
    robot = carrying_robot()
    # below the baggage: the footprints intersect but the z-ranges do not; the body overlaps in z but is away
    d, part, obs = world_of(post(0.40)).clearance(robot, POSE)
    assert d > 0.2 and part == "body" and obs == "post"
    # tall enough to reach the baggage
    d, part, obs = world_of(post(0.60)).clearance(robot, POSE)
    assert d <= 0.0 and part == "baggage" and obs == "post"
    # a plate above the baggage (0.8 m) is missed; one reaching down to 0.7 m is hit
    assert world_of(post(0.05, z_min=0.80)).first_collision(robot, POSE) is None
    assert world_of(post(0.05, z_min=0.70)).first_collision(robot, POSE) == "post"
    # the same post elsewhere in the robot's frame (beside the body, under no part) is clear at every height
    away = ObstacleSpec("post", x_m=1.0 + 0.0, y_m=1.0 - 0.5, box=(0.1, 0.1, 1.5))  # robot frame (-0.5, 0)
    d, part, _ = world_of(away).clearance(robot, POSE)
    assert d == pytest.approx(0.5 - 0.05 - 0.3, abs=0.01) and part == "body"


def test_clearance_is_the_distance_to_the_nearest_overlapping_obstacle():
    robot = carrying_robot()
    # 0.2 m back: the post is at robot frame (0.55, 0.5), 0.05 m in front of the baggage (x up to 0.45)
    d, part, obs = world_of(post(0.60)).clearance(robot, (1.0, 1.0 - 0.2, math.pi / 2))
    assert d == pytest.approx(0.05, abs=1e-9) and part == "baggage" and obs == "post"


def test_robot_under_a_table_top_collides_with_its_body_only_if_taller_than_the_legs():
    world = World([table()])
    robot = carrying_robot()
    assert world.first_collision(robot, (0.0, 0.0, 0.0)) == "table"
    d, part, _ = world.clearance(robot, (0.0, 0.0, 0.0))
    assert d <= 0 and part in {"body", "baggage", "arm_left", "arm_right"}
    short = RobotModel.from_spec(RobotSpec(start=Pose2(0, 0), goal=(5, 0), body=Body(0.3, 0.65)))
    d, part, obs = world.clearance(short, (0.0, 0.0, 0.0))  # 0.65 m tall: passes under the top
    # its clearance is to the nearest leg corner (0.65, 0.35)
    assert d == pytest.approx(math.hypot(0.65, 0.35) - 0.3, abs=0.005)
    assert part == "body" and obs == "table"


# ---------------------------------------------------------------------------------------------- the check


def test_table_top_above_every_sensor_is_invisible_and_the_simulator_reports_the_collision():
    scene = load_scene(bundled_scenes_dir() / "table_top_collision.yaml")
    assert scene.robot.arms is None and scene.robot.baggage is None
    assert sorted(s.height_m for s in scene.sensors) == list(SENSOR_HEIGHTS)
    assert scene.expect == "collided"
    sim = Simulator(scene)
    legs = table_legs(2.0, 0.0, quarter_turns=1)
    top = box(1.5, -0.8, 2.5, 0.8)
    for sec in sim.sections:  # the method's view of the table is its legs, at both heights
        segs = sec.segments
        assert len(segs) and np.all(shapely.distance(shapely.points(segs.reshape(-1, 2)), legs.boundary) < 1e-9)
    episode = sim.run(keep_records=True)
    assert episode.status == "collided"
    assert episode.collided_with == "table" and episode.collided_part == "body"
    assert episode.metrics()["collided_with"] == "table"
    seen = 0
    for rec in episode.records:
        x, y, yaw = rec.pose
        c, s = math.cos(yaw), math.sin(yaw)
        for scan in rec.scans:
            p = scan.points_m
            world_pts = np.column_stack([x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]])
            pts = shapely.points(world_pts)
            assert np.all(shapely.distance(pts, legs) < 1e-6), "a beam hit something that is not a leg"
            assert np.all(shapely.distance(pts, top.exterior) > 0.09), "a beam hit the table top's edge"
            seen += len(p)
    assert seen > 0  # the legs were in view: the robot drove on because the gap between them is wide enough
    # it drove straight at the table and stopped when its body met the top's edge (x = 1.5 - 0.3)
    final = episode.trajectory[-1]
    assert 1.15 < final[1] <= 1.25 and abs(final[2]) < 0.05


def test_connected_components_label_the_parts_of_a_graph():
    from playground.world import connected_components

    labels = connected_components(np.array([[0, 1], [2, 3], [1, 4], [5, 5]]), 7)
    assert labels[0] == labels[1] == labels[4]
    assert labels[2] == labels[3] != labels[0]
    assert len({labels[5], labels[6], labels[0], labels[2]}) == 4


@pytest.mark.parametrize(
    "scene_file",
    [
        "paper_situation_c.yaml",
        "table_top_collision.yaml",
        "suite/mesh_shelf_left_220.yaml",
        "suite/mesh_table_across.yaml",
    ],
)
def test_every_sided_segment_has_its_solid_on_that_side(scene_file):
    """Section.side says which side of a segment the solid is on (the LRFs skip segments seen from behind):
    just beside the segment's middle, the footprint is on that side and not on the other."""
    from playground.resources import bundled_scenes_dir
    from playground.scene import load_scene

    sim = Simulator(load_scene(bundled_scenes_dir() / scene_file))
    checked = 0
    for sec in sim.sections:
        footprints = dict(sim.world.footprints_at(sec.height_m))
        for seg, owner, side in zip(sec.segments, sec.owner, sec.side):
            if side == 0:
                continue
            mid = np.array([(seg[0] + seg[2]) / 2, (seg[1] + seg[3]) / 2])
            e = np.array([seg[2] - seg[0], seg[3] - seg[1]])
            towards = side * np.array([-e[1], e[0]]) / np.hypot(*e)  # the left normal, times the side
            g = footprints[sim.world.solids[owner].name]
            assert g.contains(Point(*(mid + 1e-4 * towards))), (scene_file, seg, side)
            assert not g.contains(Point(*(mid - 1e-4 * towards))), (scene_file, seg, side)
            checked += 1
    assert checked == len(np.concatenate([s.segments for s in sim.sections]))  # boxes and closed meshes: all sided


@pytest.mark.parametrize("scene_file", ["paper_situation_c.yaml", "suite/mesh_table_across.yaml"])
def test_clearance_is_the_brute_force_distance_at_any_pose(scene_file):
    """The ground truth moves one set of part polygons in place from pose to pose (posed_parts(reuse=True));
    at random poses anywhere in the world it equals the distance of freshly made polygons to every
    obstacle of each part's slab."""
    from playground.resources import bundled_scenes_dir
    from playground.scene import load_scene

    sim = Simulator(load_scene(bundled_scenes_dir() / scene_file))
    rng = np.random.default_rng(3)
    x0, y0, x1, y1 = sim.world.bounds
    for _ in range(300):
        pose = (rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-math.pi, math.pi))
        got = sim.world.clearance(sim.robot, pose)[0]
        fresh = sim.robot.posed_parts(pose)
        want = min(
            float(shapely.distance(fresh[idx][:, None], sim.world.slab(z0, z1).geoms[None, :]).min())
            for (z0, z1), idx in sim.robot.parts_by_slab
            if sim.world.slab(z0, z1).tree is not None
        )
        assert got == pytest.approx(want, abs=1e-12)
