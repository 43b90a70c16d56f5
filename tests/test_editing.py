"""Scene editing (README.md "Editing scenes in the page"): round trip, comments, atomic and confined saves,
refused edits, undo/redo; every obstacle kind (boxes, cylinders, polygon prisms, meshes)."""

from __future__ import annotations

import math
import os
import shutil
import threading
from pathlib import Path

import pytest
import shapely
import shapely.affinity

from playground import editing
from playground.editing import SceneDocument, safe_scene_path
from playground.resources import bundled_scenes_dir
from playground.scene import SceneError, load_scene

COMMENTED = """\
# top comment: keep me
name: Edit me   # the name
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 6.0, y: 0.0}
obstacles:
  # a comment above the first obstacle
  - {name: b1, box: [0.5, 0.6, 0.8], x: 3.0, y: -0.6}   # beside b1
  # above b2
  - name: b2
    box: [0.4, 0.4, 0.4]
    y: 1.0        # y before x: the order is the user's
    x: 4.0
sim: {dt: 0.05, max_time: 30.0}
"""


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "s.yaml").write_text(COMMENTED, encoding="utf-8")
    return tmp_path


@pytest.fixture
def doc(folder: Path) -> SceneDocument:
    return SceneDocument.open(folder / "s.yaml")


def files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_load_save_load_gives_an_equal_scene(tmp_path):
    for name in ("paper_situation_c.yaml", "paper_situation_d.yaml"):
        doc = SceneDocument.open(bundled_scenes_dir() / name, scenes_dir=tmp_path)
        out = doc.save_as(name)
        assert out == (tmp_path / name).resolve()
        assert load_scene(out) == load_scene(bundled_scenes_dir() / name)
        again = SceneDocument.open(out)
        assert again.to_yaml() == doc.to_yaml()  # a second round trip changes nothing


def test_mesh_scene_round_trip(tmp_path):
    doc = SceneDocument.open(bundled_scenes_dir() / "paper_situation_c.yaml", scenes_dir=tmp_path)
    name = doc.add_mesh("table.glb", 8.0, 0.0, 90.0)
    doc.save_as("with_table")
    scene = load_scene(tmp_path / "with_table.yaml")
    table = next(o for o in scene.obstacles if o.name == name)
    assert table.mesh is not None and table.mesh.name == "table.glb"
    assert math.degrees(table.yaw_rad) == pytest.approx(90.0)
    assert scene == doc.scene


def test_comments_and_key_order_survive_an_edit(doc, folder):
    doc.move_obstacle("b2", 4.5, 1.25, yaw_deg=30)
    doc.set_obstacle("b1", box=[0.7, 0.6, 0.9])
    doc.add_box(1.0, 1.5)
    doc.undo()
    doc.redo()
    doc.save()
    text = (folder / "s.yaml").read_text()
    assert "obstacles:\n  # a comment above the first obstacle\n  - {name: b1," in text  # still in its place
    assert text.endswith(
        "  - name: box\n    box: [0.5, 0.5, 0.8]\n    x: 1.0\n    y: 1.5\nsim: {dt: 0.05, max_time: 30.0}\n"
    )  # block style, like the obstacle before it
    for comment in (
        "# top comment: keep me",
        "# the name",
        "# a comment above the first obstacle",
        "# beside b1",
        "# above b2",
        "# y before x: the order is the user's",
    ):
        assert comment in text, comment
    assert "  - {name: b1, box: [0.7, 0.6, 0.9], x: 3.0, y: -0.6}" in text  # flow style kept, edited in place
    b2 = text[text.index("name: b2") :]
    assert b2.index("y: 1.25") < b2.index("x: 4.5") < b2.index("yaw_deg: 30.0")
    keys = [line.split(":")[0] for line in text.splitlines() if line and line[0].isalpha()]
    assert keys == ["name", "robot", "obstacles", "sim"]
    s = load_scene(folder / "s.yaml")
    b = {o.name: o for o in s.obstacles}
    assert (b["b2"].x_m, b["b2"].y_m, math.degrees(b["b2"].yaw_rad)) == pytest.approx((4.5, 1.25, 30.0))
    assert b["b1"].box == (0.7, 0.6, 0.9)


