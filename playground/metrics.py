"""The metrics of an episode: one table of every key (name, unit, definition) and the one function that
computes them.

:data:`METRICS` is the single source of the metric names and their order: ``Episode.metrics()`` returns
exactly these keys in this order (``playground run --json`` prints them), and a sweep's CSV has one column
for each (``playground.batch.results``). The definitions are those of docs/method.md §10.1 (a "§N" in them
is a section of docs/method.md); ``tests/test_metrics.py`` fails when that table or the README's ``--json``
list disagrees with this one.

"The trajectory" is the poses at the start of every step plus the final pose; "the clearances" are the
start pose's and every step's after its move.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .angles import wrap


@dataclass(frozen=True)
class Metric:
    name: str
    unit: str  # as in docs/method.md §10.1; "" when the value has none
    kind: type  # str, bool, int or float: how a sweep CSV cell is read back
    definition: str
    deterministic: bool = True  # False: a wall-clock measurement, different on every run of the same episode


_CONTROLLER_STEP = "wall time of one `Controller.step` (control only, no sensing or truth); 0 without steps"

METRICS: tuple[Metric, ...] = (
    Metric("scene", "", str, "the scene's `name`"),
    Metric(
        "status", "", str, "`reached`, `collided` or `timeout` (§9); `running` only for an episode not run to its end"
    ),
    Metric("reached", "bool", bool, "status is `reached`"),
    Metric("collided", "bool", bool, "status is `collided`"),
    Metric(
        "collided_with",
        "",
        str,
        "name of the obstacle (or mover) nearest the robot at the collision step; `null` otherwise",
    ),
    Metric(
        "collided_by_mover",
        "bool",
        bool,
        "the collision was a mover's doing: it walked into the place where "
        "the robot stood before that step's move (§9)",
    ),
    Metric(
        "time_s",
        "s",
        float,
        "the simulated duration: steps × dt, the time of the final pose (rounded to 1e-6 "
        "s); the time to the goal when reached",
    ),
    Metric(
        "path_length_m",
        "m",
        float,
        "sum of the straight distances between successive trajectory positions (start … final)",
    ),
    Metric(
        "min_clearance_m",
        "m",
        float,
        "smallest 3-D clearance (§2.4) over the clearances (start and after every "
        "move); `null` in JSON when it is +∞ (no obstacle shares a z-range with a part)",
    ),
    Metric(
        "min_mover_clearance_m",
        "m",
        float,
        "smallest 3-D clearance to a mover after every move; `null` in JSON in a scene without movers",
    ),
    Metric(
        "time_within_d_s",
        "fraction 0–1",
        float,
        "the fraction of steps whose 3-D clearance after the move is "
        "below d_s (strictly; the start pose is not counted); every step lasting dt, also the share of the "
        "simulated time; 0 for an episode without steps. Not seconds, despite the name",
    ),
    Metric(
        "total_abs_dyaw_deg",
        "deg",
        float,
        "sum of |wrap(yaw_{k+1} − yaw_k)| over the trajectory: the total rotation, either way",
    ),
    Metric(
        "max_abs_yaw_deg",
        "deg",
        float,
        "largest |yaw| over the trajectory, yaw being the world yaw in "
        "[−180°, 180°) (relative to the world's +x, not to the start)",
    ),
    Metric(
        "max_goal_bearing_err_deg",
        "deg",
        float,
        "largest |φ_g| over the steps: the angle between the robot's "
        "front and the direction to the goal when it sensed",
    ),
    Metric("turn_limited_steps", "steps", int, "number of steps where the turning limit (§7.4) scaled ω down"),
    Metric(
        "stuck_s",
        "s",
        float,
        "simulated time the controller reported itself stuck (less than "
        "`stuck_progress` net motion over the last `stuck_window`, §7.9): stuck steps × dt",
    ),
    Metric(
        "recoveries",
        "",
        int,
        "number of stuck recoveries (§7.9) started; one recovery spans consecutive steps whose record names one",
    ),
    Metric(
        "direction_reversals",
        "steps",
        int,
        "number of steps whose φ_out (world frame) turned by more than 90° since the step before",
    ),
    Metric(
        "chatter_max_s",
        "s",
        float,
        "longest run of consecutive direction reversals × dt: how long φ_out chattered at most",
    ),
    Metric("steps", "steps", int, "number of control steps"),
    Metric(
        "wall_time_s",
        "s",
        float,
        "wall-clock time of `Simulator.run()`'s loop (sense, control, move, truth, recording); not deterministic",
        deterministic=False,
    ),
    Metric("controller_ms_median", "ms", float, f"median {_CONTROLLER_STEP}", deterministic=False),
    Metric("controller_ms_mean", "ms", float, f"mean {_CONTROLLER_STEP}", deterministic=False),
    Metric("controller_ms_max", "ms", float, f"maximum {_CONTROLLER_STEP}", deterministic=False),
)
METRIC_NAMES: tuple[str, ...] = tuple(m.name for m in METRICS)


def episode_metrics(
    *,
    scene_name: str,
    status: str,
    collided_with: str | None,
    trajectory: np.ndarray,
    clearances: Sequence[float],
    controller_s: Sequence[float],
    goal_bearing_err_rad: Sequence[float],
    turn_limited_steps: int,
    steps: int,
    d_s: float,
    wall_time_s: float,
    dt: float = 0.0,
    stuck_steps: int = 0,
    recoveries: int = 0,
    phi_out_rad: Sequence[float] = (),
    yaw_rad: Sequence[float] = (),
    min_mover_clearance_m: float = float("inf"),
    collided_by_mover: bool = False,
) -> dict[str, Any]:
    """Every metric of :data:`METRICS`, in its order, from what an episode recorded: ``trajectory`` (N+1, 4)
    as t, x, y, yaw; the clearances (start, then after every move); the controller's wall time per step (s);
    |φ_g| per step (rad); the FPM's φ_out per step (rad, robot frame) and the yaw it was chosen at."""
    xy = trajectory[:, 1:3]
    yaw = trajectory[:, 3]
    dyaw = np.abs(wrap(np.diff(yaw)))
    clear = np.array(clearances)
    ctrl_ms = np.array(controller_s) * 1e3 if controller_s else np.zeros(1)
    rev = direction_reversals(np.asarray(phi_out_rad, dtype=float) + np.asarray(yaw_rad, dtype=float))
    values = {
        "scene": scene_name,
        "status": status,
        "reached": status == "reached",
        "collided": status == "collided",
        "collided_with": collided_with,
        "collided_by_mover": bool(collided_by_mover),
        "time_s": round(float(trajectory[-1, 0]), 6),
        "path_length_m": float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if len(xy) > 1 else 0.0,
        "min_clearance_m": float(clear.min()),
        "min_mover_clearance_m": float(min_mover_clearance_m),
        "time_within_d_s": float(np.mean(clear[1:] < d_s)) if steps else 0.0,
        "total_abs_dyaw_deg": float(np.degrees(dyaw.sum())),
        "max_abs_yaw_deg": float(np.degrees(np.max(np.abs(yaw)))),
        "max_goal_bearing_err_deg": float(np.degrees(max(goal_bearing_err_rad))) if steps else 0.0,
        "turn_limited_steps": turn_limited_steps,
        "stuck_s": stuck_steps * dt,
        "recoveries": recoveries,
        "direction_reversals": int(rev.sum()),
        "chatter_max_s": longest_run(rev) * dt,
        "steps": steps,
        "wall_time_s": wall_time_s,
        "controller_ms_median": float(np.median(ctrl_ms)),
        "controller_ms_mean": float(np.mean(ctrl_ms)),
        "controller_ms_max": float(np.max(ctrl_ms)),
    }
    if values.keys() != set(METRIC_NAMES):
        raise AssertionError(f"metrics computed {sorted(values)} differ from the table {sorted(METRIC_NAMES)}")
    return {name: values[name] for name in METRIC_NAMES}


def direction_reversals(phi_out_rad: np.ndarray) -> np.ndarray:
    """Per step after the first: the travel direction turned by more than 90° since the step before."""
    return np.abs(wrap(np.diff(np.asarray(phi_out_rad, dtype=float)))) > 0.5 * np.pi


def longest_run(flags: np.ndarray) -> int:
    """The length of the longest run of consecutive True values."""
    f = np.concatenate(([0], np.asarray(flags, dtype=np.int8), [0]))
    edges = np.flatnonzero(np.diff(f))
    return int((edges[1::2] - edges[::2]).max()) if len(edges) else 0
