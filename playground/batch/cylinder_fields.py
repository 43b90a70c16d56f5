"""Cylinder fields in the way of the BARN benchmark (Perille et al. 2020, "Benchmarking Metric Ground
Navigation"): cellular-automaton clutter on a grid, one thin cylinder per occupied cell, a guaranteed passage of
a chosen width, start and goal on opposite sides, all scaled to the robot; and the clearance map that checks
that every world has a passage the robot fits through.

The recipe (:func:`cylinder_field_mapping`, seeded numpy Generator, so the same arguments give the same mapping):

1. **Grid.** ``rows`` × ``cols`` cells of ``cell_m`` (default: half the model's widest left–right extent, 0.60 m
   for the long baggage, so that one free cell between two cylinders is narrower than the robot and two are
   wider), between a start apron and a goal apron of free floor; walls (0.1 m boxes, 1.5 m tall) round it all.
2. **Cellular automaton** (BARN's ``gen_world_ca.py``): every cell is occupied with probability ``fill``; then
   ``smooth_iters`` times, all cells at once, a cell with at least ``birth`` (5) of its 8 neighbours occupied
   becomes occupied and one with fewer than ``death`` (2) becomes free; beyond the side walls counts as
   occupied, beyond the aprons as free.
3. **Passage.** A polyline from the start to the goal through one waypoint every ~2.5 m, each at a random y
   (slope at most 0.7, kept ``passage_m``/2 from the side walls); every cylinder whose surface comes within
   ``passage_m``/2 of it is removed, so a strip ``passage_m`` wide is free all along it.
4. **Cylinders** at the centres of the occupied cells, radius drawn from ``radius_m`` (0.05–0.15 m), ``height_m``
   tall (1.0 m: both LRFs see them).
5. **Check** (:func:`check_passage`): the world is built from the mapping as the simulator builds it, and the
   start must reach the goal through points of clearance ≥ ``r_needed``; if not (only when a caller asks for a
   passage narrower than the rule allows), the next sub-seed is drawn, up to ``max_tries``.

**The clearance map** (:func:`clearance_map`): points on a grid of ``step_m`` (0.05 m) over the field, each with its
distance to the nearest obstacle footprint that the robot's z-range meets (``World.slab(0, robot top)``: the
cylinders, as the circumscribed polygons the simulator uses, and the walls), from one vectorised
``STRtree.query_nearest(points, return_distance=True, all_matches=False)`` (or, for the yes/no check, which needs
distances only up to the threshold, the same distances from the ``dwithin`` pairs: faster); points inside an
obstacle have 0.

**The rule for r_needed** (:func:`needed_clearance`): half the model's *narrowest width* plus ``d_s``. The narrowest
width is the smallest width of the multi-circle model (every circle, every height: the cylinders reach all of
them) over all orientations, w(θ) = max(p·n + r) − min(p·n − r) with n = (cos θ, sin θ), on a 0.25° grid.
For the long baggage it is its depth, 0.845 m, turned sideways (max(x + r) = 0.545 m in front of the centre,
0.30 m behind); for the short baggage 0.787 m, turned 75° (0.80 m facing forward, 0.86 m deep); for the body
0.60 m. So r_needed = 0.623 m (long), 0.593 m (short), 0.500 m (body) with d_s = 0.2 m: the passage must be at
least w_min + 2 d_s wide, the threshold the scenario suite uses for "fits turned sideways"
(``families.FITS_TURNED``, 0.85 + 2 d_s). Why not max(|x| + r) + d_s (0.745 m: the radius about the robot's
centre)? The robot is omnidirectional: turned sideways in a gap it can sit off-centre by (0.545 − 0.30)/2, so
what a gap must hold is its width, not twice its largest half. Why not the enclosing circle (0.59 m + d_s)?
That would let the robot turn anywhere on the way; the method only needs to turn where it is narrow. The rule
is a necessary condition, not a sufficient one: at a sharp bend a robot turned sideways sweeps more than its
width (the carved passages are never narrower than 1.4 × 1.20 m, so their bends have room).

**Connectivity**: the points whose clearance is at least r_needed + ``step_m``/2 are joined to their 4
neighbours and labelled with :func:`playground.world.grid_components`; start and goal pass when their
nearest points share a label (and their own clearance is ≥ r_needed). The half step makes the grid sound:
clearance changes by at most the distance moved, so on the segment between two such points it never drops
below r_needed. Each world's description also gives the widest route across the field: the largest r for which
the points of clearance ≥ r still join the start apron to the goal apron (bisection, 5 mm), as a width 2 r.

:func:`cylinder_suite` / :func:`write_cylinder_suite` make the suite in ``playground/scenes/cylinder_fields/``
(``python -m playground.batch.cylinder_fields [OUT_DIR]``); ``benchmarks/cylinder_fields_report.py`` runs it.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from ..fileio import atomic_write
from ..resources import bundled_scenes_dir
from ..robot import Circles, RobotModel
from ..robots import ROBOT_TEXT, ROBOTS
from ..scene import load_scene, loads_scene, scene_from_mapping
from ..specs import ControllerParams, Scene
from ..world import World, grid_components
from .blocks import SENSORS, WALL_H, WALL_T, rounded, scene_yaml

D_S = ControllerParams.d_s  # the controller's default safety distance (m)
V_REF = 0.5  # m/s: the speed max_time is sized by
MEASURE_CAP_M = 2.0  # clearances are measured up to this (a wider passage is written as 4.00 m)
SUITE_DIR = bundled_scenes_dir() / "cylinder_fields"
_r = rounded


# ----------------------------------------------------------------------------------------------
# The robot's size, from its multi-circle model


def robot_model(robot: str | Mapping[str, Any]) -> RobotModel:
    """The multi-circle model of a preset (``"long"``, ``"short"``, ``"low"``, ``"body"``) or of a ``robot:`` mapping
    (start and goal may be missing)."""
    parts = dict(ROBOTS[robot] if isinstance(robot, str) else robot)
    parts.setdefault("start", {"x": 0.0, "y": 0.0})
    parts.setdefault("goal", {"x": 1.0, "y": 0.0})
    scene = scene_from_mapping({"name": "robot", "robot": parts, "obstacles": []}, "<robot>")
    return RobotModel.from_spec(scene.robot)


def narrowest_width(circles: Circles, step_deg: float = 0.25) -> tuple[float, float]:
    """The smallest width of a multi-circle model over all orientations, and the direction (rad, robot frame)
    across which it is measured: w(θ) = max(p·n + r) − min(p·n − r), n = (cos θ, sin θ), θ on a grid in [0, π)."""
    th = np.arange(0.0, 180.0, step_deg) * (math.pi / 180.0)
    proj = circles.xy @ np.vstack([np.cos(th), np.sin(th)])  # (C, K)
    w = (proj + circles.r[:, None]).max(axis=0) - (proj - circles.r[:, None]).min(axis=0)
    k = int(np.argmin(w))
    return float(w[k]), float(th[k])


def widest_width(model: RobotModel) -> float:
    """The model's largest left–right extent facing forward, over the heights of its circles (1.20 m for the long
    baggage): what the cells and the passages are scaled by."""
    c = model.circles
    heights = np.unique(np.concatenate([c.z_min, c.z_max, 0.5 * (c.z_min + c.z_max)]))
    return max(model.width_m(float(h)) for h in heights)


def needed_clearance(robot: str | Mapping[str, Any] | RobotModel, d_s: float = D_S) -> float:
    """The clearance a passage must give the robot's path (the module docstring's rule): half the model's
    narrowest width over all orientations, plus ``d_s``."""
    model = robot if isinstance(robot, RobotModel) else robot_model(robot)
    return 0.5 * narrowest_width(model.circles)[0] + d_s


# ----------------------------------------------------------------------------------------------
# The clearance map and the passage check


@dataclass(frozen=True)
class ClearanceMap:
    """Distance to the nearest obstacle footprint on a grid: ``clearance[i, j]`` at (``xs[j]``, ``ys[i]``)."""

    xs: np.ndarray  # (nx,)
    ys: np.ndarray  # (ny,)
    clearance: np.ndarray  # (ny, nx), m; capped at cap_m
    step_m: float
    cap_m: float

    def node(self, x: float, y: float) -> tuple[int, int]:
        """The grid point nearest (x, y)."""
        j = int(np.clip(round((x - self.xs[0]) / self.step_m), 0, len(self.xs) - 1))
        i = int(np.clip(round((y - self.ys[0]) / self.step_m), 0, len(self.ys) - 1))
        return i, j

    def labels(self, threshold_m: float) -> np.ndarray:
        """(ny, nx) component labels of the points with clearance ≥ ``threshold_m`` (4-neighbour), -1 elsewhere."""
        return grid_components(self.clearance >= threshold_m)

    def connects(self, a: tuple[float, float], b: tuple[float, float], threshold_m: float) -> bool:
        """Whether the grid points nearest ``a`` and ``b`` are joined through points of clearance ≥ ``threshold_m``."""
        (ia, ja), (ib, jb) = self.node(*a), self.node(*b)
        if min(self.clearance[ia, ja], self.clearance[ib, jb]) < threshold_m:
            return False
        lab = self.labels(threshold_m)
        return bool(lab[ia, ja] == lab[ib, jb])

    def crosses(self, x_from: float, x_to: float, threshold_m: float) -> bool:
        """Whether some point at x ≤ ``x_from`` is joined to some point at x ≥ ``x_to`` through points of clearance
        ≥ ``threshold_m``: a route across the band between them."""
        lab = self.labels(threshold_m)
        left, right = lab[:, self.xs <= x_from], lab[:, self.xs >= x_to]
        return bool(np.intersect1d(left[left >= 0], right[right >= 0]).size)

    def widest_across(self, x_from: float, x_to: float, tol_m: float = 0.005) -> float:
        """The largest threshold for which a route crosses from x ≤ ``x_from`` to x ≥ ``x_to`` (bisection to
        ``tol_m``; 0 if none): half the width of the narrowest place on the widest route across the band."""
        lo, hi = 0.0, float(self.clearance.max())
        if not self.crosses(x_from, x_to, 1e-9):
            return 0.0
        while hi - lo > tol_m:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.crosses(x_from, x_to, mid) else (lo, mid)
        return lo


def _scene(scene: Scene | Mapping[str, Any]) -> Scene:
    return scene if isinstance(scene, Scene) else scene_from_mapping(scene, "<cylinder field>")


def obstacle_footprints(scene: Scene | Mapping[str, Any], world: World | None = None) -> np.ndarray:
    """Every obstacle footprint that the robot's z-range (floor to its top) meets, as the ground truth has them."""
    scene = _scene(scene)
    world = world or World.from_scene(scene)
    return world.slab(0.0, RobotModel.from_spec(scene.robot).top_m).geoms


