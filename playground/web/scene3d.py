"""The 3-D scene in viser: floor, obstacles shaded by the sensor heights they reach, the robot's parts and
its multi-circle model, each LRF's scan in its colour at its height, goal, trail, commanded velocity and
rotation, and the movers (people who walk: a translucent cylinder in its colour with its name, its path on the
floor) where they are at the time on show. Static geometry is rebuilt only when the scene's geometry changes
(the movers' nodes when the movers change); the rest moves per update.

What a frame costs matters: a browser without a GPU (headless Chromium: SwiftShader) renders each frame in
software, its page's main thread waits for every frame, and so it shows at most one panel update a frame
(app.py). Measured there (benchmarks/bench_web.py's docstring): a frame costs per pixel it shades (which is why
the app docks its panels beside the view rather than over it) and per line segment, 15-70 us each whether a
1-px ray or a 3-px trail piece, so: every RAY_STRIDE-th beam is a ray and every HIT_STRIDE-th a hit point, all
sensors in one node each; the trail has TRAIL_MAX segments and the rotation arc ARC_N; the floor grid is
plain lines rather than viser's grid plane, whose per-pixel shader costs more; a section outline of more than
MAX_OUTLINE_SEGMENTS segments (an imported map's) is drawn with its prisms' rings simplified (section_outline).

Obstacles: a box or a cylinder is a node of its own (one draw call each); every polygon prism of one colour
goes into ONE mesh node, however many there are (an imported map: ~200 prisms, thousands of vertices, one draw
call); the editor picks the obstacle under the pointer out of such a node (editor.ray_pick). A scene of more
than MAX_LABELS obstacles gets no text label per obstacle (each is a page element laid out every frame).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from ..robot import RobotModel
from ..sim import Simulator
from ..world import BoxSolid, MeshSolid, PrismSolid
from .panels import GOAL_RGB, H_RGB, MIX_RGB, run_rgb, sensor_rgb
from .snapshot import Snapshot

TOP_Z = 1.32  # height of the velocity arrow and the rotation marker (just above the 1.2 m body)
RAY_STRIDE = 12  # draw every n-th beam as a ray (6 degrees apart at 0.5-degree beams)
HIT_STRIDE = 2  # and every n-th beam's hit as a point (1 degree apart: the 5 cm points overlap out to 2.5 m)
TRAIL_MAX = 80  # the trail's segments (the path resampled)
MEMORY_MAX = 1500  # remembered points drawn (docs/method.md §7.5); the rest of the buffer sits on the LRF
MEMORY_RGB = (150, 150, 150)  # a remembered point: out of view now, kept by the short-term memory
MOVING_RGB = (230, 0, 200)  # a hit judged moving: used this step, never remembered
ARC_N = 12  # the rotation arc's segments
MAX_LABELS = 40  # a scene with more obstacles (an imported map) gets no text label per obstacle
MAX_OUTLINE_SEGMENTS = 1000  # a longer section outline draws its prisms' rings simplified by OUTLINE_SIMPLIFY_M
OUTLINE_SIMPLIFY_M = 0.05  # one cell of a typical ROS map: its walls' staircases become their slopes
RING_N = 90  # segments per PMF ring (a line segment costs a software renderer per frame: see above)
RING_GAIN_M = 0.8  # a PMF ring's radius: the model's reach + RING_GAIN_M x grade
MIX_Z = 0.04  # the tμ_mix ring lies on the floor; rμ_mix floats just above the rotation arc
#: the movers' colours, in scene order (apart from the sensors', the runs' and the command's colours)
MOVER_RGB = ((230, 175, 0), (100, 120, 210), (240, 110, 80), (120, 150, 30), (170, 110, 190), (60, 170, 140))
MOVER_OPACITY = 0.55
PATH_Z = 0.015  # a mover's path lies on the floor


def mover_rgb(i: int) -> tuple[int, int, int]:
    return MOVER_RGB[i % len(MOVER_RGB)]


def mover_path_segments(m) -> np.ndarray:
    """(N, 2, 3): a mover's path as floor segments (a loop closed back to its first point), or the outline of
    a random walk's box; empty for a mover that stands at one point."""
    if m.region is not None:
        x0, y0, x1, y1 = m.region
        pts = np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)], dtype=float)
    else:
        pts = np.asarray(m.path, dtype=float).reshape(-1, 2)
        if m.mode == "loop" and len(pts) > 2:
            pts = np.vstack([pts, pts[:1]])
    if len(pts) < 2:
        return np.zeros((0, 2, 3), np.float32)
    p = np.column_stack([pts, np.full(len(pts), PATH_Z)])
    return np.stack([p[:-1], p[1:]], axis=1).astype(np.float32)