def test_values_are_rounded(doc):
    doc.move_obstacle("b1", 3.123456789, -0.600004)
    assert "x: 3.1235, y: -0.6}" in doc.to_yaml()


def test_interrupted_save_leaves_the_old_file_whole(doc, folder, monkeypatch):
    before = files(folder)
    doc.move_obstacle("b1", 2.0, -0.6)
    written = []

    def crash(src, dst):
        written.append(Path(src).read_text())  # the temporary file is complete when the rename fails
        raise OSError(5, "simulated crash")

    monkeypatch.setattr(editing.os, "replace", crash)
    with pytest.raises(SceneError, match="could not save the file, it is unchanged"):
        doc.save()
    assert written and "x: 2.0" in written[0]
    assert files(folder) == before  # old file intact, no temporary file left behind
    assert doc.dirty
    monkeypatch.undo()
    doc.save()
    assert "x: 2.0" in (folder / "s.yaml").read_text() and not doc.dirty
    assert sorted(files(folder)) == ["s.yaml"]


@pytest.mark.parametrize(
    "name",
    [
        "../x",
        "../x.yaml",
        "/tmp/x.yaml",
        "sub/x.yaml",
        "..\\x.yaml",
        "..",
        ".",
        "",
        "   ",
        ".hidden.yaml",
        "x.txt",
        "x.yaml.sh",
        "a\x00.yaml",
    ],
)
def test_traversal_and_bad_names_are_refused(doc, folder, name):
    before = files(folder)
    with pytest.raises(SceneError, match="file name"):
        doc.save_as(name)
    assert files(folder) == before
    assert not (folder.parent / "x.yaml").exists()


def test_plain_names_get_a_yaml_suffix(folder):
    assert safe_scene_path("mine", folder) == folder.resolve() / "mine.yaml"
    assert safe_scene_path(" mine.yml ", folder) == folder.resolve() / "mine.yml"


def test_invalid_upload_changes_nothing(doc, folder):
    before, text, rev = files(folder), doc.to_yaml(), doc.revision
    bad = [
        ("broken.yaml", "name: [unclosed\n"),  # not YAML
        ("typo.yaml", COMMENTED.replace("goal:", "gaol:")),  # unknown field
        ("neg.yaml", COMMENTED.replace("[0.5, 0.6, 0.8]", "[-0.5, 0.6, 0.8]")),  # negative size
        ("inside.yaml", COMMENTED.replace("start: {x: 0.0, y: 0.0", "start: {x: 3.0, y: -0.6")),  # start in b1
        ("../evil.yaml", COMMENTED),  # a good scene under a bad name
    ]
    for name, content in bad:
        with pytest.raises(SceneError):
            doc.from_text(content, name)
    assert files(folder) == before and doc.to_yaml() == text and doc.revision == rev
    assert not (folder.parent / "evil.yaml").exists()