def clearance_map(
    scene: Scene | Mapping[str, Any],
    step_m: float = 0.05,
    bounds: tuple[float, float, float, float] | None = None,
    cap_m: float = 2.0,
    world: World | None = None,
    method: str = "auto",
) -> ClearanceMap:
    """The clearance map of a scene over ``bounds`` (xmin, ymin, xmax, ymax; default: the obstacles' bounds).

    ``method`` ``"nearest"``: one vectorised ``STRtree.query_nearest(points, max_distance=cap_m,
    return_distance=True, all_matches=False)`` for all points (farther points get ``cap_m``). ``"pairs"``: the
    same distances from every (point, footprint) pair within ``cap_m`` (``STRtree.query(points, "dwithin")``, then
    ``shapely.distance`` and a minimum per point): 3-4x faster while ``cap_m`` is below about 1 m, slower above.
    ``"auto"``: pairs below 1 m, nearest above. Both are exact and give the same map (the tests compare them)."""
    if method == "auto":
        method = "pairs" if cap_m <= 1.0 else "nearest"
    scene = _scene(scene)
    world = world or World.from_scene(scene)
    geoms = obstacle_footprints(scene, world)
    x0, y0, x1, y1 = bounds if bounds is not None else world.bounds
    xs = x0 + step_m * np.arange(int(math.floor((x1 - x0) / step_m + 1e-9)) + 1)
    ys = y0 + step_m * np.arange(int(math.floor((y1 - y0) / step_m + 1e-9)) + 1)
    gx, gy = np.meshgrid(xs, ys)
    clear = np.full(gx.size, cap_m)
    if len(geoms):
        tree = shapely.STRtree(geoms)
        points = shapely.points(gx.ravel(), gy.ravel())
        if method == "nearest":
            (which, _), dist = tree.query_nearest(points, max_distance=cap_m, return_distance=True, all_matches=False)
            clear[which] = np.minimum(dist, cap_m)
        elif method == "pairs":
            which, near = tree.query(points, predicate="dwithin", distance=cap_m)
            np.minimum.at(clear, which, shapely.distance(points[which], geoms[near]))
        else:
            raise ValueError(f"method: expected auto, nearest or pairs, got {method!r}")
    return ClearanceMap(xs, ys, clear.reshape(gx.shape), step_m, cap_m)


