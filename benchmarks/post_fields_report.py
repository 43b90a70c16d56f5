"""Reproduce the period-2 chatter of φ_out in fields of thin posts (BARN-like cellular-automaton clutter).

Thin cylinders are approximated by small square boxes (0.2–0.3 m; 70 % 1.0 m tall, 30 % 0.4 m, below the
arms) on the occupied cells of a
seeded cellular automaton inside a walled 10 × 8 m field. Every world keeps a passage wider than the robot
model + 2·d_s from start to goal (checked on a 5 cm grid; worlds without one are regenerated), start and goal
on opposite sides. The robot is the paper's long-baggage robot with the paper's two LRFs.

    python3 benchmarks/post_fields_report.py --seeds 0-59 [--modes circle,footprint,by_height]
        [--set key=value ...] [--workers 2] [--json out.json] [--show SEED]

Chatter metric: the longest run, in seconds, of consecutive steps at which φ_out reverses, i.e.
|wrap(φ_out[k] − φ_out[k−1])| > 90° (the difference wrapped to (−π, π]).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from playground.clutter import PAPER_ROBOT
from playground.scene import scene_from_mapping
from playground.sim import Simulator
from playground.world import grid_components

FIELD_X = (0.0, 10.0)
FIELD_Y = (-4.0, 4.0)
CELL_M = 0.5
SENSORS = [
    {"name": "base", "height": 0.23, "range": 4.0, "fov_deg": 240, "resolution_deg": 0.5, "noise_std": 0.0},
    {"name": "arms", "height": 0.60, "range": 4.0, "fov_deg": 240, "resolution_deg": 0.5, "noise_std": 0.0},
]
FILL = 0.15
PASSAGE_HALF_M = 0.6 + 0.2  # half the widest model (1.2 m at the arms, 1.18 m enclosing circle) + d_s


def _ca_grid(rng: np.random.Generator, nx: int, ny: int, fill: float, steps: int) -> np.ndarray:
    """A cellular automaton (BARN's recipe): random fill, then ``steps`` rounds of 'a cell is occupied iff at
    least 5 of its 3×3 neighbourhood (itself included) are'."""
    g = rng.random((nx, ny)) < fill
    for _ in range(steps):
        p = np.pad(g.astype(int), 1)
        n = sum(p[1 + dx : 1 + dx + nx, 1 + dy : 1 + dy + ny] for dx in (-1, 0, 1) for dy in (-1, 0, 1))
        g = n >= 5
        g |= rng.random((nx, ny)) < fill * 0.5  # keep it a clutter, not a few blobs
    return g


def _has_passage(
    posts: list[tuple[float, float, float]],
    start: tuple[float, float],
    goal: tuple[float, float],
    half_m: float,
    res: float = 0.05,
) -> bool:
    """A disk of radius ``half_m`` can slide from start to goal between posts (squares, side 2·h) and walls."""
    xs = np.arange(FIELD_X[0] + res / 2, FIELD_X[1], res)
    ys = np.arange(FIELD_Y[0] + res / 2, FIELD_Y[1], res)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    free = (
        (X - FIELD_X[0] >= half_m)
        & (FIELD_X[1] - X >= half_m)
        & (Y - FIELD_Y[0] >= half_m)
        & (FIELD_Y[1] - Y >= half_m)
    )
    for px, py, h, _ in posts:  # distance from a point to an axis-aligned square
        dx = np.maximum(np.abs(X - px) - h, 0.0)
        dy = np.maximum(np.abs(Y - py) - h, 0.0)
        free &= dx * dx + dy * dy >= half_m * half_m
    lab = grid_components(free) + 1  # 0: blocked
    i0 = (int((start[0] - FIELD_X[0]) / res), int((start[1] - FIELD_Y[0]) / res))
    i1 = (int((goal[0] - FIELD_X[0]) / res), int((goal[1] - FIELD_Y[0]) / res))
    return lab[i0] != 0 and lab[i0] == lab[i1]


def posts_mapping(
    seed: int, model: str = "by_height", max_time_s: float = 60.0, fill: float = FILL, controller: dict | None = None
) -> dict:
    """The scene mapping of one seeded world (regenerated with the same rng until it has a passage)."""
    rng = np.random.default_rng(seed)
    nx = int(round(6.0 / CELL_M))  # posts for x in [2.0, 8.0]
    ny = int(round((FIELD_Y[1] - FIELD_Y[0] - 0.4) / CELL_M))
    for _attempt in range(200):
        ys, yg = rng.uniform(-2.5, 2.5, 2)
        start, goal = (1.0, float(ys)), (9.0, float(yg))
        g = _ca_grid(rng, nx, ny, fill, 1)
        posts = []
        for i, j in zip(*np.nonzero(g)):
            side = float(rng.uniform(0.2, 0.3))
            x = 2.0 + (i + 0.5) * CELL_M + float(rng.uniform(-0.1, 0.1))
            y = FIELD_Y[0] + 0.2 + (j + 0.5) * CELL_M + float(rng.uniform(-0.1, 0.1))
            tall = 1.0 if rng.random() < 0.7 else 0.4  # most reach both LRFs, some only the base one
            posts.append((round(x, 3), round(y, 3), round(side / 2, 3), tall))
        if _has_passage(posts, start, goal, PASSAGE_HALF_M):
            break
    else:  # pragma: no cover
        raise RuntimeError(f"seed {seed}: no world with a passage")
    wall = 0.1
    lx = FIELD_X[1] - FIELD_X[0]
    cx = (FIELD_X[0] + FIELD_X[1]) / 2
    obstacles = [
        {"name": "wall_left", "box": [lx + 0.2, wall, 1.5], "x": cx, "y": FIELD_Y[1] + wall / 2},
        {"name": "wall_right", "box": [lx + 0.2, wall, 1.5], "x": cx, "y": FIELD_Y[0] - wall / 2},
        {"name": "wall_back", "box": [wall, FIELD_Y[1] - FIELD_Y[0], 1.5], "x": FIELD_X[0] - wall / 2, "y": 0.0},
        {"name": "wall_front", "box": [wall, FIELD_Y[1] - FIELD_Y[0], 1.5], "x": FIELD_X[1] + wall / 2, "y": 0.0},
    ]
    for k, (x, y, h, tall) in enumerate(posts):
        obstacles.append({"name": f"post_{k}", "box": [2 * h, 2 * h, tall], "x": x, "y": y})
    yaw = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    ctrl = {
        "model": model,
        "d_s": 0.2,
        "d_r": 0.2,
        "eta": 0.3,
        "epsilon": 0.5,
        "zeta_deg": 10,
        "influence": 2.0,
        "lookahead": 2.0,
        "grid_deg": 1.0,
    }
    ctrl.update(controller or {})
    robot = {
        "start": {"x": start[0], "y": start[1], "yaw_deg": round(yaw, 2)},
        "goal": {"x": goal[0], "y": goal[1]},
        **PAPER_ROBOT,
        "limits": {"v_max": 0.5, "v_min": 0.0, "omega_max": 1.0, "omega_min": 0.0},
    }
    return {
        "name": f"posts seed {seed}",
        "description": "cellular-automaton clutter of thin posts",
        "robot": robot,
        "sensors": SENSORS,
        "controller": ctrl,
        "sim": {"dt": 0.05, "max_time": max_time_s, "goal_tolerance": 0.1, "seed": seed},
        "obstacles": obstacles,
    }


def chatter_stats(phi_out: np.ndarray, dt: float) -> tuple[float, int]:
    """(longest run of consecutive reversals in s, number of reversals): a reversal is a step where φ_out
    changes by more than 90° (difference wrapped to (−π, π])."""
    if len(phi_out) < 2:
        return 0.0, 0
    d = np.diff(phi_out)
    d = -((-d + math.pi) % (2 * math.pi) - math.pi)  # wrap to (−π, π]
    rev = np.abs(d) > math.pi / 2
    best = run = 0
    for r in rev:  # offline metric, not the hot path
        run = run + 1 if r else 0
        best = max(best, run)
    return best * dt, int(rev.sum())


def run_one(args: tuple) -> dict:
    seed, model, overrides, max_time = args
    mp = posts_mapping(seed, model, max_time, controller=overrides)
    scene = scene_from_mapping(mp, f"<posts {seed}>")
    ep = Simulator(scene).run(keep_records=False)
    m = ep.metrics()
    rows = np.array(ep.rows)
    phi = rows[:, 5] if len(rows) else np.zeros(0)
    run_s, n_rev = chatter_stats(phi, scene.sim.dt)
    traj = ep.trajectory
    return {
        "seed": seed,
        "model": model,
        "status": m["status"],
        "collided_with": m["collided_with"],
        "time_s": m["time_s"],
        "chatter_s": run_s,
        "reversals": n_rev,
        "final_goal_m": float(math.hypot(traj[-1, 1] - scene.robot.goal[0], traj[-1, 2] - scene.robot.goal[1])),
        "min_clearance_m": m["min_clearance_m"],
        "stuck_s": m.get("stuck_s"),
        "recoveries": m.get("recoveries"),
    }


def parse_seeds(s: str) -> list[int]:
    out = []
    for part in s.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def parse_value(v: str):
    try:
        return json.loads(v)
    except json.JSONDecodeError:
        return v


def summarise(results: list[dict], modes: list[str]) -> str:
    lines = [
        f"{'mode':10s} {'n':>4s} {'reached':>8s} {'timeout':>8s} {'collided':>8s} {'max chatter s':>14s}"
        f" {'runs>2s':>8s} {'mean rev':>9s}"
    ]
    for mode in modes:
        rs = [r for r in results if r["model"] == mode]
        c = Counter(r["status"] for r in rs)
        lines.append(
            f"{mode:10s} {len(rs):4d} {c['reached']:8d} {c['timeout']:8d} {c['collided']:8d} "
            f"{max(r['chatter_s'] for r in rs):14.2f} {sum(r['chatter_s'] > 2 for r in rs):8d} "
            f"{np.mean([r['reversals'] for r in rs]):9.1f}"
        )
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="0-59")
    ap.add_argument("--modes", default="circle,footprint,by_height")
    ap.add_argument("--set", action="append", default=[], help="controller key=value (scene-file names)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-time", type=float, default=60.0)
    ap.add_argument("--json", default=None)
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args(argv)
    seeds, modes = parse_seeds(a.seeds), a.modes.split(",")
    overrides = dict(kv.split("=", 1) for kv in a.set)
    overrides = {k: parse_value(v) for k, v in overrides.items()}
    jobs = [(s, m, overrides, a.max_time) for m in modes for s in seeds]
    with ProcessPoolExecutor(a.workers) as ex:
        results = list(ex.map(run_one, jobs, chunksize=1))
    if a.verbose:
        for r in results:
            if r["status"] != "reached" or r["chatter_s"] > 2:
                print(r)
    print(summarise(results, modes))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
