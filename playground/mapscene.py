"""A ROS occupancy map as a scene: ``playground import-map MAP.yaml --out scenes/NAME.yaml``.

The map's occupied cells (and, with ``unknown="obstacle"``, its unknown ones) become polygon obstacles, one
prism per group of connected cells with its holes, simplified within half a cell (:mod:`playground.mapimport`),
all of one height. The scene is validated like any scene file before anything is written, so a bad map, a
start inside a wall or an unreachable default leaves no file behind.

Without ``--start``/``--goal`` the importer picks them itself, on a grid of about 0.25 m: the start is the
free place with the largest clearance, the goal the place farthest from it that is connected to it through free
space and has clearance for the whole robot turning on the spot (its reach + 0.2 m).

A large map's polygons go to a GeoJSON file beside the scene (``NAME.walls.geojson``, one ``polygons:`` entry
in the scene), which loads in milliseconds where megabytes of YAML would take minutes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np
import shapely
from ruamel.yaml.comments import CommentedMap, CommentedSeq

from .fileio import atomic_write, dump_yaml
from .mapimport import MapError, OccupancyMap, occupied_polygons, read_ros_map, read_route_graph
from .robots import ROBOTS
from .specs import SceneError
from .world import grid_components

DECIMALS = 6


def robot_reach_m(robot: str) -> float:
    """The radius of the circle around the whole robot (its parts at every height): how far it reaches when it
    turns on the spot."""
    from .robot import RobotModel
    from .scene import scene_from_mapping

    spec = scene_from_mapping(
        {
            "name": robot,
            "robot": {"start": {"x": 0, "y": 0}, "goal": {"x": 1, "y": 0}, **ROBOTS[robot]},
            "obstacles": [],
        }
    ).robot
    return float(RobotModel.from_spec(spec).enclosing.r[0])


def _flow(values) -> CommentedSeq:
    s = CommentedSeq(values)
    s.fa.set_flow_style()
    return s


def _ring(coords, flow: bool = False) -> CommentedSeq:
    """A ring's points, one ``[x, y]`` a line (``flow``: all on one line)."""
    pts = np.asarray(coords)[:-1]  # shapely repeats the first point at the end
    ring = CommentedSeq(_flow([round(float(x), DECIMALS), round(float(y), DECIMALS)]) for x, y in pts)
    if flow:
        ring.fa.set_flow_style()
    return ring


def _pool_blocked(blocked: np.ndarray, stride: int) -> np.ndarray:
    """The map in cells of ``stride`` × ``stride`` map cells: a coarse cell is blocked when any of its cells is
    (beyond the map's edge counts as blocked)."""
    h, w = blocked.shape
    hc, wc = -(-h // stride), -(-w // stride)
    pad = np.ones((hc * stride, wc * stride), dtype=bool)
    pad[:h, :w] = blocked
    return pad.reshape(hc, stride, wc, stride).any(axis=(1, 3))


def _chamfer_cells(blocked: np.ndarray, cap: int) -> np.ndarray:
    """Distance of each cell's centre to the nearest blocked cell's centre, in cells, along 8-neighbour steps
    (1 and √2; at most 8.3 % above the straight distance), up to ``cap`` cells (inf beyond)."""
    inf = np.inf
    d = np.where(blocked, 0.0, inf)
    steps = [(0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2.0)), (1, -1, math.sqrt(2.0))]
    for _ in range(cap):
        new = d.copy()
        for dy, dx, w in steps:
            for sgn in (1, -1):
                ay, ax = dy * sgn, dx * sgn
                src = d[max(ay, 0) : d.shape[0] + min(ay, 0), max(ax, 0) : d.shape[1] + min(ax, 0)]
                dst = new[max(-ay, 0) : d.shape[0] + min(-ay, 0), max(-ax, 0) : d.shape[1] + min(-ax, 0)]
                np.minimum(dst, src + w, out=dst)
        if np.array_equal(new, d):
            break
        d = new
    d[d > cap] = inf
    return d


