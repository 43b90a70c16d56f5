"""The scene editor in the page (README.md, "Editing scenes in the page"): select, drag and turn obstacles,
the start and the goal; edit fields; add, duplicate, delete; undo/redo; save, save as, download, upload.
Movers (people who walk): add one, drag the waypoints of the selected one (a gizmo each), type its speed,
mode and start delay.
Every obstacle kind is edited: a box's size, a cylinder's radius and height, a polygon's height (its points
stay as written: a move changes its x, y and yaw_deg, which place them), a mesh's scale, and z_min of any.

:class:`Editor` puts an "Edit" folder in a viser server's GUI and editing handles in its 3-D scene. It edits a
:class:`playground.editing.SceneDocument` (the core validates and writes the file) and, after every committed
change, calls ``on_scene_changed(scene)`` if given, so a simulation can follow (``sim.set_scene(scene)``; the
playground's session listens to the document itself and passes none). A refused edit leaves everything as it
was and shows the reason in the page. Every tab shares the one server-wide GUI and scene, so every tab sees
each change.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable

import numpy as np
import shapely
import viser
from shapely.geometry import Polygon

from ..editing import SceneDocument, describe_mover, describe_obstacle
from ..resources import list_assets
from ..scene import Scene, SceneError
from ..world import PrismSolid
from .scene3d import extrude, label_point

SELECT_RGB = (255, 170, 0)
BOX_RGB = (150, 150, 155)
START_RGB = (40, 120, 220)
GOAL_RGB = (40, 170, 70)
NONE = "(none)"
WAYPOINT_Z = 0.1  # a mover's waypoint gizmos stand just above the floor
MOVER_MODES = ("once", "loop", "back_and_forth")


def yaw_wxyz(yaw: float) -> tuple[float, float, float, float]:
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def wxyz_yaw(wxyz) -> float:
    """The turn about z of a quaternion (the gizmo only turns about z)."""
    w, x, y, z = (float(v) for v in wxyz)
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def floor_point(event, z: float) -> tuple[float, float]:
    """Where a node drag's pointer is on the plane at height z: the ray from the camera through the
    pointer's point on the drag plane, cut with that plane (so a drag follows the floor for any view)."""
    p = np.asarray(event.end_position, dtype=float)
    try:
        cam = np.asarray(event.client.camera.position, dtype=float)
    except Exception:  # noqa: BLE001 - no camera known: the drag plane's point is the best there is
        return float(p[0]), float(p[1])
    d = p - cam
    if abs(d[2]) < 1e-9:
        return float(p[0]), float(p[1])
    q = cam + d * ((z - cam[2]) / d[2])
    return float(q[0]), float(q[1])


#: a polygon obstacle for picking: name, world footprint, z range
Prism = tuple[str, Polygon, float, float]


def ray_pick(prisms: list[Prism], origin, direction) -> str | None:
    """The prism a click's ray (from ``origin`` along ``direction``) meets first; None if it meets none. Exact:
    the ray's floor track cut with each footprint, each piece kept where the ray is within the prism's heights."""
    o = np.asarray(origin, dtype=float)
    d = np.asarray(direction, dtype=float)
    d = d / max(float(np.linalg.norm(d)), 1e-12)
    dxy = d[:2]
    l2 = float(dxy @ dxy)
    if l2 < 1e-12:  # straight down (or up): the footprint under the eye, hit on its top (bottom)
        inside = [p for p in prisms if p[1].contains(shapely.Point(o[:2]))]
        hits = [((p[3] if d[2] < 0 else p[2]) - o[2]) / d[2] for p in inside]
        ok = [(t, p[0]) for t, p in zip(hits, inside) if t >= 0]
        return min(ok)[1] if ok else None
    track = shapely.LineString([o[:2], o[:2] + dxy * (1e4 / math.sqrt(l2))])
    best, best_t = None, math.inf
    tree = shapely.STRtree([p[1] for p in prisms]) if prisms else None
    for i in tree.query(track, predicate="intersects") if tree is not None else ():
        name, poly, z0, z1 = prisms[int(i)]
        if abs(d[2]) > 1e-12:
            za, zb = sorted(((z0 - o[2]) / d[2], (z1 - o[2]) / d[2]))
        elif z0 <= o[2] <= z1:
            za, zb = -math.inf, math.inf
        else:
            continue
        for piece in shapely.get_parts(shapely.intersection(poly, track)):
            t = (shapely.get_coordinates(piece) - o[:2]) @ dxy / l2
            lo, hi = max(float(t.min()), za, 0.0), min(float(t.max()), zb)
            if lo <= hi + 1e-9 and lo < best_t:
                best, best_t = name, lo
    return best