def test_valid_upload_loads_and_saves_under_its_name(doc, folder):
    doc.from_text(COMMENTED.replace("Edit me", "Uploaded"), "up.yaml")
    assert doc.scene.name == "Uploaded" and doc.path == (folder / "up.yaml").resolve()
    assert not (folder / "up.yaml").exists()  # nothing written until saved
    doc.save()
    assert load_scene(folder / "up.yaml").name == "Uploaded"
    assert "# top comment: keep me" in (folder / "up.yaml").read_text()


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda d: d.set_obstacle("b1", box=[-0.5, 0.6, 0.8]), "obstacles[0].box[0]"),
        (lambda d: d.set_obstacle("b1", box=[0.5, 0.6, 0.0]), "obstacles[0].box[2]"),
        (lambda d: d.set_start(3.0, -0.6), "robot.start"),  # inside b1
        (lambda d: d.move_obstacle("b1", 0.2, 0.0), "robot.start"),  # onto the robot
        (lambda d: d.set_goal(4.0, 1.0), "robot.goal"),  # inside b2
        (lambda d: d.move_obstacle("nope", 1.0, 1.0), "obstacles.nope"),
        (lambda d: d.delete("nope"), "obstacles.nope"),
        (lambda d: d.set_obstacle("b1", name="b2"), "obstacles[1].name"),  # the second b2
        (lambda d: d.set_obstacle("b1", scale=2.0), "obstacles[0].scale"),  # scale is for meshes
        (lambda d: d.set_obstacle("b1", z_min=-1.0), "obstacles[0].z_min"),
        (lambda d: d.set_field("controller.d_s", -1), "controller.d_s"),
        (lambda d: d.add_mesh("nope.glb", 1, 1, 0), "obstacles.mesh"),
        (lambda d: d.move_obstacle("b1", float("nan"), 0.0), "obstacles[0].x"),
        (lambda d: d.move_obstacle("b1", "left", 0.0), "obstacles.b1"),
        (lambda d: d.set_start(None, 0.0), "robot.start"),
    ],
)
def test_invalid_edits_are_refused_and_change_nothing(doc, folder, edit, field):
    before, text, scene, rev = files(folder), doc.to_yaml(), doc.scene, doc.revision
    with pytest.raises(SceneError) as e:
        edit(doc)
    assert e.value.field_path == field
    assert doc.to_yaml() == text and doc.scene == scene and doc.revision == rev and not doc.can_undo
    assert files(folder) == before


def test_undo_redo_restore_exact_scenes_and_text(doc):
    states = [(doc.to_yaml(), doc.scene)]
    doc.move_obstacle("b1", 2.5, -0.7, 10)
    states.append((doc.to_yaml(), doc.scene))
    name = doc.add_box(1.5, 1.5, size=(0.3, 0.3, 0.3))
    states.append((doc.to_yaml(), doc.scene))
    copy_name = doc.duplicate("b2")
    states.append((doc.to_yaml(), doc.scene))
    doc.delete("b1")
    states.append((doc.to_yaml(), doc.scene))
    doc.set_start(0.5, 0.2, 45)
    states.append((doc.to_yaml(), doc.scene))
    assert name == "box" and copy_name == "b2_copy"
    assert [o.name for o in doc.scene.obstacles] == ["b2", "box", "b2_copy"]
    for text, scene in reversed(states[:-1]):
        assert doc.undo()
        assert doc.to_yaml() == text and doc.scene == scene
    assert not doc.undo()
    for text, scene in states[1:]:
        assert doc.redo()
        assert doc.to_yaml() == text and doc.scene == scene
    assert not doc.redo()
    doc.undo()
    doc.set_goal(5.0, 0.5)  # a new edit drops the redo history
    assert not doc.can_redo


def test_history_is_bounded(folder):
    doc = SceneDocument.open(folder / "s.yaml", history=3)
    for i in range(6):
        doc.move_obstacle("b1", 2.0 + i / 10, -0.6)
    assert sum(doc.undo() for _ in range(10)) == 3


def test_on_change_and_revision(doc):
    seen = []
    doc.on_change.append(lambda d, what: seen.append((what, d.revision)))
    doc.set_goal(5.5, 0.0)
    doc.undo()
    doc.redo()
    doc.save()
    assert seen == [("move goal", 1), ("undo", 2), ("redo", 3), ("save", 3)]


def test_add_box_without_position_finds_a_valid_spot(doc):
    n1, n2 = doc.add_box(), doc.add_box()
    assert (n1, n2) == ("box", "box_2")
    assert n2 in doc.obstacle_names()


def test_set_field_uses_override_paths(doc):
    doc.set_field("obstacles.b2.z_min", 0.25)
    doc.set_field("controller.d_s", "0.3")
    assert doc.scene.obstacles[1].z_min_m == 0.25 and doc.scene.controller.d_s == 0.3