def _clearance_grid(
    occ: OccupancyMap, blocked: np.ndarray, step_m: float = 0.25, cap_m: float = 10.0
) -> tuple[np.ndarray, np.ndarray, float]:
    """Free places on a grid of about ``step_m``: (xy (N, 2), clearance m (N,), connectivity grid). The clearance
    is a lower bound of the distance to the nearest blocked map cell (capped at ``cap_m``): the 8-neighbour
    distance on the coarse grid, less its 8.3 % excess and the reach of a coarse cell's corner."""
    stride = max(1, int(round(step_m / occ.resolution_m)))
    cell = stride * occ.resolution_m
    coarse = _pool_blocked(blocked, stride)
    d = _chamfer_cells(coarse, int(math.ceil(cap_m / cell)) + 2)
    clear = np.maximum(np.minimum(d * cell, cap_m) / (1.0 + 0.0824) - cell / math.sqrt(2.0), 0.0)
    clear[coarse] = 0.0
    h = blocked.shape[0]
    rows, cols = np.mgrid[0 : coarse.shape[0], 0 : coarse.shape[1]]
    x, y = occ.grid_to_world(cols * stride + stride / 2, h - (rows * stride + stride / 2))
    return np.stack([x, y], axis=-1), clear, coarse


def default_start_goal(
    occ: OccupancyMap, polys, unknown: str, reach_m: float, source: str
) -> tuple[tuple[float, float, float], tuple[float, float]]:
    """The start with the most clearance, and the goal farthest from it among the places with clearance for the
    robot (``reach_m`` + 0.2 m) connected to the start through free space. On a grid of about 0.25 m (a coarse
    cell is free when all its map cells are); the two places are then checked exactly against the polygons."""
    blocked = occ.occupied | (occ.unknown if unknown == "obstacle" else np.zeros_like(occ.occupied))
    xy, clear, coarse = _clearance_grid(occ, blocked)
    need = reach_m + 0.2
    if not (~coarse).any():
        raise MapError(source, "image", "expected free cells to place the robot in, found none")
    flat = clear.ravel()
    s = int(np.argmax(flat))
    label = grid_components(~coarse).ravel()
    ok = (label == label[s]) & (flat >= need)
    if flat[s] < need or ok.sum() < 2:
        raise MapError(
            source,
            "--start",
            f"expected a free place with {need:.2f} m clearance for the robot; none found: give --start and --goal",
        )
    pts = xy.reshape(-1, 2)
    d = np.where(ok, np.hypot(*(pts - pts[s]).T), -1.0)
    g = int(np.argmax(d))
    if polys:  # the lower bound is conservative; say so if it ever was not
        _, exact = shapely.STRtree(polys).query_nearest(shapely.points(pts[[s, g]]), return_distance=True)
        if np.min(exact) < need - 1e-9:
            raise MapError(source, "--start", "expected a start and a goal with clearance; give --start and --goal")
    sx, sy = pts[s]
    gx, gy = pts[g]
    return (float(sx), float(sy), math.degrees(math.atan2(gy - sy, gx - sx))), (float(gx), float(gy))


class _MapRead(NamedTuple):
    path: Path
    occ: OccupancyMap
    polys: list
    start: tuple[float, float, float]
    goal: tuple[float, float]


def _read_map(map_yaml, height_m, unknown, start, goal, robot) -> _MapRead:
    map_yaml = Path(map_yaml)
    if not height_m > 0:
        raise MapError(map_yaml, "--height", f"expected a positive height in metres, got {height_m:g}")
    if robot not in ROBOTS:
        raise MapError(map_yaml, "--robot", f"expected one of {', '.join(ROBOTS)}, got {robot!r}")
    occ = read_ros_map(map_yaml)
    polys = occupied_polygons(occ, unknown)
    if start is None or goal is None:
        s, g = default_start_goal(occ, polys, unknown, robot_reach_m(robot), str(map_yaml))
        start = start if start is not None else s
        goal = goal if goal is not None else g
    return _MapRead(map_yaml, occ, polys, start, goal)


def map_scene_mapping(
    map_yaml: str | Path,
    name: str | None = None,
    height_m: float = 1.5,
    unknown: Literal["obstacle", "free"] = "obstacle",
    start: tuple[float, float, float] | None = None,
    goal: tuple[float, float] | None = None,
    robot: str = "long",
    max_time_s: float | None = None,
    polygons_file: str | None = None,
) -> CommentedMap:
    """The scene mapping of a ROS map (nothing written). Raises :class:`MapError` for a bad map. With
    ``polygons_file``, the obstacles are one entry ``{name: map, polygons: FILE, height}``, the polygons being
    for the caller to write there (:func:`map_rings`, :func:`playground.polyfile.write_polygons`)."""
    read = _read_map(map_yaml, height_m, unknown, start, goal, robot)
    return _mapping(read, name, height_m, unknown, robot, max_time_s, polygons_file)


