"""A ROS occupancy map as a scene: ``playground import-map MAP.yaml --out scenes/NAME.yaml``.

The map's occupied cells (and, with ``unknown="obstacle"``, its unknown ones) become polygon obstacles, one
prism per group of connected cells with its holes, simplified within half a cell (:mod:`playground.mapimport`),
all of one height. The scene is validated like any scene file before anything is written, so a bad map, a
start inside a wall or an unreachable default leaves no file behind.

Without ``--start``/``--goal`` the importer picks them itself: the start is the free point of the map with the
largest clearance, the goal the free point, reachable from it through free cells and with clearance for the
robot's widest part, farthest from the start.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
import shapely
from ruamel.yaml.comments import CommentedMap, CommentedSeq

from .fileio import atomic_write, dump_yaml
from .mapimport import MapError, OccupancyMap, occupied_polygons, read_ros_map, read_route_graph
from .robots import ROBOTS
from .scene import loads_scene
from .specs import SceneError
from .world import connected_components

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


def _free_component_points(
    occ: OccupancyMap, blocked: np.ndarray, polys, clearance_m: float, step_m: float = 0.25
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sample points on a grid over the map's free cells: (xy (N, 2), clearance (N,), free-cell component (N,))."""
    h, w = blocked.shape
    stride = max(1, int(round(step_m / occ.resolution_m)))
    rows, cols = np.mgrid[stride // 2 : h : stride, stride // 2 : w : stride]
    rows, cols = rows.ravel(), cols.ravel()
    keep = ~blocked[rows, cols]
    rows, cols = rows[keep], cols[keep]
    x, y = occ.grid_to_world(cols + 0.5, h - rows - 0.5)
    xy = np.column_stack([x, y])
    if polys:
        tree = shapely.STRtree(polys)
        _, dist = tree.query_nearest(shapely.points(xy), return_distance=True, all_matches=False)
    else:
        dist = np.full(len(xy), math.inf)
    # components of the free cells (4-neighbours) at the map's own resolution
    free = ~blocked
    idx = np.full(blocked.shape, -1, dtype=np.int64)
    idx[free] = np.arange(int(free.sum()))
    right = free[:, :-1] & free[:, 1:]
    down = free[:-1, :] & free[1:, :]
    edges = np.concatenate(
        [
            np.column_stack([idx[:, :-1][right], idx[:, 1:][right]]),
            np.column_stack([idx[:-1, :][down], idx[1:, :][down]]),
        ]
    )
    label = connected_components(edges, int(free.sum()))
    return xy, np.asarray(dist), label[idx[rows, cols]]


def default_start_goal(
    occ: OccupancyMap, polys, unknown: str, reach_m: float, source: str
) -> tuple[tuple[float, float, float], tuple[float, float]]:
    """The start with the most clearance and the reachable goal farthest from it (see the module's docstring)."""
    blocked = occ.occupied | (occ.unknown if unknown == "obstacle" else np.zeros_like(occ.occupied))
    xy, clear, comp = _free_component_points(occ, blocked, polys, reach_m)
    if not len(xy):
        raise MapError(source, "image", "expected free cells to place the robot in, found none")
    s = int(np.argmax(clear))
    ok = (comp == comp[s]) & (clear >= reach_m + 0.2)
    if ok.sum() < 2 or clear[s] < reach_m + 0.2:
        raise MapError(
            source,
            "--start",
            f"expected a free place with {reach_m + 0.2:.2f} m clearance for the "
            "robot; none found: give --start and --goal",
        )
    d = np.where(ok, np.hypot(*(xy - xy[s]).T), -1.0)
    g = int(np.argmax(d))
    sx, sy = xy[s]
    gx, gy = xy[g]
    return (float(sx), float(sy), math.degrees(math.atan2(gy - sy, gx - sx))), (float(gx), float(gy))


def map_scene_mapping(
    map_yaml: str | Path,
    name: str | None = None,
    height_m: float = 1.5,
    unknown: Literal["obstacle", "free"] = "obstacle",
    start: tuple[float, float, float] | None = None,
    goal: tuple[float, float] | None = None,
    robot: str = "long",
    max_time_s: float | None = None,
) -> CommentedMap:
    """The scene mapping of a ROS map (nothing written). Raises :class:`MapError` for a bad map."""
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
    obstacles = CommentedSeq()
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
    m.yaml_set_start_comment(f"Imported by `playground import-map {map_yaml.name}`: {len(polys)} polygon obstacles.")
    return m


def import_map(map_yaml: str | Path, out: str | Path, **kw: Any) -> Path:
    """Write the scene of a ROS map to ``out`` (atomically), after validating it; the path written.
    Raises :class:`MapError` (bad map or option) or :class:`SceneError` (the scene it makes is not valid: a
    start inside a wall, say); nothing is written then."""
    out = Path(out)
    mapping = map_scene_mapping(map_yaml, **kw)
    text = dump_yaml(mapping)
    try:
        loads_scene(text, str(out), base_dir=out.parent)
    except SceneError as e:
        option = {"robot.start": "--start", "robot.goal": "--goal"}.get(e.field_path, e.field_path)
        raise MapError(map_yaml, option, e.message) from None
    out.parent.mkdir(parents=True, exist_ok=True)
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
    p.set_defaults(func=cmd_import_map)


def cmd_import_map(args) -> int:
    import sys

    try:
        start = _floats(args.start, (2, 3), "--start") if args.start else None
        if start is not None and len(start) == 2:
            start = (*start, 0.0)
        goal = _floats(args.goal, (2,), "--goal") if args.goal else None
        out = import_map(
            args.map, args.out, height_m=args.height, unknown=args.unknown, start=start, goal=goal, robot=args.robot
        )
    except MapError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0