def test_concurrent_saves_leave_one_whole_file(folder):
    a = SceneDocument.open(folder / "s.yaml")
    b = SceneDocument.open(folder / "s.yaml")
    a.set_field("name", "From A")
    b.set_field("name", "From B")
    b.add_box(1.0, 1.5)
    texts = {a.to_yaml(), b.to_yaml()}
    errors = []

    def hammer(doc):
        try:
            for _ in range(40):
                doc.save()
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=hammer, args=(d,)) for d in (a, b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert (folder / "s.yaml").read_text() in texts  # one save, whole, never a mix
    assert sorted(os.listdir(folder)) == ["s.yaml"]
    b.save()  # the later save wins whole, and the other document can read it back
    a.reload()
    assert a.scene == b.scene and a.to_yaml() == b.to_yaml()


def test_save_keeps_the_file_mode(doc, folder):
    os.chmod(folder / "s.yaml", 0o640)
    doc.save()
    assert (folder / "s.yaml").stat().st_mode & 0o777 == 0o640


def test_project_scenes_untouched(tmp_path):
    """Editing a copy of a project scene writes only where it is told."""
    shutil.copy(bundled_scenes_dir() / "paper_situation_b.yaml", tmp_path / "b.yaml")
    before = (bundled_scenes_dir() / "paper_situation_b.yaml").read_bytes()
    doc = SceneDocument.open(tmp_path / "b.yaml")
    doc.move_obstacle("obstacle_1", 3.2, -0.6)
    doc.save()
    assert (bundled_scenes_dir() / "paper_situation_b.yaml").read_bytes() == before


def test_saving_a_bundled_scene_writes_into_the_working_folder_never_the_package(in_tmp_cwd):
    """A bundled scene edited and saved goes to ./scenes/ (same sub-folder), and the document goes on there."""
    bundled = bundled_scenes_dir() / "suite" / "door_210.yaml"
    before = bundled.read_bytes()
    doc = SceneDocument.open(bundled)
    doc.set_field("controller.d_s", 0.25)
    out = doc.save()
    assert out == (in_tmp_cwd / "scenes" / "suite" / "door_210.yaml").resolve()
    assert bundled.read_bytes() == before
    assert load_scene(out).controller.d_s == 0.25 and doc.path == out
    doc.set_field("controller.d_s", 0.3)
    assert doc.save() == out and load_scene(out).controller.d_s == 0.3
    assert bundled.read_bytes() == before


KINDS = """\
# a cylinder and a polygon prism
name: Kinds
robot:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  goal: {x: 8.0, y: 0.0}
obstacles:
  - {name: post, cylinder: [0.3, 1.0], x: 3.0, y: 1.2}   # a round post
  - name: yard
    height: 0.5   # below the arms' LRF
    polygon:
      - [4.5, -2.5]
      - [7.0, -2.5]
      - [7.0, -0.8]
      - [4.5, -0.8]
    holes: [[[5.2, -2.0], [6.3, -2.0], [6.3, -1.3], [5.2, -1.3]]]
"""


@pytest.fixture
def kinds(tmp_path: Path) -> SceneDocument:
    (tmp_path / "k.yaml").write_text(KINDS, encoding="utf-8")
    return SceneDocument.open(tmp_path / "k.yaml")


def test_set_a_cylinders_radius_and_height_in_place(kinds):
    kinds.set_obstacle("post", cylinder=[0.45, 1.2])
    post = kinds.scene.obstacles[0]
    assert post.kind == "cylinder" and post.cylinder == (0.45, 1.2)
    line = next(ln for ln in kinds.to_yaml().splitlines() if "name: post" in ln)
    assert line.startswith("  - {name: post, cylinder: [0.45, 1.2], x: 3.0, y: 1.2}")  # in place, flow style
    assert line.endswith("# a round post")
    d = editing.describe_obstacle(kinds.scene, "post")
    assert (d["kind"], d["radius"], d["height"], d["box"]) == ("cylinder", 0.45, 1.2, None)


def test_move_a_polygon_offsets_its_points_and_keeps_them_as_written(kinds):
    from playground.world import PrismSolid

    before = PrismSolid.from_spec(kinds.scene.obstacles[1]).polygon
    kinds.move_obstacle("yard", 0.5, -0.25, yaw_deg=0.0)
    kinds.set_obstacle("yard", height=0.7, z_min=0.05)
    yard = kinds.scene.obstacles[1]
    assert (yard.x_m, yard.y_m, yard.height_m, yard.z_min_m) == (0.5, -0.25, 0.7, 0.05)
    assert yard.polygon == ((4.5, -2.5), (7.0, -2.5), (7.0, -0.8), (4.5, -0.8))  # the points as written
    after = PrismSolid.from_spec(yard).polygon
    assert after.equals(shapely.affinity.translate(before, 0.5, -0.25))  # the footprint moved, hole and all
    text = kinds.to_yaml()
    # the new placement keys go before the point list, the comment stays on its line
    assert (
        "  - name: yard\n    height: 0.7   # below the arms' LRF\n    x: 0.5\n    y: -0.25\n    yaw_deg: 0.0\n"
        "    z_min: 0.05\n    polygon:\n      - [4.5, -2.5]\n"
    ) in text
    assert load_scene(kinds.path) != kinds.scene  # nothing written until saved
    kinds.save()
    assert load_scene(kinds.path) == kinds.scene and "# a cylinder and a polygon prism" in kinds.path.read_text()


def test_add_a_cylinder_at_a_free_spot(kinds):
    name = kinds.add_cylinder()
    c = kinds.scene.obstacles[-1]
    assert name == "cylinder" and c.name == name and c.cylinder == (0.25, 1.0) and c.z_min_m == 0.0
    assert (c.x_m, c.y_m) == (4.0, 0.0)  # the middle of the way is free
    assert kinds.add_cylinder() == "cylinder_2"
    assert kinds.add_cylinder(1.5, -1.0, radius=0.1, height=0.3, z_min=0.2) == "cylinder_3"
    assert kinds.scene.obstacles[-1].cylinder == (0.1, 0.3) and kinds.scene.obstacles[-1].z_min_m == 0.2
    assert "  - name: cylinder\n    cylinder: [0.25, 1.0]\n    x: 4.0\n    y: 0.0\n" in kinds.to_yaml()
    assert kinds.undo() and kinds.obstacle_names() == ["post", "yard", "cylinder", "cylinder_2"]


def test_duplicate_a_polygon_copies_its_points_and_holes(kinds):
    name = kinds.duplicate("yard")
    copy = kinds.scene.obstacles[-1]
    yard = kinds.scene.obstacles[1]
    assert name == "yard_copy" and copy.polygon == yard.polygon and copy.holes == yard.holes
    assert (copy.x_m, copy.y_m) == (0.5, 0.5) and copy.height_m == yard.height_m


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda d: d.set_obstacle("post", cylinder=[-0.3, 1.0]), "obstacles[0].cylinder[0]"),  # a negative radius
        (lambda d: d.set_obstacle("post", cylinder=[0.0, 1.0]), "obstacles[0].cylinder[0]"),
        (lambda d: d.set_obstacle("post", cylinder=[0.3, "tall"]), "obstacles.post"),  # not a number
        (lambda d: d.set_obstacle("post", cylinder=[3.0, 1.0]), "robot.start"),  # grows over the robot
        (lambda d: d.set_obstacle("post", height=1.0), "obstacles[0].height"),  # a polygon's field
        (lambda d: d.set_obstacle("yard", height=-0.5), "obstacles[1].height"),
        (lambda d: d.set_obstacle("yard", height=None), "obstacles[1].height"),  # required with a polygon
        (lambda d: d.set_obstacle("yard", polygon=[[0, 0], [1, 1], [1, 0], [0, 1]]), "obstacles[1].polygon"),  # crossed
        (lambda d: d.move_obstacle("yard", -4.5, 1.7), "robot.start"),  # the yard's ring onto the robot
        (lambda d: d.add_cylinder(0.0, 0.0), "robot.start"),
        (lambda d: d.add_cylinder(6.0, 3.0, radius=-1.0), "obstacles[2].cylinder[0]"),
    ],
)
def test_invalid_cylinder_and_polygon_edits_are_refused(kinds, edit, field):
    text, scene, rev = kinds.to_yaml(), kinds.scene, kinds.revision
    with pytest.raises(SceneError) as e:
        edit(kinds)
    assert e.value.field_path == field
    assert kinds.to_yaml() == text and kinds.scene == scene and kinds.revision == rev and not kinds.can_undo