@dataclass(frozen=True)
class PassageCheck:
    ok: bool
    r_needed_m: float  # the rule's clearance
    threshold_m: float  # what the grid points must have: r_needed + step/2
    start_clearance_m: float  # exact, at the start and goal points
    goal_clearance_m: float
    widest_m: float | None  # largest r of a route across the measured band (None: not measured)
    reason: str

    @property
    def passage_m(self) -> float | None:
        """Width of the narrowest place on the widest route across the band: twice the widest clearance."""
        return None if self.widest_m is None else 2.0 * self.widest_m


def check_passage(
    scene: Scene | Mapping[str, Any],
    r_needed: float | None = None,
    step_m: float = 0.05,
    bounds: tuple[float, float, float, float] | None = None,
    measure: tuple[float, float] | None = None,
    cmap: ClearanceMap | None = None,
) -> PassageCheck:
    """Whether the scene's start reaches its goal through free space where the robot's path keeps at least
    ``r_needed`` (default: :func:`needed_clearance` of the scene's robot with the scene's d_s) from every obstacle.
    ``measure`` = (x_from, x_to): also find the widest route across that band (:meth:`ClearanceMap.widest_across`,
    a few connectivity runs more, on a map measured up to MEASURE_CAP_M; only when the check passes)."""
    scene = _scene(scene)
    if r_needed is None:
        r_needed = needed_clearance(RobotModel.from_spec(scene.robot), scene.controller.d_s)
    world = World.from_scene(scene)
    if cmap is None:  # the decision only needs to know which points reach the threshold: no farther search
        cap = MEASURE_CAP_M if measure is not None else r_needed + 1.5 * step_m
        cmap = clearance_map(scene, step_m, bounds, cap_m=cap, world=world)
    threshold = r_needed + 0.5 * cmap.step_m
    geoms = obstacle_footprints(scene, world)
    start = (scene.robot.start.x_m, scene.robot.start.y_m)
    goal = scene.robot.goal
    if len(geoms):
        tree = shapely.STRtree(geoms)
        _, d = tree.query_nearest(shapely.points([start, goal]), return_distance=True, all_matches=False)
        c_start, c_goal = float(d[0]), float(d[1])
    else:
        c_start = c_goal = math.inf
    if c_start < r_needed:
        ok, reason = False, f"the start has clearance {c_start:.3f} m < {r_needed:.3f} m"
    elif c_goal < r_needed:
        ok, reason = False, f"the goal has clearance {c_goal:.3f} m < {r_needed:.3f} m"
    elif not cmap.connects(start, goal, threshold):
        ok, reason = False, f"no path from start to goal keeps clearance {threshold:.3f} m"
    else:
        ok, reason = True, f"start and goal connected through clearance >= {threshold:.3f} m"
    widest = cmap.widest_across(*measure) if measure is not None and ok else None
    return PassageCheck(ok, r_needed, threshold, c_start, c_goal, widest, reason)