def point_pick(prisms: list[Prism], point, tol: float = 0.05) -> str | None:
    """The prism a point on a solid (a drag's grab point) lies on: the nearest footprint, within ``tol``, of the
    prisms whose heights hold the point; None if there is none."""
    x, y, z = (float(v) for v in point)
    near = [p for p in prisms if p[2] - tol <= z <= p[3] + tol]
    if not near:
        return None
    dist = shapely.distance(np.array([p[1] for p in near], dtype=object), shapely.Point(x, y))
    i = int(np.argmin(dist))
    return near[i][0] if dist[i] <= tol else None


def _same(a, b) -> bool:
    """A field's value equals the document's (to the decimals the file keeps)."""
    if isinstance(a, (list, tuple)) or isinstance(b, (list, tuple)):
        return b is not None and len(a) == len(b) and all(_same(u, v) for u, v in zip(a, b))
    return b is not None and round(float(a), 4) == round(float(b), 4)


def _rotate(x: float, y: float, a: float) -> tuple[float, float]:
    c, s = math.cos(a), math.sin(a)
    return c * x - s * y, s * x + c * y


class Editor:
    """The "Edit" folder and the 3-D editing handles for one server and one document.

    ``draw_obstacles``: draw the obstacles as clickable, draggable solids (a standalone editor); an app that
    draws them itself passes False and calls :meth:`bind_obstacle` for each of its obstacle nodes."""

    def __init__(
        self,
        server: viser.ViserServer,
        document: SceneDocument,
        on_scene_changed: Callable[[Scene], None] | None = None,
        notify: Callable[[str, bool], None] | None = None,
        *,
        draw_obstacles: bool = True,
    ):
        self.server = server
        self.doc = document
        self.on_scene_changed = on_scene_changed
        self.notify = notify
        self.draw_obstacles = draw_obstacles
        self.selected: str | None = None
        self.last_message = ""
        self._lock = threading.RLock()
        self._syncing = False
        self._nodes: list = []  # the editor's obstacle solids (draw_obstacles)
        self._ghost = None
        # a drag: obstacle origin − grab point (x, y), grab z, gizmo − obstacle origin (x, y)
        self._grab: tuple[float, float, float, float, float] | None = None
        self._grab_name: str | None = None  # which obstacle of a merged node a drag holds
        self._footprints: dict = {}  # polygon obstacles' world footprints, by spec
        self._drag_lock = threading.Lock()
        self._drawn: Scene | None = None
        self._ghost_key = None
        self._tops: dict[tuple, float] = {}  # mesh obstacles' top heights
        self.selected_mover: str | None = None
        self.waypoints: list = []  # the selected mover's waypoint gizmos, one per waypoint of its path
        self._waypoints_key = None
        self._build_gui()
        self._build_handles()
        document.on_change.append(self.on_document_changed)
        self.refresh()

    # ------------------------------------------------------------------ GUI
    def _build_gui(self) -> None:
        gui = self.server.gui
        with gui.add_folder("Edit"):
            self.status = gui.add_markdown("")
            self.message = gui.add_markdown("")
            self.pick = gui.add_dropdown("Obstacle", options=(NONE,), initial_value=NONE)
            self.x = gui.add_number("x (m)", 0.0, step=0.05)
            self.y = gui.add_number("y (m)", 0.0, step=0.05)
            self.yaw = gui.add_number("yaw (deg)", 0.0, step=1.0)
            self.size_x = gui.add_number("size x (m)", 0.5, min=0.0, step=0.05)
            self.size_y = gui.add_number("size y (m)", 0.5, min=0.0, step=0.05)
            self.radius = gui.add_number("radius (m)", 0.25, min=0.0, step=0.05)
            self.height = gui.add_number("height (m)", 0.5, min=0.0, step=0.05)
            self.z_min = gui.add_number("z_min (m)", 0.0, min=0.0, step=0.05)
            self.scale = gui.add_number("mesh scale", 1.0, min=0.0, step=0.05)
            self.add_box_btn = gui.add_button("Add box")
            self.add_cylinder_btn = gui.add_button("Add cylinder")
            assets = tuple(list_assets()) or (NONE,)
            self.asset = gui.add_dropdown("Mesh", options=assets, initial_value=assets[0])
            self.add_mesh_btn = gui.add_button("Add mesh")
            with gui.add_folder("Movers (people who walk)"):
                self.mover_pick = gui.add_dropdown("Mover", options=(NONE,), initial_value=NONE)
                self.mover_speed = gui.add_number("speed (m/s)", 1.0, step=0.1)
                self.mover_mode = gui.add_dropdown("mode", options=MOVER_MODES, initial_value="once")
                self.mover_delay = gui.add_number("start delay (s)", 0.0, step=0.5)
                self.add_mover_btn = gui.add_button(
                    "Add mover",
                    hint="a person walking across the way in front of the robot; drag its waypoints' gizmos",
                )
                self.delete_mover_btn = gui.add_button("Delete mover")
            self.duplicate_btn = gui.add_button("Duplicate")
            self.delete_btn = gui.add_button("Delete")
            self.undo_btn = gui.add_button("Undo")
            self.redo_btn = gui.add_button("Redo")
            self.save_btn = gui.add_button("Save")
            self.save_name = gui.add_text("Save as", "")
            self.save_as_btn = gui.add_button("Save as")
            self.download_btn = gui.add_button("Download YAML")
            self.upload_btn = gui.add_upload_button("Upload YAML", mime_type="*/*")

        self.pick.on_update(
            lambda e: self._user(e) and self.select(None if self.pick.value == NONE else self.pick.value)
        )
        for h in self._fields:
            h.on_update(lambda e: self._user(e) and self._apply_fields())
        self.mover_pick.on_update(
            lambda e: (
                self._user(e) and self.select_mover(None if self.mover_pick.value == NONE else self.mover_pick.value)
            )
        )
        for h in self._mover_fields:
            h.on_update(lambda e: self._user(e) and self._apply_mover_fields())
        self.add_mover_btn.on_click(lambda e: self._try(self._add_mover))
        self.delete_mover_btn.on_click(lambda e: self.selected_mover and self._try(self._delete_mover))
        self.add_box_btn.on_click(lambda e: self._try(self._add_box))
        self.add_cylinder_btn.on_click(lambda e: self._try(self._add_cylinder))
        self.add_mesh_btn.on_click(lambda e: self._try(self._add_mesh))
        self.duplicate_btn.on_click(
            lambda e: self.selected and self._try(lambda: self.select(self.doc.duplicate(self.selected)))
        )
        self.delete_btn.on_click(lambda e: self.selected and self._try(self._delete))
        self.undo_btn.on_click(lambda e: self._try(self.doc.undo))
        self.redo_btn.on_click(lambda e: self._try(self.doc.redo))
        self.save_btn.on_click(lambda e: self._try(lambda: self._saved(self.doc.save())))
        self.save_as_btn.on_click(lambda e: self._try(lambda: self._saved(self.doc.save_as(self.save_name.value))))
        self.download_btn.on_click(self._download)
        self.upload_btn.on_upload(self._upload)

    @property
    def _fields(self) -> tuple:
        return (self.x, self.y, self.yaw, self.size_x, self.size_y, self.radius, self.height, self.z_min, self.scale)

    @property
    def _mover_fields(self) -> tuple:
        return (self.mover_speed, self.mover_mode, self.mover_delay)

    def _user(self, event) -> bool:
        """A GUI change made by a person (not the editor showing the document's values)."""
        return not self._syncing and event.client is not None

    # ------------------------------------------------------------------ 3-D handles
    def _build_handles(self) -> None:
        sc = self.server.scene
        self.gizmo = sc.add_transform_controls(
            "/editor/gizmo",
            scale=0.8,
            active_axes=(True, True, False),
            disable_sliders=False,
            depth_test=False,
            visible=False,
        )
        self.start = sc.add_transform_controls("/editor/start", scale=0.6, active_axes=(True, True, False))
        sc.add_icosphere("/editor/start/marker", radius=0.08, color=START_RGB, position=(0.0, 0.0, 0.05))
        sc.add_box("/editor/start/nose", dimensions=(0.3, 0.04, 0.04), color=START_RGB, position=(0.15, 0, 0.05))
        self.goal = sc.add_transform_controls(
            "/editor/goal", scale=0.6, active_axes=(True, True, False), disable_rotations=True
        )
        sc.add_cylinder("/editor/goal/marker", radius=0.1, height=0.04, color=GOAL_RGB, position=(0, 0, 0.02))

        @self.gizmo.on_update
        def _(event) -> None:
            if event.phase == "end" and self.selected:
                p, yaw = self.gizmo.position, wxyz_yaw(self.gizmo.wxyz)
                o = self._spec(self.selected)
                if o is None:
                    return
                x, y = self._origin_for(o, p[0], p[1], yaw)
                self._try(lambda: self.doc.move_obstacle(o.name, x, y, math.degrees(yaw)))

        @self.start.on_update
        def _(event) -> None:
            if event.phase == "end":
                p = self.start.position
                self._try(lambda: self.doc.set_start(p[0], p[1], math.degrees(wxyz_yaw(self.start.wxyz))))

        @self.goal.on_update
        def _(event) -> None:
            if event.phase == "end":
                p = self.goal.position
                self._try(lambda: self.doc.set_goal(p[0], p[1]))

    def set_document(self, document: SceneDocument) -> None:
        """Edit another document (the app loaded another scene); the old one is left as it is."""
        with self._lock:
            if self.on_document_changed in self.doc.on_change:
                self.doc.on_change.remove(self.on_document_changed)
            self.doc, self.selected, self._drawn, self._grab = document, None, None, None
            self.selected_mover, self._waypoints_key = None, None
            self._footprints.clear()
            document.on_change.append(self.on_document_changed)
            self.message.content = ""
            self.refresh()

    def bind_obstacles(
        self, handles, prefix: str = "/world/obstacles/", groups: dict[str, tuple[str, ...]] | None = None
    ) -> int:
        """Bind every node named ``prefix + obstacle name`` among ``handles`` (an app's own obstacle nodes,
        e.g. after each rebuild of its 3-D scene), and every node named in ``groups`` (node name -> the names of
        the polygon obstacles merged into it, see :meth:`bind_group`); the number bound."""
        names = set(self.doc.obstacle_names())
        groups = groups or {}
        n = 0
        for h in handles:
            name = getattr(h, "name", "")
            if name in groups:
                self.bind_group(h, groups[name])
                n += 1
            elif name.startswith(prefix) and name[len(prefix) :] in names:
                self.bind_obstacle(h, name[len(prefix) :])
                n += 1
        return n

    def bind_group(self, handle, names) -> None:
        """Make a node that holds several polygon obstacles (one mesh of all prisms of a colour) clickable and
        draggable: a click selects the obstacle its ray meets first, a drag moves the one it grabbed."""
        names = tuple(names)
        handle.on_click(lambda e: self._group_click(names, e))

        @handle.on_drag
        def _(event) -> None:
            self._group_drag(names, event)

    def _group_click(self, names: tuple[str, ...], event) -> None:
        hit = ray_pick(self._prisms(names), event.ray_origin, event.ray_direction)
        if hit is not None:
            self.select(hit)

    def _group_drag(self, names: tuple[str, ...], event) -> None:
        with self._drag_lock:
            if self._grab is None:  # a new drag: which of them was grabbed
                self._grab_name = point_pick(self._prisms(names), event.start_position)
            name = self._grab_name
        if name is not None:
            self._drag(name, event)

    def bind_obstacle(self, handle, name: str) -> None:
        """Make a scene node of obstacle ``name`` clickable (select) and draggable (move on the floor)."""
        handle.on_click(lambda e: self.select(name))

        @handle.on_drag
        def _(event) -> None:
            self._drag(name, event)

    def _drag(self, name: str, event) -> None:
        """A node drag: the ghost follows the pointer on the floor, the release commits the move."""
        with self._drag_lock:
            if self._grab is None:  # the first event of this drag (its "start", or an update that overtook it)
                if event.phase == "end":
                    return
                o = self._spec(name)
                if o is None:
                    return
                sx, sy, sz = event.start_position  # the grabbed point on the solid, before anything moved
                ax, ay = self._anchor(o)
                self._grab = (o.x_m - sx, o.y_m - sy, sz, ax - o.x_m, ay - o.y_m)
                if self.selected != name:
                    self.select(name)
                if event.phase == "start":
                    return
            dx, dy, z, ox, oy = self._grab
            gx, gy = floor_point(event, z)
            x, y = gx + dx, gy + dy
            if event.phase != "end":
                self.gizmo.position = (x + ox, y + oy, self.gizmo.position[2])  # the ghost rides on the gizmo
                return
            self._grab = None
        if not self._try(lambda: self.doc.move_obstacle(name, x, y)):
            self.refresh()  # refused: back to where it was

    # ------------------------------------------------------------------ actions
    def _try(self, action: Callable[[], object]) -> bool:
        """Run an edit; a SceneError is shown in the page and changes nothing."""
        try:
            with self._lock:
                action()
        except SceneError as e:
            self.show(f"Refused: {e}", error=True)
            self.refresh()
            return False
        return True

    def _add_mover(self) -> None:
        self.select_mover(self.doc.add_mover())

    def _delete_mover(self) -> None:
        name = self.selected_mover
        self.selected_mover = None
        self.doc.delete_mover(name)

    def _apply_mover_fields(self) -> None:
        """The mover's fields as typed: only what differs from the document goes in (a refused value, say a
        negative speed, is shown and the fields go back to the document's values)."""
        name = self.selected_mover
        if name is None:
            return
        m = describe_mover(self.doc.scene, name)
        fields = {}
        if not _same(self.mover_speed.value, m["speed"]):
            fields["speed"] = self.mover_speed.value
        if not _same(self.mover_delay.value, m["start_delay"]):
            fields["start_delay"] = self.mover_delay.value
        if self.mover_mode.value != m["mode"]:
            fields["mode"] = self.mover_mode.value
        if fields:
            self._try(lambda: self.doc.set_mover(name, **fields))

    def select_mover(self, name: str | None) -> None:
        """Select a mover (its fields and a gizmo on each of its waypoints), or none."""
        with self._lock:
            self.selected_mover = name if name in self.doc.mover_names() else None
            self.refresh()

    def bind_movers(self, handles: dict) -> int:
        """Make an app's mover nodes (mover name -> node) clickable: a click selects that mover."""
        n = 0
        for name, h in handles.items():
            h.on_click(lambda e, name=name: self.select_mover(name))
            n += 1
        return n

    def _show_waypoints(self, scene: Scene) -> None:
        """One translate-only gizmo per waypoint of the selected mover's path; a release moves that waypoint."""
        m = next((m for m in scene.movers if m.name == self.selected_mover), None)
        pts = m.path if m is not None and m.region is None else ()
        key = (m.name, pts) if m is not None else None
        if key == self._waypoints_key:
            return
        self._waypoints_key = key
        if len(self.waypoints) != len(pts) or m is None:
            for h in self.waypoints:
                h.remove()
            self.waypoints = []
            sc = self.server.scene
            for i in range(len(pts)):
                h = sc.add_transform_controls(
                    f"/editor/mover_waypoints/{i}",
                    scale=0.5,
                    active_axes=(True, True, False),
                    disable_rotations=True,
                    depth_test=False,
                )
                sc.add_icosphere(f"/editor/mover_waypoints/{i}/marker", radius=0.06, color=SELECT_RGB)
                h.on_update(lambda e, i=i: self._waypoint_moved(i, e))
                self.waypoints.append(h)
        for h, (x, y) in zip(self.waypoints, pts):
            h.position = (x, y, WAYPOINT_Z)

    def _waypoint_moved(self, i: int, event) -> None:
        if event.phase != "end" or self.selected_mover is None:
            return
        x, y, _ = self.waypoints[i].position
        name = self.selected_mover
        if not self._try(lambda: self.doc.move_mover_waypoint(name, i, x, y)):
            self._waypoints_key = None  # refused: the gizmo goes back to the waypoint
            self.refresh()

    def _add_box(self) -> None:
        self.select(self.doc.add_box())

    def _add_cylinder(self) -> None:
        self.select(self.doc.add_cylinder())

    def _add_mesh(self) -> None:
        self.select(self.doc.add_mesh(self.asset.value))

    def _delete(self) -> None:
        name = self.selected
        self.selected = None
        self.doc.delete(name)

    def _saved(self, path) -> None:
        self.show(f"Saved {path.name}")

    def _apply_fields(self) -> None:
        name = self.selected
        if name is None:
            return
        o = describe_obstacle(self.doc.scene, name)
        shown = {"x": self.x.value, "y": self.y.value, "yaw_deg": self.yaw.value, "z_min": self.z_min.value}
        kind = o["kind"]
        if kind == "box":
            shown["box"] = [self.size_x.value, self.size_y.value, self.height.value]
        elif kind == "cylinder":
            shown["cylinder"] = [self.radius.value, self.height.value]
        elif kind == "polygon":
            shown["height"] = self.height.value
        else:
            shown["scale"] = self.scale.value
        # only what the user changed: the file keeps the fields it leaves out (a polygon's x and y, yaw_deg)
        fields = {k: v for k, v in shown.items() if not _same(v, o[k])}
        if fields:
            self._try(lambda: self.doc.set_obstacle(name, **fields))

    def _download(self, event) -> None:
        name = self.doc.path.name if self.doc.path is not None else "scene.yaml"
        data = self.doc.to_yaml().encode("utf-8")
        if event.client is not None:
            event.client.send_file_download(name, data, save_immediately=True)
        else:
            self.server.send_file_download(name, data, save_immediately=True)

    def _upload(self, event) -> None:
        f = self.upload_btn.value
        try:
            text = f.content.decode("utf-8")
        except UnicodeDecodeError:
            self.show(f"Refused: {f.name}: expected a UTF-8 text (YAML) file", error=True)
            return
        if self._try(lambda: self.doc.from_text(text, f.name)):
            self.select(None)
            self.show(f"Loaded {f.name} (not saved yet: Save writes it to scenes/)")

    def select(self, name: str | None) -> None:
        with self._lock:
            spec = next((o for o in self.doc.scene.obstacles if o.name == name), None)
            if spec is not None and spec.source is not None:  # a polygon of a file: shown, not edited here
                self.show(f"{name} is one of the polygons of {spec.source}: read-only here (re-import the map)")
                name = None
            self.selected = name if name in self.doc.editable_obstacle_names() else None
            self.refresh()

    def show(self, text: str, error: bool = False) -> None:
        """A message in the page (the Edit folder, and a notification in every tab for errors)."""
        self.last_message = text
        self.message.content = f"**{text}**" if error else text
        if error:
            for client in self.server.get_clients().values():
                client.add_notification("Edit refused", text, color="red", auto_close_seconds=8.0)
        if self.notify is not None:
            self.notify(text, error)

    # ------------------------------------------------------------------ showing the document
    def on_document_changed(self, doc: SceneDocument, what: str) -> None:
        if what != "save" and self.on_scene_changed is not None:
            self.on_scene_changed(doc.scene)
        if what not in ("save",):
            self.message.content = ""
        self.refresh()

    def refresh(self) -> None:
        """Show the document: status, fields, handles and (draw_obstacles) the solids."""
        with self._lock, self.server.atomic():
            doc, scene = self.doc, self.doc.scene
            names = doc.editable_obstacle_names()  # a polygon file's polygons are not offered (thousands, read-only)
            if self.selected not in names:
                self.selected = None
            dirty = " (unsaved changes)" if doc.dirty else ""
            self.status.content = f"Editing **{doc.path.name if doc.path else 'a new scene'}**{dirty}"
            self._syncing = True
            try:
                self.pick.options = (NONE, *names)
                self.pick.value = self.selected or NONE
                for h in (*self._fields, self.duplicate_btn, self.delete_btn):
                    h.disabled = self.selected is None
                self.undo_btn.disabled, self.redo_btn.disabled = not doc.can_undo, not doc.can_redo
                if self.selected is not None:
                    o = describe_obstacle(scene, self.selected)
                    kind = o["kind"]
                    self.x.value, self.y.value, self.yaw.value = o["x"], o["y"], round(o["yaw_deg"], 4)
                    self.z_min.value = o["z_min"]
                    if kind == "box":
                        self.size_x.value, self.size_y.value, _ = o["box"]
                    if kind == "cylinder":
                        self.radius.value = o["radius"]
                    if o["height"] is not None:
                        self.height.value = o["height"]
                    if kind == "mesh":
                        self.scale.value = o["scale"]
                    self.size_x.disabled = self.size_y.disabled = kind != "box"
                    self.radius.disabled = kind != "cylinder"
                    self.height.disabled = o["height"] is None
                    self.scale.disabled = kind != "mesh"
                movers = doc.mover_names()
                if self.selected_mover not in movers:
                    self.selected_mover = None
                self.mover_pick.options = (NONE, *movers)
                self.mover_pick.value = self.selected_mover or NONE
                for h in (*self._mover_fields, self.delete_mover_btn):
                    h.disabled = self.selected_mover is None
                if self.selected_mover is not None:
                    m = describe_mover(scene, self.selected_mover)
                    self.mover_speed.value, self.mover_delay.value = m["speed"], m["start_delay"]
                    self.mover_mode.value = m["mode"]
                    self.mover_mode.disabled = m["region"] is not None  # a random walk has no mode
            finally:
                self._syncing = False
            self._show_waypoints(scene)
            st = scene.robot.start
            self.start.position, self.start.wxyz = (st.x_m, st.y_m, 0.0), yaw_wxyz(st.yaw_rad)
            self.goal.position = (*scene.robot.goal, 0.0)
            if self.draw_obstacles and self._drawn is not scene:  # never redraw a solid being dragged
                self._draw(scene)
            self._show_selection(scene)

    def _draw(self, scene: Scene) -> None:
        for h in self._nodes:
            h.remove()
        self._nodes = []
        self._drawn = scene
        for o in scene.obstacles:
            h = self._solid(f"/editor/obstacles/{o.name}", o, BOX_RGB, 1.0)
            self._nodes.append(h)
            self.bind_obstacle(h, o.name)

    def _solid(self, name: str, o, rgb, opacity: float, local: bool = False, dz: float = 0.0):
        """An obstacle as a box, a cylinder, a prism or a mesh; ``local``: in the gizmo's frame (on the
        obstacle's anchor, turned with it) shifted by ``dz``, a little larger (the ghost: what a click on the
        selection hits)."""
        sc = self.server.scene
        if local:
            ax, ay = self._anchor(o)
            ox, oy = _rotate(o.x_m - ax, o.y_m - ay, -o.yaw_rad)  # the obstacle's origin in the gizmo's frame
            pose = {"position": (ox, oy, dz)}
        else:
            pose = {"position": (o.x_m, o.y_m, 0.0), "wxyz": yaw_wxyz(o.yaw_rad)}
        g = 1.02 if local else 1.0
        pos = pose["position"]
        if o.box is not None:
            sx, sy, sz = (v * g for v in o.box)
            pose["position"] = (pos[0], pos[1], pos[2] + o.z_min_m + o.box[2] / 2)
            return sc.add_box(name, dimensions=(sx, sy, sz), color=rgb, opacity=opacity, **pose)
        if o.cylinder is not None:
            r, h = o.cylinder
            pose["position"] = (pos[0], pos[1], pos[2] + o.z_min_m + h / 2)
            return sc.add_cylinder(name, radius=r * g, height=h * g, color=rgb, opacity=opacity, **pose)
        if o.polygon is not None:
            shape = Polygon(o.polygon, o.holes)  # in the obstacle's frame
            lift = 0.01 if local else 0.0
            if local:
                shape = shape.buffer(0.01, join_style="mitre")
            parts = [extrude(p, o.z_min_m - lift, o.z_min_m + o.height_m + lift) for p in shapely.get_parts(shape)]
            v = np.concatenate([p[0] for p in parts])
            f = np.concatenate([p[1] + np.uint32(sum(len(q[0]) for q in parts[:i])) for i, p in enumerate(parts)])
            return sc.add_mesh_simple(name, vertices=v, faces=f, color=rgb, opacity=opacity, flat_shading=True, **pose)
        from ..world import load_mesh

        mesh = load_mesh(o.mesh, o.scale)
        v = np.asarray(mesh.vertices, dtype=np.float32) + np.float32([0, 0, o.z_min_m])
        return sc.add_mesh_simple(
            name,
            vertices=v,
            faces=np.asarray(mesh.faces, dtype=np.uint32),
            color=rgb,
            opacity=opacity,
            flat_shading=True,
            **pose,
        )

    def _spec(self, name: str):
        return next((o for o in self.doc.scene.obstacles if o.name == name), None)

    def _footprint(self, o) -> Polygon:
        """A polygon obstacle's footprint in world coordinates (cached per spec)."""
        poly = self._footprints.get(o)
        if poly is None:
            if len(self._footprints) > 4096:
                self._footprints.clear()
            poly = self._footprints[o] = PrismSolid.from_spec(o).polygon
        return poly

    def _prisms(self, names: tuple[str, ...]) -> list[Prism]:
        """The polygon obstacles of these names as the document has them now, for picking."""
        wanted = set(names)
        return [
            (o.name, self._footprint(o), o.z_min_m, o.z_min_m + o.height_m)
            for o in self.doc.scene.obstacles
            if o.name in wanted and o.polygon is not None
        ]

    def _anchor(self, o) -> tuple[float, float]:
        """Where the gizmo of an obstacle sits on the floor: its origin; a polygon's is a point on its footprint
        (its points may lie anywhere from its origin, which is (0, 0) for an imported map's)."""
        if o.polygon is None:
            return o.x_m, o.y_m
        lx, ly = label_point(Polygon(o.polygon, o.holes))  # in the obstacle's frame: it turns with the polygon
        dx, dy = _rotate(lx, ly, o.yaw_rad)
        return o.x_m + dx, o.y_m + dy

    def _origin_for(self, o, gx: float, gy: float, yaw: float) -> tuple[float, float]:
        """The obstacle's new origin when its gizmo was moved to (gx, gy) and turned to ``yaw`` (a polygon
        turns about its anchor)."""
        ax, ay = self._anchor(o)
        dx, dy = _rotate(o.x_m - ax, o.y_m - ay, yaw - o.yaw_rad)
        return gx + dx, gy + dy

    def _top(self, o) -> float:
        if o.box is not None:
            return o.z_min_m + o.box[2]
        if o.cylinder is not None:
            return o.z_min_m + o.cylinder[1]
        if o.polygon is not None:
            return o.z_min_m + o.height_m
        key = (o.mesh, o.scale, o.z_min_m)
        if key not in self._tops:
            from ..world import load_mesh

            self._tops[key] = float(np.asarray(load_mesh(o.mesh, o.scale).vertices)[:, 2].max()) + o.z_min_m
        return self._tops[key]

    def _show_selection(self, scene: Scene) -> None:
        o = next((o for o in scene.obstacles if o.name == self.selected), None)
        self.gizmo.visible = o is not None
        top = self._top(o) if o is not None else 0.0
        if o is not None:  # on top of the solid, so its handles are in front of it (and of the ghost)
            self.gizmo.position, self.gizmo.wxyz = (*self._anchor(o), top), yaw_wxyz(o.yaw_rad)
            if o.box is not None:
                reach = 0.9 * max(o.box[:2])
            elif o.cylinder is not None:
                reach = 1.8 * o.cylinder[0]
            elif o.polygon is not None:
                x0, y0, x1, y1 = Polygon(o.polygon).bounds
                reach = 0.9 * max(x1 - x0, y1 - y0)
            else:
                reach = 1.0
            self.gizmo.scale = min(2.0, max(0.8, reach))  # the handles reach past the solid's edges
        key = (
            None
            if o is None
            else (o.name, o.box, o.cylinder, o.polygon, o.holes, o.height_m, o.mesh, o.scale, o.z_min_m)
        )
        if key == self._ghost_key:
            return
        if self._ghost is not None:
            self._ghost.remove()
            self._ghost = None
        self._ghost_key = key
        if o is not None:
            # the selected obstacle's highlighted copy rides on the gizmo, so a drag shows where it goes
            self._ghost = self._solid("/editor/gizmo/ghost", o, SELECT_RGB, 0.6, local=True, dz=-top)
            self.bind_obstacle(self._ghost, o.name)


def demo(scene_path, port: int = 8080, host: str = "127.0.0.1") -> tuple[viser.ViserServer, Editor]:
    """A server with only the editor, on a scene file (``python -m playground.web.editor SCENE``)."""
    server = viser.ViserServer(host=host, port=port, label="FPM scene editor", verbose=False)
    doc = SceneDocument.open(scene_path)
    return server, Editor(server, doc)


if __name__ == "__main__":
    import sys
    import time

    srv, _ = demo(sys.argv[1] if len(sys.argv) > 1 else "scenes/paper_situation_c.yaml")
    print(f"editor on http://127.0.0.1:{srv.get_port()}", flush=True)
    while True:
        time.sleep(1)