# ---------------------------------------------------------------------- movers (people who walk)
def test_add_mover_walks_across_the_way_in_front_of_the_robot(doc, folder):
    name = doc.add_mover()
    m = doc.scene.movers[0]
    assert name == m.name == "person" and (m.radius_m, m.height_m, m.speed_mps) == (0.25, 1.7, 1.0)
    (x0, y0), (x1, y1) = m.path
    assert x0 == x1 and 0 < x0 < 6.0  # across the line from the start (0, 0) to the goal (6, 0), ahead of it
    assert y0 > 0 > y1
    text = doc.to_yaml()
    assert "# top comment: keep me" in text and "# above b2" in text
    assert text.index("obstacles:") < text.index("movers:")
    assert doc.add_mover() == "person_2"  # a name no obstacle or mover has
    doc.save()
    assert load_scene(folder / "s.yaml").movers == doc.scene.movers


def test_add_mover_keeps_off_the_obstacles(tmp_path):
    doc = SceneDocument.open(bundled_scenes_dir() / "paper_situation_c.yaml", scenes_dir=tmp_path)
    doc.add_mover()
    (x0, y0), (x1, y1) = doc.scene.movers[0].path
    walls_and_boxes = shapely.union_all(
        [
            shapely.box(o.x_m - o.box[0] / 2, o.y_m - o.box[1] / 2, o.x_m + o.box[0] / 2, o.y_m + o.box[1] / 2)
            for o in doc.scene.obstacles
        ]
    )
    assert shapely.LineString([(x0, y0), (x1, y1)]).distance(walls_and_boxes) >= 0.25