def yaw_wxyz(yaw: float) -> tuple[float, float, float, float]:
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def prism(shape, z0: float, z1: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a shapely shape's convex hull extruded from z0 to z1 (robot parts are convex:
    boxes and capsules)."""
    ring = np.asarray(shapely.convex_hull(shape).exterior.coords)[:-1]
    if shapely.Polygon(ring).exterior.is_ccw is False:
        ring = ring[::-1]
    n = len(ring)
    v = np.vstack([np.column_stack([ring, np.full(n, z0)]), np.column_stack([ring, np.full(n, z1)])])
    faces = []
    for i in range(1, n - 1):  # fans: bottom (facing down), top (facing up)
        faces.append((0, i + 1, i))
        faces.append((n, n + i, n + i + 1))
    for i in range(n):
        j = (i + 1) % n
        faces.append((i, j, n + j))
        faces.append((i, n + j, n + i))
    return v.astype(np.float32), np.array(faces, dtype=np.uint32)


def extrude(polygon, z0: float, z1: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a shapely polygon (holes allowed, any shape) extruded from z0 to z1: a closed
    prism whose faces point outward. The caps are the polygon's constrained Delaunay triangulation (GEOS,
    through shapely: no triangulation package needed, which trimesh's ``extrude_polygon`` would want); trimesh
    extrudes it."""
    import trimesh

    if hasattr(shapely, "constrained_delaunay_triangles"):  # shapely >= 2.1
        tris = shapely.get_parts(shapely.constrained_delaunay_triangles(polygon))
        corners = shapely.get_coordinates(tris).reshape(-1, 4, 2)[:, :3]  # each triangle's ring, closed
        # the triangles share the polygon's own vertices (no new points): index them once each
        xy, idx = np.unique(corners.reshape(-1, 2), axis=0, return_inverse=True)
        mesh = trimesh.creation.extrude_triangulation(xy, idx.reshape(-1, 3), z1 - z0, process=False)
    else:
        mesh = trimesh.creation.extrude_polygon(polygon, z1 - z0, process=False)
    v = np.asarray(mesh.vertices, dtype=np.float32)
    v[:, 2] += np.float32(z0)
    return v, np.asarray(mesh.faces, dtype=np.uint32)


