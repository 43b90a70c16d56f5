"""Whole-scene transforms on scene mappings: the mirror image and a rotation (for symmetry tests and for
writing mirrored scenes). They edit a parsed YAML mapping in place, so comments and key order survive."""

from __future__ import annotations

import math
from typing import Any


def _poses(raw: Any):
    """Every (mapping, has_yaw) that places something in the world: start, goal, obstacles, sensors' none."""
    robot = raw["robot"]
    yield robot["start"], True
    yield robot["goal"], False
    for o in raw.get("obstacles") or []:
        yield o, True


def mirror_mapping(raw: Any) -> Any:
    """Mirror the scene in the x-z plane (y → −y, yaw → −yaw). The robot is left–right symmetric, so its
    trajectory must mirror too. (A mesh obstacle is mirrored by pose only: use symmetric assets.)"""
    for m, has_yaw in _poses(raw):
        m["y"] = _num(-float(m["y"]))
        if has_yaw and "yaw_deg" in m:
            m["yaw_deg"] = _num(-float(m["yaw_deg"]))
    return raw


def rotate_mapping(raw: Any, angle_deg: float, about: tuple[float, float] = (0.0, 0.0)) -> Any:
    """Rotate the whole scene by ``angle_deg`` about a point in the floor plane."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    for m, has_yaw in _poses(raw):
        x, y = float(m["x"]) - about[0], float(m["y"]) - about[1]
        m["x"], m["y"] = about[0] + c * x - s * y, about[1] + s * x + c * y
        if has_yaw:
            m["yaw_deg"] = float(m.get("yaw_deg", 0.0)) + angle_deg
    return raw


def _num(v: float) -> float:
    return 0.0 if v == 0 else v
