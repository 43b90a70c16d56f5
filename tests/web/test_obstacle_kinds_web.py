"""Cylinders and polygon prisms in the web playground without a browser: how the 3-D view draws them (one
merged mesh per colour for the prisms, no labels in a big scene), picking an obstacle out of a merged node, and
the editor's fields, drags and gizmo for them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest
import shapely
import trimesh

from playground.scene import loads_scene
from playground.web.app import App, free_port
from playground.web.editor import point_pick, ray_pick, yaw_wxyz
from playground.web.scene3d import MAX_LABELS, extrude
from playground.world import PrismSolid

SCENE = """\
name: Kinds web test
robot:
  start: {x: 0.0, y: 0.0}
  goal: {x: 8.0, y: 0.0}
obstacles:
  - {name: post, cylinder: [0.3, 1.0], x: 3.0, y: 1.2}
  - name: yard
    height: 0.5
    polygon: [[4.5, -2.5], [7.0, -2.5], [7.0, -0.8], [4.5, -0.8]]
    holes: [[[5.2, -2.0], [6.3, -2.0], [6.3, -1.3], [5.2, -1.3]]]
  - {name: wall_l, height: 0.5, polygon: [[1.0, 2.5], [7.0, 2.5], [7.0, 2.7], [1.0, 2.7]]}
  - {name: crate, box: [0.4, 0.4, 0.4], x: 2.0, y: -1.5}