def _mapping(read: _MapRead, name, height_m, unknown, robot, max_time_s, polygons_file) -> CommentedMap:
    map_yaml, occ, polys, start, goal = read
    obstacles = CommentedSeq()
    if polygons_file is not None:
        o = CommentedMap(name="map", polygons=polygons_file, height=float(height_m))
        o.fa.set_flow_style()
        obstacles.append(o)
    else:
        for i, p in enumerate(polys):
            o = CommentedMap(name=f"map_{i}")
            o["height"] = float(height_m)
            o["polygon"] = _ring(p.exterior.coords)
            if p.interiors:
                o["holes"] = CommentedSeq(_ring(r.coords, flow=True) for r in p.interiors)
            obstacles.append(o)
    dist = math.hypot(goal[0] - start[0], goal[1] - start[1])
    m = CommentedMap()
    m["name"] = name or map_yaml.stem
    m["description"] = (
        f"imported from {map_yaml.name}: {occ.shape[1]} x {occ.shape[0]} cells at "
        f"{occ.resolution_m:g} m, unknown cells as {'obstacles' if unknown == 'obstacle' else 'free'}, "
        f"walls {height_m:g} m tall"
    )
    m["robot"] = CommentedMap(
        start=CommentedMap(x=round(start[0], 3), y=round(start[1], 3), yaw_deg=round(start[2], 1)),
        goal=CommentedMap(x=round(goal[0], 3), y=round(goal[1], 3)),
    )
    for k in ("start", "goal"):
        m["robot"][k].fa.set_flow_style()
    for k, v in ROBOTS[robot].items():
        m["robot"][k] = CommentedMap(v)
        m["robot"][k].fa.set_flow_style()
    m["sim"] = CommentedMap(max_time=float(max_time_s if max_time_s is not None else max(60.0, round(8 * dist))))
    m["sim"].fa.set_flow_style()
    m["obstacles"] = obstacles
    where = f" (in {polygons_file})" if polygons_file else ""
    m.yaml_set_start_comment(
        f"Imported by `playground import-map {map_yaml.name}`: {len(polys)} polygon obstacles{where}."
    )
    return m


def map_rings(polys) -> list[tuple[tuple, tuple]]:
    """Each polygon's (outer ring, holes), rounded as the scene writes them (shapely's repeated last point
    dropped)."""

    def ring(coords):
        return tuple((round(float(x), DECIMALS), round(float(y), DECIMALS)) for x, y in np.asarray(coords)[:-1])

    return [(ring(p.exterior.coords), tuple(ring(r.coords) for r in p.interiors)) for p in polys]


#: from this many polygon vertices on, import-map writes the polygons to a GeoJSON file beside the scene
INLINE_MAX_VERTICES = 5000


def import_map(
    map_yaml: str | Path,
    out: str | Path,
    name: str | None = None,
    height_m: float = 1.5,
    unknown: Literal["obstacle", "free"] = "obstacle",
    start: tuple[float, float, float] | None = None,
    goal: tuple[float, float] | None = None,
    robot: str = "long",
    max_time_s: float | None = None,
    polygons: str = "auto",
) -> Path:
    """Write the scene of a ROS map to ``out`` (atomically), after validating it; the path written.

    ``polygons``: ``inline`` writes every polygon into the scene; ``file`` writes them to ``NAME.walls.geojson``
    beside it (playground/polyfile.py), referenced by one obstacle entry; ``auto`` (default) takes ``file``
    from :data:`INLINE_MAX_VERTICES` vertices on, where a YAML file of megabytes would take ruamel minutes to
    read. Raises :class:`MapError` (bad map or option) or :class:`SceneError` (the scene it makes is not
    valid: a start inside a wall, say); nothing is written then."""
    from .polyfile import polygons_text
    from .scene import check_scene, scene_from_mapping

    out = Path(out)
    if polygons not in ("auto", "inline", "file"):
        raise MapError(map_yaml, "--polygons", f"expected auto, inline or file, got {polygons!r}")
    read = _read_map(map_yaml, height_m, unknown, start, goal, robot)
    rings = map_rings(read.polys)
    n_vertices = sum(len(o) + sum(len(h) for h in hs) for o, hs in rings)
    to_file = polygons == "file" or (polygons == "auto" and n_vertices >= INLINE_MAX_VERTICES)
    side = out.with_name(out.stem + ".walls.geojson")
    mapping = _mapping(read, name, height_m, unknown, robot, max_time_s, side.name if to_file else None)
    # validated as plain data, the polygons inline (the numbers the file will hold): no YAML re-parse
    plain = json.loads(json.dumps({k: v for k, v in mapping.items() if k != "obstacles"}))
    plain["obstacles"] = [
        {
            "name": f"map_{i}",
            "height": float(height_m),
            "polygon": [list(p) for p in o],
            **({"holes": [[list(p) for p in r] for r in h]} if h else {}),
        }
        for i, (o, h) in enumerate(rings)
    ]
    try:
        check_scene(scene_from_mapping(plain, str(out), out.parent))
    except SceneError as e:
        option = {"robot.start": "--start", "robot.goal": "--goal"}.get(e.field_path, e.field_path)
        raise MapError(map_yaml, option, e.message) from None
    text = dump_yaml(mapping)
    out.parent.mkdir(parents=True, exist_ok=True)
    if to_file:
        atomic_write(side, polygons_text(rings, DECIMALS))
    atomic_write(out, text)
    return out