# ----------------------------------------------------------------------------------------------
# The generator


def cellular_automaton(
    rng: np.random.Generator, rows: int, cols: int, fill: float, smooth_iters: int, birth: int = 5, death: int = 2
) -> np.ndarray:
    """BARN's clutter: (rows, cols) booleans, ``True`` = occupied. Random fill, then ``smooth_iters`` synchronous
    steps: ≥ ``birth`` of the 8 neighbours occupied → occupied, < ``death`` → free, else unchanged. Outside the
    first and last row (the side walls) counts as occupied, outside the first and last column as free."""
    grid = rng.random((rows, cols)) < fill
    for _ in range(smooth_iters):
        g = np.pad(grid, ((1, 1), (0, 0)), constant_values=True)
        g = np.pad(g, ((0, 0), (1, 1)), constant_values=False).astype(np.int8)
        n = sum(g[1 + di : 1 + di + rows, 1 + dj : 1 + dj + cols] for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj)
        grid = np.where(n >= birth, True, np.where(n < death, False, grid))
    return grid


def _passage_line(
    rng: np.random.Generator, start: tuple[float, float], goal: tuple[float, float], x0: float, x1: float, y_max: float
) -> np.ndarray:
    """The passage's centreline: start, a waypoint every ~2.5 m over the field at random y (|slope| ≤ 0.7,
    |y| ≤ y_max), goal."""
    n = max(1, round((x1 - x0) / 2.5))
    xs = np.linspace(x0, x1, n + 1)
    pts = [start, (x0, start[1])]
    y = start[1]
    for a, b in zip(xs[:-1], xs[1:]):
        y = float(np.clip(y + rng.uniform(-0.7, 0.7) * (b - a), -y_max, y_max))
        pts.append((float(b), y))
    pts[-1] = (x1, float(np.clip(0.5 * (pts[-1][1] + goal[1]), -y_max, y_max)))
    pts.append(goal)
    return np.array(pts)