def merge_meshes(parts: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """One mesh of several (vertices, faces) pairs."""
    offsets = np.cumsum([0] + [len(v) for v, _ in parts[:-1]])
    return (
        np.concatenate([v for v, _ in parts]).astype(np.float32),
        np.concatenate([f + np.uint32(k) for (_, f), k in zip(parts, offsets)]).astype(np.uint32),
    )


def section_outline(solids, sec, limit: int = MAX_OUTLINE_SEGMENTS, tol: float = OUTLINE_SIMPLIFY_M) -> np.ndarray:
    """The segments (N, 4) that outline a section in the view: all of its segments; when there are more than
    ``limit`` (an imported map: thousands, the steps of its cells, each a line the browser draws every frame),
    the prisms' rings simplified by ``tol`` (about a third as many), the rest as they are. Only the drawing:
    the sensors and the controller use the exact section."""
    seg = sec.segments
    if len(seg) <= limit:
        return seg
    prism = np.array([isinstance(s, PrismSolid) for s in solids])
    own = prism[sec.owner]
    parts = [seg[~own]]
    for k in np.unique(sec.owner[own]):
        poly = solids[int(k)].polygon.simplify(tol, preserve_topology=True)
        for ring in (poly.exterior, *poly.interiors):
            c = np.asarray(ring.coords)[:, :2]
            parts.append(np.hstack([c[:-1], c[1:]]))
    return np.vstack(parts)


def floor_grid(
    cx: float, cy: float, w: float, h: float, cell: float = 0.5, major: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Points (N, 2, 3) and colours (N, 2, 3) of a w x h floor grid centred on (cx, cy): a line every ``cell``
    metres, the ones on whole multiples of ``major`` darker."""
    xs = cx + np.arange(-w / 2, w / 2 + 1e-9, cell)
    ys = cy + np.arange(-h / 2, h / 2 + 1e-9, cell)
    segs = [((x, cy - h / 2, 0.0), (x, cy + h / 2, 0.0)) for x in xs] + [
        ((cx - w / 2, y, 0.0), (cx + w / 2, y, 0.0)) for y in ys
    ]
    on_major = [abs(v / major - round(v / major)) < 1e-6 for v in np.concatenate([xs, ys])]
    rgb = np.array([[(150, 150, 150)] * 2 if m else [(210, 210, 210)] * 2 for m in on_major], dtype=np.uint8)
    return np.array(segs, dtype=np.float32), rgb


def label_point(polygon) -> tuple[float, float]:
    """Where a polygon's label goes: its centroid when that is on the solid, else a point inside it."""
    c = polygon.centroid
    if not polygon.contains(c):
        c = polygon.representative_point()
    return float(c.x), float(c.y)


def _mix(a: tuple[int, int, int], b: tuple[int, int, int], t: float) -> tuple[int, int, int]:
    return tuple(int(round(a[k] * (1 - t) + b[k] * t)) for k in range(3))  # type: ignore[return-value]


def obstacle_reach(sim: Simulator) -> list[list[int]]:
    """For each obstacle (scene order), the indices of the sensor heights whose section it appears in."""
    reach = [[] for _ in sim.world.solids]
    for i, sec in enumerate(sim.sections):
        for owner in np.unique(sec.owner):
            reach[int(owner)].append(i)
    return reach


def obstacle_rgb(reach: list[int], n_sensors: int) -> tuple[int, int, int]:
    """Grey: every sensor sees it. Tinted with the sensors' colours: only those see it. Red: none does
    (invisible to the controller)."""
    if not reach:
        return (225, 60, 60)
    if len(reach) == n_sensors:
        return (150, 150, 155)
    c = np.mean([sensor_rgb(i) for i in reach], axis=0)
    return _mix(tuple(int(x) for x in c), (255, 255, 255), 0.25)


class Scene3D:
    def __init__(self, server):
        self.server = server
        self._static: list = []
        self._robot = None
        self._circles = None
        self._dyn_handles: list = []
        self.show_circles = True
        self.show_rays = True
        self.show_rings = False
        self.follow = False
        self._rings: list = []  # one line-segments node per PMF ring, and the φ_out arrow
        self._runs: tuple[str, ...] = ()  # the Compare models runs drawn
        self._ghosts: dict[str, tuple] = {}  # model -> (robot frame, trail node)
        self.geometry_version = -1
        self.scene_version = -1
        #: the merged prism nodes: node name -> the names of the polygon obstacles in it (scene order)
        self.prism_groups: dict[str, tuple[str, ...]] = {}
        self._prism_cache: dict = {}  # (name, polygon WKB, z_min, z_max) -> extruded (vertices, faces)
        # the movers (people who walk): a frame per mover (moved every update) holding its translucent cylinder
        # and name label, and its path on the floor; rebuilt only when the scene's movers change
        self._movers_key: tuple | None = None
        self._mover_handles: list = []
        self.mover_frames: dict[str, object] = {}  # mover name -> its frame (moved to where it is)
        self.mover_bodies: dict[str, object] = {}  # mover name -> its cylinder (clickable in the editor)
        self.movers_version = 0  # bumps when the mover nodes are rebuilt (the editor binds them again)

    # ------------------------------------------------------------------ static geometry
    def _clear_static(self) -> None:
        for h in self._static:
            try:
                h.remove()
            except Exception:  # noqa: BLE001 - already gone
                pass
        self._static.clear()

    def build(self, snap: Snapshot) -> None:
        """(Re)build everything that depends only on the scene's geometry."""
        sc = self.server.scene
        sim = snap.sim
        scene = snap.scene
        self._clear_static()
        self._runs, self._ghosts = (), {}
        add = self._static.append
        x0, y0, x1, y1 = sim.world.bounds
        gx, gy = scene.robot.goal
        st = scene.robot.start
        xs = [x0, x1, gx, st.x_m]
        ys = [y0, y1, gy, st.y_m]
        cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        w, h = max(xs) - min(xs) + 4, max(ys) - min(ys) + 4
        self.frame_box = (cx, cy, w, h)
        if self.scene_version != snap.scene_version:
            # from behind the start, a little to its right, looking at the middle of the way to the goal: the
            # way runs up the view, which is taller than wide between the docked panels
            d = max(4.0, math.hypot(gx - st.x_m, gy - st.y_m))
            ux, uy = (gx - st.x_m) / d, (gy - st.y_m) / d
            # (framed for the view between the docked panels of a 1280x720 laptop screen: the robot at its
            # start in the lower part of the view, the goal in the upper part)
            lx, ly = st.x_m + 0.42 * d * ux, st.y_m + 0.42 * d * uy
            pos = (lx - 0.8 * d * ux + 0.15 * d * uy, ly - 0.8 * d * uy - 0.15 * d * ux, 0.62 * d)
            self.start_view = (pos, (lx, ly, 0.0))
            self.server.initial_camera.position = pos
            self.server.initial_camera.look_at = (lx, ly, 0.0)
            for client in self.server.get_clients().values():
                client.camera.position = self.server.initial_camera.position
                client.camera.look_at = self.server.initial_camera.look_at
        # the floor grid as plain lines (0.5 m cells, darker every 1 m) on the page's white (viser's grid is a
        # plane with a grid shader run for every pixel of the floor)
        add(
            sc.add_line_segments(
                "/world/floor", *floor_grid(cx, cy, math.ceil(w), math.ceil(h)), thickness=1.0, thickness_units="screen"
            )
        )
        n_s = len(scene.sensors)
        reach = obstacle_reach(sim)
        labels = len(scene.obstacles) <= MAX_LABELS  # a label is a page element laid out every frame
        prisms: dict[tuple, list[tuple[str, tuple[np.ndarray, np.ndarray]]]] = {}
        for solid, spec, r in zip(sim.world.solids, scene.obstacles, reach):
            rgb = obstacle_rgb(r, n_s)
            wall = "wall" in spec.name.lower()
            op = 0.45 if wall else 0.92
            name = f"/world/obstacles/{spec.name}"
            if isinstance(solid, BoxSolid):
                sx, sy, sz = spec.box
                add(
                    sc.add_box(
                        name,
                        color=rgb,
                        dimensions=(sx, sy, sz),
                        opacity=op,
                        cast_shadow=False,
                        receive_shadow=False,
                        position=(spec.x_m, spec.y_m, spec.z_min_m + sz / 2),
                        wxyz=yaw_wxyz(spec.yaw_rad),
                    )
                )
            elif isinstance(solid, MeshSolid):
                add(
                    sc.add_mesh_simple(
                        name,
                        vertices=np.asarray(solid.mesh.vertices, dtype=np.float32),
                        faces=np.asarray(solid.mesh.faces, dtype=np.uint32),
                        color=rgb,
                        opacity=op,
                        flat_shading=True,
                        cast_shadow=False,
                        receive_shadow=False,
                    )
                )
            elif spec.cylinder is not None:
                radius, height = spec.cylinder
                add(
                    sc.add_cylinder(
                        name,
                        radius=radius,
                        height=height,
                        color=rgb,
                        opacity=op,
                        radial_segments=32,
                        cast_shadow=False,
                        receive_shadow=False,
                        position=(spec.x_m, spec.y_m, spec.z_min_m + height / 2),
                    )
                )
            elif isinstance(solid, PrismSolid):
                # polygons: every prism of one colour goes into one mesh node, drawn in one call however many
                # there are (an imported map has hundreds, thousands of vertices)
                prisms.setdefault((rgb, op), []).append((spec.name, self._prism(solid)))
            if labels and not wall:
                seen = ", ".join(scene.sensors[i].name for i in r) or "NO sensor (invisible)"
                at = (spec.x_m, spec.y_m) if spec.polygon is None else label_point(solid.polygon)
                add(
                    sc.add_label(
                        f"/world/labels/{spec.name}",
                        f"{spec.name} · top {solid.z_max_m:.2f} m · seen by {seen}",
                        position=(*at, solid.z_max_m + 0.15),
                        font_screen_scale=0.8,
                    )
                )
        self.prism_groups = {}
        for k, ((rgb, op), members) in enumerate(prisms.items()):
            node = f"/world/prisms/{k}"
            v, f = merge_meshes([m for _, m in members])
            add(
                sc.add_mesh_simple(
                    node,
                    vertices=v,
                    faces=f,
                    color=rgb,
                    opacity=op,
                    flat_shading=True,
                    cast_shadow=False,
                    receive_shadow=False,
                )
            )
            self.prism_groups[node] = tuple(n for n, _ in members)
        live = {(s.name, s.polygon.wkb, s.z_min_m, s.z_max_m) for s in sim.world.solids if isinstance(s, PrismSolid)}
        self._prism_cache = {key: m for key, m in self._prism_cache.items() if key in live}
        # each sensor height's section of the world, outlined in that sensor's colour
        for i, (sec, sensor) in enumerate(zip(sim.sections, scene.sensors)):
            if len(sec.segments) == 0:
                continue
            z = sensor.height_m
            seg = section_outline(sim.world.solids, sec)
            pts = np.stack(
                [
                    np.column_stack([seg[:, 0], seg[:, 1], np.full(len(seg), z)]),
                    np.column_stack([seg[:, 2], seg[:, 3], np.full(len(seg), z)]),
                ],
                axis=1,
            )
            add(
                sc.add_line_segments(
                    f"/world/sections/{sensor.name}",
                    points=pts.astype(np.float32),
                    colors=sensor_rgb(i),
                    thickness=3.0,
                    thickness_units="screen",
                )
            )
        # goal
        add(
            sc.add_cylinder(
                "/world/goal/disc",
                radius=max(scene.sim.goal_tolerance, 0.08),
                height=0.02,
                color=GOAL_RGB,
                position=(gx, gy, 0.01),
                cast_shadow=False,
                receive_shadow=False,
            )
        )
        add(
            sc.add_cylinder(
                "/world/goal/pole",
                radius=0.02,
                height=1.4,
                color=GOAL_RGB,
                position=(gx, gy, 0.7),
                cast_shadow=False,
                receive_shadow=False,
            )
        )
        add(sc.add_label("/world/goal/label", "goal", position=(gx, gy, 1.5)))
        self._build_robot(snap)
        self.geometry_version = snap.geometry_version
        self.scene_version = snap.scene_version

    def _prism(self, solid: PrismSolid) -> tuple[np.ndarray, np.ndarray]:
        """A polygon obstacle's extruded mesh, world coordinates; kept while its geometry stays (an edit of one
        obstacle of a map re-extrudes that one only)."""
        key = (solid.name, solid.polygon.wkb, solid.z_min_m, solid.z_max_m)
        mesh = self._prism_cache.get(key)
        if mesh is None:
            mesh = self._prism_cache[key] = extrude(solid.polygon, solid.z_min_m, solid.z_max_m)
        return mesh

    def _build_robot(self, snap: Snapshot) -> None:
        sc = self.server.scene
        sim = snap.sim
        robot: RobotModel = sim.robot
        self._robot = sc.add_frame(
            "/robot", show_axes=False, position=(*snap.pose[:2], 0.0), wxyz=yaw_wxyz(snap.pose[2])
        )
        self._static.append(self._robot)  # removing the frame removes its children

        def add(_handle) -> None:
            return None

        colours = {"body": (190, 200, 215), "baggage": (200, 150, 80)}
        for part in robot.parts:
            name = f"/robot/parts/{part.name}"
            rgb = colours.get(part.name, (90, 90, 100))
            if part.name == "body":
                r = float(shapely.minimum_bounding_radius(part.shape))
                add(
                    sc.add_cylinder(
                        name,
                        radius=r,
                        height=part.z_max_m - part.z_min_m,
                        color=rgb,
                        position=(0.0, 0.0, (part.z_min_m + part.z_max_m) / 2),
                        cast_shadow=False,
                        receive_shadow=False,
                    )
                )
                # the front: a small block on top of the body
                add(
                    sc.add_box(
                        "/robot/parts/front",
                        color=(40, 40, 40),
                        dimensions=(0.16, 0.06, 0.04),
                        position=(r - 0.08, 0.0, part.z_max_m + 0.02),
                        cast_shadow=False,
                        receive_shadow=False,
                    )
                )
            else:
                v, f = prism(part.shape, part.z_min_m, part.z_max_m)
                add(
                    sc.add_mesh_simple(
                        name, vertices=v, faces=f, color=rgb, flat_shading=True, cast_shadow=False, receive_shadow=False
                    )
                )
        # the model the controller uses at each sensor height (mode-dependent), as translucent cylinders
        self._circles = sc.add_frame("/robot/circles", show_axes=False, visible=self.show_circles)
        for i, (circ, sensor) in enumerate(zip(sim.controller.circles_h, snap.scene.sensors)):
            for j in range(len(circ)):
                x, y = circ.xy[j]
                add(
                    sc.add_cylinder(
                        f"/robot/circles/{sensor.name}_{j}",
                        radius=float(circ.r[j]),
                        height=0.1,
                        color=sensor_rgb(i),
                        opacity=0.3,
                        position=(float(x), float(y), sensor.height_m),
                        cast_shadow=False,
                        receive_shadow=False,
                    )
                )

    def _robot_meshes(self, sim: Simulator) -> list[tuple[np.ndarray, np.ndarray]]:
        return [prism(part.shape, part.z_min_m, part.z_max_m) for part in sim.robot.parts]

    def _build_ghosts(self, snap: Snapshot) -> None:
        """Compare models: a translucent robot and a trail per run, in the run's colour."""
        sc = self.server.scene
        for frame, trail in self._ghosts.values():
            for h in (frame, trail):
                try:
                    h.remove()
                except Exception:  # noqa: BLE001 - already gone
                    pass
        self._ghosts = {}
        meshes = self._robot_meshes(snap.sim)
        v, f = merge_meshes(meshes)
        for r in snap.runs:
            rgb = run_rgb(r.model)
            frame = sc.add_frame(f"/runs/{r.model}", show_axes=False)
            sc.add_mesh_simple(
                f"/runs/{r.model}/body",
                vertices=v,
                faces=f,
                color=rgb,
                opacity=0.4,
                flat_shading=True,
                cast_shadow=False,
                receive_shadow=False,
            )
            trail = sc.add_line_segments(
                f"/run_trails/{r.model}",
                points=np.zeros((TRAIL_MAX, 2, 3), np.float32),
                colors=np.tile(np.array(rgb, np.uint8), (TRAIL_MAX, 2, 1)),
                thickness=3.0,
                thickness_units="screen",
            )
            self._ghosts[r.model] = (frame, trail)
        self._runs = tuple(r.model for r in snap.runs)

    def _mover_nodes(self, snap: Snapshot) -> None:
        """A translucent cylinder in its own colour and a name label per mover, in a frame that each update
        moves to where the mover is; its path (or a random walk's box) as a thin line on the floor."""
        sc = self.server.scene
        for h in self._mover_handles:
            try:
                h.remove()
            except Exception:  # noqa: BLE001 - already gone
                pass
        self._mover_handles, self.mover_frames, self.mover_bodies = [], {}, {}
        movers = snap.scene.movers
        xy = snap.mover_xy if snap.mover_xy is not None else np.zeros((len(movers), 2))
        for i, (m, (x, y)) in enumerate(zip(movers, xy)):
            rgb = mover_rgb(i)
            frame = sc.add_frame(f"/movers/{m.name}", show_axes=False, position=(float(x), float(y), 0.0))
            body = sc.add_cylinder(
                f"/movers/{m.name}/body",
                radius=m.radius_m,
                height=m.height_m,
                color=rgb,
                opacity=MOVER_OPACITY,
                radial_segments=24,
                position=(0.0, 0.0, m.height_m / 2),
                cast_shadow=False,
                receive_shadow=False,
            )
            sc.add_label(
                f"/movers/{m.name}/label", m.name, position=(0.0, 0.0, m.height_m + 0.15), font_screen_scale=0.8
            )
            self._mover_handles.append(frame)  # removing the frame removes its children
            seg = mover_path_segments(m)
            if len(seg):
                self._mover_handles.append(
                    sc.add_line_segments(
                        f"/mover_paths/{m.name}", points=seg, colors=rgb, thickness=1.5, thickness_units="screen"
                    )
                )
            self.mover_frames[m.name], self.mover_bodies[m.name] = frame, body
        self._movers_key = movers
        self.movers_version += 1

    def _update_movers(self, snap: Snapshot) -> None:
        if snap.scene.movers != self._movers_key:
            self._mover_nodes(snap)
        if snap.mover_xy is None:
            return
        for m, (x, y) in zip(snap.scene.movers, snap.mover_xy):
            self.mover_frames[m.name].position = (float(x), float(y), 0.0)

    def set_show_circles(self, show: bool) -> None:
        self.show_circles = bool(show)
        if self._circles is not None:
            self._circles.visible = self.show_circles

    # ------------------------------------------------------------------ per update
    # The moving things keep their scene nodes and a fixed array size: an update assigns new points to
    # existing nodes (re-adding nodes would rebuild materials and recompile shaders in the browser).
    def _dynamic_nodes(self, snap: Snapshot) -> None:
        sc = self.server.scene
        for h in self._dyn_handles:
            try:
                h.remove()
            except Exception:  # noqa: BLE001 - already gone
                pass
        self._dyn_handles = []
        # every sensor's scan in one point cloud and one line-segments node, coloured per sensor
        n = [len(range(0, len(scan.angles_rad), HIT_STRIDE)) for scan in snap.scans]
        m = [len(range(0, len(scan.angles_rad), RAY_STRIDE)) for scan in snap.scans]
        hit_rgb = np.concatenate([np.tile(np.array(sensor_rgb(i), np.uint8), (k, 1)) for i, k in enumerate(n)])
        ray_rgb = np.concatenate(
            [np.tile(np.array(_mix(sensor_rgb(i), (255, 255, 255), 0.2), np.uint8), (k, 2, 1)) for i, k in enumerate(m)]
        )
        self._hits = sc.add_point_cloud(
            "/scan/hits",
            points=np.zeros((sum(n), 3), np.float32),
            colors=hit_rgb,
            point_size=0.05,
            point_shape="circle",
            visible=self.show_rays,
        )
        self._rays = sc.add_line_segments(
            "/scan/rays",
            points=np.zeros((sum(m), 2, 3), np.float32),
            colors=ray_rgb,
            thickness=1.0,
            thickness_units="screen",
            visible=self.show_rays,
        )
        self._hit_rgb = hit_rgb
        self._memory = sc.add_point_cloud(
            "/scan/remembered",
            points=np.zeros((MEMORY_MAX, 3), np.float32),
            colors=np.tile(np.array(MEMORY_RGB, np.uint8), (MEMORY_MAX, 1)),
            point_size=0.04,
            point_shape="circle",
            visible=self.show_rays,
        )
        self._dyn_handles += [self._hits, self._rays, self._memory]
        self._trail = sc.add_line_segments(
            "/trail",
            points=np.zeros((TRAIL_MAX, 2, 3), np.float32),
            colors=np.tile(np.array(MIX_RGB, np.uint8), (TRAIL_MAX, 2, 1)),
            thickness=3.0,
            thickness_units="screen",
        )
        self._arrow = sc.add_arrows(
            "/command/velocity",
            points=np.zeros((1, 2, 3), np.float32),
            colors=np.array([MIX_RGB], np.uint8),
            shaft_radius=0.025,
            head_radius=0.06,
            head_length=0.12,
            visible=False,
        )
        self._arc = sc.add_line_segments(
            "/command/rotation",
            points=np.zeros((ARC_N, 2, 3), np.float32),
            colors=np.tile(np.array(H_RGB, np.uint8), (ARC_N, 2, 1)),
            thickness=4.0,
            thickness_units="screen",
            visible=False,
        )
        self._ball = sc.add_icosphere(
            "/command/orientation", radius=0.05, color=H_RGB, cast_shadow=False, receive_shadow=False
        )
        self._dyn_handles += [self._trail, self._arrow, self._arc, self._ball]
        self._dyn_shape = tuple(len(s.angles_rad) for s in snap.scans)

    def set_show_rings(self, show: bool) -> None:
        self.show_rings = bool(show)
        for h in self._rings:
            h.visible = self.show_rings

    def _ring_nodes(self, snap: Snapshot) -> None:
        """One line-segments node per PMF ring: tμ_o per height (its sensor's colour, at its height), tμ_mix on
        the floor, rμ_mix above the robot; and the φ_out arrow."""
        sc = self.server.scene
        for h in self._rings:
            try:
                h.remove()
            except Exception:  # noqa: BLE001 - already gone
                pass
        c = snap.control
        colours = [sensor_rgb(i) for i in range(len(c.heights_m))] + [MIX_RGB, H_RGB]
        names = [f"tmu_o_{s.name}" for s in snap.scene.sensors][: len(c.heights_m)] + ["tmu_mix", "rmu_mix"]
        self._rings = [
            sc.add_line_segments(
                f"/pmf_rings/{n}",
                points=np.zeros((RING_N, 2, 3), np.float32),
                colors=np.tile(np.array(rgb, np.uint8), (RING_N, 2, 1)),
                thickness=2.0,
                thickness_units="screen",
                visible=self.show_rings,
            )
            for n, rgb in zip(names, colours)
        ]
        self._rings.append(
            sc.add_arrows(
                "/pmf_rings/phi_out",
                points=np.zeros((1, 2, 3), np.float32),
                colors=np.array([MIX_RGB], np.uint8),
                shaft_radius=0.015,
                head_radius=0.04,
                head_length=0.08,
                visible=self.show_rings,
            )
        )
        self._ring_shape = (len(c.heights_m), len(c.phi_rad))

    @staticmethod
    def ring_points(
        phi: np.ndarray, grade: np.ndarray, centre: tuple[float, float, float], z: float, r0: float
    ) -> np.ndarray:
        """(RING_N, 2, 3): a PMF over the direction grid as a closed ring around ``centre`` (x, y, yaw) at
        height z, radius r0 + RING_GAIN_M x grade (the grid resampled to RING_N directions, the PMF's least
        grade in each: a narrow gap in it stays visible)."""
        k = len(phi)
        edges = np.linspace(0, k, RING_N + 1).round().astype(int)
        g = np.minimum.reduceat(np.asarray(grade, dtype=float), edges[:-1])
        a = phi[edges[:-1]] + centre[2]
        rr = r0 + RING_GAIN_M * g
        p = np.column_stack([centre[0] + rr * np.cos(a), centre[1] + rr * np.sin(a), np.full(RING_N, z)])
        return np.stack([p, np.roll(p, -1, axis=0)], axis=1).astype(np.float32)

    def _update_rings(self, snap: Snapshot) -> None:
        c = snap.control
        if getattr(self, "_ring_shape", None) != (len(c.heights_m), len(c.phi_rad)):
            self._ring_nodes(snap)
        if not self.show_rings:
            return
        sx, sy, syaw = snap.sensed_pose
        r0 = float(getattr(snap.sim.controller, "_model_reach", 0.5)) + 0.05
        for i, z in enumerate(c.heights_m):
            self._rings[i].points = self.ring_points(c.phi_rad, c.mu_obstacle_h[i], snap.sensed_pose, z, r0)
        n = len(c.heights_m)
        self._rings[n].points = self.ring_points(c.phi_rad, c.mu_mix, snap.sensed_pose, MIX_Z, r0)
        self._rings[n + 1].points = self.ring_points(c.phi_rad, c.rot_mu_mix, snap.sensed_pose, TOP_Z + 0.08, r0)
        k = int(np.abs(np.angle(np.exp(1j * (c.phi_rad - c.phi_out_rad)))).argmin())
        a = syaw + c.phi_out_rad
        rr = r0 + RING_GAIN_M * float(c.mu_mix[k])
        self._rings[n + 2].points = np.array(
            [[[sx, sy, MIX_Z], [sx + rr * math.cos(a), sy + rr * math.sin(a), MIX_Z]]], dtype=np.float32
        )

    def _update_memory(self, snap: Snapshot) -> None:
        """The memory as the control record holds it (docs/method.md §7.5): the hits judged moving in magenta,
        the remembered points (out of view, kept) grey, each at its LRF's height."""
        c = snap.control
        sx, sy, syaw = snap.sensed_pose
        cos, sin = math.cos(syaw), math.sin(syaw)
        colors = self._hit_rgb
        if c.moving_h and any(m.any() for m in c.moving_h):
            beams = [np.zeros(len(s.angles_rad), bool) for s in snap.scans]
            for b, s, m in zip(beams, snap.scans, c.moving_h):
                b[s.hit] = m
            colors = self._hit_rgb.copy()
            colors[np.concatenate([b[::HIT_STRIDE] for b in beams])] = MOVING_RGB
        if colors is not getattr(self, "_hit_rgb_shown", None):
            self._hits.colors = colors
            self._hit_rgb_shown = colors
        pts = []
        for scan, used in zip(snap.scans, c.points_h):
            old = used[len(scan.points_m) :]
            if len(old):
                pts.append(
                    np.column_stack(
                        [
                            sx + cos * old[:, 0] - sin * old[:, 1],
                            sy + sin * old[:, 0] + cos * old[:, 1],
                            np.full(len(old), scan.height_m),
                        ]
                    )
                )
        z0 = snap.scans[0].height_m if snap.scans else 0.0
        buf = np.tile(np.array([sx, sy, z0], np.float32), (MEMORY_MAX, 1))
        if pts:
            p = np.concatenate(pts)[:MEMORY_MAX]
            buf[: len(p)] = p
        if pts or getattr(self, "_memory_drawn", True):
            self._memory.points = buf
        self._memory_drawn = bool(pts)

    def set_show_rays(self, show: bool) -> None:
        self.show_rays = bool(show)
        for h in (getattr(self, "_hits", None), getattr(self, "_rays", None), getattr(self, "_memory", None)):
            if h is not None:
                h.visible = self.show_rays

    def update(self, snap: Snapshot) -> None:
        if snap.geometry_version != self.geometry_version or snap.scene_version != self.scene_version:
            self.build(snap)
        if getattr(self, "_dyn_shape", None) != tuple(len(s.angles_rad) for s in snap.scans):
            self._dynamic_nodes(snap)
        x, y, yaw = snap.pose
        self._robot.position = (x, y, 0.0)
        self._robot.wxyz = yaw_wxyz(yaw)
        # scans, world frame, from where they were taken; a beam that hit nothing collapses to its origin
        sx, sy, syaw = snap.sensed_pose
        ends, rays = [], []
        for scan in snap.scans:
            ang = scan.angles_rad + syaw
            r = np.where(scan.hit, scan.ranges_m, 0.0)
            end = np.column_stack(
                [sx + r * np.cos(ang), sy + r * np.sin(ang), np.full(len(ang), scan.height_m)]
            ).astype(np.float32)
            ends.append(end[::HIT_STRIDE])
            sub = end[::RAY_STRIDE]
            origin = np.array([sx, sy, scan.height_m], dtype=np.float32)
            rays.append(np.stack([np.broadcast_to(origin, sub.shape), sub], axis=1))
        self._hits.points = np.concatenate(ends)
        self._rays.points = np.concatenate(rays)
        self._update_memory(snap)
        # trail: the path so far, resampled to a fixed number of segments
        tr = snap.trail
        idx = np.linspace(0, len(tr) - 1, TRAIL_MAX + 1).round().astype(int)
        p = np.column_stack([tr[idx], np.full(len(idx), 0.02)]).astype(np.float32)
        self._trail.points = np.stack([p[:-1], p[1:]], axis=1)
        # commanded velocity (world frame) and rotation: from the control record
        c = snap.control
        heading = syaw + c.phi_out_rad
        length = 2.0 * c.v  # the distance covered in 2 s
        self._arrow.points = np.array(
            [[[x, y, TOP_Z], [x + length * math.cos(heading), y + length * math.sin(heading), TOP_Z]]], dtype=np.float32
        )
        self._arrow.visible = length > 1e-3
        # rotation: an arc from the present front to the chosen orientation ψ_ori, and a ball at its end
        psi = c.psi_ori_rad
        th = yaw + np.linspace(0.0, psi, ARC_N + 1)
        rr = 0.55
        arc = np.column_stack([x + rr * np.cos(th), y + rr * np.sin(th), np.full(ARC_N + 1, TOP_Z)]).astype(np.float32)
        self._arc.points = np.stack([arc[:-1], arc[1:]], axis=1)
        self._arc.visible = abs(psi) > 1e-6
        self._ball.position = tuple(float(v) for v in arc[-1])
        self._update_rings(snap)
        self._update_movers(snap)
        # Compare models: every run's translucent robot and trail (the red trail is this run's own)
        if tuple(r.model for r in snap.runs) != self._runs:
            self._build_ghosts(snap)
        for r in snap.runs:
            frame, trail = self._ghosts[r.model]
            frame.position = (r.pose[0], r.pose[1], 0.0)
            frame.wxyz = yaw_wxyz(r.pose[2])
            tr = r.trail
            idx = np.linspace(0, len(tr) - 1, TRAIL_MAX + 1).round().astype(int)
            p = np.column_stack([tr[idx], np.full(len(idx), 0.03)]).astype(np.float32)
            trail.points = np.stack([p[:-1], p[1:]], axis=1)
        if self.follow:
            self.follow_robot(snap.pose)

    # ------------------------------------------------------------------ the camera
    def follow_robot(self, pose) -> None:
        """Every tab's camera looks at the robot, from where it stood relative to what it looked at."""
        x, y = pose[0], pose[1]
        for client in self.server.get_clients().values():
            cam = client.camera
            off = np.asarray(cam.position) - np.asarray(cam.look_at)
            if not np.all(np.isfinite(off)) or np.linalg.norm(off) < 1e-6:
                off = np.array([-3.0, -3.0, 3.0])
            with client.atomic():
                cam.look_at = (x, y, 0.5)
                cam.position = tuple(float(v) for v in (np.array([x, y, 0.5]) + off))

    def set_view(self, which: str, client) -> None:
        """Camera presets for one tab (or all): ``start`` frames the scene and the robot at its start, ``top``
        looks straight down on the whole scene."""
        clients = [client] if client is not None else list(self.server.get_clients().values())
        cx, cy, w, h = getattr(self, "frame_box", (0.0, 0.0, 10.0, 10.0))
        for c in clients:
            with c.atomic():
                if which == "top":
                    c.camera.position = (cx, cy - 0.05, 1.0 * max(w, h))
                    c.camera.look_at = (cx, cy, 0.0)
                else:
                    pos, look = getattr(self, "start_view", ((cx - 5, cy - 5, 5), (cx, cy, 0)))
                    c.camera.look_at = look
                    c.camera.position = pos