def route_overrides(graph_path: str | Path) -> list[tuple[str, list[str]]]:
    """One episode per route edge: (a label, the ``--set`` overrides that put start and goal on its nodes, the
    start facing the goal)."""
    graph = read_route_graph(graph_path)
    out = []
    for a, b in graph.edges:
        (ax, ay), (bx, by) = graph.nodes[a], graph.nodes[b]
        yaw = math.degrees(math.atan2(by - ay, bx - ax))
        out.append(
            (
                f"{a}->{b}",
                [
                    f"robot.start.x={ax:.6g}",
                    f"robot.start.y={ay:.6g}",
                    f"robot.start.yaw_deg={yaw:.6g}",
                    f"robot.goal.x={bx:.6g}",
                    f"robot.goal.y={by:.6g}",
                ],
            )
        )
    return out


def _floats(text: str, n: tuple[int, ...], option: str) -> tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in text.split(","))
    except ValueError:
        vals = ()
    if len(vals) not in n:
        want = " or ".join({2: "x,y", 3: "x,y,yaw_deg"}[k] for k in n)
        raise MapError("<command line>", option, f"expected {want} in metres (and degrees), got {text!r}")
    return vals


def add_parser(sub: Any) -> None:
    p = sub.add_parser("import-map", help="turn a ROS map_server map (YAML + PGM/PNG) into a scene of polygons")
    p.add_argument("map", help="the map's YAML file")
    p.add_argument("--out", required=True, help="the scene file to write, e.g. scenes/depot.yaml")
    p.add_argument("--height", type=float, default=1.5, help="height of the walls in metres (default 1.5)")
    p.add_argument(
        "--unknown",
        choices=("obstacle", "free"),
        default="obstacle",
        help="unknown cells as obstacles (default) or as free space",
    )
    p.add_argument("--start", help="x,y[,yaw_deg] of the robot's start (default: the most open place)")
    p.add_argument("--goal", help="x,y of the goal (default: the reachable place farthest from the start)")
    p.add_argument("--robot", choices=tuple(ROBOTS), default="long", help="the robot (default: long baggage)")
    p.add_argument(
        "--polygons",
        choices=("auto", "inline", "file"),
        default="auto",
        help=f"polygons in the scene, or in NAME.walls.geojson beside it (auto: the file from "
        f"{INLINE_MAX_VERTICES} vertices on)",
    )
    p.set_defaults(func=cmd_import_map)


def cmd_import_map(args) -> int:
    import sys

    try:
        start = _floats(args.start, (2, 3), "--start") if args.start else None
        if start is not None and len(start) == 2:
            start = (*start, 0.0)
        goal = _floats(args.goal, (2,), "--goal") if args.goal else None
        out = import_map(
            args.map,
            args.out,
            height_m=args.height,
            unknown=args.unknown,
            start=start,
            goal=goal,
            robot=args.robot,
            polygons=args.polygons,
        )
    except MapError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    side = out.with_name(out.stem + ".walls.geojson")
    in_file = side.exists() and f"polygons: {side.name}" in out.read_text()
    print(f"wrote {out}" + (f" and {side}" if in_file else ""))
    return 0