def test_move_a_movers_waypoint_and_set_its_fields(doc):
    doc.add_mover(path=[(3.0, 2.0), (3.0, -2.0)])
    doc.move_mover_waypoint("person", 1, 4.0, -1.5)
    assert doc.scene.movers[0].path == ((3.0, 2.0), (4.0, -1.5))
    doc.set_mover("person", speed=1.4, mode="back_and_forth", start_delay=2.5)
    m = doc.scene.movers[0]
    assert (m.speed_mps, m.mode, m.start_delay_s) == (1.4, "back_and_forth", 2.5)
    assert "{name: person, path: [[3.0, 2.0], [4.0, -1.5]], speed: 1.4" in doc.to_yaml()
    doc.undo()
    assert doc.scene.movers[0].speed_mps == 1.0
    with pytest.raises(SceneError, match="no waypoint 5"):
        doc.move_mover_waypoint("person", 5, 0.0, 0.0)
    doc.delete_mover("person")
    assert doc.scene.movers == () and "movers" not in doc.to_yaml()


def test_an_invalid_mover_edit_is_refused_with_the_reason(doc):
    doc.add_mover(path=[(3.0, 2.0), (3.0, -2.0)])
    text, rev = doc.to_yaml(), doc.revision
    with pytest.raises(SceneError, match=r"movers\[0\]\.speed: expected a number >= 0, got -1"):
        doc.set_mover("person", speed=-1.0)
    with pytest.raises(SceneError, match="mode"):
        doc.set_mover("person", mode="sideways")
    with pytest.raises(SceneError, match="no mover of that name"):
        doc.set_mover("ghost", speed=1.0)
    with pytest.raises(SceneError, match="name no obstacle or other mover has"):
        doc.set_mover("person", name="b1")
    assert doc.to_yaml() == text and doc.revision == rev
