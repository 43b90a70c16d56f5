"""Angles: the one ``TWO_PI`` and the one wrap of the package (docs/method.md §1: angles in radians,
counter-clockwise positive, wrapped to [−π, π))."""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap(angle_rad):
    """Wrap an angle or an array of angles to [−π, π) (numpy)."""
    return (np.asarray(angle_rad) + math.pi) % TWO_PI - math.pi


def wrap_angle(angle_rad: float) -> float:
    """Wrap one angle (a Python float) to [−π, π)."""
    return (angle_rad + math.pi) % TWO_PI - math.pi
