"""Seeded random clutter: boxes of mixed heights in a walled field, for safety runs and benchmarks.

Every box reaches at least one sensor height (all start on the floor and are taller than the lowest LRF),
so a collision can never be excused by "the robot could not see it".
"""

from __future__ import annotations

import math

import numpy as np

from .robots import ROBOTS
from .scene import scene_from_mapping
from .specs import Scene

PAPER_ROBOT = ROBOTS["long"]  # the paper's robot with long baggage
HEIGHTS_M = (0.4, 0.8, 1.0)  # below the arms, above them, above the baggage


def clutter_mapping(
    seed: int,
    n_boxes: int = 8,
    length_m: float = 12.0,
    width_m: float = 6.0,
    model: str = "by_height",
    max_time_s: float = 120.0,
    min_gap_m: float = 0.3,
) -> dict:
    """A scene mapping (docs/scene-format.md): start at (0, 0), goal at (length, 0), walls around, boxes between."""
    rng = np.random.default_rng(seed)
    boxes: list[dict] = []
    placed: list[tuple[float, float, float]] = []  # x, y, radius of the box's bounding circle
    tries = 0
    while len(boxes) < n_boxes and tries < 200 * n_boxes:
        tries += 1
        sx, sy = rng.uniform(0.2, 0.6, 2)
        x = rng.uniform(1.2, length_m - 1.2)
        y = rng.uniform(-width_m / 2 + 0.3, width_m / 2 - 0.3)
        yaw = rng.uniform(0.0, 180.0)
        r = 0.5 * math.hypot(sx, sy)
        if any(math.hypot(x - px, y - py) < r + pr + min_gap_m for px, py, pr in placed):
            continue
        if math.hypot(x, y) < 1.5 + r or math.hypot(x - length_m, y) < 1.0 + r:
            continue
        if abs(abs(y) - width_m / 2) < r + 0.05:
            continue
        placed.append((x, y, r))
        h = float(rng.choice(HEIGHTS_M))
        boxes.append(
            {
                "name": f"box_{len(boxes)}",
                "box": [round(float(sx), 3), round(float(sy), 3), h],
                "x": round(float(x), 3),
                "y": round(float(y), 3),
                "yaw_deg": round(float(yaw), 1),
            }
        )
    wall = 0.1
    walls = [
        {"name": "wall_left", "box": [length_m + 4, wall, 1.5], "x": length_m / 2, "y": width_m / 2 + wall / 2},
        {"name": "wall_right", "box": [length_m + 4, wall, 1.5], "x": length_m / 2, "y": -width_m / 2 - wall / 2},
        {"name": "wall_back", "box": [wall, width_m, 1.5], "x": -2.0, "y": 0.0},
        {"name": "wall_front", "box": [wall, width_m, 1.5], "x": length_m + 2.0, "y": 0.0},
    ]
    return {
        "name": f"clutter seed {seed} ({n_boxes} boxes)",
        "description": "seeded random boxes of mixed heights",
        "robot": {"start": {"x": 0.0, "y": 0.0, "yaw_deg": 0.0}, "goal": {"x": length_m, "y": 0.0}, **PAPER_ROBOT},
        "controller": {"model": model},
        "sim": {"max_time": max_time_s, "seed": seed},
        "obstacles": walls + boxes,
    }


def clutter_scene(seed: int, **kwargs) -> Scene:
    return scene_from_mapping(clutter_mapping(seed, **kwargs), f"<clutter seed {seed}>")
