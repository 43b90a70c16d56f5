"""The editor UI's logic without a browser: drags, refused edits, uploads, and the simulation following edits."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import pytest
import viser

from playground.editing import SceneDocument
from playground.sim import Simulator
from playground.web.app import free_port
from playground.web.editor import Editor, wxyz_yaw, yaw_wxyz

SCENE = """\
name: Editor unit test
robot:
  start: {x: 0.0, y: 0.0}
  goal: {x: 6.0, y: 0.0}
obstacles:
  - {name: crate, box: [1.0, 1.0, 0.6], x: 3.0, y: 1.5}
"""


@dataclass
class Drag:  # what a viser SceneNodeDragEvent carries that the editor reads
    phase: str
    start_position: tuple
    end_position: tuple
    client: object = None


@pytest.fixture
def setup(tmp_path):
    (tmp_path / "s.yaml").write_text(SCENE)
    doc = SceneDocument.open(tmp_path / "s.yaml")
    sim = Simulator(doc.scene)
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    ed = Editor(server, doc, on_scene_changed=sim.set_scene)
    yield ed, doc, sim, tmp_path
    server.stop()


def test_yaw_quaternion_round_trip():
    for yaw in (-3.0, -1.0, 0.0, 0.5, 3.1):
        assert wxyz_yaw(yaw_wxyz(yaw)) == pytest.approx(yaw)


def test_drag_moves_the_obstacle_and_the_simulation_follows(setup):
    ed, doc, sim, _ = setup
    grab = (2.8, 1.3, 0.6)
    ed._drag("crate", Drag("update", grab, (2.9, 1.3, 0.6)))  # an update that overtook its start
    ed._drag("crate", Drag("start", grab, grab))
    assert ed.selected == "crate" and ed.pick.value == "crate"
    ed._drag("crate", Drag("update", grab, (2.3, 1.0, 0.6)))
    assert tuple(ed.gizmo.position[:2]) == pytest.approx((2.5, 1.2))  # the ghost follows, nothing committed
    assert doc.revision == 0
    ed._drag("crate", Drag("end", grab, (2.3, 1.0, 0.6)))
    o = doc.scene.obstacles[0]
    assert (o.x_m, o.y_m) == pytest.approx((2.5, 1.2)) and doc.revision == 1
    assert sim.scene is doc.scene and sim.world.solids[0].name == "crate"  # the caches were rebuilt
    assert sim.world.obstacle_at_point(2.5, 1.2, 0.0, 0.5) == "crate"
    assert (ed.x.value, ed.y.value) == pytest.approx((2.5, 1.2))


def test_refused_drag_changes_nothing_and_says_why(setup):
    ed, doc, sim, _ = setup
    before = doc.to_yaml()
    ed._drag("crate", Drag("start", (3.0, 1.5, 0.6), (3.0, 1.5, 0.6)))
    ed._drag("crate", Drag("end", (3.0, 1.5, 0.6), (0.0, 0.2, 0.6)))  # onto the robot's start
    assert doc.to_yaml() == before and sim.scene == doc.scene
    assert "robot.start" in ed.last_message and "Refused" in ed.message.content
    assert tuple(ed.gizmo.position[:2]) == pytest.approx((3.0, 1.5))  # back where it was


def test_buttons_add_duplicate_delete_undo(setup):
    ed, doc, sim, _ = setup
    ed._try(ed._add_box)
    assert ed.selected == "box" and len(sim.scene.obstacles) == 2
    ed._try(ed._delete)
    assert ed.selected is None and doc.obstacle_names() == ["crate"]
    doc.undo()
    assert doc.obstacle_names() == ["crate", "box"] and len(sim.world.solids) == 2
    assert ed.pick.options == ("(none)", "crate", "box")


def test_upload_of_an_invalid_file_is_refused(setup):
    ed, doc, _, folder = setup
    before = doc.to_yaml()
    ed.upload_btn._impl.value = SimpleNamespace(name="bad.yaml", content=b"name: x\nrobot: 3\nobstacles: []\n")
    ed._upload(None)
    assert "robot" in ed.last_message and doc.to_yaml() == before
    assert sorted(p.name for p in folder.iterdir()) == ["s.yaml"]


def test_bind_app_nodes_and_switch_document(setup):
    ed, doc, sim, folder = setup
    nodes = [
        ed.server.scene.add_box("/world/obstacles/crate", dimensions=(1, 1, 0.6)),
        ed.server.scene.add_box("/world/goal/disc", dimensions=(0.1, 0.1, 0.1)),
    ]
    assert ed.bind_obstacles(nodes) == 1
    (folder / "t.yaml").write_text(SCENE.replace("crate", "barrel"))
    other = SceneDocument.open(folder / "t.yaml")
    ed.set_document(other)
    assert ed.pick.options == ("(none)", "barrel") and ed.on_document_changed not in doc.on_change
    other.move_obstacle("barrel", 3.0, 2.0)
    assert sim.scene is other.scene  # edits of the new document reach the app
    doc.move_obstacle("crate", 3.0, 2.5)
    assert sim.scene is other.scene  # the old one no longer does


# ---------------------------------------------------------------------- movers (people who walk)
@pytest.fixture
def mover_setup(setup):
    ed, doc, sim, folder = setup
    ed.on_scene_changed = sim.set_scene  # as the app's session applies an edit (movers included)
    return ed, doc, sim, folder


def test_add_mover_button_selects_it_with_a_gizmo_per_waypoint(mover_setup):
    ed, doc, sim, _ = mover_setup
    assert ed.mover_pick.options == ("(none)",) and ed.mover_speed.disabled
    ed._try(ed._add_mover)
    m = doc.scene.movers[0]
    assert ed.selected_mover == "person" and ed.mover_pick.value == "person"
    assert (m.radius_m, m.height_m, m.speed_mps) == (0.25, 1.7, 1.0)
    assert ed.mover_speed.value == 1.0 and ed.mover_mode.value == "once" and not ed.mover_speed.disabled
    assert [tuple(h.position[:2]) for h in ed.waypoints] == [pytest.approx(p) for p in m.path]
    assert len(sim.movers) == 1 and sim.movers.names == ("person",)  # the simulation walks it at once


def test_dragging_a_waypoint_gizmo_moves_the_waypoint(mover_setup):
    ed, doc, sim, _ = mover_setup
    ed._try(ed._add_mover)
    ed.waypoints[1].position = (4.0, -1.25, 0.1)
    ed._waypoint_moved(1, SimpleNamespace(phase="end"))
    assert doc.scene.movers[0].path[1] == (4.0, -1.25)
    assert sim.movers.tracks[0].spec.path[1] == (4.0, -1.25)
    assert tuple(ed.waypoints[1].position[:2]) == pytest.approx((4.0, -1.25))


def test_speed_mode_and_delay_fields_edit_the_mover(mover_setup):
    ed, doc, sim, _ = mover_setup
    ed._try(ed._add_mover)
    ed.mover_speed.value, ed.mover_mode.value, ed.mover_delay.value = 1.5, "loop", 2.0
    ed._apply_mover_fields()
    m = doc.scene.movers[0]
    assert (m.speed_mps, m.mode, m.start_delay_s) == (1.5, "loop", 2.0)
    assert sim.movers.tracks[0].spec == m


def test_an_invalid_speed_is_refused_with_the_message(mover_setup):
    ed, doc, sim, _ = mover_setup
    ed._try(ed._add_mover)
    before = doc.to_yaml()
    ed.mover_speed.value = -0.5
    ed._apply_mover_fields()
    assert doc.to_yaml() == before and sim.movers.tracks[0].spec.speed_mps == 1.0
    assert "Refused" in ed.message.content and "speed: expected a number >= 0, got -0.5" in ed.last_message
    assert ed.mover_speed.value == 1.0  # the field shows the document's value again


def test_delete_mover_and_click_to_select(mover_setup):
    ed, doc, sim, _ = mover_setup
    ed._try(ed._add_mover)
    ed.select_mover(None)
    assert ed.waypoints == [] and ed.mover_speed.disabled
    body = ed.server.scene.add_cylinder("/movers/person/body", radius=0.25, height=1.7)
    assert ed.bind_movers({"person": body}) == 1
    ed.select_mover("person")
    ed._try(ed._delete_mover)
    assert doc.scene.movers == () and len(sim.movers) == 0 and ed.selected_mover is None