def cylinder_field_mapping(
    seed: int,
    robot: str = "long",
    rows: int | None = None,
    cols: int | None = None,
    cell_m: float | None = None,
    fill: float = 0.25,
    smooth_iters: int = 2,
    passage_m: float | None = None,
    radius_m: float | tuple[float, float] = (0.05, 0.15),
    height_m: float = 1.0,
    model: str = "by_height",
    length_m: float = 10.0,
    width_m: float | None = None,
    d_s: float = D_S,
    r_needed: float | None = None,
    step_m: float = 0.05,
    max_tries: int = 20,
    name: str | None = None,
) -> dict[str, Any]:
    """A BARN-style cylinder field as a scene mapping (docs/scene-format.md), checked by :func:`check_passage`.

    Start at (0, y_s) facing +x, goal at (L, y_g) (both y random, within the passage band); the field of
    ``rows`` (across) × ``cols`` (along) cells of ``cell_m`` lies between them, leaving an apron of max(1 m, robot
    width) at each end, so L is ``length_m`` rounded up to whole cells; walls round it all. Defaults scale to the
    robot (its widest extent W, :func:`widest_width`): ``cell_m`` = W/2, ``width_m`` = max(3 m, 5 W),
    ``passage_m`` = 1.5 W; ``rows`` and ``cols`` given override ``width_m`` and ``length_m``. ``max_time`` is
    2.5× the straight-line time at 0.5 m/s, at least 40 s. A failed check draws sub-seed (seed, 1), (seed, 2),
    … up to ``max_tries``; :class:`ValueError` after that."""
    model_ = robot_model(robot)
    w_robot = round(widest_width(model_), 2)  # to the cm, so the layout has round numbers
    cell = float(cell_m if cell_m is not None else round(w_robot / 2, 3))
    apron = max(1.0, w_robot)
    if cols is None:
        cols = max(1, math.ceil((length_m - 2 * apron) / cell - 1e-6))  # at least length_m start to goal
    length = cols * cell + 2 * apron
    if rows is None:
        rows = max(1, round((width_m if width_m is not None else max(3.0, 5 * w_robot)) / cell))
    width = rows * cell
    passage = float(passage_m if passage_m is not None else 1.5 * w_robot)
    r_lo, r_hi = (radius_m, radius_m) if np.isscalar(radius_m) else radius_m  # type: ignore[misc]
    r_hi = min(float(r_hi), 0.45 * cell)
    r_lo = min(float(r_lo), r_hi)
    need = r_needed if r_needed is not None else needed_clearance(model_, d_s)
    y_band = width / 2 - max(passage / 2, need) - 0.05
    if y_band < 0:
        raise ValueError(f"a {passage:.2f} m passage does not fit a {width:.2f} m wide field")
    end = max(1.0, w_robot)  # start/goal to the end walls' inner faces
    fx0 = apron  # the field of cells: x in [fx0, fx0 + cols*cell], y in [-width/2, width/2]
    for attempt in range(max_tries):
        rng = np.random.default_rng([seed, attempt] if attempt else seed)
        occupied = cellular_automaton(rng, rows, cols, fill, smooth_iters)
        n_ca = int(occupied.sum())
        ys_, yg_ = rng.uniform(-0.5, 0.5, 2) * y_band
        start, goal = (0.0, _r(ys_)), (_r(length), _r(yg_))
        line = shapely.LineString(_passage_line(rng, start, goal, fx0, fx0 + cols * cell, y_band))
        ii, jj = np.nonzero(np.ones((rows, cols), bool))
        cx = fx0 + (jj + 0.5) * cell
        cy = -width / 2 + (ii + 0.5) * cell
        radii = np.round(rng.uniform(r_lo, r_hi, rows * cols), 3)
        keep = occupied.ravel() & (shapely.distance(shapely.points(cx, cy), line) >= passage / 2 + radii + 1e-3)
        cylinders = [
            {"name": f"cyl_{i:02d}_{j:02d}", "cylinder": [float(r), _r(height_m)], "x": _r(x), "y": _r(y)}
            for i, j, x, y, r in zip(ii[keep], jj[keep], cx[keep], cy[keep], radii[keep])
        ]
        walls = [
            {
                "name": "wall_left",
                "box": [_r(length + 2 * end + 2 * WALL_T), WALL_T, WALL_H],
                "x": _r(length / 2),
                "y": _r(width / 2 + WALL_T / 2),
            },
            {
                "name": "wall_right",
                "box": [_r(length + 2 * end + 2 * WALL_T), WALL_T, WALL_H],
                "x": _r(length / 2),
                "y": _r(-width / 2 - WALL_T / 2),
            },
            {"name": "wall_back", "box": [WALL_T, _r(width), WALL_H], "x": _r(-end - WALL_T / 2), "y": 0.0},
            {"name": "wall_front", "box": [WALL_T, _r(width), WALL_H], "x": _r(length + end + WALL_T / 2), "y": 0.0},
        ]
        dist = math.hypot(goal[0] - start[0], goal[1] - start[1])
        mapping: dict[str, Any] = {
            "expect": "reached",
            "name": name or f"cylinder field seed {seed}",
            "description": "",
            "robot": {
                "start": {"x": start[0], "y": start[1], "yaw_deg": 0.0},
                "goal": {"x": goal[0], "y": goal[1]},
                **{k: dict(v) for k, v in (ROBOTS[robot] if isinstance(robot, str) else robot).items()},
                "limits": {"v_max": 0.5, "v_min": 0.0, "omega_max": 1.0, "omega_min": 0.0},
            },
            "sensors": [dict(s) for s in SENSORS],
            "controller": {"model": model, "d_s": _r(d_s), "d_r": 0.2},
            "sim": {
                "dt": 0.05,
                "max_time": _r(max(40.0, math.ceil(2.5 * dist / V_REF)), 1),
                "goal_tolerance": 0.1,
                "seed": 0,
            },
            "obstacles": walls + cylinders,
        }
        bounds = (-end, -width / 2, length + end, width / 2)
        check = check_passage(mapping, need, step_m, bounds)  # the yes/no check is cheap: measure only a pass
        if not check.ok:
            continue
        check = check_passage(mapping, need, step_m, bounds, measure=(fx0, fx0 + cols * cell))
        rule = "" if r_needed is not None else f" = half its narrowest width {2 * (need - d_s):.3f} m + d_s {d_s:.2f} m"
        robot_text = ROBOT_TEXT.get(robot, "the given robot") if isinstance(robot, str) else "the given robot"
        mapping["description"] = (
            f"BARN-style cylinder field, seed {seed}{f' (sub-seed {attempt})' if attempt else ''}: {rows} x {cols} "
            f"cells of {cell:.2f} m, fill {fill:.2f}, {smooth_iters} smoothing iterations -> {n_ca} occupied, "
            f"{len(cylinders)} cylinders (r {r_lo:.2f}-{r_hi:.2f} m, {height_m:.2f} m tall) after carving a "
            f"{passage:.2f} m passage ({passage / w_robot:.2f} x the robot's {w_robot:.2f} m); the widest route across "
            f"the field is {check.passage_m:.2f} m wide at its narrowest, the robot needs {2 * need:.2f} m "
            f"(r_needed {need:.3f} m{rule}); robot: {robot_text}"
        )
        return mapping
    raise ValueError(
        f"seed {seed}: no world with a passage for r_needed {need:.3f} m in {max_tries} tries (last: {check.reason})"
    )