"""


@dataclass
class Drag:  # what a viser SceneNodeDragEvent carries that the editor reads
    phase: str
    start_position: tuple
    end_position: tuple
    client: object = None


@pytest.fixture
def app(tmp_path):
    (tmp_path / "k.yaml").write_text(SCENE)
    a = App(tmp_path / "k.yaml", port=free_port(), start=False)
    yield a
    a.close()


def nodes(app) -> dict:
    return {h.name: h for h in app.scene3d._static}


def test_extrude_is_a_closed_outward_prism_with_its_hole():
    poly = shapely.Polygon([(0, 0), (4, 0), (4, 3), (0, 3)], [[(1, 1), (2, 1), (2, 2), (1, 2)]])
    v, f = extrude(poly, 0.2, 1.2)
    mesh = trimesh.Trimesh(v, f)  # merges the shared corners
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume == pytest.approx(11.0, rel=1e-6)  # positive: the faces point outward
    assert mesh.bounds == pytest.approx(np.array([[0, 0, 0.2], [4, 3, 1.2]]), abs=1e-6)
    top = v[:, 2] == np.float32(1.2)
    assert shapely.MultiPoint(v[top, :2]).equals(shapely.MultiPoint(shapely.get_coordinates(poly)))  # no new points


def test_cylinder_is_a_cylinder_node_and_prisms_of_a_colour_one_mesh(app):
    n = nodes(app)
    post = n["/world/obstacles/post"]
    assert type(post).__name__ == "CylinderHandle" and post.radius == 0.3 and post.height == 1.0
    assert tuple(post.position) == pytest.approx((3.0, 1.2, 0.5))
    # yard and wall_l are both 0.5 m tall (seen by the base LRF only), one colour, but a wall is translucent:
    # two nodes (a merged node holds the prisms of one colour and opacity)
    assert app.scene3d.prism_groups == {"/world/prisms/0": ("yard",), "/world/prisms/1": ("wall_l",)}
    assert not any(k.startswith("/world/obstacles/yard") for k in n)
    assert "/world/labels/yard" in n and "/world/labels/post" in n  # a small scene keeps its labels


def test_prisms_of_one_colour_share_one_node_and_a_big_scene_has_no_labels(tmp_path):
    rows = [
        f"  - {{name: p{i}, height: 1.0, polygon: [[0, 0], [0.3, 0], [0.3, 0.3]], x: {i % 10 - 5.0}, "
        f"y: {3.0 + i // 10}}}"
        for i in range(MAX_LABELS + 10)
    ]
    text = SCENE.split("obstacles:")[0] + "obstacles:\n" + "\n".join(rows) + "\n"
    (tmp_path / "big.yaml").write_text(text)
    a = App(tmp_path / "big.yaml", port=free_port(), start=False)
    try:
        n = nodes(a)
        assert list(a.scene3d.prism_groups) == ["/world/prisms/0"]
        assert len(a.scene3d.prism_groups["/world/prisms/0"]) == MAX_LABELS + 10
        assert not any(k.startswith("/world/labels/") for k in n)
        mesh = n["/world/prisms/0"]
        assert len(mesh.vertices) > 0 and np.asarray(mesh.vertices)[:, 2].max() == pytest.approx(1.0)
        assert len(a.controls.obstacle_handles) == 1  # one note instead of a folder per obstacle
    finally:
        a.close()


def test_ray_and_point_picking_out_of_a_merged_node():
    scene = loads_scene(SCENE)
    prisms = [
        (o.name, PrismSolid.from_spec(o).polygon, o.z_min_m, o.z_min_m + o.height_m)
        for o in scene.obstacles
        if o.polygon is not None
    ]
    down = (0.0, 0.0, -1.0)
    assert ray_pick(prisms, (5.0, -1.5, 5.0), down) == "yard"
    assert ray_pick(prisms, (5.7, -1.6, 5.0), down) is None  # through the hole
    assert ray_pick(prisms, (0.0, -1.6, 0.3), (1.0, 0.0, 0.0)) == "yard"  # its side, at 0.3 m
    assert ray_pick(prisms, (0.0, -1.6, 0.6), (1.0, 0.0, 0.0)) is None  # above it
    # from above and behind: the wall in front hides nothing, the yard behind it is hit where the ray comes down
    assert ray_pick(prisms, (4.0, 6.0, 3.0), (0.0, -3.5, -2.8)) == "wall_l"
    assert ray_pick(prisms, (4.9, -4.0, 2.0), (0.0, 1.0, -1.0)) == "yard"
    assert point_pick(prisms, (6.0, 2.6, 0.5)) == "wall_l" and point_pick(prisms, (4.5, -1.0, 0.2)) == "yard"
    assert point_pick(prisms, (3.0, 0.0, 0.2)) is None and point_pick(prisms, (6.0, 2.6, 0.9)) is None


def test_click_and_drag_a_polygon_of_a_merged_node_moves_it(app):
    ed, doc = app.editor, app.document
    node = next(k for k, v in app.scene3d.prism_groups.items() if "yard" in v)
    assert type(nodes(app)[node]).__name__ == "MeshHandle"
    names = app.scene3d.prism_groups[node]
    # a click selects what its ray meets first
    ed._group_click(names, SimpleNamespace(ray_origin=(5.0, -1.5, 5.0), ray_direction=(0.0, 0.0, -1.0)))
    assert ed.selected == "yard" and not ed.height.disabled and ed.radius.disabled and ed.size_x.disabled
    assert ed.height.value == 0.5
    ed._group_click(names, SimpleNamespace(ray_origin=(5.7, -1.6, 5.0), ray_direction=(0.0, 0.0, -1.0)))
    assert ed.selected == "yard"  # a click into the hole hits nothing and changes nothing
    # a drag on the merged node: the grabbed point's obstacle follows the pointer, the release commits
    grab = (4.8, -1.0, 0.5)
    ed._group_drag(names, Drag("start", grab, grab))
    ed._group_drag(names, Drag("update", grab, (4.3, -0.5, 0.5)))
    assert doc.revision == 0
    ed._group_drag(names, Drag("end", grab, (4.3, -0.5, 0.5)))
    yard = next(o for o in doc.scene.obstacles if o.name == "yard")
    assert (yard.x_m, yard.y_m) == pytest.approx((-0.5, 0.5))
    assert yard.polygon[0] == (4.5, -2.5)  # the points as written; x, y offset them
    assert app.sim.world.obstacle_at_point(4.2, -1.5, 0.0, 0.4) == "yard"  # the simulation followed


def test_gizmo_turns_a_polygon_about_its_anchor(app):
    ed, doc = app.editor, app.document
    ed.select("wall_l")
    before = next(o for o in doc.scene.obstacles if o.name == "wall_l")
    ax, ay = ed._anchor(before)
    assert (ax, ay) == pytest.approx((4.0, 2.6))  # on the wall, not at its origin (0, 0)
    assert tuple(ed.gizmo.position) == pytest.approx((4.0, 2.6, 0.5))
    ed.gizmo.wxyz = yaw_wxyz(math.pi / 2)  # a quarter turn in place, as the ring would
    x, y = ed._origin_for(before, ax, ay, math.pi / 2)
    doc.move_obstacle("wall_l", x, y, 90.0)
    wall = next(o for o in doc.scene.obstacles if o.name == "wall_l")
    footprint = PrismSolid.from_spec(wall).polygon
    assert footprint.centroid.x == pytest.approx(4.0) and footprint.centroid.y == pytest.approx(2.6)
    x0, y0, x1, y1 = footprint.bounds
    assert (x1 - x0, y1 - y0) == pytest.approx((0.2, 6.0))  # turned about its own middle
    assert tuple(ed.gizmo.position[:2]) == pytest.approx((4.0, 2.6))


def test_fields_edit_a_cylinder_and_a_polygon_and_refuse_a_bad_radius(app):
    ed, doc = app.editor, app.document
    ed.select("post")
    assert (ed.radius.value, ed.height.value) == (0.3, 1.0)
    assert ed.size_x.disabled and ed.scale.disabled and not ed.radius.disabled
    ed.radius.value = 0.45
    ed._apply_fields()
    assert next(o for o in doc.scene.obstacles if o.name == "post").cylinder == (0.45, 1.0)
    assert app.sim.scene.obstacles[0].cylinder == (0.45, 1.0)
    text = doc.to_yaml()
    ed.radius.value = -0.2
    ed._apply_fields()
    assert doc.to_yaml() == text and "cylinder[0]" in ed.last_message and "Refused" in ed.message.content
    assert ed.radius.value == 0.45  # the field shows the document again
    ed.select("yard")
    ed.height.value, ed.z_min.value = 0.7, 0.1
    ed._apply_fields()
    yard = next(o for o in doc.scene.obstacles if o.name == "yard")
    assert (yard.height_m, yard.z_min_m) == (0.7, 0.1)
    assert "x:" not in doc.to_yaml().split("name: yard")[1].split("polygon")[0]  # untouched fields not written


def test_add_cylinder_button_and_its_folder_slider(app):
    ed, doc = app.editor, app.document
    ed._try(ed._add_cylinder)
    assert ed.selected == "cylinder" and doc.scene.obstacles[-1].cylinder == (0.25, 1.0)
    app.push(app.snapshot())
    assert "/world/obstacles/cylinder" in nodes(app)
    folder = app.controls.obstacle_handles[-1]
    radius = next(h for h in folder._children.values() if getattr(h, "label", "") == "radius [m]")
    radius.value = 0.4
    assert app.sim.scene.obstacles[-1].cylinder == (0.4, 1.0) and doc.scene.obstacles[-1].cylinder == (0.4, 1.0)