# ----------------------------------------------------------------------------------------------
# The suite

# initial fill: BARN's levels are 0.15-0.30 (on cells a third of its robot); after smoothing, with the side walls
# counting as occupied, these leave about 9 %, 24 %, 45 % and 66 % of the cells occupied (before carving)
FILLS = (0.15, 0.25, 0.35, 0.45)
PASSAGES = (1.4, 1.55, 1.7, 1.85, 2.0)  # passage width / the robot's widest extent
SMOOTHS = (1, 2, 3)


def suite_params(index: int, seed: int) -> dict[str, Any]:
    """The parameters of the suite's world ``index``: fill and passage factor cycle over every combination
    (4 × 5 = 20), smoothing iterations over 1-3, length 8-12 m from the seed."""
    return {
        "fill": FILLS[index % 4],
        "passage_factor": PASSAGES[(index // 4) % 5],
        "smooth_iters": SMOOTHS[index % 3],
        "length_m": round(float(np.random.default_rng([seed, 7919]).uniform(8.0, 12.0)), 1),
    }


def cylinder_suite(
    count: int = 100, first_seed: int = 0, robot: str = "long", model: str = "by_height"
) -> list[tuple[str, dict[str, Any]]]:
    """``count`` worlds (seeds ``first_seed`` …) as (file name, mapping): ``field_000.yaml`` …, every one
    ``expect: reached``, density and passage width varied over :data:`FILLS` × :data:`PASSAGES`."""
    return [suite_world(k, first_seed + k, robot, model) for k in range(count)]


def suite_world(index: int, seed: int, robot: str = "long", model: str = "by_height") -> tuple[str, dict[str, Any]]:
    """The suite's world ``index`` drawn with ``seed``: (file name, mapping)."""
    p = suite_params(index, seed)
    w_robot = round(widest_width(robot_model(robot)), 2)
    mapping = cylinder_field_mapping(
        seed,
        robot,
        fill=p["fill"],
        smooth_iters=p["smooth_iters"],
        passage_m=round(p["passage_factor"] * w_robot, 3),
        length_m=p["length_m"],
        model=model,
        name=f"cylinder field {seed:03d}",
    )
    return f"field_{seed:03d}.yaml", mapping


def suite_file_text(index: int, seed: int, robot: str = "long") -> tuple[str, str]:
    """(file name, YAML text with its leading comment) of the suite's world ``index``."""
    file_name, mapping = suite_world(index, seed, robot)
    return file_name, scene_yaml(mapping, suite_comment(file_name, seed, index, robot))


def suite_comment(file_name: str, seed: int, index: int, robot: str) -> str:
    p = suite_params(index, seed)
    return (
        f"{file_name}: made by playground.batch.cylinder_fields.cylinder_suite (world {index}, seed {seed}, "
        f"robot {robot!r}: fill {p['fill']:.2f}, {p['smooth_iters']} smoothing iterations, passage "
        f"{p['passage_factor']:.2f} x the robot's width, length_m {p['length_m']:.1f}), a BARN-style "
        f"cellular-automaton field with a carved passage, checked by the clearance map.\n"
        f"Do not edit: regenerate with  python -m playground.batch.cylinder_fields"
    )


def write_cylinder_suite(
    out_dir: str | Path = SUITE_DIR, count: int = 100, first_seed: int = 0, robot: str = "long"
) -> list[Path]:
    """Write :func:`cylinder_suite` into ``out_dir`` (atomically, each file validated first)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for k in range(count):
        file_name, text = suite_file_text(k, first_seed + k, robot)
        loads_scene(text, file_name, base_dir=out_dir)  # never write a scene that does not validate
        atomic_write(out_dir / file_name, text)
        paths.append(out_dir / file_name)
    return paths


def load_suite(folder: str | Path = SUITE_DIR) -> list[Scene]:
    return [load_scene(p) for p in sorted(Path(folder).glob("field_*.yaml"))]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m playground.batch.cylinder_fields", description=__doc__.split("\n")[0])
    ap.add_argument("out_dir", nargs="?", default=str(SUITE_DIR))
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--robot", default="long", choices=sorted(ROBOTS))
    a = ap.parse_args(argv)
    paths = write_cylinder_suite(a.out_dir, a.count, a.first_seed, a.robot)
    print(f"wrote {len(paths)} worlds into {a.out_dir}")


if __name__ == "__main__":
    main()
